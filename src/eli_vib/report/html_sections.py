"""The sections of the design-review report, from the commands' JSON trees.

Each function takes what ``eli-vib <command> --format json`` writes (parsed),
the plain-text tables and the pictures (inline SVG, None without
matplotlib), and returns a :class:`~eli_vib.report.html.Section`. Every text
from the input goes through :func:`~eli_vib.report.html.esc`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from eli_vib import DOF_NAMES
from eli_vib.report.html import (
    Cell,
    Section,
    esc,
    listing,
    number,
    paragraph,
    picture,
    preformatted,
    status,
    table,
)

Tree = dict[str, Any]
"""A parsed JSON document of eli-vib."""


@dataclass(frozen=True)
class InputFile:
    """A file the report read: its role, path, size and SHA-256."""

    role: str
    path: str
    size: int
    sha256: str
    text: str | None = None
    """Shown with line numbers (the platform and limits YAML)."""


@dataclass(frozen=True)
class Part:
    """An optional analysis of the report: its table text, pictures, or why not.

    ``pictures`` are (caption, inline SVG or None without matplotlib).
    """

    text: str = ""
    pictures: Sequence[tuple[str, str | None]] = ()
    problem: str = ""


def inputs_section(files: Sequence[InputFile]) -> Section:
    """The files read, with their SHA-256; the YAML files with line numbers."""
    rows = [
        [
            esc(f.role),
            f'<span class="mono">{esc(f.path)}</span>',
            f"{f.size:,}",
            f'<span class="hash">{esc(f.sha256)}</span>',
        ]
        for f in files
    ]
    body = table(["role", "file", "bytes", "SHA-256"], rows, [False, False, True])
    for f in files:
        if f.text is not None:
            body += f"<h3>{esc(f.path)}</h3>\n{listing(f.text)}"
    return Section("inputs", "Inputs", body)


def model_section(svg: str | None) -> Section:
    """The picture of the model (supports, points, CM, footprint)."""
    caption = "The model in three views: supports, named points and the CM."
    return Section("model", "The model", picture(svg, caption, "fig-model"))


def modes_section(modal: Tree, svg: str | None) -> Section:
    """The modal table (frequency, label, energy split), decoupling, mode shapes."""
    head = ["mode", "f [Hz]", "ω [rad/s]", "label", *(f"{d} %" for d in DOF_NAMES)]
    rows: list[list[Cell]] = []
    for m in modal["modes"]:
        label = esc(m["label"]) + (" (unstable)" if m.get("unstable") else "")
        energy = [number(100.0 * float(m["energy"][d]), 3) for d in DOF_NAMES]
        rows.append(
            [
                str(m["index"]),
                number(m["frequency_hz"], 5),
                number(m["omega_rad_s"], 5),
                label,
                *energy,
            ]
        )
    body = table(head, rows, [True, True, True, False, *[True] * 6])
    groups = modal.get("groups") or []
    if len(groups) <= 1:
        body += paragraph("DOF groups: none decouple; all six DOF are coupled.")
    else:
        text = "  ".join("(" + ", ".join(g) + ")" for g in groups)
        body += paragraph(f"Decoupled DOF groups: {text}.")
    for pair in modal.get("repeated_modes") or []:
        body += paragraph(f"Repeated modes: {pair}.", "note")
    body += "<h3>Mode shapes</h3>\n"
    caption = (
        "Each mode in three views (top, front, side): the body displaced by the "
        "scaled mode shape over its undeformed outline (grey, dashed)."
    )
    body += picture(svg, caption, "fig-modes")
    return Section("modes", "Modes", body)


STABILITY_ROWS = (
    ("load_factor", "load factor (it tips at this many times its weight)", ""),
    ("frequency_lowering", "largest lowering of a frequency by the weight", "%"),
    ("stiffness_factor_at_limit", "stiffness factor at the stability limit", ""),
    ("cm_height_m", "CM height above the supports", "m"),
    ("critical_cm_height_m", "critical CM height", "m"),
    ("narrowest_spacing_m", "narrowest support spacing", "m"),
    ("critical_spacing_factor", "critical spacing factor", ""),
)
"""The stability entries shown: JSON key, what it is, unit."""


def statics_section(modal: Tree, gravity: str | None) -> Section:
    """Static deflection, support loads, the valves, stability and gravity."""
    body = ""
    static = modal.get("static")
    if static:
        body += "<h3>Static deflection under gravity</h3>\n"
        q = static.get("deflection", {})
        deflection = [
            [esc(d), number(q.get(d)), "m" if i < 3 else "rad"]
            for i, d in enumerate(DOF_NAMES)
        ]
        body += table(["DOF", "deflection", "unit"], deflection, [False, True])
        body += (
            "<h3>Support loads under gravity (own axes; z &gt; 0: compression)</h3>\n"
        )
        rows: list[list[Cell]] = []
        for s in static.get("supports", []):
            r = s.get("reaction", {})
            tension: Cell = ("fail", "tension") if s.get("tension") else "compression"
            rows.append(
                [
                    esc(s["name"]),
                    number(r.get("x")),
                    number(r.get("y")),
                    number(r.get("z")),
                    tension,
                ]
            )
        body += table(
            ["support", "Fx [N]", "Fy [N]", "Fz [N]", "state"],
            rows,
            [False, *[True] * 3],
        )
    valves = modal.get("valves") or []
    if valves:
        body += "<h3>Levelling valves (air springs)</h3>\n"
        body += paragraph(
            "The valves level the platform: its height under the weight is the "
            "valves', not a spring deflection."
        )
        rows = [
            [
                esc(v.get("valve")),
                esc(", ".join(v.get("members", []))),
                number(v.get("load_n")),
                number(v.get("pressure_pa")),
                number(v.get("stiffness_n_m")),
            ]
            for v in valves
        ]
        head = ["valve", "air springs", "load [N]", "pressure [Pa]", "stiffness [N/m]"]
        body += table(head, rows, [False, False, True, True, True])
    body += "<h3>Stability and the gravity effect</h3>\n"
    if gravity:
        body += paragraph(gravity)
    st = modal.get("stability")
    if st:
        cell = status(bool(st.get("stable")))
        values: list[list[Cell]] = [["stable under its weight", cell, ""]]
        for key, what, unit in STABILITY_ROWS:
            if key in st:
                value = st[key]
                if unit == "%" and isinstance(value, (int, float)):
                    value = 100.0 * value
                values.append([esc(what), number(value), unit])
        body += table(["quantity", "value", "unit"], values, [False, True])
        for mode in st.get("unstable_modes") or []:
            body += paragraph(f"diverging motion: {_flat(mode)}", "note")
    elif not gravity:
        body += paragraph(
            "The weight's load stiffness is left out (gravity_stiffness: false).",
            "note",
        )
    return Section("statics", "Static loads, stability and gravity", body)


def _flat(value: Any) -> str:
    """A small JSON value as one line of text."""
    if isinstance(value, dict):
        return ", ".join(f"{k} {_flat(v)}" for k, v in value.items())
    if isinstance(value, list):
        return "[" + ", ".join(_flat(v) for v in value) + "]"
    return str(number(value)) if isinstance(value, float) else str(value)


def part_section(anchor: str, title: str, part: Part, absent: str = "") -> Section:
    """A section of an optional analysis: its pictures and its table text."""
    if part.problem:
        return Section(anchor, title, paragraph(part.problem, "fail"))
    if not part.text and not part.pictures:
        return Section(anchor, title, paragraph(absent, "note"))
    body = "".join(
        picture(svg, caption, f"fig-{anchor}-{i + 1}", "")
        for i, (caption, svg) in enumerate(part.pictures)
    )
    return Section(anchor, title, body + (preformatted(part.text) if part.text else ""))


SUMMARY_LINES = 12
"""Most failing checks listed under the verdict (the Checks section has all)."""


def summary(check: Tree | None, errors: Sequence[str]) -> str:
    """Why the design fails, under the verdict: each failing check's detail."""
    lines = list(errors)
    if check is not None:
        lines += [
            f"{c['name']}: {c['detail']}" for c in check["checks"] if not c["passed"]
        ]
    if not lines:
        return ""
    items = "".join(f"<li>{esc(line)}</li>" for line in lines[:SUMMARY_LINES])
    more = len(lines) - SUMMARY_LINES
    tail = f'<li><a href="#checks">{more} more</a></li>' if more > 0 else ""
    return f'<ul class="summary">{items}{tail}</ul>\n'


def checks_section(
    check: Tree | None, errors: Sequence[str], pictures: Part, absent: str
) -> Section:
    """The verdict, every check (failures first), the chart, the failing bands."""
    if check is None and not errors:
        return Section("checks", "Checks", paragraph(absent, "note"))
    body = "".join(paragraph(e, "fail") for e in errors)
    if check is None:
        return Section("checks", "Checks", body)
    summary = check.get("summary", {})
    failed, total = summary.get("failed", 0), summary.get("checks", 0)
    verdict = f"{failed} of {total} checks failed" if failed else "every check passes"
    body += paragraph(verdict, "fail" if failed else "pass")
    rows = [
        [
            status(bool(c["passed"])),
            esc(c["name"]),
            _with_unit(c["value"], c),
            _with_unit(c["limit"], c),
            _margin(c.get("margin")),
            esc(c["detail"]),
        ]
        for c in check["checks"]
    ]
    body += table(
        ["", "check", "value", "limit", "margin", "detail"],
        rows,
        [False, False, True, True, True, False],
    )
    for caption, svg in pictures.pictures:
        body += picture(svg, caption, "fig-checks")
    for c in check["checks"]:
        if c.get("bands") and not c["passed"]:
            body += f"<h3>Bands of {esc(c['name'])}</h3>\n" + band_table(c["bands"])
    return Section("checks", "Checks", body)


def _with_unit(value: Any, c: Tree) -> str:
    """A check's value or limit with its unit (µm/s for a velocity)."""
    unit = c.get("unit", "")
    if unit == "m/s" and isinstance(value, (int, float)):
        return f"{number(1e6 * value)} µm/s"
    return f"{number(value)} {esc(unit) if unit not in ('', '1') else ''}".rstrip()


def _margin(margin: Any) -> str:
    """A check's margin as a percentage."""
    if isinstance(margin, (int, float)):
        return f"{number(100.0 * margin, 3)} %"
    return number(margin)


def band_table(bands: Sequence[Tree]) -> str:
    """The one-third-octave bands of a response limit, the governing band marked.

    Velocities in µm/s RMS (the JSON's are m/s); the governing band has the
    largest ratio.
    """
    ratios = [_float(b.get("ratio")) for b in bands]
    worst = max(range(len(bands)), key=lambda i: ratios[i]) if bands else -1

    def um(v: Any) -> str:
        return number(None if v is None else 1e6 * _float(v))

    rows = [
        [
            number(b["centre_hz"]),
            um(b.get("floor")),
            um(b.get("response")),
            um(b.get("limit")),
            number(b.get("ratio"), 3),
            "governing" if i == worst else "",
        ]
        for i, b in enumerate(bands)
    ]
    marks = ["governing" if i == worst else "" for i in range(len(bands))]
    head = [
        "centre [Hz]",
        "floor [µm/s]",
        "response [µm/s]",
        "limit [µm/s]",
        "ratio [-]",
        "",
    ]
    return table(head, rows, [True] * 5, marks)


def _float(value: Any) -> float:
    """A JSON number (``"inf"`` included) as a float; None as NaN."""
    return float("nan") if value is None else float(value)


def warnings_section(lines: Sequence[str]) -> Section:
    """Every warning of the analyses, once each."""
    if not lines:
        return Section("warnings", "Warnings", paragraph("No warnings.", "note"))
    items = "".join(f"<li>{esc(w)}</li>" for w in lines)
    return Section("warnings", "Warnings", f"<ul>{items}</ul>\n")
