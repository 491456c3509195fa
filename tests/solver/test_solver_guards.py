"""Guards: numerical failure (exit 3, last good state beside the output) and the stiffness refusal (exit 2);
the time-step conditions against the thesis' formulas."""
import numpy as np
import pytest
import xarray as xr

import solver
from solver.runner import Runner, check_stiffness

# time-step factors as the thesis prints them (Section 2.7), not the solver's parameter defaults
COURANT = 0.8  # (2.7.12): dt1 = min_a 0.8 h_a / v_sig, v_sig = c_a + c_b
VISCOUS = 0.125  # (2.7.13): dt2 = min_a 0.125 h_a^2 / nu (Morris et al. 1997)
FORCE = 0.25  # not in the thesis (its (2.7.14) is for boundary-force particles): Monaghan (1992), Morris et al.
#               (1997) dt3 = 0.25 min_a sqrt(h / |f_a|)
# The artificial-viscosity forms (2.5.14), (2.5.17), (2.5.18) expand to nu lap(v) + 2 nu grad(div v)
# (solver/viscosity.py): compressive modes diffuse at 3 nu, and (2.7.13) must hold for that diffusivity; so
# must the extrapolated first-order wall (its beta stiffens the wall rows). Morris' (2.5.19) in a periodic box: nu.
BULK = 3.0


def _tait_sound_speed(rho, c0, rho0):
    """(2.5.6)-(2.5.7): P = B ((rho/rho0)^7 - 1), B = rho0 c0^2 / 7, so c^2 = dP/drho = c0^2 (rho/rho0)^6."""
    return c0 * (rho / rho0) ** 3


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
    r = cli("run", "taylor_green", "--set", "re=0.001", "--out", "stiff.nc")
    assert r.returncode == 2
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    assert "stiff" in lines[0]
    assert "viscous" in lines[0] and "2.7.13" in lines[0]  # the limiting condition is named
    assert "Traceback" not in r.stderr
    assert list(tmp_path.iterdir()) == []


def test_stiffness_estimate_api():
    sim = solver.build("taylor_green", {"re": 0.001})
    with pytest.raises(solver.InputError, match="stiff"):
        check_stiffness(sim)
    # the estimate is t_end / dt with the viscous limit (2.7.13) (nu = 1/re = 1000, h = 1.95/50; the sphmix preset's
    # Morris form diffuses with nu itself, the signal form's compressive modes with 3 nu)
    lim = sim.timestep_limits()
    assert min(lim, key=lim.get).startswith("viscous")
    assert sim.params["viscosity"] == "morris"
    assert lim["viscous (2.7.13)"] == pytest.approx(VISCOUS * (1.95 / 50) ** 2 / 1000.0, rel=1e-12)
    signal = solver.build("taylor_green", {"re": 0.001, "viscosity": "monaghan_signal"}).timestep_limits()
    assert signal["viscous (2.7.13)"] == pytest.approx(VISCOUS * (1.95 / 50) ** 2 / (BULK * 1000.0), rel=1e-12)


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


@pytest.mark.parametrize("scene,overrides,bulk", [
    ("taylor_green", {"nx": 16, "viscosity": "monaghan_signal"}, BULK),
    ("taylor_green", {"nx": 16, "re": 0.5, "viscosity": "monaghan_signal"}, BULK),
    ("taylor_green", {"nx": 16, "viscosity": "morris", "re": 0.5}, 1.0),
    ("poiseuille", {"ny": 10, "viscosity": "morris"}, BULK)], ids=["signal", "signal-re0.5", "morris", "walled-morris"])
def test_adaptive_dt_is_the_smallest_limit(scene, overrides, bulk):
    """(2.7.12) Courant 0.8 h / (c_a + c_b) at the largest sound speed, (2.7.13) viscous 0.125 h^2 / (bulk nu)
    and the force condition 0.25 sqrt(h / max|a|): each exactly, and the adaptive step is their minimum and
    names its limiter."""
    sim = solver.build(scene, overrides)
    n = sim.n_real
    if scene == "taylor_green":  # U = L = 1, nu = 1/re, h = h_over_dp dp, c0 = sound_speed U
        assert sim.nu == 1.0 / overrides.get("re", 100.0) and sim.h == pytest.approx(1.95 / 16, rel=1e-14)
        assert sim.eos.c0 == 10.0
    lim = sim.timestep_limits()
    c_max = _tait_sound_speed(max(float(sim.rho[:n].max()), sim.rho_fluid), sim.eos.c0, sim.eos.rho0)
    assert lim["courant (2.7.12)"] == pytest.approx(COURANT * sim.h / (2 * c_max), rel=1e-12)
    assert lim["viscous (2.7.13)"] == pytest.approx(VISCOUS * sim.h ** 2 / (bulk * sim.nu), rel=1e-12)
    amax = float(np.max(np.hypot(sim.ax[:n], sim.ay[:n])))
    if scene == "taylor_green":
        assert lim["force"] == pytest.approx(FORCE * np.sqrt(sim.h / amax), rel=1e-9)
    else:  # the channel starts at rest and uniform: no acceleration but the body force, no force condition
        assert amax == 0.0 and "force" not in lim
    dt = sim.next_dt()
    assert dt == min(lim.values())
    assert sim.dt_limiter == min(lim, key=lim.get)
    sim.advance(1)
    assert sim.last_dt == dt
