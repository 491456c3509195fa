"""extract_decaying_fields: vorticity snapshots of one strong and one no/weak spin-up run (chosen by the
classification in the runs table) and the initial field of the first run (Figs. 5.1, 5.2, 5.4)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd
import xarray as xr

from analysis.decaying import example_runs, vorticity_fields


inp, p = snakemake.input, snakemake.params
table = pd.read_csv(inp.runs_csv)
paths = dict(zip([int(x) for x in p.seeds], list(inp.runs)))
strong, other, other_class = example_runs(table)
groups = {}
with xr.open_dataset(paths[int(p.seeds[0])]) as ds:
    groups["initial"] = vorticity_fields(ds.load(), [0.0], velocities=True)
for name, seed in (("strong", strong), ("other", other)):
    if seed is not None:
        with xr.open_dataset(paths[seed]) as ds:
            groups[name] = vorticity_fields(ds.load(), list(p.figure_times))
out, attrs = xr.Dataset(), {}
for name, g in groups.items():
    attrs[f"{name}_seed"] = int(g.attrs["seed"])
    g = g.rename({"panel": f"{name}_panel", "panel_time": f"{name}_time", "kind": f"{name}_kind",
                  "particle": f"{name}_particle", **{v: f"{name}_{v}" for v in g.data_vars if v != "kind"}})
    out = out.merge(g, combine_attrs="drop")
out.attrs.update(attrs)
out.attrs.update(other_class=other_class or "", n=int(table["n"].iloc[0]), n_runs=len(table),
                 classes=", ".join(f"{int((table['spin_up'] == c).sum())} {c}" for c in ("strong", "weak", "none")))
out.to_netcdf(snakemake.output[0])
print(out)
