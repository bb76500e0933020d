"""The options of ``eli-vib spectrum``: ``--periods`` and ``--damping``."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from eli_vib.errors import UsageError

FloatArray = npt.NDArray[np.float64]

MAX_PERIODS = 2000
"""Most periods of one spectrum."""
MAX_DAMPINGS = 10
"""Most damping ratios of one spectrum."""
MIN_PERIOD_S = 1e-4
"""Shortest period of a spectrum but 0 [s] (omega^2 of a shorter one
overflows long before: 1e-160 s printed nan)."""
MAX_PERIOD_S = 1e4
"""Longest period of a spectrum [s]."""
DEFAULT_PERIODS = "0.02:10:200"
"""Default ``--periods``: 200 log-spaced periods from 0.02 to 10 s."""
DEFAULT_DAMPING = "0.05"
"""Default ``--damping``: 5 % of critical."""


def _float(text: str, option: str, whole: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise UsageError(
            f"{option} {whole}: '{text.strip()}' is not a number"
        ) from None
    if not math.isfinite(v):
        raise UsageError(f"{option} {whole}: '{text.strip()}' is not a finite number")
    return v


def parse_periods(text: str, option: str = "--periods") -> FloatArray:
    """Periods of a spectrum from ``START:STOP:N`` or a list ``T1,T2,...`` [s].

    ``0.02:10:200`` gives 200 log-spaced periods from 0.02 to 10 s (both
    included); ``0.5,1,2`` gives those periods, sorted, each once. A listed
    period may be 0 (the rigid oscillator: PSA = PGA).

    Raises
    ------
    UsageError
        Text that is neither form, periods < 0, a range with START <= 0 or
        STOP <= START, N < 2, more than :data:`MAX_PERIODS` periods, a
        period but 0 outside :data:`MIN_PERIOD_S` to :data:`MAX_PERIOD_S`.
    """
    whole = text.strip()
    if not whole:
        raise UsageError(f"{option}: empty (expected START:STOP:N or T1,T2,...)")
    if ":" in whole:
        parts = whole.split(":")
        if len(parts) != 3:
            raise UsageError(
                f"{option} {whole}: expected START:STOP:N, e.g. 0.02:10:200 "
                "(N log-spaced periods from START to STOP seconds)"
            )
        start = _float(parts[0], option, whole)
        stop = _float(parts[1], option, whole)
        try:
            n = int(parts[2])
        except ValueError:
            raise UsageError(
                f"{option} {whole}: N must be a whole number (got '{parts[2].strip()}')"
            ) from None
        if start <= 0:
            raise UsageError(
                f"{option} {whole}: log-spaced periods need START > 0 "
                "(list 0 explicitly, e.g. 0,0.1,1, for the rigid oscillator)"
            )
        if stop <= start:
            raise UsageError(f"{option} {whole}: STOP must be above START")
        for v in (start, stop):
            _bounded(v, option, whole)
        if not 2 <= n <= MAX_PERIODS:
            raise UsageError(f"{option} {whole}: N must be from 2 to {MAX_PERIODS}")
        return np.geomspace(start, stop, n)
    values = [_float(p, option, whole) for p in whole.split(",")]
    if any(v < 0 for v in values):
        raise UsageError(f"{option} {whole}: periods must be >= 0 [s]")
    for v in values:
        if v != 0:
            _bounded(v, option, whole)
    # sorted and unique as np.unique gives them, without importing numpy.ma
    periods = np.array(sorted(set(values)), dtype=np.float64)
    if len(periods) > MAX_PERIODS:
        raise UsageError(f"{option} {whole}: at most {MAX_PERIODS} periods")
    return periods


def _bounded(period: float, option: str, whole: str) -> None:
    if not MIN_PERIOD_S <= period <= MAX_PERIOD_S:
        raise UsageError(
            f"{option} {whole}: a period must be 0 or from {MIN_PERIOD_S:g} to "
            f"{MAX_PERIOD_S:g} s (got {period:.3g})"
        )


def parse_damping(text: str, option: str = "--damping") -> FloatArray:
    """Damping ratios from ``0.02,0.05`` or ``2%,5%`` [-], sorted, each once.

    Raises
    ------
    UsageError
        Not numbers, ratios outside [0, 1), more than :data:`MAX_DAMPINGS`.
    """
    whole = text.strip()
    if not whole:
        raise UsageError(f"{option}: empty (expected ratios such as 0.02,0.05)")
    values = []
    for part in whole.split(","):
        p = part.strip()
        pct = p.endswith("%")
        v = _float(p[:-1] if pct else p, option, whole)
        v = v / 100 if pct else v
        if not 0 <= v < 1:
            hint = f"; for {v:g} % write {v / 100:g} or {v:g}%" if 1 <= v < 100 else ""
            raise UsageError(
                f"{option} {whole}: a damping ratio must be in [0, 1) (got {p}{hint})"
            )
        values.append(v)
    ratios = np.array(sorted(set(values)), dtype=np.float64)
    if len(ratios) > MAX_DAMPINGS:
        raise UsageError(f"{option} {whole}: at most {MAX_DAMPINGS} damping ratios")
    return ratios
