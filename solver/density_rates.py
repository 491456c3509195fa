"""The neighbour loops beside the full rates: the continuity rate alone (density_rate, 2.5.5), the density sum
(density_sum, 2.5.3 / 6.3.3-6.3.4), the variable-h smoothing lengths (2.8.1) and Omega factors (6.3.10) and the SPH
vorticity of the diagnostics. The walk of the half list, the pair terms and the chunk accumulators they share, and
the fused loop of the full rates, are in solver/rates.py (whose module doc describes the half-pair form and the chunk
order used here too).
"""
import math

from numba import prange

from .jit import njit
from .kernels import kernel_gradient_factor, kernel_h_derivative, kernel_support, kernel_value
from .rates import (NO_H, continuity_pair, gather_row, kernel_scales, neighbour_pair, pair_h, pair_offset, particle_at,
                    partner, specialised, zero_window)


@njit(inline="always", cache=True)
def continuity_rate_pair(walls, ka, kb, ua, va, ub, vb, dx, dy, F):
    """continuity_pair (2.5.5) along r_ab, times F after the dot product (the order this loop has always used)."""
    dda, ddb = continuity_pair(walls, ka, kb, ua, va, ub, vb, dx, dy)
    return dda * F, ddb * F


def density_rate(n_real, x, y, u, v, m, walls, kind, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first,
                 acc, h, kcode, q0, drho, varh=False, hs=NO_H, du=None, dv=None, drho2=None):
    """Continuity equation (2.5.5) alone: the end-of-step D(r^1, v^1) of (2.7.11). Wall particles sum over
    fluid neighbours only; a sliding wall's own continuity sees zero velocity. acc has 1 field (2 with a second
    rate). With `varh` the kernel of h_ab (2.8.3). With du, dv, drho2 the same sum with (du, dv) in place of
    (u, v) goes into drho2 in the same pass (the shift's kernel-sum change beside D: one walk of the list)."""
    second = du is not None
    if not second:
        du, dv, drho2 = u, v, drho  # not read
    density_rate_loop(walls, varh, second)(n_real, x, y, u, v, m, kind, nbr_start, nbr_index, ch_lo, ch_top,
                                           ch_off, ch_first, acc, h, kcode, q0, drho, hs, du, dv, drho2)


@specialised
def density_rate_loop(walls, varh=False, second=False):
    """The compiled loop of density_rate with or without wall particles, with a constant or a variable h, with or
    without the second rate."""
    @njit(parallel=True, fastmath=False, cache=True)
    def density_rate_variant(n_real, x, y, u, v, m, kind, nbr_start, nbr_index, ch_lo, ch_top, ch_off,
                             ch_first, acc, h, kcode, q0, drho, hs, du, dv, drho2):
        r2max, invh, fscale = kernel_scales(kcode, h)
        nch = ch_lo.shape[0] - 1
        for c in prange(nch):
            off = zero_window(acc, ch_lo, ch_top, ch_off, c)
            for a in range(ch_lo[c], ch_lo[c + 1]):
                xa, ya, ma, ka = particle_at(walls, x, y, m, kind, a)
                sd = 0.0
                sd2 = 0.0
                for k in range(nbr_start[a], nbr_start[a + 1]):
                    near, b, kb, dx, dy, r2, invq, fs = neighbour_pair(walls, varh, kcode, x, y, kind, hs, nbr_index,
                                                                       k, a, xa, ya, ka, r2max, invh, fscale)
                    if not near:
                        continue
                    F = kernel_gradient_factor(kcode, math.sqrt(r2) * invq, q0) * fs
                    dda, ddb = continuity_rate_pair(walls, ka, kb, u[a], v[a], u[b], v[b], dx, dy, F)
                    sd += m[b] * dda
                    if b < n_real:
                        acc[off + b, 0] += ma * ddb
                    if second:
                        dda, ddb = continuity_rate_pair(walls, ka, kb, du[a], dv[a], du[b], dv[b], dx, dy, F)
                        sd2 += m[b] * dda
                        if b < n_real:
                            acc[off + b, 1] += ma * ddb
                acc[off + a, 0] += sd
                if second:
                    acc[off + a, 1] += sd2
        for c in prange(nch):
            for a in range(ch_lo[c], ch_lo[c + 1]):
                drho[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 0)
                if second:
                    drho2[a] = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 1)
    return density_rate_variant


def density_sum(n_real, x, y, m, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first, acc, h, kcode, q0,
                shepard, fluid_only, kind, rho, varh=False, hs=NO_H):
    """rho_a = sum_b m_b W_ab (2.5.3 / 6.3.3), or its Shepard-corrected form (6.3.4) divided by
    sum_b (m_b/rho_b) W_ab -- with the old rho_b as the volume estimate, which is what makes the
    correction restore a uniform density exactly. The self term b = a is included; wall-wall pairs too.
    With fluid_only, rows of wall particles (kind != 0) are left alone: their kernel sums are truncated at
    the outer layers, so they keep their continuity density. acc has 2 fields. With `varh` W_ab is the kernel of
    h_ab (2.8.3; the self term's is h_a)."""
    density_sum_loop(varh)(n_real, x, y, m, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first, acc, h, kcode,
                           q0, shepard, fluid_only, kind, rho, hs)


@njit(inline="always", cache=True)
def value_scale(varh, hs, a, b, wscale):
    """1/h^2, the factor of kernel_value, at the pair's h_ab (2.8.3) with a variable h, else the run's wscale."""
    if varh:
        hab = pair_h(hs, a, b)
        return 1.0 / (hab * hab)
    return wscale


@specialised
def density_sum_loop(varh):
    """The compiled loop of density_sum with a constant or a variable h."""
    @njit(parallel=True, fastmath=False, cache=True)
    def density_sum_variant(n_real, x, y, m, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first, acc, h, kcode,
                            q0, shepard, fluid_only, kind, rho, hs):
        r2max, invh, _ = kernel_scales(kcode, h)
        wscale = 1.0 / (h * h)
        w0 = kernel_value(kcode, 0.0, q0) * wscale
        nch = ch_lo.shape[0] - 1
        for c in prange(nch):
            off = zero_window(acc, ch_lo, ch_top, ch_off, c)
            for a in range(ch_lo[c], ch_lo[c + 1]):
                xa, ya, ma, _ka = particle_at(False, x, y, m, kind, a)
                va = ma / rho[a]
                wself = kernel_value(kcode, 0.0, q0) / (hs[a] * hs[a]) if varh else w0  # W(0, h_a)
                s = ma * wself
                sw = va * wself
                for k in range(nbr_start[a], nbr_start[a + 1]):  # wall-wall pairs too: the walk without walls
                    near, b, _kb, dx, dy, r2, invq, _fs = neighbour_pair(False, varh, kcode, x, y, kind, hs,
                                                                         nbr_index, k, a, xa, ya, 0, r2max, invh, 0.0)
                    if not near:
                        continue
                    w = kernel_value(kcode, math.sqrt(r2) * invq, q0) * value_scale(varh, hs, a, b, wscale)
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
                if not (fluid_only and kind[a] != 0):
                    rho[a] = s / sw if shepard else s
    return density_sum_variant


@njit(cache=True)
def smoothing_lengths(n, m, rho, drho, hdt, sigma, hs):
    """h_a = sigma (m_a / rho_a)^(1/d), d = 2 (2.8.1, 6.3.5), at the density rho_a + hdt drho_a (hdt = 0: the
    current one; else a prediction)."""
    for i in range(n):
        hs[i] = sigma * math.sqrt(m[i] / (rho[i] + hdt * drho[i]))


@njit(cache=True)
def divide_by_omega(n, omega, f):
    """f_i / Omega_i for i < n: P_a/rho_a^2 -> P_a/(Omega_a rho_a^2) in (6.3.11), drho_a -> drho_a/Omega_a in
    (6.3.9)."""
    for i in range(n):
        f[i] /= omega[i]


def omega_factor(n_real, x, y, m, rho, hs, walls, kind, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first,
                 acc, kcode, q0, omega):
    """Omega_a = 1 - (dh_a/drho_a) sum_b m_b dW(r_ab, h_a)/dh_a (6.3.10) with dh_a/drho_a = -h_a/(d rho_a) from
    (2.8.1), d = 2: the kernel of a's own h_a, as in the density sum (6.3.7) it is the derivative of; the self term
    b = a included. Wall particles get Omega = 1 (their sums are truncated at the outer layers; they keep the
    plain continuity). acc has 1 field."""
    omega_loop(walls)(n_real, x, y, m, rho, hs, kind, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first, acc,
                      kcode, q0, omega)


@specialised
def omega_loop(walls):
    """The compiled loop of omega_factor with or without wall particles."""
    @njit(parallel=True, fastmath=False, cache=True)
    def omega_variant(n_real, x, y, m, rho, hs, kind, nbr_start, nbr_index, ch_lo, ch_top, ch_off, ch_first, acc,
                      kcode, q0, omega):
        dw0 = kernel_h_derivative(kcode, 0.0, q0)
        support = kernel_support(kcode)
        nch = ch_lo.shape[0] - 1
        for c in prange(nch):
            off = zero_window(acc, ch_lo, ch_top, ch_off, c)
            for a in range(ch_lo[c], ch_lo[c + 1]):
                xa, ya, ma, ka = particle_at(walls, x, y, m, kind, a)
                ha = hs[a]
                s = ma * dw0 / (ha * ha * ha)
                for k in range(nbr_start[a], nbr_start[a + 1]):
                    b, _kb, carries = partner(walls, kind, nbr_index, k, ka)
                    if not carries:
                        continue  # wall-wall
                    _dx, _dy, r2 = pair_offset(x, y, b, xa, ya)
                    r = math.sqrt(r2)
                    if r < support * ha:  # a's sum, W(r_ab, h_a)
                        s += m[b] * kernel_h_derivative(kcode, r / ha, q0) / (ha * ha * ha)
                    hb = hs[b]
                    if b < n_real and r < support * hb:  # b's sum, W(r_ab, h_b)
                        acc[off + b, 0] += ma * kernel_h_derivative(kcode, r / hb, q0) / (hb * hb * hb)
                acc[off + a, 0] += s
        for c in prange(nch):
            for a in range(ch_lo[c], ch_lo[c + 1]):
                s = gather_row(acc, ch_lo, ch_top, ch_off, ch_first, c, a, 0)
                fluid = not walls or kind[a] == 0
                omega[a] = 1.0 + hs[a] / (2.0 * rho[a]) * s if fluid else 1.0  # (6.3.10), d = 2
    return omega_variant


@njit(cache=True)
def vorticity(n_real, x, y, u, v, rho, m, walls, kind, nbr_start, nbr_index, h, kcode, q0, out, varh=False,
              hs=NO_H):
    """omega_a = sum_b V_b ((v_b - v_a) dW/dx_a - (u_b - u_a) dW/dy_a), V_b = m_b/rho_b: the first-order SPH curl
    (exact for a linear field on a full support), for the owned particles into out. Wall partners enter with their
    velocity, wall-wall pairs are skipped. Serial (a diagnostic, evaluated at diagnostic times only); the pair sums
    are in the list's fixed order, so the result does not depend on the thread count."""
    r2max, invh, fscale = kernel_scales(kcode, h)
    for a in range(n_real):
        out[a] = 0.0
    for a in range(n_real):
        xa, ya, ma, ka = particle_at(walls, x, y, m, kind, a)
        for k in range(nbr_start[a], nbr_start[a + 1]):
            near, b, _kb, dx, dy, r2, invq, fs = neighbour_pair(walls, varh, kcode, x, y, kind, hs, nbr_index, k, a,
                                                                xa, ya, ka, r2max, invh, fscale)
            if not near:
                continue
            F = kernel_gradient_factor(kcode, math.sqrt(r2) * invq, q0) * fs  # grad_a W_ab = F r_ab
            c = (v[b] - v[a]) * dx - (u[b] - u[a]) * dy  # (v_ab x grad_a W_ab) / F with v_ab = v_b - v_a
            out[a] += m[b] / rho[b] * F * c
            if b < n_real:  # grad_b W_ba = -F r_ab and v_a - v_b = -(v_b - v_a): the same product
                out[b] += ma / rho[a] * F * c
