"""plot_validation_scene: error vs resolution and error vs run time for one scene."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402

from analysis.targets import scene_tolerance  # noqa: E402
from reports import figures  # noqa: E402
from reports.style import save_figure  # noqa: E402

scene = snakemake.wildcards.scene  # noqa: F821
errors = pd.read_csv(snakemake.input.errors)  # noqa: F821
orders = pd.read_csv(snakemake.input.orders)  # noqa: F821
ref = snakemake.config["validation"]["reference_variant"]  # noqa: F821
target = scene_tolerance(scene, snakemake.config["targets"])  # noqa: F821
save_figure(figures.error_vs_resolution(errors, orders, scene, reference=ref, target=target),
            snakemake.output.resolution)  # noqa: F821
save_figure(figures.error_vs_runtime(errors, scene, reference=ref, target=target),
            snakemake.output.runtime)  # noqa: F821
