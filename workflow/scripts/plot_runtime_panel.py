"""plot_runtime_panel: error vs run time, one panel per validation scene."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from analysis.targets import scene_targets
from reports import validation_figures
from reports.style import save_figure

targets = scene_targets(snakemake.config["targets"])
errors = pd.read_csv(snakemake.input.errors)
fig = validation_figures.runtime_panel(errors, snakemake.params.scenes,
                            reference=snakemake.config["validation"]["reference_variant"],
                            targets=targets)
save_figure(fig, snakemake.output[0])
