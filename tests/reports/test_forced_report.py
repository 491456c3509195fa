"""The chapter-6 section: Table 6.1 rows with the thesis beside ours, every figure builder on real (tiny) run
summaries, the captions' verdicts computed from the data, and the section in the report."""
import math

import numpy as np
import pytest

import solver
from analysis.forced_summary import run_summary
from analysis.io import load_nc
from reports import forced_figures as ff
from reports import forced_spectra_figures as fsp
from reports import forced_sweep_figures as fsw
from reports import report
from reports.captions import forced as fc
from reports.forced_tables import forced_table
from reports.style import save_figure
from solver.runner import Runner


@pytest.fixture(scope="module")
def summaries(tmp_path_factory):
    d = tmp_path_factory.mktemp("forced")
    out = []
    for name, extra in (("main", {"snapshot_accelerations": True, "tracks_every": 2, "tracks_start": 0.1}),
                        ("flat", {"boundary": "periodic"}),
                        ("hdp4", {"h_over_dp": 4.0, "wall_layers": 8}),
                        ("cubic", {"kernel": "cubic_spline", "anticlump": 0.01})):
        cfg = {"n": 16, "t_end": 0.4, "snapshot_times": [0.2], "diag_every": 2, **extra}
        path = d / f"{name}.nc"
        Runner(solver.build("forced_box", cfg), path, quiet=True).run()
        s = run_summary(load_nc(path), window=(0.1, 0.4), cascade_window=(0.1, 0.4), spectrum_times=[0.2, 0.4],
                        spectrum_average=0.2, structure_time=0.4, figure_times=[0.2, 0.4], pressure_time=0.2,
                        exit_pairs=600)
        spath = d / f"{name}_summary.nc"
        s.to_netcdf(spath)
        out.append((name, load_nc(spath), str(path), str(spath)))
    return out


def test_table_puts_the_thesis_row_of_the_same_boundary_beside_ours(summaries):
    df = forced_table([(n, "main" if n == "main" else "sweep", s, p) for n, s, p, _ in summaries])
    assert list(df["run"]) == ["main", "flat", "hdp4", "cubic"]
    assert df.loc[0, "thesis nu_eff/nu"] == "1.6 ± 0.042" and df.loc[1, "thesis nu_eff/nu"] == "1.5 ± 0.194"
    assert df.loc[3, "thesis nu_eff/nu"] == "3.4 ± 0.105" and df.loc[3, "thesis row"] == "Cubic Spline"
    assert df.loc[3, "thesis <omega^2>"] == "169.6 ± 15.6"
    s = summaries[0][1]
    assert df.loc[0, "power bound <|F|^2> tau"] == pytest.approx(s.attrs["forcing_power_bound"])
    assert df.loc[0, "nu_eff/nu"].startswith(f"{s.attrs['nu_eff_over_nu']:.4g}")
    assert df.loc[0, "path"].endswith("main.nc")


def test_every_figure_builds(summaries, tmp_path):
    runs = [(n, s) for n, s, _, _ in summaries]
    for name, fig in (("power", ff.forced_power(runs)), ("energy", ff.forced_energy(runs)),
                      ("L", ff.forced_angular_momentum(runs)), ("w", ff.forced_vorticity(runs[0][1])),
                      ("spectra", fsp.forced_spectra(runs[0][1])), ("s2", ff.forced_structure(runs[0][1])),
                      ("sweep", fsw.forced_sweep("h_over_dp", [runs[0], runs[2]])),
                      ("smoothing", fsw.forced_smoothing(runs)), ("pressure", fsp.forced_pressure(runs[0][1])),
                      ("viscous", fsp.forced_viscous_power(runs[0][1])), ("exit", ff.forced_exit_time(runs[0][1])),
                      ("no_tracks", ff.forced_exit_time(runs[1][1])),
                      ("forcing", ff.forced_forcing_field(runs[0][1])),
                      ("periodic_energy", ff.forced_periodic_energy(runs)),
                      ("kernel", fsw.forced_sweep("kernel", [runs[0], runs[3]])),
                      ("variable_h", fsw.forced_sweep("smoothing_length", [runs[0], runs[2]]))):
        assert save_figure(fig, tmp_path / f"{name}.png").stat().st_size > 2000


def test_power_caption_states_the_reading_its_bound_and_the_ratio_to_the_thesis(summaries):
    """The default forcing is the width reading (4 times the printed bound); a literal run says it is literal."""
    main = summaries[0][1].copy()
    bound, mean = main.attrs["forcing_power_bound"], main.attrs["mean_forcing_power"]
    text = fc.forcing_power_bound_text(main)
    assert "forcing_length: width" in text and f"{bound:.3g}" in text and f"{bound / 4:.3g}" in text
    assert f"{mean / 0.1849:.2f} times the thesis' power" in text
    main.attrs.update(forcing_amplitude_length=1.0, forcing_power_bound=bound / 4)
    literal = fc.forcing_power_bound_text(main)
    assert "forcing_length: half_width" in literal and f"{0.1849 / (bound / 4):.1f} times less" in literal


def test_smoothing_caption_names_the_runs_at_the_printed_forcing(summaries):
    runs = [(n, s.copy()) for n, s, _, _ in summaries]
    assert "Deviation" not in fc.forced_smoothing(runs)
    runs[1][1].attrs["forcing_amplitude_length"] = 1.0
    text = fc.forced_smoothing(runs)
    assert f"Deviation: {runs[1][0]} take the forcing as printed" in text
    assert f"max E = {float(runs[1][1]['kinetic_energy'].max()):.3g}" in text


def test_spectrum_caption_says_which_reading_the_thesis_plotted(summaries):
    main = summaries[0][1].copy()
    main.attrs.update(first_spectrum_peak_E=1.0, first_spectrum_peak_literal=2.0)
    assert "matches the literal transform" in fc.forced_spectra(main)
    main.attrs.update(first_spectrum_peak_literal=1.0)
    assert "matches neither reading clearly" in fc.forced_spectra(main)


def test_sweep_caption_compares_at_the_common_end_time(summaries):
    runs = [(n, s) for n, s, _, _ in summaries]
    text = fc.forced_sweep("h_over_dp", [runs[0], runs[2]])
    e = float(np.interp(0.4, runs[2][1]["time"].values, runs[2][1]["kinetic_energy"].values))
    assert "compared at t = 0.4" in text and f"hdp4: E(0.4) = {e:.3g}" in text and "175" in text
    res = fc.forced_sweep("resolution", [runs[0], runs[2]])
    assert "k⁻³" in res and "6.5" in res


def test_section_is_in_the_report(summaries, tmp_path):
    names = [n for n, *_ in summaries]
    index = tmp_path / "report" / "index.html"
    report.build_report(index, title="t", profile="test", targets={"energy_residual_rel": 1e-3}, reference="baseline",
                        scenes=[], figures={}, report_figures={}, tables_={}, report_tables={}, config={},
                        repo=str(tmp_path), forced={"names": names, "summaries": [s for *_, s in summaries],
                                                    "sweeps": {"h_over_dp": [("main", "1.95"), ("hdp4", "4")]}})
    page = index.read_text()
    assert 'id="forced"' in page and "Forced turbulence (Chapter 6)" in page
    assert "per unit mass (a fluid at rest" in page and "16² fluid particles instead of 300²" in page
    assert math.isfinite(summaries[0][1].attrs["nu_eff_over_nu"])


def test_pressure_and_viscous_captions_carry_our_numbers(summaries):
    main = summaries[0][1]
    p = fc.forced_pressure(main)
    assert f"{main.attrs['pressure_jump_p95']:.3g}" in p and "over 1000" in p
    v = fc.forced_viscous_power(main)
    assert f"and {fc._f(main.attrs['viscous_slope_noise'], '.2f')} above" in v and "k^1" in v
    assert "went to viscosity" in fc.forced_smoothing([(n, s) for n, s, _, _ in summaries])


def test_exit_time_caption(summaries):
    main, flat = summaries[0][1], summaries[1][1]
    text = fc.forced_exit_time(main)
    assert f"{main.attrs['exit_pairs_total']:,} pairs" in text and "ln p / λ" in text and "0.83" in text
    assert main.attrs["exit_pairs_total"] > 100  # 12² particles start in the central region at 16²
    assert "no tracks" in fc.forced_exit_time(flat)


def test_forcing_field_and_longitudinal_structure_in_the_summary(summaries):
    """The forcing field of Fig. 6.2 is the run's own half-step forcing: its mean square is of the order of the
    stationary <|F|^2> (amplitudes fluctuate about A^2); S2_L is below S2 at every separation (a projection)."""
    s = summaries[0][1]
    ms, ref = float(s.attrs["forcing_field_mean_square"]), float(s.attrs["forcing_mean_square"])
    assert 0.05 * ref < ms < 20 * ref
    s2, s2l = np.asarray(s["S2"].values), np.asarray(s["S2_longitudinal"].values)
    ok = np.isfinite(s2) & np.isfinite(s2l) & (s2 > 0)
    assert np.count_nonzero(ok) > 5 and np.all(s2l[ok] <= s2[ok] * 1.3)
    assert "⟨|F|²⟩" in fc.forced_forcing_field(s) and "longitudinal" in fc.forced_structure(s)
    assert "before the kink" in fc.forced_periodic_energy([(n, x) for n, x, _, _ in summaries])


def test_spinning_figures_and_captions(tmp_path):
    """Fig. 6.30 and the Section 6.6 measures from a tiny oscillating-box run: both figures build, the caption
    sets Wells' and the thesis' numbers beside ours and names the thesis' F and (6.6.4) inconsistencies."""
    from analysis.spinning import spinning_summary
    from reports import spinning_figures as sf

    cfg = {"n": 16, "t_end": 1.0, "snapshot_times": [0.25, 0.5, 0.75]}
    Runner(solver.build("spinning_box", cfg), tmp_path / "spin.nc", quiet=True).run()
    s = spinning_summary(load_nc(tmp_path / "spin.nc"), window=(0.0, 0.2), figure_times=[0.05, 0.1, 0.15])
    s.to_netcdf(tmp_path / "spin_summary.nc")
    runs = [("spin", load_nc(tmp_path / "spin_summary.nc"))]
    assert save_figure(sf.spinning_vorticity(runs[0][1]), tmp_path / "w.png").stat().st_size > 2000
    assert save_figure(sf.spinning_measures(runs), tmp_path / "m.png").stat().st_size > 2000
    text = fc.spinning(runs, "measures")
    assert "ω_max = 25" in text and "0.10 < r < 0.15" in text and "1.25" in text and "factor A" in text
    assert f"{float(s.attrs['boundary_layer']):.3g}" in text
    assert fc.spinning([], "measures") == ""


def test_uncertainty_verdict_reproduces_only_within_two_standard_errors():
    from reports.forced_tables import uncertainty_verdict
    assert uncertainty_verdict(1.05, 0.03, 1.0).startswith("reproduced")
    assert uncertainty_verdict(1.1, 0.03, 1.0) == "not reproduced: ours 1.10 × the thesis', 3.3 s.e. apart"
    assert "no s.e." in uncertainty_verdict(1.1, float("nan"), 1.0)


def test_main_row_carries_the_ladder_at_its_largest_n_and_its_extrapolation(summaries):
    """Three rungs with the main run's window (copies of main at other n, nu_eff = 2e-3 + 0.3/n): the main row shows
    the largest rung and the a + b/n value at 300²; a rung of another window is left out."""
    from reports.forced_tables import thesis_own_nu_eff
    main = summaries[0][1]
    rows = [("main", "main", main, "m.nc")]
    for n in (32, 48, 64):
        s = main.copy()
        s.attrs.update(n_side=n, nu_eff_corrected=2e-3 + 0.3 / n, nu_eff_corrected_se=1e-5)
        rows.append((f"res{n}", "sweep", s, f"r{n}.nc"))
    other = main.copy()
    other.attrs.update(n_side=200, window_t0=float(main.attrs["window_t0"]) + 5)
    rows.append(("res200", "sweep", other, "r200.nc"))
    blind = main.copy()  # an estimator that keeps too little of the forcing-scale enstrophy: left out
    blind.attrs.update(n_side=24, nu_eff_corrected=1.0, nu_eff_corrected_se=1e-5, omega2_transfer=0.1)
    rows.append(("res24", "sweep", blind, "r24.nc"))
    for r in rows[1:4]:
        r[2].attrs["omega2_transfer"] = 0.5
    names = ("res24", "res32", "res48", "res64", "res200")  # the main run is not in this ladder
    df = forced_table(rows, ladder=names)
    nu = float(main.attrs["nu"])
    assert df.loc[0, "ladder: largest n, nu_eff/nu corrected ± s.e."].startswith(f"{(2e-3 + 0.3 / 64) / nu:.4g}")
    assert "(64², 3 rungs" in df.loc[0, "ladder: largest n, nu_eff/nu corrected ± s.e."]
    assert df.loc[0, "ladder: a + b/n at 300², nu_eff/nu corrected"].startswith(f"{(2e-3 + 0.001) / nu:.4g}")
    assert df.loc[0, "ladder verdict (vs the thesis' columns)"].startswith(
        "reproduced" if abs(3e-3 - thesis_own_nu_eff("walls")) < 2e-5 else "not reproduced")
    assert "resolution " in df.loc[0, "nu_eff over the thesis' columns: the causes, measured"]
    short = forced_table(rows[:2], ladder=names)
    assert "needs 3 rungs" in short.loc[0, "ladder: a + b/n at 300², nu_eff/nu corrected"]
    # a kernel row off the ladder at 48^2 moves along the ladder's line: x (f(300) / f(48))
    cubic = main.copy()
    cubic.attrs.update(n_side=48, kernel="cubic_spline", nu_eff_corrected=4e-3, nu_eff_corrected_se=0.0,
                       omega2_transfer=0.5)
    df2 = forced_table(rows + [("cubic", "sweep", cubic, "c.nc")], ladder=names)
    ratio = 3e-3 / (2e-3 + 0.3 / 48)
    cell = df2.iloc[-1]["ladder: a + b/n at 300², nu_eff/nu corrected"]
    assert cell.startswith(f"{4e-3 * ratio / nu:.4g}") and f"f(300)/f(48) = {ratio:.3f}" in cell
    cubic.attrs["omega2_transfer"] = 0.2  # the correction cannot hold: no value
    df3 = forced_table(rows + [("cubic", "sweep", cubic, "c.nc")], ladder=names)
    assert df3.iloc[-1]["ladder: a + b/n at 300², nu_eff/nu corrected"].startswith("– (T = 0.20")


def test_cause_split_factors_multiply_to_the_whole_gap():
    """The main row's gap to the thesis' nu_eff is the product of the estimator's 1/T, the resolution ratio to the
    ladder's top rung and the remainder there; each factor carries its standard error."""
    import re
    from reports.forced_tables import cause_split
    a = {"nu_eff_mean": 4e-3, "nu_eff_se": 4e-5, "omega2_transfer": 0.5, "omega2_transfer_std": 0.01,
         "nu_eff_corrected": 2e-3, "nu_eff_corrected_se": 2e-5, "n_side": 96}
    text = cause_split(a, (192, 1.6e-3, 1.6e-5, "res192"), 1e-3, at300=(1.2e-3, 1e-4))
    total, est, res, rem, far = (float(x) for x in re.findall(r"×([0-9.]+)", text))
    assert (total, est, res, rem, far) == (4.0, 2.0, 1.25, 1.6, 1.2)
    assert abs(est * res * rem - total) < 1e-9
    assert "resolution 96²→192² ×1.25 ± 0.018" in text and "± 0.04 = estimator ×2 ± 0.04" in text
    assert cause_split(dict(a, omega2_transfer=float("nan")), (192, 1.6e-3, 1.6e-5, "r"), 1e-3) == "–"


def test_spectrum_caption_sets_both_estimators_slopes_beside_the_thesis(summaries):
    main = summaries[0][1]
    a = main.attrs
    text = fc.forced_spectra(main)
    assert f"{fc._f(a['slope_literal_thesis_range'], '.2f')} in (b), the thesis' estimator (thesis -3.4)" in text
    assert f"{fc._f(a['slope_E_thesis_range'], '.2f')} in E(k)" in text and "about -5.8 in E(k)" in text
    assert f"{fc._f(a['slope_pressure_noise'], '.2f')} above" in fc.forced_pressure(main)
    assert f"{fc._f(a['slope_E_noise'], '.2f')} in E(k)." in text


def test_variable_h_caption_sets_the_density_rise_beside_the_kernel_sums(summaries):
    s = summaries[0][1]
    text = fc.density_drift_text(s)
    rho = s["mean_density"].values
    assert f"({100 * (rho[-1] / rho[0] - 1):+.2f} %" in text
    assert f"{100 * float(s.attrs['kernel_sum_rise']):+.2f} %" in text
    k = s["density_check_kernel_sum"].values
    assert float(s.attrs["kernel_sum_rise"]) == pytest.approx(k[-1] / k[0] - 1)


def _titles(fig):
    return [a.get_title() or a.get_title(loc="left") for a in fig.axes]


def test_vorticity_figures_carry_a_speed_row_with_its_colour_bar(summaries):
    """Figs. 6.4 / 6.27 (g)-(i): a |v| panel per field time (up to three) below the ω panels, for the walled and
    the periodic run, with a labelled colour bar; the caption gives the RMS speed of the stored field."""
    for s in (summaries[0][1], summaries[1][1]):
        n = s.sizes["field"]
        titles = _titles(ff.forced_vorticity(s))
        assert sum(t.startswith("(") and "ω" in t for t in titles) == n
        assert [t for t in titles if "|v|" in t] == [f"({'abcd'[n + i]}) |v|, t = {ft:.3g}"
                                                     for i, ft in enumerate(s["field_time"].values[-3:])]
    fig = ff.forced_vorticity(summaries[0][1])
    assert any("speed |v|" in a.get_ylabel() for a in fig.axes) and any("ω" in a.get_ylabel() for a in fig.axes)
    bare = ff.forced_vorticity(summaries[0][1].drop_vars("field_speed"))
    assert not any("|v|" in t for t in _titles(bare))
    sp = np.asarray(summaries[0][1]["field_speed"].values[-1], float)
    assert f"{math.sqrt(np.nanmean(sp ** 2)):.3g} (largest {np.nanmax(sp):.3g})" in fc.forced_vorticity(summaries[0][1])
    assert "|v|" in fc.forced_periodic([(n, s) for n, s, _, _ in summaries], "vorticity")


def test_energy_figure_has_the_early_panel_and_its_caption_numbers(summaries):
    """Fig. 6.5(a): the four energies up to t_early only; the caption's E at min(3, t_end) is the series'."""
    runs = [(n, s) for n, s, _, _ in summaries]
    fig = ff.forced_energy(runs, t_early=0.2)
    assert len(fig.axes) == 3 and _titles(fig)[0].startswith("(a) early times, 0 < t < 0.2")
    lines = fig.axes[0].get_lines()
    assert len(lines) == 4 * len(runs) and all(np.max(ln.get_xdata()) <= 0.2 + 1e-9 for ln in lines)
    assert max(np.max(ln.get_xdata()) for ln in fig.axes[1].get_lines()) == pytest.approx(0.4)
    main = summaries[0][1]
    text = fc.forced_energy(runs)
    assert f"main at t = 0.4: E = {fc._f(main['kinetic_energy'].values[-1])}" in text
    assert "(the run ends before t = 3)" in text and "most of the forcing power" in text


def test_pressure_acceleration_is_the_run_files_a_minus_viscous_minus_forcing(summaries):
    """Fig. 6.9(c): pressure_ax, pressure_ay of the summary are a - a_v - a_F of the fluid at the pressure
    snapshot of the run file; a run without accelerations stores none."""
    _, s, path, _ = summaries[0]
    ds = load_nc(path)
    i = int(np.argmin(np.abs(ds["snapshot_time"].values - s.attrs["pressure_time"])))
    fluid = np.asarray(ds["kind"].values) == 0
    for c in "xy":
        a, av, af = (np.asarray(ds[f"{k}{c}"].values[i], float)[fluid] for k in ("a", "av", "af"))
        np.testing.assert_allclose(s[f"pressure_a{c}"].values, a - av - af, rtol=1e-12, atol=1e-12)
        assert not np.allclose(s[f"pressure_a{c}"].values, a)  # the forcing was taken off
    assert "pressure_ax" not in summaries[1][1]


def test_pressure_figure_has_the_close_up_and_the_arrow_plot(summaries, tmp_path):
    """Fig. 6.9(b, c): the dashed square on (a) is the close-up's region, (c) is a quiver of the stored pressure
    acceleration over it with the caption's RMS; a run without accelerations still plots and says so."""
    from matplotlib.patches import Rectangle
    from matplotlib.quiver import Quiver

    main = summaries[0][1]
    fig = fsp.forced_pressure(main)
    titles = _titles(fig)
    assert any(t.startswith("(b) close-up") for t in titles) and any(t.startswith("(c) pressure acc") for t in titles)
    assert any(t.startswith("(d) pressure spectrum") for t in titles)
    r = fsp.pressure_region(main)
    sq = [p for p in fig.axes[0].patches if isinstance(p, Rectangle) and p.get_linestyle() == "--"]
    assert len(sq) == 1 and sq[0].get_x() == pytest.approx(r["xc"] - r["half"])
    assert fig.axes[0].get_xlim() == (-1, 1) and abs(r["xc"]) + r["half"] <= 1 and abs(r["yc"]) + r["half"] <= 1
    c = next(a for a in fig.axes if a.get_title(loc="left").startswith("(c)"))
    assert any(isinstance(q, Quiver) for q in c.collections)
    ax, ay = (np.asarray(main[k].values, float) for k in ("pressure_ax", "pressure_ay"))
    text = fc.forced_pressure(main)
    assert f"RMS |∇P/ρ| = {math.sqrt(np.mean(ax ** 2 + ay ** 2)):.3g} over the fluid" in text
    assert f"RMS |F| = {math.sqrt(main.attrs['forcing_field_mean_square']):.3g}" in text
    assert f"{r['spacings']:.3g} Δp wide" in text
    flat = summaries[1][1]
    fig = fsp.forced_pressure(flat)
    c = next(a for a in fig.axes if a.get_title(loc="left").startswith("(c)"))
    assert "no accelerations" in c.texts[0].get_text() and not any(isinstance(q, Quiver) for q in c.collections)
    assert save_figure(fig, tmp_path / "p.png").stat().st_size > 2000
    assert "so (c) is empty" in fc.forced_pressure(flat)


def test_smoothing_overlay_pairs_the_runs_that_differ_only_by_smoothing(summaries):
    """Fig. 6.25: a copy of the main run with reinit_every set (and other recording keys) pairs with it, one that
    also changes nu does not; the caption's largest |dE| / max E is the data's."""
    import yaml

    runs = [(n, s) for n, s, _, _ in summaries]
    main = summaries[0][1]
    cfg = yaml.safe_load(main.attrs["config"])
    smooth = main.copy()
    smooth.attrs["config"] = yaml.safe_dump({**cfg, "reinit_every": 5, "snapshot_accelerations": False,
                                             "tracks_every": 0, "t_end": 0.3})
    t = np.asarray(main["time"].values, float)
    e0 = np.asarray(main["kinetic_energy"].values, float)
    smooth["kinetic_energy"] = ("time", e0 * (1 + 0.3 * t / t[-1]))
    other = smooth.copy()
    other.attrs["config"] = yaml.safe_dump({**cfg, "reinit_every": 5, "nu": 1e-3})
    sweep = runs + [("smooth", smooth), ("other", other)]
    pairs = fsw.smoothing_pairs(sweep)
    assert [(a[0], b[0]) for a, b in pairs] == [("main", "smooth")]
    rel = np.max(0.3 * t / t[-1] * e0) / np.max(e0)
    text = fc.forced_smoothing(sweep)
    assert f"smooth against main: the largest |ΔE| over 0 ≤ t ≤ 0.4 is {100 * rel:.2g} % of main's largest E" in text
    fig = fsw.forced_smoothing(sweep)
    assert len(fig.axes) == len(sweep) + 1 + (len(sweep) + 1) % 2  # the spare of the 2-column grid is off
    last = fig.axes[len(sweep)]
    assert "Fig. 6.25" in last.get_title() and len(last.get_lines()) == 2
    assert f"{100 * rel:.2g} %" in last.get_lines()[1].get_label()
    alone = fsw.forced_smoothing(runs)
    assert "no pair" in alone.axes[len(runs)].get_title() and len(alone.axes[len(runs)].get_lines()) == len(runs)
    assert "No two runs of this sweep differ only by the smoothing" in fc.forced_smoothing(runs)


def test_time_step_pair_and_energy_gap_set_ours_beside_the_thesis_pair(summaries):
    """Two runs at the same n and c, steps four times apart: the sound-speed caption gives E's change beside the
    thesis' +86 %; the energy caption gives E's scatter and which thesis E(60) ours lies nearer."""
    import numpy as np
    from reports.captions.forced import energy_gap_text, time_step_pairs
    main = summaries[0][1]
    short = main.copy(deep=True)
    short.attrs["n_steps"] = 4 * int(main.attrs["n_steps"])
    short["kinetic_energy"] = 1.5 * main["kinetic_energy"]
    (text,) = time_step_pairs([("long", main), ("short", short)])
    assert "long → short (Δt × 0.25, same c)" in text and "(+50 %;" in text and "+86 %" in text
    assert f"E({float(main.attrs['t_end']):g})" in text
    early = short.isel(time=slice(0, (short.sizes["time"] + 1) // 2))
    early.attrs["t_end"] = float(early["time"].values[-1])
    (half,) = time_step_pairs([("long", main), ("short", early)])  # read at the shorter run's end
    assert f"E({early.attrs['t_end']:g})" in half
    other_c = short.copy()
    other_c.attrs["sound_speed"] = 2 * float(main.attrs["sound_speed"])
    assert time_step_pairs([("long", main), ("c", other_c)]) == []
    t = np.asarray(main["time"].values, float)
    if np.count_nonzero(t >= 20) >= 3:
        assert f"E(60) = {float(main.attrs['kinetic_energy_end']):.4g}" in energy_gap_text(main)
    else:
        assert energy_gap_text(main) == ""
