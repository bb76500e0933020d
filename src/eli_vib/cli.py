"""Command-line interface: parse, call the library, print.

This module is the one place that maps errors to exit codes:
0 = success / every check passes, 1 = a design check failed,
2 = bad input or usage. Bad input never shows a traceback.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from eli_vib import __version__
from eli_vib.errors import EliVibError, InputError, UsageError

DEFAULT_FILE = "eli-vib.yaml"
"""Platform file picked up from the current directory."""
EXAMPLE_SOURCE = "built-in example"


def _warn(message: str) -> None:
    click.echo(message, err=True)


def resolve_platform(
    path: str | None, *, allow_example: bool
) -> tuple[str, str | None]:
    """Which platform to use: (label for reports, file path or None for example)."""
    if path is not None:
        return path, path
    if Path(DEFAULT_FILE).is_file():
        _warn(f"using {DEFAULT_FILE} from the current directory")
        return DEFAULT_FILE, DEFAULT_FILE
    if not allow_example:
        raise UsageError(
            f"no platform file given and no {DEFAULT_FILE} in the current directory"
        )
    _warn(
        f"no platform file given and no {DEFAULT_FILE} here: using the built-in "
        "example platform ('eli-vib example' prints it)"
    )
    return EXAMPLE_SOURCE, None


def example_text() -> str:
    """The built-in example platform YAML."""
    from importlib.resources import files

    return files("eli_vib").joinpath("data/example.yaml").read_text(encoding="utf-8")


def load(path: str | None, *, allow_example: bool = True) -> tuple[str, Any, Any]:
    """Load and validate a platform: (source label, Document, Platform)."""
    from eli_vib import loader, model

    source, file = resolve_platform(path, allow_example=allow_example)
    if file is None:
        doc = loader.parse_yaml(example_text(), EXAMPLE_SOURCE)
    else:
        doc = loader.load_document(file)
    platform = loader.validate(model.Platform, doc)
    return source, doc, platform


def to_system(doc: Any, platform: Any) -> Any:
    """Solver-ready arrays, with cross-field errors positioned in the file."""
    from eli_vib import loader, model
    from eli_vib.errors import FieldError

    try:
        return model.to_system(platform)
    except FieldError as exc:
        raise loader.field_error(doc, exc) from None


def emit(text: str, output: str | None, inputs: tuple[str | None, ...] = ()) -> None:
    """Print ``text`` or write it atomically to ``output``."""
    if output is None:
        sys.stdout.write(text)
        return
    from eli_vib.report import write_atomic

    out = Path(output)
    for src in inputs:
        if src and out.exists() and Path(src).exists() and os.path.samefile(out, src):
            raise UsageError(
                f"--output {output} is an input file; refusing to overwrite it"
            )
    if out.is_dir():
        raise UsageError(f"--output {output} is a directory")
    try:
        write_atomic(out, text)
    except OSError as exc:
        raise UsageError(f"cannot write {output}: {exc.strerror}") from None


format_option = click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "json"]),
    default="table",
    show_default=True,
    help="Output format.",
)
output_option = click.option(
    "--output",
    "-o",
    type=click.Path(dir_okay=False),
    default=None,
    help="Write to FILE (atomically: temporary file, then rename) instead of stdout.",
)
platform_argument = click.argument(
    "platform",
    required=False,
    type=click.Path(dir_okay=True),
)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="eli-vib")
def cli() -> None:
    """Vibration design checks for a rigid platform on elastic supports.

    From a short YAML description: the six rigid-body modes (modal), the
    forced and ground-borne response (sweep) and a pass/fail verdict against
    frequency limits and vibration criteria (check). SI units throughout.
    """


@cli.command()
@platform_argument
@format_option
@output_option
@click.option(
    "--matrices", is_flag=True, help="Also show the mass and stiffness matrices."
)
def modal(platform: str | None, fmt: str, output: str | None, matrices: bool) -> None:
    """Natural frequencies and mode shapes of PLATFORM (a YAML file).

    Without PLATFORM, uses ./eli-vib.yaml, else the built-in example.
    """
    from eli_vib import report
    from eli_vib.analysis import analyse

    source, doc, plat = load(platform)
    result = analyse(to_system(doc, plat))
    for w in result.warnings:
        _warn(f"warning: {w}")
    if fmt == "json":
        text = report.to_json(report.modal_payload(result, source))
    else:
        text = report.modal_table(result, source, matrices=matrices)
    emit(text, output, (platform,))


@cli.command()
def example() -> None:
    """Print the built-in example platform YAML (a starting point)."""
    sys.stdout.write(example_text())


@cli.command()
def schema() -> None:
    """Print the JSON Schema of the platform YAML (for editors' language servers)."""
    import json

    from eli_vib.model import json_schema

    sys.stdout.write(json.dumps(json_schema(), indent=2) + "\n")


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the CLI and map errors to exit codes."""
    return run(cli, argv)


def run(command: Callable[..., Any], argv: list[str] | None = None) -> int:
    """Run a click command with eli-vib's error handling; return the exit code."""
    try:
        command.main(args=argv, prog_name="eli-vib", standalone_mode=False)  # type: ignore[attr-defined]
    except InputError as exc:
        for line in exc.lines:
            click.echo(line, err=True)
        return exc.exit_code
    except EliVibError as exc:
        click.echo(f"error: {exc}", err=True)
        return exc.exit_code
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
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
