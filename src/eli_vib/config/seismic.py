"""Inputs of ``eli-vib seismic``: the design spectrum of each direction and the rules.

The command-line options become a :class:`~eli_vib.design.SeismicSpec`,
laid over the platform file's ``seismic:`` section; :func:`resolve` turns
the result into a :class:`~eli_vib.analysis.seismic.SeismicCase` (code
spectra built, a CSV spectrum or a record read). Every problem is a
:class:`~eli_vib.errors.UsageError` or a positioned
:class:`~eli_vib.errors.InputError`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

import numpy as np

from eli_vib import STANDARD_GRAVITY
from eli_vib.checks.specs import Limits
from eli_vib.config.bounds import MAX_AG_M_S2, low_ag_doubt, quote
from eli_vib.config.build import Note, silent
from eli_vib.config.records import (
    _cols,
    _column,
    _conflict,
    acceleration_value,
    csv_rows,
    read_record,
    unit_name,
)
from eli_vib.config.tables import (
    MAX_SAMPLES,
    header_row,
    numeric_table,
    read_table_text,
)
from eli_vib.design import SEISMIC_DIRECTIONS as DIRECTIONS
from eli_vib.design import Design, SeismicCase, SeismicSpec, SpectrumLike
from eli_vib.errors import InputError, UsageError
from eli_vib.physics.code_spectra import (
    EC8_HORIZONTAL,
    P100_CORNERS,
    P100_VERTICAL,
    CodeSpectrum,
    TableSpectrum,
    ec8,
    p100,
)
from eli_vib.physics.sdof import RecordSpectrum

CODES = ("EC8", "P100", "CSV", "RECORD")
MAX_TABLE_ROWS = MAX_SAMPLES
"""Most rows of a CSV spectrum."""
_PERIOD_NAMES = ("period", "t", "period_s", "periods")
_SA_NAMES = ("sa", "psa", "se", "acc", "acceleration")


def parse_ag(text: str, note: Note = silent) -> float:
    """``--ag 2.94`` (m/s^2) or ``--ag 0.3g``, in m/s^2.

    Below 1 m/s^2 ``note`` is told that g may be meant, as for the file's
    ``seismic.spectrum.ag`` (:func:`eli_vib.config.bounds.low_ag_doubt`).
    """
    value = acceleration_value(text)
    if not (math.isfinite(value) and value > 0):
        raise UsageError(
            f"--ag {text}: write a positive acceleration in m/s^2 (2.94) or in g (0.3g)"
        )
    if value > MAX_AG_M_S2:
        raise UsageError(
            f"--ag {text}: at most {MAX_AG_M_S2:g} m/s^2; ag is in m/s^2 "
            f"({value:g} cm/s^2 would be {value / 100:g})"
        )
    doubt = low_ag_doubt(value)
    if doubt is not None:
        note(f"warning: --ag {text.strip()}: {doubt}")
    return value


def from_flags(
    *,
    code: str | None = None,
    spectrum_type: int | None = None,
    ground: str | None = None,
    ag: str | None = None,
    importance: float | None = None,
    soil_factor: float | None = None,
    tb_s: float | None = None,
    tc_s: float | None = None,
    td_s: float | None = None,
    file: str | None = None,
    units: str | None = None,
    directions: Sequence[str] = (),
    combination: str | None = None,
    directional: str | None = None,
    damping: float | None = None,
    note: Note = silent,
) -> SeismicSpec:
    """Check the command-line options and gather them into a spec.

    Lay it over the platform file's with :meth:`SeismicSpec.over`. ``note``
    is told of doubtful values (an ``ag`` below 1 m/s^2: g meant?).
    """
    if file is not None and code is None and Path(file).suffix.lower() == ".at2":
        code = "RECORD"  # a PEER record says what it is
    if code is not None:
        code = code.upper()
    for name, value in (
        ("--importance", importance),
        ("--soil-factor", soil_factor),
        ("--tb", tb_s),
        ("--tc", tc_s),
        ("--td", td_s),
    ):
        if value is not None and not (math.isfinite(value) and 0 < value <= 100):
            raise UsageError(f"{name} must be a positive number (got {value:g})")
    if damping is not None and not (math.isfinite(damping) and 0 <= damping < 1):
        raise UsageError(
            f"--damping must be a ratio in [0, 1) (got {damping:g}): 0.05 for 5 %"
        )
    if len(set(directions)) != len(directions):
        raise UsageError("each --direction may be given once")
    return SeismicSpec(
        code=code,
        spectrum_type=spectrum_type,
        ground_type=ground.upper() if ground else None,
        ag_m_s2=None if ag is None else parse_ag(ag, note),
        importance=importance,
        soil_factor=soil_factor,
        tb_s=tb_s,
        tc_s=tc_s,
        td_s=td_s,
        file=file,
        units=units,
        directions=tuple(directions) or None,
        combination=combination.upper() if combination else None,
        directional=directional.upper() if directional else None,
        damping=damping,
    )


def _fail(spec: SeismicSpec, name: str, message: str) -> NoReturn:
    """Raise ``message``, positioned where the platform file gives ``name``."""
    where = spec.origin.get(name)
    if where:
        raise InputError([f"{where}: {message}"])
    raise UsageError(message)


def resolve(spec: SeismicSpec) -> SeismicCase:
    """The spectra and rules of a spec, files read and parameters checked."""
    code = spec.code or "EC8"
    if code not in CODES:
        _fail(spec, "code", f"unknown code '{code}' (valid: EC8, P100, CSV, record)")
    directions = spec.directions or DIRECTIONS
    spectra: dict[str, SpectrumLike] = {}
    description: dict[str, object] = {"code": code if code != "RECORD" else "record"}
    if code in ("EC8", "P100"):
        if spec.file is not None:
            _fail(
                spec,
                "file",
                f"code {code} takes no spectrum file: give --code CSV (a table of "
                "period, Sa) or --code record (a ground record) with it",
            )
        if spec.ag_m_s2 is None:
            raise UsageError(
                "no design ground acceleration: give --ag (m/s^2, or 0.3g), or "
                "seismic: {spectrum: {ag: ...}} in the platform file"
            )
        gamma = 1.0 if spec.importance is None else spec.importance
        ag = spec.ag_m_s2 * gamma
        description.update({"ag_m_s2": spec.ag_m_s2, "importance": gamma})
        if code == "EC8":
            horizontal, vertical = _ec8(spec, ag, description)
        else:
            horizontal, vertical = _p100(spec, ag, description)
        for d in directions:
            spectra[d] = vertical if d == "Z" else horizontal
        description["horizontal"] = _params(horizontal)
        if "Z" in directions:
            description["vertical"] = _params(vertical)
    else:
        for name in (
            "spectrum_type",
            "ground_type",
            "soil_factor",
            "ag_m_s2",
            "importance",
            "tb_s",
            "tc_s",
            "td_s",
        ):
            if getattr(spec, name) is not None:
                _fail(spec, name, f"{_flag(name)} does not apply to code {code}")
        if spec.file is None:
            raise UsageError(
                f"code {code} needs a file: --spectrum-file FILE, or 'file' in the "
                "seismic spectrum of the platform file"
            )
        where = spec.origin.get("file")
        if where and not Path(spec.file).is_file():
            raise InputError([f"{where}: no such file: {spec.file}"])
        one: SpectrumLike
        if code == "CSV":
            one = read_spectrum_table(spec.file, units=spec.units)
            description["damping"] = 0.05
        else:
            rec = read_record(spec.file, units=spec.units)
            one = RecordSpectrum(rec.acceleration_m_s2, rec.dt_s)
            description["record"] = rec.name
        description["file"] = spec.file
        for d in directions:
            spectra[d] = one
    return SeismicCase(
        spectra=spectra,
        description=description,
        combination=spec.combination or "CQC",
        directional=spec.directional or "SRSS",
        damping=spec.damping,
    )


def limits_case(design: Design, limits: Limits) -> SeismicCase | None:
    """The case ``limits.seismic`` is checked with: the platform's, resolved.

    None when the limits set no seismic check or the platform has no
    ``seismic:`` section (``check`` refuses that combination when it reads
    the limits).
    """
    if limits.seismic is None or design.seismic is None:
        return None
    return resolve(design.seismic)


def _flag(name: str) -> str:
    return {
        "spectrum_type": "--type",
        "ground_type": "--ground",
        "soil_factor": "--soil-factor",
        "ag_m_s2": "--ag",
        "importance": "--importance",
        "tb_s": "--tb",
        "tc_s": "--tc",
        "td_s": "--td",
    }.get(name, name)


def _params(s: CodeSpectrum) -> dict[str, float]:
    return {
        "a_m_s2": s.a_m_s2,
        "S": s.s,
        "TB_s": s.tb_s,
        "TC_s": s.tc_s,
        "TD_s": s.td_s,
        "beta0": s.beta0,
    }


def _corners(spec: SeismicSpec, s: CodeSpectrum) -> CodeSpectrum:
    """``s`` with the overrides of S, TB, TC, TD (horizontal spectrum)."""
    try:
        return CodeSpectrum(
            s.a_m_s2,
            s.s if spec.soil_factor is None else spec.soil_factor,
            s.tb_s if spec.tb_s is None else spec.tb_s,
            s.tc_s if spec.tc_s is None else spec.tc_s,
            s.td_s if spec.td_s is None else spec.td_s,
            s.beta0,
        )
    except ValueError as exc:  # corner periods out of order
        _corner_error(spec, str(exc))


def _corner_error(spec: SeismicSpec, message: str) -> NoReturn:
    """Corner periods out of order: positioned in the file, or naming the flags."""
    names = [n for n in ("tb_s", "tc_s", "td_s") if getattr(spec, n) is not None]
    flags = [n for n in names if n not in spec.origin]
    if flags:
        given = ", ".join(f"{_flag(n)} {getattr(spec, n):g}" for n in flags)
        raise UsageError(f"{given}: {message}")
    _fail(spec, names[0] if names else "code", message)


def _ec8(
    spec: SeismicSpec, ag: float, description: dict[str, object]
) -> tuple[CodeSpectrum, CodeSpectrum]:
    kind = spec.spectrum_type or 1
    if kind not in EC8_HORIZONTAL:
        _fail(spec, "spectrum_type", f"EC8 spectrum type {kind}: 1 or 2")
    if spec.ground_type is None:
        raise UsageError(
            "EC8 needs a ground type: --ground A|B|C|D|E, or 'ground' in the "
            "seismic spectrum of the platform file"
        )
    if spec.ground_type not in EC8_HORIZONTAL[kind]:
        _fail(spec, "ground_type", f"unknown ground type '{spec.ground_type}' (A-E)")
    description.update(
        {
            "type": kind,
            "ground": spec.ground_type,
            "source": f"EN 1998-1:2004 Table {3.2 if kind == 1 else 3.3} and "
            "Table 3.4 (vertical, recommended values)",
        }
    )
    horizontal = _corners(spec, ec8(ag, kind, spec.ground_type))
    return horizontal, ec8(ag, kind, spec.ground_type, vertical=True)


def _p100(
    spec: SeismicSpec, ag: float, description: dict[str, object]
) -> tuple[CodeSpectrum, CodeSpectrum]:
    for name in ("spectrum_type", "ground_type", "soil_factor"):
        if getattr(spec, name) is not None:
            _fail(spec, name, f"{_flag(name)} applies to EC8 only")
    tc = 1.6 if spec.tc_s is None else spec.tc_s
    if tc in P100_CORNERS:
        base = p100(ag, tc)
        vertical = p100(ag, tc, vertical=True)
    elif spec.tb_s is None or spec.td_s is None:
        _fail(
            spec,
            "tc_s",
            f"P100 TC = {tc:g} s is not one of the code's 0.7, 1.0, 1.6 s: give "
            "TB and TD too",
        )
    else:
        try:
            base = CodeSpectrum(ag, 1.0, spec.tb_s, tc, spec.td_s, 2.5)
        except ValueError as exc:  # corner periods out of order
            _corner_error(spec, str(exc))
        vertical = p100(ag, 1.6, vertical=True)  # replaced below by TD's
    if spec.td_s is not None or tc not in P100_CORNERS:
        # the vertical spectrum's TDv is the TD in force (3.1.2), its TCv
        # and TBv follow TC
        ratio, tb_over, tc_over, beta0v = P100_VERTICAL
        td = spec.td_s if spec.td_s is not None else base.td_s
        try:
            vertical = CodeSpectrum(
                ratio * ag, 1.0, tb_over * tc_over * tc, tc_over * tc, td, beta0v
            )
        except ValueError as exc:
            _corner_error(spec, f"vertical spectrum: {exc}")
    description.update(
        {
            "TC_s": tc,
            "source": "P100-1/2013 3.1 (beta0 = 2.5; Table 3.1 corner periods; "
            "vertical 3.1.2: avg = 0.7 ag, TCv = 0.45 TC, TBv = 0.1 TCv)",
        }
    )
    return _corners(spec, base), vertical


def read_spectrum_table(path: str | Path, *, units: str | None = None) -> TableSpectrum:
    """A design spectrum from CSV: a header, then period [s] and Sa per row.

    The header names the columns ``period`` (or ``T``, ``period (s)``) and
    ``sa`` (or ``psa``, ``Se``), with a unit in the name (``sa (g)``,
    ``sa (m/s2)``) or ``units``; m/s^2 when neither says. Periods must
    increase strictly. ``#`` starts a comment line. Up to
    :data:`MAX_TABLE_ROWS` rows, read by numpy (line by line only to say
    where a problem is).

    Raises
    ------
    InputError
        With ``file:line:col`` of the bad cell.
    """
    name = str(path)
    text = read_table_text(path, "spectrum table")
    line, header, start = header_row(
        text, name, "empty: expected a header 'period, sa'"
    )
    unit = _table_unit(header, line, name, units)
    table = None if start < 0 else numeric_table(text, start, 2)
    if table is not None and (
        not np.all(np.isfinite(table))
        or np.any(table < 0)
        or np.any(np.diff(table[:, 0]) <= 0)
    ):
        table = None  # the slow reading says where
    if table is None:
        table = _table_cells(csv_rows(text.splitlines(), name)[1:], name)
    if len(table) > MAX_TABLE_ROWS:
        raise InputError(
            [f"{name}:{line}:1: more than {MAX_TABLE_ROWS:,} rows in a spectrum"]
        )
    if len(table) < 2:
        last = csv_rows(text.splitlines(), name)[-1][0]
        raise InputError([f"{name}:{last}:1: a spectrum needs at least 2 rows"])
    factor = {"g": STANDARD_GRAVITY, "cm/s2": 0.01}.get(unit, 1.0)
    return TableSpectrum(table[:, 0].copy(), table[:, 1] * factor, 0.05)


def _table_unit(header: list[str], line: int, name: str, units: str | None) -> str:
    """The unit of a spectrum table's Sa column (m/s^2 when nothing says)."""
    cols = _cols(header)
    if len(header) != 2:
        raise InputError(
            [
                f"{name}:{line}:1: expected a header of 2 columns, period and Sa "
                f"(got {len(header)})"
            ]
        )
    t_base, t_unit = _column(header[0])
    if t_base not in _PERIOD_NAMES or (t_unit is not None and t_unit.lower() != "s"):
        raise InputError(
            [
                f"{name}:{line}:{cols[0]}: the first column must be the period in "
                "seconds, named 'period' or 'period (s)' "
                f"(got '{quote(header[0].strip())}')"
            ]
        )
    a_base, a_unit = _column(header[1])
    if a_base not in _SA_NAMES:
        raise InputError(
            [
                f"{name}:{line}:{cols[1]}: the second column must be the spectral "
                f"acceleration, named 'sa', 'sa (g)' or 'sa (m/s2)' "
                f"(got '{quote(header[1].strip())}')"
            ]
        )
    file_unit = None
    if a_unit is not None:
        file_unit = unit_name(a_unit)
        if file_unit is None:
            raise InputError(
                [f"{name}:{line}:{cols[1]}: unknown unit '{quote(a_unit)}' (g or m/s2)"]
            )
    if file_unit is not None and units is not None and file_unit != units:
        raise _conflict(f"{name}:{line}:{cols[1]}", file_unit, units)
    return file_unit or units or "m/s2"


def _table_cells(data: list[tuple[int, list[str]]], name: str) -> np.ndarray:
    """The (period, Sa) rows, line by line: every error positioned."""
    if len(data) > MAX_TABLE_ROWS:
        line = data[MAX_TABLE_ROWS][0]
        raise InputError(
            [f"{name}:{line}:1: more than {MAX_TABLE_ROWS:,} rows in a spectrum"]
        )
    periods: list[float] = []
    values: list[float] = []
    for line, row in data:
        cols = _cols(row)
        if len(row) != 2:
            raise InputError(
                [f"{name}:{line}:1: expected 2 cells, period and Sa (got {len(row)})"]
            )
        numbers = []
        for cell, col in zip(row, cols, strict=True):
            try:
                v = float(cell)
            except ValueError:
                v = math.nan
            if not math.isfinite(v) or v < 0:
                raise InputError(
                    [
                        f"{name}:{line}:{col}: not a finite number >= 0: "
                        f"'{quote(cell.strip())}'"
                    ]
                )
            numbers.append(v)
        if periods and numbers[0] <= periods[-1]:
            raise InputError(
                [
                    f"{name}:{line}:{cols[0]}: periods must increase (got "
                    f"{numbers[0]:g} s after {periods[-1]:g} s)"
                ]
            )
        periods.append(numbers[0])
        values.append(numbers[1])
    return np.column_stack([periods, values]) if periods else np.empty((0, 2))
