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

from eli_vib import DOF_NAMES, __version__
from eli_vib.errors import EliVibError, InputError, UsageError

DEFAULT_FILE = "eli-vib.yaml"
"""Platform file picked up from the current directory."""
EXAMPLE_SOURCE = "built-in example"
MAX_POINTS = 200_000
"""Largest sweep grid: 200,000 points already make a 100 MB JSON file."""


def _warn(message: str) -> None:
    click.echo(message, err=True)


def resolve_platform(
    path: str | None, *, allow_example: bool
) -> tuple[str, str | None]:
    """Which platform to use: (label for reports, file path or None for example)."""
    if path is not None:
        from eli_vib.files import display_name

        return display_name(path), path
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


def load_system(path: str | None) -> tuple[str, Any]:
    """Source label and solver-ready system, from the cache when it is valid.

    The modal analysis needs only the system; a file that validated before is
    not validated again (see :mod:`eli_vib.cache`), which keeps pydantic off
    this path.
    """
    from eli_vib import cache, files

    source, file = resolve_platform(path, allow_example=True)
    raw = example_text().encode() if file is None else files.read_bytes(file)
    system = cache.get(raw)
    if system is None:
        from eli_vib import loader, model

        name = EXAMPLE_SOURCE if file is None else files.display_name(file)
        doc = loader.parse_yaml(files.decode(raw, name), name)
        system = to_system(doc, loader.validate(model.Platform, doc))
        cache.put(raw, system)
    return source, system


def to_system(doc: Any, platform: Any) -> Any:
    """Solver-ready arrays, with cross-field errors positioned in the file."""
    from eli_vib import loader, model
    from eli_vib.errors import FieldError

    try:
        return model.to_system(platform)
    except FieldError as exc:
        raise loader.field_error(doc, exc) from None


def guard_output(
    output: str | None, inputs: tuple[str | None, ...], option: str = "--output"
) -> None:
    """Refuse an output path that is one of the inputs, or a directory."""
    if output is None:
        return
    out = Path(output)
    for src in inputs:
        if src and out.exists() and Path(src).exists() and os.path.samefile(out, src):
            raise UsageError(
                f"{option} {output} is an input file; refusing to overwrite it"
            )
    if out.is_dir():
        raise UsageError(f"{option} {output} is a directory")
    parent = out.resolve().parent if out.is_symlink() else out.parent
    if not out.exists() and not parent.is_dir():
        raise UsageError(f"{option} {output}: directory {parent} does not exist")


def emit(
    text: str,
    output: str | None,
    inputs: tuple[str | None, ...] = (),
    option: str = "--output",
) -> None:
    """Print ``text`` or write it atomically to ``output``."""
    if output is None:
        sys.stdout.write(text)
        return
    from eli_vib.report import write_atomic

    guard_output(output, inputs, option)
    try:
        write_atomic(output, text)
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
    "--matrices",
    is_flag=True,
    help="Also show the mass and stiffness matrices (and damping, if any).",
)
def modal(platform: str | None, fmt: str, output: str | None, matrices: bool) -> None:
    """Natural frequencies and mode shapes of PLATFORM (a YAML file).

    Without PLATFORM, uses ./eli-vib.yaml, else the built-in example.
    """
    from eli_vib import report
    from eli_vib.analysis import analyse

    source, system = load_system(platform)
    result = analyse(system)
    for w in result.warnings:
        _warn(f"warning: {w}")
    if fmt == "json":
        text = report.to_json(report.modal_payload(result, source))
    else:
        text = report.modal_table(
            result, source, matrices=matrices, color=False if output else None
        )
    emit(text, output, (source,))


def damping_of(platform: Any) -> tuple[Any, float | None]:
    """Modal damping ratio(s) and loss factor from the platform's ``damping``."""
    d = platform.damping
    if d is None:
        return None, None
    zeta = None if d.ratio is None else d.ratio
    if isinstance(zeta, list):
        import numpy as np

        zeta = np.array(zeta, dtype=float)
    return zeta, d.loss_factor


def _parse_at(value: str, points: dict[str, Any]) -> tuple[Any, str | None]:
    import numpy as np

    if value in points:
        return points[value], value
    parts = value.split(",")
    if len(parts) == 3:
        try:
            r = np.array([float(p) for p in parts])
        except ValueError:
            r = None
        if r is not None and np.all(np.isfinite(r)):
            return r, None
    known = ", ".join(points) or "none defined"
    raise UsageError(
        f"--at {value}: not a point name or x,y,z in metres (points: {known})"
    )


@cli.command()
@platform_argument
@click.option(
    "--torque",
    type=click.Choice(["Mx", "My", "Mz"]),
    help="Harmonic torque on the body.",
)
@click.option(
    "--force",
    type=click.Choice(["Fx", "Fy", "Fz"]),
    help="Harmonic force (at the CM unless --at).",
)
@click.option(
    "--at",
    "at",
    metavar="x,y,z|POINT",
    help="Where --force acts: x,y,z from the CM [m] or a point name.",
)
@click.option(
    "--base",
    type=click.Choice(list(DOF_NAMES)),
    help="Harmonic motion of the floor under all supports.",
)
@click.option(
    "--base-input",
    type=click.Choice(["displacement", "velocity", "acceleration"]),
    default=None,
    help="What --amplitude of --base gives  [default: displacement].",
)
@click.option(
    "--amplitude",
    type=float,
    default=1.0,
    show_default=True,
    help="Amplitude in SI (N, N m, m, m/s, m/s^2, rad); 1 gives receptance "
    "or transmissibility.",
)
@click.option(
    "--from",
    "f_from",
    type=float,
    default=0.1,
    show_default=True,
    help="Lowest frequency [Hz].",
)
@click.option(
    "--to",
    "f_to",
    type=float,
    default=100.0,
    show_default=True,
    help="Highest frequency [Hz].",
)
@click.option(
    "--points",
    type=int,
    default=1000,
    show_default=True,
    help="Grid points (natural frequencies are added).",
)
@click.option(
    "--log/--linear",
    default=True,
    show_default=True,
    help="Logarithmic or linear frequency grid.",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "json", "csv"]),
    default="table",
    show_default=True,
    help="Output format.",
)
@output_option
@click.option(
    "--plot",
    "plot_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="Draw amplitude and phase to FILE.png or FILE.svg (needs eli-vib[plot]).",
)
def sweep(
    platform: str | None,
    torque: str | None,
    force: str | None,
    at: str | None,
    base: str | None,
    base_input: str | None,
    amplitude: float,
    f_from: float,
    f_to: float,
    points: int,
    log: bool,
    fmt: str,
    output: str | None,
    plot_file: str | None,
) -> None:
    """Forced and ground-borne harmonic response of PLATFORM over frequency.

    Give one of --torque, --force or --base, or list combined loads under
    `excitations:` in the YAML. Without PLATFORM, uses ./eli-vib.yaml, else
    the built-in example.
    """
    import math

    from eli_vib import report
    from eli_vib import sweep as sw

    flags = [
        n for n, v in (("--torque", torque), ("--force", force), ("--base", base)) if v
    ]
    if len(flags) > 1:
        raise UsageError(
            f"give one of --torque, --force and --base (got {' and '.join(flags)})"
        )
    if at is not None and force is None:
        raise UsageError("--at goes with --force")
    if base_input is not None and base is None:
        raise UsageError("--base-input goes with --base")
    if not math.isfinite(amplitude):
        raise UsageError(f"--amplitude must be a finite number (got {amplitude})")
    if (
        not (math.isfinite(f_from) and math.isfinite(f_to))
        or f_from < 0
        or f_from >= f_to
    ):
        raise UsageError(f"need 0 <= --from < --to (got {f_from:g} and {f_to:g})")
    if log and f_from <= 0:
        raise UsageError("a --log grid needs --from > 0 (or use --linear)")
    if not 2 <= points <= MAX_POINTS:
        raise UsageError(f"--points must be from 2 to {MAX_POINTS} (got {points})")
    if plot_file is not None and not plot_file.lower().endswith((".png", ".svg")):
        raise UsageError(f"--plot {plot_file}: the file name must end in .png or .svg")

    source, doc, plat = load(platform)
    system = to_system(doc, plat)
    if flags:
        if torque:
            drives = [sw.make_drive("torque", "xyz".index(torque[1]), amplitude)]
        elif force:
            r, name = (None, None) if at is None else _parse_at(at, system.points)
            drives = [
                sw.make_drive(
                    "force", "xyz".index(force[1]), amplitude, r=r, point_name=name
                )
            ]
        else:
            assert base is not None
            drives = [
                sw.make_drive(
                    "base",
                    DOF_NAMES.index(base),
                    amplitude,
                    base_input=base_input or "displacement",
                )
            ]
        if plat.excitations:
            _warn("note: the command-line excitation replaces the file's excitations:")
    elif plat.excitations:
        from eli_vib import loader
        from eli_vib.errors import FieldError

        try:
            drives = sw.drives_from_excitations(
                plat.excitations, system.points, ("excitations",)
            )
        except FieldError as exc:
            raise loader.field_error(doc, exc) from None
    else:
        raise UsageError(
            "no excitation: give --torque, --force or --base, or list "
            "'excitations:' in the platform file"
        )
    if f_from == 0 and any(
        d.kind == "base" and d.base_input != "displacement" for d in drives
    ):
        raise UsageError(
            "a floor velocity or acceleration input has no bounded displacement "
            "at 0 Hz: use --from > 0"
        )
    zeta, eta = damping_of(plat)
    result = sw.run_sweep(system, drives, f_from, f_to, points, log, zeta=zeta, eta=eta)
    for w in result.warnings:
        _warn(f"warning: {w}")
    if plot_file is not None:
        from eli_vib.plot import plot_sweep

        curves = {
            f"{n} [{'m' if i < 3 else 'rad'}]": result.response[:, i]
            for i, n in enumerate(DOF_NAMES)
        }
        title = f"{system.name or source}: " + ", ".join(d.label for d in drives)
        try:
            report.replace_atomic(
                plot_file,
                lambda tmp: plot_sweep(
                    tmp, result.frequency_hz, curves, result.natural_hz, title
                ),
            )
        except ImportError as exc:
            raise UsageError(str(exc)) from None
        except OSError as exc:
            raise UsageError(f"cannot write {plot_file}: {exc.strerror}") from None
    writers = {
        "json": lambda: report.to_json(report.sweep_payload(result, source)),
        "csv": lambda: report.sweep_csv(result),
        "table": lambda: report.sweep_table(
            result, source, system.name, color=False if output else None
        ),
    }
    emit(writers[fmt](), output, (source,))


def _limits(
    plat: Any, doc: Any, system: Any, limits_file: str | None, platform_file: str
) -> Any:
    """The check's limits, from --limits FILE or the platform's ``limits:``.

    Returns the limits and the spectrum files they read (inputs that
    ``--output`` must not overwrite).
    """
    from eli_vib import limits as lim
    from eli_vib import loader, model
    from eli_vib.errors import FieldError

    if limits_file is not None:
        ldoc = loader.load_document(limits_file)
        base: tuple[str | int, ...] = ()
        if isinstance(ldoc.data, dict) and set(ldoc.data) == {"limits"}:
            base = ("limits",)
        spec = loader.validate(model.Limits, ldoc, base)
        where, src_doc, base_dir = limits_file, ldoc, Path(limits_file).parent
    else:
        spec, where, src_doc, base = plat.limits, platform_file, doc, ("limits",)
        base_dir = Path(platform_file).parent
        if spec is None:
            raise UsageError(
                f"{platform_file}: no limits to check: add a 'limits:' section "
                "or give --limits FILE"
            )
    if spec.is_empty():
        raise UsageError(f"{where}: the limits ask for no check at all")
    spectra = tuple(
        str(base_dir / r.ground.spectrum)
        for r in spec.response
        if r.ground is not None and r.ground.spectrum is not None
    )
    try:
        return lim.to_checks(spec, system, base_dir, base), spectra
    except FieldError as exc:
        raise loader.field_error(src_doc, exc) from None


@cli.command()
@platform_argument
@click.option(
    "--limits",
    "limits_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="YAML file of limits (instead of the platform's 'limits:').",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "json", "junit"]),
    default="table",
    show_default=True,
    help="Output format.",
)
@output_option
@click.option(
    "--junit",
    "junit_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="Also write a JUnit XML report to FILE (for CI).",
)
def check(
    platform: str | None,
    limits_file: str | None,
    fmt: str,
    output: str | None,
    junit_file: str | None,
) -> None:
    """Check PLATFORM against frequency limits and vibration criteria.

    Exit code 0 when every check passes, 1 when any fails, 2 for bad input.
    Without PLATFORM, uses ./eli-vib.yaml; never the built-in example.
    """
    from eli_vib import report
    from eli_vib.analysis import analyse
    from eli_vib.checks import Damping, run_checks, sort_for_report
    from eli_vib.errors import CheckFailed

    try:
        source, doc, plat = load(platform, allow_example=False)
        system = to_system(doc, plat)
        spec, spectra = _limits(plat, doc, system, limits_file, source)
    except (InputError, UsageError) as exc:
        # CI shows the JUnit report: put the input error in it too.
        if junit_file is not None:
            lines = exc.lines if isinstance(exc, InputError) else [str(exc)]
            try:
                emit(
                    report.junit_error_xml(lines, platform or DEFAULT_FILE),
                    junit_file,
                    (platform, limits_file),
                    "--junit",
                )
            except UsageError:
                pass
        raise
    inputs = (source, limits_file, *spectra)
    result = analyse(system)
    for w in result.warnings:
        _warn(f"warning: {w}")
    zeta, eta = damping_of(plat)
    results = sort_for_report(run_checks(result, spec, Damping(zeta=zeta, eta=eta)))
    title = system.name or Path(source).stem
    writers = {
        "json": lambda: report.to_json(report.check_payload(results, source)),
        "junit": lambda: report.junit_xml(results, title, source),
        "table": lambda: report.check_table(
            results, title, source, color=False if output else None
        ),
    }
    guard_output(output, inputs)
    guard_output(junit_file, inputs, "--junit")
    if output is not None and junit_file is not None:
        same = Path(output).resolve() == Path(junit_file).resolve()
        if same:
            raise UsageError(f"--output and --junit are the same file ({output})")
    emit(writers[fmt](), output, inputs)
    if junit_file is not None:
        emit(report.junit_xml(results, title, source), junit_file, inputs, "--junit")
    failed = sum(not r.passed for r in results)
    if failed:
        raise CheckFailed(f"{failed} of {len(results)} checks failed")


@cli.command()
def example() -> None:
    """Print the built-in example platform YAML (a starting point)."""
    sys.stdout.write(example_text())


@cli.command()
@click.option(
    "--limits",
    "limits_file",
    is_flag=True,
    help="Schema of a separate --limits file instead of a platform file.",
)
def schema(limits_file: bool) -> None:
    """Print the JSON Schema of the platform YAML (for editors' language servers)."""
    import json

    from eli_vib.model import json_schema

    sys.stdout.write(json.dumps(json_schema(limits_file), indent=2) + "\n")


def np_errors() -> type[Exception]:
    """Numpy's LinAlgError, without importing numpy before it is needed."""
    mod = sys.modules.get("numpy.linalg")
    return mod.LinAlgError if mod is not None else ArithmeticError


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
    except (ArithmeticError, np_errors()) as exc:
        # Only absurd magnitudes in the input get here (e.g. a mass of 1e-300).
        click.echo(
            f"error: numerical problem ({exc}); check the magnitudes in the input",
            err=True,
        )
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
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
