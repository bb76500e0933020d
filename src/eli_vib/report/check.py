"""Writers of ``eli-vib check``: JSON document, table and JUnit XML."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from eli_vib import __version__
from eli_vib.checks import BandResult, CheckResult
from eli_vib.report.common import echo, fmt, heading, render, shown_rows

CHECK_ROWS = 50
"""Failing (and passing) checks shown at each end of a long check table."""

if TYPE_CHECKING:
    from rich.console import Console

    from eli_vib.analysis.modal import ModalResult
    from eli_vib.checks import Limits

CHECK_UNITS = {
    "stability": "1",
    "frequency": "Hz",
    "mode": "Hz",
    "avoid": "1",
    "separation": "1",
    "decoupling": "1",
    "static": "m",
    "tension": "N",
    "ground": "m/s",
    "human": "m/s^2",
    "support_force": "N",
    "seismic_stroke": "m",
    "seismic_force": "N",
    "seismic_displacement": "m",
    "seismic_acceleration": "m/s^2",
    "support_load": "N",
}
"""Unit of each check kind's value and limit ("1": a ratio or fraction)."""


def check_quantity(kind: str, value: float | None, digits: int = 4) -> str:
    """A check's value or limit with its unit, for tables and JUnit."""
    if value is None:
        return "—"
    if kind in ("avoid", "decoupling") and math.isfinite(value):
        return f"{fmt(100 * value, digits)} %"
    if kind in ("separation", "stability"):
        return f"{fmt(value, digits)} x"
    if kind == "ground" and math.isfinite(value):  # VC curves are read in µm/s
        return f"{fmt(1e6 * value, digits)} µm/s"
    unit = CHECK_UNITS.get(kind, "").replace("^2", "²")
    return f"{fmt(value, digits)} {unit}".rstrip()


def distinct_digits(value: float | None, limit: float | None) -> int:
    """Significant digits (4 or more) that show a value and its limit apart."""
    if value is None or limit is None or value == limit:
        return 4
    for digits in range(4, 16):
        if fmt(value, digits) != fmt(limit, digits):
            return digits
    return 16


def margin_text(margin: float | None) -> str:
    """Relative margin as a percentage, never rounded to a misleading 0."""
    if margin is None:
        return "—"
    pct = 100 * margin
    if abs(margin) >= 10 or (0 < abs(pct) < 0.05):
        return f"{pct:+.3g} %"
    return f"{pct:+.1f} %"


def check_payload(
    results: Sequence[CheckResult], source: str, warnings: Sequence[str] = ()
) -> dict[str, Any]:
    """The JSON document of ``eli-vib check``.

    Keys (contract): ``passed`` and ``checks[{name, passed, value, limit,
    margin, detail}]``; also ``kind`` and ``unit`` per check (and ``case``,
    the load case that governs, where a check has several: the support
    loads), a ``summary`` and the ``warnings`` printed on stderr.

    A ground check (a response limit against a criterion curve, one point
    axis) also has ``bands: [{centre_hz, floor, response, limit, ratio}]``,
    one entry per compared one-third-octave band: the nominal centre [Hz],
    the floor's band RMS velocity along the same axis [m/s] (null where the
    floor has no input on that axis), the point's response and the
    criterion's limit [m/s RMS] and ``ratio`` = response / limit [-]
    (``"inf"`` for an unbounded response); the governing band, the one of
    ``value`` and ``limit``, is the one of the largest ratio. A human (ISO
    2631) check has ``axes: [{axis, weighting, a_w}]`` (and ``k``, the
    factor of each axis in a vibration total value): each axis's weighted RMS
    acceleration [m/s^2] that ``value`` is made of.
    """
    failed = sum(not r.passed for r in results)
    return {
        "passed": failed == 0,
        "source": source,
        "eli_vib_version": __version__,
        "summary": {"checks": len(results), "failed": failed},
        "checks": [
            {
                "name": r.name,
                "passed": r.passed,
                "value": r.value,
                "limit": echo(r.limit),  # a converted input: 15 digits
                "margin": r.margin,
                "detail": r.detail,
                "kind": r.kind,
                "unit": CHECK_UNITS.get(r.kind, ""),
                **({} if r.case is None else {"case": r.case}),
                **_details(r),
            }
            for r in results
        ],
        "warnings": list(warnings),
    }


def band_rows(bands: BandResult) -> list[dict[str, Any]]:
    """The JSON entries of a ground check's bands (see :func:`check_payload`)."""
    return [
        {
            "centre_hz": float(f),
            "floor": None if math.isnan(g) else echo(float(g)),  # an input level
            "response": float(v),
            "limit": echo(float(lim)),
            "ratio": float(q),
        }
        for f, g, v, lim, q in zip(
            bands.centre_hz,
            bands.floor,
            bands.response,
            bands.limit,
            bands.ratio,
            strict=True,
        )
    ]


def _details(r: CheckResult) -> dict[str, Any]:
    """A check's per-band or per-axis numbers, for the JSON document."""
    out: dict[str, Any] = {}
    if r.bands is not None:
        out["bands"] = band_rows(r.bands)
    if r.weighted is not None:
        w = r.weighted
        out["axes"] = [
            {
                "axis": a,
                "weighting": name,
                "a_w": value,
                **({} if w.k is None else {"k": w.k[i]}),
            }
            for i, (a, name, value) in enumerate(
                zip(w.axes, w.weightings, w.a_w, strict=True)
            )
        ]
    return out


def verdict(results: Sequence[CheckResult]) -> str:
    """One-line verdict."""
    failed = [r for r in results if not r.passed]
    if not failed:
        return (
            "PASS: the check passes"
            if len(results) == 1
            else f"PASS: all {len(results)} checks pass"
        )
    return (
        f"FAIL: {len(failed)} of {len(results)} checks failed; first: "
        f"{failed[0].name}: {failed[0].detail}"
    )


def check_table(
    results: Sequence[CheckResult],
    title: str,
    source: str,
    *,
    color: bool | None = None,
    all_rows: bool = False,
    bands: bool = False,
) -> str:
    """Human-readable report of ``eli-vib check``: failures first, in red.

    Long lists are summarised (the first and last rows of the failures and
    of the passes) unless ``all_rows``. A failing ground check's band table
    follows (:func:`band_table`), and with ``bands`` every ground check's.
    """
    from rich import box  # deferred with rich (see report.common.render)
    from rich.padding import Padding
    from rich.table import Table

    def draw(console: Console) -> None:
        heading(console, title, source)
        t = Table(box=box.SIMPLE_HEAD, title="Design checks", title_justify="left")
        t.add_column("", no_wrap=True)
        t.add_column("check", no_wrap=True)
        t.add_column("value", justify="right")
        t.add_column("limit", justify="right")
        t.add_column("margin", justify="right")
        failed = [r for r in results if not r.passed]
        for group in (failed, [r for r in results if r.passed]):
            rows, hidden = shown_rows(len(group), all_rows, CHECK_ROWS)
            for i in rows:
                if hidden and i == len(group) - CHECK_ROWS:
                    word = "passing" if group[0].passed else "failing"
                    t.add_row("", f"... {hidden:,} more {word} checks (--all)")
                r = group[i]
                digits = distinct_digits(r.value, r.limit)
                t.add_row(
                    "pass" if r.passed else "FAIL",
                    r.name if r.case is None else f"{r.name} ({r.case})",
                    check_quantity(r.kind, r.value, digits),
                    check_quantity(r.kind, r.limit, digits),
                    margin_text(r.margin),
                    style=None if r.passed else "red",
                )
        console.print(t)
        if failed:
            console.print("Why they fail:")
            rows, hidden = shown_rows(len(failed), all_rows, CHECK_ROWS)
            for i in rows:  # wrapped lines keep the indent
                if hidden and i == len(failed) - CHECK_ROWS:
                    console.print(f"  ... {hidden:,} more (--all)", style="red")
                r = failed[i]
                console.print(
                    Padding(f"{r.name}: {r.detail}", (0, 0, 0, 2)), style="red"
                )
            console.print()
        for r in results:
            if r.bands is not None and (bands or not r.passed):
                console.print(band_table(r, r.bands))
        v = verdict(results)
        console.print(
            v,
            style="bold green" if v.startswith("PASS") else "bold red",
            soft_wrap=True,
        )

    return render(draw, color=color)


def band_table(r: CheckResult, bands: BandResult) -> Any:
    """A ground check's bands as a rich Table, the governing band marked.

    Columns: band centre [Hz], the floor's, the response's and the limit's
    RMS velocity [µm/s] and their ratio; the governing band (the largest
    ratio, the check's value) is marked ``governing`` (red when it fails).
    """
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    t = Table(
        box=box.SIMPLE_HEAD,
        title=f"Bands of {r.name} (RMS velocity)",
        title_justify="left",
    )
    for col in ("band Hz", "floor µm/s", "response µm/s", "limit µm/s", "ratio"):
        t.add_column(col, justify="right")
    t.add_column("")
    worst = bands.governing
    for i, (f, g, v, lim, q) in enumerate(
        zip(
            bands.centre_hz,
            bands.floor,
            bands.response,
            bands.limit,
            bands.ratio,
            strict=True,
        )
    ):
        t.add_row(
            fmt(float(f)),
            "—" if math.isnan(g) else fmt(1e6 * float(g)),
            fmt(1e6 * float(v)),
            fmt(1e6 * float(lim)),
            fmt(float(q), 3),
            "governing" if i == worst else "",
            style=("red" if q > 1 else "bold") if i == worst else None,
        )
    return t


@dataclass(frozen=True)
class FileReport:
    """The outcome of ``check`` for one platform file.

    Attributes
    ----------
    source : str
        The file, as given.
    title : str
        The platform's name (or the file's stem).
    results : list of CheckResult or None
        The checks, failures first; None when the file is bad input.
    errors : list of str
        The input errors (positioned lines) of a bad file.
    warnings : list of str
        Warnings printed for the file.
    modal : ModalResult or None
        The modal analysis the checks were made on (for the chart).
    limits : Limits or None
        The limits checked (for the chart).
    """

    source: str
    title: str
    results: list[CheckResult] | None = None
    errors: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    modal: ModalResult | None = field(default=None, compare=False, repr=False)
    limits: Limits | None = field(default=None, compare=False, repr=False)

    @property
    def status(self) -> str:
        """``PASS``, ``FAIL`` or ``ERROR`` (bad input)."""
        if self.results is None:
            return "ERROR"
        return "FAIL" if any(not r.passed for r in self.results) else "PASS"


def files_payload(reports: Sequence[FileReport]) -> dict[str, Any]:
    """The JSON document of ``eli-vib check`` with several platform files.

    ``{"passed", "summary": {"files", "failed", "errors"}, "files": [...]}``:
    each entry is the one-file document (:func:`check_payload`), or
    ``{"source", "error": [lines]}`` for a file that is bad input.
    """
    files: list[dict[str, Any]] = []
    for r in reports:
        if r.results is None:
            files.append({"source": r.source, "passed": None, "error": r.errors})
        else:
            files.append(check_payload(r.results, r.source, r.warnings))
    return {
        "passed": all(r.status == "PASS" for r in reports),
        "eli_vib_version": __version__,
        "summary": {
            "files": len(reports),
            "failed": sum(r.status == "FAIL" for r in reports),
            "errors": sum(r.status == "ERROR" for r in reports),
        },
        "files": files,
    }


def files_table(
    reports: Sequence[FileReport],
    *,
    color: bool | None = None,
    all_rows: bool = False,
    bands: bool = False,
) -> str:
    """Each file's check table, then one summary row per file."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    parts = [
        check_table(
            r.results, r.title, r.source, color=color, all_rows=all_rows, bands=bands
        )
        for r in reports
        if r.results is not None
    ]

    def draw(console: Console) -> None:
        t = Table(box=box.SIMPLE_HEAD, title="Summary", title_justify="left")
        for col in ("", "platform", "checks", "failed"):
            t.add_column(
                col, justify="right" if col in ("checks", "failed") else "left"
            )
        for r in reports:
            checks = "—" if r.results is None else str(len(r.results))
            failed = (
                "—" if r.results is None else str(sum(not x.passed for x in r.results))
            )
            t.add_row(
                r.status,
                r.source,
                checks,
                failed,
                style=None if r.status == "PASS" else "red",
            )
        console.print(t)
        bad = [r for r in reports if r.status != "PASS"]
        console.print(
            f"{len(reports) - len(bad)} of {len(reports)} platforms pass",
            style="bold green" if not bad else "bold red",
        )

    return "\n".join([*parts, render(draw, color=color)])


def junit_files_xml(reports: Sequence[FileReport]) -> str:
    """JUnit XML with one testsuite per platform file (errors for bad input)."""
    suites = ET.Element("testsuites", name="eli-vib check")
    tests = failures = errors = 0
    for r, name in zip(reports, suite_names(reports), strict=True):
        if r.results is None:
            _error_suite(suites, r.errors, r.source, name)
            tests, errors = tests + 1, errors + 1
        else:
            _suite(suites, r.results, name, r.source)
            tests += len(r.results)
            failures += sum(not x.passed for x in r.results)
    suites.set("tests", str(tests))
    suites.set("failures", str(failures))
    suites.set("errors", str(errors))
    return _xml(suites)


def suite_names(reports: Sequence[FileReport]) -> list[str]:
    """The name of each file's testsuite, distinct (CI tools merge equal names).

    ``eli-vib check: <title>`` (the source for bad input); a title that
    several files share gets the file's name, or its path where the names
    are the same too, or a number where it is the same file.
    """
    names = [r.title if r.results is not None else r.source for r in reports]
    shared = Counter(names)
    for tag in (lambda r: Path(r.source).name, lambda r: r.source):
        tagged = [
            f"{n} ({tag(r)})" if shared[n] > 1 and r.results is not None else n
            for n, r in zip(names, reports, strict=True)
        ]
        if len(set(tagged)) == len(tagged):
            break
    count: Counter[str] = Counter()
    out = []
    for n in tagged:
        count[n] += 1
        out.append(f"eli-vib check: {n}" + (f" #{count[n]}" if count[n] > 1 else ""))
    return out


def junit_error_xml(lines: Sequence[str], source: str) -> str:
    """JUnit XML for a check that could not run: one testcase in error."""
    return junit_files_xml([FileReport(source, source, None, list(lines))])


def junit_xml(results: Sequence[CheckResult], title: str, source: str) -> str:
    """JUnit XML: one testcase per check, failures with their message."""
    return junit_files_xml([FileReport(source, title, list(results))])


def _xml(root: ET.Element) -> str:
    ET.indent(root)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        + ET.tostring(root, encoding="unicode")
        + "\n"
    )


def _error_suite(
    parent: ET.Element, lines: Sequence[str], source: str, name: str
) -> None:
    suite = ET.SubElement(
        parent,
        "testsuite",
        name=name,
        tests="1",
        failures="0",
        errors="1",
        skipped="0",
        time="0",
    )
    case = ET.SubElement(
        suite, "testcase", classname="eli_vib.input", name="read the input", time="0"
    )
    err = ET.SubElement(
        case, "error", message=lines[0] if lines else "bad input", type="InputError"
    )
    err.text = "\n".join(lines)


def _suite(
    parent: ET.Element, results: Sequence[CheckResult], name: str, source: str
) -> None:
    failed = sum(not r.passed for r in results)
    suite = ET.SubElement(
        parent,
        "testsuite",
        name=name,
        tests=str(len(results)),
        failures=str(failed),
        errors="0",
        skipped="0",
        time="0",
    )
    props = ET.SubElement(suite, "properties")
    ET.SubElement(props, "property", name="source", value=source)
    ET.SubElement(props, "property", name="eli_vib_version", value=__version__)
    for r in results:
        case = ET.SubElement(
            suite, "testcase", classname=f"eli_vib.{r.kind}", name=r.name, time="0"
        )
        unit = CHECK_UNITS.get(r.kind, "")
        text = (
            f"value={fmt(r.value, 6)} limit={fmt(r.limit, 6)} unit={unit} "
            f"margin={margin_text(r.margin)}"
        )
        if r.passed:
            ET.SubElement(case, "system-out").text = f"{r.detail} ({text})"
        else:
            fail = ET.SubElement(
                case, "failure", message=r.detail, type="DesignCheckFailed"
            )
            fail.text = text
