"""Pydantic models of the input files: fields, docstrings and validation rules only.

Every field carries a docstring: they become the descriptions of the JSON
Schema (``eli-vib schema``, :mod:`eli_vib.config.schema`). These modules are
the only ones that define pydantic models; nothing outside :mod:`eli_vib.config`
sees them: :mod:`eli_vib.config.build` turns them into a plain
:class:`~eli_vib.design.Design`.

The models are in five modules, under 800 lines each: the shared types and
the platform's parts (:mod:`eli_vib.config.models_base`), a list of supports
(:mod:`eli_vib.config.models_supports`), the ``simulate:`` and ``random:``
sections (:mod:`eli_vib.config.models_sections`), the limits and the whole
file with them (:mod:`eli_vib.config.models_limits`, :class:`Platform`) and
here the ``seismic:`` section and the file as the commands but ``check`` read
it (:class:`PlatformCore`). Every model is importable from here; the models
of the other modules but the first load on first use (module ``__getattr__``),
so that a command defines only the models of what it validates (start-up
time): no limits but for ``check``, no sections and no list of supports where
a file has none. A nested model that a file may leave out (a kind of
supports, ``damping``, the excitations, the sections) is marked
``OWN_VALIDATOR`` (:mod:`eli_vib.config.models_own`): it has a validator of
its own, built when a file gives it (its module imported then), so that the
first validation of a file builds only the models it uses.
Ruff cannot tell that ``Strict`` is a pydantic model across modules (pydantic
copies a mutable default per instance): hence its ``noqa: RUF012``.
"""

# isort: split
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import (
    AfterValidator,
    BeforeValidator,
    Field,
    WithJsonSchema,
    model_validator,
)

from eli_vib.config.bounds import MAX_AG_M_S2
from eli_vib.config.models_base import _SHORTHAND as _SHORTHAND
from eli_vib.config.models_base import BASE_DIRECTIONS as BASE_DIRECTIONS
from eli_vib.config.models_base import FORCE_DIRECTIONS as FORCE_DIRECTIONS
from eli_vib.config.models_base import MAX_DAMPING_RATIO as MAX_DAMPING_RATIO
from eli_vib.config.models_base import MAX_LOSS_FACTOR as MAX_LOSS_FACTOR
from eli_vib.config.models_base import OWN_VALIDATOR as OWN_VALIDATOR
from eli_vib.config.models_base import UNION_TAGS as UNION_TAGS
from eli_vib.config.models_base import Amplitude as Amplitude
from eli_vib.config.models_base import AxisValues as AxisValues
from eli_vib.config.models_base import Body as Body
from eli_vib.config.models_base import Coefficient as Coefficient
from eli_vib.config.models_base import DampingRatio as DampingRatio
from eli_vib.config.models_base import Excitation as Excitation
from eli_vib.config.models_base import FiniteFloat as FiniteFloat
from eli_vib.config.models_base import FrequencyHz as FrequencyHz
from eli_vib.config.models_base import Inertia as Inertia
from eli_vib.config.models_base import Length as Length
from eli_vib.config.models_base import LossFactor as LossFactor
from eli_vib.config.models_base import ModalDamping as ModalDamping
from eli_vib.config.models_base import NonNegative as NonNegative
from eli_vib.config.models_base import NonNegativeLength as NonNegativeLength
from eli_vib.config.models_base import Point as Point
from eli_vib.config.models_base import PointRef as PointRef
from eli_vib.config.models_base import Positive as Positive
from eli_vib.config.models_base import PositiveLength as PositiveLength
from eli_vib.config.models_base import Radii as Radii
from eli_vib.config.models_base import Stiffness as Stiffness
from eli_vib.config.models_base import StiffnessValue as StiffnessValue
from eli_vib.config.models_base import Strict as Strict
from eli_vib.config.models_base import SupportsField as SupportsField
from eli_vib.config.models_base import SymmetricBlock as SymmetricBlock
from eli_vib.config.models_base import SymmetricSupports as SymmetricSupports
from eli_vib.config.models_base import Vec3 as Vec3
from eli_vib.config.models_base import _excitation_schema as _excitation_schema
from eli_vib.config.models_base import _loss_factor_bound as _loss_factor_bound
from eli_vib.config.models_base import _one_or_list as _one_or_list
from eli_vib.config.models_base import _point_kind as _point_kind
from eli_vib.config.models_base import _ratio_below_one as _ratio_below_one
from eli_vib.config.models_base import _supports_kind as _supports_kind
from eli_vib.config.models_base import _zero_or_not_tiny as _zero_or_not_tiny
from eli_vib.config.models_base import one_or_list as one_or_list
from eli_vib.config.models_base import own_validator
from eli_vib.config.units import acceleration_value

if TYPE_CHECKING:  # at run time from models_limits on first use (__getattr__)
    from eli_vib.config.models_limits import AvoidFrequency as AvoidFrequency
    from eli_vib.config.models_limits import Axis as Axis
    from eli_vib.config.models_limits import Decoupling as Decoupling
    from eli_vib.config.models_limits import FrequencyBand as FrequencyBand
    from eli_vib.config.models_limits import FrequencyBounds as FrequencyBounds
    from eli_vib.config.models_limits import GroundInput as GroundInput
    from eli_vib.config.models_limits import HumanLimit as HumanLimit
    from eli_vib.config.models_limits import Limits as Limits
    from eli_vib.config.models_limits import ModeLimit as ModeLimit
    from eli_vib.config.models_limits import ModeRef as ModeRef
    from eli_vib.config.models_limits import Platform as Platform
    from eli_vib.config.models_limits import ResponseLimit as ResponseLimit
    from eli_vib.config.models_limits import SeismicForceLimit as SeismicForceLimit
    from eli_vib.config.models_limits import SeismicLimits as SeismicLimits
    from eli_vib.config.models_limits import SeismicPointLimit as SeismicPointLimit
    from eli_vib.config.models_limits import SeismicStrokeLimit as SeismicStrokeLimit
    from eli_vib.config.models_limits import Separation as Separation
    from eli_vib.config.models_limits import StaticLimits as StaticLimits
    from eli_vib.config.models_limits import SupportForceLimit as SupportForceLimit
    from eli_vib.config.models_limits import TimedExcitation as TimedExcitation
    from eli_vib.config.models_limits import _check_curve as _check_curve
    from eli_vib.config.models_sections import DofName as DofName
    from eli_vib.config.models_sections import GroundRecordInput as GroundRecordInput
    from eli_vib.config.models_sections import InitialConditions as InitialConditions
    from eli_vib.config.models_sections import PsdSpec as PsdSpec
    from eli_vib.config.models_sections import PsdUnit as PsdUnit
    from eli_vib.config.models_sections import PulseInput as PulseInput
    from eli_vib.config.models_sections import RandomInput as RandomInput
    from eli_vib.config.models_sections import RandomSection as RandomSection
    from eli_vib.config.models_sections import Seconds as Seconds
    from eli_vib.config.models_sections import SimulateSection as SimulateSection
    from eli_vib.config.models_supports import AirSpring as AirSpring
    from eli_vib.config.models_supports import DynamicAxes as DynamicAxes
    from eli_vib.config.models_supports import LoadRating as LoadRating
    from eli_vib.config.models_supports import (
        RotationalStiffness as RotationalStiffness,
    )
    from eli_vib.config.models_supports import Support as Support
    from eli_vib.config.models_supports import SupportStiffness as SupportStiffness

    SimulateField = Annotated[SimulateSection, OWN_VALIDATOR]
    RandomField = Annotated[RandomSection, OWN_VALIDATOR]
else:  # the two sections' models are defined when a file gives one (start-up)
    SimulateField = Annotated[
        Any, own_validator("eli_vib.config.models_sections:SimulateSection")
    ]
    RandomField = Annotated[
        Any, own_validator("eli_vib.config.models_sections:RandomSection")
    ]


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
    def _fits_code(self) -> "SeismicSpectrumInput":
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
    def _distinct(self) -> "SeismicSection":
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
    points: dict[Annotated[str, Field(min_length=1)], Point] = {}  # noqa: RUF012
    """Named points on the body, relative to the centre of mass [m]."""
    damping: Annotated[ModalDamping, OWN_VALIDATOR] | None = None
    """Damping besides the support dampers: a modal ratio or a loss factor."""
    excitations: list[Annotated[Excitation, OWN_VALIDATOR]] = []  # noqa: RUF012
    """Loads and floor motions that ``eli-vib sweep`` applies together when no
    excitation is given on the command line."""
    simulate: SimulateField | None = None
    """Defaults of ``eli-vib simulate`` (records, pulse, initial state)."""
    seismic: Annotated[SeismicSection, OWN_VALIDATOR] | None = None
    """The design spectrum and rules of ``eli-vib seismic`` (and of
    ``limits.seismic``)."""
    random: RandomField | None = None
    """PSD inputs and duration of ``eli-vib random``."""
    gravity_stiffness: bool = True
    """Include the load (geometric) stiffness of the weight carried by the
    supports (it lowers the rocking modes of a platform whose centre of mass
    is above its supports, and can make it unstable); false gives the
    idealisation of the literature."""
    atmosphere: Annotated[float, Field(ge=1e4, le=2e5, allow_inf_nan=False)] = 101325.0
    """Atmospheric pressure [Pa] (air springs: absolute = gauge + this)."""
    valves: (
        Annotated[list[Annotated[str, Field(min_length=1)]], Field(min_length=1)] | None
    ) = None
    """Names of the levelling valves, to catch a misspelt ``levelling``
    (optional)."""
    limits: Any = None
    """Design limits for ``eli-vib check`` (validated by ``check`` only)."""


_LIMIT_MODELS = frozenset(
    {
        "AvoidFrequency",
        "Axis",
        "Decoupling",
        "FrequencyBand",
        "FrequencyBounds",
        "GroundInput",
        "HumanLimit",
        "Limits",
        "ModeLimit",
        "ModeRef",
        "ResponseLimit",
        "SeismicForceLimit",
        "SeismicLimits",
        "SeismicPointLimit",
        "SeismicStrokeLimit",
        "Separation",
        "StaticLimits",
        "SupportForceLimit",
        "SupportLoadLimit",
        "StabilityLimit",
        "TimedExcitation",
        "_check_curve",
        "Platform",
    }
)
"""Names re-exported from :mod:`eli_vib.config.models_limits` on first use."""
_SECTION_MODELS = frozenset(
    {
        "DofName",
        "GroundRecordInput",
        "InitialConditions",
        "PsdSpec",
        "PsdUnit",
        "PulseInput",
        "RandomInput",
        "RandomSection",
        "Seconds",
        "SimulateSection",
    }
)
"""Names re-exported from :mod:`eli_vib.config.models_sections` on first use."""
_SUPPORT_MODELS = frozenset(
    {
        "AirSpring",
        "DynamicAxes",
        "LoadRating",
        "RotationalStiffness",
        "Support",
        "SupportStiffness",
    }
)
"""Names re-exported from :mod:`eli_vib.config.models_supports` on first use."""


def __getattr__(name: str) -> Any:
    """The limit, section and support models and :class:`Platform`, on first use.

    ``modal``, ``sweep`` and the other commands but ``check`` validate
    :class:`PlatformCore` and never need the limits: off their path, the limit
    models (and the criteria curves their validators know) are not even
    defined; nor are the ``simulate:`` and ``random:`` models where a file has
    neither section, nor a list of supports' where it has the symmetric layout.
    """
    if name in _LIMIT_MODELS:
        # deferred: only `check` (and the schema) validate limits
        import eli_vib.config.models_limits as limit_models

        return getattr(limit_models, name)
    if name in _SUPPORT_MODELS:
        # deferred: only a list of supports (and the schema, a catalog) needs them
        import eli_vib.config.models_supports as support_models

        return getattr(support_models, name)
    if name in _SECTION_MODELS:
        # deferred: only a file with such a section (and the schema) needs them
        import eli_vib.config.models_sections as section_models

        return getattr(section_models, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
