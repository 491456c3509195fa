"""Analytic reference solutions: limits, boundary conditions and PDE residuals (independent checks)."""
import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import erfc

from analysis.validation_reference import analytic_couette, analytic_poiseuille, taylor_green_velocity

NU, L, V0, F = 1e-6, 1e-3, 1.25e-5, 1e-4


def test_local_kernel_is_normalised(local_kernel):
    total, _ = quad(lambda r: 2 * math.pi * r * local_kernel(r, 0.3), 0, 0.6, points=[0.3])
    assert total == pytest.approx(1.0, abs=1e-10)


def test_taylor_green_is_a_viscous_decay_solution():
    nu, t, e = 0.01, 0.3, 1e-4
    x, y = np.meshgrid(np.linspace(0.05, 0.95, 7), np.linspace(0.1, 0.9, 6))
    u, v = taylor_green_velocity(x, y, t, nu)
    for comp in (0, 1):
        f = lambda xx, yy, tt: taylor_green_velocity(xx, yy, tt, nu)[comp]
        dt_ = (f(x, y, t + e) - f(x, y, t - e)) / (2 * e)
        lap = (f(x + e, y, t) + f(x - e, y, t) + f(x, y + e, t) + f(x, y - e, t) - 4 * f(x, y, t)) / e ** 2
        assert np.allclose(dt_, nu * lap, atol=1e-5)
    div = ((taylor_green_velocity(x + e, y, t, nu)[0] - taylor_green_velocity(x - e, y, t, nu)[0])
           + (taylor_green_velocity(x, y + e, t, nu)[1] - taylor_green_velocity(x, y - e, t, nu)[1])) / (2 * e)
    assert np.max(np.abs(div)) < 1e-7
    # mean kinetic energy on the unit square = 1/4 e^{-16 pi^2 nu t}
    g = (np.arange(64) + 0.5) / 64
    gx, gy = np.meshgrid(g, g)
    ug, vg = taylor_green_velocity(gx, gy, t, nu)
    assert np.mean(0.5 * (ug ** 2 + vg ** 2)) == pytest.approx(0.25 * math.exp(-16 * math.pi ** 2 * nu * t), rel=1e-12)


def _couette_images(y, t):
    """Independent small-time form: u(s) for the wall at s = L - y = 0 moving, reflected images."""
    s, d = L - y, 2 * math.sqrt(NU * t)
    return V0 * sum(erfc((2 * k * L + s) / d) - erfc((2 * (k + 1) * L - s) / d) for k in range(40))


def test_couette_limits_and_walls():
    y = np.linspace(0, L, 41)
    assert np.allclose(analytic_couette(y, 1e4 * L ** 2 / NU, NU, L, V0), V0 * y / L, rtol=0, atol=1e-14 * V0)
    inside = analytic_couette(y[:-1], 0.0, NU, L, V0)
    assert np.all(inside == 0.0)
    for t in (1e-4, 0.05, 0.3):
        tt = t * L ** 2 / NU
        ends = analytic_couette(np.array([0.0, L]), tt, NU, L, V0)
        assert ends == pytest.approx([0.0, V0], abs=1e-12 * V0)


@pytest.mark.parametrize("tau", [1e-5, 1e-4, 2e-3, 0.02, 0.1, 0.5])
def test_couette_matches_independent_image_solution(tau):
    y = np.linspace(0, L, 101)
    t = tau * L ** 2 / NU
    assert np.allclose(analytic_couette(y, t, NU, L, V0), _couette_images(y, t), rtol=0, atol=1e-11 * V0)


def test_couette_pde_residual():
    y = np.linspace(0.05, 0.95, 19) * L
    t = 0.05 * L ** 2 / NU
    ey, et = 1e-3 * L, 1e-4 * t
    u = lambda yy, tt: analytic_couette(yy, tt, NU, L, V0)
    u_t = (u(y, t + et) - u(y, t - et)) / (2 * et)
    u_yy = (u(y + ey, t) - 2 * u(y, t) + u(y - ey, t)) / ey ** 2
    scale = NU * V0 / L ** 2
    assert np.max(np.abs(u_t - NU * u_yy)) < 1e-4 * scale
    assert np.max(np.abs(u_t)) > 0.1 * scale  # the check is not trivially satisfied


def test_couette_broadcasts_y_and_t():
    y = np.linspace(0, L, 5)
    t = np.array([0.0, 1e-3, 0.2]) * L ** 2 / NU
    grid = analytic_couette(y[None, :], t[:, None], NU, L, V0)
    assert grid.shape == (3, 5)
    for k in range(3):
        assert np.allclose(grid[k], analytic_couette(y, t[k], NU, L, V0))


def test_poiseuille_steady_peak_walls_and_start():
    y = np.linspace(0, L, 201)
    steady = analytic_poiseuille(y, 1e3 * L ** 2 / NU, NU, L, F)
    assert steady.max() == pytest.approx(F * L ** 2 / (8 * NU), rel=1e-12)
    assert y[np.argmax(steady)] == pytest.approx(L / 2)
    assert np.allclose(steady, F * y * (L - y) / (2 * NU), rtol=0, atol=1e-12 * F * L ** 2 / NU)
    start = analytic_poiseuille(y, 0.0, NU, L, F)
    assert np.max(np.abs(start)) < 1e-5 * F * L ** 2 / (8 * NU)  # series truncation only (1/n^3)
    walls = analytic_poiseuille(np.array([0.0, L]), 0.01 * L ** 2 / NU, NU, L, F)
    assert walls == pytest.approx([0.0, 0.0], abs=1e-15)


def test_poiseuille_pde_residual_and_early_uniform_acceleration():
    y = np.linspace(0.05, 0.95, 19) * L
    t = 0.03 * L ** 2 / NU
    ey, et = 1e-3 * L, 1e-4 * t
    u = lambda yy, tt: analytic_poiseuille(yy, tt, NU, L, F)
    u_t = (u(y, t + et) - u(y, t - et)) / (2 * et)
    u_yy = (u(y + ey, t) - 2 * u(y, t) + u(y - ey, t)) / ey ** 2
    assert np.max(np.abs(u_t - (NU * u_yy + F))) < 1e-4 * F
    # far from the walls at early times the fluid accelerates uniformly: u = F t
    t0 = 1e-3 * L ** 2 / NU
    assert analytic_poiseuille(L / 2, t0, NU, L, F) == pytest.approx(F * t0, rel=1e-9)
