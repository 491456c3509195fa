"""The Taylor-Green error budget (analysis.error_budget): the decay-rate arithmetic, and the t = 0 viscous
operator of real solver lattices, whose linear part tends to the analytic lattice floor and to zero at large h/dp,
and whose |w| part falls as 1/nx."""
import math

import numpy as np
import pytest

from analysis.error_budget import (budget_row, exact_decay_rate, initial_decay_rates, kinetic_energy_decay_rate,
                                   lattice_floor)


def test_decay_rate_of_a_linear_drag():
    rng = np.random.default_rng(0)
    m, u, v = rng.uniform(0.5, 2, 50), rng.normal(size=50), rng.normal(size=50)
    # a = -k v: dE/dt = -2 k E, so the energy decay rate is 2 k
    assert kinetic_energy_decay_rate(m, u, v, -0.3 * u, -0.3 * v) == pytest.approx(0.6)
    assert math.isnan(kinetic_energy_decay_rate(m, 0 * u, 0 * v, u, v))


def test_budget_row_arithmetic():
    r = budget_row(total_error=0.05, rate_full=1.03, rate_linear=1.01, exact=1.0, floor=0.012)
    assert r["operator_error"] == pytest.approx(0.03) and r["linear_part"] == pytest.approx(0.01)
    assert r["w_part"] == pytest.approx(0.02) and r["remainder"] == pytest.approx(0.02)
    assert r["linear_minus_floor"] == pytest.approx(-0.002)
    assert exact_decay_rate(0.01) == pytest.approx(16 * math.pi ** 2 * 0.01)


def tg(**kw):
    cfg = {"scene": "taylor_green", "re": 100.0, "jitter": 0.0, "kernel": "wendland_c2",
           "viscosity": "monaghan_signal", "viscosity_calibration": "continuum", "signal_velocity": "thesis"}
    cfg.update(kw)
    return cfg


def op_errors(**kw):
    full, linear, nu = initial_decay_rates(tg(**kw))
    ex = exact_decay_rate(nu)
    return full / ex - 1.0, linear / ex - 1.0


def test_linear_operator_error_vanishes_for_a_wide_kernel_on_a_fine_lattice():
    _, wide = op_errors(nx=60, h_over_dp=3.0)
    _, narrow = op_errors(nx=60, h_over_dp=1.3)
    assert abs(wide) < 0.01
    assert abs(wide) < abs(narrow) / 5


def test_linear_part_on_a_perfect_lattice_is_the_analytic_floor():
    _, linear = op_errors(nx=64, h_over_dp=1.95)
    floor = lattice_floor("monaghan_signal", "wendland_c2", 1.0, 1.95, "continuum")
    assert floor > 0.005  # the lattice sum over-counts at 45 degrees
    assert linear == pytest.approx(floor, abs=0.002)
    # with the lattice calibration the orientation average is divided out
    _, cal = op_errors(nx=64, h_over_dp=1.95, viscosity_calibration="lattice")
    floor_cal = lattice_floor("monaghan_signal", "wendland_c2", 1.0, 1.95, "lattice")
    assert abs(floor_cal) < abs(floor) and cal == pytest.approx(floor_cal, abs=0.002)


def test_w_part_falls_as_one_over_nx():
    parts = {}
    for nx in (20, 40):
        full, linear = op_errors(nx=nx, h_over_dp=1.95)
        parts[nx] = full - linear
    assert parts[20] > 0 and parts[40] > 0
    assert parts[20] / parts[40] == pytest.approx(2.0, rel=0.15)
    # and it is absent with the linear signal velocity, and for Morris' form
    full, linear = op_errors(nx=20, h_over_dp=1.95, signal_velocity="linear")
    assert full == linear
    full, linear = op_errors(nx=20, h_over_dp=1.95, viscosity="morris")
    assert full == linear


def test_lattice_floor_of_no_viscosity_and_morris():
    assert lattice_floor("none", "wendland_c2", 1.0, 1.95) == 0.0
    # Morris' form is isotropic: calibrated on the lattice it has no floor at any angle
    assert lattice_floor("morris", "wendland_c2", 1.0, 1.95, "lattice") == pytest.approx(0.0, abs=1e-12)
