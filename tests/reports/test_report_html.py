"""The HTML report opens offline: renders in headless Chromium, every image loads, no link is broken, nothing
is fetched from the network."""
import re
import shutil
from html.parser import HTMLParser
from pathlib import Path

import matplotlib.pyplot as plt
import pytest

from reports.check import (browser_check, browser_required, chromium, find_chromium, png_size, references,
                           static_problems)

# SPHMIX_REQUIRE_BROWSER=1 (set by .ci/run) turns a missing Chromium into a failure instead of a skip
needs_chromium = pytest.mark.skipif(find_chromium() is None and not browser_required(),
                                    reason="headless chromium not installed (.ci/setup installs it)")

BROKEN_REPORT = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>broken</title></head>
<body>
<h1 id="top-section">A report with faults</h1>
<nav><a href="#top-section">fine</a> <a href="#no-such-section">broken anchor</a>
<a href="data.csv">fine file</a> <a href="tables/missing.csv">missing file</a></nav>
<figure><img src="figures/good.png" alt="good"></figure>
<figure><img src="figures/missing.png" alt="missing"></figure>
<script>thisFunctionDoesNotExist();</script>
<script>console.error("logged failure");</script>
</body></html>
"""

IMG_PROBE = """<script>
window.addEventListener('load', function () {
  for (const img of document.images) {
    img.setAttribute('data-natural', img.complete ? String(img.naturalWidth) + 'x' + String(img.naturalHeight) : 'pending');
  }
  document.body.setAttribute('data-probe', 'done');
});
</script>"""


class _Imgs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.imgs = []

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.imgs.append(dict(attrs))


def test_static_checks(synthetic_report):
    assert static_problems(synthetic_report) == []


def test_every_image_is_a_png_inside_the_report(synthetic_report):
    refs = references(synthetic_report)
    assert len(refs.imgs) == 14  # 4 scenes x 2, run-time panel, 2 channel profiles, cavity, anti-clumping, scaling
    for src in refs.imgs:
        path = synthetic_report.parent / src
        assert path.is_file() and path.parent.name == "figures", src
        assert png_size(path) is not None, src


def test_every_link_resolves(synthetic_report):
    refs = references(synthetic_report)
    hrefs = [v for tag, key, v in refs.refs if key == "href"]
    assert any(h.endswith(".csv") for h in hrefs)
    for h in hrefs:
        if h.startswith("#"):
            anchor = h[1:]
            assert re.search(rf'id="{re.escape(anchor)}"', synthetic_report.read_text()), h
        else:
            assert (synthetic_report.parent / h).exists(), h


def test_no_network_references(synthetic_report):
    text = synthetic_report.read_text()
    assert "<script" not in text
    assert not re.search(r'(src|href)\s*=\s*"(https?:)?//', text)
    assert "@import" not in text and "url(" not in text


def test_report_sections_follow_the_thesis(synthetic_report):
    text = synthetic_report.read_text()
    for heading in ("The SPH method", "Validation", "Taylor–Green vortex", "Couette flow", "Poiseuille flow",
                    "Lid-driven cavity", "Thesis preset against sphmix preset", "Anti-clumping (Section 2.10)",
                    "Energy ledger (Section 2.9)", "Reversibility and conservation", "Stiff and extreme cases",
                    "Parallel scaling (Section 2.12, Fig. 2.5)", "Provenance"):
        assert heading in text, heading
    order = [text.index(f"{h}</h2>") for h in ("The SPH method", "Validation", "Parallel scaling (Section 2.12, Fig. 2.5)",
                                               "Provenance")]
    assert order == sorted(order)
    assert text.count("<figcaption>") == 14
    assert "Taylor–Green error budget" in text and "ABOVE the tolerance: decaying decaying_box" in text
    assert "monaghan prevents clumping" in text
    assert "FAILS" in text  # the synthetic cavity misses its target, and the report says so
    assert "git commit" in text and "numpy" in text
    assert '<details class="rows"><summary>show all 36 rows</summary>' in text  # long tables start folded


def test_report_folder_is_self_contained(synthetic_report, tmp_path):
    moved = tmp_path / "moved"
    shutil.copytree(synthetic_report.parent, moved)
    assert static_problems(moved / "index.html") == []


def _broken_report(root):
    (root / "figures").mkdir(parents=True)
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.plot([0, 1])
    fig.savefig(root / "figures" / "good.png")
    plt.close(fig)
    (root / "data.csv").write_text("a\n1\n")
    index = root / "index.html"
    index.write_text(BROKEN_REPORT)
    return index


@pytest.mark.browser
@needs_chromium
def test_browser_check_finds_each_fault(tmp_path):
    """The browser check can fail: a missing image, a broken #link, a missing file link and script errors."""
    index = _broken_report(tmp_path)
    v = browser_check(index)
    assert not v["ok"]
    assert v["images"] == ["figures/good.png", "figures/missing.png"]
    assert v["broken_images"] == ["figures/missing.png"]
    assert v["broken_links"] == ["#no-such-section", "tables/missing.csv"]
    assert len(v["console_errors"]) == 2, v["console_errors"]
    assert "thisFunctionDoesNotExist" in v["console_errors"][0] and "index.html:9" in v["console_errors"][0]
    assert "logged failure" in v["console_errors"][1]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data.csv", "figures", "index.html"]  # probe removed


@pytest.mark.browser
@needs_chromium
def test_browser_check_passes_a_sound_page(tmp_path):
    index = _broken_report(tmp_path)
    index.write_text(BROKEN_REPORT.replace('<a href="#no-such-section">broken anchor</a>', "")
                     .replace("tables/missing.csv", "data.csv").replace("figures/missing.png", "figures/good.png")
                     .replace("thisFunctionDoesNotExist();", "").replace('console.error("logged failure");', ""))
    v = browser_check(index)
    assert v["ok"], v
    assert v["broken_images"] == v["console_errors"] == v["failed_resources"] == v["broken_links"] == []


@pytest.mark.browser
@needs_chromium
def test_synthetic_report_passes_browser_check(synthetic_report):
    v = browser_check(synthetic_report)
    assert v["ok"], v
    assert v["images"] == references(synthetic_report).imgs


@pytest.mark.browser
@needs_chromium
def test_chromium_renders_and_loads_every_image(synthetic_report):
    probe = synthetic_report.with_name("_probe.html")
    probe.write_text(synthetic_report.read_text().replace("</body>", IMG_PROBE + "</body>"))
    try:
        res = chromium(probe, "--dump-dom", "--virtual-time-budget=10000", "--allow-file-access-from-files")
    finally:
        probe.unlink()
    assert res.returncode == 0, res.stderr[-2000:]
    dom = res.stdout
    assert 'data-probe="done"' in dom, "load event never fired"
    parser = _Imgs()
    parser.feed(dom)
    expected = references(synthetic_report).imgs
    assert [i["src"] for i in parser.imgs] == expected
    for img in parser.imgs:
        w, _, h = img.get("data-natural", "0x0").partition("x")
        assert img.get("data-natural") != "pending" and int(w) > 100 and int(h) > 100, img


@pytest.mark.browser
@needs_chromium
def test_chromium_screenshot_is_not_blank(synthetic_report, tmp_path):
    # (images loading, links and console errors: test_synthetic_report_passes_browser_check)
    shot = tmp_path / "shot.png"
    res = chromium(synthetic_report, f"--screenshot={shot}", "--window-size=1280,1600", "--hide-scrollbars")
    assert res.returncode == 0 and shot.exists(), res.stderr[-2000:]
    img = plt.imread(shot)
    assert img.shape[0] == 1600 and img.shape[1] == 1280
    assert img.std() > 0.02, "screenshot is blank"
