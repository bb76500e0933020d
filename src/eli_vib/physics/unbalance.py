"""Rotating unbalance: ISO 21940-11 balance grades and the force ``m e omega^2``.

A rotor of mass ``m`` whose centre of mass sits ``e`` off its shaft, turning
at ``omega`` [rad/s], pulls on its bearings with a force of constant size
``U omega^2`` (``U = m e`` [kg m], the unbalance) that turns with the shaft,
in the plane normal to the shaft axis. With the harmonic convention of every
eli-vib input (a quantity ``x(t) = Re(X e^{i omega t})``; the phase of ``X``
is a lead), a force turning counter-clockwise seen from the tip of ``+axis``
(``ccw``, right-handed about ``+axis``) is, along the two in-plane axes
``(u, v)`` taken in cyclic order (``z``: ``(x, y)``, ``x``: ``(y, z)``,
``y``: ``(z, x)``)::

    F_u = U omega^2 e^{i phi},   F_v = -i U omega^2 e^{i phi}

so ``F(t) = U omega^2 (cos(omega t + phi), sin(omega t + phi))``: at
``t = 0`` the heavy spot is at angle ``phi`` from ``+u`` towards ``+v``.
Clockwise (``cw``) flips the sign of ``F_v``. Two components 90 degrees
apart, one frequency: the response is linear, so the two are solved as two
harmonic forces.

ISO 21940-11 (formerly ISO 1940-1) grades a rigid rotor's balance quality by
``G = e_per omega_max`` [mm/s]: the permissible residual unbalance of a rotor
of mass ``m`` at its maximum service speed ``omega_max`` is
``U_per = m G / omega_max``. The unbalance is a property of the rotor; at any
other speed the force is ``U_per omega^2``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from eli_vib.design import Drive, make_drive
from eli_vib.physics.rigid_body import load_vector

BALANCE_GRADES_MM_S = {
    "G0.4": 0.4,
    "G1": 1.0,
    "G2.5": 2.5,
    "G6.3": 6.3,
    "G16": 16.0,
    "G40": 40.0,
    "G100": 100.0,
    "G250": 250.0,
    "G630": 630.0,
    "G1600": 1600.0,
    "G4000": 4000.0,
}
"""The balance quality grades of ISO 21940-11, Table 1: ``G = e omega`` [mm/s]."""

IN_PLANE = {0: (1, 2), 1: (2, 0), 2: (0, 1)}
"""The two in-plane axes ``(u, v)`` of a rotation axis, in cyclic order."""

DIRECTIONS = ("ccw", "cw")
"""Senses of rotation seen from the tip of ``+axis`` (``ccw`` right-handed)."""


def rpm_to_omega(speed_rpm: float | np.ndarray) -> float | np.ndarray:
    """Angular speed [rad/s] of a shaft speed [rev/min]."""
    return 2.0 * np.pi * np.asarray(speed_rpm, dtype=float) / 60.0


def grade_value(grade: str) -> float:
    """``G`` [mm/s] of an ISO 21940-11 grade name (``"G6.3"``; ``"g 6.3"`` too).

    Raises
    ------
    ValueError
        For a name that is not a grade of the standard (the message lists them).
    """
    key = "G" + grade.strip().upper().lstrip("G").strip()
    if key.endswith(".0"):
        key = key[:-2]
    if key not in BALANCE_GRADES_MM_S:
        known = ", ".join(BALANCE_GRADES_MM_S)
        raise ValueError(f"unknown balance grade '{grade}' (ISO 21940-11: {known})")
    return BALANCE_GRADES_MM_S[key]


def permissible_unbalance(grade: str, rotor_mass: float, max_speed_rpm: float) -> float:
    """``U_per = m G / omega_max`` [kg m] of ISO 21940-11.

    Parameters
    ----------
    grade : str
        Balance grade, ``"G6.3"``.
    rotor_mass : float
        Rotor mass ``m`` [kg].
    max_speed_rpm : float
        Maximum service speed [rev/min].
    """
    g_m_s = grade_value(grade) * 1e-3
    return float(rotor_mass * g_m_s / float(rpm_to_omega(max_speed_rpm)))


def unbalance_force(
    unbalance: float, speed_rpm: float | np.ndarray
) -> float | np.ndarray:
    """Size of the rotating force ``U omega^2`` [N] of an unbalance ``U`` [kg m]."""
    w = rpm_to_omega(speed_rpm)
    return unbalance * w * w


def components(axis: int, direction: str = "ccw") -> dict[int, complex]:
    """Unit phasors of the rotating force along the in-plane axes.

    ``{u: 1, v: -1j}`` for ``ccw``, ``{u: 1, v: +1j}`` for ``cw`` (module
    docstring): axis index ``u`` or ``v`` (0 x, 1 y, 2 z) to the complex
    factor of ``U omega^2 e^{i phi}``.
    """
    if direction not in DIRECTIONS:
        raise ValueError(f"direction must be ccw or cw (got '{direction}')")
    u, v = IN_PLANE[axis]
    return {u: 1 + 0j, v: (-1j if direction == "ccw" else 1j)}


def unbalance_drives(
    unbalance: float,
    axis: int,
    *,
    direction: str = "ccw",
    phase_deg: float = 0.0,
    r: np.ndarray | None = None,
    point_name: str | None = None,
    speed_rpm: tuple[float, float] | None = None,
) -> list[Drive]:
    """The two force drives of one rotating unbalance.

    Both are labelled ``unbalance about +z (ccw) at rotor``. Their
    ``amplitude`` is the unbalance ``U e^{i phi}`` [kg m] times the
    unit phasor of :func:`components`; ``unbalance=True`` says that the force
    is that times ``omega^2`` (:func:`harmonic_load`). One speed (equal
    ends of ``speed_rpm``) is their operating frequency ``rpm / 60``.
    """
    one = speed_rpm is not None and speed_rpm[0] == speed_rpm[1]
    f_hz = speed_rpm[0] / 60.0 if one and speed_rpm is not None else None
    out = []
    where = point_name or (
        "the CM" if r is None else "[" + ", ".join(f"{v:g}" for v in r) + "]"
    )
    label = f"unbalance about +{'xyz'[axis]} ({direction}) at {where}"
    for index, factor in components(axis, direction).items():
        d = make_drive("force", index, unbalance, phase_deg, r=r, point_name=point_name)
        out.append(
            replace(
                d,
                amplitude=d.amplitude * factor,
                unbalance=True,
                speed_rpm=speed_rpm,
                frequency_hz=f_hz,
                label=label,
            )
        )
    return out


def split(drives: Sequence[Drive]) -> tuple[list[Drive], list[Drive]]:
    """The drives at a fixed amplitude and the unbalance drives."""
    fixed = [d for d in drives if not d.unbalance]
    return fixed, [d for d in drives if d.unbalance]


def harmonic_load(drives: Sequence[Drive], omega: np.ndarray) -> np.ndarray | None:
    """Generalised load at the CM [N, N m] of the forces and torques of ``drives``.

    Fixed amplitudes give one row (shape (6,)); with an unbalance the load
    grows as ``omega^2``: shape (n_freq, 6). None when nothing loads the
    body (floor motions only).
    """
    fixed, rotating = split(drives)
    load = load_vector(fixed)
    if not rotating:
        return load if np.any(load) else None
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    return load[None, :] + (w * w)[:, None] * load_vector(rotating)[None, :]


def speed_range(drives: Sequence[Drive]) -> tuple[float, float] | None:
    """The run-up speed range [rev/min] of the unbalance drives, if any give one."""
    ranges = {d.speed_rpm for d in drives if d.unbalance and d.speed_rpm}
    if not ranges:
        return None
    lo = min(r[0] for r in ranges)
    hi = max(r[1] for r in ranges)
    return lo, hi
