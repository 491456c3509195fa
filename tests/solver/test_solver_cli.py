"""The command line of docs/interfaces.md: scenes listing, input errors (exit 2, one line, nothing touched),
and the netCDF layout of a successful run."""
import hashlib
import os

import numpy as np
import pytest
import xarray as xr
import yaml

SCENES = ["taylor_green", "couette", "poiseuille", "lid_driven_cavity", "decaying_box", "forced_box", "spinning_box",
          "twin_cam"]
TIME_VARS = ["kinetic_energy", "elastic_energy", "viscous_energy", "external_energy", "total_energy", "momentum_x",
             "momentum_y", "angular_momentum", "mean_density", "max_density_error", "dt"]
SNAP_VARS = ["x", "y", "u", "v", "rho", "p"]
ATTRS = ["scene", "config", "sphmix_version", "git_commit", "n_fluid", "n_boundary", "n_steps", "wall_time_s",
         "loop_time_s", "threads", "seed", "nu", "dp", "h", "rho_ref", "velocity_scale", "domain_xmin",
         "domain_xmax", "domain_ymin", "domain_ymax", "periodic_x", "periodic_y", "numba_version",
         "numpy_version", "ranks"]
COMMON_KEYS = ["kernel", "q0", "h_over_dp", "viscosity", "sound_speed", "density", "reinit_every", "rho0_ratio",
               "anticlump", "anticlump_n", "t_end", "seed", "dt", "cfl", "visc_factor", "force_factor",
               "n_snapshots", "snapshot_times", "diag_every", "checkpoint_interval", "max_steps", "allow_stiff",
               "density_bound", "wall_layers", "smoothing_length", "omega_correction"]
SCENE_KEYS = {"taylor_green": ["nx", "re"], "couette": ["ny", "nu", "width", "wall_speed"],
              "poiseuille": ["ny", "nu", "width", "body_force"], "lid_driven_cavity": ["nx", "re"],
              "decaying_box": ["n", "re", "modes", "projection", "initial_field"],
              "forced_box": ["n", "boundary", "nu", "v_m", "dt_factor", "forcing_amplitude", "forcing_tau",
                             "forcing_kmin", "forcing_kmax", "forcing_modes", "forcing_factor"],
              "spinning_box": ["n", "spin_amplitude", "spin_frequency", "re", "initial_rms", "modes", "frame", "v_m"],
              "twin_cam": ["n_across", "width", "barrel_radius", "cam_radius", "cam_angle", "rotation", "rpm", "spin_up",
                           "mu", "boundary", "boundary_spacing", "clearance"]}


def _one_line_error(r, *words):
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def test_scenes_lists_every_scene(cli):
    r = cli("scenes")
    assert r.returncode == 0, r.stderr
    listed = [ln.split()[0] for ln in r.stdout.splitlines() if ln.strip()]
    assert sorted(listed) == sorted(SCENES)


@pytest.mark.parametrize("scene", SCENES)
def test_scene_parameters_with_units(cli, scene):
    r = cli("scenes", scene)
    assert r.returncode == 0, r.stderr
    rows = {}
    for ln in r.stdout.splitlines():
        parts = ln.split()
        if parts:
            rows[parts[0]] = ln
    header = next(ln for ln in r.stdout.splitlines() if ln.split()[:1] == ["key"])
    assert "default" in header and "units" in header
    for key in COMMON_KEYS + SCENE_KEYS[scene]:
        assert key in rows, key
    if scene in ("couette", "poiseuille"):
        assert "m^2/s" in rows["nu"] and "m" in rows["width"].split()
        assert " s " in rows["t_end"] + " "


def test_unknown_scene(cli, tmp_path):
    _one_line_error(cli("scenes", "no_such_scene"), "no_such_scene")
    _one_line_error(cli("run", "no_such_scene", "--out", "x.nc"), "no_such_scene")
    assert list(tmp_path.iterdir()) == []


def test_unknown_key(cli, tmp_path):
    _one_line_error(cli("run", "couette", "--set", "foo=1", "--out", "x.nc"), "foo")
    assert list(tmp_path.iterdir()) == []


def test_bad_choice_names_key_and_allowed_values(cli):
    line = _one_line_error(cli("run", "couette", "--set", "kernel=gauss", "--out", "x.nc"), "kernel", "gauss")
    for k in ("cubic_spline", "wendland_c2", "generalised_cubic"):
        assert k in line
    line = _one_line_error(cli("run", "taylor_green", "--set", "viscosity=stokes", "--out", "x.nc"), "viscosity")
    for k in ("monaghan_signal", "monaghan_gingold", "cleary", "morris", "none"):
        assert k in line


@pytest.mark.parametrize("setting,key", [("nx=abc", "nx"), ("nx=2.5", "nx"), ("nx=2", "nx"), ("re=-1", "re"),
                                         ("t_end=0", "t_end"), ("allow_stiff=maybe", "allow_stiff"),
                                         ("dt=nan", "dt")])
def test_bad_values(tmp_path, capsys, monkeypatch, setting, key):
    """In-process through solver.cli.main (the console script's entry point) to save start-up time."""
    from solver.cli import main

    monkeypatch.chdir(tmp_path)
    try:
        rc = main(["run", "taylor_green", "--set", setting, "--out", "x.nc"])
    except SystemExit as e:
        rc = e.code
    cap = capsys.readouterr()
    assert rc == 2
    lines = [ln for ln in cap.err.splitlines() if ln.strip()]
    assert len(lines) == 1 and key in lines[0], cap.err
    assert cap.out == ""
    assert list(tmp_path.iterdir()) == []


def test_malformed_set_and_out(cli):
    _one_line_error(cli("run", "taylor_green", "--set", "nx", "--out", "x.nc"), "nx")
    _one_line_error(cli("run", "taylor_green", "--out", "x.txt"), "x.txt")
    for bad in ("0", "-1", "soon"):
        _one_line_error(cli("run", "taylor_green", "--progress-every", bad, "--out", "x.nc"), "--progress-every", bad)


def test_progress_lines_at_the_asked_interval(cli, tmp_path):
    """A line per interval with the simulated time, the step and the ETA (one per loop pass at a tiny interval);
    none with --quiet."""
    args = ("run", "taylor_green", "--set", "nx=10", "--set", "t_end=0.05")
    r = cli(*args, "--progress-every", "1e-6", "--out", "a.nc")
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("[taylor_green] t = ")]
    assert r.returncode == 0 and len(lines) >= 3 and all("ETA" in ln and "step" in ln for ln in lines)
    q = cli(*args, "--quiet", "--out", "b.nc")
    assert q.returncode == 0 and "[taylor_green] t = " not in q.stderr


def test_progress_rate_is_not_reset_by_a_checkpoint(cli, tmp_path):
    """The rate and ETA count from the start of the loop, also when a checkpoint falls between two lines (before,
    the rate took the steps since the start over the wall time since the last checkpoint, and grew with the step)."""
    r = cli("run", "taylor_green", "--set", "nx=10", "--set", "t_end=0.3", "--set", "checkpoint_interval=1e-6",
            "--progress-every", "1e-6", "--out", "a.nc")
    rates = [float(ln.split(" steps/s")[0].rsplit(None, 1)[1]) for ln in r.stderr.splitlines()
             if ln.startswith("[taylor_green] t = ")]
    assert r.returncode == 0 and len(rates) >= 20
    import xarray as xr
    with xr.open_dataset(tmp_path / "a.nc") as ds:
        mean_rate = ds.attrs["n_steps"] / ds.attrs["loop_time_s"]   # the loop's own clock, checkpoints excluded
    assert max(rates) < 3 * mean_rate, (rates, mean_rate)


def _digest(p):
    return hashlib.sha256(p.read_bytes()).hexdigest(), os.stat(p).st_mtime_ns


def test_existing_output_untouched_after_failed_runs(cli, tmp_path):
    out = tmp_path / "keep.nc"
    out.write_bytes(b"precious bytes, not a netCDF file")
    before = _digest(out)
    assert cli("run", "taylor_green", "--set", "foo=1", "--out", out.name).returncode == 2
    assert _digest(out) == before
    assert cli("run", "taylor_green", "--set", "re=0.001", "--out", out.name).returncode == 2  # stiff refusal
    assert _digest(out) == before
    r = cli("run", "taylor_green", "--set", "nx=20", "--set", "dt=0.04", "--set", "t_end=2", "--out", out.name,
            "--quiet")
    assert r.returncode == 3, r.stderr
    assert _digest(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.failed.nc", "keep.nc"]


def _check_dataset(ds, scene, t_end):
    for v in TIME_VARS:
        assert v in ds.data_vars, v
        assert ds[v].dims == ("time",), v
    for v in SNAP_VARS:
        assert v in ds.data_vars, v
        assert ds[v].dims == ("snapshot", "particle"), v
    assert "time" in ds.coords and "snapshot_time" in ds.coords and "particle" in ds.coords
    assert ds["snapshot_time"].dims == ("snapshot",)
    assert ds["kind"].dims == ("particle",)
    for v in list(ds.data_vars) + ["time", "snapshot_time", "kind"]:
        assert ds[v].attrs.get("units"), v
        assert ds[v].attrs.get("long_name"), v
    assert ds["particle"].attrs.get("long_name")
    for a in ATTRS:
        assert a in ds.attrs, a
    cfg = yaml.safe_load(ds.attrs["config"])
    assert isinstance(cfg, dict) and cfg["scene"] == scene
    for k in COMMON_KEYS + SCENE_KEYS[scene]:
        assert k in cfg, k
    assert ds.attrs["scene"] == scene
    assert float(ds["snapshot_time"].values[-1]) == t_end
    assert float(ds["time"].values[-1]) == t_end
    assert float(ds["snapshot_time"].values[0]) == 0.0
    assert np.all(np.diff(ds["snapshot_time"].values) > 0)
    assert np.all(np.diff(ds["time"].values) > 0)
    pid = ds["particle"].values
    assert np.all(np.diff(pid) > 0)
    kind = ds["kind"].values
    assert set(np.unique(kind)) <= {0, 1}
    assert int(ds.attrs["n_fluid"]) == int(np.sum(kind == 0))
    assert int(ds.attrs["n_boundary"]) == int(np.sum(kind == 1))
    assert ds.sizes["particle"] == int(ds.attrs["n_fluid"]) + int(ds.attrs["n_boundary"])
    for v in TIME_VARS + SNAP_VARS:
        assert np.all(np.isfinite(ds[v].values)), v
    assert int(ds.attrs["ranks"]) == 1 and int(ds.attrs["threads"]) >= 1
    assert int(ds.attrs["n_steps"]) >= 1
    # the snapshot pressure is the EOS of the snapshot density (2.5.6)
    c0 = float(cfg["sound_speed"]) * float(ds.attrs["velocity_scale"])
    rho0 = float(cfg["rho0_ratio"]) * float(ds.attrs["rho_ref"])
    B = rho0 * c0 ** 2 / 7.0
    np.testing.assert_allclose(ds["p"].values, B * ((ds["rho"].values / rho0) ** 7 - 1), rtol=1e-9,
                               atol=1e-12 * B)
    return cfg


def test_successful_run_periodic(cli, tmp_path):
    r = cli("run", "taylor_green", "--set", "nx=12", "--set", "t_end=0.03", "--set", "n_snapshots=3",
            "--set", "diag_every=2", "--out", "tg.nc")
    assert r.returncode == 0, r.stderr
    assert "wrote" in r.stderr  # progress / summary on stderr, not stdout
    assert r.stdout == ""
    with xr.open_dataset(tmp_path / "tg.nc") as ds:
        ds.load()
    cfg = _check_dataset(ds, "taylor_green", 0.03)
    assert cfg["nx"] == 12
    assert ds.sizes["snapshot"] == 4  # t = 0, two evenly spaced, final
    np.testing.assert_allclose(ds["snapshot_time"].values, [0.0, 0.01, 0.02, 0.03], rtol=0, atol=1e-12)
    assert int(ds.attrs["periodic_x"]) == 1 and int(ds.attrs["periodic_y"]) == 1
    assert int(ds.attrs["n_boundary"]) == 0 and int(ds.attrs["n_fluid"]) == 144
    assert float(ds.attrs["dp"]) == pytest.approx(1 / 12)
    assert float(ds.attrs["h"]) == pytest.approx(1.95 / 12)
    assert float(ds.attrs["nu"]) == pytest.approx(0.01)
    # fluid stays in the periodic box
    assert ds["x"].values.min() >= 0.0 and ds["x"].values.max() < 1.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tg.nc"]  # no checkpoint or temporary left


def test_successful_run_with_walls_and_yaml_scene(cli, tmp_path):
    (tmp_path / "c.yaml").write_text("scene: couette\nny: 8\nt_end: 0.01\nsnapshot_times: [0.005]\n")
    r = cli("run", "c.yaml", "--set", "diag_every=1", "--out", "sub/c.nc", "--quiet")
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""  # --quiet
    with xr.open_dataset(tmp_path / "sub" / "c.nc") as ds:
        ds.load()
    cfg = _check_dataset(ds, "couette", 0.01)
    assert cfg["ny"] == 8 and cfg["diag_every"] == 1
    kind = ds["kind"].values
    assert np.any(kind == 0) and np.any(kind == 1)
    assert int(ds.attrs["periodic_x"]) == 1 and int(ds.attrs["periodic_y"]) == 0
    assert float(ds.attrs["domain_ymax"]) - float(ds.attrs["domain_ymin"]) == pytest.approx(1e-3)
    # the upper wall slides at wall_speed, the lower one rests
    snap = ds.isel(snapshot=-1)
    wall = kind == 1
    y = snap["y"].values
    assert np.allclose(snap["u"].values[wall & (y > 1e-3)], 1.25e-5)
    assert np.all(snap["u"].values[wall & (y < 0)] == 0.0)
    assert ds["time"].attrs["units"] == "s" and ds["x"].attrs["units"] == "m"


def test_bad_yaml_scene_file(cli, tmp_path):
    (tmp_path / "bad.yaml").write_text("ny: 8\n")
    _one_line_error(cli("run", "bad.yaml", "--out", "x.nc"), "scene")
    _one_line_error(cli("run", "missing.yaml", "--out", "x.nc"), "missing.yaml")
