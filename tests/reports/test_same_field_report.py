"""The same-field tables, captions and at-a-glance rows (reports/same_field_*.py, captions/same_field.py, glance):
the verdicts and orders follow the data they are given."""
import math

import pandas as pd
import pytest

from reports import glance
from reports.captions import same_field as sc
from reports.same_field_tables import comparison_table, orders_table

TIMES = [0.5, 1.0, 2.0, 4.0]


def _table(err1_sphmix=-0.04, order=1.5):
    rows = []
    for option, c in (("sphmix", 1.0), ("thesis", 3.0)):
        for n in (60, 120):
            e = c * (60.0 / n) ** order * 0.05
            row = {"name": f"{option}_n{n}", "field": "thesis", "label": f"{option}, n = {n}", "option": option,
                   "method": option, "n": n, "max_dL_tilde": 0.01, "t_common": 4.0, "max_density_error": 0.01,
                   "max_energy_residual_rel": 1e-5, "step_time_ms": 10.0 * (n / 60) ** 2, "cost_cpu_s": 100.0,
                   "t_end": 4.0, "cfg_kernel": "wendland_c2", "cfg_h_over_dp": 1.95, "cfg_viscosity": "morris",
                   "cfg_shifting": 20.0, "cfg_mean_density": "fixed", "cfg_anticlump": 0.0, "cfg_wall_order": 1,
                   "spectral_modes": 96, "err_k2_t1": -0.3, "err_k2res_t1": -0.05, "noise_t1": 0.2}
            for t in TIMES:
                row[f"err_E_t{t:g}"] = -e * t
            rows.append(row)
    rows[1]["err_E_t1"] = err1_sphmix  # sphmix at n = 120
    rows.append({"name": "spectral_N64", "field": "thesis", "label": "spectral N = 64", "option": "spectral",
                 "method": "spectral", "n": 64, "err_E_t0.5": 1e-4, "err_E_t1": 2e-4, "err_E_t2": 3e-4,
                 "err_E_t4": 5e-4, "cost_cpu_s": 10.0, "spectral_modes": 96})
    return pd.DataFrame(rows)


def test_orders_recover_the_power_law():
    t = _table(err1_sphmix=-0.05 * (0.5 ** 1.5))
    orders = orders_table(t, TIMES)
    row = orders[orders["option"] == "thesis"].iloc[0]
    assert float(row["p at t = 2"]) == pytest.approx(1.5, abs=0.01)
    assert set(orders["option"]) == {"sphmix", "thesis"}  # the spectral row is not an SPH option


def test_comparison_table_lists_every_run_with_its_keys():
    out = comparison_table(_table(), TIMES)
    assert len(out) == 5
    assert "mean ρ fixed" in out.iloc[0]["keys"] and "shifting 20" in out.iloc[0]["keys"]
    assert out.iloc[1]["E/E0 error t = 1"] == "-4.0 %"


@pytest.mark.parametrize("err, verdict", [(-0.04, "met"), (0.12, "missed")])
def test_glance_row_verdict_follows_the_error(err, verdict):
    rows = glance.same_field_rows(_table(err1_sphmix=err), [], "sphmix")
    ours = next(r for r in rows if "sphmix" in r["quantity"])
    assert ours["verdict"] == verdict and "n = 120" in ours["quantity"]
    assert ours["ours"] == f"{100 * err:+.1f} %"
    assert next(r for r in rows if "thesis" in r["quantity"])["verdict"] == "compare"


@pytest.mark.parametrize("err, word", [(-0.04, "met (-4.0 %)"), (-0.2, "not met (-20.0 %)")])
def test_energy_caption_states_the_target_from_the_data(err, word):
    text = sc.energy_caption(_table(err1_sphmix=err), TIMES, "sphmix")
    assert f"within 10 % of the spectral curve at t = 1 with n = 120: {word}" in text
    assert "excess numerical dissipation" in text  # the thesis' conclusion beside ours


def test_errors_caption_names_the_closest_option():
    t = _table()
    t.loc[t["name"] == "thesis_n60", "err_E_t1"] = -0.001
    text = sc.errors_caption(t, orders_table(t, TIMES), TIMES, "sphmix")
    assert "closest to the spectral curve at t = 1 is 'thesis'" in text
    assert not math.isnan(float(orders_table(t, TIMES).iloc[0]["p at t = 4"]))
