"""Load (geometric) stiffness of the static support forces, and stability.

A support carrying a static force ``F`` (on the body, at its load point
``r`` from the centre of mass, body axes) does work on the second-order
motion of that point under a finite rotation ``phi``: the point moves by
``u = X + (R - I) r`` with ``R = exp([phi]x)``, whose second-order part is
``1/2 phi x (phi x r)``. The potential of the preloads is ``-sum F . u``, so
their quadratic part is ``1/2 phi^T K_g phi`` with

    K_g = -sum_i ( sym(F_i r_i^T) - (F_i . r_i) I ),

on the rotations only (the weight acts at the CM, which moves by ``X``
exactly, so it adds nothing). For vertical preloads ``P_i`` at a depth ``h``
under the CM this is ``-W h`` on ``phi_x`` and ``phi_y`` and 0 on ``phi_z``:
the weight overturns a body standing on its supports; a body hanging from
supports above its CM is stiffened (the pendulum). The derivation is in
``docs/gravity.md``.

The supports' own stiffness is taken as measured under their working load
(a catalogue value includes the mount's own column effect); this module adds
only the rigid-body term.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from eli_vib.physics.arrays import FloatArray

INSTABILITY_RTOL = 1e-9
"""An eigenvalue of the total stiffness below ``-INSTABILITY_RTOL`` times the
largest elastic one (in the mass-normalised sense) is an unstable motion:
round-off of a platform exactly at its stability limit stays on the stable
side."""


ROUND_OFF_FACTOR = 1e12
"""A load factor above this is round-off: infinite (the weight never tips
the platform), as in the batched kernel (:mod:`eli_vib.physics.batch`)."""


def geometric_stiffness(positions: npt.ArrayLike, forces: npt.ArrayLike) -> FloatArray:
    """Load stiffness of static support forces, ``(..., 6, 6)``.

    Parameters
    ----------
    positions : array_like, shape (..., n, 3)
        Load points relative to the CM [m].
    forces : array_like, shape (..., n, 3)
        Static force of each support on the body, body axes [N].

    Returns
    -------
    ndarray, shape (..., 6, 6)
        Zero but for the rotation block ``K_g`` [N m/rad].
    """
    r = np.asarray(positions, dtype=float)
    f = np.asarray(forces, dtype=float)
    r, f = np.broadcast_arrays(r, f)
    outer = np.einsum("...ni,...nj->...ij", f, r)
    sym = 0.5 * (outer + np.swapaxes(outer, -1, -2))
    dot = np.einsum("...ni,...ni->...", f, r)
    out = np.zeros((*r.shape[:-2], 6, 6))
    out[..., 3:, 3:] = dot[..., None, None] * np.eye(3) - sym
    return out


def load_factor(
    k_elastic: npt.ArrayLike,
    k_gravity: npt.ArrayLike,
    free: npt.ArrayLike | None = None,
) -> FloatArray:
    """Smallest ``lambda > 0`` making ``K_e + lambda K_g`` singular.

    The multiple of the weight at which the platform tips over: above 1 the
    platform is stable, below 1 it is not; ``inf`` where the weight only
    stiffens (or does not act). Directions the supports leave free are left
    out; one of them that the weight overturns gives 0.

    Parameters
    ----------
    k_elastic, k_gravity : array_like, shape (..., 6, 6)
        Elastic stiffness of the supports and the load stiffness.
    free : array_like, shape (6, n_free), optional
        Directions the supports leave free (one design only).

    Returns
    -------
    ndarray, shape (...)
    """
    ke = np.asarray(k_elastic, dtype=float)
    kg = np.asarray(k_gravity, dtype=float)
    scale = _scale(ke)
    ke = ke * scale[..., :, None] * scale[..., None, :]
    kg = kg * scale[..., :, None] * scale[..., None, :]
    if free is not None and np.size(free):
        fr = np.asarray(free, dtype=float) / scale[..., :, None]
        q, _ = np.linalg.qr(fr, mode="complete")
        nf = fr.shape[-1]
        t_free, t = q[:, :nf], q[:, nf:]
        on_free = np.linalg.eigvalsh(t_free.T @ kg @ t_free)
        top = max(float(np.max(np.abs(kg))), 1e-300)
        if np.min(on_free) < -INSTABILITY_RTOL * top:
            return np.asarray(0.0)
        ke = t.T @ ke @ t
        kg = t.T @ kg @ t
    lower = np.linalg.cholesky(0.5 * (ke + np.swapaxes(ke, -1, -2)))
    inv = np.linalg.inv(lower)
    a = inv @ kg @ np.swapaxes(inv, -1, -2)
    mu = np.linalg.eigvalsh(0.5 * (a + np.swapaxes(a, -1, -2)))
    lowest = mu[..., 0]
    with np.errstate(divide="ignore", over="ignore"):
        factor = np.where(
            lowest < 0, -1.0 / np.where(lowest < 0, lowest, -1.0), math.inf
        )
    # a factor this large is the round-off of a load stiffness that is zero
    # (load points level with the CM) or only stiffens
    return np.where(factor > ROUND_OFF_FACTOR, math.inf, factor)


def _scale(k: np.ndarray) -> np.ndarray:
    """Diagonal scaling ``1/sqrt(K_ii)`` (1 where 0), for a balanced pencil."""
    d = np.diagonal(k, axis1=-2, axis2=-1)
    with np.errstate(divide="ignore"):
        return np.where(d > 0, 1.0 / np.sqrt(np.where(d > 0, d, 1.0)), 1.0)
