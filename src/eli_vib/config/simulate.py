"""Inputs of ``eli-vib simulate``: ground records, pulses, initial conditions, grid.

The command-line options are turned into arrays for
:func:`eli_vib.analysis.simulate.simulate`: ground acceleration per axis on
one uniform grid (records with different steps are resampled, and ``note``
says so), a load history from a pulse, initial displacement and velocity.
Every problem is a :class:`~eli_vib.errors.UsageError` or a positioned
:class:`~eli_vib.errors.InputError`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from eli_vib import DOF_NAMES
from eli_vib.config.bounds import MAX_AMPLITUDE, MAX_RECORD_SCALE
from eli_vib.config.records import read_record
from eli_vib.design import Design, GroundRecord, Pulse, SimulateSpec
from eli_vib.errors import InputError, UsageError
from eli_vib.physics.rigid_body import force_at_point

Note = Callable[[str], None]

PULSES = ("half-sine", "rectangular", "triangular")
"""Shapes of ``--pulse``."""
MAX_STEPS = 20_000_000
"""Most time steps of one run (the histories of 6 DOF alone are 1 GB)."""
FREE_PERIODS = 5
"""Default duration: the record (or pulse) plus this many periods of the
slowest mode."""
STEPS_PER_PERIOD = 20
"""Default step without a record: this many per period of the fastest mode
(and per pulse duration)."""


@dataclass(frozen=True)
class SimulateInput:
    """Arrays for :func:`eli_vib.analysis.simulate.simulate`."""

    dt_s: float
    n_steps: int
    ground: dict[str | int, np.ndarray] = field(default_factory=dict)
    """Floor acceleration per DOF name [m/s^2], sampled at ``dt_s``."""
    load: np.ndarray | None = None
    """Generalised load at the CM, shape (n, 6) [N, N m]."""
    x0: np.ndarray | None = None
    v0: np.ndarray | None = None
    records: tuple[str, ...] = ()
    """Names of the records used (for the report)."""


def parse_dof_values(values: Sequence[str], option: str) -> np.ndarray | None:
    """``--initial Z=0.01 --initial phi_x=1e-3``: a (6,) vector, or None."""
    if not values:
        return None
    out = np.zeros(6)
    for text in values:
        name, sep, number = text.partition("=")
        if not sep or name.strip() not in DOF_NAMES:
            raise UsageError(
                f"{option} {text}: write DOF=VALUE with a DOF of {', '.join(DOF_NAMES)}"
            )
        try:
            value = float(number)
        except ValueError:
            value = math.nan
        if not (math.isfinite(value) and abs(value) <= MAX_AMPLITUDE):
            raise UsageError(
                f"{option} {text}: the value must be finite and at most "
                f"{MAX_AMPLITUDE:g} in size"
            )
        out[DOF_NAMES.index(name.strip())] = value
    return out


def pulse_history(
    kind: str, amplitude: float, duration_s: float, t: np.ndarray
) -> np.ndarray:
    """A pulse of ``amplitude`` lasting ``duration_s``, sampled at ``t`` [s]."""
    s = t / duration_s
    inside = (s >= 0) & (s <= 1)
    if kind == "half-sine":
        shape = np.sin(np.pi * np.clip(s, 0.0, 1.0))
    elif kind == "rectangular":
        shape = np.ones_like(s)
    else:  # triangular: up to the peak at half the duration, then down
        shape = 1.0 - np.abs(2.0 * np.clip(s, 0.0, 1.0) - 1.0)
    return np.where(inside, amplitude * shape, 0.0)


def from_flags(
    design: Design,
    *,
    grounds: Sequence[str] = (),
    axes: Sequence[str] = (),
    scales: Sequence[float] = (),
    units: str | None = None,
    pulse: str | None = None,
    force: str | None = None,
    at: str | None = None,
    amplitude: float = 1.0,
    pulse_duration_s: float | None = None,
    initial: Sequence[str] = (),
    initial_velocity: Sequence[str] = (),
    duration_s: float | None = None,
    dt_s: float | None = None,
) -> SimulateSpec:
    """Check the command-line options and gather them into a spec.

    Lay it over the platform file's with :meth:`SimulateSpec.over`.
    """
    if len(axes) > len(grounds) or len(scales) > len(grounds):
        raise UsageError(
            "give --ground-axis and --scale after the --ground they go with"
        )
    if (pulse is None) != (force is None):
        raise UsageError("--pulse and --force go together")
    if pulse is not None and pulse_duration_s is None:
        raise UsageError("--pulse needs --pulse-duration (seconds)")
    if at is not None and force is None:
        raise UsageError("--at goes with --force")
    if at is not None and force is not None and force.startswith("M"):
        raise UsageError(f"--at: a torque ({force}) has no point")
    for name, value in (
        ("--duration", duration_s),
        ("--dt", dt_s),
        ("--pulse-duration", pulse_duration_s),
    ):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise UsageError(
                f"{name} must be a positive number of seconds (got {value:g})"
            )
    if not (math.isfinite(amplitude) and abs(amplitude) <= MAX_AMPLITUDE):
        raise UsageError(f"--amplitude must be finite and at most {MAX_AMPLITUDE:g}")
    ground = []
    for i, path in enumerate(grounds):
        scale = scales[i] if i < len(scales) else 1.0
        if not (math.isfinite(scale) and abs(scale) <= MAX_RECORD_SCALE):
            raise UsageError(
                f"--scale {scale!r}: a record's factor must be finite and at most "
                f"{MAX_RECORD_SCALE:g} in size (as the file's scale)"
            )
        ground.append(
            GroundRecord(path, axes[i] if i < len(axes) else "X", scale, units)
        )
    if len({g.axis for g in ground}) != len(ground):
        raise UsageError("each --ground-axis may be given once")
    load = None
    if pulse is not None and force is not None:
        assert pulse_duration_s is not None
        r = None if at is None else _point(design, at)
        load = Pulse(pulse, force, amplitude, pulse_duration_s, r)
    return SimulateSpec(
        ground=tuple(ground),
        pulse=load,
        x0=parse_dof_values(initial, "--initial"),
        v0=parse_dof_values(initial_velocity, "--initial-velocity"),
        duration_s=duration_s,
        dt_s=dt_s,
    )


def build(
    design: Design,
    natural_hz: np.ndarray,
    spec: SimulateSpec,
    note: Note = lambda _: None,
) -> SimulateInput:
    """Read the records of ``spec`` and turn it into the arrays of a run."""
    for g in spec.ground:
        where = spec.origin.get(f"record:{g.file}")
        if where and not Path(g.file).is_file():  # say where the file names it
            raise InputError([f"{where}: no such record file: {g.file}"])
    records = [
        (read_record(g.file, units=g.units), g.axis, g.scale) for g in spec.ground
    ]
    pulse = spec.pulse
    if not records and pulse is None and spec.x0 is None and spec.v0 is None:
        raise UsageError(
            "nothing moves the platform: give --ground RECORD, --pulse with "
            "--force, or --initial / --initial-velocity (or a simulate: "
            "section in the platform file)"
        )
    live = natural_hz[natural_hz > 0]
    slowest = float(live.min()) if live.size else 1.0
    fastest = float(live.max()) if live.size else 1.0
    dt_s = spec.dt_s
    if dt_s is None:
        steps = {r.dt_s for r, _, _ in records}
        dt_s = min(steps) if steps else 1.0 / (STEPS_PER_PERIOD * fastest)
        if pulse is not None and not steps:  # resolve the pulse too
            dt_s = min(dt_s, pulse.duration_s / STEPS_PER_PERIOD)
        if len(steps) > 1:
            note(
                f"note: the records have different time steps "
                f"({', '.join(f'{s:g}' for s in sorted(steps))} s): all are "
                f"resampled onto {dt_s:g} s"
            )
    else:
        for rec, _, _ in records:
            if not math.isclose(rec.dt_s, dt_s, rel_tol=1e-9):
                note(
                    f"note: {rec.name} (step {rec.dt_s:g} s) is resampled onto "
                    f"the time step dt = {dt_s:g} s (linear interpolation)"
                )
    length = max((r.duration_s for r, _, _ in records), default=0.0)
    if pulse is not None:
        length = max(length, pulse.duration_s)
    duration_s = spec.duration_s
    if duration_s is None:
        duration_s = length + FREE_PERIODS / slowest
    count = duration_s / dt_s - 1e-9  # (a float: 1e300 steps has 300 digits)
    if not 1 <= math.ceil(min(count, 2.0 * MAX_STEPS)) <= MAX_STEPS:
        message = (
            f"{duration_s:g} s at {dt_s:g} s is {count:.3g} steps (1 to "
            f"{MAX_STEPS:,}): give a larger --dt or a shorter --duration"
        )
        where = spec.origin.get("dt_s") or spec.origin.get("duration_s")
        if where:  # a value of the platform file: say where it is
            raise InputError([f"{where}: {message.replace('--', '')}"])
        raise UsageError(message)
    n_steps = math.ceil(count)
    t = np.arange(n_steps + 1) * dt_s
    ground: dict[str | int, np.ndarray] = {}
    for rec, axis, scale in records:
        a = scale * rec.acceleration_m_s2
        if rec.dt_s != dt_s:
            a = np.interp(t, rec.time_s, a, right=0.0)
        else:
            a = a[: n_steps + 1]
        ground[axis] = a
    load = None
    if pulse is not None:
        history = pulse_history(pulse.shape, pulse.amplitude, pulse.duration_s, t)
        vec: np.ndarray = np.zeros(6)
        if pulse.force.startswith("F"):
            r = np.zeros(3) if pulse.r is None else pulse.r
            f3 = np.zeros(3)
            f3["xyz".index(pulse.force[1])] = 1.0
            vec = np.asarray(force_at_point(r, f3).real, dtype=float)
        else:
            vec[3 + "xyz".index(pulse.force[1])] = 1.0
        load = history[:, None] * vec[None, :]
    return SimulateInput(
        dt_s=float(dt_s),
        n_steps=n_steps,
        ground=ground,
        load=load,
        x0=spec.x0,
        v0=spec.v0,
        records=tuple(r.name for r, _, _ in records),
    )


def _point(design: Design, value: str) -> np.ndarray:
    points = design.system.points
    if value in points:
        return points[value]
    parts = value.split(",")
    try:
        r = np.array([float(p) for p in parts])
    except ValueError:
        r = np.zeros(0)
    if r.shape == (3,) and np.all(np.isfinite(r)):
        return r
    known = ", ".join(points) or "none defined"
    raise UsageError(
        f"--at {value}: not a point name or x,y,z in metres (points: {known})"
    )
