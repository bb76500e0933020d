"""Stationary random vibration: PSD interpolation, resonance-resolving integration.

Conventions (docs/random.md):

* every PSD is one-sided, per hertz: ``S(f)`` with ``f >= 0`` and
  ``variance = integral_0^inf S(f) df`` (a base acceleration in
  ``(m/s^2)^2/Hz``, a force in ``N^2/Hz``);
* a PSD given at frequencies (breakpoints of a specification, or the rows
  of a measured spectrum) is interpolated linearly in log-log between them
  (a straight line in dB per octave) and is zero outside them;
* inputs are uncorrelated: the response PSD is ``sum_i |H_i(f)|^2 S_i(f)``;
* RMS ``sigma = sqrt(m0)``, zero up-crossing rate ``nu0 = sqrt(m2 / m0)``
  [Hz] with ``m_k = integral f^k S(f) df``; the expected largest peak in a
  duration ``T`` is Davenport's ``(sqrt(2 ln(nu0 T)) + 0.5772 /
  sqrt(2 ln(nu0 T))) sigma`` [1].

The integrals are trapezoid sums over a grid that resolves every resonance:
a logarithmic grid, the PSD's own frequencies, and around each mode nodes
``f_n + gamma sinh(u)`` with ``u`` uniform (step ``du``), ``gamma = zeta
f_n`` its half-power half-width (nodes equidistributing the finest density
any mode or the log grid asks for): steps of ``gamma du`` across the peak and
of ``du`` times the distance from it further out. On a one-DOF peak ``1 /
((f - f_n)^2 + gamma^2)`` the trapezoid's relative error is then about
``du^2 / (2 pi)`` whatever the damping (``du = 0.02``: 6e-5;
``tests/test_random_vibration.py``: 1e-4 against the closed forms).

References
----------
.. [1] A. G. Davenport, "Note on the distribution of the largest value of a
   random function with application to gust loading", Proc. ICE 28 (1964).
.. [2] J. W. Miles, "On structural fatigue under random loading", J. Aeron.
   Sci. 21 (1954): ``a_rms = sqrt(pi / 2 f_n Q S0)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

EULER_GAMMA = 0.5772156649015329
"""Euler-Mascheroni constant of Davenport's peak factor."""

POINTS_PER_DECADE = 400
"""Logarithmic background grid of the integration [points per decade]."""

RESONANCE_STEP = 0.02
"""Step ``du`` of the nodes ``f_n + gamma sinh(u)`` around each mode; they
reach ``f_n +- f_n`` (``u`` up to ``asinh(f_n / gamma)``)."""

MIN_FACTOR_ARG = math.exp(EULER_GAMMA / 2.0)
"""``nu0 T`` below which Davenport's factor would rise again (its minimum,
at ``sqrt(2 ln(nu0 T)) = sqrt(0.5772)``); shorter runs get that minimum."""


@dataclass(frozen=True)
class PsdInput:
    """One solver-ready PSD input (SI, one-sided per Hz).

    Attributes
    ----------
    kind : {"base", "force"}
        Floor acceleration [(m/s^2)^2/Hz] or force [N^2/Hz].
    index : int
        Axis 0-2 (X, Y, Z of the floor, or x, y, z of the force).
    frequency_hz, psd : ndarray, shape (n,)
        The PSD at increasing frequencies [Hz], log-log between them, zero
        outside.
    r : ndarray or None
        Point of a force from the CM [m] (None: the CM).
    label : str
        ``floor Z``, ``Fz at pump``.
    """

    kind: str
    index: int
    frequency_hz: np.ndarray
    psd: np.ndarray
    r: np.ndarray | None = None
    label: str = ""

    def at(self, f_hz: np.ndarray) -> np.ndarray:
        """The PSD on ``f_hz`` (log-log interpolation, zero outside)."""
        return loglog_psd(self.frequency_hz, self.psd, f_hz)

    @property
    def unit(self) -> str:
        """SI unit of the PSD."""
        return "(m/s²)²/Hz" if self.kind == "base" else "N²/Hz"


def loglog_psd(
    f_hz: npt.ArrayLike, psd: npt.ArrayLike, at_hz: npt.ArrayLike
) -> FloatArray:
    """A PSD given at frequencies, interpolated in log-log, zero outside them.

    Parameters
    ----------
    f_hz : array_like, shape (n,)
        Strictly increasing frequencies, > 0 [Hz].
    psd : array_like, shape (n,)
        The PSD there, >= 0 (any unit per Hz). A segment with a zero end
        is interpolated linearly.
    at_hz : array_like, shape (m,)
        Where to evaluate [Hz].

    Returns
    -------
    ndarray, shape (m,)
    """
    f = np.asarray(f_hz, dtype=float)
    s = np.asarray(psd, dtype=float)
    x = np.asarray(at_hz, dtype=float)
    out = np.zeros(x.shape)
    inside = (x >= f[0]) & (x <= f[-1])
    xi = x[inside]
    k = np.clip(np.searchsorted(f, xi, side="right") - 1, 0, f.size - 2)
    f0, f1, s0, s1 = f[k], f[k + 1], s[k], s[k + 1]
    t = (xi - f0) / (f1 - f0)
    positive = (s0 > 0) & (s1 > 0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # in logarithms, so that the value stays between s0 and s1 (also
        # for values far apart, denormal ones included)
        ls0 = np.log(s0)
        slope = (np.log(s1) - ls0) / np.log(f1 / f0)
        log_value = np.exp(ls0 + slope * np.log(xi / f0))
    out[inside] = np.where(positive, log_value, s0 + t * (s1 - s0))
    return out


def _density(
    f: FloatArray, natural_hz: FloatArray, half_width_hz: FloatArray
) -> FloatArray:
    """Nodes per hertz the rule needs at ``f``.

    The largest of the log grid's and each mode's ``1 / (du sqrt(gamma^2 +
    (f - f_n)^2))``.
    """
    rho = POINTS_PER_DECADE / (math.log(10.0) * f)
    for fn, gamma in zip(natural_hz, half_width_hz, strict=True):
        if fn > 0 and gamma > 0:
            mode = 1.0 / (RESONANCE_STEP * np.hypot(gamma, f - fn))
            np.maximum(rho, mode, out=rho)
    return rho


def integration_grid(
    f_lo_hz: float,
    f_hi_hz: float,
    natural_hz: npt.ArrayLike,
    half_width_hz: npt.ArrayLike,
    extra_hz: npt.ArrayLike = (),
) -> FloatArray:
    """Frequencies [Hz] that resolve every resonance between two limits.

    Steps of ``f ln(10) / POINTS_PER_DECADE`` (a logarithmic grid), and
    within reach of a mode with ``gamma > 0`` steps of ``du sqrt(gamma^2 +
    (f - f_n)^2)`` (:data:`RESONANCE_STEP`, the nodes ``f_n + gamma
    sinh(u)``), whichever is finer: the nodes equidistribute that density
    (modes near each other share theirs). ``extra_hz`` (the PSDs' own
    frequencies, band edges) and the limits are nodes too; sorted, unique.
    """
    fn_all = np.atleast_1d(np.asarray(natural_hz, dtype=float))
    gamma_all = np.atleast_1d(np.asarray(half_width_hz, dtype=float))
    n_log = max(2, math.ceil(POINTS_PER_DECADE * math.log10(f_hi_hz / f_lo_hz)))
    parts = [np.geomspace(f_lo_hz, f_hi_hz, n_log)]
    for fn, gamma in zip(fn_all, gamma_all, strict=True):
        if fn > 0 and gamma > 0:
            # the density changes by a factor 1 + du from node to node: its
            # integral on these nodes places the final ones well enough
            u = np.arange(0.0, math.asinh(fn / gamma), RESONANCE_STEP)
            d = gamma * np.sinh(u)
            parts += [fn + d, fn - d[1:]]
    fine = np.unique(np.concatenate(parts))
    fine = fine[(fine >= f_lo_hz) & (fine <= f_hi_hz)]
    rho = _density(fine, fn_all, gamma_all)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * np.diff(fine))])
    n = max(2, math.ceil(cum[-1]) + 1)
    f = np.interp(np.linspace(0.0, cum[-1], n), cum, fine)
    extra = np.asarray(extra_hz, dtype=float)
    f = np.unique(np.concatenate([f, extra, [f_lo_hz, f_hi_hz]]))
    return np.asarray(f[(f >= f_lo_hz) & (f <= f_hi_hz)], dtype=float)


def trapezoid(y: FloatArray, x: FloatArray) -> FloatArray:
    """Trapezoid sum of ``y`` (..., n) over ``x`` (n,), along the last axis."""
    dx = np.diff(x)
    return np.asarray(0.5 * ((y[..., 1:] + y[..., :-1]) @ dx), dtype=float)


def moments(f_hz: FloatArray, psd: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Spectral moments ``m0`` and ``m2`` (with ``f`` in Hz) along the last axis."""
    return trapezoid(psd, f_hz), trapezoid(psd * f_hz**2, f_hz)


def zero_crossing_hz(m0: FloatArray, m2: FloatArray) -> FloatArray:
    """Zero up-crossing rate ``sqrt(m2 / m0)`` [Hz]; 0 where ``m0`` is 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        nu = np.sqrt(np.where(m0 > 0, m2 / np.where(m0 > 0, m0, 1.0), 0.0))
    return np.asarray(nu, dtype=float)


def peak_factor(nu0_hz: npt.ArrayLike, duration_s: float) -> FloatArray:
    """Davenport's expected peak over RMS in ``duration_s`` (module docstring).

    ``nu0 T`` below :data:`MIN_FACTOR_ARG` (fewer than about 1.4 crossings)
    gives the formula's minimum, ``2 sqrt(0.5772)`` = 1.52; a series that
    never moves (``nu0 = 0``) gets the same.
    """
    n = np.maximum(np.asarray(nu0_hz, dtype=float) * duration_s, MIN_FACTOR_ARG)
    x = np.sqrt(2.0 * np.log(n))
    return np.asarray(x + EULER_GAMMA / x, dtype=float)


def band_rms(
    f_hz: FloatArray, psd: FloatArray, lower_hz: FloatArray, upper_hz: FloatArray
) -> FloatArray:
    """RMS in each band ``[lower, upper]``: ``sqrt(integral S df)`` there.

    The cumulative trapezoid sum is interpolated linearly at the band edges
    (exact when the edges are grid nodes, as :func:`integration_grid` makes
    them); ``psd`` is (..., n), the result (..., n_bands).
    """
    dx = np.diff(f_hz)
    cum = np.concatenate(
        [
            np.zeros((*psd.shape[:-1], 1)),
            np.cumsum(0.5 * (psd[..., 1:] + psd[..., :-1]) * dx, axis=-1),
        ],
        axis=-1,
    )
    flat = cum.reshape(-1, f_hz.size)
    lo = np.stack([np.interp(lower_hz, f_hz, row) for row in flat])
    hi = np.stack([np.interp(upper_hz, f_hz, row) for row in flat])
    out = np.sqrt(np.maximum(hi - lo, 0.0))
    return np.asarray(out.reshape((*psd.shape[:-1], np.size(lower_hz))), dtype=float)
