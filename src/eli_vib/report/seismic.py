"""Writers of ``eli-vib seismic``: the JSON document, the table and CSV."""

from __future__ import annotations

import csv
import io
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import AXES, DOF_NAMES, STANDARD_GRAVITY, __version__
from eli_vib.analysis.seismic import SeismicResult
from eli_vib.design import SEISMIC_DIRECTIONS as DIRECTIONS
from eli_vib.report.common import fmt, heading, render

if TYPE_CHECKING:
    from rich.console import Console


def _values(values: np.ndarray, names: tuple[str, ...] | list[str]) -> dict:
    return {n: {"value": float(values[j])} for j, n in enumerate(names)}


def seismic_payload(result: SeismicResult, source: str) -> dict[str, Any]:
    """The JSON document of ``eli-vib seismic``.

    Keys: ``spectrum`` (what it is and its parameters), ``directions``,
    ``combination``, ``directional``; ``modes`` (per mode: ``frequency_hz``,
    ``period_s``, ``damping``, ``participation`` and
    ``effective_mass_fraction`` per X, Y, Z, ``sa_m_s2``, ``sd_m`` and
    ``modal_peak`` (``Gamma SD``) per loaded direction);
    ``effective_mass_fraction`` summed per direction;
    ``peaks`` as in ``eli-vib simulate`` (``relative_displacement`` and
    ``absolute_acceleration`` per DOF, ``points`` per name and axis,
    ``supports`` per name with ``deformation`` and ``force`` per own axis,
    each ``{"value"}``); ``base_shear_n`` per axis; ``support_loads`` per
    support: the total load along its own z [N] (compression positive),
    ``static``, ``min`` and ``max`` (static minus and plus the combined peak
    force; by 100-30 the worst combination, named in ``min_case`` and
    ``max_case``), empty without a static equilibrium.
    """
    r = result
    modes = []
    for j in range(len(r.frequency_hz)):
        modes.append(
            {
                "mode": j + 1,
                "label": r.labels[j],
                "frequency_hz": float(r.frequency_hz[j]),
                "period_s": float(r.period_s[j]),
                "damping": float(r.damping[j]),
                "participation": {
                    d: float(r.participation[j, i]) for i, d in enumerate(DIRECTIONS)
                },
                "effective_mass_fraction": {
                    d: float(r.effective_mass_fraction[j, i])
                    for i, d in enumerate(DIRECTIONS)
                },
                # null where the direction does not load the mode
                "sa_m_s2": {d: float(r.sa_m_s2[d][j]) for d in r.directions},
                "sd_m": {d: float(r.sd_m[d][j]) for d in r.directions},
                # the mode's peak coordinate Gamma SD [m sqrt(kg)]
                "modal_peak": {d: float(r.modal_peak[d][j]) for d in r.directions},
            }
        )
    live = ~r.rigid
    return {
        "source": source,
        "eli_vib_version": __version__,
        "units": "SI: m, rad, m/s^2, rad/s^2, N; displacements relative to the "
        "floor, accelerations absolute (pseudo-acceleration)",
        "spectrum": r.description,
        "directions": list(r.directions),
        "combination": r.combination,
        "directional": r.directional,
        "damping_source": r.damping_source,
        "modes": modes,
        "effective_mass_fraction": {
            d: float(np.sum(r.effective_mass_fraction[live, i]))
            for i, d in enumerate(DIRECTIONS)
        },
        "peaks": {
            "relative_displacement": _values(r.relative_displacement, DOF_NAMES),
            "absolute_acceleration": _values(r.absolute_acceleration, DOF_NAMES),
            "points": {
                name: {q: _values(v[q], AXES) for q in v}
                for name, v in r.points.items()
            },
            "supports": {
                name: {q: _values(v[q], AXES) for q in v}
                for name, v in r.supports.items()
            },
        },
        "base_shear_n": {a: float(r.base_shear_n[i]) for i, a in enumerate(AXES)},
        "support_loads": r.support_loads,
        "warnings": r.warnings,
        "notes": r.notes,
    }


def _spectrum_text(r: SeismicResult) -> str:
    d = r.description
    code = d.get("code")
    if code == "CSV":
        return f"spectrum table {d['file']} (5 % damping, corrected by eta per mode)"
    if code not in ("EC8", "P100"):
        return f"response spectrum of the record {d.get('record', d.get('file'))}"
    h = d["horizontal"]
    assert isinstance(h, dict)
    ag = float(str(d["ag_m_s2"]))
    where = (
        f"EN 1998-1 type {d['type']}, ground {d['ground']}"
        if code == "EC8"
        else f"P100-1/2013, TC = {d['TC_s']} s"
    )
    text = f"{where}: ag = {fmt(ag)} m/s² ({fmt(ag / STANDARD_GRAVITY)} g)"
    gamma = float(str(d.get("importance", 1.0)))
    if gamma != 1.0:
        text += f", importance factor {fmt(gamma)}"
    text += (
        f"; S = {fmt(h['S'])}, TB = {fmt(h['TB_s'])} s, TC = {fmt(h['TC_s'])} s, "
        f"TD = {fmt(h['TD_s'])} s"
    )
    v = d.get("vertical")
    if isinstance(v, dict):
        text += (
            f"; vertical avg = {fmt(v['a_m_s2'])} m/s², TB = {fmt(v['TB_s'])} s, "
            f"TC = {fmt(v['TC_s'])} s, TD = {fmt(v['TD_s'])} s"
        )
    return text


def seismic_table(
    result: SeismicResult, source: str, title: str, *, color: bool | None = None
) -> str:
    """Human-readable report of ``eli-vib seismic``."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    r = result

    def draw(console: Console) -> None:
        heading(console, title, source)
        console.print(_spectrum_text(r), soft_wrap=True)
        console.print(
            f"directions {', '.join(r.directions)}; modes by {r.combination}"
            + (f", directions by {r.directional}" if len(r.directions) > 1 else "")
        )
        modes = Table(box=box.SIMPLE_HEAD, title="Modes", title_justify="left")
        cols = ["mode", "f [Hz]", "T [s]", "ζ", "DOF"]
        cols += [f"m_eff {d}" for d in DIRECTIONS]
        cols += [f"Sa {d} [m/s²]" for d in r.directions]
        for c in cols:
            modes.add_column(c, justify="left" if c == "DOF" else "right")
        for j in range(len(r.frequency_hz)):
            row = [
                str(j + 1),
                "0 (free)" if r.rigid[j] else f"{r.frequency_hz[j]:.4g}",
                "—" if r.rigid[j] else f"{r.period_s[j]:.4g}",
                f"{r.damping[j]:.3g}",
                r.labels[j],
            ]
            row += [
                f"{100 * r.effective_mass_fraction[j, i]:.1f} %"
                for i in range(len(DIRECTIONS))
            ]
            row += [
                "—" if not np.isfinite(r.sa_m_s2[d][j]) else fmt(r.sa_m_s2[d][j])
                for d in r.directions
            ]
            modes.add_row(*row)
        live = ~r.rigid
        total = [
            f"{100 * np.sum(r.effective_mass_fraction[live, i]):.1f} %"
            for i in range(len(DIRECTIONS))
        ]
        modes.add_row("sum", "", "", "", "", *total, *[""] * len(r.directions))
        console.print(modes)
        if any(np.isnan(r.sa_m_s2[d]).any() for d in r.directions):
            console.print("Sa —: the direction does not move that mode (not read)")

        peaks = Table(box=box.SIMPLE_HEAD, title="Combined peaks", title_justify="left")
        for c in ("of", "", "relative displacement", "absolute acceleration"):
            peaks.add_column(c, justify="right" if len(c) > 2 else "left")
        for i, n in enumerate(DOF_NAMES):
            unit = ("m", "m/s²") if i < 3 else ("rad", "rad/s²")
            if r.relative_displacement[i] == 0 and r.absolute_acceleration[i] == 0:
                continue
            peaks.add_row(
                "body",
                n,
                f"{fmt(r.relative_displacement[i])} {unit[0]}",
                f"{fmt(r.absolute_acceleration[i])} {unit[1]}",
            )
        for name, v in r.points.items():
            for k, a in enumerate(AXES):
                peaks.add_row(
                    name,
                    a,
                    f"{fmt(v['relative_displacement'][k])} m",
                    f"{fmt(v['absolute_acceleration'][k])} m/s² "
                    f"({fmt(v['absolute_acceleration'][k] / STANDARD_GRAVITY)} g)",
                )
        console.print(peaks)
        sup = Table(
            box=box.SIMPLE_HEAD,
            title="Supports (own axes)",
            title_justify="left",
        )
        loads = r.support_loads
        cols = ["support", "axis", "stroke [m]", "force [N]"]
        if loads:
            cols += ["static [N]", "total min [N]", "total max [N]"]
        for c in cols:
            sup.add_column(c, justify="left" if c in ("support", "axis") else "right")
        for name, v in r.supports.items():
            for k, a in enumerate(AXES):
                if v["deformation"][k] == 0 and v["force"][k] == 0 and k != 2:
                    continue
                row = [name, a, fmt(v["deformation"][k]), fmt(v["force"][k])]
                if loads:
                    load = loads[name]
                    row += (
                        [fmt(float(load[q])) for q in ("static", "min", "max")]
                        if k == 2
                        else ["", "", ""]
                    )
                sup.add_row(*row)
        console.print(sup)
        if loads:
            console.print(
                "total load: static load along own z (compression positive) "
                "minus and plus the combined peak force"
                + (
                    " of the worst 100-30 combination"
                    if r.directional == "100-30" and len(r.directions) > 1
                    else ""
                )
            )
        console.print(
            "base shear (all supports on the floor): "
            + ", ".join(f"{a} {fmt(r.base_shear_n[i])} N" for i, a in enumerate(AXES))
        )
        for note in r.notes:
            console.print(f"note: {note}", soft_wrap=True)

    return render(draw, color=color)


def seismic_csv(result: SeismicResult) -> str:
    """One row per combined peak: ``quantity, item, component, value``."""
    r = result
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["quantity", "item", "component", "value"])
    for q, values in (
        ("relative_displacement", r.relative_displacement),
        ("absolute_acceleration", r.absolute_acceleration),
    ):
        for i, n in enumerate(DOF_NAMES):
            w.writerow([q, "body", n, f"{values[i]:.10g}"])
    for name, v in r.points.items():
        for q, values in v.items():
            for k, a in enumerate(AXES):
                w.writerow([f"point_{q}", name, a, f"{values[k]:.10g}"])
    for name, v in r.supports.items():
        for q, values in v.items():
            for k, a in enumerate(AXES):
                w.writerow([f"support_{q}", name, a, f"{values[k]:.10g}"])
    for i, a in enumerate(AXES):
        w.writerow(["base_shear", "floor", a, f"{r.base_shear_n[i]:.10g}"])
    for name, total in r.support_loads.items():
        for q in ("static", "min", "max"):
            w.writerow([f"support_load_{q}", name, "z", f"{float(total[q]):.10g}"])
    return buf.getvalue()


__all__ = ["seismic_csv", "seismic_payload", "seismic_table"]
