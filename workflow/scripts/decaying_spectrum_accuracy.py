"""decaying_spectrum_accuracy: the SPH Fourier transform test of Figs. 4.4-4.5 on particle positions from a
turbulence run snapshot (analysis.decaying.accuracy_on_snapshot)."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from analysis.decaying import accuracy_on_snapshot

with xr.open_dataset(snakemake.input.run[0]) as ds:
    acc = accuracy_on_snapshot(ds.load(), snakemake.params.time, tol=snakemake.params.tol)
acc.to_netcdf(snakemake.output[0])
print(acc.attrs)
