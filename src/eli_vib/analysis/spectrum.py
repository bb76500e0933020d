"""Response spectrum of a ground record: the library call behind ``eli-vib spectrum``.

The record is anything with the attributes of :class:`GroundRecord` (the
``Record`` that :func:`eli_vib.config.records.read_record` returns); the
spectrum itself is :func:`eli_vib.physics.sdof.response_spectrum`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import numpy.typing as npt

from eli_vib import STANDARD_GRAVITY
from eli_vib.physics.sdof import Spectrum, response_spectrum

NYQUIST_STEPS = 2.0
"""Periods below this many record steps are beyond the record's Nyquist
frequency: the record holds no motion there and PSA only tends to PGA."""


class GroundRecord(Protocol):
    """What :func:`spectrum` reads of a record (in SI, uniform steps)."""

    @property
    def name(self) -> str:
        """What the record is."""
        ...

    @property
    def dt_s(self) -> float:
        """Time step [s]."""
        ...

    @property
    def acceleration_m_s2(self) -> np.ndarray:
        """Ground acceleration at ``k dt_s`` [m/s^2]."""
        ...

    @property
    def source_units(self) -> str:
        """Unit of the file's values (``g``, ``m/s2``, ``cm/s2``)."""
        ...


@dataclass(frozen=True)
class PeakPsa:
    """Largest pseudo-acceleration over the periods, for one damping ratio."""

    damping: float
    """Damping ratio [-]."""
    period_s: float
    """Period of the peak [s]."""
    psa_m_s2: float
    """Peak pseudo-acceleration [m/s^2]."""

    @property
    def psa_g(self) -> float:
        """Peak pseudo-acceleration [g]."""
        return self.psa_m_s2 / STANDARD_GRAVITY


@dataclass(frozen=True)
class SpectrumResult:
    """Everything ``eli-vib spectrum`` reports about a record."""

    name: str
    """What the record is."""
    dt_s: float
    """Time step of the record [s]."""
    npts: int
    """Samples of the record."""
    source_units: str
    """Unit of the file's values."""
    spectrum: Spectrum
    """Ordinates (n_damping, n_periods) and peak ground motion, in SI."""
    peaks: list[PeakPsa]
    """Largest PSA and its period, per damping ratio (in ``spectrum.damping``
    order)."""
    warnings: list[str] = field(default_factory=list)

    @property
    def duration_s(self) -> float:
        """Time from the first to the last sample [s]."""
        return (self.npts - 1) * self.dt_s


def spectrum(
    record: GroundRecord,
    periods_s: npt.ArrayLike,
    dampings: npt.ArrayLike,
) -> SpectrumResult:
    """Elastic response spectrum of a record.

    Parameters
    ----------
    record : GroundRecord
        The ground acceleration, in SI on a uniform grid.
    periods_s : array_like, shape (n_periods,)
        Natural periods [s], >= 0 (see
        :func:`eli_vib.config.records.parse_periods`).
    dampings : array_like, shape (n_damping,)
        Damping ratios [-], in [0, 1).

    Returns
    -------
    SpectrumResult
        The spectrum, its peaks per damping and warnings (periods the record
        cannot resolve). Each peak includes the extrema between samples and
        the free vibration after the record (the record padded with zeros),
        so periods longer than the record are not cut short.
    """
    periods = np.asarray(periods_s, dtype=np.float64)
    spec = response_spectrum(record.acceleration_m_s2, record.dt_s, periods, dampings)
    npts = len(record.acceleration_m_s2)
    warnings = []
    short = periods[(periods > 0) & (periods < NYQUIST_STEPS * record.dt_s)]
    if len(short):
        warnings.append(
            f"{len(short)} period(s) below {NYQUIST_STEPS:g} dt = "
            f"{NYQUIST_STEPS * record.dt_s:g} s (the record's Nyquist limit): "
            "the record holds no motion there, PSA only tends to PGA"
        )
    peaks = []
    for i, zeta in enumerate(spec.damping):
        j = int(np.argmax(spec.psa_m_s2[i]))
        peaks.append(
            PeakPsa(
                damping=float(zeta),
                period_s=float(spec.periods_s[j]),
                psa_m_s2=float(spec.psa_m_s2[i, j]),
            )
        )
    return SpectrumResult(
        name=record.name,
        dt_s=float(record.dt_s),
        npts=npts,
        source_units=record.source_units,
        spectrum=spec,
        peaks=peaks,
        warnings=warnings,
    )
