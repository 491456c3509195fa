"""The physics review of 3a8da9c (../shared/reviews/solver-physics-3a8da9c.md): each finding's fix, checked
against what could fail -- an energy ledger that closes, a linear-stability bound, densities beside walls,
the order of the external-work term, the direction of the anti-clumping force, the lattice moments."""
import math

import numpy as np
import pytest

import solver
from solver import rates
from solver.errors import InputError
from solver.kernels import KERNEL_CODES, fourier_2d, shift_peak
from solver.scenes import SCENES, load_scene
from solver.scenes.base import WallMotion, check_resolution
from solver.simulation import Simulation, shift_increments
from solver.viscosity import lattice_ratio, viscosity_parameter

from test_solver_wall_motion import _box_with_moving_walls


def _run(sim, t_end):
    """Advance to t_end; return (max |energy_residual|, max kinetic energy, last diagnostics)."""
    res, ke = 0.0, 0.0
    while sim.time < t_end - 1e-12:
        sim.step(sim.next_dt())
        d = sim.diagnostics()
        res = max(res, abs(d["energy_residual"]))
        ke = max(ke, d["kinetic_energy"])
    return res, ke, d


# ------------------------------------------------------------------ A3: the ledger closes in every scene
LEDGER_CASES = [
    ("taylor_green", {"nx": 24, "viscosity": "none", "shifting": 0.0}, 0.2),  # inviscid
    ("taylor_green", {"nx": 24}, 0.3),  # viscous, shifting on (the scene default)
    ("taylor_green", {"nx": 24, "kernel": "cubic_spline", "anticlump": 0.2, "rho0_ratio": 0.99,
                      "shifting": 0.0}, 0.2),  # strong anti-clumping under a background pressure
    ("taylor_green", {"nx": 24, "kernel": "cubic_spline", "anticlump": 0.01, "anticlump_form": "monaghan",
                      "shifting": 0.0}, 0.2),
    ("lid_driven_cavity", {"nx": 16}, 0.4),  # a sliding lid
    ("lid_driven_cavity", {"nx": 16, "method": "thesis", "kernel": "cubic_spline"}, 0.4),
    ("lid_driven_cavity", {"nx": 16, "density": "summation"}, 0.4),
    ("couette", {"ny": 16}, 0.1),
    ("poiseuille", {"ny": 16}, 0.1),  # body force
    ("decaying_box", {"n": 20, "method": "thesis"}, 0.3),  # anti-clumping, zeroth-order walls
    ("decaying_box", {"n": 20, "reinit_every": 10}, 0.3),  # density smoothing
]


@pytest.mark.parametrize("scene,over,t_end", LEDGER_CASES)
def test_energy_residual_closes(scene, over, t_end):
    sim = solver.build(scene, dict(over, checkpoint_interval=0))
    res, ke, d = _run(sim, t_end)
    assert res < 1e-3 * ke, (res / ke, d)
    assert d["total_energy"] - sim.energy0 == pytest.approx(d["energy_residual"], abs=1e-14 * ke)


def test_moving_walls_book_their_work():
    """Translating and rotating walls stir fluid at rest: every joule of kinetic energy it gains is booked as
    wall work (dissipation is positive, the residual tiny)."""
    out = []
    for dt in (1e-3, 5e-4):
        sim, _ = _box_with_moving_walls(WallMotion("translate", velocity=(0.05, -0.02)),
                                        WallMotion("rotate", centre=(0.5, 0.5), omega=0.8))
        sim.params["dt"] = dt
        res, ke, d = _run(sim, 0.15)
        assert ke > 0 and d["wall_energy"] > 0 and d["viscous_energy"] > 0
        assert res < 1e-3 * ke
        out.append(res)
    assert out[0] / out[1] > 3.0  # the residual is the second-order time discretisation


def test_lid_work_is_not_viscous_dissipation():
    """A3: in the cavity the lid's work was booked as 'viscous dissipation', which came out negative."""
    sim = solver.build("lid_driven_cavity", {"nx": 20})
    res, ke, d = _run(sim, 0.5)
    assert d["viscous_energy"] > 0  # dissipation
    assert d["wall_energy"] == pytest.approx(d["viscous_energy"] + d["kinetic_energy"] + d["elastic_energy"],
                                             rel=1e-3)


# ------------------------------------------------------------------ A4: body force in the predictor
def _tg_with_body_force(dt, f=(0.6, -0.3)):
    sc, p = load_scene("taylor_green", {"nx": 20, "dt": dt, "shifting": 0.0, "checkpoint_interval": 0})
    setup = sc.build(p)
    setup.body_force = f
    return Simulation(setup, p)


def test_external_work_is_second_order_in_dt():
    """With the body force in the v^1/2 predictor the ledger residual of a forced, non-uniform flow falls as
    dt^2 (it fell as dt before: the external work was first-order)."""
    res = []
    for dt in (4e-3, 2e-3, 1e-3):
        sim = _tg_with_body_force(dt)
        r = 0.0
        for _ in range(int(round(0.2 / dt))):
            sim.step(dt)
            r = max(r, abs(sim.diagnostics()["energy_residual"]))
        res.append(r / abs(sim.external_energy))
    assert res[0] / res[1] > 3.0 and res[1] / res[2] > 3.0, res


def test_poiseuille_ledger_with_body_force():
    sim = solver.build("poiseuille", {"ny": 20, "checkpoint_interval": 0})
    res, ke, d = _run(sim, 0.2)
    assert d["external_energy"] > 0
    assert res < 1e-8 * d["external_energy"]  # 1.5e-3 with the first-order predictor


# ------------------------------------------------------------------ A1: shifting
def _displaced_lattice_sim(nx, kernel):
    """Periodic unit square, fluid at rest, no viscosity: only the shifting increments are exercised."""
    return solver.build("taylor_green", {"nx": nx, "re": 100.0, "viscosity": "none", "kernel": kernel,
                                         "shifting": 1.0})


@pytest.mark.parametrize("kernel", ["wendland_c2", "cubic_spline"])
@pytest.mark.parametrize("wavelength", [4, 5, 8, 10])
def test_shift_step_amplification_matches_the_bound(kernel, wavelength):
    """One step dr = -kappa h^2 grad C multiplies a longitudinal displacement mode of wavenumber k by
    g = 1 - kappa (kh)^2 W^(kh) (kernels.shift_peak): measured on a displaced lattice, and |g| <= 1 at the
    largest kappa the solver allows (kappa_max = 0.9 x 2/peak), > 1 just above the bound 2/peak."""
    nx = 40
    sim = _displaced_lattice_sim(nx, kernel)
    n = sim.n_real
    k = 2.0 * math.pi * nx / wavelength  # wavelength in particle spacings
    amp = 1e-4 * sim.dp
    x0 = sim.x[:n].copy()
    sim.x[:n] = (x0 + amp * np.sin(k * x0)) % 1.0
    sim.u[:n] = 0.0
    sim.v[:n] = 0.0
    sim.rho[:n] = sim.rho_fluid
    sim._rebuild()
    sim._evaluate_full(initial=True)
    kh = k * sim.h
    for kappa, bounded in ((sim.shift_kappa_max, True), (1.05 * 2.0 / shift_peak(kernel), None)):
        sdx = np.zeros(sim.cap)
        z = [np.zeros(sim.cap) for _ in range(4)]
        shift_increments(n, sim.kind, sim.grad, kappa * sim.h ** 2, 1.0, True, sdx, *z)
        xi = (sim.x[:n] - x0 + 0.5) % 1.0 - 0.5  # the displacement before the shift
        g = float(np.dot(xi + sdx[:n], np.sin(k * x0)) / np.dot(xi, np.sin(k * x0)))
        expected = 1.0 - kappa * kh * kh * fourier_2d(kernel, kh)
        assert g == pytest.approx(expected, abs=0.03 + 0.05 * abs(1 - expected))
        if bounded:
            assert abs(g) <= 1.0
    assert sim.shift_kappa_max == pytest.approx(0.9 * 2.0 / shift_peak(kernel))


def test_shift_peak_against_the_review():
    """max (kh)^2 W^(kh): 2.55 (Wendland C2) and 2.21 (cubic spline), i.e. unstable above 0.79 and 0.90."""
    assert shift_peak("wendland_c2") == pytest.approx(2.55, abs=0.01)
    assert shift_peak("cubic_spline") == pytest.approx(2.21, abs=0.01)
    assert fourier_2d("wendland_c2", 0.0) == pytest.approx(1.0, rel=1e-10)


def test_default_taylor_green_conserves_energy_with_shifting():
    """A1: the default TG run (shifting on) gained 2.8 % of KE(0) by t = 1 at nx = 50 with the unstable shift."""
    sim = solver.build("taylor_green", {"nx": 40, "checkpoint_interval": 0})
    res, ke, d = _run(sim, 0.5)
    assert res < 1e-4 * ke
    assert abs(d["shifting_energy"]) < 0.01 * ke
    assert sim.shift_kappa <= sim.shift_kappa_max


def test_shifting_is_off_in_the_thesis_method():
    sc, p = load_scene("taylor_green", {"method": "thesis"})
    assert p["shifting"] == 0.0


# ------------------------------------------------------------------ A2: summation density beside walls
def test_summation_density_keeps_walls_whole():
    """A2: the outer wall layers' truncated sums (layer 4 at 0.69 rho) pulled fluid into the wall; the cavity
    at nx = 20 with summation density stopped on the density guard at t = 0.45."""
    sim = solver.build("lid_driven_cavity", {"nx": 20, "density": "summation", "checkpoint_interval": 0})
    n = sim.n_real
    walls = sim.kind[:n] != 0
    assert np.all(np.abs(sim.rho[:n][walls] / sim.rho_fluid - 1.0) < 0.01)
    res, ke, d = _run(sim, 0.6)
    assert d["max_density_error"] < 0.05
    assert res < 1e-3 * ke


@pytest.mark.parametrize("h_over_dp,layers,ok", [(1.95, 4, True), (2.0, 4, True), (2.3, 4, False),
                                                  (4.0, 7, False), (4.0, 8, True)])
def test_wall_layers_must_cover_the_kernel_support(h_over_dp, layers, ok):
    over = {"nx": 20, "h_over_dp": h_over_dp, "wall_layers": layers}
    if ok:
        solver.build("lid_driven_cavity", over)
    else:
        with pytest.raises(InputError, match="wall_layers"):
            solver.build("lid_driven_cavity", over)


# ------------------------------------------------------------------ B3: anti-clumping under tension
def test_anticlump_coefficient_signs():
    """(2.10.2) as printed attracts two particles under tension; Monaghan (2000)'s form repels them."""
    pa, pb = -0.3, -0.1  # P / rho^2, both negative
    assert rates.anticlump_coefficient(0, pa, pb, 0.01, 0.2) < 0  # adds to the (attractive) pressure term
    assert rates.anticlump_coefficient(1, pa, pb, 0.01, 0.2) == pytest.approx(0.2 * 0.4)
    assert rates.anticlump_coefficient(1, 0.3, 0.1, 0.01, 0.2) == pytest.approx(0.01 * 0.4)
    assert rates.anticlump_coefficient(1, 0.3, -0.1, 0.01, 0.2) == pytest.approx(0.2 * 0.1)


# ------------------------------------------------------------------ A5: smaller defects
def test_q0_is_restricted_to_the_support():
    with pytest.raises(InputError, match="q0"):
        load_scene("taylor_green", {"kernel": "generalised_cubic", "q0": 2.5})
    load_scene("taylor_green", {"kernel": "generalised_cubic", "q0": 2.0})


def test_coincident_particles_give_finite_viscosity():
    for code in (rates.VISC_MONAGHAN_SIGNAL, rates.VISC_MONAGHAN_GINGOLD, rates.VISC_CLEARY):
        pi = rates.artificial_viscosity(code, 0.0, 0.0, 0.0, 1.0, 1.0, 10.0, 10.0, 0.05, 0.1, 0.01, 2.0)
        assert math.isfinite(pi)


def test_periodic_length_check_uses_the_solver_skin():
    """A periodic side must hold twice the ghost margin 2h(1 + skin) = 2 x 2.34 dp at h/dp = 1.95."""
    with pytest.raises(InputError):
        check_resolution(9, "nx", 1.95, 9)
    check_resolution(10, "nx", 1.95, 10)


# ------------------------------------------------------------------ the method presets
def test_method_presets_and_explicit_keys():
    _, p = load_scene("decaying_box", {"method": "thesis"})
    assert (p["wall_order"], p["anticlump"], p["shifting"], p["density"]) == (0, 0.01, 0.0, "continuity")
    assert p["kernel"] == "cubic_spline" and p["signal_velocity"] == "thesis"
    _, p = load_scene("decaying_box", {"method": "thesis", "kernel": "wendland_c2"})
    assert p["anticlump"] == 0.0  # the thesis used anti-clumping only with the cubic spline
    _, p = load_scene("decaying_box", {"method": "thesis", "wall_order": 1, "anticlump": 0.05})
    assert p["wall_order"] == 1 and p["anticlump"] == 0.05  # explicit keys win
    _, p = load_scene("decaying_box", {})
    assert p["method"] == "sphmix" and p["wall_order"] == 1 and p["viscosity_calibration"] == "lattice"


# ------------------------------------------------------------------ B1: viscosity on the lattice
def _shear_response(form, angle, calibration, nx=80):
    """Viscous acceleration of a small shear wave on the t = 0 lattice over nu |k|^2 u, at the wave's
    crests (where u is largest): 1 for an exact viscosity."""
    sc, p = load_scene("taylor_green", {"nx": nx, "viscosity": form, "viscosity_calibration": calibration,
                                        "signal_velocity": "linear", "shifting": 0.0})
    setup = sc.build(p)
    k = 2.0 * math.pi * (np.array([0.0, 1.0]) if angle == 0 else np.array([1.0, 1.0]))
    t = np.array([1.0, 0.0]) if angle == 0 else np.array([1.0, -1.0]) / math.sqrt(2.0)
    phase = k[0] * setup.x + k[1] * setup.y
    amp = 1e-3
    setup.u = amp * t[0] * np.sin(phase)
    setup.v = amp * t[1] * np.sin(phase)
    setup.rho[:] = setup.rho_fluid
    sim = Simulation(setup, p)
    n = sim.n_real
    crest = np.sin(k[0] * sim.x[:n] + k[1] * sim.y[:n]) > 0.999
    a_t = sim.avx[:n] * t[0] + sim.avy[:n] * t[1]
    u_t = sim.u[:n] * t[0] + sim.v[:n] * t[1]
    return float(np.mean(-a_t[crest] / (sim.nu * np.dot(k, k) * u_t[crest])))


@pytest.mark.parametrize("form", ["monaghan_signal", "monaghan_gingold"])
def test_square_lattice_response_of_the_artificial_forms(form):
    """B1: at fixed h/dp the pair sum has a lattice floor, and it is anisotropic: a shear wave along the
    lattice and one at 45 degrees see lattice_ratio(0) and lattice_ratio(45); the lattice calibration divides
    out their orientation average."""
    for angle in (0, 45):
        want = lattice_ratio(form, "wendland_c2", 1.0, 1.95, angle=angle)
        got = _shear_response(form, angle, "continuum")
        assert got == pytest.approx(want, abs=0.01)
        cal = _shear_response(form, angle, "lattice")
        assert cal == pytest.approx(want / lattice_ratio(form, "wendland_c2", 1.0, 1.95), abs=0.01)


def test_lattice_calibration_and_literal_cleary():
    nu, h, c = 1e-2, 0.05, 10.0
    for form in ("monaghan_signal", "monaghan_gingold", "morris"):
        a = viscosity_parameter(form, nu, h, c, "wendland_c2")
        b = viscosity_parameter(form, nu, h, c, "wendland_c2", calibration="lattice", h_over_dp=1.3)
        assert b == pytest.approx(a / lattice_ratio(form, "wendland_c2", 1.0, 1.3), rel=1e-12)
    assert viscosity_parameter("cleary_literal", nu, h, c, "wendland_c2") == pytest.approx(
        19.8 / 16 * viscosity_parameter("cleary", nu, h, c, "wendland_c2"))
    # the continuum limit: a wide kernel on a fine lattice has no floor
    assert lattice_ratio("monaghan_signal", "wendland_c2", 1.0, 4.0) == pytest.approx(1.0, abs=2e-3)
    assert lattice_ratio("morris", "wendland_c2", 1.0, 4.0) == pytest.approx(1.0, abs=2e-3)


def test_every_scene_documents_the_new_keys():
    for sc in SCENES.values():
        _, p = load_scene(sc.name, {})
        for key in ("method", "anticlump_form", "viscosity_calibration", "signal_velocity"):
            assert key in p
