"""extract_cavity_centreline: the finest reference cavity run -> SPH centreline velocities (dense line and at the
Ghia et al. 1982 points, with the published values), one CSV for the figure and the table."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from analysis.validation import run_error, scene_config, sph_interpolate  # noqa: E402

with xr.open_dataset(snakemake.input.run) as ds:  # noqa: F821
    ds.load()
cfg = scene_config(ds)
err = run_error(ds)
xmin, xmax = float(ds.attrs["domain_xmin"]), float(ds.attrs["domain_xmax"])
ymin, ymax = float(ds.attrs["domain_ymin"]), float(ds.attrs["domain_ymax"])
s = np.linspace(0.0, 1.0, 101)
u_line, _ = sph_interpolate(ds, -1, np.full_like(s, 0.5 * (xmin + xmax)), ymin + s * (ymax - ymin))
_, v_line = sph_interpolate(ds, -1, xmin + s * (xmax - xmin), np.full_like(s, 0.5 * (ymin + ymax)))
lid = 1.0  # lid speed of the unit cavity (docs/interfaces.md)
rows = []
for si, ui, vi in zip(s, u_line / lid, v_line / lid):
    rows.append({"line": "u_vertical", "kind": "dense", "s": si, "sph": ui, "ghia": np.nan})
    rows.append({"line": "v_horizontal", "kind": "dense", "s": si, "sph": vi, "ghia": np.nan})
for si, a, b in zip(err["u_profile"]["y"], err["u_profile"]["u_sph"], err["u_profile"]["u_ghia"]):
    rows.append({"line": "u_vertical", "kind": "ghia", "s": si, "sph": a, "ghia": b})
for si, a, b in zip(err["v_profile"]["x"], err["v_profile"]["v_sph"], err["v_profile"]["v_ghia"]):
    rows.append({"line": "v_horizontal", "kind": "ghia", "s": si, "sph": a, "ghia": b})
df = pd.DataFrame(rows)
df["re"] = float(cfg["re"])
df["time"] = float(ds["snapshot_time"].values[-1])
df["variant"] = snakemake.params.variant  # noqa: F821
df["resolution"] = int(err["resolution"])
df.to_csv(snakemake.output[0], index=False)  # noqa: F821
print(f"cavity nx={err['resolution']}: RMS {err['error']:.4g}, max {err['max_error']:.4g}")
