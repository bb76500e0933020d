"""Shared wording of the checks: margins and numbers with units in details."""

from __future__ import annotations

import math

import numpy as np

from eli_vib.analysis.modal import ModalResult


def upper_margin(value: float | None, limit: float | None) -> float | None:
    """``(limit - value) / limit``, None for a zero limit or a bad value."""
    if value is None or limit is None or limit == 0 or not math.isfinite(value):
        return None
    return (limit - value) / limit


def lower_margin(value: float | None, limit: float | None) -> float | None:
    """``(value - limit) / limit``, None for a zero limit or a bad value."""
    if value is None or limit is None or limit == 0 or not math.isfinite(value):
        return None
    return (value - limit) / limit


def num(x: float, *others: float | None) -> str:
    """Four significant digits, more if needed to tell ``x`` from ``others``."""
    digits = 4
    while digits < 15 and any(
        o is not None and o != x and f"{x:.{digits}g}" == f"{o:.{digits}g}"
        for o in others
    ):
        digits += 1
    return f"{x:.{digits}g}"


PREFIXES = ((1e-9, "n"), (1e-6, "µ"), (1e-3, "m"), (1.0, ""), (1e3, "k"))


def si(x: float, unit: str) -> str:
    """Value with an engineering prefix, e.g. ``3.12 µm/s``."""
    if not math.isfinite(x) or x == 0:
        return f"{x:g} {unit}"
    scale, prefix = PREFIXES[0]
    for s, p in PREFIXES:
        if abs(x) >= s:
            scale, prefix = s, p
    return f"{x / scale:.4g} {prefix}{unit}"


def pct(x: float) -> str:
    """A fraction as a percentage, three significant digits."""
    return f"{100.0 * x:.3g} %"


def mode_name(result: ModalResult, j: int) -> str:
    """``mode 3 (Z)``: a mode by its 1-based index and label."""
    return f"mode {j + 1} ({result.modes.labels[j]})"


def elastic(result: ModalResult) -> list[int]:
    """Indices of the modes with a natural frequency, ascending.

    Free (rigid-body) modes and unstable ones (the weight tips them over:
    ``Modes.unstable``) have none.
    """
    live = ~np.asarray(result.modes.rigid)
    if result.modes.unstable is not None:
        live &= ~np.asarray(result.modes.unstable)
    return [int(j) for j in np.flatnonzero(live)]


def unstable(result: ModalResult) -> list[int]:
    """Indices of the modes the weight tips over."""
    flags = result.modes.unstable
    return [] if flags is None else [int(j) for j in np.flatnonzero(flags)]
