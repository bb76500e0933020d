"""PSD inputs of ``eli-vib random``: CSV files, breakpoint tables, flags, the section.

A PSD file is a CSV with a header row, then frequency [Hz] and PSD columns
(``#`` starts a comment line). Its unit is ``g2/Hz``, ``(m/s2)2/Hz`` (also
written ``m2/s4/Hz``) or ``N2/Hz``, from the option or from the PSD column's
name (``psd [g2/Hz]``); the two must agree. A table is ``[[f_hz, psd],
...]``. Frequencies must be > 0 and increasing, values finite and >= 0.
Every problem is one line with the file, line and column (or the field).

Until :class:`~eli_vib.design.Design` carries the ``random:`` section, it
is read here from the platform file (:func:`from_section`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from eli_vib import AXES, STANDARD_GRAVITY
from eli_vib.config.bounds import MAX_FREQUENCY_HZ
from eli_vib.config.build import unknown_point
from eli_vib.config.tables import column_of_cells, csv_rows, header_row, read_table_text
from eli_vib.design import Design
from eli_vib.errors import FieldError, InputError, UsageError
from eli_vib.files import display_name, read_bytes
from eli_vib.physics import random_vibration as rv
from eli_vib.physics.criteria import third_octave_bands
from eli_vib.physics.random_vibration import PsdInput

UNITS: dict[str, tuple[str, float]] = {
    "g2/hz": ("base", STANDARD_GRAVITY**2),
    "g^2/hz": ("base", STANDARD_GRAVITY**2),
    "g²/hz": ("base", STANDARD_GRAVITY**2),
    "(m/s2)2/hz": ("base", 1.0),
    "(m/s^2)^2/hz": ("base", 1.0),
    "(m/s²)²/hz": ("base", 1.0),
    "m2/s4/hz": ("base", 1.0),
    "m^2/s^4/hz": ("base", 1.0),
    "n2/hz": ("force", 1.0),
    "n^2/hz": ("force", 1.0),
    "n²/hz": ("force", 1.0),
}
"""Accepted PSD units (lower case, no spaces): (input kind, SI factor)."""

UNIT_NAMES = "g2/Hz, (m/s2)2/Hz, m2/s4/Hz, N2/Hz"

MAX_PSD_ROWS = 1_000_000
"""Most rows of a PSD file."""


def unit_key(text: str) -> str | None:
    """The canonical key of a PSD unit text, or None."""
    key = text.strip().lower().replace(" ", "")
    return key if key in UNITS else None


def _header_unit(cell: str) -> str | None:
    """The unit a PSD column's name states: ``psd [g2/Hz]``, ``S (N2/Hz)``."""
    low = cell.strip()
    for opener in ("[", "("):
        i = low.find(opener)
        while i >= 0:
            key = unit_key(low[i + 1 :].rstrip("])").strip())
            if key:
                return key
            i = low.find(opener, i + 1)
    return None


MIN_PSD_HZ = 1e-4
"""Lowest frequency of a PSD row [Hz] (a period of about three hours: below
any floor or vehicle vibration; the velocity and displacement PSDs divide by
``(2 pi f)^2`` and ``(2 pi f)^4``)."""
MAX_PSD = 1e20
"""Largest PSD value in the file's units: far above any real input, far
below overflow of its integral."""


def table_problem(f: np.ndarray, s: np.ndarray) -> tuple[int, int, str] | None:
    """The first reason a PSD is unusable: (row, column, message), or None.

    Fewer than 2 rows, a frequency not finite or outside
    [:data:`MIN_PSD_HZ`, ``MAX_FREQUENCY_HZ``], frequencies not increasing,
    a PSD value not finite, negative or above :data:`MAX_PSD`.
    """
    if f.size < 2:
        return 0, 0, f"a PSD needs at least 2 rows (got {f.size})"
    bad = np.flatnonzero(~np.isfinite(f) | (f <= 0))
    if bad.size:
        k = int(bad[0])
        return k, 0, f"frequency must be > 0 Hz (got {f[k]:g})"
    bad = np.flatnonzero((f < MIN_PSD_HZ) | (f > MAX_FREQUENCY_HZ))
    if bad.size:
        k = int(bad[0])
        return (
            k,
            0,
            f"frequency must be from {MIN_PSD_HZ:g} to {MAX_FREQUENCY_HZ:g} Hz "
            f"(got {f[k]:g})",
        )
    bad = np.flatnonzero(np.diff(f) <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        return k, 0, f"frequencies must increase ({f[k]:g} Hz after {f[k - 1]:g} Hz)"
    bad = np.flatnonzero(~np.isfinite(s) | (s < 0) | (s > MAX_PSD))
    if bad.size:
        k = int(bad[0])
        return k, 1, f"PSD must be from 0 to {MAX_PSD:g} (got {s[k]:g})"
    return None


def check_table(f: np.ndarray, s: np.ndarray, where: Callable[[int, int], str]) -> None:
    """Refuse a PSD that is not usable; ``where(row, column)`` positions it.

    Raises
    ------
    InputError
        The first problem of :func:`table_problem`.
    """
    problem = table_problem(f, s)
    if problem is not None:
        row, col, message = problem
        raise InputError([f"{where(row, col)}: {message}"])


def read_psd_csv(
    path: str | Path, units: str | None, kind: str | None = None
) -> tuple[np.ndarray, np.ndarray, str]:
    """A PSD CSV file: frequencies [Hz], values as written, and the unit key.

    ``kind`` (``"base"`` or ``"force"``): what the PSD must be; a header
    that says the other is refused at its column.
    """
    name = display_name(path)
    text = read_table_text(path, "PSD file")
    line, header, _ = header_row(text, name, "no header row (expected frequency,psd)")
    if len(header) < 2:
        raise InputError(
            [f"{name}:{line}:1: the header needs two columns: frequency [Hz], PSD"]
        )
    stated = _header_unit(header[1])
    option = None if units is None else unit_key(units)
    if units is not None and option is None:
        raise UsageError(f"unknown PSD units '{units}' (use {UNIT_NAMES})")
    if stated and option and UNITS[stated] != UNITS[option]:
        raise InputError(
            [
                f"{name}:{line}:{column_of_cells(header)[1]}: the column says "
                f"{header[1].strip()!r} but the units given are {units}"
            ]
        )
    unit = stated or option
    if kind is not None and stated and UNITS[stated][0] != kind:
        want = (
            "a floor acceleration (g2/Hz or (m/s2)2/Hz)"
            if kind == "base"
            else ("a force (N2/Hz)")
        )
        raise InputError(
            [
                f"{name}:{line}:{column_of_cells(header)[1]}: the column says "
                f"{header[1].strip()!r}, but this PSD must be {want}"
            ]
        )
    if unit is None:
        raise InputError(
            [
                f"{name}:{line}:{column_of_cells(header)[1]}: say the PSD's units: "
                f"name the column like 'psd [g2/Hz]' or give them ({UNIT_NAMES})"
            ]
        )
    rows = csv_rows(text.splitlines(), name)[1:]
    if len(rows) > MAX_PSD_ROWS:
        raise InputError([f"{name}:{line}:1: more than {MAX_PSD_ROWS:,} rows"])
    values = np.empty((len(rows), 2))
    for k, (ln, cells) in enumerate(rows):
        cols = column_of_cells(cells)
        if len(cells) != 2:
            raise InputError(
                [
                    f"{name}:{ln}:1: expected 2 columns (frequency, PSD), "
                    f"got {len(cells)}"
                ]
            )
        for j in range(2):
            try:
                values[k, j] = float(cells[j])
            except ValueError:
                raise InputError(
                    [f"{name}:{ln}:{cols[j]}: not a number: {cells[j].strip()!r}"]
                ) from None

    def where(k: int, j: int) -> str:
        if not rows:
            return f"{name}:{line}:1"
        ln, cells = rows[min(k, len(rows) - 1)]
        return f"{name}:{ln}:{column_of_cells(cells)[j]}"

    check_table(values[:, 0], values[:, 1], where)
    return values[:, 0], values[:, 1], unit


def _axis(text: str) -> int:
    key = text.strip().upper()
    if key not in ("X", "Y", "Z"):
        raise UsageError(f"--psd-axis must be X, Y or Z (got '{text}')")
    return ("X", "Y", "Z").index(key)


def from_flags(
    psd: Sequence[Any], psd_axis: Sequence[str], psd_units: Sequence[str]
) -> list[PsdInput]:
    """Floor PSD inputs of ``--psd FILE --psd-axis Z --psd-units g2/Hz``.

    ``psd`` items are CSV paths (or, from Python, tables ``[[f, psd], ...]``
    in the given units); ``psd_axis`` one per PSD (Z when a single PSD has
    none); ``psd_units`` none, one for all or one per PSD.
    """
    if not psd:
        return []
    if psd_axis and len(psd_axis) != len(psd):
        raise UsageError(
            f"{len(psd)} --psd but {len(psd_axis)} --psd-axis: give one axis per PSD"
        )
    if not psd_axis and len(psd) > 1:
        raise UsageError("several --psd: give --psd-axis for each (X, Y or Z)")
    if len(psd_units) not in (0, 1, len(psd)):
        raise UsageError(
            f"{len(psd)} --psd but {len(psd_units)} --psd-units: give one for all "
            "or one per PSD"
        )
    axes = [_axis(a) for a in psd_axis] or [2]
    seen: set[int] = set()
    out = []
    for k, (item, ax) in enumerate(zip(psd, axes, strict=True)):
        if ax in seen:
            raise UsageError(
                f"--psd-axis {'XYZ'[ax]} given twice: one PSD per axis "
                "(the axes are uncorrelated)"
            )
        seen.add(ax)
        units = psd_units[k if len(psd_units) > 1 else 0] if psd_units else None
        if isinstance(item, (str, Path)):
            f, s, unit = read_psd_csv(item, units, "base")
            label = f"floor {'XYZ'[ax]} ({display_name(item)})"
        else:
            f, s, unit = _api_table(item, units, k)
            label = f"floor {'XYZ'[ax]}"
        kind, factor = UNITS[unit]
        if kind != "base":
            raise UsageError(
                f"--psd-units {units or unit}: a floor PSD is in g2/Hz or (m/s2)2/Hz"
            )
        out.append(PsdInput("base", ax, f, s * factor, label=label))
    return out


def _api_table(
    item: Any, units: str | None, k: int
) -> tuple[np.ndarray, np.ndarray, str]:
    """A table ``[[f, psd], ...]`` given to :func:`eli_vib.api.random`."""
    try:
        table = np.asarray(item, dtype=float)
    except (TypeError, ValueError):
        raise UsageError(
            f"psd[{k}]: a CSV path or a table [[f_hz, psd], ...]"
        ) from None
    if table.ndim != 2 or table.shape[1] != 2:
        raise UsageError(f"psd[{k}]: a table needs rows [f_hz, psd]")
    key = None if units is None else unit_key(units)
    if key is None:
        raise UsageError(f"psd[{k}]: give psd_units ({UNIT_NAMES})")

    def where(row: int, col: int) -> str:
        return f"psd[{k}][{row}][{col}]"

    try:
        check_table(table[:, 0], table[:, 1], where)
    except InputError as exc:
        raise UsageError(exc.lines[0]) from None
    return table[:, 0].copy(), table[:, 1].copy(), key


def from_section(
    path: str | None, design: Design
) -> tuple[list[PsdInput], float | None, list[str]]:
    """The ``random:`` section of a platform file: inputs, duration, files read.

    Empty inputs when the file has none (or there is no file).
    """
    if path is None or path == "-" or not Path(path).is_file():
        return [], None, []
    if b"random" not in read_bytes(path):  # no section, surely: no YAML parse
        return [], None, []
    # deferred: PyYAML and pydantic only for a platform relying on its section
    from eli_vib.config import loader
    from eli_vib.config.models import RandomSection

    doc = loader.load_document(path)
    if not isinstance(doc.data, dict) or doc.data.get("random") is None:
        return [], None, []
    section = loader.validate(RandomSection, doc, ("random",))
    base_dir = Path(path).parent
    seen: dict[str, int] = {}
    out: list[PsdInput] = []
    files: list[str] = []
    for i, inp in enumerate(section.inputs):
        loc: tuple[str | int, ...] = ("random", "inputs", i)
        key = inp.axis or f"F{inp.force}"
        if inp.axis and key in seen:
            raise InputError(
                [
                    doc.error(
                        (*loc, "axis"),
                        f"axis {key} given twice (inputs[{seen[key]}] has it): one "
                        "PSD per axis, the axes are uncorrelated",
                    )
                ]
            )
        seen[key] = i
        f, s, unit = _section_psd(doc, inp.psd, (*loc, "psd"), base_dir, files)
        kind, factor = UNITS[unit]
        want = "base" if inp.axis else "force"
        if kind != want:
            raise InputError(
                [
                    doc.error(
                        (*loc, "psd", "units"),
                        "a floor PSD is in g2/Hz or (m/s2)2/Hz"
                        if want == "base"
                        else "a force PSD is in N2/Hz",
                    )
                ]
            )
        if inp.axis:
            ax = ("X", "Y", "Z").index(inp.axis)
            out.append(PsdInput("base", ax, f, s * factor, label=f"floor {inp.axis}"))
            continue
        r, where = _force_point(doc, inp.at, design, (*loc, "at"))
        ax = AXES.index(inp.force or "z")
        out.append(
            PsdInput("force", ax, f, s * factor, r=r, label=f"F{inp.force} at {where}")
        )
    return out, section.duration, files


def _force_point(
    doc: Any, at: Any, design: Design, loc: tuple[str | int, ...]
) -> tuple[np.ndarray | None, str]:
    if at is None:
        return None, "the CM"
    if isinstance(at, str):
        points = design.system.points
        if at not in points:
            raise InputError([doc.error(loc, unknown_point(at, points))])
        return np.asarray(points[at], dtype=float), at
    r = np.asarray(at, dtype=float)
    return r, "[" + ", ".join(f"{v:g}" for v in r) + "]"


def _section_psd(
    doc: Any,
    spec: Any,
    loc: tuple[str | int, ...],
    base_dir: Path,
    files: list[str],
) -> tuple[np.ndarray, np.ndarray, str]:
    """One ``psd:`` entry of the section: its file or table, and unit."""
    if spec.file is not None:
        file = Path(spec.file)
        file = file if file.is_absolute() else base_dir / file
        if not file.is_file():
            raise InputError(
                [doc.error((*loc, "file"), f"no such PSD file: {spec.file}")]
            )
        files.append(str(file))
        return read_psd_csv(file, spec.units)
    rows = spec.table
    for k, row in enumerate(rows):
        if len(row) != 2:
            raise InputError(
                [
                    doc.error(
                        (*loc, "table", k),
                        f"a row is [f_hz, psd] (got {len(row)} values)",
                    )
                ]
            )
    if spec.units is None:
        raise InputError([doc.error(loc, f"give 'units' of the table ({UNIT_NAMES})")])
    table = np.asarray(rows, dtype=float).reshape(-1, 2)

    def where(row: int, col: int) -> str:
        return doc.error((*loc, "table", row, col), "").rstrip(": ").rstrip()

    check_table(table[:, 0], table[:, 1], where)
    return table[:, 0], table[:, 1], str(unit_key(spec.units))


def ground_band_velocity(
    spec: Any, base_dir: Path, loc: tuple[str | int, ...]
) -> tuple[np.ndarray, np.ndarray]:
    """One-third-octave RMS floor velocity of a floor acceleration PSD.

    For ``limits.response[*].ground: {psd: {...}}`` (a :class:`PsdSpec`):
    ``v_band = sqrt(integral_band S_a(f) / (2 pi f)^2 df)``, the PSD log-log
    between its rows, over the bands that lie wholly within its range.

    Returns
    -------
    nominal_hz, velocity_rms : ndarray, shape (n_bands,)
        The bands' nominal centres [Hz] and the floor's RMS velocity [m/s].

    Raises
    ------
    FieldError
        At ``loc`` (the ``psd`` entry): a bad table, a force unit, a PSD
        that spans no whole band, a missing file.
    InputError
        A bad CSV file (positioned in it).
    """
    if spec.file is not None:
        file = Path(spec.file)
        file = file if file.is_absolute() else base_dir / file
        if not file.is_file():
            raise FieldError((*loc, "file"), f"no such PSD file: {spec.file}")
        f, s, unit = read_psd_csv(file, spec.units)
    else:
        if spec.units is None:
            raise FieldError(loc, f"give 'units' of the table ({UNIT_NAMES})")
        rows = spec.table
        for k, row in enumerate(rows):
            if len(row) != 2:
                raise FieldError((*loc, "table", k), "a row is [f_hz, psd]")
        table = np.asarray(rows, dtype=float).reshape(-1, 2)
        f, s = table[:, 0], table[:, 1]
        problem = table_problem(f, s)
        if problem is not None:
            row, col, message = problem
            raise FieldError((*loc, "table", row, col), message)
        unit = str(unit_key(spec.units))
    kind, factor = UNITS[unit]
    if kind != "base":
        raise FieldError((*loc, "units"), "a floor PSD is in g2/Hz or (m/s2)2/Hz")
    bands = third_octave_bands(float(f[0]), float(f[-1]))
    whole = (bands.lower_hz >= f[0]) & (bands.upper_hz <= f[-1])
    if not whole.any():
        raise FieldError(
            loc,
            f"the PSD ({f[0]:g} to {f[-1]:g} Hz) spans no whole one-third-octave band",
        )
    lower, upper = bands.lower_hz[whole], bands.upper_hz[whole]
    grid = rv.integration_grid(
        float(f[0]), float(f[-1]), [], [], np.r_[f, lower, upper]
    )
    velocity_psd = rv.loglog_psd(f, s * factor, grid) / (2 * np.pi * grid) ** 2
    return bands.nominal_hz[whole], rv.band_rms(grid, velocity_psd[None], lower, upper)[
        0
    ]


__all__ = [
    "UNITS",
    "check_table",
    "from_flags",
    "from_section",
    "ground_band_velocity",
    "read_psd_csv",
    "table_problem",
    "unit_key",
]
