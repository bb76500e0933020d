"""Total support loads against ``limits.support_load`` and the load ratings.

A support's total load is its static load under gravity plus the dynamic
load of each case (:mod:`eli_vib.analysis.loads`): the seismic case (``+-``
the combined peak, each 100-30 combination on its own), the platform's
``simulate:`` run (the extremes of the load history) and an entry's
harmonic case (``+-`` the force amplitude, the largest over its band). Each
bound is one check whose value is the governing total load [N] (compression
positive along own z) and whose ``case`` names the case that governs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from eli_vib import AXES
from eli_vib.analysis.loads import (
    LoadCase,
    TotalLoads,
    rating_doubts,
    symmetric_case,
    total_loads,
)
from eli_vib.analysis.modal import ModalResult
from eli_vib.checks.common import lower_margin, num, upper_margin
from eli_vib.checks.forces import largest_amplitudes
from eli_vib.checks.specs import CheckResult, Limits, SupportLoadCheck

NO_EQUILIBRIUM = (
    "no static equilibrium under gravity: the supports' static loads, and so "
    "their total loads, are not defined"
)


def static_rating_doubts(result: ModalResult) -> list[str]:
    """Supports whose static load is outside their ``load_rating`` (warnings)."""
    return rating_doubts(result.system, result.reactions)


def rating_checks(result: ModalResult) -> list[tuple[str, SupportLoadCheck]]:
    """Each support's ``load_rating`` as a check on that support (own z)."""
    ratings = result.system.load_rating
    if ratings is None:
        return []
    out = []
    for name, (lo, hi) in zip(result.system.support_names, ratings, strict=True):
        if lo is None and hi is None:
            continue
        out.append(
            (f"support_load: {name} rating", SupportLoadCheck(name, "z", lo, hi))
        )
    return out


def wanted(result: ModalResult, limits: Limits) -> bool:
    """Whether any support load is checked (a limit or a load rating)."""
    return bool(limits.support_load) or bool(rating_checks(result))


def _entry_name(check: SupportLoadCheck) -> str:
    name = f"support_load: {check.support or 'supports'} {check.axis}"
    if check.f_from_hz is not None and check.f_to_hz is not None:
        lo, hi = check.f_from_hz, check.f_to_hz
        name += f" ({num(lo)} Hz)" if lo == hi else f" ({num(lo)}-{num(hi)} Hz)"
    return name


def _harmonic(result: ModalResult, check: SupportLoadCheck) -> LoadCase | None:
    """The entry's harmonic case: ``+-`` the largest force amplitude."""
    lo, hi = check.f_from_hz, check.f_to_hz
    if not check.drives or lo is None or hi is None:
        return None
    span = f"{num(lo)} Hz" if lo == hi else f"{num(lo)}-{num(hi)} Hz"
    amplitude = largest_amplitudes(result, check.drives, lo, hi)
    return symmetric_case(f"harmonic, {span}", amplitude)


def support_load_checks(
    result: ModalResult,
    limits: Limits,
    cases: Sequence[LoadCase],
    *,
    dynamic: bool = True,
    why_static: str = "",
) -> list[CheckResult]:
    """One result per bound of each ``support_load`` entry and load rating.

    Parameters
    ----------
    result : ModalResult
        The platform (static loads: ``result.reactions``).
    limits : Limits
        ``limits.support_load``; the ratings come from the system.
    cases : sequence of LoadCase
        The dynamic cases every check sees (seismic, simulate).
    dynamic : bool
        Evaluate dynamic cases at all (False for an unstable platform:
        static loads only, ``why_static`` says why).
    """
    entries = [(_entry_name(c), c) for c in limits.support_load]
    entries += rating_checks(result)
    out: list[CheckResult] = []
    reactions = result.reactions
    for name, check in entries:
        bounds = [("min", check.min_n), ("max", check.max_n)]
        if reactions is None:
            out += [
                CheckResult(
                    f"{name}, {which}",
                    False,
                    None,
                    limit,
                    None,
                    NO_EQUILIBRIUM,
                    "support_load",
                )
                for which, limit in bounds
                if limit is not None
            ]
            continue
        own = list(cases) if dynamic else []
        harmonic = _harmonic(result, check) if dynamic else None
        if harmonic is not None:
            own.append(harmonic)
        totals = total_loads(np.asarray(reactions, dtype=float), own)
        note = why_static if not dynamic else ""
        if not own and not note:
            note = "static load only: no seismic, simulate or harmonic case"
        for which, limit in bounds:
            if limit is not None:
                out.append(
                    _verdict(result, check, totals, f"{name}, {which}", limit, note)
                )
    return out


def _verdict(
    result: ModalResult,
    check: SupportLoadCheck,
    totals: TotalLoads,
    name: str,
    limit: float,
    note: str,
) -> CheckResult:
    """The governing total load of the selected supports against one bound."""
    names = list(result.system.support_names)
    a = AXES.index(check.axis)
    rows = (
        np.arange(len(names))
        if check.support is None
        else np.array([names.index(check.support)])
    )
    lower = name.endswith(", min")
    values = totals.low[rows, a] if lower else totals.high[rows, a]
    k = int(np.argmin(values) if lower else np.argmax(values))
    i = int(rows[k])
    value = float(values[k])
    case = totals.cases[int(totals.low_case[i, a] if lower else totals.high_case[i, a])]
    static = float(totals.static[i, a])
    passed = value >= limit if lower else value <= limit
    word = "smallest" if lower else "largest"
    where = f"'{names[i]}' {check.axis}"
    if math.isinf(value):
        detail = (
            f"{word} load at {where} ({case.name}): unbounded (a free mode the "
            "floor or the load moves)"
        )
    else:
        change = value - static
        how = (
            f"static {num(static)} N"
            if case.name == "static"
            else f"static {num(static)} N {'-' if change < 0 else '+'} "
            f"{num(abs(change))} N" + (" (the peak, either sign)" if case.bound else "")
        )
        side = "within" if passed else ("below" if lower else "above")
        detail = (
            f"{word} load {num(value, limit)} N at {where} ({case.name}: {how}) "
            f"is {side} the {num(limit, value)} N limit"
        )
        if lower and not passed and limit == 0:
            detail += ": the support lifts off"
    if note:
        detail += f" ({note})"
    # relative to |limit|: a negative bound (tension allowed) keeps the sign
    margin = lower_margin(value, limit) if lower else upper_margin(value, limit)
    if margin is not None and limit < 0:
        margin = -margin
    return CheckResult(
        name,
        passed,
        value,
        limit,
        margin,
        detail,
        "support_load",
        case=case.name,
    )
