"""Analytic and published reference solutions that sphmix runs are validated against: the Taylor-Green vortex,
start-up Couette and Poiseuille flow (Morris, Fox & Zhu 1997) and the Ghia, Ghia & Shin (1982) cavity centrelines.

Pure functions of coordinates and parameters; no run files, no solver import.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.special import erfc


GHIA_CSV = Path(__file__).resolve().parent / "data" / "ghia1982_cavity.csv"


LID_SPEED = 1.0  # lid_driven_cavity: lid speed 1 on the unit square (docs/interfaces.md)


GHIA_RE = (100, 1000)


def taylor_green_velocity(x, y, t, nu):
    """Taylor-Green vortex on the unit periodic square, an exact Navier-Stokes solution.

    u = -cos(2 pi x) sin(2 pi y) e^{-8 pi^2 nu t},  v = sin(2 pi x) cos(2 pi y) e^{-8 pi^2 nu t};
    each component obeys u_t = nu lap(u), so the kinetic energy decays as e^{-16 pi^2 nu t}.
    """
    x, y, t = np.asarray(x, float), np.asarray(y, float), np.asarray(t, float)
    decay = np.exp(-8.0 * math.pi ** 2 * nu * t)
    k = 2.0 * math.pi
    u = -np.cos(k * x) * np.sin(k * y) * decay
    v = np.sin(k * x) * np.cos(k * y) * decay
    return u, v


def analytic_couette(y, t, nu, width, wall_speed, n_terms=200):
    """Start-up Couette flow (Morris, Fox & Zhu 1997, J. Comput. Phys. 136, Sec. 4).

    Fluid in 0 < y < L at rest at t = 0, wall y = 0 at rest, wall y = L moving at V0 for t > 0:
        u = V0 y/L + sum_{n=1}^{N} 2 V0 (-1)^n / (n pi) sin(n pi y/L) exp(-nu n^2 pi^2 t / L^2).
    At t = 0 the series is the sine series of -V0 y/L (u = 0); as t -> inf u -> V0 y/L.
    Where the N-term Fourier series has not converged (N^2 pi^2 nu t/L^2 < 36, i.e. very early times) the
    equivalent method-of-images form is used instead, which converges fast at small t:
        u = V0 sum_{k>=0} [erfc(((2k+1)L - y)/(2 sqrt(nu t))) - erfc(((2k+1)L + y)/(2 sqrt(nu t)))].
    y and t broadcast against each other.
    """
    y, t = np.broadcast_arrays(np.asarray(y, float), np.asarray(t, float))
    L, V0 = float(width), float(wall_speed)
    tau = nu * t / L ** 2
    out = np.empty(y.shape)
    n = np.arange(1, int(n_terms) + 1, dtype=float)
    use_series = tau * (n_terms * math.pi) ** 2 >= 36.0
    use_images = (~use_series) & (t > 0)
    at_rest = (~use_series) & (t <= 0)
    if np.any(use_series):
        ys, ts = y[use_series], tau[use_series]
        modes = (2.0 * V0 * (-1.0) ** n / (n * math.pi)
                 * np.sin(np.multiply.outer(ys / L, n * math.pi))
                 * np.exp(-np.multiply.outer(ts, (n * math.pi) ** 2)))
        out[use_series] = V0 * ys / L + modes.sum(axis=-1)
    if np.any(use_images):
        yi = y[use_images]
        delta = 2.0 * np.sqrt(nu * t[use_images])
        n_images = int(np.ceil(3.0 * delta.max() / L)) + 3  # erfc(6) ~ 2e-17
        acc = np.zeros(yi.shape)
        for k in range(n_images):
            acc += erfc(((2 * k + 1) * L - yi) / delta) - erfc(((2 * k + 1) * L + yi) / delta)
        out[use_images] = V0 * acc
    if np.any(at_rest):  # initial condition: fluid at rest, only the moving wall itself at V0
        out[at_rest] = np.where(y[at_rest] >= L, V0, 0.0)
    return out


def analytic_poiseuille(y, t, nu, width, body_force, n_terms=200):
    """Start-up plane Poiseuille flow driven by a body force F (Morris, Fox & Zhu 1997, Sec. 4).

    Fluid in 0 < y < L at rest at t = 0, both walls at rest, F in +x. Solves u_t = nu u_yy + F:
        u = F y (L - y)/(2 nu) - sum_{n odd} 4 F L^2/(nu pi^3 n^3) sin(n pi y/L) exp(-n^2 pi^2 nu t/L^2),
    with the sum over the first ``n_terms`` odd n. The steady peak (y = L/2) is F L^2/(8 nu).
    y and t broadcast against each other.
    """
    y, t = np.broadcast_arrays(np.asarray(y, float), np.asarray(t, float))
    L, F = float(width), float(body_force)
    n = 2.0 * np.arange(int(n_terms), dtype=float) + 1.0
    modes = (4.0 * F * L ** 2 / (nu * math.pi ** 3 * n ** 3)
             * np.sin(np.multiply.outer(y / L, n * math.pi))
             * np.exp(-np.multiply.outer(nu * t / L ** 2, (n * math.pi) ** 2)))
    return F * y * (L - y) / (2.0 * nu) - modes.sum(axis=-1)


def ghia_table():
    """Ghia, Ghia & Shin (1982) cavity centreline velocities (Tables I, II) as a DataFrame.

    Columns y, u_re100, u_re1000 (u on x = 0.5) and x, v_re100, v_re1000 (v on y = 0.5); 17 rows.
    """
    return pd.read_csv(GHIA_CSV, comment="#")
