"""SPH rates: small inline pair terms and the fused neighbour loop of full_rates in symmetric (half-pair) form.

Here: the viscosity codes, the pair terms, the chunked accumulators every pair loop shares (zero_window, gather_row,
specialised) and full_rates. The other neighbour loops (the continuity rate alone, the density sum, Omega, the
smoothing lengths, the vorticity) are in solver/density_rates.py, the boundary-force loop in solver/boundary_force.py.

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
from numba import njit, prange

from .kernels import kernel_gradient_factor, kernel_support, kernel_value

NO_H = np.zeros(1)  # the per-particle h handed to the loops of a constant-h run (never read)

VISC_NONE = 0
VISC_MONAGHAN_SIGNAL = 1
VISC_MONAGHAN_GINGOLD = 2
VISC_CLEARY = 3
VISC_MORRIS = 4


@njit(inline="always", cache=True)
def artificial_viscosity(code, vdr, r, r2, rhoa, rhob, ca, cb, h, visc_a, visc_eps, vsig_w):
    """Pi_ab of the forms that act through (... + Pi_ab) grad W; 0 for none and morris. vsig_w is the weight of
    |w| in the signal velocity: 2 as (2.5.18) prints it, 0 for a linear viscosity."""
    if code == VISC_MONAGHAN_SIGNAL:
        # w = vdr / r, Pi = -visc_a v_sig w / rho_bar, with one division
        if r == 0.0:
            return 0.0  # coincident particles: grad W = 0 there anyway (avoids 0 * inf)
        rs = rhoa + rhob
        d = 1.0 / (r * rs)
        vsig = ca + cb + vsig_w * abs(vdr * rs * d)
        return -2.0 * visc_a * vsig * vdr * d
    if code == VISC_MONAGHAN_GINGOLD:
        return -visc_a * h * 0.5 * (ca + cb) * vdr / (0.5 * (rhoa + rhob) * (r2 + visc_eps * h * h))
    if code == VISC_CLEARY:
        # with mu = rho nu_c:  mu_a mu_b / (rho_a rho_b (mu_a + mu_b)) = nu_c / (rho_a + rho_b)
        return -visc_a * vdr / ((rhoa + rhob) * (r2 + visc_eps * h * h))
    return 0.0


@njit(inline="always", cache=True)
def morris_coefficient(visc_a, rhoa, rhob, F):
    """f of Morris' form (2.5.19) with mu = rho nu: dv_a/dt += m_b f v_ab, f = nu (rho_a + rho_b) F / (rho_a rho_b)
    (visc_a = nu or its lattice calibration; F the kernel gradient factor, grad_a W_ab = F r_ab)."""
    return visc_a * (rhoa + rhob) * F / (rhoa * rhob)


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


@njit(inline="always", cache=True)
def viscosity_parameter_at(code, visc_a, href, invh):
    """The form's parameter at a pair's h_ab: the mapping of nu (solver/viscosity.py) gives alpha ~ 1/h for
    monaghan_signal and monaghan_gingold, so alpha(h_ab) = alpha(h_ref) h_ref / h_ab; cleary and morris do not
    depend on h."""
    if code == VISC_MONAGHAN_SIGNAL or code == VISC_MONAGHAN_GINGOLD:
        return visc_a * href * invh
    return visc_a


@njit(inline="always", cache=True)
def motion_velocity(k, u, v):
    """The velocity with which a particle moves: zero for a sliding wall (kind 2, a belt whose velocity is set but
    whose particles stay put), else its velocity. A particle's own continuity and the walls' work use it."""
    if k == 2:
        return 0.0, 0.0
    return u, v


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


@njit(inline="always")
def continuity_pair(walls, ka, kb, ua, va, ub, vb, dx, dy, F):
    """The pair's terms of (2.5.5), v_ab . grad_a W_ab for a and for b (F: grad W over r); with walls, each side sees
    the other's motion velocity (a sliding wall's own continuity sees zero velocity)."""
    dda = ((ua - ub) * dx + (va - vb) * dy) * F
    ddb = dda
    if walls:
        ua_c, va_c = motion_velocity(ka, ua, va)
        dda = ((ua_c - ub) * dx + (va_c - vb) * dy) * F
        ub_m, vb_m = motion_velocity(kb, ub, vb)
        ddb = ((ua - ub_m) * dx + (va - vb_m) * dy) * F
    return dda, ddb


@njit(inline="always", cache=True)
def zero_window(acc, ch_lo, ch_top, ch_off, c):
    for i in range(ch_off[c], ch_off[c] + ch_top[c] - ch_lo[c]):
        for f in range(acc.shape[1]):
            acc[i, f] = 0.0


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
        npairs = 0
        for c in prange(nch):
            zero_window(acc, ch_lo, ch_top, ch_off, c)
            off = ch_off[c] - ch_lo[c]  # row of particle i in this chunk's window: off + i
            cnt = 0
            for a in range(ch_lo[c], ch_lo[c + 1]):
                xa = x[a]
                ya = y[a]
                ua = u[a]
                va = v[a]
                rhoa = rho[a]
                ma = m[a]
                pa = pr2[a]
                ca = cs[a]
                ka = kind[a] if walls else 0
                # a sliding wall (kind 2, a belt: velocity set, particles fixed) does not move, so its own
                # continuity sees zero velocity; its neighbours still see the belt velocity
                ua_c, va_c = motion_velocity(ka, ua, va)
                sd = 0.0
                sx = 0.0
                sy = 0.0
                svx = 0.0
                svy = 0.0
                sacx = 0.0
                sacy = 0.0
                swp = 0.0
                swv = 0.0
                for k in range(nbr_start[a], nbr_start[a + 1]):
                    b = nbr_index[k]
                    dx = xa - x[b]
                    dy = ya - y[b]
                    r2 = dx * dx + dy * dy
                    if varh:
                        hab = pair_h(hs, a, b)  # (2.8.3)
                        r2cut, invq, fs = kernel_scales(kcode, hab)
                        vpar = viscosity_parameter_at(vcode, visc_a, h, invq)
                    else:
                        hab, r2cut, invq, fs, vpar = h, r2max, invh, fscale, visc_a
                    if r2 >= r2cut:
                        continue
                    kb = kind[b] if walls else 0
                    if ka != 0 and kb != 0:
                        continue  # wall-wall pairs carry nothing (a sliding lid would corrupt corner densities)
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
                    dvx = ua - ub
                    dvy = va - vb
                    # (2.5.5) for a and for b: v_ab . grad_a W_ab = v_ba . grad_b W_ba, but for a sliding wall
                    dda = dvx * gx + dvy * gy
                    ddb = dda
                    if walls:
                        dda = (ua_c - ub) * gx + (va_c - vb) * gy
                        ub_m, vb_m = motion_velocity(kb, ub, vb)
                        ddb = (ua - ub_m) * gx + (va - vb_m) * gy
                    sd += mb * dda
                    # (2.5.12) with the anti-clumping f_ab of (2.10.1)
                    pb = pr2[b]
                    coef = pa + pb
                    if ac:
                        fac = anticlump_coefficient(ac_form, pa, pb, ac_eps, ac_tension) * \
                            int_power(kernel_value(kcode, q, q0) * ac_winv, ac_n)
                        coef += fac
                        sacx -= mb * fac * gx
                        sacy -= mb * fac * gy
                        if own_b:
                            acc[j, 7] += ma * fac * gx
                            acc[j, 8] += ma * fac * gy
                    sx -= mb * coef * gx
                    sy -= mb * coef * gy
                    if own_b:
                        acc[j, 0] += ma * ddb
                        acc[j, 1] += ma * coef * gx
                        acc[j, 2] += ma * coef * gy
                    # moving walls and lids: power fed into the fluid (k = kinematic velocity, m = motion velocity:
                    # a lid's particles stay put) -m_f m_w (P_f/rho_f^2 v^k_w + P_w/rho_w^2 v^m_w) . grad_f W
                    fluid_a = wallpow and ka == 0 and kb != 0
                    fluid_b = wallpow and kb == 0 and ka != 0 and own_b
                    if fluid_a:
                        mwx, mwy = motion_velocity(kb, ub, vb)
                        swp -= ma * mb * ((pa * ub + pb * mwx) * gx + (pa * vb + pb * mwy) * gy)
                    elif fluid_b:
                        mwx, mwy = ua_c, va_c
                        acc[j, 5] += ma * mb * ((pb * ua + pa * mwx) * gx + (pb * va + pa * mwy) * gy)
                    if visc:
                        beta_a = 1.0
                        beta_b = 1.0
                        if walls:
                            if ka == 0 and bplane[b] >= 0:
                                g = bplane[b]
                                beta_a = wall_beta(plane_nx[g], plane_ny[g], plane_c[g], xa, ya, x[b], y[b], beta_max)
                            elif kb == 0 and bplane[a] >= 0:
                                g = bplane[a]
                                beta_b = wall_beta(plane_nx[g], plane_ny[g], plane_c[g], x[b], y[b], xa, ya, beta_max)
                        if morris:
                            # (2.5.19) with mu = rho nu
                            f = morris_coefficient(vpar, rhoa, rhob, F)  # visc_a = nu (or its lattice calibration)
                            fa = mb * f * beta_a
                            svx += fa * dvx
                            svy += fa * dvy
                            if own_b:
                                fb = ma * f * beta_b
                                acc[j, 3] -= fb * dvx
                                acc[j, 4] -= fb * dvy
                            # wall work: m_f m_w f beta v_w . (v_f - v_w)
                            if fluid_a:
                                swv += ma * fa * (ub * dvx + vb * dvy)
                            elif fluid_b:
                                acc[j, 6] -= mb * ma * f * beta_b * (ua * dvx + va * dvy)
                        else:
                            vdr = dvx * dx + dvy * dy  # v_ba . r_ba = v_ab . r_ab
                            pi_a = artificial_viscosity(vcode, beta_a * vdr, r, r2, rhoa, rhob, ca, cs[b], hab,
                                                        vpar, visc_eps, vsig_w)
                            svx -= mb * pi_a * gx
                            svy -= mb * pi_a * gy
                            if own_b:
                                pi_b = pi_a
                                if beta_b != beta_a:
                                    pi_b = artificial_viscosity(vcode, beta_b * vdr, r, r2, rhoa, rhob, ca, cs[b], hab,
                                                                vpar, visc_eps, vsig_w)
                                acc[j, 3] += ma * pi_b * gx
                                acc[j, 4] += ma * pi_b * gy
                                if fluid_b:  # wall work -m_f m_w Pi_f v_w . grad_f W
                                    acc[j, 6] += mb * ma * pi_b * (ua * gx + va * gy)
                            if fluid_a:
                                swv -= ma * mb * pi_a * (ub * gx + vb * gy)
                    if shift:
                        # grad C and the first-order gradients of u, v, rho: both particles get (f_b - f_a) grad_a W
                        # times the partner's volume
                        wb = mb / rhob
                        dub = ub - ua
                        dvb = vb - va
                        drb = rhob - rhoa
                        add_shift_gradients(acc, off + a, wb, 1.0, dub, dvb, drb, gx, gy)  # a's row
                        if own_b:  # grad_b W_ba = -grad_a W_ab: C flips, (f_a - f_b) grad_b W_ba does not
                            add_shift_gradients(acc, j, ma / rhoa, -1.0, dub, dvb, drb, gx, gy)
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
            npairs += cnt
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
        return npairs
    return full_rates_variant


def full_rates_fields(shift, anticlump):
    """acc fields full_rates needs (8 make a row one cache line)."""
    return 17 if shift else (9 if anticlump else 8)

