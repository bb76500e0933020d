"""What the checks compare against, and what they report: plain frozen dataclasses.

:mod:`eli_vib.config.build` makes the limits from the validated input; the
check modules turn a modal result and these limits into
:class:`CheckResult` objects; the writers report them. SI units throughout.

Conventions
-----------
* A value equal to its limit passes (upper limits: ``value <= limit``,
  lower limits: ``value >= limit``).
* ``margin`` is relative and positive when passing: ``(limit - value) /
  limit`` for upper limits, ``(value - limit) / limit`` for lower limits;
  None when the limit is 0 or the value is not finite.
* Free (rigid-body) modes are skipped by every frequency-based check
  (frequency, avoid, separation, decoupling); a :class:`ModeLimit` that
  selects one fails.
* An undamped resonance that the input excites gives an unbounded response:
  the check fails with value ``inf``.

See ``docs/checks.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from eli_vib import AXES
from eli_vib.design import Drive
from eli_vib.physics import criteria

KINDS: tuple[str, ...] = (
    "stability",
    "frequency",
    "mode",
    "avoid",
    "separation",
    "decoupling",
    "static",
    "tension",
    "ground",
    "human",
    "support_force",
    "seismic_stroke",
    "seismic_force",
    "seismic_displacement",
    "seismic_acceleration",
    "support_load",
)
"""Valid :attr:`CheckResult.kind` values, in report order."""


HUMAN_WEIGHTINGS: tuple[str, ...] = ("Wk", "Wd", "Wm", "total")

HUMAN_FACTORS: dict[str, tuple[float, float, float]] = {
    "comfort": (1.0, 1.0, 1.0),
    "health": (1.4, 1.4, 1.0),
}
"""Multiplying factors k_x, k_y, k_z of the vibration total value for a
seated person: ISO 2631-1 clause 8.2.3 (comfort) and 7.2.3 (health)."""
"""Valid :attr:`HumanCheck.weighting` values."""


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=True))


@dataclass(frozen=True, eq=False)
class BandResult:
    """Per-band numbers of a ground check on one point axis (what it compared).

    The check's value and limit are those of the governing band, the argmax
    of :attr:`ratio` (:attr:`governing`).

    Attributes
    ----------
    centre_hz : ndarray, shape (n,)
        Nominal centres of the compared bands (those inside the criterion's
        range) [Hz].
    floor : ndarray, shape (n,)
        The floor's band RMS velocity along the same axis as the response
        [m/s]; nan where the floor has no input on that axis.
    response : ndarray, shape (n,)
        The point's band RMS velocity along :attr:`axis` [m/s]; inf where an
        undamped resonance makes it unbounded.
    limit : ndarray, shape (n,)
        The criterion's RMS velocity at the band centres [m/s].
    axis : str
        The point axis (``"x"``, ``"y"`` or ``"z"``).
    criterion : str
        The criterion curve (``"VC-E"``).
    group : int
        Index of the ground check in :attr:`Limits.ground` (the charts draw
        the axes of one check in one panel).
    """

    centre_hz: np.ndarray
    floor: np.ndarray
    response: np.ndarray
    limit: np.ndarray
    axis: str
    criterion: str
    group: int = 0

    def __post_init__(self) -> None:
        """Store float arrays of one length."""
        for what in ("centre_hz", "floor", "response", "limit"):
            object.__setattr__(self, what, np.asarray(getattr(self, what), float))
        if not (
            self.centre_hz.ndim == 1
            and self.centre_hz.shape
            == self.floor.shape
            == self.response.shape
            == self.limit.shape
        ):
            raise ValueError("band results need 1-D arrays of one length")

    @property
    def ratio(self) -> np.ndarray:
        """The ratio response / limit per band [-] (inf where the response is)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.response / self.limit

    @property
    def governing(self) -> int:
        """Index of the band with the largest ratio (the check's value)."""
        return int(np.argmax(self.ratio))

    def __eq__(self, other: object) -> bool:
        """Equal fields (arrays element by element, nan equal to nan)."""
        if not isinstance(other, BandResult):
            return NotImplemented
        return (self.axis, self.criterion, self.group) == (
            other.axis,
            other.criterion,
            other.group,
        ) and all(
            _same(getattr(self, w), getattr(other, w))
            for w in ("centre_hz", "floor", "response", "limit")
        )

    def __hash__(self) -> int:
        """Hash of the scalars and the band centres."""
        return hash((self.axis, self.criterion, self.group, self.centre_hz.tobytes()))


@dataclass(frozen=True)
class WeightedAxes:
    """The per-axis weighted values of an ISO 2631 check (what it combined).

    Attributes
    ----------
    axes : tuple of str
        The axes weighted (``("z",)`` for Wk, ``("x", "y")`` for Wd, ...).
    weightings : tuple of str
        The weighting of each axis (``"Wd"``, ``"Wk"``, ``"Wm"``).
    a_w : tuple of float
        The weighted RMS acceleration of each axis [m/s^2] (before any factor
        k).
    k : tuple of float or None
        The multiplying factors of the vibration total value, per axis
        (``total`` only); None: the check takes the worst axis.
    """

    axes: tuple[str, ...]
    weightings: tuple[str, ...]
    a_w: tuple[float, ...]
    k: tuple[float, ...] | None = None


@dataclass(frozen=True)
class CheckResult:
    """Outcome of one check instance.

    Attributes
    ----------
    name : str
        Identifies the instance, e.g. ``"frequency: mode 3 (Z)"``,
        ``"avoid: cooling pump 24.5 Hz, mode 3 (Z)"``,
        ``"ground: laser_head z (VC-E)"``.
    passed : bool
        True when the limit is met.
    value : float or None
        Measured quantity (Hz, ratio, m, N, m/s, m/s^2 ...); None when it
        could not be measured (e.g. no static equilibrium).
    limit : float or None
        The limit ``value`` is compared with, same unit.
    margin : float or None
        Relative margin, positive when passing: ``(limit - value) / limit``
        for upper limits, ``(value - limit) / limit`` for lower limits; None
        when the limit is 0 or the value is not finite.
    detail : str
        One sentence with units.
    kind : str
        One of :data:`KINDS`.
    case : str or None
        The load case that governs the value (``"static"``, ``"seismic,
        X+0.3Z"``, ``"simulate"``, ...), where a check looks at several.
    bands : BandResult or None
        A ground check's per-band numbers (None for other kinds).
    weighted : WeightedAxes or None
        A human (ISO 2631) check's per-axis weighted values.
    """

    name: str
    passed: bool
    value: float | None
    limit: float | None
    margin: float | None
    detail: str
    kind: str
    case: str | None = None
    bands: BandResult | None = None
    weighted: WeightedAxes | None = None

    def __post_init__(self) -> None:
        """Store plain ``bool`` and ``float`` (not numpy scalars)."""
        if self.kind not in KINDS:
            raise ValueError(f"unknown check kind {self.kind!r}")
        object.__setattr__(self, "passed", bool(self.passed))
        for what in ("value", "limit", "margin"):
            v = getattr(self, what)
            if v is not None:
                object.__setattr__(self, what, float(v))


@dataclass(frozen=True)
class ModeLimit:
    """Frequency band of a particular mode.

    Attributes
    ----------
    mode : int or None
        1-based mode index (ascending frequency, as reported by ``modal``).
    label : str or None
        Mode label, e.g. ``"Z"`` or ``"X+phi_y"``: an exact label match
        first, else the same set of DOF in any order (spaces around ``+``
        ignored); a label matching several modes fails. Exactly one of
        ``mode`` and ``label`` is set.
    min_hz, max_hz : float or None
        Lowest and highest admissible natural frequency [Hz]; at least one.
    origin : str
        Where the limit was written (``file:line:col: limits.modes[0]``), for
        the message when it names no mode of the design.
    """

    mode: int | None
    label: str | None
    min_hz: float | None
    max_hz: float | None
    origin: str = ""

    def __post_init__(self) -> None:
        """Validate the fields."""
        if (self.mode is None) == (self.label is None):
            raise ValueError("ModeLimit needs exactly one of mode and label")
        if self.mode is not None and self.mode < 1:
            raise ValueError(f"ModeLimit mode is 1-based, got {self.mode}")
        if self.min_hz is None and self.max_hz is None:
            raise ValueError("ModeLimit needs min_hz and/or max_hz")


@dataclass(frozen=True)
class ModePair:
    """Two modes, by 1-based index or label, kept a frequency ratio apart.

    Attributes
    ----------
    modes : tuple of (int or str)
        The two modes.
    min_ratio : float
        The higher frequency at least this factor above the lower [-], >= 1.
    origin : str
        Where the limit was written, for messages.
    """

    modes: tuple[int | str, int | str]
    min_ratio: float
    origin: str = ""


@dataclass(frozen=True)
class AvoidBand:
    """A frequency no natural frequency may come close to.

    Attributes
    ----------
    name : str
        What excites it, e.g. ``"cooling pump"``.
    frequency_hz : float
        Excitation frequency [Hz], > 0.
    margin : float
        Relative half-width of the forbidden band [-], > 0: no mode in
        ``frequency_hz * (1 +- margin)`` (open band: a mode exactly on its
        edge passes).
    """

    name: str
    frequency_hz: float
    margin: float

    def __post_init__(self) -> None:
        """Validate the fields."""
        if not (math.isfinite(self.frequency_hz) and self.frequency_hz > 0):
            raise ValueError(f"avoid '{self.name}': frequency_hz must be > 0")
        if not (math.isfinite(self.margin) and self.margin > 0):
            raise ValueError(f"avoid '{self.name}': margin must be > 0")


@dataclass(frozen=True)
class GroundCheck:
    """Ground-borne vibration of a body point against a criterion curve.

    Attributes
    ----------
    point : str
        Point name (for the report).
    r : ndarray, shape (3,)
        Point position relative to the CM [m].
    ground_axes : tuple of str
        Floor translation directions excited, a subset of ``("x", "y", "z")``;
        they are taken as incoherent.
    bands_hz : ndarray, shape (n_bands,)
        Nominal one-third-octave band centres where the ground level is
        given [Hz].
    ground_rms : dict of str to ndarray, shape (n_bands,)
        Per ground axis: floor RMS velocity in each band [m/s].
    criterion : str
        Curve name from :data:`eli_vib.criteria.CURVES`, e.g. ``"VC-E"``.
    point_axes : tuple of str
        Point velocity directions, each checked separately.
    method : str
        ``"band-integrated"`` (default) or ``"band-centre"``.
    """

    point: str
    r: np.ndarray
    ground_axes: tuple[str, ...]
    bands_hz: np.ndarray
    ground_rms: dict[str, np.ndarray]
    criterion: str
    point_axes: tuple[str, ...] = AXES
    method: str = "band-integrated"
    origin: str = ""
    """Where the check was written, for messages."""

    def __post_init__(self) -> None:
        """Validate the fields (and store arrays as float / complex)."""
        where = f"ground check '{self.point}'"
        r = np.asarray(self.r, dtype=float)
        if r.shape != (3,) or not np.all(np.isfinite(r)):
            raise ValueError(f"{where}: r must be 3 finite coordinates [m]")
        for what, axes in (
            ("ground_axes", self.ground_axes),
            ("point_axes", self.point_axes),
        ):
            if not axes or len(set(axes)) != len(axes) or not set(axes) <= set(AXES):
                raise ValueError(
                    f"{where}: {what} must be distinct axes out of x, y, z"
                )
        bands = np.asarray(self.bands_hz, dtype=float)
        if bands.ndim != 1 or bands.size == 0:
            raise ValueError(f"{where}: bands_hz must be a non-empty 1-D array")
        if not np.all(np.isfinite(bands)) or np.any(bands <= 0):
            raise ValueError(f"{where}: bands_hz must be finite and > 0")
        levels: dict[str, np.ndarray] = {}
        for g in self.ground_axes:
            if g not in self.ground_rms:
                raise ValueError(f"{where}: no ground_rms for ground axis {g}")
            v = np.asarray(self.ground_rms[g], dtype=float)
            if v.shape != bands.shape:
                raise ValueError(f"{where}: ground_rms[{g!r}] needs one value per band")
            if not np.all(np.isfinite(v)) or np.any(v < 0):
                raise ValueError(f"{where}: ground_rms must be finite and >= 0")
            levels[g] = v
        criteria.get_curve(self.criterion)  # raises for an unknown name
        if self.method not in criteria.BAND_METHODS:
            valid = ", ".join(criteria.BAND_METHODS)
            raise ValueError(f"{where}: unknown method {self.method!r} ({valid})")
        for f in bands:
            if not criteria.is_band_centre(float(f)):
                raise ValueError(criteria.not_band_centre(f"{float(f):.4g}"))
        if np.unique(bands).size != bands.size:
            raise ValueError("a band centre is given twice")
        object.__setattr__(self, "r", r)
        object.__setattr__(self, "bands_hz", bands)
        object.__setattr__(self, "ground_rms", levels)


@dataclass(frozen=True)
class HumanCheck:
    """ISO 2631 weighted acceleration of a body point under a harmonic input.

    Attributes
    ----------
    point : str
        Point name (for the report).
    r : ndarray, shape (3,)
        Point position relative to the CM [m].
    frequency_hz : float
        Excitation frequency [Hz], > 0.
    load : ndarray, shape (6,), complex, or None
        Generalised force amplitude at the CM [N, N m] (already summed from
        forces at points).
    ground : ndarray, shape (6,), complex, or None
        Floor displacement amplitude [m, rad].
    weighting : str
        ``"Wk"`` (z axis), ``"Wd"`` (worst of x, y), ``"Wm"`` (worst of x,
        y, z) or ``"total"`` (vibration total value ``a_v`` with Wd on x, y
        and Wk on z, factors ``k``).
    max_aw : float
        Largest admissible weighted RMS acceleration [m/s^2].
    purpose : str
        ``"comfort"`` (ISO 2631-1 clause 8: k = 1, 1, 1, Annex C comfort
        scale) or ``"health"`` (clause 7: k = 1.4, 1.4, 1).
    """

    point: str
    r: np.ndarray
    frequency_hz: float
    load: np.ndarray | None
    ground: np.ndarray | None
    weighting: str
    max_aw: float
    k: tuple[float, float, float] | None = None
    """Multiplying factors k_x, k_y, k_z of the vibration total value; None:
    those of ``purpose``."""
    purpose: str = "comfort"

    @property
    def factors(self) -> tuple[float, float, float]:
        """The factors k used: given, else those of the purpose."""
        return self.k if self.k is not None else HUMAN_FACTORS[self.purpose]

    def __post_init__(self) -> None:
        """Validate the fields (and store arrays as float / complex)."""
        where = f"human check '{self.point}'"
        r = np.asarray(self.r, dtype=float)
        if r.shape != (3,) or not np.all(np.isfinite(r)):
            raise ValueError(f"{where}: r must be 3 finite coordinates [m]")
        if not (math.isfinite(self.frequency_hz) and self.frequency_hz > 0):
            raise ValueError(f"{where}: frequency_hz must be > 0")
        if self.weighting not in HUMAN_WEIGHTINGS:
            valid = ", ".join(HUMAN_WEIGHTINGS)
            raise ValueError(f"{where}: unknown weighting {self.weighting!r} ({valid})")
        if self.purpose not in HUMAN_FACTORS:
            raise ValueError(f"{where}: purpose must be comfort or health")
        if not (math.isfinite(self.max_aw) and self.max_aw >= 0):
            raise ValueError(f"{where}: max_aw must be finite and >= 0")
        for what in ("load", "ground"):
            v = getattr(self, what)
            if v is None:
                continue
            a = np.asarray(v, dtype=complex)
            if a.shape != (6,) or not np.all(np.isfinite(a)):
                raise ValueError(f"{where}: {what} must be 6 finite amplitudes")
            object.__setattr__(self, what, a)
        object.__setattr__(self, "r", r)


@dataclass(frozen=True)
class SupportForceCheck:
    """The force the supports pass to the floor under harmonic excitation.

    Attributes
    ----------
    drives : tuple of Drive
        The loads and floor motions, applied together.
    f_from_hz, f_to_hz : float
        The frequency, or the band, checked [Hz] (equal for one frequency).
    max_n : float
        Largest admissible force amplitude [N].
    support : str or None
        Only this support (name); None: every support.
    axis : str or None
        Only this own axis; None: the largest of x, y, z.
    """

    drives: tuple[Drive, ...]
    f_from_hz: float
    f_to_hz: float
    max_n: float
    support: str | None = None
    axis: str | None = None

    def __post_init__(self) -> None:
        """Validate the fields."""
        if not (0 < self.f_from_hz <= self.f_to_hz < math.inf):
            raise ValueError("support force check: need 0 < f_from_hz <= f_to_hz")
        if not self.drives:
            raise ValueError("support force check: no excitation")
        if self.axis is not None and self.axis not in AXES:
            raise ValueError(f"support force check: unknown axis {self.axis!r}")


@dataclass(frozen=True)
class SupportLoadCheck:
    """Total (static + dynamic) load of the supports between two bounds.

    The load is the force a support exerts on the body along one of its own
    axes [N], positive in compression along own z (the sign of
    :attr:`eli_vib.analysis.modal.ModalResult.reactions`): the static load
    under gravity plus the dynamic one of each load case (the seismic case,
    the platform's ``simulate:`` run, harmonic excitations).

    Attributes
    ----------
    support : str or None
        Only this support (name); None: every support.
    axis : str
        The support's own axis (``"z"``, the compression axis, by default).
    min_n : float or None
        Smallest admissible load [N]; 0 (the default) is no lift-off.
    max_n : float or None
        Largest admissible load [N].
    drives : tuple of Drive
        Harmonic loads or floor motions (applied together) of a harmonic
        case, with ``f_from_hz`` and ``f_to_hz``; empty: none.
    f_from_hz, f_to_hz : float or None
        The frequency, or the band, of the harmonic case [Hz].
    origin : str
        Where the limit was written, for messages.
    """

    support: str | None = None
    axis: str = "z"
    min_n: float | None = 0.0
    max_n: float | None = None
    drives: tuple[Drive, ...] = ()
    f_from_hz: float | None = None
    f_to_hz: float | None = None
    origin: str = ""

    def __post_init__(self) -> None:
        """Validate the fields."""
        if self.axis not in AXES:
            raise ValueError(f"support load check: unknown axis {self.axis!r}")
        if self.min_n is None and self.max_n is None:
            raise ValueError("support load check: give min_n and/or max_n")
        if (
            self.min_n is not None
            and self.max_n is not None
            and not self.min_n <= self.max_n
        ):
            raise ValueError("support load check: min_n is above max_n")
        if bool(self.drives) != (self.f_from_hz is not None):
            raise ValueError("support load check: drives need a frequency")
        if self.f_from_hz is not None and not (
            self.f_to_hz is not None and 0 < self.f_from_hz <= self.f_to_hz < math.inf
        ):
            raise ValueError("support load check: need 0 < f_from_hz <= f_to_hz")


MIN_LOAD_FACTOR = 1.5
"""Default least load factor of the built-in stability check [-].

The load factor is the multiple of the weight at which the platform tips; it
scales as the rocking stiffness over ``W h`` (``4 kz b^2 / (W h)`` for four
supports at ``(+-a, +-b, -h)``). 1.5 lets the CM sit 50 % higher than
modelled (an estimated CM, a payload added on top), or the vertical
stiffness be a third lower (catalogue tolerances of 20-30 % and its change
with the load), before the platform tips. The air-mount makers' rule
(support spacing at least twice the CM height) is no fixed load factor: for
mounts alone it is ``omega_z^2 b^2 / (g h)``, which depends on the bounce
frequency too, so ``modal`` warns it separately."""


@dataclass(frozen=True)
class SeismicPointCheck:
    """Peak relative displacement or absolute acceleration of a named point.

    Attributes
    ----------
    point : str
        Point name.
    quantity : {"displacement", "acceleration"}
    max_value : float
        Largest admissible value [m] or [m/s^2].
    axis : str or None
        Only this axis; None: the largest of x, y, z.
    in_g : bool
        The limit was written in g (reports say it in g too).
    """

    point: str
    quantity: str
    max_value: float
    axis: str | None = None
    in_g: bool = False


@dataclass(frozen=True)
class SeismicLimits:
    """Limits on the combined peaks of the seismic case.

    Attributes
    ----------
    max_stroke : float or None
        Largest support deformation [m] (along ``stroke_axis``, or any).
    max_force : float or None
        Largest support force [N] (along ``force_axis``, or any).
    points : tuple of SeismicPointCheck
    """

    max_stroke: float | None = None
    stroke_axis: str | None = None
    max_force: float | None = None
    force_axis: str | None = None
    points: tuple[SeismicPointCheck, ...] = ()


@dataclass(frozen=True)
class Limits:
    """All design limits of a platform; unset limits are not checked.

    Attributes
    ----------
    frequency_min_hz, frequency_max_hz : float or None
        Band every mode must lie in [Hz].
    frequency_allow_free : bool
        Let free (rigid-body) modes pass the band (by default they fail it).
    modes : tuple of ModeLimit
        Bands of particular modes.
    avoid : tuple of AvoidBand
        Excitation frequencies to keep away from.
    separation_min_ratio : float or None
        Each non-rigid mode's frequency >= this ratio x the one below [-].
    separations : tuple of ModePair
        Pairs of named modes to keep apart.
    decoupling_min_energy : float or None
        Each non-rigid mode's dominant DOF holds >= this kinetic-energy
        fraction [-].
    max_deflection : float or None
        Largest static displacement magnitude ``|u|`` under gravity at any
        support point or the CM [m].
    no_tension : bool
        No support in tension under gravity (local z reaction < 0).
    ground : tuple of GroundCheck
        Ground-borne vibration checks.
    human : tuple of HumanCheck
        Human comfort checks.
    support_force : tuple of SupportForceCheck
        Dynamic support forces under harmonic excitation.
    seismic : SeismicLimits or None
        Peaks of the seismic case (evaluated with the platform's seismic
        section).
    support_load : tuple of SupportLoadCheck
        Total (static + dynamic) support loads.
    stability_min_load_factor : float
        Least load factor of the built-in stability check [-].
    """

    frequency_min_hz: float | None = None
    frequency_max_hz: float | None = None
    frequency_allow_free: bool = False
    modes: tuple[ModeLimit, ...] = ()
    avoid: tuple[AvoidBand, ...] = ()
    separation_min_ratio: float | None = None
    separations: tuple[ModePair, ...] = ()
    decoupling_min_energy: float | None = None
    max_deflection: float | None = None
    no_tension: bool = False
    ground: tuple[GroundCheck, ...] = ()
    human: tuple[HumanCheck, ...] = ()
    support_force: tuple[SupportForceCheck, ...] = ()
    seismic: SeismicLimits | None = None
    support_load: tuple[SupportLoadCheck, ...] = ()
    stability_min_load_factor: float = MIN_LOAD_FACTOR
