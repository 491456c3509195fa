"""Diagnostics (Section 2.9): the energy ledger, momenta, mean density and density error, and the particles as a
snapshot sees them. Every sum is over all ranks (collective); `particles` gathers on rank 0.
"""
import numpy as np

from . import density_rates
from .checkpoint import gather_sorted
from .particle_arrays import SNAPSHOT_ACCELERATIONS
from .scenes.base import FLUID


def elastic_energy(sim):
    n = sim.n_real
    return sim.comm.sum(float(np.sum(sim.m[:n] * sim.eos.elastic_energy_per_mass(sim.rho[:n],
                                                                                    sim.rho_fluid))))


def diagnostics(sim):
    n = sim.n_real
    f = sim.kind[:n] == FLUID
    m, x, y, u, v, rho = (a[:n][f] for a in (sim.m, sim.x, sim.y, sim.u, sim.v, sim.rho))
    xc = 0.5 * (sim.xlo + sim.xhi)
    yc = 0.5 * (sim.ylo + sim.yhi)
    sums = sim.comm.sum(np.array([
        0.5 * float(np.sum(m * (u * u + v * v))),
        float(np.sum(sim.m[:n] * sim.eos.elastic_energy_per_mass(sim.rho[:n], sim.rho_fluid))),
        float(np.sum(m * u)), float(np.sum(m * v)),
        float(np.sum(m * ((x - xc) * v - (y - yc) * u))),
        float(np.sum(rho)), float(rho.shape[0])]))
    ke, el, mx, my, am, rsum, count = (float(t) for t in sums)
    total = ke + el + sim.viscous_energy + sim.smoothing_energy - sim.external_energy - sim.wall_energy \
        - sim.anticlump_energy - sim.shifting_energy - sim.boundary_energy
    derr = float(sim.comm.max(float(np.max(np.abs(rho / sim.rho_fluid - 1.0))) if rho.shape[0] else 0.0))
    return {
        "kinetic_energy": ke,
        "elastic_energy": el,
        "viscous_energy": sim.viscous_energy,
        "external_energy": sim.external_energy,
        "smoothing_energy": sim.smoothing_energy,
        "wall_energy": sim.wall_energy,
        "anticlump_energy": sim.anticlump_energy,
        "shifting_energy": sim.shifting_energy,
        "total_energy": total,
        "energy_residual": total - sim.energy0,
        "momentum_x": mx,
        "momentum_y": my,
        "angular_momentum": am,
        "mean_density": rsum / count,
        "max_density_error": derr,
        "dt": sim.last_dt,
        "pressure_power": float(sim.powers[0]),
        "viscous_power": float(sim.powers[1]),
    } | enstrophy_diagnostics(sim) | ({"shift_kappa": sim.shift_kappa} if sim.shift_A > 0 else {}) | \
        ({"forcing_power": float(sim.powers[2]), "forcing_energy": sim.forcing_energy}
         if sim.forcing is not None else {}) | body_diagnostics(sim) | \
        ({"boundary_power": sim.boundary_pow, "boundary_energy": sim.boundary_energy}
         if sim.bforce is not None else {})


def enstrophy_diagnostics(sim):
    """nu sum_fluid m omega^2 (the SPH curl, density_rates.vorticity): the viscous dissipation of an incompressible flow
    with periodic or no-slip walls, measured from the velocity field, so it checks the booked viscous power (which
    the ledger takes from the same accelerations that move the particles) independently. The SPH curl of a mode
    of wavenumber k reads W^(kh) of the true one, so on a resolved flow this reads W^(kh)^2 of nu int omega^2
    (Taylor-Green at nx 48: 0.964). 'enstrophy_dissipation' only for viscous runs."""
    if sim.nu <= 0:
        return {}
    n = sim.n_real
    nl = sim.nlist
    sim._refresh_ghosts(positions=False)  # the end-of-step density and any shift moved after the last refresh
    density_rates.vorticity(n, sim.x, sim.y, sim.u, sim.v, sim.rho, sim.m, sim.n_boundary > 0, sim.kind_all,
                            *nl.pairs(), sim.h, sim.kcode, sim.q0, sim._tmp_f, sim.variable_h, sim.hs)
    f = sim.kind[:n] == FLUID
    z = float(sim.comm.sum(float(np.sum(sim.m[:n][f] * sim._tmp_f[:n][f] ** 2))))
    return {"enstrophy_dissipation": sim.nu * z}


def body_diagnostics(sim):
    """The body acceleration's power and work, and the scene's functions of time (e.g. the frame angle)."""
    out = {}
    if sim.body is not None:
        out[f"{sim.body.name}_power"] = sim.body_pow
        out[f"{sim.body.name}_energy"] = sim.body_energy
    if sim.setup.time_diagnostics is not None:
        out.update(sim.setup.time_diagnostics(sim.time))
    return out


def particles(sim):
    """All particles sorted by id (copies) on rank 0; None on the other ranks."""
    extra = (SNAPSHOT_ACCELERATIONS if sim.snapshot_accelerations else ()) + sim._ghost_h
    out = gather_sorted(sim, ("x", "y", "u", "v", "rho", "kind") + extra)
    if out is not None:
        out["p"] = sim.eos.pressure(out["rho"])
        if sim.variable_h:
            out["h"] = out.pop("hs")
    return out
