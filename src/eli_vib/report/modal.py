"""Writers of ``eli-vib modal``: the JSON document and the table."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import DOF_NAMES, STANDARD_GRAVITY, __version__
from eli_vib.analysis.modal import ModalResult
from eli_vib.report.common import SUMMARY_ROWS, fmt, render, shown_rows
from eli_vib.report.plain import PIPE_WIDTH, Part, Table, Unwrapped, draw, plain

if TYPE_CHECKING:
    from rich.console import Console

    from eli_vib.analysis.sensitivity import Sensitivity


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
        "valves": [
            {
                "valve": v.valve,
                "members": list(v.members),
                "load_n": v.load_n,
                "pressure_pa": v.pressure_pa,
                "stiffness_n_m": v.stiffness_n_m,
                "centre": v.centre,
            }
            for v in result.valves
        ],
        "gravity_stiffness": sysm.gravity_stiffness,
        "stability": stability_payload(result),
        "elastic_stiffness_matrix": result.elastic_stiffness,
        "gravity_stiffness_matrix": result.gravity_matrix,
        "repeated_modes": [[j + 1 for j in c] for c in modes.repeated],
        "warnings": result.warnings,
    }
    unstable = _unstable(result)
    for j in range(len(modes.omega)):
        out["modes"].append(
            {
                "index": j + 1,
                "frequency_hz": float(modes.frequency_hz[j]),
                "omega_rad_s": float(modes.omega[j]),
                "label": modes.labels[j],
                "rigid_body": bool(modes.rigid[j]),
                "unstable": bool(unstable[j]),
                "shape": dict(zip(DOF_NAMES, modes.shapes[:, j], strict=True)),
                "energy": dict(zip(DOF_NAMES, modes.energy[j], strict=True)),
                "effective_mass": dict(
                    zip(DOF_NAMES, modes.effective_mass[j], strict=True)
                ),
                "paper": result.paper_names[j],
            }
        )
    dyn = result.elastomer
    if dyn is not None:
        for j, mode in enumerate(out["modes"]):
            mode["static_frequency_hz"] = float(dyn.static_hz[j])
            mode["loss_factor"] = float(dyn.loss[j])
            mode["frequency_status"] = dyn.status[j]
    if result.closed_form is not None:
        out["closed_form"] = result.closed_form
    return out


def _elastomer_table(result: ModalResult) -> Table:
    """Each mode at its own frequency on the stiffness tables, beside the static."""
    dyn = result.elastomer
    assert dyn is not None
    columns = [
        ("mode", "right", False),
        ("static f [Hz]", "right", False),
        ("f [Hz]", "right", False),
        ("loss factor", "right", False),
        ("found by", "left", False),
    ]
    rows = [
        [
            str(j + 1),
            _freq(float(dyn.static_hz[j])),
            _freq(float(dyn.frequency_hz[j])),
            f"{dyn.loss[j]:.3g}",
            dyn.status[j],
        ]
        for j in range(len(dyn.status))
    ]
    return Table(
        "Elastomer mounts: modes at their own frequency",
        columns,
        rows,
    )


def _unstable(result: ModalResult) -> np.ndarray:
    """Which modes diverge (none when the modes leave gravity out)."""
    flags = result.modes.unstable
    return np.zeros(len(result.modes.omega), bool) if flags is None else flags


def stability_payload(result: ModalResult) -> dict[str, Any] | None:
    """The ``stability`` object: ``{stable, load_factor, unstable_modes, ...}``.

    ``load_factor`` is ``"inf"`` (the JSON form of an infinity, as
    everywhere) when no multiple of the weight tips the platform over.
    """
    st = result.stability
    if st is None:
        return None
    finite = np.isfinite(st.load_factor)
    return {
        "stable": st.stable,
        "load_factor": float(st.load_factor),
        "unstable_modes": [
            {
                "mode": u.mode,
                "label": u.label,
                "omega_squared": u.eigenvalue,
                "growth_rate_1_s": u.growth_rate,
            }
            for u in st.unstable_modes
        ],
        "frequency_lowering": st.lowering,
        "stiffness_factor_at_limit": float(st.stiffness_factor) if finite else 0.0,
        "cm_height_m": st.height_m,
        "critical_cm_height_m": st.critical_height_m,
        "narrowest_spacing_m": st.spacing_m,
        "critical_spacing_factor": st.critical_spacing_factor,
    }


def gravity_line(result: ModalResult) -> str | None:
    """What the load stiffness does to the modes, in one line."""
    st = result.stability
    if st is None:
        return None
    factor = (
        f"load factor {st.load_factor:.3g} (tips at {st.load_factor:.3g} x its weight)"
        if np.isfinite(st.load_factor)
        else "no multiple of the weight tips it"
    )
    if not st.stable:
        return (
            "UNSTABLE under its weight: "
            + factor
            + "; "
            + st.advice()
            + (
                ""
                if st.gravity_stiffness
                else " (the modes above leave gravity out: gravity_stiffness: false)"
            )
        )
    if not st.gravity_stiffness:
        return (
            "gravity left out (gravity_stiffness: false): the modes are the "
            "idealisation of the literature; " + factor
        )
    if st.lowering > 0:
        return (
            f"gravity (the load stiffness) lowers the modes by up to "
            f"{100 * st.lowering:.3g} %; " + factor
        )
    return "gravity (load stiffness): " + factor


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
    all_rows: bool = False,
) -> str:
    """Human-readable report of ``eli-vib modal``.

    Off a terminal and without ``matrices`` the text is laid out by
    :mod:`eli_vib.report.plain`, character for character as rich lays it out
    (``tests/test_modal_table.py`` compares the two), without importing rich;
    on a terminal, with the matrices, or where rich would do more than lay
    text out, rich draws it.
    """
    title = result.system.name or Path(source).stem
    parts = _parts(result, all_rows)
    tty = sys.stdout.isatty() if color is None else color
    if not tty and not matrices:
        text = plain(title, source, parts, PIPE_WIDTH)
        if text is not None:
            return text
    return _rich(result, title, source, parts, matrices, color)


def _rich(
    result: ModalResult,
    title: str,
    source: str,
    parts: list[Part],
    matrices: bool,
    color: bool | None,
) -> str:
    """The report drawn by rich: a terminal, the matrices, text ``plain`` declines."""

    def draw_all(console: Console) -> None:
        draw(console, title, source, parts)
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

    return render(draw_all, color=color)


def _parts(result: ModalResult, all_rows: bool) -> list[Part]:
    """The lines and tables of the report, after its heading, in order."""
    sysm = result.system
    modes = result.modes
    closed = result.closed_form
    layout = (
        f"symmetric layout a={fmt(sysm.symmetric.a)} b={fmt(sysm.symmetric.b)} "
        f"h={fmt(sysm.symmetric.h)} m"
        if sysm.symmetric is not None
        else f"{len(sysm.support_names)} support"
        + ("s" if len(sysm.support_names) != 1 else "")
    )
    columns = [
        ("mode", "right", False),
        ("f [Hz]", "right", False),
        ("ω [rad/s]", "right", False),
        ("label", "left", False),
        *((f"{s} %", "right", False) for s in DOF_NAMES),
    ]
    if closed is not None:
        columns += [("paper [rad/s]", "left", False), ("rel. diff", "right", False)]
    rows = []
    unstable = _unstable(result)
    for j in range(len(modes.omega)):
        row = [
            str(j + 1),
            "unstable" if unstable[j] else _freq(float(modes.frequency_hz[j])),
            "—" if unstable[j] else _freq(float(modes.omega[j])),
            modes.labels[j] + (" (free)" if modes.rigid[j] else ""),
            *(_pct(e) for e in modes.energy[j]),
        ]
        if closed is not None:
            pn = result.paper_names[j]
            p = closed.get(pn) if pn else None
            if pn and p is not None and p > 0:
                diff = abs(modes.omega[j] - p) / p
                row += [f"{pn} = {p:.4f}", _agreement(diff)]
            elif pn and p is not None:
                row += [f"{pn} = 0", "—"]
            else:
                row += ["—", "—"]
        rows.append(row)
    parts: list[Part] = [
        f"mass {fmt(sysm.mass)} kg, {layout}",
        Table("Rigid-body modes", columns, rows),
    ]
    if len(result.groups) == 1:
        parts.append("DOF groups: none decouple; all six DOF are coupled")
    else:
        parts.append(
            "decoupled DOF groups: "
            + "  ".join(
                "(" + ", ".join(DOF_NAMES[i] for i in g) + ")" for g in result.groups
            )
        )
    if result.elastomer is not None:
        parts.append(_elastomer_table(result))
    line = gravity_line(result)
    if line is not None:
        parts.append(line)
    if result.static_deflection is not None and result.reactions is not None:
        q = result.static_deflection
        moved = ", ".join(
            f"{n} = {fmt(v)} {'m' if i < 3 else 'rad'}"
            for i, (n, v) in enumerate(zip(DOF_NAMES, q, strict=True))
            if abs(v) > 1e-12 * max(np.abs(q).max(), 1e-300)
        )
        if not moved and result.valves:
            moved = "none (levelled by the valves)"
        parts.append(Unwrapped("static deflection under gravity: " + (moved or "0")))
        parts.append(_support_table(result, all_rows))
        if result.valves:
            parts.append(_valve_table(result))
    return parts


def _valve_table(result: ModalResult) -> Table:
    """Each levelling valve: its air springs, load, pressure and stiffness."""
    columns = [
        ("valve", "left", False),
        ("air springs", "left", False),
        ("load [N]", "right", False),
        ("pressure [bar]", "right", False),
        ("stiffness [N/m]", "right", False),
    ]
    rows = [
        [
            v.valve,
            ", ".join(v.members),
            fmt(v.load_n),
            f"{v.pressure_pa / 1e5:.3g}",
            fmt(v.stiffness_n_m),
        ]
        for v in result.valves
    ]
    return Table(
        "Levelling valves (gauge pressure; heave stiffness of each group)",
        columns,
        rows,
    )


def _support_table(result: ModalResult, all_rows: bool = False) -> Table:
    """Static reaction of each support under gravity, along its own axes."""
    assert result.reactions is not None
    columns = [
        (col, "left" if col in ("support", "") else "right", False)
        for col in ("support", "position [m]", "Fx [N]", "Fy [N]", "Fz [N]", "")
    ]
    weight = result.system.mass * STANDARD_GRAVITY
    sysm = result.system
    rows: list[list[str]] = []
    styles: list[str | None] = []
    shown, hidden = shown_rows(len(sysm.support_names), all_rows)
    for i in shown:
        name, pos, r = sysm.support_names[i], sysm.positions[i], result.reactions[i]
        if hidden and i == len(sysm.support_names) - SUMMARY_ROWS:
            tension = int(np.sum(result.reactions[SUMMARY_ROWS:-SUMMARY_ROWS, 2] < 0))
            rows.append(
                [
                    f"... {hidden:,} more",
                    "(--all shows every support)",
                    "",
                    "",
                    "",
                    f"{tension:,} in TENSION" if tension else "",
                ]
            )
            styles.append(None)
        clean = np.where(np.abs(r) < 1e-12 * weight, 0.0, r)
        rows.append(
            [
                name,
                ", ".join(f"{v:g}" for v in pos),
                *(fmt(v) for v in clean),
                "TENSION" if r[2] < 0 else "",
            ]
        )
        styles.append("red" if r[2] < 0 else None)
    return Table(
        "Support loads under gravity (own axes; z > 0: compression)",
        columns,
        rows,
        styles,
    )


AGREEMENT = 1e-12
"""Relative difference below which numeric and closed form are said to agree.

Both sides carry round-off of a few 1e-16 that depends on the BLAS and CPU:
below this class the table says ``< 1e-12`` and never shows those last bits
(the JSON keeps the raw ``closed_form`` values).
"""


def _agreement(diff: float) -> str:
    """The table's "rel. diff": a class below `AGREEMENT`, else two digits."""
    return f"< {AGREEMENT:.0e}" if diff < AGREEMENT else f"{diff:.1e}"


def _freq(value: float) -> str:
    """Four decimals, or four significant digits below 0.1.

    A slow mode that is not free then never reads as a bare 0.0000.
    """
    return f"{value:.4g}" if 0 < value < 0.1 else f"{value:.4f}"


def _pct(e: float) -> str:
    v = 100.0 * e
    return "0" if abs(v) < 0.05 else f"{v:.1f}"


def _matrix_table(title: str, a: np.ndarray) -> Any:
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    t = Table(box=box.SIMPLE_HEAD, title=title, title_justify="left")
    t.add_column("")
    for s in DOF_NAMES:
        t.add_column(s, justify="right")
    for i, s in enumerate(DOF_NAMES):
        t.add_row(s, *(f"{v:.4g}" if v else "0" for v in a[i]))
    return t


SENSITIVITY_TOP = 3
"""Most influential inputs shown per mode."""

SENSITIVITY_SHOWN = 5e-4
"""Smallest elasticity listed: below it the table would read ``+0.000``.

An input that does not move a mode (an exact zero, or round-off of 1e-17)
is not listed, so no row depends on the last bits of floating point.
"""


def sensitivity_payload(sens: Sensitivity) -> list[dict[str, Any]]:
    """``[{"parameter": path, "value", "dfrequency_dp": [6], "elasticity": [6]}]``.

    An undefined derivative (free mode, repeated frequencies) is null.
    """
    return [
        {
            "parameter": p,
            "value": float(sens.values[i]),
            "dfrequency_dp": sens.dfrequency_dp[i],
            "elasticity": sens.elasticity[i],
        }
        for i, p in enumerate(sens.parameters)
    ]


def sensitivity_table(
    result: ModalResult, sens: Sensitivity, *, color: bool | None = None
) -> str:
    """Per mode, the inputs with the largest elasticity ``(p/f) df/dp``."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    def draw(console: Console) -> None:
        t = Table(
            box=box.SIMPLE_HEAD,
            title="Sensitivity: the inputs that move each frequency most "
            "(elasticity (p/f) df/dp: % per %)",
            title_justify="left",
        )
        for c in ("mode", "f [Hz]", "input", "elasticity", "df/dp [Hz per unit]"):
            t.add_column(c, justify="left" if c in ("mode", "input") else "right")
        e = np.nan_to_num(np.abs(sens.elasticity), nan=-1.0)
        for j in range(6):
            label = f"{j + 1} ({result.modes.labels[j]})"
            if np.all(np.isnan(sens.elasticity[:, j])):
                t.add_row(
                    label,
                    _freq(float(result.modes.frequency_hz[j])),
                    "—",
                    "undefined",
                    "",
                )
                continue
            # Ranked on 9 decimals with a stable sort: elasticities equal but for
            # round-off (-0.5 and 0.49999999999999994) keep the file's order on
            # any CPU and BLAS (numpy's default argsort breaks ties by CPU).
            rank = -np.round(e[:, j], 9)
            order = np.argsort(rank, kind="stable")[:SENSITIVITY_TOP]
            shown = [i for i in order if e[i, j] >= SENSITIVITY_SHOWN]
            for k, i in enumerate(shown or order[:1]):
                t.add_row(
                    label if k == 0 else "",
                    _freq(float(result.modes.frequency_hz[j])) if k == 0 else "",
                    sens.parameters[i],
                    f"{sens.elasticity[i, j]:+.3f}",
                    f"{sens.dfrequency_dp[i, j]:.4g}",
                )
        console.print(t)
        for u in sens.undefined:
            console.print(f"note: {u}")

    return render(draw, color=color)
