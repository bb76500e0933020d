"""Harmonic response of a platform on elastomer mounts: a direct complex solve.

With the dynamic stiffness ``K(f)`` of :mod:`eli_vib.physics.elastomer`,
the response to a load ``F`` and a rigid floor motion ``Q_g`` solves

    (K(f) - omega^2 M + i omega C) Q = F + (K(f) - K_g + i omega C) Q_g    (E1)

directly, frequency by frequency (vectorised over blocks of frequencies):
the weight acts on the absolute rotation (``K_g`` is left out of the floor's
forcing), the supports on the motion relative to the floor. ``C`` is the
support dampers plus, for a modal damping ratio ``zeta``, the viscous
matrix ``M P diag(2 zeta_j omega_j) P^T M`` of the modes at their own
frequencies (``P``: their shapes, M-orthonormalised,
:func:`eli_vib.physics.elastomer.orthonormal_shapes`); a ratio per mode is
thus the viscous damping of that mode at its own frequency, as for a
platform without tables. At 0 Hz the static platform answers (the modal
model of :mod:`eli_vib.physics.frf`, free directions included).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from eli_vib.design import System
from eli_vib.physics.arrays import (
    ComplexArray,
    FloatArray,
    as_input,
    as_omega,
    complex_inf,
    safe_matvec,
    safe_sum,
)
from eli_vib.physics.elastomer import (
    coefficients,
    orthonormal_shapes,
    outside_notes,
    table_parts,
)
from eli_vib.physics.frf import (
    CHUNK,
    DAMPING_CLEAN,
    UNDAMPED_SNAP,
    ResponseModel,
    response_model,
    solve_rows,
)
from eli_vib.physics.modal import Constraints, Modes


@dataclass(frozen=True)
class _Direct:
    """Matrices of the direct solve (E1)."""

    base: ComplexArray
    """``K_e (1 + i eta) + K_g``."""
    gravity: FloatArray
    """``K_g`` (left out of the floor's forcing)."""
    parts: FloatArray
    viscous: FloatArray
    """Support dampers plus the modal viscous matrix."""
    system: System
    eta: float
    static: ResponseModel
    """The static platform, for 0 Hz."""
    undamped: NDArray[np.bool_]
    """Modes with no loss and no viscous damping (exact resonances)."""
    raw: FloatArray
    """The modes' own shapes (``Z(omega_j) phi_j = 0`` for an undamped one)."""
    used: list[float] = field(default_factory=list)
    """Lowest and highest positive frequency evaluated so far [Hz]."""


@dataclass(frozen=True)
class DynamicResponseModel(ResponseModel):
    """The response model of a platform on elastomer mounts.

    Its ``response`` and ``receptance`` solve (E1) at each frequency; the
    modal attributes (``shapes``, ``omega_n``, ``kstar`` with each mode's
    loss, ``damping``) describe the modes at their own frequencies, for the
    checks that read them (bands cut around natural frequencies).
    """

    direct: _Direct | None = None

    def _d(self) -> _Direct:
        assert self.direct is not None
        return self.direct

    def matrices(
        self, omega: FloatArray, floor: bool = True
    ) -> tuple[ComplexArray, ComplexArray | None]:
        """``Z = K(f) - omega^2 M + i omega C`` and ``K(f) - K_g + i omega C``.

        The second is None unless ``floor`` (a floor motion needs it).
        """
        d = self._d()
        _, a = coefficients(d.system, omega / (2.0 * np.pi), d.eta)
        w = omega[:, None, None]
        visc = 1j * w * d.viscous
        k = d.base[None] + np.einsum("tf,tij->fij", a, d.parts)
        forcing = k - d.gravity + visc if floor else None
        k += visc
        k -= w * w * self.mass
        return k, forcing

    def _record(self, omega: FloatArray) -> None:
        pos = omega[omega > 0]
        if pos.size:
            used = self._d().used
            lo, hi = float(np.min(pos)) / (2 * np.pi), float(np.max(pos)) / (2 * np.pi)
            if used:
                lo, hi = min(lo, used[0]), max(hi, used[1])
            used[:] = [lo, hi]

    def notes(self, what: str = "the response") -> list[str]:
        """Tables the frequencies evaluated so far went beyond (one note each)."""
        d = self._d()
        if not d.used:
            return []
        return outside_notes(d.system, d.used[0], d.used[1], what)

    def _resonant(self, omega: FloatArray) -> NDArray[np.bool_]:
        """Frequencies at the resonance of an undamped mode."""
        live = self._d().undamped
        if not live.any():
            return np.zeros(omega.shape, dtype=bool)
        on2 = self.omega_n[live] ** 2
        w2 = omega[:, None] ** 2
        return np.asarray(np.any(np.abs(w2 - on2) <= UNDAMPED_SNAP * on2, axis=1))

    def _careful(
        self, omega: float, load: ComplexArray, ground: ComplexArray
    ) -> ComplexArray:
        """One frequency > 0, inputs may be infinite, resonance allowed."""
        z, floor = self.matrices(np.array([omega]))
        assert floor is not None
        b = safe_sum(np.stack([load, safe_matvec(floor[0], ground)]), axis=0)
        on2 = self.omega_n**2
        hit = self._d().undamped & (np.abs(omega**2 - on2) <= UNDAMPED_SNAP * on2)
        if not hit.any():
            try:
                h = np.linalg.inv(z[0])
            except np.linalg.LinAlgError:
                return complex_inf(np.ones(6))
            return safe_matvec(h, b)
        # Z phi = 0 for the resonant modes: solve the rest on their complement
        # (Z + M phi phi^T M) x = b - M phi phi^T b, then add phi (phi^T b) inf.
        phi = self._d().raw[:, hit]
        mp = self.mass @ phi
        fb = np.where(np.isfinite(b), b, 0.0)
        x = np.linalg.solve(z[0] + mp @ mp.T, fb - mp @ (phi.T @ fb))
        drive = safe_matvec(phi @ phi.T, b)
        out = np.where(np.abs(drive) > 0, complex_inf(drive), x)
        return np.asarray(out, dtype=complex)

    def response(
        self,
        omega: ArrayLike,
        load: ArrayLike | None = None,
        ground: ArrayLike | None = None,
    ) -> ComplexArray:
        """Complex amplitude of the body's motion, Eq. (E1) (see the module)."""
        d = self._d()
        w, scalar = as_omega(omega)
        f = as_input(load, w.size, "load")
        g = as_input(ground, w.size, "ground")
        self._record(w)
        q = np.empty((w.size, 6), dtype=complex)
        finite = np.isfinite(f).all(axis=1) & np.isfinite(g).all(axis=1)
        finite = np.broadcast_to(finite, w.shape)
        for start in range(0, w.size, CHUNK):
            sl = slice(start, start + CHUNK)
            ws = w[sl]
            fs = f if f.shape[0] == 1 else f[sl]
            gs = g if g.shape[0] == 1 else g[sl]
            z, floor = self.matrices(ws, floor=bool(np.any(gs)))
            b = np.broadcast_to(np.where(np.isfinite(fs), fs, 0.0), (ws.size, 6))
            if floor is not None:
                gf = np.broadcast_to(np.where(np.isfinite(gs), gs, 0.0), (ws.size, 6))
                b = b + np.einsum("fij,fj->fi", floor, gf)
            with np.errstate(all="ignore"):
                q[sl] = solve_rows(z, np.ascontiguousarray(b))
        bad = (w == 0) | ~finite | ~np.isfinite(q).all(axis=1) | self._resonant(w)
        for i in np.flatnonzero(bad):
            fi = f[i if f.shape[0] > 1 else 0]
            gi = g[i if g.shape[0] > 1 else 0]
            if w[i] == 0.0:
                q[i] = d.static.response(0.0, fi, gi)
            else:
                q[i] = self._careful(float(w[i]), fi, gi)
        return q[0] if scalar else q

    def receptance(self, omega: ArrayLike) -> ComplexArray:
        """``H = Z^-1`` per frequency (the static platform's at 0 Hz)."""
        d = self._d()
        w, scalar = as_omega(omega)
        self._record(w)
        h = np.empty((w.size, 6, 6), dtype=complex)
        eye = np.eye(6, dtype=complex)
        for start in range(0, w.size, CHUNK):
            sl = slice(start, start + CHUNK)
            z, _ = self.matrices(w[sl], floor=False)
            h[sl] = solve_rows(z, np.broadcast_to(eye, z.shape))
        bad = (w == 0) | ~np.isfinite(h).all(axis=(1, 2)) | self._resonant(w)
        zero = np.zeros(6, dtype=complex)
        for i in np.flatnonzero(bad):
            if w[i] == 0.0:
                h[i] = d.static.receptance(0.0)
            else:
                h[i] = np.stack(
                    [self._careful(float(w[i]), e, zero) for e in eye], axis=1
                )
        return h[0] if scalar else h


def dynamic_response_model(
    system: System,
    m: ArrayLike,
    k_elastic: ArrayLike,
    k_gravity: ArrayLike | None,
    c: ArrayLike | None,
    modes: Modes,
    loss: ArrayLike | None = None,
    *,
    zeta: ArrayLike | None = None,
    eta: float | None = None,
    constraints: Constraints | None = None,
) -> DynamicResponseModel:
    """The response model of a platform with stiffness tables, Eq. (E1).

    Parameters
    ----------
    system : System
        The platform (its ``dynamic`` tables).
    m, k_elastic : array_like, shape (6, 6)
        Mass and static elastic stiffness matrices.
    k_gravity : array_like, shape (6, 6) or None
        Load stiffness included in the modes (None or zeros for none).
    c : array_like, shape (6, 6) or None
        Support viscous damping.
    modes : Modes
        The modes at their own frequencies (:func:`dynamic_modes`).
    loss : array_like, shape (6,), optional
        Each mode's loss factor (``DynamicModes.loss``), for ``kstar``.
    zeta : float or array_like, shape (6,), optional
        Modal viscous damping ratio, per mode at its own frequency.
    eta : float, optional
        Structural loss factor [-], added to the tables' loss.
    constraints : Constraints, optional
        The supports' rows (for the static platform at 0 Hz).
    """
    mm = np.asarray(m, dtype=float)
    ke = np.asarray(k_elastic, dtype=float)
    kg = np.zeros((6, 6)) if k_gravity is None else np.asarray(k_gravity, dtype=float)
    cc = np.zeros((6, 6)) if c is None else np.asarray(c, dtype=float)
    e = 0.0 if eta is None else float(eta)
    if not np.isfinite(e) or e < 0:
        raise ValueError("eta must be a finite loss factor >= 0")
    n = modes.omega.size
    z = np.zeros(n) if zeta is None else np.asarray(zeta, dtype=float)
    if z.shape not in ((), (n,)):
        raise ValueError(f"zeta must be one ratio or {n}, one per mode")
    z = np.where(modes.rigid, 0.0, np.broadcast_to(z, (n,)))
    if not np.all(np.isfinite(z)) or np.any(z < 0):
        raise ValueError("zeta must be finite damping ratios >= 0")
    p = orthonormal_shapes(mm, modes.shapes)
    mp = mm @ p
    viscous = cc + (mp * (2.0 * z * modes.omega)) @ mp.T
    viscous = 0.5 * (viscous + viscous.T)
    static = response_model(mm, ke + kg, cc, constraints=constraints)
    parts = table_parts(system)
    mode_loss = np.zeros(n) if loss is None else np.asarray(loss, dtype=float)
    d_modal = p.T @ viscous @ p
    scale = float(np.max(np.abs(d_modal)))
    d_modal = np.where(np.abs(d_modal) <= DAMPING_CLEAN * scale, 0.0, d_modal)
    # a mode no damping touches: no viscous term in its row, no loss (its own,
    # or, not given, any table's or eta)
    lossless = (
        mode_loss == 0
        if loss is not None
        else np.full(n, e == 0 and not any(np.any(t.loss > 0) for t in system.dynamic))
    )
    undamped = ~modes.rigid & (modes.omega > 0) & lossless & ~np.any(d_modal, axis=1)
    direct = _Direct(
        base=ke * (1.0 + 1j * e) + kg,
        gravity=kg,
        parts=parts,
        viscous=viscous,
        system=system,
        eta=e,
        static=static,
        undamped=undamped,
        raw=np.asarray(modes.shapes, dtype=float).copy(),
    )
    return DynamicResponseModel(
        mass=mm,
        shapes=p,
        omega_n=modes.omega.copy(),
        rigid=modes.rigid.copy(),
        kstar=modes.omega**2 * (1.0 + 1j * mode_loss),
        damping=d_modal,
        single=np.arange(n, dtype=np.intp),
        poles=np.zeros(0, dtype=complex),
        left=np.zeros((0, n), dtype=complex),
        right=np.zeros((n, 0), dtype=complex),
        direct=direct,
    )
