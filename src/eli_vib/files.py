"""Files in and out: bounded reads, UTF-8 decoding, guarded atomic writes.

No YAML and no pydantic here, so that every command can import it cheaply.
"""

from __future__ import annotations

import os
import re
import stat
import sys
from collections.abc import Callable, Iterable, Sequence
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


def read_bytes(
    path: str | Path,
    *,
    limit: int = MAX_FILE_BYTES,
    over: str | None = None,
    kind: str = "a YAML file",
) -> bytes:
    """Read at most ``limit`` bytes of a regular file (or standard input).

    Parameters
    ----------
    path : str or pathlib.Path
        The file, or ``-`` for standard input.
    limit : int
        Most bytes read [bytes] (default :data:`MAX_FILE_BYTES`, for YAML).
    over : str, optional
        What a larger input is said to be (default "over the LIMIT byte limit").
    kind : str
        What a directory given here is not, in its message.

    Raises
    ------
    InputError
        Missing file, directory, permission, too large.
    """
    over = over or f"over the {limit} byte limit"
    if str(path) == "-":
        try:
            _remember(sys.stdin.fileno(), STDIN)
        except (OSError, ValueError):  # no real stdin (a test harness)
            pass
        raw = sys.stdin.buffer.read(limit + 1)
        if len(raw) > limit:
            raise InputError([f"{STDIN}: input is {over}"])
        return raw
    p = Path(path)
    name = str(path)
    try:
        if p.is_dir():
            raise InputError([f"{name}: is a directory, not {kind}"])
        size = p.stat().st_size
        if size > limit:
            raise InputError([f"{name}: file is {size:,} bytes, {over}"])
        with p.open("rb") as fh:  # bounded: a special file may not report its size
            _remember(fh.fileno(), name)
            raw = fh.read(limit + 1)
    except FileNotFoundError:
        raise InputError([f"{name}: file not found"]) from None
    except PermissionError:
        raise InputError([f"{name}: permission denied"]) from None
    except OSError as exc:
        raise InputError([f"{name}: cannot read ({exc.strerror})"]) from None
    if len(raw) > limit:
        raise InputError([f"{name}: file is {over}"])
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

_PEEK_BYTES = 64 * 1024
"""How much of an existing file is read to tell whether it is our output."""

_RULE = re.compile(r"(?m)^ *\u2500{3,} *$")
"""The rule under a table's header row (rich ``box.SIMPLE_HEAD``)."""

_CSV_HEADERS = re.compile(
    r"frequency_hz,X_amplitude( \[m\])?,X_phase_deg,"  # report.sweep.sweep_csv
    r"|time_s,displacement_X( \[m\])?,"  # report.simulate.simulate_csv
    r"|period_s,sd_m_zeta"  # report.spectrum.spectrum_csv
    r"|frequency_hz,input\."  # report.random_vibration.random_csv
    r"|quantity,item,component,value\n"  # report.seismic.seismic_csv
    r"|[^\n]*,f1_hz,f2_hz,f3_hz,f4_hz,f5_hz,f6_hz(,passed,worst_margin)?\n"
    # ^ report.study.grid_csv
)
"""The header rows of the CSV files eli-vib writes."""
_REPORT_GENERATOR = '<meta name="generator" content="eli-vib '
"""What the head of every HTML report says (report.html)."""

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")

_WHAT = {
    "text": "eli-vib output",
    "junit": "eli-vib JUnit report",
    "plot": "eli-vib plot",
}


def _kind(option: str) -> str:
    return {"--junit": "junit", "--plot": "plot"}.get(option, "text")


def _peek(path: Path, limit: int = _PEEK_BYTES) -> bytes | None:
    try:
        with path.open("rb") as fh:
            return fh.read(limit)
    except OSError:
        return None


def _is_junit(head: bytes) -> bool:
    return head.startswith(b"<?xml") and b'<testsuites name="eli-vib' in head[:4096]


def _is_plot(head: bytes) -> bool:
    """A PNG or SVG drawn by eli-vib (its metadata says so) or by matplotlib."""
    png = head.startswith(b"\x89PNG\r\n\x1a\n")
    svg = head.startswith(b"<?xml") and b"<svg" in head[:4096]
    signed = b"eli-vib" in head[:4096] or b"Matplotlib" in head[:4096]
    return (png or svg) and signed


def _is_text_output(head: bytes) -> bool:
    """A table, JSON document, CSV file or JUnit report of an eli-vib writer."""
    if _is_junit(head):
        return True
    text = head.decode("utf-8", errors="replace")
    if text.startswith("{") and '\n  "eli_vib_version": ' in text:
        return True  # every JSON document carries the version at the top level
    if text.startswith("<!DOCTYPE html>") and _REPORT_GENERATOR in text[:4096]:
        return True  # a design review of report.html
    if _CSV_HEADERS.match(text):
        return True
    first = text.split("\n", 1)[0]
    # a table: a heading line ("title  (source)" or "Summary"), a header rule
    return bool(first.strip()) and _RULE.search(text) is not None


def _numbers_only(a: str, b: str) -> bool:
    """``a`` and ``b`` differ at most in their numbers (a file ``tune`` rewrote)."""
    return _NUMBER.sub("0", a) == _NUMBER.sub("0", b)


def _variant_of_input(path: Path, text: object, inputs: Sequence[str | None]) -> bool:
    """``path`` holds what ``tune --output`` writes: an input with other numbers.

    With the text to be written, that text must be such a variant of the
    file; before it exists, the file must be one of an input.
    """
    raw = _peek(path, MAX_FILE_BYTES + 1)
    if raw is None or len(raw) > MAX_FILE_BYTES:
        return False
    old = raw.decode("utf-8", errors="replace")
    if isinstance(text, str):
        return _numbers_only(old, text)
    if text is not None:  # streamed output is never a rewritten platform file
        return False
    for src in inputs:
        if src and src != "-":
            other = _peek(Path(src), MAX_FILE_BYTES + 1)
            if other is not None and _numbers_only(
                old, other.decode("utf-8", errors="replace")
            ):
                return True
    return False


def _refuse_foreign(
    out: Path, output: str, option: str, inputs: Sequence[str | None], text: object
) -> None:
    """Refuse to replace an existing file that is not an earlier output of ours.

    An input the run never read (its reading stopped at an error first) is
    still a user's file: only an empty file or one an eli-vib writer of the
    same kind made (recognised by its first bytes) may be replaced.
    """
    try:
        st = out.stat()
    except OSError:
        return
    if not stat.S_ISREG(st.st_mode) or st.st_size == 0:
        return  # nothing there, an empty file, or a device written into
    kind = _kind(option)
    head = _peek(out) or b""
    known = {"junit": _is_junit, "plot": _is_plot}.get(kind, _is_text_output)
    if known(head) or (kind == "text" and _variant_of_input(out, text, inputs)):
        return
    raise UsageError(
        f"{option} {output} exists and is not an earlier {_WHAT[kind]}; "
        "refusing to replace it (remove it first)"
    )


def guard_output(
    output: str | None,
    inputs: Sequence[str | None],
    option: str = "--output",
    *,
    text: object = None,
) -> None:
    """Refuse an output path that is an input, a directory or a user's file.

    An existing file may be replaced only if it is empty or an earlier
    output of the same kind (``--output``: a table, JSON, CSV or JUnit
    report of eli-vib, or the platform file ``tune`` rewrote; ``--junit``: a
    JUnit report of eli-vib; ``--plot``: a PNG or SVG that eli-vib drew). ``text``
    is what will be written, when known.

    Raises
    ------
    UsageError
        ``output`` is the same file as an input, a directory, in a
        directory that does not exist, the output of another option, or an
        existing file that is not an earlier output of this kind.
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
    _refuse_foreign(out, output, option, inputs, text)
    target = str(out.resolve())
    if _written.get(target, option) != option:
        raise UsageError(
            f"{option} {output} is also the {_written[target]} file; give two files"
        )
    _written[target] = option
    parent = out.resolve().parent if out.is_symlink() else out.parent
    if not out.exists() and not parent.is_dir():
        raise UsageError(f"{option} {output}: directory {parent} does not exist")


Text = str | Iterable[str]
"""An output: the whole text, or its chunks in order (written as they come)."""


def write_output(
    text: Text,
    output: str | None,
    inputs: Sequence[str | None] = (),
    option: str = "--output",
) -> None:
    """Print ``text``, or write it atomically to ``output`` after the guard.

    ``text`` may be an iterable of chunks (a generator): each is written as
    it comes, so that a large document is never held whole in memory.
    """
    if output is None:
        for chunk in [text] if isinstance(text, str) else text:
            sys.stdout.write(chunk)
        return
    guard_output(output, inputs, option, text=text)
    try:
        write_atomic(output, text)
    except OSError as exc:
        raise UsageError(f"cannot write {output}: {exc.strerror}") from None


def write_atomic(path: str | Path, text: Text) -> None:
    """Write ``text`` (or its chunks) to ``path`` through a temporary file.

    A reader never sees a half-written file, and a failure leaves any
    previous file untouched.
    """

    def write(tmp: Path) -> None:
        with tmp.open("w", encoding="utf-8", newline="") as fh:
            for chunk in [text] if isinstance(text, str) else text:
                fh.write(chunk)

    replace_atomic(path, write)


def _exclusive_temp(directory: Path, target: Path, suffix: str) -> Path:
    """Create a new empty file beside ``target`` (never an existing one).

    ``O_CREAT | O_EXCL`` with an unpredictable name, as ``tempfile.mkstemp``
    does, without importing ``tempfile`` on every command's start-up. The
    name ends in ``suffix``.
    """
    for _ in range(100):
        name = f".{target.stem}.{os.urandom(6).hex()}.tmp{suffix}"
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

    The temporary file keeps the suffix of ``path`` as given (so writers
    that pick a format from it work, also through a link to a file of
    another name), gets the permissions a new file would get (or those of
    the file it replaces) and is removed if anything fails. A symbolic link
    is kept: the file it points to is replaced.
    """
    target = Path(path)
    # ".png" alone: a name that is all suffix keeps it too
    suffix = target.suffix or (target.name if target.name.startswith(".") else "")
    if target.exists() and not stat.S_ISREG(target.stat().st_mode):
        # A device or a pipe (/dev/null, /dev/stdout): write into it; it cannot
        # be replaced, and must not be.
        write(target)
        return
    if target.is_symlink():  # write where the link points, keep the link
        target = target.resolve()
    directory = target.parent if str(target.parent) else Path(".")
    tmp = _exclusive_temp(directory, target, suffix)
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
