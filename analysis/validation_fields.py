"""Reading a run file for validation (netCDF layout of docs/interfaces.md): its resolved scene configuration, one
snapshot's fields, where a guard stopped it, and Shepard-corrected SPH interpolation of its velocity at any point.

The only solver import is ``solver.kernels`` (lazily, for the run's kernel in sph_interpolate).
"""
from __future__ import annotations

import numpy as np
import yaml
from scipy.spatial import cKDTree


def scene_config(ds):
    """The resolved scene configuration of a run: ``yaml.safe_load(ds.attrs['config'])``."""
    cfg = yaml.safe_load(ds.attrs["config"]) or {}
    if not isinstance(cfg, dict):
        raise ValueError("ds.attrs['config'] is not a YAML mapping")
    return cfg


def scene_name(ds):
    """The run's scene: attribute ``scene``, else the configuration's."""
    return str(ds.attrs.get("scene", scene_config(ds).get("scene")))


def snapshot_fields(ds, snapshot):
    """numpy arrays x, y, u, v, rho, kind and the time of one snapshot (negative index allowed)."""
    snap = ds.isel(snapshot=int(snapshot))
    out = {k: np.asarray(snap[k].values, float) for k in ("x", "y", "u", "v", "rho")}
    out["kind"] = np.asarray(ds["kind"].values).astype(int)
    out["time"] = float(snap["snapshot_time"].values)
    return out


def stopped_at(ds):
    """The time a guard stopped the run: attribute ``failed_time``, else the last time it wrote."""
    for name in ("failed_time",):
        if name in ds.attrs:
            return float(ds.attrs[name])
    times = [float(np.asarray(ds[v].values, float)[-1]) for v in ("snapshot_time", "time")
             if v in ds and np.asarray(ds[v].values).size]
    return max(times) if times else float("nan")


def _kernel_for(ds):
    """W(r, h) callable of the run's kernel (config keys kernel, q0) from solver.kernels.kernel_w."""
    from solver.kernels import kernel_w  # lazy: analysis works without the solver for everything else

    cfg = scene_config(ds)
    name = cfg.get("kernel", "cubic_spline")
    q0 = float(cfg.get("q0") or 1.0)
    return lambda r, h: kernel_w(name, r, h, q0=q0)


def _kernel_support(ds):
    """The run's kernel support in units of h (solver.kernels.KERNEL_SUPPORT: 2, or 3 for the quintic spline)."""
    from solver.kernels import KERNEL_SUPPORT  # lazy, as _kernel_for

    return KERNEL_SUPPORT.get(scene_config(ds).get("kernel", "cubic_spline"), 2.0)


def _periodic_images(px, py, values, ds, reach):
    """Append periodic images of particles within ``reach`` of a periodic edge of the fluid region."""
    for axis, flag in ((0, "periodic_x"), (1, "periodic_y")):
        if not int(ds.attrs.get(flag, 0)):
            continue
        lo = float(ds.attrs["domain_xmin" if axis == 0 else "domain_ymin"])
        hi = float(ds.attrs["domain_xmax" if axis == 0 else "domain_ymax"])
        period = hi - lo
        coord = px if axis == 0 else py
        near_lo = coord < lo + reach
        near_hi = coord > hi - reach
        shifted = []
        for mask, shift in ((near_lo, period), (near_hi, -period)):
            sx = px[mask] + (shift if axis == 0 else 0.0)
            sy = py[mask] + (shift if axis == 1 else 0.0)
            shifted.append((sx, sy, [val[mask] for val in values]))
        px = np.concatenate([px] + [s[0] for s in shifted])
        py = np.concatenate([py] + [s[1] for s in shifted])
        values = [np.concatenate([val] + [s[2][i] for s in shifted]) for i, val in enumerate(values)]
    return px, py, values


def sph_interpolate(ds, snapshot, xq, yq, kernel=None):
    """Shepard-corrected SPH interpolation of u, v at query points from one snapshot (thesis Eq. 2.3.2).

    A(r) = sum_b V_b A_b W(r - r_b, h) / sum_b V_b W(r - r_b, h),  V_b = m/rho_b,
    over all particles (fluid and wall; wall particles carry the wall velocity) within the kernel support (2h; 3h
    for the quintic spline; 2h for a given ``kernel`` callable), found with a
    cKDTree; periodic images are added for periodic_x / periodic_y. All particles have one mass, which
    cancels. (Eq. 2.3.2 as printed divides by sum_b W; dividing by sum_b V_b W is the dimensionally
    consistent Shepard form and the same on a uniform lattice.) ``kernel``: optional W(r, h) callable;
    default is solver.kernels.kernel_w with the run's kernel and q0. Points with no neighbour give NaN.
    """
    xq = np.atleast_1d(np.asarray(xq, float))
    yq = np.atleast_1d(np.asarray(yq, float))
    xq, yq = np.broadcast_arrays(xq, yq)
    shape = xq.shape
    h = float(ds.attrs["h"])
    support = 2.0
    if kernel is None:
        kernel, support = _kernel_for(ds), _kernel_support(ds)
    f = snapshot_fields(ds, snapshot)
    rho = f["rho"]
    rho_ref = float(ds.attrs.get("rho_ref", np.nanmean(rho[np.isfinite(rho) & (rho > 0)])))
    rho = np.where(np.isfinite(rho) & (rho > 0), rho, rho_ref)
    reach = support * h
    px, py, (pu, pv, prho) = _periodic_images(f["x"], f["y"], [f["u"], f["v"], rho], ds, reach)
    particles = cKDTree(np.column_stack([px, py]))
    queries = cKDTree(np.column_stack([xq.ravel(), yq.ravel()]))
    pairs = queries.sparse_distance_matrix(particles, reach, output_type="ndarray")
    qi, pj, r = pairs["i"], pairs["j"], pairs["v"]
    w = np.asarray(kernel(r, h), float) / prho[pj]
    n = xq.size
    den = np.bincount(qi, weights=w, minlength=n)
    num_u = np.bincount(qi, weights=w * pu[pj], minlength=n)
    num_v = np.bincount(qi, weights=w * pv[pj], minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(den > 0, num_u / den, np.nan)
        v = np.where(den > 0, num_v / den, np.nan)
    return u.reshape(shape), v.reshape(shape)
