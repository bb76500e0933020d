"""Pydantic models of the input files: the shared types and the platform's parts.

The platform file's body, symmetric supports, damping and excitations, and
the types every model uses (:mod:`eli_vib.config.models` gathers them all; a
list of supports is in :mod:`eli_vib.config.models_supports`, re-exported here
on first use, the limits in :mod:`eli_vib.config.models_limits`). Every field
carries a docstring: they become the descriptions of the JSON Schema.
"""

# isort: split
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    model_validator,
)

from eli_vib.config.bounds import (
    MAX_AMPLITUDE,
    MAX_COEFFICIENT,
    MAX_FREQUENCY_HZ,
    MAX_LENGTH,
    MAX_MASS,
    MIN_STIFFNESS,
)
from eli_vib.config.models_own import MODELS as MODELS
from eli_vib.config.models_own import OWN_VALIDATOR as OWN_VALIDATOR
from eli_vib.config.models_own import own_validator as own_validator
from eli_vib.config.models_own import whole_schemas as whole_schemas
from eli_vib.physics.rigid_body import inertia_problem

FiniteFloat = Annotated[float, Field(allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
Vec3 = Annotated[list[FiniteFloat], Field(min_length=3, max_length=3)]


def _zero_or_not_tiny(value: float) -> float:
    if 0 < value < MIN_STIFFNESS:
        raise ValueError(
            f"must be 0 or at least {MIN_STIFFNESS:g} (got {value:g}): a smaller "
            "stiffness makes the static deflection overflow"
        )
    return value


Length = Annotated[float, Field(ge=-MAX_LENGTH, le=MAX_LENGTH, allow_inf_nan=False)]
PositiveLength = Annotated[float, Field(gt=0, le=MAX_LENGTH, allow_inf_nan=False)]
NonNegativeLength = Annotated[float, Field(ge=0, le=MAX_LENGTH, allow_inf_nan=False)]
Point = Annotated[list[Length], Field(min_length=3, max_length=3)]
Coefficient = Annotated[float, Field(ge=0, le=MAX_COEFFICIENT, allow_inf_nan=False)]
StiffnessValue = Annotated[Coefficient, AfterValidator(_zero_or_not_tiny)]
Amplitude = Annotated[
    float, Field(ge=-MAX_AMPLITUDE, le=MAX_AMPLITUDE, allow_inf_nan=False)
]
FrequencyHz = Annotated[float, Field(gt=0, le=MAX_FREQUENCY_HZ, allow_inf_nan=False)]

MAX_DAMPING_RATIO = 1.0
"""A modal damping ratio must be below this (critical damping)."""
MAX_LOSS_FACTOR = 2.0
"""A structural loss factor must be at most this."""


def _ratio_below_one(value: float) -> float:
    if value >= MAX_DAMPING_RATIO:
        raise ValueError(
            f"must be below 1 (got {value:g}): a ratio, not percent: 0.05 for 5 %"
        )
    return value


def _loss_factor_bound(value: float) -> float:
    if value > MAX_LOSS_FACTOR:
        raise ValueError(
            f"must be at most {MAX_LOSS_FACTOR:g} (got {value:g}): a factor, not "
            "percent: 0.1 for 10 %"
        )
    return value


DampingRatio = Annotated[NonNegative, AfterValidator(_ratio_below_one)]
LossFactor = Annotated[NonNegative, AfterValidator(_loss_factor_bound)]


class Strict(BaseModel):
    """Base of every input model: no unknown keys, no type coercion.

    Field docstrings are read by :func:`json_schema` rather than by pydantic's
    ``use_attribute_docstrings``, which parses the source at import time and
    would slow every command down.
    """

    model_config = ConfigDict(
        extra="forbid",
        strict=True,
        allow_inf_nan=False,
        frozen=True,
        # Validators are built on first use, so a command builds only the
        # models it validates (``modal`` never builds the limits).
        defer_build=True,
    )

    @classmethod
    def __pydantic_init_subclass__(cls, **kwargs: Any) -> None:
        super().__pydantic_init_subclass__(**kwargs)
        MODELS.append(cls)


class AxisValues(Strict):
    """Non-negative values along (or about) x, y and z."""

    x: Coefficient = 0.0
    """Value along (or about) the x axis."""
    y: Coefficient = 0.0
    """Value along (or about) the y axis."""
    z: Coefficient = 0.0
    """Value along (or about) the z axis."""

    def array(self) -> np.ndarray:
        """Return ``[x, y, z]`` as an array."""
        return np.array([self.x, self.y, self.z], dtype=float)


class Stiffness(AxisValues):
    """Translational stiffness along each axis [N/m]; all three are required."""

    x: StiffnessValue
    """Stiffness along x [N/m]."""
    y: StiffnessValue
    """Stiffness along y [N/m]."""
    z: StiffnessValue
    """Stiffness along z [N/m]."""


class Radii(Strict):
    """Radii of gyration about axes through the centre of mass [m]."""

    x: PositiveLength
    """Radius of gyration about x [m]: J_xx = m i_x^2."""
    y: PositiveLength
    """Radius of gyration about y [m]: J_yy = m i_y^2."""
    z: PositiveLength
    """Radius of gyration about z [m]: J_zz = m i_z^2."""


class Inertia(Strict):
    """Inertia tensor about the centre of mass [kg m^2].

    Products follow the tensor convention: ``xy = J_xy = -integral(x y dm)``.
    """

    xx: Positive
    """Moment of inertia about x [kg m^2]."""
    yy: Positive
    """Moment of inertia about y [kg m^2]."""
    zz: Positive
    """Moment of inertia about z [kg m^2]."""
    xy: FiniteFloat = 0.0
    """Tensor element J_xy = -integral(x y dm) [kg m^2]."""
    xz: FiniteFloat = 0.0
    """Tensor element J_xz = -integral(x z dm) [kg m^2]."""
    yz: FiniteFloat = 0.0
    """Tensor element J_yz = -integral(y z dm) [kg m^2]."""

    def tensor(self) -> np.ndarray:
        """Return the 3x3 inertia tensor."""
        return np.array(
            [
                [self.xx, self.xy, self.xz],
                [self.xy, self.yy, self.yz],
                [self.xz, self.yz, self.zz],
            ]
        )


class Body(Strict):
    """The rigid body: its mass and its inertia about the centre of mass."""

    mass: Annotated[float, Field(gt=0, le=MAX_MASS, allow_inf_nan=False)]
    """Mass of the body [kg]."""
    radii_of_gyration: Annotated[Radii, OWN_VALIDATOR] | None = None
    """Radii of gyration about the body axes [m] (principal axes); give this or
    ``inertia``."""
    inertia: Annotated[Inertia, OWN_VALIDATOR] | None = None
    """Full inertia tensor about the centre of mass [kg m^2]; give this or
    ``radii_of_gyration``."""

    @model_validator(mode="after")
    def _one_inertia(self) -> "Body":
        if (self.radii_of_gyration is None) == (self.inertia is None):
            raise ValueError(
                "give exactly one of 'radii_of_gyration' and 'inertia'"
                + (" (got both)" if self.inertia is not None else " (got neither)")
            )
        try:
            tensor = self.tensor()
        except OverflowError:
            tensor = np.full((3, 3), np.inf)
        if not np.all(np.isfinite(tensor)):
            raise ValueError("the inertia is too large to represent (mass x radius^2)")
        problem = inertia_problem(tensor)
        if problem:
            raise ValueError(problem)
        return self

    def tensor(self) -> np.ndarray:
        """Return the inertia tensor about the centre of mass [kg m^2]."""
        if self.inertia is not None:
            return self.inertia.tensor()
        assert self.radii_of_gyration is not None
        r = self.radii_of_gyration
        return self.mass * np.diag([r.x**2, r.y**2, r.z**2])


class SymmetricSupports(Strict):
    """The paper's layout: four identical supports at (+-a, +-b, -h)."""

    a: NonNegativeLength
    """Half spacing along x: supports at x = +-a [m]."""
    b: NonNegativeLength
    """Half spacing along y: supports at y = +-b [m]."""
    h: Length
    """Height of the centre of mass above the support plane: supports at
    z = -h [m]."""
    stiffness: Stiffness
    """Stiffness of each of the four supports along x, y, z [N/m]."""
    damping: AxisValues = Field(default_factory=AxisValues)
    """Viscous damping of each support along x, y, z [N s/m]."""


class SymmetricBlock(Strict):
    """Wrapper so that ``supports: {symmetric: {...}}`` selects the layout."""

    symmetric: SymmetricSupports
    """Four identical supports placed symmetrically about the centre of mass."""


MAX_AIR_AREA = 5.0
"""Largest effective area of one air spring [m^2] (a larger number is cm^2?)."""
MIN_AIR_AREA = 1e-6
"""Smallest effective area [m^2] (1 mm^2: a smaller number is not m^2)."""
MIN_AIR_VOLUME = 1e-8
"""Smallest air volume [m^3] (10 mm^3)."""
MIN_PENDULUM_LENGTH = 1e-3
"""Shortest pendulum stage [m]: shorter is no pendulum (and its load / length
would be a lateral stiffness of absurd size)."""
MAX_AIR_VOLUME = 50.0
"""Largest air volume of one air spring [m^3] (a larger number is litres?)."""


def _supports_kind(value: Any) -> str:
    return "list" if isinstance(value, list) else "symmetric"


if TYPE_CHECKING:  # at run time from models_supports on first use (__getattr__)
    from eli_vib.config.models_supports import AirSpring as AirSpring
    from eli_vib.config.models_supports import DynamicAxes as DynamicAxes
    from eli_vib.config.models_supports import DynamicField as DynamicField
    from eli_vib.config.models_supports import LoadRating as LoadRating
    from eli_vib.config.models_supports import (
        RotationalStiffness as RotationalStiffness,
    )
    from eli_vib.config.models_supports import StiffnessTableRows as StiffnessTableRows
    from eli_vib.config.models_supports import Support as Support
    from eli_vib.config.models_supports import SupportStiffness as SupportStiffness
    from eli_vib.config.models_supports import TableRow as TableRow

    SupportItem = Annotated[Support, OWN_VALIDATOR]
else:  # a list of supports' models are defined when a file gives one (start-up)
    SupportItem = Annotated[
        Any, own_validator("eli_vib.config.models_supports:Support")
    ]
SupportsField = Annotated[
    Annotated[SymmetricBlock, OWN_VALIDATOR, Tag("symmetric")]
    | Annotated[list[SupportItem], Field(min_length=1), Tag("list")],
    Discriminator(_supports_kind),
]

UNION_TAGS = frozenset(
    {"symmetric", "list", "name", "xyz", "one", "index", "label", "all", "axes"}
)
"""Tags pydantic inserts in error locations of tagged unions."""


def _one_or_list(value: Any) -> str:
    return "list" if isinstance(value, list) else "one"


def one_or_list(item: Any) -> Any:
    """Type of a value given either once or as a list of such values.

    A discriminated union (by whether the input is a list), so that an error
    names one field path instead of one line per member of the union.
    """
    return Annotated[
        Annotated[item, Tag("one")] | Annotated[list[item], Tag("list")],
        Discriminator(_one_or_list),
    ]


def _point_kind(value: Any) -> str:
    return "name" if isinstance(value, str) else "xyz"


PointRef = Annotated[
    Annotated[str, Tag("name")] | Annotated[Point, Tag("xyz")],
    Discriminator(_point_kind),
]
"""A point: a name from ``points`` or ``[x, y, z]`` from the CM [m]."""

FORCE_DIRECTIONS = {"x": 0, "y": 1, "z": 2}
BASE_DIRECTIONS = {"X": 0, "Y": 1, "Z": 2, "phi_x": 3, "phi_y": 4, "phi_z": 5}
_SHORTHAND = ("force", "torque", "base")


MAX_SPEED_RPM = 60.0 * MAX_FREQUENCY_HZ
"""The highest shaft speed [rev/min] (the highest frequency)."""
SpeedRpm = Annotated[float, Field(gt=0, le=MAX_SPEED_RPM, allow_inf_nan=False)]
Speeds = Annotated[
    Annotated[SpeedRpm, Tag("one")]
    | Annotated[list[SpeedRpm], Field(min_length=1, max_length=2), Tag("list")],
    Discriminator(_one_or_list),
]
"""One shaft speed or a range ``[low, high]`` [rev/min]."""
_UNBALANCE_ONLY = ("mass_eccentricity", "balance_grade", "rotor_mass", "speed_rpm")


class Excitation(Strict):
    """A harmonic load or ground motion, at the swept (or given) frequency.

    Harmonic convention: ``x(t) = Re(X e^{i omega t})``; a ``phase`` is a
    lead (``amplitude cos(omega t + phase)``).
    """

    model_config = ConfigDict(json_schema_extra=lambda s: _excitation_schema(s))

    kind: Literal["force", "torque", "base", "unbalance"]
    """``force`` [N] at a point, ``torque`` [N m] on the body, ``base``:
    motion of the rigid floor under all supports, or ``unbalance``: a rotor's
    rotating force ``m e omega^2`` in the plane normal to ``axis``."""
    direction: str
    """Axis ``x``, ``y`` or ``z`` (also ``Fz``, ``Mx`` ...) for a force or torque;
    DOF ``X``, ``Y``, ``Z``, ``phi_x``, ``phi_y`` or ``phi_z`` for the floor;
    for an unbalance the sense of rotation seen from the tip of ``+axis``:
    ``ccw`` (default, right-handed about ``+axis``) or ``cw``."""
    amplitude: Amplitude = 1.0
    """Amplitude in SI: N, N m, or for the floor m (rad), m/s (rad/s) or m/s^2
    (rad/s^2) according to ``base_input``."""
    phase: FiniteFloat = 0.0
    """Phase relative to the other excitations [deg], a lead; of an
    unbalance, the heavy spot's angle at t = 0 from the first in-plane axis
    (``axis: z``: from x towards y) in the sense of rotation."""
    frequency_hz: FrequencyHz | None = None
    """An operating frequency [Hz]: ``sweep`` also reports the response
    there (a row of its table, ``operating`` in its JSON)."""
    axis: Literal["x", "y", "z"] | None = None
    """The shaft axis of an unbalance (the force turns in the plane normal
    to it)."""
    mass_eccentricity: (
        Annotated[float, Field(gt=0, le=MAX_AMPLITUDE, allow_inf_nan=False)] | None
    ) = None
    """The unbalance ``U = m e`` [kg m] (or ``balance_grade`` and
    ``rotor_mass``)."""
    balance_grade: str | None = None
    """ISO 21940-11 balance grade, ``G6.3``: ``U = m G / omega_max`` at the
    highest of ``speed_rpm``."""
    rotor_mass: Annotated[float, Field(gt=0, le=MAX_MASS, allow_inf_nan=False)] | (
        None
    ) = None
    """The rotor's mass [kg], with ``balance_grade``."""
    speed_rpm: Speeds | None = None
    """An unbalance's shaft speed [rev/min]: one operating speed, or the
    range ``[low, high]`` that ``sweep`` runs up over."""
    point: PointRef | None = None
    """Where a force acts: a name from ``points`` or ``[x, y, z]`` from the CM
    [m]; the CM when omitted."""
    base_input: Literal["displacement", "velocity", "acceleration"] = "displacement"
    """What ``amplitude`` of a floor motion gives."""

    @model_validator(mode="before")
    @classmethod
    def _shorthand(cls, data: Any) -> "Any":
        """Accept the shorthand ``{force: Fz, at: pump}``.

        It stands for ``{kind: force, direction: z, point: pump}``.
        """
        if not isinstance(data, dict):
            return data
        data = dict(data)
        given = [k for k in _SHORTHAND if k in data]
        if given and "kind" not in data and "direction" not in data:
            kind = given[0]
            if len(given) > 1:
                raise ValueError(
                    f"give one of {', '.join(_SHORTHAND)} (got {', '.join(given)})"
                )
            data["kind"], data["direction"] = kind, data.pop(kind)
        if "at" in data and "point" not in data:
            data["point"] = data.pop("at")
        if data.get("kind") == "unbalance" and "direction" not in data:
            data["direction"] = "ccw"  # the default sense of rotation
        return data

    @model_validator(mode="after")
    def _check(self) -> "Excitation":
        if self.kind == "unbalance":
            return self._check_unbalance()
        given = [k for k in (*_UNBALANCE_ONLY, "axis") if getattr(self, k) is not None]
        if given:
            raise ValueError(f"'{given[0]}' belongs to kind: unbalance")
        if self.kind == "base":
            if self.direction not in BASE_DIRECTIONS:
                raise ValueError(
                    "a base motion direction must be one of "
                    f"{', '.join(BASE_DIRECTIONS)} (got '{self.direction}')"
                )
            if self.point is not None:
                raise ValueError("a base motion moves the whole floor: remove 'point'")
        else:
            self.axis_index()  # raises on a bad direction
            if self.kind == "torque" and self.point is not None:
                raise ValueError(
                    "a torque on a rigid body acts the same wherever it is applied: "
                    "remove 'point'"
                )
        return self

    def _check_unbalance(self) -> "Excitation":
        """An unbalance: its size, axis, sense and speeds."""
        if self.axis is None:
            raise ValueError("an unbalance needs 'axis' (x, y or z): its shaft axis")
        if self.direction not in ("ccw", "cw"):
            raise ValueError(
                "an unbalance's direction is its sense of rotation seen from +axis: "
                f"ccw or cw (got '{self.direction}')"
            )
        for key in ("amplitude", "base_input", "frequency_hz"):
            if key in self.model_fields_set:
                why = (
                    "its size is m e omega^2"
                    if key == "amplitude"
                    else "give speed_rpm"
                )
                raise ValueError(f"an unbalance takes no '{key}': {why}")
        if self.mass_eccentricity is not None:
            if self.balance_grade is not None or self.rotor_mass is not None:
                raise ValueError(
                    "give mass_eccentricity [kg m] or balance_grade with rotor_mass, "
                    "not both"
                )
        elif self.balance_grade is None:
            raise ValueError(
                "an unbalance needs mass_eccentricity [kg m] or balance_grade "
                "with rotor_mass"
            )
        elif self.rotor_mass is None:
            raise ValueError("balance_grade goes with rotor_mass [kg]")
        speeds = self.speeds()
        if self.balance_grade is not None:
            # deferred: only a balance grade needs the unbalance module (and its drives)
            from eli_vib.physics.unbalance import grade_value

            grade_value(self.balance_grade)  # raises on an unknown grade
            if speeds is None:
                raise ValueError(
                    "balance_grade needs speed_rpm: the grade gives e = G / omega "
                    "at the highest service speed"
                )
        if speeds is not None and speeds[0] > speeds[1]:
            raise ValueError(
                f"speed_rpm must be [low, high] (got [{speeds[0]:g}, {speeds[1]:g}])"
            )
        return self

    def speeds(self) -> tuple[float, float] | None:
        """An unbalance's speed range [rev/min] (equal ends for one speed)."""
        s = self.speed_rpm
        if s is None:
            return None
        if isinstance(s, list):
            return (s[0], s[-1])
        return (s, s)

    def unbalance(self) -> float:
        """The unbalance ``U`` [kg m] (from the grade at the highest speed)."""
        if self.mass_eccentricity is not None:
            return self.mass_eccentricity
        speeds = self.speeds()
        assert self.balance_grade and self.rotor_mass and speeds
        from eli_vib.physics.unbalance import permissible_unbalance  # deferred: above

        return permissible_unbalance(self.balance_grade, self.rotor_mass, speeds[1])

    def axis_index(self) -> int:
        """Index 0-2 of the axis of a force or torque."""
        prefix = "F" if self.kind == "force" else "M"
        d = self.direction
        if len(d) == 2 and d[0] == prefix:
            d = d[1]
        if d not in FORCE_DIRECTIONS:
            raise ValueError(
                f"a {self.kind} direction must be x, y or z (or {prefix}x, {prefix}y, "
                f"{prefix}z) (got '{self.direction}')"
            )
        return FORCE_DIRECTIONS[d]


class ModalDamping(Strict):
    """Damping added to the support dampers: modal ratio or structural loss."""

    ratio: one_or_list(DampingRatio) | None = None  # type: ignore[valid-type]
    """Modal viscous damping ratio zeta (below 1; 0.05 is 5 % of critical) of
    every mode, or one per mode in ascending order of frequency (six
    values)."""
    loss_factor: LossFactor | None = None
    """Structural loss factor eta (at most 2; 0.1 for 10 %): the stiffness
    becomes K (1 + i eta)."""

    @model_validator(mode="after")
    def _one(self) -> "ModalDamping":
        if (self.ratio is None) == (self.loss_factor is None):
            raise ValueError("give exactly one of 'ratio' and 'loss_factor'")
        if isinstance(self.ratio, list) and len(self.ratio) != 6:
            raise ValueError(
                f"'ratio' needs one value per mode: 6 (got {len(self.ratio)})"
            )
        return self


def _excitation_schema(schema: dict[str, Any]) -> None:
    """Describe the shorthand ``{force: Fz, at: pump}`` in the JSON Schema."""
    props = schema.setdefault("properties", {})
    props["force"] = {
        "enum": ["Fx", "Fy", "Fz", "x", "y", "z"],
        "description": "Shorthand for kind: force, direction: this axis.",
    }
    props["torque"] = {
        "enum": ["Mx", "My", "Mz", "x", "y", "z"],
        "description": "Shorthand for kind: torque, direction: this axis.",
    }
    props["base"] = {
        "enum": list(BASE_DIRECTIONS),
        "description": "Shorthand for kind: base, direction: this DOF.",
    }
    if "point" in props:
        props["at"] = {**props["point"], "description": "Shorthand for point."}
    required = [r for r in schema.pop("required", []) if r not in ("kind", "direction")]
    if required:
        schema["required"] = required
    schema["anyOf"] = [
        {"required": ["kind", "direction"]},
        {"required": ["kind", "axis"]},
        {"required": ["force"]},
        {"required": ["torque"]},
        {"required": ["base"]},
    ]


_SUPPORT_MODELS = frozenset(
    {
        "AirSpring",
        "DynamicAxes",
        "DynamicField",
        "LoadRating",
        "RotationalStiffness",
        "StiffnessTableRows",
        "Support",
        "SupportStiffness",
        "TableRow",
        "_table_kind",
    }
)
"""Names re-exported from :mod:`eli_vib.config.models_supports` on first use."""


def __getattr__(name: str) -> Any:
    """The models of a list of supports, imported on first use.

    A platform on ``supports: {symmetric: ...}`` never defines them.
    """
    if name in _SUPPORT_MODELS:
        # deferred: only a list of supports (and the schema, the catalog) needs them
        import eli_vib.config.models_supports as support_models

        return getattr(support_models, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
