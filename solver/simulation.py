"""The model (particles + physics) and its time stepping.

One step is the reversible leapfrog (2.7.6)-(2.7.11):

    r^1/2   = r^0 + dt/2 v^0                      (2.7.6)
    v^1/2   = v^0 + dt/2 (F^(-1/2) + f)           (2.7.7)  F from the previous step, f the body force
    rho^1/2 = rho^0 + dt/2 D(r^0, v^0)            (2.7.8)  D from the end of the previous step
    v^1     = v^0 + dt F(r^1/2, v^1/2, rho^1/2)   (2.7.9)
    r^1     = r^1/2 + dt/2 v^1                    (2.7.10)
    rho^1   = rho^1/2 + dt/2 D(r^1, v^1)          (2.7.11)

so each step costs one full rate evaluation and one continuity-only pass. Both walk a half Verlet list of
radius S h (1 + skin), S h the kernel support (2h; 3h for the quintic spline), rebuilt (with the cell sort and the
ghosts) only when two particles may have approached by more than the skin since the last rebuild
(_prepare_pairs); in between only the ghosts are refreshed. Wall
particles keep their prescribed velocity and evolve their density by continuity like the fluid (also with
summation density: their kernel sums are truncated). Plane walls that do not move use Morris et al.'s
first-order extrapolation in the viscous term (wall_order 1, the sphmix method) or the thesis' zeroth-order
condition (wall_order 0: the wall particles simply carry the wall velocity, Sections 2.6 and 5.1).

Energy ledger (2.9): kinetic + elastic + dissipated (viscous, density smoothing) - booked work (body force and
forcing, moving walls and lids, anti-clumping, shifting) is `total_energy`; `energy_residual` is its change
since t = 0, which only the time discretisation of the pressure / continuity pair leaves (second order in dt).
The work terms use the time-centred velocity (v^0 + v^1)/2, so the kinetic energy change of a step is split
among them exactly; `pressure_power`, `viscous_power` and `forcing_power` are that split for the last step.

A forcing (solver/forcing.py, Section 6.1.1) advances its amplitudes once per step with the step's dt and adds
F(r^1/2) to the half-step accelerations (6.1.6); its work is `forcing_energy` (part of `external_energy`). docs/energy.md derives the wall terms.
A body acceleration (setup.body_acceleration, e.g. the rotating frame of solver/frame.py, Section 6.6) is evaluated
in the same place at (r^1/2, v^1/2, t + dt/2) into bax, bay and booked the same way as NAME_energy (NAME_power the
last step's), also part of `external_energy`.

The class holds the state and the physics options and reads as the step; its parts live beside it, as functions of
the simulation that the class names as its methods (so their names and callers stay): solver/integrator.py (the
compiled leapfrog and ledger kernels), density.py (end-of-step density, mean density, shifting), wall_motion.py,
timestep.py, guards.py, diagnostics.py, checkpoint.py, and particle_arrays.py (which arrays a particle carries).
"""
import math

import numpy as np

from . import checkpoint, density, density_rates, guards, parallel, rates, timestep, wall_motion
from . import diagnostics as diag
from .boundary_force import BoundaryForce
from .density import shift_increments
from .eos import Tait, eos_fields
from .errors import NumericalFailure
from .integrator import add_forcing, body_power, first_half, second_half, step_powers
from .jit import apply_parallel_chunksize
from .kernels import KERNEL_CODES, KERNEL_SUPPORT, generalised_cubic_code, kernel_value
from .kernels import shift_peak
from .particle_arrays import (BFORCE_FLOAT, CARRIED_FOR_SNAPSHOTS, FORCING_FLOAT, REAL_FLOAT, SHARED_FLOAT,
                              STATE_FIELDS, TEMP_FLOAT, capacity)
from .neighbours import SKIN, CellList, NeighbourList, max_displacement2, permute, wrap_periodic
from .scenes.base import FLUID
from .viscosity import SOFTENING, VISCOSITY_CODES, viscosity_parameter


DIMENSION = 2  # d of (2.8.1) and of dh/drho = -h/(d rho) in (6.3.10)
SHIFT_SAFETY = 0.9  # shifting's kappa at most this fraction of the stability bound 2 / max (kh)^2 W^(kh)
H_CAP_DENSITY_DROP = 0.5  # the cells are sized for h up to h (1 - min(density_bound, this))^(-1/2)


class Simulation:
    """State + physics + time stepping. Build it with solver.build(scene, overrides).

    Under MPI each rank holds the particles of its block (solver/parallel.py); every method is then
    collective (all ranks call it) and diagnostics, guards and the time step are global."""

    def __init__(self, setup, params, comm=None):
        apply_parallel_chunksize()
        self.params = dict(params)
        self.setup = setup
        self.comm = comm if comm is not None else parallel.world()
        p = self.params
        dp = setup.dp
        self.dp = dp
        self.h = p["h_over_dp"] * dp
        self._set_smoothing_length(p)
        self._set_physics(p, setup)
        self._set_geometry(p, setup)
        self.domain = self._decompose(setup)
        self._allocate(setup)
        self._zero_ledger()
        self._rebuild()
        self._evaluate_full(initial=True)  # F(r^0) stands in for F^(-1/2) in the first step
        self._apply_forcing(0.0)
        self._place_moving_walls(0.0)
        self._scan = self._global_scan()
        self.energy0 = 0.0
        self.energy0 = self.diagnostics()["total_energy"]

    def _set_smoothing_length(self, p):
        """Constant or variable h (Section 2.8) and what depends on which it is."""
        guards.check_smoothing_length(p)
        # variable h (Section 2.8): h_a = sigma (m_a/rho_a)^(1/d) with sigma = h_over_dp, so h_a = self.h at the
        # lattice density (m = rho dp^2); self.h is then the reference h (viscosity mapping, shifting)
        self.variable_h = p["smoothing_length"] == "variable"
        self.omega_correction = bool(p["omega_correction"])
        self.sigma = float(p["h_over_dp"])
        # cells and ghost margin: for the largest h the density guard lets a fluid particle reach
        self.h_cap = self.h / math.sqrt(1.0 - min(p["density_bound"], H_CAP_DENSITY_DROP)) \
            if self.variable_h else self.h
        self.h_built = self.h  # the h_max the neighbour list was last built for
        self.state_fields = STATE_FIELDS + (("hs",) if self.variable_h else ())
        self._ghost_h = ("hs",) if self.variable_h else ()

    def _set_physics(self, p, setup):
        """EOS, kernel, viscosity, anti-clumping, density mode and shifting options."""
        dp = self.dp
        self.nu = setup.nu if p["viscosity"] != "none" else 0.0
        self.rho_fluid = setup.rho_fluid
        self.U = setup.velocity_scale
        c0 = p["sound_speed"] * self.U
        self.eos = Tait(rho0=p["rho0_ratio"] * self.rho_fluid, c0=c0)
        self.c_fluid = float(self.eos.sound_speed(self.rho_fluid))
        self.kcode = (generalised_cubic_code(p["generalised_cubic_beta"]) if p["kernel"] == "generalised_cubic"
                      else KERNEL_CODES[p["kernel"]])
        self.support = KERNEL_SUPPORT[p["kernel"]]  # kernel radius / h: every support test below scales with it
        self.q0 = float(p["q0"]) if p["kernel"] == "generalised_cubic" else 1.0
        self.vcode = VISCOSITY_CODES[p["viscosity"]]
        self.visc_a = viscosity_parameter(p["viscosity"], self.nu, self.h, self.c_fluid, p["kernel"], self.q0,
                                          p["viscosity_calibration"], p["h_over_dp"])
        self.vsig_w = 2.0 if p["signal_velocity"] == "thesis" else 0.0
        self.ac_eps = float(p["anticlump"])
        self.ac_n = int(p["anticlump_n"])
        self.ac_form = 1 if p["anticlump_form"] == "monaghan" else 0
        self.ac_tension = float(p["anticlump_tension"]) if self.ac_form == 1 else 0.0
        self.anticlump = self.ac_eps > 0 or self.ac_tension > 0
        self.ac_winv = 1.0 / kernel_value(self.kcode, dp / self.h, self.q0) if self.anticlump else 0.0
        self.summation = p["density"] == "summation"
        # shifting (beyond the thesis): dr = -kappa h^2 grad C with kappa = A U dt / h, capped at 90 % of the
        # bound 2/peak above which a displacement mode grows (kernels.shift_peak); 0 = off
        self.shift_A = float(p["shifting"])
        self.shift_kappa_max = SHIFT_SAFETY * 2.0 / shift_peak(p["kernel"], self.q0) if self.shift_A > 0 else 0.0
        self.shift_kappa = 0.0  # of the last step
        self.shift_taylor_velocity = p["shift_velocity"] == "taylor"
        self.shift_density_mean = p["shift_density"] == "mean"
        # with a constant h and continuity density the shift's kernel-sum changes ride on the D passes at r^1 and
        # at the shifted positions (density_rates.density_rate's second rate): two walks of the list in place of four
        self.shift_fused = (self.shift_A > 0 and not self.variable_h and not self.summation
                            and not self.omega_correction)

    def _set_geometry(self, p, setup):
        """Domain, periodicity, walls, forcing, cells and ghost margin (checked against the periodic lengths), boundary-force particles."""
        dp = self.dp
        self.body_force = tuple(float(f) for f in setup.body_force)
        self.forcing = setup.forcing  # an object like forcing.LillyForcing, or None
        self.body = setup.body_acceleration  # an object like frame.SpinningFrame, or None
        self.fixed_dt = float(setup.fixed_dt)
        self.xlo, self.xhi, self.ylo, self.yhi = (float(t) for t in setup.domain)
        self.periodic_x, self.periodic_y = (bool(t) for t in setup.periodic)
        self.moving_groups = [g for g, w in enumerate(setup.wall_motions) if w.moves]
        # first-order no-slip for plane walls that do not move (Section 2.6), and the loops' wall kinds
        (self.plane_nx, self.plane_ny, self.plane_c, self.plane_of_group,
         self.loop_kind_of_group) = wall_motion.wall_planes(setup.wall_motions, p["wall_order"])
        pad = p["wall_layers"] * dp
        self.escape_box = (self.xlo - pad, self.xhi + pad, self.ylo - pad, self.yhi + pad)
        self.snapshot_accelerations = bool(p.get("snapshot_accelerations", False))
        self.carried = self.state_fields + (CARRIED_FOR_SNAPSHOTS if self.snapshot_accelerations else ())

        self.n_fluid = int(np.count_nonzero(setup.kind == FLUID))  # global counts
        self.n_boundary = setup.x.shape[0] - self.n_fluid
        self.fluid_mass = float(np.sum(setup.m[setup.kind == FLUID]))
        guards.check_wall_layers(p, self.support, self.n_boundary)
        # walls that feed work into the fluid: lids (slide) and moving walls
        self.wallpow = any(w.kind in ("slide", "translate", "rotate") for w in setup.wall_motions) and \
            bool(self.n_boundary)
        self.cells = CellList(self.support * self.h_cap, SKIN, origin=(self.xlo, self.ylo))
        self.margin = self.cells.reach_length
        guards.check_periodic_lengths(self)
        # boundary-force particles (Section 2.6, solver/boundary_force.py): every rank holds them all
        self.bforce = None if setup.boundary_particles is None else \
            BoundaryForce(setup.boundary_particles, setup, p, self.support, self.h_cap)

    def _zero_ledger(self):
        """t = 0, step 0 and an empty energy ledger (2.9)."""
        self.time = 0.0
        self.n_steps = 0
        self.viscous_energy = 0.0
        self.external_energy = 0.0
        self.smoothing_energy = 0.0
        self.wall_energy = 0.0
        self.anticlump_energy = 0.0
        self.shifting_energy = 0.0
        self.forcing_energy = 0.0
        self.body_energy = 0.0  # the body acceleration's work
        self.powers = np.zeros(3)  # (pressure, viscous, forcing) power of the last step
        self.body_pow = 0.0  # the body acceleration's power in the last step
        self.boundary_energy = 0.0  # the work of the boundary-force particles' repulsion (2.6.1)
        self.boundary_pow = 0.0  # its power in the last step
        self._bf_wall_pow = 0.0  # the viscous power of the boundary-force particles' walls at the last evaluation
        self._bf_nmin = math.inf  # min N of the repelling pairs at the last evaluation (2.7.14)
        self.last_dt = 0.0
        self.dt_limiter = ""
        self.n_pairs = 0
        self._wall_angle = {}

    # -------------------------------------------------------------- ranks
    def _decompose(self, s):
        """The block decomposition (Section 2.12): the box a periodic direction wraps on, or the walled
        region, cut into px x py blocks; px x py chosen for the shortest block perimeter unless given."""
        ex = self.escape_box
        x0, x1 = (self.xlo, self.xhi) if self.periodic_x else (ex[0], ex[1])
        y0, y1 = (self.ylo, self.yhi) if self.periodic_y else (ex[2], ex[3])
        size = self.comm.size
        blocks = parallel.parse_decomposition(self.params.get("decomposition", "auto"), size)
        if blocks is None:
            blocks = parallel.choose_blocks(size, x1 - x0, y1 - y0)
        return parallel.Domain(self.comm, blocks, (x0, x1, y0, y1), (self.periodic_x, self.periodic_y),
                               self.margin)

    def _owned(self, x, y):
        """Mask of the particles (global arrays) in this rank's block, after the periodic wrap."""
        x, y = x.copy(), y.copy()
        wrap_periodic(x, y, x.shape[0], self.periodic_x, self.periodic_y, self.xlo, self.xhi, self.ylo, self.yhi)
        return self.domain.owners(x, y, x.shape[0]) == self.comm.rank

    # -------------------------------------------------------------- arrays
    def _allocate(self, s):
        mine = self._owned(s.x, s.y) if self.comm.size > 1 else np.ones(s.x.shape[0], bool)
        n = int(np.count_nonzero(mine))
        self.n_real = n
        self.n_ghost = 0
        self._resize(capacity(n))
        for name, src in (("x", s.x), ("y", s.y), ("u", s.u), ("v", s.v), ("rho", s.rho), ("m", s.m),
                          ("xw0", s.x), ("yw0", s.y), ("kind", s.kind), ("group", s.group),
                          ("id", np.arange(s.x.shape[0], dtype=np.int64))):
            getattr(self, name)[:n] = src[mine]
        # half Verlet list + loop accumulators
        self.nlist = NeighbourList(self.cells.reach_length, self.support * self.h)
        self._update_smoothing_length()

    def _resize(self, cap):
        """(Re)allocate every per-particle array with room for `cap` owned + ghost particles, keeping the
        owned particles."""
        n = getattr(self, "n_real", 0)
        old = getattr(self, "cap", 0)
        bf = BFORCE_FLOAT if getattr(self, "bforce", None) is not None else ()
        spec = [(f, np.float64) for f in SHARED_FLOAT + REAL_FLOAT + TEMP_FLOAT + FORCING_FLOAT + bf] + \
            [("kind", np.int8), ("id", np.int64), ("group", np.int16), ("kind_all", np.int8), ("bplane", np.int64)]
        for name, dt in spec:
            new = np.zeros(cap, dt)
            if old:
                new[:n] = getattr(self, name)[:n]
            setattr(self, name, new)
        self.cap = cap
        self.grad = np.zeros((8, cap) if getattr(self, "shift_A", 0.0) > 0 else (8, 1))
        self._tmp_f = np.zeros(cap)
        self._tmp_i = {np.dtype(t): np.zeros(cap, t) for t in (np.int8, np.int16, np.int64)}

    def _reorder(self, order):
        n = self.n_real
        for name in self.carried:
            arr = getattr(self, name)
            tmp = self._tmp_f if arr.dtype == np.float64 else self._tmp_i[arr.dtype]
            permute(arr, order, n, tmp)
            arr[:n] = tmp[:n]

    # -------------------------------------------------------------- neighbours
    def _collective_failure(self, message):
        """Raise NumericalFailure on every rank if any rank has a message (rebuild problems are local)."""
        bad = self.comm.max(1.0 if message else 0.0)
        if bad:
            raise NumericalFailure(message or "a particle escaped on another rank", self.n_steps, self.time)

    def _migrate(self):
        n = self.n_real
        arrays = [getattr(self, name) for name in self.carried]
        keep, recv = self.domain.migrate(arrays, n)
        nk, m = keep.shape[0], recv.shape[0]
        if nk + m > self.cap:
            self._resize(capacity(nk + m))
        for r, name in enumerate(self.carried):
            arr = getattr(self, name)
            arr[:nk] = arr[keep]
            arr[nk:nk + m] = recv[:, r]
        self.n_real = nk + m

    def _rebuild(self, record=True):
        """Wrap, migrate, sort owned particles by (cell, id), find ghosts (with their current velocity and
        density), build the cell and neighbour lists; record the positions (xb, yb) unless told not to."""
        if self.periodic_x or self.periodic_y:
            wrap_periodic(self.x, self.y, self.n_real, self.periodic_x, self.periodic_y,
                          self.xlo, self.xhi, self.ylo, self.yhi)
        if self.comm.size > 1:
            self._migrate()
        if self.variable_h and record:
            self._size_list_for_h()
        n = self.n_real
        message = ""
        try:
            order = self.cells.sort_order(self.x, self.y, self.id, n)
        except RuntimeError as e:
            message = str(e)
        self._collective_failure(message)
        self._reorder(order)
        self.bplane[:n] = self.plane_of_group[self.group[:n]]
        self.kind_all[:n] = self.loop_kind_of_group[self.group[:n]]
        g = self.domain.build_halo(self.x, self.y, n)
        if n + g > self.cap:
            self._resize(capacity(n + g))
        self.n_ghost = g
        self.domain.update(n, [self.x, self.y, self.u, self.v, self.rho, self.m, self.id, self.kind_all, self.bplane]
                           + self._ghost_h_arrays(), shifted=("x", "y"))
        try:
            self.cells.build(self.x, self.y, self.id, n + g, n_owned=n)
        except RuntimeError as e:
            message = str(e)
        self._collective_failure(message)
        self.nlist.build(self.x, self.y, n, self.cells)
        if record:
            self.xb[:n] = self.x[:n]
            self.yb[:n] = self.y[:n]

    def _refresh_ghosts(self, positions=True):
        """Ghost copies of the current owned values (positions too, unless they have not moved since)."""
        if positions:
            self.domain.update(self.n_real, [self.x, self.y, self.u, self.v, self.rho] + self._ghost_h_arrays(),
                               shifted=("x", "y"))
        else:
            self.domain.update(self.n_real, [self.u, self.v, self.rho] + self._ghost_h_arrays())

    def _ghost_h_arrays(self):
        return [getattr(self, k) for k in self._ghost_h]

    def _needs_rebuild(self):
        """True when two particles may have approached by more than the skin since the last rebuild (twice the
        largest displacement, over all ranks): the neighbour list and the ghosts no longer hold every pair closer
        than S h (S the support in h). With a variable h the skin left is the list radius less S h_max now (h may
        have grown since)."""
        d2 = max_displacement2(self.x, self.y, self.xb, self.yb, self.n_real)
        if not self.variable_h:
            return 2.0 * math.sqrt(self.comm.max(d2)) > self.cells.skin_length
        d2, hmax = self.comm.max(np.array([d2, self._local_h_range()[1]]))
        return 2.0 * math.sqrt(d2) > self.nlist.radius - self.support * hmax

    # -------------------------------------------------------------- variable smoothing length (Section 2.8)
    def _update_smoothing_length(self, hdt=0.0):
        """h_a from (2.8.1) after every density update (the half step, the end of the step, a re-initialisation):
        "the smoothing length for every particle can be updated after the new density is calculated". With hdt > 0,
        h at the density predicted hdt later with the current rate (see _end_of_step_density)."""
        if self.variable_h:
            density_rates.smoothing_lengths(self.n_real, self.m, self.rho, self.drho, hdt, self.sigma, self.hs)

    def _local_h_range(self):
        n = self.n_real
        return (float(self.hs[:n].min()), float(self.hs[:n].max())) if n else (math.inf, 0.0)

    def _h_min(self):
        """The global smallest h (the time-step conditions), or the constant h."""
        return -float(self.comm.max(-self._local_h_range()[0])) if self.variable_h else self.h

    def _size_list_for_h(self):
        """The Verlet list radius S h_max (1 + skin) for the global h_max now (pairs interact within S h_ab <=
        S h_max, S the support in h); the cells and the ghost margin hold up to h_cap."""
        hmax = float(self.comm.max(self._local_h_range()[1]))
        if hmax > self.h_cap:
            raise NumericalFailure(f"smoothing length h_max = {hmax:.4g} exceeds {self.h_cap:.4g}, the largest the "
                                   f"cells and ghost margin were sized for (a density below "
                                   f"{1 - min(self.params['density_bound'], H_CAP_DENSITY_DROP):g} rho_fluid)",
                                   self.n_steps, self.time)
        self.h_built = hmax
        self._set_list_radius()

    def _set_list_radius(self):
        self.nlist.radius = self.support * self.h_built * (1.0 + SKIN)
        self.nlist.core = self.support * self.h_built

    def _omega(self):
        """Omega_a (6.3.10) of the owned particles at the current positions and h (ghost h fresh)."""
        nl = self.nlist
        density_rates.omega_factor(self.n_real, self.x, self.y, self.m, self.rho, self.hs, self.n_boundary > 0,
                                   self.kind_all, *nl.pairs(), *nl.chunks(), nl.acc(1), self.kcode, self.q0, self.omega)

    def _prepare_pairs(self, rebuild_check=True):
        """Ghosts and list for a pair loop at the current positions: a rebuild when due, else fresh ghosts."""
        if rebuild_check and self._needs_rebuild():
            self._rebuild()  # may migrate particles: n_real changes
        else:
            self._refresh_ghosts()

    _global_scan = guards.global_scan  # guard_scan over every rank

    # -------------------------------------------------------------- rates
    def _summation_density(self, shepard):
        """(2.5.3) for the fluid (wall particles keep their continuity density: their sums are truncated), or
        the Shepard re-initialisation (6.3.4) of every particle."""
        nl = self.nlist
        density_rates.density_sum(self.n_real, self.x, self.y, self.m, *nl.pairs(), *nl.chunks(), nl.acc(2),
                                  self.h, self.kcode, self.q0, shepard, not shepard and self.n_boundary > 0,
                                  self.kind, self.rho, self.variable_h, self.hs)
        self._update_smoothing_length()

    def _evaluate_full(self, initial=False):
        """F and D at the current (half-step) state; returns the (pressure, viscous) power walls feed into the
        fluid (zero without moving walls or lids)."""
        self._update_smoothing_length()  # rho has just moved to the half step (2.7.8)
        self._prepare_pairs(rebuild_check=not initial)
        n = self.n_real
        if self.summation:
            self._summation_density(False)
            self._refresh_ghosts(positions=False)
        nt = n + self.n_ghost
        e = self.eos
        eos_fields(nt, self.rho, e.rho0, e.B, e.c0, self.pr2, self.cs, self.p)
        if self.omega_correction:  # (6.3.11): P/(Omega rho^2) for owned and ghost particles
            self._omega()
            self.domain.update(n, [self.omega])
            density_rates.divide_by_omega(nt, self.omega, self.pr2)
        nl = self.nlist
        shift = self.shift_A > 0
        self.n_pairs = rates.full_rates(
            n, self.x, self.y, self.u, self.v, self.rho, self.m, self.pr2, self.cs, *nl.pairs(),
            *nl.chunks(), nl.acc(rates.full_rates_fields(shift, self.anticlump)), self.h, self.kcode, self.q0,
            self.vcode, self.visc_a, SOFTENING, self.vsig_w, self.ac_eps, self.ac_n, self.ac_winv, self.ac_form,
            self.ac_tension, shift, self.n_boundary > 0, self.kind_all, self.bplane, self.plane_nx, self.plane_ny,
            self.plane_c, self.params["wall_beta_max"], self.wallpow, self.drho, self.ax, self.ay,
            self.avx, self.avy, self.acx, self.acy, self.wpp, self.wpv, self.grad, self.variable_h, self.hs)
        if self.omega_correction:
            density_rates.divide_by_omega(n, self.omega, self.drho)  # (6.3.9)
        if not self.wallpow:
            return 0.0, 0.0
        f = self.kind[:n] == FLUID
        w = self.comm.sum(np.array([float(np.sum(self.wpp[:n][f])), float(np.sum(self.wpv[:n][f]))]))
        return float(w[0]), float(w[1])

    def _evaluate_density_rate(self, shift_out=None):
        """D(r^1, v^1) of (2.7.11); the ghosts are fresh (the step has just rebuilt or refreshed them). With
        shift_out (shift_fused), the shift's kernel-sum change at these positions goes there in the same pass."""
        nl = self.nlist
        extra = {}
        if shift_out is not None:
            self.domain.update(self.n_real, [self.sdx, self.sdy])  # the partners' displacements
            extra = {"du": self.sdx, "dv": self.sdy, "drho2": shift_out}
        density_rates.density_rate(self.n_real, self.x, self.y, self.u, self.v, self.m, self.n_boundary > 0,
                                   self.kind_all, *nl.pairs(), *nl.chunks(), nl.acc(2 if extra else 1), self.h,
                                   self.kcode, self.q0, self.drho, self.variable_h, self.hs, **extra)
        if self.omega_correction:  # (6.3.9) with Omega at these positions
            self._omega()
            density_rates.divide_by_omega(self.n_real, self.omega, self.drho)

    # -------------------------------------------------------------- walls (solver/wall_motion.py)
    _place_moving_walls = wall_motion.place_moving_walls
    _advance_wall_angles = wall_motion.advance_wall_angles

    # -------------------------------------------------------------- time step (solver/timestep.py)
    timestep_limits = timestep.timestep_limits
    next_dt = timestep.next_dt

    # -------------------------------------------------------------- one step
    def step(self, dt):
        n = self.n_real
        t = self.time
        fx, fy = self.body_force
        first_half(n, self.kind, self.x, self.y, self.u, self.v, self.rho, self.u0, self.v0, self.ax, self.ay,
                   self.drho, fx, fy, dt)
        if self.moving_groups:
            self._advance_wall_angles(t, 0.5 * dt)
            self._place_moving_walls(t + 0.5 * dt)
        if self.forcing is not None:
            self.forcing.advance(dt)  # (6.1.1) with sigma of this step (6.1.5); the same on every rank
        p_wall_pressure, p_wall_viscous = self._evaluate_full()
        self._apply_forcing(t + 0.5 * dt)
        n = self.n_real  # a rebuild in _evaluate_full may have migrated particles
        second_half(n, self.kind, self.x, self.y, self.u, self.v, self.u0, self.v0, self.ax, self.ay, fx, fy, dt)
        pt, pv, pa, pf, p_forcing = step_powers(
            n, self.kind, self.m, self.u0, self.v0, self.u, self.v, self.ax, self.ay, self.avx, self.avy,
            self.acx, self.acy, self.anticlump, self.afx, self.afy, self.forcing is not None, fx, fy)
        p_body = 0.0 if self.body is None else body_power(n, self.kind, self.m, self.u0, self.v0, self.u, self.v,
                                                          self.bax, self.bay)
        pt, pv, pa, pf, p_forcing, p_body = (float(t_) for t_ in
                                             self.comm.sum(np.array([pt, pv, pa, pf, p_forcing, p_body])))
        self.powers = np.array([pt - pv - pa - pf - p_forcing - p_body, pv, p_forcing])
        if self.bforce is not None:
            # the repulsion (2.6.1) with the time-centred velocity, booked as boundary_energy; the boundary particles'
            # viscous force is in avx (so in pv) and its wall part joins the moving walls' (docs/energy.md)
            p_rep = float(self.comm.sum(body_power(n, self.kind, self.m, self.u0, self.v0, self.u, self.v,
                                                   self.brx, self.bry)))
            self.powers[0] -= p_rep
            self.boundary_pow = p_rep
            self.boundary_energy += dt * p_rep
            p_wall_viscous += self._bf_wall_pow
        self.forcing_energy += dt * p_forcing
        self.body_energy += dt * p_body
        self.body_pow = p_body
        # (2.9.8): the fluid's viscous power less what moving walls and lids feed in through the viscous terms
        self.viscous_energy += dt * (p_wall_viscous - pv)
        self.wall_energy += dt * (p_wall_pressure + p_wall_viscous)
        self.anticlump_energy += dt * pa
        self.external_energy += dt * (pf + p_forcing + p_body)  # (2.9.9)
        if self.shift_A > 0:  # from the half-step gradients, before a rebuild reorders the particles
            self.shift_kappa = min(self.shift_A * self.U * dt / self.h, self.shift_kappa_max)
            shift_increments(n, self.kind, self.grad, self.shift_kappa * self.h ** 2, 0.1 * self.h,
                             self.shift_taylor_velocity, self.sdx, self.sdy, self.sdu, self.sdv, self.sdq)
        if self.moving_groups:
            self._advance_wall_angles(t + 0.5 * dt, 0.5 * dt)
            self._place_moving_walls(t + dt)
        self.time = t + dt
        self.n_steps += 1
        self.last_dt = dt
        self._end_of_step_density(dt)
        if self.shift_A > 0:
            # after the leapfrog is complete, so that D(r^0) and D(r^1) stay symmetric about the half step
            self._shift()
            if not self.shift_fused:
                self._end_of_step_density(0.0)  # D at the shifted positions, for the next step's (2.7.8)
        every = self.params["reinit_every"]
        if every and self.n_steps % every == 0:
            before = self.elastic_energy()
            self._refresh_ghosts(positions=False)
            self._summation_density(True)  # (6.3.4)
            self.smoothing_energy += before - self.elastic_energy()
        if self.params.get("mean_density") == "fixed":
            self._fix_mean_density()
        self._scan = self._global_scan()
        self.check_guards()

    def _apply_forcing(self, t):
        """F(r) of the forcing (6.1.7) at the current positions into afx, afy, and the body acceleration at the
        current positions and velocities and time t into bax, bay, added to the accelerations."""
        n = self.n_real
        if self.forcing is not None:
            self.forcing.evaluate(n, self.x, self.y, self.kind, self.afx, self.afy)
            add_forcing(n, self.kind, self.ax, self.ay, self.afx, self.afy)
        if self.body is not None:
            self.body.evaluate(n, self.x, self.y, self.u, self.v, self.kind, t, self.bax, self.bay)
            add_forcing(n, self.kind, self.ax, self.ay, self.bax, self.bay)
        if self.bforce is not None:
            self._boundary_forces(t)

    def _boundary_forces(self, t):
        """The boundary-force particles (Section 2.6) placed at time t (rotating groups by the accumulated
        _wall_angle) acting on the owned fluid at the current positions and velocities: the repulsion into ax, ay,
        the viscous part into ax, ay and avx, avy; the walls' viscous power and min N (2.7.14), over all ranks."""
        n = self.n_real
        bf = self.bforce
        bf.place(t, self._wall_angle)
        bf.evaluate(self, n, (self.brx, self.bry, self.bvx, self.bvy, self.bpw, self.bnm))
        add_forcing(n, self.kind, self.ax, self.ay, self.brx, self.bry)
        add_forcing(n, self.kind, self.ax, self.ay, self.bvx, self.bvy)
        add_forcing(n, self.kind, self.avx, self.avy, self.bvx, self.bvy)
        f = self.kind[:n] == FLUID
        self._bf_wall_pow = float(self.comm.sum(float(np.sum(self.bpw[:n][f]))))
        nmin = -float(self.comm.max(-float(np.min(self.bnm[:n], initial=math.inf))))
        self._bf_nmin = nmin if nmin < 1e299 else math.inf  # 1e300: no repelling pair

    # -------------------------------------------------------------- end-of-step density (solver/density.py)
    _end_of_step_density = density.end_of_step_density
    _fix_mean_density = density.fix_mean_density
    _shift = density.shift
    _shift_booked_energy = density.shift_booked_energy
    _shift_density_rate = density.shift_density_rate

    # -------------------------------------------------------------- guards (solver/guards.py)
    check_guards = guards.check_guards

    # -------------------------------------------------------------- running
    def advance(self, n_steps):
        for _ in range(n_steps):
            self.step(self.next_dt())

    def reverse_velocities(self):
        """v -> -v for every fluid particle; D and the stored F flip/stay so the leapfrog runs backwards."""
        n = self.n_real
        f = self.kind[:n] == FLUID
        self.u[:n][f] *= -1.0
        self.v[:n][f] *= -1.0
        self.drho[:n] *= -1.0  # D is linear in v

    # -------------------------------------------------------------- diagnostics (solver/diagnostics.py)
    elastic_energy = diag.elastic_energy
    diagnostics = diag.diagnostics
    _enstrophy_diagnostics = diag.enstrophy_diagnostics
    _body_diagnostics = diag.body_diagnostics
    _gather_sorted = checkpoint.gather_sorted
    particles = diag.particles

    # -------------------------------------------------------------- checkpoint (solver/checkpoint.py)
    _scalars = checkpoint.scalars
    _wall_angles = wall_motion.wall_angles
    local_state = checkpoint.local_state
    restore_local = checkpoint.restore_local
    state_dict = checkpoint.state_dict
    load_state_dict = checkpoint.load_state_dict
    _load_fields = checkpoint.load_fields
    _rebuild_at_built_positions = checkpoint.rebuild_at_built_positions
    _swap_built = checkpoint.swap_built
