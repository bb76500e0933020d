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

The weight (:mod:`eli_vib.physics.gravity`): :func:`stacked_load` gives the
static state of N designs under their weight (the elastic statics, batched),
the support forces on the body, their load stiffness ``K_g`` (added to ``K``
for the modes) and the load factor of each design, the multiple of its
weight at which it tips over (unstable at 1 or below); the closed forms have
them in closed form (``-W h`` on the rocking terms,
:func:`symmetric_load_factor`). An unstable motion has a negative
eigenvalue; its frequency is reported as 0 Hz, like a free one, and the load
factor says which it is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from eli_vib import STANDARD_GRAVITY
from eli_vib.physics.arrays import FloatArray
from eli_vib.physics.gravity import INSTABILITY_RTOL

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
    *,
    gravity: bool = True,
) -> FloatArray:
    """The six natural frequencies of the symmetric layout, on arrays [Hz].

    The closed forms of :mod:`eli_vib.physics.closed_form` (paper, Table 1
    and eqs. (15)-(37), with its errata): the pairs (X, phi_y) and
    (Y, phi_x) from the 2x2 dynamic matrices in cancellation-free form, Z
    and phi_z alone. With ``gravity`` (the default, as a platform's
    ``gravity_stiffness``) the load stiffness ``-W h`` (``W = m g``) enters
    both rocking terms, as ``closed_form.symmetric_modal(..., gravity=True)``;
    an unstable motion (negative square) is reported as 0 Hz (see
    :func:`symmetric_load_factor`).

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
    gravity : bool
        Include the load stiffness of the weight; False is the paper's
        idealisation.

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
    # W h / m [m^2/s^2]; none without equilibrium (kz = 0: the body falls)
    g_h = np.where(kz_ > 0, STANDARD_GRAVITY * h_, 0.0) if gravity else None
    if g_h is not None:  # -W h on both rocking terms (closed_form)
        p_phix2 -= m * g_h / jx_
        p_phiy2 -= m * g_h / jy_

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
        if g_h is None:
            with np.errstate(invalid="ignore", divide="ignore"):
                lam1 = np.where(lam2 > 0, product / np.where(lam2 > 0, lam2, 1.0), 0.0)
            return lam1, lam2
        # the weight can make d22 negative: there the larger root is
        # d11 + coupling^2 / (2 (root - delta)), free of cancellation
        # (closed_form._pair), and where it is 0 (uncoupled, d11 = 0) the
        # other root is d22
        neg = d22 < 0
        if neg.any():
            with np.errstate(invalid="ignore", divide="ignore"):
                alt = d11 + 0.5 * coupling * (coupling / (root - delta))
            lam2 = np.where(neg, alt, lam2)
        with np.errstate(invalid="ignore", divide="ignore"):
            lam1 = np.where(
                lam2 > 0, product / np.where(lam2 > 0, lam2, 1.0), d11 + d22
            )
        return lam1, lam2

    ah = np.abs(h_)
    lam1, lam2 = pair(
        p_x2,
        p_phiy2,
        8.0 * ah * kx_ / np.sqrt(m * jy_),
        # with gravity 4 k_x (4 a^2 k_z - W h) / (m J_y)
        16.0 * a_ * a_ * kx_ * kz_ / (m * jy_)
        - (0.0 if g_h is None else 4.0 * kx_ * g_h / jy_),
    )
    lam3, lam4 = pair(
        p_y2,
        p_phix2,
        8.0 * ah * ky_ / np.sqrt(m * jx_),
        16.0 * b_ * b_ * ky_ * kz_ / (m * jx_)
        - (0.0 if g_h is None else 4.0 * ky_ * g_h / jx_),
    )
    cols = sort6([lam1, lam2, lam3, lam4, p_z2, p_phiz2])
    lam = np.stack(cols, axis=-1)
    np.maximum(lam, 0.0, out=lam)
    np.sqrt(lam, out=lam)
    lam /= 2.0 * np.pi
    return np.asarray(lam.reshape(*args[0].shape, 6))


def symmetric_load_factor(
    mass: npt.ArrayLike,
    a: npt.ArrayLike,
    b: npt.ArrayLike,
    h: npt.ArrayLike,
    kz: npt.ArrayLike,
) -> FloatArray:
    """Load factor of the symmetric layout, on arrays: ``4 kz min(a, b)^2 / (W h)``.

    As ``closed_form.symmetric_load_factor``: the multiple of the weight at
    which the platform tips over (unstable where it is 1 or less); ``inf``
    where ``h <= 0`` (the weight does not overturn).
    """
    m, a_, b_, h_, kz_ = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (mass, a, b, h, kz))
    )
    w_h = m * STANDARD_GRAVITY * h_
    with np.errstate(divide="ignore", invalid="ignore"):
        out = 4.0 * kz_ * np.minimum(a_ * a_, b_ * b_) / np.where(h_ > 0, w_h, 1.0)
    return np.asarray(np.where(h_ > 0, out, np.inf))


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


@dataclass(frozen=True)
class Stack:
    """The matrices of N designs, and the support rows they are made of.

    ``K = sum_j w_j b_j b_j^T`` over the support axes ``j`` (``n`` supports,
    three axes each, in order), ``b = [e, r x e]`` with ``e`` the axis in
    body axes (the rotational springs come on top).
    """

    mass_matrix: np.ndarray
    """(N, 6, 6)."""
    stiffness: np.ndarray
    """(N, 6, 6) the elastic stiffness."""
    rows: np.ndarray
    """(N, 3 n, 6) ``b_j``, or (3 n, 6) where every design has the same
    support positions and axes (``shared``)."""
    weights: np.ndarray
    """(N, 3 n) ``w_j``, the translational stiffness [N/m]."""
    positions: np.ndarray
    """(N, n, 3) the load points [m]."""

    @property
    def shared(self) -> bool:
        """Every design has the same support geometry (``rows`` is 2-D)."""
        return self.rows.ndim == 2


def stacked_system(
    mass: npt.ArrayLike,
    inertia: npt.ArrayLike,
    positions: npt.ArrayLike,
    rotations: npt.ArrayLike,
    k: npt.ArrayLike,
    kr: npt.ArrayLike | None = None,
) -> Stack:
    """:func:`stacked_matrices` with the support rows (for :func:`stacked_load`)."""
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
    w = kk.reshape(n_cases, -1)
    krr = None if kr is None else np.asarray(kr, dtype=float)
    if krr is not None and not np.any(krr):
        krr = None
    if _same_in_every_case(pos) and _same_in_every_case(e):
        # one geometry: K = w @ (b_j b_j^T), one matrix product for the stack
        b1 = _rows(pos[0], e[0])
        # einsum, not BLAS: each row summed in one order, whatever the chunk
        outer_b = np.einsum("ki,kj->kij", b1, b1).reshape(len(b1), 36)
        kmat = np.einsum("Nk,kc->Nc", w, outer_b).reshape(n_cases, 6, 6)
        if krr is not None:  # rotational springs: b = [0, e]
            er1 = e[0].reshape(-1, 3)
            wr = np.broadcast_to(krr, kk.shape).reshape(n_cases, -1)
            outer = np.einsum("ki,kj->kij", er1, er1).reshape(len(er1), 9)
            kmat[:, 3:, 3:] += np.einsum("Nk,kc->Nc", wr, outer).reshape(n_cases, 3, 3)
        return Stack(mm, kmat, b1, w, pos)
    bf = _rows(pos, e).reshape(n_cases, -1, 6)
    kmat = np.swapaxes(bf * w[..., None], 1, 2) @ bf
    if krr is not None:  # rotational springs: b = [0, e]
        er = e.reshape(n_cases, -1, 3)
        wr = np.broadcast_to(krr, kk.shape).reshape(n_cases, -1)
        kmat[:, 3:, 3:] += np.swapaxes(er * wr[..., None], 1, 2) @ er
    kmat = 0.5 * (kmat + np.swapaxes(kmat, -1, -2))
    return Stack(mm, kmat, bf, w, pos)


def _same_in_every_case(a: np.ndarray) -> bool:
    """Whether a stacked array is one case broadcast (stride 0) or one case."""
    return a.shape[0] == 1 or a.strides[0] == 0


def _rows(pos: np.ndarray, e: np.ndarray) -> np.ndarray:
    """``b = [e, r x e]`` of each support axis: (..., n * 3, 6) for one design."""
    b = np.empty((*e.shape[:-1], 6))
    b[..., :3] = e
    b[..., 3:] = np.cross(pos[..., None, :], e)
    return b.reshape(*e.shape[:-3], -1, 6) if e.ndim == 3 else b


def stacked_matrices(
    mass: npt.ArrayLike,
    inertia: npt.ArrayLike,
    positions: npt.ArrayLike,
    rotations: npt.ArrayLike,
    k: npt.ArrayLike,
    kr: npt.ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Mass and (elastic) stiffness matrices of N designs, (N, 6, 6) each.

    ``K = sum_i G_i^T R_i diag(k_i) R_i^T G_i + E^T R_i diag(kr_i) R_i^T E``
    as :func:`eli_vib.physics.rigid_body.support_matrix`, for every design;
    the load stiffness of the weight is :func:`stacked_load`'s.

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
    s = stacked_system(mass, inertia, positions, rotations, k, kr)
    return s.mass_matrix, s.stiffness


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


PIVOT_MIN = 1e-8
"""Smallest squared Cholesky pivot of the unit-diagonal elastic stiffness for
the direct solve of the statics; a design below it (a free direction, or
nearly one) is solved by eigenvalues instead, with the free-direction rule
of ``checks.batch.static_deflection`` (eigenvalues below ``STATIC_FREE`` of
the largest are free)."""
STATIC_FREE = 1e-9
"""Eigenvalue (of the unit-diagonal stiffness, relative to its largest)
below which a direction counts as free in the statics."""
ROUND_OFF_FACTOR = 1e12
"""A load factor above this is round-off of a weight that does not tip the
design (supports level with the CM, say): reported as ``inf``."""
_REGULARISE = 1e-6
"""Shift of the unit-diagonal stiffness that tells, when a stack has a
singular design, which designs are (nearly) singular."""


class LoadState:
    """The static state of N designs under their weight, and its load stiffness.

    Attributes
    ----------
    q : ndarray, shape (N, 6)
        Static displacement ``K_e q = -m g e_z`` (no part along free
        directions); 0 where there is no equilibrium.
    reactions : ndarray, shape (N, n, 3)
        Static force of each support on the body along its own axes [N]
        (``analysis.modal``'s ``reactions``: own z positive in compression).
    k_gravity : ndarray, shape (N, 6, 6)
        Their load stiffness (as
        :func:`eli_vib.physics.gravity.geometric_stiffness`); 0 without
        equilibrium.
    load_factor : ndarray, shape (N,)
        The multiple of the weight at which each design tips over (as
        :func:`eli_vib.physics.gravity.load_factor`): unstable at 1 or below,
        ``inf`` where the weight only stiffens, nan without equilibrium.
    equilibrium : ndarray of bool, shape (N,)
        False where the weight acts along a free direction (the body falls).

    The closed-form state of the symmetric layout (:func:`symmetric_load`)
    makes ``q``, ``reactions`` and ``k_gravity`` only when asked (a study of
    a million cases needs the load factor alone).
    """

    def __init__(
        self,
        load_factor: np.ndarray,
        equilibrium: np.ndarray,
        q: np.ndarray | None = None,
        reactions: np.ndarray | None = None,
        k_gravity: np.ndarray | None = None,
        closed_form: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
    ) -> None:
        self.load_factor = load_factor
        self.equilibrium = equilibrium
        self._q, self._reactions, self._kg = q, reactions, k_gravity
        self._closed = closed_form  # (weight, h, kz) of the symmetric layout

    @property
    def q(self) -> np.ndarray:
        """(N, 6) the static displacement."""
        if self._q is None:
            weight, _, kz = self._sym()
            self._q = np.zeros((len(weight), 6))
            with np.errstate(divide="ignore", invalid="ignore"):
                self._q[:, 2] = np.where(self.equilibrium, -weight / (4.0 * kz), 0.0)
        return self._q

    @property
    def reactions(self) -> np.ndarray:
        """(N, n, 3) the support reactions along their own axes [N]."""
        if self._reactions is None:
            weight, _, _ = self._sym()
            self._reactions = np.zeros((len(weight), 4, 3))
            self._reactions[:, :, 2] = np.where(self.equilibrium, weight / 4.0, 0.0)[
                :, None
            ]
        return self._reactions

    @property
    def k_gravity(self) -> np.ndarray:
        """(N, 6, 6) the load stiffness."""
        if self._kg is None:
            weight, h, _ = self._sym()
            self._kg = np.zeros((len(weight), 6, 6))
            w_h = np.where(self.equilibrium, -weight * h, 0.0)
            self._kg[:, 3, 3] = self._kg[:, 4, 4] = w_h
        return self._kg

    def _sym(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        assert self._closed is not None
        return self._closed

    @property
    def unstable(self) -> np.ndarray:
        """(N,) the weight tips the design over (load factor 1 or less)."""
        return np.asarray(self.load_factor <= 1.0)

    def take(self, ok: np.ndarray) -> LoadState:
        """The designs ``ok`` (a boolean mask or indices)."""

        def pick(a: np.ndarray | None) -> np.ndarray | None:
            return None if a is None else a[ok]

        closed = None
        if self._closed is not None:
            w, h, kz = self._closed
            closed = (w[ok], h[ok], kz[ok])
        return LoadState(
            self.load_factor[ok],
            self.equilibrium[ok],
            pick(self._q),
            pick(self._reactions),
            pick(self._kg),
            closed,
        )


def stacked_load(mass: npt.ArrayLike, stack: Stack) -> LoadState:
    """Statics, support forces, load stiffness and load factor of N designs.

    The support forces follow from the elastic statics ``K_e q = -m g e_z``
    (batched Cholesky): each support axis ``j`` pushes the body with
    ``-w_j (b_j . q)`` along its axis ``e_j`` (``b_j . q`` is the motion of
    the load point along it), so ``F_i = -R_i diag(k_i) R_i^T u_i`` in body
    axes, as ``analysis.modal.analyse`` has it for one design; then ``K_g``
    of :func:`eli_vib.physics.gravity.geometric_stiffness` and the load
    factor, the smallest ``lambda > 0`` with ``K_e + lambda K_g`` singular.
    As ``K_g`` is a rotation block ``G`` only, ``K_e + lambda K_g`` is
    singular where ``S + lambda G`` is, ``S`` the Schur complement of the
    translations (``S = L_22 L_22^T`` from the Cholesky factor of ``K_e``):
    ``lambda = -1 / mu_min`` of the 3x3 ``L_22^-1 G L_22^-T``, whose lowest
    eigenvalue is taken in closed form. Whether a design is unstable
    (``lambda <= 1``) is decided by the pivots of ``S + G`` (exact to
    round-off); the value of ``lambda`` is good to about 1e-13 relative,
    1e-8 where two motions tip at the same load (a double lowest
    eigenvalue: the closed form's known weakness).

    Designs whose elastic stiffness is (nearly) singular are solved by
    eigenvalues (free directions dropped, as the single-design solver; a
    free direction that the weight overturns gives a load factor 0).

    Parameters
    ----------
    mass : array_like, shape (N,)
    stack : Stack
        The designs (:func:`stacked_system`).
    """
    ke = stack.stiffness
    n_cases = ke.shape[0]
    weight = np.asarray(mass, dtype=float).reshape(-1) * STANDARD_GRAVITY
    lower, direct = _cholesky(ke)
    q = np.zeros((n_cases, 6))
    ok = np.ones(n_cases, dtype=bool)
    if direct.all():
        q = _cholesky_solve(lower, weight)
    elif direct.any():
        q[direct] = _cholesky_solve(lower[direct], weight[direct])
    # numbers out of the floating-point range: no statics (the case is left
    # out by its frequencies); the others by eigenvalues
    finite = np.ones(n_cases, dtype=bool)
    if not direct.all():
        finite[~direct] = np.isfinite(ke[~direct]).all(axis=(1, 2))
        ke = np.where(finite[:, None, None], ke, np.eye(6))
        ok[~direct], q[~direct] = _eigen_statics(ke[~direct], weight[~direct])
        ok &= finite
        q[~ok] = 0.0
    reactions, kg = _forces(stack, q)
    if not ok.all():
        kg[~ok] = 0.0
    factor = np.empty(n_cases)
    g = kg[:, 3:, 3:]
    if direct.all():
        factor = _factor_direct(lower[:, 3:, 3:], g)
    elif direct.any():
        factor[direct] = _factor_direct(lower[direct][:, 3:, 3:], g[direct])
    if not direct.all():
        factor[~direct] = _factor_free(ke[~direct], kg[~direct])
    return LoadState(np.where(ok, factor, np.nan), ok, q, reactions, kg)


def _forces(stack: Stack, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Static reactions (N, n, 3) along the support axes and their ``K_g`` (N, 6, 6).

    Axis ``j`` pushes the body with ``p_j = -w_j (b_j . q)`` along ``e_j``:
    ``F_i = sum_a p_ia e_ia`` and ``sum_i F_i r_i^T = sum_j p_j e_j r_j^T``.
    """
    rows = stack.rows
    n_cases = len(q)
    n_sup = stack.weights.shape[1] // 3
    if stack.shared:  # one geometry: two matrix products for the stack
        # (einsum, not BLAS: the same numbers whatever the chunk size)
        push = -stack.weights * np.einsum("Nj,kj->Nk", q, rows)
        r = np.repeat(stack.positions[0], 3, axis=0)  # r_j of each axis
        tensor = np.einsum("ja,jb->jab", rows[:, :3], r).reshape(len(rows), 9)
        outer = np.einsum("Nk,kc->Nc", push, tensor).reshape(n_cases, 3, 3)
    else:
        push = -stack.weights * (rows @ q[:, :, None])[:, :, 0]
        f = (rows[:, :, :3] * push[:, :, None]).reshape(n_cases, n_sup, 3, 3)
        outer = np.swapaxes(f.sum(axis=2), 1, 2) @ stack.positions
    return push.reshape(n_cases, n_sup, 3), _from_outer(outer)


def _from_outer(outer: np.ndarray) -> np.ndarray:
    """``K_g`` (N, 6, 6) from ``C = sum_i F_i r_i^T``: ``tr(C) I - sym(C)``."""
    dot = outer[:, 0, 0] + outer[:, 1, 1] + outer[:, 2, 2]
    out = np.zeros((len(outer), 6, 6))
    out[:, 3:, 3:] = -0.5 * (outer + np.swapaxes(outer, 1, 2))
    for j in range(3, 6):
        out[:, j, j] += dot
    return out


def symmetric_load(
    mass: npt.ArrayLike,
    a: npt.ArrayLike,
    b: npt.ArrayLike,
    h: npt.ArrayLike,
    kz: npt.ArrayLike,
) -> LoadState:
    """:class:`LoadState` of the symmetric layout in closed form.

    Each support carries ``W/4`` along its own z (a pure drop of
    ``W / (4 kz)``, no tilt); ``K_g`` is ``-W h`` on ``phi_x`` and ``phi_y``;
    the load factor is :func:`symmetric_load_factor`. No equilibrium where
    ``kz = 0``.
    """
    m, a_, b_, h_, kz_ = (
        x.ravel()
        for x in np.broadcast_arrays(
            *(np.asarray(x, dtype=float) for x in (mass, a, b, h, kz))
        )
    )
    ok = kz_ > 0
    weight = m * STANDARD_GRAVITY
    factor = np.where(ok, symmetric_load_factor(m, a_, b_, h_, kz_), np.nan)
    return LoadState(factor, ok, closed_form=(weight, h_, kz_))


def _cholesky(ke: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cholesky factors of the stack, and which designs are safely positive definite.

    A design whose unit-diagonal pivots fall below :data:`PIVOT_MIN` (or
    whose factorisation fails) is not ``direct``; its factor is meaningless.
    """
    diag = np.diagonal(ke, axis1=1, axis2=2)
    d = np.sqrt(np.where(diag > 0, diag, 1.0))
    try:
        lower = np.linalg.cholesky(ke)
    except np.linalg.LinAlgError:  # some design is singular: find which
        ks = ke / (d[:, :, None] * d[:, None, :]) + _REGULARISE * np.eye(6)
        piv = np.diagonal(np.linalg.cholesky(ks), axis1=1, axis2=2)
        maybe = np.min(piv * piv, axis=1) > 2 * _REGULARISE
        lower = np.zeros_like(ke)
        try:
            lower[maybe] = np.linalg.cholesky(ke[maybe])
        except np.linalg.LinAlgError:
            return lower, np.zeros(len(ke), dtype=bool)
    else:
        maybe = np.ones(len(ke), dtype=bool)
    piv = np.diagonal(lower, axis1=1, axis2=2) / d
    return lower, maybe & (np.min(piv * piv, axis=1) > PIVOT_MIN)


def _cholesky_solve(lower: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """``L L^T q = -W e_z`` by substitution, on columns (6 x 6, no LAPACK calls)."""
    n = lower.shape[1]
    y = np.zeros((len(lower), n))
    rhs = np.zeros((len(lower), n))
    rhs[:, 2] = -weight
    for i in range(n):
        acc = rhs[:, i].copy()
        for j in range(i):
            acc -= lower[:, i, j] * y[:, j]
        y[:, i] = acc / lower[:, i, i]
    x = np.zeros_like(y)
    for i in reversed(range(n)):
        acc = y[:, i].copy()
        for j in range(i + 1, n):
            acc -= lower[:, j, i] * x[:, j]
        x[:, i] = acc / lower[:, i, i]
    return x


def _factor_direct(l22: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Load factor from ``S = L_22 L_22^T`` and ``G`` (3x3 stacks)."""
    a, b, c = l22[:, 0, 0], l22[:, 1, 0], l22[:, 1, 1]
    d, e, f = l22[:, 2, 0], l22[:, 2, 1], l22[:, 2, 2]
    inv = np.zeros_like(l22)  # L_22^-1, lower triangular, in closed form
    inv[:, 0, 0] = 1.0 / a
    inv[:, 1, 1] = 1.0 / c
    inv[:, 2, 2] = 1.0 / f
    inv[:, 1, 0] = -b / (a * c)
    inv[:, 2, 1] = -e / (c * f)
    inv[:, 2, 0] = (b * e - c * d) / (a * c * f)
    bmat = inv @ g @ np.swapaxes(inv, 1, 2)
    mu = _lowest_eigenvalue(bmat)
    with np.errstate(divide="ignore"):
        factor = np.where(mu < 0, -1.0 / np.where(mu < 0, mu, -1.0), np.inf)
    factor[factor > ROUND_OFF_FACTOR] = np.inf
    # the verdict at 1 from the pivots of S + G (exact to round-off)
    total = l22 @ np.swapaxes(l22, 1, 2) + g
    unstable = ~_positive_definite(total)
    return np.where(
        unstable,
        np.minimum(factor, 1.0),
        np.where(factor <= 1.0, np.nextafter(1.0, 2.0), factor),
    )


def _positive_definite(c: np.ndarray) -> np.ndarray:
    """Whether each symmetric 3x3 is positive definite (its LDL^T pivots)."""
    c00, c01, c02 = c[:, 0, 0], c[:, 0, 1], c[:, 0, 2]
    c11, c12, c22 = c[:, 1, 1], c[:, 1, 2], c[:, 2, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        l10, l20 = c01 / c00, c02 / c00
        d1 = c11 - l10 * c01
        r12 = c12 - l20 * c01
        d2 = c22 - l20 * c02 - r12 * r12 / d1
    return np.asarray((c00 > 0) & (d1 > 0) & (d2 > 0))


def _lowest_eigenvalue(b: np.ndarray) -> np.ndarray:
    """Lowest eigenvalue of symmetric 3x3 stacks, in closed form (trigonometric)."""
    b00, b11, b22 = b[:, 0, 0], b[:, 1, 1], b[:, 2, 2]
    b01 = 0.5 * (b[:, 0, 1] + b[:, 1, 0])
    b02 = 0.5 * (b[:, 0, 2] + b[:, 2, 0])
    b12 = 0.5 * (b[:, 1, 2] + b[:, 2, 1])
    off = b01 * b01 + b02 * b02 + b12 * b12
    mean = (b00 + b11 + b22) / 3.0
    e0, e1, e2 = b00 - mean, b11 - mean, b22 - mean
    p = np.sqrt((e0 * e0 + e1 * e1 + e2 * e2 + 2.0 * off) / 6.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        det = e0 * (e1 * e2 - b12 * b12) - b01 * (b01 * e2 - b12 * b02)
        det += b02 * (b01 * b12 - e1 * b02)
        r = np.where(p > 0, det / (2.0 * p * p * p), 0.0)
    phi = np.arccos(np.clip(r, -1.0, 1.0)) / 3.0
    return np.asarray(mean + 2.0 * p * np.cos(phi + 2.0 * np.pi / 3.0))


def _eigen_statics(ke: np.ndarray, weight: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``K_e q = -W e_z`` off the free directions: (equilibrium, q), as checks.batch."""
    diag = np.diagonal(ke, axis1=1, axis2=2)
    d = np.sqrt(np.where(diag > 0, diag, 1.0))
    ks = ke / (d[:, :, None] * d[:, None, :])
    fs = np.zeros((len(ke), 6))
    fs[:, 2] = -weight / d[:, 2]
    w, v = np.linalg.eigh(ks)
    keep = w > STATIC_FREE * np.maximum(w.max(axis=1, keepdims=True), 0.0)
    proj = np.einsum("Nij,Ni->Nj", v, fs)
    scale = np.abs(fs).max(axis=1, keepdims=True)
    along_free = np.abs(np.where(keep, 0.0, proj)) > 1e-9 * np.maximum(scale, 1e-300)
    with np.errstate(divide="ignore", invalid="ignore"):
        coef = np.where(keep, proj / np.where(keep, w, 1.0), 0.0)
    return ~along_free.any(axis=1), np.einsum("Nij,Nj->Ni", v, coef) / d


def _factor_free(ke: np.ndarray, kg: np.ndarray) -> np.ndarray:
    """Load factor off the free directions of ``K_e`` (eigenvalues).

    A free direction that ``K_g`` overturns gives 0.
    """
    diag = np.diagonal(ke, axis1=1, axis2=2)
    d = np.sqrt(np.where(diag > 0, diag, 1.0))
    ks = ke / (d[:, :, None] * d[:, None, :])
    gs = kg / (d[:, :, None] * d[:, None, :])
    w, v = np.linalg.eigh(ks)
    keep = w > STATIC_FREE * np.maximum(w.max(axis=1, keepdims=True), 0.0)
    inv = np.where(keep, 1.0 / np.sqrt(np.where(keep, w, 1.0)), 0.0)
    a = np.swapaxes(v, 1, 2) @ gs @ v
    restrained = a * inv[:, :, None] * inv[:, None, :]
    mu = np.linalg.eigvalsh(0.5 * (restrained + np.swapaxes(restrained, 1, 2)))[:, 0]
    free_part = np.where(~keep[:, :, None] & ~keep[:, None, :], a, 0.0)
    top = np.maximum(np.abs(gs).reshape(len(gs), -1).max(axis=1), 1e-300)
    on_free = np.linalg.eigvalsh(free_part)[:, 0]
    with np.errstate(divide="ignore"):
        factor = np.where(mu < 0, -1.0 / np.where(mu < 0, mu, -1.0), np.inf)
    factor[factor > ROUND_OFF_FACTOR] = np.inf
    return np.where(on_free < -INSTABILITY_RTOL * top, 0.0, factor)
