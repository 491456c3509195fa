"""plot_scaling: strong-scaling speed-up against the ideal line and weak-scaling efficiency (Fig. 2.5)."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402

from reports import figures  # noqa: E402
from reports.style import save_figure  # noqa: E402

runs = pd.read_csv(snakemake.input.runs)  # noqa: F821
model = pd.read_csv(snakemake.input.model)  # noqa: F821
save_figure(figures.scaling_speedup(runs, model, snakemake.params.targets), snakemake.output[0])  # noqa: F821
