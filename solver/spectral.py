"""Spectral reference solver: 2D incompressible Navier-Stokes in the no-slip square [-1, 1]^2.

Stream-function form, Legendre-Galerkin (Shen 1994): psi = sum_jk Psi_jk phi_j(x) phi_k(y) with the biharmonic
basis phi_k = L_k - 2(2k+5)/(2k+7) L_{k+2} + (2k+3)/(2k+7) L_{k+4}, which has phi = phi' = 0 at x = +-1, so
u = psi_y, v = -psi_x vanish on the walls (no slip, no flux) for every coefficient set. With omega = v_x - u_y =
-lap psi the vorticity equation omega_t + u.grad omega = nu lap omega, tested with phi_i(x) phi_k(y) and
integrated by parts (the boundary terms vanish), reads

    A(Psi_t) = -F(u.grad omega) - nu B(Psi),   A(Psi) = K Psi M + M Psi K,   B(Psi) = Q Psi M + 2 K Psi K + M Psi Q,

with the 1D matrices M = (phi_i, phi_j), K = (phi_i', phi_j'), Q = (phi_i'', phi_j'') and F the quadrature
projection onto the test functions. The same forms give the diagnostics exactly: E = 1/2 int |u|^2 = 1/2 Psi:A(Psi),
Z = 1/2 int omega^2 = 1/2 Psi:B(Psi), L = int (x v - y u) = 2 int psi. The product u.grad omega is evaluated on a
Gauss-Legendre grid fine enough (3/2 of the degree) that int (u.grad omega) psi = 0 holds to rounding, so the
advection conserves E exactly in the semi-discrete system and dE/dt = -2 nu Z.

Time stepping: the low-storage IMEX Runge-Kutta of Spalart, Moser & Rogers (1991), RK3 for advection and
Crank-Nicolson-like stages for viscosity; each stage solves (A + beta_k nu dt B) Psi' = rhs with a sparse LU
factorised once. Transforms are dense matrix products (the grids here are <= 300 points; BLAS is faster than
building FFT plans for a Chebyshev grid at these sizes and the Gauss quadrature is exact).

Units: as the scene's (the box half-width 1, velocities as in the field file), per unit density.
"""
from __future__ import annotations

import math
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.polynomial import legendre as leg

# Spalart, Moser & Rogers (1991), Appendix A: explicit weights gamma, zeta; implicit alpha (old) and beta (new)
SMR_GAMMA = (8.0 / 15.0, 5.0 / 12.0, 3.0 / 4.0)
SMR_ZETA = (0.0, -17.0 / 60.0, -5.0 / 12.0)
SMR_ALPHA = (4.0 / 15.0, 1.0 / 15.0, 1.0 / 6.0)
SMR_BETA = SMR_ALPHA
INERTIA = 8.0 / 3.0  # int (x^2 + y^2) dA over [-1, 1]^2 (rigid-rotation L~ of Section 5.4, per unit density)


def shen_coefficients(nb):
    """(nb, nb + 4) Legendre coefficients of phi_0..phi_{nb-1}: phi_k = L_k + a_k L_{k+2} + b_k L_{k+4}."""
    s = np.zeros((nb, nb + 4))
    k = np.arange(nb)
    s[k, k] = 1.0
    s[k, k + 2] = -2.0 * (2 * k + 5) / (2 * k + 7)
    s[k, k + 4] = (2 * k + 3) / (2 * k + 7)
    return s


def basis_values(nb, x, deriv=0):
    """(len(x), nb): the deriv-th derivative of every phi_k at the points x."""
    c = leg.legder(shen_coefficients(nb).T, m=deriv, axis=0) if deriv else shen_coefficients(nb).T
    return leg.legvander(np.asarray(x, float), c.shape[0] - 1) @ c


def quadrature_points(nb):
    """Gauss-Legendre points and weights exact for int (u.grad omega) phi (degree <= 3 (nb + 3) - 1)."""
    deg = nb + 3
    return leg.leggauss(int(math.ceil((3 * deg + 1) / 2)))


def mass_matrices(nb):
    """(M, K, Q): (phi_i, phi_j), (phi_i', phi_j'), (phi_i'', phi_j'') by exact Gauss quadrature, as sparse."""
    xq, wq = leg.leggauss(nb + 4)
    out = []
    for d in range(3):
        b = basis_values(nb, xq, d)
        m = b.T @ (wq[:, None] * b)
        m[np.abs(m) < 1e-13 * np.abs(m).max()] = 0.0  # banded: offsets 0, +-2, +-4 (M), 0, +-2 (K), 0 (Q)
        out.append(sp.csr_matrix(m))
    return tuple(out)


class SpectralBox:
    """The Galerkin system of one resolution nb = N - 4 (N Legendre modes per direction) and viscosity nu."""

    def __init__(self, n_modes, nu, advection=True):
        if n_modes < 8:
            raise ValueError(f"n_modes: at least 8 Legendre modes per direction, got {n_modes}")
        self.nb = nb = int(n_modes) - 4
        self.nu = float(nu)
        self.advection = bool(advection)
        self.M, self.K, self.Q = mass_matrices(nb)
        self.xq, self.wq = quadrature_points(nb)
        self.b = [basis_values(nb, self.xq, d) for d in range(4)]
        self.bw = self.b[0] * self.wq[:, None]  # weighted test functions for F
        kron = lambda p, q: sp.kron(p, q, format="csc")  # noqa: E731  (row-major vec of Psi: (i, k) -> i nb + k)
        self.A = kron(self.K, self.M) + kron(self.M, self.K)
        self.B = kron(self.Q, self.M) + 2.0 * kron(self.K, self.K) + kron(self.M, self.Q)
        xm, wm = leg.leggauss(nb + 4)
        self.moment = basis_values(nb, xm).T @ wm  # int phi_i dx
        self._lu = {}

    # ---- fields on grids ----
    def grid_fields(self, psi):
        """u, v, omega_x, omega_y on the quadrature grid [a (x), b (y)] from the coefficients Psi."""
        b0, b1, b2, b3 = self.b
        t0, t1, t2, t3 = psi @ b0.T, psi @ b1.T, psi @ b2.T, psi @ b3.T
        u = b0 @ t1
        v = -(b1 @ t0)
        wx = -(b3 @ t0 + b1 @ t2)
        wy = -(b2 @ t1 + b0 @ t3)
        return u, v, wx, wy

    def advection_term(self, psi):
        """R = -F(u.grad omega): the projection of the advection onto phi_i(x) phi_k(y)."""
        if not self.advection:
            return np.zeros_like(psi)
        u, v, wx, wy = self.grid_fields(psi)
        return -(self.bw.T @ (u * wx + v * wy) @ self.bw)

    def evaluate(self, psi, x, y):
        """u, v, omega on the tensor grid x (columns) by y (rows): arrays [j (y), i (x)]."""
        bx = [basis_values(self.nb, x, d) for d in range(3)]
        by = [basis_values(self.nb, y, d) for d in range(3)]
        u = bx[0] @ psi @ by[1].T
        v = -(bx[1] @ psi @ by[0].T)
        w = -(bx[2] @ psi @ by[0].T + bx[0] @ psi @ by[2].T)
        return u.T, v.T, w.T

    # ---- projections and diagnostics ----
    def apply(self, op, psi):
        return (op @ psi.ravel()).reshape(psi.shape)

    def solve(self, c_a, c_b, rhs):
        """(c_a A + c_b B) Psi = rhs, factorised once per (c_a, c_b)."""
        key = (c_a, c_b)
        if key not in self._lu:
            self._lu[key] = spla.splu((c_a * self.A + c_b * self.B).tocsc(), permc_spec="COLAMD")
        return self._lu[key].solve(rhs.ravel()).reshape(rhs.shape)

    def project_velocity(self, x, y, u, v):
        """Psi of the L2-nearest no-slip divergence-free field to (u, v) given on the grid x, y (arrays [y, x]):
        A(Psi) = int (u d_y - v d_x)(phi_i phi_k), with (u, v) interpolated (cubic) to a fine Gauss grid."""
        from scipy.interpolate import RectBivariateSpline

        xq, wq = leg.leggauss(max(2 * (self.nb + 4), 2 * len(x)))
        uq = RectBivariateSpline(y, x, u, kx=3, ky=3, s=0)(xq, xq).T  # [a (x), b (y)]
        vq = RectBivariateSpline(y, x, v, kx=3, ky=3, s=0)(xq, xq).T
        b0, b1 = basis_values(self.nb, xq, 0) * wq[:, None], basis_values(self.nb, xq, 1) * wq[:, None]
        rhs = b0.T @ uq @ b1 - b1.T @ vq @ b0
        return self.solve(1.0, 0.0, rhs)

    def energy(self, psi):
        """E = 1/2 int |u|^2 dA = 1/2 Psi:A(Psi)."""
        return 0.5 * float(np.vdot(psi, self.apply(self.A, psi)))

    def enstrophy(self, psi):
        """Z = 1/2 int omega^2 dA = 1/2 Psi:B(Psi)."""
        return 0.5 * float(np.vdot(psi, self.apply(self.B, psi)))

    def angular_momentum(self, psi):
        """L = int (x v - y u) dA = 2 int psi dA (by parts, psi = 0 on the walls)."""
        return 2.0 * float(self.moment @ psi @ self.moment)

    def stokes_eigenvalues(self, count=4):
        """The smallest eigenvalues of lap^2 psi = -lambda lap psi with psi = d psi/dn = 0 (B v = lambda A v)."""
        import scipy.linalg

        return scipy.linalg.eigh(self.B.toarray(), self.A.toarray(), eigvals_only=True,
                                 subset_by_index=[0, count - 1])

    def stokes_mode(self, index=0):
        """Coefficients of the index-th Stokes eigenmode, scaled to E = 1/2 * 4 (RMS speed 1)."""
        import scipy.linalg

        _, vec = scipy.linalg.eigh(self.B.toarray(), self.A.toarray(), subset_by_index=[index, index])
        psi = vec[:, 0].reshape(self.nb, self.nb)
        return psi * math.sqrt(2.0 / self.energy(psi))

    # ---- time stepping ----
    def step(self, psi, dt):
        """One SMR IMEX-RK3 step: (A + beta nu dt B) Psi' = (A - alpha nu dt B) Psi + dt (gamma R + zeta R_prev)."""
        r_prev = None
        for g, z, a, b in zip(SMR_GAMMA, SMR_ZETA, SMR_ALPHA, SMR_BETA):
            r = self.advection_term(psi)
            rhs = self.apply(self.A, psi) - a * self.nu * dt * self.apply(self.B, psi) + dt * g * r
            if z:
                rhs += dt * z * r_prev
            psi = self.solve(1.0, b * self.nu * dt, rhs)
            r_prev = r
        return psi

    def diagnostics(self, psi):
        e = self.energy(psi)
        z = self.enstrophy(psi)
        lam = self.angular_momentum(psi)
        return e, z, lam


def step_times(dt, t_end, snapshot_times=()):
    """Step times 0 = t_0 < ... = t_end: every snapshot time is one of them, each segment between two of them
    taken in equal steps of at most dt (so a few distinct steps, each factorised once)."""
    marks = sorted({0.0, float(t_end)} | {float(t) for t in snapshot_times if 0 < t < t_end})
    out = [0.0]
    for a, b in zip(marks[:-1], marks[1:]):
        k = max(1, int(math.ceil((b - a) / dt - 1e-9)))
        out += [a + (b - a) * (i + 1) / k for i in range(k)]
        out[-1] = b
    return np.array(out), marks


def run(box, psi0, dt, t_end, snapshot_times=(), grid_points=129, progress=None, check_every=200):
    """March psi0 to t_end in steps of at most dt that land on every snapshot time (``step_times``); returns an
    xarray.Dataset: series on ``time`` (every step) energy, enstrophy, angular_momentum, L_tilde, k2; the
    snapshots u, v, omega on a uniform grid of grid_points per side (walls included), t = 0 and t_end always."""
    import xarray as xr

    t, marks = step_times(dt, t_end, snapshot_times)
    n_steps = t.size - 1
    xg = np.linspace(-1.0, 1.0, grid_points)
    series = np.empty((n_steps + 1, 3))
    snaps = []
    psi = psi0.copy()
    series[0] = box.diagnostics(psi)
    e0 = series[0, 0]
    t_wall = time.perf_counter()
    marks = set(marks)
    for s in range(n_steps + 1):
        if t[s] in marks:
            snaps.append((t[s], box.evaluate(psi, xg, xg)))
        if s == n_steps:
            break
        h = float(t[s + 1] - t[s])
        psi = box.step(psi, round(h, 15))
        series[s + 1] = box.diagnostics(psi)
        if not np.all(np.isfinite(series[s + 1])) or series[s + 1, 0] > 4.0 * e0:
            raise FloatingPointError(f"spectral run blew up at t = {t[s + 1]:.4g} (E = {series[s + 1, 0]:.3g}, "
                                     f"E(0) = {e0:.3g}): reduce dt")
        if progress and (s + 1) % check_every == 0:
            progress(s + 1, n_steps, time.perf_counter() - t_wall)
    e, z, lam = series.T
    st = np.array([s[0] for s in snaps])
    ds = xr.Dataset(
        {"energy": ("time", e), "enstrophy": ("time", z), "angular_momentum": ("time", lam),
         "L_tilde": ("time", lam / np.sqrt(2.0 * e * INERTIA)), "k2": ("time", z / e / math.pi ** 2),
         "u": (("snapshot", "y", "x"), np.stack([s[1][0] for s in snaps])),
         "v": (("snapshot", "y", "x"), np.stack([s[1][1] for s in snaps])),
         "omega": (("snapshot", "y", "x"), np.stack([s[1][2] for s in snaps])),
         "psi_final": (("j", "k"), psi)},
        coords={"time": t, "snapshot_time": ("snapshot", st), "x": xg, "y": xg})
    ds["energy"].attrs.update(long_name="E = 1/2 int |u|^2 dA (per unit density)")
    ds["enstrophy"].attrs.update(long_name="Z = 1/2 int omega^2 dA")
    ds["angular_momentum"].attrs.update(long_name="L = int (x v - y u) dA")
    ds["L_tilde"].attrs.update(long_name="L / sqrt(2 E I), I = 8/3 (rigid rotation, Section 5.4)")
    ds["k2"].attrs.update(long_name="<k^2> = Z / E in integer wavenumbers (5.6.2): (Z/E) L^2 / pi^2")
    ds.attrs.update(n_modes=box.nb + 4, nu=box.nu, dt=float(np.max(np.diff(t))), t_end=float(t[-1]),
                    scheme="Legendre-Galerkin, SMR IMEX-RK3",
                    wall_seconds=time.perf_counter() - t_wall, steps=n_steps)
    return ds


def auto_dt(n_modes, max_speed, cfl=0.5):
    """Step of the explicit advection: cfl / (N max|u|) (measured at N = 96, max|u| = 2.8: cfl 1 stable, 2 not)."""
    return cfl / (n_modes * max_speed)


def run_field(x, y, u, v, re, n_modes, t_end, dt=0.0, cfl=0.5, snapshot_times=(), grid_points=129, progress=None):
    """Project a gridded field (arrays [y, x]) onto the no-slip basis and run it; see ``run``."""
    box = SpectralBox(n_modes, 1.0 / re)
    psi0 = box.project_velocity(x, y, u, v)
    if dt <= 0:
        dt = auto_dt(n_modes, float(np.sqrt(np.max(u * u + v * v))), cfl)
    ds = run(box, psi0, dt, t_end, snapshot_times, grid_points, progress)
    ds.attrs.update(re=float(re), cfl=float(cfl), projected_energy_fraction=float(
        box.energy(psi0) / (0.5 * _grid_energy(x, y, u, v))))
    return ds


def _grid_energy(x, y, u, v):
    """int |u|^2 dA of the gridded field by the trapezoidal rule."""
    return float(np.trapezoid(np.trapezoid(u * u + v * v, x, axis=1), y))


def print_progress(step, n_steps, seconds):
    import sys

    eta = seconds / step * (n_steps - step)
    print(f"[spectral] step {step} / {n_steps}  {step / seconds:.1f} steps/s  ETA {eta:.0f} s", file=sys.stderr)
