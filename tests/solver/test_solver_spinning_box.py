"""The spinning (oscillating) box of Section 6.6: the frame acceleration against the cross products it is made
of, free particles that move in straight lines in the lab frame (second order in dt), the rotating and the lab
frame against each other on a small turbulent case (second order in dt), the energy ledger in both frames,
resume and bad input."""
import math

import numpy as np
import pytest

import solver
from analysis.turbulence import vorticity
from solver import cli
from solver.frame import SpinningFrame, frame_acceleration, spin_angle, spin_omega, to_lab, to_rotating
from solver.runner import PROCESS_ATTRS
from solver.scenes import SCENES
from solver.scenes.base import SceneSetup
from solver.scenes.params import resolve
from solver.scenes.spinning_box import boundary_layer_thickness, vortex_peak_vorticity, vortex_radius
from solver.simulation import Simulation
from sph_helpers import reference_and_resumed

A, F = 0.75, 1.0


def z_cross(w, a):
    """w z x a for 2D vectors a (rows), through numpy's 3D cross product."""
    a3 = np.column_stack([a, np.zeros(len(a))])
    return np.cross(np.array([0.0, 0.0, 1.0]) * w, a3)[:, :2]


def test_frame_acceleration_is_coriolis_centrifugal_euler():
    rng = np.random.default_rng(3)
    n = 50
    x, y, u, v = (rng.uniform(-1, 1, n) for _ in range(4))
    kind = np.zeros(n, np.int8)
    kind[:5] = 1  # walls get nothing
    for t in (0.0, 0.4, 2.0, 5.1):
        om, omd = A * math.sin(F * t), A * F * math.cos(F * t)
        r, vel = np.column_stack([x, y]), np.column_stack([u, v])
        expect = -2.0 * z_cross(om, vel) - z_cross(om, z_cross(om, r)) - z_cross(omd, r)
        ax, ay = np.full(n, np.nan), np.full(n, np.nan)
        SpinningFrame(A, F).evaluate(n, x, y, u, v, kind, t, ax, ay)
        np.testing.assert_allclose(ax[5:], expect[5:, 0], atol=1e-14)
        np.testing.assert_allclose(ay[5:], expect[5:, 1], atol=1e-14)
        assert np.all(ax[:5] == 0) and np.all(ay[:5] == 0)
    # about another centre, r is measured from it
    ax, ay = np.zeros(1), np.zeros(1)
    frame_acceleration(1, np.zeros(1, np.int8), np.array([1.5]), np.array([2.0]), np.zeros(1), np.zeros(1),
                       1.0, 2.0, 0.5, 0.0, ax, ay)
    assert (ax[0], ay[0]) == pytest.approx((0.25 * 0.5, 0.0))


def test_spin_law_and_the_lab_transform():
    t = np.linspace(0, 7, 71)
    np.testing.assert_allclose(np.gradient(spin_angle(t, A, F), t, edge_order=2), spin_omega(t, A, F), atol=2e-3)
    rng = np.random.default_rng(1)
    x, y, u, v = (rng.uniform(-1, 1, 20) for _ in range(4))
    th, om = 0.9, -0.4
    xl, yl, ul, vl = to_lab(x, y, u, v, th, om)
    np.testing.assert_allclose(np.hypot(xl, yl), np.hypot(x, y))  # a turn about the centre
    np.testing.assert_allclose(np.arctan2(yl, xl), np.angle(np.exp(1j * (np.arctan2(y, x) + th))))
    back = to_rotating(xl, yl, ul, vl, th, om)
    for a, b in zip(back, (x, y, u, v)):
        np.testing.assert_allclose(a, b, atol=1e-14)
    # at rest in the frame = the rigid rotation omega z x r_lab in the lab, whose vorticity is 2 omega
    _, _, ur, vr = to_lab(x, y, 0 * u, 0 * v, th, om)
    np.testing.assert_allclose(np.column_stack([ur, vr]), z_cross(om, np.column_stack([xl, yl])), atol=1e-14)
    w = vorticity(xl, yl, ur, vr, h=1.0, radius_factor=3.0)
    np.testing.assert_allclose(w, 2 * om, atol=1e-12)


def _free_particles(dt, t_end=2.0):
    """Three fluid particles too far apart to interact, in the rotating frame of (6.6.1); the solver's own step."""
    x0, y0 = np.array([0.3, -0.6, 0.1]), np.array([0.2, 0.4, -0.7])
    u0, v0 = np.array([0.4, -0.1, 0.3]), np.array([0.1, 0.5, -0.2])
    k = x0.size
    setup = SceneSetup(x=x0, y=y0, u=u0, v=v0, rho=np.full(k, 1000.0), m=np.full(k, 0.1), kind=np.zeros(k, np.int8),
                       dp=0.05, rho_fluid=1000.0, velocity_scale=1.0, nu=0.0, domain=(-3.0, 3.0, -3.0, 3.0),
                       periodic=(False, False), body_acceleration=SpinningFrame(A, F))
    params = resolve("spinning_box", SCENES["spinning_box"].params, {"viscosity": "none", "dt": dt})
    sim = Simulation(setup, params)
    sim.advance(int(round(t_end / dt)))
    p = sim.particles()
    d = sim.diagnostics()
    assert sim.time == pytest.approx(t_end)
    xl, yl, ul, vl = to_lab(p["x"], p["y"], p["u"], p["v"], spin_angle(sim.time, A, F), spin_omega(sim.time, A, F))
    # Omega(0) = 0: the frames coincide at t = 0, so the lab motion is r0 + v0 t
    err_r = np.max(np.hypot(xl - (x0 + u0 * t_end), yl - (y0 + v0 * t_end)))
    err_v = np.max(np.hypot(ul - u0, vl - v0))
    # the frame's work is the change of the kinetic energy relative to the frame: the ledger closes exactly
    assert abs(d["energy_residual"]) < 1e-12 * abs(d["frame_energy"])
    return err_r, err_v


def test_free_particles_move_in_straight_lines_in_the_lab_frame():
    errs = [_free_particles(dt) for dt in (0.02, 0.01, 0.005)]
    for (r1, v1), (r2, v2) in zip(errs, errs[1:]):
        assert 3.5 < r1 / r2 < 4.5 and 3.5 < v1 / v2 < 4.5  # second order in dt
    assert errs[-1][0] < 1e-4 and errs[-1][1] < 1e-4


SMALL = {"n": 24, "wall_order": 0, "t_end": 1.0, "n_snapshots": 1}


def _frames_differ(dt):
    """Lab against rotating frame at t = 1, n = 24: relative differences of the lab kinetic energy, the lab
    vorticity field (RMS) and the lab velocities (RMS)."""
    runs = {}
    for frame in ("rotating", "lab"):
        sim = solver.build("spinning_box", dict(SMALL, frame=frame, dt=dt))
        sim.advance(int(round(1.0 / dt)))
        runs[frame] = (sim, sim.particles(), sim.diagnostics())
    (rs, pr, dr), (ls, pl, dl) = runs["rotating"], runs["lab"]
    assert dr["frame_angle"] == dl["frame_angle"] == pytest.approx(spin_angle(1.0, A, F))
    assert abs(ls._wall_angle[0] - dl["frame_angle"]) < 1e-6  # the walls' midpoint-rule angle, O(dt^2)
    th, om = dr["frame_angle"], dr["frame_omega"]
    x, y, u, v = to_lab(pr["x"], pr["y"], pr["u"], pr["v"], th, om)
    f = pr["kind"] == 0
    m = rs.m[0]
    ke_rot, ke_lab = (0.5 * m * np.sum(a[f] ** 2 + b[f] ** 2) for a, b in ((u, v), (pl["u"], pl["v"])))
    assert np.max(np.hypot(x - pl["x"], y - pl["y"])) < 0.01 * rs.dp  # the same particles in the same places
    w_rot = vorticity(pr["x"], pr["y"], pr["u"], pr["v"], rs.h)[f] + 2.0 * om  # omega_lab = omega_rot + 2 Omega
    w_lab = vorticity(pl["x"], pl["y"], pl["u"], pl["v"], ls.h)[f]
    dvel = np.sqrt(np.mean((u[f] - pl["u"][f]) ** 2 + (v[f] - pl["v"][f]) ** 2) /
                   np.mean(pl["u"][f] ** 2 + pl["v"][f] ** 2))
    return abs(ke_rot - ke_lab) / ke_lab, np.sqrt(np.mean((w_rot - w_lab) ** 2) / np.mean(w_lab ** 2)), dvel


def test_lab_and_rotating_frames_agree_to_second_order_in_dt():
    """The SPH pair terms are the same in both frames: positions enter through r_ab, the viscosity (2.5.18) and
    continuity through v_ab . r_ab, and a rigid rotation's relative velocity Omega z x r_ab is normal to r_ab; the
    walls carry the wall velocity in both (wall_order 0). What differs is the time integration (the frame term
    evaluated at the predicted v^1/2; the walls turned by a midpoint rule), O(dt^2): measured 1.4e-5 / 3.7e-6 in
    KE and 2.4e-5 / 6.0e-6 in the vorticity at dt = 4e-3 / 2e-3 (the Courant limit is 4.3e-3)."""
    coarse, fine = _frames_differ(4e-3), _frames_differ(2e-3)
    assert coarse[0] < 5e-5 and coarse[1] < 1e-4 and coarse[2] < 3e-4
    for c, f in zip(coarse, fine):
        assert c / f > 3.0  # second order: 4 when halving dt


@pytest.mark.parametrize("frame", ["rotating", "lab"])
def test_energy_ledger_closes(frame):
    cfg = {"n": 20, "t_end": 2.0, "frame": frame} | ({"wall_order": 0} if frame == "lab" else {})  # rotating: sphmix
    sim = solver.build("spinning_box", cfg)
    sim.advance(300)
    d = sim.diagnostics()
    work = abs(d["frame_energy"]) if frame == "rotating" else abs(d["wall_energy"])
    assert work > 0.5 * d["kinetic_energy"] > 0
    if frame == "rotating":
        assert d["external_energy"] == d["frame_energy"] and d["wall_energy"] == 0 and d["frame_power"] != 0
    else:
        assert "frame_energy" not in d and d["external_energy"] == 0
    assert abs(d["energy_residual"]) < 1e-4 * work and abs(d["energy_residual"]) < 1e-4 * d["kinetic_energy"]
    assert d["frame_angle"] == pytest.approx(spin_angle(sim.time, A, F))
    assert d["frame_omega"] == pytest.approx(spin_omega(sim.time, A, F))


def test_scene_constants_and_predictions():
    sim = solver.build("spinning_box", {"n": 16})
    assert sim.nu == pytest.approx(1.5e-4) and sim.U == 1.5 and sim.eos.c0 == pytest.approx(15.0)
    p = sim.particles()
    f = p["kind"] == 0
    assert np.sqrt(np.mean(p["u"][f] ** 2 + p["v"][f] ** 2)) == pytest.approx(0.1875)
    assert (sim.xlo, sim.xhi) == (-1.0, 1.0)
    lab = solver.build("spinning_box", {"n": 16, "frame": "lab", "wall_order": 0})
    assert lab.xhi == pytest.approx(math.sqrt(2) * (1 + 4 * 2 / 16)) and lab.body is None
    re_f = 5000 * 1.25
    assert boundary_layer_thickness(5000, 1.25) == pytest.approx(0.0561, abs=1e-4)  # (6.6.2)
    assert vortex_radius(5000, 1.25) == pytest.approx(0.134, abs=1e-3)  # (6.6.3)
    assert vortex_peak_vorticity(5000, 1.25, 1.0) == pytest.approx(22.9, abs=0.05)  # (6.6.4), per unit A
    assert vortex_peak_vorticity(5000, 1.25, A) == pytest.approx(0.29 * math.sqrt(re_f) * A)


def test_spinning_run_resumes_exactly(tmp_path):
    cfg = {"n": 16, "t_end": 0.3, "diag_every": 5, "n_snapshots": 2, "checkpoint_interval": 1e-9}
    a, b = reference_and_resumed("spinning_box", cfg, tmp_path, 17)
    for name in ("frame_energy", "frame_power", "frame_angle", "frame_omega"):
        assert name in a and a[name].attrs["units"]
    assert a.attrs["frame"] == "rotating" and a.attrs["spin_amplitude"] == A and a.attrs["spin_frequency"] == F
    for name in list(a.data_vars) + list(a.coords):
        assert np.array_equal(a[name].values, b[name].values), name
    for k in a.attrs:
        if k not in PROCESS_ATTRS:
            assert a.attrs[k] == b.attrs[k], k


@pytest.mark.parametrize("sets, word", [
    (["frame=spin"], "frame"),
    (["frame=lab"], "wall_order"),  # the sphmix preset's first-order walls cannot turn
    (["spin_frequency=0"], "spin_frequency"),
    (["initial_rms=-1"], "initial_rms"),
    (["re=abc"], "re"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, sets, word):
    args = ["run", "spinning_box", "--quiet", "--out", str(tmp_path / "o.nc")]
    for s in sets:
        args += ["--set", s]
    assert cli.main(args + ["--set", "n=8"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and word in err, err
    assert not any(tmp_path.iterdir())
