"""decaying_spectrum_accuracy: the SPH Fourier transform test of Figs. 4.4-4.5 on particle positions from a
turbulence run snapshot (analysis.decaying.accuracy_on_snapshot)."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import xarray as xr  # noqa: E402

from analysis.decaying import accuracy_on_snapshot  # noqa: E402

with xr.open_dataset(snakemake.input.run[0]) as ds:  # noqa: F821
    acc = accuracy_on_snapshot(ds.load(), snakemake.params.time, tol=snakemake.params.tol)  # noqa: F821
acc.to_netcdf(snakemake.output[0])  # noqa: F821
print(acc.attrs)
