"""Outputs of a time-domain simulation: series, peaks, RMS values, channels.

What :func:`eli_vib.physics.transient.simulate` returns (``TransientResult``
of ``Series``) and how it gathers them block by block (``Collector`` and
``Outputs``: the body's DOF, named points and supports, with the history
kept or only running peaks and sums of squares).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from eli_vib import AXES, DOF_NAMES
from eli_vib.design import System
from eli_vib.physics import air
from eli_vib.physics.arrays import FloatArray
from eli_vib.physics.rigid_body import point_transform


@dataclass(frozen=True)
class Series:
    """One output quantity: its history (optional), peaks and RMS per component.

    Attributes
    ----------
    history : ndarray, shape (n_steps + 1, *shape), or None
        The samples at ``t_k = k dt``; None when not kept (``history=False``).
    peak : ndarray, shape ``shape``
        Largest ``|value|`` over the samples.
    time_s : ndarray, shape ``shape``
        Time of that peak [s] (first sample where it occurs).
    rms : ndarray, shape ``shape``
        Root mean square over the duration ``n_steps dt`` (trapezoidal rule
        on the samples; the value itself at ``n_steps = 0``).
    high, low : ndarray, shape ``shape``, or None
        Largest and smallest signed value over the samples (kept whether or
        not the history is).
    """

    history: FloatArray | None
    peak: FloatArray
    time_s: FloatArray
    rms: FloatArray
    high: FloatArray | None = None
    low: FloatArray | None = None


class Channel(NamedTuple):
    """One scalar series of a :class:`TransientResult`, for writers."""

    quantity: str
    """``displacement``, ``velocity``, ``acceleration``, ``point_displacement``,
    ``point_acceleration``, ``support_stroke`` or ``support_force``."""
    item: str
    """Point or support name; ``""`` for the body's DOF."""
    component: str
    """DOF name (``X`` ... ``phi_z``) or axis (``x``, ``y``, ``z``)."""
    peak: float
    time_s: float
    rms: float
    history: FloatArray | None
    """The samples (a view), or None when not kept."""


@dataclass(frozen=True)
class TransientResult:
    """Response histories, peaks and RMS values of :func:`simulate`.

    Attributes
    ----------
    dt : float
        Time step [s].
    n_steps : int
        Number of steps; the samples are at ``t_k = k dt``, ``k = 0 ..
        n_steps``.
    displacement : Series
        Displacement of the body relative to the floor, ``x = q - u_g``,
        shape (6,) per sample [m, rad] (DOF order ``X ... phi_z``).
    velocity : Series
        Relative velocity ``x'`` [m/s, rad/s].
    acceleration : Series
        Absolute acceleration ``q'' = x'' + a_g`` [m/s^2, rad/s^2].
    point_displacement : dict of str to Series
        Per point, relative displacement ``G(r) x`` along body x, y, z [m].
    point_acceleration : dict of str to Series
        Per point, absolute acceleration ``G(r) q''`` along x, y, z [m/s^2].
    support_names : tuple of str
        Names of the supports (empty without ``supports``).
    support_stroke : Series or None
        Deformation of each support along its own axes,
        ``R_i^T G(r_i) x``, shape (n_supports, 3) per sample [m].
    support_force : Series or None
        Force each support carries along its own axes, ``k stroke + c
        stroke'`` [N]: positive when the body pulls the support's top along
        the support's +axis (tension of an upright spring), the opposite
        sign of :func:`eli_vib.physics.rigid_body.support_reactions`. It is
        the dynamic part (about static equilibrium); modal damping ratios
        and rotational stiffness are not in it.
    """

    dt: float
    n_steps: int
    displacement: Series
    velocity: Series
    acceleration: Series
    point_displacement: dict[str, Series] = field(default_factory=dict)
    point_acceleration: dict[str, Series] = field(default_factory=dict)
    support_names: tuple[str, ...] = ()
    support_stroke: Series | None = None
    support_force: Series | None = None

    @property
    def time_s(self) -> FloatArray:
        """Sample times ``k dt`` [s], shape (n_steps + 1,) (made on request)."""
        return np.arange(self.n_steps + 1) * self.dt

    @property
    def duration_s(self) -> float:
        """``n_steps dt`` [s]."""
        return self.n_steps * self.dt

    def channels(self) -> Iterator[Channel]:
        """Every scalar series in report order: DOF, points, supports.

        Yields
        ------
        Channel
        """
        for quantity in ("displacement", "velocity", "acceleration"):
            s: Series = getattr(self, quantity)
            for j, dof in enumerate(DOF_NAMES):
                yield _channel(quantity, "", dof, s, (j,))
        for quantity, table in (
            ("point_displacement", self.point_displacement),
            ("point_acceleration", self.point_acceleration),
        ):
            for name, s in table.items():
                for j, axis in enumerate(AXES):
                    yield _channel(quantity, name, axis, s, (j,))
        for quantity, sup in (
            ("support_stroke", self.support_stroke),
            ("support_force", self.support_force),
        ):
            if sup is None:
                continue
            for i, name in enumerate(self.support_names):
                for j, axis in enumerate(AXES):
                    yield _channel(quantity, name, axis, sup, (i, j))


def _channel(
    quantity: str, item: str, component: str, s: Series, at: tuple[int, ...]
) -> Channel:
    """One component of a :class:`Series` as a :class:`Channel`."""
    index: tuple[Any, ...] = (slice(None), *at)
    hist = None if s.history is None else s.history[index]
    return Channel(
        quantity,
        item,
        component,
        float(s.peak[at]),
        float(s.time_s[at]),
        float(s.rms[at]),
        hist,
    )


class Collector:
    """Running peaks and trapezoidal sums of squares, and the history if kept.

    Blocks come component-major, shape (*shape, n): reductions run along
    the contiguous time axis. A kept history is stored the same way and
    handed out as a time-major view, shape (n_samples, *shape).
    """

    def __init__(self, shape: tuple[int, ...], n_samples: int, keep: bool) -> None:
        self.store = np.empty((*shape, n_samples)) if keep else None
        self.peak = np.full(shape, -1.0)
        self.at = np.zeros(shape, dtype=np.intp)
        self.sumsq = np.zeros(shape)
        self.high = np.full(shape, -np.inf)
        self.low = np.full(shape, np.inf)
        self.first: FloatArray = np.zeros(shape)
        self.last: FloatArray = np.zeros(shape)

    def add(self, k0: int, block: FloatArray) -> None:
        """Take samples ``k0 .. k0 + n - 1`` of a block shaped (*shape, n)."""
        hi, lo = block.max(axis=-1), block.min(axis=-1)
        np.maximum(self.high, hi, out=self.high)
        np.minimum(self.low, lo, out=self.low)
        top = np.abs(np.maximum(hi, -lo))  # no -0
        if not np.all(np.isfinite(top)):
            # never a NaN history nor a sentinel peak (-1 at t = 0)
            raise OverflowError(
                "the response is beyond double precision (an input or a time "
                "step of absurd magnitude)"
            )
        if self.store is not None:
            self.store[..., k0 : k0 + block.shape[-1]] = block
        better = top > self.peak
        if np.any(better):
            # The time of a new peak: rare once the response has built up.
            i = np.argmax(np.abs(block[better]), axis=-1)
            self.at[better] = i + k0
            self.peak[better] = top[better]
        self.sumsq += np.einsum("...k,...k->...", block, block)
        if k0 == 0:
            self.first = block[..., 0].copy()
        self.last = block[..., -1].copy()

    def series(self, n_steps: int, dt: float) -> Series:
        """The finished :class:`Series`."""
        if n_steps == 0:
            rms = np.abs(self.first)
        else:
            # Trapezoidal rule: the end samples weigh 1/2.
            total = self.sumsq - 0.5 * (self.first**2 + self.last**2)
            rms = np.sqrt(np.maximum(total, 0.0) / n_steps)
        history = None if self.store is None else np.moveaxis(self.store, -1, 0)
        return Series(
            history=history,
            peak=self.peak,
            time_s=self.at * dt,
            rms=rms,
            high=self.high + 0.0,
            low=self.low + 0.0,
        )


class Outputs:
    """The collectors of one run: DOF, named points and supports.

    Parameters
    ----------
    points : mapping of str to array_like, shape (3,), or None
        Named body points relative to the CM [m].
    supports : System or None
        The platform whose supports' strokes and forces are reported.
    total : int
        Samples of the run.
    history : bool
        Keep every sample.
    """

    def __init__(
        self,
        points: Mapping[str, ArrayLike] | None,
        supports: System | None,
        total: int,
        history: bool,
    ) -> None:
        self.points = {
            name: point_transform(np.asarray(r, dtype=float))
            for name, r in (points or {}).items()
        }
        self.names: tuple[str, ...] = ()
        self.rows = np.zeros((0, 6))
        self.ks = self.cs = np.zeros((0, 1))
        self.k_rows: FloatArray | None = None
        if supports is not None:
            g_sup = point_transform(supports.positions)  # (n_s, 3, 6)
            rows = np.einsum("nja,njk->nak", supports.rotations, g_sup)
            self.rows = rows.reshape(-1, 6)
            self.ks = np.asarray(supports.k, dtype=float).reshape(-1, 1)
            self.cs = np.asarray(supports.c, dtype=float).reshape(-1, 1)
            if supports.air is not None:
                # an air spring's force follows its valve's shared pressure
                self.k_rows = air.force_rows(supports).reshape(-1, 6)
            self.names = tuple(supports.support_names)
        self.dof = [Collector((6,), total, history) for _ in range(3)]
        self.p_disp = {name: Collector((3,), total, history) for name in self.points}
        self.p_acc = {name: Collector((3,), total, history) for name in self.points}
        n_sup = len(self.names)
        self.sup = (
            None
            if supports is None
            else (
                Collector((n_sup, 3), total, history),
                Collector((n_sup, 3), total, history),
            )
        )

    def add(self, k0: int, x: FloatArray, v: FloatArray, a: FloatArray) -> None:
        """Take samples ``k0 ..`` of ``x, x', q''``, each (6, n)."""
        for c, block in zip(self.dof, (x, v, a), strict=True):
            c.add(k0, block)
        for name, gmat in self.points.items():
            self.p_disp[name].add(k0, gmat @ x)
            self.p_acc[name].add(k0, gmat @ a)
        if self.sup is not None:
            shape = (len(self.names), 3, x.shape[1])
            stroke = self.rows @ x  # R_i^T G(r_i) x, (3 n_s, n), own axes
            spring = self.ks * stroke if self.k_rows is None else self.k_rows @ x
            carried = spring + self.cs * (self.rows @ v)
            self.sup[0].add(k0, stroke.reshape(shape))
            self.sup[1].add(k0, carried.reshape(shape))

    def result(self, n: int, h: float) -> TransientResult:
        """The finished :class:`TransientResult` of ``n`` steps of ``h`` [s]."""
        disp, vel, acc = (c.series(n, h) for c in self.dof)
        return TransientResult(
            dt=h,
            n_steps=n,
            displacement=disp,
            velocity=vel,
            acceleration=acc,
            point_displacement={k: c.series(n, h) for k, c in self.p_disp.items()},
            point_acceleration={k: c.series(n, h) for k, c in self.p_acc.items()},
            support_names=self.names,
            support_stroke=None if self.sup is None else self.sup[0].series(n, h),
            support_force=None if self.sup is None else self.sup[1].series(n, h),
        )
