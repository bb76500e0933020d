"""The harmonic response at a few frequencies: operating points of a machine.

``sweep --at-hz`` (and the rows of a sweep at its excitations'
``frequency_hz``): one complex solve per frequency, with the point and
support views a sweep gives, and no grid, no peak search. Kept light (no
scipy, no sweep machinery) so that it costs about what ``modal`` costs.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib.analysis.modal import ModalResult, analyse
from eli_vib.design import Design, Drive
from eli_vib.physics.arrays import safe_mul
from eli_vib.physics.rigid_body import (
    ground_displacement,
    point_displacement,
    point_motion,
    support_force,
    support_stroke_rows,
)
from eli_vib.physics.unbalance import harmonic_load

if TYPE_CHECKING:
    pass


class _Lazy(Mapping[str, Any]):
    """A mapping whose values are computed on first use."""

    def __init__(self, args: dict[str, Any], make: Any) -> None:
        self._args, self._make = args, make
        self._values: dict[str, Any] = {}

    def __getitem__(self, key: str) -> Any:
        if key not in self._values:
            self._values[key] = self._make(self._args[key])
        return self._values[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._args)

    def __len__(self) -> int:
        return len(self._args)


class PointMotion(Mapping[str, np.ndarray]):
    """Displacement, velocity and acceleration of a point over the grid.

    A read-only mapping with the keys of
    :func:`eli_vib.physics.rigid_body.point_motion` (complex, shape
    (n_freq, 3), [m], [m/s], [m/s^2]); each is computed on first use, so a
    writer that needs only displacements pays only for those.
    """

    KEYS = ("displacement", "velocity", "acceleration")

    def __init__(self, q: np.ndarray, r: np.ndarray, omega: np.ndarray) -> None:
        self._q, self._r, self._omega = q, r, omega
        self._values: dict[str, np.ndarray] = {}

    def __getitem__(self, key: str) -> np.ndarray:
        if key not in self.KEYS:
            raise KeyError(key)
        if key not in self._values:
            if key == "displacement":
                self._values[key] = point_displacement(self._q, self._r)
            else:
                self._values.update(point_motion(self._q, self._r, self._omega))
        return self._values[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self.KEYS)

    def __len__(self) -> int:
        return len(self.KEYS)


class SupportResponse(Mapping[str, Mapping[str, np.ndarray]]):
    """Stroke and floor force of every support over the grid, made on use.

    A read-only mapping: ``NAME -> {"deformation", "force"}``, complex
    (n_freq, 3) along the support's own axes [m], [N]. :meth:`largest`
    gives the summary a table needs in real arithmetic, from the axes that
    move only (on a symmetric layout under a vertical input, a third).
    """

    def __init__(
        self, relative: np.ndarray, system: Any, omega: np.ndarray, eta: float
    ) -> None:
        self._relative, self._system = relative, system
        self._omega, self._eta = omega, eta
        # support axes with a stiffness table: k ratio(f) (1 + i (loss + eta))
        self._tabled: list[int] = []
        if system.dynamic:
            from eli_vib.physics.elastomer import table_axes  # stiffness tables only

            self._tabled = table_axes(system)
        self._index = {name: i for i, name in enumerate(system.support_names)}
        self._rows: tuple[np.ndarray, np.ndarray] | None = None
        self._values: dict[str, dict[str, np.ndarray]] = {}

    def _strokes(self) -> tuple[np.ndarray, np.ndarray]:
        if self._rows is None:
            s = self._system
            self._rows = support_stroke_rows(self._relative, s.positions, s.rotations)
        return self._rows

    def __getitem__(self, name: str) -> Mapping[str, np.ndarray]:
        i = self._index[name]
        if name not in self._values:
            live, values = self._strokes()
            stroke = np.zeros((len(self._omega), 3), dtype=complex)
            mine = np.flatnonzero((live >= 3 * i) & (live < 3 * i + 3))
            stroke[:, live[mine] - 3 * i] = values[mine].T
            s = self._system
            if any(3 * i <= r < 3 * i + 3 for r in self._tabled):
                from eli_vib.physics.elastomer import support_stiffness

                kc = support_stiffness(s, i, self._omega / (2 * np.pi), self._eta)
                force = safe_mul(stroke, kc + 1j * self._omega[:, None] * s.c[i])
            else:
                force = support_force(stroke, s.k[i], s.c[i], self._omega, self._eta)
            self._values[name] = {"deformation": stroke, "force": force}
        return self._values[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._index)

    def __len__(self) -> int:
        return len(self._index)

    def largest(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Largest ``|stroke|`` and ``|force|`` on the grid and where.

        Returns
        -------
        stroke, i_stroke, force, i_force : ndarray, shape (n, 3)
            The largest amplitudes [m], [N] of each support and axis (0 on
            an axis that never moves), and the grid indices of the
            frequencies where they occur (the first one on a tie).
        """
        from eli_vib.physics.elastomer import force_amplitude_rows  # the sweep's

        live, values = self._strokes()
        amp = np.abs(values)
        force = force_amplitude_rows(self._system, live, amp, self._omega, self._eta)
        out = [np.zeros(3 * len(self._index)) for _ in range(2)]
        at = [np.zeros(3 * len(self._index), dtype=int) for _ in range(2)]
        for top, where, a in zip(out, at, (amp, force), strict=True):
            where[live] = a.argmax(axis=1)
            top[live] = np.take_along_axis(a, where[live][:, None], 1)[:, 0]
        n = len(self._index)
        return (
            out[0].reshape(n, 3),
            at[0].reshape(n, 3),
            out[1].reshape(n, 3),
            at[1].reshape(n, 3),
        )


class OperatingResult:
    """The response at a few operating frequencies (``sweep --at-hz``).

    A plain class, not a dataclass: making a frozen dataclass costs about
    1.5 ms of every ``sweep --at-hz`` (see :mod:`eli_vib.design`).

    Attributes
    ----------
    frequency_hz : ndarray, shape (n,)
        The frequencies [Hz], in the order given.
    response : ndarray, shape (n, 6), complex
        Displacement amplitude of the six DOF [m, rad].
    points : dict of str to PointMotion
        Per point: displacement, velocity, acceleration (n, 3) complex.
    supports : SupportResponse
        Per support: stroke and force into the floor (n, 3) complex.
    drives : list of Drive
    natural_hz : ndarray, shape (6,)
    warnings : list of str
    from_rpm : bool
        Whether the frequencies were given as shaft speeds (``--at-rpm``).
    """

    def __init__(
        self,
        frequency_hz: np.ndarray,
        response: np.ndarray,
        points: dict[str, PointMotion],
        supports: SupportResponse,
        drives: list[Drive],
        natural_hz: np.ndarray,
        warnings: list[str] | None = None,
        from_rpm: bool = False,
    ) -> None:
        self.frequency_hz, self.response = frequency_hz, response
        self.points, self.supports = points, supports
        self.drives, self.natural_hz = drives, natural_hz
        self.warnings = [] if warnings is None else warnings
        self.from_rpm = from_rpm

    @property
    def speed_rpm(self) -> np.ndarray | None:
        """The shaft speeds [rev/min], for speeds given or an unbalance."""
        if self.from_rpm or any(d.unbalance for d in self.drives):
            return self.frequency_hz * 60.0
        return None


def operating(
    design: Design,
    drives: Sequence[Drive],
    frequency_hz: Sequence[float] | np.ndarray,
    modal_result: ModalResult | None = None,
    *,
    from_rpm: bool = False,
) -> OperatingResult:
    """The harmonic response at the given frequencies only.

    One direct complex solve per frequency (:func:`_direct`): no grid, no
    peak search, no modal response model to build. Stiffness tables, and a
    singular dynamic stiffness, go through the modal analysis's response
    model (:mod:`eli_vib.physics.frf`). An unbalance's force is ``U omega^2``
    at each frequency.
    """
    result = modal_result or analyse(design.system, design.damping)
    f_hz = np.asarray(frequency_hz, dtype=float)
    omega = 2 * np.pi * f_hz
    floor = ground_displacement(drives, omega)
    load = harmonic_load(drives, omega)
    direct = None if design.system.dynamic else _direct(result, omega, load, floor)
    if direct is None:
        # stiffness tables (analyse() gave the exact model, E1), or an
        # undamped mode (at its natural frequency: the model's inf)
        model = result.response_model
        q = np.asarray(model.response(omega, load, floor), dtype=complex)
        q = q.reshape(-1, 6)
        d, kstar = model.damping, model.kstar
    else:
        q, d, kstar = direct
    relative = q if floor is None else q - floor
    system = design.system
    eta = float(design.damping.eta or 0.0)
    notes = undamped_warnings(result, design.damping, d, kstar)[1]
    if system.dynamic:
        notes += _table_notes(result, f_hz)
    return OperatingResult(
        frequency_hz=f_hz,
        response=q,
        points={n: PointMotion(q, r, omega) for n, r in system.points.items()},
        supports=SupportResponse(relative, system, omega, eta),
        drives=list(drives),
        natural_hz=result.modes.frequency_hz,
        warnings=[*design.warnings, *notes],
        from_rpm=from_rpm,
    )


def _direct(
    result: ModalResult,
    omega: np.ndarray,
    load: np.ndarray | None,
    floor: np.ndarray | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """``Q`` of Eqs. (R1)-(R2) of :mod:`eli_vib.physics.frf` by a 6x6 solve each.

    ``(K* - omega^2 M + i omega C) Q = F + (K_e* + i omega C) Q_g`` with
    ``K* = K (1 + i eta)``, ``C`` the support dampers plus the modal
    damping ``M Phi diag(2 zeta_j omega_j) Phi^T M`` (free modes none), and
    ``K_e = K - K_g``: the load stiffness of the weight does not act through
    the floor (``ResponseModel.floor_load``). Also returns the modal damping
    matrix ``Phi^T C Phi`` and modal stiffness (for the undamped warning).
    None where a mode is undamped (its resonance is an exact infinity of the
    modal model), the dynamic stiffness singular or the answer not finite.
    """
    m, k, c = result.mass_matrix, result.stiffness_matrix, result.damping_matrix
    modes, damping = result.modes, result.damping
    eta = float(damping.eta or 0.0)
    phi = modes.shapes
    if damping.zeta is not None:
        zeta = np.broadcast_to(np.asarray(damping.zeta, dtype=float), modes.omega.shape)
        zeta = np.where(modes.rigid, 0.0, zeta)
        m_phi = m @ phi
        c = c + (m_phi * (2.0 * zeta * modes.omega)) @ m_phi.T
    modal_damping = phi.T @ c @ phi
    kstar = modes.omega**2 * (1 + 1j * eta)
    if not undamped_warnings(result, damping, modal_damping, kstar)[0]:
        return None  # a mode no damping touches: its resonance is the model's inf
    w = omega[:, None, None]
    k_star = k * (1 + 1j * eta)
    z = k_star[None] - w * w * m[None] + 1j * w * c[None]
    rhs = np.zeros((omega.size, 6), dtype=complex)
    if load is not None:
        rhs = rhs + load
    if floor is not None:
        gravity = result.gravity_matrix if result.system.gravity_stiffness else None
        k_floor = k if gravity is None else k - gravity
        through = k_floor * (1 + 1j * eta) + 1j * w * c[None]
        rhs = rhs + (through @ np.asarray(floor)[:, :, None])[:, :, 0]
    try:
        q = np.linalg.solve(z, rhs[:, :, None])[:, :, 0]
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.isfinite(q)):
        return None
    return q, modal_damping, kstar


def _table_notes(result: ModalResult, f_hz: np.ndarray) -> list[str]:
    """The modes that did not converge, each table the frequencies go beyond."""
    from eli_vib.physics.elastomer import outside_notes

    info = result.elastomer
    out = [] if info is None else list(info.convergence)
    lo, hi = float(f_hz.min()), float(f_hz.max())
    return out + outside_notes(result.system, lo, hi, "the response")


def operating_frequencies(drives: Sequence[Drive]) -> list[float]:
    """The excitations' operating frequencies [Hz], ascending, each once."""
    return sorted({d.frequency_hz for d in drives if d.frequency_hz is not None})


def undamped_warnings(
    result: ModalResult, damping: Any, modal_damping: np.ndarray, kstar: np.ndarray
) -> tuple[bool, list[str]]:
    """Whether every mode is damped, and the warning about those that are not.

    A mode is undamped when no damping term touches it: its row of the modal
    damping matrix ``Phi^T C Phi`` is zero and its modal stiffness ``kstar``
    is real (with stiffness tables, its loss factor at its frequency is 0
    too).
    """
    modes = result.modes
    undamped = [
        j
        for j in range(6)
        if not modes.rigid[j]
        and not damping.eta
        and not np.any(modal_damping[j])
        and not kstar[j].imag
    ]
    if undamped and len(undamped) == int(np.sum(~modes.rigid)):
        return False, [
            "no damping given: the response at a natural frequency is unbounded "
            "and reported as inf"
        ]
    if undamped:
        names = ", ".join(f"{j + 1} ({modes.labels[j]})" for j in undamped)
        return False, [
            f"no damping acts on mode{'s' if len(undamped) > 1 else ''} {names}: "
            "the response at a natural frequency is unbounded and reported as inf"
        ]
    return True, []
