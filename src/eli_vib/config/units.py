"""Acceleration units: their names, SI factors, and a number written with one.

Small on purpose: the platform models read ``0.3g`` with it, and the record
readers (:mod:`eli_vib.config.records`) load only for a record.
"""

from __future__ import annotations

import math
import re

from eli_vib import STANDARD_GRAVITY

UNIT_FACTORS: dict[str, float] = {"g": STANDARD_GRAVITY, "m/s2": 1.0, "cm/s2": 0.01}
"""SI factor of each accepted acceleration unit [m/s^2 per unit]."""

_UNIT_ALIASES = {
    "g": "g",
    "m/s2": "m/s2",
    "m/s^2": "m/s2",
    "m/s²": "m/s2",
    "m/s/s": "m/s2",
    "m/sec/sec": "m/s2",
    "m/sec2": "m/s2",
    "m/sec^2": "m/s2",
    "m_s2": "m/s2",
    "ms-2": "m/s2",
    "cm/s2": "cm/s2",
    "cm/s^2": "cm/s2",
    "cm/s²": "cm/s2",
    "cm/s/s": "cm/s2",
    "cm/sec/sec": "cm/s2",
    "cm/sec2": "cm/s2",
    "cm/sec^2": "cm/s2",
    "cm_s2": "cm/s2",
    "gal": "cm/s2",
}


def unit_name(text: str) -> str | None:
    """Canonical unit (``g``, ``m/s2``, ``cm/s2``) of a unit text, else None."""
    key = text.strip().lower().replace(" ", "")
    return _UNIT_ALIASES.get(key)


_NUMBER_AND_UNIT = re.compile(r"^\s*([-+0-9.eE]+)\s*(.*?)\s*$")


def acceleration_value(text: str, units: tuple[str, ...] = ("g", "m/s2")) -> float:
    """An acceleration written with or without its unit, in m/s^2 (nan if not).

    ``2.94`` and ``2.94 m/s2`` are m/s^2, ``0.3g`` is g: the unit names of
    :func:`unit_name`, of those in ``units``.
    """
    m = _NUMBER_AND_UNIT.match(text)
    if not m:
        return math.nan
    unit = unit_name(m.group(2)) if m.group(2) else "m/s2"
    if unit not in units:
        return math.nan
    try:
        return float(m.group(1)) * UNIT_FACTORS[unit]
    except ValueError:
        return math.nan
