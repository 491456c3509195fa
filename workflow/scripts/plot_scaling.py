"""plot_scaling: strong-scaling speed-up against the ideal line and weak-scaling efficiency (Fig. 2.5)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from reports import scaling_figures
from reports.style import save_figure

runs = pd.read_csv(snakemake.input.runs)
model = pd.read_csv(snakemake.input.model)
save_figure(scaling_figures.scaling_speedup(runs, model, snakemake.params.targets), snakemake.output[0])
