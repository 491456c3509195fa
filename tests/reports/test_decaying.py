"""Chapter 5 tables, captions and figures on synthetic ensembles with known answers: spin-up classes, crossing
times and <k^2> exponents built into the series must come out in the comparison table; a threshold that is not
crossed within the run prints "not reached by t = ..."."""
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from analysis.decaying import ensemble_summary, fit_window, runs_table, series_summary
from reports import captions, figures, tables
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


def test_figures_and_captions_on_synthetic_data(ensemble, tmp_path):
    runs, ens, table = ensemble
    for r in runs:  # spectra as run_summary writes them
        r.coords["k"] = np.arange(6)
        r.coords["spectrum_time"] = ("spectrum", [1.0, 5.0])
        r["energy_spectrum"] = (("spectrum", "k"), np.tile(np.r_[0, np.arange(1, 6.0) ** -3], (2, 1)))
    fields = synthetic_fields()
    acc = xr.Dataset({"F_sph": ("k", np.r_[0, 4 * np.arange(1, 21.0) ** -3 * 1.02]),
                      "F_exact": ("k", np.r_[0, 4 * np.arange(1, 21.0) ** -3]),
                      "rel_error": ("k", np.r_[np.nan, np.full(20, 0.02)])}, coords={"k": np.arange(21)})
    acc.attrs.update(k_accurate=20, k_accurate_over_n=0.5, tol=0.1, n_per_side=40, kmax_field=20, snapshot_time=30.0,
                     seed=0)
    made = [figures.decaying_initial_field(fields), figures.decaying_vorticity(fields, "strong"),
            figures.decaying_vorticity(fields, "other"), figures.decaying_angular_momentum(runs),
            figures.decaying_energy(ens), figures.decaying_k2(ens), figures.decaying_spectra(runs),
            figures.decaying_spectrum_accuracy(acc), figures.decaying_convergence(runs[:3], by="n")]
    for i, fig in enumerate(made):
        save_figure(fig, tmp_path / f"f{i}.png")
        assert (tmp_path / f"f{i}.png").stat().st_size > 5000
    assert "0.50 N" in captions.decaying_spectrum_accuracy(acc) or "0.5 N" in captions.decaying_spectrum_accuracy(acc)
    assert "3 strong, 1 weak, 2 none" in captions.decaying_angular_momentum(ens, table)
    assert "p = -0.63" in captions.decaying_k2(ens)
    row = tables.decaying_comparison_table(ens, table, acc).iloc[-1]
    assert row["ours"].startswith("k = 20 = 0.50 N") and "0.26 N" in row["thesis_sph"]


def test_missing_class_is_said_in_the_caption_and_the_figure_still_renders(tmp_path):
    fields = synthetic_fields(groups=("initial", "strong"))
    cap = captions.decaying_vorticity(fields, "other")
    assert "none of our 3 ensemble runs is in that class" in cap
    save_figure(figures.decaying_vorticity(fields, "other"), tmp_path / "none.png")
    assert (tmp_path / "none.png").stat().st_size > 1000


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
        import matplotlib.pyplot as plt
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
