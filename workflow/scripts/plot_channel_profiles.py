"""plot_channel_profiles: SPH particles against the analytic start-up profile at each snapshot time."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from reports import validation_figures
from reports.style import save_figure

with xr.open_dataset(snakemake.input.profiles) as prof:
    prof.load()
save_figure(validation_figures.channel_profiles(prof), snakemake.output[0])
