"""Files in and out: bounded reads, UTF-8 decoding, guarded atomic writes.

No YAML and no pydantic here, so that every command can import it cheaply.
"""

from __future__ import annotations

import os
import stat
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from eli_vib.errors import InputError, UsageError

STDIN = "<stdin>"
"""Name of the standard input in messages (the path ``-``)."""

MAX_FILE_BYTES = 2 * 1024 * 1024
"""Largest input file accepted [bytes]."""

_read: dict[tuple[int, int], str] = {}
"""Every file this run read, by (device, inode): outputs must not replace them."""
_written: dict[str, str] = {}
"""Every output this run wrote or will write (resolved path -> option)."""


def new_run() -> None:
    """Forget the files of a previous run (the CLI calls this per command)."""
    _read.clear()
    _written.clear()


def _remember(fd: int, name: str) -> None:
    try:
        st = os.fstat(fd)
    except OSError:
        return
    if stat.S_ISREG(st.st_mode):
        _read[(st.st_dev, st.st_ino)] = name


def read_bytes(path: str | Path) -> bytes:
    """Read at most :data:`MAX_FILE_BYTES` of a regular file.

    Raises
    ------
    InputError
        Missing file, directory, permission, too large.
    """
    if str(path) == "-":
        try:
            _remember(sys.stdin.fileno(), STDIN)
        except (OSError, ValueError):  # no real stdin (a test harness)
            pass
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
            _remember(fh.fileno(), name)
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
        raise InputError([f"{name}:{line}:{col}: binary file (NUL byte), not {what}"])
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


# --- writing outputs ------------------------------------------------------


def guard_output(
    output: str | None, inputs: Sequence[str | None], option: str = "--output"
) -> None:
    """Refuse an output path that is one of the inputs, or a directory.

    Raises
    ------
    UsageError
        ``output`` is the same file as an input, a directory, or in a
        directory that does not exist.
    """
    if output is None:
        return
    out = Path(output)
    if output.endswith(("/", os.sep)) or out.is_dir():
        raise UsageError(f"{option} {output} is a directory")
    for src in inputs:
        if src and out.exists() and Path(src).exists() and os.path.samefile(out, src):
            raise UsageError(
                f"{option} {output} is an input file; refusing to overwrite it"
            )
    try:
        st = out.stat()  # follows a link to what would be replaced
    except OSError:
        st = None
    if st is not None and (st.st_dev, st.st_ino) in _read:
        raise UsageError(
            f"{option} {output} is an input file "
            f"({_read[(st.st_dev, st.st_ino)]}); refusing to overwrite it"
        )
    target = str(out.resolve())
    if _written.get(target, option) != option:
        raise UsageError(
            f"{option} {output} is also the {_written[target]} file; give two files"
        )
    _written[target] = option
    parent = out.resolve().parent if out.is_symlink() else out.parent
    if not out.exists() and not parent.is_dir():
        raise UsageError(f"{option} {output}: directory {parent} does not exist")


def write_output(
    text: str,
    output: str | None,
    inputs: Sequence[str | None] = (),
    option: str = "--output",
) -> None:
    """Print ``text``, or write it atomically to ``output`` after the guard."""
    if output is None:
        sys.stdout.write(text)
        return
    guard_output(output, inputs, option)
    try:
        write_atomic(output, text)
    except OSError as exc:
        raise UsageError(f"cannot write {output}: {exc.strerror}") from None


def write_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename.

    A reader never sees a half-written file, and a failure leaves any
    previous file untouched.
    """

    def write(tmp: Path) -> None:
        with tmp.open("w", encoding="utf-8", newline="") as fh:
            fh.write(text)

    replace_atomic(path, write)


def _exclusive_temp(directory: Path, target: Path) -> Path:
    """Create a new empty file beside ``target`` (never an existing one).

    ``O_CREAT | O_EXCL`` with an unpredictable name, as ``tempfile.mkstemp``
    does, without importing ``tempfile`` on every command's start-up.
    """
    for _ in range(100):
        name = f".{target.stem}.{os.urandom(6).hex()}.tmp{target.suffix}"
        path = directory / name
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o600)
        except FileExistsError:
            continue
        os.close(fd)
        return path
    raise FileExistsError(f"no free temporary name in {directory}")


def replace_atomic(path: str | Path, write: Callable[[Path], object]) -> None:
    """Let ``write`` fill a temporary file beside ``path``, then rename it.

    The temporary file keeps the suffix of ``path`` (so writers that pick a
    format from it work), gets the permissions a new file would get (or
    those of the file it replaces) and is removed if anything fails.
    """
    target = Path(path)
    if target.exists() and not stat.S_ISREG(target.stat().st_mode):
        # A device or a pipe (/dev/null, /dev/stdout): write into it; it cannot
        # be replaced, and must not be.
        write(target)
        return
    if target.is_symlink():  # write where the link points, keep the link
        target = target.resolve()
    directory = target.parent if str(target.parent) else Path(".")
    tmp = _exclusive_temp(directory, target)
    try:
        write(tmp)
        if target.exists():
            os.chmod(tmp, target.stat().st_mode & 0o777)
        else:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
