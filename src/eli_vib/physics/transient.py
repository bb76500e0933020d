"""Time-domain response of the rigid body on elastic supports: exact modal recursions.

Equation of motion, in the coordinates ``x = q - u_g`` of the body relative
to a rigid floor motion ``u_g`` (same DOF about the CM, see
:func:`eli_vib.physics.frf.response`)::

    M q'' + C (q' - u_g') + K (q - u_g) = f
    =>  M x'' + C x' + K x = f - M a_g                              (T1)

with ``C`` the support dampers plus the modal viscous damping
``M Phi diag(2 zeta_j omega_j) Phi^T M``, ``f(t)`` the generalised load at
the CM [N, N m] and ``a_g(t) = u_g''`` the floor acceleration [m/s^2,
rad/s^2]. Both histories are sampled at ``t_k = k dt`` and taken as linear
between samples (first-order hold, FOH).

Method (exact for (T1) with FOH inputs, no time-step error):

* undamped modes ``Phi`` (``Phi^T M Phi = I``, ``Phi^T K Phi = Omega^2``),
  the same as the harmonic model's (:func:`eli_vib.physics.frf.response_model`);
  modal coordinates ``eta`` satisfy ``eta'' + D eta' + Omega^2 eta = Phi^T
  (f - M a_g)`` with ``D = Phi^T C Phi``;
* modes that ``D`` leaves uncoupled are one-DOF groups, modes coupled by
  ``D`` (non-classical damping) one group; each group is written in first
  order, ``s = [eta, eta' / w0]``, ``s' = A s + B g(t)``;
* ``A`` is eigen-decomposed once, ``A = V diag(lambda) V^-1``; each complex
  mode ``z_r`` obeys ``z_r' = lambda_r z_r + b_r(t)`` and, for ``b_r``
  linear over a step ``h``, exactly::

      z_{k+1} = e^{lambda h} z_k + h (phi_1 - phi_2) b_k + h phi_2 b_{k+1}  (T2)

  with ``phi_1(x) = (e^x - 1) / x`` and ``phi_2(x) = (e^x - 1 - x) / x^2``
  at ``x = lambda h`` [1]_. A real system has conjugate poles, so only one
  of each pair is run (``s = 2 Re(...)``). (T2) is a first-order IIR
  filter: it runs as a numpy block scan of all complex modes at once
  (:mod:`eli_vib.physics.recursion`), never a Python loop over time and
  never ``scipy.signal`` (whose import costs more than a short run);
* where ``V`` is ill-conditioned (a free undamped mode: ``lambda = 0``
  twice; a critically damped mode) the group is brought to complex Schur
  form ``A = U T U^H`` instead, discretised exactly with the matrix
  exponential of the augmented matrix [2]_, and its triangular recursion is
  run row by row, each row again one scan. Free (rigid-body) modes
  are thus integrated exactly (the double integral of the FOH force).

The recursion has no drift: an undamped mode's ``|e^{i omega h}| = 1`` to
round-off. The absolute acceleration comes from the equation of motion,
``q'' = x'' + a_g = Phi (Phi^T f - D eta' - Omega^2 eta)``, not from
differences.

Memory: the histories kept by :func:`simulate` (``history=True``) take
``8 (n_steps + 1) (18 + 6 n_points + 6 n_supports)`` bytes (displacement,
velocity and acceleration of the six DOF; displacement and acceleration of
each point along x, y, z; stroke and force of each support along its own
axes): 480 MB for 1e6 steps, 3 points and 4 supports. With
``history=False`` only the peaks and RMS values are kept and the work is
done in blocks of ``chunk`` steps: about ``16 chunk (18 + 6 n_points +
6 n_supports)`` bytes of temporaries (4 MB at the default), whatever the
number of steps. The caller's input arrays are read, never copied whole.

References
----------
.. [1] M. Hochbruck and A. Ostermann, "Exponential integrators", Acta
   Numerica 19, 2010 (the phi functions).
.. [2] C. F. Van Loan, "Computing integrals involving the matrix
   exponential", IEEE Trans. Automatic Control 23(3), 1978.
.. [3] A. K. Chopra, Dynamics of Structures, 4th ed., 2012, ch. 4-5
   (Duhamel's integral, exact piecewise-linear excitation).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from eli_vib import DOF_NAMES
from eli_vib.design import System
from eli_vib.physics.arrays import ComplexArray, FloatArray
from eli_vib.physics.free_vibration import FreeVibration, free_vibration_closed_form
from eli_vib.physics.free_vibration import initial_condition as _initial
from eli_vib.physics.frf import COUPLING_TOL, response_model
from eli_vib.physics.modal import Constraints, dof_groups
from eli_vib.physics.recursion import first_order_filter, first_order_rows
from eli_vib.physics.transient_output import (
    Channel,
    Collector,
    Outputs,
    Series,
    TransientResult,
)

__all__ = [
    "CHUNK",
    "LOSS_FACTOR_MESSAGE",
    "Channel",
    "Collector",
    "FreeVibration",
    "Series",
    "TransientModel",
    "TransientResult",
    "free_vibration_closed_form",
    "phi_functions",
    "simulate",
    "transient_model",
]

LOSS_FACTOR_MESSAGE = (
    "a structural loss factor (damping: loss_factor) has no time-domain "
    "meaning: it describes harmonic motion only; give a modal damping ratio "
    "(damping: ratio) for a time-domain simulation"
)
"""Why :func:`transient_model` refuses a loss factor."""

EIGEN_COND = 1e4
"""Largest condition number of a group's eigenvectors used by (T2).

The eigenvector route loses about ``cond * 1e-16`` relative; above this the
group goes through the Schur form, which is exact also for defective
(free, critically damped) modes but costs O(n^2) per step, not O(n).
"""

CHUNK = 4096
"""Time steps done per block (memory of ``history=False``; cache size).

Blocks this small also keep the small matrix products of a block from
being split over BLAS threads, which costs more than it gains (4x slower
1e6-step runs with 16384 on a busy two-core machine)."""

PHI_SERIES = 2.0
"""Below this ``|lambda h|`` the phi functions are summed as power series."""

PHI_TERMS = 30
"""Terms of those series: ``2^30 / 32! < 1e-26``."""


# ---- the model, built once (independent of the time step) ----------------


@dataclass(frozen=True)
class _Eigen:
    """A mode group diagonalised in first-order form (route (T2)).

    Only one pole of each conjugate pair is kept (``weight`` 2), real poles
    have ``weight`` 1.
    """

    index: np.ndarray
    """Mode indices of the group."""
    poles: ComplexArray
    """Kept eigenvalues ``lambda_r`` [rad/s]."""
    weight: FloatArray
    """2 for a pole standing for its conjugate pair, 1 for a real pole."""
    left: ComplexArray
    """``(V^-1)[r, bottom] / w0``: modal force to ``z_r'``, shape (n_pol, g)."""
    start: ComplexArray
    """``V^-1[r, :]``: scaled state ``[eta, eta'/w0]`` to ``z_r``, (n_pol, 2g)."""
    top: ComplexArray
    """``V[:g, r]``: ``z`` to ``eta``, shape (g, n_pol)."""
    bottom: ComplexArray
    """``w0 V[g:, r]``: ``z`` to ``eta'``, shape (g, n_pol)."""
    w0: float
    """Time scale of the scaled state ``[eta, eta' / w0]`` [rad/s]."""


@dataclass(frozen=True)
class _Schur:
    """A mode group in complex Schur form ``A = U T U^H`` (defective-safe)."""

    index: np.ndarray
    """Mode indices of the group."""
    t: ComplexArray
    """Upper triangular ``T`` [rad/s], shape (2g, 2g)."""
    u: ComplexArray
    """Unitary ``U``, shape (2g, 2g)."""
    b: ComplexArray
    """``U^H [0; I / w0]``: modal force to ``z'``, shape (2g, g)."""
    w0: float
    """Time scale of the scaled state ``[eta, eta' / w0]`` [rad/s]."""


@dataclass(frozen=True)
class TransientModel:
    """Modes, modal damping and the decomposed mode groups of a platform.

    Build it with :func:`transient_model`; it does not depend on the time
    step, so build it once and simulate many times.

    Attributes
    ----------
    mass : ndarray, shape (6, 6)
        Mass matrix [kg, kg m^2].
    shapes : ndarray, shape (6, 6)
        Mass-normalised undamped mode shapes (columns), as in
        :class:`eli_vib.physics.frf.ResponseModel`.
    omega_n : ndarray, shape (6,)
        Undamped natural angular frequencies [rad/s] (0 for free modes).
    rigid : ndarray of bool, shape (6,)
        Free (rigid-body) modes.
    damping : ndarray, shape (6, 6)
        Modal viscous damping ``Phi^T C Phi + diag(2 zeta_j omega_j)`` [1/s].
    groups : tuple
        The mode groups, each decomposed once (internal).
    """

    mass: FloatArray
    shapes: FloatArray
    omega_n: FloatArray
    rigid: np.ndarray
    damping: FloatArray
    groups: tuple[_Eigen | _Schur, ...]

    @property
    def classical(self) -> bool:
        """True when damping leaves every mode uncoupled (modal superposition)."""
        return all(g.index.size == 1 for g in self.groups)

    @property
    def damping_matrix(self) -> FloatArray:
        """Total viscous damping ``C`` of Eq. (T1) in DOF coordinates [N s/m ...].

        ``M Phi D Phi^T M`` (``Phi^-1 = Phi^T M``): the support dampers plus
        the modal damping ratios.
        """
        left = self.mass @ self.shapes
        return np.asarray(left @ self.damping @ left.T)

    @property
    def schur_groups(self) -> int:
        """Number of groups run through the Schur form (ill-conditioned)."""
        return sum(isinstance(g, _Schur) for g in self.groups)


def _decompose(
    index: np.ndarray, omega2: FloatArray, damping: FloatArray
) -> _Eigen | _Schur:
    """First-order form of one mode group, eigen-decomposed or in Schur form.

    ``s = [eta, eta' / w0]``, ``s' = A s + [0; g / w0]`` with
    ``A = [[0, w0 I], [-Omega^2 / w0, -D]]``; ``w0`` (the group's largest
    natural frequency, else its largest damping, else 1 rad/s) makes the
    two halves of ``s`` of similar size, which keeps ``V`` well conditioned.
    """
    g = index.size
    dg = damping[np.ix_(index, index)]
    w2 = omega2[index]
    w0 = float(np.sqrt(np.max(w2)))
    if w0 == 0.0:
        w0 = float(np.max(np.abs(np.diag(dg)))) or 1.0
    a = np.zeros((2 * g, 2 * g))
    a[:g, g:] = w0 * np.eye(g)
    a[g:, :g] = -np.diag(w2) / w0
    a[g:, g:] = -dg
    lam, v = np.linalg.eig(a)
    if not np.any(dg):
        # Undamped: the poles are +-i omega exactly (no spurious growth).
        lam = 1j * lam.imag
    with np.errstate(all="ignore"):
        cond = float(np.linalg.cond(v))
    if np.isfinite(cond) and cond <= EIGEN_COND:
        w = np.linalg.inv(v)
        keep = lam.imag >= 0.0
        # A real eigenvalue of a real matrix has a real eigenvector; a
        # complex one comes with its conjugate, which is left out.
        weight = np.where(lam.imag[keep] > 0.0, 2.0, 1.0)
        return _Eigen(
            index=index,
            poles=np.asarray(lam[keep], dtype=complex),
            weight=weight,
            left=np.asarray(w[keep][:, g:] / w0, dtype=complex),
            start=np.asarray(w[keep], dtype=complex),
            top=np.asarray(v[:g, keep], dtype=complex),
            bottom=np.asarray(w0 * v[g:, keep], dtype=complex),
            w0=w0,
        )
    from scipy.linalg import schur  # deferred: only ill-conditioned groups need it

    t, u = schur(a.astype(complex), output="complex")
    bmat = np.zeros((2 * g, g))
    bmat[g:] = np.eye(g) / w0
    return _Schur(
        index=index,
        t=np.asarray(t, dtype=complex),
        u=np.asarray(u, dtype=complex),
        b=np.asarray(u.conj().T @ bmat, dtype=complex),
        w0=w0,
    )


def transient_model(
    m: ArrayLike,
    k: ArrayLike,
    c: ArrayLike | None = None,
    *,
    zeta: ArrayLike | None = None,
    eta: float | None = None,
    constraints: Constraints | None = None,
) -> TransientModel:
    """Prepare the time-domain model of :func:`simulate`.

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
        Structural loss factor [-]: refused unless 0 (see below).
    constraints : Constraints, optional
        The supports that make ``k`` (free modes decided by geometry, see
        :func:`eli_vib.physics.modal.solve_modes`).

    Returns
    -------
    TransientModel

    Raises
    ------
    ValueError
        For a non-zero loss factor (:data:`LOSS_FACTOR_MESSAGE`: ``K (1 + i
        eta)`` is defined for harmonic motion only, it is not a causal
        time-domain model), and for the invalid matrices or damping ratios
        that :func:`eli_vib.physics.frf.response_model` refuses.
    """
    if eta is not None and float(eta) != 0.0:
        raise ValueError(LOSS_FACTOR_MESSAGE)
    # The harmonic model's modes and modal damping, so that the time and
    # frequency domains share one model (same modes, same D, same cleaning).
    base = response_model(m, k, c, zeta=zeta, constraints=constraints)
    full = np.asarray(base.damping, dtype=float)
    omega2 = np.asarray(base.omega_n, dtype=float) ** 2
    # Groups as in the harmonic model; couplings below COUPLING_TOL are
    # dropped from D as well, so that the recursion and the acceleration of
    # Eq. (T1) use one and the same D.
    found = [np.array(g, dtype=np.intp) for g in dof_groups(full, full.T, COUPLING_TOL)]
    d = np.zeros_like(full)
    for index in found:
        d[np.ix_(index, index)] = full[np.ix_(index, index)]
    groups = tuple(_decompose(index, omega2, d) for index in found)
    return TransientModel(
        mass=np.asarray(base.mass, dtype=float),
        shapes=np.asarray(base.shapes, dtype=float),
        omega_n=np.asarray(base.omega_n, dtype=float),
        rigid=np.asarray(base.rigid, dtype=bool),
        damping=d,
        groups=groups,
    )


# ---- exact first-order-hold steps ---------------------------------------


def phi_functions(x: ArrayLike) -> tuple[ComplexArray, ComplexArray]:
    """``phi_1(x) = (e^x - 1)/x`` and ``phi_2(x) = (e^x - 1 - x)/x^2``.

    Power series below ``|x| = PHI_SERIES`` (no cancellation, exact at 0),
    the closed forms above.

    Parameters
    ----------
    x : array_like, complex
        ``lambda h`` [-].

    Returns
    -------
    phi1, phi2 : ndarray, complex, shaped like ``x``
    """
    xx = np.atleast_1d(np.asarray(x, dtype=complex))
    phi1 = np.empty_like(xx)
    phi2 = np.empty_like(xx)
    small = np.abs(xx) < PHI_SERIES
    xs = xx[small]
    # phi_1 = sum x^n / (n + 1)!, phi_2 = sum x^n / (n + 2)!
    s1 = np.zeros_like(xs)
    s2 = np.zeros_like(xs)
    t1 = np.ones_like(xs)
    t2 = np.full_like(xs, 0.5)
    for n in range(PHI_TERMS):
        s1 += t1
        s2 += t2
        t1 = t1 * xs / (n + 2)
        t2 = t2 * xs / (n + 3)
    phi1[small] = s1
    phi2[small] = s2
    xl = xx[~small]
    with np.errstate(over="ignore", invalid="ignore"):
        ex = np.exp(xl)
    phi1[~small] = (ex - 1.0) / xl
    phi2[~small] = (ex - 1.0 - xl) / (xl * xl)
    shape = np.shape(x)
    return phi1.reshape(shape), phi2.reshape(shape)


class _PoleStep:
    """Route (T2) for all diagonalised groups at once, over a time step ``h``.

    The inputs are mapped straight from the load and the floor acceleration
    to the complex modes, and the complex modes straight to the outputs
    ``[x; x'; q'' - M^-1 f]`` (18 rows), each by one real matrix product.
    """

    def __init__(
        self,
        model: TransientModel,
        groups: list[_Eigen],
        h: float,
        eta0: FloatArray,
        deta0: FloatArray,
        slots: np.ndarray,
    ) -> None:
        phi, d = model.shapes, model.damping
        omega2 = model.omega_n**2
        npol = sum(g.poles.size for g in groups)
        left = np.zeros((npol, 6), dtype=complex)
        top = np.zeros((6, npol), dtype=complex)
        bottom = np.zeros((6, npol), dtype=complex)
        poles = np.zeros(npol, dtype=complex)
        z0 = np.zeros(npol, dtype=complex)
        r = 0
        for g in groups:
            sl = slice(r, r + g.poles.size)
            i = g.index
            poles[sl] = g.poles
            left[sl, i] = g.left
            top[i, sl] = g.top * g.weight
            bottom[i, sl] = g.bottom * g.weight
            z0[sl] = g.start @ np.concatenate([eta0[i], deta0[i] / g.w0])
            r += g.poles.size
        x = poles * h
        p1, p2 = phi_functions(x)
        self.size = npol
        self.mu = np.exp(x)
        # (T2): z_{k+1} = mu z_k + beta0 b_k + beta1 b_{k+1}
        self.beta1 = h * p2
        self.beta0 = h * (p1 - p2)
        self.z0 = z0
        self.state: ComplexArray | None = None
        # b = left Phi^T (f - M a_g), as [Re b; Im b] = inputs @ [f; a_g].
        to_f = left @ phi.T
        to_g = -(left @ (model.mass @ phi).T)
        both = np.hstack([to_f, to_g])[:, slots]  # the given input columns
        self.inputs = np.vstack([both.real, both.imag])
        # Outputs Re(R z) = [Re R, -Im R] @ [Re z; Im z]: x = Phi eta,
        # x' = Phi eta', and q'' - M^-1 f = -Phi (D eta' + Omega^2 eta).
        rx = phi @ top
        rv = phi @ bottom
        ra = -phi @ (d @ bottom + omega2[:, None] * top)
        out = np.vstack([rx, rv, ra])
        self.outputs = np.hstack([out.real, -out.imag])

    def advance(self, inputs: FloatArray) -> FloatArray:
        """Outputs (18, n) for the given columns of ``[f; a_g]``."""
        npol = self.size
        bri = self.inputs @ inputs
        b = np.empty((npol, bri.shape[1]), dtype=complex)  # b_r(t_k)
        b.real = bri[:npol]
        b.imag = bri[npol:]
        if self.state is None:
            # lfilter's transposed direct form: y[k] = beta1 x[k] + zi, then
            # zi = beta0 x[k] + mu y[k]. Sample 0 must be y[0] = z0.
            self.state = self.z0 - self.beta1 * b[:, 0]
        # every complex mode at once (numpy, no scipy.signal)
        zr, self.state = first_order_rows(
            self.beta1, self.beta0, self.mu, b, self.state
        )
        z = bri  # reused for [Re z; Im z]
        z[:npol] = zr.real
        z[npol:] = zr.imag
        return np.asarray(self.outputs @ z)


class _SchurStep:
    """Exact FOH recursion of a group in Schur form, one row at a time."""

    def __init__(
        self,
        model: TransientModel,
        grp: _Schur,
        h: float,
        eta0: FloatArray,
        deta0: FloatArray,
        slots: np.ndarray,
    ) -> None:
        n, m = grp.t.shape[0], grp.b.shape[1]
        i = grp.index
        # Van Loan [2]: expm([[T h, B h, 0], [0, 0, I], [0, 0, 0]]) holds
        # Phi = e^{T h}, P1 = int_0^h e^{T s} ds B and
        # P2 = int_0^h e^{T (h - s)} B s / h ds.
        big = np.zeros((n + 2 * m, n + 2 * m), dtype=complex)
        big[:n, :n] = grp.t * h
        big[:n, n : n + m] = grp.b * h
        big[n : n + m, n + m :] = np.eye(m)
        from scipy.linalg import expm  # deferred: only ill-conditioned groups

        e = expm(big)
        self.grp = grp
        self.phi = np.triu(e[:n, :n])
        p1, p2 = e[:n, n : n + m], e[:n, n + m :]
        self.gamma1 = p2  # acts on u_{k+1}
        self.gamma0 = p1 - p2  # acts on u_k
        s0 = np.concatenate([eta0[i], deta0[i] / grp.w0])
        self.z_prev: ComplexArray = grp.u.conj().T @ s0
        self.filt = first_order_filter  # one row of the triangular recursion
        self.u_prev: FloatArray | None = None
        # Modal force of the group's modes from [f; a_g].
        phi_g = model.shapes[:, i]
        self.inputs = np.hstack([phi_g.T, -(model.mass @ phi_g).T])[:, slots]
        # [eta_G; eta'_G] to [x; x'; q'' - M^-1 f], as in _PoleStep.
        phi, d = model.shapes, model.damping
        zero = np.zeros_like(phi_g)
        self.outputs = np.block(
            [
                [phi_g, zero],
                [zero, phi_g],
                [-phi_g * model.omega_n[i] ** 2, -phi @ d[:, i]],
            ]
        )

    def advance(self, inputs: FloatArray) -> FloatArray:
        """Outputs (18, n) for the given columns of ``[f; a_g]``."""
        grp = self.grp
        u = self.inputs @ inputs  # modal forces of the group, (g, n)
        n = self.phi.shape[0]
        first = self.u_prev is None
        ext = u if self.u_prev is None else np.hstack([self.u_prev[:, None], u])
        steps = ext.shape[1] - 1
        z = np.empty((n, steps + 1), dtype=complex)
        z[:, 0] = self.z_prev
        if steps:
            force = self.gamma1 @ ext[:, 1:] + self.gamma0 @ ext[:, :-1]
            for i in range(n - 1, -1, -1):
                # z_i[k+1] = Phi_ii z_i[k] + sum_{j>i} Phi_ij z_j[k] + force_i[k]:
                # rows j > i are done, so each row is one scalar recursion.
                w = force[i] + self.phi[i, i + 1 :] @ z[i + 1 :, :-1]
                z[i, 1:], _ = self.filt(
                    1.0, 0.0, self.phi[i, i], w, self.phi[i, i] * z[i, 0]
                )
        self.z_prev = z[:, -1].copy()
        self.u_prev = u[:, -1].copy()
        if not first:
            z = z[:, 1:]
        g = grp.b.shape[1]
        s = grp.u @ z
        state = np.concatenate([s[:g].real, grp.w0 * s[g:].real])
        return np.asarray(self.outputs @ state)


# ---- inputs ----------------------------------------------------------------


class _History:
    """An input history read in blocks; columns may differ in length (zero after)."""

    def __init__(self, value: object, name: str) -> None:
        self.name = name
        self.columns: dict[int, FloatArray] = {}
        if value is None:
            return
        if isinstance(value, Mapping):
            for key, col in value.items():
                j = _dof_index(key, name)
                arr = np.asarray(col, dtype=float)
                if arr.ndim != 1:
                    raise ValueError(f"{name}[{key!r}] must be a 1-D history")
                self.columns[j] = arr
        else:
            arr = np.asarray(value, dtype=float)
            if arr.ndim != 2 or arr.shape[1] not in (3, 6):
                raise ValueError(
                    f"{name} must have shape (n_samples, 3) or (n_samples, 6), "
                    f"got {arr.shape}"
                )
            self.columns = {j: arr[:, j] for j in range(arr.shape[1])}
        for j, col in self.columns.items():
            if not np.all(np.isfinite(col)):
                raise ValueError(f"{name} {DOF_NAMES[j]} has non-finite samples")

    @property
    def length(self) -> int:
        """Number of samples of the longest column (0 without input)."""
        return max((c.size for c in self.columns.values()), default=0)


class _Inputs:
    """The load and floor histories, read in blocks of their given columns only.

    Slots 0-5 are the load's DOF, 6-11 the floor acceleration's; a block
    holds the given columns only (zero past each column's end).
    """

    def __init__(self, load: _History, ground: _History) -> None:
        self.columns = [*load.columns.values(), *ground.columns.values()]
        self.slots = np.array(
            [*load.columns, *(6 + j for j in ground.columns)], dtype=np.intp
        )
        self.n_load = len(load.columns)

    def block(self, k0: int, k1: int) -> FloatArray:
        """Samples ``k0 .. k1 - 1``, shape (n_columns, k1 - k0)."""
        out = np.empty((len(self.columns), k1 - k0))
        for row, col in zip(out, self.columns, strict=True):
            end = min(k1, col.size)
            if end > k0:
                row[: end - k0] = col[k0:end]
                row[end - k0 :] = 0.0
            else:
                row[:] = 0.0
        return out


def _dof_index(key: object, name: str) -> int:
    """DOF index of a history's key: a DOF name (``"Z"``) or 0-5."""
    if isinstance(key, str) and key in DOF_NAMES:
        return DOF_NAMES.index(key)
    if isinstance(key, (int, np.integer)) and 0 <= int(key) < 6:
        return int(key)
    raise ValueError(
        f"{name}: unknown DOF {key!r} (use one of {', '.join(DOF_NAMES)} or 0-5)"
    )


# ---- the simulation ----------------------------------------------------------


def simulate(
    model: TransientModel,
    dt: float,
    n_steps: int | None = None,
    *,
    x0: ArrayLike | None = None,
    v0: ArrayLike | None = None,
    ground_acceleration: ArrayLike | Mapping[str | int, ArrayLike] | None = None,
    load: ArrayLike | Mapping[str | int, ArrayLike] | None = None,
    points: Mapping[str, ArrayLike] | None = None,
    supports: System | None = None,
    history: bool = True,
    chunk: int = CHUNK,
    progress: Callable[[int, int], None] | None = None,
) -> TransientResult:
    """Response of the platform to initial conditions, floor motion and loads.

    Solves Eq. (T1), ``M x'' + C x' + K x = f - M a_g``, exactly for inputs
    linear between samples (see the module notes).

    Parameters
    ----------
    model : TransientModel
        From :func:`transient_model`.
    dt : float
        Time step of the inputs and outputs [s].
    n_steps : int, optional
        Number of steps (samples ``0 .. n_steps``). Default: the longest
        input history's length minus one. Inputs shorter than ``n_steps +
        1`` are zero after their last sample (a history that does not end at
        zero ramps to zero over the next step).
    x0, v0 : array_like, shape (6,), optional
        Displacement [m, rad] and velocity [m/s, rad/s] at ``t = 0``,
        relative to the floor and to static equilibrium (the floor starts at
        rest, so they are also the absolute ones). Default zero.
    ground_acceleration : array_like or mapping, optional
        Rigid floor acceleration ``a_g(t_k)`` about the CM: shape
        (n_samples, 3) (translations X, Y, Z [m/s^2]) or (n_samples, 6)
        (with rotations [rad/s^2]), or a mapping from DOF name (``"X"`` ...
        ``"phi_z"``) or index to 1-D histories, which may differ in length.
    load : array_like or mapping, optional
        Generalised load ``f(t_k)`` at the CM [N, N m], shape (n_samples, 6)
        or a mapping as above. A force at a point becomes ``[F, r x F]``
        with :func:`eli_vib.physics.rigid_body.force_at_point`.
    points : mapping of str to array_like, shape (3,), optional
        Named body points relative to the CM [m] (``System.points``).
    supports : System, optional
        The platform whose supports' strokes and forces are reported (its
        ``positions``, ``rotations``, ``k``, ``c``, ``support_names``).
    history : bool
        Keep every sample (True) or only peaks and RMS values (False); see
        the module notes for the memory of each.
    chunk : int
        Steps per block.
    progress : callable, optional
        Called after each block with the samples done and the total (for a
        progress bar); it must not raise.

    Returns
    -------
    TransientResult

    Raises
    ------
    ValueError
        For a time step that is not finite and positive, a negative
        ``n_steps``, histories longer than ``n_steps + 1`` or with
        non-finite samples, a missing ``n_steps`` without any history, or
        initial conditions of the wrong shape.
    """
    h, n, size, given = _checked_run(dt, n_steps, chunk, ground_acceleration, load)
    with np.errstate(over="ignore", invalid="ignore"):
        # absurd magnitudes: refused once, where the outputs are collected
        return _run(
            model, h, n, size, given, x0, v0, points, supports, history, progress
        )


def _run(
    model: TransientModel,
    h: float,
    n: int,
    size: int,
    given: _Inputs,
    x0: ArrayLike | None,
    v0: ArrayLike | None,
    points: Mapping[str, ArrayLike] | None,
    supports: System | None,
    history: bool,
    progress: Callable[[int, int], None] | None,
) -> TransientResult:
    """The blocks of :func:`simulate`, its inputs checked."""
    steps = _steps(model, h, n, given, x0, v0)
    # q'' = M^-1 f + (the part the modes give): M^-1 = Phi Phi^T.
    inverse_mass = (model.shapes @ model.shapes.T)[:, given.slots[: given.n_load]]
    outputs = Outputs(points, supports, n + 1, history)
    total = n + 1
    for k0 in range(0, total, size):
        k1 = min(k0 + size, total)
        inputs = given.block(k0, k1)
        out = steps[0].advance(inputs)
        for step in steps[1:]:
            out += step.advance(inputs)
        x, v, a = out[:6], out[6:12], out[12:]
        # Absolute acceleration from Eq. (T1), never by differences:
        # q'' = x'' + a_g = M^-1 f - Phi (D eta' + Omega^2 eta); a_g cancels.
        if given.n_load:
            a += inverse_mass @ inputs[: given.n_load]
        outputs.add(k0, x, v, a)
        if progress is not None:
            progress(k1, total)
    return outputs.result(n, h)


def _checked_run(
    dt: float,
    n_steps: int | None,
    chunk: int,
    ground_acceleration: ArrayLike | Mapping[str | int, ArrayLike] | None,
    load: ArrayLike | Mapping[str | int, ArrayLike] | None,
) -> tuple[float, int, int, _Inputs]:
    """The step, number of steps, block size and inputs of a run, checked."""
    h = float(dt)
    if not (math.isfinite(h) and h > 0.0):
        raise ValueError(f"dt must be finite and positive, got {dt!r}")
    ground = _History(ground_acceleration, "ground_acceleration")
    force = _History(load, "load")
    given = _Inputs(force, ground)
    longest = max(ground.length, force.length)
    if n_steps is None:
        if longest == 0:
            raise ValueError("n_steps is needed when no input history is given")
        n_steps = longest - 1
    n = int(n_steps)
    if n < 0:
        raise ValueError(f"n_steps must be >= 0, got {n_steps!r}")
    if longest > n + 1:
        raise ValueError(
            f"an input history has {longest} samples, more than n_steps + 1 = {n + 1}"
        )
    size = int(chunk)
    if size < 1:
        raise ValueError("chunk must be >= 1")
    return h, n, size, given


def _steps(
    model: TransientModel,
    h: float,
    n: int,
    given: _Inputs,
    x0: ArrayLike | None,
    v0: ArrayLike | None,
) -> list[_PoleStep | _SchurStep]:
    """The exact steps of every group, from the initial conditions."""
    mphi = model.mass @ model.shapes  # Phi^T M x gives the modal coordinates
    eta0 = mphi.T @ _initial(x0, "x0")
    deta0 = mphi.T @ _initial(v0, "v0")
    eigen = [g for g in model.groups if isinstance(g, _Eigen)]
    steps: list[_PoleStep | _SchurStep] = []
    if eigen:
        steps.append(_PoleStep(model, eigen, h, eta0, deta0, given.slots))
    steps += [
        _SchurStep(model, g, h, eta0, deta0, given.slots)
        for g in model.groups
        if isinstance(g, _Schur)
    ]
    return steps
