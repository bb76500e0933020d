"""``spectrum --code ... --platform FILE``: the code spectrum and a platform's periods.

What :func:`eli_vib.api.spectrum` adds to a record's response spectrum when
it is given a design code (EN 1998-1 or P100-1/2013, resolved exactly as for
``eli-vib seismic``) or a platform file: the data (:class:`CodeOverlay`,
:class:`PlatformPeriods`), the JSON keys ``code_psa``, ``platform_periods_s``
and ``platform``, the CSV columns and the lines after the table. Without
either, the outputs of ``spectrum`` are unchanged.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from eli_vib.analysis.spectrum import SpectrumResult
from eli_vib.physics.code_spectra import CodeSpectrum
from eli_vib.report.common import fmt


@dataclass(frozen=True)
class CodeOverlay:
    """The code's elastic spectra to compare a record's with."""

    description: Mapping[str, object]
    """The spectrum as ``seismic``'s JSON describes it (``code``, ``ag_m_s2``...)."""
    horizontal: CodeSpectrum
    vertical: CodeSpectrum

    @property
    def name(self) -> str:
        """``EC8`` or ``P100``."""
        return str(self.description.get("code", "code"))

    def sa(self, periods_s: np.ndarray, damping: np.ndarray) -> dict[str, np.ndarray]:
        """Sa [m/s^2] (n_damping, n_periods) of each spectrum, eta-scaled."""
        t = np.asarray(periods_s, dtype=float)[None, :]
        z = np.asarray(damping, dtype=float)[:, None]
        return {
            "horizontal": self.horizontal.sa(t, z),
            "vertical": self.vertical.sa(t, z),
        }


@dataclass(frozen=True)
class PlatformPeriods:
    """A platform's natural periods, and the spectra read at them."""

    source: str
    """The platform file."""
    title: str
    """The platform's name."""
    labels: tuple[str, ...]
    frequency_hz: np.ndarray
    period_s: np.ndarray
    """Natural periods [s] (inf for a free or unstable mode)."""
    record_psa_m_s2: np.ndarray
    """The record's PSA at each period (n_damping, n_modes) [m/s^2]; nan where
    the period is inf."""


def extra_payload(
    result: SpectrumResult, code: CodeOverlay | None, platform: PlatformPeriods | None
) -> dict[str, Any]:
    """The JSON keys a code or a platform adds (none without either).

    ``code_psa``: ``spectrum`` (as in ``seismic``'s JSON), ``horizontal_m_s2``
    and ``vertical_m_s2`` (one list per damping ratio over ``periods_s``, as
    ``psa_m_s2``). ``platform_periods_s``: the platform's six periods [s];
    ``platform``: ``source``, ``name`` and per mode ``mode``, ``label``,
    ``frequency_hz``, ``period_s``, ``psa_m_s2`` (the record's, per damping)
    and, with a code, ``code_horizontal_m_s2``, ``code_vertical_m_s2``.
    """
    s = result.spectrum
    out: dict[str, Any] = {}
    if code is not None:
        sa = code.sa(s.periods_s, s.damping)
        out["code_psa"] = {
            "spectrum": dict(code.description),
            "horizontal_m_s2": sa["horizontal"],
            "vertical_m_s2": sa["vertical"],
        }
    if platform is not None:
        at = _code_at(code, platform, s.damping)
        modes = []
        for j, label in enumerate(platform.labels):
            mode: dict[str, Any] = {
                "mode": j + 1,
                "label": label,
                "frequency_hz": float(platform.frequency_hz[j]),
                "period_s": float(platform.period_s[j]),
                "psa_m_s2": platform.record_psa_m_s2[:, j],
            }
            for key, values in at.items():
                mode[f"code_{key}_m_s2"] = values[:, j]
            modes.append(mode)
        out["platform_periods_s"] = platform.period_s
        out["platform"] = {
            "source": platform.source,
            "name": platform.title,
            "modes": modes,
        }
    return out


def _code_at(
    code: CodeOverlay | None, platform: PlatformPeriods, damping: np.ndarray
) -> dict[str, np.ndarray]:
    """The code's Sa at the platform's periods (nan at an infinite period)."""
    if code is None:
        return {}
    t = platform.period_s
    finite = np.isfinite(t)
    sa = code.sa(np.where(finite, t, 1.0), damping)
    return {k: np.where(finite[None, :], v, np.nan) for k, v in sa.items()}


def extra_csv(text: str, result: SpectrumResult, code: CodeOverlay | None) -> str:
    """``text`` (the spectrum's CSV) with the code's columns appended.

    ``code_horizontal_m_s2_zeta0.05`` and ``code_vertical_m_s2_zeta0.05`` per
    damping ratio, after the record's columns (whose places do not change).
    """
    if code is None:
        return text
    s = result.spectrum
    sa = code.sa(s.periods_s, s.damping)
    header = [
        f"code_{k}_m_s2_zeta{z:g}"
        for k in ("horizontal", "vertical")
        for z in s.damping
    ]
    cols = np.vstack([sa["horizontal"], sa["vertical"]]).T
    lines = text.rstrip("\n").split("\n")
    out = [lines[0] + "," + ",".join(header)]
    for line, row in zip(lines[1:], cols, strict=True):
        out.append(line + "," + ",".join(f"{v:.10g}" for v in row))
    return "\n".join(out) + "\n"


def extra_lines(
    result: SpectrumResult, code: CodeOverlay | None, platform: PlatformPeriods | None
) -> str:
    """The text after the table: the code spectrum, the platform's periods."""
    lines = []
    s = result.spectrum
    if code is not None:
        h, v = code.horizontal, code.vertical
        lines.append(
            f"Code spectrum {code_text(code.description)}: horizontal a S = "
            f"{fmt(h.a_m_s2 * h.s)} m/s², TB {fmt(h.tb_s)}, TC {fmt(h.tc_s)}, "
            f"TD {fmt(h.td_s)} s; vertical a = {fmt(v.a_m_s2)} m/s², TB "
            f"{fmt(v.tb_s)}, TC {fmt(v.tc_s)}, TD {fmt(v.td_s)} s (per period in "
            "the JSON and CSV)"
        )
    if platform is not None:
        at = _code_at(code, platform, s.damping)
        lines.append(
            f"Periods of {platform.title} ({platform.source}), the record's PSA "
            "and the code's Sa there [m/s²]:"
        )
        for j, label in enumerate(platform.labels):
            if not np.isfinite(platform.period_s[j]):
                lines.append(
                    f"  mode {j + 1} {label}: no period (a free or unstable mode)"
                )
                continue
            parts = []
            for i, zeta in enumerate(s.damping):
                cell = f"PSA {fmt(float(platform.record_psa_m_s2[i, j]))}"
                for key, values in at.items():
                    cell += f", {key[0].upper()} {fmt(float(values[i, j]))}"
                parts.append(f"ζ {100 * float(zeta):.4g} %: {cell}")
            lines.append(
                f"  mode {j + 1} {label}: T {fmt(float(platform.period_s[j]))} s; "
                + "; ".join(parts)
            )
    return "".join(line + "\n" for line in lines)


def code_text(d: Mapping[str, object]) -> str:
    """``EN 1998-1 type 1, ground B, ag = 2.94 m/s²`` or the P100 equivalent.

    ``d`` describes the spectrum as ``seismic``'s JSON does (``spectrum``).
    """
    ag = float(str(d.get("ag_m_s2", "nan")))
    gamma = float(str(d.get("importance", 1.0)))
    if d.get("code") == "EC8":
        where = f"EN 1998-1 type {d.get('type')}, ground {d.get('ground')}"
    else:
        where = f"P100-1/2013, TC = {fmt(float(str(d.get('TC_s'))))} s"
    text = f"{where}, ag = {fmt(ag)} m/s²"
    return text if gamma == 1.0 else f"{text}, importance factor {fmt(gamma)}"
