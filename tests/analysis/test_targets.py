"""The verdict layer (analysis.targets): one comparison, checked at its boundary, so that loosening any tolerance
(e.g. doubling it) fails here."""
import math

import numpy as np
import pandas as pd
import pytest

from analysis.targets import check_target, meets

TARGETS = {"taylor_green_decay_rel": 0.03, "taylor_green_nx": 80, "taylor_green_re": 100, "profile_rel": 0.02,
           "cavity_rel": 0.05}


@pytest.mark.parametrize("factor,met", [(1 - 1e-9, True), (1.0, True), (1 + 1e-9, False), (1.5, False),
                                        (2.0, False)])
def test_meets_at_its_boundary(factor, met):
    assert meets(0.03 * factor, 0.03) is met


def test_meets_refuses_what_is_not_a_finite_number():
    assert not meets(float("nan"), 0.03) and not meets(float("inf"), 0.03) and not meets(None, 0.03)
    assert not meets("x", 0.03) and meets("0.01", 0.03)


def _errors(scene, res_key, values, **extra):
    return pd.DataFrame([{"scene": scene, "variant": "baseline", "resolution": n, "error": e, **extra}
                         for n, e in values])


@pytest.mark.parametrize("scene,tol", [("couette", 0.02), ("poiseuille", 0.02)])
@pytest.mark.parametrize("factor,met", [(1 - 1e-9, True), (1.0, True), (1 + 1e-9, False), (1.9, False)])
def test_check_target_reads_the_finest_run_and_compares_at_the_boundary(scene, tol, factor, met):
    """The finest resolution decides; a coarse run far outside the tolerance does not."""
    errors = _errors(scene, "ny", [(10, 10 * tol), (40, factor * tol)])
    c = check_target(errors, scene, TARGETS, "baseline")
    assert c.met is met and c.verdict == ("met" if met else "missed") and c.value == pytest.approx(factor * tol)
    assert c.where == "ny = 40"


@pytest.mark.parametrize("factor,met", [(1.0, True), (1 + 1e-9, False), (2.0, False)])
def test_taylor_green_is_checked_at_the_target_resolution_and_reynolds_number(factor, met):
    errors = _errors("taylor_green", "nx", [(50, 0.001), (80, factor * 0.03), (120, 0.001)], re=100)
    errors.loc[len(errors)] = {"scene": "taylor_green", "variant": "baseline", "resolution": 80, "error": 0.0,
                               "re": 1000}  # another Re at nx = 80 does not count
    c = check_target(errors, "taylor_green", TARGETS, "baseline")
    assert c.met is met and c.where == "nx = 80"


def test_the_cavity_is_judged_on_its_largest_pointwise_deviation():
    errors = _errors("lid_driven_cavity", "nx", [(50, 0.01)], max_error=0.05 * (1 + 1e-9))
    assert check_target(errors, "lid_driven_cavity", TARGETS, "baseline").met is False
    errors["max_error"] = 0.05
    assert check_target(errors, "lid_driven_cavity", TARGETS, "baseline").met is True


def test_a_stopped_run_or_a_missing_error_is_never_met():
    errors = _errors("couette", "ny", [(40, 0.001)], status="stopped at t = 0.1: density")
    c = check_target(errors, "couette", TARGETS, "baseline")
    assert c.met is False and c.verdict == "stopped"
    c = check_target(_errors("couette", "ny", [(40, np.nan)]), "couette", TARGETS, "baseline")
    assert c.met is False and c.reason == "no finite error" and math.isnan(c.value)
    assert check_target(_errors("couette", "ny", [(40, 0.0)]), "couette", TARGETS, "thesis").met is None


def test_the_ledger_table_checks_both_bounds_with_the_one_comparison():
    """residual and non-physical work at, just below and just above their bounds (the sphmix method's rows)."""
    from reports.tables import energy_ledger_table

    tol, bound = 1e-3, 0.01
    rows = [{"study": "validation", "scene": "couette", "variant": "baseline", "method": "sphmix", "resolution": i,
             "residual_rel": tol * f, "non_physical_rel": -bound * f, "failure": "", "path": f"r{i}.nc"}
            for i, f in enumerate((1 - 1e-9, 1.0, 1 + 1e-9, 2.0))]
    df = energy_ledger_table(pd.DataFrame(rows), tol, bound)
    assert list(df["within_tolerance"]) == [True, True, False, False]
    assert list(df["non_physical_ok"]) == [True, True, False, False]  # |non-physical| against the bound
