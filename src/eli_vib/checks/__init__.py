"""Design checks: verdicts of a modal result against limits, no physics.

Each check compares one measured quantity with one limit and returns a
:class:`CheckResult`; :func:`run_checks` runs every limit that is set.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

from eli_vib.analysis.modal import ModalResult
from eli_vib.analysis.seismic import (
    seismic as spectrum_analysis,
)  # not .seismic: a submodule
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
    MIN_LOAD_FACTOR,
    AvoidBand,
    BandResult,
    CheckResult,
    GroundCheck,
    HumanCheck,
    Limits,
    ModeLimit,
    ModePair,
    SeismicLimits,
    SeismicPointCheck,
    SupportForceCheck,
    SupportLoadCheck,
    WeightedAxes,
)
from eli_vib.checks.stability import responds, stability_check
from eli_vib.checks.static import deflection_check, tension_checks
from eli_vib.checks.support_load import (
    static_rating_doubts,
    support_load_checks,
)
from eli_vib.checks.support_load import wanted as loads_wanted
from eli_vib.checks.vibration import (
    GroundResponse,
    ground_checks,
    ground_response,
    human_checks,
    human_response,
)
from eli_vib.design import SeismicCase

if TYPE_CHECKING:  # the time-domain code loads only when a check runs it
    from eli_vib.analysis.simulate import SimulationResult


def limit_problems(result: ModalResult, limits: Limits) -> list[str]:
    """Limits that do not fit this design (a label no mode has, mode 7 of six).

    These are input mistakes, to be reported as such (exit code 2), not
    failed checks; each message starts with where the limit was written.
    """
    return mode_problems(result, limits)


def run_checks(
    result: ModalResult,
    limits: Limits,
    seismic_case: SeismicCase | None = None,
    simulation: SimulationResult | None = None,
) -> list[CheckResult]:
    """Evaluate every set limit against a modal result.

    One result per check instance: per non-rigid mode for the frequency
    band; per :class:`ModeLimit`; per (avoid band, non-rigid mode); per
    adjacent pair of non-rigid modes for separation; per non-rigid mode for
    decoupling; one for the static deflection; per support for tension (one
    overall when there is no static equilibrium); per (ground check, point
    axis); per human check; per support force limit; per seismic limit; per
    bound of each support load limit and load rating. Results come in that
    order. The built-in stability check is :func:`all_checks`'s.

    On a platform that is unstable under its weight (with the load stiffness
    in its modes) the checks that need a response (ground, human, support
    force, seismic, the dynamic cases of the support loads) are left out:
    that response does not exist (the stability check says so).

    Parameters
    ----------
    result : ModalResult
        Modal analysis (:func:`eli_vib.analysis.modal.analyse`); the
        vibration checks share its response model (support dampers plus the
        damping it was made with).
    limits : Limits
        Design limits; unset ones are not checked.
    seismic_case : SeismicCase, optional
        The platform's seismic case (needed when ``limits.seismic`` is set;
        with support loads checked, their seismic case).
    simulation : SimulationResult, optional
        The platform's ``simulate:`` run (a case of the support loads).

    Returns
    -------
    list of CheckResult
    """
    out = [
        *frequency_checks(result, limits),
        *mode_checks(result, limits),
        *avoid_checks(result, limits),
        *separation_checks(result, limits),
        *decoupling_checks(result, limits),
        *deflection_check(result, limits),
        *tension_checks(result, limits),
    ]
    loads = loads_wanted(result, limits)
    if not responds(result):
        if loads:
            why = "static load only: the platform is unstable"
            out += support_load_checks(
                result, limits, [], dynamic=False, why_static=why
            )
        return out
    quake = seismic_result(result, limits, seismic_case)
    if quake is None and loads and seismic_case is not None:
        quake = spectrum_analysis(result, result.damping, seismic_case)
    out += [
        *ground_checks(result, limits),
        *human_checks(result, limits),
        *support_force_checks(result, limits),
        *seismic_checks(result, limits, quake if limits.seismic else None),
    ]
    if loads:
        cases = [] if quake is None else quake.load_cases()
        sim = None if simulation is None else simulation.load_case()
        if sim is not None:
            cases.append(sim)
        out += support_load_checks(result, limits, cases)
    return out


def all_checks(
    result: ModalResult,
    limits: Limits,
    seismic_case: SeismicCase | None = None,
    simulation: SimulationResult | None = None,
) -> list[CheckResult]:
    """The built-in stability check, then :func:`run_checks` (what ``check`` runs)."""
    return [
        stability_check(result, limits),
        *run_checks(result, limits, seismic_case, simulation),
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
    "MIN_LOAD_FACTOR",
    "AvoidBand",
    "BandResult",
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
    "SupportLoadCheck",
    "WeightedAxes",
    "all_checks",
    "ground_response",
    "human_response",
    "limit_problems",
    "run_checks",
    "sort_for_report",
    "stability_check",
    "static_rating_doubts",
]
