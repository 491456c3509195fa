"""Quick checks of benchmarks/bench_step.py: the whole pipeline at a toy size (a smoke run whose figures mean
nothing), the statistics on synthetic rounds with known medians, and the README marker splice."""
import copy
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BENCH = ROOT / "benchmarks"


def _yardstick():
    """../shared/bench/reference_rates.py beside the clone (as in CI), or beside any parent, or SPHMIX_SHARED."""
    rel = Path("bench") / "reference_rates.py"
    if os.environ.get("SPHMIX_SHARED"):
        return Path(os.environ["SPHMIX_SHARED"]) / rel
    for parent in [*ROOT.parents, Path("/work")]:
        if (parent / "shared" / rel).is_file():
            return parent / "shared" / rel
    return (ROOT / ".." / "shared" / rel).resolve()


REF = _yardstick()  # the yardstick
sys.path.insert(0, str(BENCH))  # benchmarks/ is no package: its helpers import each other by module name

import _config  # noqa: E402
import _readme  # noqa: E402
import _stats  # noqa: E402

# CPU seconds of the toy run and all its subprocesses (about 25 s, most of it Numba compiling the solver and the
# yardstick into an empty cache); CPU rather than wall time, which other work on the machine stretches
SMOKE_CPU_BUDGET_S = 60.0


def _finite_positive(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and x > 0


# ----------------------------------------------------------------------------------------------- end to end
@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    if not REF.is_file():
        if os.environ.get("CI"):
            pytest.fail(f"the yardstick {REF} is missing")
        pytest.skip(f"the yardstick {REF} is not here")
    tmp = tmp_path_factory.mktemp("bench_step")
    out, readme = tmp / "step.json", tmp / "README.md"
    cmd = [sys.executable, str(BENCH / "bench_step.py"), "--_smoke", "--sizes", "12", "--threads", "1",
           "--repeats", "2", "--rounds", "1", "--warmup-steps", "2", "--ref-n", "12", "--jit-n", "12",
           "--max-other", "1", "--retries", "0", "--reference", str(REF), "--cache-dir", str(tmp / "numba_cache"),
           "--out", str(out), "--readme", str(readme)]
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_NUM_THREADS", "NUMBA_CACHE_DIR")}
    def children_cpu():
        r = resource.getrusage(resource.RUSAGE_CHILDREN)
        return r.ru_utime + r.ru_stime

    t0, c0 = time.perf_counter(), children_cpu()
    p = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    wall, cpu = time.perf_counter() - t0, children_cpu() - c0
    assert p.returncode == 0, p.stderr[-4000:]
    return {"result": json.loads(out.read_text()), "readme": readme, "stdout": p.stdout, "wall": wall, "cpu": cpu,
            "tmp": tmp}


def test_smoke_run_json(smoke_run):
    r = smoke_run["result"]
    assert smoke_run["cpu"] < SMOKE_CPU_BUDGET_S, \
        f"the toy run took {smoke_run['cpu']:.0f} s of CPU time ({smoke_run['wall']:.0f} s wall)"
    assert {"config", "machine", "load", "workers", "reference", "jit", "table", "targets", "out",
            "solver_source_sha256", "solver_source_sha256_at_start"} <= set(r)
    assert r["config"]["smoke"] is True and r["config"]["sizes"] == [12] and r["config"]["params"] == _config.PARAMS
    assert r["solver_source_sha256"] == [r["solver_source_sha256_at_start"]]

    (w,) = r["workers"]
    assert w["numba_threads"] == 1
    (s,) = w["sizes"]
    assert s["n"] == 12 and s["N"] == 144
    for key in ("seconds", "ns_per_particle", "pairs", "pairs_per_particle", "pairs_per_second", "cpu_per_wall"):
        assert _finite_positive(s["eval"][key]), key
    for key in ("seconds", "ns_per_particle_step", "pairs", "pairs_per_second", "cpu_per_wall", "dt"):
        assert _finite_positive(s["step"][key]), key
    assert s["eval"]["rebuilds_during_timing"] == 0
    assert s["step"]["rebuilds_per_step"] >= 0
    assert _finite_positive(s["eval_initial_lattice"]["ns_per_particle"])
    cats = s["split"]["seconds_per_step"]
    assert set(cats) == {"full_rates_eval", "density_rate_pass", "rebuild", "integrator", "guards", "other"}
    assert all(v >= 0 for v in cats.values()) and cats["full_rates_eval"] > 0
    assert s["split"]["total_seconds_per_step"] == pytest.approx(sum(cats.values()))
    ratios = s["features"]["ratio_to_plain"]
    assert set(ratios) == {"plain", "forcing_noop", "zero_motion", "forcing_and_zero_motion", "plain_control"}
    assert ratios["plain"] == pytest.approx(1.0) and all(_finite_positive(v) for v in ratios.values())
    assert len(s["rounds"]) == 1

    ref = r["reference"]
    assert ref["n"] == 12 and len(ref["runs"]["1"]) == 2  # before the round and after the workers
    assert _finite_positive(ref["ns_per_particle"]["1"]) and _finite_positive(ref["pairs_per_particle"])

    j = r["jit"]
    for k in ("cold", "warm"):
        assert _finite_positive(j[k]["import_to_first_step_end_seconds"])
        assert _finite_positive(j[k]["process_wall_seconds"])

    (row,) = r["table"]
    assert row["n"] == 12 and row["threads"] == 1
    for key in ("eval_ns_per_particle", "step_ns_per_particle_step", "eval_pairs_per_second",
                "step_pairs_per_second", "step_ns_per_particle_step_over_ref_1_thread",
                "eval_ns_per_particle_over_ref_same_threads"):
        assert _finite_positive(row[key]), key
    assert row["step_speedup_vs_1_thread"] == pytest.approx(1.0)
    assert sum(row["split_fraction"].values()) == pytest.approx(1.0)
    # the targets are set at TARGET_N^2, which a toy run does not measure
    assert r["targets"]["step_1_thread_vs_reference"]["met"] is None
    assert r["targets"]["step_2_thread_speedup"]["met"] is None


def test_smoke_run_readme(smoke_run):
    text = smoke_run["readme"].read_text()  # the file did not exist: written whole, from the template
    assert text.startswith(_readme.readme_head())
    assert text.count(_readme.README_BEGIN) == 1 and text.count(_readme.README_END) == 1
    section = _readme.measured_section(smoke_run["result"])
    assert section in text and section in smoke_run["stdout"]
    assert "| 12² | 1 |" in section


def test_from_json_rewrites_only_the_measured_section(smoke_run):
    readme = smoke_run["tmp"] / "README_from_json.md"
    readme.write_text(f"# kept above\n\n{_readme.README_BEGIN}\nold figures\n{_readme.README_END}\n\nkept below\n")
    p = subprocess.run([sys.executable, str(BENCH / "bench_step.py"), "--from-json",
                        str(smoke_run["tmp"] / "step.json"), "--readme", str(readme)],
                       cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    text = readme.read_text()
    assert text.startswith("# kept above\n\n" + _readme.README_BEGIN + "\n")
    assert text.endswith(_readme.README_END + "\n\nkept below\n")
    assert "old figures" not in text and _readme.measured_section(smoke_run["result"]) in text


# ----------------------------------------------------------------------------------------------- statistics
def _round(t, eval_s, step_s, pairs, other, features=None, N=100, n=10, split_scale=1.0):
    """One worker's output (one size) as the worker returns it, with the fields the statistics read."""
    split = {"full_rates_eval": 4e-3 * split_scale, "density_rate_pass": 2e-3 * split_scale,
             "rebuild": 1e-3 * split_scale, "integrator": 5e-4, "guards": 2.5e-4, "other": 2.5e-4}
    return {"numba_threads": t, "process_wall_seconds": 10.0, "solver_source_sha256": "abc",
            "sizes": [{"n": n, "N": N, "eval_initial_lattice": {"ns_per_particle": 500.0},
                       "eval": {"seconds": eval_s, "pairs": pairs, "cpu_per_wall": 1.0 * t, "samples": [eval_s],
                                "ns_per_particle": 1e9 * eval_s / N},
                       "step": {"seconds": step_s, "pairs": pairs, "cpu_per_wall": 0.9 * t, "samples": [step_s],
                                "ns_per_particle_step": 1e9 * step_s / N, "rebuilds_per_step": 0.1},
                       "split": {"seconds_per_step": split, "total_seconds_per_step": sum(split.values())},
                       "features": {"ratio_to_plain": features or {"plain": 1.0, "forcing_noop": 1.01}},
                       "other_cpu_fraction": other, "first_step_number": 151, "last_step_number": 170}]}


def test_combine_rounds_medians():
    ws = [_round(1, 3e-3, 9e-3, 4000, 0.02, {"plain": 1.0, "first": 1.0}, split_scale=1.0),
          _round(1, 1e-3, 7e-3, 5000, None, {"plain": 1.0, "second": 1.0}, split_scale=3.0),
          _round(1, 2e-3, 8e-3, 4500, 0.05, split_scale=2.0)]
    ws[1]["process_wall_seconds"] = 11.0
    before = copy.deepcopy(ws)
    c = _stats.combine_rounds(ws)
    assert ws == before  # the inputs are not changed
    s = c["sizes"][0]
    assert c["process_wall_seconds"] == [10.0, 11.0, 10.0]
    assert s["eval"]["seconds"] == pytest.approx(2e-3)
    assert s["eval"]["ns_per_particle"] == pytest.approx(2e4)
    assert s["eval"]["pairs"] == 4500 and s["eval"]["pairs_per_particle"] == pytest.approx(45.0)
    assert s["eval"]["pairs_per_second"] == pytest.approx(4500 / 2e-3)
    assert s["step"]["seconds"] == pytest.approx(8e-3)
    assert s["step"]["ns_per_particle_step"] == pytest.approx(8e4)
    assert s["step"]["pairs_per_second"] == pytest.approx(4500 / 8e-3)
    assert s["step"]["samples"] == [[9e-3], [7e-3], [8e-3]]
    assert s["split"]["seconds_per_step"]["full_rates_eval"] == pytest.approx(8e-3)  # median of 4, 12, 8 ms
    assert s["split"]["seconds_per_step"]["integrator"] == pytest.approx(5e-4)
    assert s["split"]["total_seconds_per_step"] == pytest.approx(8e-3 + 4e-3 + 2e-3 + 1e-3)
    assert s["other_cpu_fraction"] == pytest.approx(0.05)  # the worst known round
    assert s["features"]["ratio_to_plain"] == {"plain": 1.0, "first": 1.0}  # the first round's
    assert [r["step_ns_per_particle_step"] for r in s["rounds"]] == pytest.approx([9e4, 7e4, 8e4])
    assert [r["eval_ns_per_particle"] for r in s["rounds"]] == pytest.approx([3e4, 1e4, 2e4])


def test_reference_summary_medians():
    runs = {"1": [{"ns_per_particle": v, "pairs_per_particle": 45.0} for v in (1200.0, 1000.0, 1100.0, 1300.0)],
            "2": [{"ns_per_particle": v, "pairs_per_particle": 45.0} for v in (600.0, 700.0, 650.0)]}
    ref = _stats.reference_summary(runs, 300)
    assert ref["ns_per_particle"] == {"1": pytest.approx(1150.0), "2": pytest.approx(650.0)}
    assert ref["n"] == 300 and ref["pairs_per_particle"] == 45.0 and ref["runs"] is runs


def test_derive_ratios_and_targets():
    n, N = _config.TARGET_N, _config.TARGET_N ** 2
    ref_ns = {"1": 1000.0, "2": 600.0}
    # 1 thread: step 500 ns/particle-step = 0.5x the yardstick (target <= TARGET_STEP_RATIO, met);
    # 2 threads: 1.5x faster (target >= TARGET_SPEEDUP, missed)
    w1 = _stats.combine_rounds([_round(1, 300e-9 * N, 500e-9 * N, 45 * N, 0.0, n=n, N=N)])
    w2 = _stats.combine_rounds([_round(2, 200e-9 * N, 500e-9 * N / 1.5, 45 * N, 0.0, n=n, N=N)])
    result = {"reference": {"ns_per_particle": ref_ns}, "workers": [w2, w1]}
    _stats.derive(result)
    r1, r2 = result["table"]  # sorted by thread count
    assert (r1["threads"], r2["threads"]) == (1, 2)
    assert r1["step_ns_per_particle_step"] == pytest.approx(500.0)
    assert r1["step_ns_per_particle_step_over_ref_1_thread"] == pytest.approx(0.5)
    assert r1["eval_ns_per_particle_over_ref_same_threads"] == pytest.approx(0.3)
    assert r2["eval_ns_per_particle_over_ref_same_threads"] == pytest.approx(200 / 600)
    assert r2["eval_ns_per_particle_over_ref_1_thread"] == pytest.approx(0.2)
    assert r2["step_speedup_vs_1_thread"] == pytest.approx(1.5)
    assert r2["eval_speedup_vs_1_thread"] == pytest.approx(1.5)
    assert r1["step_speedup_vs_1_thread"] == pytest.approx(1.0)
    assert sum(r1["split_fraction"].values()) == pytest.approx(1.0)
    assert r1["split_ns_per_particle"]["full_rates_eval"] == pytest.approx(1e9 * 4e-3 / N)
    t1, t2 = result["targets"]["step_1_thread_vs_reference"], result["targets"]["step_2_thread_speedup"]
    assert t1["measured"] == pytest.approx(0.5) and t1["met"] is (0.5 <= _config.TARGET_STEP_RATIO)
    assert t1["missed_by_factor"] == pytest.approx(0.5 / _config.TARGET_STEP_RATIO)
    assert t2["measured"] == pytest.approx(1.5) and t2["met"] is (1.5 >= _config.TARGET_SPEEDUP)
    assert t2["missed_by_factor"] == pytest.approx(_config.TARGET_SPEEDUP / 1.5)


def test_derive_without_target_size():
    result = {"reference": {"ns_per_particle": {"1": 1000.0}},
              "workers": [_stats.combine_rounds([_round(1, 1e-4, 2e-4, 4500, None)])]}
    _stats.derive(result)
    assert result["targets"]["step_1_thread_vs_reference"]["met"] is None
    assert result["targets"]["step_2_thread_speedup"]["met"] is None
    assert result["table"][0]["step_ns_per_particle_step_over_ref_1_thread"] == pytest.approx(2.0)


# ----------------------------------------------------------------------------------------------- README splice
B, E = _readme.README_BEGIN, _readme.README_END


def test_splice_keeps_text_outside_the_markers():
    text = f"# Title\n\nintro, kept\n\n{B}\nold table\nold line\n{E}\n\nnotes after, kept\n"
    new = _readme.splice(text, "new table")
    assert new == f"# Title\n\nintro, kept\n\n{B}\nnew table\n{E}\n\nnotes after, kept\n"
    assert _readme.splice(new, "new table") == new  # idempotent


def test_splice_end_marker_at_end_of_file():
    assert _readme.splice(f"head\n{B}\nold\n{E}", "new") == f"head\n{B}\nnew\n{E}\n"
    assert _readme.splice(f"head\n{B}\nold\n{E}tail", "new") == f"head\n{B}\nnew\n{E}\ntail"


@pytest.mark.parametrize("text", [None, "", "# an old README without markers\n", f"only the begin marker\n{B}\n"])
def test_splice_without_markers_writes_everything(text):
    new = _readme.splice(text, "the section")
    head = _readme.readme_head()
    assert new == head + "\n" + f"{B}\nthe section\n{E}\n"
    if text:
        assert text not in new


def test_write_readme_file(tmp_path, monkeypatch):
    monkeypatch.setattr(_readme, "measured_section", lambda result: f"figures {result['x']}")
    path = tmp_path / "README.md"
    _readme.write_readme(path, {"x": 1})  # no file yet: written whole
    assert path.read_text() == _readme.readme_head() + f"\n{B}\nfigures 1\n{E}\n"
    path.write_text(path.read_text().replace("## Results", "## Results (edited)") + "\nhand-written notes\n")
    _readme.write_readme(path, {"x": 2})
    text = path.read_text()
    assert "## Results (edited)" in text and text.endswith(f"{B}\nfigures 2\n{E}\n\nhand-written notes\n")
    assert "figures 1" not in text


def test_template_filled_in():
    head = _readme.readme_head()
    assert "${" not in head and "issue" not in head.lower()
    assert f"1 thread ≤ {_config.TARGET_STEP_RATIO}×" in head and f"≥ {_config.TARGET_SPEEDUP}×" in head
    assert f"`{_config.DEFAULT_REF}`" in head
    assert B not in head and E not in head


def test_repository_readme_head_is_the_template():
    """benchmarks/README.md above the measured section is the template's text (edit README_template.md)."""
    text = (BENCH / "README.md").read_text()
    assert B in text and E in text
    assert text[:text.index(B)] == _readme.readme_head() + "\n"
