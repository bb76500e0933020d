"""Writers of ``eli-vib simulate``: the JSON document, the summary table and CSV."""

from __future__ import annotations

import csv
import io
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import AXES, DOF_NAMES, __version__
from eli_vib.analysis.simulate import SimulationResult
from eli_vib.physics.transient import Series, TransientResult
from eli_vib.report.common import fmt, heading, json_chunks, render

if TYPE_CHECKING:
    from rich.console import Console


def _peaks(s: Series, names: tuple[str, ...], index: tuple[int, ...] = ()) -> dict:
    peak, time, rms = (np.asarray(a) for a in (s.peak, s.time_s, s.rms))
    for i in index:
        peak, time, rms = peak[i], time[i], rms[i]
    return {
        n: {"value": float(peak[j]), "time_s": float(time[j]), "rms": float(rms[j])}
        for j, n in enumerate(names)
    }


def _history(s: Series, names: tuple[str, ...], index: tuple[int, ...] = ()) -> dict:
    assert s.history is not None
    h = np.asarray(s.history)
    for i in index:  # one support: (n, n_supports, 3) -> (n, 3)
        h = h[:, i]
    return {n: h[:, j] for j, n in enumerate(names)}


def simulate_payload(
    result: SimulationResult, source: str, *, history: bool = False
) -> dict[str, Any]:
    """The JSON document of ``eli-vib simulate``.

    Keys (contract): ``time_s``; ``peaks`` with ``relative_displacement``
    and ``absolute_acceleration`` per DOF, ``points`` per name and axis, and
    ``supports`` per name with ``deformation`` and ``force`` per own axis,
    each ``{"value", "time_s", "rms"}``; ``history``, the same tree with
    arrays, only when asked for; ``support_loads`` per support: the total
    load along its own z [N] (compression positive), ``static``, ``min`` and
    ``max`` (static plus the extremes of the load change over the samples,
    kept whether or not the history is; ``support_loads_bound`` true where
    only the bound static +- peak is known), empty without a static
    equilibrium.
    """
    r = result.response
    out: dict[str, Any] = {
        "source": source,
        "eli_vib_version": __version__,
        "units": "SI: m, rad, m/s^2, rad/s^2, N; relative to the floor where "
        "relative, about static equilibrium",
        "dt_s": r.dt,
        "n_steps": r.n_steps,
        "duration_s": r.duration_s,
        "natural_frequency_hz": result.natural_hz,
        "classical_damping": result.classical,
        "peaks": _tree(r, _peaks),
        "support_loads": _loads(result),
        "support_loads_bound": _bound(result),
        "warnings": result.warnings,
    }
    out["time_s"] = r.time_s if history else [0.0, r.duration_s]
    if history:
        out["history"] = _tree(r, _history)
    return out


def _tree(r: TransientResult, leaf: Callable[..., dict]) -> dict[str, Any]:
    """The contract's tree of series, each turned into ``leaf(series, names)``."""
    tree: dict[str, Any] = {
        "relative_displacement": leaf(r.displacement, DOF_NAMES),
        "absolute_acceleration": leaf(r.acceleration, DOF_NAMES),
        "points": {
            name: {
                "relative_displacement": leaf(r.point_displacement[name], AXES),
                "absolute_acceleration": leaf(r.point_acceleration[name], AXES),
            }
            for name in r.point_displacement
        },
        "supports": {},
    }
    if r.support_stroke is not None and r.support_force is not None:
        tree["supports"] = {
            name: {
                "deformation": leaf(r.support_stroke, AXES, (i,)),
                "force": leaf(r.support_force, AXES, (i,)),
            }
            for i, name in enumerate(r.support_names)
        }
    return tree


def _loads(result: SimulationResult) -> dict[str, dict[str, float]]:
    """Per support: static, min and max total load along own z [N]."""
    return {
        name: {q: float(v[q]) for q in ("static", "min", "max")}
        for name, v in result.support_loads.items()
    }


_LABELS = {
    "displacement": ("relative displacement", ("m", "rad")),
    "velocity": ("relative velocity", ("m/s", "rad/s")),
    "acceleration": ("absolute acceleration", ("m/s²", "rad/s²")),
    "point_displacement": ("relative displacement", ("m",)),
    "point_acceleration": ("absolute acceleration", ("m/s²",)),
    "support_stroke": ("deformation (stroke)", ("m",)),
    "support_force": ("force", ("N",)),
}


def _unit(quantity: str, component: str) -> str:
    units = _LABELS[quantity][1]
    return units[1] if len(units) > 1 and component.startswith("phi") else units[0]


def simulate_table(
    result: SimulationResult, source: str, title: str, *, color: bool | None = None
) -> str:
    """Summary of ``eli-vib simulate``: peak, its time and RMS of each series."""
    from rich import box  # deferred with rich (see report.common.render)
    from rich.table import Table

    r = result.response

    def draw(console: Console) -> None:
        heading(console, title, source)
        console.print(
            f"{r.n_steps:,} steps of {fmt(r.dt)} s ({fmt(r.duration_s)} s), "
            + ("classical damping" if result.classical else "complex modes")
        )
        t = Table(box=box.SIMPLE_HEAD, title="Peaks and RMS", title_justify="left")
        for col in ("series", "of", "", "peak", "at t [s]", "RMS"):
            t.add_column(
                col, justify="right" if col in ("peak", "at t [s]", "RMS") else "left"
            )
        for ch in r.channels():
            if ch.quantity == "velocity" or (ch.peak == 0 and ch.rms == 0):
                continue
            unit = _unit(ch.quantity, ch.component)
            t.add_row(
                _LABELS[ch.quantity][0],
                ch.item or "body",
                ch.component,
                f"{fmt(ch.peak)} {unit}",
                f"{ch.time_s:.4g}",
                f"{fmt(ch.rms)} {unit}",
            )
        console.print(t)
        loads = _loads(result)
        if loads:
            bound = _bound(result)
            lt = Table(
                box=box.SIMPLE_HEAD,
                title="Support loads, own z (compression positive)",
                title_justify="left",
            )
            for col in ("support", "static [N]", "total min [N]", "total max [N]"):
                lt.add_column(col, justify="left" if col == "support" else "right")
            for name, v in loads.items():
                lt.add_row(name, fmt(v["static"]), fmt(v["min"]), fmt(v["max"]))
            console.print(lt)
            if bound:
                console.print(
                    "total loads without the history: static minus and plus the "
                    "peak force (a bound); with the history, its extremes"
                )

    return render(draw, color=color)


def _bound(result: SimulationResult) -> bool:
    """Whether the total loads are the bound static +- peak (not extremes)."""
    case = result.load_case()
    return case is not None and case.bound


def simulate_json(
    result: SimulationResult, source: str, *, history: bool = False
) -> Iterator[str]:
    """The JSON of :func:`simulate_payload`, in pieces (see ``json_chunks``)."""
    return json_chunks(simulate_payload(result, source, history=history))


CSV_ROWS = 20_000
"""Time steps formatted at a time by :func:`simulate_csv_chunks`."""


def simulate_csv_chunks(result: SimulationResult) -> Iterator[str]:
    """:func:`simulate_csv` in pieces of :data:`CSV_ROWS` rows.

    Header: ``time_s``, then one column per series,
    ``QUANTITY[_ITEM]_COMPONENT [UNIT]`` (``displacement_Z [m]``,
    ``point_acceleration_pump_x [m/s^2]``, ``support_force_A_z [N]``).
    """
    r = result.response
    header = ["time_s"]
    cols: list[np.ndarray] = [r.time_s]
    for ch in r.channels():
        if ch.history is None:
            continue
        name = "_".join(p for p in (ch.quantity, ch.item, ch.component) if p)
        unit = _unit(ch.quantity, ch.component).replace("²", "^2")  # ASCII
        header.append(f"{name} [{unit}]")
        cols.append(ch.history)
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(header)
    yield buf.getvalue()
    line = ",".join(["%.10g"] * len(cols)) + "\n"  # as f"{v:.10g}", in C
    n = len(cols[0])
    for start in range(0, n, CSV_ROWS):
        block = np.column_stack([np.asarray(c)[start : start + CSV_ROWS] for c in cols])
        yield (line * len(block)) % tuple(block.ravel().tolist())


def simulate_csv(result: SimulationResult) -> str:
    """One row per time step, one column per series (needs the histories)."""
    return "".join(simulate_csv_chunks(result))


__all__ = [
    "simulate_csv",
    "simulate_csv_chunks",
    "simulate_json",
    "simulate_payload",
    "simulate_table",
]
