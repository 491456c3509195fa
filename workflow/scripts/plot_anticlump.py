"""plot_anticlump: particle maps of the anti-clumping cases and their radial particle density R_rho (7.1.1)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import pandas as pd
import xarray as xr

from reports import validation_figures
from reports.style import save_figure

with xr.open_dataset(snakemake.input.nc) as d:
    maps = d.load()
save_figure(validation_figures.anticlump_particles(maps, pd.read_csv(snakemake.input.csv)), snakemake.output[0])
