"""The design-review report as one self-contained HTML file (pure string building).

Nothing here computes: :mod:`eli_vib.api._report` runs the analyses and
hands over JSON trees, texts and inline SVG pictures; these functions escape
every text that came from the user (names, paths, YAML) with
:func:`html.escape` and lay them out. The file needs no network: the CSS is
inline, the pictures are inline ``<svg>`` elements (their ids made unique
per picture), there are no scripts. Print CSS puts each section on its own
page and keeps rows, figures and listings whole, so that a browser's "print
to PDF" is the PDF.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from html import escape

GENERATOR = "eli-vib"
"""The ``<meta name="generator">`` of every report (``eli-vib VERSION``)."""

NO_PICTURE = (
    "This picture needs matplotlib: pip install 'eli-vib[plot]' (or pip "
    "install matplotlib) and make the report again."
)
"""The line that replaces a picture when matplotlib is not installed."""

CSS = """
:root { --fail: #b00020; --pass: #1b5e20; --line: #d0d0d0; --muted: #555; }
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif;
  color: #111; margin: 0 auto; max-width: 1000px; padding: 0 1.2rem 3rem; }
h1 { font-size: 1.6rem; margin: 1.2rem 0 0.2rem; }
h2 { font-size: 1.3rem; border-bottom: 2px solid #333; padding-bottom: 0.15rem;
  margin-top: 2.2rem; }
h3 { font-size: 1.05rem; margin: 1.2rem 0 0.4rem; }
.meta, figcaption, .note { color: var(--muted); font-size: 0.9rem; }
.verdict { display: inline-block; font-weight: 700; padding: 0.15rem 0.6rem;
  border-radius: 4px; color: #fff; background: var(--muted); }
.verdict.pass { background: var(--pass); color: #fff; }
.verdict.fail { background: var(--fail); color: #fff; }
td.fail, span.fail, p.fail { color: var(--fail); font-weight: 600; }
td.pass, span.pass, p.pass { color: var(--pass); }
table { border-collapse: collapse; margin: 0.4rem 0 1rem; font-size: 0.9rem; }
th, td { border-bottom: 1px solid var(--line); padding: 0.2rem 0.55rem;
  text-align: left; vertical-align: top; }
th { background: #f3f3f3; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums;
  white-space: nowrap; }
tr.governing td { background: #fff3cd; font-weight: 600; }
pre { background: #f7f7f7; border: 1px solid var(--line); padding: 0.5rem;
  overflow-x: auto; font-size: 0.8rem; line-height: 1.3; }
pre.listing .ln { color: #999; user-select: none; }
figure { margin: 0.8rem 0 1.2rem; }
figure svg { max-width: 100%; height: auto; display: block; }
nav ol { columns: 2; }
code, .mono { font-family: ui-monospace, "DejaVu Sans Mono", monospace; }
.hash { font-family: ui-monospace, "DejaVu Sans Mono", monospace;
  font-size: 0.75rem; word-break: break-all; }
footer { margin-top: 3rem; border-top: 1px solid var(--line); }
@page { size: A4; margin: 14mm 12mm; }
@media print {
  body { max-width: none; padding: 0; font-size: 11pt; }
  section { break-before: page; }
  h2, h3 { break-after: avoid; }
  tr, figure, pre.keep, .keep { break-inside: avoid; }
  figure svg { max-height: 240mm; }  /* a tall picture (the modes) on one page */
  thead { display: table-header-group; }
  pre { white-space: pre-wrap; overflow: visible; }
  a { color: inherit; text-decoration: none; }
}
"""
"""The whole style sheet (inline: the file stands alone)."""


@dataclass(frozen=True)
class Section:
    """One section of the report: its anchor, its heading and its HTML body."""

    anchor: str
    title: str
    body: str


def esc(text: object) -> str:
    """``text`` as HTML text (quotes escaped too: safe in attributes)."""
    return escape(str(text), quote=True)


def number(value: object, digits: int = 4) -> str:
    """A number as the report shows it (``—`` for none, ``∞`` for infinity)."""
    if value is None:
        return "—"
    if isinstance(value, str):  # the JSON's "inf", "-inf", "nan"
        value = float(value) if value in ("inf", "-inf", "nan") else value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return esc(value)
    if math.isinf(value):
        return "∞" if value > 0 else "-∞"
    if math.isnan(value):
        return "—"
    return esc(f"{value:.{digits}g}")


Cell = str | tuple[str, str]
"""A table cell: its HTML, or (class, HTML)."""


def table(
    head: Sequence[str],
    rows: Iterable[Sequence[Cell]],
    numeric: Sequence[bool] = (),
    row_class: Sequence[str] = (),
    caption: str = "",
) -> str:
    """An HTML table; ``head`` and ``rows`` are HTML already (escaped cells).

    ``numeric`` marks the columns aligned right; ``row_class`` gives each
    row a class (``governing``, ...), ``""`` for none.
    """
    num = list(numeric) + [False] * (len(head) - len(numeric))
    cells = "".join(
        f'<th class="num">{h}</th>' if n else f"<th>{h}</th>"
        for h, n in zip(head, num, strict=True)
    )
    body = []
    for i, row in enumerate(rows):
        cls = row_class[i] if i < len(row_class) else ""
        tds = "".join(_cell(c, n) for c, n in zip(row, num, strict=True))
        body.append(f'<tr class="{cls}">{tds}</tr>' if cls else f"<tr>{tds}</tr>")
    cap = f"<caption>{caption}</caption>" if caption else ""
    return (
        f"<table>{cap}<thead><tr>{cells}</tr></thead>"
        f"<tbody>{''.join(body)}</tbody></table>\n"
    )


def _cell(content: Cell, numeric: bool) -> str:
    """One ``<td>``; a cell given as ``(class, html)`` gets that class."""
    cls = "num" if numeric else ""
    if isinstance(content, tuple):
        extra, content = content
        cls = f"{cls} {extra}".strip()
    return f'<td class="{cls}">{content}</td>' if cls else f"<td>{content}</td>"


def status(passed: bool) -> Cell:
    """A table cell saying PASS or FAIL, coloured."""
    return ("pass", "PASS") if passed else ("fail", "FAIL")


def paragraph(text: str, cls: str = "") -> str:
    """A ``<p>`` of escaped ``text``."""
    attr = f' class="{cls}"' if cls else ""
    return f"<p{attr}>{esc(text)}</p>\n"


def preformatted(text: str) -> str:
    """A ``<pre>`` block of escaped ``text`` (a plain-text table of eli-vib)."""
    return f"<pre>{esc(text.rstrip())}</pre>\n"


def listing(text: str) -> str:
    """A file's text with line numbers (the numbers are not copied with it)."""
    lines = text.splitlines() or [""]
    width = len(str(len(lines)))
    body = "\n".join(
        f'<span class="ln">{i:>{width}}  </span>{esc(line)}'
        for i, line in enumerate(lines, 1)
    )
    return f'<pre class="listing">{body}</pre>\n'


def picture(svg: str | None, caption: str, anchor: str, missing: str = "") -> str:
    """A figure: the inline ``svg`` (ids scoped by ``anchor``) and its caption.

    ``svg`` None: the line ``missing`` (default :data:`NO_PICTURE`) instead.
    """
    if svg is None:
        return f'<p class="note" id="{esc(anchor)}">{esc(missing or NO_PICTURE)}</p>\n'
    return (
        f'<figure id="{esc(anchor)}">{scoped_svg(svg, anchor)}'
        f"<figcaption>{esc(caption)}</figcaption></figure>\n"
    )


_ID = re.compile(r'\bid="([^"]+)"')
_REF = re.compile(r'(href="#|url\(#)([^")]+)')


def scoped_svg(svg: str, prefix: str) -> str:
    """``svg`` with every id and reference to it prefixed (unique in the page).

    matplotlib names the glyphs, clip paths and markers of every picture
    alike, and a chart's artists may share a ``gid``; inline in one document
    every id must be unique: the first keeps its name (prefixed, spaces made
    ``_``), the next get ``-2``, ``-3``. The XML metadata block (RDF, with
    its namespace URLs) is dropped.
    """
    svg = re.sub(r"<metadata>.*?</metadata>\s*", "", svg, flags=re.DOTALL)
    seen: dict[str, int] = {}

    def rename(m: re.Match[str]) -> str:
        name = f"{prefix}-{'_'.join(m.group(1).split())}"
        seen[name] = seen.get(name, 0) + 1
        return f'id="{name}"' if seen[name] == 1 else f'id="{name}-{seen[name]}"'

    svg = _ID.sub(rename, svg)
    return _REF.sub(
        lambda m: f"{m.group(1)}{prefix}-{'_'.join(m.group(2).split())}", svg
    )


def document(
    title: str,
    source: str,
    verdict: tuple[str, str],
    sections: Sequence[Section],
    version: str,
    date: str,
    summary: str = "",
) -> str:
    """The whole HTML file: head (inline CSS), title, contents, sections, footer.

    ``verdict`` is (class, text): ``("pass", "PASS")``, ``("fail", ...)`` or
    ``("none", "no limits checked")``; ``summary`` (HTML) follows it (why).
    """
    toc = "".join(
        f'<li><a href="#{esc(s.anchor)}">{esc(s.title)}</a></li>' for s in sections
    )
    body = "".join(
        f'<section id="{esc(s.anchor)}">\n<h2>{esc(s.title)}</h2>\n{s.body}</section>\n'
        for s in sections
    )
    kind, text = verdict
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f'<meta name="generator" content="{GENERATOR} {esc(version)}">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>Design review: {esc(title)}</title>\n"
        f"<style>{CSS}</style>\n</head>\n<body>\n"
        f'<header id="top">\n<h1>Design review: {esc(title)}</h1>\n'
        f'<p class="meta">{esc(source)} · eli-vib {esc(version)} · {esc(date)}</p>\n'
        f'<p><span class="verdict {esc(kind)}">{esc(text)}</span></p>\n{summary}'
        f'<nav id="contents"><h3>Contents</h3><ol>{toc}</ol></nav>\n</header>\n'
        f"{body}"
        f'<footer><p class="meta">Made by eli-vib {esc(version)} on {esc(date)} '
        f'from {esc(source)}. <a href="#top">Back to the top</a>.</p></footer>\n'
        "</body>\n</html>\n"
    )
