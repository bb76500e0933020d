"""The exact first-order-hold map of damped oscillators and its continuous peaks.

The machinery of :mod:`eli_vib.physics.sdof` (whose notes give the equations
(1)-(3) cited here): the weights of Eq. (3), the oscillators' filters, their
histories in blocks (:func:`eli_vib.physics.recursion.scan_rows`), and their
peaks at the samples, between the samples (the exact map over part of a step)
and in the free vibration after the record (closed form). Short periods read
at sub-steps of the record are stepped at the record's step where a rigorous
bound lets few steps hold a peak (:func:`_bounded_steps`), and only those
steps are sub-stepped, by the exact map: the peaks of the refined record,
without stepping it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from eli_vib.physics.arrays import ComplexArray
from eli_vib.physics.recursion import MAX_GROWTH, scan_rows

FloatArray = npt.NDArray[np.float64]

CANDIDATE_MARGIN = 0.01
"""Extrema between samples whose cubic Hermite estimate is more than this
fraction below the samples' peak are not evaluated (the estimate's error at
10 steps per period is about ``(omega h)^4 / 384``, 4e-4) [-]."""

BLOCK_STEPS = 256
"""Steps per block of :func:`modal_histories`: ``mu^j`` and the cumulative
sum keep about 1e-14 of relative accuracy (as ``recursion.BLOCK``)."""

CANDIDATE_FLOOR = 0.8
"""Extrema between samples are looked for next to samples above this
fraction of the samples' peak: at N >= 10 steps per period a sample within
half a step of an extremum of a sinusoid is at least ``cos(pi / N)`` (95 %)
of it [-]."""
_SERIES_RADIUS = 0.5
"""``|z|`` below which ``psi_0, psi_1`` are summed as series (no cancellation)."""
_SERIES_TERMS = 20
"""Series terms: ``0.5**20 / 22!`` is far below round-off."""
_SERIES = np.array(
    [
        [(n + 1) / math.factorial(n + 2) for n in range(_SERIES_TERMS)],
        [1.0 / math.factorial(n + 2) for n in range(_SERIES_TERMS)],
    ]
).astype(complex)
"""Coefficients of ``z^n`` in ``psi_0`` and ``psi_1`` (2, terms)."""


def foh_weights(z: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Weights ``psi_0(z), psi_1(z)`` of the samples in Eq. (3).

    Parameters
    ----------
    z : array_like of complex
        ``lambda h``: pole times step [-].

    Returns
    -------
    psi_0, psi_1 : ndarray of complex
        ``((z - 1) e^z + 1) / z^2`` and ``(e^z - 1 - z) / z^2``; both 1/2 at
        ``z = 0``. Summed as series for small ``|z|``, where the closed forms
        cancel.
    """
    z = np.asarray(z, dtype=np.complex128)
    small = np.abs(z) < _SERIES_RADIUS
    psi0 = np.empty_like(z)
    psi1 = np.empty_like(z)
    # each value by the one form it takes (the other is not evaluated)
    zs = z[small]
    # Series: psi_1 = sum z^n / (n+2)!, psi_0 = sum (n+1) z^n / (n+2)!, from
    # the powers z^n (each the product of the one before and z, as a loop
    # would make them) in one cumulative product, summed in one product
    powers = np.empty((_SERIES_TERMS, zs.size), dtype=complex)
    powers[0] = 1.0
    powers[1:] = zs
    np.cumprod(powers, axis=0, out=powers)
    psi0[small], psi1[small] = _SERIES @ powers
    zl = z[~small]
    with np.errstate(over="ignore", invalid="ignore"):
        e = np.exp(zl)
        psi1[~small] = (np.expm1(zl) - zl) / zl**2
        psi0[~small] = ((zl - 1.0) * e + 1.0) / zl**2
    return psi0, psi1


@dataclass(frozen=True)
class Filters:
    """Eq. (3) for each of a set of oscillators (arrays of shape (n,))."""

    lam: ComplexArray
    """Pole ``lambda`` [rad/s]."""
    beta: ComplexArray
    """Input weight ``beta = i / (2 omega_d)`` [s], Eq. (2)."""
    h: FloatArray
    """Step [s]."""
    z: ComplexArray
    """``lambda h`` [-]."""
    pole: ComplexArray
    """``e^{lambda h}``."""
    b_prev: ComplexArray
    """Weight of ``a_k``: ``beta h psi_0`` [s^2]."""
    b_next: ComplexArray
    """Weight of ``a_{k+1}``: ``beta h psi_1`` [s^2]."""

    def take(self, rows: np.ndarray) -> Filters:
        """The filters of the given rows (repeats allowed)."""
        return Filters(
            lam=self.lam[rows],
            beta=self.beta[rows],
            h=self.h[rows],
            z=self.z[rows],
            pole=self.pole[rows],
            b_prev=self.b_prev[rows],
            b_next=self.b_next[rows],
        )


def filters(omega: np.ndarray, zeta: np.ndarray, h: float) -> Filters:
    """Eq. (3) of oscillators ``omega`` [rad/s], ``zeta`` [-] at step ``h`` [s]."""
    omega_d = omega * np.sqrt(1.0 - zeta**2)
    lam = -zeta * omega + 1j * omega_d  # Eq. (2)
    z = lam * h
    psi0, psi1 = foh_weights(z)
    beta = 0.5j / omega_d
    return Filters(
        lam=lam,
        beta=beta,
        h=np.full(lam.shape, float(h)),
        z=z,
        pole=np.exp(z),
        b_prev=beta * h * psi0,
        b_next=beta * h * psi1,
    )


def modal_histories(acc: FloatArray, f: Filters) -> ComplexArray:
    """``eta_k`` of each oscillator by Eq. (3), from rest (``eta_0 = 0``).

    The block scan of :func:`eli_vib.physics.recursion.scan_rows` with the
    two input weights folded into its ``mu^-j`` factors, so that no array of
    the weighted inputs is built: per block of :data:`BLOCK_STEPS` steps,
    ``eta_{s+i+1} = mu^i (mu eta_s + sum_{l<=i} mu^-l (b_prev a_{s+l} +
    b_next a_{s+l+1}))``. Rows whose pole decays too fast for a full block
    (``|mu|^-j`` would overflow) take the plain scan.
    """
    rows, n = f.lam.size, acc.size
    eta = np.empty((rows, n), dtype=complex)
    eta[:, 0] = 0.0
    steps = n - 1
    if steps < 1 or rows == 0:
        return eta
    block = min(steps, BLOCK_STEPS)
    with np.errstate(divide="ignore"):
        decay = -np.log(np.abs(f.pole))
    fast = decay * block > MAX_GROWTH
    with np.errstate(over="ignore", invalid="ignore"):
        if np.any(fast):
            i = np.flatnonzero(fast)
            w = f.b_prev[i, None] * acc[None, :-1] + f.b_next[i, None] * acc[None, 1:]
            eta[i, 1:] = scan_rows(f.pole[i], w)
        live = np.flatnonzero(~fast)
        if live.size == rows:  # every row: write in place
            _folded_scan(acc, f, eta[:, 1:], block)
        elif live.size:
            part = np.empty((live.size, steps), dtype=complex)
            _folded_scan(acc, f.take(live), part, block)
            eta[live, 1:] = part
    return eta


def _folded_scan(acc: FloatArray, f: Filters, y: ComplexArray, block: int) -> None:
    """Eq. (3) by blocks into ``y`` (rows, n - 1): ``eta_1 .. eta_{n-1}``."""
    rows, steps = y.shape
    log_mu = np.log(f.pole)[:, None]
    power = _powers(log_mu, block)  # mu^j
    inverse = _powers(-log_mu, block)  # mu^-j
    w_prev = f.b_prev[:, None] * inverse
    w_next = f.b_next[:, None] * inverse
    tmp = np.empty((rows, block), dtype=complex)
    tmp2 = np.empty((rows, block), dtype=complex)
    carry = np.zeros(rows, dtype=complex)  # eta just before the block
    for s in range(0, steps, block):
        m = min(block, steps - s)
        t, t2 = tmp[:, :m], tmp2[:, :m]
        np.multiply(w_prev[:, :m], acc[s : s + m], out=t)
        np.multiply(w_next[:, :m], acc[s + 1 : s + m + 1], out=t2)
        t += t2
        t[:, 0] += f.pole * carry  # mu eta_s, carried through the sum
        np.cumsum(t, axis=1, out=t)
        np.multiply(power[:, :m], t, out=y[:, s : s + m])
        carry = y[:, s + m - 1]


POWER_SPLIT = 16
"""``mu^j = mu^(16 a) mu^b``: :func:`_powers` takes ``exp`` of ``16 + j / 16``
values per row, not ``j`` (a complex ``exp`` costs as much as a block's scan)."""


def _powers(log_mu: ComplexArray, block: int) -> ComplexArray:
    """``exp(log_mu j)`` for ``j < block`` (rows, block), as products of two.

    ``exp(log_mu (16 a + b)) = exp(16 a log_mu) exp(b log_mu)``: one rounding
    more than ``exp`` of each (a relative 1e-16), for ``16 + block / 16``
    exponentials per row instead of ``block``.
    """
    lo = np.exp(log_mu * np.arange(POWER_SPLIT))
    hi = np.exp(log_mu * (POWER_SPLIT * np.arange(-(-block // POWER_SPLIT))))
    rows = log_mu.shape[0]
    return (hi[:, :, None] * lo[:, None, :]).reshape(rows, -1)[:, :block]


def histories(
    eta: ComplexArray, lam: ComplexArray, out: FloatArray | None = None
) -> FloatArray:
    """``u, u', u'' + a_g`` (3, n_rows, n) from ``eta`` (n_rows, n), Eq. (2).

    ``u = 2 Re(eta)``, ``u' = 2 Re(lambda eta)``; and, since
    ``lambda^2 = -2 zeta omega lambda - omega^2``, each ``X_q = 2 Re(lambda^q
    eta)`` obeys ``X_{q+2} = -2 zeta omega X_{q+1} - omega^2 X_q``, so
    ``u'' + a_g = X_2 = -2 zeta omega u' - omega^2 u``. Written into
    ``out`` if given.
    """
    er, ei = eta.real, eta.imag
    if out is None:
        out = np.empty((3, *eta.shape))
    u, v, a = out
    np.multiply(2.0, er, out=u)
    np.multiply((2.0 * lam.real)[:, None], er, out=v)
    v -= (2.0 * lam.imag)[:, None] * ei
    np.multiply((2.0 * lam.real)[:, None], v, out=a)
    a -= (np.abs(lam) ** 2)[:, None] * u
    return out


def row_peaks(
    acc: FloatArray, f: Filters, between: bool, after: bool, sub: int = 1
) -> FloatArray:
    """The three peaks (n_rows, 3) of oscillators stepped at ``f``'s step.

    ``sub > 1`` gives the peaks of the record refined to that many sub-steps
    per step (:func:`refined`, stepped at ``f``'s step over ``sub``),
    without stepping it: the rows are stepped at ``f``'s step, and only the
    steps where a rigorous bound on ``|x|`` reaches the samples' peak
    (:func:`_bounded_steps`, a few per cent) are sub-stepped, by the exact
    map (:func:`_substep_peaks`).
    """
    eta = modal_histories(acc, f)
    lam = f.lam
    powers = [np.ones_like(lam), lam, lam * lam]
    out = np.empty((lam.size, 3))
    with np.errstate(over="ignore", invalid="ignore"):
        peaks, nears = _histories_and_peaks(eta, lam)
        out[:] = peaks.T
        if sub > 1 and acc.size > 1:
            out[:] = _substep_peaks(acc, f, eta, peaks, sub, between)
        for q in range(3):
            peak = out[:, q]
            if between and acc.size > 1 and sub == 1:
                found = _between_samples(acc, f, eta, q, peak, nears[q])
                peak = np.maximum(peak, found)
            if after:
                peak = np.maximum(peak, _after_record(eta[:, -1], lam, powers[q]))
            out[:, q] = peak
    return out


SUB_ELEMENTS = 1 << 16
"""Oscillators x samples of :func:`_histories_and_peaks` at a time: the three
histories of so many rows stay in a core's cache for their peaks [-]."""


def _histories_and_peaks(
    eta: ComplexArray, lam: ComplexArray
) -> tuple[FloatArray, list[tuple[np.ndarray, np.ndarray]]]:
    """:func:`histories` and, for each, :func:`_sample_peaks`, a few rows at a time.

    Returns the peaks of ``X_0, X_1, X_2`` (3, n_rows) and their near
    samples (rows, sample index, in row then sample order): each row's
    values are those of the whole-array calls. The histories of a few rows
    at a time are written into buffers that stay in a core's cache (no
    temporary arrays) and read back for their peaks; none is kept (the
    search between samples takes its few values from ``eta``).
    """
    rows, n = eta.shape
    peaks = np.empty((3, rows))
    parts: list[list[tuple[np.ndarray, np.ndarray]]] = [[], [], []]
    step = max(1, SUB_ELEMENTS // max(1, n))
    size = min(step, rows)
    buffer = np.empty((3, size, n))
    scratch = np.empty((size, n))
    words = np.zeros(-(-size * n // 8) * 8, dtype=bool)
    two_re, two_im = 2.0 * lam.real, 2.0 * lam.imag
    square = np.abs(lam) ** 2
    for r0 in range(0, rows, step):
        r1 = min(rows, r0 + step)
        m = r1 - r0
        u, v, a = buffer[:, :m]
        er, ei, t = eta[r0:r1].real, eta[r0:r1].imag, scratch[:m]
        # u = 2 Re(eta), u' = 2 Re(lambda eta), u'' + a_g = X_2 (histories)
        np.multiply(2.0, er, out=u)
        np.multiply(two_re[r0:r1, None], er, out=v)
        np.multiply(two_im[r0:r1, None], ei, out=t)
        v -= t
        np.multiply(two_re[r0:r1, None], v, out=a)
        np.multiply(square[r0:r1, None], u, out=t)
        a -= t
        for q, x in enumerate((u, v, a)):
            peaks[q, r0:r1], (r, k) = _sample_peaks(
                x, CANDIDATE_FLOOR, scratch[:m], words[: -(-m * n // 8) * 8]
            )
            parts[q].append((r + r0, k))
    nears = [
        (np.concatenate([r for r, _ in p]), np.concatenate([k for _, k in p]))
        for p in parts
    ]
    return peaks, nears


def refined(acc: FloatArray, m: int) -> FloatArray:
    """The piecewise-linear record at ``m`` sub-steps per step (same input)."""
    if m == 1:
        return acc
    s = np.arange(m) / m
    fine = (acc[:-1, None] + np.diff(acc)[:, None] * s).ravel()
    return np.append(fine, acc[-1])


BOUND_MARGIN = 1e-9
"""Relative slack of the bound that skips a step's sub-steps (round-off) [-]."""

DENSE = 0.5
"""Rows whose bound lets more than this share of their sub-samples through
are stepped at their sub-steps whole instead (cheaper then) [-]."""


def _substep_peaks(
    acc: FloatArray,
    f: Filters,
    eta: ComplexArray,
    peaks: FloatArray,
    m: int,
    between: bool,
) -> FloatArray:
    """Peaks (n_rows, 3) of the record refined to ``m`` sub-steps, and between them.

    The values of :func:`row_peaks` of :func:`refined` (the same
    sub-samples, the same search between them), evaluated only in the steps
    that can hold a value above ``peaks`` (the peaks at the record's
    samples, (3, n_rows)), :func:`_bounded_steps`: a step below its bound
    for every ``q`` holds no sub-sample and no extremum above them, so
    skipping it changes no peak. In the other steps, the sub-samples are the
    exact map (:func:`_state_within`) from ``eta_k``.
    """
    lam = f.lam
    fs = filters(np.abs(lam), -lam.real / np.abs(lam), float(f.h[0]) / m)
    rows, k = _bounded_steps(acc, f, eta, peaks * (1.0 - BOUND_MARGIN))
    if rows.size * (m - 1) > DENSE * m * eta.size:
        return row_peaks(refined(acc, m), fs, between, False)
    out = peaks.T.copy()
    if rows.size == 0:
        return out
    # layout (sub-sample, chosen step): the reductions over a step's
    # sub-samples run across the steps (a few long loops, not many short)
    s = (np.arange(m + 1) / m)[:, None]  # sub-samples j / m of each step
    psi0, psi1 = foh_weights(s[1:-1] * f.z)
    bh = s[1:-1] * (f.beta * f.h)
    a0, a1 = acc[k], acc[k + 1]
    states = np.empty((m + 1, rows.size), dtype=complex)
    states[0], states[m] = eta[rows, k], eta[rows, k + 1]
    states[1:m] = (
        np.exp(s[1:-1] * f.z)[:, rows] * states[0]
        + (bh * (psi0 + psi1 * (1.0 - s[1:-1])))[:, rows] * a0
        + (bh * psi1 * s[1:-1])[:, rows] * a1
    )
    a_s = a0 + s * (a1 - a0)  # the input at the sub-samples
    lr = lam[rows]
    xq = [2.0 * states.real, 2.0 * (lr * states).real]
    xq.append(2.0 * lr.real * xq[1] - np.abs(lr) ** 2 * xq[0])
    xq.append(2.0 * lr.real * xq[2] - np.abs(lr) ** 2 * xq[1])
    first = np.flatnonzero(np.diff(rows, prepend=-1))  # rows are sorted
    for q in range(3):
        top = np.maximum.reduceat(np.abs(xq[q]).max(axis=0), first)
        out[rows[first], q] = np.maximum(out[rows[first], q], top)
        if between:
            found = _between_substeps(fs, rows, states, a_s, xq, q, out[:, q])
            out[:, q] = np.maximum(out[:, q], found)
    return out


def _bounded_steps(
    acc: FloatArray, f: Filters, eta: ComplexArray, floor: FloatArray
) -> tuple[np.ndarray, np.ndarray]:
    """The steps ``(rows, k)`` where some ``|x_q|`` may reach ``floor`` (3, n_rows).

    A rigorous bound on ``|x_q| = |2 Re(lambda^q eta)|`` over a step: ``x_q``
    is smooth within it (the input is a line there), so it is its cubic
    Hermite interpolant from both ends' values and slopes ``x'_q = X_{q+1}
    + 2 Re(lambda^q beta) a`` within ``h^4 max |x_q''''| / 384``; the
    interpolant lies within the hull of its Bezier points ``x_k, x_k + h
    x'_k / 3, x_{k+1} - h x'_{k+1} / 3, x_{k+1}``, so below the larger of
    ``|x| + h |x'| / 3`` at the two ends. And ``x_q'''' = 2 Re(lambda^q
    eta'''')`` with ``eta'''' = lambda^4 eta + lambda^3 beta a + lambda^2
    beta a'``, where ``|eta| <= max |eta_k| + |beta| h max |a|`` within a
    step (``|e^{lambda tau}| <= 1``), and ``max |eta_k|`` is bounded by the
    samples' peaks of ``X_0 = 2 Re(eta)`` and ``X_1 = 2 Re(lambda eta)``.
    A step is chosen where either end's bound reaches ``floor``. Run a few
    rows at a time, in cache.
    """
    lam, h = f.lam, f.h
    w, b = np.abs(lam), np.abs(f.beta)
    amax, jump = float(np.max(np.abs(acc))), float(np.max(np.abs(np.diff(acc))))
    # |Re eta| <= P_0 / 2, |Im eta| <= (|Re lambda| P_0 + P_1) / (2 Im lambda)
    p0, p1 = floor[0] / (1.0 - BOUND_MARGIN), floor[1] / (1.0 - BOUND_MARGIN)
    top = np.hypot(p0, (np.abs(lam.real) * p0 + p1) / lam.imag) / 2.0 + b * h * amax
    error = (w**4 * top + w**3 * b * amax + w**2 * b * jump / h) * (2 * h**4 / 384)
    gains = 2.0 * (np.array([np.ones_like(lam), lam, lam * lam]) * f.beta).real
    two_re, two_im, square = 2.0 * lam.real, 2.0 * lam.imag, w * w
    rows, n = eta.shape
    step = max(1, SUB_ELEMENTS // max(1, n))
    work = np.empty((6, min(step, rows), n))
    found: list[tuple[np.ndarray, np.ndarray]] = []
    for r0 in range(0, rows, step):
        r1 = min(rows, r0 + step)
        x0, x1, x2, t, bound = work[:5, : r1 - r0]
        could = work[5, : r1 - r0] > 0.0  # all False (any array of the shape)
        could[:] = False
        er, ei = eta[r0:r1].real, eta[r0:r1].imag
        c1, c2 = two_re[r0:r1, None], square[r0:r1, None]
        np.multiply(2.0, er, out=x0)
        np.multiply(c1, er, out=x1)
        np.multiply(two_im[r0:r1, None], ei, out=t)
        x1 -= t
        np.multiply(c1, x1, out=x2)
        np.multiply(c2, x0, out=t)
        x2 -= t
        third = h[r0:r1, None] / 3.0
        for q in range(3):
            if q == 0:
                np.abs(x1, out=t)
            else:  # x_1' = X_2 - a; x_2' = X_3 + g a, X_3 = 2 Re(lam) X_2 - |lam|^2 X_1
                np.multiply(gains[q, r0:r1, None], acc, out=t)
                if q == 1:
                    t += x2
                else:
                    t += c1 * x2
                    t -= c2 * x1
                np.abs(t, out=t)
            t *= third
            np.abs((x0, x1, x2)[q], out=bound)
            bound += t
            limit = floor[q, r0:r1] - w[r0:r1] ** q * error[r0:r1]
            could |= bound >= limit[:, None]
        r, k = np.nonzero(could[:, :-1] | could[:, 1:])
        found.append((r + r0, k))
    return np.concatenate([r for r, _ in found]), np.concatenate([k for _, k in found])


def _between_substeps(
    fs: Filters,
    rows: np.ndarray,
    states: ComplexArray,
    a_s: FloatArray,
    xq: list[FloatArray],
    q: int,
    at_samples: FloatArray,
) -> FloatArray:
    """:func:`_between_samples` on the sub-steps of chosen steps.

    ``states`` (m + 1, n_chosen): ``eta`` at the sub-samples of each chosen
    step (of row ``rows``), ``a_s`` the input there, ``xq`` ``X_0 .. X_3``
    there; ``fs`` the rows' filters at the sub-step. The same search as
    :func:`_between_samples`: sub-steps next to a sub-sample above
    :data:`CANDIDATE_FLOOR` of the peak, where ``x'`` changes sign, whose
    Hermite estimate is within :data:`CANDIDATE_MARGIN` of the peak.
    """
    out = np.zeros(len(fs.lam))
    x = xq[q]
    near = np.abs(x) >= CANDIDATE_FLOOR * at_samples[rows]
    gain = 2.0 * ((fs.lam**q) * fs.beta).real
    slope = xq[q + 1] + gain[rows] * a_s
    cross = np.signbit(slope[:-1]) != np.signbit(slope[1:])
    j, i = np.nonzero(cross & (near[:-1] | near[1:]))
    if i.size == 0:
        return out
    r = rows[i]
    step = (states[j, i], a_s[j, i], a_s[j + 1, i])
    ends = (x[j, i], x[j + 1, i], slope[j, i], slope[j + 1, i])
    return _extrema_within(fs, r, step, ends, fs.lam[r] ** q, gain, at_samples, out)


def _sample_peaks(
    x: FloatArray,
    fraction: float,
    size: FloatArray | None = None,
    words: np.ndarray | None = None,
) -> tuple[FloatArray, tuple[np.ndarray, np.ndarray]]:
    """Largest ``|x|`` of each row, and the samples above ``fraction`` of it.

    ``size`` (x's shape) and ``words`` (booleans, x's size rounded up to a
    multiple of 8) are work arrays, made if not given.

    Returns
    -------
    peak : ndarray, shape (n_rows,)
    (rows, k) : ndarray of int
        Row and sample index of each sample with ``|x| >= fraction * peak``.
    """
    rows, n = x.shape
    size = np.abs(x, out=size)
    peak = size.max(axis=1)
    # the few set flags found eight at a time (a word of eight booleans)
    if words is None:
        words = np.zeros(-(-size.size // 8) * 8, dtype=bool)
    words[size.size :] = False
    np.greater_equal(
        size, (fraction * peak)[:, None], out=words[: size.size].reshape(rows, n)
    )
    hit = np.flatnonzero(words.view(np.uint64))
    pos = (hit[:, None] * 8 + np.arange(8)).ravel()
    pos = pos[words[pos]]
    return peak, (pos // n, pos % n)


def _state_within(
    f: Filters, eta_k: ComplexArray, a0: FloatArray, a1: FloatArray, s: FloatArray
) -> tuple[ComplexArray, FloatArray]:
    """Exact ``eta`` a fraction ``s`` into a step, Eq. (3) over ``s h``.

    The input over ``[t_k, t_k + s h]`` is the line from ``a_k`` to
    ``a(s) = a_k + s (a_{k+1} - a_k)``; returns ``eta`` and ``a(s)``.
    """
    zs = f.z * s
    psi0, psi1 = foh_weights(zs)
    a_s = a0 + s * (a1 - a0)
    eta = np.exp(zs) * eta_k + f.beta * f.h * s * (psi0 * a0 + psi1 * a_s)
    return eta, a_s


def _between_samples(
    acc: FloatArray,
    f: Filters,
    eta: ComplexArray,
    q: int,
    at_samples: FloatArray,
    near: tuple[np.ndarray, np.ndarray],
) -> FloatArray:
    """Largest ``|x|`` at the extrema of ``x = 2 Re(lambda^q eta)`` between samples.

    ``x`` and ``X_{q+1} = 2 Re(lambda^{q+1} eta)`` are read from ``eta``
    at the few samples needed (``X_0, X_1, X_2`` are ``u, u', u'' + a_g``).
    The derivative
    ``x' = X_{q+1} + 2 Re(lambda^q beta) a_g`` is known at the samples;
    where it changes sign within a step next to a sample above
    :data:`CANDIDATE_FLOOR` of the samples' peak, ``x`` has an extremum
    there. Its place is found by the secant of ``x'`` and refined by a
    Newton step, and ``x`` is evaluated by the exact map
    (:func:`_state_within`), so each value is the exact response at some
    instant: never above the true peak, and below it by about
    ``x'(s)^2 / (2 |x''|)`` after the Newton step (second order in the
    remaining error of the place: below 1e-5 of the peak at
    10 steps per period (``sdof.STEPS_PER_PERIOD``)). Only extrema that a cubic
    Hermite estimate puts within :data:`CANDIDATE_MARGIN` of the samples'
    peak are evaluated.
    """
    out = np.zeros(len(f.lam))
    n = eta.shape[1]
    rows, k = near
    # the steps on both sides of each such sample, each step once: the step
    # before a sample is the step after the sample before it, when that one
    # is near too (``near`` is in row, then sample order)
    opens = np.ones(rows.size, dtype=bool)  # the first near sample of a run
    opens[1:] = (rows[1:] != rows[:-1]) | (k[1:] != k[:-1] + 1)
    rows = np.concatenate([rows[opens], rows])
    k = np.concatenate([k[opens] - 1, k])
    inside = (k >= 0) & (k < n - 1)
    rows, k = rows[inside], k[inside]
    lam = f.lam
    c = lam**q
    gain = 2.0 * (c * f.beta).real  # 0 for u (beta is imaginary)
    cr, cn = c[rows], (c * lam)[rows]
    flat = np.ravel(eta)  # one index per value, not two (eta is contiguous)
    at = rows * n + k
    e0, e1 = flat[at], flat[at + 1]

    def slope_at(e: ComplexArray, j: np.ndarray) -> FloatArray:
        return np.asarray(2.0 * (cn * e).real + gain[rows] * acc[j])

    dd0, dd1 = slope_at(e0, k), slope_at(e1, k + 1)
    cross = np.signbit(dd0) != np.signbit(dd1)
    rows, k, dd0, dd1 = rows[cross], k[cross], dd0[cross], dd1[cross]
    if rows.size == 0:
        return out
    cr, e0, e1 = cr[cross], e0[cross], e1[cross]
    ends = (2.0 * (cr * e0).real, 2.0 * (cr * e1).real, dd0, dd1)
    return _extrema_within(
        f, rows, (e0, acc[k], acc[k + 1]), ends, cr, gain, at_samples, out
    )


def _extrema_within(
    f: Filters,
    rows: np.ndarray,
    step: tuple[ComplexArray, FloatArray, FloatArray],
    ends: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    cr: ComplexArray,
    gain: FloatArray,
    at_samples: FloatArray,
    out: FloatArray,
) -> FloatArray:
    """``out`` raised to the exact ``|x|`` at extrema inside the given steps.

    Each step (of row ``rows``) starts in state ``eta_k`` with input ``a_k``
    and ends at ``a_{k+1}`` (``step``); ``x`` and ``x'`` at its two ends
    (``ends``: ``x_0, x_1, x'_0, x'_1``) change sign in ``x'``. The place is
    the secant root of ``x'``; a cubic Hermite estimate of ``x`` there skips
    extrema below :data:`CANDIDATE_MARGIN` of the samples' peak; the others
    take two Newton steps on ``x' = 0`` (the step's secant of ``x'`` for
    ``x''``), ``x`` evaluated by the exact map at each (``cr`` =
    ``lambda^q`` of the rows, ``gain`` per filter row).
    """
    e0, a0, a1 = step
    x0, x1, dd0, dd1 = ends
    with np.errstate(divide="ignore", invalid="ignore"):
        s = _unit(dd0 / (dd0 - dd1))
    h = f.h[rows]
    s2, s3 = s * s, s * s * s
    est = (
        (2 * s3 - 3 * s2 + 1) * x0
        + (s3 - 2 * s2 + s) * h * dd0
        + (3 * s2 - 2 * s3) * x1
        + (s3 - s2) * h * dd1
    )
    keep = np.abs(est) >= (1.0 - CANDIDATE_MARGIN) * at_samples[rows]
    rows, s, dd0, dd1 = rows[keep], s[keep], dd0[keep], dd1[keep]
    if rows.size == 0:
        return out
    e0, a0, a1, cr = e0[keep], a0[keep], a1[keep], cr[keep]
    sub = f.take(rows)
    g = gain[rows]
    best = np.zeros(rows.size)
    for _ in range(2):
        e, a_s = _state_within(sub, e0, a0, a1, s)
        best = np.maximum(best, np.abs(2.0 * (cr * e).real))
        slope = 2.0 * (cr * sub.lam * e).real + g * a_s
        with np.errstate(divide="ignore", invalid="ignore"):
            s = _unit(s - slope / (dd1 - dd0))
    np.maximum.at(out, rows, best)
    return out


def _unit(s: FloatArray) -> FloatArray:
    """``s`` clipped to [0, 1], NaN to 0 (``clip(nan_to_num(s), 0, 1)``, cheaper)."""
    return np.fmin(np.fmax(s, 0.0), 1.0)


def _after_record(
    eta_end: ComplexArray, lam: ComplexArray, c: ComplexArray
) -> FloatArray:
    """Exact largest ``|x|`` of the free vibration after the record's end.

    After the last sample (zero: the caller pads a record that ends
    elsewhere with one) the ground is at rest (``a_g = 0``) and
    ``x(t) = 2 Re(c eta_N e^{lambda t})``: a decaying cosine whose
    successive extrema, a half damped period apart, fall by
    ``e^{-zeta omega pi / omega_d}`` each and between which ``x`` is
    monotonic. So its largest ``|x|`` for ``t >= 0`` is at ``t = 0`` (the
    last sample) or at its first extremum, where
    ``x' = 2 Re(c lambda eta_N e^{lambda t}) = 0``:
    ``omega_d t1 = (pi / 2 - arg(c lambda eta_N)) mod pi``.
    """
    g = c * lam * eta_end
    t1 = np.mod(0.5 * np.pi - np.angle(g), np.pi) / lam.imag
    return np.abs(2.0 * (c * eta_end * np.exp(lam * t1)).real)
