"""Rigid-body kinematics and statics: M, K, C, static state, point motion, loads.

Coordinates: origin at the centre of mass (CM), z up, generalised coordinates
``q = [X, Y, Z, phi_x, phi_y, phi_z]`` (translations [m] and small rotations
[rad]). A body point at ``r`` moves by ``u = [X, Y, Z] + phi x r``; a support
with stiffness ``k`` along its own axes (columns of ``R``) stores the energy
``1/2 u^T R diag(k) R^T u``. All functions are pure and work on numpy arrays.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from eli_vib.design import BASE_INPUTS, System
from eli_vib.physics.arrays import (
    ComplexArray,
    FloatArray,
    as_input,
    as_omega,
    complex_inf,
    safe_div,
    safe_matvec,
    safe_mul,
)
from eli_vib.physics.modal import Constraints

if TYPE_CHECKING:  # a type only: a modal run never defines Drive
    from eli_vib.design import Drive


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

    Raises
    ------
    eli_vib.physics.air.AirStaticsError
        For air springs without a levelled equilibrium (their stiffness
        follows from their pressure, hence from the static loads).

    Notes
    -----
    Air springs (``system.air``) add each valve's shared-air stiffness
    ``n p_abs / V b b^T`` and their pendulum stages' ``P / L``
    (:func:`eli_vib.physics.air.stiffness`).
    """
    m = mass_matrix(system.mass, system.inertia)
    c = support_matrix(system.positions, system.rotations, system.c)
    if system.air is None:
        k = support_matrix(system.positions, system.rotations, system.k, system.kr)
        return m, k, c
    import eli_vib.physics.air as air_springs  # deferred: air springs only

    k_axes, rows, weights = air_springs.stiffness(system)
    k = support_matrix(system.positions, system.rotations, k_axes, system.kr)
    k += np.einsum("g,gi,gj->ij", weights, rows, rows)
    return m, 0.5 * (k + k.T), c


REALISABILITY_RTOL = 1e-6
"""Relative slack allowed in the triangle inequality of principal moments."""


def inertia_problem(tensor: np.ndarray) -> str | None:
    """Say why an inertia tensor is not that of a real body, or None if it is.

    Parameters
    ----------
    tensor : ndarray, shape (3, 3)
        Inertia tensor about the centre of mass [kg m^2].

    Returns
    -------
    str or None
    """
    principal = np.linalg.eigvalsh(tensor)
    if principal[0] <= 0:
        return (
            "inertia tensor is not positive definite "
            f"(principal moments {', '.join(f'{p:.6g}' for p in principal)})"
        )
    i1, i2, i3 = principal
    if i1 + i2 < i3 * (1 - REALISABILITY_RTOL):
        return (
            "inertia tensor is not physically realisable: principal moments "
            f"{i1:.6g}, {i2:.6g}, {i3:.6g} break the triangle inequality "
            "(the two smaller must sum to at least the largest)"
        )
    return None


def static_deflection(
    k: np.ndarray,
    load: np.ndarray,
    free_tol: float = 1e-9,
    *,
    free: np.ndarray | None = None,
    mass: np.ndarray | None = None,
    length: float = 1.0,
) -> np.ndarray:
    """Static displacement ``q`` solving ``K q = load``.

    Where ``K`` is singular (a direction the supports leave free), the load must
    have no component along the free directions; the free part of ``q`` is set
    to zero.

    Parameters
    ----------
    k : ndarray, shape (6, 6)
        Stiffness matrix.
    load : ndarray, shape (6,)
        Generalised static load [N, N m].
    free_tol : float
        Without ``free``: relative eigenvalue threshold below which a
        direction counts as free (minimum-norm solution).
    free : ndarray, shape (6, n_free), optional
        The free directions, decided by geometry (the free mode shapes of
        :func:`eli_vib.physics.modal.solve_modes`); the solution then has no
        mass-weighted component along them. Needs ``mass``.
    mass : ndarray, shape (6, 6), optional
        Mass matrix (with ``free``).
    length : float
        Length scale of the layout [m], to compare moments with forces when
        checking that the load does not push along a free direction.

    Returns
    -------
    ndarray, shape (6,)

    Raises
    ------
    ValueError
        If the load pushes along a free direction (no static equilibrium).
    """
    if free is not None:
        return _static_restrained(k, load, free, mass, length)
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


def _static_restrained(
    k: np.ndarray,
    load: np.ndarray,
    free: np.ndarray,
    mass: np.ndarray | None,
    length: float,
) -> np.ndarray:
    """``K q = load`` on the mass-orthogonal complement of the free directions."""
    f = np.asarray(load, dtype=float)
    scale = np.array([1.0, 1.0, 1.0, length, length, length])  # q = y / scale
    if free.shape[1]:
        # Work of the load along each free direction against its largest
        # possible value (in coordinates where rotations are lengths).
        work = np.abs(free.T @ f)
        bound = np.linalg.norm(free * scale[:, None], axis=0) * np.linalg.norm(
            f / scale
        )
        if np.any(work > 1e-9 * np.maximum(bound, 1e-300)):
            raise ValueError("the load acts along a direction the supports leave free")
        m = np.eye(6) if mass is None else mass
        _, _, vt = np.linalg.svd(free.T @ m, full_matrices=True)
        t = vt[free.shape[1] :].T
    else:
        t = np.eye(6)
    kr = t.T @ k @ t
    d = np.sqrt(np.abs(np.diag(kr)))
    d = np.where(d > 0, d, 1.0)
    y = np.linalg.solve(kr / np.outer(d, d), (t.T @ f) / d) / d
    return np.asarray(t @ y)


def support_constraints(system: System) -> Constraints:
    """The supports of a platform as constraint rows (``K = sum w b b^T``).

    One row per support axis with a positive translational stiffness
    (``R_a^T G(r)``) and per axis with a positive rotational stiffness
    (``[0, R_a^T]``); see :class:`eli_vib.physics.modal.Constraints`. Air
    springs add one row per levelling valve (its members' areas times their
    own-z rows, :func:`eli_vib.physics.air.group_rows`), weighted by its
    ``n p_abs / V``, and their pendulum stages to the axes' stiffness.
    """
    g = point_transform(system.positions)  # (n, 3, 6)
    trans = np.einsum("nja,njk->nak", system.rotations, g)  # (n, 3 axes, 6)
    rot = np.zeros_like(trans)
    rot[:, :, 3:] = np.transpose(system.rotations, (0, 2, 1))
    rows = np.concatenate([trans.reshape(-1, 6), rot.reshape(-1, 6)])
    k_axes = system.k
    extra_rows, extra_weights = np.zeros((0, 6)), np.zeros(0)
    if system.air is not None:
        import eli_vib.physics.air as air_springs  # deferred: air springs only

        k_axes, extra_rows, extra_weights = air_springs.stiffness(system)
    weights = np.concatenate([k_axes.reshape(-1), system.kr.reshape(-1)])
    rows = np.concatenate([rows, extra_rows])
    weights = np.concatenate([weights, extra_weights])
    keep = weights > 0
    radius = float(np.max(np.linalg.norm(system.positions, axis=1), initial=0.0))
    return Constraints(rows[keep], weights[keep], radius if radius > 0 else 1.0)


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

    Notes
    -----
    With air springs ``q`` is measured from the design position: an air
    spring pushes with its static load ``p A`` (the levelled statics,
    :func:`eli_vib.physics.air.statics`) less the linear change of its
    valve's shared pressure, and the pendulum stages add ``-P/L u``
    laterally (:func:`eli_vib.physics.air.reactions_at`).
    """
    if system.air is not None:
        import eli_vib.physics.air as air_springs  # deferred: air springs only

        state = air_springs.statics(system)
        return air_springs.reactions_at(system, q, state.pressure_pa)
    u = point_transform(system.positions) @ q  # (n, 3) body axes
    u_local = np.einsum("nji,nj->ni", system.rotations, u)
    return -system.k * u_local + 0.0  # + 0.0 turns -0.0 into 0.0


def force_at_point(r: ArrayLike, force_xyz: ArrayLike) -> ComplexArray:
    """Generalised force of a force applied at a body point.

    Parameters
    ----------
    r : array_like, shape (..., 3)
        Point of application relative to the CM [m].
    force_xyz : array_like, shape (..., 3)
        Force amplitude in body axes [N], may be complex.

    Returns
    -------
    ndarray, shape (..., 6), complex
        ``[F, r x F]`` [N, N m] (equals ``G(r)^T F``).
    """
    rr = np.asarray(r, dtype=float)
    ff = np.asarray(force_xyz, dtype=complex)
    if rr.shape[-1:] != (3,) or ff.shape[-1:] != (3,):
        raise ValueError("r and force_xyz must have 3 components")
    ff, rr = np.broadcast_arrays(ff, rr)
    return np.concatenate([ff, np.cross(rr, ff)], axis=-1)


def base_input_to_displacement(
    value: ArrayLike, omega: ArrayLike, kind: str
) -> ComplexArray:
    """Convert a floor velocity or acceleration amplitude to displacement.

    Parameters
    ----------
    value : array_like, shape (6,) or (n_freq, 6)
        Floor motion amplitude: [m, rad], [m/s, rad/s] or [m/s^2, rad/s^2].
    omega : array_like, shape (n_freq,) or scalar
        Angular frequencies [rad/s].
    kind : {"displacement", "velocity", "acceleration"}
        What ``value`` is.

    Returns
    -------
    ndarray, shape (n_freq, 6) (or (6,) for a scalar omega), complex
        Floor displacement amplitude [m, rad]: ``value``, ``value / (i
        omega)`` or ``value / (-omega^2)``. At ``omega = 0`` a non-zero
        velocity or acceleration gives complex inf (a steady velocity or
        acceleration has no bounded displacement); zero stays zero.
    """
    if kind not in BASE_INPUTS:
        raise ValueError(f"kind must be one of {', '.join(BASE_INPUTS)}")
    w, scalar = as_omega(omega)
    v = as_input(value, w.size, "value")
    v = np.broadcast_to(v, (w.size, 6))
    if kind == "displacement":
        out = np.array(v, dtype=complex)
    else:
        factor = 1j * w if kind == "velocity" else -(w**2) + 0j
        out = safe_div(v, factor[:, None])
    return out[0] if scalar else out


def point_displacement(q: ArrayLike, r: ArrayLike) -> ComplexArray:
    """Displacement ``u = G(r) q`` of a body point, infinities kept (never nan).

    Parameters
    ----------
    q : array_like, shape (n_freq, 6)
        Displacement amplitude of the body [m, rad].
    r : array_like, shape (3,)
        Point relative to the CM [m].

    Returns
    -------
    ndarray, shape (n_freq, 3), complex
        Displacement of the point [m].
    """
    qq = np.asarray(q, dtype=complex).reshape(-1, 6)
    g = point_transform(np.asarray(r, dtype=float))
    with np.errstate(all="ignore"):
        finite = bool(np.isfinite(qq.sum()))  # one pass; inf - inf is nan, too
        if finite:  # DOF that never move add exact zeros: leave them out
            moving = np.flatnonzero(np.any(qq != 0, axis=0))
            u = qq[:, moving] @ g[:, moving].T
        else:
            u = qq @ g.T
    if not finite:  # rare: an undamped resonance on the grid
        for i in np.flatnonzero(~np.isfinite(qq).all(axis=1)):
            u[i] = safe_matvec(g, qq[i])
    return np.asarray(u, dtype=complex)


def support_stroke(
    q_rel: ArrayLike, position: ArrayLike, rotation: ArrayLike
) -> ComplexArray:
    """Deformation of one support along its own axes, ``R^T G(r) (q - q_g)``.

    Parameters
    ----------
    q_rel : array_like, shape (n_freq, 6)
        Displacement of the body relative to the floor [m, rad].
    position : array_like, shape (3,)
        The support point from the CM [m].
    rotation : array_like, shape (3, 3)
        The support's axes (columns) in body axes.

    Returns
    -------
    ndarray, shape (n_freq, 3), complex
        Stroke along the support's own x, y, z [m].
    """
    u = point_displacement(q_rel, position)  # body axes
    r = np.asarray(rotation, dtype=float)
    with np.errstate(all="ignore"):
        local = u @ r
    if not np.isfinite(u).all():  # an undamped resonance on the grid
        for i in np.flatnonzero(~np.isfinite(u).all(axis=1)):
            local[i] = safe_matvec(r.T, u[i])
    return np.asarray(local, dtype=complex)


def support_stroke_rows(
    q_rel: ArrayLike, positions: ArrayLike, rotations: ArrayLike
) -> tuple[np.ndarray, ComplexArray]:
    """The strokes of all supports that move, one row per support axis.

    Parameters
    ----------
    q_rel : array_like, shape (n_freq, 6)
        Displacement of the body relative to the floor [m, rad].
    positions : array_like, shape (n, 3)
        Support points from the CM [m].
    rotations : array_like, shape (n, 3, 3)
        Each support's axes (columns) in body axes.

    Returns
    -------
    rows : ndarray of int, shape (m,)
        Which support axes move, as ``3 * support + axis``; every other
        axis has a stroke of exactly zero at every frequency.
    strokes : ndarray, shape (m, n_freq), complex
        Their strokes along the support's own axes [m], contiguous over
        frequency (:func:`support_stroke` is one support's, transposed).
    """
    qq = np.asarray(q_rel, dtype=complex).reshape(-1, 6)
    pos = np.asarray(positions, dtype=float).reshape(-1, 3)
    rot = np.asarray(rotations, dtype=float).reshape(-1, 3, 3)
    if not np.isfinite(qq).all():  # an undamped resonance: keep inf, never nan
        each = [support_stroke(qq, p, r).T for p, r in zip(pos, rot, strict=True)]
        return np.arange(3 * len(pos)), np.concatenate(each).astype(complex)
    g = np.einsum("nja,njk->nak", rot, point_transform(pos)).reshape(-1, 6)
    # DOF that never move and axes they do not reach add exact zeros: leave
    # them out (a floor input along Z on a symmetric layout moves one DOF of
    # six and one axis of three)
    moving = np.flatnonzero(np.any(qq != 0, axis=0))
    live = np.flatnonzero(np.any(g[:, moving] != 0, axis=1))
    values = g[np.ix_(live, moving)] @ qq[:, moving].T
    return live, np.asarray(values, dtype=complex)


def support_force(
    stroke: ArrayLike,
    stiffness: ArrayLike,
    damping: ArrayLike,
    omega: ArrayLike,
    eta: float = 0.0,
) -> ComplexArray:
    """Force a support passes to the floor, ``(k (1 + i eta) + i omega c) stroke``.

    Parameters
    ----------
    stroke : array_like, shape (n_freq, 3)
        Deformation along the support's own axes [m].
    stiffness, damping : array_like, shape (3,)
        The support's stiffness [N/m] and viscous damping [N s/m], own axes.
    omega : array_like, shape (n_freq,)
        Angular frequencies [rad/s].
    eta : float
        Structural loss factor of the supports [-].

    Returns
    -------
    ndarray, shape (n_freq, 3), complex
        Force along the support's own axes [N] (modal damping ratios are not
        a support's force and are left out).
    """
    w, _ = as_omega(omega)
    k = np.asarray(stiffness, dtype=float)[None, :]
    c = np.asarray(damping, dtype=float)[None, :]
    dynamic = k * (1.0 + 1j * eta) + 1j * w[:, None] * c
    return safe_mul(np.asarray(stroke, dtype=complex), dynamic)


def support_force_amplitude(
    stroke: ArrayLike,
    stiffness: ArrayLike,
    damping: ArrayLike,
    omega: ArrayLike,
    eta: float = 0.0,
) -> FloatArray:
    """``|force|`` of :func:`support_force` from ``|stroke|``, row by row.

    ``|k (1 + i eta) + i omega c| = hypot(k, k eta + omega c)``, so the
    magnitude needs no complex arithmetic.

    Parameters
    ----------
    stroke : array_like, shape (m, n_freq)
        Stroke amplitudes of support axes [m] (may be inf), one row each as
        :func:`support_stroke_rows` gives them.
    stiffness, damping : array_like, shape (m,)
        Stiffness [N/m] and viscous damping [N s/m] of those axes.
    omega : array_like, shape (n_freq,)
        Angular frequencies [rad/s].
    eta : float
        Structural loss factor of the supports [-].

    Returns
    -------
    ndarray, shape (m, n_freq)
        Force amplitude along each axis [N]; an axis with no stiffness and
        no damping carries none, even at an infinite stroke.
    """
    w, _ = as_omega(omega)
    a = np.asarray(stroke, dtype=float)
    k = np.asarray(stiffness, dtype=float).reshape(-1, 1)
    c = np.asarray(damping, dtype=float).reshape(-1, 1)
    # sqrt(k^2 + (k eta + w c)^2) in place: a third of np.hypot's time, and
    # bounded stiffness and damping (config.bounds) cannot overflow the squares
    gain = c * w[None, :]
    gain += k * eta
    gain *= gain
    gain += k * k
    np.sqrt(gain, out=gain)
    with np.errstate(invalid="ignore"):
        gain *= a
    if not np.isfinite(a).all():
        gain = np.where((k == 0) & (c == 0), 0.0, gain)
    return np.asarray(gain, dtype=float)


def point_motion(
    q: ArrayLike, r: ArrayLike, omega: ArrayLike
) -> dict[str, ComplexArray]:
    """Displacement, velocity and acceleration of a body point.

    Parameters
    ----------
    q : array_like, shape (n_freq, 6) (or (6,) for a scalar omega)
        Displacement amplitude of the body [m, rad].
    r : array_like, shape (3,)
        Point relative to the CM [m].
    omega : array_like, shape (n_freq,) or scalar
        Angular frequencies [rad/s].

    Returns
    -------
    dict of str to ndarray, shape (n_freq, 3) (or (3,)), complex
        ``"displacement"`` ``u = G(r) q`` [m], ``"velocity"`` ``i omega u``
        [m/s], ``"acceleration"`` ``-omega^2 u`` [m/s^2].

    Notes
    -----
    Infinite displacements stay infinite and a zero displacement gives zero
    velocity and acceleration. An infinite displacement at ``omega = 0``
    (a static load on a free mode, a floor velocity or acceleration at
    0 Hz) has an indeterminate velocity and acceleration; they are returned
    as inf, which errs on the safe side. Start such sweeps above 0 Hz.
    """
    w, scalar = as_omega(omega)
    qq = np.asarray(q, dtype=complex).reshape(-1, 6)
    if qq.shape != (w.size, 6):
        raise ValueError("q must have shape (n_freq, 6) matching omega")
    u = point_displacement(qq, r)
    with np.errstate(all="ignore"):
        infinite = not np.isfinite(u.sum())
    if infinite:  # 0 * inf and inf * i omega need care
        velocity = safe_mul(u, 1j * w[:, None])
        acceleration = safe_mul(u, -(w[:, None] ** 2) + 0j)
    else:
        velocity = u * (1j * w[:, None])
        acceleration = u * -(w[:, None] ** 2)
    out = {"displacement": u, "velocity": velocity, "acceleration": acceleration}
    unknown = (~np.isfinite(u) & (w[:, None] == 0)) if infinite else None
    if unknown is not None and np.any(unknown):
        for key in ("velocity", "acceleration"):
            out[key] = np.where(unknown, complex_inf(1.0), out[key])
    return {key: v[0] for key, v in out.items()} if scalar else out


def load_vector(drives: Sequence[Drive]) -> ComplexArray:
    """Generalised load at the CM of the forces and torques among ``drives``.

    Parameters
    ----------
    drives : sequence of Drive
        Excitations; floor motions are ignored here.

    Returns
    -------
    ndarray, shape (6,), complex
        ``[F, M]`` [N, N m].
    """
    f = np.zeros(6, dtype=complex)
    for d in drives:
        if d.kind == "force":
            vec = np.zeros(3, dtype=complex)
            vec[d.index] = d.amplitude
            f += force_at_point(np.zeros(3) if d.r is None else d.r, vec)
        elif d.kind == "torque":
            f[3 + d.index] += d.amplitude
    return f


def ground_displacement(
    drives: Sequence[Drive], omega: np.ndarray
) -> ComplexArray | None:
    """Floor displacement amplitude of the floor motions among ``drives``.

    Parameters
    ----------
    drives : sequence of Drive
        Excitations; forces and torques are ignored here.
    omega : ndarray, shape (n_freq,)
        Angular frequencies [rad/s].

    Returns
    -------
    ndarray, shape (n_freq, 6), complex, or None
        Floor displacement [m, rad]; None without a floor motion.
    """
    base = [d for d in drives if d.kind == "base"]
    if not base:
        return None
    if all(d.base_input == "displacement" for d in base):
        # The same at every frequency: one row, broadcast (read-only).
        vec = np.zeros(6, dtype=complex)
        for d in base:
            vec[d.index] += d.amplitude
        return np.broadcast_to(vec, (np.size(omega), 6))
    total = np.zeros((np.size(omega), 6), dtype=complex)
    for d in base:
        vec = np.zeros(6, dtype=complex)
        vec[d.index] = d.amplitude
        total = total + base_input_to_displacement(vec, omega, d.base_input)
    return total
