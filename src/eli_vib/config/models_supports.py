"""Pydantic models of a list of supports: stiffness, air springs, ratings, tables.

Fields, docstrings and validation rules only, as in :mod:`eli_vib.config.models`
(which re-exports every model here, as does :mod:`eli_vib.config.models_base`).
A platform on the paper's symmetric layout (``supports: {symmetric: ...}``)
names none of them: this module is imported when a file gives a list of
supports (``SupportsField`` names :class:`Support` by module and name), for a
mount catalog or the schema, so that such a platform never defines these
seven models (start-up time).

Ruff cannot tell that ``Strict`` is a pydantic model across modules (pydantic
copies a mutable default per instance): hence its ``noqa: RUF012``.
"""

# isort: split
from typing import Annotated, Any

from pydantic import Discriminator, Field, Tag, model_validator

from eli_vib.config.bounds import MAX_COEFFICIENT, MAX_LENGTH
from eli_vib.config.models_base import (
    MAX_AIR_AREA,
    MAX_AIR_VOLUME,
    MIN_AIR_AREA,
    MIN_AIR_VOLUME,
    MIN_PENDULUM_LENGTH,
    AxisValues,
    FiniteFloat,
    NonNegative,
    Point,
    StiffnessValue,
    Strict,
    Vec3,
)


class RotationalStiffness(AxisValues):
    """Rotational stiffness about each axis [N m/rad]; 0 when omitted."""

    x: StiffnessValue = 0.0
    """Rotational stiffness about x [N m/rad]."""
    y: StiffnessValue = 0.0
    """Rotational stiffness about y [N m/rad]."""
    z: StiffnessValue = 0.0
    """Rotational stiffness about z [N m/rad]."""


class SupportStiffness(Strict):
    """Translational stiffness along a support's own axes [N/m].

    All three are required, except on an air spring: there ``z`` follows
    from the pressure and must not be given, and ``x``, ``y`` are 0 when
    omitted.
    """

    x: StiffnessValue | None = None
    """Stiffness along x [N/m]."""
    y: StiffnessValue | None = None
    """Stiffness along y [N/m]."""
    z: StiffnessValue | None = None
    """Stiffness along z [N/m] (not on an air spring)."""


class AirSpring(Strict):
    """A levelled air spring: its vertical stiffness follows from its air."""

    area: Annotated[float, Field(ge=MIN_AIR_AREA, le=MAX_AIR_AREA, allow_inf_nan=False)]
    """Effective area [m^2] (load = gauge pressure x area)."""
    volume: Annotated[
        float, Field(ge=MIN_AIR_VOLUME, le=MAX_AIR_VOLUME, allow_inf_nan=False)
    ]
    """Air volume of the spring and its reservoir [m^3]."""
    polytropic: Annotated[float, Field(ge=1.0, le=1.67, allow_inf_nan=False)] = 1.4
    """Polytropic exponent [-]: 1.4 adiabatic (the usual value above about
    1 Hz), 1 isothermal."""
    pendulum_length: (
        Annotated[
            float, Field(ge=MIN_PENDULUM_LENGTH, le=MAX_LENGTH, allow_inf_nan=False)
        ]
        | None
    ) = None
    """Length of a pendulum (horizontal) stage [m]: adds load / length of
    lateral stiffness."""


class LoadRating(Strict):
    """Rated load of a support along its own z axis [N], compression positive."""

    min: NonNegative = 0.0
    """Smallest rated load [N]."""
    max: (
        Annotated[float, Field(gt=0, le=MAX_COEFFICIENT, allow_inf_nan=False)] | None
    ) = None
    """Largest rated load [N]."""

    @model_validator(mode="after")
    def _order(self) -> "LoadRating":
        if self.max is not None and self.max <= self.min:
            raise ValueError(f"max ({self.max:g}) must exceed min ({self.min:g})")
        return self


TableRow = Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]
"""``[frequency_hz, stiffness_ratio, loss_factor]``."""
StiffnessTableRows = Annotated[list[TableRow], Field(min_length=1, max_length=1000)]


class DynamicAxes(Strict):
    """A stiffness table per own axis of a support."""

    x: StiffnessTableRows | None = None
    """Table along x."""
    y: StiffnessTableRows | None = None
    """Table along y."""
    z: StiffnessTableRows | None = None
    """Table along z."""


def _table_kind(value: Any) -> str:
    return "all" if isinstance(value, list) else "axes"


DynamicField = Annotated[
    Annotated[StiffnessTableRows, Tag("all")] | Annotated[DynamicAxes, Tag("axes")],
    Discriminator(_table_kind),
]


class Support(Strict):
    """One elastic support (spring, mount, isolator) at a point of the body."""

    name: str | None = None
    """Name used in reports; defaults to ``support-N``."""
    position: Point
    """Support point relative to the centre of mass [m] (the load point: the
    top of an isolator)."""
    stiffness: SupportStiffness | None = None
    """Stiffness along the support's own axes [N/m] (static stiffness of an
    elastomer mount)."""
    air: AirSpring | None = None
    """A levelled air spring: its vertical (own z) stiffness follows from its
    pressure, area and volume."""
    levelling: Annotated[str, Field(min_length=1)] | None = None
    """The levelling valve that fills this air spring (one name per valve;
    the air springs of one valve share their air)."""
    load_rating: LoadRating | None = None
    """Rated load along the support's own z axis [N]."""
    dynamic: DynamicField | None = None
    """Elastomer mount: rows ``[frequency_hz, stiffness_ratio, loss_factor]``
    for all axes, or ``{x: rows, y: rows, z: rows}``; the stiffness at f is
    static stiffness x ratio(f) x (1 + i loss(f)), interpolated log-log."""
    rotational_stiffness: RotationalStiffness = Field(
        default_factory=RotationalStiffness
    )
    """Rotational stiffness about the support's own axes [N m/rad]."""
    damping: AxisValues = Field(default_factory=AxisValues)
    """Viscous damping along the support's own axes [N s/m]."""
    orientation: Vec3 = [0.0, 0.0, 0.0]  # noqa: RUF012
    """Support axes as the body axes rotated about body x, then body y, then
    body z [deg] (R = Rz Ry Rx)."""
