"""The random-walk forcing of Section 6.1.1 and the forced box of Chapter 6: the field against its definition
(6.1.7)-(6.1.10) and its curl (6.1.9), the random walk's stationary statistics and correlation time for two steps
(6.1.1), (6.1.5), the power bound for a fluid that cannot move, the energy ledger of a forced run, and resume."""
import math

import numpy as np
import pytest

import solver
from solver.forcing import LillyForcing, cos_sin, in_half_plane, shell_vectors, sigma_for
from solver.runner import PROCESS_ATTRS, Runner
from sph_helpers import load_run, reference_and_resumed

A, TAU = 6.0, 0.01683


def field(f, x, y):
    fx, fy = np.zeros(x.size), np.zeros(x.size)
    f.evaluate(x.size, x, y, np.zeros(x.size, np.int8), fx, fy)
    return fx, fy


def direct_field(f, x, y):
    """(6.1.7), (6.1.8), (6.1.10) summed literally over every listed vector: B_k = |a_k| L / (pi |k|^2),
    phi_k = arg a_k, F = sum_k B_k (k_y, -k_x) sin(pi k.r / L + phi_k)."""
    fx, fy = np.zeros(x.size), np.zeros(x.size)
    for kx, ky, a in zip(f.kx, f.ky, f.a):
        b = f.factor * abs(a) * f.L / (math.pi * (kx * kx + ky * ky))
        s = np.sin(math.pi * (kx * x + ky * y) / f.L + np.angle(a))
        fx += b * ky * s
        fy -= b * kx * s
    return fx, fy


def test_shell_has_the_108_vectors_and_54_pairs():
    kx, ky = shell_vectors(7, 9)
    assert kx.size == 108
    k2 = kx ** 2 + ky ** 2
    assert k2.min() >= 49 and k2.max() <= 81
    assert np.count_nonzero(in_half_plane(kx, ky)) == 54
    assert LillyForcing(A, TAU, modes="half_plane").n_modes == 54


def test_cos_sin_is_accurate_over_several_periods():
    from numba import njit

    @njit
    def both(t):
        out = np.empty((2, t.size))
        for i in range(t.size):
            out[0, i], out[1, i] = cos_sin(t[i])
        return out

    t = np.linspace(-40.0, 40.0, 20001)
    c, s = both(t)
    assert np.max(np.abs(c - np.cos(t))) < 1e-14 and np.max(np.abs(s - np.sin(t))) < 1e-14


@pytest.mark.parametrize("modes", ["full", "half_plane"])
def test_field_equals_the_literal_sum(modes):
    f = LillyForcing(A, TAU, modes=modes, factor=1.7, seed=3)
    for _ in range(5):
        f.advance(1e-3)
    rng = np.random.default_rng(1)
    x, y = rng.uniform(-1, 1, 300), rng.uniform(-1, 1, 300)
    got, want = field(f, x, y), direct_field(f, x, y)
    scale = np.max(np.abs(want[0]))
    assert scale > 0.5
    assert np.max(np.abs(got[0] - want[0])) < 1e-12 * scale and np.max(np.abs(got[1] - want[1])) < 1e-12 * scale


def test_field_is_periodic_on_the_box_and_zero_on_walls():
    f = LillyForcing(A, TAU, seed=2)
    rng = np.random.default_rng(4)
    x, y = rng.uniform(-1, 1, 100), rng.uniform(-1, 1, 100)
    a, b = field(f, x, y), field(f, x + 2.0, y - 2.0)
    assert np.allclose(a[0], b[0], atol=1e-12) and np.allclose(a[1], b[1], atol=1e-12)
    fx, fy = np.ones(4), np.ones(4)
    f.evaluate(4, x[:4], y[:4], np.array([0, 1, 1, 0], np.int8), fx, fy)
    assert fx[1] == fy[1] == fx[2] == fy[2] == 0.0 and fx[0] != 0.0


def test_curl_is_minus_q_and_divergence_vanishes():
    """curl F = -Q of (6.1.9) (the sign of (6.1.8)), div F = 0, by fourth-order central differences."""
    f = LillyForcing(A, TAU, seed=5)
    rng = np.random.default_rng(6)
    x, y = rng.uniform(-0.9, 0.9, 200), rng.uniform(-0.9, 0.9, 200)
    e = 1e-3

    def d(comp, dx, dy):
        g = [field(f, x + s * dx, y + s * dy)[comp] for s in (-2, -1, 1, 2)]
        return (g[0] - 8 * g[1] + 8 * g[2] - g[3]) / (12 * e)

    curl = d(1, e, 0) - d(0, 0, e)
    div = d(0, e, 0) + d(1, 0, e)
    q = f.vorticity(x, y)
    assert np.max(np.abs(q)) > 10
    assert np.max(np.abs(curl + q)) < 1e-6 * np.max(np.abs(q))
    assert np.max(np.abs(div)) < 1e-6 * np.max(np.abs(q))


def walk(dt, steps, seed=0):
    f = LillyForcing(A, TAU, seed=seed)
    out = np.empty((steps, f.n_modes), complex)
    for i in range(steps):
        f.advance(dt)
        out[i] = f.a
    return out


def test_stationary_mean_square_amplitude():
    """<|a|^2> = A^2 (1 + 2 sigma c^2 / (1 - sigma)), c = exp(-pi^2/2) (solver/forcing.py); a walk with the wrong
    weight on the new draw (sqrt(1 - sigma) instead of sqrt(1 - sigma^2)) would give about A^2 / 2."""
    dt = TAU / 10
    a = walk(dt, 20000)[1000:]
    s = sigma_for(dt, TAU)
    c2 = math.exp(-math.pi ** 2)
    want = A * A * (1 + 2 * s * c2 / (1 - s))
    assert np.mean(np.abs(a) ** 2) == pytest.approx(want, rel=0.02)


@pytest.mark.parametrize("steps_per_tau", [5, 20])
def test_amplitudes_decorrelate_over_tau_whatever_the_step(steps_per_tau):
    """(6.1.5): the autocorrelation of a - <a> at lag tau and 2 tau is e^-1 and e^-2 for both steps."""
    dt = TAU / steps_per_tau
    a = walk(dt, 200 * steps_per_tau * 20, seed=steps_per_tau)
    a = a - a.mean(axis=0)
    var = np.mean(np.abs(a) ** 2)
    for lag_tau in (1, 2):
        j = lag_tau * steps_per_tau
        r = np.mean((a[j:] * np.conj(a[:-j])).real) / var
        assert r == pytest.approx(math.exp(-lag_tau), abs=0.03)


def test_power_into_a_fluid_that_cannot_move_meets_the_bound():
    """Frozen points whose velocity integrates F without dissipation, restarted from rest every 10 tau, take
    <F . v> -> <|F|^2> tau per unit mass (the Ornstein-Uhlenbeck integral) after a few tau: the bound every run
    records. (The walk's small mean amplitude, a frozen pattern, would add |F_mean|^2 t: ~3 % here.)"""
    f = LillyForcing(A, TAU, seed=7)
    rng = np.random.default_rng(8)
    x, y = rng.uniform(-1, 1, 400), rng.uniform(-1, 1, 400)
    dt = TAU / 20
    for _ in range(200):
        f.advance(dt)  # stationary amplitudes
    power = []
    for segment in range(60):
        u, v = np.zeros(x.size), np.zeros(x.size)
        for i in range(200):
            f.advance(dt)
            fx, fy = field(f, x, y)
            u_old, v_old = u.copy(), v.copy()
            u += dt * fx
            v += dt * fy
            if i >= 100:
                power.append(np.mean(fx * 0.5 * (u + u_old) + fy * 0.5 * (v + v_old)))
    assert f.power_bound() == pytest.approx(f.mean_square_force() * TAU)
    assert np.mean(power) == pytest.approx(f.power_bound(), rel=0.1)


def test_mean_square_force_formula():
    """<|F|^2> = sum_k A^2 L^2 / (2 pi^2 |k|^2) against the field's own mean square over the box and many
    amplitude draws."""
    f = LillyForcing(A, TAU, seed=9)
    g = np.linspace(-1, 1, 64, endpoint=False) + 1 / 64
    x, y = (t.ravel() for t in np.meshgrid(g, g))
    ms = []
    for _ in range(200):
        for _ in range(10):
            f.advance(TAU)
        fx, fy = field(f, x, y)
        ms.append(np.mean(fx ** 2 + fy ** 2))
    assert np.mean(ms) == pytest.approx(f.mean_square_force(), rel=0.05)
    assert f.mean_square_force() == pytest.approx(3.18, abs=0.01)  # Section 0 item 3 of the chapter inventory


SMALL = {"n": 20, "t_end": 0.6, "diag_every": 5, "n_snapshots": 2}


@pytest.mark.parametrize("boundary", ["walls", "periodic"])
def test_forced_box_ledger_closes_to_a_thousandth_of_the_input(boundary):
    sim = solver.build("forced_box", dict(SMALL, boundary=boundary))
    assert sim.dt_limiter == "" and sim.next_dt() == pytest.approx(sim.h / 50) and sim.dt_limiter == "fixed by the scene"
    sim.advance(400)
    d = sim.diagnostics()
    assert d["forcing_energy"] > 0 and d["kinetic_energy"] > 0.2 * d["forcing_energy"]
    assert d["external_energy"] == d["forcing_energy"]
    assert abs(d["energy_residual"]) < 1e-3 * d["forcing_energy"]
    # the split of the last step adds up to its kinetic energy change (with the anti-clumping off)
    assert d["forcing_power"] != 0 and d["viscous_power"] < 0


def test_forcing_factor_zero_leaves_the_box_at_rest():
    sim = solver.build("forced_box", dict(SMALL, forcing_factor=0))
    assert sim.forcing is None
    sim.advance(20)
    d = sim.diagnostics()
    assert "forcing_power" not in d and d["kinetic_energy"] < 1e-20


def test_forcing_kmax_below_kmin_is_refused():
    with pytest.raises(solver.InputError, match="forcing_kmax"):
        solver.build("forced_box", dict(SMALL, forcing_kmin=9, forcing_kmax=7))


def test_same_seed_same_run_other_seed_other_run():
    a, b, c = (solver.build("forced_box", dict(SMALL, seed=s)) for s in (1, 1, 2))
    for sim in (a, b, c):
        sim.advance(30)
    assert np.array_equal(a.u, b.u) and not np.array_equal(a.u, c.u)


_load = load_run


def test_forced_run_resumes_exactly(tmp_path):
    """Stopped after a checkpoint and resumed in a new simulation: the dataset equals the uninterrupted run bit
    for bit, so the amplitudes and the random generator went through the checkpoint."""
    cfg = dict(SMALL, t_end=0.3, checkpoint_interval=1e-9, tracks_every=3, tracks_start=0.05, tracks_particles=40)
    a, b = reference_and_resumed("forced_box", cfg, tmp_path, 20)
    assert "forcing_energy" in a and a.attrs["forcing_power_bound"] == pytest.approx(0.214, abs=1e-3)  # width reading
    assert a.sizes["track_particle"] == 40 and a.sizes["frame"] > 10  # the tracks went through the checkpoint too
    for name in list(a.data_vars) + list(a.coords):
        assert np.array_equal(a[name].values, b[name].values), name
    for k in a.attrs:
        if k not in PROCESS_ATTRS:
            assert a.attrs[k] == b.attrs[k], k


def test_snapshot_accelerations_follow_their_particles_through_rebuilds():
    """With snapshot_accelerations the stored forcing acceleration of each particle is F at its own half-step
    position r^1/2 = r^1 - dt/2 v^1 (2.7.10), after many neighbour-list rebuilds have re-sorted the particles."""
    # no shifting: it moves the particles after the step, off r^1/2 + dt/2 v^1
    sim = solver.build("forced_box", dict(SMALL, snapshot_accelerations=True, shifting=0.0))
    rebuilt = {"end": False}
    rebuild, end_of_step = sim._rebuild, sim._end_of_step_density

    def mark(*a, **k):
        rebuilt["end"] = rebuilt["in_end"]
        return rebuild(*a, **k)

    def end(*a, **k):
        rebuilt["in_end"] = True
        end_of_step(*a, **k)
        rebuilt["in_end"] = False

    rebuilt["in_end"] = False
    sim._rebuild, sim._end_of_step_density = mark, end
    sim.advance(200)
    for _ in range(2000):  # until the last step re-sorted the particles after its rate evaluation
        rebuilt["end"] = False
        sim.advance(1)
        if rebuilt["end"]:
            break
    assert rebuilt["end"]
    p = sim.particles()
    f = p["kind"] == 0
    dt = sim.last_dt
    xh, yh = p["x"][f] - 0.5 * dt * p["u"][f], p["y"][f] - 0.5 * dt * p["v"][f]
    fx, fy = field(sim.forcing, xh, yh)
    assert np.max(np.abs(fx)) > 1
    assert np.max(np.abs(p["afx"][f] - fx)) < 1e-9 and np.max(np.abs(p["afy"][f] - fy)) < 1e-9
    for k in ("ax", "ay", "avx", "avy"):
        assert k in p and np.all(np.isfinite(p[k]))
    assert "afx" not in solver.build("forced_box", SMALL).particles()


def test_tracks_are_the_positions_of_their_particles(tmp_path):
    """Every step tracked: the last frame is the final state of the tracked particles (float32), the ids are a
    sample of fluid particles drawn with the seed, and the frames lie in the window."""
    cfg = dict(SMALL, t_end=0.1, tracks_every=1, tracks_start=0.05, tracks_particles=25, seed=4)
    out = tmp_path / "t.nc"
    Runner(solver.build("forced_box", cfg), out, quiet=True).run()
    ds = _load(out)
    ids = ds["track_particle"].values
    assert ids.size == 25 and np.all(ds["kind"].values[ids] == 0) and np.all(np.diff(ids) > 0)
    t = ds["frame_time"].values
    assert t[0] >= 0.05 and t[-1] == pytest.approx(0.1) and np.all(np.diff(t) > 0)
    last = ds.isel(snapshot=-1)
    assert np.array_equal(ds["track_x"].values[-1], last["x"].values[ids].astype(np.float32))
    assert np.array_equal(ds["track_y"].values[-1], last["y"].values[ids].astype(np.float32))
    Runner(solver.build("forced_box", dict(cfg, seed=5)), tmp_path / "u.nc", quiet=True).run()
    assert not np.array_equal(_load(tmp_path / "u.nc")["track_particle"].values, ids)


def _mean_amplitude(dt, phase, steps, seed):
    f = LillyForcing(A, TAU, seed=seed, phase=phase)
    total = np.zeros(f.n_modes, complex)
    for _ in range(200):  # forget the initial amplitudes
        f.advance(dt)
    for _ in range(steps):
        f.advance(dt)
        total += f.a
    return total / steps


@pytest.mark.parametrize("steps_per_tau", [20, 80])
def test_the_printed_phase_has_a_steady_part_that_grows_as_the_step_shrinks(steps_per_tau):
    """With g ~ N(0, 1) as (6.1.1) prints it, E[exp(i pi g)] = exp(-pi^2/2), so every mode carries the real mean
    m = A e^(-pi^2/2) sqrt((1 + sigma)/(1 - sigma)) ~ sqrt(4 tau/dt) (a step-dependent pattern); the uniform law has
    none. The mean over modes and time averages 108 x ~1e4 samples of fluctuations of size A."""
    dt = TAU / steps_per_tau
    s = sigma_for(dt, TAU)
    m = A * math.exp(-math.pi ** 2 / 2) * math.sqrt((1 + s) / (1 - s))
    steps = 1600 * steps_per_tau
    noise = 4 * A / math.sqrt(108 * steps / (2 * steps_per_tau))  # ~4 sigma of the mean of correlated samples
    lit = _mean_amplitude(dt, "gaussian", steps, 11).mean()
    uni = _mean_amplitude(dt, "uniform", steps, 11).mean()
    assert m > 2 * noise
    assert lit.real == pytest.approx(m, abs=noise) and abs(lit.imag) < noise
    assert abs(uni) < noise


def test_the_uniform_phase_keeps_the_mean_square_amplitude():
    """<|a|^2> = A^2 with the zero-mean phase (no 2 sigma c^2/(1 - sigma) term), so the power bound is unchanged."""
    dt = TAU / 10
    f = LillyForcing(A, TAU, seed=4, phase="uniform")
    acc = []
    for i in range(20000):
        f.advance(dt)
        if i >= 1000:
            acc.append(np.mean(np.abs(f.a) ** 2))
    assert np.mean(acc) == pytest.approx(A * A, rel=0.02)


def test_the_width_reading_doubles_the_field_and_keeps_its_curl_q():
    """forcing_length width reads L in (6.1.10)'s amplitude as the box width 2L: the same walk gives exactly twice the
    field (so four times <|F|^2> and the power bound: 0.214 against 0.0535), at the same wave numbers, and its curl
    is still -Q of the model's vorticity()."""
    half, width = LillyForcing(A, TAU, seed=3), LillyForcing(A, TAU, seed=3, amplitude_length=2.0)
    rng = np.random.default_rng(4)
    x, y = rng.uniform(-0.9, 0.9, 300), rng.uniform(-0.9, 0.9, 300)
    for f in (half, width):
        f.advance(0.1 * TAU)
    fh, fw = field(half, x, y), field(width, x, y)
    assert np.allclose(fw[0], 2 * fh[0], rtol=0, atol=1e-12 * np.max(np.abs(fh[0])))
    assert np.allclose(fw[1], 2 * fh[1], rtol=0, atol=1e-12 * np.max(np.abs(fh[1])))
    assert width.power_bound() == pytest.approx(4 * half.power_bound()) and width.power_bound() == pytest.approx(
        0.214, abs=5e-4)
    e = 1e-4
    curl = ((field(width, x + e, y)[1] - field(width, x - e, y)[1]) - (field(width, x, y + e)[0]
                                                                     - field(width, x, y - e)[0])) / (2 * e)
    q = width.vorticity(x, y)
    assert np.max(np.abs(curl + q)) < 1e-5 * np.max(np.abs(q))
    sim = solver.build("forced_box", {"n": 16, "forcing_length": "width", "checkpoint_interval": 0})
    assert sim.forcing.power_bound() == pytest.approx(width.power_bound())
