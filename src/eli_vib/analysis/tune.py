"""Values inside bounds that pass every check with the largest margin: ``eli-vib tune``.

The objective is the worst-case margin of the verdicts (the smallest
relative margin over every check, negative when one fails), evaluated for a
whole population at once by the batched kernel; ``scipy.optimize.
differential_evolution`` (seeded, vectorised, no gradient polish: the worst
margin is not smooth) maximises it. The built-in stability check is among
the verdicts (margin ``load_factor / min_load_factor - 1``), and an unstable
case ranks below every stable one. Cases whose values make no platform
count as the worst possible. A platform the batched kernel cannot evaluate
(air springs, stiffness tables) is searched with an ``evaluator`` of the
same cases: the full analysis and checks of each candidate
(:func:`eli_vib.checks.batch.evaluate_designs`).
"""

from __future__ import annotations

import itertools
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from eli_vib.analysis.study import Screen, StudyResult, Verdicts, evaluate
from eli_vib.design import StudyBase, StudyParameter

if TYPE_CHECKING:
    from eli_vib.analysis.tune_catalog import CatalogSearch

STABILITY = "stability: load factor"
"""The built-in stability check's column (``checks.stability.NAME``)."""

PENALTY = 1e6
"""Worst margin of a case that fails a check without a margin (a free
mode, tension, no equilibrium), and about that of a case short of the
stability margin (``limits.stability_min_load_factor``, unstable or not):
``-PENALTY`` plus its stability margin, so the search is led back to the
margin, and a case that meets it always ranks above one that does not."""
INVALID = 1e9
"""Worst margin of a case whose values make no platform."""
CONSTRAINED = 1e7
"""Worst margin of a case that breaks a ``--constraint``: ``-CONSTRAINED``
less its relative miss (clipped at :data:`MAX_MISS`): below every case that
keeps them, above every case that makes no platform, led back by the miss."""
MAX_MISS = 1e8
BOUND_RTOL = 1e-3
"""A tuned value this close to a bound (relative to the bound span) is warned."""
POPSIZE = 15
"""Population of the search per free parameter (scipy's default)."""


@dataclass(frozen=True)
class TuneResult:
    """The best values found and their worst margin."""

    values: np.ndarray
    """(P,) the parameters' values."""
    worst_margin: float
    evaluations: int
    converged: bool
    message: str


def worst_margins(
    base: StudyBase,
    params: Sequence[StudyParameter],
    values: np.ndarray,
    verdicts: Verdicts,
    needs_shapes: bool,
    screen: Screen | None,
) -> np.ndarray:
    """(N,) the worst margin of each case.

    -PENALTY for a failure without a margin, about that short of the
    stability margin (:data:`PENALTY`), -INVALID for values that make no
    platform.
    """
    result = evaluate(
        base,
        params,
        values,
        verdicts=verdicts,
        needs_shapes=needs_shapes,
        screen=screen,
        keep=True,
    )
    return margins_of(result)


def margins_of(result: StudyResult) -> np.ndarray:
    """(N,) the worst margin of each case of a study with limits (kept columns).

    As :func:`worst_margins` ranks them: -PENALTY for a failure without a
    margin, about that short of the stability margin, -INVALID for values
    that make no platform.
    """
    worst = result.worst_margin
    assert worst is not None
    w = np.where(np.isnan(worst), 0.0, worst)
    w = np.where(np.isneginf(w), -PENALTY, w)
    if STABILITY in result.check_names and result.margin is not None:
        # short of the stability margin (unstable a fortiori): below every
        # case that meets it, led back by that margin (none: it falls)
        c = result.check_names.index(STABILITY)
        assert result.passed is not None
        short = ~result.passed[:, c]
        lead = np.nan_to_num(result.margin[:, c], nan=-1.0)
        w = np.where(short, -PENALTY + np.minimum(lead, 0.0), w)
    return np.where(result.valid, w, -INVALID)


Evaluator = Callable[[np.ndarray], StudyResult]
"""``values (N, P) -> StudyResult`` with limits and kept columns."""
Violation = Callable[[np.ndarray], np.ndarray]
"""``values (N, P) -> (N,)``: 0 where the constraints hold, else the miss."""


def constrained(margins: np.ndarray, miss: np.ndarray) -> np.ndarray:
    """The margins with a case off a constraint ranked below every case on them."""
    off = miss > 0
    return np.where(off, -CONSTRAINED - np.minimum(miss, MAX_MISS), margins)


def at_bounds(
    values: Sequence[float],
    bounds: Sequence[tuple[float, float]],
    rtol: float = BOUND_RTOL,
) -> list[tuple[int, str]]:
    """(index, "lower" or "upper") of each value on or within ``rtol`` of a bound.

    ``rtol`` is relative to the bound span ``HI - LO``: an optimum there is
    likely outside the bounds (widen them).
    """
    out = []
    for i, (v, (lo, hi)) in enumerate(zip(values, bounds, strict=True)):
        near = rtol * (hi - lo)
        if v - lo <= near:
            out.append((i, "lower"))
        elif hi - v <= near:
            out.append((i, "upper"))
    return out


def initial_population(
    bounds: Sequence[tuple[float, float]],
    start: np.ndarray | None,
    seed: int | None,
) -> np.ndarray | str:
    """The first generation: a scrambled Sobol' set, the input design among it.

    ``start`` (a point inside the bounds, the design as given) replaces the
    last point, so the search begins no worse than it. None: scipy's own.
    """
    if start is None:
        return "sobol"
    from scipy.stats import qmc  # deferred: tune only

    d = len(bounds)
    lo = np.array([b[0] for b in bounds])
    hi = np.array([b[1] for b in bounds])
    with warnings.catch_warnings():  # Sobol's balance wants 2^m points: fine
        warnings.simplefilter("ignore")
        u = qmc.Sobol(d, scramble=True, seed=seed).random(POPSIZE * d)
    pop = lo + u * (hi - lo)
    pop[-1] = start
    return pop


def tune(
    base: StudyBase,
    params: Sequence[StudyParameter],
    bounds: Sequence[tuple[float, float]],
    verdicts: Verdicts | None,
    *,
    needs_shapes: bool = False,
    screen: Screen | None = None,
    seed: int | None = 0,
    maxiter: int = 300,
    progress: Callable[[int, int], None] | None = None,
    digits: int | None = None,
    evaluator: Evaluator | None = None,
    violation: Violation | None = None,
    start: np.ndarray | None = None,
    catalog: CatalogSearch | None = None,
) -> TuneResult:
    """Maximise the worst-case margin over the box ``bounds``.

    ``progress`` is called with (generation, most generations) as the
    search goes. ``digits``: the values returned have that many significant
    digits, each rounded down or up, whichever combination inside the
    bounds has the best worst margin (an optimum on a limit, the stability
    margin say, stays on its side of it). ``evaluator``: evaluates the
    candidates instead of the batched kernel (``verdicts`` then unused).
    ``violation``: the constraints' miss of each case (a case off them
    ranks below every case on them, :func:`constrained`). ``start``: the
    design as given, in the first generation when inside the bounds.
    ``catalog``: a type per support group too, as integer variables after
    the free ones (``values`` then ends with the type indices; ``start``
    unused: the input is no catalog choice).
    """
    from scipy.optimize import differential_evolution  # deferred: tune only

    count = [0]
    n_free = len(params)
    box = list(bounds)
    integrality = None
    if catalog is not None:
        # one type: (0, 1) clipped to it (scipy wants LO < HI)
        box += [(0.0, float(max(catalog.n_types - 1, 1)))] * len(catalog.groups)
        integrality = [False] * n_free + [True] * len(catalog.groups)
        start = None

    def margins(cases: np.ndarray) -> np.ndarray:
        if catalog is not None:
            assert verdicts is not None, "a catalog needs the batched verdicts"
            idx = np.clip(np.rint(cases[:, n_free:]), 0, catalog.n_types - 1)
            w = catalog.margins(
                base,
                params,
                cases[:, :n_free],
                idx.astype(int),
                verdicts,
                needs_shapes,
                screen,
            )
        elif evaluator is not None:
            w = margins_of(evaluator(cases))
        else:
            assert verdicts is not None, "give verdicts or an evaluator"
            w = worst_margins(base, params, cases, verdicts, needs_shapes, screen)
        if violation is None:
            return w
        return constrained(w, violation(cases[:, :n_free]))

    def objective(x: np.ndarray) -> np.ndarray:
        cases = np.atleast_2d(np.asarray(x, dtype=float).T)  # (S, P)
        if cases.shape[1] != len(box):
            cases = cases.T
        count[0] += cases.shape[0]
        return -margins(cases)

    generation = [0]

    def step(*_: object, **__: object) -> bool:
        generation[0] += 1
        if progress is not None:
            progress(generation[0], maxiter)
        return False  # go on

    res = differential_evolution(
        objective,
        bounds=box,
        seed=seed,
        vectorized=True,
        updating="deferred",
        polish=False,
        maxiter=maxiter,
        tol=1e-8,
        atol=1e-10,
        init=initial_population(box, _inside(start, box), seed),
        callback=step,
        integrality=integrality,
    )
    best = np.asarray(res.x, dtype=float)
    cases = best[None, :] if digits is None else rounded(best, box, digits)
    if catalog is not None:  # the type indices as they are
        top = catalog.n_types - 1
        cases[:, n_free:] = np.clip(np.rint(best[n_free:]), 0, top)
    final = margins(cases)
    pick = int(np.argmax(final))  # the first of the best (ties: as rounded)
    return TuneResult(
        values=cases[pick],
        worst_margin=float(final[pick]),
        evaluations=count[0],
        converged=bool(res.success),
        message=str(res.message),
    )


def _inside(
    start: np.ndarray | None, bounds: Sequence[tuple[float, float]]
) -> np.ndarray | None:
    """``start`` if it lies inside the bounds, else None."""
    if start is None:
        return None
    x = np.asarray(start, dtype=float)
    lo, hi = np.array(bounds, dtype=float).T
    return x if bool(np.all((x >= lo) & (x <= hi))) else None


def rounded(
    x: np.ndarray, bounds: Sequence[tuple[float, float]], digits: int
) -> np.ndarray:
    """Every way of rounding ``x`` to ``digits`` significant digits (down or up).

    (C, P): the nearest rounding first, then the others; values outside the
    bounds are left out (the nearest is always kept).
    """
    options = []
    for v, (lo, hi) in zip(x, bounds, strict=True):
        near = float(f"{v:.{digits - 1}e}")
        if v == 0.0:
            options.append([near])
            continue
        step = 10.0 ** (np.floor(np.log10(abs(v))) - digits + 1)
        down, up = (
            float(f"{v - step / 2:.{digits - 1}e}"),
            float(f"{v + step / 2:.{digits - 1}e}"),
        )
        each = [near] + [c for c in (down, up) if c != near and lo <= c <= hi]
        options.append(list(dict.fromkeys(each)))
    return np.array(list(itertools.product(*options)), dtype=float)
