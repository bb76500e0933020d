"""``tune --catalog FILE``: a user's list of mount types, and the support groups.

The catalog file (YAML)::

    mounts:
      - name: EM-400                       # a type's name, unique
        stiffness: {x: 2.5e5, y: 2.5e5, z: 8.0e5}  # [N/m], own axes
        damping_ratio: 0.06                # or damping: {x:, y:, z:} [N s/m]
        load_rating: {min: 1500, max: 4000}  # [N], along own z

Every problem is one positioned line (``file:line:col: mounts[2].name:
...``, exit 2): a missing stiffness, a negative number, a duplicate name,
an empty list. A ``damping_ratio`` becomes viscous damping per axis at the
support's static load ``W`` (``c = 2 zeta sqrt(k W / g)``, the usual reading
of a maker's damping at its rated load).

Groups (:func:`support_groups`): each ``--group GLOB[,GLOB...]`` makes the
supports whose names match one group (one type for all of them); without
``--group``, supports written identically in the file (stiffness, rotational
stiffness, damping, load rating) form a group each. The symmetric layout is
one group of its four supports. :func:`rewrite_catalog` writes the chosen
types' numbers into the platform file's text (comments and layout kept).
"""

from __future__ import annotations

import fnmatch
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import Field, model_validator

from eli_vib import STANDARD_GRAVITY
from eli_vib.config.build import PlatformInput
from eli_vib.config.models_base import (
    AxisValues,
    DampingRatio,
    LoadRating,
    Stiffness,
    Strict,
)
from eli_vib.design import StudyParameter
from eli_vib.errors import InputError, UsageError
from eli_vib.files import decode, read_bytes

AXES = ("x", "y", "z")
MAX_TYPES = 1000
"""Most mount types of one catalog."""


class CatalogMount(Strict):
    """One mount type as a maker's table gives it."""

    name: Annotated[str, Field(min_length=1, max_length=200)]
    """The type's name (unique in the catalog)."""
    stiffness: Stiffness
    """Static stiffness along the mount's own axes [N/m]."""
    damping: AxisValues | None = None
    """Viscous damping along its own axes [N s/m] (or ``damping_ratio``)."""
    damping_ratio: DampingRatio | None = None
    """Viscous damping ratio [-] at the support's static load (or ``damping``)."""
    load_rating: LoadRating
    """Rated load along own z [N]: ``min`` (default 0) and ``max``."""
    note: str | None = None
    """Free text (maker, part number)."""

    @model_validator(mode="after")
    def _one_damping(self) -> CatalogMount:
        if (self.damping is None) == (self.damping_ratio is None):
            raise ValueError("give damping {x, y, z} [N s/m] or damping_ratio, one")
        if self.load_rating.max is None:
            raise ValueError("load_rating needs max [N] (the maker's rated load)")
        return self


class CatalogFile(Strict):
    """The catalog file: ``mounts:``, a list of mount types."""

    mounts: Annotated[list[CatalogMount], Field(min_length=1, max_length=MAX_TYPES)]
    """The mount types to choose from."""


@dataclass(frozen=True)
class MountType:
    """A catalog type as arrays (SI)."""

    name: str
    k: tuple[float, float, float]
    """Stiffness along own x, y, z [N/m]."""
    c: tuple[float, float, float] | None
    """Viscous damping [N s/m], or None (then ``zeta``)."""
    zeta: float | None
    rating: tuple[float, float]
    """(min, max) rated load along own z [N]."""

    def damping(self, load_n: float) -> tuple[float, float, float]:
        """Viscous damping at a static load [N]: ``c``, or ``2 zeta sqrt(k W/g)``."""
        if self.c is not None:
            return self.c
        m = max(load_n, 0.0) / STANDARD_GRAVITY
        z = float(self.zeta or 0.0)
        return tuple(float(2.0 * z * np.sqrt(k * m)) for k in self.k)  # type: ignore[return-value]


@dataclass(frozen=True)
class Catalog:
    """The mount types of a catalog file."""

    source: str
    types: tuple[MountType, ...]

    @property
    def names(self) -> list[str]:
        """The types' names."""
        return [t.name for t in self.types]


def read_catalog(path: str | Path) -> Catalog:
    """Read and check a catalog file (one positioned line per problem, exit 2)."""
    from eli_vib.config import loader  # deferred: PyYAML and pydantic

    source = str(path)
    doc = loader.parse_yaml(decode(read_bytes(source), source), source)
    if isinstance(doc.data, list):
        raise InputError(
            [doc.error((), "write the types under 'mounts:' (mounts: [- name: ...])")]
        )
    spec = loader.validate(CatalogFile, doc)
    seen: dict[str, int] = {}
    for i, m in enumerate(spec.mounts):
        if m.name in seen:
            raise InputError(
                [
                    doc.error(
                        ("mounts", i, "name"),
                        f"duplicate name '{m.name}' (first as mounts[{seen[m.name]}])",
                    )
                ]
            )
        seen[m.name] = i
    types = tuple(
        MountType(
            m.name,
            (m.stiffness.x, m.stiffness.y, m.stiffness.z),
            None if m.damping is None else (m.damping.x, m.damping.y, m.damping.z),
            m.damping_ratio,
            (float(m.load_rating.min), float(m.load_rating.max or 0.0)),
        )
        for m in spec.mounts
    )
    return Catalog(source, types)


@dataclass(frozen=True)
class SupportGroup:
    """Supports that take one catalog type."""

    name: str
    supports: tuple[int, ...]


def support_groups(inp: PlatformInput, globs: Sequence[str]) -> list[SupportGroup]:
    """The groups of ``--group GLOB[,GLOB]`` (or of identical supports).

    A glob that matches no support, or a support in two groups: one line,
    exit 2. Air springs and supports with stiffness tables take no type.
    """
    p = inp.platform
    if not isinstance(p.supports, list):
        if globs:
            raise UsageError(
                "--group: the symmetric layout's four supports are one group"
            )
        return [SupportGroup("symmetric", (0, 1, 2, 3))]
    sup = p.supports
    names = [s.name or f"support-{i + 1}" for i, s in enumerate(sup)]
    groups: list[SupportGroup] = []
    if globs:
        owner: dict[int, str] = {}
        for text in globs:
            pats = [g.strip() for g in text.split(",") if g.strip()]
            which = [
                i
                for i, n in enumerate(names)
                if any(fnmatch.fnmatch(n, g) for g in pats)
            ]
            if not which:
                raise UsageError(
                    f"--group {text}: matches no support (they are {', '.join(names)})"
                )
            for i in which:
                if i in owner:
                    raise UsageError(
                        f"--group {text}: support '{names[i]}' is in --group "
                        f"{owner[i]} too; give each support one group"
                    )
                owner[i] = text
            groups.append(SupportGroup(text, tuple(which)))
    else:
        alike: dict[Any, list[int]] = {}
        for i, s in enumerate(sup):
            key = (
                None if s.stiffness is None else s.stiffness.model_dump_json(),
                s.rotational_stiffness.model_dump_json(),
                s.damping.model_dump_json(),
                None if s.load_rating is None else s.load_rating.model_dump_json(),
                s.air is not None,
                s.dynamic is not None,
            )
            alike.setdefault(key, []).append(i)
        for which in alike.values():
            shown = names[which[0]] + (
                f" +{len(which) - 1} alike" if len(which) > 1 else ""
            )
            groups.append(SupportGroup(shown, tuple(which)))
    for g in groups:
        for i in g.supports:
            if sup[i].air is not None or sup[i].dynamic is not None:
                what = (
                    "an air spring" if sup[i].air is not None else "a stiffness table"
                )
                raise UsageError(
                    f"--catalog: support '{names[i]}' has {what}: a catalog type "
                    "replaces a static stiffness; give --group for the other supports"
                )
    return groups


def group_parameters(
    inp: PlatformInput, groups: Sequence[SupportGroup]
) -> list[StudyParameter]:
    """Three parameters per group: the stiffness along own x, y, z of its supports."""
    p = inp.platform
    out = []
    for g in groups:
        for a, axis in enumerate(AXES):
            if not isinstance(p.supports, list):
                value = float(getattr(p.supports.symmetric.stiffness, axis))
                path = f"supports.symmetric.stiffness.{axis}"
            else:
                given = [p.supports[i].stiffness for i in g.supports]
                vals = [0.0 if s is None else getattr(s, axis) for s in given]
                value = float(vals[0])
                path = f"group {g.name}: stiffness.{axis}"
            out.append(
                StudyParameter(path, "k", g.supports, a, (value,) * len(g.supports))
            )
    return out


def _number(x: float) -> str:
    """A number as the rewritten file has it (twelve significant digits)."""
    return f"{float(x):.12g}"


def rewrite_catalog(
    text: str,
    filename: str,
    groups: Sequence[SupportGroup],
    choices: Sequence[Sequence[tuple[tuple[float, ...], tuple[float, ...], Any]]],
) -> str:
    """The platform text with each grouped support's stiffness, damping and rating.

    ``choices[g][n]``: (k, c, rating or None) of the ``n``-th support of
    group ``g``. A number written in place where the file has it; a missing
    ``damping``/``load_rating`` (or one of its entries) is added as a key
    of its mapping, in the mapping's style. The symmetric layout has no
    load rating to write (its stiffness and damping are written).
    """
    from eli_vib.config import loader  # deferred: PyYAML

    doc = loader.parse_yaml(text, filename)
    users: dict[int, int] = {}
    for node in doc.nodes.values():
        users[id(node)] = users.get(id(node), 0) + 1
    edits: list[tuple[int, int, str]] = []
    symmetric = isinstance(doc.data.get("supports"), dict)

    def put(loc: tuple[Any, ...], values: dict[str, float]) -> None:
        node = doc.nodes.get(loc)
        if node is None:  # the whole mapping is missing: a key of its parent
            flow = ", ".join(f"{k}: {_number(v)}" for k, v in values.items())
            _insert(doc, loc[:-1], str(loc[-1]), "{" + flow + "}", edits)
            return
        if users.get(id(node), 0) > 1:
            where = ".".join(str(x) for x in loc)
            raise UsageError(
                f"--output: {where} is a YAML anchor used in several places; "
                "write it out to choose a catalog type"
            )
        missing = []
        for key, v in values.items():
            child = doc.nodes.get((*loc, key))
            if child is None:
                missing.append((key, _number(v)))
            else:
                edits.append((child.start_mark.index, child.end_mark.index, _number(v)))
        if missing and not getattr(node, "value", None):  # {}: one entry inside
            i = node.start_mark.index + 1
            edits.append((i, i, ", ".join(f"{k}: {v}" for k, v in missing)))
            return
        for key, value in missing:
            _insert(doc, loc, key, value, edits)

    for g, group in zip(groups, choices, strict=True):
        for n, (k, c, rating) in zip(g.supports, group, strict=True):
            base: tuple[Any, ...] = (
                ("supports", "symmetric") if symmetric else ("supports", n)
            )
            put((*base, "stiffness"), dict(zip(AXES, k, strict=True)))
            put((*base, "damping"), dict(zip(AXES, c, strict=True)))
            if rating is not None and not symmetric:
                put((*base, "load_rating"), {"min": rating[0], "max": rating[1]})
            if symmetric:
                break  # one entry writes all four
    out = text
    # from the end; insertions at one place in reverse, so they read in order
    order = sorted(range(len(edits)), key=lambda j: (*edits[j][:2], j), reverse=True)
    for j in order:
        start, end, new = edits[j]
        out = out[:start] + new + out[end:]
    return out


def _insert(
    doc: Any, loc: tuple[Any, ...], key: str, value: str, edits: list[Any]
) -> None:
    """Add ``key: value`` to the mapping at ``loc`` (before ``stiffness``, or first)."""
    node = doc.nodes.get(loc)
    if getattr(node, "id", None) != "mapping":  # a PyYAML MappingNode
        where = ".".join(str(x) for x in loc)
        raise UsageError(f"--output: {where} is not a mapping the file writes")
    if not node.value:  # {}: inside its braces
        edits.append(
            (node.start_mark.index + 1, node.start_mark.index + 1, f"{key}: {value}")
        )
        return
    first = doc.keys.get((*loc, "stiffness")) or node.value[0][0]
    i = first.start_mark.index
    if node.flow_style:
        edits.append((i, i, f"{key}: {value}, "))
    else:
        edits.append((i, i, f"{key}: {value}\n" + " " * first.start_mark.column))
