#!/usr/bin/env python
"""A run beside busy processes: ns per particle-step of `sphmix run taylor_green` on 1 and 2 numba threads, on a
quiet machine and beside N processes that burn a CPU each, for several OpenMP spin counts
(and, with --auto, with the solver's default thread count, the free cores).

    python benchmarks/bench_load.py [--sizes 50 300] [--burners 0 2] [--spins 300000 10000 1000]
                                    [--chunksizes 0] [--layers omp] [--auto] [--repeats 3]
                                    [--out benchmarks/results/load.json]

numba's parallel loops run on OpenMP threads (GNU libgomp). After a parallel region a thread spins
GOMP_SPINCOUNT times (libgomp's default: 300,000) before it sleeps. Beside other busy processes the spinning
thread takes the CPU from the one still working, so a 2-thread run can be several times slower than a 1-thread
run. The solver sets a shorter spin (solver/__init__.py) unless GOMP_SPINCOUNT is set; this benchmark measures
the trade-off, and --chunksizes numba's parallel chunk size (SPHMIX_PARALLEL_CHUNKSIZE, solver/jit.py: 0 splits a
loop evenly over the threads, n > 0 hands out n chunks of particles at a time to whichever thread is free), and
--layers numba's threading layer of the 2-thread runs (omp; tbb, Intel TBB's work-stealing scheduler, from the
`tbb` wheel: `pip install "tbb>=2021.6,<2023"`, whose library the runs find in the venv's lib/). Each figure is the
median of --repeats runs of the solver's loop time / (steps x particles); the runs
are interleaved (each round runs every thread count and spin once), so a slow spell of the machine hits all alike.
"""
import argparse
import datetime
import json
import multiprocessing as mp
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import machine_info  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SPHMIX = ROOT / ".venv" / "bin" / "sphmix"
T_END = {50: 0.1, 100: 0.05, 300: 0.04}  # about 100-300 steps each
AUTO = 0  # "threads" of a run without NUMBA_NUM_THREADS (--auto)


def _burn(stop):
    x = 0
    while not stop.is_set():
        x += 1


class Burners:
    """N processes that each keep a CPU busy while the block runs."""

    def __init__(self, n):
        self.n = n

    def __enter__(self):
        self.stop = mp.Event()
        self.procs = [mp.Process(target=_burn, args=(self.stop,), daemon=True) for _ in range(self.n)]
        for p in self.procs:
            p.start()
        time.sleep(0.5 if self.n else 0.0)
        return self

    def __exit__(self, *exc):
        self.stop.set()
        for p in self.procs:
            p.join()


def layer_env(layer):
    """The environment that selects numba's threading layer (tbb: its library from the venv's lib/)."""
    env = {"NUMBA_THREADING_LAYER": layer}
    if layer == "tbb":
        lib = str(ROOT / ".venv" / "lib")
        env["LD_LIBRARY_PATH"] = lib + (os.pathsep + os.environ["LD_LIBRARY_PATH"]
                                        if os.environ.get("LD_LIBRARY_PATH") else "")
    return env


def layer_available(layer):
    """True if numba can load the threading layer in the venv's Python."""
    probe = {"tbb": "from numba.np.ufunc import tbbpool", "omp": "from numba.np.ufunc import omppool"}.get(layer)
    if probe is None:
        return False
    return subprocess.run([str(ROOT / ".venv" / "bin" / "python"), "-c", probe], env=dict(os.environ,
                          **layer_env(layer)), capture_output=True).returncode == 0


def ns_per_particle_step(nx, threads, spin, workdir, chunksize=0, layer="omp"):
    """One run: its loop time over steps x fluid particles in ns, and the threads it ran on."""
    import netCDF4

    out = Path(workdir) / f"tg{nx}_{threads}_{spin}_{chunksize}_{layer}.nc"
    out.unlink(missing_ok=True)
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1",
               GOMP_SPINCOUNT=str(spin), SPHMIX_PARALLEL_CHUNKSIZE=str(chunksize), **layer_env(layer))
    if threads == AUTO:  # the solver's default: the cores other processes leave free (solver/cores.py)
        env.pop("NUMBA_NUM_THREADS")
    env.pop("SPHMIX_JIT", None)  # numba's parallel compile
    t_end = T_END.get(nx, 0.04)
    subprocess.run([str(SPHMIX), "run", "taylor_green", "--set", f"nx={nx}", "--set", f"t_end={t_end}",
                    "--set", "checkpoint_interval=0", "--set", "n_snapshots=1", "--quiet", "--out", str(out)],
                   env=env, check=True)
    with netCDF4.Dataset(out) as ds:
        return 1e9 * float(ds.loop_time_s) / (int(ds.n_steps) * int(ds.n_fluid)), int(ds.threads)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[50, 300])
    ap.add_argument("--burners", type=int, nargs="+", default=[0, 2])
    ap.add_argument("--spins", type=int, nargs="+", default=[300000, 10000, 1000])
    ap.add_argument("--chunksizes", type=int, nargs="+", default=[0])
    ap.add_argument("--layers", nargs="+", default=["omp"], choices=["omp", "tbb"],
                    help="numba threading layers of the 2-thread runs")
    ap.add_argument("--auto", action="store_true", help="also runs without NUMBA_NUM_THREADS (threads 0 in the"
                    " table: the solver's default, the free cores)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="benchmarks/results/load.json")
    args = ap.parse_args(argv)
    missing = [layer for layer in args.layers if not layer_available(layer)]
    if missing:
        print(f"bench_load: numba cannot load the threading layer {', '.join(missing)} in {ROOT / '.venv'} "
              "(tbb: pip install \"tbb>=2021.6,<2023\")", file=sys.stderr)
        return 2
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for burners in args.burners:
            with Burners(burners):
                for nx in args.sizes:
                    base = args.layers[0]
                    configs = [(1, args.spins[0], 0, base)] + [(2, spin, cs, layer) for spin in args.spins
                                                               for cs in args.chunksizes for layer in args.layers]
                    configs += [(AUTO, args.spins[0], 0, base)] if args.auto else []
                    runs = {c: [] for c in configs}
                    used = {c: [] for c in configs}
                    for _ in range(args.repeats):  # interleaved rounds: every configuration once per round
                        for c in configs:
                            ns, ran_on = ns_per_particle_step(nx, c[0], c[1], work, chunksize=c[2], layer=c[3])
                            runs[c].append(ns)
                            used[c].append(ran_on)
                    for (threads, spin, cs, layer), r in runs.items():
                        rows.append({"burners": burners, "nx": nx, "threads": threads, "spin": spin,
                                     "chunksize": cs, "layer": layer, "runs_ns": r,
                                     "threads_used": used[(threads, spin, cs, layer)],
                                     "median_ns": statistics.median(r)})
                        print(f"burners {burners} nx {nx} threads {threads} spin {spin} chunksize {cs} layer "
                              f"{layer}: {rows[-1]['median_ns']:.0f} ns/particle-step", file=sys.stderr, flush=True)
    one = {(r["burners"], r["nx"]): r["median_ns"] for r in rows if r["threads"] == 1}
    for r in rows:
        r["over_1_thread"] = r["median_ns"] / one[(r["burners"], r["nx"])]
    result = {"when": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
              "machine": machine_info(str(ROOT / ".venv" / "bin" / "python")), "args": vars(args), "rows": rows}
    out = ROOT / args.out
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1))
    print("| burners | N | threads (0: default) | ran on | GOMP_SPINCOUNT | chunk size | layer | ns/particle-step "
          "(median) | runs | / 1 thread |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['burners']} | {r['nx']}² | {r['threads']} | {', '.join(map(str, r['threads_used']))} | {r['spin']} | "
              f"{r['chunksize']} | {r['layer']} | {r['median_ns']:.0f} | "
              f"{', '.join(f'{v:.0f}' for v in r['runs_ns'])} | {r['over_1_thread']:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
