#!/usr/bin/env python
"""Projected wall time of the forced-turbulence chapter's main run on this machine, from measured step costs.

    python benchmarks/bench_projection.py [--threads 1 2] [--rounds 3] [--repeats 5]
                                          [--out benchmarks/results/projection.json]

The main run (thesis Ch. 6, Section 6.3; benchmarks/README.md): 300² fluid particles in the box [-1, 1]² inside
4 layers of wall particles (308² = 94,864 particles), Wendland C2, h = 1.95 dp, Monaghan's signal viscosity
(2.5.18) with nu = 5e-4, v_m = 2, the fixed step dt = h / (25 v_m) = 2.60e-4, to t = 375: 1.44 million steps.
The forcing does not exist yet (the forced-turbulence issue adds it); until then the scene timed is the
decaying no-slip box of Ch. 5 at those settings (`decaying_box`, n = 300, re = 1/nu = 2000, method thesis, the
same fixed dt): the same particles, walls, kernel, viscosity and pair counts, with a turbulent velocity field
from the start. Projected hours = steps x particles x (ns per particle-step) / 3.6e12, per thread count.

Each thread count runs in a fresh process (NUMBA_NUM_THREADS set, OPENBLAS/OMP threads 1); after --warmup steps,
--repeats samples of >= --sample-seconds each are timed; the rounds alternate the thread counts and the figure is
the median over rounds of each round's median.
"""
import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from _machine import machine_info, solver_source_hash  # noqa: E402

ROOT = HERE.parent
N_SIDE = 300
H_OVER_DP = 1.95
V_M = 2.0  # the forcing's velocity scale (Table in Section 6.3)
T_END = 375.0
TARGET_HOURS = 12.0  # with 2 threads


def main_run_dt(n=N_SIDE):
    """dt = h / (25 v_m), h = 1.95 dp, dp = 2 / n (Section 6.3)."""
    return H_OVER_DP * 2.0 / n / (25.0 * V_M)


def scene_overrides(n=N_SIDE):
    return {"n": n, "method": "thesis", "kernel": "wendland_c2", "h_over_dp": H_OVER_DP,
            "viscosity": "monaghan_signal", "re": 2000.0, "dt": main_run_dt(n)}


def worker(cfg):
    sys.path.insert(0, str(ROOT))
    import numba
    import solver

    sim = solver.build("decaying_box", scene_overrides(cfg["n"]))
    N = sim.n_real
    for _ in range(cfg["warmup"]):
        sim.step(sim.next_dt())
    samples = []
    for _ in range(cfg["repeats"]):
        k, t0 = 0, time.perf_counter()
        while True:
            sim.step(sim.next_dt())
            k += 1
            t = time.perf_counter() - t0
            if t >= cfg["sample_seconds"]:
                break
        samples.append(1e9 * t / (k * N))
    return {"numba_threads": numba.get_num_threads(), "particles": N, "fluid": sim.n_fluid,
            "pairs_per_particle": sim.n_pairs / N, "dt": sim.last_dt, "steps_taken": sim.n_steps,
            "energy_residual_over_kinetic": sim.diagnostics()["energy_residual"] /
            max(sim.diagnostics()["kinetic_energy"], 1e-300),
            "ns_per_particle_step_samples": samples, "ns_per_particle_step": statistics.median(samples)}


def run_worker(python, threads, cfg):
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    out = subprocess.run([python, __file__, "--_worker", json.dumps(cfg)], env=env, capture_output=True, text=True,
                         check=True, cwd=ROOT)
    return json.loads(out.stdout.strip().splitlines()[-1])


def summarise(rounds, threads, n):
    steps = T_END / main_run_dt(n)
    res = {"main_run": {"t_end": T_END, "dt": main_run_dt(n), "steps": steps}, "by_threads": {}}
    for t in threads:
        runs = [r[str(t)] for r in rounds]
        ns = statistics.median(r["ns_per_particle_step"] for r in runs)
        N = runs[0]["particles"]
        hours = steps * N * ns * 1e-9 / 3600.0
        res["by_threads"][str(t)] = {"ns_per_particle_step": ns, "by_round": [r["ns_per_particle_step"] for r in runs],
                                     "particles": N, "projected_hours": hours}
    two = res["by_threads"].get("2")
    res["target"] = {"target": f"<= {TARGET_HOURS} h with 2 threads",
                     "measured": two["projected_hours"] if two else None,
                     "met": (two["projected_hours"] <= TARGET_HOURS) if two else None}
    return res


def markdown(result):
    m = result["main_run"]
    L = [f"Projected main run (t = {m['t_end']:g}, dt = {m['dt']:.3g}, {m['steps'] / 1e6:.2f} million steps; "
         f"scene and settings in `bench_projection.py`; {result['machine'].get('cpu_model', '?')}, "
         f"{result['when']}):", "",
         "| threads | particles | ns/particle-step (median of rounds) | by round | projected wall time |",
         "|---|---|---|---|---|"]
    for t, r in result["by_threads"].items():
        L.append(f"| {t} | {r['particles']} | {r['ns_per_particle_step']:.0f} | "
                 f"{', '.join(f'{v:.0f}' for v in r['by_round'])} | {r['projected_hours']:.1f} h |")
    tg = result["target"]
    if tg["met"] is not None:
        L += ["", f"Target ≤ {TARGET_HOURS:g} h with 2 threads: {tg['measured']:.1f} h — "
                  f"{'met' if tg['met'] else 'MISSED'} (without the forcing, which does not exist yet)."]
    return "\n".join(L)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--warmup", type=int, default=100, help="untimed steps before the samples")
    ap.add_argument("--sample-seconds", type=float, default=2.0)
    ap.add_argument("--n", type=int, default=N_SIDE, help=argparse.SUPPRESS)
    ap.add_argument("--out", default="benchmarks/results/projection.json")
    ap.add_argument("--python", default=str(ROOT / ".venv" / "bin" / "python"))
    ap.add_argument("--_worker", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a._worker:
        print(json.dumps(worker(json.loads(a._worker))))
        return 0
    cfg = {"n": a.n, "warmup": a.warmup, "repeats": a.repeats, "sample_seconds": a.sample_seconds}
    rounds = []
    for i in range(a.rounds):
        order = a.threads if i % 2 == 0 else a.threads[::-1]
        rounds.append({str(t): run_worker(a.python, t, cfg) for t in order})
        print(f"round {i}: " + ", ".join(f"{t} threads {r['ns_per_particle_step']:.0f} ns"
                                         for t, r in rounds[-1].items()), file=sys.stderr)
    result = summarise(rounds, a.threads, a.n)
    result.update({"when": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
                   "machine": machine_info(a.python), "solver_source_sha256": solver_source_hash(), "config": cfg,
                   "rounds": rounds})
    out = ROOT / a.out
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1))
    print(markdown(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
