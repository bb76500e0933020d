"""Writers of ``eli-vib spectrum``: JSON document, CSV and table."""

from __future__ import annotations

import csv
import io
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from eli_vib import STANDARD_GRAVITY, __version__
from eli_vib.analysis.spectrum import SpectrumResult
from eli_vib.report.common import fmt, render
from eli_vib.report.plain import PIPE_WIDTH, Part, Table, draw, plain

TABLE_ROWS = 40
"""Most period rows of the table (every k-th period, unless ``all_rows``)."""
WIDE_DAMPINGS = 3
"""Up to this many damping ratios the table shows SD beside PSA; beyond, PSA."""


def _pct(zeta: float) -> str:
    """A damping ratio as a percentage: ``0.05`` -> ``5 %``."""
    return f"{100 * zeta:.4g} %"


def _ordinal(k: int) -> str:
    """``2`` -> ``2nd``, ``11`` -> ``11th``."""
    suffix = (
        "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    )
    return f"{k}{suffix}"


def spectrum_payload(result: SpectrumResult, source: str) -> dict[str, Any]:
    """The JSON document of ``eli-vib spectrum``.

    Keys (contract): ``periods_s, damping, sd_m, psa_m_s2, pga_m_s2``, the
    ordinates as one inner list per damping ratio (``sd_m[i][j]`` is damping
    ``i``, period ``j``); also ``psv_m_s, psa_g, sv_m_s, sa_m_s2, pga_g,
    pgv_m_s, pgd_m``, the record (``name, source, dt_s, npts, source_units``),
    ``peaks`` per damping and ``warnings``.
    """
    s = result.spectrum
    return {
        "name": result.name,
        "source": source,
        "eli_vib_version": __version__,
        "units": "SI: periods s, displacement m, velocity m/s, acceleration "
        f"m/s^2 (psa_g in g = {STANDARD_GRAVITY} m/s^2); damping as a ratio; "
        f"record read in {result.source_units}",
        "dt_s": result.dt_s,
        "npts": result.npts,
        "duration_s": result.duration_s,
        "source_units": result.source_units,
        "periods_s": s.periods_s,
        "damping": s.damping,
        "sd_m": s.sd_m,
        "psv_m_s": s.psv_m_s,
        "psa_m_s2": s.psa_m_s2,
        "psa_g": s.psa_g,
        "sv_m_s": s.sv_m_s,
        "sa_m_s2": s.sa_m_s2,
        "pga_m_s2": s.pga_m_s2,
        "pga_g": s.pga_g,
        "pgv_m_s": s.pgv_m_s,
        "pgd_m": s.pgd_m,
        "peaks": [
            {
                "damping": p.damping,
                "period_s": p.period_s,
                "psa_m_s2": p.psa_m_s2,
                "psa_g": p.psa_g,
            }
            for p in result.peaks
        ],
        "warnings": result.warnings,
    }


def spectrum_csv(result: SpectrumResult) -> str:
    """One row per period; ``sd_m, psv_m_s, psa_m_s2, psa_g`` per damping.

    Columns: ``period_s``, then ``sd_m_zeta0.05, psv_m_s_zeta0.05, ...`` for
    each damping ratio in turn.
    """
    s = result.spectrum
    header = ["period_s"]
    cols: list[np.ndarray] = [s.periods_s]
    for i, zeta in enumerate(s.damping):
        for q, values in (
            ("sd_m", s.sd_m),
            ("psv_m_s", s.psv_m_s),
            ("psa_m_s2", s.psa_m_s2),
            ("psa_g", s.psa_g),
        ):
            header.append(f"{q}_zeta{zeta:g}")
            cols.append(values[i])
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for row in np.column_stack(cols):
        w.writerow([f"{v:.10g}" for v in row])
    return buf.getvalue()


def table_rows(result: SpectrumResult, all_rows: bool = False) -> tuple[list[int], int]:
    """Period indices the table shows, and the stride ``k`` between them.

    Every ``k``-th period so that at most :data:`TABLE_ROWS` rows remain
    (all of them if ``all_rows``), plus the last period and each damping
    ratio's peak-PSA period.
    """
    n = len(result.spectrum.periods_s)
    k = 1 if all_rows else max(1, math.ceil(n / TABLE_ROWS))
    rows = set(range(0, n, k)) | {n - 1}
    rows |= {int(np.argmax(r)) for r in result.spectrum.psa_m_s2}
    return sorted(rows), k


def spectrum_table(
    result: SpectrumResult,
    source: str,
    *,
    color: bool | None = None,
    all_rows: bool = False,
) -> str:
    """Human-readable report of ``eli-vib spectrum``: a period table and peaks.

    Every k-th period (at most :data:`TABLE_ROWS`, plus the last and the
    peaks; all with ``all_rows``): SD [m] and PSA [g] per damping ratio (PSA
    only beyond :data:`WIDE_DAMPINGS` ratios), then the peak PSA and its
    period per damping ratio. PSV and the rest are in the JSON and CSV.

    Off a terminal the text is laid out here, character for character as
    rich lays it out (``tests/test_spectrum_table.py`` compares the two),
    without importing rich (a tenth of a second of the command); on a
    terminal, or where rich would wrap a cell or shrink a column, rich draws
    it.
    """
    title = result.name or Path(source).stem
    parts = _parts(result, all_rows)
    tty = sys.stdout.isatty() if color is None else color
    if not tty:
        text = plain(title, source, parts, PIPE_WIDTH)
        if text is not None:
            return text
    return _rich(title, source, parts, color)


def _parts(result: SpectrumResult, all_rows: bool) -> list[Part]:
    """The lines and tables of the report, after its heading, in order."""
    s = result.spectrum
    rows, k = table_rows(result, all_rows)
    peak_at: dict[int, list[str]] = {}
    for zeta, psa in zip(s.damping, s.psa_m_s2, strict=True):
        peak_at.setdefault(int(np.argmax(psa)), []).append(
            _pct(float(zeta)).replace(" ", "")
        )
    periods = s.periods_s
    shown = (
        f"every {_ordinal(k)} of {len(periods)} periods"
        if k > 1
        else f"{len(periods)} period{'s' if len(periods) != 1 else ''}"
    )
    quantities = ("SD", "PSA") if len(s.damping) <= WIDE_DAMPINGS else ("PSA",)
    title = (
        f"Response spectrum: {shown}, {fmt(periods[0])} to {fmt(periods[-1])} s; "
        + ("SD [m] and " if "SD" in quantities else "")
        + "PSA [g] at each damping ratio"
    )
    columns = [("T [s]", "right", False)]
    for zeta in s.damping:
        z = _pct(float(zeta)).replace(" ", "")
        columns += [(f"{q} {z}", "right", True) for q in quantities]
    columns.append(("", "left", True))
    cells = []
    for j in rows:
        row = [fmt(float(periods[j]))]
        for i in range(len(s.damping)):
            if "SD" in quantities:
                row.append(fmt(float(s.sd_m[i, j])))
            row.append(fmt(float(s.psa_g[i, j])))
        row.append(f"peak {', '.join(peak_at[j])}" if j in peak_at else "")
        cells.append(row)
    peaks = []
    for p in result.peaks:
        ratio = p.psa_m_s2 / s.pga_m_s2 if s.pga_m_s2 > 0 else math.inf
        peaks.append(
            [
                _pct(p.damping),
                fmt(p.psa_g),
                fmt(p.psa_m_s2),
                fmt(p.period_s),
                fmt(ratio, 3),
            ]
        )
    heads = ("damping", "PSA [g]", "PSA [m/s²]", "at T [s]", "PSA / PGA")
    return [
        f"{result.npts:,} samples, dt = {fmt(result.dt_s)} s, "
        f"{fmt(result.duration_s)} s, read in {result.source_units}",
        f"PGA {fmt(s.pga_g)} g ({fmt(s.pga_m_s2)} m/s²), "
        f"PGV {fmt(s.pgv_m_s)} m/s, PGD {fmt(s.pgd_m)} m "
        "(no baseline correction)",
        Table(title, columns, cells),
        *(["(--all shows every period)"] if k > 1 else []),
        Table(
            "Peak pseudo-acceleration",
            [(h, "right", False) for h in heads],
            peaks,
        ),
    ]


def _rich(title: str, source: str, parts: list[Part], color: bool | None) -> str:
    """The report drawn by rich (a terminal, or text ``plain`` declines)."""
    return render(lambda console: draw(console, title, source, parts), color=color)
