"""Damped single-DOF oscillators under ground acceleration, and response spectra.

An oscillator of natural period ``T`` [s] (``omega = 2 pi / T`` [rad/s]) and
damping ratio ``zeta`` [-] on moving ground obeys, for its displacement ``u``
relative to the ground,

    u'' + 2 zeta omega u' + omega^2 u = -a_g(t),                      (1)

and its absolute acceleration is ``u'' + a_g = -(2 zeta omega u' + omega^2 u)``.
A record gives ``a_g`` at the instants ``t_k = k dt``; between them it is taken
as linear (first-order hold). For that input, the response at ``t_{k+1}``
follows from the state at ``t_k`` and the two samples ``a_k, a_{k+1}`` exactly:
this is the recursion of Nigam and Jennings [1]_, in the form of Chopra [2]_
(Sec. 5.2, Table 5.2.1). Here it is written in the oscillator's complex modal
coordinate ``eta`` (a diagonalisation of the same two-state recursion, so it
is the same exact map with better-conditioned coefficients): with
``lambda = -zeta omega + i omega_d``, ``omega_d = omega sqrt(1 - zeta^2)``,

    eta' = lambda eta + beta a_g(t),   beta = i / (2 omega_d),        (2)
    u = 2 Re(eta),  u' = 2 Re(lambda eta),  u'' + a_g = 2 Re(lambda^2 eta),

and over a step ``h`` with ``z = lambda h`` the exact first-order-hold map is

    eta_{k+1} = e^z eta_k + beta h (psi_0(z) a_k + psi_1(z) a_{k+1}),  (3)
    psi_1(z) = (e^z - 1 - z) / z^2,   psi_0(z) = ((z - 1) e^z + 1) / z^2,

(``psi_1 = int_0^1 e^{z(1-s)} s ds``, ``psi_0 = int_0^1 e^{z(1-s)} (1-s) ds``).
Eq. (3) is a first-order linear recursion of the samples, run on blocks of
oscillators at once by :func:`eli_vib.physics.recursion.scan_rows` (numpy,
no Python loop over time steps, no scipy). For the peaks, the map over a
block of samples is applied to all blocks at once, and only the blocks whose
rigorous bound can reach a peak are stepped
(:mod:`eli_vib.physics.foh_blocks`). The oscillator starts at rest at
the first sample; after the last sample the ground acceleration returns to
zero over one more step and stays there (a record padded with zeros, as
``simulate`` treats a record shorter than its run).

Spectra (Chopra [2]_, Sec. 6.4-6.6): ``SD = max |u|`` [m], ``PSV = omega SD``
[m/s], ``PSA = omega^2 SD`` [m/s^2]; at ``T = 0`` the oscillator is rigid, so
``SD = 0`` and ``PSA = PGA``. Each peak is that of the continuous response,
read in three places:

* at the record's samples and, for periods shorter than
  :data:`STEPS_PER_PERIOD` record steps, at sub-steps of the same
  piecewise-linear input (exact too), down to
  ``T = STEPS_PER_PERIOD dt / MAX_SUBSTEPS`` (below, the oscillator follows
  the ground: PSA -> PGA);
* between them, where the derivative changes sign: the extremum's place by
  a secant and Newton steps, its value by the exact map over the part of
  the step (:func:`eli_vib.physics.foh.extrema_within`), so a peak between
  two samples is no longer up to ``1 - cos(pi / N)`` low at N steps per
  period (5 % at 10, and more at long periods, where the ground's own
  acceleration bends the response between samples), but within about 1e-5;
* after the record, in closed form: ``x = 2 Re(c eta_N e^{lambda t})``
  decays monotonically between extrema that shrink by
  ``e^{-zeta omega pi / omega_d}`` each, so its largest value is at the
  end or at the first extremum (:func:`eli_vib.physics.foh.after_record`):
  a soft oscillator whose peak comes after the record is not cut short.

References
----------
.. [1] N. C. Nigam and P. C. Jennings, "Calculation of response spectra from
   strong-motion earthquake records", Bull. Seismol. Soc. Am. 59(2),
   909-922 (1969).
.. [2] A. K. Chopra, *Dynamics of Structures*, 5th ed., Pearson (2017):
   Sec. 5.2 (interpolation of excitation), Sec. 6.4-6.6 (response spectra of
   the 1940 El Centro ground motion).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from eli_vib import STANDARD_GRAVITY
from eli_vib.physics.foh import filters, histories, modal_histories, refined
from eli_vib.physics.foh import foh_weights as foh_weights  # re-exported
from eli_vib.physics.foh_blocks import block_peaks, block_steps

FloatArray = npt.NDArray[np.float64]

STEPS_PER_PERIOD = 10
"""Fewest steps per oscillator period at which peaks are read [-]; shorter
periods are sub-stepped (up to :data:`MAX_SUBSTEPS` per record step)."""

MAX_SUBSTEPS = 16
"""Most sub-steps per record step for reading the peaks of short periods [-]."""


CHUNK_ELEMENTS = 1 << 19
"""Oscillators x samples run at once by :func:`sdof_response` (about 40 MB of
temporaries) [-]."""

PEAK_ELEMENTS = 1 << 16
"""Oscillators x blocks of :func:`peaks_of_pairs` at once: their block states
and bounds stay small (a fresh large array costs its page faults) [-]."""

MAX_HISTORY_BYTES = 2 * 1024**3
"""Largest set of response histories :func:`sdof_response` builds [bytes]."""


@dataclass(frozen=True)
class SdofHistories:
    """Response histories of a set of oscillators at the record's samples.

    Attributes
    ----------
    displacement_m : ndarray, shape (n_damping, n_periods, n_steps)
        Displacement relative to the ground ``u`` [m].
    velocity_m_s : ndarray, shape (n_damping, n_periods, n_steps)
        Relative velocity ``u'`` [m/s].
    acceleration_m_s2 : ndarray, shape (n_damping, n_periods, n_steps)
        Absolute acceleration ``u'' + a_g`` [m/s^2].
    """

    displacement_m: FloatArray
    velocity_m_s: FloatArray
    acceleration_m_s2: FloatArray


@dataclass(frozen=True)
class SdofPeaks:
    """Peak responses of a set of oscillators, shape (n_damping, n_periods).

    Attributes
    ----------
    sd_m : ndarray
        Peak relative displacement ``max |u|`` [m].
    sv_m_s : ndarray
        Peak relative velocity ``max |u'|`` [m/s].
    sa_m_s2 : ndarray
        Peak absolute acceleration ``max |u'' + a_g|`` [m/s^2].
    """

    sd_m: FloatArray
    sv_m_s: FloatArray
    sa_m_s2: FloatArray


@dataclass(frozen=True)
class GroundPeaks:
    """Peak ground motion of a record (exact for the piecewise-linear input).

    Attributes
    ----------
    pga_m_s2 : float
        Peak ground acceleration [m/s^2].
    pgv_m_s : float
        Peak ground velocity [m/s].
    pgd_m : float
        Peak ground displacement [m] (no baseline correction).
    """

    pga_m_s2: float
    pgv_m_s: float
    pgd_m: float


@dataclass(frozen=True)
class Spectrum:
    """Elastic response spectrum of a record.

    Arrays of ordinates have shape (n_damping, n_periods): one row per
    damping ratio.

    Attributes
    ----------
    periods_s : ndarray, shape (n_periods,)
        Natural periods [s] (0 is the rigid oscillator).
    damping : ndarray, shape (n_damping,)
        Damping ratios [-].
    sd_m : ndarray
        Deformation spectrum ``SD = max |u|`` [m].
    psv_m_s : ndarray
        Pseudo-velocity ``PSV = omega SD`` [m/s].
    psa_m_s2 : ndarray
        Pseudo-acceleration ``PSA = omega^2 SD`` [m/s^2]; ``PGA`` at ``T = 0``.
    sv_m_s : ndarray
        Peak relative velocity ``max |u'|`` [m/s].
    sa_m_s2 : ndarray
        Peak absolute acceleration ``max |u'' + a_g|`` [m/s^2].
    pga_m_s2, pgv_m_s, pgd_m : float
        Peak ground acceleration [m/s^2], velocity [m/s], displacement [m].
    """

    periods_s: FloatArray
    damping: FloatArray
    sd_m: FloatArray
    psv_m_s: FloatArray
    psa_m_s2: FloatArray
    sv_m_s: FloatArray
    sa_m_s2: FloatArray
    pga_m_s2: float
    pgv_m_s: float
    pgd_m: float

    @property
    def psa_g(self) -> FloatArray:
        """Pseudo-acceleration in units of standard gravity [g]."""
        return self.psa_m_s2 / STANDARD_GRAVITY

    @property
    def pga_g(self) -> float:
        """Peak ground acceleration in units of standard gravity [g]."""
        return self.pga_m_s2 / STANDARD_GRAVITY


# --- checked inputs ---------------------------------------------------------


def _record(acc_m_s2: npt.ArrayLike, dt_s: float) -> FloatArray:
    acc = np.asarray(acc_m_s2, dtype=np.float64)
    if acc.ndim != 1 or acc.size < 1:
        raise ValueError("the acceleration must be a 1-D array of at least 1 sample")
    if not np.all(np.isfinite(acc)):
        raise ValueError("the acceleration holds NaN or infinite values")
    if not (math.isfinite(dt_s) and dt_s > 0):
        raise ValueError(f"the time step must be finite and > 0 (got {dt_s})")
    return acc


def _periods(periods_s: npt.ArrayLike) -> FloatArray:
    t = np.atleast_1d(np.asarray(periods_s, dtype=np.float64))
    if t.ndim != 1 or not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ValueError("periods must be a 1-D array of finite values >= 0 [s]")
    return t


def _dampings(damping: npt.ArrayLike) -> FloatArray:
    z = np.atleast_1d(np.asarray(damping, dtype=np.float64))
    if z.ndim != 1 or not np.all((z >= 0) & (z < 1)):
        raise ValueError("damping ratios must be a 1-D array of values in [0, 1)")
    return z


# --- the exact first-order-hold map ----------------------------------------


def _grid(periods_s: FloatArray, damping: FloatArray) -> tuple[np.ndarray, ...]:
    """Flattened ``omega, zeta`` over (damping, period), and the rigid mask."""
    zeta = np.repeat(damping, len(periods_s))
    period = np.tile(periods_s, len(damping))
    rigid = period == 0
    with np.errstate(divide="ignore"):
        omega = np.where(rigid, np.inf, 2.0 * np.pi / np.where(rigid, 1.0, period))
    return omega, zeta, period, rigid


def sdof_response(
    acc_m_s2: npt.ArrayLike,
    dt_s: float,
    periods_s: npt.ArrayLike,
    damping: npt.ArrayLike,
) -> SdofHistories:
    """Response histories of damped oscillators to a ground acceleration record.

    Exact for the piecewise-linear interpolation of the record (Eq. (3),
    Nigam and Jennings [1]_); the oscillators start at rest.

    Parameters
    ----------
    acc_m_s2 : array_like, shape (n_steps,)
        Ground acceleration at ``t_k = k dt_s`` [m/s^2].
    dt_s : float
        Time step of the record [s].
    periods_s : array_like, shape (n_periods,)
        Natural periods [s], >= 0; a period of 0 is a rigid oscillator
        (``u = 0``, absolute acceleration = ground acceleration).
    damping : array_like, shape (n_damping,)
        Damping ratios [-], in [0, 1).

    Returns
    -------
    SdofHistories
        Relative displacement [m], relative velocity [m/s] and absolute
        acceleration [m/s^2], each of shape (n_damping, n_periods, n_steps):
        ``3 * 8 * n_damping * n_periods * n_steps`` bytes; for spectra use
        :func:`sdof_peaks`, which keeps one history at a time.

    Raises
    ------
    ValueError
        Bad inputs, or histories over :data:`MAX_HISTORY_BYTES`.
    """
    acc = _record(acc_m_s2, dt_s)
    periods = _periods(periods_s)
    zetas = _dampings(damping)
    shape = (len(zetas), len(periods), len(acc))
    nbytes = 3 * 8 * math.prod(shape)
    if nbytes > MAX_HISTORY_BYTES:
        raise ValueError(
            f"histories of {shape[0]} x {shape[1]} oscillators x {shape[2]} steps "
            f"need {nbytes / 1e9:.1f} GB: use sdof_peaks for peak values"
        )
    omega, zeta, _, rigid = _grid(periods, zetas)
    out = np.empty((3, shape[0] * shape[1], shape[2]))
    out[:2, rigid] = 0.0
    out[2, rigid] = acc
    live = np.flatnonzero(~rigid)
    step = max(1, CHUNK_ELEMENTS // max(1, len(acc)))
    with np.errstate(all="ignore"):  # overflow is caught once, by _finite
        for c0 in range(0, live.size, step):
            rows = live[c0 : c0 + step]
            f = filters(omega[rows], zeta[rows], dt_s)
            out[:, rows] = histories(modal_histories(acc, f), f.lam[:, None])
    _finite(out, dt_s, acc)
    u, v, a = out.reshape(3, *shape)
    return SdofHistories(displacement_m=u, velocity_m_s=v, acceleration_m_s2=a)


def substeps(
    periods_s: npt.ArrayLike, dt_s: float, steps_per_period: int = STEPS_PER_PERIOD
) -> np.ndarray:
    """Sub-steps per record step at which the peaks of each period are read.

    ``ceil(steps_per_period * dt / T)``, from 1 to :data:`MAX_SUBSTEPS`
    (1 for ``T = 0``).
    """
    t = np.asarray(periods_s, dtype=np.float64)
    with np.errstate(divide="ignore"):
        m = np.ceil(steps_per_period * dt_s / np.where(t > 0, t, np.inf))
    return np.clip(m, 1, MAX_SUBSTEPS).astype(np.intp)


def refine(acc: FloatArray, m: int) -> FloatArray:
    """The piecewise-linear record at ``m`` sub-steps per step (same input)."""
    return refined(acc, m)


def sdof_peaks(
    acc_m_s2: npt.ArrayLike,
    dt_s: float,
    periods_s: npt.ArrayLike,
    damping: npt.ArrayLike,
    *,
    sub_step: bool = True,
    between_samples: bool = True,
    free_vibration: bool = True,
    steps_per_period: int = STEPS_PER_PERIOD,
) -> SdofPeaks:
    """Peak responses of damped oscillators over the record and after it.

    Same exact recursion as :func:`sdof_response`, run on blocks of
    oscillators at once (numpy, no scipy); memory grows with the record, not
    with the number of oscillators. Each peak is the largest ``|x|`` of the
    exact continuous response: at the samples, at the extrema between
    samples (found where ``x'`` changes sign and evaluated by the exact map)
    and in the free vibration after the record (the ground at rest after its
    last sample, closed form), so a soft oscillator whose peak comes after
    the record is not cut short.

    Parameters
    ----------
    acc_m_s2 : array_like, shape (n_steps,)
        Ground acceleration at ``t_k = k dt_s`` [m/s^2].
    dt_s : float
        Time step of the record [s].
    periods_s : array_like, shape (n_periods,)
        Natural periods [s], >= 0.
    damping : array_like, shape (n_damping,)
        Damping ratios [-], in [0, 1).
    sub_step : bool, optional
        Step periods shorter than ``steps_per_period * dt_s`` at
        :func:`substeps` sub-steps of the same piecewise-linear input (the
        response at the record's samples is unchanged), so that no extremum
        is missed between samples. False steps at the record's samples only.
    between_samples : bool, optional
        Include the extrema between (sub-)samples. False reads the samples
        only (at N samples per period at most ``1 - cos(pi / N)`` low).
    free_vibration : bool, optional
        Include the motion after the record's end: the ground acceleration
        back to zero over one more step (a record padded with zeros, as
        ``simulate`` pads it), then at rest, the free vibration in closed
        form.
    steps_per_period : int
        Fewest (sub-)steps per oscillator period.

    Returns
    -------
    SdofPeaks
        ``max |u|`` [m], ``max |u'|`` [m/s], ``max |u'' + a_g|`` [m/s^2], each
        of shape (n_damping, n_periods).

    Raises
    ------
    ValueError
        Bad inputs.
    OverflowError
        A response beyond double precision (absurd magnitudes of the record).
    """
    acc = _record(acc_m_s2, dt_s)
    periods = _periods(periods_s)
    zetas = _dampings(damping)
    _, zeta, period, _ = _grid(periods, zetas)
    peaks = peaks_of_pairs(
        acc,
        dt_s,
        period,
        zeta,
        sub_step=sub_step,
        between_samples=between_samples,
        free_vibration=free_vibration,
        steps_per_period=steps_per_period,
    )
    shape = (len(zetas), len(periods))
    return SdofPeaks(
        sd_m=peaks[:, 0].reshape(shape),
        sv_m_s=peaks[:, 1].reshape(shape),
        sa_m_s2=peaks[:, 2].reshape(shape),
    )


def peaks_of_pairs(
    acc: FloatArray,
    dt_s: float,
    period_s: FloatArray,
    zeta: FloatArray,
    *,
    sub_step: bool = True,
    between_samples: bool = True,
    free_vibration: bool = True,
    steps_per_period: int = STEPS_PER_PERIOD,
) -> FloatArray:
    """Peaks ``(max |u|, max |u'|, max |u'' + a_g|)`` of oscillators given pairwise.

    Parameters
    ----------
    acc : ndarray, shape (n_steps,)
        Checked ground acceleration [m/s^2] at steps ``dt_s`` [s].
    period_s, zeta : ndarray, shape (n,)
        Period [s] (0: rigid) and damping ratio [-] of each oscillator.
    sub_step, between_samples, free_vibration, steps_per_period
        As in :func:`sdof_peaks`.

    Returns
    -------
    ndarray, shape (n, 3)
        The three peaks of each oscillator [m, m/s, m/s^2].

    Raises
    ------
    OverflowError
        A response beyond double precision (absurd magnitudes of the record).
    """
    rigid = period_s == 0
    omega = 2.0 * np.pi / np.where(rigid, 1.0, period_s)
    m_all = (
        substeps(period_s, dt_s, steps_per_period)
        if sub_step
        else np.ones(len(period_s), np.intp)
    )
    peaks = np.zeros((len(period_s), 3))
    peaks[rigid, 2] = np.max(np.abs(acc))
    if free_vibration and acc[-1] != 0.0:
        # the record padded with zeros: a last step down to rest (as
        # simulate's inputs), then the free vibration in closed form
        acc = np.append(acc, 0.0)
    # overflow of absurd magnitudes is caught once, by _finite
    with np.errstate(all="ignore"):
        # each group of periods read at m sub-steps per record step, in the
        # blocks that may hold a peak (foh_blocks.block_peaks); rows at a
        # time so that their block states stay small
        # (sorted(set(...)), not np.unique: numpy 2.4's unique imports numpy.ma)
        for m in sorted(set(m_all[~rigid].tolist())):
            group = np.flatnonzero((m_all == m) & ~rigid)
            blocks = max(1, -(-(acc.size - 1) // block_steps(int(m))))
            step = max(1, PEAK_ELEMENTS // blocks)
            for c0 in range(0, group.size, step):
                rows = group[c0 : c0 + step]
                peaks[rows] = block_peaks(
                    acc,
                    dt_s,
                    omega[rows],
                    zeta[rows],
                    int(m),
                    between_samples,
                    free_vibration,
                )
    _finite(peaks, dt_s, acc)
    return peaks


def _finite(
    values: np.ndarray,
    dt_s: float,
    acc: FloatArray,
    what: str = "oscillators' response",
) -> None:
    """Refuse a result that left double precision (never a NaN result).

    Raises
    ------
    OverflowError
        Naming the record's step and peak (the CLI's exit 2, one line).
    """
    if not np.all(np.isfinite(values)):
        raise OverflowError(
            f"the {what} of this record (time step {dt_s:g} s, peak "
            f"{float(np.max(np.abs(acc))):g} m/s^2) is beyond double precision"
        )


# --- ground motion ----------------------------------------------------------


def integrate_record(
    acc_m_s2: npt.ArrayLike, dt_s: float
) -> tuple[FloatArray, FloatArray]:
    """Ground velocity and displacement at the samples, from rest at ``t = 0``.

    Exact integration of the piecewise-linear acceleration:
    ``v_{k+1} = v_k + h (a_k + a_{k+1}) / 2`` and
    ``d_{k+1} = d_k + h v_k + h^2 (2 a_k + a_{k+1}) / 6``.

    Parameters
    ----------
    acc_m_s2 : array_like, shape (n_steps,)
        Ground acceleration at ``t_k = k dt_s`` [m/s^2].
    dt_s : float
        Time step [s].

    Returns
    -------
    velocity_m_s, displacement_m : ndarray, shape (n_steps,)
        Ground velocity [m/s] and displacement [m] (no baseline correction).
    """
    a = _record(acc_m_s2, dt_s)
    h = dt_s
    with np.errstate(all="ignore"):  # overflow is caught once, by _finite
        v = np.concatenate(([0.0], np.cumsum(0.5 * h * (a[:-1] + a[1:]))))
        d = np.concatenate(
            ([0.0], np.cumsum(h * v[:-1] + h * h * (2.0 * a[:-1] + a[1:]) / 6.0))
        )
    _finite(d, dt_s, a, "ground motion")
    _finite(v, dt_s, a, "ground motion")
    return v, d


def ground_peaks(acc_m_s2: npt.ArrayLike, dt_s: float) -> GroundPeaks:
    """PGA, PGV and PGD of a record, exact for its piecewise-linear input.

    The velocity is quadratic and the displacement cubic within a step, so
    their peaks may fall between samples (where the acceleration or the
    velocity crosses zero); those are found in closed form.

    Parameters
    ----------
    acc_m_s2 : array_like, shape (n_steps,)
        Ground acceleration at ``t_k = k dt_s`` [m/s^2].
    dt_s : float
        Time step [s].

    Returns
    -------
    GroundPeaks
        PGA [m/s^2], PGV [m/s] and PGD [m] (no baseline correction).
    """
    a = _record(acc_m_s2, dt_s)
    v, d = integrate_record(a, dt_s)
    h = dt_s
    pga = float(np.max(np.abs(a)))
    pgv = float(np.max(np.abs(v)))
    pgd = float(np.max(np.abs(d)))
    if len(a) < 2:
        return GroundPeaks(pga, pgv, pgd)
    with np.errstate(all="ignore"):  # overflow is caught by _finite
        a0, a1, v0, d0 = a[:-1], a[1:], v[:-1], d[:-1]
        # v(s) = v0 + h (a0 s + (a1 - a0) s^2 / 2), s in (0, 1): extreme where
        # a changes sign, at s = a0 / (a0 - a1), v = v0 + h a0 s / 2.
        cross = a0 * a1 < 0
        if np.any(cross):
            s = a0[cross] / (a0[cross] - a1[cross])
            pgv = max(pgv, float(np.max(np.abs(v0[cross] + 0.5 * h * a0[cross] * s))))
        # d(s) = d0 + h v0 s + h^2 (a0 s^2 / 2 + (a1 - a0) s^3 / 6): extreme
        # where v(s) = 0, the roots of alpha s^2 + beta s + gamma.
        alpha, beta, gamma = 0.5 * h * (a1 - a0), h * a0, v0
        disc = beta * beta - 4.0 * alpha * gamma
        ok = disc >= 0
        if np.any(ok):
            al, be, ga = alpha[ok], beta[ok], gamma[ok]
            q = -0.5 * (be + np.copysign(np.sqrt(disc[ok]), be))
            with np.errstate(divide="ignore", invalid="ignore"):
                roots = np.stack([q / al, ga / q])  # stable pair of roots
            roots = np.where(np.isfinite(roots) & (roots > 0) & (roots < 1), roots, 0.0)
            dd = (
                d0[ok]
                + h * v0[ok] * roots
                + h * h * (a0[ok] * roots**2 / 2 + (a1[ok] - a0[ok]) * roots**3 / 6)
            )
            pgd = max(pgd, float(np.max(np.abs(dd))))
    _finite(np.array([pgv, pgd]), dt_s, a, "ground motion")
    return GroundPeaks(pga, pgv, pgd)


# --- spectrum ---------------------------------------------------------------


def response_spectrum(
    acc_m_s2: npt.ArrayLike,
    dt_s: float,
    periods_s: npt.ArrayLike,
    damping: npt.ArrayLike,
    *,
    sub_step: bool = True,
) -> Spectrum:
    """Elastic response spectrum of a ground acceleration record.

    ``SD = max |u|``, ``PSV = omega SD``, ``PSA = omega^2 SD`` (Chopra [2]_,
    Sec. 6.5, its ``D, V, A``), from the
    exact response of :func:`sdof_peaks`; at ``T = 0``: ``SD = PSV = 0`` and
    ``PSA = PGA``.

    Parameters
    ----------
    acc_m_s2 : array_like, shape (n_steps,)
        Ground acceleration at ``t_k = k dt_s`` [m/s^2].
    dt_s : float
        Time step of the record [s].
    periods_s : array_like, shape (n_periods,)
        Natural periods [s], >= 0.
    damping : array_like, shape (n_damping,)
        Damping ratios [-], in [0, 1).
    sub_step : bool, optional
        See :func:`sdof_peaks`.

    Returns
    -------
    Spectrum
        Ordinates of shape (n_damping, n_periods) and the peak ground motion.
    """
    acc = _record(acc_m_s2, dt_s)
    periods = _periods(periods_s)
    zetas = _dampings(damping)
    peaks = sdof_peaks(acc, dt_s, periods, zetas, sub_step=sub_step)
    ground = ground_peaks(acc, dt_s)
    rigid = periods == 0
    omega = 2.0 * np.pi / np.where(rigid, 1.0, periods)
    psv = np.where(rigid, 0.0, omega * peaks.sd_m)
    psa = np.where(rigid, ground.pga_m_s2, omega**2 * peaks.sd_m)
    return Spectrum(
        periods_s=periods,
        damping=zetas,
        sd_m=peaks.sd_m,
        psv_m_s=psv,
        psa_m_s2=psa,
        sv_m_s=peaks.sv_m_s,
        sa_m_s2=peaks.sa_m_s2,
        pga_m_s2=ground.pga_m_s2,
        pgv_m_s=ground.pgv_m_s,
        pgd_m=ground.pgd_m,
    )


@dataclass(frozen=True)
class RecordSpectrum:
    """The exact response spectrum of a ground record, at any (T, zeta).

    ``Sa = omega^2 SD`` (pseudo-acceleration) and the peak absolute
    acceleration, both from :func:`peaks_of_pairs` (peaks between samples
    and in the free vibration after the record included, as in the
    ``spectrum`` command), so no damping correction is needed: each mode's
    own damping is used.
    """

    acceleration_m_s2: np.ndarray
    dt_s: float

    def _peaks(self, period_s: npt.ArrayLike, zeta: npt.ArrayLike) -> FloatArray:
        t = np.atleast_1d(np.asarray(period_s, dtype=float))
        z = np.broadcast_to(np.asarray(zeta, dtype=float), t.shape)
        acc = _record(self.acceleration_m_s2, self.dt_s)
        return peaks_of_pairs(acc, self.dt_s, _periods(t), _dampings(z.ravel()))

    def sa(self, period_s: npt.ArrayLike, zeta: npt.ArrayLike = 0.05) -> FloatArray:
        """Pseudo-spectral acceleration [m/s^2] of each (period, damping) pair.

        ``omega^2 max |u|``; the peak ground acceleration at ``T = 0``.
        """
        t = np.atleast_1d(np.asarray(period_s, dtype=float))
        peaks = self._peaks(t, zeta)
        w = 2.0 * np.pi / np.where(t > 0, t, 1.0)
        return np.where(t > 0, w * w * peaks[:, 0], peaks[:, 2])

    def sa_absolute(
        self, period_s: npt.ArrayLike, zeta: npt.ArrayLike = 0.05
    ) -> FloatArray:
        """Peak absolute acceleration ``max |u'' + a_g|`` [m/s^2] of each pair.

        The exact inertia force per unit mass of a damped oscillator (spring
        and damper together), which ``omega^2 SD sqrt(1 + 4 zeta^2)``
        only approximates (26 % low at T = 4 s, zeta = 0.3 for El Centro).
        """
        return self._peaks(period_s, zeta)[:, 2]
