"""Independent oracles: M, K, C from scratch and a 6x6 complex solve per frequency.

Used by the tests (as a check of the modal/state-space paths) and by the
benchmarks (as the baseline); not part of the package. Nothing here comes
from the package: the rotation, the assembly of the matrices and the modes
(``scipy.linalg.eigh`` on the matrices given) are written again from their
definitions, so that a mistake in the package's own versions cannot hide in
the reference.

Conventions (README, "supports"): generalised coordinates ``q = [X, Y, Z,
phi_x, phi_y, phi_z]`` about the centre of mass; a body point at ``r`` moves
by ``[X, Y, Z] + phi x r``; a support's own axes are the columns of ``R =
Rz(gamma) Ry(beta) Rx(alpha)`` for its ``orientation: [alpha, beta, gamma]``
[deg]; a support stores ``1/2 u^T R diag(k) R^T u`` for a displacement
``u`` of its point (and ``1/2 phi^T R diag(kr) R^T phi`` for its rotational
stiffness).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike


def rot_x(deg: float) -> np.ndarray:
    """Right-handed rotation about x by ``deg`` [deg]."""
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(deg: float) -> np.ndarray:
    """Right-handed rotation about y by ``deg`` [deg]."""
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(deg: float) -> np.ndarray:
    """Right-handed rotation about z by ``deg`` [deg]."""
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def support_axes(orientation_deg: ArrayLike) -> np.ndarray:
    """``R = Rz Ry Rx`` of one support: its own axes as columns (documented order)."""
    a, b, g = (float(x) for x in np.asarray(orientation_deg, dtype=float))
    return rot_z(g) @ rot_y(b) @ rot_x(a)


def point_map(r: ArrayLike) -> np.ndarray:
    """``G`` with ``u = G q`` for a body point at ``r`` [m]: ``u = X + phi x r``."""
    x, y, z = (float(v) for v in np.asarray(r, dtype=float))
    # phi x r = [phi_y z - phi_z y, phi_z x - phi_x z, phi_x y - phi_y x]
    return np.array(
        [
            [1.0, 0.0, 0.0, 0.0, z, -y],
            [0.0, 1.0, 0.0, -z, 0.0, x],
            [0.0, 0.0, 1.0, y, -x, 0.0],
        ]
    )


def assemble(
    mass: float,
    inertia: ArrayLike,
    positions: ArrayLike,
    k: ArrayLike,
    *,
    orientations: ArrayLike | None = None,
    kr: ArrayLike | None = None,
    c: ArrayLike | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """M, K, C of a rigid body on point supports, support by support in loops.

    Parameters
    ----------
    mass : float
        [kg].
    inertia : array_like, shape (3, 3)
        About the CM [kg m^2].
    positions : array_like, shape (n, 3)
        Support points from the CM [m].
    k : array_like, shape (n, 3) or (3,)
        Stiffness along each support's own axes [N/m].
    orientations : array_like, shape (n, 3), optional
        ``[alpha, beta, gamma]`` of each support [deg]; default all zero.
    kr : array_like, shape (n, 3) or (3,), optional
        Rotational stiffness about the support's own axes [N m/rad].
    c : array_like, shape (n, 3) or (3,), optional
        Viscous damping along the support's own axes [N s/m].

    Returns
    -------
    M, K, C : ndarray, shape (6, 6)
    """
    pos = np.asarray(positions, dtype=float).reshape(-1, 3)
    n = len(pos)
    kk = np.broadcast_to(np.asarray(k, dtype=float), (n, 3))
    rr = np.zeros((n, 3)) if kr is None else np.broadcast_to(kr, (n, 3))
    cc = np.zeros((n, 3)) if c is None else np.broadcast_to(c, (n, 3))
    ori = np.zeros((n, 3)) if orientations is None else np.asarray(orientations)
    m = np.zeros((6, 6))
    m[0, 0] = m[1, 1] = m[2, 2] = float(mass)
    m[3:, 3:] = np.asarray(inertia, dtype=float)
    kmat = np.zeros((6, 6))
    cmat = np.zeros((6, 6))
    for i in range(n):
        axes = support_axes(ori[i])
        g = point_map(pos[i])
        for a in range(3):
            b = axes[:, a] @ g  # motion along the support's axis a per unit q
            kmat += kk[i, a] * np.outer(b, b)
            cmat += cc[i, a] * np.outer(b, b)
            rot = np.concatenate([np.zeros(3), axes[:, a]])
            kmat += rr[i, a] * np.outer(rot, rot)
    return m, kmat, cmat


def modes(m: ArrayLike, k: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Natural angular frequencies [rad/s] and mass-normalised shapes of (K, M).

    ``scipy.linalg.eigh(K, M)``; eigenvalues below round-off of the largest
    are taken as 0 (free modes).
    """
    lam, phi = scipy.linalg.eigh(np.asarray(k, float), np.asarray(m, float))
    lam = np.where(lam < 1e-12 * max(float(lam.max()), 0.0), 0.0, lam)
    return np.sqrt(lam), phi


def direct_response(
    m: ArrayLike,
    k: ArrayLike,
    c: ArrayLike | None,
    omega: ArrayLike,
    load: ArrayLike | None,
    *,
    zeta: ArrayLike | None = None,
    eta: float | None = None,
    ground: ArrayLike | None = None,
) -> np.ndarray:
    """Compute :func:`eli_vib.physics.frf.response` by a 6x6 solve per frequency.

    A plain loop, kept as the baseline of the benchmark and as an independent
    check: it never uses the package's modal damping matrix, modes or state
    space. ``(K (1 + i eta) + i omega C - omega^2 M) Q = F + (K (1 + i eta)
    + i omega C) Q_g``, with the modal damping ``C_modal = M Phi diag(2
    zeta_j omega_j) Phi^T M`` from :func:`modes` (free modes have omega 0 and
    so get none; within a repeated frequency the sum does not depend on the
    basis when its ratios are equal).

    Parameters
    ----------
    m, k, c : array_like, shape (6, 6)
        Mass, stiffness and support damping matrices.
    omega : array_like, shape (n_freq,) or scalar
        [rad/s].
    load, ground : array_like, shape (6,) or (n_freq, 6), optional
        Generalised force [N, N m] and floor displacement [m, rad], finite.
    zeta : float or array_like, shape (6,), optional
        Modal damping ratios, ascending frequency.
    eta : float, optional
        Structural loss factor.

    Returns
    -------
    ndarray, shape (n_freq, 6) (or (6,) for a scalar omega), complex
        Displacement amplitude [m, rad]. Where the dynamic stiffness is
        exactly singular every DOF is set to complex inf.
    """
    mm = np.asarray(m, dtype=float)
    kk = np.asarray(k, dtype=float)
    cc = np.zeros((6, 6)) if c is None else np.asarray(c, dtype=float)
    scalar = np.ndim(omega) == 0
    w = np.atleast_1d(np.asarray(omega, dtype=float))

    def rows(x: ArrayLike | None, name: str) -> np.ndarray:
        arr = np.zeros((1, 6), complex) if x is None else np.asarray(x, complex)
        arr = arr.reshape(-1, 6)
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"direct_response needs a finite {name}")
        return arr

    f = rows(load, "load")
    g = rows(ground, "ground")
    if zeta is not None:
        omega_n, phi = modes(mm, kk)
        z = np.broadcast_to(np.asarray(zeta, dtype=float), omega_n.shape)
        mphi = mm @ phi
        cc = cc + mphi @ np.diag(2.0 * z * omega_n) @ mphi.T
    kstar = kk * (1.0 + 1j * (0.0 if eta is None else float(eta)))
    out = np.empty((w.size, 6), dtype=complex)
    for i, wi in enumerate(w):
        zs = kstar + 1j * wi * cc
        rhs = f[i if f.shape[0] > 1 else 0] + zs @ g[i if g.shape[0] > 1 else 0]
        try:
            out[i] = np.linalg.solve(zs - wi * wi * mm, rhs)
        except np.linalg.LinAlgError:
            out[i] = complex(math.inf, 0.0)
    return out[0] if scalar else out
