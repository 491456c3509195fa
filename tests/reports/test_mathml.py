"""The report's equations (reports/templates/method.html) are MathML Core: well-formed, no plain-text span.eq left,
and really laid out as mathematics in headless Chromium (fractions stacked, not inline text)."""
import re
import statistics
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path

import pytest

from reports.check import browser_check, browser_required, find_chromium, static_problems

REPO = Path(__file__).resolve().parents[2]
METHOD = REPO / "reports" / "templates" / "method.html"

# SPHMIX_REQUIRE_BROWSER=1 (set by .ci/run) turns a missing Chromium into a failure instead of a skip
needs_chromium = pytest.mark.skipif(find_chromium() is None and not browser_required(),
                                    reason="headless chromium not installed (.ci/setup installs it)")

# MathML Core elements (https://w3c.github.io/mathml-core/#mathml-elements-and-attributes) this template may use
MATHML_CORE = {"math", "mrow", "mi", "mn", "mo", "mtext", "mspace", "ms", "msub", "msup", "msubsup", "munder",
               "mover", "munderover", "mfrac", "msqrt", "mroot", "mstyle", "mpadded", "mphantom", "merror",
               "mtable", "mtr", "mtd", "mmultiscripts", "mprescripts", "none", "semantics", "annotation",
               "annotation-xml"}
# elements with a fixed number of children (MathML Core 3.3-3.4); a wrong count silently renders as an error box
ARITY = {"mfrac": 2, "msub": 2, "msup": 2, "msubsup": 3, "munder": 2, "mover": 2, "munderover": 3, "mroot": 2}
TOKENS = {"mi", "mn", "mo", "mtext", "ms"}
VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}
# the thesis equation numbers of the display equations, in order (two of them are ours and unnumbered)
EQNOS = ["(2.1.3)", "(2.5.5)", "(2.5.6), (2.5.7)", "(2.5.12), (2.5.13)"]


class _Nesting(HTMLParser):
    """Checks that every non-void element is closed in order; collects the source span of each <math>."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.problems, self.maths, self._math_start = [], [], [], None

    def handle_starttag(self, tag, attrs):
        if tag == "math":
            if self._math_start is not None:
                self.problems.append(f"nested <math> at {self.getpos()}")
            self._math_start = self.getpos()
        if tag not in VOID:
            self.stack.append((tag, self.getpos()))

    def handle_startendtag(self, tag, attrs):
        if tag not in VOID and tag != "mspace":
            self.problems.append(f"self-closed <{tag}/> at {self.getpos()} (HTML ignores the slash)")

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1][0] != tag:
            self.problems.append(f"</{tag}> at {self.getpos()} closes {self.stack[-1] if self.stack else 'nothing'}")
            return
        self.stack.pop()
        if tag == "math":
            self.maths.append((self._math_start, self.getpos()))
            self._math_start = None


def _math_sources(text):
    """The source text of every <math>...</math> in ``text`` (no nesting, checked by _Nesting)."""
    return re.findall(r"<math\b.*?</math>", text, flags=re.S)


def _check_tree(el, path="math"):
    problems = []
    tag = el.tag
    if tag not in MATHML_CORE:
        problems.append(f"{path}: <{tag}> is not a MathML Core element")
    kids = list(el)
    if tag in ARITY and len(kids) != ARITY[tag]:
        problems.append(f"{path}: <{tag}> has {len(kids)} children, needs {ARITY[tag]}")
    if tag in TOKENS and (kids or not (el.text or "").strip()):
        problems.append(f"{path}: token <{tag}> must hold text only")
    for i, k in enumerate(kids):
        problems += _check_tree(k, f"{path}/{k.tag}[{i}]")
    return problems


def test_method_html_nests_and_every_math_is_well_formed_mathml():
    text = METHOD.read_text(encoding="utf-8")
    parser = _Nesting()
    parser.feed(text)
    parser.close()
    assert parser.problems == []
    assert parser.stack == [], f"unclosed elements: {parser.stack}"
    sources = _math_sources(text)
    assert len(sources) == len(parser.maths) == text.count("<math") >= 30
    for src in sources:
        root = ET.fromstring(src)  # well-formed XML: balanced, quoted attributes, no HTML-only entities
        assert root.tag == "math"
        assert root.get("display") in (None, "block"), src[:80]
        assert _check_tree(root) == [], src[:200]


def test_no_plain_text_equations_left():
    text = METHOD.read_text(encoding="utf-8")
    assert not re.search(r'class="eq"', text)
    displays = re.findall(r'<span class="eqrow"><math display="block">.*?</math>(.*?)</span>', text, flags=re.S)
    assert len(displays) == text.count('<math display="block">') == 6
    assert [re.sub(r"<.*?>", "", d) for d in displays if d] == EQNOS
    assert all(d == "" or d.startswith('<span class="eqno">') for d in displays)
    for src in _math_sources(text):  # no HTML sub/sup markup inside the formulas
        assert "<sub>" not in src and "<sup>" not in src and "&" not in src.replace("&lt;", ""), src[:120]


def test_equations_keep_their_content():
    """Spot checks that the typeset equations still say what the thesis says (chapter 2)."""
    text = METHOD.read_text(encoding="utf-8")
    maths = [ET.fromstring(s) for s in _math_sources(text)]
    blocks = [m for m in maths if m.get("display") == "block"]
    flat = ["".join(m.itertext()) for m in blocks]
    assert flat[0] == "Aa=∑bmbAbρbWab"                                       # (2.1.3)
    assert flat[1] == "dρadt=∑bmbvab·∇aWab"                                   # (2.5.5)
    assert flat[2] == "P=B[(ρρ0)γ−1],γ=7,B=cs2ρ0γ"                            # (2.5.6), (2.5.7)
    assert flat[3] == "dvadt=−∑bmb(Paρa2+Pbρb2+Πab)∇aWab+Fextern"             # (2.5.12), (2.5.13)
    assert flat[4] == "vab=β(va−vwall),β=min(βmax,1+dwalldfluid)"
    assert flat[5] == "δr=−κh2∇C,κ=min(AUδth,0.9·2peak),"
    # the fractions are where the thesis has them: A_b/rho_b, drho/dt, rho/rho0, P/rho^2, c_s^2 rho0/gamma
    fracs = [["".join(c.itertext()) for c in f] for f in blocks[3].iter("mfrac")]
    assert fracs == [["dva", "dt"], ["Pa", "ρa2"], ["Pb", "ρb2"]]


def test_report_embeds_the_mathml_unchanged(synthetic_report):
    page = synthetic_report.read_text(encoding="utf-8")
    method = METHOD.read_text(encoding="utf-8")
    assert method in page
    assert page.count("<math") == method.count("<math")
    assert static_problems(synthetic_report) == []  # no network fetch, no script: MathML needs neither


@pytest.mark.browser
@needs_chromium
def test_chromium_lays_out_the_mathml(synthetic_report):
    """In headless Chromium every <math> of the method section has a box, fractions are stacked (numerator above
    denominator, taller than a single-line identifier) and display equations are block math beside their numbers:
    MathML layout is really on, not unknown elements shown as inline text."""
    sels = ["#method math", "#method mfrac", "#method math > mi", "#method .eqrow"]
    v = browser_check(synthetic_report, geometry=sels)
    assert v["ok"], v
    g = v["geometry"]
    n_math = METHOD.read_text(encoding="utf-8").count("<math")
    assert len(g["#method math"]) == n_math
    for b in g["#method math"]:
        assert b["ns"] == "http://www.w3.org/1998/Math/MathML", b
        assert b["width"] > 0 and b["height"] > 0, b
    assert sum(b["display"] == "block math" for b in g["#method math"]) == 6
    assert all(b["display"] in ("math", "block math") for b in g["#method math"])

    mi_height = max(b["height"] for b in g["#method math > mi"])  # a single-line identifier at the top level
    assert mi_height > 0
    fracs = g["#method mfrac"]
    assert len(fracs) >= 20
    for f in fracs:
        num, den = f["children"]
        assert f["height"] > 1.2 * mi_height, (f, mi_height)
        assert num["y"] + num["height"] <= den["y"] + 1, f"numerator not above denominator: {f}"
        assert f["width"] < num["width"] + den["width"], f"fraction laid out side by side: {f}"

    rows = g["#method .eqrow"]
    assert len(rows) == 6
    for row in rows:
        math = row["children"][0]
        assert math["tag"] == "math" and math["height"] > 1.5 * mi_height, row
        for eqno in row["children"][1:]:  # the equation number sits to the right, on the same line
            assert eqno["tag"] == "span" and eqno["x"] >= math["x"] + math["width"] - 1, row
            centre = eqno["y"] + eqno["height"] / 2
            assert math["y"] <= centre <= math["y"] + math["height"], row
    heights = [r["height"] for r in rows]
    assert statistics.median(heights) < 200  # one line each, not wrapped into a column
