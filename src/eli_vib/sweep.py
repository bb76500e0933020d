"""Harmonic sweep of a platform: the library call behind ``eli-vib sweep``.

Turns excitations (forces, torques, floor motions) into the generalised load
and floor displacement at each frequency, evaluates the response with
:mod:`eli_vib.response`, and collects point motions, transmissibility and
refined resonance peaks.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from eli_vib import DOF_NAMES
from eli_vib.errors import FieldError
from eli_vib.system import System

AXES = ("x", "y", "z")


@dataclass(frozen=True)
class Drive:
    """One solver-ready excitation.

    Attributes
    ----------
    kind : str
        ``force`` [N], ``torque`` [N m] or ``base`` (floor motion).
    index : int
        Axis 0-2 of a force or torque; DOF 0-5 of a floor motion.
    amplitude : complex
        Complex amplitude (phase included) in SI.
    r : ndarray or None
        Point of a force, from the CM [m]; None for the CM.
    base_input : str
        ``displacement``, ``velocity`` or ``acceleration`` (floor motion).
    label : str
        Short description for reports (``Fz at pump``).
    """

    kind: str
    index: int
    amplitude: complex
    r: np.ndarray | None = None
    base_input: str = "displacement"
    label: str = ""

    def describe(self) -> dict[str, Any]:
        """JSON-friendly description."""
        out: dict[str, Any] = {
            "kind": self.kind,
            "direction": (
                DOF_NAMES[self.index]
                if self.kind == "base"
                else ("F" if self.kind == "force" else "M") + AXES[self.index]
            ),
            "amplitude": abs(self.amplitude),
            "phase_deg": float(np.degrees(np.angle(self.amplitude))),
            "label": self.label,
        }
        if self.kind == "base":
            out["base_input"] = self.base_input
        if self.r is not None:
            out["point"] = [float(v) for v in self.r]
        return out


def unit_phasor(phase_deg: float) -> complex:
    """``exp(i phase)``, exact at multiples of 90 degrees (so 0 and 180 cancel)."""
    quarter, rest = divmod(float(phase_deg), 90.0)
    if rest == 0.0:
        return (1 + 0j, 1j, -1 + 0j, -1j)[int(quarter) % 4]
    return complex(np.exp(1j * np.radians(phase_deg)))


def make_drive(
    kind: str,
    index: int,
    amplitude: float = 1.0,
    phase_deg: float = 0.0,
    *,
    r: np.ndarray | None = None,
    point_name: str | None = None,
    base_input: str = "displacement",
) -> Drive:
    """Build a :class:`Drive` with its label."""
    if kind == "base":
        name = DOF_NAMES[index]
        label = f"floor {name} {base_input}"
    else:
        name = ("F" if kind == "force" else "M") + AXES[index]
        where = point_name or (
            None if r is None else "[" + ", ".join(f"{v:g}" for v in r) + "]"
        )
        label = name + (f" at {where}" if where else " at the CM")
    amp = amplitude * unit_phasor(phase_deg)
    return Drive(kind, index, amp, r, base_input, label)


def drives_from_excitations(
    excitations: Sequence[Any], points: dict[str, np.ndarray], base: tuple = ()
) -> list[Drive]:
    """Drives from validated ``Excitation`` models.

    Raises
    ------
    FieldError
        For a point name that is not among the platform's points.
    """
    drives = []
    for i, ex in enumerate(excitations):
        r = None
        name = None
        if isinstance(ex.point, str):
            if ex.point not in points:
                known = ", ".join(points) or "none defined"
                raise FieldError(
                    (*base, i, "point"),
                    f"unknown point '{ex.point}' (points: {known})",
                )
            r, name = points[ex.point], ex.point
        elif ex.point is not None:
            r = np.array(ex.point, dtype=float)
        index = DOF_NAMES.index(ex.direction) if ex.kind == "base" else ex.axis_index()
        drives.append(
            make_drive(
                ex.kind,
                index,
                ex.amplitude,
                ex.phase,
                r=r,
                point_name=name,
                base_input=ex.base_input,
            )
        )
    return drives


def load_vector(drives: Sequence[Drive]) -> np.ndarray:
    """Generalised load at the CM [N, N m] of the forces and torques."""
    from eli_vib.response import force_at_point

    f = np.zeros(6, dtype=complex)
    for d in drives:
        if d.kind == "force":
            vec = np.zeros(3, dtype=complex)
            vec[d.index] = d.amplitude
            f += force_at_point(np.zeros(3) if d.r is None else d.r, vec)
        elif d.kind == "torque":
            f[3 + d.index] += d.amplitude
    return f


def ground_displacement(
    drives: Sequence[Drive], omega: np.ndarray
) -> np.ndarray | None:
    """Floor displacement amplitude per frequency [m, rad], or None."""
    from eli_vib.response import base_input_to_displacement

    base = [d for d in drives if d.kind == "base"]
    if not base:
        return None
    total = np.zeros((np.size(omega), 6), dtype=complex)
    for d in base:
        vec = np.zeros(6, dtype=complex)
        vec[d.index] = d.amplitude
        total = total + base_input_to_displacement(vec, omega, d.base_input)
    return total


def _attribute_modes(peaks: list[dict[str, Any]], modes: Any) -> None:
    """Credit each peak to the nearest mode that moves its DOF.

    A mode with no component in a DOF (decoupled from it) cannot cause a peak
    of that DOF, however near its natural frequency is.
    """
    for p in peaks:
        d = DOF_NAMES.index(p["dof"])
        row = np.abs(modes.shapes[d])
        moving = [
            j
            for j in range(row.size)
            if not modes.rigid[j] and row[j] > 1e-9 * max(row.max(), 1e-300)
        ]
        if moving and p["frequency_hz"] > 0:
            f_n = modes.frequency_hz[moving]
            p["mode"] = (
                int(moving[int(np.argmin(np.abs(np.log(p["frequency_hz"] / f_n))))]) + 1
            )


def ratio(num: np.ndarray, den: np.ndarray) -> np.ndarray:
    """``num / den`` without NaN: inf/inf (floor velocity input at 0 Hz) is inf.

    0/0 is 0.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.asarray(num / den, dtype=complex)
    bad = np.isnan(out)
    if np.any(bad):
        big = np.abs(np.broadcast_to(num, out.shape)[bad]) > 0
        out[bad] = np.where(big, np.inf, 0.0)
    return out


@dataclass(frozen=True)
class SweepResult:
    """Response of a platform over a frequency grid."""

    frequency_hz: np.ndarray
    response: np.ndarray
    """Complex displacement amplitude of the six DOF (n_freq, 6) [m, rad]."""
    transmissibility: np.ndarray | None
    """Response over the floor input (single floor drive only), (n_freq, 6)."""
    points: dict[str, dict[str, np.ndarray]]
    """Per point: displacement, velocity, acceleration (n_freq, 3) complex."""
    point_transmissibility: dict[str, np.ndarray]
    """Per point: displacement over the floor displacement (n_freq, 3)."""
    peaks: list[dict[str, Any]]
    natural_hz: np.ndarray
    drives: list[Drive]
    damped: bool
    log: bool = True
    """Whether the grid is logarithmic."""
    warnings: list[str] = field(default_factory=list)


def run_sweep(
    system: System,
    drives: Sequence[Drive],
    f_from_hz: float,
    f_to_hz: float,
    points: int,
    log: bool,
    *,
    zeta: float | np.ndarray | None = None,
    eta: float | None = None,
) -> SweepResult:
    """Sweep the harmonic response of a platform.

    Parameters
    ----------
    system : System
        Platform.
    drives : sequence of Drive
        Excitations, all at the swept frequency.
    f_from_hz, f_to_hz : float
        Frequency range [Hz].
    points : int
        Grid points before the natural frequencies are inserted.
    log : bool
        Logarithmic grid.
    zeta, eta : optional
        Modal damping ratio (scalar or per mode) and structural loss factor.

    Returns
    -------
    SweepResult
    """
    from eli_vib.modal import solve_modes
    from eli_vib.response import (
        find_peaks,
        frequency_grid,
        point_motion,
        response_model,
    )
    from eli_vib.rigid_body import matrices

    m, k, c = matrices(system)
    modes = solve_modes(m, k)
    natural_hz = modes.frequency_hz
    model = response_model(m, k, c, zeta=zeta, eta=eta)
    f_hz = frequency_grid(f_from_hz, f_to_hz, points, log, natural_hz[~modes.rigid])
    omega = 2 * np.pi * f_hz
    load = load_vector(drives)
    has_load = bool(np.any(load))

    # The static reference of a peak's amplification is K^-1 f: a structural
    # loss factor describes harmonic motion and is left out at 0 Hz.
    static_model = response_model(m, k, c, zeta=zeta) if eta else model

    def solve(fq: Any, these: Sequence[Drive], f_load: np.ndarray | None) -> np.ndarray:
        w = 2 * np.pi * np.atleast_1d(np.asarray(fq, dtype=float))
        mdl = static_model if np.ndim(fq) == 0 and float(fq) == 0.0 else model
        out = mdl.response(w, f_load, ground_displacement(these, w))
        return out[0] if np.ndim(fq) == 0 else out

    def evaluate(fq: Any) -> np.ndarray:
        return solve(fq, drives, load if has_load else None)

    q = evaluate(f_hz)
    # A mode is undamped when no damping term touches it (modal coordinates).
    undamped = [
        j
        for j in range(6)
        if not modes.rigid[j] and not eta and not np.any(model.damping[j])
    ]
    damped = not undamped
    warnings = []
    if undamped and len(undamped) == int(np.sum(~modes.rigid)):
        warnings.append(
            "no damping given: the response at a natural frequency is unbounded "
            "and reported as inf"
        )
    elif undamped:
        names = ", ".join(f"{j + 1} ({modes.labels[j]})" for j in undamped)
        warnings.append(
            f"no damping acts on mode{'s' if len(undamped) > 1 else ''} {names}: "
            "the response at a natural frequency is unbounded and reported as inf"
        )
    base = [d for d in drives if d.kind == "base"]
    trans = None
    point_trans: dict[str, np.ndarray] = {}
    motions = {name: point_motion(q, r, omega) for name, r in system.points.items()}
    if len(base) == 1 and not has_load:
        # One floor input: the transmissibility is the response to a unit
        # floor displacement, whatever the input is given as; its peaks are
        # the resonances, and their amplification is the transmissibility.
        unit = [replace(base[0], amplitude=1.0 + 0j, base_input="displacement")]

        def transmissibility(fq: Any) -> np.ndarray:
            return solve(fq, unit, None)

        trans = transmissibility(f_hz)
        for name, r in system.points.items():
            point_trans[name] = point_motion(trans, r, omega)["displacement"]
        peaks = find_peaks(f_hz, trans, transmissibility, natural_hz)
        for p in peaks:
            w_peak = np.array([2 * np.pi * p["frequency_hz"]])
            g = ground_displacement(base, w_peak)
            assert g is not None
            p["transmissibility"] = p["amplitude"]
            p["amplitude"] = p["amplitude"] * float(np.abs(g[0, base[0].index]))
            p["static_amplitude"] = None
    else:
        peaks = find_peaks(f_hz, q, evaluate, natural_hz)
    _attribute_modes(peaks, modes)
    return SweepResult(
        frequency_hz=f_hz,
        response=q,
        transmissibility=trans,
        points=motions,
        point_transmissibility=point_trans,
        peaks=peaks,
        natural_hz=natural_hz,
        drives=list(drives),
        damped=damped,
        log=log,
        warnings=warnings,
    )
