"""The paper's free vibration of the symmetric platform, eqs. (38)-(41).

Undamped free vibration in the closed form of the support-vibrations paper
(section 2.2, with the errata of ``docs/paper-errata.md``), fitted to initial
conditions; a reference for :func:`eli_vib.physics.transient.simulate`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from eli_vib.physics.arrays import FloatArray
from eli_vib.physics.closed_form import symmetric_modal


def initial_condition(value: ArrayLike | None, name: str) -> FloatArray:
    """An initial condition as a finite (6,) array (zero by default)."""
    if value is None:
        return np.zeros(6)
    arr = np.asarray(value, dtype=float)
    if arr.shape != (6,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be 6 finite values (X ... phi_z)")
    return arr


@dataclass(frozen=True)
class FreeVibration:
    """The paper's free-vibration laws, eqs. (38)-(41), fitted to initial conditions.

    Mode ``i`` (``p1, p2`` of ``(X, phi_y)``, ``p3, p4`` of ``(Y, phi_x)``,
    ``p5`` of ``Z``, ``p6`` of ``phi_z``) moves as ``shape[:, i] C_i
    sin(p_i t + theta_i)``:

    * eq. (38): ``X = C1 sin(p1 t + theta1) + C2 sin(p2 t + theta2)``,
      ``phi_y = mu1 C1 sin(p1 t + theta1) + mu2 C2 sin(p2 t + theta2)``;
    * eq. (39): ``Y = C3 sin(p3 t + theta3) + C4 sin(p4 t + theta4)``,
      ``phi_x = mu3 C3 sin(...) + mu4 C4 sin(...)``;
    * eqs. (40), (41) with their lost phases restored (errata E6):
      ``Z = C5 sin(p5 t + theta5)``, ``phi_z = C6 sin(p6 t + theta6)``.

    with the corrected ratios ``mu1 ... mu4`` (errata E3, E4). Where a pair
    decouples (``h = 0``) the rotational mode's ratio is undefined and its
    shape is the unit rotation (``C`` is then its rotation amplitude).

    Attributes
    ----------
    pulsation : ndarray, shape (6,)
        ``p1 ... p6`` [rad/s].
    amplitude : ndarray, shape (6,)
        ``C1 ... C6`` [m, or rad for a pure rotation]; nan for a free mode
        (``p = 0``, which drifts as ``a + b t`` instead).
    phase : ndarray, shape (6,)
        ``theta1 ... theta6`` [rad]; nan for a free mode.
    shape : ndarray, shape (6, 6)
        Column ``i``: the motion of mode ``i`` per unit ``C_i`` in DOF order
        (``[1, mu]`` on its pair).
    start : ndarray, shape (6,)
        ``C_i sin(theta_i)``: each mode's part of the initial displacement.
    rate : ndarray, shape (6,)
        ``C_i p_i cos(theta_i)``: each mode's part of the initial velocity.
    """

    pulsation: FloatArray
    amplitude: FloatArray
    phase: FloatArray
    shape: FloatArray
    start: FloatArray
    rate: FloatArray

    def displacement(self, t: ArrayLike) -> FloatArray:
        """``q(t)`` [m, rad], shape (n_t, 6), eqs. (38)-(41)."""
        tt = np.atleast_1d(np.asarray(t, dtype=float))[:, None]
        p = self.pulsation[None, :]
        # a cos(p t) + b sin(p t) / p == C sin(p t + theta); sinc keeps p = 0.
        modal = self.start * np.cos(p * tt) + self.rate * tt * np.sinc(p * tt / np.pi)
        return np.asarray(modal @ self.shape.T)

    def velocity(self, t: ArrayLike) -> FloatArray:
        """``q'(t)`` [m/s, rad/s], shape (n_t, 6)."""
        tt = np.atleast_1d(np.asarray(t, dtype=float))[:, None]
        p = self.pulsation[None, :]
        modal = -self.start * p * np.sin(p * tt) + self.rate * np.cos(p * tt)
        return np.asarray(modal @ self.shape.T)


# (DOF pair, paper modes, their ratio keys) of eqs. (38) and (39).
_FREE_PAIRS = (((0, 4), (0, 1), ("mu1", "mu2")), ((1, 3), (2, 3), ("mu3", "mu4")))


def free_vibration_closed_form(
    q0: ArrayLike,
    v0: ArrayLike,
    mass: float,
    jx: float,
    jy: float,
    jz: float,
    a: float,
    b: float,
    h: float,
    kx: float,
    ky: float,
    kz: float,
) -> FreeVibration:
    """Undamped free vibration of the paper's symmetric platform, eqs. (38)-(41).

    The constants ``C_i, theta_i`` of the paper's laws are fitted to the
    initial displacement and velocity; pulsations and ratios are those of
    :func:`eli_vib.physics.closed_form.symmetric_modal` (errata applied).

    Parameters
    ----------
    q0, v0 : array_like, shape (6,)
        Displacement [m, rad] and velocity [m/s, rad/s] at ``t = 0`` about
        static equilibrium, DOF order ``X ... phi_z``.
    mass, jx, jy, jz, a, b, h, kx, ky, kz : float
        The platform, as in :func:`eli_vib.physics.closed_form.symmetric_modal`
        [kg, kg m^2, m, N/m].

    Returns
    -------
    FreeVibration

    Raises
    ------
    ValueError
        For parameters outside the domain of ``symmetric_modal`` or initial
        conditions that are not 6 finite values.

    References
    ----------
    .. [1] The support-vibrations paper, section 2.2, eqs. (38)-(41), and
       ``docs/paper-errata.md`` (E3, E4, E6).
    """
    x0 = initial_condition(q0, "q0")
    xd0 = initial_condition(v0, "v0")
    r = symmetric_modal(mass, jx, jy, jz, a, b, h, kx, ky, kz)
    p = np.array([float(r[f"p{i}"] or 0.0) for i in range(1, 7)])
    shape = np.zeros((6, 6))
    for (tr, rot), modes, keys in _FREE_PAIRS:
        ratios = [r[key] for key in keys]
        for mode, mu in zip(modes, ratios, strict=True):
            if mu is None:
                # Ratio undefined: a pure rotation (both None: any basis of
                # the repeated pulsation; take the unit translation first).
                both = all(m is None for m in ratios)
                first = mode == modes[0]
                shape[tr if both and first else rot, mode] = 1.0
            else:
                shape[tr, mode] = 1.0  # eq. (38)/(39): [1, mu]
                shape[rot, mode] = float(mu)
    shape[2, 4] = 1.0  # eq. (40): Z, errata E6
    shape[5, 5] = 1.0  # eq. (41): phi_z, errata E6
    # Each mode's share of the initial state: q0 = shape @ start.
    start = np.linalg.solve(shape, x0)
    rate = np.linalg.solve(shape, xd0)
    with np.errstate(divide="ignore", invalid="ignore"):
        free = p == 0.0
        amplitude = np.where(free, np.nan, np.hypot(start, rate / p))
        phase = np.where(free, np.nan, np.arctan2(start, rate / p))
    return FreeVibration(
        pulsation=p,
        amplitude=amplitude,
        phase=phase,
        shape=shape,
        start=start,
        rate=rate,
    )
