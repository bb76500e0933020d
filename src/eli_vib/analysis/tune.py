"""Values inside bounds that pass every check with the largest margin: ``eli-vib tune``.

The objective is the worst-case margin of the verdicts (the smallest
relative margin over every check, negative when one fails), evaluated for a
whole population at once by the batched kernel; ``scipy.optimize.
differential_evolution`` (seeded, vectorised, no gradient polish: the worst
margin is not smooth) maximises it. Cases whose values make no platform
count as the worst possible.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from eli_vib.analysis.study import Screen, Verdicts, evaluate
from eli_vib.design import StudyBase, StudyParameter

PENALTY = 1e6
"""Worst margin of a case that fails a check without a margin (a free
mode, tension, no equilibrium)."""
INVALID = 1e9
"""Worst margin of a case whose values make no platform."""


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

    -PENALTY for a failure without a margin, -INVALID for values that make
    no platform.
    """
    result = evaluate(
        base,
        params,
        values,
        verdicts=verdicts,
        needs_shapes=needs_shapes,
        screen=screen,
    )
    worst = result.worst_margin
    assert worst is not None
    w = np.where(np.isnan(worst), 0.0, worst)
    w = np.where(np.isneginf(w), -PENALTY, w)
    return np.where(result.valid, w, -INVALID)


def tune(
    base: StudyBase,
    params: Sequence[StudyParameter],
    bounds: Sequence[tuple[float, float]],
    verdicts: Verdicts,
    *,
    needs_shapes: bool = False,
    screen: Screen | None = None,
    seed: int | None = 0,
    maxiter: int = 300,
    progress: Callable[[int, int], None] | None = None,
) -> TuneResult:
    """Maximise the worst-case margin over the box ``bounds``.

    ``progress`` is called with (generation, most generations) as the
    search goes.
    """
    from scipy.optimize import differential_evolution  # deferred: tune only

    count = [0]

    def objective(x: np.ndarray) -> np.ndarray:
        cases = np.atleast_2d(np.asarray(x, dtype=float).T)  # (S, P)
        if cases.shape[1] != len(params):
            cases = cases.T
        count[0] += cases.shape[0]
        return -worst_margins(base, params, cases, verdicts, needs_shapes, screen)

    generation = [0]

    def step(*_: object, **__: object) -> bool:
        generation[0] += 1
        if progress is not None:
            progress(generation[0], maxiter)
        return False  # go on

    res = differential_evolution(
        objective,
        bounds=list(bounds),
        seed=seed,
        vectorized=True,
        updating="deferred",
        polish=False,
        maxiter=maxiter,
        tol=1e-8,
        atol=1e-10,
        init="sobol",
        callback=step,
    )
    best = np.asarray(res.x, dtype=float)
    final = worst_margins(base, params, best[None, :], verdicts, needs_shapes, screen)
    return TuneResult(
        values=best,
        worst_margin=float(final[0]),
        evaluations=count[0],
        converged=bool(res.success),
        message=str(res.message),
    )
