"""Kernel shapes and transforms of Chapter 7 (analysis.kernel_transforms) against closed forms."""
import math

import numpy as np
import pytest

import analysis.kernel_transforms as kt
from analysis.kernel_transforms import (KERNELS, exact_condition, generalised_cubic_transform_1d, printed_condition,
                                        profile, profile_derivative, sign_maps, transform_1d, transform_2d)
from solver.kernels import fourier_2d

K = np.array([0.3, 1.0, 2.5, 4.0, 7.0, 11.0])


@pytest.mark.parametrize("name", list(KERNELS))
def test_profiles_have_unit_mass_in_2d_and_their_derivative(name):
    from scipy.integrate import quad

    support = KERNELS[name][2]
    mass, _ = quad(lambda q: 2 * math.pi * q * float(profile(name, q)), 0, support, points=[0.5, 1.0], limit=200)
    assert mass == pytest.approx(1.0, abs=1e-6)
    q = np.linspace(0.05, 1.95, 25)
    fd = (profile(name, q + 1e-6) - profile(name, q - 1e-6)) / 2e-6
    assert np.allclose(profile_derivative(name, q), fd, atol=1e-5)


@pytest.mark.parametrize("q0", [0.5, 0.75, 1.0, 1.5])
def test_generalised_cubic_1d_transform_matches_its_closed_form(q0):
    numeric = transform_1d("generalised_cubic", K, q0) * generalised_cubic_transform_1d(0.0, q0)
    assert np.allclose(numeric, generalised_cubic_transform_1d(K, q0), rtol=1e-7, atol=1e-9)
    assert generalised_cubic_transform_1d(0.0, q0) == pytest.approx(2 * (4 - q0))


def test_cubic_spline_1d_transform_is_96_sin4_over_k4_and_never_negative():
    assert np.allclose(generalised_cubic_transform_1d(K, 1.0), 96 * np.sin(K / 2) ** 4 / K ** 4, rtol=1e-12)
    assert np.all(transform_1d("cubic_spline", np.linspace(0.1, 30, 60)) >= -1e-12)


def test_gaussian_transforms_are_gaussians():
    """exp(-q^2): 1D and 2D (Hankel) transforms exp(-k^2/4)."""
    assert np.allclose(transform_1d("gaussian", K), np.exp(-K ** 2 / 4), atol=1e-8)
    assert np.allclose(transform_2d("gaussian", K), np.exp(-K ** 2 / 4), atol=1e-8)


def test_2d_transforms_agree_with_the_solver_and_only_wendland_stays_positive():
    """The solver's own Hankel transform (shifting's stability bound) gives the same numbers; the Wendland C2
    kernel is positive definite in 2D, the 2D cubic spline has negative bands."""
    assert np.allclose(transform_2d("cubic_spline", K), [fourier_2d("cubic_spline", k) for k in K], atol=1e-9)
    k = np.linspace(0.5, 25, 120)
    assert np.all(transform_2d("wendland_c2", k) > 0)
    assert transform_2d("cubic_spline", k).min() < -1e-4


def test_the_exact_condition_is_the_sign_of_the_transform_and_the_printed_one_differs_off_q0_1():
    kbar = np.linspace(0.02, 1.5, 60)
    q0s = np.array([0.3, 0.5, 0.75, 1.0, 1.25, 1.6])
    maps = sign_maps(kbar, q0s)
    assert np.array_equal(maps["exact_1d"], maps["transform_1d"])
    one = q0s == 1.0
    assert np.array_equal(maps["printed"][one], maps["exact_1d"][one])  # the two agree for the cubic spline
    assert np.any(maps["printed"][~one] != maps["exact_1d"][~one])
    assert not np.all(maps["transform_2d"])  # the 2D transform has negative bands
    k = 2 * np.pi * kbar
    assert np.array_equal(exact_condition(k, 0.5), generalised_cubic_transform_1d(k, 0.5) >= 0)
    assert printed_condition(0.0, 0.5)  # cos 0 = 1 <= 1 at k = 0


def test_higher_order_kernels_take_their_support_from_the_solver_and_match_its_transform():
    """Wendland C4, C6 and the quintic spline (Sec. 7.3): support from solver.kernels (3h for the quintic), break
    points where the piecewise form changes, the Hankel transform equal to the solver's own; the Wendland
    functions stay positive definite in 2D."""
    from analysis.kernel_transforms import _breaks
    from solver.kernels import KERNEL_SUPPORT

    for name in ("wendland_c4", "wendland_c6", "quintic_spline"):
        assert KERNELS[name] == (name, 1.0, KERNEL_SUPPORT[name])
        assert np.allclose(transform_2d(name, K), [fourier_2d(name, k) for k in K], atol=1e-9)
    assert KERNELS["quintic_spline"][2] == 3.0
    assert _breaks("quintic_spline", None) == [1.0, 2.0] and _breaks("wendland_c4", None) == []
    assert profile("quintic_spline", 2.9) > 0 and profile("quintic_spline", 3.0) == 0
    k = np.linspace(0.5, 25, 120)
    assert np.all(transform_2d("wendland_c4", k) > 0) and np.all(transform_2d("wendland_c6", k) > 0)


@pytest.mark.parametrize("name,expected", [("cubic_spline", 2.0 / 3.0), ("wendland_c2", 0.5),
                                           ("gaussian", 1.0 / np.sqrt(2.0))])
def test_derivative_minimum_is_the_inflection_point(name, expected):
    """q_m where W'' = 0: cubic 12 - 18 q = 0 -> 2/3 (sqrt-free closed forms), Wendland d/dq[q (2-q)^3] = 0 -> 1/2,
    Gaussian d^2/dq^2 exp(-q^2) = 0 -> 1/sqrt 2."""
    from analysis.kernel_transforms import derivative_minimum

    assert derivative_minimum(name) == pytest.approx(expected, abs=1e-6)


def test_clumping_length_is_where_the_2d_transform_first_turns_negative():
    """q* = 1/k-bar at the first zero of the cubic spline's Hankel transform, checked by an independent quadrature
    (scipy quad of f(q) J0(k q) q over the two pieces): positive just below 2 pi / q*, negative just above; the
    Wendland C2 and the generalised cubic at q0 = 1.5 have none (their transforms stay positive)."""
    from scipy.integrate import quad
    from scipy.special import j0 as J0

    qs = kt.clumping_length("cubic_spline")
    assert 1.0 < qs < 1.2

    def hankel(k):
        f = lambda q: (1 - 1.5 * q * q + 0.75 * q ** 3 if q < 1 else 0.25 * (2 - q) ** 3) * J0(k * q) * q
        return quad(f, 0, 1, limit=200)[0] + quad(f, 1, 2, limit=200)[0]

    k0 = 2 * np.pi / qs
    assert hankel(0.99 * k0) > 0 > hankel(1.01 * k0)
    assert np.isnan(kt.clumping_length("wendland_c2")) and np.isnan(kt.clumping_length("tuned_cubic", 1.5))
