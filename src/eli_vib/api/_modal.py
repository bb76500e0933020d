"""``load`` and ``modal``: a platform file to a Design and its six modes."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib.analysis import modal as modal_analysis  # called as .modal: patchable
from eli_vib.analysis.modal import ModalResult
from eli_vib.api._common import Note, Source, file_of, path_of, tell, warn
from eli_vib.config.build import load_design, read_platform, to_design
from eli_vib.design import Design
from eli_vib.errors import UsageError
from eli_vib.report import figures
from eli_vib.report import modal as report
from eli_vib.report.common import to_json

if TYPE_CHECKING:
    from eli_vib.analysis.sensitivity import Sensitivity


def load(
    source: Source = None, *, allow_example: bool = True, note: Note = warn
) -> Design:
    """Read a platform file into a :class:`~eli_vib.design.Design`.

    Parameters
    ----------
    source : str, pathlib.Path, Design or None
        The YAML file, ``"-"`` for standard input, None for
        ``./eli-vib.yaml`` (else, with ``allow_example``, the built-in
        example); a Design is returned as it is.
    allow_example : bool
        Whether None may fall back to the built-in example.
    note : callable
        Receives each line about the input (which file was used).

    Returns
    -------
    Design
        The solver-ready platform (SI units).

    Raises
    ------
    InputError
        The file is not a valid platform (each line ``file:line:col: path: message``).
    UsageError
        No file given and none to fall back on.
    """
    if isinstance(source, Design):
        return source
    return load_design(path_of(source), allow_example=allow_example, note=note)


@dataclass(eq=False)
class ModalRun:
    """The result of :func:`modal`: the design, its modes and sensitivities."""

    design: Design
    """The platform analysed."""
    result: ModalResult
    """The modal analysis (matrices, modes, statics, closed forms)."""
    sensitivity: Sensitivity | None = None
    """With ``sensitivity=True``: df/dp and elasticities of every frequency."""
    warnings: list[str] = field(default_factory=list)
    """Every warning of the analysis (also given to ``note``)."""
    inputs: tuple[str | None, ...] = ()
    """The files read (an output must not replace them)."""

    @property
    def frequencies_hz(self) -> np.ndarray:
        """The six natural frequencies, ascending [Hz]."""
        return self.result.modes.frequency_hz

    @property
    def source(self) -> str:
        """Where the design came from (a path, ``<stdin>``, ``built-in example``)."""
        return self.design.source

    def to_json(self) -> str:
        """The JSON document of ``eli-vib modal --format json``."""
        payload = report.modal_payload(self.result, self.source)
        if self.sensitivity is not None:
            payload["sensitivity"] = report.sensitivity_payload(self.sensitivity)
        return to_json(payload)

    def to_table(
        self, color: bool | None = None, matrices: bool = False, all_rows: bool = False
    ) -> str:
        """The tables of ``eli-vib modal`` (``color`` None: rich decides)."""
        text = report.modal_table(
            self.result, self.source, matrices=matrices, color=color, all_rows=all_rows
        )
        if self.sensitivity is not None:
            text += report.sensitivity_table(self.result, self.sensitivity, color=color)
        return text

    def figure(self) -> Any:
        """The mode shapes: each mode in three views (a matplotlib Figure).

        See :func:`eli_vib.report.charts_modal.modes_figure`; needs
        matplotlib (``eli-vib[plot]``).
        """
        from eli_vib.report.charts_modal import modes_figure  # deferred: drawing

        return modes_figure(self.result, self.design)

    def model_figure(self) -> Any:
        """The model in three views: supports (with their static loads), points, CM.

        See :func:`eli_vib.report.charts_modal.model_figure`; needs matplotlib.
        """
        from eli_vib.report.charts_modal import model_figure  # deferred: drawing

        return model_figure(self.design, self.result)

    def plot(self, path: str | Path) -> Path:
        """Draw the mode shapes (:meth:`figure`) to ``path`` (.png or .svg).

        Raises
        ------
        ValueError
            If the suffix is neither ``.png`` nor ``.svg`` (before drawing).
        ImportError
            Without matplotlib.
        """
        figures.plot_format(path)  # a wrong suffix fails before the drawing
        return figures.save(self.figure(), path)


def modal(
    source: Source = None, *, sensitivity: bool = False, note: Note = warn
) -> ModalRun:
    """Natural frequencies and mode shapes of a platform (``eli-vib modal``).

    Parameters
    ----------
    source : str, pathlib.Path, Design or None
        The platform (see :func:`load`).
    sensitivity : bool
        Also the analytic derivative of each frequency with respect to every
        numeric input of the file (needs a file, not a Design).
    note : callable
        Receives each warning line.

    Returns
    -------
    ModalRun
        ``.frequencies_hz`` [Hz], ``.result`` (a ``ModalResult``), ``.design``.
    """
    if not sensitivity:
        design = load(source, note=note)
        result = modal_analysis.modal(design)
        tell(note, result.warnings)
        warnings = list(result.warnings)
        return ModalRun(design, result, None, warnings, (file_of(source),))
    if isinstance(source, Design):
        raise UsageError("the sensitivities need the platform file, not a Design")
    # the inputs by path: the file itself, read once (config.study, and the
    # limits and batch checks it imports, and the derivatives themselves only
    # for --sensitivity)
    from eli_vib.analysis.sensitivity import sensitivity as derivatives
    from eli_vib.config.study import sensitivity_parameters, study_base

    inp = read_platform(path_of(source), note=note)
    design = to_design(inp)
    result = modal_analysis.modal(design)
    tell(note, result.warnings)
    sens = derivatives(result, sensitivity_parameters(inp), study_base(inp).radii)
    undefined = [f"sensitivity: {u}" for u in sens.undefined]
    tell(note, undefined)
    warnings = [*result.warnings, *undefined]
    return ModalRun(design, result, sens, warnings, (file_of(source),))
