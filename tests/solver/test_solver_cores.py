"""The default thread count of `sphmix run` (solver/cores.py): the cores other processes leave free."""
import multiprocessing as mp
import os
import subprocess
import time

import netCDF4
import pytest

from solver.cores import busy_cores, free_thread_count
from sph_helpers import sphmix_cmd


@pytest.mark.parametrize("limit, cpus, busy, expected", [
    (2, 2, 0.0, 2), (2, 2, 0.4, 2), (2, 2, 0.6, 1), (2, 2, 1.0, 1), (2, 2, 2.0, 1), (2, 2, 3.0, 1),
    (8, 8, 2.2, 6), (4, 8, 1.0, 4), (4, 4, None, 4), (0, 4, None, 1)])
def test_free_thread_count_takes_the_cores_left_free(limit, cpus, busy, expected):
    assert free_thread_count(limit, cpus, busy) == expected


def _burn(stop):
    while not stop.is_set():
        pass


class Burner:
    """One process that keeps a core busy while the block runs."""

    def __enter__(self):
        self.stop = mp.Event()
        self.proc = mp.Process(target=_burn, args=(self.stop,), daemon=True)
        self.proc.start()
        time.sleep(0.3)
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.proc.join()


needs_two_cores = pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs 2 cores to leave one free")


@needs_two_cores
def test_a_burning_process_counts_as_a_busy_core():
    with Burner():
        busy = busy_cores(0.5)
    assert busy is not None and busy >= 0.7


def _run(tmp_path, threads):
    """`sphmix run` of a small Taylor-Green box beside a burner; NUMBA_NUM_THREADS=threads, or unset (None)."""
    out = tmp_path / f"tg{threads}.nc"
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_NUM_THREADS"}
    env.update({} if threads is None else {"NUMBA_NUM_THREADS": str(threads)})
    with Burner():
        r = subprocess.run(sphmix_cmd() + ["run", "taylor_green", "--set", "nx=12", "--set", "t_end=0.01",
                                           "--out", str(out)], cwd=tmp_path, env=env, capture_output=True,
                           text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    with netCDF4.Dataset(out) as ds:
        return int(ds.threads), r.stderr


@needs_two_cores
def test_a_run_without_numba_num_threads_leaves_the_busy_core_alone(tmp_path):
    cpus = os.cpu_count()
    assert _run(tmp_path, 2)[0] == 2  # the user's count, whatever the load
    threads, stderr = _run(tmp_path, None)  # the default: the burner's core left alone
    assert 1 <= threads <= cpus - 1
    assert f"running on {threads} thread(s) of {cpus}" in stderr
