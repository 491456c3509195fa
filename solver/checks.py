"""Properties of the method rather than accuracy, as experiments on the solver's Python API.

reversibility: the leapfrog (2.7.6)-(2.7.11) is time reversible without dissipation (thesis Section 2.7): N steps
forward with a fixed dt, every fluid velocity reversed, N steps again must bring each particle back to its start.
Used by workflow/scripts/reversibility.py (the workflow's check) and tests/solver/test_solver_conservation.py.
"""
import time

import numpy as np

from . import build

# the default fixed step, as a fraction of h / c (c the sound speed at the fluid density): half the Courant
# limit 0.8 h / (c_a + c_b) of (2.7.12) at the fluid density
DT_PER_H_OVER_C = 0.2


def _separation(d, length):
    """Minimum image on a periodic side of the given length (None: not periodic)."""
    return d if length is None else d - length * np.round(d / length)


def default_dt(sim):
    """0.2 h / c, with the simulation's own h and sound speed at the fluid density."""
    return DT_PER_H_OVER_C * sim.h / sim.c_fluid


def round_trip(scene, overrides, n_steps):
    """A fresh run of `scene` with `overrides` (which should fix dt): n_steps forward, reverse every fluid
    velocity, n_steps back. Returns (summary, states): distances from the start in units of dp and the velocity
    mismatch |v1 + v0| over the fluid particles, and the particle tables at the start, the turn and the end."""
    sim = build(scene, overrides)
    p0 = sim.particles()
    sim.advance(n_steps)
    mid = sim.particles()
    sim.reverse_velocities()
    sim.advance(n_steps)
    p1 = sim.particles()
    lx = sim.xhi - sim.xlo if sim.periodic_x else None
    ly = sim.yhi - sim.ylo if sim.periodic_y else None
    fluid = np.asarray(p0["kind"]) == 0

    def dist(a, b):
        dx = _separation(np.asarray(a["x"], float) - np.asarray(b["x"], float), lx)
        dy = _separation(np.asarray(a["y"], float) - np.asarray(b["y"], float), ly)
        return np.hypot(dx, dy)[fluid] / sim.dp

    back, moved = dist(p1, p0), dist(mid, p0)
    dv = np.hypot(np.asarray(p1["u"]) + np.asarray(p0["u"]), np.asarray(p1["v"]) + np.asarray(p0["v"]))[fluid]
    summary = {"n_steps": int(n_steps), "max_distance_dp": float(back.max()),
               "rms_distance_dp": float(np.sqrt(np.mean(back ** 2))), "max_excursion_dp": float(moved.max()),
               "max_velocity_error": float(dv.max()), "n_particles": int(fluid.sum())}
    return summary, {"start": p0, "mid": mid, "end": p1, "rho_fluid": sim.rho_fluid}


def default_ladder(n_steps):
    """N/16, N/4 and N: round-off is amplified by the chaotic particle dynamics as N grows, while a step that is
    not time-symmetric leaves an error already at small N."""
    return sorted({max(1, n_steps // 16), max(1, n_steps // 4), int(n_steps)})


def reversibility(overrides, n_steps, dt=0.0, scene="taylor_green", ladder=None, keep_states=False):
    """The reversibility experiment: a ladder of round trips (default_ladder(n_steps), or the given step counts)
    with a fixed dt (0 = default_dt of the scene with these overrides).

    Returns the record the workflow writes: scene, nx, dp, dt, overrides (as run, with dt and t_end), the keys of
    the longest round trip (n_steps, max_distance_dp, rms_distance_dp, max_excursion_dp, max_velocity_error,
    n_particles), ladder (one such dict per round trip) and wall_time_s. keep_states adds "states" (particle
    tables at start, turn and end of the longest trip; not JSON)."""
    overrides = dict(overrides)
    overrides.pop("dt", None)
    probe = build(scene, overrides)
    dt = float(dt) or default_dt(probe)
    limits = probe.timestep_limits()
    if dt > min(limits.values()):
        raise ValueError(f"reversibility: dt = {dt:g} exceeds the time-step limit {min(limits.values()):g} "
                         f"({min(limits, key=limits.get)})")
    steps = sorted(int(n) for n in ladder) if ladder else default_ladder(int(n_steps))
    overrides["dt"] = dt
    overrides.setdefault("t_end", 2 * max(steps) * dt * 1.01)
    t0 = time.perf_counter()
    trips = [round_trip(scene, overrides, n) for n in steps]
    wall = time.perf_counter() - t0
    record = {"scene": scene, "nx": probe.params.get("nx"), "dp": probe.dp, "dt": dt, "overrides": overrides,
              **trips[-1][0], "ladder": [s for s, _ in trips], "wall_time_s": wall}
    if keep_states:
        record["states"] = trips[-1][1]
    return record
