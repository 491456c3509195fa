"""numba's threading layer (solver/threading_layer.py): TBB where its library is installed beside this Python,
OpenMP otherwise or where the user names it; no environment variable leaks to child processes; a run gives the
same bits on either layer."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from solver.threading_layer import TBB_LIBRARY, load_tbb

ROOT = Path(__file__).resolve().parents[2]
HAS_TBB = (Path(sys.prefix) / "lib" / TBB_LIBRARY).exists()
PARALLEL_RUN = """
import os, solver
import numpy as np, numba
@numba.njit(parallel=True)
def total(a):
    s = 0.0
    for i in numba.prange(a.size):
        s += a[i]
    return s
total(np.ones(100))
print(numba.threading_layer(), os.environ.get("NUMBA_THREADING_LAYER", "unset"))
"""


def _layer_used(extra_env):
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_THREADING_LAYER"} | extra_env | {
        "NUMBA_NUM_THREADS": "2"}
    return subprocess.run([sys.executable, "-c", PARALLEL_RUN], env=env, cwd=ROOT, capture_output=True, text=True,
                          check=True).stdout.split()


def test_without_the_library_nothing_loads(tmp_path):
    assert not load_tbb(tmp_path)
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / TBB_LIBRARY).write_text("not a library")
    assert not load_tbb(tmp_path)   # a file that does not load counts as missing


def test_tbb_where_installed_the_users_choice_wins_and_nothing_is_exported():
    assert _layer_used({}) == ["tbb" if HAS_TBB else "omp", "unset"]
    assert _layer_used({"NUMBA_THREADING_LAYER": "omp"}) == ["omp", "omp"]


@pytest.mark.skipif(not HAS_TBB, reason="the tbb extra is not installed (pip install -e '.[tbb]')")
def test_a_run_gives_the_same_bits_on_tbb_with_two_threads_as_on_openmp_with_one(tmp_path):
    out = {}
    for layer, threads in (("omp", 1), ("tbb", 2)):
        out[layer] = tmp_path / f"{layer}.nc"
        env = dict(os.environ, NUMBA_THREADING_LAYER=layer, NUMBA_NUM_THREADS=str(threads))
        env.pop("SPHMIX_JIT", None)
        subprocess.run([str(Path(sys.prefix) / "bin" / "sphmix"), "run", "taylor_green", "--set", "nx=30",
                        "--set", "t_end=0.05", "--set", "jitter=0.2", "--quiet", "--out", str(out[layer])],
                       env=env, check=True, capture_output=True)
    a, b = xr.open_dataset(out["omp"]), xr.open_dataset(out["tbb"])
    assert a.attrs["threading_layer"] == "omp" and b.attrs["threading_layer"] == "tbb"
    assert b.attrs["threads"] == 2
    for k in a.data_vars:
        assert np.array_equal(a[k].values, b[k].values, equal_nan=True), k
