"""analyse_mixer: the Chapter 3 summary of one twin-cam run (analysis.twin_cam.mixer_summary)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

from analysis.io import load_nc
from analysis.mixer_settings import settings_sweep
from analysis.twin_cam import mixer_summary

p = snakemake.params
run = load_nc(snakemake.input.run)
s = mixer_summary(run, role=p.role, figure_times=list(p.figure_times), ftle=dict(p.ftle),
                  colourings=dict(p.colourings), mixing_lengths=list(p.mixing_lengths), map_length=p.map_length,
                  map_time=p.map_time, counter_time=p.counter_time, plateau_fraction=p.plateau_fraction,
                  slope_window=p.slope_window, ceiling_seed=p.ceiling_seed,
                  min_length_dp=p.min_length_dp)
if p.role == "main":   # the verdicts under the analysis settings they do not study (the settings table)
    s = settings_sweep(run, s, dict(p.colourings), p.slope_window, p.ceiling_seed, p.min_length_dp)
s.to_netcdf(snakemake.output[0])
print({k: s.attrs[k] for k in ("role", "n_fluid", "max_density_error", "energy_residual_rel", "wall_time_s")})
