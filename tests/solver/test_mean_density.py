"""mean_density fixed (beyond the thesis): in a closed box the fluid's mean density sum m / sum (m/rho) cannot
change; the constraint scales out a uniform drift of the continuity density (the disorder bias of the kernel sums
that continuity follows; under the Taylor shift of 40f5b76 also a one-way drift) and books the elastic energy it
removes, so the ledger still closes."""
import numpy as np
import pytest

import solver


def _mean_density(sim, fluid=True):
    from solver.scenes.base import FLUID

    n = sim.n_real
    sel = (sim.kind[:n] == FLUID) == fluid
    return float(np.sum(sim.m[:n][sel]) / np.sum(sim.m[:n][sel] / sim.rho[:n][sel]))


def _advance(sim, steps):
    for _ in range(steps):
        sim.step(sim.next_dt())
    return sim


@pytest.fixture(scope="module")
def pair():
    free = _advance(solver.build("decaying_box", {"n": 24, "modes": 12, "kernel": "wendland_c2", "shifting": 20.0,
                                                  "mean_density": "free"}), 300)
    fixed = _advance(solver.build("decaying_box", {"n": 24, "modes": 12, "kernel": "wendland_c2", "shifting": 20.0,
                                                   "mean_density": "fixed"}), 300)
    return free, fixed


def test_fixed_keeps_the_mean_density(pair):
    free, fixed = pair
    rho = fixed.rho_fluid
    assert _mean_density(fixed) == pytest.approx(rho, rel=1e-12)
    assert _mean_density(fixed, fluid=False) == pytest.approx(rho, rel=1e-12)
    assert abs(_mean_density(free) / rho - 1.0) > 1e-5  # without it the mean drifts


def test_fixed_books_what_it_removes(pair):
    _, fixed = pair
    d = fixed.diagnostics()
    assert d["smoothing_energy"] != 0.0
    assert abs(d["energy_residual"]) < 1e-4 * d["kinetic_energy"]
