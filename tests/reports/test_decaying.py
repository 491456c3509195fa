"""Chapter 5 tables, captions and figures on synthetic ensembles with known answers: spin-up classes, crossing
times and <k^2> exponents built into the series must come out in the comparison table; a threshold that is not
crossed within the run prints "not reached by t = ..."."""
import math

import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr

from analysis.decaying import ensemble_summary, fit_window, runs_table, series_summary
from analysis.literature import LITERATURE
from reports import captions, decaying_figures, tables
from reports.check import png_size
from reports.style import save_figure


def synthetic_run(seed, L_final, t_end=60.0, tau=8.0, p_early=-0.63, p_late=-0.5, n=40):
    """E/E(0) = exp(-t/tau); L~ rises as L_final tanh(t/15); <k^2> = t^p_early to t = 15, t^p_late after."""
    t = np.linspace(0.0, t_end, 1201)
    e = np.exp(-t / tau)
    lr = L_final * np.tanh(t / 15.0)
    st = np.array([0.0, 0.5, 0.7, 1, 1.5, 2, 3, 4, 5, 7, 10] + list(np.arange(11.0, t_end + 1e-9, 1.0)))
    k2 = np.where(st <= 15, np.maximum(st, 1e-3) ** p_early, 15 ** (p_early - p_late) * np.maximum(st, 1e-3) ** p_late)
    return series_summary(t, e, lr, lr * math.sqrt(4 / 3), st, k2, seed=seed, n=n, h_over_dp=1.95, h=2 * 1.95 / n,
                          re=1500.0, n_steps=1000, wall_time_s=1.0, failure="")


@pytest.fixture(autouse=True)
def close_figures():
    """The figure tests inspect Figures without saving them (save_figure closes): close them after each test."""
    yield
    plt.close("all")


@pytest.fixture
def ensemble():
    # 3 strong (|L~| -> 0.8, crosses 0.6 at 15 artanh(0.75) = 14.6), 1 weak (0.45), 2 none (0.1)
    finals = [0.8, -0.8, 0.8, 0.45, 0.1, -0.1]
    runs = [synthetic_run(i, L) for i, L in enumerate(finals)]
    return runs, ensemble_summary(runs), runs_table(runs)


def test_fit_window_recovers_exponent_and_refuses_uncovered_window():
    t = np.arange(1.0, 31.0)
    p, t0, t1, why = fit_window(t, 3 * t ** -0.5, 20, 60)
    assert p == pytest.approx(-0.5) and (t0, t1) == (20.0, 30.0) and why == ""
    p, *_, why = fit_window(t[:24], 3 * t[:24] ** -0.5, 20, 60)
    assert math.isnan(p) and "span" in why


def test_classes_times_and_exponents_reach_the_table(ensemble):
    runs, ens, table = ensemble
    assert list(table["spin_up"]) == ["strong", "strong", "strong", "weak", "none", "none"]
    assert ens.attrs["counts_strong"] == 3 and ens.attrs["counts_weak"] == 1 and ens.attrs["counts_none"] == 2
    t_l = 15 * math.atanh(0.6 / 0.8)
    assert table["t_L"].iloc[0] == pytest.approx(t_l, rel=1e-3)
    assert ens.attrs["t_E"] == pytest.approx(8.0 * math.log(1000), rel=1e-3)  # exp(-t/8) = 1e-3
    assert ens.attrs["p_clercx"] == pytest.approx(-0.63, abs=1e-6)
    assert ens.attrs["p_late"] == pytest.approx(-0.5, abs=1e-6)
    comp = tables.decaying_comparison_table(ens, table).set_index("quantity")
    strong = [q for q in comp.index if q.startswith("strong spin-up")][0]
    assert comp.loc[strong, "ours"] == "3 of 6" and comp.loc[strong, "thesis_sph"] == "10 of 12"
    assert comp.loc[strong, "clercx_1999"] == "8 of 12"
    assert comp.loc["weak spin-up", "ours"] == "1 of 6" and comp.loc["no spin-up", "ours"] == "2 of 6"
    assert comp.loc["<k²> ~ t^p, 0.7 < t < 10", "ours"].startswith("-0.63")
    assert comp.loc["<k²> ~ t^p, t > 20", "ours"].startswith("-0.50")
    assert comp.loc["<k²> ~ t^p, 0.7 < t < 10", "clercx_1999"] == "−0.63"
    e_row = [q for q in comp.index if q.startswith("time for mean E/E(0)")][0]
    assert float(comp.loc[e_row, "ours"]) == pytest.approx(55.3, abs=0.05)
    # the thesis' sqrt(4 rho E) reads sqrt(4/3) higher: the weak run (0.45 -> 0.52) stays weak, none stays none
    assert ens.attrs["counts_strong_thesis"] == 3
    # the note column's wording is the caller's (the workflow passes captions.comparison_notes)
    assert (comp["note"] == "").all()
    noted = tables.decaying_comparison_table(ens, table, notes=captions.comparison_notes).set_index("quantity")
    assert noted.loc["ensemble", "note"] in ("reduced from the thesis", "the thesis' settings")
    assert noted.drop(columns="note").equals(comp.drop(columns="note"))


def test_not_reached_is_printed_when_a_threshold_is_not_crossed():
    runs = [synthetic_run(i, 0.1, t_end=20.0, tau=50.0) for i in range(3)]
    ens, table = ensemble_summary(runs), runs_table(runs)
    comp = tables.decaying_comparison_table(ens, table)
    text = " ".join(comp["ours"])
    assert "not reached by t = 20" in text
    assert "not measured" in comp.set_index("quantity").loc["<k²> ~ t^p, t > 20", "ours"]
    per_run = tables.decaying_runs_table(table)
    assert (per_run["t_L"] == "not reached by t = 20").all() and (per_run["t_E"] == "not reached by t = 20").all()
    cap = captions.decaying_energy(ens)
    assert "not reached by t = 20" in cap
    assert "runs end at t = 20 instead of t ≥ 60" in captions.decaying_reduction(ens)
    assert "3 seeds instead of 12" in captions.decaying_reduction(ens)


def test_reduction_sentence_for_the_thesis_settings():
    runs = [synthetic_run(i, 0.8, n=300) for i in range(12)]
    assert "thesis' own settings" in captions.decaying_reduction(ensemble_summary(runs))


def synthetic_fields(groups=("initial", "strong", "other"), n=12):
    g = -1 + (np.arange(n) + 0.5) * 2 / n
    X, Y = np.meshgrid(g, g, indexing="ij")
    x, y = X.ravel(), Y.ravel()
    wall = np.linspace(-1.1, 1.1, 4 * n)
    x = np.concatenate([x, wall, wall, np.full_like(wall, -1.1), np.full_like(wall, 1.1)])
    y = np.concatenate([y, np.full_like(wall, -1.1), np.full_like(wall, 1.1), wall, wall])
    kind = np.r_[np.zeros(n * n), np.ones(x.size - n * n)].astype(np.int8)
    ds = xr.Dataset()
    for name in groups:
        npan = 1 if name == "initial" else 3
        d = {f"{name}_x": ((f"{name}_panel", f"{name}_particle"), np.tile(x, (npan, 1))),
             f"{name}_y": ((f"{name}_panel", f"{name}_particle"), np.tile(y, (npan, 1))),
             f"{name}_omega": ((f"{name}_panel", f"{name}_particle"), np.tile(10 * np.sin(3 * x), (npan, 1))),
             f"{name}_kind": (f"{name}_particle", kind)}
        if name == "initial":
            d["initial_u"] = (("initial_panel", "initial_particle"), (-y * (kind == 0))[None])
            d["initial_v"] = (("initial_panel", "initial_particle"), (x * (kind == 0))[None])
        ds = ds.merge(xr.Dataset(d, coords={f"{name}_time": (f"{name}_panel", np.arange(npan, dtype=float))}))
        ds.attrs[f"{name}_seed"] = 0
    ds.attrs.update(n=n, n_runs=3, other_class="none" if "other" in groups else "", classes="3 strong, 0 weak, 0 none")
    return ds


def with_spectra(runs):
    """Spectra as run_summary writes them: E(k) = k^-3 (k = 1..5) at t = 1 and t = 5, the same in every run."""
    for r in runs:
        r.coords["k"] = np.arange(6)
        r.coords["spectrum_time"] = ("spectrum", [1.0, 5.0])
        r["energy_spectrum"] = (("spectrum", "k"), np.tile(np.r_[0, np.arange(1, 6.0) ** -3], (2, 1)))
    return runs


def synthetic_accuracy():
    """F_sph 2 % above F_exact = 4 k^-3 at every k = 1..20, so the transform is accurate to k = 20 = 0.5 N."""
    acc = xr.Dataset({"F_sph": ("k", np.r_[0, 4 * np.arange(1, 21.0) ** -3 * 1.02]),
                      "F_exact": ("k", np.r_[0, 4 * np.arange(1, 21.0) ** -3]),
                      "rel_error": ("k", np.r_[np.nan, np.full(20, 0.02)])}, coords={"k": np.arange(21)})
    acc.attrs.update(k_accurate=20, k_accurate_over_n=0.5, tol=0.1, n_per_side=40, kmax_field=20, snapshot_time=30.0,
                     seed=0)
    return acc


def plot_axes(fig):
    """The visible data axes of a figure (colour bars left out)."""
    return [ax for ax in fig.axes if ax.get_label() != "<colorbar>" and ax.get_visible()]


def line(ax, label):
    found = [ln for ln in ax.get_lines() if ln.get_label() == label]
    assert len(found) == 1, (label, [ln.get_label() for ln in ax.get_lines()])
    return found[0]


def loglog_slope(ln):
    x, y = np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float)
    return np.polyfit(np.log(x), np.log(y), 1)[0]


def k2_input(t, p_early=-0.63, p_late=-0.5):
    """<k^2>(t) that synthetic_run builds, written out again."""
    t = np.maximum(t, 1e-3)
    return np.where(t <= 15, t ** p_early, 15 ** (p_early - p_late) * t ** p_late)


def test_captions_on_synthetic_data(ensemble):
    runs, ens, table = ensemble
    acc = synthetic_accuracy()
    assert "0.50 N" in captions.decaying_spectrum_accuracy(acc) or "0.5 N" in captions.decaying_spectrum_accuracy(acc)
    assert "3 strong, 1 weak, 2 none" in captions.decaying_angular_momentum(ens, table)
    assert "p = -0.63" in captions.decaying_k2(ens)
    row = tables.decaying_comparison_table(ens, table, acc).iloc[-1]
    assert row["ours"].startswith("k = 20 = 0.50 N") and "0.26 N" in row["thesis_sph"]


def test_energy_figure_shows_the_ensemble_mean_on_a_log_axis(ensemble, tmp_path):
    """Fig. 5.5: six faint runs, the mean E/E(0) = exp(-t/8) fed in, the 1e-3 level of the table; log y."""
    _, ens, _ = ensemble
    fig = decaying_figures.decaying_energy(ens)
    (ax,) = plot_axes(fig)
    assert len(ax.get_lines()) == 6 + 1 + 1
    mean = line(ax, "ensemble mean (6 runs)")
    t = np.asarray(mean.get_xdata())
    np.testing.assert_allclose(t, np.linspace(0.0, 60.0, 601))
    np.testing.assert_allclose(mean.get_ydata(), np.exp(-t / 8.0), rtol=1e-12)
    np.testing.assert_allclose(mean.get_ydata(), ens["energy_norm_mean"].values, rtol=0, atol=0)
    for ln in ax.get_lines()[:6]:
        np.testing.assert_allclose(ln.get_ydata(), np.exp(-t / 8.0), rtol=1e-12)
    level = line(ax, f"E/E(0) = {LITERATURE['ch5_E_level'].value:g}")
    np.testing.assert_allclose(level.get_ydata(), LITERATURE["ch5_E_level"].value)
    assert ax.get_yscale() == "log" and ax.get_xscale() == "linear"
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("t", "$E(t)/E(0)$")
    assert "n = 40" in ax.get_title() and "Re = 1500" in ax.get_title()
    # the one check of the written file: a PNG with a size
    size = png_size(save_figure(fig, tmp_path / "energy.png"))
    assert size is not None and min(size) > 0, size


def test_k2_figure_has_the_mean_and_the_literature_exponents(ensemble):
    """Fig. 5.6: the mean <k^2> built into the runs, Clercx's t^-0.63 over 0.7-10 and the thesis' t^-0.5 over
    20-60 (dashed, exponents from analysis.literature), our fits over the same windows (dotted); log-log."""
    _, ens, _ = ensemble
    fig = decaying_figures.decaying_k2(ens)
    (ax,) = plot_axes(fig)
    assert len(ax.get_lines()) == 6 + 1 + 2 + 2
    mean = line(ax, r"ensemble mean $\langle k^2\rangle$")
    t = np.asarray(mean.get_xdata())
    assert t.min() > 0 and t.max() == 60.0 and len(t) == len(ens["k2_time"]) - 1  # t = 0 left out of a log axis
    np.testing.assert_allclose(mean.get_ydata(), k2_input(t), rtol=1e-12)
    p_clercx, p_late = LITERATURE["clercx_p"].value, LITERATURE["ch5_p_late"].value
    assert (p_clercx, p_late) == (-0.63, -0.5)
    for label, p, (t0, t1), style in (
            (f"Clercx et al.: $t^{{{p_clercx:g}}}$", p_clercx, (0.7, 10.0), "--"),
            (f"thesis SPH: $t^{{{p_late:g}}}$", p_late, (20.0, 60.0), "--"),
            ("ours 0.7–10: $t^{-0.63}$", ens.attrs["p_clercx"], (0.7, 10.0), ":"),
            ("ours 20–60: $t^{-0.50}$", ens.attrs["p_late"], (20.0, 60.0), ":")):
        ref = line(ax, label)
        assert ref.get_linestyle() == style, label
        assert loglog_slope(ref) == pytest.approx(p, abs=1e-9), label
        assert (ref.get_xdata()[0], ref.get_xdata()[-1]) == pytest.approx((t0, t1)), label
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert ax.get_xlabel() == "t" and r"\langle k^2\rangle" in ax.get_ylabel()


def test_angular_momentum_figure_has_every_run_and_the_spin_up_level(ensemble):
    """Fig. 5.3: both normalisations, one line per run (L_final tanh(t/15), and sqrt(4/3) of it as the thesis
    prints it), the +-0.6 level of the thesis, one legend entry per class."""
    runs, _, _ = ensemble
    fig = decaying_figures.decaying_angular_momentum(runs)
    axes = plot_axes(fig)
    assert len(axes) == 2
    finals = sorted([0.8, -0.8, 0.8, 0.45, 0.1, -0.1])
    level = LITERATURE["ch5_L_level"].value
    for ax, factor in zip(axes, (1.0, np.sqrt(4 / 3))):
        runs_drawn = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]
        levels = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == 2]
        assert len(runs_drawn) == 6 and len(levels) == 2
        for ln in runs_drawn:
            t = np.asarray(ln.get_xdata())
            np.testing.assert_allclose(t, np.linspace(0.0, 60.0, 1201))
        got = sorted(float(ln.get_ydata()[-1]) for ln in runs_drawn)
        np.testing.assert_allclose(got, np.array(finals) * factor * np.tanh(4.0), rtol=1e-12)
        assert sorted(float(ln.get_ydata()[0]) for ln in levels) == pytest.approx([-level, level])
        assert ax.get_xlabel() == "t" and ax.get_ylim() == pytest.approx((-1.05, 1.05))
    assert axes[0].get_ylabel() == r"$\tilde L(t)$"
    assert [t.get_text() for t in axes[0].get_legend().get_texts()] == ["strong spin-up", "weak spin-up",
                                                                        "no spin-up"]


def test_spectra_figure_is_the_ensemble_mean_spectrum(ensemble):
    runs, _, _ = ensemble
    fig = decaying_figures.decaying_spectra(with_spectra(runs))
    (ax,) = plot_axes(fig)
    assert len(ax.get_lines()) == 2 + 1
    for t in ("t = 1", "t = 5"):
        ln = line(ax, t)
        np.testing.assert_allclose(ln.get_xdata(), np.arange(1, 6.0))
        np.testing.assert_allclose(ln.get_ydata(), np.arange(1, 6.0) ** -3, rtol=1e-12)
    assert loglog_slope(line(ax, "$k^{-3}$")) == pytest.approx(-3.0)
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert ax.get_xlabel().startswith("k") and ax.get_ylabel() == "$E(k)/E(0)$"
    assert "mean of 6 runs" in ax.get_title()


def test_spectrum_accuracy_figure_has_both_transforms_and_both_limits():
    """Figs. 4.4-4.5: F_sph and F_exact as fed in (log-log), the 2 % error inside the +-10 % band, our k = 20 and
    the thesis' 0.26 N (analysis.literature) as vertical lines."""
    acc = synthetic_accuracy()
    fig = decaying_figures.decaying_spectrum_accuracy(acc)
    left, right = plot_axes(fig)
    k = np.arange(1, 21.0)
    np.testing.assert_allclose(line(left, "SPH Fourier transform (4.5.2)").get_ydata(), 4 * k ** -3 * 1.02)
    np.testing.assert_allclose(line(left, "exact (4.5.3)").get_ydata(), 4 * k ** -3)
    np.testing.assert_allclose(line(left, "exact (4.5.3)").get_xdata(), k)
    assert left.get_xscale() == "log" and left.get_yscale() == "log"
    assert (left.get_xlabel(), left.get_ylabel()) == ("k", "F(k) (shell mean of |F|)")
    err = right.get_lines()[0]
    np.testing.assert_allclose(err.get_xdata(), k)
    np.testing.assert_allclose(err.get_ydata(), 2.0)  # percent
    band = sorted(float(ln.get_ydata()[0]) for ln in right.get_lines()[1:3])
    assert band == pytest.approx([-10.0, 10.0])
    assert line(right, "ours: k = 20 = 0.50 N").get_xdata() == pytest.approx([20, 20])
    thesis = LITERATURE["ch4_k_accurate"].value
    assert line(right, f"thesis: {thesis:g} N = {thesis * 40:.3g}").get_xdata() == pytest.approx([thesis * 40] * 2)
    assert (right.get_xlabel(), right.get_ylabel()) == ("k", "error [%]")
    assert "N = 40" in fig._suptitle.get_text()


def test_convergence_figure_has_one_line_per_resolution():
    runs = [synthetic_run(0, 0.8, n=n, tau=2.0 * n) for n in (40, 24, 32)]
    fig = decaying_figures.decaying_convergence(runs, by="n")
    (ax,) = plot_axes(fig)
    assert [ln.get_label() for ln in ax.get_lines()] == ["n = 24", "n = 32", "n = 40"]  # sorted by n
    for ln, n in zip(ax.get_lines(), (24, 32, 40)):
        t = np.asarray(ln.get_xdata())
        np.testing.assert_allclose(ln.get_ydata(), np.exp(-t / (2.0 * n)), rtol=1e-12)
    assert ax.get_yscale() == "log" and (ax.get_xlabel(), ax.get_ylabel()) == ("t", "$E(t)/E(0)$")
    assert "h/Δp = 1.95" in ax.get_title()


def test_field_figures_draw_every_fluid_particle():
    """Fig. 5.1: one arrow per fluid particle (12^2 < 40^2: no thinning) with the u, v fed in, the wall particles
    as dots; Figs. 5.2/5.4: one panel per time, every fluid particle coloured by its vorticity clipped to +-5."""
    fields = synthetic_fields()
    kind = fields["initial_kind"].values
    fluid = kind == 0
    x, y = fields["initial_x"].values[0], fields["initial_y"].values[0]
    fig = decaying_figures.decaying_initial_field(fields)
    (ax,) = plot_axes(fig)
    quiver, walls = ax.collections
    np.testing.assert_allclose(quiver.get_offsets(), np.c_[x[fluid], y[fluid]])
    np.testing.assert_allclose(quiver.U, -y[fluid])
    np.testing.assert_allclose(quiver.V, x[fluid])
    np.testing.assert_allclose(walls.get_offsets(), np.c_[x[~fluid], y[~fluid]])
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("x", "y") and "12² fluid particles" in ax.get_title()
    assert [c.get_ylabel() for c in fig.axes if c.get_label() == "<colorbar>"] == [r"vorticity $\omega$"]
    for group, cls in (("strong", "(strong spin-up)"), ("other", "(no spin-up)")):
        fig = decaying_figures.decaying_vorticity(fields, group)
        panels = plot_axes(fig)
        assert [a.get_title().split()[2] for a in panels] == ["0", "1", "2"]  # "t = 0 ..."
        for a in panels:
            (sc,) = a.collections
            np.testing.assert_allclose(sc.get_offsets(), np.c_[x[fluid], y[fluid]])
            np.testing.assert_allclose(sc.get_array(), np.clip(10 * np.sin(3 * x[fluid]), -5, 5))
        assert cls in fig._suptitle.get_text() and "seed 0" in fig._suptitle.get_text()


def test_missing_class_is_said_in_the_caption_and_the_figure_still_renders():
    fields = synthetic_fields(groups=("initial", "strong"))
    cap = captions.decaying_vorticity(fields, "other")
    assert "none of our 3 ensemble runs is in that class" in cap
    fig = decaying_figures.decaying_vorticity(fields, "other")
    (ax,) = fig.axes
    assert not ax.axison and not ax.collections
    assert [t.get_text() for t in ax.texts] == ["No run of the ensemble shows no or weak spin-up\n"
                                               "(3 strong, 0 weak, 0 none)"]


def test_convergence_table_and_captions():
    runs = [synthetic_run(0, 0.8, n=n, tau=2.0 * n) for n in (24, 32, 40)]
    t = tables.decaying_convergence_table(runs)
    assert list(t["n"]) == [24, 32, 40]
    assert t["energy_early"].iloc[0] == pytest.approx(math.exp(-2 / 48), rel=1e-3)  # E/E(0) at t = 2
    cap = captions.decaying_convergence(t, "n")
    assert f"n = 24: {math.exp(-2 / 48):.3g} at t = 2, {math.exp(-60 / 48):.3g} at t = 60" in cap
    assert "is increasing in n." in cap
    # a ladder whose end energy is not monotonic in n is said to be so
    runs = [synthetic_run(0, 0.8, n=n, tau=tau) for n, tau in ((24, 30.0), (32, 10.0), (40, 20.0))]
    cap = captions.decaying_convergence(tables.decaying_convergence_table(runs), "n")
    assert "not monotonic" in cap
    cap = captions.decaying_convergence(tables.decaying_convergence_table(runs), "h_over_dp")
    assert "h/Δp = 1.95 (n = 24)" in cap
    # a run both figures use is listed once, with both labels
    t = tables.decaying_convergence_table(runs + runs[-1:], ["5.7", "5.7", "5.7", "5.8"])
    assert len(t) == 3 and list(t["figure"]) == ["5.7", "5.7", "5.7, 5.8"]


def test_report_section_in_thesis_order(ensemble, tmp_path):
    from reports.report import build_report

    runs, ens, table = ensemble
    for r in runs:
        r.coords["k"] = np.arange(6)
        r.coords["spectrum_time"] = ("spectrum", [1.0])
        r["energy_spectrum"] = (("spectrum", "k"), np.r_[0, np.arange(1, 6.0) ** -3][None])
    paths = {"ensemble": tmp_path / "ens.nc", "runs": tmp_path / "runs.csv", "fields": tmp_path / "fields.nc",
             "accuracy": tmp_path / "acc.nc", "summaries": [tmp_path / "s0.nc"]}
    ens.to_netcdf(paths["ensemble"])
    table.to_csv(paths["runs"], index=False)
    synthetic_fields().to_netcdf(paths["fields"])
    runs[0].to_netcdf(paths["summaries"][0])
    acc = xr.Dataset({"rel_error": ("k", np.zeros(5))}, coords={"k": np.arange(5)})
    acc.attrs.update(k_accurate=4, k_accurate_over_n=0.1, tol=0.1, n_per_side=40, kmax_field=4, snapshot_time=30.0,
                     seed=0)
    acc.to_netcdf(paths["accuracy"])
    names = ["decaying_spectrum_accuracy", "decaying_initial_field", "decaying_vorticity_strong",
             "decaying_angular_momentum", "decaying_vorticity_weak", "decaying_energy", "decaying_k2",
             "decaying_spectra", "decaying_convergence_resolution", "decaying_convergence_h_over_dp"]
    figs, rfigs = {}, {}
    for name in names:
        fig = plt.figure(figsize=(1, 1))
        figs[name] = str(tmp_path / f"{name}.png")
        save_figure(fig, figs[name])
        rfigs[name] = str(tmp_path / "report" / "figures" / f"{name}.png")
    tabs, rtabs = {}, {}
    conv = tables.decaying_convergence_table(runs[:2])
    for name, df in (("decaying_comparison", tables.decaying_comparison_table(ens, table)),
                     ("decaying_runs", tables.decaying_runs_table(table)), ("decaying_convergence", conv)):
        tabs[name] = {"csv": str(tmp_path / f"{name}.csv"), "html": str(tmp_path / f"{name}.html")}
        tables.write_table(df, tabs[name]["csv"], tabs[name]["html"])
        rtabs[name] = str(tmp_path / "report" / "tables" / f"{name}.csv")
    index = build_report(tmp_path / "report" / "index.html", title="t", profile="test", targets={}, reference="b",
                         scenes=[], figures=figs, report_figures=rfigs, tables_=tabs, report_tables=rtabs,
                         decaying={k: (str(v) if not isinstance(v, list) else [str(x) for x in v])
                                   for k, v in paths.items()})
    text = index.read_text()
    heads = ["Decaying turbulence (Chapter 5)", "SPH Fourier transform (Section 4.5", "Initial turbulent velocity field",
             "Vorticity evolution (Section 5.3", "Angular momentum and spontaneous spin-up", "Kinetic energy decay",
             "Average wavenumber decay", "Convergence study (Section 5.7"]
    pos = [text.index(h) for h in heads]
    assert pos == sorted(pos)
    for name in names:
        assert f"figures/{name}.png" in text, name
    assert "10 of 12" in text and "8 of 12" in text


def test_example_runs_follow_the_classification(ensemble):
    from analysis.decaying import example_runs

    _, _, table = ensemble
    assert example_runs(table) == (0, 4, "none")  # first of the equal strong runs; the 'none' runs tie at 0.1
    only_strong = table[table["spin_up"] == "strong"]
    assert example_runs(only_strong) == (0, None, None)
    weak_only = table[table["spin_up"] == "weak"]
    assert example_runs(weak_only) == (None, 3, "weak")
