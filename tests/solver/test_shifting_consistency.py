"""Particle shifting (beyond the thesis) that keeps continuity and feeds no kinetic energy.

Without shifting, continuity (2.5.5) is the exact time derivative of the kernel sum (2.5.3), so rho_cont - rho_sum is a
constant of each particle. A shift moves particles; if the density then moves by dr . grad rho (a Taylor step, the
solver at 40f5b76) the difference drifts one way (periodic forced box, n = 48: its mean -1.33 -> +6.5 by t = 2, the
volume sum m/rho down 1 %). The solver now moves rho by the field carried along plus the mean of continuity
applied to the displacement (trapezoidal in dr), so the mean difference must stay put; and with shift_velocity keep the shift leaves momentum and kinetic energy alone
(the Taylor velocity step fed +23 % of E(0) into the decaying box at n = 48 by t = 1)."""
import numpy as np
import pytest

import solver
from solver import density_rates
from solver.scenes.base import FLUID


def _kernel_sum_offset(sim):
    """mean and the fluid's volume sum m/rho, and rho_cont - rho_sum per fluid particle (by id)."""
    sim._refresh_ghosts()
    nl = sim.nlist
    n = sim.n_real
    r = sim.rho.copy()
    density_rates.density_sum(n, sim.x, sim.y, sim.m, *nl.pairs(), *nl.chunks(), nl.acc(2), sim.h, sim.kcode, sim.q0,
                              False, sim.n_boundary > 0, sim.kind, r, sim.variable_h, sim.hs)
    f = sim.kind[:n] == FLUID
    return float(np.mean(sim.rho[:n][f] - r[:n][f])), float(np.sum(sim.m[:n][f] / sim.rho[:n][f]))


def _run_to(sim, t):
    while sim.time < t - 1e-12:
        sim.step(sim.next_dt())
    return sim


def test_shifting_keeps_the_continuity_density_on_the_kernel_sum():
    """Periodic forced box, n = 48, sphmix preset (shifting, mean density free) over 5 time units: the mean of
    rho_cont - rho_sum stays within 0.05 % of rho of its initial value and the fluid's volume sum m/rho within
    0.1 % of the box area (at 40f5b76: +0.78 % and -0.8 % by t = 2)."""
    sim = solver.build("forced_box", {"n": 48, "boundary": "periodic", "checkpoint_interval": 0})
    assert sim.shift_A > 0 and sim.params["mean_density"] == "free"
    d0, v0 = _kernel_sum_offset(sim)
    assert v0 == pytest.approx(4.0, rel=1e-12)
    worst = 0.0
    for t in (1.0, 2.0, 3.0, 4.0, 5.0):
        _run_to(sim, t)
        d, v = _kernel_sum_offset(sim)
        worst = max(worst, abs(d - d0) / sim.rho_fluid)
        assert abs(v / 4.0 - 1.0) < 1e-3, (t, v)  # the kernel sums' own disorder bias: +0.04 % by t = 5
    assert worst < 5e-4
    assert abs(sim.diagnostics()["energy_residual"]) < 1e-3 * sim.diagnostics()["forcing_energy"]


def _shift_once(shift_velocity):
    """A decaying box after 40 steps, then one more step's shift alone: (momentum, KE) before and after."""
    sim = solver.build("decaying_box", {"n": 32, "modes": 12, "shift_velocity": shift_velocity,
                                        "checkpoint_interval": 0})
    for _ in range(40):
        sim.step(sim.next_dt())
    n = sim.n_real
    f = sim.kind[:n] == FLUID

    def state():
        m, u, v = sim.m[:n][f], sim.u[:n][f], sim.v[:n][f]
        return np.array([np.sum(m * u), np.sum(m * v)]), 0.5 * float(np.sum(m * (u * u + v * v)))

    p0, k0 = state()
    assert np.any(sim.sdx[:n] != 0.0)
    sim._shift()
    n = sim.n_real
    f = sim.kind[:n] == FLUID
    p1, k1 = state()
    return p0, k0, p1, k1, float(np.sqrt(k0 * float(np.sum(sim.m[:n][f]))))


def test_a_kept_velocity_shift_changes_neither_momentum_nor_kinetic_energy():
    p0, k0, p1, k1, scale = _shift_once("keep")
    assert np.all(np.abs(p1 - p0) <= 1e-12 * scale)
    assert k1 == pytest.approx(k0, rel=1e-13)
    # the Taylor step (the solver at 40f5b76) does change both: the check can fail
    p0, k0, p1, k1, scale = _shift_once("taylor")
    assert np.max(np.abs(p1 - p0)) > 1e-9 * scale and abs(k1 / k0 - 1.0) > 1e-9


def test_shifting_feeds_no_energy_into_the_coarse_decaying_box():
    """Decaying box, n = 48, sphmix preset to t = 1: the shift injects less than 1 % of E(0) (at 40f5b76, with the
    Taylor velocity step: +23 %); the ledger still closes."""
    sim = solver.build("decaying_box", {"n": 48, "checkpoint_interval": 0})
    e0 = sim.diagnostics()["kinetic_energy"]
    _run_to(sim, 1.0)
    d = sim.diagnostics()
    assert d["shifting_energy"] < 0.01 * e0
    assert abs(d["energy_residual"]) < 1e-3 * e0


@pytest.mark.parametrize("scene, over", [("decaying_box", {"n": 24}),
                                         ("forced_box", {"n": 24, "boundary": "periodic"})])
def test_the_fused_shift_passes_give_the_separate_passes_particles_bit_for_bit(scene, over):
    """The shift's kernel-sum changes computed in the continuity passes (shift_fused: one walk of the list at r^1 and
    one at the shifted positions) leave every particle where the separate passes do, walls and ghosts included."""
    state = []
    for fused in (True, False):
        sim = solver.build(scene, over | {"method": "sphmix", "checkpoint_interval": 0})
        assert sim.shift_fused  # constant h, continuity density
        sim.shift_fused = fused
        for _ in range(60):
            sim.step(sim.next_dt())
        n = sim.n_real
        o = np.argsort(sim.id[:n])
        state.append(np.stack([a[:n][o] for a in (sim.x, sim.y, sim.u, sim.v, sim.rho, sim.drho)]))
        state.append(sim.diagnostics()["shifting_energy"])
    assert np.array_equal(state[0], state[2]) and state[1] == state[3] != 0.0
