"""plot_validation_scene: error vs resolution and error vs run time for one scene."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd

from analysis.targets import scene_tolerance
from reports import validation_figures
from reports.style import save_figure

scene = snakemake.wildcards.scene
errors = pd.read_csv(snakemake.input.errors)
orders = pd.read_csv(snakemake.input.orders)
ref = snakemake.config["validation"]["reference_variant"]
target = scene_tolerance(scene, snakemake.config["targets"])
save_figure(validation_figures.error_vs_resolution(errors, orders, scene, reference=ref, target=target),
            snakemake.output.resolution)
save_figure(validation_figures.error_vs_runtime(errors, scene, reference=ref, target=target),
            snakemake.output.runtime)
