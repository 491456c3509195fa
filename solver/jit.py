"""numba's njit for the solver, with one switch: SPHMIX_JIT=serial compiles the loops marked parallel=True as plain
loops (prange is then range), which can only use one thread. On one core that halves the compile (a walled scene's
pair loops: 11 s against 24 s) but the steps are about 20 % slower (Taylor-Green 150^2: 1.27 against 1.11 us per
particle-step; parallel loops are outlined with their arrays marked as not aliasing, which LLVM vectorises better).
So it pays only where compiling is most of a job's cost: the smoke profile sets it (config key `jit`). Unset or
`parallel`: numba's behaviour. The results are the same bits either way (the loops' sums go by fixed blocks, not by
thread; tests/solver/test_solver_jit.py). solver/__init__ keeps the serial machine code in a cache folder of its
own, since numba's cache key does not include the parallel option."""
import os

from numba import njit as _numba_njit

JIT_MODES = ("parallel", "serial")
JIT_MODE = os.environ.get("SPHMIX_JIT", "") or "parallel"
SERIAL = JIT_MODE == "serial"


def njit(*args, **options):
    """numba.njit(*args, **options), with parallel=False when SERIAL."""
    if SERIAL:
        options.pop("parallel", None)
    return _numba_njit(*args, **options)


def parallel_chunksize():
    """SPHMIX_PARALLEL_CHUNKSIZE (default 0): numba's chunk size for parallel loops. 0 splits each loop's range
    evenly over the threads once (static); n > 0 hands out n iterations at a time to whichever thread is free, so a
    thread whose core another process shares takes fewer. The pair loops' iterations are chunks of particles with
    their own rows, reduced in a fixed order, so the bits do not depend on which thread ran which."""
    value = os.environ.get("SPHMIX_PARALLEL_CHUNKSIZE", "0")
    if not value.isdigit():
        from .errors import InputError

        raise InputError(f"SPHMIX_PARALLEL_CHUNKSIZE must be a whole number >= 0, not {value!r}")
    return int(value)


def apply_parallel_chunksize():
    """Set numba's parallel chunk size (parallel_chunksize) for loops launched from this thread."""
    if not SERIAL:
        from numba import set_parallel_chunksize

        set_parallel_chunksize(parallel_chunksize())
