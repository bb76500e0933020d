"""Vibration checks: ground-borne vibration against criterion curves, ISO 2631 comfort.

The physics is in :mod:`eli_vib.physics.ground` and
:mod:`eli_vib.physics.comfort`; this module picks the bands a criterion
defines, evaluates them on the modal result's shared response model and
words the verdicts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from eli_vib import AXES
from eli_vib.analysis.modal import ModalResult
from eli_vib.checks.common import num, upper_margin
from eli_vib.checks.specs import (
    BandResult,
    CheckResult,
    GroundCheck,
    HumanCheck,
    Limits,
    WeightedAxes,
)
from eli_vib.physics import criteria
from eli_vib.physics.comfort import weighted_acceleration
from eli_vib.physics.ground import GROUND_N_SUB, band_velocity_rms

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class GroundResponse:
    """Band RMS velocity of a point under ground-borne vibration.

    Attributes
    ----------
    bands_hz : ndarray, shape (n_bands,)
        Nominal centres of the checked bands (those inside the criterion's
        range) [Hz].
    velocity_rms : ndarray, shape (n_point_axes, n_bands)
        Point RMS velocity per point axis and band [m/s]; inf where an
        undamped resonance makes it unbounded.
    limit_rms : ndarray, shape (n_bands,)
        Criterion RMS velocity at the nominal band centres [m/s].
    undamped_mode : ndarray of int, shape (n_point_axes, n_bands)
        0-based index of the undamped mode that makes the band unbounded,
        -1 where the band is bounded.
    undamped_hz : ndarray, shape (n_point_axes, n_bands)
        Its natural frequency [Hz] (nan where bounded).
    floor_rms : dict of str to ndarray, shape (n_bands,)
        Per ground axis: the floor's RMS velocity in the checked bands [m/s].
    """

    bands_hz: FloatArray
    velocity_rms: FloatArray
    limit_rms: FloatArray
    undamped_mode: npt.NDArray[np.intp]
    undamped_hz: FloatArray
    floor_rms: dict[str, FloatArray] = field(default_factory=dict)

    def floor_along(self, axis: str) -> FloatArray:
        """The floor's band RMS velocity along ``axis`` (nan: no input there)."""
        return self.floor_rms.get(axis, np.full(self.bands_hz.size, np.nan))


def ground_response(
    result: ModalResult, check: GroundCheck, *, n_sub: int = GROUND_N_SUB
) -> GroundResponse:
    """RMS velocity of a point per one-third-octave band under ground input.

    Evaluates :func:`eli_vib.physics.ground.band_velocity_rms` on the bands
    of ``check`` whose nominal centre lies in the criterion's range
    (:func:`eli_vib.physics.criteria.curve_range_hz`), with the result's
    response model (support dampers plus the design's damping).

    Parameters
    ----------
    result : ModalResult
        Modal analysis of the platform.
    check : GroundCheck
        Point, ground levels and criterion.
    n_sub : int
        Trapezoid points per piece (band-integrated), >= 2.

    Returns
    -------
    GroundResponse
    """
    exact = np.empty(check.bands_hz.size)
    nominal = np.empty_like(exact)
    lower = np.empty_like(exact)
    upper = np.empty_like(exact)
    for i, f in enumerate(check.bands_hz):
        b = criteria.third_octave_bands(float(f), float(f))
        exact[i], nominal[i] = b.centres_hz[0], b.nominal_hz[0]
        lower[i], upper[i] = b.lower_hz[0], b.upper_hz[0]
    f_lo, f_hi = criteria.curve_range_hz(check.criterion)
    rel = 1e-9  # nominal labels are exact decimals; guard the comparison only
    inside = (nominal >= f_lo * (1 - rel)) & (nominal <= f_hi * (1 + rel))
    exact, nominal = exact[inside], nominal[inside]
    lower, upper = lower[inside], upper[inside]
    n_axes = len(check.point_axes)
    limit = criteria.criterion_velocity_rms(check.criterion, nominal)
    if nominal.size == 0:
        empty = np.zeros((n_axes, 0))
        return GroundResponse(
            nominal, empty, limit, np.zeros((n_axes, 0), np.intp), empty
        )
    bands = band_velocity_rms(
        result.response_model,
        result.stiffness_matrix,
        check.r,
        {AXES.index(g): check.ground_rms[g][inside] for g in check.ground_axes},
        exact,
        lower,
        upper,
        [AXES.index(a) for a in check.point_axes],
        check.method,
        n_sub,
        result.ground_cache,
    )
    floor = {g: check.ground_rms[g][inside] for g in check.ground_axes}
    return GroundResponse(
        nominal,
        bands.velocity_rms,
        limit,
        bands.undamped_mode,
        bands.undamped_hz,
        floor,
    )


def human_response(result: ModalResult, check: HumanCheck) -> tuple[float, FloatArray]:
    """Weighted RMS acceleration of a check's point on the shared response model.

    See :func:`eli_vib.physics.comfort.weighted_acceleration`.
    """
    return weighted_acceleration(
        result.response_model,
        check.r,
        check.frequency_hz,
        check.load,
        check.ground,
        check.weighting,
        check.factors,
    )


def um_s(value: float) -> str:
    """A velocity in µm/s, the unit VC curves are read in (as in the table)."""
    return f"{1e6 * value:.4g} µm/s"


def ground_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """Each point axis below its criterion curve in every band it defines."""
    out = []
    for group, check in enumerate(limits.ground):
        resp = ground_response(result, check)
        crit = check.criterion
        for ia, a in enumerate(check.point_axes):
            name = f"ground: {check.point} {a} ({crit})"
            if resp.bands_hz.size == 0:
                lo, hi = criteria.curve_range_hz(crit)
                out.append(
                    CheckResult(
                        name,
                        False,
                        None,
                        None,
                        None,
                        f"no ground band lies inside the {crit} range "
                        f"{num(lo)}-{num(hi)} Hz",
                        "ground",
                    )
                )
                continue
            v = resp.velocity_rms[ia]
            per_band = BandResult(
                resp.bands_hz, resp.floor_along(a), v, resp.limit_rms, a, crit, group
            )
            b = per_band.governing
            value, limit = float(v[b]), float(resp.limit_rms[b])
            band = f"{num(float(resp.bands_hz[b]))} Hz band"
            if resp.undamped_mode[ia, b] >= 0:
                j = int(resp.undamped_mode[ia, b])
                detail = (
                    f"undamped resonance at {num(float(resp.undamped_hz[ia, b]))} Hz "
                    f"(mode {j + 1}) inside the {band}: response unbounded"
                )
                out.append(
                    CheckResult(
                        name,
                        False,
                        math.inf,
                        limit,
                        None,
                        detail,
                        "ground",
                        bands=per_band,
                    )
                )
                continue
            passed = bool(np.all(v <= resp.limit_rms))
            word = "within" if passed else "above"
            outside = check.bands_hz.size - v.size
            lo_hz, hi_hz = criteria.curve_range_hz(check.criterion)
            skipped = (
                f"; {outside} band{'s' if outside > 1 else ''} outside {crit}'s "
                f"{num(lo_hz)}-{num(hi_hz)} Hz range not compared"
                if outside
                else ""
            )
            detail = (
                f"{um_s(value)} RMS {a} velocity in the {band} is {word} "
                f"the {um_s(limit)} {crit} limit (worst of {v.size} bands, "
                f"{check.method}{skipped})"
            )
            out.append(
                CheckResult(
                    name,
                    passed,
                    value,
                    limit,
                    upper_margin(value, limit),
                    detail,
                    "ground",
                    bands=per_band,
                )
            )
    return out


_HUMAN_WHAT = {
    "Wk": "a_w (Wk, z)",
    "Wd": "a_w (Wd, worst of x, y)",
    "Wm": "a_w (Wm, worst of x, y, z)",
    "total": "a_v",
}


_HUMAN_AXES = {
    "Wk": (("z", "Wk"),),
    "Wd": (("x", "Wd"), ("y", "Wd")),
    "Wm": (("x", "Wm"), ("y", "Wm"), ("z", "Wm")),
    "total": (("x", "Wd"), ("y", "Wd"), ("z", "Wk")),
}
"""The axes each weighting looks at, and the weighting of each."""


def weighted_axes(check: HumanCheck, amplitude: FloatArray) -> WeightedAxes:
    """Each axis's weighted RMS acceleration from the point's amplitudes.

    ``amplitude`` is the acceleration amplitude along x, y, z [m/s^2] (the
    second return of :func:`human_response`).
    """
    pairs = _HUMAN_AXES[check.weighting]
    a_w = tuple(
        float(
            criteria.weighted_rms_harmonic(
                w, check.frequency_hz, amplitude[AXES.index(a)]
            )
        )
        for a, w in pairs
    )
    k = check.factors if check.weighting == "total" else None
    return WeightedAxes(tuple(a for a, _ in pairs), tuple(w for _, w in pairs), a_w, k)


def human_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """ISO 2631 weighted acceleration of each point below its limit."""
    out = []
    for check in limits.human:
        value, amplitude = human_response(result, check)
        per_axis = weighted_axes(check, amplitude)
        name = f"human: {check.point} ({check.weighting}, {num(check.frequency_hz)} Hz)"
        what = _HUMAN_WHAT[check.weighting]
        if check.weighting == "total":
            kx, ky, kz = check.factors
            what = f"a_v (Wd x, y, k = {num(kx)}, {num(ky)}; Wk z, k = {num(kz)})"
        limit = check.max_aw
        if not math.isfinite(value):
            detail = (
                f"{what} at {num(check.frequency_hz)} Hz is unbounded: the "
                "excitation is at an undamped resonance"
            )
            out.append(
                CheckResult(
                    name, False, value, limit, None, detail, "human", weighted=per_axis
                )
            )
            continue
        passed = value <= limit
        word = "within" if passed else "above"
        # Annex C of ISO 2631-1 is a comfort scale for Wk/Wd-weighted values;
        # a Wm (ISO 2631-2, buildings) value, or one judged for health, is not
        # read on it.
        if check.weighting == "Wm":
            scale = "ISO 2631-2 building vibration"
        elif check.purpose == "health":
            scale = "ISO 2631-1 clause 7, health"
        else:
            scale = f"ISO 2631-1 Annex C: {criteria.comfort_reaction(value)}"
        detail = (
            f"{what} = {num(value)} m/s² at {num(check.frequency_hz)} Hz is {word} "
            f"the {num(limit)} m/s² limit ({scale})"
        )
        names = ("Wd", "Wk") if check.weighting == "total" else (check.weighting,)
        lo = max(criteria.NOMINAL_RANGE_HZ[n][0] for n in names)
        hi = min(criteria.NOMINAL_RANGE_HZ[n][1] for n in names)
        if not lo <= check.frequency_hz <= hi:
            detail += (
                f"; {num(check.frequency_hz)} Hz is outside the weighting's nominal "
                f"{num(lo)}-{num(hi)} Hz range"
            )
        out.append(
            CheckResult(
                name,
                passed,
                value,
                limit,
                upper_margin(value, limit),
                detail,
                "human",
                weighted=per_axis,
            )
        )
    return out
