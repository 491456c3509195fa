"""Cost of a shifted step: the shift's kernel-sum passes fused into the continuity passes (Simulation.shift_fused,
two walks of the neighbour list per step for D and the shift's K) against the separate passes (four walks), in the
same process, alternating, so the ratio is free of the machine's drift. Also the same scene without shifting.

    PYTHONPATH=. .venv/bin/python benchmarks/bench_shift.py [--n 120] [--threads 1] [--out JSON]

Scene: decaying_box with its sphmix preset (Wendland C2, Morris, shifting 17, constant h). The two shifted runs
give the same particles bit for bit (tests/solver/test_shifting_consistency.py); only the time differs.
"""
import argparse
import json
import statistics
import time

import numba


def build(n, shifting=True, fused=True):
    import solver

    over = {"n": n, "method": "sphmix", "checkpoint_interval": 0}
    if not shifting:
        over["shifting"] = 0.0
    sim = solver.build("decaying_box", over)
    sim.shift_fused = fused and sim.shift_fused
    return sim


def ms_per_step(sim, steps):
    t0 = time.perf_counter()
    for _ in range(steps):
        sim.step(sim.next_dt())
    return (time.perf_counter() - t0) / steps * 1e3


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=120)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--out", default=None, help="write the result as JSON here (else print only)")
    a = ap.parse_args()
    numba.set_num_threads(a.threads)
    sims = {"fused": build(a.n), "separate": build(a.n, fused=False), "no_shift": build(a.n, shifting=False)}
    for s in sims.values():  # compile and leave the start-up transient
        ms_per_step(s, 20)
    samples = {k: [] for k in sims}
    for _ in range(a.repeats):
        for k, s in sims.items():
            samples[k].append(ms_per_step(s, a.steps))
    med = {k: statistics.median(v) for k, v in samples.items()}
    out = {"scene": "decaying_box", "n": a.n, "threads": a.threads, "repeats": a.repeats, "steps": a.steps,
           "ms_per_step_median": med, "samples_ms": samples,
           "fused_over_separate": med["fused"] / med["separate"],
           "fused_over_no_shift": med["fused"] / med["no_shift"]}
    text = json.dumps(out, indent=1)
    print(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
