"""Solver-ready data of a design: plain numpy arrays and dataclasses, no pydantic.

:mod:`eli_vib.config.build` makes these from the validated input; physics,
analyses, checks and writers read them. SI units throughout.

The classes compare by identity (``eq=False``), :class:`Damping` aside: for
those that hold arrays a field-wise ``==`` had no single truth value (it
raised), no caller compares the others, and the generated ``__eq__`` and
``__hash__`` cost start-up time (a frozen dataclass is about 1.5 ms on Python
3.11, a third of it those two methods).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np


@dataclass(frozen=True, eq=False)
class SymmetricLayout:
    """The paper's layout: four identical supports at (+-a, +-b, -h) [m]."""

    a: float
    b: float
    h: float
    k: np.ndarray
    """Stiffness of each support along x, y, z [N/m], shape (3,)."""
    c: np.ndarray
    """Viscous damping of each support along x, y, z [N s/m], shape (3,)."""


STEEP_SLOPE = 1.0
"""A table whose ``d ln ratio / d ln f`` reaches this somewhere may give a
mode several natural frequencies: they are then looked for even where the
iteration converges. Below it ``d ln f_j / d ln f`` stays below 1/2 (a
mode's stiffness is at most all tabled), so ``f = f_j(K(f))`` has one root
unless the load stiffness takes more than half of the mode's stiffness."""


@dataclass(frozen=True, eq=False)
class System:
    """A rigid body on elastic supports, as arrays.

    Attributes
    ----------
    mass : float
        Mass of the body [kg].
    inertia : ndarray, shape (3, 3)
        Inertia tensor about the centre of mass [kg m^2], tensor convention
        (off-diagonal J_xy = -integral of x y dm).
    positions : ndarray, shape (n, 3)
        Support points relative to the centre of mass [m].
    rotations : ndarray, shape (n, 3, 3)
        Columns are each support's own x, y, z axes in body axes.
    k, kr, c : ndarray, shape (n, 3)
        Translational stiffness [N/m], rotational stiffness [N m/rad] and
        viscous damping [N s/m] along each support's own axes (an air
        spring's own z stiffness is 0 here: it follows from its pressure,
        :mod:`eli_vib.physics.air`).
    gravity_stiffness : bool
        Include the load (geometric) stiffness of the static support forces
        (:mod:`eli_vib.physics.gravity`); False is the paper's idealisation.
    air : AirSprings or None
        The levelled air springs, if any.
    load_rating : tuple of (min, max) or None
        Each support's rated load along its own z axis [N] (compression
        positive): one ``(min, max)`` pair per support, None where a bound
        is not given; None when no support has a rating.
    dynamic : tuple of StiffnessTable
        Frequency-dependent (elastomer) stiffness of some supports.
    """

    mass: float
    inertia: np.ndarray
    positions: np.ndarray
    rotations: np.ndarray
    k: np.ndarray
    kr: np.ndarray
    c: np.ndarray
    support_names: tuple[str, ...]
    points: dict[str, np.ndarray] = field(default_factory=dict)
    name: str | None = None
    symmetric: SymmetricLayout | None = None
    gravity_stiffness: bool = True
    air: AirSprings | None = None
    load_rating: tuple[tuple[float | None, float | None], ...] | None = None
    dynamic: tuple[StiffnessTable, ...] = ()


@dataclass(frozen=True)
class Damping:
    """Damping added to the support dampers (modal ratio or structural loss).

    Attributes
    ----------
    zeta : float or ndarray or None
        Modal viscous damping ratio [-], one value or one per mode
        (ascending frequency); free modes get none.
    eta : float or None
        Structural loss factor [-]: ``K -> K (1 + i eta)``.
    """

    zeta: float | np.ndarray | None = None
    eta: float | None = None


NO_DAMPING = Damping()
"""No damping beyond the support dampers."""

DRIVE_KINDS = ("force", "torque", "base")
"""Kinds of :class:`Drive`."""

BASE_INPUTS = ("displacement", "velocity", "acceleration")
"""What the amplitude of a floor motion gives."""


SEISMIC_FIELDS = (
    "code",
    "spectrum_type",
    "ground_type",
    "ag_m_s2",
    "importance",
    "soil_factor",
    "tb_s",
    "tc_s",
    "td_s",
    "file",
    "units",
    "directions",
    "combination",
    "directional",
    "damping",
)


@dataclass(frozen=True, eq=False)
class SeismicSpec:
    """The design spectrum and rules of ``eli-vib seismic``, as given.

    The platform file's ``seismic:`` section and the command-line flags each
    give one; :meth:`over` lays the flags over the file's. ``None`` means
    not given (the command's default applies).

    Attributes
    ----------
    code : {"EC8", "P100", "CSV", "RECORD"}
        Where the spectrum comes from: EN 1998-1, P100-1/2013, a table of
        (T, Sa) or the response spectrum of a ground record.
    spectrum_type : {1, 2}
        EN 1998-1 spectrum type.
    ground_type : {"A", "B", "C", "D", "E"}
        EN 1998-1 ground type.
    ag_m_s2 : float
        Design ground acceleration on type A ground [m/s^2] (before the
        importance factor).
    importance : float
        Importance factor gamma_I [-] (1 unless given).
    soil_factor, tb_s, tc_s, td_s : float
        Overrides of the code's S and corner periods [s] (horizontal).
    file : str
        The CSV spectrum or the record (``code`` CSV or RECORD).
    units : {"g", "m/s2"}
        Unit of the file's accelerations when its header does not say.
    directions : tuple of {"X", "Y", "Z"}
        Loaded directions of floor motion.
    combination : {"SRSS", "CQC"}
        Modal combination.
    directional : {"SRSS", "100-30"}
        Combination of the directions.
    damping : float
        Damping ratio of every mode for the spectrum [-] (overrides the
        platform's).
    """

    code: str | None = None
    spectrum_type: int | None = None
    ground_type: str | None = None
    ag_m_s2: float | None = None
    importance: float | None = None
    soil_factor: float | None = None
    tb_s: float | None = None
    tc_s: float | None = None
    td_s: float | None = None
    file: str | None = None
    units: str | None = None
    directions: tuple[str, ...] | None = None
    combination: str | None = None
    directional: str | None = None
    damping: float | None = None
    origin: dict[str, str] = field(default_factory=dict)
    """``file:line:col: field`` of each entry the platform file gave, by
    field name, for errors found later."""

    def over(self, base: SeismicSpec | None) -> SeismicSpec:
        """Each entry of ``self`` that is given, else that of ``base``."""
        if base is None:
            return self
        values: dict[str, Any] = {}
        origin = dict(self.origin)
        for name in SEISMIC_FIELDS:
            mine = getattr(self, name)
            if mine is not None:
                values[name] = mine
                origin.pop(name, None)
            else:
                values[name] = getattr(base, name)
                if name in base.origin:
                    origin[name] = base.origin[name]
        if self.code is not None and self.code != base.code:
            # another spectrum on the command line: the file's parameters of
            # its own spectrum do not carry over to it (ag and the importance
            # factor do, between the two codes, as properties of the site)
            dropped = ["spectrum_type", "ground_type", "soil_factor", "tb_s"]
            dropped += ["tc_s", "td_s", "file", "units"]
            if self.code in ("CSV", "RECORD"):
                dropped += ["ag_m_s2", "importance"]
            for name in dropped:
                if getattr(self, name) is None:
                    values[name] = None
                    origin.pop(name, None)
        return SeismicSpec(**values, origin=origin)


@dataclass(frozen=True, eq=False)
class Design:
    """Everything an analysis needs about one platform file.

    Attributes
    ----------
    source : str
        Where the design came from, for reports (a path, ``<stdin>`` or
        ``built-in example``).
    system : System
        Body and supports.
    damping : Damping
        Modal or structural damping besides the support dampers.
    excitations : tuple of Drive
        The file's ``excitations:`` (applied together by ``sweep``).
    warnings : tuple of str
        Doubts about the input (positioned in the file); they never change
        an exit code.
    simulate : SimulateSpec, optional
        The file's ``simulate:`` section (defaults of ``eli-vib simulate``).
    seismic : SeismicSpec, optional
        The file's ``seismic:`` section (defaults of ``eli-vib seismic`` and
        the case of ``limits.seismic``).
    """

    source: str
    system: System
    damping: Damping = NO_DAMPING
    excitations: tuple[Drive, ...] = ()
    warnings: tuple[str, ...] = ()
    simulate: SimulateSpec | None = None
    seismic: SeismicSpec | None = None

    @property
    def title(self) -> str:
        """The platform's name, else the source."""
        return self.system.name or self.source


_RUNS = (
    "Grid",
    "GroundRecord",
    "Pulse",
    "SimulateSpec",
    "STUDY_TARGETS",
    "StudyParameter",
    "StudyBase",
    "CaseArrays",
    "SEISMIC_DIRECTIONS",
    "SpectrumLike",
    "SeismicCase",
)
"""Names defined in :mod:`eli_vib.design.runs`, imported from there on first use."""

_PARTS = {
    "AirSprings": "parts",
    "StiffnessTable": "parts",
    "Drive": "drives",
    "make_drive": "drives",
    "unit_phasor": "drives",
}
"""Names defined in :mod:`eli_vib.design.parts` and :mod:`eli_vib.design.drives`,
imported from there on first use (a frozen dataclass costs start-up time)."""

if TYPE_CHECKING:
    from eli_vib.design.drives import Drive as Drive
    from eli_vib.design.drives import make_drive as make_drive
    from eli_vib.design.drives import unit_phasor as unit_phasor
    from eli_vib.design.parts import AirSprings as AirSprings
    from eli_vib.design.parts import StiffnessTable as StiffnessTable
    from eli_vib.design.runs import SEISMIC_DIRECTIONS as SEISMIC_DIRECTIONS
    from eli_vib.design.runs import STUDY_TARGETS as STUDY_TARGETS
    from eli_vib.design.runs import CaseArrays as CaseArrays
    from eli_vib.design.runs import Grid as Grid
    from eli_vib.design.runs import GroundRecord as GroundRecord
    from eli_vib.design.runs import Pulse as Pulse
    from eli_vib.design.runs import SeismicCase as SeismicCase
    from eli_vib.design.runs import SimulateSpec as SimulateSpec
    from eli_vib.design.runs import SpectrumLike as SpectrumLike
    from eli_vib.design.runs import StudyBase as StudyBase
    from eli_vib.design.runs import StudyParameter as StudyParameter


def __getattr__(name: str) -> Any:
    """Run specifications, air springs, elastomer tables, drives: on first use.

    From :mod:`eli_vib.design.runs`, :mod:`~eli_vib.design.parts` and
    :mod:`~eli_vib.design.drives`.

    Creating a frozen dataclass costs about 1.5 ms on Python 3.11: the ten
    classes of a sweep, a simulation, a seismic case and a study stay off the
    path of ``modal``.
    """
    if name in _RUNS:
        import eli_vib.design.runs  # deferred: see above

        return getattr(eli_vib.design.runs, name)
    if _PARTS.get(name) == "parts":
        import eli_vib.design.parts  # deferred: see above

        return getattr(eli_vib.design.parts, name)
    if _PARTS.get(name) == "drives":
        import eli_vib.design.drives  # deferred: see above

        return getattr(eli_vib.design.drives, name)
    raise AttributeError(f"module 'eli_vib.design' has no attribute {name!r}")
