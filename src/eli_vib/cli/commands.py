"""The commands: parse the flags, call one API function, write its result.

Each command's options are one table, laid out by hand. ``eli_vib.api`` loads
a command's library on first use: ``--help``, ``example``, ``schema`` stay fast.
"""

from __future__ import annotations

import json
import sys
from contextlib import suppress
from pathlib import Path
from typing import Any

import click

from eli_vib import DOF_NAMES, __version__, api
from eli_vib.cli.options import (
    FILE,
    SEED,
    UNITS,
    draw,
    fmt_option,
    guards,
    max_output_option,
    note,
    opt,
    output_option,
    params,
    platform_argument,
    plot_option,
    write,
)
from eli_vib.errors import CheckFailed, UsageError
from eli_vib.files import write_output

# The options of each command, in the order --help lists them.
# fmt: off
CSV = ("table", "json", "csv")  # the formats of most commands
MODAL = (
    platform_argument, fmt_option("table", "json"), output_option,
    opt("--matrices", is_flag=True,
        help="Also show the mass and stiffness matrices (and damping, if any)."),
    opt("--all", "all_rows", is_flag=True,
        help="Show every row of long tables (by default the first and last 10)."),
    opt("--sensitivity", is_flag=True,
        help="Also the analytic derivative of each frequency with respect to every "
        "numeric input, and its elasticity (p/f) df/dp."),
)

SWEEP = (
    platform_argument,
    opt("--torque", type=click.Choice(["Mx", "My", "Mz"]),
        help="Harmonic torque on the body."),
    opt("--force", type=click.Choice(["Fx", "Fy", "Fz"]),
        help="Harmonic force (at the CM unless --at)."),
    opt("--at", "at", metavar="x,y,z|POINT",
        help="Where --force acts: x,y,z from the CM [m] or a point name."),
    opt("--base", type=click.Choice(list(DOF_NAMES)),
        help="Harmonic motion of the floor under all supports."),
    opt("--base-input", type=click.Choice(["displacement", "velocity", "acceleration"]),
        default=None,
        help="What --amplitude of --base gives  [default: displacement]."),
    opt("--amplitude", type=float, default=1.0, show_default=True,
        help="Amplitude in SI (N, N m, m, m/s, m/s^2, rad); 1 gives receptance "
        "or transmissibility."),
    opt("--from", "f_from_hz", type=float, default=0.1, show_default=True,
        help="Lowest frequency [Hz]."),
    opt("--to", "f_to_hz", type=float, default=100.0, show_default=True,
        help="Highest frequency [Hz]."),
    opt("--points", type=int, default=1000, show_default=True,
        help="Grid points (natural frequencies are added)."),
    opt("--log/--linear", default=True, show_default=True,
        help="Logarithmic or linear frequency grid."),
    fmt_option(*CSV), output_option,
    opt("--supports", is_flag=True,
        help="Put each support's stroke and force (own axes) into the JSON."),
    max_output_option, plot_option("Draw amplitude and phase"),
)

CHECK = (
    click.argument("platforms", nargs=-1, type=click.Path()),
    opt("--limits", type=FILE, default=None,
        help="YAML file of limits (instead of each platform's 'limits:')."),
    fmt_option("table", "json", "junit"), output_option,
    opt("--junit", "junit_file", type=FILE, default=None,
        help="Also write a JUnit XML report to FILE (for CI)."),
    opt("--all", "all_rows", is_flag=True,
        help="Show every check in the table (by default long lists are summarised)."),
)

SIMULATE = (
    platform_argument,
    opt("--ground", "grounds", multiple=True, type=FILE, metavar="RECORD",
        help="Floor acceleration record (.AT2 or CSV); repeat for several axes."),
    opt("--ground-axis", "axes", multiple=True, type=click.Choice(list(DOF_NAMES)),
        help="Axis of each --ground, in order  [default: X]."),
    opt("--scale", "scales", multiple=True, type=float,
        help="Factor of each --ground."),
    opt("--units", type=UNITS, default=None,
        help="Unit of the records' values (a PEER .AT2 file says g itself)."),
    opt("--pulse", type=click.Choice(["half-sine", "rectangular", "triangular"]),
        help="A force or torque pulse (with --force, --amplitude, --pulse-duration)."),
    opt("--force", type=click.Choice(["Fx", "Fy", "Fz", "Mx", "My", "Mz"]),
        help="What the pulse is."),
    opt("--at", metavar="x,y,z|POINT", help="Where a pulse force acts."),
    opt("--amplitude", type=float, default=1.0, show_default=True, help="[N or N m]."),
    opt("--pulse-duration", "pulse_duration_s", type=float,
        help="Length of the pulse [s]."),
    opt("--initial", multiple=True, metavar="DOF=VALUE",
        help="Initial displacement about static equilibrium [m, rad] (repeatable)."),
    opt("--initial-velocity", multiple=True, metavar="DOF=VALUE",
        help="Initial velocity [m/s, rad/s] (repeatable)."),
    opt("--duration", "duration_s", type=float, help="Length of the run [s]  "
        "[default: the record plus five periods of the slowest mode]."),
    opt("--dt", "dt_s", type=float, help="Time step [s]  [default: the record's, "
        "else 1/20 of the shortest period]."),
    fmt_option(*CSV, help="Output format (csv: one column per series)."),
    opt("--history", is_flag=True, help="Put every time history in the JSON (large)."),
    output_option, max_output_option,
    plot_option("Draw the six DOF's relative displacement"),
)

SEISMIC = (
    platform_argument,
    opt("--code",
        type=click.Choice(["EC8", "P100", "CSV", "record"], case_sensitive=False),
        help="Design spectrum: EN 1998-1, P100-1/2013, a CSV table (period, Sa) or "
        "the response spectrum of a ground record (with --spectrum-file)  "
        "[default: the file's seismic: section, else EC8]."),
    opt("--type", "spectrum_type", type=click.Choice(["1", "2"]),
        help="EC8 spectrum type."),
    opt("--ground", type=click.Choice(list("ABCDE")), help="EC8 ground type."),
    opt("--ag", metavar="ACC",
        help="Design ground acceleration on type A ground: m/s^2 (2.94) or g (0.3g)."),
    opt("--importance", type=float, help="Importance factor gamma_I [-]."),
    opt("--soil-factor", type=float, help="Soil factor S instead of the code's."),
    opt("--tb", "tb_s", type=float, help="Corner period TB [s] instead of the code's."),
    opt("--tc", "tc_s", type=float,
        help="Corner period TC [s] (P100: 0.7, 1.0 or 1.6)."),
    opt("--td", "td_s", type=float, help="Corner period TD [s] instead of the code's."),
    opt("--spectrum-file", type=FILE,
        help="The CSV spectrum (--code CSV) or the ground record (--code record)."),
    opt("--units", type=UNITS, default=None,
        help="Unit of the file's accelerations when its header does not say."),
    opt("--direction", "directions", multiple=True, type=click.Choice(["X", "Y", "Z"]),
        help="A loaded direction (repeatable)  [default: X, Y, Z]."),
    opt("--combination", type=click.Choice(["SRSS", "CQC"], case_sensitive=False),
        help="Modal combination  [default: CQC]."),
    opt("--directional", type=click.Choice(["SRSS", "100-30"], case_sensitive=False),
        help="Combination of the directions  [default: SRSS]."),
    opt("--damping", type=float,
        help="Damping ratio of every mode for the spectra  [default: the platform's, "
        "else 0.05]."),
    fmt_option(*CSV), output_option,
)

STUDY = (
    platform_argument,
    opt("--vary", multiple=True, metavar="PATH=START:STOP:N",
        help="Vary a number of the platform file (up to three: a full grid), e.g. "
        "supports[*].stiffness.z=1e5:3e5:21."),
    opt("--log", is_flag=True, help="Log-spaced --vary values."),
    opt("--tolerance", "tolerances", multiple=True,
        metavar="PATH=±10%|normal:5%|normal:SIGMA",
        help="Sample a number within its tolerance (repeatable); [*] samples each "
        "support on its own."),
    opt("--samples", type=int, default=10_000, show_default=True,
        help="Tolerance samples."),
    opt("--seed", type=SEED, default=0, show_default=True,
        help="Seed of the sampling (the same seed, the same samples)."),
    opt("--sampling", type=click.Choice(["sobol", "lhs", "random"]), default="sobol",
        show_default=True,
        help="Sobol (scrambled), Latin hypercube or plain random samples."),
    opt("--limits", type=FILE,
        help="Limits each case is checked against (default: the platform's limits:)."),
    opt("--on-invalid", type=click.Choice(["stop", "skip"]), default="stop",
        show_default=True, help="A case whose values make no platform (a negative "
        "stiffness): stop (exit 2) or skip it."),
    opt("--force", is_flag=True, help="Allow more than 10,000,000 cases."),
    fmt_option(*CSV, help="Output format (csv: one row per case of a --vary study)."),
    output_option, max_output_option,
    plot_option("Frequencies against one parameter, the pass/fail map of two, or the "
                "histograms of a tolerance study,"),
    opt("--scheduler", metavar="tcp://HOST:PORT",
        help="Run the chunks on a Dask cluster (needs eli-vib[dask])."),
    opt("--workers", type=int,
        help="Start a local Dask cluster of N workers (eli-vib[dask])."),
)

TUNE = (
    platform_argument,
    opt("--limits", type=FILE,
        help="The limits to meet (default: the platform's limits:)."),
    opt("--free", "free", multiple=True, required=True, metavar="PATH=LO:HI",
        help="A number of the platform file to choose inside [LO, HI] (repeatable)."),
    opt("--seed", type=SEED, default=0, show_default=True, help="Seed of the search."),
    opt("--output", "-o", "tuned_file", type=FILE, default=None,
        help="Write the platform file with only the tuned numbers changed (comments, "
        "order and layout kept)."),
    fmt_option("table", "json", help="Output format (on stdout)."),
)

SPECTRUM = (
    click.argument("record", type=FILE),
    opt("--damping", default="0.05", show_default=True,
        help="Damping ratios, comma-separated (0.02,0.05 or 2%,5%)."),
    opt("--periods", default="0.02:10:200", show_default=True,
        help="START:STOP:N (N log-spaced periods) or a comma-separated list [s]."),
    opt("--units", type=UNITS, default=None,
        help="Unit of the record's values (a PEER .AT2 file says g itself; a CSV "
        "whose header does not say is read as m/s2, with a warning)."),
    opt("--resample", default=None, metavar="auto|DT",
        help="Interpolate a CSV with uneven time steps onto its median step (auto) "
        "or onto DT [s]."),
    fmt_option(*CSV), output_option,
    opt("--all", "all_rows", is_flag=True, help="Show every period in the table."),
    plot_option("Draw PSA and SD"),
)
# fmt: on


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


@cli.command(short_help="The six natural frequencies and mode shapes.")
@params(*MODAL)
def modal(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Natural frequencies and mode shapes of PLATFORM (a YAML file).

    Without PLATFORM, uses ./eli-vib.yaml, else the built-in example.
    """
    run = api.modal(platform, sensitivity=kw.pop("sensitivity"), note=note)
    write(run, fmt, output, table=kw)


@cli.command(short_help="Harmonic response over frequency (forced, ground-borne).")
@params(*SWEEP)
def sweep(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Forced and ground-borne harmonic response of PLATFORM over frequency.

    Give one of --torque, --force or --base, or list combined loads under
    `excitations:` in the YAML. Without PLATFORM, uses ./eli-vib.yaml, else
    the built-in example.
    """
    plot = kw.pop("plot_file")
    run = api.sweep(platform, fmt=fmt, guard=guards(output, plot), note=note, **kw)
    draw(plot, run)
    write(run, fmt, output)


@cli.command(short_help="Pass/fail against frequency limits and vibration criteria.")
@params(*CHECK)
def check(platforms: tuple[str, ...], limits: str | None, **kw: Any) -> None:
    """Check PLATFORMS against frequency limits and vibration criteria.

    Exit code 0 when every check of every file passes, 1 when any fails, 2
    when any file is bad input (the others are still checked and reported).
    Without PLATFORMS, uses ./eli-vib.yaml; never the built-in example.
    """
    run = api.check(list(platforms), limits=limits, note=note)
    _write_check(run, **kw)
    if not run.passed:  # bad input first (exit 2), else the verdict (exit 1)
        raise run.error or CheckFailed(run.verdict)


def _write_check(
    run: Any, fmt: str, output: str | None, junit_file: str | None, all_rows: bool
) -> None:
    """Write the outputs of ``check``; a bad single file: only its JUnit report."""
    if output and junit_file and Path(output).resolve() == Path(junit_file).resolve():
        raise UsageError(f"--output and --junit are the same file ({output})")
    if run.single is not None and run.single.results is None:
        if junit_file is not None:
            with suppress(UsageError):  # the input error is the message
                write_output(run.to_junit(), junit_file, run.inputs, "--junit")
        return
    guards(output, junit=junit_file)(run.inputs)
    write(run, fmt, output, table={"all_rows": all_rows})
    if junit_file is not None:
        write_output(run.to_junit(), junit_file, run.inputs, "--junit")


@cli.command(short_help="Response in time to ground records, pulses, initial motion.")
@params(*SIMULATE)
def simulate(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Response of PLATFORM in time: ground records, pulses, free vibration.

    Exact for the linear model with piecewise-linear inputs (modal and
    complex-mode recursions). Peaks, their times and RMS of every DOF, named
    point and support (stroke and force). Without PLATFORM, uses
    ./eli-vib.yaml, else the built-in example.
    """
    plot, history = kw.pop("plot_file"), kw.pop("history")
    big = history or fmt == "csv"  # an output that holds the histories
    kw.update(progress=True, guard=guards(output, plot), note=note)
    run = api.simulate(
        platform, history=big or plot is not None, fmt=fmt if big else "table", **kw
    )
    draw(plot, run)
    write(run, fmt, output, json={"history": history})


@cli.command(short_help="Design-code response-spectrum analysis (EC8, P100, ...).")
@params(*SEISMIC)
def seismic(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Design-code response-spectrum analysis of PLATFORM.

    Per mode: period, damping, participation, effective mass and spectral
    value; combined peaks (SRSS or CQC, directions by SRSS or 100-30) of every
    DOF, named point and support (stroke and force), and the base shear.
    Without PLATFORM, uses ./eli-vib.yaml, else the built-in example.
    """
    kind = kw.pop("spectrum_type")
    kw.update(spectrum_type=None if kind is None else int(kind))
    run = api.seismic(platform, guard=guards(output), note=note, **kw)
    write(run, fmt, output)


@cli.command(short_help="Parameter grids and tolerance studies, many designs at once.")
@params(*STUDY)
def study(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Parameter grids and tolerance studies of PLATFORM, many designs at once.

    Every case: its frequencies, load factor and, with limits, verdict and
    worst margin (up to 1,000 cases every check; beyond, those on arrays;
    air springs, stiffness tables: up to 1,000, one design at a time).
    Without PLATFORM, uses ./eli-vib.yaml, else the built-in example.
    """
    plot = kw.pop("plot_file")
    kw.update(progress=True, guard=guards(output, plot), note=note)
    run = api.study(platform, fmt=fmt, **kw)
    draw(plot, run)
    write(run, fmt, output)


@cli.command(short_help="Values of chosen numbers that pass with the largest margin.")
@params(*TUNE)
def tune(platform: str | None, tuned_file: str | None, fmt: str, **kw: Any) -> None:
    """Values of PLATFORM's numbers that pass every check with the largest margin.

    Differential evolution (seeded, reproducible) over the --free bounds on
    the worst margin of the checks on arrays (air springs, stiffness tables:
    every check, one design at a time); every check is then run on the
    tuned design. Exit 1 when no values inside the bounds pass.
    """
    kw.update(progress=True, guard=guards(tuned_file), note=note)
    run = api.tune(platform, rewrite_check=tuned_file is not None, **kw)
    write(run, fmt, None)
    if tuned_file is not None:
        write_output(run.rewritten(), tuned_file, run.inputs)
    if not run.passed:
        raise CheckFailed(run.verdict)


@cli.command(short_help="Elastic response spectrum (SD, PSV, PSA) of a record.")
@params(*SPECTRUM)
def spectrum(record: str, fmt: str, output: str | None, **kw: Any) -> None:
    """Elastic response spectrum (SD, PSV, PSA) of a ground-acceleration RECORD.

    RECORD is a PEER NGA .AT2 file (values in g) or a CSV of time [s] and
    acceleration; each oscillator's response is exact for the record's
    piecewise-linear acceleration.
    """
    plot, all_rows = kw.pop("plot_file"), kw.pop("all_rows")
    run = api.spectrum(record, guard=guards(output, plot), note=note, **kw)
    draw(plot, run)
    write(run, fmt, output, table={"all_rows": all_rows})


@cli.command(short_help="Print the built-in example platform YAML.")
def example() -> None:
    """Print the built-in example platform YAML (a starting point)."""
    from eli_vib.config.build import example_text

    sys.stdout.write(example_text())


@cli.command(short_help="Print the JSON Schema of the platform YAML.")
@opt("--limits", "limits_file", is_flag=True,
     help="Schema of a separate --limits file instead of a platform file.")  # fmt: skip
def schema(limits_file: bool) -> None:
    """Print the JSON Schema of the platform YAML (for editors' language servers)."""
    from eli_vib.config.schema import json_schema

    sys.stdout.write(json.dumps(json_schema(limits_file), indent=2) + "\n")
