"""SPH Fourier transform and spectra (analysis.spectra) on fields with known answers (thesis Section 4.5)."""
import math

import numpy as np
import pytest

from analysis.spectra import (angle_averaged_spectrum, energy_spectrum, hann_window, perturbed_lattice,
                              shell_average, sph_fourier_transform, spectrum_accuracy, spectrum_test_amplitude,
                              spectrum_test_field, wavenumber_grid)


def _direct(x, y, f, vol, kmax, L, centre):
    kx, ky = wavenumber_grid(kmax)
    ph = np.pi / L * (np.multiply.outer(kx, x - centre[0]) + np.multiply.outer(ky, y - centre[1]))
    return (np.exp(-1j * ph) * (f * vol)).sum(axis=-1) / L ** 2


def test_nufft_matches_direct_sum():
    rng = np.random.default_rng(0)
    n, L, c = 400, 1.5, (0.2, -0.3)
    x, y = c[0] + rng.uniform(-L, L, n), c[1] + rng.uniform(-L, L, n)
    f = rng.normal(size=(2, n))
    m, rho = rng.uniform(0.5, 1.5, n), rng.uniform(0.9, 1.1, n)
    F = sph_fourier_transform(x, y, f, m, rho, 10, half_width=L, centre=c)
    assert F.shape == (2, 21, 21)
    for i in range(2):
        ref = _direct(x, y, f[i], m / rho, 10, L, c)
        assert np.max(np.abs(F[i] - ref)) / np.max(np.abs(ref)) < 1e-9


def test_single_mode_sign_and_scale():
    n = 32
    x, y = perturbed_lattice(n)
    vol = (2.0 / n) ** 2
    q = (3, -2)
    f = np.sin(np.pi * (q[0] * x + q[1] * y))
    F = sph_fourier_transform(x, y, f, vol, 1.0, 6)
    # (1/L^2) int sin(q.r) e^{-i k.r} = -2i at k = q, +2i at k = -q, 0 elsewhere
    assert F[6 + q[0], 6 + q[1]] == pytest.approx(-2j, abs=1e-10)
    assert F[6 - q[0], 6 - q[1]] == pytest.approx(2j, abs=1e-10)
    F[6 + q[0], 6 + q[1]] = F[6 - q[0], 6 - q[1]] = 0
    assert np.max(np.abs(F)) < 1e-10


def test_hann_window_and_mean_removal():
    x = np.array([0.0, 0.5, 1.0, 0.9, 0.0])
    y = np.array([0.0, 0.0, 0.0, 0.9, -0.2])
    f = np.array([3.0, 2.0, 1.0, 5.0, -1.0])
    vol = np.array([1.0, 1.0, 1.0, 1.0, 2.0])
    g = hann_window(x, y, f, m=vol, rho=1.0)
    mean = np.sum(f * vol) / vol.sum()
    assert g[0] == pytest.approx(3.0 - mean)
    assert g[1] == pytest.approx(0.5 * (2.0 - mean))
    assert g[2] == pytest.approx(0.0, abs=1e-15) and g[3] == 0.0  # |r| = 1 and |r| > 1
    assert np.allclose(hann_window(x, y, f)[:2], [3.0 - f.mean(), 0.5 * (2.0 - f.mean())])


def test_shell_average_counts_and_values():
    kx, ky = wavenumber_grid(5)
    k, mean, counts = shell_average(np.hypot(kx, ky))
    assert list(counts[:3]) == [1, 4, 8]  # origin; (+-1,0),(0,+-1); (+-1,+-1),(+-2,0),(0,+-2)
    brute = [np.sum((np.hypot(kx, ky) > kk - 1) & (np.hypot(kx, ky) <= kk)) for kk in range(1, 6)]
    assert list(counts[1:]) == brute
    assert np.all((mean[1:] > k[1:] - 1) & (mean[1:] <= k[1:]))
    _, total, _ = shell_average(np.ones((3,) + kx.shape), reduce="sum")
    assert total.shape == (3, 6) and np.all(total == counts)


def test_energy_spectrum_parseval_for_a_taylor_green_mode():
    n, a, rho = 32, 3, 2.0
    x, y = perturbed_lattice(n)
    kap = math.pi * a
    u, v = -np.cos(kap * x) * np.sin(kap * y), np.sin(kap * x) * np.cos(kap * y)
    m = rho * (2.0 / n) ** 2
    k, Ek = energy_spectrum(x, y, u, v, m, rho, kmax=12)
    E = 0.5 * np.sum(m * (u ** 2 + v ** 2))
    shell = math.ceil(a * math.sqrt(2))  # |k| = 3 sqrt 2 lies in shell 5
    assert Ek[shell] == pytest.approx(E, rel=1e-10)
    assert np.sum(Ek) == pytest.approx(E, rel=1e-10)
    # wall particles are left out; a uniform flow windowed with its mean removed has no spectrum
    kind = np.r_[np.zeros(x.size, int), 1]
    k2, Ek2 = energy_spectrum(np.r_[x, 0.1], np.r_[y, 0.1], np.r_[u, 50.0], np.r_[v, 50.0], m, rho, 12, kind=kind)
    assert np.allclose(Ek2, Ek, rtol=1e-12, atol=1e-14)
    _, Ew = energy_spectrum(x, y, np.full(x.size, 2.0), np.full(x.size, -1.0), m, rho, 6, window=True)
    assert np.max(Ew) < 1e-20


def test_test_field_matches_direct_cosine_sum():
    rng = np.random.default_rng(2)
    x, y = rng.uniform(-1, 1, 50), rng.uniform(-1, 1, 50)
    kx, ky = wavenumber_grid(9)
    A = spectrum_test_amplitude(np.hypot(kx, ky))
    assert A[9, 9] == 0.0 and A[10, 9] == 1.0 and A[17, 9] == pytest.approx(8.0 ** -3)
    direct = (A[..., None] * np.cos(np.pi * (np.multiply.outer(kx, x) + np.multiply.outer(ky, y)))).sum((0, 1))
    assert np.allclose(spectrum_test_field(x, y, 9), direct, rtol=0, atol=1e-10 * np.abs(direct).max())


def test_accuracy_on_a_perfect_lattice():
    n = 64
    x, y = perturbed_lattice(n)
    vol = (2.0 / n) ** 2
    # band-limited at Nyquist (the thesis' 150 = N/2): exact below N/2 (the +-N/2 modes alias onto each other)
    ds = spectrum_accuracy(x, y, vol, 1.0, n, kmax_field=n // 2)
    assert ds.attrs["k_accurate"] == n // 2 and np.max(np.abs(ds["rel_error"][1:-1])) < 1e-9
    # modes to 150 alias from k - N: relative error (k / (N - k))^3 reaches 10% at k = 0.317 N -> 20
    ds = spectrum_accuracy(x, y, vol, 1.0, n, kmax_field=150, kmax=n // 2)
    assert ds.attrs["k_accurate"] == 20


def test_accuracy_on_disordered_lattices():
    n = 64
    vol = (2.0 / n) ** 2
    # smooth area-preserving deformation (advected-lattice-like disorder): thesis-like 10% wavenumber
    x, y = perturbed_lattice(n, shear=0.5, seed=0)
    ds = spectrum_accuracy(x, y, vol, 1.0, n, kmax=n // 2)
    assert 0.15 * n <= ds.attrs["k_accurate"] <= 0.5 * n  # measured 15 = 0.23 N (thesis 0.26 N)
    assert np.max(np.abs(ds["rel_error"][1:8])) < 0.01
    # white jitter leaks low-k power into all shells: the 10% wavenumber stays near k = 8-12, not ~ N
    for nn in (64, 128):
        x, y = perturbed_lattice(nn, jitter=0.1, seed=0)
        ds = spectrum_accuracy(x, y, (2.0 / nn) ** 2, 1.0, nn, kmax=nn // 2)
        assert 8 <= ds.attrs["k_accurate"] < 0.15 * nn
        assert np.max(np.abs(ds["rel_error"][1:8])) < 0.02
    k, F = angle_averaged_spectrum(np.ones((5, 5)))
    assert np.allclose(F, 1.0) and list(k) == [0, 1, 2]
