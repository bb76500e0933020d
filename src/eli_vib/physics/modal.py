"""Undamped modal analysis of the 6-DOF rigid body: pure numpy functions.

Solves ``K v = omega^2 M v`` block by block over the decoupled DOF groups
found from the sparsity of ``M`` and ``K`` (so decoupled motions stay exactly
decoupled), with shapes normalised to ``v^T M v = 1``.

Free (rigid-body) directions are decided by geometry, not by the size of an
eigenvalue: they are the null space of the supports' constraint rows, each
normalised to unit length (:func:`free_directions`), so that neither a very
stiff support nor extreme positions or inertias can turn a restrained mode
into a free one. The restrained part is solved on the mass-orthogonal
complement of the free directions, and each eigenvalue is recomputed as a
Rayleigh quotient summed support by support (a sum of non-negative terms,
accurate whatever the spread of the stiffnesses).

Inside a cluster of (nearly) repeated frequencies the mode shapes are not
unique; the basis reported is the one best aligned with the DOF axes
(:func:`align_cluster`), so that labels and energy fractions do not jump when
a design changes slightly (a product of inertia of 1e-4 on a square table).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from eli_vib import DOF_NAMES

LABEL_ENERGY = 0.10
"""Energy fraction a DOF must hold to appear in a mode's label."""

ENERGY_SNAP = 1e-12
"""Energy fractions this close to 0 or 1 are taken as exactly 0 or 1."""

RIGID_TOL = 1e-10
"""Without support geometry (:func:`solve_modes` given matrices only):
eigenvalues below this fraction of the largest of their decoupled DOF group
are free modes."""

FREE_TOL = 1e-9
"""A direction is free when the unit-normalised support constraints restrain
it less than this (relative singular value): round-off of positions."""

CLUSTER_RTOL = 1e-5
"""Frequencies closer than this relative distance are (nearly) repeated: the
mode basis inside the cluster is chosen aligned with the DOF axes."""


@dataclass(frozen=True, eq=False)
class Modes:
    """Natural modes, ascending in frequency.

    Attributes
    ----------
    omega : ndarray, shape (n,)
        Natural angular frequencies [rad/s]; 0 for rigid-body (free) modes.
    shapes : ndarray, shape (6, n)
        Mass-normalised mode shapes, one per column.
    energy : ndarray, shape (n, 6)
        Kinetic-energy fraction of each mode in each DOF (rows sum to 1).
    effective_mass : ndarray, shape (n, 6)
        Effective modal mass [kg] (X, Y, Z) and inertia [kg m^2] (phi_*) per
        mode and direction; each column sums to the body's mass or inertia.
    rigid : ndarray of bool, shape (n,)
        True where the supports leave that mode free.
    eigenvalue : ndarray, shape (n,), or None
        ``omega^2`` [1/s^2] with its sign: negative for a motion the weight
        overturns (then ``omega`` is 0 and ``unstable`` is True).
    unstable : ndarray of bool, shape (n,), or None
        True for a statically unstable motion.
    labels : tuple of str
        DOFs holding at least 10 % of each mode's energy, largest first.
    repeated : tuple of tuple of int
        Clusters of (nearly) repeated frequencies, 0-based mode indices
        (free modes excluded); their shapes are the axis-aligned basis, in
        the order of their dominant DOF.
    """

    omega: np.ndarray
    shapes: np.ndarray
    energy: np.ndarray
    effective_mass: np.ndarray
    rigid: np.ndarray
    labels: tuple[str, ...]
    repeated: tuple[tuple[int, ...], ...] = field(default=())
    eigenvalue: np.ndarray | None = None
    unstable: np.ndarray | None = None

    @property
    def frequency_hz(self) -> np.ndarray:
        """Natural frequencies [Hz]."""
        return self.omega / (2.0 * np.pi)


@dataclass(frozen=True, eq=False)
class Constraints:
    """The supports as constraint rows: ``K = sum_i w_i b_i b_i^T``.

    Attributes
    ----------
    rows : ndarray, shape (n_rows, 6)
        ``b_i``: the motion along one support axis per unit generalised
        displacement (translation rows ``R_a^T G(r)``, rotation rows
        ``[0, R_a^T]``).
    weights : ndarray, shape (n_rows,)
        ``w_i > 0``: the stiffness along that axis [N/m or N m/rad].
    length : float
        Length scale of the layout [m] (largest distance of a support from
        the CM, at least 1e-300), used to compare rotations with
        translations.
    load : ndarray, shape (6, 6), or None
        Stiffness besides the rows: the load (geometric) stiffness of the
        static support forces (:mod:`eli_vib.physics.gravity`), indefinite.
        A direction the rows leave free is free only if this does not act on
        it either.
    """

    rows: np.ndarray
    weights: np.ndarray
    length: float
    load: np.ndarray | None = None


def dof_groups(m: np.ndarray, k: np.ndarray, tol: float = 1e-12) -> list[list[int]]:
    """Decoupled groups of DOF from the sparsity pattern of ``M`` and ``K``.

    Two DOF are coupled when ``|A_ij| > tol * sqrt(|A_ii A_jj|)`` in ``M`` or
    ``K``; the groups are the connected components of that graph.

    Parameters
    ----------
    m, k : ndarray, shape (n, n)
        Mass and stiffness matrices.
    tol : float
        Relative size below which an off-diagonal term counts as zero.

    Returns
    -------
    list of list of int
        DOF indices of each group, groups ordered by their first DOF.
    """
    n = m.shape[0]
    coupled = np.zeros((n, n), dtype=bool)
    for a in (m, k):
        d = np.sqrt(np.abs(np.diag(a)))
        scale = np.outer(d, d)
        coupled |= np.abs(a) > tol * np.where(scale > 0, scale, np.inf)
        # a term coupling two DOF of zero diagonal is still a coupling
        coupled |= (scale == 0) & (np.abs(a) > 0)
    label = list(range(n))

    def find(i: int) -> int:
        while label[i] != i:
            label[i] = label[label[i]]
            i = label[i]
        return i

    for i, j in zip(*np.nonzero(coupled), strict=True):
        ri, rj = find(int(i)), find(int(j))
        if ri != rj:
            label[max(ri, rj)] = min(ri, rj)
    groups: dict[int, list[int]] = {}
    for i in range(n):
        groups.setdefault(find(i), []).append(i)
    return sorted(groups.values(), key=lambda g: g[0])


def free_directions(
    constraints: Constraints, group: list[int], tol: float = FREE_TOL
) -> np.ndarray:
    """Directions of a DOF group that no support restrains (the geometric null space).

    Rotations are measured as displacements at the layout's length scale and
    every constraint row is normalised to unit length, so the decision does
    not depend on the stiffness values, on the units or on the size of the
    layout.

    Parameters
    ----------
    constraints : Constraints
        The supports.
    group : list of int
        DOF indices of one decoupled group.
    tol : float
        Relative singular value below which a direction is free.

    Returns
    -------
    ndarray, shape (len(group), n_free)
        Basis of the free directions in the group's generalised coordinates
        (unit length in the scaled coordinates).
    """
    g = np.asarray(group)
    scale = np.where(g >= 3, 1.0 / constraints.length, 1.0)  # q = scale * y
    rows = constraints.rows[:, g] * scale
    norms = np.linalg.norm(rows, axis=1)
    rows = rows[norms > 0] / norms[norms > 0, None]
    if rows.shape[0] == 0:
        basis = np.eye(g.size)
    else:
        # Only V is needed: full U would be n_rows x n_rows (10,000 supports:
        # 30,000 rows, 7 GB); with n_rows >= n the economy V is complete.
        full = rows.shape[0] < rows.shape[1]
        _, sv, vt = np.linalg.svd(rows, full_matrices=full)
        rank = int(np.sum(sv > tol * sv[0]))
        basis = vt[rank:].T
    load = constraints.load
    if load is not None and basis.shape[1] and np.any(load[np.ix_(g, g)]):
        # the load stiffness restrains (or overturns) some of these: only
        # its null space within them is free
        lg = load[np.ix_(g, g)] * np.outer(scale, scale)
        w, v = np.linalg.eigh(basis.T @ lg @ basis)
        top = float(np.max(np.abs(lg)))
        basis = basis @ v[:, np.abs(w) <= tol * top]
    return np.asarray(scale[:, None] * basis)


def _free_from_stiffness(k: np.ndarray, group: list[int]) -> np.ndarray:
    """Free directions of a group from its stiffness alone (no geometry)."""
    kg = k[np.ix_(group, group)]
    d = np.sqrt(np.where(np.diag(kg) > 0, np.diag(kg), 1.0))
    w, v = np.linalg.eigh(kg / np.outer(d, d))
    top = max(float(w.max()), 0.0)
    free = (w <= RIGID_TOL * top) | (top <= 0)
    return np.asarray(v[:, free] / d[:, None])


def _m_orthonormal(m: np.ndarray, basis: np.ndarray) -> np.ndarray:
    """Columns spanning ``basis`` with ``V^T M V = I``."""
    if basis.shape[1] == 0:
        return basis
    lower = np.linalg.cholesky(basis.T @ m @ basis)
    return np.asarray(basis @ np.linalg.inv(lower).T)


def _complement(m: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Orthonormal basis of the mass-orthogonal complement of ``free``."""
    n = m.shape[0]
    if free.shape[1] == 0:
        return np.eye(n)
    c = free.T @ m  # (n_free, n): rows to be orthogonal to
    vt = np.linalg.svd(c, full_matrices=True)[2]
    return np.asarray(vt[free.shape[1] :].T)


def _stiffness_quotient(
    v: np.ndarray,
    k: np.ndarray,
    rows: np.ndarray | None,
    weights: np.ndarray | None,
    load: np.ndarray | None = None,
) -> np.ndarray:
    """``v_j^T K v_j`` per column, support by support when rows are given."""
    if rows is None or weights is None:
        return np.asarray(np.einsum("ij,ik,kj->j", v, k, v))
    out = weights @ (rows @ v) ** 2
    if load is not None:
        out = out + np.einsum("ij,ik,kj->j", v, load, v)
    return np.asarray(out)


UNSTABLE_RTOL = 1e-12
"""A mode whose stiffness quotient is below ``-UNSTABLE_RTOL`` times the size
of its elastic and load parts is unstable: a platform 1e-9 inside its
stability limit is told apart from one 1e-9 outside."""


def _unstable(
    v: np.ndarray, lam: np.ndarray, constraints: Constraints
) -> np.ndarray | None:
    """Which of the modes ``v`` (quotients ``lam``) the load stiffness overturns."""
    if constraints.load is None:
        return None
    elastic = constraints.weights @ (constraints.rows @ v) ** 2
    load = np.einsum("ij,ik,kj->j", v, constraints.load, v)
    return np.asarray(lam < -UNSTABLE_RTOL * (elastic + np.abs(load)))


def align_cluster(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The mass-orthonormal basis of ``span(v)`` best aligned with the DOF axes.

    The DOF whose unit motion has the largest share of its kinetic energy in
    the span comes first: the first vector is its mass-orthogonal projection
    onto the span; each further vector is the projection of the next DOF,
    made mass-orthogonal to those before (Gram-Schmidt). At an exactly
    repeated frequency this is as good an eigenbasis as any other, and it is
    continuous as the degeneracy is broken slightly.

    Parameters
    ----------
    m : ndarray, shape (n, n)
        Mass matrix.
    v : ndarray, shape (n, c)
        Mass-orthonormal basis of the cluster.

    Returns
    -------
    ndarray, shape (n, c)
    """
    c = v.shape[1]
    if c < 2:
        return v
    # Projection of unit DOF motion e_i onto the span: v (v^T M e_i); its
    # kinetic-energy share, relative to that of e_i, is |v^T M e_i|^2 / M_ii.
    coeff = v.T @ m  # (c, n): column i holds v^T M e_i
    share = np.sum(coeff**2, axis=0) / np.diag(m)
    out: list[np.ndarray] = []
    for i in np.argsort(-share, kind="stable"):
        x = v @ coeff[:, i]
        for u in out:
            x = x - u * float(u @ m @ x)
        norm2 = float(x @ m @ x)
        if norm2 <= 1e-12 * float(coeff[:, i] @ coeff[:, i]) or norm2 <= 0:
            continue
        out.append(x / np.sqrt(norm2))
        if len(out) == c:
            break
    if len(out) < c:  # degenerate geometry: keep the solver's basis
        return v
    return np.column_stack(out)


def clusters(values: np.ndarray, rtol: float = CLUSTER_RTOL) -> list[list[int]]:
    """Runs of ascending positive ``values`` closer than ``rtol`` (relative).

    Parameters
    ----------
    values : ndarray, shape (n,)
        Ascending frequencies (any unit); values <= 0 never cluster.
    rtol : float
        Relative distance between neighbours that joins them.

    Returns
    -------
    list of list of int
        Indices of each cluster of two or more.
    """
    out: list[list[int]] = []
    run: list[int] = []
    for j, f in enumerate(values):
        if run and f > 0 and f - values[run[-1]] <= rtol * f:
            run.append(j)
            continue
        if len(run) > 1:
            out.append(run)
        run = [j] if f > 0 else []
    if len(run) > 1:
        out.append(run)
    return out


def solve_modes(
    m: np.ndarray,
    k: np.ndarray,
    constraints: Constraints | None = None,
    *,
    align: bool = True,
) -> Modes:
    """Natural frequencies and mass-normalised shapes of ``M q'' + K q = 0``.

    Parameters
    ----------
    m : ndarray, shape (6, 6)
        Symmetric positive definite mass matrix.
    k : ndarray, shape (6, 6)
        Symmetric positive semi-definite stiffness matrix.
    constraints : Constraints, optional
        The supports that make ``k``: free directions are then decided by
        geometry (:func:`free_directions`) and eigenvalues are summed support
        by support. Without it, a direction is free when its eigenvalue is
        below ``RIGID_TOL`` of the largest of its DOF group.
    align : bool
        Report the axis-aligned basis inside clusters of (nearly) repeated
        frequencies (:func:`align_cluster`); False keeps the exact
        eigenvectors (for modal superposition).

    Returns
    -------
    Modes
    """
    n = m.shape[0]
    lam = np.zeros(n)
    rigid = np.zeros(n, dtype=bool)
    shapes = np.zeros((n, n))
    rows = None if constraints is None else constraints.rows
    weights = None if constraints is None else constraints.weights
    load = None if constraints is None else constraints.load
    col = 0
    for g in dof_groups(m, k):
        mg, kg = m[np.ix_(g, g)], k[np.ix_(g, g)]
        free = (
            _free_from_stiffness(k, g)
            if constraints is None
            else free_directions(constraints, g)
        )
        vf = _m_orthonormal(mg, free)
        t = _complement(mg, free)
        kr, mr = t.T @ kg @ t, t.T @ mg @ t
        vr = np.zeros((len(g), 0))
        if t.shape[1]:
            lower = np.linalg.cholesky(0.5 * (mr + mr.T))
            inv_l = np.linalg.inv(lower)
            a = inv_l @ kr @ inv_l.T
            _, y = np.linalg.eigh(0.5 * (a + a.T))
            vr = t @ inv_l.T @ y
        block = np.zeros((n, len(g)))
        block[g, :] = np.hstack([vf, vr])
        nf = vf.shape[1]
        sel = range(col, col + len(g))
        shapes[:, sel] = block
        rigid[col : col + nf] = True
        full = np.zeros((n, vr.shape[1]))
        full[g, :] = vr
        floor = -np.inf if load is not None else 0.0  # only the load is negative
        lam[col + nf : col + len(g)] = np.maximum(
            _stiffness_quotient(full, k, rows, weights, load), floor
        )
        col += len(g)
    order = np.lexsort((np.arange(n), lam, ~rigid))
    lam, shapes, rigid = lam[order], shapes[:, order], rigid[order]

    repeated: list[tuple[int, ...]] = []
    if align:
        free_idx = [int(j) for j in np.flatnonzero(rigid)]
        groups_to_align: list[list[int]] = [free_idx] if len(free_idx) > 1 else []
        found = clusters(np.where(rigid, 0.0, np.sign(lam) * np.sqrt(np.abs(lam))))
        groups_to_align += found
        repeated = [tuple(int(j) for j in c) for c in found]
        for c in groups_to_align:
            shapes[:, c] = align_cluster(m, shapes[:, c])
        for c in found:
            # Each aligned vector gets its own Rayleigh quotient, and the
            # cluster is ordered by dominant DOF (X, Y, Z, phi_x ...), not by
            # differences below CLUSTER_RTOL: mode numbers stay put as the
            # degeneracy is broken slightly.
            lam[c] = _stiffness_quotient(shapes[:, c], k, rows, weights, load)
            lead = np.argmax(shapes[:, c] * (m @ shapes[:, c]), axis=0)
            shapes[:, c] = shapes[:, c][:, np.argsort(lead, kind="stable")]
            lam[c] = lam[c][np.argsort(lead, kind="stable")]

    mv = m @ shapes
    energy = (shapes * mv).T  # row j: v_i (M v)_i, sums to v^T M v = 1
    # A DOF holding all (or none) of a mode's energy comes out 1 (0) only to
    # round-off; snap those so that a pure mode reads exactly 1.
    snapped = np.round(energy)
    energy = np.where(np.abs(energy - snapped) < ENERGY_SNAP, snapped, energy)
    # Sign: the DOF holding most of the energy moves positively.
    lead = np.argmax(np.abs(energy), axis=1)
    sign = np.sign(shapes[lead, np.arange(n)])
    sign[sign == 0] = 1.0
    shapes = shapes * sign
    mv = mv * sign
    # Effective modal mass: (v^T M r_d)^2 / (v^T M v) with r_d a unit rigid
    # motion of DOF d about the CM, i.e. (M v)_d^2 for v^T M v = 1.
    effective = (mv**2).T
    labels = tuple(mode_label(e) for e in energy)
    unstable = None if constraints is None else _unstable(shapes, lam, constraints)
    return Modes(
        omega=np.sqrt(np.maximum(lam, 0.0)),
        eigenvalue=lam if load is not None else None,
        unstable=unstable,
        shapes=shapes,
        energy=energy,
        effective_mass=effective,
        rigid=rigid,
        labels=labels,
        repeated=tuple(repeated),
    )


def mode_label(energy: np.ndarray, threshold: float = LABEL_ENERGY) -> str:
    """Name a mode by the DOF holding at least ``threshold`` of its energy.

    Parameters
    ----------
    energy : ndarray, shape (6,)
        Kinetic-energy fractions of one mode.
    threshold : float
        Minimum fraction for a DOF to be named.

    Returns
    -------
    str
        e.g. ``"X+phi_y"``, largest share first.
    """
    order = np.argsort(-energy, kind="stable")
    names = [DOF_NAMES[i] for i in order if energy[i] >= threshold]
    return "+".join(names) if names else DOF_NAMES[int(order[0])]
