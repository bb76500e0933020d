"""Static checks under gravity: largest deflection and support tension."""

from __future__ import annotations

import numpy as np

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis.modal import TENSION_TOL, ModalResult
from eli_vib.checks.common import si, upper_margin
from eli_vib.checks.specs import CheckResult, Limits
from eli_vib.physics.rigid_body import point_transform

_NO_EQUILIBRIUM = (
    "no static equilibrium under gravity: the supports leave the body free to fall"
)


def deflection_check(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """Largest static displacement of the CM and the supports under gravity.

    Levelled air springs have no static sag (their valves hold them at their
    design height): the limit does not apply to them, and the check says so.
    """
    limit = limits.max_deflection
    if limit is None:
        return []
    name = "static: max deflection"
    q0 = result.static_deflection
    if q0 is None:
        return [CheckResult(name, False, None, limit, None, _NO_EQUILIBRIUM, "static")]
    system = result.system
    levelled = set(() if system.air is None else system.air.index)
    keep = [i for i in range(len(system.support_names)) if i not in levelled]
    positions = np.asarray(system.positions, float)[keep].reshape(-1, 3)
    points = np.vstack([np.zeros((1, 3)), positions])
    where = ["the CM", *(f"support '{system.support_names[i]}'" for i in keep)]
    u = point_transform(points) @ np.asarray(q0, dtype=float)  # (n + 1, 3)
    mag = np.linalg.norm(u, axis=1)
    i = int(np.argmax(mag))
    value = float(mag[i])
    passed = value <= limit
    word = "within" if passed else "above"
    detail = (
        f"largest static displacement under gravity {si(value, 'm')} at "
        f"{where[i]} is {word} the {si(limit, 'm')} limit"
    )
    if levelled:
        detail += (
            "; the air springs are levelled by their valves (no static sag): "
            "the limit does not apply to them"
        )
    return [
        CheckResult(
            name, passed, value, limit, upper_margin(value, limit), detail, "static"
        )
    ]


def tension_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """One result per support: value = local z reaction [N], limit 0 N."""
    if not limits.no_tension:
        return []
    if result.reactions is None:
        return [
            CheckResult(
                "tension: supports", False, None, 0.0, None, _NO_EQUILIBRIUM, "tension"
            )
        ]
    weight = result.system.mass * STANDARD_GRAVITY
    out = []
    for name, reaction in zip(
        result.system.support_names, np.asarray(result.reactions), strict=True
    ):
        rz = float(reaction[2])
        passed = bool(rz >= -TENSION_TOL * weight)
        if passed:
            detail = (
                f"support '{name}' is in compression under gravity "
                f"({si(rz, 'N')} along its own z axis)"
            )
        else:
            detail = (
                f"support '{name}' is in tension under gravity "
                f"({si(rz, 'N')} along its own z axis)"
            )
        out.append(
            CheckResult(
                f"tension: support {name}", passed, rz, 0.0, None, detail, "tension"
            )
        )
    return out
