"""Response-spectrum peaks by blocks: only the blocks that may hold a peak are stepped.

The exact first-order-hold map of Eq. (3) (:mod:`eli_vib.physics.sdof`) over a
block of ``L`` record steps is linear in the block's samples:
``eta_{s+L} = mu^L eta_s + sum_i c_i a_{s+i}``. So the states at the ends of
all blocks of all oscillators are one matrix product of the record's windows
and the weights ``c_i`` (BLAS) and a short scan over the block ends
(:func:`block_states`). From a block's end states and its input, a rigorous
bound on ``|x_q|`` (``u, u', u'' + a_g``) over the whole block, between
samples too (:func:`reaching_blocks`), tells which blocks may hold a peak: only
those are stepped, at the oscillator's (sub-)step, from their start state,
and read at their (sub-)samples, between them (the search of
:func:`eli_vib.physics.foh.extrema_within`) and, after the record, in
closed form. A block skipped is one whose every value lies below a value
read elsewhere, so the peaks are those of stepping the whole record.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import numpy.typing as npt

from eli_vib.physics.arrays import ComplexArray
from eli_vib.physics.foh import (
    CANDIDATE_FLOOR,
    Filters,
    after_record,
    extrema_within,
    filters,
    histories,
)

FloatArray = npt.NDArray[np.float64]

BLOCK_STEPS = 16
"""Record steps per block of the oscillators read at the record's step:
short enough that the bound is tight (a block a fraction of a period or a
few of them), long enough that the blocks' ends are few [-]."""

MIN_BLOCK_STEPS = 4
"""Fewest record steps per block (:func:`block_steps`) [-]."""


SKIP_MARGIN = 1e-9
"""Relative slack of the bound that skips a block (round-off of the block
states and of the bound itself, about 1e-14) [-]."""

LINE_RADIANS = 4.0
"""Rows whose block spans less than this phase (``omega L h``) are bounded
by the envelope and by the lines from the block's ends too; faster rows
only by ``xi`` (the other two do not choose fewer blocks there) [-]."""

BOUND_ELEMENTS = 1 << 14
"""Blocks x rows whose bounds are computed at a time (in cache) [-]."""

PAIR_ELEMENTS = 1 << 15
"""Blocks x (sub-)samples stepped at a time: their states and histories stay
in a core's cache [-]."""


def block_peaks(
    acc: FloatArray,
    dt: float,
    omega: FloatArray,
    zeta: FloatArray,
    m: int,
    between: bool,
    after: bool,
) -> FloatArray:
    """The three peaks (n_rows, 3) of oscillators read at ``m`` sub-steps per step.

    The values of stepping the record refined to ``m`` sub-steps per step
    (:func:`eli_vib.physics.foh.refined`) whole and reading each history's
    largest ``|x|`` at the sub-samples, between them (``between``) and
    after the record (``after``), computed in the blocks that may hold it:

    1. the states at the blocks' ends (:func:`block_states`), and from them
       a lower bound of each peak: the largest ``|x_q|`` at the blocks'
       ends and at the samples of the blocks on both sides of it;
    2. every other block whose bound (:func:`reaching_blocks`) reaches it
       stepped;
    3. the search between (sub-)samples run on the stepped blocks that hold
       a sample above :data:`eli_vib.physics.foh.CANDIDATE_FLOOR` of the
       peak (the search's own criterion).

    A skipped block holds no value above the lower bound, so no sample peak
    and no extremum between samples that could raise it.
    """
    rows, n = omega.size, acc.size
    out = np.zeros((rows, 3))
    if rows == 0 or n < 2:  # no step: at rest throughout
        return out
    # the longest periods first: the slow rows of reaching_blocks lead
    by_omega = np.argsort(omega, kind="stable")
    omega, zeta = omega[by_omega], zeta[by_omega]
    coarse = filters(omega, zeta, dt)
    fine = coarse if m == 1 else filters(omega, zeta, dt / m)
    length = block_steps(m)
    states = block_states(acc, coarse, length)
    run = _Run(acc, fine, states, length, m)
    # first the blocks on both sides of each row's largest |x_q| at the
    # blocks' ends: their samples raise the lower bound of the peak
    ends = np.abs(histories(states, coarse.lam))
    at = np.argmax(ends, axis=1)  # (3, rows)
    every = np.arange(rows)
    b1 = np.clip(np.concatenate([at - 1, at]).ravel(), 0, run.last)
    r1 = np.tile(every, 6)
    once = np.ones(b1.size, dtype=bool)
    pairs = b1 * rows + r1
    order = np.argsort(pairs, kind="stable")
    once[order[1:]] = pairs[order[1:]] != pairs[order[:-1]]
    b1, r1 = b1[once], r1[once]
    top1 = run.maxima(b1, r1)
    low = np.max(ends, axis=1)
    for q in range(3):
        np.maximum.at(low[q], r1, top1[q])
    chosen = reaching_blocks(acc, coarse, states, ends, length, low)
    chosen[b1, r1] = False
    b2, r2 = np.nonzero(chosen)
    top2 = run.maxima(b2, r2)
    peaks = low  # every sample is below it or read: the samples' peaks
    for q in range(3):
        np.maximum.at(peaks[q], r2, top2[q])
    out[:] = peaks.T
    if between:
        b = np.concatenate([b1, b2])
        r = np.concatenate([r1, r2])
        tops = np.concatenate([top1, top2], axis=1)
        near = np.any(tops >= CANDIDATE_FLOOR * peaks[:, r], axis=0)
        out[:] = np.maximum(out, run.between(b[near], r[near], peaks).T)
    if after:
        lam = fine.lam
        for q, c in enumerate((np.ones_like(lam), lam, lam * lam)):
            out[:, q] = np.maximum(out[:, q], after_record(states[-1], lam, c))
    result = np.empty_like(out)
    result[by_omega] = out
    return result


def block_steps(m: int) -> int:
    """Record steps per block of oscillators read at ``m`` sub-steps per step.

    :data:`BLOCK_STEPS` for the record's step, fewer for short periods (a
    block a few of their periods at most, so that its bound stays tight).
    """
    return max(MIN_BLOCK_STEPS, BLOCK_STEPS // m)


def block_states(acc: FloatArray, f: Filters, length: int) -> ComplexArray:
    """``eta`` at the blocks' ends (n_blocks + 1, n_rows), from rest.

    Block ``b`` runs from sample ``b L`` to ``min((b + 1) L, n - 1)``. By
    Eq. (3), ``eta_{s+K} = mu^K eta_s + sum_{i=0}^{K} c_i a_{s+i}`` over a
    block of ``K`` steps, with ``c_i = mu^{K-1-i} b_prev`` (``i < K``) ``+
    mu^{K-i} b_next`` (``i > 0``): the sums of all full blocks are one real
    matrix product of the record's windows and the weights, and the block
    ends a first-order recursion with the pole ``mu^L``
    (:func:`_scan_blocks`); a last, shorter block is added by its own
    weights.
    """
    rows, steps = f.lam.size, acc.size - 1
    full, rest = divmod(steps, length)
    blocks = full + (rest > 0)
    states = np.empty((blocks + 1, rows), dtype=complex)
    states[0] = 0.0
    log_mu = np.log(f.pole)
    if full:
        windows = np.lib.stride_tricks.sliding_window_view(acc, length + 1)[::length]
        weights = np.ascontiguousarray(_block_weights(f, log_mu, length).T)
        sums = np.empty((full, rows), dtype=complex)
        # real windows by complex weights: a real product on the weights'
        # real and imaginary parts side by side, written as complex (full, rows)
        np.matmul(windows[:full], weights.view(float), out=sums.view(float))
        _scan_blocks(length * log_mu, sums, states[: full + 1])
    if rest:
        weights = _block_weights(f, log_mu, rest)
        tail = acc[full * length :]
        states[-1] = np.exp(rest * log_mu) * states[full] + weights @ tail
    return states


def _scan_blocks(
    log_pole: ComplexArray, sums: ComplexArray, states: ComplexArray
) -> None:
    """``states[k + 1] = e^{log_pole} states[k] + sums[k]``, ``states[0]`` given.

    In two levels, so that a record of ``K`` blocks takes about ``2 sqrt(K)``
    numpy operations, not ``K``: the sums of ``g`` blocks at a time
    (``sum_j pole^{g-1-j} sums_j``) give the states every ``g`` blocks by a
    short recursion with ``pole^g``, and the blocks between them follow by
    ``g`` steps run over all groups at once. No negative power of the pole
    is formed (nothing overflows).
    """
    full = sums.shape[0]
    g = max(1, math.isqrt(full))
    groups = full // g
    pole = np.exp(log_pole)
    grouped = sums[: groups * g].reshape(groups, g, -1)
    power = np.exp(log_pole * np.arange(g - 1, -1, -1)[:, None])  # pole^(g-1-j)
    totals = np.sum(grouped * power, axis=1)
    pole_g = np.exp(g * log_pole)
    starts = np.empty((groups + 1, log_pole.size), dtype=complex)
    starts[0] = states[0]
    for k in range(groups):
        np.multiply(pole_g, starts[k], out=starts[k + 1])
        starts[k + 1] += totals[k]
    inner = states[1 : groups * g + 1].reshape(groups, g, -1)
    before = starts[:-1]
    for j in range(g):
        np.multiply(pole, before, out=inner[:, j])
        inner[:, j] += grouped[:, j]
        before = inner[:, j]
    for k in range(groups * g, full):  # fewer than g blocks left
        np.multiply(pole, states[k], out=states[k + 1])
        states[k + 1] += sums[k]


def _block_weights(f: Filters, log_mu: ComplexArray, k: int) -> ComplexArray:
    """``c_i`` (n_rows, k + 1) of a block of ``k`` steps (:func:`block_states`)."""
    power = np.exp(log_mu[:, None] * np.arange(k, -1, -1))  # mu^(k - i)
    weights = np.zeros(power.shape, dtype=complex)
    weights[:, :-1] = f.b_prev[:, None] * power[:, 1:]
    weights[:, 1:] += f.b_next[:, None] * power[:, 1:]
    return weights


def reaching_blocks(
    acc: FloatArray,
    f: Filters,
    states: ComplexArray,
    ends: FloatArray,
    length: int,
    low: FloatArray,
) -> np.ndarray:
    """The blocks (n_blocks, n_rows) where some ``|x_q|`` may reach ``low`` (3, n_rows).

    ``ends`` are the ``|x_q|`` at the blocks' ends (3, n_blocks + 1,
    n_rows). With ``tau`` into the block from ``t_s``, the input ``a`` the
    record's line between samples (``a'`` constant in each step), ``A =
    max |a|``, ``V = sum |a_{k+1} - a_k|`` and ``H`` the block's length:

    * ``eta(t) = e^{lambda tau} eta_s + beta int_s^t e^{lambda (t - sigma)}
      a d sigma``, ``|e^{lambda tau}| <= 1``: ``|eta| <= |eta_s| + |beta|
      int |a|`` (``|a|`` is convex between samples: its integral is below
      the trapezoid of the samples' ``|a|``);
    * ``xi = eta + (beta / lambda) a`` obeys ``xi' = lambda xi + (beta /
      lambda) a'``, so ``|xi| <= |xi_s| + |beta / lambda| V``, and
      ``|eta| <= |xi| + |beta / lambda| A``;
    * each also from the block's end, backwards, where ``|e^{-lambda
      tau}| <= G = e^{zeta omega L h}``: ``|xi(t)| <= G (|xi_e| + |beta /
      lambda| V_{t,e})``; the smaller of the forward and backward bound is
      largest where the two lines cross, so ``|xi| <= G / (1 + G) (|xi_s| +
      |xi_e| + |beta / lambda| V)`` (about half the forward bound's
      ``V`` term at light damping), and the same for ``eta``;

    ``B`` the smaller bound of ``|eta|``. Then each ``|x_q| = |2 Re(lambda^q
    eta)|`` is below the least of ``2 |lambda|^q B``; ``2 |lambda|^q |xi| +
    |2 Re(lambda^{q-1} beta)| A`` (as ``x_q = 2 Re(lambda^q xi) - 2
    Re(lambda^{q-1} beta) a``); and, as ``|x_q'| = |x_{q+1} + 2 Re(lambda^q
    beta) a| <= D = 2 |lambda|^{q+1} B + |2 Re(lambda^q beta)| A``, the two
    lines of slope ``D`` from its ends, ``(|x_q(t_s)| + |x_q(t_e)| + D H) /
    2``. The first and the last only for the leading rows whose block spans
    less than :data:`LINE_RADIANS` of phase (the longest periods first, as
    :func:`block_peaks` orders them; elsewhere they choose no fewer
    blocks): each bound holds alone. A block is chosen where its bound of
    some ``q`` reaches ``low`` (less :data:`SKIP_MARGIN`). Run a few blocks
    at a time, in cache.
    """
    n, rows = acc.size, f.lam.size
    starts = np.arange(0, n - 1, length)
    size = np.abs(acc)
    h = float(f.h[0])
    top = np.maximum.reduceat(np.maximum(size[:-1], size[1:]), starts)[:, None]
    variation = np.add.reduceat(np.abs(np.diff(acc)), starts)[:, None]
    area = np.add.reduceat(0.5 * h * (size[:-1] + size[1:]), starts)[:, None]
    lam, beta = f.lam, f.beta
    w, ratio = np.abs(lam), beta / lam
    r_abs, b_abs = np.abs(ratio), np.abs(beta)
    floor = low * (1.0 - SKIP_MARGIN)
    half = 1.0 / (1.0 + np.exp(lam.real * length * h))  # G / (1 + G)
    scale = [2.0 * w**q for q in range(3)]
    lag = [np.abs(2.0 * (lam ** (q - 1) * beta).real) for q in range(3)]
    # the rows (a leading run of them) slow enough for the other two bounds;
    # there, the lines' test doubled (x 2 exact) and H = L h for every block
    # (a last, shorter block's bound only larger)
    k = int(np.argmin(np.append(w * length * h < LINE_RADIANS, False)))
    span = length * h
    rise = [span * scale[q][:k] * w[:k] for q in range(3)]
    ramp = [span * np.abs(2.0 * (lam[:k] ** q * beta[:k]).real) for q in range(3)]
    at_env = [floor[q, :k] / scale[q][:k] for q in range(3)]
    chosen = np.zeros((starts.size, rows), dtype=bool)
    size_c = max(1, BOUND_ELEMENTS // rows)
    at = np.append(starts, n - 1)  # the blocks' ends
    acc_c = acc.astype(complex)
    for c0 in range(0, starts.size, size_c):
        part = slice(c0, min(starts.size, c0 + size_c))
        next_ = slice(c0 + 1, part.stop + 1)
        both = slice(c0, part.stop + 1)  # the ends of the chunk's blocks
        xi_at = np.abs(states[both] + ratio * acc_c[at[both], None])
        xi = xi_at[:-1] + r_abs * variation[part]  # over the block, from its start
        at_end = xi_at[1:] + xi
        at_end *= half
        np.minimum(xi, at_end, out=xi)  # ... or from both ends
        if k:  # B of the slow rows
            eta_at = np.abs(states[both, :k])
            envelope = eta_at[:-1] + b_abs[:k] * area[part]
            at_end = eta_at[1:] + envelope
            at_end *= half[:k]
            np.minimum(envelope, at_end, out=envelope)
            np.minimum(envelope, xi[:, :k] + r_abs[:k] * top[part], out=envelope)
        hit = chosen[part]
        for q in range(3):
            bound = scale[q] * xi
            bound += lag[q] * top[part]
            reach = bound >= floor[q]
            if k:
                line = ends[q, part, :k] + ends[q, next_, :k]
                line += rise[q] * envelope
                line += ramp[q] * top[part]
                slow = reach[:, :k]
                slow &= line >= 2.0 * floor[q, :k]
                slow &= envelope >= at_env[q]
            hit |= reach
    return chosen


class _Run:
    """Chosen blocks stepped at the fine step from their start states.

    A block ``(b, r)`` is block ``b`` of row ``r``; its ``width + 1``
    (sub-)samples are laid out along axis 0 (sample, block), so that each
    step is one operation over all the blocks of a chunk. The samples of a
    short last block past the record's end are stepped on zeros and never
    read.
    """

    def __init__(
        self, acc: FloatArray, fine: Filters, states: ComplexArray, length: int, m: int
    ) -> None:
        self.f, self.states, self.m = fine, states, m
        blocks = states.shape[0] - 1
        self.last = blocks - 1  # index of the last block
        self.acc = np.zeros(blocks * length + 2)  # zeros past the end
        self.acc[: acc.size] = acc
        self.diff = np.diff(self.acc)
        self.width = length * m
        self.last_width = (acc.size - 1 - self.last * length) * m
        # sub-sample i of a block: record sample i // m of it, plus i % m / m
        # of the next step (the refined record's values, foh.refined)
        i = np.arange(self.width + 1)[:, None]
        self.sample, self.part = i // m, (i % m) / m

    def chunks(
        self, b: np.ndarray, r: np.ndarray
    ) -> Iterator[tuple[slice, ComplexArray, FloatArray]]:
        """``(part, eta, a)`` of each chunk of blocks, (width + 1, chunk) each."""
        width, f = self.width, self.f
        size = max(1, PAIR_ELEMENTS // (width + 1))
        length = width // self.m
        for c0 in range(0, r.size, size):
            part = slice(c0, min(r.size, c0 + size))
            bp, rp = b[part], r[part]
            k = self.sample + bp * length
            a = self.acc[k] if self.m == 1 else self.acc[k] + self.diff[k] * self.part
            eta = np.empty((width + 1, rp.size), dtype=complex)
            eta[0] = self.states[bp, rp]
            # Eq. (3), one sub-step at a time: eta_{i+1} = mu eta_i + w_i
            w = np.multiply(f.b_prev[rp], a[:-1], out=eta[1:])
            w += f.b_next[rp] * a[1:]
            mu, t = f.pole[rp], np.empty(rp.size, dtype=complex)
            for i in range(width):
                np.multiply(mu, eta[i], out=t)
                eta[i + 1] += t
            yield part, eta, a

    def _past_end(self, b: np.ndarray) -> np.ndarray | None:
        """Which blocks of a chunk are the short last block (None: none is)."""
        if self.last_width == self.width:
            return None
        return np.asarray(b == self.last)

    def maxima(self, b: np.ndarray, r: np.ndarray) -> FloatArray:
        """Largest ``|x_q|`` at the (sub-)samples of each block (3, n_blocks)."""
        out = np.empty((3, r.size))
        for part, eta, _ in self.chunks(b, r):
            x = histories(eta, self.f.lam[r[part]])
            np.abs(x, out=x)
            short = self._past_end(b[part])
            if short is not None:
                x[:, self.last_width + 1 :, short] = 0.0
            np.max(x, axis=1, out=out[:, part])
        return out

    def between(self, b: np.ndarray, r: np.ndarray, peaks: FloatArray) -> FloatArray:
        """Largest ``|x_q|`` at extrema between the blocks' (sub-)samples (3, n_rows).

        ``x_q`` and ``x_q' = X_{q+1} + 2 Re(lambda^q beta) a`` at the
        (sub-)samples; where ``x_q'`` changes sign within a step next to a
        sample above :data:`eli_vib.physics.foh.CANDIDATE_FLOOR` of the
        samples' peak (``peaks``, (3, n_rows)), ``x_q`` has an extremum
        there, evaluated by :func:`eli_vib.physics.foh.extrema_within`.
        """
        f = self.f
        lam = f.lam
        found = np.zeros((3, lam.size))
        gains = [2.0 * ((lam**q) * f.beta).real for q in range(3)]
        for part, eta, a in self.chunks(b, r):
            rp = r[part]
            lp = lam[rp]
            xs = histories(eta, lp)
            x3 = 2.0 * lp.real * xs[2] - np.abs(lp) ** 2 * xs[1]
            short = self._past_end(b[part])
            for q in range(3):
                x = xs[q]
                slope = (xs[q + 1] if q < 2 else x3) + gains[q][rp] * a
                near = np.abs(x) >= CANDIDATE_FLOOR * peaks[q, rp]
                cross = np.signbit(slope[:-1]) != np.signbit(slope[1:])
                cross &= near[:-1] | near[1:]
                if short is not None:
                    cross[self.last_width :, short] = False
                j, i = np.nonzero(cross)
                if i.size == 0:
                    continue
                step = (eta[j, i], a[j, i], a[j + 1, i])
                ends = (x[j, i], x[j + 1, i], slope[j, i], slope[j + 1, i])
                extrema_within(
                    f, rp[i], step, ends, lp[i] ** q, gains[q], peaks[q], found[q]
                )
        return found
