"""Checkpoint state: what a run needs to resume bit for bit, and the cheap local copy that rolls a step back.

state_dict gathers every rank's particles sorted by id on rank 0 (any rank count can resume it); local_state and
restore_local keep this rank's block. The run's scalars (time, step count, the energy ledger, the last step's
powers) are one array whose later entries are optional: an older layout ends before them and reads as zero.
"""
import numpy as np

from .particle_arrays import capacity
from .wall_motion import wall_angles


def gather_sorted(sim, names):
    """The owned values of `names` from every rank, concatenated on rank 0 and sorted by id (None on the
    other ranks)."""
    n = sim.n_real
    local = {k: getattr(sim, k)[:n].copy() for k in names + ("id",)}
    parts = sim.comm.gather(local)
    if not sim.comm.is_root:
        return None
    allp = {k: np.concatenate([q[k] for q in parts]) if len(parts) > 1 else parts[0][k] for k in local}
    order = np.argsort(allp["id"], kind="stable")
    return {k: a[order] for k, a in allp.items()}


def scalars(sim):
    return np.array([sim.time, sim.n_steps, sim.viscous_energy, sim.external_energy,
                     sim.smoothing_energy, sim.last_dt, sim.wall_energy, sim.anticlump_energy,
                     sim.shifting_energy, sim.energy0, sim.forcing_energy, *sim.powers,
                     sim.body_energy, sim.body_pow]
                    + ([sim.h_built] if sim.variable_h else [])
                    # appended: older layouts end before them (read as zero)
                    + [sim.boundary_energy]
                    + ([sim.boundary_pow, sim._bf_wall_pow, sim._bf_nmin] if sim.bforce is not None else []))


def local_state(sim):
    """This rank's particles and the run's scalars (a cheap copy for rolling back after a failure)."""
    n = sim.n_real
    d = {name: getattr(sim, name)[:n].copy() for name in sim.state_fields}
    d["scalars"] = scalars(sim)
    d["wall_angles"] = wall_angles(sim)
    if sim.forcing is not None:
        d.update(sim.forcing.state())
    return d


def restore_local(sim, d):
    """Back to a local_state() taken at the same step on every rank."""
    sim.n_real = d["id"].shape[0]
    load_fields(sim, d)


def state_dict(sim):
    """The whole state, every rank's particles sorted by id, on rank 0 (None elsewhere): a checkpoint that
    any rank count can resume."""
    d = gather_sorted(sim, sim.state_fields)
    if d is not None:
        d["scalars"] = scalars(sim)
        d["wall_angles"] = wall_angles(sim)
        if sim.forcing is not None:
            d.update(sim.forcing.state())  # the amplitudes and the random generator
    return d


def load_state_dict(sim, d):
    """Resume from a state_dict (every rank passes the same one and keeps its own block's particles)."""
    # ownership was decided at the last rebuild, at the positions xb, yb
    mine = sim._owned(d["xb"], d["yb"]) if sim.comm.size > 1 else np.ones(d["id"].shape[0], bool)
    sim.n_real = int(np.count_nonzero(mine))
    load_fields(sim, {k: (v[mine] if k in sim.state_fields else v) for k, v in d.items()})


def load_fields(sim, d):
    n = sim.n_real
    if n + 64 > sim.cap:
        sim._resize(capacity(n))
    for name in sim.state_fields:
        getattr(sim, name)[:n] = d[name] if name in d else 0.0  # an older layout lacks sdq
    s = d["scalars"]
    sim.time, sim.n_steps = float(s[0]), int(s[1])
    (sim.viscous_energy, sim.external_energy, sim.smoothing_energy, sim.last_dt, sim.wall_energy,
     sim.anticlump_energy, sim.shifting_energy, sim.energy0, sim.forcing_energy) = map(float, s[2:11])
    sim.powers = np.array(s[11:14], dtype=np.float64)
    sim.body_energy, sim.body_pow = float(s[14]), float(s[15])
    if sim.variable_h:  # the list radius of the last rebuild, which the rebuild schedule depends on
        sim.h_built = float(s[16])
        sim._set_list_radius()
    k = 17 if sim.variable_h else 16
    sim.boundary_energy = float(s[k]) if s.shape[0] > k else 0.0
    if sim.bforce is not None and s.shape[0] > k + 3:
        sim.boundary_pow, sim._bf_wall_pow, sim._bf_nmin = map(float, s[k + 1:k + 4])
    if sim.forcing is not None and "forcing_a" in d:
        sim.forcing.load_state(d)
    sim._wall_angle = {g: float(a) for g, a in enumerate(d["wall_angles"])}
    rebuild_at_built_positions(sim)
    sim._scan = sim._global_scan()


def rebuild_at_built_positions(sim):
    """Rebuild at the positions of the last rebuild (xb, yb), then put the current positions back: particle
    order, ownership, ghosts, neighbour list and rebuild schedule are those of the run that saved the state
    (with the same rank count; on another, the same up to the order of the pair sums)."""
    swap_built(sim)
    sim._rebuild(record=False)
    swap_built(sim)
    sim._refresh_ghosts()


def swap_built(sim):
    n = sim.n_real
    for cur, built in (("x", "xb"), ("y", "yb")):
        a, b = getattr(sim, cur), getattr(sim, built)
        a[:n], b[:n] = b[:n].copy(), a[:n].copy()
