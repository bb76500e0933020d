"""``spectrum``: the elastic response spectrum of a ground-acceleration record."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib.analysis.spectrum import SpectrumResult
from eli_vib.analysis.spectrum import spectrum as response_spectrum
from eli_vib.api._common import Guard, Note, Source, file_of, no_guard, tell, warn
from eli_vib.config.records import parse_damping, parse_periods, read_record
from eli_vib.errors import UsageError
from eli_vib.report import figures
from eli_vib.report import spectrum as report
from eli_vib.report.common import to_json

if TYPE_CHECKING:  # imported with a code or a platform only (code spectra)
    from eli_vib.report.spectrum_code import CodeOverlay, PlatformPeriods

CODE_OPTIONS = (
    ("spectrum_type", "--type"),
    ("ground", "--ground"),
    ("ag", "--ag"),
    ("importance", "--importance"),
    ("soil_factor", "--soil-factor"),
    ("tb_s", "--tb"),
    ("tc_s", "--tc"),
    ("td_s", "--td"),
)
"""The code options shared with ``seismic`` (keyword, flag)."""


@dataclass
class SpectrumRun:
    """The result of :func:`spectrum`."""

    result: SpectrumResult
    """SD, PSV, PSA per period and damping, the record's peaks."""
    source: str
    """The record, as given (``<stdin>`` for ``-``)."""
    inputs: tuple[str | None, ...]
    """The files read (an output must not replace them)."""
    code: CodeOverlay | None = None
    """With ``code``: the code's horizontal and vertical elastic spectra."""
    platform: PlatformPeriods | None = None
    """With ``platform``: its periods and the record's PSA at them."""

    def to_json(self) -> str:
        """The JSON document of ``eli-vib spectrum --format json``.

        With a code or a platform, also ``code_psa``, ``platform_periods_s``
        and ``platform`` (:func:`eli_vib.report.spectrum_code.extra_payload`).
        """
        payload = report.spectrum_payload(self.result, self.source)
        if self.code is not None or self.platform is not None:
            from eli_vib.report.spectrum_code import extra_payload  # deferred

            payload.update(extra_payload(self.result, self.code, self.platform))
        return to_json(payload)

    def to_csv(self) -> str:
        """One row per period (``--format csv``); a code's Sa in the last columns."""
        text = report.spectrum_csv(self.result)
        if self.code is None:
            return text
        from eli_vib.report.spectrum_code import extra_csv  # deferred

        return extra_csv(text, self.result, self.code)

    def to_table(self, color: bool | None = None, all_rows: bool = False) -> str:
        """The table of SD and PSA per period and damping (then code, platform)."""
        text = report.spectrum_table(
            self.result, self.source, color=color, all_rows=all_rows
        )
        if self.code is None and self.platform is None:
            return text
        from eli_vib.report.spectrum_code import extra_lines  # deferred

        return text + extra_lines(self.result, self.code, self.platform)

    def figure(self) -> Any:
        """PSA and SD per damping, the code's spectra, the platform's periods.

        See :func:`eli_vib.report.charts_seismic.spectrum_figure`.
        """
        from eli_vib.report.charts_seismic import spectrum_figure  # deferred: draws

        name = self.result.name or self.source
        return spectrum_figure(self.result, name, self.source, self.code, self.platform)

    def plot(self, path: str | Path) -> None:
        """Draw :meth:`figure` to ``path`` (.png or .svg; matplotlib)."""
        figures.plot_format(path)  # a wrong suffix before any drawing
        figures.save(self.figure(), path)


def spectrum(
    record: str | Path,
    *,
    damping: str | Sequence[float] = "0.05",
    periods: str | Sequence[float] = "0.02:10:200",
    units: str | None = None,
    resample: str | float | None = None,
    code: str | None = None,
    spectrum_type: int | None = None,
    ground: str | None = None,
    ag: str | float | None = None,
    importance: float | None = None,
    soil_factor: float | None = None,
    tb_s: float | None = None,
    tc_s: float | None = None,
    td_s: float | None = None,
    platform: Source = None,
    guard: Guard = no_guard,
    note: Note = warn,
) -> SpectrumRun:
    """Elastic response spectrum of a record (``eli-vib spectrum``).

    Parameters
    ----------
    record : str or pathlib.Path
        A PEER NGA ``.AT2`` file (values in g) or a CSV of time [s] and
        acceleration; ``"-"`` is standard input.
    damping : str or sequence of float
        Damping ratios [-]: ``"0.02,0.05"``, ``"2%,5%"`` or numbers.
    periods : str or sequence of float
        ``"START:STOP:N"`` (N log-spaced periods), ``"T1,T2"`` or numbers [s].
    units : {"g", "m/s2"}, optional
        Unit of the values when the file does not say.
    resample : "auto" or float, optional
        Interpolate a CSV with uneven steps onto its median step or onto
        this step [s].
    code : {"EC8", "P100"}, optional
        Also the code's elastic spectra (horizontal and vertical) at the same
        periods and damping ratios, eta-scaled as the code does; the code
        options mean what they mean for :func:`eli_vib.seismic` (those not
        given come from the ``platform``'s ``seismic:`` section).
    spectrum_type, ground, ag, importance, soil_factor, tb_s, tc_s, td_s
        As for :func:`eli_vib.seismic` (``ag``: m/s^2 or ``"0.3g"``).
    platform : str, pathlib.Path or Design, optional
        A platform file whose six periods are marked (and the record's PSA
        read at them).
    guard : callable
        Called with the input files once the record is read.
    note : callable
        Receives each warning line.

    Returns
    -------
    SpectrumRun
        ``.result`` is the :class:`~eli_vib.analysis.spectrum.SpectrumResult`.
    """
    step: bool | float = False
    if resample is not None:
        step = True if resample == "auto" else _positive(resample, "--resample")
    zetas = parse_damping(_text(damping), "--damping")
    grid = parse_periods(_text(periods), "--periods")
    design = None
    if code is not None or platform is not None:
        # deferred: a code's spectra and a platform's modes load only when asked
        from eli_vib.api._spectrum_code import code_overlay, platform_periods
    if platform is not None:
        from eli_vib.api._modal import load  # deferred: as above

        design = load(platform, allow_example=False, note=note)
    options = dict(
        spectrum_type=spectrum_type,
        ground=ground,
        ag=ag,
        importance=importance,
        soil_factor=soil_factor,
        tb_s=tb_s,
        tc_s=tc_s,
        td_s=td_s,
    )
    overlay = None
    if code is not None:
        overlay = code_overlay(code, options, design, note)
    else:
        _no_code_options(options)
    name = str(record)
    rec = read_record(name, units=units, resample=step)
    result = response_spectrum(rec, grid, zetas)
    periods_of = None if design is None else platform_periods(design, rec, zetas, note)
    if rec.units_assumed:
        peak = float(np.abs(rec.acceleration_m_s2).max())
        result.warnings.insert(
            0,
            f"{name}: the file does not say its unit: read in m/s2 (peak "
            f"{peak:.4g} m/s2); give --units g if the values are in g",
        )
    tell(note, result.warnings)
    inputs = (name,) if design is None else (name, file_of(platform))
    guard(inputs)
    source = name if name != "-" else "<stdin>"
    return SpectrumRun(result, source, inputs, overlay, periods_of)


def _no_code_options(options: dict[str, Any]) -> None:
    """Refuse a code option given without ``--code``."""
    given = [flag for key, flag in CODE_OPTIONS if options[key] is not None]
    if given:
        raise UsageError(
            f"{given[0]} applies to a code spectrum: give --code EC8 or P100 with it"
        )


def _text(value: str | Sequence[float]) -> str:
    """A list of numbers as the flag's text (so that one parser checks both)."""
    return value if isinstance(value, str) else ",".join(repr(float(v)) for v in value)


def _positive(value: str | float, option: str) -> float:
    """A positive finite number given to ``option``."""
    try:
        x = float(value)
    except ValueError:
        x = float("nan")
    if not (x > 0 and x < float("inf")):
        raise UsageError(f"{option} {value}: not auto or a positive time step [s]")
    return x
