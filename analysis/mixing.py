"""The local mixing measure of thesis Sec. 3.4.2 and the time scales read off its mean (Sec. 3.6.3).

* ``mixing_measure``: M_a of (3.4.10)-(3.4.13) at every particle a for a length scale L;
* ``mean_mixing``: the mean of M over all particles for several L (the curves of Fig. 3.12 at one time);
* ``intensity_of_segregation``: Danckwerts' (1952) intensity of segregation I at scale L from the same discs (beyond
  the thesis: the measure a mixing engineer reads), and ``mixing_and_segregation`` both means in one pass;
* ``plateau_time``: the first time a curve <M>(t) reaches a given fraction of its maximum;
* ``initial_slope``: the least-squares slope of <M>(t) over t <= t_max;
* ``mixing_ceiling``: the <M> a perfectly mixed state of the same colours reads (a random permutation of the
  colouring over the same particles, ``permuted_colouring``): at small L it is far below 1, so curves are judged on
* ``headroom_used``: (M - M0) / (M_ceil - M0), the part of the rise available at that L that a curve has made (the
  ``segregation_removed``: the part of the fall of I towards its floor, the I of the permuted colouring);
* ``resolved_lengths``: the length scales a run's spacing resolves (L >= a multiple of dp).
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["colour_counts", "mixing_measure", "mean_mixing", "intensity_of_segregation", "mixing_and_segregation",
           "plateau_time", "initial_slope", "permuted_colouring", "mixing_ceiling", "headroom_used",
           "segregation_removed", "resolved_lengths"]


def _colours(colour, n_colours):
    colour = np.asarray(colour)
    if colour.size and (colour.min() < 0 or not np.issubdtype(colour.dtype, np.integer)):
        raise ValueError("colours must be non-negative integers 0 .. C-1")
    C = int(colour.max()) + 1 if n_colours is None else int(n_colours)
    if colour.size and colour.max() >= C:
        raise ValueError(f"colour {colour.max()} is not below n_colours = {C}")
    if C < 2:
        raise ValueError("the mixing measure needs at least two colours")
    return colour, C


def colour_counts(x, y, colour, L, n_colours=None):
    """n_i(r_a): the number of particles of each colour i within distance L of each particle a (distance <= L,
    the particle itself included), an (N, C) integer array; one k-d tree per colour."""
    colour, C = _colours(colour, n_colours)
    pts = np.column_stack([np.asarray(x, float), np.asarray(y, float)])
    n = np.zeros((len(pts), C), dtype=np.int64)
    for i in range(C):
        sel = colour == i
        if sel.any():
            n[:, i] = cKDTree(pts[sel]).query_ball_point(pts, float(L), return_length=True, workers=-1)
    return n


def _global_counts(colour, C):
    N = np.bincount(colour, minlength=C).astype(float)
    if np.any(N == 0):
        raise ValueError(f"every colour must be present; counts {N.astype(int).tolist()}")
    return N


def _measure_from_counts(n, N):
    """M_a of (3.4.10)-(3.4.13) from the disc counts n (N_particles, C) and the global counts N."""
    C = N.size
    r = n / N
    dot = r.sum(axis=1) / (np.sqrt(C) * np.sqrt((r * r).sum(axis=1)))
    m_min = 1.0 / np.sqrt(C)
    return (dot - m_min) / (1.0 - m_min)


def _segregation_from_counts(n, N):
    """Danckwerts' I = sum_i <(c_i - cbar_i)^2> / sum_i cbar_i (1 - cbar_i), c_i = n_i / sum_j n_j the local
    fraction of colour i in each disc and cbar_i = N_i / N its global one; the mean is over the discs (one per
    particle). Two colours: sigma^2 / (cbar (1 - cbar)), the textbook form."""
    c = n / n.sum(axis=1, keepdims=True)
    cbar = N / N.sum()
    return float(((c - cbar) ** 2).sum(axis=1).mean() / (cbar * (1.0 - cbar)).sum())


def mixing_measure(x, y, colour, L, n_colours=None):
    """M_a = (s_L . s_g - M_min) / (1 - M_min) of thesis (3.4.10) at every particle, for length scale L.

    s_L = (n_1/N_1, ..., n_C/N_C) / |.| (3.4.11), with n_i the particles of colour i within distance L of the
    particle (itself included, so every sub-region is non-empty) and N_i the global count of colour i;
    s_g = (1, ..., 1)/sqrt(C) (3.4.12); M_min = 1/sqrt(C) (3.4.13). ``colour`` holds integers 0 .. C-1,
    C = ``n_colours`` or max(colour) + 1; every colour must be present (N_i > 0). M = 0: only one colour in the
    sub-region; M = 1: the local colour ratios equal the global ones."""
    colour, C = _colours(colour, n_colours)
    N = _global_counts(colour, C)
    return _measure_from_counts(colour_counts(x, y, colour, L, C), N)


def intensity_of_segregation(x, y, colour, L, n_colours=None):
    """Danckwerts' (1952) intensity of segregation at length scale L, sampled on the discs of radius L around
    every particle that M uses: 1 when every disc holds one colour, 0 when every disc holds the global fractions,
    and about 1/n for colours placed at random (n particles per disc, itself included)."""
    colour, C = _colours(colour, n_colours)
    return _segregation_from_counts(colour_counts(x, y, colour, L, C), _global_counts(colour, C))


def mixing_and_segregation(x, y, colour, lengths, n_colours=None):
    """(mean M, I) for each length scale in ``lengths``, an array (2, len(lengths)), from one count per L."""
    colour, C = _colours(colour, n_colours)
    N = _global_counts(colour, C)
    out = np.empty((2, np.atleast_1d(lengths).size))
    for j, L in enumerate(np.atleast_1d(lengths)):
        n = colour_counts(x, y, colour, L, C)
        out[:, j] = np.mean(_measure_from_counts(n, N)), _segregation_from_counts(n, N)
    return out


def mean_mixing(x, y, colour, lengths, n_colours=None):
    """The mean of M (3.4.10) over all particles for each length scale in ``lengths`` (an array)."""
    return mixing_and_segregation(x, y, colour, lengths, n_colours)[0]


def plateau_time(t, m, fraction=0.95, reference="max", from_start=False):
    """The first time the curve m(t) reaches ``fraction`` of its plateau value, by linear interpolation between
    the two samples that bracket the first crossing.

    The plateau value m_p is max(m) (``reference="max"``) or the last sample (``reference="final"``). The
    threshold is fraction * m_p, or, with ``from_start``, m[0] + fraction (m_p - m[0]) (the fraction of the
    rise, for curves that start above 0 as the thesis' inner-region colouring). Returns t[0] if m[0] is
    already at the threshold and NaN if the curve never reaches it (possible only with "final")."""
    t = np.asarray(t, float)
    m = np.asarray(m, float)
    if t.shape != m.shape or t.ndim != 1 or len(t) < 2:
        raise ValueError("t and m must be 1D arrays of the same length >= 2")
    if reference == "max":
        mp = np.max(m)
    elif reference == "final":
        mp = m[-1]
    else:
        raise ValueError(f"reference must be 'max' or 'final', got {reference!r}")
    base = m[0] if from_start else 0.0
    thr = base + float(fraction) * (mp - base)
    above = np.nonzero(m >= thr)[0]
    if len(above) == 0:
        return float("nan")
    k = above[0]
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (thr - m[k - 1]) * (t[k] - t[k - 1]) / (m[k] - m[k - 1]))


def initial_slope(t, m, t_max):
    """The least-squares slope of m against t over the samples with t <= t_max (at least two)."""
    t = np.asarray(t, float)
    m = np.asarray(m, float)
    sel = t <= float(t_max)
    if sel.sum() < 2:
        raise ValueError("fewer than two samples with t <= t_max")
    return float(np.polyfit(t[sel], m[sel], 1)[0])


def permuted_colouring(colour, seed):
    """A random permutation of the colouring (numpy's default generator, ``seed``): a perfectly mixed state with
    the same colour counts over the same positions."""
    return np.random.default_rng(int(seed)).permutation(np.asarray(colour))


def mixing_ceiling(x, y, colour, lengths, seed, n_colours=None):
    """The mean M (3.4.10) of a perfectly mixed state with the same colour counts at each L (``permuted_colouring``).
    Below 1 where a disc of radius L holds too few particles to carry every colour in its global ratio; 0 where it
    holds the particle alone."""
    return mean_mixing(x, y, permuted_colouring(colour, seed), lengths, n_colours)


def headroom_used(m, m0, ceiling):
    """(M - M0) / (M_ceil - M0) along the last axis' length scales: 0 at the start, 1 at the ceiling. NaN where the
    ceiling is not above the start (a scale at which no rise can show). ``m`` (..., length); m0, ceiling (length,)."""
    m0 = np.asarray(m0, float)
    room = np.asarray(ceiling, float) - m0
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(room > 1e-12, (np.asarray(m, float) - m0) / np.where(room > 1e-12, room, 1.0), np.nan)


def segregation_removed(i, i0, floor):
    """(I - I0) / (I_floor - I0) for Danckwerts' I, which falls: ``headroom_used`` of -I."""
    return headroom_used(-np.asarray(i, float), -np.asarray(i0, float), -np.asarray(floor, float))


def resolved_lengths(lengths, dp, factor=1.5):
    """True for the length scales L >= factor * dp: below it a disc of radius L holds a handful of particles and
    its M measures the lattice, not the mixing."""
    return np.asarray(lengths, float) >= float(factor) * float(dp) - 1e-12
