"""Whole-body vibration of people (ISO 2631): weighted acceleration at a point.

References
----------
.. [1] ISO 2631-1:1997, whole-body vibration: weightings Wk, Wd (Annex A),
   the vibration total value (clause 6.5) and its multiplying factors.
.. [2] ISO 2631-2:2003, vibration in buildings: weighting Wm.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from eli_vib.physics import criteria
from eli_vib.physics.frf import ResponseModel
from eli_vib.physics.rigid_body import point_motion

FloatArray = npt.NDArray[np.float64]

WEIGHTINGS: tuple[str, ...] = ("Wk", "Wd", "Wm", "total")
"""What :func:`weighted_acceleration` can evaluate."""


def weighted_acceleration(
    model: ResponseModel,
    r: np.ndarray,
    frequency_hz: float,
    load: np.ndarray | None,
    ground: np.ndarray | None,
    weighting: str,
    k: tuple[float, float, float] = (1.0, 1.0, 1.0),
) -> tuple[float, FloatArray]:
    """Weighted RMS acceleration of a point under a harmonic input.

    The point's acceleration amplitude per axis is ``|-omega² G(r) q|`` with
    ``q`` the steady-state response to ``load`` and ``ground``; each axis is
    weighted as ``a_w = |W(f)| A / sqrt(2)`` (Ref. [1]).

    Parameters
    ----------
    model : ResponseModel
        Response model of the platform.
    r : ndarray, shape (3,)
        Point relative to the CM [m].
    frequency_hz : float
        Frequency of the excitation [Hz], > 0.
    load : ndarray, shape (6,), complex, or None
        Generalised force amplitude at the CM [N, N m].
    ground : ndarray, shape (6,), complex, or None
        Floor displacement amplitude [m, rad].
    weighting : {"Wk", "Wd", "Wm", "total"}
        Wk on z; the worst of Wd on x, y; the worst of Wm on x, y, z; or the
        vibration total value ``sqrt((k_x a_wx)² + (k_y a_wy)² + (k_z
        a_wz)²)`` with Wd on x, y and Wk on z.
    k : tuple of float
        Multiplying factors k_x, k_y, k_z of the vibration total value: 1, 1,
        1 for comfort (ISO 2631-1 clause 8.2.3), 1.4, 1.4, 1 for health
        (clause 7.2.3).

    Returns
    -------
    a_w : float
        The weighted value [m/s^2]; inf at an undamped resonance the input
        excites.
    amplitude : ndarray, shape (3,)
        Acceleration amplitude (peak) along x, y, z [m/s^2].
    """
    f = frequency_hz
    w = np.array([2.0 * np.pi * f])
    q = model.response(
        w,
        None if load is None else load[None, :],
        None if ground is None else ground[None, :],
    )
    acc = np.abs(point_motion(q, r, w)["acceleration"][0])

    def aw(name: str, axes: Sequence[int]) -> FloatArray:
        return criteria.weighted_rms_harmonic(name, f, acc[list(axes)])

    if weighting == "Wk":
        value = float(aw("Wk", [2])[0])
    elif weighting == "Wd":
        value = float(np.max(aw("Wd", [0, 1])))
    elif weighting == "Wm":
        value = float(np.max(aw("Wm", [0, 1, 2])))
    elif weighting == "total":
        x, y = aw("Wd", [0, 1])
        kx, ky, kz = k
        value = float(
            criteria.vibration_total_value(x, y, aw("Wk", [2])[0], kx=kx, ky=ky, kz=kz)
        )
    else:
        raise ValueError(f"unknown weighting {weighting!r} ({', '.join(WEIGHTINGS)})")
    return value, np.asarray(acc, dtype=float)
