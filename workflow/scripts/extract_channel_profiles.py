"""extract_channel_profiles: the finest reference Couette / Poiseuille run -> particle and analytic velocity
profiles at each snapshot time (normalised by width and peak speed) for the profile figure."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from analysis.validation import analytic_couette, analytic_poiseuille, run_error, scene_config  # noqa: E402

with xr.open_dataset(snakemake.input.run) as ds:  # noqa: F821
    ds.load()
cfg = scene_config(ds)
scene = str(ds.attrs["scene"])
err = run_error(ds)
nu = float(ds.attrs["nu"])
width = float(cfg.get("width") or (ds.attrs["domain_ymax"] - ds.attrs["domain_ymin"]))
y0 = float(ds.attrs.get("domain_ymin", 0.0))
if scene == "couette":
    peak, peak_label = float(cfg["wall_speed"]), "wall speed"
    exact = lambda y, t: analytic_couette(y, t, nu, width, peak)  # noqa: E731
else:
    force = float(cfg["body_force"])
    peak, peak_label = force * width ** 2 / (8.0 * nu), "steady peak speed"
    exact = lambda y, t: analytic_poiseuille(y, t, nu, width, force)  # noqa: E731

times = np.asarray(ds["snapshot_time"].values, float)
keep = np.flatnonzero(times > 0)
fluid = np.asarray(ds["kind"].values).astype(int) == 0
y_line = np.linspace(0.0, 1.0, 201)
y_sph = np.stack([(np.asarray(ds["y"].isel(snapshot=k).values, float)[fluid] - y0) / width for k in keep])
u_sph = np.stack([np.asarray(ds["u"].isel(snapshot=k).values, float)[fluid] / peak for k in keep])
u_exact = np.stack([exact(y_line * width, times[k]) / peak for k in keep])
prof_err = dict((round(float(t), 12), float(e)) for t, e in err["profile_errors"])
profile_error = [prof_err.get(round(float(times[k]), 12), np.nan) for k in keep]

out = xr.Dataset(
    {
        "y_sph": (("snapshot", "particle"), y_sph, {"long_name": "particle height / channel width", "units": "1"}),
        "u_sph": (("snapshot", "particle"), u_sph, {"long_name": f"particle u / {peak_label}", "units": "1"}),
        "u_exact": (("snapshot", "y_line"), u_exact, {"long_name": f"analytic u / {peak_label}", "units": "1"}),
        "profile_error": (("snapshot",), np.asarray(profile_error, float),
                          {"long_name": "RMS deviation of u from the analytic profile / peak speed", "units": "1"}),
    },
    coords={"snapshot_time": (("snapshot",), times[keep], {"units": "s", "long_name": "time"}),
            "y_line": (("y_line",), y_line, {"units": "1", "long_name": "height / channel width"})},
    attrs={"scene": scene, "variant": snakemake.params.variant, "resolution": int(err["resolution"]),  # noqa: F821
           "resolution_key": "ny", "peak_speed": peak, "peak_label": peak_label, "nu": nu, "width": width,
           "source": str(snakemake.input.run), "error_metric": err["error_metric"]},  # noqa: F821
)
out.to_netcdf(snakemake.output[0])  # noqa: F821
print(f"{scene}: {len(keep)} snapshots, {int(fluid.sum())} fluid particles")
