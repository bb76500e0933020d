"""Command-line interface: parse flags, call the library, write the output.

This package is the one place that maps errors to exit codes:
0 = success / every check passes, 1 = a design check failed (``FAIL: ...``
on stderr), 2 = bad input, usage, or any internal error (``error: ...``).
No traceback reaches a user. Each command (:mod:`eli_vib.cli.commands`) calls
one function of :mod:`eli_vib.api` and picks the writer of its ``--format``;
the options several commands share are in :mod:`eli_vib.cli.options`.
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

# The arrays are 6 x 6 or n x 6: BLAS worker threads only add start-up time
# and, on a busy CI runner, contention. A user's own setting wins.
# (numpy is imported later, by the commands.)
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

MAX_LINES = 20
"""Most lines of one error printed (then "... and N more")."""

__all__ = ["cli", "main", "run"]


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
    except InputError as exc:
        _echo(exc.lines)
        return exc.exit_code
    except CheckFailed as exc:  # a verdict, not an error
        _echo([f"FAIL: {exc}"])
        return exc.exit_code
    except EliVibError as exc:
        _echo([f"error: {exc}"])
        return exc.exit_code
    except (ArithmeticError, _linalg_error()) as exc:
        # Only absurd magnitudes in the input get here (e.g. a mass of 1e-300).
        _echo([f"error: numerical problem ({exc}); check the magnitudes in the input"])
        return 2
    except click.exceptions.Exit as exc:
        return int(exc.exit_code or 0)
    except click.ClickException as exc:
        exc.show()
        return 2
    except click.exceptions.Abort:
        click.echo("aborted", err=True)
        return 130
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
    except Exception as exc:  # a crash is never a verdict: exit 2, not 1
        text = " ".join(str(exc).split())  # one line
        _echo(
            [
                f"internal error: {type(exc).__name__}: {text}; please report it "
                "with the input that caused it"
            ]
        )
        return 2
    return 0


def _linalg_error() -> type[Exception]:
    """Numpy's LinAlgError, without importing numpy before it is needed."""
    mod = sys.modules.get("numpy.linalg")
    return mod.LinAlgError if mod is not None else ArithmeticError
