"""Response-spectrum analysis of the rigid body: participation, combinations.

For a floor translation ``a_g(t)`` along direction ``d`` (unit vector
``iota_d`` in the six DOF: the whole body is carried rigidly), the motion
relative to the floor obeys ``M u'' + C u' + K u = -M iota_d a_g``. With
mass-normalised modes ``phi_j``:

- participation factor ``Gamma_jd = phi_j^T M iota_d`` (effective mass
  ``Gamma_jd^2``, summing to the body's mass over all six modes);
- peak modal coordinate ``q_jd = Gamma_jd SD(T_j, zeta_j)`` with
  ``SD = Sa / omega_j^2``;
- peak modal contribution to any linear quantity ``r = B u``:
  ``r_jd = B phi_j q_jd``; to the absolute acceleration, the pseudo-
  acceleration ``B phi_j Gamma_jd Sa_jd`` (``sum_j phi_j Gamma_jd = iota_d``:
  six modes are the whole rigid body, no missing mass).

Modal peaks combine by SRSS or by CQC with Der Kiureghian's (1981)
correlation coefficients; directions by SRSS or the 100-30 rule
(EN 1998-1 4.3.3.5.2).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from eli_vib.physics.arrays import FloatArray

MODAL_RULES = ("SRSS", "CQC")
DIRECTIONAL_RULES = ("SRSS", "100-30")


def participation(shapes: npt.ArrayLike, mass: npt.ArrayLike) -> FloatArray:
    """Participation factors ``Gamma = Phi^T M iota`` for X, Y, Z [sqrt(kg)].

    Parameters
    ----------
    shapes : array_like, shape (6, n)
        Mass-normalised mode shapes (columns).
    mass : array_like, shape (6, 6)
        Mass matrix [kg, kg m^2].

    Returns
    -------
    ndarray, shape (n, 3)
        ``Gamma[j, d]`` for floor translation along X, Y, Z; ``Gamma**2`` is
        the effective mass [kg].
    """
    phi = np.asarray(shapes, dtype=float)
    m = np.asarray(mass, dtype=float)
    return np.asarray((phi.T @ m)[:, :3], dtype=float)


def cqc_correlation(omega: npt.ArrayLike, zeta: npt.ArrayLike) -> FloatArray:
    """Der Kiureghian's modal correlation coefficients ``rho_ij``.

    ``rho_ij = 8 sqrt(zi zj) (zi + r zj) r^1.5 / ((1 - r^2)^2
    + 4 zi zj r (1 + r^2) + 4 (zi^2 + zj^2) r^2)``, ``r = omega_j / omega_i``
    (Der Kiureghian, 1981; EN 1998-1 4.3.3.3.2 refers to it). Symmetric,
    ``rho_ii = 1``; for equal damping it is the familiar
    ``8 z^2 (1 + r) r^1.5 / ((1 - r^2)^2 + 4 z^2 r (1 + r)^2)``.

    Parameters
    ----------
    omega : array_like, shape (n,)
        Natural angular frequencies [rad/s], > 0.
    zeta : array_like, shape (n,)
        Damping ratios [-], >= 0.

    Returns
    -------
    ndarray, shape (n, n)
        The coefficients; two undamped modes of different frequency are
        uncorrelated (0), of the same frequency fully correlated (1).
    """
    w = np.asarray(omega, dtype=float)
    z = np.asarray(zeta, dtype=float)
    r = w[None, :] / w[:, None]
    zi, zj = z[:, None], z[None, :]
    num = 8.0 * np.sqrt(zi * zj) * (zi + r * zj) * r**1.5
    den = (
        (1.0 - r**2) ** 2
        + 4.0 * zi * zj * r * (1.0 + r**2)
        + 4.0 * (zi**2 + zj**2) * r**2
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = np.where(den > 0, num / np.where(den > 0, den, 1.0), 1.0)
    np.fill_diagonal(rho, 1.0)
    return np.asarray(rho, dtype=float)


def combine_modes(modal: npt.ArrayLike, rho: npt.ArrayLike | None = None) -> FloatArray:
    """Combine modal peaks: SRSS (``rho`` None) or CQC.

    Parameters
    ----------
    modal : array_like, shape (n_modes, ...)
        Signed peak contribution of each mode to each quantity.
    rho : array_like, shape (n_modes, n_modes), optional
        Correlation coefficients (:func:`cqc_correlation`).

    Returns
    -------
    ndarray, shape (...)
        ``sqrt(sum_j r_j^2)`` or ``sqrt(sum_ij r_i rho_ij r_j)`` (never
        negative; an infinite contribution gives inf).
    """
    r = np.asarray(modal, dtype=float)
    if r.shape[0] == 0:  # no mode (all free): nothing to combine
        return np.zeros(r.shape[1:])
    if rho is None:
        total = np.sum(r * r, axis=0)
    else:
        flat = r.reshape(r.shape[0], -1)
        with np.errstate(invalid="ignore"):
            total = np.einsum("i...,ij,j...->...", flat, np.asarray(rho), flat)
        total = total.reshape(r.shape[1:])
    total = np.where(np.isinf(r).any(axis=0), np.inf, total)
    return np.asarray(np.sqrt(np.maximum(total, 0.0)), dtype=float)


def combine_directions(peaks: npt.ArrayLike, rule: str = "SRSS") -> FloatArray:
    """Combine the peaks of the loaded directions.

    Parameters
    ----------
    peaks : array_like, shape (n_directions, ...)
        Combined (non-negative) peak of each quantity per direction.
    rule : {"SRSS", "100-30"}
        ``sqrt(sum E_d^2)``, or the largest of ``E_d + 0.3 sum_{e != d} E_e``
        (EN 1998-1 (4.20)-(4.22)).
    """
    e = np.abs(np.asarray(peaks, dtype=float))
    if rule == "SRSS":
        return np.asarray(np.sqrt(np.sum(e * e, axis=0)), dtype=float)
    if rule != "100-30":
        raise ValueError(f"unknown directional rule {rule!r}")
    best = np.zeros(e.shape[1:])
    for d in range(e.shape[0]):
        others = np.sum(np.delete(e, d, axis=0), axis=0)  # no inf - inf
        best = np.maximum(best, e[d] + 0.3 * others)
    return np.asarray(best, dtype=float)
