"""Kernels (Section 2.4, 7.2): 2D normalisation, compact support, gradients, special cases."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from solver import kernels
from solver.kernels import kernel_dwdr, kernel_w

from sph_helpers import cubic_dwdr, cubic_w, wendland_dwdr, wendland_w

H = 0.37  # any smoothing length: W scales as 1/h^2
CASES = [("cubic_spline", 1.0), ("wendland_c2", 1.0),
         ("generalised_cubic", 0.5), ("generalised_cubic", 1.0), ("generalised_cubic", 1.5)]
IDS = [f"{k}-q0={q0}" for k, q0 in CASES]


def _breaks(name, q0):
    return sorted({1.0, q0} if name != "wendland_c2" else {1.0})


@pytest.mark.parametrize("name,q0", CASES, ids=IDS)
def test_normalised_in_2d(name, q0):
    pts = [b * H for b in _breaks(name, q0)]
    total, err = quad(lambda r: 2.0 * math.pi * r * float(kernel_w(name, r, H, q0=q0)), 0.0, 2.0 * H,
                      points=pts, epsabs=1e-13, epsrel=1e-12, limit=200)
    assert abs(total - 1.0) < 1e-10


@pytest.mark.parametrize("name,q0", CASES, ids=IDS)
def test_compact_support(name, q0):
    r_out = H * np.array([2.0, 2.0 + 1e-12, 2.0 + 1e-6, 2.3, 3.0, 17.0])
    assert np.all(kernel_w(name, r_out, H, q0=q0) == 0.0)
    assert np.all(kernel_dwdr(name, r_out, H, q0=q0) == 0.0)
    # ... and not smaller: positive just inside q = 2, vanishing continuously (like (2-q)^3 or faster)
    r_in = H * np.array([1.9, 1.99, 1.999])
    w_in = kernel_w(name, r_in, H, q0=q0)
    assert np.all(w_in > 0.0)
    assert w_in[2] < w_in[1] < w_in[0]
    assert w_in[2] * H * H < 1e-7


@pytest.mark.parametrize("name,q0", CASES, ids=IDS)
def test_gradient_matches_finite_difference(name, q0):
    q = np.linspace(0.013, 1.987, 223)
    for b in _breaks(name, q0):
        q = q[np.abs(q - b) > 1e-3]
    r = q * H
    eps = 1e-6 * H
    fd = (kernel_w(name, r + eps, H, q0=q0) - kernel_w(name, r - eps, H, q0=q0)) / (2.0 * eps)
    an = kernel_dwdr(name, r, H, q0=q0)
    scale = np.max(np.abs(an))
    assert scale > 0
    assert np.max(np.abs(fd - an)) < 1e-7 * scale


@pytest.mark.parametrize("name,q0", CASES, ids=IDS)
def test_value_and_gradient_continuous_at_breakpoints(name, q0):
    for b in _breaks(name, q0) + [2.0]:
        lo, hi = (b - 1e-9) * H, (b + 1e-9) * H
        w = kernel_w(name, np.array([lo, hi]), H, q0=q0)
        g = kernel_dwdr(name, np.array([lo, hi]), H, q0=q0)
        assert abs(w[0] - w[1]) < 1e-6 * float(kernel_w(name, 0.0, H, q0=q0))
        assert abs(g[0] - g[1]) < 1e-6 * np.max(np.abs(kernel_dwdr(name, H * np.linspace(0.05, 1.95, 50), H, q0=q0)))


def test_generalised_cubic_with_q0_1_is_the_cubic_spline():
    r = H * np.linspace(0.0, 2.5, 501)
    np.testing.assert_allclose(kernel_w("generalised_cubic", r, H, q0=1.0), kernel_w("cubic_spline", r, H),
                               rtol=1e-14, atol=0)
    rr = r[1:]
    np.testing.assert_allclose(kernel_dwdr("generalised_cubic", rr, H, q0=1.0), kernel_dwdr("cubic_spline", rr, H),
                               rtol=1e-13, atol=1e-13 * np.max(np.abs(kernel_dwdr("cubic_spline", rr, H))))


@pytest.mark.parametrize("name,w_ref,g_ref", [("cubic_spline", cubic_w, cubic_dwdr),
                                              ("wendland_c2", wendland_w, wendland_dwdr)])
def test_matches_thesis_formulas(name, w_ref, g_ref):
    """(2.4.5) and (2.4.6) written out independently."""
    r = H * np.linspace(0.0, 2.4, 241)
    np.testing.assert_allclose(kernel_w(name, r, H), w_ref(r, H), rtol=1e-13, atol=1e-15 / H ** 2)
    np.testing.assert_allclose(kernel_dwdr(name, r, H), g_ref(r, H), rtol=1e-12, atol=1e-13 / H ** 3)


@pytest.mark.parametrize("name", ["cubic_spline", "wendland_c2"])
def test_smooth_kernels_decrease_monotonically(name):
    r = H * np.linspace(0.0, 2.0, 401)
    assert np.all(np.diff(kernel_w(name, r, H)) < 0)
    assert np.all(kernel_dwdr(name, r[1:-1], H) < 0)


def test_kernel_scales_with_h():
    q = np.linspace(0.0, 2.2, 57)
    for name, q0 in CASES:
        a = kernel_w(name, q * 1.0, 1.0, q0=q0)
        b = kernel_w(name, q * 0.2, 0.2, q0=q0)
        np.testing.assert_allclose(b, a / 0.04, rtol=1e-13)


def test_kernel_codes_cover_the_cli_choices():
    from solver.scenes.params import COMMON

    choices = {p.name: p.choices for p in COMMON}["kernel"]
    assert set(choices) == set(kernels.KERNEL_CODES)
