"""Forced 2D turbulence diagnostics (thesis Chapter 6): power budget, effective viscosity, inverse-cascade
fraction, structure function and the two readings of the kinetic-energy spectrum.

Pure functions on numpy arrays and on the run layout of docs/interfaces.md. No solver import.

* Power per unit mass (Section 6.4): the run files hold the last step's split of sum m a.v into
  `pressure_power`, `viscous_power`, `forcing_power`; divided by the fluid mass they are <f_p.v>, <f_v.v>,
  <f_F.v> of (6.4.1)-(6.4.5), and <f.v> is their sum (the rate of change of the kinetic energy per unit mass).
* Effective viscosity (6.4.5): <f.v> = -nu_eff <omega^2> + <f_F.v>, so nu_eff = (<f_F.v> - <f.v>) / <omega^2> =
  -(<f_v.v> + <f_p.v>) / <omega^2>, with <omega^2> the mass-weighted mean of the least-squares vorticity (5.3.1)
  over the fluid. Reported as mean +- std over the snapshots of a time window (Table 6.1 uses 20 < t < 50).
  A Newtonian fluid in a periodic box has <f_v.v> = -nu <omega^2> exactly; the SPH estimate of omega is smoothed,
  which biases <omega^2> low and nu_eff high.
* Inverse-cascade fraction (Tran & Bowman 2004): the share of the injected energy that escapes dissipation,
  r = <f.v> / <f_F.v> = dE_kin / dE_F over a window (the thesis gives no formula; this is the reading the
  inventory of the chapter proposes).
* Second-order structure function S2(r) = <|v_a - v_b|^2> over every fluid pair in bins of separation, exactly
  and without a pair loop: sum_pairs |v_a - v_b|^2 = sum_pairs (|v_a|^2 + |v_b|^2) - 2 sum_pairs v_a.v_b, each a
  weighted pair count of a dual-tree traversal (scipy cKDTree.count_neighbors with weights). The longitudinal
  S2_L = <(dv . r^)^2> comes from stratified random pairs. In isotropic incompressible 2D flow the transverse
  part is S2_T = d(r S2_L)/dr, so a power law r^s has S2 = (2 + s) S2_L: S2/4 in the smooth r^2 range, 3 S2/8 in
  the r^(2/3) range; the slopes are the same.
* Kinetic-energy spectra: the Parseval E(k) (analysis.spectra.energy_spectrum) and the literal transform of the
  scalar 1/2 m v^2 that Section 6.2.4 describes (mean removed, Hann window for walled boxes, shell mean of |F|).
  The thesis' t = 0.2 spectrum "is dominated by a peak at k~ = 2" while the forcing sits at k~ = 1 (k~ = k/8): a
  velocity field of modes at |k| ~ 8 puts E(k) at k ~ 8 and nothing above the shell, while |v|^2 holds every sum
  k1 + k2 of two shell vectors, whose density (a ring convolved with itself) is largest near |q| -> 0 and at the
  edge |q| = 2|k| ~ 16. So above the forcing scale the literal spectrum peaks at k~ ~ 2 and E(k) at k~ = 1: the
  summary records both peaks of the first spectrum (for k~ >= 1).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from .spectra import energy_spectrum, hann_window, shell_average, sph_fourier_transform
from .turbulence import box_geometry, vorticity

__all__ = [
    "powers_per_mass",
    "window_mask",
    "mean_std",
    "block_nu_eff",
    "standard_error",
    "extrapolate_in_resolution",
    "effective_viscosity",
    "shell_field",
    "vorticity_transfer",
    "transfer_draws",
    "parseval_enstrophy",
    "inverse_cascade_fraction",
    "mean_square_vorticity",
    "structure_function",
    "longitudinal_structure_function",
    "literal_energy_spectrum",
    "peak_wavenumber",
    "departure_wavenumber",
    "scalar_spectrum",
    "co_spectrum",
    "neighbour_pressure_jumps",
    "power_law_slope",
    "spectrum_slopes",
    "mean_kernel_sum",
    "sample_pairs",
    "exit_times",
    "run_summary",
]


def powers_per_mass(ds):
    """{name: series on `time`} of <f_p.v>, <f_v.v>, <f_F.v> and <f.v> (per unit mass) of one run."""
    M = float(ds.attrs["fluid_mass"])
    out = {k: np.asarray(ds[f"{k}_power"].values, float) / M for k in ("pressure", "viscous")}
    out["forcing"] = np.asarray(ds["forcing_power"].values, float) / M if "forcing_power" in ds else \
        np.zeros_like(out["viscous"])
    out["total"] = out["pressure"] + out["viscous"] + out["forcing"]
    return out


def window_mask(t, lo, hi):
    t = np.asarray(t, float)
    return (t >= lo) & (t <= hi)


def mean_std(values):
    v = np.asarray(values, float)
    if v.size == 0:
        return float("nan"), float("nan")
    return float(np.mean(v)), float(np.std(v))


NU_EFF_BLOCKS = 5  # blocks of the window whose nu_eff scatter gives the standard error of the window's nu_eff


def block_nu_eff(t, forcing_energy, kinetic_energy, ts, omega2, mass, t0, t1, blocks=NU_EFF_BLOCKS):
    """nu_eff (6.4.5) of each of `blocks` equal parts of t0 <= t <= t1: (dE_F - dE) / (M span <omega^2>) with the
    block's exact energy changes (nearest diagnostic rows) and the mean <omega^2> of its snapshots; blocks without a
    snapshot or a span are left out. Their scatter is the uncertainty of the window's mean (standard_error)."""
    t, F, E = (np.asarray(a, float) for a in (t, forcing_energy, kinetic_energy))
    ts, omega2 = np.asarray(ts, float), np.asarray(omega2, float)
    edges = np.linspace(t0, t1, blocks + 1)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        i0, i1 = nearest_index(t, lo), nearest_index(t, hi)
        sel = window_mask(ts, lo, hi)
        span = t[i1] - t[i0]
        if span > 0 and np.any(sel) and np.mean(omega2[sel]) > 0:
            out.append(((F[i1] - F[i0]) - (E[i1] - E[i0])) / (mass * span * float(np.mean(omega2[sel]))))
    return np.asarray(out)


def standard_error(values):
    """std / sqrt(count) of block values (ddof 1; nan with fewer than two)."""
    v = np.asarray(values, float)
    return float(np.std(v, ddof=1) / math.sqrt(v.size)) if v.size > 1 else float("nan")


def extrapolate_in_resolution(n, y, se, n_target=300):
    """(value, standard error) at n_target of the weighted least-squares line y = a + b/n (first order in dp) through
    the rungs (n, y +- se) of a resolution ladder; the covariance is scaled by the reduced chi^2 when that exceeds 1.
    nan with fewer than three finite rungs."""
    n, y, se = (np.asarray(a, float) for a in (n, y, se))
    ok = np.isfinite(n) & np.isfinite(y) & (n > 0)
    if np.count_nonzero(ok) < 3:
        return float("nan"), float("nan")
    n, y, se = n[ok], y[ok], se[ok]
    w = np.where(np.isfinite(se) & (se > 0), 1.0 / np.where(se > 0, se, 1.0) ** 2, np.nan)
    w = np.where(np.isfinite(w), w, np.nanmean(w) if np.any(np.isfinite(w)) else 1.0)
    X = np.column_stack([np.ones_like(n), 1.0 / n])
    cov = np.linalg.inv(X.T @ (w[:, None] * X))
    beta = cov @ X.T @ (w * y)
    chi2 = float(np.sum(w * (y - X @ beta) ** 2)) / (n.size - 2)
    cov = cov * max(1.0, chi2)
    x = np.array([1.0, 1.0 / float(n_target)])
    return float(x @ beta), float(math.sqrt(x @ cov @ x))


def mean_square_vorticity(omega, kind=None):
    """<omega^2> over the fluid (equal masses: the plain mean)."""
    omega = np.asarray(omega, float).ravel()
    f = np.ones(omega.size, bool) if kind is None else np.asarray(kind).ravel() == 0
    return float(np.mean(omega[f] ** 2))


def shell_field(x, y, kmin, kmax, half_width, rng):
    """A field of the forcing's shape on the points: F = sum_k (k_y, -k_x) / |k|^2 Im(b_k e^{i pi k.r/L}) over one of
    each pair +-k of the integer shell kmin <= |k| <= kmax (as (6.1.7)-(6.1.10)), b_k complex Gaussian from rng.
    Returns (Fx, Fy, curl F) with the exact curl F = -(pi/L) Re sum_k b_k e^{i pi k.r/L}: every mode's vorticity has
    the same expected amplitude, as the forcing's |a_k| = A."""
    r = np.arange(-int(kmax), int(kmax) + 1)
    kx, ky = (a.ravel() for a in np.meshgrid(r, r, indexing="ij"))
    k2 = kx * kx + ky * ky
    keep = (k2 >= kmin * kmin) & (k2 <= kmax * kmax) & ((kx > 0) | ((kx == 0) & (ky > 0)))
    kx, ky, k2 = kx[keep], ky[keep], k2[keep].astype(float)
    b = rng.standard_normal(kx.size) + 1j * rng.standard_normal(kx.size)
    s = math.pi / float(half_width)
    e = np.exp(1j * s * (np.outer(x, kx) + np.outer(y, ky))) * b  # (points, modes)
    im = e.imag / k2
    return im @ ky, -(im @ kx), -s * e.real.sum(axis=1)


def parseval_enstrophy(x, y, u, v, m, rho, k_max, half_width=1.0, centre=(0.0, 0.0), kind=None):
    """<omega^2> per unit mass of a periodic divergence-free field from its SPH Fourier transform (4.5.2), the same
    normalisation as energy_spectrum (sum over wave vectors of E = rho L^2/8 (|F_u|^2 + |F_v|^2) is the kinetic
    energy): omega_k = (pi |k|/L) |v_k|, so <omega^2> = (2/M) sum_{|k| <= k_max} (pi |k|/L)^2 E_k with the exact
    |k| of every vector (not its shell's). k_max caps the sum where the particle transform stops being accurate."""
    from .spectra import wavenumber_grid

    x, y, u, v = (np.asarray(a, float).ravel() for a in (x, y, u, v))
    n = x.size
    m = np.broadcast_to(np.asarray(m, float).ravel(), (n,))
    rho = np.broadcast_to(np.asarray(rho, float).ravel(), (n,))
    f = np.ones(n, bool) if kind is None else np.asarray(kind).ravel() == 0
    F = sph_fourier_transform(x[f], y[f], np.stack([u[f], v[f]]), m[f], rho[f], int(k_max), half_width, centre)
    dens = m[f].sum() / (m[f] / rho[f]).sum()
    kx, ky = wavenumber_grid(int(k_max))
    k2 = (kx * kx + ky * ky).astype(float)
    e = dens * float(half_width) ** 2 / 8.0 * (np.abs(F) ** 2).sum(axis=0)
    keep = k2 <= float(k_max) ** 2
    return float(2.0 / m[f].sum() * np.sum((math.pi / half_width) ** 2 * k2[keep] * e[keep]))


def vorticity_transfer(x, y, kind, h, kmin, kmax, half_width, radius_factor=2.0, period=None, origin=(0.0, 0.0),
                       draws=2, seed=0):
    """The least-squares vorticity's response at the forcing scale on these particle positions: fields of the
    forcing's shape (shell_field, zero on the walls, as a no-slip wall's velocity) go through the same estimator
    (turbulence.vorticity with h and radius_factor) and their fitted <omega^2> is set against the exact one over
    the fluid. Returns (mean, std over the draws) of T = <omega_fit^2> / <(curl F)^2>; <omega^2> / T is then the
    estimator-corrected enstrophy of a flow whose vorticity lies at the forcing scale (a flow with more enstrophy
    above the shell is corrected too little)."""
    x, y = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
    fluid = np.asarray(kind).ravel() == 0
    rng = np.random.default_rng(seed)
    ts = transfer_draws(x, y, fluid, h, kmin, kmax, half_width, radius_factor, period, origin, draws, rng)
    return float(np.mean(ts)), (float(np.std(ts, ddof=1)) if len(ts) > 1 else 0.0)


def transfer_draws(x, y, fluid, h, kmin, kmax, half_width, radius_factor, period, origin, draws, rng):
    """T = <omega_fit^2> / <(curl F)^2> over the fluid for each of `draws` shell fields (vorticity_transfer)."""
    out = []
    for _ in range(int(draws)):
        fx, fy, curl = shell_field(x, y, kmin, kmax, half_width, rng)
        fx, fy = np.where(fluid, fx, 0.0), np.where(fluid, fy, 0.0)
        w = vorticity(x, y, fx, fy, h, radius_factor=radius_factor, period=period, origin=origin)
        out.append(float(np.mean(w[fluid] ** 2) / np.mean(curl[fluid] ** 2)))
    return out


def effective_viscosity(forcing, total, omega2):
    """(6.4.5) nu_eff = (<f_F.v> - <f.v>) / <omega^2>, elementwise (scalars or matched series)."""
    return (np.asarray(forcing, float) - np.asarray(total, float)) / np.asarray(omega2, float)


def inverse_cascade_fraction(total, forcing):
    """r = <f.v> / <f_F.v>: the share of the forcing's input kept by the flow (mean powers over a window)."""
    f = float(np.mean(forcing))
    return float(np.mean(total)) / f if f != 0 else float("nan")


def structure_function(x, y, u, v, r_edges, period=None):
    """S2 in each bin r_edges[i] < r <= r_edges[i+1] over all pairs of the given points: (S2, pair counts).
    Exact weighted dual-tree counts (module docstring); `period` (Lx, Ly) for a periodic box (minimum image)."""
    x, y, u, v = (np.asarray(a, float).ravel() for a in (x, y, u, v))
    pts = np.column_stack([x, y])
    if period is not None:
        lo = np.array([x.min(), y.min()])
        pts = np.mod(pts - lo, period)
    tree = cKDTree(pts, boxsize=period)
    r = np.asarray(r_edges, float)
    ones = np.ones(x.size)
    q = u * u + v * v

    def pair_sum(wa, wb):
        # count_neighbors over ordered pairs (a, b) and (b, a): halve; bins with cumulative=False
        c = tree.count_neighbors(tree, r, weights=(wa, wb), cumulative=False)
        return 0.5 * np.asarray(c, float)[1:]

    n = pair_sum(ones, ones)
    s = 2.0 * pair_sum(q, ones) - 2.0 * (pair_sum(u, u) + pair_sum(v, v))
    with np.errstate(invalid="ignore", divide="ignore"):
        s2 = np.where(n > 0, s / n, np.nan)
    return s2, n


def longitudinal_structure_function(x, y, u, v, r_edges, per_bin=20_000, seed=0, period=None):
    """S2_L(r) = <((v_b - v_a) . r_ab / r)^2> per bin r_edges[i] <= r < r_edges[i+1], estimated from up to
    `per_bin` random pairs per bin (sample_pairs: stratified, so small separations are sampled as well as large;
    the projection on r_ab is not a sum of per-particle weights, so the dual-tree trick of structure_function
    does not apply). Returns (S2_L, S2 of the same pairs, pairs used); the second is a check against the exact
    S2 of structure_function (the sampling error shrinks as 1/sqrt(pairs))."""
    x, y, u, v = (np.asarray(q, float).ravel() for q in (x, y, u, v))
    rng = np.random.default_rng(seed)
    area = None if period is None else float(period[0] * period[1])
    a, b = sample_pairs(x, y, np.asarray(r_edges, float), per_bin, rng, period, area=area)
    dx, dy = x[b] - x[a], y[b] - y[a]
    if period is not None:
        dx = dx - period[0] * np.round(dx / period[0])
        dy = dy - period[1] * np.round(dy / period[1])
    r = np.hypot(dx, dy)
    du, dv = u[b] - u[a], v[b] - v[a]
    long2 = ((du * dx + dv * dy) / r) ** 2
    full2 = du * du + dv * dv
    which = np.searchsorted(r_edges, r, side="right") - 1
    nb = len(r_edges) - 1
    ok = (which >= 0) & (which < nb)
    counts = np.bincount(which[ok], minlength=nb).astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        sl = np.bincount(which[ok], long2[ok], minlength=nb) / counts
        sf = np.bincount(which[ok], full2[ok], minlength=nb) / counts
    return sl, sf, counts


def literal_energy_spectrum(x, y, u, v, m, rho, kmax, half_width=1.0, centre=(0.0, 0.0), window=False,
                            kind=None):
    """(k, shell mean of |F[1/2 m v^2 - mean]|) (4.5.2), (4.5.4), (4.5.5): the transform Section 6.2.4 describes."""
    u, v = np.asarray(u, float).ravel(), np.asarray(v, float).ravel()
    e = 0.5 * np.broadcast_to(np.asarray(m, float).ravel(), u.shape) * (u * u + v * v)
    return scalar_spectrum(x, y, e, m, rho, kmax, half_width, centre, window=window, kind=kind)


def departure_wavenumber(spectrum, k_lo=8, k_hi=16, slope=-3.0, factor=2.0):
    """The first shell above k_hi where E(k) exceeds `factor` times the k^slope line through its mean level over
    k_lo..k_hi (where the direct-cascade range ends, Fig. 6.16), or nan if it never does."""
    e = np.asarray(spectrum, float)
    k = np.arange(e.size, dtype=float)
    if e.size <= k_hi + 1:
        return float("nan")
    ref = k[k_lo:k_hi + 1] ** slope
    level = np.exp(np.mean(np.log(np.maximum(e[k_lo:k_hi + 1], 1e-300) / ref)))
    above = np.flatnonzero(e[k_hi + 1:] > factor * level * k[k_hi + 1:] ** slope)
    return float(k_hi + 1 + above[0]) if above.size else float("nan")


def scalar_spectrum(x, y, f, m, rho, kmax, half_width=1.0, centre=(0.0, 0.0), window=False, kind=None):
    """(k, shell mean of |F[f - mean]|) of a scalar particle field (4.5.2), (4.5.4), Hann window (4.5.5) if asked:
    the pressure spectrum of Fig. 6.10."""
    x, y, f, rho = (np.asarray(a, float).ravel() for a in (x, y, f, rho))
    m = np.broadcast_to(np.asarray(m, float).ravel(), x.shape)
    if kind is not None:
        sel = np.asarray(kind).ravel() == 0
        x, y, f, m, rho = (a[sel] for a in (x, y, f, m, rho))
    if window:
        g = hann_window(x, y, f, m, rho, half_width=half_width, centre=centre)
    else:
        g = f - np.sum(f * m / rho) / np.sum(m / rho)
    F = sph_fourier_transform(x, y, g, m, rho, kmax, half_width=half_width, centre=centre)
    k, s_, _ = shell_average(np.abs(F), reduce="mean")
    return k, s_


def co_spectrum(x, y, a, b, m, rho, kmax, half_width=1.0, centre=(0.0, 0.0), window=False, kind=None):
    """(k, P(k)) with P(k) = rho L^2 / 4 sum_shell Re(F[a_x] F[b_x]* + F[a_y] F[b_y]*): the shells sum to
    int rho a . b dA (Parseval with F of (4.5.2): int f g dA = L^2/4 sum F[f] F[g]*; E(k) has L^2/8 for its 1/2),
    so with a the viscous acceleration and b the velocity they sum to the viscous power (the co-spectrum of
    Fig. 6.8)."""
    x, y, rho = (np.asarray(t, float).ravel() for t in (x, y, rho))
    m = np.broadcast_to(np.asarray(m, float).ravel(), x.shape)
    A, B = np.stack([np.asarray(t, float).ravel() for t in a]), np.stack([np.asarray(t, float).ravel() for t in b])
    if kind is not None:
        sel = np.asarray(kind).ravel() == 0
        x, y, m, rho, A, B = x[sel], y[sel], m[sel], rho[sel], A[:, sel], B[:, sel]
    if window:
        A = hann_window(x, y, A, m, rho, half_width, centre)
        B = hann_window(x, y, B, m, rho, half_width, centre)
    FA = sph_fourier_transform(x, y, A, m, rho, kmax, half_width, centre)
    FB = sph_fourier_transform(x, y, B, m, rho, kmax, half_width, centre)
    dens = m.sum() / (m / rho).sum()
    k, shells, _ = shell_average(np.real(FA * np.conj(FB)).sum(axis=0), reduce="sum")
    return k, dens * float(half_width) ** 2 / 4.0 * shells


def neighbour_pressure_jumps(x, y, p, dp, kind=None, radius=1.5):
    """|P_a - P_b| over every fluid pair closer than radius dp: (95th percentile, fraction above 1000) -- the
    thesis' 'pressure changes of over 1000 not uncommon between neighbouring particles' (Fig. 6.9b)."""
    x, y, p = (np.asarray(t, float).ravel() for t in (x, y, p))
    if kind is not None:
        sel = np.asarray(kind).ravel() == 0
        x, y, p = x[sel], y[sel], p[sel]
    pairs = cKDTree(np.column_stack([x, y])).query_pairs(radius * dp, output_type="ndarray")
    if pairs.size == 0:
        return float("nan"), float("nan")
    jump = np.abs(p[pairs[:, 0]] - p[pairs[:, 1]])
    return float(np.percentile(jump, 95)), float(np.mean(jump > 1000.0))


def mean_kernel_sum(x, y, m, h, kernel, q0=1.0, kind=None, period=None, origin=(0.0, 0.0)):
    """Mean over the fluid of the summation density (2.5.3) sum_b m_b W(r_ab, h_ab) at the given positions, every
    particle (walls too) a neighbour; ``h`` a number or per particle (then h_ab = (h_a + h_b)/2, 2.8.3); periodic
    with ``period`` (box lengths from ``origin``). The continuity density of a run drifts with this sum when the
    flow disorders the starting lattice (the smoothing_length sweep's caption compares the two)."""
    from solver.kernels import KERNEL_SUPPORT, kernel_w

    pts = np.column_stack([np.asarray(x, float) - origin[0], np.asarray(y, float) - origin[1]])
    hs = np.broadcast_to(np.asarray(h, float), (pts.shape[0],)).astype(float)
    m = np.broadcast_to(np.asarray(m, float), (pts.shape[0],)).astype(float)
    if period is not None:
        box = np.asarray(period, float)
        pts = np.mod(pts, box)
        tree = cKDTree(pts, boxsize=box)
    else:
        tree = cKDTree(pts)
    pairs = tree.query_pairs(KERNEL_SUPPORT[kernel] * float(hs.max()), output_type="ndarray")
    a, b = pairs[:, 0], pairs[:, 1]
    d = pts[a] - pts[b]
    if period is not None:
        d -= np.round(d / box) * box
    w = kernel_w(kernel, np.hypot(d[:, 0], d[:, 1]), 0.5 * (hs[a] + hs[b]), q0)
    n = pts.shape[0]
    rho = m * kernel_w(kernel, np.zeros(n), hs, q0) + np.bincount(a, m[b] * w, n) + np.bincount(b, m[a] * w, n)
    fluid = np.ones(n, bool) if kind is None else np.asarray(kind).ravel() == 0
    return float(np.mean(rho[fluid]))


DENSITY_CHECKS = 8  # snapshots (evenly spread, first and last included) at which the kernel sum is measured


NOISE_SPACINGS = 8.3  # the wavelength (in dp) below which the thesis' spectra flatten (k~ = 4.5 at 300^2)
THESIS_SLOPE_RANGE = (1.0, 4.5)  # k~ range of the thesis' k^-3.4 (Sec. 6.2.4)


def spectrum_slopes(k_tilde, spectra, noise_k_tilde):
    """Power-law slopes of each spectrum ({name: shells on k_tilde}) over the thesis' range 1 <= k~ <= 4.5, over
    the resolved cascade 1 <= k~ <= max(noise, 2) and above the noise scale (8.3 dp at this n) to the last shell:
    attrs slope_<name>_thesis_range, _cascade, _noise. For a random-phase velocity field the shell mean of
    |F[v^2/2]| at high k is dominated by one large-scale mode times |v(k)|, so its slope p and E(k)'s s obey
    s = 2p + 1 (attr slope_E_from_literal, from the thesis' range)."""
    kt = np.asarray(k_tilde, float)
    lo, hi = THESIS_SLOPE_RANGE
    out = {"slope_noise_k_tilde": float(noise_k_tilde)}
    for name, sp in spectra.items():
        out[f"slope_{name}_thesis_range"] = power_law_slope(kt, sp, lo, hi)
        out[f"slope_{name}_cascade"] = power_law_slope(kt, sp, 1.0, max(noise_k_tilde, 2.0))
        out[f"slope_{name}_noise"] = power_law_slope(kt, sp, max(noise_k_tilde, 1.0), kt[-1])
    if "literal" in spectra:
        out["slope_E_from_literal"] = 2.0 * out["slope_literal_thesis_range"] + 1.0
    return out


def power_law_slope(k, spectrum, lo, hi):
    """Least-squares slope of log |spectrum| against log k over lo <= k <= hi (nan with fewer than 3 shells)."""
    k, s_ = np.asarray(k, float), np.abs(np.asarray(spectrum, float))
    sel = (k >= lo) & (k <= hi) & (s_ > 0)
    if np.count_nonzero(sel) < 3:
        return float("nan")
    return float(np.polyfit(np.log(k[sel]), np.log(s_[sel]), 1)[0])


def _separation(xa, ya, xb, yb, period=None):
    dx, dy = xa - xb, ya - yb
    if period is not None:
        dx = dx - period[0] * np.round(dx / period[0])
        dy = dy - period[1] * np.round(dy / period[1])
    return np.hypot(dx, dy)


def sample_pairs(x, y, edges, per_bin, rng, period=None, area=None):
    """Up to `per_bin` random pairs (a, b) of distinct points per separation bin edges[i] <= r < edges[i+1]: by
    neighbour queries around random points where the bin holds few pairs, by rejection among uniformly random
    pairs where it holds many (stratified in log r0, as Fig. 6.12 needs pairs at every scale)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = x.size
    pts = np.column_stack([x, y])
    if period is not None:
        pts = np.mod(pts - pts.min(axis=0), period)
    tree = cKDTree(pts, boxsize=period)
    area = area if area is not None else float(np.ptp(x) * np.ptp(y))
    out_a, out_b = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        frac = np.pi * (hi * hi - lo * lo) / area
        if frac * n > 50:  # many pairs in this bin: rejection among random pairs
            m = int(min(5e6, np.ceil(3 * per_bin / min(frac, 1.0)) + 100))
            a, b = rng.integers(0, n, m), rng.integers(0, n, m)
            r = _separation(x[a], y[a], x[b], y[b], period)
            keep = np.flatnonzero((a != b) & (r >= lo) & (r < hi))[:per_bin]
            out_a.append(a[keep])
            out_b.append(b[keep])
            continue
        na = int(min(n, np.ceil(3 * per_bin / max(frac * n, 1e-3))))
        centres = rng.choice(n, na, replace=False)
        a_, b_ = [], []
        for c, near in zip(centres, tree.query_ball_point(pts[centres], hi)):
            near = np.asarray(near, dtype=np.int64)
            if near.size == 0:
                continue
            r = _separation(x[c], y[c], x[near], y[near], period)
            ok = near[(r >= lo) & (r < hi) & (near != c)]
            if ok.size:
                a_.append(c)
                b_.append(int(rng.choice(ok)))
            if len(a_) >= per_bin:
                break
        out_a.append(np.asarray(a_, np.int64))
        out_b.append(np.asarray(b_, np.int64))
    return np.concatenate(out_a), np.concatenate(out_b)


def exit_times(times, tx, ty, dp, p=1.2, n_pairs=100_000, region=0.75, seed=0, period=None, r_max=None):
    """Pair-dispersion exit times of Section 6.2.7 from tracked positions (frames on axis 0).

    Random pairs with both particles in |x|, |y| <= region at the first frame, stratified in log r0 by bins of
    ratio p from 0.5 dp; each pair is followed to the first frame where |dr| > p |dr|0, which gives (6.2.5)
    lambda = ln(|dr|^2 / |dr|0^2) / (2 dt) and the exit time T = ln p / lambda -- (6.2.6) prints ln p / (2 lambda),
    a factor 2 too small (its own derivation with dt = T, |dr|/|dr|0 = p gives ln p / lambda); the printed form is
    kept as T_printed. Pairs that never reach p |dr|0 within the frames are censored (counted, not averaged).
    Returns a dict of per-bin arrays: r_tilde (bin centre / dp), T_mean, T_printed_mean, pairs, censored."""
    t = np.asarray(times, float)
    X, Y = np.asarray(tx, float), np.asarray(ty, float)
    x0, y0 = X[0], Y[0]
    inside = np.flatnonzero((np.abs(x0) <= region) & (np.abs(y0) <= region))
    r_max = r_max if r_max is not None else 2 * region * np.sqrt(2)
    nb = int(np.floor(np.log(r_max / (0.5 * dp)) / np.log(p)))
    edges = 0.5 * dp * p ** np.arange(nb + 1)
    rng = np.random.default_rng(seed)
    a, b = sample_pairs(x0[inside], y0[inside], edges, max(1, n_pairs // nb), rng, period,
                        area=(2 * region) ** 2)
    a, b = inside[a], inside[b]
    d = _separation(X[:, a], Y[:, a], X[:, b], Y[:, b], period)  # (frames, pairs)
    r0 = d[0]
    over = d > p * r0[None, :]
    hit = over.any(axis=0)
    first = np.argmax(over, axis=0)
    lam = np.full(r0.size, np.nan)
    dt = t[first] - t[0]
    ok = hit & (dt > 0)
    lam[ok] = np.log(d[first[ok], np.flatnonzero(ok)] ** 2 / r0[ok] ** 2) / (2 * dt[ok])
    T = np.log(p) / lam
    which = np.clip(np.searchsorted(edges, r0, side="right") - 1, 0, nb - 1)
    out = {k: np.full(nb, np.nan) for k in ("T_mean", "T_printed_mean")}
    out["pairs"] = np.bincount(which, minlength=nb).astype(float)
    out["censored"] = np.bincount(which[~hit], minlength=nb).astype(float)
    for i in range(nb):
        sel = ok & (which == i)
        if np.any(sel):
            out["T_mean"][i] = float(np.mean(T[sel]))
            out["T_printed_mean"][i] = 0.5 * out["T_mean"][i]
    out["r_tilde"] = np.sqrt(edges[1:] * edges[:-1]) / dp
    return out


def peak_wavenumber(spectrum, kmin=1):
    """The shell k >= kmin with the largest value."""
    s = np.asarray(spectrum, float)
    return int(kmin + np.argmax(s[kmin:]))


# ----------------------------------------------------------------------------------------------------------
# One run (netCDF layout of docs/interfaces.md) -> its chapter-6 summary
# ----------------------------------------------------------------------------------------------------------
FORCING_K = 8  # the forcing shell's centre: k~ = k / 8 (the thesis' normalised wavenumber)


def nearest_index(times, wanted):
    """Index of the entry of `times` nearest to `wanted`."""
    return int(np.argmin(np.abs(np.asarray(times, float) - float(wanted))))


def window_means(ds, lo, hi):
    """Exact time averages over lo <= t <= hi (the nearest diagnostic rows) per unit mass, from the cumulative
    terms: <f.v> = dE_kin/dt, <f_F.v> = dE_F/dt, <f_v.v> = -dD/dt (D the viscous dissipation; walls at rest), and
    <f_p.v> the rest, which is the elastic exchange plus the ledger's residual. Also the window's (t0, t1)."""
    t = np.asarray(ds["time"].values, float)
    i0, i1 = nearest_index(t, lo), nearest_index(t, hi)
    span = t[i1] - t[i0]
    M = float(ds.attrs["fluid_mass"])

    def rate(name, sign=1.0):
        v = np.asarray(ds[name].values, float)
        return sign * (v[i1] - v[i0]) / (M * span) if span > 0 else float("nan")

    total = rate("kinetic_energy")
    forcing = rate("forcing_energy") if "forcing_energy" in ds else 0.0
    viscous = rate("viscous_energy", -1.0)
    return {"total": total, "forcing": forcing, "viscous": viscous, "pressure": total - forcing - viscous,
            "t0": float(t[i0]), "t1": float(t[i1])}


def structure_fit(r_tilde, s2, lo, hi):
    """Least-squares slope of log S2 against log r~ over lo <= r~ <= hi (nan with fewer than 3 bins)."""
    r, s = np.asarray(r_tilde, float), np.asarray(s2, float)
    sel = (r >= lo) & (r <= hi) & np.isfinite(s) & (s > 0)
    if np.count_nonzero(sel) < 3:
        return float("nan")
    return float(np.polyfit(np.log(r[sel]), np.log(s[sel]), 1)[0])


def run_summary(ds, window=(20.0, 50.0), cascade_window=(10.0, 30.0), spectrum_times=(), spectrum_average=0.0,
                structure_time=None, figure_times=(), radius_factor=2.0, vorticity_h_over_dp=1.95, pressure_time=None,
                exit_pairs=100_000,
                exit_region=0.75, exit_p=1.2, structure_pairs=20_000):
    """Chapter-6 summary of one forced run as an xarray.Dataset (see the module docstring for the quantities):
    series on `time` (energies, powers per unit mass), on `snapshot` (<omega^2>, L~ in both conventions, nu_eff),
    spectra on (`spectrum`, `k`) for the nearest snapshots to `spectrum_times` (instantaneous and averaged over
    `spectrum_average` time units around each), S2 on `r_bin` at `structure_time` (and S2_L from up to
    `structure_pairs` random pairs per bin), vorticity fields at
    `figure_times` (fluid only) and the window statistics of Table 6.1 as attributes."""
    import xarray as xr

    from .turbulence import (angular_momentum, kinetic_energy, moment_of_inertia, normalised_angular_momentum)

    a = ds.attrs
    (xc, yc), half, rho_ref, h, dp = box_geometry(ds)
    m = rho_ref * dp ** 2
    kind = np.asarray(ds["kind"].values).astype(int)
    fluid = kind == 0
    periodic = bool(int(a.get("periodic_x", 0))) and bool(int(a.get("periodic_y", 0)))
    period = (2 * half, float(a["domain_ymax"]) - float(a["domain_ymin"])) if periodic else None
    origin = (float(a["domain_xmin"]), float(a["domain_ymin"]))
    ts = np.asarray(ds["snapshot_time"].values, float)
    t = np.asarray(ds["time"].values, float)
    pw = powers_per_mass(ds)

    def snap(i):
        s = ds.isel(snapshot=i)
        return tuple(np.asarray(s[k].values, float) for k in ("x", "y", "u", "v", "rho"))

    # the vorticity fit's radius in particle spacings is the same in every run (radius_factor x 1.95 dp, the main
    # runs' 2h), so <omega^2> and nu_eff compare across h/dp (a fit over 2h = 8 dp at h/dp = 4 would average
    # over the forcing wavelength of 8 dp at 64^2 and take most of the vorticity away)
    h_w = vorticity_h_over_dp * dp
    omega2, L_thesis, L_rigid, nu_eff, energy = [], [], [], [], []
    omega_fields = {}
    fig_idx = sorted({nearest_index(ts, ft) for ft in figure_times if ft <= ts[-1] + 1e-9})
    for i in range(ts.size):
        x, y, u, v, rho = snap(i)
        w = vorticity(x, y, u, v, h_w, radius_factor=radius_factor, period=period, origin=origin)
        w2 = mean_square_vorticity(w, kind)
        E = kinetic_energy(m, u, v, kind)
        L = angular_momentum(x, y, u, v, m, (xc, yc), kind)
        omega2.append(w2)
        energy.append(E)
        L_thesis.append(normalised_angular_momentum(L, E, convention="thesis", density=rho_ref))
        L_rigid.append(normalised_angular_momentum(L, E, moment_of_inertia(x, y, m, (xc, yc), kind)))
        j = nearest_index(t, ts[i])
        nu_eff.append(effective_viscosity(pw["forcing"][j], pw["total"][j], w2) if w2 > 0 else np.nan)
        if i in fig_idx:
            omega_fields[i] = (x[fluid], y[fluid], w[fluid], np.hypot(u[fluid], v[fluid]))
    omega2, nu_eff = np.asarray(omega2), np.asarray(nu_eff)

    data = {
        "kinetic_energy": ("time", np.asarray(ds["kinetic_energy"].values, float)),
        "elastic_energy": ("time", np.asarray(ds["elastic_energy"].values, float)),
        "viscous_energy": ("time", np.asarray(ds["viscous_energy"].values, float)),
        "smoothing_energy": ("time", np.asarray(ds["smoothing_energy"].values, float)),
        "energy_residual": ("time", np.asarray(ds["energy_residual"].values, float)),
        "mean_density": ("time", np.asarray(ds["mean_density"].values, float) if "mean_density" in ds
                         else np.full(t.size, np.nan)),
        "forcing_energy": ("time", np.asarray(ds["forcing_energy"].values, float) if "forcing_energy" in ds
                           else np.zeros(t.size)),
        **{f"{k}_power": ("time", v) for k, v in pw.items()},
        "snapshot_energy": ("snapshot", np.asarray(energy)),
        "omega2": ("snapshot", omega2),
        "L_tilde_thesis": ("snapshot", np.asarray(L_thesis)),
        "L_tilde": ("snapshot", np.asarray(L_rigid)),
        "nu_eff": ("snapshot", nu_eff),
    }
    coords = {"time": t, "snapshot_time": ("snapshot", ts)}
    attrs = {k: a[k] for k in ("scene", "config", "solver_hash", "git_commit", "n_fluid", "n_boundary", "n_steps",
                               "wall_time_s", "nu", "dp", "h", "fluid_mass", "rho_ref", "sound_speed",
                               "forcing_power_bound", "forcing_mean_square", "forcing", "failure") if k in a}
    import yaml

    cfg = yaml.safe_load(a.get("config", "")) or {}
    attrs["method"] = str(cfg.get("method", "?"))
    attrs["kernel"] = str(cfg.get("kernel", "?"))
    attrs["q0"] = float(cfg.get("q0", 1.0))
    attrs["periodic"] = int(periodic)
    attrs["n_side"] = int(round(2 * half / dp))
    attrs["t_end"] = float(t[-1])
    attrs["vorticity_radius_over_dp"] = radius_factor * vorticity_h_over_dp

    # Table 6.1: window means (exact, from the cumulative terms), stds over the samples in the window
    wm = window_means(ds, *window)
    in_t = window_mask(t, wm["t0"], wm["t1"])
    in_s = window_mask(ts, wm["t0"], wm["t1"])
    w2_mean = float(np.mean(omega2[in_s])) if np.any(in_s) else float("nan")
    nu_w = (wm["forcing"] - wm["total"]) / w2_mean if w2_mean > 0 else float("nan")
    attrs.update({"window_t0": wm["t0"], "window_t1": wm["t1"], "window_snapshots": int(np.count_nonzero(in_s)),
                  "fv_mean": wm["total"], "fFv_mean": wm["forcing"], "fvv_mean": wm["viscous"],
                  "fpv_mean": wm["pressure"], "omega2_mean": w2_mean, "nu_eff_mean": nu_w,
                  "fv_std": mean_std(pw["total"][in_t])[1], "fFv_std": mean_std(pw["forcing"][in_t])[1],
                  "fpv_std": mean_std(pw["pressure"][in_t])[1], "omega2_std": mean_std(omega2[in_s])[1],
                  "nu_eff_std": mean_std(nu_eff[in_s])[1]})
    attrs["nu_eff_over_nu"] = nu_w / float(a["nu"])
    attrs["nu_eff_over_nu_std"] = attrs["nu_eff_std"] / float(a["nu"])
    blocks = block_nu_eff(t, data["forcing_energy"][1], data["kinetic_energy"][1], ts, omega2, float(a["fluid_mass"]),
                          wm["t0"], wm["t1"])
    attrs["nu_eff_blocks"] = int(blocks.size)
    attrs["nu_eff_se"] = standard_error(blocks)  # the uncertainty of the window's nu_eff (block means)
    attrs["nu_eff_over_nu_se"] = attrs["nu_eff_se"] / float(a["nu"])
    attrs.update(_estimator_correction(attrs, cfg, snap, kind, ts, in_s, h_w, radius_factor, half, period, origin,
                                       float(a["nu"])))
    if periodic and np.any(in_s):  # the cross-check: <omega^2> from the Parseval spectrum up to k = n/4
        n_side = int(round(2 * half / dp))
        w2p = []
        for i in window_picks(in_s):  # the snapshots the transfer is measured at
            x, y, u, v, rho = snap(int(i))
            w2p.append(parseval_enstrophy(x, y, u, v, m, rho, n_side // 4, half, (xc, yc), kind))
        attrs["omega2_parseval_mean"], attrs["omega2_parseval_std"] = mean_std(np.asarray(w2p))
        attrs["omega2_parseval_kmax"] = n_side // 4
    # the continuity density against the kernel sum of the same positions (the closed box's drift of <rho>)
    checks = np.unique(np.linspace(0, ts.size - 1, min(DENSITY_CHECKS, ts.size)).round().astype(int))
    ksum, rcont = [], []
    for i in checks:
        x, y, u, v, rho = snap(int(i))
        hh = np.asarray(ds["h"].values[i], float) if "h" in ds else h
        ksum.append(mean_kernel_sum(x, y, m, hh, attrs["kernel"] if attrs["kernel"] != "?" else "wendland_c2",
                                    attrs["q0"], kind, period, origin))
        rcont.append(float(np.mean(rho[fluid])))
    data["density_check_kernel_sum"] = ("density_check", np.asarray(ksum))
    data["density_check_continuity"] = ("density_check", np.asarray(rcont))
    coords["density_check_time"] = ("density_check", ts[checks])
    attrs["kernel_sum_rise"] = ksum[-1] / ksum[0] - 1.0
    attrs["continuity_density_rise"] = rcont[-1] / rcont[0] - 1.0
    cw = window_means(ds, *cascade_window)
    attrs.update({"cascade_t0": cw["t0"], "cascade_t1": cw["t1"],
                  "cascade_r": cw["total"] / cw["forcing"] if cw["forcing"] else float("nan")})
    ef = float(data["forcing_energy"][1][-1])
    attrs["residual_over_forcing"] = float(data["energy_residual"][1][-1]) / ef if ef else float("nan")
    # the non-physical sources (+) and sinks (-) of the ledger: shifting and density fixes (smoothing_energy is
    # booked as removed energy, so its share enters with the minus sign), over the forcing input
    for key, name, sign in (("shifting_over_forcing", "shifting_energy", 1.0),
                            ("smoothing_over_forcing", "smoothing_energy", -1.0)):
        attrs[key] = sign * float(np.asarray(ds[name].values, float)[-1]) / ef if (ef and name in ds) else 0.0
    attrs["mean_forcing_power"] = ef / (float(a["fluid_mass"]) * float(t[-1])) if t[-1] > 0 else float("nan")
    attrs["kinetic_energy_end"] = float(data["kinetic_energy"][1][-1])
    attrs["elastic_energy_mean"] = float(np.mean(data["elastic_energy"][1][t >= 0.5 * t[-1]]))

    # spectra (Hann window in a walled box), k = 0..n/2
    n_side = attrs["n_side"]
    kmax = max(n_side // 2, FORCING_K + 1)
    spec_idx = [nearest_index(ts, st) for st in spectrum_times if st <= ts[-1] + 1e-9]
    if spec_idx:
        rows = {}
        for i in spec_idx:
            group = [i] if spectrum_average <= 0 else \
                [j for j in range(ts.size) if abs(ts[j] - ts[i]) <= 0.5 * spectrum_average + 1e-9]
            acc = {"E": [], "literal": [], "pressure": [], "viscous": []}
            for j in group:
                x, y, u, v, rho = snap(j)
                _, e = energy_spectrum(x, y, u, v, m, rho, kmax, half, (xc, yc), kind, window=not periodic)
                _, lit = literal_energy_spectrum(x, y, u, v, np.full(x.size, m), rho, kmax, half, (xc, yc),
                                                 window=not periodic, kind=kind)
                p_ = np.asarray(ds["p"].values[j], float)
                _, ps = scalar_spectrum(x, y, p_, m, rho, kmax, half, (xc, yc), window=not periodic, kind=kind)
                one = {"E": e, "literal": lit, "pressure": ps}
                if "avx" in ds:
                    ax_, ay_ = (np.asarray(ds[k].values[j], float) for k in ("avx", "avy"))
                    _, one["viscous"] = co_spectrum(x, y, (ax_, ay_), (u, v), m, rho, kmax, half, (xc, yc),
                                                    window=not periodic, kind=kind)
                for k_, v_ in one.items():
                    acc[k_].append(v_)
                    if j == i:
                        rows.setdefault(k_, []).append(v_)
            for k_, v_ in acc.items():
                if v_:
                    rows.setdefault(f"{k_}_avg", []).append(np.mean(v_, axis=0))
        for k_, v_ in rows.items():
            data[f"spectrum_{k_}"] = (("spectrum", "k"), np.asarray(v_))
        coords["k"] = np.arange(kmax + 1)
        coords["spectrum_time"] = ("spectrum", ts[spec_idx])
        attrs["spectrum_average"] = float(spectrum_average)
        first = np.asarray(rows["E"][0])
        # the thesis' test of which spectrum it plotted: where the first one peaks at or above the forcing scale
        attrs["first_spectrum_peak_E"] = peak_wavenumber(first, FORCING_K) / FORCING_K
        attrs["first_spectrum_peak_literal"] = peak_wavenumber(np.asarray(rows["literal"][0]), FORCING_K) / FORCING_K
        attrs["final_departure_k_tilde"] = departure_wavenumber(np.asarray(rows["E"][-1])) / FORCING_K
        attrs.update(spectrum_slopes(np.arange(kmax + 1) / FORCING_K,
                                     {k_: np.asarray(rows[f"{k_}_avg"][-1]) for k_ in ("E", "literal", "pressure")},
                                     n_side / NOISE_SPACINGS / FORCING_K))

    # S2 over every fluid pair at the snapshot nearest structure_time
    if structure_time is not None and structure_time <= ts[-1] + 1e-9:
        i = nearest_index(ts, structure_time)
        x, y, u, v, rho = snap(i)
        edges = dp * np.geomspace(0.5, 2 * half / dp, 41)
        s2, npairs = structure_function(x[fluid], y[fluid], u[fluid], v[fluid], edges, period=period)
        r_tilde = np.sqrt(edges[1:] * edges[:-1]) / dp
        s2l, _, nl = longitudinal_structure_function(x[fluid], y[fluid], u[fluid], v[fluid], edges,
                                                     per_bin=structure_pairs, seed=int(cfg.get("seed", 0)),
                                                     period=period)
        data["S2"] = ("r_bin", s2)
        data["S2_pairs"] = ("r_bin", npairs)
        data["S2_longitudinal"] = ("r_bin", s2l)
        data["S2_longitudinal_pairs"] = ("r_bin", nl)
        coords["r_tilde"] = ("r_bin", r_tilde)
        r_f = 2 * half / FORCING_K / dp  # the forcing wavelength 2L/8 in particle spacings
        large = (r_f, min(4 * r_f, 0.5 * n_side))
        attrs.update({"structure_time": float(ts[i]), "r_tilde_forcing": r_f,
                      "S2_slope_small": structure_fit(r_tilde, s2, 2.0, r_f),
                      "S2_slope_large": structure_fit(r_tilde, s2, *large),
                      "S2L_slope_small": structure_fit(r_tilde, s2l, 2.0, r_f),
                      "S2L_slope_large": structure_fit(r_tilde, s2l, *large)})

    # pair-dispersion exit times from the tracks (Fig. 6.12)
    if "track_x" in ds and ds.sizes.get("frame", 0) > 1:
        ex = exit_times(ds["frame_time"].values, ds["track_x"].values, ds["track_y"].values, dp, p=exit_p,
                        n_pairs=exit_pairs, region=exit_region, seed=int(cfg.get("seed", 0)), period=period)
        for k_ in ("T_mean", "T_printed_mean", "pairs", "censored"):
            data[f"exit_{k_}"] = ("exit_bin", ex[k_])
        coords["exit_r_tilde"] = ("exit_bin", ex["r_tilde"])
        r_f = 2 * half / FORCING_K / dp
        attrs.update({"exit_t0": float(ds["frame_time"].values[0]), "exit_t1": float(ds["frame_time"].values[-1]),
                      "exit_frames": int(ds.sizes["frame"]), "exit_p": float(exit_p),
                      "exit_pairs_total": int(ex["pairs"].sum()), "exit_censored_total": int(ex["censored"].sum()),
                      "exit_slope_small": structure_fit(ex["r_tilde"], ex["T_mean"], 1.0, r_f),
                      "exit_slope_large": structure_fit(ex["r_tilde"], ex["T_mean"], r_f, min(100.0, 0.5 * n_side))})

    # the pressure field (Fig. 6.9) and its neighbour-to-neighbour jumps
    if pressure_time is not None and pressure_time <= ts[-1] + 1e-9:
        i = nearest_index(ts, pressure_time)
        x, y = (np.asarray(ds[k].values[i], float) for k in ("x", "y"))
        p_ = np.asarray(ds["p"].values[i], float)
        data["pressure_x"], data["pressure_y"], data["pressure_p"] = (("pressure_particle", a[fluid]) for a in (x, y, p_))
        q95, above = neighbour_pressure_jumps(x, y, p_, dp, kind)
        attrs.update({"pressure_time": float(ts[i]), "pressure_jump_p95": q95, "pressure_jump_above_1000": above})
        if "afx" in ds:  # the forcing field of that snapshot's half step (Fig. 6.2)
            fx, fy = (np.asarray(ds[k].values[i], float)[fluid] for k in ("afx", "afy"))
            data["forcing_fx"], data["forcing_fy"] = ("pressure_particle", fx), ("pressure_particle", fy)
            attrs["forcing_field_mean_square"] = float(np.mean(fx * fx + fy * fy))
        if "ax" in ds and "avx" in ds:  # Fig. 6.9(c): -grad P / rho (+ anti-clumping) = a - a_v - a_F
            pa = []
            for c in "xy":
                acc = np.asarray(ds[f"a{c}"].values[i], float) - np.asarray(ds[f"av{c}"].values[i], float)
                if f"af{c}" in ds:
                    acc = acc - np.asarray(ds[f"af{c}"].values[i], float)
                pa.append(acc[fluid])
            for c, acc in zip("xy", pa):
                data[f"pressure_a{c}"] = xr.Variable(
                    "pressure_particle", acc, {"long_name": f"{c} pressure acceleration -grad P / rho (+ anti-clumping)"
                                               " = a - a_v - a_F, last half step", "units": "1 (scene units)"})
    if "spectrum_viscous_avg" in data:
        kk = np.arange(kmax + 1) / FORCING_K
        noise = n_side / NOISE_SPACINGS / FORCING_K  # k~ of 8.3 particle spacings, the thesis' noise band
        pv = np.asarray(data["spectrum_viscous_avg"][1][-1])
        attrs["viscous_slope_noise"] = power_law_slope(kk, pv, max(noise, 1.0), kk[-1])
        attrs["viscous_slope_cascade"] = power_law_slope(kk, pv, 1.0, max(noise, 2.0))
        attrs["noise_k_tilde"] = noise
    out = xr.Dataset(data, coords=coords, attrs=attrs)
    if omega_fields:
        out = add_ragged_fields(out, omega_fields, ("field_x", "field_y", "field_omega", "field_speed"))
        out = out.assign_coords(field_time=("field", ts[sorted(omega_fields)]))
    return out


TRANSFER_SNAPSHOTS = 3  # window snapshots (evenly spread) at which the vorticity estimator's transfer is measured


def window_picks(in_s, count=TRANSFER_SNAPSHOTS):
    """Up to `count` snapshot indices spread evenly over the window mask in_s."""
    idx = np.flatnonzero(in_s)
    if idx.size == 0:
        return idx
    return idx[np.unique(np.linspace(0, idx.size - 1, min(count, idx.size)).round().astype(int))]


def _estimator_correction(attrs, cfg, snap, kind, ts, in_s, h_w, radius_factor, half, period, origin, nu):
    """The least-squares vorticity's transfer T at the forcing scale on the run's own positions (vorticity_transfer
    at TRANSFER_SNAPSHOTS window snapshots, two draws each; std over all) and what it corrects: <omega^2> / T,
    nu_eff T, and nu_eff from the viscous power alone, -<f_v.v> / (<omega^2> / T)."""
    pick = window_picks(in_s)
    if pick.size == 0 or not attrs["omega2_mean"] > 0:
        return {}
    kmin, kmax = int(cfg.get("forcing_kmin", 7)), int(cfg.get("forcing_kmax", 9))
    fluid = np.asarray(kind).ravel() == 0
    samples = []  # every draw at every picked snapshot
    for i in pick:
        x, y = snap(int(i))[:2]
        samples += transfer_draws(x, y, fluid, h_w, kmin, kmax, half, radius_factor, period, origin, 2,
                                  np.random.default_rng(int(i)))
    T, T_std = float(np.mean(samples)), float(np.std(samples, ddof=1)) if len(samples) > 1 else 0.0
    w2c = attrs["omega2_mean"] / T
    nu_c = attrs["nu_eff_mean"] * T

    def rel(nu_err, T_err):  # relative error of nu_eff T: nu_eff's and T's in quadrature
        return math.hypot(nu_err / attrs["nu_eff_mean"] if attrs["nu_eff_mean"] else 0.0, T_err / T if T else 0.0)

    se = rel(attrs.get("nu_eff_se", float("nan")), T_std / math.sqrt(len(samples)))  # of the mean
    return {"omega2_transfer": T, "omega2_transfer_std": T_std, "omega2_transfer_snapshots": int(pick.size),
            "nu_eff_corrected_se": abs(nu_c) * se, "nu_eff_corrected_over_nu_se": abs(nu_c) * se / nu,
            "omega2_corrected_mean": w2c, "omega2_corrected_std": attrs["omega2_std"] / T,
            "nu_eff_corrected": nu_c, "nu_eff_corrected_std": abs(nu_c) * rel(attrs["nu_eff_std"], T_std),
            "nu_eff_corrected_over_nu": nu_c / nu,
            "nu_eff_corrected_over_nu_std": abs(nu_c) * rel(attrs["nu_eff_std"], T_std) / nu,
            "nu_viscous_corrected": -attrs["fvv_mean"] / w2c, "nu_viscous_corrected_over_nu": -attrs["fvv_mean"]
            / w2c / nu}


def add_ragged_fields(out, fields, names):
    """Per-particle fields of several snapshots ({snapshot index: (array per name)}, in index order) as
    variables `names` on (`field`, `field_particle`), nan-padded to the longest."""
    order = sorted(fields)
    n_max = max(fields[i][0].size for i in order)
    for col, name in enumerate(names):
        arr = np.full((len(order), n_max), np.nan)
        for r_, i in enumerate(order):
            arr[r_, :fields[i][col].size] = fields[i][col]
        out[name] = (("field", "field_particle"), arr)
    return out
