"""bench_kernels: the cost of one forced_box step for every run of chapter 7's table (its kernel, q0, h/dp and
preset) at one size, one numba thread, all in this process: after a warm-up, `rounds` interleaved rounds of `steps`
steps per run, the median ns per particle-step, and each run's ratio to the first Wendland C2 run at h/dp 1.95
(the thesis' kernel). Written as JSON; the steps per unit time (1/dt) turn it into a cost per simulated time."""
# ruff: noqa: E402  (imports follow the redirect of stdout/stderr to the job log)
snakemake = globals()["snakemake"]  # injected by the script: directive
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

import json
import platform
import statistics
import time

import numba

import solver

numba.set_num_threads(1)
p = snakemake.params
DROP = ("snapshot_times", "t_end", "tracks_every", "tracks_start", "tracks_end", "tracks_particles",
        "snapshot_accelerations")
sims = {}
for name, sets in zip(p.names, p.sets):
    keys = {k: v for k, v in dict(sets).items() if k not in DROP}
    keys["n"] = int(p.n)
    sims[name] = (keys, solver.build("forced_box", keys))
    sims[name][1].advance(2)  # compile and warm the caches
rounds = {name: [] for name in sims}
for _ in range(int(p.rounds)):
    for name, (_, sim) in sims.items():
        n_part = sim.n_fluid + sim.n_boundary
        t0 = time.perf_counter()
        sim.advance(int(p.steps))
        rounds[name].append((time.perf_counter() - t0) / (int(p.steps) * n_part) * 1e9)
runs = {}
for name, (keys, sim) in sims.items():
    dt = float(sim.next_dt())
    runs[name] = {"kernel": keys.get("kernel", "wendland_c2"), "q0": float(keys.get("q0", 1.0)),
                  "h_over_dp": float(keys.get("h_over_dp", 1.95)), "method": keys.get("method"),
                  "particles": int(sim.n_fluid + sim.n_boundary), "dt": dt, "steps_per_time": 1.0 / dt,
                  "ns_per_particle_step": statistics.median(rounds[name]), "rounds_ns": rounds[name]}
base = next((n for n, r in runs.items() if r["kernel"] == "wendland_c2" and abs(r["h_over_dp"] - 1.95) < 1e-9),
            next(iter(runs)))
for r in runs.values():
    r["ratio"] = r["ns_per_particle_step"] / runs[base]["ns_per_particle_step"]
    r["time_ratio"] = r["ratio"] * r["steps_per_time"] / runs[base]["steps_per_time"]
out = {"n": int(p.n), "steps": int(p.steps), "rounds": int(p.rounds), "threads": 1, "baseline": base,
       "machine": platform.processor() or platform.machine(), "python": platform.python_version(),
       "numba": numba.__version__, "runs": runs}
with open(snakemake.output[0], "w") as f:
    json.dump(out, f, indent=1)
print(json.dumps({n: (round(r["ns_per_particle_step"]), round(r["ratio"], 3)) for n, r in runs.items()}))
