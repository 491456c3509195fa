"""Rebuild the golden runs (tests/golden/NAME.npz) from the case table in tests/golden/cases.py.

    .venv/bin/python tests/golden/regenerate.py                 # every case
    .venv/bin/python tests/golden/regenerate.py --only NAME     # one case (repeat --only for more)
    .venv/bin/python tests/golden/regenerate.py --check         # compare only, write nothing
    .venv/bin/python tests/golden/regenerate.py --list          # the table

When to run it: only after a change that is MEANT to move the solver's numbers (a physics fix, a new default,
a reordered sum that changes the rounding), once tests/solver/test_golden_runs.py has shown which cases moved and by
how much, and after checking the move is the intended one (the validation tests still pass). Also after adding or
editing a case in cases.py. A refactor that is meant to change nothing must not need it: that is what the golden
runs are for.

The commit that carries regenerated files must say why the numbers moved (which change, which cases, how large
the differences were: this script prints them before it overwrites a file). The files are bitwise references for
this platform and these numpy/numba versions (recorded in each file's meta); a new platform or a version upgrade
that moves them is also a reason to regenerate, and the commit should say so.

Results do not depend on the numba thread count, so any NUMBA_NUM_THREADS will do (1 keeps the machine free).
"""
import argparse
import os
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[1]))  # the repository, for `import solver` outside the virtualenv's install

import cases  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", action="append", metavar="NAME", choices=list(cases.CASES),
                    help="regenerate only this case (repeatable); names: " + ", ".join(cases.CASES))
    ap.add_argument("--check", action="store_true", help="compare with the stored files, write nothing")
    ap.add_argument("--list", action="store_true", help="print the case table and exit")
    a = ap.parse_args(argv)
    if a.list:
        for c in cases.CASE_LIST:
            print(f"{c.name:26s} {c.scene:18s} {c.method:7s} {c.steps:3d} steps  {c.overrides}")
        return 0
    chosen = [cases.CASES[n] for n in a.only] if a.only else cases.CASE_LIST
    moved = 0
    for c in chosen:
        t0 = time.perf_counter()
        got = cases.run(c)
        diffs = None
        if c.path.exists():
            ref = cases.load(c)
            diffs = cases.differences(ref, got)
            if ref["meta"].get("overrides") != c.all_overrides() or ref["meta"].get("steps") != c.steps:
                diffs.append("the case's overrides or steps changed in cases.py")
        status = "new" if diffs is None else ("unchanged" if not diffs else "MOVED")
        moved += bool(diffs)
        if not a.check and status != "unchanged":
            cases.write(c, got)
        size = c.path.stat().st_size if c.path.exists() else 0
        print(f"{c.name:26s} {status:9s} {got['x'].shape[0]:5d} particles  {size / 1024:6.1f} KiB  "
              f"{time.perf_counter() - t0:5.1f} s" + ("" if a.check or status == "unchanged" else "  (written)"))
        for line in diffs or ():
            print("    " + line)
    stale = sorted(p.name for p in HERE.glob("*.npz") if p.stem not in cases.CASES)
    if stale:
        print("not in the case table (delete them if the case was removed): " + ", ".join(stale))
    return 1 if a.check and moved else 0


if __name__ == "__main__":
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")  # before solver imports numba
    sys.exit(main())
