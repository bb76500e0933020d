"""Harmonic sweep of a design: the library call behind ``eli-vib sweep``.

Turns excitations (forces, torques, floor motions) into the generalised load
and floor displacement at each frequency, evaluates the shared response model
(:mod:`eli_vib.physics.frf`) over the grid, and collects point motions,
transmissibility and refined resonance peaks.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from eli_vib.analysis import elastomer
from eli_vib.analysis.modal import ModalResult, analyse
from eli_vib.analysis.operating import (
    OperatingResult,
    PointMotion,
    SupportResponse,
    _Lazy,
    operating,
    operating_frequencies,
    undamped_warnings,
)
from eli_vib.design import Design, Drive, Grid
from eli_vib.physics.arrays import safe_mul
from eli_vib.physics.frf import ResponseModel, response_model
from eli_vib.physics.peaks import Peak, find_peaks, frequency_grid
from eli_vib.physics.rigid_body import (
    ground_displacement,
    point_displacement,
)
from eli_vib.physics.unbalance import harmonic_load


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


def _model(design: Design, result: ModalResult) -> tuple[ModalResult, ResponseModel]:
    """The modal result and the response model a harmonic response uses."""
    if design.system.dynamic:
        # elastomer mounts: the modes at their own frequencies, and the
        # direct complex solve at each frequency (static stiffness at 0 Hz)
        result = elastomer.ensure(result)
        return result, elastomer.response_model(result)
    return result, result.response_model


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
    damped, undamped_notes = undamped_warnings(
        result, damping, model.damping, model.kstar
    )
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
