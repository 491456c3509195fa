"""The solver's OpenMP spin default (solver/__init__.py): a short GOMP_SPINCOUNT unless the user set one, in place
before numba starts its OpenMP pool (benchmarks/bench_load.py measures why)."""
import os
import subprocess
import sys

PROBE = ("import os, solver, numba, numpy as np\n"
         "from numba import njit, prange\n"
         "@njit(parallel=True)\n"
         "def f(a):\n"
         "    s = 0.0\n"
         "    for i in prange(a.size):\n"
         "        s += a[i]\n"
         "    return s\n"
         "f(np.ones(4))\n"
         "print(os.environ.get('GOMP_SPINCOUNT'), numba.threading_layer())\n")


def _probe(**env):
    base = {k: v for k, v in os.environ.items() if k != "GOMP_SPINCOUNT"}
    out = subprocess.run([sys.executable, "-c", PROBE], env={**base, **env}, capture_output=True, text=True,
                         check=True).stdout.split()
    return out


def test_short_spin_by_default_and_the_users_value_wins():
    # the spin setting is libgomp's: on the OpenMP layer (TBB is the default where installed) it is the one in use
    spin, layer = _probe(NUMBA_THREADING_LAYER="omp")
    assert spin == "10000"
    assert layer == "omp"
    assert _probe(NUMBA_THREADING_LAYER="omp", GOMP_SPINCOUNT="300000")[0] == "300000"
