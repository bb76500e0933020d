"""What a command runs besides the platform: sweep grid, simulate, seismic, study.

Solver-ready, no pydantic, SI units (as :mod:`eli_vib.design`, which re-exports
every name here on first use: a ``modal`` never defines these classes).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

if TYPE_CHECKING:  # the package imports this module on first use
    from eli_vib.design import System


@dataclass(frozen=True)
class Grid:
    """Frequency grid of a sweep (checked by :mod:`eli_vib.config.build`).

    Attributes
    ----------
    f_from_hz, f_to_hz : float
        Range [Hz].
    points : int
        Grid points before the natural frequencies are inserted.
    log : bool
        Logarithmic (else linear) spacing.
    """

    f_from_hz: float = 0.1
    f_to_hz: float = 100.0
    points: int = 1000
    log: bool = True


@dataclass(frozen=True)
class GroundRecord:
    """A floor acceleration record of a run: file, DOF, factor, unit."""

    file: str
    axis: str = "X"
    scale: float = 1.0
    units: str | None = None


@dataclass(frozen=True)
class Pulse:
    """A load pulse: ``shape`` of ``force`` (``Fx`` ... ``Mz``) [N, N m, s].

    ``r`` is the point of a force from the CM [m] (None: the CM).
    """

    shape: str
    force: str
    amplitude: float
    duration_s: float
    r: np.ndarray | None = None


@dataclass(frozen=True)
class SimulateSpec:
    """What moves the platform in ``eli-vib simulate`` and for how long.

    The platform file's ``simulate:`` section and the command-line flags
    each give one; :meth:`over` lays the flags over the file's.
    """

    ground: tuple[GroundRecord, ...] = ()
    pulse: Pulse | None = None
    x0: np.ndarray | None = None
    """Initial displacement per DOF [m, rad], shape (6,)."""
    v0: np.ndarray | None = None
    """Initial velocity per DOF [m/s, rad/s], shape (6,)."""
    duration_s: float | None = None
    dt_s: float | None = None
    origin: dict[str, str] = field(default_factory=dict)
    """``file:line:col: field`` of each entry the platform file gave (by
    field name, and by ``record:FILE`` for the records), for errors found later: a
    step count out of range, a missing record."""

    def over(self, base: SimulateSpec | None) -> SimulateSpec:
        """Each entry of ``self`` that is given, else that of ``base``."""
        if base is None:
            return self

        origin = dict(self.origin)

        def pick(name: str) -> Any:
            mine = getattr(self, name)
            if mine is not None and not (name == "ground" and not mine):
                return mine
            if name in base.origin:
                origin[name] = base.origin[name]
            if name == "ground":
                origin.update(
                    (k, v) for k, v in base.origin.items() if k.startswith("record:")
                )
            return getattr(base, name)

        return SimulateSpec(
            ground=pick("ground"),
            pulse=pick("pulse"),
            x0=pick("x0"),
            v0=pick("v0"),
            duration_s=pick("duration_s"),
            dt_s=pick("dt_s"),
            origin=origin,
        )


STUDY_TARGETS = (
    "mass",
    "radius",
    "inertia",
    "a",
    "b",
    "h",
    "k",
    "kr",
    "position",
    "orientation",
    "air",
)
"""What a study parameter sets (see :class:`StudyParameter`)."""


@dataclass(frozen=True)
class StudyParameter:
    """A number of the platform file that a study varies.

    Attributes
    ----------
    path : str
        As written: ``supports[*].stiffness.z``, ``body.mass`` ...
    target : str
        One of :data:`STUDY_TARGETS`: the body's ``mass``, a
        ``radius`` of gyration (``component`` 0-2), an ``inertia`` entry
        (``component`` 0-5: xx, yy, zz, xy, xz, yz), the symmetric layout's
        ``a``, ``b``, ``h``, a support's stiffness ``k`` or rotational
        stiffness ``kr`` (``component`` the own axis), ``position``
        (``component`` the coordinate), ``orientation`` angle [deg] or an
        air spring's ``air`` (``component`` 0 volume, 1 area).
    supports : tuple of int
        The supports it sets (all four for the symmetric layout's
        stiffness); empty for the body and a, b, h.
    component : int
        Axis, coordinate or inertia entry.
    base : tuple of float
        The file's value for each of ``supports`` (one value otherwise).
    each : bool
        A ``[*]`` tolerance: each support sampled on its own (one column
        per support). ``--vary`` with ``[*]`` and the symmetric layout's
        stiffness (four identical supports by definition) set every
        support to the same value.
    """

    path: str
    target: str
    supports: tuple[int, ...] = ()
    component: int = 0
    base: tuple[float, ...] = (0.0,)
    each: bool = False

    @property
    def width(self) -> int:
        """Sampled dimensions: one per support for a ``[*]`` tolerance."""
        return len(self.supports) if self.each else 1


@dataclass(frozen=True)
class StudyBase:
    """The design a study varies, as the kernel needs it.

    Attributes
    ----------
    system : System
        The platform as given.
    radii : ndarray, shape (3,), or None
        Radii of gyration when the file gives them (the inertia then follows
        the mass); None for a full inertia tensor.
    orientation_deg : ndarray, shape (n, 3), or None
        The supports' orientation angles (for ``orientation`` parameters).
    """

    system: System
    radii: np.ndarray | None = None
    orientation_deg: np.ndarray | None = None


@dataclass(frozen=True)
class CaseArrays:
    """Stacked inputs of N cases."""

    mass: np.ndarray  # (N,)
    inertia: np.ndarray  # (N, 3, 3)
    positions: np.ndarray  # (N, n, 3)
    rotations: np.ndarray  # (N, n, 3, 3) or (n, 3, 3)
    k: np.ndarray  # (N, n, 3)
    kr: np.ndarray  # (N, n, 3)
    symmetric: tuple[np.ndarray, ...] | None = None
    """(a, b, h, kx, ky, kz) per case when the closed forms apply."""


SEISMIC_DIRECTIONS = ("X", "Y", "Z")
"""Floor translations a design spectrum can load."""


class SpectrumLike(Protocol):
    """A design spectrum: ``Sa(T, zeta)`` [m/s^2]."""

    def sa(self, period_s: Any, zeta: Any = ...) -> Any:
        """Spectral acceleration at each period and damping [m/s^2]."""
        ...


@dataclass(frozen=True)
class SeismicCase:
    """A resolved seismic load case: one spectrum per loaded direction.

    Attributes
    ----------
    spectra : mapping of {"X", "Y", "Z"} to SpectrumLike
        The spectrum of each loaded direction.
    description : dict
        What the spectrum is, for reports (code, parameters, sources).
    combination : {"SRSS", "CQC"}
    directional : {"SRSS", "100-30"}
    damping : float, optional
        One damping ratio for every mode (overrides the platform's).
    """

    spectra: Mapping[str, SpectrumLike]
    description: dict[str, object]
    combination: str = "CQC"
    directional: str = "SRSS"
    damping: float | None = None
