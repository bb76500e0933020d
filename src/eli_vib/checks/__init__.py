"""Design checks: verdicts of a modal result against limits, no physics.

Each check compares one measured quantity with one limit and returns a
:class:`CheckResult`; :func:`run_checks` runs every limit that is set.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from eli_vib.analysis.modal import ModalResult
from eli_vib.checks.forces import support_force_checks
from eli_vib.checks.modal import (
    avoid_checks,
    decoupling_checks,
    frequency_checks,
    mode_checks,
    mode_problems,
    separation_checks,
)
from eli_vib.checks.seismic import seismic_checks, seismic_result
from eli_vib.checks.specs import (
    HUMAN_WEIGHTINGS,
    KINDS,
    AvoidBand,
    CheckResult,
    GroundCheck,
    HumanCheck,
    Limits,
    ModeLimit,
    ModePair,
    SeismicLimits,
    SeismicPointCheck,
    SupportForceCheck,
)
from eli_vib.checks.static import deflection_check, tension_checks
from eli_vib.checks.vibration import (
    GroundResponse,
    ground_checks,
    ground_response,
    human_checks,
    human_response,
)
from eli_vib.design import SeismicCase


def limit_problems(result: ModalResult, limits: Limits) -> list[str]:
    """Limits that do not fit this design (a label no mode has, mode 7 of six).

    These are input mistakes, to be reported as such (exit code 2), not
    failed checks; each message starts with where the limit was written.
    """
    return mode_problems(result, limits)


def run_checks(
    result: ModalResult, limits: Limits, seismic_case: SeismicCase | None = None
) -> list[CheckResult]:
    """Evaluate every set limit against a modal result.

    One result per check instance: per non-rigid mode for the frequency
    band; per :class:`ModeLimit`; per (avoid band, non-rigid mode); per
    adjacent pair of non-rigid modes for separation; per non-rigid mode for
    decoupling; one for the static deflection; per support for tension (one
    overall when there is no static equilibrium); per (ground check, point
    axis); per human check. Results come in that order.

    Parameters
    ----------
    result : ModalResult
        Modal analysis (:func:`eli_vib.analysis.modal.analyse`); the
        vibration checks share its response model (support dampers plus the
        damping it was made with).
    limits : Limits
        Design limits; unset ones are not checked.
    seismic_case : SeismicCase, optional
        The platform's seismic case (needed when ``limits.seismic`` is set).

    Returns
    -------
    list of CheckResult
    """
    return [
        *frequency_checks(result, limits),
        *mode_checks(result, limits),
        *avoid_checks(result, limits),
        *separation_checks(result, limits),
        *decoupling_checks(result, limits),
        *deflection_check(result, limits),
        *tension_checks(result, limits),
        *ground_checks(result, limits),
        *human_checks(result, limits),
        *support_force_checks(result, limits),
        *seismic_checks(result, limits, seismic_result(result, limits, seismic_case)),
    ]


def sort_for_report(results: Sequence[CheckResult]) -> list[CheckResult]:
    """Failures first, each group in its original order (stable).

    Parameters
    ----------
    results : sequence of CheckResult
        As returned by :func:`run_checks`.

    Returns
    -------
    list of CheckResult
    """
    return sorted(unique_names(results), key=lambda r: r.passed)


def unique_names(results: Sequence[CheckResult]) -> list[CheckResult]:
    """Make check names unique (``#2``, ``#3`` ...), as JUnit testcases must be.

    Two checks of the same kind and subject (e.g. the same point against the
    same curve by two methods) would otherwise merge in a CI report.
    """
    seen: dict[str, int] = {}
    out = []
    for r in results:
        n = seen.get(r.name, 0) + 1
        seen[r.name] = n
        out.append(r if n == 1 else replace(r, name=f"{r.name} #{n}"))
    return out


__all__ = [
    "HUMAN_WEIGHTINGS",
    "KINDS",
    "AvoidBand",
    "CheckResult",
    "GroundCheck",
    "GroundResponse",
    "HumanCheck",
    "Limits",
    "ModeLimit",
    "ModePair",
    "SeismicLimits",
    "SeismicPointCheck",
    "SupportForceCheck",
    "ground_response",
    "human_response",
    "limit_problems",
    "run_checks",
    "sort_for_report",
]
