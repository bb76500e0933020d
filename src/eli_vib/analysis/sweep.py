"""Harmonic sweep of a design: the library call behind ``eli-vib sweep``.

Turns excitations (forces, torques, floor motions) into the generalised load
and floor displacement at each frequency, evaluates the shared response model
(:mod:`eli_vib.physics.frf`) over the grid, and collects point motions,
transmissibility and refined resonance peaks.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from eli_vib.analysis import elastomer
from eli_vib.analysis.modal import ModalResult, analyse
from eli_vib.design import Design, Drive, Grid
from eli_vib.physics.arrays import safe_mul
from eli_vib.physics.elastomer import (
    force_amplitude_rows,
    support_stiffness,
    table_axes,
)
from eli_vib.physics.frf import ResponseModel, response_model
from eli_vib.physics.peaks import Peak, find_peaks, frequency_grid
from eli_vib.physics.rigid_body import (
    ground_displacement,
    point_displacement,
    point_motion,
    support_force,
    support_stroke_rows,
)
from eli_vib.physics.unbalance import harmonic_load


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


@dataclass(frozen=True)
class SweepResult:
    """Response of a platform over a frequency grid."""

    frequency_hz: np.ndarray
    response: np.ndarray
    """Complex displacement amplitude of the six DOF (n_freq, 6) [m, rad]."""
    transmissibility: np.ndarray | None
    """Response over the floor input (single floor drive only), (n_freq, 6)."""
    points: dict[str, PointMotion]
    """Per point: displacement, velocity, acceleration (n_freq, 3) complex."""
    point_transmissibility: Mapping[str, np.ndarray]
    """Per point: displacement over the floor displacement (n_freq, 3)."""
    peaks: list[Peak]
    natural_hz: np.ndarray
    drives: list[Drive]
    damped: bool
    log: bool = True
    """Whether the grid is logarithmic."""
    warnings: list[str] = field(default_factory=list)
    supports: SupportResponse | None = None
    """Per support: ``deformation`` (stroke) and ``force`` into the floor along
    its own axes, (n_freq, 3) complex [m], [N]; computed on use."""
    operating: OperatingResult | None = None
    """The response at the excitations' operating frequencies, if they give
    any (``Drive.frequency_hz``)."""

    @property
    def speed_rpm(self) -> np.ndarray | None:
        """The shaft speed of each frequency [rev/min] of a run-up (an unbalance)."""
        if any(d.unbalance for d in self.drives):
            return self.frequency_hz * 60.0
        return None


@dataclass(frozen=True)
class OperatingResult:
    """The response at a few operating frequencies (``sweep --at-hz``)."""

    frequency_hz: np.ndarray
    """The frequencies [Hz], in the order given, shape (n,)."""
    response: np.ndarray
    """Complex displacement amplitude of the six DOF (n, 6) [m, rad]."""
    points: dict[str, PointMotion]
    """Per point: displacement, velocity, acceleration (n, 3) complex."""
    supports: SupportResponse
    """Per support: stroke and force into the floor (n, 3) complex."""
    drives: list[Drive]
    natural_hz: np.ndarray
    warnings: list[str] = field(default_factory=list)
    from_rpm: bool = False
    """Whether the frequencies were given as shaft speeds (``--at-rpm``)."""

    @property
    def speed_rpm(self) -> np.ndarray | None:
        """The shaft speeds [rev/min], for speeds given or an unbalance."""
        if self.from_rpm or any(d.unbalance for d in self.drives):
            return self.frequency_hz * 60.0
        return None


def _model(design: Design, result: ModalResult) -> tuple[ModalResult, ResponseModel]:
    """The modal result and the response model a harmonic response uses."""
    if design.system.dynamic:
        # elastomer mounts: the modes at their own frequencies, and the
        # direct complex solve at each frequency (static stiffness at 0 Hz)
        result = elastomer.ensure(result)
        return result, elastomer.response_model(result)
    return result, result.response_model


def operating(
    design: Design,
    drives: Sequence[Drive],
    frequency_hz: Sequence[float] | np.ndarray,
    modal_result: ModalResult | None = None,
    *,
    from_rpm: bool = False,
) -> OperatingResult:
    """The harmonic response at the given frequencies only.

    One complex solve per frequency (``(K* - omega^2 M + i omega C) Q = F +
    floor terms``, :mod:`eli_vib.physics.frf`): no grid, no peak search.
    An unbalance's force is ``U omega^2`` at each frequency.
    """
    result, model = _model(
        design, modal_result or analyse(design.system, design.damping)
    )
    f_hz = np.asarray(frequency_hz, dtype=float)
    omega = 2 * np.pi * f_hz
    floor = ground_displacement(drives, omega)
    q = np.asarray(
        model.response(omega, harmonic_load(drives, omega), floor), dtype=complex
    ).reshape(-1, 6)
    relative = q if floor is None else q - floor
    system = design.system
    eta = float(design.damping.eta or 0.0)
    notes = _undamped_warnings(result, design.damping, model)[1]
    if system.dynamic:
        notes += elastomer.table_notes(result, f_hz, "the response")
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


def operating_frequencies(drives: Sequence[Drive]) -> list[float]:
    """The excitations' operating frequencies [Hz], ascending, each once."""
    return sorted({d.frequency_hz for d in drives if d.frequency_hz is not None})


def _undamped_warnings(
    result: ModalResult, damping: Any, model: ResponseModel
) -> tuple[bool, list[str]]:
    """Whether every mode is damped, and the warning about those that are not.

    A mode is undamped when no damping term touches it (modal coordinates;
    with stiffness tables, its loss factor at its frequency is 0 too).
    """
    modes = result.modes
    undamped = [
        j
        for j in range(6)
        if not modes.rigid[j]
        and not damping.eta
        and not np.any(model.damping[j])
        and not model.kstar[j].imag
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


def _floor_peaks(
    f_hz: np.ndarray,
    trans: np.ndarray,
    transmissibility: Any,
    base: Drive,
    result: ModalResult,
) -> list[Peak]:
    """Peaks of one floor input: those of the transmissibility, scaled by the floor.

    Their amplification is the transmissibility.
    """
    modes = result.modes
    t_peaks = find_peaks(
        f_hz,
        trans,
        transmissibility,
        modes.frequency_hz,
        shapes=modes.shapes,
        rigid=modes.rigid,
    )
    w_peak = 2 * np.pi * np.array([p.frequency_hz for p in t_peaks])
    g_peak = ground_displacement([base], w_peak)
    assert g_peak is not None
    at_peak = np.abs(g_peak[:, base.index])
    return [
        replace(
            p,
            amplitude=p.amplitude * float(at_peak[i]),
            static_amplitude=None,
            transmissibility=p.amplitude,
        )
        for i, p in enumerate(t_peaks)
    ]


def sweep(
    design: Design,
    drives: Sequence[Drive],
    grid: Grid,
    modal_result: ModalResult | None = None,
) -> SweepResult:
    """Sweep the harmonic response of a design.

    Parameters
    ----------
    design : Design
        Platform and damping.
    drives : sequence of Drive
        Excitations, all at the swept frequency.
    grid : Grid
        Frequency grid.
    modal_result : ModalResult, optional
        The design's modal analysis, if already done (its response model is
        reused).

    Returns
    -------
    SweepResult
    """
    result, model = _model(
        design, modal_result or analyse(design.system, design.damping)
    )
    tables = bool(design.system.dynamic)
    modes = result.modes
    damping = design.damping
    natural_hz = modes.frequency_hz
    f_hz = frequency_grid(
        grid.f_from_hz, grid.f_to_hz, grid.points, grid.log, natural_hz[~modes.rigid]
    )
    omega = 2 * np.pi * f_hz
    has_load = harmonic_load(drives, omega[:1]) is not None

    # The static reference of a peak's amplification is K^-1 f: a structural
    # loss factor describes harmonic motion and is left out at 0 Hz.
    static_model = (
        response_model(
            result.mass_matrix,
            result.stiffness_matrix,
            result.damping_matrix,
            zeta=damping.zeta,
        )
        if damping.eta and not tables
        else model
    )

    def solve(fq: Any, these: Sequence[Drive], loaded: bool) -> np.ndarray:
        w = 2 * np.pi * np.atleast_1d(np.asarray(fq, dtype=float))
        mdl = static_model if np.ndim(fq) == 0 and float(fq) == 0.0 else model
        f_load = harmonic_load(these, w) if loaded else None
        out = mdl.response(w, f_load, ground_displacement(these, w))
        return out[0] if np.ndim(fq) == 0 else out

    def evaluate(fq: Any) -> np.ndarray:
        return solve(fq, drives, has_load)

    base = [d for d in drives if d.kind == "base"]
    single_floor = len(base) == 1 and not has_load
    if single_floor:
        # One floor input: the response is the transmissibility (response to
        # a unit floor displacement) times the floor displacement, so the
        # response model is evaluated once.
        unit = [replace(base[0], amplitude=1.0 + 0j, base_input="displacement")]

        def transmissibility(fq: Any) -> np.ndarray:
            return solve(fq, unit, False)

        trans = np.asarray(transmissibility(f_hz), dtype=complex)
        floor = ground_displacement(base, omega)
        assert floor is not None
        q = safe_mul(trans, floor[:, base[0].index][:, None])
    else:
        trans = None
        q = np.asarray(evaluate(f_hz), dtype=complex)
    damped, undamped_notes = _undamped_warnings(result, damping, model)
    system = design.system
    floor = ground_displacement(drives, omega)
    relative = q if floor is None else q - floor
    eta = float(damping.eta or 0.0)

    supports = SupportResponse(relative, system, omega, eta)
    point_trans: Mapping[str, np.ndarray] = {}
    motions = {name: PointMotion(q, r, omega) for name, r in system.points.items()}
    peaks: list[Peak]
    if trans is not None:
        point_trans = _Lazy(
            {name: (trans, r) for name, r in system.points.items()},
            lambda qr: point_displacement(*qr),
        )
        peaks = _floor_peaks(f_hz, trans, transmissibility, base[0], result)
    else:
        peaks = find_peaks(
            f_hz, q, evaluate, natural_hz, shapes=modes.shapes, rigid=modes.rigid
        )
    if tables:
        undamped_notes += elastomer.table_notes(result, f_hz, "the sweep")
    at = operating_frequencies(drives)
    return SweepResult(
        frequency_hz=f_hz,
        response=q,
        transmissibility=trans,
        points=motions,
        supports=supports,
        point_transmissibility=point_trans,
        peaks=peaks,
        natural_hz=natural_hz,
        drives=list(drives),
        damped=damped,
        log=grid.log,
        warnings=[*design.warnings, *undamped_notes],
        operating=operating(design, drives, at, result) if at else None,
    )
