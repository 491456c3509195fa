"""plot_decaying_convergence: Fig. 5.7 (E/E(0) at several n, h/dp fixed) and Fig. 5.8 (several h/dp, h fixed)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc as load
from reports import decaying_figures
from reports.style import save_figure

inp, out = snakemake.input, snakemake.output
save_figure(decaying_figures.decaying_convergence([load(p) for p in inp.resolution], by="n"), out.resolution)
save_figure(decaying_figures.decaying_convergence([load(p) for p in inp.h_over_dp], by="h_over_dp"), out.h_over_dp)
