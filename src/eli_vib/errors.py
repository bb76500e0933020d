"""Exceptions that the CLI turns into one-line messages and exit codes."""

from __future__ import annotations

from collections.abc import Sequence

Path = tuple[str | int, ...]


def format_path(path: Sequence[str | int]) -> str:
    """Render a field path as ``supports[2].stiffness.z``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


class EliVibError(Exception):
    """Base of the errors eli-vib reports to users without a traceback."""

    exit_code = 2


class InputError(EliVibError):
    """Bad input: one or more lines ``file:line:col: path: message``."""

    def __init__(self, lines: Sequence[str]) -> None:
        self.lines = list(lines)
        super().__init__("\n".join(self.lines))


class FieldError(ValueError):
    """A problem with one field, found after validation (cross-field checks).

    The loader turns it into an :class:`InputError` with the field's position.
    """

    def __init__(self, path: Path, message: str) -> None:
        self.path = path
        self.message = message
        super().__init__(f"{format_path(path)}: {message}")


class FieldErrors(ValueError):
    """Several :class:`FieldError` found in one pass (all are reported)."""

    def __init__(self, errors: Sequence[FieldError]) -> None:
        self.errors = list(errors)
        super().__init__("; ".join(str(e) for e in self.errors))


class UsageError(EliVibError):
    """Bad command-line usage."""


class CheckFailed(EliVibError):
    """A design check failed (exit code 1)."""

    exit_code = 1


class EliVibWarning(UserWarning):
    """A doubt about the input or a result, from the Python API's default ``note``.

    The command line prints the same lines on standard error; they never
    change a result or an exit code.
    """
