"""Elastomer mounts: frequency-dependent complex stiffness; modes at their frequencies.

A support with a stiffness table (:class:`eli_vib.design.StiffnessTable`)
has, along each of the table's own axes, the complex stiffness

    k(f) = k_static ratio(f) (1 + i (loss(f) + eta))

with ``eta`` the platform's structural loss factor (``damping: {eta}``),
which adds to the table's loss. Between the rows of a table ``ln ratio`` is
linear in ``ln f`` (log-log); the loss is log-log between two positive
values and linear in ``ln f`` on a segment with a zero end (the log of 0 is
not defined); both are held at the end values beyond the table. At 0 Hz
(exactly) the static stiffness is used: the table's ratio is relative to
it. Only the translational stiffness follows a table; a support's
rotational stiffness stays static.

The platform's dynamic stiffness is then

    K(f) = K_e (1 + i eta) + K_g + sum_t a_t(f) K_t,
    a_t(f) = ratio_t(f) (1 + i (loss_t(f) + eta)) - (1 + i eta),

with ``K_e`` the static elastic stiffness, ``K_g`` the load (geometric)
stiffness of the static support forces (no loss: it is the weight's, not a
material's) and ``K_t`` the static stiffness that table ``t`` scales.
Mode ``j`` is the j-th mode of ``Re K(f_j)`` at the frequency ``f_j`` that
solves ``f_j = f_j(Re K(f_j))`` (:func:`dynamic_modes`). The harmonic
response is in :mod:`eli_vib.physics.elastomer_frf`.

References
----------
.. [1] A. D. Nashif, D. I. G. Jones and J. P. Henderson, Vibration Damping,
   Wiley, 1985 (complex modulus, frequency-dependent loss factor).
.. [2] P.-O. Loewdin, "On the non-orthogonality problem", Adv. Quantum Chem.
   5, 1970 (symmetric orthogonalisation).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from eli_vib import AXES
from eli_vib.design import STEEP_SLOPE, StiffnessTable, System
from eli_vib.physics.arrays import ComplexArray, FloatArray
from eli_vib.physics.modal import Constraints, Modes, clusters, solve_modes
from eli_vib.physics.rigid_body import (
    point_transform,
    support_force_amplitude,
    support_matrix,
)

MODE_RTOL = 1e-10
"""A mode's frequency has converged when an iteration changes it by at most
this fraction."""
MAX_ITERATIONS = 100
"""Iterations ``f <- f_j(K(f))`` before the iteration counts as not
converging (a table as steep as k ~ f^1.8 still converges in about 60)."""
SCAN_POINTS = 200
"""Log-spaced frequencies scanned for the roots of ``f_j(K(f)) = f`` where
the iteration does not converge (the tables' rows are added)."""
BISECTIONS = 200
"""Largest number of bisection steps (in ln f) to ``MODE_RTOL``."""


# ---- the tables ------------------------------------------------------------


def table_values(
    table: StiffnessTable, f_hz: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    """Stiffness ratio and loss factor of a table at frequencies ``f_hz``.

    Parameters
    ----------
    table : StiffnessTable
        The table.
    f_hz : array_like, shape (n_f,)
        Frequencies [Hz], > 0.

    Returns
    -------
    ratio, loss : ndarray, shape (n_f,)
        ``ln ratio`` linear in ``ln f``; the loss log-log between positive
        values, linear in ``ln f`` on a segment with a zero end; both held
        at the end values beyond the table.
    """
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    lf = np.log(table.frequency_hz)
    x = np.log(np.maximum(f, np.finfo(float).tiny))
    ratio = np.exp(np.interp(x, lf, np.log(table.ratio)))
    if lf.size == 1:
        return ratio, np.full(f.shape, float(table.loss[0]))
    i = np.clip(np.searchsorted(lf, x, side="right") - 1, 0, lf.size - 2)
    t = np.clip((x - lf[i]) / (lf[i + 1] - lf[i]), 0.0, 1.0)
    a, b = table.loss[i], table.loss[i + 1]
    positive = (a > 0) & (b > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        loglog = np.exp(np.log(a) + t * (np.log(b) - np.log(a)))
    loss = np.where(positive, loglog, a + t * (b - a))
    # a row's own value exactly (exp(log(x)) is x to one ulp only)
    at_row = t == 0.0
    loss = np.where(at_row, a, np.where(t == 1.0, b, loss))
    return ratio, np.asarray(loss, dtype=float)


def _ratio_at(table: StiffnessTable, f_hz: float) -> float:
    """:func:`table_values`' ratio at one frequency, in scalar arithmetic.

    The iteration of a mode's frequency evaluates one frequency at a time;
    this is the same rule (log-log, held beyond the ends) without numpy's
    per-call cost. ``tests/test_elastomer.py`` compares the two.
    """
    f, r = table.frequency_hz, table.ratio
    n = f.size
    if n == 1 or f_hz <= f[0]:
        return float(r[0])
    if f_hz >= f[-1]:
        return float(r[-1])
    i = bisect.bisect_right(f.tolist(), f_hz) - 1
    t = math.log(f_hz / f[i]) / math.log(f[i + 1] / f[i])
    return float(math.exp(math.log(r[i]) + t * math.log(r[i + 1] / r[i])))


def table_label(system: System, table: StiffnessTable) -> str:
    """``support 'NAME' (z)``: the support and own axes of a table."""
    axes = "".join(AXES[a] for a in table.axes)
    return f"support '{system.support_names[table.support]}' ({axes})"


def outside_notes(
    system: System,
    f_lo_hz: float,
    f_hi_hz: float,
    what: str,
    tables: ArrayLike | None = None,
) -> list[str]:
    """The tables that frequencies in ``[f_lo, f_hi]`` leave: one note per range.

    Tables of one frequency range (the same rubber on several mounts) share
    their note, which names every support.

    Parameters
    ----------
    system : System
        The platform (its ``dynamic`` tables).
    f_lo_hz, f_hi_hz : float
        Lowest and highest positive frequency an analysis used [Hz].
    what : str
        What used them (``the sweep``, ``mode 1``).
    tables : array_like of bool, shape (n_t,), optional
        Which tables to look at (default all).
    """
    use = np.ones(len(system.dynamic), bool) if tables is None else np.asarray(tables)
    left: dict[tuple[float, float], list[str]] = {}
    for table, used_t in zip(system.dynamic, use, strict=True):
        lo, hi = float(table.frequency_hz[0]), float(table.frequency_hz[-1])
        # a one-row table is a constant: it has no range to leave
        if used_t and lo < hi and (f_lo_hz < lo or f_hi_hz > hi):
            left.setdefault((lo, hi), []).append(table_label(system, table))
    span = (
        f"{f_lo_hz:.4g} Hz" if f_lo_hz == f_hi_hz else f"{f_lo_hz:.4g}-{f_hi_hz:.4g} Hz"
    )
    out = []
    for (lo, hi), labels in left.items():
        below, above = f_lo_hz < lo, f_hi_hz > hi
        ends = " and ".join(
            e for e, used in ((f"{lo:.4g} Hz", below), (f"{hi:.4g} Hz", above)) if used
        )
        many = len(labels) > 1
        out.append(
            f"{what} ({span}) goes beyond the stiffness table{'s' if many else ''} "
            f"of {', '.join(labels)}, {lo:.4g}-{hi:.4g} Hz: "
            f"{'their' if many else 'its'} values at {ends} are held there"
        )
    return out


def table_axes(system: System) -> list[int]:
    """Support axes with a stiffness table, as ``3 * support + axis``."""
    return sorted({3 * t.support + a for t in system.dynamic for a in t.axes})


def table_parts(system: System) -> FloatArray:
    """The static stiffness each table scales, ``K_t``, shape (n_t, 6, 6)."""
    parts = np.zeros((len(system.dynamic), 6, 6))
    for t, table in enumerate(system.dynamic):
        i = table.support
        k = np.zeros((1, 3))
        k[0, list(table.axes)] = system.k[i, list(table.axes)]
        parts[t] = support_matrix(
            system.positions[i : i + 1], system.rotations[i : i + 1], k
        )
    return parts


def _table_rows(system: System) -> tuple[FloatArray, FloatArray, NDArray[np.intp]]:
    """Constraint rows of the tables' axes, their static stiffness, their table."""
    rows, weights, owner = [], [], []
    for t, table in enumerate(system.dynamic):
        i = table.support
        g = system.rotations[i].T @ point_transform(system.positions[i])  # (3, 6)
        for a in table.axes:
            rows.append(g[a])
            weights.append(float(system.k[i, a]))
            owner.append(t)
    return (
        np.asarray(rows, dtype=float).reshape(-1, 6),
        np.asarray(weights, dtype=float),
        np.asarray(owner, dtype=np.intp),
    )


def coefficients(
    system: System, f_hz: ArrayLike, eta: float = 0.0
) -> tuple[FloatArray, ComplexArray]:
    """Each table's ratio and ``a_t(f)``, shape (n_t, n_f) each.

    ``a_t = ratio_t (1 + i (loss_t + eta)) - (1 + i eta)``: the factor by
    which ``K_t`` adds to the static stiffness with loss ``eta``.
    """
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    ratio = np.empty((len(system.dynamic), f.size))
    a = np.empty((len(system.dynamic), f.size), dtype=complex)
    for t, table in enumerate(system.dynamic):
        r, loss = table_values(table, f)
        ratio[t] = r
        a[t] = r * (1.0 + 1j * (loss + eta)) - (1.0 + 1j * eta)
    return ratio, a


# ---- modes at their own frequencies -----------------------------------------


@dataclass(frozen=True)
class DynamicModes:
    """How the modes of a platform on elastomer mounts were found.

    Mode ``j`` is the j-th mode of ``Re K(f_j)`` (gravity included), at the
    frequency ``f_j`` that solves ``f_j = f_j(K(f_j))``.

    Attributes
    ----------
    static_hz : ndarray, shape (6,)
        Natural frequencies with the static stiffness [Hz].
    frequency_hz : ndarray, shape (6,)
        Each mode at its own frequency [Hz] (the static one for free and
        unstable modes).
    loss : ndarray, shape (6,)
        Each mode's loss factor at its frequency,
        ``phi^T Im K(f_j) phi / phi^T Re K(f_j) phi`` [-] (the tables' loss
        and ``eta``); 0 for free and unstable modes.
    table_loss : ndarray, shape (6,)
        The tables' share of ``loss`` (``eta`` left out): ``phi^T sum_t
        ratio_t loss_t K_t phi / phi^T Re K(f_j) phi`` [-].
    status : tuple of str
        Per mode: ``iterated`` (the iteration converged), ``bisected`` (it
        did not; the one root of ``f = f_j(K(f))`` was bracketed),
        ``ambiguous`` (several roots: the one nearest the static frequency
        is reported), ``static`` (free or unstable: not iterated).
    iterations : ndarray of int, shape (6,)
        Iterations (or bisection steps) used.
    convergence : tuple of str
        Warnings: the modes whose iteration did not converge.
    notes : tuple of str
        Every warning: those, and the modes beyond a table they depend on.
    """

    static_hz: FloatArray
    frequency_hz: FloatArray
    loss: FloatArray
    table_loss: FloatArray
    status: tuple[str, ...]
    iterations: NDArray[np.intp]
    convergence: tuple[str, ...] = field(default=())
    notes: tuple[str, ...] = field(default=())

    @property
    def defined(self) -> bool:
        """Every mode has one frequency (none ``ambiguous``)."""
        return "ambiguous" not in self.status


@dataclass(frozen=True)
class _Stiffness:
    """What :func:`_modes_at` needs: the static matrices and the tables."""

    mass: FloatArray
    total: FloatArray
    parts: FloatArray
    rows: FloatArray
    weights: FloatArray
    owner: NDArray[np.intp]
    constraints: Constraints | None
    system: System
    inv_l: FloatArray
    """``L^-1`` of ``M = L L^T``: the eigenvalues alone, fast."""

    def stiffness_at(self, f_hz: float) -> tuple[FloatArray, FloatArray]:
        """``Re K(f)`` and the tables' ratios there."""
        r = np.array([_ratio_at(t, f_hz) for t in self.system.dynamic])
        return self.total + np.einsum("t,tij->ij", r - 1.0, self.parts), r

    def frequency_at(self, f_hz: float, j: int) -> float:
        """The j-th natural frequency of ``Re K(f)`` [Hz], eigenvalues only.

        In the order of :func:`~eli_vib.physics.modal.solve_modes` for a
        stable restrained mode (free modes, at 0, sort between the unstable
        ones and it); 0 for a free or unstable one.
        """
        k, _ = self.stiffness_at(f_hz)
        a = self.inv_l @ k @ self.inv_l.T
        lam = float(np.linalg.eigvalsh(0.5 * (a + a.T))[j])
        return float(np.sqrt(max(lam, 0.0)) / (2.0 * np.pi))

    def modes_at(self, f_hz: float) -> Modes:
        """The modes of ``Re K(f)``."""
        k, r = self.stiffness_at(f_hz)
        cons = self.constraints
        if cons is not None and self.rows.size:
            cons = replace(
                cons,
                rows=np.vstack([cons.rows, self.rows]),
                weights=np.concatenate(
                    [cons.weights, self.weights * (r[self.owner] - 1.0)]
                ),
            )
        return solve_modes(self.mass, 0.5 * (k + k.T), cons)

    def table_range(self) -> tuple[float, float]:
        lo = min(float(t.frequency_hz[0]) for t in self.system.dynamic)
        hi = max(float(t.frequency_hz[-1]) for t in self.system.dynamic)
        return lo, hi


def dynamic_modes(
    system: System,
    m: ArrayLike,
    k_total: ArrayLike,
    constraints: Constraints | None,
    start: Modes,
    k_elastic: ArrayLike | None = None,
    eta: float = 0.0,
) -> tuple[Modes, DynamicModes]:
    """Solve each mode at its own frequency, ``f_j = f_j(Re K(f_j))``.

    Parameters
    ----------
    system : System
        The platform (its ``dynamic`` tables, non-empty).
    m, k_total : array_like, shape (6, 6)
        Mass and static total stiffness (elastic plus load) matrices.
    constraints : Constraints or None
        The supports' rows (with the load stiffness) of ``k_total``.
    start : Modes
        The modes of ``k_total``: the start of each iteration.
    k_elastic : array_like, shape (6, 6), optional
        Static elastic stiffness (``eta`` acts on it); ``k_total`` if None.
    eta : float
        Structural loss factor [-] (each mode's loss factor includes it).

    Returns
    -------
    modes : Modes
        Mode j: the j-th mode of ``Re K(f_j)``, at ``f_j``.
    info : DynamicModes
    """
    mm = np.asarray(m, dtype=float)
    kt = np.asarray(k_total, dtype=float)
    ke = kt if k_elastic is None else np.asarray(k_elastic, dtype=float)
    rows, weights, owner = _table_rows(system)
    inv_l = np.linalg.inv(np.linalg.cholesky(mm))
    stiff = _Stiffness(
        mm, kt, table_parts(system), rows, weights, owner, constraints, system, inv_l
    )
    n = start.omega.size
    shapes = start.shapes.copy()
    omega = start.omega.copy()
    energy, effective = start.energy.copy(), start.effective_mass.copy()
    labels = list(start.labels)
    eigenvalue = None if start.eigenvalue is None else start.eigenvalue.copy()
    status, notes, convergence = ["static"] * n, [], []
    iterations = np.zeros(n, dtype=np.intp)
    loss, table_loss = np.zeros(n), np.zeros(n)
    unstable = np.zeros(n, dtype=bool) if start.unstable is None else start.unstable
    for j in range(n):
        if start.rigid[j] or unstable[j] or start.omega[j] <= 0:
            continue
        f_j, modes_j, how, used, note = _solve_mode(stiff, j, start.frequency_hz[j])
        status[j], iterations[j] = how, used
        if note:
            convergence.append(note)
        shapes[:, j] = modes_j.shapes[:, j]
        omega[j] = 2.0 * np.pi * f_j
        energy[j], effective[j] = modes_j.energy[j], modes_j.effective_mass[j]
        labels[j] = modes_j.labels[j]
        if eigenvalue is not None:
            eigenvalue[j] = omega[j] ** 2
        loss[j], table_loss[j] = _mode_loss(system, stiff, ke, shapes[:, j], f_j, eta)
        # the tables this mode strains (beyond round-off of its stiffness)
        strain = np.einsum("i,tij,j->t", shapes[:, j], stiff.parts, shapes[:, j])
        active = strain > 1e-9 * max(omega[j] ** 2, 1e-300)
        what = f"mode {j + 1} ({labels[j]})"
        notes += outside_notes(system, f_j, f_j, what, active)
    found = clusters(np.where(start.rigid, 0.0, omega / (2.0 * np.pi)))
    modes = replace(
        start,
        omega=omega,
        shapes=shapes,
        energy=energy,
        effective_mass=effective,
        labels=tuple(labels),
        eigenvalue=eigenvalue,
        repeated=tuple(tuple(int(i) for i in c) for c in found),
    )
    info = DynamicModes(
        static_hz=start.frequency_hz.copy(),
        frequency_hz=omega / (2.0 * np.pi),
        loss=loss,
        table_loss=table_loss,
        status=tuple(status),
        iterations=iterations,
        convergence=tuple(convergence),
        notes=(*convergence, *notes),
    )
    return modes, info


def _mode_loss(
    system: System,
    stiff: _Stiffness,
    k_elastic: FloatArray,
    phi: FloatArray,
    f_hz: float,
    eta: float,
) -> tuple[float, float]:
    """``phi^T Im K(f) phi / phi^T Re K(f) phi`` of one mode, and its tables' share.

    The share leaves ``eta`` out: ``phi^T sum_t ratio_t loss_t K_t phi`` over
    the same denominator.
    """
    ratio, a = coefficients(system, [f_hz], eta)
    k_re = stiff.total + np.einsum("t,tij->ij", ratio[:, 0] - 1.0, stiff.parts)
    k_im = eta * k_elastic + np.einsum("t,tij->ij", a[:, 0].imag, stiff.parts)
    # a_t.imag = ratio (loss + eta) - eta, so ratio loss = a.imag + eta (1 - ratio)
    r_loss = a[:, 0].imag + eta * (1.0 - ratio[:, 0])
    k_tab = np.einsum("t,tij->ij", r_loss, stiff.parts)
    den = float(phi @ k_re @ phi)
    if not den > 0:
        return 0.0, 0.0
    return float(phi @ k_im @ phi) / den, float(phi @ k_tab @ phi) / den


def _solve_mode(
    stiff: _Stiffness, j: int, f0: float
) -> tuple[float, Modes, str, int, str]:
    """Mode j at its own frequency: iterate, else bracket the roots.

    Returns the frequency [Hz], the modes of ``Re K`` there, the status, the
    iterations used and a note ('' when the iteration converged).
    """
    f = float(f0)
    seen = [f]
    for it in range(1, MAX_ITERATIONS + 1):
        f_new = stiff.frequency_at(f, j)
        if not f_new > 0:
            modes = stiff.modes_at(f0)
            return (
                f0,
                modes,
                "static",
                it,
                (
                    f"mode {j + 1} ({modes.labels[j]}): the stiffness at {f:.6g} Hz "
                    "leaves it no frequency; reported with the static stiffness"
                ),
            )
        if abs(f_new - f) <= MODE_RTOL * f_new:
            modes = stiff.modes_at(f)
            others = (
                [r for r, _ in _roots(stiff, j, seen)] if steep(stiff.system) else []
            )
            if len(others) <= 1:
                return f_new, modes, "iterated", it, ""
            listing = ", ".join(f"{r:.6g}" for r in others)
            return (
                f_new,
                modes,
                "ambiguous",
                it,
                (
                    f"mode {j + 1} ({modes.labels[j]}): several frequencies solve "
                    f"f = f(k(f)) ({listing} Hz); the iteration from the static "
                    f"{f0:.6g} Hz converged to {f_new:.6g} Hz, reported; the "
                    "stiffness table is too steep for one natural frequency of this "
                    "mode"
                ),
            )
        f = f_new
        seen.append(f)
    tail = np.array(seen[-10:])
    roots = _roots(stiff, j, seen)
    if len(roots) == 1:
        (f_root, steps), how = roots[0], "bisected"
    else:
        f_root, steps = min(roots, key=lambda rs: abs(np.log(rs[0] / f0)))
        how = "ambiguous"
    modes = stiff.modes_at(f_root)
    head = (
        f"mode {j + 1} ({modes.labels[j]}): the iteration f = f(k(f)) does not "
        f"converge in {MAX_ITERATIONS} steps (it moves within "
        f"{np.min(tail):.6g}-{np.max(tail):.6g} Hz)"
    )
    if how == "bisected":
        tail_note = (
            f"; the one frequency that solves it, {f_root:.6g} Hz, was found by "
            "bisection"
        )
    else:
        listing = ", ".join(f"{r:.6g}" for r, _ in roots)
        tail_note = (
            f"; several frequencies solve it ({listing} Hz): the one nearest the "
            f"static {f0:.6g} Hz is reported; the stiffness table is too steep for "
            "one natural frequency of this mode"
        )
    return f_root, modes, how, steps, head + tail_note


def steep(system: System) -> bool:
    """Whether a table of ``system`` is steep (:data:`STEEP_SLOPE`)."""
    for t in system.dynamic:
        if t.frequency_hz.size > 1:
            slope = np.diff(np.log(t.ratio)) / np.diff(np.log(t.frequency_hz))
            if np.max(np.abs(slope)) >= STEEP_SLOPE:
                return True
    return False


def _roots(stiff: _Stiffness, j: int, seen: list[float]) -> list[tuple[float, int]]:
    """Roots of ``g(f) = ln f_j(K(f)) - ln f``, bracketed on a scan, bisected.

    ``f_j`` is constant below and above the tables' ranges, so every root
    lies between the smallest and largest of the table ends and of ``f_j``
    there; ``g`` is positive below and negative above that span.
    """

    def g(f: float) -> float:
        return float(np.log(stiff.frequency_at(f, j) / f))

    lo, hi = stiff.table_range()
    f_lo, f_hi = stiff.frequency_at(lo, j), stiff.frequency_at(hi, j)
    a = min(lo, f_lo, f_hi, *seen) / 1.01
    b = max(hi, f_lo, f_hi, *seen) * 1.01
    grid = np.geomspace(a, b, SCAN_POINTS)
    nodes = np.concatenate([t.frequency_hz for t in stiff.system.dynamic])
    grid = np.unique(np.concatenate([grid, nodes[(nodes > a) & (nodes < b)]]))
    values = np.array([g(float(f)) for f in grid])
    out = []
    for i in np.flatnonzero(values[:-1] * values[1:] <= 0):
        if values[i] == 0.0:
            out.append((float(grid[i]), 0))
            continue
        if values[i + 1] == 0.0:
            continue  # counted as the next interval's left end
        x0, x1, g0 = np.log(grid[i]), np.log(grid[i + 1]), values[i]
        steps = 0
        while x1 - x0 > MODE_RTOL and steps < BISECTIONS:
            mid = 0.5 * (x0 + x1)
            gm = g(float(np.exp(mid)))
            steps += 1
            if (gm > 0) == (g0 > 0):
                x0, g0 = mid, gm
            else:
                x1 = mid
        out.append((float(np.exp(0.5 * (x0 + x1))), steps))
    return out


def orthonormal_shapes(m: ArrayLike, shapes: ArrayLike) -> FloatArray:
    """The M-orthonormal basis nearest to mass-normalised ``shapes``.

    ``P = Phi (Phi^T M Phi)^(-1/2)`` (symmetric orthogonalisation, Ref.
    [2]): the modes of an elastomer platform come from stiffnesses at
    different frequencies, so they are M-orthogonal only nearly; ``P`` is
    ``Phi`` when they are.
    """
    phi = np.asarray(shapes, dtype=float)
    s = phi.T @ np.asarray(m, dtype=float) @ phi
    w, v = np.linalg.eigh(0.5 * (s + s.T))
    if np.min(w) <= 1e-12 * np.max(w):
        raise ValueError("the modes at their own frequencies are linearly dependent")
    return np.asarray(phi @ (v @ np.diag(w**-0.5) @ v.T))


def support_stiffness(
    system: System, support: int, f_hz: ArrayLike, eta: float = 0.0
) -> ComplexArray:
    """Complex stiffness of one support along its own axes, (n_f, 3) [N/m].

    ``k ratio(f) (1 + i (loss(f) + eta))`` on a table's axes, ``k (1 + i
    eta)`` on the others; at 0 Hz the static ``k (1 + i eta)`` on every axis
    (as :func:`eli_vib.physics.rigid_body.support_force` gives it).
    """
    f = np.atleast_1d(np.asarray(f_hz, dtype=float))
    k = np.broadcast_to(system.k[support] * (1.0 + 1j * eta), (f.size, 3)).copy()
    for table in system.dynamic:
        if table.support != support:
            continue
        r, loss = table_values(table, f)
        factor = np.where(f > 0, r * (1.0 + 1j * (loss + eta)), 1.0 + 1j * eta)
        for a in table.axes:
            k[:, a] = system.k[support, a] * factor
    return k


def force_amplitude_rows(
    system: System,
    rows: ArrayLike,
    stroke: ArrayLike,
    omega: ArrayLike,
    eta: float = 0.0,
) -> FloatArray:
    """``|force|`` of support axes from ``|stroke|``, stiffness tables included.

    :func:`eli_vib.physics.rigid_body.support_force_amplitude` on the axes
    without a table; ``|k ratio(f) (1 + i (loss(f) + eta)) + i omega c|
    |stroke|`` on those with one (the static ``k (1 + i eta)`` at 0 Hz).

    Parameters
    ----------
    system : System
        The platform.
    rows : array_like of int, shape (m,)
        Support axes as ``3 * support + axis``
        (:func:`eli_vib.physics.rigid_body.support_stroke_rows`).
    stroke : array_like, shape (m, n_freq)
        Their stroke amplitudes [m] (may be inf).
    omega : array_like, shape (n_freq,)
        Angular frequencies [rad/s].
    eta : float
        Structural loss factor [-].

    Returns
    -------
    ndarray, shape (m, n_freq)
        Force amplitudes [N]; an axis that never moves carries none.
    """
    r = np.asarray(rows, dtype=np.intp)
    amp = np.asarray(stroke, dtype=float)
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    k = system.k.reshape(-1)[r]
    c = system.c.reshape(-1)[r]
    out = np.asarray(support_force_amplitude(amp, k, c, w, eta), dtype=float)
    where = {int(row): i for i, row in enumerate(r)}
    f = w / (2.0 * np.pi)
    for table in system.dynamic:
        mine = [
            where[3 * table.support + a]
            for a in table.axes
            if 3 * table.support + a in where
        ]
        if not mine:
            continue
        ratio, loss = table_values(table, f)
        factor = np.where(f > 0, ratio * (1.0 + 1j * (loss + eta)), 1.0 + 1j * eta)
        for i in mine:
            dyn = np.abs(k[i] * factor + 1j * w * c[i])
            with np.errstate(invalid="ignore"):  # 0 * inf: an axis that never moves
                out[i] = np.where(amp[i] == 0, 0.0, amp[i] * dyn)
    return out
