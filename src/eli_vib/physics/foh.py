"""The exact first-order-hold map of damped oscillators and its continuous peaks.

The machinery of :mod:`eli_vib.physics.sdof` (whose notes give the equations
(1)-(3) cited here): the weights of Eq. (3), the oscillators' filters, their
whole histories in blocks (:func:`modal_histories`, for
:func:`eli_vib.physics.sdof.sdof_response`), the extrema between two samples
(:func:`extrema_within`: the exact map over part of a step) and the free
vibration after the record (:func:`after_record`, closed form). The peaks of
a response spectrum are read by :mod:`eli_vib.physics.foh_blocks`, which
steps only the blocks of the record that may hold them.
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
    """``u, u', u'' + a_g`` (3, *eta.shape) from ``eta``, Eq. (2).

    ``lam`` broadcasts against ``eta``: ``lam[:, None]`` for ``eta`` of
    shape (n_rows, n), ``lam`` itself for (n, n_rows).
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
    np.multiply(2.0 * lam.real, er, out=v)
    v -= (2.0 * lam.imag) * ei
    np.multiply(2.0 * lam.real, v, out=a)
    a -= (np.abs(lam) ** 2) * u
    return out


def refined(acc: FloatArray, m: int) -> FloatArray:
    """The piecewise-linear record at ``m`` sub-steps per step (same input)."""
    if m == 1:
        return acc
    s = np.arange(m) / m
    fine = (acc[:-1, None] + np.diff(acc)[:, None] * s).ravel()
    return np.append(fine, acc[-1])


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


def extrema_within(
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
    (``ends``: ``x_0, x_1, x'_0, x'_1``) change sign in ``x'``, so ``x`` has
    an extremum inside. The place is the secant root of ``x'``; a cubic
    Hermite estimate of ``x`` there skips extrema below
    :data:`CANDIDATE_MARGIN` of the samples' peak (``at_samples``); the
    others take two Newton steps on ``x' = 0`` (the step's secant of ``x'``
    for ``x''``), ``x`` evaluated by the exact map at each
    (:func:`_state_within`; ``cr`` = ``lambda^q`` of the rows, ``gain``
    ``2 Re(lambda^q beta)`` per filter row). So each value is the exact
    response at some instant: never above the true peak, and below it by
    about ``x'(s)^2 / (2 |x''|)`` after the Newton steps (second order in
    the remaining error of the place: below 1e-5 of the peak at 10 steps
    per period, ``sdof.STEPS_PER_PERIOD``).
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


def after_record(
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
