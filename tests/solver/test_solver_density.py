"""Summation density (2.5.3) and its Shepard-corrected re-initialisation (6.3.4) on uniform lattices."""
import numpy as np
import pytest

import solver

from sph_helpers import KERNELS_NP, pair_geometry

# plain lattice sums of a kernel deviate from 1 by a kernel- and h/dp-dependent amount (Wendland C2 at
# h/dp = 1.95: ~1.3e-3; cubic spline: ~2e-5)
LATTICE_TOL = {"wendland_c2": 2e-3, "cubic_spline": 1e-4}


def _at_rest(sim):
    n = sim.n_real
    sim.u[:n] = 0.0
    sim.v[:n] = 0.0
    sim.rho[:n] = sim.rho_fluid
    sim._refresh_ghosts()
    return n


@pytest.mark.parametrize("kernel", ["wendland_c2", "cubic_spline"])
def test_summation_on_periodic_lattice(kernel):
    sim = solver.build("taylor_green", {"nx": 20, "kernel": kernel, "jitter": 0.0})
    n = _at_rest(sim)
    sim._summation_density(False)
    rho = sim.rho[:n].copy()
    # every lattice site is equivalent on the periodic lattice: one value for all (this checks the ghosts)
    assert np.ptp(rho) < 1e-12 * sim.rho_fluid
    assert abs(rho.mean() / sim.rho_fluid - 1.0) < LATTICE_TOL[kernel]
    # and it is the lattice sum of (2.5.3), computed independently with the minimum image
    x, y, m = sim.x[:n], sim.y[:n], sim.m[:n]
    _, _, r = pair_geometry(x, y, 1.0, 1.0)
    w = KERNELS_NP[kernel][0](r, sim.h)
    ref = (m[None, :] * w).sum(axis=1)
    np.testing.assert_allclose(rho, ref, rtol=1e-12)


def test_summation_with_walls():
    """Channel at rest: fluid next to the walls has a full kernel support thanks to the wall layers."""
    sim = solver.build("couette", {"ny": 12})
    n = _at_rest(sim)
    sim._summation_density(False)
    fluid = sim.kind[:n] == 0
    rho = sim.rho[:n][fluid]
    assert np.ptp(rho) < 1e-12 * sim.rho_fluid
    assert abs(rho.mean() / sim.rho_fluid - 1.0) < LATTICE_TOL["wendland_c2"]


@pytest.mark.parametrize("jitter", [0.0, 0.5])
def test_shepard_restores_uniform_density_exactly(jitter):
    """(6.3.4) with the particle volumes m/rho: a uniform density is reproduced to rounding, even on a
    disordered lattice where the plain sum is visibly off."""
    sim = solver.build("taylor_green", {"nx": 20, "jitter": jitter, "seed": 4})
    n = _at_rest(sim)
    sim._summation_density(False)
    plain = sim.rho[:n].copy()
    sim.rho[:n] = sim.rho_fluid
    sim._refresh_ghosts()
    sim._summation_density(True)
    assert np.max(np.abs(sim.rho[:n] / sim.rho_fluid - 1.0)) < 1e-12
    if jitter:
        assert np.max(np.abs(plain / sim.rho_fluid - 1.0)) > 1e-2


def test_shepard_keeps_a_smooth_density_field():
    """(6.3.4) smooths the density field without erasing it: a long-wave density perturbation carried by the
    particles survives the re-initialisation (up to kernel smoothing), whereas the plain sum with equal
    masses cannot see it at all."""
    sim = solver.build("taylor_green", {"nx": 20, "jitter": 0.0})
    n = _at_rest(sim)
    amp = 1e-3
    field = sim.rho_fluid * (1.0 + amp * np.sin(2 * np.pi * sim.x[:n]))
    sim.rho[:n] = field
    sim._refresh_ghosts()
    sim._summation_density(True)
    shep = sim.rho[:n].copy()
    sim.rho[:n] = field
    sim._refresh_ghosts()
    sim._summation_density(False)
    plain = sim.rho[:n].copy()
    assert np.max(np.abs(shep - field)) < 0.1 * amp * sim.rho_fluid
    assert np.ptp(plain) < 1e-12 * sim.rho_fluid  # blind to the field
    assert np.max(np.abs(plain - field)) > 0.5 * amp * sim.rho_fluid


def test_reinit_every_step_keeps_rest_state_exact():
    sim = solver.build("taylor_green", {"nx": 16, "reinit_every": 1, "viscosity": "none", "dt": 1e-3})
    n = _at_rest(sim)
    sim._evaluate_full(initial=True)
    sim.advance(3)
    assert np.max(np.abs(sim.rho[:n] / sim.rho_fluid - 1.0)) < 1e-12
    assert np.max(np.abs(sim.u[:n])) == 0.0


def test_summation_mode_in_simulation():
    """density=summation: after a step the densities are the SPH sum at the new positions."""
    sim = solver.build("taylor_green", {"nx": 16, "density": "summation", "jitter": 0.3, "shifting": 0.0})
    sim.advance(2)
    n = sim.n_real
    x, y, m = sim.x[:n], sim.y[:n], sim.m[:n]
    _, _, r = pair_geometry(x, y, 1.0, 1.0)
    ref = (m[None, :] * KERNELS_NP["wendland_c2"][0](r, sim.h)).sum(axis=1)
    np.testing.assert_allclose(sim.rho[:n], ref, rtol=1e-12)
