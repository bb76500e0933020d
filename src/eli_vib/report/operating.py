"""Writers of the response at operating frequencies (``sweep --at-hz``).

The same entries appear under ``operating`` in a normal sweep's JSON and as
a table of its report when the file's excitations give a ``frequency_hz``.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import AXES, DOF_NAMES, __version__
from eli_vib.analysis.operating import OperatingResult
from eli_vib.report.common import fmt, jsonable, render
from eli_vib.report.drives import drive_payload, drives_text
from eli_vib.report.plain import PIPE_WIDTH, Part, Table, Unwrapped, draw, plain

if TYPE_CHECKING:
    from rich.console import Console

UNITS = (
    "SI: displacement m or rad, velocity m/s, acceleration m/s^2, force N; "
    "x(t) = Re(X exp(i omega t)), phase_deg of X relative to the excitation "
    "(positive: a lead)"
)


def _phasor(z: complex) -> dict[str, Any]:
    """``{amplitude, phase_deg}`` of one complex amplitude (inf: phase null)."""
    amp = abs(z)
    phase = float(np.degrees(np.angle(z))) if np.isfinite(amp) else float("nan")
    return {"amplitude": jsonable(amp), "phase_deg": jsonable(phase)}


def _axes(values: np.ndarray) -> dict[str, dict[str, Any]]:
    """``{x: {amplitude, phase_deg}, y: ..., z: ...}`` of one (3,) row."""
    return {a: _phasor(complex(values[j])) for j, a in enumerate(AXES)}


def operating_entries(result: OperatingResult) -> list[dict[str, Any]]:
    """``[{frequency_hz, (speed_rpm), response, points, supports}]``, one per frequency.

    ``response.{DOF}``, ``points.NAME.displacement|velocity|acceleration.{x,y,z}``
    and ``supports.NAME.deformation|force.{x,y,z}`` each hold the complex
    amplitude as ``{amplitude, phase_deg}`` (support axes: the support's own).
    """
    rpm = result.speed_rpm
    out = []
    for k, f in enumerate(result.frequency_hz):
        entry: dict[str, Any] = {"frequency_hz": float(f)}
        if rpm is not None:
            entry["speed_rpm"] = float(rpm[k])
        entry["response"] = {
            n: _phasor(complex(result.response[k, i])) for i, n in enumerate(DOF_NAMES)
        }
        entry["points"] = {
            name: {q: _axes(m[q][k]) for q in m} for name, m in result.points.items()
        }
        entry["supports"] = {
            name: {q: _axes(v[q][k]) for q in ("deformation", "force")}
            for name, v in result.supports.items()
        }
        out.append(entry)
    return out


def operating_document(result: OperatingResult, source: str) -> dict[str, Any]:
    """The JSON document of ``eli-vib sweep --at-hz``.

    Keys: ``source, eli_vib_version, units, excitation.drives,
    natural_frequency_hz, operating: [...]`` (:func:`operating_entries`),
    ``warnings``.
    """
    return {
        "source": source,
        "eli_vib_version": __version__,
        "units": UNITS,
        "excitation": {"drives": [drive_payload(d) for d in result.drives]},
        "natural_frequency_hz": result.natural_hz,
        "operating": operating_entries(result),
        "warnings": result.warnings,
    }


def _number(v: Any) -> str:
    """A CSV cell: ten significant digits, ``inf``, or empty for none."""
    if v is None:
        return ""
    return "inf" if v == "inf" else f"{v:.10g}"


def operating_csv(result: OperatingResult) -> str:
    """One row per frequency: ``frequency_hz``, ``X_amplitude [m]``, ``X_phase_deg``."""
    header = ["frequency_hz"]
    rpm = result.speed_rpm
    if rpm is not None:
        header.append("speed_rpm")
    for i, n in enumerate(DOF_NAMES):
        header += [f"{n}_amplitude [{'m' if i < 3 else 'rad'}]", f"{n}_phase_deg"]
    lines = [",".join(header)]
    for k, f in enumerate(result.frequency_hz):
        row = [_number(float(f))] + ([] if rpm is None else [_number(float(rpm[k]))])
        for i in range(6):
            p = _phasor(complex(result.response[k, i]))
            row += [_number(p["amplitude"]), _number(p["phase_deg"])]
        lines.append(",".join(row))
    return "\n".join(lines) + "\n"


def _amp(z: complex) -> str:
    """The amplitude of a complex amplitude (``inf`` unbounded)."""
    amp = abs(z)
    return "inf" if not np.isfinite(amp) else fmt(amp)


def _phase(z: complex) -> str:
    """Its phase [deg], one decimal (``-`` where there is none)."""
    if not np.isfinite(abs(z)) or z == 0:
        return "-"
    return f"{float(np.degrees(np.angle(z))):.1f}"


def _where(result: OperatingResult, k: int) -> str:
    """``25`` or ``25 (1500 rpm)``: the frequency [Hz] of row ``k``."""
    f = f"{result.frequency_hz[k]:.6g}"
    rpm = result.speed_rpm
    return f if rpm is None else f"{f} ({rpm[k]:.6g} rpm)"


def dof_table(result: OperatingResult, title: str) -> Table:
    """Each moving DOF's complex amplitude at each frequency, one row each."""
    moving = [i for i in range(6) if np.any(np.abs(result.response[:, i]) > 0)]
    rows = []
    for k in range(len(result.frequency_hz)):
        for i in moving:
            z = complex(result.response[k, i])
            unit = "m" if i < 3 else "rad"
            rows.append(
                [_where(result, k), DOF_NAMES[i], f"{_amp(z)} {unit}", _phase(z)]
            )
    cols = [("f [Hz]", "left"), ("DOF", "left"), ("amplitude", "right")]
    return Table(
        title,
        [*((c, j, False) for c, j in cols), ("phase [deg]", "right", False)],
        rows,
    )


def point_table(result: OperatingResult) -> Table:
    """Each point's displacement (amplitude, phase), velocity and acceleration."""
    rows = []
    for k in range(len(result.frequency_hz)):
        for name, m in result.points.items():
            u, v, a = (m[q][k] for q in ("displacement", "velocity", "acceleration"))
            for j, ax in enumerate(AXES):
                if abs(u[j]) > 0:
                    cells = [_amp(u[j]), _phase(u[j]), _amp(v[j]), _amp(a[j])]
                    rows.append([_where(result, k), name, ax, *cells])
    left = [(c, "left", False) for c in ("f [Hz]", "point", "axis")]
    right = [
        (c, "right", False)
        for c in (
            "displacement [m]",
            "phase [deg]",
            "velocity [m/s]",
            "acceleration [m/s²]",
        )
    ]
    title = "Points (velocity and acceleration lead the displacement by 90, 180 deg)"
    return Table(title, left + right, rows)


def support_table(result: OperatingResult) -> Table:
    """Each support's stroke and force into the floor (own axes)."""
    rows = []
    for k in range(len(result.frequency_hz)):
        for name, v in result.supports.items():
            s, f = v["deformation"][k], v["force"][k]
            for j, ax in enumerate(AXES):
                if abs(s[j]) > 0:
                    cells = [_amp(s[j]), _phase(s[j]), _amp(f[j]), _phase(f[j])]
                    rows.append([_where(result, k), name, ax, *cells])
    left = [(c, "left", False) for c in ("f [Hz]", "support", "axis")]
    right = [
        (c, "right", False)
        for c in ("stroke [m]", "phase [deg]", "force to floor [N]", "phase [deg]")
    ]
    return Table("Supports (own axes)", left + right, rows)


def operating_parts(result: OperatingResult, title: str) -> list[Part]:
    """The DOF, point and support tables of ``result``."""
    parts: list[Part] = [dof_table(result, title)]
    if result.points:
        parts.append(point_table(result))
    parts.append(support_table(result))
    return parts


def print_parts(console: Console, parts: Sequence[Part]) -> None:
    """Draw ``parts`` with rich (a report that rich draws anyway: the sweep's)."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table as RichTable

    for part in parts:
        if not isinstance(part, Table):
            console.print(part if isinstance(part, str) else part.text)
            continue
        table = RichTable(box=box.SIMPLE_HEAD, title=part.title, title_justify="left")
        for header, justify, no_wrap in part.columns:
            table.add_column(header, justify=justify, no_wrap=no_wrap)  # type: ignore[arg-type]
        for row in part.rows:
            table.add_row(*row)
        console.print(table)


def operating_table(
    result: OperatingResult, source: str, name: str | None, *, color: bool | None = None
) -> str:
    """Human-readable report of ``eli-vib sweep --at-hz``.

    Off a terminal laid out by :mod:`eli_vib.report.plain` (as rich lays it
    out, without importing rich); on a terminal, rich draws it.
    """
    title = name or Path(source).stem
    n = len(result.frequency_hz)
    parts: list[Part] = [
        Unwrapped("excitation: " + drives_text(result.drives)),
        "harmonic convention: x(t) = Re(X exp(i ω t)); a phase is a lead over the "
        "excitation",
        *operating_parts(
            result, f"Response at {n} operating frequenc{'y' if n == 1 else 'ies'}"
        ),
    ]
    tty = sys.stdout.isatty() if color is None else color
    if not tty:
        text = plain(title, source, parts, PIPE_WIDTH)
        if text is not None:
            return text
    return render(lambda console: draw(console, title, source, parts), color=color)
