"""Text and tables laid out as rich lays them out, without importing rich.

Off a terminal (a pipe or a file) a report has no colour and a fixed width
(:data:`PIPE_WIDTH`): its lines are rich's word-wrapped text and its tables
rich's ``box.SIMPLE_HEAD`` tables with a left-justified title. Those are laid
out here character for character as rich does (``tests/test_spectrum_table.py``
and ``tests/test_modal_table.py`` compare the two), saving rich's import and
drawing (about 50 ms of a command). Anything else rich would do (a character
that is not one plain cell wide, a word longer than a line, a table wider than
the line, a cell rich would strip) makes :func:`plain` return None, and the
caller lets rich draw.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from eli_vib.report.common import heading

if TYPE_CHECKING:
    from rich.console import Console

PIPE_WIDTH = 120
"""Width of the text off a terminal (as :func:`eli_vib.report.common.render`)."""


@dataclass(frozen=True)
class Table:
    """A table as rich draws it with ``box.SIMPLE_HEAD`` and a left title."""

    title: str
    columns: list[tuple[str, str, bool]]
    """Header, justification (``left``/``right``) and ``no_wrap`` of each column."""
    rows: list[list[str]]
    styles: list[str | None] = field(default_factory=list)
    """rich style of each row (a terminal only; none off it), or empty."""


@dataclass(frozen=True)
class Unwrapped:
    """A line printed as written, never wrapped (rich's ``soft_wrap=True``)."""

    text: str


Part = str | Table | Unwrapped
"""A line of text (word-wrapped at the width), a table, or an unwrapped line."""

_PLAIN = re.compile(r"[ -~²µ·ω—]*")
"""Text whose every character is one cell wide (``rich.cells.cell_len``), with
nothing rich would change (no tab or control character; ``render`` reads no
emoji codes)."""
_WORD = re.compile(r"\s*\S+\s*")
"""A word and the white space after it (as ``rich._wrap.words``)."""


def plain(title: str, source: str, parts: Sequence[Part], width: int) -> str | None:
    """The report as rich renders it without colour at ``width``, or None.

    The heading ``title  (source)`` (see :func:`eli_vib.report.common.heading`),
    then each part. None where rich would do more than lay text out: a
    character that is not printable ASCII (or one of ``² µ · ω —``), a word
    longer than a line, a table wider than ``width``.
    """
    lines = wrapped(f"{title}  ({source})", width)
    if lines is None:
        return None
    for part in parts:
        if isinstance(part, Unwrapped):
            if not _PLAIN.fullmatch(part.text):
                return None
            more: list[str] | None = [part.text.rstrip()]
        elif isinstance(part, str):
            more = wrapped(part, width)
        else:
            more = table_lines(part, width)
        if more is None:
            return None
        lines += more
    return "\n".join(lines) + "\n"


def wrapped(text: str, width: int) -> list[str] | None:
    """``text`` word-wrapped at ``width`` as rich wraps it (right ends stripped)."""
    if not _PLAIN.fullmatch(text):
        return None
    lines: list[str] = []
    line, offset = "", 0
    for word in _WORD.findall(text):
        length = len(word.rstrip())
        if width - offset >= length:
            line, offset = line + word, offset + len(word)
        elif length > width:
            return None  # rich folds the word across lines
        else:
            lines.append(line.rstrip())
            line, offset = word, len(word)
    lines.append(line.rstrip())
    return lines


def table_lines(table: Table, width: int) -> list[str] | None:
    """The lines of ``table`` as rich draws it at most ``width`` wide, or None."""
    texts = [header for header, _, _ in table.columns]
    for t in (*texts, *(cell for row in table.rows for cell in row)):
        # white space at either end: rich strips it in a right-justified cell
        if not _PLAIN.fullmatch(t) or t != t.strip():
            return None
    sizes = [
        max([len(header)] + [len(row[i]) for row in table.rows])
        for i, header in enumerate(texts)
    ]
    # padding of one cell each side, a separator between columns, an edge each side
    total = sum(sizes) + 3 * len(sizes) + 1
    if total > width:
        return None  # rich shrinks or wraps columns
    title = wrapped(table.title, total)
    if title is None:
        return None

    def line(cells: list[str]) -> str:
        out = []
        for cell, size, (_, justify, _) in zip(
            cells, sizes, table.columns, strict=True
        ):
            out.append(cell.rjust(size) if justify == "right" else cell.ljust(size))
        return ("  " + "   ".join(out)).rstrip()

    return [
        *title,
        "",  # the top edge: blank in SIMPLE_HEAD
        line(texts),
        " " + "─" * (total - 2),
        *(line(row) for row in table.rows),
        "",  # the bottom edge
    ]


def draw(console: Console, title: str, source: str, parts: Sequence[Part]) -> None:
    """Draw the heading and ``parts`` with rich.

    On a terminal, or for text :func:`plain` declines.
    """
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table as RichTable

    heading(console, title, source)
    for part in parts:
        if isinstance(part, Unwrapped):
            console.print(part.text, soft_wrap=True)
            continue
        if isinstance(part, str):
            console.print(part)
            continue
        table = RichTable(box=box.SIMPLE_HEAD, title=part.title, title_justify="left")
        for header, justify, no_wrap in part.columns:
            table.add_column(header, justify=justify, no_wrap=no_wrap)  # type: ignore[arg-type]
        for i, row in enumerate(part.rows):
            table.add_row(*row, style=part.styles[i] if part.styles else None)
        console.print(table)
