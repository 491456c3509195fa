"""Forced 2D turbulence (thesis Chapter 6): time windows, block statistics and the resolution ladder.

A window's nu_eff (6.4.5) carries the scatter of its blocks (block_nu_eff, standard_error); the runs of a resolution
ladder give a line f = a + b/n (first order in dp) that carries a value to the thesis' n = 300
(extrapolate_in_resolution) or moves one run's value along it (resolution_ratio). Pure functions on numpy arrays.
"""
from __future__ import annotations

import math

import numpy as np


def window_mask(t, lo, hi):
    t = np.asarray(t, float)
    return (t >= lo) & (t <= hi)


def nearest_index(times, wanted):
    """Index of the entry of `times` nearest to `wanted`."""
    return int(np.argmin(np.abs(np.asarray(times, float) - float(wanted))))


def mean_std(values):
    v = np.asarray(values, float)
    if v.size == 0:
        return float("nan"), float("nan")
    return float(np.mean(v)), float(np.std(v))


def energy_window(time, energy, t0=20.0):
    """(mean, std, trend per unit time) of the kinetic energy over t >= t0: the std is the run's own scatter about its
    mean (the spread a single E(t) reading carries), the trend the slope of a straight line (> 0: still growing)."""
    t, e = np.asarray(time, float), np.asarray(energy, float)
    w = t >= t0
    if np.count_nonzero(w) < 3:
        return float("nan"), float("nan"), float("nan")
    return float(e[w].mean()), float(e[w].std()), float(np.polyfit(t[w], e[w], 1)[0])


NU_EFF_BLOCKS = 5  # blocks of the window whose nu_eff scatter gives the standard error of the window's nu_eff


def block_nu_eff(t, forcing_energy, kinetic_energy, ts, omega2, mass, t0, t1, blocks=NU_EFF_BLOCKS):
    """nu_eff (6.4.5) of each of `blocks` equal parts of t0 <= t <= t1: (dE_F - dE) / (M span <omega^2>) with the
    block's exact energy changes (nearest diagnostic rows) and the mean <omega^2> of its snapshots; blocks without a
    snapshot or a span are left out. Their scatter is the uncertainty of the window's mean (standard_error)."""
    t, F, E = (np.asarray(a, float) for a in (t, forcing_energy, kinetic_energy))
    ts, omega2 = np.asarray(ts, float), np.asarray(omega2, float)
    edges = np.linspace(t0, t1, blocks + 1)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        i0, i1 = nearest_index(t, lo), nearest_index(t, hi)
        sel = window_mask(ts, lo, hi)
        span = t[i1] - t[i0]
        if span > 0 and np.any(sel) and np.mean(omega2[sel]) > 0:
            out.append(((F[i1] - F[i0]) - (E[i1] - E[i0])) / (mass * span * float(np.mean(omega2[sel]))))
    return np.asarray(out)


def standard_error(values):
    """std / sqrt(count) of block values (ddof 1; nan with fewer than two)."""
    v = np.asarray(values, float)
    return float(np.std(v, ddof=1) / math.sqrt(v.size)) if v.size > 1 else float("nan")


def _fit_in_resolution(n, y, se):
    """(beta, cov) of the weighted least-squares line y = a + b/n through the finite rungs, the covariance scaled by
    the reduced chi^2 when that exceeds 1; None with fewer than three finite rungs."""
    n, y, se = (np.asarray(a, float) for a in (n, y, se))
    ok = np.isfinite(n) & np.isfinite(y) & (n > 0)
    if np.count_nonzero(ok) < 3:
        return None
    n, y, se = n[ok], y[ok], se[ok]
    w = np.where(np.isfinite(se) & (se > 0), 1.0 / np.where(se > 0, se, 1.0) ** 2, np.nan)
    w = np.where(np.isfinite(w), w, np.nanmean(w) if np.any(np.isfinite(w)) else 1.0)
    X = np.column_stack([np.ones_like(n), 1.0 / n])
    cov = np.linalg.inv(X.T @ (w[:, None] * X))
    beta = cov @ X.T @ (w * y)
    chi2 = float(np.sum(w * (y - X @ beta) ** 2)) / (n.size - 2)
    return beta, cov * max(1.0, chi2)


def extrapolate_in_resolution(n, y, se, n_target=300):
    """(value, standard error) at n_target of the weighted least-squares line y = a + b/n (first order in dp) through
    the rungs (n, y +- se) of a resolution ladder; the covariance is scaled by the reduced chi^2 when that exceeds 1.
    nan with fewer than three finite rungs."""
    fit = _fit_in_resolution(n, y, se)
    if fit is None:
        return float("nan"), float("nan")
    beta, cov = fit
    x = np.array([1.0, 1.0 / float(n_target)])
    return float(x @ beta), float(math.sqrt(x @ cov @ x))


def resolution_ratio(n, y, se, n_from, n_target=300):
    """(f(n_target) / f(n_from), its standard error) of the ladder's line f = a + b/n: the factor by which a run at
    n_from would move at n_target if it converged as the ladder does (delta method on the fit's covariance)."""
    fit = _fit_in_resolution(n, y, se)
    if fit is None:
        return float("nan"), float("nan")
    beta, cov = fit
    xt, xf = np.array([1.0, 1.0 / float(n_target)]), np.array([1.0, 1.0 / float(n_from)])
    ft, ff = float(xt @ beta), float(xf @ beta)
    if ff == 0.0:
        return float("nan"), float("nan")
    grad = xt / ff - ft * xf / ff ** 2
    return ft / ff, float(math.sqrt(max(grad @ cov @ grad, 0.0)))
