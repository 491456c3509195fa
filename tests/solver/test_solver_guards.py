"""Guards: numerical failure (exit 3, last good state beside the output) and the stiffness refusal (exit 2)."""
import numpy as np
import pytest
import xarray as xr

import solver
from solver.runner import Runner, check_stiffness


def _cfl_dt(nx):
    sim = solver.build("taylor_green", {"nx": nx})
    return sim.timestep_limits()["courant (2.7.12)"]


def test_blow_up_raises_numerical_failure_api(tmp_path):
    dt = 10 * _cfl_dt(20)
    sim = solver.build("taylor_green", {"nx": 20, "dt": dt, "t_end": 2.0})
    with pytest.raises(solver.NumericalFailure) as e:
        sim.advance(200)
    assert e.value.step >= 1 and e.value.time > 0


def test_blow_up_exit_3_writes_only_finite_failed_file(cli, tmp_path):
    dt = 10 * _cfl_dt(20)
    r = cli("run", "taylor_green", "--set", "nx=20", "--set", f"dt={dt!r}", "--set", "t_end=2",
            "--out", "run.nc", "--quiet")
    assert r.returncode == 3, r.stderr
    assert "Traceback" not in r.stderr
    assert "numerical failure" in r.stderr
    assert not (tmp_path / "run.nc").exists()
    failed = tmp_path / "run.failed.nc"
    assert failed.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.failed.nc"]  # no temporaries, no checkpoint
    with xr.open_dataset(failed) as ds:
        ds.load()
    for name in list(ds.data_vars) + list(ds.coords):
        vals = np.asarray(ds[name].values)
        if vals.dtype.kind in "fiu":
            assert np.all(np.isfinite(vals)), name
    assert ds.sizes["snapshot"] >= 1
    # the last good state passed the guards
    assert float(np.max(np.abs(ds["rho"].values[-1] - 1.0))) <= 0.1


def test_stiff_case_refused_exit_2(cli, tmp_path):
    r = cli("run", "taylor_green", "--set", "re=0.01", "--out", "stiff.nc")
    assert r.returncode == 2
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    assert "stiff" in lines[0]
    assert "viscous" in lines[0] and "2.7.13" in lines[0]  # the limiting condition is named
    assert "Traceback" not in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_stiffness_estimate_api():
    sim = solver.build("taylor_green", {"re": 0.01})
    with pytest.raises(solver.InputError, match="stiff"):
        check_stiffness(sim)
    # the estimate is t_end / dt with the viscous limit (2.7.13) (nu = 100, h = 1.95/50)
    lim = sim.timestep_limits()
    assert min(lim, key=lim.get).startswith("viscous")
    assert lim["viscous (2.7.13)"] <= 0.125 * sim.h ** 2 / 100.0 * (1 + 1e-12)


def test_stiff_case_runs_when_allowed(cli, tmp_path):
    r = cli("run", "taylor_green", "--set", "re=0.01", "--set", "allow_stiff=true", "--set", "t_end=1e-5",
            "--out", "stiff.nc", "--quiet")
    assert r.returncode == 0, r.stderr
    with xr.open_dataset(tmp_path / "stiff.nc") as ds:
        assert float(ds["snapshot_time"].values[-1]) == 1e-5
        assert int(ds.attrs["n_steps"]) > 1
        assert np.all(np.isfinite(ds["kinetic_energy"].values))


def test_density_bound_guard(tmp_path):
    """A tight density bound stops a healthy run: the guard compares max |rho/rho_fluid - 1| with it."""
    sim = solver.build("taylor_green", {"nx": 16, "density_bound": 1e-6, "t_end": 0.05})
    out = tmp_path / "tg.nc"
    with pytest.raises(solver.NumericalFailure, match="density_bound"):
        Runner(sim, out, quiet=True).run()
    assert not out.exists()
    assert (tmp_path / "tg.failed.nc").exists()


@pytest.mark.parametrize("overrides", [{"nx": 16}, {"nx": 16, "re": 0.5}, {"nx": 16, "viscosity": "morris", "re": 0.5}])
def test_adaptive_dt_is_the_smallest_limit(overrides):
    """(2.7.12) Courant cfl h / (2 c_max), (2.7.13) viscous visc_factor h^2 / nu_eff, and the force condition;
    the adaptive step is their minimum and names its limiter."""
    sim = solver.build("taylor_green", overrides)
    lim = sim.timestep_limits()
    c_max = float(sim.eos.sound_speed(max(float(sim.rho[:sim.n_real].max()), sim.rho_fluid)))
    assert lim["courant (2.7.12)"] == pytest.approx(0.8 * sim.h / (2 * c_max), rel=1e-12)
    visc = lim["viscous (2.7.13)"]
    # between the plain (2.7.13) and a bulk-viscosity-aware 1/3 of it
    assert 0.125 * sim.h ** 2 / sim.nu / 3 * (1 - 1e-12) <= visc <= 0.125 * sim.h ** 2 / sim.nu * (1 + 1e-12)
    amax = float(np.max(np.hypot(sim.ax[:sim.n_real], sim.ay[:sim.n_real])))
    assert lim["force"] == pytest.approx(0.25 * np.sqrt(sim.h / amax), rel=1e-9)
    dt = sim.next_dt()
    assert dt == min(lim.values())
    assert sim.dt_limiter == min(lim, key=lim.get)
    sim.advance(1)
    assert sim.last_dt == dt
