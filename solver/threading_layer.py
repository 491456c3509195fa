"""The threading layer of numba's parallel loops: TBB when its library is installed beside this Python (the
`tbb` wheel puts libtbb.so.12 in <prefix>/lib, outside the loader's search path; solver/__init__ loads it so that
numba's default choice finds it), else OpenMP."""
import ctypes
import sys
from pathlib import Path

TBB_LIBRARY = "libtbb.so.12"   # the soname numba's TBB pool links against (TBB 2021-2022)


def load_tbb(prefix=sys.prefix):
    """Load the TBB library of the Python at `prefix` into this process (globally, so that numba's TBB pool
    binds to it). True if it loaded."""
    path = Path(prefix) / "lib" / TBB_LIBRARY
    if not path.exists():
        return False
    try:
        ctypes.CDLL(str(path), mode=ctypes.RTLD_GLOBAL)
    except OSError:
        return False
    return True


def layer_in_use():
    """The layer numba's parallel loops ran on, or the one requested where none has run yet."""
    import os

    import numba

    try:
        return numba.threading_layer()
    except ValueError:   # no parallel region has run in this process
        return os.environ.get("NUMBA_THREADING_LAYER", "default")
