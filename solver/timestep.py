"""The time step: the conditions (2.7.12) Courant, (2.7.13) viscous, the force condition and, with boundary-force
particles, (2.7.14), each with the scene's factor; or a fixed dt.
"""
import math

import numpy as np

from . import rates


def timestep_limits(sim):
    """The three conditions: (2.7.12) Courant, (2.7.13) viscous, force; with the scene's factors."""
    p = sim.params
    bad, out, derr, vmax, amax, rmax = sim._scan
    h = sim._h_min()  # min_a of (2.7.12), (2.7.13) and the force condition
    cmax = float(sim.eos.sound_speed(max(rmax, sim.rho_fluid)))
    lim = {"courant (2.7.12)": p["cfl"] * h / (2.0 * cmax)}
    if sim.nu > 0:
        # the artificial-viscosity forms also carry a bulk part 2 nu grad(div v) (see viscosity.py), so
        # compressive modes diffuse with 3 nu: (2.7.13) uses that for them
        # and so does the extrapolated first-order wall (its beta up to wall_beta_max stiffens the wall rows)
        plain = sim.vcode == rates.VISC_MORRIS and not np.any(sim.plane_of_group >= 0)
        nu_eff = sim.nu if plain else 3.0 * sim.nu
        lim["viscous (2.7.13)"] = p["visc_factor"] * h ** 2 / nu_eff
    if amax > 0:
        lim["force"] = p["force_factor"] * math.sqrt(h / amax)
    if sim.bforce is not None and math.isfinite(sim._bf_nmin):
        # (2.7.14) dt3 = min N / (0.1 c_s): boundary_dt_factor (10 as printed) min N / c0 over the repelling pairs
        lim["boundary (2.7.14)"] = sim.bforce.dt_factor * sim._bf_nmin / sim.eos.c0
    return lim


def next_dt(sim):
    """The next step's dt: the fixed one (params dt, else the scene's), or the smallest limit; sets dt_limiter."""
    if sim.params["dt"] > 0:
        sim.dt_limiter = "fixed"
        return sim.params["dt"]
    if sim.fixed_dt > 0:
        sim.dt_limiter = "fixed by the scene"
        return sim.fixed_dt
    lim = timestep_limits(sim)
    sim.dt_limiter = min(lim, key=lim.get)
    return lim[sim.dt_limiter]
