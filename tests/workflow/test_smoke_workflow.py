"""End to end: the smoke profile runs the whole DAG in a scratch directory and ends in an offline HTML report.

Marked ``workflow`` (select alone with ``pytest -m workflow``); it runs in the default ``pytest`` invocation.
Takes about 1.5-3 minutes on 2 cores.
"""
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from reports.check import browser_check, browser_required, find_chromium, png_size, references, static_problems

REPO = Path(__file__).resolve().parents[2]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
pytestmark = pytest.mark.workflow


def snakemake(workdir, *args, timeout=900):
    cmd = [str(SNAKEMAKE), "-s", str(REPO / "Snakefile"), "-d", str(workdir),
           "--configfile", str(REPO / "config" / "smoke.yaml"), *map(str, args)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=workdir,
                          env={k: v for k, v in os.environ.items() if k != "SNAKEMAKE_PROFILE"})


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    work = tmp_path_factory.mktemp("smoke")
    t0 = time.perf_counter()
    res = snakemake(work, "--cores", "2")
    elapsed = time.perf_counter() - t0
    if res.returncode != 0:
        logs = "\n".join(f"== {p}\n{p.read_text()[-1500:]}" for p in sorted((work / "logs").rglob("*.log"))
                         if p.stat().st_size)
        pytest.fail(f"smoke workflow failed (exit {res.returncode}):\n{res.stderr[-6000:]}\n{logs[-6000:]}")
    print(f"\nsmoke workflow: {elapsed:.0f} s")
    return {"dir": work, "elapsed": elapsed, "stderr": res.stderr}


def test_report_is_produced(smoke):
    index = smoke["dir"] / "results" / "report" / "index.html"
    assert index.is_file()
    text = index.read_text()
    for heading in ("The SPH method", "Validation", "Taylor–Green vortex", "Couette flow", "Poiseuille flow",
                    "Lid-driven cavity", "Thesis preset against sphmix preset", "Anti-clumping (Section 2.10)",
                    "Energy ledger (Section 2.9)", "Reversibility and conservation", "Stiff and extreme cases",
                    "Parallel scaling (Section 2.12, Fig. 2.5)", "Decaying turbulence (Chapter 5)",
                    "SPH Fourier transform (Section 4.5, Figs. 4.4–4.5)", "Convergence study (Section 5.7, Figs. 5.7–5.8)",
                    "Forced turbulence (Chapter 6)", "Effective viscosity (Section 6.4, Table 6.1)",
                    "Sweep: h/Δp (Section 6.3.2, Figs. 6.17–6.19)",
                    "Sweep: kernel: cubic spline, modified cubic, Wendland (Section 6.4, Table 6.1)",
                    "Forcing (Section 6.1.1, Figs. 6.2–6.3)",
                    "Spinning box (Section 6.6, Fig. 6.30)",
                    "Viscous mixing in the twin-cam mixer (Chapter 3)",
                    "Finite-time Lyapunov exponents and manifolds (Section 3.6.1, Figs. 3.7-3.8)",
                    "Counter-rotating cams (Section 3.6.2, Fig. 3.9)",
                    "Mixing measure and time scales (Section 3.6.3, Figs. 3.10-3.12)",
                    "The same initial field in SPH and a spectral solver (beyond the thesis)",
                    "Kernels and particle clumping (Chapter 7)", "Clumping against the spline point (Section 7.2, Figs. 7.3–7.4)",
                    "Fourier transforms of the kernels (Section 7.5, Figs. 7.10–7.11)",
                    "Beyond the thesis: Wendland C4, C6 and the quintic spline",
                    "Clumping, effective viscosity and cost per kernel",
                    "Provenance"):
        assert heading in text, heading
    assert "Profile smoke" in text


# validation + scaling, anti-clumping, chapter 5 (Figs. 4.4-4.5, 5.1-5.8, spectra), chapter 6 (10 + 3 periodic
# + 7 sweeps + 2 spinning box), chapter 7 (Figs. 7.1-7.11, the anti-clumping and tensile-instability
# comparisons, the kernels beyond the thesis), chapter 3 (Figs. 3.3-3.9, 3.10-3.11 maps, 3.12 curves, the Stokes
# reference's Poincare section), chapter 5 against the spectral solver (E, errors, <k^2>, L~, vorticity)
REPORT_IMAGES = 13 + 1 + 10 + 22 + 14 + 10 + 5


def test_report_opens_offline(smoke):
    index = smoke["dir"] / "results" / "report" / "index.html"
    assert static_problems(index) == []
    imgs = references(index).imgs
    assert len(imgs) == REPORT_IMAGES
    for src in imgs:
        assert png_size(index.parent / src) is not None


def test_report_folder_works_when_moved(smoke, tmp_path):
    moved = tmp_path / "report"
    shutil.copytree(smoke["dir"] / "results" / "report", moved)
    assert static_problems(moved / "index.html") == []


@pytest.mark.skipif(find_chromium() is None and not browser_required(),  # SPHMIX_REQUIRE_BROWSER=1: fail, not skip
                    reason="headless chromium not installed (.ci/setup installs it)")
def test_report_works_in_chromium(smoke):
    """The whole smoke report opened in headless Chromium: every <img> loaded (naturalWidth > 0), no console error
    or uncaught exception, no failed resource, every internal link (#id or relative file) resolves. That the
    check can fail is shown in tests/reports/test_report_html.py::test_browser_check_finds_each_fault."""
    index = smoke["dir"] / "results" / "report" / "index.html"
    v = browser_check(index)
    assert v["broken_images"] == [], v["broken_images"]
    assert v["console_errors"] == [], v["console_errors"]
    assert v["failed_resources"] == [], v["failed_resources"]
    assert v["broken_links"] == [], v["broken_links"]
    assert v["images"] == references(index).imgs and len(v["images"]) == REPORT_IMAGES
    assert v["ok"]


def test_every_rule_has_log_and_benchmark(smoke):
    work = smoke["dir"]
    logs = {p.relative_to(work / "logs").parts[0] for p in (work / "logs").rglob("*.log")}
    benches = {p.relative_to(work / "results" / "benchmarks").parts[0]
               for p in (work / "results" / "benchmarks").rglob("*.tsv")}
    expected = {"simulate", "analyse_validation", "extract_channel_profiles", "extract_cavity_centreline",
                "plot_validation_scene", "plot_runtime_panel", "plot_channel_profiles", "plot_cavity_centreline",
                "tables_validation", "table_cavity_centreline", "reversibility", "analyse_conservation",
                "stability_case", "tables_checks", "simulate_scaling", "mpi_pingpong", "analyse_scaling",
                "plot_scaling", "tables_scaling", "simulate_decaying", "analyse_decaying_run",
                "analyse_decaying_ensemble", "extract_decaying_fields", "decaying_spectrum_accuracy",
                "simulate_forced", "analyse_forced_run", "table_forced", "plot_forced", "plot_forced_sweep",
                "plot_decaying_fields", "plot_decaying_ensemble", "plot_decaying_convergence", "tables_decaying",
                "analyse_tg_budget", "table_tg_budget", "analyse_anticlump", "plot_anticlump", "table_anticlump",
                "analyse_energy_ledger", "table_energy_ledger", "build_report"}
    assert expected <= logs, expected - logs
    assert expected <= benches, expected - benches
    assert not (work / "benchmarks").exists(), "benchmark records belong under results/benchmarks/"


def test_layout_of_runs(smoke):
    runs = smoke["dir"] / "results" / "runs"
    assert (runs / "validation" / "taylor_green" / "baseline" / "nx16.nc").is_file()
    assert (runs / "validation" / "couette" / "thesis" / "ny8.nc").is_file()
    assert (runs / "conservation" / "taylor_green" / "inviscid" / "nx12.nc").is_file()
    assert sorted(p.name for p in (runs / "anticlump" / "taylor_green").iterdir()) == ["monaghan", "none", "thesis"]
    errors = pd.read_csv(smoke["dir"] / "results" / "analysis" / "validation_errors.csv")
    assert set(errors.scene) == {"taylor_green", "couette", "poiseuille", "lid_driven_cavity"}
    assert set(errors.variant) == {"baseline", "thesis", "signal"}
    # the run files record the resolved presets
    by = errors.set_index(["scene", "variant", "resolution"])
    thesis, ours = by.loc[("couette", "thesis", 8)], by.loc[("couette", "baseline", 8)]
    assert thesis["method"] == "thesis" and thesis["wall_order"] == 0
    assert ours["method"] == "sphmix" and ours["wall_order"] == 1
    assert errors.wall_time_s.gt(0).all()


def test_new_validation_tables(smoke):
    tabs = smoke["dir"] / "results" / "tables"
    presets = pd.read_csv(tabs / "validation_presets.csv")
    assert list(presets.columns[:4]) == ["scene", "resolution", "baseline (sphmix preset)", "thesis (thesis preset)"]
    budget = pd.read_csv(smoke["dir"] / "results" / "analysis" / "taylor_green_budget.csv")
    assert set(budget.variant) == {"baseline", "signal", "thesis"}
    # Morris has no signal velocity: no |w| part; the budget adds up
    assert (budget[budget.viscosity == "morris"].w_part == 0).all()
    assert ((budget.operator_error + budget.remainder - budget.total_error).abs() < 1e-12).all()
    ledger = pd.read_csv(smoke["dir"] / "results" / "analysis" / "energy_ledger.csv")
    assert set(ledger.study) == {"validation", "conservation", "anticlump", "decaying", "forced", "spinning", "mixer",
                                 "same_field"}
    assert len(ledger[ledger.study == "decaying"]) == 4  # 3 thesis runs (one shared by two roles), 1 sphmix
    ac = pd.read_csv(tabs / "anticlump.csv")
    assert list(ac.case) == ["none", "thesis", "monaghan"] and ac.close_fraction.between(0, 1).all()


def test_decaying_runs_and_tables(smoke):
    runs = smoke["dir"] / "results" / "runs" / "decaying" / "decaying_box"
    # the smoke ensemble run s0 at n = 20 to t = 0.5 is also the n = 20, h/dp = 1.95 convergence run; the sphmix
    # preset has the ensemble run only
    assert sorted(p.relative_to(runs).as_posix() for p in runs.rglob("*.nc")) == [
        "sphmix/s0_hdp1.95_t0.5/n20.nc", "thesis/s0_hdp1.3_t0.5/n13.nc", "thesis/s0_hdp1.95_t0.5/n16.nc",
        "thesis/s0_hdp1.95_t0.5/n20.nc"]
    comp = pd.read_csv(smoke["dir"] / "results" / "tables" / "decaying_comparison.csv")
    assert list(comp.columns) == ["quantity", "thesis_sph", "clercx_1999", "ours_thesis", "ours_sphmix", "note"]
    assert comp["ours_thesis"].str.contains("not reached by t = 0.5").any()
    per_run = pd.read_csv(smoke["dir"] / "results" / "tables" / "decaying_runs.csv")
    assert list(per_run.method) == ["thesis", "sphmix"]
    index = (smoke["dir"] / "results" / "report" / "index.html").read_text()
    # the comparison caption prints each preset's wall treatment, kernel, anti-clumping and viscosity
    assert "Column ours_thesis: the thesis preset, 1 seed (0): zeroth-order walls" in index
    assert "Column ours_sphmix: the sphmix preset, 1 seed (0): first-order walls" in index
    assert "kernel cubic_spline; anti-clumping ε = 0.01, n = 4" in index


def test_checks_recorded(smoke):
    ana = smoke["dir"] / "results" / "analysis"
    rev = json.loads((ana / "reversibility.json").read_text())
    assert {"max_distance_dp", "rms_distance_dp", "n_steps", "dt"} <= set(rev)
    cons = json.loads((ana / "conservation.json").read_text())
    assert {"momentum_x_drift", "momentum_y_drift", "mechanical_energy_drift", "total_energy_drift"} <= set(cons)
    outcomes = {}
    for p in (ana / "stability").glob("*.json"):
        r = json.loads(p.read_text())
        assert {"case", "overrides", "exit_code", "outcome", "message", "wall_time"} <= set(r)
        outcomes[r["case"]] = r["outcome"]
    assert outcomes["re_0.01"] == "refused"  # the step-budget check, exit 2
    assert outcomes["dt_above_cfl"] == "stopped"  # a guard, exit 3
    assert outcomes["re_0.01_allow_stiff"] == "ran"


def test_scaling_recorded(smoke):
    ana = smoke["dir"] / "results" / "analysis"
    runs = pd.read_csv(ana / "scaling_runs.csv")
    assert set(runs.study) == {"strong", "weak"}
    assert runs.step_time_s.gt(0).all() and (runs.n_steps == 5).all()
    assert runs[runs.study == "strong"].speedup.notna().all()
    pp = json.loads((ana / "scaling" / "mpi_pingpong.json").read_text())
    assert pp["ranks"] == 2 and pp["latency_s"] > 0 and pp["bandwidth_bytes_per_s"] > 0
    model = pd.read_csv(ana / "scaling_model.csv")
    assert {4, 16} <= set(model.ranks)


def test_nothing_left_to_do(smoke):
    res = snakemake(smoke["dir"], "-n")
    assert res.returncode == 0
    assert "Nothing to be done" in res.stdout + res.stderr


def test_targeted_rerun_of_one_rule(smoke):
    res = snakemake(smoke["dir"], "-n", "--forcerun", "plot_runtime_panel")
    assert res.returncode == 0
    out = res.stdout
    assert "rule plot_runtime_panel:" in out and "rule build_report:" in out
    assert "rule simulate:" not in out


def test_snakemake_html_report(smoke):
    res = snakemake(smoke["dir"], "--report", "snakemake-report.html", timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    assert (smoke["dir"] / "snakemake-report.html").stat().st_size > 10_000


# ------------------------------------------------------------------ the report's numbers, recomputed from the runs
class _Tables(__import__("html.parser").parser.HTMLParser):
    """The cell texts of every <table> inside <div class="table" id=...>, by that id: list of rows (lists)."""

    def __init__(self):
        super().__init__()
        self.tables, self._id, self._row, self._cell, self._depth = {}, None, None, None, 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "div" and "table" in (a.get("class") or "").split() and a.get("id"):
            self._id = a["id"]
            self.tables[self._id] = []
        elif self._id and tag == "tr":
            self._row = []
        elif self._id and tag in ("td", "th") and self._row is not None:
            self._cell = ""

    def handle_endtag(self, tag):
        if self._id and tag in ("td", "th") and self._cell is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        elif self._id and tag == "tr" and self._row is not None:
            self.tables[self._id].append(self._row)
            self._row = None
        elif self._id and tag == "table":
            self._id = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def _report_tables(smoke):
    p = _Tables()
    p.feed((smoke["dir"] / "results" / "report" / "index.html").read_text())
    return p.tables


def _number(text):
    """The first number of a cell ('1.23%' -> 0.0123, '0.00123' -> 0.00123, '3 of 12' -> 3)."""
    import re

    m = re.search(r"[-−]?\d+(?:\.\d+)?(?:e[-+]?\d+)?", text)
    assert m, f"no number in {text!r}"
    v = float(m.group(0).replace("−", "-"))
    return v / 100.0 if text[m.end():m.end() + 1] == "%" else v


def _close(shown, exact, digits):
    """``shown`` is ``exact`` rounded to ``digits`` significant digits."""
    return abs(shown - float(f"{exact:.{digits}g}")) <= 1e-12 * max(1.0, abs(exact))


def _resolved_config(smoke):
    """The configuration the workflow ran with, after defaults, as the report prints it (Provenance)."""
    import html as _html
    import re

    import yaml

    page = (smoke["dir"] / "results" / "report" / "index.html").read_text()
    m = re.search(r"<summary>Resolved configuration \(after defaults\)</summary><pre>(.*?)</pre>", page, re.S)
    assert m, "the report prints its resolved configuration"
    return yaml.safe_load(_html.unescape(m.group(1)))


def _validation_errors_from_runs(smoke):
    """run_error of every validation run file, with the variant from its path runs/validation/SCENE/VARIANT/."""
    from analysis.validation_tables import validation_table

    runs = sorted((smoke["dir"] / "results" / "runs" / "validation").rglob("*.nc"))
    df = validation_table(runs)
    df["variant"] = [Path(p).parent.name for p in df["path"]]
    return df


def test_report_numbers_equal_what_analysis_computes_from_the_runs(smoke):
    """Every number of the at-a-glance validation rows, the ledger row and the thesis-vs-sphmix comparison table
    in the smoke report equals analysis recomputed here from the run files (independently of the workflow's
    CSVs), to the digits shown."""
    import yaml

    from analysis.targets import TARGET_SCENES, check_target
    from analysis.validation_errors import run_error
    from analysis.validation_ledger import energy_ledger
    from reports.style import scene_title

    tables = _report_tables(smoke)
    errors = _validation_errors_from_runs(smoke)
    cfg = _resolved_config(smoke)
    reference = cfg["validation"]["reference_variant"]
    glance = {row[0]: row for row in tables["table-glance"][1:]}
    checked = 0
    for scene in TARGET_SCENES:
        c = check_target(errors, scene, cfg["targets"], reference)
        row = next(r for q, r in glance.items() if q.startswith(scene_title(scene) + ":"))
        if not c.row:  # the run the target is checked on is not in this profile
            assert row[3] == "n/a" and row[4].startswith("not checked"), (scene, row)
        elif c.status:
            assert row[3].startswith("stopped at") and row[4].startswith("stopped")
        else:
            assert _close(_number(row[3]), c.value * 100, 3) or _close(_number(row[3]), c.value, 3), (scene, row)
            assert row[4].startswith("met" if c.met else "missed"), (scene, row)
        checked += 1
    # the ledger row: the largest residual over every run file of the report
    import xarray as xr

    worst = 0.0
    all_runs = [p for study in ("validation", "conservation", "anticlump", "decaying", "forced", "mixer",
                                "same_field/decaying_box")
                for p in (smoke["dir"] / "results" / "runs" / study).rglob("*.nc")]
    for p in all_runs:
        with xr.open_dataset(p) as ds:
            worst = max(worst, energy_ledger(ds.load())["residual_rel"])
    row = next(r for q, r in glance.items() if q.startswith("energy ledger"))
    assert _close(_number(row[3]), worst, 3), (row, worst)
    assert f"(max of {len(all_runs)} runs)" in row[3]
    # the thesis-vs-sphmix table: one cell per (scene, resolution, variant)
    presets = tables["table-validation_presets"]
    head = presets[0]
    for cells in presets[1:]:
        scene, n = cells[0], int(cells[1])
        for col, text in zip(head[2:], cells[2:]):
            variant = col.split(" (")[0]
            hit = errors[(errors.scene == scene) & (errors.variant == variant) & (errors.resolution == n)]
            if text == "–":
                assert hit.empty, (scene, n, variant)
                continue
            assert len(hit) == 1
            r = hit.iloc[0]
            if r["status"]:
                assert text.startswith("stopped at")
            else:
                assert _close(_number(text), float(r["error"]), 4), (scene, n, variant, text, r["error"])
            checked += 1
    assert checked > 10
    # a control: the same check catches a number off in the third digit
    assert not _close(_number("1.24%"), 0.0123, 3)
    _ = run_error  # the recomputation above goes through validation_table -> run_error


def test_decaying_counts_equal_what_analysis_computes_from_the_runs(smoke):
    """The chapter-5 comparison table's spin-up counts (ours), recomputed from the decaying run files."""
    import xarray as xr

    from analysis.decaying import run_summary

    tables = _report_tables(smoke)
    comp = tables["table-decaying_comparison"]
    head = comp[0]
    ana = smoke["dir"] / "results" / "analysis"
    for method in ("thesis", "sphmix"):
        with xr.open_dataset(ana / f"decaying_ensemble_{method}.nc") as ens:
            a = dict(ens.attrs)
        seeds = [int(s) for s in str(a["seeds"]).split(",")]
        counts = {"strong": 0, "weak": 0, "none": 0}
        for seed in seeds:
            f = (smoke["dir"] / "results" / "runs" / "decaying" / "decaying_box" / method /
                 f"s{seed}_hdp{float(a['h_over_dp']):g}_t{float(a['t_end_common']):g}" / f"n{int(a['n'])}.nc")
            with xr.open_dataset(f) as ds:
                s = run_summary(ds.load(), strong_level=float(a["strong_level"]), strong_by=float(a["strong_by"]))
            counts[str(s.attrs["spin_up"])] += 1
        col = head.index(f"ours_{method}")
        for cls, label in (("strong", "strong spin-up"), ("weak", "weak spin-up"), ("none", "no spin-up")):
            row = next(r for r in comp[1:] if r[0].startswith(label))
            assert row[col] == f"{counts[cls]} of {len(seeds)}", (method, cls, row[col], counts)
