"""Elastomer supports from the validated input: stiffness tables per axis.

Part of the one conversion to a :class:`~eli_vib.design.System`
(:func:`eli_vib.config.build.to_system` calls it); every problem is a
:class:`~eli_vib.errors.FieldError` with its field path.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from eli_vib.config.isolators import support_stiffness
from eli_vib.design import STEEP_SLOPE, StiffnessTable, System
from eli_vib.errors import FieldError

if TYPE_CHECKING:  # the models (pydantic) are not imported on a cache hit
    from eli_vib.config.models_base import Support

MAX_LOSS_FACTOR = 2.0
"""Largest loss factor of a stiffness table [-] (as the platform's)."""


def stiffness_tables(supports: Sequence[Support]) -> tuple[StiffnessTable, ...]:
    """The ``dynamic:`` tables of the supports, checked, one per axis group.

    A table scales a static stiffness: one along an axis with none would
    scale nothing, and is refused (the list form applies to the axes that
    have one).
    """
    out: list[StiffnessTable] = []
    for i, sup in enumerate(supports):
        dyn = sup.dynamic
        if dyn is None:
            continue
        k = support_stiffness(sup, i)
        if isinstance(dyn, list):
            axes = tuple(a for a in range(3) if k[a] > 0 and not (a == 2 and sup.air))
            if not axes:
                raise FieldError(
                    ("supports", i, "dynamic"),
                    "a stiffness table scales the static stiffness, and this "
                    "support has none along x, y or z: give 'stiffness'",
                )
            out.append(_table(i, axes, dyn, ("supports", i, "dynamic")))
            continue
        for ax, name in enumerate("xyz"):
            rows = getattr(dyn, name)
            if rows is None:
                continue
            if ax == 2 and sup.air is not None:
                raise FieldError(
                    ("supports", i, "dynamic", "z"),
                    "an air spring's vertical stiffness follows from its air: "
                    "no stiffness table along z",
                )
            if not k[ax] > 0:
                raise FieldError(
                    ("supports", i, "dynamic", name),
                    f"a stiffness table scales the static stiffness, and this "
                    f"support has none along {name}: give stiffness.{name} (the "
                    "static stiffness the ratios are relative to)",
                )
            out.append(_table(i, (ax,), rows, ("supports", i, "dynamic", name)))
    return tuple(out)


def _table(
    support: int,
    axes: tuple[int, ...],
    rows: Sequence[Sequence[float]],
    where: tuple[str | int, ...],
) -> StiffnessTable:
    arr = np.asarray(rows, dtype=float)
    f, ratio, loss = arr[:, 0], arr[:, 1], arr[:, 2]
    for j in range(arr.shape[0]):
        if not f[j] > 0:
            raise FieldError((*where, j, 0), f"frequency must be > 0 Hz (got {f[j]:g})")
        if j and not f[j] > f[j - 1]:
            raise FieldError(
                (*where, j, 0),
                f"frequencies must increase (got {f[j]:g} after {f[j - 1]:g})",
            )
        if not 0.1 <= ratio[j] <= 100.0:
            raise FieldError(
                (*where, j, 1),
                f"stiffness ratio must be within 0.1 and 100 (got {ratio[j]:g}): "
                "the dynamic-to-static ratio, 1.2-2 for rubber",
            )
        if not 0.0 <= loss[j] <= MAX_LOSS_FACTOR:
            raise FieldError(
                (*where, j, 2),
                f"loss factor must be within 0 and {MAX_LOSS_FACTOR:g} "
                f"(got {loss[j]:g}): a factor, not percent: 0.1 for 10 %",
            )
    return StiffnessTable(
        support=support, axes=axes, frequency_hz=f, ratio=ratio, loss=loss
    )


def doubts(system: System, where: Callable[[tuple[str | int, ...]], str]) -> list[str]:
    """Warnings about the stiffness tables of a built system.

    ``where(path)`` gives ``file:line:col: field.path`` of a field path. A
    ratio below 1 (the mount softer than its static stiffness: is
    ``stiffness`` the catalogue's dynamic value?) and a table steeper than
    ``f^STEEP_SLOPE`` (:data:`eli_vib.design.STEEP_SLOPE`: a
    typing error, or a mount whose modes may have several natural
    frequencies; rubber stiffens about as ``f^0.05-0.3``) are warned, once
    per support.
    """
    out: list[str] = []
    seen: set[tuple[int, str]] = set()
    for table in system.dynamic:
        i = table.support
        name = system.support_names[i]
        at = where(("supports", i, "dynamic"))
        low = float(np.min(table.ratio))
        if low < 1.0 and (i, "low") not in seen:
            seen.add((i, "low"))
            out.append(
                f"{at}: support '{name}': a dynamic-to-static stiffness ratio of "
                f"{low:g} (below 1: the mount softer than static); rubber "
                "stiffens with frequency: is 'stiffness' the static value?"
            )
        if table.frequency_hz.size > 1 and (i, "steep") not in seen:
            slope = np.diff(np.log(table.ratio)) / np.diff(np.log(table.frequency_hz))
            j = int(np.argmax(np.abs(slope)))
            if abs(slope[j]) >= STEEP_SLOPE:
                seen.add((i, "steep"))
                out.append(
                    f"{at}: support '{name}': the stiffness ratio changes as "
                    f"f^{slope[j]:.2g} between {table.frequency_hz[j]:g} and "
                    f"{table.frequency_hz[j + 1]:g} Hz (rubber: about f^0.05-0.3); "
                    "a mode may have several natural frequencies"
                )
    return out
