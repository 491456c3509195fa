"""Error budget of the Taylor-Green kinetic-energy decay rate (validation section; thesis Sec. 2.5.3).

The decay rate of a run differs from the exact 16 pi^2 nu by

* the **operator error at t = 0**: the instantaneous decay rate of the initial particle set under the viscous
  term alone, k_0 = -dE/dt / E = -2 sum m v.a_visc / sum m |v|^2 (``kinetic_energy_decay_rate``), against
  16 pi^2 nu. It splits into a **linear part** (the same with the signal velocity of (2.5.18) replaced by the
  linear c_a + c_b) and the **|w| part** (full minus linear), the excess viscosity ~ |grad v| h / c of the 2|w|
  term, proportional to Ma / nx;
* the **lattice floor**, the analytic value of the linear part on a perfect square lattice: the form's shear
  viscosity summed over the lattice relative to the continuum (solver.viscosity.lattice_ratio) for a mode at 45
  degrees (Taylor-Green's orientation), divided by the orientation average when the run's parameter was
  calibrated on the lattice (viscosity_calibration lattice); it does not vanish with nx at fixed h/dp;
* the **remainder** = total - operator error: time stepping, the particle disorder that develops, shifting.

``budget_row`` is pure arithmetic; ``initial_decay_rates`` rebuilds a run's initial state with the solver
(solver.build with the run's resolved configuration) and ``lattice_floor`` calls solver.viscosity, both lazily.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["kinetic_energy_decay_rate", "exact_decay_rate", "initial_decay_rates", "lattice_floor", "budget_row",
           "TAYLOR_GREEN_ANGLE"]

TAYLOR_GREEN_ANGLE = 45.0  # the Taylor-Green velocity modes lie at 45 degrees to the lattice axes


def exact_decay_rate(nu):
    """16 pi^2 nu: the kinetic-energy decay rate of the unit-square Taylor-Green vortex."""
    return 16.0 * math.pi ** 2 * float(nu)


def kinetic_energy_decay_rate(m, u, v, ax, ay):
    """Instantaneous decay rate of E = sum m |v|^2 / 2 under the accelerations (ax, ay):
    k = -(dE/dt) / E = -2 sum m v.a / sum m |v|^2. NaN when E = 0."""
    m, u, v, ax, ay = (np.asarray(a, float) for a in (m, u, v, ax, ay))
    e2 = float(np.sum(m * (u * u + v * v)))
    if e2 <= 0.0:
        return float("nan")
    return -2.0 * float(np.sum(m * (u * ax + v * ay))) / e2


def _viscous_rate(scene, config):
    import solver

    sim = solver.build(scene, config)
    n = sim.n_real
    f = sim.kind[:n] == 0
    rate = kinetic_energy_decay_rate(sim.m[:n][f], sim.u[:n][f], sim.v[:n][f], sim.avx[:n][f], sim.avy[:n][f])
    return rate, float(sim.nu)


def initial_decay_rates(config, scene=None):
    """(full, linear, nu): the t = 0 viscous decay rate of the run described by ``config`` (its resolved scene
    configuration, e.g. scene_config(ds)), with its own signal velocity and with signal_velocity linear. Forms
    without a signal velocity give linear = full."""
    cfg = dict(config)
    scene = scene or cfg.pop("scene", "taylor_green")
    cfg.pop("scene", None)
    full, nu = _viscous_rate(scene, cfg)
    if cfg.get("viscosity") == "monaghan_signal" and cfg.get("signal_velocity", "thesis") != "linear":
        linear, _ = _viscous_rate(scene, {**cfg, "signal_velocity": "linear"})
    else:
        linear = full
    return full, linear, nu


def lattice_floor(form, kernel, q0, h_over_dp, calibration="continuum", angle=TAYLOR_GREEN_ANGLE):
    """Relative excess of the form's linear shear viscosity on the square lattice at h_over_dp for a mode at
    ``angle`` degrees: lattice_ratio(angle) - 1, or lattice_ratio(angle) / lattice_ratio(average) - 1 when the
    parameter was calibrated on the lattice (which divides the orientation average out). 0 for no viscosity."""
    from solver.viscosity import lattice_ratio

    if form in (None, "none"):
        return 0.0
    q0 = float(q0) if kernel == "generalised_cubic" else 1.0
    ratio = lattice_ratio(form, kernel, q0, float(h_over_dp), angle=float(angle))
    if calibration == "lattice" and form != "cleary_literal":
        ratio /= lattice_ratio(form, kernel, q0, float(h_over_dp))
    return float(ratio - 1.0)


def budget_row(total_error, rate_full, rate_linear, exact, floor):
    """The budget of one run as a dict (relative errors, signed: + = decays too fast).

    total = the run's decay-rate error; operator = rate_full / exact - 1; linear = rate_linear / exact - 1;
    w_part = operator - linear; lattice_floor = floor (the analytic value beside ``linear``);
    linear_minus_floor = linear - floor (what the initial particle disorder adds to the linear operator);
    remainder = total - operator."""
    op = float(rate_full) / float(exact) - 1.0
    lin = float(rate_linear) / float(exact) - 1.0
    return {"total_error": float(total_error), "operator_error": op, "linear_part": lin, "w_part": op - lin,
            "lattice_floor": float(floor), "linear_minus_floor": lin - float(floor),
            "remainder": float(total_error) - op}
