"""The summary of one twin-cam run (Chapter 3): colourings of the t = 0 positions, positions at the figure times,
forward and backward FTLE (3.4.1-3.4.9) and their ridges (the stable and unstable manifolds), their crossings,
and the mixing measure (3.4.10-3.4.13) with Danckwerts' intensity of segregation over time for several length
scales.

Colourings are functions of the t = 0 positions (chapters-3-6-7 inventory, item 7): one co-rotating run serves
every figure of the co-rotating case. The FTLE of t0 forward needs the snapshots at t0 and t0 + T, backward the
ones at t0 - T and t0: no reverse run (Sec. 3.4.1 read with T < 0).
"""
import math

import numpy as np
import xarray as xr
import yaml

from solver.scenes import twin_cam as geometry

from .ftle import ftle_from_particles
from .mixing import (headroom_used, initial_slope, mixing_and_segregation, mixing_measure, permuted_colouring,
                     plateau_time, resolved_lengths, segregation_removed)
from .ridges import gaussian_to_grid, polyline_intersections, ridge_lines

COLOURINGS = ("blob", "rectangle", "chambers", "inner")
MIXING_COLOURINGS = ("chambers", "inner")  # Fig. 3.12's two cases


def run_params(ds):
    """The resolved twin_cam keys the run recorded."""
    return yaml.safe_load(ds.attrs["config"])


def cam_vertices(params, t):
    """The two cams' triangles (2, 3, 2) at time t (the spin-up's lag included)."""
    c = geometry.barrel_centres(params["width"], params["barrel_radius"])
    a0 = geometry.cam_angles(params)
    om = geometry.cam_omegas(params)
    return np.array([geometry.triangle(c[i], params["cam_radius"],
                                       a0[i] + geometry.cam_angle_at(t, om[i], params["spin_up"]))
                     for i in range(2)])


def flow_period(params):
    """The flow's period (s): an equilateral cam repeats after a third of a turn, 20 / rpm."""
    return 20.0 / float(params["rpm"])


def in_inner_region(x, y, params, radius):
    """True within `radius` of either cam centre (the inner region of Fig. 3.11)."""
    inner = np.zeros(np.shape(x), bool)
    for cx, cy in geometry.barrel_centres(params["width"], params["barrel_radius"]):
        inner |= np.hypot(x - cx, y - cy) < radius
    return inner


def colour_fields(x0, y0, params, spec):
    """Integer colour per fluid particle from its t = 0 position: blob (a disc), rectangle, chambers (left/right
    of x = W/2, Figs. 3.9-3.10), inner (within inner_radius of a cam centre, Fig. 3.11)."""
    bx, by = spec["blob_centre"]
    x_lo, y_lo, x_hi, y_hi = spec["rectangle"]
    inner = in_inner_region(x0, y0, params, spec["inner_radius"])
    return {
        "blob": (np.hypot(x0 - bx, y0 - by) < spec["blob_radius"]).astype(np.int8),
        "rectangle": ((x0 > x_lo) & (x0 < x_hi) & (y0 > y_lo) & (y0 < y_hi)).astype(np.int8),
        "chambers": (x0 >= 0.5 * params["width"]).astype(np.int8),
        "inner": inner.astype(np.int8),
    }


def snapshot_at(times, t, tol=1e-3):
    """Index of the snapshot at time t, or None."""
    i = int(np.argmin(np.abs(times - t)))
    return i if abs(times[i] - t) <= tol * max(1.0, abs(t)) else None


def fluid_grid(params, dp, spacing):
    """The regular grid of the ridge extraction over the casing's bounding box."""
    W, R = params["width"], params["barrel_radius"]
    d = spacing * dp
    xg = np.arange(0.5 * d, W, d)
    yg = np.arange(0.5 * d, 2.0 * R, d)
    return xg, yg


def ridges_of(params, x, y, sigma, t, dp, spec):
    """Ridge polylines of an FTLE field given on the particles at their positions at time t (the cams at t masked
    out)."""
    xg, yg = fluid_grid(params, dp, spec["grid"])
    X, Y = np.meshgrid(xg, yg)
    angles = [geometry.cam_angles(params)[i] + geometry.cam_angle_at(t, geometry.cam_omegas(params)[i],
                                                                    params["spin_up"]) for i in range(2)]
    mask = geometry.wall_distance(X, Y, params, angles) > 0.5 * dp
    ok = np.isfinite(sigma)
    field = gaussian_to_grid(x[ok], y[ok], sigma[ok], xg, yg, max(spec.get("smooth", 0.0), 0.25) * dp, mask=mask)
    finite = field[np.isfinite(field)]
    if finite.size == 0:
        return []
    height = float(np.quantile(finite, spec["ridge_quantile"]))
    return ridge_lines(xg, yg, field, min_height=height, min_length=4.0 * dp)


def ridge_variants(spec):
    """The other ridge settings a crossing must survive (spec["persistence"]: lists of ridge_quantile, smooth and
    grid), each changing one setting of the nominal spec at a time."""
    per = spec.get("persistence") or {}
    return [{**spec, key: float(v)} for key in ("ridge_quantile", "smooth", "grid")
            for v in per.get(key, []) if float(v) != float(spec.get(key, 0.0))]


def persistent_crossings(points, variant_points, tolerance):
    """For each crossing (x, y) of the nominal ridges, whether every variant's ridges cross within `tolerance` of
    it (crossing counts change with the ridge settings; their positions, where they persist, do not)."""
    points = np.asarray(points, float).reshape(-1, 2)
    keep = np.ones(len(points), bool)
    for other in variant_points:
        other = np.asarray(other, float).reshape(-1, 2)
        if other.size == 0:
            return np.zeros(len(points), bool)
        d = np.hypot(points[:, None, 0] - other[None, :, 0], points[:, None, 1] - other[None, :, 1])
        keep &= d.min(axis=1) <= tolerance
    return keep


def _crossings(params, x, y, sigmas, t0, dp, spec):
    """Crossings of the forward (stable) and backward (unstable) ridges at t0 under the ridge settings spec."""
    lines = {d: ridges_of(params, x, y, sig, t0, dp, spec) for d, sig in sigmas.items()}
    if not (lines.get(1) and lines.get(-1)):
        return np.zeros((0, 2))
    return np.asarray(polyline_intersections(lines[1], lines[-1]), float).reshape(-1, 2)


def _store_ridges(out, parts, cross, persists):
    """The ridge points (x, y, line id, t0, direction: lists of arrays) and the crossings (t0, x, y) into out."""
    empty = (np.zeros(0), np.zeros(0), np.zeros(0, np.int32), np.zeros(0), np.zeros(0, np.int8))
    for name, chunks, none in zip(("x", "y", "line", "t0", "direction"), parts, empty):
        out[f"ridge_{name}"] = ("ridge_point", np.concatenate(chunks) if chunks else none)
    for k, name in enumerate(("t0", "x", "y")):
        out[f"crossing_{name}"] = ("crossing", np.array([c[k] for c in cross]))
    out["crossing_persistent"] = ("crossing", np.array(persists, bool))


def _ragged(lines, key):
    """Polylines -> (x, y, line id) arrays with the id offset by key."""
    if not lines:
        return np.zeros(0), np.zeros(0), np.zeros(0, np.int32)
    xs = np.concatenate([ln[:, 0] for ln in lines])
    ys = np.concatenate([ln[:, 1] for ln in lines])
    ids = np.concatenate([np.full(len(ln), key + k, np.int32) for k, ln in enumerate(lines)])
    return xs, ys, ids


def inner_exchange(st, X, Y, params, radius):
    """What leaves and stays in the inner region, read at the snapshots (an excursion between two is not seen):
    `exchange`, per pair of snapshots one flow period apart after the spin-up, the fraction of the particles inside
    at the first that are outside at the second; `survival`, at every snapshot the fraction of the particles inside
    at t = 0 never yet seen outside; `residence`, its integral over the run (the mean residence time, a lower
    bound while survival has not reached 0); `half_life`, the first time survival is at most 1/2 (NaN: not by the
    run's end)."""
    inside = np.array([in_inner_region(X[k], Y[k], params, radius) for k in range(st.size)])
    period, spin_up = flow_period(params), float(params.get("spin_up", 0.0))
    exchange = []
    for k in range(st.size):
        j = snapshot_at(st, st[k] + period)
        if st[k] >= spin_up - 1e-9 and j is not None and inside[k].any():
            exchange.append(float(np.mean(~inside[j][inside[k]])))
    stayed = np.logical_and.accumulate(inside[:, inside[0]], axis=0) if inside[0].any() else np.zeros((st.size, 0))
    survival = stayed.mean(axis=1) if stayed.shape[1] else np.full(st.size, np.nan)
    below = np.flatnonzero(survival <= 0.5)
    return {"exchange": np.array(exchange), "survival": survival,
            "residence": float(np.trapezoid(survival, st)) if st.size > 1 else float("nan"),
            "half_life": float(st[below[0]]) if below.size else float("nan")}


def pair_spread(st, X, Y, sigma, dp, quantile=0.1, reach=1.5, t_max=None):
    """How fast particles that start side by side drift apart where the flow hardly stretches: the pairs closer
    than `reach` dp at t = 0 whose both particles' forward FTLE `sigma` is in the lowest `quantile` of the field.
    Their mean squared separation growth msd(t) = <d^2(t) - d^2(0)> is fitted as 8 D t + c t^2 (no intercept;
    two independent walks of diffusivity D in 2D part as 2 x 4 D t): in the exact flow a non-stretching region
    separates a pair by shear alone (c t^2), so D measures each particle's random walk, numerical diffusion;
    L^2 / (4 D) is then the time a walk takes to cover a scale L. The fit takes the snapshots up to `t_max` (the
    FTLE's horizon, over which the pairs are known to be calm; all by default). Returns msd (per snapshot), D
    (mm^2/s), shear c (mm^2/s^2), count, quantile, fit_time."""
    from scipy.spatial import cKDTree

    ok = np.isfinite(sigma)
    calm = ok & (sigma <= np.nanquantile(sigma, quantile)) if ok.any() else ok
    pairs = np.array(sorted(cKDTree(np.column_stack([X[0], Y[0]])).query_pairs(reach * dp)), dtype=int).reshape(-1, 2)
    pairs = pairs[calm[pairs[:, 0]] & calm[pairs[:, 1]]]
    nan = {"msd": np.full(st.size, np.nan), "D": math.nan, "shear": math.nan, "count": 0, "quantile": quantile,
           "fit_time": math.nan}
    if len(pairs) == 0 or st.size < 3:
        return nan
    d2 = (X[:, pairs[:, 0]] - X[:, pairs[:, 1]]) ** 2 + (Y[:, pairs[:, 0]] - Y[:, pairs[:, 1]]) ** 2
    msd = (d2 - d2[0]).mean(axis=1)
    t = np.asarray(st, float) - float(st[0])
    fit = t <= (np.inf if t_max is None else float(t_max) + 1e-9)
    if fit.sum() < 3:
        return dict(nan, msd=msd, count=int(len(pairs)))
    (D8, c), *_ = np.linalg.lstsq(np.column_stack([t[fit], t[fit] ** 2]), msd[fit], rcond=None)
    return {"msd": msd, "D": float(D8) / 8.0, "shear": float(c), "count": int(len(pairs)), "quantile": quantile,
            "fit_time": float(t[fit][-1])}


# windows over which the plateau times are also read (s): the default run, the thesis' plateau, the thesis' run
PLATEAU_WINDOWS = (400.0, 1000.0, 2000.0, 5000.0)


def still_rising(t, m, tail=0.25, ratio=0.1):
    """Whether the curve m(t) still rises at the end: its least-squares slope over the last `tail` of the run is
    above `ratio` times its mean slope over the whole run."""
    t = np.asarray(t, float)
    m = np.asarray(m, float)
    if t.size < 4 or t[-1] <= t[0]:
        return True
    sel = t >= t[-1] - tail * (t[-1] - t[0])
    if sel.sum() < 2:
        return True
    end = np.polyfit(t[sel], m[sel], 1)[0]
    mean = (m[-1] - m[0]) / (t[-1] - t[0])
    return bool(end > ratio * max(mean, 1e-300))


def curve_plateau(t, m, fraction):
    """The first time the curve m(t) has made `fraction` of its rise from t = 0 to its maximum; NaN while it still
    rises at the end (its slope over the last quarter above 10 % of its mean slope: it has not plateaued)."""
    return np.nan if still_rising(t, m) else plateau_time(t, m, fraction, reference="max", from_start=True)


def _plateaus(out, st, curves, fraction):
    """plateau_time (colouring, length) over the whole run, and plateau_window_time (colouring, plateau_window,
    length) over each window 0-W of PLATEAU_WINDOWS the run reaches, and its own end: a curve that rises slowly
    for long plateaus later the longer it is watched, so the thesis' plateau (over 5000 s) is compared at its
    window (issue 26: the early plateaus' diagnosis)."""
    n_c, _, n_l = curves.shape
    out["plateau_time"] = (("colouring", "length"), np.array(
        [[curve_plateau(st, curves[a, :, j], fraction) for j in range(n_l)] for a in range(n_c)]))
    windows = sorted({float(w) for w in PLATEAU_WINDOWS if w < st[-1] - 1e-9} | {float(st[-1])})
    cut = [st <= w + 1e-9 for w in windows]
    out = out.assign_coords(plateau_window=windows)
    out["plateau_window_time"] = (("colouring", "plateau_window", "length"), np.array(
        [[[curve_plateau(st[k], curves[a, k, j], fraction) if k.sum() >= 4 else np.nan for j in range(n_l)]
          for k in cut] for a in range(n_c)]))
    # the part of its rise to the whole run's maximum a curve has made by each window's end (the thesis' reading:
    # "close to their maximums by around 1000 s" of a 5000 s run)
    rise = curves.max(axis=1) - curves[:, 0]
    at = np.array([np.nonzero(k)[0][-1] for k in cut])
    out["rise_by_window"] = (("colouring", "plateau_window", "length"),
                             (curves[:, at] - curves[:, :1]) / np.where(rise > 0, rise, np.nan)[:, None, :])
    return out


def _ftle_and_ridges(out, role, params, st, X, Y, dp, h, ftle):
    """The FTLE fields, their ridges and the ridges' crossings (persistent ones marked on the main run) into out.
    Returns (out, rows (t0, direction, sigma), the forward ridges at t0 = 0 (polylines), T, the fit radius)."""
    # forward from t0 over +T, backward from t0 over -T (3.4.5, 3.4.9), at t0 = 0 and the manifold times
    T = float(ftle["horizon"])
    radius = float(ftle["radius"]) * h
    t0s = sorted({0.0, T, *map(float, ftle["times"])})
    rows, rx, ry, rid, rt0, rdir = [], [], [], [], [], []
    cross, persists, lines_by = [], [], []   # lines_by: each row's ridge polylines
    variants = ridge_variants(ftle) if role == "main" else []
    tolerance = float((ftle.get("persistence") or {}).get("tolerance_dp", 3.0)) * dp
    key = 0
    for t0 in t0s:
        i0 = snapshot_at(st, t0)
        if i0 is None:
            continue
        lines, sigmas = {}, {}
        for direction in (1, -1):
            i1 = snapshot_at(st, t0 + direction * T)
            if i1 is None or t0 + direction * T < -1e-9:
                continue
            sig = ftle_from_particles(X[i0], Y[i0], X[i1], Y[i1], direction * T, radius)
            sig = sig[0] if isinstance(sig, tuple) else sig
            rows.append((t0, direction, sig))
            sigmas[direction] = sig
            lines[direction] = ridges_of(params, X[i0], Y[i0], sig, t0, dp, ftle)
            lines_by.append(lines[direction])
            xs, ys, ids = _ragged(lines[direction], key)
            key += len(lines[direction])
            rx.append(xs)
            ry.append(ys)
            rid.append(ids)
            rt0.append(np.full(xs.size, t0))
            rdir.append(np.full(xs.size, direction, np.int8))
        if 1 in lines and -1 in lines and lines[1] and lines[-1]:
            pts = np.asarray(polyline_intersections(lines[1], lines[-1]), float).reshape(-1, 2)
            cross += [(t0, px, py) for px, py in pts]
            others = [_crossings(params, X[i0], Y[i0], sigmas, t0, dp, v) for v in variants]
            persists += list(persistent_crossings(pts, others, tolerance)) if variants else [False] * len(pts)
    if rows:
        out = out.assign_coords(ftle_case=np.arange(len(rows)))
        out["ftle_t0"] = ("ftle_case", np.array([r[0] for r in rows]))
        out["ftle_direction"] = ("ftle_case", np.array([r[1] for r in rows], np.int8))
        out["ftle"] = (("ftle_case", "particle"), np.array([r[2] for r in rows]))
        out["ftle_x"] = (("ftle_case", "particle"), np.array([X[snapshot_at(st, r[0])] for r in rows]))
        out["ftle_y"] = (("ftle_case", "particle"), np.array([Y[snapshot_at(st, r[0])] for r in rows]))
    _store_ridges(out, (rx, ry, rid, rt0, rdir), cross, persists)
    out.attrs.update({"persistence_tolerance": tolerance, "persistence_variants": "; ".join(
        f"{k} {v[k]:g}" for v in variants for k in ("ridge_quantile", "smooth", "grid") if v[k] != ftle.get(k))})
    zero = next((lines_by[k] for k, r in enumerate(rows) if r[0] == 0.0 and r[1] == 1), [])
    return out, rows, zero, T, radius


def inner_radius_of(colourings, lines, params, sectors=36):
    """The inner region's radius (Fig. 3.11: 'between the manifolds and the cam walls, approximated as a circular
    area'): with inner_from 'ridges', from the forward-FTLE ridges (the stable manifolds) at t0 = 0: about each
    cam centre, in each of `sectors` angular sectors, the distance to the nearest ridge point on that cam's side of
    x = W/2; the median over the sectors of both cams, with its quartiles as the spread. The key inner_radius
    where the run has no such ridges (too short for the FTLE horizon) or inner_from is 'key'."""
    key = float(colourings["inner_radius"])
    pts = np.concatenate(lines) if lines else np.zeros((0, 2))
    if colourings.get("inner_from", "ridges") != "ridges" or not len(pts):
        return {"inner_radius": key, "inner_source": "key", "inner_radius_key": key,
                "inner_radius_q25": math.nan, "inner_radius_q75": math.nan, "inner_sectors": 0}
    nearest = []
    for k, (cx, cy) in enumerate(geometry.barrel_centres(params["width"], params["barrel_radius"])):
        side = (pts[:, 0] < 0.5 * params["width"]) == (k == 0)
        d = np.hypot(pts[side, 0] - cx, pts[side, 1] - cy)
        sector = np.floor((np.arctan2(pts[side, 1] - cy, pts[side, 0] - cx) + math.pi) / (2 * math.pi) * sectors)
        nearest += [d[sector == j].min() for j in range(sectors) if np.any(sector == j)]
    q25, q50, q75 = np.quantile(nearest, [0.25, 0.5, 0.75])
    return {"inner_radius": float(q50), "inner_source": "ridges", "inner_radius_key": key,
            "inner_radius_q25": float(q25), "inner_radius_q75": float(q75), "inner_sectors": len(nearest)}


def mixer_summary(ds, role, figure_times, ftle, colourings, mixing_lengths, map_length, map_time, counter_time,
                  plateau_fraction, slope_window, ceiling_seed=2009, min_length_dp=1.5):
    """Everything the chapter's figures and tables read from one run (see the module docstring)."""
    params = run_params(ds)
    fluid = ds["kind"].values == 0
    st = ds["snapshot_time"].values
    X = ds["x"].values[:, fluid]
    Y = ds["y"].values[:, fluid]
    x0, y0 = X[0], Y[0]
    dp = float(ds.attrs["dp"])
    h = float(ds.attrs["h"])
    out = xr.Dataset(coords={"particle": np.arange(x0.size)})

    # positions at the figure times (and the map / counter-rotating panel times) the run reached
    want = sorted({float(t) for t in list(figure_times) + [map_time, counter_time] + list(ftle["times"])
                   if t <= st[-1] + 1e-9})
    have = [(t, snapshot_at(st, t)) for t in want]
    have = [(t, i) for t, i in have if i is not None]
    out = out.assign_coords(panel_time=[t for t, _ in have])
    out["panel_x"] = (("panel_time", "particle"), np.array([X[i] for _, i in have]).reshape(len(have), -1))
    out["panel_y"] = (("panel_time", "particle"), np.array([Y[i] for _, i in have]).reshape(len(have), -1))

    out, rows, zero_lines, T, radius = _ftle_and_ridges(out, role, params, st, X, Y, dp, h, ftle)
    colourings = {**colourings, **inner_radius_of(colourings, zero_lines, params)}
    colours = colour_fields(x0, y0, params, colourings)
    for name, col in colours.items():
        out[f"colour_{name}"] = ("particle", col)

    # the mean mixing measure against time for both colourings (Fig. 3.12) and the maps at map_time
    lengths = np.asarray(mixing_lengths, float)
    out = out.assign_coords(length=lengths, colouring=list(MIXING_COLOURINGS), time=st)
    both = np.array([[mixing_and_segregation(X[k], Y[k], colours[c], lengths) for k in range(st.size)]
                     for c in MIXING_COLOURINGS])   # (colouring, time, [M, I], length)
    curves = both[:, :, 0]
    out["mean_mixing"] = (("colouring", "time", "length"), curves)
    im = snapshot_at(st, map_time)
    if im is not None:
        out["mixing_map"] = (("colouring", "particle"),
                             np.array([mixing_measure(X[im], Y[im], colours[c], map_length)
                                       for c in MIXING_COLOURINGS]))
    out = _plateaus(out, st, curves, plateau_fraction)
    t_slope = min(float(st[-1]), float(slope_window))
    out["initial_slope"] = (("colouring", "length"),
                            np.array([[initial_slope(st, curves[a, :, j], t_slope)
                                       for j in range(lengths.size)] for a in range(len(MIXING_COLOURINGS))]))
    out = _judged_curves(out, both, st, x0, y0, colours, lengths, dp, t_slope, ceiling_seed, min_length_dp)
    out = _beyond_thesis(out, role, st, X, Y, rows, params, dp, T, radius, ftle, colourings)

    # the run's own health: density error, ledger, cost
    ke = ds["kinetic_energy"].values
    work = np.abs(ds["wall_energy"].values).max() + (np.abs(ds["boundary_energy"].values).max()
                                                     if "boundary_energy" in ds else 0.0)
    out.attrs.update({
        "role": role, "scene_config": ds.attrs["config"], "n_fluid": int(fluid.sum()), "dp": dp, "h": h,
        "t_end": float(st[-1]), "slope_window": t_slope,
        "max_density_error": float(np.max(ds["max_density_error"].values)),
        "energy_residual_rel": float(np.max(np.abs(ds["energy_residual"].values)) / max(work, np.max(ke), 1e-300)),
        "wall_time_s": float(ds.attrs.get("wall_time_s", math.nan)), "n_steps": int(ds.attrs.get("n_steps", 0)),
        "threads": int(ds.attrs.get("threads", 1)), "ranks": int(ds.attrs.get("ranks", 1)),
        "revolution_period": float(ds.attrs.get("revolution_period", 120.0)),
        "sound_speed": float(ds.attrs["sound_speed"]), "tip_speed": float(ds.attrs.get("tip_speed", math.nan)),
        "failure": str(ds.attrs.get("failure", "")),
        "figure_times": np.array([t for t in figure_times if snapshot_at(st, float(t)) is not None], float),
        **{k: colourings[k] for k in ("inner_radius", "inner_source", "inner_radius_key", "inner_radius_q25",
                                      "inner_radius_q75", "inner_sectors")}, "ridge_grid": float(ftle["grid"]),
        "ridge_quantile": float(ftle["ridge_quantile"]),
        "ridge_smooth": float(ftle.get("smooth", 0.0)),
        "ftle_horizon": T, "ftle_radius": radius, "map_length": float(map_length), "map_time": float(map_time),
        "counter_time": float(counter_time), "plateau_fraction": float(plateau_fraction),
        "ceiling_seed": int(ceiling_seed), "min_length_dp": float(min_length_dp),
    })
    return out


def _beyond_thesis(out, role, st, X, Y, rows, params, dp, T, radius, ftle, colourings):
    """The measures beyond the thesis: the FTLE's distribution and growth with the horizon (main run), the early
    plateaus' suspect (numerical diffusion where the flow does not stretch), the inner regions' exchange."""
    if role == "main":
        out = _ftle_growth(out, st, X, Y, radius, ftle.get("growth_horizons", ()))
    forward0 = next((sig for t0, d, sig in rows if t0 == 0.0 and d == 1), None)
    if forward0 is not None:
        spread = pair_spread(st, X, Y, forward0, dp, t_max=T)
        out["pair_msd"] = ("time", spread["msd"])
        out.attrs.update({f"pair_{k}": v for k, v in spread.items() if k != "msd"})
    ex = inner_exchange(st, X, Y, params, float(colourings["inner_radius"]))
    out["inner_survival"] = ("time", ex["survival"])
    out.attrs.update({"inner_exchange_mean": float(np.mean(ex["exchange"])) if ex["exchange"].size else math.nan,
                      "inner_exchange_std": float(np.std(ex["exchange"])) if ex["exchange"].size else math.nan,
                      "inner_exchange_pairs": int(ex["exchange"].size), "inner_residence_s": ex["residence"],
                      "inner_half_life_s": ex["half_life"], "flow_period": flow_period(params)})
    return out


def _ftle_growth(out, st, X, Y, radius, horizons, bins=40):
    """The forward FTLE (3.4.5) from t0 = 0 over each horizon T the snapshots reach: its histogram, and the median
    and 90th percentile of sigma T, the log-stretch ln s_max (linear in T where the flow stretches at a steady
    rate, flat where it is regular or where the neighbourhood fit saturates at the flow's size)."""
    hs = sorted({float(T) for T in horizons if float(T) > 0 and snapshot_at(st, float(T)) is not None})
    if not hs:
        return out
    sig = []
    for T in hs:
        s = ftle_from_particles(X[0], Y[0], X[snapshot_at(st, T)], Y[snapshot_at(st, T)], T, radius)
        sig.append(np.asarray(s[0] if isinstance(s, tuple) else s, float))
    top = max(float(np.nanquantile(s, 0.995)) for s in sig)
    edges = np.linspace(0.0, top if top > 0 else 1.0, bins + 1)
    out = out.assign_coords(growth_horizon=hs, ftle_bin=0.5 * (edges[1:] + edges[:-1]))
    out["ftle_hist"] = (("growth_horizon", "ftle_bin"),
                        np.array([np.histogram(s[np.isfinite(s)], edges, density=True)[0] for s in sig]))
    out["ftle_stretch_median"] = ("growth_horizon", np.array([np.nanmedian(s) * T for s, T in zip(sig, hs)]))
    out["ftle_stretch_q90"] = ("growth_horizon", np.array([np.nanquantile(s, 0.9) * T for s, T in zip(sig, hs)]))
    return out


def _judged_curves(out, both, st, x0, y0, colours, lengths, dp, t_slope, seed, min_length_dp):
    """What the verdicts read: each colouring's ceiling M_ceil (a random permutation of it over the t = 0
    positions), the headroom used (M - M0) / (M_ceil - M0) against time, its early slope, and which L the run's
    spacing resolves (L >= min_length_dp * dp); unresolved scales get NaN slopes and plateaus. The same
    permutation gives Danckwerts' I its floor and the part of its fall made, (I - I0) / (I_floor - I0). ``both``:
    (colouring, time, [M, I], length)."""
    curves = both[:, :, 0]
    out["segregation"] = (("colouring", "time", "length"), both[:, :, 1])   # Danckwerts' I, beyond the thesis
    mixed = np.array([mixing_and_segregation(x0, y0, permuted_colouring(colours[c], seed), lengths)
                      for c in MIXING_COLOURINGS])   # (colouring, [M, I], length) of the permuted colourings
    ceiling = mixed[:, 0]
    used = np.array([headroom_used(curves[a], curves[a, 0], ceiling[a]) for a in range(len(MIXING_COLOURINGS))])
    ok = resolved_lengths(lengths, dp, min_length_dp)
    out["mixing_ceiling"] = (("colouring", "length"), ceiling)
    # Danckwerts' I falls from I0 towards the I of the same permutation (its floor, ~1/n per disc); the part of
    # that fall made, judged like M's headroom
    seg = out["segregation"].values
    out["segregation_floor"] = (("colouring", "length"), mixed[:, 1])
    out["segregation_removed"] = (("colouring", "time", "length"),
                                  np.array([segregation_removed(seg[a], seg[a, 0], mixed[a, 1])
                                            for a in range(len(MIXING_COLOURINGS))]))
    out["headroom_used"] = (("colouring", "time", "length"), used)
    out["resolved"] = ("length", ok)
    out["headroom_slope"] = (("colouring", "length"),
                             np.array([[initial_slope(st, used[a, :, j], t_slope) if ok[j] and np.isfinite(
                                 used[a, :, j]).all() else np.nan for j in range(lengths.size)]
                                       for a in range(len(MIXING_COLOURINGS))]))
    judged = xr.DataArray(ok, dims="length")
    out["plateau_time"] = out["plateau_time"].where(judged)
    out["plateau_window_time"] = out["plateau_window_time"].where(judged)
    out["rise_by_window"] = out["rise_by_window"].where(judged)
    return out


# ------------------------------------------------------------------ measures the captions state
def blob_mismatch(xa, ya, xb, yb):
    """How far two dyed patches (particle positions of the same colouring in two runs) lie apart: the mean, over
    the particles of both, of the distance to the nearest particle of the other (mm). Two samplings of one
    shape give about half a particle spacing; a moved or reshaped part adds its displacement."""
    from scipy.spatial import cKDTree

    if xa.size == 0 or xb.size == 0:
        return math.nan
    pa, pb = np.column_stack([xa, ya]), np.column_stack([xb, yb])
    da = cKDTree(pb).query(pa)[0]
    db = cKDTree(pa).query(pb)[0]
    return float((da.sum() + db.sum()) / (da.size + db.size))


def panel_positions(summary, t, colour=None):
    """(x, y) of the particles at panel time t, those of colour 1 of `colour` only if given; None if t is not a
    panel time."""
    pt = summary["panel_time"].values
    k = snapshot_at(pt, t) if pt.size else None
    if k is None:
        return None
    x, y = summary["panel_x"].values[k], summary["panel_y"].values[k]
    if colour is None:
        return x, y
    sel = summary[f"colour_{colour}"].values == 1
    return x[sel], y[sel]


def split_fraction(summary, t, colour="blob"):
    """The fraction of the dyed particles in the left barrel (x < W/2) at time t."""
    pos = panel_positions(summary, t, colour)
    if pos is None or pos[0].size == 0:
        return math.nan
    W = run_params_from_summary(summary)["width"]
    return float(np.mean(pos[0] < 0.5 * W))


def run_params_from_summary(summary):
    return yaml.safe_load(summary.attrs["scene_config"])


def side_changes(summary, t, band=0.0):
    """Particles that crossed the vertical x = W/2 by time t and lie more than `band` mm beyond it (the left/right
    colouring of Fig. 3.9; a band ignores the jitter of the interface itself): their fraction of all, and the
    mean height of the crossers (mm)."""
    pos = panel_positions(summary, t)
    if pos is None:
        return math.nan, math.nan
    W = run_params_from_summary(summary)["width"]
    left0 = summary["colour_chambers"].values == 0
    crossed = np.where(left0, pos[0] > 0.5 * W + band, pos[0] < 0.5 * W - band)
    return float(crossed.mean()), float(np.mean(pos[1][crossed])) if crossed.any() else math.nan


def crossing_persistent(summary):
    """Which crossings persist over the ridge settings (all False in a summary without that check)."""
    if "crossing_persistent" in summary:
        return summary["crossing_persistent"].values.astype(bool)
    return np.zeros(summary["crossing_t0"].size, bool)


def ridge_points(summary, t0, direction):
    sel = (np.abs(summary["ridge_t0"].values - t0) < 1e-3 * max(1.0, t0)) & \
          (summary["ridge_direction"].values == direction)
    return summary["ridge_x"].values[sel], summary["ridge_y"].values[sel]


def ridge_cover_near(summary, t0, direction, x_line, band, y_lo, y_hi, step=1.0):
    """How much of the vertical x = x_line between y_lo and y_hi a ridge of one FTLE field follows: the fraction of
    `step`-mm bins of y holding a ridge point within `band` mm of the line."""
    x, y = ridge_points(summary, t0, direction)
    edges = np.arange(y_lo, y_hi + 1e-9, step)
    if x.size == 0 or edges.size < 2:
        return math.nan
    near = np.abs(x - x_line) < band
    hit = np.histogram(y[near], edges)[0] > 0
    return float(hit.mean())


def nearest_crossing(summary, t0, point, persistent=False):
    """Distance (mm) from `point` to the nearest stable/unstable crossing at t0 (only those that persist over the
    ridge settings, with `persistent`)."""
    sel = np.abs(summary["crossing_t0"].values - t0) < 1e-3 * max(1.0, t0)
    if persistent:
        sel &= crossing_persistent(summary)
    if not sel.any():
        return math.nan
    return float(np.min(np.hypot(summary["crossing_x"].values[sel] - point[0],
                                 summary["crossing_y"].values[sel] - point[1])))
