"""The Stokes reference solver (analysis/stokes.py) on answers it did not produce: circular Couette flow (velocity,
torque), the twin-cam domain's analytic area, rigid rotation on the cams, mass conservation, mesh convergence of
the cams' power, and tracers through one period of the quasi-static flow (finite, in the fluid, reversible)."""
import math

import numpy as np
import pytest

pytest.importorskip("skfem")
pytest.importorskip("triangle")

from analysis import stokes as st  # noqa: E402

R_IN, R_OUT, OMEGA, MU = 1.0, 2.0, 1.0, 1.0
COUETTE_H = (0.4, 0.2, 0.1)


@pytest.fixture(scope="module")
def couette():
    out = []
    for h in COUETTE_H:
        mesh = st.annulus_mesh(R_IN, R_OUT, h)
        sol = st.stokes_solve(mesh, MU, {"inner": lambda x: OMEGA * np.stack([-x[1], x[0]]),
                                         "outer": lambda x: np.zeros_like(x)})
        out.append((mesh, sol))
    return out


@pytest.fixture(scope="module")
def cams():
    """The twin-cam field at t = 0 on two meshes (h = 4 and 2 mm): 0.5 rpm, mu = 50 Pa s, co-rotating."""
    return {h: st.twin_cam_velocity(0.0, h=h) for h in (4.0, 2.0)}


RC = st.TWIN_CAM["cam_radius"]  # the scene's default, 27.5 mm
MIRRORED_RC = 25.5  # mirrored about x = 60 mm the cams collide above 26.24 mm


def cam_radius(rotation):
    return MIRRORED_RC if rotation == "mirrored" else RC


def exact(x):
    return st.couette_velocity(x, R_IN, R_OUT, OMEGA)


def test_couette_velocity_converges_at_second_order(couette):
    # P2 would give O(h^3) in L2 on the exact domain; the polygonal boundary (sagitta h^2 / 8R, rigid rotation
    # imposed on the chords) limits it to O(h^2)
    err = np.array([sol.velocity_error(exact) for _, sol in couette])
    A = -OMEGA * R_IN ** 2 / (R_OUT ** 2 - R_IN ** 2)
    B = OMEGA * R_IN ** 2 * R_OUT ** 2 / (R_OUT ** 2 - R_IN ** 2)
    F = lambda r: A ** 2 * r ** 4 / 4 + A * B * r ** 2 + B ** 2 * math.log(r)  # int r (A r + B/r)^2 dr
    norm = math.sqrt(2 * math.pi * (F(R_OUT) - F(R_IN)))  # ||u_exact||_L2
    order = np.log2(err[:-1] / err[1:])
    assert np.all(order > 1.7), (err, order)
    assert err[-1] < 5e-3 * norm, err


def test_couette_dissipation_equals_exact_torque_times_omega(couette):
    exact_power = st.couette_torque(R_IN, R_OUT, OMEGA, MU) * OMEGA
    rel = []
    for mesh, sol in couette:
        power = sol.dissipation()
        # the inner wall's work: its reactions' torque times omega, the same number (discrete energy identity)
        assert sol.torque(mesh.boundaries["inner"], (0.0, 0.0)) * OMEGA == pytest.approx(power, rel=1e-9)
        rel.append(abs(power - exact_power) / exact_power)
    rel = np.array(rel)
    assert np.all(np.log2(rel[:-1] / rel[1:]) > 1.5), rel
    assert rel[-1] < 5e-3, rel


def test_advect_follows_a_couette_circle(couette):
    sol = couette[-1][1]
    r0 = 1.5
    rate = exact(np.array([r0, 0.0]))[1] / r0  # u_theta / r
    t_half = math.pi / rate
    # RK4 in the exact field: half a turn lands at (-r0, 0), with an error falling as dt^4
    exact_field = lambda p, t: exact(np.asarray(p).T).T
    miss = [np.hypot(*(st.advect([[r0, 0.0]], 0.0, t_half, t_half / n, velocity=exact_field)[0] - (-r0, 0.0)))
            for n in (25, 50)]
    assert miss[1] < 1e-4 * r0 and miss[0] / miss[1] > 12.0, miss
    # in the FEM field (velocity error ~0.3 % at h = 0.1): within 1 % of the half circle's length
    x = st.advect([[r0, 0.0]], 0.0, t_half, t_half / 100, velocity=lambda p, t: sol.velocity(p))[0]
    assert np.hypot(*x) == pytest.approx(r0, abs=1e-2 * r0)
    assert np.hypot(x[0] + r0, x[1]) < 1e-2 * math.pi * r0


@pytest.mark.parametrize("rotation", ["co", "counter", "mirrored"])
def test_twin_cam_mesh_area_is_casing_minus_cams(rotation):
    angle = 0.4
    rc = cam_radius(rotation)
    mesh = st.twin_cam_mesh(angle, h=4.0, rotation=rotation, cam_radius=rc)
    v = mesh.p[:, mesh.t]
    area = 0.5 * np.sum(np.abs((v[0, 1] - v[0, 0]) * (v[1, 2] - v[1, 0]) - (v[0, 2] - v[0, 0]) * (v[1, 1] - v[1, 0])))
    # the casing polygon's vertices lie on the arcs: it misses the circular segment R^2/2 (th - sin th) of each chord
    R = 33.76
    chords = np.hypot(*np.diff(mesh.p[:, mesh.facets[:, mesh.boundaries["casing"]]], axis=1)[:, 0])
    th = 2.0 * np.arcsin(chords / (2.0 * R))
    missing = np.sum(0.5 * R ** 2 * (th - np.sin(th)))
    d = 120.0 - 2 * R  # the union of two discs d apart (minus their lens) minus two equilateral triangles
    lens = 2 * R ** 2 * math.acos(d / (2 * R)) - 0.5 * d * math.sqrt(4 * R ** 2 - d ** 2)
    exact_area = 2 * math.pi * R ** 2 - lens - 2 * (3 * math.sqrt(3) / 4 * rc ** 2)
    assert st.casing_area(120.0, R) - 2.0 * st.cam_area(rc) == pytest.approx(exact_area, rel=1e-14)
    assert area + missing == pytest.approx(exact_area, rel=1e-9)
    assert 0.0 < missing < 1e-2 * exact_area
    tagged = np.concatenate([mesh.boundaries[k] for k in ("casing", "cam_left", "cam_right")])
    assert np.array_equal(np.sort(tagged), np.sort(mesh.boundary_facets()))
    # each cam's boundary is the triangle's perimeter, 3 sqrt(3) r
    for name in ("cam_left", "cam_right"):
        edges = np.hypot(*np.diff(mesh.p[:, mesh.facets[:, mesh.boundaries[name]]], axis=1)[:, 0])
        assert edges.sum() == pytest.approx(3.0 * math.sqrt(3.0) * rc, rel=1e-12)


@pytest.mark.parametrize("rotation", ["co", "counter", "mirrored"])
def test_twin_cam_velocity_is_the_rigid_rotation_on_the_cams(rotation):
    t = 7.0
    rc = cam_radius(rotation)
    field = st.twin_cam_velocity(t, h=4.0, rotation=rotation, cam_radius=rc)
    geo = field.geometry
    omega = 2 * math.pi * 0.5 / 60
    tip_speed = omega * rc
    # where the cams are at t: the left tip at 90 deg + omega t; the right one the same (co), mirrored in the
    # centres' line (counter) or in x = 60 mm (mirrored), the last two turning clockwise
    sign = 1.0 if rotation == "co" else -1.0
    a = math.pi / 2 + omega * t
    right = {"co": a, "counter": -a, "mirrored": math.pi - a}[rotation]
    assert geo["omegas"] == pytest.approx((omega, sign * omega), rel=1e-14)
    for verts, c, ang in zip(geo["cams"], ((33.76, 33.76), (86.24, 33.76)), (a, right)):
        tip = np.array(c) + rc * np.array([math.cos(ang), math.sin(ang)])
        assert np.min(np.hypot(*(verts - tip).T)) < 1e-12
    if rotation == "mirrored":  # the right cam is the left one's mirror image about x = 60 mm
        mirror = np.column_stack([120.0 - geo["cams"][0][:, 0], geo["cams"][0][:, 1]])
        assert np.max(np.min(np.hypot(*(mirror[:, None] - geo["cams"][1][None]).transpose(2, 0, 1)), axis=1)) < 1e-12
    s = np.linspace(0.02, 0.98, 25)
    for verts, c, om in zip(geo["cams"], geo["centres"], geo["omegas"]):
        for k in range(3):
            a, b = verts[k], verts[(k + 1) % 3]
            normal = np.array([b[1] - a[1], a[0] - b[0]]) / np.hypot(*(b - a))  # outward (counter-clockwise cam)
            pts = a + s[:, None] * (b - a) + 1e-7 * normal  # just in the fluid
            u = field.solution.velocity(pts)
            rigid = om * np.column_stack([-(pts[:, 1] - c[1]), pts[:, 0] - c[0]])
            assert np.max(np.abs(u - rigid)) < 1e-5 * tip_speed
    # no slip on the casing: along every casing edge of the mesh, nudged towards the nearer barrel centre
    mesh = field.solution.mesh
    ends = mesh.p[:, mesh.facets[:, mesh.boundaries["casing"]]]  # (2, 2, n)
    pts = np.concatenate([(ends[:, 0] + f * (ends[:, 1] - ends[:, 0])).T for f in (0.1, 0.5, 0.9)])
    centre = np.where(pts[:, :1] < 60.0, geo["centres"][0], geo["centres"][1])
    pts = pts + 1e-7 * (centre - pts) / np.hypot(*(centre - pts).T)[:, None]
    assert np.max(np.abs(field.solution.velocity(pts))) < 1e-5 * tip_speed
    # the cams' work is the dissipation
    assert sum(T * om for T, om in zip(field.torques, geo["omegas"])) == pytest.approx(field.power, rel=1e-9)


def test_twin_cam_flow_is_incompressible(cams):
    ratios = []
    for h, field in cams.items():
        total, div_l2, grad_l2 = field.solution.divergence_norms()
        area = st.casing_area() - 2 * st.cam_area()
        assert abs(total) < 1e-10 * grad_l2 * math.sqrt(area)
        ratios.append(div_l2 / grad_l2)
        # mass conservation: zero net flux through the segment between the cusps (cams included: the field is
        # their rigid rotation inside them)
        dy = math.sqrt(33.76 ** 2 - (60.0 - 33.76) ** 2)
        y = np.linspace(33.76 - dy, 33.76 + dy, 4001)[1:-1]
        ux = field.velocity(np.column_stack([np.full_like(y, 60.0), y]))[:, 0]
        assert abs(np.trapezoid(ux, y)) < 1e-3 * np.trapezoid(np.abs(ux), y)
    assert ratios[1] < ratios[0] < 0.1, ratios  # Taylor-Hood: div u_h -> 0 weakly, its L2 norm with the mesh


def test_twin_cam_power_converges_with_the_mesh(cams):
    coarse, fine = cams[4.0].power, cams[2.0].power
    assert coarse > 0.0 and fine > 0.0
    assert abs(coarse - fine) < 1e-2 * fine, (coarse, fine)
    for field in cams.values():
        assert sum(T * om for T, om in zip(field.torques, field.geometry["omegas"])) == pytest.approx(field.power,
                                                                                                       rel=1e-9)


def test_advect_one_period_stays_in_the_fluid_and_reverses():
    flow = st.twin_cam_flow(n_angles=12, h=4.0)
    period = 20.0 / 0.5  # 1/3 turn at 0.5 rpm
    p0 = np.array([[3.0, 33.76], [60.0, 50.0], [33.76, 10.0], [100.0, 55.0]])
    p1 = st.advect(p0, 0.0, period, 0.5, velocity=flow)
    assert np.all(np.isfinite(p1))
    centres = np.array([[33.76, 33.76], [120.0 - 33.76, 33.76]])
    assert np.all(np.min(np.hypot(p1[:, None, 0] - centres[:, 0], p1[:, None, 1] - centres[:, 1]), axis=1) < 33.76)
    for c in centres:  # after one period the cams are where they started: tips at 90, 210 and 330 deg
        tips = c + RC * np.column_stack([np.cos(np.radians([90, 210, 330])), np.sin(np.radians([90, 210, 330]))])
        inside = np.ones(len(p1), bool)
        for k in range(3):
            a, b = tips[k], tips[(k + 1) % 3]
            inside &= (b[0] - a[0]) * (p1[:, 1] - a[1]) - (b[1] - a[1]) * (p1[:, 0] - a[0]) > 0.0
        assert not np.any(inside)
    assert np.max(np.hypot(*(p1 - p0).T)) > 5.0  # it moved
    # Stokes flow is kinematically reversible: running the cams back returns the tracers
    back = st.advect(p1, period, 0.0, 0.5, velocity=flow)
    assert np.max(np.hypot(*(back - p0).T)) < 1e-3
