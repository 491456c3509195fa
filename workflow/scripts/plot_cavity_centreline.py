"""plot_cavity_centreline: SPH centreline velocities against Ghia et al. (1982)."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402

from reports import figures  # noqa: E402
from reports.style import save_figure  # noqa: E402

cl = pd.read_csv(snakemake.input.centreline)  # noqa: F821
first = cl.iloc[0]
extra = f"({first['variant']}, nx = {int(first['resolution'])}, t = {float(first['time']):.4g})"
save_figure(figures.cavity_centreline(cl, re=float(first["re"]), title_extra=extra), snakemake.output[0])  # noqa: F821
