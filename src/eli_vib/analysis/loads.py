"""Total support loads: the static load under gravity plus a case's dynamic load.

A support's load is the force it exerts on the body along its own axes [N],
the sign of :attr:`eli_vib.analysis.modal.ModalResult.reactions`: positive
along own z is compression of an upright support. A load case (the seismic
case, a time history, a harmonic excitation) changes it by at least ``low``
and at most ``high`` (``low <= 0 <= high``); the total load then lies in
``[static + low, static + high]``. ``seismic`` and ``simulate`` report these
totals and ``check`` compares them with ``limits.support_load`` and the
supports' ``load_rating``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from eli_vib.design import System


@dataclass(frozen=True)
class LoadCase:
    """The range of the dynamic change of every support's load in one case.

    Attributes
    ----------
    name : str
        What the case is, for reports: ``"static"``, ``"seismic"``,
        ``"seismic, X+0.3Z"``, ``"simulate"``, ``"harmonic, 1-30 Hz"``.
    low, high : ndarray, shape (n_supports, 3)
        Smallest (<= 0) and largest (>= 0) change of each support's load
        along its own axes [N], compression positive along z.
    bound : bool
        The range is the symmetric bound ``+-peak`` of a response whose sign
        is not known (a peak combined over modes, an amplitude, or a time
        history whose samples were not kept).
    """

    name: str
    low: np.ndarray
    high: np.ndarray
    bound: bool = False


def static_case(n_supports: int) -> LoadCase:
    """The static load alone (no dynamic change)."""
    zero = np.zeros((n_supports, 3))
    return LoadCase("static", zero, zero)


def symmetric_case(name: str, amplitude: np.ndarray) -> LoadCase:
    """A case whose dynamic load swings by ``+-amplitude`` (n_supports, 3) [N]."""
    amp = np.abs(np.asarray(amplitude, dtype=float))
    return LoadCase(name, -amp, amp, bound=True)


def history_case(name: str, change: np.ndarray) -> LoadCase:
    """A case from the history of the load change, shape (n_samples, n, 3) [N].

    Its extremes are those of the samples (exact at the samples).
    """
    h = np.asarray(change, dtype=float)
    low = np.minimum(np.min(h, axis=0), 0.0) + 0.0  # + 0.0: no -0
    high = np.maximum(np.max(h, axis=0), 0.0)
    return LoadCase(name, low, high)


@dataclass(frozen=True)
class TotalLoads:
    """Static and total (static + dynamic) loads of every support, own axes [N].

    ``low``/``high`` are the extremes over the cases, ``low_case`` and
    ``high_case`` the index of the case that gives each (n_supports, 3).
    """

    static: np.ndarray
    low: np.ndarray
    high: np.ndarray
    low_case: np.ndarray
    high_case: np.ndarray
    cases: tuple[LoadCase, ...]


def total_loads(static: np.ndarray, cases: Sequence[LoadCase]) -> TotalLoads:
    """The extremes of ``static + change`` over the cases (static included).

    Parameters
    ----------
    static : ndarray, shape (n_supports, 3)
        Static load of each support along its own axes [N].
    cases : sequence of LoadCase
        The dynamic cases; the static load alone is always one of them.
    """
    s = np.asarray(static, dtype=float)
    every = (static_case(len(s)), *cases)
    with np.errstate(invalid="ignore"):  # inf - inf of an unbounded case
        lows = np.stack([s + c.low for c in every])
        highs = np.stack([s + c.high for c in every])
    lows = np.where(np.isnan(lows), -np.inf, lows)
    highs = np.where(np.isnan(highs), np.inf, highs)
    lo_i = np.argmin(lows, axis=0)
    hi_i = np.argmax(highs, axis=0)
    return TotalLoads(
        static=s,
        low=np.take_along_axis(lows, lo_i[None], axis=0)[0],
        high=np.take_along_axis(highs, hi_i[None], axis=0)[0],
        low_case=lo_i,
        high_case=hi_i,
        cases=every,
    )


def loads_payload(
    names: Sequence[str], static: np.ndarray | None, cases: Sequence[LoadCase]
) -> dict[str, dict[str, float | str]]:
    """Per support, along its own z: ``static``, ``min``, ``max`` [N] and cases.

    ``min_case``/``max_case`` name the case that gives each extreme. Empty
    without a static equilibrium (no static load to add to).
    """
    if static is None:
        return {}
    t = total_loads(static, cases)
    return {
        name: {
            "static": float(t.static[i, 2]),
            "min": float(t.low[i, 2]),
            "max": float(t.high[i, 2]),
            "min_case": t.cases[int(t.low_case[i, 2])].name,
            "max_case": t.cases[int(t.high_case[i, 2])].name,
        }
        for i, name in enumerate(names)
    }


def rating_doubts(system: System, reactions: np.ndarray | None) -> list[str]:
    """Supports whose static load (own z) is outside their ``load_rating``.

    For ``modal``'s warnings; ``check`` fails the same as a ``support_load``
    check (with the dynamic loads too).
    """
    if system.load_rating is None or reactions is None:
        return []
    out = []
    for name, (lo, hi), r in zip(
        system.support_names, system.load_rating, np.asarray(reactions), strict=True
    ):
        load = float(r[2])
        if lo is not None and load < lo:
            out.append(
                f"support '{name}' carries {load:.4g} N under gravity, below its "
                f"rated minimum of {lo:.4g} N (load_rating.min)"
            )
        if hi is not None and load > hi:
            out.append(
                f"support '{name}' carries {load:.4g} N under gravity, above its "
                f"rated maximum of {hi:.4g} N (load_rating.max)"
            )
    return out
