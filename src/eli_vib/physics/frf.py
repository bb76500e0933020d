"""Frequency response of the rigid body on elastic supports: the modal response model.

Equations (e^{i omega t} time dependence, amplitudes are complex):

* load ``f``: ``M q'' + C q' + K q = f`` gives
  ``(K* - omega^2 M + i omega C) Q = F``                          (R1)
* rigid motion ``q_g`` of the floor under all supports:
  ``M q'' + C (q' - q_g') + K (q - q_g) = 0`` gives
  ``(K* - omega^2 M + i omega C) Q = (K* + i omega C) Q_g``        (R2)

with ``K* = K (1 + i eta)`` (structural loss factor ``eta``) and ``C`` the
support viscous damping plus the modal viscous damping
``C_modal = M Phi diag(2 zeta_j omega_j) Phi^T M``. Both damping models act
on the motion of the body relative to the floor, as support damping does.

Two evaluation paths share one set of undamped modes ``Phi`` (mass
normalised, ``Phi^T M Phi = I``, ``Phi^T K Phi = diag(omega_j^2)``):

* modes the modal damping matrix ``D = Phi^T C Phi`` leaves uncoupled are
  summed as one-DOF terms ``1 / (omega_j^2 (1 + i eta) - omega^2 + i omega
  D_jj)`` (modal superposition; exact because all six modes are kept);
* groups of modes coupled by ``D`` (non-classical damping) go through the
  first-order form: the state matrix of the group is eigen-decomposed once
  and the response is a sum of ``residue / (i omega - lambda_r)``.

Both are vectorised over frequency. An undamped response at an exact natural
frequency is unbounded: it is returned as a complex infinity (never nan),
and ``0 * inf`` is taken as 0 (an input of zero gives a response of zero).
See ``docs/response.md``.

References
----------
.. [1] Analysis of the support vibrations for the ELI-NP system with impact
   on the human body and optoelectronic equipment, Eq. (44)-(48).
.. [2] K.-J. Bathe, Finite Element Procedures, 2nd ed., 2014 (mode
   superposition).
.. [3] F. Tisseur and K. Meerbergen, "The quadratic eigenvalue problem",
   SIAM Review 43(2), 2001 (linearisation of a quadratic matrix polynomial).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from eli_vib.physics.arrays import (
    ComplexArray,
    FloatArray,
    as_input,
    as_omega,
    complex_inf,
    safe_div,
    safe_matmul,
    safe_matvec,
    safe_mul,
    safe_sum,
)
from eli_vib.physics.modal import Constraints, dof_groups, solve_modes

COUPLING_TOL = 1e-10
"""Modes j, k count as coupled by damping when |D_jk| > tol sqrt(D_jj D_kk)."""

DAMPING_CLEAN = 1e-14
"""Modal damping entries below this fraction of the largest are round-off."""

UNDAMPED_SNAP = 1e-12
"""An undamped mode is at resonance when |omega^2 - omega_j^2| <= this * omega_j^2.

This absorbs the round-off of converting a natural frequency to Hz and back,
so that a grid point placed at a natural frequency gives inf, not 1e16.
"""

STATE_SPACE_COND = 1e6
"""Largest condition number of the state-space eigenvectors that is used.

Above it (near-defective, e.g. a critically damped coupled mode) the group
falls back to solving its small complex system per frequency (vectorised).
"""

CHUNK = 16384
"""Frequencies evaluated per block by the vectorised paths (cache size)."""


@dataclass(frozen=True)
class _Solved:
    """Small complex systems for damping-coupled groups that are near-defective.

    Used when the state-space eigenvectors of a group are too ill-conditioned
    (e.g. a critically damped coupled mode): the group's modal dynamic
    stiffness is then solved per frequency, vectorised.
    """

    index: NDArray[np.intp]
    """Mode indices of the group."""
    damping: FloatArray
    """Modal damping block ``D_GG`` [1/s]."""


@dataclass(frozen=True)
class ResponseModel:
    """Undamped modes and modal damping, ready for fast evaluation.

    Build it with :func:`response_model`; it depends only on ``M``, ``K``,
    ``C``, ``zeta`` and ``eta``, so build it once and evaluate many times.

    Attributes
    ----------
    mass : ndarray, shape (6, 6)
        Mass matrix [kg, kg m^2].
    shapes : ndarray, shape (6, 6)
        Mass-normalised undamped mode shapes (columns).
    omega_n : ndarray, shape (6,)
        Undamped natural angular frequencies [rad/s] (0 for free modes).
    rigid : ndarray of bool, shape (6,)
        Free (rigid-body) modes.
    kstar : ndarray, shape (6,)
        Complex modal stiffness ``omega_j^2 (1 + i eta)`` [rad^2/s^2].
    damping : ndarray, shape (6, 6)
        Modal viscous damping ``Phi^T C Phi + diag(2 zeta_j omega_j)`` [1/s].
    single : ndarray of int
        Modes that damping leaves uncoupled, summed one by one.
    poles : ndarray, shape (n_poles,)
        Eigenvalues ``lambda_r`` of the first-order form of the modes coupled
        by damping [rad/s].
    left : ndarray, shape (n_poles, 6)
        Rows of the inverse eigenvector matrix acting on the modal force of
        each group (zero outside the group) [s/rad].
    right : ndarray, shape (6, n_poles)
        Modal displacement part of each eigenvector (zero outside its group).
    solved : tuple
        Damping-coupled groups too near-defective for the eigen-decomposition.
    floor_load : ndarray, shape (6, 6), or None
        ``-(1 + i eta) K_g``: the load stiffness of the weight
        (:mod:`eli_vib.physics.gravity`) is part of ``K`` but acts on the
        body's absolute rotation, not on its motion relative to the floor,
        so a floor rotation ``Q_g`` drives the body with
        ``(K* + i omega C) Q_g + floor_load Q_g`` (Eq. R2 with ``K = K_e +
        K_g``). None without it.
    """

    mass: FloatArray
    shapes: FloatArray
    omega_n: FloatArray
    rigid: NDArray[np.bool_]
    kstar: ComplexArray
    damping: FloatArray
    single: NDArray[np.intp]
    poles: ComplexArray
    left: ComplexArray
    right: ComplexArray
    solved: tuple[_Solved, ...] = ()
    floor_load: ComplexArray | None = None

    def notes(self, what: str = "the response") -> list[str]:
        """What the evaluations so far say about the model's range (none here).

        The model of a platform on stiffness tables says which tables they
        went beyond (:mod:`eli_vib.physics.elastomer_frf`).
        """
        return []

    @property
    def classical(self) -> bool:
        """True when damping is classical (modal superposition only)."""
        return self.poles.size == 0 and not self.solved

    def _single_denominator(self, omega: FloatArray) -> ComplexArray:
        """``omega_j^2 (1 + i eta) - omega^2 + i omega D_jj``, shape (ns, n_freq)."""
        j = self.single
        dj = np.diag(self.damping)[j]
        den = np.multiply(dj[:, None], 1j * omega)
        den += self.kstar[j][:, None]
        w2 = omega * omega
        den -= w2
        on2 = self.omega_n[j] ** 2
        undamped = (self.kstar[j].imag == 0) & (dj == 0) & (on2 > 0)
        for row in np.flatnonzero(undamped):
            snap = np.abs(w2 - on2[row]) <= UNDAMPED_SNAP * on2[row]
            den[row, snap] = 0.0
        return den

    # ---- fast, vectorised over frequency --------------------------------
    # Arrays are laid out (term, frequency) so that numpy's inner loops run
    # over the long frequency axis, and frequencies go in blocks of CHUNK so
    # that the temporaries stay in cache.

    def _fast(
        self, omega: FloatArray, b0: ComplexArray, b1: ComplexArray
    ) -> ComplexArray:
        """Physical response to the modal force ``b0 + i omega b1``.

        ``b0`` and ``b1`` have shape (1, n) (same at every frequency) or
        (n_freq, n).
        """
        q = np.empty((omega.size, 6), dtype=complex)
        for start in range(0, omega.size, CHUNK):
            sl = slice(start, start + CHUNK)
            q[sl] = self._fast_block(
                omega[sl],
                b0 if b0.shape[0] == 1 else b0[sl],
                b1 if b1.shape[0] == 1 else b1[sl],
            )
        return q

    def _fast_block(
        self, omega: FloatArray, b0: ComplexArray, b1: ComplexArray
    ) -> ComplexArray:
        """One block of :meth:`_fast`."""
        iw = 1j * omega
        npol = self.poles.size
        ns = self.single.size
        coeff = np.empty((npol + ns, omega.size), dtype=complex)
        weights = np.empty((npol + ns, 6), dtype=complex)
        if npol:
            # p = sum_r right_r left_r (b0 + lambda_r b1) / (s - lambda_r):
            # the constant term sum_r right_r left_r b1 of the split
            # (b0 + s b1) / (s - lambda) = b1 + (b0 + lambda b1) / (s - lambda)
            # is zero (top-right block of V V^-1 = I), so it is left out.
            cg = coeff[:npol]
            np.subtract(iw, self.poles[:, None], out=cg)
            phys = (self.shapes @ self.right).T
            if b0.shape[0] == 1 and b1.shape[0] == 1:
                rho = self.left @ b0[0] + self.poles * (self.left @ b1[0])
                np.divide(1.0, cg, out=cg)
                weights[:npol] = rho[:, None] * phys
            else:
                rho_t = self.left @ b0.T + self.poles[:, None] * (self.left @ b1.T)
                np.divide(rho_t, cg, out=cg)
                weights[:npol] = phys
        if ns:
            j = self.single
            cs = coeff[npol:]
            np.multiply(b1[:, j].T, iw, out=cs)
            cs += b0[:, j].T
            cs /= self._single_denominator(omega)
            weights[npol:] = self.shapes[:, j].T
        q = coeff.T @ weights
        for g in self.solved:
            b = b0[:, g.index] + iw[:, None] * b1[:, g.index]
            q += solve_rows(self._group_matrix(g, omega), b) @ (
                self.shapes[:, g.index].T
            )
        return q

    def _fast_receptance(self, omega: FloatArray) -> ComplexArray:
        """Receptance matrices, shape (n_freq, 6, 6)."""
        h = np.empty((omega.size, 6, 6), dtype=complex)
        for start in range(0, omega.size, CHUNK):
            sl = slice(start, start + CHUNK)
            h[sl] = self._fast_receptance_block(omega[sl])
        return h

    def _fast_receptance_block(self, omega: FloatArray) -> ComplexArray:
        """One block of :meth:`_fast_receptance`."""
        iw = 1j * omega
        npol = self.poles.size
        ns = self.single.size
        coeff = np.empty((npol + ns, omega.size), dtype=complex)
        outer = np.empty((npol + ns, 36), dtype=complex)
        if npol:
            phys_r = self.shapes @ self.right
            phys_l = self.shapes @ self.left.T
            outer[:npol] = np.einsum("ir,kr->rik", phys_r, phys_l).reshape(-1, 36)
            np.subtract(iw, self.poles[:, None], out=coeff[:npol])
            np.divide(1.0, coeff[:npol], out=coeff[:npol])
        if ns:
            phi = self.shapes[:, self.single]
            outer[npol:] = np.einsum("ij,kj->jik", phi, phi).reshape(-1, 36)
            np.divide(1.0, self._single_denominator(omega), out=coeff[npol:])
        h = coeff.T @ outer
        for g in self.solved:
            phi = self.shapes[:, g.index]
            eye = np.broadcast_to(
                np.eye(g.index.size, dtype=complex),
                (omega.size, g.index.size, g.index.size),
            )
            hg = solve_rows(self._group_matrix(g, omega), eye)
            h += np.einsum("ij,fjl,kl->fik", phi, hg, phi).reshape(-1, 36)
        return h.reshape(-1, 6, 6)

    def _group_matrix(self, g: _Solved, omega: FloatArray) -> ComplexArray:
        """Modal dynamic stiffness of a group, shape (n_freq, g, g)."""
        w = omega[:, None, None]
        eye = np.eye(g.index.size)
        return np.diag(self.kstar[g.index])[None] - w * w * eye + 1j * w * g.damping

    # ---- careful, one frequency at a time (zeros, infinities) -----------

    def _modal_receptance_at(self, omega: float) -> ComplexArray:
        """Modal receptance at one frequency, infinities allowed."""
        n = self.kstar.size
        if omega == 0.0:
            # Static: Z(0) = diag(K*) in modal coordinates.
            return np.diag(safe_div(1.0, self.kstar))
        h = np.zeros((n, n), dtype=complex)
        j = self.single
        if j.size:
            d = self._single_denominator(np.array([omega]))[:, 0]
            h[j, j] = safe_div(1.0, d)
        if self.poles.size:
            coeff = safe_div(1.0, 1j * omega - self.poles)
            residues = self.right[:, None, :] * self.left.T[None, :, :]
            hp = safe_sum(safe_mul(residues, coeff[None, None, :]), axis=-1)
            h = safe_sum(np.stack([h, hp]), axis=0)
        for g in self.solved:
            idx = np.ix_(g.index, g.index)
            z = self._group_matrix(g, np.array([omega]))[0]
            try:
                h[idx] = np.linalg.solve(z, np.eye(g.index.size))
            except np.linalg.LinAlgError:
                h[idx] = complex_inf(np.ones((g.index.size,) * 2))
        return h

    def _careful(
        self, omega: float, load: ComplexArray, ground: ComplexArray
    ) -> ComplexArray:
        """Physical response at one frequency; inputs may hold infinities."""
        hm = self._modal_receptance_at(omega)
        fm = safe_matvec(self.shapes.T, load)
        a = safe_matvec(self.shapes.T @ self.mass, ground)
        if omega == 0.0:
            # Static limit: the body follows the floor, also along free
            # directions (where any position is an equilibrium).
            tm = np.eye(self.kstar.size, dtype=complex)
        else:
            tm = safe_matmul(hm, np.diag(self.kstar) + 1j * omega * self.damping)
        p = safe_sum(np.stack([safe_matvec(hm, fm), safe_matvec(tm, a)]), axis=0)
        return safe_matvec(self.shapes, p)

    # ---- public evaluation ------------------------------------------------

    def receptance(self, omega: ArrayLike) -> ComplexArray:
        """Receptance ``H(omega) = (K* - omega^2 M + i omega C)^-1``.

        Parameters
        ----------
        omega : array_like, shape (n_freq,) or scalar
            Angular frequencies [rad/s].

        Returns
        -------
        ndarray, shape (n_freq, 6, 6) (or (6, 6) for a scalar), complex
            Displacement per unit generalised force [m/N, rad/(N m), ...].
        """
        w, scalar = as_omega(omega)
        with np.errstate(all="ignore"):
            h = self._fast_receptance(w)
        bad = w == 0
        if not np.isfinite(h.sum()):
            bad |= ~np.isfinite(h).all(axis=(1, 2))
        for i in np.flatnonzero(bad):
            hm = self._modal_receptance_at(float(w[i]))
            h[i] = safe_matmul(safe_matmul(self.shapes, hm), self.shapes.T)
        return h[0] if scalar else h

    def response(
        self,
        omega: ArrayLike,
        load: ArrayLike | None = None,
        ground: ArrayLike | None = None,
    ) -> ComplexArray:
        """Complex amplitude of the body's motion, Eqs. (R1) and (R2).

        Parameters
        ----------
        omega : array_like, shape (n_freq,) or scalar
            Angular frequencies [rad/s].
        load : array_like, shape (6,) or (n_freq, 6), optional
            Generalised force amplitude [N, N m] at the CM.
        ground : array_like, shape (6,) or (n_freq, 6), optional
            Rigid displacement amplitude of the floor [m, rad] about the CM.

        Returns
        -------
        ndarray, shape (n_freq, 6) (or (6,) for a scalar), complex
            Displacement amplitude ``Q`` [m, rad].
        """
        w, scalar = as_omega(omega)
        f = as_input(load, w.size, "load")
        g = as_input(ground, w.size, "ground")
        if self.floor_load is not None and ground is not None:
            with np.errstate(all="ignore"):
                f = f + np.where(np.isfinite(g), g, 0.0) @ self.floor_load.T
        finite_in: NDArray[np.bool_] = np.asarray(
            np.isfinite(f).all(axis=1) & np.isfinite(g).all(axis=1), dtype=bool
        )
        with np.errstate(all="ignore"):
            # Inputs the same at every frequency stay one row (shape (1, 6)):
            # the fast path then needs no per-frequency modal force.
            fm = np.where(np.isfinite(f), f, 0.0) @ self.shapes
            a = np.where(np.isfinite(g), g, 0.0) @ (self.mass @ self.shapes)
            # Modal force of Eq. (R2): Phi^T (F + (K* + i omega C) Q_g)
            # = fm + K* a + i omega D a, with a = Phi^T M Q_g.
            q = self._fast(w, fm + self.kstar * a, (a @ self.damping.T) + 0j)
        bad = (w == 0) | ~np.broadcast_to(finite_in, w.shape)
        if not np.isfinite(q.sum()):
            bad |= ~np.isfinite(q).all(axis=1)
        for i in np.flatnonzero(bad):
            fi = f[i if f.shape[0] > 1 else 0]
            gi = g[i if g.shape[0] > 1 else 0]
            q[i] = self._careful(float(w[i]), fi, gi)
        return q[0] if scalar else q


def solve_rows(z: ComplexArray, b: ComplexArray) -> ComplexArray:
    """Batched ``solve(z[i], b[i])``; exactly singular rows become nan.

    The nan rows are recomputed by the careful path afterwards (also the
    direct solve of :mod:`eli_vib.physics.elastomer`).
    """
    vec = b.ndim == 2
    rhs = b[..., None] if vec else b
    try:
        x = np.linalg.solve(z, rhs)
    except np.linalg.LinAlgError:
        x = np.empty(np.broadcast_shapes(z.shape[:-1] + rhs.shape[-1:]), complex)
        for i in range(z.shape[0]):
            try:
                x[i] = np.linalg.solve(z[i], rhs[i])
            except np.linalg.LinAlgError:
                x[i] = np.nan
    return x[..., 0] if vec else x


def _state_space_group(
    index: NDArray[np.intp], kstar: ComplexArray, damping: FloatArray
) -> tuple[ComplexArray, ComplexArray, ComplexArray] | None:
    """Eigen-decompose the first-order form of a damping-coupled group.

    For modal coordinates ``p`` of the group, ``(s^2 I + s D + K*) p = b``
    with ``s = i omega``. With ``x = [p, s p]`` this is ``(s I - A) x =
    [0, b]``, ``A = [[0, I], [-K*, -D]]`` (Ref. [3]). Writing
    ``A = V diag(lambda) V^-1``: ``p = sum_r V_top[:, r] (V^-1)[r, bottom] b
    / (s - lambda_r)``. Time is scaled by ``w0`` before the decomposition so
    that displacement and velocity parts have similar size.

    Returns
    -------
    (poles, left, right) or None
        ``lambda_r`` [rad/s], ``(V^-1)[:, bottom] / w0`` shape (2g, g) and
        ``V_top`` shape (g, 2g); None when ``V`` is too ill-conditioned.
    """
    g = index.size
    dg = damping[np.ix_(index, index)]
    kg = kstar[index]
    w0 = float(np.sqrt(np.max(np.abs(kg))))
    if w0 == 0.0:
        w0 = float(np.max(np.abs(np.diag(dg)))) or 1.0
    a = np.zeros((2 * g, 2 * g), dtype=complex)
    a[:g, g:] = np.eye(g)
    a[g:, :g] = -np.diag(kg) / w0**2
    a[g:, g:] = -dg / w0
    mu, v = np.linalg.eig(a)
    cond = np.linalg.cond(v)
    if not np.isfinite(cond) or cond > STATE_SPACE_COND:
        return None
    w = np.linalg.inv(v)
    return (
        np.asarray(w0 * mu, dtype=complex),
        np.asarray(w[:, g:] / w0, dtype=complex),
        np.asarray(v[:g, :], dtype=complex),
    )


def response_model(
    m: ArrayLike,
    k: ArrayLike,
    c: ArrayLike | None = None,
    *,
    zeta: ArrayLike | None = None,
    eta: float | None = None,
    constraints: Constraints | None = None,
    gravity: ArrayLike | None = None,
) -> ResponseModel:
    """Prepare the modal model used by :func:`receptance` and :func:`response`.

    Parameters
    ----------
    m, k : array_like, shape (6, 6)
        Mass [kg, kg m^2] and stiffness [N/m, N m/rad] matrices.
    c : array_like, shape (6, 6), optional
        Support viscous damping matrix [N s/m, N m s/rad].
    zeta : float or array_like, shape (6,), optional
        Modal viscous damping ratio [-], one value or one per mode in
        ascending frequency order; free modes get none.
    eta : float, optional
        Structural loss factor [-]: ``K -> K (1 + i eta)``.
    constraints : Constraints, optional
        The supports that make ``k``: free modes are then decided by geometry
        (see :func:`eli_vib.physics.modal.solve_modes`).
    gravity : array_like, shape (6, 6), optional
        The load stiffness included in ``k``: it does not act on the motion
        relative to the floor (:attr:`ResponseModel.floor_load`).

    Returns
    -------
    ResponseModel
    """
    mm = np.asarray(m, dtype=float)
    kk = np.asarray(k, dtype=float)
    cc = np.zeros((6, 6)) if c is None else np.asarray(c, dtype=float)
    for name, mat in (("m", mm), ("k", kk), ("c", cc)):
        if mat.shape != (6, 6) or not np.all(np.isfinite(mat)):
            raise ValueError(f"{name} must be a finite 6x6 matrix")
    loss = 0.0 if eta is None else float(eta)
    if not np.isfinite(loss) or loss < 0:
        raise ValueError("eta must be a finite loss factor >= 0")
    # Exact eigenvectors (no cluster alignment): modal superposition needs
    # Phi^T K Phi diagonal.
    modes = solve_modes(mm, kk, constraints, align=False)
    n = modes.omega.size
    z = np.zeros(n) if zeta is None else np.asarray(zeta, dtype=float)
    if z.shape not in ((), (n,)):
        raise ValueError(f"zeta must be one ratio or {n}, one per mode")
    z = np.broadcast_to(z, (n,))
    if not np.all(np.isfinite(z)) or np.any(z < 0):
        raise ValueError("zeta must be finite damping ratios >= 0")
    z = np.where(modes.rigid, 0.0, z)
    phi = modes.shapes
    # Modal damping, Eq. (R1) in modal coordinates: Phi^T C Phi + 2 zeta w.
    d = phi.T @ cc @ phi + np.diag(2.0 * z * modes.omega)
    scale = float(np.max(np.abs(np.diag(d)))) or float(np.max(np.abs(d)))
    d = np.where(np.abs(d) <= DAMPING_CLEAN * scale, 0.0, d)
    kstar = modes.omega**2 * (1.0 + 1j * loss)
    single: list[int] = []
    poles: list[ComplexArray] = []
    lefts: list[ComplexArray] = []
    rights: list[ComplexArray] = []
    solved: list[_Solved] = []
    for grp in dof_groups(d, d.T, tol=COUPLING_TOL):
        index = np.array(grp, dtype=np.intp)
        if index.size == 1:
            single.append(grp[0])
            continue
        decomposed = _state_space_group(index, kstar, d)
        if decomposed is None:
            solved.append(_Solved(index=index, damping=d[np.ix_(index, index)]))
            continue
        lam, left_g, right_g = decomposed
        left = np.zeros((lam.size, n), dtype=complex)
        left[:, index] = left_g
        right = np.zeros((n, lam.size), dtype=complex)
        right[index, :] = right_g
        poles.append(lam)
        lefts.append(left)
        rights.append(right)
    return ResponseModel(
        mass=mm,
        shapes=phi,
        omega_n=modes.omega,
        rigid=modes.rigid,
        kstar=kstar,
        damping=d,
        single=np.array(single, dtype=np.intp),
        poles=np.concatenate(poles) if poles else np.zeros(0, dtype=complex),
        left=np.vstack(lefts) if lefts else np.zeros((0, n), dtype=complex),
        right=np.hstack(rights) if rights else np.zeros((n, 0), dtype=complex),
        solved=tuple(solved),
        floor_load=None
        if gravity is None or not np.any(gravity)
        else -(1 + 1j * loss) * np.asarray(gravity, dtype=float),
    )


def receptance(
    m: ArrayLike,
    k: ArrayLike,
    c: ArrayLike | None,
    omega: ArrayLike,
    *,
    zeta: ArrayLike | None = None,
    eta: float | None = None,
) -> ComplexArray:
    """Receptance matrices ``(K* - omega^2 M + i omega C)^-1``, Eq. (R1).

    Parameters
    ----------
    m, k : array_like, shape (6, 6)
        Mass [kg, kg m^2] and stiffness [N/m, N m/rad] matrices.
    c : array_like, shape (6, 6) or None
        Support viscous damping matrix [N s/m, N m s/rad].
    omega : array_like, shape (n_freq,) or scalar
        Angular frequencies [rad/s].
    zeta : float or array_like, shape (6,), optional
        Modal viscous damping ratio [-] (per mode, ascending frequency).
    eta : float, optional
        Structural loss factor [-].

    Returns
    -------
    ndarray, shape (n_freq, 6, 6), complex
        Displacement [m, rad] per unit generalised force [N, N m]. Symmetric
        (reciprocity). Entries an undamped resonance (or a free mode at
        ``omega = 0``) makes unbounded are complex infinities, never nan.
    """
    return response_model(m, k, c, zeta=zeta, eta=eta).receptance(omega)


def response(
    m: ArrayLike,
    k: ArrayLike,
    c: ArrayLike | None,
    omega: ArrayLike,
    load: ArrayLike | None,
    *,
    zeta: ArrayLike | None = None,
    eta: float | None = None,
    ground: ArrayLike | None = None,
) -> ComplexArray:
    """Steady-state displacement amplitude under a load and/or floor motion.

    Solves ``(K* - omega^2 M + i omega C) Q = F + (K* + i omega C) Q_g``,
    Eqs. (R1) and (R2), by modal superposition where damping is classical
    and through the first-order (complex-mode) form otherwise.

    Parameters
    ----------
    m, k : array_like, shape (6, 6)
        Mass [kg, kg m^2] and stiffness [N/m, N m/rad] matrices.
    c : array_like, shape (6, 6) or None
        Support viscous damping matrix [N s/m, N m s/rad].
    omega : array_like, shape (n_freq,) or scalar
        Angular frequencies [rad/s].
    load : array_like, shape (6,) or (n_freq, 6), or None
        Generalised force amplitude at the CM [N, N m].
    zeta : float or array_like, shape (6,), optional
        Modal viscous damping ratio [-] (per mode, ascending frequency).
    eta : float, optional
        Structural loss factor [-] (also acts on the floor's spring force).
    ground : array_like, shape (6,) or (n_freq, 6), optional
        Rigid displacement amplitude of the floor [m, rad], same DOF about
        the CM; see :func:`base_input_to_displacement`.

    Returns
    -------
    ndarray, shape (n_freq, 6) (or (6,) for a scalar omega), complex
        Absolute displacement amplitude ``Q`` [m, rad].

    Notes
    -----
    At ``omega = 0`` the static answer is returned: ``Q = Q_g + K^+ F``
    (the body follows the floor also along free directions), and a load
    along a free direction gives inf. Undamped resonances give inf.
    """
    model = response_model(m, k, c, zeta=zeta, eta=eta)
    return model.response(omega, load, ground)
