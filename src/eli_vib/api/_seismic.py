"""``seismic``: the design-code response-spectrum analysis of a platform."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from eli_vib.analysis import modal as modal_analysis  # called as .modal: patchable
from eli_vib.analysis.seismic import SeismicResult
from eli_vib.analysis.seismic import seismic as spectrum_analysis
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
from eli_vib.config.seismic import from_flags, resolve
from eli_vib.design import Design, SeismicCase
from eli_vib.errors import UsageError
from eli_vib.report import figures
from eli_vib.report import seismic as report
from eli_vib.report.charts_seismic import seismic_figure  # matplotlib when drawing
from eli_vib.report.common import to_json


@dataclass
class SeismicRun:
    """The result of :func:`seismic`."""

    design: Design
    """The platform."""
    result: SeismicResult
    """Per-mode values and the combined peaks (DOF, points, supports, base shear)."""
    inputs: tuple[str | None, ...]
    """The files read (an output must not replace them)."""
    case: SeismicCase | None = None
    """The spectra of each direction and the rules (None: no picture)."""

    @property
    def source(self) -> str:
        """Where the design came from."""
        return self.design.source

    def figure(self) -> Any:
        """The design spectra used, each mode's period marked with its Sa.

        See :func:`eli_vib.report.charts_seismic.seismic_figure`.

        Raises
        ------
        ImportError
            Without matplotlib.
        """
        if self.case is None:
            raise ValueError("this SeismicRun holds no spectra to draw")
        return seismic_figure(
            self.result, self.case.spectra, self.design.title, self.source
        )

    def plot(self, path: str | Path) -> None:
        """Draw :meth:`figure` to ``path`` (.png or .svg; matplotlib)."""
        figures.plot_format(path)  # a wrong suffix before any drawing
        figures.save(self.figure(), path)

    def to_json(self) -> str:
        """The JSON document of ``eli-vib seismic --format json``."""
        return to_json(report.seismic_payload(self.result, self.source))

    def to_csv(self) -> str:
        """The per-mode table as CSV."""
        return report.seismic_csv(self.result)

    def to_table(self, color: bool | None = None) -> str:
        """The tables of ``eli-vib seismic``."""
        title = self.design.title
        return report.seismic_table(self.result, self.source, title, color=color)


def seismic(
    source: Source = None,
    *,
    code: str | None = None,
    spectrum_type: int | None = None,
    ground: str | None = None,
    ag: str | float | None = None,
    importance: float | None = None,
    soil_factor: float | None = None,
    tb_s: float | None = None,
    tc_s: float | None = None,
    td_s: float | None = None,
    spectrum_file: str | None = None,
    units: str | None = None,
    directions: Sequence[str] = (),
    combination: str | None = None,
    directional: str | None = None,
    damping: float | None = None,
    guard: Guard = no_guard,
    note: Note = warn,
) -> SeismicRun:
    """Response-spectrum analysis (``eli-vib seismic``).

    Options not given come from the platform file's ``seismic:`` section
    (else EC8 type 1, ground A, CQC, directions by SRSS).

    Parameters
    ----------
    source : str, pathlib.Path, Design or None
        The platform (see :func:`eli_vib.load`).
    code : {"EC8", "P100", "CSV", "record"}, optional
        The design spectrum (CSV: a table of period and Sa in
        ``spectrum_file``; record: the response spectrum of the record there).
    spectrum_type : {1, 2}, optional
        EC8 spectrum type.
    ground : {"A", "B", "C", "D", "E"}, optional
        EC8 ground type.
    ag : str or float, optional
        Design ground acceleration on type A ground: m/s^2 (``2.94``) or g (``"0.3g"``).
    importance, soil_factor : float, optional
        Importance factor gamma_I and soil factor S [-].
    tb_s, tc_s, td_s : float, optional
        Corner periods [s] instead of the code's.
    spectrum_file : str, optional
        The CSV spectrum or the ground record.
    units : {"g", "m/s2"}, optional
        Unit of the file's accelerations when its header does not say.
    directions : sequence of {"X", "Y", "Z"}
        Loaded directions (default all three).
    combination : {"SRSS", "CQC"}, optional
        Modal combination.
    directional : {"SRSS", "100-30"}, optional
        Combination of the directions.
    damping : float, optional
        Damping ratio of every mode for the spectra [-].
    guard : callable
        Called with the input files before the analysis.
    note : callable
        Receives each warning line.

    Returns
    -------
    SeismicRun
        ``.result`` is the :class:`~eli_vib.analysis.seismic.SeismicResult`.
    """
    design = load(source, note=note)
    spec = from_flags(
        code=code,
        spectrum_type=spectrum_type,
        ground=ground,
        ag=None if ag is None else str(ag),
        importance=importance,
        soil_factor=soil_factor,
        tb_s=tb_s,
        tc_s=tc_s,
        td_s=td_s,
        file=spectrum_file,
        units=units,
        directions=directions,
        combination=combination,
        directional=directional,
        damping=damping,
        note=note,
    ).over(design.seismic)
    inputs = (file_of(source), spec.file)
    guard(inputs)
    case = resolve(spec)
    modes = modal_analysis.modal(design)
    refuse_unstable(modes, "seismic")
    try:
        result = spectrum_analysis(modes, design.damping, case)
    except ValueError as exc:  # a period outside a spectrum table
        raise UsageError(str(exc)) from None
    tell(note, result.warnings)
    return SeismicRun(design, result, inputs, case)
