"""plot_forced: Figs. 6.2-6.12 from the chapter 6 run summaries (the main run first), and Figs. 6.27-6.29 of
the (first) periodic run."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc as load
from reports import forced_figures as ff
from reports import forced_spectra_figures as fsp
from reports.style import save_figure

inp, out = snakemake.input, snakemake.output
runs = list(zip(snakemake.params.names, [load(p) for p in inp.summaries]))
main = runs[0][1]
save_figure(ff.forced_forcing_field(main), out.forcing_field)
save_figure(ff.forced_power(runs), out.power)
save_figure(ff.forced_energy(runs), out.energy)
save_figure(ff.forced_angular_momentum(runs), out.angular_momentum)
save_figure(ff.forced_vorticity(main), out.vorticity)
save_figure(fsp.forced_spectra(main), out.spectra)
save_figure(ff.forced_structure(main), out.structure)
save_figure(fsp.forced_pressure(main), out.pressure)
save_figure(fsp.forced_viscous_power(main), out.viscous_power)
save_figure(ff.forced_exit_time(main), out.exit_time)
if snakemake.params.periodic:  # Figs. 6.27 and 6.29: the periodic box
    periodic = dict(runs)[snakemake.params.periodic[0]]
    save_figure(ff.forced_vorticity(periodic), out.periodic_vorticity)
    save_figure(ff.forced_periodic_energy(runs), out.periodic_energy)
    save_figure(fsp.forced_spectra(periodic), out.periodic_spectra)
