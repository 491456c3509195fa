"""Lid-driven cavity: unit square of fluid, no-slip walls of fixed SPH particles, the lid (every wall
particle above y = 1, corners included) slides at speed 1. nu = 1/re. Compare with Ghia et al. (1982)."""
import numpy as np

from .base import FLUID, WALL, SceneSetup, WallMotion, check_resolution, lattice
from .params import Param

NAME = "lid_driven_cavity"
DOC = "lid-driven cavity in the unit square, lid speed 1 (Ghia, Ghia & Shin 1982)"
PARAMS = [
    Param("nx", 50, "-", "fluid particles per side", int, minimum=4),
    Param("re", 100.0, "-", "Reynolds number (lid speed 1, side 1)", float, minimum=0.0, exclusive_minimum=True),
    Param("t_end", 20.0, "-", "end time (steady by t ~ 20 at re = 100)", float, minimum=0.0, exclusive_minimum=True),
]


def build(p):
    nx = p["nx"]
    check_resolution(nx, "nx", p["h_over_dp"])
    dp = 1.0 / nx
    nl = p["wall_layers"]
    xa, ya = lattice(nx + 2 * nl, nx + 2 * nl, dp, -nl * dp, -nl * dp)
    # wall groups, each with its plane (n.r = c, n into the fluid): bottom (corners included), left, right, lid
    group = np.full(xa.size, -1, np.int16)
    group[ya < 0] = 0
    group[(xa < 0) & (ya > 0) & (ya < 1)] = 1
    group[(xa > 1) & (ya > 0) & (ya < 1)] = 2
    group[ya > 1] = 3
    order = np.argsort(group, kind="stable")
    x, y, group = xa[order], ya[order], group[order]
    kind = np.where(group < 0, FLUID, WALL).astype(np.int8)
    u = np.where(group == 3, 1.0, 0.0)
    motions = [WallMotion("rest", plane=(0.0, 1.0, 0.0)), WallMotion("rest", plane=(1.0, 0.0, 0.0)),
               WallMotion("rest", plane=(-1.0, 0.0, -1.0)),
               WallMotion("slide", velocity=(1.0, 0.0), plane=(0.0, -1.0, -1.0))]
    return SceneSetup(x=x, y=y, u=u, v=np.zeros(x.size), rho=np.ones(x.size), m=np.full(x.size, dp * dp), kind=kind,
                      group=group, wall_motions=motions,
                      dp=dp, rho_fluid=1.0, velocity_scale=1.0, nu=1.0 / p["re"], domain=(0.0, 1.0, 0.0, 1.0),
                      periodic=(False, False))
