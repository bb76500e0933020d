"""Stability of a platform under its own weight: load factor, unstable motions, advice.

The load (geometric) stiffness of the static support forces
(:mod:`eli_vib.physics.gravity`) is negative on the rocking of a body whose
centre of mass is above its supports. :func:`assess` says whether the total
stiffness is positive definite, at what multiple of the weight it stops being
(the load factor), which motions diverge, how much gravity lowers the modes,
and what would make it stable: stiffer supports (exactly a factor on all of
them), a lower centre of mass or a wider support spacing.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from eli_vib.design import System
from eli_vib.physics.modal import Modes

CM_RULE = 2.0
"""The usual rule for air mounts: the narrowest support spacing at least
twice the height of the centre of mass above the supports."""
ADVICE_BELOW = 2.0
"""The critical CM height and spacing are searched for (bisection) only when
the load factor is below this: a platform far from tipping needs no advice."""


@dataclass(frozen=True, eq=False)
class UnstableMode:
    """A motion that the weight overturns."""

    mode: int
    """Mode number (1-based, ascending eigenvalue) of the total stiffness."""
    label: str
    """Its DOF label (``Y+phi_x`` ...)."""
    eigenvalue: float
    """``omega^2`` [1/s^2], negative."""

    @property
    def growth_rate(self) -> float:
        """Rate of the divergence ``sqrt(-omega^2)`` [1/s]."""
        return math.sqrt(-self.eigenvalue)


@dataclass(frozen=True, eq=False)
class Stability:
    """Static stability of a platform under its weight.

    Attributes
    ----------
    gravity_stiffness : bool
        Whether the modes include the load stiffness (``gravity_stiffness``
        of the platform file); stability is assessed either way.
    stable : bool
        The total stiffness is positive definite (load factor above 1).
    load_factor : float
        Multiple of the weight at which the platform tips [-]; inf when the
        weight only stiffens it.
    unstable_modes : tuple of UnstableMode
        The diverging motions.
    lowering : float
        Largest relative drop of a natural frequency by the load stiffness
        [-] (0.12: 12 % lower).
    stiffness_factor : float
        Factor on every support stiffness that puts the platform at its limit
        (load factor 1): ``1 / load_factor``.
    height_m, critical_height_m : float or None
        Height of the CM above the supports' mean load point, and the height
        at which the load factor would be 1 (None when not searched or none).
    spacing_m : float or None
        Narrowest spacing of the supports (the least width of their footprint
        in plan) [m].
    critical_spacing_factor : float or None
        Factor on the supports' plan positions (about the CM) at which the
        load factor would be 1.
    """

    gravity_stiffness: bool
    stable: bool
    load_factor: float
    unstable_modes: tuple[UnstableMode, ...] = ()
    lowering: float = 0.0
    stiffness_factor: float = 0.0
    height_m: float | None = None
    critical_height_m: float | None = None
    spacing_m: float | None = None
    critical_spacing_factor: float | None = None

    def advice(self, margin: float = 1.0) -> str:
        """What would bring the load factor to ``margin``, in words."""
        need = margin / self.load_factor if self.load_factor > 0 else math.inf
        parts = []
        if math.isfinite(need):
            parts.append(f"supports {need:.3g}x as stiff")
        if self.critical_height_m is not None and margin == 1.0:
            parts.append(
                f"the centre of mass at most {self.critical_height_m:.3g} m above "
                f"the supports (now {self.height_m:.3g} m)"
            )
        if self.critical_spacing_factor is not None and margin == 1.0:
            parts.append(
                f"the supports {self.critical_spacing_factor:.3g}x as far apart"
            )
        if not parts:
            return "needs the free direction that the weight overturns restrained"
        return "needs " + ", or ".join(parts)


def footprint_width(positions: np.ndarray) -> float | None:
    """Least width of the supports' footprint in plan [m] (None for < 2 points).

    The convex hull of the load points' (x, y); its least width is met
    across one of its edges. Collinear points give 0.
    """
    # distinct plan points (a set, not np.unique: that imports numpy.ma)
    plan = np.round(np.asarray(positions, float)[:, :2], 12) + 0.0
    pts = np.array(sorted({(float(x), float(y)) for x, y in plan}))
    if len(pts) < 2:
        return None
    hull = _hull(pts)
    if len(hull) < 3:
        return 0.0
    best = math.inf
    for i in range(len(hull)):
        p, q = hull[i], hull[(i + 1) % len(hull)]
        edge = q - p
        length = float(np.hypot(*edge))
        if length == 0:
            continue
        normal = np.array([-edge[1], edge[0]]) / length
        d = (hull - p) @ normal
        best = min(best, float(np.max(np.abs(d))))
    return best


def _hull(pts: np.ndarray) -> np.ndarray:
    """Convex hull (monotone chain), counter-clockwise, no repeated ends."""
    order = sorted(map(tuple, pts))

    def cross(
        o: tuple[float, ...], a: tuple[float, ...], b: tuple[float, ...]
    ) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, ...]] = []
    for p in order:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, ...]] = []
    for p in reversed(order):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def unstable_modes(modes: Modes) -> tuple[UnstableMode, ...]:
    """The modes of ``modes`` flagged unstable."""
    if modes.unstable is None or modes.eigenvalue is None:
        return ()
    return tuple(
        UnstableMode(int(j) + 1, modes.labels[j], float(modes.eigenvalue[j]))
        for j in np.flatnonzero(modes.unstable)
    )


FREE_RTOL = 1e-13
"""Eigenvalues below this fraction of the largest are free directions (0 Hz)
in :func:`frequencies_hz` (as in :mod:`eli_vib.physics.batch`)."""


def frequencies_hz(m: np.ndarray, k: np.ndarray) -> np.ndarray:
    """The six natural frequencies of ``(M, K)``, ascending [Hz] (no shapes).

    For the comparison of :func:`lowering` only: the modes themselves come
    from :func:`eli_vib.physics.modal.solve_modes`.
    """
    lower = np.linalg.cholesky(m)
    a = np.linalg.solve(lower, np.linalg.solve(lower, k).T)
    lam = np.linalg.eigvalsh(0.5 * (a + a.T))
    lam = np.where(lam <= FREE_RTOL * np.max(np.abs(lam)), 0.0, lam)
    return np.asarray(np.sqrt(lam) / (2.0 * np.pi))


def lowering(elastic_hz: np.ndarray, total: Modes) -> float:
    """Largest relative drop of the ascending frequencies by the load stiffness.

    ``elastic_hz``: the six frequencies of the supports' stiffness alone,
    ascending (free directions 0); ``total``: the modes with the load
    stiffness. The frequencies are paired in ascending order above the
    free modes of ``total``.
    """
    ft = np.sort(total.frequency_hz[~total.rigid])
    fe = np.sort(np.asarray(elastic_hz, dtype=float))[len(elastic_hz) - ft.size :]
    if ft.size == 0:
        return 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        drop = np.where(fe > 0, 1.0 - ft / fe, 0.0)
    return float(max(np.max(drop), 0.0))


def cm_height(system: System) -> float | None:
    """Height of the CM above the supports' mean load point [m], None if below."""
    h = -float(np.mean(system.positions[:, 2]))
    return h if h > 0 else None


def critical_height(
    system: System, factor_of: Callable[[System], float], load_factor: float
) -> float | None:
    """CM height above the supports at which the load factor is 1 (bisection).

    The supports are moved down (or up) together relative to the CM; None
    when the load factor does not cross 1 within a 100-fold change of the
    height.
    """
    h = cm_height(system)
    if h is None:
        return None

    def at(height: float) -> float:
        shifted = system.positions.copy()
        shifted[:, 2] -= height - h
        return factor_of(replace(system, positions=shifted, symmetric=None)) - 1.0

    lo, hi = (h, 100.0 * h) if load_factor > 1 else (h / 100.0, h)
    return _bisect(at, lo, hi, rising=False)


def critical_spacing(
    system: System, factor_of: Callable[[System], float], load_factor: float
) -> float | None:
    """Factor on the supports' plan positions that puts the load factor at 1."""

    def at(s: float) -> float:
        scaled = system.positions.copy()
        scaled[:, :2] *= s
        return factor_of(replace(system, positions=scaled, symmetric=None)) - 1.0

    lo, hi = (0.01, 1.0) if load_factor > 1 else (1.0, 100.0)
    return _bisect(at, lo, hi, rising=True)


def _bisect(
    at: Callable[[float], float], lo: float, hi: float, *, rising: bool
) -> float | None:
    """The root of ``at`` in [lo, hi] by geometric bisection to 1e-9, else None.

    None when ``at`` has the same sign at both ends or cannot be evaluated
    (nan: a moved layout without static equilibrium).
    """
    f_lo, f_hi = at(lo), at(hi)
    if not (f_lo * f_hi <= 0):  # same sign, or nan
        return None
    for _ in range(60):
        mid = math.sqrt(lo * hi)
        f_mid = at(mid)
        if math.isnan(f_mid):
            return None
        if (f_mid > 0) is rising:
            hi = mid
        else:
            lo = mid
        if hi - lo <= 1e-9 * hi:
            break
    return 0.5 * (lo + hi)
