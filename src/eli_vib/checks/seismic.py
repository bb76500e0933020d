"""Seismic verdicts: combined response-spectrum peaks against ``limits.seismic``."""

from __future__ import annotations

import math

import numpy as np

from eli_vib import AXES, STANDARD_GRAVITY
from eli_vib.analysis.modal import ModalResult
from eli_vib.analysis.seismic import SeismicResult, seismic
from eli_vib.checks.common import num, upper_margin
from eli_vib.checks.specs import CheckResult, Limits
from eli_vib.design import SeismicCase


def seismic_result(
    result: ModalResult, limits: Limits, case: SeismicCase | None
) -> SeismicResult | None:
    """The response-spectrum analysis the seismic limits need (None: none set)."""
    if limits.seismic is None:
        return None
    if case is None:
        raise ValueError("seismic limits need the seismic case (its spectrum)")
    return seismic(result, result.damping, case)


def _result(
    name: str,
    value: float,
    limit: float,
    detail_of: str,
    unit: str,
    kind: str,
    scale: float = 1.0,
    unbounded: str = "unbounded",
) -> CheckResult:
    """A verdict; the detail gives the values times ``scale`` in ``unit``.

    ``unbounded`` says why an infinite value is (:func:`why_unbounded`).
    """
    passed = value <= limit
    if math.isinf(value):
        detail = f"{detail_of}: {unbounded}"
    else:
        word = "within" if passed else "above"
        v, lim = value * scale, limit * scale
        detail = (
            f"{detail_of} {num(v, lim)} {unit} is {word} the {num(lim, v)} {unit} limit"
        )
    return CheckResult(
        name, passed, value, limit, upper_margin(value, limit), detail, kind
    )


def why_unbounded(quake: SeismicResult) -> str:
    """Why a combined peak is infinite: a free mode the floor moves, or overflow."""
    free = sorted(
        {
            int(j)
            for sd in quake.sd_m.values()
            for j in np.flatnonzero(np.isinf(sd) & quake.rigid)
        }
    )
    if free:
        modes = ", ".join(f"{j + 1} ({quake.labels[j]})" for j in free)
        word = "mode" if len(free) == 1 else "modes"
        return f"unbounded (free {word} {modes}, which the floor moves)"
    return (
        "not finite: no mode is free, the response overflows double precision "
        "(check the magnitudes of the spectrum or record and of the platform)"
    )


def _largest(
    per_item: dict[str, dict[str, np.ndarray]], quantity: str, axis: str | None
) -> tuple[float, str, str]:
    """Largest value of ``quantity`` over items and axes: value, item, axis."""
    axes = [AXES.index(axis)] if axis is not None else [0, 1, 2]
    best, where, which = -1.0, "", ""
    for item, values in per_item.items():
        for a in axes:
            v = float(values[quantity][a])
            if np.isnan(v):  # never let an undefined peak pass: unbounded
                v = np.inf
            if v > best:
                best, where, which = v, item, AXES[a]
    return best, where, which


def seismic_checks(
    result: ModalResult, limits: Limits, quake: SeismicResult | None
) -> list[CheckResult]:
    """Support stroke and force, point displacement and acceleration.

    One result per limit: the stroke and force limits take the largest over
    every support (and axis, unless one is given), a point limit the largest
    of its axes.
    """
    spec = limits.seismic
    if spec is None:
        return []
    assert quake is not None
    out = []
    case = f"{quake.description.get('code')} seismic case"
    why = why_unbounded(quake)
    supports = (
        ("stroke", "deformation", spec.max_stroke, spec.stroke_axis, "m"),
        ("force", "force", spec.max_force, spec.force_axis, "N"),
    )
    for what, quantity, limit, axis, unit in supports:
        if limit is None:
            continue
        v, s, a = _largest(quake.supports, quantity, axis)
        word = "deformation" if what == "stroke" else "force"
        out.append(
            _result(
                f"seismic: support {what} " + (axis or "(any axis)"),
                v,
                limit,
                f"largest support {word} ({case}) at '{s}' {a}",
                unit,
                f"seismic_{what}",
                unbounded=why,
            )
        )
    for p in spec.points:
        key = (
            "relative_displacement"
            if p.quantity == "displacement"
            else "absolute_acceleration"
        )
        v, _, a = _largest({p.point: quake.points[p.point]}, key, p.axis)
        if p.quantity == "displacement":
            out.append(
                _result(
                    f"seismic: {p.point} displacement",
                    v,
                    p.max_value,
                    f"peak displacement relative to the floor ({case}) along {a}",
                    "m",
                    "seismic_displacement",
                    unbounded=why,
                )
            )
            continue
        out.append(
            _result(
                f"seismic: {p.point} acceleration",
                v,
                p.max_value,
                f"peak absolute acceleration ({case}) along {a}",
                "g" if p.in_g else "m/s^2",
                "seismic_acceleration",
                1.0 / STANDARD_GRAVITY if p.in_g else 1.0,
                unbounded=why,
            )
        )
    return out
