"""The commands: parse the flags, call one API function, write its result.

Each command's options are one table; ``eli_vib.api`` loads a command's library
on first use (``--help``, ``example``, ``schema`` stay fast).
"""

from __future__ import annotations

import json
import sys
from contextlib import suppress
from pathlib import Path
from typing import Any, ClassVar

import click

import eli_vib.cli.options as o  # the writing: o.write, o.draw, o.guards, o.note
from eli_vib import DOF_NAMES, __version__, api
from eli_vib.cli.options import (
    FILE,
    SEED,
    all_option,
    flag,
    fmt_option,
    limits_option,
    max_output_option,
    opt,
    output_option,
    platform_argument,
    plot_option,
    plot_what,
    shown,
    units_option,
)
from eli_vib.errors import CheckFailed, UsageError
from eli_vib.files import write_output

# The options of each command, in the order --help lists them.
# fmt: off
CSV = ("table", "json", "csv")  # the formats of most commands
MODAL = (
    platform_argument, fmt_option("table", "json"), output_option,
    flag("--matrices", help="Also the mass and stiffness (and damping) matrices."),
    all_option,
    flag("--sensitivity", help="Also the derivative df/dp of each frequency with "
         "respect to every numeric input, and its elasticity (p/f) df/dp."),
    plot_option("Draw each mode in three views (top, front, side)"),
)
SWEEP = (
    platform_argument,
    opt("--torque", type=click.Choice(["Mx", "My", "Mz"]), help="Harmonic torque."),
    opt("--force", type=click.Choice(["Fx", "Fy", "Fz"]), help="At the CM, or --at."),
    opt("--at", metavar="x,y,z|POINT", help="x,y,z from the CM [m] or a point name."),
    opt("--base", type=click.Choice(list(DOF_NAMES)), help="Harmonic floor motion."),
    opt("--base-input", type=click.Choice(["displacement", "velocity", "acceleration"]),
        help="What --amplitude of --base gives  [default: displacement]."),
    opt("--amplitude", type=float, default=1.0, show_default=True, help="Amplitude in "
        "SI (N, N m, m, m/s, m/s^2, rad); 1 gives receptance or transmissibility."),
    opt("--from", "f_from_hz", type=float,
        help="Lowest [Hz]  [default: 0.1, or an unbalance's lowest speed]."),
    opt("--to", "f_to_hz", type=float,
        help="Highest [Hz]  [default: 100, or an unbalance's highest speed]."),
    opt("--points", type=int, help="Grid points (plus f1..f6)  [default: 1000]."),
    opt("--at-hz", metavar="F1,F2", multiple=True,
        help="The response at these frequencies only [Hz]."),
    opt("--at-rpm", metavar="N1,N2", multiple=True, help="Or at these speeds [rpm]."),
    shown("--log/--linear", default=True, help="Logarithmic or linear grid."),
    fmt_option(*CSV), output_option,
    flag("--supports", help="Put each support's stroke and force into the JSON."),
    max_output_option, plot_option("Draw the response (translations, rotations)"),
    plot_what("dof", "points", "supports"),
    flag("--phase", help="--plot also draws the phase."),
)
CHECK = (
    click.argument("platforms", nargs=-1, type=click.Path()),
    limits_option("each platform's 'limits:'"),
    fmt_option("table", "json", "junit"), output_option,
    opt("--junit", "junit_file", type=FILE, help="Also a JUnit XML report (for CI)."),
    all_option,
    flag("--bands", help="Every response limit's band table (a failing one's always)."),
    plot_option("Draw each limit's chart (several platforms: FILE-<platform>.png)"),
)
SIMULATE = (
    platform_argument,
    opt("--ground", "grounds", multiple=True, type=FILE, metavar="RECORD",
        help="Floor acceleration record (.AT2 or CSV); repeat for several axes."),
    opt("--ground-axis", "axes", multiple=True, type=click.Choice(list(DOF_NAMES)),
        help="Axis of each --ground, in order  [default: X]."),
    opt("--scale", "scales", multiple=True, type=float, help="Each --ground's factor."),
    units_option,
    opt("--pulse", type=click.Choice(["half-sine", "rectangular", "triangular"]),
        help="A force or torque pulse (with --force, --amplitude, --pulse-duration)."),
    opt("--force", type=click.Choice(["Fx", "Fy", "Fz", "Mx", "My", "Mz"]),
        help="What the pulse is."),
    opt("--at", metavar="x,y,z|POINT", help="Where a pulse force acts."),
    opt("--amplitude", type=float, default=1.0, show_default=True, help="[N or N m]."),
    opt("--pulse-duration", "pulse_duration_s", type=float, help="Its length [s]."),
    opt("--initial", multiple=True, metavar="DOF=VALUE", help="Start offset [m, rad]."),
    opt("--initial-velocity", multiple=True, metavar="DOF=VALUE", help="[m/s, rad/s]."),
    opt("--duration", "duration_s", type=float, help="Length of the run [s]  "
        "[default: the record plus five periods of the slowest mode]."),
    opt("--dt", "dt_s", type=float, help="Time step [s]  [default: the record's, "
        "else 1/20 of the shortest period]."),
    fmt_option(*CSV, help="Output format (csv: one column per series)."),
    flag("--history", help="Put every time history in the JSON (large)."),
    output_option, max_output_option,
    plot_option("Draw the input records and the response (peaks marked)"),
    plot_what("dof", "supports"),
)
CODES = ["EC8", "P100", "CSV", "record"]  # seismic's; spectrum compares with EC8, P100
CODE = (  # the design spectrum's options: seismic's, and spectrum's to compare with
    opt("--type", "spectrum_type", type=click.Choice(["1", "2"]),
        callback=lambda _c, _p, v: v and int(v), help="EC8 spectrum type."),
    opt("--ground", type=click.Choice(list("ABCDE")), help="EC8 ground type."),
    opt("--ag", metavar="ACC",
        help="Design ground acceleration on type A ground: m/s^2 (2.94) or g (0.3g)."),
    opt("--importance", type=float, help="Importance factor gamma_I [-]."),
    opt("--soil-factor", type=float, help="Soil factor S instead of the code's."),
    opt("--tb", "tb_s", type=float, help="Corner period TB [s] instead of the code's."),
    opt("--tc", "tc_s", type=float, help="Corner period TC [s] (P100: 0.7, 1.0, 1.6)."),
    opt("--td", "td_s", type=float, help="Corner period TD [s] instead of the code's."),
)
SEISMIC = (
    platform_argument,
    opt("--code", type=click.Choice(CODES, case_sensitive=False),
        help="Design spectrum: EN 1998-1, P100-1/2013, a CSV table (period, Sa) or "
        "the response spectrum of a ground record (with --spectrum-file)  "
        "[default: the file's seismic: section, else EC8]."),
    *CODE,
    opt("--spectrum-file", type=FILE, help="The CSV table (--code CSV) or the record."),
    units_option,
    opt("--direction", "directions", multiple=True, type=click.Choice(["X", "Y", "Z"]),
        help="A loaded direction (repeatable)  [default: X, Y, Z]."),
    opt("--combination", type=click.Choice(["SRSS", "CQC"], case_sensitive=False),
        help="Modal combination  [default: CQC]."),
    opt("--directional", type=click.Choice(["SRSS", "100-30"], case_sensitive=False),
        help="Combination of the directions  [default: SRSS]."),
    opt("--damping", type=float, help="Damping ratio of every mode for the spectra  "
        "[default: the platform's, else 0.05]."),
    fmt_option(*CSV), output_option,
    plot_option("Draw the design spectra with the modes' periods"),
)
STUDY = (
    platform_argument,
    opt("--vary", multiple=True, metavar="PATH=START:STOP:N",
        help="Vary a number of the platform file (up to three: a full grid), e.g. "
        "supports[*].stiffness.z=1e5:3e5:21."),
    flag("--log", help="Log-spaced --vary values."),
    opt("--tolerance", "tolerances", multiple=True,
        metavar="PATH=±10%|normal:5%|normal:SIGMA",
        help="Sample a number in its tolerance (repeatable; [*]: each support alone)."),
    opt("--samples", type=int, default=10_000, show_default=True, help="Samples."),
    opt("--seed", type=SEED, default=0, show_default=True, help="Of the sampling."),
    opt("--sampling", type=click.Choice(["sobol", "lhs", "random"]), default="sobol",
        show_default=True, help="Sobol (scrambled), Latin hypercube or plain random."),
    limits_option("the platform's limits:", "Limits each case is checked against"),
    opt("--on-invalid", type=click.Choice(["stop", "skip"]), default="stop",
        show_default=True, help="A case that makes no platform: stop (exit 2), skip."),
    flag("--force", help="Allow more than 10,000,000 cases."),
    fmt_option(*CSV, help="Output format (csv: one row per case of a --vary study)."),
    output_option, max_output_option,
    plot_option("Frequencies, the pass/fail map or the histograms of the study"),
    flag("--per-index", "by_index", help="Statistics by mode index (modes untracked)."),
    opt("--scheduler", metavar="tcp://HOST:PORT", help="Dask cluster (eli-vib[dask])."),
    opt("--workers", type=int, help="Start a local Dask cluster of N workers (dask)."),
)
TUNE = (
    platform_argument, limits_option("the platform's limits:", "The limits to meet"),
    opt("--free", "free", multiple=True, metavar="PATH[*]=LO:HI",
        help="A number of the platform file to choose inside [LO, HI] (repeatable); "
        "PATH*=: one factor on every number PATH names (their differences kept)."),
    opt("--constraint", "constraints", multiple=True, metavar="RULE", help="Kept "
        "between free numbers: A<=B, A>=B, A/B in LO:HI (support by support for [*])."),
    opt("--catalog", type=FILE, help="Mount types (YAML: stiffness, damping, load "
        "rating): one chosen per support group."),
    opt("--group", "groups", multiple=True, metavar="GLOB[,GLOB]", help="Supports by "
        "name taking one --catalog type  [default: the supports written alike]."),
    opt("--seed", type=SEED, default=0, show_default=True, help="Seed of the search."),
    opt("--output", "-o", "tuned_file", type=FILE, help="Write the platform file with "
        "only the tuned numbers changed (comments, order and layout kept)."),
    fmt_option("table", "json", help="Output format (on stdout)."),
)
SPECTRUM = (
    click.argument("record", type=FILE),
    shown("--damping", default="0.05", help="Damping ratios: 0.02,0.05 or 2%,5%."),
    opt("--periods", default="0.02:10:200", show_default=True,
        help="START:STOP:N (N log-spaced periods) or a comma-separated list [s]."),
    units_option,
    opt("--resample", metavar="auto|DT", help="Interpolate a CSV with uneven time "
        "steps onto its median step (auto) or onto DT [s]."),
    opt("--code", type=click.Choice(CODES[:2], case_sensitive=False),
        help="Also this code's elastic spectrum at the same dampings (options below)."),
    *CODE,
    opt("--platform", type=FILE, help="A platform file whose six periods are marked."),
    fmt_option(*CSV), output_option, all_option,
    plot_option("Draw PSA and SD (and the code's spectrum, the platform's periods)"),
)
RANDOM = (
    platform_argument,
    opt("--psd", multiple=True, type=FILE, help="Floor acceleration PSD (CSV: "
        "frequency [Hz], PSD); one per axis  [default: the file's random: section]."),
    opt("--psd-axis", multiple=True, type=click.Choice(["X", "Y", "Z"]),
        help="Axis of each --psd, in order  [default: Z]."),
    opt("--psd-units", multiple=True, metavar="UNITS", help="g2/Hz or (m/s2)2/Hz: one "
        "for all or one per --psd (else the CSV header's)."),
    opt("--duration", "duration_s", type=float, help="Of the expected peak [s]  "
        "[default: the random: section's, else 3600]."),
    fmt_option(*CSV, help="Output format (csv: a row per frequency, every PSD)."),
    flag("--history", help="Put the response PSDs in the JSON."), output_option,
    plot_option("Draw the input and response PSDs"),
    plot_what("dof", "points", "supports"),
)
REPORT = (
    click.argument("platform", type=click.Path()),
    limits_option("the platform's 'limits:'"),
    opt("--output", "-o", type=FILE, required=True, help="The HTML file to write."),
)
# fmt: on
DEFAULT = "Without PLATFORM, uses ./eli-vib.yaml, else the built-in example."


class Commands(click.Group):
    """A group that builds a command (its options: click objects) when first named."""

    unbuilt: ClassVar[dict[str, Any]] = {}  # the builders of its commands, by name

    def list_commands(self, ctx: click.Context) -> list[str]:  # noqa: D102
        return sorted({*self.commands, *self.unbuilt})

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:  # noqa: D102
        self.unbuilt.pop(name, lambda: None)()
        return super().get_command(ctx, name)


@click.group(cls=Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="eli-vib")
def cli() -> None:
    """Vibration design checks for a rigid platform on elastic supports.

    From a short YAML description (SI units): modes, harmonic response,
    checks against limits and vibration criteria, time histories, spectra,
    seismic analysis, studies, tuning, a design-review report. Each command
    has its own --help.
    """


def command(table: tuple[Any, ...], short: str, default: bool = False) -> Any:
    """A command of ``cli`` with its table (``default``: its help says DEFAULT).

    Built when first named (:class:`Commands`: a run builds its own command's
    options only, not the 130 of all ten); the function is returned as is.
    """

    def make(function: Any) -> Any:
        function.__doc__ += f"\n\n    {DEFAULT}\n" * default
        build = cli.command(short_help=short)
        Commands.unbuilt[function.__name__] = lambda: build(o.params(*table)(function))
        return function

    return make


@command(MODAL, "The six natural frequencies and mode shapes.", default=True)
def modal(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Natural frequencies and mode shapes of PLATFORM (a YAML file)."""
    plot = kw.pop("plot_file")
    o.guards(output, plot)  # a bad --plot name or a clash: refused before the analysis
    run = api.modal(platform, sensitivity=kw.pop("sensitivity"), note=o.note)
    o.draw(plot, run)
    o.write(run, fmt, output, table=kw)


@command(SWEEP, "Harmonic response over frequency (forced, ground-borne).", True)
def sweep(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Forced and ground-borne harmonic response of PLATFORM over frequency.

    One of --torque, --force, --base, or the YAML's combined `excitations:`.
    """
    plot = kw.pop("plot_file")
    how = o.plot_options(plot, kw.pop("plot_what"), kw.pop("phase"))
    kw.update(fmt=fmt, guard=o.guards(output, plot), note=o.note)
    # operating points straight from api.operating: api.sweep's module loads
    # the sweep machinery, which they do not need
    kw.update({n: ",".join(kw[n]) if kw[n] else None for n in ("at_hz", "at_rpm")})
    at = kw["at_hz"] is not None or kw["at_rpm"] is not None
    run = api.operating(platform, **kw) if at else api.sweep(platform, **kw)
    o.draw(plot, run, **how)
    o.write(run, fmt, output)


@command(CHECK, "Pass/fail against frequency limits and vibration criteria.")
def check(platforms: tuple[str, ...], limits: str | None, **kw: Any) -> None:
    """Check PLATFORMS against frequency limits and vibration criteria.

    Exit code 0 when every check of every file passes, 1 when any fails, 2
    when any file is bad input (the others are still checked and reported).
    Without PLATFORMS, uses ./eli-vib.yaml; never the built-in example.
    """
    # a bad --plot name or a clash with another output: refused before the checks
    o.guards(kw["output"], kw["plot_file"], kw["junit_file"])
    run = api.check(list(platforms), limits=limits, note=o.note)
    _write_check(run, **kw)
    if not run.passed:  # bad input first (exit 2), else the verdict (exit 1)
        raise run.error or CheckFailed(run.verdict)


def _write_check(run: Any, fmt: str, output: str | None, junit_file: str | None,
                 plot_file: str | None, **table: bool) -> None:  # fmt: skip
    """Write the outputs of ``check``; a bad single file: only its JUnit report."""
    if output and junit_file and Path(output).resolve() == Path(junit_file).resolve():
        raise UsageError(f"--output and --junit are the same file ({output})")
    if run.single is not None and run.single.results is None:
        if junit_file is not None:
            with suppress(UsageError):  # the input error is the message
                write_output(run.to_junit(), junit_file, run.inputs, "--junit")
        return
    o.guards(output, junit=junit_file)(run.inputs)
    o.draw(plot_file, run)
    o.write(run, fmt, output, table={k: v for k, v in table.items() if v})
    if junit_file is not None:
        write_output(run.to_junit(), junit_file, run.inputs, "--junit")


@command(SIMULATE, "Response in time to ground records, pulses, initial motion.", True)
def simulate(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Response of PLATFORM in time: ground records, pulses, free vibration.

    Exact for the linear model with piecewise-linear inputs. Peaks, their
    times and RMS of every DOF, named point and support (stroke and force).
    """
    plot, history = kw.pop("plot_file"), kw.pop("history")
    how = o.plot_options(plot, kw.pop("plot_what"))
    big = history or fmt == "csv"  # an output that holds the histories
    kw.update(progress=True, guard=o.guards(output, plot), note=o.note)
    run = api.simulate(
        platform, history=big or plot is not None, fmt=fmt if big else "table", **kw
    )
    o.draw(plot, run, **how)
    o.write(run, fmt, output, json={"history": history})


@command(SEISMIC, "Design-code response-spectrum analysis (EC8, P100, ...).", True)
def seismic(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Design-code response-spectrum analysis of PLATFORM.

    Per mode: period, damping, participation, effective mass, spectral value;
    combined peaks of every DOF, named point and support, and the base shear.
    """
    plot = kw.pop("plot_file")
    run = api.seismic(platform, guard=o.guards(output, plot), note=o.note, **kw)
    o.draw(plot, run)
    o.write(run, fmt, output)


@command(STUDY, "Parameter grids and tolerance studies, many designs at once.", True)
def study(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Parameter grids and tolerance studies of PLATFORM, many designs at once.

    Every case: its frequencies, load factor and, with limits, verdict and
    worst margin (up to 1,000 cases every check; beyond, those on arrays).
    """
    plot = kw.pop("plot_file")
    kw.update(progress=True, guard=o.guards(output, plot), note=o.note)
    run = api.study(platform, fmt=fmt, **kw)
    o.draw(plot, run)
    o.write(run, fmt, output)


@command(TUNE, "Values of chosen numbers that pass with the largest margin.")
def tune(platform: str | None, tuned_file: str | None, fmt: str, **kw: Any) -> None:
    """Values of PLATFORM's numbers that pass every check with the largest margin.

    Differential evolution (seeded) over the --free bounds and --catalog
    types (every combination when few), then every check
    on the tuned design; the input is kept when nothing in the bounds does
    better. Exit 1 when no values inside the bounds pass.
    """
    kw.update(progress=True, guard=o.guards(tuned_file), note=o.note)
    run = api.tune(platform, rewrite_check=tuned_file is not None, **kw)
    o.write(run, fmt, None)
    if tuned_file is not None:
        write_output(run.rewritten(), tuned_file, run.inputs)
    if not run.passed:
        raise CheckFailed(run.verdict)


@command(SPECTRUM, "Elastic response spectrum (SD, PSV, PSA) of a record.")
def spectrum(record: str, fmt: str, output: str | None, **kw: Any) -> None:
    """Elastic response spectrum (SD, PSV, PSA) of a ground-acceleration RECORD.

    RECORD is a PEER NGA .AT2 file (values in g) or a CSV of time [s] and
    acceleration; exact for the record's piecewise-linear acceleration.
    """
    plot, all_rows = kw.pop("plot_file"), kw.pop("all_rows")
    run = api.spectrum(record, guard=o.guards(output, plot), note=o.note, **kw)
    o.draw(plot, run)
    o.write(run, fmt, output, table={"all_rows": all_rows})


@command(REPORT, "A design-review report: one self-contained HTML file.")
def report(platform: str, limits: str | None, output: str) -> None:
    """A design-review report of PLATFORM: one self-contained HTML file.

    Inputs (SHA-256), model, modes, statics, responses, checks with their
    charts, seismic and time history; print it to PDF from a browser. With
    limits, exit codes as check's (the report is written either way).
    """
    if not output.lower().endswith((".html", ".htm")):
        raise UsageError(f"--output {output}: the file name must end in .html")
    run = api.report(platform, limits=limits, guard=o.guards(output), note=o.note)
    write_output(run.to_html(), output, run.inputs)
    if not run.passed:  # bad input first (exit 2), else the verdict (exit 1)
        raise run.error or CheckFailed(run.verdict)


@command(RANDOM, "Response to random vibration: PSDs in, RMS and peaks out.", True)
def random(platform: str | None, fmt: str, output: str | None, **kw: Any) -> None:
    """Response of PLATFORM to floor acceleration (and force) PSDs.

    Response PSDs, RMS, 3 sigma and expected peaks (Davenport) of every DOF,
    named point and support; axes uncorrelated.
    """
    plot = kw.pop("plot_file")
    how = o.plot_options(plot, kw.pop("plot_what"))
    run = api.random(platform, guard=o.guards(output, plot), note=o.note, **kw)
    o.draw(plot, run, **how)
    o.write(run, fmt, output, json={"history": kw["history"]})


@cli.command(short_help="Print the built-in example platform YAML.")
def example() -> None:
    """Print the built-in example platform YAML (a starting point)."""
    from eli_vib.config.build import example_text

    sys.stdout.write(example_text())


@cli.command(short_help="Print the JSON Schema of the platform YAML.")
@opt("--limits", "limits_file", is_flag=True,
     help="Schema of a separate --limits file instead of a platform file.")  # fmt: skip
@opt("--catalog", is_flag=True, help="Schema of a tune --catalog file instead.")
def schema(limits_file: bool, catalog: bool) -> None:
    """Print the JSON Schema of the platform YAML (for editors' language servers)."""
    from eli_vib.config.schema import json_schema

    if limits_file and catalog:
        raise UsageError("--limits and --catalog: give one (a file is one of them)")
    text = json.dumps(json_schema(limits_file, catalog=catalog), indent=2)
    sys.stdout.write(text + "\n")
