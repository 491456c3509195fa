"""MPI benchmark: the 700 x 700 periodic lattice of Section 2.12 on 1 rank and on 2 ranks (1 numba thread each).

Each round runs every rank count once, alternating, in fresh processes (`sphmix run`, and `mpiexec -n P sphmix
run` for P > 1); the figures come from the run's own attributes (step_time_median_s: median wall time of a step
on rank 0; ghost_time_s: time in ghost exchange + migration, slowest rank; comm_bytes_per_rank_per_step).
Speed-up = T(1) / T(P) paired within a round, then the median over rounds. Before each run the busy share of the
CPUs is recorded (after waiting up to --wait-idle seconds for it to drop), and the share other processes took
during the run; the machine's description is recorded with the results (both from _machine.py).

    .venv/bin/python benchmarks/bench_mpi.py                  # 700^2, 20 steps, 3 rounds -> results/mpi.json
    .venv/bin/python benchmarks/bench_mpi.py --n 200 --steps 10 --rounds 1 --out /tmp/quick.json
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

sys.path.insert(0, str(Path(__file__).resolve().parent))  # the helpers beside this file (benchmarks/ is no package)
from _machine import IDLE_THRESHOLD, OtherLoad, cpu_busy, loadavg, machine_info, wait_idle  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
TARGET_SPEEDUP = 1.8   # target: 2 ranks at least 1.8x faster than 1 rank at 700^2
TARGET_GHOST = 0.15    # target: ghost exchange under 15% of the step time at 700^2 on 2 ranks
PARAMS = {"kernel": "wendland_c2", "h_over_dp": 1.95, "viscosity": "monaghan_signal", "shifting": 0,
          "jitter": 0.3, "seed": 1, "diag_every": 1000, "n_snapshots": 1, "checkpoint_interval": 0}


def step_dt(n):
    """A stable fixed step: 0.8 x the smallest of the solver's own time-step limits for this scene at t = 0
    (solver.Simulation.timestep_limits: Courant (2.7.12), viscous (2.7.13), force)."""
    import solver

    scene = {k: v for k, v in PARAMS.items() if k not in ("diag_every", "n_snapshots", "checkpoint_interval")}
    return 0.8 * min(solver.build("taylor_green", dict(scene, nx=n)).timestep_limits().values())


def run_once(n, steps, ranks, threads, workdir, mpiexec, max_wait=0.0):
    dt = step_dt(n)
    sets = dict(PARAMS, nx=n, dt=dt, t_end=steps * dt)
    out = Path(workdir) / f"r{ranks}.nc"
    cmd = [str(REPO / ".venv" / "bin" / "sphmix"), "run", "taylor_green", "--quiet", "--out", str(out)]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    if ranks > 1:
        cmd = [mpiexec, "--oversubscribe", "-n", str(ranks)] + cmd
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads), OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1",
               OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    busy = wait_idle(max_wait) if max_wait > 0 else cpu_busy()
    if busy is not None and busy > IDLE_THRESHOLD:
        print(f"warning: the machine is {100 * busy:.0f}% busy before the run on {ranks} rank(s) -- other work "
              "will skew the timings", file=sys.stderr)
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    with OtherLoad(children=True) as ol:
        r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        sys.exit(f"bench_mpi: run on {ranks} ranks failed:\n{r.stderr[-2000:]}")
    with xr.open_dataset(out) as ds:
        a = dict(ds.attrs)
    out.unlink()
    particles = int(a["n_fluid"]) + int(a["n_boundary"])
    return {
        "ranks": ranks, "threads": threads, "particles": particles, "steps": int(a["n_steps"]),
        "step_time_s": float(a["step_time_median_s"]),
        "ns_per_particle_step": 1e9 * float(a["step_time_median_s"]) / particles,
        "ghost_time_s": float(a["ghost_time_s"]), "loop_time_s": float(a["loop_time_s"]),
        "ghost_fraction": float(a["ghost_fraction"]),
        "comm_bytes_per_rank_per_step": float(a["comm_bytes_per_rank_per_step"]),
        "comm_messages_per_rank_per_step": float(a["comm_messages_per_rank_per_step"]),
        "decomposition": str(a["decomposition"]), "process_wall_s": time.perf_counter() - t0,
        "load_before": load, "cpu_busy_before": busy, "other_cpu_fraction": ol.other,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=700)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default=str(REPO / "benchmarks" / "results" / "mpi.json"))
    ap.add_argument("--wait-idle", type=float, default=0.0, metavar="SECONDS",
                    help="before each run, wait up to this long for the machine to go idle (0 = no wait)")
    a = ap.parse_args()
    mpiexec = str(REPO / ".venv" / "bin" / "mpiexec")
    venv_py = REPO / ".venv" / "bin" / "python"
    info = machine_info(str(venv_py) if venv_py.exists() else sys.executable)
    load_start = loadavg()
    samples = []
    with tempfile.TemporaryDirectory() as tmp:
        for rnd in range(a.rounds):
            for p in a.ranks:
                s = run_once(a.n, a.steps, p, a.threads, tmp, mpiexec, a.wait_idle)
                s["round"] = rnd
                samples.append(s)
                print(f"round {rnd} ranks {p}: {s['step_time_s'] * 1e3:.1f} ms/step, "
                      f"{s['ns_per_particle_step']:.0f} ns/particle-step, ghost {100 * s['ghost_fraction']:.1f}%",
                      file=sys.stderr)
    base = min(a.ranks)
    summary = {}
    for p in a.ranks:
        mine = [s for s in samples if s["ranks"] == p]
        ratios = [b["step_time_s"] / s["step_time_s"] for s in mine for b in samples
                  if b["ranks"] == base and b["round"] == s["round"]]
        summary[str(p)] = {
            "step_time_s": float(np.median([s["step_time_s"] for s in mine])),
            "ns_per_particle_step": float(np.median([s["ns_per_particle_step"] for s in mine])),
            "speedup_vs_1": float(np.median(ratios)), "speedup_by_round": ratios,
            "ghost_fraction": float(np.median([s["ghost_fraction"] for s in mine])),
            "comm_bytes_per_rank_per_step": float(np.median([s["comm_bytes_per_rank_per_step"] for s in mine])),
        }
    two = summary.get("2")
    result = {
        "benchmark": "bench_mpi", "n": a.n, "steps": a.steps, "rounds": a.rounds, "threads_per_rank": a.threads,
        "params": PARAMS, "dt": step_dt(a.n), "machine": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(), "date": time.strftime("%Y-%m-%d %H:%M:%S"), "machine_info": info,
        "load": {"start": load_start, "end": loadavg()},
        "summary": summary, "samples": samples,
        "targets": {"speedup_2_ranks_min": TARGET_SPEEDUP, "ghost_fraction_2_ranks_max": TARGET_GHOST},
    }
    if two:
        result["targets"]["speedup_2_ranks_met"] = two["speedup_vs_1"] >= TARGET_SPEEDUP
        result["targets"]["ghost_fraction_2_ranks_met"] = two["ghost_fraction"] < TARGET_GHOST
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(result, indent=1))
    print(json.dumps({k: v for k, v in result.items() if k in ("summary", "targets")}, indent=1))


if __name__ == "__main__":
    main()
