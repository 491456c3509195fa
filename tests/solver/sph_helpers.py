"""Helpers of the solver tests (imported by the tests as a plain module): CLI runner, minimum image, and kernels written independently of
solver.kernels straight from the thesis formulas (2.4.5) and (2.4.6).

The reference gather loops below (gather_full_rates, gather_density_rate, gather_density_sum) are the solver
before the half-pair form, NOT an independent oracle: they use the solver's own kernel functions
(solver.kernels.kernel_gradient_factor / kernel_value) and are called with the solver's constants (the softening,
the mapped viscosity parameter). test_solver_pair_loops.py uses them for EQUIVALENCE tests (the refactored
half-pair loops equal the old loops to rounding). The physics oracle of the rates is test_solver_rates.py: numpy
sums from the thesis formulas with the numpy kernels here and constants taken from the thesis."""
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from numba import njit, prange

from solver.kernels import kernel_gradient_factor, kernel_support, kernel_value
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


def mpi_env(threads=1):
    env = dict(os.environ)
    env.update({"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
                "OMPI_MCA_mpi_yield_when_idle": "1",
                "NUMBA_NUM_THREADS": str(threads), "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"})
    return env


def run_mpi(ranks, command, cwd, timeout=600, threads=1):
    """Run `command` (a list) on `ranks` MPI ranks (`threads` numba threads each) in cwd; returns the
    CompletedProcess (text)."""
    cmd = [mpiexec(), "--oversubscribe", "-n", str(ranks)] + [str(a) for a in command]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=mpi_env(threads))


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


def wendland_c4_w(r, h):
    """Wendland C4 (Sec. 7.3): 9/(4 pi h^2) (1 - q/2)^6 (35 q^2/12 + 3 q + 1), q < 2."""
    q = np.asarray(r, float) / h
    s = np.clip(1.0 - q / 2.0, 0.0, None)
    return 9.0 / (4.0 * np.pi * h * h) * s ** 6 * (35.0 * q ** 2 / 12.0 + 3.0 * q + 1.0)


def wendland_c4_dwdr(r, h):
    q = np.asarray(r, float) / h
    s = np.clip(1.0 - q / 2.0, 0.0, None)
    # product rule on the formula: -3 s^5 (35 q^2/12 + 3 q + 1) + s^6 (35 q/6 + 3)
    return 9.0 / (4.0 * np.pi * h ** 3) * (-3.0 * s ** 5 * (35.0 * q ** 2 / 12.0 + 3.0 * q + 1.0)
                                           + s ** 6 * (35.0 * q / 6.0 + 3.0))


def wendland_c6_w(r, h):
    """Wendland C6 (Sec. 7.3): 78/(28 pi h^2) (1 - q/2)^8 (4 q^3 + 25 q^2/4 + 4 q + 1), q < 2."""
    q = np.asarray(r, float) / h
    s = np.clip(1.0 - q / 2.0, 0.0, None)
    return 78.0 / (28.0 * np.pi * h * h) * s ** 8 * (4.0 * q ** 3 + 25.0 * q ** 2 / 4.0 + 4.0 * q + 1.0)


def wendland_c6_dwdr(r, h):
    q = np.asarray(r, float) / h
    s = np.clip(1.0 - q / 2.0, 0.0, None)
    return 78.0 / (28.0 * np.pi * h ** 3) * (-4.0 * s ** 7 * (4.0 * q ** 3 + 25.0 * q ** 2 / 4.0 + 4.0 * q + 1.0)
                                             + s ** 8 * (12.0 * q ** 2 + 12.5 * q + 4.0))


def quintic_w(r, h):
    """Quintic spline: 7/(478 pi h^2) [(3-q)^5 - 6 (2-q)_+^5 + 15 (1-q)_+^5], q < 3."""
    q = np.asarray(r, float) / h
    p = lambda a: np.clip(a - q, 0.0, None)
    return 7.0 / (478.0 * np.pi * h * h) * (p(3.0) ** 5 - 6.0 * p(2.0) ** 5 + 15.0 * p(1.0) ** 5)


def quintic_dwdr(r, h):
    q = np.asarray(r, float) / h
    p = lambda a: np.clip(a - q, 0.0, None)
    return 7.0 / (478.0 * np.pi * h ** 3) * (-5.0 * p(3.0) ** 4 + 30.0 * p(2.0) ** 4 - 75.0 * p(1.0) ** 4)


KERNELS_NP = {"wendland_c2": (wendland_w, wendland_dwdr), "cubic_spline": (cubic_w, cubic_dwdr),
              "wendland_c4": (wendland_c4_w, wendland_c4_dwdr), "wendland_c6": (wendland_c6_w, wendland_c6_dwdr),
              "quintic_spline": (quintic_w, quintic_dwdr)}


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
# The gather form of the rate loops (as the solver had it before the half-pair form, commit acb5700, brought up to
# the present equations): every owned particle a sums over all its neighbours b through the cell list, one
# particle per prange iteration, each output written straight from its equation. Kept solely as the reference
# of tests/solver/test_solver_pair_loops.py; it shares nothing with solver.rates but the kernel functions (and the
# constants its callers pass in), so it proves the refactoring, not the physics (test_solver_rates.py does that).

@njit(inline="always", cache=True)
def artificial_viscosity(code, vdr, r, r2, rhoa, rhob, ca, cb, h, visc_a, visc_eps, vsig_w):
    """Pi_ab of (2.5.18), (2.5.14), (2.5.17) as printed (solver.rates has an equivalent with fewer divisions);
    vsig_w is the weight of |w| in the signal velocity of (2.5.18): 2 as printed, 0 linear."""
    if code == VISC_MONAGHAN_SIGNAL:
        if r == 0.0:
            return 0.0  # coincident particles: grad W = 0 there
        w = vdr / r
        vsig = ca + cb + vsig_w * abs(w)
        return -visc_a * vsig * w / (0.5 * (rhoa + rhob))
    if code == VISC_MONAGHAN_GINGOLD:
        return -visc_a * h * 0.5 * (ca + cb) * vdr / (0.5 * (rhoa + rhob) * (r2 + visc_eps * h * h))
    if code == VISC_CLEARY:
        return -visc_a * vdr / ((rhoa + rhob) * (r2 + visc_eps * h * h))
    return 0.0


@njit(inline="always", cache=True)
def anticlump_r(form, pra, prb, eps, tension):
    """R_ab of the anti-clumping term f_ab = R_ab (W(r_ab)/W(dp))^n of (2.10.1); pra, prb = P/rho^2.
    form 0, (2.10.2) as printed: R_ab = eps (P_a/rho_a^2 + P_b/rho_b^2).
    form 1, Monaghan (2000): R_ab = R_a + R_b with R_i = tension |P_i|/rho_i^2 if P_i < 0, else 0; but
    R_ab = eps (P_a/rho_a^2 + P_b/rho_b^2) when both pressures are positive."""
    if form == 0 or (pra > 0.0 and prb > 0.0):
        return eps * (pra + prb)
    ra = 0.0
    rb = 0.0
    if pra < 0.0:
        ra = tension * abs(pra)
    if prb < 0.0:
        rb = tension * abs(prb)
    return ra + rb


@njit(parallel=True, fastmath=False, cache=True)
def gather_full_rates(n_real, x, y, u, v, rho, m, pr2, cs, cell_of, cell_start, cell_order, ncx, ncy,
                      h, kcode, q0, vcode, visc_a, visc_eps, vsig_w, ac_eps, ac_n, ac_winv, ac_form, ac_tension,
                      walls, kind, bplane, plane_nx, plane_ny, plane_c, beta_max,
                      drho, ax, ay, avx, avy, acx, acy, wpp, wpv, grad):
    """Continuity (2.5.5), pressure (2.5.12) with anti-clumping (2.10.1) and viscosity, for every owned particle
    a as a sum over all its neighbours b != a (owned or ghost), every output computed unconditionally:

    drho       sum_b m_b (v^m_a - v_b) . grad_a W_ab, v^m_a a's velocity of motion (zero for a sliding wall,
               kind 2: a belt whose particles stay put), v_b the velocity b carries
    ax, ay     pressure + anti-clumping + viscous accelerations; avx, avy the viscous part; acx, acy the
               anti-clumping part -sum_b m_b f_ab grad_a W_ab (see anticlump_r; W(dp) = 1/ac_winv)
    wpp, wpv   for fluid a, the power its wall neighbours b feed in (0 for wall particles). Pressure: the
               pair's rate of change of a's kinetic + elastic energy and of b's elastic energy,
               m_a v_a . a^P_ab + m_a P_a/rho_a^2 drho_a(b) + m_b P_b/rho_b^2 drho_b(a)
               (a^P_ab the pressure acceleration of a due to b without anti-clumping, drho_a(b) the term of b in
               a's continuity sum, drho_b(a) that of a in b's). Viscous: the viscous force of b on a times b's
               velocity, m_a a^visc_ab . v_b.
    grad       (8, n): sum_b (m_b/rho_b) grad_a W_ab, then sum_b (m_b/rho_b) (f_b - f_a) grad_a W_ab for
               f = u, v, rho (x and y components each).

    kind (owned and ghosts, read only when `walls`): 0 fluid, 1 wall, 2 sliding wall; wall-wall pairs carry
    nothing. Morris (2.5.19) with mu = rho visc_a. First-order no-slip (Morris et al. 1997): when fluid particle
    a meets wall particle b whose wall is the plane n.r = c (bplane[b] >= 0), a's viscous term sees
    v_ab = beta (v_a - v_b), beta = min(beta_max, 1 + d_b/d_a), d_a = n.r_a - c, d_b = c - n.r_b (beta_max when
    d_a <= 0); a wall particle's own viscous term sees plain v_ab. Returns the number of interacting ordered
    pairs (a, b)."""
    r2max = (kernel_support(kcode) * h) ** 2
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
        ma = m[a]
        pa = pr2[a]
        ca = cs[a]
        ka = kind[a] if walls else 0
        uma = 0.0 if ka == 2 else ua  # a's velocity of motion
        vma = 0.0 if ka == 2 else va
        sd = 0.0
        spx = 0.0
        spy = 0.0
        svx = 0.0
        svy = 0.0
        sax = 0.0
        say = 0.0
        swp = 0.0
        swv = 0.0
        g = np.zeros(8)
        cnt = 0
        for yy in range(max(cy - REACH, 0), min(cy + REACH + 1, ncy)):
            for xx in range(max(cx - REACH, 0), min(cx + REACH + 1, ncx)):
                nb = yy * ncx + xx
                for k in range(cell_start[nb], cell_start[nb + 1]):
                    b = cell_order[k]
                    dx = xa - x[b]
                    dy = ya - y[b]
                    r2 = dx * dx + dy * dy
                    if r2 >= r2max or b == a:
                        continue
                    kb = kind[b] if walls else 0
                    if ka != 0 and kb != 0:
                        continue  # wall-wall pairs carry nothing
                    r = math.sqrt(r2)
                    q = r * invh
                    F = kernel_gradient_factor(kcode, q, q0) * fscale
                    gx = F * dx  # grad_a W_ab (2.4.7)
                    gy = F * dy
                    ub = u[b]
                    vb = v[b]
                    umb = 0.0 if kb == 2 else ub  # b's velocity of motion
                    vmb = 0.0 if kb == 2 else vb
                    mb = m[b]
                    rhob = rho[b]
                    pb = pr2[b]
                    # (2.5.5)
                    dd = mb * ((uma - ub) * gx + (vma - vb) * gy)
                    sd += dd
                    # (2.5.12)
                    pxab = -mb * (pa + pb) * gx
                    pyab = -mb * (pa + pb) * gy
                    spx += pxab
                    spy += pyab
                    # (2.10.1)
                    wr = kernel_value(kcode, q, q0) * ac_winv  # W(r_ab) / W(dp)
                    fab = anticlump_r(ac_form, pa, pb, ac_eps, ac_tension) * wr ** ac_n
                    sax -= mb * fab * gx
                    say -= mb * fab * gy
                    # viscosity
                    beta = 1.0
                    if walls and ka == 0 and bplane[b] >= 0:
                        pl = bplane[b]
                        da = plane_nx[pl] * xa + plane_ny[pl] * ya - plane_c[pl]
                        db = plane_c[pl] - plane_nx[pl] * x[b] - plane_ny[pl] * y[b]
                        beta = beta_max
                        if da > 0.0 and 1.0 + db / da < beta_max:
                            beta = 1.0 + db / da
                    dvx = beta * (ua - ub)
                    dvy = beta * (va - vb)
                    vxab = 0.0
                    vyab = 0.0
                    if vcode == VISC_MORRIS:
                        # (2.5.19): m_b (mu_a + mu_b) / (rho_a rho_b) F v_ab, mu = rho visc_a
                        f = mb * (rhoa * visc_a + rhob * visc_a) / (rhoa * rhob) * F
                        vxab = f * dvx
                        vyab = f * dvy
                    elif vcode != VISC_NONE:
                        pi = artificial_viscosity(vcode, dvx * dx + dvy * dy, r, r2, rhoa, rhob, ca, cs[b], h,
                                                  visc_a, visc_eps, vsig_w)
                        vxab = -mb * pi * gx
                        vyab = -mb * pi * gy
                    svx += vxab
                    svy += vyab
                    # power fed in by the walls
                    if ka == 0 and kb != 0:
                        ddb = ma * ((umb - ua) * -gx + (vmb - va) * -gy)  # a's term in b's continuity
                        swp += ma * (ua * pxab + va * pyab) + ma * pa * dd + mb * pb * ddb
                        swv += ma * (vxab * ub + vyab * vb)
                    # shifting gradients
                    wb = mb / rhob
                    g[0] += wb * gx
                    g[1] += wb * gy
                    g[2] += wb * (ub - ua) * gx
                    g[3] += wb * (ub - ua) * gy
                    g[4] += wb * (vb - va) * gx
                    g[5] += wb * (vb - va) * gy
                    g[6] += wb * (rhob - rhoa) * gx
                    g[7] += wb * (rhob - rhoa) * gy
                    cnt += 1
        drho[a] = sd
        ax[a] = spx + sax + svx
        ay[a] = spy + say + svy
        avx[a] = svx
        avy[a] = svy
        acx[a] = sax
        acy[a] = say
        wpp[a] = swp
        wpv[a] = swv
        for f in range(8):
            grad[f, a] = g[f]
        npairs += cnt
    return npairs


@njit(parallel=True, fastmath=False, cache=True)
def gather_density_rate(n_real, x, y, u, v, m, kind, cell_of, cell_start, cell_order, ncx, ncy, h, kcode, q0, drho):
    """Continuity equation (2.5.5) alone: the end-of-step D(r^1, v^1) of (2.7.11). Wall particles sum over
    fluid neighbours only."""
    r2max = (kernel_support(kcode) * h) ** 2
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
def gather_density_sum(n_real, x, y, m, cell_of, cell_start, cell_order, ncx, ncy, h, kcode, q0, shepard,
                       fluid_only, kind, rho):
    """rho_a = sum_b m_b W_ab (2.5.3 / 6.3.3), or its Shepard-corrected form (6.3.4) divided by
    sum_b (m_b/rho_b) W_ab -- with the old rho_b as the volume estimate, which is what makes the
    correction restore a uniform density exactly. The self term b = a is included, wall-wall pairs too. With
    fluid_only, particles of kind != 0 keep their density."""
    r2max = (kernel_support(kcode) * h) ** 2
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
        if not (fluid_only and kind[a] != 0):
            out[a] = s / sw if shepard else s
    for a in prange(n_real):
        rho[a] = out[a]


class Interrupt(KeyboardInterrupt):
    """What a test raises to stop a run as Ctrl-C would."""


def load_run(path):
    """A run file, loaded into memory and closed."""
    import xarray as xr

    with xr.open_dataset(path) as ds:
        return ds.load()


def stop_after_checkpoints(runner, k):
    """Run `runner` until it has written `k` checkpoints, then stop it with Interrupt (pytest.raises around)."""
    import pytest

    original, count = runner.save_checkpoint, {"n": 0}

    def save_then_stop():
        original()
        count["n"] += 1
        if count["n"] == k:
            raise Interrupt()

    runner.save_checkpoint = save_then_stop
    with pytest.raises(KeyboardInterrupt):
        runner.run()
    return runner


def reference_and_resumed(scene, cfg, tmp_path, k):
    """An uninterrupted run and the same run stopped after `k` checkpoints and resumed: (reference, resumed)
    datasets, for the resume-equals-uninterrupted tests."""
    import solver
    from solver.runner import Runner

    ref, out = tmp_path / "ref.nc", tmp_path / "cut.nc"
    Runner(solver.build(scene, cfg), ref, quiet=True).run()
    stop_after_checkpoints(Runner(solver.build(scene, cfg), out, quiet=True), k)
    Runner(solver.build(scene, cfg), out, quiet=True).run(resume=True)
    return load_run(ref), load_run(out)
