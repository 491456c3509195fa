"""The model (particles + physics) and its time stepping.

One step is the reversible leapfrog (2.7.6)-(2.7.11):

    r^1/2   = r^0 + dt/2 v^0                      (2.7.6)
    v^1/2   = v^0 + dt/2 F^(-1/2)                 (2.7.7)  F from the previous step (viscosity only)
    rho^1/2 = rho^0 + dt/2 D(r^0, v^0)            (2.7.8)  D from the end of the previous step
    v^1     = v^0 + dt F(r^1/2, v^1/2, rho^1/2)   (2.7.9)
    r^1     = r^1/2 + dt/2 v^1                    (2.7.10)
    rho^1   = rho^1/2 + dt/2 D(r^1, v^1)          (2.7.11)

so each step costs one full rate evaluation and one continuity-only pass. Both walk a half Verlet list of
radius 2h (1 + skin), rebuilt (with the cell sort and the ghosts) only when two particles may have approached
by more than the skin since the last rebuild (_needs_rebuild); in between only the ghosts are refreshed. Wall
particles keep their prescribed velocity (zeroth-order no-slip, Section 2.6) and evolve their density by
continuity like the fluid.
"""
import math

import numpy as np
from numba import njit

from . import rates
from .eos import Tait, eos_fields
from .errors import InputError, NumericalFailure
from .kernels import KERNEL_CODES, kernel_value
from .neighbours import (CellList, NeighbourList, find_ghosts, max_displacement2, permute, refresh_ghost_field,
                         refresh_ghost_positions, wrap_periodic)
from .scenes.base import FLUID
from .viscosity import SOFTENING, VISCOSITY_CODES, viscosity_parameter

SKIN = 0.2  # cell side and neighbour-list radius 2h (1 + SKIN)


# ------------------------------------------------------------------ integrator pieces (2.7.6)-(2.7.11)
@njit(cache=True)
def first_half(n, kind, x, y, u, v, rho, u0, v0, ax, ay, drho, dt):
    """(2.7.6)-(2.7.8); walls keep their velocity and position (moving walls are placed separately)."""
    hdt = 0.5 * dt
    for i in range(n):
        rho[i] += hdt * drho[i]
        if kind[i] == 0:
            u0[i] = u[i]
            v0[i] = v[i]
            x[i] += hdt * u[i]
            y[i] += hdt * v[i]
            u[i] += hdt * ax[i]
            v[i] += hdt * ay[i]


@njit(cache=True)
def second_half(n, kind, x, y, u, v, u0, v0, ax, ay, fx, fy, dt):
    """(2.7.9)-(2.7.10), with a uniform body force (fx, fy) on the fluid."""
    hdt = 0.5 * dt
    for i in range(n):
        if kind[i] == 0:
            u[i] = u0[i] + dt * (ax[i] + fx)
            v[i] = v0[i] + dt * (ay[i] + fy)
            x[i] += hdt * u[i]
            y[i] += hdt * v[i]


@njit(cache=True)
def shift_particles(n, kind, x, y, gcx, gcy, coef, cap):
    """Particle shifting (beyond the thesis; after Xu et al. 2009, Lind et al. 2012): move fluid particles
    down the gradient of particle concentration, dr = -coef grad C, each shift capped at `cap`."""
    for i in range(n):
        if kind[i] == 0:
            dx = -coef * gcx[i]
            dy = -coef * gcy[i]
            d = math.sqrt(dx * dx + dy * dy)
            if d > cap:
                dx *= cap / d
                dy *= cap / d
            x[i] += dx
            y[i] += dy


@njit(cache=True)
def add_half_rate(n, rho, drho, dt):
    for i in range(n):
        rho[i] += 0.5 * dt * drho[i]  # (2.7.11)


@njit(cache=True)
def fluid_power(n, kind, m, u, v, ax, ay):
    """sum over fluid of m_a v_a . a_a (2.9.8, 2.9.9)."""
    s = 0.0
    for i in range(n):
        if kind[i] == 0:
            s += m[i] * (u[i] * ax[i] + v[i] * ay[i])
    return s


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


REAL_FLOAT = ("u0", "v0", "ax", "ay", "drho", "avx", "avy", "gcx", "gcy", "xw0", "yw0")
SHARED_FLOAT = ("x", "y", "u", "v", "rho", "m", "p", "pr2", "cs")  # arrays that also hold ghosts
INT_FIELDS = ("kind", "id", "group")


class Simulation:
    """State + physics + time stepping. Build it with solver.build(scene, overrides)."""

    def __init__(self, setup, params):
        self.params = dict(params)
        self.setup = setup
        p = self.params
        dp = setup.dp
        self.dp = dp
        self.h = p["h_over_dp"] * dp
        self.nu = setup.nu if p["viscosity"] != "none" else 0.0
        self.rho_fluid = setup.rho_fluid
        self.U = setup.velocity_scale
        c0 = p["sound_speed"] * self.U
        self.eos = Tait(rho0=p["rho0_ratio"] * self.rho_fluid, c0=c0)
        self.c_fluid = float(self.eos.sound_speed(self.rho_fluid))
        self.kcode = KERNEL_CODES[p["kernel"]]
        self.q0 = float(p["q0"]) if p["kernel"] == "generalised_cubic" else 1.0
        self.vcode = VISCOSITY_CODES[p["viscosity"]]
        self.visc_a = viscosity_parameter(p["viscosity"], self.nu, self.h, self.c_fluid, p["kernel"], self.q0)
        self.ac_eps = float(p["anticlump"])
        self.ac_n = float(p["anticlump_n"])
        self.ac_winv = 1.0 / kernel_value(self.kcode, dp / self.h, self.q0) if self.ac_eps > 0 else 0.0
        self.summation = p["density"] == "summation"
        # shifting: dr = -shift * h^2 * grad C per step (capped at 0.05 h); 0 = off (the thesis method)
        self.shift_coef = float(p["shifting"]) * self.h ** 2
        self.body_force = tuple(float(f) for f in setup.body_force)
        self.forcing = setup.forcing
        self.xlo, self.xhi, self.ylo, self.yhi = (float(t) for t in setup.domain)
        self.periodic_x, self.periodic_y = (bool(t) for t in setup.periodic)
        self.moving_groups = [g for g, w in enumerate(setup.wall_motions) if w.moves]
        # first-order no-slip for plane walls that do not move (Section 2.6); wall_order 0 = zeroth order
        planes = [w.plane if (w.plane is not None and not w.moves and p["wall_order"] == 1) else None
                  for w in setup.wall_motions]
        self.plane_nx = np.array([pl[0] if pl else 0.0 for pl in planes] + [0.0])
        self.plane_ny = np.array([pl[1] if pl else 0.0 for pl in planes] + [0.0])
        self.plane_c = np.array([pl[2] if pl else 0.0 for pl in planes] + [0.0])
        # index by group (-1 for fluid maps to the last entry, -1)
        self.plane_of_group = np.array([g if pl else -1 for g, pl in enumerate(planes)] + [-1], np.int64)
        # kind seen by the pair loops: 0 fluid, 1 wall, 2 sliding wall (index by group; fluid -> last entry)
        self.loop_kind_of_group = np.array([2 if w.kind == "slide" else 1 for w in setup.wall_motions] + [0], np.int8)
        pad = p["wall_layers"] * dp
        self.escape_box = (self.xlo - pad, self.xhi + pad, self.ylo - pad, self.yhi + pad)

        n = setup.x.shape[0]
        self.n_real = n
        self.n_fluid = int(np.count_nonzero(setup.kind == FLUID))
        self.n_boundary = n - self.n_fluid
        self.cells = CellList(2.0 * self.h, SKIN)
        self.margin = self.cells.reach_length
        if self.periodic_x and (self.xhi - self.xlo) < 2 * self.margin:
            raise InputError("the periodic x length is shorter than twice the ghost margin 2h(1+skin)")
        if self.periodic_y and (self.yhi - self.ylo) < 2 * self.margin:
            raise InputError("the periodic y length is shorter than twice the ghost margin 2h(1+skin)")
        edge = 0
        if self.periodic_x:
            edge += 2 * (self.yhi - self.ylo + 2 * pad)
        if self.periodic_y:
            edge += 2 * (self.xhi - self.xlo + 2 * pad)
        self.ghost_cap = int(1.5 * edge * self.margin / dp ** 2) + 64 if edge else 0
        self._allocate(setup)

        self.time = 0.0
        self.n_steps = 0
        self.viscous_energy = 0.0
        self.external_energy = 0.0
        self.smoothing_energy = 0.0
        self.last_dt = 0.0
        self.dt_limiter = ""
        self.n_pairs = 0
        self._wall_angle = {}
        self._built_x = None
        self._rebuild()
        self._evaluate_full(initial=True)  # F(r^0) stands in for F^(-1/2) in the first step
        self._place_moving_walls(0.0)
        self._scan = guard_scan(self.n_real, self.kind, self.x, self.y, self.u, self.v, self.rho, self.ax,
                                self.ay, self.rho_fluid, not self.periodic_x, not self.periodic_y,
                                *self.escape_box)

    # -------------------------------------------------------------- arrays
    def _allocate(self, s):
        n = self.n_real
        cap = n + self.ghost_cap
        for name in SHARED_FLOAT:
            setattr(self, name, np.zeros(cap))
        for name in REAL_FLOAT:
            setattr(self, name, np.zeros(n))
        self.x[:n], self.y[:n], self.u[:n], self.v[:n] = s.x, s.y, s.u, s.v
        self.rho[:n], self.m[:n] = s.rho, s.m
        self.xw0[:], self.yw0[:] = s.x, s.y
        self.kind = s.kind.copy()
        self.id = np.arange(n, dtype=np.int64)
        self.group = s.group.copy()
        self.ghost_src = np.zeros(self.ghost_cap, np.int64)
        self.ghost_sx = np.zeros(self.ghost_cap)
        self.ghost_sy = np.zeros(self.ghost_cap)
        self.bplane = np.full(cap, -1, np.int64)
        self.kind_all = np.zeros(cap, np.int8)  # kind of owned and ghost particles, for the pair loops
        self.n_ghost = 0
        self.nlist = NeighbourList(self.cells.reach_length, 2.0 * self.h)  # half Verlet list + loop accumulators
        self._tmp_f = np.zeros(n)
        self._tmp_i = {np.dtype(np.int8): np.zeros(n, np.int8), np.dtype(np.int64): np.zeros(n, np.int64),
                       np.dtype(np.int16): np.zeros(n, np.int16)}

    def _reorder(self, order):
        n = self.n_real
        for name in SHARED_FLOAT[:6] + REAL_FLOAT:
            arr = getattr(self, name)
            permute(arr, order, n, self._tmp_f)
            arr[:n] = self._tmp_f
        for name in INT_FIELDS:
            arr = getattr(self, name)
            tmp = self._tmp_i[arr.dtype]
            permute(arr, order, n, tmp)
            arr[:] = tmp

    # -------------------------------------------------------------- neighbours
    def _rebuild(self):
        n = self.n_real
        if self.periodic_x or self.periodic_y:
            wrap_periodic(self.x, self.y, n, self.periodic_x, self.periodic_y,
                          self.xlo, self.xhi, self.ylo, self.yhi)
        try:
            order = self.cells.sort_order(self.x, self.y, n)
        except RuntimeError as e:
            raise NumericalFailure(str(e), self.n_steps, self.time) from None
        self._reorder(order)
        if self.ghost_cap:
            while True:
                g = find_ghosts(self.x, self.y, n, self.periodic_x, self.periodic_y, self.xlo, self.xhi,
                                self.ylo, self.yhi, self.margin, self.ghost_src, self.ghost_sx, self.ghost_sy)
                if g >= 0:
                    break
                self._grow_ghosts(-g)
            self.n_ghost = g
            refresh_ghost_positions(self.x, self.y, n, g, self.ghost_src, self.ghost_sx, self.ghost_sy)
            refresh_ghost_field(self.m, n, g, self.ghost_src)
        self.bplane[:n] = self.plane_of_group[self.group]
        self.kind_all[:n] = self.loop_kind_of_group[self.group]
        if self.n_ghost:
            refresh_ghost_field(self.bplane, n, self.n_ghost, self.ghost_src)
            refresh_ghost_field(self.kind_all, n, self.n_ghost, self.ghost_src)
        try:
            self.cells.build(self.x, self.y, n + self.n_ghost)
        except RuntimeError as e:
            raise NumericalFailure(str(e), self.n_steps, self.time) from None
        self.nlist.build(self.x, self.y, n, self.cells)
        self._built_x = self.x[:n].copy()
        self._built_y = self.y[:n].copy()

    def _grow_ghosts(self, need):
        self.ghost_cap = int(need * 1.3) + 64
        cap = self.n_real + self.ghost_cap
        for name in SHARED_FLOAT:
            old = getattr(self, name)
            new = np.zeros(cap)
            new[:self.n_real] = old[:self.n_real]
            setattr(self, name, new)
        self.ghost_src = np.zeros(self.ghost_cap, np.int64)
        self.ghost_sx = np.zeros(self.ghost_cap)
        self.ghost_sy = np.zeros(self.ghost_cap)
        self.bplane = np.full(cap, -1, np.int64)
        self.kind_all = np.zeros(cap, np.int8)

    def _refresh_ghosts(self, positions=True):
        n, g = self.n_real, self.n_ghost
        if not g:
            return
        if positions:
            refresh_ghost_positions(self.x, self.y, n, g, self.ghost_src, self.ghost_sx, self.ghost_sy)
        for f in (self.u, self.v, self.rho):
            refresh_ghost_field(f, n, g, self.ghost_src)

    def _needs_rebuild(self):
        """True when two particles may have approached by more than the skin since the last rebuild (twice the
        largest displacement): the neighbour list and the ghosts no longer hold every pair closer than 2h."""
        d2 = max_displacement2(self.x, self.y, self._built_x, self._built_y, self.n_real)
        return 2.0 * math.sqrt(d2) > self.cells.skin_length

    # -------------------------------------------------------------- rates
    def _summation_density(self, shepard):
        nl = self.nlist
        rates.density_sum(self.n_real, self.x, self.y, self.m, nl.nbr_start, nl.nbr_index, *nl.chunks(), nl.acc(2),
                          self.h, self.kcode, self.q0, shepard, self.rho)

    def _evaluate_full(self, initial=False):
        """F and D at the current (half-step) state; returns the viscous power."""
        n = self.n_real
        if not initial and self._needs_rebuild():
            self._rebuild()
        self._refresh_ghosts()
        if self.summation:
            self._summation_density(False)
            self._refresh_ghosts(positions=False)
        nt = n + self.n_ghost
        e = self.eos
        eos_fields(nt, self.rho, e.rho0, e.B, e.c0, self.pr2, self.cs, self.p)
        nl = self.nlist
        self.n_pairs = rates.full_rates(
            n, self.x, self.y, self.u, self.v, self.rho, self.m, self.pr2, self.cs, nl.nbr_start, nl.nbr_index,
            *nl.chunks(), nl.acc(8), self.h, self.kcode, self.q0, self.vcode, self.visc_a, SOFTENING,
            self.nu, self.ac_eps, self.ac_n, self.ac_winv, self.shift_coef > 0, self.n_boundary > 0, self.kind_all, self.bplane,
            self.plane_nx, self.plane_ny, self.plane_c, self.params["wall_beta_max"], self.drho, self.ax, self.ay,
            self.avx, self.avy, self.gcx, self.gcy)
        return fluid_power(n, self.kind, self.m, self.u, self.v, self.avx, self.avy)

    def _evaluate_density_rate(self):
        self._refresh_ghosts(positions=False)
        nl = self.nlist
        rates.density_rate(self.n_real, self.x, self.y, self.u, self.v, self.m, self.n_boundary > 0, self.kind_all,
                           nl.nbr_start, nl.nbr_index, *nl.chunks(), nl.acc(1), self.h, self.kcode, self.q0,
                           self.drho)

    # -------------------------------------------------------------- walls
    def _place_moving_walls(self, t):
        for g in self.moving_groups:
            w = self.setup.wall_motions[g]
            sel = self.group == g
            if w.kind == "translate":
                self.x[:self.n_real][sel] = self.xw0[sel] + w.velocity[0] * t
                self.y[:self.n_real][sel] = self.yw0[sel] + w.velocity[1] * t
                self.u[:self.n_real][sel] = w.velocity[0]
                self.v[:self.n_real][sel] = w.velocity[1]
            else:  # rotate: theta(t) = int_0^t omega dt, accumulated by the step
                th = self._wall_angle.get(g, 0.0)
                om = w.omega_at(t)
                cx, cy = w.centre
                dx, dy = self.xw0[sel] - cx, self.yw0[sel] - cy
                ct, st = math.cos(th), math.sin(th)
                xr = cx + ct * dx - st * dy
                yr = cy + st * dx + ct * dy
                self.x[:self.n_real][sel] = xr
                self.y[:self.n_real][sel] = yr
                self.u[:self.n_real][sel] = -om * (yr - cy)
                self.v[:self.n_real][sel] = om * (xr - cx)

    def _advance_wall_angles(self, t, dt):
        for g in self.moving_groups:
            w = self.setup.wall_motions[g]
            if w.kind == "rotate":
                # midpoint rule for theta = int omega dt
                self._wall_angle[g] = self._wall_angle.get(g, 0.0) + dt * w.omega_at(t + 0.5 * dt)

    # -------------------------------------------------------------- time step
    def timestep_limits(self):
        """The three conditions: (2.7.12) Courant, (2.7.13) viscous, force; with the scene's factors."""
        p = self.params
        bad, out, derr, vmax, amax, rmax = self._scan
        cmax = float(self.eos.sound_speed(max(rmax, self.rho_fluid)))
        lim = {"courant (2.7.12)": p["cfl"] * self.h / (2.0 * cmax)}
        if self.nu > 0:
            # the artificial-viscosity forms also carry a bulk part 2 nu grad(div v) (see viscosity.py), so
            # compressive modes diffuse with 3 nu: (2.7.13) uses that for them
            # and so does the extrapolated first-order wall (its beta up to wall_beta_max stiffens the wall rows)
            plain = self.vcode == rates.VISC_MORRIS and not np.any(self.plane_of_group >= 0)
            nu_eff = self.nu if plain else 3.0 * self.nu
            lim["viscous (2.7.13)"] = p["visc_factor"] * self.h ** 2 / nu_eff
        if amax > 0:
            lim["force"] = p["force_factor"] * math.sqrt(self.h / amax)
        return lim

    def next_dt(self):
        if self.params["dt"] > 0:
            self.dt_limiter = "fixed"
            return self.params["dt"]
        lim = self.timestep_limits()
        self.dt_limiter = min(lim, key=lim.get)
        return lim[self.dt_limiter]

    # -------------------------------------------------------------- one step
    def step(self, dt):
        n = self.n_real
        t = self.time
        first_half(n, self.kind, self.x, self.y, self.u, self.v, self.rho, self.u0, self.v0, self.ax, self.ay,
                   self.drho, dt)
        if self.moving_groups:
            self._advance_wall_angles(t, 0.5 * dt)
            self._place_moving_walls(t + 0.5 * dt)
        p_visc = self._evaluate_full()
        fx, fy = self.body_force
        p_ext = 0.0
        if fx or fy:
            p_ext = self._body_force_power(fx, fy)  # (2.9.9) at the half step
        if self.forcing is not None:
            p_ext += self.forcing(self)
        second_half(n, self.kind, self.x, self.y, self.u, self.v, self.u0, self.v0, self.ax, self.ay, fx, fy, dt)
        if self.shift_coef > 0:
            shift_particles(n, self.kind, self.x, self.y, self.gcx, self.gcy, self.shift_coef, 0.05 * self.h)
        if self.moving_groups:
            self._advance_wall_angles(t + 0.5 * dt, 0.5 * dt)
            self._place_moving_walls(t + dt)
        self.time = t + dt
        self.n_steps += 1
        self.last_dt = dt
        self.viscous_energy -= dt * p_visc
        self.external_energy += dt * p_ext
        if self._needs_rebuild():
            self._rebuild()
        else:
            self._refresh_ghosts()
        if self.summation:
            self._refresh_ghosts(positions=False)
            self._summation_density(False)
        else:
            self._evaluate_density_rate()
            add_half_rate(n, self.rho, self.drho, dt)
        every = self.params["reinit_every"]
        if every and self.n_steps % every == 0:
            before = self.elastic_energy()
            self._refresh_ghosts(positions=False)
            self._summation_density(True)  # (6.3.4)
            self.smoothing_energy += before - self.elastic_energy()
        self._scan = guard_scan(n, self.kind, self.x, self.y, self.u, self.v, self.rho, self.ax, self.ay,
                                self.rho_fluid, not self.periodic_x, not self.periodic_y, *self.escape_box)
        self.check_guards()

    def _body_force_power(self, fx, fy):
        f = self.kind[:self.n_real] == FLUID
        return float(np.sum(self.m[:self.n_real][f] * (fx * self.u[:self.n_real][f] + fy * self.v[:self.n_real][f])))

    def check_guards(self):
        bad, out, derr, vmax, amax, rmax = self._scan
        if bad:
            raise NumericalFailure(f"{bad} particles have non-finite position, velocity, density or acceleration",
                                   self.n_steps, self.time)
        if out:
            raise NumericalFailure(f"{out} fluid particles left the domain", self.n_steps, self.time)
        if vmax > self.eos.c0:
            raise NumericalFailure(f"max speed {vmax:.3g} exceeds the sound speed {self.eos.c0:.3g} (Mach > 1)",
                                   self.n_steps, self.time)
        if not derr <= self.params["density_bound"]:
            raise NumericalFailure(f"max |rho/rho0 - 1| = {derr:.3g} exceeds density_bound = "
                                   f"{self.params['density_bound']:g}", self.n_steps, self.time)

    def advance(self, n_steps):
        for _ in range(n_steps):
            self.step(self.next_dt())

    def reverse_velocities(self):
        """v -> -v for every fluid particle; D and the stored F flip/stay so the leapfrog runs backwards."""
        f = self.kind == FLUID
        n = self.n_real
        self.u[:n][f] *= -1.0
        self.v[:n][f] *= -1.0
        self.drho[:] *= -1.0  # D is linear in v

    # -------------------------------------------------------------- diagnostics
    def elastic_energy(self):
        n = self.n_real
        return float(np.sum(self.m[:n] * self.eos.elastic_energy_per_mass(self.rho[:n], self.rho_fluid)))

    def diagnostics(self):
        n = self.n_real
        f = self.kind == FLUID
        m, x, y, u, v, rho = (a[:n][f] for a in (self.m, self.x, self.y, self.u, self.v, self.rho))
        ke = 0.5 * float(np.sum(m * (u * u + v * v)))
        el = self.elastic_energy()
        xc = 0.5 * (self.xlo + self.xhi)
        yc = 0.5 * (self.ylo + self.yhi)
        return {
            "kinetic_energy": ke,
            "elastic_energy": el,
            "viscous_energy": self.viscous_energy,
            "external_energy": self.external_energy,
            "smoothing_energy": self.smoothing_energy,
            "total_energy": ke + el + self.viscous_energy + self.smoothing_energy - self.external_energy,
            "momentum_x": float(np.sum(m * u)),
            "momentum_y": float(np.sum(m * v)),
            "angular_momentum": float(np.sum(m * ((x - xc) * v - (y - yc) * u))),
            "mean_density": float(rho.mean()),
            "max_density_error": float(np.max(np.abs(rho / self.rho_fluid - 1.0))),
            "dt": self.last_dt,
        }

    def particles(self):
        """Owned particles sorted by id (copies)."""
        n = self.n_real
        order = np.argsort(self.id)
        out = {k: getattr(self, k)[:n][order].copy() for k in ("x", "y", "u", "v", "rho")}
        out["p"] = self.eos.pressure(out["rho"])
        out["id"] = self.id[order].copy()
        out["kind"] = self.kind[order].copy()
        return out

    # -------------------------------------------------------------- checkpoint
    def state_dict(self):
        n = self.n_real
        d = {name: getattr(self, name)[:n].copy() for name in SHARED_FLOAT[:6] + REAL_FLOAT + INT_FIELDS}
        d["scalars"] = np.array([self.time, self.n_steps, self.viscous_energy, self.external_energy,
                                 self.smoothing_energy, self.last_dt])
        d["wall_angles"] = np.array([self._wall_angle.get(g, 0.0) for g in range(len(self.setup.wall_motions))])
        d["built_x"] = self._built_x.copy()  # positions at the last rebuild: the neighbour-list schedule
        d["built_y"] = self._built_y.copy()
        return d

    def load_state_dict(self, d):
        n = self.n_real
        for name in SHARED_FLOAT[:6] + REAL_FLOAT + INT_FIELDS:
            getattr(self, name)[:n] = d[name]
        s = d["scalars"]
        self.time, self.n_steps = float(s[0]), int(s[1])
        self.viscous_energy, self.external_energy, self.smoothing_energy, self.last_dt = map(float, s[2:6])
        self._wall_angle = {g: float(a) for g, a in enumerate(d["wall_angles"])}
        if "built_x" in d:
            # rebuild at the positions of the saved run's last rebuild (the sort is then the identity), so the
            # particle order, ghosts, neighbour list and rebuild schedule are those of an uninterrupted run
            x, y = self.x[:n].copy(), self.y[:n].copy()
            self.x[:n], self.y[:n] = d["built_x"], d["built_y"]
            self._rebuild()
            self.x[:n], self.y[:n] = x, y
            self._refresh_ghosts()
        else:
            self._rebuild()
        self._scan = guard_scan(n, self.kind, self.x, self.y, self.u, self.v, self.rho, self.ax, self.ay,
                                self.rho_fluid, not self.periodic_x, not self.periodic_y, *self.escape_box)
