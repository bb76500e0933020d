"""Pydantic models of the limits of ``eli-vib check`` (``--limits`` or ``limits:``).

Fields, docstrings and validation rules only; :mod:`eli_vib.config.limits`
turns them into :class:`eli_vib.checks.Limits`. :class:`Platform`, the whole
file with its limits validated, is here too: :mod:`eli_vib.config.models`
(which re-exports it) loads this module only when a command validates limits.

Ruff cannot tell that ``Strict`` is a pydantic model across modules (pydantic
copies a mutable default per instance): hence its ``noqa: RUF012``.
"""

# isort: split
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    Discriminator,
    Field,
    Tag,
    model_validator,
)

from eli_vib.config.models import PlatformCore
from eli_vib.config.models_base import (
    AxisValues,
    Excitation,
    FrequencyHz,
    Positive,
    SpeedRpm,
    Strict,
    one_or_list,
)
from eli_vib.config.models_sections import PsdSpec
from eli_vib.physics.criteria import curve_names

Axis = Literal["x", "y", "z"]


class FrequencyBounds(Strict):
    """Band that every mode (except rigid-body modes) must lie in [Hz]."""

    min: FrequencyHz | None = None
    """Lowest allowed natural frequency [Hz]."""
    max: FrequencyHz | None = None
    """Highest allowed natural frequency [Hz]."""

    @model_validator(mode="after")
    def _bounds(self) -> "FrequencyBounds":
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
    def _which(self) -> "ModeLimit":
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
    psd: PsdSpec | None = None
    """A floor acceleration PSD (``g2/Hz`` or ``(m/s2)2/Hz``; a CSV file or a
    table of breakpoints, log-log between): its one-third-octave RMS velocity
    ``sqrt(integral S_a / (2 pi f)^2 df)`` over each band it spans wholly, the
    same on every axis of ``axes`` (give one ground entry per measured axis:
    ``axes: [z]``)."""
    axes: list[Axis] = ["x", "y", "z"]  # noqa: RUF012
    """Ground directions that vibrate."""

    @model_validator(mode="after")
    def _one(self) -> "GroundInput":
        given = [
            n
            for n in ("curve", "spectrum", "bands", "psd")
            if getattr(self, n) is not None
        ]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of 'curve', 'spectrum', 'bands' and 'psd'"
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
    def _k_for_total(self) -> "HumanLimit":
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
    axes: list[Axis] = ["x", "y", "z"]  # noqa: RUF012
    """Axes of the point that are checked, each on its own."""
    method: Literal["band-integrated", "band-centre"] = "band-integrated"
    """How a band's response is found: mean of |T|^2 over the band (default)
    or |T| at the band centre."""
    excitation: one_or_list(TimedExcitation) | None = None  # type: ignore[valid-type]
    """Harmonic load(s) or floor motion(s) for a human-comfort check."""
    human: HumanLimit | None = None
    """ISO 2631 limit for the response to ``excitation``."""

    @model_validator(mode="after")
    def _kind(self) -> "ResponseLimit":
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


SpeedRange = Annotated[list[SpeedRpm], Field(min_length=2, max_length=2)]
"""``[low, high]`` shaft speeds [rev/min]."""


def _speeds_to_hz(data: Any) -> Any:
    """``operating_rpm`` as ``at_hz``, ``speed_rpm`` as ``band`` (rpm / 60).

    A machine's limit is given at its running speed or over its speed range;
    the check itself is on frequencies. Giving both forms is refused.
    """
    if not isinstance(data, dict):
        return data
    data = dict(data)
    given = [k for k in ("at_hz", "band", "operating_rpm", "speed_rpm") if k in data]
    if len(given) > 1:
        raise ValueError(f"give one of {', '.join(given)}")
    rpm = data.get("operating_rpm")
    if isinstance(rpm, (int, float)) and not isinstance(rpm, bool) and rpm > 0:
        data["at_hz"] = float(rpm) / 60.0
    speeds = data.get("speed_rpm")
    if (
        isinstance(speeds, list)
        and len(speeds) == 2
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in speeds)
        and 0 < speeds[0] < speeds[1]
    ):
        data["band"] = [float(v) / 60.0 for v in speeds]
    elif isinstance(speeds, list) and len(speeds) == 2:
        if all(isinstance(v, (int, float)) for v in speeds) and speeds[0] >= speeds[1]:
            raise ValueError("'speed_rpm' must be [low, high] with low < high")
    return data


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
    operating_rpm: SpeedRpm | None = None
    """Or at this shaft speed [rev/min] (``at_hz`` = rpm / 60): a machine's
    running speed (an unbalance's force ``U omega^2`` there)."""
    speed_rpm: SpeedRange | None = None
    """Or the largest over this speed range ``[low, high]`` [rev/min]
    (``band`` = rpm / 60): a run-up."""

    @model_validator(mode="before")
    @classmethod
    def _speeds(cls, data: Any) -> "Any":
        return _speeds_to_hz(data)

    @model_validator(mode="after")
    def _where(self) -> "SupportForceLimit":
        if (self.at_hz is None) == (self.band is None):
            raise ValueError(
                "give exactly one of 'at_hz', 'band', 'operating_rpm' and 'speed_rpm'"
            )
        if self.band is not None and not self.band[0] < self.band[1]:
            raise ValueError("'band' must be [from, to] with from < to")
        return self


class SupportLoadLimit(Strict):
    """Total (static + dynamic) load of the supports along one of their own axes."""

    min: Annotated[float, Field(allow_inf_nan=False)] | None = 0.0
    """Smallest load [N] (compression positive along own z); the default 0
    means no lift-off (along z only: a lateral axis has no default);
    ``null`` checks no lower bound."""
    max: Annotated[float, Field(allow_inf_nan=False)] | None = None
    """Largest load [N] (compression positive along own z)."""
    support: str | None = None
    """Only this support (by name); default every support."""
    axis: Axis = "z"
    """The supports' own axis (default z, the compression axis)."""
    at_hz: FrequencyHz | None = None
    """Also the harmonic case of ``excitation`` (default the platform's
    ``excitations``) at this frequency [Hz]: static +- the force amplitude."""
    band: Annotated[list[FrequencyHz], Field(min_length=2, max_length=2)] | None = None
    """Or the largest amplitude over this band ``[from, to]`` [Hz]."""
    excitation: one_or_list(Excitation) | None = None  # type: ignore[valid-type]
    """The load(s) or floor motion(s) of the harmonic case (with ``at_hz`` or
    ``band``)."""
    operating_rpm: SpeedRpm | None = None
    """Or the harmonic case at this shaft speed [rev/min] (``at_hz`` = rpm / 60)."""
    speed_rpm: SpeedRange | None = None
    """Or over this speed range ``[low, high]`` [rev/min] (``band`` = rpm / 60)."""

    @model_validator(mode="before")
    @classmethod
    def _speeds(cls, data: Any) -> "Any":
        return _speeds_to_hz(data)

    @model_validator(mode="after")
    def _bounds(self) -> "SupportLoadLimit":
        if self.min is None and self.max is None:
            raise ValueError("give 'min', 'max' or both")
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(f"'min' ({self.min:g}) is above 'max' ({self.max:g})")
        if self.at_hz is not None and self.band is not None:
            raise ValueError("give at most one of 'at_hz' and 'band'")
        if self.band is not None and not self.band[0] < self.band[1]:
            raise ValueError("'band' must be [from, to] with from < to")
        if self.excitation is not None and self.at_hz is None and self.band is None:
            raise ValueError("an 'excitation' needs 'at_hz' or 'band'")
        return self


class StabilityLimit(Strict):
    """The margin of the built-in stability check (it runs on every platform)."""

    min_load_factor: Annotated[float, Field(ge=1, allow_inf_nan=False)] = 1.5
    """Least load factor: the multiple of the weight at which the platform
    would tip (1.5: the CM may sit 50 % higher, or the vertical stiffness be
    a third lower, than modelled before it tips)."""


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
    def _one(self) -> "SeismicPointLimit":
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
    def _some(self) -> "SeismicLimits":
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
    modes: list[ModeLimit] = []  # noqa: RUF012
    """Bands for particular modes."""
    avoid: list[AvoidFrequency] = []  # noqa: RUF012
    """Excitation frequencies to stay clear of."""
    separation: one_or_list(Separation) | None = None  # type: ignore[valid-type]
    """Least ratio between consecutive natural frequencies, or (a list)
    between named modes: ``[{modes: [Z, phi_x], min_ratio: 1.2}]``."""
    decoupling: Decoupling | None = None
    """Least energy fraction of each mode's dominant DOF."""
    static: StaticLimits | None = None
    """Static deflection and support tension under gravity."""
    response: list[ResponseLimit] = []  # noqa: RUF012
    """Vibration of named points."""
    support_force: list[SupportForceLimit] = []  # noqa: RUF012
    """Dynamic force the supports pass to the floor (harmonic excitations)."""
    seismic: SeismicLimits | None = None
    """Peaks of the seismic case (response-spectrum analysis with the
    platform's ``seismic:`` section)."""
    support_load: one_or_list(SupportLoadLimit) | None = None  # type: ignore[valid-type]
    """Total support loads (static + seismic, ``simulate:`` and harmonic
    cases) between ``min`` (default 0: no lift-off) and ``max`` [N]."""
    stability: StabilityLimit | None = None
    """The margin of the built-in stability check (default 1.5)."""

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
            or self.support_load
            or self.stability
            or (self.static and (self.static.max_deflection or self.static.no_tension))
        )


class Platform(PlatformCore):
    """A rigid platform on elastic supports: the whole input file."""

    limits: Limits | None = None
    """Design limits for ``eli-vib check``."""
