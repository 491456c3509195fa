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


# ---- the quiet field ----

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
