"""Measured ground spectra from CSV (``band_hz, x, y, z``), every error positioned."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from eli_vib.errors import InputError
from eli_vib.files import decode, read_bytes
from eli_vib.physics.criteria import is_band_centre, not_band_centre


def read_spectrum_csv(path: Path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Read a ground spectrum: columns ``band_hz, x, y, z`` (RMS velocity [m/s]).

    A header row is required; ``#`` starts a comment line. Missing axis
    columns mean no vibration along that axis.

    Raises
    ------
    InputError
        With ``file:line:col`` of the bad cell.
    """
    name = str(path)
    text = decode(read_bytes(path), name, "CSV text")
    rows = []
    # One physical line is one row (a stray CR or a quote cannot make a row
    # span lines), so every message has the line it is about.
    for i, text_line in enumerate(text.splitlines()):
        try:
            row = next(csv.reader([text_line]), [])
        except csv.Error as exc:
            raise InputError([f"{name}:{i + 1}:1: not a CSV row ({exc})"]) from None
        if row and not row[0].lstrip().startswith("#"):
            rows.append((i + 1, row))
    if not rows:
        raise InputError([f"{name}:1:1: empty spectrum file"])
    line, header = rows[0]
    cols = [h.strip().lower() for h in header]
    if not cols or cols[0] not in ("band_hz", "frequency_hz", "f_hz"):
        raise InputError([f"{name}:{line}:1: the first column must be 'band_hz'"])
    for j, c in enumerate(cols[1:], start=1):
        if c not in ("x", "y", "z"):
            col = 1 + sum(len(h) + 1 for h in header[:j])
            raise InputError(
                [
                    f"{name}:{line}:{col}: unknown column '{header[j].strip()}' "
                    "(expected x, y, z)"
                ]
            )
    bands: list[float] = []
    values: dict[str, list[float]] = {c: [] for c in cols[1:]}
    for line, row in rows[1:]:
        if len(row) != len(cols):
            raise InputError(
                [f"{name}:{line}:1: expected {len(cols)} values (got {len(row)})"]
            )
        for j, cell in enumerate(row):
            col = 1 + sum(len(h) + 1 for h in row[:j])
            try:
                v = float(cell)
            except ValueError:
                v = float("nan")
            if not np.isfinite(v) or v < 0 or (j == 0 and v == 0):
                what = (
                    "a band centre > 0 [Hz]" if j == 0 else "an RMS velocity >= 0 [m/s]"
                )
                raise InputError(
                    [f"{name}:{line}:{col}: must be {what} (got '{cell.strip()}')"]
                )
            if j == 0 and not is_band_centre(v):
                raise InputError(
                    [f"{name}:{line}:{col}: {not_band_centre(cell.strip())}"]
                )
            if j == 0:
                bands.append(v)
            else:
                values[cols[j]].append(v)
    if not bands:
        raise InputError([f"{name}:{rows[0][0]}:1: no data rows"])
    if np.any(np.diff(bands) <= 0):
        raise InputError([f"{name}:1:1: band centres must be in ascending order"])
    return np.array(bands), {k: np.array(v) for k, v in values.items()}
