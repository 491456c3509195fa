"""Table builders: the right rows, the reference values beside ours, target checks, escaping."""
import math

import numpy as np
import pandas as pd
import pytest

from analysis.validation_tables import fit_orders
from reports import tables


def test_fit_orders_recovers_power_laws(errors):
    orders = fit_orders(errors)
    assert len(orders) == 4 * 3
    base = orders[(orders.scene == "couette") & (orders.variant == "baseline")].iloc[0]
    assert base.order == pytest.approx(1.5)
    assert base.resolution_min == 10 and base.resolution_max == 40 and base.n_runs == 3
    assert base.error_at_finest == pytest.approx(0.8 * 40 ** -1.5)


def test_validation_errors_table_reference_first(errors):
    t = tables.validation_errors_table(errors, reference="h1.3")
    tg = t[t.scene == "taylor_green"]
    assert list(tg.variant[:3]) == ["h1.3"] * 3
    assert list(tg.resolution[:3]) == [20, 30, 50]
    assert {"error", "wall_time_s", "n_particles", "kernel"} <= set(t.columns)
    assert len(t) == len(errors)


def test_decay_table_checks_target_only_at_target_resolution(errors, targets):
    t = tables.decay_table(errors, targets, reference="baseline")
    assert set(t.columns) >= {"decay_rate", "decay_rate_exact", "relative_error", "meets_target"}
    checked = t[t.meets_target.notna()]
    assert set(checked.nx) == {50} and len(checked) == 3
    # baseline: 8 * 50^-1.5 = 2.26% < 5%; cubic_spline: 20 * 50^-1.2 = 18.2% > 5%
    got = dict(zip(checked.variant, checked.meets_target))
    assert got["baseline"] is True and got["cubic_spline"] is False
    np.testing.assert_allclose(t.decay_rate_exact, 16 * math.pi ** 2 / 100)


def test_decay_table_without_taylor_green(errors, targets):
    t = tables.decay_table(errors[errors.scene != "taylor_green"], targets)
    assert t.empty and "meets_target" in t.columns


def test_channel_profile_errors_table(details, targets):
    t = tables.channel_profile_errors_table(details, targets, reference="baseline")
    assert len(t) == 3 * len(details)
    assert (t.meets_target == (t.error <= 0.02)).all()
    assert t.variant.iloc[0] == "baseline"


def test_cavity_table_beside_ghia(centreline):
    t = tables.cavity_centreline_table(centreline, 0.05)
    assert len(t) == 34  # 17 Ghia points on each centreline
    np.testing.assert_allclose(t.deviation, (t.sph - t.ghia).abs())
    assert t.meets_target.all()  # 3% off at most


def test_stability_table_flags_unexpected(stability_records):
    t = tables.stability_table(stability_records)
    assert list(t.as_expected) == [True, True, False]
    assert t.loc[1, "overrides"] == "dt=0.02"


# reversibility / conservation inputs with a different number in every field, so a swapped or dropped field shows
REV = {"max_distance_dp": 3e-13, "rms_distance_dp": 1e-14, "max_velocity_error": 2e-12, "n_steps": 10, "dt": 1e-3,
       "nx": 20}
CONS = {"momentum_x_drift": 4e-16, "momentum_y_drift": 1e-17, "mechanical_energy_drift": 1e-5,
        "total_energy_drift": 2e-5, "nx": 24, "t_end": 0.5, "n_steps": 300}
TRIP = "N steps forward, velocities reversed, N steps back (dt = 0.001, nx = 20, viscosity none)"
TG = "inviscid periodic Taylor–Green, nx = 24, t_end = 0.5, 300 steps"


def test_method_checks_table():
    """Every row: which check, the quantity (with N), the value fed in and what it means (the run it came from).
    The table has no target or pass/fail column (the values are shown as measured, the prose says what they
    should be): a column added later must be checked here too."""
    t = tables.method_checks_table(REV, CONS)
    assert list(t.columns) == ["check", "quantity", "value", "meaning"]
    assert t.to_dict("records") == [
        {"check": "reversibility", "quantity": "max |x1 - x0| / dp, N = 10", "value": 3e-13, "meaning": TRIP},
        {"check": "reversibility", "quantity": "RMS |x1 - x0| / dp, N = 10", "value": 1e-14,
         "meaning": "RMS over all particles of the distance from the starting position"},
        {"check": "reversibility", "quantity": "max |v1 + v0| / U, N = 10", "value": 2e-12,
         "meaning": "velocity mismatch after the round trip (sign flipped back), relative to U = 1"},
        {"check": "conservation", "quantity": "momentum_x_drift", "value": 4e-16,
         "meaning": f"max |P_x(t) - P_x(0)| / (M U); {TG}"},
        {"check": "conservation", "quantity": "momentum_y_drift", "value": 1e-17,
         "meaning": f"max |P_y(t) - P_y(0)| / (M U); {TG}"},
        {"check": "conservation", "quantity": "mechanical_energy_drift", "value": 1e-5,
         "meaning": f"max |E(t) - E(0)| / E(0), E = kinetic + elastic; {TG}"},
        {"check": "conservation", "quantity": "total_energy_drift", "value": 2e-5,
         "meaning": f"max |E_tot(t) - E_tot(0)| / E_tot(0); {TG}"},
    ]


def test_method_checks_table_ladder_missing_keys_and_no_input():
    # a reversibility ladder: one max-distance row per round trip (in the order given), RMS and velocity of the
    # top-level (longest) trip; a conservation key that was not measured gives no row
    ladder = dict(REV, n_steps=40, rms_distance_dp=5e-14,
                  ladder=[{"n_steps": 10, "max_distance_dp": 1e-13}, {"n_steps": 40, "max_distance_dp": 4e-13}])
    cons = {k: v for k, v in CONS.items() if k != "momentum_y_drift"}
    t = tables.method_checks_table(ladder, cons)
    assert list(zip(t.check, t.quantity, t.value)) == [
        ("reversibility", "max |x1 - x0| / dp, N = 10", 1e-13),
        ("reversibility", "max |x1 - x0| / dp, N = 40", 4e-13),
        ("reversibility", "RMS |x1 - x0| / dp, N = 40", 5e-14),
        ("reversibility", "max |v1 + v0| / U, N = 40", 2e-12),
        ("conservation", "momentum_x_drift", 4e-16),
        ("conservation", "mechanical_energy_drift", 1e-5),
        ("conservation", "total_energy_drift", 2e-5),
    ]
    assert list(t.meaning[:2]) == [TRIP, TRIP]
    # only one of the two inputs, or neither: the other check has no rows, the columns stay
    assert set(tables.method_checks_table(REV, None).check) == {"reversibility"}
    assert list(tables.method_checks_table(None, CONS).value) == [4e-16, 1e-17, 1e-5, 2e-5]
    empty = tables.method_checks_table()
    assert empty.empty and list(empty.columns) == ["check", "quantity", "value", "meaning"]


def test_html_table_escapes_and_marks_rows(tmp_path):
    df = pd.DataFrame({"name": ["<b>x</b>", "y & z"], "value": [0.000012345, 123.456], "ok": [True, False]})
    frag = tables.html_table(df, status_column="ok", caption="c <1>")
    assert "<b>x</b>" not in frag and "&lt;b&gt;x&lt;/b&gt;" in frag and "y &amp; z" in frag
    assert frag.count('class="pass"') == 1 and frag.count('class="fail"') == 1
    assert "1.234e-05" in frag and "123.5" in frag and "c &lt;1&gt;" in frag
    tables.write_table(df, tmp_path / "t.csv", tmp_path / "t.html")
    back = pd.read_csv(tmp_path / "t.csv")
    assert back.value.iloc[0] == pytest.approx(0.000012345)  # CSV keeps full precision


@pytest.mark.parametrize("value,text", [(None, "–"), (float("nan"), "–"), (3, "3"), (2.0, "2"), (0.5, "0.5"),
                                        (1e-7, "1.000e-07"), (True, "yes"), (float("inf"), "∞"), ("a", "a")])
def test_format_value(value, text):
    assert tables.format_value(value) == text
