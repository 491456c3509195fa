"""SPH rates: small inline pair terms and the fused neighbour loop of full_rates in symmetric (half-pair) form.

Here: the viscosity codes; the walk of the half list every pair loop shares (particle_at, neighbour_pair); the pair
terms, one inline function each beside its equation (continuity_pair, pair_force for pressure and anti-clumping,
anticlump_factor, the Pi of each artificial viscosity with artificial_pair, morris_coefficient with morris_pair, the
walls' no_slip_betas and wall_pressure_power, shift_pair); the chunk accumulators (zero_window, gather_row,
specialised); full_rates, whose compiled loop calls the terms. The other neighbour loops (the continuity rate alone,
the density sum, Omega, the smoothing lengths, the vorticity) are in solver/density_rates.py, the boundary-force loop
in solver/boundary_force.py (which calls the viscosity terms here).

The loops walk the half Verlet list of solver.neighbours.NeighbourList, a's partners being
nbr_index[nbr_start[a]:nbr_start[a + 1]] (NeighbourList.pairs()): each pair a < b once, its terms added
to a and, with grad_b W_ba = -grad_a W_ab, to b (ghost partners b >= n_real get nothing: their owner meets
the image of a itself). Threads take chunks of owned particles; the partner's share goes into chunk-private
rows of `acc`, summed in a fixed chunk order afterwards, so results do not depend on the thread count.
Pair quantities are handed to the terms ready-made: r_ab, |r_ab|, v_ab, the kernel gradient factor F
(grad_a W_ab = F r_ab, 2.4.7).
Viscosity forms are integer codes (one compiled loop serves all of them):

  0 none
  1 monaghan_signal  (2.5.18) Pi = -alpha v_sig (v_ab.r_ab) / (rho_bar |r_ab|), v_sig = c_a + c_b + 2|w|
                     (signal_velocity thesis) or c_a + c_b (linear), w = v_ab.r_ab / |r_ab|
  2 monaghan_gingold (2.5.14) Pi = -alpha h c_bar (v_ab.r_ab) / (rho_bar (r^2 + eps h^2))
  3 cleary           (2.5.17) Pi = -C mu_a mu_b / (rho_a rho_b (mu_a + mu_b)) (v_ab.r_ab) / (r^2 + eps h^2)
  4 morris           (2.5.19) dv_a/dt += m_b (mu_a + mu_b) F v_ab / (rho_a rho_b)

How nu maps onto each form's parameter is in solver/viscosity.py.

Variable smoothing length (Section 2.8, `varh`, a compile-time flag like the others): every pair term uses the
kernel of h_ab = (h_a + h_b)/2 (2.8.3) -- continuity, pressure, every viscosity form (Cleary's and Gingold's
softening eps h_ab^2 too), the wall terms, anti-clumping and the shifting gradients. The forms whose parameter
the mapping of nu divides by h (monaghan_signal, monaghan_gingold: alpha ~ 1/h) get that mapping at h_ab,
alpha_ab = alpha(h_ref) h_ref / h_ab, so every pair realises the same nu. Anti-clumping's W(dp) is taken at the
local spacing h_ab / sigma (2.8.1: dp = h / sigma at every density), so W(r_ab, h_ab) / W(h_ab/sigma, h_ab) =
w(q_ab) / w(1/sigma), the same constant ac_winv as with a constant h. The Omega factors of (6.3.9)-(6.3.11)
(omega_factor, solver/density_rates.py) are folded in outside the loops: P_a/(Omega_a rho_a^2) replaces P_a/rho_a^2
and the density rate is divided by Omega_a (solver/simulation.py).
"""
import math

import numpy as np
from numba import prange

from .jit import njit
from .kernels import kernel_gradient_factor, kernel_support, kernel_value

NO_H = np.zeros(1)  # the per-particle h handed to the loops of a constant-h run (never read)

VISC_NONE = 0
VISC_MONAGHAN_SIGNAL = 1
VISC_MONAGHAN_GINGOLD = 2
VISC_CLEARY = 3
VISC_MORRIS = 4


# ------------------------------------------------------------------ the kernel of a pair (2.4.7, 2.8.3)
@njit(inline="always", cache=True)
def kernel_scales(kcode, h):
    """(S h)^2 (S the kernel's support in h, 2 or 3), 1/h and 1/h^4 of a kernel of smoothing length h: the support
    test, q = r/h and the factor of kernel_gradient_factor (which returns h^4 F). (2h)^2 is 4 h^2 bit for bit."""
    sh = kernel_support(kcode) * h
    return sh * sh, 1.0 / h, 1.0 / (h * h * h * h)


@njit(inline="always", cache=True)
def pair_h(hs, a, b):
    """h_ab = (h_a + h_b)/2 (2.8.3)."""
    return 0.5 * (hs[a] + hs[b])


@njit(inline="always", cache=True)
def pair_scales(varh, kcode, hs, a, b, r2max, invh, fscale):
    """kernel_scales of the pair a, b: at h_ab (2.8.3) with a variable h, else the run's (r2max, invh, fscale)."""
    if varh:
        return kernel_scales(kcode, pair_h(hs, a, b))
    return r2max, invh, fscale


# ------------------------------------------------------------------ the walk of the half list (every pair loop)
@njit(inline="always", cache=True)
def particle_at(walls, x, y, m, kind, a):
    """a's position, mass and kind (0 without walls), read once before its partners."""
    return x[a], y[a], m[a], (kind[a] if walls else 0)


@njit(inline="always", cache=True)
def partner(walls, kind, nbr_index, k, ka):
    """Entry k of the list: the partner b, its kind (0 without walls) and whether the pair carries anything
    (wall-wall pairs do not: a sliding lid would corrupt corner densities)."""
    b = nbr_index[k]
    kb = kind[b] if walls else 0
    return b, kb, not (ka != 0 and kb != 0)


@njit(inline="always", cache=True)
def pair_offset(x, y, b, xa, ya):
    """r_ab = r_a - r_b and |r_ab|^2."""
    dx = xa - x[b]
    dy = ya - y[b]
    return dx, dy, dx * dx + dy * dy


@njit(inline="always", cache=True)
def neighbour_pair(walls, varh, kcode, x, y, kind, hs, nbr_index, k, a, xa, ya, ka, r2max, invh, fscale):
    """Entry k of a's list: (interacts, b, kind of b, r_ab, |r_ab|^2, 1/h and h^4 scale of the pair's kernel);
    it interacts within the support of the pair's kernel (pair_scales) unless both are wall particles."""
    b, kb, carries = partner(walls, kind, nbr_index, k, ka)
    dx, dy, r2 = pair_offset(x, y, b, xa, ya)
    r2cut, invq, fs = pair_scales(varh, kcode, hs, a, b, r2max, invh, fscale)
    return not r2 >= r2cut and carries, b, kb, dx, dy, r2, invq, fs


# ------------------------------------------------------------------ continuity (2.5.5)
@njit(inline="always", cache=True)
def motion_velocity(k, u, v):
    """The velocity with which a particle moves: zero for a sliding wall (kind 2, a belt whose velocity is set but
    whose particles stay put), else its velocity. A particle's own continuity and the walls' work use it."""
    if k == 2:
        return 0.0, 0.0
    return u, v


@njit(inline="always", cache=True)
def continuity_pair(walls, ka, kb, ua, va, ub, vb, ex, ey):
    """The pair's terms of (2.5.5), v_ab . e for a and v_ba . (-e) for b, with e = grad_a W_ab = F r_ab (full_rates) or
    e = r_ab and F applied after (density_rate); with walls each side sees the other's motion velocity (a sliding
    wall's own continuity sees zero velocity)."""
    dda = (ua - ub) * ex + (va - vb) * ey
    ddb = dda
    if walls:
        ua_c, va_c = motion_velocity(ka, ua, va)
        dda = (ua_c - ub) * ex + (va_c - vb) * ey
        ub_m, vb_m = motion_velocity(kb, ub, vb)
        ddb = (ua - ub_m) * ex + (va - vb_m) * ey
    return dda, ddb


# ------------------------------------------------------------------ pressure (2.5.12) and anti-clumping (2.10.1)
@njit(inline="always", cache=True)
def pair_force(acc, j, f, own_b, sx, sy, coef_a, coef_b, gx, gy):
    """A force along grad W on both particles, the pressure's (2.5.12) dv_a/dt = -sum_b m_b (P_a/rho_a^2 +
    P_b/rho_b^2 [+ f_ab]) grad_a W_ab with coef_a = m_b (...), coef_b = m_a (...): a's sums (sx, sy) less coef_a
    grad_a W_ab, returned; b's fields f, f + 1 of row j plus coef_b grad_a W_ab (grad_b W_ba = -grad_a W_ab)."""
    if own_b:
        acc[j, f] += coef_b * gx
        acc[j, f + 1] += coef_b * gy
    return sx - coef_a * gx, sy - coef_a * gy


@njit(inline="always", cache=True)
def int_power(x, n):
    """x^n for an integer n >= 1 by multiplication (a float power costs several times a pair term)."""
    r = x
    for _ in range(n - 1):
        r *= x
    return r


@njit(inline="always", cache=True)
def anticlump_coefficient(form, pa, pb, eps, tension):
    """R_ab of the anti-clumping term R_ab (W/W(dp))^n (2.10.1), pa, pb = P/rho^2. Form 0: (2.10.2) as printed,
    eps (P_a/rho_a^2 + P_b/rho_b^2). Form 1: Monaghan (2000): the same when both pressures are positive, else
    tension (|P_a|/rho_a^2 [P_a < 0] + |P_b|/rho_b^2 [P_b < 0]), which repels under tension."""
    if form == 0 or (pa > 0.0 and pb > 0.0):
        return eps * (pa + pb)
    return tension * (max(-pa, 0.0) + max(-pb, 0.0))


@njit(inline="always", cache=True)
def anticlump_factor(form, pa, pb, eps, tension, kcode, q, q0, winv, n):
    """f_ab = R_ab (W_ab / W(dp))^n of (2.10.1), W_ab / W(dp) = w(q) winv, added to the pressure coefficient."""
    return anticlump_coefficient(form, pa, pb, eps, tension) * int_power(kernel_value(kcode, q, q0) * winv, n)


# ------------------------------------------------------------------ viscosity (2.5.14)-(2.5.19)
@njit(inline="always", cache=True)
def monaghan_signal_pi(vdr, r, rhoa, rhob, ca, cb, visc_a, vsig_w):
    """Pi_ab of (2.5.18): w = vdr / r, Pi = -visc_a v_sig w / rho_bar, with one division."""
    if r == 0.0:
        return 0.0  # coincident particles: grad W = 0 there anyway (avoids 0 * inf)
    rs = rhoa + rhob
    d = 1.0 / (r * rs)
    vsig = ca + cb + vsig_w * abs(vdr * rs * d)
    return -2.0 * visc_a * vsig * vdr * d


@njit(inline="always", cache=True)
def monaghan_gingold_pi(vdr, r2, rhoa, rhob, ca, cb, h, visc_a, visc_eps):
    """Pi_ab of (2.5.14)."""
    return -visc_a * h * 0.5 * (ca + cb) * vdr / (0.5 * (rhoa + rhob) * (r2 + visc_eps * h * h))


@njit(inline="always", cache=True)
def cleary_pi(vdr, r2, rhoa, rhob, h, visc_a, visc_eps):
    """Pi_ab of (2.5.17): with mu = rho nu_c, mu_a mu_b / (rho_a rho_b (mu_a + mu_b)) = nu_c / (rho_a + rho_b)."""
    return -visc_a * vdr / ((rhoa + rhob) * (r2 + visc_eps * h * h))


@njit(inline="always", cache=True)
def artificial_viscosity(code, vdr, r, r2, rhoa, rhob, ca, cb, h, visc_a, visc_eps, vsig_w):
    """Pi_ab of the forms that act through (... + Pi_ab) grad W; 0 for none and morris. vsig_w is the weight of
    |w| in the signal velocity: 2 as (2.5.18) prints it, 0 for a linear viscosity."""
    if code == VISC_MONAGHAN_SIGNAL:
        return monaghan_signal_pi(vdr, r, rhoa, rhob, ca, cb, visc_a, vsig_w)
    if code == VISC_MONAGHAN_GINGOLD:
        return monaghan_gingold_pi(vdr, r2, rhoa, rhob, ca, cb, h, visc_a, visc_eps)
    if code == VISC_CLEARY:
        return cleary_pi(vdr, r2, rhoa, rhob, h, visc_a, visc_eps)
    return 0.0


@njit(inline="always", cache=True)
def morris_coefficient(visc_a, rhoa, rhob, F):
    """f of Morris' form (2.5.19) with mu = rho nu: dv_a/dt += m_b f v_ab, f = nu (rho_a + rho_b) F / (rho_a rho_b)
    (visc_a = nu or its lattice calibration; F the kernel gradient factor, grad_a W_ab = F r_ab)."""
    return visc_a * (rhoa + rhob) * F / (rhoa * rhob)


@njit(inline="always", cache=True)
def viscosity_parameter_at(code, visc_a, href, invh):
    """The form's parameter at a pair's h_ab: the mapping of nu (solver/viscosity.py) gives alpha ~ 1/h for
    monaghan_signal and monaghan_gingold, so alpha(h_ab) = alpha(h_ref) h_ref / h_ab; cleary and morris do not
    depend on h."""
    if code == VISC_MONAGHAN_SIGNAL or code == VISC_MONAGHAN_GINGOLD:
        return visc_a * href * invh
    return visc_a


@njit(inline="always", cache=True)
def pair_viscosity(varh, code, visc_a, h, hs, a, b, invq):
    """(h, parameter) of a pair's viscosity: h_ab (2.8.3) and viscosity_parameter_at h_ab (invq = 1/h_ab) with a
    variable h, else the run's."""
    if varh:
        return pair_h(hs, a, b), viscosity_parameter_at(code, visc_a, h, invq)
    return h, visc_a


@njit(inline="always", cache=True)
def artificial_pair(acc, j, own_b, fluid_a, fluid_b, svx, svy, swv, code, beta_a, beta_b, vdr, r, r2, rhoa, rhob,
                    ca, cb, h, visc_a, visc_eps, vsig_w, ma, mb, ua, va, ub, vb, gx, gy):
    """The forms through Pi_ab (2.5.14, 2.5.17, 2.5.18), a seeing beta_a v_ab and b beta_b v_ab (no_slip_betas):
    a's viscous sums less m_b Pi_a grad_a W_ab, b's row j (fields 3, 4) plus m_a Pi_b grad_a W_ab; with a wall, the
    wall's work -m_f m_w Pi_f v_w . grad_f W into swv (a fluid) or field 6 of row j (b fluid)."""
    pi_a = artificial_viscosity(code, beta_a * vdr, r, r2, rhoa, rhob, ca, cb, h, visc_a, visc_eps, vsig_w)
    svx -= mb * pi_a * gx
    svy -= mb * pi_a * gy
    if own_b:
        pi_b = pi_a
        if beta_b != beta_a:
            pi_b = artificial_viscosity(code, beta_b * vdr, r, r2, rhoa, rhob, ca, cb, h, visc_a, visc_eps, vsig_w)
        acc[j, 3] += ma * pi_b * gx
        acc[j, 4] += ma * pi_b * gy
        if fluid_b:
            acc[j, 6] += mb * ma * pi_b * (ua * gx + va * gy)
    if fluid_a:
        swv -= ma * mb * pi_a * (ub * gx + vb * gy)
    return svx, svy, swv


@njit(inline="always", cache=True)
def morris_pair(acc, j, own_b, fluid_a, fluid_b, svx, svy, swv, f, beta_a, beta_b, ma, mb, ua, va, ub, vb):
    """Morris' form (2.5.19), f = morris_coefficient: a's viscous sums plus m_b f beta_a v_ab, b's row j (fields 3,
    4) less m_a f beta_b v_ab; with a wall, the wall's work m_f m_w f beta v_w . (v_f - v_w) into swv (a fluid) or
    field 6 of row j (b fluid)."""
    dvx = ua - ub
    dvy = va - vb
    fa = mb * f * beta_a
    svx += fa * dvx
    svy += fa * dvy
    if own_b:
        fb = ma * f * beta_b
        acc[j, 3] -= fb * dvx
        acc[j, 4] -= fb * dvy
    if fluid_a:
        swv += ma * fa * (ub * dvx + vb * dvy)
    elif fluid_b:
        acc[j, 6] -= mb * ma * f * beta_b * (ua * dvx + va * dvy)
    return svx, svy, swv


# ------------------------------------------------------------------ walls (Section 2.6, docs/energy.md)
@njit(inline="always", cache=True)
def wall_beta(nx, ny, c, xf, yf, xw, yw, beta_max):
    """Morris et al. (1997) extrapolation factor beta = min(beta_max, 1 + d_w/d_f) for fluid particle f meeting
    wall particle w whose wall is the plane n.r = c: d_f = n.r_f - c, d_w = c - n.r_w."""
    df = nx * xf + ny * yf - c
    dw = c - nx * xw - ny * yw
    beta = beta_max
    if df > 0.0 and 1.0 + dw / df < beta_max:
        beta = 1.0 + dw / df
    return beta


@njit(inline="always", cache=True)
def no_slip_betas(walls, ka, kb, bplane, plane_nx, plane_ny, plane_c, a, b, xa, ya, xb, yb, beta_max):
    """(beta_a, beta_b) of the viscous terms: wall_beta for the fluid side of a fluid-wall pair whose wall particle
    lies on a plane (bplane >= 0), else 1 (first-order no-slip, see full_rates)."""
    beta_a = 1.0
    beta_b = 1.0
    if walls:
        if ka == 0 and bplane[b] >= 0:
            g = bplane[b]
            beta_a = wall_beta(plane_nx[g], plane_ny[g], plane_c[g], xa, ya, xb, yb, beta_max)
        elif kb == 0 and bplane[a] >= 0:
            g = bplane[a]
            beta_b = wall_beta(plane_nx[g], plane_ny[g], plane_c[g], xb, yb, xa, ya, beta_max)
    return beta_a, beta_b


@njit(inline="always", cache=True)
def wall_pressure_power(acc, j, fluid_a, fluid_b, swp, ka, kb, ma, mb, pa, pb, ua, va, ub, vb, gx, gy):
    """The power a moving wall or lid feeds the fluid through the pressure term, -m_f m_w (P_f/rho_f^2 v^k_w +
    P_w/rho_w^2 v^m_w) . grad_f W (k = kinematic velocity, m = motion velocity: a lid's particles stay put): fluid
    a's added to swp, returned; fluid b's to field 5 of row j."""
    if fluid_a:
        mwx, mwy = motion_velocity(kb, ub, vb)
        swp -= ma * mb * ((pa * ub + pb * mwx) * gx + (pa * vb + pb * mwy) * gy)
    elif fluid_b:
        mwx, mwy = motion_velocity(ka, ua, va)
        acc[j, 5] += ma * mb * ((pb * ua + pa * mwx) * gx + (pb * va + pa * mwy) * gy)
    return swp


# ------------------------------------------------------------------ shifting gradients
@njit(inline="always", cache=True)
def add_shift_gradients(acc, row, vol, csign, du, dv, dr, gx, gy):
    """One pair's share of grad C (sign csign) and of the first-order gradients (f_b - f_a) grad_a W of u, v,
    rho into fields 9-16 of `row`, weighted by the partner's volume."""
    acc[row, 9] += csign * vol * gx
    acc[row, 10] += csign * vol * gy
    acc[row, 11] += vol * du * gx
    acc[row, 12] += vol * du * gy
    acc[row, 13] += vol * dv * gx
    acc[row, 14] += vol * dv * gy
    acc[row, 15] += vol * dr * gx
    acc[row, 16] += vol * dr * gy


@njit(inline="always", cache=True)
def shift_pair(acc, i, j, own_b, ma, mb, rhoa, rhob, ua, va, ub, vb, gx, gy):
    """grad C and the first-order gradients of u, v, rho (particle shifting): both particles get (f_b - f_a)
    grad_a W_ab times the partner's volume, a into row i, b into row j (grad_b W_ba = -grad_a W_ab: C flips,
    (f_a - f_b) grad_b W_ba does not)."""
    dub = ub - ua
    dvb = vb - va
    drb = rhob - rhoa
    add_shift_gradients(acc, i, mb / rhob, 1.0, dub, dvb, drb, gx, gy)
    if own_b:
        add_shift_gradients(acc, j, ma / rhoa, -1.0, dub, dvb, drb, gx, gy)


# ------------------------------------------------------------------ chunk-private accumulators (every pair loop)
@njit(inline="always", cache=True)
def zero_window(acc, ch_lo, ch_top, ch_off, c):
    """Zeroes chunk c's window of acc; returns its offset: particle i's row is offset + i."""
    for i in range(ch_off[c], ch_off[c] + ch_top[c] - ch_lo[c]):
        for f in range(acc.shape[1]):
            acc[i, f] = 0.0
    return ch_off[c] - ch_lo[c]


@njit(inline="always", cache=True)
def gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, f):
    """Sum over the chunks whose window holds a, in chunk order, of field f of a's rows."""
    s = 0.0
    for c2 in range(ch_first[c], c + 1):
        if a < ch_top[c2]:
            s += acc[ch_off[c2] - ch_lo[c2] + a, f]
    return s


def specialised(make):
    """Memoise make(*flags) -> a loop compiled with the flags as compile-time constants, so that a scene runs no
    code (and no branch) for a feature it does not use. Each variant compiles on first use (cached on disk)."""
    variants = {}

    def get(*flags):
        key = tuple(bool(f) for f in flags)
        if key not in variants:
            variants[key] = make(*key)
        return variants[key]
    return get


# ------------------------------------------------------------------ the full rates
def full_rates(n_real, x, y, u, v, rho, m, pr2, cs, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first,
               acc, h, kcode, q0, vcode, visc_a, visc_eps, vsig_w, ac_eps, ac_n, ac_winv, ac_form, ac_tension, shift,
               walls, kind, bplane, plane_nx, plane_ny, plane_c, beta_max, wallpow,
               drho, ax, ay, avx, avy, acx, acy, wpp, wpv, grad, varh=False, hs=NO_H):
    """Continuity (2.5.5), pressure (2.5.12) with optional anti-clumping (2.10.1-2.10.2) and viscosity.

    With `varh` the pair kernels use h_ab of the per-particle hs (owned and ghosts; see the module doc) and h is
    the reference smoothing length of the viscosity mapping; else h is the smoothing length.

    `walls` is False for a scene without wall particles: then kind and bplane are never read, so a periodic
    scene pays nothing for them. `kind` covers owned and ghost particles: 0 fluid, 1 wall, 2 sliding wall.
    Wall-wall pairs are skipped.
    Writes drho, the total acceleration (ax, ay), its viscous part (avx, avy) and, with anti-clumping (ac_eps > 0,
    or the monaghan form with ac_tension > 0), its anti-clumping part (acx, acy) for owned particles. When
    `shift` is set, grad has 8 rows:
    the gradient of the particle concentration grad C_a = sum_b (m_b/rho_b) grad W_ab and the first-order
    gradients sum_b (m_b/rho_b) (f_b - f_a) grad W_ab of u, v and rho (for particle shifting).
    With `wallpow` (a wall moves or slides), wpp and wpv get, per fluid particle, the power that walls feed
    into the fluid's kinetic + elastic energy through the pressure and the viscous pair terms (derived in
    docs/energy.md): the work of moving walls and lids, which is not dissipation.
    acc fields: 0 drho, 1-2 pressure (incl. anti-clumping), 3-4 viscous, 5-6 wall power, 7-8 anti-clumping,
    9-16 shifting gradients.

    First-order no-slip (Morris et al. 1997, Section 2.6): when fluid particle a meets wall particle b whose
    wall is the plane n.r = c (bplane[b] >= 0), the viscous terms of a see v_ab = beta (v_a - v_wall) (see
    wall_beta): the wall velocity extrapolated antisymmetrically across the boundary; the wall particle's own
    viscous term sees plain v_ab. Continuity and pressure use the wall velocity itself.
    Returns the number of interacting ordered pairs (a, b), a owned.
    """
    ac = ac_eps > 0.0 or (ac_form == 1 and ac_tension > 0.0)
    return full_rates_loop(walls, ac, shift, wallpow, varh)(
        n_real, x, y, u, v, rho, m, pr2, cs, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first, acc, h,
        kcode, q0, vcode, visc_a, visc_eps, vsig_w, ac_eps, ac_n, ac_winv, ac_form, ac_tension, kind, bplane, plane_nx,
        plane_ny, plane_c, beta_max, drho, ax, ay, avx, avy, acx, acy, wpp, wpv, grad, hs)


@specialised
def full_rates_loop(walls, ac, shift, wallpow, varh=False):
    """The compiled loop of full_rates for one set of features (walls, anti-clumping, shifting, wall power,
    variable h)."""
    @njit(parallel=True, fastmath=False, cache=True)
    def full_rates_variant(n_real, x, y, u, v, rho, m, pr2, cs, nbr_start, nbr_index, ch_lo, ch_top,
                           ch_off, ch_first, acc, h, kcode, q0, vcode, visc_a, visc_eps, vsig_w, ac_eps, ac_n, ac_winv,
                           ac_form, ac_tension, kind, bplane, plane_nx, plane_ny, plane_c, beta_max,
                           drho, ax, ay, avx, avy, acx, acy, wpp, wpv, grad, hs):
        r2max, invh, fscale = kernel_scales(kcode, h)  # kernel_gradient_factor returns h^4 F
        visc = vcode != VISC_NONE
        morris = vcode == VISC_MORRIS
        nch = ch_lo.shape[0] - 1
        # pairs per chunk, summed at the end (numba's parfor reduction analysis rejects a scalar += over chunks
        # whose inner loop has a single `continue`)
        npairs = np.zeros(nch, np.int64)
        for c in prange(nch):
            off = zero_window(acc, ch_lo, ch_top, ch_off, c)
            cnt = 0
            for a in range(ch_lo[c], ch_lo[c + 1]):
                xa, ya, ma, ka = particle_at(walls, x, y, m, kind, a)
                ua = u[a]
                va = v[a]
                rhoa = rho[a]
                pa = pr2[a]
                sd = sx = sy = svx = svy = sacx = sacy = swp = swv = 0.0
                for k in range(nbr_start[a], nbr_start[a + 1]):
                    near, b, kb, dx, dy, r2, invq, fs = neighbour_pair(walls, varh, kcode, x, y, kind, hs, nbr_index,
                                                                       k, a, xa, ya, ka, r2max, invh, fscale)
                    if not near:
                        continue
                    own_b = b < n_real
                    j = off + b
                    r = math.sqrt(r2)
                    q = r * invq
                    F = kernel_gradient_factor(kcode, q, q0) * fs
                    gx = F * dx  # grad_a W_ab; grad_b W_ba = -grad_a W_ab
                    gy = F * dy
                    ub = u[b]
                    vb = v[b]
                    mb = m[b]
                    rhob = rho[b]
                    pb = pr2[b]
                    dda, ddb = continuity_pair(walls, ka, kb, ua, va, ub, vb, gx, gy)  # (2.5.5)
                    sd += mb * dda
                    if own_b:
                        acc[j, 0] += ma * ddb
                    coef = pa + pb  # (2.5.12), with the anti-clumping f_ab of (2.10.1)
                    if ac:
                        fac = anticlump_factor(ac_form, pa, pb, ac_eps, ac_tension, kcode, q, q0, ac_winv, ac_n)
                        coef += fac
                        sacx, sacy = pair_force(acc, j, 7, own_b, sacx, sacy, mb * fac, ma * fac, gx, gy)
                    sx, sy = pair_force(acc, j, 1, own_b, sx, sy, mb * coef, ma * coef, gx, gy)
                    # moving walls and lids: the work they do on the fluid (docs/energy.md)
                    fluid_a = wallpow and ka == 0 and kb != 0
                    fluid_b = wallpow and kb == 0 and ka != 0 and own_b
                    swp = wall_pressure_power(acc, j, fluid_a, fluid_b, swp, ka, kb, ma, mb, pa, pb, ua, va, ub, vb,
                                              gx, gy)
                    if visc:
                        hab, vpar = pair_viscosity(varh, vcode, visc_a, h, hs, a, b, invq)
                        beta_a, beta_b = no_slip_betas(walls, ka, kb, bplane, plane_nx, plane_ny, plane_c, a, b, xa,
                                                       ya, x[b], y[b], beta_max)
                        if morris:
                            f = morris_coefficient(vpar, rhoa, rhob, F)  # visc_a = nu (or its lattice calibration)
                            svx, svy, swv = morris_pair(acc, j, own_b, fluid_a, fluid_b, svx, svy, swv, f, beta_a,
                                                        beta_b, ma, mb, ua, va, ub, vb)
                        else:
                            vdr = (ua - ub) * dx + (va - vb) * dy  # v_ba . r_ba = v_ab . r_ab
                            svx, svy, swv = artificial_pair(acc, j, own_b, fluid_a, fluid_b, svx, svy, swv, vcode,
                                                            beta_a, beta_b, vdr, r, r2, rhoa, rhob, cs[a], cs[b], hab,
                                                            vpar, visc_eps, vsig_w, ma, mb, ua, va, ub, vb, gx, gy)
                    if shift:
                        shift_pair(acc, off + a, j, own_b, ma, mb, rhoa, rhob, ua, va, ub, vb, gx, gy)
                    cnt += 2 if own_b else 1
                i = off + a
                acc[i, 0] += sd
                acc[i, 1] += sx
                acc[i, 2] += sy
                acc[i, 3] += svx
                acc[i, 4] += svy
                if wallpow:
                    acc[i, 5] += swp
                    acc[i, 6] += swv
                if ac:
                    acc[i, 7] += sacx
                    acc[i, 8] += sacy
            npairs[c] = cnt
        for c in prange(nch):
            for a in range(ch_lo[c], ch_lo[c + 1]):
                drho[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 0)
                tvx = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 3)
                tvy = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 4)
                ax[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 1) + tvx
                ay[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 2) + tvy
                avx[a] = tvx
                avy[a] = tvy
                if wallpow:
                    wpp[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 5)
                    wpv[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 6)
                if ac:
                    acx[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 7)
                    acy[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 8)
                if shift:
                    for f in range(8):
                        grad[f, a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 9 + f)
        return npairs.sum()
    return full_rates_variant


def full_rates_fields(shift, anticlump):
    """acc fields full_rates needs (8 make a row one cache line)."""
    return 17 if shift else (9 if anticlump else 8)
