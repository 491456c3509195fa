"""benchmarks/bench_load.py: every configuration reaches the run with its own thread count, spin count, chunk size
and threading layer (the runs themselves replaced by a recorder), the 1-thread run first of each round, and the
ratios against it in the JSON."""
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_load as bl  # noqa: E402


def test_each_configuration_runs_with_its_own_settings(tmp_path, monkeypatch):
    calls = []

    def fake_run(nx, threads, spin, workdir, chunksize=0, layer="omp"):
        calls.append((nx, threads, spin, chunksize, layer))
        assert Path(workdir).is_dir()
        return 1000.0 * threads + 10 * chunksize + (5 if layer == "tbb" else 0), threads

    monkeypatch.setattr(bl, "ns_per_particle_step", fake_run)
    monkeypatch.setattr(bl, "layer_available", lambda layer: True)
    monkeypatch.setattr(bl, "machine_info", lambda python: {})
    out = tmp_path / "load.json"
    rc = bl.main(["--sizes", "50", "--burners", "0", "--spins", "10000", "--chunksizes", "0", "1",
                  "--layers", "omp", "tbb", "--repeats", "2", "--out", str(out)])
    assert rc in (0, None)
    assert calls[0] == (50, 1, 10000, 0, "omp")
    assert set(calls) == {(50, 1, 10000, 0, "omp")} | {(50, 2, 10000, cs, layer) for cs in (0, 1)
                                                       for layer in ("omp", "tbb")}
    assert len(calls) == 2 * 5   # two interleaved rounds of five configurations
    rows = json.loads(out.read_text())["rows"]
    r = next(r for r in rows if r["threads"] == 2 and r["chunksize"] == 1 and r["layer"] == "tbb")
    assert r["median_ns"] == 2015.0 and r["over_1_thread"] == 2.015
