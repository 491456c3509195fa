"""SPHMIX_JIT=serial (solver/jit.py): the parallel loops compiled as plain loops give the same bits as numba's
parallel compile, keep their machine code in a cache folder of their own, and a bad value is one line and exit 2."""
import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from sph_helpers import REPO, run_cli, sphmix_cmd

# a walled scene with the sphmix preset (shifting, Morris, first-order walls) and the forced box (its forcing
# loop is compiled with FMA contraction), a few dozen steps each
CASES = {
    "couette": ["--set", "method=sphmix", "--set", "ny=8", "--set", "t_end=0.02"],
    "forced_box": ["--set", "method=thesis", "--set", "n=12", "--set", "t_end=0.05"],
}


def _run(tmp_path, scene, mode):
    out = tmp_path / f"{scene}_{mode}.nc"
    env = {"NUMBA_NUM_THREADS": "1", "SPHMIX_JIT": mode}
    saved = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        r = run_cli(["run", scene, *CASES[scene], "--out", out, "--quiet"], cwd=tmp_path)
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    assert r.returncode == 0, r.stderr
    return out


@pytest.mark.parametrize("scene", sorted(CASES))
def test_serial_compile_gives_the_same_bits_as_the_parallel_one(tmp_path, scene):
    serial = xr.open_dataset(_run(tmp_path, scene, "serial"))
    parallel = xr.open_dataset(_run(tmp_path, scene, "parallel"))
    assert serial.sizes["time"] >= 2 and set(serial.data_vars) == set(parallel.data_vars)
    for name in serial.data_vars:
        a, b = serial[name].values, parallel[name].values
        assert a.shape == b.shape and np.array_equal(a, b, equal_nan=True), name


def _probe(env):
    code = ("import os, solver, solver.jit as j; from solver import rates; "
            "print(j.SERIAL, os.environ['NUMBA_CACHE_DIR'], "
            "rates.full_rates_loop(False, False, False, False).targetoptions.get('parallel', False))")
    env = {k: v for k, v in {**os.environ, **env}.items() if v is not None}
    return subprocess.run([sys.executable, "-c", code], cwd=REPO, env=env, capture_output=True, text=True,
                          timeout=120)


def test_serial_mode_compiles_without_parallel_and_caches_apart(tmp_path):
    cache = str(tmp_path / "cache")
    serial = _probe({"SPHMIX_JIT": "serial", "NUMBA_CACHE_DIR": cache})
    parallel = _probe({"SPHMIX_JIT": None, "NUMBA_CACHE_DIR": cache})
    assert serial.returncode == 0 and parallel.returncode == 0, serial.stderr + parallel.stderr
    assert serial.stdout.split() == ["True", os.path.join(cache, "serial"), "False"]
    assert parallel.stdout.split() == ["False", cache, "True"]


def test_parallel_mode_never_uses_an_inherited_serial_folder(tmp_path):
    # a serial-mode process's NUMBA_CACHE_DIR passed on to a parallel job (the scaling study's timing runs)
    cache = str(tmp_path / "cache")
    r = _probe({"SPHMIX_JIT": "parallel", "NUMBA_CACHE_DIR": os.path.join(cache, "serial")})
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["False", cache, "True"]


def test_a_bad_jit_mode_is_one_line_and_exit_2(tmp_path):
    r = _probe({"SPHMIX_JIT": "fast"})
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.strip().splitlines() == ["sphmix: SPHMIX_JIT must be 'parallel' or 'serial', not 'fast'"]


def _run_env(tmp_path, scene, name, env):
    out = tmp_path / f"{scene}_{name}.nc"
    full = {**os.environ, "NUMBA_NUM_THREADS": "2", **env}
    full.pop("SPHMIX_JIT", None)
    r = subprocess.run(sphmix_cmd() + ["run", scene, *CASES[scene], "--out", str(out), "--quiet"], cwd=tmp_path,
                       env=full, capture_output=True, text=True, timeout=600)
    return out, r


def test_dynamic_chunks_give_the_same_bits_as_the_static_split(tmp_path):
    """SPHMIX_PARALLEL_CHUNKSIZE=1 hands the pair loops' chunks to whichever of 2 threads is free."""
    runs = {}
    for name, size in (("static", "0"), ("dynamic", "1")):
        out, r = _run_env(tmp_path, "couette", name, {"SPHMIX_PARALLEL_CHUNKSIZE": size})
        assert r.returncode == 0, r.stderr
        runs[name] = xr.open_dataset(out)
    assert int(runs["static"].attrs["threads"]) == 2
    for name in runs["static"].data_vars:
        assert np.array_equal(runs["static"][name].values, runs["dynamic"][name].values, equal_nan=True), name


def test_a_bad_chunk_size_is_one_line_and_exit_2(tmp_path):
    out, r = _run_env(tmp_path, "couette", "bad", {"SPHMIX_PARALLEL_CHUNKSIZE": "-3"})
    assert r.returncode == 2 and not out.exists()
    assert r.stderr.strip().splitlines() == [
        "sphmix: SPHMIX_PARALLEL_CHUNKSIZE must be a whole number >= 0, not '-3'"]
