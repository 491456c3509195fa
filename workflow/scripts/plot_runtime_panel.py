"""plot_runtime_panel: error vs run time, one panel per validation scene."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402

from analysis.targets import scene_targets  # noqa: E402
from reports import figures  # noqa: E402
from reports.style import save_figure  # noqa: E402

targets = scene_targets(snakemake.config["targets"])  # noqa: F821
errors = pd.read_csv(snakemake.input.errors)  # noqa: F821
fig = figures.runtime_panel(errors, snakemake.params.scenes,  # noqa: F821
                            reference=snakemake.config["validation"]["reference_variant"],  # noqa: F821
                            targets=targets)
save_figure(fig, snakemake.output[0])  # noqa: F821
