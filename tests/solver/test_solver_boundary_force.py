"""Boundary-force particles (Section 2.6, eqs 2.6.1-2.6.4, Fig. 2.2; time step 2.7.14): solver/boundary_force.py."""
import json
import math
import sys
from pathlib import Path

import numba
import numpy as np
import pytest

import solver
from solver import boundary_force as bfm
from solver.errors import InputError, NumericalFailure
from solver.scenes import SCENES
from solver.scenes.base import SceneSetup, WallMotion, lattice
from solver.scenes.params import resolve
from solver.simulation import Simulation

from sph_helpers import mpiexec, run_mpi

REPO = Path(__file__).resolve().parents[2]


def _params(**kw):
    return resolve("lid_driven_cavity", SCENES["lid_driven_cavity"].params, {"nx": 20, **kw})


def _setup(xf, yf, uf, vf, dp, wall, motions, domain, periodic=(False, False), nu=0.01, solid_test=None):
    n = xf.size
    return SceneSetup(x=xf, y=yf, u=uf, v=vf, rho=np.ones(n), m=np.full(n, dp * dp), kind=np.zeros(n, np.int8),
                      dp=dp, rho_fluid=1.0, velocity_scale=1.0, nu=nu, domain=domain, periodic=periodic,
                      wall_motions=motions, boundary_particles=wall, solid_test=solid_test)


def _triangle(centre, radius, angle0=math.pi / 2):
    return np.array([(centre[0] + radius * math.cos(angle0 + 2 * math.pi * k / 3),
                      centre[1] + radius * math.sin(angle0 + 2 * math.pi * k / 3)) for k in range(3)])


def _inside_polygon(x, y, v, margin=0.0):
    """Points inside the convex polygon v (either orientation), by more than `margin` from every side."""
    area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    s = 1.0 if area > 0 else -1.0
    inside = np.ones(x.shape, bool)
    for i in range(len(v)):
        p, q = v[i], v[(i + 1) % len(v)]
        d = (q - p) / np.hypot(*(q - p))
        inside &= s * (d[0] * (y - p[1]) - d[1] * (x - p[0])) > margin  # left of each side (ccw)
    return inside


def _rotated(v, centre, theta):
    c, s = math.cos(theta), math.sin(theta)
    d = v - np.asarray(centre)
    return np.asarray(centre) + np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]], axis=1)


# ---------------------------------------------------------------- (6) the printed F(y), G(x)
def printed_F(q, beta):
    """(2.6.4) as printed."""
    if 0 < q < 2 / 3:
        return 2 / 3 * beta
    if 2 / 3 < q < 1:
        return beta * (2 * q - 1.5 * q * q)
    if 1 < q < 2:
        return 0.5 * beta * (2 - q) ** 2
    return 0.0


def test_F_and_G_are_the_printed_piecewise_formulas():
    h, c0, bb = 0.1, 10.0, 0.02
    for q in np.linspace(0.013, 2.4, 301):
        y = q * h
        beta = bb * c0 * c0 / y  # Monaghan & Kos's beta = 0.02 c^2 / y
        assert bfm.repulsion_F(y, h, bb * c0 * c0, 1e-3 * h) == pytest.approx(printed_F(q, beta), rel=1e-13, abs=0)
    # continuous at the breaks q = 2/3, 1, 2 and floored below N_FLOOR h
    for q in (2 / 3, 1.0, 2.0):
        lo, hi = (bfm.repulsion_F(qq * h, h, 2.0, 1e-6) for qq in (q * (1 - 1e-9), q * (1 + 1e-9)))
        assert lo == pytest.approx(hi, rel=1e-7, abs=1e-9)
    assert bfm.repulsion_F(0.0, h, 2.0, 1e-3 * h) == bfm.repulsion_F(1e-3 * h, h, 2.0, 1e-3 * h)
    dpb = 0.05
    for x in np.linspace(-0.08, 0.08, 161):
        want = 1 - abs(x) / dpb if abs(x) < dpb else 0.0  # (2.6.3) with |x|
        assert bfm.repulsion_G(x, dpb) == pytest.approx(want, abs=1e-15)


# ---------------------------------------------------------------- builders
def test_builders_place_normals_corners_and_spacings():
    tri = _triangle((0.0, 0.0), 1.0)
    cam = bfm.polygon_particles(tri, 0.1, group=2, outward=True)
    side = math.sqrt(3.0)
    m = round(side / 0.1)
    assert cam.n == 3 * m and np.count_nonzero(cam.corner) == 3
    np.testing.assert_allclose(cam.width[~cam.corner], side / m)
    assert np.all(cam.group == 2)
    # normals point away from the centre (the fluid is outside) and are unit; corners are convex
    assert np.all(cam.nx * cam.x0 + cam.ny * cam.y0 > 0)
    assert np.all(cam.kinds()[cam.corner] == bfm.CONVEX)
    c = np.flatnonzero(cam.corner)
    for i in c:  # the corner's two normals are those of its two sides, both pointing away from the centre
        assert cam.nx[i] * cam.x0[i] + cam.ny[i] * cam.y0[i] > 0 and cam.n2x[i] * cam.x0[i] + cam.n2y[i] * cam.y0[i] > 0
        assert abs(cam.nx[i] * cam.n2x[i] + cam.ny[i] * cam.n2y[i] - math.cos(2 * math.pi / 3)) < 1e-12
    box = bfm.polygon_particles([(0, 0), (0, 1), (1, 1), (1, 0)], 0.3, group=0, outward=False)  # clockwise input
    assert np.all(box.kinds()[box.corner] == bfm.CONCAVE)
    assert np.all(box.nx * (box.x0 - 0.5) + box.ny * (box.y0 - 0.5) < 0)  # into the box
    np.testing.assert_allclose(box.width, 1 / 3)  # the spacing closest to 0.3 that divides 1
    arc = bfm.arc_particles((1.0, 2.0), 0.5, 0.0, math.pi, 0.1, group=1, fluid_inside=True)
    assert arc.n == round(0.5 * math.pi / 0.1) + 1
    np.testing.assert_allclose(np.hypot(arc.x0 - 1.0, arc.y0 - 2.0), 0.5)
    np.testing.assert_allclose(arc.nx * (arc.x0 - 1.0) + arc.ny * (arc.y0 - 2.0), -0.5)  # towards the centre
    assert bfm.arc_particles((1.0, 2.0), 0.5, 0.0, math.pi, 0.1, 0, endpoints=False).n == arc.n - 2
    full = bfm.arc_particles((0, 0), 1.0, 0.0, 2 * math.pi, 0.1, 0, fluid_inside=False)
    assert full.n == round(2 * math.pi / 0.1)
    both = bfm.BoundaryParticles.concat([cam, arc, bfm.corner_particle(0, 0, (0, 1), (1, 0), 3)])
    assert both.n == cam.n + arc.n + 1 and both.width[-1] == pytest.approx(0.1)
    with pytest.raises(InputError):
        bfm.concat([bfm.polygon_particles(tri, 0.1, 0, mass=1.0), bfm.polygon_particles(tri, 0.1, 0, mass=2.0)])


# ---------------------------------------------------------------- (5) tangential uniformity, corners
def _forces_on(xs, ys, wall, h=0.1, c0=10.0, beta=0.02):
    """The repulsion of `wall` (at rest) on fluid particles at (xs, ys), through boundary_loop."""
    bf = bfm.BoundaryForce(wall, type("S", (), {"wall_motions": [WallMotion()] * 4, "rho_fluid": 1.0,
                                                "dp": 0.05})(),
                           {"boundary_beta": beta, "boundary_dt_factor": 10.0}, 2.0, h)
    bf.place(0.0, {})
    n = xs.size
    out = [np.zeros(n) for _ in range(6)]
    z = np.zeros(n)
    bfm.boundary_loop(n, np.zeros(n, np.int8), xs, ys, z, z, np.ones(n), np.full(n, 0.05 ** 2), np.full(n, c0),
                      False, np.zeros(1), h, bf.x, bf.y, bf.nx, bf.ny, bf.n2x, bf.n2y, bf.btype, bf.width, bf.width2,
                      bf.u, bf.v, bf.ox, bf.oy, bf.cell, bf.ncx, bf.ncy, bf.cstart, bf.order, bf.mass,
                      bf.viscous_mass, beta * c0 * c0, 0, 1.0, 0, 0.0, 0.0, 0.0, 1.0, c0, *out)
    return out


def test_repulsion_is_tangentially_uniform_along_a_straight_wall():
    """G's partition of unity: a particle moving parallel to a wall of spacing dp_b at fixed height feels the same
    force everywhere (< 1e-12 relative), also next to a box's (concave) corner, where the corner particle ends both
    sides; the tangential component is zero."""
    dpb = 0.05
    wall = bfm.polygon_particles([(0, 0), (4, 0), (4, 1), (0, 1)], dpb, 0, outward=False)
    xs = np.linspace(0.5, 3.5, 997)
    for height in (0.013, 0.05, 0.08, 0.15):
        rx, ry, *_ = _forces_on(xs, np.full(xs.size, height), wall)
        assert ry.min() > 0
        assert (ry.max() - ry.min()) / ry.max() < 1e-12
        assert np.max(np.abs(rx)) < 1e-12 * ry.max()
    # up to the corner: the normal (y) force stays uniform; the left side adds its x push within 2h of it
    xs = np.linspace(1e-3, 0.5, 499)
    rx, ry, *_ = _forces_on(xs, np.full(xs.size, 0.05), wall)
    assert (ry.max() - ry.min()) / ry.max() < 1e-12
    assert np.all(rx[xs < 0.19] > 0) and np.all(rx[xs > 0.2] == 0)


def _outward_from(xs, ys, poly):
    """Unit vectors from the closest point of the polygon's boundary to (xs, ys)."""
    best = np.full(xs.size, np.inf)
    ex, ey = np.zeros(xs.size), np.zeros(xs.size)
    for i in range(len(poly)):
        p, q = poly[i], poly[(i + 1) % len(poly)]
        d = q - p
        s = np.clip(((xs - p[0]) * d[0] + (ys - p[1]) * d[1]) / (d @ d), 0, 1)
        cx, cy = p[0] + s * d[0], p[1] + s * d[1]
        dist = np.hypot(xs - cx, ys - cy)
        m = dist < best
        best[m], ex[m], ey[m] = dist[m], (xs - cx)[m] / dist[m], (ys - cy)[m] / dist[m]
    return ex, ey


def test_convex_corner_force_is_continuous_and_points_out_of_the_tip():
    """Fig. 2.2: around the tip of a triangle the force points away from the solid (a positive component along the
    outward direction from the closest point of the cam), and it does not jump where the rule changes from n_2 to
    the radial vector (r . t_2 = 0) and from the radial vector to n_3 (r . t_3 = 0)."""
    tri = _triangle((0.0, 0.0), 1.0)
    cam = bfm.polygon_particles(tri, 0.05, 0, outward=True)
    tip = tri[0]
    for rad, least in ((0.02, 0.2), (0.06, 0.8), (0.15, 0.99)):  # measured 0.23, 0.87, 0.996
        ang = np.linspace(-math.pi / 2 + 0.35, 3 * math.pi / 2 - 0.35, 2001)  # around the tip, outside the cam
        xs, ys = tip[0] + rad * np.cos(ang), tip[1] + rad * np.sin(ang)
        keep = ~_inside_polygon(xs, ys, tri)
        xs, ys = xs[keep], ys[keep]
        rx, ry, *_ = _forces_on(xs, ys, cam)
        ex, ey = _outward_from(xs, ys, tri)
        assert np.min((rx * ex + ry * ey) / np.hypot(rx, ry)) > least
    c = np.flatnonzero(cam.corner & (np.hypot(cam.x0 - tip[0], cam.y0 - tip[1]) < 1e-12))[0]
    na, nb = np.array([cam.nx[c], cam.ny[c]]), np.array([cam.n2x[c], cam.n2y[c]])
    t2, t3 = np.array([na[1], -na[0]]), np.array([-nb[1], nb[0]])
    for n, t in ((na, t2), (nb, t3)):
        for rho in (0.01, 0.05, 0.12):
            pts = np.array([tip + rho * n + e * t for e in (-1e-10, 1e-10)])
            rx, ry, *_ = _forces_on(pts[:, 0], pts[:, 1], cam)
            assert np.hypot(rx[1] - rx[0], ry[1] - ry[0]) < 1e-7 * np.hypot(rx[0], ry[0])
            assert rx[0] * n[0] + ry[0] * n[1] > 0.99 * np.hypot(rx[0], ry[0])


# ---------------------------------------------------------------- (1) a block thrown at a wall
def _thrown_block(dt):
    dp = 0.05
    xf, yf = lattice(4, 4, dp, 0.4, 0.3)
    n = xf.size
    wall = bfm.polygon_particles([(-0.5, -1.0), (1.5, -1.0), (1.5, 0.0), (-0.5, 0.0)], dp, 0, outward=True)
    sim = Simulation(_setup(xf, yf, np.zeros(n), np.full(n, -1.0), dp, wall, [WallMotion()], (-0.5, 1.5, -0.5, 1.5)),
                     _params(dt=dt))
    ke0 = sim.diagnostics()["kinetic_energy"]
    ymin = 1.0
    limits = set()
    while sim.time < 0.9:
        limits |= set(sim.timestep_limits())
        sim.step(sim.next_dt())
        ymin = min(ymin, float(sim.y[:sim.n_real].min()))
    return sim, ke0, ymin, limits


def test_block_thrown_at_a_wall_is_reflected_without_crossing_it_and_the_ledger_closes():
    """A 4 x 4 block at speed U = 0.1 c0 onto a straight wall of boundary-force particles: it stops short of the
    wall and goes back; the ledger closes to the time discretisation (second order in dt)."""
    dp = 0.05
    res = []
    for dt in (0.0039, 0.00195):  # 0.0039 = the Courant step 0.8 h / 2 c0
        sim, ke0, ymin, limits = _thrown_block(dt)
        d = sim.diagnostics()
        p = sim.particles()
        print(f"dt {dt}: closest approach {ymin / dp:.3f} dp; residual / KE0 {d['energy_residual'] / ke0:.2e}, "
              f"boundary_energy / KE0 {d['boundary_energy'] / ke0:.2e}, viscous {d['viscous_energy'] / ke0:.3f}")
        assert ymin > 0.5 * dp  # measured 0.69 dp
        assert np.all(p["v"] > 0)  # every particle is on its way back
        assert abs(d["energy_residual"]) < 1e-3 * ke0  # measured 3.3e-4, 8.3e-5
        assert d["boundary_energy"] != 0.0 and d["viscous_energy"] > 0
        assert "boundary (2.7.14)" in limits
        res.append(abs(d["energy_residual"]))
    assert res[1] < res[0] / 3.0


# ---------------------------------------------------------------- (2) a block at rest in a box
def test_fluid_at_rest_in_a_box_of_boundary_force_walls_stays_at_rest():
    n = 12
    dp = 1.0 / n
    xf, yf = lattice(n, n, dp)
    wall = bfm.polygon_particles([(0, 0), (1, 0), (1, 1), (0, 1)], dp, 0, outward=False)
    z = np.zeros(xf.size)
    sim = Simulation(_setup(xf, yf, z, z, dp, wall, [WallMotion()], (0.0, 1.0, 0.0, 1.0)), _params())
    c0 = sim.eos.c0
    ke, vmax = [], []
    for t_end in (1.0, 2.0, 3.0):
        v = 0.0
        while sim.time < t_end:
            sim.step(sim.next_dt())
            v = max(v, sim._scan[3])
        ke.append(sim.diagnostics()["kinetic_energy"])
        vmax.append(v)
    d = sim.diagnostics()
    print("max speed / c0 per unit time", [f"{v / c0:.2e}" for v in vmax], "KE", [f"{k:.2e}" for k in ke])
    assert vmax[0] < 0.06 * c0  # the initial adjustment: the first rows are pushed off the walls
    assert vmax[2] < 0.6 * vmax[0] and vmax[2] < 0.02 * c0  # decays
    assert abs(d["energy_residual"]) < 1e-3 * abs(d["boundary_energy"])
    p = sim.particles()
    assert min(p["x"].min(), p["y"].min(), 1 - p["x"].max(), 1 - p["y"].max()) > 0.3 * dp


# ---------------------------------------------------------------- (3) the tip of a convex corner holds
@pytest.mark.parametrize("direction", [90.0, 45.0, 135.0, 60.0, 10.0])
def test_particles_thrown_at_a_triangle_tip_never_enter_it(direction):
    dp = 0.05
    tri = _triangle((0.5, 0.5), 0.3)
    tip = tri[0]
    th = math.radians(direction)
    start = tip + 0.2 * np.array([math.cos(th), math.sin(th)])
    cam = bfm.polygon_particles(tri, dp, 0, outward=True)
    setup = _setup(np.array([start[0]]), np.array([start[1]]), np.array([-math.cos(th)]), np.array([-math.sin(th)]),
                   dp, cam, [WallMotion()], (-0.5, 1.5, -0.5, 1.5),
                   solid_test=lambda x, y, t: _inside_polygon(x, y, tri))
    sim = Simulation(setup, _params())
    dmin = 1.0
    while sim.time < 0.5:
        sim.step(sim.next_dt())  # the solid_test guard raises if the particle gets inside
        dmin = min(dmin, math.hypot(sim.x[0] - tip[0], sim.y[0] - tip[1]))
    assert dmin > 0.3 * dp
    # it went back out: moving away from the tip
    assert (sim.x[0] - tip[0]) * sim.u[0] + (sim.y[0] - tip[1]) * sim.v[0] > 0


def test_solid_test_guard_stops_the_run():
    dp = 0.05
    tri = _triangle((0.5, 0.5), 0.3)
    setup = _setup(np.array([0.5]), np.array([0.5]), np.zeros(1), np.zeros(1), dp,
                   bfm.polygon_particles(tri, dp, 0), [WallMotion()], (-0.5, 1.5, -0.5, 1.5),
                   solid_test=lambda x, y, t: _inside_polygon(x, y, tri))
    sim = Simulation(setup, _params())
    with pytest.raises(NumericalFailure, match="1 fluid particles entered a wall"):
        sim.step(1e-4)


# ---------------------------------------------------------------- (4) a rotating cam in fluid at rest
def _rotating_cam(n=24, omega=4.0, radius=0.25, spacing_factor=1.0):
    dp = 1.0 / n
    centre = (0.5, 0.5)
    tri = _triangle(centre, radius)
    xf, yf = lattice(n, n, dp)
    keep = ~_inside_polygon(xf, yf, tri, margin=-0.5 * dp)  # a gap of dp/2 at least from the cam
    xf, yf = xf[keep], yf[keep]
    z = np.zeros(xf.size)
    cam = bfm.polygon_particles(tri, spacing_factor * dp, 0, outward=True)
    solid = lambda x, y, t, sim=None: _inside_polygon(x, y, _rotated(tri, centre, solid.angle()))  # noqa: E731
    setup = _setup(xf, yf, z, z, dp, cam, [WallMotion("rotate", centre=centre, omega=omega)], (0.0, 1.0, 0.0, 1.0),
                   periodic=(True, True), solid_test=solid)
    return setup, tri, centre, solid


def test_rotating_cam_keeps_the_fluid_out_and_the_ledger_closes():
    setup, tri, centre, solid = _rotating_cam()
    sim = Simulation(setup, _params())
    solid.angle = lambda: sim._wall_angle.get(0, 0.0)
    t_end = (math.pi / 3) / 4.0  # a sixth of a turn at omega = 4 (tip speed 1 = U, c0 = 10)
    while sim.time < t_end - 1e-12:
        sim.step(min(sim.next_dt(), t_end - sim.time))  # the solid_test guard checks every step
    d = sim.diagnostics()
    assert sim._wall_angle[0] == pytest.approx(math.pi / 3)
    p = sim.particles()
    assert not np.any(_inside_polygon(p["x"], p["y"], _rotated(tri, centre, math.pi / 3), margin=-0.2 / 24))
    print(f"wall {d['wall_energy']:.3e} boundary {d['boundary_energy']:.3e} KE {d['kinetic_energy']:.3e} "
          f"residual {d['energy_residual']:.2e}")
    assert d["wall_energy"] > 0 and d["boundary_energy"] != 0
    scale = d["wall_energy"] + abs(d["boundary_energy"])
    assert abs(d["energy_residual"]) < 1e-3 * scale


# ---------------------------------------------------------------- (8) threads; checkpoints
def _short_cam_run(steps=30):
    setup, tri, centre, solid = _rotating_cam(n=20)
    sim = Simulation(setup, _params())
    solid.angle = lambda: sim._wall_angle.get(0, 0.0)
    for _ in range(steps):
        sim.step(sim.next_dt())
    return sim


def test_one_thread_equals_two_threads_bitwise():
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one numba thread only")
    was = numba.get_num_threads()
    try:
        out = []
        for threads in (1, 2):
            numba.set_num_threads(threads)
            sim = _short_cam_run()
            p = sim.particles()
            out.append((p, sim.diagnostics()))
    finally:
        numba.set_num_threads(was)
    for k in ("x", "y", "u", "v", "rho"):
        assert np.array_equal(out[0][0][k], out[1][0][k]), k
    assert out[0][1] == out[1][1]


def test_state_roundtrip_resumes_bitwise_and_keeps_boundary_energy():
    sim = _short_cam_run(10)
    state = sim.state_dict()
    ref = _short_cam_run(10)
    for _ in range(10):
        ref.step(ref.next_dt())
    sim2 = _short_cam_run(0)
    sim2.load_state_dict(state)
    assert sim2.boundary_energy == sim.boundary_energy != 0.0
    for _ in range(10):
        sim2.step(sim2.next_dt())
    a, b = ref.particles(), sim2.particles()
    for k in ("x", "y", "u", "v", "rho"):
        assert np.array_equal(a[k], b[k]), k
    assert ref.diagnostics()["energy_residual"] == sim2.diagnostics()["energy_residual"]


# ---------------------------------------------------------------- (7) MPI: 2 ranks = 1 rank
MPI_SCRIPT = """
import json, sys
sys.path[:0] = [{tests!r}, {repo!r}]
import numpy as np
import test_solver_boundary_force as t
from solver.simulation import Simulation
from solver import parallel
setup, tri, centre, solid = t._rotating_cam(n=20)
sim = Simulation(setup, t._params(decomposition={dec!r}), comm=parallel.world())
solid.angle = lambda: sim._wall_angle.get(0, 0.0)
for _ in range(40):
    sim.step(sim.next_dt())
d = sim.diagnostics()
p = sim.particles()
if sim.comm.is_root:
    print(json.dumps({{"diag": d, "x": p["x"].tolist(), "y": p["y"].tolist(), "u": p["u"].tolist()}}))
"""


@pytest.mark.skipif(mpiexec() is None, reason="no mpiexec")
def test_two_ranks_equal_one(tmp_path):
    res = {}
    for ranks, dec in ((1, "auto"), (2, "2x1")):
        script = tmp_path / f"run{ranks}.py"
        script.write_text(MPI_SCRIPT.format(tests=str(Path(__file__).parent), repo=str(REPO), dec=dec))
        out = run_mpi(ranks, [sys.executable, str(script)], tmp_path)
        assert out.returncode == 0, out.stderr[-3000:]
        res[ranks] = json.loads(out.stdout.strip().splitlines()[-1])
    a, b = res[1], res[2]
    for k in ("x", "y", "u"):
        np.testing.assert_allclose(a[k], b[k], rtol=0, atol=1e-10)
    for k in ("kinetic_energy", "wall_energy", "boundary_energy", "energy_residual"):
        assert a["diag"][k] == pytest.approx(b["diag"][k], rel=1e-8, abs=1e-14), k


# ---------------------------------------------------------------- the walls' viscous friction, calibrated (F8)
def _couette_profile(over, times=(0.225, 0.5), full_mass=False):
    from analysis.validation_reference import analytic_couette

    sim = solver.build("couette", dict({"ny": 20, "checkpoint_interval": 0}, **over))
    if full_mass:  # the mass the boundary particles carried before: the fluid particle's rho dp^2 at any spacing
        sim.bforce.viscous_mass[:] = sim.rho_fluid * sim.dp * sim.dp
    speed, errors, profiles = sim.params["wall_speed"], [], []
    for t in times:
        while sim.time < t - 1e-12:
            sim.step(min(sim.next_dt(), t - sim.time))
        p = sim.particles()
        f = p["kind"] == 0
        order = np.argsort(p["id"][f]) if "id" in p else slice(None)
        y, u = p["y"][f][order], p["u"][f][order]
        exact = analytic_couette(y, sim.time, sim.nu, sim.params["width"], speed)
        errors.append(float(np.sqrt(np.mean((u - exact) ** 2))) / speed)  # the validation's channel error
        profiles.append(u)
    return errors, profiles


@pytest.mark.parametrize("over", [{}, {"boundary_spacing": 1.0},
                                  {"method": "thesis", "kernel": "cubic_spline", "viscosity": "monaghan_signal"}],
                         ids=["morris-dp/2", "morris-dp", "thesis-signal"])
def test_couette_between_boundary_force_walls_matches_the_analytic_profile(over):
    """Start-up Couette flow (Morris et al. 1997) between lines of boundary-force particles: the viscous term takes
    m_beta = rho dp dp_b, one fluid layer's line mass, so the profile's RMS error is within 2 % of the wall speed at
    t = 0.225 and 0.5 s (measured 0.46-0.54 %; fixed layers 0.13-0.23 %) and it is within 2 % of the fixed-layer
    wall's everywhere; with the full fluid mass rho dp^2 per particle at dp/2 (the solver at 40f5b76) the wall is
    too frictional (1.9-2.4 %)."""
    errors, profiles = _couette_profile(dict(over, boundary="force"))
    assert max(errors) < 0.02, errors
    layer_errors, layer_profiles = _couette_profile({})  # four fixed layers, first order (the sphmix wall)
    speed = solver.build("couette", {"ny": 20}).params["wall_speed"]
    assert max(layer_errors) < 0.02
    assert np.max(np.abs(profiles[-1] - layer_profiles[-1])) < 0.02 * speed
    if not over:
        old, _ = _couette_profile({"boundary": "force"}, full_mass=True)
        assert max(old) > 3 * max(errors), (old, errors)
