"""SPH rates: small inline pair terms and fused neighbour loops in symmetric (half-pair) form.

The loops walk the half Verlet list of solver.neighbours.NeighbourList: each pair a < b once, its terms added
to a and, with grad_b W_ba = -grad_a W_ab, to b (ghost partners b >= n_real get nothing: their owner meets
the image of a itself). Threads take chunks of owned particles; the partner's share goes into chunk-private
rows of `acc`, summed in a fixed chunk order afterwards, so results do not depend on the thread count.
Pair quantities are handed to the terms ready-made: r_ab, |r_ab|, v_ab, the kernel gradient factor F
(grad_a W_ab = F r_ab, 2.4.7).
Viscosity forms are integer codes (one compiled loop serves all of them):

  0 none
  1 monaghan_signal  (2.5.18) Pi = -alpha v_sig (v_ab.r_ab) / (rho_bar |r_ab|), v_sig = c_a + c_b + 2|w|
  2 monaghan_gingold (2.5.14) Pi = -alpha h c_bar (v_ab.r_ab) / (rho_bar (r^2 + eps h^2))
  3 cleary           (2.5.17) Pi = -C mu_a mu_b / (rho_a rho_b (mu_a + mu_b)) (v_ab.r_ab) / (r^2 + eps h^2)
  4 morris           (2.5.19) dv_a/dt += m_b (mu_a + mu_b) F v_ab / (rho_a rho_b)

How nu maps onto each form's parameter is in solver/viscosity.py.
"""
import math

from numba import njit, prange

from .kernels import kernel_gradient_factor, kernel_value

VISC_NONE = 0
VISC_MONAGHAN_SIGNAL = 1
VISC_MONAGHAN_GINGOLD = 2
VISC_CLEARY = 3
VISC_MORRIS = 4


@njit(inline="always", cache=True)
def artificial_viscosity(code, vdr, r, r2, rhoa, rhob, ca, cb, h, visc_a, visc_eps):
    """Pi_ab of the forms that act through (... + Pi_ab) grad W; 0 for none and morris."""
    if code == VISC_MONAGHAN_SIGNAL:
        # w = vdr / r, Pi = -visc_a v_sig w / rho_bar, with one division
        rs = rhoa + rhob
        d = 1.0 / (r * rs)
        vsig = ca + cb + 2.0 * abs(vdr * rs * d)
        return -2.0 * visc_a * vsig * vdr * d
    if code == VISC_MONAGHAN_GINGOLD:
        return -visc_a * h * 0.5 * (ca + cb) * vdr / (0.5 * (rhoa + rhob) * (r2 + visc_eps * h * h))
    if code == VISC_CLEARY:
        # with mu = rho nu_c:  mu_a mu_b / (rho_a rho_b (mu_a + mu_b)) = nu_c / (rho_a + rho_b)
        return -visc_a * vdr / ((rhoa + rhob) * (r2 + visc_eps * h * h))
    return 0.0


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


@njit(parallel=True, fastmath=False, cache=True)
def full_rates(n_real, x, y, u, v, rho, m, pr2, cs, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first, acc,
               h, kcode, q0, vcode, visc_a, visc_eps, nu, ac_eps, ac_n, ac_winv, shift,
               walls, kind, bplane, plane_nx, plane_ny, plane_c, beta_max,
               drho, ax, ay, avx, avy, gcx, gcy):
    """Continuity (2.5.5), pressure (2.5.12) with optional anti-clumping (2.10.1-2.10.2) and viscosity.

    `walls` is False for a scene without wall particles: then kind and bplane are never read, so a periodic
    scene pays nothing for them. `kind` covers owned and ghost particles: 0 fluid, 1 wall, 2 sliding wall.
    Wall-wall pairs are skipped.
    Writes drho, the total acceleration (ax, ay) and its viscous part (avx, avy) for owned particles, and,
    when `shift` is set, the gradient of the particle concentration grad C_a = sum_b (m_b/rho_b) grad W_ab
    (gcx, gcy) for particle shifting. acc has >= 7 fields (drho, pressure x/y, viscous x/y, grad C x/y; 8
    makes a row one cache line).

    First-order no-slip (Morris et al. 1997, Section 2.6): when fluid particle a meets wall particle b whose
    wall is the plane n.r = c (bplane[b] >= 0), the viscous terms of a see v_ab = beta (v_a - v_wall) (see
    wall_beta): the wall velocity extrapolated antisymmetrically across the boundary; the wall particle's own
    viscous term sees plain v_ab. Continuity and pressure use the wall velocity itself.
    Returns the number of interacting ordered pairs (a, b), a owned.
    """
    r2max = 4.0 * h * h
    invh = 1.0 / h
    fscale = 1.0 / (h * h * h * h)  # kernel_gradient_factor returns h^4 F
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
            ua_c = 0.0 if ka == 2 else ua
            va_c = 0.0 if ka == 2 else va
            sd = 0.0
            sx = 0.0
            sy = 0.0
            svx = 0.0
            svy = 0.0
            scx = 0.0
            scy = 0.0
            for k in range(nbr_start[a], nbr_start[a + 1]):
                b = nbr_index[k]
                dx = xa - x[b]
                dy = ya - y[b]
                r2 = dx * dx + dy * dy
                if r2 >= r2max:
                    continue
                kb = kind[b] if walls else 0
                if ka != 0 and kb != 0:
                    continue  # wall-wall pairs carry nothing (a sliding lid would corrupt corner densities)
                own_b = b < n_real
                j = off + b
                r = math.sqrt(r2)
                q = r * invh
                F = kernel_gradient_factor(kcode, q, q0) * fscale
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
                    ddb = (ua - (0.0 if kb == 2 else ub)) * gx + (va - (0.0 if kb == 2 else vb)) * gy
                sd += mb * dda
                # (2.5.12), (2.10.2) f_ab = eps (P_a/rho_a^2 + P_b/rho_b^2) (W(r)/W(dp))^n
                coef = pa + pr2[b]
                if ac_eps > 0.0:
                    coef += ac_eps * coef * (kernel_value(kcode, q, q0) * ac_winv) ** ac_n
                sx -= mb * coef * gx
                sy -= mb * coef * gy
                if own_b:
                    acc[j, 0] += ma * ddb
                    acc[j, 1] += ma * coef * gx
                    acc[j, 2] += ma * coef * gy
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
                        f = nu * (rhoa + rhob) * F / (rhoa * rhob)
                        fa = mb * f * beta_a
                        svx += fa * dvx
                        svy += fa * dvy
                        if own_b:
                            fb = ma * f * beta_b
                            acc[j, 3] -= fb * dvx
                            acc[j, 4] -= fb * dvy
                    else:
                        vdr = dvx * dx + dvy * dy  # v_ba . r_ba = v_ab . r_ab
                        pi_a = artificial_viscosity(vcode, beta_a * vdr, r, r2, rhoa, rhob, ca, cs[b], h,
                                                    visc_a, visc_eps)
                        svx -= mb * pi_a * gx
                        svy -= mb * pi_a * gy
                        if own_b:
                            pi_b = pi_a
                            if beta_b != beta_a:
                                pi_b = artificial_viscosity(vcode, beta_b * vdr, r, r2, rhoa, rhob, ca, cs[b], h,
                                                            visc_a, visc_eps)
                            acc[j, 3] += ma * pi_b * gx
                            acc[j, 4] += ma * pi_b * gy
                if shift:
                    wb = mb / rhob
                    scx += wb * gx
                    scy += wb * gy
                    if own_b:
                        wa = ma / rhoa
                        acc[j, 5] -= wa * gx
                        acc[j, 6] -= wa * gy
                cnt += 2 if own_b else 1
            i = off + a
            acc[i, 0] += sd
            acc[i, 1] += sx
            acc[i, 2] += sy
            acc[i, 3] += svx
            acc[i, 4] += svy
            if shift:
                acc[i, 5] += scx
                acc[i, 6] += scy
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
            if shift:
                gcx[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 5)
                gcy[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 6)
    return npairs


@njit(parallel=True, fastmath=False, cache=True)
def density_rate(n_real, x, y, u, v, m, walls, kind, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first, acc,
                 h, kcode, q0, drho):
    """Continuity equation (2.5.5) alone: the end-of-step D(r^1, v^1) of (2.7.11). Wall particles sum over
    fluid neighbours only; a sliding wall's own continuity sees zero velocity. acc has 1 field."""
    r2max = 4.0 * h * h
    invh = 1.0 / h
    fscale = 1.0 / (h * h * h * h)
    nch = ch_lo.shape[0] - 1
    for c in prange(nch):
        zero_window(acc, ch_lo, ch_top, ch_off, c)
        off = ch_off[c] - ch_lo[c]
        for a in range(ch_lo[c], ch_lo[c + 1]):
            xa = x[a]
            ya = y[a]
            ua = u[a]
            va = v[a]
            ma = m[a]
            ka = kind[a] if walls else 0
            ua_c = 0.0 if ka == 2 else ua
            va_c = 0.0 if ka == 2 else va
            sd = 0.0
            for k in range(nbr_start[a], nbr_start[a + 1]):
                b = nbr_index[k]
                dx = xa - x[b]
                dy = ya - y[b]
                r2 = dx * dx + dy * dy
                if r2 >= r2max:
                    continue
                kb = kind[b] if walls else 0
                if ka != 0 and kb != 0:
                    continue
                F = kernel_gradient_factor(kcode, math.sqrt(r2) * invh, q0) * fscale
                gx = F * dx
                gy = F * dy
                ub = u[b]
                vb = v[b]
                dda = (ua - ub) * gx + (va - vb) * gy
                ddb = dda
                if walls:
                    dda = (ua_c - ub) * gx + (va_c - vb) * gy
                    ddb = (ua - (0.0 if kb == 2 else ub)) * gx + (va - (0.0 if kb == 2 else vb)) * gy
                sd += m[b] * dda
                if b < n_real:
                    acc[off + b, 0] += ma * ddb
            acc[off + a, 0] += sd
    for c in prange(nch):
        for a in range(ch_lo[c], ch_lo[c + 1]):
            drho[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 0)


@njit(parallel=True, fastmath=False, cache=True)
def density_sum(n_real, x, y, m, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first, acc, h, kcode, q0,
                shepard, rho):
    """rho_a = sum_b m_b W_ab (2.5.3 / 6.3.3), or its Shepard-corrected form (6.3.4) divided by
    sum_b (m_b/rho_b) W_ab -- with the old rho_b as the volume estimate, which is what makes the
    correction restore a uniform density exactly. The self term b = a is included; wall-wall pairs too.
    acc has 2 fields."""
    r2max = 4.0 * h * h
    invh = 1.0 / h
    wscale = 1.0 / (h * h)
    w0 = kernel_value(kcode, 0.0, q0) * wscale
    nch = ch_lo.shape[0] - 1
    for c in prange(nch):
        zero_window(acc, ch_lo, ch_top, ch_off, c)
        off = ch_off[c] - ch_lo[c]
        for a in range(ch_lo[c], ch_lo[c + 1]):
            xa = x[a]
            ya = y[a]
            ma = m[a]
            va = ma / rho[a]
            s = ma * w0
            sw = va * w0
            for k in range(nbr_start[a], nbr_start[a + 1]):
                b = nbr_index[k]
                dx = xa - x[b]
                dy = ya - y[b]
                r2 = dx * dx + dy * dy
                if r2 >= r2max:
                    continue
                w = kernel_value(kcode, math.sqrt(r2) * invh, q0) * wscale
                s += m[b] * w
                sw += m[b] / rho[b] * w
                if b < n_real:
                    acc[off + b, 0] += ma * w
                    acc[off + b, 1] += va * w
            acc[off + a, 0] += s
            acc[off + a, 1] += sw
    for c in prange(nch):
        for a in range(ch_lo[c], ch_lo[c + 1]):
            s = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 0)
            sw = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 1)
            rho[a] = s / sw if shepard else s
