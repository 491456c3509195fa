"""run_error / sph_interpolate / fit_order / conservation_summary / validation_table on synthetic runs."""
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

# sph_interpolate uses the solver's kernels; the solver is part of this repo, so a broken import fails (no skip)
import solver.kernels  # noqa: F401
from analysis import validation_reference
from analysis.validation_errors import run_error
from analysis.validation_fields import sph_interpolate
from analysis.validation_ledger import conservation_summary
from analysis.validation_reference import analytic_poiseuille, ghia_table, taylor_green_velocity
from analysis.validation_tables import fit_order, validation_table

NU, L, V0, F = 1e-6, 1e-3, 1.25e-5, 1e-4


# ---------------------------------------------------------------- Couette / Poiseuille
def _channel(make_ds, make_lattice, scene, ny, times, profile, eps, eta, ymin=0.0, cfg_extra=None):
    """Fluid lattice + 3 wall layers; u = profile(y - ymin, t) + eps_k V (-1)^j, v = eta_k V."""
    dp = L / ny
    x, y, kind = make_lattice(4, ny, 0.0, 4 * dp, ymin, ymin + L, wall_layers_y=3)
    j = np.rint((y - ymin) / dp - 0.5).astype(int)
    speed = V0 if scene == "couette" else F * L ** 2 / (8 * NU)
    u, v = [], []
    for t, e, h in zip(times, eps, eta):
        uk = np.where(kind == 0, profile(y - ymin, t), 0.0) + e * speed * (-1.0) ** j
        u.append(uk)
        v.append(np.full_like(y, h * speed))
    cfg = dict(ny=ny, nu=NU, width=L, **(cfg_extra or {}))
    cfg.update(wall_speed=V0) if scene == "couette" else cfg.update(body_force=F)
    return make_ds(scene, cfg, np.tile(x, (len(times), 1)), np.tile(y, (len(times), 1)), np.array(u),
                   np.array(v), kind, times,
                   attrs=dict(nu=NU, dp=dp, h=1.95 * dp, domain_xmax=4 * dp, domain_ymin=ymin, domain_ymax=ymin + L,
                              periodic_x=1))


def test_couette_exact_field_and_known_perturbation(make_ds, make_lattice):
    T = L ** 2 / NU
    times = [0.0, 0.5 * T, 20 * T]
    # independent exact values: at t = 20 L^2/nu the flow is linear; at 0.5 L^2/nu only mode 1 is left
    # above 1e-20 relative: V0 y/L - 2 V0/pi sin(pi y/L) e^{-pi^2/2} (+ n=2 term e^{-2 pi^2} ~ 3e-9 kept)
    def exact(yr, t):
        tau = t / T
        return V0 * yr / L + sum(2 * V0 * (-1) ** n / (n * math.pi) * np.sin(n * math.pi * yr / L)
                                 * math.exp(-n * n * math.pi ** 2 * tau) for n in range(1, 8)) if t > 0 else 0 * yr
    ds = _channel(make_ds, make_lattice, "couette", 20, times, exact, eps=[0.7, 0.0, 0.0], eta=[0.0, 0.0, 0.0])
    res = run_error(ds)
    assert res["error"] < 1e-12  # the t = 0 snapshot (eps = 0.7) is excluded
    assert [t for t, _ in res["profile_errors"]] == pytest.approx(times[1:])
    ds = _channel(make_ds, make_lattice, "couette", 20, times, exact, eps=[0.7, 0.03, 0.01], eta=[0.5, 0.002, 0.004])
    res = run_error(ds)
    assert res["error"] == pytest.approx(0.03, rel=1e-9)
    assert [e for _, e in res["profile_errors"]] == pytest.approx([0.03, 0.01], rel=1e-9)
    assert res["vertical_velocity_rms"] == pytest.approx(0.004, rel=1e-9)
    assert res["scene"] == "couette" and res["resolution"] == 20 and res["n_particles"] == 80
    for key in ("dp", "n_steps", "wall_time_s", "loop_time_s", "kernel", "h_over_dp", "viscosity", "error_metric"):
        assert key in res


def test_poiseuille_offset_channel_and_perturbation(make_ds, make_lattice):
    T = L ** 2 / NU
    times = [0.1 * T, 50 * T]
    steady = lambda yr, t: F * yr * (L - yr) / (2 * NU) if t > T else analytic_poiseuille(yr, t, NU, L, F)
    ds = _channel(make_ds, make_lattice, "poiseuille", 16, times, steady, eps=[0, 0.02], eta=[0, 0], ymin=0.25)
    res = run_error(ds)
    assert res["error"] == pytest.approx(0.02, rel=1e-9)
    assert res["profile_errors"][0][1] < 1e-12
    # a wrong wall position would show: the same field with the channel reported at y = 0 is far off
    ds.attrs["domain_ymin"] = 0.0
    assert run_error(ds)["profile_errors"][1][1] > 0.5


# ---------------------------------------------------------------- Taylor-Green
def _taylor_green(make_ds, make_lattice, nu, rate_factor, du=0.0, transient=False):
    t = np.linspace(0, 2.0, 201)
    ke = 0.25 * np.exp(-16 * math.pi ** 2 * nu * rate_factor * t)
    if transient:  # garbage in the first 10 % of the run must not affect the fit
        early = t < 0.2
        ke[early] *= 1 + 0.3 * np.sin(37 * t[early])
    x, y, kind = make_lattice(20, 20, 0, 1, 0, 1)
    t_final = 2.0
    u, v = taylor_green_velocity(x, y, t_final, nu)
    u = u + du * math.exp(-8 * math.pi ** 2 * nu * t_final)
    return make_ds("taylor_green", dict(nx=20, re=1 / nu, t_end=2.0), x[None], y[None], u[None], v[None], kind,
                   [t_final], series=dict(kinetic_energy=ke), time=t,
                   attrs=dict(nu=nu, dp=0.05, h=0.0975, periodic_x=1, periodic_y=1))


def test_taylor_green_decay_rate(make_ds, make_lattice):
    nu = 0.01
    res = run_error(_taylor_green(make_ds, make_lattice, nu, 1.0))
    assert res["decay_rate_exact"] == pytest.approx(16 * math.pi ** 2 * nu)
    assert res["error"] < 1e-10
    assert res["velocity_l2"] < 1e-12
    assert run_error(_taylor_green(make_ds, make_lattice, nu, 1.0, transient=True))["error"] < 1e-10
    res = run_error(_taylor_green(make_ds, make_lattice, nu, 1.05, du=0.02))
    assert res["error"] == pytest.approx(0.05, rel=1e-8)
    assert res["velocity_l2"] == pytest.approx(0.02, rel=1e-9)
    assert res["resolution"] == 20


# ---------------------------------------------------------------- interpolation
def _uniform_box(make_ds, make_lattice, n, u_fn, v_fn, periodic=False, kernel="cubic_spline", q0=1.0):
    layers = 0 if periodic else 4
    x, y, kind = make_lattice(n, n, 0, 1, 0, 1, wall_layers_x=layers, wall_layers_y=layers)
    return make_ds("lid_driven_cavity", dict(nx=n, re=100, kernel=kernel, q0=q0), x[None], y[None],
                   u_fn(x, y)[None], v_fn(x, y)[None], kind, [1.0],
                   attrs=dict(dp=1 / n, h=1.95 / n, periodic_x=int(periodic), periodic_y=int(periodic)))


def test_interpolation_reproduces_constants_everywhere(make_ds, make_lattice, local_kernel):
    ds = _uniform_box(make_ds, make_lattice, 20, lambda x, y: 0 * x + 0.3, lambda x, y: 0 * x - 1.7)
    xq, yq = np.array([0.013, 0.5, 0.77, 0.999, 0.0]), np.array([0.5, 0.0131, 0.99, 0.42, 1.0])
    u, v = sph_interpolate(ds, 0, xq, yq, kernel=local_kernel)
    assert np.allclose(u, 0.3, rtol=0, atol=1e-13) and np.allclose(v, -1.7, rtol=0, atol=1e-13)
    u, _ = sph_interpolate(ds, 0, [5.0], [5.0], kernel=local_kernel)
    assert np.isnan(u[0])  # no particle within 2h


def test_interpolation_linear_field_on_lattice_point_local_kernel(make_ds, make_lattice, local_kernel):
    ds = _uniform_box(make_ds, make_lattice, 20, lambda x, y: 2 + 3 * x - 5 * y, lambda x, y: 1 - 4 * x + 0.5 * y)
    xa, ya = 0.325, 0.475  # a lattice point; neighbours symmetric about it
    u, v = sph_interpolate(ds, 0, xa, ya, kernel=local_kernel)
    assert u[0] == pytest.approx(2 + 3 * xa - 5 * ya, abs=1e-12)
    assert v[0] == pytest.approx(1 - 4 * xa + 0.5 * ya, abs=1e-12)


@pytest.mark.parametrize("kernel,q0", [("cubic_spline", 1.0), ("wendland_c2", 1.0), ("generalised_cubic", 0.8)])
def test_interpolation_linear_field_with_solver_kernels(make_ds, make_lattice, kernel, q0):
    ds = _uniform_box(make_ds, make_lattice, 20, lambda x, y: 2 + 3 * x - 5 * y, lambda x, y: 1 - 4 * x + 0.5 * y,
                      kernel=kernel, q0=q0)
    u, v = sph_interpolate(ds, 0, [0.325, 0.575], [0.475, 0.225])
    assert u == pytest.approx([2 + 3 * 0.325 - 5 * 0.475, 2 + 3 * 0.575 - 5 * 0.225], abs=1e-12)
    assert v == pytest.approx([1 - 4 * 0.325 + 0.5 * 0.475, 1 - 4 * 0.575 + 0.5 * 0.225], abs=1e-12)


def test_interpolation_uses_periodic_images(make_ds, make_lattice, local_kernel):
    # on a periodic lattice, interpolating sin(2 pi x) at lattice points is translation invariant:
    # the edge point x = dp/2 must give minus the value at x = dp/2 + 1/2 (needs the periodic images)
    ds = _uniform_box(make_ds, make_lattice, 20, lambda x, y: np.sin(2 * np.pi * x), lambda x, y: 0 * x,
                      periodic=True)
    u, _ = sph_interpolate(ds, 0, [0.025, 0.525, 0.975], [0.025, 0.975, 0.525], kernel=local_kernel)
    assert u[0] == pytest.approx(-u[1], abs=1e-12)
    assert u[2] == pytest.approx(-u[0], abs=1e-12)
    assert 0.8 * math.sin(2 * math.pi * 0.025) < u[0] < math.sin(2 * math.pi * 0.025)  # smoothed, not exact


# ---------------------------------------------------------------- cavity
GHIA = Path(validation_reference.__file__).parent / "data" / "ghia1982_cavity.csv"


def test_cavity_error_of_a_uniform_field(make_ds, make_lattice):
    c_u, c_v = 0.1, -0.05
    ds = _uniform_box(make_ds, make_lattice, 20, lambda x, y: 0 * x + c_u, lambda x, y: 0 * x + c_v)
    raw = np.loadtxt(GHIA, delimiter=",", comments="#", skiprows=4)  # y,u100,u1000,x,v100,v1000
    inner = slice(1, -1)  # drop the wall rows y, x = 1 and 0
    for re, cu, cv in ((100, 1, 4), (1000, 2, 5)):
        ds.attrs["config"] = ds.attrs["config"].replace(f"re: {100 if re == 1000 else 1000}", f"re: {re}")
        dev = np.concatenate([c_u - raw[inner, cu], c_v - raw[inner, cv]])
        res = run_error(ds)
        assert res["re"] == re
        assert res["error"] == pytest.approx(math.sqrt(np.mean(dev ** 2)), rel=1e-10)
        assert res["max_error"] == pytest.approx(np.max(np.abs(dev)), rel=1e-10)
        assert len(res["u_profile"]["y"]) == 15 and len(res["v_profile"]["x"]) == 15
        assert res["u_profile"]["u_sph"] == pytest.approx([c_u] * 15, abs=1e-12)


def test_cavity_rejects_reynolds_without_reference(make_ds, make_lattice):
    ds = _uniform_box(make_ds, make_lattice, 10, lambda x, y: 0 * x, lambda x, y: 0 * x)
    ds.attrs["config"] = ds.attrs["config"].replace("re: 100", "re: 400")
    with pytest.raises(ValueError):
        run_error(ds)


def test_ghia_table():
    g = ghia_table()
    assert len(g) == 17
    assert list(g.columns) == ["y", "u_re100", "u_re1000", "x", "v_re100", "v_re1000"]
    # published values (Ghia, Ghia & Shin 1982, Tables I and II)
    assert g.loc[g["y"] == 0.5, "u_re100"].item() == pytest.approx(-0.20581)
    assert g["u_re1000"].min() == pytest.approx(-0.38289)
    assert g.loc[g["x"] == 0.2344, "v_re100"].item() == pytest.approx(0.17527)
    assert g["y"].iloc[0] == 1.0 and g["y"].iloc[-1] == 0.0
    assert GHIA.read_text().startswith("# Ghia, Ghia & Shin (1982)")


# ---------------------------------------------------------------- order, conservation, table
def test_fit_order_power_laws():
    n = np.array([20, 40, 80, 160])
    assert fit_order(n, 3.0 * n ** -2.0) == pytest.approx((2.0, 3.0), rel=1e-10)
    assert fit_order(n[:2], 0.5 * n[:2] ** -1.5) == pytest.approx((1.5, 0.5), rel=1e-10)
    assert fit_order([10, 20, 40], [0.1, np.nan, 0.025]) == pytest.approx((1.0, 1.0), rel=1e-10)
    assert all(math.isnan(v) for v in fit_order([10], [0.1]))
    assert all(math.isnan(v) for v in fit_order([10, 10], [0.1, 0.2]))


def test_conservation_summary(make_ds, make_lattice):
    t = np.linspace(0, 1, 41)  # contains t = 1/4, 3/4 where |sin 2 pi t| = 1
    x, y, kind = make_lattice(4, 4, 0, 2, 0, 0.5)
    rho0, U = 1000.0, 2.0
    mass = rho0 * 2 * 0.5
    series = dict(momentum_x=3.0 + 0.01 * np.sin(2 * np.pi * t), momentum_y=-0.004 * t ** 2,
                  kinetic_energy=5 - t, elastic_energy=0.5 * t, total_energy=5 + 1e-3 * t,
                  mean_density=np.full(t.size, rho0))
    ds = make_ds("taylor_green", dict(nx=4), x[None], y[None], 0 * x[None], 0 * x[None], kind, [1.0],
                 series=series, time=t, attrs=dict(domain_xmax=2.0, domain_ymax=0.5, velocity_scale=U))
    c = conservation_summary(ds)
    assert c["mass"] == pytest.approx(mass)
    assert c["momentum_x_drift"] == pytest.approx(0.01 / (mass * U), rel=1e-12)
    assert c["momentum_y_drift"] == pytest.approx(0.004 / (mass * U), rel=1e-12)
    assert c["mechanical_energy_drift"] == pytest.approx(0.5 / 5, rel=1e-12)
    assert c["total_energy_drift"] == pytest.approx(1e-3 / 5, rel=1e-12)


def test_validation_table_reads_sorts_and_records_paths(tmp_path, make_ds, make_lattice):
    T = L ** 2 / NU
    linear = lambda yr, t: V0 * yr / L
    paths = []
    for ny, eps in ((32, 0.01), (16, 0.04)):
        ds = _channel(make_ds, make_lattice, "couette", ny, [40 * T], linear, eps=[eps], eta=[0.0])
        p = tmp_path / f"couette_{ny}.nc"
        ds.to_netcdf(p)
        paths.append(p)
    ds = _taylor_green(make_ds, make_lattice, 0.01, 1.05)
    ds.to_netcdf(tmp_path / "tg.nc")
    paths.append(tmp_path / "tg.nc")
    df = validation_table(paths)
    assert isinstance(df, pd.DataFrame) and len(df) == 3
    assert list(df["scene"]) == ["couette", "couette", "taylor_green"]
    assert list(df["resolution"]) == [16, 32, 20]
    assert df["error"].tolist() == pytest.approx([0.04, 0.01, 0.05], rel=1e-8)
    assert df["path"].tolist() == [str(paths[1]), str(paths[0]), str(paths[2])]
    c = df[df.scene == "couette"]
    assert fit_order(c["resolution"], c["error"]) == pytest.approx((2.0, 0.04 * 16 ** 2), rel=1e-8)
