"""Mass, stiffness and damping matrices of a rigid body on elastic supports.

Coordinates: origin at the centre of mass (CM), z up, generalised coordinates
``q = [X, Y, Z, phi_x, phi_y, phi_z]`` (translations [m] and small rotations
[rad]). A body point at ``r`` moves by ``u = [X, Y, Z] + phi x r``; a support
with stiffness ``k`` along its own axes (columns of ``R``) stores the energy
``1/2 u^T R diag(k) R^T u``. All functions are pure and work on numpy arrays.
"""

from __future__ import annotations

import numpy as np

from eli_vib.system import System

STANDARD_GRAVITY = 9.80665
"""Standard acceleration of gravity [m/s^2]."""


def skew(r: np.ndarray) -> np.ndarray:
    """Cross-product matrices ``[r]x`` with ``[r]x @ v == r x v``.

    Parameters
    ----------
    r : ndarray, shape (..., 3)
        Vectors.

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    r = np.asarray(r, dtype=float)
    out = np.zeros((*r.shape[:-1], 3, 3))
    out[..., 0, 1] = -r[..., 2]
    out[..., 0, 2] = r[..., 1]
    out[..., 1, 0] = r[..., 2]
    out[..., 1, 2] = -r[..., 0]
    out[..., 2, 0] = -r[..., 1]
    out[..., 2, 1] = r[..., 0]
    return out


def point_transform(r: np.ndarray) -> np.ndarray:
    """Matrices ``G`` mapping ``q`` to the displacement of points at ``r``.

    ``u = G @ q = [X, Y, Z] + phi x r = [I, -[r]x] @ q``.

    Parameters
    ----------
    r : ndarray, shape (..., 3)
        Points relative to the CM [m].

    Returns
    -------
    ndarray, shape (..., 3, 6)
    """
    r = np.asarray(r, dtype=float)
    g = np.zeros((*r.shape[:-1], 3, 6))
    g[..., :, :3] = np.eye(3)
    g[..., :, 3:] = -skew(r)
    return g


def rotation_matrix(orientation_deg: np.ndarray) -> np.ndarray:
    """Support axes from the angles about body x, then y, then z [deg].

    ``R = Rz @ Ry @ Rx``; the columns of ``R`` are the support's own x, y, z
    axes expressed in body axes.

    Parameters
    ----------
    orientation_deg : ndarray, shape (..., 3)
        Rotation angles about body x, y, z [deg].

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    ang = np.radians(np.asarray(orientation_deg, dtype=float))
    c, s = np.cos(ang), np.sin(ang)
    shape = (*ang.shape[:-1], 3, 3)
    rx = np.zeros(shape)
    ry = np.zeros(shape)
    rz = np.zeros(shape)
    rx[..., 0, 0] = 1.0
    rx[..., 1, 1] = c[..., 0]
    rx[..., 1, 2] = -s[..., 0]
    rx[..., 2, 1] = s[..., 0]
    rx[..., 2, 2] = c[..., 0]
    ry[..., 1, 1] = 1.0
    ry[..., 0, 0] = c[..., 1]
    ry[..., 0, 2] = s[..., 1]
    ry[..., 2, 0] = -s[..., 1]
    ry[..., 2, 2] = c[..., 1]
    rz[..., 2, 2] = 1.0
    rz[..., 0, 0] = c[..., 2]
    rz[..., 0, 1] = -s[..., 2]
    rz[..., 1, 0] = s[..., 2]
    rz[..., 1, 1] = c[..., 2]
    return rz @ ry @ rx


def mass_matrix(mass: float, inertia: np.ndarray) -> np.ndarray:
    """6x6 mass matrix about the CM.

    Parameters
    ----------
    mass : float
        Body mass [kg].
    inertia : ndarray, shape (3, 3)
        Inertia tensor about the CM [kg m^2].

    Returns
    -------
    ndarray, shape (6, 6)
    """
    m = np.zeros((6, 6))
    m[:3, :3] = mass * np.eye(3)
    m[3:, 3:] = inertia
    return m


def support_matrix(
    positions: np.ndarray,
    rotations: np.ndarray,
    translational: np.ndarray,
    rotational: np.ndarray | None = None,
) -> np.ndarray:
    """Assemble a 6x6 stiffness (or damping) matrix from point supports.

    ``K = sum_i G_i^T R_i diag(k_i) R_i^T G_i + E^T R_i diag(kr_i) R_i^T E``
    where ``E = [0, I]`` picks the rotations.

    Parameters
    ----------
    positions : ndarray, shape (n, 3)
        Support points relative to the CM [m].
    rotations : ndarray, shape (n, 3, 3)
        Support axes (columns) in body axes.
    translational : ndarray, shape (n, 3)
        Coefficients along the support axes [N/m] or [N s/m].
    rotational : ndarray, shape (n, 3), optional
        Coefficients about the support axes [N m/rad] or [N m s/rad].

    Returns
    -------
    ndarray, shape (6, 6)
    """
    rot = np.asarray(rotations, dtype=float)
    g = point_transform(positions)  # (n, 3, 6)
    local = np.einsum("nij,nj,nkj->nik", rot, np.asarray(translational, float), rot)
    out = np.einsum("nji,njk,nkl->il", g, local, g)
    if rotational is not None:
        kr = np.einsum("nij,nj,nkj->ik", rot, np.asarray(rotational, float), rot)
        out[3:, 3:] += kr
    return 0.5 * (out + out.T)


def matrices(system: System) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, stiffness and viscous damping matrices of a platform.

    Parameters
    ----------
    system : System
        Solver-ready platform.

    Returns
    -------
    M, K, C : ndarray, shape (6, 6)
        [kg, kg m^2], [N/m, N/rad, N m/rad] and [N s/m ...].
    """
    m = mass_matrix(system.mass, system.inertia)
    k = support_matrix(system.positions, system.rotations, system.k, system.kr)
    c = support_matrix(system.positions, system.rotations, system.c)
    return m, k, c


def static_deflection(
    k: np.ndarray, load: np.ndarray, free_tol: float = 1e-9
) -> np.ndarray:
    """Static displacement ``q`` solving ``K q = load``.

    Where ``K`` is singular (a direction the supports leave free), the load must
    have no component along the free directions; the free part of ``q`` is set
    to zero (minimum-norm solution).

    Parameters
    ----------
    k : ndarray, shape (6, 6)
        Stiffness matrix.
    load : ndarray, shape (6,)
        Generalised static load [N, N m].
    free_tol : float
        Relative eigenvalue threshold below which a direction counts as free.

    Returns
    -------
    ndarray, shape (6,)

    Raises
    ------
    ValueError
        If the load pushes along a free direction (no static equilibrium).
    """
    # Scale to unit diagonal so mixed units (N/m and N m/rad) do not bias the
    # rank decision.
    d = np.sqrt(np.where(np.diag(k) > 0, np.diag(k), 1.0))
    ks = k / np.outer(d, d)
    w, v = np.linalg.eigh(ks)
    keep = w > free_tol * max(w.max(), 0.0) if w.max() > 0 else np.zeros(6, bool)
    fs = load / d
    free_part = v[:, ~keep].T @ fs
    if np.any(np.abs(free_part) > 1e-9 * max(np.abs(fs).max(), 1e-300)):
        raise ValueError("the load acts along a direction the supports leave free")
    xs = v[:, keep] @ ((v[:, keep].T @ fs) / w[keep])
    return xs / d


def support_reactions(system: System, q: np.ndarray) -> np.ndarray:
    """Forces the supports exert on the body for a static displacement ``q``.

    Parameters
    ----------
    system : System
        Platform.
    q : ndarray, shape (6,)
        Displacement of the body.

    Returns
    -------
    ndarray, shape (n, 3)
        Reaction of each support along its own axes [N]; positive local z
        pushes the body along the support's +z axis (compression of an
        upright spring), negative means the support is in tension.
    """
    u = point_transform(system.positions) @ q  # (n, 3) body axes
    u_local = np.einsum("nji,nj->ni", system.rotations, u)
    return -system.k * u_local + 0.0  # + 0.0 turns -0.0 into 0.0
