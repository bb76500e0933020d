"""From the validated ``limits:`` input to the plain data of :mod:`checks`.

Also reads measured ground spectra from CSV files, with a line and column
for every error.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

import numpy as np

from eli_vib import checks, criteria
from eli_vib.errors import FieldError, InputError
from eli_vib.files import decode, read_bytes
from eli_vib.system import System

Loc = tuple[str | int, ...]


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
    rows = [
        (i + 1, row)
        for i, row in enumerate(csv.reader(io.StringIO(text)))
        if row and not row[0].lstrip().startswith("#")
    ]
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
            if j == 0 and not checks.is_band_centre(v):
                raise InputError(
                    [
                        f"{name}:{line}:{col}: {cell.strip()} Hz is not a "
                        "one-third-octave band centre "
                        "(1, 1.25, 1.6, 2, 2.5, 3.15, 4 ... Hz)"
                    ]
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


def _point(system: System, name: str, loc: Loc) -> np.ndarray:
    if name not in system.points:
        known = ", ".join(system.points) or "none defined"
        raise FieldError(loc, f"unknown point '{name}' (points: {known})")
    return system.points[name]


def _ground(
    g: Any, base_dir: Path, loc: Loc
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Band centres [Hz] and RMS ground velocity per axis [m/s]."""
    if g.curve is not None:
        lo, hi = criteria.curve_range_hz(g.curve)
        bands = criteria.third_octave_bands(lo, hi).nominal_hz
        level = criteria.criterion_velocity_rms(g.curve, bands)
        return bands, {a: level for a in g.axes}
    if g.bands is not None:
        for key, level in g.bands.items():
            missing = [a for a in g.axes if a not in level.model_fields_set]
            if missing:
                raise FieldError(
                    (*loc, "bands", key),
                    f"no ground level for axis {', '.join(missing)} "
                    f"(axes: {', '.join(g.axes)}); give it, 0 included, or "
                    "leave the axis out of 'axes'",
                )
            if not checks.is_band_centre(float(key)):
                raise FieldError(
                    (*loc, "bands", key),
                    f"{key} Hz is not a one-third-octave band centre "
                    "(1, 1.25, 1.6, 2, 2.5, 3.15, 4 ... Hz)",
                )
        pairs = sorted((float(k), v) for k, v in g.bands.items())
        bands = np.array([p[0] for p in pairs])
        return bands, {a: np.array([getattr(p[1], a) for p in pairs]) for a in g.axes}
    path = Path(g.spectrum)
    if not path.is_absolute():
        path = base_dir / path
    if not path.is_file():
        what = "is a directory" if path.is_dir() else "not found"
        raise FieldError((*loc, "spectrum"), f"spectrum file {path} {what}")
    bands, levels = read_spectrum_csv(path)
    missing = [a for a in g.axes if a not in levels]
    if missing:
        raise FieldError(
            (*loc, "spectrum"),
            f"spectrum file {path} has no column for axis {', '.join(missing)} "
            f"(axes: {', '.join(g.axes)})",
        )
    return bands, {a: levels[a] for a in g.axes}


def to_checks(limits: Any, system: System, base_dir: Path, base: Loc) -> checks.Limits:
    """Convert a validated :class:`eli_vib.model.Limits` to :class:`checks.Limits`.

    Parameters
    ----------
    limits : eli_vib.model.Limits
        Validated input.
    system : System
        The platform (for named points).
    base_dir : Path
        Directory that relative spectrum files are read from.
    base : tuple
        Location of the ``limits`` mapping in its file (for errors).

    Raises
    ------
    FieldError
        For unknown points or excitations that do not fit together.
    """
    from eli_vib.sweep import drives_from_excitations, ground_displacement, load_vector

    f = limits.frequency_hz
    ground: list[checks.GroundCheck] = []
    human: list[checks.HumanCheck] = []
    for i, rl in enumerate(limits.response):
        loc = (*base, "response", i)
        r = _point(system, rl.point, (*loc, "point"))
        if rl.ground is not None:
            bands, levels = _ground(rl.ground, base_dir, (*loc, "ground"))
            try:
                ground.append(
                    checks.GroundCheck(
                        point=rl.point,
                        r=r,
                        ground_axes=tuple(rl.ground.axes),
                        bands_hz=bands,
                        ground_rms=levels,
                        criterion=rl.criterion,
                        point_axes=tuple(rl.axes),
                        method=rl.method,
                    )
                )
            except ValueError as exc:
                raise FieldError((*loc, "ground"), str(exc)) from None
            continue
        exc_list = rl.excitation if isinstance(rl.excitation, list) else [rl.excitation]
        freqs = {e.frequency_hz for e in exc_list}
        if len(freqs) != 1:
            raise FieldError(
                (*loc, "excitation"),
                "all excitations of one comfort check must share frequency_hz "
                "(use one check per frequency)",
            )
        freq = freqs.pop()
        drives = drives_from_excitations(exc_list, system.points, (*loc, "excitation"))
        load = load_vector(drives)
        g = ground_displacement(drives, np.array([2 * np.pi * freq]))
        human.append(
            checks.HumanCheck(
                point=rl.point,
                r=r,
                frequency_hz=freq,
                load=load if np.any(load) else None,
                ground=None if g is None else g[0],
                weighting=rl.human.weighting,
                max_aw=rl.human.max_aw,
                **({} if rl.human.k is None else {"k": tuple(rl.human.k.array())}),
            )
        )
    static = limits.static
    return checks.Limits(
        frequency_min_hz=None if f is None else f.min,
        frequency_max_hz=None if f is None else f.max,
        modes=tuple(
            checks.ModeLimit(mode=m.mode, label=m.label, min_hz=m.min, max_hz=m.max)
            for m in limits.modes
        ),
        avoid=tuple(
            checks.AvoidBand(name=a.name, frequency_hz=a.frequency_hz, margin=a.margin)
            for a in limits.avoid
        ),
        separation_min_ratio=None
        if limits.separation is None
        else limits.separation.min_ratio,
        decoupling_min_energy=None
        if limits.decoupling is None
        else limits.decoupling.min_energy,
        max_deflection=None if static is None else static.max_deflection,
        no_tension=False if static is None else static.no_tension,
        ground=tuple(ground),
        human=tuple(human),
    )
