#!/usr/bin/env python
"""Throughput benchmarks of the sphmix solver step, against the naive numba yardstick.

    python benchmarks/bench_step.py [--sizes 100 200 300] [--threads 1 2] [--repeats 7]
                                    [--out benchmarks/results/step.json]

Scene: periodic Taylor-Green, Wendland C2, h/dp = 1.95, Monaghan signal viscosity, no shifting -- the same
kernel, smoothing length and periodicity as the yardstick (``../shared/bench/reference_rates.py`` from the
repository root, run as a subprocess, never imported). For each thread count a fresh worker process runs
with NUMBA_NUM_THREADS set and OPENBLAS_NUM_THREADS = OMP_NUM_THREADS = 1 (--rounds times, alternating), and
measures for N = n^2, after --warmup-steps untimed steps (the start is a perfect lattice, which is cheaper):

* the rate evaluation alone, ``sim._evaluate_full()`` (it refreshes the ghosts itself; it is checked not to
  rebuild the cell list; its outputs are saved and restored), interleaved with the whole step
  ``sim.step(sim.next_dt())``: medians of --repeats samples, as ns per particle-step and pair interactions per
  second (``sim.n_pairs`` per evaluation); also the evaluation on the initial lattice;
* the split of a step (full rate evaluation, density-rate pass, rebuild, integrator, guards, other) by
  wrapping the methods and compiled kernels the step calls with timers;
* the cost of unused features (first round only): the plain periodic step against the same simulation with a
  forcing hook that does nothing and with a zero-motion moving-wall configuration (a translating wall group at
  zero velocity that owns no particles), in interleaved rounds with a plain-again control.

It also runs the yardstick at each thread count (and at 1 thread) before each round and after the last, measures
the JIT compile time cold (empty NUMBA_CACHE_DIR) and warm (same directory again), checks that other processes
left the CPUs alone during each measurement block (redoing disturbed blocks), writes JSON and rewrites the
measured section of benchmarks/README.md (the whole file if it has no markers).

This file is the command line and the orchestration; the parts: _config.py (scene, yardstick, targets),
_machine.py (machine description and load checks), _step_worker.py (what runs in the timed worker processes),
_stats.py (rounds combined into medians, ratios, targets), _readme.py with README_template.md (the README).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the helpers beside this file (benchmarks/ is no package)
from _config import DEFAULT_REF, PARAMS, ROOT, TARGET_N, log  # noqa: E402
from _machine import (IDLE_THRESHOLD, OtherLoad, cpu_busy, loadavg, machine_info,  # noqa: E402
                      solver_source_hash, wait_idle)
from _readme import measured_section, write_readme  # noqa: E402
from _stats import combine_rounds, derive, reference_summary  # noqa: E402


def thread_env(threads, cache_dir):
    env = dict(os.environ)
    env.update({"NUMBA_NUM_THREADS": str(threads), "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
                "MKL_NUM_THREADS": "1", "NUMBA_CACHE_DIR": str(cache_dir)})
    return env


def run_json(cmd, env, timeout, show_stderr=False):
    """Run cmd, return (the last JSON line of its stdout, wall seconds). Its stderr is passed through when
    show_stderr, else kept for the error message."""
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=env, cwd=ROOT, stdout=subprocess.PIPE, stderr=None if show_stderr else subprocess.PIPE,
                       text=True, timeout=timeout)
    wall = time.perf_counter() - t0
    err = p.stderr or ""
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd[:3]))} failed ({p.returncode}):\n{err[-3000:]}")
    lines = [ln for ln in p.stdout.splitlines() if ln.strip().startswith("{")]
    if not lines:
        raise RuntimeError(f"no JSON from {' '.join(map(str, cmd[:3]))}:\n{p.stdout[-2000:]}\n{err[-2000:]}")
    return json.loads(lines[-1]), wall


def run_reference(python, ref, n, threads, cache_dir, a):
    env = thread_env(threads, cache_dir)
    tries = []
    for attempt in range(a.retries + 1):
        if a.wait_idle > 0:
            wait_idle(a.wait_idle)
        with OtherLoad(children=True) as ol:
            res, wall = run_json([python, str(ref), "--n", str(n)], env, timeout=1800)
        tries.append(ol.other)
        if ol.other is None or ol.other <= a.max_other:
            break
        log(f"  reference ({threads} thread(s)): other processes used {100 * ol.other:.0f}% of the CPUs meanwhile; "
            f"{'retrying' if attempt < a.retries else 'giving up, kept'}")
    res["process_wall_seconds"] = wall
    res["other_cpu_fraction"] = tries[-1]
    res["other_cpu_fraction_tries"] = tries
    if res.get("threads") != threads:
        raise RuntimeError(f"reference ran with {res.get('threads')} threads, expected {threads}")
    return res


def measure_jit(python, threads, n, cache_dir=None):
    """Import-to-first-step time of a fresh process with an empty NUMBA_CACHE_DIR (cold), then again with the
    directory it filled (warm). With cache_dir given (smoke tests only), both runs use that directory instead."""
    def timed(env):
        with OtherLoad(children=True) as ol:
            res, wall = run_json([python, str(Path(__file__).resolve()), "--_jit", json.dumps({"n": n})], env,
                                 timeout=3600)
        res["process_wall_seconds"] = wall
        res["other_cpu_fraction"] = ol.other
        return res

    with tempfile.TemporaryDirectory(prefix="sphmix-jit-") as tmp:
        d = cache_dir or tmp
        env = thread_env(threads, d)
        cold = timed(env)
        entries = sum(1 for _ in Path(d).rglob("*.nbi"))
        warm = timed(env)
    return {"n": n, "threads": threads, "cold": cold, "warm": warm, "compiled_cache_entries": entries}


# ----------------------------------------------------------------------------------------------- main
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 200, 300], help="particles per side")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="numba thread counts")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--out", default="benchmarks/results/step.json", help="JSON output (relative to the repo root)")
    ap.add_argument("--reference", default=DEFAULT_REF, help="yardstick script, relative to the repository root")
    ap.add_argument("--ref-n", type=int, default=TARGET_N, help="yardstick particles per side")
    ap.add_argument("--jit-n", type=int, default=50, help="particles per side of the JIT-time run")
    ap.add_argument("--python", default=None, help="interpreter for the subprocesses (default: .venv/bin/python)")
    ap.add_argument("--cache-dir", default="benchmarks/results/numba_cache",
                    help="NUMBA_CACHE_DIR of the timing processes (relative to the repo root)")
    ap.add_argument("--readme", default="benchmarks/README.md")
    ap.add_argument("--no-readme", action="store_true")
    ap.add_argument("--wait-idle", type=float, default=0.0, metavar="SECONDS",
                    help="before each measurement, wait up to this long for the machine to go idle (0 = no wait)")
    ap.add_argument("--rounds", type=int, default=3,
                    help="fresh workers per thread count, alternating; figures are medians over rounds (the "
                         "unused-features comparison runs in the first round only)")
    ap.add_argument("--warmup-steps", type=int, default=150,
                    help="steps taken after the build before anything is timed (the start is a perfect lattice)")
    ap.add_argument("--max-other", type=float, default=0.10,
                    help="redo a measurement block if other processes took more than this share of the CPUs")
    ap.add_argument("--retries", type=int, default=3, help="redos of a disturbed measurement block")
    ap.add_argument("--from-json", metavar="JSON", help="only rewrite the README from an earlier run's JSON")
    # a smoke test of the whole pipeline (tests/benchmarks): samples 10x shorter, idle checks over 0.2 s instead of
    # 2 s, and the JIT "cold" run reuses the workers' cache; the figures mean nothing
    ap.add_argument("--_smoke", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--_worker", help=argparse.SUPPRESS)
    ap.add_argument("--_jit", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)

    if a._worker:
        from _step_worker import worker

        print(json.dumps(worker(json.loads(a._worker))))
        return 0
    if a._jit:
        from _step_worker import jit_child

        print(json.dumps(jit_child(json.loads(a._jit))))
        return 0

    if a.from_json:
        result = json.loads((ROOT / a.from_json).read_text())
        write_readme(ROOT / a.readme, result)
        log(f"wrote {ROOT / a.readme}")
        return 0

    venv_py = ROOT / ".venv" / "bin" / "python"
    python = a.python or (str(venv_py) if venv_py.exists() else sys.executable)
    ref = (ROOT / a.reference).resolve()
    if not ref.is_file():
        ap.error(f"reference script {ref} not found (--reference)")
    cache_dir = (ROOT / a.cache_dir).resolve()
    cache_dir.mkdir(parents=True, exist_ok=True)
    out = ROOT / a.out
    threads = list(dict.fromkeys(a.threads))
    ref_threads = sorted(set(threads) | {1})
    me = str(Path(__file__).resolve())

    result = {"config": {"sizes": a.sizes, "threads": threads, "repeats": a.repeats, "params": PARAMS,
                         "reference": str(ref), "ref_n": a.ref_n, "warmup_steps": a.warmup_steps, "rounds": a.rounds,
                         "max_other": a.max_other, "retries": a.retries, "wait_idle": a.wait_idle},
              "machine": machine_info(python), "load": {"start": loadavg()}}
    if a._smoke:
        result["config"]["smoke"] = True
    busy_log = result["load"]["cpu_busy_before"] = {}

    def settle(label):
        b = wait_idle(a.wait_idle) if a.wait_idle > 0 else cpu_busy(0.2 if a._smoke else 2.0)
        busy_log[label] = b
        if b is not None and b > IDLE_THRESHOLD:
            log(f"warning: the machine is {100 * b:.0f}% busy before '{label}' -- other work will skew the timings")

    runs = {str(t): [] for t in ref_threads}

    def reference_pass(label):
        for t in ref_threads:
            settle(f"reference {label}, {t} thread(s)")
            log(f"[{label}] reference, {t} thread(s)")
            runs[str(t)].append(run_reference(python, ref, a.ref_n, t, cache_dir, a))

    start_hash = solver_source_hash()
    result["solver_source_sha256_at_start"] = start_hash
    by_round = []
    for rd in range(a.rounds):
        reference_pass(f"round {rd + 1}")
        got = {}
        for t in threads:
            settle(f"round {rd + 1}, worker, {t} thread(s)")
            log(f"round {rd + 1} of {a.rounds}: worker, {t} thread(s), sizes {a.sizes}")
            cfg = json.dumps({"sizes": a.sizes, "repeats": a.repeats, "warmup_steps": a.warmup_steps,
                              "wait_idle": a.wait_idle, "max_other": a.max_other, "retries": a.retries,
                              "features": rd == 0, "sample_scale": 0.1 if a._smoke else 1.0,
                              "min_sample_steps": 1 if a._smoke else 16})
            w, wall = run_json([python, me, "--_worker", cfg], thread_env(t, cache_dir), timeout=7200,
                               show_stderr=True)
            w["process_wall_seconds"] = wall
            if w["numba_threads"] != t:
                raise RuntimeError(f"worker ran with {w['numba_threads']} threads, expected {t}")
            if w["solver_source_sha256"] != start_hash:
                raise RuntimeError("the solver's sources changed while the benchmark ran (a worker imported "
                                   "different code than was there at the start); nothing written -- run it again")
            got[t] = w
        by_round.append(got)
    result["workers"] = [combine_rounds([r[t] for r in by_round]) for t in threads]
    hashes = {r[t]["solver_source_sha256"] for r in by_round for t in threads}
    result["solver_source_sha256"] = sorted(hashes)
    if len(hashes) > 1:
        log("warning: the solver's sources changed between the workers; the thread counts ran different code")
    reference_pass("after the workers")
    result["reference"] = reference_summary(runs, a.ref_n)

    jt = threads[0]
    settle("jit")
    log(f"JIT cold/warm, {jt} thread(s)")
    result["jit"] = measure_jit(python, jt, a.jit_n, cache_dir if a._smoke else None)
    result["load"]["end"] = loadavg()

    derive(result)
    result["out"] = a.out
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1) + "\n")
    log(f"wrote {out}")
    if not a.no_readme:
        write_readme(ROOT / a.readme, result)
        log(f"wrote {ROOT / a.readme}")
    print(measured_section(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
