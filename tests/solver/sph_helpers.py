"""Helpers of the solver tests (imported by the tests as a plain module): CLI runner, minimum image, and kernels written independently of
solver.kernels straight from the thesis formulas (2.4.5) and (2.4.6)."""
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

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
