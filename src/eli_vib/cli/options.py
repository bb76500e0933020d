"""Options that several commands share, and the writing of their outputs."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from eli_vib.errors import UsageError
from eli_vib.files import guard_output, replace_atomic, write_output

MAX_MESSAGE = 500
"""Longest line of a message printed (longer ones end in "...")."""


def printable(message: str) -> str:
    """One line fit for a terminal: control characters escaped, length capped.

    A file can hold any character; echoed raw, an escape sequence would
    reach the user's terminal.
    """
    out = "".join(
        ch if ch.isprintable() else ch.encode("unicode_escape").decode("ascii")
        for ch in message
    )
    return out if len(out) <= MAX_MESSAGE else out[: MAX_MESSAGE - 3] + "..."


def note(message: str) -> None:
    """The API's ``note`` on the command line: one line on stderr."""
    click.echo(printable(message), err=True)


def fmt_option(*choices: str, help: str = "Output format.") -> Any:
    """``--format`` among ``choices`` (the first is the default)."""
    return click.option(
        "--format",
        "fmt",
        type=click.Choice(list(choices)),
        default=choices[0],
        show_default=True,
        help=help,
    )


output_option = click.option(
    "--output",
    "-o",
    type=click.Path(dir_okay=False),
    default=None,
    help="Write to FILE (atomically: temporary file, then rename) instead of stdout.",
)
platform_argument = click.argument(
    "platform", required=False, type=click.Path(dir_okay=True)
)
seed_option = click.option(
    "--seed",
    type=click.IntRange(0, 2**32 - 1),
    default=0,
    show_default=True,
    help="Seed of the sampling (the same seed, the same samples).",
)
max_output_option = click.option(
    "--max-output",
    "max_output",
    default="1G",
    show_default=True,
    metavar="SIZE",
    help="Refuse, before computing, an output larger than SIZE (bytes, or 500M, 2G).",
)


def plot_option(what: str) -> Any:
    """``--plot FILE`` drawing ``what``."""
    return click.option(
        "--plot",
        "plot_file",
        type=click.Path(dir_okay=False),
        default=None,
        help=f"{what} to FILE.png or FILE.svg (needs eli-vib[plot]).",
    )


def check_plot(plot_file: str | None) -> None:
    """Refuse a ``--plot`` file whose name says no format we draw."""
    if plot_file is not None and not plot_file.lower().endswith((".png", ".svg")):
        raise UsageError(f"--plot {plot_file}: the file name must end in .png or .svg")


def guards(*outputs: tuple[str | None, str]) -> Callable[[Any], None]:
    """The API's ``guard``: refuse each (file, option) output that replaces an input."""

    def guard(inputs: Any) -> None:
        for path, option in outputs:
            guard_output(path, inputs, option)

    return guard


def draw(plot_file: str | None, run: Any) -> None:
    """``run.plot`` to ``plot_file`` atomically (no matplotlib: a usage error)."""
    if plot_file is None:
        return
    guard_output(plot_file, run.inputs[:1], "--plot")
    try:
        replace_atomic(plot_file, run.plot)
    except ImportError as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        raise UsageError(f"cannot write {plot_file}: {exc.strerror}") from None


def write(
    writers: dict[str, Callable[[], str]], fmt: str, output: str | None, run: Any
) -> None:
    """The output of ``fmt`` to ``output`` (stdout if None), guarded and atomic."""
    write_output(writers[fmt](), output, run.inputs)


def color(output: str | None) -> bool | None:
    """No colour in a file; on stdout, rich decides."""
    return False if output else None


def same_file(a: str | None, b: str | None) -> bool:
    """Whether two output options name one file."""
    return a is not None and b is not None and Path(a).resolve() == Path(b).resolve()
