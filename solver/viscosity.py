"""Map the physical kinematic viscosity nu onto each viscosity form's own parameter.

Expanding v_ab to second order in r_ab and replacing the sum by an integral (kernel normalised in 2D),
a pair term Pi_ab = -K(r) (v_ab . r_ab) / (rho_bar r^2) acting through -sum_b m_b Pi_ab grad W gives a
shear viscosity nu = -(1/2) int x^2 y^2 K(r) F(r) / r^2 dA (plus a bulk part). Hence:

* monaghan_gingold (2.5.14), K = alpha h c:  nu = alpha h c / 8 (the S = 8 of 2.5.15, any kernel), so
  alpha = 8 nu / (h c).
* monaghan_signal (2.5.18), K = alpha v_sig |r| with v_sig ~ 2c (for |v| << c):
  nu = (3/8) alpha c M h, M = int q W(q) dA (the kernel's first radial moment, in units of h), so
  alpha = 8 nu / (3 c M h). It depends on the kernel; the term is applied to every pair (approaching and
  receding) so that it acts as a linear viscosity.
* cleary (2.5.17), K = C nu_c (mu = rho nu_c):  nu = C nu_c / 16, so nu_c = 16 nu / C with the thesis'
  C = 19.8. (Taken literally with nu_c = nu the decay would be 19.8/16 = 1.24 times too fast.)
* cleary_literal: the same form with the thesis' constants as printed, nu_c = nu and C = 19.8, which is 19.8/16
  = 1.24 times more viscous than nu (what a reader of (2.5.17) would run; Fig. 6.20 needs it).
* morris (2.5.19) uses nu itself: its continuum limit is nu laplacian(v) exactly.

Lattice calibration (beyond the thesis, `viscosity_calibration: lattice`): at fixed h/dp the pair sum over a
square lattice does not equal the integral (the "summation-interpolant error" of Section 5.7; +2.1 % for the
signal form with Wendland at h/dp = 1.95, +6.6 % at 1.3). lattice_ratio sums the same second moment over the
lattice (with the eps softening of 2.5.14/2.5.17) and the parameter is divided by it, so the form hits nu on
the lattice. The nonlinear 2|w| part of the signal velocity (2.5.18) is not in any mapping: it adds a
viscosity of order |grad v| h / c (proportional to Ma / nx).

c is the sound speed at the fluid density. The same expansion gives the three artificial forms a bulk term
2 nu grad(div v) besides nu laplacian(v): compressive modes diffuse at 3 nu, which the viscous time-step
condition (2.7.13) takes into account (solver/simulation.py, timestep_limits).
"""
import math
from functools import lru_cache

from scipy.integrate import quad

from . import rates
from .kernels import KERNEL_CODES, KERNEL_SUPPORT, kernel_gradient_factor, kernel_value, quad_points

VISCOSITY_CODES = {
    "none": rates.VISC_NONE,
    "monaghan_signal": rates.VISC_MONAGHAN_SIGNAL,
    "monaghan_gingold": rates.VISC_MONAGHAN_GINGOLD,
    "cleary": rates.VISC_CLEARY,
    "cleary_literal": rates.VISC_CLEARY,
    "morris": rates.VISC_MORRIS,
}
CLEARY_C = 19.8  # (2.5.17), from Cleary (1998)
SOFTENING = 0.01  # the small constant beta (eps) of (2.5.14) and (2.5.17)


@lru_cache(maxsize=None)
def first_moment(kernel, q0=1.0):
    """M = int |q| W(q) dA = 2 pi int q^2 W(q) dq for the unit-h kernel, over its own support."""
    code = KERNEL_CODES[kernel]
    val, _ = quad(lambda q: 2.0 * math.pi * q * q * kernel_value(code, q, q0), 0.0, KERNEL_SUPPORT[kernel],
                  points=quad_points(kernel, q0))
    return val


def _moment_shape(form, q, eps):
    """K(q) / q^2 of the form's pair term Pi = -K (v.r) / (rho_bar r^2) per unit parameter (h = c = 1)."""
    if form == "monaghan_signal":
        return 2.0 / q  # K = alpha v_sig r with v_sig -> 2c (the linear part)
    if form in ("monaghan_gingold", "cleary", "cleary_literal"):
        return 1.0 / (q * q + eps)
    return 0.0  # morris: see lattice_ratio


@lru_cache(maxsize=None)
def lattice_ratio(form, kernel, q0, h_over_dp, eps=SOFTENING, angle=None):
    """Shear viscosity of the form's pair sum over the square lattice of spacing dp = h / h_over_dp, relative to
    the continuum value the mapping uses (no softening).

    A shear mode at angle theta to the lattice sees S22 cos^2(2 theta) + (S4 - S22)/2 sin^2(2 theta), with
    S22 = sum_b dp^2 x^2 y^2 g, S4 = sum_b dp^2 x^4 g, g = (K/r^2) F (the continuum has S4 = 3 S22, isotropic);
    Taylor-Green's modes lie at 45 degrees. angle=None gives the orientation average (S4 + S22)/4, which is what
    the lattice calibration uses. Morris' form is isotropic (S2 = sum dp^2 y^2 F). 1 for none."""
    if form == "none":
        return 1.0
    code = KERNEL_CODES[kernel]
    support = KERNEL_SUPPORT[kernel]
    dp = 1.0 / h_over_dp
    n = int(math.ceil(support * h_over_dp)) + 1
    s4 = s22 = s2 = 0.0
    for i in range(-n, n + 1):
        for j in range(-n, n + 1):
            q = math.hypot(i * dp, j * dp)
            if 0.0 < q < support:
                x, y = i * dp, j * dp
                f = kernel_gradient_factor(code, q, q0) * dp * dp
                g = _moment_shape(form, q, eps) * f
                s4 += x ** 4 * g
                s22 += x * x * y * y * g
                s2 += y * y * f
    pts = quad_points(kernel, q0)
    if form == "morris":  # int y^2 F dA = pi int r^3 F dr = -1
        cont, _ = quad(lambda q: math.pi * q ** 3 * kernel_gradient_factor(code, q, q0), 0.0, support, points=pts)
        return s2 / cont
    # int x^2 y^2 g dA = (pi/4) int r^5 g dr
    cont, _ = quad(lambda q: 0.25 * math.pi * q ** 5 * _moment_shape(form, q, 0.0)
                   * kernel_gradient_factor(code, q, q0), 0.0, support, points=pts)
    if angle is None:
        return 0.25 * (s4 + s22) / cont
    c2, s2t = math.cos(2.0 * math.radians(angle)) ** 2, math.sin(2.0 * math.radians(angle)) ** 2
    return (s22 * c2 + 0.5 * (s4 - s22) * s2t) / cont


def viscosity_parameter(form, nu, h, c, kernel, q0=1.0, calibration="continuum", h_over_dp=None):
    """The parameter handed to the pair loop for this form (alpha, nu_c*C, or nu); with calibration 'lattice'
    divided by lattice_ratio at h_over_dp."""
    if form == "none" or nu == 0.0:
        return 0.0
    if calibration == "lattice" and form != "cleary_literal":
        return _continuum_parameter(form, nu, h, c, kernel, q0) / lattice_ratio(form, kernel, q0, h_over_dp)
    return _continuum_parameter(form, nu, h, c, kernel, q0)


def _continuum_parameter(form, nu, h, c, kernel, q0):
    if form == "monaghan_gingold":
        return 8.0 * nu / (h * c)
    if form == "monaghan_signal":
        return 8.0 * nu / (3.0 * c * first_moment(kernel, q0) * h)
    if form == "cleary":
        # the particle viscosity of (2.5.17) (mu = rho nu_c) that gives nu: nu = C nu_c / 16. The pair loop takes
        # the product C nu_c (Pi = -C nu_c v.r / ((rho_a + rho_b)(r^2 + eps h^2))), so C cancels: this is 16 nu
        # (to rounding; computed through nu_c as before, so results are bit for bit unchanged)
        nu_c = 16.0 * nu / CLEARY_C
        return CLEARY_C * nu_c
    if form == "cleary_literal":
        return CLEARY_C * nu  # nu_c = nu as printed
    if form == "morris":
        return nu
    raise ValueError(form)
