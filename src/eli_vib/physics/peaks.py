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


def _valleys(
    f: FloatArray, amp: FloatArray, at: np.ndarray, dofs: np.ndarray
) -> tuple[FloatArray, FloatArray]:
    """The frequencies of the valleys around each grid peak ``at[k]`` of ``dofs[k]``.

    A valley is an interior grid minimum of that DOF's amplitude; where the
    curve has none before (after) the peak, the side is open: 0 (inf) Hz.

    Returns
    -------
    lo, hi : ndarray
        Frequencies [Hz] bounding the hump of each peak.
    """
    lo, hi = np.zeros(at.size), np.full(at.size, np.inf)
    if f.size < 3:
        return lo, hi
    mid = amp[1:-1]
    with np.errstate(invalid="ignore"):
        is_min = (mid <= amp[:-2]) & (mid < amp[2:])
    for d in np.unique(dofs):
        k = np.flatnonzero(dofs == d)
        minima = np.flatnonzero(is_min[:, d]) + 1
        if not minima.size:
            continue  # one hump: open on both sides
        left = np.searchsorted(minima, at[k]) - 1  # last minimum before
        right = np.searchsorted(minima, at[k], side="right")  # first after
        lo[k] = np.where(left >= 0, f[minima[np.maximum(left, 0)]], 0.0)
        ok = right < minima.size
        hi[k] = np.where(ok, f[minima[np.minimum(right, minima.size - 1)]], np.inf)
    return lo, hi


def _resonance_mode(
    f_peak: float,
    lo: float,
    hi: float,
    nat: FloatArray,
    modes: np.ndarray | None,
) -> int | None:
    """0-based mode of the resonance a peak is, or None (a hump, no resonance).

    The natural frequency must lie in the peak's hump, between the valleys
    around it: a local maximum that no natural frequency explains (two modes
    of opposite sign make a shoulder below the first resonance) is none. Of
    the ``modes`` that move the DOF, the nearest in log f; without them
    (None), the nearest natural frequency.
    """
    every = np.arange(nat.size) if modes is None else modes
    inside = every[(nat[every] >= lo) & (nat[every] <= hi)]
    if not inside.size:
        return None
    if modes is None or f_peak <= 0:
        return int(inside[int(np.argmin(np.abs(nat[inside] - f_peak)))])
    return int(inside[int(np.argmin(np.abs(np.log(f_peak / nat[inside]))))])


def _grid_peaks(
    amp: FloatArray, inf: np.ndarray, live: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Interior grid maxima with finite neighbours, all DOFs at once: (rows, dofs)."""
    if amp.shape[0] < 3:
        empty = np.zeros(0, dtype=np.intp)
        return empty, empty
    mid, left, right = amp[1:-1], amp[:-2], amp[2:]
    with np.errstate(invalid="ignore"):
        is_peak = (mid > left) & (mid >= right) & live[None, :]
    if inf.any():  # a peak has finite neighbours
        is_peak &= ~(inf[1:-1] | inf[:-2] | inf[2:])
    rows, dofs = np.nonzero(is_peak)
    return rows + 1, dofs


def _undamped_at(
    lo: FloatArray,
    hi: FloatArray,
    dofs: np.ndarray,
    nat: FloatArray,
    evaluate: Evaluate,
) -> FloatArray:
    """A natural frequency in each bracket where the response is unbounded, or NaN."""
    out = np.full(lo.size, np.nan)
    inside_any = [nat[(nat > a) & (nat < b)] for a, b in zip(lo, hi, strict=True)]
    candidates = sorted_unique(np.concatenate([np.zeros(0), *inside_any]))
    if candidates.size:
        values = np.abs(np.reshape(evaluate(candidates), (-1, 6)))
        unbounded = {fn: ~np.isfinite(values[k]) for k, fn in enumerate(candidates)}
        for k, inside in enumerate(inside_any):
            for fn in inside:
                if unbounded[fn][dofs[k]]:
                    out[k] = fn
                    break
    return out


def _refine(
    f: FloatArray,
    amp: FloatArray,
    idx: np.ndarray,
    dofs: np.ndarray,
    evaluate: Evaluate,
    rtol: float,
) -> tuple[FloatArray, FloatArray]:
    """Golden-section maxima between each peak's neighbours: (f_hz, value)."""
    lo, hi = f[idx - 1], f[idx + 1]
    log_space = lo > 0
    x_lo = np.where(log_space, np.log(np.where(log_space, lo, 1.0)), lo)
    x_hi = np.where(log_space, np.log(hi), hi)
    tol = np.where(log_space, rtol / 10, rtol / 10 * hi)

    def amplitude(x: FloatArray, which: np.ndarray) -> FloatArray:
        fx = np.where(log_space[which], np.exp(x), x)
        q = np.abs(np.reshape(evaluate(fx), (-1, 6)))
        return np.asarray(q[np.arange(x.size), dofs[which]], dtype=float)

    x_best, v_best = _golden_max(amplitude, x_lo, x_hi, tol)
    f_best = np.where(log_space, np.exp(x_best), x_best)
    grid_v = amp[idx, dofs]
    use_grid = grid_v > v_best  # the grid point itself is the best seen
    return np.where(use_grid, f[idx], f_best), np.where(use_grid, grid_v, v_best)


def _resonances(
    found: list[tuple[int, int, float, float]],
    f: FloatArray,
    amp: FloatArray,
    nat: FloatArray,
    static: FloatArray,
    moving: list,
) -> list[Peak]:
    """The peaks that are resonances, each with its mode and amplification.

    ``found`` holds (grid index, dof, frequency [Hz], amplitude) of every
    candidate; ``moving`` the modes that may be credited for each DOF (None:
    any mode).
    """
    at = np.array([x[0] for x in found], dtype=np.intp)
    lo, hi = _valleys(f, amp, at, np.array([x[1] for x in found], dtype=np.intp))
    peaks = []
    for k, (_, dof, f_peak, value) in enumerate(found):
        mode = None
        if nat.size:
            mode = _resonance_mode(f_peak, lo[k], hi[k], nat, moving[dof])
            if mode is None:
                continue  # a hump no resonance explains
        st = float(static[dof])
        negligible = np.isfinite(value) and st <= NEGLIGIBLE_STATIC * value
        usable = np.isfinite(st) and st > 0 and not negligible
        peaks.append(
            Peak(
                frequency_hz=float(f_peak),
                dof=DOF_NAMES[int(dof)],
                amplitude=float(value),
                static_amplitude=st,
                amplification=float(value / st) if usable else None,
                mode=None if mode is None else mode + 1,
            )
        )
    return peaks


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
        Mode shapes: a peak is then credited to a mode that moves its DOF,
        not merely to a natural frequency.
    rigid : ndarray of bool, shape (n_modes,), optional
        Free modes, never credited with a peak.

    Returns
    -------
    list of Peak
        Sorted by frequency, then DOF.

    Notes
    -----
    A peak is a resonance: an interior local maximum of the grid whose hump
    (between the grid minima on either side, open at a side without one)
    holds a natural frequency (of a mode that moves the DOF, given
    ``shapes``); it is credited to the nearest such mode in log f. A hump
    that holds none (a shoulder that two modes of opposite sign make) is no
    peak. With no natural frequencies at all every maximum is a peak
    (``mode`` None). Grid ends are not peaks. Golden-section search on
    ``log f`` (on ``f`` when the lower neighbour is 0 Hz) over the two
    neighbouring intervals narrows the bracket below ``rtol / 10``; since
    ``|Q|`` is flat at its maximum, the amplitude is then exact to about
    ``rtol^2``. A DOF never above ``ZERO_DOF`` times the largest amplitude
    is skipped. Infinite grid values are peaks as they are; a natural
    frequency inside a bracket where ``evaluate`` is infinite is an undamped
    peak.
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
    finite_max = np.max(np.where(inf, 0.0, amp) if inf.any() else amp, axis=0)
    live = inf.any(axis=0) | (finite_max > ZERO_DOF * float(finite_max.max()))
    # (grid index, dof, frequency, amplitude) of every peak
    at_inf, dof_inf = np.nonzero(inf & live)
    found = [
        (int(i), int(d), float(f[i]), np.inf)
        for i, d in zip(at_inf, dof_inf, strict=True)
    ]
    idx, dofs = _grid_peaks(amp, inf, live)
    undamped = _undamped_at(f[idx - 1], f[idx + 1], dofs, nat, evaluate)
    refine = np.isnan(undamped)
    found += [
        (int(idx[j]), int(dofs[j]), float(undamped[j]), np.inf)
        for j in np.flatnonzero(~refine)
    ]
    if refine.any():
        r = np.flatnonzero(refine)
        f_best, v_best = _refine(f, amp, idx[r], dofs[r], evaluate, rtol)
        found += [
            (int(idx[j]), int(dofs[j]), float(fb), float(v))
            for j, fb, v in zip(r, f_best, v_best, strict=True)
        ]
    peaks = _resonances(found, f, amp, nat, static, _moving_modes(shapes, rigid))
    peaks.sort(key=lambda p: (p.frequency_hz, DOF_NAMES.index(p.dof)))
    return peaks
