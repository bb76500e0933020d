"""Array helpers of the physics: NaN-free arithmetic with infinities, checked inputs.

An undamped response at an exact natural frequency is unbounded; it is
carried as a complex infinity (never NaN), with ``0 * inf = 0`` (an input of
zero gives a response of zero). These functions are used only where
infinities can occur, so the fast paths stay plain numpy.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.floating[Any]]
ComplexArray = NDArray[np.complexfloating[Any, Any]]


def complex_inf(direction: ArrayLike) -> ComplexArray:
    """Complex infinity pointing along ``direction`` (+inf where it is 0)."""
    d = np.asarray(direction, dtype=complex)
    re = np.where(d.real > 0, np.inf, np.where(d.real < 0, -np.inf, 0.0))
    im = np.where(d.imag > 0, np.inf, np.where(d.imag < 0, -np.inf, 0.0))
    re = np.where((d.real == 0) & (d.imag == 0), np.inf, re)
    out = np.empty(d.shape, dtype=complex)
    out.real = re
    out.imag = im
    return out


def sorted_unique(x: ArrayLike) -> FloatArray:
    """``np.unique`` of a real 1-D array, sorted (no nan in ``x``).

    np.unique's first call imports numpy.ma (~10-15 ms of a CLI's start-up).
    """
    v = np.sort(np.asarray(x, dtype=float).ravel())
    return v[np.concatenate([[True], v[1:] != v[:-1]])] if v.size else v


def direction(x: ComplexArray) -> ComplexArray:
    """``x`` where finite, else the signs of its infinite parts."""
    inf_re, inf_im = np.isinf(x.real), np.isinf(x.imag)
    re = np.where(inf_re, np.sign(x.real), np.where(inf_im, 0.0, x.real))
    im = np.where(inf_im, np.sign(x.imag), np.where(inf_re, 0.0, x.imag))
    return re + 1j * im


def safe_mul(a: ArrayLike, b: ArrayLike) -> ComplexArray:
    """Elementwise product with ``0 * inf = 0`` and directed infinities."""
    a = np.asarray(a, dtype=complex)
    b = np.asarray(b, dtype=complex)
    with np.errstate(all="ignore"):
        p = a * b
        # the usual case: a finite product had no infinity (inf * x is inf,
        # inf * 0 nan) and no nan in it, so one pass over p decides
        if np.isfinite(p).all():
            return p
    zero = (a == 0) | (b == 0)
    inf = ~(np.isfinite(a) & np.isfinite(b)) & ~zero
    if np.any(inf):
        p = np.where(inf, complex_inf(direction(a) * direction(b)), p)
    return np.where(zero, 0j, p)


def safe_div(a: ArrayLike, b: ArrayLike) -> ComplexArray:
    """Elementwise ``a / b`` with ``x / 0 = inf`` (directed), ``0 / 0 = 0``."""
    a = np.asarray(a, dtype=complex)
    b = np.asarray(b, dtype=complex)
    a_inf, b_inf = ~np.isfinite(a), ~np.isfinite(b)
    with np.errstate(all="ignore"):
        q = a / np.where(b == 0, 1.0, b)
        q = np.where(a_inf & ~b_inf & (b != 0), complex_inf(direction(a) / b), q)
        q = np.where(b_inf & ~a_inf, 0j, q)
        q = np.where(b_inf & a_inf, complex_inf(direction(a) / direction(b)), q)
    q = np.where((b == 0) & (a != 0), complex_inf(direction(a)), q)
    return np.where(a == 0, 0j, q)


def safe_sum(p: ComplexArray, axis: int) -> ComplexArray:
    """Sum where infinities add by direction; opposite ones give +inf."""
    inf = ~np.isfinite(p)
    total = np.sum(np.where(inf, 0j, p), axis=axis)
    if not np.any(inf):
        return total
    where = np.sum(np.where(inf, direction(p), 0j), axis=axis)
    return np.where(np.any(inf, axis=axis), complex_inf(where), total)


def safe_matmul(a: ArrayLike, b: ArrayLike) -> ComplexArray:
    """Multiply small 2-D arrays without nan from ``0 * inf``."""
    a = np.asarray(a, dtype=complex)
    b = np.asarray(b, dtype=complex)
    return safe_sum(safe_mul(a[:, :, None], b[None, :, :]), axis=1)


def safe_matvec(a: ArrayLike, x: ArrayLike) -> ComplexArray:
    """Multiply a 2-D ``a`` by a 1-D ``x`` without nan from ``0 * inf``."""
    return safe_matmul(a, np.asarray(x, dtype=complex)[:, None])[:, 0]


def as_omega(omega: ArrayLike) -> tuple[FloatArray, bool]:
    """Validate angular frequencies; returns a 1-D array and a scalar flag."""
    w = np.asarray(omega, dtype=float)
    if w.ndim > 1:
        raise ValueError("omega must be a scalar or a 1-D array [rad/s]")
    if not np.all(np.isfinite(w)):
        raise ValueError("omega must be finite [rad/s]")
    return np.atleast_1d(w), w.ndim == 0


def as_input(value: ArrayLike | None, n_freq: int, name: str) -> ComplexArray:
    """Validate a (6,) or (n_freq, 6) input; returns shape (1 or n_freq, 6)."""
    if value is None:
        return np.zeros((1, 6), dtype=complex)
    v = np.asarray(value, dtype=complex)
    if v.shape == (6,):
        v = v[None, :]
    if v.ndim != 2 or v.shape[1] != 6 or v.shape[0] not in (1, n_freq):
        raise ValueError(f"{name} must have shape (6,) or (n_freq, 6)")
    if v.shape[0] > 1 and v.strides[0] == 0:  # one row broadcast to every frequency
        v = v[:1]
    if np.any(np.isnan(v)):
        raise ValueError(f"{name} contains nan")
    return v
