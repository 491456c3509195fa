"""plot_decaying_ensemble: Figs. 5.3, 5.5, 5.6, the energy spectra and the spectrum accuracy test (4.4-4.5)."""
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
runs = [load(p) for p in inp.summaries]
ens, acc = load(inp.ensemble), load(inp.accuracy)
save_figure(decaying_figures.decaying_angular_momentum(runs), out.angular_momentum)
save_figure(decaying_figures.decaying_energy(ens), out.energy)
save_figure(decaying_figures.decaying_k2(ens), out.k2)
save_figure(decaying_figures.decaying_spectra(runs, int(acc.attrs['k_accurate'])), out.spectra)
save_figure(decaying_figures.decaying_spectrum_accuracy(acc), out.accuracy)
