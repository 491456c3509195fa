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
* morris (2.5.19) uses nu itself: its continuum limit is nu laplacian(v) exactly.

c is the sound speed at the fluid density. The same expansion gives the three artificial forms a bulk term
2 nu grad(div v) besides nu laplacian(v): compressive modes diffuse at 3 nu, which the viscous time-step
condition (2.7.13) takes into account (solver/simulation.py, timestep_limits).
"""
import math
from functools import lru_cache

from scipy.integrate import quad

from . import rates
from .kernels import KERNEL_CODES, kernel_value

VISCOSITY_CODES = {
    "none": rates.VISC_NONE,
    "monaghan_signal": rates.VISC_MONAGHAN_SIGNAL,
    "monaghan_gingold": rates.VISC_MONAGHAN_GINGOLD,
    "cleary": rates.VISC_CLEARY,
    "morris": rates.VISC_MORRIS,
}
CLEARY_C = 19.8  # (2.5.17), from Cleary (1998)
SOFTENING = 0.01  # the small constant beta (eps) of (2.5.14) and (2.5.17)


@lru_cache(maxsize=None)
def first_moment(kernel, q0=1.0):
    """M = int |q| W(q) dA = 2 pi int q^2 W(q) dq for the unit-h kernel."""
    code = KERNEL_CODES[kernel]
    pts = [q0] if kernel == "generalised_cubic" else [1.0]
    val, _ = quad(lambda q: 2.0 * math.pi * q * q * kernel_value(code, q, q0), 0.0, 2.0, points=pts)
    return val


def viscosity_parameter(form, nu, h, c, kernel, q0=1.0):
    """The parameter handed to the pair loop for this form (alpha, nu_c*C, or nu)."""
    if form == "none" or nu == 0.0:
        return 0.0
    if form == "monaghan_gingold":
        return 8.0 * nu / (h * c)
    if form == "monaghan_signal":
        return 8.0 * nu / (3.0 * c * first_moment(kernel, q0) * h)
    if form == "cleary":
        # rates.artificial_viscosity uses Pi = -visc_a v.r / ((rho_a + rho_b)(r^2 + eps h^2)) with visc_a = C nu_c
        return CLEARY_C * (16.0 * nu / CLEARY_C)
    if form == "morris":
        return nu
    raise ValueError(form)
