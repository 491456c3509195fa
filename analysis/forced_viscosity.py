"""Forced 2D turbulence (thesis Chapter 6): the power budget, the effective viscosity, the inverse-cascade
fraction, and the transfer of the least-squares vorticity fit that corrects <omega^2>.

Pure functions on numpy arrays and on the run layout of docs/interfaces.md. No solver import.

* Power per unit mass (Section 6.4): the run files hold the last step's split of sum m a.v into
  `pressure_power`, `viscous_power`, `forcing_power`; divided by the fluid mass they are <f_p.v>, <f_v.v>,
  <f_F.v> of (6.4.1)-(6.4.5), and <f.v> is their sum (the rate of change of the kinetic energy per unit mass).
* Effective viscosity (6.4.5): <f.v> = -nu_eff <omega^2> + <f_F.v>, so nu_eff = (<f_F.v> - <f.v>) / <omega^2> =
  -(<f_v.v> + <f_p.v>) / <omega^2>, with <omega^2> the mass-weighted mean of the least-squares vorticity (5.3.1)
  over the fluid. Reported as mean +- std over the snapshots of a time window (Table 6.1 uses 20 < t < 50).
  A Newtonian fluid in a periodic box has <f_v.v> = -nu <omega^2> exactly; the SPH estimate of omega is smoothed,
  which biases <omega^2> low and nu_eff high.
* Inverse-cascade fraction (Tran & Bowman 2004): the share of the injected energy that escapes dissipation,
  r = <f.v> / <f_F.v> = dE_kin / dE_F over a window (the thesis gives no formula; this is the reading the
  inventory of the chapter proposes).

The window and block statistics of nu_eff are in analysis.forced_statistics.
"""
from __future__ import annotations

import math

import numpy as np

from .forced_statistics import nearest_index
from .spectra import sph_fourier_transform
from .turbulence import vorticity


def powers_per_mass(ds):
    """{name: series on `time`} of <f_p.v>, <f_v.v>, <f_F.v> and <f.v> (per unit mass) of one run."""
    M = float(ds.attrs["fluid_mass"])
    out = {k: np.asarray(ds[f"{k}_power"].values, float) / M for k in ("pressure", "viscous")}
    out["forcing"] = np.asarray(ds["forcing_power"].values, float) / M if "forcing_power" in ds else \
        np.zeros_like(out["viscous"])
    out["total"] = out["pressure"] + out["viscous"] + out["forcing"]
    return out


def window_means(ds, lo, hi):
    """Exact time averages over lo <= t <= hi (the nearest diagnostic rows) per unit mass, from the cumulative
    terms: <f.v> = dE_kin/dt, <f_F.v> = dE_F/dt, <f_v.v> = -dD/dt (D the viscous dissipation; walls at rest), and
    <f_p.v> the rest, which is the elastic exchange plus the ledger's residual. Also the window's (t0, t1)."""
    t = np.asarray(ds["time"].values, float)
    i0, i1 = nearest_index(t, lo), nearest_index(t, hi)
    span = t[i1] - t[i0]
    M = float(ds.attrs["fluid_mass"])

    def rate(name, sign=1.0):
        v = np.asarray(ds[name].values, float)
        return sign * (v[i1] - v[i0]) / (M * span) if span > 0 else float("nan")

    total = rate("kinetic_energy")
    forcing = rate("forcing_energy") if "forcing_energy" in ds else 0.0
    viscous = rate("viscous_energy", -1.0)
    return {"total": total, "forcing": forcing, "viscous": viscous, "pressure": total - forcing - viscous,
            "t0": float(t[i0]), "t1": float(t[i1])}


def effective_viscosity(forcing, total, omega2):
    """(6.4.5) nu_eff = (<f_F.v> - <f.v>) / <omega^2>, elementwise (scalars or matched series)."""
    return (np.asarray(forcing, float) - np.asarray(total, float)) / np.asarray(omega2, float)


def inverse_cascade_fraction(total, forcing):
    """r = <f.v> / <f_F.v>: the share of the forcing's input kept by the flow (mean powers over a window)."""
    f = float(np.mean(forcing))
    return float(np.mean(total)) / f if f != 0 else float("nan")


def mean_square_vorticity(omega, kind=None):
    """<omega^2> over the fluid (equal masses: the plain mean)."""
    omega = np.asarray(omega, float).ravel()
    f = np.ones(omega.size, bool) if kind is None else np.asarray(kind).ravel() == 0
    return float(np.mean(omega[f] ** 2))


def parseval_enstrophy(x, y, u, v, m, rho, k_max, half_width=1.0, centre=(0.0, 0.0), kind=None):
    """<omega^2> per unit mass of a periodic divergence-free field from its SPH Fourier transform (4.5.2), the same
    normalisation as energy_spectrum (sum over wave vectors of E = rho L^2/8 (|F_u|^2 + |F_v|^2) is the kinetic
    energy): omega_k = (pi |k|/L) |v_k|, so <omega^2> = (2/M) sum_{|k| <= k_max} (pi |k|/L)^2 E_k with the exact
    |k| of every vector (not its shell's). k_max caps the sum where the particle transform stops being accurate."""
    from .spectra import wavenumber_grid

    x, y, u, v = (np.asarray(a, float).ravel() for a in (x, y, u, v))
    n = x.size
    m = np.broadcast_to(np.asarray(m, float).ravel(), (n,))
    rho = np.broadcast_to(np.asarray(rho, float).ravel(), (n,))
    f = np.ones(n, bool) if kind is None else np.asarray(kind).ravel() == 0
    F = sph_fourier_transform(x[f], y[f], np.stack([u[f], v[f]]), m[f], rho[f], int(k_max), half_width, centre)
    dens = m[f].sum() / (m[f] / rho[f]).sum()
    kx, ky = wavenumber_grid(int(k_max))
    k2 = (kx * kx + ky * ky).astype(float)
    e = dens * float(half_width) ** 2 / 8.0 * (np.abs(F) ** 2).sum(axis=0)
    keep = k2 <= float(k_max) ** 2
    return float(2.0 / m[f].sum() * np.sum((math.pi / half_width) ** 2 * k2[keep] * e[keep]))


def shell_field(x, y, kmin, kmax, half_width, rng):
    """A field of the forcing's shape on the points: F = sum_k (k_y, -k_x) / |k|^2 Im(b_k e^{i pi k.r/L}) over one of
    each pair +-k of the integer shell kmin <= |k| <= kmax (as (6.1.7)-(6.1.10)), b_k complex Gaussian from rng.
    Returns (Fx, Fy, curl F) with the exact curl F = -(pi/L) Re sum_k b_k e^{i pi k.r/L}: every mode's vorticity has
    the same expected amplitude, as the forcing's |a_k| = A."""
    r = np.arange(-int(kmax), int(kmax) + 1)
    kx, ky = (a.ravel() for a in np.meshgrid(r, r, indexing="ij"))
    k2 = kx * kx + ky * ky
    keep = (k2 >= kmin * kmin) & (k2 <= kmax * kmax) & ((kx > 0) | ((kx == 0) & (ky > 0)))
    kx, ky, k2 = kx[keep], ky[keep], k2[keep].astype(float)
    b = rng.standard_normal(kx.size) + 1j * rng.standard_normal(kx.size)
    s = math.pi / float(half_width)
    e = np.exp(1j * s * (np.outer(x, kx) + np.outer(y, ky))) * b  # (points, modes)
    im = e.imag / k2
    return im @ ky, -(im @ kx), -s * e.real.sum(axis=1)


def vorticity_transfer(x, y, kind, h, kmin, kmax, half_width, radius_factor=2.0, period=None, origin=(0.0, 0.0),
                       draws=2, seed=0):
    """The least-squares vorticity's response at the forcing scale on these particle positions: fields of the
    forcing's shape (shell_field, zero on the walls, as a no-slip wall's velocity) go through the same estimator
    (turbulence.vorticity with h and radius_factor) and their fitted <omega^2> is set against the exact one over
    the fluid. Returns (mean, std over the draws) of T = <omega_fit^2> / <(curl F)^2>; <omega^2> / T is then the
    estimator-corrected enstrophy of a flow whose vorticity lies at the forcing scale (a flow with more enstrophy
    above the shell is corrected too little)."""
    x, y = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
    fluid = np.asarray(kind).ravel() == 0
    rng = np.random.default_rng(seed)
    ts = transfer_draws(x, y, fluid, h, kmin, kmax, half_width, radius_factor, period, origin, draws, rng)
    return float(np.mean(ts)), (float(np.std(ts, ddof=1)) if len(ts) > 1 else 0.0)


def transfer_draws(x, y, fluid, h, kmin, kmax, half_width, radius_factor, period, origin, draws, rng):
    """T = <omega_fit^2> / <(curl F)^2> over the fluid for each of `draws` shell fields (vorticity_transfer)."""
    out = []
    for _ in range(int(draws)):
        fx, fy, curl = shell_field(x, y, kmin, kmax, half_width, rng)
        fx, fy = np.where(fluid, fx, 0.0), np.where(fluid, fy, 0.0)
        w = vorticity(x, y, fx, fy, h, radius_factor=radius_factor, period=period, origin=origin)
        out.append(float(np.mean(w[fluid] ** 2) / np.mean(curl[fluid] ** 2)))
    return out


TRANSFER_SNAPSHOTS = 3  # window snapshots (evenly spread) at which the vorticity estimator's transfer is measured


def window_picks(in_s, count=TRANSFER_SNAPSHOTS):
    """Up to `count` snapshot indices spread evenly over the window mask in_s."""
    idx = np.flatnonzero(in_s)
    if idx.size == 0:
        return idx
    return idx[np.unique(np.linspace(0, idx.size - 1, min(count, idx.size)).round().astype(int))]
