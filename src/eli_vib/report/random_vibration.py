"""Writers of ``eli-vib random``: the JSON document, the summary table and CSV."""

from __future__ import annotations

import csv
import io
import sys
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import __version__
from eli_vib.analysis.random_vibration import RandomResult
from eli_vib.report.common import fmt, render
from eli_vib.report.plain import PIPE_WIDTH, Part, Table, draw, plain

if TYPE_CHECKING:
    from rich.console import Console


def _tree(result: RandomResult, values: np.ndarray) -> dict[str, Any]:
    """The ``simulate`` ``peaks`` tree, each leaf ``values[series]``."""
    tree: dict[str, Any] = {
        "relative_displacement": {},
        "absolute_acceleration": {},
        "points": {},
        "supports": {},
    }
    for path, v in zip(result.paths, values, strict=True):
        node = tree
        for part in path[:-1]:
            node = node.setdefault(part, {})
        node[path[-1]] = v if isinstance(v, np.ndarray) else float(v)
    return tree


def _unit(path: tuple[str, ...]) -> str:
    quantity, component = path[-2], path[-1]
    rot = component.startswith("phi")
    return {
        "relative_displacement": "rad" if rot else "m",
        "absolute_acceleration": "rad/s²" if rot else "m/s²",
        "deformation": "m",
        "force": "N",
    }[quantity]


def random_payload(
    result: RandomResult, source: str, *, history: bool = False
) -> dict[str, Any]:
    """The JSON document of ``eli-vib random``.

    Keys (contract): ``rms``, ``three_sigma``, ``peak``, ``zero_crossing_hz``
    and ``peak_factor``, each the tree of ``simulate``'s ``peaks``
    (``relative_displacement.{DOF}``, ``absolute_acceleration.{DOF}``,
    ``points.NAME.relative_displacement|absolute_acceleration.{x,y,z}``,
    ``supports.NAME.deformation|force.{x,y,z}``) with a number at each leaf
    (SI); ``duration_s`` of the peak factor; ``inputs`` (label, kind, axis,
    RMS, the PSD as given in SI); ``band_velocity``: per point and axis the
    one-third-octave RMS absolute velocity [m/s] at ``nominal_hz``; with
    ``history``, ``psd``: the grid ``frequency_hz``, each input's PSD and
    the response PSDs as the same tree of arrays [unit²/Hz].
    """
    out: dict[str, Any] = {
        "source": source,
        "eli_vib_version": __version__,
        "units": "SI: m, rad, m/s^2, rad/s^2, N; one-sided PSD per Hz; "
        "relative to the floor where relative",
        "duration_s": result.duration_s,
        "natural_frequency_hz": result.natural_hz,
        "inputs": [
            {
                "label": i.label,
                "kind": i.kind,
                "axis": ("X", "Y", "Z")[i.index]
                if i.kind == "base"
                else "xyz"[i.index],
                "unit": i.unit,
                "rms": float(rms),
                "frequency_hz": i.frequency_hz,
                "psd": i.psd,
            }
            for i, rms in zip(result.inputs, result.input_rms, strict=True)
        ],
        "rms": _tree(result, result.rms),
        "three_sigma": _tree(result, 3.0 * result.rms),
        "peak": _tree(result, result.peak),
        "zero_crossing_hz": _tree(result, result.zero_crossing_hz),
        "peak_factor": _tree(result, result.peak_factor),
        "band_velocity": {
            "nominal_hz": result.band_nominal_hz,
            "centre_hz": result.band_centre_hz,
            "points": {
                name: {a: v[j] for j, a in enumerate("xyz")}
                for name, v in result.band_velocity.items()
            },
        },
        "warnings": result.warnings,
    }
    if history:
        out["psd"] = {
            "frequency_hz": result.frequency_hz,
            "inputs": list(result.input_psd),
            "response": _tree(result, result.psd),
        }
    return out


def _parts(result: RandomResult) -> list[Part]:
    """The lines and tables of :func:`random_table`."""
    parts: list[Part] = []
    for i, rms in zip(result.inputs, result.input_rms, strict=True):
        unit = "m/s²" if i.kind == "base" else "N"
        parts.append(
            f"input {i.label}: {fmt(float(i.frequency_hz[0]))} to "
            f"{fmt(float(i.frequency_hz[-1]))} Hz, RMS {fmt(float(rms))} {unit}"
        )
    parts.append(
        f"expected peak over {fmt(result.duration_s)} s (Davenport); "
        "inputs uncorrelated"
    )
    rows = []
    for k, path in enumerate(result.paths):
        rms = float(result.rms[k])
        if rms == 0:
            continue
        unit = _unit(path)
        rows.append(
            [
                path[-2].replace("_", " "),
                "body" if len(path) == 2 else path[1],
                path[-1],
                f"{fmt(rms)} {unit}",
                f"{fmt(3 * rms)} {unit}",
                f"{fmt(float(result.peak[k]))} {unit}",
                f"{float(result.zero_crossing_hz[k]):.4g}",
            ]
        )
    heads = ("series", "of", "", "RMS", "3 sigma", "peak", "nu0 [Hz]")
    columns = [(h, "left" if n < 3 else "right", False) for n, h in enumerate(heads)]
    parts.append(Table("RMS and peaks", columns, rows))
    band_rows = []
    for name, v in result.band_velocity.items():
        for j, a in enumerate("xyz"):
            if not v.shape[1]:
                continue
            k = int(np.argmax(v[j]))
            if v[j, k] > 0:
                band_rows.append(
                    [
                        name,
                        a,
                        fmt(float(v[j, k]) * 1e6),
                        fmt(float(result.band_nominal_hz[k])),
                    ]
                )
    if band_rows:
        band_heads = ("point", "axis", "velocity [µm/s RMS]", "band [Hz]")
        columns = [
            (h, "left" if n < 2 else "right", False) for n, h in enumerate(band_heads)
        ]
        parts.append(
            Table(
                "Largest one-third-octave RMS velocity (absolute)", columns, band_rows
            )
        )
    return parts


def random_table(
    result: RandomResult, source: str, title: str, *, color: bool | None = None
) -> str:
    """Summary of ``eli-vib random``: RMS, 3 sigma, expected peak of each series.

    Off a terminal laid out by :mod:`eli_vib.report.plain` (no rich), as
    ``modal``'s table.
    """
    parts = _parts(result)
    tty = sys.stdout.isatty() if color is None else color
    if not tty:
        text = plain(title, source, parts, PIPE_WIDTH)
        if text is not None:
            return text

    def draw_all(console: Console) -> None:
        draw(console, title, source, parts)

    return render(draw_all, color=color)


def _column(path: tuple[str, ...]) -> str:
    return ".".join(path) + f" [{_unit(path).replace('²', '^2')}^2/Hz]"


def random_csv(result: RandomResult) -> str:
    """One row per grid frequency: the input PSDs, then every response PSD."""
    header = ["frequency_hz"]
    header += [f"input.{i.label} [{i.unit.replace('²', '^2')}]" for i in result.inputs]
    header += [_column(p) for p in result.paths]
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(header)
    block = np.column_stack([result.frequency_hz, result.input_psd.T, result.psd.T])
    line = ",".join(["%.10g"] * block.shape[1]) + "\n"
    buf.write((line * len(block)) % tuple(block.ravel().tolist()))
    return buf.getvalue()


__all__ = ["random_csv", "random_payload", "random_table"]
