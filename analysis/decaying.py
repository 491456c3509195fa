"""Chapter 5 study summaries: one decaying-box run, and an ensemble of them (thesis Sections 5.3-5.7).

Pure functions on the run layout of docs/interfaces.md (xarray in, xarray / pandas out); the per-snapshot and
per-series quantities come from analysis.turbulence and analysis.spectra.

* ``run_summary``: the diagnostics series (every diag step) as E/E(0) and L~(t) in both conventions (rigid
  rotation of the continuum square, I = 8 rho / 3, and the thesis' literal L_n = sqrt(4 rho E), Section 5.4),
  the snapshot integrals (enstrophy, <k^2> of (5.6.2)), windowed energy spectra E(k) (4.5.5) at a few times,
  the spin-up class, the times for |L~| to reach 0.6 and for E/E(0) to reach 1e-3, and power-law exponents of
  <k^2>(t) over the Clercx (0.7-10) and late (t > 20) windows.
* ``ensemble_summary``: the ensemble mean E/E(0) (Fig. 5.5) and <k^2> (Fig. 5.6) on a common time axis, with
  the same crossing times and fits applied to the means, and one table row per run.
* ``vorticity_fields``: particle positions and vorticity (5.3.1) at chosen times (Figs. 5.1, 5.2, 5.4).

Every summary carries the run's method settings (attributes cfg_<key> of PRESET_KEYS: method, wall order, kernel,
anti-clumping, viscosity form ...), and an ensemble carries those of its runs, so that the chapter 5 tables can say
which preset each ensemble used.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .spectra import energy_spectrum, spectrum_accuracy
from .turbulence import (box_geometry, classify_spin_up, normalised_angular_momentum, power_law_fit, snapshot_integrals,
                         square_moment_of_inertia, time_to_reach, vorticity)

__all__ = ["K2_WINDOWS", "PRESET_KEYS", "preset_attrs", "fit_window", "series_summary", "run_summary",
           "ensemble_summary", "runs_table", "vorticity_fields",
           "nearest_snapshots", "accuracy_on_snapshot", "example_runs"]

# <k^2> ~ t^p windows of Section 5.6: Clercx et al. p = -0.63 over 0.7 < t < 10; thesis SPH p ~ -0.5 after 20
K2_WINDOWS = {"clercx": (0.7, 10.0), "late": (20.0, 60.0)}
MIN_FIT_POINTS = 3
# the resolved method settings a summary carries (attribute cfg_<key>), so that tables and captions can say what
# each preset was: wall treatment, kernel, anti-clumping, viscosity form
PRESET_KEYS = ("method", "wall_order", "kernel", "anticlump", "anticlump_n", "anticlump_form", "anticlump_tension",
               "viscosity", "viscosity_calibration", "signal_velocity", "shifting", "density")


def preset_attrs(cfg):
    """{cfg_<key>: value} of the PRESET_KEYS in a run's resolved configuration (missing keys are left out)."""
    out = {}
    for key in PRESET_KEYS:
        if cfg.get(key) is not None:
            v = cfg[key]
            out[f"cfg_{key}"] = v if isinstance(v, (int, float, str)) and not isinstance(v, bool) else str(v)
    return out


def fit_window(t, y, lo, hi, min_points=MIN_FIT_POINTS, min_span=1.5):
    """Power-law exponent of y(t) over lo <= t <= hi, or nan with the reason.

    Returns (p, t_first, t_last, reason): the fit uses the samples inside the window; it is refused ("") when
    fewer than ``min_points`` lie there or they span less than a factor ``min_span`` in t (the window is not
    covered by the run, e.g. t_end < 20 for the late window).
    """
    t, y = np.asarray(t, float), np.asarray(y, float)
    sel = (t >= lo) & (t <= hi) & (t > 0) & np.isfinite(y) & (y > 0)
    if np.count_nonzero(sel) < min_points:
        return math.nan, math.nan, math.nan, f"fewer than {min_points} samples in {lo:g} <= t <= {hi:g}"
    t0, t1 = float(t[sel].min()), float(t[sel].max())
    if t1 < min_span * t0:
        return math.nan, t0, t1, f"samples span only {t0:g}-{t1:g} (less than a factor {min_span:g})"
    p, _ = power_law_fit(t[sel], y[sel], lo, hi)
    return p, t0, t1, ""


def nearest_snapshots(snapshot_times, wanted):
    """Index of the snapshot nearest each wanted time (duplicates dropped, order kept)."""
    st = np.asarray(snapshot_times, float)
    out = []
    for t in wanted:
        i = int(np.argmin(np.abs(st - float(t))))
        if i not in out:
            out.append(i)
    return out


def series_summary(t, energy_norm, L_tilde, L_tilde_thesis, snapshot_time, k2, strong_level=0.6, strong_by=60.0,
                   none_level=0.3, energy_level=1e-3, windows=None, **extra):
    """The chapter 5 numbers of one run from its series, as an xarray.Dataset (see ``run_summary``).

    t, energy_norm (E/E(0)), L_tilde (rigid), L_tilde_thesis on the diagnostics axis; snapshot_time, k2 on the
    snapshots. ``extra`` goes into the attributes (seed, n, h_over_dp, ...). Attributes added: t_end, spin_up
    (and spin_up_thesis), t_L, t_L_thesis (|L~| = strong_level), t_E (E/E(0) = energy_level), max_abs_L,
    final_L, final_energy_norm, the levels, and p_<window> (+ _from, _to, _why, _window) of <k^2>.
    """
    import xarray as xr

    windows = dict(K2_WINDOWS if windows is None else windows)
    t, e, lr, lt = (np.asarray(a, float) for a in (t, energy_norm, L_tilde, L_tilde_thesis))
    st, k2 = np.asarray(snapshot_time, float), np.asarray(k2, float)
    out = xr.Dataset({"energy_norm": ("time", e), "L_tilde": ("time", lr), "L_tilde_thesis": ("time", lt),
                      "k2": ("snapshot", k2)},
                     coords={"time": t, "snapshot_time": ("snapshot", st)})
    out["energy_norm"].attrs["long_name"] = "E(t)/E(0)"
    out["L_tilde"].attrs["long_name"] = "L / sqrt(2 E I), I = 8 rho L^4 / 3 (rigid rotation)"
    out["L_tilde_thesis"].attrs["long_name"] = "L / sqrt(4 rho E) (thesis Sec. 5.4 as printed)"
    out["k2"].attrs["long_name"] = "<k^2> = Omega / E in integer wavenumbers (5.6.2)"
    attrs = dict(extra)
    attrs.update({
        "t_end": float(t[-1]),
        "spin_up": classify_spin_up(t, lr, strong_level, strong_by, none_level),
        "spin_up_thesis": classify_spin_up(t, lt, strong_level, strong_by, none_level),
        "t_L": time_to_reach(t, lr, strong_level, direction="up"),
        "t_L_thesis": time_to_reach(t, lt, strong_level, direction="up"),
        "t_E": time_to_reach(t, e, energy_level, direction="down", absolute=False),
        "max_abs_L": float(np.nanmax(np.abs(lr))), "final_L": float(lr[-1]), "final_energy_norm": float(e[-1]),
        "strong_level": float(strong_level), "strong_by": float(strong_by), "none_level": float(none_level),
        "energy_level": float(energy_level),
    })
    for name, (lo, hi) in windows.items():
        p, t0, t1, why = fit_window(st, k2, lo, hi)
        attrs.update({f"p_{name}": p, f"p_{name}_from": t0, f"p_{name}_to": t1, f"p_{name}_why": why,
                      f"p_{name}_window": f"{lo:g}-{hi:g}"})
    out.attrs.update(attrs)
    return out


def run_summary(ds, spectrum_times=(), kmax=None, strong_level=0.6, strong_by=60.0, none_level=0.3,
                energy_level=1e-3, windows=None, radius_factor=2.0):
    """Chapter 5 quantities of one decaying-box run (module docstring) as an xarray.Dataset.

    Dimensions: ``time`` (diagnostics: energy_norm, L_tilde, L_tilde_thesis), ``snapshot`` (snapshot_time:
    snap_energy_norm, snap_L_tilde, enstrophy, k2 in integer wavenumbers), ``spectrum`` x ``k``
    (spectrum_time: energy_spectrum E(k) / E(0), Hann-windowed (4.5.5), kmax default n/2).
    Attributes: those of ``series_summary`` plus seed, n, h_over_dp, h, re, t_end_requested, n_steps,
    wall_time_s, failure (empty unless a guard stopped the run).
    """
    centre, half, rho, h, dp = box_geometry(ds)
    cfg = _config(ds)
    t = np.asarray(ds["time"].values, float)
    E = np.asarray(ds["kinetic_energy"].values, float)
    L = np.asarray(ds["angular_momentum"].values, float)
    # (Section 5.4) L~ = L / L_R, L_R = sqrt(2 E I) with the continuum I = 8 rho L^4 / 3; thesis: sqrt(4 rho E)
    l_rigid = normalised_angular_momentum(L, E, square_moment_of_inertia(half, rho))
    l_thesis = normalised_angular_momentum(L, E, convention="thesis", density=rho)
    snaps = snapshot_integrals(ds, radius_factor=radius_factor)
    st = np.asarray(snaps["snapshot_time"].values, float)
    n = int(cfg.get("n", round(2 * half / dp)))
    # the spin-up rule scaled to the run: the thesis' "strong by t = 60" is "by the end" of its runs to t = 60, so
    # a shorter run asks for strong by its own end (a run that ends at t = 30 is never asked about t = 60)
    t_requested = float(cfg.get("t_end", t[-1]))
    strong_by_run = min(float(strong_by), t_requested)
    out = series_summary(
        t, E / E[0], l_rigid, l_thesis, st, snaps["k2"].values, strong_level, strong_by_run, none_level, energy_level,
        windows, seed=int(cfg.get("seed", ds.attrs.get("seed", 0))), n=n,
        h_over_dp=float(cfg.get("h_over_dp", h / dp)), h=h, re=float(cfg.get("re", math.nan)),
        t_end_requested=float(cfg.get("t_end", t[-1])), n_steps=int(ds.attrs.get("n_steps", 0)),
        wall_time_s=float(ds.attrs.get("wall_time_s", math.nan)), failure=str(ds.attrs.get("failure", "")),
        strong_by_thesis=float(strong_by), **preset_attrs(cfg))
    out["snap_energy_norm"] = ("snapshot", snaps["energy_norm"].values)
    out["snap_L_tilde"] = ("snapshot", snaps["L_tilde_continuum"].values)
    out["enstrophy"] = ("snapshot", snaps["enstrophy"].values)

    kmax = int(kmax or max(2, n // 2))
    kind = np.asarray(ds["kind"].values).astype(int)
    m = rho * dp * dp
    spec_idx = nearest_snapshots(st, spectrum_times) if len(spectrum_times) else []
    spectra = []
    for i in spec_idx:
        s = ds.isel(snapshot=i)
        x, y, u, v, r = (np.asarray(s[k].values, float) for k in ("x", "y", "u", "v", "rho"))
        _, ek = energy_spectrum(x, y, u, v, m, r, kmax, half_width=half, centre=centre, kind=kind, window=True)
        spectra.append(ek / E[0])
    out = out.assign_coords(k=np.arange(kmax + 1), spectrum_time=("spectrum", st[spec_idx]))
    out["energy_spectrum"] = (("spectrum", "k"), np.asarray(spectra).reshape(len(spec_idx), kmax + 1))
    out["energy_spectrum"].attrs["long_name"] = "E(k)/E(0), Hann-windowed (4.5.5), shells k-1 < |k| <= k"
    return out


def _config(ds):
    import yaml

    text = ds.attrs.get("config")
    try:
        cfg = yaml.safe_load(text) if text else {}
    except yaml.YAMLError:
        cfg = {}
    return cfg if isinstance(cfg, dict) else {}


def runs_table(summaries):
    """One row per run summary: seed, n, h_over_dp, t_end, spin-up class, crossing times, exponents."""
    rows = []
    for s in summaries:
        a = s.attrs
        row = {"method": a.get("cfg_method", "")}
        row.update({k: a.get(k) for k in ("seed", "n", "h_over_dp", "h", "re", "t_end", "spin_up", "spin_up_thesis",
                                          "t_L", "t_L_thesis", "t_E", "max_abs_L", "final_L", "final_energy_norm")})
        for key in a:
            if key.startswith("p_") and not key.endswith(("_why", "_window")):
                row[key] = a[key]
        row.update(n_steps=a.get("n_steps"), wall_time_s=a.get("wall_time_s"), failure=a.get("failure", ""))
        rows.append(row)
    return pd.DataFrame(rows)


def ensemble_summary(summaries, windows=None, n_grid=601):
    """Ensemble mean E/E(0) and <k^2> (Figs. 5.5, 5.6) over runs, with crossing times and fits of the means.

    E/E(0) and L~ are interpolated onto a common grid 0..min(t_end) (``n_grid`` points); <k^2> is averaged at
    the snapshot times every run has (to 1e-9). Attributes: n_runs, counts_<class>, t_E (mean E/E(0) reaches
    the runs' energy_level), p_<window> (+ _from, _to, _why) of the mean <k^2>, t_end_common.
    """
    import xarray as xr

    if not summaries:
        raise ValueError("ensemble_summary needs at least one run")
    windows = dict(K2_WINDOWS if windows is None else windows)
    t_common = min(float(s["time"].values[-1]) for s in summaries)
    grid = np.linspace(0.0, t_common, int(n_grid))
    e = np.stack([np.interp(grid, s["time"].values, s["energy_norm"].values) for s in summaries])
    lt = np.stack([np.interp(grid, s["time"].values, s["L_tilde"].values) for s in summaries])
    common = None
    for s in summaries:
        times = np.round(np.asarray(s["snapshot_time"].values, float), 9)
        common = set(times) if common is None else common & set(times)
    st = np.array(sorted(common))
    k2 = []
    for s in summaries:
        times = np.round(np.asarray(s["snapshot_time"].values, float), 9)
        idx = [int(np.flatnonzero(times == x)[0]) for x in st]
        k2.append(np.asarray(s["k2"].values, float)[idx])
    k2 = np.stack(k2)
    seeds = [int(s.attrs.get("seed", i)) for i, s in enumerate(summaries)]
    out = xr.Dataset({"energy_norm_mean": ("t", e.mean(0)), "energy_norm_runs": (("run", "t"), e),
                      "abs_L_tilde_mean": ("t", np.abs(lt).mean(0)),
                      "k2_mean": ("k2_time", k2.mean(0)), "k2_runs": (("run", "k2_time"), k2)},
                     coords={"t": grid, "k2_time": st, "run": seeds})
    a = summaries[0].attrs
    classes = [s.attrs.get("spin_up") for s in summaries]
    level = float(a.get("energy_level", 1e-3))
    out.attrs.update({
        "n_runs": len(summaries), "t_end_common": t_common, "energy_level": level,
        "strong_level": float(a.get("strong_level", 0.6)), "strong_by": float(a.get("strong_by", 60.0)),
        "strong_by_thesis": float(a.get("strong_by_thesis", a.get("strong_by", 60.0))),
        "t_E": time_to_reach(grid, e.mean(0), level, direction="down", absolute=False),
        "n": int(a.get("n", 0)), "re": float(a.get("re", math.nan)), "h_over_dp": float(a.get("h_over_dp", math.nan)),
        "seeds": ",".join(str(s) for s in seeds),
    })
    for key in PRESET_KEYS:  # the runs' method settings; values that differ between runs are joined
        values = list(dict.fromkeys(s.attrs[f"cfg_{key}"] for s in summaries if f"cfg_{key}" in s.attrs))
        if values:
            out.attrs[f"cfg_{key}"] = values[0] if len(values) == 1 else " / ".join(map(str, values))
    for c in ("strong", "weak", "none"):
        out.attrs[f"counts_{c}"] = int(sum(x == c for x in classes))
        out.attrs[f"counts_{c}_thesis"] = int(sum(s.attrs.get("spin_up_thesis") == c for s in summaries))
    for name, (lo, hi) in windows.items():
        p, t0, t1, why = fit_window(st, k2.mean(0), lo, hi)
        out.attrs.update({f"p_{name}": p, f"p_{name}_from": t0, f"p_{name}_to": t1, f"p_{name}_why": why,
                          f"p_{name}_lo": float(lo), f"p_{name}_hi": float(hi)})
    return out


def vorticity_fields(ds, times, radius_factor=2.0, velocities=False):
    """Positions, kind and vorticity (5.3.1) of every particle at the snapshots nearest ``times``.

    Returns an xarray.Dataset on (panel, particle): x, y, omega (and u, v if ``velocities``), coordinate
    panel_time (the snapshot time actually used), kind on particle. Wall particles keep their rest velocity in
    the least-squares fit, so the fluid next to a wall sees it (analysis.turbulence.velocity_gradient).
    """
    import xarray as xr

    centre, half, rho, h, dp = box_geometry(ds)
    st = np.asarray(ds["snapshot_time"].values, float)
    idx = nearest_snapshots(st, times)
    fields = {"x": [], "y": [], "omega": [], "u": [], "v": []}
    for i in idx:
        s = ds.isel(snapshot=i)
        x, y, u, v = (np.asarray(s[k].values, float) for k in ("x", "y", "u", "v"))
        fields["x"].append(x)
        fields["y"].append(y)
        fields["u"].append(u)
        fields["v"].append(v)
        fields["omega"].append(vorticity(x, y, u, v, h, radius_factor=radius_factor))
    keep = ["x", "y", "omega"] + (["u", "v"] if velocities else [])
    out = xr.Dataset({k: (("panel", "particle"), np.asarray(fields[k])) for k in keep},
                     coords={"panel_time": ("panel", st[idx])})
    out["kind"] = ("particle", np.asarray(ds["kind"].values).astype(np.int8))
    out.attrs.update(seed=int(_config(ds).get("seed", 0)), n=int(_config(ds).get("n", 0)), h=h,
                     half_width=half)
    return out


def accuracy_on_snapshot(ds, time, tol=0.1, kmax_field=None):
    """Spectrum accuracy test of Figs. 4.4-4.5 (analysis.spectra.spectrum_accuracy) on the fluid particle
    positions and volumes of the snapshot nearest ``time``; kmax_field default n/2 (the thesis' 150 of 300)."""
    centre, half, rho, h, dp = box_geometry(ds)
    n = int(_config(ds).get("n", round(2 * half / dp)))
    i = nearest_snapshots(ds["snapshot_time"].values, [time])[0]
    s = ds.isel(snapshot=i)
    f = np.asarray(ds["kind"].values).astype(int) == 0
    x, y, r = (np.asarray(s[k].values, float)[f] for k in ("x", "y", "rho"))
    acc = spectrum_accuracy(x, y, rho * dp * dp, r, n, kmax_field=int(kmax_field or n // 2), half_width=half,
                            centre=centre, tol=tol)
    acc.attrs.update(snapshot_time=float(ds["snapshot_time"].values[i]), seed=int(_config(ds).get("seed", 0)),
                     scene=str(ds.attrs.get("scene", "?")),
                     periodic=int(bool(int(ds.attrs.get("periodic_x", 0))) and bool(int(ds.attrs.get("periodic_y", 0)))))
    return acc


def example_runs(table):
    """Seeds shown in Figs. 5.2 and 5.4, from a runs table (``runs_table``): (strong seed, other seed, other class).

    Strong: the strong run with the largest max |L~|. Other: the 'none' run with the least max |L~|, else the
    least spun-up 'weak' run. None where the ensemble has no run of that class.
    """
    strong = table[table["spin_up"] == "strong"]
    s = int(strong.loc[strong["max_abs_L"].idxmax(), "seed"]) if len(strong) else None
    for cls in ("none", "weak"):
        sub = table[table["spin_up"] == cls]
        if len(sub):
            return s, int(sub.loc[sub["max_abs_L"].idxmin(), "seed"]), cls
    return s, None, None
