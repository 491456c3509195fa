"""The energy ledger of a run (analysis.validation_ledger.energy_ledger): residual and booked terms relative to the
largest kinetic energy, the tolerance check, and the fallback for files without energy_residual."""
import math

import numpy as np
import pytest

from analysis.validation_ledger import energy_ledger


def run(make_ds, series, time=None):
    x = np.array([0.25, 0.75])
    return make_ds("taylor_green", {"nx": 2}, x, x, 0 * x, 0 * x, [0, 0], [1.0], series=series, time=time)


def test_residual_and_booked_terms_relative_to_max_kinetic_energy(make_ds):
    t = np.linspace(0, 1, 11)
    ke = 2.0 * np.exp(-t)
    visc = 2.0 - ke - 0.001 * t  # dissipation books all but 1e-3 t of the loss
    total = ke + visc
    ds = run(make_ds, {"kinetic_energy": ke, "viscous_energy": visc, "total_energy": total}, time=t)
    ds["energy_residual"] = ("time", total - total[0])
    ds["wall_energy"] = ("time", 0.5 * t)
    led = energy_ledger(ds, tolerance=1e-3)
    assert led["max_kinetic_energy"] == pytest.approx(2.0)
    assert led["residual_rel"] == pytest.approx(0.001 / 2.0)
    assert led["within_tolerance"] is True
    assert led["viscous_energy_rel"] == pytest.approx(visc[-1] / 2.0)
    assert led["wall_energy_rel"] == pytest.approx(0.25)
    assert math.isnan(led["shifting_energy_rel"])  # not in this file
    assert energy_ledger(ds, tolerance=1e-4)["within_tolerance"] is False


def test_without_energy_residual_the_total_energy_change_is_used(make_ds):
    t = np.linspace(0, 1, 5)
    ds = run(make_ds, {"kinetic_energy": np.full(5, 4.0), "total_energy": np.array([1.0, 1.0, 1.2, 0.9, 1.0])},
             time=t)
    led = energy_ledger(ds)
    assert led["residual_rel"] == pytest.approx(0.2 / 4.0) and led["final_residual_rel"] == pytest.approx(0.0)


def test_no_kinetic_energy_gives_nan_not_a_pass(make_ds):
    ds = run(make_ds, {"kinetic_energy": np.zeros(11), "total_energy": np.zeros(11)})
    led = energy_ledger(ds)
    assert math.isnan(led["residual_rel"]) and led["within_tolerance"] is False


def test_a_forced_run_is_measured_against_its_forcing_input(make_ds):
    """The forcing puts in 50 while the kinetic energy stays at 2 (the rest is dissipated): the residual of 0.04
    is 0.08 % of the energy that passed through (the thesis' '< 0.1 % of the forcing input'), not 2 % of max KE."""
    t = np.linspace(0, 1, 11)
    ke = np.minimum(2.0, 10 * t)
    ef = 50.0 * t
    res = 0.04 * t
    ds = run(make_ds, {"kinetic_energy": ke}, time=t)
    ds["energy_residual"] = ("time", res)
    ds_unforced = ds.copy()
    ds["forcing_energy"] = ("time", ef)
    led = energy_ledger(ds, tolerance=1e-3)
    assert led["energy_scale"] == pytest.approx(50.0) and led["max_kinetic_energy"] == pytest.approx(2.0)
    assert led["residual_rel"] == pytest.approx(0.04 / 50.0) and led["within_tolerance"] is True
    assert energy_ledger(ds_unforced)["residual_rel"] == pytest.approx(0.02)


def test_a_run_driven_by_walls_is_measured_against_their_work(make_ds):
    """Cams feed in 30 through the viscous term and 20 through the repulsion of boundary-force particles while the
    kinetic energy stays at 2: the scale is the walls' work, 50."""
    t = np.linspace(0, 1, 11)
    ds = run(make_ds, {"kinetic_energy": np.full(11, 2.0)}, time=t)
    ds["energy_residual"] = ("time", 0.02 * t)
    ds["wall_energy"] = ("time", 30.0 * t)
    ds["boundary_energy"] = ("time", 20.0 * t)
    led = energy_ledger(ds, tolerance=1e-3)
    assert led["energy_scale"] == pytest.approx(50.0)
    assert led["residual_rel"] == pytest.approx(0.02 / 50.0)
    assert led["boundary_energy_rel"] == pytest.approx(20.0 / 50.0)


def test_non_physical_work_counts_a_sink_that_a_later_source_cancels(make_ds):
    t = np.linspace(0, 1, 5)
    shift = np.array([0.0, -0.3, -0.4, -0.1, 0.0])  # removed 0.4, then fed it back: still 0.4 of non-physical work
    smooth = np.array([0.0, 0.0, 0.1, 0.1, 0.1])
    ds = run(make_ds, {"kinetic_energy": np.full(5, 2.0), "total_energy": np.ones(5)}, time=t)
    ds["shifting_energy"] = ("time", shift)
    ds["smoothing_energy"] = ("time", smooth)
    led = energy_ledger(ds)
    assert led["shifting_energy_rel"] == pytest.approx(0.0)  # the end value alone would hide it
    assert led["non_physical_rel"] == pytest.approx((0.4 + 0.1) / 2.0)
    plain = run(make_ds, {"kinetic_energy": np.full(5, 2.0), "total_energy": np.ones(5)}, time=t)
    assert energy_ledger(plain)["non_physical_rel"] == 0.0  # a run without shifting or a density fix
