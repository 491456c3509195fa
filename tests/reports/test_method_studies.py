"""The issue-8 studies in the report: the thesis and sphmix presets side by side, the Taylor-Green error budget, the
anti-clumping comparison, the energy ledger and the chapter 5 comparison of both presets. Captions must follow the
data (a verdict flips when the numbers do) and say what the thesis or the reference found."""
import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from reports import captions, tables, validation_figures
from reports.style import save_figure

from report_helpers import synthetic_anticlump, synthetic_budget, synthetic_ledger

REPO = Path(__file__).resolve().parents[2]


def test_presets_table_puts_the_two_methods_side_by_side(errors):
    t = tables.validation_presets_table(errors, "baseline")
    # reference (sphmix) first, then the variant run with method thesis, then the rest
    assert list(t.columns) == ["scene", "resolution", "baseline (sphmix preset)", "cubic_spline (thesis preset)",
                               "h1.3 (sphmix preset)"]
    assert len(t) == 4 * 3  # 4 scenes x 3 resolutions
    row = t[(t.scene == "couette") & (t.resolution == 20)].iloc[0]
    want = errors[(errors.scene == "couette") & (errors.variant == "cubic_spline") & (errors.resolution == 20)]
    assert row["cubic_spline (thesis preset)"] == pytest.approx(float(want.error.iloc[0]))
    # a variant not run at a resolution is missing, not zero
    t2 = tables.validation_presets_table(errors[~((errors.variant == "h1.3") & (errors.resolution == 50))], "baseline")
    assert t2[(t2.resolution == 50)]["h1.3 (sphmix preset)"].isna().all()
    cap = captions.validation_presets(t, errors, "baseline")
    assert "cubic_spline = thesis preset" in cap and "zeroth-order walls" in cap and "Ghia" in cap
    assert "Couette flow (start-up) at ny = 40" in cap


def test_budget_caption_follows_the_numbers():
    t = tables.tg_budget_table(synthetic_budget())
    assert {"total_error_pct", "operator_error_pct", "linear_part_pct", "lattice_floor_pct", "w_part_pct",
            "remainder_pct"} <= set(t.columns)
    sig = t[t.variant == "signal"].set_index("nx")
    assert sig.loc[40, "w_part_pct"] == pytest.approx(100 * 0.8 / 40)
    cap = captions.tg_budget(t)
    assert "16π²ν" in cap and "continuum integral" in cap  # the reference and the thesis' mapping
    assert cap.count("so the |w| part falls as 1/nx") == 2  # signal and thesis; baseline (Morris) has none
    bent = synthetic_budget()
    bent.loc[(bent.variant == "signal") & (bent.nx == 80), "w_part"] = 0.05
    assert "not a clean 1/nx" in captions.tg_budget(tables.tg_budget_table(bent))


def test_anticlump_verdict_comes_from_the_data(tmp_path):
    summary, maps = synthetic_anticlump()
    assert captions.anticlump_verdicts(summary) == {"thesis": "leaves unchanged", "monaghan": "prevents"}
    cap = captions.anticlump(summary)
    assert "monaghan prevents clumping" in cap and "thesis leaves clumping unchanged" in cap
    assert "q < 0.25" in cap and "Monaghan (2000)" in cap  # what the thesis and the reference say
    worse = summary.copy()
    worse.loc[worse.case == "monaghan", "close_fraction"] = 0.2
    worse.loc[worse.case == "thesis", "close_fraction"] = 0.6
    assert captions.anticlump_verdicts(worse) == {"thesis": "worsens", "monaghan": "reduces"}
    cap = captions.anticlump(worse)
    assert "no form prevents clumping here" in cap and "thesis increases clumping" in cap
    assert "no form prevents it" in captions.anticlump_table(worse)
    path = tmp_path / "ac.png"
    save_figure(validation_figures.anticlump_particles(maps, summary), path)
    assert path.stat().st_size > 5000


def test_ledger_table_flags_runs_above_the_tolerance():
    t = tables.energy_ledger_table(synthetic_ledger(), 1e-3)
    assert list(t.within_tolerance) == [True, True, True, False]  # validation, validation, anticlump, decaying
    cap = captions.energy_ledger(t, 1e-3)
    assert "3 of 4 runs stay below 0.001" in cap and "ABOVE the tolerance: decaying decaying_box" in cap
    assert "Sec. 2.9" in cap
    ok = tables.energy_ledger_table(synthetic_ledger(), 1e-2)
    assert ok.within_tolerance.all() and "ABOVE" not in captions.energy_ledger(ok, 1e-2)


def test_ledger_table_flags_non_physical_work_above_the_bound():
    led = synthetic_ledger()
    led["study"] = ["validation", "validation", "same_field", "same_field"]
    led["variant"] = ["baseline", "thesis", "sphmix_n60", "quiet_sphmix_n60"]
    led["non_physical_rel"] = [0.0, 0.002, 0.05, 0.004]
    t = tables.energy_ledger_table(led, 1e-2, non_physical_bound=0.01)
    assert dict(zip(t.variant, t.non_physical_ok)) == {"baseline": True, "thesis": True, "sphmix_n60": False,
                                                        "quiet_sphmix_n60": True}
    cap = captions.energy_ledger(t, 1e-2, 0.01)
    assert "3 of 4 sphmix runs stay at or below 1%" in cap and "ABOVE it: same_field sphmix_n60 40 (5%)" in cap
    assert "sphmix_n60: 5% from the thesis field, 0.4% from the quiet one" in cap
    thesis = led.copy()
    thesis.loc[:, "method"] = "thesis"  # the thesis' density smoothing study is not bounded
    t = tables.energy_ledger_table(pd.concat([led, thesis.iloc[[2]]], ignore_index=True), 1e-2, 0.01)
    assert (t.non_physical_ok == "not bounded (thesis method)").sum() == 1
    assert "3 of 4 sphmix runs" in captions.energy_ledger(t, 1e-2, 0.01)
    old = tables.energy_ledger_table(synthetic_ledger(), 1e-2)
    assert "Non-physical" not in captions.energy_ledger(old, 1e-2)  # a ledger without the column says nothing


def test_decay_falls_with_resolution_is_said(errors, targets):
    tg = dict(targets, taylor_green_nx=30)
    assert "Its error falls with nx from 20 to 50" in captions.target_sentence(errors, "taylor_green", tg, "baseline")
    bumped = errors.copy()
    bumped.loc[(bumped.scene == "taylor_green") & (bumped.variant == "baseline") & (bumped.resolution == 50),
               "error"] = 1.0
    assert "does NOT fall monotonically" in captions.target_sentence(bumped, "taylor_green", tg, "baseline")


def _ensemble(method, n_runs, strong):
    from analysis.decaying import ensemble_summary, runs_table, series_summary

    runs = []
    for i in range(n_runs):
        t = np.linspace(0, 30, 301)
        L = (0.8 if i < strong else 0.1) * np.tanh(t / 10)
        runs.append(series_summary(t, np.exp(-t / 5), L, L, np.array([0.0, 1.0, 2.0]), np.ones(3), seed=i, n=40,
                                   h_over_dp=1.95, h=0.0975, re=1500.0, n_steps=10, wall_time_s=1.0, failure="",
                                   cfg_method=method, cfg_wall_order=0 if method == "thesis" else 1,
                                   cfg_kernel="cubic_spline", cfg_anticlump=0.01 if method == "thesis" else 0.0,
                                   cfg_anticlump_n=4, cfg_anticlump_form="thesis", cfg_viscosity="monaghan_signal",
                                   cfg_viscosity_calibration="continuum" if method == "thesis" else "lattice",
                                   cfg_signal_velocity="thesis"))
    return ensemble_summary(runs), runs_table(runs)


def test_decaying_comparison_has_a_column_per_preset():
    ens_t, runs_t = _ensemble("thesis", 4, 3)
    ens_s, runs_s = _ensemble("sphmix", 2, 0)
    assert ens_t.attrs["cfg_wall_order"] == 0 and ens_t.attrs["seeds"] == "0,1,2,3"
    comp = tables.decaying_comparison_table(ens_t, runs_t, others=[(ens_s, runs_s)]).set_index("quantity")
    assert list(comp.columns) == ["thesis_sph", "clercx_1999", "ours_thesis", "ours_sphmix", "note"]
    strong = [q for q in comp.index if q.startswith("strong spin-up")][0]
    assert comp.loc[strong, "ours_thesis"] == "3 of 4" and comp.loc[strong, "ours_sphmix"] == "0 of 2"
    cap = captions.decaying_comparison(ens_t, [ens_s])
    assert "Column ours_thesis: the thesis preset, 4 seeds (0,1,2,3): zeroth-order walls" in cap
    assert "Column ours_sphmix: the sphmix preset, 2 seeds (0,1): first-order walls" in cap
    assert "anti-clumping ε = 0.01, n = 4 ((2.10.2) as printed)" in cap and "no anti-clumping" in cap
    assert "lattice calibration of ν" in cap and "thesis 3 of 4, sphmix 0 of 2" in cap
    per_run = tables.decaying_runs_table(pd.concat([runs_t, runs_s], ignore_index=True))
    assert list(per_run.method) == ["thesis"] * 4 + ["sphmix"] * 2


def test_method_text_preset_table_matches_the_solver():
    """The key -> thesis -> sphmix table of reports/templates/method.html says what solver.scenes.params.preset
    sets (for the cubic spline, which turns anti-clumping on in the thesis preset)."""
    from solver.scenes.params import preset

    text = (REPO / "reports" / "templates" / "method.html").read_text()
    body = text[text.index('<table class="data presets">'):]
    body = body[:body.index("</table>")]
    rows = dict((k, (a, b)) for k, a, b in re.findall(
        r"<tr><td><code>(\w+)</code></td><td>(.*?)</td><td>(.*?)</td></tr>", body))
    thesis, ours = preset("thesis", "cubic_spline"), preset("sphmix", "cubic_spline")
    assert set(rows) == set(thesis) | set(ours)
    shown = (lambda v: f"{v:g}" if isinstance(v, float) else str(v))  # noqa: E731
    for key, (t_text, s_text) in rows.items():
        assert t_text.startswith(shown(thesis[key])), (key, t_text)
        if key in ours:
            assert s_text.startswith(shown(ours[key])), (key, s_text)
        else:
            assert "scene default" in s_text, (key, s_text)
    assert "wall-penetration" not in text.replace("no separate wall-penetration guard", "")
    assert "1.2h" in text and "5 &times; 5" in text and "2.4h" in text
