"""SPH kernels in 2D with compact support q = r/h < support (2 for the thesis' kernels, 3 for the quintic).

Each kernel is a code (an int) so one compiled pair loop serves every kernel:

* ``cubic_spline``      (2.4.5)  W = beta/h^2 [(2-q)^3 - 4(1-q)^3 | (2-q)^3],  beta = 5/(14 pi)
* ``wendland_c2``       (2.4.6)  W = beta/h^2 (2-q)^4 (1+2q),                   beta = 7/(64 pi)
* ``generalised_cubic`` (7.2.2)  W = beta/h^2 [(2-q)^3 - 4/q0^3 (q0-q)^3 | (2-q)^3]

and three beyond the thesis (Sec. 7.3 suggests the higher orders of the Wendland family (7.3.1)-(7.3.2)):

* ``wendland_c4``       W = beta/h^2 (1-q/2)^6 (35 q^2/12 + 3 q + 1),          beta = 9/(4 pi),   support 2h
* ``wendland_c6``       W = beta/h^2 (1-q/2)^8 (4 q^3 + 25 q^2/4 + 4 q + 1),  beta = 78/(28 pi), support 2h
* ``quintic_spline``    W = beta/h^2 [(3-q)^5 - 6 (2-q)_+^5 + 15 (1-q)_+^5],   beta = 7/(478 pi), support 3h

These three constants (78/28 = 39/14) were checked in exact rational arithmetic (2 pi int_0^support q W dq = 1:
each is right as given); the tests check every kernel's normalisation numerically.

For (7.2.2) the thesis prints beta = 10/(pi (32 + 4 q0^3)); that value does not normalise the kernel
(at q0 = 1 it gives 10/(36 pi), not the cubic spline's 5/(14 pi)). Integrating 2 pi q W dq gives
beta = 5 / (pi (16 - 2 q0^2)), which we use; tests check the normalisation numerically. The printed beta is
the code GENERALISED_CUBIC_PRINTED (no name of its own: the key generalised_cubic_beta: printed selects it in
the simulation), whose integral is (32 - 4 q0^2)/(32 + 4 q0^3): 0.78 at q0 = 1, 0.51 at q0 = 1.5.

``kernel_value(code, q, q0)`` returns h^2 W and ``kernel_gradient_factor(code, q, q0)`` returns
h^4 F, where grad_a W_ab = F(r) r_ab, F = (1/r) dW/dr (2.4.7), so the pair loops need one sqrt per pair.
``kernel_h_derivative(code, q, q0)`` returns h^3 dW/dh (for the Omega factor of 6.3.10).
``kernel_support(code)`` (compiled) and ``KERNEL_SUPPORT[name]`` give the support radius in units of h: every
support test (pair loops, cells, neighbour lists, ghost margins, wall layers) takes it from there.
"""
import math

import numpy as np

from .jit import njit

CUBIC_SPLINE = 0
WENDLAND_C2 = 1
GENERALISED_CUBIC = 2
WENDLAND_C4 = 3
WENDLAND_C6 = 4
QUINTIC_SPLINE = 5
GENERALISED_CUBIC_PRINTED = 6  # (7.2.2) with the thesis' printed beta (not normalised)
KERNEL_CODES = {"cubic_spline": CUBIC_SPLINE, "wendland_c2": WENDLAND_C2, "generalised_cubic": GENERALISED_CUBIC,
                "wendland_c4": WENDLAND_C4, "wendland_c6": WENDLAND_C6, "quintic_spline": QUINTIC_SPLINE}

_SUPPORTS = (2.0, 2.0, 2.0, 2.0, 2.0, 3.0, 2.0)  # support radius / h, indexed by code: the one copy of these numbers
KERNEL_SUPPORT = {name: _SUPPORTS[code] for name, code in KERNEL_CODES.items()}


@njit(inline="always", cache=True)
def kernel_support(code):
    """Support radius of kernel `code` in units of h (W = 0 for q >= it)."""
    return _SUPPORTS[code]


def kernel_breaks(name, q0=1.0):
    """Interior points of (0, support) where the kernel's piecewise form changes (for quadrature)."""
    if name == "generalised_cubic":
        return [q0] if q0 < 2.0 else []
    if name == "cubic_spline":
        return [1.0]
    if name == "quintic_spline":
        return [1.0, 2.0]
    return []  # the Wendland kernels are one polynomial on [0, 2]


def quad_points(name, q0=1.0):
    """`points` for scipy's quad over [0, support]: the thesis kernels keep the [1] (or [q0]) they always had, so
    their integrals (viscosity mapping, shifting bound) are unchanged bit for bit; the others their breaks."""
    if name == "generalised_cubic":
        return [q0]
    if KERNEL_CODES[name] < WENDLAND_C4:
        return [1.0]
    return kernel_breaks(name, q0) or None


@njit(inline="always", cache=True)
def _generalised_beta(code, q0):
    """beta of (7.2.2): the normalising 5/(pi (16 - 2 q0^2)), or the thesis' printed 10/(pi (32 + 4 q0^3))."""
    if code == GENERALISED_CUBIC_PRINTED:
        return 10.0 / (math.pi * (32.0 + 4.0 * q0 * q0 * q0))
    return 5.0 / (math.pi * (16.0 - 2.0 * q0 * q0))


def generalised_cubic_code(beta):
    """The kernel code of generalised_cubic with beta 'exact' (normalised) or 'printed' (the thesis' (7.2.2))."""
    return GENERALISED_CUBIC_PRINTED if beta == "printed" else GENERALISED_CUBIC


@njit(inline="always", cache=True)
def _beyond_value(code, q):
    """h^2 W of the kernels beyond the thesis (codes >= WENDLAND_C4)."""
    if code == QUINTIC_SPLINE:
        if q >= 3.0:
            return 0.0
        t = 3.0 - q
        t2 = t * t
        w = t2 * t2 * t
        if q < 2.0:
            s = 2.0 - q
            s2 = s * s
            w -= 6.0 * s2 * s2 * s
            if q < 1.0:
                s = 1.0 - q
                s2 = s * s
                w += 15.0 * s2 * s2 * s
        return 7.0 / (478.0 * math.pi) * w
    if q >= 2.0:
        return 0.0
    s = 1.0 - 0.5 * q
    s2 = s * s
    s4 = s2 * s2
    if code == WENDLAND_C4:  # Wendland (7.3.1)-(7.3.2), k = 2
        return 9.0 / (4.0 * math.pi) * s4 * s2 * (35.0 / 12.0 * q * q + 3.0 * q + 1.0)
    # Wendland C6, k = 3
    return 78.0 / (28.0 * math.pi) * s4 * s4 * (((4.0 * q + 6.25) * q + 4.0) * q + 1.0)


@njit(inline="always", cache=True)
def _beyond_gradient(code, q):
    """h^4 F = (1/q) d(h^2 W)/dq of the kernels beyond the thesis, written out divided by q (finite at 0)."""
    if code == QUINTIC_SPLINE:
        if q >= 3.0:
            return 0.0
        if q < 1.0:
            # -5(3-q)^4 + 30(2-q)^4 - 75(1-q)^4 = -120 q + 120 q^3 - 50 q^4  ->  /q
            return 7.0 / (478.0 * math.pi) * (-120.0 + q * q * (120.0 - 50.0 * q))
        t = 3.0 - q
        t2 = t * t
        d = -5.0 * t2 * t2
        if q < 2.0:
            s = 2.0 - q
            s2 = s * s
            d += 30.0 * s2 * s2
        return 7.0 / (478.0 * math.pi) * d / q
    if q >= 2.0:
        return 0.0
    s = 1.0 - 0.5 * q
    s2 = s * s
    s4 = s2 * s2
    if code == WENDLAND_C4:
        # d/dq[(1-q/2)^6 (35q^2/12 + 3q + 1)] = -(14/3) q (1-q/2)^5 (1 + 5q/2)
        return 9.0 / (4.0 * math.pi) * (-14.0 / 3.0) * s4 * s * (1.0 + 2.5 * q)
    # d/dq[(1-q/2)^8 (4q^3 + 25q^2/4 + 4q + 1)] = -(11/2) q (1-q/2)^7 (1 + 7q/2 + 4q^2)
    return 78.0 / (28.0 * math.pi) * (-5.5) * s4 * s2 * s * ((4.0 * q + 3.5) * q + 1.0)


@njit(inline="always", cache=True)
def kernel_value(code, q, q0):
    """h^2 W(q): the 2D-normalised kernel without its 1/h^2 factor; zero for q >= kernel_support(code)."""
    if WENDLAND_C4 <= code <= QUINTIC_SPLINE:
        return _beyond_value(code, q)
    if q >= 2.0:
        return 0.0
    t = 2.0 - q
    if code == WENDLAND_C2:
        t2 = t * t
        return 7.0 / (64.0 * math.pi) * t2 * t2 * (1.0 + 2.0 * q)
    if code == CUBIC_SPLINE:
        w = t * t * t
        if q < 1.0:
            s = 1.0 - q
            w -= 4.0 * s * s * s
        return 5.0 / (14.0 * math.pi) * w
    # generalised cubic spline (7.2.2)
    w = t * t * t
    if q < q0:
        s = q0 - q
        w -= 4.0 / (q0 * q0 * q0) * s * s * s
    return _generalised_beta(code, q0) * w


@njit(inline="always", cache=True)
def kernel_gradient_factor(code, q, q0):
    """h^4 F(q) with F = (1/r) dW/dr, so that grad_a W_ab = F r_ab (2.4.7). Finite at q = 0."""
    if WENDLAND_C4 <= code <= QUINTIC_SPLINE:
        return _beyond_gradient(code, q)
    if q >= 2.0:
        return 0.0
    t = 2.0 - q
    if code == WENDLAND_C2:
        # d/dq[(2-q)^4 (1+2q)] = -10 q (2-q)^3
        return 7.0 / (64.0 * math.pi) * (-10.0) * t * t * t
    if code == CUBIC_SPLINE:
        # d/dq = -3(2-q)^2 + 12(1-q)^2 (q<1); divide by q
        if q < 1.0:
            # -3(4 - 4q + q^2) + 12(1 - 2q + q^2) = -12q + 9q^2  ->  /q = -12 + 9q
            return 5.0 / (14.0 * math.pi) * (-12.0 + 9.0 * q)
        return 5.0 / (14.0 * math.pi) * (-3.0 * t * t / q)
    beta = _generalised_beta(code, q0)
    if q < q0:
        # dW/dq = -3(2-q)^2 + 12/q0^3 (q0-q)^2, divided by q. For q0 != 1 dW/dq(0) = 12/q0 - 12 != 0:
        # the kernel has a cusp at the origin and F ~ 1/q; the self pair (q = 0) contributes nothing.
        a = 12.0 / (q0 * q0 * q0)
        # -3(4 - 4q + q^2) + a(q0^2 - 2 q0 q + q^2) = (-12 + a q0^2) + (12 - 2 a q0) q + (a - 3) q^2
        c0 = -12.0 + a * q0 * q0
        c1 = 12.0 - 2.0 * a * q0
        c2 = a - 3.0
        if q > 1e-12:
            return beta * (c0 / q + c1 + c2 * q)
        return 0.0
    return beta * (-3.0 * t * t / q)


@njit(inline="always", cache=True)
def kernel_h_derivative(code, q, q0):
    """h^3 dW/dh at fixed r: with W = w(q)/h^2 in 2D, dW/dh = -(2 w + q dw/dq) / h^3, and q dw/dq = q^2 (h^4 F)
    (see kernel_gradient_factor)."""
    return -(2.0 * kernel_value(code, q, q0) + q * q * kernel_gradient_factor(code, q, q0))


def kernel_w(name, r, h, q0=1.0):
    """Numpy-vectorised W(r, h) normalised in 2D (for analysis and tests)."""
    code = KERNEL_CODES[name]
    q = np.asarray(r, dtype=float) / h
    out = np.empty(q.shape)
    flat = out.reshape(-1)
    for i, qi in enumerate(q.reshape(-1)):
        flat[i] = kernel_value(code, float(qi), float(q0))
    return out / (h * h)


def kernel_dwdr(name, r, h, q0=1.0):
    """Numpy-vectorised dW/dr (for tests): F(r) * r."""
    code = KERNEL_CODES[name]
    r = np.asarray(r, dtype=float)
    out = np.empty(r.shape)
    flat = out.reshape(-1)
    for i, ri in enumerate(r.reshape(-1)):
        flat[i] = kernel_gradient_factor(code, float(ri) / h, float(q0)) * ri
    return out / h ** 4


def fourier_2d(name, k, q0=1.0):
    """2D Fourier transform of the unit-h kernel, W^(k) = 2 pi int_0^S W(q) J0(k q) q dq over its support S
    (Hankel; W^(0) = 1)."""
    from scipy.integrate import quad
    from scipy.special import j0

    code = KERNEL_CODES[name]
    val, _ = quad(lambda q: 2.0 * math.pi * kernel_value(code, q, q0) * j0(k * q) * q, 0.0, KERNEL_SUPPORT[name],
                  points=quad_points(name, q0), limit=200)
    return val


_SHIFT_PEAK = {}


def second_moment(name, q0=1.0):
    """sigma^2 = int r^2 W d^2r over its support for h = 1 (2D): the kernel's width in h (Wendland C2 0.556, cubic
    spline 0.633, C4 0.424, C6 0.343, quintic spline 0.966)."""
    support = KERNEL_SUPPORT[name]
    r = (np.arange(20000) + 0.5) * (support / 20000)  # midpoint rule: W is smooth inside its support
    w = kernel_w(name, r, 1.0, q0)
    return float(np.sum(2.0 * np.pi * r ** 3 * w) * (support / 20000))


# the kernels beyond the thesis get h/dp of the same width (second moment) as Wendland C2 at the scene's h/dp, so
# that they resolve the same scales: Taylor-Green Re 100, nx 40, Morris, decay-rate error C2 -0.95 % at 1.95; C4
# +2.0 % at 1.95, -0.91 % at 2.23; C6 +4.3 % at 1.95, -0.90 % at 2.48; quintic -1.25 % at 1.95, -0.56 % at 1.48
EQUAL_WIDTH_KERNELS = ("wendland_c4", "wendland_c6", "quintic_spline")


def equal_width_h_over_dp(name, h_over_dp_c2):
    """h/dp at which kernel `name` has Wendland C2's second moment at h_over_dp_c2, to two decimals (the thesis'
    kernels, and any other, keep h_over_dp_c2)."""
    if name not in EQUAL_WIDTH_KERNELS:
        return h_over_dp_c2
    return round(h_over_dp_c2 * math.sqrt(second_moment("wendland_c2") / second_moment(name)), 2)


def shift_peak(name, q0=1.0):
    """max_k (k h)^2 W^(k h): the amplification of a displacement mode by one explicit shifting step
    dr = -kappa h^2 grad C is g(k) = 1 - kappa (kh)^2 W^(kh) (grad C of a longitudinal displacement xi is
    k^2 W^ xi). |g| <= 1 needs kappa <= 2 / peak; g >= 0 (no period-2 flip) needs kappa <= 1 / peak."""
    key = (name, float(q0))
    if key not in _SHIFT_PEAK:
        ks = np.linspace(0.05, 12.0, 480)
        vals = [kk * kk * fourier_2d(name, kk, q0) for kk in ks]
        i = int(np.argmax(vals))
        from scipy.optimize import minimize_scalar
        res = minimize_scalar(lambda kk: -kk * kk * fourier_2d(name, kk, q0),
                              bounds=(ks[max(i - 1, 0)], ks[min(i + 1, len(ks) - 1)]), method="bounded")
        _SHIFT_PEAK[key] = float(-res.fun)
    return _SHIFT_PEAK[key]
