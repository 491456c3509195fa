"""plot_cavity_centreline: SPH centreline velocities against Ghia et al. (1982)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from reports import validation_figures
from reports.style import save_figure

cl = pd.read_csv(snakemake.input.centreline)
first = cl.iloc[0]
extra = f"({first['variant']}, nx = {int(first['resolution'])}, t = {float(first['time']):.4g})"
save_figure(validation_figures.cavity_centreline(cl, re=float(first["re"]), title_extra=extra), snakemake.output[0])
