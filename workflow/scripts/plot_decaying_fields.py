"""plot_decaying_fields: Fig. 5.1 (initial field) and Figs. 5.2 / 5.4 (vorticity of a strong and a no/weak
spin-up run)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from reports import decaying_figures
from reports.style import save_figure

out = snakemake.output
with xr.open_dataset(snakemake.input.fields) as f:
    f.load()
save_figure(decaying_figures.decaying_initial_field(f), out.initial)
save_figure(decaying_figures.decaying_vorticity(f, "strong"), out.strong)
save_figure(decaying_figures.decaying_vorticity(f, "other"), out.weak)
