"""Velocity fields on a grid over the box [-1, 1]^2, as netCDF (decaying_box's `initial_field`).

File layout: float64 variables u(y, x) and v(y, x) on the 1-D coordinates x(x) and y(y), each strictly
increasing from -1 to 1 with the walls included (first and last point within 1e-6 of -1 and 1), at least 4
points; velocities in the scene's units (L = 1 half-width, U = 1). Global attributes record where the field
came from (`source`, its parameters such as `seed`, `modes`, and the sphmix version and solver hash).

write_field writes with xarray's netCDF4 engine, atomically (a temporary beside the target, then renamed, as
solver/output.py writes run files). read_field reads with netCDF4 itself, so that dimension names and shapes are
checked as stored (xarray would infer coordinates), and reports every defect as one InputError line
`initial_field PATH: ...`. interpolate is the bicubic interpolating spline of the grid at scattered points.

Two fields to make files from:
* thesis_field: the thesis' random field of Section 5.2, (5.2.1)-(5.2.5), exactly as decaying_box starts from
  it (random_field.initial_velocity) on its n x n lattice (RMS speed 1 there), with u = v = 0 added on the wall
  lines x = +-1, y = +-1;
* quiet_field: an analytic divergence-free field with no-slip walls, the curl of the stream function
  psi = (1 - x^2)^2 (1 - y^2)^2 sum_{j,k <= degree} a_jk P_j(x) P_k(y) (Legendre P), scaled to area RMS speed 1
  (<u^2 + v^2> over [-1, 1]^2 by Gauss-Legendre quadrature, exact for the polynomial); quiet_velocity /
  quiet_stream give its exact values anywhere (derivatives taken on the Legendre coefficients).
"""
import hashlib
from pathlib import Path

import numpy as np
from numpy.polynomial import legendre

from ..errors import InputError
from .random_field import initial_velocity

SPAN_TOL = 1e-6  # how close the first and last grid point must be to the walls -1 and 1
MIN_POINTS = 4  # the bicubic spline needs more points than its degree 3 in each direction
VELOCITY_ATTRS = {"u": "x velocity", "v": "y velocity"}


# ---- files ----

def _attr_value(value):
    """A netCDF attribute value: str, int or float (bool as int, None as 'null')."""
    if value is None:
        return "null"
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    return str(value)


def provenance():
    """Attributes naming the code a field came from."""
    from ..output import git_commit, solver_hash
    from ..version import __version__

    return {"sphmix_version": __version__, "solver_hash": solver_hash(), "git_commit": git_commit()}


def field_dataset(x, y, u, v, attrs=None):
    """The xarray Dataset of a field file (shapes checked: u, v of shape (len(y), len(x)))."""
    import xarray as xr

    x, y = (np.asarray(a, dtype=np.float64) for a in (x, y))
    u, v = (np.asarray(a, dtype=np.float64) for a in (u, v))
    if x.ndim != 1 or y.ndim != 1:
        raise ValueError("x and y must be 1-D")
    for name, a in (("u", u), ("v", v)):
        if a.shape != (y.size, x.size):
            raise ValueError(f"{name} has shape {a.shape}, expected (len(y), len(x)) = ({y.size}, {x.size})")
    units = "1 (scene units: U = 1, the initial RMS speed)"
    data = {k: xr.Variable(("y", "x"), a, {"units": units, "long_name": VELOCITY_ATTRS[k]})
            for k, a in (("u", u), ("v", v))}
    coords = {"x": ("x", x, {"units": "1 (L = 1, the box half-width)", "long_name": "x position"}),
              "y": ("y", y, {"units": "1 (L = 1, the box half-width)", "long_name": "y position"})}
    return xr.Dataset(data, coords=coords, attrs={k: _attr_value(a) for k, a in (attrs or {}).items()})


def write_field(path, x, y, u, v, attrs=None):
    """Write u(y, x), v(y, x) on x, y to the netCDF file `path` with the global attributes `attrs` (after the
    provenance ones: sphmix_version, solver_hash, git_commit; `attrs` wins), atomically (a temporary in the same
    folder, renamed onto `path`; a failed write leaves nothing there and raises OutputError)."""
    from ..output import write_atomic

    write_atomic(field_dataset(x, y, u, v, {**provenance(), **(attrs or {})}), path)


def file_digest(path):
    """sha256 (hex) of a file's bytes: which field file a run started from."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _reason(exc):
    """One line naming why a file could not be read."""
    text = getattr(exc, "strerror", None) or str(exc) or type(exc).__name__
    return text.splitlines()[0]


def _fail(path, what):
    raise InputError(f"initial_field {path}: {what}")


def _values(path, nc, name):
    """A variable's values as float64, fill values (masked) as NaN."""
    try:
        a = np.ma.filled(np.ma.asarray(nc.variables[name][...]).astype(np.float64), np.nan)
    except (TypeError, ValueError):
        _fail(path, f"{name} is not numeric")
    return np.asarray(a)


def _velocity(path, nc, name):
    if name not in nc.variables:
        _fail(path, f"no variable {name} (a field file holds u(y, x) and v(y, x))")
    dims = tuple(nc.variables[name].dimensions)
    if dims != ("y", "x"):
        _fail(path, f"{name} has dimensions ({', '.join(dims)}), expected (y, x)")
    return _values(path, nc, name)


def _axis(path, nc, name):
    """Coordinate x or y: 1-D on its own dimension, >= 4 finite points strictly increasing from -1 to 1."""
    if name not in nc.variables:
        _fail(path, f"no coordinate variable {name}")
    dims = tuple(nc.variables[name].dimensions)
    if dims != (name,):
        _fail(path, f"{name} must be 1-D on dimension {name}, it has dimensions ({', '.join(dims)})")
    a = _values(path, nc, name)
    if a.size < MIN_POINTS:
        _fail(path, f"{name} has {a.size} points, at least {MIN_POINTS} are needed (cubic interpolation)")
    if not np.all(np.isfinite(a)):
        _fail(path, f"{name} has non-finite values (NaN or inf)")
    if not np.all(np.diff(a) > 0):
        _fail(path, f"{name} is not strictly increasing")
    if abs(a[0] + 1.0) > SPAN_TOL or abs(a[-1] - 1.0) > SPAN_TOL:
        _fail(path, f"{name} spans [{a[0]:.9g}, {a[-1]:.9g}], it must span the box [-1, 1] (walls included)")
    return a


def read_field(path):
    """(x, y, u, v) of a field file, u and v of shape (len(y), len(x)); InputError `initial_field PATH: ...`
    (one line) for a missing or unreadable file, missing or misshapen variables, coordinates that do not span
    [-1, 1] strictly increasing with >= 4 points, and non-finite values."""
    import netCDF4

    p = Path(path)
    if not p.exists():
        _fail(path, "no such file")
    if not p.is_file():
        _fail(path, "not a file")
    try:
        with netCDF4.Dataset(p, "r") as nc:  # masked (fill) values come out as NaN (_values)
            u, v = _velocity(path, nc, "u"), _velocity(path, nc, "v")
            x, y = _axis(path, nc, "x"), _axis(path, nc, "y")
    except (OSError, RuntimeError) as e:  # netCDF4 raises RuntimeError for library (HDF5) errors
        _fail(path, f"not readable as netCDF ({_reason(e)})")
    for name, a in (("u", u), ("v", v)):
        bad = int(np.sum(~np.isfinite(a)))
        if bad:
            _fail(path, f"{name} has {bad} of {a.size} values non-finite (NaN, inf or missing)")
    return x, y, u, v


# ---- interpolation ----

def interpolate(x, y, u, v, xp, yp):
    """Bicubic interpolating spline (RectBivariateSpline, kx = ky = 3, s = 0) of u(y, x), v(y, x) at the points
    (xp, yp). Returns (up, vp)."""
    from scipy.interpolate import RectBivariateSpline

    xp, yp = np.asarray(xp, dtype=np.float64), np.asarray(yp, dtype=np.float64)
    out = []
    for a in (u, v):  # the spline's first axis is y: u is indexed [j (y), i (x)]
        spline = RectBivariateSpline(y, x, a, kx=3, ky=3, s=0)
        out.append(spline.ev(yp, xp))
    return out[0], out[1]


# ---- the thesis' random field (Section 5.2) ----

def thesis_field(n, modes, seed, projection="taper"):
    """decaying_box's initial field ((5.2.1)-(5.2.5), RMS speed 1 over its n x n cell-centred lattice) on the
    grid x = y = [-1, lattice centres..., 1], with u = v = 0 on the wall lines (the taper (5.2.3) makes the field
    vanish there; with projection neumann the walls keep the no-slip 0, not the field's slip). Returns (x, y, u, v),
    u and v of shape (n + 2, n + 2), indexed [j (y), i (x)]."""
    _, _, ul, vl = initial_velocity(n, modes, seed, projection)
    centres = -1.0 + (np.arange(n) + 0.5) * (2.0 / n)
    grid = np.concatenate([[-1.0], centres, [1.0]])
    # base.lattice flattens with the x index major: reshape gives [i (x), j (y)], transposed to [j, i]
    u, v = (np.pad(a.reshape(n, n).T, 1) for a in (ul, vl))
    return grid, grid.copy(), u, v


# ---- an analytic quiet field ----

def _wall_factor():
    """(1 - t^2)^2 in the Legendre basis."""
    return legendre.poly2leg([1.0, 0.0, -2.0, 0.0, 1.0])


def _wall_matrix(size):
    """M with M @ c = the Legendre coefficients of (1 - t^2)^2 times the series c (length size): column k is
    (1 - t^2)^2 P_k (legmul drops trailing zeros, so each column is padded to size + 4)."""
    w = _wall_factor()
    m = np.zeros((size + 4, size))
    for k in range(size):
        col = legendre.legmul(w, np.eye(size)[k])
        m[:col.size, k] = col
    return m


def _stream_coefficients(a):
    """2-D Legendre coefficients of (1 - x^2)^2 (1 - y^2)^2 sum_jk a_jk P_j(x) P_k(y): M a M^T."""
    mx, my = _wall_matrix(a.shape[0]), _wall_matrix(a.shape[1])
    return mx @ a @ my.T


def _velocity_coefficients(c):
    """(u, v) = (d psi/dy, -d psi/dx) of the stream function with 2-D Legendre coefficients c."""
    return legendre.legder(c, axis=1), -legendre.legder(c, axis=0)


def _area_mean_square(cu, cv):
    """<u^2 + v^2> over [-1, 1]^2, exact: Gauss-Legendre quadrature of enough points for the polynomial degree."""
    m = max(cu.shape + cv.shape) + 1  # exact up to degree 2 m - 1 >= 2 (max degree) per direction
    t, w = legendre.leggauss(m)
    uu, vv = legendre.leggrid2d(t, t, cu), legendre.leggrid2d(t, t, cv)
    return float(w @ (uu * uu + vv * vv) @ w) / 4.0


def quiet_stream_coefficients(seed, degree=4):
    """2-D Legendre coefficients of the quiet field's stream function, normalised to area RMS speed 1.
    a_jk ~ N(0, 1/(1 + j + k)^2) (variance), drawn as default_rng(seed).standard_normal((degree + 1,
    degree + 1)) / (1 + j + k), j the x order."""
    jk = np.add.outer(np.arange(degree + 1), np.arange(degree + 1))
    a = np.random.default_rng(seed).standard_normal((degree + 1, degree + 1)) / (1.0 + jk)
    c = _stream_coefficients(a)
    return c / np.sqrt(_area_mean_square(*_velocity_coefficients(c)))


def quiet_stream(xp, yp, seed, degree=4):
    """The quiet field's stream function psi at the points (xp, yp)."""
    return legendre.legval2d(xp, yp, quiet_stream_coefficients(seed, degree))


def quiet_velocity(xp, yp, seed, degree=4):
    """The quiet field (u, v) = (d psi/dy, -d psi/dx) at the points (xp, yp), exact (analytic derivatives)."""
    cu, cv = _velocity_coefficients(quiet_stream_coefficients(seed, degree))
    return legendre.legval2d(xp, yp, cu), legendre.legval2d(xp, yp, cv)


def quiet_field(n, seed, degree=4):
    """The quiet field on the uniform n x n grid from -1 to 1 inclusive: (x, y, u, v), u, v indexed [j (y), i (x)].
    Divergence-free, zero on the walls, area RMS speed 1."""
    g = np.linspace(-1.0, 1.0, n)
    cu, cv = _velocity_coefficients(quiet_stream_coefficients(seed, degree))
    # leggrid2d(x, y, c)[i, j] is at (x_i, y_j): transposed to [j, i]
    return g, g.copy(), legendre.leggrid2d(g, g, cu).T, legendre.leggrid2d(g, g, cv).T


# ---- what `sphmix field` writes ----

FIELD_DEFAULTS = {"thesis": {"n": 400, "modes": 65, "seed": 0, "projection": "taper"},
                  "quiet": {"n": 201, "seed": 0, "degree": 4}}


def field_options(kind, **options):
    """The options of `sphmix field KIND`, unset ones (None) at FIELD_DEFAULTS, checked: InputError (one line) for
    an unknown kind, an option the kind does not take or a value out of range."""
    if kind not in FIELD_DEFAULTS:
        raise InputError(f"field {kind!r}: expected one of {', '.join(FIELD_DEFAULTS)}")
    given = {k: v for k, v in options.items() if v is not None}
    foreign = sorted(set(given) - set(FIELD_DEFAULTS[kind]))
    if foreign:
        raise InputError(f"field {kind}: --{foreign[0]} does not apply (options: "
                         f"{', '.join('--' + k for k in FIELD_DEFAULTS[kind])})")
    o = {**FIELD_DEFAULTS[kind], **given}
    _check_at_least(o, "n", MIN_POINTS)
    _check_at_least(o, "seed", 0)
    if kind == "thesis":
        _check_at_least(o, "modes", 1)
        if o["projection"] not in ("taper", "neumann"):
            raise InputError(f"--projection: {o['projection']!r} is not one of taper, neumann")
    else:
        _check_at_least(o, "degree", 0)
    return o


def make_field(kind, **options):
    """(x, y, u, v, attrs) of `sphmix field KIND`: thesis (n, modes, seed, projection) or quiet (n, seed, degree),
    options as field_options takes them; attrs: source (the kind), description and the options."""
    o = field_options(kind, **options)
    if kind == "thesis":
        x, y, u, v = thesis_field(o["n"], o["modes"], o["seed"], o["projection"])
        doc = ("decaying_box's initial field of Section 5.2, (5.2.1)-(5.2.5), RMS speed 1 over its n x n "
               "cell-centred lattice, with u = v = 0 added on the walls")
    else:
        x, y, u, v = quiet_field(o["n"], o["seed"], o["degree"])
        doc = ("curl of psi = (1 - x^2)^2 (1 - y^2)^2 sum a_jk P_j(x) P_k(y), a_jk ~ N(0, 1/(1 + j + k)^2) from "
               "default_rng(seed); divergence-free, zero on the walls, area RMS speed 1 (solver/scenes/fields.py)")
    return x, y, u, v, {"source": kind, "description": doc, **o}


def _check_at_least(o, key, low):
    if o[key] < low:
        raise InputError(f"--{key}: must be >= {low}, got {o[key]}")
