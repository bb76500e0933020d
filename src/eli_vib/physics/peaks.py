"""Frequency grids and resonance peaks: vectorised search, exact refinement.

A peak is a grid point above its left and not below its right neighbour; it
is refined by golden-section search on ``log f`` between the two neighbours,
all peaks in lockstep (one evaluation of the response per step for every
peak at once), so the cost does not grow with the grid.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from eli_vib import DOF_NAMES
from eli_vib.physics.arrays import FloatArray, sorted_unique

ZERO_DOF = 1e-10
"""find_peaks ignores a DOF whose amplitude never exceeds this fraction of
the largest amplitude of all DOFs (identically zero up to round-off)."""

NEGLIGIBLE_STATIC = 1e-12
"""A static response below this fraction of a finite peak is round-off: 0."""

MOVES_DOF = 1e-9
"""A mode moves a DOF when its shape entry exceeds this fraction of the
largest entry of that DOF over all modes."""

Evaluate = Callable[[ArrayLike], np.ndarray]
"""``evaluate(f_hz) -> (n, 6)`` complex response at frequencies [Hz] (a 1-D
array); ``evaluate(0.0)`` (a scalar) gives the static response, shape (6,)."""


@dataclass(frozen=True)
class Peak:
    """One resonance peak of one DOF.

    Attributes
    ----------
    frequency_hz : float
        Refined peak frequency [Hz].
    dof : str
        DOF name from ``DOF_NAMES``.
    amplitude : float
        Modulus at the peak (inf for an undamped peak) [m or rad].
    static_amplitude : float or None
        Modulus at 0 Hz; None where it is no reference (floor input).
    amplification : float or None
        ``amplitude / static_amplitude``; None when the static response is
        infinite or 0 (below ``NEGLIGIBLE_STATIC`` of the peak); inf for an
        undamped peak.
    mode : int or None
        1-based index of the mode credited with the peak.
    transmissibility : float or None
        For a single floor input: the peak of the response over the floor
        displacement [-]; None otherwise.
    """

    frequency_hz: float
    dof: str
    amplitude: float
    static_amplitude: float | None
    amplification: float | None
    mode: int | None
    transmissibility: float | None = None


def frequency_grid(
    f_from_hz: float,
    f_to_hz: float,
    points: int,
    log: bool,
    natural_hz: ArrayLike = (),
) -> FloatArray:
    """Frequency grid with every natural frequency in range inserted.

    Parameters
    ----------
    f_from_hz, f_to_hz : float
        Range [Hz], ``f_from_hz < f_to_hz`` (``f_from_hz > 0`` for a log grid).
    points : int
        Number of grid points before insertion (>= 2).
    log : bool
        Logarithmic (geometric) spacing if True, else linear.
    natural_hz : array_like
        Natural frequencies [Hz]; those within the closed range are added.

    Returns
    -------
    ndarray
        Sorted, unique frequencies [Hz].
    """
    lo, hi = float(f_from_hz), float(f_to_hz)
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise ValueError("need finite f_from_hz < f_to_hz")
    if int(points) < 2:
        raise ValueError("points must be at least 2")
    if log:
        if lo <= 0:
            raise ValueError("a logarithmic grid needs f_from_hz > 0")
        grid = np.geomspace(lo, hi, int(points))
    else:
        if lo < 0:
            raise ValueError("f_from_hz must be >= 0")
        grid = np.linspace(lo, hi, int(points))
    grid[0], grid[-1] = lo, hi
    nat = np.asarray(natural_hz, dtype=float).ravel()
    nat = nat[np.isfinite(nat) & (nat >= lo) & (nat <= hi)]
    return sorted_unique(np.concatenate([grid, nat]))


def _golden_max(
    fun: Callable[[FloatArray, np.ndarray], FloatArray],
    lo: FloatArray,
    hi: FloatArray,
    tol: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Maximise a function on each bracket ``[lo_i, hi_i]`` by golden section.

    All brackets advance in lockstep: ``fun(x, which)`` gets one abscissa
    per bracket listed in ``which`` and returns the values there. Each
    bracket follows exactly the sequence a one-bracket search would, and
    stops when it is narrower than its ``tol``.

    Returns
    -------
    x, value : ndarray
        The best abscissa seen in each bracket and its value.
    """
    inv_phi = (np.sqrt(5.0) - 1.0) / 2.0
    n = lo.size
    a, b = lo.astype(float).copy(), hi.astype(float).copy()
    c = b - inv_phi * (b - a)
    d = a + inv_phi * (b - a)
    every = np.arange(n)
    both = fun(np.concatenate([c, d]), np.concatenate([every, every]))
    fc, fd = both[:n].copy(), both[n:].copy()
    best_x = np.where(fc >= fd, c, d)
    best_v = np.where(fc >= fd, fc, fd)
    active = np.flatnonzero(b - a > tol)
    while active.size:
        i = active
        left = fc[i] >= fd[i]  # the maximum is in [a, d]: b moves down to d
        new_a = np.where(left, a[i], c[i])
        new_b = np.where(left, d[i], b[i])
        keep_x = np.where(left, c[i], d[i])  # the old point that stays inside
        keep_v = np.where(left, fc[i], fd[i])
        new_x = np.where(
            left, new_b - inv_phi * (new_b - new_a), new_a + inv_phi * (new_b - new_a)
        )
        new_v = fun(new_x, i)
        a[i], b[i] = new_a, new_b
        c[i] = np.where(left, new_x, keep_x)
        fc[i] = np.where(left, new_v, keep_v)
        d[i] = np.where(left, keep_x, new_x)
        fd[i] = np.where(left, keep_v, new_v)
        better = new_v > best_v[i]
        best_x[i] = np.where(better, new_x, best_x[i])
        best_v[i] = np.where(better, new_v, best_v[i])
        active = i[b[i] - a[i] > tol[i]]
    return best_x, best_v


def _moving_modes(shapes: np.ndarray | None, rigid: np.ndarray | None) -> list:
    """For each DOF, the non-rigid modes whose shape moves it (or None)."""
    if shapes is None:
        return [None] * 6
    free = np.zeros(shapes.shape[1], bool) if rigid is None else np.asarray(rigid)
    out = []
    for d in range(6):
        row = np.abs(shapes[d])
        out.append(np.flatnonzero(~free & (row > MOVES_DOF * max(row.max(), 1e-300))))
    return out


def find_peaks(
    freq_hz: ArrayLike,
    amplitude_by_dof: ArrayLike,
    evaluate: Evaluate,
    natural_hz: ArrayLike,
    rtol: float = 1e-6,
    *,
    shapes: np.ndarray | None = None,
    rigid: np.ndarray | None = None,
) -> list[Peak]:
    """Resonance peaks of each DOF, refined between grid points.

    Parameters
    ----------
    freq_hz : array_like, shape (n_freq,)
        Ascending frequency grid [Hz].
    amplitude_by_dof : array_like, shape (n_freq, 6)
        Response on the grid (complex or its modulus) [m, rad, or any unit
        per DOF]; columns in ``DOF_NAMES`` order.
    evaluate : callable
        See :data:`Evaluate`: the same quantity as ``amplitude_by_dof`` at
        any frequencies.
    natural_hz : array_like
        Natural frequencies [Hz] in mode order.
    rtol : float
        Relative accuracy of the refined peak frequency.
    shapes : ndarray, shape (6, n_modes), optional
        Mode shapes: a peak is then credited to the nearest (in log f) mode
        that moves its DOF, not merely the nearest natural frequency.
    rigid : ndarray of bool, shape (n_modes,), optional
        Free modes, never credited with a peak.

    Returns
    -------
    list of Peak
        Sorted by frequency, then DOF.

    Notes
    -----
    Grid ends are not peaks. Golden-section search on ``log f`` (on ``f``
    when the lower neighbour is 0 Hz) over the two neighbouring intervals
    narrows the bracket below ``rtol / 10``; since ``|Q|`` is flat at its
    maximum, the amplitude is then exact to about ``rtol^2``. A DOF never
    above ``ZERO_DOF`` times the largest amplitude is skipped. Infinite grid
    values are peaks as they are; a natural frequency inside a bracket where
    ``evaluate`` is infinite is an undamped peak.
    """
    f = np.asarray(freq_hz, dtype=float)
    amp = np.abs(np.asarray(amplitude_by_dof))
    if amp.shape != (f.size, 6):
        raise ValueError("amplitude_by_dof must have shape (n_freq, 6)")
    if f.size > 1 and np.any(np.diff(f) <= 0):
        raise ValueError("freq_hz must be strictly ascending")
    nat = np.asarray(natural_hz, dtype=float).ravel()
    static = np.abs(np.reshape(np.asarray(evaluate(0.0), dtype=complex), (-1, 6))[0])

    if f.size == 0:
        return []
    inf = ~np.isfinite(amp)
    # one pass over the amplitudes when none is infinite (the usual case)
    any_inf = bool(inf.any())
    finite_max = np.max(np.where(inf, 0.0, amp) if any_inf else amp, axis=0)
    scale = float(finite_max.max())
    live = inf.any(axis=0) | (finite_max > ZERO_DOF * scale)
    found: list[tuple[float, int, float]] = []  # (frequency, dof, amplitude)
    for i_f, dof in zip(*np.nonzero(inf & live), strict=True):
        found.append((float(f[i_f]), int(dof), np.inf))

    # Interior local maxima with finite neighbours, all DOFs at once.
    if f.size >= 3:
        mid, left, right = amp[1:-1], amp[:-2], amp[2:]
        with np.errstate(invalid="ignore"):
            is_peak = (mid > left) & (mid >= right) & live[None, :]
        if any_inf:  # a peak has finite neighbours
            is_peak &= ~(inf[1:-1] | inf[:-2] | inf[2:])
        rows, dofs = np.nonzero(is_peak)
    else:
        rows = dofs = np.zeros(0, dtype=np.intp)
    idx = rows + 1
    lo, hi = f[idx - 1], f[idx + 1]

    # A natural frequency inside a bracket where the response is unbounded
    # (undamped) is the peak.
    undamped_at = np.full(idx.size, np.nan)
    inside_any = [nat[(nat > a) & (nat < b)] for a, b in zip(lo, hi, strict=True)]
    candidates = sorted_unique(np.concatenate([np.zeros(0), *inside_any]))
    if candidates.size:
        values = np.abs(np.reshape(evaluate(candidates), (-1, 6)))
        unbounded = {fn: ~np.isfinite(values[k]) for k, fn in enumerate(candidates)}
        for k, inside in enumerate(inside_any):
            for fn in inside:
                if unbounded[fn][dofs[k]]:
                    undamped_at[k] = fn
                    break
    refine = np.isnan(undamped_at)
    for j in np.flatnonzero(~refine):
        found.append((float(undamped_at[j]), int(dofs[j]), np.inf))

    r = np.flatnonzero(refine)
    if r.size:
        rdof = dofs[r]
        log_space = lo[r] > 0
        x_lo = np.where(log_space, np.log(np.where(log_space, lo[r], 1.0)), lo[r])
        x_hi = np.where(log_space, np.log(hi[r]), hi[r])
        tol = np.where(log_space, rtol / 10, rtol / 10 * hi[r])

        def amplitude(x: FloatArray, which: np.ndarray) -> FloatArray:
            fx = np.where(log_space[which], np.exp(x), x)
            q = np.abs(np.reshape(evaluate(fx), (-1, 6)))
            return np.asarray(q[np.arange(x.size), rdof[which]], dtype=float)

        x_best, v_best = _golden_max(amplitude, x_lo, x_hi, tol)
        f_best = np.where(log_space, np.exp(x_best), x_best)
        grid_v = amp[idx[r], rdof]
        use_grid = grid_v > v_best  # the grid point itself is the best seen
        f_best = np.where(use_grid, f[idx[r]], f_best)
        v_best = np.where(use_grid, grid_v, v_best)
        found += [
            (float(fb), int(d), float(v))
            for fb, d, v in zip(f_best, rdof, v_best, strict=True)
        ]

    moving = _moving_modes(shapes, rigid)
    peaks = []
    for f_peak, dof, value in found:
        st = float(static[dof])
        negligible = np.isfinite(value) and st <= NEGLIGIBLE_STATIC * value
        usable = np.isfinite(st) and st > 0 and not negligible
        mode: int | None = (
            int(np.argmin(np.abs(nat - f_peak))) + 1 if nat.size else None
        )
        m = moving[dof]
        if m is not None and m.size and f_peak > 0:
            mode = int(m[int(np.argmin(np.abs(np.log(f_peak / nat[m]))))]) + 1
        peaks.append(
            Peak(
                frequency_hz=float(f_peak),
                dof=DOF_NAMES[dof],
                amplitude=float(value),
                static_amplitude=st,
                amplification=float(value / st) if usable else None,
                mode=mode,
            )
        )
    peaks.sort(key=lambda p: (p.frequency_hz, DOF_NAMES.index(p.dof)))
    return peaks
