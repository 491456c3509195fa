"""Conservation (Sections 2.5.2, 2.9) and reversibility (Section 2.7) of the leapfrog on periodic
Taylor-Green vortices. The lattice is jittered so that no symmetry makes the checks trivial."""
import math

import numpy as np
import pytest

import solver
from solver.checks import reversibility

from sph_helpers import min_image

TG = {"shifting": 0.0, "jitter": 0.3, "seed": 11}


def _mech(d):
    return d["kinetic_energy"] + d["elastic_energy"]


@pytest.mark.parametrize("viscosity", ["none", "monaghan_signal"])
def test_linear_momentum_conserved(viscosity):
    sim = solver.build("taylor_green", dict(TG, nx=18, viscosity=viscosity, re=100))
    d0 = sim.diagnostics()
    mass = float(np.sum(sim.m[:sim.n_real]))
    scale = mass * sim.U
    p0 = np.array([d0["momentum_x"], d0["momentum_y"]])
    assert np.max(np.abs(p0)) > 1e-4 * scale  # the jitter makes the initial momentum non-zero
    worst = 0.0
    for _ in range(50):
        sim.advance(1)
        d = sim.diagnostics()
        worst = max(worst, float(np.max(np.abs(np.array([d["momentum_x"], d["momentum_y"]]) - p0))))
    assert worst < 1e-12 * scale
    # the flow did change: the test is not run on a frozen state
    assert abs(sim.diagnostics()["kinetic_energy"] - d0["kinetic_energy"]) > 1e-6 * d0["kinetic_energy"]


def _energy_drift(dt, t_end=0.12, nx=16):
    sim = solver.build("taylor_green", dict(TG, nx=nx, viscosity="none", dt=dt))
    e0 = _mech(sim.diagnostics())
    worst = 0.0
    for _ in range(int(round(t_end / dt))):
        sim.advance(1)
        worst = max(worst, abs(_mech(sim.diagnostics()) - e0))
    assert sim.time == pytest.approx(t_end, rel=1e-9)
    return worst / e0


def test_inviscid_energy_drift_small_and_second_order():
    """Kinetic + elastic energy is conserved by the semi-discrete equations (2.9.4-2.9.7); the leapfrog error
    is O(dt^2): halving dt divides the drift by about 4."""
    dts = [0.004, 0.002, 0.001]  # the Courant limit (2.7.12) is 0.8 h / 2c = 0.0049 here
    drift = [_energy_drift(dt) for dt in dts]
    assert all(e < 1e-4 for e in drift), drift
    assert drift[0] > 1e-9  # measurable, so the ratio means something
    ratios = [drift[i] / drift[i + 1] for i in range(len(drift) - 1)]
    for r in ratios:
        assert 3.4 < r < 4.6, ratios
    order = np.polyfit(np.log(dts), np.log(drift), 1)[0]
    assert order == pytest.approx(2.0, abs=0.15)


@pytest.mark.parametrize("viscosity", ["monaghan_signal", "monaghan_gingold", "cleary", "morris"])
def test_viscous_energy_bookkeeping(viscosity):
    """With viscosity, the dissipated energy (2.9.8) accounts for the loss of kinetic + elastic energy (2.9.3):
    total = KE + elastic + viscous stays constant to a small fraction of what was dissipated."""
    sim = solver.build("taylor_green", dict(TG, nx=16, viscosity=viscosity, re=20, dt=0.001))
    d0 = sim.diagnostics()
    sim.advance(100)
    d = sim.diagnostics()
    dissipated = d["viscous_energy"]
    assert dissipated > 0.1 * _mech(d0)
    assert _mech(d) < _mech(d0)
    assert abs(d["total_energy"] - d0["total_energy"]) < 1e-3 * dissipated


def _positions_close(p_now, p_start, dp):
    dx = min_image(p_now["x"] - p_start["x"], 1.0)
    dy = min_image(p_now["y"] - p_start["y"], 1.0)
    return float(np.max(np.hypot(dx, dy))) / dp


def test_reversibility_inviscid():
    """(2.7.6)-(2.7.11) are time reversible without viscosity: forward N steps, v -> -v, N steps back. Through
    solver.checks.reversibility, the experiment the workflow runs (workflow/scripts/reversibility.py)."""
    rec = reversibility(dict(TG, nx=20, viscosity="none"), 100, dt=0.002, ladder=[100], keep_states=True)
    assert rec["dt"] == 0.002 and rec["n_steps"] == 100 and [t["n_steps"] for t in rec["ladder"]] == [100]
    st = rec["states"]
    start, mid, end = st["start"], st["mid"], st["end"]
    assert np.array_equal(mid["id"], start["id"]) and np.array_equal(end["id"], start["id"])
    # the record's distances against the test's own minimum image (unit periodic square, dp = 1/20)
    assert rec["max_excursion_dp"] == pytest.approx(_positions_close(mid, start, 1 / 20), rel=1e-12)
    assert rec["max_excursion_dp"] > 1.0  # the particles really moved
    assert rec["max_distance_dp"] < 1e-8
    assert _positions_close(end, start, 1 / 20) < 1e-8
    umax = float(np.max(np.abs(start["u"])))
    assert rec["max_velocity_error"] < 1e-8 * umax
    assert np.max(np.abs(end["u"] + start["u"])) < 1e-8 * umax
    assert np.max(np.abs(end["v"] + start["v"])) < 1e-8 * umax
    assert np.max(np.abs(end["rho"] - start["rho"])) < 1e-10 * st["rho_fluid"]


def test_reversibility_default_dt_and_ladder():
    """The workflow's defaults: dt = 0.2 h / c from the simulation (h = 1.95 / nx, c = 10 U here: half the
    Courant step 0.8 h / (2 c) of (2.7.12)) and the ladder N/16, N/4, N."""
    rec = reversibility({"shifting": 0.0, "nx": 12, "viscosity": "none"}, 32)
    assert rec["dt"] == pytest.approx(0.2 * (1.95 / 12) / 10.0, rel=1e-12)
    assert [t["n_steps"] for t in rec["ladder"]] == [2, 8, 32]
    assert rec["n_steps"] == 32 and rec["nx"] == 12 and rec["dp"] == pytest.approx(1 / 12)
    assert all(t["max_distance_dp"] < 1e-8 for t in rec["ladder"])


def test_viscosity_breaks_reversibility():
    """Control: the same procedure with a dissipative term does not return (so the check above can fail)."""
    rec = reversibility(dict(TG, nx=20, viscosity="monaghan_signal", re=100), 100, dt=0.002, ladder=[100])
    assert rec["max_distance_dp"] > 1e-3
