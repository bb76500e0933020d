"""How a report names an excitation: its unit, JSON entry and one-line text."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from eli_vib.design import Drive
from eli_vib.report.common import fmt

__all__ = [
    "drive_payload",
    "drive_text",
    "drives_text",
    "input_unit",
    "ratio_unit",
    "transfer_unit",
]


def input_unit(d: Drive) -> str:
    """The unit of a drive's amplitude: ``N``, ``N·m``, ``m``, ``rad/s²`` ..."""
    if d.unbalance:
        return "kg·m"
    if d.kind == "force":
        return "N"
    if d.kind == "torque":
        return "N·m"
    rot = d.index >= 3
    return {
        "displacement": "rad" if rot else "m",
        "velocity": "rad/s" if rot else "m/s",
        "acceleration": "rad/s²" if rot else "m/s²",
    }[d.base_input]


def ratio_unit(response: str, per: str) -> str:
    """``response`` per ``per``: ``m/N``, ``rad/(N·m)``, ``m/m``."""
    top = f"({response})" if "/" in response else response
    return f"{top}/({per})" if ("·" in per or "/" in per) else f"{top}/{per}"


def transfer_unit(response: str, drives: Sequence[Drive]) -> str:
    """The unit a response is shown in: per unit input for one unit drive.

    One drive of amplitude 1 (``sweep --force Fz``): the response is the
    transfer function, ``m/N``, ``rad/(N·m)``, ``rad/m``; any other
    amplitude, or several drives: the response's own unit (``m``, ``rad``).
    """
    if len(drives) == 1 and abs(drives[0].amplitude) == 1.0:
        return ratio_unit(response, input_unit(drives[0]))
    return response


def drive_payload(d: Drive) -> dict[str, Any]:
    """JSON description of one drive."""
    out: dict[str, Any] = {
        "kind": d.kind,
        "direction": d.direction,
        "amplitude": abs(d.amplitude),
        "phase_deg": float(np.degrees(np.angle(d.amplitude))),
        "label": d.label,
    }
    if d.kind == "base":
        out["base_input"] = d.base_input
    if d.r is not None:
        out["point"] = [float(v) for v in d.r]
    if d.unbalance:
        # amplitude: U [kg m] (times its unit phasor); the force is U omega^2
        out["unbalance_kg_m"] = abs(d.amplitude)
        if d.speed_rpm is not None:
            out["speed_rpm"] = list(d.speed_rpm)
    if d.frequency_hz is not None:
        out["frequency_hz"] = d.frequency_hz
    return out


def drive_text(d: Drive) -> str:
    """``Fz at motor_bearing: 500 N, phase 0 deg``."""
    unit = input_unit(d)
    phase = float(np.degrees(np.angle(d.amplitude)))
    return f"{d.label}: {fmt(abs(d.amplitude))} {unit}" + (
        f", phase {phase:.4g}°" if abs(phase) > 1e-9 else ""
    )


def drives_text(drives: Sequence[Drive]) -> str:
    """The excitation line of a report: each drive's text, ``; `` between.

    An unbalance (two force components) is one entry: ``unbalance about +z
    (ccw) at rotor: 0.012 kg·m`` (the phase of its first component).
    """
    out, last = [], None
    for d in drives:
        if d.unbalance and d.label == last:
            continue  # the second component of the same unbalance
        out.append(drive_text(d))
        last = d.label if d.unbalance else None
    return "; ".join(out)
