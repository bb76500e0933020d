"""``check``: platforms against frequency limits and vibration criteria."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from eli_vib.analysis import modal as modal_analysis  # called as .modal: patchable
from eli_vib.analysis.modal import UNSTABLE_WARNING, ModalResult
from eli_vib.analysis.simulate import SimulationResult
from eli_vib.analysis.simulate import simulate as time_history
from eli_vib.api._common import Note, file_only, tell, warn
from eli_vib.checks import all_checks, limit_problems, sort_for_report
from eli_vib.checks.stability import responds
from eli_vib.checks.support_load import wanted as loads_wanted
from eli_vib.config.build import DEFAULT_FILE
from eli_vib.config.limits import load_check
from eli_vib.config.seismic import limits_case, resolve
from eli_vib.config.simulate import build
from eli_vib.design import Design
from eli_vib.errors import EliVibError, InputError, UsageError
from eli_vib.report import check as report
from eli_vib.report import figures  # no matplotlib: that is in new_figure
from eli_vib.report.check import FileReport
from eli_vib.report.common import to_json


@dataclass
class CheckRun:
    """The result of :func:`check`: one report per platform file."""

    reports: list[FileReport]
    """Per file: its checks (failures first), or its input errors."""
    inputs: tuple[str | None, ...]
    """Every file read (an output must not replace them)."""

    @property
    def passed(self) -> bool:
        """Every check of every file passes (and no file is bad input)."""
        return all(r.status == "PASS" for r in self.reports)

    @property
    def error(self) -> EliVibError | None:
        """The input errors of the bad files as one exception, else None."""
        bad = [r for r in self.reports if r.results is None]
        if not bad:
            return None
        if len(self.reports) == 1 and bad[0].errors[0].startswith("error: "):
            return UsageError(bad[0].errors[0].removeprefix("error: "))
        return InputError([line for r in bad for line in r.errors])

    @property
    def verdict(self) -> str:
        """One line: ``N of M checks failed`` (one file) or which platforms fail."""
        failed = [r for r in self.reports if r.status == "FAIL"]
        if len(self.reports) == 1:
            results = self.reports[0].results or []
            n = sum(not x.passed for x in results)
            return f"{n} of {len(results)} checks failed" if n else "every check passes"
        if not failed:
            return "every platform passes its checks"
        return f"{len(failed)} of {len(self.reports)} platforms fail their checks"

    @property
    def single(self) -> FileReport | None:
        """The one file's report (None when several were checked)."""
        return self.reports[0] if len(self.reports) == 1 else None

    def to_json(self) -> str:
        """The JSON document (one file: its checks; several: per file)."""
        one = self.single
        if one is None:
            return to_json(report.files_payload(self.reports))
        assert one.results is not None, "a bad file has no JSON document"
        return to_json(report.check_payload(one.results, one.source, one.warnings))

    def to_junit(self) -> str:
        """The JUnit XML report (a testsuite per file, bad input as an error)."""
        return report.junit_files_xml(self.reports)

    def to_table(
        self, color: bool | None = None, all_rows: bool = False, bands: bool = False
    ) -> str:
        """The table of the checks (several files: a summary and each file's).

        A failing ground check's band table follows the checks; with
        ``bands`` every ground check's does.
        """
        one = self.single
        if one is None:
            return report.files_table(
                self.reports, color=color, all_rows=all_rows, bands=bands
            )
        assert one.results is not None, "a bad file has no table"
        return report.check_table(
            one.results,
            one.title,
            one.source,
            color=color,
            all_rows=all_rows,
            bands=bands,
        )

    def plot_paths(self, path: str | Path) -> list[str]:
        """The picture files :meth:`plot` writes, one per file with results.

        One platform file: ``[path]``. Several: ``path``'s stem, ``-``, the
        platform file's stem and ``path``'s suffix, in ``path``'s directory
        (``chk.png`` -> ``chk-optical-table-air.png``; a stem two files share
        gets ``-2``, ``-3`` ...). A bad file gets no picture.

        Raises
        ------
        ValueError
            If the suffix is neither ``.png`` nor ``.svg``.
        """
        return [str(p) for _, p in self._pictures(path)]

    def plot(self, path: str | Path) -> list[str]:
        """Write the check chart of each file (see :meth:`plot_paths`).

        A file with nothing to draw gets a picture saying so; a bad file
        none. Returns the files written.

        Raises
        ------
        ValueError
            If the suffix is neither ``.png`` nor ``.svg``.
        ImportError
            Without matplotlib.
        """
        # deferred: the chart (and matplotlib) only when a picture is asked for
        from eli_vib.report.charts_check import check_figure, empty_figure

        out = []
        for r, p in self._pictures(path):
            fig = check_figure(r) or empty_figure(r)
            figures.save(fig, p)
            out.append(str(p))
        return out

    def figure(self, index: int = 0) -> Any:
        """The check chart of file ``index`` (a matplotlib Figure), or None.

        None when the file is bad input or has nothing to draw.
        """
        from eli_vib.report.charts_check import check_figure  # deferred: matplotlib

        r = self.reports[index]
        return None if r.results is None else check_figure(r)

    def _pictures(self, path: str | Path) -> list[tuple[FileReport, Path]]:
        """Each file with results, and the name of its picture."""
        out = Path(path)
        figures.plot_format(out)
        good = [r for r in self.reports if r.results is not None]
        if len(self.reports) == 1:
            return [(r, out) for r in good]
        seen: dict[str, int] = {}
        pictures = []
        for r in good:
            stem = f"{out.stem}-{Path(r.source).stem}"
            seen[stem] = seen.get(stem, 0) + 1
            if seen[stem] > 1:
                stem += f"-{seen[stem]}"
            pictures.append((r, out.with_name(stem + out.suffix)))
        return pictures


def check(
    platforms: str | Path | Sequence[str | Path] | None = None,
    *,
    limits: str | Path | None = None,
    note: Note = warn,
) -> CheckRun:
    """Check platform files against their limits (``eli-vib check``).

    A bad file does not stop the others: its errors are in its report (and
    in :attr:`CheckRun.error`); a failing design is ``passed`` False, not an
    exception.

    Parameters
    ----------
    platforms : str, pathlib.Path, sequence of them, or None
        Platform files (``"-"``: standard input); None or empty:
        ``./eli-vib.yaml`` (never the built-in example).
    limits : str or pathlib.Path, optional
        A YAML file of limits used instead of each platform's ``limits:``.
    note : callable
        Receives each warning line (prefixed by the file when there are several).

    Returns
    -------
    CheckRun
        ``.passed``, ``.reports`` (per file), ``.verdict``, ``.error``.
    """
    if platforms is None or isinstance(platforms, (str, Path, Design)):
        paths = [] if platforms is None else [platforms]
    else:
        paths = list(platforms)
    files = [file_only(p, "check") for p in paths] or [None]
    limits_file = None if limits is None else str(limits)
    inputs: list[str | None] = [limits_file, *(f for f in files if f)]
    reports = []
    for path in files:
        try:
            reports.append(_one(path, limits_file, len(files) > 1, inputs, note))
        except (InputError, UsageError) as exc:
            lines = exc.lines if isinstance(exc, InputError) else [f"error: {exc}"]
            reports.append(FileReport(path or DEFAULT_FILE, "", None, lines))
    return CheckRun(reports, tuple(inputs))


def _one(
    path: str | None,
    limits_file: str | None,
    several: bool,
    inputs: list[str | None],
    note: Note,
) -> FileReport:
    """The report of one platform file (``inputs`` gets the files it read)."""
    job = load_check(path, limits_file, note=note)
    result = modal_analysis.modal(job.design)
    problems = limit_problems(result, job.limits)
    if problems:
        raise InputError(problems)
    loads = loads_wanted(result, job.limits) and responds(result)
    case = limits_case(job.design, job.limits)
    quake = job.design.seismic
    if case is None and loads and quake is not None:
        case = resolve(quake)  # the seismic case of the support loads
    if case is not None and quake is not None and quake.file is not None:
        inputs.append(quake.file)
    simulation = _simulation(job.design, result, inputs, note) if loads else None
    try:
        checked = all_checks(result, job.limits, case, simulation)
    except ValueError as exc:  # a mode outside a seismic spectrum table
        where = quake.origin.get("file", "") if quake else ""
        raise UsageError(f"{where + ': ' if where else ''}{exc}") from None
    inputs += job.inputs
    # the stability check says what the warning of an unstable platform says
    warnings = [w for w in result.warnings if not w.startswith(UNSTABLE_WARNING)]
    warnings += job.warnings
    model = result.__dict__.get("response_model")  # built only if a check used it
    if model is not None:  # stiffness tables: the range their checks used
        warnings += model.notes("the frequency-domain checks")
    source = job.design.source
    if several:  # say which file each warning is about
        warnings = [
            w if w.startswith(f"{source}:") else f"{source}: {w}" for w in warnings
        ]
    tell(note, warnings)
    title = job.design.system.name or Path(source).stem
    return FileReport(
        source,
        title,
        sort_for_report(checked),
        warnings=warnings,
        modal=result,
        limits=job.limits,
    )


HISTORY_NUMBERS = 20_000_000
"""Most samples (steps x channels) of a ``simulate:`` run on elastomer mounts
kept for its support loads (160 MB); beyond, the run keeps no history and
those loads are not reported. Other platforms need no history: every series
keeps its signed extremes."""


def _simulation(
    design: Design, result: ModalResult, inputs: list[str | None], note: Note
) -> SimulationResult | None:
    """The platform file's ``simulate:`` run, for the support loads (or None).

    Its records join ``inputs``; a loss factor (no time-domain meaning) is
    refused as ``simulate`` refuses it.
    """
    if design.simulate is None:
        return None
    spec = design.simulate
    inputs.extend(g.file for g in spec.ground)
    job = build(design, result.modes.frequency_hz, spec, note=note)
    # every series keeps its signed extremes; only the load change of
    # elastomer mounts is made from the motion's history
    channels = 18 + 6 * len(design.system.points) + 6 * len(design.system.support_names)
    keep = bool(design.system.dynamic) and (
        (job.n_steps + 1) * channels <= HISTORY_NUMBERS
    )
    try:
        return time_history(
            design,
            job.dt_s,
            job.n_steps,
            ground_acceleration=job.ground or None,
            load=job.load,
            x0=job.x0,
            v0=job.v0,
            history=keep,
            modal_result=result,
        )
    except ValueError as exc:  # e.g. a loss factor, which has no time domain
        raise UsageError(f"the platform's simulate: section: {exc}") from None
