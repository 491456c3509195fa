"""Clumping measures (analysis.clumping) on particle sets with known answers: a lattice has no close pairs and
no pairs below one spacing, pairs planted 0.1 dp apart give exactly their share, uncorrelated positions have
R_rho ~ 1."""
import numpy as np
import pytest

from analysis.clumping import clumping_measure, nearest_neighbour_distances, radial_density


def square_lattice(n, dp=None):
    dp = 1.0 / n if dp is None else dp
    g = (np.arange(n) + 0.5) * dp
    X, Y = np.meshgrid(g, g, indexing="ij")
    return X.ravel(), Y.ravel(), dp


def test_lattice_is_not_clumped():
    x, y, dp = square_lattice(20)
    m = clumping_measure(x, y, dp, 1.95 * dp, box=(1.0, 1.0))
    assert m["close_fraction"] == 0.0 and m["n_close"] == 0
    assert m["min_nn_dp"] == pytest.approx(1.0) and m["mean_nn_dp"] == pytest.approx(1.0)
    assert m["R_close"] == 0.0
    # periodic: the particles on the edges have their nearest neighbour across the boundary, one dp away
    np.testing.assert_allclose(nearest_neighbour_distances(x, y, box=(1.0, 1.0)), dp)


def test_pairs_at_a_tenth_of_a_spacing_are_counted():
    x, y, dp = square_lattice(20)
    k = 37  # plant a partner 0.1 dp to the right of every 10th particle
    idx = np.arange(0, x.size, 10)[:k]
    xs = np.concatenate([x, x[idx] + 0.1 * dp])
    ys = np.concatenate([y, y[idx]])
    m = clumping_measure(xs, ys, dp, 1.95 * dp, close=0.5, box=(1.0, 1.0))
    assert m["n_close"] == 2 * k and m["n_particles"] == x.size + k
    assert m["close_fraction"] == pytest.approx(2 * k / (x.size + k))
    assert m["min_nn_dp"] == pytest.approx(0.1)
    assert m["R_close"] > 0
    # a larger close distance than the lattice spacing counts everyone
    assert clumping_measure(xs, ys, dp, 1.95 * dp, close=1.01, box=(1.0, 1.0))["close_fraction"] == 1.0


def test_box_with_an_offset_origin():
    x, y, dp = square_lattice(10)
    m = clumping_measure(x - 1.0, y + 3.0, dp, 1.95 * dp, box=(1.0, 1.0), origin=(-1.0, 3.0))
    assert m["close_fraction"] == 0.0 and m["min_nn_dp"] == pytest.approx(1.0)


def test_radial_density_of_a_lattice_and_of_random_points():
    x, y, dp = square_lattice(30)
    h = 1.95 * dp
    edges, R = radial_density(x, y, h, bins=20, box=(1.0, 1.0))
    q = 0.5 * (edges[1:] + edges[:-1])
    assert np.all(R[q * h < 0.9 * dp] == 0.0)  # nothing closer than one spacing
    assert R.max() > 1.5  # the first shell is a spike
    rng = np.random.default_rng(3)
    xr, yr = rng.uniform(0, 1, 20000), rng.uniform(0, 1, 20000)
    edges, R = radial_density(xr, yr, 0.02, bins=10, box=(1.0, 1.0))
    np.testing.assert_allclose(R, 1.0, atol=0.15)
    m = clumping_measure(xr, yr, 1 / np.sqrt(20000), 0.02, box=(1.0, 1.0))
    assert m["R_close"] == pytest.approx(1.0, abs=0.15)
    # Poisson points: P(nearest neighbour < r) = 1 - exp(-pi n r^2), r = 0.5 dp, n dp^2 = 1
    assert m["close_fraction"] == pytest.approx(1 - np.exp(-np.pi * 0.25), abs=0.02)


def test_run_clumping_reads_the_final_snapshot_of_a_periodic_run(make_ds):
    n = 10
    g = (np.arange(n) + 0.5) / n
    X, Y = np.meshgrid(g, g, indexing="ij")
    x0, y0 = X.ravel(), Y.ravel()
    x1 = x0.copy()
    moved = ((np.arange(x0.size) // n) % 2 == 0) & ((np.arange(x0.size) % n) % 2 == 0) & (np.arange(x0.size) % n < 8)
    x1[moved] += 0.08  # 20 particles moved to 0.2 dp from their +x neighbour (which stays)
    ds = make_ds("taylor_green", {"nx": n}, np.stack([x0, x1]), np.stack([y0, y0]), 0 * x0, 0 * x0,
                 np.zeros(x0.size), [0.0, 1.0],
                 attrs={"dp": 0.1, "h": 0.195, "periodic_x": 1, "periodic_y": 1})
    from analysis.clumping import run_clumping

    summary, fields = run_clumping(ds)
    assert summary["time"] == 1.0 and summary["n_close"] == 2 * 20 and summary["close_fraction"] == pytest.approx(0.4)
    assert summary["min_nn_dp"] == pytest.approx(0.2)
    assert fields["nn_dp"].shape == (100,) and fields["R_rho"].dims == ("q",)
    first, _ = run_clumping(ds, snapshot=0)
    assert first["close_fraction"] == 0.0


def test_radial_density_sampled_away_from_the_walls_as_fig_7_2():
    """Fig. 7.2's estimator: pairs with both particles 0.25 from the walls of [-1, 1]^2, 90,000 of them drawn
    uniformly. Uniform random points give R = 1 (no wall deficit, because the region is away from the walls); a
    lattice gives nothing below its spacing and its first shell at q = dp/h."""
    rng = np.random.default_rng(4)
    x, y = rng.uniform(-1, 1, (2, 60_000))
    h = 0.02
    edges, R = radial_density(x, y, h, bins=10, region=0.75, n_pairs=90_000, seed=1)
    assert np.allclose(R, 1.0, atol=0.06)
    g = -1 + (np.arange(80) + 0.5) * 0.025
    X, Y = np.meshgrid(g, g, indexing="ij")
    edges, R = radial_density(X.ravel(), Y.ravel(), 1.95 * 0.025, bins=39, region=0.75, n_pairs=5000, seed=0)
    q_first = 1 / 1.95
    assert np.all(R[edges[1:] < 0.95 * q_first] == 0)
    assert R[np.searchsorted(edges, q_first) - 1] > 3
    with pytest.raises(ValueError, match="n_pairs"):
        radial_density(x[:10], y[:10], h, n_pairs=0)


def test_pooled_radial_density_of_random_frames_and_its_counts():
    """Pooling frames of uniform random points keeps R = 1; H counts exactly the pairs drawn."""
    from analysis.clumping import pooled_radial_density

    rng = np.random.default_rng(11)
    frames = [tuple(rng.uniform(-1, 1, (2, 20_000))) for _ in range(3)]
    edges, R, H = pooled_radial_density(frames, 0.02, bins=8, region=0.75, n_pairs=50_000, seed=2)
    assert H.sum() == 50_000 and np.allclose(R, 1.0, atol=0.05)
    # without a sample every pair of every frame counts; one frame alone is radial_density
    counts = [pooled_radial_density([f], 0.02, bins=8, region=0.75)[2] for f in frames]
    assert np.array_equal(pooled_radial_density(frames, 0.02, bins=8, region=0.75)[2], sum(counts))
    assert np.array_equal(pooled_radial_density(frames[:1], 0.02, bins=8, region=0.75)[1],
                          radial_density(*frames[0], 0.02, bins=8, region=0.75)[1])


def test_density_peak_finds_a_known_maximum():
    """A parabola sampled on bins: the vertex is recovered between bin centres; peaks below q_min are ignored."""
    from analysis.clumping import density_peak

    q = np.linspace(0.025, 1.975, 40)
    R = 2.0 - (q - 1.013) ** 2
    R[0] = 9.0  # a spike at q < q_min (no pairs there in a real run) is not the clumping peak
    qp, Rp = density_peak(q, R)
    assert qp == pytest.approx(1.013, abs=1e-9) and Rp == pytest.approx(2.0, abs=1e-9)
    assert np.isnan(density_peak(q, np.full(40, np.nan))[0])


def test_kernel_clumping_summary_of_a_lattice_with_pairs(make_ds):
    """A walled-box run whose last frames are a lattice with every particle paired at 0.2 dp: R_rho has its
    mass below q = 0.25 (none on the plain lattice); the summary reads kernel, q0 and h/dp from the config."""
    from analysis.clumping import kernel_clumping_summary

    n, dp = 40, 0.05
    g = -1 + (np.arange(n) + 0.5) * dp
    X, Y = np.meshgrid(g, g, indexing="ij")
    x0, y0 = X.ravel(), Y.ravel()
    x1 = x0.copy()
    x1[(np.arange(x0.size) // n) % 2 == 1] -= 0.8 * dp  # odd columns moved to 0.2 dp of the even ones
    ds = make_ds("forced_box", {"kernel": "generalised_cubic", "q0": 0.75, "h_over_dp": 1.95, "n": n},
                 np.stack([x0, x1, x1]), np.stack([y0, y0, y0]), 0 * x0, 0 * x0, np.zeros(x0.size),
                 [0.0, 1.0, 2.0], attrs={"dp": dp, "h": 1.95 * dp, "domain_xmin": -1.0, "domain_xmax": 1.0,
                                         "domain_ymin": -1.0, "domain_ymax": 1.0})
    s = kernel_clumping_summary(ds, from_time=1.0, n_pairs=None, bins=39)
    assert s.attrs["frames"] == 2 and s.attrs["kernel"] == "generalised_cubic" and s.attrs["q0"] == 0.75
    assert s.attrs["R_inner"] > 1.0 and s.attrs["nn_close_fraction"] == pytest.approx(1.0)
    lattice = kernel_clumping_summary(ds, from_time=0.0, n_pairs=None, bins=39)  # all three frames pooled
    assert lattice.attrs["frames"] == 3 and lattice.attrs["R_inner"] < s.attrs["R_inner"]
    assert int(s["H"].sum()) == s.attrs["pairs_used"] and s["x"].shape == (n * n,)


def test_sampling_errors_are_poisson_on_the_pair_counts():
    """R / sqrt(count): the peak's bin alone, the inner bins pooled; a bin without pairs has no error."""
    from analysis.clumping import sampling_errors

    qc = np.array([0.1, 0.2, 0.5, 1.0])
    R = np.array([0.5, 0.7, 1.0, 1.4])
    H = np.array([25, 75, 400, 100])
    e = sampling_errors(qc, R, H, 0.98, qc < 0.25)
    assert e["R_peak_se"] == pytest.approx(1.4 / 10.0) and e["R_inner_se"] == pytest.approx(0.6 / 10.0)
    assert np.isnan(sampling_errors(qc, R, np.array([0, 0, 4, 0]), 1.0, qc < 0.25)["R_inner_se"])


def test_block_peaks_give_the_peak_position_its_window_scatter():
    """Frames of jittered lattices: the same spacing in every block puts every block's R_rho peak at dp/h (a small
    scatter); blocks of two spacings (the first half of the window one, the second another) split their peaks,
    and the standard error of the pooled peak grows with the split; one frame has no scatter to give."""
    from analysis.clumping import _standard_error, block_peaks

    rng = np.random.default_rng(5)
    h = 0.05

    def lattice(dp):
        g = np.arange(-0.75, 0.75, dp)
        X, Y = np.meshgrid(g, g, indexing="ij")
        return X.ravel() + rng.normal(0, 0.03 * dp, X.size), Y.ravel() + rng.normal(0, 0.03 * dp, X.size)

    same = [lattice(0.06) for _ in range(8)]   # the nearest ring (4 at dp) is R_rho's highest
    q = block_peaks(same, h, bins=40, region=0.75, n_pairs=40_000)
    assert q.size == 8 and np.allclose(q, 1.2, atol=0.05) and _standard_error(q) < 0.02
    split = [lattice(0.06) for _ in range(4)] + [lattice(0.045) for _ in range(4)]
    q2 = block_peaks(split, h, bins=40, region=0.75, n_pairs=40_000)
    assert np.allclose(q2[:4], 1.2, atol=0.05) and np.allclose(q2[4:], 0.9, atol=0.05)
    assert _standard_error(q2) == pytest.approx(np.std(q2, ddof=1) / np.sqrt(8)) and _standard_error(q2) > 0.04
    assert block_peaks(same[:1], h).size == 0 and np.isnan(_standard_error([]))
