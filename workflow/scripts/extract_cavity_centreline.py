"""extract_cavity_centreline: the finest reference cavity run -> SPH centreline velocities (dense line and at the
Ghia et al. 1982 points, with the published values; analysis.validation_errors.cavity_centreline), one CSV for the figure
and the table."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
from solver.warm import SCRIPTS, hand_over  # noqa: I001  (first: run in the warm interpreter, solver/warm.py)

hand_over(SCRIPTS, __file__, {"snakemake": snakemake})

import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import xarray as xr

from analysis.validation_errors import cavity_centreline

with xr.open_dataset(snakemake.input.run) as ds:
    ds.load()
df = cavity_centreline(ds, snakemake.params.variant)
df.to_csv(snakemake.output[0], index=False)
g = df[df["kind"] == "ghia"]
print(f"cavity nx={int(df['resolution'].iloc[0])}: {len(g)} Ghia points, max |deviation| "
      f"{(g['sph'] - g['ghia']).abs().max():.4g}")
