"""Vibration criteria: one-third-octave bands, VC/NIST curves, ISO 2631 weightings.

Pure, vectorised numpy functions. SI units throughout: frequencies ``*_hz``
in Hz, velocity in m/s, acceleration in m/s², displacement in m.

Every constant cites where it comes from; the facts were gathered in the
project reference ``reference/criteria.md``. Curves whose definition that
reference marks *confirm* (no primary source read) carry ``confirmed=False``.

References
----------
.. [1] IEC 61260-1:2014, "Electroacoustics - Octave-band and fractional-
   octave-band filters", base-10 band centres and edges.
.. [2] C. G. Gordon, "Generic vibration criteria for vibration-sensitive
   equipment", Proc. SPIE 3786 (1999), doi:10.1117/12.363802; IEST-RP-CC012.
.. [3] Colin Gordon Associates, "Addressing the environmental challenges of
   the NIST Advanced Measurement Laboratory" (NIST-A criterion).
.. [4] ISO 2631-1:1997, "Mechanical vibration and shock - Evaluation of
   human exposure to whole-body vibration - Part 1", weightings Wk, Wd
   (Annex A), axis factors, comfort reactions (Annex C); ISO 2631-2:2003
   (weighting Wm); ISO 8041-1 (check value |Wk(6.31 Hz)| = 1.054).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]

UM_S = 1e-6
"""One micrometre per second [m/s]."""

# --------------------------------------------------------------------------
# One-third-octave bands (base 10)
# --------------------------------------------------------------------------

_REFERENCE_HZ = 1000.0
# IEC 61260-1 [1]: base-10 reference frequency f_r = 1000 Hz.

_NOMINAL_MANTISSAS = (100, 125, 160, 200, 250, 315, 400, 500, 630, 800)
# IEC 61260-1 [1] (and ISO 266): nominal mid-band labels of one decade,
# as integers x 10^-2 so that the decade shift is an exact power of ten.


class ThirdOctaveBands(NamedTuple):
    """One-third-octave bands, ascending; unpacks as a 4-tuple of arrays."""

    centres_hz: FloatArray
    """Exact mid-band frequencies ``1000 * 10**(n/10)`` [Hz]."""
    nominal_hz: FloatArray
    """Nominal labels (1, 1.25, 1.6, ..., 80, 100, ...) [Hz]."""
    lower_hz: FloatArray
    """Lower band edges ``centre * 10**(-1/20)`` [Hz]."""
    upper_hz: FloatArray
    """Upper band edges ``centre * 10**(+1/20)`` [Hz]."""


def _band_index(f_hz: float) -> int:
    """Index ``n`` of the base-10 third-octave band nearest to ``f_hz``."""
    return round(10.0 * math.log10(f_hz / _REFERENCE_HZ))


def _nominal_label(n: int) -> float:
    """Nominal label [Hz] of band ``n`` (IEC 61260-1 [1])."""
    decade, position = divmod(n, 10)
    mantissa = _NOMINAL_MANTISSAS[position]
    exponent = decade + 1  # n = 0 -> 1000 Hz = 100 * 10**1
    if exponent >= 0:
        return float(mantissa * 10**exponent)
    return float(mantissa / 10**-exponent)  # exact ints: one correctly rounded division


def third_octave_bands(f_min_hz: float, f_max_hz: float) -> ThirdOctaveBands:
    """Base-10 one-third-octave bands covering ``f_min_hz`` to ``f_max_hz``.

    The bands run from the one whose centre is nearest to ``f_min_hz`` (in
    log frequency) to the one whose centre is nearest to ``f_max_hz``, so
    nominal limits such as ``(1, 80)`` give the 1 Hz to 80 Hz bands
    inclusive. Centres ``f_m = 1000 * 10**(n/10)`` and edges
    ``f_m * 10**(+-1/20)`` follow IEC 61260-1 (module reference [1]).

    Parameters
    ----------
    f_min_hz : float
        Lowest frequency to cover [Hz], > 0.
    f_max_hz : float
        Highest frequency to cover [Hz], >= ``f_min_hz``.

    Returns
    -------
    ThirdOctaveBands
        Named tuple ``(centres_hz, nominal_hz, lower_hz, upper_hz)`` of equal
        length arrays [Hz].

    Raises
    ------
    ValueError
        If the limits are not finite, not positive or out of order.
    """
    if not (np.isfinite(f_min_hz) and np.isfinite(f_max_hz)):
        raise ValueError("band limits must be finite")
    if f_min_hz <= 0.0:
        raise ValueError(f"f_min_hz must be > 0 Hz, got {f_min_hz}")
    if f_max_hz < f_min_hz:
        raise ValueError(f"f_max_hz ({f_max_hz}) must be >= f_min_hz ({f_min_hz})")
    n = np.arange(_band_index(f_min_hz), _band_index(f_max_hz) + 1)
    centres = _REFERENCE_HZ * 10.0 ** (n / 10.0)  # f_m = f_r 10^(n/10) [1]
    half_band = 10.0 ** (1.0 / 20.0)  # edge ratio 10^(1/20) [1]
    nominal = np.array([_nominal_label(int(i)) for i in n], dtype=float)
    return ThirdOctaveBands(centres, nominal, centres / half_band, centres * half_band)


# --------------------------------------------------------------------------
# Vibration criteria curves
# --------------------------------------------------------------------------

CurveShape = Literal["flat", "vc-relaxed", "nist-a"]


@dataclass(frozen=True)
class Curve:
    """A vibration criterion: RMS velocity limit per one-third-octave band."""

    name: str
    """Registry name, e.g. ``"VC-E"``."""
    velocity_rms: float
    """Plateau limit [m/s], RMS velocity in each one-third-octave band."""
    f_min_hz: float
    """Lowest band centre the curve applies to [Hz]."""
    f_max_hz: float
    """Highest band centre the curve applies to [Hz]."""
    shape: CurveShape
    """``"flat"``; ``"vc-relaxed"`` (``v*8/f`` for 4-8 Hz, held below 4 Hz);
    ``"nist-a"`` (constant displacement below 20 Hz)."""
    confirmed: bool
    """False where the reference marks the curve's levels or shape *confirm*."""
    range_confirmed: bool
    """False where the band range (``f_min_hz``-``f_max_hz``) is not confirmed."""
    source: str
    """Where the numbers come from."""
    displacement_rms: float | None = None
    """Constant RMS displacement limit [m] of the ``"nist-a"`` low-frequency part."""


_GORDON = "Gordon, Proc. SPIE 3786 (1999); IEST-RP-CC012"
_ISO_QUOTED = "ISO-derived human-occupancy curves as quoted with the VC curves"


def _vc(name: str, um_s: float, shape: CurveShape, confirmed: bool) -> Curve:
    # Levels: Gordon (1999) / IEST-RP-CC012 [2]; flat 1-80 Hz, the upper end
    # (80 vs 100 Hz between editions) is marked *confirm* in the reference.
    return Curve(
        name, um_s * UM_S, 1.0, 80.0, shape,
        confirmed=confirmed, range_confirmed=False, source=_GORDON,
    )  # fmt: skip


def _iso(name: str, um_s: float) -> Curve:
    # Human-occupancy levels quoted with the VC curves [2]; *confirm*.
    return Curve(
        name, um_s * UM_S, 1.0, 80.0, "flat",
        confirmed=False, range_confirmed=False, source=_ISO_QUOTED,
    )  # fmt: skip


CURVES: dict[str, Curve] = {
    c.name: c
    for c in (
        # Gordon (1999) / IEST-RP-CC012 [2], µm/s RMS per band. The VC-A and
        # VC-B relaxation below 8 Hz (IEST edition) is marked *confirm*.
        _vc("VC-A", 50.0, "vc-relaxed", confirmed=False),
        _vc("VC-B", 25.0, "vc-relaxed", confirmed=False),
        _vc("VC-C", 12.5, "flat", confirmed=True),
        _vc("VC-D", 6.25, "flat", confirmed=True),
        _vc("VC-E", 3.12, "flat", confirmed=True),
        _vc("VC-F", 1.56, "flat", confirmed=True),
        _vc("VC-G", 0.78, "flat", confirmed=True),
        # NIST-A [3]: 25 nm RMS displacement below 20 Hz, 3.1 µm/s RMS from
        # 20 to 100 Hz. The 1 Hz lower end is this module's assumption.
        Curve(
            "NIST-A",
            3.1 * UM_S,
            1.0,
            100.0,
            "nist-a",
            confirmed=True,
            range_confirmed=False,
            source="Colin Gordon Associates, NIST Advanced Measurement Laboratory",
            displacement_rms=25e-9,
        ),
        # Human-occupancy curves, ISO-derived, all marked *confirm* in the
        # reference; quoted as single flat levels, range 1-80 Hz as for VC.
        _iso("workshop", 800.0),
        _iso("office", 400.0),
        _iso("residential-day", 200.0),
        _iso("operating-theatre", 100.0),
    )
}
"""Registry of criterion curves by name."""

_VC_CORNER_HZ = 8.0
# IEST-RP-CC012 [2]: VC-A/VC-B constant velocity above 8 Hz ...
_VC_HOLD_HZ = 4.0
# ... constant acceleration from 4 to 8 Hz; below 4 Hz this module holds the
# 4 Hz value (a choice: the reference gives no shape below 4 Hz).
_NIST_CORNER_HZ = 20.0
# NIST-A [3]: displacement criterion below 20 Hz, velocity from 20 Hz.


def curve_names() -> tuple[str, ...]:
    """Names of the registered criterion curves, in registry order.

    Returns
    -------
    tuple of str
        ``("VC-A", ..., "VC-G", "NIST-A", "workshop", "office",
        "residential-day", "operating-theatre")``.
    """
    return tuple(CURVES)


def get_curve(name: str) -> Curve:
    """Look up a criterion curve by its exact name.

    Parameters
    ----------
    name : str
        Curve name, one of :func:`curve_names`.

    Returns
    -------
    Curve
        The registered curve.

    Raises
    ------
    ValueError
        ``unknown curve 'X' (valid: VC-A, ...)`` for an unknown name.
    """
    try:
        return CURVES[name]
    except KeyError:
        valid = ", ".join(CURVES)
        raise ValueError(f"unknown curve {name!r} (valid: {valid})") from None


def curve_range_hz(name: str) -> tuple[float, float]:
    """Band-centre range a curve applies to.

    Parameters
    ----------
    name : str
        Curve name, one of :func:`curve_names`.

    Returns
    -------
    tuple of float
        ``(f_min_hz, f_max_hz)`` [Hz]; callers restrict the checked bands to
        it (:func:`criterion_velocity_rms` itself evaluates any frequency).

    Raises
    ------
    ValueError
        For an unknown name.
    """
    curve = get_curve(name)
    return curve.f_min_hz, curve.f_max_hz


def criterion_velocity_rms(name: str, f_hz: npt.ArrayLike) -> FloatArray:
    """RMS velocity limit per one-third-octave band [m/s].

    Evaluates the curve's shape at the band-centre frequency ``f_hz`` for any
    positive frequency, without restricting to :func:`curve_range_hz`:

    - ``"flat"`` (VC-C to VC-G, human-occupancy curves): the plateau level.
    - ``"vc-relaxed"`` (VC-A, VC-B): plateau ``v8`` from 8 Hz up,
      ``v8 * 8 / f`` (constant acceleration) for 4 <= f < 8 Hz, and the 4 Hz
      value ``2 * v8`` below 4 Hz (a choice; see module constants).
    - ``"nist-a"``: ``2 pi f d`` with ``d = 25 nm`` below 20 Hz, 3.1 µm/s from
      20 Hz up. The two meet only approximately (3.14 vs 3.1 µm/s at 20 Hz).

    The corner frequencies are the curves' nominal ones (4, 8, 20 Hz); pass
    nominal band centres to reproduce the tabulated values at the corner
    bands exactly (exact centres differ from nominal by under 1 %).

    Parameters
    ----------
    name : str
        Curve name, one of :func:`curve_names`.
    f_hz : array_like
        Band-centre frequencies [Hz], > 0.

    Returns
    -------
    ndarray
        Limit RMS velocity [m/s], same shape as ``f_hz``.

    Raises
    ------
    ValueError
        For an unknown name or non-positive / non-finite frequencies.
    """
    curve = get_curve(name)
    f = np.asarray(f_hz, dtype=float)
    if not np.all(np.isfinite(f)) or np.any(f <= 0.0):
        raise ValueError("f_hz must be finite and > 0")
    v = np.full(f.shape, curve.velocity_rms)
    if curve.shape == "vc-relaxed":
        # v(f) = v_8Hz * 8 / f between 4 and 8 Hz [2], held at its 4 Hz value below.
        relaxed = curve.velocity_rms * _VC_CORNER_HZ / np.maximum(f, _VC_HOLD_HZ)
        v = np.where(f < _VC_CORNER_HZ, relaxed, v)
    elif curve.shape == "nist-a":
        assert curve.displacement_rms is not None
        # v = 2 pi f d below 20 Hz [3].
        v = np.where(f < _NIST_CORNER_HZ, 2.0 * np.pi * f * curve.displacement_rms, v)
    return v


# --------------------------------------------------------------------------
# Ground-to-point response per band
# --------------------------------------------------------------------------

BAND_METHODS = ("band-centre", "band-integrated")
"""Valid ``method`` values of :func:`band_response_rms`."""


def band_response_rms(
    transmissibility_sq: Callable[[FloatArray], npt.ArrayLike],
    centres_hz: npt.ArrayLike,
    lower_hz: npt.ArrayLike,
    upper_hz: npt.ArrayLike,
    ground_rms: npt.ArrayLike,
    method: str = "band-integrated",
    n_sub: int = 64,
) -> FloatArray:
    """Response RMS velocity per band from ground RMS velocity per band.

    With ground RMS velocity ``v_g`` in a band and squared transmissibility
    ``|T(f)|²`` from ground velocity to point velocity:

    - ``"band-centre"``: ``v = v_g * |T(f_c)|``.
    - ``"band-integrated"`` (default): the ground velocity spectral density is
      taken flat within the band, ``G = v_g² / (f_u - f_l)``, so
      ``v² = v_g² / (f_u - f_l) * integral(|T|², f_l, f_u)``, i.e.
      ``v = v_g * sqrt(mean of |T|² over the band)``. The integral is the
      trapezoid rule in ``f`` on ``n_sub`` log-spaced points from ``f_l`` to
      ``f_u`` inclusive. Exact for constant ``T``; captures a resonance
      inside a band that the band-centre value misses.

    Parameters
    ----------
    transmissibility_sq : callable
        Maps an ndarray of frequencies [Hz] to ``|T(f)|²`` [-] (same shape, or
        broadcastable to it). Called once with a 1-D array.
    centres_hz : array_like
        Band centres [Hz] (used by ``"band-centre"``).
    lower_hz, upper_hz : array_like
        Band edges [Hz], ``0 < lower < upper`` (used by ``"band-integrated"``).
    ground_rms : array_like
        Ground RMS velocity per band [m/s], >= 0.
    method : {"band-integrated", "band-centre"}
        How ``|T|²`` is sampled in each band.
    n_sub : int
        Sub-grid points per band for ``"band-integrated"``, >= 2.

    Returns
    -------
    ndarray
        Response RMS velocity per band [m/s], the broadcast shape of the
        band arrays and ``ground_rms``.

    Raises
    ------
    ValueError
        For an unknown method, bad band edges, negative ground RMS, ``n_sub``
        below 2, or a ``transmissibility_sq`` that returns negative or NaN
        values.
    """
    if method not in BAND_METHODS:
        valid = ", ".join(BAND_METHODS)
        raise ValueError(f"unknown method {method!r} (valid: {valid})")
    fc, fl, fu, vg = np.broadcast_arrays(
        np.asarray(centres_hz, dtype=float),
        np.asarray(lower_hz, dtype=float),
        np.asarray(upper_hz, dtype=float),
        np.asarray(ground_rms, dtype=float),
    )
    if np.any(vg < 0.0) or not np.all(np.isfinite(vg)):
        raise ValueError("ground_rms must be finite and >= 0")
    if method == "band-centre":
        if not np.all(np.isfinite(fc)) or np.any(fc <= 0.0):
            raise ValueError("centres_hz must be finite and > 0")
        t2 = _evaluate_t2(transmissibility_sq, fc.ravel()).reshape(fc.shape)
        return np.asarray(vg * np.sqrt(t2), dtype=float)

    if n_sub < 2:
        raise ValueError(f"n_sub must be >= 2, got {n_sub}")
    if not (np.all(np.isfinite(fl)) and np.all(np.isfinite(fu))):
        raise ValueError("band edges must be finite")
    if np.any(fl <= 0.0) or np.any(fu <= fl):
        raise ValueError("band edges must satisfy 0 < lower_hz < upper_hz")
    # Log-spaced sub-grid, one row per band, endpoints exactly the band edges.
    t = np.linspace(0.0, 1.0, n_sub)
    lo = fl.ravel()[:, None]
    hi = fu.ravel()[:, None]
    grid = lo * (hi / lo) ** t[None, :]
    grid[:, 0] = lo[:, 0]
    grid[:, -1] = hi[:, 0]
    t2 = _evaluate_t2(transmissibility_sq, grid.ravel()).reshape(grid.shape)
    # Trapezoid rule in f, then divide by the band width (mean of |T|^2).
    integral = np.sum(0.5 * (t2[:, 1:] + t2[:, :-1]) * np.diff(grid, axis=1), axis=1)
    mean_t2 = integral / (grid[:, -1] - grid[:, 0])
    return np.asarray(vg * np.sqrt(mean_t2.reshape(fl.shape)), dtype=float)


def _evaluate_t2(
    transmissibility_sq: Callable[[FloatArray], npt.ArrayLike], f: FloatArray
) -> FloatArray:
    """Call the user's ``|T|²`` on a 1-D array and check the result."""
    t2 = np.broadcast_to(np.asarray(transmissibility_sq(f), dtype=float), f.shape)
    if np.any(np.isnan(t2)) or np.any(t2 < 0.0):
        raise ValueError("transmissibility_sq returned negative or NaN values")
    return t2


# --------------------------------------------------------------------------
# ISO 2631 frequency weightings
# --------------------------------------------------------------------------

_Q_BAND = 1.0 / np.sqrt(2.0)
# ISO 2631-1 Annex A [4]: Q1 = Q2 = 1/sqrt(2) for the band-limiting filters.


@dataclass(frozen=True)
class WeightingParameters:
    """Corner frequencies [Hz] and quality factors [-] of an ISO weighting."""

    f1_hz: float
    """High-pass corner (band limiting)."""
    f2_hz: float
    """Low-pass corner (band limiting)."""
    f3_hz: float
    """Acceleration-velocity transition, numerator corner."""
    f4_hz: float
    """Acceleration-velocity transition, denominator corner."""
    q4: float
    """Quality factor of the transition denominator."""
    f5_hz: float | None = None
    """Upward step, numerator corner (None: no step)."""
    q5: float | None = None
    """Upward step, numerator quality factor."""
    f6_hz: float | None = None
    """Upward step, denominator corner."""
    q6: float | None = None
    """Upward step, denominator quality factor."""


WEIGHTINGS: dict[str, WeightingParameters] = {
    # ISO 2631-1:1997 Annex A [4] (via reference/criteria.md): Wk, vertical z.
    "Wk": WeightingParameters(0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    # ISO 2631-1:1997 [4]: Wd, horizontal x, y.
    "Wd": WeightingParameters(0.4, 100.0, 2.0, 2.0, 0.63),
    # ISO 2631-2:2003 [4]: Wm, buildings, any posture.
    "Wm": WeightingParameters(0.7943, 100.0, 5.684, 5.684, 0.5),
}
"""ISO 2631 weighting parameters by name."""

NOMINAL_RANGE_HZ: dict[str, tuple[float, float]] = {
    "Wk": (0.5, 80.0),
    "Wd": (0.5, 80.0),
    "Wm": (1.0, 80.0),
}
"""Nominal frequency range of each weighting [Hz] (ISO 2631-1, ISO 2631-2)."""


def _get_weighting(name: str) -> WeightingParameters:
    try:
        return WEIGHTINGS[name]
    except KeyError:
        valid = ", ".join(WEIGHTINGS)
        raise ValueError(f"unknown weighting {name!r} (valid: {valid})") from None


def weighting(name: str, f_hz: npt.ArrayLike) -> ComplexArray:
    """Complex frequency weighting ``H(j 2 pi f)`` of ISO 2631 [-].

    ``H = Hh * Hl * Ht * Hs`` with ``s = j 2 pi f``, ``w_i = 2 pi f_i`` and
    ``Q1 = Q2 = 1/sqrt(2)`` (ISO 2631-1 Annex A, module reference [4]):

    - high pass ``Hh = 1 / (1 + w1/(Q1 s) + (w1/s)²)``
    - low pass ``Hl = 1 / (1 + s/(Q2 w2) + (s/w2)²)``
    - transition ``Ht = (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)²)``
    - upward step ``Hs = (1 + s/(Q5 w5) + (s/w5)²) / (1 + s/(Q6 w6) +
      (s/w6)²) * (w5/w6)²``, and ``Hs = 1`` where no step is defined.

    Each factor is evaluated in the equivalent polynomial form (multiplied
    through by powers of ``s``), so ``f = 0`` gives ``H = 0`` without a
    division by zero. Valid for any real ``f``; ``H(-f) = conj(H(f))``.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wm"}
        Weighting name.
    f_hz : array_like
        Frequencies [Hz].

    Returns
    -------
    ndarray of complex
        Weighting [-], same shape as ``f_hz``.

    Raises
    ------
    ValueError
        ``unknown weighting 'X' (valid: Wk, Wd, Wm)`` for an unknown name.
    """
    p = _get_weighting(name)
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    w1, w2, w3, w4 = (2.0 * np.pi * x for x in (p.f1_hz, p.f2_hz, p.f3_hz, p.f4_hz))
    # Hh * s^2/s^2: s^2 / (s^2 + w1 s/Q1 + w1^2)
    h = s**2 / (s**2 + w1 * s / _Q_BAND + w1**2)
    # Hl * w2^2/w2^2: w2^2 / (s^2 + w2 s/Q2 + w2^2)
    h = h * w2**2 / (s**2 + w2 * s / _Q_BAND + w2**2)
    # Ht * w4^2/w4^2: (1 + s/w3) w4^2 / (s^2 + w4 s/Q4 + w4^2)
    h = h * (1.0 + s / w3) * w4**2 / (s**2 + w4 * s / p.q4 + w4**2)
    if p.f5_hz is not None:
        assert p.q5 is not None and p.f6_hz is not None and p.q6 is not None
        w5, w6 = 2.0 * np.pi * p.f5_hz, 2.0 * np.pi * p.f6_hz
        # Hs: the (w5/w6)^2 factor cancels the w6^2/w5^2 from clearing the
        # denominators: (s^2 + w5 s/Q5 + w5^2) / (s^2 + w6 s/Q6 + w6^2).
        h = h * (s**2 + w5 * s / p.q5 + w5**2) / (s**2 + w6 * s / p.q6 + w6**2)
    return np.asarray(h, dtype=complex)


def weighting_magnitude(name: str, f_hz: npt.ArrayLike) -> FloatArray:
    """Magnitude ``|H(j 2 pi f)|`` of an ISO 2631 weighting [-].

    Parameters
    ----------
    name : {"Wk", "Wd", "Wm"}
        Weighting name.
    f_hz : array_like
        Frequencies [Hz].

    Returns
    -------
    ndarray
        ``|W(f)|`` [-], same shape as ``f_hz``.

    Raises
    ------
    ValueError
        For an unknown name.
    """
    return np.abs(weighting(name, f_hz))


def weighted_rms_harmonic(
    name: str, f_hz: npt.ArrayLike, accel_amplitude: npt.ArrayLike
) -> FloatArray:
    """Weighted RMS acceleration of a harmonic acceleration [m/s²].

    ``a_w = |W(f)| * A / sqrt(2)`` (ISO 2631-1, module reference [4]), broadcast over
    ``f_hz`` and ``accel_amplitude``.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wm"}
        Weighting name.
    f_hz : array_like
        Frequency of the harmonic [Hz].
    accel_amplitude : array_like
        Acceleration amplitude (peak) ``A`` [m/s²], >= 0.

    Returns
    -------
    ndarray
        Frequency-weighted RMS acceleration [m/s²].

    Raises
    ------
    ValueError
        For an unknown name or a negative amplitude.
    """
    a = np.asarray(accel_amplitude, dtype=float)
    if np.any(a < 0.0):
        raise ValueError("accel_amplitude must be >= 0")
    return np.asarray(weighting_magnitude(name, f_hz) * a / np.sqrt(2.0), dtype=float)


def weighted_rms_multi(
    name: str, f_hz_array: npt.ArrayLike, amplitude_array: npt.ArrayLike
) -> float:
    """Weighted RMS acceleration of several harmonics [m/s²].

    Root-sum-square of the components' weighted RMS values, which holds for
    harmonics at distinct frequencies over an averaging time long compared
    with ``1 / (smallest frequency spacing)``.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wm"}
        Weighting name.
    f_hz_array : array_like
        Component frequencies [Hz], 1-D, all distinct.
    amplitude_array : array_like
        Component acceleration amplitudes (peak) [m/s²], >= 0, same length.

    Returns
    -------
    float
        ``sqrt(sum(a_w,i²))`` [m/s²].

    Raises
    ------
    ValueError
        For an unknown name, mismatched lengths, repeated frequencies (their
        sum depends on phase) or negative amplitudes.
    """
    f = np.atleast_1d(np.asarray(f_hz_array, dtype=float))
    a = np.atleast_1d(np.asarray(amplitude_array, dtype=float))
    if f.ndim != 1 or f.shape != a.shape:
        raise ValueError("f_hz_array and amplitude_array must be 1-D of equal length")
    if np.unique(np.abs(f)).size != f.size:
        raise ValueError("component frequencies must be distinct")
    a_w = weighted_rms_harmonic(name, f, a)
    return float(np.sqrt(np.sum(a_w**2)))


def vibration_total_value(
    awx: npt.ArrayLike,
    awy: npt.ArrayLike,
    awz: npt.ArrayLike,
    kx: float = 1.0,
    ky: float = 1.0,
    kz: float = 1.0,
) -> FloatArray:
    """Vibration total value of weighted RMS accelerations [m/s²].

    ``a_v = sqrt((kx awx)² + (ky awy)² + (kz awz)²)``; the defaults
    ``k = 1, 1, 1`` are those for the comfort of a seated person (ISO 2631-1
    clause 8.2.3, module reference [4]); for health (clause 7.2.3) use
    ``kx = ky = 1.4``.

    Parameters
    ----------
    awx, awy, awz : array_like
        Weighted RMS acceleration along x, y, z [m/s²].
    kx, ky, kz : float
        Multiplying factors [-].

    Returns
    -------
    ndarray
        Vibration total value [m/s²], broadcast shape of the inputs.
    """
    x, y, z = (np.asarray(v, dtype=float) for v in (awx, awy, awz))
    return np.asarray(np.sqrt((kx * x) ** 2 + (ky * y) ** 2 + (kz * z) ** 2))


COMFORT_REACTIONS: tuple[tuple[float, str], ...] = (
    # ISO 2631-1:1997 Annex C [4]: lower bound of each band [m/s²], as printed.
    (0.0, "not uncomfortable"),
    (0.315, "a little uncomfortable"),
    (0.5, "fairly uncomfortable"),
    (0.8, "uncomfortable"),
    (1.25, "very uncomfortable"),
    (2.0, "extremely uncomfortable"),
)
"""Comfort reactions by the lower bound of their band [m/s²]."""


def comfort_reaction(a_w: float) -> str:
    """Likely comfort reaction to a weighted RMS acceleration.

    ISO 2631-1 Annex C (module reference [4]) prints overlapping bands (0.315-0.63,
    0.5-1, 0.8-1.6, 1.25-2.5, > 2 m/s²). Rule used here: the reaction whose
    band's lower bound is the largest one not above ``a_w``; so in an
    overlap the more severe reaction is chosen, and a value exactly on a
    lower bound belongs to that band. Below 0.315 m/s² the reaction is
    ``"not uncomfortable"``.

    Parameters
    ----------
    a_w : float
        Weighted RMS acceleration or vibration total value [m/s²], >= 0.

    Returns
    -------
    str
        One of the reactions in :data:`COMFORT_REACTIONS`.

    Raises
    ------
    ValueError
        For a negative or non-finite value.
    """
    value = float(a_w)
    if not np.isfinite(value) or value < 0.0:
        raise ValueError(f"a_w must be finite and >= 0, got {a_w}")
    reaction = COMFORT_REACTIONS[0][1]
    for lower, label in COMFORT_REACTIONS:
        if value >= lower:
            reaction = label
    return reaction


BAND_MATCH_RTOL = 0.02
"""A given band frequency is accepted as a nominal third-octave centre when it
lies within this relative distance of the band's exact centre (adjacent
centres are 26 % apart; nominal labels differ from exact ones by < 1 %)."""


def is_band_centre(f_hz: float) -> bool:
    """Whether ``f_hz`` is (within 2 %) a one-third-octave band centre."""
    if not (math.isfinite(f_hz) and f_hz > 0):
        return False
    b = third_octave_bands(f_hz, f_hz)
    return abs(f_hz - b.centres_hz[0]) <= BAND_MATCH_RTOL * b.centres_hz[0]


BAND_CENTRES_HINT = "(1, 1.25, 1.6, 2, 2.5, 3.15, 4 ... Hz)"
"""How the one-third-octave band centres are shown in messages."""


def not_band_centre(value: str) -> str:
    """The one message for a frequency that is not a band centre [Hz]."""
    return f"{value} Hz is not a one-third-octave band centre {BAND_CENTRES_HINT}"
