"""Writers of ``eli-vib sweep``: JSON document, CSV and table."""

from __future__ import annotations

import csv
import io
from collections.abc import Iterator
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import AXES, DOF_NAMES, __version__
from eli_vib.analysis.sweep import SweepResult
from eli_vib.physics.peaks import Peak
from eli_vib.physics.unbalance import split
from eli_vib.report.common import (
    SUMMARY_ROWS,
    fmt,
    heading,
    json_chunks,
    jsonable,
    render,
    shown_rows,
)
from eli_vib.report.drives import (
    drive_payload,
    drives_text,
    transfer_unit,
)
from eli_vib.report.operating import operating_entries, operating_parts, print_parts

if TYPE_CHECKING:
    from rich.console import Console


JSON_BYTES_PER_NUMBER = 20
"""Bytes one number takes in the indented JSON document (measured: 18.7)."""
CSV_BYTES_PER_NUMBER = 14
"""Bytes one number takes in the CSV (ten significant digits and a comma)."""


def estimated_bytes(
    fmt: str, n_freq: int, n_points: int, floor: bool, n_supports: int = 0
) -> int:
    """Size of a sweep's output before it is computed [bytes].

    Parameters
    ----------
    fmt : {"json", "csv", "table"}
        Output format.
    n_freq : int
        Frequencies of the grid.
    n_points : int
        Named points of the platform.
    floor : bool
        A single floor input (the JSON also holds transmissibilities).
    n_supports : int
        Supports of the platform (the JSON holds their stroke and force).
    """
    if fmt == "json":
        per_freq = 1 + 12 + 12 * floor + n_points * (9 + 3 + 3 * floor)
        per_freq += 12 * n_supports  # stroke and force, amplitude and phase
        return JSON_BYTES_PER_NUMBER * per_freq * n_freq
    if fmt == "csv":
        return CSV_BYTES_PER_NUMBER * (1 + 12 + 9 * n_points) * n_freq
    return 10_000 + 500 * n_points


def peak_payload(p: Peak) -> dict[str, Any]:
    """JSON description of one peak (``transmissibility`` for a floor input only)."""
    out = asdict(p)
    if p.transmissibility is None:
        del out["transmissibility"]
    return out


def _amp_phase(z: np.ndarray) -> dict[str, list[Any]]:
    """Amplitude and phase [deg] lists; inf stays "inf", its phase is null."""
    amp = np.abs(z)
    with np.errstate(invalid="ignore"):
        phase = np.degrees(np.angle(z))
    phase = np.where(np.isfinite(amp), phase, np.nan)
    return {"amplitude": jsonable(amp), "phase_deg": jsonable(phase)}


def sweep_payload(
    result: SweepResult, source: str, *, supports: bool = False
) -> dict[str, Any]:
    """The JSON document of ``eli-vib sweep``.

    Keys (contract): ``excitation, frequency_hz, response{DOF: {amplitude,
    phase_deg}}, points{NAME: {displacement, velocity, acceleration: {x, y,
    z}}}, peaks[{frequency_hz, dof, amplitude, mode}]``; and
    with ``supports``, ``supports.NAME.deformation|force.x|y|z: {amplitude,
    phase_deg}``, each support's stroke and force into the floor along its
    own axes (12 series per support: opt-in, as they can be most of the
    document). Unbounded values (undamped resonance) are the string
    ``"inf"``; their phase is ``null``.
    """
    out: dict[str, Any] = {
        "source": source,
        "eli_vib_version": __version__,
        "units": "SI: displacement m or rad, velocity m/s, acceleration m/s^2; "
        "phases in degrees relative to the excitation",
        "excitation": {
            "drives": [drive_payload(d) for d in result.drives],
            "damped": result.damped,
        },
        "natural_frequency_hz": result.natural_hz,
        "frequency_hz": result.frequency_hz,
        **({} if result.speed_rpm is None else {"speed_rpm": result.speed_rpm}),
        "response": {
            n: _amp_phase(result.response[:, i]) for i, n in enumerate(DOF_NAMES)
        },
        "points": {},
        "peaks": [peak_payload(p) for p in result.peaks],
        "warnings": result.warnings,
    }
    if len(result.drives) == 1:
        out["excitation"].update(drive_payload(result.drives[0]))
    if result.transmissibility is not None:
        out["transmissibility"] = {
            n: _amp_phase(result.transmissibility[:, i])
            for i, n in enumerate(DOF_NAMES)
        }
    if result.operating is not None:
        out["operating"] = operating_entries(result.operating)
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
    if not supports or result.supports is None:
        return out
    # Issue 10 asked for response.supports; the keys of "response" are the six
    # DOF (the sweep contract), so the supports go beside it, under "supports".
    out["supports"] = {
        name: {
            q: {a: _amp_phase(values[q][:, j]) for j, a in enumerate(AXES)}
            for q in ("deformation", "force")
        }
        for name, values in result.supports.items()
    }
    return out


def sweep_json(
    result: SweepResult, source: str, *, supports: bool = False
) -> Iterator[str]:
    """The JSON of :func:`sweep_payload`, in pieces (see ``json_chunks``)."""
    return json_chunks(sweep_payload(result, source, supports=supports))


CSV_ROWS = 20_000
"""Frequencies written at a time by :func:`sweep_csv_chunks`."""


CSV_POINT_UNITS = {"displacement": "m", "velocity": "m/s", "acceleration": "m/s^2"}
"""The unit in the CSV header of each point column (ASCII, as the JSON's)."""


def sweep_csv_chunks(result: SweepResult) -> Iterator[str]:
    """:func:`sweep_csv` in pieces of :data:`CSV_ROWS` rows.

    Header: ``frequency_hz`` (a run-up: then ``speed_rpm``), then
    ``X_amplitude [m]``, ``X_phase_deg`` ... ``phi_z_amplitude [rad]``,
    ``phi_z_phase_deg``, then per point
    ``NAME_displacement_x [m]`` ... ``NAME_acceleration_z [m/s^2]``: each
    column's unit in brackets (a name ending in ``_hz``, ``_deg`` has it).
    """
    header = ["frequency_hz"]
    cols: list[np.ndarray] = [result.frequency_hz]
    if result.speed_rpm is not None:  # a run-up: the shaft speed too
        header.append("speed_rpm")
        cols.append(result.speed_rpm)
    for i, n in enumerate(DOF_NAMES):
        z = result.response[:, i]
        header += [f"{n}_amplitude [{'m' if i < 3 else 'rad'}]", f"{n}_phase_deg"]
        with np.errstate(invalid="ignore"):
            ph = np.where(np.isfinite(np.abs(z)), np.degrees(np.angle(z)), np.nan)
        cols += [np.abs(z), ph]
    for name, motion in result.points.items():
        for q, unit in CSV_POINT_UNITS.items():
            for j, a in enumerate(AXES):
                header.append(f"{name}_{q}_{a} [{unit}]")
                cols.append(np.abs(motion[q][:, j]))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    table = np.column_stack(cols)
    for start in range(0, max(len(table), 1), CSV_ROWS):
        for row in table[start : start + CSV_ROWS]:
            w.writerow(
                [
                    "" if np.isnan(v) else ("inf" if np.isinf(v) else f"{v:.10g}")
                    for v in row
                ]
            )
        yield buf.getvalue()
        buf.seek(0)
        buf.truncate()


def sweep_csv(result: SweepResult) -> str:
    """One row per frequency: DOF amplitude and phase, then point amplitudes.

    The header gives each column's unit (see :func:`sweep_csv_chunks`).
    """
    return "".join(sweep_csv_chunks(result))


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
    # Largest amplitude in each bin (bins are closed on both sides, as the
    # masks f >= lo & f <= hi were), all bins at once.
    lo_i = np.searchsorted(f, edges[:-1], side="left")
    hi_i = np.searchsorted(f, edges[1:], side="right")
    has = hi_i > lo_i
    nan_free = np.where(np.isnan(a), -np.inf, a)
    vals = np.empty(width)
    if has.any():
        starts = lo_i[has]
        peak = np.maximum.reduceat(nan_free, starts)
        # reduceat runs to the next start; clip each bin at its own end
        ends = hi_i[has]
        for k in np.flatnonzero(ends != np.append(starts[1:], f.size)):
            peak[k] = nan_free[starts[k] : ends[k]].max()
        vals[has] = peak
    empty = np.flatnonzero(~has)
    if empty.size:  # the value at the grid point nearest the bin's middle
        mid = (
            np.sqrt(edges[empty] * edges[empty + 1])
            if log
            else 0.5 * (edges[empty] + edges[empty + 1])
        )
        nearest = np.clip(np.searchsorted(f, mid), 1, f.size - 1)
        left_closer = np.abs(f[nearest - 1] - mid) <= np.abs(f[nearest] - mid)
        vals[empty] = a[np.where(left_closer, nearest - 1, nearest)]
    vals = np.where(vals == -np.inf, np.nan, vals)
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


def _peak_table(result: SweepResult) -> Any:
    """The resonance peaks, one row each."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    peaks = Table(box=box.SIMPLE_HEAD, title="Resonance peaks", title_justify="left")
    for col, just in (
        ("f [Hz]", "right"),
        ("DOF", "left"),
        ("amplitude", "right"),
        ("amplification", "right"),
        ("mode", "right"),
    ):
        peaks.add_column(col, justify=just)  # type: ignore[arg-type]
    for p in result.peaks:
        unit = transfer_unit("m" if p.dof in ("X", "Y", "Z") else "rad", result.drives)
        peaks.add_row(
            f"{p.frequency_hz:.5g}",
            p.dof,
            f"{fmt(p.amplitude)} {unit}",
            fmt(p.amplification),
            "—" if p.mode is None else str(p.mode),
        )
    return peaks


def _curve_table(result: SweepResult) -> Any:
    """A sparkline of each moving DOF with its largest amplitude."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    f = result.frequency_hz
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
            if p.dof == n and p.amplitude > top:
                top, at = p.amplitude, p.frequency_hz
        unit = transfer_unit("m" if i < 3 else "rad", result.drives)
        curves.add_row(
            n, sparkline(f, a, log=result.log), f"{fmt(top)} {unit}", f"{at:.5g}"
        )
    return curves


def _point_table(result: SweepResult) -> Any:
    """Each point's largest displacement, velocity and acceleration per axis."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    f = result.frequency_hz
    pts = Table(
        box=box.SIMPLE_HEAD,
        title="Points: largest amplitude on the grid (value @ frequency)",
        title_justify="left",
    )
    for col in (
        "point",
        "axis",
        f"displacement [{transfer_unit('m', result.drives)}]",
        f"velocity [{transfer_unit('m/s', result.drives)}]",
        f"acceleration [{transfer_unit('m/s²', result.drives)}]",
    ):
        pts.add_column(col, justify="left" if col in ("point", "axis") else "right")

    def at_max(values: np.ndarray) -> str:
        k = int(np.argmax(values))  # amplitudes are NaN-free by design
        if np.isnan(values[k]):  # but never report a nan as the peak
            k = int(np.argmax(np.where(np.isnan(values), -1, values)))
        return f"{fmt(values[k])} @ {f[k]:.4g} Hz"

    w = 2.0 * np.pi * f
    for pname, motion in result.points.items():
        u = motion["displacement"]
        finite = bool(np.isfinite(u).all())
        for j, ax in enumerate(AXES):
            d = np.abs(u[:, j])
            if not np.any(d > 0):
                continue
            # |v| = omega |u|, |a| = omega^2 |u|; with infinities the
            # point's own velocity and acceleration (inf * 0 care)
            v = w * d if finite else np.abs(motion["velocity"][:, j])
            acc = w * w * d if finite else np.abs(motion["acceleration"][:, j])
            pts.add_row(pname, ax, at_max(d), at_max(v), at_max(acc))
    return pts


def _support_table(result: SweepResult) -> Any:
    """Each support's largest stroke and force per own axis (long lists cut)."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    f = result.frequency_hz
    sup = Table(
        box=box.SIMPLE_HEAD,
        title="Supports: largest on the grid (own axes)",
        title_justify="left",
    )
    stroke_unit, force_unit = (transfer_unit(u, result.drives) for u in ("m", "N"))
    for col in (
        "support",
        "axis",
        f"stroke [{stroke_unit}]",
        f"force to floor [{force_unit}]",
    ):
        sup.add_column(col, justify="left" if col in ("support", "axis") else "right")
    assert result.supports is not None
    names = list(result.supports)
    stroke, i_stroke, force, i_force = result.supports.largest()
    rows, hidden = shown_rows(len(names), False)
    for i in rows:
        if hidden and i == len(names) - SUMMARY_ROWS:
            sup.add_row(f"... {hidden:,} more", "", "", "")
        for j, ax in enumerate(AXES):
            if not stroke[i, j] > 0:
                continue
            sup.add_row(
                names[i],
                ax,
                f"{fmt(stroke[i, j])} @ {f[i_stroke[i, j]]:.4g} Hz",
                f"{fmt(force[i, j])} @ {f[i_force[i, j]]:.4g} Hz",
            )
    return sup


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
            f"{rpm[row]:.0f}" if rpm[row] >= 10 else f"{rpm[row]:.3g}",
            f"{result.frequency_hz[row]:.5g}",
            fmt(u_total * omega[k] ** 2),
            *(fmt(abs(result.response[row, i])) for i in moving),
            f"{fmt(top[s, k])} ({names[s]})",
        )
    return table


def sweep_table(
    result: SweepResult, source: str, name: str | None, *, color: bool | None = None
) -> str:
    """Human-readable report of ``eli-vib sweep``: peaks and curve shapes."""
    f = result.frequency_hz

    def draw(console: Console) -> None:
        heading(console, name or Path(source).stem, source)
        console.print(
            "excitation: " + drives_text(result.drives),
            soft_wrap=True,
        )
        rpm = result.speed_rpm
        console.print(
            f"{len(f)} frequencies from {fmt(f[0])} to {fmt(f[-1])} Hz "
            + ("" if rpm is None else f"({fmt(rpm[0])} to {fmt(rpm[-1])} rpm) ")
            + f"({'log' if result.log else 'linear'} grid)"
            + ("" if result.damped else "; some modes undamped")
        )
        if result.transmissibility is not None:
            console.print(
                "floor input: 'amplification' of a peak is its transmissibility "
                "(response over floor motion)"
            )
        if result.peaks:
            console.print(_peak_table(result))
        else:
            console.print("no resonance peak inside the range")
        console.print(_curve_table(result))
        if result.points:
            console.print(_point_table(result))
        if result.supports:
            console.print(_support_table(result))
        if result.speed_rpm is not None and result.supports is not None:
            console.print(runup_table(result))
        if result.operating is not None:
            title = "At the excitations' operating frequencies"
            print_parts(console, operating_parts(result.operating, title))

    return render(draw, color=color)
