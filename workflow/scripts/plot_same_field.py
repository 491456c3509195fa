"""plot_same_field: the same-field figures (SPH against the spectral reference) from the analysis outputs."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd
import xarray as xr

from reports import same_field_figures as sff
from reports.style import save_figure

p = snakemake.params
o = snakemake.output
table = pd.read_csv(snakemake.input.table)
series = xr.open_dataset(snakemake.input.series).load()
fields = list(p.fields)
times = [float(t) for t in p.times]
save_figure(sff.energy_figure(table, series, fields, p.highlight), o.energy)
save_figure(sff.k2_figure(table, series, fields, p.highlight), o.k2)
save_figure(sff.angular_momentum_figure(table, series, fields, p.highlight), o.angular_momentum)
main = fields[0]["field"]
save_figure(sff.errors_figure(table, None, main, times, p.highlight), o.errors)
panels = []
for option in (p.highlight, "thesis"):
    rows = sff.runs_of(table, main, option)
    if not rows.empty:
        r = rows.iloc[-1]
        panels.append((f"{option}, n = {int(r['n'])}", xr.open_dataset(snakemake.params.paths[r["name"]]).load()))
with xr.open_dataset(fields[0]["reference"]) as spec:
    save_figure(sff.vorticity_figure(spec.load(), panels, [0.0] + times), o.vorticity)
