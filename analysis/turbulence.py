"""Decaying wall-bounded turbulence diagnostics (thesis Chapter 5, Sections 5.3-5.6).

Pure functions on plain numpy arrays (positions x, y, velocities u, v, masses m, densities rho, kind flags
0 fluid / 1 wall) and, for whole runs, on the netCDF layout of docs/interfaces.md. No solver import.

* Velocity gradient per particle by least squares over its neighbours, V_a = grad_a(v) X_a (Eq. 5.3.1), and
  the vorticity omega = dv/dx - du/dy taken from it.
* Integral quantities: kinetic energy E = 1/2 sum m |v|^2 and E(t)/E(0) (Section 5.5); angular momentum
  about the box centre L = sum m (x v - y u) and its normalisation L~ = L / L_R by a rigid rotation of the
  same mass and kinetic energy (Section 5.4); enstrophy and the mean squared wavenumber <k^2> = Omega / E
  (Eqs. 5.6.1-5.6.2).
* Spin-up classification of a run from L~(t) (strong / weak / none, Clercx et al. 1999 categories quoted in
  Sections 5.3-5.4), first-crossing times, and power-law fits of <k^2>(t) over a time window (Section 5.6).

Rigid-rotation normalisation L_R (Section 5.4). A rigid rotation u = -w y, v = w x about the centre has
E = 1/2 w^2 I and L = w I with I = sum m r^2 = rho int (x^2 + y^2) dA, so for given E, L_R = w I = sqrt(2 E I).
For the square [-a, a]^2 of uniform density rho: I = rho * 2 * (2 a^3 / 3) * (2 a) = 8 rho a^4 / 3 = (2/3) M a^2,
i.e. I = 8 rho / 3 on [-1, 1]^2, and L_R = sqrt(16 rho E / 3).
The thesis writes L_n = sqrt(4 rho E) (text of Section 5.4 and caption of Fig. 5.3). That does NOT agree: it
equals sqrt(2 E I) with I = 2 rho instead of 8 rho / 3, so the thesis' L~ is sqrt(4/3) = 1.155 times the
rigid-rotation one, and a rigid rotation would score L~ = 1.155 instead of 1. We follow the stated definition
(a rigid rotation of the same mass and energy scores 1); ``normalised_angular_momentum(..., convention=
"thesis")`` gives the thesis' literal sqrt(4 rho E) for comparison.

Enstrophy normalisation. Eq. (5.6.1), Omega = pi^2 / (L^2 M) int k^2 E(k) dk with E(k) the energy spectrum in
integer wavenumbers (lambda = 2L/k, physical wavenumber kappa = pi k / L) and sum_k E(k) = E, is the physical
enstrophy 1/2 int rho omega^2 dA divided by the mass M, i.e. the mass-weighted mean of omega^2 / 2. We define
the total (Clercx) enstrophy ``enstrophy`` = 1/2 sum (m/rho) omega^2 = 1/2 int omega^2 dA, and the mean
squared wavenumber as the ratio of the volume-weighted sums,
    <kappa^2> = sum (m/rho) omega^2 / sum (m/rho) |v|^2        (= 2 kappa^2 for a Taylor-Green cell),
which is Omega / E for unit density, has units 1/length^2, and equals sum kappa^2 E(k) / sum E(k) exactly
(Parseval). Eq. (5.6.2) writes "Omega / E ~ int k^2 E dk / int E dk": the "~" hides the factor pi^2 / L^2
between physical and integer wavenumbers; ``half_width=L`` returns the integer-k form <k^2> = <kappa^2> L^2/pi^2.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

__all__ = [
    "velocity_gradient",
    "vorticity",
    "kinetic_energy",
    "angular_momentum",
    "moment_of_inertia",
    "square_moment_of_inertia",
    "rigid_rotation_angular_momentum",
    "normalised_angular_momentum",
    "enstrophy",
    "mean_squared_wavenumber",
    "snapshot_integrals",
    "time_to_reach",
    "classify_spin_up",
    "power_law_fit",
]


def _fluid(kind, n):
    return np.ones(n, bool) if kind is None else (np.asarray(kind) == 0)


# ----------------------------------------------------------------------------------------------------------
# Velocity gradient and vorticity (Eq. 5.3.1)
# ----------------------------------------------------------------------------------------------------------
def velocity_gradient(x, y, u, v, h, radius_factor=2.0, period=None, origin=(0.0, 0.0), rcond=1e-10):
    """Least-squares velocity gradient G[a] (shape (N, 2, 2), G[a, i, j] = du_i/dx_j) for every particle.

    Eq. (5.3.1): the relative velocities v_b - v_a of the neighbours b within ``radius_factor * h`` of a are
    fitted by G_a (r_b - r_a) in the least-squares sense, G_a = (sum v_ba r_ba^T)(sum r_ba r_ba^T)^-1 (2x2
    normal matrices accumulated over pairs with bincount, then solved batched). All particles passed are
    neighbours: pass the wall particles too (with their wall velocity, e.g. 0 for a no-slip wall) so that
    fluid particles next to a wall have a full neighbourhood and the fit sees the wall's velocity; the rows of
    wall particles are returned as well (mask them out with kind). Exact for any linear velocity field and
    any particle arrangement. Singular cases: a particle whose normal matrix is rank deficient
    (det <= rcond * trace^2: fewer than two non-collinear neighbours) gets the minimum-norm least-squares
    solution (pseudo-inverse); one with no neighbour gets G = 0.
    ``period``: (Lx, Ly) for periodic boxes starting at ``origin`` (minimum-image separations), else None.
    """
    x, y, u, v = (np.asarray(a, float).ravel() for a in (x, y, u, v))
    n = x.size
    pts = np.column_stack([x, y])
    if period is not None:
        box = np.asarray(period, float)
        pts = np.mod(pts - np.asarray(origin, float), box)
        tree = cKDTree(pts, boxsize=box)
    else:
        tree = cKDTree(pts)
    pairs = tree.query_pairs(radius_factor * float(h), output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    dx, dy = pts[j, 0] - pts[i, 0], pts[j, 1] - pts[i, 1]
    if period is not None:
        dx -= box[0] * np.round(dx / box[0])
        dy -= box[1] * np.round(dy / box[1])
    du, dv = u[j] - u[i], v[j] - v[i]
    # r r^T and v r^T are even in the pair order, so each pair adds the same terms to both particles
    both = np.concatenate([i, j])
    acc = lambda w: np.bincount(both, weights=np.concatenate([w, w]), minlength=n)
    axx, axy, ayy = acc(dx * dx), acc(dx * dy), acc(dy * dy)
    bux, buy, bvx, bvy = acc(du * dx), acc(du * dy), acc(dv * dx), acc(dv * dy)
    A = np.empty((n, 2, 2))
    A[:, 0, 0], A[:, 0, 1], A[:, 1, 0], A[:, 1, 1] = axx, axy, axy, ayy
    B = np.empty((n, 2, 2))
    B[:, 0, 0], B[:, 0, 1], B[:, 1, 0], B[:, 1, 1] = bux, buy, bvx, bvy
    det = axx * ayy - axy * axy
    tr = axx + ayy
    ok = det > rcond * tr * tr
    inv = np.zeros((n, 2, 2))
    d = det[ok]
    inv[ok, 0, 0], inv[ok, 0, 1], inv[ok, 1, 0], inv[ok, 1, 1] = ayy[ok] / d, -axy[ok] / d, -axy[ok] / d, axx[ok] / d
    bad = ~ok & (tr > 0)
    if np.any(bad):
        inv[bad] = np.linalg.pinv(A[bad], rcond=1e-8)
    return B @ inv


def vorticity(x, y, u, v, h, radius_factor=2.0, period=None, origin=(0.0, 0.0)):
    """Vorticity omega = dv/dx - du/dy per particle from :func:`velocity_gradient` (thesis Section 5.3)."""
    g = velocity_gradient(x, y, u, v, h, radius_factor=radius_factor, period=period, origin=origin)
    return g[:, 1, 0] - g[:, 0, 1]


# ----------------------------------------------------------------------------------------------------------
# Integral quantities (Sections 5.4-5.6)
# ----------------------------------------------------------------------------------------------------------
def kinetic_energy(m, u, v, kind=None):
    """Total kinetic energy of the fluid, E = 1/2 sum_fluid m |v|^2 (Section 5.5)."""
    m, u, v = (np.asarray(a, float).ravel() for a in (m, u, v))
    f = _fluid(kind, u.size)
    m = np.broadcast_to(m, u.shape)
    return 0.5 * float(np.sum(m[f] * (u[f] ** 2 + v[f] ** 2)))


def angular_momentum(x, y, u, v, m, centre=(0.0, 0.0), kind=None):
    """Total angular momentum of the fluid about ``centre``, L = sum m ((x-xc) v - (y-yc) u) (Section 5.4)."""
    x, y, u, v = (np.asarray(a, float).ravel() for a in (x, y, u, v))
    m = np.broadcast_to(np.asarray(m, float).ravel(), x.shape)
    f = _fluid(kind, x.size)
    rx, ry = x[f] - centre[0], y[f] - centre[1]
    return float(np.sum(m[f] * (rx * v[f] - ry * u[f])))


def moment_of_inertia(x, y, m, centre=(0.0, 0.0), kind=None):
    """Moment of inertia of the fluid particles about ``centre``, I = sum m |r - r_c|^2."""
    x, y = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
    m = np.broadcast_to(np.asarray(m, float).ravel(), x.shape)
    f = _fluid(kind, x.size)
    return float(np.sum(m[f] * ((x[f] - centre[0]) ** 2 + (y[f] - centre[1]) ** 2)))


def square_moment_of_inertia(half_width=1.0, density=1.0):
    """Continuum I = rho int_{[-a,a]^2} (x^2 + y^2) dA = 8 rho a^4 / 3 (= 8 rho / 3 on [-1, 1]^2)."""
    return 8.0 * float(density) * float(half_width) ** 4 / 3.0


def rigid_rotation_angular_momentum(energy, inertia):
    """L_R = sqrt(2 E I): angular momentum of a rigid rotation with kinetic energy E and moment of inertia I."""
    return np.sqrt(2.0 * np.asarray(energy, float) * float(inertia))


def normalised_angular_momentum(angular_mom, energy, inertia=None, convention="rigid", density=None):
    """L~ = L / L_R (Section 5.4); works on scalars or time series.

    convention "rigid": L_R = sqrt(2 E I) with the given moment of inertia (particle sum or continuum value);
    a rigid rotation then gives |L~| = 1. convention "thesis": the thesis' literal L_n = sqrt(4 rho E)
    (needs ``density``), which is sqrt(4/3) times smaller than the rigid value on [-1, 1]^2 (module docstring).
    """
    L, E = np.asarray(angular_mom, float), np.asarray(energy, float)
    if convention == "rigid":
        if inertia is None:
            raise ValueError("convention 'rigid' needs the moment of inertia")
        ref = rigid_rotation_angular_momentum(E, inertia)
    elif convention == "thesis":
        if density is None:
            raise ValueError("convention 'thesis' needs the density")
        ref = np.sqrt(4.0 * float(density) * E)
    else:
        raise ValueError(f"convention must be 'rigid' or 'thesis', not {convention!r}")
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(ref > 0, L / ref, 0.0)
    return float(out) if out.ndim == 0 else out


def enstrophy(omega, m, rho, kind=None):
    """Total enstrophy Omega = 1/2 sum_fluid (m/rho) omega^2 = 1/2 int omega^2 dA (Clercx et al. 1999).

    Eq. (5.6.1)'s Omega is 1/2 int rho omega^2 dA / M; for uniform density it is this value / area.
    """
    omega = np.asarray(omega, float).ravel()
    vol = np.broadcast_to(np.asarray(m, float).ravel() / np.asarray(rho, float).ravel(), omega.shape)
    f = _fluid(kind, omega.size)
    return 0.5 * float(np.sum(vol[f] * omega[f] ** 2))


def mean_squared_wavenumber(omega, u, v, m, rho, kind=None, half_width=None):
    """<k^2> = Omega / E (Eq. 5.6.2) as sum (m/rho) omega^2 / sum (m/rho) |v|^2 over the fluid.

    Physical wavenumber squared (1/length^2) by default; with ``half_width`` L, in the thesis' integer
    wavenumbers (lambda = 2L/k): <k^2> L^2 / pi^2.
    """
    omega, u, v = (np.asarray(a, float).ravel() for a in (omega, u, v))
    vol = np.broadcast_to(np.asarray(m, float).ravel() / np.asarray(rho, float).ravel(), omega.shape)
    f = _fluid(kind, omega.size)
    k2 = float(np.sum(vol[f] * omega[f] ** 2) / np.sum(vol[f] * (u[f] ** 2 + v[f] ** 2)))
    return k2 if half_width is None else k2 * float(half_width) ** 2 / math.pi ** 2


def box_geometry(ds):
    """((x_c, y_c), half width L, rho_ref, h, dp) of a square-box run from its attributes."""
    a = ds.attrs
    xc = 0.5 * (float(a["domain_xmin"]) + float(a["domain_xmax"]))
    yc = 0.5 * (float(a["domain_ymin"]) + float(a["domain_ymax"]))
    half = 0.5 * (float(a["domain_xmax"]) - float(a["domain_xmin"]))
    return (xc, yc), half, float(a["rho_ref"]), float(a["h"]), float(a["dp"])


def snapshot_integrals(ds, radius_factor=2.0):
    """Per-snapshot integrals of one run (netCDF layout of docs/interfaces.md) as an xarray.Dataset.

    Masses are not stored in the file: m = rho_ref dp^2 (as the scene builders set them). Centre and half width
    come from the domain_* attributes (a square box is assumed for the continuum moment of inertia).
    Variables on ``snapshot``: energy, energy_norm (E/E(first snapshot)), angular_momentum, L_tilde (particle
    I), L_tilde_continuum, L_tilde_thesis (sqrt(4 rho E)), enstrophy, k2 (integer-wavenumber <k^2>).
    """
    import xarray as xr

    a = ds.attrs
    (xc, yc), half, rho_ref, h, dp = box_geometry(ds)
    m = rho_ref * dp ** 2
    kind = np.asarray(ds["kind"].values).astype(int)
    period = None
    if int(a.get("periodic_x", 0)) and int(a.get("periodic_y", 0)):
        period = (2 * half, float(a["domain_ymax"]) - float(a["domain_ymin"]))
    names = ("energy", "angular_momentum", "L_tilde", "L_tilde_continuum", "L_tilde_thesis", "enstrophy", "k2")
    out = {k: [] for k in names}
    i_cont = square_moment_of_inertia(half, rho_ref)
    for s in range(ds.sizes["snapshot"]):
        snap = ds.isel(snapshot=s)
        x, y, u, v, rho = (np.asarray(snap[k].values, float) for k in ("x", "y", "u", "v", "rho"))
        w = vorticity(x, y, u, v, h, radius_factor=radius_factor, period=period,
                      origin=(float(a["domain_xmin"]), float(a["domain_ymin"])))
        E = kinetic_energy(m, u, v, kind)
        L = angular_momentum(x, y, u, v, m, (xc, yc), kind)
        i_part = moment_of_inertia(x, y, m, (xc, yc), kind)
        out["energy"].append(E)
        out["angular_momentum"].append(L)
        out["L_tilde"].append(normalised_angular_momentum(L, E, i_part))
        out["L_tilde_continuum"].append(normalised_angular_momentum(L, E, i_cont))
        out["L_tilde_thesis"].append(normalised_angular_momentum(L, E, convention="thesis", density=rho_ref))
        out["enstrophy"].append(enstrophy(w, m, rho, kind))
        out["k2"].append(mean_squared_wavenumber(w, u, v, m, rho, kind, half_width=half))
    res = xr.Dataset({k: ("snapshot", np.asarray(val)) for k, val in out.items()},
                     coords={"snapshot_time": ("snapshot", np.asarray(ds["snapshot_time"].values, float))})
    res["energy_norm"] = res["energy"] / res["energy"][0]
    return res


# ----------------------------------------------------------------------------------------------------------
# Time series: crossings, spin-up classification, power-law fits (Sections 5.4-5.6)
# ----------------------------------------------------------------------------------------------------------
def time_to_reach(t, series, level, direction="auto", absolute=True):
    """First time the series reaches ``level``, linearly interpolated between samples; nan if never.

    direction "up": first t with s >= level; "down": first t with s <= level; "auto": "up" if s(t0) < level.
    ``absolute`` uses |s| (for L~, which spins up in either sense). E.g. time_to_reach(t, L_tilde, 0.6) and
    time_to_reach(t, E / E[0], 1e-3).
    """
    t, s = np.asarray(t, float), np.asarray(series, float)
    if absolute:
        s = np.abs(s)
    if direction == "auto":
        direction = "up" if s[0] < level else "down"
    if direction not in ("up", "down"):
        raise ValueError(f"direction must be 'up', 'down' or 'auto', not {direction!r}")
    hit = s >= level if direction == "up" else s <= level
    idx = np.flatnonzero(hit)
    if idx.size == 0:
        return math.nan
    k = int(idx[0])
    if k == 0:
        return float(t[0])
    s0, s1 = s[k - 1], s[k]
    return float(t[k - 1] + (level - s0) * (t[k] - t[k - 1]) / (s1 - s0))


def classify_spin_up(t, L_tilde, strong_level=0.6, strong_by=60.0, none_level=0.3):
    """Spin-up category of one run from its normalised angular momentum series L~(t) (Sections 5.3-5.4).

    Rule (on |L~|, so either sense of rotation counts):
      "strong": |L~| reaches ``strong_level`` (0.6) at or before t = ``strong_by`` (60, the SPH runs of
                Section 5.4; Clercx et al. report ~100 for theirs);
      "weak":   not strong, but max |L~| >= ``none_level`` (0.3): it reaches 0.6 later (delayed spin-up) or
                only an intermediate level;
      "none":   max |L~| stays below ``none_level`` for the whole run.
    """
    t, s = np.asarray(t, float), np.abs(np.asarray(L_tilde, float))
    t_strong = time_to_reach(t, s, strong_level, direction="up", absolute=False)
    if not math.isnan(t_strong) and t_strong <= strong_by:
        return "strong"
    return "weak" if np.nanmax(s) >= none_level else "none"


def power_law_fit(t, y, t_min, t_max):
    """Least-squares fit of y = C t^p in log-log over t_min <= t <= t_max; returns (p, C).

    For <k^2>(t): Clercx et al. find p ~ -0.63 over 0.7 < t < 10, the thesis p ~ -0.5 after t ~ 20.
    """
    t, y = np.asarray(t, float), np.asarray(y, float)
    sel = (t >= t_min) & (t <= t_max) & (t > 0) & (y > 0) & np.isfinite(y)
    if np.count_nonzero(sel) < 2:
        raise ValueError(f"fewer than two positive samples in {t_min} <= t <= {t_max}")
    p, logc = np.polyfit(np.log(t[sel]), np.log(y[sel]), 1)
    return float(p), float(math.exp(logc))
