"""SPH against the spectral solver from the same field (analysis.same_field): orders, errors, the resolved <k^2>
on fields with known answers, and the table on tiny real runs of both solvers."""
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from analysis.same_field import (comparison_table, filtered_velocity, observed_order, order_table, relative_errors,
                                 same_field_summary, spectral_series, sph_series)

REPO = Path(__file__).resolve().parents[2]


# ---- observed_order, relative_errors ----

def test_observed_order_recovers_power_law_and_uses_magnitudes():
    ns = np.array([20, 40, 80, 160])
    err = 3.0 * ns ** -1.5
    err[2] = -err[2]  # an error that changed sign is fitted by its size
    p, c = observed_order(ns, err)
    assert p == pytest.approx(1.5, rel=1e-10)
    assert c == pytest.approx(3.0, rel=1e-10)


def test_observed_order_skips_unusable_entries_and_needs_two_points():
    ns = [20, 40, 80, 160, 320]
    err = [2.0 * n ** -2.0 for n in ns]
    err[1], err[3] = math.nan, 0.0  # nan and exact zeros are left out
    p, c = observed_order(ns, err)
    assert p == pytest.approx(2.0, rel=1e-10) and c == pytest.approx(2.0, rel=1e-10)
    assert all(math.isnan(v) for v in observed_order([40], [1e-3]))
    assert all(math.isnan(v) for v in observed_order([40, 80], [1e-3, math.nan]))
    assert all(math.isnan(v) for v in observed_order([40, 40], [1e-3, 2e-3]))  # one resolution twice


def test_relative_errors_of_analytic_curves_and_nan_outside():
    t = np.linspace(0.0, 4.0, 4001)  # fine sampling: linear interpolation error <= dt^2 / 8 |y''| ~ 1e-6
    t_ref = np.linspace(0.0, 3.0, 1201)  # a shorter, differently sampled reference
    got = relative_errors(t, np.exp(-t), t_ref, np.exp(-1.1 * t_ref), [0.0, 0.5, 1.234, 3.0, 3.5, -0.1])
    for tt in (0.0, 0.5, 1.234, 3.0):
        assert got[tt] == pytest.approx(math.exp(0.1 * tt) - 1.0, abs=5e-6)
    assert math.isnan(got[3.5])  # beyond the reference
    assert math.isnan(got[-0.1])  # before both
    assert math.isnan(relative_errors(t_ref, np.exp(-t_ref), t, np.exp(-t), [3.5])[3.5])  # beyond the run itself


# ---- the filter and k2_resolved on a hand-made SPH-like dataset ----

N_LATTICE = 60
K_PI2 = 2.0 * math.pi ** 2  # |k|^2 of sin(pi x) cos(pi y): Z / E = 2 pi^2, integer-wavenumber k2 = 2


def _cell_dataset(n=N_LATTICE, noise=0.0, seed=0, walls=0):
    """Lattice of n x n fluid particles in [-1, 1]^2 (dp = 2/n, h = 1.95 dp, rho = 1000, kind 0) carrying the
    cell u = sin(pi x) cos(pi y), v = -cos(pi x) sin(pi y), plus white particle noise of RMS speed ``noise``
    times the field's RMS speed. ``walls`` layers of kind-1 particles outside carry the noise-free field, as a
    run's wall particles carry the wall velocity: the least-squares fits of the fluid next to the edge are full.
    """
    dp = 2.0 / n
    c = -1.0 + dp * (np.arange(-walls, n + walls) + 0.5)
    X, Y = np.meshgrid(c, c)
    x, y = X.ravel(), Y.ravel()
    kind = np.where((np.abs(x) < 1) & (np.abs(y) < 1), 0, 1)
    u = np.sin(math.pi * x) * np.cos(math.pi * y)
    v = -np.cos(math.pi * x) * np.sin(math.pi * y)
    f = kind == 0
    if noise:
        d = np.random.default_rng(seed).standard_normal((2, f.sum()))
        d *= noise * math.sqrt(np.mean(u[f] ** 2 + v[f] ** 2) / np.mean(d[0] ** 2 + d[1] ** 2))
        u[f] += d[0]
        v[f] += d[1]
    snap = lambda a: (("snapshot", "particle"), np.asarray(a, float)[None, :])  # noqa: E731
    ds = xr.Dataset({"x": snap(x), "y": snap(y), "u": snap(u), "v": snap(v), "rho": snap(np.full(x.size, 1000.0)),
                     "kind": ("particle", kind.astype(np.int8)),
                     "kinetic_energy": ("time", [2000.0, 1900.0]), "angular_momentum": ("time", [0.0, 10.0])},
                    coords={"time": [0.0, 1.0], "snapshot_time": ("snapshot", [0.0])})
    ds.attrs.update(dp=dp, h=1.95 * dp, rho_ref=1000.0, domain_xmin=-1.0, domain_xmax=1.0, domain_ymin=-1.0,
                    domain_ymax=1.0, config=yaml.safe_dump({"n": n, "method": "test"}))
    return ds


def _one(ser, name):
    return float(ser[name].values[0])


def test_filter_keeps_constant_and_linear_fields():
    dp = 2.0 / 40
    c = -1.0 + dp * (np.arange(40) + 0.5)
    X, Y = np.meshgrid(c, c)
    x, y = X.ravel(), Y.ravel()
    ub, vb = filtered_velocity(x, y, np.full(x.size, 0.7), np.full(x.size, -1.2), dp * dp, 3.9 * dp)
    assert np.allclose(ub, 0.7, atol=1e-13) and np.allclose(vb, -1.2, atol=1e-13)
    ub, _ = filtered_velocity(x, y, 0.3 + 2.0 * x - y, 0 * x, dp * dp, 3.9 * dp)
    inner = (np.abs(x) < 1 - 4 * dp) & (np.abs(y) < 1 - 4 * dp)  # symmetric neighbourhoods
    assert np.allclose(ub[inner], (0.3 + 2.0 * x - y)[inner], atol=1e-12)


@pytest.mark.parametrize("walls", [0, 4])
def test_k2_without_noise_agrees_with_the_cell(walls):
    ser = sph_series(_cell_dataset(walls=walls))
    k2, k2r = _one(ser, "k2"), _one(ser, "k2_resolved")
    assert k2 == pytest.approx(2.0, rel=0.06) and k2r == pytest.approx(2.0, rel=0.04)
    assert _one(ser, "noise_fraction") < 0.03  # only the smoothing loss of the resolved cell
    if walls:  # full fits everywhere: the second-order smoothing factors of the module docstring
        kr2 = K_PI2 * (2 * 1.95 * 2.0 / N_LATTICE) ** 2
        assert k2 == pytest.approx(2.0 * (1 - kr2 / 12) ** 2, rel=0.01)
        assert k2r == pytest.approx(2.0 * (1 - kr2 / 12) ** 2 / (1 - 5 * kr2 / 144) ** 2, rel=0.01)
        assert _one(ser, "noise_fraction") == pytest.approx(1 - (1 - 5 * kr2 / 144) ** 2, rel=0.15)


def test_k2_resolved_removes_the_noise_energy_bias():
    amp = 0.2
    f = amp ** 2 / (1 + amp ** 2)  # energy fraction of the injected noise
    clean = sph_series(_cell_dataset(walls=4))
    noisy = sph_series(_cell_dataset(noise=amp, seed=7, walls=4))
    raw_bias = _one(noisy, "k2") / _one(clean, "k2") - 1.0
    res_bias = _one(noisy, "k2_resolved") / _one(clean, "k2_resolved") - 1.0
    # raw Z/E: the noise energy is in E, only a fraction of ~ f/4 of its enstrophy gets through the fit
    assert -1.2 * f < raw_bias < -0.5 * f
    assert abs(res_bias) < 0.5 * f  # k2_resolved: the energy side removed; what remains is that leak
    assert _one(noisy, "k2_resolved") == pytest.approx(_one(clean, "k2_resolved"), rel=0.1)
    extra = _one(noisy, "noise_fraction") - _one(clean, "noise_fraction")
    assert 0.75 * f < extra < 1.02 * f  # the filter keeps only ~1/N_eff of the noise energy
    assert _one(noisy, "noise_fraction") == pytest.approx(f, abs=0.03)


def test_noise_without_walls_still_caught_by_k2_resolved():
    """All particles fluid (kind 0), as a bare lattice: one-sided fits at the edges let more noise into Z, so
    the raw bias is smaller, but k2_resolved stays within 10 % of the noise-free value."""
    clean = sph_series(_cell_dataset())
    noisy = sph_series(_cell_dataset(noise=0.2, seed=3))
    assert _one(noisy, "k2") < _one(clean, "k2")
    assert _one(noisy, "k2_resolved") == pytest.approx(_one(clean, "k2_resolved"), rel=0.1)
    assert _one(noisy, "noise_fraction") == pytest.approx(0.04 / 1.04, abs=0.03)


def test_sph_series_time_axis_uses_the_continuum_inertia():
    ds = _cell_dataset(n=20)
    ser = sph_series(ds)
    assert ser["energy_norm"].values.tolist() == pytest.approx([1.0, 0.95])
    # L~ = L / sqrt(2 KE I), I = 8 rho_ref / 3 on [-1, 1]^2
    assert ser["L_tilde"].values[1] == pytest.approx(10.0 / math.sqrt(2 * 1900.0 * 8000.0 / 3.0))
    assert ser.attrs["n"] == 20 and ser.attrs["method"] == "test"


# ---- order_table on a synthetic table ----

def test_order_table_fits_each_option_with_two_resolutions():
    rows = []
    for n in (20, 40, 80):
        rows.append({"label": f"a{n}", "option": "a", "n": n, "err_E_t1": 0.5 * n ** -2.0, "err_E_t2": -n ** -1.0,
                     "err_k2_t1": 0.3})
    rows.append({"label": "b40", "option": "b", "n": 40, "err_E_t1": 0.1, "err_E_t2": 0.1, "err_k2_t1": 0.3})
    out = order_table(pd.DataFrame(rows))
    assert list(out["option"]) == ["a"]  # b has a single resolution
    row = out.iloc[0]
    assert row["p_err_E_t1"] == pytest.approx(2.0) and row["C_err_E_t1"] == pytest.approx(0.5)
    assert row["p_err_E_t2"] == pytest.approx(1.0)
    assert row["ns"] == "20,40,80" and row["n_runs"] == 3
    assert "p_err_k2_t1" not in out.columns  # only the requested prefixes
    assert order_table(pd.DataFrame(rows[-1:])).empty


# ---- tiny real runs of both solvers from one field file ----

def _cli(args, cwd):
    env = dict(os.environ, NUMBA_NUM_THREADS="1",
               PYTHONPATH=os.pathsep.join([str(REPO)] + [p for p in [os.environ.get("PYTHONPATH")] if p]))
    res = subprocess.run([sys.executable, "-m", "solver.cli"] + [str(a) for a in args], cwd=cwd, env=env,
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    return res


T_END = 0.05


@pytest.fixture(scope="session")
def same_field_runs(tmp_path_factory):
    """A thesis field (n 40, modes 8), an SPH run from it (n 16, t_end 0.05, snapshots 0, 0.025, 0.05) and a
    spectral run from it (16 modes, same t_end, snapshot 0.025), made with the solver's own entry points."""
    from solver import spectral
    from solver.scenes import fields

    d = tmp_path_factory.mktemp("same_field")
    field = d / "f.nc"
    _cli(["field", "thesis", "--n", 40, "--modes", 8, "--out", field], d)
    _cli(["run", "decaying_box", "--set", f"initial_field={field}", "--set", "n=16", "--set", f"t_end={T_END}",
          "--set", "n_snapshots=2", "--out", d / "sph.nc", "--quiet"], d)
    x, y, u, v = fields.read_field(field)
    box = spectral.SpectralBox(16, 1.0 / 1500.0)
    psi0 = box.project_velocity(x, y, u, v)
    dt = 0.5 / (16 * float(np.sqrt(np.max(u * u + v * v))))  # as the spectral CLI's automatic step, cfl 0.5
    spectral.run(box, psi0, dt, T_END, snapshot_times=[T_END / 2], grid_points=17).to_netcdf(d / "spec.nc")
    sph = xr.open_dataset(d / "sph.nc")
    spec = xr.open_dataset(d / "spec.nc")
    yield sph, spec
    sph.close()
    spec.close()


def test_series_of_real_runs(same_field_runs):
    sph, spec = same_field_runs
    ser = sph_series(sph)
    assert ser["energy_norm"].values[0] == 1.0
    assert np.all(np.isfinite(ser["L_tilde"].values)) and np.all(np.isfinite(ser["k2_resolved"].values))
    assert np.all((ser["noise_fraction"].values > 0) & (ser["noise_fraction"].values < 1))
    assert ser["snapshot_time"].values[-1] == pytest.approx(T_END)
    sp = spectral_series(spec)
    assert sp["energy_norm"].values[0] == 1.0
    # the snapshot k2 is the series' value at the snapshot times; the file's k2 is Z / E / pi^2
    i = int(np.argmin(np.abs(sp["time"].values - sp["snapshot_time"].values[1])))  # snapshots fall on steps
    assert sp["snap_k2"].values[1] == pytest.approx(float(sp["k2"].values[i]), rel=1e-12)
    assert sp["k2"].values == pytest.approx(spec["k2"].values, rel=1e-12)
    assert np.all(sp["energy_norm"].values[1:] < 1.0)  # viscous decay


def test_comparison_table_of_real_runs(same_field_runs):
    sph, spec = same_field_runs
    runs = [{"label": "n16", "option": "sphmix", "ds": sph}, {"label": "n16b", "option": "other", "n": 16,
                                                              "method": "x", "ds": sph}]
    table = comparison_table(runs, spec, times=(T_END / 2, T_END, 1.0))
    assert len(table) == 2 and list(table["label"]) == ["n16", "n16b"]
    expected = ["label", "option", "method", "n", "max_dL_tilde", "t_common", "max_density_error",
                "max_energy_residual_rel", "step_time_ms", "cost_cpu_s", "n_steps", "t_end", "cost_per_time_unit_cpu_s"]
    for t in ("0.025", "0.05", "1"):
        expected += [f"err_E_t{t}", f"err_k2_t{t}", f"err_k2res_t{t}", f"noise_t{t}"]
    assert set(expected) <= set(table.columns)
    row = table.iloc[0]
    assert row["n"] == 16 and row["method"] == "sphmix" and table.iloc[1]["method"] == "x"
    for c in ("err_E_t0.05", "err_k2_t0.05", "err_k2res_t0.05", "err_E_t0.025", "err_k2_t0.025", "max_dL_tilde",
              "max_density_error", "max_energy_residual_rel", "step_time_ms", "cost_cpu_s"):
        assert math.isfinite(row[c]), c
    assert all(math.isnan(row[f"{p}_t1"]) for p in ("err_E", "err_k2", "err_k2res", "noise"))  # beyond both runs
    # the E error at t_end by hand from the two files
    e_sph = sph["kinetic_energy"].values[-1] / sph["kinetic_energy"].values[0]
    e_spec = spec["energy"].values[-1] / spec["energy"].values[0]
    assert row["err_E_t0.05"] == pytest.approx(e_sph / e_spec - 1.0, rel=1e-9)
    assert row["t_common"] == pytest.approx(T_END) and row["t_end"] == pytest.approx(T_END)
    assert row["cost_per_time_unit_cpu_s"] == pytest.approx(row["cost_cpu_s"] / T_END)
    assert row["step_time_ms"] == pytest.approx(1e3 * sph.attrs["step_time_median_s"])
    assert row["n_steps"] == sph.attrs["n_steps"]
    assert table.attrs["spectral_n_modes"] == 16
    # the L~ gap at t = 0 (same field, same normalisation) is one of the gaps the maximum is taken over
    assert row["max_dL_tilde"] >= abs(sph_series(sph)["L_tilde"].values[0] - spec["L_tilde"].values[0]) - 1e-12


def test_summary_bundles_series_table_and_orders(same_field_runs):
    sph, spec = same_field_runs
    out = same_field_summary([{"label": "a", "option": "o", "ds": sph}], spec, times=(T_END,))
    assert set(out) == {"spectral", "runs", "table", "orders"}
    assert list(out["runs"]) == ["a"] and len(out["table"]) == 1
    assert out["orders"].empty  # one resolution: no order
    assert out["table"]["err_E_t0.05"].iloc[0] == pytest.approx(
        comparison_table([{"label": "a", "option": "o", "ds": sph}], spec, times=(T_END,))["err_E_t0.05"].iloc[0])
