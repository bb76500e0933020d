"""Shared rendering of the writers: strict JSON, rich tables to text, numbers."""

from __future__ import annotations

import io
import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from typing import TYPE_CHECKING, Any

import numpy as np
import orjson

if TYPE_CHECKING:
    from rich.console import Console


def finite_or_none(value: float) -> float | str | None:
    """JSON-safe number: +-inf become the strings "inf"/"-inf", NaN null."""
    if math.isnan(value):
        return None
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return float(value)


def echo(value: float | None) -> float | None:
    """A converted input number as the user would write it: 15 digits.

    Unit conversions leave round-off in the last bits (6.25 µm/s is
    ``6.25 * 1e-6 = 6.2499999999999995e-06`` m/s); rounded to 15
    significant digits, which a double carries through a round trip, the
    number written comes back (``6.25e-06``).
    None and infinities are returned unchanged.
    """
    if value is None or not math.isfinite(value):
        return value
    return float(f"{value:.15g}")


class LazyList:
    """A JSON list made chunk by chunk when written (a million study cases).

    ``chunks()`` gives the items in order, a list at a time; :func:`jsonable`
    makes it a plain list, :func:`json_chunks` writes it chunk by chunk.
    """

    def __init__(self, n: int, chunks: Callable[[], Iterable[list[Any]]]) -> None:
        self.n = n
        self.chunks = chunks

    def __len__(self) -> int:
        """The number of items."""
        return self.n

    def __iter__(self) -> Iterator[Any]:
        """The items, in order."""
        for chunk in self.chunks():
            yield from chunk


def jsonable(obj: Any) -> Any:
    """Convert numpy arrays and non-finite floats for strict JSON.

    Finite float arrays stay numpy arrays (the serialiser writes them at C
    speed); an array holding an infinity becomes a list with the strings
    ``"inf"``/``"-inf"``; NaN is ``null``.
    """
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, LazyList)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        if obj.dtype.kind == "f" and not np.isinf(obj).any():
            return np.ascontiguousarray(obj, dtype=np.float64)
        if obj.dtype.kind in "iub":
            return np.ascontiguousarray(obj)
        return jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return finite_or_none(float(obj))
    return obj


def to_json(payload: dict[str, Any]) -> str:
    """Serialise a payload as strict JSON (no NaN or Infinity literals).

    orjson writes numpy arrays directly: a 200,000-point sweep (14 million
    numbers) takes about half a second instead of half a minute.
    """
    options = orjson.OPT_INDENT_2 | orjson.OPT_SERIALIZE_NUMPY
    return orjson.dumps(jsonable(payload), option=options).decode("utf-8") + "\n"


JSON_CHUNK = 65_536
"""Array rows, or list items, that :func:`json_chunks` serialises at a time."""


def json_chunks(payload: dict[str, Any], rows: int = JSON_CHUNK) -> Iterator[str]:
    """The text of :func:`to_json`, in pieces, never all in memory at once.

    ``"".join(json_chunks(p)) == to_json(p)``, byte for byte: large arrays
    and lists (and :class:`LazyList`) go ``rows`` items at a time through the
    same serialiser, re-indented to their depth.
    """
    yield from _chunks(payload, 0, rows)
    yield "\n"


_OPTIONS = orjson.OPT_INDENT_2 | orjson.OPT_SERIALIZE_NUMPY


def _dump(obj: Any, depth: int) -> str:
    """``obj`` (already JSON-safe) as orjson indents it at ``depth``."""
    text = orjson.dumps(obj, option=_OPTIONS).decode("utf-8")
    return text.replace("\n", "\n" + "  " * depth) if depth else text


def _items(chunks: Iterable[Any], depth: int) -> Iterator[str]:
    """The items of a list, a chunk (a JSON-safe list) at a time."""
    pad = "  " * depth
    first = True
    for chunk in chunks:
        if len(chunk) == 0:
            continue
        body = _dump(chunk, depth)  # "[\n<pad>  a,\n<pad>  b\n<pad>]"
        yield ("[\n" if first else ",\n") + body[2 : -2 - len(pad)]
        first = False
    yield "[]" if first else "\n" + pad + "]"


def _chunks(obj: Any, depth: int, rows: int) -> Iterator[str]:
    pad = "  " * depth
    if isinstance(obj, dict):
        if not obj:
            yield "{}"
            return
        yield "{"
        for k, (key, value) in enumerate(obj.items()):
            yield ("\n" if k == 0 else ",\n") + f"{pad}  {_dump(str(key), 0)}: "
            yield from _chunks(value, depth + 1, rows)
        yield "\n" + pad + "}"
    elif isinstance(obj, LazyList):
        yield from _items(([jsonable(v) for v in c] for c in obj.chunks()), depth)
    elif isinstance(obj, (np.ndarray, list, tuple)) and len(obj) > rows:
        safe = jsonable(obj) if isinstance(obj, np.ndarray) else obj
        yield from _items(
            (jsonable(safe[i : i + rows]) for i in range(0, len(safe), rows)), depth
        )
    else:
        yield _dump(jsonable(obj), depth)


def render(draw: Callable[[Console], None], *, color: bool | None = None) -> str:
    """Render rich output to text; colour only for a terminal."""
    # deferred: rich costs tens of ms at start-up and JSON/CSV output needs none
    from rich.console import Console

    tty = sys.stdout.isatty() if color is None else color
    buf = io.StringIO()
    width = None if tty else 120
    console = Console(
        file=buf,
        force_terminal=tty,
        color_system="auto" if tty else None,
        width=width or terminal_width(),
        highlight=False,
        markup=False,
        # text is printed as written: no ":name:" emoji codes (whose table rich
        # would otherwise import, and search every cell for)
        emoji=False,
    )
    draw(console)
    text = buf.getvalue()
    if not tty:  # a pipe or a file: no padding to the console width
        text = "\n".join(line.rstrip() for line in text.split("\n"))
    return text


def heading(console: Console, title: str, source: str) -> None:
    """Bold title, then the source in brackets."""
    from rich.text import Text  # deferred with rich (see render)

    console.print(Text.assemble((title, "bold"), f"  ({source})"))


def terminal_width() -> int:
    """Width of the terminal, at least 100 columns."""
    # As shutil.get_terminal_size, without importing shutil: $COLUMNS first.
    env = os.environ.get("COLUMNS", "")
    if env.isdigit() and int(env) > 0:
        return max(int(env), 100)
    try:
        columns = os.get_terminal_size(sys.stdout.fileno()).columns
    except (OSError, ValueError, AttributeError):
        columns = 120
    return max(columns, 100)


SUMMARY_ROWS = 10
"""Rows shown at each end of a long table (``--all`` shows every row)."""


def shown_rows(
    n: int, all_rows: bool, keep: int = SUMMARY_ROWS
) -> tuple[list[int], int]:
    """Indices of the rows a table shows, and how many it leaves out.

    A table of more than ``2 * keep`` rows shows its first and last ``keep``
    unless ``all_rows``.
    """
    if all_rows or n <= 2 * keep:
        return list(range(n)), 0
    return [*range(keep), *range(n - keep, n)], n - 2 * keep


def fmt(value: float | None, digits: int = 4) -> str:
    """Compact number for tables (``digits`` significant figures)."""
    if value is None:
        return "—"
    if not math.isfinite(value):
        return "inf" if value > 0 else ("-inf" if value < 0 else "nan")
    return f"{value:.{digits}g}"


class LateProgress:
    """A progress bar on stderr for runs that turn out long.

    Call it with (done, total) as the work goes; the bar appears only once
    ``after_s`` seconds have passed and only on a terminal (never in a log or
    a pipe), and :meth:`close` removes it. rich's progress module is imported
    only when the bar appears.
    """

    def __init__(
        self, label: str, after_s: float = 1.0, console: Console | None = None
    ) -> None:
        self._clock = time.monotonic
        self._start = self._clock()
        self.label = label
        self.after_s = after_s
        self.console = console
        self.bar: Any = None
        self._task: Any = None

    def __call__(self, done: int, total: int) -> None:
        """Report ``done`` of ``total`` (the bar starts late, or never)."""
        if self.bar is None:
            if self._clock() - self._start < self.after_s or done >= total:
                return
            from rich.console import Console
            from rich.progress import Progress

            console = self.console or Console(stderr=True)
            if not console.is_terminal:
                self.after_s = math.inf  # never: check the clock only
                return
            self.bar = Progress(console=console, transient=True)
            self.bar.start()
            self._task = self.bar.add_task(self.label, total=total)
        self.bar.update(self._task, completed=done)

    def close(self) -> None:
        """Remove the bar (if it appeared)."""
        if self.bar is not None:
            self.bar.stop()
            self.bar = None
