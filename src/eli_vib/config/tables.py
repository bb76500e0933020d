"""Large numeric text files (records, spectrum tables): read fast, errors positioned.

A record may hold millions of samples (1,000 s at 200 Hz is 200,000), far
beyond the :data:`eli_vib.files.MAX_FILE_BYTES` meant for YAML. Such files
are read whole up to :data:`MAX_TABLE_BYTES` and their numbers parsed by
numpy (:func:`numpy.loadtxt`), not line by line in Python. When numpy cannot
parse them, or finds a value the reader refuses, the reader goes through the
lines one by one (the slow path) only to say where the problem is: the fast
path never accepts what the slow path refuses, and gives the same numbers.
"""

from __future__ import annotations

import csv
import io
import warnings
from pathlib import Path

import numpy as np
import numpy.typing as npt

from eli_vib import files
from eli_vib.errors import InputError

FloatArray = npt.NDArray[np.float64]

MAX_SAMPLES = 20_000_000
"""Most samples of a record, and most rows of a spectrum table."""
MAX_TABLE_BYTES = 64 * MAX_SAMPLES
"""Largest record or table file [bytes]: 64 bytes a sample, room for a CSV
row of two 17-digit numbers with their exponents."""
HEAD_LINES = 1000
"""Lines searched for a CSV header row (comments and blank lines before it)."""


def read_table_text(path: str | Path, what: str) -> str:
    """The UTF-8 text of a record or table, of at most :data:`MAX_TABLE_BYTES`.

    The file is registered with :mod:`eli_vib.files` as read (the output
    guard keeps it from being replaced), as :func:`eli_vib.files.read_bytes`
    does for smaller files.

    Raises
    ------
    InputError
        Missing, a directory, unreadable, too large, NUL bytes or not UTF-8.
    """
    name = files.display_name(path)
    over = (
        f"over the {MAX_TABLE_BYTES:,} byte limit of a {what} "
        f"(at most {MAX_SAMPLES:,} samples)"
    )
    raw = files.read_bytes(
        path, limit=MAX_TABLE_BYTES, over=over, kind="a record or table file"
    )
    if b"\x00" in raw:
        at = raw.index(b"\x00")
        line = raw.count(b"\n", 0, at) + 1
        col = at - (raw.rfind(b"\n", 0, at) + 1) + 1
        raise InputError([f"{name}:{line}:{col}: binary file (NUL byte), not a {what}"])
    return files.decode(raw, name, f"{what} text")


def is_blank(text: str) -> bool:
    """Only white space (without copying a large text as ``strip`` would)."""
    return not text or text.isspace()


def head_lines(text: str, n: int) -> tuple[list[str], int]:
    """The first ``n`` lines of ``text`` and the offset just after them.

    Lines end at a newline; a line that :meth:`str.splitlines` would cut
    further (a lone carriage return, a form feed) makes this return fewer lines and
    offset -1, and the caller reads every line the slow way.
    """
    lines: list[str] = []
    pos = 0
    while len(lines) < n and pos < len(text):
        end = text.find("\n", pos)
        end = len(text) if end < 0 else end + 1
        line = text[pos:end]
        if len(line.splitlines()) > 1:
            return lines, -1
        lines.append(line.rstrip("\r\n"))
        pos = end
    return lines, pos


def first_row(text: str, name: str) -> tuple[int, list[str], int] | None:
    """The first CSV row: its 1-based line, its cells and the offset after it.

    Blank lines and ``#`` lines before it are skipped, as :func:`csv_rows`
    does. None when the fast reading cannot tell: no row in the first
    :data:`HEAD_LINES` lines, or a line that :meth:`str.splitlines` would cut
    further (a lone carriage return): the caller then reads every line the slow way.
    """
    lines, _ = head_lines(text, HEAD_LINES)
    pos = 0
    for i, line in enumerate(lines):
        pos = text.find("\n", pos)
        pos = len(text) if pos < 0 else pos + 1
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        rows = csv_rows([""] * i + [line], name)
        return rows[0][0], rows[0][1], pos
    return None


def numeric_table(text: str, start: int, ncols: int) -> FloatArray | None:
    """The numbers of ``text[start:]``, ``ncols`` a line, parsed by numpy.

    Blank lines are skipped. None when numpy cannot parse them all as such a
    table (a comment line, a quoted cell, a ragged row, a word): the caller's
    line-by-line reading then says where and why. Values are not checked
    (``nan`` and ``inf`` parse): the caller checks them.
    """
    # bytes, not io.StringIO, which would hold 4 bytes a character
    body = io.BytesIO(text.encode("utf-8"))
    body.seek(len(text[:start].encode("utf-8")))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data"
            table = np.loadtxt(
                body, delimiter="," if ncols > 1 else None, comments=None, ndmin=2
            )
    except ValueError:
        return None
    if table.size == 0:
        return np.empty((0, ncols))
    if table.shape[1] != ncols:
        return None
    return np.asarray(table, dtype=np.float64)


def column_of_cells(row: list[str]) -> list[int]:
    """1-based column of each cell of a CSV row (cells joined by commas)."""
    out, pos = [], 1
    for cell in row:
        out.append(pos + len(cell) - len(cell.lstrip()))
        pos += len(cell) + 1
    return out


def header_row(text: str, name: str, missing: str) -> tuple[int, list[str], int]:
    """The header row: its 1-based line, its cells, and the offset after it.

    By :func:`first_row`, else (it cannot tell) by reading every line; the
    offset is -1 then, and the rows are for the slow reading. ``missing`` is
    the message of a text without any row (after ``name:1:1: ``).
    """
    head = first_row(text, name)
    if head is not None:
        return head
    rows = csv_rows(text.splitlines(), name)
    if not rows:
        raise InputError([f"{name}:1:1: {missing}"])
    return rows[0][0], rows[0][1], -1


def csv_rows(lines: list[str], name: str) -> list[tuple[int, list[str]]]:
    """The (1-based line, cells) of each CSV row; blank and ``#`` lines skipped.

    One physical line is one row (a stray quote cannot make a row span
    lines), so that every message has its line.
    """
    rows: list[tuple[int, list[str]]] = []
    for i, text_line in enumerate(lines):
        if not text_line.strip() or text_line.lstrip().startswith("#"):
            continue
        try:
            row = next(csv.reader([text_line]), [])
        except csv.Error as exc:
            raise InputError([f"{name}:{i + 1}:1: not a CSV row ({exc})"]) from None
        rows.append((i + 1, row))
    return rows
