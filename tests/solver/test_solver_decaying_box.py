"""decaying_box (Robinson 2009, Sections 5.1-5.2): the random Chebyshev initial field, its projection onto a
divergence-free field, the no-slip walls, normalisation, reproducibility, and a few steps of the scene."""
import numpy as np
import pytest
from numpy.polynomial import chebyshev

import solver
from solver.scenes import decaying_box as db
from solver.scenes import load_scene


def _setup(**kw):
    _, p = load_scene("decaying_box", kw)
    return db.build(p)


def _rms(a):
    return float(np.sqrt(np.mean(np.square(a))))


def _corner_divergence(u, v, n, dp, inner=0.8):
    """Compact 2x2-cell divergence at the lattice corners (not the projection's 2 dp stencil: it also sees
    checkerboard noise), over the corners with |x|, |y| < inner."""
    U, V = u.reshape(n, n), v.reshape(n, n)
    c = ((U[1:, 1:] + U[1:, :-1] - U[:-1, 1:] - U[:-1, :-1])
         + (V[1:, 1:] + V[:-1, 1:] - V[1:, :-1] - V[:-1, :-1])) / (2 * dp)
    xc = np.abs(-1.0 + np.arange(1, n) * dp)
    return c[(xc[:, None] < inner) & (xc[None, :] < inner)]


@pytest.mark.parametrize("projection", ["taper", "neumann"])
def test_projected_field_is_discretely_divergence_free(projection):
    n, dp = 40, 2.0 / 40
    _, _, u0, v0 = db.initial_velocity(n, 65, 3, "none")
    _, _, u, v = db.initial_velocity(n, 65, 3, projection)
    before = np.abs(db.divergence(u0, v0, n, dp)).max()
    after = np.abs(db.divergence(u, v, n, dp)).max()
    assert before > 1.0
    assert after < 1e-11 * before, (before, after)


@pytest.mark.parametrize("projection", ["taper", "neumann"])
def test_independent_divergence_estimate_converges_at_second_order(projection):
    """A smooth field (modes = 8) on n = 32, 64, 128: the compact corner divergence of the projected field
    falls by >= 3 per doubling (second order) and is < 1 % of the unprojected field's at n = 128."""
    est = {}
    for n in (32, 64, 128):
        dp = 2.0 / n
        _, _, u, v = db.initial_velocity(n, 8, 1, projection)
        est[n] = _rms(_corner_divergence(u, v, n, dp))
    _, _, u0, v0 = db.initial_velocity(128, 8, 1, "none")
    raw = _rms(_corner_divergence(u0, v0, 128, 2.0 / 128))
    assert est[32] / est[64] > 3.0 and est[64] / est[128] > 3.0, est
    assert est[128] < 0.01 * raw, (est, raw)


def test_walls_at_rest_and_quiet_start():
    """Wall particles carry zero velocity; with the default projection the speed on the first fluid row
    is small (RMS 0.10 at n = 100, 0.027 at n = 200, for U_rms = 1) and falls ~ quadratically with n, whereas the plain
    Neumann projection leaves an O(1) slip there (which is why taper is the default)."""
    first = {}
    for n in (50, 100, 200):
        s = _setup(n=n)
        w = s.kind == 1
        assert w.sum() == (n + 8) ** 2 - n * n
        assert np.all(s.u[w] == 0) and np.all(s.v[w] == 0)
        f = s.kind == 0
        row = f & ((np.abs(s.x) > 1 - s.dp) | (np.abs(s.y) > 1 - s.dp))
        assert row.sum() == 4 * n - 4
        first[n] = _rms(np.hypot(s.u[row], s.v[row]))
    assert first[100] < 0.15 and first[200] < 0.04, first
    assert first[50] / first[100] > 2.5 and first[100] / first[200] > 2.5, first
    s = _setup(n=100, projection="neumann")
    f = s.kind == 0
    row = f & ((np.abs(s.x) > 1 - s.dp) | (np.abs(s.y) > 1 - s.dp))
    assert _rms(np.hypot(s.u[row], s.v[row])) > 2.5 * first[100]
    # ... and away from the walls both projections agree (f f = 1 there)
    t = _setup(n=100)
    inner = f & (np.abs(s.x) < 0.6) & (np.abs(s.y) < 0.6)
    corr = np.sum(s.u[inner] * t.u[inner] + s.v[inner] * t.v[inner]) / np.sqrt(
        np.sum(s.u[inner] ** 2 + s.v[inner] ** 2) * np.sum(t.u[inner] ** 2 + t.v[inner] ** 2))
    assert corr > 0.98, corr


@pytest.mark.parametrize("projection", ["taper", "neumann"])
def test_rms_speed_and_initial_energy(projection):
    s = _setup(n=60, seed=5, projection=projection)
    f = s.kind == 0
    assert f.sum() == 3600
    assert np.sqrt(np.mean(s.u[f] ** 2 + s.v[f] ** 2)) == pytest.approx(1.0, abs=1e-12)
    e0 = 0.5 * np.sum(s.m * (s.u ** 2 + s.v ** 2))  # whole box, walls included (at rest)
    assert e0 == pytest.approx(2000.0, rel=1e-9)
    assert np.sum(s.m[f]) == pytest.approx(4000.0, rel=1e-12)  # rho = 1000 on the area 4
    assert s.velocity_scale == pytest.approx(np.sqrt(np.max(s.u[f] ** 2 + s.v[f] ** 2)), rel=1e-15)
    assert s.velocity_scale > 1.5  # max > rms for a random field
    assert s.nu == pytest.approx(1.0 / 1500.0)


def test_seed_reproducibility():
    a, b, c = _setup(n=30, seed=7), _setup(n=30, seed=7), _setup(n=30, seed=8)
    for k in ("x", "y", "u", "v", "rho", "m", "kind", "group"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k))
    assert np.abs(a.u - c.u).max() > 0.1 and np.abs(a.v - c.v).max() > 0.1
    # the documented draw order: default_rng(seed).standard_normal((2, M+1, M+1)) * sqrt(sigma)
    C = db.draw_coefficients(65, np.random.default_rng(7))
    z = np.random.default_rng(7).standard_normal((2, 66, 66))
    np.testing.assert_array_equal(C, z * np.sqrt(db.sigma(65)))


def test_coefficient_variance_follows_5_2_2():
    modes, samples = 20, 4000
    rng = np.random.default_rng(123)
    C = np.stack([db.draw_coefficients(modes, rng) for _ in range(samples)])  # (samples, 2, M+1, M+1)
    k = np.arange(modes + 1.0)
    s = k / (1 + (k / 8) ** 4)
    sig = np.outer(s, s)
    assert sig[8, 8] == pytest.approx(16.0) and db.sigma(modes)[8, 8] == pytest.approx(16.0)
    np.testing.assert_allclose(db.sigma(modes), sig, rtol=1e-14)
    assert np.all(C[:, :, 0, :] == 0) and np.all(C[:, :, :, 0] == 0)  # sigma_0m = sigma_n0 = 0
    var = C[:, :, 1:, 1:].var(axis=0) / sig[1:, 1:]
    mean = C[:, :, 1:, 1:].mean(axis=0) / np.sqrt(sig[1:, 1:])
    # 800 estimates, each with standard error sqrt(2 / samples) = 0.022 (variance) and 0.016 (mean)
    assert np.abs(var - 1).max() < 0.1, np.abs(var - 1).max()
    assert np.abs(mean).max() < 0.075
    assert abs(var.mean() - 1) < 0.01


def test_series_matches_numpy_chebval():
    rng = np.random.default_rng(0)
    C = rng.standard_normal((66, 66))
    x, y = rng.uniform(-1, 1, 500), rng.uniform(-1, 1, 500)
    np.testing.assert_allclose(db.chebyshev_points(x, y, C), chebyshev.chebval2d(x, y, C), rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(db.chebyshev_grid(x[:40], y[:30], C), chebyshev.chebgrid2d(x[:40], y[:30], C),
                               rtol=1e-10, atol=1e-10)
    # T_n(x) = cos(n arccos x) of (5.2.1)
    n = np.arange(66)
    direct = np.cos(np.outer(np.arccos(x), n)) @ C @ np.cos(np.outer(n, np.arccos(y)))
    np.testing.assert_allclose(np.diag(direct), db.chebyshev_points(x, y, C), rtol=1e-9, atol=1e-9)
    assert db.taper(np.array([1.0, -1.0]))[0] == 0 and db.taper(np.array([0.0]))[0] == pytest.approx(1 - np.exp(-100))


def test_scene_runs_a_few_steps_and_conserves_mass():
    thesis = solver.build("decaying_box", {"n": 24, "t_end": 0.05, "method": "thesis"}).params
    assert thesis["kernel"] == "cubic_spline" and thesis["viscosity"] == "monaghan_signal"
    assert thesis["shifting"] == 0.0 and thesis["mean_density"] == "free"
    sim = solver.build("decaying_box", {"n": 24, "t_end": 0.05})  # the sphmix preset (decaying_box.PRESETS)
    assert sim.params["kernel"] == "wendland_c2" and sim.params["viscosity"] == "morris"
    assert sim.params["shifting"] == 17.0 and sim.params["mean_density"] == "free"
    assert sim.params["shift_density"] == "mean" and sim.params["shift_velocity"] == "keep"
    assert sim.params["density"] == "continuity" and sim.params["h_over_dp"] == 1.95
    assert sim.c_fluid == pytest.approx(10.0 * sim.U)
    p0 = sim.particles()
    d0 = sim.diagnostics()
    m0 = float(np.sum(sim.m[:sim.n_real]))
    assert d0["kinetic_energy"] == pytest.approx(2000.0, rel=1e-9)
    sim.advance(20)
    p1 = sim.particles()
    d1 = sim.diagnostics()
    np.testing.assert_array_equal(p0["id"], p1["id"])
    np.testing.assert_array_equal(p0["kind"], p1["kind"])
    f = p1["kind"] == 0
    assert f.sum() == 24 * 24
    assert np.all(np.abs(p1["x"][f]) < 1) and np.all(np.abs(p1["y"][f]) < 1)
    w = ~f
    np.testing.assert_array_equal(p0["x"][w], p1["x"][w])  # walls stay put
    assert float(np.sum(sim.m[:sim.n_real])) == m0 == pytest.approx(1000.0 * (2 / 24) ** 2 * 32 ** 2)
    assert abs(d1["mean_density"] / 1000.0 - 1) < 0.01  # continuity density: the walls compress a little
    assert d1["max_density_error"] < sim.params["density_bound"]
    assert 0 < d1["kinetic_energy"] < d0["kinetic_energy"] * 1.001


def test_cli_lists_the_keys(cli):
    r = cli("scenes", "decaying_box")
    assert r.returncode == 0, r.stderr
    for key in ("n ", "re ", "modes", "projection", "seed", "h_over_dp", "sound_speed", "t_end", "wall_layers"):
        assert key in r.stdout, key
    assert "|v|max" in r.stdout
    assert "decaying_box" in cli("scenes").stdout


@pytest.mark.parametrize("key,value,word", [("n", 4, "n"), ("modes", 0, "modes"), ("projection", "x", "projection"),
                                            ("re", 0, "re")])
def test_bad_keys_are_one_line_input_errors(key, value, word):
    with pytest.raises(solver.InputError) as e:
        solver.build("decaying_box", {key: value})
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith(word)
