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


def _run_with_work(t_end, power_w_per_m, dissipation_w_per_m, **params):
    """A twin_cam run's diagnostics whose walls book work at a constant rate (W/m, in the scene's energy unit)."""
    import xarray as xr

    t = np.linspace(0.0, t_end, 121)
    scale = 1.0 / mr.ENERGY_TO_J_PER_M
    ds = xr.Dataset({"wall_energy": ("time", power_w_per_m * scale * t),
                     "viscous_energy": ("time", dissipation_w_per_m * scale * t)}, coords={"time": t})
    p = dict(width=120.0, barrel_radius=33.76, cam_radius=27.5, cam_angle=90.0, rotation="co", rpm=0.5,
             spin_up=4.0, mu=0.005)
    p.update(params)
    return ds, p


def test_power_row_books_the_walls_work_and_scales_the_stokes_power_with_mu():
    """Over the last period after the spin-up (20-60 s of a 60 s run at 0.5 rpm): the SPH power is the booked work's
    rate; the Stokes power is linear in mu (exactly 10x from 0.005 to 0.05 Pa s) and over a whole period is the mean
    of the solves' powers (the linear interpolation between them averages to their mean)."""
    pytest.importorskip("skfem")
    pytest.importorskip("triangle")
    from analysis import stokes

    ds, p = _run_with_work(60.0, 3e-3, 2e-3)
    row = mr.power_row(ds, p, h=4.0, n_angles=2, samples=2001)
    assert (row["power_t0"], row["power_t1"]) == (20.0, 60.0)
    assert row["sph_power"] == pytest.approx(3e-3, rel=1e-12)
    assert row["sph_dissipation"] == pytest.approx(2e-3, rel=1e-12)
    grid = [stokes.twin_cam_solve(2.0 * math.pi / 3.0 * k / 2, h=4.0, **mr.geometry_of(p)).power for k in range(2)]
    assert row["stokes_power"] == pytest.approx(np.mean(grid) * 0.005 / 50.0, rel=2e-3)
    assert row["power_ratio"] == pytest.approx(row["sph_power"] / row["stokes_power"], rel=1e-12)
    row10 = mr.power_row(ds, dict(p, mu=0.05), h=4.0, n_angles=2, samples=2001)
    assert row10["stokes_power"] == pytest.approx(10.0 * row["stokes_power"], rel=1e-12)
    # at the grid angles the interpolated power is the solve's own
    tk = np.array([0.0, 20.0])   # 0 and 1/6 turn at 0.5 rpm: grid angles 0 and 1 of 2
    np.testing.assert_allclose(stokes.twin_cam_power(tk, n_angles=2, h=4.0, **mr.geometry_of(p)), grid, rtol=1e-12)


def test_power_row_refuses_a_run_that_ends_in_its_spin_up():
    ds, p = _run_with_work(3.0, 1e-3, 1e-3)
    with pytest.raises(ValueError, match="spin-up"):
        mr.power_row(ds, p)


def test_poincare_section_tells_a_regular_flow_from_a_stretching_one(monkeypatch):
    """With the Stokes flow replaced by known ones: a rigid turn of one revolution per period about a cam centre
    maps every seed onto itself (twins stay 1e-6 apart: regular); a saddle flow about the same centre that stretches
    by e^(a T) per period parts every twin beyond the chaos threshold within the section's periods."""
    pytest.importorskip("skfem")
    pytest.importorskip("triangle")
    from analysis import stokes

    p = {"width": 120.0, "barrel_radius": 33.76, "cam_radius": 27.5, "cam_angle": 90.0, "rotation": "co",
         "rpm": 0.5}
    (cx, cy), _ = geometry.barrel_centres(p["width"], p["barrel_radius"])
    T = mr.flow_period(p)

    def rigid(**_):
        om = 2.0 * math.pi / T
        return lambda x, t: om * np.column_stack([-(x[:, 1] - cy), x[:, 0] - cx])

    def saddle(**_):
        a = math.log(50.0) / T   # a stretch of 50 per period, area-preserving
        return lambda x, t: a * np.column_stack([x[:, 0] - cx, -(x[:, 1] - cy)])

    monkeypatch.setattr(stokes, "twin_cam_flow", rigid)
    pts, growth, chaotic = mr.poincare_section(p, 120.0, spacing=12.0, n_periods=4, dt=0.25)
    assert pts.shape[0] == 5 and pts.shape[1] > 10
    np.testing.assert_allclose(pts[-1], pts[0], atol=1e-4)   # RK4 at dt = 0.25 s over four turns
    np.testing.assert_allclose(growth, 1.0, rtol=1e-3)
    assert not chaotic.any()
    monkeypatch.setattr(stokes, "twin_cam_flow", saddle)
    pts, growth, chaotic = mr.poincare_section(p, 120.0, spacing=12.0, n_periods=4, dt=0.25)
    np.testing.assert_allclose(growth, 50.0 ** 4, rtol=1e-3)   # the twins are offset along the stretching x
    assert chaotic.all()
