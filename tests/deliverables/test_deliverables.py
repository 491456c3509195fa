"""The chapter 2 validation deliverables, checked on REAL solver runs against the targets config/config.yaml declares.

Each run is made exactly as the workflow makes it: `sphmix run <scene>` with the overrides of
workflow/rules/common.smk:run_overrides (validation.baseline, then the scene's validation params, then the reference
variant's keys, then the resolution), formatted as its cli_sets does. The error is the workflow's own
(analysis.validation_errors.run_error, as analyse_validation / extract_cavity_centreline use it), and the verdict is the
report's rule for "meets target" (analysis.targets: scene_tolerance, verdict_value and meets, which every report
table uses): value <= tolerance, where the value is `error` for Taylor-Green and the channels and the largest
pointwise deviation `max_error` for the cavity.

Every run is made once per module (cached in a module-scoped fixture under tmp_path_factory): Taylor-Green nx = 50
and at targets.taylor_green_nx, Couette and Poiseuille ny = 40 (a few s each), the cavity nx = 50 (~40 s on 2 numba
threads). Controls show each check can fail: the same comparison against a wrong reference (nu or the Ghia Re)
must exceed the target. Marked slow: part of the default `pytest` run (CI); `pytest -m "not slow"` skips them.
"""
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr
import yaml

from analysis.targets import meets, scene_tolerance, verdict_value
from analysis.validation_errors import run_error
from analysis.validation_fields import scene_config

pytestmark = pytest.mark.slow

REPO = Path(__file__).resolve().parents[2]
CONFIG_FILE = REPO / "config" / "config.yaml"
SPHMIX = REPO / ".venv" / "bin" / "sphmix"
RESOLUTION_KEY = {"taylor_green": "nx", "couette": "ny", "poiseuille": "ny", "lid_driven_cavity": "nx"}

# The deliverables' resolutions (the Taylor-Green target resolution targets.taylor_green_nx is checked as well)
TG_NX = 50
CHANNEL_NY = 40
CAVITY_NX = 50
# Controls: a reference viscosity 50% too high; the cavity against Ghia et al.'s other table, Re = 1000
WRONG_NU_FACTOR = 1.5
WRONG_GHIA_RE = 1000


def _config():
    with open(CONFIG_FILE) as fh:
        return yaml.safe_load(fh)


CONFIG = _config()
TARGETS = CONFIG["targets"]
VALIDATION = CONFIG["validation"]
REFERENCE_VARIANT = VALIDATION.get("reference_variant", "baseline")


def run_overrides(scene, resolution):
    """common.smk:run_overrides("validation", scene, reference variant, res): the --set mapping of one run."""
    spec = VALIDATION["scenes"][scene]
    assert int(resolution) in [int(n) for n in spec["resolutions"]], (
        f"{scene} {RESOLUTION_KEY[scene]}={resolution} is not a run of the workflow's ladder {spec['resolutions']}")
    out = dict(VALIDATION["baseline"])
    out.update(spec.get("params") or {})
    out.update(VALIDATION.get("variants", {}).get(REFERENCE_VARIANT) or {})
    out[RESOLUTION_KEY[scene]] = int(resolution)
    return out


def _yaml_value(value):
    """common.smk:_yaml_value: a value as the CLI's YAML-scalar parser reads it back exactly."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, float):
        text = repr(value)
        mantissa, _, exponent = text.partition("e")
        if exponent and "." not in mantissa:
            text = f"{mantissa}.0e{exponent if exponent[0] in '+-' else '+' + exponent}"
        return text
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    return str(value)


def _sphmix():
    return [str(SPHMIX)] if SPHMIX.exists() else [sys.executable, "-m", "solver.cli"]


@pytest.fixture(scope="module")
def real_run(tmp_path_factory):
    """real_run(scene, resolution) -> path of the finished run's netCDF file; each run is made once per module."""
    root = tmp_path_factory.mktemp("deliverables")
    made = {}

    def run(scene, resolution):
        key = (scene, int(resolution))
        if key not in made:
            overrides = run_overrides(scene, resolution)
            out = root / f"{scene}_{RESOLUTION_KEY[scene]}{int(resolution)}.nc"
            sets = [a for k, v in sorted(overrides.items()) for a in ("--set", f"{k}={_yaml_value(v)}")]
            env = dict(os.environ)
            env.setdefault("NUMBA_NUM_THREADS", "2")
            env.update(OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
            proc = subprocess.run(_sphmix() + ["run", scene, *sets, "--out", str(out), "--quiet"], cwd=root,
                                  capture_output=True, text=True, timeout=900, env=env)
            assert proc.returncode == 0, f"sphmix run {scene} {' '.join(sets)} exited {proc.returncode}:\n" \
                                         f"{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}"
            made[key] = (out, overrides)
        return made[key][0]

    return run


def _load(path):
    with xr.open_dataset(path) as ds:
        ds.load()
    return ds


def _finished_error(path, scene, resolution):
    """run_error of a run, after checking it is the run the workflow makes: finished (no guard stop), the
    baseline settings resolved into its config, the resolution asked for, at its t_end."""
    ds = _load(path)
    err = run_error(ds)
    assert not err["stopped"], f"{scene} was stopped by a guard: {err['status']}"
    cfg = scene_config(ds)
    for k, v in run_overrides(scene, resolution).items():
        assert cfg[k] == pytest.approx(v) if isinstance(v, float) else cfg[k] == v, (k, cfg[k], v)
    assert int(err["resolution"]) == int(resolution)
    assert float(ds["snapshot_time"].values[-1]) == pytest.approx(float(cfg["t_end"]))
    return ds, err


def _with_attrs(ds, **attrs):
    """A shallow copy of ds with some global attributes replaced (the data is shared, the run is not redone)."""
    out = ds.copy()
    out.attrs = {**ds.attrs, **attrs}
    return out


def _report(label, value, target):
    print(f"\n{label}: {100 * value:.3f}% (target {100 * target:g}%)")


# ------------------------------------------------------------------------------------------------ Taylor-Green
TG_RESOLUTIONS = sorted({TG_NX, int(TARGETS["taylor_green_nx"])})


@pytest.mark.parametrize("nx", TG_RESOLUTIONS)
def test_taylor_green_decay_rate_within_target(real_run, nx):
    ds, err = _finished_error(real_run("taylor_green", nx), "taylor_green", nx)
    assert float(err["re"]) == pytest.approx(float(TARGETS["taylor_green_re"]))
    tol = scene_tolerance("taylor_green", TARGETS)
    _report(f"Taylor-Green nx={nx} decay-rate error", err["error"], tol)
    assert meets(verdict_value(err, "taylor_green"), tol), (
        f"Taylor-Green nx={nx}: |k/k_exact - 1| = {err['error']:.4g} > {tol:g} "
        f"(k = {err['decay_rate']:.5g}, k_exact = {err['decay_rate_exact']:.5g})")


def test_taylor_green_control_wrong_nu_fails(real_run):
    """The same run judged against the decay rate 16 pi^2 nu of a 50% too high nu must miss the target."""
    ds, _ = _finished_error(real_run("taylor_green", TG_NX), "taylor_green", TG_NX)
    wrong = run_error(_with_attrs(ds, nu=float(ds.attrs["nu"]) * WRONG_NU_FACTOR))
    tol = float(TARGETS["taylor_green_decay_rel"])
    _report(f"control: Taylor-Green nx={TG_NX} vs nu x {WRONG_NU_FACTOR}", wrong["error"], tol)
    assert wrong["error"] > tol


# ------------------------------------------------------------------------------------------------ channels
@pytest.mark.parametrize("scene", ["couette", "poiseuille"])
def test_channel_profile_within_target(real_run, scene):
    ds, err = _finished_error(real_run(scene, CHANNEL_NY), scene, CHANNEL_NY)
    tol = scene_tolerance(scene, TARGETS)
    _report(f"{scene} ny={CHANNEL_NY} profile L2 error (max over snapshots)", err["error"], tol)
    assert len(err["profile_errors"]) >= 4, err["profile_errors"]  # Morris et al.'s four times and t_end
    assert meets(verdict_value(err, scene), tol), (
        f"{scene} ny={CHANNEL_NY}: profile error {err['error']:.4g} > {tol:g}; per snapshot {err['profile_errors']}")


@pytest.mark.parametrize("scene", ["couette", "poiseuille"])
def test_channel_control_wrong_nu_fails(real_run, scene):
    """The same profiles against the start-up solution of a 50% too high nu must miss the target."""
    ds, _ = _finished_error(real_run(scene, CHANNEL_NY), scene, CHANNEL_NY)
    wrong = run_error(_with_attrs(ds, nu=float(ds.attrs["nu"]) * WRONG_NU_FACTOR))
    tol = float(TARGETS["profile_rel"])
    _report(f"control: {scene} ny={CHANNEL_NY} vs nu x {WRONG_NU_FACTOR}", wrong["error"], tol)
    assert wrong["error"] > tol


# ------------------------------------------------------------------------------------------------ cavity
def test_cavity_centrelines_within_target(real_run):
    ds, err = _finished_error(real_run("lid_driven_cavity", CAVITY_NX), "lid_driven_cavity", CAVITY_NX)
    assert float(err["re"]) == pytest.approx(float(TARGETS["cavity_re"]))
    tol = scene_tolerance("lid_driven_cavity", TARGETS)
    _report(f"cavity nx={CAVITY_NX} centreline RMS deviation (not the verdict)", err["error"], tol)
    _report(f"cavity nx={CAVITY_NX} centreline max deviation (the report's verdict)", err["max_error"], tol)
    n_points = len(err["u_profile"]["y"]) + len(err["v_profile"]["x"])
    assert n_points >= 20, n_points  # Ghia's interior points on both centrelines
    assert verdict_value(err, "lid_driven_cavity") == err["max_error"]
    assert meets(err["max_error"], tol), (
        f"cavity nx={CAVITY_NX}: max |SPH - Ghia| / U_lid = {err['max_error']:.4g} > {tol:g} "
        f"(RMS {err['error']:.4g})")


def test_cavity_control_wrong_reference_fails(real_run):
    """The same centrelines against Ghia et al.'s Re = 1000 table must miss the target."""
    ds, _ = _finished_error(real_run("lid_driven_cavity", CAVITY_NX), "lid_driven_cavity", CAVITY_NX)
    cfg = scene_config(ds)
    assert float(cfg["re"]) != WRONG_GHIA_RE
    wrong = run_error(_with_attrs(ds, config=yaml.safe_dump({**cfg, "re": WRONG_GHIA_RE})))
    tol = float(TARGETS["cavity_rel"])
    _report(f"control: cavity nx={CAVITY_NX} vs Ghia Re={WRONG_GHIA_RE} (max)", wrong["max_error"], tol)
    assert wrong["max_error"] > tol
