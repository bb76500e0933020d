"""The one conversion: input files and flags to a Design, drives and limits.

Everything the user wrote is checked here, and every problem becomes an
:class:`~eli_vib.errors.InputError` positioned ``file:line:col: path:
message`` (or a :class:`~eli_vib.errors.UsageError` for flags). Past this
module no pydantic object exists: analyses get a
:class:`~eli_vib.design.Design`, drives, a grid and check limits.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import DOF_NAMES
from eli_vib import design as specs  # its run specs load when first built
from eli_vib.config import cache
from eli_vib.config.bounds import MAX_AMPLITUDE, MAX_FREQUENCY_HZ, low_ag_doubt
from eli_vib.design import (
    Damping,
    Design,
    SeismicSpec,
    SymmetricLayout,
    System,
)
from eli_vib.errors import FieldError, InputError, UsageError
from eli_vib.files import decode, display_name, read_bytes

if TYPE_CHECKING:
    from eli_vib.config import models
    from eli_vib.config.loader import Document
    from eli_vib.design import Drive, Grid, SimulateSpec, StiffnessTable
from eli_vib.physics.rigid_body import (
    matrices,
    rotation_matrix,
)

Loc = tuple[str | int, ...]
Note = Callable[[str], None]

EXAMPLE_FILE = Path(__file__).resolve().parent.parent / "data" / "example.yaml"
"""The built-in example platform (package data)."""

DEFAULT_FILE = "eli-vib.yaml"
"""Platform file picked up from the current directory."""
EXAMPLE_SOURCE = "built-in example"
"""Source label of the built-in example platform."""

MAX_POINTS = 200_000
"""Largest sweep grid: 200,000 points already make a 100 MB JSON file."""

MIN_INERTIA = 1e-30
"""Smallest mass [kg] or moment of inertia [kg m^2] accepted."""
MAX_MATRIX = 1e30
"""Largest stiffness or damping matrix entry accepted (SI)."""


def silent(message: str) -> None:
    """Default ``note``: drop the message."""


# --- reading the platform file ---------------------------------------------


def example_text() -> str:
    """The built-in example platform YAML."""
    return EXAMPLE_FILE.read_text(encoding="utf-8")


def resolve_platform(
    path: str | None, *, allow_example: bool, note: Note = silent
) -> tuple[str, str | None]:
    """Which platform to use: (label for reports, file path or None for the example).

    Without a path: ``./eli-vib.yaml``, else (when allowed) the built-in
    example; ``note`` is told which.
    """
    if path is not None:
        return display_name(path), path
    if Path(DEFAULT_FILE).is_file():
        note(f"using {DEFAULT_FILE} from the current directory")
        return DEFAULT_FILE, DEFAULT_FILE
    if not allow_example:
        raise UsageError(
            f"no platform file given and no {DEFAULT_FILE} in the current directory"
        )
    note(
        f"no platform file given and no {DEFAULT_FILE} here: using the built-in "
        "example platform ('eli-vib example' prints it)"
    )
    return EXAMPLE_SOURCE, None


@dataclass(frozen=True, eq=False)
class PlatformInput:
    """A platform file read and validated, with its positions for later errors."""

    source: str
    """Label for reports."""
    path: str | None
    """File read (None: the built-in example)."""
    doc: Document
    platform: models.PlatformCore


def read_platform(
    path: str | None,
    *,
    allow_example: bool = True,
    note: Note = silent,
    full: bool = False,
) -> PlatformInput:
    """Read, parse and validate a platform file (or the built-in example).

    With ``full``, ``limits:`` is validated too (:class:`Platform`); else it is
    left unchecked (:class:`PlatformCore`).
    """
    source, file = resolve_platform(path, allow_example=allow_example, note=note)
    return parse_platform(source, file, platform_bytes(file), full=full)


def platform_bytes(file: str | None) -> bytes:
    """The bytes of a platform file (None: the built-in example)."""
    return EXAMPLE_FILE.read_bytes() if file is None else read_bytes(file)


def parse_platform(
    source: str, file: str | None, raw: bytes, *, full: bool = False
) -> PlatformInput:
    """Parse and validate the bytes of a platform file."""
    # deferred: PyYAML and pydantic stay off the path of a cached file
    from eli_vib.config import loader, models

    doc = loader.parse_yaml(decode(raw, source), source)
    model = models.Platform if full else models.PlatformCore
    return PlatformInput(source, file, doc, loader.validate(model, doc))


def positioned(doc: Document, base: Loc = ()) -> Callable[[FieldError], InputError]:
    def convert(exc: FieldError) -> InputError:
        return InputError([doc.error((*base, *exc.path), exc.message)])

    return convert


# --- platform -> Design -----------------------------------------------------


def to_system(platform: models.PlatformCore) -> System:
    """Convert a validated platform into solver-ready arrays.

    Raises
    ------
    FieldError
        For problems that need more than one field to see.
    """
    body = platform.body
    symmetric = None
    if not isinstance(platform.supports, list):  # {symmetric: {...}}
        s = platform.supports.symmetric
        signs = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)
        positions = (
            np.column_stack([signs[:, 0] * s.a, signs[:, 1] * s.b, np.full(4, -s.h)])
            + 0.0
        )  # -0.0 (h = 0) reads as "-0" in tables
        rotations = np.tile(np.eye(3), (4, 1, 1))
        k = np.tile(s.stiffness.array(), (4, 1))
        c = np.tile(s.damping.array(), (4, 1))
        kr = np.zeros((4, 3))
        names: tuple[str, ...] = ("+a+b", "-a+b", "-a-b", "+a-b")
        air, ratings = None, None
        tables: tuple[StiffnessTable, ...] = ()
        symmetric = SymmetricLayout(
            a=s.a, b=s.b, h=s.h, k=s.stiffness.array(), c=s.damping.array()
        )
    else:
        # deferred: a list of supports only (a symmetric layout needs neither)
        from eli_vib.config import elastomer, isolators

        sup = platform.supports
        positions = np.array([x.position for x in sup], dtype=float)
        rotations = rotation_matrix(np.array([x.orientation for x in sup]))
        k = np.array([isolators.support_stiffness(x, i) for i, x in enumerate(sup)])
        kr = np.array([x.rotational_stiffness.array() for x in sup])
        c = np.array([x.damping.array() for x in sup])
        names = tuple(x.name or f"support-{i + 1}" for i, x in enumerate(sup))
        seen: dict[str, int] = {}
        for i, nm in enumerate(names):
            if nm in seen:
                raise FieldError(
                    ("supports", i, "name"),
                    f"duplicate support name '{nm}' (also supports[{seen[nm]}])",
                )
            seen[nm] = i
        air = isolators.air_springs(sup, names, platform.valves, platform.atmosphere)
        ratings = isolators.load_ratings(sup)
        tables = elastomer.stiffness_tables(sup)
    system = System(
        mass=body.mass,
        inertia=body.tensor(),
        positions=positions,
        rotations=rotations,
        k=k,
        kr=kr,
        c=c,
        support_names=names,
        points={n: np.array(p, dtype=float) for n, p in platform.points.items()},
        name=platform.name,
        symmetric=symmetric,
        gravity_stiffness=platform.gravity_stiffness,
        air=air,
        load_rating=ratings,
        dynamic=tables,
    )
    if system.air is not None:
        from eli_vib.config import isolators  # deferred: air springs only

        isolators.check_air(system)
    with np.errstate(over="ignore", invalid="ignore"):
        m, k, c = matrices(system)
    if np.min(np.diag(m)) < MIN_INERTIA:
        raise FieldError(
            ("body",),
            f"mass and moments of inertia must be at least {MIN_INERTIA:g} "
            "(kg, kg m^2) for the solver to be meaningful",
        )
    if not (np.max(np.abs(k)) <= MAX_MATRIX and np.max(np.abs(c)) <= MAX_MATRIX):
        raise FieldError(
            ("supports",),
            f"stiffness or damping too large: the assembled matrices exceed "
            f"{MAX_MATRIX:g} (SI)",
        )
    return system


def to_damping(platform: models.PlatformCore) -> Damping:
    """Modal damping ratio(s) or loss factor from the platform's ``damping``."""
    d = platform.damping
    if d is None:
        return Damping()
    zeta: float | np.ndarray | None = d.ratio
    if isinstance(d.ratio, list):
        zeta = np.array(d.ratio, dtype=float)
    return Damping(zeta=zeta, eta=d.loss_factor)


def unknown_point(name: str, points: dict[str, Any]) -> str:
    """The one message for a point name that the platform does not define."""
    known = ", ".join(points) or "none defined"
    return f"unknown point '{name}' (points: {known})"


def point_of(
    ref: str | list[float] | None, points: dict[str, np.ndarray], loc: Loc
) -> np.ndarray | None:
    """The position [m] of a point reference: a name from ``points`` or x, y, z.

    Raises
    ------
    FieldError
        At ``loc``, for a name that the platform does not define.
    """
    if isinstance(ref, str):
        if ref not in points:
            raise FieldError(loc, unknown_point(ref, points))
        return points[ref]
    return None if ref is None else np.array(ref, dtype=float)


def to_drives(
    excitations: Sequence[models.Excitation],
    points: dict[str, np.ndarray],
    base: Loc = (),
) -> list[Drive]:
    """Drives from validated excitations.

    Raises
    ------
    FieldError
        For a point name that is not among the platform's points.
    """
    drives = []
    for i, ex in enumerate(excitations):
        r = point_of(ex.point, points, (*base, i, "point"))
        name = ex.point if isinstance(ex.point, str) else None
        if ex.kind == "unbalance":
            from eli_vib.physics.unbalance import unbalance_drives  # deferred

            assert ex.axis is not None
            drives += unbalance_drives(
                ex.unbalance(),
                "xyz".index(ex.axis),
                direction=ex.direction,
                phase_deg=ex.phase,
                r=r,
                point_name=name,
                speed_rpm=ex.speeds(),
            )
            continue
        index = DOF_NAMES.index(ex.direction) if ex.kind == "base" else ex.axis_index()
        drives.append(
            specs.make_drive(
                ex.kind,
                index,
                ex.amplitude,
                ex.phase,
                r=r,
                point_name=name,
                base_input=ex.base_input,
                frequency_hz=ex.frequency_hz,
            )
        )
    return drives


def _isolator_doubts(system: System, inp: PlatformInput) -> list[str]:
    """The air springs' and stiffness tables' warnings (none on plain springs)."""
    if system.air is None and not system.dynamic:
        return []
    from eli_vib.config import elastomer, isolators  # deferred: isolators only

    return [
        *isolators.doubts(system, inp.doc.where),
        *elastomer.doubts(system, inp.doc.where),
    ]


def to_design(inp: PlatformInput) -> Design:
    """The Design of a validated platform file, errors positioned in it."""
    try:
        system = to_system(inp.platform)
        drives = to_drives(inp.platform.excitations, system.points, ("excitations",))
        spec = to_simulate(
            inp.platform.simulate, system.points, inp.path, inp.doc.where
        )
        quake = to_seismic(inp.platform.seismic, inp.path, inp.doc.where)
    except FieldError as exc:
        raise positioned(inp.doc)(exc) from None
    return Design(
        source=inp.source,
        system=system,
        damping=to_damping(inp.platform),
        excitations=tuple(drives),
        warnings=tuple(
            [
                *_damping_doubts(inp),
                *_seismic_doubts(inp),
                *_isolator_doubts(system, inp),
            ]
        ),
        simulate=spec,
        seismic=quake,
    )


def to_seismic(
    section: models.SeismicSection | None,
    path: str | None,
    where: Callable[[Loc], str] = lambda loc: "",
) -> SeismicSpec | None:
    """The ``seismic:`` section as a :class:`SeismicSpec`.

    A spectrum or record file is taken from the platform file's folder when
    relative (it is read by ``seismic`` and ``check`` only).
    """
    if section is None:
        return None
    sp = section.spectrum
    base: Loc = ("seismic", "spectrum")
    file = None
    if sp.file is not None:
        if sp.file == "-":
            raise FieldError((*base, "file"), "a spectrum or record file, not '-'")
        folder = Path(path).parent if path not in (None, "-") else Path()
        f = Path(sp.file).expanduser()
        file = str(f if f.is_absolute() else folder / f)
    values = {
        "code": sp.code.upper(),
        "spectrum_type": sp.type,
        "ground_type": sp.ground,
        "ag_m_s2": sp.ag,
        "importance": sp.importance,
        "soil_factor": sp.S,
        "tb_s": sp.TB,
        "tc_s": sp.TC,
        "td_s": sp.TD,
        "file": file,
        "units": sp.units,
    }
    keys = {
        "spectrum_type": "type",
        "ground_type": "ground",
        "ag_m_s2": "ag",
        "soil_factor": "S",
        "tb_s": "TB",
        "tc_s": "TC",
        "td_s": "TD",
    }
    origin = {
        name: where((*base, keys.get(name, name)))
        for name, value in values.items()
        if value is not None
    }
    origin["code"] = where((*base,))
    rules = {
        "directions": None if section.directions is None else tuple(section.directions),
        "combination": section.combination,
        "directional": section.directional,
        "damping": section.damping,
    }
    origin.update(
        {name: where(("seismic", name)) for name, v in rules.items() if v is not None}
    )
    return SeismicSpec(**values, **rules, origin=origin)  # type: ignore[arg-type]


def _seismic_doubts(inp: PlatformInput) -> list[str]:
    """A positioned warning for an ``ag`` that may be in g."""
    section = inp.platform.seismic
    if section is None or section.spectrum.ag is None:
        return []
    doubt = low_ag_doubt(section.spectrum.ag)
    if doubt is None:
        return []
    return [inp.doc.error(("seismic", "spectrum", "ag"), doubt)]


def _dof_vector(values: Iterable[tuple[str, float]]) -> np.ndarray | None:
    out = np.zeros(6)
    given = False
    for name, value in values:
        given = True
        out[DOF_NAMES.index(name)] = value
    return out if given else None


def to_simulate(
    section: models.SimulateSection | None,
    points: dict[str, np.ndarray],
    path: str | None,
    where: Callable[[Loc], str] = lambda loc: "",
) -> SimulateSpec | None:
    """The ``simulate:`` section as a :class:`SimulateSpec`.

    Record files are taken from the platform file's folder when relative.

    Raises
    ------
    FieldError
        For an unknown point or an axis given twice (a missing record file is
        found by ``simulate`` alone, which reads it).
    """
    if section is None:
        return None
    base = ("simulate",)
    folder = Path(path).parent if path not in (None, "-") else Path()
    ground = []
    for i, g in enumerate(section.ground):
        file = Path(g.file).expanduser()
        file = file if file.is_absolute() or g.file == "-" else folder / file
        if g.file == "-":
            raise FieldError((*base, "ground", i, "file"), "a record file, not '-'")
        if any(other.axis == g.axis for other in section.ground[:i]):
            raise FieldError(
                (*base, "ground", i, "axis"), f"axis {g.axis} has a record already"
            )
        ground.append(specs.GroundRecord(str(file), g.axis, g.scale, g.units))
    pulse = None
    if section.pulse is not None:
        p = section.pulse
        r = point_of(p.at, points, (*base, "pulse", "at"))
        if r is not None and p.force.startswith("M"):
            raise FieldError(
                (*base, "pulse", "at"), "a torque has no point: drop 'at' or use F"
            )
        pulse = specs.Pulse(p.shape, p.force, p.amplitude, p.duration, r)
    initial = section.initial
    return specs.SimulateSpec(
        ground=tuple(ground),
        pulse=pulse,
        x0=None if initial is None else _dof_vector(initial.displacement.items()),
        v0=None if initial is None else _dof_vector(initial.velocity.items()),
        duration_s=section.duration,
        dt_s=section.dt,
        origin={
            **{
                f"{name}_s": where((*base, name))
                for name in ("duration", "dt")
                if getattr(section, name) is not None
            },
            # read by simulate alone: a missing record fails only there
            **{
                f"record:{g.file}": where((*base, "ground", i, "file"))
                for i, g in enumerate(ground)
            },
        },
    )


HIGH_DAMPING_RATIO = 0.3
"""A modal damping ratio above this is unusual for isolators: warned."""
HIGH_LOSS_FACTOR = 1.0
"""A structural loss factor above this is unusual: warned."""


def _damping_doubts(inp: PlatformInput) -> list[str]:
    """Positioned warnings for damping values that look typed wrong."""
    d = inp.platform.damping
    if d is None:
        return []
    out = []
    ratios = d.ratio if isinstance(d.ratio, list) else [d.ratio]
    for i, z in enumerate(ratios):
        if z is not None and z > HIGH_DAMPING_RATIO:
            loc: Loc = (
                ("damping", "ratio", i)
                if isinstance(d.ratio, list)
                else (
                    "damping",
                    "ratio",
                )
            )
            out.append(
                inp.doc.error(
                    loc,
                    f"a damping ratio of {z:g} ({100 * z:g} % of critical) is "
                    "unusually high for supports; 0.05 means 5 %",
                )
            )
    if d.loss_factor is not None and d.loss_factor > HIGH_LOSS_FACTOR:
        out.append(
            inp.doc.error(
                ("damping", "loss_factor"),
                f"a loss factor of {d.loss_factor:g} is unusually high; 0.1 means 10 %",
            )
        )
    return out


def load_design(
    path: str | None, *, allow_example: bool = True, note: Note = silent
) -> Design:
    """Read a platform file (or the built-in example) into a Design.

    A file that converted before comes from the cache
    (:mod:`eli_vib.config.cache`), without YAML or pydantic.
    """
    source, file = resolve_platform(path, allow_example=allow_example, note=note)
    raw = platform_bytes(file)
    k = cache.key(b"design", source.encode(), raw)
    hit = cache.get(k, note)
    if hit is not None:
        try:
            return cache.check_design(cache.decode(hit.get("design")))
        except cache.Invalid:
            pass
    design = to_design(parse_platform(source, file, raw))
    if design.simulate is None and (
        design.seismic is None or design.seismic.file is None
    ):
        # record and spectrum paths depend on where the file is
        cache.put(k, {"design": cache.encode(design)}, note)
    return design


# --- sweep: command-line excitation and grid -------------------------------


@dataclass(frozen=True, eq=False)
class SweepOptions:
    """The command-line options of ``eli-vib sweep``, as given."""

    torque: str | None = None
    force: str | None = None
    at: str | None = None
    base: str | None = None
    base_input: str | None = None
    amplitude: float = 1.0
    f_from_hz: float = 0.1
    f_to_hz: float = 100.0
    points: int = 1000
    log: bool = True


def parse_at(
    value: str, points: dict[str, np.ndarray]
) -> tuple[np.ndarray, str | None]:
    """``--at``: a point name or ``x,y,z`` [m]; returns the point and its name."""
    if value in points:
        return points[value], value
    parts = value.split(",")
    if len(parts) == 3:
        try:
            r = np.array([float(p) for p in parts])
        except ValueError:
            r = None
        if r is not None and np.all(np.isfinite(r)):
            return r, None
    known = ", ".join(points) or "none defined"
    raise UsageError(
        f"--at {value}: not a point name or x,y,z in metres (points: {known})"
    )


def check_sweep_options(opt: SweepOptions) -> list[str]:
    """Check the flags that need no platform; returns the excitation flags given."""
    flags = [
        n
        for n, v in (
            ("--torque", opt.torque),
            ("--force", opt.force),
            ("--base", opt.base),
        )
        if v
    ]
    if len(flags) > 1:
        raise UsageError(
            f"give one of --torque, --force and --base (got {' and '.join(flags)})"
        )
    if opt.at is not None and opt.force is None:
        raise UsageError("--at goes with --force")
    if opt.base_input is not None and opt.base is None:
        raise UsageError("--base-input goes with --base")
    if not math.isfinite(opt.amplitude):
        raise UsageError(f"--amplitude must be a finite number (got {opt.amplitude})")
    if abs(opt.amplitude) > MAX_AMPLITUDE:
        raise UsageError(
            f"--amplitude must be at most {MAX_AMPLITUDE:g} in size "
            f"(got {opt.amplitude:g})"
        )
    lo, hi = opt.f_from_hz, opt.f_to_hz
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo < 0 or lo >= hi:
        raise UsageError(f"need 0 <= --from < --to (got {lo:g} and {hi:g})")
    if hi > MAX_FREQUENCY_HZ:
        raise UsageError(f"--to must be at most {MAX_FREQUENCY_HZ:g} Hz (got {hi:g})")
    if opt.log and lo <= 0:
        raise UsageError("a --log grid needs --from > 0 (or use --linear)")
    if not 2 <= opt.points <= MAX_POINTS:
        raise UsageError(f"--points must be from 2 to {MAX_POINTS} (got {opt.points})")
    return flags


def sweep_drives(
    design: Design, opt: SweepOptions, *, note: Note = silent
) -> list[Drive]:
    """The drives of a sweep: the command line's, else the file's excitations."""
    flags = check_sweep_options(opt)
    if opt.torque:
        drives = [specs.make_drive("torque", "xyz".index(opt.torque[1]), opt.amplitude)]
    elif opt.force:
        r, name = (
            (None, None) if opt.at is None else parse_at(opt.at, design.system.points)
        )
        drives = [
            specs.make_drive(
                "force", "xyz".index(opt.force[1]), opt.amplitude, r=r, point_name=name
            )
        ]
    elif opt.base:
        drives = [
            specs.make_drive(
                "base",
                DOF_NAMES.index(opt.base),
                opt.amplitude,
                base_input=opt.base_input or "displacement",
            )
        ]
    elif design.excitations:
        drives = list(design.excitations)
    else:
        raise UsageError(
            "no excitation: give --torque, --force or --base, or list "
            "'excitations:' in the platform file"
        )
    if flags and design.excitations:
        note("note: the command-line excitation replaces the file's excitations:")
    if opt.f_from_hz == 0 and any(
        d.kind == "base" and d.base_input != "displacement" for d in drives
    ):
        raise UsageError(
            "a floor velocity or acceleration input has no bounded displacement "
            "at 0 Hz: use --from > 0"
        )
    return drives


def sweep_grid(opt: SweepOptions) -> Grid:
    """The frequency grid of the sweep options (checked)."""
    check_sweep_options(opt)
    return specs.Grid(opt.f_from_hz, opt.f_to_hz, opt.points, opt.log)


# --- limits -> check specs --------------------------------------------------


__all__ = [
    "DEFAULT_FILE",
    "EXAMPLE_SOURCE",
    "PlatformInput",
    "SweepOptions",
    "load_design",
    "read_platform",
    "sweep_drives",
    "sweep_grid",
    "to_design",
]
