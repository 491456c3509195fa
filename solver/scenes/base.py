"""What a scene builder hands the solver: particles, domain, wall motions, physical constants."""
import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..kernels import KERNEL_SUPPORT
from ..neighbours import SKIN

FLUID = 0
WALL = 1


@dataclass
class WallMotion:
    """Prescribed rigid motion of one wall group.

    rest: v = 0. slide: a moving belt -- velocity set, particles stay put (a lid). translate: velocity
    set and particles move with it. rotate: about `centre` with angular velocity omega(t) (a callable or
    a number); particles move along the rotation."""
    kind: str = "rest"
    velocity: tuple = (0.0, 0.0)
    centre: tuple = (0.0, 0.0)
    omega: object = 0.0
    plane: tuple = None  # (nx, ny, c): the wall surface n.r = c, n pointing into the fluid (plane walls)

    @property
    def moves(self):
        return self.kind in ("translate", "rotate")

    def omega_at(self, t):
        return float(self.omega(t)) if callable(self.omega) else float(self.omega)


@dataclass
class SceneSetup:
    x: np.ndarray
    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    rho: np.ndarray
    m: np.ndarray
    kind: np.ndarray  # 0 fluid, 1 wall
    dp: float
    rho_fluid: float
    velocity_scale: float
    nu: float
    domain: tuple  # (xlo, xhi, ylo, yhi): the fluid region; periodic directions wrap on it
    periodic: tuple  # (periodic_x, periodic_y)
    group: np.ndarray = None  # wall group index per particle (-1 for fluid)
    wall_motions: list = field(default_factory=list)
    body_force: tuple = (0.0, 0.0)
    # a forcing field (solver/forcing.py: advance(dt) once per step, evaluate(n, x, y, kind, fx, fy), state(),
    # load_state(d)), or None
    forcing: object = None
    # a body acceleration that may depend on velocity and time (solver/frame.py: `name`, evaluate(n, x, y, u, v,
    # kind, t, ax, ay) into ax, ay; stateless beyond the time), or None; its work is booked as NAME_energy
    body_acceleration: object = None
    # t -> dict of extra diagnostics that are functions of time alone (e.g. the spinning box's frame angle), or None
    time_diagnostics: object = None
    attrs: dict = field(default_factory=dict)  # extra global attributes of the run file (str, int or float values)
    fixed_dt: float = 0.0  # a time step the scene prescribes (0 = adaptive); the `dt` key overrides it
    units: dict = field(default_factory=lambda: {"length": "1", "time": "1", "velocity": "1", "density": "1"})
    # boundary-force particles (solver/boundary_force.BoundaryParticles, Section 2.6), or None: no boundary code runs
    boundary_particles: object = None
    # (x, y, t) -> bool array: which of the given fluid positions are inside a solid (a guard, checked with the
    # others; a True stops the run), or None
    solid_test: object = None

    def __post_init__(self):
        n = self.x.shape[0]
        if self.group is None:
            self.group = np.where(self.kind == FLUID, -1, 0).astype(np.int16)
        if not self.wall_motions and np.any(self.kind != FLUID):
            self.wall_motions = [WallMotion()]
        for a in ("x", "y", "u", "v", "rho", "m"):
            arr = np.ascontiguousarray(getattr(self, a), dtype=np.float64)
            if arr.shape != (n,):
                raise ValueError(f"scene array {a} has shape {arr.shape}, expected ({n},)")
            setattr(self, a, arr)
        self.kind = np.ascontiguousarray(self.kind, dtype=np.int8)
        self.group = np.ascontiguousarray(self.group, dtype=np.int16)


def lattice(nx, ny, dp, x0=0.0, y0=0.0):
    """Cell-centred square lattice of nx * ny points with spacing dp, lower-left corner (x0, y0)."""
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    return x0 + (i.ravel() + 0.5) * dp, y0 + (j.ravel() + 0.5) * dp


def walled_box(xf, yf, uf, vf, dp, layers, half=1.0):
    """The fluid (xf, yf, uf, vf) inside [-half, half]^2 plus `layers` layers of wall particles at rest on the
    same lattice, as four plane wall groups (bottom with the corners, left, right, top; the plane n.r = c with n
    into the fluid, for first-order no-slip). Returns (x, y, u, v, kind, group, motions)."""
    n = int(round(2.0 * half / dp))
    xa, ya = lattice(n + 2 * layers, n + 2 * layers, dp, -half - layers * dp, -half - layers * dp)
    out = (np.abs(xa) > half) | (np.abs(ya) > half)
    xw, yw = xa[out], ya[out]
    gw = np.where(yw < -half, 0, np.where(yw > half, 3, np.where(xw < -half, 1, 2))).astype(np.int16)
    order = np.argsort(gw, kind="stable")
    xw, yw, gw = xw[order], yw[order], gw[order]
    group = np.concatenate([np.full(xf.size, -1, np.int16), gw])
    kind = np.where(group < 0, FLUID, WALL).astype(np.int8)
    motions = [WallMotion("rest", plane=(0.0, 1.0, -half)), WallMotion("rest", plane=(1.0, 0.0, -half)),
               WallMotion("rest", plane=(-1.0, 0.0, -half)), WallMotion("rest", plane=(0.0, -1.0, -half))]
    return (np.concatenate([xf, xw]), np.concatenate([yf, yw]), np.concatenate([uf, np.zeros(xw.size)]),
            np.concatenate([vf, np.zeros(xw.size)]), kind, group, motions)


DEFAULT_WALL_LAYERS = 4  # the fewest wall layers of an unset wall_layers (4 cover 2h up to h/dp = 2)


def wall_layers_needed(support, h_over_dp):
    """The fewest wall layers that hold a fluid particle's kernel support, support * h_over_dp spacings."""
    return math.ceil(support * h_over_dp - 1e-9)


def default_wall_layers(support, h_over_dp):
    """wall_layers when unset: enough for the kernel support, and never fewer than the 4 that were the fixed
    default (so runs of the 2h kernels at h/dp <= 2 keep their walls)."""
    return max(DEFAULT_WALL_LAYERS, wall_layers_needed(support, h_over_dp))


def periodic_columns(params, dp_min_columns=12):
    """Columns of a periodic direction that is otherwise of no interest (channel flows): long enough for the
    ghost margin S h (1 + SKIN) on both sides (S the kernel's support in h)."""
    need = int(np.ceil(2 * KERNEL_SUPPORT[params["kernel"]] * params["h_over_dp"] * (1.0 + SKIN))) + 2
    return max(dp_min_columns, need)


def check_resolution(n, name, h_over_dp, periodic_length_cells=None, kernel="wendland_c2"):
    if n < 4:
        raise InputError(f"{name}: at least 4 particles per side are needed, got {n}")
    support = KERNEL_SUPPORT[kernel]
    need = 2 * support * h_over_dp * (1.0 + SKIN)  # twice the ghost margin
    if periodic_length_cells is not None and periodic_length_cells < need:
        raise InputError(f"{name}={n} is too small for h_over_dp={h_over_dp} with {kernel} (support {support:g}h): "
                         f"a periodic side must span at least {need:.1f} particle spacings")
