"""The density treatments at the end of a step: the continuity half step (2.7.11) or summation (2.5.3), the fixed
mean density, and particle shifting (beyond the thesis; after Lind et al. 2012) with the density change it brings.

Each books what it changes in the energy ledger (2.9): fix_mean_density and the Shepard re-initialisation in
smoothing_energy, shift in shifting_energy.
"""
import math

import numpy as np

from . import density_rates, parallel
from .integrator import add_half_rate
from .jit import njit
from .scenes.base import FLUID


@njit(cache=True)
def shift_increments(n, kind, grad, coef, cap, taylor_velocity, sdx, sdy, sdu, sdv, sdq):
    """Particle shifting (beyond the thesis; after Lind et al. 2012): fluid particles move down the gradient of
    particle concentration, dr = -coef grad C (each shift capped at `cap`); with taylor_velocity, v is carried
    along to first order, dv = dr . grad v (grad rows: C, u, v, each x then y), else v is kept (the shift then
    changes neither momentum nor kinetic energy). Walls get zero increments. The density change is continuity
    applied to the displacement (shift below)."""
    for i in range(n):
        dx = 0.0
        dy = 0.0
        if kind[i] == 0:
            dx = -coef * grad[0, i]
            dy = -coef * grad[1, i]
            d = math.sqrt(dx * dx + dy * dy)
            if d > cap:
                dx *= cap / d
                dy *= cap / d
        sdx[i] = dx
        sdy[i] = dy
        if taylor_velocity:
            sdu[i] = dx * grad[2, i] + dy * grad[3, i]
            sdv[i] = dx * grad[4, i] + dy * grad[5, i]
        else:
            sdu[i] = 0.0
            sdv[i] = 0.0
        sdq[i] = dx * grad[6, i] + dy * grad[7, i]


def end_of_step_density(sim, dt):
    """Ghosts (rebuilt if due), then (2.7.11) with D(r^1, v^1) (walls keep continuity under summation
    density), or the summation density (2.5.3).

    With a variable h, D(r^1, v^1) takes h at the predicted rho^1 ~ rho^1/2 + dt/2 D(r^1/2) (D of the half step is
    in drho): h^1 to O(dt^2), where the h of rho^1/2 would leave the continuity half steps an O(dt) error in h,
    and the energy ledger a residual of first order in dt (measured: docs/energy.md). h then follows rho^1."""
    if sim.variable_h and dt and not sim.summation:
        sim._update_smoothing_length(0.5 * dt)
    sim._prepare_pairs()
    if not sim.summation or sim.n_boundary:
        sim._evaluate_density_rate(sim.sdr if dt and sim.shift_fused else None)
        if dt:
            add_half_rate(sim.n_real, sim.rho, sim.drho, dt)
    if sim.summation:  # the ghosts were just rebuilt or refreshed
        sim._summation_density(False)
    sim._update_smoothing_length()  # rho^1 of (2.7.11), or rho moved by shifting


def fix_mean_density(sim):
    """mean_density fixed (beyond the thesis): the fluid fills a closed box, so its mean density sum m / sum
    (m / rho) keeps its initial value; a uniform drift of the continuity density is scaled out, fluid and wall
    particles each to their own initial mean (from the global scene, so every rank takes the same sums); the
    elastic-energy change is booked in smoothing_energy."""
    n = sim.n_real
    before = sim.elastic_energy()
    for fluid in (True, False):
        sel = (sim.kind[:n] == FLUID) == fluid
        g = (sim.setup.kind == FLUID) == fluid
        target = float(np.sum(sim.setup.m[g])) / float(np.sum(sim.setup.m[g] / sim.setup.rho[g])) \
            if np.any(g) else 1.0
        mass = sim.comm.sum(float(np.sum(sim.m[:n][sel])))
        vol = sim.comm.sum(float(np.sum(sim.m[:n][sel] / sim.rho[:n][sel])))
        if vol > 0:
            sim.rho[:n][sel] *= target * vol / mass
    sim._update_smoothing_length()
    sim.smoothing_energy += before - sim.elastic_energy()


def shift(sim):
    """Apply this step's shifting increments (kappa = min(A U dt / h, 0.9 x 2/peak)); book the energy change.

    The kernel sums move with the displacement as continuity (2.5.5) says with dr in place of v dt,
    K_a = sum_b m_b (dr_a - dr_b) . grad_a W_ab, taken by the trapezoidal rule (the mean of the rate at the old and
    the shifted positions; the first-order rate alone overshoots, the shift lowering the sums). shift_density
    kernel_sum moves every rho by K_a, so rho_cont - rho_sum stays what it was particle by particle; mean (the
    default) moves a fluid particle's rho by dr . grad rho (the field carried along) plus the fluid's mean of
    K - dr . grad rho, so the mean of rho_cont - rho_sum and the volume sum m/rho stay put while each offset
    follows the field. Walls (dr = 0) take K_a. A Taylor step alone let sum m/rho drift one way."""
    n = sim.n_real
    before = shift_booked_energy(sim)
    if not sim.shift_fused:  # else the end-of-step D pass has put it in sdr
        shift_density_rate(sim, sim.sdr)  # at the end-of-step positions (the ghosts and list are fresh)
    for name, inc in (("x", "sdx"), ("y", "sdy"), ("u", "sdu"), ("v", "sdv")):
        getattr(sim, name)[:n] += getattr(sim, inc)[:n]
    sim._prepare_pairs()  # may rebuild (the increments are carried with their particle)
    n = sim.n_real
    if sim.shift_fused:  # D at the shifted positions (for the next step's (2.7.8)) in the same pass
        sim._evaluate_density_rate(sim._tmp_f)
    else:
        shift_density_rate(sim, sim._tmp_f)
    drho = 0.5 * (sim.sdr[:n] + sim._tmp_f[:n])
    if sim.shift_density_mean:
        f = sim.kind[:n] == FLUID
        taylor = sim.sdq[:n]
        count = sim.comm.sum(float(np.count_nonzero(f)))
        drho[f] = taylor[f] + parallel.rank_invariant_sum(sim.comm, drho[f] - taylor[f]) / max(count, 1.0)
    sim.rho[:n] += drho
    if sim.shift_fused:
        sim._refresh_ghosts(positions=False)  # the ghosts' rho after the shift, as the D pass would leave them
    sim.shifting_energy += shift_booked_energy(sim) - before


def shift_booked_energy(sim):
    """The energy a shift can change: the fluid's kinetic energy and every particle's elastic energy (the walls'
    density follows the fluid's displacement too), summed over ranks."""
    n = sim.n_real
    f = sim.kind[:n] == FLUID
    ke = 0.5 * float(np.sum(sim.m[:n][f] * (sim.u[:n][f] ** 2 + sim.v[:n][f] ** 2)))
    return sim.comm.sum(ke) + sim.elastic_energy()


def shift_density_rate(sim, out):
    """sum_b m_b (dr_a - dr_b) . grad_a W_ab at the current positions into out (owned particles)."""
    n = sim.n_real
    # the partners' displacements (and h: the end-of-step density has just moved it after the ghost refresh)
    sim.domain.update(n, [sim.sdx, sim.sdy] + sim._ghost_h_arrays())
    nl = sim.nlist
    density_rates.density_rate(n, sim.x, sim.y, sim.sdx, sim.sdy, sim.m, sim.n_boundary > 0, sim.kind_all,
                               *nl.pairs(), *nl.chunks(), nl.acc(1), sim.h, sim.kcode, sim.q0, out,
                               sim.variable_h, sim.hs)
    if sim.omega_correction:  # (6.3.9), as for D
        sim._omega()
        density_rates.divide_by_omega(n, sim.omega, out)
