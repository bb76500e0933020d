"""``sweep --at-hz`` / ``--at-rpm``: the response at operating frequencies only.

Kept off the sweep's machinery (no grid, no peak search, no rich off a
terminal): about the cost of ``modal``. :func:`operating` is the entry
point; ``api.sweep(..., at_hz=...)`` comes here too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

from eli_vib.analysis.modal import analyse
from eli_vib.analysis.operating import OperatingResult
from eli_vib.analysis.operating import operating as solve
from eli_vib.api._common import (
    Guard,
    Note,
    Source,
    file_of,
    no_guard,
    refuse_unstable,
    tell,
    warn,
)
from eli_vib.api._modal import load
from eli_vib.config.bounds import MAX_FREQUENCY_HZ
from eli_vib.config.build import SweepOptions, check_sweep_options, sweep_drives
from eli_vib.design import Design
from eli_vib.errors import UsageError
from eli_vib.report.common import to_json
from eli_vib.report.operating import operating_csv, operating_document, operating_table


class OperatingRun:
    """The result of :func:`operating` (``sweep`` with ``at_hz`` or ``at_rpm``).

    Attributes
    ----------
    design : Design
        The platform.
    result : OperatingResult
        The complex response, points and supports at each frequency.
    inputs : tuple of str or None
        The files read (an output must not replace them).
    """

    def __init__(
        self, design: Design, result: OperatingResult, inputs: tuple[str | None, ...]
    ) -> None:
        self.design, self.result, self.inputs = design, result, inputs

    @property
    def source(self) -> str:
        """Where the design came from."""
        return self.design.source

    def to_json(self) -> str:
        """The JSON document: ``operating: [{frequency_hz, response, ...}]``."""
        return to_json(operating_document(self.result, self.source))

    def to_csv(self) -> str:
        """One row per frequency: each DOF's amplitude and phase."""
        return operating_csv(self.result)

    def to_table(self, color: bool | None = None) -> str:
        """The tables: each DOF, point and support at each frequency."""
        name = self.design.system.name
        return operating_table(self.result, self.source, name, color=color)

    def plot(self, path: str | Path, what: str = "dof", phase: bool = False) -> None:
        """Refused: a picture needs a frequency range."""
        raise UsageError(
            "--plot draws a sweep over a range: drop --at-hz/--at-rpm (a sweep's "
            "table and picture mark the excitations' frequency_hz)"
        )


MAX_OPERATING = 10_000
"""At most this many operating frequencies in one run."""


Values = Sequence[float] | str
"""Frequencies or speeds: numbers, or the command line's ``"25,50"``."""


def _numbers(flag: str, values: Values) -> list[float]:
    """``values`` as floats (``"25,50"`` split at commas), or one error line."""
    if not isinstance(values, str):
        return [float(v) for v in values]
    out = []
    for text in values.split(","):
        try:
            out.append(float(text))
        except ValueError:
            raise UsageError(
                f"{flag} {values}: not a number: '{text.strip()}' (give e.g. 25,50)"
            ) from None
    return out


def operating_hz(at_hz: Values | None, at_rpm: Values | None) -> list[float]:
    """The frequencies [Hz] of ``--at-hz`` or ``--at-rpm`` (checked)."""
    if at_hz is not None and at_rpm is not None:
        raise UsageError("give one of --at-hz and --at-rpm")
    flag, given, scale = (
        ("--at-hz", at_hz, 1.0) if at_hz is not None else ("--at-rpm", at_rpm, 60.0)
    )
    assert given is not None
    values = _numbers(flag, given)
    if not 1 <= len(values) <= MAX_OPERATING:
        raise UsageError(f"{flag}: give 1 to {MAX_OPERATING} values")
    for v in values:
        f = v / scale
        if not (math.isfinite(f) and 0 < f <= MAX_FREQUENCY_HZ):
            top = MAX_FREQUENCY_HZ * scale
            raise UsageError(
                f"{flag}: each value must be > 0 and <= {top:g} (got {v:g})"
            )
    return [v / scale for v in values]


def operating_run(
    source: Source,
    opt: SweepOptions,
    at_hz: list[float],
    from_rpm: bool,
    guard: Guard,
    note: Note,
) -> OperatingRun:
    """``sweep --at-hz``: the response at the given frequencies only."""
    design = load(source, note=note)
    inputs = (file_of(source),)
    guard(inputs)
    drives = sweep_drives(design, opt, note=note)  # checks the flags first
    modes = analyse(design.system, design.damping)
    refuse_unstable(modes, "steady harmonic")
    result = solve(design, drives, at_hz, modes, from_rpm=from_rpm)
    tell(note, result.warnings)
    return OperatingRun(design, result, inputs)


def operating(
    source: Source = None,
    *,
    at_hz: Values | None = None,
    at_rpm: Values | None = None,
    torque: str | None = None,
    force: str | None = None,
    at: str | None = None,
    base: str | None = None,
    base_input: str | None = None,
    amplitude: float = 1.0,
    f_from_hz: float | None = None,
    f_to_hz: float | None = None,
    points: int | None = None,
    log: bool = True,
    supports: bool = False,
    max_output: str | int | None = None,
    fmt: str = "json",
    guard: Guard = no_guard,
    note: Note = warn,
) -> OperatingRun:
    """The harmonic response at given frequencies (``eli-vib sweep --at-hz``).

    Parameters
    ----------
    source : str, pathlib.Path, Design or None
        The platform (see :func:`eli_vib.load`).
    at_hz, at_rpm : sequence of float or str
        The frequencies [Hz] or shaft speeds [rev/min] (one of the two);
        a string is the command line's ``"25,50"``.
    torque, force, at, base, base_input, amplitude
        One excitation, as :func:`eli_vib.api.sweep`; none: the file's
        ``excitations:`` (an unbalance's force is ``U omega^2`` at each).
    f_from_hz, f_to_hz, points : optional
        The grid of a sweep: refused here (the frequencies are given).
    log, supports, max_output, fmt
        ``sweep``'s other options, taken so that the command line passes
        them all: no effect (every support is in the output, which is small).
    guard, note : callable
        As :func:`eli_vib.api.sweep`.

    Returns
    -------
    OperatingRun
        ``.result`` is the :class:`~eli_vib.analysis.operating.OperatingResult`.
    """
    if at_hz is None and at_rpm is None:
        raise UsageError("give --at-hz or --at-rpm")
    if f_from_hz is not None or f_to_hz is not None or points is not None:
        raise UsageError(
            "--at-hz/--at-rpm give the frequencies: drop --from/--to/--points"
        )
    at_list = operating_hz(at_hz, at_rpm)
    opt = SweepOptions(torque, force, at, base, base_input, amplitude)
    check_sweep_options(opt)  # the excitation flags, before the file is read
    return operating_run(source, opt, at_list, at_rpm is not None, guard, note)
