"""The solver's source hash (standard library only, so solver/__init__ can key numba's cache by it before numba is
imported): the first 12 hex digits of a sha256 over every .py file under solver/ (subfolders included,
__pycache__ left out), in the order of their POSIX paths relative to solver/; each file adds its relative path
(UTF-8), a NUL byte, its content bytes and a NUL byte."""
import functools
import hashlib
from pathlib import Path

SOLVER_DIR = Path(__file__).resolve().parent
SOLVER_HASH_DIGITS = 12


def folder_hash(folder):
    """The hash (module docstring) of the .py files under `folder`."""
    folder = Path(folder)
    files = sorted((p.relative_to(folder).as_posix(), p) for p in folder.rglob("*.py")
                   if "__pycache__" not in p.relative_to(folder).parts)
    h = hashlib.sha256()
    for rel, p in files:
        h.update(rel.encode("utf-8") + b"\0")
        h.update(p.read_bytes() + b"\0")
    return h.hexdigest()[:SOLVER_HASH_DIGITS]


@functools.lru_cache(maxsize=None)
def solver_hash():
    """folder_hash of solver/, computed once per process (the Runner calls it when it is created, before the run,
    so an edit during a run does not change it)."""
    return folder_hash(SOLVER_DIR)
