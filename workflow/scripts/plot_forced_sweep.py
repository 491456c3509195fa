"""plot_forced_sweep: one Section 6.3 sweep (Figs. 6.13-6.20): E(t) and E_F(t) of its runs, and their spectra at
the common end time."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc as load
from reports import forced_figures as ff
from reports.style import save_figure

runs = list(zip(snakemake.params.labels, [load(p) for p in snakemake.input.summaries]))
save_figure(ff.forced_sweep(snakemake.wildcards.sweep, runs), snakemake.output[0])
