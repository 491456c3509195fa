"""SPH against the spectral reference started from the SAME initial field (thesis Chapter 5, no-slip box).

Decaying 2D turbulence in [-1, 1]^2 (Re = 1500): a field file (``sphmix field``) starts both an SPH run
(``decaying_box`` with ``initial_field``) and the Legendre-Galerkin solver (solver/spectral.py ``run``), so
the SPH curves can be compared with a converged answer run by run instead of ensemble against ensemble.
Pure functions (xarray / pandas / numpy / scipy in, xarray / pandas out); no import of reports or workflow,
and none of the solver.

* ``spectral_series``: the spectral file's E/E(0), <k^2> = Z/E in integer wavenumbers and L~ on ``time``,
  and <k^2> at its snapshot times.
* ``sph_series``: the SPH file's E/E(0) and L~ (continuum moment of inertia, as the spectral L~) on ``time``;
  per snapshot E/E(0), the enstrophy, the thesis' <k^2> = Z/E, the resolved <k^2> = Z / E_filtered and the
  noise fraction 1 - E_filtered / E (below).
* ``relative_errors``, ``observed_order``: y / y_ref - 1 at chosen times; the observed convergence order p
  of err ~ C n^-p in the particles per side n.
* ``comparison_table`` (one row per SPH run: errors at chosen times, angular momentum gap, density error,
  energy ledger, cost) and ``order_table`` (observed orders per option); ``same_field_summary`` bundles them.

The sub-kernel noise artefact of <k^2> = Z / E. The least-squares vorticity (Eq. 5.3.1,
analysis.turbulence.vorticity) fits one velocity gradient to all the neighbours within R = radius_factor * h:
it is a filter at the kernel scale, and velocity disorder between neighbouring particles (particle noise, the
sub-kernel part of the field) barely reaches it: white noise of variance s^2 per component gives a fitted
gradient of variance s^2 / sum_b x_b^2 (x_b the neighbour offsets, sum ~ N R^2 / 4 for N neighbours), i.e.
enstrophy at an effective wavenumber ~ 2 / (R sqrt N), far below the noise's own ~ 1 / dp. The kinetic energy
E = 1/2 sum m |v|^2 keeps the full energy of that noise. So Z / E falls as noise accumulates (by about the
noise energy fraction f when the resolved <k^2> is well above the noise's effective one), and the measured
<k^2>(t) can decay too fast, stall, or even appear to grow when the noise fraction changes, for reasons that
have nothing to do with the cascade. Comparing like with like: E_filtered is the kinetic energy of the
velocity filtered at the same scale,

    u_bar_a = sum_b V_b u_b W(|r_a - r_b|) / sum_b V_b W(|r_a - r_b|),   V_b = m_b / rho_b,

over the FLUID particles b within R (a included), and k2_resolved = Z / E_filtered. W is the Wendland C2
kernel (thesis 2.4.6) stretched to the radius R, W(s) ~ (1 - s)^4 (1 + 4 s), s = r / R, which is
solver.kernels' wendland_c2 for radius_factor 2 (its constant cancels in the ratio).
noise_fraction = 1 - E_filtered / E is the energy fraction the filter removes: the noise energy (less the
~ 1 / N_eff of it that a weighted mean over the neighbours keeps) plus the small loss of the resolved modes.

What is and is not corrected, for a mode of wavenumber k with kR << 1 (to second order): the least-squares
gradient over a full disk of radius R scales the mode's gradient by 1 - (kR)^2/12, so Z by (1 - (kR)^2/12)^2;
the filter, of second moment <r^2>_W = 5 R^2 / 36, scales its velocity by 1 - 5 (kR)^2/144, so E by
(1 - 5 (kR)^2/144)^2 (a 2.3 % loss for k = pi sqrt 2, R = 2h = 3.9 dp, n = 60). So for a resolved field
raw k2 ~ (1 - (kR)^2/6) <k^2> and k2_resolved ~ (1 - 0.097 (kR)^2) <k^2>. What the filter does NOT remove is
the noise's own enstrophy above: it raises Z by the fraction ~ f / (<k^2> sum_b x_b^2) (physical k^2), about
f / 4 for that field at n = 60, in both measures; k2_resolved is biased high by about that fraction, raw k2
low by f less it. Fluid particles whose fit is one-sided (no particles beyond them) get a several times
larger noise gradient; a run's wall particles carry the wall velocity without noise, so its fits are full.
Energies here are volume weighted, 1/2 sum V |v|^2 (per unit density, as Z and the spectral E), so
k2 = Z / E (L^2 / pi^2) is analysis.turbulence.mean_squared_wavenumber exactly.

Units: integer wavenumbers, <k^2> = (Z / E) L^2 / pi^2 with the half width L = 1 (both solvers);
L~ = L / sqrt(2 E I) with the continuum I = 8 rho / 3 (SPH, rho = rho_ref) or 8 / 3 (spectral, per unit
density), so a rigid rotation scores 1 in both (analysis.turbulence's module docstring, Section 5.4).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import xarray as xr
from scipy.spatial import cKDTree

from .turbulence import box_geometry, normalised_angular_momentum, snapshot_integrals, square_moment_of_inertia

__all__ = ["spectral_series", "sph_series", "filtered_velocity", "relative_errors", "observed_order",
           "comparison_table", "order_table", "same_field_summary", "TIME_TOL"]

TIME_TOL = 1e-6  # a snapshot "is at" a requested time when within this of it


def _label(t):
    return f"{float(t):g}"


# ----------------------------------------------------------------------------------------------------------
# Series of one run
# ----------------------------------------------------------------------------------------------------------
def spectral_series(ds):
    """E/E(0), <k^2> and L~ of a spectral run file (solver/spectral.py ``run``) as an xarray.Dataset.

    On ``time``: energy_norm = E / E(0); k2 = Z / E / pi^2 (integer wavenumbers, L = 1; the file's k2);
    L_tilde = L / sqrt(2 E 8/3) (the file's). On ``snapshot`` (coordinate snapshot_time): snap_k2, the same
    k2 at the snapshot times (linear interpolation of the series; the snapshots are on steps, so exact).
    Attributes: n_modes, nu, dt, steps, wall_seconds, t_end (when the file has them).
    """
    t = np.asarray(ds["time"].values, float)
    e = np.asarray(ds["energy"].values, float)
    if "enstrophy" in ds:
        k2 = np.asarray(ds["enstrophy"].values, float) / e / math.pi ** 2
    else:
        k2 = np.asarray(ds["k2"].values, float)
    st = np.asarray(ds["snapshot_time"].values, float) if "snapshot_time" in ds.coords else np.empty(0)
    out = xr.Dataset({"energy_norm": ("time", e / e[0]), "k2": ("time", k2),
                      "L_tilde": ("time", np.asarray(ds["L_tilde"].values, float)),
                      "snap_k2": ("snapshot", np.interp(st, t, k2))},
                     coords={"time": t, "snapshot_time": ("snapshot", st)})
    out["energy_norm"].attrs["long_name"] = "E(t)/E(0)"
    out["k2"].attrs["long_name"] = "<k^2> = Z / E in integer wavenumbers (5.6.2)"
    out["L_tilde"].attrs["long_name"] = "L / sqrt(2 E I), I = 8/3"
    out["snap_k2"].attrs["long_name"] = "k2 at the snapshot times"
    out.attrs.update({k: ds.attrs[k] for k in ("n_modes", "nu", "dt", "steps", "wall_seconds", "t_end")
                      if k in ds.attrs})
    out.attrs["solver"] = "spectral"
    return out


def filtered_velocity(x, y, u, v, vol, radius):
    """Kernel-filtered velocity u_bar_a = sum_b V_b u_b W_ab / sum_b V_b W_ab (module docstring).

    Sums over the given particles b within ``radius`` of a (a itself included, W(0) = 1), with the Wendland C2
    shape W(s) = (1 - s)^4 (1 + 4 s), s = r / radius (unnormalised: the constant cancels). Pass the fluid
    particles only. Returns (u_bar, v_bar).
    """
    x, y, u, v = (np.asarray(a, float).ravel() for a in (x, y, u, v))
    vol = np.broadcast_to(np.asarray(vol, float).ravel(), x.shape)
    n = x.size
    pairs = cKDTree(np.column_stack([x, y])).query_pairs(float(radius), output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    s = np.hypot(x[i] - x[j], y[i] - y[j]) / float(radius)
    w = (1.0 - s) ** 4 * (1.0 + 4.0 * s)

    def smooth(a):  # sum_b V_b a_b W_ab, both members of every pair, plus the particle itself
        return (vol * a + np.bincount(i, weights=w * vol[j] * a[j], minlength=n)
                + np.bincount(j, weights=w * vol[i] * a[i], minlength=n))

    norm = smooth(np.ones(n))
    return smooth(u) / norm, smooth(v) / norm


def sph_series(ds, radius_factor=2.0):
    """E/E(0), L~ and the snapshot <k^2> (raw and resolved) of one SPH decaying-box run, as an xarray.Dataset.

    On ``time`` (the diagnostics): energy_norm = KE / KE(0); L_tilde = L / sqrt(2 KE I) with the continuum
    I = rho_ref 8/3 of [-1, 1]^2 (square_moment_of_inertia), comparable with the spectral L~.
    On ``snapshot`` (coordinate snapshot_time): snap_energy_norm (particle E / E(first snapshot)), enstrophy
    (Z = 1/2 sum V omega^2, least-squares vorticity over radius_factor * h, walls in the fit, as
    analysis.turbulence.snapshot_integrals), k2 (the thesis' Z / E in integer wavenumbers), energy_filtered
    (1/2 sum V |u_bar|^2 of the Wendland-C2 filtered fluid velocity over radius_factor * h, per unit density),
    k2_resolved (Z / E_filtered, same units) and noise_fraction (1 - E_filtered / E, E = 1/2 sum V |v|^2);
    the module docstring says why k2_resolved is the one to compare.
    Attributes: n, method, kernel, h_over_dp (from the config), dp, h, t_end, radius_factor, filter.
    """
    _, half, rho_ref, h, dp = box_geometry(ds)
    t = np.asarray(ds["time"].values, float)
    ke = np.asarray(ds["kinetic_energy"].values, float)
    lam = np.asarray(ds["angular_momentum"].values, float)
    l_tilde = normalised_angular_momentum(lam, ke, square_moment_of_inertia(half, rho_ref))

    snaps = snapshot_integrals(ds, radius_factor=radius_factor)  # energy_norm, enstrophy, k2 (vorticity 5.3.1)
    fluid = np.asarray(ds["kind"].values).astype(int) == 0
    m = rho_ref * dp * dp
    e_raw, e_filt = [], []
    for s in range(ds.sizes["snapshot"]):
        snap = ds.isel(snapshot=s)
        x, y, u, v, rho = (np.asarray(snap[k].values, float)[fluid] for k in ("x", "y", "u", "v", "rho"))
        vol = m / rho
        ub, vb = filtered_velocity(x, y, u, v, vol, radius_factor * h)
        e_raw.append(0.5 * float(np.sum(vol * (u * u + v * v))))
        e_filt.append(0.5 * float(np.sum(vol * (ub * ub + vb * vb))))
    e_raw, e_filt = np.asarray(e_raw), np.asarray(e_filt)
    z = np.asarray(snaps["enstrophy"].values, float)
    to_int = half * half / math.pi ** 2  # physical -> integer wavenumbers squared
    with np.errstate(divide="ignore", invalid="ignore"):
        k2_res = z / e_filt * to_int
        noise = 1.0 - e_filt / e_raw

    out = xr.Dataset({"energy_norm": ("time", ke / ke[0]), "L_tilde": ("time", np.asarray(l_tilde, float)),
                      "snap_energy_norm": ("snapshot", snaps["energy_norm"].values),
                      "enstrophy": ("snapshot", z), "k2": ("snapshot", snaps["k2"].values),
                      "energy_filtered": ("snapshot", e_filt), "k2_resolved": ("snapshot", k2_res),
                      "noise_fraction": ("snapshot", noise)},
                     coords={"time": t, "snapshot_time": ("snapshot", snaps["snapshot_time"].values)})
    out["energy_norm"].attrs["long_name"] = "KE(t)/KE(0) (diagnostics)"
    out["L_tilde"].attrs["long_name"] = "L / sqrt(2 KE I), I = 8 rho_ref / 3 (continuum)"
    out["snap_energy_norm"].attrs["long_name"] = "E / E(first snapshot) of the snapshot particles"
    out["enstrophy"].attrs["long_name"] = "Z = 1/2 sum V omega^2 (least-squares vorticity 5.3.1)"
    out["k2"].attrs["long_name"] = "<k^2> = Z / E in integer wavenumbers (thesis 5.6.2)"
    out["energy_filtered"].attrs["long_name"] = "1/2 sum V |u_bar|^2, u_bar Wendland-C2 filtered (radius_factor h)"
    out["k2_resolved"].attrs["long_name"] = "Z / E_filtered in integer wavenumbers"
    out["noise_fraction"].attrs["long_name"] = "1 - E_filtered / E"
    cfg = _config(ds)
    out.attrs.update(solver="sph", n=int(cfg.get("n", round(2 * half / dp))), method=str(cfg.get("method", "")),
                     kernel=str(cfg.get("kernel", "")), h_over_dp=float(cfg.get("h_over_dp", h / dp)), dp=dp, h=h,
                     t_end=float(t[-1]), radius_factor=float(radius_factor),
                     filter="Wendland C2 (1-s)^4 (1+4s), s = r / (radius_factor h), fluid only, Shepard")
    return out


def _config(ds):
    import yaml

    try:
        cfg = yaml.safe_load(ds.attrs.get("config") or "") or {}
    except yaml.YAMLError:
        cfg = {}
    return cfg if isinstance(cfg, dict) else {}


# ----------------------------------------------------------------------------------------------------------
# Errors and orders
# ----------------------------------------------------------------------------------------------------------
def _interp_inside(t, y, times):
    """Linear interpolation of y(t) at ``times``; nan outside [t0, t1] (to a relative 1e-9)."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    times = np.asarray(times, float)
    order = np.argsort(t)
    t, y = t[order], y[order]
    tol = 1e-9 * max(1.0, abs(t[-1]))
    inside = (times >= t[0] - tol) & (times <= t[-1] + tol)
    out = np.interp(np.clip(times, t[0], t[-1]), t, y)
    return np.where(inside, out, np.nan)


def relative_errors(t, y, t_ref, y_ref, times):
    """{time: y(time) / y_ref(time) - 1}: both series interpolated linearly; nan outside either's time range."""
    times = [float(x) for x in np.atleast_1d(times)]
    a = _interp_inside(t, y, times)
    b = _interp_inside(t_ref, y_ref, times)
    with np.errstate(divide="ignore", invalid="ignore"):
        err = a / b - 1.0
    return {tt: float(e) for tt, e in zip(times, err)}


def observed_order(ns, errors):
    """(p, C) of the least-squares fit log|err| = log C - p log n over the finite, nonzero errors.

    p is the observed convergence order in n (particles per side): |err| ~ C n^-p, so doubling n divides the
    error by 2^p. Signs are dropped (an error that changes sign between resolutions is still fitted by its
    size). (nan, nan) when fewer than two usable entries or fewer than two distinct n remain.
    """
    n = np.asarray(ns, float).ravel()
    e = np.abs(np.asarray(errors, float).ravel())
    ok = np.isfinite(n) & (n > 0) & np.isfinite(e) & (e > 0)
    if np.count_nonzero(ok) < 2 or np.unique(n[ok]).size < 2:
        return math.nan, math.nan
    slope, intercept = np.polyfit(np.log(n[ok]), np.log(e[ok]), 1)
    return float(-slope), float(math.exp(intercept))


# ----------------------------------------------------------------------------------------------------------
# Tables
# ----------------------------------------------------------------------------------------------------------
def _max_gap(t, y, t_ref, y_ref):
    """max |y - y_ref| over the common time range, both interpolated onto the union of their samples there."""
    t, t_ref = np.asarray(t, float), np.asarray(t_ref, float)
    lo, hi = max(t.min(), t_ref.min()), min(t.max(), t_ref.max())
    if hi < lo:
        return math.nan
    grid = np.union1d(t[(t >= lo) & (t <= hi)], t_ref[(t_ref >= lo) & (t_ref <= hi)])
    gap = np.abs(_interp_inside(t, y, grid) - _interp_inside(t_ref, y_ref, grid))
    return float(np.nanmax(gap)) if np.any(np.isfinite(gap)) else math.nan


def _at_snapshot(snapshot_time, values, t):
    """The value at the snapshot within TIME_TOL of t, else nan."""
    st = np.asarray(snapshot_time, float)
    if st.size == 0:
        return math.nan
    i = int(np.argmin(np.abs(st - t)))
    return float(np.asarray(values, float)[i]) if abs(st[i] - t) <= TIME_TOL else math.nan


def comparison_table(sph_runs, spectral, times=(0.5, 1, 2, 4), radius_factor=2.0):
    """One row per SPH run of its errors against the spectral run from the same field, and its cost.

    ``sph_runs``: list of dicts {label, option, n, method, ds} (ds an opened SPH run file; an optional key
    ``series`` holds its ``sph_series`` to skip recomputing; n and method default to the run's config).
    ``spectral``: the opened spectral file (or its ``spectral_series``). Columns, per requested time t:
      err_E_t<t>     E/E(0) SPH / spectral - 1 at t (diagnostics, interpolated; nan outside either run);
      err_k2_t<t>    thesis <k^2> = Z/E of the SPH snapshot within 1e-6 of t / spectral Z/E at t - 1
                     (nan when the SPH run has no snapshot there);
      err_k2res_t<t> the same for k2_resolved = Z / E_filtered;
      noise_t<t>     the SPH noise fraction 1 - E_filtered / E at that snapshot;
    and once per run: max_dL_tilde (max |L~_SPH - L~_spec| over the common time range), t_common (its end),
    max_density_error (max over the diagnostics of max |rho/rho0 - 1|), max_energy_residual_rel
    (max |energy_residual| / KE(0), the ledger's time-discretisation error), shifting_rel and density_fix_rel (the
    energy shifting changed and a density fix removed, at t_end over KE(0), signed as sources), step_time_ms (1e3
    step_time_median_s), cost_cpu_s (loop_time_s * threads), n_steps, t_end (last diagnostics time) and
    cost_per_time_unit_cpu_s (cost_cpu_s / t_end). loop_time_s includes the numba compilation when the run
    started on a cold cache (seconds: it dominates tiny runs); step_time_ms, a median, does not. The spectral
    run's n_modes, dt, wall_seconds are in
    ``table.attrs`` (spectral_*).
    """
    spec = spectral if "energy_norm" in spectral else spectral_series(spectral)
    ts = np.asarray(spec["time"].values, float)
    times = [float(x) for x in times]
    rows = []
    for run in sph_runs:
        ds = run["ds"]
        ser = run.get("series")
        if ser is None:
            ser = sph_series(ds, radius_factor=radius_factor)
        t = np.asarray(ser["time"].values, float)
        row = {"label": run.get("label", ""), "option": run.get("option", ""),
               "method": run.get("method") or ser.attrs.get("method", ""), "n": int(run.get("n") or ser.attrs["n"])}
        err_e = relative_errors(t, ser["energy_norm"].values, ts, spec["energy_norm"].values, times)
        k2_spec = _interp_inside(ts, spec["k2"].values, times)
        st = ser["snapshot_time"].values
        for tt, ks in zip(times, k2_spec):
            lab = _label(tt)
            row[f"err_E_t{lab}"] = err_e[tt]
            row[f"err_k2_t{lab}"] = _at_snapshot(st, ser["k2"].values, tt) / ks - 1.0
            row[f"err_k2res_t{lab}"] = _at_snapshot(st, ser["k2_resolved"].values, tt) / ks - 1.0
            row[f"noise_t{lab}"] = _at_snapshot(st, ser["noise_fraction"].values, tt)
        row["max_dL_tilde"] = _max_gap(t, ser["L_tilde"].values, ts, spec["L_tilde"].values)
        row["t_common"] = float(min(t.max(), ts.max()))
        row["max_density_error"] = (float(np.nanmax(ds["max_density_error"].values))
                                    if "max_density_error" in ds else math.nan)
        ke0 = float(ds["kinetic_energy"].values[0])
        row["max_energy_residual_rel"] = (float(np.nanmax(np.abs(ds["energy_residual"].values))) / ke0
                                          if "energy_residual" in ds and ke0 > 0 else math.nan)
        # the ledger's non-physical terms at t_end over E(0): shifting (+ source, - sink) and a density fix (removed)
        row["shifting_rel"] = (float(ds["shifting_energy"].values[-1]) / ke0
                               if "shifting_energy" in ds and ke0 > 0 else 0.0)
        row["density_fix_rel"] = (-float(ds["smoothing_energy"].values[-1]) / ke0
                                  if "smoothing_energy" in ds and ke0 > 0 else 0.0)
        a = ds.attrs
        row["step_time_ms"] = 1e3 * float(a.get("step_time_median_s", math.nan))
        row["cost_cpu_s"] = float(a.get("loop_time_s", math.nan)) * float(a.get("threads", 1))
        row["n_steps"] = int(a.get("n_steps", 0))
        row["t_end"] = float(t[-1])
        row["cost_per_time_unit_cpu_s"] = row["cost_cpu_s"] / row["t_end"] if row["t_end"] > 0 else math.nan
        rows.append(row)
    table = pd.DataFrame(rows)
    table.attrs.update({f"spectral_{k}": spec.attrs[k] for k in ("n_modes", "dt", "wall_seconds", "steps")
                        if k in spec.attrs})
    table.attrs["times"] = times
    return table


def order_table(table, option_column="option", errors=("err_E",)):
    """Observed order p (and C) of |err| ~ C n^-p per option with >= 2 resolutions, at each time of ``table``.

    For every value of ``option_column`` whose rows hold at least two distinct n, and every column
    ``<prefix>_t<time>`` of ``table`` with a prefix in ``errors`` (default the E/E(0) errors), fits
    ``observed_order`` over those rows. Columns: option (named as option_column), n_runs, ns ("16,32,64"), then
    p_<prefix>_t<time> and C_<prefix>_t<time>. Empty (with those columns) when no option qualifies.
    """
    cols = [c for c in table.columns if any(c.startswith(f"{p}_t") for p in errors)]
    rows = []
    for option, sub in table.groupby(option_column, sort=False):
        ns = np.asarray(sub["n"], float)
        if np.unique(ns).size < 2:
            continue
        row = {option_column: option, "n_runs": len(sub), "ns": ",".join(str(int(n)) for n in sorted(set(ns)))}
        for c in cols:
            p, c0 = observed_order(ns, sub[c].values)
            row[f"p_{c}"], row[f"C_{c}"] = p, c0
        rows.append(row)
    names = [option_column, "n_runs", "ns"] + [f"{k}_{c}" for c in cols for k in ("p", "C")]
    return pd.DataFrame(rows, columns=names)


def same_field_summary(sph_runs, spectral, times=(0.5, 1, 2, 4), radius_factor=2.0):
    """Everything a same-field report needs, each series computed once.

    Returns a dict: spectral (``spectral_series``), runs ({label: ``sph_series``}), table
    (``comparison_table``) and orders (``order_table`` of err_E and err_k2res).
    """
    spec = spectral if "energy_norm" in spectral else spectral_series(spectral)
    runs = [dict(r, series=r.get("series") if r.get("series") is not None
                 else sph_series(r["ds"], radius_factor=radius_factor)) for r in sph_runs]
    table = comparison_table(runs, spec, times=times, radius_factor=radius_factor)
    return {"spectral": spec, "runs": {r.get("label", str(i)): r["series"] for i, r in enumerate(runs)},
            "table": table, "orders": order_table(table, errors=("err_E", "err_k2res"))}
