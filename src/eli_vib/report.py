"""Writers for every output format: rich tables, JSON, CSV, JUnit XML.

The CLI picks a writer by ``--format``; writers take library results and
return text, so that ``--output`` can write it atomically. rich is imported
only by the table writers.
"""

from __future__ import annotations

import io
import json
import math
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import DOF_NAMES, __version__

if TYPE_CHECKING:
    from rich.console import Console

    from eli_vib.analysis import ModalResult
    from eli_vib.checks import CheckResult
    from eli_vib.sweep import SweepResult


# --- plumbing -------------------------------------------------------------


def finite_or_none(value: float) -> float | str | None:
    """JSON-safe number: +-inf become the strings "inf"/"-inf", NaN null."""
    if math.isnan(value):
        return None
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return float(value)


def jsonable(obj: Any) -> Any:
    """Convert numpy arrays and non-finite floats for strict JSON."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return finite_or_none(float(obj))
    return obj


def to_json(payload: dict[str, Any]) -> str:
    """Serialise a payload as strict JSON (no NaN or Infinity literals)."""
    return json.dumps(jsonable(payload), indent=2, allow_nan=False) + "\n"


def write_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename.

    A reader never sees a half-written file, and a failure leaves any
    previous file untouched.
    """

    def write(tmp: Path) -> None:
        with tmp.open("w", encoding="utf-8", newline="") as fh:
            fh.write(text)

    replace_atomic(path, write)


def replace_atomic(path: str | Path, write: Callable[[Path], object]) -> None:
    """Let ``write`` fill a temporary file beside ``path``, then rename it.

    The temporary file keeps the suffix of ``path`` (so writers that pick a
    format from it work), gets the permissions a new file would get (or
    those of the file it replaces) and is removed if anything fails.
    """
    import stat
    import tempfile

    target = Path(path)
    if target.exists() and not stat.S_ISREG(target.stat().st_mode):
        # A device or a pipe (/dev/null, /dev/stdout): write into it; it cannot
        # be replaced, and must not be.
        write(target)
        return
    if target.is_symlink():  # write where the link points, keep the link
        target = target.resolve()
    directory = target.parent if str(target.parent) else Path(".")
    fd, name = tempfile.mkstemp(
        prefix=f".{target.stem}.", suffix=f".tmp{target.suffix}", dir=directory
    )
    os.close(fd)
    tmp = Path(name)
    try:
        write(tmp)
        if target.exists():
            os.chmod(tmp, target.stat().st_mode & 0o777)
        else:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def render(draw: Callable[[Console], None], *, color: bool | None = None) -> str:
    """Render rich output to text; colour only for a terminal."""
    from rich.console import Console

    tty = sys.stdout.isatty() if color is None else color
    buf = io.StringIO()
    width = None if tty else 120
    console = Console(
        file=buf,
        force_terminal=tty,
        color_system="auto" if tty else None,
        width=width or _terminal_width(),
        highlight=False,
        markup=False,
    )
    draw(console)
    text = buf.getvalue()
    if not tty:  # a pipe or a file: no padding to the console width
        text = "\n".join(line.rstrip() for line in text.split("\n"))
    return text


def _heading(console: Console, title: str, source: str) -> None:
    from rich.text import Text

    console.print(Text.assemble((title, "bold"), f"  ({source})"))


def _terminal_width() -> int:
    import shutil

    return max(shutil.get_terminal_size((120, 24)).columns, 100)


def fmt(value: float | None, digits: int = 4) -> str:
    """Compact number for tables (``digits`` significant figures)."""
    if value is None:
        return "—"
    if not math.isfinite(value):
        return "inf" if value > 0 else ("-inf" if value < 0 else "nan")
    return f"{value:.{digits}g}"


# --- modal ----------------------------------------------------------------


def modal_payload(result: ModalResult, source: str) -> dict[str, Any]:
    """The JSON document of ``eli-vib modal``.

    Keys (contract): ``name, source, modes[{index, frequency_hz, omega_rad_s,
    label, shape, energy, effective_mass}], groups, mass_matrix,
    stiffness_matrix`` and, for the symmetric layout, ``closed_form``.
    """
    sysm = result.system
    modes = result.modes
    out: dict[str, Any] = {
        "name": sysm.name,
        "source": source,
        "eli_vib_version": __version__,
        "units": "SI: m, kg, s, N, rad; frequency_hz in Hz, omega in rad/s",
        "modes": [],
        "groups": [[DOF_NAMES[i] for i in g] for g in result.groups],
        "mass_matrix": result.mass_matrix,
        "stiffness_matrix": result.stiffness_matrix,
        "damping_matrix": result.damping_matrix,
        "static": _static_payload(result),
        "warnings": result.warnings,
    }
    for j in range(len(modes.omega)):
        out["modes"].append(
            {
                "index": j + 1,
                "frequency_hz": float(modes.frequency_hz[j]),
                "omega_rad_s": float(modes.omega[j]),
                "label": modes.labels[j],
                "rigid_body": bool(modes.rigid[j]),
                "shape": dict(zip(DOF_NAMES, modes.shapes[:, j], strict=True)),
                "energy": dict(zip(DOF_NAMES, modes.energy[j], strict=True)),
                "effective_mass": dict(
                    zip(DOF_NAMES, modes.effective_mass[j], strict=True)
                ),
                "paper": result.paper_names[j],
            }
        )
    if result.closed_form is not None:
        out["closed_form"] = result.closed_form
    return out


def _static_payload(result: ModalResult) -> dict[str, Any] | None:
    if result.static_deflection is None or result.reactions is None:
        return None
    return {
        "deflection": dict(zip(DOF_NAMES, result.static_deflection, strict=True)),
        "supports": [
            {
                "name": n,
                "reaction": dict(zip("xyz", r, strict=True)),
                "tension": bool(r[2] < 0),
            }
            for n, r in zip(result.system.support_names, result.reactions, strict=True)
        ],
    }


def modal_table(
    result: ModalResult,
    source: str,
    *,
    matrices: bool = False,
    color: bool | None = None,
) -> str:
    """Human-readable report of ``eli-vib modal``."""
    from rich import box
    from rich.table import Table

    sysm = result.system
    modes = result.modes
    closed = result.closed_form

    def draw(console: Console) -> None:
        title = sysm.name or Path(source).stem
        layout = (
            f"symmetric layout a={fmt(sysm.symmetric.a)} b={fmt(sysm.symmetric.b)} "
            f"h={fmt(sysm.symmetric.h)} m"
            if sysm.symmetric is not None
            else f"{len(sysm.support_names)} supports"
        )
        _heading(console, title, source)
        console.print(f"mass {fmt(sysm.mass)} kg, {layout}")
        table = Table(
            box=box.SIMPLE_HEAD, title="Rigid-body modes", title_justify="left"
        )
        table.add_column("mode", justify="right")
        table.add_column("f [Hz]", justify="right")
        table.add_column("ω [rad/s]", justify="right")
        table.add_column("label")
        for s in DOF_NAMES:
            table.add_column(f"{s} %", justify="right")
        if closed is not None:
            table.add_column("paper [rad/s]", justify="left")
            table.add_column("rel. diff", justify="right")
        for j in range(len(modes.omega)):
            row = [
                str(j + 1),
                f"{modes.frequency_hz[j]:.4f}",
                f"{modes.omega[j]:.4f}",
                modes.labels[j] + (" (free)" if modes.rigid[j] else ""),
                *(_pct(e) for e in modes.energy[j]),
            ]
            if closed is not None:
                pn = result.paper_names[j]
                p = closed.get(pn) if pn else None
                if pn and p is not None and p > 0:
                    diff = abs(modes.omega[j] - p) / p
                    row += [f"{pn} = {p:.4f}", f"{diff:.1e}"]
                elif pn and p is not None:
                    row += [f"{pn} = 0", "—"]
                else:
                    row += ["—", "—"]
            table.add_row(*row)
        console.print(table)
        if len(result.groups) == 1:
            console.print("DOF groups: none decouple; all six DOF are coupled")
        else:
            console.print(
                "decoupled DOF groups: "
                + "  ".join(
                    "(" + ", ".join(DOF_NAMES[i] for i in g) + ")"
                    for g in result.groups
                )
            )
        if result.static_deflection is not None and result.reactions is not None:
            q = result.static_deflection
            console.print(
                "static deflection under gravity: "
                + ", ".join(
                    f"{n} = {fmt(v)} {'m' if i < 3 else 'rad'}"
                    for i, (n, v) in enumerate(zip(DOF_NAMES, q, strict=True))
                    if abs(v) > 1e-12 * max(np.abs(q).max(), 1e-300)
                ),
                soft_wrap=True,
            )
            console.print(_support_table(result))
        if matrices:
            console.print(
                _matrix_table("Mass matrix M [kg, kg m^2]", result.mass_matrix)
            )
            console.print(
                _matrix_table(
                    "Stiffness matrix K [N/m, N/rad, N m/rad]", result.stiffness_matrix
                )
            )
            if np.any(result.damping_matrix):
                console.print(
                    _matrix_table(
                        "Damping matrix C [N s/m, ...]", result.damping_matrix
                    )
                )

    return render(draw, color=color)


def _support_table(result: ModalResult) -> Any:
    """Static reaction of each support under gravity, along its own axes."""
    from rich import box
    from rich.table import Table

    assert result.reactions is not None
    t = Table(
        box=box.SIMPLE_HEAD,
        title="Support loads under gravity (own axes; z > 0: compression)",
        title_justify="left",
    )
    for col in ("support", "position [m]", "Fx [N]", "Fy [N]", "Fz [N]", ""):
        t.add_column(col, justify="left" if col in ("support", "") else "right")
    weight = result.system.mass * 9.80665
    for name, pos, r in zip(
        result.system.support_names,
        result.system.positions,
        result.reactions,
        strict=True,
    ):
        clean = np.where(np.abs(r) < 1e-12 * weight, 0.0, r)
        t.add_row(
            name,
            ", ".join(f"{v:g}" for v in pos),
            *(fmt(v) for v in clean),
            "TENSION" if r[2] < 0 else "",
            style="red" if r[2] < 0 else None,
        )
    return t


def _pct(e: float) -> str:
    v = 100.0 * e
    return "0" if abs(v) < 0.05 else f"{v:.1f}"


def _matrix_table(title: str, a: np.ndarray) -> Any:
    from rich import box
    from rich.table import Table

    t = Table(box=box.SIMPLE_HEAD, title=title, title_justify="left")
    t.add_column("")
    for s in DOF_NAMES:
        t.add_column(s, justify="right")
    for i, s in enumerate(DOF_NAMES):
        t.add_row(s, *(f"{v:.4g}" if v else "0" for v in a[i]))
    return t


# --- sweep ----------------------------------------------------------------

AXES = ("x", "y", "z")


def _amp_phase(z: np.ndarray) -> dict[str, list[Any]]:
    """Amplitude and phase [deg] lists; inf stays "inf", its phase is null."""
    amp = np.abs(z)
    with np.errstate(invalid="ignore"):
        phase = np.degrees(np.angle(z))
    phase = np.where(np.isfinite(amp), phase, np.nan)
    return {"amplitude": jsonable(amp), "phase_deg": jsonable(phase)}


def sweep_payload(result: SweepResult, source: str) -> dict[str, Any]:
    """The JSON document of ``eli-vib sweep``.

    Keys (contract): ``excitation, frequency_hz, response{DOF: {amplitude,
    phase_deg}}, points{NAME: {displacement, velocity, acceleration: {x, y,
    z}}}, peaks[{frequency_hz, dof, amplitude, mode}]``. Unbounded values
    (undamped resonance) are the string ``"inf"``; their phase is ``null``.
    """
    out: dict[str, Any] = {
        "source": source,
        "eli_vib_version": __version__,
        "units": "SI: displacement m or rad, velocity m/s, acceleration m/s^2; "
        "phases in degrees relative to the excitation",
        "excitation": {
            "drives": [d.describe() for d in result.drives],
            "damped": result.damped,
        },
        "natural_frequency_hz": result.natural_hz,
        "frequency_hz": result.frequency_hz,
        "response": {
            n: _amp_phase(result.response[:, i]) for i, n in enumerate(DOF_NAMES)
        },
        "points": {},
        "peaks": result.peaks,
        "warnings": result.warnings,
    }
    if len(result.drives) == 1:
        out["excitation"].update(result.drives[0].describe())
    if result.transmissibility is not None:
        out["transmissibility"] = {
            n: _amp_phase(result.transmissibility[:, i])
            for i, n in enumerate(DOF_NAMES)
        }
    for name, motion in result.points.items():
        entry: dict[str, Any] = {
            q: {a: jsonable(np.abs(motion[q][:, j])) for j, a in enumerate(AXES)}
            for q in ("displacement", "velocity", "acceleration")
        }
        # Phases of the displacement (velocity and acceleration lead it by
        # 90 and 180 degrees).
        entry["displacement_phase_deg"] = {
            a: _amp_phase(motion["displacement"][:, j])["phase_deg"]
            for j, a in enumerate(AXES)
        }
        if name in result.point_transmissibility:
            t = result.point_transmissibility[name]
            entry["transmissibility"] = {
                a: jsonable(np.abs(t[:, j])) for j, a in enumerate(AXES)
            }
        out["points"][name] = entry
    return out


def sweep_csv(result: SweepResult) -> str:
    """One row per frequency: DOF amplitude and phase, then point amplitudes."""
    import csv

    header = ["frequency_hz"]
    cols: list[np.ndarray] = [result.frequency_hz]
    for i, n in enumerate(DOF_NAMES):
        z = result.response[:, i]
        header += [f"{n}_amplitude", f"{n}_phase_deg"]
        with np.errstate(invalid="ignore"):
            ph = np.where(np.isfinite(np.abs(z)), np.degrees(np.angle(z)), np.nan)
        cols += [np.abs(z), ph]
    for name, motion in result.points.items():
        for q in ("displacement", "velocity", "acceleration"):
            for j, a in enumerate(AXES):
                header.append(f"{name}_{q}_{a}")
                cols.append(np.abs(motion[q][:, j]))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    table = np.column_stack(cols)
    for row in table:
        w.writerow(
            [
                "" if np.isnan(v) else ("inf" if np.isinf(v) else f"{v:.10g}")
                for v in row
            ]
        )
    return buf.getvalue()


SPARK = "▁▂▃▄▅▆▇█"


def sparkline(
    freq_hz: np.ndarray, amp: np.ndarray, width: int = 48, *, log: bool = True
) -> str:
    """Log-amplitude sparkline over a log (or linear) frequency axis.

    Each character is the largest amplitude in its frequency bin (the value
    at the nearest grid point for a bin without one); unbounded values are
    full blocks.
    """
    f = np.asarray(freq_hz, float)
    a = np.abs(np.asarray(amp))
    log = log and f.min() > 0
    edges = (
        np.geomspace(f.min(), f.max(), width + 1)
        if log
        else np.linspace(f.min(), f.max(), width + 1)
    )
    vals = np.empty(width)
    for j in range(width):
        sel = (f >= edges[j]) & (f <= edges[j + 1])
        if sel.any():
            vals[j] = a[sel].max()
        else:
            mid = (
                np.sqrt(edges[j] * edges[j + 1])
                if log
                else 0.5 * (edges[j] + edges[j + 1])
            )
            vals[j] = a[int(np.argmin(np.abs(f - mid)))]
    finite = vals[np.isfinite(vals) & (vals > 0)]
    if finite.size == 0:
        return " " * width
    top, bottom = np.log10(finite.max()), np.log10(finite.min())
    span = max(top - bottom, 1e-12)
    out = []
    for x in vals:
        if np.isinf(x):
            out.append(SPARK[-1])
        elif not x > 0:
            out.append(" ")
        else:
            out.append(SPARK[round((np.log10(x) - bottom) / span * (len(SPARK) - 1))])
    return "".join(out)


def _drive_text(d: Any) -> str:
    """``Fz at motor_bearing: 500 N, phase 0 deg``."""
    if d.kind == "force":
        unit = "N"
    elif d.kind == "torque":
        unit = "N m"
    else:
        rot = d.index >= 3
        unit = {
            "displacement": "rad" if rot else "m",
            "velocity": "rad/s" if rot else "m/s",
            "acceleration": "rad/s²" if rot else "m/s²",
        }[d.base_input]
    phase = float(np.degrees(np.angle(d.amplitude)))
    return f"{d.label}: {fmt(abs(d.amplitude))} {unit}" + (
        f", phase {phase:.4g}°" if abs(phase) > 1e-9 else ""
    )


def sweep_table(
    result: SweepResult, source: str, name: str | None, *, color: bool | None = None
) -> str:
    """Human-readable report of ``eli-vib sweep``: peaks and curve shapes."""
    from rich import box
    from rich.table import Table

    f = result.frequency_hz

    def draw(console: Console) -> None:
        _heading(console, name or Path(source).stem, source)
        console.print(
            "excitation: " + "; ".join(_drive_text(d) for d in result.drives),
            soft_wrap=True,
        )
        console.print(
            f"{len(f)} frequencies from {fmt(f[0])} to {fmt(f[-1])} Hz "
            f"({'log' if result.log else 'linear'} grid)"
            + ("" if result.damped else "; some modes undamped")
        )
        if result.transmissibility is not None:
            console.print(
                "floor input: 'amplification' of a peak is its transmissibility "
                "(response over floor motion)"
            )
        peaks = Table(
            box=box.SIMPLE_HEAD, title="Resonance peaks", title_justify="left"
        )
        for col, just in (
            ("f [Hz]", "right"),
            ("DOF", "left"),
            ("amplitude", "right"),
            ("amplification", "right"),
            ("mode", "right"),
        ):
            peaks.add_column(col, justify=just)  # type: ignore[arg-type]
        for p in result.peaks:
            unit = "m" if p["dof"] in ("X", "Y", "Z") else "rad"
            peaks.add_row(
                f"{p['frequency_hz']:.5g}",
                p["dof"],
                f"{fmt(p['amplitude'])} {unit}",
                fmt(p["amplification"]),
                "—" if p["mode"] is None else str(p["mode"]),
            )
        if result.peaks:
            console.print(peaks)
        else:
            console.print("no resonance peak inside the range")
        curves = Table(
            box=box.SIMPLE_HEAD,
            title="Amplitude over frequency ("
            + ("log-log" if result.log else "log amplitude, linear frequency")
            + ")",
            title_justify="left",
        )
        curves.add_column("DOF")
        curves.add_column(f"{fmt(f[0])} Hz … {fmt(f[-1])} Hz")
        curves.add_column("max", justify="right")
        curves.add_column("at f [Hz]", justify="right")
        amp = np.abs(result.response)
        for i, n in enumerate(DOF_NAMES):
            a = amp[:, i]
            if not np.any(a > 0):
                continue
            j = int(np.nanargmax(np.where(np.isnan(a), -1, a)))
            top, at = float(a[j]), float(f[j])
            for p in result.peaks:  # refined peaks beat the grid
                if p["dof"] == n and p["amplitude"] > top:
                    top, at = p["amplitude"], p["frequency_hz"]
            unit = "m" if i < 3 else "rad"
            curves.add_row(
                n, sparkline(f, a, log=result.log), f"{fmt(top)} {unit}", f"{at:.5g}"
            )
        console.print(curves)
        if result.points:
            pts = Table(
                box=box.SIMPLE_HEAD,
                title="Points: largest amplitude on the grid (value @ frequency)",
                title_justify="left",
            )
            for col in (
                "point",
                "axis",
                "displacement [m]",
                "velocity [m/s]",
                "acceleration [m/s²]",
            ):
                pts.add_column(
                    col, justify="left" if col in ("point", "axis") else "right"
                )

            def at_max(values: np.ndarray) -> str:
                k = int(np.argmax(np.where(np.isnan(values), -1, values)))
                return f"{fmt(values[k])} @ {f[k]:.4g} Hz"

            for pname, motion in result.points.items():
                for j, ax in enumerate(AXES):
                    d = np.abs(motion["displacement"][:, j])
                    if not np.any(d > 0):
                        continue
                    pts.add_row(
                        pname,
                        ax,
                        at_max(d),
                        at_max(np.abs(motion["velocity"][:, j])),
                        at_max(np.abs(motion["acceleration"][:, j])),
                    )
            console.print(pts)

    return render(draw, color=color)


# --- check ----------------------------------------------------------------


CHECK_UNITS = {
    "frequency": "Hz",
    "mode": "Hz",
    "avoid": "1",
    "separation": "1",
    "decoupling": "1",
    "static": "m",
    "tension": "N",
    "ground": "m/s",
    "human": "m/s^2",
}
"""Unit of each check kind's value and limit ("1": a ratio or fraction)."""


def check_quantity(kind: str, value: float | None, digits: int = 4) -> str:
    """A check's value or limit with its unit, for tables and JUnit."""
    if value is None:
        return "—"
    if kind in ("avoid", "decoupling") and math.isfinite(value):
        return f"{fmt(100 * value, digits)} %"
    if kind == "separation":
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


def check_payload(results: Sequence[CheckResult], source: str) -> dict[str, Any]:
    """The JSON document of ``eli-vib check``.

    Keys (contract): ``passed`` and ``checks[{name, passed, value, limit,
    margin, detail}]``; also ``kind`` per check and a ``summary``.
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
                "limit": r.limit,
                "margin": r.margin,
                "detail": r.detail,
                "kind": r.kind,
                "unit": CHECK_UNITS.get(r.kind, ""),
            }
            for r in results
        ],
    }


def verdict(results: Sequence[CheckResult]) -> str:
    """One-line verdict."""
    failed = [r for r in results if not r.passed]
    if not failed:
        return f"PASS: all {len(results)} checks pass"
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
) -> str:
    """Human-readable report of ``eli-vib check``: failures first, in red."""
    from rich import box
    from rich.table import Table

    def draw(console: Console) -> None:
        _heading(console, title, source)
        t = Table(box=box.SIMPLE_HEAD, title="Design checks", title_justify="left")
        t.add_column("", no_wrap=True)
        t.add_column("check", no_wrap=True)
        t.add_column("value", justify="right")
        t.add_column("limit", justify="right")
        t.add_column("margin", justify="right")
        for r in results:
            digits = distinct_digits(r.value, r.limit)
            t.add_row(
                "pass" if r.passed else "FAIL",
                r.name,
                check_quantity(r.kind, r.value, digits),
                check_quantity(r.kind, r.limit, digits),
                margin_text(r.margin),
                style=None if r.passed else "red",
            )
        console.print(t)
        failed = [r for r in results if not r.passed]
        if failed:
            console.print("Why they fail:")
            from rich.padding import Padding

            for r in failed:  # wrapped lines keep the indent
                console.print(
                    Padding(f"{r.name}: {r.detail}", (0, 0, 0, 2)), style="red"
                )
            console.print()
        v = verdict(results)
        console.print(
            v,
            style="bold green" if v.startswith("PASS") else "bold red",
            soft_wrap=True,
        )

    return render(draw, color=color)


def junit_error_xml(lines: Sequence[str], source: str) -> str:
    """JUnit XML for a check that could not run: one testcase in error."""
    import xml.etree.ElementTree as ET

    suites = ET.Element(
        "testsuites", name="eli-vib check", tests="1", failures="0", errors="1"
    )
    suite = ET.SubElement(
        suites,
        "testsuite",
        name=f"eli-vib check: {source}",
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
    ET.indent(suites)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        + ET.tostring(suites, encoding="unicode")
        + "\n"
    )


def junit_xml(results: Sequence[CheckResult], title: str, source: str) -> str:
    """JUnit XML: one testcase per check, failures with their message."""
    import xml.etree.ElementTree as ET

    failed = sum(not r.passed for r in results)
    suites = ET.Element(
        "testsuites",
        name="eli-vib check",
        tests=str(len(results)),
        failures=str(failed),
        errors="0",
    )
    suite = ET.SubElement(
        suites,
        "testsuite",
        name=f"eli-vib check: {title}",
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
    ET.indent(suites)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        + ET.tostring(suites, encoding="unicode")
        + "\n"
    )
