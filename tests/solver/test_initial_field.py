"""decaying_box's `initial_field` and the field files of solver/scenes/fields.py: the netCDF layout u(y, x),
v(y, x), its validation (one-line input errors, nothing written), the bicubic interpolation to the particles, the
thesis field's orientation against the scene's own lattice, the analytic quiet field, and `sphmix field`."""
import hashlib
import os

import netCDF4
import numpy as np
import pytest
import xarray as xr

from solver.scenes import decaying_box as db
from solver.scenes import fields, load_scene


def _setup(**kw):
    _, p = load_scene("decaying_box", kw)
    return db.build(p)


def _nc(path, variables, dims=None):
    """A netCDF file written with netCDF4 itself (so that malformed layouts can be made): variables name ->
    (dimensions, values); dimension sizes from the values unless given in dims."""
    sizes = dict(dims or {})
    for vdims, values in variables.values():
        sizes.update(zip(vdims, np.shape(values)))
    with netCDF4.Dataset(path, "w") as nc:
        for d, size in sizes.items():
            nc.createDimension(d, size)
        for name, (vdims, values) in variables.items():  # masked entries are stored as the fill value
            fill = 1e20 if np.ma.isMaskedArray(values) else None
            nc.createVariable(name, "f8", vdims, fill_value=fill)[...] = values
    return path


def _grid(nx=9, ny=7):
    """A valid small non-square field: u = x + 2 y, v = x y (1 - x^2)."""
    x, y = np.linspace(-1, 1, nx), np.linspace(-1, 1, ny)
    X, Y = np.meshgrid(x, y)  # [j (y), i (x)]
    return x, y, X + 2 * Y, X * Y * (1 - X * X)


def _digest(p):
    return hashlib.sha256(p.read_bytes()).hexdigest(), os.stat(p).st_mtime_ns


def _main(args, tmp_path, capsys, monkeypatch):
    """solver.cli.main in-process in tmp_path: (exit code, stderr lines)."""
    from solver.cli import main

    monkeypatch.chdir(tmp_path)
    try:
        rc = main([str(a) for a in args])
    except SystemExit as e:
        rc = e.code
    cap = capsys.readouterr()
    assert cap.out == ""
    return rc, [ln for ln in cap.err.splitlines() if ln.strip()]


# ---- files ----

def test_write_read_round_trip(tmp_path):
    x, y, u, v = _grid()
    path = tmp_path / "f.nc"
    fields.write_field(path, x, y, u, v, {"source": "test", "seed": 3, "flag": True, "nothing": None})
    got = fields.read_field(path)
    for a, b in zip((x, y, u, v), got):
        np.testing.assert_array_equal(a, b)
    assert got[2].shape == (7, 9) and got[2].dtype == np.float64
    with xr.open_dataset(path) as ds:
        assert ds["u"].dims == ("y", "x") and ds["v"].dims == ("y", "x")
        assert ds["x"].dims == ("x",) and ds["y"].dims == ("y",)
        assert ds.attrs["source"] == "test" and int(ds.attrs["seed"]) == 3 and int(ds.attrs["flag"]) == 1
        assert ds.attrs["nothing"] == "null"
        for key in ("sphmix_version", "solver_hash", "git_commit"):
            assert ds.attrs[key], key
        # u(y, x): the row of y = 1 is u = x + 2
        np.testing.assert_allclose(ds["u"].sel(y=1.0).values, x + 2, rtol=0, atol=1e-15)
    assert [p.name for p in tmp_path.iterdir()] == ["f.nc"]  # no temporary left
    with pytest.raises(ValueError):
        fields.write_field(tmp_path / "g.nc", x, y, u.T, v)
    assert not (tmp_path / "g.nc").exists()


def test_thesis_field_orientation_matches_the_scene_lattice():
    """thesis_field at its grid's interior points is decaying_box.initial_velocity at the lattice points (same n,
    modes, seed), zero on the walls; interpolating it back to the lattice is the identity."""
    n, modes, seed = 12, 8, 3
    for projection in ("taper", "neumann"):
        gx, gy, u, v = fields.thesis_field(n, modes, seed, projection)
        xl, yl, ul, vl = db.initial_velocity(n, modes, seed, projection)
        assert u.shape == v.shape == (n + 2, n + 2)
        assert gx[0] == gy[0] == -1.0 and gx[-1] == gy[-1] == 1.0
        i, j = np.searchsorted(gx, xl), np.searchsorted(gy, yl)
        np.testing.assert_array_equal(gx[i], xl)
        np.testing.assert_array_equal(gy[j], yl)
        np.testing.assert_array_equal(u[j, i], ul)
        np.testing.assert_array_equal(v[j, i], vl)
        assert np.abs(u[i, j] - ul).max() > 0.1  # the transposed reading is not the field
        for a in (u, v):
            assert np.all(a[0] == 0) and np.all(a[-1] == 0) and np.all(a[:, 0] == 0) and np.all(a[:, -1] == 0)
        up, vp = fields.interpolate(gx, gy, u, v, xl, yl)
        np.testing.assert_allclose(up, ul, rtol=0, atol=1e-12)
        np.testing.assert_allclose(vp, vl, rtol=0, atol=1e-12)


def test_thesis_field_file_reproduces_the_scene_start(tmp_path):
    """A thesis field file at the run's n starts the run as the scene's own draw does (interpolation at the
    nodes), whatever modes, seed and projection the run is given."""
    path = tmp_path / "t.nc"
    fields.write_field(path, *fields.thesis_field(24, 8, 5, "taper"))
    own = _setup(n=24, modes=8, seed=5)
    other = _setup(n=24, modes=30, seed=1, projection="neumann", initial_field=str(path))
    np.testing.assert_allclose(other.u, own.u, rtol=0, atol=1e-12)
    np.testing.assert_allclose(other.v, own.v, rtol=0, atol=1e-12)
    assert other.velocity_scale == pytest.approx(own.velocity_scale, rel=1e-12)
    assert other.attrs["initial_field_sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()


# ---- the quiet field ----

def test_quiet_field_interpolated_to_the_particles(tmp_path):
    """The quiet field on 201^2 interpolated to decaying_box n = 40 is the analytic field to < 1e-5 of the max
    speed, and it is what the built scene's fluid particles carry (as given: no rescaling)."""
    seed = 5
    path = tmp_path / "q.nc"
    fields.write_field(path, *fields.quiet_field(201, seed))
    s = _setup(n=40, initial_field=str(path))
    f = s.kind == 0
    assert f.sum() == 1600
    ue, ve = fields.quiet_velocity(s.x[f], s.y[f], seed)
    vmax = np.sqrt(np.max(ue ** 2 + ve ** 2))
    err = max(np.abs(s.u[f] - ue).max(), np.abs(s.v[f] - ve).max()) / vmax
    assert err < 1e-5, err
    up, vp = fields.interpolate(*fields.read_field(path), s.x[f], s.y[f])
    np.testing.assert_array_equal(s.u[f], up)
    np.testing.assert_array_equal(s.v[f], vp)
    assert np.all(s.u[~f] == 0) and np.all(s.v[~f] == 0)
    assert s.velocity_scale == pytest.approx(np.sqrt(np.max(s.u[f] ** 2 + s.v[f] ** 2)), rel=1e-15)
    swapped = fields.quiet_velocity(s.y[f], s.x[f], seed)[0]  # x and y exchanged: a different field
    assert np.abs(swapped - s.u[f]).max() > 0.1 * vmax


def test_quiet_field_is_divergence_free_with_quiet_walls():
    seed, degree, h = 2, 4, 1e-5
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-0.99, 0.99, (2, 400))
    u, v = fields.quiet_velocity(x, y, seed, degree)
    scale = np.abs(np.concatenate([u, v])).max()
    def vel(px, py):
        return fields.quiet_velocity(px, py, seed, degree)

    dudx = (vel(x + h, y)[0] - vel(x - h, y)[0]) / (2 * h)
    dvdy = (vel(x, y + h)[1] - vel(x, y - h)[1]) / (2 * h)
    assert np.abs(dudx).max() > 1.0  # not trivially zero
    assert np.abs(dudx + dvdy).max() < 1e-6 * scale
    # (u, v) = (d psi/dy, -d psi/dx) of the stream function
    def psi(px, py):
        return fields.quiet_stream(px, py, seed, degree)

    np.testing.assert_allclose(u, (psi(x, y + h) - psi(x, y - h)) / (2 * h), rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(v, -(psi(x + h, y) - psi(x - h, y)) / (2 * h), rtol=0, atol=1e-6 * scale)
    # zero on the four walls
    t = np.linspace(-1, 1, 101)
    for wx, wy in ((t, -np.ones_like(t)), (t, np.ones_like(t)), (-np.ones_like(t), t), (np.ones_like(t), t)):
        for a in fields.quiet_velocity(wx, wy, seed):
            assert np.abs(a).max() < 1e-13
    # area RMS speed 1 (midpoint rule on 1000^2 cells)
    c = -1 + (np.arange(1000) + 0.5) * 0.002
    X, Y = np.meshgrid(c, c)
    uu, vv = fields.quiet_velocity(X, Y, seed)
    assert np.sqrt(np.mean(uu ** 2 + vv ** 2)) == pytest.approx(1.0, abs=1e-5)


def test_quiet_field_grid_and_draws():
    gx, gy, u, v = fields.quiet_field(11, 7, degree=3)
    np.testing.assert_array_equal(gx, np.linspace(-1, 1, 11))
    X, Y = np.meshgrid(gx, gy)  # [j (y), i (x)]
    ue, ve = fields.quiet_velocity(X, Y, 7, 3)
    np.testing.assert_allclose(u, ue, rtol=0, atol=1e-13)
    np.testing.assert_allclose(v, ve, rtol=0, atol=1e-13)
    assert np.abs(u - u.T).max() > 0.1  # not symmetric, so the orientation check above can fail
    a, b = fields.quiet_field(11, 1)[2], fields.quiet_field(11, 2)[2]
    assert np.abs(a - b).max() > 0.1
    np.testing.assert_array_equal(a, fields.quiet_field(11, 1)[2])  # reproducible
    assert np.abs(fields.quiet_field(11, 0, degree=0)[2]).max() > 0.1


# ---- end to end ----

def test_run_from_a_field_file(cli, tmp_path):
    """`sphmix run decaying_box --set initial_field=F.nc` exits 0 and its t = 0 snapshot carries the field
    interpolated to the fluid particles."""
    fields.write_field(tmp_path / "F.nc", *fields.quiet_field(101, 4))
    r = cli("run", "decaying_box", "--set", "initial_field=F.nc", "--set", "n=16", "--set", "t_end=0.01",
            "--out", "run.nc", "--quiet")
    assert r.returncode == 0, r.stderr
    with xr.open_dataset(tmp_path / "run.nc") as ds:
        ds.load()
    first = ds.isel(snapshot=0)
    f = ds["kind"].values == 0
    x, y = first["x"].values[f], first["y"].values[f]
    up, vp = fields.interpolate(*fields.read_field(tmp_path / "F.nc"), x, y)
    np.testing.assert_allclose(first["u"].values[f], up, rtol=0, atol=1e-14)
    np.testing.assert_allclose(first["v"].values[f], vp, rtol=0, atol=1e-14)
    assert float(ds.attrs["velocity_scale"]) == pytest.approx(np.sqrt(np.max(up ** 2 + vp ** 2)), rel=1e-12)
    assert ds.attrs["initial_field_sha256"] == fields.file_digest(tmp_path / "F.nc")
    assert float(ds["snapshot_time"].values[-1]) == 0.01


def _bad_cases():
    x, y, u, v = _grid()
    xy = {"x": (("x",), x), "y": (("y",), y)}
    uv = {"u": (("y", "x"), u), "v": (("y", "x"), v)}

    def nan_at(a, value):
        a = a.copy()
        a[2, 3] = value
        return a

    def axis(name, values):
        return {**uv, **xy, name: ((name,), values)}

    x3 = np.array([-1.0, 0.0, 1.0])
    cases = {
        "missing": (None, "no such file"),
        "directory": ("dir", "not a file"),
        "not_netcdf": (b"this is not a netCDF file", "not readable as netCDF"),
        "no_u": ({"v": uv["v"], **xy}, "no variable u"),
        "no_v": ({"u": uv["u"], **xy}, "no variable v"),
        "u_dims_x_y": ({"u": (("x", "y"), u.T), "v": uv["v"], **xy}, "u has dimensions (x, y)"),
        "v_1d": ({**uv, "v": (("x",), x), **xy}, "v has dimensions (x)"),
        "v_3d": ({**uv, "v": (("t", "y", "x"), v[None]), **xy}, "v has dimensions (t, y, x)"),
        "no_x": ({**uv, "y": xy["y"]}, "no coordinate variable x"),
        "no_y": ({**uv, "x": xy["x"]}, "no coordinate variable y"),
        "x_2d": ({**uv, "y": xy["y"], "x": (("y", "x"), u)}, "x must be 1-D"),
        "y_other_dim": ({**uv, "x": xy["x"], "y": (("n",), y)}, "y must be 1-D on dimension y"),
        "x_3_points": ({"u": (("y", "x"), u[:, :3]), "v": (("y", "x"), v[:, :3]), "x": (("x",), x3), "y": xy["y"]},
                       "at least 4"),
        "x_repeated": (axis("x", np.concatenate([[-1.0], x[1:-2], [x[-3], 1.0]])), "strictly increasing"),
        "y_decreasing": (axis("y", y[::-1]), "strictly increasing"),
        "x_short_of_wall": (axis("x", np.linspace(-0.9, 1, x.size)), "must span"),
        "y_short_of_wall": (axis("y", np.linspace(-1, 0.999, y.size)), "must span"),
        "x_beyond_wall": (axis("x", np.linspace(-1.01, 1, x.size)), "must span"),
        "x_nan": (axis("x", np.where(np.arange(x.size) == 4, np.nan, x)), "x has non-finite"),
        "y_inf": (axis("y", np.where(np.arange(y.size) == 6, np.inf, y)), "y has non-finite"),
        "u_nan": ({**uv, "u": (("y", "x"), nan_at(u, np.nan)), **xy}, "u has 1 of 63 values non-finite"),
        "v_inf": ({**uv, "v": (("y", "x"), nan_at(v, -np.inf)), **xy}, "v has 1 of 63 values non-finite"),
        "u_missing": ({**uv, "u": (("y", "x"), np.ma.masked_array(u, mask=u > 2.5)), **xy}, "missing"),
        "zero_field": ({"u": (("y", "x"), 0 * u), "v": (("y", "x"), 0 * v), **xy}, "vanishes"),
    }
    return cases


BAD = _bad_cases()


@pytest.mark.parametrize("case", list(BAD))
def test_bad_field_files_are_one_line_input_errors(case, tmp_path, capsys, monkeypatch):
    """Exit 2, one stderr line `sphmix: initial_field PATH: ...`, no output file, an existing output untouched."""
    content, word = BAD[case]
    name = "bad.nc"
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    elif content == "dir":
        path.mkdir()
    elif content is not None:
        _nc(path, content)
    keep = tmp_path / "keep.nc"
    keep.write_bytes(b"precious bytes")
    before = _digest(keep)
    listing = sorted(p.name for p in tmp_path.iterdir())
    for out in ("new.nc", "keep.nc"):
        rc, lines = _main(["run", "decaying_box", "--set", f"initial_field={name}", "--set", "n=16", "--out", out],
                          tmp_path, capsys, monkeypatch)
        assert rc == 2, lines
        assert len(lines) == 1, lines
        assert lines[0].startswith(f"sphmix: initial_field {name}: "), lines[0]
        assert word in lines[0], (word, lines[0])
        assert sorted(p.name for p in tmp_path.iterdir()) == listing
        assert _digest(keep) == before


def test_valid_small_file_is_accepted_through_the_same_path(tmp_path):
    """The layout the bad cases break, written with netCDF4 directly, is accepted (the cases fail for their
    defect, not for the writer)."""
    x, y, u, v = _grid()
    path = _nc(tmp_path / "ok.nc", {"u": (("y", "x"), u), "v": (("y", "x"), v), "x": (("x",), x),
                                    "y": (("y",), y)})
    got = fields.read_field(path)
    np.testing.assert_array_equal(got[2], u)
    s = _setup(n=8, initial_field=str(path))
    f = s.kind == 0
    # u = x + 2 y is cubic-exact: the interpolation reproduces it
    np.testing.assert_allclose(s.u[f], s.x[f] + 2 * s.y[f], rtol=0, atol=1e-12)


# ---- sphmix field ----

def test_field_command_writes_readable_files(cli, tmp_path):
    r = cli("field", "thesis", "--n", 24, "--modes", 8, "--out", "F.nc")
    assert r.returncode == 0, r.stderr
    x, y, u, v = fields.read_field(tmp_path / "F.nc")
    assert u.shape == (26, 26)
    for a, b in zip((x, y, u, v), fields.thesis_field(24, 8, 0, "taper")):
        np.testing.assert_array_equal(a, b)
    with xr.open_dataset(tmp_path / "F.nc") as ds:
        assert ds.attrs["source"] == "thesis" and int(ds.attrs["modes"]) == 8 and int(ds.attrs["n"]) == 24
        assert ds.attrs["projection"] == "taper" and int(ds.attrs["seed"]) == 0
    r = cli("field", "quiet", "--n", 33, "--degree", 2, "--seed", 3, "--out", "sub/Q.nc")
    assert r.returncode == 0, r.stderr
    x, y, u, v = fields.read_field(tmp_path / "sub" / "Q.nc")
    for a, b in zip((x, y, u, v), fields.quiet_field(33, 3, 2)):
        np.testing.assert_array_equal(a, b)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["F.nc", "sub"]


@pytest.mark.parametrize("args,word", [
    (["thesis", "--n", "abc"], "--n"), (["thesis", "--n", "3"], "--n"), (["quiet", "--n", "2"], "--n"),
    (["thesis", "--modes", "0"], "--modes"), (["thesis", "--seed", "-1"], "--seed"),
    (["quiet", "--degree", "-1"], "--degree"), (["thesis", "--degree", "3"], "--degree"),
    (["quiet", "--modes", "3"], "--modes"), (["quiet", "--projection", "taper"], "--projection"),
    (["thesis", "--projection", "none"], "projection"), (["swirl"], "swirl"), (["quiet", "--bogus", "1"], "bogus"),
])
def test_field_command_bad_options(args, word, tmp_path, capsys, monkeypatch):
    rc, lines = _main(["field", *args, "--out", "sub/F.nc"], tmp_path, capsys, monkeypatch)
    assert rc == 2 and len(lines) == 1 and lines[0].startswith("sphmix: ") and word in lines[0], (rc, lines)
    assert list(tmp_path.iterdir()) == []


def test_field_command_bad_out(tmp_path, capsys, monkeypatch):
    (tmp_path / "d.nc").mkdir()
    for out in ("F.txt", "d.nc"):
        rc, lines = _main(["field", "quiet", "--n", "8", "--out", out], tmp_path, capsys, monkeypatch)
        assert rc == 2 and len(lines) == 1 and lines[0].startswith("sphmix: ") and out in lines[0], (rc, lines)
    assert [p.name for p in tmp_path.iterdir()] == ["d.nc"] and not any((tmp_path / "d.nc").iterdir())
