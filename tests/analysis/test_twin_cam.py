"""The chapter-3 summary's measures on cases with known answers: the blob mismatch of a shifted lattice is the
shift, a saturating curve has stopped rising and a linear one has not, the colourings split where they say, the
inner region's exchange and residence of flows that keep, release or swap its particles."""
import math

import numpy as np
import pytest

from analysis import twin_cam as tw
from solver.scenes import twin_cam as geometry
from solver.scenes.params import resolve


def test_blob_mismatch_of_a_shifted_lattice_is_the_shift():
    g = np.arange(0.0, 10.0, 1.0)
    X, Y = np.meshgrid(g, g)
    x, y = X.ravel(), Y.ravel()
    assert tw.blob_mismatch(x, y, x, y) == 0.0
    for s in (0.1, 0.3):  # below half a spacing the nearest particle is the shifted twin
        assert tw.blob_mismatch(x, y, x + s, y) == pytest.approx(s, rel=1e-12)
    assert np.isnan(tw.blob_mismatch(x[:0], y[:0], x, y))


def test_still_rising_tells_a_plateau_from_a_ramp():
    t = np.linspace(0.0, 100.0, 101)
    assert not tw.still_rising(t, 1.0 - np.exp(-t / 8.0))
    assert tw.still_rising(t, 0.01 * t)
    assert tw.still_rising(t, 1.0 - np.exp(-t / 60.0))  # far from its plateau at t = 100


def test_a_slow_rise_plateaus_later_the_longer_it_is_watched():
    """1 - exp(-t/tau) makes 95 % of its rise at tau ln 20 only when watched well past it; over a window too
    short it still rises (no plateau), and a window ending at W < tau ln 20 cannot put the plateau after W."""
    tau = 300.0
    t = np.arange(0.0, 5000.0 + 1e-9, 10.0)
    m = 1.0 - np.exp(-t / tau)
    curves = m[None, :, None]                      # (colouring, time, length)
    import xarray as xr
    out = tw._plateaus(xr.Dataset(), t, curves, 0.95)
    w = list(out["plateau_window"].values)
    assert w == [400.0, 1000.0, 2000.0, 5000.0]
    got = out["plateau_window_time"].values[0, :, 0]
    assert np.isnan(got[0]) and np.isnan(got[1])   # over 0-400 and 0-1000 s it is still rising
    assert got[-1] == pytest.approx(tau * math.log(20.0), rel=0.01)
    assert out["plateau_time"].values[0, 0] == pytest.approx(got[-1])
    assert got[-1] - 1e-9 >= got[2] > 800.0       # the longer the window, the later (or same) the plateau
    rise = out["rise_by_window"].values[0, :, 0]          # 1 - exp(-W/tau) over the rise to max(m)
    assert rise == pytest.approx((1.0 - np.exp(-np.array(w) / tau)) / m.max(), rel=1e-12)
    short = tw._plateaus(xr.Dataset(), t[t <= 700.0], curves[:, t <= 700.0], 0.95)
    assert list(short["plateau_window"].values) == [400.0, 700.0]


def test_colourings_split_where_they_say():
    p = resolve("twin_cam", geometry.PARAMS, {"boundary": "layers", "n_across": 60})
    x, y = geometry.fluid_lattice(p, p["width"] / 60)
    spec = {"blob_centre": [60.0, 42.0], "blob_radius": 8.0, "rectangle": [53.0, 34.0, 67.0, 50.0],
            "inner_radius": 20.0}
    col = tw.colour_fields(x, y, p, spec)
    assert np.array_equal(col["chambers"] == 1, x >= 60.0)
    assert np.array_equal(col["blob"] == 1, np.hypot(x - 60.0, y - 42.0) < 8.0)
    c = geometry.barrel_centres(p["width"], p["barrel_radius"])
    near = np.minimum(np.hypot(x - c[0, 0], y - c[0, 1]), np.hypot(x - c[1, 0], y - c[1, 1]))
    assert np.array_equal(col["inner"] == 1, near < 20.0)
    # the inner region lies outside the cams: between their flat sides (14 mm from the centre) and 20 mm
    assert np.all(near[col["inner"] == 1] > 14.0 - 1e-9)


def test_cams_drawn_where_the_solver_turns_them():
    p = resolve("twin_cam", geometry.PARAMS, {"boundary": "layers", "spin_up": 4.0})
    om = geometry.cam_omegas(p)[0]
    v0 = tw.cam_vertices(p, 0.0)[0]
    v1 = tw.cam_vertices(p, 60.0)[0]
    c = geometry.barrel_centres(p["width"], p["barrel_radius"])[0]
    a0 = np.arctan2(v0[0, 1] - c[1], v0[0, 0] - c[0])
    a1 = np.arctan2(v1[0, 1] - c[1], v1[0, 0] - c[0])
    assert np.angle(np.exp(1j * (a1 - a0))) == pytest.approx(np.angle(np.exp(1j * om * (60.0 - 2.0))), abs=1e-12)


def test_ridge_variants_change_one_setting_at_a_time():
    spec = {"ridge_quantile": 0.8, "smooth": 0.75, "grid": 0.5, "horizon": 120,
            "persistence": {"ridge_quantile": [0.75, 0.8, 0.85], "smooth": [1.0], "grid": []}}
    got = tw.ridge_variants(spec)
    assert [(v["ridge_quantile"], v["smooth"], v["grid"]) for v in got] == [(0.75, 0.75, 0.5), (0.85, 0.75, 0.5),
                                                                         (0.8, 1.0, 0.5)]
    assert tw.ridge_variants({**spec, "persistence": {}}) == []


def test_a_crossing_persists_only_where_every_variant_crosses_near_it():
    nominal = [(0.0, 0.0), (10.0, 0.0), (20.0, 5.0)]
    variants = [[(0.4, -0.3), (10.0, 2.5), (30.0, 0.0)],     # near the 1st; the 2nd 2.5 away; not the 3rd
                [(-0.2, 0.1), (9.0, 0.0)]]
    assert tw.persistent_crossings(nominal, variants, tolerance=1.0).tolist() == [True, False, False]
    assert tw.persistent_crossings(nominal, variants, tolerance=3.0).tolist() == [True, True, False]
    assert tw.persistent_crossings(nominal, [[]], tolerance=3.0).tolist() == [False, False, False]
    assert tw.persistent_crossings(nominal, [], tolerance=3.0).tolist() == [True, True, True]


def _inner_params():
    return {"width": 120.0, "barrel_radius": 33.76, "rpm": 0.5, "spin_up": 4.0}


def test_inner_exchange_of_a_rigid_turn_and_of_a_known_exit():
    """Particles turning rigidly about a cam centre never leave (survival 1, no exchange); particles carried out
    radially at a known snapshot leave then (survival drops there; the half-life is that time); a flow that swaps
    the inside and the outside every period exchanges everything."""
    p = _inner_params()
    (cx, cy), _ = tw.geometry.barrel_centres(p["width"], p["barrel_radius"])
    st = np.arange(0.0, 121.0, 10.0)
    r = np.linspace(3.0, 31.0, 15)            # 20 mm region: 3 ... 19 inside, 21 ... 31 outside (none on the edge)
    phase = 0.3 * st[:, None]
    X, Y = cx + r * np.cos(phase), cy + r * np.sin(phase)
    ex = tw.inner_exchange(st, X, Y, p, 20.0)
    np.testing.assert_allclose(ex["survival"], 1.0)
    np.testing.assert_allclose(ex["exchange"], 0.0)
    assert ex["residence"] == pytest.approx(120.0) and np.isnan(ex["half_life"])
    # the two innermost stay; the rest of the inside is carried out (away from the other cam) at t = 50
    leave = (st[:, None] >= 50.0) & (r[None, :] > 6.0) & (r[None, :] < 20.0)
    x_t = np.where(leave, cx - (r[None, :] + 25.0), cx + r[None, :])
    ex = tw.inner_exchange(st, x_t, np.full_like(x_t, cy), p, 20.0)
    stay = np.sum(r < 6.0) / np.sum(r < 20.0)
    np.testing.assert_allclose(ex["survival"], np.where(st >= 50.0, stay, 1.0))
    assert ex["half_life"] == 50.0
    assert ex["residence"] == pytest.approx(45.0 + 75.0 * stay)   # trapezoid: 40 s at 1, the drop, 70 s at stay
    # a swap every 40 s period: what is inside at t is outside at t + 40
    swap = (np.floor(st / 40.0) % 2).astype(bool)[:, None]
    r = np.linspace(1.0, 39.0, 20)            # 40 - r maps the 10 inside onto the 10 outside and back
    r_s = np.where(swap, 40.0 - r[None, :], r[None, :])
    ex = tw.inner_exchange(st, cx - r_s, np.full_like(r_s, cy), p, 20.0)   # away from the other cam
    assert ex["exchange"].size == st[(st >= 4.0) & (st + 40.0 <= st[-1])].size
    np.testing.assert_allclose(ex["exchange"], 1.0)


def test_ftle_growth_of_a_uniform_stretch_is_linear_in_the_horizon():
    """x -> (x e^(aT), y e^(-aT)): the least-squares map of any neighbourhood is exact, so sigma = a everywhere and
    the log-stretch sigma T grows as a T at every horizon; the histograms put all the mass at a."""
    import xarray as xr

    a = 0.05
    g = np.arange(0.0, 30.0, 1.0)
    x0, y0 = (v.ravel() for v in np.meshgrid(g, g))
    st = np.array([0.0, 10.0, 20.0, 40.0])
    X = np.array([x0 * np.exp(a * t) for t in st])
    Y = np.array([y0 * np.exp(-a * t) for t in st])
    out = tw._ftle_growth(xr.Dataset(), st, X, Y, 2.5, [10, 20, 40, 80])   # 80: no snapshot, left out
    np.testing.assert_allclose(out["growth_horizon"].values, [10, 20, 40])
    np.testing.assert_allclose(out["ftle_stretch_median"].values, a * np.array([10, 20, 40]), rtol=1e-6)
    np.testing.assert_allclose(out["ftle_stretch_q90"].values, a * np.array([10, 20, 40]), rtol=1e-6)
    peak = out["ftle_bin"].values[np.argmax(out["ftle_hist"].values, axis=1)]
    np.testing.assert_allclose(peak, a, atol=out["ftle_bin"].values[1] - out["ftle_bin"].values[0])


def test_pair_spread_separates_a_random_walk_from_shear():
    """A lattice sheared as x + g y t, with every particle also on its own random walk of diffusivity D: pairs
    side by side separate as <d^2 - d0^2> = 8 D t + (g^2 <dy0^2>) t^2, and the fit returns D (within the sampling
    noise of 2000 pairs) and the shear term; without the walk, D is 0."""
    rng = np.random.default_rng(4)
    g = np.arange(0.0, 60.0, 1.0)
    x0, y0 = (v.ravel() for v in np.meshgrid(g, g))
    st = np.arange(0.0, 101.0, 10.0)
    shear, D = 0.01, 0.002
    steps = rng.normal(0.0, math.sqrt(2 * D * 10.0), (st.size - 1, 2, x0.size))
    walk = np.concatenate([np.zeros((1, 2, x0.size)), np.cumsum(steps, axis=0)])
    X = x0 + shear * y0 * st[:, None] + walk[:, 0]
    Y = y0 + 0 * st[:, None] + walk[:, 1]
    sigma = np.zeros(x0.size)   # a flow that does not stretch anywhere: every pair is calm
    out = tw.pair_spread(st, X, Y, sigma, 1.0, quantile=1.0, reach=1.01)
    assert out["count"] == 2 * 60 * 59   # the lattice's horizontal and vertical neighbours
    assert out["D"] == pytest.approx(D, rel=0.1)
    # vertical pairs (dy0 = 1) shear apart by g t, horizontal ones not: <dy0^2> = 1/2
    assert out["shear"] == pytest.approx(0.5 * shear ** 2, rel=0.2)
    still = tw.pair_spread(st, x0 + shear * y0 * st[:, None], np.broadcast_to(y0, X.shape), sigma, 1.0, 1.0, 1.01)
    assert abs(still["D"]) < 1e-12 and still["shear"] == pytest.approx(0.5 * shear ** 2, rel=1e-9)


def test_inner_radius_is_the_median_distance_to_the_nearest_stable_ridge():
    p = resolve("twin_cam", geometry.PARAMS, {"boundary": "layers", "n_across": 60})
    c = geometry.barrel_centres(p["width"], p["barrel_radius"])
    a = np.linspace(0.0, 2.0 * math.pi, 400, endpoint=False)

    def circle(k, r, part=slice(None)):
        return np.column_stack([c[k, 0] + r * np.cos(a[part]), c[k, 1] + r * np.sin(a[part])])
    # a ring of radius 22 mm about each cam, and an outer ring that is never the nearest, cut to its own barrel
    lines = [circle(0, 22.0), circle(1, 22.0), circle(0, 30.0), circle(1, 30.0)]
    lines = [ln[(ln[:, 0] < 60.0) == (k % 2 == 0)] for k, ln in enumerate(lines)]
    spec = {"inner_radius": 20.0}
    r = tw.inner_radius_of(spec, lines, p)
    assert r["inner_source"] == "ridges" and r["inner_radius"] == pytest.approx(22.0, abs=1e-9)
    assert r["inner_radius_q25"] == pytest.approx(22.0, abs=1e-9) and r["inner_sectors"] == 72
    # half of each ring at 18 mm, half at 26: the median over the sectors lies between, the quartiles at the two
    half = [circle(k, rr, part) for k in (0, 1) for rr, part in ((18.0, slice(0, 200)), (26.0, slice(200, 400)))]
    half = [ln[(ln[:, 0] < 60.0) == (k < 2)] for k, ln in enumerate(half)]
    r = tw.inner_radius_of(spec, half, p)
    assert r["inner_radius_q25"] == pytest.approx(18.0, abs=1e-9)
    assert r["inner_radius_q75"] == pytest.approx(26.0, abs=1e-9)
    assert 18.0 <= r["inner_radius"] <= 26.0
    # no ridges (a run shorter than the FTLE horizon) or inner_from key: the key, named as such
    for lines_, spec_ in (([], spec), (lines, {**spec, "inner_from": "key"})):
        r = tw.inner_radius_of(spec_, lines_, p)
        assert r["inner_source"] == "key" and r["inner_radius"] == 20.0
