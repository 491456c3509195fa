"""Captions are computed from the data: they quote our numbers, name the reference, and say plainly when a
target is missed."""
import numpy as np

from reports import captions


def test_resolution_caption_quotes_fitted_orders(errors, orders, targets):
    text = captions.error_vs_resolution(errors, orders, "taylor_green", targets, "baseline")
    assert "baseline: p = 1.50" in text and "cubic_spline: p = 1.20" in text
    assert "16π²ν" in text  # the reference
    assert "meets the 5% target" in text  # 8 * 50^-1.5 = 2.26%
    assert "2.26%" in text


def test_caption_changes_with_the_data(errors, orders, targets):
    worse = errors.copy()
    worse.loc[worse.scene == "taylor_green", "error"] *= 10
    text = captions.target_sentence(worse, "taylor_green", targets, "baseline")
    assert "FAILS the 5% target" in text and "22.6%" in text


def test_target_not_run_is_said(errors, targets):
    coarse = errors[errors.resolution < 50]
    text = captions.target_sentence(coarse, "taylor_green", targets, "baseline")
    assert "did not run" in text and "nx = 30" in text


def test_cavity_caption_fails_plainly(errors, targets):
    text = captions.target_sentence(errors, "lid_driven_cavity", targets, "baseline")
    assert "FAILS" in text and "Ghia" in text


def test_runtime_caption_lists_finest_runs(errors, targets):
    text = captions.error_vs_runtime(errors, "couette", targets, "baseline")
    assert "baseline 6.4 s" in text  # 1e-4 * 40^3
    assert "ny = 40" in text


def test_profile_caption(profiles, targets):
    text = captions.channel_profiles(profiles, targets)
    assert "t = 0.0225 s: 0.4%" in text and "Largest 1.3%" in text and "meets the 2% target" in text
    assert "Morris" in text


def test_cavity_figure_caption(centreline, targets):
    meta = {"re": 100, "time": 20.0, "variant": "baseline", "resolution": 50}
    text = captions.cavity_centreline(centreline, targets, meta)
    assert "Re = 100" in text and "nx = 50" in text and "meets the 5% target" in text


def test_reversibility_and_conservation_sentences():
    ok = captions.reversibility_sentence({"max_distance_dp": 1e-13, "rms_distance_dp": 1e-14, "n_steps": 5,
                                          "nx": 20, "dt": 0.001})
    assert "to round-off" in ok
    bad = captions.reversibility_sentence({"max_distance_dp": 0.5, "rms_distance_dp": 0.1, "n_steps": 5,
                                           "nx": 20, "dt": 0.001})
    assert "NOT return" in bad
    chaotic = captions.reversibility_sentence({
        "nx": 30, "dt": 0.001, "n_steps": 500, "max_distance_dp": 6e-5, "rms_distance_dp": 4e-6,
        "ladder": [{"n_steps": 31, "max_distance_dp": 3e-14}, {"n_steps": 125, "max_distance_dp": 2e-10},
                   {"n_steps": 500, "max_distance_dp": 6e-5}]})
    assert "reversible to round-off" in chaotic and "chaotic" in chaotic and "31 steps: 3.000e-14 dp" in chaotic
    cons = captions.conservation_sentence({"momentum_x_drift": 1e-3, "momentum_y_drift": 0.0,
                                           "mechanical_energy_drift": 0.01, "total_energy_drift": 0.02,
                                           "nx": 20, "t_end": 1, "n_steps": 10})
    assert "not conserved to round-off" in cons and "1%" in cons


def test_stability_caption_names_surprises(stability_records):
    from reports.tables import stability_table

    text = captions.stability_table(stability_table(stability_records))
    assert "NOT as expected: re_0.01 (expected refused, got ran)" in text
    assert "2 ran" in text and "1 stopped" in text


def test_pct():
    assert captions.pct(0.0123) == "1.23%" and captions.pct(np.nan) == "n/a"


def test_diverging_variant_is_named(errors, orders, targets):
    o = orders.copy()
    o.loc[(o.scene == "couette") & (o.variant == "h1.3"), "order"] = -2.0
    text = captions.error_vs_resolution(errors, o, "couette", targets, "baseline")
    assert "The error of h1.3 GROWS with resolution" in text
