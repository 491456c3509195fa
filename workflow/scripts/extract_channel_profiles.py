"""extract_channel_profiles: the finest reference Couette / Poiseuille run -> particle and analytic velocity
profiles at each snapshot time (analysis.validation.channel_profiles) for the profile figure."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import xarray as xr  # noqa: E402

from analysis.validation import channel_profiles  # noqa: E402

with xr.open_dataset(snakemake.input.run) as ds:  # noqa: F821
    ds.load()
out = channel_profiles(ds, snakemake.params.variant)  # noqa: F821
out.attrs["source"] = str(snakemake.input.run)  # noqa: F821
out.to_netcdf(snakemake.output[0])  # noqa: F821
print(f"{out.attrs['scene']}: {out.sizes['snapshot']} snapshots, {out.sizes['particle']} fluid particles")
