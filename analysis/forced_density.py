"""Forced 2D turbulence (thesis Chapter 6): the summation density of the particle positions, against which a run's
continuity density is checked (the closed box's drift of <rho>, Fig. 6.26).

The only solver import is ``solver.kernels`` (lazily, for the kernel).
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


DENSITY_CHECKS = 8  # snapshots (evenly spread, first and last included) at which the kernel sum is measured


def mean_kernel_sum(x, y, m, h, kernel, q0=1.0, kind=None, period=None, origin=(0.0, 0.0)):
    """Mean over the fluid of the summation density (2.5.3) sum_b m_b W(r_ab, h_ab) at the given positions, every
    particle (walls too) a neighbour; ``h`` a number or per particle (then h_ab = (h_a + h_b)/2, 2.8.3); periodic
    with ``period`` (box lengths from ``origin``). The continuity density of a run drifts with this sum when the
    flow disorders the starting lattice (the smoothing_length sweep's caption compares the two)."""
    from solver.kernels import KERNEL_SUPPORT, kernel_w

    pts = np.column_stack([np.asarray(x, float) - origin[0], np.asarray(y, float) - origin[1]])
    hs = np.broadcast_to(np.asarray(h, float), (pts.shape[0],)).astype(float)
    m = np.broadcast_to(np.asarray(m, float), (pts.shape[0],)).astype(float)
    if period is not None:
        box = np.asarray(period, float)
        pts = np.mod(pts, box)
        tree = cKDTree(pts, boxsize=box)
    else:
        tree = cKDTree(pts)
    pairs = tree.query_pairs(KERNEL_SUPPORT[kernel] * float(hs.max()), output_type="ndarray")
    a, b = pairs[:, 0], pairs[:, 1]
    d = pts[a] - pts[b]
    if period is not None:
        d -= np.round(d / box) * box
    w = kernel_w(kernel, np.hypot(d[:, 0], d[:, 1]), 0.5 * (hs[a] + hs[b]), q0)
    n = pts.shape[0]
    rho = m * kernel_w(kernel, np.zeros(n), hs, q0) + np.bincount(a, m[b] * w, n) + np.bincount(b, m[a] * w, n)
    fluid = np.ones(n, bool) if kind is None else np.asarray(kind).ravel() == 0
    return float(np.mean(rho[fluid]))
