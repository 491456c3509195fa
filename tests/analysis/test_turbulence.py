"""Turbulence diagnostics (analysis.turbulence) on fields with known answers (thesis Sections 5.3-5.6)."""
import math

import numpy as np
import pytest

from analysis.turbulence import (angular_momentum, classify_spin_up, enstrophy, kinetic_energy,
                                 mean_squared_wavenumber, moment_of_inertia, normalised_angular_momentum,
                                 power_law_fit, snapshot_integrals, square_moment_of_inertia, time_to_reach,
                                 velocity_gradient, vorticity)


def _random_points(n, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)


def test_gradient_exact_for_any_linear_field_on_disordered_points():
    x, y = _random_points(1500)
    G = np.array([[0.3, -1.7], [2.1, -0.3]])
    u = 0.5 + G[0, 0] * x + G[0, 1] * y
    v = -1.0 + G[1, 0] * x + G[1, 1] * y
    g = velocity_gradient(x, y, u, v, h=0.06)
    assert np.allclose(g, G, atol=1e-10)


def test_rigid_rotation_vorticity_is_twice_the_rotation_rate():
    x, y = _random_points(1000, seed=3)
    omega_rate = 1.3
    w = vorticity(x, y, -omega_rate * y, omega_rate * x, h=0.07)
    assert np.allclose(w, 2 * omega_rate, atol=1e-10)


def test_gradient_singular_cases_are_guarded():
    # collinear neighbours: minimum-norm solution (no y information -> zero y column); isolated point: zero
    x = np.r_[np.linspace(0, 0.4, 5), 5.0]
    y = np.zeros(6)
    g = velocity_gradient(x, y, 2.0 * x, -x, h=0.1)
    assert np.all(np.isfinite(g))
    assert np.allclose(g[:5, 0, 0], 2.0) and np.allclose(g[:5, 1, 0], -1.0) and np.allclose(g[:5, :, 1], 0.0)
    assert np.all(g[5] == 0.0)


def test_periodic_gradient_of_a_taylor_green_cell_converges_at_second_order(square_lattice):
    kap, errors = math.pi, []
    for n in (24, 48):
        x, y, dp = square_lattice(n)
        x = x + 0.2 * dp * np.sin(math.pi * y)  # mild periodic disorder
        u, v = -np.cos(kap * x) * np.sin(kap * y), np.sin(kap * x) * np.cos(kap * y)
        w = vorticity(x, y, u, v, h=1.95 * dp, period=(2.0, 2.0), origin=(-1.0, -1.0))
        exact = 2 * kap * np.cos(kap * x) * np.cos(kap * y)
        errors.append(np.max(np.abs(w - exact)) / (2 * kap))
    # unweighted fit over r < 2h: error ~ (kappa h)^2, 4.2% at n = 48 (h kappa = 0.26)
    assert errors[1] < 0.05 and errors[0] / errors[1] == pytest.approx(4.0, rel=0.1)
    k2 = mean_squared_wavenumber(w, u, v, dp * dp, 1.0, half_width=1.0)
    assert k2 == pytest.approx(2.0, rel=0.1)


def test_rigid_rotation_integrals_and_normalisation(square_lattice):
    n, rho = 50, 1000.0
    x, y, dp = square_lattice(n)
    m = rho * dp * dp
    om = 0.7
    u, v = -om * y, om * x
    kind = np.zeros(x.size, int)
    # wall ring outside the fluid, excluded from the integrals by kind
    xw, yw = np.r_[x, 1.5 + 0 * x[:10]], np.r_[y, y[:10]]
    uw, vw, kw = np.r_[u, 9 + 0 * u[:10]], np.r_[v, 9 + 0 * v[:10]], np.r_[kind, np.ones(10, int)]
    E = kinetic_energy(m, uw, vw, kw)
    L = angular_momentum(xw, yw, uw, vw, m, (0.0, 0.0), kw)
    I_p = moment_of_inertia(xw, yw, m, (0.0, 0.0), kw)
    I_c = square_moment_of_inertia(1.0, rho)
    assert E == pytest.approx(0.5 * om ** 2 * I_p, rel=1e-13) and L == pytest.approx(om * I_p, rel=1e-13)
    assert normalised_angular_momentum(L, E, I_p) == pytest.approx(1.0, abs=1e-13)
    assert normalised_angular_momentum(-L, E, I_p) == pytest.approx(-1.0, abs=1e-13)
    # continuum I = 8 rho / 3; midpoint-rule lattice sum differs by O(dp^2)
    assert I_c == pytest.approx(8 * rho / 3)
    assert normalised_angular_momentum(L, E, I_c) == pytest.approx(1.0, abs=1e-3)
    # the thesis' literal sqrt(4 rho E) scores a rigid rotation sqrt(4/3)
    thesis = normalised_angular_momentum(L, E, convention="thesis", density=rho)
    assert thesis == pytest.approx(math.sqrt(4 / 3), rel=1e-3)
    # series in, series out
    series = normalised_angular_momentum(np.array([L, 0.0]), np.array([E, 0.0]), I_p)
    assert np.allclose(series, [1.0, 0.0])


def test_enstrophy_and_mean_wavenumber_of_a_taylor_green_mode(square_lattice):
    n, a, rho = 40, 3, 2.0
    x, y, dp = square_lattice(n)
    kap = math.pi * a
    u, v = -np.cos(kap * x) * np.sin(kap * y), np.sin(kap * x) * np.cos(kap * y)
    w = 2 * kap * np.cos(kap * x) * np.cos(kap * y)
    m = rho * dp * dp
    # 1/2 int omega^2 dA = 1/2 kappa^2 * area
    assert enstrophy(w, m, rho) == pytest.approx(0.5 * kap ** 2 * 4.0, rel=1e-12)
    assert mean_squared_wavenumber(w, u, v, m, rho) == pytest.approx(2 * kap ** 2, rel=1e-12)
    assert mean_squared_wavenumber(w, u, v, m, rho, half_width=1.0) == pytest.approx(2 * a * a, rel=1e-12)


def test_snapshot_integrals_of_a_rigid_rotation_run(make_ds, make_lattice):
    n, om = 30, 0.5
    x, y, kind = make_lattice(n, n, -1.0, 1.0, -1.0, 1.0, wall_layers_x=3, wall_layers_y=3)
    u, v = -om * y, om * x  # walls carry the same rigid motion, so the fit is exact up to the wall
    dp = 2.0 / n
    ds = make_ds("decaying_turbulence", {}, [x, x], [y, y], [u, 0.5 * u], [v, 0.5 * v], kind, [0.0, 1.0],
                 attrs=dict(dp=dp, h=1.95 * dp, domain_xmin=-1.0, domain_xmax=1.0, domain_ymin=-1.0,
                            domain_ymax=1.0))
    res = snapshot_integrals(ds)
    assert np.allclose(res["L_tilde"], 1.0, atol=1e-12)
    assert np.allclose(res["L_tilde_continuum"], 1.0, atol=2e-3)
    assert np.allclose(res["energy_norm"], [1.0, 0.25])
    # omega = 2 om, <kappa^2> = 4 / <r^2> = 6 on [-1, 1]^2
    assert np.allclose(res["k2"], 6.0 / math.pi ** 2, rtol=2e-3)
    assert res["enstrophy"][0] == pytest.approx(0.5 * (2 * om) ** 2 * 4.0, rel=1e-10)


def test_time_to_reach_interpolates_first_crossing():
    t = np.linspace(0, 100, 1001)
    tau = 8.0
    assert time_to_reach(t, np.exp(-t / tau), 1e-3) == pytest.approx(tau * math.log(1e3), abs=0.05)
    ramp = -0.01 * t  # spin-up in the negative sense: |L~| = 0.6 at t = 60
    assert time_to_reach(t, ramp, 0.6) == pytest.approx(60.0, abs=1e-9)
    assert math.isnan(time_to_reach(t, 0.1 * np.ones_like(t), 0.6))
    assert time_to_reach(t, np.ones_like(t), 0.6, direction="up") == 0.0
    assert math.isnan(time_to_reach(t, np.ones_like(t), 0.6))  # auto: starts above, looks for a fall


def test_spin_up_categories_of_synthetic_series():
    t = np.linspace(0, 150, 1501)
    strong = 0.8 * np.tanh(t / 20.0)                  # 0.6 at t ~ 19
    strong_neg = -strong
    delayed = 0.7 * (t > 80) * np.tanh((t - 80) / 5)  # 0.6 only after t ~ 88
    weak = 0.4 * np.tanh(t / 10.0)
    none = 0.1 * np.sin(t / 3.0)
    assert classify_spin_up(t, strong) == "strong"
    assert classify_spin_up(t, strong_neg) == "strong"
    assert classify_spin_up(t, delayed) == "weak"
    assert classify_spin_up(t, delayed, strong_by=100.0) == "strong"
    assert classify_spin_up(t, weak) == "weak"
    assert classify_spin_up(t, none) == "none"
    assert classify_spin_up(t, weak, none_level=0.5) == "none"


def test_power_law_fit_recovers_both_regimes():
    t = np.geomspace(0.1, 100, 400)
    # t^-0.63 up to t = 15, then continuous t^-0.5 (Clercx / thesis Section 5.6)
    y = np.where(t < 15, 3.0 * t ** -0.63, 3.0 * 15 ** -0.63 * (t / 15) ** -0.5)
    p1, c1 = power_law_fit(t, y, 0.7, 10)
    p2, _ = power_law_fit(t, y, 20, 100)
    assert p1 == pytest.approx(-0.63, abs=1e-10) and c1 == pytest.approx(3.0, rel=1e-10)
    assert p2 == pytest.approx(-0.5, abs=1e-10)
    with pytest.raises(ValueError):
        power_law_fit(t, y, 200, 300)


def test_summaries_carry_the_method_preset_and_the_ensemble_joins_them():
    from analysis.decaying import ensemble_summary, preset_attrs, series_summary

    cfg = {"method": "thesis", "wall_order": 0, "kernel": "cubic_spline", "anticlump": 0.01, "anticlump_n": 4,
           "anticlump_form": "thesis", "viscosity": "monaghan_signal", "nu": 1.0}
    attrs = preset_attrs(cfg)
    assert attrs["cfg_wall_order"] == 0 and attrs["cfg_method"] == "thesis" and "cfg_nu" not in attrs
    t = np.linspace(0, 2, 21)
    runs = [series_summary(t, np.exp(-t), 0 * t, 0 * t, [0.0, 1.0, 2.0], np.ones(3), seed=s, n=20, **attrs)
            for s in (3, 5)]
    ens = ensemble_summary(runs)
    assert ens.attrs["cfg_kernel"] == "cubic_spline" and ens.attrs["seeds"] == "3,5"
    mixed = ensemble_summary([runs[0], series_summary(t, np.exp(-t), 0 * t, 0 * t, [0.0, 1.0, 2.0], np.ones(3),
                                                       seed=7, n=20, **preset_attrs({**cfg, "wall_order": 1}))])
    assert mixed.attrs["cfg_wall_order"] == "0 / 1"
