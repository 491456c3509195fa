"""Boundary-force particles (Section 2.6, eqs 2.6.1-2.6.4, Fig. 2.2; time step 2.7.14): solver/boundary_force.py."""
import math

import numpy as np
import pytest

from solver import boundary_force as bfm
from solver.errors import InputError
from solver.scenes.base import WallMotion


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
                      beta * c0 * c0, 0, 1.0, 0, 0.0, 0.0, 0.0, 1.0, c0, *out)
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
