"""Command-line interface: parse flags, call the library, write the output.

This module is the one place that maps errors to exit codes:
0 = success / every check passes, 1 = a design check failed,
2 = bad input, usage, or any internal error. No traceback reaches a user.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from eli_vib import DOF_NAMES, __version__
from eli_vib.errors import CheckFailed, EliVibError, InputError, UsageError
from eli_vib.files import guard_output, new_run, replace_atomic, write_output

# The arrays are 6 x 6 or n x 6: BLAS worker threads only add start-up time
# and, on a busy CI runner, contention. A user's own setting wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

# The library below is imported inside the commands that need it: `--help`,
# `--version`, `example` and `schema` stay fast and never load the solver.


def run_modal(design: Any) -> Any:
    """The modal analysis of a design (imported on first use)."""
    from eli_vib.analysis.modal import modal

    return modal(design)


MAX_MESSAGE = 500
"""Longest line of a message printed (longer ones end in "...")."""
MAX_LINES = 20
"""Most lines of one error printed (then "... and N more")."""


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


def _echo(lines: list[str]) -> None:
    shown = lines if len(lines) <= MAX_LINES else lines[: MAX_LINES - 1]
    for line in shown:
        click.echo(printable(line), err=True)
    if len(shown) < len(lines):
        click.echo(f"... and {len(lines) - len(shown):,} more", err=True)


def _warn(message: str) -> None:
    click.echo(printable(message), err=True)


def _warnings(warnings: list[str]) -> None:
    for w in warnings:
        _warn(f"warning: {w}")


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
    frequency limits and vibration criteria (check); the response in time to
    ground records and pulses (simulate) and the response spectrum of an
    earthquake record (spectrum). SI units throughout.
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
@click.option(
    "--all",
    "all_rows",
    is_flag=True,
    help="Show every row of long tables (by default the first and last 10).",
)
@click.option(
    "--sensitivity",
    is_flag=True,
    help="Also the analytic derivative of each frequency with respect to every "
    "numeric input, and its elasticity (p/f) df/dp.",
)
def modal(
    platform: str | None,
    fmt: str,
    output: str | None,
    matrices: bool,
    all_rows: bool,
    sensitivity: bool,
) -> None:
    """Natural frequencies and mode shapes of PLATFORM (a YAML file).

    Without PLATFORM, uses ./eli-vib.yaml, else the built-in example.
    """
    from eli_vib.config.build import load_design
    from eli_vib.report import modal as report
    from eli_vib.report.common import to_json

    sens = None
    if sensitivity:  # the inputs by path: the file itself, read once
        from eli_vib.analysis.sensitivity import sensitivity as run_sensitivity
        from eli_vib.config.build import read_platform, to_design
        from eli_vib.config.study import sensitivity_parameters, study_base

        inp = read_platform(platform, note=_warn)
        design = to_design(inp)
        result = run_modal(design)
        _warnings(result.warnings)
        sens = run_sensitivity(
            result, sensitivity_parameters(inp), study_base(inp).radii
        )
        _warnings([f"sensitivity: {u}" for u in sens.undefined])
    else:
        design = load_design(platform, note=_warn)
        result = run_modal(design)
        _warnings(result.warnings)
    if fmt == "json":
        payload = report.modal_payload(result, design.source)
        if sens is not None:
            payload["sensitivity"] = report.sensitivity_payload(sens)
        text = to_json(payload)
    else:
        color = False if output else None
        text = report.modal_table(
            result, design.source, matrices=matrices, color=color, all_rows=all_rows
        )
        if sens is not None:
            text += report.sensitivity_table(result, sens, color=color)
    write_output(text, output, (platform,))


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
    "f_from_hz",
    type=float,
    default=0.1,
    show_default=True,
    help="Lowest frequency [Hz].",
)
@click.option(
    "--to",
    "f_to_hz",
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
    "--supports",
    "with_supports",
    is_flag=True,
    help="Put each support's stroke and force (own axes) into the JSON.",
)
@click.option(
    "--max-output",
    "max_output",
    default="1G",
    show_default=True,
    metavar="SIZE",
    help="Refuse, before computing, an output larger than SIZE (bytes, or 500M, 2G).",
)
@click.option(
    "--plot",
    "plot_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="Draw amplitude and phase to FILE.png or FILE.svg (needs eli-vib[plot]).",
)
def sweep(
    platform: str | None,
    fmt: str,
    output: str | None,
    plot_file: str | None,
    max_output: str,
    with_supports: bool,
    **options: Any,
) -> None:
    """Forced and ground-borne harmonic response of PLATFORM over frequency.

    Give one of --torque, --force or --base, or list combined loads under
    `excitations:` in the YAML. Without PLATFORM, uses ./eli-vib.yaml, else
    the built-in example.
    """
    from eli_vib.analysis.sweep import sweep as run_sweep
    from eli_vib.config.build import SweepOptions, load_design, sweep_drives, sweep_grid
    from eli_vib.report import sweep as report
    from eli_vib.report.common import to_json

    opt = SweepOptions(**options)
    grid = sweep_grid(opt)
    if plot_file is not None and not plot_file.lower().endswith((".png", ".svg")):
        raise UsageError(f"--plot {plot_file}: the file name must end in .png or .svg")
    limit = parse_size(max_output)
    design = load_design(platform, note=_warn)
    # Both outputs are checked before anything is computed or written.
    guard_output(output, (platform,))
    guard_output(plot_file, (platform,), "--plot")
    drives = sweep_drives(design, opt, note=_warn)
    floor = len(drives) == 1 and drives[0].kind == "base"
    n_freq = grid.points + 6  # the natural frequencies are added
    size = report.estimated_bytes(
        fmt,
        n_freq,
        len(design.system.points),
        floor,
        len(design.system.support_names) if with_supports else 0,
    )
    if size > limit:
        raise UsageError(
            f"the {fmt} output would be about {size / 1e6:,.0f} MB, more than "
            f"--max-output {max_output}: use fewer --points or named points (or raise "
            "--max-output)"
        )
    result = run_sweep(design, drives, grid)
    _warnings(result.warnings)
    if plot_file is not None:
        _plot_sweep(plot_file, result, design.title, (platform, output))
    writers: dict[str, Callable[[], str]] = {
        "json": lambda: to_json(
            report.sweep_payload(result, design.source, supports=with_supports)
        ),
        "csv": lambda: report.sweep_csv(result),
        "table": lambda: report.sweep_table(
            result, design.source, design.system.name, color=False if output else None
        ),
    }
    write_output(writers[fmt](), output, (platform,))


def parse_size(text: str) -> int:
    """``--max-output``: bytes, or a number with k, M, G (powers of 1024)."""
    units = {"k": 1024, "m": 1024**2, "g": 1024**3}
    t = text.strip().lower().removesuffix("b").removesuffix("i")
    factor = units.get(t[-1:], 1)
    number = t[:-1] if t[-1:] in units else t
    try:
        value = float(number) * factor
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise UsageError(f"--max-output {text}: not a size (bytes, or 500M, 2G)")
    return int(value)


def _draw(plot_file: str, draw: Callable[[Path], object]) -> None:
    """Write a plot atomically; a missing matplotlib is a usage error."""
    try:
        replace_atomic(plot_file, draw)
    except ImportError as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        raise UsageError(f"cannot write {plot_file}: {exc.strerror}") from None


def _plot_sweep(
    plot_file: str, result: Any, title: str, inputs: tuple[str | None, ...]
) -> None:
    """Draw a sweep to ``plot_file`` atomically (needs matplotlib)."""
    from eli_vib.report.plot import plot_sweep

    curves = {
        f"{n} [{'m' if i < 3 else 'rad'}]": result.response[:, i]
        for i, n in enumerate(DOF_NAMES)
    }
    label = f"{title}: " + ", ".join(d.label for d in result.drives)
    guard_output(plot_file, inputs[:1], "--plot")
    try:
        replace_atomic(
            plot_file,
            lambda tmp: plot_sweep(
                tmp, result.frequency_hz, curves, result.natural_hz, label
            ),
        )
    except ImportError as exc:
        raise UsageError(str(exc)) from None
    except OSError as exc:
        raise UsageError(f"cannot write {plot_file}: {exc.strerror}") from None


@cli.command()
@click.argument("platforms", nargs=-1, type=click.Path(dir_okay=True))
@click.option(
    "--limits",
    "limits_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="YAML file of limits (instead of each platform's 'limits:').",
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
@click.option(
    "--all",
    "all_rows",
    is_flag=True,
    help="Show every check in the table (by default long lists are summarised).",
)
def check(
    platforms: tuple[str, ...],
    limits_file: str | None,
    fmt: str,
    output: str | None,
    junit_file: str | None,
    all_rows: bool,
) -> None:
    """Check PLATFORMS against frequency limits and vibration criteria.

    Exit code 0 when every check of every file passes, 1 when any fails, 2
    when any file is bad input (the others are still checked and reported).
    Without PLATFORMS, uses ./eli-vib.yaml; never the built-in example.
    """
    from eli_vib.checks import limit_problems, run_checks, sort_for_report
    from eli_vib.config.build import DEFAULT_FILE
    from eli_vib.config.limits import load_check
    from eli_vib.config.seismic import limits_case
    from eli_vib.report import check as report

    files: list[str | None] = list(platforms) or [None]
    reports: list[report.FileReport] = []
    inputs: list[str | None] = [limits_file, *platforms]
    for path in files:
        try:
            job = load_check(path, limits_file, note=_warn)
            result = run_modal(job.design)
            problems = limit_problems(result, job.limits)
            if problems:
                raise InputError(problems)
            case = limits_case(job.design, job.limits)
            quake = job.design.seismic
            if case is not None and quake is not None and quake.file is not None:
                inputs.append(quake.file)
            try:
                checked = run_checks(result, job.limits, case)
            except ValueError as exc:  # a mode outside a seismic spectrum table
                where = (
                    job.design.seismic.origin.get("file", "")
                    if job.design.seismic
                    else ""
                )
                raise UsageError(f"{where + ': ' if where else ''}{exc}") from None
        except (InputError, UsageError) as exc:
            lines = exc.lines if isinstance(exc, InputError) else [f"error: {exc}"]
            reports.append(report.FileReport(path or DEFAULT_FILE, "", None, lines))
            continue
        inputs += job.inputs
        warnings = [*result.warnings, *job.warnings]
        if len(files) > 1:  # say which file each warning is about
            warnings = [
                w
                if w.startswith(f"{job.design.source}:")
                else f"{job.design.source}: {w}"
                for w in warnings
            ]
        _warnings(warnings)
        design = job.design
        results = sort_for_report(checked)
        title = design.system.name or Path(design.source).stem
        reports.append(
            report.FileReport(design.source, title, results, warnings=warnings)
        )
    _write_check(reports, fmt, output, junit_file, tuple(inputs), all_rows)
    bad = [r for r in reports if r.results is None]
    if bad:
        if len(files) == 1 and bad[0].errors[0].startswith("error: "):
            raise UsageError(bad[0].errors[0].removeprefix("error: "))
        raise InputError([line for r in bad for line in r.errors])
    failed = [r for r in reports if r.status == "FAIL"]
    if failed:
        if len(files) == 1:
            results = failed[0].results or []
            n = sum(not x.passed for x in results)
            raise CheckFailed(f"{n} of {len(results)} checks failed")
        raise CheckFailed(
            f"{len(failed)} of {len(reports)} platforms fail their checks"
        )


def _write_check(
    reports: list[Any],
    fmt: str,
    output: str | None,
    junit_file: str | None,
    inputs: tuple[str | None, ...],
    all_rows: bool = False,
) -> None:
    """Write the outputs of ``check`` (one file: the one-file documents)."""
    from eli_vib.report import check as report
    from eli_vib.report.common import to_json

    color = False if output else None
    ok = [r for r in reports if r.results is not None]
    single = len(reports) == 1
    writers: dict[str, Callable[[], str]] = {
        "json": lambda: to_json(
            report.check_payload(ok[0].results, ok[0].source, ok[0].warnings)
            if single
            else report.files_payload(reports)
        ),
        "junit": lambda: report.junit_files_xml(reports),
        "table": lambda: (
            report.check_table(
                ok[0].results, ok[0].title, ok[0].source, color=color, all_rows=all_rows
            )
            if single
            else report.files_table(reports, color=color, all_rows=all_rows)
        ),
    }
    if output is not None and junit_file is not None:
        if Path(output).resolve() == Path(junit_file).resolve():
            raise UsageError(f"--output and --junit are the same file ({output})")
    if single and not ok:  # bad input: only the JUnit report says so
        if junit_file is not None:
            try:  # the input error is the message; a refused report is not
                write_output(
                    report.junit_files_xml(reports), junit_file, inputs, "--junit"
                )
            except UsageError:
                pass
        return
    if junit_file is not None:
        guard_output(junit_file, inputs, "--junit")
    guard_output(output, inputs)
    write_output(writers[fmt](), output, inputs)
    if junit_file is not None:
        write_output(report.junit_files_xml(reports), junit_file, inputs, "--junit")


@cli.command()
@platform_argument
@click.option(
    "--ground",
    "grounds",
    multiple=True,
    type=click.Path(dir_okay=False),
    metavar="RECORD",
    help="Floor acceleration record (.AT2 or CSV); repeat for several axes.",
)
@click.option(
    "--ground-axis",
    "axes",
    multiple=True,
    type=click.Choice(list(DOF_NAMES)),
    help="Axis of each --ground, in order  [default: X].",
)
@click.option(
    "--scale", "scales", multiple=True, type=float, help="Factor of each --ground."
)
@click.option(
    "--units",
    type=click.Choice(["g", "m/s2"]),
    default=None,
    help="Unit of the records' values (a PEER .AT2 file says g itself).",
)
@click.option(
    "--pulse",
    type=click.Choice(["half-sine", "rectangular", "triangular"]),
    help="A force or torque pulse (with --force, --amplitude, --pulse-duration).",
)
@click.option(
    "--force",
    type=click.Choice(["Fx", "Fy", "Fz", "Mx", "My", "Mz"]),
    help="What the pulse is.",
)
@click.option("--at", metavar="x,y,z|POINT", help="Where a pulse force acts.")
@click.option(
    "--amplitude", type=float, default=1.0, show_default=True, help="[N or N m]."
)
@click.option("--pulse-duration", type=float, help="Length of the pulse [s].")
@click.option(
    "--initial",
    multiple=True,
    metavar="DOF=VALUE",
    help="Initial displacement about static equilibrium [m, rad] (repeatable).",
)
@click.option(
    "--initial-velocity",
    multiple=True,
    metavar="DOF=VALUE",
    help="Initial velocity [m/s, rad/s] (repeatable).",
)
@click.option(
    "--duration",
    type=float,
    help="Length of the run [s]  [default: the record plus five periods of the "
    "slowest mode].",
)
@click.option(
    "--dt",
    type=float,
    help="Time step [s]  [default: the record's, else 1/20 of the shortest period].",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "json", "csv"]),
    default="table",
    show_default=True,
    help="Output format (csv: one column per series).",
)
@click.option(
    "--history", is_flag=True, help="Put every time history in the JSON (large)."
)
@output_option
@click.option(
    "--plot",
    "plot_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="Draw the six DOF's relative displacement to FILE.png or FILE.svg "
    "(needs eli-vib[plot]).",
)
def simulate(
    platform: str | None,
    fmt: str,
    history: bool,
    output: str | None,
    plot_file: str | None,
    **options: Any,
) -> None:
    """Response of PLATFORM in time: ground records, pulses, free vibration.

    Exact for the linear model with piecewise-linear inputs (modal and
    complex-mode recursions). Peaks, their times and RMS of every DOF, named
    point and support (stroke and force). Without PLATFORM, uses
    ./eli-vib.yaml, else the built-in example.
    """
    from eli_vib.analysis.simulate import simulate as run_simulate
    from eli_vib.config.build import load_design
    from eli_vib.config.simulate import build, from_flags
    from eli_vib.report import simulate as report
    from eli_vib.report.common import LateProgress, to_json

    if plot_file is not None and not plot_file.lower().endswith((".png", ".svg")):
        raise UsageError(f"--plot {plot_file}: the file name must end in .png or .svg")
    design = load_design(platform, note=_warn)
    spec = from_flags(
        design,
        pulse_duration_s=options.pop("pulse_duration"),
        duration_s=options.pop("duration"),
        dt_s=options.pop("dt"),
        **options,
    ).over(design.simulate)
    inputs = (platform, *(g.file for g in spec.ground))
    guard_output(output, inputs)
    guard_output(plot_file, inputs, "--plot")
    result = run_modal(design)
    job = build(design, result.modes.frequency_hz, spec, note=_warn)
    keep = history or fmt == "csv" or plot_file is not None
    bar = LateProgress(f"simulating {job.n_steps:,} steps")
    try:
        sim = run_simulate(
            design,
            job.dt_s,
            job.n_steps,
            ground_acceleration=job.ground or None,
            load=job.load,
            x0=job.x0,
            v0=job.v0,
            history=keep,
            modal_result=result,
            progress=bar,
        )
    except ValueError as exc:  # e.g. a loss factor, which has no time domain
        raise UsageError(str(exc)) from None
    finally:
        bar.close()
    _warnings(sim.warnings)
    source = design.source
    if plot_file is not None:
        import numpy as np

        from eli_vib.report.plot import plot_histories

        disp = sim.response.displacement.history
        assert disp is not None
        curves = {  # the DOF that move (a panel of zeros says nothing)
            f"{n} [{'m' if i < 3 else 'rad'}]": disp[:, i]
            for i, n in enumerate(DOF_NAMES)
            if bool(np.any(disp[:, i]))
        } or {"X [m]": disp[:, 0]}
        _draw(
            plot_file,
            lambda tmp: plot_histories(
                tmp, sim.response.time_s, curves, f"{design.title}: relative motion"
            ),
        )
    writers: dict[str, Callable[[], str]] = {
        "json": lambda: to_json(report.simulate_payload(sim, source, history=history)),
        "csv": lambda: report.simulate_csv(sim),
        "table": lambda: report.simulate_table(
            sim, source, design.title, color=False if output else None
        ),
    }
    write_output(writers[fmt](), output, inputs)


@cli.command()
@platform_argument
@click.option(
    "--code",
    type=click.Choice(["EC8", "P100", "CSV", "record"], case_sensitive=False),
    help="Design spectrum: EN 1998-1, P100-1/2013, a CSV table (period, Sa) or "
    "the response spectrum of a ground record (with --spectrum-file)  "
    "[default: the file's seismic: section, else EC8].",
)
@click.option(
    "--type", "spectrum_type", type=click.Choice(["1", "2"]), help="EC8 spectrum type."
)
@click.option(
    "--ground",
    type=click.Choice(["A", "B", "C", "D", "E"]),
    help="EC8 ground type.",
)
@click.option(
    "--ag",
    metavar="ACC",
    help="Design ground acceleration on type A ground: m/s^2 (2.94) or g (0.3g).",
)
@click.option("--importance", type=float, help="Importance factor gamma_I [-].")
@click.option("--soil-factor", type=float, help="Soil factor S instead of the code's.")
@click.option("--tb", type=float, help="Corner period TB [s] instead of the code's.")
@click.option("--tc", type=float, help="Corner period TC [s] (P100: 0.7, 1.0 or 1.6).")
@click.option("--td", type=float, help="Corner period TD [s] instead of the code's.")
@click.option(
    "--spectrum-file",
    type=click.Path(dir_okay=False),
    help="The CSV spectrum (--code CSV) or the ground record (--code record).",
)
@click.option(
    "--units",
    type=click.Choice(["g", "m/s2"]),
    default=None,
    help="Unit of the file's accelerations when its header does not say.",
)
@click.option(
    "--direction",
    "directions",
    multiple=True,
    type=click.Choice(["X", "Y", "Z"]),
    help="A loaded direction (repeatable)  [default: X, Y, Z].",
)
@click.option(
    "--combination",
    type=click.Choice(["SRSS", "CQC"], case_sensitive=False),
    help="Modal combination  [default: CQC].",
)
@click.option(
    "--directional",
    type=click.Choice(["SRSS", "100-30"], case_sensitive=False),
    help="Combination of the directions  [default: SRSS].",
)
@click.option(
    "--damping",
    type=float,
    help="Damping ratio of every mode for the spectra  [default: the platform's, "
    "else 0.05].",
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
def seismic(platform: str | None, fmt: str, output: str | None, **options: Any) -> None:
    """Design-code response-spectrum analysis of PLATFORM.

    Per mode: period, damping, participation, effective mass and spectral
    value; combined peaks (SRSS or CQC, directions by SRSS or 100-30) of every
    DOF, named point and support (stroke and force), and the base shear.
    Without PLATFORM, uses ./eli-vib.yaml, else the built-in example.
    """
    from eli_vib.analysis.seismic import seismic as run_seismic
    from eli_vib.config.build import load_design
    from eli_vib.config.seismic import from_flags, resolve
    from eli_vib.report import seismic as report
    from eli_vib.report.common import to_json

    design = load_design(platform, note=_warn)
    kind = options.pop("spectrum_type")
    spec = from_flags(
        spectrum_type=None if kind is None else int(kind),
        file=options.pop("spectrum_file"),
        tb_s=options.pop("tb"),
        tc_s=options.pop("tc"),
        td_s=options.pop("td"),
        **options,
    ).over(design.seismic)
    inputs = (platform, spec.file)
    guard_output(output, inputs)
    case = resolve(spec)
    result = run_modal(design)
    try:
        quake = run_seismic(result, design.damping, case)
    except ValueError as exc:  # a period outside a spectrum table
        raise UsageError(str(exc)) from None
    _warnings(quake.warnings)
    writers: dict[str, Callable[[], str]] = {
        "json": lambda: to_json(report.seismic_payload(quake, design.source)),
        "csv": lambda: report.seismic_csv(quake),
        "table": lambda: report.seismic_table(
            quake, design.source, design.title, color=False if output else None
        ),
    }
    write_output(writers[fmt](), output, inputs)


@cli.command()
@platform_argument
@click.option(
    "--vary",
    multiple=True,
    metavar="PATH=START:STOP:N",
    help="Vary a number of the platform file (up to three: a full grid), e.g. "
    "supports[*].stiffness.z=1e5:3e5:21.",
)
@click.option("--log", is_flag=True, help="Log-spaced --vary values.")
@click.option(
    "--tolerance",
    "tolerances",
    multiple=True,
    metavar="PATH=±10%|normal:5%|normal:SIGMA",
    help="Sample a number within its tolerance (repeatable); [*] samples each "
    "support on its own.",
)
@click.option(
    "--samples", type=int, default=10_000, show_default=True, help="Tolerance samples."
)
@click.option(
    "--seed",
    type=int,
    default=0,
    show_default=True,
    help="Seed of the sampling (the same seed, the same samples).",
)
@click.option(
    "--sampling",
    type=click.Choice(["sobol", "lhs", "random"]),
    default="sobol",
    show_default=True,
    help="Sobol (scrambled), Latin hypercube or plain random samples.",
)
@click.option(
    "--limits",
    "limits_file",
    type=click.Path(dir_okay=False),
    help="Limits each case is checked against (default: the platform's limits:).",
)
@click.option(
    "--on-invalid",
    type=click.Choice(["stop", "skip"]),
    default="stop",
    show_default=True,
    help="A case whose values make no platform (a negative stiffness): stop "
    "(exit 2) or skip it.",
)
@click.option("--force", is_flag=True, help="Allow more than 10,000,000 cases.")
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "json", "csv"]),
    default="table",
    show_default=True,
    help="Output format (csv: one row per case of a --vary study).",
)
@output_option
@click.option(
    "--plot",
    "plot_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="Frequencies against one parameter, the pass/fail map of two, or the "
    "histograms of a tolerance study, to FILE.png or FILE.svg (needs eli-vib[plot]).",
)
@click.option(
    "--scheduler",
    metavar="tcp://HOST:PORT",
    help="Run the chunks on a Dask cluster (needs eli-vib[dask]).",
)
@click.option(
    "--workers",
    type=int,
    help="Start a local Dask cluster of N workers (eli-vib[dask]).",
)
def study(
    platform: str | None,
    fmt: str,
    output: str | None,
    plot_file: str | None,
    on_invalid: str,
    scheduler: str | None,
    workers: int | None,
    **options: Any,
) -> None:
    """Parameter grids and tolerance studies of PLATFORM, many designs at once.

    Every case gets its six natural frequencies and, with limits, its verdict
    and its worst margin (frequency, mode, avoid, separation, decoupling and
    static checks; up to 1,000 cases, the response, support force and
    seismic checks too). Without PLATFORM, uses ./eli-vib.yaml, else the
    built-in example.
    """
    from dataclasses import replace

    from eli_vib.analysis.study import (
        add_checks,
        case_system,
        column_names,
        evaluate,
        summarise,
    )
    from eli_vib.checks.batch import (
        FULL_CHECK_MAX,
        full_checks,
        make_verdicts,
        needs_shapes,
    )
    from eli_vib.config.build import to_design
    from eli_vib.config.seismic import limits_case
    from eli_vib.config.study import build_study, screen
    from eli_vib.report import study as report
    from eli_vib.report.common import LateProgress, to_json

    if plot_file is not None and not plot_file.lower().endswith((".png", ".svg")):
        raise UsageError(f"--plot {plot_file}: the file name must end in .png or .svg")
    job = build_study(
        platform,
        vary=options["vary"],
        log=options["log"],
        tolerances=options["tolerances"],
        n_samples=options["samples"],
        sampling=options["sampling"],
        seed=options["seed"],
        limits_file=options["limits_file"],
        force=options["force"],
        note=_warn,
    )
    inputs = (platform, *job.inputs)
    guard_output(output, inputs)
    guard_output(plot_file, inputs, "--plot")
    verdicts = None
    shapes = False
    if job.limits is not None:
        verdicts = make_verdicts(job.limits, job.base.system.support_names)
        shapes = needs_shapes(job.limits)
    bar = LateProgress(f"evaluating {len(job.values):,} cases")
    run: dict[str, Any] = {
        "verdicts": verdicts,
        "needs_shapes": shapes,
        "screen": screen,
        "progress": bar,
        # a tolerance study keeps counts only, unless its response limits are
        # to be added case by case (a small one)
        "keep": not job.tolerance
        or bool(job.not_evaluated and len(job.values) <= FULL_CHECK_MAX),
    }
    try:
        if scheduler is not None or workers is not None:
            from eli_vib.analysis.distributed import client, evaluate_on

            if workers is not None and workers < 1:
                raise UsageError("--workers must be at least 1")
            try:
                with client(scheduler, workers) as c:
                    result = evaluate_on(c, job.base, job.params, job.values, **run)
            except ImportError as exc:
                raise UsageError(str(exc)) from None
            except OSError as exc:  # no scheduler there
                raise UsageError(f"--scheduler {scheduler}: {exc}") from None
        else:
            result = evaluate(job.base, job.params, job.values, **run)
    finally:
        bar.close()
    if job.not_evaluated and len(job.values) <= FULL_CHECK_MAX:
        # few cases: the response limits too, each with a full analysis
        design = to_design(job.inp)  # the file as read (standard input once)
        case = limits_case(design, job.limits)
        systems = [
            case_system(job.base, job.params, row) if ok else None
            for row, ok in zip(job.values, result.valid, strict=True)
        ]
        if job.limits.seismic is not None and case is None:
            job.not_evaluated = ("seismic (the platform has no seismic: section)",)
            job.limits = replace(job.limits, seismic=None)
        else:
            job.not_evaluated = ()
        try:
            names, passed_full, margin_full = full_checks(
                systems, job.limits, design.damping, case
            )
        except ValueError as exc:  # a mode outside a seismic spectrum table
            raise UsageError(str(exc)) from None
        add_checks(result, names, passed_full, margin_full)
    if job.not_evaluated:
        text = (
            f"not evaluated in a study of more than {FULL_CHECK_MAX:,} cases (they "
            f"need a full analysis per design; use eli-vib check): "
            f"{', '.join(job.not_evaluated)}"
        )
        _warn(f"warning: {text}")
        result.not_evaluated = list(job.not_evaluated)
    if result.invalid:
        first = result.invalid[0]
        row = result.values[first.case]
        values = ", ".join(
            f"{name} = {x:g}"
            for name, x in zip(column_names(job.params), row, strict=True)
        )
        count = int((~result.valid).sum())
        many = "such cases" if count > 1 else "such case"
        if on_invalid == "stop":
            raise UsageError(
                f"case {first.case + 1} ({values}) makes no platform: {first.reason} "
                f"({count:,} {many}; --on-invalid skip leaves them out)"
            )
        _warn(
            f"warning: {count:,} invalid case{'s' if count > 1 else ''} skipped; "
            f"the first: case {first.case + 1} ({values}): {first.reason}"
        )
    source = job.inp.source
    title = job.inp.platform.name or Path(source).stem
    if plot_file is not None:
        from eli_vib.report.plot import plot_study

        _draw(
            plot_file,
            lambda tmp: plot_study(
                tmp, result, job.limits, title, histogram=job.tolerance
            ),
        )
    writers: dict[str, Callable[[], str]]
    if job.tolerance:
        summary = summarise(result)
        sampling, seed = options["sampling"], options["seed"]
        writers = {
            "json": lambda: to_json(
                report.tolerance_payload(result, summary, source, sampling, seed)
            ),
            "csv": lambda: report.grid_csv(result),
            "table": lambda: report.tolerance_table(
                result, summary, source, title, color=False if output else None
            ),
        }
    else:
        writers = {
            "json": lambda: to_json(report.grid_payload(result, source)),
            "csv": lambda: report.grid_csv(result),
            "table": lambda: report.grid_table(
                result, source, title, color=False if output else None
            ),
        }
    write_output(writers[fmt](), output, inputs)


@cli.command()
@platform_argument
@click.option(
    "--limits",
    "limits_file",
    type=click.Path(dir_okay=False),
    help="The limits to meet (default: the platform's limits:).",
)
@click.option(
    "--free",
    "free",
    multiple=True,
    required=True,
    metavar="PATH=LO:HI",
    help="A number of the platform file to choose inside [LO, HI] (repeatable).",
)
@click.option(
    "--seed", type=int, default=0, show_default=True, help="Seed of the search."
)
@click.option(
    "--output",
    "-o",
    "tuned_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="Write the platform file with only the tuned numbers changed (comments, "
    "order and layout kept).",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "json"]),
    default="table",
    show_default=True,
    help="Output format (on stdout).",
)
def tune(
    platform: str | None,
    limits_file: str | None,
    free: tuple[str, ...],
    seed: int,
    tuned_file: str | None,
    fmt: str,
) -> None:
    """Values of PLATFORM's numbers that pass every check with the largest margin.

    Differential evolution (seeded, reproducible) over the --free bounds on
    the worst-case margin of the frequency, mode, avoid, separation,
    decoupling and static checks; every check of the limits is then run on
    the tuned design. Exit 1 when no values inside the bounds pass.
    """
    from eli_vib.analysis.modal import analyse
    from eli_vib.analysis.study import case_system
    from eli_vib.analysis.tune import INVALID
    from eli_vib.analysis.tune import tune as run_tune
    from eli_vib.checks import run_checks
    from eli_vib.checks.batch import make_verdicts, needs_shapes, unsupported
    from eli_vib.config.build import read_platform, to_design
    from eli_vib.config.limits import read_limits
    from eli_vib.config.seismic import limits_case
    from eli_vib.config.study import (
        check_overlap,
        parse_free,
        rewrite,
        screen,
        study_base,
    )
    from eli_vib.report import study as report
    from eli_vib.report.common import LateProgress, to_json

    inp = read_platform(platform, full=True, note=_warn)
    design = to_design(inp)  # the file as read (standard input once)
    base = study_base(inp)
    parsed = [parse_free(inp, text) for text in free]
    params = [p for p, _, _ in parsed]
    check_overlap(params, "--free")
    if tuned_file is not None:  # refuse an unwritable number before the search
        rewrite(inp, params, [p.base[0] for p in params])
    bounds = [(lo, hi) for _, lo, hi in parsed]
    if limits_file is None and inp.platform.limits is None:
        raise UsageError("no limits to meet: give --limits FILE or a limits: section")
    limits, spectra = read_limits(
        inp, base.system, limits_file, excitations=design.excitations
    )
    inputs = (platform, limits_file, *spectra)
    guard_output(tuned_file, inputs)
    skipped = unsupported(limits)
    if skipped:
        _warn(
            "warning: the search uses the frequency and static checks; "
            f"{', '.join(skipped)} are checked on the tuned design only"
        )
    case = limits_case(design, limits)
    bar = LateProgress("tuning (generations)")
    try:
        found = run_tune(
            base,
            params,
            bounds,
            make_verdicts(limits, base.system.support_names),
            needs_shapes=needs_shapes(limits),
            screen=screen,
            seed=seed,
            progress=bar,
        )
    finally:
        bar.close()
    if found.worst_margin <= -INVALID:
        raise UsageError(
            "no values inside the --free bounds make a platform (a negative "
            "stiffness or mass, an impossible inertia): narrow the bounds"
        )
    # the numbers as --output writes them (six digits): the design checked
    # is then exactly the file written
    chosen = [float(f"{v:.6g}") for v in found.values]
    tuned = case_system(base, params, chosen)
    try:
        before = run_checks(analyse(base.system, design.damping), limits, case)
        after = run_checks(analyse(tuned, design.damping), limits, case)
    except ValueError as exc:  # a mode outside a seismic spectrum table
        raise UsageError(str(exc)) from None
    payload = report.tune_payload(
        params,
        [p.base for p in params],
        chosen,
        bounds,
        before,
        after,
        inp.source,
        found.evaluations,
    )
    title = inp.platform.name or Path(inp.source).stem
    text = (
        to_json(payload)
        if fmt == "json"
        else report.tune_table(payload, title, color=None)
    )
    write_output(text, None, inputs)
    if tuned_file is not None:
        write_output(rewrite(inp, params, chosen), tuned_file, inputs)
    if not payload["passed"]:
        failing = [c for c in after if not c.passed]
        worst = min(failing, key=lambda c: -1e300 if c.margin is None else c.margin)
        raise CheckFailed(
            f"no values inside the bounds meet every check; {worst.name} cannot be "
            f"met (best: {worst.detail})"
        )


@cli.command()
@click.argument("record", type=click.Path(dir_okay=False))
@click.option(
    "--damping",
    default="0.05",
    show_default=True,
    help="Damping ratios, comma-separated (0.02,0.05 or 2%,5%).",
)
@click.option(
    "--periods",
    default="0.02:10:200",
    show_default=True,
    help="START:STOP:N (N log-spaced periods) or a comma-separated list [s].",
)
@click.option(
    "--units",
    type=click.Choice(["g", "m/s2"]),
    default=None,
    help="Unit of the record's values (a PEER .AT2 file says g itself; a CSV "
    "whose header does not say is read as m/s2, with a warning).",
)
@click.option(
    "--resample",
    default=None,
    metavar="auto|DT",
    help="Interpolate a CSV with uneven time steps onto its median step (auto) "
    "or onto DT [s].",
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
@click.option("--all", "all_rows", is_flag=True, help="Show every period in the table.")
@click.option(
    "--plot",
    "plot_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="Draw PSA and SD to FILE.png or FILE.svg (needs eli-vib[plot]).",
)
def spectrum(
    record: str,
    damping: str,
    periods: str,
    units: str | None,
    resample: str | None,
    fmt: str,
    output: str | None,
    all_rows: bool,
    plot_file: str | None,
) -> None:
    """Elastic response spectrum (SD, PSV, PSA) of a ground-acceleration RECORD.

    RECORD is a PEER NGA .AT2 file (values in g) or a CSV of time [s] and
    acceleration; each oscillator's response is exact for the record's
    piecewise-linear acceleration.
    """
    from eli_vib.analysis.spectrum import spectrum as run_spectrum
    from eli_vib.config.records import parse_damping, parse_periods, read_record
    from eli_vib.report import spectrum as report
    from eli_vib.report.common import to_json

    if plot_file is not None and not plot_file.lower().endswith((".png", ".svg")):
        raise UsageError(f"--plot {plot_file}: the file name must end in .png or .svg")
    step: bool | float = False
    if resample is not None:
        step = True if resample == "auto" else _positive(resample, "--resample")
    zetas, grid = parse_damping(damping), parse_periods(periods)
    rec = read_record(record, units=units, resample=step)
    result = run_spectrum(rec, grid, zetas)
    if rec.units_assumed:
        result.warnings.insert(
            0,
            f"{record}: the file does not say its unit: read in m/s2 (peak "
            f"{float(abs(rec.acceleration_m_s2).max()):.4g} m/s2); give --units g "
            "if the values are in g",
        )
    _warnings(result.warnings)
    source = record if record != "-" else "<stdin>"
    guard_output(output, (record,))
    guard_output(plot_file, (record,), "--plot")
    if plot_file is not None:
        from eli_vib.report.plot import plot_spectrum

        s = result.spectrum
        _draw(
            plot_file,
            lambda tmp: plot_spectrum(
                tmp, s.periods_s, s.damping, s.psa_g, s.sd_m, result.name or source
            ),
        )
    color = False if output else None
    writers: dict[str, Callable[[], str]] = {
        "json": lambda: to_json(report.spectrum_payload(result, source)),
        "csv": lambda: report.spectrum_csv(result),
        "table": lambda: report.spectrum_table(
            result, source, color=color, all_rows=all_rows
        ),
    }
    write_output(writers[fmt](), output, (record,))


def _positive(text: str, option: str) -> float:
    """A positive finite number given to ``option``."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (value > 0 and value < float("inf")):
        raise UsageError(f"{option} {text}: not auto or a positive time step [s]")
    return value


@cli.command()
def example() -> None:
    """Print the built-in example platform YAML (a starting point)."""
    from eli_vib.config.build import example_text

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
    from eli_vib.config.schema import json_schema

    sys.stdout.write(json.dumps(json_schema(limits_file), indent=2) + "\n")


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


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
