"""The chapter-7 section: every figure builder on real (tiny) forced runs, the table with the thesis beside ours, the
captions' verdicts computed from the data, and the section in the report."""
import json

import numpy as np
import pytest

import solver
from analysis.clumping import kernel_clumping_summary
from analysis.forced_summary import run_summary
from analysis.io import load_nc
from reports import kernel_figures as kf
from reports import report
from reports.captions import kernels as kc
from reports.kernel_tables import kernels_table
from reports.style import save_figure
from solver.runner import Runner

RUNS = (("cubic_noac", {"kernel": "cubic_spline", "anticlump": 0.0}),
        ("cubic", {"kernel": "cubic_spline", "anticlump": 0.01}),
        ("q150", {"kernel": "generalised_cubic", "q0": 1.5}),
        ("wendland", {"kernel": "wendland_c2"}),
        ("hdp4", {"kernel": "wendland_c2", "h_over_dp": 4.0, "wall_layers": 8}))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("kernels")
    out = {}
    for name, extra in RUNS:
        cfg = {"n": 16, "t_end": 0.4, "snapshot_times": [0.2], "diag_every": 2, **extra}
        path = d / f"{name}.nc"
        Runner(solver.build("forced_box", cfg), path, quiet=True).run()
        ds = load_nc(path)
        s = run_summary(ds, window=(0.1, 0.4), cascade_window=(0.1, 0.4), spectrum_times=[0.2, 0.4],
                        spectrum_average=0.2, structure_time=0.4, figure_times=[0.4], pressure_time=0.2,
                        exit_pairs=600)
        c = kernel_clumping_summary(ds, from_time=0.2, n_pairs=5000, seed=1)
        spath, cpath = d / f"{name}_summary.nc", d / f"{name}_clumping.nc"
        s.to_netcdf(spath)
        c.to_netcdf(cpath)
        out[name] = (name, kc.run_label(c.attrs), load_nc(cpath), load_nc(spath), str(path), str(cpath), str(spath))
    return out


def _r(run):
    return run[:4]


COST = {"baseline": "wendland", "n": 16, "steps": 2, "rounds": 2,
        "runs": {"wendland": {"ns_per_particle_step": 1000.0, "ratio": 1.0, "time_ratio": 1.0},
                 "cubic_noac": {"ns_per_particle_step": 900.0, "ratio": 0.9, "time_ratio": 0.9},
                 "q150": {"ns_per_particle_step": 950.0, "ratio": 0.95, "time_ratio": 0.95}}}


def test_every_figure_builds(runs, tmp_path):
    r = {k: _r(v) for k, v in runs.items()}
    figs = {"shapes": kf.kernel_shapes(), "dshapes": kf.kernel_shapes(derivative=True),
            "transforms": kf.kernel_transforms(n_k=40), "signs": kf.sign_maps(n_q0=12, n_k=20),
            "map": kf.particle_map(r["cubic_noac"][2]), "hist": kf.radial_density_with_histogram(r["cubic_noac"][2]),
            "q0": kf.q0_sweep([r["cubic_noac"], r["q150"], r["wendland"]]),
            "wendland": kf.particles_and_density(r["wendland"][2], "W", kc.WENDLAND_LINES(r["wendland"][2].attrs)),
            "energy": kf.energy_and_spectra([r["cubic_noac"], r["wendland"]]),
            "two": kf.two_runs([r["cubic_noac"], r["hdp4"]], kc.FIG_7_9_THESIS),
            "ac": kf.overlay_densities([r["cubic_noac"], r["cubic"]], "t"),
            "beyond": kf.beyond([r["wendland"], r["q150"]])}
    for name, fig in figs.items():
        path = tmp_path / f"{name}.png"
        save_figure(fig, path)
        assert path.stat().st_size > 5000, name


def test_table_puts_the_thesis_beside_ours(runs):
    rows = [(n, lab, c, s, p) for n, lab, c, s, p, *_ in runs.values()]
    df = kernels_table(rows, COST).set_index("run")
    assert df.loc["cubic_noac", "thesis ν_eff/ν"] == "3.4 ± 0.105" and df.loc["wendland", "thesis ν_eff/ν"] == "1.6 ± 0.042"
    assert df.loc["q150", "thesis ν_eff/ν"] == "–" and df.loc["hdp4", "thesis ν_eff/ν"] == "–"  # no Table 6.1 row
    # on absolute nu_eff from Table 6.1's own columns: (0.1802 - 0.0074)/169.6 over (0.1849 - 0.0155)/211.9
    assert df.loc["cubic_noac", "thesis ν_eff ÷ Wendland C2"] == pytest.approx(1.275, abs=0.005)
    nu = runs["wendland"][3].attrs["nu"]
    assert df.loc["wendland", "thesis ν_eff"] == f"{1.6 * nu:.3g} (ν = {nu:g})"
    assert df.loc["wendland", "ν_eff"].startswith(f"{runs['wendland'][3].attrs['nu_eff_mean']:.4g}")
    ours = runs["cubic_noac"][3].attrs["nu_eff_mean"] / runs["wendland"][3].attrs["nu_eff_mean"]
    assert df.loc["cubic_noac", "ν_eff ÷ Wendland C2"] == pytest.approx(ours)
    assert df.loc["wendland", "ν_eff ÷ Wendland C2"] == pytest.approx(1.0)
    # the ratio's s.e.: both runs' block errors, relative, in quadrature; the verdict uses it
    c, w = runs["cubic_noac"][3].attrs, runs["wendland"][3].attrs
    se = ours * np.hypot(c["nu_eff_se"] / c["nu_eff_mean"], w["nu_eff_se"] / w["nu_eff_mean"])
    assert df.loc["cubic_noac", "ν_eff ÷ Wendland C2 s.e."] == pytest.approx(se)
    verdict = df.loc["cubic_noac", "verdict, ratio vs the thesis'"]
    assert verdict.startswith("reproduced" if abs(ours - 1.275) <= 2 * se else "not reproduced")
    assert df.loc["wendland", "verdict, ratio vs the thesis'"] == "– (the reference)"
    assert df.loc["q150", "q0 (spline point)"] == 1.5 and "peak at q0 = 1.5" in df.loc["q150", "thesis R_ρ"]
    assert df.loc["q150", "step cost ÷ Wendland C2"] == 0.95 and np.isnan(df.loc["hdp4", "step cost ÷ Wendland C2"])
    assert df.loc["wendland", "R_ρ peak q"] == pytest.approx(runs["wendland"][2].attrs["q_peak"])


def _with(run, **attrs):
    c = run[2].copy()
    c.attrs.update(attrs)
    return (run[0], run[1], c, run[3])


def test_captions_state_the_verdicts_from_the_data(runs):
    cubic = _r(runs["cubic_noac"])
    assert "is reproduced" in kc.fig7_2(_with(cubic, q_peak=1.05, R_peak=1.4))
    assert "not reproduced" in kc.fig7_2(_with(cubic, q_peak=0.55, R_peak=1.4))
    q150 = _r(runs["q150"])
    # Fig. 7.3: the exact 2D transform's longest negative wavelength (cubic q* = 1.10, q0 = 0.5: 0.87, q0 = 1.5: none)
    both = kc.fig7_3([_with(q150, q_peak=1.45, R_peak=1.1), _with(cubic, q_peak=1.1, R_peak=1.4)])
    assert "predicted q* = 1.10: predicted" in both and "predicted no clumping (Ŵ > 0): predicted" in both
    assert "The mechanism predicts 2 of 2" in both and "a peak at q0, holds for 2 of 2" in both
    q05 = kc.fig7_3([_with(q150, q0=0.5, q_peak=0.77, R_peak=1.5)])
    assert "predicted q* = 0.87: predicted" in q05 and "a peak at q0, holds for 0 of 1" in q05
    # the peak position carries its window scatter where the summary has one
    assert "peak at q = 0.77 ± 0.03 (R_ρ" in kc.fig7_3([_with(q150, q0=0.5, q_peak=0.77, q_peak_se=0.03,
                                                              R_peak=1.5)])
    assert "peak at q = 0.77 (R_ρ" in kc.fig7_3([_with(q150, q0=0.5, q_peak=0.77, q_peak_se=float("nan"),
                                                        R_peak=1.5)])
    assert "not predicted" in kc.fig7_3([_with(q150, q_peak=1.0, R_peak=1.6, dp_over_h=0.51)])  # a clump at q = 1
    # anti-clumping: a difference counts only outside 2 combined Poisson errors (the thesis' '-2 %' vs +-3.5 %)
    ac = kc.anticlump([_with(cubic, R_inner=0.3, R_inner_se=0.02), _with(cubic, R_inner=0.1, R_inner_se=0.02)])
    assert "lower by 0.200 ± 0.028 (7.1σ)" in ac and "0.300 without" in ac
    near = kc.anticlump([_with(cubic, R_inner=0.98, R_inner_se=0.035), _with(cubic, R_inner=0.96, R_inner_se=0.0)])
    assert "no difference outside the sampling noise (Δ = -0.020, 2σ = 0.070)" in near
    # the tensile control: q_m h/dp from the kernels (cubic 2/3 x 1.4625 = Wendland 1/2 x 1.95 = 0.975)
    t = kc.tensile([_with(cubic, h_over_dp=1.4625), _with(_r(runs["wendland"]), h_over_dp=1.95)])
    assert t.count("0.975") == 2
    assert "q_m = 0.67" in kc.fig7_8() and "cubic_spline 0.667" in kc.fig7_8()
    # Fig. 7.7: the verdict names the run with the largest final energy (the thesis: the Wendland kernel)
    w, c = _r(runs["wendland"]), _r(runs["cubic_noac"])
    hi, lo = w[3].copy(), c[3].copy()
    hi.attrs["kinetic_energy_end"], lo.attrs["kinetic_energy_end"] = 200.0, 150.0
    assert "as the thesis found" in kc.fig7_7([(c[0], c[1], c[2], lo), (w[0], w[1], w[2], hi)])
    assert "unlike the thesis" in kc.fig7_7([(c[0], c[1], c[2], hi), (w[0], w[1], w[2], lo)])


def test_printed_condition_differs_from_the_exact_transform():
    """Fig. 7.11's caption: (7.5.2) as printed agrees with the exact 1D sign on part of the grid only."""
    text = kc.fig7_11()
    pct = float(text.split("agrees with the exact 1D sign on ")[1].split(" %")[0])
    assert 0 < pct < 95


def test_section_is_in_the_report(runs, tmp_path):
    figs, rfigs = {}, {}
    for name, fig in (("kernels_fig7_1", kf.particle_map(runs["cubic_noac"][2])),
                      ("kernels_fig7_10", kf.kernel_transforms(n_k=20))):
        figs[name] = str(tmp_path / f"{name}.png")
        save_figure(fig, figs[name])
        rfigs[name] = str(tmp_path / "report" / "figures" / f"{name}.png")
    cost = tmp_path / "cost.json"
    cost.write_text(json.dumps(COST))
    index = tmp_path / "report" / "index.html"
    names = list(runs)
    report.build_report(index, title="t", profile="test", targets={"energy_residual_rel": 1e-3}, reference="baseline",
                        scenes=[], figures=figs, report_figures=rfigs, tables_={}, report_tables={}, config={},
                        repo=str(tmp_path),
                        kernels={"names": names, "use": {"fig_7_1": ["cubic_noac"], "beyond": ["wendland", "q150"]},
                                 "clumping": [runs[n][5] for n in names], "summaries": [runs[n][6] for n in names],
                                 "cost": str(cost)})
    page = index.read_text()
    assert 'id="kernels"' in page and "Kernels and particle clumping (Chapter 7)" in page
    assert "clumps of two or more particles" in page and "zeros at k̄ = n" in page
    assert "<strong>Headline: the thesis&#x27; mechanism" in page  # the chapter's finding opens the section
    assert (tmp_path / "report" / "figures" / "kernels_fig7_1.png").exists()


def test_attractive_core_of_the_tuned_cubic():
    """Below the positive root of dW/dq = (c0/q + c1 + c2 q) beta of (7.2.2) the kernel rises: at q0 = 0.5,
    93 q^2 - 84 q + 12 = 0, q = (84 - sqrt 2592)/186; q0 >= 1 has none."""
    assert kc.attractive_core(0.5) == pytest.approx((84 - np.sqrt(2592.0)) / 186, abs=1e-3)
    assert kc.attractive_core(1.0) == 0.0 and kc.attractive_core(1.5) == 0.0


def test_headline_counts_predicted_and_q0_peaks_per_resolution(runs):
    """Per n: runs whose R_rho peak sits at the 2D transform's q* (or none for Wendland), and spline runs at q0."""
    q150, cubic, wend = _r(runs["q150"]), _r(runs["cubic_noac"]), _r(runs["wendland"])
    low = [_with(cubic, q_peak=1.1, R_peak=1.4, n_side=64), _with(q150, q0=0.5, q_peak=0.87, R_peak=1.5, n_side=64),
           _with(wend, q_peak=0.51, R_peak=1.1, n_side=64)]
    high = [_with(q150, q0=0.5, q_peak=0.5, R_peak=1.5, n_side=128)]  # a peak moved to q0 at 128^2
    text = kc.headline(low + high)
    assert "at 64² (forcing wavelength 8 Δp) 3 of 3 runs clump where the exact 2D transform predicts" in text
    assert "and 1 of 2 with a spline point peak at q0" in text  # the cubic's q* = 1.10 is near its q0 = 1
    assert "at 128² (forcing wavelength 16 Δp) 0 of 1 runs" in text and "1 of 1 with a spline point peak at q0" in text
