"""Variable smoothing length (Sections 2.8 and 6.3.5): h_a = sigma (m_a/rho_a)^(1/2) (2.8.1, 6.3.5), pair kernels of
h_ab = (h_a + h_b)/2 (2.8.3), and the Omega correction of (6.3.9)-(6.3.11).

The oracles are numpy O(N^2) sums written from the thesis formulas with the kernels of sph_helpers (not the
solver's), and, for Omega, the time derivative of the implicit summation density (6.3.7) with (2.8.1), solved by
fixed-point iteration and differentiated by a central finite difference."""
import math

import numpy as np
import pytest
import xarray as xr

import solver
from solver.errors import InputError
from solver.runner import Runner

from sph_helpers import KERNELS_NP, mpiexec, pair_geometry, run_cli, run_mpi, sphmix_cmd, wendland_w
from sph_helpers import stop_after_checkpoints
from test_solver_checkpoint import _assert_same, _load
from test_solver_mpi import assert_same_run, needs_mpi

VAR = {"smoothing_length": "variable"}
OMEGA = {"smoothing_length": "variable", "omega_correction": True}


def _by_id(sim, names):
    n = sim.n_real
    order = np.argsort(sim.id[:n])
    return {k: getattr(sim, k)[:n][order].copy() for k in names}


def _reset_state(sim, x=None, y=None, u=None, v=None, rho=None):
    """Put a state (arrays in the sim's current particle order) into sim and evaluate the rates there."""
    n = sim.n_real
    for name, val in (("x", x), ("y", y), ("u", u), ("v", v), ("rho", rho)):
        if val is not None:
            getattr(sim, name)[:n] = val
    sim._update_smoothing_length()
    sim._rebuild()
    sim._evaluate_full(initial=True)
    sim._scan = sim._global_scan()  # the guards' and time step's peaks of this state


# ------------------------------------------------------------------------------------------ uniform density
TG_JITTERED = {"jitter": 0.3, "rho0_ratio": 0.99}  # a background pressure: pressure and anti-clumping act


@pytest.mark.parametrize("scene,over", [
    ("taylor_green", dict(TG_JITTERED, viscosity="monaghan_signal")),
    ("taylor_green", dict(TG_JITTERED, viscosity="monaghan_gingold")),
    ("taylor_green", dict(TG_JITTERED, viscosity="cleary", kernel="cubic_spline", anticlump=0.01)),
    ("lid_driven_cavity", {"viscosity": "morris"}),  # walls, first-order no-slip, a sliding lid (wall power)
])
def test_uniform_density_variable_equals_constant(scene, over):
    """At a uniform density (on a jittered or a regular lattice) h_a = sigma dp = h for every particle, so every
    pair term of the variable formulation (continuity, pressure, the viscosity forms with their nu mapping at h_ab, anti-clumping, walls)
    equals the constant one to rounding."""
    base = dict({"nx": 16, "shifting": 0.0}, **over)
    sims = []
    for extra in ({}, VAR):
        sim = solver.build(scene, dict(base, **extra))
        n = sim.n_real
        _reset_state(sim, rho=np.full(n, sim.rho_fluid))
        sims.append(sim)
    const, var = sims
    assert np.allclose(var.hs[:var.n_real], const.h, rtol=1e-14, atol=0)
    names = ("drho", "ax", "ay", "avx", "avy", "wpp", "wpv", "acx", "acy")
    a, b = _by_id(const, names), _by_id(var, names)
    U, h, m = const.U, const.h, const.rho_fluid * const.dp ** 2
    # the natural size of each term (drho of a divergence-free field is itself rounding noise)
    natural = {"drho": const.rho_fluid * U / h, "wpp": m * U ** 3 / h, "wpv": m * U ** 3 / h}
    acting = ["ax", "avx"] + (["drho"] if scene == "taylor_green" else []) + (["wpv"] if scene == "lid_driven_cavity" else []) + \
        (["acx"] if "anticlump" in over else [])
    for k in names:
        scale = np.max(np.abs(a[k]))
        if k in acting:
            assert scale > 1e-6 * natural.get(k, U * U / h), k  # the term acts in this case
        tol = 1e-10 * max(scale, natural.get(k, U * U / h))
        assert np.max(np.abs(a[k] - b[k])) <= tol, k


# ------------------------------------------------------------------------------------------ brute force
def _perturbed_tg(over, nx=16, steps=0):
    """Taylor-Green with a jittered lattice and a density perturbed by 3 % on a few wavelengths: h varies by
    about 1.5 % between particles."""
    sim = solver.build("taylor_green", dict({"nx": nx, "jitter": 0.4, "shifting": 0.0, "seed": 5}, **over))
    n = sim.n_real
    x, y = sim.x[:n], sim.y[:n]
    rho = sim.rho[:n] * (1.0 + 0.03 * np.sin(2 * math.pi * x) * np.cos(4 * math.pi * y))
    _reset_state(sim, rho=rho)
    sim.advance(steps)
    sim._refresh_ghosts()
    sim._evaluate_full(initial=True)
    return sim


def _brute_variable_h(sim, omega, kernel="wendland_c2"):
    """drho and the pressure acceleration from (2.5.5), (2.5.12) with W_ab = W(r_ab, h_ab) (2.8.3), h_a from
    (2.8.1); with omega, (6.3.9) and (6.3.11) with Omega_a of (6.3.10) from W(r_ab, h_a) (6.3.7)."""
    w_fn, dw_fn = KERNELS_NP[kernel]  # (the numpy kernels vanish beyond their support)
    n = sim.n_real
    x, y, u, v, rho, m = (getattr(sim, k)[:n] for k in ("x", "y", "u", "v", "rho", "m"))
    sigma = sim.params["h_over_dp"]
    h = sigma * np.sqrt(m / rho)  # (2.8.1), d = 2
    dx, dy, r = pair_geometry(x, y, 1.0, 1.0)
    hab = 0.5 * (h[:, None] + h[None, :])
    dwdr = np.where(r > 0, dw_fn(r, hab), 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        gx = np.where(r > 0, dwdr * dx / r, 0.0)
        gy = np.where(r > 0, dwdr * dy / r, 0.0)
    rho0, c0 = sim.eos.rho0, sim.eos.c0
    P = rho0 * c0 ** 2 / 7.0 * ((rho / rho0) ** 7 - 1.0)  # (2.5.6), (2.5.7)
    dvx, dvy = u[:, None] - u[None, :], v[:, None] - v[None, :]
    drho = np.sum(m[None, :] * (dvx * gx + dvy * gy), axis=1)
    om = np.ones(n)
    if omega:
        # dW(r, h)/dh in 2D: W = w(r/h)/h^2 -> -(2 W + r dW/dr)/h
        dwdh = -(2.0 * w_fn(r, h[:, None]) + r * dw_fn(r, h[:, None])) / h[:, None]
        om = 1.0 - (-h / (2.0 * rho)) * np.sum(m[None, :] * dwdh, axis=1)  # (6.3.10), dh/drho = -h/(2 rho)
        drho = drho / om  # (6.3.9)
    pr = P / (om * rho ** 2)
    coef = pr[:, None] + pr[None, :]
    return h, om, drho, -np.sum(m[None, :] * coef * gx, axis=1), -np.sum(m[None, :] * coef * gy, axis=1)


@pytest.mark.parametrize("over", [VAR, OMEGA, dict(OMEGA, kernel="quintic_spline")])
def test_rates_with_variable_h_brute_force(over):
    """After steps in which h has changed (the list was built for an older h_max), the loops equal the O(N^2) sums
    of (2.5.5), (2.5.12) with h_ab, and with omega_correction Omega_a and (6.3.9), (6.3.11); also with the 3h
    quintic spline (pairs within 3 h_ab, Omega's sums within 3 h_a)."""
    kernel = over.get("kernel", "wendland_c2")
    sim = _perturbed_tg(dict(over, viscosity="none"), nx=20 if kernel == "quintic_spline" else 16, steps=6)
    n = sim.n_real
    h, om, drho, apx, apy = _brute_variable_h(sim, bool(over.get("omega_correction")), kernel)
    assert np.ptp(h) > 0.01 * sim.h  # h does vary
    np.testing.assert_allclose(sim.hs[:n], h, rtol=1e-13, atol=0)
    if over.get("omega_correction"):
        assert np.max(np.abs(om - 1.0)) > 1e-4  # the correction is not trivial
        np.testing.assert_allclose(sim.omega[:n], om, rtol=1e-11, atol=0)
    for got, ref in ((sim.drho[:n], drho), (sim.ax[:n], apx), (sim.ay[:n], apy)):
        assert np.max(np.abs(got - ref)) < 1e-10 * np.max(np.abs(ref))


# ------------------------------------------------------------------------------------------ conservation
@pytest.mark.parametrize("over", [VAR, OMEGA])
def test_momentum_and_energy_with_nonuniform_h(over):
    """Pair forces stay antisymmetric with h_ab (and with the Omega factors, which multiply P_a and P_b separately):
    total momentum is conserved to rounding in the periodic box; without viscosity the energy residual (the
    pressure / continuity pair, 2.9.4-2.9.6) stays small beside the kinetic energy."""
    sim = _perturbed_tg(dict(over, viscosity="none", dt=0.001))
    d0 = sim.diagnostics()
    scale = float(np.sum(sim.m[:sim.n_real])) * sim.U
    worst = 0.0
    for _ in range(40):
        sim.advance(1)
        d = sim.diagnostics()
        worst = max(worst, abs(d["momentum_x"] - d0["momentum_x"]), abs(d["momentum_y"] - d0["momentum_y"]))
    assert worst < 1e-12 * scale
    residual = d["energy_residual"] - d0["energy_residual"]  # from the perturbed state on
    assert abs(residual) < 1e-4 * d["kinetic_energy"], residual / d["kinetic_energy"]
    assert abs(d["elastic_energy"] - d0["elastic_energy"]) > 1e-3 * d["kinetic_energy"]  # pressure did work


@pytest.mark.parametrize("over", [VAR, OMEGA])
def test_energy_residual_second_order_with_variable_h(over):
    """The residual is the leapfrog's: halving dt divides it by about 4. (With the end-of-step continuity taking h
    of rho^1/2 instead of the predicted rho^1 the residual is first order in dt.)"""
    res = []
    for dt in (0.002, 0.001):
        sim = _perturbed_tg(dict(over, viscosity="none", dt=dt))
        r0 = sim.diagnostics()["energy_residual"]
        sim.advance(int(round(0.04 / dt)))
        res.append(abs(sim.diagnostics()["energy_residual"] - r0))
    assert res[1] > 0 and 3.4 < res[0] / res[1] < 4.6, res


@pytest.mark.parametrize("over", [VAR, dict(OMEGA, reinit_every=3), dict(VAR, shifting=20.0)])
def test_h_follows_2_8_1_after_steps(over):
    """h_a = sigma (m_a/rho_a)^(1/2) for every particle after steps (with density re-initialisation and with
    shifting, which both move rho outside the continuity equation); the snapshots carry it."""
    sim = solver.build("taylor_green", dict({"nx": 16, "jitter": 0.3, "shifting": 0.0}, **over))
    sim.advance(7)
    p = sim.particles()
    m = sim.rho_fluid * sim.dp ** 2
    expect = sim.params["h_over_dp"] * np.sqrt(m / p["rho"])
    np.testing.assert_allclose(p["h"], expect, rtol=1e-14, atol=0)
    assert np.ptp(p["h"]) > 1e-3 * sim.h


def test_time_step_uses_the_smallest_h():
    """(2.7.12), (2.7.13) and the force condition with min_a h_a."""
    sim = _perturbed_tg(dict(VAR, re=10.0))
    lim = sim.timestep_limits()
    hmin = float(np.min(sim.params["h_over_dp"] * np.sqrt(sim.m[:sim.n_real] / sim.rho[:sim.n_real])))
    cmax = float(sim.eos.sound_speed(max(np.max(sim.rho[:sim.n_real]), sim.rho_fluid)))
    assert lim["courant (2.7.12)"] == pytest.approx(sim.params["cfl"] * hmin / (2 * cmax), rel=1e-12)
    bulk = 1.0 if sim.params["viscosity"] == "morris" else 3.0  # the artificial forms diffuse compression with 3 nu
    assert lim["viscous (2.7.13)"] == pytest.approx(sim.params["visc_factor"] * hmin ** 2 / (bulk * sim.nu), rel=1e-12)


# ------------------------------------------------------------------------------------------ Omega (6.3.9)
SIGMA = 1.3  # a coarse h/dp: the lattice sums differ from their integrals, so Omega is far from 1


def _implicit_density(x, y, m, iters=80):
    """(6.3.7) with (2.8.1): rho_a = sum_b m_b W(r_ab, h_a), h_a = sigma (m_a/rho_a)^(1/2), by point iteration."""
    _, _, r = pair_geometry(x, y, 1.0, 1.0)
    h = np.full(x.size, SIGMA * math.sqrt(m[0]))
    for _ in range(iters):
        rho = np.sum(m[None, :] * wendland_w(r, h[:, None]), axis=1)
        h_new = SIGMA * np.sqrt(m / rho)
        if np.max(np.abs(h_new - h)) < 1e-15 * h[0]:
            break
        h = h_new
    return rho


def test_omega_correction_matches_the_rate_of_the_implicit_summation_density():
    """A 16^2 periodic patch, displaced by a smooth field, moved by a smooth non-uniform velocity field: the time
    derivative of the implicit summation density (central difference over +-dt) is matched by (6.3.9) much better
    than by the uncorrected (6.3.6). The exact chain rule holds for W(r_ab, h_a) in the sum; the solver's pair
    kernel of h_ab (2.8.3) leaves a remainder of order |grad h| (docs/energy.md): here 0.5 % against 4 % for (6.3.6)."""
    k = 2.0 * math.pi
    errs = {}
    for name, over in (("plain", VAR), ("omega", OMEGA)):
        sim = solver.build("taylor_green", dict({"nx": 16, "shifting": 0.0, "h_over_dp": SIGMA, "viscosity": "none",
                                                 "density_bound": 0.4},  # the lattice sum is ~15 % low
                                                **over))
        n = sim.n_real
        x0, y0 = sim.x[:n].copy(), sim.y[:n].copy()
        x = (x0 + 0.003 * np.sin(k * x0) * np.cos(k * y0)) % 1.0
        y = (y0 + 0.003 * np.cos(k * x0) * np.sin(2 * k * y0)) % 1.0
        u = np.sin(k * x) * np.cos(2 * k * y) + 0.3 * np.cos(k * y)
        v = 0.7 * np.cos(k * x) * np.sin(k * y)
        _reset_state(sim, x=x, y=y, u=u, v=v)  # fixes the particle order (the sort) at these positions
        x, y, u, v, m = (getattr(sim, f)[:n].copy() for f in ("x", "y", "u", "v", "m"))
        rho = _implicit_density(x, y, m)
        assert np.ptp(rho) > 0.01 * np.mean(rho)  # a non-uniform density
        _reset_state(sim, rho=rho)
        dt = 1e-5
        rate = (_implicit_density(x + dt * u, y + dt * v, m) - _implicit_density(x - dt * u, y - dt * v, m)) / (2 * dt)
        errs[name] = np.max(np.abs(sim.drho[:n] - rate)) / np.max(np.abs(rate))
    assert errs["plain"] > 1e-2  # (6.3.6) misses the rate visibly at this h/dp
    assert errs["omega"] < 0.2 * errs["plain"], errs


# ------------------------------------------------------------------------------------------ input
@pytest.mark.parametrize("over,key", [
    ({"omega_correction": True}, "omega_correction"),
    ({"smoothing_length": "adaptive"}, "smoothing_length"),
    ({"smoothing_length": 1.3}, "smoothing_length"),
    (dict(VAR, omega_correction="sometimes"), "omega_correction"),
    (dict(VAR, density="summation"), "density"),
])
def test_bad_smoothing_length_input(over, key):
    with pytest.raises(InputError) as e:
        solver.build("taylor_green", dict({"nx": 12}, **over))
    msg = str(e.value)
    assert msg.startswith(key) and "\n" not in msg, msg


def test_cli_refuses_omega_with_constant_h(cli, tmp_path):
    r = cli("run", "taylor_green", "--set", "nx=12", "--set", "omega_correction=true", "--out", "x.nc")
    assert r.returncode == 2
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "omega_correction" in lines[0] and "Traceback" not in r.stderr
    assert not (tmp_path / "x.nc").exists()


# ------------------------------------------------------------------------------------------ checkpoint
def test_resume_with_variable_h_reproduces_uninterrupted_run(tmp_path):
    """The per-particle h and the radius of the last list build are in the checkpoint."""
    cfg = dict({"nx": 12, "t_end": 0.1, "n_snapshots": 3, "diag_every": 3, "checkpoint_interval": 1e-9,
                "jitter": 0.2}, **OMEGA)
    ref_path = tmp_path / "ref" / "run.nc"
    ref_path.parent.mkdir()
    sim_ref = solver.build("taylor_green", cfg)
    Runner(sim_ref, ref_path, quiet=True).run()
    out = tmp_path / "run.nc"
    sim1 = solver.build("taylor_green", cfg)
    stop_after_checkpoints(Runner(sim1, out, quiet=True), 5)
    assert 0 < sim1.n_steps < sim_ref.n_steps
    Runner(solver.build("taylor_green", cfg), out, quiet=True).run(resume=True)
    a, b = _load(out), _load(ref_path)
    assert "h" in a.data_vars
    _assert_same(a, b)


# ------------------------------------------------------------------------------------------ MPI
@needs_mpi
@pytest.mark.parametrize("scene,sets,grid", [
    ("forced_box", ["n=20", "t_end=0.39", "boundary=periodic"], "1x2"),
    ("lid_driven_cavity", ["nx=16", "dt=0.0045", "t_end=0.45", "omega_correction=true"], "2x1"),
])
def test_variable_h_two_ranks_equal_one(tmp_path, scene, sets, grid):
    """h travels with the ghosts and migrating particles; h_max and h_min are global."""
    args = ["run", scene, *[a for kv in sets + ["smoothing_length=variable", "diag_every=10",
                                                 "checkpoint_interval=0"] for a in ("--set", kv)], "--quiet"]
    r1 = run_cli(args + ["--out", "one.nc"], tmp_path)
    assert r1.returncode == 0, r1.stderr
    r2 = run_mpi(2, sphmix_cmd() + args + ["--set", f"decomposition={grid}", "--out", "two.nc"], tmp_path)
    assert r2.returncode == 0, r2.stderr
    with xr.open_dataset(tmp_path / "one.nc") as a, xr.open_dataset(tmp_path / "two.nc") as b:
        a, b = a.load(), b.load()
    assert a.attrs["n_steps"] >= 100 and b.attrs["ranks"] == 2
    assert float(np.ptp(a["h"].values[-1])) > 0
    assert_same_run(a, b)
    np.testing.assert_allclose(a["h"].values, b["h"].values, rtol=1e-12, atol=0)
