"""Ridge extraction (analysis.ridges): exact ridges of synthetic fields, the separatrix x = 1 of the steady
double gyre from particle FTLE, the stable/unstable manifold crossings of the periodic double gyre, and segment
crossings with known answers."""
import math

import numpy as np
import pytest

from analysis.ftle import advect, double_gyre, ftle_from_particles, grid_ftle
from analysis.ridges import particles_to_grid, polyline_intersections, polyline_length, ridge_lines


def grid(n=101):
    xg = np.linspace(0, 1, n)
    X, Y = np.meshgrid(xg, xg)
    return xg, xg.copy(), X, Y


def test_straight_gaussian_ridge_is_found_on_its_line():
    xg, yg, X, Y = grid()
    f = np.exp(-((Y - 0.3 * X - 0.2) ** 2) / 0.05 ** 2)
    lines = ridge_lines(xg, yg, f, min_length=0.1)
    assert len(lines) == 1
    p = lines[0]
    assert np.abs(p[:, 1] - 0.3 * p[:, 0] - 0.2).max() < 0.01 * (xg[1] - xg[0])
    assert polyline_length(p) > 0.9 * math.hypot(0.98, 0.3 * 0.98)  # the whole interior span


def test_two_crossing_ridges_intersect_at_their_crossing_point():
    xg, yg, X, Y = grid(161)
    fa = np.exp(-((Y - 0.3 * X - 0.2) ** 2) / 0.05 ** 2)
    fb = np.exp(-((Y + 0.5 * X - 0.8) ** 2) / 0.05 ** 2)
    la, lb = ridge_lines(xg, yg, fa, min_length=0.1), ridge_lines(xg, yg, fb, min_length=0.1)
    p = polyline_intersections(la, lb)
    x = 0.6 / 0.8  # 0.3 x + 0.2 = 0.8 - 0.5 x
    assert p.shape == (1, 2)
    np.testing.assert_allclose(p[0], [x, 0.3 * x + 0.2], atol=0.01 * (xg[1] - xg[0]))
    # the field of both: its ridges are the two lines away from the crossing
    both = ridge_lines(xg, yg, np.maximum(fa, fb), min_height=0.5, min_length=0.1)
    pts = np.concatenate(both)
    far = np.hypot(pts[:, 0] - x, pts[:, 1] - 0.3 * x - 0.2) > 0.1
    d = np.minimum(np.abs(pts[:, 1] - 0.3 * pts[:, 0] - 0.2), np.abs(pts[:, 1] + 0.5 * pts[:, 0] - 0.8))
    assert d[far].max() < 0.01 * (xg[1] - xg[0])


def test_thresholds_remove_weak_and_flat_ridges():
    xg, yg, X, Y = grid()
    f = np.exp(-((Y - 0.5) ** 2) / 0.05 ** 2) + 0.3 * np.exp(-((X - 0.5) ** 2) / 0.05 ** 2)
    high = ridge_lines(xg, yg, f, min_height=0.5, min_length=0.1)
    assert any(np.abs(ln[:, 1] - 0.5).max() < 1e-9 and polyline_length(ln) > 0.9 for ln in high)
    hp = np.concatenate(high)
    assert not np.any((np.abs(hp[:, 0] - 0.5) < 1e-9) & (np.abs(hp[:, 1] - 0.5) > 0.1))  # no weak ridge
    low = ridge_lines(xg, yg, f, min_height=0.2, min_length=0.1)
    assert any(np.abs(ln[:, 0] - 0.5).max() < 1e-9 for ln in low)  # the weak ridge x = 0.5 appears
    # curvature: a broad hump fails a curvature threshold that a narrow ridge passes (|f''| = 2/w^2 at the top)
    broad = np.exp(-((Y - 0.5) ** 2) / 0.3 ** 2)
    assert ridge_lines(xg, yg, broad, min_height=0.5, min_curvature=0.5 * 2 / 0.3 ** 2, min_length=0.1)
    assert not ridge_lines(xg, yg, broad, min_height=0.5, min_curvature=2 * 2 / 0.3 ** 2, min_length=0.1)


def test_polyline_intersections_of_straight_segments():
    a = [np.array([[0.0, 0.0], [2.0, 2.0]]), np.array([[0.0, 1.0], [1.0, 1.0], [2.0, 1.0]])]
    b = [np.array([[0.0, 2.0], [2.0, 0.0]]), np.array([[1.5, -1.0], [1.5, 3.0]])]
    p = polyline_intersections(a, b)
    # (1, 1) lies on both lines of a and on b[0]: reported once; b[1] (x = 1.5) crosses a[0] and a[1]
    np.testing.assert_allclose(p, [[1.0, 1.0], [1.5, 1.0], [1.5, 1.5]], atol=1e-12)
    assert polyline_intersections(a, [np.array([[5.0, 5.0], [6.0, 7.0]])]).shape == (0, 2)
    # parallel segments do not cross; many random segments agree with a brute-force count
    assert len(polyline_intersections([np.array([[0, 0], [1, 0.0]])], [np.array([[0, 1], [1, 1.0]])])) == 0
    rng = np.random.default_rng(0)
    sa, sb = rng.uniform(0, 1, (200, 2, 2)), rng.uniform(0, 1, (150, 2, 2))
    got = polyline_intersections(list(sa), list(sb), chunk=1000)

    def side(p, q, r):
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    A, B = sa[:, None], sb[None, :]
    crosses = ((side(A[..., 0, :], A[..., 1, :], B[..., 0, :]) != side(A[..., 0, :], A[..., 1, :], B[..., 1, :]))
               & (side(B[..., 0, :], B[..., 1, :], A[..., 0, :]) != side(B[..., 0, :], B[..., 1, :], A[..., 1, :])))
    assert len(got) == crosses.sum() > 100


def test_particles_to_grid_is_exact_for_linear_fields_and_respects_nan():
    rng = np.random.default_rng(1)
    x, y = rng.uniform(0, 1, 2000), rng.uniform(0, 1, 2000)
    xg = yg = np.linspace(0.1, 0.9, 41)
    X, Y = np.meshgrid(xg, yg)
    G = particles_to_grid(x, y, 2 * x - 3 * y + 1, xg, yg)
    np.testing.assert_allclose(G, 2 * X - 3 * Y + 1, atol=1e-12)
    mask = np.hypot(X - 0.5, Y - 0.5) < 0.3
    Gs = particles_to_grid(x, y, 2 * x - 3 * y + 1, xg, yg, mask=mask, smooth=0.05)
    assert np.all(np.isnan(Gs[~mask])) and np.all(np.isfinite(Gs[mask]))
    # NaN-respecting smoothing leaves a linear field unchanged where the kernel is not cut by the mask
    inner = np.hypot(X - 0.5, Y - 0.5) < 0.3 - 4 * 0.05
    np.testing.assert_allclose(Gs[inner], (2 * X - 3 * Y + 1)[inner], atol=1e-4)  # 4-sigma truncation
    assert np.all(np.isnan(particles_to_grid(x, y, x, [-1.0, 2.0], [0.5, 0.6])))  # outside the hull


def test_steady_double_gyre_separatrix_from_particle_ftle():
    """eps = 0: x = 1 is the stable manifold of the hyperbolic point (1, 0), a forward-FTLE ridge."""
    rng = np.random.default_rng(3)
    n = 120
    dp = 1.0 / n
    X, Y = np.meshgrid((np.arange(2 * n) + 0.5) * dp, (np.arange(n) + 0.5) * dp)
    x0 = X.ravel() + rng.uniform(-0.3, 0.3, X.size) * dp
    y0 = Y.ravel() + rng.uniform(-0.3, 0.3, X.size) * dp
    x1, y1 = advect(double_gyre(eps=0.0), x0, y0, 0.0, 15.0, 150)
    sigma = ftle_from_particles(x0, y0, x1, y1, 15.0, 2.6 * dp)
    xg, yg = np.linspace(0.01, 1.99, 199), np.linspace(0.01, 0.99, 99)
    G = particles_to_grid(x0, y0, sigma, xg, yg, smooth=dp)
    h = xg[1] - xg[0]
    pts = np.concatenate(ridge_lines(xg, yg, G, min_length=0.1))
    # within 3 grid spacings of x = 1 (finite-T secondary ridges at |x - 1| ~ 0.035 are not part of it)
    band = (pts[:, 1] > 0.1) & (pts[:, 1] < 0.9) & (np.abs(pts[:, 0] - 1) < 3 * h)
    ys = np.sort(pts[band, 1])
    assert ys[0] < 0.15 and ys[-1] > 0.85 and np.diff(ys).max() < 0.1  # the whole of 0.1 < y < 0.9


@pytest.fixture(scope="module")
def gyre_manifolds():
    flow = double_gyre(A=0.1, eps=0.1, omega=2 * math.pi / 10)
    xg = (np.arange(400) + 0.5) * 0.005  # symmetric under x -> 2 - x, y -> 1 - y
    yg = (np.arange(200) + 0.5) * 0.005
    fwd = grid_ftle(flow, xg, yg, 0.0, 15.0, 150)
    bwd = grid_ftle(flow, xg, yg, 0.0, -15.0, 150)
    return xg, yg, fwd, bwd


def test_periodic_double_gyre_stable_and_unstable_manifolds_cross_near_x_1(gyre_manifolds):
    """The double gyre maps to itself under (x, y, t) -> (2 - x, 1 - y, -t), so at t0 = 0 the backward FTLE is
    the forward one reflected through (1, 0.5), and the crossings of stable (forward) with unstable (backward)
    ridges form a set symmetric under that reflection. With eps = 0.1 the manifolds of the hyperbolic points
    near (1, 0) and (1, 1) no longer coincide with x = 1: they cross transversally (lobes)."""
    xg, yg, fwd, bwd = gyre_manifolds
    np.testing.assert_allclose(fwd, bwd[::-1, ::-1], atol=1e-9)
    stable = ridge_lines(xg, yg, fwd, height_quantile=0.8, min_length=0.1)
    unstable = ridge_lines(xg, yg, bwd, height_quantile=0.8, min_length=0.1)
    assert stable and unstable
    p = polyline_intersections(stable, unstable)
    near = p[np.abs(p[:, 0] - 1) < 0.25]
    assert len(near) >= 6
    # both sides of x = 1 (the manifolds wind across the separatrix), near both hyperbolic points
    assert np.any(near[:, 0] < 1) and np.any(near[:, 0] > 1)
    assert np.any(near[:, 1] < 0.2) and np.any(near[:, 1] > 0.8)
    # symmetry of the crossing set: each reflected point is one of the crossings
    refl = np.c_[2 - p[:, 0], 1 - p[:, 1]]
    d = np.hypot(refl[:, None, 0] - p[None, :, 0], refl[:, None, 1] - p[None, :, 1]).min(axis=1)
    assert np.mean(d < xg[1] - xg[0]) > 0.8  # marching squares' corner choice is not reflection-symmetric
    # the ridges are distinct curves, not one curve found twice (as for eps = 0 and the counter-rotating mixer)
    sp, up = np.concatenate(stable), np.concatenate(unstable)
    dist = np.hypot(sp[:, None, 0] - up[None, ::5, 0], sp[:, None, 1] - up[None, ::5, 1]).min(axis=1)
    assert np.median(dist) > 5 * (xg[1] - xg[0])


def test_gaussian_to_grid_keeps_constants_and_symmetric_linear_fields():
    from analysis.ridges import gaussian_to_grid

    d = 0.1
    g = np.arange(-2.0, 2.0 + 1e-9, d)
    X, Y = np.meshgrid(g, g)
    x, y = X.ravel(), Y.ravel()
    xg = yg = np.arange(-1.0, 1.0 + 1e-9, 0.05)  # nodes on and between particles: symmetric neighbourhoods
    const = gaussian_to_grid(x, y, np.full(x.size, 3.5), xg, yg, 0.12)
    assert np.allclose(const, 3.5, rtol=0, atol=1e-12)
    lin = gaussian_to_grid(x, y, 2.0 * x - 0.5 * y + 1.0, xg, yg, 0.12)
    GX, GY = np.meshgrid(xg, yg)
    assert np.max(np.abs(lin - (2.0 * GX - 0.5 * GY + 1.0))) < 1e-9
    # far from every particle and outside the mask: NaN
    far = gaussian_to_grid(x, y, x, np.array([10.0]), np.array([0.0]), 0.12)
    assert np.isnan(far).all()
    mask = np.ones((xg.size, xg.size), bool)
    mask[:, :5] = False
    assert np.isnan(gaussian_to_grid(x, y, x, xg, yg, 0.12, mask=mask)[:, :5]).all()
