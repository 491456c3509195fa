"""Kernels (Section 2.4, 7.2, and 7.3's higher orders): 2D normalisation, compact support at each kernel's own
support, gradients, h-derivatives, special cases."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

import solver
from solver import kernels
from solver.kernels import kernel_dwdr, kernel_w

from sph_helpers import KERNELS_NP, cubic_dwdr, cubic_w, wendland_dwdr, wendland_w

H = 0.37  # any smoothing length: W scales as 1/h^2
NEW = ["wendland_c4", "wendland_c6", "quintic_spline"]  # beyond the thesis (Sec. 7.3)
CASES = [("cubic_spline", 1.0), ("wendland_c2", 1.0),
         ("generalised_cubic", 0.5), ("generalised_cubic", 1.0), ("generalised_cubic", 1.5)] + [(k, 1.0) for k in NEW]
IDS = [f"{k}-q0={q0}" for k, q0 in CASES]


def _breaks(name, q0):
    """Where the piecewise form changes (1 and q0 for the cubics, 1 and 2 for the quintic, none for Wendland)."""
    if name in ("cubic_spline", "generalised_cubic"):
        return sorted({1.0, q0})
    return {"quintic_spline": [1.0, 2.0]}.get(name, [])


def _support(name):
    return kernels.KERNEL_SUPPORT[name]


@pytest.mark.parametrize("name,q0", CASES, ids=IDS)
def test_normalised_in_2d(name, q0):
    pts = [b * H for b in _breaks(name, q0)] or None
    total, err = quad(lambda r: 2.0 * math.pi * r * float(kernel_w(name, r, H, q0=q0)), 0.0, _support(name) * H,
                      points=pts, epsabs=1e-13, epsrel=1e-12, limit=200)
    assert abs(total - 1.0) < 1e-10


def test_supports():
    """The compiled kernel_support and the mapping by name agree; 3h for the quintic spline, 2h for the rest."""
    assert set(kernels.KERNEL_SUPPORT) == set(kernels.KERNEL_CODES)
    for name, code in kernels.KERNEL_CODES.items():
        assert kernels.kernel_support(code) == kernels.KERNEL_SUPPORT[name]
        assert kernels.KERNEL_SUPPORT[name] == (3.0 if name == "quintic_spline" else 2.0)
    expected = {"cubic_spline": [1.0], "generalised_cubic": [0.5], "quintic_spline": [1.0, 2.0]}
    for name in kernels.KERNEL_CODES:
        assert kernels.kernel_breaks(name, 0.5) == expected.get(name, [])


@pytest.mark.parametrize("name,q0", CASES, ids=IDS)
def test_compact_support(name, q0):
    s = _support(name)
    code = kernels.KERNEL_CODES[name]
    assert kernels.kernel_value(code, s, q0) == 0.0 and kernels.kernel_gradient_factor(code, s, q0) == 0.0
    r_out = H * np.array([s + 1e-12, s + 1e-6, s + 0.3, s + 1.0, 17.0])  # (s H / H may round below s)
    assert np.all(kernel_w(name, r_out, H, q0=q0) == 0.0)
    assert np.all(kernel_dwdr(name, r_out, H, q0=q0) == 0.0)
    # ... and not smaller: positive just inside q = support, vanishing continuously (like (2-q)^3 or faster)
    r_in = H * (s - np.array([0.1, 0.01, 0.001]))
    w_in = kernel_w(name, r_in, H, q0=q0)
    assert np.all(w_in > 0.0)
    assert w_in[2] < w_in[1] < w_in[0]
    assert w_in[2] * H * H < 1e-7


@pytest.mark.parametrize("name,q0", CASES, ids=IDS)
def test_gradient_matches_finite_difference(name, q0):
    q = np.linspace(0.013, _support(name) - 0.013, 223)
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
    s = _support(name)
    for b in _breaks(name, q0) + [s]:
        lo, hi = (b - 1e-9) * H, (b + 1e-9) * H
        w = kernel_w(name, np.array([lo, hi]), H, q0=q0)
        g = kernel_dwdr(name, np.array([lo, hi]), H, q0=q0)
        assert abs(w[0] - w[1]) < 1e-6 * float(kernel_w(name, 0.0, H, q0=q0))
        assert abs(g[0] - g[1]) < 1e-6 * np.max(np.abs(kernel_dwdr(name, H * np.linspace(0.05, s - 0.05, 50), H,
                                                                   q0=q0)))


@pytest.mark.parametrize("name,q0", CASES, ids=IDS)
def test_h_derivative_matches_finite_difference_in_h(name, q0):
    """kernel_h_derivative = h^3 dW/dh at fixed r (the Omega factor of 6.3.10), against central differences."""
    code = kernels.KERNEL_CODES[name]
    q = np.linspace(0.0, _support(name) + 0.2, 181)
    for b in _breaks(name, q0) + [_support(name)]:
        q = q[np.abs(q - b) > 1e-3]
    r = q * H
    eps = 1e-6 * H
    fd = (kernel_w(name, r, H + eps, q0=q0) - kernel_w(name, r, H - eps, q0=q0)) / (2.0 * eps)
    an = np.array([kernels.kernel_h_derivative(code, float(qq), float(q0)) for qq in q]) / H ** 3
    scale = np.max(np.abs(an))
    assert scale > 0
    assert np.max(np.abs(fd - an)) < 1e-7 * scale
    assert np.all(an[q >= _support(name)] == 0.0)


@pytest.mark.parametrize("name", NEW)
def test_higher_order_kernels_match_their_formulas(name):
    """Wendland C4, C6 and the quintic spline against numpy versions written out from their formulas (module
    doc of solver.kernels), and smooth at the origin: dW/dq(0) = 0 with F = (1/r) dW/dr finite."""
    w_ref, g_ref = KERNELS_NP[name]
    r = H * np.linspace(0.0, _support(name) + 0.4, 281)
    np.testing.assert_allclose(kernel_w(name, r, H), w_ref(r, H), rtol=1e-12, atol=1e-15 / H ** 2)
    np.testing.assert_allclose(kernel_dwdr(name, r, H), g_ref(r, H), rtol=1e-10, atol=1e-12 / H ** 3)
    code = kernels.KERNEL_CODES[name]
    f0 = kernels.kernel_gradient_factor(code, 0.0, 1.0)
    assert math.isfinite(f0) and f0 < 0
    assert kernels.kernel_gradient_factor(code, 1e-8, 1.0) == pytest.approx(f0, rel=1e-6)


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


@pytest.mark.parametrize("name", ["cubic_spline", "wendland_c2"] + NEW)
def test_smooth_kernels_decrease_monotonically(name):
    r = H * np.linspace(0.0, _support(name), 401)
    assert np.all(np.diff(kernel_w(name, r, H)) < 0)
    assert np.all(kernel_dwdr(name, r[1:-1], H) < 0)


def test_kernel_scales_with_h():
    q = np.linspace(0.0, 3.2, 81)
    for name, q0 in CASES:
        a = kernel_w(name, q * 1.0, 1.0, q0=q0)
        b = kernel_w(name, q * 0.2, 0.2, q0=q0)
        np.testing.assert_allclose(b, a / 0.04, rtol=1e-13)


def test_kernel_codes_cover_the_cli_choices():
    from solver.scenes.params import COMMON

    choices = {p.name: p.choices for p in COMMON}["kernel"]
    assert set(choices) == set(kernels.KERNEL_CODES)


def test_the_kernels_beyond_the_thesis_default_to_wendland_c2s_width():
    """Unset h/dp: C4, C6 and the quintic take the h/dp at which their second moment int r^2 W equals Wendland C2's at
    the scene's 1.95 (the thesis' kernels keep 1.95; an explicit value wins). The moments against the closed forms
    for h = 1: C2 int_0^2 2 pi r^3 W = 5/9, the cubic spline 31/49 (these two from the kernels' polynomials)."""
    from solver.kernels import second_moment
    assert second_moment("wendland_c2") == pytest.approx(5.0 / 9.0, rel=1e-6)
    assert second_moment("cubic_spline") == pytest.approx(31.0 / 49.0, rel=1e-6)
    for kernel in ("wendland_c4", "wendland_c6", "quintic_spline"):
        h = solver.build("taylor_green", {"nx": 40, "kernel": kernel}).params["h_over_dp"]
        width = h * h * second_moment(kernel)
        assert width == pytest.approx(1.95 ** 2 * second_moment("wendland_c2"), rel=0.01)  # 2 decimals
    for kernel in ("cubic_spline", "wendland_c2", "generalised_cubic"):
        assert solver.build("taylor_green", {"nx": 40, "kernel": kernel}).params["h_over_dp"] == 1.95
    assert solver.build("taylor_green", {"nx": 40, "kernel": "wendland_c6", "h_over_dp": 1.95}).params[
        "h_over_dp"] == 1.95


@pytest.mark.parametrize("q0", [0.5, 1.0, 1.5])
def test_the_printed_beta_of_7_2_2_integrates_to_its_ratio_to_the_normalising_one(q0):
    """generalised_cubic_beta: printed is (7.2.2) with the thesis' beta = 10/(pi (32 + 4 q0^3)): the same shape, so
    its 2D integral is (32 - 4 q0^2)/(32 + 4 q0^3) (0.51 at q0 = 1.5), value and gradient scaled alike."""
    printed = kernels.generalised_cubic_code("printed")
    exact = kernels.generalised_cubic_code("exact")
    assert exact == kernels.KERNEL_CODES["generalised_cubic"] and printed != exact
    total, _ = quad(lambda q: 2.0 * math.pi * q * kernels.kernel_value(printed, q, q0), 0.0, 2.0, points=[q0],
                    epsabs=1e-13, epsrel=1e-12)
    ratio = (32.0 - 4.0 * q0 ** 2) / (32.0 + 4.0 * q0 ** 3)
    assert total == pytest.approx(ratio, rel=1e-10)
    if q0 == 1.5:
        assert total == pytest.approx(0.51, abs=0.005)
    for q in (0.3, 0.9, 1.7):
        assert kernels.kernel_gradient_factor(printed, q, q0) == pytest.approx(
            ratio * kernels.kernel_gradient_factor(exact, q, q0), rel=1e-12)
    assert kernels.kernel_support(printed) == 2.0


def test_the_printed_beta_scales_the_summation_density_of_a_lattice():
    """In a simulation the key selects the printed kernel: the kernel sum of a uniform lattice drops by the ratio."""
    cfg = {"n": 24, "kernel": "generalised_cubic", "q0": 1.5, "checkpoint_interval": 0, "boundary": "periodic"}
    sims = {b: solver.build("forced_box", dict(cfg, generalised_cubic_beta=b)) for b in ("exact", "printed")}
    assert sims["printed"].kcode == kernels.generalised_cubic_code("printed")
    w = {b: kernels.kernel_value(s.kcode, 0.0, 1.5) for b, s in sims.items()}
    assert w["printed"] / w["exact"] == pytest.approx((32 - 9.0) / (32 + 13.5), rel=1e-12)
    with pytest.raises(solver.InputError, match="generalised_cubic_beta"):
        solver.build("forced_box", dict(cfg, generalised_cubic_beta="typo"))
