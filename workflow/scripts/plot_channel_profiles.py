"""plot_channel_profiles: SPH particles against the analytic start-up profile at each snapshot time."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import xarray as xr  # noqa: E402

from reports import figures  # noqa: E402
from reports.style import save_figure  # noqa: E402

with xr.open_dataset(snakemake.input.profiles) as prof:  # noqa: F821
    prof.load()
save_figure(figures.channel_profiles(prof), snakemake.output[0])  # noqa: F821
