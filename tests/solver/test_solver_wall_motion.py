"""Prescribed rigid wall motion: translation and rotation about a point with omega(t) (Section 2.6)."""
import math

import numpy as np

from solver.scenes.base import FLUID, WALL, SceneSetup, WallMotion, lattice
from solver.simulation import Simulation
from solver.scenes import SCENES
from solver.scenes.params import resolve


def _box_with_moving_walls(motion_a, motion_b, n=16):
    """Fluid at rest in [0,1]^2 inside 4 layers of walls; the ring of walls split into two groups."""
    dp = 1.0 / n
    xa, ya = lattice(n + 8, n + 8, dp, -4 * dp, -4 * dp)
    inside = (xa > 0) & (xa < 1) & (ya > 0) & (ya < 1)
    group = np.where(inside, -1, np.where(xa < 0.5, 0, 1)).astype(np.int16)
    kind = np.where(inside, FLUID, WALL).astype(np.int8)
    setup = SceneSetup(x=xa, y=ya, u=np.zeros(xa.size), v=np.zeros(xa.size), rho=np.ones(xa.size),
                       m=np.full(xa.size, dp * dp), kind=kind, group=group, wall_motions=[motion_a, motion_b],
                       dp=dp, rho_fluid=1.0, velocity_scale=1.0, nu=0.01, domain=(0.0, 1.0, 0.0, 1.0),
                       periodic=(False, False))
    params = resolve("lid_driven_cavity", SCENES["lid_driven_cavity"].params, {"nx": n, "t_end": 1.0})
    return Simulation(setup, params), setup


def test_translating_and_rotating_walls_follow_their_motion():
    omega = lambda t: 0.5 + 0.2 * t  # noqa: E731  Omega(t), integrated exactly: theta = 0.5 t + 0.1 t^2
    centre = (0.5, 0.5)
    sim, setup = _box_with_moving_walls(WallMotion("translate", velocity=(0.01, -0.02)),
                                        WallMotion("rotate", centre=centre, omega=omega))
    x0 = {i: (x, y) for i, x, y in zip(range(setup.x.size), setup.x, setup.y)}
    dt = 1e-3
    for _ in range(100):
        sim.step(dt)
    t = sim.time
    p = sim.particles()
    g = setup.group[p["id"]]
    tr = g == 0
    xs0 = np.array([x0[i][0] for i in p["id"]])
    ys0 = np.array([x0[i][1] for i in p["id"]])
    np.testing.assert_allclose(p["x"][tr], xs0[tr] + 0.01 * t, atol=1e-12)
    np.testing.assert_allclose(p["y"][tr], ys0[tr] - 0.02 * t, atol=1e-12)
    np.testing.assert_allclose(p["u"][tr], 0.01)
    rot = g == 1
    theta = 0.5 * t + 0.1 * t * t  # the midpoint rule integrates a linear omega(t) exactly
    dx, dy = xs0[rot] - centre[0], ys0[rot] - centre[1]
    xr = centre[0] + math.cos(theta) * dx - math.sin(theta) * dy
    yr = centre[1] + math.sin(theta) * dx + math.cos(theta) * dy
    np.testing.assert_allclose(p["x"][rot], xr, atol=1e-10)
    np.testing.assert_allclose(p["y"][rot], yr, atol=1e-10)
    # rigid rotation: v = Omega(t) x (r - c)
    np.testing.assert_allclose(p["u"][rot], -omega(t) * (yr - centre[1]), atol=1e-10)
    np.testing.assert_allclose(p["v"][rot], omega(t) * (xr - centre[0]), atol=1e-10)
    # the radius of every rotating particle is preserved
    np.testing.assert_allclose(np.hypot(p["x"][rot] - 0.5, p["y"][rot] - 0.5), np.hypot(dx, dy), atol=1e-12)
