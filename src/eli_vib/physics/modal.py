"""Undamped modal analysis of the 6-DOF rigid body: pure numpy functions.

Solves ``K v = omega^2 M v`` block by block over the decoupled DOF groups
found from the sparsity of ``M`` and ``K`` (so decoupled motions stay exactly
decoupled), with shapes normalised to ``v^T M v = 1``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eli_vib import DOF_NAMES

LABEL_ENERGY = 0.10
"""Energy fraction a DOF must hold to appear in a mode's label."""

ENERGY_SNAP = 1e-12
"""Energy fractions this close to 0 or 1 are taken as exactly 0 or 1."""

RIGID_TOL = 1e-10
"""Eigenvalues below this fraction of the largest one of their decoupled DOF
group are rigid-body modes."""


@dataclass(frozen=True)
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
    labels : tuple of str
        DOFs holding at least 10 % of each mode's energy, largest first.
    """

    omega: np.ndarray
    shapes: np.ndarray
    energy: np.ndarray
    effective_mass: np.ndarray
    rigid: np.ndarray
    labels: tuple[str, ...]

    @property
    def frequency_hz(self) -> np.ndarray:
        """Natural frequencies [Hz]."""
        return self.omega / (2.0 * np.pi)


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


def _eig_block(m: np.ndarray, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Generalised symmetric eigenproblem via Cholesky of ``M`` (numpy only)."""
    lower = np.linalg.cholesky(m)
    inv_l = np.linalg.inv(lower)
    a = inv_l @ k @ inv_l.T
    w, y = np.linalg.eigh(0.5 * (a + a.T))
    return w, inv_l.T @ y


def solve_modes(m: np.ndarray, k: np.ndarray) -> Modes:
    """Natural frequencies and mass-normalised shapes of ``M q'' + K q = 0``.

    Parameters
    ----------
    m : ndarray, shape (6, 6)
        Symmetric positive definite mass matrix.
    k : ndarray, shape (6, 6)
        Symmetric positive semi-definite stiffness matrix.

    Returns
    -------
    Modes
    """
    n = m.shape[0]
    lam = np.empty(n)
    scale = np.empty(n)  # largest eigenvalue of each mode's DOF group
    shapes = np.zeros((n, n))
    col = 0
    for g in dof_groups(m, k):
        w, v = _eig_block(m[np.ix_(g, g)], k[np.ix_(g, g)])
        lam[col : col + len(g)] = w
        scale[col : col + len(g)] = max(w.max(), 0.0)
        shapes[np.ix_(g, range(col, col + len(g)))] = v
        col += len(g)
    # Round-off in a block is relative to that block's largest eigenvalue, so
    # "free" is judged within the block: a stiff rotation elsewhere (a tiny
    # inertia) does not turn a restrained translation into a free mode.
    rigid = (lam <= RIGID_TOL * scale) | (scale <= 0)
    lam = np.where(rigid, 0.0, lam)
    order = np.lexsort((np.arange(n), lam))
    lam, shapes, rigid = lam[order], shapes[:, order], rigid[order]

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
    return Modes(
        omega=np.sqrt(lam),
        shapes=shapes,
        energy=energy,
        effective_mass=effective,
        rigid=rigid,
        labels=labels,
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
