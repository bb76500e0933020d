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

from eli_vib import STANDARD_GRAVITY
from eli_vib.design import CaseArrays, System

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


# --- the symmetric layout: tracking from the closed forms ---------------------

BRANCHES = ("X-phi_y low", "X-phi_y high", "Y-phi_x low", "Y-phi_x high", "Z", "phi_z")
"""The symmetric layout's modes by their closed form: the pairs (X, phi_y)
and (Y, phi_x), each a lower and a higher root, Z and phi_z alone."""
_PAIRS = ((0, 4), (1, 3))
"""The DOFs (translation, rotation) of the two pairs: (X, phi_y), (Y, phi_x)."""


def symmetric_pairs(
    mass: np.ndarray,
    jd: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    h: np.ndarray,
    kx: np.ndarray,
    ky: np.ndarray,
    kz: np.ndarray,
    gravity: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Branch eigenvalues (N, 6) (:data:`BRANCHES`), the pairs' cos t and sin t (N, 2).

    Each pair's mass-normalised dynamic matrix ``[[d11, e], [e, d22]]``
    (``physics.batch.symmetric_frequencies``: ``d11 = 4 k / m``, ``d22`` the
    rocking term with the weight's ``-W h``, ``e = -+4 h k / sqrt(m J)``);
    its higher root's shape is ``(cos t, sin t)``, the lower's ``(-sin t,
    cos t)``, ``tan 2t = 2 e / (d11 - d22)``. The lower root is
    ``product / higher`` with the cancellation-free product of the closed
    forms (``16 arm^2 k kz / (m J) - 4 k g h / J``).
    """
    g_h = np.where(kz > 0, STANDARD_GRAVITY * h, 0.0) if gravity else 0.0
    lam = np.empty((len(mass), 6))
    cos = np.empty((len(mass), 2))
    sin = np.empty((len(mass), 2))
    # (stiffness, rotation's moment, arm, sign of the coupling): the spring
    # below the CM stretches by x - h phi_y along x and by y + h phi_x along y
    for p, (k, j, arm, sign) in enumerate(
        ((kx, jd[:, 1], a, -1.0), (ky, jd[:, 0], b, 1.0))
    ):
        d11 = 4.0 * k / mass
        d22 = 4.0 * (h * h * k + arm * arm * kz) / j - mass * g_h / j
        e2 = sign * 8.0 * h * k / np.sqrt(mass * j)  # 2 e
        diff = d11 - d22
        root = np.sqrt(diff * diff + e2 * e2)
        with np.errstate(invalid="ignore", divide="ignore"):
            hi = 0.5 * (d11 + d22 + root)
            product = 4.0 * k * (4.0 * arm * arm * kz / mass - g_h) / j
            lam[:, 2 * p] = np.where(hi > 0, product / hi, d11 + d22 - hi)
            c2 = np.where(root > 0, diff / root, 1.0)  # cos 2t
        lam[:, 2 * p + 1] = hi
        np.clip(c2, -1.0, 1.0, out=c2)
        cos[:, p] = np.sqrt(0.5 * (1.0 + c2))
        sin[:, p] = np.copysign(np.sqrt(0.5 * (1.0 - c2)), e2)
    lam[:, 4] = 4.0 * kz / mass
    lam[:, 5] = 4.0 * (a * a * ky + b * b * kx) / jd[:, 2]
    return lam, cos, sin


def branch_shapes(
    mass: float, jd: np.ndarray, cos: np.ndarray, sin: np.ndarray
) -> np.ndarray:
    """(6, 6) one design's mass-normalised shapes, one column per branch."""
    phi = np.zeros((6, 6))
    for p, (tr, rot) in enumerate(_PAIRS):
        c, s = cos[p], sin[p]
        jr = jd[rot - 3]
        phi[tr, 2 * p], phi[rot, 2 * p] = -s / np.sqrt(mass), c / np.sqrt(jr)
        phi[tr, 2 * p + 1], phi[rot, 2 * p + 1] = c / np.sqrt(mass), s / np.sqrt(jr)
    phi[2, 4] = 1.0 / np.sqrt(mass)
    phi[5, 5] = 1.0 / np.sqrt(jd[2])
    return phi


@dataclass(frozen=True)
class SymmetricBase:
    """The base design as the closed forms see it."""

    branch: np.ndarray
    """(6,) the branch of each base mode (:data:`BRANCHES` index)."""
    mass: float
    jd: np.ndarray
    """(3,) principal moments."""
    cos: np.ndarray
    """(2,) the pairs' cos t."""
    sin: np.ndarray
    """(2,) the pairs' sin t."""


def symmetric_base(
    tr: Tracker, mass: float, jd: np.ndarray, cos: np.ndarray, sin: np.ndarray
) -> SymmetricBase:
    """Which branch each base mode is: its shape's MAC with the branches' shapes."""
    shapes = branch_shapes(mass, jd, cos, sin)
    mm = np.diag([mass, mass, mass, *jd])
    order, _, _ = track(mac(tr.shapes, shapes[None], mm[None]))
    return SymmetricBase(order[0], mass, np.asarray(jd, float), cos, sin)


def symmetric_track(
    tr: Tracker,
    sb: SymmetricBase,
    lam: np.ndarray,
    cos: np.ndarray,
    sin: np.ndarray,
    mass: np.ndarray,
    jd: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """(tracked frequencies, ambiguous) of symmetric-layout cases (closed forms).

    Modes of different blocks are M-orthogonal (MAC 0): a base mode pairs
    with a case mode of its own block. Inside a pair the MACs follow from
    the angles, masses and inertias, no shapes solved: ``ll`` (lower with
    lower) and ``hh``; the cross MACs are ``1 - ll`` and ``1 - hh`` (the
    pair's two case shapes span the base shape's plane), so the greedy
    pairing swaps the roots where ``ll + hh < 1``. ``lam``, ``cos``, ``sin``
    :func:`symmetric_pairs` of the cases.
    """
    n = len(lam)
    f = np.sqrt(np.maximum(lam, 0.0)) / (2.0 * np.pi)
    out = np.empty((n, 6))
    ambiguous = np.zeros((n, 6), dtype=bool)
    where = {int(b): i for i, b in enumerate(sb.branch)}  # branch -> base mode
    for b in (4, 5):  # Z, phi_z: themselves, MAC 1
        out[:, where[b]] = f[:, b]
    for p, (_, rot) in enumerate(_PAIRS):
        # the rotation's inertia relative to the mass, against the base's:
        # in the base's normalised coordinates the case's metric is
        # diag(1, q) up to a factor
        q = (jd[:, rot - 3] * sb.mass) / (sb.jd[rot - 3] * mass)
        root_q = np.sqrt(q)
        cb, sbn = sb.cos[p], sb.sin[p]
        cc_, sc_ = cos[:, p], sin[:, p]
        cos_cos = cb * cc_
        sin_sin = sbn * sc_
        ll = (sin_sin + cos_cos * root_q) ** 2 / (sbn * sbn + cb * cb * q)
        hh = (cos_cos + sin_sin * root_q) ** 2 / (cb * cb + sbn * sbn * q)
        swap = ll + hh < 1.0
        lo, hi = where[2 * p], where[2 * p + 1]
        out[:, lo] = np.where(swap, f[:, 2 * p + 1], f[:, 2 * p])
        out[:, hi] = np.where(swap, f[:, 2 * p], f[:, 2 * p + 1])
        best_lo = np.where(swap, 1.0 - ll, ll)
        best_hi = np.where(swap, 1.0 - hh, hh)
        # below 0.5 the pairing is not the row's own first choice (a tie)
        ambiguous[:, lo] = best_lo < max(tr.threshold, 0.5)
        ambiguous[:, hi] = best_hi < max(tr.threshold, 0.5)
    return out, ambiguous


def track_symmetric(
    tr: Tracker, system: System, arrays: CaseArrays
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`symmetric_track` of cases of the symmetric layout (``arrays.symmetric``).

    ``system`` the base design (its symmetric layout).
    """
    sym = system.symmetric
    assert sym is not None and arrays.symmetric is not None
    gravity = system.gravity_stiffness
    jd = np.diagonal(arrays.inertia, axis1=1, axis2=2)
    a, b, h, kx, ky, kz = arrays.symmetric
    lam, cos, sin = symmetric_pairs(arrays.mass, jd, a, b, h, kx, ky, kz, gravity)
    jd0 = np.diag(system.inertia).astype(float)
    a0, b0, h0, kx0, ky0, kz0 = (
        np.array([x], dtype=float) for x in (sym.a, sym.b, sym.h, *sym.k)
    )
    _, cos0, sin0 = symmetric_pairs(
        np.array([system.mass]), jd0[None], a0, b0, h0, kx0, ky0, kz0, gravity
    )
    sb = symmetric_base(tr, system.mass, jd0, cos0[0], sin0[0])
    return symmetric_track(tr, sb, lam, cos, sin, arrays.mass, jd)
