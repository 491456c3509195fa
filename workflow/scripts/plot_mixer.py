"""plot_mixer: the Chapter 3 figures (Figs. 3.3-3.12 as far as they are SPH results) from the run summaries."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc
from reports import mixer_figures as mf
from reports.style import save_figure

runs = [(r, load_nc(p)) for r, p in zip(snakemake.params.runs, snakemake.input.summaries)]
reference = load_nc(snakemake.input.reference) if snakemake.input.reference else None
for name, fig in mf.all_figures(runs, reference).items():
    save_figure(fig, getattr(snakemake.output, name))
