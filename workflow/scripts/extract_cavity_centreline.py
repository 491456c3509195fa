"""extract_cavity_centreline: the finest reference cavity run -> SPH centreline velocities (dense line and at the
Ghia et al. 1982 points, with the published values; analysis.validation.cavity_centreline), one CSV for the figure
and the table."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import xarray as xr  # noqa: E402

from analysis.validation import cavity_centreline  # noqa: E402

with xr.open_dataset(snakemake.input.run) as ds:  # noqa: F821
    ds.load()
df = cavity_centreline(ds, snakemake.params.variant)  # noqa: F821
df.to_csv(snakemake.output[0], index=False)  # noqa: F821
g = df[df["kind"] == "ghia"]
print(f"cavity nx={int(df['resolution'].iloc[0])}: {len(g)} Ghia points, max |deviation| "
      f"{(g['sph'] - g['ghia']).abs().max():.4g}")
