"""Builders of small synthetic runs in the netCDF layout of docs/interfaces.md (tests/analysis only)."""
import math

import numpy as np
import pytest
import xarray as xr
import yaml

DEFAULTS = dict(kernel="cubic_spline", q0=1.0, h_over_dp=1.95, viscosity="morris", density="continuity",
                reinit_every=0, anticlump=0.0, sound_speed=10, t_end=1.0)


def build_dataset(scene, cfg, x, y, u, v, kind, snapshot_times, series=None, time=None, attrs=None):
    """xarray.Dataset with snapshot fields (snapshot, particle), kind, time series and global attrs."""
    x = np.atleast_2d(x)
    n_snap, n_part = x.shape
    full = dict(DEFAULTS, scene=scene, **cfg)
    snap = lambda a: (("snapshot", "particle"), np.broadcast_to(np.asarray(a, float), (n_snap, n_part)).copy())
    data = {k: snap(a) for k, a in dict(x=x, y=y, u=u, v=v).items()}
    data["rho"] = snap(np.ones((n_snap, n_part)))
    data["p"] = snap(np.zeros((n_snap, n_part)))
    data["kind"] = (("particle",), np.asarray(kind, np.int32))
    if time is None:
        time = np.linspace(0.0, full["t_end"], 11)
    names = ["kinetic_energy", "elastic_energy", "viscous_energy", "external_energy", "total_energy",
             "momentum_x", "momentum_y", "angular_momentum", "mean_density", "max_density_error", "dt"]
    series = dict(series or {})
    for name in names:
        default = np.ones(len(time)) if name == "mean_density" else np.zeros(len(time))
        data[name] = (("time",), np.asarray(series.get(name, default), float))
    ds = xr.Dataset(data, coords={"time": np.asarray(time, float), "snapshot_time": ("snapshot", np.asarray(snapshot_times, float)),
                                  "particle": np.arange(n_part)})
    dp = full.get("dp", 0.1)
    base = dict(scene=scene, config=yaml.safe_dump(full), n_fluid=int(np.sum(np.asarray(kind) == 0)),
                n_boundary=int(np.sum(np.asarray(kind) == 1)), n_steps=100, wall_time_s=1.5, loop_time_s=1.0,
                threads=1, seed=0, nu=1e-2, dp=dp, h=1.95 * dp, rho_ref=1.0, velocity_scale=1.0,
                domain_xmin=0.0, domain_xmax=1.0, domain_ymin=0.0, domain_ymax=1.0, periodic_x=0, periodic_y=0)
    base.update(attrs or {})
    ds.attrs.update(base)
    return ds


def lattice(nx, ny, xmin, xmax, ymin, ymax, wall_layers_y=0, wall_layers_x=0):
    """Cell-centred lattice of the fluid region plus wall layers outside it; returns x, y, kind."""
    dx, dy = (xmax - xmin) / nx, (ymax - ymin) / ny
    i = np.arange(-wall_layers_x, nx + wall_layers_x)
    j = np.arange(-wall_layers_y, ny + wall_layers_y)
    X, Y = np.meshgrid(xmin + (i + 0.5) * dx, ymin + (j + 0.5) * dy, indexing="ij")
    I, J = np.meshgrid(i, j, indexing="ij")
    fluid = (I >= 0) & (I < nx) & (J >= 0) & (J < ny)
    return X.ravel(), Y.ravel(), np.where(fluid.ravel(), 0, 1)


def cubic_spline_2d(r, h):
    """Local 2D cubic spline (thesis Eq. 2.4.5, beta = 5/(14 pi)), independent of the solver."""
    q = np.asarray(r, float) / h
    w = np.where(q < 2, (2 - q) ** 3, 0.0) - np.where(q < 1, 4 * (1 - q) ** 3, 0.0)
    return 5.0 / (14.0 * math.pi * h * h) * w


@pytest.fixture
def make_ds():
    return build_dataset


def centred_lattice(n, L=1.0):
    """Cell-centred n x n lattice on [-L, L]^2: (x, y, dp)."""
    dp = 2 * L / n
    g = -L + dp * (np.arange(n) + 0.5)
    X, Y = np.meshgrid(g, g, indexing="ij")
    return X.ravel(), Y.ravel(), dp


@pytest.fixture
def square_lattice():
    return centred_lattice


@pytest.fixture
def make_lattice():
    return lattice


@pytest.fixture
def local_kernel():
    return cubic_spline_2d
