"""Golden runs (tests/golden, README there): every scene under each method preset, a tiny case advanced a fixed
number of steps, must reproduce its stored final state and energy ledger BIT FOR BIT. A refactor that moves any
number by 1e-12 fails here; a change meant to move numbers regenerates the files
(`.venv/bin/python tests/golden/regenerate.py [--only NAME]`) and its commit says why."""
import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

GOLDEN = Path(__file__).resolve().parents[1] / "golden"


def _load_cases():
    """tests/golden/cases.py under a name of its own (the table the regenerate script uses)."""
    name = "sphmix_golden_cases"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, GOLDEN / "cases.py")
        mod = importlib.util.module_from_spec(spec)
        sys.modules[name] = mod  # before exec: dataclasses look their module up
        spec.loader.exec_module(mod)
    return sys.modules[name]


cases = _load_cases()


def _regen(name):
    return f"{cases.REGENERATE} --only {name}"


@pytest.mark.parametrize("name", list(cases.CASES))
def test_golden_run_is_reproduced_bit_for_bit(name):
    case = cases.CASES[name]
    assert case.path.exists(), f"no golden file {case.path.name}: run `{_regen(name)}`"
    ref = cases.load(case)
    meta = ref["meta"]
    assert meta["overrides"] == case.all_overrides() and meta["steps"] == case.steps, (
        f"the case table (tests/golden/cases.py) no longer matches {case.path.name} "
        f"(stored {meta['overrides']}, {meta['steps']} steps): run `{_regen(name)}`")
    diffs = cases.differences(ref, cases.run(case))
    if diffs:
        import numba

        pytest.fail(f"{name} ({case.scene}, method {case.method}, {case.steps} steps) moved from its golden run "
                    f"(made with numpy {meta['numpy']}, numba {meta['numba']}, {meta['platform']}; now numpy "
                    f"{np.__version__}, numba {numba.__version__}):\n  " + "\n  ".join(diffs) +
                    f"\nIf the change is meant to move numbers: `{_regen(name)}` (or without --only for every case) "
                    f"and say why in the commit.", pytrace=False)


def test_the_comparison_sees_a_change_of_1e_12():
    """Perturbing one stored value by 1e-12 relative (an array entry, a ledger scalar) must fail the comparison,
    and the report must name it with its size."""
    ref = cases.load(cases.CASES["decaying_box-thesis"])
    assert cases.differences(ref, ref) == []
    for key in ("rho", "x", "diag/kinetic_energy", "diag/anticlump_energy"):
        got = {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in ref.items()}
        a = got[key].reshape(-1)
        i = int(np.argmax(np.abs(a)))
        assert a[i] != 0.0
        a[i] *= 1.0 + 1e-12
        diffs = cases.differences(ref, got)
        assert len(diffs) == 1 and diffs[0].startswith(f"{key}: 1/"), diffs
        rel = float(diffs[0].split("max rel ")[1])
        assert 0.5e-12 < rel < 2e-12, diffs
    got = dict(ref)
    del got["diag/kinetic_energy"]
    assert cases.differences(ref, got) == ["diag/kinetic_energy: missing from the run"]


def test_every_golden_file_is_in_the_case_table():
    stale = sorted(p.name for p in GOLDEN.glob("*.npz") if p.stem not in cases.CASES)
    assert not stale, f"golden files without a case in tests/golden/cases.py: {stale}"
