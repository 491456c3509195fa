"""sphmix solver: 2D weakly-compressible SPH (Robinson 2009, chapter 2), numba-compiled."""
from .version import __version__

import os as _os
import sys as _sys

# numba's parallel loops run on OpenMP threads, which spin GOMP_SPINCOUNT times after each parallel region before
# they sleep (libgomp's default 300,000). Beside other busy processes that spinning takes the CPU from the thread
# still working: a 2-thread Taylor-Green run at 50^2 beside two CPU burners took 4.5-21 us per particle-step
# against 2.5 us on 1 thread. A short spin keeps it at 0.9x the 1-thread time there and costs a few per cent on
# a quiet machine (benchmarks/bench_load.py). Set before numba starts its OpenMP pool; the user's value wins.
_os.environ.setdefault("GOMP_SPINCOUNT", "10000")

# numba's on-disk cache (cache=True) keys a function by its own file only: after an edit of an inlined helper in
# another file (a kernel in kernels.py inlined into the pair loops of rates.py) it would load stale machine code.
# Keyed by the solver's source hash, every edit compiles afresh (old folders can be deleted). The user's value wins.
# SPHMIX_JIT=serial compiles the parallel loops serially (solver/jit.py), and numba's cache key does not say so:
# that machine code goes to a `serial` folder inside the cache folder (the user's one too).
_SERIAL_CACHE = "serial"
_jit = _os.environ.get("SPHMIX_JIT", "")
if _jit not in ("", "parallel", "serial"):
    print(f"sphmix: SPHMIX_JIT must be 'parallel' or 'serial', not {_jit!r}", file=_sys.stderr)
    raise SystemExit(2)
if "NUMBA_CACHE_DIR" not in _os.environ:
    from .source_hash import SOLVER_DIR as _DIR, solver_hash as _hash

    _os.environ["NUMBA_CACHE_DIR"] = str(_DIR / "__pycache__" / f"numba-{_hash()}")
_in_serial_folder = _os.path.basename(_os.path.normpath(_os.environ["NUMBA_CACHE_DIR"])) == _SERIAL_CACHE
if _jit == "serial" and not _in_serial_folder:
    _os.environ["NUMBA_CACHE_DIR"] = _os.path.join(_os.environ["NUMBA_CACHE_DIR"], _SERIAL_CACHE)
elif _jit != "serial" and _in_serial_folder:
    # inherited from a serial-mode process (a workflow that imported us for another job): parallel code goes to
    # the folder above, never among the serial machine code
    _os.environ["NUMBA_CACHE_DIR"] = _os.path.dirname(_os.path.normpath(_os.environ["NUMBA_CACHE_DIR"]))
# numba's parallel loops run on Intel TBB's work-stealing scheduler when its library is installed (the extra `tbb`):
# beside a process that holds a core, a 2-thread run at 50^2 took 1.05x the 1-thread time on TBB against 2.39x on
# OpenMP, whose even split waits at every loop's end for the thread that shares the busy core; 13 % faster at 300^2
# on a quiet machine (benchmarks/README.md). The same bits on either layer. The library sits in the venv's lib/,
# which the loader does not search: loaded here by path, so numba's default choice (TBB first, then OpenMP) finds
# it. No environment variable is set, so child processes that do not import us choose as before. A layer the user
# names in NUMBA_THREADING_LAYER other than tbb is left alone.
from .threading_layer import load_tbb as _load_tbb  # noqa: E402

if _os.environ.get("NUMBA_THREADING_LAYER", "default") in ("default", "tbb", "safe", "threadsafe", "forksafe"):
    _load_tbb()
if "numba" in _sys.modules:  # imported before us: its config has read the environment already
    from numba.core import config as _config

    _config.reload_config()

from .errors import InputError, NumericalFailure  # noqa: E402


def build(scene, overrides=None):
    """A ready-to-step Simulation from a built-in scene name or YAML file and key overrides."""
    from .scenes import load_scene
    from .simulation import Simulation

    sc, params = load_scene(scene, dict(overrides or {}))
    return Simulation(sc.build(params), params)


__all__ = ["build", "InputError", "NumericalFailure", "__version__"]
