"""The compiled pieces of the reversible leapfrog (2.7.6)-(2.7.11) and of its energy ledger (2.9.8), (2.9.9).

Simulation.step (solver/simulation.py) calls them in order: first_half, the full rate evaluation, second_half,
step_powers (and body_power), then add_half_rate after the end-of-step density rate. add_forcing adds a forcing
or body acceleration to the half-step accelerations (6.1.6). Each works on the owned particles [0, n) and moves
only the fluid (kind 0) unless it says otherwise.
"""
from .jit import njit


@njit(cache=True)
def first_half(n, kind, x, y, u, v, rho, u0, v0, ax, ay, drho, fx, fy, dt):
    """(2.7.6)-(2.7.8) with the body force (fx, fy) in the predictor; walls keep their velocity and position
    (moving walls are placed separately)."""
    hdt = 0.5 * dt
    for i in range(n):
        rho[i] += hdt * drho[i]
        if kind[i] == 0:
            u0[i] = u[i]
            v0[i] = v[i]
            x[i] += hdt * u[i]
            y[i] += hdt * v[i]
            u[i] += hdt * (ax[i] + fx)
            v[i] += hdt * (ay[i] + fy)


@njit(cache=True)
def second_half(n, kind, x, y, u, v, u0, v0, ax, ay, fx, fy, dt):
    """(2.7.9)-(2.7.10), with a uniform body force (fx, fy) on the fluid."""
    hdt = 0.5 * dt
    for i in range(n):
        if kind[i] == 0:
            u[i] = u0[i] + dt * (ax[i] + fx)
            v[i] = v0[i] + dt * (ay[i] + fy)
            x[i] += hdt * u[i]
            y[i] += hdt * v[i]


@njit(cache=True)
def add_half_rate(n, rho, drho, dt):
    for i in range(n):
        rho[i] += 0.5 * dt * drho[i]  # (2.7.11)


@njit(cache=True)
def step_powers(n, kind, m, u0, v0, u, v, ax, ay, avx, avy, acx, acy, anticlump, afx, afy, forced, fx, fy):
    """(total, viscous, anti-clumping, body-force, forcing) power on the fluid, sum m a . (v^0 + v^1)/2 (2.9.8,
    2.9.9): with the time-centred velocity the kinetic energy change of a step, dt times the total, splits
    exactly among the terms (the rest is the pressure's, the elastic exchange)."""
    pt = 0.0
    pv = 0.0
    pa = 0.0
    pf = 0.0
    pF = 0.0
    for i in range(n):
        if kind[i] == 0:
            ub = 0.5 * (u0[i] + u[i])
            vb = 0.5 * (v0[i] + v[i])
            pt += m[i] * (ub * (ax[i] + fx) + vb * (ay[i] + fy))
            pv += m[i] * (ub * avx[i] + vb * avy[i])
            pf += m[i] * (ub * fx + vb * fy)
            if anticlump:
                pa += m[i] * (ub * acx[i] + vb * acy[i])
            if forced:
                pF += m[i] * (ub * afx[i] + vb * afy[i])
    return pt, pv, pa, pf, pF


@njit(cache=True)
def body_power(n, kind, m, u0, v0, u, v, bx, by):
    """Power of a body acceleration (bx, by) on the fluid with the time-centred velocity, sum m b . (v^0 + v^1)/2,
    as step_powers books the forcing."""
    p = 0.0
    for i in range(n):
        if kind[i] == 0:
            p += m[i] * (0.5 * (u0[i] + u[i]) * bx[i] + 0.5 * (v0[i] + v[i]) * by[i])
    return p


@njit(cache=True)
def add_forcing(n, kind, ax, ay, afx, afy):
    """(6.1.6): the forcing acceleration joins the SPH one on the fluid."""
    for i in range(n):
        if kind[i] == 0:
            ax[i] += afx[i]
            ay[i] += afy[i]
