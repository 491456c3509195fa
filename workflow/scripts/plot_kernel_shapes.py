"""plot_kernel_shapes: the analytic figures of chapter 7 (Figs. 7.5, 7.8, 7.10, 7.11), no run needed."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from reports import kernel_figures as kf
from reports.style import save_figure

out = snakemake.output
save_figure(kf.kernel_shapes(), out.fig7_5)
save_figure(kf.kernel_shapes(derivative=True), out.fig7_8)
save_figure(kf.kernel_transforms(), out.fig7_10)
save_figure(kf.sign_maps(), out.fig7_11)
