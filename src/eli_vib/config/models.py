"""Pydantic models of the input files: fields, docstrings and validation rules only.

Every field carries a docstring: they become the descriptions of the JSON
Schema (``eli-vib schema``, :mod:`eli_vib.config.schema`). This is the only
module that defines pydantic models; nothing outside :mod:`eli_vib.config`
sees them: :mod:`eli_vib.config.build` turns them into a plain
:class:`~eli_vib.design.Design`.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    WithJsonSchema,
    model_validator,
)

from eli_vib.config.bounds import (
    MAX_AG_M_S2,
    MAX_AMPLITUDE,
    MAX_COEFFICIENT,
    MAX_FREQUENCY_HZ,
    MAX_LENGTH,
    MAX_MASS,
    MIN_STIFFNESS,
)
from eli_vib.config.records import acceleration_value
from eli_vib.physics.criteria import curve_names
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


class RotationalStiffness(AxisValues):
    """Rotational stiffness about each axis [N m/rad]; 0 when omitted."""

    x: StiffnessValue = 0.0
    """Rotational stiffness about x [N m/rad]."""
    y: StiffnessValue = 0.0
    """Rotational stiffness about y [N m/rad]."""
    z: StiffnessValue = 0.0
    """Rotational stiffness about z [N m/rad]."""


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
    radii_of_gyration: Radii | None = None
    """Radii of gyration about the body axes [m] (principal axes); give this or
    ``inertia``."""
    inertia: Inertia | None = None
    """Full inertia tensor about the centre of mass [kg m^2]; give this or
    ``radii_of_gyration``."""

    @model_validator(mode="after")
    def _one_inertia(self) -> Body:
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


class Support(Strict):
    """One elastic support (spring, mount, isolator) at a point of the body."""

    name: str | None = None
    """Name used in reports; defaults to ``support-N``."""
    position: Point
    """Support point relative to the centre of mass [m]."""
    stiffness: Stiffness
    """Stiffness along the support's own axes [N/m]."""
    rotational_stiffness: RotationalStiffness = Field(
        default_factory=RotationalStiffness
    )
    """Rotational stiffness about the support's own axes [N m/rad]."""
    damping: AxisValues = Field(default_factory=AxisValues)
    """Viscous damping along the support's own axes [N s/m]."""
    orientation: Vec3 = [0.0, 0.0, 0.0]
    """Support axes as the body axes rotated about body x, then body y, then
    body z [deg] (R = Rz Ry Rx)."""


def _supports_kind(value: Any) -> str:
    return "list" if isinstance(value, list) else "symmetric"


SupportsField = Annotated[
    Annotated[SymmetricBlock, Tag("symmetric")]
    | Annotated[list[Support], Field(min_length=1), Tag("list")],
    Discriminator(_supports_kind),
]

UNION_TAGS = frozenset({"symmetric", "list", "name", "xyz", "one", "index", "label"})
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


class Excitation(Strict):
    """A harmonic load or ground motion, at the swept (or given) frequency."""

    model_config = ConfigDict(json_schema_extra=lambda s: _excitation_schema(s))

    kind: Literal["force", "torque", "base"]
    """``force`` [N] at a point, ``torque`` [N m] on the body, or ``base``:
    motion of the rigid floor under all supports."""
    direction: str
    """Axis ``x``, ``y`` or ``z`` (also ``Fz``, ``Mx`` ...) for a force or torque;
    DOF ``X``, ``Y``, ``Z``, ``phi_x``, ``phi_y`` or ``phi_z`` for the floor."""
    amplitude: Amplitude = 1.0
    """Amplitude in SI: N, N m, or for the floor m (rad), m/s (rad/s) or m/s^2
    (rad/s^2) according to ``base_input``."""
    phase: FiniteFloat = 0.0
    """Phase relative to the other excitations [deg]."""
    point: PointRef | None = None
    """Where a force acts: a name from ``points`` or ``[x, y, z]`` from the CM
    [m]; the CM when omitted."""
    base_input: Literal["displacement", "velocity", "acceleration"] = "displacement"
    """What ``amplitude`` of a floor motion gives."""

    @model_validator(mode="before")
    @classmethod
    def _shorthand(cls, data: Any) -> Any:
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
        return data

    @model_validator(mode="after")
    def _check(self) -> Excitation:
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
    def _one(self) -> ModalDamping:
        if (self.ratio is None) == (self.loss_factor is None):
            raise ValueError("give exactly one of 'ratio' and 'loss_factor'")
        if isinstance(self.ratio, list) and len(self.ratio) != 6:
            raise ValueError(
                f"'ratio' needs one value per mode: 6 (got {len(self.ratio)})"
            )
        return self


Axis = Literal["x", "y", "z"]


class FrequencyBounds(Strict):
    """Band that every mode (except rigid-body modes) must lie in [Hz]."""

    min: FrequencyHz | None = None
    """Lowest allowed natural frequency [Hz]."""
    max: FrequencyHz | None = None
    """Highest allowed natural frequency [Hz]."""

    @model_validator(mode="after")
    def _bounds(self) -> FrequencyBounds:
        if self.min is None and self.max is None:
            raise ValueError("give 'min', 'max' or both")
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(f"'min' ({self.min:g}) is above 'max' ({self.max:g})")
        return self


class ModeLimit(FrequencyBounds):
    """Frequency band of one particular mode, chosen by index or by label."""

    mode: Annotated[int, Field(ge=1)] | None = None
    """1-based index of the mode, in ascending order of frequency."""
    label: str | None = None
    """Label of the mode, as ``eli-vib modal`` prints it (``Z``, ``X+phi_y``)."""

    @model_validator(mode="after")
    def _which(self) -> ModeLimit:
        if (self.mode is None) == (self.label is None):
            raise ValueError("give exactly one of 'mode' and 'label'")
        return self


class AvoidFrequency(Strict):
    """An excitation frequency that no mode may come near."""

    name: str
    """What runs at this frequency (shown in reports)."""
    frequency_hz: FrequencyHz
    """Excitation frequency [Hz]."""
    margin: Annotated[float, Field(gt=0, lt=1, allow_inf_nan=False)] = 0.1
    """No mode within this relative distance: 0.2 keeps modes out of +-20 %."""


class FrequencyBand(FrequencyBounds):
    """Band that every mode must lie in [Hz]; a free direction fails it."""

    allow_free: bool = False
    """Let free (rigid-body, 0 Hz) modes pass: by default a platform that the
    supports leave free in some direction fails the band."""


ModeRef = Annotated[
    Annotated[int, Field(ge=1), Tag("index")] | Annotated[str, Tag("label")],
    Discriminator(lambda v: "label" if isinstance(v, str) else "index"),
]
"""A mode by its 1-based index or its label (``Z``, ``X+phi_y``)."""


class Separation(Strict):
    """Spacing between consecutive modes, or between two named modes."""

    min_ratio: Annotated[float, Field(ge=1, allow_inf_nan=False)]
    """The higher mode at least this factor above the lower (1.05: 5 %)."""
    modes: Annotated[list[ModeRef], Field(min_length=2, max_length=2)] | None = None
    """Two modes (index or label) to keep apart; without it, every pair of
    consecutive modes."""


class Decoupling(Strict):
    """How pure each mode must be."""

    min_energy: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)]
    """Least kinetic-energy fraction the dominant DOF of each mode must hold."""


class StaticLimits(Strict):
    """Limits on the static state under gravity."""

    max_deflection: Positive | None = None
    """Largest static displacement of any support point or the CM [m]."""
    no_tension: bool = False
    """Fail when any support is in tension under gravity."""


class GroundInput(Strict):
    """Ground vibration in one-third-octave bands: a named curve or a spectrum."""

    curve: str | None = None
    """Name of a criterion curve (VC-A ... VC-G, NIST-A, ...): the ground
    vibrates at that level in every band."""
    spectrum: str | None = None
    """CSV file (relative to this YAML file) with columns ``band_hz, x, y, z``:
    band centre [Hz] and RMS velocity per axis [m/s]."""
    bands: dict[str, AxisValues] | None = None
    """Measured spectrum inline: band centre [Hz] -> RMS velocity per axis
    [m/s], e.g. ``{4: {x: 2.0e-6, y: 2.0e-6, z: 5.0e-6}}``."""
    axes: list[Axis] = ["x", "y", "z"]
    """Ground directions that vibrate."""

    @model_validator(mode="after")
    def _one(self) -> GroundInput:
        given = [
            n for n in ("curve", "spectrum", "bands") if getattr(self, n) is not None
        ]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of 'curve', 'spectrum' and 'bands'"
                + (f" (got {', '.join(given)})" if given else "")
            )
        if self.curve is not None:
            _check_curve(self.curve)
        if self.bands is not None:
            for key in self.bands:
                try:
                    value = float(key)
                except ValueError:
                    value = float("nan")
                if not (value > 0 and np.isfinite(value)):
                    raise ValueError(
                        f"band centres must be positive numbers in Hz (got '{key}')"
                    )
        return self


def _check_curve(name: str) -> None:
    if name not in curve_names():
        raise ValueError(f"unknown curve '{name}' (valid: {', '.join(curve_names())})")


class HumanLimit(Strict):
    """ISO 2631 weighted RMS acceleration limit for people."""

    weighting: Literal["Wk", "Wd", "Wm", "total"]
    """``Wk`` (vertical, z), ``Wd`` (horizontal: worst of x, y), ``Wm``
    (buildings, ISO 2631-2: worst of x, y, z) or ``total`` (vibration total
    value: Wd on x and y, Wk on z, with the factors k of ``purpose``)."""
    purpose: Literal["comfort", "health"] = "comfort"
    """What the value is judged for: ``comfort`` (ISO 2631-1 clause 8, k = 1,
    1, 1, read on the Annex C comfort scale) or ``health`` (clause 7, k =
    1.4, 1.4, 1)."""
    max_aw: Positive
    """Largest weighted RMS acceleration [m/s^2] (0.315: ISO 2631-1 'not
    uncomfortable')."""
    k: AxisValues | None = None
    """Multiplying factors k_x, k_y, k_z of the vibration total value
    (``weighting: total``); default by ``purpose``: 1, 1, 1 for comfort,
    1.4, 1.4, 1 for health."""

    @model_validator(mode="after")
    def _k_for_total(self) -> HumanLimit:
        if self.k is not None and self.weighting != "total":
            raise ValueError("'k' applies to 'weighting: total' only")
        return self


class TimedExcitation(Excitation):
    """An excitation at one frequency, for a human-comfort check."""

    frequency_hz: FrequencyHz
    """Frequency of the excitation [Hz]."""


class ResponseLimit(Strict):
    """Vibration at a named point.

    Either ground-borne vibration against a criterion curve, or the response to
    a harmonic excitation against an ISO 2631 limit.
    """

    point: str
    """Name of the point (from ``points``)."""
    ground: GroundInput | None = None
    """Ground vibration reaching the platform through its supports."""
    criterion: str | None = None
    """Criterion curve the point's vibration must stay below (e.g. VC-E)."""
    axes: list[Axis] = ["x", "y", "z"]
    """Axes of the point that are checked, each on its own."""
    method: Literal["band-integrated", "band-centre"] = "band-integrated"
    """How a band's response is found: mean of |T|^2 over the band (default)
    or |T| at the band centre."""
    excitation: one_or_list(TimedExcitation) | None = None  # type: ignore[valid-type]
    """Harmonic load(s) or floor motion(s) for a human-comfort check."""
    human: HumanLimit | None = None
    """ISO 2631 limit for the response to ``excitation``."""

    @model_validator(mode="after")
    def _kind(self) -> ResponseLimit:
        ground = self.ground is not None or self.criterion is not None
        human = self.excitation is not None or self.human is not None
        if ground == human:
            raise ValueError(
                "give either 'ground' with 'criterion', or 'excitation' with 'human'"
            )
        if ground and (self.ground is None or self.criterion is None):
            raise ValueError(
                "a ground-vibration check needs both 'ground' and 'criterion'"
            )
        if human and (self.excitation is None or self.human is None):
            raise ValueError("a comfort check needs both 'excitation' and 'human'")
        if self.criterion is not None:
            _check_curve(self.criterion)
        return self


class SupportForceLimit(Strict):
    """Largest dynamic force a support passes to the floor, under harmonic input."""

    max: Positive
    """Largest force amplitude along any checked axis of any checked support [N]."""
    at_hz: FrequencyHz | None = None
    """At this excitation frequency [Hz]."""
    band: Annotated[list[FrequencyHz], Field(min_length=2, max_length=2)] | None = None
    """Or the largest over this band ``[from, to]`` [Hz] (resonances in it
    included)."""
    support: str | None = None
    """Only this support (by name); default every support."""
    axis: Axis | None = None
    """Only this axis of the support's own axes; default the largest of x, y, z."""
    excitation: one_or_list(Excitation) | None = None  # type: ignore[valid-type]
    """The load(s) or floor motion(s); default the platform's ``excitations``."""

    @model_validator(mode="after")
    def _where(self) -> SupportForceLimit:
        if (self.at_hz is None) == (self.band is None):
            raise ValueError("give exactly one of 'at_hz' and 'band'")
        if self.band is not None and not self.band[0] < self.band[1]:
            raise ValueError("'band' must be [from, to] with from < to")
        return self


class SeismicStrokeLimit(Strict):
    """Largest support deformation in the seismic case."""

    max: Positive
    """Largest deformation (stroke) of any support along its checked axes [m]."""
    axis: Axis | None = None
    """Only this axis of the supports' own axes; default the largest of x, y, z."""


class SeismicForceLimit(Strict):
    """Largest support force in the seismic case."""

    max: Positive
    """Largest force of any support along its checked axes [N]."""
    axis: Axis | None = None
    """Only this axis of the supports' own axes; default the largest of x, y, z."""


class SeismicPointLimit(Strict):
    """Largest motion of a named point in the seismic case."""

    at: str
    """Name of the point (from ``points``)."""
    max: Positive | None = None
    """Largest value along any checked axis: displacement [m] or
    acceleration [m/s^2]."""
    max_g: Positive | None = None
    """Largest acceleration in g (acceleration limits only)."""
    axis: Axis | None = None
    """Only this axis; default the largest of x, y, z."""

    @model_validator(mode="after")
    def _one(self) -> SeismicPointLimit:
        if (self.max is None) == (self.max_g is None):
            raise ValueError("give exactly one of 'max' and 'max_g'")
        return self


class SeismicLimits(Strict):
    """Limits of the seismic case (the platform's ``seismic:`` section)."""

    stroke: SeismicStrokeLimit | None = None
    """Support deformation."""
    force: SeismicForceLimit | None = None
    """Support force."""
    displacement: one_or_list(SeismicPointLimit) | None = None  # type: ignore[valid-type]
    """Relative displacement of named points [m] (``max`` only)."""
    acceleration: one_or_list(SeismicPointLimit) | None = None  # type: ignore[valid-type]
    """Absolute acceleration of named points (``max`` [m/s^2] or ``max_g``)."""

    @model_validator(mode="after")
    def _some(self) -> SeismicLimits:
        if not (self.stroke or self.force or self.displacement or self.acceleration):
            raise ValueError(
                "give at least one of 'stroke', 'force', 'displacement', 'acceleration'"
            )
        entries = self.displacement or []
        for d in entries if isinstance(entries, list) else [entries]:
            if d.max_g is not None:
                raise ValueError("a displacement limit is 'max' in m, not 'max_g'")
        return self


class Limits(Strict):
    """Design limits that ``eli-vib check`` turns into pass/fail checks."""

    frequency_hz: FrequencyBand | None = None
    """Band for every mode [Hz]; a free direction fails it unless
    ``allow_free``."""
    modes: list[ModeLimit] = []
    """Bands for particular modes."""
    avoid: list[AvoidFrequency] = []
    """Excitation frequencies to stay clear of."""
    separation: one_or_list(Separation) | None = None  # type: ignore[valid-type]
    """Least ratio between consecutive natural frequencies, or (a list)
    between named modes: ``[{modes: [Z, phi_x], min_ratio: 1.2}]``."""
    decoupling: Decoupling | None = None
    """Least energy fraction of each mode's dominant DOF."""
    static: StaticLimits | None = None
    """Static deflection and support tension under gravity."""
    response: list[ResponseLimit] = []
    """Vibration of named points."""
    support_force: list[SupportForceLimit] = []
    """Dynamic force the supports pass to the floor (harmonic excitations)."""
    seismic: SeismicLimits | None = None
    """Peaks of the seismic case (response-spectrum analysis with the
    platform's ``seismic:`` section)."""

    def is_empty(self) -> bool:
        """True when no check at all is asked for."""
        return not (
            self.frequency_hz
            or self.modes
            or self.avoid
            or self.separation
            or self.decoupling
            or self.response
            or self.support_force
            or self.seismic
            or (self.static and (self.static.max_deflection or self.static.no_tension))
        )


DofName = Literal["X", "Y", "Z", "phi_x", "phi_y", "phi_z"]
Seconds = Annotated[float, Field(gt=0, allow_inf_nan=False)]


class InitialConditions(Strict):
    """Initial state of ``eli-vib simulate``, about the static equilibrium."""

    displacement: dict[DofName, Amplitude] = {}
    """Per DOF [m, rad], e.g. ``{Z: 0.01, phi_x: 1.0e-3}``."""
    velocity: dict[DofName, Amplitude] = {}
    """Per DOF [m/s, rad/s]."""


class GroundRecordInput(Strict):
    """A floor acceleration record for ``eli-vib simulate``."""

    file: Annotated[str, Field(min_length=1)]
    """PEER ``.AT2`` or CSV (time, acceleration); a relative path is taken
    from the platform file's folder."""
    axis: DofName = "X"
    """The DOF the record moves the floor along."""
    scale: Annotated[float, Field(allow_inf_nan=False, ge=-1e6, le=1e6)] = 1.0
    """Factor on the record's values."""
    units: Literal["g", "m/s2"] | None = None
    """Unit of the values (an ``.AT2`` file says g itself; a CSV is read in
    m/s^2 unless its header or this says g)."""


class PulseInput(Strict):
    """A force or torque pulse for ``eli-vib simulate``."""

    shape: Literal["half-sine", "rectangular", "triangular"]
    """Shape of the pulse in time."""
    force: Literal["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    """What the pulse is: a force [N] along an axis or a torque [N m]."""
    amplitude: Amplitude = 1.0
    """Peak value [N or N m]."""
    duration: Seconds
    """Length of the pulse [s]."""
    at: PointRef | None = None
    """Where a force acts: a name from ``points`` or ``[x, y, z]`` [m]; the
    CM when omitted."""


class SimulateSection(Strict):
    """Defaults of ``eli-vib simulate``; its flags override each entry."""

    initial: InitialConditions | None = None
    """Initial displacement and velocity (``--initial``,
    ``--initial-velocity``)."""
    ground: list[GroundRecordInput] = []
    """Floor acceleration records, one per axis (``--ground``)."""
    pulse: PulseInput | None = None
    """A load pulse (``--pulse``)."""
    duration: Seconds | None = None
    """Length of the run [s]; default the record plus five periods of the
    slowest mode (``--duration``)."""
    dt: Seconds | None = None
    """Time step [s]; default the record's, else 1/20 of the shortest period
    (``--dt``)."""


def _acceleration(value: Any) -> Any:
    """A number in m/s^2, or text with a unit: ``0.3g``, ``2.94 m/s2``."""
    if isinstance(value, str):
        number = acceleration_value(value)
        if np.isnan(number):
            raise ValueError(
                f"write the acceleration in m/s^2 (2.94) or with a unit (0.3g), "
                f"not '{value}'"
            )
        return number
    return value


def _ag_bound(value: float) -> float:
    if value > MAX_AG_M_S2:
        raise ValueError(
            f"must be at most {MAX_AG_M_S2:g} m/s^2 (got {value:g}): ag is in m/s^2; "
            f"{value:g} cm/s^2 (gal) is {value / 100:g} m/s^2"
        )
    return value


GroundAcceleration = Annotated[
    float,
    BeforeValidator(_acceleration),
    Field(gt=0, allow_inf_nan=False),
    AfterValidator(_ag_bound),
    WithJsonSchema(
        {
            "anyOf": [
                {"type": "number", "exclusiveMinimum": 0, "maximum": 20},
                {
                    "type": "string",
                    "pattern": r"^\s*[0-9.eE+-]+\s*(g|m/s2|m/s\^2)\s*$",
                },
            ]
        }
    ),
]
CornerPeriod = Annotated[float, Field(gt=0, le=100, allow_inf_nan=False)]


class SeismicSpectrumInput(Strict):
    """A design spectrum: a code's elastic spectrum, a table or a record."""

    code: Literal["EC8", "P100", "CSV", "record"] = "EC8"
    """``EC8`` (EN 1998-1 elastic spectra), ``P100`` (P100-1/2013), ``CSV``
    (a table of period and Sa in ``file``) or ``record`` (the exact
    response spectrum of the ground record in ``file``)."""
    type: Literal[1, 2] | None = None
    """EN 1998-1 spectrum type: 1 (default) or 2 (surface-wave magnitude up
    to 5.5)."""
    ground: Literal["A", "B", "C", "D", "E"] | None = None
    """EN 1998-1 ground type (Table 3.1)."""
    ag: GroundAcceleration | None = None
    """Design ground acceleration on type A ground [m/s^2], or with a unit
    (``0.3g``); the importance factor multiplies it."""
    importance: Annotated[float, Field(gt=0, le=5, allow_inf_nan=False)] | None = None
    """Importance factor gamma_I [-] (1 unless given)."""
    S: Annotated[float, Field(gt=0, le=10, allow_inf_nan=False)] | None = None
    """Soil factor [-], instead of the code's."""
    TB: CornerPeriod | None = None
    """Corner period TB [s], instead of the code's."""
    TC: CornerPeriod | None = None
    """Corner period TC [s], instead of the code's (P100: the site's
    control period, 0.7, 1.0 or 1.6 s; TB and TD follow from it)."""
    TD: CornerPeriod | None = None
    """Corner period TD [s], instead of the code's."""
    file: Annotated[str, Field(min_length=1)] | None = None
    """The CSV spectrum (``period``, ``sa`` columns) or the record (``.AT2``
    or CSV of time and acceleration); relative to the platform file."""
    units: Literal["g", "m/s2"] | None = None
    """Unit of the file's accelerations when its header does not say."""

    @model_validator(mode="after")
    def _fits_code(self) -> SeismicSpectrumInput:
        code_only = {"type": "EC8", "ground": "EC8", "S": "EC8"}
        for name, code in code_only.items():
            if getattr(self, name) is not None and self.code != code:
                raise ValueError(f"'{name}' applies to code {code} only")
        file_codes = ("CSV", "record")
        if (self.file is not None) != (self.code in file_codes):
            raise ValueError("'file' goes with code CSV or record (and they need it)")
        if self.units is not None and self.code not in file_codes:
            raise ValueError("'units' applies to code CSV or record only")
        if self.code in file_codes:
            for name in ("ag", "importance", "TB", "TC", "TD"):
                if getattr(self, name) is not None:
                    raise ValueError(f"'{name}' does not apply to code {self.code}")
        return self


class SeismicSection(Strict):
    """Defaults of ``eli-vib seismic`` and the case of ``limits.seismic``."""

    spectrum: SeismicSpectrumInput
    """The design spectrum (``--code``, ``--type``, ``--ground``, ``--ag``)."""
    directions: (
        Annotated[list[Literal["X", "Y", "Z"]], Field(min_length=1, max_length=3)]
        | None
    ) = None
    """Loaded directions of floor motion (``--direction``); default X, Y, Z."""
    combination: Literal["SRSS", "CQC"] | None = None
    """Modal combination (``--combination``); default CQC."""
    directional: Literal["SRSS", "100-30"] | None = None
    """Combination of the directions (``--directional``); default SRSS."""
    damping: Annotated[float, Field(ge=0, allow_inf_nan=False)] | None = None
    """Damping ratio of every mode for the spectra [-] (``--damping``);
    default the platform's damping, 5 % where it gives none."""

    @model_validator(mode="after")
    def _distinct(self) -> SeismicSection:
        if self.directions is not None and len(set(self.directions)) != len(
            self.directions
        ):
            raise ValueError("each direction may be given once")
        if self.damping is not None:
            _ratio_below_one(self.damping)
        return self


class PlatformCore(Strict):
    """A platform file as ``modal`` and ``sweep`` read it: ``limits`` unchecked.

    ``limits:`` is validated by ``eli-vib check`` (as :class:`Platform`),
    which alone uses it; the other commands skip building its models.
    """

    name: str | None = None
    """Name of the platform, shown in reports."""
    body: Body
    """The rigid body."""
    supports: SupportsField
    """Either ``{symmetric: {...}}`` (the paper's four-support layout) or a
    list of supports."""
    points: dict[Annotated[str, Field(min_length=1)], Point] = {}
    """Named points on the body, relative to the centre of mass [m]."""
    damping: ModalDamping | None = None
    """Damping besides the support dampers: a modal ratio or a loss factor."""
    excitations: list[Excitation] = []
    """Loads and floor motions that ``eli-vib sweep`` applies together when no
    excitation is given on the command line."""
    simulate: SimulateSection | None = None
    """Defaults of ``eli-vib simulate`` (records, pulse, initial state)."""
    seismic: SeismicSection | None = None
    """The design spectrum and rules of ``eli-vib seismic`` (and of
    ``limits.seismic``)."""
    limits: Any = None
    """Design limits for ``eli-vib check`` (validated by ``check`` only)."""


class Platform(PlatformCore):
    """A rigid platform on elastic supports: the whole input file."""

    limits: Limits | None = None
    """Design limits for ``eli-vib check``."""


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
        {"required": ["force"]},
        {"required": ["torque"]},
        {"required": ["base"]},
    ]
