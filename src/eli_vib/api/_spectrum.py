"""``spectrum``: the elastic response spectrum of a ground-acceleration record."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eli_vib.analysis.spectrum import SpectrumResult
from eli_vib.analysis.spectrum import spectrum as response_spectrum
from eli_vib.api._common import Guard, Note, no_guard, tell, warn
from eli_vib.config.records import parse_damping, parse_periods, read_record
from eli_vib.errors import UsageError
from eli_vib.report import spectrum as report
from eli_vib.report.common import to_json
from eli_vib.report.plot import plot_spectrum  # matplotlib only when drawing


@dataclass
class SpectrumRun:
    """The result of :func:`spectrum`."""

    result: SpectrumResult
    """SD, PSV, PSA per period and damping, the record's peaks."""
    source: str
    """The record, as given (``<stdin>`` for ``-``)."""
    inputs: tuple[str | None, ...]
    """The files read (an output must not replace them)."""

    def to_json(self) -> str:
        """The JSON document of ``eli-vib spectrum --format json``."""
        return to_json(report.spectrum_payload(self.result, self.source))

    def to_csv(self) -> str:
        """One row per period (``--format csv``)."""
        return report.spectrum_csv(self.result)

    def to_table(self, color: bool | None = None, all_rows: bool = False) -> str:
        """The table of SD and PSA per period and damping."""
        return report.spectrum_table(
            self.result, self.source, color=color, all_rows=all_rows
        )

    def plot(self, path: str | Path) -> None:
        """Draw PSA and SD against period to ``path`` (.png or .svg; matplotlib)."""
        s = self.result.spectrum
        name = self.result.name or self.source
        plot_spectrum(path, s.periods_s, s.damping, s.psa_g, s.sd_m, name)


def spectrum(
    record: str | Path,
    *,
    damping: str | Sequence[float] = "0.05",
    periods: str | Sequence[float] = "0.02:10:200",
    units: str | None = None,
    resample: str | float | None = None,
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
    name = str(record)
    rec = read_record(name, units=units, resample=step)
    result = response_spectrum(rec, grid, zetas)
    if rec.units_assumed:
        peak = float(np.abs(rec.acceleration_m_s2).max())
        result.warnings.insert(
            0,
            f"{name}: the file does not say its unit: read in m/s2 (peak "
            f"{peak:.4g} m/s2); give --units g if the values are in g",
        )
    tell(note, result.warnings)
    guard((name,))
    return SpectrumRun(result, name if name != "-" else "<stdin>", (name,))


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
