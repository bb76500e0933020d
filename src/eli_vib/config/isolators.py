"""Supports beyond linear springs: stiffness rules, air springs, load ratings.

From the validated input: the stiffness a support must give, air springs
and their levelling valves, load ratings.
Part of the one conversion to a :class:`~eli_vib.design.System`
(:func:`eli_vib.config.build.to_system` calls these); every problem is a
:class:`~eli_vib.errors.FieldError` with its field path, positioned in the
file by the caller.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from eli_vib.design import AirSprings, System
from eli_vib.errors import FieldError

if TYPE_CHECKING:  # the models (pydantic) are not imported on a cache hit
    from eli_vib.config.models_base import Support


def support_stiffness(sup: Support, i: int) -> np.ndarray:
    """``[kx, ky, kz]`` of one support [N/m] (an air spring's kz is 0).

    A mechanical support needs all three; an air spring must not give z (its
    vertical stiffness follows from its pressure), and its x, y are 0 when
    omitted.
    """
    st = sup.stiffness
    values = (None, None, None) if st is None else (st.x, st.y, st.z)
    if sup.air is not None:
        if values[2] is not None:
            raise FieldError(
                ("supports", i, "stiffness", "z"),
                "an air spring's vertical stiffness follows from its pressure, "
                "area and volume: remove stiffness.z (or 'air' for a mechanical "
                "spring)",
            )
        return np.array([values[0] or 0.0, values[1] or 0.0, 0.0])
    if sup.levelling is not None:
        raise FieldError(
            ("supports", i, "levelling"),
            "only an air spring has a levelling valve: add 'air' or remove 'levelling'",
        )
    missing = [ax for ax, v in zip("xyz", values, strict=True) if v is None]
    if missing:
        where: tuple[str | int, ...] = ("supports", i, "stiffness")
        if st is None:
            raise FieldError(
                ("supports", i),
                "required key missing: stiffness (or 'air' for an air spring)",
            )
        raise FieldError(
            where,
            f"required key{'s' if len(missing) > 1 else ''} missing: "
            + ", ".join(missing),
        )
    return np.array(values, dtype=float)


def air_springs(
    supports: Sequence[Support],
    names: Sequence[str],
    valves: Sequence[str] | None,
    atmosphere_pa: float,
) -> AirSprings | None:
    """The air springs among ``supports`` and their valves, or None."""
    index = [i for i, s in enumerate(supports) if s.air is not None]
    if not index:
        if valves is not None:
            raise FieldError(("valves",), "no support is an air spring ('air')")
        return None
    order: list[str] = []
    valve_of: list[int] = []
    for i in index:
        sup = supports[i]
        name = sup.levelling if sup.levelling is not None else names[i]
        if valves is not None and name not in valves:
            what = (
                f"levelling valve '{name}' is not among the valves "
                f"({', '.join(valves)})"
                if sup.levelling is not None
                else "an air spring needs 'levelling' (one of "
                f"{', '.join(valves)}) when the valves are listed"
            )
            raise FieldError(("supports", i, "levelling"), what)
        if name not in order:
            order.append(name)
        valve_of.append(order.index(name))
    if valves is not None:
        unused = [v for v in valves if v not in order]
        if unused:
            raise FieldError(
                ("valves",),
                f"valve{'s' if len(unused) > 1 else ''} {', '.join(unused)} "
                "fill no air spring",
            )
    _one_exponent(supports, index, valve_of, order)
    air = [supports[i].air for i in index]
    return AirSprings(
        index=tuple(index),
        area=np.array([a.area for a in air if a is not None]),
        volume=np.array([a.volume for a in air if a is not None]),
        polytropic=np.array([a.polytropic for a in air if a is not None]),
        pendulum_length=np.array(
            [a.pendulum_length or 0.0 for a in air if a is not None]
        ),
        valve=tuple(valve_of),
        valves=tuple(order),
        atmosphere_pa=float(atmosphere_pa),
    )


def _one_exponent(
    supports: Sequence[Support],
    index: Sequence[int],
    valve_of: Sequence[int],
    order: Sequence[str],
) -> None:
    """The air springs of one valve share their air: one polytropic exponent."""
    first: dict[int, int] = {}
    for i, g in zip(index, valve_of, strict=True):
        a, j = supports[i].air, first.setdefault(g, i)
        b = supports[j].air
        if a is not None and b is not None and a.polytropic != b.polytropic:
            raise FieldError(
                ("supports", i, "air", "polytropic"),
                f"the air springs of valve '{order[g]}' share their air: give them "
                f"one polytropic exponent ({a.polytropic:g} here, "
                f"{b.polytropic:g} on supports[{j}])",
            )


def load_ratings(
    supports: Sequence[Support],
) -> tuple[tuple[float | None, float | None], ...] | None:
    """Each support's rated ``(min, max)`` load [N], or None when none has one."""
    if all(s.load_rating is None for s in supports):
        return None
    out: list[tuple[float | None, float | None]] = []
    for s in supports:
        r = s.load_rating
        out.append((None, None) if r is None else (r.min, r.max))
    return tuple(out)


LOW_PRESSURE_PA = 0.5e5
"""Gauge pressure below which an air spring is doubtful (area in cm^2?) [Pa]."""
HIGH_PRESSURE_PA = 10e5
"""Gauge pressure above which an air spring is doubtful (overloaded?) [Pa]."""


def check_air(system: System) -> None:
    """Refuse air springs without a levelled equilibrium.

    Raises
    ------
    FieldError
        An air spring that is not upright, a valve whose springs would be in
        tension (zero or negative pressure), fewer than three valves with
        nothing else to carry the tilt, valves whose centres are collinear.
    """
    air = system.air
    if air is None:
        return
    import eli_vib.physics.air as air_physics  # deferred: air springs only

    try:
        air_physics.statics(system)
    except air_physics.AirStaticsError as exc:
        where: tuple[str | int, ...] = ("supports",)
        if exc.kind == "tilted" and exc.valve is not None:
            where = ("supports", air.index[exc.valve], "orientation")
        elif exc.kind == "tension" and exc.valve is not None:
            first = air.index[list(air.valve).index(exc.valve)]
            where = ("supports", first, "air")
        raise FieldError(where, str(exc)) from None


def doubts(system: System, where: Callable[[tuple[str | int, ...]], str]) -> list[str]:
    """Warnings about the isolators of a built system (positioned by ``where``).

    ``where(path)`` gives ``file:line:col: field.path`` of a field path.
    Air springs: a gauge pressure outside 0.5-10 bar, more than three valves
    (the split of the weight is not determined by them), mechanical supports
    that the valves leave without static load.
    """
    air = system.air
    if air is None:
        return []
    import eli_vib.physics.air as air_physics  # deferred: air springs only

    try:
        state = air_physics.statics(system)
    except air_physics.AirStaticsError:
        return []  # refused by check_air
    out = []
    for j, i in enumerate(air.index):
        p = float(state.pressure_pa[air.valve[j]])
        if LOW_PRESSURE_PA <= p <= HIGH_PRESSURE_PA:
            continue
        load = p * float(air.area[j])
        why = (
            "is the area in m^2 (not cm^2)?"
            if p < LOW_PRESSURE_PA
            else "is the isolator overloaded, or the area too small?"
        )
        out.append(
            f"{where(('supports', i, 'air', 'area'))}: air spring "
            f"'{system.support_names[i]}' carries {load:.4g} N over "
            f"{float(air.area[j]):.4g} m^2, a gauge pressure of {p / 1e5:.3g} bar, "
            f"outside the usual {LOW_PRESSURE_PA / 1e5:g}-{HIGH_PRESSURE_PA / 1e5:g} "
            f"bar: {why}"
        )
    n_v = len(air.valves)
    if state.method == "elastic split":
        out.append(
            f"{where(('supports',))}: {n_v} levelling valves do not determine how "
            "the weight is shared between them (real systems use 3): the loads "
            "are the elastic split, each valve's air springs as one spring at "
            "its pressure"
        )
    if state.method != "supports":
        out += _unloaded(system, where)
    return out


def _unloaded(
    system: System, where: Callable[[tuple[str | int, ...]], str]
) -> list[str]:
    """Mechanical supports that would carry weight, left unloaded by the valves."""
    air = system.air
    is_air = set(() if air is None else air.index)
    out = []
    for i, name in enumerate(system.support_names):
        rot = system.rotations[i]
        vertical = float(np.sum(system.k[i] * rot[2] ** 2))
        tilt = float(np.sum(system.kr[i] * (rot[0] ** 2 + rot[1] ** 2)))
        if i in is_air or (vertical <= 0 and tilt <= 0):
            continue
        out.append(
            f"{where(('supports', i))}: support '{name}' carries no static load: "
            "the levelling valves hold the platform at its design position, where "
            "its spring is taken at the length the file describes (a preload set "
            "when it is installed is not modelled)"
        )
    return out
