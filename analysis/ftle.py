"""Finite-Time Lyapunov Exponents from particle data (thesis Sec. 3.4.1) and a grid reference.

* ``ftle_from_particles``: the thesis' method. For each particle a, the neighbours b within ``radius`` at t0
  give initial separations dx_b = r_b(t0) - r_a(t0) and final separations dX_b = r_b(t0+T) - r_a(t0+T). The
  map D (2x2) minimising sum_b |dX_b - D dx_b|^2 is the least-squares fit of (3.4.8)-(3.4.9) with D = A T,
  D = (sum dX dx^T)(sum dx dx^T)^-1. sigma_a = ln s_max(D) / |T| with s_max the largest singular value
  of D: (3.4.5) read as the standard FTLE (sqrt of the largest eigenvalue of the Cauchy-Green tensor D^T D).
  Backward FTLE: the same function with the positions at t0 as (x0, y0), those at t0 - |T| as (x1, y1) and
  T < 0, so the neighbours are taken at t0 and two snapshots of one forward run suffice.
* ``grid_ftle``: the usual grid construction (Shadden et al. 2005): tracers on a grid advected by RK4 in a
  velocity function, the flow-map gradient by central differences, sigma = ln sqrt(lambda_max(C)) / |T|.
  It shares nothing with the least-squares particle method and is the tests' independent reference.
* ``double_gyre``: the velocity function of the Shadden et al. (2005) double gyre on [0, 2] x [0, 1].
* ``advect``: RK4 advection of scattered points in a velocity function flow(t, x, y) -> (u, v).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["ftle_from_particles", "stretch_map", "grid_ftle", "double_gyre", "advect"]


def _largest_singular_value(d11, d12, d21, d22):
    """s_max of 2x2 maps given by their entries (arrays): (|(d11+d22, d21-d12)| + |(d11-d22, d21+d12)|)/2,
    free of the cancellation of sqrt(lambda_max(D^T D)) when the two singular values are close."""
    return 0.5 * (np.hypot(d11 + d22, d21 - d12) + np.hypot(d11 - d22, d21 + d12))


def stretch_map(x0, y0, x1, y1, radius, min_neighbours=4, rcond=1e-10):
    """Least-squares deformation map D_a (eqs. 3.4.8-3.4.9 with D = A T) of each particle: returns
    (D of shape (N, 2, 2), neighbour counts). The neighbours of a are the other particles within ``radius`` of
    it at t0 (the particle itself is not counted); D_a = (sum_b dX_b dx_b^T)(sum_b dx_b dx_b^T)^-1. D is NaN
    for particles with fewer than ``min_neighbours`` neighbours or a moment matrix sum dx dx^T whose
    determinant is below ``rcond`` times its squared trace (neighbours on a line)."""
    p0 = np.column_stack([np.asarray(x0, float), np.asarray(y0, float)])
    p1 = np.column_stack([np.asarray(x1, float), np.asarray(y1, float)])
    n = len(p0)
    pairs = cKDTree(p0).query_pairs(float(radius), output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    dx = p0[j] - p0[i]
    dX = p1[j] - p1[i]
    # pair (i, j) contributes dX dx^T to both i and j (the separations from j's side are -dx, -dX)
    idx = np.concatenate([i, j])

    def acc(w):
        return np.bincount(idx, weights=np.concatenate([w, w]), minlength=n)

    count = np.bincount(idx, minlength=n)
    mxx, mxy, myy = acc(dx[:, 0] * dx[:, 0]), acc(dx[:, 0] * dx[:, 1]), acc(dx[:, 1] * dx[:, 1])
    b11, b12 = acc(dX[:, 0] * dx[:, 0]), acc(dX[:, 0] * dx[:, 1])
    b21, b22 = acc(dX[:, 1] * dx[:, 0]), acc(dX[:, 1] * dx[:, 1])
    det = mxx * myy - mxy * mxy
    tr = mxx + myy
    bad = (count < int(min_neighbours)) | ~(det > rcond * tr * tr)
    det = np.where(bad, np.nan, det)
    # inverse of the symmetric moment matrix [[mxx, mxy], [mxy, myy]]
    i11, i12, i22 = myy / det, -mxy / det, mxx / det
    D = np.empty((n, 2, 2))
    D[:, 0, 0] = b11 * i11 + b12 * i12
    D[:, 0, 1] = b11 * i12 + b12 * i22
    D[:, 1, 0] = b21 * i11 + b22 * i12
    D[:, 1, 1] = b21 * i12 + b22 * i22
    return D, count


def ftle_from_particles(x0, y0, x1, y1, T, radius, min_neighbours=4, return_counts=False):
    """FTLE sigma_a = ln s_max(D_a) / |T| of each particle (thesis 3.4.5 with the fit 3.4.8-3.4.9).

    (x0, y0): positions at t0, where the neighbours (within ``radius``, the thesis' 2h) are found; (x1, y1):
    the same particles at t0 + T. Forward FTLE: T > 0 and the later snapshot. Backward FTLE: T < 0 and
    (x1, y1) the snapshot at t0 - |T| (the neighbourhoods are those at t0, so the snapshots of one forward run
    suffice). NaN where the particle has fewer than ``min_neighbours`` neighbours or they are collinear.
    With ``return_counts`` also returns the neighbour count (the particle itself excluded)."""
    T = float(T)
    if T == 0.0:
        raise ValueError("T must be non-zero")
    D, count = stretch_map(x0, y0, x1, y1, radius, min_neighbours)
    smax = _largest_singular_value(D[:, 0, 0], D[:, 0, 1], D[:, 1, 0], D[:, 1, 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        sigma = np.log(smax) / abs(T)
    return (sigma, count) if return_counts else sigma


def advect(flow, x, y, t0, T, nsteps):
    """Positions at t0 + T of points at (x, y) at t0, by ``nsteps`` classical RK4 steps of the velocity
    function flow(t, x, y) -> (u, v) (T < 0 integrates backwards). Returns (x, y) arrays of the input shape."""
    x = np.array(x, float, copy=True)
    y = np.array(y, float, copy=True)
    dt = float(T) / int(nsteps)
    t = float(t0)
    for _ in range(int(nsteps)):
        k1x, k1y = flow(t, x, y)
        k2x, k2y = flow(t + 0.5 * dt, x + 0.5 * dt * k1x, y + 0.5 * dt * k1y)
        k3x, k3y = flow(t + 0.5 * dt, x + 0.5 * dt * k2x, y + 0.5 * dt * k2y)
        k4x, k4y = flow(t + dt, x + dt * k3x, y + dt * k3y)
        x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
        y += dt / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y)
        t += dt
    return x, y


def grid_ftle(flow, x, y, t0, T, nsteps):
    """Reference FTLE on the grid of 1D coordinates ``x`` (nx) and ``y`` (ny): the grid points advected by RK4
    (``advect``) from t0 to t0 + T, the flow-map gradient F by central differences (one-sided on the border),
    sigma = ln sqrt(lambda_max(F^T F)) / |T| (Shadden et al. 2005). Returns an (ny, nx) array, field[j, i] at
    (x[i], y[j])."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    X, Y = np.meshgrid(x, y)
    XT, YT = advect(flow, X, Y, t0, T, nsteps)
    dXdy, dXdx = np.gradient(XT, y, x)
    dYdy, dYdx = np.gradient(YT, y, x)
    return np.log(_largest_singular_value(dXdx, dXdy, dYdx, dYdy)) / abs(float(T))


def double_gyre(A=0.1, eps=0.1, omega=2.0 * math.pi / 10.0):
    """Velocity function flow(t, x, y) -> (u, v) of the double gyre of Shadden et al. (2005) on [0, 2] x [0, 1]:
    psi = A sin(pi f(x, t)) sin(pi y), f = a(t) x^2 + b(t) x, a = eps sin(omega t), b = 1 - 2 eps sin(omega t);
    u = -dpsi/dy, v = dpsi/dx."""
    A, eps, omega = float(A), float(eps), float(omega)

    def flow(t, x, y):
        a = eps * math.sin(omega * t)
        b = 1.0 - 2.0 * a
        f = (a * x + b) * x
        pf, py = np.pi * f, np.pi * y
        u = -np.pi * A * np.sin(pf) * np.cos(py)
        v = np.pi * A * np.cos(pf) * np.sin(py) * (2.0 * a * x + b)
        return u, v

    return flow
