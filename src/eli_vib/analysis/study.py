"""Many variants of one design: the library calls behind ``eli-vib study`` and ``tune``.

A study varies numbers of the platform file (:class:`~eli_vib.design.StudyParameter`)
and evaluates every case with the batched kernel of
:mod:`eli_vib.physics.batch`: the parameters become stacked arrays (mass,
inertia, support positions, axes and stiffness), the arrays natural
frequencies (and mode shapes where a check needs them), and the frequencies
verdicts (:mod:`eli_vib.checks.batch`). The weight's load stiffness is in
the modes as in ``modal`` (``gravity_stiffness``), and every case has its
load factor (the multiple of its weight at which it tips; unstable at 1 or
below). Cases are evaluated in chunks of
:data:`CHUNK` so memory stays bounded; each chunk's result depends only on
its own values, so any chunking (and any worker) gives the same numbers.
"""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field, replace

import numpy as np
import numpy.typing as npt

from eli_vib.analysis.statistics import (  # re-exported: study's API
    PERCENTILES as PERCENTILES,
)
from eli_vib.analysis.statistics import Z95 as Z95
from eli_vib.analysis.statistics import ModeStatistics as ModeStatistics
from eli_vib.analysis.statistics import ToleranceSummary as ToleranceSummary
from eli_vib.analysis.statistics import mode_statistics as mode_statistics
from eli_vib.analysis.statistics import summarise as summarise
from eli_vib.analysis.statistics import wilson as wilson
from eli_vib.analysis.tracking import Tracker, mac, track, track_symmetric, tracked
from eli_vib.design import AirSprings, CaseArrays, StudyBase, StudyParameter, System
from eli_vib.physics.batch import (
    LoadState,
    stacked_load,
    stacked_modes,
    stacked_system,
    symmetric_frequencies,
    symmetric_load,
)
from eli_vib.physics.modal import CLUSTER_RTOL, solve_modes
from eli_vib.physics.rigid_body import rotation_matrix, support_constraints

THREADS = min(4, os.cpu_count() or 1)
"""Chunks evaluated at the same time in one process."""
CHUNK = 65_536
"""Cases evaluated at once (about 60 MB of work arrays for five supports)."""
INERTIA_ENTRIES = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
"""``inertia`` components: xx, yy, zz, xy, xz, yz."""


def is_scaled(p: StudyParameter) -> bool:
    """A factor on the file's values (``PATH*=``: ``config.study.ScaledParameter``).

    Its value is the factor: each support's number is its file value
    (``base``) times it, so their differences are kept.
    """
    return bool(getattr(p, "scaled", False))


def set_values(p: StudyParameter, one: np.ndarray) -> np.ndarray:
    """The numbers a one-column parameter sets in each case, per support.

    (N, len(supports)) each support's file value times the factor, or
    (N, 1) the value itself (the same for every support: broadcast).
    """
    if is_scaled(p):
        return one[:, None] * np.asarray(p.base, dtype=float)[None, :]
    return one[:, None]


def column_names(params: Sequence[StudyParameter]) -> list[str]:
    """The name of each value column: a ``[*]`` tolerance has one per support."""
    out = []
    for p in params:
        if is_scaled(p):
            out.append(f"{p.path}*")
        elif p.each:
            out += [p.path.replace("[*]", f"[{i}]") for i in p.supports]
        else:
            out.append(p.path)
    return out


@dataclass(frozen=True)
class Invalid:
    """A case whose values make no platform."""

    case: int
    reason: str


def widths(params: Sequence[StudyParameter]) -> list[int]:
    """Columns of the value matrix each parameter takes."""
    return [p.width for p in params]


def case_arrays(
    base: StudyBase, params: Sequence[StudyParameter], values: np.ndarray
) -> CaseArrays:
    """The stacked inputs of the cases ``values`` (N, sum of widths)."""
    s = base.system
    v = np.asarray(values, dtype=float)
    n_cases = v.shape[0]
    mass = np.full(n_cases, s.mass)
    radii = None if base.radii is None else np.tile(base.radii, (n_cases, 1))
    targets = {p.target for p in params}
    # arrays no parameter sets stay broadcast views of the file's (no copy)
    inertia = (
        np.tile(s.inertia, (n_cases, 1, 1))
        if "inertia" in targets
        else np.broadcast_to(s.inertia, (n_cases, 3, 3))
    )
    positions = (
        np.tile(s.positions, (n_cases, 1, 1))
        if "position" in targets
        else np.broadcast_to(s.positions, (n_cases, *s.positions.shape))
    )
    k = (
        np.tile(s.k, (n_cases, 1, 1))
        if "k" in targets
        else np.broadcast_to(s.k, (n_cases, *s.k.shape))
    )
    kr = (
        np.tile(s.kr, (n_cases, 1, 1))
        if "kr" in targets
        else np.broadcast_to(s.kr, (n_cases, *s.kr.shape))
    )
    angles = None
    sym = s.symmetric
    a = b = h = None
    if sym is not None:
        a, b, h = (np.full(n_cases, x) for x in (sym.a, sym.b, sym.h))
    col = 0
    for p in params:
        w = p.width
        vals = v[:, col : col + w]
        col += w
        one = vals[:, 0]
        if is_scaled(p) and p.target in ("mass", "radius", "inertia", "a", "b", "h"):
            one = one * p.base[0]
        if p.target == "mass":
            mass = one.copy()
        elif p.target == "radius":
            assert radii is not None
            radii[:, p.component] = one
        elif p.target == "inertia":
            i, j = INERTIA_ENTRIES[p.component]
            inertia[:, i, j] = inertia[:, j, i] = one
        elif p.target in ("a", "b", "h"):
            {"a": a, "b": b, "h": h}[p.target][:] = one  # type: ignore[index]
        elif p.target in ("k", "kr", "position"):
            arr = {"k": k, "kr": kr, "position": positions}[p.target]
            idx = list(p.supports)
            arr[:, idx, p.component] = vals if p.each else set_values(p, one)
        elif p.target == "orientation":
            if angles is None:
                assert base.orientation_deg is not None
                angles = np.tile(base.orientation_deg, (n_cases, 1, 1))
            idx = list(p.supports)
            angles[:, idx, p.component] = vals if p.each else set_values(p, one)
    if radii is not None:
        inertia = mass[:, None, None] * (radii[:, :, None] ** 2 * np.eye(3))
    if sym is not None:
        assert a is not None and b is not None and h is not None
        signs = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)
        positions = np.empty((n_cases, 4, 3))
        positions[:, :, 0] = signs[:, 0] * a[:, None]
        positions[:, :, 1] = signs[:, 1] * b[:, None]
        positions[:, :, 2] = -h[:, None]
    rotations = s.rotations if angles is None else rotation_matrix(angles)
    symmetric = None
    diagonal = np.all(inertia[:, [0, 0, 1], [1, 2, 2]] == 0.0)
    if sym is not None and diagonal and angles is None and not np.any(kr):
        assert a is not None and b is not None and h is not None
        symmetric = (a, b, h, k[:, 0, 0], k[:, 0, 1], k[:, 0, 2])
    return CaseArrays(mass, inertia, positions, rotations, k, kr, symmetric)


def natural_frequencies(
    arrays: CaseArrays, *, shapes: bool = False, gravity: bool = True
) -> tuple[np.ndarray, np.ndarray | None, np.ndarray, np.ndarray, LoadState]:
    """Frequencies (N, 6) [Hz], shapes (N, 6, 6) or None, M and K stacks, load state.

    The symmetric closed forms when they apply and no shapes are needed
    (the M and K stacks are then empty); else the stacked eigen-solution.
    ``K`` is the elastic stiffness; with ``gravity`` (the platform's
    ``gravity_stiffness``) the modes are those of ``K + K_g``
    (``load.k_gravity``). An unstable motion is 0 Hz (``load.load_factor``
    at 1 or below says the case is unstable).
    """
    if arrays.symmetric is not None and not shapes:
        a, b, h, kx, ky, kz = arrays.symmetric
        jd = np.diagonal(arrays.inertia, axis1=1, axis2=2)
        f = symmetric_frequencies(
            arrays.mass,
            jd[:, 0],
            jd[:, 1],
            jd[:, 2],
            a,
            b,
            h,
            kx,
            ky,
            kz,
            gravity=gravity,
        )
        load = symmetric_load(arrays.mass, a, b, h, kz)
        return f, None, np.empty(0), np.empty(0), load
    stack = stacked_system(
        arrays.mass,
        arrays.inertia,
        arrays.positions,
        arrays.rotations,
        arrays.k,
        arrays.kr,
    )
    mm, kk = stack.mass_matrix, stack.stiffness
    load = stacked_load(arrays.mass, stack)
    total = kk + load.k_gravity if gravity else kk
    f, phi = stacked_modes(mm, total, shapes=shapes)
    if phi is not None:
        _align_repeated(arrays, f, phi, mm, total, load.k_gravity if gravity else None)
    return f, phi, mm, kk, load


def _align_repeated(
    arrays: CaseArrays,
    f: np.ndarray,
    phi: np.ndarray,
    mm: np.ndarray,
    kk: np.ndarray,
    kg: np.ndarray | None,
) -> None:
    """Shapes of (nearly) repeated modes as the single-design solver gives them.

    Inside a cluster any combination of the shapes is a mode; a stacked
    eigen-solver returns an arbitrary one, the single-design solver the one
    best aligned with the DOF axes (labels and decoupling read that). The
    few cases with a cluster are solved again one by one, in place.
    """
    live = f[:, 1:] > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        close = (f[:, 1:] - f[:, :-1]) <= CLUSTER_RTOL * f[:, 1:]
    tied = np.flatnonzero(np.any(live & close, axis=1))
    n = arrays.positions.shape[1]
    for i in tied:
        rot = arrays.rotations[i] if arrays.rotations.ndim == 4 else arrays.rotations
        one = System(
            mass=float(arrays.mass[i]),
            inertia=np.asarray(arrays.inertia[i]),
            positions=np.asarray(arrays.positions[i]),
            rotations=np.asarray(rot),
            k=np.asarray(arrays.k[i]),
            kr=np.asarray(arrays.kr[i]),
            c=np.zeros((n, 3)),
            support_names=("",) * n,
        )
        constraints = support_constraints(one)
        if kg is not None:  # the load stiffness restrains or overturns too
            constraints = replace(constraints, load=kg[i])
        modes = solve_modes(mm[i], kk[i], constraints)
        f[i] = modes.frequency_hz
        phi[i] = modes.shapes


@dataclass
class StudyResult:
    """Frequencies and verdicts of every case of a study."""

    params: list[StudyParameter]
    values: np.ndarray
    """(N, columns) the values of each case."""
    frequency_hz: np.ndarray
    """(N, 6), nan for an invalid (skipped) case."""
    valid: np.ndarray
    """(N,) bool."""
    check_names: list[str] = field(default_factory=list)
    passed: np.ndarray | None = None
    """(N, n_checks) bool, the verdict of each check in each case (kept only
    when asked for: a tolerance study needs the counts alone)."""
    margin: np.ndarray | None = None
    """(N, n_checks) relative margin, nan where a check has none (as above)."""
    invalid: list[Invalid] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    case_passed: np.ndarray | None = None
    """(N,) every check passed (False for an invalid case); None: no limits."""
    worst_margin: np.ndarray | None = None
    """(N,) the smallest margin of each case: -inf where a failed check has
    no margin, nan where no check has one (or the case is invalid)."""
    fail_counts: np.ndarray | None = None
    """(n_checks,) valid cases failing each check."""
    not_evaluated: list[str] = field(default_factory=list)
    """Kinds of limits the study did not evaluate (a full analysis each)."""
    load_factor: np.ndarray | None = None
    """(N,) the multiple of its weight at which each case tips over
    (``inf``: the weight only stiffens it; nan: invalid, or no static
    equilibrium)."""
    tracked_hz: np.ndarray | None = None
    """(N, 6) each case's frequencies in the base design's mode order (MAC
    tracking, :mod:`eli_vib.analysis.tracking`), nan for an invalid case;
    None: not tracked."""
    ambiguous: np.ndarray | None = None
    """(N, 6) bool: that case's pairing with the base mode was ambiguous."""
    mode_labels: tuple[str, ...] = ()
    """The base design's mode labels (tracked)."""

    @property
    def unstable(self) -> np.ndarray:
        """(N,) valid cases that tip over under their weight (load factor <= 1)."""
        if self.load_factor is None:
            return np.zeros(len(self.valid), dtype=bool)
        return np.asarray(self.valid & (self.load_factor <= 1.0))


def add_checks(
    result: StudyResult, names: list[str], passed: np.ndarray, margin: np.ndarray
) -> None:
    """Add check columns (n_cases, k) to a result, with its verdicts and counts."""
    valid = result.valid
    n = len(valid)
    old_p = result.passed if result.passed is not None else np.zeros((n, 0), bool)
    old_m = result.margin if result.margin is not None else np.zeros((n, 0))
    result.check_names = [*result.check_names, *names]
    result.passed = np.concatenate([old_p, passed], axis=1)
    result.margin = np.concatenate([old_m, margin], axis=1)
    result.case_passed = valid & result.passed.all(axis=1)
    result.worst_margin = np.where(valid, _worst(result.passed, result.margin), np.nan)
    result.fail_counts = np.sum(~result.passed[valid], axis=0)


def _worst(passed: np.ndarray, margin: np.ndarray) -> np.ndarray:
    """The smallest margin per row: -inf for a failure without a margin."""
    m = np.where(np.isnan(margin), np.inf, margin)
    m = np.where(~passed & np.isnan(margin), -np.inf, m)
    worst = m.min(axis=1) if m.shape[1] else np.full(len(m), np.nan)
    return np.where(np.isposinf(worst), np.nan, worst)


Screen = Callable[[CaseArrays], tuple[np.ndarray, dict[int, str]]]
"""``arrays -> (code per case, reason per code)``: 0 for a valid case."""

Verdicts = Callable[
    [CaseArrays, np.ndarray, np.ndarray | None, np.ndarray, np.ndarray, LoadState],
    tuple[list[str], np.ndarray, np.ndarray],
]
"""``(arrays, f, shapes, M, K, load) -> (names, passed, margin)`` of a chunk
(``K`` elastic, ``load`` the weight's static state and load factor)."""


def evaluate(
    base: StudyBase,
    params: Sequence[StudyParameter],
    values: np.ndarray,
    *,
    verdicts: Verdicts | None = None,
    needs_shapes: bool = False,
    screen: Screen | None = None,
    progress: Callable[[int, int], None] | None = None,
    chunk: int = CHUNK,
    keep: bool = True,
    threads: int = THREADS,
    track: Tracker | None = None,
) -> StudyResult:
    """Frequencies (and verdicts) of every case, chunk by chunk.

    Parameters
    ----------
    base : StudyBase
    params : sequence of StudyParameter
    values : ndarray, shape (N, columns)
        The parameter values of each case.
    verdicts : callable, optional
        ``(arrays, f, shapes, M, K, load) -> (names, passed, margin)`` for a
        chunk (:func:`eli_vib.checks.batch.make_verdicts`).
    needs_shapes : bool
        Whether ``verdicts`` reads the mode shapes.
    screen : callable, optional
        Which cases make a platform at all (``config.study.screen``); the
        others are left out (nan frequencies) and listed.
    progress : callable, optional
        Called with (cases done, cases) after each chunk.
    chunk : int
        Cases evaluated at once.
    keep : bool
        Keep every check's verdict and margin of every case (a grid lists
        them); else the counts, each case's verdict and worst margin only.
        (Without limits a case has no verdict either way.)
    threads : int
        Chunks evaluated at the same time (numpy releases the GIL).
    track : Tracker, optional
        The base design's modes: each case's are paired with them by MAC
        (``tracked_hz``, ``ambiguous``); the shapes are then solved.
    """
    v = np.asarray(values, dtype=float)
    starts = list(range(0, v.shape[0], chunk))

    def one(start: int) -> Chunk:
        return evaluate_chunk(
            base,
            params,
            v[start : start + chunk],
            verdicts,
            needs_shapes,
            screen,
            track=track,
        )

    with ThreadPoolExecutor(max(1, threads)) as pool:
        # numpy releases the GIL: on threads the chunks overlap
        chunks = (
            _bounded(pool, one, starts, 2 * threads)
            if threads > 1 and len(starts) > 1
            else map(one, starts)
        )
        result = merge(
            params,
            v,
            starts,
            chunks,
            keep=keep,
            progress=progress,
            checked=verdicts is not None,
        )
    if track is not None:
        result.mode_labels = track.labels
    return result


def _bounded(
    pool: ThreadPoolExecutor,
    fn: Callable[[int], Chunk],
    items: Sequence[int],
    ahead: int,
) -> Iterator[Chunk]:
    """``map(fn, items)`` on the pool, in order, at most ``ahead`` in flight.

    Memory stays that of a few chunks.
    """
    pending: deque[Future[Chunk]] = deque()
    for item in items:
        pending.append(pool.submit(fn, item))
        if len(pending) >= ahead:
            yield pending.popleft().result()
    while pending:
        yield pending.popleft().result()


OUT_OF_RANGE = 99
"""Code of a case whose solution leaves the floating-point range."""
OUT_OF_RANGE_REASON = "its numbers leave the floating-point range (magnitudes?)"


@dataclass(frozen=True)
class Chunk:
    """What :func:`evaluate_chunk` gives for some cases."""

    code: np.ndarray
    """(n,) 0 for a valid case, else the screen's code."""
    reasons: dict[int, str]
    frequency_hz: np.ndarray
    """(n_valid, 6)."""
    load_factor: np.ndarray
    """(n_valid,)."""
    names: list[str] | None = None
    passed: np.ndarray | None = None
    """(n_valid, n_checks)."""
    margin: np.ndarray | None = None
    tracked_hz: np.ndarray | None = None
    """(n_valid, 6) in the base design's mode order (tracked), or None."""
    ambiguous: np.ndarray | None = None
    """(n_valid, 6) bool (tracked), or None."""


def evaluate_chunk(
    base: StudyBase,
    params: Sequence[StudyParameter],
    values: np.ndarray,
    verdicts: Verdicts | None = None,
    needs_shapes: bool = False,
    screen: Screen | None = None,
    *,
    track: Tracker | None = None,
) -> Chunk:
    """One chunk of cases: a pure function of its values (any worker runs it).

    Values that make no platform are screened out first; a case whose
    numbers still leave the floating-point range (frequencies not finite) is
    left out too, with the code :data:`OUT_OF_RANGE`.
    """
    # extreme values of screened-out cases may overflow: they are dropped
    with np.errstate(all="ignore"):
        arrays = case_arrays(base, params, values)
        if screen is not None:
            code, reasons = screen(arrays)
        else:
            code, reasons = np.zeros(len(values), dtype=np.int8), {}
        code = np.array(code, dtype=np.int8)
        reasons = {**reasons, OUT_OF_RANGE: OUT_OF_RANGE_REASON}
        ok = code == 0
        if not ok.all():  # evaluate the valid ones only
            arrays = _subset(arrays, ok)
        if not ok.any():
            return Chunk(code, reasons, np.zeros((0, 6)), np.zeros(0))
        gravity = base.system.gravity_stiffness
        # the symmetric layout's modes are tracked from its closed forms
        closed = track is not None and arrays.symmetric is not None
        closed = closed and not needs_shapes and base.system.symmetric is not None
        solve = needs_shapes or (track is not None and not closed)
        f, phi, mm, kk, load = natural_frequencies(
            arrays, shapes=solve, gravity=gravity
        )
        finite = np.isfinite(f).all(axis=1)
        if phi is not None:
            finite &= np.isfinite(phi).reshape(len(f), -1).all(axis=1)
        if not finite.all():
            code[np.flatnonzero(ok)[~finite]] = OUT_OF_RANGE
            ok = code == 0
            arrays = _subset(arrays, finite)
            f = f[finite]
            phi = None if phi is None else phi[finite]
            mm = mm[finite] if mm.size else mm
            kk = kk[finite] if kk.size else kk
            load = load.take(finite)
        if closed and track is not None:
            paired: tuple[np.ndarray | None, np.ndarray | None] = track_symmetric(
                track, base.system, arrays
            )
        else:
            paired = _paired(track, f, phi, mm)
        if verdicts is None or not finite.any():
            return Chunk(code, reasons, f, load.load_factor, None, None, None, *paired)
        names, ps, mg = verdicts(arrays, f, phi if needs_shapes else None, mm, kk, load)
    return Chunk(code, reasons, f, load.load_factor, names, ps, mg, *paired)


def _paired(
    track: Tracker | None, f: np.ndarray, phi: np.ndarray | None, mm: np.ndarray
) -> tuple[np.ndarray | None, np.ndarray | None]:
    """(tracked frequencies, ambiguous) of a chunk's valid cases, or (None, None)."""
    if track is None or phi is None:
        return None, None
    if not len(f):
        return np.zeros((0, 6)), np.zeros((0, 6), dtype=bool)
    order, _, ambiguous = _track_cases(track, phi, mm)
    return tracked(f, order), ambiguous


def _track_cases(
    tr: Tracker, phi: np.ndarray, mm: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`~eli_vib.analysis.tracking.track` of the cases' shapes."""
    return track(mac(tr.shapes, phi, mm), tr.threshold)


def merge(
    params: Sequence[StudyParameter],
    values: np.ndarray,
    starts: Sequence[int],
    chunks: Iterable[Chunk],
    *,
    keep: bool = True,
    progress: Callable[[int, int], None] | None = None,
    checked: bool = False,
) -> StudyResult:
    """The study of chunks evaluated anywhere, in the order of ``starts``.

    ``checked``: the chunks had verdicts to give (a study with limits, even
    if no case turns out valid).
    """
    n_cases = values.shape[0]
    freq = np.full((n_cases, 6), np.nan)
    factor = np.full(n_cases, np.nan)
    valid = np.ones(n_cases, dtype=bool)
    names: list[str] = []
    passed = margin = all_passed = worst = counts = None
    if checked:  # a study with limits, even if no case turns out valid
        all_passed = np.zeros(n_cases, dtype=bool)
        worst = np.full(n_cases, np.nan)
        counts = np.zeros(0, dtype=np.int64)
        if keep:
            passed, margin = np.zeros((n_cases, 0), bool), np.zeros((n_cases, 0))
    bad: list[Invalid] = []
    follow: np.ndarray | None = None
    unsure: np.ndarray | None = None
    for start, c in zip(starts, chunks, strict=True):
        stop = start + len(c.code)
        ok = c.code == 0
        for i in np.flatnonzero(~ok)[: max(0, 100 - len(bad))]:
            bad.append(Invalid(start + int(i), c.reasons[int(c.code[i])]))
        valid[start:stop] = ok
        freq[start:stop][ok] = c.frequency_hz
        factor[start:stop][ok] = c.load_factor
        if c.tracked_hz is not None and c.ambiguous is not None:
            if follow is None or unsure is None:
                follow = np.full((n_cases, 6), np.nan)
                unsure = np.zeros((n_cases, 6), dtype=bool)
            if ok.all():  # a slice, not a mask: the usual chunk
                follow[start:stop] = c.tracked_hz
                unsure[start:stop] = c.ambiguous
            else:
                follow[start:stop][ok] = c.tracked_hz
                unsure[start:stop][ok] = c.ambiguous
        if c.passed is not None and c.margin is not None and c.names is not None:
            assert all_passed is not None and worst is not None and counts is not None
            if not names:  # the first chunk with verdicts names the checks
                names = c.names
                counts = np.zeros(len(names), dtype=np.int64)
                if keep:
                    passed = np.zeros((n_cases, len(names)), dtype=bool)
                    margin = np.full((n_cases, len(names)), np.nan)
            counts += np.sum(~c.passed, axis=0)
            all_passed[start:stop][ok] = c.passed.all(axis=1)
            worst[start:stop][ok] = _worst(c.passed, c.margin)
            if passed is not None and margin is not None:
                passed[start:stop][ok] = c.passed
                margin[start:stop][ok] = c.margin
        if progress is not None:
            progress(stop, n_cases)
    return StudyResult(
        list(params),
        values,
        freq,
        valid,
        names,
        passed,
        margin,
        bad,
        case_passed=all_passed,
        worst_margin=worst,
        fail_counts=counts,
        load_factor=factor,
        tracked_hz=follow,
        ambiguous=unsure,
    )


def _subset(arrays: CaseArrays, ok: np.ndarray) -> CaseArrays:
    """The cases ``ok``; arrays every case shares stay broadcast views.

    (The kernel takes its one-geometry route on shared positions and axes:
    the same route, so the same numbers, whatever the chunk holds.)
    """

    def take(a: np.ndarray) -> np.ndarray:
        if a.shape[0] and a.strides[0] == 0:
            return np.broadcast_to(a[0], (int(np.sum(ok)), *a.shape[1:]))
        return a[ok]

    rot = take(arrays.rotations) if arrays.rotations.ndim == 4 else arrays.rotations
    sym = None if arrays.symmetric is None else tuple(x[ok] for x in arrays.symmetric)
    return CaseArrays(
        arrays.mass[ok],
        take(arrays.inertia),
        take(arrays.positions),
        rot,
        take(arrays.k),
        take(arrays.kr),
        sym,
    )


def case_system(
    base: StudyBase, params: Sequence[StudyParameter], row: npt.ArrayLike
) -> System:
    """The System of one case (for the full check of a few cases)."""
    a = case_arrays(base, params, np.asarray(row, dtype=float)[None, :])
    rot = a.rotations[0] if a.rotations.ndim == 4 else a.rotations
    sym = base.system.symmetric
    if sym is not None and a.symmetric is not None:
        sa, sb, sh, kx, ky, kz = (float(x[0]) for x in a.symmetric)
        sym = replace(sym, a=sa, b=sb, h=sh, k=np.array([kx, ky, kz]))
    elif sym is not None:
        sym = None  # the closed forms no longer apply (e.g. a product of inertia)
    return replace(
        base.system,
        mass=float(a.mass[0]),
        inertia=a.inertia[0],
        positions=a.positions[0],
        rotations=rot,
        k=a.k[0],
        kr=a.kr[0],
        symmetric=sym,
        air=_case_air(base.system, params, np.asarray(row, dtype=float)),
    )


AIR_COMPONENTS = ("volume", "area")
"""What an ``air`` parameter's ``component`` sets (``config.study.AIR_FIELDS``)."""


def _case_air(
    system: System, params: Sequence[StudyParameter], row: np.ndarray
) -> AirSprings | None:
    """The air springs of one case: the file's, with the ``air`` parameters set.

    (The batched arrays have no air; only the per-design path varies it.)
    """
    air = system.air
    if air is None or not any(p.target == "air" for p in params):
        return air
    arrays = {"volume": air.volume.copy(), "area": air.area.copy()}
    col = 0
    for p in params:
        vals = row[col : col + p.width]
        col += p.width
        if p.target != "air":
            continue
        arr = arrays[AIR_COMPONENTS[p.component]]
        scale = p.base if is_scaled(p) else (1.0,) * len(p.supports)
        for n, i in enumerate(p.supports):
            arr[air.index.index(i)] = vals[n] if p.each else vals[0] * scale[n]
    return replace(air, volume=arrays["volume"], area=arrays["area"])
