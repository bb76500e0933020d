"""``report``: one self-contained HTML file for a design review of a platform.

The report runs what the commands run on the platform file (``modal``;
``check`` when there are limits; ``sweep`` of the file's ``excitations:``,
``seismic`` and ``simulate`` when the file has those sections), draws their
pictures (matplotlib, ``eli-vib[plot]``; without it each picture is a line
saying so) and lays them out with :mod:`eli_vib.report.html`.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime, timezone
from functools import partial
from pathlib import Path
from typing import Any

from eli_vib import __version__
from eli_vib.api._check import CheckRun, check
from eli_vib.api._common import Guard, Note, file_only, no_guard, warn
from eli_vib.api._modal import ModalRun, modal
from eli_vib.api._seismic import seismic
from eli_vib.api._simulate import simulate
from eli_vib.api._sweep import sweep
from eli_vib.errors import EliVibError, UsageError
from eli_vib.files import read_bytes, read_text
from eli_vib.report import html
from eli_vib.report import html_sections as sections
from eli_vib.report.figures import MISSING_MATPLOTLIB, svg_text
from eli_vib.report.html_sections import InputFile, Part
from eli_vib.report.modal import gravity_line

RECORD_BYTES = 1 << 30
"""Largest record or spectrum file hashed [bytes] (a larger one: not hashed)."""

SWEEP_POINTS = 400
"""Grid points of the report's sweep of the file's excitations."""

NO_LIMITS = (
    "No limits to check: add a 'limits:' section to the platform file or give "
    "--limits FILE (eli-vib schema --limits shows what they may say)."
)


@dataclass
class ReportRun:
    """The result of :func:`report`: every analysis the report shows."""

    modal: ModalRun
    """The modal analysis of the platform."""
    check: CheckRun | None
    """The checks (None: no limits)."""
    parts: dict[str, Part]
    """The sweep, seismic and simulate sections (their text, pictures, problem)."""
    inputs: tuple[str | None, ...]
    """Every file read (an output must not replace them)."""
    limits_file: str | None = None
    """The ``--limits`` file, if any."""
    warnings: list[str] = field(default_factory=list)
    """Every warning of the analyses, once each."""
    date: str = ""
    """When the report was made (UTC; ``SOURCE_DATE_EPOCH`` if set)."""

    @property
    def passed(self) -> bool:
        """Every check passes (True without limits); a bad limits file fails."""
        return self.check is None or self.check.passed

    @property
    def error(self) -> EliVibError | None:
        """The input errors of the checks (a bad limits file), else None."""
        return None if self.check is None else self.check.error

    @property
    def verdict(self) -> str:
        """One line: the checks' verdict, that there were no limits, or bad input."""
        if self.check is None:
            return "no limits checked"
        return "bad input: no checks made" if self.error else self.check.verdict

    def to_html(self) -> str:
        """The report: one self-contained HTML document (inline CSS and SVG)."""
        m = json.loads(self.modal.to_json())
        checked, tree, chart, errors = self.check, None, Part(), []
        if checked is not None and checked.reports[0].results is None:
            errors = checked.reports[0].errors  # a bad limits file
        elif checked is not None:
            tree = json.loads(checked.to_json())
            chart = Part(pictures=_pictures([("The checks' charts", checked.figure)]))
        parts = self.parts
        body = [
            sections.inputs_section(self._files()),
            sections.model_section(_svg(self.modal.model_figure)),
            sections.modes_section(m, _svg(self.modal.figure)),
            sections.statics_section(m, gravity_line(self.modal.result)),
            sections.part_section(
                "response",
                "Response to the file's excitations",
                parts["sweep"],
                "The file has no excitations: section (eli-vib sweep --force, --torque "
                "or --base gives the response to one load).",
            ),
            sections.checks_section(tree, errors, chart, NO_LIMITS),
        ]
        if "seismic" in parts:
            body.append(sections.part_section("seismic", "Seismic", parts["seismic"]))
        if "simulate" in parts:
            body.append(
                sections.part_section("simulate", "Time history", parts["simulate"])
            )
        body.append(sections.warnings_section(self.warnings))
        kind = "none" if checked is None else ("pass" if self.passed else "fail")
        word = "ERROR" if self.error else "FAIL"
        text = {"pass": "PASS", "fail": f"{word}: {self.verdict}"}.get(
            kind, self.verdict
        )
        design = self.modal.design
        why = sections.summary(tree, errors)
        return html.document(
            design.title, design.source, (kind, text), body, __version__, self.date, why
        )

    def _files(self) -> list[InputFile]:
        """The files read, hashed; the platform and limits with their text."""
        out = []
        for i, path in enumerate(dict.fromkeys(p for p in self.inputs if p)):
            raw = _bytes(path)
            if raw is None:
                continue
            yaml = path.lower().endswith((".yaml", ".yml"))
            text = raw.decode("utf-8", errors="replace") if yaml else None
            role = "platform" if i == 0 else ("YAML" if yaml else "record or spectrum")
            role = "limits" if path == self.limits_file else role
            digest = hashlib.sha256(raw).hexdigest()
            out.append(InputFile(role, path, len(raw), digest, text))
        return out


def _bytes(path: str) -> bytes | None:
    """A file's bytes for its hash (None when it cannot be read again)."""
    try:
        return read_bytes(path, limit=RECORD_BYTES)
    except EliVibError:
        return None


def _svg(make: Callable[[], Any]) -> str | None:
    """The picture ``make`` draws as inline SVG; None without matplotlib."""
    try:
        fig = make()
    except ImportError as exc:
        if str(exc) != MISSING_MATPLOTLIB:
            raise
        return None
    return None if fig is None else svg_text(fig)


def _pictures(
    makers: list[tuple[str, Callable[[], Any]]],
) -> list[tuple[str, str | None]]:
    """(caption, inline SVG or None) of each picture."""
    return [(caption, _svg(make)) for caption, make in makers]


def report(
    platform: str | Path,
    *,
    limits: str | Path | None = None,
    guard: Guard = no_guard,
    note: Note = warn,
) -> ReportRun:
    """A design-review report of a platform file (``eli-vib report``).

    Parameters
    ----------
    platform : str or pathlib.Path
        The platform file (read by path: its text is shown).
    limits : str or pathlib.Path, optional
        A YAML file of limits used instead of the platform's ``limits:``.
    guard : callable
        Called with the input files before the analyses.
    note : callable
        Receives each warning line (once).

    Returns
    -------
    ReportRun
        ``.to_html()``, ``.passed`` (True without limits), ``.error``,
        ``.verdict``, ``.inputs``.

    Raises
    ------
    InputError, UsageError
        The platform file is bad input (no report can be made).
    """
    path = file_only(platform, "report")
    if path is None or path == "-":
        raise UsageError("report reads the platform file by path: give its name")
    limits_file = None if limits is None else str(limits)
    guard((path, limits_file))
    seen: list[str] = []

    def collect(line: str) -> None:
        if line not in seen:
            seen.append(line)
            note(line)

    modes = modal(path, note=collect)
    inputs: list[str | None] = [path, limits_file]
    checked = None
    if limits_file is not None or _has_limits(path):
        checked = check(path, limits=limits_file, note=collect)
        inputs += checked.inputs
    design = modes.design
    parts = {"sweep": Part()}
    if design.excitations:
        views = [("The response of the body (six DOF)", {"what": "dof"})]
        if design.system.points:  # else the supports' (two pictures: drawing is slow)
            views.append(("The response of the named points", {"what": "points"}))
        else:
            views.append(("The support strokes and forces", {"what": "supports"}))
        parts["sweep"] = _part(
            lambda: sweep(path, points=SWEEP_POINTS, note=collect),
            inputs,
            views,
            lambda why: note(f"warning: the report's response section: {why}"),
        )
    if design.seismic is not None:
        parts["seismic"] = _part(
            lambda: seismic(path, note=collect),
            inputs,
            [("The design spectra and the modes' periods", {})],
            lambda why: note(f"warning: the report's seismic section: {why}"),
        )
    if design.simulate is not None:
        parts["simulate"] = _part(
            lambda: simulate(path, history=True, fmt="table", note=collect),
            inputs,
            [("The input records and the response", {})],
            lambda why: note(f"warning: the report's time-history section: {why}"),
        )
    return ReportRun(modes, checked, parts, tuple(inputs), limits_file, seen, _today())


def _part(
    run: Callable[[], Any],
    inputs: list[str | None],
    pictures: list[tuple[str, dict[str, Any]]],
    missed: Callable[[str], None],
) -> Part:
    """Run an optional analysis: its table and pictures, or why it could not be.

    ``missed`` is told why, when it could not be (a line on stderr: the
    report is written, but a section says "Not made").
    """
    try:
        done = run()
    except EliVibError as exc:
        lines = getattr(exc, "lines", None) or [str(exc)]
        missed("not made: " + "; ".join(lines))
        return Part(problem="Not made: " + "; ".join(lines))
    inputs += done.inputs
    made = [(caption, _svg(partial(done.figure, **kw))) for caption, kw in pictures]
    return Part(done.to_table(color=False), made)


_LIMITS = re.compile(r"(?m)^limits\s*:")


def _has_limits(path: str) -> bool:
    """Whether the platform file has a top-level ``limits:`` section."""
    return _LIMITS.search(read_text(path)) is not None


def _today() -> str:
    """The date and time of the report (UTC), or ``SOURCE_DATE_EPOCH``'s."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH", "")
    when = (
        datetime.fromtimestamp(int(epoch), timezone.utc)
        if epoch.isdigit()
        else datetime.now(timezone.utc)
    )
    return when.strftime("%Y-%m-%d %H:%M UTC")
