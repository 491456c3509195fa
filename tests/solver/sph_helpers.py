"""Helpers of the solver tests (imported by the tests as a plain module): CLI runner, minimum image, and kernels written independently of
solver.kernels straight from the thesis formulas (2.4.5) and (2.4.6)."""
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from numba import njit, prange

from solver.kernels import kernel_gradient_factor, kernel_value
from solver.neighbours import REACH
from solver.rates import VISC_CLEARY, VISC_MONAGHAN_GINGOLD, VISC_MONAGHAN_SIGNAL, VISC_MORRIS, VISC_NONE

REPO = Path(__file__).resolve().parents[2]
SPHMIX = REPO / ".venv" / "bin" / "sphmix"


def sphmix_cmd():
    if SPHMIX.exists():
        return [str(SPHMIX)]
    return [sys.executable, "-m", "solver.cli"]


def run_cli(args, cwd, timeout=300):
    """Run `sphmix ARGS` in cwd; returns the CompletedProcess (text)."""
    env = dict(os.environ)
    env.setdefault("NUMBA_NUM_THREADS", "2")
    return subprocess.run(sphmix_cmd() + [str(a) for a in args], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env=env)


def mpiexec():
    """The launcher of the venv's Open MPI (pip wheel), else one on PATH; None when there is none."""
    import shutil

    for cand in (Path(sys.executable).parent / "mpiexec", shutil.which("mpiexec")):
        if cand and Path(cand).exists():
            return str(cand)
    return None


def mpi_env():
    env = dict(os.environ)
    env.update({"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
                "OMPI_MCA_mpi_yield_when_idle": "1",
                "NUMBA_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"})
    return env


def run_mpi(ranks, command, cwd, timeout=600):
    """Run `command` (a list) on `ranks` MPI ranks in cwd; returns the CompletedProcess (text)."""
    cmd = [mpiexec(), "--oversubscribe", "-n", str(ranks)] + [str(a) for a in command]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=mpi_env())


def min_image(d, length):
    """Minimum-image separation on a periodic side of the given length."""
    return d - length * np.round(d / length)


# --------------------------------------------------------------------------- independent kernels (numpy)
def wendland_w(r, h):
    """(2.4.6) W = 7/(64 pi h^2) (2-q)^4 (1+2q), q < 2."""
    q = np.asarray(r, float) / h
    t = np.clip(2.0 - q, 0.0, None)
    return 7.0 / (64.0 * math.pi * h * h) * t ** 4 * (1.0 + 2.0 * q)


def wendland_dwdr(r, h):
    """d/dr of (2.4.6): 7/(64 pi h^3) (-10 q (2-q)^3)."""
    q = np.asarray(r, float) / h
    t = np.clip(2.0 - q, 0.0, None)
    return 7.0 / (64.0 * math.pi * h ** 3) * (-10.0 * q * t ** 3)


def cubic_w(r, h):
    """(2.4.5) W = 5/(14 pi h^2) [(2-q)^3 - 4 (1-q)^3 (q < 1)], q < 2."""
    q = np.asarray(r, float) / h
    t = np.clip(2.0 - q, 0.0, None)
    s = np.clip(1.0 - q, 0.0, None)
    return 5.0 / (14.0 * math.pi * h * h) * (t ** 3 - 4.0 * s ** 3)


def cubic_dwdr(r, h):
    q = np.asarray(r, float) / h
    t = np.clip(2.0 - q, 0.0, None)
    s = np.clip(1.0 - q, 0.0, None)
    return 5.0 / (14.0 * math.pi * h ** 3) * (-3.0 * t ** 2 + 12.0 * s ** 2)


KERNELS_NP = {"wendland_c2": (wendland_w, wendland_dwdr), "cubic_spline": (cubic_w, cubic_dwdr)}


def pair_geometry(x, y, lx=None, ly=None):
    """All-pairs separations r_ab = r_a - r_b (minimum image on periodic sides given a length)."""
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    if lx is not None:
        dx = min_image(dx, lx)
    if ly is not None:
        dy = min_image(dy, ly)
    return dx, dy, np.hypot(dx, dy)


# --------------------------------------------------------------------------- reference pair loops
# The gather form of the rate loops as the solver had it before the half-pair form (commit acb5700): every
# owned particle a sums over all its neighbours b through the cell list, one particle per prange iteration.
# Kept solely as the reference of tests/solver/test_solver_pair_loops.py.

@njit(inline="always", cache=True)
def artificial_viscosity(code, vdr, r, r2, rhoa, rhob, ca, cb, h, visc_a, visc_eps):
    """Pi_ab of (2.5.18), (2.5.14), (2.5.17) as printed (solver.rates has an equivalent with fewer divisions)."""
    if code == VISC_MONAGHAN_SIGNAL:
        w = vdr / r
        vsig = ca + cb + 2.0 * abs(w)
        return -visc_a * vsig * w / (0.5 * (rhoa + rhob))
    if code == VISC_MONAGHAN_GINGOLD:
        return -visc_a * h * 0.5 * (ca + cb) * vdr / (0.5 * (rhoa + rhob) * (r2 + visc_eps * h * h))
    if code == VISC_CLEARY:
        return -visc_a * vdr / ((rhoa + rhob) * (r2 + visc_eps * h * h))
    return 0.0


@njit(parallel=True, fastmath=False, cache=True)
def gather_full_rates(n_real, x, y, u, v, rho, m, pr2, cs, cell_of, cell_start, cell_order, ncx, ncy,
               h, kcode, q0, vcode, visc_a, visc_eps, nu, ac_eps, ac_n, ac_winv, shift,
               walls, kind, bplane, plane_nx, plane_ny, plane_c, beta_max,
               drho, ax, ay, avx, avy, gcx, gcy):
    """Continuity (2.5.5), pressure (2.5.12) with optional anti-clumping (2.10.1-2.10.2) and viscosity.

    `walls` is False for a scene without wall particles: then kind and bplane are never read, so a periodic
    scene pays nothing for them. `kind` covers owned and ghost particles: 0 fluid, 1 wall, 2 sliding wall.
    Wall-wall pairs are skipped.
    Writes drho, the total acceleration (ax, ay) and its viscous part (avx, avy) for owned particles, and,
    when `shift` is set, the gradient of the particle concentration grad C_a = sum_b (m_b/rho_b) grad W_ab
    (gcx, gcy) for particle shifting.

    First-order no-slip (Morris et al. 1997, Section 2.6): when fluid particle a meets wall particle b whose
    wall is the plane n.r = c (bplane[b] >= 0), the viscous terms see v_ab = beta (v_a - v_wall) with
    beta = min(beta_max, 1 + d_b/d_a), d the distances to the plane: the wall velocity extrapolated
    antisymmetrically across the boundary. Continuity and pressure use the wall velocity itself.
    Returns the number of interacting pairs.
    """
    r2max = 4.0 * h * h
    invh = 1.0 / h
    fscale = 1.0 / (h * h * h * h)  # kernel_gradient_factor returns h^4 F
    npairs = 0
    for a in prange(n_real):
        c = cell_of[a]
        cy = c // ncx
        cx = c - cy * ncx
        xa = x[a]
        ya = y[a]
        ua = u[a]
        va = v[a]
        rhoa = rho[a]
        pa = pr2[a]
        ca = cs[a]
        fluid_a = (not walls) or kind[a] == 0
        # a sliding wall (kind 2, a belt: velocity set, particles fixed) does not move, so its own
        # continuity sees zero velocity; its neighbours still see the belt velocity
        ua_c = ua
        va_c = va
        if walls and kind[a] == 2:
            ua_c = 0.0
            va_c = 0.0
        sd = 0.0
        sx = 0.0
        sy = 0.0
        svx = 0.0
        svy = 0.0
        scx = 0.0
        scy = 0.0
        cnt = 0
        for yy in range(max(cy - REACH, 0), min(cy + REACH + 1, ncy)):
            for xx in range(max(cx - REACH, 0), min(cx + REACH + 1, ncx)):
                nb = yy * ncx + xx
                for k in range(cell_start[nb], cell_start[nb + 1]):
                    b = cell_order[k]
                    dx = xa - x[b]
                    dy = ya - y[b]
                    r2 = dx * dx + dy * dy
                    if r2 >= r2max or b == a or (not fluid_a and kind[b] != 0):
                        continue  # wall-wall pairs carry nothing (a sliding lid would corrupt corner densities)
                    r = math.sqrt(r2)
                    q = r * invh
                    F = kernel_gradient_factor(kcode, q, q0) * fscale
                    gx = F * dx
                    gy = F * dy
                    dvx = ua - u[b]
                    dvy = va - v[b]
                    mb = m[b]
                    sd += mb * ((ua_c - u[b]) * gx + (va_c - v[b]) * gy)
                    coef = pa + pr2[b]
                    if ac_eps > 0.0:
                        # (2.10.2) f_ab = eps (P_a/rho_a^2 + P_b/rho_b^2) (W(r)/W(dp))^n
                        coef += ac_eps * coef * (kernel_value(kcode, q, q0) * ac_winv) ** ac_n
                    sx -= mb * coef * gx
                    sy -= mb * coef * gy
                    if walls and fluid_a and bplane[b] >= 0:
                        g = bplane[b]
                        da = plane_nx[g] * xa + plane_ny[g] * ya - plane_c[g]
                        db = plane_c[g] - plane_nx[g] * x[b] - plane_ny[g] * y[b]
                        beta = beta_max
                        if da > 0.0 and 1.0 + db / da < beta_max:
                            beta = 1.0 + db / da
                        dvx *= beta
                        dvy *= beta
                    if vcode == VISC_MORRIS:
                        rhob = rho[b]
                        f = mb * nu * (rhoa + rhob) * F / (rhoa * rhob)
                        svx += f * dvx
                        svy += f * dvy
                    elif vcode != VISC_NONE:
                        vdr = dvx * dx + dvy * dy
                        pi = artificial_viscosity(vcode, vdr, r, r2, rhoa, rho[b], ca, cs[b], h, visc_a, visc_eps)
                        svx -= mb * pi * gx
                        svy -= mb * pi * gy
                    if shift:
                        vb = mb / rho[b]
                        scx += vb * gx
                        scy += vb * gy
                    cnt += 1
        drho[a] = sd
        ax[a] = sx + svx
        ay[a] = sy + svy
        avx[a] = svx
        avy[a] = svy
        if shift:
            gcx[a] = scx
            gcy[a] = scy
        npairs += cnt
    return npairs


@njit(parallel=True, fastmath=False, cache=True)
def gather_density_rate(n_real, x, y, u, v, m, kind, cell_of, cell_start, cell_order, ncx, ncy, h, kcode, q0, drho):
    """Continuity equation (2.5.5) alone: the end-of-step D(r^1, v^1) of (2.7.11). Wall particles sum over
    fluid neighbours only."""
    r2max = 4.0 * h * h
    invh = 1.0 / h
    fscale = 1.0 / (h * h * h * h)
    for a in prange(n_real):
        c = cell_of[a]
        cy = c // ncx
        cx = c - cy * ncx
        xa = x[a]
        ya = y[a]
        ua = u[a]
        va = v[a]
        fluid_a = kind[a] == 0
        if kind[a] == 2:  # a sliding wall does not move
            ua = 0.0
            va = 0.0
        sd = 0.0
        for yy in range(max(cy - REACH, 0), min(cy + REACH + 1, ncy)):
            for xx in range(max(cx - REACH, 0), min(cx + REACH + 1, ncx)):
                nb = yy * ncx + xx
                for k in range(cell_start[nb], cell_start[nb + 1]):
                    b = cell_order[k]
                    dx = xa - x[b]
                    dy = ya - y[b]
                    r2 = dx * dx + dy * dy
                    if r2 >= r2max or b == a or (not fluid_a and kind[b] != 0):
                        continue
                    F = kernel_gradient_factor(kcode, math.sqrt(r2) * invh, q0) * fscale
                    sd += m[b] * ((ua - u[b]) * F * dx + (va - v[b]) * F * dy)
        drho[a] = sd


@njit(parallel=True, fastmath=False, cache=True)
def gather_density_sum(n_real, x, y, m, cell_of, cell_start, cell_order, ncx, ncy, h, kcode, q0, shepard, rho):
    """rho_a = sum_b m_b W_ab (2.5.3 / 6.3.3), or its Shepard-corrected form (6.3.4) divided by
    sum_b (m_b/rho_b) W_ab -- with the old rho_b as the volume estimate, which is what makes the
    correction restore a uniform density exactly. The self term b = a is included."""
    r2max = 4.0 * h * h
    invh = 1.0 / h
    wscale = 1.0 / (h * h)
    out = rho.copy()
    for a in prange(n_real):
        c = cell_of[a]
        cy = c // ncx
        cx = c - cy * ncx
        xa = x[a]
        ya = y[a]
        s = 0.0
        sw = 0.0
        for yy in range(max(cy - REACH, 0), min(cy + REACH + 1, ncy)):
            for xx in range(max(cx - REACH, 0), min(cx + REACH + 1, ncx)):
                nb = yy * ncx + xx
                for k in range(cell_start[nb], cell_start[nb + 1]):
                    b = cell_order[k]
                    dx = xa - x[b]
                    dy = ya - y[b]
                    r2 = dx * dx + dy * dy
                    if r2 >= r2max:
                        continue
                    w = kernel_value(kcode, math.sqrt(r2) * invh, q0) * wscale
                    s += m[b] * w
                    sw += m[b] / rho[b] * w
        out[a] = s / sw if shepard else s
    for a in prange(n_real):
        rho[a] = out[a]
