"""Particle clumping measures (thesis Sec. 2.10 and Chapter 7).

Pure functions of particle positions (numpy arrays; a periodic box is given by its side lengths):

* ``nearest_neighbour_distances``: distance of each particle to its nearest other particle;
* ``radial_density``: the Radial Particle Density Function R_rho of thesis (7.1.1): the histogram H(r) of the
  separations of all pairs closer than 2h, R_rho = H(r) 4 h^2 / (N (r_u^2 - r_l^2)) with N the number of those
  pairs, so that R_rho = 1 for a particle density equal to the mean (optionally as the thesis: only pairs 0.25 from
  the walls, a uniform random sample of them);
* ``clumping_measure``: the fraction of particles whose nearest neighbour is closer than ``close`` dp (a
  regular lattice gives 0), and R_rho averaged over r < close dp.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from .kernel_transforms import clumping_length

__all__ = ["nearest_neighbour_distances", "radial_density", "pooled_radial_density", "density_peak", "block_peaks",
           "clumping_measure", "kernel_clumping_summary", "clumping_prediction", "PREDICTION_TOLERANCE", "PEAK_BLOCKS"]


def _tree(x, y, box=None, origin=(0.0, 0.0)):
    pts = np.column_stack([np.asarray(x, float), np.asarray(y, float)])
    if box is None:
        return cKDTree(pts)
    box = np.asarray(box, float)
    pts = np.mod(pts - np.asarray(origin, float), box)  # cKDTree's periodic box starts at 0
    pts[pts >= box] = 0.0  # round-off of mod can return the box length itself
    return cKDTree(pts, boxsize=box)


def nearest_neighbour_distances(x, y, box=None, origin=(0.0, 0.0)):
    """Distance from each particle to its nearest other particle (periodic in a box of sides ``box`` whose lower
    corner is ``origin``, if given)."""
    tree = _tree(x, y, box, origin)
    d, _ = tree.query(tree.data, k=2)
    return d[:, 1]


def _pair_q(x, y, h, box=None, origin=(0.0, 0.0), region=None):
    """q = r/h of every pair of one frame closer than 2h (both particles in |x|, |y| <= region if given)."""
    tree = _tree(x, y, box, origin)
    pairs = tree.query_pairs(2.0 * float(h), output_type="ndarray")
    if region is not None and len(pairs):
        xa, ya = np.asarray(x, float), np.asarray(y, float)
        inside = (np.abs(xa) <= region) & (np.abs(ya) <= region)
        pairs = pairs[inside[pairs[:, 0]] & inside[pairs[:, 1]]]
    if len(pairs) == 0:
        return np.zeros(0)
    d = tree.data[pairs[:, 0]] - tree.data[pairs[:, 1]]
    if box is not None:
        b = np.asarray(box, float)
        d -= b * np.round(d / b)
    return np.hypot(d[:, 0], d[:, 1]) / float(h)


def pooled_radial_density(frames, h, bins=40, box=None, origin=(0.0, 0.0), region=None, n_pairs=None, seed=0):
    """R_rho(q) of (7.1.1) from the pairs of several frames [(x, y), ...] pooled (a statistically steady flow):
    returns (q_edges, R_rho, H) with H the histogram of the N pairs used. ``n_pairs`` draws N of all the pooled
    pairs uniformly (seeded), as the thesis' 90,000; R_rho = H 4 h^2 / (N (r_u^2 - r_l^2)), 1 for uniform points."""
    if n_pairs is not None and int(n_pairs) < 1:
        raise ValueError(f"n_pairs must be a positive number of pairs, got {n_pairs}")
    q = [_pair_q(x, y, h, box, origin, region) for x, y in frames]
    q = np.concatenate(q) if q else np.zeros(0)
    if n_pairs is not None and len(q) > n_pairs:
        q = q[np.random.default_rng(seed).choice(len(q), int(n_pairs), replace=False)]
    edges = np.linspace(0.0, 2.0, int(bins) + 1)
    hist, _ = np.histogram(q, bins=edges)
    if len(q) == 0:
        return edges, np.zeros(int(bins)), hist
    area = edges[1:] ** 2 - edges[:-1] ** 2  # (r_u^2 - r_l^2) / h^2
    return edges, hist * 4.0 / (len(q) * area), hist


def radial_density(x, y, h, bins=40, box=None, origin=(0.0, 0.0), region=None, n_pairs=None, seed=0):
    """R_rho(q) of thesis (7.1.1) over q = r/h in [0, 2): returns (q_edges, R_rho), R_rho of length ``bins``.

    Every pair closer than 2h is counted once; R_rho = H 4 h^2 / (N (r_u^2 - r_l^2)), N = pairs closer than 2h.
    As Fig. 7.2: ``region`` keeps only pairs with both particles in |x|, |y| <= region (0.75: 0.25 from the walls
    of the [-1, 1]^2 box), and ``n_pairs`` draws that many of them uniformly (seeded), the thesis' 90,000."""
    edges, R, _ = pooled_radial_density([(x, y)], h, bins, box, origin, region, n_pairs, seed)
    return edges, R


def density_peak(q, R, q_min=0.15):
    """(q_peak, R_peak): the largest R_rho at q >= q_min (the clumping length of Ch. 7 in units of h), refined by
    the parabola through the largest bin and its neighbours."""
    q, R = np.asarray(q, float), np.asarray(R, float)
    ok = np.flatnonzero((q >= q_min) & np.isfinite(R))
    if ok.size == 0:
        return math.nan, math.nan
    i = int(ok[np.argmax(R[ok])])
    if 0 < i < len(q) - 1:
        y0, y1, y2 = R[i - 1], R[i], R[i + 1]
        den = y0 - 2.0 * y1 + y2
        if den < 0:
            s = 0.5 * (y0 - y2) / den  # vertex offset in bins, within [-1/2, 1/2] at a local maximum
            return float(q[i] + s * (q[i + 1] - q[i])), float(y1 - 0.25 * (y0 - y2) * s)
    return float(q[i]), float(R[i])


def clumping_measure(x, y, dp, h, close=0.5, box=None, origin=(0.0, 0.0)):
    """Clumping of a particle set with mean spacing ``dp`` and smoothing length ``h``, as a dict:

    close_fraction: fraction of particles whose nearest neighbour is closer than ``close`` dp;
    n_close, n_particles; min_nn_dp, mean_nn_dp: smallest and mean nearest-neighbour distance in dp;
    R_close: R_rho (7.1.1) averaged over r < close dp (0 for a lattice, 1 for a uniform random set)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    nn = nearest_neighbour_distances(x, y, box, origin) / float(dp)
    n_close = int(np.count_nonzero(nn < close))
    tree = _tree(x, y, box, origin)
    n_2h = len(tree.query_pairs(2.0 * float(h), output_type="ndarray"))
    n_near = len(tree.query_pairs(float(close) * float(dp), output_type="ndarray"))
    q_close = float(close) * float(dp) / float(h)
    r_close = (n_near * 4.0 / (n_2h * q_close ** 2)) if n_2h else math.nan
    return {"close_fraction": n_close / x.size if x.size else math.nan, "n_close": n_close,
            "n_particles": int(x.size), "min_nn_dp": float(nn.min()) if nn.size else math.nan,
            "mean_nn_dp": float(nn.mean()) if nn.size else math.nan, "R_close": float(r_close),
            "close_distance_dp": float(close)}


def run_clumping(ds, close=0.5, bins=25, snapshot=-1):
    """Clumping of the fluid particles of one run's snapshot (default the final one), in the netCDF layout of
    docs/interfaces.md: (summary dict, xarray.Dataset). The summary is ``clumping_measure`` plus time, dp, h; the
    dataset holds x, y and nn_dp (nearest-neighbour distance in dp) on `particle` and R_rho on `q` (bin centres
    of r/h), for the figure. Periodic directions (attrs periodic_x, periodic_y; both or neither) are wrapped."""
    import xarray as xr

    a = ds.attrs
    dp, h = float(a["dp"]), float(a["h"])
    fluid = np.asarray(ds["kind"].values).astype(int) == 0
    snap = ds.isel(snapshot=int(snapshot))
    x = np.asarray(snap["x"].values, float)[fluid]
    y = np.asarray(snap["y"].values, float)[fluid]
    periodic = bool(int(a.get("periodic_x", 0))) and bool(int(a.get("periodic_y", 0)))
    box = ((float(a["domain_xmax"]) - float(a["domain_xmin"]), float(a["domain_ymax"]) - float(a["domain_ymin"]))
           if periodic else None)
    origin = (float(a["domain_xmin"]), float(a["domain_ymin"])) if periodic else (0.0, 0.0)
    summary = clumping_measure(x, y, dp, h, close, box, origin)
    summary.update(time=float(snap["snapshot_time"].values), dp=dp, h=h)
    edges, R = radial_density(x, y, h, bins, box, origin)
    nn = nearest_neighbour_distances(x, y, box, origin) / dp
    out = xr.Dataset({"x": ("particle", x), "y": ("particle", y), "nn_dp": ("particle", nn),
                      "R_rho": ("q", R)}, coords={"q": 0.5 * (edges[1:] + edges[:-1])})
    out["R_rho"].attrs["long_name"] = "radial particle density function (7.1.1)"
    out["nn_dp"].attrs["long_name"] = "nearest-neighbour distance / dp"
    out.attrs.update({k: v for k, v in summary.items()})
    return summary, out


def kernel_clumping_summary(ds, from_time=0.0, n_pairs=90_000, region=0.75, bins=40, seed=0, close=0.5):
    """Chapter-7 summary of one forced-box run as an xarray.Dataset: R_rho (7.1.1) on ``q`` (bin centres of r/h)
    and the histogram H of the pairs used (Fig. 7.2), from the pairs 0.25 from the walls (``region``) of every
    fluid snapshot at t >= ``from_time`` pooled and ``n_pairs`` of them drawn uniformly (seeded); the clumping
    peak (``density_peak``), R_rho averaged over q < 0.25 (what anti-clumping lowers, Sec. 7.2), the
    nearest-neighbour measures of the last snapshot (``clumping_measure``), and its fluid positions (the particle
    maps of Figs. 7.1, 7.4, 7.6, 7.9). Kernel, q0, h/dp, method and anti-clumping come from the run's config."""
    import xarray as xr
    import yaml

    a = ds.attrs
    cfg = yaml.safe_load(a.get("config", "")) or {}
    dp, h = float(a["dp"]), float(a["h"])
    fluid = np.asarray(ds["kind"].values).astype(int) == 0
    ts = np.asarray(ds["snapshot_time"].values, float)
    use = np.flatnonzero(ts >= float(from_time) - 1e-9)
    if use.size == 0:
        use = np.array([len(ts) - 1])
    periodic = bool(int(a.get("periodic_x", 0))) and bool(int(a.get("periodic_y", 0)))
    box = ((float(a["domain_xmax"]) - float(a["domain_xmin"]), float(a["domain_ymax"]) - float(a["domain_ymin"]))
           if periodic else None)
    origin = (float(a["domain_xmin"]), float(a["domain_ymin"])) if periodic else (0.0, 0.0)
    frames = []
    for i in use:
        s = ds.isel(snapshot=int(i))
        frames.append((np.asarray(s["x"].values, float)[fluid], np.asarray(s["y"].values, float)[fluid]))
    edges, R, H = pooled_radial_density(frames, h, bins, box, origin, region, n_pairs, seed)
    qc = 0.5 * (edges[1:] + edges[:-1])
    q_peak, R_peak = density_peak(qc, R)
    q_blocks = block_peaks(frames, h, bins, box, origin, region, n_pairs, seed)
    inner = qc < 0.25
    x, y = frames[-1]
    measures = clumping_measure(x, y, dp, h, close, box, origin)
    out = xr.Dataset({"R_rho": ("q", R), "H": ("q", H.astype(np.int64)), "x": ("particle", x),
                      "y": ("particle", y)},
                     coords={"q": qc, "q_lo": ("q", edges[:-1]), "q_hi": ("q", edges[1:])})
    out["R_rho"].attrs["long_name"] = "radial particle density function (7.1.1)"
    out["H"].attrs["long_name"] = "histogram of the sampled pair separations"
    out.attrs.update({k: a[k] for k in ("scene", "solver_hash", "git_commit", "n_fluid", "nu") if k in a})
    out.attrs.update({
        "kernel": str(cfg.get("kernel", "?")), "q0": float(cfg.get("q0", 1.0)),
        "h_over_dp": float(cfg.get("h_over_dp", h / dp)), "method": str(cfg.get("method", "?")),
        "anticlump": float(cfg.get("anticlump", 0.0)), "n_side": int(cfg.get("n", round(2.0 / dp))),
        "dp": dp, "h": h, "dp_over_h": dp / h, "from_time": float(ts[use[0]]), "last_time": float(ts[use[-1]]),
        "frames": int(use.size), "pairs_used": int(H.sum()), "region": float(region), "seed": int(seed),
        "q_peak": q_peak, "R_peak": R_peak, "R_inner": float(np.mean(R[inner])) if np.any(inner) else math.nan,
        **sampling_errors(qc, R, H, q_peak, inner),
        "q_peak_blocks": q_blocks.size, "q_peak_se": _standard_error(q_blocks),
        **{f"nn_{k}": v for k, v in measures.items()}})
    return out


PEAK_BLOCKS = 8  # at most this many consecutive blocks of the window's frames give the peak position's scatter


def block_peaks(frames, h, bins=40, box=None, origin=(0.0, 0.0), region=None, n_pairs=None, seed=0,
                blocks=PEAK_BLOCKS):
    """The R_rho peak position q of each of up to ``blocks`` consecutive blocks of frames (each block drawing its
    share of ``n_pairs``): the window scatter behind the pooled peak's standard error; empty below two frames."""
    k = min(int(blocks), len(frames))
    if k < 2:
        return np.zeros(0)
    share = None if n_pairs is None else max(int(n_pairs) // k, 1)
    out = []
    for j, idx in enumerate(np.array_split(np.arange(len(frames)), k)):
        edges, R, _ = pooled_radial_density([frames[i] for i in idx], h, bins, box, origin, region, share, seed + j)
        out.append(density_peak(0.5 * (edges[1:] + edges[:-1]), R)[0])
    return np.asarray(out, float)


def _standard_error(values):
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    return float(np.std(v, ddof=1) / math.sqrt(v.size)) if v.size >= 2 else math.nan


def sampling_errors(qc, R, H, q_peak, inner):
    """Poisson sampling errors of R_rho's peak and inner mean from the pair counts behind them (R / sqrt(count)):
    R_peak_se (the bin nearest q_peak), R_inner_se (the bins q < 0.25 pooled). A difference between two runs
    counts only outside their errors in quadrature (the anti-clumping caption)."""
    H = np.asarray(H, float)
    out = {"R_peak_se": math.nan, "R_inner_se": math.nan}
    if math.isfinite(q_peak):
        i = int(np.argmin(np.abs(np.asarray(qc) - q_peak)))
        out["R_peak_se"] = float(R[i] / math.sqrt(H[i])) if H[i] > 0 else math.nan
    n_inner = float(H[inner].sum())
    if n_inner > 0:
        out["R_inner_se"] = float(np.mean(R[inner]) / math.sqrt(n_inner))
    return out


PREDICTION_TOLERANCE = 0.15  # a measured R_rho peak within this of the predicted q* (in h) counts as predicted


def clumping_prediction(a):
    """(predicted q*, measured q_peak, verdict) of one run: q* = clumping_length of its kernel (nan: W^ > 0, a
    regular distribution is predicted); the verdict 'predicted' when the peak is within PREDICTION_TOLERANCE of q*
    or, for a kernel predicted not to clump, when R_rho has no peak above 1.2 or its peak is at the spacing dp/h
    (regular), else 'not predicted'."""
    gen = a.get("kernel") == "generalised_cubic"
    qs = clumping_length("tuned_cubic" if gen else str(a.get("kernel")), float(a.get("q0", 1.0)) if gen else None)
    qp, Rp = float(a.get("q_peak", float("nan"))), float(a.get("R_peak", float("nan")))
    if not math.isfinite(qs):  # regular: no peak, or the peak is the particles' own spacing dp/h
        lattice = float(a.get("dp_over_h", float("nan")))
        ok = not (math.isfinite(Rp) and Rp > 1.2) or (math.isfinite(qp)
                                                         and abs(qp - lattice) <= PREDICTION_TOLERANCE)
    else:
        ok = math.isfinite(qp) and abs(qp - qs) <= PREDICTION_TOLERANCE
    return qs, qp, ("predicted" if ok else "not predicted")
