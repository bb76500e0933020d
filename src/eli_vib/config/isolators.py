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


def doubts(system: System, where: Callable[[tuple[str | int, ...]], str]) -> list[str]:
    """Warnings about the isolators of a built system (positioned by ``where``).

    ``where(path)`` gives ``file:line:col: field.path`` of a field path.
    """
    return []
