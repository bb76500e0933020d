"""``sweep``: the harmonic response of a platform over frequency."""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, overload

from eli_vib.analysis.modal import analyse
from eli_vib.analysis.sweep import SweepResult
from eli_vib.analysis.sweep import sweep as sweep_analysis
from eli_vib.api._common import (
    Guard,
    Note,
    Source,
    file_of,
    no_guard,
    parse_size,
    refuse_size,
    refuse_unstable,
    tell,
    warn,
)
from eli_vib.api._modal import load
from eli_vib.api._operating import OperatingRun, operating_hz, operating_run
from eli_vib.config.build import SweepOptions, sweep_drives, sweep_grid
from eli_vib.design import Design, Drive
from eli_vib.errors import UsageError
from eli_vib.physics.unbalance import speed_range
from eli_vib.report import figures
from eli_vib.report import sweep as report
from eli_vib.report.common import to_json


@dataclass
class SweepRun:
    """The result of :func:`sweep`."""

    design: Design
    """The platform."""
    result: SweepResult
    """Response, transmissibilities, points, supports and peaks over the grid."""
    inputs: tuple[str | None, ...]
    """The files read (an output must not replace them)."""
    supports: bool = False
    """Whether the JSON holds each support's stroke and force."""
    mode_labels: tuple[str, ...] = ()
    """The modes' labels (written beside f1 ... f6 in the picture)."""
    operating_hz: dict[str, float] = field(default_factory=dict)
    """Operating frequencies marked in the picture (name -> Hz): none from a
    platform file alone; ``charts_response.operating_frequencies(limits)``."""

    @property
    def source(self) -> str:
        """Where the design came from."""
        return self.design.source

    def to_json(self) -> str:
        """The JSON document of ``eli-vib sweep --format json``."""
        payload = report.sweep_payload(self.result, self.source, supports=self.supports)
        return to_json(payload)

    def to_csv(self) -> str:
        """One row per frequency (``--format csv``)."""
        return report.sweep_csv(self.result)

    def iter_json(self) -> Iterator[str]:
        """:meth:`to_json` in pieces, made as they are written (same bytes)."""
        return report.sweep_json(self.result, self.source, supports=self.supports)

    def iter_csv(self) -> Iterator[str]:
        """:meth:`to_csv` in pieces, made as they are written (same bytes)."""
        return report.sweep_csv_chunks(self.result)

    def to_table(self, color: bool | None = None) -> str:
        """The summary table of ``eli-vib sweep``."""
        name = self.design.system.name
        return report.sweep_table(self.result, self.source, name, color=color)

    def figure(
        self,
        what: str = "dof",
        phase: bool = False,
        operating_hz: Mapping[str, float] | None = None,
    ) -> Any:
        """The sweep's picture as a matplotlib Figure (see :meth:`plot`)."""
        from eli_vib.report.charts_response import sweep_figure  # deferred: drawing

        r = self.result
        labels = list(dict.fromkeys(d.label for d in r.drives))  # an unbalance once
        what_drives = ", ".join(labels) if len(labels) <= 3 else f"{len(labels)} loads"
        title = f"{self.design.title}: {what_drives}"
        marks = dict(self.operating_hz if operating_hz is None else operating_hz)
        if r.operating is not None:  # the excitations' frequency_hz
            for f in r.operating.frequency_hz:
                marks.setdefault(f"operating {f:.4g} Hz", float(f))
        return sweep_figure(
            r,
            title,
            self.source,
            what=what,
            phase=phase,
            mode_labels=self.mode_labels,
            operating_hz=marks,
        )

    def plot(self, path: str | Path, what: str = "dof", phase: bool = False) -> None:
        """Draw the sweep to ``path`` (.png or .svg); needs ``eli-vib[plot]``.

        ``what``: ``"dof"`` the six DOF (translations and rotations on
        separate axes, per unit input for a unit load, transmissibility for a
        floor input), ``"points"`` each named point's displacement per axis,
        ``"supports"`` each support's stroke and force; natural frequencies
        labelled, :attr:`operating_hz` marked; ``phase``: phase axes too.
        """
        figures.plot_format(path)  # a bad suffix before anything is drawn
        figures.save(self.figure(what, phase), path)


def _refuse_one_frequency(
    f_from_hz: float | None, f_to_hz: float | None, points: int | None
) -> None:
    """``--from 25 --to 25`` and ``--points 1``: point at ``--at-hz``."""
    if f_from_hz is not None and f_from_hz == f_to_hz:
        raise UsageError(
            f"--from and --to are both {f_from_hz:g} Hz: for the response at one "
            f"frequency use --at-hz {f_from_hz:g}"
        )
    if points == 1:
        raise UsageError(
            "--points must be from 2: for the response at given frequencies use "
            "--at-hz F1,F2 (or --at-rpm)"
        )


def _runup_grid(drives: Sequence[Drive], grid: Any, given: bool) -> Any:
    """An unbalance's speed range as the grid, unless --from/--to are given."""
    speeds = speed_range(drives)
    if given or speeds is None or speeds[0] >= speeds[1]:
        return grid
    return replace(grid, f_from_hz=speeds[0] / 60.0, f_to_hz=speeds[1] / 60.0)


@overload
def sweep(
    source: Source = None,
    *,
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
    at_hz: None = None,
    at_rpm: None = None,
    guard: Guard = no_guard,
    note: Note = warn,
) -> SweepRun: ...


@overload
def sweep(
    source: Source = None,
    *,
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
    at_hz: Sequence[float] | str | None = None,
    at_rpm: Sequence[float] | str | None = None,
    guard: Guard = no_guard,
    note: Note = warn,
) -> SweepRun | OperatingRun: ...


def sweep(
    source: Source = None,
    *,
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
    at_hz: Sequence[float] | str | None = None,
    at_rpm: Sequence[float] | str | None = None,
    guard: Guard = no_guard,
    note: Note = warn,
) -> SweepRun | OperatingRun:
    """Forced and ground-borne harmonic response (``eli-vib sweep``).

    Parameters
    ----------
    source : str, pathlib.Path, Design or None
        The platform (see :func:`eli_vib.load`).
    torque, force, base : str, optional
        One load: ``"Mx"``..``"Mz"`` [N m], ``"Fx"``..``"Fz"`` [N] (at the CM
        unless ``at``), or floor motion along a DOF name; none: the file's
        ``excitations:``.
    at : str, optional
        Where ``force`` acts: ``"x,y,z"`` from the CM [m] or a point name.
    base_input : {"displacement", "velocity", "acceleration"}, optional
        What ``amplitude`` of ``base`` gives (default displacement).
    amplitude : float
        Load amplitude in SI (N, N m, m, m/s, m/s^2, rad).
    f_from_hz, f_to_hz : float, optional
        Frequency range [Hz]; default 0.1 to 100, or the speed range of the
        file's unbalance (``speed_rpm / 60``: a run-up).
    points : int, optional
        Grid points (the natural frequencies are added); default 1000.
    log : bool
        Logarithmic (else linear) grid.
    supports : bool
        Whether the JSON holds each support's stroke and force.
    max_output : str or int, optional
        Refuse, before computing, an output in format ``fmt`` larger than
        this (bytes, or ``"500M"``, ``"2G"``).
    fmt : {"json", "csv", "table"}
        The output format the size is estimated for.
    at_hz, at_rpm : sequence of float or str, optional
        The response at these frequencies [Hz] (or shaft speeds [rev/min])
        only, no grid: an :class:`OperatingRun` (not with a range).
    guard : callable
        Called with the input files before the analysis.
    note : callable
        Receives each warning line.

    Returns
    -------
    SweepRun or OperatingRun
        ``.result`` is the :class:`~eli_vib.analysis.sweep.SweepResult` (or,
        with ``at_hz``/``at_rpm``, the
        :class:`~eli_vib.analysis.sweep.OperatingResult`).
    """
    _refuse_one_frequency(f_from_hz, f_to_hz, points)
    given = f_from_hz is not None or f_to_hz is not None
    f_lo = 0.1 if f_from_hz is None else f_from_hz
    f_hi = 100.0 if f_to_hz is None else f_to_hz
    n = 1000 if points is None else points
    opt = SweepOptions(
        torque, force, at, base, base_input, amplitude, f_lo, f_hi, n, log
    )
    if at_hz is not None or at_rpm is not None:
        if given or points is not None:
            raise UsageError(
                "--at-hz/--at-rpm give the frequencies: drop --from/--to/--points"
            )
        at_list = operating_hz(at_hz, at_rpm)
        sweep_grid(opt)  # the excitation flags, checked before the file is read
        return operating_run(source, opt, at_list, at_rpm is not None, guard, note)
    grid = sweep_grid(opt)
    if max_output is not None:
        parse_size(max_output)  # a bad size is refused before the file is read
    design = load(source, note=note)
    inputs = (file_of(source),)
    guard(inputs)
    drives = sweep_drives(design, opt, note=note)
    grid = _runup_grid(drives, grid, given)
    if max_output is not None:
        floor = len(drives) == 1 and drives[0].kind == "base"
        size = report.estimated_bytes(
            fmt,
            grid.points + 6,  # the natural frequencies are added
            len(design.system.points),
            floor,
            len(design.system.support_names) if supports else 0,
        )
        refuse_size(size, max_output, fmt, "use fewer --points or named points")
    modes = analyse(design.system, design.damping)
    refuse_unstable(modes, "steady harmonic")
    result = sweep_analysis(design, drives, grid, modes)
    tell(note, result.warnings)
    labels = tuple(modes.modes.labels)
    return SweepRun(design, result, inputs, supports, mode_labels=labels)
