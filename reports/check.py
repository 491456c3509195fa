"""Checks that a written report opens offline: every image and link resolves inside the report folder, every image
is a valid PNG, and nothing is fetched from the network. Optionally renders the page in headless Chromium.

    python -m reports.check results/report/index.html      # prints problems, exit 1 if any
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from html.parser import HTMLParser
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


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    index = argv[0] if argv else "results/report/index.html"
    problems = static_problems(index)
    for p in problems:
        print(p)
    print(f"{index}: {'OK' if not problems else f'{len(problems)} problem(s)'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
