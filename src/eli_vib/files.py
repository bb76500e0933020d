"""Reading input files safely (no YAML, no pydantic: cheap to import)."""

from __future__ import annotations

import sys
from pathlib import Path

from eli_vib.errors import InputError

STDIN = "<stdin>"
"""Name of the standard input in messages (the path ``-``)."""

MAX_FILE_BYTES = 2 * 1024 * 1024
"""Largest input file accepted [bytes]."""


def read_bytes(path: str | Path) -> bytes:
    """Read at most :data:`MAX_FILE_BYTES` of a regular file.

    Raises
    ------
    InputError
        Missing file, directory, permission, too large.
    """
    if str(path) == "-":
        raw = sys.stdin.buffer.read(MAX_FILE_BYTES + 1)
        if len(raw) > MAX_FILE_BYTES:
            raise InputError(
                [f"{STDIN}: input is over the {MAX_FILE_BYTES} byte limit"]
            )
        return raw
    p = Path(path)
    name = str(path)
    try:
        if p.is_dir():
            raise InputError([f"{name}: is a directory, not a YAML file"])
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise InputError(
                [f"{name}: file is {size} bytes, over the {MAX_FILE_BYTES} byte limit"]
            )
        with p.open("rb") as fh:  # bounded: a special file may not report its size
            raw = fh.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise InputError([f"{name}: file not found"]) from None
    except PermissionError:
        raise InputError([f"{name}: permission denied"]) from None
    except OSError as exc:
        raise InputError([f"{name}: cannot read ({exc.strerror})"]) from None
    if len(raw) > MAX_FILE_BYTES:
        raise InputError([f"{name}: file is over the {MAX_FILE_BYTES} byte limit"])
    return raw


def display_name(path: str | Path) -> str:
    """Name of an input in messages: ``<stdin>`` for ``-``."""
    return STDIN if str(path) == "-" else str(path)


def decode(raw: bytes, name: str, what: str = "YAML text") -> str:
    """Decode UTF-8 text, refusing binary data.

    Raises
    ------
    InputError
        NUL bytes or invalid UTF-8, with the line and column.
    """
    if b"\x00" in raw:
        line, col = _line_col(raw, raw.index(b"\x00"))
        raise InputError(
            [f"{name}:{line}:{col}: binary file (NUL byte), not YAML text"]
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line, col = _line_col(raw, exc.start)
        raise InputError(
            [f"{name}:{line}:{col}: not valid UTF-8 (byte 0x{raw[exc.start]:02x})"]
        ) from None
    return text.removeprefix("\ufeff")


def read_text(path: str | Path) -> str:
    """Read an input file as UTF-8 text, refusing what is not a sane text file."""
    return decode(read_bytes(path), display_name(path))


def _line_col(raw: bytes, offset: int) -> tuple[int, int]:
    before = raw[:offset]
    line = before.count(b"\n") + 1
    col = offset - (before.rfind(b"\n") + 1) + 1
    return line, col
