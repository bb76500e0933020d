"""Inputs of ``eli-vib study`` and ``eli-vib tune``: parameter paths, grids, samples.

A parameter is a number of the platform file named by its path, spelt as
error messages spell it: ``body.mass``, ``supports.symmetric.stiffness.z``,
``supports[2].position[0]``, ``supports[*].stiffness.z`` (every support).
:func:`resolve_path` checks it against the file and makes a
:class:`~eli_vib.design.StudyParameter`; :func:`grid` and :func:`samples`
make the value matrix of the cases; :func:`screen` says which cases are no
platform at all. Every problem is a :class:`~eli_vib.errors.UsageError`.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from eli_vib.checks.batch import FULL_CHECK_MAX, unsupported
from eli_vib.config.bounds import MAX_COEFFICIENT, MAX_LENGTH, MAX_MASS
from eli_vib.config.build import (
    MIN_INERTIA,
    PlatformInput,
    positioned,
    read_platform,
    to_system,
)
from eli_vib.config.limits import read_limits
from eli_vib.config.models_base import (
    MAX_AIR_AREA,
    MAX_AIR_VOLUME,
    MIN_AIR_AREA,
    MIN_AIR_VOLUME,
)
from eli_vib.design import CaseArrays, StudyBase, StudyParameter, System
from eli_vib.errors import FieldError, UsageError

MAX_PARAMETERS = 3
"""Most ``--vary`` of one study (a full grid)."""
MAX_CASES = 10_000_000
"""Most cases without ``--force``."""
SAMPLINGS = ("sobol", "lhs", "random")
AXIS = {"x": 0, "y": 1, "z": 2}
INERTIA = {"xx": 0, "yy": 1, "zz": 2, "xy": 3, "xz": 4, "yz": 5}
_TOKEN = re.compile(r"^(?P<name>[A-Za-z_]+)(?P<index>(\[(\d+|\*)\])*)$")
_INDEX = re.compile(r"\[(\d+|\*)\]")
REALISABILITY_RTOL = 1e-6


def _tokens(path: str, option: str) -> list[str | int]:
    """``supports[2].position[0]`` -> ``["supports", 2, "position", 0]``."""
    out: list[str | int] = []
    for part in path.strip().split("."):
        m = _TOKEN.match(part)
        if not m:
            raise UsageError(
                f"{option} {path}: not a path like supports[0].stiffness.z"
            )
        out.append(m.group("name"))
        for idx in _INDEX.findall(m.group("index")):
            out.append("*" if idx == "*" else int(idx))
    return out


def valid_paths(inp: PlatformInput) -> list[str]:
    """Every path this platform file lets a study vary."""
    p = inp.platform
    out = ["body.mass"]
    if p.body.radii_of_gyration is not None:
        out += [f"body.radii_of_gyration.{a}" for a in AXIS]
    else:
        out += [f"body.inertia.{e}" for e in INERTIA]
    if not isinstance(p.supports, list):
        out += [f"supports.symmetric.{n}" for n in ("a", "b", "h")]
        out += [f"supports.symmetric.stiffness.{a}" for a in AXIS]
        return out
    air = [s.air is not None for s in p.supports]
    for ref in ["*", *range(len(p.supports))]:
        s = f"supports[{ref}]"
        on_air = any(air) if ref == "*" else air[int(ref)]
        # an air spring's z stiffness follows from its air: not a number
        out += [f"{s}.stiffness.{a}" for a in AXIS if not (on_air and a == "z")]
        out += [f"{s}.rotational_stiffness.{a}" for a in AXIS]
        out += [f"{s}.position[{j}]" for j in range(3)]
        out += [f"{s}.orientation[{j}]" for j in range(3)]
        if on_air and (ref != "*" or all(air)):
            out += [f"{s}.air.{name}" for name in AIR_FIELDS]
    return out


AIR_FIELDS = ("volume", "area")
"""An air spring's numbers a study, tune or sensitivity can vary (``target``
``air``, ``component`` the index here; ``supports[*].air.area`` where every
support is an air spring)."""


def _unknown(inp: PlatformInput, path: str, option: str, why: str = "") -> UsageError:
    import difflib  # deferred: only a misspelt path needs it

    paths = valid_paths(inp)
    close = difflib.get_close_matches(path.strip(), paths, n=1, cutoff=0.5)
    hint = f" (did you mean {close[0]}?)" if close else ""
    text = why or "not a number of this platform file that a study can vary"
    return UsageError(f"{option} {path}: {text}{hint}; e.g. {', '.join(paths[:4])}")


def resolve_path(
    inp: PlatformInput, path: str, option: str, *, each: bool = False
) -> StudyParameter:
    """The parameter a path names, checked against the platform file.

    ``each``: a ``[*]`` path takes one value per support (a tolerance: each
    isolator its own deviation); else one value for them all (``--vary``).
    """
    t = _tokens(path, option)
    p = inp.platform
    body = p.body
    text = path.strip()
    if t[:1] == ["body"]:
        if t == ["body", "mass"]:
            return StudyParameter(text, "mass", base=(body.mass,))
        if len(t) == 3 and t[1] == "radii_of_gyration" and t[2] in AXIS:
            if body.radii_of_gyration is None:
                raise _unknown(
                    inp, path, option, "the file gives body.inertia, not radii"
                )
            r = body.radii_of_gyration
            return StudyParameter(
                text, "radius", component=AXIS[str(t[2])], base=(getattr(r, str(t[2])),)
            )
        if len(t) == 3 and t[1] == "inertia" and t[2] in INERTIA:
            if body.inertia is None:
                raise _unknown(inp, path, option, "the file gives radii_of_gyration")
            return StudyParameter(
                text,
                "inertia",
                component=INERTIA[str(t[2])],
                base=(getattr(body.inertia, str(t[2])),),
            )
        raise _unknown(inp, path, option)
    if "damping" in t:
        raise UsageError(
            f"{option} {path}: damping does not move the natural frequencies a "
            "study reports"
        )
    if t[:1] != ["supports"]:
        raise _unknown(inp, path, option)
    if not isinstance(p.supports, list):
        s = p.supports.symmetric
        if len(t) == 3 and t[1] == "symmetric" and t[2] in ("a", "b", "h"):
            name = str(t[2])
            return StudyParameter(text, name, base=(float(getattr(s, name)),))
        if len(t) == 4 and t[1:3] == ["symmetric", "stiffness"] and t[3] in AXIS:
            value = float(getattr(s.stiffness, str(t[3])))
            return StudyParameter(
                text, "k", (0, 1, 2, 3), AXIS[str(t[3])], (value,) * 4, each=False
            )
        raise _unknown(inp, path, option)
    sup = p.supports
    if len(t) < 3 or not (t[1] == "*" or isinstance(t[1], int)):
        raise _unknown(inp, path, option)
    which = list(range(len(sup))) if t[1] == "*" else [int(t[1])]
    if t[1] != "*" and not 0 <= int(t[1]) < len(sup):
        raise _unknown(inp, path, option, f"there are {len(sup)} supports (0-based)")
    field_name, rest = t[2], t[3:]
    each = each and t[1] == "*"
    if field_name in ("stiffness", "rotational_stiffness") and len(rest) == 1:
        if rest[0] not in AXIS:
            raise _unknown(inp, path, option)
        axis = str(rest[0])
        given = [getattr(sup[i], str(field_name)) for i in which]
        values = [None if g is None else getattr(g, axis) for g in given]
        if field_name == "stiffness" and any(
            v is None and sup[i].air is not None and axis == "z"
            for v, i in zip(values, which, strict=True)
        ):
            raise _unknown(
                inp, path, option, "an air spring's z stiffness follows from its air"
            )
        base = tuple(0.0 if v is None else float(v) for v in values)  # omitted: 0
        target = "k" if field_name == "stiffness" else "kr"
        return StudyParameter(text, target, tuple(which), AXIS[axis], base, each)
    if field_name == "air" and len(rest) == 1 and rest[0] in AIR_FIELDS:
        springs = [sup[i].air for i in which]
        if any(a is None for a in springs):
            why = "not every support is an air spring" if t[1] == "*" else ""
            raise _unknown(inp, path, option, why or "not an air spring")
        name = str(rest[0])
        base = tuple(float(getattr(a, name)) for a in springs)
        return StudyParameter(
            text, "air", tuple(which), AIR_FIELDS.index(name), base, each
        )
    if field_name in ("position", "orientation") and len(rest) == 1:
        j = rest[0]
        if not isinstance(j, int) or not 0 <= j < 3:
            raise _unknown(inp, path, option)
        base = tuple(float(getattr(sup[i], str(field_name))[j]) for i in which)
        return StudyParameter(text, str(field_name), tuple(which), j, base, each)
    raise _unknown(inp, path, option)


@dataclass(frozen=True)
class ScaledParameter(StudyParameter):
    """A factor on every number a path names (``PATH*=LO:HI``).

    The value of a case is the factor: each support's number is its file
    value (``base``) times it, so their differences are kept (a batch of
    mounts softer or stiffer together). One column (``each`` is False).
    The kernel reads ``scaled`` (``analysis.study.is_scaled``).
    """

    scaled: ClassVar[bool] = True


def support_numbers(p: StudyParameter, one: np.ndarray) -> np.ndarray:
    """The numbers a one-column parameter sets in each case, per support.

    (N, len(supports)) each support's file value times the factor, or
    (N, 1) the value itself (the same for every support); as
    ``analysis.study.set_values``.
    """
    if getattr(p, "scaled", False):
        return one[:, None] * np.asarray(p.base, dtype=float)[None, :]
    return one[:, None]


def resolve_any(inp: PlatformInput, path: str, option: str) -> StudyParameter:
    """A path, or ``PATH*`` (a factor on every number it names, their differences kept).

    ``supports[*].stiffness.z*`` scales each support's z stiffness by one
    factor (:class:`~eli_vib.analysis.study.ScaledParameter`).
    """
    text = path.strip()
    if not text.endswith("*"):
        return resolve_path(inp, text, option)
    p = resolve_path(inp, text[:-1], option)
    if not any(p.base):
        raise UsageError(
            f"{option} {text}: the file's value is 0, so a factor keeps it 0; "
            f"give {text[:-1]}=LO:HI"
        )
    return ScaledParameter(p.path, p.target, p.supports, p.component, p.base, False)


def study_base(inp: PlatformInput) -> StudyBase:
    """What the cases vary from: the system, radii, support angles."""
    p = inp.platform
    r = p.body.radii_of_gyration
    radii = None if r is None else np.array([r.x, r.y, r.z])
    angles = None
    if isinstance(p.supports, list):
        angles = np.array([s.orientation for s in p.supports], dtype=float)
    try:
        system = to_system(p)
    except FieldError as exc:  # positioned in the file, as modal says it
        raise positioned(inp.doc)(exc) from None
    return StudyBase(system, radii, angles)


def per_design(system: System) -> str:
    """Why the batched kernel cannot evaluate this platform ("" when it can).

    Air springs (their stiffness follows from the valves' statics) and
    stiffness tables (each mode solved at its own frequency): ``study`` and
    ``tune`` then run the full single-design analysis case by case.
    """
    names = system.support_names
    if system.air is not None:
        which = ", ".join(names[i] for i in system.air.index)
        return f"air springs (supports {which})"
    if system.dynamic:
        which = ", ".join(dict.fromkeys(names[t.support] for t in system.dynamic))
        return f"dynamic: stiffness tables (supports {which})"
    return ""


def refuse_per_design_size(why: str, n_cases: int, command: str) -> None:
    """Refuse a per-design study of more than ``FULL_CHECK_MAX`` cases."""
    if why and n_cases > FULL_CHECK_MAX:
        raise UsageError(
            f"{command}: {n_cases:,} cases, more than the {FULL_CHECK_MAX:,} that "
            f"are analysed one design at a time: the batched kernel has no {why}; "
            "give fewer cases"
        )


def screen_system(system: System) -> str:
    """Why one case's System is no platform beyond :func:`screen` ("" if none).

    An air spring's area or volume outside the bounds of the input.
    """
    air = system.air
    if air is None:
        return ""
    for name, arr, lo, hi in (
        ("area", air.area, MIN_AIR_AREA, MAX_AIR_AREA),
        ("volume", air.volume, MIN_AIR_VOLUME, MAX_AIR_VOLUME),
    ):
        if not (np.isfinite(arr) & (arr >= lo) & (arr <= hi)).all():
            return f"an air spring's {name} must be {lo:g} to {hi:g} (SI)"
    return ""


def check_overlap(params: Sequence[StudyParameter], option: str) -> None:
    """Refuse two parameters that set the same number (the last would win)."""
    seen: dict[tuple[str, int, int], str] = {}
    for p in params:
        for key in [(p.target, i, p.component) for i in p.supports or (-1,)]:
            other = seen.get(key)
            if other is not None:
                raise UsageError(
                    f"{option} {p.path}: sets a number that {other} sets too; give "
                    "each number once"
                )
            seen[key] = p.path


# --- grids and samples --------------------------------------------------------


def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise UsageError(f"{what}: '{text}' is not a finite number")
    return value


def parse_vary(text: str, log: bool) -> tuple[str, np.ndarray]:
    """``PATH=START:STOP:N`` -> (path, N values), linear or log-spaced."""
    path, sep, spec = text.partition("=")
    what = f"--vary {text}"
    parts = spec.split(":")
    if not sep or len(parts) != 3:
        raise UsageError(f"{what}: write PATH=START:STOP:N")
    start, stop = _number(parts[0], what), _number(parts[1], what)
    try:
        n = int(parts[2])
    except ValueError:
        raise UsageError(
            f"{what}: N must be a whole number (got '{parts[2]}')"
        ) from None
    if n < 2:
        raise UsageError(f"{what}: N must be at least 2 (got {n})")
    if not start < stop:
        raise UsageError(f"{what}: START must be below STOP (got {start:g}, {stop:g})")
    if not math.isfinite(stop - start):
        raise UsageError(f"{what}: the range from START to STOP is too wide")
    if log and start <= 0:
        raise UsageError(f"{what}: --log needs START > 0")
    values = np.geomspace(start, stop, n) if log else np.linspace(start, stop, n)
    return path.strip(), values


def grid(axes: Sequence[np.ndarray], *, force: bool = False) -> np.ndarray:
    """The full grid of up to three axes: (N, len(axes)), the first slowest."""
    if len(axes) > MAX_PARAMETERS:
        raise UsageError(f"at most {MAX_PARAMETERS} --vary (a full grid of them)")
    n = math.prod(len(a) for a in axes)
    if n > MAX_CASES and not force:
        raise UsageError(
            f"the grid has {n:,} cases, more than {MAX_CASES:,}: give --force to run it"
        )
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1)


@dataclass(frozen=True)
class Tolerance:
    """One ``--tolerance PATH=±10%`` (or ``normal:5%``, ``normal:SIGMA``).

    ``common``: a deviation shared by every support of a ``[*]`` path in a
    sample (``±10%,common:5%``: a batch of mounts stiff together), of the
    same kind and units as ``size``, added to each support's own; 0: none.
    """

    path: str
    kind: str  # "uniform" | "normal"
    size: float
    relative: bool
    common: float = 0.0


_TOL = re.compile(
    r"^(?:(?P<pm>±|\+-|\+/-)|(?P<kind>uniform|normal):)\s*(?P<size>[0-9.eE+-]+)\s*(?P<pct>%)?$"
)


_COMMON = re.compile(r"^common:\s*(?P<size>[0-9.eE+-]+)\s*(?P<pct>%)?$")


def parse_tolerance(text: str) -> Tolerance:
    """``PATH=±10%``, ``PATH=+-10%``, ``PATH=normal:5%`` or ``PATH=normal:2e4``.

    ``,common:5%`` after it: a common deviation of every support in a
    sample (same kind and units), besides each one's own.
    """
    path, sep, spec = text.partition("=")
    what = f"--tolerance {text}"
    own, comma, shared = spec.partition(",")
    common = _common(shared, what) if comma else None
    spec = own
    m = _TOL.match(spec.strip())
    if not sep or not m:
        raise UsageError(
            f"{what}: write PATH=±10% (uniform), PATH=normal:5% (sigma as a "
            "fraction) or PATH=normal:SIGMA (SI units)"
        )
    kind = "normal" if m.group("kind") == "normal" else "uniform"
    size = _number(m.group("size"), what)
    relative = m.group("pct") is not None
    if relative:
        size /= 100.0
    elif kind == "uniform":
        raise UsageError(f"{what}: a ± tolerance is in percent (±10%)")
    if not size > 0:
        raise UsageError(f"{what}: the tolerance must be positive")
    if kind == "uniform" and size >= 1:
        raise UsageError(f"{what}: ±{100 * size:g}% would reach zero or below")
    c = 0.0
    if common is not None:
        c, c_relative = common
        if c_relative != relative:
            raise UsageError(
                f"{what}: give the common part in the units of the tolerance "
                f"({'percent' if relative else 'SI units'})"
            )
        if kind == "uniform" and size + c >= 1:
            raise UsageError(
                f"{what}: ±{100 * size:g}% and a common ±{100 * c:g}% would reach "
                "zero or below"
            )
    return Tolerance(path.strip(), kind, size, relative, c)


def _common(text: str, what: str) -> tuple[float, bool]:
    """``common:5%`` -> (0.05, relative)."""
    m = _COMMON.match(text.strip())
    if not m:
        raise UsageError(f"{what}: write PATH=±10%,common:5% (a shared part)")
    size = _number(m.group("size"), what)
    relative = m.group("pct") is not None
    if not size > 0:
        raise UsageError(f"{what}: the common part must be positive")
    return (size / 100.0 if relative else size), relative


def unit_samples(n: int, d: int, sampling: str, seed: int | None) -> np.ndarray:
    """``n`` points of the unit cube in ``d`` dimensions (reproducible by seed)."""
    if sampling == "random":
        return np.random.default_rng(seed).random((n, d))
    from scipy.stats import qmc  # deferred: only tolerance studies sample

    engine: Any
    if sampling == "sobol":
        engine = qmc.Sobol(d, scramble=True, seed=seed)
    else:
        engine = qmc.LatinHypercube(d, seed=seed)
    with warnings.catch_warnings():  # Sobol's balance wants 2^m points: fine
        warnings.simplefilter("ignore")
        return np.asarray(engine.random(n))


def samples(
    params: Sequence[StudyParameter],
    tolerances: Sequence[Tolerance],
    n: int,
    sampling: str,
    seed: int | None,
) -> np.ndarray:
    """The value matrix of a tolerance study: (n, columns)."""
    from scipy.special import ndtri  # deferred with scipy

    pairs = list(zip(params, tolerances, strict=True))
    d = sum(p.width + (1 if t.common else 0) for p, t in pairs)
    u = unit_samples(n, d, sampling, seed)
    u = np.clip(u, 1e-12, 1.0 - 1e-12)

    def deviate(t: Tolerance, x: np.ndarray, size: float) -> np.ndarray:
        """A unit sample's deviation: uniform in ±size, or normal of sigma size."""
        return size * (2.0 * x - 1.0) if t.kind == "uniform" else size * ndtri(x)

    cols = []
    c = 0
    for p, t in pairs:
        shared: float | np.ndarray = 0.0
        if t.common:  # one column for the whole path, then each support's own
            shared = deviate(t, u[:, c], t.common)
            c += 1
        for w in range(p.width):
            base = p.base[w] if p.each else p.base[0]
            dev = deviate(t, u[:, c], t.size) + shared
            c += 1
            cols.append(base * (1.0 + dev) if t.relative else base + dev)
    return np.column_stack(cols)


# --- which cases make a platform ---------------------------------------------


def screen(arrays: CaseArrays) -> tuple[np.ndarray, dict[int, str]]:
    """Per case 0 if the values make a platform, else the code of the problem."""
    n = arrays.mass.shape[0]
    code = np.zeros(n, dtype=np.int8)

    def flag(bad: np.ndarray, c: int) -> None:
        code[(code == 0) & bad] = c

    def rows(arr: np.ndarray) -> np.ndarray:
        """``arr``, or its first row where every case shares it (a view)."""
        return arr[:1] if arr.strides[0] == 0 else arr

    m = arrays.mass
    flag(~np.isfinite(m) | (m < MIN_INERTIA) | (m > MAX_MASS), 1)
    rot = (
        rows(arrays.rotations) if arrays.rotations.ndim == 4 else arrays.rotations[None]
    )
    flag(~np.isfinite(rot).reshape(len(rot), -1).all(axis=1), 5)
    for arr in (rows(arrays.k), rows(arrays.kr)):
        bad = ~np.isfinite(arr) | (arr < 0) | (arr > MAX_COEFFICIENT)
        flag(bad.reshape(len(arr), -1).any(axis=1), 2)
    pos = rows(arrays.positions)
    far = ~np.isfinite(pos) | (np.abs(pos) > MAX_LENGTH)
    flag(far.reshape(len(pos), -1).any(axis=1), 3)
    if arrays.symmetric is not None:
        flag((arrays.symmetric[0] < 0) | (arrays.symmetric[1] < 0), 3)
    j = arrays.inertia
    finite = np.isfinite(j).reshape(n, -1).all(axis=1)
    flag(~finite, 4)
    diagonal = not np.any(j[:, [0, 0, 1], [1, 2, 2]])
    if diagonal:  # radii of gyration: the principal moments are the diagonal
        p = np.diagonal(np.where(finite[:, None, None], j, np.eye(3)), axis1=1, axis2=2)
    else:
        p = np.linalg.eigvalsh(np.where(finite[:, None, None], j, np.eye(3)))
    slack = REALISABILITY_RTOL * np.abs(p).max(axis=1, keepdims=True)
    total = p.sum(axis=1, keepdims=True)
    flag((p < MIN_INERTIA).any(axis=1) | (p > total - p + slack).any(axis=1), 4)
    return code, REASONS


REASONS = {
    1: "the mass must be at least 1e-30 kg and at most 1e12 kg",
    5: "an orientation angle is not a finite number",
    2: "a stiffness must be >= 0 (and at most 1e18)",
    3: "a length is negative or beyond 1e6 m",
    4: "the inertia is not that of a real body (positive principal moments, "
    "each at most the sum of the other two)",
}


# --- a whole study from the command line ------------------------------------


@dataclass
class StudyJob:
    """What ``eli-vib study`` runs."""

    inp: PlatformInput
    base: StudyBase
    params: list[StudyParameter]
    values: np.ndarray
    tolerance: bool
    limits: Any = None  # checks.Limits or None
    not_evaluated: tuple[str, ...] = ()
    inputs: tuple[str, ...] = ()
    per_design: str = ""
    """Why every case is analysed on its own (:func:`per_design`), or ""."""


def build_study(
    platform: str | None,
    *,
    vary: Sequence[str] = (),
    log: bool = False,
    tolerances: Sequence[str] = (),
    n_samples: int = 10_000,
    sampling: str = "sobol",
    seed: int | None = None,
    limits_file: str | None = None,
    force: bool = False,
    note: Any = None,
) -> StudyJob:
    """Read the platform (and limits) and make the cases of a study."""
    if bool(vary) == bool(tolerances):
        raise UsageError(
            "give --vary PATH=START:STOP:N (a parameter study) or --tolerance "
            "PATH=±10% (a tolerance study), not both"
            if vary
            else "nothing to study: give --vary PATH=START:STOP:N or --tolerance "
            "PATH=±10%"
        )
    kwargs = {} if note is None else {"note": note}
    inp = read_platform(platform, full=True, **kwargs)
    base = study_base(inp)
    why = per_design(base.system)
    if vary:
        parsed = [parse_vary(text, log) for text in vary]
        params = [resolve_any(inp, path, "--vary") for path, _ in parsed]
        values = grid([v for _, v in parsed], force=force)
        tol = False
    else:
        if n_samples < 1 or (n_samples > MAX_CASES and not force):
            raise UsageError(
                f"--samples must be 1 to {MAX_CASES:,} (got {n_samples:,}; more "
                "with --force)"
            )
        specs = [parse_tolerance(text) for text in tolerances]
        params = [resolve_path(inp, t.path, "--tolerance", each=True) for t in specs]
        for p, t in zip(params, specs, strict=True):
            if t.relative and not any(p.base):
                raise UsageError(
                    f"--tolerance {t.path}: the file's value is 0, so a relative "
                    "tolerance is 0; give an absolute normal:SIGMA"
                )
            if t.common and p.width < 2:
                raise UsageError(
                    f"--tolerance {t.path}: a common part is shared by the supports "
                    "of a [*] path; this path names one number"
                )
        if sampling not in SAMPLINGS:
            raise UsageError(f"--sampling {sampling}: one of {', '.join(SAMPLINGS)}")
        values = samples(params, specs, n_samples, sampling, seed)
        tol = True
    check_overlap(params, "--vary" if vary else "--tolerance")
    refuse_per_design_size(why, len(values), "study")
    limits = None
    inputs: list[str] = [inp.path] if inp.path else []
    skipped: tuple[str, ...] = ()
    if limits_file is not None or inp.platform.limits is not None:
        limits, spectra = read_limits(inp, base.system, limits_file, seismic_case=False)
        inputs += [limits_file] if limits_file else []
        inputs += list(spectra)
        if not why:  # case by case, every limit is evaluated
            skipped = tuple(unsupported(limits, base.system.load_rating is not None))
    return StudyJob(inp, base, params, values, tol, limits, skipped, tuple(inputs), why)


def sensitivity_parameters(inp: PlatformInput) -> list[StudyParameter]:
    """Every numeric input of the file with an analytic sensitivity.

    The body's mass and radii (or inertia entries), each support's stiffness
    and rotational stiffness per axis and position (a, b, h and the three
    stiffnesses of the symmetric layout); not the orientation angles.
    """
    return [
        resolve_path(inp, path, "--sensitivity")
        for path in valid_paths(inp)
        if "[*]" not in path and "orientation" not in path
    ]


# --- tune: free parameters and the rewritten file ----------------------------


def parse_free(inp: PlatformInput, text: str) -> tuple[StudyParameter, float, float]:
    """``--free PATH=LO:HI`` -> (parameter, lo, hi).

    ``PATH*=LO:HI``: a factor in [LO, HI] on every number the path names
    (their differences kept).
    """
    path, sep, spec = text.partition("=")
    what = f"--free {text}"
    parts = spec.split(":")
    if not sep or len(parts) != 2:
        raise UsageError(f"{what}: write PATH=LO:HI")
    lo, hi = _number(parts[0], what), _number(parts[1], what)
    if not lo < hi:
        raise UsageError(f"{what}: LO must be below HI (got {lo:g}, {hi:g})")
    return resolve_any(inp, path, "--free"), lo, hi


_FIELD = {"k": "stiffness", "kr": "rotational_stiffness", "position": "position",
          "orientation": "orientation"}  # fmt: skip
_INERTIA_NAMES = ("xx", "yy", "zz", "xy", "xz", "yz")


def value_locations(inp: PlatformInput, p: StudyParameter) -> list[tuple[Any, ...]]:
    """Where each number a parameter sets is written in the file."""
    axis = "xyz"[p.component] if p.target in ("k", "kr", "radius") else None
    if p.target == "mass":
        return [("body", "mass")]
    if p.target == "radius":
        return [("body", "radii_of_gyration", axis)]
    if p.target == "inertia":
        return [("body", "inertia", _INERTIA_NAMES[p.component])]
    if p.target in ("a", "b", "h"):
        return [("supports", "symmetric", p.target)]
    if not isinstance(inp.platform.supports, list):  # the symmetric stiffness
        return [("supports", "symmetric", "stiffness", axis)]
    if p.target == "air":
        return [("supports", i, "air", AIR_FIELDS[p.component]) for i in p.supports]
    key: Any = axis if p.target in ("k", "kr") else p.component
    return [("supports", i, _FIELD[p.target], key) for i in p.supports]


def rewrite(
    inp: PlatformInput, params: Sequence[StudyParameter], values: Sequence[float]
) -> str:
    """The platform file's text with only the tuned numbers changed.

    Comments, order and layout are kept: each number is replaced where it is
    written. A number the file does not write (a default), or writes once
    for several places (a YAML anchor), is refused.
    """
    doc = inp.doc
    text = doc.text
    users: dict[int, int] = {}
    for each in doc.nodes.values():
        users[id(each)] = users.get(id(each), 0) + 1
    edits = []
    for p, v in zip(params, values, strict=True):
        written = support_numbers(p, np.array([float(v)]))[0]
        for n, loc in enumerate(value_locations(inp, p)):
            node = doc.nodes.get(loc)
            where = ".".join(str(x) for x in loc)
            if node is None:
                raise UsageError(
                    f"--output: {p.path}: the file does not write {where} (a "
                    "default); write it in the file to tune it"
                )
            if users.get(id(node), 0) > 1:
                raise UsageError(
                    f"--output: {p.path}: {where} is a YAML anchor used in several "
                    "places; write it out to tune it"
                )
            number = float(written[min(n, len(written) - 1)])
            # a factor's products to 12 digits: the file is the design checked
            digits = 12 if getattr(p, "scaled", False) else 6
            text_number = f"{number:.{digits}g}"
            edits.append((node.start_mark.index, node.end_mark.index, text_number))
    for start, end, new in sorted(edits, reverse=True):
        text = text[:start] + new + text[end:]
    return text
