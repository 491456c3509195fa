#!/usr/bin/env python
"""Projected wall time of the forced-turbulence chapter's main run on this machine, from measured step costs.

    python benchmarks/bench_projection.py [--threads 1 2] [--rounds 3] [--repeats 5]
                                          [--out benchmarks/results/projection.json]

The main run (thesis Ch. 6; benchmarks/README.md): the `forced_box` scene, 300² fluid particles in the box
[-1, 1]² inside 4 layers of wall particles (308² = 94,864 particles), method thesis, Wendland C2, h = 1.95 dp,
Monaghan's signal viscosity (2.5.18) with nu = 5e-4, v_m = 2, the fixed step dt = h / (25 v_m) = 2.60e-4, Lilly's
forcing (A = 6, tau = 0.01683, 7 <= |k| <= 9, 108 modes), to t = 375: 1.44 million steps. The run starts from
rest; the timed state is given the velocity the thesis' steady state has (the divergence-free Chebyshev field of
Ch. 5 scaled to the RMS speed U = 0.79 of Section 6.1.2), so the neighbour-list rebuilds come as often as they
will in the long run. Samples alternate between the forced step and the same step with the forcing switched off
(in the same process), which gives the forcing's share. Projected hours = steps x particles x (ns per
particle-step, forced) / 3.6e12, per thread count.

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
V_M = 2.0  # the forcing's velocity scale (Section 6.1.3)
U_STEADY = 0.79  # RMS speed of the thesis' statistically steady state (Section 6.1.2)
T_END = 375.0
FORCING_TARGET = 1.15  # the forcing adds at most 15 % to a step at 300^2
TARGET_HOURS = 12.0  # with 2 threads


def main_run_dt(n=N_SIDE):
    """dt = h / (25 v_m), h = 1.95 dp, dp = 2 / n (Section 6.3)."""
    return H_OVER_DP * 2.0 / n / (25.0 * V_M)


def scene_overrides(n=N_SIDE):
    return {"n": n, "method": "thesis", "kernel": "wendland_c2", "h_over_dp": H_OVER_DP,
            "viscosity": "monaghan_signal", "nu": 5e-4, "dt_factor": 25.0, "boundary": "walls"}


def steady_velocity(sim, n):
    """The Ch. 5 divergence-free field at RMS speed U_STEADY on the fluid (ids 0..n^2-1 are the lattice)."""
    import numpy as np
    from solver.scenes.decaying_box import initial_velocity

    _, _, u, v = initial_velocity(n, 65, 0)
    k = sim.n_real
    fluid = sim.kind[:k] == 0
    ids = sim.id[:k][fluid]
    sim.u[:k][fluid] = U_STEADY * u[ids]
    sim.v[:k][fluid] = U_STEADY * v[ids]
    assert np.isclose(np.sqrt(np.mean(sim.u[:k][fluid] ** 2 + sim.v[:k][fluid] ** 2)), U_STEADY)


def worker(cfg):
    sys.path.insert(0, str(ROOT))
    import numba
    import solver

    sim = solver.build("forced_box", scene_overrides(cfg["n"]))
    steady_velocity(sim, cfg["n"])
    forcing = sim.forcing
    N = sim.n_real
    for _ in range(cfg["warmup"]):
        sim.step(sim.next_dt())
    samples = {"forced": [], "unforced": []}
    for r in range(cfg["repeats"]):
        for name in (("forced", "unforced") if r % 2 == 0 else ("unforced", "forced")):
            sim.forcing = forcing if name == "forced" else None
            k, t0 = 0, time.perf_counter()
            while True:
                sim.step(sim.next_dt())
                k += 1
                t = time.perf_counter() - t0
                if t >= cfg["sample_seconds"]:
                    break
            samples[name].append(1e9 * t / (k * N))
    sim.forcing = forcing
    d = sim.diagnostics()
    ratios = [a / b for a, b in zip(samples["forced"], samples["unforced"])]
    return {"numba_threads": numba.get_num_threads(), "particles": N, "fluid": sim.n_fluid,
            "pairs_per_particle": sim.n_pairs / N, "dt": sim.last_dt, "steps_taken": sim.n_steps,
            "energy_residual_over_kinetic": d["energy_residual"] / max(d["kinetic_energy"], 1e-300),
            "ns_per_particle_step_samples": samples["forced"], "ns_per_particle_step": statistics.median(samples["forced"]),
            "unforced_ns_per_particle_step_samples": samples["unforced"],
            "unforced_ns_per_particle_step": statistics.median(samples["unforced"]),
            "forcing_ratio_samples": ratios, "forcing_ratio": statistics.median(ratios)}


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
                                     "unforced_ns_per_particle_step": statistics.median(
                                         r["unforced_ns_per_particle_step"] for r in runs),
                                     "forcing_ratio": statistics.median(r["forcing_ratio"] for r in runs),
                                     "particles": N, "projected_hours": hours}
    two = res["by_threads"].get("2")
    res["target"] = {"target": f"<= {TARGET_HOURS} h with 2 threads",
                     "measured": two["projected_hours"] if two else None,
                     "met": (two["projected_hours"] <= TARGET_HOURS) if two else None}
    worst = max(r["forcing_ratio"] for r in res["by_threads"].values())
    res["forcing_target"] = {"target": f"forced / unforced step <= {FORCING_TARGET}", "measured": worst,
                             "met": worst <= FORCING_TARGET}
    return res


def markdown(result):
    m = result["main_run"]
    L = [f"Projected main run (t = {m['t_end']:g}, dt = {m['dt']:.3g}, {m['steps'] / 1e6:.2f} million steps; "
         f"scene and settings in `bench_projection.py`; {result['machine'].get('cpu_model', '?')}, "
         f"{result['when']}):", "",
         "| threads | particles | ns/particle-step, forced (median of rounds) | by round | unforced | "
         "forced / unforced | projected wall time |",
         "|---|---|---|---|---|---|---|"]
    for t, r in result["by_threads"].items():
        L.append(f"| {t} | {r['particles']} | {r['ns_per_particle_step']:.0f} | "
                 f"{', '.join(f'{v:.0f}' for v in r['by_round'])} | {r['unforced_ns_per_particle_step']:.0f} | "
                 f"{r['forcing_ratio']:.3f} | {r['projected_hours']:.1f} h |")
    tg = result["target"]
    if tg["met"] is not None:
        L += ["", f"Target ≤ {TARGET_HOURS:g} h with 2 threads: {tg['measured']:.1f} h — "
                  f"{'met' if tg['met'] else 'MISSED'}."]
    ft = result.get("forcing_target")
    if ft:
        L += ["", f"Forcing cost target {ft['target']}: {ft['measured']:.3f} — {'met' if ft['met'] else 'MISSED'}."]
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
