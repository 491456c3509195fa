"""reversibility: inviscid Taylor-Green with a fixed dt, N steps forward, velocities reversed, N steps again
(solver Python API); records how far the particles end from where they started (thesis Sec. 2.7)."""
import json
import os
import sys
import time

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821
# thread pinning before numba is imported
os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # noqa: F821
for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import numpy as np  # noqa: E402

import solver  # noqa: E402

overrides = dict(snakemake.params.overrides)  # noqa: F821
overrides["viscosity"] = "none"
nx = int(overrides.get("nx", 50))
dp = 1.0 / nx  # taylor_green: unit periodic square, U = 1
h = float(overrides.get("h_over_dp", 1.95)) * dp
c = float(overrides.get("sound_speed", 10.0))
dt = float(snakemake.params.dt) or 0.2 * h / c  # noqa: F821
n_steps = int(snakemake.params.n_steps)  # noqa: F821
overrides["dt"] = dt
overrides.setdefault("t_end", 2 * n_steps * dt * 1.01)

period = 1.0  # the periodic unit square


def wrapped(d):
    return d - period * np.round(d / period)  # minimum image


def round_trip(n):
    """Fresh run: n steps forward, reverse every velocity, n steps back; distances from the start in dp."""
    sim = solver.build("taylor_green", overrides)
    p0 = sim.particles()
    sim.advance(n)
    mid = sim.particles()
    sim.reverse_velocities()
    sim.advance(n)
    p1 = sim.particles()
    fluid = np.asarray(p0["kind"]) == 0
    dist = np.hypot(wrapped(np.asarray(p1["x"], float) - np.asarray(p0["x"], float)),
                    wrapped(np.asarray(p1["y"], float) - np.asarray(p0["y"], float)))[fluid] / dp
    moved = np.hypot(wrapped(np.asarray(mid["x"]) - np.asarray(p0["x"])),
                     wrapped(np.asarray(mid["y"]) - np.asarray(p0["y"])))[fluid] / dp
    dv = np.hypot(np.asarray(p1["u"]) + np.asarray(p0["u"]), np.asarray(p1["v"]) + np.asarray(p0["v"]))[fluid]
    return {"n_steps": n, "max_distance_dp": float(dist.max()), "rms_distance_dp": float(np.sqrt(np.mean(dist ** 2))),
            "max_excursion_dp": float(moved.max()), "max_velocity_error": float(dv.max()),
            "n_particles": int(fluid.sum())}


# a ladder of round trips: round-off is amplified by the chaotic particle dynamics as n grows, while a step
# that is not time-symmetric leaves an error already at small n
t0 = time.perf_counter()
ladder = [round_trip(n) for n in sorted({max(1, n_steps // 16), max(1, n_steps // 4), n_steps})]
wall = time.perf_counter() - t0
record = {"scene": "taylor_green", "nx": nx, "dp": dp, "dt": dt, "overrides": overrides, **ladder[-1],
          "ladder": ladder, "wall_time_s": wall}
with open(snakemake.output[0], "w") as fh:  # noqa: F821
    json.dump(record, fh, indent=1)
print(json.dumps(record, indent=1))
