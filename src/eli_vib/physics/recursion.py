"""First-order linear recursions at numpy speed, exactly as a first-order lfilter.

``y[k] = b0 x[k] + b1 x[k-1] + mu y[k-1]`` is the first-order linear filter
that :func:`scipy.signal.lfilter` runs with ``b = [b0, b1]``, ``a = [1, -mu]``.
Importing ``scipy.signal`` costs about half a second, more than a whole
``eli-vib simulate`` run, so the time-domain commands use this instead: the
recursion is the sum ``y[k] = sum_j mu^(k-j) w[j]``, evaluated per block as
``mu^k cumsum(mu^-j w[j])`` with blocks short enough that ``|mu|^-j`` never
overflows (the relative error stays that of a cumulative sum), and, for a
strongly decaying ``mu``, as a short convolution whose neglected tail is below
round-off. There is no Python loop over samples.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from eli_vib.physics.arrays import ComplexArray

MAX_GROWTH = 600.0
"""Largest ``-ln|mu|`` x block length: ``|mu|^-j`` stays below e^600."""
BLOCK = 256
"""Longest block: the phase of ``mu^j`` and the cumulative sum then keep about
1e-14 of relative accuracy."""
FIR_TERMS = 64
"""At most this many terms of the convolution for a strongly decaying pole."""
TAIL = 1e-18
"""A convolution stops where ``|mu|^m`` (relative weight of older samples) is
below this: far below double-precision round-off."""


def first_order_filter(
    b0: complex, b1: complex, mu: complex, x: ArrayLike, zi: complex = 0.0
) -> tuple[ComplexArray, complex]:
    """``y[k] = b0 x[k] + b1 x[k-1] + mu y[k-1]`` with the state of lfilter.

    Parameters
    ----------
    b0, b1 : complex
        Numerator coefficients (``b`` of lfilter).
    mu : complex
        The pole (``a = [1, -mu]``), ``|mu| <= 1``.
    x : array_like, shape (n,)
        Input samples.
    zi : complex
        Initial state, as lfilter's ``zi[0]``: ``y[0] = b0 x[0] + zi``.

    Returns
    -------
    y : ndarray, shape (n,), complex
        Output samples.
    zf : complex
        Final state (lfilter's ``zf[0]``): ``b1 x[n-1] + mu y[n-1]``.
    """
    xs = np.asarray(x, dtype=complex).ravel()
    n = xs.size
    if n == 0:
        return np.zeros(0, dtype=complex), complex(zi)
    w = b0 * xs
    w[1:] += b1 * xs[:-1]
    w[0] += zi
    y = _scan(complex(mu), w)
    return y, complex(b1 * xs[-1] + mu * y[-1])


def _scan(mu: complex, w: ComplexArray) -> ComplexArray:
    """``y[k] = w[k] + mu y[k-1]``, ``y[-1] = 0``."""
    n = w.size
    size = abs(mu)
    if size == 0.0:
        return w.copy()
    decay = -math.log(size) if size < 1.0 else 0.0
    if decay > 0 and MAX_GROWTH / decay < FIR_TERMS:
        return _convolution(mu, w, decay)
    block = (
        min(n, BLOCK) if decay == 0 else max(1, min(n, BLOCK, int(MAX_GROWTH / decay)))
    )
    j = np.arange(block)
    log_mu = np.log(complex(mu))
    power = np.exp(j * log_mu)  # mu^j
    inverse = np.exp(-j * log_mu)  # mu^-j
    y = np.empty(n, dtype=complex)
    carry = 0.0 + 0.0j  # y just before the block
    for start in range(0, n, block):
        m = min(block, n - start)
        seg = w[start : start + m]
        total = np.cumsum(seg * inverse[:m])
        # y[start + k] = mu^k (mu carry + sum_{i<=k} mu^-i w[start + i])
        y[start : start + m] = power[:m] * (total + mu * carry)
        carry = y[start + m - 1]
    return y


def _convolution(mu: complex, w: ComplexArray, decay: float) -> ComplexArray:
    """The scan of a strongly decaying pole as a truncated convolution."""
    terms = max(1, min(FIR_TERMS, math.ceil(-math.log(TAIL) / decay)))
    y = w.copy()
    factor = 1.0 + 0.0j
    for m in range(1, terms):
        factor *= mu
        y[m:] += factor * w[:-m]
    return y


def scan_rows(
    mu: ArrayLike, w: ArrayLike, out: ComplexArray | None = None
) -> ComplexArray:
    """``y[r, k] = w[r, k] + mu[r] y[r, k-1]`` (``y[r, -1] = 0``) for every row.

    The block scan of :func:`first_order_filter` run on all rows at once
    (a few numpy operations per block of :data:`BLOCK` samples, not per
    row); rows whose pole decays too fast for a full block go one at a time
    through the same 1-D scan (a truncated convolution there).

    Parameters
    ----------
    mu : array_like, shape (n_rows,)
        Poles, ``|mu| <= 1``.
    w : array_like, shape (n_rows, n)
        Inputs of each row.
    out : ndarray, shape (n_rows, n), complex, optional
        Where to write ``y``; may be ``w`` itself (each block is read before
        it is written).

    Returns
    -------
    y : ndarray, shape (n_rows, n), complex
    """
    poles = np.asarray(mu, dtype=complex).ravel()
    ws = np.asarray(w, dtype=complex)
    rows, n = ws.shape
    y = np.empty((rows, n), dtype=complex) if out is None else out
    if n == 0 or rows == 0:
        return y
    size = np.abs(poles)
    with np.errstate(divide="ignore"):
        decay = np.where(size < 1.0, -np.log(np.where(size > 0, size, 1e-300)), 0.0)
    block = min(n, BLOCK)
    full = decay * block <= MAX_GROWTH
    if not np.all(full):
        for r in np.flatnonzero(~full):
            y[r] = _scan(complex(poles[r]), ws[r])
        if np.any(full):
            idx = np.flatnonzero(full)
            y[idx] = scan_rows(poles[idx], ws[idx])
        return y
    log_mu = np.log(poles)[:, None]
    j = np.arange(block)
    power = np.exp(log_mu * j)  # mu^j
    inverse = np.exp(-log_mu * j)  # mu^-j
    carry = np.zeros(rows, dtype=complex)  # y just before the block
    tmp = np.empty((rows, block), dtype=complex)
    for start in range(0, n, block):
        m = min(block, n - start)
        t = tmp[:, :m]
        np.multiply(ws[:, start : start + m], inverse[:, :m], out=t)
        np.cumsum(t, axis=1, out=t)
        t += (poles * carry)[:, None]
        # y[start + k] = mu^k (mu carry + sum_{i<=k} mu^-i w[start + i])
        np.multiply(power[:, :m], t, out=y[:, start : start + m])
        carry = y[:, start + m - 1].copy()
    return y


def first_order_rows(
    b0: ArrayLike, b1: ArrayLike, mu: ArrayLike, x: ArrayLike, zi: ArrayLike
) -> tuple[ComplexArray, ComplexArray]:
    """:func:`first_order_filter` of every row at once (its own coefficients).

    Parameters
    ----------
    b0, b1, mu, zi : array_like, shape (n_rows,)
        Coefficients, poles (``|mu| <= 1``) and initial states of each row.
    x : array_like, shape (n_rows, n)
        Input samples of each row.

    Returns
    -------
    y : ndarray, shape (n_rows, n), complex
    zf : ndarray, shape (n_rows,), complex
        Final states ``b1 x[n-1] + mu y[n-1]``.
    """
    xs = np.asarray(x, dtype=complex)
    c0 = np.asarray(b0, dtype=complex)[:, None]
    c1 = np.asarray(b1, dtype=complex)
    poles = np.asarray(mu, dtype=complex)
    state = np.asarray(zi, dtype=complex)
    if xs.shape[1] == 0:
        return np.zeros(xs.shape, dtype=complex), state.copy()
    w = c0 * xs
    w[:, 1:] += c1[:, None] * xs[:, :-1]
    w[:, 0] += state
    y = scan_rows(poles, w, out=w)
    return y, c1 * xs[:, -1] + poles * y[:, -1]
