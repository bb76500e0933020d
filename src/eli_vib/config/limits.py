"""Limits of ``eli-vib check``: validated input to the specs of :mod:`eli_vib.checks`.

From ``--limits FILE`` or the platform's ``limits:``; every problem is
positioned in the file it came from. Only ``check`` imports this module.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import STANDARD_GRAVITY, checks
from eli_vib.config import cache
from eli_vib.config.build import (
    Loc,
    Note,
    PlatformInput,
    parse_platform,
    platform_bytes,
    positioned,
    resolve_platform,
    silent,
    to_design,
    to_drives,
    unknown_point,
)
from eli_vib.config.spectrum import read_spectrum_csv
from eli_vib.design import Design, Drive, System
from eli_vib.errors import FieldError, FieldErrors, InputError
from eli_vib.files import decode, read_bytes

if TYPE_CHECKING:
    from eli_vib.config import models
from eli_vib.physics import criteria
from eli_vib.physics.rigid_body import ground_displacement, load_vector


@dataclass(frozen=True)
class CheckInput:
    """What ``eli-vib check`` runs: a design, its limits and every file read."""

    design: Design
    limits: checks.Limits
    inputs: tuple[str, ...]
    """Files the run read (the output guard keeps them from being overwritten)."""
    warnings: tuple[str, ...] = ()
    """Doubts about the limits (the design's own are in ``design.warnings``)."""


HIGH_GROUND_RMS = 1e-2
"""A floor RMS velocity above this [m/s] (10 mm/s) is far above any site
where sensitive equipment stands: warned (typed in µm/s?)."""


HIGH_DEFLECTION = 1.0
"""A largest static deflection above this [m] is not a platform's: warned."""


def _limit_doubts(limits: checks.Limits) -> list[str]:
    """Limits that look typed in the wrong unit (warned, never refused)."""
    out = []
    if limits.max_deflection is not None and limits.max_deflection > HIGH_DEFLECTION:
        d = limits.max_deflection
        out.append(
            f"a largest static deflection of {d:g} m is far beyond any platform's; "
            f"limits are in m ({d:g} mm is {d / 1000:g})"
        )
    for g in limits.ground:
        top = max(float(np.max(v, initial=0.0)) for v in g.ground_rms.values())
        if top > HIGH_GROUND_RMS:
            out.append(
                f"ground check at '{g.point}': a floor RMS velocity of {top:.3g} m/s "
                f"({1e3 * top:.3g} mm/s) is far above any site for sensitive "
                "equipment; levels are in m/s (1 µm/s is 1e-6)"
            )
    return out


def read_limits(
    inp: PlatformInput,
    system: System,
    limits_file: str | None,
    limits_raw: bytes | None = None,
    excitations: tuple[Drive, ...] = (),
    *,
    seismic_case: bool = True,
) -> tuple[checks.Limits, tuple[str, ...]]:
    """The check's limits, from ``--limits FILE`` or the platform's ``limits:``.

    Returns the limits and the spectrum files they read. With
    ``seismic_case`` (``check``), seismic limits need the platform's
    ``seismic:`` section.
    """
    # deferred: PyYAML and pydantic stay off the path of a cached check
    from eli_vib.config import loader, models

    if limits_file is not None:
        raw = read_bytes(limits_file) if limits_raw is None else limits_raw
        ldoc = loader.parse_yaml(decode(raw, limits_file), limits_file)
        _misspelt_limits_key(ldoc, set(models.Limits.model_fields))
        base: Loc = ()
        if isinstance(ldoc.data, dict) and set(ldoc.data) == {"limits"}:
            base = ("limits",)
        spec = loader.validate(models.Limits, ldoc, base)
        src_doc, base_dir = ldoc, Path(limits_file).parent
    else:
        if inp.platform.limits is None:
            raise InputError(
                [
                    f"{inp.source}:1:1: no limits to check: add a 'limits:' section "
                    "or give --limits FILE"
                ]
            )
        spec, src_doc = inp.platform.limits, inp.doc
        base, base_dir = ("limits",), Path(inp.source).parent
    if spec.is_empty():
        raise InputError([src_doc.error(base, "the limits ask for no check at all")])
    if seismic_case and spec.seismic is not None and inp.platform.seismic is None:
        raise InputError(
            [
                src_doc.error(
                    (*base, "seismic"),
                    "seismic limits need the platform's seismic: section (the "
                    "design spectrum: code, ground, ag)",
                )
            ]
        )
    spectra = tuple(
        str(base_dir / r.ground.spectrum)
        for r in spec.response
        if r.ground is not None and r.ground.spectrum is not None
    ) + tuple(  # the PSD files, read again (and compared) on a cache hit
        str(base_dir / r.ground.psd.file)
        for r in spec.response
        if r.ground is not None
        and r.ground.psd is not None
        and r.ground.psd.file is not None
    )
    try:
        limits = to_limits(
            spec, system, base_dir, base, src_doc.where, excitations=excitations
        )
        return limits, spectra
    except FieldError as exc:
        raise positioned(src_doc)(exc) from None
    except FieldErrors as group:
        lines = [line for e in group.errors for line in positioned(src_doc)(e).lines]
        raise InputError(lines) from None


def _misspelt_limits_key(ldoc: Any, valid: set[str]) -> None:
    """A limits file whose top key is a misspelt ``limits`` (``limts:``)."""
    import difflib  # deferred: only a misspelt key needs it

    if not isinstance(ldoc.data, dict):
        return
    for key in ldoc.data:
        if key in valid or key == "limits":
            continue
        if difflib.get_close_matches(key, ["limits"], n=1, cutoff=0.7):
            raise InputError(
                [
                    ldoc.error(
                        (),
                        f"unknown key '{key}' (did you mean 'limits'?)",
                        at=(key,),
                        key=True,
                    )
                ]
            )


def load_check(
    path: str | None, limits_file: str | None, *, note: Note = silent
) -> CheckInput:
    """Read a platform and its limits for ``eli-vib check``.

    Inputs that converted before come from the cache (the spectrum files they
    read are read again and must be unchanged).
    """
    source, file = resolve_platform(path, allow_example=False, note=note)
    raw = platform_bytes(file)
    limits_raw = b"" if limits_file is None else read_bytes(limits_file)
    k = cache.key(
        b"check", source.encode(), raw, (limits_file or "").encode(), limits_raw
    )
    hit = _cached_check(k, note)
    if hit is not None:
        return hit
    inp = parse_platform(source, file, raw, full=True)
    design = to_design(inp)
    limits, spectra = read_limits(
        inp, design.system, limits_file, limits_raw, design.excitations
    )
    inputs = tuple(p for p in (inp.path, limits_file, *spectra) if p)
    doubts = _limit_doubts(limits)
    if limits_file is not None and inp.platform.limits is not None:
        doubts.insert(
            0,
            inp.doc.error(
                ("limits",),
                f"not checked: --limits {limits_file} replaces the platform's own "
                "limits",
                key=True,
            ),
        )
    job = CheckInput(design, limits, inputs, tuple(doubts))
    digests = [[p, hashlib.sha256(read_bytes(p)).hexdigest()] for p in spectra]
    payload = {
        "design": cache.encode(design),
        "limits": cache.encode(limits),
        "inputs": list(inputs),
        "warnings": list(job.warnings),
        "spectra": digests,
    }
    cache.put(k, payload, note)
    return job


def _cached_check(k: str, note: Note) -> CheckInput | None:
    """The cached check inputs under ``k``, if every spectrum is unchanged."""
    hit = cache.get(k, note)
    if hit is None:
        return None
    try:
        for path, digest in hit["spectra"]:
            if hashlib.sha256(read_bytes(str(path))).hexdigest() != digest:
                return None
        design = cache.check_design(cache.decode(hit["design"]))
        limits = cache.decode(hit["limits"])
        if not isinstance(limits, checks.Limits):
            return None
        inputs = tuple(str(p) for p in hit["inputs"])
        warnings = tuple(str(w) for w in hit["warnings"])
    except Exception:  # an entry that fails for any reason is a miss
        return None
    return CheckInput(design, limits, inputs, warnings)


def _point(system: System, name: str, loc: Loc) -> np.ndarray:
    if name not in system.points:
        raise FieldError(loc, unknown_point(name, system.points))
    return system.points[name]


def _ground(
    g: models.GroundInput, base_dir: Path, loc: Loc
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Band centres [Hz] and RMS ground velocity per axis [m/s]."""
    if g.curve is not None:
        lo, hi = criteria.curve_range_hz(g.curve)
        bands = criteria.third_octave_bands(lo, hi).nominal_hz
        level = criteria.criterion_velocity_rms(g.curve, bands)
        return bands, {a: level for a in g.axes}
    if g.psd is not None:
        from eli_vib.config.psd import ground_band_velocity  # deferred: PSDs only

        bands, velocity = ground_band_velocity(g.psd, base_dir, (*loc, "psd"))
        return bands, {a: velocity for a in g.axes}
    if g.bands is not None:
        seen: dict[float, str] = {}
        for key, given in g.bands.items():
            missing = [a for a in g.axes if a not in given.model_fields_set]
            if missing:
                raise FieldError(
                    (*loc, "bands", key),
                    f"no ground level for axis {', '.join(missing)} "
                    f"(axes: {', '.join(g.axes)}); give it, 0 included, or "
                    "leave the axis out of 'axes'",
                )
            if not criteria.is_band_centre(float(key)):
                raise FieldError(
                    (*loc, "bands", key),
                    criteria.not_band_centre(key),
                )
            if float(key) in seen:
                raise FieldError(
                    (*loc, "bands", key),
                    f"band {float(key):g} Hz is given twice (as '{seen[float(key)]}' "
                    f"and as '{key}'): give each band once",
                )
            seen[float(key)] = key
        pairs = sorted(((float(k), v) for k, v in g.bands.items()), key=lambda p: p[0])
        bands = np.array([p[0] for p in pairs])
        return bands, {a: np.array([getattr(p[1], a) for p in pairs]) for a in g.axes}
    assert g.spectrum is not None
    path = Path(g.spectrum)
    if not path.is_absolute():
        path = base_dir / path
    try:
        found, folder = path.is_file(), path.is_dir()
    except (OSError, ValueError) as exc:  # a name too long, a NUL byte
        raise FieldError(
            (*loc, "spectrum"), f"spectrum file name cannot be used ({exc})"
        ) from None
    if not found:
        what = "is a directory" if folder else "not found"
        raise FieldError((*loc, "spectrum"), f"spectrum file {path} {what}")
    bands, levels = read_spectrum_csv(path)
    missing = [a for a in g.axes if a not in levels]
    if missing:
        raise FieldError(
            (*loc, "spectrum"),
            f"spectrum file {path} has no column for axis {', '.join(missing)} "
            f"(axes: {', '.join(g.axes)})",
        )
    return bands, {a: levels[a] for a in g.axes}


def to_limits(
    limits: models.Limits,
    system: System,
    base_dir: Path,
    base: Loc,
    where: Callable[[Loc], str] | None = None,
    excitations: tuple[Drive, ...] = (),
) -> checks.Limits:
    """Convert validated limits into :class:`eli_vib.checks.Limits`.

    Parameters
    ----------
    limits : eli_vib.config.models.Limits
        Validated input.
    system : System
        The platform (for named points).
    base_dir : Path
        Directory that relative spectrum files are read from.
    base : tuple
        Location of the ``limits`` mapping in its file (for errors).
    where : callable, optional
        ``file:line:col: path`` of a location, kept with the limits whose
        problems only the modal result can show.
    excitations : tuple of Drive
        The platform's ``excitations:`` (the default of a support force limit).

    Raises
    ------
    FieldError
        For unknown points or excitations that do not fit together.
    """

    def origin(loc: Loc) -> str:
        return where(loc) if where is not None else ""

    sep = limits.separation
    separations = [] if sep is None else sep if isinstance(sep, list) else [sep]

    def sep_loc(i: int) -> Loc:
        return (
            (*base, "separation", i) if isinstance(sep, list) else (*base, "separation")
        )

    if sum(s.modes is None for s in separations) > 1:
        raise FieldError(
            (*base, "separation"),
            "give one entry without 'modes' (consecutive modes) at most",
        )
    f = limits.frequency_hz
    ground: list[checks.GroundCheck] = []
    human: list[checks.HumanCheck] = []
    problems: list[FieldError] = []
    for i, rl in enumerate(limits.response):
        try:
            _response_check(rl, (*base, "response", i), system, base_dir, ground, human)
        except FieldError as exc:  # every entry is checked: all are reported
            problems.append(exc)
    if problems:
        raise FieldErrors(problems)
    static = limits.static
    forces = _support_forces(limits, system, base, excitations)
    return checks.Limits(
        frequency_min_hz=None if f is None else f.min,
        frequency_max_hz=None if f is None else f.max,
        frequency_allow_free=f is not None and f.allow_free,
        modes=tuple(
            checks.ModeLimit(
                mode=m.mode,
                label=m.label,
                min_hz=m.min,
                max_hz=m.max,
                origin=origin((*base, "modes", i, "mode" if m.mode else "label")),
            )
            for i, m in enumerate(limits.modes)
        ),
        avoid=tuple(
            checks.AvoidBand(name=a.name, frequency_hz=a.frequency_hz, margin=a.margin)
            for a in limits.avoid
        ),
        separation_min_ratio=next(
            (s.min_ratio for s in separations if s.modes is None), None
        ),
        separations=tuple(
            checks.ModePair(
                modes=(s.modes[0], s.modes[1]),
                min_ratio=s.min_ratio,
                origin=origin((*sep_loc(i), "modes")),
            )
            for i, s in enumerate(separations)
            if s.modes is not None
        ),
        decoupling_min_energy=None
        if limits.decoupling is None
        else limits.decoupling.min_energy,
        max_deflection=None if static is None else static.max_deflection,
        no_tension=False if static is None else static.no_tension,
        ground=tuple(ground),
        human=tuple(human),
        support_force=tuple(forces),
        seismic=_seismic_limits(limits.seismic, system, (*base, "seismic")),
        support_load=tuple(_support_loads(limits, system, base, excitations, origin)),
        stability_min_load_factor=checks.MIN_LOAD_FACTOR
        if limits.stability is None
        else limits.stability.min_load_factor,
    )


def _support_forces(
    limits: models.Limits, system: System, base: Loc, excitations: tuple[Drive, ...]
) -> list[checks.SupportForceCheck]:
    """The ``support_force`` entries as checks (default: the platform's drives)."""
    forces = []
    for i, fl in enumerate(limits.support_force):
        loc = (*base, "support_force", i)
        if fl.support is not None and fl.support not in system.support_names:
            known = ", ".join(system.support_names[:10])
            raise FieldError(
                (*loc, "support"), f"no support '{fl.support}' (supports: {known})"
            )
        if fl.excitation is not None:
            ex = fl.excitation if isinstance(fl.excitation, list) else [fl.excitation]
            drives = tuple(to_drives(ex, system.points, (*loc, "excitation")))
        else:
            drives = excitations
        if not drives:
            raise FieldError(
                loc,
                "no excitation: give 'excitation' here or 'excitations:' in the "
                "platform file",
            )
        lo, hi = (fl.at_hz, fl.at_hz) if fl.band is None else fl.band
        assert lo is not None and hi is not None
        forces.append(
            checks.SupportForceCheck(
                drives=drives,
                f_from_hz=lo,
                f_to_hz=hi,
                max_n=fl.max,
                support=fl.support,
                axis=fl.axis,
            )
        )
    return forces


def _support_loads(
    limits: models.Limits,
    system: System,
    base: Loc,
    excitations: tuple[Drive, ...],
    origin: Callable[[Loc], str],
) -> list[checks.SupportLoadCheck]:
    """The ``support_load`` entries as checks (harmonic case: the given drives)."""
    given = limits.support_load
    if given is None:
        return []
    listed = isinstance(given, list)
    out = []
    for i, sl in enumerate(given if listed else [given]):
        loc = (*base, "support_load", i) if listed else (*base, "support_load")
        if sl.support is not None and sl.support not in system.support_names:
            known = ", ".join(system.support_names[:10])
            raise FieldError(
                (*loc, "support"), f"no support '{sl.support}' (supports: {known})"
            )
        drives: tuple[Drive, ...] = ()
        lo = hi = None
        if sl.at_hz is not None or sl.band is not None:
            lo, hi = (sl.at_hz, sl.at_hz) if sl.band is None else sl.band
            if sl.excitation is not None:
                ex = (
                    sl.excitation
                    if isinstance(sl.excitation, list)
                    else [sl.excitation]
                )
                drives = tuple(to_drives(ex, system.points, (*loc, "excitation")))
            else:
                drives = excitations
            if not drives:
                raise FieldError(
                    (*loc, "at_hz" if sl.band is None else "band"),
                    "no excitation for the harmonic case: give 'excitation' here "
                    "or 'excitations:' in the platform file",
                )
        low = sl.min
        if "min" not in sl.model_fields_set and sl.axis != "z":
            low = None  # no lift-off along a lateral axis: no default bound
            if sl.max is None:
                raise FieldError(
                    (*loc, "axis"),
                    f"give 'min' or 'max' for axis {sl.axis} (the default "
                    "'min: 0', no lift-off, is the compression axis z's)",
                )
        out.append(
            checks.SupportLoadCheck(
                support=sl.support,
                axis=sl.axis,
                min_n=low,
                max_n=sl.max,
                drives=drives,
                f_from_hz=lo,
                f_to_hz=hi,
                origin=origin(loc),
            )
        )
    return out


def _seismic_limits(
    spec: models.SeismicLimits | None, system: System, loc: Loc
) -> checks.SeismicLimits | None:
    if spec is None:
        return None
    points = []
    for quantity in ("displacement", "acceleration"):
        entries = getattr(spec, quantity)
        if entries is None:
            continue
        listed = isinstance(entries, list)
        for i, e in enumerate(entries if listed else [entries]):
            where = (*loc, quantity, i) if listed else (*loc, quantity)
            _point(system, e.at, (*where, "at"))
            in_g = e.max_g is not None
            value = e.max_g * STANDARD_GRAVITY if in_g else e.max
            points.append(
                checks.SeismicPointCheck(e.at, quantity, float(value), e.axis, in_g)
            )
    return checks.SeismicLimits(
        max_stroke=None if spec.stroke is None else spec.stroke.max,
        stroke_axis=None if spec.stroke is None else spec.stroke.axis,
        max_force=None if spec.force is None else spec.force.max,
        force_axis=None if spec.force is None else spec.force.axis,
        points=tuple(points),
    )


def _response_check(
    rl: models.ResponseLimit,
    loc: Loc,
    system: System,
    base_dir: Path,
    ground: list[checks.GroundCheck],
    human: list[checks.HumanCheck],
) -> None:
    """Convert one ``response`` entry, appending it to ``ground`` or ``human``."""
    r = _point(system, rl.point, (*loc, "point"))
    if rl.ground is not None:
        bands, levels = _ground(rl.ground, base_dir, (*loc, "ground"))
        assert rl.criterion is not None
        try:
            ground.append(
                checks.GroundCheck(
                    point=rl.point,
                    r=r,
                    ground_axes=tuple(rl.ground.axes),
                    bands_hz=bands,
                    ground_rms=levels,
                    criterion=rl.criterion,
                    point_axes=tuple(rl.axes),
                    method=rl.method,
                )
            )
        except ValueError as exc:
            raise FieldError((*loc, "ground"), str(exc)) from None
        lo, hi = criteria.curve_range_hz(rl.criterion)
        nominal = [
            criteria.third_octave_bands(float(b), float(b)).nominal_hz[0] for b in bands
        ]
        if not any(lo * (1 - 1e-9) <= n <= hi * (1 + 1e-9) for n in nominal):
            raise FieldError(
                (*loc, "ground"),
                f"no ground band lies inside the {rl.criterion} range {lo:g}-{hi:g} Hz",
            )
        return
    assert rl.excitation is not None and rl.human is not None
    exc_list = rl.excitation if isinstance(rl.excitation, list) else [rl.excitation]
    freqs = {e.frequency_hz for e in exc_list}
    if len(freqs) != 1:
        raise FieldError(
            (*loc, "excitation"),
            "all excitations of one comfort check must share frequency_hz "
            "(use one check per frequency)",
        )
    freq = freqs.pop()
    drives = to_drives(exc_list, system.points, (*loc, "excitation"))
    load = load_vector(drives)
    g = ground_displacement(drives, np.array([2 * np.pi * freq]))
    human.append(
        checks.HumanCheck(
            point=rl.point,
            r=r,
            frequency_hz=freq,
            load=load if np.any(load) else None,
            ground=None if g is None else g[0],
            weighting=rl.human.weighting,
            max_aw=rl.human.max_aw,
            k=None if rl.human.k is None else tuple(rl.human.k.array()),
            purpose=rl.human.purpose,
        )
    )
