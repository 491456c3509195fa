"""The viscous dissipation measured from the velocity field, beside the booked one.

energy_residual closes by construction for every booked work term: the viscous work is booked from the same
accelerations that move the particles, so a viscous force 3 times too strong still closes the ledger (Taylor-Green
nx = 24: -1.2e-4). `enstrophy_dissipation` = nu sum m omega^2, with omega the SPH curl of the velocity, is the
dissipation of an incompressible flow with periodic or no-slip walls measured another way; on a smooth flow it must
match -viscous_power, and it does not when the viscous term is wrong."""
import math

import pytest

import solver
from solver.kernels import fourier_2d


def _taylor_green(nx=48, re=100.0):
    sim = solver.build("taylor_green", {"nx": nx, "re": re, "checkpoint_interval": 0})
    assert sim.params["viscosity"] == "morris"
    return sim


def _advance(sim, t):
    while sim.time < t - 1e-12:
        sim.step(sim.next_dt())
    return sim.diagnostics()


def _curl_response(sim):
    """The SPH curl of a mode of wavenumber k reads W^(kh) of the true one (sum_b V_b (f_b - f_a) grad W = ik W^ f):
    Taylor-Green's vorticity has |k| = 2 pi sqrt 2, so nu sum m omega^2 reads W^(kh)^2 of nu int omega^2."""
    return fourier_2d(sim.params["kernel"], 2.0 * math.pi * math.sqrt(2.0) * sim.h) ** 2


def test_enstrophy_dissipation_is_the_exact_one_on_taylor_green():
    """nu int rho omega^2 = 4 pi^2 nu exp(-16 pi^2 nu t) for u = -cos 2pi x sin 2pi y (rho = 1, unit square): the
    measured one within 2 % of it times the curl's response (0.964 at nx 48), the booked viscous power within 2 % of
    it."""
    sim = _taylor_green()
    d = _advance(sim, 0.1)
    exact = 4.0 * math.pi ** 2 * sim.nu * math.exp(-16.0 * math.pi ** 2 * sim.nu * sim.time)
    assert d["enstrophy_dissipation"] == pytest.approx(exact * _curl_response(sim), rel=0.02)
    assert -d["viscous_power"] == pytest.approx(exact, rel=0.02)


def test_a_viscous_term_scaled_by_1_5_is_seen_but_the_ledger_still_closes():
    sim = _taylor_green()
    _advance(sim, 0.05)
    sim.visc_a *= 1.5  # a wrong viscous force (the mapping of nu off by 1.5)
    d = _advance(sim, 0.1)
    ratio = -d["viscous_power"] / (d["enstrophy_dissipation"] / _curl_response(sim))
    assert ratio > 1.35  # the correct term keeps it within 2 % of 1 (above)
    assert abs(d["energy_residual"]) < 1e-3 * d["kinetic_energy"]  # blind to it
