"""``simulate``: the response of a platform in time."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from eli_vib.analysis import modal as modal_analysis  # called as .modal: patchable
from eli_vib.analysis.simulate import SimulationResult
from eli_vib.analysis.simulate import simulate as time_history
from eli_vib.api._common import (
    Guard,
    Note,
    Source,
    file_of,
    no_guard,
    parse_size,
    progress_bar,
    refuse_size,
    refuse_unstable,
    tell,
    warn,
)
from eli_vib.api._modal import load
from eli_vib.config.simulate import build, from_flags
from eli_vib.design import Design
from eli_vib.errors import UsageError
from eli_vib.report import figures
from eli_vib.report import simulate as report
from eli_vib.report.common import to_json

JSON_BYTES_PER_NUMBER = 34
"""Most bytes one number of a history takes in the JSON: eight spaces of
indentation, up to 23 characters (``-2.7627807968462703e-10``), comma and
newline (measured: 33 on the machine example, less where series are 0)."""
CSV_BYTES_PER_NUMBER = 17
"""Most bytes of one number in the CSV (``.10g``: sign, ten digits, exponent, comma)."""


@dataclass
class SimulateRun:
    """The result of :func:`simulate`."""

    design: Design
    """The platform."""
    result: SimulationResult
    """Peaks, their times and RMS (and histories when kept)."""
    inputs: tuple[str | None, ...]
    """The files read (an output must not replace them)."""
    ground: dict[str | int, np.ndarray] = field(default_factory=dict)
    """The floor acceleration of each record's DOF on the run's samples [m/s²]."""
    load: np.ndarray | None = None
    """A pulse's load at the CM (n_samples, 6) [N, N m]; None without one."""

    @property
    def source(self) -> str:
        """Where the design came from."""
        return self.design.source

    def to_json(self, history: bool = False) -> str:
        """The JSON document (with ``history``, every time history too)."""
        payload = report.simulate_payload(self.result, self.source, history=history)
        return to_json(payload)

    def to_csv(self) -> str:
        """One row per time step, one column per series (needs the histories)."""
        return report.simulate_csv(self.result)

    def iter_json(self, history: bool = False) -> Iterator[str]:
        """:meth:`to_json` in pieces, made as they are written (same bytes)."""
        return report.simulate_json(self.result, self.source, history=history)

    def iter_csv(self) -> Iterator[str]:
        """:meth:`to_csv` in pieces, made as they are written (same bytes)."""
        return report.simulate_csv_chunks(self.result)

    def to_table(self, color: bool | None = None) -> str:
        """The table of peaks, their times and RMS."""
        title = self.design.title
        return report.simulate_table(self.result, self.source, title, color=color)

    def figure(self, what: str = "dof") -> Any:
        """The time-history picture as a matplotlib Figure (see :meth:`plot`)."""
        from eli_vib.report.charts_response import simulate_figure  # deferred: drawing

        if self.result.response.displacement.history is None:
            raise UsageError("no histories to draw: simulate with history=True")
        title = f"{self.design.title}: " + (
            "relative motion" if what == "dof" else "support strokes and forces"
        )
        return simulate_figure(
            self.result,
            title,
            self.source,
            what=what,
            ground=self.ground,
            load=self.load,
        )

    def plot(self, path: str | Path, what: str = "dof") -> None:
        """Draw the input above the response to ``path`` (.png or .svg).

        ``what``: ``"dof"`` the body's relative displacement (translations and
        rotations on separate axes), ``"supports"`` each support's stroke and
        force; each series' peak marked (value and time, as the JSON's).
        Needs the histories and matplotlib (``eli-vib[plot]``).
        """
        figures.plot_format(path)  # a bad suffix before anything is drawn
        figures.save(self.figure(what), path)


def simulate(
    source: Source = None,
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
    history: bool = True,
    max_output: str | int | None = None,
    fmt: str = "json",
    progress: bool = False,
    guard: Guard = no_guard,
    note: Note = warn,
) -> SimulateRun:
    """Response in time to records, pulses or initial motion (``eli-vib simulate``).

    Options not given come from the platform file's ``simulate:`` section.

    Parameters
    ----------
    source : str, pathlib.Path, Design or None
        The platform (see :func:`eli_vib.load`).
    grounds : sequence of str
        Floor acceleration records (.AT2 or CSV), one per axis.
    axes : sequence of str
        The DOF of each record (default ``"X"``).
    scales : sequence of float
        The factor of each record [-].
    units : {"g", "m/s2"}, optional
        Unit of the records' values when the file does not say.
    pulse : {"half-sine", "rectangular", "triangular"}, optional
        A force or torque pulse, with ``force``, ``amplitude`` [N, N m] and
        ``pulse_duration_s`` [s]; ``at``: where a force acts (``"x,y,z"`` [m]
        or a point name).
    initial, initial_velocity : sequence of str
        ``"DOF=VALUE"``: initial displacement [m, rad] and velocity [m/s, rad/s].
    duration_s, dt_s : float, optional
        Length of the run and time step [s] (default: the record plus five
        periods of the slowest mode; the record's step).
    history : bool
        Keep every time history (for CSV, plots and the JSON ``history``).
    max_output : str or int, optional
        Refuse, before the run, a ``history`` output in format ``fmt`` larger
        than this (bytes, or ``"500M"``, ``"2G"``).
    fmt : {"json", "csv", "table"}
        The output format the size is estimated for.
    progress : bool
        Show a progress bar on stderr when the run turns out long.
    guard : callable
        Called with the input files before the run.
    note : callable
        Receives each note and warning line.

    Returns
    -------
    SimulateRun
        ``.result`` is the :class:`~eli_vib.analysis.simulate.SimulationResult`.
    """
    if max_output is not None:
        parse_size(max_output)  # a bad size is refused before the file is read
    design = load(source, note=note)
    spec = from_flags(
        design,
        grounds=grounds,
        axes=axes,
        scales=scales,
        units=units,
        pulse=pulse,
        force=force,
        at=at,
        amplitude=amplitude,
        pulse_duration_s=pulse_duration_s,
        initial=initial,
        initial_velocity=initial_velocity,
        duration_s=duration_s,
        dt_s=dt_s,
    ).over(design.simulate)
    inputs = (file_of(source), *(g.file for g in spec.ground))
    guard(inputs)
    modes = modal_analysis.modal(design)
    refuse_unstable(modes, "time-history")
    job = build(design, modes.modes.frequency_hz, spec, note=note)
    if history and fmt != "table":
        size = _history_bytes(design, job.n_steps, fmt)
        refuse_size(size, max_output, fmt, "give a larger --dt or a shorter --duration")
    with progress_bar(f"simulating {job.n_steps:,} steps", progress) as bar:
        try:
            result = time_history(
                design,
                job.dt_s,
                job.n_steps,
                ground_acceleration=job.ground or None,
                load=job.load,
                x0=job.x0,
                v0=job.v0,
                history=history,
                modal_result=modes,
                progress=bar,
            )
        except ValueError as exc:  # e.g. a loss factor, which has no time domain
            raise UsageError(str(exc)) from None
    tell(note, result.warnings)
    return SimulateRun(design, result, inputs, dict(job.ground), job.load)


def _history_bytes(design: Design, n_steps: int, fmt: str) -> int:
    """Size of the histories in ``fmt`` before the run [bytes].

    JSON: time, the six DOF's displacement and acceleration, three axes of
    each named point and support (two quantities each); CSV also has the
    six velocities.
    """
    system = design.system
    per_step = 1 + 12 + 6 * len(system.points) + 6 * len(system.support_names)
    if fmt == "csv":
        return CSV_BYTES_PER_NUMBER * (per_step + 6) * (n_steps + 1)
    return JSON_BYTES_PER_NUMBER * per_step * (n_steps + 1)
