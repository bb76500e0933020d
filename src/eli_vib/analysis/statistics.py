"""Statistics of a tolerance study: per mode index, per tracked mode, failures.

The frequencies' mean, standard deviation and percentiles over the valid
samples, by mode index (ascending in each case) and, where the modes were
tracked (:mod:`eli_vib.analysis.tracking`), by the base design's modes;
each check's failure probability with its 95 % Wilson interval.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from eli_vib.analysis.study import StudyResult

PERCENTILES = (1, 5, 50, 95, 99)
Z95 = 1.959963984540054
"""Two-sided 95 % normal quantile (Wilson interval)."""


def wilson(failures: int, n: int) -> tuple[float, float]:
    """95 % Wilson score interval of a probability from ``failures`` of ``n``."""
    if n == 0:
        return (0.0, 1.0)
    p = failures / n
    z2 = Z95 * Z95
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = Z95 * np.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    return (max(0.0, float(centre - half)), min(1.0, float(centre + half)))


@dataclass(frozen=True)
class ToleranceSummary:
    """Statistics of a tolerance study over its valid samples."""

    samples: int
    valid: int
    mean: np.ndarray
    std: np.ndarray
    percentiles: dict[int, np.ndarray]
    failure_probability: dict[str, float]
    """``any`` and each check's name."""
    interval: dict[str, tuple[float, float]]
    """95 % Wilson interval of each probability."""
    unstable: int = 0
    """Valid samples that tip over under their weight (load factor <= 1)."""
    instability_probability: float = 0.0
    """``unstable / valid``."""
    instability_interval: tuple[float, float] = (0.0, 1.0)
    """Its 95 % Wilson interval."""
    modes: tuple[ModeStatistics, ...] = ()
    """Per tracked mode (the base design's order), when the modes were tracked."""


@dataclass(frozen=True)
class ModeStatistics:
    """A tracked mode's frequency over the valid cases [Hz]."""

    mode: int
    """1-based, in the base design's order."""
    label: str
    mean: float
    std: float
    percentiles: dict[int, float]
    ambiguous_fraction: float
    """Valid cases whose pairing with this mode was ambiguous."""


def mode_statistics(
    result: StudyResult,
    by_index: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> tuple[ModeStatistics, ...]:
    """Statistics per tracked mode (empty when the modes were not tracked).

    ``by_index``: (valid frequencies (n, 6), mean, std, percentile table)
    by mode index, as :func:`summarise` has them: a tracked mode that is one
    index in every case (no crossing) takes that index's statistics, so
    only the modes that do cross are partitioned again (the same numbers).
    """
    if result.tracked_hz is None or result.ambiguous is None:
        return ()
    ok = result.valid
    every = bool(ok.all())  # no copy of a million rows
    t = result.tracked_hz if every else result.tracked_hz[ok]
    unsure_rows = result.ambiguous if every else result.ambiguous[ok]
    n = len(t)
    mean = np.full(6, np.nan)
    std = np.full(6, np.nan)
    table = np.full((len(PERCENTILES), 6), np.nan)
    unsure = unsure_rows.mean(axis=0) if n else np.full(6, np.nan)
    fresh = list(range(6))
    if by_index is not None and n:
        f, f_mean, f_std, f_table = by_index
        fresh = []
        for i in range(6):
            same = _same_column(t[:, i], f, i)
            if same is None:
                fresh.append(i)
            else:
                mean[i], std[i], table[:, i] = (
                    f_mean[same],
                    f_std[same],
                    f_table[:, same],
                )
    if fresh and n:
        part = t[:, fresh]
        table[:, fresh] = np.percentile(part, list(PERCENTILES), axis=0)
        mean[fresh] = part.mean(axis=0)
        if n > 1:
            std[fresh] = part.std(axis=0, ddof=1)
    labels = result.mode_labels or tuple(f"mode {j + 1}" for j in range(6))
    return tuple(
        ModeStatistics(
            j + 1,
            labels[j],
            float(mean[j]),
            float(std[j]),
            {q: float(table[k, j]) for k, q in enumerate(PERCENTILES)},
            float(unsure[j]),
        )
        for j in range(6)
    )


def _same_column(column: np.ndarray, f: np.ndarray, first: int) -> int | None:
    """The index of ``f``'s column equal to ``column`` in every case, or None."""
    for j in (first, *(k for k in range(f.shape[1]) if k != first)):
        head = min(len(column), 1024)  # most columns differ in the first rows
        if np.array_equal(column[:head], f[:head, j]) and np.array_equal(
            column, f[:, j]
        ):
            return j
    return None


def summarise(result: StudyResult) -> ToleranceSummary:
    """Mean, standard deviation and percentiles per mode; failure probabilities."""
    ok = result.valid
    f = result.frequency_hz[ok]
    n = int(ok.sum())
    if n:  # one partition for all five percentiles
        table = np.percentile(f, list(PERCENTILES), axis=0)
        pct = {q: table[k] for k, q in enumerate(PERCENTILES)}
    else:
        pct = {q: np.full(6, np.nan) for q in PERCENTILES}
    prob: dict[str, float] = {}
    ci: dict[str, tuple[float, float]] = {}
    if result.fail_counts is not None and result.case_passed is not None and n:
        fails = int(np.sum(~result.case_passed[ok]))
        prob["any"], ci["any"] = fails / n, wilson(fails, n)
        for name, k in zip(result.check_names, result.fail_counts, strict=True):
            prob[name], ci[name] = int(k) / n, wilson(int(k), n)
    unstable = int(np.sum(result.unstable))
    mean = f.mean(axis=0) if n else np.full(6, np.nan)
    std = f.std(axis=0, ddof=1) if n > 1 else np.full(6, np.nan)
    table6 = np.array([pct[q] for q in PERCENTILES])
    return ToleranceSummary(
        unstable=unstable,
        instability_probability=unstable / n if n else 0.0,
        instability_interval=wilson(unstable, n),
        samples=len(ok),
        valid=n,
        mean=mean,
        std=std,
        percentiles=pct,
        failure_probability=prob,
        interval=ci,
        modes=mode_statistics(result, (f, mean, std, table6)),
    )
