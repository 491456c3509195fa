"""The mixing measure M of thesis (3.4.10)-(3.4.13) (analysis.mixing) on colourings with known answers, and the
time scales read off <M>(t) on analytic curves."""
import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from analysis.mixing import (colour_counts, headroom_used, initial_slope, intensity_of_segregation, mean_mixing,
                            mixing_and_segregation, mixing_ceiling, mixing_measure, plateau_time, resolved_lengths,
                            segregation_removed)


def lattice(n, width=2.0):
    """n x n cell-centred square lattice on [-width/2, width/2]^2 (symmetric about both axes)."""
    dp = width / n
    g = (np.arange(n) + 0.5) * dp - width / 2
    X, Y = np.meshgrid(g, g)
    return X.ravel(), Y.ravel(), dp


def test_half_and_half_split():
    x, y, dp = lattice(60)
    colour = (x > 0).astype(int)
    L = 4.3 * dp  # not a multiple of the spacing: no particle at exactly L
    M = mixing_measure(x, y, colour, L)
    far = np.abs(x) + dp / 2 > L  # the nearest particle of the other colour is at |x| + dp/2, beyond L
    np.testing.assert_allclose(M[far], 0.0, atol=1e-14)  # only one colour within L
    assert np.all(M[~far] > 0)
    # symmetric about the interface: the mirror particle (-x, y) has the same M
    mirror = cKDTree(np.c_[x, y]).query(np.c_[-x, y])[1]
    np.testing.assert_allclose(M, M[mirror], atol=1e-14)
    # increases monotonically towards the interface along a row
    row = (np.abs(y - y[np.argmin(np.abs(y))]) < 1e-12) & (x < 0)
    xs, Ms = x[row], M[row]
    order = np.argsort(xs)
    assert np.all(np.diff(Ms[order]) >= 0) and Ms[order][-1] > 0.5
    # the particle next to the interface sees n_0 > n_1 (itself included), so it is mixed but not fully
    assert Ms[order][-1] < 1.0


def test_fully_mixed_when_L_spans_the_domain():
    x, y, dp = lattice(30)
    rng = np.random.default_rng(5)
    for colour in [(x > 0.3).astype(int), rng.integers(0, 3, x.size)]:
        np.testing.assert_allclose(mixing_measure(x, y, colour, 3.0), 1.0, atol=1e-12)  # diagonal 2 sqrt 2 < 3


def test_random_colouring_falls_short_of_one_by_the_binomial_noise():
    """Two colours assigned independently with p = 1/2: with n particles in the disc, n_1 = n/2 + d with
    E[d^2] = n/4, and s_L.s_g = 1/sqrt(1 + 4 d^2/n^2) ~ 1 - 2 d^2/n^2, so E[1 - M] ~ 1/(2 n (1 - 1/sqrt 2))
    per particle (N_1 = N_2 up to O(1/sqrt N)). Asserted within 15% of that shortfall, averaged over
    the particles' own n."""
    x, y, dp = lattice(120)
    rng = np.random.default_rng(11)
    colour = rng.integers(0, 2, x.size)
    tree = cKDTree(np.c_[x, y])
    for L in (3 * dp, 6 * dp):
        M = mixing_measure(x, y, colour, L)
        n = tree.query_ball_point(np.c_[x, y], L, return_length=True)
        expected = np.mean(1.0 / (2 * n * (1 - 1 / math.sqrt(2))))
        assert 1 - M.mean() == pytest.approx(expected, rel=0.15)
        assert M.mean() > 0.9
    # the mean over several L in one call
    np.testing.assert_allclose(mean_mixing(x, y, colour, [3 * dp, 6 * dp]),
                               [mixing_measure(x, y, colour, L).mean() for L in (3 * dp, 6 * dp)])


def test_three_colours_by_hand():
    """Cluster A: two of colour 0 and one of colour 1 at the origin; cluster B far away: 2, 1, 3 of colours
    0, 1, 2. N = (4, 2, 3). In A the ratios are (1/2, 1/2, 0): M = (sqrt(2/3) - 1/sqrt 3)/(1 - 1/sqrt 3);
    in B (1/2, 1/2, 1): s_L.s_g = 2/sqrt(3 * 3/2)."""
    xa = np.array([0.0, 0.01, 0.02])
    ca = np.array([0, 0, 1])
    xb = 10 + 0.01 * np.arange(6)
    cb = np.array([0, 0, 1, 2, 2, 2])
    x = np.concatenate([xa, xb])
    colour = np.concatenate([ca, cb])
    M = mixing_measure(x, np.zeros_like(x), colour, 0.1)
    m_min = 1 / math.sqrt(3)
    np.testing.assert_allclose(M[:3], (math.sqrt(2 / 3) - m_min) / (1 - m_min))
    np.testing.assert_allclose(M[3:], (2 / math.sqrt(4.5) - m_min) / (1 - m_min))
    np.testing.assert_array_equal(colour_counts(x, np.zeros_like(x), colour, 0.1)[0], [2, 1, 0])


def test_three_colour_bands():
    x, y, dp = lattice(60)
    colour = np.digitize(x, [-1 / 3, 1 / 3])
    L = 3.3 * dp
    M = mixing_measure(x, y, colour, L)
    far = np.minimum(np.abs(x + 1 / 3), np.abs(x - 1 / 3)) + dp / 2 > L
    np.testing.assert_allclose(M[far], 0.0, atol=1e-14)
    assert np.all(M[~far] > 0)
    # a disc with two of the three colours in equal shares: s_L.s_g = 2/sqrt 6
    assert M.max() <= (2 / math.sqrt(6) - 1 / math.sqrt(3)) / (1 - 1 / math.sqrt(3)) + 1e-12


def test_invariant_under_rotation_and_translation():
    rng = np.random.default_rng(2)
    x, y = rng.uniform(0, 1, 3000), rng.uniform(0, 1, 3000)
    colour = ((x - 0.4) ** 2 + (y - 0.5) ** 2 < 0.1).astype(int) + (x > 0.8)
    th = 0.7
    xr = math.cos(th) * x - math.sin(th) * y + 5.0
    yr = math.sin(th) * x + math.cos(th) * y - 3.0
    for L in (0.03, 0.1):
        np.testing.assert_allclose(mixing_measure(xr, yr, colour, L), mixing_measure(x, y, colour, L), atol=1e-12)


def test_bad_colours_are_refused():
    x = np.arange(4.0)
    with pytest.raises(ValueError):
        mixing_measure(x, x, np.zeros(4, int), 1.0)  # one colour
    with pytest.raises(ValueError):
        mixing_measure(x, x, np.array([0, 0, 2, 2]), 1.0)  # colour 1 absent
    with pytest.raises(ValueError):
        mixing_measure(x, x, np.array([0, 1, 1, 2]), 1.0, n_colours=2)


def test_plateau_time_of_a_saturating_exponential():
    tau = 40.0
    t = np.linspace(0, 20 * tau, 20001)
    m = 0.8 * (1 - np.exp(-t / tau))
    assert plateau_time(t, m, 0.95) == pytest.approx(tau * math.log(20), rel=1e-4)
    assert plateau_time(t, m, 0.5, reference="final") == pytest.approx(tau * math.log(2), rel=1e-4)
    # from_start: the fraction of the rise from m[0]
    m2 = 0.3 + 0.5 * (1 - np.exp(-t / tau))
    assert plateau_time(t, m2, 0.95, from_start=True) == pytest.approx(tau * math.log(20), rel=1e-4)
    assert plateau_time(t, m2, 0.2) == t[0]  # already above 0.2 of the maximum at the start
    # slower mixing (larger tau) plateaus later, in proportion
    assert plateau_time(t, 1 - np.exp(-t / (2 * tau))) == pytest.approx(2 * plateau_time(t, m), rel=1e-3)


def test_initial_slope_of_a_saturating_exponential():
    """For m = 1 - exp(-t/tau) = t/tau - t^2/(2 tau^2) + ..., the least-squares slope over [0, t_max] is
    1/tau - t_max/(2 tau^2) + O(t_max^2/tau^3) (the linear fit of t^2 on [0, t_max] has slope t_max)."""
    tau = 40.0
    t = np.linspace(0, 400, 4001)
    m = 1 - np.exp(-t / tau)
    t_max = 0.1 * tau
    assert initial_slope(t, m, t_max) * tau == pytest.approx(1 - 0.05, abs=(t_max / tau) ** 2)
    assert initial_slope(t, 0.2 + 0.003 * t, 100.0) == pytest.approx(0.003, rel=1e-12)
    assert initial_slope(t, m, t_max) > initial_slope(t, 1 - np.exp(-t / (2 * tau)), t_max)
    with pytest.raises(ValueError):
        initial_slope(t, m, -1.0)


def exact_random_mean(x, y, L):
    """E[mean M] of two equal colours drawn at random: a disc of n particles holds k ~ Binomial(n, 1/2) of colour 0,
    s_L.s_g = n / (sqrt 2 sqrt(k^2 + (n - k)^2)) (N_0 = N_1 cancels), averaged over the particles' own n."""
    from scipy.stats import binom
    n = cKDTree(np.c_[x, y]).query_ball_point(np.c_[x, y], L, return_length=True)
    total = 0.0
    for nn, count in zip(*np.unique(n, return_counts=True)):
        k = np.arange(nn + 1)
        dot = nn / (math.sqrt(2) * np.sqrt(k ** 2 + (nn - k) ** 2))
        total += count * np.sum(binom.pmf(k, nn, 0.5) * (dot - 1 / math.sqrt(2)) / (1 - 1 / math.sqrt(2)))
    return total / n.size


def test_ceiling_is_what_a_perfectly_mixed_colouring_reads():
    """M_ceil of a segregated colouring is the mean M of the same colours shuffled: 1 once a disc spans the domain,
    0 when it holds the particle alone, and in between short of 1 by the binomial noise of a random colouring
    (the shortfall of the test above), whatever the colouring's arrangement; the same seed gives the same value."""
    x, y, dp = lattice(120)
    block = (x > 0).astype(int)
    lengths = [0.4 * dp, 3 * dp, 6 * dp, 3.0]
    ceil = mixing_ceiling(x, y, block, lengths, seed=7)
    assert ceil[0] == pytest.approx(0.0, abs=1e-14) and ceil[-1] == pytest.approx(1.0, abs=1e-12)
    assert 1 - ceil[1] == pytest.approx(1 - exact_random_mean(x, y, 3 * dp), rel=0.12)  # seed scatter ~5 %
    assert 0 < ceil[1] < ceil[2] < 1  # a larger disc samples the global ratio better
    np.testing.assert_array_equal(ceil, mixing_ceiling(x, y, block, lengths, seed=7))
    stripes = np.floor((x + 1) / dp).astype(int) % 2  # another arrangement of the same counts
    np.testing.assert_allclose(mixing_ceiling(x, y, stripes, lengths[1:3], seed=8), ceil[1:3], atol=0.01)


def test_headroom_used_runs_from_the_start_to_the_ceiling():
    m0, ceil = np.array([0.1, 0.2, 0.3]), np.array([0.5, 0.2, 0.9])
    m = np.array([m0, [0.3, 0.2, 0.6], ceil])
    h = headroom_used(m, m0, ceil)
    np.testing.assert_allclose(h[0], [0.0, np.nan, 0.0])
    np.testing.assert_allclose(h[1, [0, 2]], [0.5, 0.5])
    np.testing.assert_allclose(h[2, [0, 2]], [1.0, 1.0])
    assert np.isnan(h[:, 1]).all()  # no room to rise at this L: nothing to judge


def test_resolved_lengths_start_at_the_factor():
    dp = 0.8
    np.testing.assert_array_equal(resolved_lengths([1.19, 1.2, 1.21, 0.5], dp, 1.5), [False, True, True, False])


# ---- Danckwerts' intensity of segregation (beyond the thesis), on the same discs as M
def test_segregation_is_one_for_separate_colours_and_zero_when_a_disc_spans_the_domain():
    x, y, dp = lattice(40)
    far = np.where(x > 0, x + 10.0, x)   # the two halves 10 apart: a disc of radius < 10 holds one colour
    colour = (x > 0).astype(int)
    assert intensity_of_segregation(far, y, colour, 5 * dp) == pytest.approx(1.0, abs=1e-14)
    assert intensity_of_segregation(x, y, colour, 3.0) == pytest.approx(0.0, abs=1e-14)   # diagonal 2 sqrt 2 < 3
    three = np.floor((x + 1) * 1.5).astype(int)   # three bands: still 1 at a scale below the band width
    assert intensity_of_segregation(x, y, three, 0.4 * dp) == pytest.approx(1.0, abs=1e-14)


def test_segregation_of_a_random_colouring_is_one_over_the_disc_count():
    """Colours drawn independently with probabilities p_i: a disc of n particles (itself included) has local
    fractions with variance p_i (1 - p_i) / n, so I = <1/n> for any number of colours. Within 10 %."""
    x, y, dp = lattice(120)
    tree = cKDTree(np.c_[x, y])
    rng = np.random.default_rng(3)
    for colour in (rng.integers(0, 2, x.size), rng.choice(3, x.size, p=[0.2, 0.3, 0.5])):
        for L in (2 * dp, 5 * dp):
            n = tree.query_ball_point(np.c_[x, y], L, return_length=True)
            assert intensity_of_segregation(x, y, colour, L) == pytest.approx(np.mean(1.0 / n), rel=0.1)


def test_two_colour_segregation_is_the_textbook_variance_ratio():
    """Two colours: I = <(c - cbar)^2> / (cbar (1 - cbar)) with c the fraction of colour 1 in each disc, counted
    here by brute-force distances; M from the same pass equals mean_mixing."""
    rng = np.random.default_rng(8)
    x, y = rng.uniform(0, 1, 400), rng.uniform(0, 1, 400)
    colour = (x + 0.3 * y > 0.6).astype(int)
    L = 0.13
    inside = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :]) <= L
    c = (inside * colour[None, :]).sum(axis=1) / inside.sum(axis=1)
    cbar = colour.mean()
    expected = np.mean((c - cbar) ** 2) / (cbar * (1 - cbar))
    assert intensity_of_segregation(x, y, colour, L) == pytest.approx(expected, rel=1e-12)
    both = mixing_and_segregation(x, y, colour, [L, 0.3])
    np.testing.assert_allclose(both[0], mean_mixing(x, y, colour, [L, 0.3]), rtol=1e-14)
    assert both[1, 0] == pytest.approx(expected, rel=1e-12) and both[1, 1] < both[1, 0]


def test_segregation_removed_runs_from_the_start_to_the_floor():
    i0, floor = np.array([0.9, 0.5]), np.array([0.1, 0.5])
    r = segregation_removed(np.array([i0, [0.5, 0.5], floor]), i0, floor)
    np.testing.assert_allclose(r[:, 0], [0.0, 0.5, 1.0])
    assert np.isnan(r[:, 1]).all()   # no room to fall at this L
