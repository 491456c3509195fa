"""Periodic points of the stroboscopic map (analysis.stroboscopic) on flows whose periodic orbits are known."""
import math

import numpy as np
import pytest

from analysis.stroboscopic import classify, fixed_points, map_jacobians, period_map, seed_minima


def cellular(points, t):
    """psi = sin x sin y: u = sin x cos y, v = -cos x sin y (a saddle at the origin, a centre at (pi/2, pi/2))."""
    x, y = points[:, 0], points[:, 1]
    return np.column_stack([np.sin(x) * np.cos(y), -np.cos(x) * np.sin(y)])


def test_cellular_flow_saddle_and_centre():
    """Steady flow: the period map's fixed points are the stagnation points; at the saddle DP = exp(T Df) =
    diag(e^T, e^-T), at the centre a rotation by T (|tr| = 2 |cos T| < 2)."""
    T = 1.3
    P = period_map(cellular, T, 0.01)
    found = fixed_points(P, [[0.15, -0.1], [1.4, 1.7]], eps=1e-4, tol=1e-10)
    order = np.argsort(found["x"][:, 0])
    x, kind, lam = found["x"][order], found["kind"][order], found["lam"][order]
    np.testing.assert_allclose(x[0], [0.0, 0.0], atol=1e-8)
    np.testing.assert_allclose(x[1], [math.pi / 2, math.pi / 2], atol=1e-8)
    assert list(kind) == ["hyperbolic", "elliptic"]
    assert lam[0] == pytest.approx(math.exp(T), rel=1e-6)
    J = found["J"][order][1]
    assert J[0, 0] + J[1, 1] == pytest.approx(2 * math.cos(T), abs=1e-6)
    assert np.linalg.det(J) == pytest.approx(1.0, abs=1e-6)  # area-preserving


def test_forced_saddle_periodic_orbit():
    """x' = x - a sin(w t), y' = -y: the periodic orbit starts at x = a w / (1 + w^2), y = 0 at t = 0, hyperbolic
    with eigenvalues e^T and e^-T (T = 2 pi / w)."""
    a, w = 0.7, 2.0
    T = 2 * math.pi / w

    def velocity(p, t):
        return np.column_stack([p[:, 0] - a * math.sin(w * t), -p[:, 1]])
    P = period_map(velocity, T, 0.002)
    found = fixed_points(P, [[0.0, 0.3]], eps=1e-4, tol=1e-11)
    np.testing.assert_allclose(found["x"][0], [a * w / (1 + w * w), 0.0], atol=1e-8)
    assert found["kind"][0] == "hyperbolic" and found["lam"][0] == pytest.approx(math.exp(T), rel=1e-5)


def test_seeds_start_near_the_fixed_points():
    P = period_map(cellular, 1.0, 0.02)
    g = np.linspace(-0.6, 2.2, 15)
    X, Y = np.meshgrid(g, g)
    seeds = seed_minima(P, np.column_stack([X.ravel(), Y.ravel()]), keep=4)
    d0 = np.min(np.linalg.norm(seeds - [0.0, 0.0], axis=1))
    d1 = np.min(np.linalg.norm(seeds - [math.pi / 2, math.pi / 2], axis=1))
    assert d0 < 0.2 and d1 < 0.2  # one grid spacing


def test_jacobian_and_classification_of_linear_maps():
    A = np.array([[2.0, 1.0], [1.0, 1.0]])  # the cat map: hyperbolic, lambda = (3 + sqrt 5) / 2
    P = lambda p: p @ A.T  # noqa: E731
    px, J = map_jacobians(P, np.array([[0.3, 0.2]]), 1e-3)
    np.testing.assert_allclose(J[0], A, atol=1e-10)
    kind, lam = classify(np.array([A, [[0.0, -1.0], [1.0, 0.0]]]))
    assert list(kind) == ["hyperbolic", "elliptic"]
    assert lam[0] == pytest.approx((3 + math.sqrt(5)) / 2) and lam[1] == pytest.approx(1.0)
