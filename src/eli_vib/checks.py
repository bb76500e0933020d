"""Design checks of a platform: pure functions over a modal result.

Each check compares one measured quantity with one limit and returns a
:class:`CheckResult`. The limits arrive as plain frozen dataclasses
(:class:`Limits` and the classes it holds); the YAML/pydantic layer builds
them, and the report writers consume the results. SI units throughout:
frequencies ``*_hz`` [Hz], displacement [m], velocity [m/s], acceleration
[m/s^2], forces [N].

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

References
----------
.. [1] ISO 2631-1:1997, whole-body vibration: weightings Wk, Wd, axis
   factors k = 1.4, 1.4, 1 and the comfort reactions of Annex C.
.. [2] C. G. Gordon, "Generic vibration criteria for vibration-sensitive
   equipment", Proc. SPIE 3786 (1999): one-third-octave RMS velocity, each
   direction checked separately.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from eli_vib import criteria
from eli_vib.analysis import TENSION_TOL, ModalResult
from eli_vib.response import ResponseModel, point_motion, response_model
from eli_vib.rigid_body import STANDARD_GRAVITY, point_transform

FloatArray = npt.NDArray[np.float64]

AXES: tuple[str, ...] = ("x", "y", "z")
"""Translation directions, body axes."""

KINDS: tuple[str, ...] = (
    "frequency",
    "mode",
    "avoid",
    "separation",
    "decoupling",
    "static",
    "tension",
    "ground",
    "human",
)
"""Valid :attr:`CheckResult.kind` values, in report order."""

HUMAN_WEIGHTINGS: tuple[str, ...] = ("Wk", "Wd", "Wm", "total")
"""Valid :attr:`HumanCheck.weighting` values."""

GROUND_N_SUB = 64
"""Trapezoid points per piece of a band in the band-integrated ground check."""

CORE_HALF_WIDTH = 4.0
"""Half-width of a resonance's finely cut core, in half-power half-widths."""

CORE_PIECES = 32
"""Pieces the core ``f_n +- CORE_HALF_WIDTH * gamma`` is cut into."""

UNDAMPED_PARTICIPATION_TOL = 1e-9
"""An undamped mode counts as excited when its static transmissibility share
``|(G Phi_j)_a (Phi_j^T K e_g)| / omega_j^2`` exceeds this [-]."""

BAND_MATCH_RTOL = 0.02
"""A given band frequency is accepted as a nominal third-octave centre when it
lies within this relative distance of the band's exact centre (adjacent
centres are 26 % apart; nominal labels differ from exact ones by < 1 %)."""


# --------------------------------------------------------------------------
# data
# --------------------------------------------------------------------------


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
    """

    name: str
    passed: bool
    value: float | None
    limit: float | None
    margin: float | None
    detail: str
    kind: str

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
    """

    mode: int | None
    label: str | None
    min_hz: float | None
    max_hz: float | None

    def __post_init__(self) -> None:
        """Validate the fields."""
        if (self.mode is None) == (self.label is None):
            raise ValueError("ModeLimit needs exactly one of mode and label")
        if self.mode is not None and self.mode < 1:
            raise ValueError(f"ModeLimit mode is 1-based, got {self.mode}")
        if self.min_hz is None and self.max_hz is None:
            raise ValueError("ModeLimit needs min_hz and/or max_hz")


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


def is_band_centre(f_hz: float) -> bool:
    """Whether ``f_hz`` is (within 2 %) a one-third-octave band centre."""
    if not (math.isfinite(f_hz) and f_hz > 0):
        return False
    b = criteria.third_octave_bands(f_hz, f_hz)
    return abs(f_hz - b.centres_hz[0]) <= BAND_MATCH_RTOL * b.centres_hz[0]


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
            if not is_band_centre(float(f)):
                raise ValueError(
                    f"{_g(float(f))} Hz is not a one-third-octave band centre "
                    "(1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10 ... Hz)"
                )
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
        y, z) or ``"total"`` (vibration total value ``a_v`` with Wd on x, y,
        k = 1.4, and Wk on z, k = 1).
    max_aw : float
        Largest admissible weighted RMS acceleration [m/s^2].
    """

    point: str
    r: np.ndarray
    frequency_hz: float
    load: np.ndarray | None
    ground: np.ndarray | None
    weighting: str
    max_aw: float
    k: tuple[float, float, float] = (1.4, 1.4, 1.0)
    """Multiplying factors k_x, k_y, k_z of the vibration total value."""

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
class Damping:
    """Damping added to the support dampers for the response checks.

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


@dataclass(frozen=True)
class Limits:
    """All design limits of a platform; unset limits are not checked.

    Attributes
    ----------
    frequency_min_hz, frequency_max_hz : float or None
        Band every non-rigid mode must lie in [Hz].
    modes : tuple of ModeLimit
        Bands of particular modes.
    avoid : tuple of AvoidBand
        Excitation frequencies to keep away from.
    separation_min_ratio : float or None
        Each non-rigid mode's frequency >= this ratio x the one below [-].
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
    """

    frequency_min_hz: float | None = None
    frequency_max_hz: float | None = None
    modes: tuple[ModeLimit, ...] = ()
    avoid: tuple[AvoidBand, ...] = ()
    separation_min_ratio: float | None = None
    decoupling_min_energy: float | None = None
    max_deflection: float | None = None
    no_tension: bool = False
    ground: tuple[GroundCheck, ...] = ()
    human: tuple[HumanCheck, ...] = ()


@dataclass(frozen=True)
class GroundResponse:
    """Band RMS velocity of a point under ground-borne vibration.

    Attributes
    ----------
    bands_hz : ndarray, shape (n_bands,)
        Nominal centres of the checked bands (those inside the criterion's
        range) [Hz].
    velocity_rms : ndarray, shape (n_point_axes, n_bands)
        Point RMS velocity per point axis and band [m/s]; inf where an
        undamped resonance makes it unbounded.
    limit_rms : ndarray, shape (n_bands,)
        Criterion RMS velocity at the nominal band centres [m/s].
    undamped_mode : ndarray of int, shape (n_point_axes, n_bands)
        0-based index of the undamped mode that makes the band unbounded,
        -1 where the band is bounded.
    undamped_hz : ndarray, shape (n_point_axes, n_bands)
        Its natural frequency [Hz] (nan where bounded).
    """

    bands_hz: FloatArray
    velocity_rms: FloatArray
    limit_rms: FloatArray
    undamped_mode: npt.NDArray[np.intp]
    undamped_hz: FloatArray


NO_DAMPING = Damping()
"""No damping beyond the support dampers."""


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------


def _upper_margin(value: float | None, limit: float | None) -> float | None:
    """``(limit - value) / limit``, None for a zero limit or a bad value."""
    if value is None or limit is None or limit == 0 or not math.isfinite(value):
        return None
    return (limit - value) / limit


def _lower_margin(value: float | None, limit: float | None) -> float | None:
    """``(value - limit) / limit``, None for a zero limit or a bad value."""
    if value is None or limit is None or limit == 0 or not math.isfinite(value):
        return None
    return (value - limit) / limit


def _g(x: float, *others: float | None) -> str:
    """Four significant digits, more if needed to tell ``x`` from ``others``."""
    digits = 4
    while digits < 15 and any(
        o is not None and o != x and f"{x:.{digits}g}" == f"{o:.{digits}g}"
        for o in others
    ):
        digits += 1
    return f"{x:.{digits}g}"


_PREFIXES = ((1e-9, "n"), (1e-6, "µ"), (1e-3, "m"), (1.0, ""), (1e3, "k"))


def _si(x: float, unit: str) -> str:
    """Value with an engineering prefix, e.g. ``3.12 µm/s``."""
    if not math.isfinite(x) or x == 0:
        return f"{x:g} {unit}"
    scale, prefix = _PREFIXES[0]
    for s, p in _PREFIXES:
        if abs(x) >= s:
            scale, prefix = s, p
    return f"{x / scale:.4g} {prefix}{unit}"


def _pct(x: float) -> str:
    return f"{100.0 * x:.3g} %"


def _mode_name(result: ModalResult, j: int) -> str:
    return f"mode {j + 1} ({result.modes.labels[j]})"


def _elastic(result: ModalResult) -> list[int]:
    """Indices of the non-rigid modes, ascending frequency."""
    return [int(j) for j in np.flatnonzero(~np.asarray(result.modes.rigid))]


def _range_check(
    name: str,
    kind: str,
    subject: str,
    value: float,
    lo: float | None,
    hi: float | None,
) -> CheckResult:
    """Compare a frequency with a lower and/or upper bound [Hz].

    With both bounds set, the reported limit is the one with the smaller
    margin (the binding one).
    """
    # (margin, limit, lower?) per bound; a bound without a margin (limit 0)
    # is reported only when it is the only one.
    bounds: list[tuple[float, float, bool]] = []
    parts = []
    if lo is not None:
        m = _lower_margin(value, lo)
        bounds.append((math.inf if m is None else m, lo, True))
        parts.append(
            f"{'above' if value >= lo else 'below'} the {_g(lo, value)} Hz minimum"
        )
    if hi is not None:
        m = _upper_margin(value, hi)
        bounds.append((math.inf if m is None else m, hi, False))
        parts.append(
            f"{'below' if value <= hi else 'above'} the {_g(hi, value)} Hz maximum"
        )
    passed = (lo is None or value >= lo) and (hi is None or value <= hi)
    margin, limit, _ = min(bounds, key=lambda b: b[0])
    detail = f"{subject} at {_g(value, lo, hi)} Hz is {' and '.join(parts)}"
    margin_out = None if margin == math.inf else margin
    return CheckResult(name, passed, value, limit, margin_out, detail, kind)


# --------------------------------------------------------------------------
# frequency-based checks
# --------------------------------------------------------------------------


def _frequency_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    lo, hi = limits.frequency_min_hz, limits.frequency_max_hz
    if lo is None and hi is None:
        return []
    f = result.modes.frequency_hz
    return [
        _range_check(
            f"frequency: {_mode_name(result, j)}",
            "frequency",
            _mode_name(result, j),
            float(f[j]),
            lo,
            hi,
        )
        for j in _elastic(result)
    ]


def _select_mode(result: ModalResult, ml: ModeLimit) -> tuple[int | None, str]:
    """Resolve a ModeLimit to a 0-based mode index, or None and why not."""
    labels = result.modes.labels
    n = len(labels)
    if ml.mode is not None:
        if ml.mode > n:
            return None, f"mode {ml.mode} does not exist: the platform has {n} modes"
        return ml.mode - 1, ""
    assert ml.label is not None
    exact = [j for j, lab in enumerate(labels) if lab == ml.label]
    wanted = {part.strip() for part in ml.label.split("+")}
    same_set = [j for j, lab in enumerate(labels) if set(lab.split("+")) == wanted]
    found = exact or same_set
    if len(found) == 1:
        return found[0], ""
    known = ", ".join(f"{j + 1} ({lab})" for j, lab in enumerate(labels))
    if not found:
        return None, f"no mode is labelled '{ml.label}' (modes: {known})"
    listing = ", ".join(str(j + 1) for j in found)
    return None, (
        f"label '{ml.label}' matches modes {listing}: select the mode by index"
    )


def _mode_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    out = []
    f = result.modes.frequency_hz
    for ml in limits.modes:
        j, why = _select_mode(result, ml)
        if ml.mode is not None:
            name = f"mode: mode {ml.mode}"
            if j is not None:
                name += f" ({result.modes.labels[j]})"
        else:
            name = f"mode: {ml.label}"
            if j is not None:
                name += f" (mode {j + 1})"
        if j is None:
            out.append(CheckResult(name, False, None, None, None, why, "mode"))
            continue
        if result.modes.rigid[j]:
            limit = ml.min_hz if ml.min_hz is not None else ml.max_hz
            out.append(
                CheckResult(
                    name,
                    False,
                    0.0,
                    limit,
                    None,
                    f"{_mode_name(result, j)} is a free (rigid-body) mode at 0 Hz: "
                    "the supports do not restrain it",
                    "mode",
                )
            )
            continue
        out.append(
            _range_check(
                name, "mode", _mode_name(result, j), float(f[j]), ml.min_hz, ml.max_hz
            )
        )
    return out


def _avoid_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    out = []
    f = result.modes.frequency_hz
    for band in limits.avoid:
        fa, m = band.frequency_hz, band.margin
        for j in _elastic(result):
            distance = abs(float(f[j]) - fa) / fa
            passed = distance >= m
            where = "outside" if passed else "inside"
            detail = (
                f"{_mode_name(result, j)} at {_g(float(f[j]))} Hz is "
                f"{_pct(distance)} from {band.name} {_g(fa)} Hz, {where} the "
                f"±{_pct(m)} band"
            )
            out.append(
                CheckResult(
                    f"avoid: {band.name} {_g(fa)} Hz, {_mode_name(result, j)}",
                    passed,
                    distance,
                    m,
                    _lower_margin(distance, m),
                    detail,
                    "avoid",
                )
            )
    return out


def _separation_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    ratio = limits.separation_min_ratio
    if ratio is None:
        return []
    f = result.modes.frequency_hz
    el = _elastic(result)
    out = []
    for i, j in itertools.pairwise(el):
        value = float(f[j] / f[i])
        passed = value >= ratio
        word = "at least" if passed else "below"
        detail = (
            f"{_mode_name(result, j)} at {_g(float(f[j]))} Hz is {_g(value)} x "
            f"{_mode_name(result, i)} at {_g(float(f[i]))} Hz, {word} the "
            f"{_g(ratio)} x minimum"
        )
        out.append(
            CheckResult(
                f"separation: modes {i + 1}-{j + 1}",
                passed,
                value,
                ratio,
                _lower_margin(value, ratio),
                detail,
                "separation",
            )
        )
    return out


def _decoupling_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    share = limits.decoupling_min_energy
    if share is None:
        return []
    from eli_vib import DOF_NAMES

    out = []
    for j in _elastic(result):
        e = np.asarray(result.modes.energy[j], dtype=float)
        d = int(np.argmax(e))
        value = float(e[d])
        passed = value >= share
        word = "at least" if passed else "below"
        detail = (
            f"{_mode_name(result, j)}: its dominant DOF {DOF_NAMES[d]} holds "
            f"{_pct(value)} of the kinetic energy, {word} the {_pct(share)} minimum"
        )
        out.append(
            CheckResult(
                f"decoupling: {_mode_name(result, j)}",
                passed,
                value,
                share,
                _lower_margin(value, share),
                detail,
                "decoupling",
            )
        )
    return out


# --------------------------------------------------------------------------
# static checks
# --------------------------------------------------------------------------

_NO_EQUILIBRIUM = (
    "no static equilibrium under gravity: the supports leave the body free to fall"
)


def _deflection_check(result: ModalResult, limits: Limits) -> list[CheckResult]:
    limit = limits.max_deflection
    if limit is None:
        return []
    name = "static: max deflection"
    q0 = result.static_deflection
    if q0 is None:
        return [CheckResult(name, False, None, limit, None, _NO_EQUILIBRIUM, "static")]
    system = result.system
    points = np.vstack([np.zeros((1, 3)), np.asarray(system.positions, float)])
    where = ["the CM", *(f"support '{s}'" for s in system.support_names)]
    u = point_transform(points) @ np.asarray(q0, dtype=float)  # (n + 1, 3)
    mag = np.linalg.norm(u, axis=1)
    i = int(np.argmax(mag))
    value = float(mag[i])
    passed = value <= limit
    word = "within" if passed else "above"
    detail = (
        f"largest static displacement under gravity {_si(value, 'm')} at "
        f"{where[i]} is {word} the {_si(limit, 'm')} limit"
    )
    return [
        CheckResult(
            name, passed, value, limit, _upper_margin(value, limit), detail, "static"
        )
    ]


def _tension_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """One result per support: value = local z reaction [N], limit 0 N."""
    if not limits.no_tension:
        return []
    if result.reactions is None:
        return [
            CheckResult(
                "tension: supports", False, None, 0.0, None, _NO_EQUILIBRIUM, "tension"
            )
        ]
    weight = result.system.mass * STANDARD_GRAVITY
    out = []
    for name, reaction in zip(
        result.system.support_names, np.asarray(result.reactions), strict=True
    ):
        rz = float(reaction[2])
        passed = bool(rz >= -TENSION_TOL * weight)
        if passed:
            detail = (
                f"support '{name}' is in compression under gravity "
                f"({_si(rz, 'N')} along its own z axis)"
            )
        else:
            detail = (
                f"support '{name}' is in tension under gravity "
                f"({_si(rz, 'N')} along its own z axis)"
            )
        out.append(
            CheckResult(
                f"tension: support {name}", passed, rz, 0.0, None, detail, "tension"
            )
        )
    return out


# --------------------------------------------------------------------------
# ground-borne vibration
# --------------------------------------------------------------------------


def _model(result: ModalResult, damping: Damping) -> ResponseModel:
    return response_model(
        result.mass_matrix,
        result.stiffness_matrix,
        result.damping_matrix,
        zeta=damping.zeta,
        eta=damping.eta,
    )


def _half_widths_hz(model: ResponseModel) -> FloatArray:
    """Half-power half-width ``gamma_j = zeta_eff f_j`` of each mode [Hz].

    ``zeta_eff = D_jj / (2 omega_j) + eta / 2`` from the modal damping
    ``D`` and the loss factor; 0 for free and undamped modes.
    """
    w = model.omega_n
    eta = np.where(w > 0, model.kstar.imag / np.where(w > 0, w**2, 1.0), 0.0)
    d = np.diag(model.damping)
    zeta = np.where(w > 0, d / np.where(w > 0, 2.0 * w, 1.0), 0.0) + eta / 2.0
    return np.asarray(np.where(model.rigid, 0.0, zeta * w / (2.0 * np.pi)))


def _breakpoints(
    lower: float, upper: float, natural_hz: FloatArray, gamma_hz: FloatArray
) -> FloatArray:
    """Edges of the pieces one band is integrated over [Hz].

    Around each damped mode: ``CORE_PIECES`` equal pieces across ``f_n +-
    CORE_HALF_WIDTH gamma``, then pieces doubling in width away from
    ``f_n`` (edges ``f_n +- CORE_HALF_WIDTH gamma 2^k``), so that every
    piece is narrow compared with its distance from the peak. Around an
    undamped mode (outside the band, else the band is unbounded) the
    doubling starts from its distance to the band. Only edges inside the
    band are kept; the band edges are always edges.
    """
    edges = [np.array([lower, upper])]
    for fn, gamma in zip(natural_hz, gamma_hz, strict=True):
        if fn <= 0:
            continue
        if gamma > 0:
            base = CORE_HALF_WIDTH * gamma
            edges.append(
                fn
                + gamma
                * np.linspace(-CORE_HALF_WIDTH, CORE_HALF_WIDTH, CORE_PIECES + 1)
            )
        else:
            base = max(lower - fn, fn - upper)
            if base <= 0:
                continue  # undamped inside the band: unbounded, not integrated
        far = max(abs(upper - fn), abs(fn - lower))
        n_double = max(0, math.ceil(math.log2(far / base))) if far > base else 0
        tail = base * 2.0 ** np.arange(1, n_double + 1)
        edges += [fn - tail, fn + tail]
    e = np.unique(np.concatenate(edges))
    return e[(e >= lower) & (e <= upper)]


def _band_mean_t2_rms(
    t2: Callable[[FloatArray], npt.ArrayLike],
    lower: FloatArray,
    upper: FloatArray,
    natural_hz: FloatArray,
    gamma_hz: FloatArray,
    ground_rms: FloatArray,
    n_sub: int,
) -> FloatArray:
    """Band-integrated response per band with resonance-aware pieces.

    The mean of ``|T|²`` over a band is the width-weighted mean over its
    pieces; each piece goes through :func:`criteria.band_response_rms`
    (trapezoid on ``n_sub`` log-spaced points) with unit ground level.
    """
    lo_list, hi_list, owner = [], [], []
    for b, (fl, fu) in enumerate(zip(lower, upper, strict=True)):
        e = _breakpoints(float(fl), float(fu), natural_hz, gamma_hz)
        keep = e[1:] > e[:-1]
        lo_list.append(e[:-1][keep])
        hi_list.append(e[1:][keep])
        owner.append(np.full(int(keep.sum()), b))
    lo = np.concatenate(lo_list)
    hi = np.concatenate(hi_list)
    who = np.concatenate(owner)
    piece = criteria.band_response_rms(
        t2, np.sqrt(lo * hi), lo, hi, np.ones_like(lo), "band-integrated", n_sub
    )
    weighted = (hi - lo) * piece**2  # integral of |T|^2 over each piece
    mean_t2 = np.bincount(who, weights=weighted, minlength=lower.size) / (upper - lower)
    return np.asarray(ground_rms * np.sqrt(mean_t2), dtype=float)


def _transmissibility_sq(
    model: ResponseModel, r: FloatArray, ground_axis: int, point_axis: int
) -> Callable[[FloatArray], FloatArray]:
    """``|T_ag(f)|²``: point motion along ``a`` per unit floor motion along ``g``."""
    unit = np.zeros(6)
    unit[ground_axis] = 1.0

    def t2(f_hz: FloatArray) -> FloatArray:
        w = 2.0 * np.pi * np.asarray(f_hz, dtype=float)
        q = model.response(w, ground=unit)
        u = point_motion(q, r, w)["displacement"][:, point_axis]
        return np.asarray(np.abs(u) ** 2, dtype=float)

    return t2


def ground_response(
    result: ModalResult,
    check: GroundCheck,
    damping: Damping = NO_DAMPING,
    *,
    n_sub: int = GROUND_N_SUB,
) -> GroundResponse:
    """RMS velocity of a point per one-third-octave band under ground input.

    The floor moves rigidly; for a unit floor translation along ground axis
    ``g`` the body's displacement ``Q`` follows from
    :func:`eli_vib.response.ResponseModel.response` (support dampers of
    ``result.damping_matrix`` plus ``damping``), and the point's
    displacement along axis ``a`` is ``T_ag = (G(r) Q)_a``. Floor and point
    velocities are both ``i omega`` times the displacements, so ``T_ag`` is
    also the velocity transmissibility. Ground axes are incoherent::

        v_a = sqrt(sum_g band_response_rms(|T_ag|², ..., v_g)²)

    For ``"band-integrated"`` each band is cut into pieces around every
    damped natural frequency (see ``docs/checks.md``) so that a lightly
    damped resonance inside a band is resolved whatever its damping; for
    ``"band-centre"`` ``|T_ag|`` is taken at the exact band centre. An
    undamped mode inside a band (edges included) that the ground axis
    excites and the point axis sees makes that band unbounded (inf), for
    either method.

    Parameters
    ----------
    result : ModalResult
        Modal analysis of the platform.
    check : GroundCheck
        Point, ground levels and criterion.
    damping : Damping, optional
        Modal and structural damping added to the support dampers.
    n_sub : int
        Trapezoid points per piece (band-integrated), >= 2.

    Returns
    -------
    GroundResponse
        Only the bands whose nominal centre lies in the criterion's range
        :func:`eli_vib.criteria.curve_range_hz` are returned.

    Raises
    ------
    ValueError
        If a band frequency is not a one-third-octave band centre.
    """
    exact = np.empty(check.bands_hz.size)
    nominal = np.empty_like(exact)
    lower = np.empty_like(exact)
    upper = np.empty_like(exact)
    for i, f in enumerate(check.bands_hz):
        b = criteria.third_octave_bands(float(f), float(f))
        exact[i], nominal[i] = b.centres_hz[0], b.nominal_hz[0]
        lower[i], upper[i] = b.lower_hz[0], b.upper_hz[0]
    f_lo, f_hi = criteria.curve_range_hz(check.criterion)
    rel = 1e-9  # nominal labels are exact decimals; guard the comparison only
    inside = (nominal >= f_lo * (1 - rel)) & (nominal <= f_hi * (1 + rel))
    exact, nominal = exact[inside], nominal[inside]
    lower, upper = lower[inside], upper[inside]
    levels = {g: check.ground_rms[g][inside] for g in check.ground_axes}
    n_bands, n_axes = nominal.size, len(check.point_axes)
    limit = criteria.criterion_velocity_rms(check.criterion, nominal)
    if n_bands == 0:
        empty = np.zeros((n_axes, 0))
        return GroundResponse(
            nominal, empty, limit, np.zeros((n_axes, 0), np.intp), empty
        )

    model = _model(result, damping)
    natural = np.asarray(model.omega_n / (2.0 * np.pi), dtype=float)
    gamma = _half_widths_hz(model)
    v2 = np.zeros((n_axes, n_bands))
    for g in check.ground_axes:
        for ia, a in enumerate(check.point_axes):
            t2 = _transmissibility_sq(model, check.r, AXES.index(g), AXES.index(a))
            with np.errstate(invalid="ignore", over="ignore"):
                if check.method == "band-centre":
                    v = criteria.band_response_rms(
                        t2, exact, lower, upper, levels[g], "band-centre"
                    )
                else:
                    v = _band_mean_t2_rms(
                        t2, lower, upper, natural, gamma, levels[g], n_sub
                    )
            # A zero ground level gives zero response, even where |T| is
            # infinite (0 * inf would be nan).
            v = np.where(levels[g] > 0, v, 0.0)
            with np.errstate(over="ignore"):
                v2[ia] += v**2

    # Undamped resonances: D_jj = 0 and no loss factor (D is positive
    # semi-definite, so such a mode is coupled to no other by damping).
    undamped_mode = np.full((n_axes, n_bands), -1, dtype=np.intp)
    undamped_hz = np.full((n_axes, n_bands), np.nan)
    kphi = model.shapes.T @ np.asarray(result.stiffness_matrix, dtype=float)
    for j in range(natural.size):
        if model.rigid[j] or gamma[j] > 0 or natural[j] <= 0:
            continue
        in_band = (lower <= natural[j]) & (natural[j] <= upper)
        if not in_band.any():
            continue
        seen = point_transform(check.r) @ model.shapes[:, j]  # (3,) per modal unit
        for g in check.ground_axes:
            force = kphi[j, AXES.index(g)]  # Phi_j^T K e_g
            excited = in_band & (levels[g] > 0)
            for ia, a in enumerate(check.point_axes):
                share = abs(seen[AXES.index(a)] * force) / model.omega_n[j] ** 2
                if share <= UNDAMPED_PARTICIPATION_TOL:
                    continue
                hit = excited & (undamped_mode[ia] < 0)
                undamped_mode[ia, hit] = j
                undamped_hz[ia, hit] = natural[j]
    velocity = np.sqrt(v2)
    velocity[undamped_mode >= 0] = np.inf
    return GroundResponse(nominal, velocity, limit, undamped_mode, undamped_hz)


def _ground_checks(
    result: ModalResult, limits: Limits, damping: Damping
) -> list[CheckResult]:
    out = []
    for check in limits.ground:
        resp = ground_response(result, check, damping)
        crit = check.criterion
        for ia, a in enumerate(check.point_axes):
            name = f"ground: {check.point} {a} ({crit})"
            if resp.bands_hz.size == 0:
                lo, hi = criteria.curve_range_hz(crit)
                out.append(
                    CheckResult(
                        name,
                        False,
                        None,
                        None,
                        None,
                        f"no ground band lies inside the {crit} range "
                        f"{_g(lo)}-{_g(hi)} Hz",
                        "ground",
                    )
                )
                continue
            v = resp.velocity_rms[ia]
            ratio = v / resp.limit_rms
            b = int(np.argmax(ratio))
            value, limit = float(v[b]), float(resp.limit_rms[b])
            band = f"{_g(float(resp.bands_hz[b]))} Hz band"
            if resp.undamped_mode[ia, b] >= 0:
                j = int(resp.undamped_mode[ia, b])
                detail = (
                    f"undamped resonance at {_g(float(resp.undamped_hz[ia, b]))} Hz "
                    f"(mode {j + 1}) inside the {band}: response unbounded"
                )
                out.append(
                    CheckResult(name, False, math.inf, limit, None, detail, "ground")
                )
                continue
            passed = bool(np.all(v <= resp.limit_rms))
            word = "within" if passed else "above"
            outside = check.bands_hz.size - v.size
            lo_hz, hi_hz = criteria.curve_range_hz(check.criterion)
            skipped = (
                f"; {outside} band{'s' if outside > 1 else ''} outside {crit}'s "
                f"{_g(lo_hz)}-{_g(hi_hz)} Hz range not compared"
                if outside
                else ""
            )
            detail = (
                f"{_si(value, 'm/s')} RMS {a} velocity in the {band} is {word} "
                f"the {_si(limit, 'm/s')} {crit} limit (worst of {v.size} bands, "
                f"{check.method}{skipped})"
            )
            out.append(
                CheckResult(
                    name,
                    passed,
                    value,
                    limit,
                    _upper_margin(value, limit),
                    detail,
                    "ground",
                )
            )
    return out


# --------------------------------------------------------------------------
# human comfort
# --------------------------------------------------------------------------


def human_response(
    result: ModalResult, check: HumanCheck, damping: Damping = NO_DAMPING
) -> tuple[float, FloatArray]:
    """Weighted RMS acceleration of a point under a harmonic input.

    The point's acceleration amplitude per axis is ``|-omega² G(r) q|`` with
    ``q`` the steady-state response to ``check.load`` and ``check.ground``;
    each axis is weighted as ``a_w = |W(f)| A / sqrt(2)`` (ISO 2631-1,
    module reference [1]).

    Parameters
    ----------
    result : ModalResult
        Modal analysis of the platform.
    check : HumanCheck
        Point, excitation and weighting.
    damping : Damping, optional
        Modal and structural damping added to the support dampers.

    Returns
    -------
    a_w : float
        The checked value [m/s^2]: Wk on z; the worst of Wd on x, y; the
        worst of Wm on x, y, z; or the vibration total value
        ``sqrt((1.4 a_wx)² + (1.4 a_wy)² + a_wz²)`` (Wd, Wd, Wk). inf at an
        undamped resonance the input excites.
    amplitude : ndarray, shape (3,)
        Acceleration amplitude (peak) along x, y, z [m/s^2].
    """
    model = _model(result, damping)
    f = check.frequency_hz
    w = np.array([2.0 * np.pi * f])
    load = None if check.load is None else check.load[None, :]
    ground = None if check.ground is None else check.ground[None, :]
    q = model.response(w, load, ground)
    acc = np.abs(point_motion(q, check.r, w)["acceleration"][0])

    def aw(name: str, axes: Sequence[int]) -> FloatArray:
        return criteria.weighted_rms_harmonic(name, f, acc[list(axes)])

    if check.weighting == "Wk":
        value = float(aw("Wk", [2])[0])
    elif check.weighting == "Wd":
        value = float(np.max(aw("Wd", [0, 1])))
    elif check.weighting == "Wm":
        value = float(np.max(aw("Wm", [0, 1, 2])))
    else:
        x, y = aw("Wd", [0, 1])
        kx, ky, kz = check.k
        value = float(
            criteria.vibration_total_value(x, y, aw("Wk", [2])[0], kx=kx, ky=ky, kz=kz)
        )
    return value, np.asarray(acc, dtype=float)


_HUMAN_WHAT = {
    "Wk": "a_w (Wk, z)",
    "Wd": "a_w (Wd, worst of x, y)",
    "Wm": "a_w (Wm, worst of x, y, z)",
    "total": "a_v (Wd x, y k = 1.4; Wk z)",
}


def _human_checks(
    result: ModalResult, limits: Limits, damping: Damping
) -> list[CheckResult]:
    out = []
    for check in limits.human:
        value, _ = human_response(result, check, damping)
        name = f"human: {check.point} ({check.weighting}, {_g(check.frequency_hz)} Hz)"
        what = _HUMAN_WHAT[check.weighting]
        if check.weighting == "total":
            kx, ky, kz = check.k
            what = f"a_v (Wd x, y, k = {_g(kx)}, {_g(ky)}; Wk z, k = {_g(kz)})"
        limit = check.max_aw
        if not math.isfinite(value):
            detail = (
                f"{what} at {_g(check.frequency_hz)} Hz is unbounded: the "
                "excitation is at an undamped resonance"
            )
            out.append(CheckResult(name, False, value, limit, None, detail, "human"))
            continue
        passed = value <= limit
        word = "within" if passed else "above"
        # Annex C of ISO 2631-1 is a comfort scale for Wk/Wd-weighted values;
        # a Wm (ISO 2631-2, buildings) value is not read on it.
        scale = (
            "ISO 2631-2 building vibration"
            if check.weighting == "Wm"
            else f"ISO 2631-1 Annex C: {criteria.comfort_reaction(value)}"
        )
        detail = (
            f"{what} = {_g(value)} m/s² at {_g(check.frequency_hz)} Hz is {word} "
            f"the {_g(limit)} m/s² limit ({scale})"
        )
        names = ("Wd", "Wk") if check.weighting == "total" else (check.weighting,)
        lo = max(criteria.NOMINAL_RANGE_HZ[n][0] for n in names)
        hi = min(criteria.NOMINAL_RANGE_HZ[n][1] for n in names)
        if not lo <= check.frequency_hz <= hi:
            detail += (
                f"; {_g(check.frequency_hz)} Hz is outside the weighting's nominal "
                f"{_g(lo)}-{_g(hi)} Hz range"
            )
        out.append(
            CheckResult(
                name,
                passed,
                value,
                limit,
                _upper_margin(value, limit),
                detail,
                "human",
            )
        )
    return out


# --------------------------------------------------------------------------
# public entry points
# --------------------------------------------------------------------------


def run_checks(
    result: ModalResult, limits: Limits, damping: Damping = NO_DAMPING
) -> list[CheckResult]:
    """Evaluate every set limit against a modal result.

    One result per check instance: per non-rigid mode for the frequency
    band; per :class:`ModeLimit`; per (avoid band, non-rigid mode); per
    adjacent pair of non-rigid modes for separation; per non-rigid mode for
    decoupling; one for the static deflection; per support for tension (one
    overall when there is no static equilibrium); per (ground check, point
    axis); per human check. Results come in that order.

    Parameters
    ----------
    result : ModalResult
        Modal analysis (:func:`eli_vib.analysis.analyse`).
    limits : Limits
        Design limits; unset ones are not checked.
    damping : Damping, optional
        Modal and structural damping for the ground and human checks, added
        to the support dampers (default: none).

    Returns
    -------
    list of CheckResult
    """
    return [
        *_frequency_checks(result, limits),
        *_mode_checks(result, limits),
        *_avoid_checks(result, limits),
        *_separation_checks(result, limits),
        *_decoupling_checks(result, limits),
        *_deflection_check(result, limits),
        *_tension_checks(result, limits),
        *_ground_checks(result, limits, damping),
        *_human_checks(result, limits, damping),
    ]


def sort_for_report(results: Sequence[CheckResult]) -> list[CheckResult]:
    """Failures first, each group in its original order (stable).

    Parameters
    ----------
    results : sequence of CheckResult
        As returned by :func:`run_checks`.

    Returns
    -------
    list of CheckResult
    """
    return sorted(unique_names(results), key=lambda r: r.passed)


def unique_names(results: Sequence[CheckResult]) -> list[CheckResult]:
    """Make check names unique (``#2``, ``#3`` ...), as JUnit testcases must be.

    Two checks of the same kind and subject (e.g. the same point against the
    same curve by two methods) would otherwise merge in a CI report.
    """
    seen: dict[str, int] = {}
    out = []
    for r in results:
        n = seen.get(r.name, 0) + 1
        seen[r.name] = n
        out.append(r if n == 1 else replace(r, name=f"{r.name} #{n}"))
    return out


__all__ = [
    "AXES",
    "HUMAN_WEIGHTINGS",
    "KINDS",
    "NO_DAMPING",
    "AvoidBand",
    "CheckResult",
    "Damping",
    "GroundCheck",
    "GroundResponse",
    "HumanCheck",
    "Limits",
    "ModeLimit",
    "ground_response",
    "human_response",
    "run_checks",
    "sort_for_report",
]
