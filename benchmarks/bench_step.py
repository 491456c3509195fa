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
"""
import argparse
import datetime
import json
import math
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
DEFAULT_REF = "../shared/bench/reference_rates.py"  # relative to the repository root
PARAMS = {"kernel": "wendland_c2", "h_over_dp": 1.95, "viscosity": "monaghan_signal", "shifting": 0}
TARGET_STEP_RATIO = 0.6  # whole step at 300^2, 1 thread: <= 0.6x the yardstick's ns per particle (issue 3)
TARGET_SPEEDUP = 1.8  # 2 threads >= 1.8x faster than 1
TARGET_N = 300
README_BEGIN = "<!-- BEGIN MEASURED (written by bench_step.py; edits between these markers are lost) -->"
README_END = "<!-- END MEASURED -->"


def log(*a):
    print(*a, file=sys.stderr, flush=True)


# =====================================================================================================
# machine load
# =====================================================================================================
def _proc_stat():
    """(total, idle) jiffies of all CPUs."""
    f = [int(v) for v in Path("/proc/stat").read_text().splitlines()[0].split()[1:]]
    return sum(f[:8]), f[3] + (f[4] if len(f) > 4 else 0)


def cpu_busy(window=2.0):
    """Fraction of all CPUs busy over `window` seconds (from /proc/stat), or None."""
    try:
        t0, i0 = _proc_stat()
        time.sleep(window)
        t1, i1 = _proc_stat()
    except (OSError, ValueError, IndexError):
        return None
    return 1.0 - (i1 - i0) / max(t1 - t0, 1)


def wait_idle(max_wait, threshold=0.15):
    """Wait (up to max_wait seconds) until the machine is idle; returns the last busy fraction."""
    t0 = time.time()
    busy = cpu_busy()
    while busy is not None and busy > threshold and time.time() - t0 < max_wait:
        log(f"machine {100 * busy:.0f}% busy; waiting for it to go idle ({time.time() - t0:.0f} of {max_wait:.0f} s)")
        time.sleep(10)
        busy = cpu_busy()
    return busy


class OtherLoad:
    """Share of the machine's CPU time that other processes used during a block: all busy CPU time from
    /proc/stat minus this process's own (or, with children=True, its finished children's) CPU time."""

    def __init__(self, children=False):
        self.children = children
        self.other = None

    def _own(self):
        if self.children:
            r = resource.getrusage(resource.RUSAGE_CHILDREN)
            return r.ru_utime + r.ru_stime
        return time.process_time()

    def __enter__(self):
        try:
            self.s0 = _proc_stat()
        except (OSError, ValueError, IndexError):
            self.s0 = None
        self.c0 = self._own()
        self.t0 = time.perf_counter()
        return self

    def __exit__(self, *exc):
        wall = time.perf_counter() - self.t0
        own = self._own() - self.c0
        if self.s0 is None or wall < 0.2:  # /proc/stat counts in 10 ms ticks: too short to tell
            return False
        s1 = _proc_stat()
        tick = os.sysconf("SC_CLK_TCK")
        busy = ((s1[0] - self.s0[0]) - (s1[1] - self.s0[1])) / tick
        self.other = min(1.0, max(0.0, (busy - own) / (wall * (os.cpu_count() or 1))))
        return False


# =====================================================================================================
# worker: runs inside a fresh process with the thread environment already set
# =====================================================================================================
class _Profiler:
    """Exclusive wall time per call path (names joined by '/'), for wrapped callables."""

    def __init__(self):
        self.excl = {}
        self.calls = {}
        self._names = []
        self._child = []

    def wrap(self, name, fn):
        perf = time.perf_counter

        def timed(*a, **kw):
            self._names.append(name)
            self._child.append(0.0)
            t0 = perf()
            try:
                return fn(*a, **kw)
            finally:
                dt = perf() - t0
                child = self._child.pop()
                key = "/".join(self._names)
                self._names.pop()
                self.excl[key] = self.excl.get(key, 0.0) + dt - child
                self.calls[key] = self.calls.get(key, 0) + 1
                if self._child:
                    self._child[-1] += dt
        return timed


INTEGRATOR = ("first_half", "second_half", "add_half_rate", "shift_particles")
GUARDS = ("guard_scan", "check_guards")


def _category(path):
    parts = path.split("/")
    if "_rebuild" in parts:
        return "rebuild"
    if "_evaluate_full" in parts:
        return "full_rates_eval"
    if "_evaluate_density_rate" in parts:
        return "density_rate_pass"
    if parts[-1] in INTEGRATOR:
        return "integrator"
    if parts[-1] in GUARDS:
        return "guards"
    return "other"


def _profile_steps(sim, n_steps):
    """Run n_steps real steps with the methods and kernels of the step wrapped by timers.
    Returns per-step mean seconds per call path and per category."""
    import solver.rates as R
    import solver.simulation as S

    prof = _Profiler()
    module_patches = [(S, name) for name in INTEGRATOR + ("guard_scan", "eos_fields", "fluid_power", "wrap_periodic")]
    module_patches += [(R, "full_rates"), (R, "density_rate")]
    saved = [(mod, name, getattr(mod, name)) for mod, name in module_patches]
    inst = [(sim, m) for m in ("step", "next_dt", "_evaluate_full", "_evaluate_density_rate", "_rebuild",
                               "_reorder", "_refresh_ghosts", "_needs_rebuild", "check_guards")]
    inst += [(sim.cells, "sort_order"), (sim.cells, "build"), (sim.nlist, "build"), (sim.domain, "build_halo"),
             (sim.domain, "update")]
    try:
        for mod, name, fn in saved:
            setattr(mod, name, prof.wrap(name, fn))
        for obj, name in inst:
            setattr(obj, name, prof.wrap(name, getattr(obj, name)))
        sim.step(sim.next_dt())  # one profiled warm-up step, discarded
        prof.excl.clear()
        prof.calls.clear()
        for _ in range(n_steps):
            sim.step(sim.next_dt())
    finally:
        for mod, name, fn in saved:
            setattr(mod, name, fn)
        for obj, name in inst:
            try:
                delattr(obj, name)
            except AttributeError:
                pass
    paths = {k: v / n_steps for k, v in sorted(prof.excl.items(), key=lambda kv: -kv[1])}
    cats = {c: 0.0 for c in ("full_rates_eval", "density_rate_pass", "rebuild", "integrator", "guards", "other")}
    for k, v in paths.items():
        cats[_category(k)] += v
    return {"seconds_per_step": cats, "total_seconds_per_step": sum(cats.values()), "paths_seconds_per_step": paths,
            "calls_per_step": {k: v / n_steps for k, v in prof.calls.items()}, "profiled_steps": n_steps}


def _feature_overhead(sim, rounds, cfg, min_sample=0.2):
    """Step time of the plain periodic run against the same simulation with a do-nothing forcing hook, with a
    zero-motion moving-wall configuration, and with both; plus a second plain sample per round as a control of
    the noise. Rounds are interleaved with a rotating order; each variant's ratio is the median over rounds of
    its time over the same round's plain time."""
    from solver.scenes.base import WallMotion

    plain_forcing = sim.forcing
    plain_groups = list(sim.moving_groups)
    n_motions = len(sim.setup.wall_motions)

    def noop(s):
        return 0.0

    def configure(name):
        sim.forcing = noop if name in ("forcing_noop", "forcing_and_zero_motion") else plain_forcing
        del sim.setup.wall_motions[n_motions:]
        sim.moving_groups = list(plain_groups)
        if name in ("zero_motion", "forcing_and_zero_motion"):
            # a translating wall group at zero velocity that owns no particle: the wall-placement code runs
            sim.setup.wall_motions.append(WallMotion(kind="translate", velocity=(0.0, 0.0)))
            sim.moving_groups.append(n_motions)

    variants = ["plain", "forcing_noop", "zero_motion", "forcing_and_zero_motion", "plain_control"]
    configure("plain")
    k = _calls_per_sample(lambda: sim.step(sim.next_dt()), min_sample)
    samples = {v: [] for v in variants}
    kept_other, dropped = [], 0
    disturbed = []  # (other share, {variant: seconds}) of dropped rounds, used only if no round is clean
    r = 0
    try:
        while len(samples["plain"]) < rounds and r < 3 * rounds:
            # a round whose time other processes disturbed (share > max_other) is dropped and done again
            if cfg["wait_idle"] > 0 and dropped:
                wait_idle(cfg["wait_idle"])
            got = {}
            with OtherLoad() as ol:
                for i in range(len(variants)):
                    name = variants[(i + r) % len(variants)]
                    configure(name)
                    sim.step(sim.next_dt())  # untimed step after the switch
                    t0 = time.perf_counter()
                    for _ in range(k):
                        sim.step(sim.next_dt())
                    got[name] = (time.perf_counter() - t0) / k
            r += 1
            k_used = k
            k = max(k, int(math.ceil(min_sample / max(min(got.values()), 1e-6))))  # if the first guess was short
            if ol.other is not None and ol.other > cfg["max_other"]:
                dropped += 1
                disturbed.append((ol.other, got))
                continue
            kept_other.append(ol.other)
            for name, t in got.items():
                samples[name].append(t)
    finally:
        configure("plain")
    if not samples["plain"]:  # nothing clean: keep the disturbed rounds, and say how disturbed they were
        for other, got in disturbed:
            kept_other.append(other)
            for name, t in got.items():
                samples[name].append(t)
    med = {v: statistics.median(x) for v, x in samples.items()}
    ratios = {v: statistics.median(x / p for x, p in zip(samples[v], samples["plain"])) for v in variants}
    known = [o for o in kept_other if o is not None]
    return {"median_step_seconds": med, "ratio_to_plain": ratios, "rounds": len(samples["plain"]),
            "rounds_dropped_as_disturbed": dropped, "steps_per_sample": k_used, "samples": samples,
            "other_cpu_fraction_self": max(known) if known else None,
            "zero_motion_config": "WallMotion(kind='translate', velocity=(0, 0)) appended to setup.wall_motions "
                                  "and its group index to sim.moving_groups; the group owns no particles"}


RATE_ARRAYS = ("ax", "ay", "drho", "avx", "avy", "gcx", "gcy")


def _measured(label, fn, cfg):
    """Run fn() (a measurement block) and record the CPU share other processes took meanwhile; redo the block
    (after waiting for the machine to go idle, if asked) while that share exceeds cfg['max_other']."""
    tries = []
    for attempt in range(cfg["retries"] + 1):
        if cfg["wait_idle"] > 0:
            wait_idle(cfg["wait_idle"])
        with OtherLoad() as ol:
            res = fn()
        other = res.pop("other_cpu_fraction_self", ol.other)  # a block that checks itself says so
        tries.append(other)
        if other is None or other <= cfg["max_other"]:
            break
        log(f"  {label}: other processes used {100 * other:.0f}% of the CPUs meanwhile; "
            f"{'retrying' if attempt < cfg['retries'] else 'giving up, kept'}")
    res["other_cpu_fraction"] = tries[-1]
    res["other_cpu_fraction_tries"] = tries
    return res


def _calls_per_sample(fn, min_sample):
    """How many calls of fn make a sample of at least min_sample seconds (from the fastest of 3 calls)."""
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return max(1, int(math.ceil(min_sample / max(best, 1e-6))))


class _EvalTimer:
    """Times sim._evaluate_full() at the current state without disturbing the run: the rate arrays and n_pairs
    are saved before and restored after; a counting wrapper on sim._rebuild checks that it never rebuilds."""

    def __init__(self, sim):
        import numpy as np

        self.sim = sim
        self.saved = {k: np.empty_like(getattr(sim, k)) for k in RATE_ARRAYS}
        self.rebuilds = 0
        self._orig = sim._rebuild

    def _counting_rebuild(self):
        self.rebuilds += 1
        self._orig()

    def block(self, k):
        """Seconds per call of k back-to-back evaluations, and the pair count."""
        sim = self.sim
        for name in RATE_ARRAYS:
            self.saved[name][:] = getattr(sim, name)
        n_pairs = sim.n_pairs
        sim._rebuild = self._counting_rebuild
        try:
            t0 = time.perf_counter()
            for _ in range(k):
                sim._evaluate_full()
            dt = time.perf_counter() - t0
            pairs = sim.n_pairs
        finally:
            del sim._rebuild
            for name in RATE_ARRAYS:
                getattr(sim, name)[:] = self.saved[name]
            sim.n_pairs = n_pairs
        if self.rebuilds:
            raise RuntimeError(f"_evaluate_full rebuilt the cell list {self.rebuilds} times")
        return dt / k, pairs


def _time_step_and_eval(sim, repeats, min_sample=0.05, step_sample=1.0):
    """Interleaved samples of the whole step and of the rate evaluation alone at the state the step left
    (median of `repeats` each). A step sample lasts >= step_sample seconds, so that it spans several
    neighbour-list rebuilds (one every few steps) and gives their amortised cost."""
    N = sim.n_real
    ev = _EvalTimer(sim)
    rebuilds = {"n": 0}
    orig_build = sim.nlist.build  # (sim._rebuild is wrapped and unwrapped by the eval timer)

    def counting_build(*a):
        rebuilds["n"] += 1
        orig_build(*a)

    def one_step():
        sim.step(sim.next_dt())

    k_step = _calls_per_sample(one_step, step_sample)
    sim.nlist.build = counting_build
    k_eval = max(1, int(math.ceil(min_sample / max(min(ev.block(1)[0] for _ in range(3)), 1e-6))))
    s_step, s_eval, p_step, p_eval = [], [], [], []
    wall = {"step": 0.0, "eval": 0.0}
    cpu = {"step": 0.0, "eval": 0.0}
    for _ in range(repeats):
        c0 = time.process_time()
        t0 = time.perf_counter()
        for _ in range(k_step):
            one_step()
        dt = time.perf_counter() - t0
        cpu["step"] += time.process_time() - c0
        wall["step"] += dt
        s_step.append(dt / k_step)
        p_step.append(sim.n_pairs)
        c0 = time.process_time()
        te, pairs = ev.block(k_eval)
        cpu["eval"] += time.process_time() - c0
        wall["eval"] += te * k_eval
        s_eval.append(te)
        p_eval.append(pairs)
    del sim.nlist.build
    t_eval = statistics.median(s_eval)
    t_step = statistics.median(s_step)
    pe = statistics.median(p_eval)
    ps = statistics.median(p_step)

    def trend(x):  # last third over first third of the samples (1 = flat)
        m = max(1, len(x) // 3)
        return statistics.median(x[-m:]) / statistics.median(x[:m])
    return {
        "eval": {"seconds": t_eval, "samples": s_eval, "calls_per_sample": k_eval,
                 "cpu_per_wall": cpu["eval"] / wall["eval"], "ns_per_particle": 1e9 * t_eval / N, "pairs": pe,
                 "pairs_samples": p_eval, "pairs_per_particle": pe / N, "pairs_per_second": pe / t_eval,
                 "rebuilds_during_timing": ev.rebuilds, "trend_last_over_first": trend(s_eval)},
        "step": {"seconds": t_step, "samples": s_step, "steps_per_sample": k_step,
                 "cpu_per_wall": cpu["step"] / wall["step"], "ns_per_particle_step": 1e9 * t_step / N,
                 "pairs": ps, "pairs_per_particle": ps / N, "pairs_per_second": ps / t_step, "dt": sim.last_dt,
                 "rebuilds_per_step": rebuilds["n"] / (repeats * k_step),
                 "mean_ns_per_particle_step": 1e9 * wall["step"] / (repeats * k_step * N),
                 "dt_limiter": sim.dt_limiter, "trend_last_over_first": trend(s_step)},
        "first_step_number": sim.n_steps - repeats * k_step + 1, "last_step_number": sim.n_steps}


def _eval_initial(sim, repeats):
    """The rate evaluation on the initial (perfect) lattice, before any step: best of `repeats` calls."""
    ev = _EvalTimer(sim)
    ts = []
    t0 = time.perf_counter()
    while len(ts) < max(3, repeats) or time.perf_counter() - t0 < 0.5:  # long enough for the load check
        ts.append(ev.block(1))
    t = min(x[0] for x in ts)
    return {"seconds": t, "ns_per_particle": 1e9 * t / sim.n_real, "pairs_per_particle": ts[0][1] / sim.n_real}


def solver_source_hash():
    """sha256 over the solver's Python sources (what a worker actually imported, if nobody edits mid-run)."""
    import hashlib

    h = hashlib.sha256()
    for f in sorted((ROOT / "solver").rglob("*.py")):
        h.update(str(f.relative_to(ROOT)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def worker(cfg):
    import numba
    import numpy as np

    sys.path.insert(0, str(ROOT))
    import solver

    out = {"threads_env": os.environ.get("NUMBA_NUM_THREADS"), "numba_threads": numba.get_num_threads(),
           "numba": numba.__version__, "numpy": np.__version__, "python": platform.python_version(),
           "solver_file": solver.__file__, "solver_source_sha256": solver_source_hash(), "sizes": []}
    repeats = cfg["repeats"]
    tag = f"[worker t={out['numba_threads']}]"
    for n in cfg["sizes"]:
        log(f"{tag} n={n}: build, {cfg['warmup_steps']} warm-up steps")
        sim = solver.build("taylor_green", dict(PARAMS, nx=n))
        N = sim.n_real
        res = {"n": n, "N": N, "n_ghost": sim.n_ghost, "h_over_dp": sim.h / sim.dp,
               "warmup_steps": cfg["warmup_steps"]}
        sim._evaluate_full()  # compiles/loads everything the evaluation needs; outputs unchanged (same state)
        res["eval_initial_lattice"] = _measured(f"n={n} eval at step 0", lambda: _eval_initial(sim, repeats), cfg)
        for _ in range(cfg["warmup_steps"]):
            sim.step(sim.next_dt())

        log(f"{tag} n={n}: step and rate evaluation")
        res.update(_measured(f"n={n} step/eval", lambda: _time_step_and_eval(sim, repeats), cfg))
        log(f"{tag} n={n}: split")
        n_prof = max(repeats, 5, int(math.ceil(2.0 / res["step"]["seconds"])))  # several rebuild periods
        res["split"] = _measured(f"n={n} split", lambda: _profile_steps(sim, n_prof), cfg)
        if cfg.get("features", True):
            log(f"{tag} n={n}: unused features")
            res["features"] = _measured(f"n={n} features", lambda: _feature_overhead(sim, 2 * repeats, cfg), cfg)
        res["steps_taken"] = sim.n_steps
        res["time_reached"] = sim.time
        out["sizes"].append(res)
    out["threading_layer"] = numba.threading_layer()
    return out


def jit_child(cfg):
    """Time from import to the end of the first step (run with NUMBA_CACHE_DIR set by the parent)."""
    t0 = time.perf_counter()
    sys.path.insert(0, str(ROOT))
    import solver  # noqa: F401
    import solver.simulation  # noqa: F401  (imports numba and compiles nothing yet)
    t_import = time.perf_counter()
    sim = solver.build("taylor_green", dict(PARAMS, nx=cfg["n"]))
    t_build = time.perf_counter()
    sim.step(sim.next_dt())
    t_step = time.perf_counter()
    return {"import_seconds": t_import - t0, "build_seconds": t_build - t_import,
            "first_step_seconds": t_step - t_build, "import_to_first_step_end_seconds": t_step - t0}


# =====================================================================================================
# parent
# =====================================================================================================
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


def machine_info(python):
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass

    def git(*a):
        try:
            return subprocess.run(["git", *a], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                  text=True, timeout=30).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    vers = subprocess.run([python, "-c", "import numba, numpy, platform; print(numba.__version__, "
                           "numpy.__version__, platform.python_version())"], stdout=subprocess.PIPE, text=True,
                          timeout=300).stdout.split()
    return {"cpu_model": cpu, "logical_cpus": os.cpu_count(), "platform": platform.platform(),
            "python": vers[2] if len(vers) > 2 else "", "numba": vers[0] if vers else "",
            "numpy": vers[1] if len(vers) > 1 else "", "python_executable": python,
            "git_commit": git("rev-parse", "HEAD"), "git_solver_dirty": bool(git("status", "--porcelain", "--", "solver")),
            "git_tree_dirty": bool(git("status", "--porcelain")),
            "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")}


def loadavg():
    try:
        f = Path("/proc/loadavg").read_text().split()
        return {"1min": float(f[0]), "5min": float(f[1]), "running": f[3]}
    except OSError:
        return None


def combine_rounds(ws):
    """One worker entry per thread count from its rounds: eval and step times, pairs and the split are medians
    over rounds; everything else (the step-0 evaluation, the feature comparison) is the first round's. Every
    round's own figures stay under sizes[i]['rounds']."""
    base = json.loads(json.dumps(ws[0]))
    base["process_wall_seconds"] = [w["process_wall_seconds"] for w in ws]
    base["solver_source_sha256"] = sorted({w["solver_source_sha256"] for w in ws})[0]
    med = statistics.median
    for i, s in enumerate(base["sizes"]):
        rs = [w["sizes"][i] for w in ws]
        N = s["N"]
        s["rounds"] = [{"eval_ns_per_particle": r["eval"]["ns_per_particle"],
                        "step_ns_per_particle_step": r["step"]["ns_per_particle_step"],
                        "split_total_ns_per_particle": 1e9 * r["split"]["total_seconds_per_step"] / N,
                        "other_cpu_fraction": r["other_cpu_fraction"], "steps_timed": [r["first_step_number"],
                                                                                        r["last_step_number"]]}
                       for r in rs]
        for key in ("eval", "step"):
            t = med(r[key]["seconds"] for r in rs)
            pairs = med(r[key]["pairs"] for r in rs)
            s[key]["seconds"] = t
            s[key]["pairs"] = pairs
            s[key]["pairs_per_particle"] = pairs / N
            s[key]["pairs_per_second"] = pairs / t
            s[key]["cpu_per_wall"] = med(r[key]["cpu_per_wall"] for r in rs)
            s[key]["samples"] = [r[key]["samples"] for r in rs]
        if all("rebuilds_per_step" in r["step"] for r in rs):
            s["step"]["rebuilds_per_step"] = med(r["step"]["rebuilds_per_step"] for r in rs)
        s["eval"]["ns_per_particle"] = 1e9 * s["eval"]["seconds"] / N
        s["step"]["ns_per_particle_step"] = 1e9 * s["step"]["seconds"] / N
        cats = {c: med(r["split"]["seconds_per_step"][c] for r in rs) for c in s["split"]["seconds_per_step"]}
        s["split"]["seconds_per_step"] = cats
        s["split"]["total_seconds_per_step"] = sum(cats.values())
        s["split"]["note"] = "categories are medians over rounds; paths_seconds_per_step is the first round's"
        s["other_cpu_fraction"] = max((r["other_cpu_fraction"] for r in rs if r["other_cpu_fraction"] is not None),
                                      default=None)
    return base


def derive(result):
    """Ratios to the yardstick and the targets."""
    ref = result["reference"]["ns_per_particle"]  # {threads: ns}
    by_t = {w["numba_threads"]: w for w in result["workers"]}
    rows = []
    for t, w in sorted(by_t.items()):
        for s in w["sizes"]:
            n = s["n"]
            base = by_t.get(1)
            base_s = next((b for b in base["sizes"] if b["n"] == n), None) if base else None
            row = {"n": n, "N": s["N"], "threads": t, "pairs_per_particle": s["eval"]["pairs_per_particle"],
                   "eval_ns_per_particle": s["eval"]["ns_per_particle"],
                   "eval_pairs_per_second": s["eval"]["pairs_per_second"],
                   "step_ns_per_particle_step": s["step"]["ns_per_particle_step"],
                   "step_pairs_per_second": s["step"]["pairs_per_second"],
                   "step_cpu_per_wall": s["step"]["cpu_per_wall"],
                   "rebuilds_per_step": s["step"].get("rebuilds_per_step"),
                   "eval_initial_ns_per_particle": s["eval_initial_lattice"]["ns_per_particle"],
                   "steps_timed": [s["first_step_number"], s["last_step_number"]]}
            for key in ("eval_ns_per_particle", "step_ns_per_particle_step"):
                if str(t) in ref:
                    row[key + "_over_ref_same_threads"] = row[key] / ref[str(t)]
                if "1" in ref:
                    row[key + "_over_ref_1_thread"] = row[key] / ref["1"]
            if base_s is not None:
                row["eval_speedup_vs_1_thread"] = base_s["eval"]["seconds"] / s["eval"]["seconds"]
                row["step_speedup_vs_1_thread"] = base_s["step"]["seconds"] / s["step"]["seconds"]
            split = s["split"]["seconds_per_step"]
            tot = s["split"]["total_seconds_per_step"]
            row["split_fraction"] = {k: v / tot for k, v in split.items()}
            row["split_ns_per_particle"] = {k: 1e9 * v / s["N"] for k, v in split.items()}
            row["feature_ratio_to_plain"] = s["features"]["ratio_to_plain"]
            rows.append(row)
    result["table"] = rows
    tg = {}
    r1 = next((r for r in rows if r["n"] == TARGET_N and r["threads"] == 1), None)
    r2 = next((r for r in rows if r["n"] == TARGET_N and r["threads"] == 2), None)
    if r1 and "step_ns_per_particle_step_over_ref_1_thread" in r1:
        v = r1["step_ns_per_particle_step_over_ref_1_thread"]
        tg["step_1_thread_vs_reference"] = {"target": f"<= {TARGET_STEP_RATIO}", "measured": v,
                                            "met": v <= TARGET_STEP_RATIO, "missed_by_factor": v / TARGET_STEP_RATIO}
    else:
        tg["step_1_thread_vs_reference"] = {"target": f"<= {TARGET_STEP_RATIO}", "measured": None, "met": None}
    if r2 and "step_speedup_vs_1_thread" in r2:
        v = r2["step_speedup_vs_1_thread"]
        tg["step_2_thread_speedup"] = {"target": f">= {TARGET_SPEEDUP}", "measured": v, "met": v >= TARGET_SPEEDUP,
                                       "missed_by_factor": TARGET_SPEEDUP / v}
    else:
        tg["step_2_thread_speedup"] = {"target": f">= {TARGET_SPEEDUP}", "measured": None, "met": None}
    result["targets"] = tg


# ----------------------------------------------------------------------------------------------- README
def _f(v, fmt="{:.0f}"):
    return "–" if v is None else fmt.format(v)


def measured_section(result):
    m = result["machine"]
    ref = result["reference"]
    others = [b.get("other_cpu_fraction") for w in result["workers"] for sz in w["sizes"]
              for b in [sz["eval_initial_lattice"], sz["split"], sz.get("features", {})] + sz.get("rounds", [sz])]
    others += [r.get("other_cpu_fraction") for rs in ref["runs"].values() for r in rs]
    others = [o for o in others if o is not None]
    la0, la1 = result["load"]["start"], result["load"].get("end")
    L = [f"Measured {m['date']} on {m['cpu_model']} ({m['logical_cpus']} logical CPUs), Python {m['python']}, "
         f"numba {m['numba']}, numpy {m['numpy']}, commit `{m['git_commit'][:10]}`"
         f"{' (solver/ modified)' if m['git_solver_dirty'] else ''} (solver sources sha256 "
         f"{', '.join(h[:12] for h in result['solver_source_sha256'])}); repeats {result['config']['repeats']}, "
         f"{result['config'].get('rounds', 1)} round(s), {result['config']['warmup_steps']} warm-up steps. "
         + (f"Other processes used at most {100 * max(others):.0f}% of the CPUs during any measurement block "
            f"(median {100 * statistics.median(others):.0f}%); " if others else "")
         + f"load average {la0['1min'] if la0 else '?'} at start, {la1['1min'] if la1 else '?'} at end. "
         f"Full data: `{result.get('out', 'benchmarks/results/step.json')}`.", ""]
    refs = ", ".join(f"{t} thread{'s' if t != '1' else ''}: **{v:.0f} ns/particle** (runs: "
                     + ", ".join(f"{r['ns_per_particle']:.0f}" for r in ref["runs"][t]) + ")"
                     for t, v in sorted(ref["ns_per_particle"].items(), key=lambda kv: int(kv[0])))
    L += [f"Yardstick (`reference_rates.py --n {ref['n']}`, one neighbour search + one gather rate evaluation, "
          f"{ref['pairs_per_particle']:.1f} pairs/particle): {refs}.", ""]
    L += ["| N | threads | pairs/particle | eval ns/particle | eval Mpairs/s | eval / ref(t) | eval / ref(1) "
          "| step ns/particle-step | step Mpairs/s | step / ref(t) | step / ref(1) | step speed-up vs 1 thread "
          "| eval ns/particle at step 0 |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in result["table"]:
        L.append(f"| {r['n']}² | {r['threads']} | {r['pairs_per_particle']:.1f} | {r['eval_ns_per_particle']:.0f} | "
                 f"{r['eval_pairs_per_second'] / 1e6:.1f} | {_f(r.get('eval_ns_per_particle_over_ref_same_threads'), '{:.2f}')} | "
                 f"{_f(r.get('eval_ns_per_particle_over_ref_1_thread'), '{:.2f}')} | "
                 f"{r['step_ns_per_particle_step']:.0f} | {r['step_pairs_per_second'] / 1e6:.1f} | "
                 f"{_f(r.get('step_ns_per_particle_step_over_ref_same_threads'), '{:.2f}')} | "
                 f"{_f(r.get('step_ns_per_particle_step_over_ref_1_thread'), '{:.2f}')} | "
                 f"{_f(r.get('step_speedup_vs_1_thread'), '{:.2f}')} | {r['eval_initial_ns_per_particle']:.0f} |")
    byt = {w["numba_threads"]: w for w in result["workers"]}
    nr = result["config"].get("rounds", 1)
    if nr > 1:
        L += ["", f"Per round ({nr} rounds of fresh workers, alternating thread counts; the table above gives the "
              "medians):", "",
              "| N | threads | step ns/particle-step by round | eval ns/particle by round | step speed-up vs 1 thread by round |",
              "|---|---|---|---|---|"]
        for t, w in sorted(byt.items()):
            for i, sz in enumerate(w["sizes"]):
                steps = [r["step_ns_per_particle_step"] for r in sz["rounds"]]
                evals = [r["eval_ns_per_particle"] for r in sz["rounds"]]
                sp = "–"
                if 1 in byt and t != 1:
                    b = byt[1]["sizes"][i]["rounds"]
                    sp = ", ".join(f"{x['step_ns_per_particle_step'] / y:.2f}" for x, y in zip(b, steps))
                L.append(f"| {sz['n']}² | {t} | {', '.join(f'{v:.0f}' for v in steps)} | "
                         f"{', '.join(f'{v:.0f}' for v in evals)} | {sp} |")
    L += ["", "Split of the step (ns per particle-step; share of the profiled step in brackets):", "",
          "| N | threads | full rate eval | density-rate pass | rebuild | integrator | guards | other "
          "| rebuilds per step |",
          "|---|---|---|---|---|---|---|---|---|"]
    for r in result["table"]:
        ns, fr = r["split_ns_per_particle"], r["split_fraction"]
        L.append(f"| {r['n']}² | {r['threads']} | " + " | ".join(
            f"{ns[k]:.0f} ({100 * fr[k]:.0f}%)" for k in ("full_rates_eval", "density_rate_pass", "rebuild",
                                                          "integrator", "guards", "other"))
            + f" | {_f(r.get('rebuilds_per_step'), '{:.3f}')} |")
    L += ["", "Unused features (step time over the plain periodic step, same simulation, interleaved):", "",
          "| N | threads | no-op forcing hook | zero-motion wall config | both | plain again (control) |",
          "|---|---|---|---|---|---|"]
    for w in sorted(result["workers"], key=lambda w: w["numba_threads"]):
        for s in w["sizes"]:
            f = s["features"]
            rr = f["ratio_to_plain"]
            L.append(f"| {s['n']}² | {w['numba_threads']} | {rr['forcing_noop']:.3f} | {rr['zero_motion']:.3f} | "
                     f"{rr['forcing_and_zero_motion']:.3f} | {rr['plain_control']:.3f} |")
    j = result["jit"]
    L += ["", f"JIT, import to the end of the first step (TG {j['n']}², {j['threads']} thread(s)): "
          f"cold **{j['cold']['import_to_first_step_end_seconds']:.1f} s** "
          f"({j['compiled_cache_entries']} cache index entries written), warm (same cache) "
          f"**{j['warm']['import_to_first_step_end_seconds']:.2f} s**; process wall times "
          f"{j['cold']['process_wall_seconds']:.1f} s / {j['warm']['process_wall_seconds']:.1f} s.", ""]
    t1, t2 = result["targets"]["step_1_thread_vs_reference"], result["targets"]["step_2_thread_speedup"]

    def status(t, better):
        if t["met"] is None:
            return "not measured in this run"
        return f"{t['measured']:.2f} — {'met' if t['met'] else 'MISSED'}" + (
            "" if t["met"] else f" (by a factor {t['missed_by_factor']:.2f}; {better})")
    L += ["Targets:", "",
          f"* whole step at 300², 1 thread ≤ {TARGET_STEP_RATIO}× the yardstick's ns per particle (1 thread): "
          + status(t1, "the step would have to be that much faster"),
          f"* 2 threads ≥ {TARGET_SPEEDUP}× faster than 1 (whole step at 300²): "
          + status(t2, "the speed-up would have to be that much larger")]
    return "\n".join(L)


README_HEAD = f"""# sphmix benchmarks

## How to run

```
.venv/bin/python benchmarks/bench_step.py              # sizes 100 200 300, threads 1 2, repeats 7, 3 rounds
.venv/bin/python benchmarks/bench_step.py --sizes 100 --threads 1 --repeats 3 --rounds 1 \\
    --out /tmp/quick.json --no-readme                  # a quick check
.venv/bin/python benchmarks/bench_step.py --from-json benchmarks/results/step.json   # README from a JSON
```

Options: `--sizes` (n; N = n²), `--threads` (a fresh worker process per thread count), `--repeats` (samples per
median), `--rounds` (3), `--warmup-steps` (150), `--out` (JSON, default `benchmarks/results/step.json`),
`--reference` (the yardstick, default `{DEFAULT_REF}` relative to the repository root; it is run, never
imported or copied), `--ref-n` (300), `--jit-n` (50), `--wait-idle S` (wait up to S seconds before each
measurement for other CPU use to drop below 15%), `--max-other` (0.10) and `--retries` (3), `--cache-dir`
(Numba's cache for the timing processes, default `benchmarks/results/numba_cache`, never next to the solver's
sources), `--readme`/`--no-readme`, `--python`. A full run takes about 15 minutes on an idle 2-core machine.
It stops without writing anything if the solver's sources change while it runs.

## What is measured

Scene: periodic Taylor–Green, `solver.build('taylor_green', {{'nx': n, 'kernel': 'wendland_c2',
'h_over_dp': 1.95, 'viscosity': 'monaghan_signal', 'shifting': 0}})` — the yardstick's kernel, h/Δp and
periodicity. Each thread count runs in a fresh process with `NUMBA_NUM_THREADS` set and
`OPENBLAS_NUM_THREADS=OMP_NUM_THREADS=1`. This is done `--rounds` times, alternating the thread counts, and the
figures are medians over the rounds; the yardstick (`NUMBA_NUM_THREADS=t python <ref> --n 300`, same
environment) runs before each round and once after the last, and its figure is the median of those runs. On a
shared virtual machine the 2-thread figures vary from one process to the next by more than within one process,
hence the rounds; the per-round figures are listed under the main table.

In a worker, after the build, `--warmup-steps` untimed steps are taken. The scene starts from a perfect lattice,
on which the neighbour loops run much faster than on a disordered one (the accept/reject pattern of the distance
test is regular, so well predicted); the last column of the main table is the rate evaluation at step 0. In an
exploratory run (commit 7e4a89c, before the 5×5 stencil; 300², 1 thread) the evaluation cost ≈680 ns/particle at
step 0, ≈880 at step 25, ≈970 at step 100 and stayed at ≈1,000–1,020 from step ≈150 to 500; the step cost
≈1,350 ns in its first 25 steps and ≈1,850 from step 150 on. At 100² the plateau came by step ≈75. After the
warm-up, step samples and rate-evaluation samples are taken alternately, `repeats` of each, and the medians
reported (a sample averages enough calls to last ≥ 50 ms); the JSON keeps every sample, the pair counts and the
step numbers timed. Every measurement block records the share of the CPUs other processes used meanwhile
(/proc/stat minus the worker's own CPU time) and is redone, up to `--retries` times, when it exceeds
`--max-other`; the feature comparison drops and redoes single disturbed rounds instead.

* **eval ns/particle** — `sim._evaluate_full()` alone (the half-step rate evaluation: displacement check
  `_needs_rebuild()`, ghost refresh `_refresh_ghosts()`, EOS, the fused continuity + pressure + viscosity loop
  over the half neighbour list, viscous power) divided by N, at the state the previous step left. Its outputs
  are saved and restored so that the stepping is undisturbed, and a counting wrapper on `_rebuild` checks that
  it never rebuilds (the step that left this state has just decided that the list still holds).
* **step ns/particle-step** — `sim.step(sim.next_dt())`, the whole leapfrog step (integrator halves, one full
  rate evaluation, the rebuild when `_needs_rebuild()` says so, else a ghost refresh, the continuity-only pass,
  guards), divided by N. A step sample lasts ≥ 1 s (≈ 18 steps at 300², 1 thread), so it spans a couple of
  rebuilds and the figure is the amortised cost; *rebuilds per step* in the split table counts them.
* **Mpairs/s** — `sim.n_pairs` (interacting ordered pairs a≠b of one full evaluation; the loop visits each
  owned pair once and counts it twice) per second of the evaluation or of the step; the density-rate pass walks
  the same pairs again but is not counted twice.
* **/ ref(t)**, **/ ref(1)** — our ns per particle over the yardstick's ns per particle (one neighbour search +
  one gather rate evaluation at 300²) at the same thread count, and at 1 thread. Below 1 is faster than the
  yardstick. The 100² and 200² rows are divided by the same 300² yardstick.
* **speed-up vs 1 thread** — 1-thread time over this thread count's time, same N.
* **split** — the step's methods and compiled kernels are wrapped with timers for a few real steps (exclusive
  time per call path; the JSON has every path under `split.paths_seconds_per_step`): *full rate eval* =
  everything in `_evaluate_full`; *density-rate pass* = `_evaluate_density_rate` (ghost velocity refresh +
  `rates.density_rate`); *rebuild* = `_rebuild` (periodic wrap, cell sort order, reorder of every field, ghost
  search and refresh, cell list of owned + ghosts, half neighbour list), amortised over the steps that reuse
  it; the ghost refresh of a step without rebuild counts as *other*; *integrator* = `first_half`, `second_half`,
  `add_half_rate`; *guards* = `guard_scan` + `check_guards`; *other* = the Python of `step` and `next_dt`.
* **unused features** — the plain periodic step against the same simulation with `sim.forcing = lambda s: 0.0`,
  with a zero-motion moving-wall configuration (a `translate` wall group at zero velocity that owns no
  particles, so the wall-placement code runs and moves nothing), and with both: 2 × `repeats` interleaved rounds
  (rotating order, ≥ 0.2 s per sample, first round of workers only), each ratio the median over rounds of the
  variant's time over the same round's plain time. 1.000 means no cost; *plain again* is a second plain sample
  per round, i.e. the noise floor. (The solver has no colour feature to switch on.)
* **JIT** — a fresh process with `NUMBA_CACHE_DIR` an empty temporary directory: time from the first import of
  the solver to the end of the first step (cold; TG `--jit-n`², first thread count); then the same again with the
  now filled directory (warm).

Targets (issue 3): whole step at 300², 1 thread ≤ {TARGET_STEP_RATIO}× the yardstick's time per particle;
2 threads ≥ {TARGET_SPEEDUP}× faster than 1.

## Results
"""


def write_readme(path, result):
    section = measured_section(result)
    block = f"{README_BEGIN}\n{section}\n{README_END}\n"
    if path.exists():
        text = path.read_text()
        if README_BEGIN in text and README_END in text:
            a = text.index(README_BEGIN)
            b = text.index(README_END) + len(README_END)
            rest = text[b:]
            path.write_text(text[:a] + block.rstrip("\n") + (rest if rest.startswith("\n") else "\n" + rest))
            return
    path.write_text(README_HEAD + "\n" + block)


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
    ap.add_argument("--_worker", help=argparse.SUPPRESS)
    ap.add_argument("--_jit", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)

    if a._worker:
        print(json.dumps(worker(json.loads(a._worker))))
        return 0
    if a._jit:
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
    busy_log = result["load"]["cpu_busy_before"] = {}

    def settle(label):
        b = wait_idle(a.wait_idle) if a.wait_idle > 0 else cpu_busy()
        busy_log[label] = b
        if b is not None and b > 0.15:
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
                              "features": rd == 0})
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
    result["reference"] = {
        "n": a.ref_n, "runs": runs,
        "ns_per_particle": {t: statistics.median(r["ns_per_particle"] for r in rs) for t, rs in runs.items()},
        "pairs_per_particle": runs["1"][0]["pairs_per_particle"],
        "note": "ns_per_particle is the median of the runs (one before each round of workers, one after all)"}

    jt = threads[0]
    settle("jit")
    log(f"JIT cold/warm, {jt} thread(s)")
    with tempfile.TemporaryDirectory(prefix="sphmix-jit-") as tmp:
        env = thread_env(jt, tmp)
        cfg = json.dumps({"n": a.jit_n})
        with OtherLoad(children=True) as ol:
            cold, wcold = run_json([python, me, "--_jit", cfg], env, timeout=3600)
        cold["process_wall_seconds"] = wcold
        cold["other_cpu_fraction"] = ol.other
        entries = sum(1 for _ in Path(tmp).rglob("*.nbi"))
        with OtherLoad(children=True) as ol:
            warm, wwarm = run_json([python, me, "--_jit", cfg], env, timeout=3600)
        warm["process_wall_seconds"] = wwarm
        warm["other_cpu_fraction"] = ol.other
    result["jit"] = {"n": a.jit_n, "threads": jt, "cold": cold, "warm": warm, "compiled_cache_entries": entries}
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
