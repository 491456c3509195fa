"""Tait equation of state (2.5.6)-(2.5.7), its inverse, its elastic energy (2.9.6) and the compiled fields."""
import numpy as np
import pytest

from solver.eos import Tait, eos_fields

CASES = [Tait(rho0=1.0, c0=10.0), Tait(rho0=1000.0, c0=1.25e-4), Tait(rho0=0.9, c0=3.0)]


@pytest.mark.parametrize("eos", CASES, ids=["tg", "channel", "background"])
def test_pressure_zero_at_reference_density(eos):
    assert float(eos.pressure(eos.rho0)) == 0.0
    assert float(eos.pressure(1.01 * eos.rho0)) > 0.0
    assert float(eos.pressure(0.99 * eos.rho0)) < 0.0


@pytest.mark.parametrize("eos", CASES, ids=["tg", "channel", "background"])
def test_sound_speed_is_dp_drho(eos):
    """(2.5.7) c0^2 = dP/drho at rho0, and c(rho)^2 = dP/drho everywhere for the returned sound speed."""
    for rho in (eos.rho0, 0.97 * eos.rho0, 1.04 * eos.rho0):
        e = 1e-6 * eos.rho0
        dpdr = (float(eos.pressure(rho + e)) - float(eos.pressure(rho - e))) / (2 * e)
        assert dpdr == pytest.approx(float(eos.sound_speed(rho)) ** 2, rel=1e-7)
    e = 1e-6 * eos.rho0
    dpdr0 = (float(eos.pressure(eos.rho0 + e)) - float(eos.pressure(eos.rho0 - e))) / (2 * e)
    assert dpdr0 == pytest.approx(eos.c0 ** 2, rel=1e-7)
    assert eos.B == pytest.approx(eos.rho0 * eos.c0 ** 2 / 7.0, rel=1e-15)


@pytest.mark.parametrize("eos", CASES, ids=["tg", "channel", "background"])
def test_density_inverts_pressure(eos):
    rho = eos.rho0 * np.linspace(0.8, 1.2, 41)
    np.testing.assert_allclose(eos.density(eos.pressure(rho)), rho, rtol=1e-13)
    p = eos.B * np.linspace(-0.5, 2.0, 26)
    np.testing.assert_allclose(eos.pressure(eos.density(p)), p, rtol=1e-10, atol=1e-13 * eos.B)


@pytest.mark.parametrize("eos", CASES, ids=["tg", "channel", "background"])
def test_elastic_energy_derivative(eos):
    """u(rho) with du/drho = P/rho^2 (2.9.6-2.9.7), zero at the fluid density."""
    rho_fluid = eos.rho0 / 0.9 if eos.rho0 == 0.9 else eos.rho0
    assert float(eos.elastic_energy_per_mass(rho_fluid, rho_fluid)) == 0.0
    for rho in rho_fluid * np.array([0.95, 0.99, 1.0, 1.01, 1.05]):
        e = 1e-6 * rho_fluid
        du = (float(eos.elastic_energy_per_mass(rho + e, rho_fluid))
              - float(eos.elastic_energy_per_mass(rho - e, rho_fluid))) / (2 * e)
        ref = float(eos.pressure(rho)) / rho ** 2
        scale = eos.B / rho_fluid ** 2
        assert abs(du - ref) < 1e-6 * scale
    if eos.rho0 == rho_fluid:  # no background pressure: a minimum at rho0, positive either side
        assert float(eos.elastic_energy_per_mass(1.02 * rho_fluid, rho_fluid)) > 0
        assert float(eos.elastic_energy_per_mass(0.98 * rho_fluid, rho_fluid)) > 0


@pytest.mark.parametrize("eos", CASES, ids=["tg", "channel", "background"])
def test_compiled_eos_fields_agree_with_tait(eos):
    rng = np.random.default_rng(1)
    rho = eos.rho0 * rng.uniform(0.9, 1.1, 257)
    n = rho.size - 7  # only the first n are written
    pr2, cs, p = np.full(rho.size, -1.0), np.full(rho.size, -1.0), np.full(rho.size, -1.0)
    eos_fields(n, rho, eos.rho0, eos.B, eos.c0, pr2, cs, p)
    P = eos.pressure(rho[:n])
    np.testing.assert_allclose(p[:n], P, rtol=1e-12, atol=1e-14 * eos.B)
    np.testing.assert_allclose(pr2[:n], P / rho[:n] ** 2, rtol=1e-12, atol=1e-14 * eos.B / eos.rho0 ** 2)
    np.testing.assert_allclose(cs[:n], eos.sound_speed(rho[:n]), rtol=1e-13)
    assert np.all(p[n:] == -1.0) and np.all(cs[n:] == -1.0)
