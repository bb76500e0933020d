"""Which mode of each case is which mode of the base design: MAC mode tracking.

A study sorts each case's six frequencies ascending, so where two modes
cross (an X sway and the bounce under a stiffness tolerance, say) "mode 2"
is one physical mode in some cases and another in the rest. Tracking pairs
each case's modes with the base design's by the modal assurance criterion
in the mass metric,

    MAC_ij = (phi_i^T M psi_j)^2 / ((phi_i^T M phi_i)(psi_j^T M psi_j)),

``phi_i`` the base design's mode ``i``, ``psi_j`` the case's mode ``j`` and
``M`` the case's mass matrix: 1 for the same shape, 0 for M-orthogonal
shapes; for each base mode the case's MACs add up to 1 (the case's shapes
are an M-orthonormal basis). The pairing is greedy on the (n, 6, 6) stack:
six times, the largest MAC left in each case pairs its base mode and case
mode, which then leave. A base mode's pairing is *ambiguous* where its MAC
is below :data:`THRESHOLD` (its shape is a mixture: a near-repeated pair of
the case, or a shape turned by the variation), or where another base mode
wanted the same case mode first (a tie the greedy order decided).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

THRESHOLD = 0.9
"""A pairing with a MAC below this is ambiguous (0.9: the shape is at most
about 18 degrees, in the mass metric, from the base mode's)."""


@dataclass(frozen=True)
class Tracker:
    """The base design's modes, to which each case's are paired.

    Attributes
    ----------
    shapes : ndarray, shape (6, 6)
        The base design's mode shapes, one per column (any normalisation).
    labels : tuple of str
        Their labels (``X+phi_y`` ...), in the base design's mode order.
    threshold : float
        Below this MAC a pairing is ambiguous.
    """

    shapes: np.ndarray
    labels: tuple[str, ...]
    threshold: float = THRESHOLD


def mac(base: np.ndarray, shapes: np.ndarray, mm: np.ndarray) -> np.ndarray:
    """(n, 6, 6) MAC of each base mode (row) with each case mode (column).

    Parameters
    ----------
    base : ndarray, shape (6, 6)
        The base design's shapes, one per column.
    shapes : ndarray, shape (n, 6, 6)
        Each case's shapes, one per column.
    mm : ndarray, shape (n, 6, 6) or (6, 6)
        Each case's mass matrix (the metric).
    """
    m_psi = mm @ shapes  # (n, 6, 6)
    cross = np.einsum("ai,naj->nij", base, m_psi)  # phi_i^T M psi_j
    psi_norm = np.einsum("naj,naj->nj", shapes, m_psi)  # psi_j^T M psi_j
    phi_norm = np.einsum("ai,nab,bi->ni", base, np.broadcast_to(mm, m_psi.shape), base)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = cross * cross / (phi_norm[:, :, None] * psi_norm[:, None, :])
    return np.nan_to_num(out, nan=0.0)


def track(
    macs: np.ndarray, threshold: float = THRESHOLD
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pair each base mode with a case mode, greedily by the largest MAC.

    Parameters
    ----------
    macs : ndarray, shape (n, 6, 6)
        :func:`mac`: base modes in rows, the case's in columns.
    threshold : float
        Below this MAC a pairing is ambiguous.

    Returns
    -------
    order : ndarray of int, shape (n, 6)
        ``order[c, i]``: the case mode paired with base mode ``i``.
    best : ndarray, shape (n, 6)
        That pairing's MAC.
    ambiguous : ndarray of bool, shape (n, 6)
        Its MAC below ``threshold``, or the case mode was taken by another
        base mode before (a tie).
    """
    n, rows, cols = macs.shape
    work = np.array(macs, dtype=float)
    order = np.zeros((n, rows), dtype=np.intp)
    best = np.zeros((n, rows))
    every = np.arange(n)
    for _ in range(rows):
        flat = np.argmax(work.reshape(n, -1), axis=1)
        i, j = np.divmod(flat, cols)
        order[every, i] = j
        best[every, i] = macs[every, i, j]
        work[every, i, :] = -1.0  # the pair leaves
        work[every, :, j] = -1.0
    wanted = np.argmax(macs, axis=2)  # each base mode's first choice
    ambiguous = (best < threshold) | (wanted != order)
    return order, best, ambiguous


def tracked(frequency_hz: np.ndarray, order: np.ndarray) -> np.ndarray:
    """(n, 6) each case's frequencies in the base design's mode order."""
    return np.take_along_axis(frequency_hz, order, axis=1)
