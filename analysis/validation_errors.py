"""The validation error of one run against its reference solution (analysis.validation_reference), by scene:
Taylor-Green decay rate, Couette / Poiseuille start-up profiles, cavity centrelines against Ghia et al. (1982); and the
per-run profiles the channel and cavity figures draw.

Pure functions: ``xarray.Dataset`` in (netCDF layout of docs/interfaces.md), dicts / DataFrames / Datasets out.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .targets import is_stopped, stop_status
from .validation_fields import scene_config, scene_name, snapshot_fields, sph_interpolate, stopped_at
from .validation_reference import (GHIA_RE, LID_SPEED, analytic_couette, analytic_poiseuille, ghia_table,
                                   taylor_green_velocity)


def _common(ds, cfg):
    scene = scene_name(ds)
    res_key = "ny" if scene in ("couette", "poiseuille") else "nx"
    kernel = cfg.get("kernel", "cubic_spline")
    q0 = cfg.get("q0", 1.0)
    out = {
        "scene": scene,
        "resolution": int(cfg[res_key]) if cfg.get(res_key) is not None else np.nan,
        "dp": float(ds.attrs.get("dp", np.nan)),
        "n_particles": int(ds.attrs.get("n_fluid", -1)),
        "n_steps": int(ds.attrs.get("n_steps", -1)),
        "wall_time_s": float(ds.attrs.get("wall_time_s", np.nan)),
        "loop_time_s": float(ds.attrs.get("loop_time_s", np.nan)),
        "method": cfg.get("method"),
        "kernel": kernel,
        "q0": q0,
        "h_over_dp": cfg.get("h_over_dp"),
        "viscosity": cfg.get("viscosity"),
        "viscosity_calibration": cfg.get("viscosity_calibration"),
        "signal_velocity": cfg.get("signal_velocity"),
        "wall_order": cfg.get("wall_order"),
        "shifting": cfg.get("shifting"),
        "density": cfg.get("density"),
        "reinit_every": cfg.get("reinit_every"),
        "anticlump": cfg.get("anticlump"),
        "anticlump_form": cfg.get("anticlump_form"),
        "sound_speed": cfg.get("sound_speed"),
        "re": cfg.get("re"),
    }
    out["variant"] = _variant(cfg)
    return out


def _variant(cfg):
    """Short label of the numerical settings (kernel, h/dp, viscosity, density treatment)."""
    kernel = str(cfg.get("kernel", "cubic_spline"))
    if kernel == "generalised_cubic":
        kernel += f"(q0={cfg.get('q0', 1.0)})"
    parts = [kernel, f"h/dp={cfg.get('h_over_dp')}", str(cfg.get("viscosity")), str(cfg.get("density"))]
    if cfg.get("reinit_every"):
        parts.append(f"reinit={cfg['reinit_every']}")
    if cfg.get("anticlump"):
        parts.append(f"anticlump={cfg['anticlump']}")
    return ", ".join(parts)


def _taylor_green_error(ds, cfg):
    nu = float(ds.attrs["nu"])
    time = np.asarray(ds["time"].values, float)
    ke = np.asarray(ds["kinetic_energy"].values, float)
    t_end = float(cfg.get("t_end") or time.max())
    keep = (time >= 0.1 * t_end) & np.isfinite(ke) & (ke > 0)
    exact = 16.0 * math.pi ** 2 * nu
    if keep.sum() >= 2 and np.ptp(time[keep]) > 0:
        slope = np.polyfit(time[keep], np.log(ke[keep]), 1)[0]
        rate = -float(slope)
    else:
        rate = np.nan
    f = snapshot_fields(ds, -1)
    fluid = f["kind"] == 0
    ue, ve = taylor_green_velocity(f["x"][fluid], f["y"][fluid], f["time"], nu)
    diff2 = (f["u"][fluid] - ue) ** 2 + (f["v"][fluid] - ve) ** 2
    peak = math.exp(-8.0 * math.pi ** 2 * nu * f["time"])  # max |v| of the exact field
    return {
        "decay_rate": rate,
        "decay_rate_exact": exact,
        "error": abs(rate / exact - 1.0),
        "signed_error": rate / exact - 1.0,
        "jitter": cfg.get("jitter"),
        "velocity_l2": float(np.sqrt(diff2.mean()) / peak),
        "error_metric": "relative error |k/k_exact - 1| of the kinetic-energy decay rate "
                        "(k_exact = 16 pi^2 nu), fitted over t >= 0.1 t_end",
    }


def channel_reference(ds, cfg=None):
    """The exact start-up solution a Couette / Poiseuille run is compared with: (exact(y, t) with y from the
    lower wall, the peak speed the errors are relative to, its name, the channel width, the lower wall's y)."""
    cfg = scene_config(ds) if cfg is None else cfg
    scene = scene_name(ds)
    nu = float(ds.attrs["nu"])
    width = float(cfg.get("width") or (ds.attrs["domain_ymax"] - ds.attrs["domain_ymin"]))
    y0 = float(ds.attrs.get("domain_ymin", 0.0))  # lower wall
    if scene == "couette":
        speed = float(cfg["wall_speed"])
        return (lambda y, t: analytic_couette(y, t, nu, width, speed)), speed, "wall speed", width, y0
    if scene == "poiseuille":
        force = float(cfg["body_force"])
        peak = force * width ** 2 / (8.0 * nu)  # steady centre-line speed
        return ((lambda y, t: analytic_poiseuille(y, t, nu, width, force)), peak, "steady peak speed F L^2/(8 nu)",
                width, y0)
    raise ValueError(f"channel_reference: {scene!r} is not a channel scene")


def channel_profiles(ds, variant, n_line=201):
    """Particle and analytic u profiles of a channel run at each snapshot t > 0, normalised by the channel width
    and the peak speed, with the profile error of each snapshot (for the profile figure), as an xr.Dataset."""
    import xarray as xr

    cfg = scene_config(ds)
    err = run_error(ds)
    exact, peak, label, width, y0 = channel_reference(ds, cfg)
    label = label.split(" F ")[0]
    times = np.asarray(ds["snapshot_time"].values, float)
    keep = np.flatnonzero(times > 0)
    fluid = np.asarray(ds["kind"].values).astype(int) == 0
    y_line = np.linspace(0.0, 1.0, n_line)
    y_sph = np.stack([(np.asarray(ds["y"].isel(snapshot=k).values, float)[fluid] - y0) / width for k in keep])
    u_sph = np.stack([np.asarray(ds["u"].isel(snapshot=k).values, float)[fluid] / peak for k in keep])
    u_exact = np.stack([exact(y_line * width, times[k]) / peak for k in keep])
    by_time = {round(float(t), 12): float(e) for t, e in (err.get("profile_errors") or [])}
    profile_error = [by_time.get(round(float(times[k]), 12), np.nan) for k in keep]
    return xr.Dataset(
        {
            "y_sph": (("snapshot", "particle"), y_sph, {"long_name": "particle height / channel width", "units": "1"}),
            "u_sph": (("snapshot", "particle"), u_sph, {"long_name": f"particle u / {label}", "units": "1"}),
            "u_exact": (("snapshot", "y_line"), u_exact, {"long_name": f"analytic u / {label}", "units": "1"}),
            "profile_error": (("snapshot",), np.asarray(profile_error, float),
                              {"long_name": "RMS deviation of u from the analytic profile / peak speed",
                               "units": "1"}),
        },
        coords={"snapshot_time": (("snapshot",), times[keep], {"units": "s", "long_name": "time"}),
                "y_line": (("y_line",), y_line, {"units": "1", "long_name": "height / channel width"})},
        attrs={"scene": scene_name(ds), "variant": variant, "resolution": int(err["resolution"]),
               "resolution_key": "ny", "peak_speed": peak, "peak_label": label, "nu": float(ds.attrs["nu"]),
               "width": width, "error_metric": err["error_metric"], "status": err.get("status", "")},
    )


def _channel_error(ds, cfg, scene):
    exact, peak, what, width, y0 = channel_reference(ds, cfg)
    profile, vertical = [], []
    times = np.asarray(ds["snapshot_time"].values, float)
    for k in np.flatnonzero(times > 0):
        f = snapshot_fields(ds, k)
        fluid = f["kind"] == 0
        ue = exact(f["y"][fluid] - y0, f["time"])
        err = float(np.sqrt(np.mean((f["u"][fluid] - ue) ** 2)) / peak)
        profile.append((f["time"], err))
        vertical.append(float(np.sqrt(np.mean(f["v"][fluid] ** 2)) / peak))
    return {
        "error": max(e for _, e in profile) if profile else np.nan,
        "profile_errors": profile,
        "vertical_velocity_rms": max(vertical) if vertical else np.nan,
        "error_metric": f"max over snapshots (t > 0) of the RMS deviation of u from the analytic "
                        f"start-up profile over fluid particles, relative to the {what}",
    }


def _cavity_error(ds, cfg):
    re = cfg.get("re")
    if re is None or float(re) not in GHIA_RE or int(float(re)) != float(re):
        raise ValueError(f"lid_driven_cavity: Ghia et al. (1982) data only for re in {GHIA_RE}, got {re!r}")
    re = int(float(re))
    g = ghia_table()
    xmin, xmax = float(ds.attrs["domain_xmin"]), float(ds.attrs["domain_xmax"])
    ymin, ymax = float(ds.attrs["domain_ymin"]), float(ds.attrs["domain_ymax"])
    gu = g[(g["y"] > 0) & (g["y"] < 1)]  # skip the wall end points
    gv = g[(g["x"] > 0) & (g["x"] < 1)]
    yq = ymin + gu["y"].to_numpy() * (ymax - ymin)
    xq = xmin + gv["x"].to_numpy() * (xmax - xmin)
    u_sph, _ = sph_interpolate(ds, -1, np.full_like(yq, 0.5 * (xmin + xmax)), yq)
    _, v_sph = sph_interpolate(ds, -1, xq, np.full_like(xq, 0.5 * (ymin + ymax)))
    u_ref = gu[f"u_re{re}"].to_numpy()
    v_ref = gv[f"v_re{re}"].to_numpy()
    dev = np.concatenate([u_sph - u_ref, v_sph - v_ref]) / LID_SPEED
    return {
        "error": float(np.sqrt(np.mean(dev ** 2))),
        "max_error": float(np.max(np.abs(dev))),
        "u_profile": {"y": gu["y"].tolist(), "u_sph": (u_sph / LID_SPEED).tolist(), "u_ghia": u_ref.tolist()},
        "v_profile": {"x": gv["x"].tolist(), "v_sph": (v_sph / LID_SPEED).tolist(), "v_ghia": v_ref.tolist()},
        "error_metric": f"RMS deviation from Ghia et al. (1982) Re={re} centreline velocities "
                        f"(u on x=0.5, v on y=0.5, final snapshot), relative to the lid speed",
    }


def cavity_centreline(ds, variant, n_line=101):
    """SPH centreline velocities of a cavity run over the lid speed: a dense line (kind "dense") and the points
    Ghia et al. (1982) tabulate, beside their values (kind "ghia"), as one DataFrame (line u_vertical: u on
    x = 1/2 against s = y; v_horizontal: v on y = 1/2 against s = x), for the figure and the table."""
    err = run_error(ds)
    xmin, xmax = float(ds.attrs["domain_xmin"]), float(ds.attrs["domain_xmax"])
    ymin, ymax = float(ds.attrs["domain_ymin"]), float(ds.attrs["domain_ymax"])
    s = np.linspace(0.0, 1.0, n_line)
    u_line, _ = sph_interpolate(ds, -1, np.full_like(s, 0.5 * (xmin + xmax)), ymin + s * (ymax - ymin))
    _, v_line = sph_interpolate(ds, -1, xmin + s * (xmax - xmin), np.full_like(s, 0.5 * (ymin + ymax)))
    rows = []
    for si, ui, vi in zip(s, u_line / LID_SPEED, v_line / LID_SPEED):
        rows.append({"line": "u_vertical", "kind": "dense", "s": si, "sph": ui, "ghia": np.nan})
        rows.append({"line": "v_horizontal", "kind": "dense", "s": si, "sph": vi, "ghia": np.nan})
    if "u_profile" in err:  # a stopped run has no comparison
        for si, a, b in zip(err["u_profile"]["y"], err["u_profile"]["u_sph"], err["u_profile"]["u_ghia"]):
            rows.append({"line": "u_vertical", "kind": "ghia", "s": si, "sph": a, "ghia": b})
        for si, a, b in zip(err["v_profile"]["x"], err["v_profile"]["v_sph"], err["v_profile"]["v_ghia"]):
            rows.append({"line": "v_horizontal", "kind": "ghia", "s": si, "sph": a, "ghia": b})
    df = pd.DataFrame(rows)
    df["re"] = float(scene_config(ds)["re"])
    df["time"] = float(ds["snapshot_time"].values[-1])
    df["variant"] = variant
    df["resolution"] = int(err["resolution"])
    df["status"] = err.get("status", "")
    return df


def run_error(ds):
    """Validation error of one run (dict), dispatching on ds.attrs['scene'].

    taylor_green: kinetic-energy decay rate vs 16 pi^2 nu, plus velocity_l2 at the final snapshot;
    couette / poiseuille: max relative L2 profile error over snapshots vs the start-up solutions;
    lid_driven_cavity: RMS deviation from Ghia et al. (1982) centrelines (re 100 or 1000 only).
    """
    cfg = scene_config(ds)
    scene = scene_name(ds)
    out = _common(ds, cfg)
    if is_stopped(ds.attrs.get("failure")):  # stopped by a guard: the file holds the last good state, no error
        at = stopped_at(ds)
        out.update(error=float("nan"), failure=str(ds.attrs["failure"]), stopped=True, stopped_at=at,
                   status=stop_status(ds.attrs["failure"], at), error_metric="run stopped by a guard")
        return out
    out.update(failure="", stopped=False, stopped_at=float("nan"), status="")
    if scene == "taylor_green":
        out.update(_taylor_green_error(ds, cfg))
    elif scene in ("couette", "poiseuille"):
        out.update(_channel_error(ds, cfg, scene))
    elif scene == "lid_driven_cavity":
        out.update(_cavity_error(ds, cfg))
    else:
        raise ValueError(f"run_error: no reference solution for scene {scene!r}")
    return out
