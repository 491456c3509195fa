"""The published numbers of analysis.literature against their sources: every thesis quote must occur verbatim
(whitespace aside) in the thesis text and contain the number it stands for, so a mistyped value fails here
rather than being checked against itself."""
import re
from pathlib import Path

import pytest

from analysis.literature import LITERATURE, THESIS

import os

SEED = Path("shared") / "seed" / "000_c6c7214fcc735127.txt"


def _thesis_path():
    """SPHMIX_THESIS_TEXT (or SPHMIX_SHARED/seed/...), else ../shared/seed next to the clone (or next to any
    parent), else /work/shared."""
    if os.environ.get("SPHMIX_THESIS_TEXT"):
        return Path(os.environ["SPHMIX_THESIS_TEXT"])
    if os.environ.get("SPHMIX_SHARED"):
        return Path(os.environ["SPHMIX_SHARED"]) / SEED.relative_to("shared")
    here = Path(__file__).resolve()
    for parent in list(here.parents) + [Path("/work")]:
        if (parent / SEED).exists():
            return parent / SEED
    return here.parents[3] / SEED


THESIS_TXT = _thesis_path()


def _norm(s):
    return re.sub(r"\s+", " ", s).strip()


@pytest.fixture(scope="module")
def thesis_text():
    if not THESIS_TXT.exists():  # CI (CI=true) must have it; a user's clone without ../shared skips, named in README
        if os.environ.get("CI"):
            pytest.fail(f"the thesis text is needed for this check: {THESIS_TXT} (or set SPHMIX_THESIS_TEXT)")
        pytest.skip(f"the thesis text is not beside this clone ({THESIS_TXT}); set SPHMIX_THESIS_TEXT")
    return _norm(THESIS_TXT.read_text())


def _number_forms(v):
    """How the thesis may write the number: 0.6, 60, -0.63 as −0.63 or t^{-0.63}, 13600 as 13,600, 5e-4 as
    5 \\times 10^{-4}, 1e-3 as 0.1%."""
    if isinstance(v, bool) or v is None:
        return []
    if isinstance(v, int) or float(v).is_integer():
        i = int(v)
        return [str(i), f"{i:,}"]
    f = float(v)
    mantissa, exponent = f"{abs(f):e}".split("e")
    sci = f"{float(mantissa):g} \\times 10^{{{int(exponent)}}}"
    return [repr(f), f"{f:g}", repr(abs(f)), f"{abs(f):g}", sci, f"{100 * f:g}%"]


@pytest.mark.parametrize("key", sorted(k for k, r in LITERATURE.items() if r.quote))
def test_quote_is_in_the_source_and_states_the_value(key, thesis_text):
    r = LITERATURE[key]
    assert _norm(r.quote) in thesis_text, f"{key}: quote not found in the thesis"
    for value in (r.value if isinstance(r.value, tuple) else (r.value,)):
        forms = _number_forms(value)
        if forms:
            assert any(f in r.quote for f in forms), f"{key}: {value!r} does not appear in its quote"


def test_every_entry_names_its_source():
    for key, r in LITERATURE.items():
        assert r.source and r.where and r.text, key
        if r.source == THESIS and r.value is not None and key not in ("ch5_n",):
            assert r.quote, f"{key}: a thesis number needs its quote"


def test_a_wrong_number_is_caught(thesis_text):
    """Control: the same quote with the number changed is not in the thesis."""
    q = LITERATURE["ch5_strong"].quote.replace("10 of them", "11 of them")
    assert _norm(q) not in thesis_text
