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

__all__ = ["nearest_neighbour_distances", "radial_density", "clumping_measure"]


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


def radial_density(x, y, h, bins=40, box=None, origin=(0.0, 0.0), region=None, n_pairs=None, seed=0):
    """R_rho(q) of thesis (7.1.1) over q = r/h in [0, 2): returns (q_edges, R_rho), R_rho of length ``bins``.

    Every pair closer than 2h is counted once; R_rho = H 4 h^2 / (N (r_u^2 - r_l^2)), N = pairs closer than 2h.
    As Fig. 7.2: ``region`` keeps only pairs with both particles in |x|, |y| <= region (0.75: 0.25 from the walls
    of the [-1, 1]^2 box), and ``n_pairs`` draws that many of them uniformly (seeded), the thesis' 90,000."""
    if n_pairs is not None and int(n_pairs) < 1:
        raise ValueError(f"n_pairs must be a positive number of pairs, got {n_pairs}")
    tree = _tree(x, y, box, origin)
    pairs = tree.query_pairs(2.0 * float(h), output_type="ndarray")
    if region is not None and len(pairs):
        xa, ya = np.asarray(x, float), np.asarray(y, float)
        inside = (np.abs(xa) <= region) & (np.abs(ya) <= region)
        pairs = pairs[inside[pairs[:, 0]] & inside[pairs[:, 1]]]
    if n_pairs is not None and len(pairs) > n_pairs:
        pairs = pairs[np.random.default_rng(seed).choice(len(pairs), int(n_pairs), replace=False)]
    edges = np.linspace(0.0, 2.0, int(bins) + 1)
    if len(pairs) == 0:
        return edges, np.zeros(int(bins))
    d = tree.data[pairs[:, 0]] - tree.data[pairs[:, 1]]
    if box is not None:
        b = np.asarray(box, float)
        d -= b * np.round(d / b)
    q = np.hypot(d[:, 0], d[:, 1]) / float(h)
    hist, _ = np.histogram(q, bins=edges)
    area = edges[1:] ** 2 - edges[:-1] ** 2  # (r_u^2 - r_l^2) / h^2
    return edges, hist * 4.0 / (len(q) * area)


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
