"""What ``spectrum --code/--platform`` adds: a code's spectra, a platform's periods.

Loaded only when one of them is asked for: a plain response spectrum of a
record needs neither the seismic configuration (and the checks behind it)
nor a modal analysis.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from eli_vib.analysis import modal as modal_analysis  # called as .modal: patchable
from eli_vib.analysis.spectrum import spectrum as response_spectrum
from eli_vib.api._common import Note
from eli_vib.config.seismic import from_flags, resolve
from eli_vib.design import SEISMIC_DIRECTIONS, Design
from eli_vib.errors import UsageError
from eli_vib.physics.code_spectra import CodeSpectrum
from eli_vib.report.spectrum_code import CodeOverlay, PlatformPeriods


def code_overlay(
    code: str, options: dict[str, Any], design: Design | None, note: Note
) -> CodeOverlay:
    """The code's spectra, resolved as ``seismic`` resolves them."""
    if code.upper() not in ("EC8", "P100"):
        raise UsageError(
            f"--code {code}: the spectrum of a record is compared with EC8 or P100"
        )
    ag = options["ag"]
    spec = from_flags(
        code=code,
        **{**options, "ag": None if ag is None else str(ag)},
        directions=SEISMIC_DIRECTIONS,  # both spectra, horizontal and vertical
        note=note,
    )
    if design is not None:
        spec = spec.over(design.seismic)
    case = resolve(spec)
    horizontal, vertical = case.spectra["X"], case.spectra["Z"]
    assert isinstance(horizontal, CodeSpectrum)
    assert isinstance(vertical, CodeSpectrum)
    return CodeOverlay(case.description, horizontal, vertical)


def platform_periods(
    design: Design, rec: Any, zetas: np.ndarray, note: Note
) -> PlatformPeriods:
    """The platform's six periods and the record's PSA at each."""
    modes = modal_analysis.modal(design).modes
    f = np.asarray(modes.frequency_hz, dtype=float)
    live = np.isfinite(f) & (f > 0)
    period = np.where(live, 1.0 / np.where(live, f, 1.0), np.inf)
    psa = np.full((len(zetas), len(f)), np.nan)
    if np.any(live):
        at = response_spectrum(rec, period[live], zetas).spectrum.psa_m_s2
        psa[:, live] = at
    for j in np.flatnonzero(~live):
        note(
            f"warning: {design.source}: mode {j + 1} ({modes.labels[j]}) has no "
            "period (a free or unstable mode): not marked"
        )
    return PlatformPeriods(
        source=design.source,
        title=design.title,
        labels=tuple(modes.labels),
        frequency_hz=f,
        period_s=period,
        record_psa_m_s2=psa,
    )
