"""extract_channel_profiles: the finest reference Couette / Poiseuille run -> particle and analytic velocity
profiles at each snapshot time (analysis.validation_errors.channel_profiles) for the profile figure."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from analysis.validation_errors import channel_profiles

with xr.open_dataset(snakemake.input.run) as ds:
    ds.load()
out = channel_profiles(ds, snakemake.params.variant)
out.attrs["source"] = str(snakemake.input.run)
out.to_netcdf(snakemake.output[0])
print(f"{out.attrs['scene']}: {out.sizes['snapshot']} snapshots, {out.sizes['particle']} fluid particles")
