"""Validation of sphmix runs against analytic and published reference solutions.

Pure functions: arrays / ``xarray.Dataset`` in (netCDF layout of docs/interfaces.md), numbers / dicts /
pandas out. The only solver import is ``solver.kernels.kernel_w`` (lazily, for SPH interpolation).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import yaml
from scipy.spatial import cKDTree
from scipy.special import erfc

from .targets import is_stopped, meets, stop_status  # is_stopped, stop_status: defined there, exported here too

__all__ = [
    "taylor_green_velocity",
    "analytic_couette",
    "analytic_poiseuille",
    "ghia_table",
    "sph_interpolate",
    "run_error",
    "fit_order",
    "conservation_summary",
    "energy_ledger",
    "LEDGER_TERMS",
    "NON_PHYSICAL_TERMS",
    "non_physical_energy",
    "validation_table",
    "scene_config",
    "is_stopped",
    "stop_status",
]

GHIA_CSV = Path(__file__).resolve().parent / "data" / "ghia1982_cavity.csv"
LID_SPEED = 1.0  # lid_driven_cavity: lid speed 1 on the unit square (docs/interfaces.md)
GHIA_RE = (100, 1000)


# ----------------------------------------------------------------------------------------------------------
# Analytic solutions
# ----------------------------------------------------------------------------------------------------------
def taylor_green_velocity(x, y, t, nu):
    """Taylor-Green vortex on the unit periodic square, an exact Navier-Stokes solution.

    u = -cos(2 pi x) sin(2 pi y) e^{-8 pi^2 nu t},  v = sin(2 pi x) cos(2 pi y) e^{-8 pi^2 nu t};
    each component obeys u_t = nu lap(u), so the kinetic energy decays as e^{-16 pi^2 nu t}.
    """
    x, y, t = np.asarray(x, float), np.asarray(y, float), np.asarray(t, float)
    decay = np.exp(-8.0 * math.pi ** 2 * nu * t)
    k = 2.0 * math.pi
    u = -np.cos(k * x) * np.sin(k * y) * decay
    v = np.sin(k * x) * np.cos(k * y) * decay
    return u, v


def analytic_couette(y, t, nu, width, wall_speed, n_terms=200):
    """Start-up Couette flow (Morris, Fox & Zhu 1997, J. Comput. Phys. 136, Sec. 4).

    Fluid in 0 < y < L at rest at t = 0, wall y = 0 at rest, wall y = L moving at V0 for t > 0:
        u = V0 y/L + sum_{n=1}^{N} 2 V0 (-1)^n / (n pi) sin(n pi y/L) exp(-nu n^2 pi^2 t / L^2).
    At t = 0 the series is the sine series of -V0 y/L (u = 0); as t -> inf u -> V0 y/L.
    Where the N-term Fourier series has not converged (N^2 pi^2 nu t/L^2 < 36, i.e. very early times) the
    equivalent method-of-images form is used instead, which converges fast at small t:
        u = V0 sum_{k>=0} [erfc(((2k+1)L - y)/(2 sqrt(nu t))) - erfc(((2k+1)L + y)/(2 sqrt(nu t)))].
    y and t broadcast against each other.
    """
    y, t = np.broadcast_arrays(np.asarray(y, float), np.asarray(t, float))
    L, V0 = float(width), float(wall_speed)
    tau = nu * t / L ** 2
    out = np.empty(y.shape)
    n = np.arange(1, int(n_terms) + 1, dtype=float)
    use_series = tau * (n_terms * math.pi) ** 2 >= 36.0
    use_images = (~use_series) & (t > 0)
    at_rest = (~use_series) & (t <= 0)
    if np.any(use_series):
        ys, ts = y[use_series], tau[use_series]
        modes = (2.0 * V0 * (-1.0) ** n / (n * math.pi)
                 * np.sin(np.multiply.outer(ys / L, n * math.pi))
                 * np.exp(-np.multiply.outer(ts, (n * math.pi) ** 2)))
        out[use_series] = V0 * ys / L + modes.sum(axis=-1)
    if np.any(use_images):
        yi = y[use_images]
        delta = 2.0 * np.sqrt(nu * t[use_images])
        n_images = int(np.ceil(3.0 * delta.max() / L)) + 3  # erfc(6) ~ 2e-17
        acc = np.zeros(yi.shape)
        for k in range(n_images):
            acc += erfc(((2 * k + 1) * L - yi) / delta) - erfc(((2 * k + 1) * L + yi) / delta)
        out[use_images] = V0 * acc
    if np.any(at_rest):  # initial condition: fluid at rest, only the moving wall itself at V0
        out[at_rest] = np.where(y[at_rest] >= L, V0, 0.0)
    return out


def analytic_poiseuille(y, t, nu, width, body_force, n_terms=200):
    """Start-up plane Poiseuille flow driven by a body force F (Morris, Fox & Zhu 1997, Sec. 4).

    Fluid in 0 < y < L at rest at t = 0, both walls at rest, F in +x. Solves u_t = nu u_yy + F:
        u = F y (L - y)/(2 nu) - sum_{n odd} 4 F L^2/(nu pi^3 n^3) sin(n pi y/L) exp(-n^2 pi^2 nu t/L^2),
    with the sum over the first ``n_terms`` odd n. The steady peak (y = L/2) is F L^2/(8 nu).
    y and t broadcast against each other.
    """
    y, t = np.broadcast_arrays(np.asarray(y, float), np.asarray(t, float))
    L, F = float(width), float(body_force)
    n = 2.0 * np.arange(int(n_terms), dtype=float) + 1.0
    modes = (4.0 * F * L ** 2 / (nu * math.pi ** 3 * n ** 3)
             * np.sin(np.multiply.outer(y / L, n * math.pi))
             * np.exp(-np.multiply.outer(nu * t / L ** 2, (n * math.pi) ** 2)))
    return F * y * (L - y) / (2.0 * nu) - modes.sum(axis=-1)


def ghia_table():
    """Ghia, Ghia & Shin (1982) cavity centreline velocities (Tables I, II) as a DataFrame.

    Columns y, u_re100, u_re1000 (u on x = 0.5) and x, v_re100, v_re1000 (v on y = 0.5); 17 rows.
    """
    return pd.read_csv(GHIA_CSV, comment="#")


# ----------------------------------------------------------------------------------------------------------
# Dataset helpers
# ----------------------------------------------------------------------------------------------------------
def scene_config(ds):
    """The resolved scene configuration of a run: ``yaml.safe_load(ds.attrs['config'])``."""
    cfg = yaml.safe_load(ds.attrs["config"]) or {}
    if not isinstance(cfg, dict):
        raise ValueError("ds.attrs['config'] is not a YAML mapping")
    return cfg


def _scene(ds):
    return str(ds.attrs.get("scene", scene_config(ds).get("scene")))


def _snapshot_fields(ds, snapshot):
    """numpy arrays x, y, u, v, rho, kind and the time of one snapshot (negative index allowed)."""
    snap = ds.isel(snapshot=int(snapshot))
    out = {k: np.asarray(snap[k].values, float) for k in ("x", "y", "u", "v", "rho")}
    out["kind"] = np.asarray(ds["kind"].values).astype(int)
    out["time"] = float(snap["snapshot_time"].values)
    return out


def _kernel_for(ds):
    """W(r, h) callable of the run's kernel (config keys kernel, q0) from solver.kernels.kernel_w."""
    from solver.kernels import kernel_w  # lazy: analysis works without the solver for everything else

    cfg = scene_config(ds)
    name = cfg.get("kernel", "cubic_spline")
    q0 = float(cfg.get("q0") or 1.0)
    return lambda r, h: kernel_w(name, r, h, q0=q0)


def _kernel_support(ds):
    """The run's kernel support in units of h (solver.kernels.KERNEL_SUPPORT: 2, or 3 for the quintic spline)."""
    from solver.kernels import KERNEL_SUPPORT  # lazy, as _kernel_for

    return KERNEL_SUPPORT.get(scene_config(ds).get("kernel", "cubic_spline"), 2.0)


def _periodic_images(px, py, values, ds, reach):
    """Append periodic images of particles within ``reach`` of a periodic edge of the fluid region."""
    for axis, flag in ((0, "periodic_x"), (1, "periodic_y")):
        if not int(ds.attrs.get(flag, 0)):
            continue
        lo = float(ds.attrs["domain_xmin" if axis == 0 else "domain_ymin"])
        hi = float(ds.attrs["domain_xmax" if axis == 0 else "domain_ymax"])
        period = hi - lo
        coord = px if axis == 0 else py
        near_lo = coord < lo + reach
        near_hi = coord > hi - reach
        shifted = []
        for mask, shift in ((near_lo, period), (near_hi, -period)):
            sx = px[mask] + (shift if axis == 0 else 0.0)
            sy = py[mask] + (shift if axis == 1 else 0.0)
            shifted.append((sx, sy, [val[mask] for val in values]))
        px = np.concatenate([px] + [s[0] for s in shifted])
        py = np.concatenate([py] + [s[1] for s in shifted])
        values = [np.concatenate([val] + [s[2][i] for s in shifted]) for i, val in enumerate(values)]
    return px, py, values


def sph_interpolate(ds, snapshot, xq, yq, kernel=None):
    """Shepard-corrected SPH interpolation of u, v at query points from one snapshot (thesis Eq. 2.3.2).

    A(r) = sum_b V_b A_b W(r - r_b, h) / sum_b V_b W(r - r_b, h),  V_b = m/rho_b,
    over all particles (fluid and wall; wall particles carry the wall velocity) within the kernel support (2h; 3h
    for the quintic spline; 2h for a given ``kernel`` callable), found with a
    cKDTree; periodic images are added for periodic_x / periodic_y. All particles have one mass, which
    cancels. (Eq. 2.3.2 as printed divides by sum_b W; dividing by sum_b V_b W is the dimensionally
    consistent Shepard form and the same on a uniform lattice.) ``kernel``: optional W(r, h) callable;
    default is solver.kernels.kernel_w with the run's kernel and q0. Points with no neighbour give NaN.
    """
    xq = np.atleast_1d(np.asarray(xq, float))
    yq = np.atleast_1d(np.asarray(yq, float))
    xq, yq = np.broadcast_arrays(xq, yq)
    shape = xq.shape
    h = float(ds.attrs["h"])
    support = 2.0
    if kernel is None:
        kernel, support = _kernel_for(ds), _kernel_support(ds)
    f = _snapshot_fields(ds, snapshot)
    rho = f["rho"]
    rho_ref = float(ds.attrs.get("rho_ref", np.nanmean(rho[np.isfinite(rho) & (rho > 0)])))
    rho = np.where(np.isfinite(rho) & (rho > 0), rho, rho_ref)
    reach = support * h
    px, py, (pu, pv, prho) = _periodic_images(f["x"], f["y"], [f["u"], f["v"], rho], ds, reach)
    particles = cKDTree(np.column_stack([px, py]))
    queries = cKDTree(np.column_stack([xq.ravel(), yq.ravel()]))
    pairs = queries.sparse_distance_matrix(particles, reach, output_type="ndarray")
    qi, pj, r = pairs["i"], pairs["j"], pairs["v"]
    w = np.asarray(kernel(r, h), float) / prho[pj]
    n = xq.size
    den = np.bincount(qi, weights=w, minlength=n)
    num_u = np.bincount(qi, weights=w * pu[pj], minlength=n)
    num_v = np.bincount(qi, weights=w * pv[pj], minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(den > 0, num_u / den, np.nan)
        v = np.where(den > 0, num_v / den, np.nan)
    return u.reshape(shape), v.reshape(shape)


# ----------------------------------------------------------------------------------------------------------
# Errors per scene
# ----------------------------------------------------------------------------------------------------------
def _common(ds, cfg):
    scene = _scene(ds)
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
    f = _snapshot_fields(ds, -1)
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
    scene = _scene(ds)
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
        attrs={"scene": _scene(ds), "variant": variant, "resolution": int(err["resolution"]),
               "resolution_key": "ny", "peak_speed": peak, "peak_label": label, "nu": float(ds.attrs["nu"]),
               "width": width, "error_metric": err["error_metric"], "status": err.get("status", "")},
    )


def _channel_error(ds, cfg, scene):
    exact, peak, what, width, y0 = channel_reference(ds, cfg)
    profile, vertical = [], []
    times = np.asarray(ds["snapshot_time"].values, float)
    for k in np.flatnonzero(times > 0):
        f = _snapshot_fields(ds, k)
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


def _stopped_at(ds):
    for name in ("failed_time",):
        if name in ds.attrs:
            return float(ds.attrs[name])
    times = [float(np.asarray(ds[v].values, float)[-1]) for v in ("snapshot_time", "time")
             if v in ds and np.asarray(ds[v].values).size]
    return max(times) if times else float("nan")


def run_error(ds):
    """Validation error of one run (dict), dispatching on ds.attrs['scene'].

    taylor_green: kinetic-energy decay rate vs 16 pi^2 nu, plus velocity_l2 at the final snapshot;
    couette / poiseuille: max relative L2 profile error over snapshots vs the start-up solutions;
    lid_driven_cavity: RMS deviation from Ghia et al. (1982) centrelines (re 100 or 1000 only).
    """
    cfg = scene_config(ds)
    scene = _scene(ds)
    out = _common(ds, cfg)
    if is_stopped(ds.attrs.get("failure")):  # stopped by a guard: the file holds the last good state, no error
        at = _stopped_at(ds)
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


# ----------------------------------------------------------------------------------------------------------
# Convergence, conservation, tables
# ----------------------------------------------------------------------------------------------------------
def fit_order(resolution, error):
    """Least-squares fit of error = C * resolution^(-p) in log-log; returns (p, C).

    Uses the finite, positive pairs; NaN, NaN with fewer than two distinct resolutions.
    """
    n = np.asarray(resolution, float).ravel()
    e = np.asarray(error, float).ravel()
    ok = np.isfinite(n) & np.isfinite(e) & (n > 0) & (e > 0)
    n, e = n[ok], e[ok]
    if n.size < 2 or np.unique(n).size < 2:
        return float("nan"), float("nan")
    slope, intercept = np.polyfit(np.log(n), np.log(e), 1)
    return float(-slope), float(math.exp(intercept))


def _stopped_rows(df):
    if "failure" not in df.columns:
        return pd.Series(False, index=df.index)
    return df["failure"].map(is_stopped).astype(bool)


def fit_orders(errors):
    """Per (scene, variant) of the error table: convergence order p of error ~ C n^-p (fit_order).

    Runs a guard stopped have no error and are left out of the fit; column ``stopped`` lists them
    ("n = 50 stopped at t = …: cause"), ``finest_status`` is the stop of the finest run ('' if it finished)."""
    def status(r):
        return stop_status(r.get("failure"), r.get("stopped_at"))

    rows = []
    for (scene, variant), sub in errors.groupby(["scene", "variant"], sort=False):
        sub = sub.sort_values("resolution")
        stop = _stopped_rows(sub)
        ok = sub[~stop]
        p, c = fit_order(ok["resolution"].to_numpy(float), pd.to_numeric(ok["error"], errors="coerce").to_numpy(float))
        stopped = "; ".join(f"n = {int(r['resolution'])} {status(r)}" for _, r in sub[stop].iterrows())
        rows.append({"scene": scene, "variant": variant, "order": p, "C": c, "n_runs": len(sub),
                     "resolution_min": int(sub["resolution"].min()), "resolution_max": int(sub["resolution"].max()),
                     "error_at_finest": float(pd.to_numeric(sub["error"], errors="coerce").iloc[-1]),
                     "stopped": stopped, "finest_status": status(sub.iloc[-1])})
    return pd.DataFrame(rows, columns=["scene", "variant", "order", "C", "n_runs", "resolution_min",
                                       "resolution_max", "error_at_finest", "stopped", "finest_status"])


def _drift(series, reference):
    series = np.asarray(series, float)
    if series.size == 0:
        return float("nan")
    dev = np.max(np.abs(series - series[0]))
    return float(dev / reference) if reference > 0 else (0.0 if dev == 0 else float("inf"))


def conservation_summary(ds):
    """Conservation diagnostics of one run from its time series.

    momentum_{x,y}_drift = max_t |P(t) - P(0)| / (M U), M = mean_density(0) x fluid-region area,
    U = velocity_scale; mechanical_energy_drift = max_t |E(t) - E(0)| / E(0) for E = kinetic + elastic;
    total_energy_drift likewise for total_energy (should be ~0: thesis Sec. 2.9, Eq. 2.9.3).
    When E(0) = 0 (flows started from rest) the energy drifts are relative to max_t |E(t)| instead.
    """
    area = ((float(ds.attrs["domain_xmax"]) - float(ds.attrs["domain_xmin"]))
            * (float(ds.attrs["domain_ymax"]) - float(ds.attrs["domain_ymin"])))
    mass = float(np.asarray(ds["mean_density"].values, float)[0]) * area
    scale = float(ds.attrs.get("velocity_scale", 1.0))
    out = {"scene": _scene(ds), "mass": mass,
           "momentum_x_drift": _drift(ds["momentum_x"].values, mass * scale),
           "momentum_y_drift": _drift(ds["momentum_y"].values, mass * scale)}
    for key, series in (("mechanical_energy_drift",
                         np.asarray(ds["kinetic_energy"].values, float)
                         + np.asarray(ds["elastic_energy"].values, float)),
                        ("total_energy_drift", np.asarray(ds["total_energy"].values, float))):
        ref = abs(series[0]) if series.size and series[0] != 0 else np.max(np.abs(series), initial=0.0)
        out[key] = _drift(series, ref)
    return out


LEDGER_TERMS = ("viscous_energy", "external_energy", "wall_energy", "anticlump_energy", "shifting_energy",
                "smoothing_energy", "boundary_energy")


NON_PHYSICAL_TERMS = ("shifting_energy", "smoothing_energy")


def non_physical_energy(ds):
    """The largest energy the run's non-physical terms moved at any time: max_t |shifting_energy(t)| plus
    max_t |smoothing_energy(t)| (cumulative work of the shift and of any density fix, which no physical term of
    the thesis' equations does; a sink that a later source cancels still counts). 0 for a run without them."""
    total = 0.0
    for term in NON_PHYSICAL_TERMS:
        if term in ds and ds[term].size:
            total += float(np.nanmax(np.abs(np.asarray(ds[term].values, float))))
    return total


def energy_ledger(ds, tolerance=1e-3):
    """The energy ledger of one run (thesis Sec. 2.9) relative to its energy scale.

    The scale is the largest kinetic energy, or for a forced run (a `forcing_energy` series) the larger of that and
    the forcing's input E_F(t_end): the energy that passed through the run, whose time-discretisation error the
    residual is (the thesis' own criterion for its forced runs: under 0.1 % of the forcing input, Fig. 6.5). A run
    driven by moving walls (a lid, the twin-cam mixer's cams, which feed in ~100 times the fluid's kinetic energy per
    revolution) is scaled likewise by the work its walls did, max |wall_energy| + max |boundary_energy|.
    residual_rel = max_t |energy_residual(t)| / scale, where energy_residual = total_energy(t) -
    total_energy(0) and total_energy = kinetic + elastic + viscous + smoothing - external - wall - anticlump -
    shifting (runs without the variable: total_energy - total_energy(0)); final_residual_rel is its value at
    t_end. Each booked term (LEDGER_TERMS, cumulative work) and the kinetic and elastic energies are given at t_end
    over max KE as <term>_rel (nan when the run does not have it); non_physical_rel is non_physical_energy over the
    same scale. within_tolerance: residual_rel <= tolerance.
    A run with no kinetic energy at all has nan ratios.
    """
    time = np.asarray(ds["time"].values, float)
    ke = np.asarray(ds["kinetic_energy"].values, float)
    ke_max = float(np.nanmax(ke)) if ke.size else float("nan")
    if "energy_residual" in ds:
        res = np.asarray(ds["energy_residual"].values, float)
    else:
        tot = np.asarray(ds["total_energy"].values, float)
        res = tot - tot[0]
    if "forcing_energy" in ds and ds["forcing_energy"].size:
        ke_max = max(ke_max, float(np.asarray(ds["forcing_energy"].values, float)[-1]))
    wall_work = sum(float(np.max(np.abs(np.asarray(ds[k].values, float)))) for k in ("wall_energy", "boundary_energy")
                    if k in ds and ds[k].size)
    ke_max = max(ke_max, wall_work)  # walls that drive the run: their work passed through it
    scale = ke_max if np.isfinite(ke_max) and ke_max > 0 else float("nan")
    out = {"t_end": float(time[-1]) if time.size else float("nan"), "max_kinetic_energy": float(np.nanmax(ke)),
           "energy_scale": scale,
           "residual_rel": float(np.nanmax(np.abs(res)) / scale) if res.size else float("nan"),
           "final_residual_rel": float(res[-1] / scale) if res.size else float("nan"),
           "kinetic_energy_rel": float(ke[-1] / scale) if ke.size else float("nan"),
           "elastic_energy_rel": float(np.asarray(ds["elastic_energy"].values, float)[-1] / scale)
           if "elastic_energy" in ds else float("nan")}
    for term in LEDGER_TERMS:
        out[f"{term}_rel"] = (float(np.asarray(ds[term].values, float)[-1] / scale) if term in ds
                              else float("nan"))
    out["non_physical_rel"] = non_physical_energy(ds) / scale
    out["tolerance"] = float(tolerance)
    out["within_tolerance"] = meets(out["residual_rel"], tolerance)
    out["failure"] = str(ds.attrs.get("failure", ""))
    out["stopped"] = is_stopped(out["failure"])
    out["stopped_at"] = _stopped_at(ds) if out["stopped"] else float("nan")
    out["status"] = stop_status(out["failure"], out["stopped_at"])
    if out["stopped"]:  # a stopped run never passes: its ledger ends where the guard stopped it
        out["within_tolerance"] = False
    return out


def plain(value):
    """numpy scalars and nested lists / dicts of them as plain Python, for JSON."""
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [plain(x) for x in value]
    if isinstance(value, dict):
        return {k: plain(x) for k, x in value.items()}
    return value


DETAIL_KEYS = ("path", "scene", "variant", "resolution", "status", "stopped_at")


def split_details(table):
    """The validation table split into its scalar columns (a DataFrame for the CSV, the columns everyone reads
    first) and the per-run extras that are lists or dicts (profile errors, centreline samples), one dict per run
    with DETAIL_KEYS, for the JSON. Returns (scalar, details, extra_column_names)."""
    extras = [c for c in table.columns if table[c].map(lambda v: isinstance(v, (list, tuple, dict))).any()]
    details = []
    for _, row in table.iterrows():
        d = {k: row[k] for k in DETAIL_KEYS if k in table.columns}
        d["resolution"] = int(row["resolution"])
        for c in extras:
            v = row[c]
            d[c] = v if isinstance(v, (list, tuple, dict)) else None
        details.append(plain(d))
    scalar = table.drop(columns=extras)
    front = ["scene", "variant", "resolution", "error", "wall_time_s"]
    scalar = scalar[front + [c for c in scalar.columns if c not in front]]
    return scalar, details, extras


_SORT = ["scene", "kernel", "q0", "h_over_dp", "viscosity", "density", "variant", "re", "resolution"]


def validation_table(paths):
    """run_error of every netCDF path (opened with xarray, closed after) as a DataFrame, one row per run,
    sorted by scene, kernel / variant settings and resolution; column ``path`` holds the file."""
    import xarray as xr

    if isinstance(paths, (str, Path)):
        paths = [paths]
    rows = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            ds.load()
            row = run_error(ds)
        row["path"] = str(p)
        rows.append(row)
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    keys = [k for k in _SORT if k in df.columns]
    order = pd.DataFrame({k: _sort_key(df[k]) for k in keys}).sort_values(keys, kind="stable").index
    return df.loc[order].reset_index(drop=True)


def _sort_key(col):
    """Numeric sort key if every present value is a number, else the string form ('' for missing)."""
    num = pd.to_numeric(col, errors="coerce")
    if num.notna().sum() == col.notna().sum():
        return num.astype(float).fillna(-np.inf)
    return col.map(lambda v: "" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v))
