"""``random``: the response of a platform to random (PSD) inputs."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from eli_vib.analysis import modal as modal_analysis  # called as .modal: patchable
from eli_vib.analysis.random_vibration import RandomResult, random_response
from eli_vib.api._common import (
    Guard,
    Note,
    Source,
    file_of,
    no_guard,
    refuse_unstable,
    tell,
    warn,
)
from eli_vib.api._modal import load
from eli_vib.config import psd as psd_input
from eli_vib.config.build import DEFAULT_FILE
from eli_vib.design import Design
from eli_vib.errors import UsageError
from eli_vib.report import figures
from eli_vib.report import random_vibration as report
from eli_vib.report.common import to_json

MAX_DURATION_S = 1e9
"""Longest duration of the peak factor [s] (about 30 years)."""


@dataclass
class RandomRun:
    """The result of :func:`random`."""

    design: Design
    """The platform."""
    result: RandomResult
    """Response PSDs, RMS, peaks, band velocities."""
    inputs: tuple[str | None, ...]
    """The files read (an output must not replace them)."""
    history: bool = False
    """Whether the JSON carries the PSDs."""

    @property
    def source(self) -> str:
        """Where the design came from."""
        return self.design.source

    @property
    def rms(self) -> dict[str, Any]:
        """The JSON's ``rms`` tree (SI)."""
        return report.random_payload(self.result, self.source)["rms"]

    def to_json(self, history: bool | None = None) -> str:
        """The JSON document (with ``history``, the PSDs too)."""
        keep = self.history if history is None else history
        return to_json(report.random_payload(self.result, self.source, history=keep))

    def to_table(self, color: bool | None = None) -> str:
        """The table of RMS, 3 sigma, peaks and band velocities."""
        return report.random_table(
            self.result, self.source, self.design.title, color=color
        )

    def to_csv(self) -> str:
        """One row per frequency of the grid: input and response PSDs."""
        return report.random_csv(self.result)

    def figure(self, what: str = "dof") -> Any:
        """The PSD picture as a matplotlib Figure (see :meth:`plot`)."""
        if what not in ("dof", "points", "supports"):
            raise UsageError(f"what must be dof, points or supports (got '{what}')")
        # deferred: the chart module only to draw
        from eli_vib.report.charts_random import random_figure

        title = f"{self.design.title}: random response"
        return random_figure(self.result, title, self.source, what=what)

    def plot(self, path: str | Path, what: str = "dof") -> None:
        """Draw the input and response PSDs (log-log) to ``path`` (.png or .svg).

        ``what``: ``"dof"`` the body's translations, ``"points"`` each named
        point, ``"supports"`` each support's force and stroke; every RMS in
        the legend. Needs matplotlib (``eli-vib[plot]``).
        """
        figures.plot_format(path)  # a bad suffix before anything is drawn
        figures.save(self.figure(what), path)


def random(
    source: Source = None,
    *,
    psd: Sequence[Any] = (),
    psd_axis: Sequence[str] = (),
    psd_units: Sequence[str] = (),
    duration_s: float | None = None,
    history: bool = False,
    guard: Guard = no_guard,
    note: Note = warn,
) -> RandomRun:
    """Response to floor acceleration PSDs (``eli-vib random``).

    Without ``psd`` the inputs come from the platform file's ``random:``
    section.

    Parameters
    ----------
    source : str, pathlib.Path, Design or None
        The platform (see :func:`eli_vib.load`).
    psd : sequence
        CSV files (header row, then frequency [Hz] and PSD), or tables
        ``[[f_hz, psd], ...]`` (log-log between rows), one per floor axis.
    psd_axis : sequence of str
        The axis (X, Y, Z) of each PSD (Z for a single PSD without one).
    psd_units : sequence of str
        ``g2/Hz`` or ``(m/s2)2/Hz``: one for all or one per PSD (a CSV may
        say it in its header).
    duration_s : float, optional
        Duration of the expected peak [s] (default the section's, else 3600).
    history : bool
        Keep the PSDs in the JSON.
    guard : callable
        Called with the input files before the run.
    note : callable
        Receives each warning line.

    Returns
    -------
    RandomRun
    """
    if duration_s is not None and not 0 < duration_s <= MAX_DURATION_S:
        raise UsageError(f"--duration must be > 0 and <= {MAX_DURATION_S:g} s")
    design = load(source, note=note)
    files: list[str] = []
    if psd:
        inputs = psd_input.from_flags(psd, psd_axis, psd_units)
        files = [str(p) for p in psd if isinstance(p, (str, Path))]
        section_duration = None
    else:
        if psd_axis or psd_units:
            raise UsageError("--psd-axis and --psd-units go with --psd")
        path = None if isinstance(source, Design) else file_of(source)
        if source is None and Path(DEFAULT_FILE).is_file():
            path = DEFAULT_FILE  # as load() picks it
        inputs, section_duration, files = psd_input.from_section(path, design)
    if not inputs:
        raise UsageError(
            "no random input: give --psd FILE (with --psd-axis, --psd-units) or a "
            "random: section in the platform file"
        )
    all_inputs = (file_of(source), *files)
    guard(all_inputs)
    modes = modal_analysis.modal(design)
    refuse_unstable(modes, "random-vibration")
    duration = duration_s if duration_s is not None else section_duration
    try:
        result = random_response(design, inputs, duration, modal_result=modes)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    tell(note, result.warnings)
    return RandomRun(design, result, all_inputs, history)
