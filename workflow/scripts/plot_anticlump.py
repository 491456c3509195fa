"""plot_anticlump: particle maps of the anti-clumping cases and their radial particle density R_rho (7.1.1)."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from reports import figures  # noqa: E402
from reports.style import save_figure  # noqa: E402

with xr.open_dataset(snakemake.input.nc) as d:  # noqa: F821
    maps = d.load()
save_figure(figures.anticlump_particles(maps, pd.read_csv(snakemake.input.csv)), snakemake.output[0])  # noqa: F821
