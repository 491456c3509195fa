"""plot_forced_sweep: one Section 6.3 sweep: E(t) and E_F(t) of its runs and their spectra at the common end time
(Figs. 6.13-6.20), or for the density-smoothing sweep one energy budget per run (Figs. 6.21-6.25)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc as load
from reports import forced_sweep_figures as fsw
from reports.style import save_figure

runs = list(zip(snakemake.params.labels, [load(p) for p in snakemake.input.summaries]))
sweep = snakemake.wildcards.sweep
save_figure(fsw.forced_smoothing(runs) if sweep == "smoothing" else fsw.forced_sweep(sweep, runs), snakemake.output[0])
