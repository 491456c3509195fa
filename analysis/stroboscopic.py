"""Periodic points of the stroboscopic map of a time-periodic 2D flow (Chapter 3's manifolds, beyond the thesis).

The map P carries a point at t0 to where the flow has taken it one period T later. Its fixed points are the
flow's periodic orbits: hyperbolic ones (real eigenvalues lambda, 1/lambda of DP for an area-preserving flow,
|tr DP| > 2) are where the stable and unstable manifolds of Fig. 3.8 meet, elliptic ones (|tr DP| < 2) are the
centres of the islands that do not mix. They are found by Newton's method on P(x) - x from the local minima of
|P(x) - x| over a set of seed points, with DP by central differences.

* ``period_map``: P for a velocity(points, t) field, by the RK4 of analysis.stokes.advect;
* ``map_jacobians``: P(x) and DP(x) at many points in one call of P;
* ``fixed_points``: the converged fixed points of P with their DP, kind and largest |eigenvalue|;
* ``seed_minima``: the seeds whose residual |P(x) - x| is smallest among their neighbours.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["period_map", "map_jacobians", "classify", "fixed_points", "seed_minima"]


def period_map(velocity, period, dt, t0=0.0):
    """P(points) -> (N, 2): the positions at t0 + period of points (N, 2) at t0, RK4 steps of at most dt."""
    from .stokes import advect

    return lambda points: advect(points, float(t0), float(t0) + float(period), dt, velocity=velocity)


def map_jacobians(P, x, eps):
    """(P(x) (N, 2), DP(x) (N, 2, 2)): DP[:, i, j] = dP_i/dx_j by central differences of step eps, all in one
    call of P on 5N points."""
    x = np.asarray(x, float).reshape(-1, 2)
    n = len(x)
    e = np.array([[eps, 0.0], [0.0, eps]])
    out = P(np.concatenate([x, x + e[0], x - e[0], x + e[1], x - e[1]])).reshape(5, n, 2)
    J = np.empty((n, 2, 2))
    J[:, :, 0] = (out[1] - out[2]) / (2 * eps)
    J[:, :, 1] = (out[3] - out[4]) / (2 * eps)
    return out[0], J


def classify(J):
    """(kind, |lambda|_max) per 2x2 map Jacobian: 'hyperbolic' for real eigenvalues off the unit circle
    (|tr| > 2 det^(1/2)), 'elliptic' for a complex pair, 'parabolic' at the boundary."""
    J = np.asarray(J, float).reshape(-1, 2, 2)
    tr = J[:, 0, 0] + J[:, 1, 1]
    det = J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0]
    disc = tr * tr - 4.0 * det
    lam = np.where(disc >= 0, np.abs(0.5 * (np.abs(tr) + np.sqrt(np.maximum(disc, 0.0)))),
                   np.sqrt(np.abs(det)))
    kind = np.where(np.abs(disc) <= 1e-9 * np.maximum(1.0, tr * tr), "parabolic",
                    np.where(disc > 0, "hyperbolic", "elliptic"))
    return kind, lam


def seed_minima(P, seeds, k_neighbours=8, keep=12):
    """The `keep` seeds (M, 2) whose residual |P(x) - x| is the smallest among their k nearest seeds, smallest
    first: where Newton starts."""
    seeds = np.asarray(seeds, float).reshape(-1, 2)
    r = np.linalg.norm(P(seeds) - seeds, axis=1)
    k = min(int(k_neighbours) + 1, len(seeds))
    _, nb = cKDTree(seeds).query(seeds, k=k)
    local = r <= r[nb].min(axis=1)
    idx = np.flatnonzero(local)
    return seeds[idx[np.argsort(r[idx])][:keep]]


def fixed_points(P, guesses, eps=1e-3, tol=1e-6, max_iter=25, step_cap=None, merge=None):
    """Fixed points of P from the guesses (M, 2) by Newton's method on P(x) - x (vectorised; a step longer than
    `step_cap` is shortened to it). Returns a dict of arrays over the distinct converged points (closer than
    `merge`, default 10 eps, count as one): x (K, 2), residual |P(x) - x|, J (K, 2, 2), kind, lam, iterations."""
    x = np.asarray(guesses, float).reshape(-1, 2).copy()
    live = np.ones(len(x), bool)
    done = np.zeros(len(x), bool)
    its = np.zeros(len(x), int)
    for it in range(int(max_iter)):
        if not live.any():
            break
        px, J = map_jacobians(P, x[live], eps)
        g = px - x[live]
        A = J - np.eye(2)
        ok = np.abs(np.linalg.det(A)) > 1e-14
        step = np.zeros_like(g)
        step[ok] = -np.linalg.solve(A[ok], g[ok][..., None])[..., 0]
        if step_cap is not None:
            s = np.linalg.norm(step, axis=1, keepdims=True)
            step *= np.minimum(1.0, float(step_cap) / np.maximum(s, 1e-300))
        ids = np.flatnonzero(live)
        x[ids] += step
        its[ids] = it + 1
        conv = np.linalg.norm(step, axis=1) < tol
        done[ids[conv]] = True
        live[ids[conv | ~ok | ~np.isfinite(step).all(axis=1)]] = False
    pts = x[done]
    if len(pts) == 0:
        return {"x": np.zeros((0, 2)), "residual": np.zeros(0), "J": np.zeros((0, 2, 2)),
                "kind": np.zeros(0, "<U10"), "lam": np.zeros(0), "iterations": np.zeros(0, int)}
    keep = []
    for i in range(len(pts)):
        if all(np.linalg.norm(pts[i] - pts[j]) > (merge if merge is not None else 10 * eps) for j in keep):
            keep.append(i)
    pts = pts[keep]
    px, J = map_jacobians(P, pts, eps)
    kind, lam = classify(J)
    return {"x": pts, "residual": np.linalg.norm(px - pts, axis=1), "J": J, "kind": kind, "lam": lam,
            "iterations": its[done][keep]}
