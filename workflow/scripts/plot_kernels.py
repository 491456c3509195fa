"""plot_kernels: the run figures of chapter 7 (Figs. 7.1-7.4, 7.6, 7.7, 7.9, the anti-clumping and tensile
comparisons and the kernels beyond the thesis), each from the runs config kernels.use names for it."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc
from reports import kernel_figures as kf
from reports.captions.kernels import FIG_7_9_THESIS, TENSILE_THESIS, WENDLAND_LINES, run_label
from reports.style import save_figure

p, out = snakemake.params, snakemake.output
runs = {}
for n, c, s in zip(p.names, snakemake.input.clumping, snakemake.input.summaries):
    clumping = load_nc(c)
    runs[n] = (n, run_label(clumping.attrs), clumping, load_nc(s))
use = {k: [runs[n] for n in v] for k, v in dict(p.use).items()}
save_figure(kf.particle_map(use["fig_7_1"][0][2], title=use["fig_7_1"][0][1]), out.fig7_1)
save_figure(kf.radial_density_with_histogram(use["fig_7_1"][0][2]), out.fig7_2)
save_figure(kf.q0_sweep(use["fig_7_3"]), out.fig7_3)
save_figure(kf.particle_map(use["fig_7_4"][0][2], title=use["fig_7_4"][0][1]), out.fig7_4)
w = use["fig_7_6"][0]
save_figure(kf.particles_and_density(w[2], w[1], WENDLAND_LINES(w[2].attrs)), out.fig7_6)
save_figure(kf.energy_and_spectra(use["fig_7_7"]), out.fig7_7)
save_figure(kf.two_runs(use["fig_7_9"], FIG_7_9_THESIS), out.fig7_9)
save_figure(kf.overlay_densities(use["anticlump"], "anti-clumping (2.10.2) off and on (Sec. 7.2, no thesis figure)"),
            out.anticlump)
save_figure(kf.two_runs(use["tensile"], TENSILE_THESIS), out.tensile)
save_figure(kf.beyond(use["beyond"]), out.beyond)
