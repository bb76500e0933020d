"""The spectrum kernel against the implementation before it was made fast (issue 15).

``peaks_of_pairs`` was made faster (the states at the ends of blocks of
samples by one matrix product, only the blocks that a rigorous bound lets
hold a peak stepped, at their sub-steps; no arrays of histories); its
results must be those of the code before to 1e-9 relative. That code is
kept below, verbatim (``physics/foh.py`` and the loop of
``sdof.peaks_of_pairs`` as of commit d6362b8: every oscillator stepped
whole at its sub-steps), as the reference; ``benchmarks/bench_spectrum.py``
times it against today's. Below the reference, the tests of the blocks:
skipping changes no peak, the bound holds between samples, the block
states are the histories' states.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest

from eli_vib.config.records import read_record
from eli_vib.physics import foh, foh_blocks, sdof
from eli_vib.physics.arrays import ComplexArray
from eli_vib.physics.recursion import MAX_GROWTH, scan_rows

FloatArray = npt.NDArray[np.float64]

DATA = Path(__file__).resolve().parent / "data"

# --- the reference: the kernel before (verbatim) -----------------------------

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
    # Series: psi_1 = sum z^n / (n+2)!, psi_0 = sum (n+1) z^n / (n+2)!.
    psi0_s = np.zeros_like(zs)
    psi1_s = np.zeros_like(zs)
    power = np.ones_like(zs)
    for n in range(_SERIES_TERMS):
        c = 1.0 / math.factorial(n + 2)
        psi1_s += c * power
        psi0_s += (n + 1) * c * power
        power = power * zs
    psi0[small], psi1[small] = psi0_s, psi1_s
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
    j = np.arange(block)
    power = np.exp(log_mu * j)  # mu^j
    inverse = np.exp(-log_mu * j)  # mu^-j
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
        np.cumsum(t, axis=1, out=t)
        t += (f.pole * carry)[:, None]
        np.multiply(power[:, :m], t, out=y[:, s : s + m])
        carry = y[:, s + m - 1]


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


def row_peaks(acc: FloatArray, f: Filters, between: bool, after: bool) -> FloatArray:
    """The three peaks (n_rows, 3) of oscillators stepped at ``f``'s step."""
    eta = modal_histories(acc, f)
    lam = f.lam
    powers = [np.ones_like(lam), lam, lam * lam]
    out = np.empty((lam.size, 3))
    with np.errstate(over="ignore", invalid="ignore"):
        xs, peaks, nears = _histories_and_peaks(eta, lam)
        for q in range(3):
            peak, near = peaks[q], nears[q]
            if between and acc.size > 1:
                found = _between_samples(acc, f, eta, xs, q, peak, near)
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
) -> tuple[list[FloatArray], FloatArray, list[tuple[np.ndarray, np.ndarray]]]:
    """:func:`histories` and, for each, :func:`_sample_peaks`, a few rows at a time.

    Returns ``X_0, X_1, X_2`` (each (n_rows, n)), their peaks (3, n_rows) and
    near samples (rows, sample index, in row then sample order): each row's
    values are those of the whole-array calls, the rows' histories read back
    for their peaks while still in cache.
    """
    rows, n = eta.shape
    xs = np.empty((3, rows, n))
    peaks = np.empty((3, rows))
    parts: list[list[tuple[np.ndarray, np.ndarray]]] = [[], [], []]
    step = max(1, SUB_ELEMENTS // max(1, n))
    for r0 in range(0, rows, step):
        r1 = min(rows, r0 + step)
        histories(eta[r0:r1], lam[r0:r1], out=xs[:, r0:r1])
        for q in range(3):
            peaks[q, r0:r1], (r, k) = _sample_peaks(xs[q, r0:r1], CANDIDATE_FLOOR)
            parts[q].append((r + r0, k))
    nears = [
        (np.concatenate([r for r, _ in p]), np.concatenate([k for _, k in p]))
        for p in parts
    ]
    return list(xs), peaks, nears


def _sample_peaks(
    x: FloatArray, fraction: float
) -> tuple[FloatArray, tuple[np.ndarray, np.ndarray]]:
    """Largest ``|x|`` of each row, and the samples above ``fraction`` of it.

    Returns
    -------
    peak : ndarray, shape (n_rows,)
    (rows, k) : ndarray of int
        Row and sample index of each sample with ``|x| >= fraction * peak``.
    """
    rows, n = x.shape
    size = np.abs(x)
    peak = size.max(axis=1)
    # the few set flags found eight at a time (a word of eight booleans)
    words = np.zeros(-(-size.size // 8) * 8, dtype=bool)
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
    xs: list[FloatArray],
    q: int,
    at_samples: FloatArray,
    near: tuple[np.ndarray, np.ndarray],
) -> FloatArray:
    """Largest ``|x|`` at the extrema of ``x = 2 Re(lambda^q eta)`` between samples.

    ``xs`` holds ``X_0, X_1, X_2`` (``u, u', u'' + a_g``). The derivative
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
    x = xs[q]
    out = np.zeros(len(f.lam))
    n = x.shape[1]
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

    def slope_at(j: np.ndarray) -> FloatArray:
        if q < 2:
            nxt = xs[q + 1][rows, j]
        else:  # X_3 = -2 zeta omega X_2 - omega^2 X_1
            lr = lam[rows]
            nxt = 2.0 * lr.real * xs[2][rows, j] - np.abs(lr) ** 2 * xs[1][rows, j]
        return np.asarray(nxt + gain[rows] * acc[j])

    dd0, dd1 = slope_at(k), slope_at(k + 1)
    cross = np.signbit(dd0) != np.signbit(dd1)
    rows, k, dd0, dd1 = rows[cross], k[cross], dd0[cross], dd1[cross]
    if rows.size == 0:
        return out
    x0, x1 = x[rows, k], x[rows, k + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = _unit(dd0 / (dd0 - dd1))
    h = f.h[rows]
    # cubic Hermite estimate of x at s, to skip extrema below the peak
    s2, s3 = s * s, s * s * s
    est = (
        (2 * s3 - 3 * s2 + 1) * x0
        + (s3 - 2 * s2 + s) * h * dd0
        + (3 * s2 - 2 * s3) * x1
        + (s3 - s2) * h * dd1
    )
    keep = np.abs(est) >= (1.0 - CANDIDATE_MARGIN) * at_samples[rows]
    rows, k, s, dd0, dd1 = rows[keep], k[keep], s[keep], dd0[keep], dd1[keep]
    if rows.size == 0:
        return out
    sub = f.take(rows)
    cr, g = c[rows], gain[rows]
    a0, a1 = acc[k], acc[k + 1]
    best = np.zeros(rows.size)
    for _ in range(2):
        e, a_s = _state_within(sub, eta[rows, k], a0, a1, s)
        best = np.maximum(best, np.abs(2.0 * (cr * e).real))
        slope = 2.0 * (cr * sub.lam * e).real + g * a_s
        # Newton on x' = 0, with the step's secant of x' for x''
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


def reference_peaks_of_pairs(
    acc,
    dt_s,
    period_s,
    zeta,
    *,
    sub_step=True,
    between_samples=True,
    free_vibration=True,
    steps_per_period=10,
):
    """The loop of ``sdof.peaks_of_pairs`` before (d6362b8), verbatim."""
    rigid = period_s == 0
    omega = 2.0 * np.pi / np.where(rigid, 1.0, period_s)
    m_all = (
        sdof.substeps(period_s, dt_s, steps_per_period)
        if sub_step
        else np.ones(len(period_s), np.intp)
    )
    peaks = np.zeros((len(period_s), 3))
    peaks[rigid, 2] = np.max(np.abs(acc))
    if free_vibration and acc[-1] != 0.0:
        acc = np.append(acc, 0.0)
    with np.errstate(all="ignore"):
        for m in sorted(set(m_all[~rigid].tolist())):
            fine = sdof.refine(acc, int(m))
            group = np.flatnonzero((m_all == m) & ~rigid)
            step = max(1, sdof.CHUNK_ELEMENTS // len(fine))
            for c0 in range(0, group.size, step):
                rows = group[c0 : c0 + step]
                f = filters(omega[rows], zeta[rows], dt_s / m)
                peaks[rows] = row_peaks(fine, f, between_samples, free_vibration)
    return peaks


# --- the tests ------------------------------------------------------------------


def _record(name: str) -> tuple[np.ndarray, float]:
    rec = read_record(DATA / name)
    return rec.acceleration_m_s2, rec.dt_s


def _pairs(periods, dampings):
    periods, dampings = np.asarray(periods, float), np.asarray(dampings, float)
    return np.tile(periods, dampings.size), np.repeat(dampings, periods.size)


def _agree(acc, dt, period, zeta, **options):
    """Today's peaks against the reference's, each of the three, to 1e-9."""
    got = sdof.peaks_of_pairs(acc, dt, period, zeta, **options)
    want = reference_peaks_of_pairs(acc, dt, period, zeta, **options)
    assert got.shape == want.shape == (period.size, 3)
    # both are the exact first-order-hold map and the same search between
    # (sub-)samples; they differ by the round-off of the block sums (about
    # 1e-13 seen), far inside the 1e-9 the speed-up is held to
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=0.0)
    return got


def test_el_centro_issue_grid_agrees_with_the_reference():
    # the grid of issue 15's speed target: 200 log-spaced periods 0.02-10 s
    # (52 of them sub-stepped at dt = 0.01 s) x 3 dampings, the whole record
    acc, dt = _record("RSN6_IMPVALL.I_I-ELC180-hor1.AT2")
    period, zeta = _pairs(np.geomspace(0.02, 10.0, 200), [0.02, 0.05, 0.10])
    got = _agree(acc, dt, period, zeta)
    assert np.all(got > 0)  # every oscillator moves (the test reads something)


def test_vertical_record_wide_grid_agrees_with_the_reference():
    # periods down to the rigid limit (MAX_SUBSTEPS sub-steps and below),
    # up past the record's length, undamped to heavily damped
    acc, dt = _record("RSN6_IMPVALL.I_I-ELC-UP.AT2")
    period, zeta = _pairs(
        [0.0, 0.003, 0.006, 0.011, 0.019, 0.027, 0.05, 0.3, 1.0, 4.0, 60.0],
        [0.0, 0.02, 0.3, 0.9],
    )
    got = _agree(acc, dt, period, zeta)
    assert np.all(got[period == 0.0, :2] == 0.0)  # rigid: no relative motion


@pytest.mark.parametrize("n", [1, 2, 7, 300, 1001])
def test_random_records_agree_with_the_reference(n):
    # records that end away from zero (the padded last step), of a few
    # samples, and of lengths not a multiple of the block
    rng = np.random.default_rng(n)
    acc = rng.standard_normal(n) * 2.0
    period, zeta = _pairs([0.004, 0.013, 0.03, 0.09, 0.4, 2.0], [0.0, 0.05, 0.5])
    _agree(acc, 0.005, period, zeta)


@pytest.mark.parametrize("sample", [0.0, 0.3])
def test_a_record_of_one_sample_agrees_with_the_reference(sample):
    # no step at all (the ground at rest after it, or no free vibration):
    # the sub-stepped periods too (0.005 and 0.05 s at 0.01 s)
    period, zeta = _pairs([0.0, 0.005, 0.05, 0.5], [0.0, 0.05])
    for free in (True, False):
        got = _agree(np.array([sample]), 0.01, period, zeta, free_vibration=free)
        assert np.all(np.isfinite(got))


@pytest.mark.parametrize(
    "options",
    [
        {"between_samples": False},
        {"free_vibration": False},
        {"sub_step": False},
        {"steps_per_period": 25},
    ],
)
def test_each_option_agrees_with_the_reference(options):
    # the sub-stepped rows read at the record's step (foh.row_peaks' sub)
    # with each part of the peak off, and more sub-steps per period
    acc, dt = _record("RSN6_IMPVALL.I_I-ELC180-hor1.AT2")
    period, zeta = _pairs(np.geomspace(0.02, 1.0, 25), [0.02, 0.2])
    _agree(acc[:3000], dt, period, zeta, **options)


def _every_block(acc, f, states, ends, length, low):
    # the bound never skips: every block of every row is stepped
    return np.ones((states.shape[0] - 1, f.lam.size), dtype=bool)


@pytest.mark.parametrize(
    ("name", "n"),
    [("RSN6_IMPVALL.I_I-ELC180-hor1.AT2", None), ("RSN6_IMPVALL.I_I-ELC-UP.AT2", 2999)],
)
def test_skipped_blocks_change_no_peak(monkeypatch, name, n):
    # every block stepped against only those the bound lets through: the
    # same samples, the same search between them (the skipped blocks hold
    # no value above the peak), on periods of each number of sub-steps
    acc, dt = _record(name)
    acc = acc[:n]
    period, zeta = _pairs(np.geomspace(0.007, 20.0, 40), [0.0, 0.05, 0.3])
    skipped = sdof.peaks_of_pairs(acc, dt, period, zeta)
    monkeypatch.setattr(foh_blocks, "reaching_blocks", _every_block)
    every = sdof.peaks_of_pairs(acc, dt, period, zeta)
    # the same arithmetic on the same blocks; only the set of steps searched
    # between samples differs (1e-12: round-off, none seen)
    np.testing.assert_allclose(skipped, every, rtol=1e-12, atol=0.0)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_records_skip_no_peak(monkeypatch, seed):
    # white noise, a decaying burst, a record of steps: lengths that are not
    # a multiple of any block, with and without the free vibration
    rng = np.random.default_rng(seed)
    n = [1237, 501, 3001][seed]
    acc = rng.standard_normal(n) * np.exp(-np.arange(n) / [1e9, 100.0, 700.0][seed])
    if seed == 2:
        acc = np.repeat(rng.standard_normal(n // 10 + 1), 10)[:n]
    period, zeta = _pairs([0.003, 0.011, 0.024, 0.06, 0.2, 1.3, 9.0], [0.0, 0.1, 0.7])
    for free in (True, False):
        skipped = sdof.peaks_of_pairs(acc, 0.005, period, zeta, free_vibration=free)
        with monkeypatch.context() as patch:
            patch.setattr(foh_blocks, "reaching_blocks", _every_block)
            every = sdof.peaks_of_pairs(acc, 0.005, period, zeta, free_vibration=free)
        np.testing.assert_allclose(skipped, every, rtol=1e-12, atol=0.0)


def _assert_bound_holds(acc, dt, period, zeta, fractions):
    """Every block whose response reaches a level is chosen for that level.

    The response sampled 24 times per record step (the record refined and
    stepped whole, the code before) stands for the continuous one between
    the samples. Rows in the given order and with the longest periods first
    (the order ``block_peaks`` uses: there the slow rows' bounds apply too).
    """
    fine = 24
    for order in (np.arange(period.size), np.argsort(-period, kind="stable")):
        p, z = period[order], zeta[order]
        f = foh.filters(2 * np.pi / p, z, dt)
        f_fine = foh.filters(2 * np.pi / p, z, dt / fine)
        x = foh.histories(
            foh.modal_histories(foh.refined(acc, fine), f_fine), f_fine.lam[:, None]
        )
        x = np.abs(x)  # (3, rows, samples)
        peak = x.max(axis=2)
        for length in (4, 16):
            states = foh_blocks.block_states(acc, f, length)
            ends = np.abs(foh.histories(states, f.lam))
            starts = np.arange(0, acc.size - 1, length)
            stops = np.minimum(starts + length, acc.size - 1)
            # largest |x_q| of each block, both ends included (3, blocks, rows)
            inside = np.stack(
                [
                    x[:, :, a * fine : b * fine + 1].max(axis=2)
                    for a, b in zip(starts, stops, strict=True)
                ],
                axis=1,
            )
            for fraction in fractions:
                low = fraction * peak
                chosen = foh_blocks.reaching_blocks(acc, f, states, ends, length, low)
                for q in range(3):
                    must = inside[q] >= low[q] * (1.0 + 1e-12)
                    assert np.all(chosen[must])


@pytest.mark.parametrize("seed", [3, 4])
def test_the_block_bound_holds_between_samples(seed):
    # the strong part of El Centro, scaled: slow and fast rows, undamped to
    # heavily damped
    rng = np.random.default_rng(seed)
    acc, dt = _record("RSN6_IMPVALL.I_I-ELC180-hor1.AT2")
    acc = acc[: 800 + 37 * seed] * rng.uniform(0.5, 2.0)
    acc = np.append(acc, 0.0)
    period = np.array([0.025, 0.05, 0.12, 0.5, 2.0, 8.0, 0.05, 0.5, 0.3])
    zeta = np.array([0.0, 0.02, 0.05, 0.1, 0.2, 0.02, 0.9, 0.6, 0.3])
    _assert_bound_holds(acc, dt, period, zeta, (0.1, 0.5, 0.9, 1.0))


@pytest.mark.parametrize("shape", ["pulse", "step"])
def test_the_block_bound_holds_in_free_and_forced_decay(shape):
    # a pulse, then the free vibration (the state decays within a block:
    # the bound from both ends must allow for the decay); and a step held
    # (a constant input, no variation): down to 1e-3 of the peak
    acc = np.zeros(400)
    if shape == "pulse":
        acc[3:6] = [1.0, -2.0, 0.5]
    else:
        acc[3:] = 1.5
    period = np.array([0.04, 0.1, 0.3, 1.0, 0.1, 0.3, 0.05])
    zeta = np.array([0.02, 0.3, 0.7, 0.5, 0.9, 0.05, 0.0])
    _assert_bound_holds(acc, 0.01, period, zeta, (1e-3, 0.01, 0.1, 0.5, 1.0))


@pytest.mark.parametrize("n", [2, 5, 18, 1001, None])
def test_block_states_are_the_states_at_the_blocks_ends(n):
    # the states at samples 0, L, 2L, ... and at the last sample: records of
    # one block, of a few (fewer than a group of the two-level scan), and of
    # many groups and a remainder, heavy damping (a pole ^ L near 0) too
    acc, dt = _record("RSN6_IMPVALL.I_I-ELC180-hor1.AT2")
    acc = acc[:n]
    period = np.array([0.005, 0.03, 0.3, 3.0, 0.01])
    f = foh.filters(2 * np.pi / period, np.array([0.0, 0.05, 0.2, 0.02, 0.99]), dt)
    eta = foh.modal_histories(acc, f)
    for length in (4, 7, 16):
        states = foh_blocks.block_states(acc, f, length)
        at = np.append(np.arange(0, acc.size - 1, length), acc.size - 1)
        # two summations of the same map: round-off (1e-14 of the peak seen)
        scale = np.abs(eta).max(axis=1)
        assert np.all(np.abs(states - eta[:, at].T) <= 1e-12 * scale)


def test_few_blocks_are_stepped(monkeypatch):
    # the point of the bound: of the issue's grid on El Centro, a few per
    # cent of the (sub-)samples are stepped (about 5 % seen)
    acc, dt = _record("RSN6_IMPVALL.I_I-ELC180-hor1.AT2")
    period, zeta = _pairs(np.geomspace(0.02, 10.0, 200), [0.02, 0.05, 0.10])
    stepped = []
    maxima = foh_blocks._Run.maxima

    def counted(self, b, r):
        stepped.append(r.size * self.width)
        return maxima(self, b, r)

    monkeypatch.setattr(foh_blocks._Run, "maxima", counted)
    sdof.peaks_of_pairs(acc, dt, period, zeta)
    whole = (acc.size * sdof.substeps(period, dt)).sum()
    assert 0 < sum(stepped) < 0.1 * whole
