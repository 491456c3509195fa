"""Checks that a written report opens offline: every image and link resolves inside the report folder, every image
is a valid PNG, and nothing is fetched from the network; and, with ``--browser``, that the page really works in
headless Chromium (``browser_check``): every <img> loaded, no console error or uncaught exception, every internal
link resolves.

    python -m reports.check results/report/index.html              # offline checks; exit 1 if any problem
    python -m reports.check --browser results/report/index.html    # also the headless Chromium check
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from html.parser import HTMLParser
from uuid import uuid4
from pathlib import Path
from urllib.parse import unquote, urlparse

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


class _Refs(HTMLParser):
    """Collects (tag, attribute, value) of every src / href, plus tags that would load code."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.refs, self.scripts, self.imgs = [], 0, []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "script":
            self.scripts += 1
        for key in ("src", "href"):
            if attrs.get(key) is not None:
                self.refs.append((tag, key, attrs[key]))
        if tag == "img":
            self.imgs.append(attrs.get("src", ""))
        if tag == "link" and attrs.get("href"):
            self.refs.append((tag, "href", attrs["href"]))


def references(index):
    parser = _Refs()
    parser.feed(Path(index).read_text(encoding="utf-8"))
    return parser


def png_size(path):
    """(width, height) of a PNG file, or None if it is not one."""
    data = Path(path).read_bytes()[:33]
    if len(data) < 24 or not data.startswith(PNG_MAGIC) or data[12:16] != b"IHDR":
        return None
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def static_problems(index):
    """List of problems (empty = fine): broken relative links, non-PNG images, external or absolute refs."""
    index = Path(index)
    root = index.parent.resolve()
    refs = references(index)
    problems = []
    if refs.scripts:
        problems.append(f"{refs.scripts} <script> tag(s): the report should need no code")
    for tag, key, value in refs.refs:
        url = urlparse(value)
        if url.scheme in ("http", "https", "ftp") or value.startswith("//"):
            problems.append(f"<{tag} {key}={value!r}> points to the network")
            continue
        if url.scheme in ("data", "mailto"):
            continue
        if url.scheme or value.startswith("/"):
            problems.append(f"<{tag} {key}={value!r}> is not a relative path")
            continue
        if not url.path:  # "#anchor" on this page
            continue
        target = (index.parent / unquote(url.path)).resolve()
        if root not in target.parents and target != root:
            problems.append(f"<{tag} {key}={value!r}> leaves the report folder")
        elif not target.exists():
            problems.append(f"<{tag} {key}={value!r}> does not exist")
    for src in refs.imgs:
        target = index.parent / unquote(urlparse(src).path)
        if target.exists():
            size = png_size(target)
            if size is None or min(size) < 10:
                problems.append(f"<img src={src!r}> is not a valid PNG")
    return problems


def browser_required():
    """True when SPHMIX_REQUIRE_BROWSER is set (CI): a missing Chromium must fail the browser tests, not skip them."""
    return bool(os.environ.get("SPHMIX_REQUIRE_BROWSER"))


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def chromium(index, *args, timeout=120):
    """Run headless Chromium on ``index`` with extra args (e.g. --dump-dom); returns CompletedProcess."""
    exe = find_chromium()
    if exe is None:
        raise FileNotFoundError("chromium not found on PATH")
    with tempfile.TemporaryDirectory(prefix="sphmix-chromium-") as profile:
        cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
               "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-dev-shm-usage",
               f"--user-data-dir={profile}", *args, Path(index).resolve().as_uri()]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                              env=dict(os.environ, HOME=profile))


# Injected as the first element of <head>, so it runs before any script of the report: it records console.error
# calls, uncaught exceptions, unhandled promise rejections and failed resource loads; after `load` (and a moment
# for late images) it writes a JSON verdict into the DOM as the <html> attribute data-sphmix-verdict.
_PROBE = r"""<script>(function () {
  var errors = [], failed = [];
  function text(a) { try { return a instanceof Error ? String(a.stack || a) : typeof a === 'string' ? a : JSON.stringify(a); }
                     catch (e) { return String(a); } }
  var origError = console.error;
  console.error = function () {
    errors.push('console.error: ' + Array.prototype.map.call(arguments, text).join(' '));
    return origError.apply(console, arguments);
  };
  window.addEventListener('error', function (ev) {
    var t = ev.target;
    if (t && t !== window && t.tagName) {  // a resource (img, link, script) failed to load
      failed.push('<' + t.tagName.toLowerCase() + '> ' + (t.getAttribute('src') || t.getAttribute('href') || ''));
    } else {
      errors.push('uncaught: ' + (ev.message || text(ev.error)) + (ev.filename ? ' at ' + ev.filename.split('/').pop() + ':' + ev.lineno : ''));
    }
  }, true);
  window.addEventListener('unhandledrejection', function (ev) { errors.push('unhandled rejection: ' + text(ev.reason)); });
  function verdict() {
    var images = [], brokenImages = [], links = [], brokenAnchors = [];
    Array.prototype.forEach.call(document.images, function (img) {
      var src = img.getAttribute('src') || '';
      images.push(src);
      if (!img.complete || !(img.naturalWidth > 0)) brokenImages.push(src);
    });
    Array.prototype.forEach.call(document.querySelectorAll('a[href], area[href]'), function (a) {
      var href = a.getAttribute('href');
      if (href.charAt(0) === '#') {
        var id = decodeURIComponent(href.slice(1));
        if (id && id !== 'top' && !document.getElementById(id) && !document.getElementsByName(id).length) brokenAnchors.push(href);
      } else {
        links.push(href);
      }
    });
    document.documentElement.setAttribute('data-sphmix-verdict', JSON.stringify({
      images: images, broken_images: brokenImages, console_errors: errors, failed_resources: failed,
      broken_anchors: brokenAnchors, links: links}));
  }
  window.addEventListener('load', function () {
    Array.prototype.forEach.call(document.images, function (img) { if (img.loading === 'lazy') img.loading = 'eager'; });
    setTimeout(verdict, 500);
  });
})();</script>"""


def _geometry_probe(selectors):
    """A script that, after `load` and document.fonts.ready, writes the <html> attribute data-sphmix-geometry: JSON
    {selector: [box, ...]} with, for every element matching each selector (document order), its tag (localName),
    namespace, computed display, text (first 80 characters), getBoundingClientRect() x, y, width, height, and the
    same box for each of its element children (``children``), e.g. the numerator and denominator of an mfrac."""
    return ("<script>(function () {\n  var selectors = " + json.dumps(list(selectors)).replace("</", "<\\/") + ";\n"
            + r"""  function box(el) {
    var r = el.getBoundingClientRect();
    return {tag: el.localName, ns: el.namespaceURI, x: r.x, y: r.y, width: r.width, height: r.height};
  }
  function record() {
    var out = {};
    selectors.forEach(function (sel) {
      out[sel] = Array.prototype.map.call(document.querySelectorAll(sel), function (el) {
        var b = box(el);
        b.display = getComputedStyle(el).display;
        b.text = (el.textContent || '').slice(0, 80);
        b.children = Array.prototype.map.call(el.children, box);
        return b;
      });
    });
    document.documentElement.setAttribute('data-sphmix-geometry', JSON.stringify(out));
  }
  window.addEventListener('load', function () {
    var ready = document.fonts && document.fonts.ready ? document.fonts.ready : Promise.resolve();
    ready.then(function () { setTimeout(record, 300); });
  });
})();</script>""")


def _inject(html, snippet):
    """``html`` with ``snippet`` as the first thing inside <head> (or <html>, or after the doctype)."""
    for pattern in (r"<head\b[^>]*>", r"<html\b[^>]*>", r"<!doctype[^>]*>"):
        m = re.search(pattern, html, flags=re.IGNORECASE)
        if m:
            return html[:m.end()] + snippet + html[m.end():]
    return snippet + html


def _broken_file_links(index, links):
    """Relative links (not network, not data:/mailto:) whose target file does not exist."""
    broken = []
    for href in links:
        url = urlparse(href)
        if url.scheme in ("data", "mailto", "javascript") or url.scheme in ("http", "https", "ftp") \
                or href.startswith("//"):
            continue  # the offline check (static_problems) rejects network links
        if url.scheme or href.startswith("/"):
            broken.append(href)
            continue
        if url.path and not (Path(index).parent / unquote(url.path)).exists():
            broken.append(href)
    return broken


def browser_check(index, timeout=120, geometry=None):
    """Open ``index`` in headless Chromium and report what does not work there.

    Returns a dict: ``images`` (every <img> src), ``broken_images`` (not loaded: naturalWidth 0), ``console_errors``
    (console.error calls, uncaught exceptions, unhandled rejections), ``failed_resources`` (any element whose
    resource failed to load), ``broken_links`` ("#id" with no such id, relative files that do not exist) and
    ``ok`` (all of those empty). A copy of the page with a probe script is written beside it (so relative paths
    resolve the same) and removed afterwards. Raises FileNotFoundError without Chromium, RuntimeError if
    Chromium fails or the page never finishes loading.

    ``geometry``: optional CSS selectors (e.g. ``["#method math", "#method mfrac"]``); the result then also has
    ``geometry``, for each selector the laid-out boxes of its elements in document order (``_geometry_probe``),
    measured in the 1280 px wide window once the page and its fonts have loaded. It does not affect ``ok``.
    """
    index = Path(index)
    snippet = _PROBE + (_geometry_probe(geometry) if geometry else "")
    probe = index.with_name(f".sphmix-probe-{uuid4().hex[:8]}.html")
    probe.write_text(_inject(index.read_text(encoding="utf-8"), snippet), encoding="utf-8")
    try:
        res = chromium(probe, "--dump-dom", "--virtual-time-budget=10000", "--run-all-compositor-stages-before-draw",
                       "--allow-file-access-from-files", "--window-size=1280,1600", timeout=timeout)
    finally:
        probe.unlink(missing_ok=True)
    m = re.search(r'data-sphmix-verdict="([^"]*)"', res.stdout)
    if m is None:
        raise RuntimeError(f"chromium gave no verdict for {index} (exit {res.returncode}): the load event never "
                           f"fired or the page did not render\n{res.stderr[-2000:]}")
    from html import unescape
    verdict = json.loads(unescape(m.group(1)))
    shift = snippet.count("\n")  # the probe's extra lines come before the report's own scripts
    verdict["console_errors"] = [
        re.sub(rf"{re.escape(probe.name)}:(\d+)", lambda g: f"{index.name}:{int(g.group(1)) - shift}", e)
        for e in verdict["console_errors"]]
    broken_links = verdict.pop("broken_anchors") + _broken_file_links(index, verdict.pop("links"))
    verdict["broken_links"] = broken_links
    verdict["ok"] = not (verdict["broken_images"] or verdict["console_errors"] or verdict["failed_resources"]
                         or broken_links)
    if geometry:
        g = re.search(r'data-sphmix-geometry="([^"]*)"', res.stdout)
        if g is None:
            raise RuntimeError(f"chromium recorded no element geometry for {index}\n{res.stderr[-2000:]}")
        verdict["geometry"] = json.loads(unescape(g.group(1)))
    return verdict


def browser_problems(index, timeout=120):
    """``browser_check`` as a list of readable problems (empty = fine)."""
    v = browser_check(index, timeout=timeout)
    return ([f"<img src={s!r}> did not load in Chromium" for s in v["broken_images"]]
            + [f"console: {e}" for e in v["console_errors"]]
            + [f"failed to load: {r}" for r in v["failed_resources"]]
            + [f"link {h!r} does not resolve" for h in v["broken_links"]])


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    browser = "--browser" in argv
    argv = [a for a in argv if a != "--browser"]
    index = argv[0] if argv else "results/report/index.html"
    problems = static_problems(index)
    if browser:
        problems += browser_problems(index)
    for p in problems:
        print(p)
    print(f"{index}: {'OK' if not problems else f'{len(problems)} problem(s)'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
