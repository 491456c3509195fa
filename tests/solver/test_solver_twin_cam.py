"""The twin-cam scene (Chapter 3): the inferred geometry against what the thesis states (the cusp at (60, 55) mm, the
particle counts), the cams' clearance over a turn, the spin-up's angle, the walls holding the fluid, and bad input
(a colliding cam, the experiment's stiff 50 Pa s) refused with one line."""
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


@pytest.mark.parametrize("n, thesis", [(160, 7995), (240, 18500)])
def test_particle_counts_are_near_the_thesis(n, thesis):
    # Secs. 3.5.2-3.5.3: 7995 particles at 160 across, 18 500 at 240; the inferred cams (28 mm) give a fluid area
    # 1-3 % smaller than the counts imply, never more
    p = params(n_across=n)
    x, y = tc.fluid_lattice(p, p["width"] / n)
    assert 0.97 * thesis < x.size < 1.0 * thesis
    assert np.min(tc.wall_distance(x, y, p)) >= 0.5 * p["width"] / n - 1e-9


def test_cams_keep_clear_over_a_turn_and_a_bigger_cam_is_refused():
    assert tc.check_geometry(params()) == pytest.approx(3.98, abs=0.02)  # same orientation, co-rotating
    assert tc.check_geometry(params(rotation="counter")) == pytest.approx(10.48, abs=0.02)  # mirrored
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
