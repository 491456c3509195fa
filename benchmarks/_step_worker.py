"""What runs inside the timed worker process (started by bench_step.py with the thread environment already set).

* worker(cfg): for each size, build the scene, time the rate evaluation on the initial lattice, take the warm-up
  steps, then time the step and the evaluation (_time_step_and_eval), the split of a step (_profile_steps) and,
  if cfg['features'], the cost of unused features (_feature_overhead); every block goes through _measured,
  which redoes it while other processes disturb it;
* jit_child(cfg): time from import to the end of the first step, for the JIT cold/warm measurement.

Both return a JSON-able dict; bench_step.py's hidden --_worker / --_jit options print it.
"""
import math
import os
import platform
import statistics
import sys
import time

from _config import PARAMS, ROOT, SPLIT, log
from _machine import OtherLoad, solver_source_hash, wait_idle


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


INTEGRATOR = ("first_half", "second_half", "add_half_rate", "shift_increments")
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
    import solver.density as D
    import solver.density_rates as DR
    import solver.guards as G
    import solver.rates as R
    import solver.simulation as S

    prof = _Profiler()
    # each kernel where it is called: the step's in solver/simulation.py, the end-of-step density's in density.py
    module_patches = [(S, name) for name in ("first_half", "second_half", "shift_increments", "eos_fields",
                                             "step_powers", "wrap_periodic")]
    module_patches += [(D, "add_half_rate"), (G, "guard_scan"), (R, "full_rates"), (DR, "density_rate")]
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
    cats = {c: 0.0 for c in SPLIT}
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

    class NoForcing:  # the forcing interface of solver/forcing.py, doing nothing
        def advance(self, dt):
            pass

        def evaluate(self, n, x, y, kind, fx, fy):
            pass

    noop = NoForcing()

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


# what sim._evaluate_full() writes (rates.full_rates outputs), saved and restored around a timed evaluation
RATE_ARRAYS = ("drho", "ax", "ay", "avx", "avy", "acx", "acy", "wpp", "wpv", "grad")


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


MIN_SAMPLE_STEPS = 16  # steps per step sample and per profiled split, at least: two rebuild periods or more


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


def _time_step_and_eval(sim, repeats, min_sample=0.05, step_sample=1.0, min_steps=MIN_SAMPLE_STEPS):
    """Interleaved samples of the whole step and of the rate evaluation alone at the state the step left
    (median of `repeats` each). A step sample lasts >= step_sample seconds and >= min_steps steps, so that it
    spans several neighbour-list rebuilds (one every few steps) and gives their amortised cost at any N."""
    N = sim.n_real
    ev = _EvalTimer(sim)
    rebuilds = {"n": 0}
    orig_build = sim.nlist.build  # (sim._rebuild is wrapped and unwrapped by the eval timer)

    def counting_build(*a):
        rebuilds["n"] += 1
        orig_build(*a)

    def one_step():
        sim.step(sim.next_dt())

    k_step = max(_calls_per_sample(one_step, step_sample), min_steps)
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


def _eval_initial(sim, repeats, min_time=0.5):
    """The rate evaluation on the initial (perfect) lattice, before any step: best of `repeats` calls (and of as
    many more as fit in min_time seconds)."""
    ev = _EvalTimer(sim)
    ts = []
    t0 = time.perf_counter()
    while len(ts) < max(3, repeats) or time.perf_counter() - t0 < min_time:  # long enough for the load check
        ts.append(ev.block(1))
    t = min(x[0] for x in ts)
    return {"seconds": t, "ns_per_particle": 1e9 * t / sim.n_real, "pairs_per_particle": ts[0][1] / sim.n_real}


def array_bytes(sim):
    """Bytes of the numpy arrays a simulation holds (its own, its cell list, neighbour list and domain)."""
    import numpy as np
    seen, total = set(), 0
    for obj in (sim, sim.cells, sim.nlist, sim.domain):
        for v in vars(obj).values():
            for a in (v.values() if isinstance(v, dict) else [v]):
                if isinstance(a, np.ndarray) and id(a) not in seen and a.base is None:
                    seen.add(id(a))
                    total += a.nbytes
    return total


def peak_rss_bytes():
    import resource
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # Linux reports KiB


def worker(cfg):
    import numba
    import numpy as np

    sys.path.insert(0, str(ROOT))
    import solver

    out = {"threads_env": os.environ.get("NUMBA_NUM_THREADS"), "numba_threads": numba.get_num_threads(),
           "numba": numba.__version__, "numpy": np.__version__, "python": platform.python_version(),
           "solver_file": solver.__file__, "solver_source_sha256": solver_source_hash(), "sizes": []}
    repeats = cfg["repeats"]
    # seconds: the step-0 evaluation, a rate-evaluation sample, a step sample, the split, a feature sample
    # (sample_scale < 1 only for a smoke test: shorter samples, meaningless figures)
    scale = cfg.get("sample_scale", 1.0)
    t_initial, t_eval, t_step, t_split, t_feature = (scale * s for s in (0.5, 0.05, 1.0, 2.0, 0.2))
    tag = f"[worker t={out['numba_threads']}]"
    min_steps = cfg.get("min_sample_steps", MIN_SAMPLE_STEPS)
    for n in cfg["sizes"]:
        log(f"{tag} n={n}: build, {cfg['warmup_steps']} warm-up steps")
        sim = solver.build("taylor_green", dict(PARAMS, nx=n))
        N = sim.n_real
        res = {"n": n, "N": N, "n_ghost": sim.n_ghost, "h_over_dp": sim.h / sim.dp,
               "warmup_steps": cfg["warmup_steps"]}
        sim._evaluate_full()  # compiles/loads everything the evaluation needs; outputs unchanged (same state)
        res["eval_initial_lattice"] = _measured(f"n={n} eval at step 0", lambda: _eval_initial(sim, repeats, t_initial),
                                                cfg)
        for _ in range(cfg["warmup_steps"]):
            sim.step(sim.next_dt())

        log(f"{tag} n={n}: step and rate evaluation")
        res.update(_measured(f"n={n} step/eval", lambda: _time_step_and_eval(sim, repeats, t_eval, t_step, min_steps),
                             cfg))
        log(f"{tag} n={n}: split")
        n_prof = max(repeats, 5, min_steps, int(math.ceil(t_split / res["step"]["seconds"])))
        res["split"] = _measured(f"n={n} split", lambda: _profile_steps(sim, n_prof), cfg)
        if cfg.get("features", True):
            log(f"{tag} n={n}: unused features")
            res["features"] = _measured(f"n={n} features", lambda: _feature_overhead(sim, 2 * repeats, cfg, t_feature),
                                       cfg)
        res["steps_taken"] = sim.n_steps
        res["time_reached"] = sim.time
        res["array_bytes"] = array_bytes(sim)
        res["array_bytes_per_particle"] = res["array_bytes"] / N
        res["peak_rss_bytes"] = peak_rss_bytes()  # of the process so far (the sizes run smallest first)
        out["sizes"].append(res)
        del sim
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
