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
"""
import math

import numpy as np
from numba import njit

from . import rates
from .boundary_force import BoundaryForce
from .eos import Tait, eos_fields
from .errors import InputError, NumericalFailure
from .kernels import KERNEL_CODES, KERNEL_SUPPORT, generalised_cubic_code, kernel_value
from . import parallel
from .kernels import shift_peak
from .neighbours import SKIN, CellList, NeighbourList, max_displacement2, permute, wrap_periodic
from .scenes.base import FLUID, wall_layers_needed
from .viscosity import SOFTENING, VISCOSITY_CODES, viscosity_parameter


# ------------------------------------------------------------------ integrator pieces (2.7.6)-(2.7.11)
@njit(cache=True)
def first_half(n, kind, x, y, u, v, rho, u0, v0, ax, ay, drho, fx, fy, dt):
    """(2.7.6)-(2.7.8) with the body force (fx, fy) in the predictor; walls keep their velocity and position
    (moving walls are placed separately)."""
    hdt = 0.5 * dt
    for i in range(n):
        rho[i] += hdt * drho[i]
        if kind[i] == 0:
            u0[i] = u[i]
            v0[i] = v[i]
            x[i] += hdt * u[i]
            y[i] += hdt * v[i]
            u[i] += hdt * (ax[i] + fx)
            v[i] += hdt * (ay[i] + fy)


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
def shift_increments(n, kind, grad, coef, cap, taylor_velocity, sdx, sdy, sdu, sdv, sdq):
    """Particle shifting (beyond the thesis; after Lind et al. 2012): fluid particles move down the gradient of
    particle concentration, dr = -coef grad C (each shift capped at `cap`); with taylor_velocity, v is carried
    along to first order, dv = dr . grad v (grad rows: C, u, v, each x then y), else v is kept (the shift then
    changes neither momentum nor kinetic energy). Walls get zero increments. The density change is continuity
    applied to the displacement (Simulation._shift)."""
    for i in range(n):
        dx = 0.0
        dy = 0.0
        if kind[i] == 0:
            dx = -coef * grad[0, i]
            dy = -coef * grad[1, i]
            d = math.sqrt(dx * dx + dy * dy)
            if d > cap:
                dx *= cap / d
                dy *= cap / d
        sdx[i] = dx
        sdy[i] = dy
        if taylor_velocity:
            sdu[i] = dx * grad[2, i] + dy * grad[3, i]
            sdv[i] = dx * grad[4, i] + dy * grad[5, i]
        else:
            sdu[i] = 0.0
            sdv[i] = 0.0
        sdq[i] = dx * grad[6, i] + dy * grad[7, i]


@njit(cache=True)
def add_half_rate(n, rho, drho, dt):
    for i in range(n):
        rho[i] += 0.5 * dt * drho[i]  # (2.7.11)


@njit(cache=True)
def step_powers(n, kind, m, u0, v0, u, v, ax, ay, avx, avy, acx, acy, anticlump, afx, afy, forced, fx, fy):
    """(total, viscous, anti-clumping, body-force, forcing) power on the fluid, sum m a . (v^0 + v^1)/2 (2.9.8,
    2.9.9): with the time-centred velocity the kinetic energy change of a step, dt times the total, splits
    exactly among the terms (the rest is the pressure's, the elastic exchange)."""
    pt = 0.0
    pv = 0.0
    pa = 0.0
    pf = 0.0
    pF = 0.0
    for i in range(n):
        if kind[i] == 0:
            ub = 0.5 * (u0[i] + u[i])
            vb = 0.5 * (v0[i] + v[i])
            pt += m[i] * (ub * (ax[i] + fx) + vb * (ay[i] + fy))
            pv += m[i] * (ub * avx[i] + vb * avy[i])
            pf += m[i] * (ub * fx + vb * fy)
            if anticlump:
                pa += m[i] * (ub * acx[i] + vb * acy[i])
            if forced:
                pF += m[i] * (ub * afx[i] + vb * afy[i])
    return pt, pv, pa, pf, pF


@njit(cache=True)
def body_power(n, kind, m, u0, v0, u, v, bx, by):
    """Power of a body acceleration (bx, by) on the fluid with the time-centred velocity, sum m b . (v^0 + v^1)/2,
    as step_powers books the forcing."""
    p = 0.0
    for i in range(n):
        if kind[i] == 0:
            p += m[i] * (0.5 * (u0[i] + u[i]) * bx[i] + 0.5 * (v0[i] + v[i]) * by[i])
    return p


@njit(cache=True)
def add_forcing(n, kind, ax, ay, afx, afy):
    """(6.1.6): the forcing acceleration joins the SPH one on the fluid."""
    for i in range(n):
        if kind[i] == 0:
            ax[i] += afx[i]
            ay[i] += afy[i]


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


REAL_FLOAT = ("u0", "v0", "ax", "ay", "drho", "xw0", "yw0",
              "xb", "yb",  # xb, yb: positions at the last rebuild (the neighbour-list schedule)
              "sdx", "sdy", "sdu", "sdv", "sdr",  # this step's shifting increments (carried through a rebuild)
              "sdq")  # and the shift's Taylor density step dr . grad rho (shift_density mean)
SHIFT_SAFETY = 0.9  # shifting's kappa at most this fraction of the stability bound 2 / max (kh)^2 W^(kh)
TEMP_FLOAT = ("avx", "avy", "acx", "acy", "wpp", "wpv")  # parts of one step's rates (not migrated)
FORCING_FLOAT = ("afx", "afy", "bax", "bay")  # the forcing and the body acceleration of this step
# the boundary-force particles' repulsion, viscous acceleration, wall viscous power and min N of this step (only
# allocated when the scene has them)
BFORCE_FLOAT = ("brx", "bry", "bvx", "bvy", "bpw", "bnm")
SHARED_FLOAT = ("x", "y", "u", "v", "rho", "m", "p", "pr2", "cs",  # arrays that also hold ghosts
                "hs", "omega")  # per-particle h (2.8.1) and Omega (6.3.10) of a variable-h run
INT_FIELDS = ("kind", "id", "group")
STATE_FIELDS = SHARED_FLOAT[:6] + REAL_FLOAT + INT_FIELDS  # what a particle carries when it migrates
SNAPSHOT_ACCELERATIONS = ("ax", "ay", "avx", "avy", "afx", "afy")  # optional snapshot fields
# the rate parts that must then follow their particle through a rebuild (sort and migration)
CARRIED_FOR_SNAPSHOTS = ("avx", "avy", "afx", "afy")
GHOST_INT = ("id", "kind_all", "bplane")  # integer fields the pair loops read for ghosts too
DIMENSION = 2  # d of (2.8.1) and of dh/drho = -h/(d rho) in (6.3.10)
H_CAP_DENSITY_DROP = 0.5  # the cells are sized for h up to h (1 - min(density_bound, this))^(-1/2)


def check_smoothing_length(p):
    """The cross-key rules of smoothing_length and omega_correction (one line, naming the key)."""
    if p["omega_correction"] and p["smoothing_length"] != "variable":
        raise InputError("omega_correction: true needs smoothing_length: variable (with a constant h, dh/drho = 0 "
                         "and Omega = 1 in 6.3.10)")
    if p["smoothing_length"] == "variable" and p["density"] == "summation":
        raise InputError("density: summation is not supported with smoothing_length: variable (the implicit "
                         "h-rho pair of Section 2.8); use density: continuity")



def _capacity(n):
    """Array capacity for n particles (real + ghost): 10 % headroom plus a fixed slack, so that ghost counts and
    migration can grow between rebuilds without a resize every step (a resize copies every array, at a rebuild)."""
    return int(1.1 * n) + 1024


class Simulation:
    """State + physics + time stepping. Build it with solver.build(scene, overrides).

    Under MPI each rank holds the particles of its block (solver/parallel.py); every method is then
    collective (all ranks call it) and diagnostics, guards and the time step are global."""

    def __init__(self, setup, params, comm=None):
        self.params = dict(params)
        self.setup = setup
        self.comm = comm if comm is not None else parallel.world()
        p = self.params
        dp = setup.dp
        self.dp = dp
        self.h = p["h_over_dp"] * dp
        check_smoothing_length(p)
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
        # at the shifted positions (rates.density_rate's second rate): two walks of the list in place of four
        self.shift_fused = (self.shift_A > 0 and not self.variable_h and not self.summation
                            and not self.omega_correction)
        self.body_force = tuple(float(f) for f in setup.body_force)
        self.forcing = setup.forcing  # an object like forcing.LillyForcing, or None
        self.body = setup.body_acceleration  # an object like frame.SpinningFrame, or None
        self.fixed_dt = float(setup.fixed_dt)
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
        self.snapshot_accelerations = bool(p.get("snapshot_accelerations", False))
        self.carried = self.state_fields + (CARRIED_FOR_SNAPSHOTS if self.snapshot_accelerations else ())

        self.n_fluid = int(np.count_nonzero(setup.kind == FLUID))  # global counts
        self.n_boundary = setup.x.shape[0] - self.n_fluid
        self.fluid_mass = float(np.sum(setup.m[setup.kind == FLUID]))
        need = wall_layers_needed(self.support, p["h_over_dp"])
        if self.n_boundary and p["wall_layers"] < need:
            raise InputError(f"wall_layers: {p['wall_layers']} layers are thinner than the kernel support "
                             f"{self.support:g}h = {self.support * p['h_over_dp']:g} dp ({p['kernel']}); h_over_dp = "
                             f"{p['h_over_dp']:g} needs wall_layers >= {need} (or leave wall_layers unset)")
        # walls that feed work into the fluid: lids (slide) and moving walls
        self.wallpow = any(w.kind in ("slide", "translate", "rotate") for w in setup.wall_motions) and \
            bool(self.n_boundary)
        self.cells = CellList(self.support * self.h_cap, SKIN, origin=(self.xlo, self.ylo))
        self.margin = self.cells.reach_length
        for periodic, length, name in ((self.periodic_x, self.xhi - self.xlo, "x"),
                                       (self.periodic_y, self.yhi - self.ylo, "y")):
            if periodic and length < 2 * self.margin:
                raise InputError(f"the periodic {name} length {length:.4g} is shorter than twice the ghost margin "
                                 f"{self.support:g}h(1+skin) = {self.margin:.4g} ({p['kernel']})")
        # boundary-force particles (Section 2.6, solver/boundary_force.py): every rank holds them all
        self.bforce = None if setup.boundary_particles is None else \
            BoundaryForce(setup.boundary_particles, setup, p, self.support, self.h_cap)
        self.domain = self._decompose(setup)
        self._allocate(setup)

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
        self._rebuild()
        self._evaluate_full(initial=True)  # F(r^0) stands in for F^(-1/2) in the first step
        self._apply_forcing(0.0)
        self._place_moving_walls(0.0)
        self._scan = self._global_scan()
        self.energy0 = 0.0
        self.energy0 = self.diagnostics()["total_energy"]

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
        self._resize(_capacity(n))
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
            self._resize(_capacity(nk + m))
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
            self._resize(_capacity(n + g))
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
            rates.smoothing_lengths(self.n_real, self.m, self.rho, self.drho, hdt, self.sigma, self.hs)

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
        rates.omega_factor(self.n_real, self.x, self.y, self.m, self.rho, self.hs, self.n_boundary > 0,
                           self.kind_all, *nl.pairs(), *nl.chunks(), nl.acc(1), self.kcode, self.q0, self.omega)

    def _prepare_pairs(self, rebuild_check=True):
        """Ghosts and list for a pair loop at the current positions: a rebuild when due, else fresh ghosts."""
        if rebuild_check and self._needs_rebuild():
            self._rebuild()  # may migrate particles: n_real changes
        else:
            self._refresh_ghosts()

    def _global_scan(self):
        """guard_scan over the owned particles of every rank: (bad, out, derr, vmax, amax, rmax)."""
        bad, out, derr, vmax, amax, rmax = guard_scan(
            self.n_real, self.kind, self.x, self.y, self.u, self.v, self.rho, self.ax, self.ay, self.rho_fluid,
            not self.periodic_x, not self.periodic_y, *self.escape_box)
        if self.comm.size == 1:
            return bad, out, derr, vmax, amax, rmax
        counts = self.comm.sum(np.array([bad, out], float))
        peaks = self.comm.max(np.array([derr, vmax, amax, rmax]))
        return int(counts[0]), int(counts[1]), *map(float, peaks)

    # -------------------------------------------------------------- rates
    def _summation_density(self, shepard):
        """(2.5.3) for the fluid (wall particles keep their continuity density: their sums are truncated), or
        the Shepard re-initialisation (6.3.4) of every particle."""
        nl = self.nlist
        rates.density_sum(self.n_real, self.x, self.y, self.m, *nl.pairs(), *nl.chunks(), nl.acc(2),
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
            rates.divide_by_omega(nt, self.omega, self.pr2)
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
            rates.divide_by_omega(n, self.omega, self.drho)  # (6.3.9)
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
        rates.density_rate(self.n_real, self.x, self.y, self.u, self.v, self.m, self.n_boundary > 0, self.kind_all,
                           *nl.pairs(), *nl.chunks(), nl.acc(2 if extra else 1), self.h, self.kcode, self.q0,
                           self.drho, self.variable_h, self.hs, **extra)
        if self.omega_correction:  # (6.3.9) with Omega at these positions
            self._omega()
            rates.divide_by_omega(self.n_real, self.omega, self.drho)

    # -------------------------------------------------------------- walls
    def _place_moving_walls(self, t):
        n = self.n_real
        x, y, u, v = self.x[:n], self.y[:n], self.u[:n], self.v[:n]
        for g in self.moving_groups:
            w = self.setup.wall_motions[g]
            sel = self.group[:n] == g
            if w.kind == "translate":
                x[sel] = self.xw0[:n][sel] + w.velocity[0] * t
                y[sel] = self.yw0[:n][sel] + w.velocity[1] * t
                u[sel] = w.velocity[0]
                v[sel] = w.velocity[1]
            else:  # rotate: theta(t) = int_0^t omega dt, accumulated by the step
                th = self._wall_angle.get(g, 0.0)
                om = w.omega_at(t)
                cx, cy = w.centre
                dx, dy = self.xw0[:n][sel] - cx, self.yw0[:n][sel] - cy
                ct, st = math.cos(th), math.sin(th)
                xr = cx + ct * dx - st * dy
                yr = cy + st * dx + ct * dy
                x[sel] = xr
                y[sel] = yr
                u[sel] = -om * (yr - cy)
                v[sel] = om * (xr - cx)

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
        h = self._h_min()  # min_a of (2.7.12), (2.7.13) and the force condition
        cmax = float(self.eos.sound_speed(max(rmax, self.rho_fluid)))
        lim = {"courant (2.7.12)": p["cfl"] * h / (2.0 * cmax)}
        if self.nu > 0:
            # the artificial-viscosity forms also carry a bulk part 2 nu grad(div v) (see viscosity.py), so
            # compressive modes diffuse with 3 nu: (2.7.13) uses that for them
            # and so does the extrapolated first-order wall (its beta up to wall_beta_max stiffens the wall rows)
            plain = self.vcode == rates.VISC_MORRIS and not np.any(self.plane_of_group >= 0)
            nu_eff = self.nu if plain else 3.0 * self.nu
            lim["viscous (2.7.13)"] = p["visc_factor"] * h ** 2 / nu_eff
        if amax > 0:
            lim["force"] = p["force_factor"] * math.sqrt(h / amax)
        if self.bforce is not None and math.isfinite(self._bf_nmin):
            # (2.7.14) dt3 = min N / (0.1 c_s): boundary_dt_factor (10 as printed) min N / c0 over the repelling pairs
            lim["boundary (2.7.14)"] = self.bforce.dt_factor * self._bf_nmin / self.eos.c0
        return lim

    def next_dt(self):
        if self.params["dt"] > 0:
            self.dt_limiter = "fixed"
            return self.params["dt"]
        if self.fixed_dt > 0:
            self.dt_limiter = "fixed by the scene"
            return self.fixed_dt
        lim = self.timestep_limits()
        self.dt_limiter = min(lim, key=lim.get)
        return lim[self.dt_limiter]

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

    def _end_of_step_density(self, dt):
        """Ghosts (rebuilt if due), then (2.7.11) with D(r^1, v^1) (walls keep continuity under summation
        density), or the summation density (2.5.3).

        With a variable h, D(r^1, v^1) takes h at the predicted rho^1 ~ rho^1/2 + dt/2 D(r^1/2) (D of the half step is
        in drho): h^1 to O(dt^2), where the h of rho^1/2 would leave the continuity half steps an O(dt) error in h,
        and the energy ledger a residual of first order in dt (measured: docs/energy.md). h then follows rho^1."""
        if self.variable_h and dt and not self.summation:
            self._update_smoothing_length(0.5 * dt)
        self._prepare_pairs()
        if not self.summation or self.n_boundary:
            self._evaluate_density_rate(self.sdr if dt and self.shift_fused else None)
            if dt:
                add_half_rate(self.n_real, self.rho, self.drho, dt)
        if self.summation:  # the ghosts were just rebuilt or refreshed
            self._summation_density(False)
        self._update_smoothing_length()  # rho^1 of (2.7.11), or rho moved by shifting

    def _fix_mean_density(self):
        """mean_density fixed (beyond the thesis): the fluid fills a closed box, so its mean density sum m / sum
        (m / rho) keeps its initial value; a uniform drift of the continuity density is scaled out, fluid and wall
        particles each to their own initial mean (from the global scene, so every rank takes the same sums); the
        elastic-energy change is booked in smoothing_energy."""
        n = self.n_real
        before = self.elastic_energy()
        for fluid in (True, False):
            sel = (self.kind[:n] == FLUID) == fluid
            g = (self.setup.kind == FLUID) == fluid
            target = float(np.sum(self.setup.m[g])) / float(np.sum(self.setup.m[g] / self.setup.rho[g])) \
                if np.any(g) else 1.0
            mass = self.comm.sum(float(np.sum(self.m[:n][sel])))
            vol = self.comm.sum(float(np.sum(self.m[:n][sel] / self.rho[:n][sel])))
            if vol > 0:
                self.rho[:n][sel] *= target * vol / mass
        self._update_smoothing_length()
        self.smoothing_energy += before - self.elastic_energy()

    def _shift(self):
        """Apply this step's shifting increments (kappa = min(A U dt / h, 0.9 x 2/peak)); book the energy change.

        The kernel sums move with the displacement as continuity (2.5.5) says with dr in place of v dt,
        K_a = sum_b m_b (dr_a - dr_b) . grad_a W_ab, taken by the trapezoidal rule (the mean of the rate at the old and
        the shifted positions; the first-order rate alone overshoots, the shift lowering the sums). shift_density
        kernel_sum moves every rho by K_a, so rho_cont - rho_sum stays what it was particle by particle; mean (the
        default) moves a fluid particle's rho by dr . grad rho (the field carried along) plus the fluid's mean of
        K - dr . grad rho, so the mean of rho_cont - rho_sum and the volume sum m/rho stay put while each offset
        follows the field. Walls (dr = 0) take K_a. A Taylor step alone let sum m/rho drift one way."""
        n = self.n_real
        before = self._shift_booked_energy()
        if not self.shift_fused:  # else the end-of-step D pass has put it in sdr
            self._shift_density_rate(self.sdr)  # at the end-of-step positions (the ghosts and list are fresh)
        for name, inc in (("x", "sdx"), ("y", "sdy"), ("u", "sdu"), ("v", "sdv")):
            getattr(self, name)[:n] += getattr(self, inc)[:n]
        self._prepare_pairs()  # may rebuild (the increments are carried with their particle)
        n = self.n_real
        if self.shift_fused:  # D at the shifted positions (for the next step's (2.7.8)) in the same pass
            self._evaluate_density_rate(self._tmp_f)
        else:
            self._shift_density_rate(self._tmp_f)
        drho = 0.5 * (self.sdr[:n] + self._tmp_f[:n])
        if self.shift_density_mean:
            f = self.kind[:n] == FLUID
            taylor = self.sdq[:n]
            count = self.comm.sum(float(np.count_nonzero(f)))
            drho[f] = taylor[f] + parallel.rank_invariant_sum(self.comm, drho[f] - taylor[f]) / max(count, 1.0)
        self.rho[:n] += drho
        if self.shift_fused:
            self._refresh_ghosts(positions=False)  # the ghosts' rho after the shift, as the D pass would leave them
        self.shifting_energy += self._shift_booked_energy() - before

    def _shift_booked_energy(self):
        """The energy a shift can change: the fluid's kinetic energy and every particle's elastic energy (the walls'
        density follows the fluid's displacement too), summed over ranks."""
        n = self.n_real
        f = self.kind[:n] == FLUID
        ke = 0.5 * float(np.sum(self.m[:n][f] * (self.u[:n][f] ** 2 + self.v[:n][f] ** 2)))
        return self.comm.sum(ke) + self.elastic_energy()

    def _shift_density_rate(self, out):
        """sum_b m_b (dr_a - dr_b) . grad_a W_ab at the current positions into out (owned particles)."""
        n = self.n_real
        # the partners' displacements (and h: the end-of-step density has just moved it after the ghost refresh)
        self.domain.update(n, [self.sdx, self.sdy] + self._ghost_h_arrays())
        nl = self.nlist
        rates.density_rate(n, self.x, self.y, self.sdx, self.sdy, self.m, self.n_boundary > 0, self.kind_all,
                           *nl.pairs(), *nl.chunks(), nl.acc(1), self.h, self.kcode, self.q0, out,
                           self.variable_h, self.hs)
        if self.omega_correction:  # (6.3.9), as for D
            self._omega()
            rates.divide_by_omega(n, self.omega, out)

    def check_guards(self):
        bad, out, derr, vmax, amax, rmax = self._scan
        if bad:
            raise NumericalFailure(f"{bad} particles have non-finite position, velocity, density or acceleration",
                                   self.n_steps, self.time)
        if out:
            raise NumericalFailure(f"{out} fluid particles left the domain", self.n_steps, self.time)
        if self.setup.solid_test is not None:
            n = self.n_real
            f = self.kind[:n] == FLUID
            inside = int(self.comm.sum(float(np.count_nonzero(
                self.setup.solid_test(self.x[:n][f], self.y[:n][f], self.time)))))
            if inside:
                raise NumericalFailure(f"{inside} fluid particles entered a wall", self.n_steps, self.time)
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
        n = self.n_real
        f = self.kind[:n] == FLUID
        self.u[:n][f] *= -1.0
        self.v[:n][f] *= -1.0
        self.drho[:n] *= -1.0  # D is linear in v

    # -------------------------------------------------------------- diagnostics
    def elastic_energy(self):
        n = self.n_real
        return self.comm.sum(float(np.sum(self.m[:n] * self.eos.elastic_energy_per_mass(self.rho[:n],
                                                                                        self.rho_fluid))))

    def diagnostics(self):
        n = self.n_real
        f = self.kind[:n] == FLUID
        m, x, y, u, v, rho = (a[:n][f] for a in (self.m, self.x, self.y, self.u, self.v, self.rho))
        xc = 0.5 * (self.xlo + self.xhi)
        yc = 0.5 * (self.ylo + self.yhi)
        sums = self.comm.sum(np.array([
            0.5 * float(np.sum(m * (u * u + v * v))),
            float(np.sum(self.m[:n] * self.eos.elastic_energy_per_mass(self.rho[:n], self.rho_fluid))),
            float(np.sum(m * u)), float(np.sum(m * v)),
            float(np.sum(m * ((x - xc) * v - (y - yc) * u))),
            float(np.sum(rho)), float(rho.shape[0])]))
        ke, el, mx, my, am, rsum, count = (float(t) for t in sums)
        total = ke + el + self.viscous_energy + self.smoothing_energy - self.external_energy - self.wall_energy \
            - self.anticlump_energy - self.shifting_energy - self.boundary_energy
        derr = float(self.comm.max(float(np.max(np.abs(rho / self.rho_fluid - 1.0))) if rho.shape[0] else 0.0))
        return {
            "kinetic_energy": ke,
            "elastic_energy": el,
            "viscous_energy": self.viscous_energy,
            "external_energy": self.external_energy,
            "smoothing_energy": self.smoothing_energy,
            "wall_energy": self.wall_energy,
            "anticlump_energy": self.anticlump_energy,
            "shifting_energy": self.shifting_energy,
            "total_energy": total,
            "energy_residual": total - self.energy0,
            "momentum_x": mx,
            "momentum_y": my,
            "angular_momentum": am,
            "mean_density": rsum / count,
            "max_density_error": derr,
            "dt": self.last_dt,
            "pressure_power": float(self.powers[0]),
            "viscous_power": float(self.powers[1]),
        } | self._enstrophy_diagnostics() | ({"shift_kappa": self.shift_kappa} if self.shift_A > 0 else {}) | \
            ({"forcing_power": float(self.powers[2]), "forcing_energy": self.forcing_energy}
             if self.forcing is not None else {}) | self._body_diagnostics() | \
            ({"boundary_power": self.boundary_pow, "boundary_energy": self.boundary_energy}
             if self.bforce is not None else {})

    def _enstrophy_diagnostics(self):
        """nu sum_fluid m omega^2 (the SPH curl, rates.vorticity): the viscous dissipation of an incompressible flow
        with periodic or no-slip walls, measured from the velocity field, so it checks the booked viscous power (which
        the ledger takes from the same accelerations that move the particles) independently. The SPH curl of a mode
        of wavenumber k reads W^(kh) of the true one, so on a resolved flow this reads W^(kh)^2 of nu int omega^2
        (Taylor-Green at nx 48: 0.964). 'enstrophy_dissipation' only for viscous runs."""
        if self.nu <= 0:
            return {}
        n = self.n_real
        nl = self.nlist
        self._refresh_ghosts(positions=False)  # the end-of-step density and any shift moved after the last refresh
        rates.vorticity(n, self.x, self.y, self.u, self.v, self.rho, self.m, self.n_boundary > 0, self.kind_all,
                        *nl.pairs(), self.h, self.kcode, self.q0, self._tmp_f, self.variable_h, self.hs)
        f = self.kind[:n] == FLUID
        z = float(self.comm.sum(float(np.sum(self.m[:n][f] * self._tmp_f[:n][f] ** 2))))
        return {"enstrophy_dissipation": self.nu * z}

    def _body_diagnostics(self):
        """The body acceleration's power and work, and the scene's functions of time (e.g. the frame angle)."""
        out = {}
        if self.body is not None:
            out[f"{self.body.name}_power"] = self.body_pow
            out[f"{self.body.name}_energy"] = self.body_energy
        if self.setup.time_diagnostics is not None:
            out.update(self.setup.time_diagnostics(self.time))
        return out

    def _gather_sorted(self, names):
        """The owned values of `names` from every rank, concatenated on rank 0 and sorted by id (None on the
        other ranks)."""
        n = self.n_real
        local = {k: getattr(self, k)[:n].copy() for k in names + ("id",)}
        parts = self.comm.gather(local)
        if not self.comm.is_root:
            return None
        allp = {k: np.concatenate([q[k] for q in parts]) if len(parts) > 1 else parts[0][k] for k in local}
        order = np.argsort(allp["id"], kind="stable")
        return {k: a[order] for k, a in allp.items()}

    def particles(self):
        """All particles sorted by id (copies) on rank 0; None on the other ranks."""
        extra = (SNAPSHOT_ACCELERATIONS if self.snapshot_accelerations else ()) + self._ghost_h
        out = self._gather_sorted(("x", "y", "u", "v", "rho", "kind") + extra)
        if out is not None:
            out["p"] = self.eos.pressure(out["rho"])
            if self.variable_h:
                out["h"] = out.pop("hs")
        return out

    # -------------------------------------------------------------- checkpoint
    def _scalars(self):
        return np.array([self.time, self.n_steps, self.viscous_energy, self.external_energy,
                         self.smoothing_energy, self.last_dt, self.wall_energy, self.anticlump_energy,
                         self.shifting_energy, self.energy0, self.forcing_energy, *self.powers,
                         self.body_energy, self.body_pow]
                        + ([self.h_built] if self.variable_h else [])
                        # appended: older layouts end before them (read as zero)
                        + [self.boundary_energy]
                        + ([self.boundary_pow, self._bf_wall_pow, self._bf_nmin] if self.bforce is not None else []))

    def _wall_angles(self):
        return np.array([self._wall_angle.get(g, 0.0) for g in range(len(self.setup.wall_motions))])

    def local_state(self):
        """This rank's particles and the run's scalars (a cheap copy for rolling back after a failure)."""
        n = self.n_real
        d = {name: getattr(self, name)[:n].copy() for name in self.state_fields}
        d["scalars"] = self._scalars()
        d["wall_angles"] = self._wall_angles()
        if self.forcing is not None:
            d.update(self.forcing.state())
        return d

    def restore_local(self, d):
        """Back to a local_state() taken at the same step on every rank."""
        self.n_real = d["id"].shape[0]
        self._load_fields(d)

    def state_dict(self):
        """The whole state, every rank's particles sorted by id, on rank 0 (None elsewhere): a checkpoint that
        any rank count can resume."""
        d = self._gather_sorted(self.state_fields)
        if d is not None:
            d["scalars"] = self._scalars()
            d["wall_angles"] = self._wall_angles()
            if self.forcing is not None:
                d.update(self.forcing.state())  # the amplitudes and the random generator
        return d

    def load_state_dict(self, d):
        """Resume from a state_dict (every rank passes the same one and keeps its own block's particles)."""
        # ownership was decided at the last rebuild, at the positions xb, yb
        mine = self._owned(d["xb"], d["yb"]) if self.comm.size > 1 else np.ones(d["id"].shape[0], bool)
        self.n_real = int(np.count_nonzero(mine))
        self._load_fields({k: (v[mine] if k in self.state_fields else v) for k, v in d.items()})

    def _load_fields(self, d):
        n = self.n_real
        if n + 64 > self.cap:
            self._resize(_capacity(n))
        for name in self.state_fields:
            getattr(self, name)[:n] = d[name] if name in d else 0.0  # an older layout lacks sdq
        s = d["scalars"]
        self.time, self.n_steps = float(s[0]), int(s[1])
        (self.viscous_energy, self.external_energy, self.smoothing_energy, self.last_dt, self.wall_energy,
         self.anticlump_energy, self.shifting_energy, self.energy0, self.forcing_energy) = map(float, s[2:11])
        self.powers = np.array(s[11:14], dtype=np.float64)
        self.body_energy, self.body_pow = float(s[14]), float(s[15])
        if self.variable_h:  # the list radius of the last rebuild, which the rebuild schedule depends on
            self.h_built = float(s[16])
            self._set_list_radius()
        k = 17 if self.variable_h else 16
        self.boundary_energy = float(s[k]) if s.shape[0] > k else 0.0
        if self.bforce is not None and s.shape[0] > k + 3:
            self.boundary_pow, self._bf_wall_pow, self._bf_nmin = map(float, s[k + 1:k + 4])
        if self.forcing is not None and "forcing_a" in d:
            self.forcing.load_state(d)
        self._wall_angle = {g: float(a) for g, a in enumerate(d["wall_angles"])}
        self._rebuild_at_built_positions()
        self._scan = self._global_scan()

    def _rebuild_at_built_positions(self):
        """Rebuild at the positions of the last rebuild (xb, yb), then put the current positions back: particle
        order, ownership, ghosts, neighbour list and rebuild schedule are those of the run that saved the state
        (with the same rank count; on another, the same up to the order of the pair sums)."""
        self._swap_built()
        self._rebuild(record=False)
        self._swap_built()
        self._refresh_ghosts()

    def _swap_built(self):
        n = self.n_real
        for cur, built in (("x", "xb"), ("y", "yb")):
            a, b = getattr(self, cur), getattr(self, built)
            a[:n], b[:n] = b[:n].copy(), a[:n].copy()
