"""Ground-acceleration records from PEER ``.AT2`` or CSV files, every error positioned.

The options of ``eli-vib spectrum`` (``--periods``, ``--damping``) are in
:mod:`eli_vib.config.spectrum_options` (and importable from here).

Two formats:

* PEER NGA ``.AT2``, as downloaded from the NGA-West2 database: four header
  lines (line 3 names the quantity and its units, ``ACCELERATION TIME SERIES
  IN UNITS OF G``; line 4 ``NPTS=   5378, DT=   .0100 SEC,``), then the values,
  several a line in Fortran ``E`` format. The older layout of line 4,
  ``5378   .0100   NPTS, DT``, is read too.
* CSV with a header row: time [s], then acceleration. The unit is ``g`` or
  ``m/s2`` from the ``units`` argument or from the column name (``acc (g)``,
  ``acc [m/s2]``, ``acc_g``), m/s^2 when neither says; the two must agree.
  ``#`` starts a comment line.

Every record is returned in SI (g = :data:`eli_vib.STANDARD_GRAVITY`) on a
uniform time grid; a CSV with non-uniform steps is refused unless resampling
is asked for.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from eli_vib.config.bounds import quote
from eli_vib.config.spectrum_options import (
    DEFAULT_DAMPING,
    DEFAULT_PERIODS,
    MAX_DAMPINGS,
    MAX_PERIODS,
    parse_damping,
    parse_periods,
)
from eli_vib.config.tables import (
    MAX_SAMPLES,
    column_of_cells,
    csv_rows,
    head_lines,
    header_row,
    is_blank,
    numeric_table,
    read_table_text,
)
from eli_vib.config.units import UNIT_FACTORS as UNIT_FACTORS
from eli_vib.config.units import acceleration_value as acceleration_value
from eli_vib.config.units import unit_name as unit_name
from eli_vib.errors import InputError, UsageError
from eli_vib.files import display_name

__all__ = [
    "DEFAULT_DAMPING",
    "DEFAULT_PERIODS",
    "MAX_DAMPINGS",
    "MAX_PERIODS",
    "MAX_SAMPLES",
    "Record",
    "csv_rows",
    "parse_damping",
    "parse_periods",
    "read_record",
]

FloatArray = npt.NDArray[np.float64]

UNIFORM_RTOL = 0.01
"""A CSV's sample times may stray from the uniform grid ``t_0 + k dt`` by this
fraction of a step (the rounding of printed times) [-]."""

MAX_RESAMPLED = MAX_SAMPLES
"""Most samples of a resampled record."""
MAX_DT_S = 10.0
"""Largest time step of a record [s]: a coarser one is no ground motion (and
typed in ms?)."""
MIN_DT_S = 1e-6
"""Smallest time step of a record [s] (1 MHz sampling)."""
MAX_RECORD_M_S2 = 1e6
"""Largest ground acceleration of a record [m/s^2], about 100,000 g: beyond
any earthquake or shock (a unit typed wrong), and far from overflow."""


_AT2_KEYED = re.compile(
    r"NPTS\s*=\s*(?P<npts>\S+?)\s*,?\s*DT\s*=\s*(?P<dt>[^\s,]+)", re.IGNORECASE
)
_AT2_LEGACY = re.compile(
    r"^\s*(?P<npts>\S+)\s+(?P<dt>\S+)\s+NPTS\s*,\s*DT\b", re.IGNORECASE
)
_AT2_UNITS = re.compile(r"\bIN\s+UNITS\s+OF\s+(?P<unit>\S+)", re.IGNORECASE)
_FORTRAN_NO_E = re.compile(r"^([+-]?(?:\d+\.?\d*|\.\d+))([+-]\d{1,3})$")
_GLUED = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][+-]?\d+|[+-]\d{2,3})?")
_TIME_NAMES = ("time", "t", "time_s", "t_s")
_ACC_NAMES = ("acc", "acceleration", "a", "ag", "a_g", "accel")
_UNIT_IN_NAME = re.compile(r"^(?P<base>.*?)\s*[\(\[](?P<unit>[^\)\]]*)[\)\]]\s*$")


@dataclass(frozen=True)
class Record:
    """A ground-acceleration record on a uniform time grid, in SI.

    Attributes
    ----------
    name : str
        What the record is: the ``.AT2`` title line (event, station,
        component), else the file name without its suffix.
    dt_s : float
        Time step [s].
    acceleration_m_s2 : ndarray, shape (npts,)
        Ground acceleration at ``t_k = k dt_s`` [m/s^2].
    source_units : str
        Unit of the file's values: ``"g"``, ``"m/s2"`` or ``"cm/s2"``.
    units_assumed : bool
        True when neither the file nor ``units`` said the unit (a CSV read
        as m/s^2 by default): the caller should say so.
    """

    name: str
    dt_s: float
    acceleration_m_s2: FloatArray
    source_units: str
    units_assumed: bool = False

    @property
    def time_s(self) -> FloatArray:
        """Sample times from the first sample, ``k dt_s`` [s]."""
        return np.arange(self.npts, dtype=np.float64) * np.float64(self.dt_s)

    @property
    def npts(self) -> int:
        """Number of samples."""
        return len(self.acceleration_m_s2)

    @property
    def duration_s(self) -> float:
        """Time from the first to the last sample [s]."""
        return (self.npts - 1) * self.dt_s


def _units_option(units: str | None) -> str | None:
    if units is None:
        return None
    unit = unit_name(units)
    if unit is None:
        raise UsageError(f"--units {units}: expected g or m/s2")
    return unit


def _conflict(where: str, file_unit: str, option: str) -> InputError:
    return InputError(
        [
            f"{where}: the file says {file_unit} but --units says {option}; "
            "ambiguous, so refused (drop --units or fix the file)"
        ]
    )


# --- reading ---------------------------------------------------------------


def read_record(
    path: str | Path,
    *,
    units: str | None = None,
    resample: bool | float = False,
    fmt: str = "auto",
) -> Record:
    """Read a ground-acceleration record (PEER ``.AT2`` or CSV).

    Parameters
    ----------
    path : str or Path
        The file; ``-`` is standard input.
    units : {"g", "m/s2"}, optional
        Unit of the values (``--units``). A file that names its unit must
        agree; a CSV that does not is read in m/s^2 unless this says g.
    resample : bool or float, optional
        A CSV with non-uniform time steps is refused unless this is true: then
        it is interpolated linearly onto a uniform grid, of this step [s] if a
        number, else of the median step. A uniform CSV is resampled only to a
        given step. Ignored for ``.AT2`` files, which are uniform.
    fmt : {"auto", "at2", "csv"}, optional
        File format; ``auto`` goes by the suffix (``.at2``, ``.csv``), else
        by the content (a PEER header has ``NPTS`` on its 4th line).

    Returns
    -------
    Record
        In SI, on a uniform grid.

    Raises
    ------
    InputError
        ``file:line:col: message`` for every problem with the file.
    UsageError
        A bad ``units``, ``resample`` or ``fmt`` argument.
    """
    option = _units_option(units)
    if fmt not in ("auto", "at2", "csv"):
        raise UsageError(f"unknown record format {fmt!r} (expected at2 or csv)")
    step = _resample_option(resample)
    name = display_name(path)
    if str(path) != "-" and Path(path).is_dir():
        raise InputError([f"{name}: is a directory, not a record file"])
    text = read_table_text(path, "record")
    if is_blank(text):
        raise InputError([f"{name}:1:1: empty record file"])
    stem = "stdin" if str(path) == "-" else Path(path).stem
    if fmt == "auto":
        suffix = Path(str(path)).suffix.lower()
        if suffix == ".at2":
            fmt = "at2"
        elif suffix == ".csv":
            fmt = "csv"
        else:
            head, at = head_lines(text, 4)
            if at < 0:
                head = text.splitlines()[:4]
            fmt = "at2" if len(head) >= 4 and "NPTS" in head[3].upper() else "csv"
    if fmt == "at2":
        return _read_at2(text, name, stem, option)
    return _read_csv(text, name, stem, option, step)


def _resample_option(resample: bool | float) -> float | bool:
    if isinstance(resample, bool):
        return resample
    step = float(resample)
    if not (math.isfinite(step) and step > 0):
        raise UsageError(f"--resample {resample}: the time step must be > 0 [s]")
    if not MIN_DT_S <= step <= MAX_DT_S:
        raise UsageError(
            f"--resample {step!r}: the time step must be from {MIN_DT_S:g} to "
            f"{MAX_DT_S:g} s"
        )
    return step


def read_at2(path: str | Path, *, units: str | None = None) -> Record:
    """Read a PEER NGA ``.AT2`` record (see :func:`read_record`)."""
    return read_record(path, units=units, fmt="at2")


def read_csv_record(
    path: str | Path, *, units: str | None = None, resample: bool | float = False
) -> Record:
    """Read a CSV record ``time, acceleration`` (see :func:`read_record`)."""
    return read_record(path, units=units, resample=resample, fmt="csv")


def _number(token: str) -> float:
    """A Fortran-formatted number: ``.998E-03``, ``1.0D-03``, ``1.234-105``."""
    try:
        return float(token)
    except ValueError:
        pass
    t = token.replace("D", "E").replace("d", "e")
    m = _FORTRAN_NO_E.match(t)
    if m:
        t = f"{m.group(1)}E{m.group(2)}"
    return float(t)  # ValueError for what is not a number


def _values(
    lines: list[str], first: int, name: str
) -> tuple[FloatArray, list[tuple[int, int]]]:
    """Every number from line ``first`` (0-based) on, with its (line, col)."""
    values: list[float] = []
    where: list[tuple[int, int]] = []
    for i in range(first, len(lines)):
        for m in re.finditer(r"\S+", lines[i]):
            token = m.group()
            try:
                values.append(_number(token))
                where.append((i + 1, m.start() + 1))
                continue
            except ValueError:
                pass
            # Fortran fields that fill their width run together: -.1E-03-.2E-03
            parts = list(_GLUED.finditer(token))
            if parts and "".join(p.group() for p in parts) == token:
                for p in parts:
                    values.append(_number(p.group()))
                    where.append((i + 1, m.start() + p.start() + 1))
                continue
            raise InputError(
                [f"{name}:{i + 1}:{m.start() + 1}: not a number: '{quote(token)}'"]
            )
    return np.array(values, dtype=np.float64), where


def _read_at2(text: str, name: str, stem: str, option: str | None) -> Record:
    lines, body_at = head_lines(text, 4)
    if body_at < 0:  # an odd line break in the header: every line the slow way
        lines = text.splitlines()
    if len(lines) < 4:
        raise InputError(
            [
                f"{name}:{len(lines)}:1: a PEER .AT2 file has 4 header lines "
                f"(got {len(lines)} lines)"
            ]
        )
    unit = _at2_unit(lines[2], name, option)
    npts, dt, npts_col = _at2_steps(lines[3], name)
    values = _at2_values(text, body_at, npts, npts_col, name)
    if npts < 2:
        raise InputError([f"{name}:4:{npts_col}: a record needs at least 2 samples"])
    si = values * UNIT_FACTORS[unit]
    _bounded(si, lambda k: _at2_where(text, k, name), name)
    title = lines[1].strip()
    return Record(name=title or stem, dt_s=dt, acceleration_m_s2=si, source_units=unit)


def _at2_unit(quantity: str, name: str, option: str | None) -> str:
    """The unit of the 3rd header line (``... IN UNITS OF G``), or ``option``."""
    upper = quantity.upper()
    for other, suffix in (("VELOCITY", ".VT2"), ("DISPLACEMENT", ".DT2")):
        if other in upper and "ACCELERATION" not in upper:
            raise InputError(
                [
                    f"{name}:3:1: this is a {other.lower()} time series "
                    f"({suffix}), not an acceleration record"
                ]
            )
    file_unit = None
    m = _AT2_UNITS.search(quantity)
    if m:
        file_unit = unit_name(m.group("unit").rstrip(".,"))
        if file_unit is None:
            raise InputError(
                [
                    f"{name}:3:{m.start('unit') + 1}: unknown units "
                    f"'{m.group('unit')}' (expected G, CM/S/S or M/S/S)"
                ]
            )
    if m and file_unit is not None and option is not None and file_unit != option:
        raise _conflict(f"{name}:3:{m.start('unit') + 1}", file_unit, option)
    unit = file_unit or option
    if unit is None:
        raise InputError(
            [
                f"{name}:3:1: no units on the 3rd header line (expected "
                "'ACCELERATION TIME SERIES IN UNITS OF G'); give --units"
            ]
        )
    return unit


def _at2_steps(header: str, name: str) -> tuple[int, float, int]:
    """NPTS, DT [s] and the column of NPTS on the 4th header line."""
    hm = _AT2_KEYED.search(header) or _AT2_LEGACY.search(header)
    if hm is None:
        raise InputError(
            [
                f"{name}:4:1: expected 'NPTS= n, DT= dt SEC' on the 4th header "
                "line of a PEER .AT2 file"
            ]
        )
    npts_text, dt_text = hm.group("npts").rstrip(","), hm.group("dt").rstrip(",")
    npts_col, dt_col = hm.start("npts") + 1, hm.start("dt") + 1
    if not re.fullmatch(r"\d+", npts_text):
        raise InputError(
            [f"{name}:4:{npts_col}: NPTS must be a whole number (got '{npts_text}')"]
        )
    if len(npts_text) > 9 or int(npts_text) > MAX_SAMPLES:
        raise InputError(
            [
                f"{name}:4:{npts_col}: NPTS = {float(npts_text):.3g} is more than "
                f"the {MAX_SAMPLES:,} samples a record may have"
            ]
        )
    try:
        dt = _number(dt_text)
    except ValueError:
        dt = math.nan
    if not (math.isfinite(dt) and dt > 0):
        raise InputError(
            [f"{name}:4:{dt_col}: DT must be a number > 0 [s] (got '{dt_text}')"]
        )
    if not MIN_DT_S <= dt <= MAX_DT_S:
        raise InputError([f"{name}:4:{dt_col}: {_dt_bounds(dt)}"])
    return int(npts_text), dt, npts_col


def _dt_bounds(dt: float) -> str:
    return (
        f"a time step of {dt:.3g} s is outside {MIN_DT_S:g} to {MAX_DT_S:g} s, "
        "the range of a ground record"
    )


def _at2_values(
    text: str, body_at: int, npts: int, npts_col: int, name: str
) -> FloatArray:
    """The NPTS values after the header: by numpy, else line by line to say where."""
    if body_at >= 0:
        fast = _fast_numbers(text[body_at:])
        if fast is not None and len(fast) == npts and np.all(np.isfinite(fast)):
            return fast
    lines = text.splitlines()
    values, where = _values(lines, 4, name)
    if len(values) != npts:
        raise InputError(
            [
                f"{name}:4:{npts_col}: NPTS={npts} but the file holds "
                f"{len(values)} values"
            ]
        )
    _finite(values, where, lines, name)
    return values


def _fast_numbers(body: str) -> FloatArray | None:
    """Every number of ``body``, white-space separated (Fortran ``D`` too).

    None when numpy's parser stops short of the end.
    """
    if is_blank(body):  # (np.fromstring reads "  " as [-1.0])
        return np.empty(0)
    if "D" in body or "d" in body:
        body = body.replace("D", "E").replace("d", "e")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # "could not be read to its end"
        try:
            return np.fromstring(body, sep=" ")
        except (ValueError, DeprecationWarning):
            return None


def _at2_where(text: str, k: int, name: str) -> tuple[int, int, str]:
    """Line, column and text of value ``k`` of an ``.AT2`` file (slow: errors only)."""
    lines = text.splitlines()
    _, where = _values(lines, 4, name)
    line, col = where[k]
    return line, col, lines[line - 1][col - 1 :].split()[0]


def _bounded(
    si: FloatArray, where: Callable[[int], tuple[int, int, str]], name: str
) -> None:
    """Refuse a record whose acceleration exceeds :data:`MAX_RECORD_M_S2`."""
    big = np.flatnonzero(np.abs(si) > MAX_RECORD_M_S2)
    if len(big):
        line, col, token = where(int(big[0]))
        raise InputError(
            [
                f"{name}:{line}:{col}: an acceleration of {abs(si[big[0]]):.3g} "
                f"m/s^2 ('{quote(token)}') is more than the {MAX_RECORD_M_S2:g} m/s^2 "
                "a ground record may have (a wrong unit?)"
            ]
        )


def _finite(
    values: FloatArray, where: list[tuple[int, int]], lines: list[str], name: str
) -> None:
    bad = np.flatnonzero(~np.isfinite(values))
    if len(bad):
        line, col = where[bad[0]]
        token = lines[line - 1][col - 1 :].split()[0]
        raise InputError(
            [f"{name}:{line}:{col}: not a finite number: '{quote(token)}'"]
        )


def _column(cell: str) -> tuple[str, str | None]:
    """Base name and unit of a column name: ``acc (g)`` -> (``acc``, ``g``)."""
    text = cell.strip()
    m = _UNIT_IN_NAME.match(text)
    if m:
        return m.group("base").strip().lower(), m.group("unit").strip()
    low = text.lower()
    for unit_text in ("_m_s2", "_cm_s2", "_g", "_gal"):
        if low.endswith(unit_text):
            return low[: -len(unit_text)], unit_text[1:]
    return low, None


_cols = column_of_cells


def _read_csv(
    text: str,
    name: str,
    stem: str,
    option: str | None,
    resample: bool | float,
) -> Record:
    line, header, start = header_row(text, name, "no header row (expected time,acc)")
    unit, assumed = _csv_unit(header, line, name, option)
    table = None if start < 0 else numeric_table(text, start, 2)
    if table is not None and (
        not np.all(np.isfinite(table)) or np.any(np.diff(table[:, 0]) <= 0)
    ):
        table = None  # the slow reading says where
    if table is None:
        table = _csv_cells(csv_rows(text.splitlines(), name)[1:], line, name)
    if len(table) < 2:
        raise InputError(
            [f"{name}:{line}:1: a record needs at least 2 samples (got {len(table)})"]
        )
    if len(table) > MAX_SAMPLES:
        raise InputError(
            [
                f"{name}:{line}:1: {len(table):,} samples, more than the "
                f"{MAX_SAMPLES:,} a record may have"
            ]
        )
    t, acc = table[:, 0], table[:, 1] * UNIT_FACTORS[unit]

    def where(k: int) -> tuple[int, int, str]:
        ln, row = csv_rows(text.splitlines(), name)[1 + k]
        return ln, _cols(row)[1], row[1].strip()

    _bounded(acc, where, name)
    dt, acc = _uniform(
        t, acc, resample, name, lambda: csv_rows(text.splitlines(), name)
    )
    return Record(
        name=stem,
        dt_s=dt,
        acceleration_m_s2=acc,
        source_units=unit,
        units_assumed=assumed,
    )


def _csv_unit(
    header: list[str], line: int, name: str, option: str | None
) -> tuple[str, bool]:
    """The unit of the acceleration column and whether it was assumed (m/s^2)."""
    cols = _cols(header)
    if len(header) != 2:
        raise InputError(
            [
                f"{name}:{line}:1: expected a header of 2 columns, time and "
                f"acceleration (got {len(header)}: "
                f"{quote(', '.join(h.strip() for h in header))})"
            ]
        )
    t_base, t_unit = _column(header[0])
    if t_base not in _TIME_NAMES or (t_unit is not None and t_unit.lower() != "s"):
        raise InputError(
            [
                f"{name}:{line}:{cols[0]}: the first column must be the time in "
                f"seconds, named 'time' or 'time (s)', in a header row "
                f"(got '{quote(header[0].strip())}')"
            ]
        )
    a_base, a_unit_text = _column(header[1])
    if a_base not in _ACC_NAMES:
        raise InputError(
            [
                f"{name}:{line}:{cols[1]}: the second column must be the "
                "acceleration, named 'acc', 'acc (g)' or 'acc (m/s2)' "
                f"(got '{quote(header[1].strip())}')"
            ]
        )
    file_unit = None
    if a_unit_text is not None:
        file_unit = unit_name(a_unit_text)
        if file_unit is None:
            raise InputError(
                [
                    f"{name}:{line}:{cols[1]}: unknown unit '{quote(a_unit_text)}' "
                    f"in '{quote(header[1].strip())}' (expected g or m/s2)"
                ]
            )
    if file_unit is not None and option is not None and file_unit != option:
        raise _conflict(f"{name}:{line}:{cols[1]}", file_unit, option)
    return file_unit or option or "m/s2", file_unit is None and option is None


def _csv_cells(data: list[tuple[int, list[str]]], line: int, name: str) -> FloatArray:
    """The (time, acceleration) rows, line by line: every error positioned."""
    if len(data) < 2:
        raise InputError(
            [f"{name}:{line}:1: a record needs at least 2 samples (got {len(data)})"]
        )
    table = np.empty((len(data), 2))
    for k, (ln, row) in enumerate(data):
        if len(row) != 2:
            raise InputError(
                [
                    f"{name}:{ln}:1: expected 2 values, time and acceleration "
                    f"(got {len(row)})"
                ]
            )
        for j, (cell, col) in enumerate(zip(row, _cols(row), strict=True)):
            try:
                v = float(cell)
            except ValueError:
                v = math.nan
                what = "not a number"
            else:
                what = "not a finite number"
            if not math.isfinite(v):
                raise InputError(
                    [f"{name}:{ln}:{col}: {what}: '{quote(cell.strip())}'"]
                )
            table[k, j] = v
    steps = np.diff(table[:, 0])
    if np.any(steps <= 0):
        k = int(np.flatnonzero(steps <= 0)[0]) + 1
        ln, row = data[k]
        raise InputError(
            [
                f"{name}:{ln}:{_cols(row)[0]}: the time must increase "
                f"({row[0].strip()} after {data[k - 1][1][0].strip()})"
            ]
        )
    return table


def _uniform(
    t: FloatArray,
    acc: FloatArray,
    resample: bool | float,
    name: str,
    rows: Callable[[], list[tuple[int, list[str]]]],
) -> tuple[float, FloatArray]:
    """The time step and the samples on a uniform grid (resampled if asked).

    ``rows`` gives the CSV rows with their lines (read only for a message).
    """
    steps = np.diff(t)
    dt = (t[-1] - t[0]) / (len(t) - 1)
    off = np.abs(t - (t[0] + dt * np.arange(len(t))))
    uniform = bool(np.all(off <= UNIFORM_RTOL * dt))
    if not uniform and resample is False:
        median = float(np.median(steps))
        # The first step off the median by more than the rounding of two
        # printed times; else (a slow drift) the sample farthest off the grid.
        off_steps = np.flatnonzero(np.abs(steps - median) > 2 * UNIFORM_RTOL * median)
        k = int(off_steps[0]) + 1 if len(off_steps) else int(np.argmax(off))
        ln, row = rows()[1 + k]
        raise InputError(
            [
                f"{name}:{ln}:{_cols(row)[0]}: non-uniform time step "
                f"({steps[k - 1]:g} s before this sample, median {median:g} s); "
                "give --resample to interpolate onto a uniform grid"
            ]
        )
    if uniform and isinstance(resample, bool):
        step = float(dt)
    else:
        step = float(np.median(steps)) if isinstance(resample, bool) else resample
        n = math.floor((t[-1] - t[0]) / step * (1 + 1e-12)) + 1
        if not 2 <= n <= MAX_RESAMPLED:
            ln = rows()[1][0]
            raise InputError(
                [
                    f"{name}:{ln}:1: resampling at {step:g} s gives "
                    f"{n:.3g} samples (need 2 to {MAX_RESAMPLED:,})"
                ]
            )
        acc = np.interp(t[0] + step * np.arange(n), t, acc)
    if not MIN_DT_S <= step <= MAX_DT_S:
        ln = rows()[1][0]
        raise InputError([f"{name}:{ln}:1: {_dt_bounds(step)}"])
    return step, acc
