"""A small, dependency-free HTML report writer: sections, figures with captions, tables, inlined stylesheet.

The page it writes loads nothing from the network: no scripts, no web fonts, no CDN; the stylesheet is
inlined and every image or table it references is a relative path inside the report folder.
"""
from __future__ import annotations

import html
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path


def _slug(text):
    return re.sub(r"[^a-z0-9]+", "-", str(text).lower()).strip("-") or "section"


@dataclass
class Figure:
    src: str          # path relative to index.html
    caption: str      # plain text (escaped when rendered)
    alt: str = ""
    id: str = ""


@dataclass
class Table:
    fragment: str     # an HTML <table> fragment (reports.tables.html_table)
    caption: str      # plain text
    csv: str = ""     # relative link to the CSV
    id: str = ""
    collapse_over: int = 25  # tables with more rows than this start folded (<details>)


@dataclass
class Text:
    html: str         # trusted HTML written by reports (never user data)


@dataclass
class Section:
    title: str
    blocks: list = field(default_factory=list)
    subsections: list = field(default_factory=list)
    id: str = ""

    def __post_init__(self):
        self.id = self.id or _slug(self.title)


def stylesheet():
    return resources.files("reports").joinpath("static/report.css").read_text()


class _Counter:
    def __init__(self):
        self.figure = 0
        self.table = 0


def _render_block(block, counter):
    if isinstance(block, Text):
        return block.html
    if isinstance(block, Figure):
        counter.figure += 1
        fid = block.id or f"figure-{counter.figure}"
        alt = html.escape(block.alt or block.caption[:120], quote=True)
        return (f'<figure id="{html.escape(fid)}">\n'
                f'<a href="{html.escape(block.src, quote=True)}"><img src="{html.escape(block.src, quote=True)}" '
                f'alt="{alt}" loading="eager"></a>\n'
                f"<figcaption><strong>Figure {counter.figure}.</strong> {html.escape(block.caption)}</figcaption>\n"
                f"</figure>")
    if isinstance(block, Table):
        counter.table += 1
        tid = block.id or f"table-{counter.table}"
        link = (f' <a class="csv" href="{html.escape(block.csv, quote=True)}">CSV</a>' if block.csv else "")
        body = f'<div class="scroll">{block.fragment}</div>'
        n_rows = block.fragment.count("<tr") - 1
        if n_rows > block.collapse_over:
            body = f'<details class="rows"><summary>show all {n_rows} rows</summary>{body}</details>'
        return (f'<div class="table" id="{html.escape(tid)}">\n'
                f"<p class=\"table-caption\"><strong>Table {counter.table}.</strong> {html.escape(block.caption)}"
                f"{link}</p>\n{body}\n</div>")
    raise TypeError(f"unknown report block {type(block).__name__}")


def _render_section(section, counter, number, level=2):
    out = [f'<section id="{html.escape(section.id)}">',
           f"<h{level}>{html.escape(number)} {html.escape(section.title)}</h{level}>"]
    out += [_render_block(b, counter) for b in section.blocks]
    for i, sub in enumerate(section.subsections, 1):
        out.append(_render_section(sub, counter, f"{number}{i}.", level=min(level + 1, 6)))
    out.append("</section>")
    return "\n".join(out)


def _toc(sections):
    items = []
    for i, s in enumerate(sections, 1):
        sub = "".join(f'<li><a href="#{html.escape(t.id)}">{i}.{j}. {html.escape(t.title)}</a></li>'
                      for j, t in enumerate(s.subsections, 1))
        items.append(f'<li><a href="#{html.escape(s.id)}">{i}. {html.escape(s.title)}</a>'
                     + (f"<ul>{sub}</ul>" if sub else "") + "</li>")
    return '<nav class="toc"><h2>Contents</h2><ul>' + "".join(items) + "</ul></nav>"


def render(title, sections, subtitle=""):
    """The whole page as a string."""
    counter = _Counter()
    body = "\n".join(_render_section(s, counter, f"{i}.") for i, s in enumerate(sections, 1))
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{html.escape(title)}</title>\n"
        f"<style>\n{stylesheet()}</style>\n</head>\n<body>\n"
        f"<header><h1>{html.escape(title)}</h1>"
        + (f'<p class="subtitle">{html.escape(subtitle)}</p>' if subtitle else "")
        + f"</header>\n{_toc(sections)}\n<main>\n{body}\n</main>\n</body>\n</html>\n"
    )


def write(path, title, sections, subtitle=""):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render(title, sections, subtitle), encoding="utf-8")
    return path
