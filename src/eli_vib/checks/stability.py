"""The built-in stability check: the platform must stand under its weight.

It runs on every platform, whatever its limits say (as a free mode fails a
frequency band): the load factor of
:attr:`eli_vib.analysis.modal.ModalResult.stability` (the multiple of the
weight at which the platform tips) must reach ``limits.stability:
{min_load_factor}`` (default :data:`eli_vib.checks.specs.MIN_LOAD_FACTOR`).
An unstable platform has no harmonic, seismic or time response: the checks
that need one are not evaluated, and this check's detail says which.
"""

from __future__ import annotations

import math

from eli_vib.analysis.modal import ModalResult
from eli_vib.checks.common import lower_margin, num
from eli_vib.checks.specs import CheckResult, Limits

NAME = "stability: load factor"


def responds(result: ModalResult) -> bool:
    """Whether the platform's modes give a response (not unstable with gravity).

    With ``gravity_stiffness: false`` the modes leave the load stiffness
    out, so the idealised platform responds even where it would tip.
    """
    s = result.stability
    return s is None or s.stable or not s.gravity_stiffness


def response_kinds(limits: Limits) -> list[str]:
    """The limits that need a response (not evaluated on an unstable platform)."""
    kinds = [
        ("ground", bool(limits.ground)),
        ("human", bool(limits.human)),
        ("support_force", bool(limits.support_force)),
        ("seismic", limits.seismic is not None),
        ("support_load (its dynamic cases)", bool(limits.support_load)),
    ]
    return [k for k, given in kinds if given]


def stability_check(result: ModalResult, limits: Limits) -> CheckResult:
    """The platform's load factor against ``limits.stability_min_load_factor``.

    Value: the load factor [-] (inf when the weight only stiffens); limit:
    the least load factor; margin ``load_factor / min - 1``. Fails an
    unstable platform (load factor below 1), one short of the margin, and
    one without static equilibrium (it falls).
    """
    need = limits.stability_min_load_factor
    s = result.stability
    if s is None:
        return CheckResult(
            NAME,
            False,
            None,
            need,
            None,
            "no static equilibrium under gravity (the weight acts along a "
            "direction the supports leave free): the platform falls",
            "stability",
        )
    factor = s.load_factor
    if math.isinf(factor):
        detail = (
            "the weight only stiffens the platform (its load points are not "
            "below the centre of mass): it cannot tip"
        )
        passed = s.stable
    elif not s.stable:
        detail = (
            f"unstable under its weight: it tips at {num(factor)} x its weight "
            "(load factor below 1)"
        )
        if s.unstable_modes:
            motions = ", ".join(f"mode {u.mode} ({u.label})" for u in s.unstable_modes)
            verb = "diverges" if len(s.unstable_modes) == 1 else "diverge"
            detail += f"; {motions} {verb}"
        detail += f"; it {s.advice()}"
        skipped = response_kinds(limits)
        if skipped and s.gravity_stiffness:
            detail += (
                f"; not evaluated: {', '.join(skipped)} (an unstable platform "
                "has no harmonic, seismic or time response)"
            )
        passed = False
    else:
        passed = factor >= need
        if passed:
            detail = (
                f"the platform tips at {num(factor, need)} x its weight, at or "
                f"above the required {num(need, factor)}"
            )
        else:
            detail = (
                f"the platform tips at {num(factor, need)} x its weight, below "
                f"the required {num(need, factor)} (limits.stability."
                f"min_load_factor); it {s.advice(need)}"
            )
    if not s.gravity_stiffness:
        detail += (
            " (gravity_stiffness: false: the modes and responses leave the "
            "load stiffness out; this load factor includes it)"
        )
    return CheckResult(
        NAME,
        passed,
        factor,
        need,
        lower_margin(factor, need),
        detail,
        "stability",
    )
