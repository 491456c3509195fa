"""FTLE from particle data (analysis.ftle): exact answers for linear flows, where the least-squares map is the
flow map itself, and the double gyre against the grid FTLE of tracers advected by RK4 with central
differences (Shadden et al. 2005), which shares nothing with the least-squares fit."""
import math

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator

from analysis.ftle import advect, double_gyre, ftle_from_particles, grid_ftle


def jittered(nx, ny, lx=1.0, ly=1.0, jitter=0.3, seed=0):
    """Cell-centred lattice on [0, lx] x [0, ly] with each point moved by up to ``jitter`` spacings."""
    rng = np.random.default_rng(seed)
    dx, dy = lx / nx, ly / ny
    X, Y = np.meshgrid((np.arange(nx) + 0.5) * dx, (np.arange(ny) + 0.5) * dy)
    x = X.ravel() + rng.uniform(-jitter, jitter, X.size) * dx
    y = Y.ravel() + rng.uniform(-jitter, jitter, X.size) * dy
    return x, y, dx


@pytest.mark.parametrize("T", [2.0, -2.0])
def test_linear_strain_gives_the_strain_rate(T):
    s = 0.7
    x0, y0, dp = jittered(30, 30)
    # exact flow map of u = (s x, -s y): x(t0+T) = x e^{sT}, y(t0+T) = y e^{-sT}
    x1, y1 = x0 * math.exp(s * T), y0 * math.exp(-s * T)
    sigma, count = ftle_from_particles(x0, y0, x1, y1, T, 2.6 * dp, return_counts=True)
    assert np.all(count >= 5)  # even a corner particle sees a quarter disc (pi 2.6^2 / 4 = 5.3 neighbours)
    np.testing.assert_allclose(sigma, s, rtol=0, atol=1e-10)


def test_rigid_rotation_gives_zero():
    x0, y0, dp = jittered(25, 25, seed=1)
    th = 1.1
    c, s = math.cos(th), math.sin(th)
    x1, y1 = c * x0 - s * y0 + 3.0, s * x0 + c * y0 - 2.0  # rotation and translation
    sigma, count = ftle_from_particles(x0, y0, x1, y1, 5.0, 2.6 * dp, return_counts=True)
    assert np.all(count >= 4)
    np.testing.assert_allclose(sigma, 0.0, atol=1e-10)


@pytest.mark.parametrize("T", [3.0, -3.0])
def test_simple_shear_matches_the_analytic_singular_value(T):
    g = 0.4
    x0, y0, dp = jittered(30, 30, seed=2)
    x1, y1 = x0 + g * y0 * T, y0  # u = (g y, 0)
    sigma = ftle_from_particles(x0, y0, x1, y1, T, 2.6 * dp)
    smax = np.linalg.svd(np.array([[1.0, g * T], [0.0, 1.0]]), compute_uv=False)[0]
    np.testing.assert_allclose(sigma, math.log(smax) / abs(T), atol=1e-10)


def test_too_few_neighbours_or_collinear_neighbours_give_nan():
    x0, y0, dp = jittered(10, 10, seed=3)
    x0 = np.append(x0, 50.0)  # an isolated particle
    y0 = np.append(y0, 50.0)
    line = np.arange(6) * 0.1 * dp  # six particles on a line, far from the others
    x0 = np.concatenate([x0, 100.0 + line])
    y0 = np.concatenate([y0, np.full(6, 100.0)])
    sigma, count = ftle_from_particles(x0, y0, 2 * x0, 0.5 * y0, 1.0, 2.6 * dp, return_counts=True)
    assert count[100] == 0 and np.isnan(sigma[100])
    assert np.all(count[101:] == 5) and np.all(np.isnan(sigma[101:]))
    assert np.all(np.isfinite(sigma[:100]))
    with pytest.raises(ValueError):
        ftle_from_particles(x0, y0, x0, y0, 0.0, dp)


@pytest.fixture(scope="module")
def gyre_particles():
    x0, y0, dp = jittered(200, 100, lx=2.0, ly=1.0, seed=4)  # 20,000 particles, dp = 0.01
    return x0, y0, dp


@pytest.mark.parametrize("t0, T", [(0.0, 15.0), (15.0, -15.0)])
def test_double_gyre_particle_ftle_matches_the_grid_reference(gyre_particles, t0, T):
    """Forward FTLE from t0 = 0 and backward from t0 = 15 (A = 0.1, eps = 0.1, omega = 2 pi/10).

    The particle fit spans 2.6 spacings (0.026) and the grid differences 0.005, so near the ridges, where
    |dX| = e^{sigma T} |dx| grows a hundredfold, the fit averages a nonlinear map and the two differ. Away from
    them both estimate the same gradient. Measured: correlation 0.945, median |d sigma| 0.0032. Asserted:
    correlation > 0.9 and a median stretch-factor ratio exp(|d sigma| |T|) below 1.2."""
    x0, y0, dp = gyre_particles
    flow = double_gyre(A=0.1, eps=0.1, omega=2 * math.pi / 10)
    x1, y1 = advect(flow, x0, y0, t0, T, 150)
    sigma = ftle_from_particles(x0, y0, x1, y1, T, 2.6 * dp)
    xg, yg = np.linspace(0, 2, 401), np.linspace(0, 1, 201)
    ref = RegularGridInterpolator((yg, xg), grid_ftle(flow, xg, yg, t0, T, 150))((y0, x0))
    assert np.all(np.isfinite(sigma))
    assert np.corrcoef(sigma, ref)[0, 1] > 0.9
    assert np.median(np.abs(sigma - ref)) * abs(T) < math.log(1.2)
    # the stretching is real: the FTLE field spans from near 0 to ridges of several times its median
    assert np.percentile(ref, 99) > 2 * np.median(ref)


def test_advect_is_reversible_and_matches_a_steady_rotation():
    omega = 0.3
    flow = lambda t, x, y: (-omega * y, omega * x)  # noqa: E731
    x, y = np.array([1.0, 0.0, 0.5]), np.array([0.0, 2.0, -0.5])
    x1, y1 = advect(flow, x, y, 0.0, 10.0, 200)
    np.testing.assert_allclose(x1, np.cos(3.0) * x - np.sin(3.0) * y, atol=1e-8)
    np.testing.assert_allclose(y1, np.sin(3.0) * x + np.cos(3.0) * y, atol=1e-8)
    g = double_gyre()
    xb, yb = advect(g, *advect(g, x + 1, y + 1, 2.0, 7.0, 200), 9.0, -7.0, 200)
    np.testing.assert_allclose(np.c_[xb, yb], np.c_[x + 1, y + 1], atol=1e-7)


def test_double_gyre_is_incompressible_and_has_impermeable_walls():
    g = double_gyre(A=0.1, eps=0.25)
    x, y = np.meshgrid(np.linspace(0, 2, 41), np.linspace(0, 1, 21))
    h = 1e-6
    for t in (0.0, 2.5, 7.0):
        div = ((g(t, x + h, y)[0] - g(t, x - h, y)[0]) + (g(t, x, y + h)[1] - g(t, x, y - h)[1])) / (2 * h)
        np.testing.assert_allclose(div, 0.0, atol=1e-7)
        u, v = g(t, x, y)
        np.testing.assert_allclose(v[[0, -1], :], 0.0, atol=1e-15)
        np.testing.assert_allclose(u[:, [0, -1]], 0.0, atol=1e-15)
