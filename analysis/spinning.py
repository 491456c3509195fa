"""The oscillating ("spinning") box of thesis Section 6.6 (Wells et al. 2007): wall-layer thickness, input-vortex
radius and strength, against Wells' estimates (6.6.2)-(6.6.4).

Pure functions on numpy arrays and on the run layout of docs/interfaces.md (scene spinning_box).

* Frames. A `frame: rotating` run stores positions and velocities in the frame of the box (walls at rest); a
  `frame: lab` run in the lab. Everything here works in the box frame (the lab run is turned back by theta(t) and
  loses the rigid rotation, solver.frame.to_rotating) and reports vorticity in the lab: omega_lab = omega_box +
  2 Omega(t) (the rigid rotation's vorticity).
* Wall-layer thickness. Beside a wall oscillating in its own plane (Stokes' second problem) the velocity relative
  to the far field, and so the vorticity, decays as exp(-s / delta_s) with the wall distance s, delta_s =
  sqrt(2 nu / f). Kundu's thickness, which (6.6.2) estimates, delta / l = pi sqrt(2 / (Re F)), is pi delta_s
  (the distance where the amplitude has fallen to e^-pi = 4 %). We fit the decay of the RMS over a time window of
  the wall-averaged lab vorticity profile <omega_lab>(s) (averaged along all four walls: the turbulence of the
  interior averages out, the layer does not) and report pi delta_s.
* Input vortices. The lab vorticity binned on the particle lattice; regions where |omega_lab| exceeds half the
  snapshot's interior maximum are the strongest vortices. For Wells' parabolic vortex omega = omega_max (1 -
  (x/r)^2) the half-peak contour is at x = r / sqrt 2, so r = sqrt(2 A_half / pi) with A_half the area above half
  of the vortex's own peak.
"""
from __future__ import annotations

import warnings

import numpy as np
from scipy import ndimage

from solver.frame import rotate, spin_angle, spin_omega, to_rotating

from .forced_summary import add_ragged_fields
from .turbulence import vorticity

__all__ = ["wall_distance", "lab_vorticity", "wall_profile", "stokes_thickness", "vortex_radii", "spinning_summary"]


def wall_distance(x, y, half=1.0):
    """Distance from the nearest wall of the box [-half, half]^2 (box frame)."""
    return half - np.maximum(np.abs(x), np.abs(y))


def lab_vorticity(x, y, u, v, h, omega_frame):
    """Lab vorticity of box-frame positions and velocities: the box-frame vorticity plus 2 Omega."""
    return vorticity(x, y, u, v, h) + 2.0 * omega_frame


def wall_profile(s, w, edges):
    """Mean of w in each wall-distance bin edges[i] <= s < edges[i+1] (nan where a bin is empty)."""
    idx = np.searchsorted(edges, s, side="right") - 1
    nb = len(edges) - 1
    ok = (idx >= 0) & (idx < nb)
    cnt = np.bincount(idx[ok], minlength=nb).astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.bincount(idx[ok], w[ok], minlength=nb) / cnt


def stokes_thickness(s_mid, amplitude, s_lo, s_hi):
    """delta_s of amplitude ~ exp(-s / delta_s), a least-squares fit of log amplitude over s_lo <= s <= s_hi
    (nan with fewer than 3 usable bins)."""
    s_mid, a = np.asarray(s_mid, float), np.asarray(amplitude, float)
    sel = (s_mid >= s_lo) & (s_mid <= s_hi) & np.isfinite(a) & (a > 0)
    if np.count_nonzero(sel) < 3:
        return float("nan")
    slope = np.polyfit(s_mid[sel], np.log(a[sel]), 1)[0]
    return float(-1.0 / slope) if slope < 0 else float("nan")


def vortex_radii(x, y, w, dp, half=1.0, threshold=None, min_cells=4):
    """Strong vortices of the field w at (x, y): bin w on the dp lattice of the box, take the connected regions
    where |w| > threshold (default half of max |w|), and for each the radius sqrt(2 A_half / pi) of a parabolic
    vortex with the same area above half its own peak. Returns arrays (radius, peak |w|, centre x, centre y)."""
    n = int(round(2 * half / dp))
    i = np.clip(((x + half) / dp).astype(int), 0, n - 1)
    j = np.clip(((y + half) / dp).astype(int), 0, n - 1)
    acc = np.zeros((n, n))
    cnt = np.zeros((n, n))
    np.add.at(acc, (i, j), w)
    np.add.at(cnt, (i, j), 1.0)
    grid = np.where(cnt > 0, acc / np.maximum(cnt, 1.0), 0.0)
    a = np.abs(grid)
    thr = 0.5 * a.max() if threshold is None else threshold
    labels, k = ndimage.label(a > thr)
    out = []
    for lab in range(1, k + 1):
        cells = labels == lab
        if np.count_nonzero(cells) < min_cells:
            continue
        peak = a[cells].max()
        # the region above half of this vortex's own peak, grown from its cells (same sign)
        sign = np.sign(grid[cells][np.argmax(a[cells])])
        half_lab, _ = ndimage.label(sign * grid > 0.5 * peak)
        ids = np.unique(half_lab[cells & (sign * grid > 0.5 * peak)])
        region = np.isin(half_lab, ids[ids > 0])
        area = np.count_nonzero(region) * dp * dp
        ci, cj = np.nonzero(region)
        out.append((np.sqrt(2.0 * area / np.pi), peak, -half + (ci.mean() + 0.5) * dp, -half + (cj.mean() + 0.5) * dp))
    if not out:
        return tuple(np.zeros(0) for _ in range(4))
    return tuple(np.asarray(c) for c in zip(*out))


def spinning_summary(ds, window=(1.0, np.inf), figure_times=(), profile_cells=16, radius_factor=2.0):
    """Section 6.6 summary of one spinning-box run as an xarray.Dataset. `window` and `figure_times` are in
    oscillation periods t~ = t f / (2 pi). Per snapshot: max |omega_lab| away from the walls (s > 2h), the RMS lab
    vorticity of the fluid, the median radius and peak of the strong vortices; the wall profile's RMS over the
    window and its fitted thickness pi delta_s; lab-frame vorticity fields at the figure times; Wells' estimates
    (the run's attributes) beside."""
    import xarray as xr

    a = ds.attrs
    A, f = float(a["spin_amplitude"]), float(a["spin_frequency"])
    lab_run = str(a.get("frame", "rotating")) == "lab"
    dp, h = float(a["dp"]), float(a["h"])
    kind = np.asarray(ds["kind"].values).astype(int)
    fluid = kind == 0
    ts = np.asarray(ds["snapshot_time"].values, float)
    tt = ts * f / (2 * np.pi)
    edges = dp * np.arange(profile_cells + 1)
    w_max, w_rms, r_med, w_peak, n_vort, profiles = [], [], [], [], [], []
    fields = {}
    fig_idx = {int(np.argmin(np.abs(tt - ft))) for ft in figure_times if ft <= tt[-1] + 1e-9}
    for i, t in enumerate(ts):
        s_ = ds.isel(snapshot=i)
        x, y, u, v = (np.asarray(s_[k].values, float) for k in ("x", "y", "u", "v"))
        th, om = float(spin_angle(t, A, f)), float(spin_omega(t, A, f))
        if lab_run:  # back to the box frame
            x, y, u, v = to_rotating(x, y, u, v, th, om)
        wl = lab_vorticity(x, y, u, v, h, om)
        s = wall_distance(x, y)
        inner = fluid & (s > 2 * h)
        w_max.append(float(np.max(np.abs(wl[inner]))) if np.any(inner) else np.nan)
        w_rms.append(float(np.sqrt(np.mean(wl[fluid] ** 2))))
        rad, peak, _, _ = vortex_radii(x[inner], y[inner], wl[inner], dp)
        r_med.append(float(np.median(rad)) if rad.size else np.nan)
        w_peak.append(float(np.median(peak)) if peak.size else np.nan)
        n_vort.append(int(rad.size))
        profiles.append(wall_profile(s[fluid], wl[fluid], edges))
        if i in fig_idx:
            xl, yl = rotate(x[fluid], y[fluid], th)  # the lab picture: the box turned by theta
            fields[i] = (xl, yl, wl[fluid])
    profiles = np.asarray(profiles)
    in_w = (tt >= window[0] - 1e-9) & (tt <= window[1] + 1e-9)
    if not np.any(in_w):
        in_w = tt >= 0.5 * tt[-1]
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # bins no particle reached in the window stay nan
        prof_rms = np.sqrt(np.nanmean(profiles[in_w] ** 2, axis=0))
    s_mid = 0.5 * (edges[1:] + edges[:-1])
    pred_delta = float(a.get("predicted_boundary_layer", np.nan))
    # fit from half a spacing out to 3 predicted Stokes lengths, or the kernel's reach 2h where that is wider
    # (below ~3 spacings per Stokes length the SPH layer is as thick as the kernel makes it)
    fit = (0.5 * dp, max(3 * pred_delta / np.pi, 2 * h))
    delta_s = stokes_thickness(s_mid, prof_rms, *fit)
    data = {"omega_max": ("snapshot", np.asarray(w_max)), "omega_rms": ("snapshot", np.asarray(w_rms)),
            "vortex_radius": ("snapshot", np.asarray(r_med)), "vortex_peak": ("snapshot", np.asarray(w_peak)),
            "vortex_count": ("snapshot", np.asarray(n_vort)), "wall_profile_rms": ("s_bin", prof_rms)}
    coords = {"snapshot_time": ("snapshot", ts), "t_tilde": ("snapshot", tt), "s": ("s_bin", s_mid)}
    win = lambda q: float(np.nanmean(np.asarray(q)[in_w]))
    attrs = {k: a[k] for k in ("scene", "config", "solver_hash", "git_commit", "n_fluid", "n_steps", "nu", "dp", "h",
                               "frame", "spin_amplitude", "spin_frequency", "spin_F", "spin_reynolds",
                               "predicted_boundary_layer", "predicted_vortex_radius", "predicted_omega_max",
                               "failure") if k in a}
    import yaml

    cfg = yaml.safe_load(a.get("config", "")) or {}
    attrs.update(method=str(cfg.get("method", "?")), n_side=int(round(2.0 / dp)), t_end=float(ts[-1]),
                 t_tilde_end=float(tt[-1]), window_t0=float(tt[in_w][0]), window_t1=float(tt[in_w][-1]),
                 stokes_delta=delta_s, boundary_layer=np.pi * delta_s, stokes_fit_lo=fit[0], stokes_fit_hi=fit[1],
                 stokes_length_over_dp=pred_delta / np.pi / dp,
                 omega_max_window=win(w_max), omega_max_lo=float(np.nanmin(np.asarray(w_max)[in_w])),
                 omega_max_hi=float(np.nanmax(np.asarray(w_max)[in_w])), omega_rms_window=win(w_rms),
                 vortex_radius_window=win(r_med), vortex_peak_window=win(w_peak))
    out = xr.Dataset(data, coords=coords, attrs=attrs)
    if fields:
        out = add_ragged_fields(out, fields, ("field_x", "field_y", "field_omega"))
        out = out.assign_coords(field_t_tilde=("field", tt[sorted(fields)]))
    return out
