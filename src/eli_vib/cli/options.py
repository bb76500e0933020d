"""Options that several commands share, and the writing of their outputs."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import partial, reduce
from importlib.util import find_spec
from pathlib import Path
from typing import Any

import click

from eli_vib.errors import UsageError
from eli_vib.files import guard_output, replace_atomic, write_output

MAX_MESSAGE = 500  # longest line of a message printed (longer ones end in "...")
opt = click.option  # an option of a command's table
flag = partial(click.option, is_flag=True)  # an on/off option
shown = partial(click.option, show_default=True)  # its default in --help
FILE = click.Path(dir_okay=False)  # an input or output file, not a folder
UNITS = click.Choice(["g", "m/s2"])  # a record's or spectrum's accelerations
SEED = click.IntRange(0, 2**32 - 1)  # of the sampling or the search: 32 bits


def printable(message: str) -> str:
    """One line fit for a terminal: control characters escaped, length capped."""
    out = "".join(ch if ch.isprintable() else ch.encode("unicode_escape").decode()
                  for ch in message)  # fmt: skip
    return out if len(out) <= MAX_MESSAGE else out[: MAX_MESSAGE - 3] + "..."


def note(message: str) -> None:
    """The API's ``note`` on the command line: one line on stderr."""
    click.echo(printable(message), err=True)


def params(*decorators: Callable[[Any], Any]) -> Callable[[Any], Any]:
    """Apply a command's table of arguments and options (in the table's order)."""
    return lambda function: reduce(lambda f, d: d(f), reversed(decorators), function)


def fmt_option(*choices: str, help: str = "Output format.") -> Any:
    """``--format`` among ``choices`` (the first is the default)."""
    return opt("--format", "fmt", type=click.Choice(list(choices)), default=choices[0],
               show_default=True, help=help)  # fmt: skip


def plot_option(what: str) -> Any:
    """``--plot FILE`` drawing ``what``."""
    text = f"{what} to FILE.png or FILE.svg (needs eli-vib[plot])."
    return opt("--plot", "plot_file", type=FILE, default=None, help=text)


def plot_what(*choices: str) -> Any:
    """``--plot-what`` among ``choices`` (the first is the default)."""
    text = f"What --plot draws: {', '.join(choices)}  [default: {choices[0]}]."
    return opt("--plot-what", type=click.Choice(choices), help=text)


def plot_options(plot: str | None, what: str | None, phase: bool = False) -> Any:
    """The keywords of ``run.plot`` given (without ``--plot``: a usage error)."""
    if plot is None and (what or phase):
        raise UsageError(f"{'--plot-what' if what else '--phase'} needs --plot FILE")
    return {k: v for k, v in (("what", what), ("phase", phase)) if v}


# fmt: off
output_option = opt("--output", "-o", type=FILE, default=None,
    help="Write to FILE (atomically: temporary file, then rename) instead of stdout.")
platform_argument = click.argument("platform", required=False, type=click.Path())
all_option = flag("--all", "all_rows",
    help="Show every row of long tables (by default they are shortened).")
units_option = opt("--units", type=UNITS, help="Unit of the accelerations of a file "
    "that does not say (a PEER .AT2 file says g; a CSV's header may).")
max_output_option = opt("--max-output", "max_output", default="1G", show_default=True,
    metavar="SIZE", help="Refuse, before computing, an output over SIZE (500M, 2G).")
# fmt: on


def limits_option(default: str, what: str = "YAML file of limits") -> Any:
    """``--limits FILE``: ``what`` (instead of ``default``)."""
    return opt("--limits", type=FILE, help=f"{what} (instead of {default}).")


def guards(output: str | None, plot: str | None = None, junit: str | None = None
           ) -> Callable[[Sequence[str | None]], None]:  # fmt: skip
    """The API's ``guard`` of these outputs (a bad ``--plot`` name: refused now)."""
    if plot is not None and not plot.lower().endswith((".png", ".svg")):
        raise UsageError(f"--plot {plot}: the file name must end in .png or .svg")
    if plot is not None and find_spec("matplotlib") is None:  # before any work
        raise UsageError(
            "plotting needs matplotlib: pip install matplotlib (or, from the "
            "eli-vib source folder, pip install '.[plot]')"
        )
    outputs = (("--junit", junit), ("--output", output), ("--plot", plot))
    for option, other in outputs[:2]:  # the picture is drawn apart: clash now
        if plot and other and Path(plot).resolve() == Path(other).resolve():
            raise UsageError(f"--plot {plot} is also the {option} file; give two files")

    def guard(inputs: Sequence[str | None]) -> None:
        for option, path in outputs:
            guard_output(path, inputs, option)

    return guard


def draw(plot_file: str | None, run: Any, **how: Any) -> None:
    """``run.plot(plot_file, **how)``, atomic if one picture (no matplotlib: exit 2)."""
    if plot_file is None:
        return
    paths = run.plot_paths(plot_file) if hasattr(run, "plot_paths") else [plot_file]
    for path in paths:
        guard_output(path, run.inputs, "--plot")
    try:
        if [Path(p) for p in paths] == [Path(plot_file)]:
            replace_atomic(plot_file, lambda path: run.plot(path, **how))
        else:
            run.plot(plot_file, **how)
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
