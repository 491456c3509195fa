"""Guards (DESIGN: stop with a message naming the cause, the step and the time) and the input checks that
cross keys or depend on the scene's geometry.

guard_scan is the one compiled pass over the owned particles after each step; global_scan combines it over the
ranks; check_guards raises NumericalFailure on what it found. The checks raise InputError with one line that names
the key.
"""
import math

import numpy as np

from .errors import InputError, NumericalFailure
from .jit import njit
from .scenes.base import FLUID, wall_layers_needed


@njit(cache=True)
def guard_scan(n, kind, x, y, u, v, rho, ax, ay, rho_ref, walled_x, walled_y, xlo, xhi, ylo, yhi):
    """One pass over the owned particles: counts of non-finite values and of escaped fluid particles,
    max |rho/rho_ref - 1| (fluid), max speed, max |a| and max density (for the sound speed)."""
    bad = 0
    out = 0
    derr = 0.0
    v2 = 0.0
    a2 = 0.0
    rmax = 0.0
    for i in range(n):
        s = x[i] + y[i] + u[i] + v[i] + rho[i]
        if not math.isfinite(s):
            bad += 1
            continue
        rmax = max(rmax, rho[i])
        if kind[i] == 0:
            derr = max(derr, abs(rho[i] / rho_ref - 1.0))
            v2 = max(v2, u[i] * u[i] + v[i] * v[i])
            aa = ax[i] * ax[i] + ay[i] * ay[i]
            if math.isfinite(aa):
                a2 = max(a2, aa)
            else:
                bad += 1
            if (walled_x and (x[i] < xlo or x[i] > xhi)) or (walled_y and (y[i] < ylo or y[i] > yhi)):
                out += 1
    return bad, out, derr, math.sqrt(v2), math.sqrt(a2), rmax


def check_smoothing_length(p):
    """The cross-key rules of smoothing_length and omega_correction (one line, naming the key)."""
    if p["omega_correction"] and p["smoothing_length"] != "variable":
        raise InputError("omega_correction: true needs smoothing_length: variable (with a constant h, dh/drho = 0 "
                         "and Omega = 1 in 6.3.10)")
    if p["smoothing_length"] == "variable" and p["density"] == "summation":
        raise InputError("density: summation is not supported with smoothing_length: variable (the implicit "
                         "h-rho pair of Section 2.8); use density: continuity")


def check_wall_layers(p, support, n_boundary):
    """Wall particles need as many layers as the kernel support is deep (Section 2.6)."""
    need = wall_layers_needed(support, p["h_over_dp"])
    if n_boundary and p["wall_layers"] < need:
        raise InputError(f"wall_layers: {p['wall_layers']} layers are thinner than the kernel support "
                         f"{support:g}h = {support * p['h_over_dp']:g} dp ({p['kernel']}); h_over_dp = "
                         f"{p['h_over_dp']:g} needs wall_layers >= {need} (or leave wall_layers unset)")


def check_periodic_lengths(sim):
    """A periodic length must hold twice the ghost margin (a ghost must not be its own partner's image)."""
    for periodic, length, name in ((sim.periodic_x, sim.xhi - sim.xlo, "x"),
                                   (sim.periodic_y, sim.yhi - sim.ylo, "y")):
        if periodic and length < 2 * sim.margin:
            raise InputError(f"the periodic {name} length {length:.4g} is shorter than twice the ghost margin "
                             f"{sim.support:g}h(1+skin) = {sim.margin:.4g} ({sim.params['kernel']})")


def global_scan(sim):
    """guard_scan over the owned particles of every rank: (bad, out, derr, vmax, amax, rmax)."""
    bad, out, derr, vmax, amax, rmax = guard_scan(
        sim.n_real, sim.kind, sim.x, sim.y, sim.u, sim.v, sim.rho, sim.ax, sim.ay, sim.rho_fluid,
        not sim.periodic_x, not sim.periodic_y, *sim.escape_box)
    if sim.comm.size == 1:
        return bad, out, derr, vmax, amax, rmax
    counts = sim.comm.sum(np.array([bad, out], float))
    peaks = sim.comm.max(np.array([derr, vmax, amax, rmax]))
    return int(counts[0]), int(counts[1]), *map(float, peaks)


def check_guards(sim):
    """Stop (NumericalFailure, with the step and the time) on the first guard the last scan, sim._scan, tripped."""
    bad, out, derr, vmax, amax, rmax = sim._scan
    if bad:
        raise NumericalFailure(f"{bad} particles have non-finite position, velocity, density or acceleration",
                               sim.n_steps, sim.time)
    if out:
        raise NumericalFailure(f"{out} fluid particles left the domain", sim.n_steps, sim.time)
    if sim.setup.solid_test is not None:
        n = sim.n_real
        f = sim.kind[:n] == FLUID
        inside = int(sim.comm.sum(float(np.count_nonzero(
            sim.setup.solid_test(sim.x[:n][f], sim.y[:n][f], sim.time)))))
        if inside:
            raise NumericalFailure(f"{inside} fluid particles entered a wall", sim.n_steps, sim.time)
    if vmax > sim.eos.c0:
        raise NumericalFailure(f"max speed {vmax:.3g} exceeds the sound speed {sim.eos.c0:.3g} (Mach > 1)",
                               sim.n_steps, sim.time)
    if not derr <= sim.params["density_bound"]:
        raise NumericalFailure(f"max |rho/rho0 - 1| = {derr:.3g} exceeds density_bound = "
                               f"{sim.params['density_bound']:g}", sim.n_steps, sim.time)
