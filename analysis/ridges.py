"""FTLE ridges as polylines and the crossings of two sets of them (beyond the thesis: its Sec. 8.1.1 names
ridge extraction as the missing piece; Fig. 3.8's manifolds were drawn by eye).

* ``particles_to_grid``: scattered particle values onto a regular grid (linear on the Delaunay triangulation,
  NaN outside the convex hull or a mask), optionally smoothed by a Gaussian that ignores NaN;
* ``ridge_lines``: height ridges of a gridded field by the height-and-Hessian criterion (second-derivative
  ridges: the field is a maximum along the direction of its most negative curvature), as polylines;
* ``polyline_intersections``: the crossing points of the segments of one set of polylines with those of
  another, e.g. forward-FTLE ridges (stable manifolds) with backward-FTLE ridges (unstable manifolds).
"""
from __future__ import annotations

import numpy as np
from scipy.interpolate import griddata
from scipy.ndimage import gaussian_filter

__all__ = ["particles_to_grid", "gaussian_to_grid", "ridge_lines", "polyline_intersections", "polyline_length"]


def particles_to_grid(x, y, f, xg, yg, mask=None, smooth=0.0):
    """Values f at scattered (x, y) on the grid of 1D coordinates xg (nx), yg (ny): an (ny, nx) array, [j, i] at
    (xg[i], yg[j]). Linear interpolation on the Delaunay triangulation of the finite-valued particles; NaN outside
    their convex hull and where ``mask`` (bool (ny, nx), True = inside the fluid) is False. ``smooth`` > 0: a
    Gaussian of that standard deviation (in the units of x, y) by normalised convolution, so NaN nodes neither
    contribute nor are filled."""
    x, y, f = (np.asarray(a, float).ravel() for a in (x, y, f))
    ok = np.isfinite(f) & np.isfinite(x) & np.isfinite(y)
    xg, yg = np.asarray(xg, float), np.asarray(yg, float)
    X, Y = np.meshgrid(xg, yg)
    G = griddata((x[ok], y[ok]), f[ok], (X, Y), method="linear")
    if mask is not None:
        G = np.where(np.asarray(mask, bool), G, np.nan)
    if smooth and smooth > 0:
        valid = np.isfinite(G)
        sig = (float(smooth) / abs(yg[1] - yg[0]), float(smooth) / abs(xg[1] - xg[0]))
        num = gaussian_filter(np.where(valid, G, 0.0), sig, mode="constant")
        den = gaussian_filter(valid.astype(float), sig, mode="constant")
        with np.errstate(invalid="ignore", divide="ignore"):
            G = np.where(valid, num / den, np.nan)
    return G


def gaussian_to_grid(x, y, f, xg, yg, sigma, mask=None, reach=3.0, min_weight=0.05):
    """Values f at scattered (x, y) on the grid (xg, yg) as the Gaussian-weighted average of the particles within
    reach * sigma of each node (Shepard's normalised form, so a constant is exact and a linear field exact where
    the particles surround the node symmetrically): interpolation and smoothing in one pass, without the
    triangulation of particles_to_grid (whose cost on a scattered set varies by 10x). NaN where the weight sum is
    below min_weight times that of a node with the particles of a full disc at the mean spacing, and where
    ``mask`` is False."""
    from scipy.spatial import cKDTree

    x, y, f = (np.asarray(a, float).ravel() for a in (x, y, f))
    ok = np.isfinite(f) & np.isfinite(x) & np.isfinite(y)
    x, y, f = x[ok], y[ok], f[ok]
    X, Y = np.meshgrid(np.asarray(xg, float), np.asarray(yg, float))
    nodes = np.column_stack([X.ravel(), Y.ravel()])
    inside = np.ones(nodes.shape[0], bool) if mask is None else np.asarray(mask, bool).ravel()
    tree = cKDTree(np.column_stack([x, y]))
    pairs = tree.query_ball_point(nodes[inside], reach * sigma, return_sorted=False)
    counts = np.fromiter((len(p) for p in pairs), int, len(pairs))
    node = np.repeat(np.arange(len(pairs)), counts)
    part = np.fromiter((i for p in pairs for i in p), int, int(counts.sum()))
    w = np.exp(-0.5 * ((nodes[inside][node, 0] - x[part]) ** 2 + (nodes[inside][node, 1] - y[part]) ** 2)
               / sigma ** 2)
    sw = np.bincount(node, w, len(pairs))
    swf = np.bincount(node, w * f[part], len(pairs))
    # a full disc of particles at the mean spacing carries 2 pi sigma^2 / spacing^2 of weight
    area = (np.ptp(x) * np.ptp(y)) if x.size > 1 else 1.0
    full = 2.0 * np.pi * sigma ** 2 * x.size / max(area, 1e-300)
    out = np.full(nodes.shape[0], np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        out[inside] = np.where(sw >= min_weight * full, swf / sw, np.nan)
    return out.reshape(X.shape)


def _derivatives(xg, yg, field):
    """Gradient (central) and Hessian (compact second differences) at the interior nodes; NaN on the border."""
    f = np.asarray(field, float)
    hx, hy = xg[1] - xg[0], yg[1] - yg[0]
    gx = np.full_like(f, np.nan)
    gy = np.full_like(f, np.nan)
    fxx = np.full_like(f, np.nan)
    fyy = np.full_like(f, np.nan)
    fxy = np.full_like(f, np.nan)
    c = (slice(1, -1), slice(1, -1))
    gx[c] = (f[1:-1, 2:] - f[1:-1, :-2]) / (2 * hx)
    gy[c] = (f[2:, 1:-1] - f[:-2, 1:-1]) / (2 * hy)
    fxx[c] = (f[1:-1, 2:] - 2 * f[1:-1, 1:-1] + f[1:-1, :-2]) / hx ** 2
    fyy[c] = (f[2:, 1:-1] - 2 * f[1:-1, 1:-1] + f[:-2, 1:-1]) / hy ** 2
    fxy[c] = (f[2:, 2:] - f[2:, :-2] - f[:-2, 2:] + f[:-2, :-2]) / (4 * hx * hy)
    return gx, gy, fxx, fxy, fyy


def _min_eig(fxx, fxy, fyy):
    """Most negative eigenvalue lambda of [[fxx, fxy], [fxy, fyy]] and its unit eigenvector (ex, ey)."""
    half = 0.5 * (fxx - fyy)
    r = np.hypot(half, fxy)
    lam = 0.5 * (fxx + fyy) - r
    # two forms of the eigenvector; take the better-conditioned one
    ax, ay = fxy, lam - fxx
    bx, by = lam - fyy, fxy
    use_a = ax * ax + ay * ay >= bx * bx + by * by
    ex, ey = np.where(use_a, ax, bx), np.where(use_a, ay, by)
    nrm = np.hypot(ex, ey)
    iso = ~(nrm > 0)  # isotropic Hessian: any direction; take x
    nrm = np.where(iso, 1.0, nrm)
    return lam, np.where(iso, 1.0, ex / nrm), np.where(iso, 0.0, ey / nrm)


def polyline_length(line):
    """Arc length of a (k, 2) polyline."""
    line = np.asarray(line, float)
    return float(np.sum(np.hypot(*np.diff(line, axis=0).T))) if len(line) > 1 else 0.0


def ridge_lines(xg, yg, field, min_height=None, min_curvature=None, min_length=0.0, height_quantile=0.9):
    """Height ridges of ``field`` ((ny, nx) on the uniform grid xg, yg) as a list of (k, 2) polylines (x, y).

    At each interior node: gradient g and Hessian H by central differences, lambda the most negative eigenvalue
    of H and e its eigenvector. A ridge is the zero set of g.e where lambda < -min_curvature (default 0) and
    field > min_height (default: the ``height_quantile`` (0.9) quantile of the finite field values). The zero
    set is found cell by cell by marching squares on g.e, after flipping the corner eigenvectors of each cell to
    agree in sign with its first corner (e's sign is arbitrary); a cell is skipped if a corner is NaN or the mean
    of its four corners fails the height or the curvature test. Ambiguous (saddle) cells are resolved by the
    cell-centre mean. The segments are joined through their shared edge points into polylines (closed loops
    repeat their first point); polylines shorter than ``min_length`` are dropped."""
    xg, yg = np.asarray(xg, float), np.asarray(yg, float)
    f = np.asarray(field, float)
    if f.shape != (len(yg), len(xg)):
        raise ValueError(f"field shape {f.shape} is not (len(yg), len(xg)) = {(len(yg), len(xg))}")
    if min_height is None:
        min_height = float(np.nanquantile(f, height_quantile))
    min_curvature = 0.0 if min_curvature is None else float(min_curvature)
    gx, gy, fxx, fxy, fyy = _derivatives(xg, yg, f)
    lam, ex, ey = _min_eig(fxx, fxy, fyy)
    # corners of cell (j, i): 0 (j, i), 1 (j, i+1), 2 (j+1, i+1), 3 (j+1, i)
    def corners(a):
        return np.stack([a[:-1, :-1], a[:-1, 1:], a[1:, 1:], a[1:, :-1]], axis=-1)

    EX, EY, GX, GY = corners(ex), corners(ey), corners(gx), corners(gy)
    sign = np.where(EX * EX[..., :1] + EY * EY[..., :1] < 0, -1.0, 1.0)
    s = sign * (GX * EX + GY * EY)
    ok = np.all(np.isfinite(s), axis=-1)
    ok &= corners(f).mean(axis=-1) > min_height
    ok &= corners(lam).mean(axis=-1) < -min_curvature
    pos = s > 0
    # edge k joins corners k and k+1 (mod 4): 0 bottom, 1 right, 2 top, 3 left
    cross = pos != np.roll(pos, -1, axis=-1)
    ncross = cross.sum(axis=-1)
    ok &= ncross >= 2
    # global edge ids: horizontal edge (j, i) from node (j, i) to (j, i+1); vertical (j, i) from (j, i) to (j+1, i)
    ny, nx = f.shape
    jj, ii = np.nonzero(ok)

    def edge_id(j, i, k):
        if k == 0:
            return ("h", j, i)
        if k == 1:
            return ("v", j, i + 1)
        if k == 2:
            return ("h", j + 1, i)
        return ("v", j, i)

    cx = np.array([0, 1, 1, 0])
    cy = np.array([0, 0, 1, 1])
    points = {}
    adj = {}

    def point(j, i, k, sv):
        key = edge_id(j, i, k)
        if key not in points:
            a, b = k, (k + 1) % 4
            w = sv[a] / (sv[a] - sv[b])
            px = xg[i + cx[a]] + w * (xg[i + cx[b]] - xg[i + cx[a]])
            py = yg[j + cy[a]] + w * (yg[j + cy[b]] - yg[j + cy[a]])
            points[key] = (px, py)
        return key

    def link(p, q):
        adj.setdefault(p, []).append(q)
        adj.setdefault(q, []).append(p)

    for j, i in zip(jj, ii):
        sv = s[j, i]
        ks = np.nonzero(cross[j, i])[0]
        if len(ks) == 2:
            link(point(j, i, ks[0], sv), point(j, i, ks[1], sv))
        else:  # saddle: corners 0, 2 of one sign and 1, 3 of the other
            centre_like_0 = (sv.mean() > 0) == pos[j, i, 0]
            pairs = [(0, 1), (2, 3)] if centre_like_0 else [(3, 0), (1, 2)]
            for a, b in pairs:
                link(point(j, i, a, sv), point(j, i, b, sv))
    lines = _join(adj, points)
    return [ln for ln in lines if polyline_length(ln) >= float(min_length)]


def _join(adj, points):
    """Walk the graph of edge points (degree <= 2) into polylines: open chains first, then loops."""
    seen = set()
    lines = []

    def walk(start):
        chain = [start]
        seen.add(start)
        prev, cur = None, start
        while True:
            nxt = [q for q in adj[cur] if q != prev and q not in seen]
            if not nxt:
                if prev is not None and start in adj[cur] and len(chain) > 2:
                    chain.append(start)  # closed loop
                return chain
            prev, cur = cur, nxt[0]
            chain.append(cur)
            seen.add(cur)

    for node in adj:
        if node not in seen and len(adj[node]) == 1:
            lines.append(walk(node))
    for node in adj:
        if node not in seen:
            lines.append(walk(node))
    return [np.array([points[k] for k in ln]) for ln in lines if len(ln) > 1]


def _segments(lines):
    segs = [np.stack([ln[:-1], ln[1:]], axis=1) for ln in (np.asarray(l, float) for l in lines) if len(ln) > 1]
    return np.concatenate(segs) if segs else np.zeros((0, 2, 2))


def polyline_intersections(lines_a, lines_b, chunk=2_000_000):
    """All crossing points of the segments of polylines ``lines_a`` with those of ``lines_b`` (lists of (k, 2)
    arrays), as an (m, 2) array sorted by x then y. Segment pairs are tested in chunks of about ``chunk`` pairs
    after a bounding-box prefilter; parallel (collinear) segments give no point; a crossing at a vertex shared
    by two consecutive segments is reported once (points closer than 1e-9 of the extent are merged)."""
    A, B = _segments(lines_a), _segments(lines_b)
    if len(A) == 0 or len(B) == 0:
        return np.zeros((0, 2))
    amin, amax = A.min(axis=1), A.max(axis=1)
    bmin, bmax = B.min(axis=1), B.max(axis=1)
    step = max(1, int(chunk) // len(B))
    out = []
    for s0 in range(0, len(A), step):
        sl = slice(s0, s0 + step)
        over = ((amin[sl, None, 0] <= bmax[None, :, 0]) & (bmin[None, :, 0] <= amax[sl, None, 0])
                & (amin[sl, None, 1] <= bmax[None, :, 1]) & (bmin[None, :, 1] <= amax[sl, None, 1]))
        ia, ib = np.nonzero(over)
        if len(ia) == 0:
            continue
        ia += s0
        p, r = A[ia, 0], A[ia, 1] - A[ia, 0]
        q, u = B[ib, 0], B[ib, 1] - B[ib, 0]
        den = r[:, 0] * u[:, 1] - r[:, 1] * u[:, 0]
        qp = q - p
        with np.errstate(divide="ignore", invalid="ignore"):
            ta = (qp[:, 0] * u[:, 1] - qp[:, 1] * u[:, 0]) / den
            tb = (qp[:, 0] * r[:, 1] - qp[:, 1] * r[:, 0]) / den
        hit = (den != 0) & (ta >= 0) & (ta <= 1) & (tb >= 0) & (tb <= 1)
        out.append(p[hit] + ta[hit, None] * r[hit])
    if not out:
        return np.zeros((0, 2))
    pts = np.concatenate(out)
    if len(pts) == 0:
        return pts.reshape(0, 2)
    scale = 1e-9 * max(np.ptp(np.concatenate([A.reshape(-1, 2), B.reshape(-1, 2)]), axis=0).max(), 1e-300)
    _, keep = np.unique(np.round(pts / scale), axis=0, return_index=True)
    pts = pts[np.sort(keep)]
    return pts[np.lexsort((pts[:, 1], pts[:, 0]))]
