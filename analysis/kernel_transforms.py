"""Kernel shapes and Fourier transforms of thesis Chapter 7 (Sections 7.4-7.5, Figs. 7.5, 7.8, 7.10, 7.11).

Pure functions of the dimensionless radius q = r/h and wavenumber k (in units of 1/h; the thesis' normalised
k-bar = 1 is the wavelength lambda = h, k = 2 pi k-bar). The radial profiles f(q) are the kernels' bracketed
polynomials (solver.kernels, 7.2.1, 7.2.2, 2.4.6) and the Gaussian exp(-q^2); each transform is normalised to 1 at
k = 0, so 1D and 2D and every kernel compare on one scale:

* 1D: W^(k) = int f(|q|) cos(k q) dq / int f(|q|) dq, the transform of the kernel used as a 1D kernel;
* 2D: W^(k) = int_0^R f(q) J0(k q) q dq / int_0^R f(q) q dq (the Hankel transform of the radial kernel).

The generalised cubic's unnormalised 1D transform has the closed form (unit h)
    F(k) = 24 (1 - 1/q0)/k^2 - 12 (1 - cos 2k)/k^4 + 48/q0^3 (1 - cos q0 k)/k^4,
96 sin^4(k/2)/k^4 at q0 = 1 (the cubic spline). It is non-negative where
    cos(q0 k) <= 1 - q0^3/4 + (q0^3/4) cos 2k + q0^2 (q0 - 1) k^2 / 2,
while (7.5.2) prints cos(k q0) <= (q0^2/4) cos 2k - q0^2/4 + 1: q0^2 for q0^3 and without the last term, which
comes from the cusp of (7.2.2) at q = 0 for q0 != 1 (dW/dq(0) = 12/q0 - 12). `sign_maps` evaluates both.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.special import j0

from solver.kernels import KERNEL_CODES, KERNEL_SUPPORT, kernel_breaks, kernel_gradient_factor, kernel_value

__all__ = ["KERNELS", "profile", "profile_derivative", "transform_1d", "transform_2d",
           "generalised_cubic_transform_1d", "printed_condition", "exact_condition", "sign_maps",
           "clumping_length"]

# name -> (solver kernel or None for the Gaussian, q0, support in h); the solver kernels' supports are
# solver.kernels.KERNEL_SUPPORT (the beyond-the-thesis kernels of Sec. 7.3: Wendland C4, C6 and the quintic, 3h)
KERNELS = {"gaussian": (None, 1.0, 6.0), "cubic_spline": ("cubic_spline", 1.0, 2.0),
           "tuned_cubic": ("generalised_cubic", 0.5, 2.0), "wendland_c2": ("wendland_c2", 1.0, 2.0),
           **{k: (k, 1.0, KERNEL_SUPPORT[k]) for k in ("wendland_c4", "wendland_c6", "quintic_spline")}}


def _spec(name, q0=None):
    kernel, q0_default, support = KERNELS[name] if name in KERNELS else (name, 1.0, KERNEL_SUPPORT[name])
    return kernel, (q0_default if q0 is None else float(q0)), support


def profile(name, q, q0=None):
    """h^2 W(q) of the 2D-normalised kernel (the Gaussian exp(-q^2)/pi), vectorised over q."""
    kernel, q0, _ = _spec(name, q0)
    q = np.asarray(q, float)
    if kernel is None:
        return np.exp(-q * q) / math.pi
    code = KERNEL_CODES[kernel]
    return np.vectorize(lambda s: kernel_value(code, float(s), q0))(q)


def profile_derivative(name, q, q0=None):
    """h^3 dW/dq (Figs. 7.8, 7.4.1): the kernels' first derivative against q."""
    kernel, q0, _ = _spec(name, q0)
    q = np.asarray(q, float)
    if kernel is None:
        return -2.0 * q * np.exp(-q * q) / math.pi
    code = KERNEL_CODES[kernel]
    return np.vectorize(lambda s: kernel_gradient_factor(code, float(s), q0) * float(s))(q)


GAUSS_NODES = 96  # Gauss-Legendre nodes per polynomial piece: exact to round-off for k up to ~ 60 / h


def _nodes(name, q0):
    """Quadrature nodes and weights over the kernel's support, split at its breakpoints (each piece is a
    polynomial, so Gauss-Legendre integrates W(q) cos(kq) and W(q) J0(kq) q to round-off)."""
    _, q0_, support = _spec(name, q0)
    cuts = [0.0] + sorted(b for b in _breaks(name, q0_) if 0.0 < b < support) + [support]
    x, w = np.polynomial.legendre.leggauss(GAUSS_NODES)
    s = np.concatenate([0.5 * (b - a) * x + 0.5 * (b + a) for a, b in zip(cuts[:-1], cuts[1:])])
    wt = np.concatenate([0.5 * (b - a) * w for a, b in zip(cuts[:-1], cuts[1:])])
    return s, wt, q0_


def _breaks(name, q0):
    """The kernel's piecewise joins (solver.kernels.kernel_breaks), where the quadrature splits; none for the
    Gaussian."""
    kernel, q0, _ = _spec(name, q0)
    return [] if kernel is None else list(kernel_breaks(kernel, q0))


def transform_1d(name, k, q0=None):
    """Normalised 1D transform W^(k) (W^(0) = 1) at each k (units of 1/h)."""
    s, wt, q0_ = _nodes(name, q0)
    f = np.asarray(profile(name, s, q0_), float) * wt
    k = np.atleast_1d(np.asarray(k, float))
    return np.cos(np.outer(k, s)) @ f / np.sum(f)


def transform_2d(name, k, q0=None):
    """Normalised 2D (Hankel) transform W^(k) (W^(0) = 1) at each k (units of 1/h)."""
    s, wt, q0_ = _nodes(name, q0)
    f = np.asarray(profile(name, s, q0_), float) * s * wt
    k = np.atleast_1d(np.asarray(k, float))
    return j0(np.outer(k, s)) @ f / np.sum(f)


def clumping_length(name, q0=None, kbar_max=6.0, samples=6000):
    """The thesis' mechanism of Ch. 7 with the exact 2D transform: a lattice mode whose W^ is negative grows, and
    the longest such wavelength, lambda/h = 1/k-bar at the first k-bar where the 2D (Hankel) transform turns
    negative, is the pair separation q* = r/h at which R_rho peaks. nan when W^ stays positive up to kbar_max (the
    kernel does not clump). k-bar sampled at `samples` points, the crossing refined linearly."""
    kbar = np.linspace(kbar_max / samples, kbar_max, samples)
    w = transform_2d(name, 2 * np.pi * kbar, q0)
    neg = np.flatnonzero(w < 0)
    if neg.size == 0:
        return math.nan
    i = int(neg[0])
    if i == 0:
        return float(1.0 / kbar[0])
    k0 = kbar[i - 1] + (kbar[i] - kbar[i - 1]) * w[i - 1] / (w[i - 1] - w[i])
    return float(1.0 / k0)


def generalised_cubic_transform_1d(k, q0):
    """The closed form F(k) of the unnormalised 1D transform of (7.2.2)'s bracket (module docstring); F(0) =
    2 (4 - q0) by continuity (the bracket's integral over -2..2)."""
    k = np.asarray(k, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = (24.0 * (1.0 - 1.0 / q0) / k ** 2 - 12.0 * (1.0 - np.cos(2.0 * k)) / k ** 4
             + 48.0 / q0 ** 3 * (1.0 - np.cos(q0 * k)) / k ** 4)
    return np.where(k == 0, 2.0 * (4.0 - q0), f)


def exact_condition(k, q0):
    """True where the generalised cubic's 1D transform is non-negative (the module docstring's inequality)."""
    k, q0 = np.asarray(k, float), np.asarray(q0, float)
    return np.cos(q0 * k) <= 1.0 - q0 ** 3 / 4 + q0 ** 3 / 4 * np.cos(2 * k) + q0 ** 2 * (q0 - 1.0) * k ** 2 / 2


def printed_condition(k, q0):
    """(7.5.2) as printed: cos(k q0) <= q0^2/4 cos 2k - q0^2/4 + 1."""
    k, q0 = np.asarray(k, float), np.asarray(q0, float)
    return np.cos(k * q0) <= q0 ** 2 / 4 * np.cos(2 * k) - q0 ** 2 / 4 + 1.0


def sign_maps(kbar, q0s):
    """Fig. 7.11: on the grid (q0, k-bar), k = 2 pi k-bar, the sign of the 1D transform (closed form), of the 2D
    (Hankel) transform, the exact 1D condition and the printed (7.5.2). Returns a dict of boolean arrays
    (True = non-negative / condition holds), shape (len(q0s), len(kbar))."""
    kbar, q0s = np.asarray(kbar, float), np.asarray(q0s, float)
    k = 2 * np.pi * kbar
    one = np.array([generalised_cubic_transform_1d(k, q0) >= 0 for q0 in q0s])
    two = np.array([transform_2d("generalised_cubic", k, q0) >= 0 for q0 in q0s])
    Q, K = np.meshgrid(q0s, k, indexing="ij")
    return {"transform_1d": one, "transform_2d": two, "exact_1d": exact_condition(K, Q),
            "printed": printed_condition(K, Q)}


def derivative_minimum(name, q0=None, n=4001):
    """q_m, where dW/dq is most negative (W'' = 0; Sec. 7.4: cubic 2/3, Wendland C2 1/2, Gaussian 1/sqrt 2), by a
    fine grid refined with a parabola through the smallest sample."""
    _, _, support = _spec(name, q0)
    q = np.linspace(0.0, min(support, 4.0), n)
    d = profile_derivative(name, q, q0)
    i = int(np.argmin(d))
    if 0 < i < n - 1:
        den = d[i - 1] - 2 * d[i] + d[i + 1]
        if den > 0:
            return float(q[i] + 0.5 * (d[i - 1] - d[i + 1]) / den * (q[1] - q[0]))
    return float(q[i])
