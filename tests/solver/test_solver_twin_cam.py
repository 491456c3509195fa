"""The twin-cam scene (Chapter 3): the inferred geometry against what the thesis states (the cusp at (60, 55) mm, the
particle counts), the cams' clearance over a turn, the spin-up's angle, the walls holding the fluid, and bad input
(a colliding cam, the experiment's stiff 50 Pa s) refused with one line, and the arrangement mirrored about x = W/2
(`rotation: mirrored`): mirror-symmetric at every time, refused above half the centre distance."""
import math

import numpy as np
import pytest

import solver
from solver.errors import InputError
from solver.scenes import twin_cam as tc
from solver.scenes.params import resolve
from sph_helpers import run_cli


def params(**over):
    return resolve("twin_cam", tc.PARAMS, {"boundary": "layers", **over})


def test_cusp_is_where_the_thesis_puts_the_top_corner_of_the_chamber():
    # Sec. 3.6.2: "the top corner of the outside chamber (x, y) = (60, 55) (in mm)"; the barrels' radius was
    # inferred from it, so the circles must meet there
    p = params()
    top, bottom = tc.cusps(p["width"], p["barrel_radius"])
    assert top[0] == pytest.approx(60.0) and top[1] == pytest.approx(55.0, abs=0.01)
    c = tc.barrel_centres(p["width"], p["barrel_radius"])
    for q in (top, bottom):
        for ci in c:
            assert math.hypot(*(q - ci)) == pytest.approx(p["barrel_radius"])


def test_casing_distance_is_zero_on_the_wall_and_R_at_the_centres():
    p = params()
    W, R = p["width"], p["barrel_radius"]
    c = tc.barrel_centres(W, R)
    th = np.linspace(0.6 * math.pi, 1.4 * math.pi, 50)  # the left barrel's outer arc
    d = tc.casing_signed_distance(c[0, 0] + R * np.cos(th), c[0, 1] + R * np.sin(th), W, R)
    assert np.max(np.abs(d)) < 1e-9
    assert tc.casing_signed_distance(np.array([c[0, 0]]), np.array([c[0, 1]]), W, R)[0] == pytest.approx(R)
    # outside the union: negative; just inside the other barrel near the cusp: the cusp is the nearest wall point
    assert tc.casing_signed_distance(np.array([-1.0]), np.array([c[0, 1]]), W, R)[0] == pytest.approx(-1.0)
    top = tc.cusps(W, R)[0]
    d = tc.casing_signed_distance(np.array([top[0]]), np.array([top[1] - 2.0]), W, R)[0]
    assert 0 < d <= 2.0 + 1e-12


def test_triangle_distance_inside_is_the_inradius_at_the_centre():
    verts = tc.triangle((0.0, 0.0), 28.0, 0.3)
    assert tc.triangle_signed_distance(np.array([0.0]), np.array([0.0]), verts)[0] == pytest.approx(-14.0)
    for v in verts:
        assert abs(tc.triangle_signed_distance(np.array([v[0]]), np.array([v[1]]), verts)[0]) < 1e-9


@pytest.mark.parametrize("n, thesis", [(160, 7995), (240, 18500), (400, 52000)])
def test_particle_counts_are_the_thesis(n, thesis):
    # Secs. 3.5.2-3.5.3: 7995 particles at 160 across, 18 500 at 240, 52 000 at 400; the default cams (27.5 mm)
    # give 7978, 18 468 and 51 782 fluid particles (the scene's own build, no stepping; the fluid lattice is the
    # same for either wall model)
    sim = solver.build("twin_cam", {"n_across": n, "checkpoint_interval": 0})
    s = sim.particles()
    fluid = s["kind"] == 0
    assert abs(int(fluid.sum()) / thesis - 1.0) < 0.005
    p = params(n_across=n)
    assert np.min(tc.wall_distance(s["x"][fluid], s["y"][fluid], p)) >= 0.5 * p["width"] / n - 1e-9


def test_28_mm_cams_are_short_of_the_thesis_counts():
    # the former default: 1.3-2.3 % fewer fluid particles than the thesis at 160 and 240 across
    for n, thesis in ((160, 7995), (240, 18500)):
        p = params(n_across=n, cam_radius=28.0)
        x, _ = tc.fluid_lattice(p, p["width"] / n)
        assert 0.97 * thesis < x.size < 0.99 * thesis


def test_cams_keep_clear_over_a_turn_and_a_bigger_cam_is_refused():
    assert tc.check_geometry(params()) == pytest.approx(4.85, abs=0.02)  # same orientation, co-rotating
    assert tc.check_geometry(params(rotation="counter")) == pytest.approx(11.23, abs=0.02)  # mirrored in y
    assert tc.check_geometry(params(cam_radius=28.0)) == pytest.approx(3.98, abs=0.02)
    assert tc.check_geometry(params(rotation="counter", cam_radius=28.0)) == pytest.approx(10.48, abs=0.02)
    with pytest.raises(InputError, match="collide"):
        tc.check_geometry(params(cam_radius=31.0))
    with pytest.raises(InputError, match="less than a particle spacing"):  # 0.52 mm apart at 30 mm
        tc.build(params(cam_radius=30.0))
    with pytest.raises(InputError, match="does not fit"):
        tc.check_geometry(params(cam_radius=34.0))


def test_spin_up_angle_is_the_integral_of_the_speed():
    om, ts = 0.05, 4.0
    t = np.linspace(0.0, 10.0, 20001)
    speed = np.array([om * tc.spin_factor(s, ts) for s in t])
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(t))])
    for k in (2000, 8000, 12000, 20000):
        assert tc.cam_angle_at(t[k], om, ts) == pytest.approx(integral[k], rel=1e-6, abs=1e-10)
    assert tc.cam_angle_at(10.0, om, ts) == pytest.approx(om * (10.0 - ts / 2))


def test_layer_walls_hold_the_fluid_while_the_cams_turn():
    # a coarse mixer with fast cams for a tenth of a turn: no fluid particle inside a cam or outside the casing
    sim = solver.build("twin_cam", {"boundary": "layers", "n_across": 40, "rpm": 6.0, "spin_up": 0.5,
                                    "method": "thesis"})
    sim.advance(400)
    s = sim.particles()
    f = s["kind"] == 0
    p = params(n_across=40, rpm=6.0, spin_up=0.5)
    om = tc.cam_omegas(p)
    angles = [tc.cam_angles(p)[i] + tc.cam_angle_at(sim.time, om[i], p["spin_up"]) for i in range(2)]
    assert sim.time > 0.5
    assert np.min(tc.wall_distance(s["x"][f], s["y"][f], p, angles)) > 0.0
    d = sim.diagnostics()
    assert abs(d["energy_residual"]) < 1e-3 * max(abs(d["wall_energy"]), d["kinetic_energy"])


def test_the_experiments_viscosity_is_refused_as_stiff(tmp_path):
    r = run_cli(["run", "twin_cam", "--set", "mu=50", "--set", "n_across=40", "--set", "boundary=layers", "--out", "x.nc"],
                tmp_path)
    assert r.returncode == 2
    assert "stiff case refused" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x.nc").exists()


def test_bad_geometry_is_one_line_and_exit_2(tmp_path):
    r = run_cli(["run", "twin_cam", "--set", "cam_radius=31", "--set", "boundary=layers", "--out", "x.nc"], tmp_path)
    assert r.returncode == 2 and "collide" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def mirror_x(points, width=120.0):
    return np.column_stack([width - points[:, 0], points[:, 1]])


def same_set(a, b):
    """Largest distance from a point of a to the nearest of b (a and b the same size)."""
    assert len(a) == len(b)
    return float(np.max(np.min(np.hypot(a[:, None, 0] - b[None, :, 0], a[:, None, 1] - b[None, :, 1]), axis=1)))


def test_mirrored_cams_are_mirror_images_about_the_middle_at_every_time():
    p = params(rotation="mirrored", cam_radius=25.5)
    c = tc.barrel_centres(p["width"], p["barrel_radius"])
    for t in (0.0, 1.3, 4.0, 11.0, 27.5, 60.0, 97.0):
        a = tc.cam_angles_at(p, t)
        left, right = (tc.triangle(c[i], p["cam_radius"], a[i]) for i in range(2))
        assert same_set(mirror_x(left), right) < 1e-12, t
    # the least distance over a turn is exact: (W - 2R) - 2 cam_radius, with a tip of each on the centres' line
    gap = tc.check_geometry(p)
    assert gap == pytest.approx(52.48 - 51.0, abs=1e-9)
    # and the generic sampled distance (the co/counter check) agrees
    sampled = tc.check_geometry({**p, "rotation": "counter", "cam_angle": p["cam_angle"] + 60.0})
    assert sampled > 0.0
    assert tc.mirrored_collision_radius(p["width"], p["barrel_radius"]) == pytest.approx(26.24)
    # counter is not mirror-symmetric about x = W/2; it is so after half a flow period (20 s at 0.5 rpm)
    q = params(rotation="counter")
    a0, a1 = tc.cam_angles_at(q, 30.0), tc.cam_angles_at(q, 50.0)
    left, right = tc.triangle(c[0], q["cam_radius"], a0[0]), tc.triangle(c[1], q["cam_radius"], a0[1])
    assert same_set(mirror_x(right), left) > 1.0
    assert same_set(mirror_x(right), tc.triangle(c[0], q["cam_radius"], a1[0])) < 1e-9


@pytest.mark.parametrize("boundary", ["layers", "force"])
def test_mirrored_walls_stay_mirror_symmetric_while_turning(boundary):
    sim = solver.build("twin_cam", {"rotation": "mirrored", "cam_radius": 24.0, "boundary": boundary,
                                    "n_across": 40, "rpm": 6.0, "spin_up": 0.5, "checkpoint_interval": 0})
    dp = 3.0
    for steps in (0, 60, 60):
        sim.advance(steps)
        s = sim.particles()
        xy = np.column_stack([s["x"], s["y"]])
        if boundary == "force":  # the boundary-force particles, placed at the cams' angles
            wall = np.column_stack([sim.bforce.x, sim.bforce.y])
        else:  # the fixed wall layers
            wall = xy[s["kind"] != 0]
        assert len(wall) > 100
        assert same_set(mirror_x(wall), wall) < 1e-9 * dp, sim.time
        if boundary == "layers":  # the fluid too (with boundary-force walls it is not: the cam-tip corner
            # particles' forces are not reflection-equivariant, 1e-3 mm off after one step near the tips)
            fluid = s["kind"] == 0
            assert same_set(mirror_x(xy[fluid]), xy[fluid]) < 1e-6 * dp, sim.time
    assert sim.time > 0.0


def test_mirrored_cams_above_half_the_centre_distance_are_refused_with_one_line(tmp_path):
    with pytest.raises(InputError, match="collides in the mirrored arrangement") as e:
        tc.check_geometry(params(rotation="mirrored"))  # the default 27.5 mm
    assert "26.24 mm" in str(e.value) and "\n" not in str(e.value)
    with pytest.raises(InputError, match="less than a particle spacing.*mirrored needs cam_radius <= 25.87 mm"):
        tc.build(params(rotation="mirrored", cam_radius=26.0))  # 0.48 mm apart at 0.75 mm spacing
    r = run_cli(["run", "twin_cam", "--set", "rotation=mirrored", "--set", "n_across=40", "--out", "x.nc"], tmp_path)
    assert r.returncode == 2 and "collides in the mirrored arrangement" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x.nc").exists()
