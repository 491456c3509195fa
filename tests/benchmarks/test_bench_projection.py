"""benchmarks/bench_projection.py: the main run's step count from the thesis' settings, the projection arithmetic
on synthetic rounds, and a toy run of the whole script (figures meaningless)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_projection as bp  # noqa: E402


def test_main_run_time_step_and_step_count_are_the_thesis_ones():
    """Section 6.3: h = 1.95 x 2/300 = 0.0130, dt = h/(25 v_m) = 2.6e-4 with v_m = 2; t = 375 is 1.44e6 steps."""
    h = 1.95 * 2.0 / 300
    assert h == pytest.approx(0.0130, abs=5e-5)
    assert bp.main_run_dt() == pytest.approx(2.6e-4, rel=1e-3)
    assert bp.T_END / bp.main_run_dt() == pytest.approx(1.44e6, rel=2e-3)
    over = bp.scene_overrides()
    assert over["method"] == "thesis" and over["kernel"] == "wendland_c2" and over["nu"] == 5e-4
    assert over["dt_factor"] == 25 and over["boundary"] == "walls"


def test_projection_is_steps_times_particles_times_cost():
    def rec(v):
        return {"ns_per_particle_step": v, "particles": 1000, "unforced_ns_per_particle_step": v / 1.1,
                "forcing_ratio": 1.1}

    rounds = [{"1": rec(v1), "2": rec(v2)} for v1, v2 in ((600.0, 300.0), (500.0, 330.0), (700.0, 310.0))]
    res = bp.summarise(rounds, [1, 2], 300)
    steps = bp.T_END / bp.main_run_dt(300)
    assert res["by_threads"]["1"]["ns_per_particle_step"] == 600.0  # median of the rounds
    assert res["by_threads"]["2"]["projected_hours"] == pytest.approx(steps * 1000 * 310e-9 / 3600)
    assert res["target"]["met"] is True  # a thousand particles take minutes
    rounds[0]["2"]["particles"] = rounds[1]["2"]["particles"] = rounds[2]["2"]["particles"] = 10 ** 9
    assert bp.summarise(rounds, [1, 2], 300)["target"]["met"] is False
    assert res["forcing_target"]["met"] is True and res["forcing_target"]["measured"] == pytest.approx(1.1)


def test_toy_run_writes_the_json(tmp_path):
    out = tmp_path / "p.json"
    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_projection.py"), "--n", "24", "--threads", "1",
                        "--rounds", "1", "--repeats", "2", "--warmup", "2", "--sample-seconds", "0.05",
                        "--out", str(out), "--python", sys.executable], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    res = json.loads(out.read_text())
    t1 = res["by_threads"]["1"]
    assert t1["particles"] == (24 + 8) ** 2 and t1["ns_per_particle_step"] > 0 and t1["projected_hours"] > 0
    assert len(res["rounds"][0]["1"]["ns_per_particle_step_samples"]) == 2  # each repeat: forced and unforced
    assert t1["forcing_ratio"] > 0.5
    assert "| 1 |" in r.stdout
