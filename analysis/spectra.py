"""SPH Fourier transform and spectra of particle data (thesis Section 4.5, Eqs. 4.5.2-4.5.5, Figs. 4.4-4.5).

SPH Fourier transform (Mansour 2007), Eq. (4.5.2), over the square [-L, L]^2 centred on ``centre``:
    F(k) = 1/L^2 sum_b f_b exp(-i pi/L k.r_b) m_b/rho_b,   k integer, wavelength 2L/|k|.
It is a type-1 non-uniform FFT: finufft.nufft2d1 computes f[k1, k2] = sum_j c_j exp(isign i (k1 X_j + k2 Y_j))
for -K <= k <= K (2K+1 modes, CMCL order, row index = k_x) with X in [-pi, pi) (other values are folded
periodically). We pass X = pi (x - x_c) / L, Y = pi (y - y_c) / L, isign = -1 and c_j = f_j m_j / (rho_j L^2),
so F[k_x + K, k_y + K] = F(k). Note the 1/L^2 (not 1/(2L)^2) of (4.5.1): a mode f = A cos(pi/L q.r) has
F(+-q) = 2A, so the test field (4.5.3) has F(k) = 4 A(|k|) (both q and -q are in its sum).

Walled boxes (4.5.5): f_b -> w(|r_b|/L) (f_b - mean f), w(s) = 0.5 (1 - cos(pi (s + 1))) for s <= 1 else 0
(a radial Hann window: 1 at the centre, 0 at the inscribed circle). The thesis prints the mean as sum x_a / N;
we read that as a typo for the mean of f (subtracting the mean x coordinate from a velocity is meaningless and
a mean of f is what Wells et al. 2007 remove). We subtract the SPH (volume-weighted) mean
sum f m/rho / sum m/rho, which is sum f / N for equal particle volumes.

Angle average (4.5.4): F(k) = mean of |F(k)| over the shell k - 1 < |k| <= k (shell 0 = the origin).

Kinetic-energy spectrum. Parseval on the periodic square of side 2L with F of (4.5.2):
int |f|^2 dA = (L^2 / 4) sum_k |F(k)|^2, so with E(k) = rho L^2 / 8 sum_{shell k} (|F_u(k)|^2 + |F_v(k)|^2)
the shells sum to the kinetic energy, sum_k E(k) = 1/2 int rho |v|^2 dA = E, exactly for a band-limited
periodic field on a lattice (and the window's field when windowed). rho is the mean density sum m / sum m/rho.

Accuracy test of Figs. 4.4-4.5: the field (4.5.3), sum over k in [-K, K]^2 of A(|k|) cos(pi/L k.r) with
A = |k|^-5/3 for |k| < 8, |k|^-3 for |k| >= 8 (the k = 0 term, |0|^-5/3 = inf in the printed sum, is left out),
is evaluated at arbitrary positions with a type-2 NUFFT (finufft.nufft2d2, isign = +1; the sum over +-k is
real), transformed with (4.5.2), shell averaged, and compared shell by shell with the same average of the exact
transform 4 A(|k|); the thesis finds agreement to 10% up to k ~ 0.26 N (N particles per side).
Which disorder matters: white (uncorrelated) jitter of a lattice leaks power from the energetic low-k modes
into every shell (noise ~ jitter * k / N^2 against a signal 4 k^-3), so the 10% wavenumber stays at k ~ 8-12
for N = 64-128 even at 2-10% dp jitter and does not grow with N. A lattice deformed by a smooth area-preserving
map (what advection by a resolved flow does to SPH particles) keeps the transform accurate to k ~ 0.23-0.46 N.
``perturbed_lattice`` builds both kinds for tests; the pipeline should pass positions from a turbulence run.
finufft runs with ``nthreads=1`` by default (2-core machine shared with numba runs).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = [
    "sph_fourier_transform",
    "wavenumber_grid",
    "hann_window",
    "shell_average",
    "angle_averaged_spectrum",
    "energy_spectrum",
    "spectrum_test_amplitude",
    "spectrum_test_field",
    "spectrum_accuracy",
    "perturbed_lattice",
]


def _angles(x, y, centre, half_width):
    s = math.pi / float(half_width)
    return (s * (np.asarray(x, float).ravel() - centre[0]), s * (np.asarray(y, float).ravel() - centre[1]))


def wavenumber_grid(kmax):
    """Integer wavevector components (kx, ky), each of shape (2K+1, 2K+1), matching the transform's layout."""
    k = np.arange(-int(kmax), int(kmax) + 1)
    return np.meshgrid(k, k, indexing="ij")


def sph_fourier_transform(x, y, f, m, rho, kmax, half_width=1.0, centre=(0.0, 0.0), eps=1e-12, nthreads=1):
    """SPH Fourier transform (4.5.2) of f (shape (N,) or (n_tr, N)) for integer |k_x|, |k_y| <= kmax.

    Returns complex array (..., 2 kmax + 1, 2 kmax + 1), entry [kx + kmax, ky + kmax] = F(kx, ky).
    A type-1 NUFFT (finufft.nufft2d1, isign -1) at tolerance ``eps``; see the module docstring for the mapping.
    """
    import finufft

    X, Y = _angles(x, y, centre, half_width)
    f = np.asarray(f)
    vol = np.asarray(m, float).ravel() / np.asarray(rho, float).ravel()
    c = np.ascontiguousarray(f * (vol / float(half_width) ** 2), dtype=np.complex128)
    n = 2 * int(kmax) + 1
    return finufft.nufft2d1(X, Y, c, (n, n), eps=eps, isign=-1, nthreads=int(nthreads))


def hann_window(x, y, f, m=None, rho=None, half_width=1.0, centre=(0.0, 0.0)):
    """Mean removal and radial Hann window of (4.5.5): w(|r|/L) (f - <f>), zero outside |r| <= L.

    <f> = sum f m/rho / sum m/rho (the SPH mean; sum f / N if m, rho are not given or the volumes are equal).
    f may be (N,) or (n_tr, N).
    """
    x, y = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
    f = np.asarray(f, float)
    if m is None or rho is None:
        mean = f.mean(axis=-1, keepdims=True)
    else:
        vol = np.broadcast_to(np.asarray(m, float).ravel() / np.asarray(rho, float).ravel(), x.shape)
        mean = (f * vol).sum(axis=-1, keepdims=True) / vol.sum()
    s = np.hypot(x - centre[0], y - centre[1]) / float(half_width)
    w = np.where(s <= 1.0, 0.5 * (1.0 - np.cos(math.pi * (s + 1.0))), 0.0)
    return w * (f - mean)


def shell_average(values, reduce="mean"):
    """Reduce a (..., 2K+1, 2K+1) field over shells k - 1 < |k| <= k, k = 0..K (4.5.4).

    reduce "mean" (the thesis' angle average) or "sum". Returns (k, shells (..., K+1), counts).
    """
    values = np.asarray(values)
    K = (values.shape[-1] - 1) // 2
    kx, ky = wavenumber_grid(K)
    shell = np.ceil(np.hypot(kx, ky) - 1e-12).astype(int).ravel()  # k - 1 < |k| <= k
    keep = shell <= K
    counts = np.bincount(shell[keep], minlength=K + 1)
    flat = values.reshape(values.shape[:-2] + (-1,))[..., keep]
    idx = shell[keep]
    sums = np.stack([np.bincount(idx, weights=row, minlength=K + 1) for row in flat.reshape(-1, idx.size)])
    sums = sums.reshape(values.shape[:-2] + (K + 1,))
    out = sums / counts if reduce == "mean" else sums
    if reduce not in ("mean", "sum"):
        raise ValueError(f"reduce must be 'mean' or 'sum', not {reduce!r}")
    return np.arange(K + 1), out, counts


def angle_averaged_spectrum(F):
    """Angle-averaged spectrum (4.5.4): (k, mean over the shell of |F(k)|)."""
    k, s, _ = shell_average(np.abs(F), reduce="mean")
    return k, s


def energy_spectrum(x, y, u, v, m, rho, kmax, half_width=1.0, centre=(0.0, 0.0), kind=None, window=False,
                    eps=1e-12, nthreads=1):
    """Kinetic-energy spectrum E(k), k = 0..kmax, with sum_k E(k) = E by Parseval (module docstring).

    E(k) = rho L^2 / 8 sum_{k-1 < |k| <= k} (|F_u(k)|^2 + |F_v(k)|^2), F from (4.5.2) over the fluid
    particles (kind 0), rho = sum m / sum (m/rho). ``window=True`` applies (4.5.5) to u and v first (walled
    boxes); the spectrum is then that of the windowed field. Returns (k, E_k).
    """
    x, y, u, v = (np.asarray(a, float).ravel() for a in (x, y, u, v))
    n = x.size
    m = np.broadcast_to(np.asarray(m, float).ravel(), (n,))
    rho = np.broadcast_to(np.asarray(rho, float).ravel(), (n,))
    f = np.ones(n, bool) if kind is None else np.asarray(kind) == 0
    x, y, u, v, m, rho = x[f], y[f], u[f], v[f], m[f], rho[f]
    uv = np.stack([u, v])
    if window:
        uv = hann_window(x, y, uv, m, rho, half_width, centre)
    F = sph_fourier_transform(x, y, uv, m, rho, kmax, half_width, centre, eps=eps, nthreads=nthreads)
    dens = m.sum() / (m / rho).sum()
    k, shells, _ = shell_average((np.abs(F) ** 2).sum(axis=0), reduce="sum")
    return k, dens * float(half_width) ** 2 / 8.0 * shells


def spectrum_test_amplitude(kmag, k_break=8.0, low=-5.0 / 3.0, high=-3.0):
    """Amplitude A(|k|) of the test field (4.5.3): |k|^low below k_break, |k|^high from it on, A(0) = 0."""
    kmag = np.asarray(kmag, float)
    with np.errstate(divide="ignore"):
        a = np.where(kmag < k_break, kmag ** low, kmag ** high)
    return np.where(kmag > 0, a, 0.0)


def spectrum_test_field(x, y, kmax=150, half_width=1.0, centre=(0.0, 0.0), eps=1e-12, nthreads=1, **amp):
    """Test field (4.5.3) f(r) = sum_{|kx|,|ky| <= kmax} A(|k|) cos(pi/L k.r) at any positions (type-2 NUFFT)."""
    import finufft

    X, Y = _angles(x, y, centre, half_width)
    kx, ky = wavenumber_grid(kmax)
    fk = spectrum_test_amplitude(np.hypot(kx, ky), **amp).astype(np.complex128)
    return finufft.nufft2d2(X, Y, fk, eps=eps, isign=1, nthreads=int(nthreads)).real


def spectrum_accuracy(x, y, m, rho, n_per_side, kmax_field=150, kmax=None, half_width=1.0, centre=(0.0, 0.0),
                      tol=0.1, nthreads=1, **amp):
    """Accuracy of the SPH Fourier transform on given particle positions (Figs. 4.4-4.5), as an xarray.Dataset.

    The test field (4.5.3) with modes up to ``kmax_field`` is sampled at (x, y), transformed by (4.5.2) with
    volumes m/rho, and shell averaged (4.5.4) for k = 0..kmax (default kmax_field). The exact spectrum is the
    same shell average of the exact transform 4 A(|k|). Variables on k: F_sph, F_exact, rel_error =
    F_sph / F_exact - 1. Attributes: k_accurate = the largest k such that |rel_error| <= tol on every shell
    1..k, and k_accurate_over_n = k_accurate / n_per_side (thesis: 0.26).
    """
    import xarray as xr

    kmax = int(kmax_field if kmax is None else kmax)
    f = spectrum_test_field(x, y, kmax_field, half_width, centre, nthreads=nthreads, **amp)
    F = sph_fourier_transform(x, y, f, m, rho, kmax, half_width, centre, nthreads=nthreads)
    k, f_sph = angle_averaged_spectrum(F)
    kx, ky = wavenumber_grid(kmax)
    _, f_exact, _ = shell_average(4.0 * spectrum_test_amplitude(np.hypot(kx, ky), **amp), reduce="mean")
    with np.errstate(divide="ignore", invalid="ignore"):
        err = np.where(f_exact > 0, f_sph / f_exact - 1.0, np.nan)
    bad = np.flatnonzero(~(np.abs(err[1:]) <= tol))
    k_acc = int(bad[0]) if bad.size else kmax  # err[1 + j] is shell j + 1: the first failure is shell bad[0] + 1
    ds = xr.Dataset({"F_sph": ("k", f_sph), "F_exact": ("k", f_exact), "rel_error": ("k", err)},
                    coords={"k": k})
    ds.attrs.update(k_accurate=k_acc, k_accurate_over_n=k_acc / float(n_per_side), tol=float(tol),
                    n_per_side=int(n_per_side), kmax_field=int(kmax_field))
    return ds


def perturbed_lattice(n, half_width=1.0, shear=0.0, jitter=0.0, seed=0, n_shears=4):
    """Cell-centred n x n lattice on the periodic [-L, L]^2, deformed and jittered; returns x, y (n^2 each).

    ``shear``: ``n_shears`` alternating periodic shears x += a sin(pi j y/L + phi), y += a sin(pi j x/L + phi)
    with random j in {1, 2} and phase, a = shear L / (pi j) (max strain ``shear``); each is exactly
    area-preserving, so equal particle volumes (2L/n)^2 stay exact. ``jitter``: uniform white noise of
    width jitter * dp on each coordinate. Positions wrapped back into [-L, L). Seeded (numpy default_rng).
    """
    rng = np.random.default_rng(seed)
    L = float(half_width)
    dp = 2.0 * L / n
    g = -L + dp * (np.arange(n) + 0.5)
    X, Y = np.meshgrid(g, g, indexing="ij")
    x, y = X.ravel(), Y.ravel()
    for it in range(int(n_shears) if shear else 0):
        j = int(rng.integers(1, 3))
        phase = rng.uniform(0.0, 2.0 * math.pi)
        a = shear * L / (math.pi * j)
        if it % 2 == 0:
            x = x + a * np.sin(math.pi * j * y / L + phase)
        else:
            y = y + a * np.sin(math.pi * j * x / L + phase)
    if jitter:
        x = x + jitter * dp * rng.uniform(-0.5, 0.5, x.size)
        y = y + jitter * dp * rng.uniform(-0.5, 0.5, y.size)
    return np.mod(x + L, 2.0 * L) - L, np.mod(y + L, 2.0 * L) - L
