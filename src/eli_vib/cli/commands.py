"""The commands: parse the flags, call one API function, pick the writer."""

from __future__ import annotations

import json
import sys
from typing import Any

import click

from eli_vib import DOF_NAMES, __version__
from eli_vib.cli.options import (
    check_plot,
    color,
    draw,
    fmt_option,
    guards,
    max_output_option,
    note,
    output_option,
    platform_argument,
    plot_option,
    same_file,
    seed_option,
    write,
)
from eli_vib.errors import CheckFailed, UsageError
from eli_vib.files import write_output

# The library is imported inside the commands that need it: `--help`,
# `--version`, `example` and `schema` stay fast and never load the solver.


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="eli-vib")
def cli() -> None:
    """Vibration design checks for a rigid platform on elastic supports.

    From a short YAML description (SI units throughout): the six rigid-body
    modes, the harmonic response, pass/fail checks against limits and
    vibration criteria, time histories, response spectra, the design-code
    seismic analysis, parameter and tolerance studies and tuning. Each
    command has its own --help.
    """


@cli.command()
@platform_argument
@fmt_option("table", "json")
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
    from eli_vib.api import modal as api
    from eli_vib.report import modal as report
    from eli_vib.report.common import to_json

    run = api(platform, sensitivity=sensitivity, note=note)
    r, source, sens = run.result, run.source, run.sensitivity
    if fmt == "json":
        payload = report.modal_payload(r, source)
        if sens is not None:
            payload["sensitivity"] = report.sensitivity_payload(sens)
        text = to_json(payload)
    else:
        text = report.modal_table(
            r, source, matrices=matrices, color=color(output), all_rows=all_rows
        )
        if sens is not None:
            text += report.sensitivity_table(r, sens, color=color(output))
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
@fmt_option("table", "json", "csv")
@output_option
@click.option(
    "--supports",
    "with_supports",
    is_flag=True,
    help="Put each support's stroke and force (own axes) into the JSON.",
)
@max_output_option
@plot_option("Draw amplitude and phase")
def sweep(
    platform: str | None,
    fmt: str,
    output: str | None,
    plot_file: str | None,
    with_supports: bool,
    **options: Any,
) -> None:
    """Forced and ground-borne harmonic response of PLATFORM over frequency.

    Give one of --torque, --force or --base, or list combined loads under
    `excitations:` in the YAML. Without PLATFORM, uses ./eli-vib.yaml, else
    the built-in example.
    """
    from eli_vib.api import sweep as api
    from eli_vib.report import sweep as report
    from eli_vib.report.common import to_json

    check_plot(plot_file)
    guard = guards((output, "--output"), (plot_file, "--plot"))
    run = api(
        platform, supports=with_supports, fmt=fmt, guard=guard, note=note, **options
    )
    draw(plot_file, run)
    r, source = run.result, run.source
    writers = {
        "json": lambda: to_json(
            report.sweep_payload(r, source, supports=with_supports)
        ),
        "csv": lambda: report.sweep_csv(r),
        "table": lambda: report.sweep_table(
            r, source, run.design.system.name, color=color(output)
        ),
    }
    write(writers, fmt, output, run)


@cli.command()
@click.argument("platforms", nargs=-1, type=click.Path(dir_okay=True))
@click.option(
    "--limits",
    "limits_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="YAML file of limits (instead of each platform's 'limits:').",
)
@fmt_option("table", "json", "junit")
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
    from eli_vib.api import check as api

    run = api(list(platforms), limits=limits_file, note=note)
    _write_check(run, fmt, output, junit_file, all_rows)
    if run.error is not None:
        raise run.error
    if not run.passed:
        raise CheckFailed(run.verdict)


def _write_check(
    run: Any, fmt: str, output: str | None, junit_file: str | None, all_rows: bool
) -> None:
    """Write the outputs of ``check`` (one file: the one-file documents)."""
    from eli_vib.report import check as report
    from eli_vib.report.common import to_json

    reports, inputs = run.reports, run.inputs
    if same_file(output, junit_file):
        raise UsageError(f"--output and --junit are the same file ({output})")
    junit = report.junit_files_xml
    one = reports[0] if len(reports) == 1 else None
    if one is not None and one.results is None:  # bad input: only JUnit says so
        if junit_file is not None:
            try:  # the input error is the message; a refused report is not
                write_output(junit(reports), junit_file, inputs, "--junit")
            except UsageError:
                pass
        return
    writers = {
        "json": lambda: to_json(
            report.files_payload(reports)
            if one is None
            else report.check_payload(one.results, one.source, one.warnings)
        ),
        "junit": lambda: junit(reports),
        "table": lambda: (
            report.files_table(reports, color=color(output), all_rows=all_rows)
            if one is None
            else report.check_table(
                one.results,
                one.title,
                one.source,
                color=color(output),
                all_rows=all_rows,
            )
        ),
    }
    guards((junit_file, "--junit"), (output, "--output"))(inputs)
    write(writers, fmt, output, run)
    if junit_file is not None:
        write_output(junit(reports), junit_file, inputs, "--junit")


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
@click.option(
    "--pulse-duration", "pulse_duration_s", type=float, help="Length of the pulse [s]."
)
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
    "duration_s",
    type=float,
    help="Length of the run [s]  [default: the record plus five periods of the "
    "slowest mode].",
)
@click.option(
    "--dt",
    "dt_s",
    type=float,
    help="Time step [s]  [default: the record's, else 1/20 of the shortest period].",
)
@fmt_option("table", "json", "csv", help="Output format (csv: one column per series).")
@click.option(
    "--history", is_flag=True, help="Put every time history in the JSON (large)."
)
@output_option
@max_output_option
@plot_option("Draw the six DOF's relative displacement")
def simulate(
    platform: str | None,
    fmt: str,
    history: bool,
    output: str | None,
    plot_file: str | None,
    max_output: str,
    **options: Any,
) -> None:
    """Response of PLATFORM in time: ground records, pulses, free vibration.

    Exact for the linear model with piecewise-linear inputs (modal and
    complex-mode recursions). Peaks, their times and RMS of every DOF, named
    point and support (stroke and force). Without PLATFORM, uses
    ./eli-vib.yaml, else the built-in example.
    """
    from eli_vib.api import simulate as api
    from eli_vib.report import simulate as report
    from eli_vib.report.common import to_json

    check_plot(plot_file)
    run = api(
        platform,
        history=history or fmt == "csv" or plot_file is not None,
        max_output=max_output,
        fmt=fmt if history or fmt == "csv" else "table",  # what holds histories
        progress=True,
        guard=guards((output, "--output"), (plot_file, "--plot")),
        note=note,
        **options,
    )
    draw(plot_file, run)
    r, source = run.result, run.source
    writers = {
        "json": lambda: to_json(report.simulate_payload(r, source, history=history)),
        "csv": lambda: report.simulate_csv(r),
        "table": lambda: report.simulate_table(
            r, source, run.design.title, color=color(output)
        ),
    }
    write(writers, fmt, output, run)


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
@click.option(
    "--tb", "tb_s", type=float, help="Corner period TB [s] instead of the code's."
)
@click.option(
    "--tc", "tc_s", type=float, help="Corner period TC [s] (P100: 0.7, 1.0 or 1.6)."
)
@click.option(
    "--td", "td_s", type=float, help="Corner period TD [s] instead of the code's."
)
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
@fmt_option("table", "json", "csv")
@output_option
def seismic(platform: str | None, fmt: str, output: str | None, **options: Any) -> None:
    """Design-code response-spectrum analysis of PLATFORM.

    Per mode: period, damping, participation, effective mass and spectral
    value; combined peaks (SRSS or CQC, directions by SRSS or 100-30) of every
    DOF, named point and support (stroke and force), and the base shear.
    Without PLATFORM, uses ./eli-vib.yaml, else the built-in example.
    """
    from eli_vib.api import seismic as api
    from eli_vib.report import seismic as report
    from eli_vib.report.common import to_json

    kind = options.pop("spectrum_type")
    run = api(
        platform,
        spectrum_type=None if kind is None else int(kind),
        guard=guards((output, "--output")),
        note=note,
        **options,
    )
    r, source = run.result, run.source
    writers = {
        "json": lambda: to_json(report.seismic_payload(r, source)),
        "csv": lambda: report.seismic_csv(r),
        "table": lambda: report.seismic_table(
            r, source, run.design.title, color=color(output)
        ),
    }
    write(writers, fmt, output, run)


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
@seed_option
@click.option(
    "--sampling",
    type=click.Choice(["sobol", "lhs", "random"]),
    default="sobol",
    show_default=True,
    help="Sobol (scrambled), Latin hypercube or plain random samples.",
)
@click.option(
    "--limits",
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
@fmt_option(
    "table",
    "json",
    "csv",
    help="Output format (csv: one row per case of a --vary study).",
)
@output_option
@max_output_option
@plot_option(
    "Frequencies against one parameter, the pass/fail map of two, or the "
    "histograms of a tolerance study,"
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
    **options: Any,
) -> None:
    """Parameter grids and tolerance studies of PLATFORM, many designs at once.

    Every case gets its six natural frequencies and, with limits, its verdict
    and its worst margin (frequency, mode, avoid, separation, decoupling and
    static checks; up to 1,000 cases, the response, support force and
    seismic checks too). Without PLATFORM, uses ./eli-vib.yaml, else the
    built-in example.
    """
    from eli_vib.api import study as api
    from eli_vib.report import study as report
    from eli_vib.report.common import to_json

    check_plot(plot_file)
    guard = guards((output, "--output"), (plot_file, "--plot"))
    run = api(platform, fmt=fmt, progress=True, guard=guard, note=note, **options)
    draw(plot_file, run)
    r, s, source, c = run.result, run.summary, run.source, color(output)
    writers = {
        "json": lambda: to_json(report.grid_payload(r, source)),
        "csv": lambda: report.grid_csv(r),
        "table": lambda: report.grid_table(r, source, run.title, color=c),
    }
    if s is not None:
        writers["json"] = lambda: to_json(
            report.tolerance_payload(r, s, source, run.sampling, run.seed)
        )
        writers["table"] = lambda: report.tolerance_table(
            r, s, source, run.title, color=c
        )
    write(writers, fmt, output, run)


@cli.command()
@platform_argument
@click.option(
    "--limits",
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
    "--seed",
    type=click.IntRange(0, 2**32 - 1),
    default=0,
    show_default=True,
    help="Seed of the search.",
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
@fmt_option("table", "json", help="Output format (on stdout).")
def tune(
    platform: str | None, tuned_file: str | None, fmt: str, **options: Any
) -> None:
    """Values of PLATFORM's numbers that pass every check with the largest margin.

    Differential evolution (seeded, reproducible) over the --free bounds on
    the worst-case margin of the frequency, mode, avoid, separation,
    decoupling and static checks; every check of the limits is then run on
    the tuned design. Exit 1 when no values inside the bounds pass.
    """
    from eli_vib.api import tune as api
    from eli_vib.report import study as report
    from eli_vib.report.common import to_json

    guard = guards((tuned_file, "--output"))
    run = api(
        platform,
        rewrite_check=tuned_file is not None,
        progress=True,
        guard=guard,
        note=note,
        **options,
    )
    if fmt == "json":
        text = to_json(run.payload)
    else:
        text = report.tune_table(run.payload, run.title, color=None)
    write_output(text, None, run.inputs)
    if tuned_file is not None:
        write_output(run.rewritten(), tuned_file, run.inputs)
    if not run.passed:
        raise CheckFailed(run.verdict)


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
@fmt_option("table", "json", "csv")
@output_option
@click.option("--all", "all_rows", is_flag=True, help="Show every period in the table.")
@plot_option("Draw PSA and SD")
def spectrum(
    record: str,
    fmt: str,
    output: str | None,
    all_rows: bool,
    plot_file: str | None,
    **options: Any,
) -> None:
    """Elastic response spectrum (SD, PSV, PSA) of a ground-acceleration RECORD.

    RECORD is a PEER NGA .AT2 file (values in g) or a CSV of time [s] and
    acceleration; each oscillator's response is exact for the record's
    piecewise-linear acceleration.
    """
    from eli_vib.api import spectrum as api
    from eli_vib.report import spectrum as report
    from eli_vib.report.common import to_json

    check_plot(plot_file)
    run = api(record, note=note, **options)
    guards((output, "--output"), (plot_file, "--plot"))(run.inputs)
    draw(plot_file, run)
    r, source = run.result, run.source
    writers = {
        "json": lambda: to_json(report.spectrum_payload(r, source)),
        "csv": lambda: report.spectrum_csv(r),
        "table": lambda: report.spectrum_table(
            r, source, color=color(output), all_rows=all_rows
        ),
    }
    write(writers, fmt, output, run)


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
