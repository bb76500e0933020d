"""``study``: parameter grids and tolerance studies, many designs at once."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from eli_vib.analysis.distributed import client, evaluate_on, scheduler_address
from eli_vib.analysis.modal import analyse
from eli_vib.analysis.study import (
    StudyResult,
    ToleranceSummary,
    add_checks,
    case_system,
    column_names,
    evaluate,
    summarise,
)
from eli_vib.analysis.tracking import THRESHOLD, Tracker
from eli_vib.api._common import (
    Guard,
    Note,
    file_of,
    file_only,
    no_guard,
    parse_size,
    progress_bar,
    refuse_size,
    warn,
)
from eli_vib.checks.batch import (
    FULL_CHECK_MAX,
    evaluate_designs,
    full_checks,
    make_verdicts,
    needs_shapes,
)
from eli_vib.config.build import to_design
from eli_vib.config.limits import read_limits
from eli_vib.config.seismic import limits_case
from eli_vib.config.study import StudyJob, build_study, screen, screen_system
from eli_vib.errors import UsageError
from eli_vib.report import study as report
from eli_vib.report.common import to_json
from eli_vib.report.plot import plot_study  # matplotlib only when drawing

MAX_SEED = 2**32 - 1
"""Largest seed of the sampling (scipy's samplers take 32 bits)."""
JSON_CASE_BYTES = 400
"""Bytes of one case of a grid study's JSON besides its values (indentation,
keys, six frequencies, load factor, verdict), measured on the bundled
configs: 390-420."""
JSON_TRACKED_BYTES = 180
"""Bytes of a grid case's ``mode_frequency_hz`` (six frequencies, indented)."""
JSON_VALUE_BYTES = 30
"""Bytes of one value of a case besides its path (indentation, quotes, number)."""
CSV_NUMBER_BYTES = 11
"""Bytes of one number in the CSV (``.10g`` and a comma)."""


@dataclass
class StudyRun:
    """The result of :func:`study`."""

    job: StudyJob
    """The cases: platform input, parameters, values, limits."""
    result: StudyResult
    """Frequencies, verdicts and margins of every case."""
    summary: ToleranceSummary | None
    """A tolerance study's statistics (None for a grid)."""
    sampling: str
    """How the tolerance samples were drawn."""
    seed: int
    """The seed of the sampling."""
    warnings: list[str] = field(default_factory=list)
    """The warning lines given to ``note``."""
    by_index: bool = False
    """Statistics by mode index only (the modes not tracked)."""

    @property
    def source(self) -> str:
        """The platform file's label."""
        return self.job.inp.source

    @property
    def title(self) -> str:
        """The platform's name, else the file's stem."""
        return self.job.inp.platform.name or Path(self.source).stem

    @property
    def inputs(self) -> tuple[str | None, ...]:
        """The files read (an output must not replace them)."""
        return (self.job.inp.path, *self.job.inputs)

    def to_json(self) -> str:
        """The JSON document (a grid: every case; a tolerance study: statistics)."""
        r, source = self.result, self.source
        if self.summary is None:
            return to_json(report.grid_payload(r, source))
        payload = report.tolerance_payload(
            r, self.summary, source, self.sampling, self.seed, by_index=self.by_index
        )
        return to_json(payload)

    def to_csv(self) -> str:
        """One row per case: values, six frequencies, verdict, worst margin."""
        return report.grid_csv(self.result)

    def iter_json(self) -> Iterator[str]:
        """:meth:`to_json` in pieces, made as they are written (same bytes)."""
        if self.summary is None:
            return report.grid_json(self.result, self.source)
        return iter((self.to_json(),))  # a tolerance study's statistics: small

    def iter_csv(self) -> Iterator[str]:
        """:meth:`to_csv` in pieces, made as they are written (same bytes)."""
        return report.grid_csv_chunks(self.result)

    def to_table(self, color: bool | None = None) -> str:
        """The table of a grid, or the statistics of a tolerance study."""
        r, source, title = self.result, self.source, self.title
        if self.summary is None:
            return report.grid_table(r, source, title, color=color)
        return report.tolerance_table(
            r, self.summary, source, title, color=color, by_index=self.by_index
        )

    def plot(self, path: str | Path) -> None:
        """Frequencies against one parameter, the map of two, or the histograms."""
        tolerance = self.job.tolerance
        plot_study(path, self.result, self.job.limits, self.title, histogram=tolerance)


def study(
    source: str | Path | None = None,
    *,
    vary: Sequence[str] = (),
    log: bool = False,
    tolerances: Sequence[str] = (),
    samples: int = 10_000,
    seed: int = 0,
    sampling: str = "sobol",
    limits: str | Path | None = None,
    on_invalid: str = "stop",
    force: bool = False,
    scheduler: str | None = None,
    workers: int | None = None,
    max_output: str | int | None = None,
    fmt: str = "json",
    progress: bool = False,
    by_index: bool = False,
    guard: Guard = no_guard,
    note: Note = warn,
) -> StudyRun:
    """Frequencies and verdicts of many variants of a platform (``eli-vib study``).

    Parameters
    ----------
    source : str, pathlib.Path or None
        The platform file (the parameters are paths into it).
    vary : sequence of str
        ``PATH=START:STOP:N`` (up to three: a full grid), e.g.
        ``"supports[*].stiffness.z=1e5:3e5:21"`` [SI].
    log : bool
        Log-spaced ``vary`` values.
    tolerances : sequence of str
        ``PATH=±10%``, ``PATH=normal:5%`` or ``PATH=normal:SIGMA``.
    samples : int
        Tolerance samples.
    seed : int
        Seed of the sampling, 0 to 2**32 - 1.
    sampling : {"sobol", "lhs", "random"}
        How the samples are drawn.
    limits : str or pathlib.Path, optional
        Limits each case is checked against (default the platform's ``limits:``).
    on_invalid : {"stop", "skip"}
        A case that makes no platform: a ``UsageError``, or left out.
    force : bool
        Allow more than 10,000,000 cases.
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a Dask scheduler to run the chunks on.
    workers : int, optional
        Start a local Dask cluster of this many workers (not with ``scheduler``).
    max_output : str or int, optional
        Refuse, before the run, an output in format ``fmt`` larger than this.
    fmt : {"json", "csv", "table"}
        The output format the size is estimated for.
    progress : bool
        Show a progress bar on stderr when the run turns out long.
    by_index : bool
        A tolerance study's statistics by mode index only (ascending in each
        case). Else (the default) each case's modes are also paired with the
        base design's by MAC in the mass metric, and the statistics given
        per physical mode (``summary.modes``, JSON ``modes``) with the
        fraction of cases whose pairing was ambiguous.
    guard : callable
        Called with the input files before the run.
    note : callable
        Receives each warning line.

    Returns
    -------
    StudyRun
        ``.result`` (a :class:`~eli_vib.analysis.study.StudyResult`),
        ``.summary`` of a tolerance study.
    """
    _check_options(seed, scheduler, workers, max_output)
    job = build_study(
        file_only(source, "study"),
        vary=vary,
        log=log,
        tolerances=tolerances,
        n_samples=samples,
        sampling=sampling,
        seed=seed,
        limits_file=None if limits is None else str(limits),
        force=force,
        note=note,
    )
    _refuse_unchecked_seismic(job, limits)
    guard((file_of(source), *job.inputs))
    refuse_size(_output_bytes(job, fmt), max_output, fmt, _fewer(job))
    tracker, why_not = _tracker(job, by_index)
    result = _evaluate(job, scheduler, workers, progress, tracker)
    warnings = [why_not] if why_not else []
    warnings += _full_checks(job, result)
    for line in warnings:
        note(line)
    skipped = _invalid(job, result, on_invalid)
    for line in skipped:
        note(line)
    summary = summarise(result) if job.tolerance else None
    untracked = by_index or tracker is None
    return StudyRun(
        job, result, summary, sampling, seed, [*warnings, *skipped], untracked
    )


def _tracker(job: StudyJob, by_index: bool) -> tuple[Tracker | None, str]:
    """The base design's modes a study tracks, or None and why not.

    (A study one design at a time is by mode index: a tolerance study says
    so in a warning.)
    """
    if by_index or (not job.tolerance and job.per_design):
        return None, ""  # a grid lists each case: by index there, no warning
    why = ""
    if job.per_design:
        why = f"the cases are analysed one design at a time ({job.per_design})"
    if why:
        return None, (
            f"warning: the statistics are by mode index, the modes not tracked: {why}"
        )
    modes = analyse(job.base.system).modes
    return Tracker(np.asarray(modes.shapes), tuple(modes.labels), THRESHOLD), ""


def _check_options(
    seed: int, scheduler: str | None, workers: int | None, max_output: str | int | None
) -> None:
    """Refuse bad options before any file is read."""
    if not 0 <= seed <= MAX_SEED:
        raise UsageError(f"--seed {seed}: give 0 to {MAX_SEED:,}")
    if scheduler is not None and workers is not None:
        raise UsageError(
            "--scheduler and --workers: give one (a cluster, or a local one)"
        )
    if workers is not None and workers < 1:
        raise UsageError("--workers must be at least 1")
    if scheduler is not None:
        try:
            scheduler_address(scheduler)
        except ValueError as exc:
            raise UsageError(f"--scheduler {scheduler}: {exc}") from None
    if max_output is not None:
        parse_size(max_output)


def _refuse_unchecked_seismic(job: StudyJob, limits: str | Path | None) -> None:
    """Seismic limits without the platform's ``seismic:`` section: refused as by check.

    A study would otherwise pass every case on a limit it never evaluated.
    """
    if job.limits is None or job.limits.seismic is None:
        return
    if job.inp.platform.seismic is None:  # raises the positioned InputError
        read_limits(job.inp, job.base.system, None if limits is None else str(limits))


def _fewer(job: StudyJob) -> str:
    """How to make the output smaller."""
    return "use fewer --samples" if job.tolerance else "use fewer --vary values"


def _output_bytes(job: StudyJob, fmt: str) -> int:
    """Size of the study's output in ``fmt`` before the run [bytes]."""
    names = column_names(job.params)
    n = len(job.values)
    if fmt == "csv":
        return CSV_NUMBER_BYTES * (len(names) + 6 + 4) * (n + 1)
    if fmt == "json" and not job.tolerance:
        per_case = JSON_CASE_BYTES + sum(len(p) + JSON_VALUE_BYTES for p in names)
        return (per_case + JSON_TRACKED_BYTES) * n  # an upper bound by index
    return 10_000 + 100 * len(names)  # a table or a tolerance summary


def _evaluate(
    job: StudyJob,
    scheduler: str | None,
    workers: int | None,
    progress: bool,
    tracker: Tracker | None = None,
) -> StudyResult:
    """Every case's frequencies and array verdicts, here or on a Dask cluster."""
    if job.per_design:
        return _each_design(job, scheduler, workers, progress)
    verdicts = None
    shapes = False
    if job.limits is not None:
        verdicts = make_verdicts(job.limits, job.base.system.support_names)
        shapes = needs_shapes(job.limits)
    small = bool(job.not_evaluated and len(job.values) <= FULL_CHECK_MAX)
    run: dict[str, Any] = {
        "verdicts": verdicts,
        "needs_shapes": shapes,
        "screen": screen,
        # a tolerance study keeps counts only, unless its response limits are
        # to be added case by case (a small one)
        "keep": not job.tolerance or small,
    }
    with progress_bar(f"evaluating {len(job.values):,} cases", progress) as bar:
        if scheduler is None and workers is None:
            return evaluate(
                job.base, job.params, job.values, progress=bar, track=tracker, **run
            )
        try:
            with client(scheduler, workers) as c:
                return evaluate_on(
                    c,
                    job.base,
                    job.params,
                    job.values,
                    progress=bar,
                    track=tracker,
                    **run,
                )
        except ImportError as exc:
            raise UsageError(str(exc)) from None
        except OSError as exc:  # no scheduler there
            raise UsageError(f"--scheduler {scheduler}: {exc}") from None


def _each_design(
    job: StudyJob, scheduler: str | None, workers: int | None, progress: bool
) -> StudyResult:
    """Every case by the full single-design analysis and checks, in this process."""
    if scheduler is not None or workers is not None:
        option = "--scheduler" if scheduler is not None else "--workers"
        raise UsageError(
            f"{option}: the batched kernel has no {job.per_design}: the cases are "
            "analysed one design at a time, in this process; leave it out"
        )
    design = to_design(job.inp)  # the file as read (standard input once)
    case = None if job.limits is None else limits_case(design, job.limits)
    with progress_bar(f"analysing {len(job.values):,} designs", progress) as bar:
        try:
            return evaluate_designs(
                job.base,
                job.params,
                job.values,
                job.limits,
                design.damping,
                case,
                screen=screen,
                system_screen=screen_system,
                progress=bar,
            )
        except ValueError as exc:  # a mode outside a seismic spectrum table
            raise UsageError(str(exc)) from None


def _full_checks(job: StudyJob, result: StudyResult) -> list[str]:
    """A small study's response limits case by case; else the note that they are not.

    (A study one design at a time has checked them already.)
    """
    if job.not_evaluated and len(job.values) <= FULL_CHECK_MAX:
        assert job.limits is not None
        design = to_design(job.inp)  # the file as read (standard input once)
        systems = [
            case_system(job.base, job.params, row) if ok else None
            for row, ok in zip(job.values, result.valid, strict=True)
        ]
        case = limits_case(design, job.limits)
        try:
            names, passed, margin = full_checks(
                systems, job.limits, design.damping, case
            )
        except ValueError as exc:  # a mode outside a seismic spectrum table
            raise UsageError(str(exc)) from None
        add_checks(result, names, passed, margin)
        return []
    if not job.not_evaluated:
        return []
    result.not_evaluated = list(job.not_evaluated)
    return [
        "warning: not evaluated in a study of more than "
        f"{FULL_CHECK_MAX:,} cases (they need a full analysis per design; use "
        "eli-vib check): "
        f"{', '.join(job.not_evaluated)}"
    ]


def _invalid(job: StudyJob, result: StudyResult, on_invalid: str) -> list[str]:
    """Refuse invalid cases (``stop``, or none valid), or warn of those skipped."""
    if not result.invalid:
        return []
    first = result.invalid[0]
    names = column_names(job.params)
    row = result.values[first.case]
    values = ", ".join(f"{name} = {x:g}" for name, x in zip(names, row, strict=True))
    count = int((~result.valid).sum())
    where = f"case {first.case + 1} ({values})"
    if on_invalid == "stop":
        many = "such cases" if count > 1 else "such case"
        raise UsageError(
            f"{where} makes no platform: {first.reason} "
            f"({count:,} {many}; --on-invalid skip leaves them out)"
        )
    if not result.valid.any():
        raise UsageError(
            f"no valid case: none of the {count:,} cases makes a platform; the "
            f"first: {where}: {first.reason}"
        )
    return [
        f"warning: {count:,} invalid case{'s' if count > 1 else ''} skipped; "
        f"the first: {where}: {first.reason}"
    ]
