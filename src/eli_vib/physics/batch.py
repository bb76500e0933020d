"""Many designs at once: stacked (N, 6, 6) matrices and batched eigen-solutions.

The kernel of ``eli-vib study`` and ``eli-vib tune``: arrays of parameters
in, arrays of natural frequencies (and mode shapes) out, never one design per
Python call. Two routes:

- :func:`symmetric_frequencies`: the paper's closed forms for four identical
  supports at (+-a, +-b, -h) and a diagonal inertia, on arrays;
- :func:`stacked_matrices` and :func:`stacked_modes`: any supports and a full
  inertia tensor, assembled as (N, 6, 6) stacks and solved with
  ``numpy.linalg.eigh`` on the stack after the Cholesky reduction of M.

A direction the supports leave free gives an eigenvalue of round-off size;
below ``FREE_RTOL`` of the largest it is reported as 0 Hz.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from eli_vib.physics.arrays import FloatArray

FREE_RTOL = 1e-13
"""An eigenvalue below this fraction of the design's largest is a free mode:
a few hundred times the round-off of ``eigh`` (about 1e-16 of the largest), so
a very soft but restrained direction (kx = 1e-6 beside kz = 1e5) stays a mode,
as in the single-design solver, which decides by the supports' geometry."""


def symmetric_frequencies(
    mass: npt.ArrayLike,
    jx: npt.ArrayLike,
    jy: npt.ArrayLike,
    jz: npt.ArrayLike,
    a: npt.ArrayLike,
    b: npt.ArrayLike,
    h: npt.ArrayLike,
    kx: npt.ArrayLike,
    ky: npt.ArrayLike,
    kz: npt.ArrayLike,
) -> FloatArray:
    """The six natural frequencies of the symmetric layout, on arrays [Hz].

    The closed forms of :mod:`eli_vib.physics.closed_form` (paper, Table 1
    and eqs. (15)-(37), with its errata): the pairs (X, phi_y) and
    (Y, phi_x) from the 2x2 dynamic matrices in cancellation-free form, Z
    and phi_z alone.

    Parameters
    ----------
    mass : array_like
        Body mass [kg].
    jx, jy, jz : array_like
        Principal moments of inertia about the CM [kg m^2].
    a, b, h : array_like
        Support half-spacings along x, y and the CM height [m].
    kx, ky, kz : array_like
        Stiffness of each of the four supports [N/m].

    Returns
    -------
    ndarray, shape (N, 6)
        Ascending natural frequencies of each design (broadcast shape N).
    """
    args = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (mass, jx, jy, jz, a, b, h, kx, ky, kz))
    )
    m, jx_, jy_, jz_, a_, b_, h_, kx_, ky_, kz_ = (x.ravel() for x in args)
    p_x2 = 4.0 * kx_ / m
    p_y2 = 4.0 * ky_ / m
    p_z2 = 4.0 * kz_ / m
    p_phix2 = 4.0 * (b_ * b_ * kz_ + h_ * h_ * ky_) / jx_
    p_phiy2 = 4.0 * (h_ * h_ * kx_ + a_ * a_ * kz_) / jy_
    p_phiz2 = 4.0 * (a_ * a_ * ky_ + b_ * b_ * kx_) / jz_

    def pair(
        d11: np.ndarray, d22: np.ndarray, coupling: np.ndarray, product: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        delta = d22 - d11
        big = max(
            float(np.max(np.abs(delta), initial=0.0)),
            float(np.max(coupling, initial=0.0)),
        )
        if big < 1e150:  # the squares cannot overflow: a third of np.hypot's time
            root = np.sqrt(delta * delta + coupling * coupling)
        else:
            root = np.hypot(delta, coupling)
        lam2 = 0.5 * (d11 + d22 + root)
        with np.errstate(invalid="ignore", divide="ignore"):
            lam1 = np.where(lam2 > 0, product / np.where(lam2 > 0, lam2, 1.0), 0.0)
        return lam1, lam2

    ah = np.abs(h_)
    lam1, lam2 = pair(
        p_x2,
        p_phiy2,
        8.0 * ah * kx_ / np.sqrt(m * jy_),
        16.0 * a_ * a_ * kx_ * kz_ / (m * jy_),
    )
    lam3, lam4 = pair(
        p_y2,
        p_phix2,
        8.0 * ah * ky_ / np.sqrt(m * jx_),
        16.0 * b_ * b_ * ky_ * kz_ / (m * jx_),
    )
    cols = sort6([lam1, lam2, lam3, lam4, p_z2, p_phiz2])
    lam = np.stack(cols, axis=-1)
    np.maximum(lam, 0.0, out=lam)
    np.sqrt(lam, out=lam)
    lam /= 2.0 * np.pi
    return np.asarray(lam.reshape(*args[0].shape, 6))


# An optimal sorting network of six inputs (12 compare-exchanges): on
# columns of a million rows it is ten times faster than np.sort(axis=1).
_NETWORK6 = (
    (0, 5), (1, 3), (2, 4), (1, 2), (3, 4), (0, 3),
    (2, 5), (0, 1), (2, 3), (4, 5), (1, 2), (3, 4),
)  # fmt: skip


def sort6(columns: list[np.ndarray]) -> list[np.ndarray]:
    """Sort six arrays elementwise: ``out[0] <= ... <= out[5]`` at every index."""
    c = list(columns)
    for i, j in _NETWORK6:
        lo = np.minimum(c[i], c[j])
        c[j] = np.maximum(c[i], c[j])
        c[i] = lo
    return c


def stacked_matrices(
    mass: npt.ArrayLike,
    inertia: npt.ArrayLike,
    positions: npt.ArrayLike,
    rotations: npt.ArrayLike,
    k: npt.ArrayLike,
    kr: npt.ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Mass and stiffness matrices of N designs, (N, 6, 6) each.

    ``K = sum_i G_i^T R_i diag(k_i) R_i^T G_i + E^T R_i diag(kr_i) R_i^T E``
    as :func:`eli_vib.physics.rigid_body.support_matrix`, for every design.

    Parameters
    ----------
    mass : array_like, shape (N,)
        Body mass [kg].
    inertia : array_like, shape (N, 3, 3)
        Inertia tensor about the CM [kg m^2].
    positions : array_like, shape (N, n, 3)
        Support points [m].
    rotations : array_like, shape (N, n, 3, 3) or (n, 3, 3)
        Support axes (columns) in body axes.
    k, kr : array_like, shape (N, n, 3)
        Translational [N/m] and rotational [N m/rad] stiffness, own axes.
    """
    m = np.asarray(mass, dtype=float).reshape(-1)
    n_cases = m.size
    pos = np.asarray(positions, dtype=float)
    rot = np.broadcast_to(np.asarray(rotations, dtype=float), (*pos.shape, 3))
    pos = np.broadcast_to(pos, rot.shape[:-1])
    kk = np.asarray(k, dtype=float)
    mm = np.zeros((n_cases, 6, 6))
    mm[:, 0, 0] = mm[:, 1, 1] = mm[:, 2, 2] = m
    mm[:, 3:, 3:] = np.asarray(inertia, dtype=float)
    # K = sum over support axes of k b b^T with b = G(r)^T e = [e, r x e], e
    # the axis in body axes: one (6 x 3n) @ (3n x 6) product per design (five
    # times faster than G^T S G with 3 x 3 blocks)
    e = np.swapaxes(rot, -1, -2)  # (N, n, axis, 3): e[..., a, :] = R[:, a]
    b = np.empty((*e.shape[:-1], 6))
    b[..., :3] = e
    b[..., 3:] = np.cross(pos[..., None, :], e)
    bf = b.reshape(n_cases, -1, 6)
    w = kk.reshape(n_cases, -1)
    kmat = np.swapaxes(bf * w[..., None], 1, 2) @ bf
    if kr is not None:
        krr = np.asarray(kr, dtype=float)
        if np.any(krr):  # rotational springs: b = [0, e]
            er = e.reshape(n_cases, -1, 3)
            wr = np.broadcast_to(krr, kk.shape).reshape(n_cases, -1)
            kmat[:, 3:, 3:] += np.swapaxes(er * wr[..., None], 1, 2) @ er
    kmat = 0.5 * (kmat + np.swapaxes(kmat, -1, -2))
    return mm, kmat


def _reduction(mm: np.ndarray) -> np.ndarray:
    """``T = L^-1`` with ``M = L L^T`` (block: 1/sqrt(m) and chol(J)^-1)."""
    t = np.zeros_like(mm)
    s = 1.0 / np.sqrt(mm[:, 0, 0])
    t[:, 0, 0] = t[:, 1, 1] = t[:, 2, 2] = s
    t[:, 3:, 3:] = np.linalg.inv(np.linalg.cholesky(mm[:, 3:, 3:]))
    return t


def stacked_modes(
    mm: npt.ArrayLike, kmat: npt.ArrayLike, *, shapes: bool = False
) -> tuple[FloatArray, FloatArray | None]:
    """Natural frequencies (and mass-normalised mode shapes) of N designs.

    Parameters
    ----------
    mm, kmat : array_like, shape (N, 6, 6)
        Mass and stiffness matrices.
    shapes : bool
        Also return the mode shapes.

    Returns
    -------
    frequency_hz : ndarray, shape (N, 6)
        Ascending; free modes (eigenvalue below ``FREE_RTOL`` of the largest)
        are 0.
    shapes : ndarray, shape (N, 6, 6) or None
        Columns ``phi_j`` with ``phi^T M phi = I``.
    """
    m = np.asarray(mm, dtype=float)
    t = _reduction(m)
    a = t @ np.asarray(kmat, dtype=float) @ np.swapaxes(t, -1, -2)
    if shapes:
        lam, v = np.linalg.eigh(a)
        phi = np.swapaxes(t, -1, -2) @ v
    else:
        lam, phi = np.linalg.eigvalsh(a), None
    top = np.max(np.abs(lam), axis=1, keepdims=True)
    lam = np.where(lam <= FREE_RTOL * top, 0.0, lam)
    return np.sqrt(lam) / (2.0 * np.pi), phi
