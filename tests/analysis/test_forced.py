"""Chapter-6 diagnostics (analysis.forced_viscosity, forced_statistics, forced_spectra, forced_pairs,
forced_density, forced_summary) on fields with known answers."""
import math

import numpy as np
import pytest
from scipy.special import j0

from analysis.forced_pairs import structure_function
from analysis.forced_spectra import literal_energy_spectrum, peak_wavenumber
from analysis.forced_statistics import mean_std
from analysis.forced_viscosity import effective_viscosity, inverse_cascade_fraction, mean_square_vorticity
from analysis.spectra import energy_spectrum
from analysis.turbulence import vorticity


def test_structure_function_equals_the_pair_loop():
    rng = np.random.default_rng(0)
    x, y, u, v = (rng.uniform(-1, 1, 300) for _ in range(4))
    edges = np.array([0.0, 0.05, 0.1, 0.3, 0.7, 1.5, 3.0])
    s2, n = structure_function(x, y, u, v, edges)
    dx, dy = x[:, None] - x[None], y[:, None] - y[None]
    r = np.hypot(dx, dy)
    d2 = (u[:, None] - u[None]) ** 2 + (v[:, None] - v[None]) ** 2
    iu = np.triu_indices(x.size, 1)
    r, d2 = r[iu], d2[iu]
    for i in range(edges.size - 1):
        sel = (r > edges[i]) & (r <= edges[i + 1])
        assert n[i] == np.count_nonzero(sel)
        assert s2[i] == pytest.approx(d2[sel].mean(), rel=1e-10)


def test_structure_function_of_one_periodic_mode_is_one_minus_j0(square_lattice):
    """u = sin(k y) on the periodic box: S2(r) = 1 - J0(k r) averaged over directions (minimum image)."""
    x, y, _ = square_lattice(96)
    k = 3 * math.pi
    u, v = np.sin(k * y), np.zeros_like(x)
    edges = np.linspace(0.02, 0.6, 12)
    s2, n = structure_function(x, y, u, v, edges, period=(2.0, 2.0))
    rc = 0.5 * (edges[1:] + edges[:-1])
    assert np.all(n > 0)
    assert np.allclose(s2, 1 - j0(k * rc), atol=0.03)


def test_literal_spectrum_peaks_at_twice_the_velocity_wavenumber(square_lattice):
    """Section 6.2.4's transform of 1/2 m v^2: a velocity mode at |k| = 8 gives E(k) its peak at 8 and
    the scalar |v|^2 (= 1/2 + cos(2 k y)/2) its peak at 16: the thesis' k~ = 2 at t = 0.2."""
    x, y, dp = square_lattice(96)
    u = np.cos(8 * math.pi * y)
    v = np.zeros_like(u)
    m, rho = np.full(x.size, 1000 * dp * dp), np.full(x.size, 1000.0)
    k, lit = literal_energy_spectrum(x, y, u, v, m, rho, 30)
    _, e = energy_spectrum(x, y, u, v, m, rho, 30)
    assert peak_wavenumber(e) == 8 and peak_wavenumber(lit) == 16
    assert lit[8] < 1e-8 * lit[16]


def test_effective_viscosity_of_a_newtonian_field_is_its_viscosity(square_lattice):
    """Taylor-Green cell on the periodic box, f_v = nu lap v = -2 k^2 nu v: <f_v . v> = -nu <omega^2>, so (6.4.5)
    with a zero pressure power returns nu, <omega^2> taken from the least-squares vorticity (5.3.1)."""
    x, y, dp = square_lattice(80)
    k, nu = math.pi, 5e-4
    u, v = np.sin(k * x) * np.cos(k * y), -np.cos(k * x) * np.sin(k * y)
    fv = -nu * 2 * k * k * np.mean(u * u + v * v)
    w = vorticity(x, y, u, v, 1.95 * dp, period=(2.0, 2.0), origin=(-1.0, -1.0))
    w2 = mean_square_vorticity(w)
    exact = 2 * k * k * np.mean(u * u + v * v)
    assert 0.95 * exact < w2 < exact  # the least-squares estimate over 2h smooths: biased low (module docstring)
    forcing = 0.3
    total = forcing + fv  # <f.v> = <f_F.v> + <f_v.v> + <f_p.v> with <f_p.v> = 0
    assert effective_viscosity(forcing, total, exact) == pytest.approx(nu, rel=1e-12)
    assert nu < effective_viscosity(forcing, total, w2) < 1.06 * nu  # ... so nu_eff biased high


def test_inverse_cascade_fraction_and_window_statistics():
    assert inverse_cascade_fraction([0.02, 0.04], [0.2, 0.2]) == pytest.approx(0.15)
    assert mean_std([1.0, 3.0]) == (2.0, 1.0)
    assert all(math.isnan(t) for t in mean_std([]))


@pytest.fixture(scope="module")
def forced_run(tmp_path_factory):
    import solver
    import xarray as xr
    from solver.runner import Runner

    out = tmp_path_factory.mktemp("forced") / "run.nc"
    # no shifting, a free mean density: the elastic energy then changes only by the pressure power
    cfg = {"n": 20, "t_end": 1.0, "snapshot_times": [0.2, 0.4, 0.6, 0.8], "diag_every": 2, "shifting": 0.0,
           "mean_density": "free"}
    Runner(solver.build("forced_box", cfg), out, quiet=True).run()
    with xr.open_dataset(out) as ds:
        return ds.load()


def test_run_summary_pressure_power_is_the_elastic_exchange(forced_run):
    """<f_p.v> over the window (what the kinetic-energy change leaves after forcing and viscosity) equals minus the
    elastic energy's rate: the pressure work and the continuity equation's elastic energy are the two halves of
    one exchange (2.9.6), closed up to the ledger's residual."""
    from analysis.forced_summary import run_summary

    s = run_summary(forced_run, window=(0.2, 1.0), cascade_window=(0.2, 1.0))
    t = forced_run["time"].values
    el = forced_run["elastic_energy"].values
    i0, i1 = np.argmin(abs(t - 0.2)), np.argmin(abs(t - 1.0))
    M = forced_run.attrs["fluid_mass"]
    rate = -(el[i1] - el[i0]) / (M * (t[i1] - t[i0]))
    res = (forced_run["energy_residual"].values[i1] - forced_run["energy_residual"].values[i0]) / (M * (t[i1] - t[i0]))
    assert abs(s.attrs["fpv_mean"]) > 10 * abs(res)
    assert s.attrs["fpv_mean"] == pytest.approx(rate, abs=2 * abs(res) + 1e-12)
    assert s.attrs["cascade_r"] == pytest.approx(s.attrs["fv_mean"] / s.attrs["fFv_mean"])
    assert s.attrs["nu_eff_mean"] == pytest.approx((s.attrs["fFv_mean"] - s.attrs["fv_mean"]) / s.attrs["omega2_mean"])


def test_run_summary_layout(forced_run):
    from analysis.forced_summary import run_summary

    s = run_summary(forced_run, window=(0.2, 1.0), spectrum_times=[0.2, 0.8], spectrum_average=0.4,
                    structure_time=0.8, figure_times=[0.4, 1.0, 9.0])
    assert s.sizes["spectrum"] == 2 and s.sizes["k"] == 11 and s.sizes["field"] == 2
    assert list(s["field_time"].values) == [0.4, 1.0]
    assert np.all(np.isfinite(s["spectrum_E_avg"].values)) and s["S2_pairs"].values.sum() > 0
    n_fluid = int(forced_run.attrs["n_fluid"])
    assert s["S2_pairs"].values.sum() <= n_fluid * (n_fluid - 1) / 2
    assert s.attrs["periodic"] == 0 and s.attrs["method"] == "sphmix" and s.attrs["n_side"] == 20
    assert abs(s.attrs["residual_over_forcing"]) < 1e-3


def test_departure_wavenumber_finds_where_a_k_minus_3_range_ends():
    from analysis.forced_spectra import departure_wavenumber

    k = np.arange(60, dtype=float)
    e = np.zeros_like(k)
    e[1:] = k[1:] ** -3.0
    assert np.isnan(departure_wavenumber(e))  # a pure k^-3 never departs
    e2 = e.copy()
    e2[36:] *= 3  # the flattening the thesis sees at k~ = 4.5 (k = 36)
    assert departure_wavenumber(e2) == 36


def test_co_spectrum_shells_sum_to_the_power(square_lattice):
    """Parseval: the viscous co-spectrum's shells sum to sum m a . v (a periodic, band-limited field on a lattice)."""
    from analysis.forced_spectra import co_spectrum

    x, y, dp = square_lattice(64)
    k = 3 * math.pi
    u, v = np.sin(k * x) * np.cos(k * y) + 0.3 * np.cos(math.pi * y), -np.cos(k * x) * np.sin(k * y)
    ax, ay = -2e-3 * u, -2e-3 * v
    m, rho = np.full(x.size, 1000 * dp * dp), np.full(x.size, 1000.0)
    kk, p = co_spectrum(x, y, (ax, ay), (u, v), m, rho, 32)
    assert p.sum() == pytest.approx(np.sum(m * (ax * u + ay * v)), rel=1e-9)
    assert p[1] < 0 and p[5] < 0 and abs(p[3]) < 1e-9 * abs(p).max()  # only in the shells of the modes (1; |(3, 3)| -> 5)


def test_scalar_spectrum_and_pressure_jumps(square_lattice):
    from analysis.forced_pairs import neighbour_pressure_jumps
    from analysis.forced_spectra import power_law_slope, scalar_spectrum

    x, y, dp = square_lattice(48)
    m, rho = np.full(x.size, 1000 * dp * dp), np.full(x.size, 1000.0)
    _, s = scalar_spectrum(x, y, 2000 + 50 * np.cos(5 * math.pi * x), m, rho, 20)
    assert peak_wavenumber(s) == 5 and s[0] < 1e-9 * s[5]  # the mean is removed
    i = np.rint((x + 1) / dp - 0.5).astype(int) + np.rint((y + 1) / dp - 0.5).astype(int)
    p = np.where(i % 2 == 0, 600.0, -600.0)  # a checkerboard: neighbours at dp differ by 1200, at sqrt(2) dp by 0
    q95, above = neighbour_pressure_jumps(x, y, p, dp)
    assert q95 == pytest.approx(1200.0) and above == pytest.approx(0.5, abs=0.02)
    kk = np.arange(1, 40, dtype=float)
    assert power_law_slope(kk, 3 * kk ** -2.5, 2, 30) == pytest.approx(-2.5)


def test_exit_times_of_a_uniform_strain_are_ln_p_over_the_strain_rate(square_lattice):
    """Points carried by the stretching flow u = s x, v = -s y separate as |dr| ~ e^(s t) for pairs along x, so
    lambda = s and the exit time (corrected 6.2.6) is ln p / s at every scale; the thesis' printed form is half."""
    from analysis.forced_pairs import exit_times, sample_pairs

    x0, y0, dp = square_lattice(40)
    s = 2.0
    t = np.linspace(0, 0.5, 101)
    X = x0[None, :] * np.exp(s * t)[:, None]
    Y = y0[None, :] * np.exp(-s * t)[:, None]
    res = exit_times(t, X, Y, dp, n_pairs=4000, region=0.75, seed=1)
    ok = res["pairs"] > 20
    T = res["T_mean"][ok]
    # pairs not aligned with x stretch more slowly at first (their y separation shrinks): T >= ln p / s
    assert np.all(T >= 0.98 * math.log(1.2) / s) and np.nanmin(T) < 1.2 * math.log(1.2) / s
    assert np.allclose(res["T_printed_mean"][ok], 0.5 * T)
    rng = np.random.default_rng(0)
    a, b = sample_pairs(x0, y0, np.array([0.9, 1.3, 2.0, 30.0]) * dp, 50, rng)
    r = np.hypot(x0[a] - x0[b], y0[a] - y0[b]) / dp
    assert np.all(a != b) and np.count_nonzero(r < 1.3) == 50 and np.count_nonzero(r >= 2.0) == 50


def test_exit_times_count_pairs_that_never_separate_as_censored(square_lattice):
    from analysis.forced_pairs import exit_times

    x0, y0, dp = square_lattice(30)
    t = np.linspace(0, 1, 11)
    X, Y = np.repeat(x0[None], t.size, 0), np.repeat(y0[None], t.size, 0)  # a frozen flow
    res = exit_times(t, X, Y, dp, n_pairs=2000)
    assert np.all(res["censored"] == res["pairs"]) and np.all(np.isnan(res["T_mean"]))


def test_longitudinal_structure_function_of_rotation_strain_and_one_mode(square_lattice):
    """dv of a rigid rotation is normal to r: S2_L = 0 while S2 = Omega^2 r^2; a pure strain (a x, -a y) has
    S2_L = a^2 r^2 / 2 and S2 = a^2 r^2; u = sin(k y) on the periodic box has S2_L = (1 - 2 J1(kr)/(kr)) / 2."""
    from scipy.special import j1

    from analysis.forced_pairs import longitudinal_structure_function

    x, y, dp = square_lattice(64)
    edges = dp * np.geomspace(1.0, 40.0, 9)
    rc = np.sqrt(edges[1:] * edges[:-1])
    sl, sf, n = longitudinal_structure_function(x, y, -0.7 * y, 0.7 * x, edges, per_bin=4000)
    assert np.all(n > 300)
    assert np.max(np.abs(sl)) < 1e-20 and np.allclose(sf, (0.7 * rc) ** 2, rtol=0.25)
    rng = np.random.default_rng(1)  # random points: pair directions isotropic at every r (a lattice's are not)
    x, y = rng.uniform(-1, 1, (2, 4096))
    sl, sf, n = longitudinal_structure_function(x, y, 1.3 * x, -1.3 * y, edges, per_bin=4000)
    assert np.allclose(sl / sf, 0.5, atol=0.03)
    exact, _ = structure_function(x, y, 1.3 * x, -1.3 * y, edges)
    assert np.allclose(sf, exact, rtol=0.08)  # the sampled S2 is the exact one within the sampling error
    k = 3 * math.pi
    x, y, dp = square_lattice(64)
    edges = np.linspace(0.02, 0.6, 12)
    rc = 0.5 * (edges[1:] + edges[:-1])
    sl, _, _ = longitudinal_structure_function(x, y, np.sin(k * y), np.zeros_like(x), edges, per_bin=6000,
                                               period=(2.0, 2.0))
    assert np.allclose(sl, 0.5 * (1 - 2 * j1(k * rc) / (k * rc)), atol=0.03)


def test_shell_field_curl_is_exact():
    """shell_field's curl against fourth-order differences of its own Fx, Fy (and div F = 0)."""
    from analysis.forced_viscosity import shell_field
    rng = np.random.default_rng(1)
    x, y = rng.uniform(-1, 1, 200), rng.uniform(-1, 1, 200)
    e = 1e-4

    def f(dx, dy):
        return shell_field(x + dx, y + dy, 7, 9, 1.0, np.random.default_rng(5))

    def d(comp, dx, dy):
        g = [f(s * dx, s * dy)[comp] for s in (-2, -1, 1, 2)]
        return (g[0] - 8 * g[1] + 8 * g[2] - g[3]) / (12 * e)

    curl = f(0, 0)[2]
    assert np.max(np.abs(d(1, e, 0) - d(0, 0, e) - curl)) < 1e-6 * np.max(np.abs(curl))
    assert np.max(np.abs(d(0, e, 0) + d(1, 0, e))) < 1e-6 * np.max(np.abs(curl))


@pytest.mark.parametrize("n", [32, 64, 96])
def test_vorticity_transfer_on_a_lattice_is_the_least_squares_response_squared(n):
    """On a periodic square lattice the least-squares derivative of sin(kappa x + phi) over the disc of radius R
    (5.3.1) is rho kappa cos(kappa x + phi), rho = sum_b sin(kappa dx_b) dx_b / (kappa sum_b dx_b^2) (the even part
    of the difference sums to zero against the odd dx_b): for the shell |k| = 7 (the modes (7, 0), (0, 7)) the
    transfer is rho^2 exactly, falling towards 0 as the fit's disc covers more of the wavelength."""
    from analysis.forced_viscosity import vorticity_transfer
    dp = 2.0 / n
    g = -1 + dp * (np.arange(n) + 0.5)
    X, Y = np.meshgrid(g, g)
    h, rf = 1.95 * dp, 2.0
    T, T_std = vorticity_transfer(X.ravel(), Y.ravel(), np.zeros(n * n, int), h, 7, 7, 1.0, radius_factor=rf,
                                  period=(2.0, 2.0), origin=(-1.0, -1.0), draws=3)
    i, j = np.meshgrid(np.arange(-8, 9), np.arange(-8, 9))
    dx, r = i.ravel() * dp, np.hypot(i, j).ravel() * dp
    dx = dx[(r > 0) & (r < rf * h)]
    kappa = 7 * np.pi
    rho = np.sum(np.sin(kappa * dx) * dx) / (kappa * np.sum(dx * dx))
    assert T == pytest.approx(rho ** 2, rel=1e-9) and T_std < 1e-9
    assert 0 < T < 1


def test_parseval_enstrophy_of_a_sum_of_modes_is_its_mean_square_vorticity():
    """A periodic divergence-free field of a few modes (|k| <= 12, in units of pi/L) on a 64^2 lattice: the Parseval
    enstrophy (2/M) sum (pi k/L)^2 E(k) up to k = 16 equals the mean of the analytic omega^2 = (-lap psi)^2."""
    from analysis.forced_viscosity import parseval_enstrophy
    n, L = 64, 1.0
    dp = 2 * L / n
    g = -L + dp * (np.arange(n) + 0.5)
    X, Y = (a.ravel() for a in np.meshgrid(g, g))
    modes = [((3, 4), 0.7, 0.3), ((8, 0), 0.4, 1.1), ((5, 11), 0.2, 2.0), ((0, 2), 1.0, 0.5)]
    u, v, w = (np.zeros(X.size) for _ in range(3))
    for (kx, ky), a, ph in modes:
        s = np.pi / L
        arg = s * (kx * X + ky * Y) + ph
        # psi = a cos(arg): u = d psi/dy, v = -d psi/dx, omega = -lap psi
        u += -a * s * ky * np.sin(arg)
        v += a * s * kx * np.sin(arg)
        w += a * s * s * (kx * kx + ky * ky) * np.cos(arg)
    rho, m = 1000.0, 1000.0 * dp * dp
    assert parseval_enstrophy(X, Y, u, v, m, rho, 16, L) == pytest.approx(np.mean(w ** 2), rel=1e-6)
    assert parseval_enstrophy(X, Y, u, v, m, rho, 10, L) < 0.9 * np.mean(w ** 2)  # |k| = 12.1 left out


def test_block_nu_eff_recovers_a_steady_budget_and_its_standard_error_its_scatter():
    """Constant forcing power p, kinetic-energy rate e and <omega^2> w: every block has nu_eff = (p - e)/(M w)
    (6.4.5) and the standard error is zero; alternating block enstrophies give a scatter, the mean's error
    std/sqrt(B)."""
    from analysis.forced_statistics import block_nu_eff, standard_error
    t = np.linspace(0.0, 10.0, 1001)
    M, p, e, w = 2.0, 0.3, 0.1, 50.0
    ts = np.linspace(0.0, 10.0, 41)
    nu = block_nu_eff(t, M * p * t, M * e * t, ts, np.full(ts.size, w), M, 0.0, 10.0, blocks=5)
    assert nu.size == 5 and np.allclose(nu, (p - e) / w, rtol=1e-12)
    assert standard_error(nu) == pytest.approx(0.0, abs=1e-15)
    w_alt = np.where((ts // 2).astype(int) % 2 == 0, 40.0, 60.0)  # each block of 2 time units has one enstrophy
    nu2 = block_nu_eff(t, M * p * t, M * e * t, ts, w_alt, M, 0.0, 10.0, blocks=5)
    assert nu2.size == 5 and standard_error(nu2) == pytest.approx(np.std(nu2, ddof=1) / np.sqrt(5))
    assert standard_error(nu2) > 0 and math.isnan(standard_error([1.0]))


def test_resolution_extrapolation_is_exact_on_a_first_order_ladder_and_widens_with_scatter():
    from analysis.forced_statistics import extrapolate_in_resolution
    n = np.array([48.0, 64.0, 96.0, 128.0, 192.0])
    y = 2.0 + 30.0 / n
    v, se = extrapolate_in_resolution(n, y, np.full(n.size, 0.01))
    assert v == pytest.approx(2.1, rel=1e-10) and se < 0.02
    noisy = y + np.array([0.2, -0.2, 0.2, -0.2, 0.2])
    v2, se2 = extrapolate_in_resolution(n, noisy, np.full(n.size, 0.01))
    assert se2 > 5 * se and abs(v2 - 2.1) < 3 * se2  # the reduced chi^2 scales the error up
    assert all(map(math.isnan, extrapolate_in_resolution(n[:2], y[:2], [0.1, 0.1])))


def test_resolution_ratio_moves_a_run_along_the_ladders_line():
    """On an exact ladder y = a + b/n, the ratio f(300)/f(128) is that of the line itself, its error shrinks with the
    rungs' and grows with their scatter; nan without three rungs."""
    from analysis.forced_statistics import resolution_ratio
    n = np.array([96.0, 128.0, 192.0])
    y = 2.0 + 60.0 / n
    r, se = resolution_ratio(n, y, np.full(3, 1e-4), 128)
    assert r == pytest.approx((2.0 + 60.0 / 300) / (2.0 + 60.0 / 128), rel=1e-10) and se < 1e-3
    r2, se2 = resolution_ratio(n, y + np.array([0.1, -0.1, 0.1]), np.full(3, 1e-4), 128)
    assert se2 > 100 * se and abs(r2 - r) < 3 * se2
    assert resolution_ratio(n, y, np.full(3, 1e-4), 300)[0] == pytest.approx(1.0, rel=1e-12)
    assert all(map(math.isnan, resolution_ratio(n[:2], y[:2], [0.1, 0.1], 128)))


def test_spectrum_slopes_of_a_random_phase_field_relate_the_two_estimators():
    """A random-phase velocity field with E(k) ~ k^-3 on a lattice: E(k)'s fitted slope is near -3 and the shell
    mean of |F[v^2/2]| (the thesis' transform) is shallower, with s = 2p + 1 within 0.5 (spectrum_slopes)."""
    from analysis.forced_spectra import spectrum_slopes
    n, kmax = 96, 40
    dp = 2.0 / n
    x1 = -1 + dp * (np.arange(n) + 0.5)
    X, Y = np.meshgrid(x1, x1)
    x, y = X.ravel(), Y.ravel()
    rng = np.random.default_rng(3)
    u, v = np.zeros_like(x), np.zeros_like(x)
    for kx in range(-kmax, kmax + 1):
        for ky in range(0, kmax + 1):
            k = math.hypot(kx, ky)
            if k < 1 or k > kmax or (ky == 0 and kx <= 0):
                continue
            a = k ** ((-3.0 - 3.0) / 2) * rng.normal()  # streamfunction: E(k) ~ |psi|^2 k^2 k ~ k^-3
            arg = np.pi * (kx * x + ky * y) + rng.uniform(0, 2 * np.pi)
            u += a * np.pi * ky * np.cos(arg)
            v -= a * np.pi * kx * np.cos(arg)
    m, rho = np.full(x.size, dp * dp), np.ones(x.size)
    _, E = energy_spectrum(x, y, u, v, m, rho, n // 2)
    _, lit = literal_energy_spectrum(x, y, u, v, m, rho, n // 2)
    s = spectrum_slopes(np.arange(n // 2 + 1) / 8.0, {"E": E, "literal": lit}, n / 8.3 / 8.0)
    assert -3.4 < s["slope_E_thesis_range"] < -2.7
    assert s["slope_literal_thesis_range"] > s["slope_E_thesis_range"] + 0.5
    assert abs(s["slope_E_from_literal"] - s["slope_E_thesis_range"]) < 0.5


def test_mean_kernel_sum_is_the_solvers_summation_density_and_rises_with_disorder():
    """mean_kernel_sum reproduces the solver's own (2.5.3) sum on a periodic box and on a walled one (wall particles
    as neighbours), and a jittered lattice has a larger mean kernel sum than the ordered one (the closed box's rise
    of <rho> as the flow disorders the lattice)."""
    import solver
    from analysis.forced_density import mean_kernel_sum
    rng = np.random.default_rng(1)
    means = []
    for jitter in (0.0, 0.2):
        sim = solver.build("forced_box", {"n": 24, "boundary": "periodic", "checkpoint_interval": 0})
        n = sim.n_real
        sim.x[:n] += jitter * rng.uniform(-1, 1, n) * sim.setup.dp
        sim.y[:n] += jitter * rng.uniform(-1, 1, n) * sim.setup.dp
        sim._prepare_pairs()
        sim._summation_density(False)
        ours = mean_kernel_sum(sim.x[:n], sim.y[:n], sim.m[:n], sim.h, "wendland_c2", period=(2.0, 2.0),
                               origin=(-1.0, -1.0))
        assert ours == pytest.approx(float(np.mean(sim.rho[:n])), rel=1e-12)
        means.append(ours)
    assert means[1] > means[0] * 1.001
    w = solver.build("forced_box", {"n": 24, "checkpoint_interval": 0})
    n = w.n_real
    w._summation_density(False)
    kind = w.kind[:n]
    assert mean_kernel_sum(w.x[:n], w.y[:n], w.m[:n], w.h, "wendland_c2", kind=kind) == pytest.approx(
        float(np.mean(w.rho[:n][kind == 0])), rel=1e-12)


def test_energy_window_gives_the_mean_scatter_and_trend_after_t0():
    from analysis.forced_statistics import energy_window
    t = np.linspace(0.0, 60.0, 601)
    e = np.where(t < 20, 0.0, 1000.0 + 3.0 * (t - 40.0))
    mean, std, trend = energy_window(t, e, 20.0)
    assert mean == pytest.approx(1000.0, rel=1e-9) and trend == pytest.approx(3.0, rel=1e-9)
    assert std == pytest.approx(3.0 * 40.0 / math.sqrt(12), rel=0.01)  # a uniform ramp over 40 time units
    assert all(map(math.isnan, energy_window(t[:5], e[:5], 20.0)))
