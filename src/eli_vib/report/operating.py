"""Writers of the response at operating frequencies (``sweep --at-hz``).

The same entries appear under ``operating`` in a normal sweep's JSON and as
a table of its report when the file's excitations give a ``frequency_hz``.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import AXES, DOF_NAMES, __version__
from eli_vib.analysis.sweep import OperatingResult, SweepResult
from eli_vib.physics.unbalance import split
from eli_vib.report.common import fmt, heading, jsonable, render
from eli_vib.report.drives import drive_payload, drive_text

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


def operating_csv(result: OperatingResult) -> str:
    """One row per frequency: ``frequency_hz``, ``X_amplitude [m]``, ``X_phase_deg``."""
    header = ["frequency_hz"]
    if result.speed_rpm is not None:
        header.append("speed_rpm")
    for i, n in enumerate(DOF_NAMES):
        header += [f"{n}_amplitude [{'m' if i < 3 else 'rad'}]", f"{n}_phase_deg"]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for k, f in enumerate(result.frequency_hz):
        row = [f"{f:.10g}"]
        if result.speed_rpm is not None:
            row.append(f"{result.speed_rpm[k]:.10g}")
        for i in range(6):
            p = _phasor(complex(result.response[k, i]))
            row += ["inf" if p["amplitude"] == "inf" else f"{p['amplitude']:.10g}"]
            row += ["" if p["phase_deg"] is None else f"{p['phase_deg']:.10g}"]
        w.writerow(row)
    return buf.getvalue()


def _cell(z: complex) -> str:
    """``1.234e-05 ∠ -37.2°`` (amplitude and phase of a complex amplitude)."""
    amp = abs(z)
    if not np.isfinite(amp):
        return "inf"
    if amp == 0:
        return "0"
    return f"{fmt(amp)} ∠ {float(np.degrees(np.angle(z))):.1f}°"


def _where(result: OperatingResult, k: int) -> str:
    """``25 Hz`` or ``25 Hz (1500 rpm)``."""
    f = f"{result.frequency_hz[k]:.6g} Hz"
    rpm = result.speed_rpm
    return f if rpm is None else f"{f} ({rpm[k]:.6g} rpm)"


def dof_table(result: OperatingResult, title: str) -> Any:
    """Each moving DOF's complex amplitude at each frequency, one row each."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    moving = [i for i in range(6) if np.any(np.abs(result.response[:, i]) > 0)]
    table = Table(box=box.SIMPLE_HEAD, title=title, title_justify="left")
    for col, just in (("f", "left"), ("DOF", "left"), ("amplitude", "right")):
        table.add_column(col, justify=just)  # type: ignore[arg-type]
    table.add_column("phase [°]", justify="right")
    for k in range(len(result.frequency_hz)):
        for i in moving:
            z = complex(result.response[k, i])
            p = _phasor(z)
            unit = "m" if i < 3 else "rad"
            phase = "—" if p["phase_deg"] is None else f"{p['phase_deg']:.1f}"
            table.add_row(
                _where(result, k), DOF_NAMES[i], f"{fmt(abs(z))} {unit}", phase
            )
    return table


RUNUP_ROWS = 13
"""Speeds in the run-up table (evenly spaced in rpm, the nearest grid point)."""


def runup_table(result: SweepResult) -> Any:
    """Response and support forces against shaft speed (a run-up).

    One row per speed: the unbalance force ``U omega^2``, each moving
    translation of the CM, and the largest support force (any support, any
    own axis) with its support.
    """
    from rich import box
    from rich.table import Table

    rpm = result.speed_rpm
    assert rpm is not None
    want = np.linspace(rpm[0], rpm[-1], RUNUP_ROWS)
    rows = sorted({int(np.argmin(np.abs(rpm - w))) for w in want})
    omega = 2 * np.pi * result.frequency_hz[rows]
    rotating = split(result.drives)[1]
    u_total = abs(sum(d.amplitude for d in rotating if d.index == rotating[0].index))
    table = Table(
        box=box.SIMPLE_HEAD,
        title="Run-up: response and support forces against speed",
        title_justify="left",
    )
    for col in ("speed [rpm]", "f [Hz]", "unbalance force [N]"):
        table.add_column(col, justify="right")
    moving = [i for i in range(3) if np.any(np.abs(result.response[:, i]) > 0)]
    for i in moving:
        table.add_column(f"{DOF_NAMES[i]} [m]", justify="right")
    table.add_column("largest support force [N]", justify="right")
    assert result.supports is not None
    names = list(result.supports)
    forces = np.stack(
        [np.abs(result.supports[n]["force"][rows]) for n in names]
    )  # (n_support, n_rows, 3)
    top = forces.max(axis=2)
    for k, row in enumerate(rows):
        s = int(np.argmax(top[:, k]))
        table.add_row(
            f"{rpm[row]:.6g}",
            f"{result.frequency_hz[row]:.5g}",
            fmt(u_total * omega[k] ** 2),
            *(fmt(abs(result.response[row, i])) for i in moving),
            f"{fmt(top[s, k])} ({names[s]})",
        )
    return table


def point_table(result: OperatingResult) -> Any:
    """Each point's displacement (amplitude, phase), velocity and acceleration."""
    from rich import box
    from rich.table import Table

    table = Table(
        box=box.SIMPLE_HEAD, title="Points (amplitude ∠ phase)", title_justify="left"
    )
    for col in ("f", "point", "axis"):
        table.add_column(col)
    for col in ("displacement [m]", "velocity [m/s]", "acceleration [m/s²]"):
        table.add_column(col, justify="right")
    for k in range(len(result.frequency_hz)):
        for name, m in result.points.items():
            u, v, a = (m[q][k] for q in ("displacement", "velocity", "acceleration"))
            for j, ax in enumerate(AXES):
                if abs(u[j]) > 0:
                    row = (_cell(u[j]), _cell(v[j]), _cell(a[j]))
                    table.add_row(_where(result, k), name, ax, *row)
    return table


def support_table(result: OperatingResult) -> Any:
    """Each support's stroke and force into the floor (own axes)."""
    from rich import box
    from rich.table import Table

    table = Table(
        box=box.SIMPLE_HEAD,
        title="Supports (own axes; amplitude ∠ phase)",
        title_justify="left",
    )
    for col in ("f", "support", "axis"):
        table.add_column(col)
    for col in ("stroke [m]", "force to floor [N]"):
        table.add_column(col, justify="right")
    for k in range(len(result.frequency_hz)):
        for name, v in result.supports.items():
            s, f = v["deformation"][k], v["force"][k]
            for j, ax in enumerate(AXES):
                if abs(s[j]) > 0:
                    table.add_row(_where(result, k), name, ax, _cell(s[j]), _cell(f[j]))
    return table


def print_operating(console: Console, result: OperatingResult, title: str) -> None:
    """The DOF, point and support tables of ``result``."""
    console.print(dof_table(result, title))
    if result.points:
        console.print(point_table(result))
    console.print(support_table(result))


def operating_table(
    result: OperatingResult, source: str, name: str | None, *, color: bool | None = None
) -> str:
    """Human-readable report of ``eli-vib sweep --at-hz``."""

    def draw(console: Console) -> None:
        heading(console, name or Path(source).stem, source)
        console.print(
            "excitation: " + "; ".join(drive_text(d) for d in result.drives),
            soft_wrap=True,
        )
        console.print(
            "harmonic convention: x(t) = Re(X e^{iωt}); a phase is a lead over "
            "the excitation"
        )
        n = len(result.frequency_hz)
        title = f"Response at {n} operating frequenc{'y' if n == 1 else 'ies'}"
        print_operating(console, result, title + " (amplitude ∠ phase)")

    return render(draw, color=color)
