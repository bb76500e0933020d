"""Command-line interface: the commands, and the one map from errors to exit codes.

0 = every check passes, 1 = a design check failed (``FAIL: ...`` on stderr),
2 = bad input, usage or an internal error (``error: ...``); no traceback ever.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from typing import Any

import click

from eli_vib.cli.commands import cli
from eli_vib.cli.options import printable
from eli_vib.errors import CheckFailed, EliVibError, InputError
from eli_vib.files import new_run

# Start-up (numpy, pydantic load later): the arrays are 6 x 6 or n x 6, so BLAS
# threads only add time and contention; no input needs a pydantic plugin, whose
# search reads every installed package's metadata. A user's setting wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")

MAX_LINES = 20  # most lines of one error printed (then "... and N more")


def _echo(lines: list[str]) -> None:
    shown = lines if len(lines) <= MAX_LINES else lines[: MAX_LINES - 1]
    for line in shown:
        click.echo(printable(line), err=True)
    if len(shown) < len(lines):
        click.echo(f"... and {len(lines) - len(shown):,} more", err=True)


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the CLI and map errors to exit codes."""
    return run(cli, argv)


def run(command: Callable[..., Any], argv: list[str] | None = None) -> int:
    """Run a click command with eli-vib's error handling; return the exit code."""
    new_run()
    try:
        command.main(args=argv, prog_name="eli-vib", standalone_mode=False)  # type: ignore[attr-defined]
    except KeyboardInterrupt:
        return 130
    except Exception as exc:
        return exit_code(exc)
    return 0


def exit_code(exc: Exception) -> int:
    """Print the one-line message of ``exc`` (if it has one); return its exit code."""
    if isinstance(exc, InputError):
        _echo(exc.lines)
    elif isinstance(exc, CheckFailed):  # a verdict, not an error
        _echo([f"FAIL: {exc}"])
    elif isinstance(exc, EliVibError):
        _echo([f"error: {exc}"])
    elif isinstance(exc, click.exceptions.Exit):
        return int(exc.exit_code or 0)
    elif isinstance(exc, BrokenPipeError):
        return 0
    elif isinstance(exc, click.exceptions.Abort):
        click.echo("aborted", err=True)
        return 130
    elif isinstance(exc, click.ClickException):  # one line, as every error
        ctx = getattr(exc, "ctx", None)
        see = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
        _echo([f"error: {exc.format_message()}{see}"])
    elif isinstance(exc, (ArithmeticError, _linalg_error())):
        # Only absurd magnitudes in the input get here (e.g. a mass of 1e-300).
        _echo([f"error: numerical problem ({exc}); check the magnitudes in the input"])
    else:  # a crash is never a verdict: exit 2, not 1
        text = " ".join(str(exc).split())  # one line
        why = "please report it with the input that caused it"
        _echo([f"internal error: {type(exc).__name__}: {text}; {why}"])
    return exc.exit_code if isinstance(exc, EliVibError) else 2


def _linalg_error() -> type[Exception]:
    """Numpy's LinAlgError, without importing numpy before it is needed."""
    mod = sys.modules.get("numpy.linalg")
    return mod.LinAlgError if mod is not None else ArithmeticError
