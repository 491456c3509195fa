"""Forced 2D turbulence (thesis Chapter 6): statistics over pairs of particles -- the structure functions, the
pair-dispersion exit times of Section 6.2.7 and the pressure jumps between neighbours (Fig. 6.9b).

* Second-order structure function S2(r) = <|v_a - v_b|^2> over every fluid pair in bins of separation, exactly
  and without a pair loop: sum_pairs |v_a - v_b|^2 = sum_pairs (|v_a|^2 + |v_b|^2) - 2 sum_pairs v_a.v_b, each a
  weighted pair count of a dual-tree traversal (scipy cKDTree.count_neighbors with weights). The longitudinal
  S2_L = <(dv . r^)^2> comes from stratified random pairs. In isotropic incompressible 2D flow the transverse
  part is S2_T = d(r S2_L)/dr, so a power law r^s has S2 = (2 + s) S2_L: S2/4 in the smooth r^2 range, 3 S2/8 in
  the r^(2/3) range; the slopes are the same.

Pure functions on numpy arrays. No solver import.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


def structure_function(x, y, u, v, r_edges, period=None):
    """S2 in each bin r_edges[i] < r <= r_edges[i+1] over all pairs of the given points: (S2, pair counts).
    Exact weighted dual-tree counts (module docstring); `period` (Lx, Ly) for a periodic box (minimum image)."""
    x, y, u, v = (np.asarray(a, float).ravel() for a in (x, y, u, v))
    pts = np.column_stack([x, y])
    if period is not None:
        lo = np.array([x.min(), y.min()])
        pts = np.mod(pts - lo, period)
    tree = cKDTree(pts, boxsize=period)
    r = np.asarray(r_edges, float)
    ones = np.ones(x.size)
    q = u * u + v * v

    def pair_sum(wa, wb):
        # count_neighbors over ordered pairs (a, b) and (b, a): halve; bins with cumulative=False
        c = tree.count_neighbors(tree, r, weights=(wa, wb), cumulative=False)
        return 0.5 * np.asarray(c, float)[1:]

    n = pair_sum(ones, ones)
    s = 2.0 * pair_sum(q, ones) - 2.0 * (pair_sum(u, u) + pair_sum(v, v))
    with np.errstate(invalid="ignore", divide="ignore"):
        s2 = np.where(n > 0, s / n, np.nan)
    return s2, n


def longitudinal_structure_function(x, y, u, v, r_edges, per_bin=20_000, seed=0, period=None):
    """S2_L(r) = <((v_b - v_a) . r_ab / r)^2> per bin r_edges[i] <= r < r_edges[i+1], estimated from up to
    `per_bin` random pairs per bin (sample_pairs: stratified, so small separations are sampled as well as large;
    the projection on r_ab is not a sum of per-particle weights, so the dual-tree trick of structure_function
    does not apply). Returns (S2_L, S2 of the same pairs, pairs used); the second is a check against the exact
    S2 of structure_function (the sampling error shrinks as 1/sqrt(pairs))."""
    x, y, u, v = (np.asarray(q, float).ravel() for q in (x, y, u, v))
    rng = np.random.default_rng(seed)
    area = None if period is None else float(period[0] * period[1])
    a, b = sample_pairs(x, y, np.asarray(r_edges, float), per_bin, rng, period, area=area)
    dx, dy = x[b] - x[a], y[b] - y[a]
    if period is not None:
        dx = dx - period[0] * np.round(dx / period[0])
        dy = dy - period[1] * np.round(dy / period[1])
    r = np.hypot(dx, dy)
    du, dv = u[b] - u[a], v[b] - v[a]
    long2 = ((du * dx + dv * dy) / r) ** 2
    full2 = du * du + dv * dv
    which = np.searchsorted(r_edges, r, side="right") - 1
    nb = len(r_edges) - 1
    ok = (which >= 0) & (which < nb)
    counts = np.bincount(which[ok], minlength=nb).astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        sl = np.bincount(which[ok], long2[ok], minlength=nb) / counts
        sf = np.bincount(which[ok], full2[ok], minlength=nb) / counts
    return sl, sf, counts


def structure_fit(r_tilde, s2, lo, hi):
    """Least-squares slope of log S2 against log r~ over lo <= r~ <= hi (nan with fewer than 3 bins)."""
    r, s = np.asarray(r_tilde, float), np.asarray(s2, float)
    sel = (r >= lo) & (r <= hi) & np.isfinite(s) & (s > 0)
    if np.count_nonzero(sel) < 3:
        return float("nan")
    return float(np.polyfit(np.log(r[sel]), np.log(s[sel]), 1)[0])


def _separation(xa, ya, xb, yb, period=None):
    dx, dy = xa - xb, ya - yb
    if period is not None:
        dx = dx - period[0] * np.round(dx / period[0])
        dy = dy - period[1] * np.round(dy / period[1])
    return np.hypot(dx, dy)


def sample_pairs(x, y, edges, per_bin, rng, period=None, area=None):
    """Up to `per_bin` random pairs (a, b) of distinct points per separation bin edges[i] <= r < edges[i+1]: by
    neighbour queries around random points where the bin holds few pairs, by rejection among uniformly random
    pairs where it holds many (stratified in log r0, as Fig. 6.12 needs pairs at every scale)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = x.size
    pts = np.column_stack([x, y])
    if period is not None:
        pts = np.mod(pts - pts.min(axis=0), period)
    tree = cKDTree(pts, boxsize=period)
    area = area if area is not None else float(np.ptp(x) * np.ptp(y))
    out_a, out_b = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        frac = np.pi * (hi * hi - lo * lo) / area
        if frac * n > 50:  # many pairs in this bin: rejection among random pairs
            m = int(min(5e6, np.ceil(3 * per_bin / min(frac, 1.0)) + 100))
            a, b = rng.integers(0, n, m), rng.integers(0, n, m)
            r = _separation(x[a], y[a], x[b], y[b], period)
            keep = np.flatnonzero((a != b) & (r >= lo) & (r < hi))[:per_bin]
            out_a.append(a[keep])
            out_b.append(b[keep])
            continue
        na = int(min(n, np.ceil(3 * per_bin / max(frac * n, 1e-3))))
        centres = rng.choice(n, na, replace=False)
        a_, b_ = [], []
        for c, near in zip(centres, tree.query_ball_point(pts[centres], hi)):
            near = np.asarray(near, dtype=np.int64)
            if near.size == 0:
                continue
            r = _separation(x[c], y[c], x[near], y[near], period)
            ok = near[(r >= lo) & (r < hi) & (near != c)]
            if ok.size:
                a_.append(c)
                b_.append(int(rng.choice(ok)))
            if len(a_) >= per_bin:
                break
        out_a.append(np.asarray(a_, np.int64))
        out_b.append(np.asarray(b_, np.int64))
    return np.concatenate(out_a), np.concatenate(out_b)


def exit_times(times, tx, ty, dp, p=1.2, n_pairs=100_000, region=0.75, seed=0, period=None, r_max=None):
    """Pair-dispersion exit times of Section 6.2.7 from tracked positions (frames on axis 0).

    Random pairs with both particles in |x|, |y| <= region at the first frame, stratified in log r0 by bins of
    ratio p from 0.5 dp; each pair is followed to the first frame where |dr| > p |dr|0, which gives (6.2.5)
    lambda = ln(|dr|^2 / |dr|0^2) / (2 dt) and the exit time T = ln p / lambda -- (6.2.6) prints ln p / (2 lambda),
    a factor 2 too small (its own derivation with dt = T, |dr|/|dr|0 = p gives ln p / lambda); the printed form is
    kept as T_printed. Pairs that never reach p |dr|0 within the frames are censored (counted, not averaged).
    Returns a dict of per-bin arrays: r_tilde (bin centre / dp), T_mean, T_printed_mean, pairs, censored."""
    t = np.asarray(times, float)
    X, Y = np.asarray(tx, float), np.asarray(ty, float)
    x0, y0 = X[0], Y[0]
    inside = np.flatnonzero((np.abs(x0) <= region) & (np.abs(y0) <= region))
    r_max = r_max if r_max is not None else 2 * region * np.sqrt(2)
    nb = int(np.floor(np.log(r_max / (0.5 * dp)) / np.log(p)))
    edges = 0.5 * dp * p ** np.arange(nb + 1)
    rng = np.random.default_rng(seed)
    a, b = sample_pairs(x0[inside], y0[inside], edges, max(1, n_pairs // nb), rng, period,
                        area=(2 * region) ** 2)
    a, b = inside[a], inside[b]
    d = _separation(X[:, a], Y[:, a], X[:, b], Y[:, b], period)  # (frames, pairs)
    r0 = d[0]
    over = d > p * r0[None, :]
    hit = over.any(axis=0)
    first = np.argmax(over, axis=0)
    lam = np.full(r0.size, np.nan)
    dt = t[first] - t[0]
    ok = hit & (dt > 0)
    lam[ok] = np.log(d[first[ok], np.flatnonzero(ok)] ** 2 / r0[ok] ** 2) / (2 * dt[ok])
    T = np.log(p) / lam
    which = np.clip(np.searchsorted(edges, r0, side="right") - 1, 0, nb - 1)
    out = {k: np.full(nb, np.nan) for k in ("T_mean", "T_printed_mean")}
    out["pairs"] = np.bincount(which, minlength=nb).astype(float)
    out["censored"] = np.bincount(which[~hit], minlength=nb).astype(float)
    for i in range(nb):
        sel = ok & (which == i)
        if np.any(sel):
            out["T_mean"][i] = float(np.mean(T[sel]))
            out["T_printed_mean"][i] = 0.5 * out["T_mean"][i]
    out["r_tilde"] = np.sqrt(edges[1:] * edges[:-1]) / dp
    return out


def neighbour_pressure_jumps(x, y, p, dp, kind=None, radius=1.5):
    """|P_a - P_b| over every fluid pair closer than radius dp: (95th percentile, fraction above 1000) -- the
    thesis' 'pressure changes of over 1000 not uncommon between neighbouring particles' (Fig. 6.9b)."""
    x, y, p = (np.asarray(t, float).ravel() for t in (x, y, p))
    if kind is not None:
        sel = np.asarray(kind).ravel() == 0
        x, y, p = x[sel], y[sel], p[sel]
    pairs = cKDTree(np.column_stack([x, y])).query_pairs(radius * dp, output_type="ndarray")
    if pairs.size == 0:
        return float("nan"), float("nan")
    jump = np.abs(p[pairs[:, 0]] - p[pairs[:, 1]])
    return float(np.percentile(jump, 95)), float(np.mean(jump > 1000.0))
