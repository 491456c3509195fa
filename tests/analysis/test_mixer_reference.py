"""SPH-beside-Stokes transport (analysis/mixer_reference.py) on answers it did not produce: the spin-up clock is the
integral of its rate, a tracer inside a cam turns rigidly by the scene's own cam angle (spin-up lag included), and
the transport difference is 0 for identical transport and scales with a known offset."""
import math

import numpy as np
import pytest

from analysis import mixer_reference as mr
from solver.scenes import twin_cam as geometry


def test_spin_up_clock_is_the_integral_of_its_rate():
    omega, spin_up = 0.05, 4.0
    ts = np.linspace(0.0, 10.0, 20001)
    rate = np.array([mr.spin_up_clock(t, omega, spin_up)[1] for t in ts])
    tau = np.array([mr.spin_up_clock(t, omega, spin_up)[0] for t in ts])
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(ts))])
    assert np.max(np.abs(integral - tau)) < 1e-6
    assert tau[-1] == pytest.approx(10.0 - 0.5 * spin_up, rel=1e-12) and rate[-1] == 1.0 and rate[0] == 0.0


def test_transport_difference_is_zero_for_identical_transport_and_scales_with_an_offset():
    rng = np.random.default_rng(3)
    x0 = rng.uniform(0, 10, (500, 2))
    ref = x0 + np.array([3.0, 4.0])  # every displacement 5
    assert mr.transport_difference(x0, ref, ref) == 0.0
    assert mr.transport_difference(x0, ref + np.array([0.5, 0.0]), ref) == pytest.approx(0.1, rel=1e-12)


def test_a_tracer_inside_a_cam_turns_rigidly_by_the_scenes_cam_angle():
    pytest.importorskip("skfem")
    pytest.importorskip("triangle")
    p = {"width": 120.0, "barrel_radius": 33.76, "cam_radius": 27.5, "cam_angle": 90.0, "rotation": "co",
         "rpm": 0.5, "spin_up": 4.0}
    c = geometry.barrel_centres(p["width"], p["barrel_radius"])[0]
    x0 = np.array([[c[0] + 5.0, c[1]], [c[0], c[1] - 8.0]])  # inside the cam (inradius 13.75 mm) at every angle
    times = [2.0, 17.0]
    xs = mr.reference_positions(p, x0, times, h=8.0, n_angles=6, dt=0.25)
    for x, t in zip(xs, times):
        a = geometry.cam_angle_at(t, 2.0 * math.pi * p["rpm"] / 60.0, p["spin_up"])
        rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        expect = (x0 - c) @ rot.T + c
        assert np.max(np.abs(x - expect)) < 1e-6


def test_period_map_of_the_co_rotating_cams_has_one_hyperbolic_orbit_with_one_multiplier():
    """The co-rotating Stokes flow's period map has a hyperbolic fixed point in the gap between the cams (the
    manifolds' crossing); following it to later phases gives the same orbit, so its multiplier (an invariant of a
    periodic orbit: the period maps of two phases are conjugate) agrees at every phase, and at t0 + T it is where
    the orbit started."""
    pytest.importorskip("skfem")
    pytest.importorskip("triangle")
    p = {"width": 120.0, "barrel_radius": 33.76, "cam_radius": 27.5, "cam_angle": 90.0, "rotation": "co",
         "rpm": 0.5}
    T = mr.flow_period(p)
    rows = mr.periodic_points(p, [120.0, 120.0 + T / 3, 120.0 + T], h=4.0, n_angles=24, dt=0.5, grid=4.0)
    hyp = [r for r in rows if r[3] == "hyperbolic"]
    assert [r[0] for r in hyp] == [120.0, 120.0 + T / 3, 120.0 + T]
    first, third, again = hyp
    assert 55.0 < first[1] < 65.0 and 25.0 < first[2] < 45.0  # between the cams, about the barrels' centre line
    assert third[4] == pytest.approx(first[4], rel=0.03) and first[4] > 2.0
    assert np.hypot(again[1] - first[1], again[2] - first[2]) < 1e-3
