"""Validation scenes at small size against their analytic solutions (Morris, Fox & Zhu 1997 start-up
Couette and Poiseuille flows), and the lid-driven cavity as a behaviour check."""
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

import solver
from analysis.validation_errors import run_error
from analysis.validation_reference import analytic_couette, analytic_poiseuille
from solver.runner import Runner

REPO = Path(__file__).resolve().parents[2]
# the deliverable: transient profiles within targets.profile_rel (2 %) of the peak speed
PROFILE_REL = float(yaml.safe_load((REPO / "config" / "config.yaml").read_text())["targets"]["profile_rel"])
# the validation baseline's method (config validation.baseline: sphmix, wendland_c2, h/dp = 1.95, Morris' viscosity)
CHANNEL = {"t_end": 0.1, "snapshot_times": [0.05], "method": "sphmix", "kernel": "wendland_c2", "h_over_dp": 1.95,
           "viscosity": "morris"}
# Observed profile errors (t = 0.05, 0.1), first-order walls: ny 10: couette 1.47 %, 1.02 %, poiseuille 1.40 %, 1.94 %;
# ny 20: 0.50 %, 0.37 % and 0.48 %, 0.68 %; ny 40: 0.19 %, 0.15 % and 0.17 %, 0.26 %. So the halving ratio is
# 2.45-2.95 (order 1.3-1.6) over ny 10-40; zeroth-order walls converge at first order (ratio 1.83-1.99).
# A ratio above 2^1.25 is what a scheme of order > 1 must show and a first-order error fails.
MIN_RATIO = 2.0 ** 1.25


def _run(scene, overrides, path):
    sim = solver.build(scene, overrides)
    Runner(sim, path, quiet=True).run()
    with xr.open_dataset(path) as ds:
        ds.load()
    return sim, ds


def _check_profile_against_own_analytic(ds, scene):
    """Recompute the error of the final snapshot directly (not through run_error) as a cross-check."""
    nu, L = float(ds.attrs["nu"]), float(ds.attrs["domain_ymax"]) - float(ds.attrs["domain_ymin"])
    snap = ds.isel(snapshot=-1)
    fluid = ds["kind"].values == 0
    y = snap["y"].values[fluid] - float(ds.attrs["domain_ymin"])
    u = snap["u"].values[fluid]
    t = float(snap["snapshot_time"])
    if scene == "couette":
        ue = analytic_couette(y, t, nu, L, 1.25e-5)
        peak = 1.25e-5
    else:
        ue = analytic_poiseuille(y, t, nu, L, 1e-4)
        peak = 1e-4 * L ** 2 / (8 * nu)
    return float(np.sqrt(np.mean((u - ue) ** 2)) / peak)


@pytest.mark.parametrize("scene", ["couette", "poiseuille"])
def test_channel_start_up_profile_within_target(scene, tmp_path):
    """At ny = 20 the baseline meets the deliverable's 2 % with room (measured max 0.50 % couette, 0.68 %
    poiseuille), so the target itself is the band."""
    sim, ds = _run(scene, dict(CHANNEL, ny=20), tmp_path / f"{scene}.nc")
    assert np.allclose(ds["snapshot_time"].values, [0.0, 0.05, 0.1], rtol=0, atol=1e-12)
    err = run_error(ds)
    times = [t for t, _ in err["profile_errors"]]
    assert times == pytest.approx([0.05, 0.1])
    assert err["profile_errors"][-1][1] == pytest.approx(_check_profile_against_own_analytic(ds, scene), rel=1e-9)
    # the flow is a shear flow: no vertical velocity to speak of
    assert err["vertical_velocity_rms"] < 1e-3
    for t, e in err["profile_errors"]:
        assert e < PROFILE_REL, (t, e)


@pytest.mark.parametrize("scene", ["couette", "poiseuille"])
def test_channel_error_converges(scene, tmp_path):
    """Halving dp (ny 10 -> 20) divides the profile error at every snapshot by more than 2^1.25, i.e. the
    observed order is above 1 (measured 1.47-1.56: ratios 2.77-2.95), so a first-order error fails. Control:
    zeroth-order walls (wall particles simply carry the wall velocity) converge at first order and fail the same
    bound; at ny = 20 the first-order wall treatment (wall_order=1, Morris et al. 1997) beats them."""
    errs, zeroth = {}, {}
    for ny in (10, 20):
        _, ds = _run(scene, dict(CHANNEL, ny=ny), tmp_path / f"{scene}{ny}.nc")
        errs[ny] = dict(run_error(ds)["profile_errors"])
        _, ds = _run(scene, dict(CHANNEL, ny=ny, wall_order=0), tmp_path / f"{scene}{ny}_w0.nc")
        zeroth[ny] = dict(run_error(ds)["profile_errors"])
    for t in (0.05, 0.1):
        assert errs[10][t] / errs[20][t] > MIN_RATIO, (t, errs)
        assert zeroth[10][t] / zeroth[20][t] < MIN_RATIO, (t, zeroth)  # first order: the bound can fail
        assert errs[20][t] < zeroth[20][t], (t, errs[20], zeroth[20])


def test_channel_flow_direction_and_symmetry(tmp_path):
    """Poiseuille: flow in +x, symmetric about the centre line; Couette: monotone in y, bounded by the wall."""
    sim, ds = _run("poiseuille", dict(CHANNEL, ny=20), tmp_path / "p.nc")
    p = sim.particles()
    f = p["kind"] == 0
    y, u = p["y"][f], p["u"][f]
    assert np.all(u > 0)
    rows = np.round(y / sim.dp - 0.5).astype(int)
    prof = np.array([u[rows == k].mean() for k in range(20)])
    np.testing.assert_allclose(prof, prof[::-1], rtol=1e-6)
    assert np.argmax(prof) in (9, 10)
    sim, ds = _run("couette", dict(CHANNEL, ny=20), tmp_path / "c.nc")
    p = sim.particles()
    f = p["kind"] == 0
    rows = np.round(p["y"][f] / sim.dp - 0.5).astype(int)
    prof = np.array([p["u"][f][rows == k].mean() for k in range(20)])
    assert np.all(np.diff(prof) > 0)
    assert 0 < prof[0] and prof[-1] < 1.25e-5


def test_lid_driven_cavity_runs_and_lid_drags_fluid(tmp_path):
    sim, ds = _run("lid_driven_cavity", {"nx": 20, "re": 100, "t_end": 2.0}, tmp_path / "cav.nc")
    assert float(ds["snapshot_time"].values[-1]) == 2.0
    p = sim.particles()
    fluid = p["kind"] == 0
    top = fluid & (p["y"] > 1.0 - 2.0 * sim.dp)
    assert top.sum() >= 20
    assert p["u"][top].mean() > 0.1  # the lid (speed +1) drags the fluid below it in +x
    bottom = fluid & (p["y"] < 0.5)
    assert p["u"][bottom].mean() < 0  # ... and the return flow of the vortex runs in -x
    for k in ("momentum_x", "momentum_y", "kinetic_energy", "max_density_error"):
        assert np.all(np.isfinite(ds[k].values))
    assert float(ds["max_density_error"].values.max()) < sim.params["density_bound"]
    walls = p["kind"] == 1
    # the walls are not pushed around: wall densities stay near the fluid density too
    assert np.max(np.abs(p["rho"][walls] - 1.0)) < sim.params["density_bound"]
