"""Forced 2D turbulence (thesis Chapter 6): the spectra of Section 6.2.4 and their slopes.

* Kinetic-energy spectra: the Parseval E(k) (analysis.spectra.energy_spectrum) and the literal transform of the
  scalar 1/2 m v^2 that Section 6.2.4 describes (mean removed, Hann window for walled boxes, shell mean of |F|).
  The thesis' t = 0.2 spectrum "is dominated by a peak at k~ = 2" while the forcing sits at k~ = 1 (k~ = k/8): a
  velocity field of modes at |k| ~ 8 puts E(k) at k ~ 8 and nothing above the shell, while |v|^2 holds every sum
  k1 + k2 of two shell vectors, whose density (a ring convolved with itself) is largest near |q| -> 0 and at the
  edge |q| = 2|k| ~ 16. So above the forcing scale the literal spectrum peaks at k~ ~ 2 and E(k) at k~ = 1: the
  summary records both peaks of the first spectrum (for k~ >= 1).
* The pressure spectrum (Fig. 6.10), the viscous co-spectrum (Fig. 6.8), where the direct-cascade range ends
  (Fig. 6.16) and the power-law slopes over the thesis' ranges.

Pure functions on numpy arrays. No solver import.
"""
from __future__ import annotations

import numpy as np

from .spectra import hann_window, shell_average, sph_fourier_transform


FORCING_K = 8  # the forcing shell's centre: k~ = k / 8 (the thesis' normalised wavenumber)
NOISE_SPACINGS = 8.3  # the wavelength (in dp) below which the thesis' spectra flatten (k~ = 4.5 at 300^2)
THESIS_SLOPE_RANGE = (1.0, 4.5)  # k~ range of the thesis' k^-3.4 (Sec. 6.2.4)


def literal_energy_spectrum(x, y, u, v, m, rho, kmax, half_width=1.0, centre=(0.0, 0.0), window=False,
                            kind=None):
    """(k, shell mean of |F[1/2 m v^2 - mean]|) (4.5.2), (4.5.4), (4.5.5): the transform Section 6.2.4 describes."""
    u, v = np.asarray(u, float).ravel(), np.asarray(v, float).ravel()
    e = 0.5 * np.broadcast_to(np.asarray(m, float).ravel(), u.shape) * (u * u + v * v)
    return scalar_spectrum(x, y, e, m, rho, kmax, half_width, centre, window=window, kind=kind)


def scalar_spectrum(x, y, f, m, rho, kmax, half_width=1.0, centre=(0.0, 0.0), window=False, kind=None):
    """(k, shell mean of |F[f - mean]|) of a scalar particle field (4.5.2), (4.5.4), Hann window (4.5.5) if asked:
    the pressure spectrum of Fig. 6.10."""
    x, y, f, rho = (np.asarray(a, float).ravel() for a in (x, y, f, rho))
    m = np.broadcast_to(np.asarray(m, float).ravel(), x.shape)
    if kind is not None:
        sel = np.asarray(kind).ravel() == 0
        x, y, f, m, rho = (a[sel] for a in (x, y, f, m, rho))
    if window:
        g = hann_window(x, y, f, m, rho, half_width=half_width, centre=centre)
    else:
        g = f - np.sum(f * m / rho) / np.sum(m / rho)
    F = sph_fourier_transform(x, y, g, m, rho, kmax, half_width=half_width, centre=centre)
    k, s_, _ = shell_average(np.abs(F), reduce="mean")
    return k, s_


def co_spectrum(x, y, a, b, m, rho, kmax, half_width=1.0, centre=(0.0, 0.0), window=False, kind=None):
    """(k, P(k)) with P(k) = rho L^2 / 4 sum_shell Re(F[a_x] F[b_x]* + F[a_y] F[b_y]*): the shells sum to
    int rho a . b dA (Parseval with F of (4.5.2): int f g dA = L^2/4 sum F[f] F[g]*; E(k) has L^2/8 for its 1/2),
    so with a the viscous acceleration and b the velocity they sum to the viscous power (the co-spectrum of
    Fig. 6.8)."""
    x, y, rho = (np.asarray(t, float).ravel() for t in (x, y, rho))
    m = np.broadcast_to(np.asarray(m, float).ravel(), x.shape)
    A, B = np.stack([np.asarray(t, float).ravel() for t in a]), np.stack([np.asarray(t, float).ravel() for t in b])
    if kind is not None:
        sel = np.asarray(kind).ravel() == 0
        x, y, m, rho, A, B = x[sel], y[sel], m[sel], rho[sel], A[:, sel], B[:, sel]
    if window:
        A = hann_window(x, y, A, m, rho, half_width, centre)
        B = hann_window(x, y, B, m, rho, half_width, centre)
    FA = sph_fourier_transform(x, y, A, m, rho, kmax, half_width, centre)
    FB = sph_fourier_transform(x, y, B, m, rho, kmax, half_width, centre)
    dens = m.sum() / (m / rho).sum()
    k, shells, _ = shell_average(np.real(FA * np.conj(FB)).sum(axis=0), reduce="sum")
    return k, dens * float(half_width) ** 2 / 4.0 * shells


def peak_wavenumber(spectrum, kmin=1):
    """The shell k >= kmin with the largest value."""
    s = np.asarray(spectrum, float)
    return int(kmin + np.argmax(s[kmin:]))


def departure_wavenumber(spectrum, k_lo=8, k_hi=16, slope=-3.0, factor=2.0):
    """The first shell above k_hi where E(k) exceeds `factor` times the k^slope line through its mean level over
    k_lo..k_hi (where the direct-cascade range ends, Fig. 6.16), or nan if it never does."""
    e = np.asarray(spectrum, float)
    k = np.arange(e.size, dtype=float)
    if e.size <= k_hi + 1:
        return float("nan")
    ref = k[k_lo:k_hi + 1] ** slope
    level = np.exp(np.mean(np.log(np.maximum(e[k_lo:k_hi + 1], 1e-300) / ref)))
    above = np.flatnonzero(e[k_hi + 1:] > factor * level * k[k_hi + 1:] ** slope)
    return float(k_hi + 1 + above[0]) if above.size else float("nan")


def power_law_slope(k, spectrum, lo, hi):
    """Least-squares slope of log |spectrum| against log k over lo <= k <= hi (nan with fewer than 3 shells)."""
    k, s_ = np.asarray(k, float), np.abs(np.asarray(spectrum, float))
    sel = (k >= lo) & (k <= hi) & (s_ > 0)
    if np.count_nonzero(sel) < 3:
        return float("nan")
    return float(np.polyfit(np.log(k[sel]), np.log(s_[sel]), 1)[0])


def spectrum_slopes(k_tilde, spectra, noise_k_tilde):
    """Power-law slopes of each spectrum ({name: shells on k_tilde}) over the thesis' range 1 <= k~ <= 4.5, over
    the resolved cascade 1 <= k~ <= max(noise, 2) and above the noise scale (8.3 dp at this n) to the last shell:
    attrs slope_<name>_thesis_range, _cascade, _noise. For a random-phase velocity field the shell mean of
    |F[v^2/2]| at high k is dominated by one large-scale mode times |v(k)|, so its slope p and E(k)'s s obey
    s = 2p + 1 (attr slope_E_from_literal, from the thesis' range)."""
    kt = np.asarray(k_tilde, float)
    lo, hi = THESIS_SLOPE_RANGE
    out = {"slope_noise_k_tilde": float(noise_k_tilde)}
    for name, sp in spectra.items():
        out[f"slope_{name}_thesis_range"] = power_law_slope(kt, sp, lo, hi)
        out[f"slope_{name}_cascade"] = power_law_slope(kt, sp, 1.0, max(noise_k_tilde, 2.0))
        out[f"slope_{name}_noise"] = power_law_slope(kt, sp, max(noise_k_tilde, 1.0), kt[-1])
    if "literal" in spectra:
        out["slope_E_from_literal"] = 2.0 * out["slope_literal_thesis_range"] + 1.0
    return out
