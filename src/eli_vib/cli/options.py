"""Options that several commands share, and the writing of their outputs."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import click

from eli_vib.errors import UsageError
from eli_vib.files import guard_output, replace_atomic, write_output

MAX_MESSAGE = 500  # longest line of a message printed (longer ones end in "...")
opt = click.option  # an option of a command's table
FILE = click.Path(dir_okay=False)  # an input or output file, not a folder
UNITS = click.Choice(["g", "m/s2"])  # a record's or spectrum's accelerations
SEED = click.IntRange(0, 2**32 - 1)  # of the sampling or the search: 32 bits


def printable(message: str) -> str:
    """One line fit for a terminal: control characters escaped, length capped."""
    out = "".join(
        ch if ch.isprintable() else ch.encode("unicode_escape").decode("ascii")
        for ch in message
    )
    return out if len(out) <= MAX_MESSAGE else out[: MAX_MESSAGE - 3] + "..."


def note(message: str) -> None:
    """The API's ``note`` on the command line: one line on stderr."""
    click.echo(printable(message), err=True)


def params(*decorators: Callable[[Any], Any]) -> Callable[[Any], Any]:
    """Apply a command's table of arguments and options (in the table's order)."""

    def apply(function: Any) -> Any:
        for decorate in reversed(decorators):
            function = decorate(function)
        return function

    return apply


def fmt_option(*choices: str, help: str = "Output format.") -> Any:
    """``--format`` among ``choices`` (the first is the default)."""
    kind = click.Choice(list(choices))
    return opt(
        "--format", "fmt", type=kind, default=choices[0], show_default=True, help=help
    )


def plot_option(what: str) -> Any:
    """``--plot FILE`` drawing ``what``."""
    text = f"{what} to FILE.png or FILE.svg (needs eli-vib[plot])."
    return opt("--plot", "plot_file", type=FILE, default=None, help=text)


# fmt: off
output_option = opt("--output", "-o", type=FILE, default=None,
    help="Write to FILE (atomically: temporary file, then rename) instead of stdout.")
platform_argument = click.argument("platform", required=False, type=click.Path())
max_output_option = opt("--max-output", "max_output", default="1G", show_default=True,
    metavar="SIZE",
    help="Refuse, before computing, an output larger than SIZE (bytes, or 500M, 2G).")
# fmt: on


def guards(
    output: str | None, plot: str | None = None, junit: str | None = None
) -> Callable[[Sequence[str | None]], None]:
    """The API's ``guard`` of these outputs (a bad ``--plot`` name: refused now)."""
    if plot is not None and not plot.lower().endswith((".png", ".svg")):
        raise UsageError(f"--plot {plot}: the file name must end in .png or .svg")
    outputs = (("--junit", junit), ("--output", output), ("--plot", plot))

    def guard(inputs: Sequence[str | None]) -> None:
        for option, path in outputs:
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


def write(run: Any, fmt: str, output: str | None, **options: dict[str, Any]) -> None:
    """``run.to_<fmt>(**options[fmt])`` to ``output`` (stdout if None), guarded.

    A table written to a file gets no colour; a command whose run has
    ``iter_<fmt>`` streams its output chunk by chunk.
    """
    kw = dict(options.get(fmt, {}))
    if fmt == "table":
        kw["color"] = False if output else None
    make = getattr(run, f"iter_{fmt}", None) or getattr(run, f"to_{fmt}")
    write_output(make(**kw), output, run.inputs)
