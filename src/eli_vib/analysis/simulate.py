"""Time-domain simulation of a design: the library call behind ``eli-vib simulate``.

Builds the time-domain model of the platform (its modes, support dampers and
modal damping ratios; :mod:`eli_vib.physics.transient`) and runs it under
initial conditions, floor acceleration records and load histories sampled at
one time step, with the warnings a user needs to read the result.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from eli_vib.analysis import elastomer as ae
from eli_vib.analysis.loads import (
    LoadCase,
    history_case,
    loads_payload,
    symmetric_case,
)
from eli_vib.analysis.modal import ModalResult, analyse
from eli_vib.design import Design
from eli_vib.physics import air, transient
from eli_vib.physics.transient import TransientModel, TransientResult, transient_model

SAMPLES_PER_PERIOD = 10
"""Fewest samples per period of the highest mode before a warning."""


@dataclass(frozen=True)
class SimulationResult:
    """Response of a platform in time, with what a report needs beside it."""

    response: TransientResult
    """Histories (optional), peaks and RMS values; see ``TransientResult``."""
    natural_hz: np.ndarray
    """Undamped natural frequencies [Hz] (0 for free modes)."""
    classical: bool
    """Whether damping leaves the modes uncoupled (else complex modes)."""
    warnings: list[str] = field(default_factory=list)
    static_load: np.ndarray | None = None
    """Static load of each support along its own axes (n_supports, 3) [N]
    (``ModalResult.reactions``; None without static equilibrium)."""
    air_change: np.ndarray | None = None
    """A platform with air springs or elastomer mounts: the history of each
    support's load change (n_samples, n_supports, 3) [N] from the body's
    motion (an air spring's force follows its valve's shared pressure, a
    mount's each mode's stiffness at its own frequency)."""
    air: bool = False
    """The platform has air springs or elastomer mounts (its support forces
    need the body's motion: only with the history)."""

    def load_case(self) -> LoadCase | None:
        """The dynamic change of the support loads, ``simulate``.

        The support force of the run is positive in tension (the body pulls
        the support), a load positive in compression: the change of the load
        is minus the force. With the history kept its extremes are those of
        the samples; without, the bound ``+-peak`` (``bound``). With air
        springs, only from the history (None without it).
        """
        force = self.response.support_force
        if self.air_change is not None:
            return history_case("simulate", self.air_change)
        if force is None or self.air:
            return None
        if force.history is not None:
            return history_case("simulate", -np.asarray(force.history))
        if force.high is not None and force.low is not None:
            # the signed extremes of the samples, kept without the history:
            # the load change is minus the force
            extremes = np.stack([-np.asarray(force.high), -np.asarray(force.low)])
            return history_case("simulate", extremes)
        return symmetric_case("simulate", np.asarray(force.peak))

    @property
    def support_loads(self) -> dict[str, dict[str, float | str]]:
        """Per support along own z: ``static``, ``min``, ``max`` total load [N]."""
        case = self.load_case()
        if self.air and case is None:  # their forces need the history
            return {}
        return loads_payload(
            self.response.support_names,
            self.static_load,
            [] if case is None else [case],
        )


def model_of(design: Design, modal_result: ModalResult | None = None) -> TransientModel:
    """The time-domain model of a design (support dampers plus modal damping).

    Parameters
    ----------
    design : Design
        Platform and damping.
    modal_result : ModalResult, optional
        The design's modal analysis, if already done.
    progress : callable, optional
        Called with (samples done, total) as the run goes.

    Returns
    -------
    TransientModel

    Raises
    ------
    ValueError
        For a structural loss factor (``damping: loss_factor``), which has no
        time-domain meaning: the message says to give a damping ratio.
    """
    result = modal_result or analyse(design.system, design.damping)
    k, c = result.stiffness_matrix, result.damping_matrix
    constraints = result.constraints
    if design.system.dynamic:  # elastomer mounts: each mode at its own frequency
        k, c = ae.equivalent_matrices(ae.ensure(result))
        # the supports' rows sum their static stiffness: K_eq's eigenvalues
        # are its own (free directions from the stiffness)
        constraints = None
    return transient_model(
        result.mass_matrix,
        k,
        c,
        zeta=design.damping.zeta,
        eta=design.damping.eta,
        constraints=constraints,
    )


def simulate(
    design: Design,
    dt: float,
    n_steps: int | None = None,
    *,
    ground_acceleration: ArrayLike | Mapping[str | int, ArrayLike] | None = None,
    load: ArrayLike | Mapping[str | int, ArrayLike] | None = None,
    x0: ArrayLike | None = None,
    v0: ArrayLike | None = None,
    history: bool = True,
    model: TransientModel | None = None,
    modal_result: ModalResult | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> SimulationResult:
    """Simulate a design in time (see :func:`eli_vib.physics.transient.simulate`).

    Every named point of the design and every support is reported.

    Parameters
    ----------
    design : Design
        Platform and damping (a loss factor is refused).
    dt : float
        Time step of the inputs and outputs [s].
    n_steps : int, optional
        Number of steps; default from the longest input history.
    ground_acceleration : array_like or mapping, optional
        Floor acceleration about the CM, shape (n, 3) [m/s^2] or (n, 6)
        [m/s^2, rad/s^2], or a mapping from DOF name to 1-D histories.
    load : array_like or mapping, optional
        Generalised load at the CM [N, N m], shape (n, 6) or a mapping.
    x0, v0 : array_like, shape (6,), optional
        Initial displacement [m, rad] and velocity [m/s, rad/s] about static
        equilibrium.
    history : bool
        Keep every sample (True) or only peaks and RMS values (False).
    model : TransientModel, optional
        The design's time-domain model (:func:`model_of`), to reuse it over
        several runs.
    modal_result : ModalResult, optional
        The design's modal analysis, if already done.

    Returns
    -------
    SimulationResult

    Raises
    ------
    ValueError
        For a loss factor, and for the bad inputs that the physics refuses
        (time step, lengths, shapes, non-finite samples).
    """
    result = modal_result or analyse(design.system, design.damping)
    mdl = model or model_of(design, result)
    response = transient.simulate(
        mdl,
        dt,
        n_steps,
        x0=x0,
        v0=v0,
        ground_acceleration=ground_acceleration,
        load=load,
        points=design.system.points,
        supports=design.system,
        history=history,
        progress=progress,
    )
    modes = result.modes
    warnings = list(design.warnings)
    warnings += _step_warnings(mdl, modes.labels, float(dt))
    free = np.flatnonzero(mdl.rigid)
    if free.size:
        names = ", ".join(f"{j + 1} ({modes.labels[j]})" for j in free)
        warnings.append(
            f"the supports leave mode{'s' if free.size > 1 else ''} {names} free: "
            "a load or floor acceleration along a free direction moves the body "
            "away from the floor without bound"
        )
    undamped = [
        j
        for j in range(mdl.omega_n.size)
        if not mdl.rigid[j] and not np.any(mdl.damping[j])
    ]
    if undamped:
        names = ", ".join(f"{j + 1} ({modes.labels[j]})" for j in undamped)
        warnings.append(
            f"no damping acts on mode{'s' if len(undamped) > 1 else ''} {names}: "
            "its vibration never decays"
        )
    system = design.system
    # an air spring's force follows its valve's pressure in the run's own
    # support forces (physics.transient_output); a mount's stiffness at each
    # mode's frequency only in the load change from the body's motion
    coupled = bool(system.dynamic)
    if system.dynamic:
        warnings.append(ae.MODAL_APPROXIMATION_NOTE)
    if coupled and response.displacement.history is None:
        warnings.append(
            "the total support loads of a platform on elastomer mounts need "
            "the history (--history): not reported"
        )
    return SimulationResult(
        response=response,
        natural_hz=mdl.omega_n / (2.0 * np.pi),
        classical=mdl.classical,
        warnings=warnings,
        static_load=None if result.reactions is None else np.array(result.reactions),
        air_change=_load_change(result, response) if coupled else None,
        air=coupled,
    )


def _load_change(result: ModalResult, response: TransientResult) -> np.ndarray | None:
    """Load change history of every support from the body's motion (n, n_s, 3).

    ``-(F x + c R v)``: the force rows ``F`` of the supports on the relative
    displacement (an air spring's own z row its valve's shared pressure,
    :func:`eli_vib.physics.air.force_rows`; with elastomer mounts the rows
    that give each mode's shape its forces at its own frequency,
    ``F = (F_static S + T) S^-1``, ``S`` the shapes and ``T`` what the tables
    add, :func:`eli_vib.analysis.elastomer.table_force_rows`), the dampers on
    the relative velocity (the mounts' loss, viscous in the time model, is
    left out of the support force).
    """
    x, v = response.displacement.history, response.velocity.history
    if x is None or v is None:
        return None
    system = result.system
    rows = air.axis_rows(system.positions, system.rotations).reshape(-1, 6)
    f_rows = system.k.reshape(-1)[:, None] * rows
    if system.air is not None:
        f_rows = air.force_rows(system).reshape(-1, 6)
    if system.dynamic:
        modal = ae.ensure(result)
        shapes = modal.modes.shapes
        with_tables = f_rows @ shapes + ae.table_force_rows(modal).T
        f_rows = np.linalg.solve(shapes.T, with_tables.T).T
    force = np.asarray(x) @ f_rows.T + (np.asarray(v) @ rows.T) * system.c.reshape(-1)
    return -force.reshape(len(force), -1, 3)


def _step_warnings(
    model: TransientModel, labels: tuple[str, ...], dt: float
) -> list[str]:
    """A time step too coarse to see the highest mode's peaks."""
    if not np.any(model.omega_n > 0):
        return []
    j = int(np.argmax(model.omega_n))
    f_hz = float(model.omega_n[j] / (2.0 * np.pi))
    per_period = 1.0 / (f_hz * dt)
    if per_period >= SAMPLES_PER_PERIOD:
        return []
    # a sinusoid read at N points per period is up to 1 - cos(pi / N) low
    low = (
        f"up to {100 * (1 - math.cos(math.pi / per_period)):.2g} % low"
        if per_period >= 2
        else "low by any amount"
    )
    return [
        f"dt = {dt:.4g} s gives {per_period:.3g} samples per period of mode "
        f"{j + 1} ({labels[j]}, {f_hz:.4g} Hz): the response is exact at the "
        "samples for inputs linear between them, but peaks between samples are "
        f"missed (that mode's peaks {low}); use dt <= "
        f"{1.0 / (SAMPLES_PER_PERIOD * f_hz):.3g} s"
    ]
