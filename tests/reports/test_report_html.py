"""The HTML report opens offline: renders in headless Chromium, every image loads, no link is broken, nothing
is fetched from the network."""
import re
import shutil
from html.parser import HTMLParser
from pathlib import Path

import matplotlib.pyplot as plt
import pytest

from reports.check import chromium, find_chromium, png_size, references, static_problems

needs_chromium = pytest.mark.skipif(
    find_chromium() is None and not __import__("os").environ.get("SPHMIX_REQUIRE_BROWSER"),
    reason="headless chromium not installed (.ci/setup installs it)")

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
def test_chromium_dump_dom_and_screenshot(synthetic_report, tmp_path):
    res = chromium(synthetic_report, "--dump-dom")
    assert res.returncode == 0, res.stderr[-2000:]
    for src in references(synthetic_report).imgs:
        assert f'src="{src}"' in res.stdout
    shot = tmp_path / "shot.png"
    res = chromium(synthetic_report, f"--screenshot={shot}", "--window-size=1280,1600", "--hide-scrollbars")
    assert res.returncode == 0 and shot.exists(), res.stderr[-2000:]
    img = plt.imread(shot)
    assert img.shape[0] == 1600 and img.shape[1] == 1280
    assert img.std() > 0.02, "screenshot is blank"
