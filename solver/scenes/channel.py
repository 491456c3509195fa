"""Channel flows of Morris, Fox & Zhu (1997): fluid in 0 < y < width between walls of fixed SPH
particles, periodic in x. Couette: the upper wall slides at wall_speed from t = 0. Poiseuille: walls at
rest, a body force drives the fluid in +x. SI units (m, s, kg/m^3), rho = 1000."""
import numpy as np

from ..kernels import KERNEL_SUPPORT
from .base import FLUID, WALL, SceneSetup, WallMotion, check_resolution, lattice, periodic_columns
from .params import Param

RHO = 1000.0
_COMMON = [
    Param("ny", 40, "-", "fluid particles across the channel", int, minimum=4),
    Param("nu", 1e-6, "m^2/s", "kinematic viscosity", float, minimum=0.0, exclusive_minimum=True),
    Param("width", 1e-3, "m", "channel width L", float, minimum=0.0, exclusive_minimum=True),
    Param("boundary", "layers", "-", "layers: wall_layers layers of fixed SPH particles per wall (Morris et al.); "
          "force: one line of boundary-force particles on each wall (Sec. 2.6, the thesis' twin-cam walls), to "
          "test them against the analytic profile", str, ("layers", "force")),
    Param("boundary_spacing", 0.5, "dp", "spacing of the boundary-force particles in fluid spacings (boundary "
          "force)", float, minimum=0.05, maximum=1.0),
]


def _channel(p, top_velocity, velocity_scale, body_force):
    ny = p["ny"]
    check_resolution(ny, "ny", p["h_over_dp"])
    L = p["width"]
    dp = L / ny
    nxc = periodic_columns(p)
    lx = nxc * dp
    xf, yf = lattice(nxc, ny, dp)
    bottom = (0.0, 1.0, 0.0)  # n.r = c with n into the fluid: y = 0 and -y = -L
    top = (0.0, -1.0, -L)
    motions = [WallMotion("rest", plane=bottom),
               WallMotion("slide", velocity=top_velocity, plane=top) if top_velocity[0] else WallMotion(plane=top)]
    extra = {}
    if p["boundary"] == "force":
        x, y = xf, yf
        nf, nw = xf.size, 0
        extra["boundary_particles"] = _force_lines(p, dp, lx, L)
    else:
        nl = p["wall_layers"]
        xb, yb = lattice(nxc, nl, dp, 0.0, -nl * dp)
        xt, yt = lattice(nxc, nl, dp, 0.0, L)
        x = np.concatenate([xf, xb, xt])
        y = np.concatenate([yf, yb, yt])
        nf, nw = xf.size, xb.size
    kind = np.concatenate([np.full(nf, FLUID), np.full(2 * nw, WALL)]).astype(np.int8)
    group = np.concatenate([np.full(nf, -1), np.zeros(nw), np.ones(nw)]).astype(np.int16)
    u = np.zeros(x.size)
    u[nf + nw:] = top_velocity[0]
    return SceneSetup(x=x, y=y, u=u, v=np.zeros(x.size), rho=np.full(x.size, RHO), m=np.full(x.size, RHO * dp * dp),
                      kind=kind, group=group, wall_motions=motions, dp=dp, rho_fluid=RHO,
                      velocity_scale=velocity_scale, nu=p["nu"], domain=(0.0, lx, 0.0, L), periodic=(True, False),
                      body_force=body_force,
                      units={"length": "m", "time": "s", "velocity": "m s-1", "density": "kg m-3"}, **extra)


def _force_lines(p, dp, lx, L):
    """A line of boundary-force particles on each wall (y = 0, normal +y, group 0; y = L, normal -y, group 1) at
    boundary_spacing dp, carried a kernel support beyond both periodic ends (the loop sees no periodic images, so
    the lines' own copies stand in for them)."""
    from .. import boundary_force as bf

    spacing = p["boundary_spacing"] * dp
    reach = KERNEL_SUPPORT[p["kernel"]] * p["h_over_dp"] * dp + 2.0 * dp
    k = np.arange(int(np.floor(-reach / spacing)), int(np.ceil((lx + reach) / spacing)) + 1)
    xs = k * spacing
    lines = []
    for g, (y0, ny) in enumerate(((0.0, 1.0), (L, -1.0))):
        n = xs.size
        lines.append(bf.BoundaryParticles(x0=xs, y0=np.full(n, y0), nx=np.zeros(n), ny=np.full(n, ny),
                                          n2x=np.zeros(n), n2y=np.zeros(n), corner=np.zeros(n, bool),
                                          group=np.full(n, g), spacing=spacing))
    return bf.concat(lines)


class Couette:
    NAME = "couette"
    DOC = "start-up Couette flow (Morris et al. 1997): upper wall slides at wall_speed from t = 0"
    PARAMS = _COMMON + [
        Param("wall_speed", 1.25e-5, "m/s", "speed of the upper wall (the velocity scale)", float,
              minimum=0.0, exclusive_minimum=True),
        Param("t_end", 0.5, "s", "end time", float, minimum=0.0, exclusive_minimum=True),
        Param("snapshot_times", [0.0225, 0.045, 0.1125, 0.225], "s", "snapshot times (Morris et al. 1997 Fig. 4)",
              list, minimum=0.0, nullable=True),
    ]

    @staticmethod
    def build(p):
        return _channel(p, (p["wall_speed"], 0.0), p["wall_speed"], (0.0, 0.0))


class Poiseuille:
    NAME = "poiseuille"
    DOC = "start-up Poiseuille flow (Morris et al. 1997): walls at rest, body force in +x from t = 0"
    PARAMS = _COMMON + [
        Param("body_force", 1e-4, "m/s^2", "body force per unit mass in +x", float, minimum=0.0,
              exclusive_minimum=True),
        Param("t_end", 0.5, "s", "end time", float, minimum=0.0, exclusive_minimum=True),
        Param("snapshot_times", [0.0225, 0.045, 0.1125, 0.225], "s", "snapshot times (Morris et al. 1997 Fig. 5)",
              list, minimum=0.0, nullable=True),
    ]

    @staticmethod
    def build(p):
        v0 = p["body_force"] * p["width"] ** 2 / (8.0 * p["nu"])  # peak steady speed F L^2 / (8 nu)
        return _channel(p, (0.0, 0.0), v0, (p["body_force"], 0.0))
