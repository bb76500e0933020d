"""``tune --catalog FILE``: a mount type per support group (``api.tune``'s part).

Few combinations (types ** groups <= ``ENUMERATE_MAX``) and no ``--free``:
every combination in one batched call (the kernel's checks and the types'
load ratings at the static loads), then the full checks of ``check`` on
the candidates in that order until no later one can do better (its batched
worst margin bounds its full one). Otherwise the search: differential
evolution with the type of each group an integer variable (with the free
numbers, if any), then the full checks of the best found.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from eli_vib.analysis.modal import analyse
from eli_vib.analysis.study import case_system
from eli_vib.analysis.tune_catalog import (
    ENUMERATE_MAX,
    CatalogSearch,
    bound_reached,
    ranked,
    static_loads,
)
from eli_vib.checks import CheckResult, all_checks
from eli_vib.checks.batch import FULL_CHECK_MAX
from eli_vib.checks.specs import Limits
from eli_vib.config.build import PlatformInput
from eli_vib.config.catalog import (
    Catalog,
    SupportGroup,
    group_parameters,
    read_catalog,
    support_groups,
)
from eli_vib.design import Design, SeismicCase, StudyBase, StudyParameter, System
from eli_vib.errors import UsageError

Rank = Callable[[Sequence[CheckResult]], float]


@dataclass
class CatalogSetup:
    """The catalog read, its groups and the search's arrays."""

    catalog: Catalog
    groups: list[SupportGroup]
    search: CatalogSearch

    @property
    def params(self) -> list[StudyParameter]:
        """The groups' stiffness parameters (three per group)."""
        return list(self.search.params)


def setup(
    inp: PlatformInput, path: str, globs: Sequence[str], why: str
) -> CatalogSetup:
    """Read the catalog and make the groups (bad input: one line, exit 2)."""
    if why:
        raise UsageError(
            f"--catalog: the platform has {why}, which the catalog search does "
            "not evaluate; give a platform of elastic supports"
        )
    catalog = read_catalog(path)
    groups = support_groups(inp, globs)
    params = group_parameters(inp, groups)
    k = np.array([t.k for t in catalog.types], dtype=float)
    rating = np.array([t.rating for t in catalog.types], dtype=float)
    search = CatalogSearch(k, rating, tuple(g.supports for g in groups), tuple(params))
    return CatalogSetup(catalog, groups, search)


def candidate_system(
    base: StudyBase,
    params: Sequence[StudyParameter],
    cat: CatalogSetup,
    free: Sequence[float],
    idx: Sequence[int],
) -> tuple[System, np.ndarray]:
    """The System of one candidate (types' stiffness, damping, rating) and its loads.

    The loads (n,) are the static ones along own z [N] that a
    ``damping_ratio`` is read at.
    """
    allp = [*params, *cat.params]
    row = np.concatenate(
        [np.asarray(free, dtype=float), cat.search.values(np.array([idx]))[0]]
    )
    loads = static_loads(base, allp, row[None, :])[0]
    system = case_system(base, allp, row)
    c = np.array(system.c, dtype=float)
    n = len(system.support_names)
    ratings = list(system.load_rating or [(None, None)] * n)
    for g, t in zip(cat.groups, idx, strict=True):
        kind = cat.catalog.types[int(t)]
        for i in g.supports:
            load = float(loads[i]) if np.isfinite(loads[i]) else 0.0
            c[i] = kind.damping(load)
            ratings[i] = kind.rating
    sym = system.symmetric
    if sym is not None:
        sym = replace(sym, c=c[0].copy())
    system = replace(system, c=c, load_rating=tuple(ratings), symmetric=sym)
    return system, loads


def full_checks(
    system: System, design: Design, checks: Limits, case: SeismicCase | None
) -> list[CheckResult]:
    """Every check of ``check`` on one candidate (a spectrum miss: one line)."""
    try:
        return all_checks(analyse(system, design.damping), checks, case)
    except ValueError as exc:  # a mode outside a seismic spectrum table
        raise UsageError(str(exc)) from None


@dataclass
class Choice:
    """The best candidate: free values, type per group, its checks and loads."""

    free: list[float]
    idx: list[int]
    checks: list[CheckResult]
    system: System
    loads: np.ndarray
    evaluations: int
    full: int
    """Candidates checked in full."""


def enumerate_best(
    base: StudyBase,
    cat: CatalogSetup,
    verdicts: Any,
    shapes: bool,
    screen: Any,
    design: Design,
    checks: Limits,
    case: SeismicCase | None,
    rank: Rank,
    note: Callable[[str], None],
) -> Choice:
    """Every combination batched, then full checks in that order (bound: exact)."""
    idx, bm = ranked(base, cat.search, verdicts, shapes, screen)
    best: Choice | None = None
    best_rank = -np.inf
    done = 0
    for j in range(len(idx)):
        if best is not None and bound_reached(best_rank, float(bm[j])):
            break
        if done >= FULL_CHECK_MAX:
            note(
                f"warning: --catalog: the best {FULL_CHECK_MAX:,} of "
                f"{len(idx):,} combinations by the batched checks were checked "
                "in full; the choice is the best of those"
            )
            break
        system, loads = candidate_system(base, [], cat, [], idx[j])
        result = full_checks(system, design, checks, case)
        done += 1
        r = rank(result)
        if best is None or r > best_rank:  # ties: the earlier (batched) one
            best_rank = r
            best = Choice([], [int(x) for x in idx[j]], result, system, loads, 0, 0)
    assert best is not None
    best.evaluations = len(idx) + done
    best.full = done
    return best


def needs_search(cat: CatalogSetup, n_free: int) -> bool:
    """The differential evolution (free numbers too, or too many combinations)."""
    return n_free > 0 or cat.search.n_combinations > ENUMERATE_MAX


def rows(
    base: StudyBase,
    cat: CatalogSetup,
    choice: Choice | None,
    names: Sequence[str],
    inp: PlatformInput,
) -> list[dict[str, Any]]:
    """JSON ``catalog``: per group its supports, type, static loads and rating.

    ``choice`` None: the input kept (``type`` null, the file's ratings and
    the input's static loads).
    """
    out = []
    mine = None
    if choice is None:
        mine = static_loads(base, [], np.zeros((1, 0)))[0]
    for g_i, g in enumerate(cat.groups):
        if mine is not None:
            kind = None
            rating = _file_rating(inp, g.supports[0])
            loads: list[float | None] = [
                float(mine[i]) if np.isfinite(mine[i]) else None for i in g.supports
            ]
        else:
            assert choice is not None
            t = cat.catalog.types[choice.idx[g_i]]
            kind = t.name
            rating = {"min": t.rating[0], "max": t.rating[1]}
            loads = [
                float(choice.loads[i]) if np.isfinite(choice.loads[i]) else None
                for i in g.supports
            ]
        out.append(
            {
                "group": g.name,
                "supports": [names[i] for i in g.supports],
                "type": kind,
                "load_n": loads,
                "rating": rating,
            }
        )
    return out


def _file_rating(inp: PlatformInput, i: int) -> dict[str, Any] | None:
    sup = inp.platform.supports
    if not isinstance(sup, list) or sup[i].load_rating is None:
        return None
    r = sup[i].load_rating
    assert r is not None
    return {"min": r.min, "max": r.max}


def written(cat: CatalogSetup, choice: Choice) -> list[list[tuple[Any, Any, Any]]]:
    """Per group, per support: (k, c, rating) as ``rewrite_catalog`` writes them."""
    s = choice.system
    out = []
    for g, t in zip(cat.groups, choice.idx, strict=True):
        kind = cat.catalog.types[t]
        out.append(
            [
                (tuple(kind.k), tuple(float(x) for x in s.c[i]), kind.rating)
                for i in g.supports
            ]
        )
    return out


def placeholder(cat: CatalogSetup) -> list[list[tuple[Any, Any, Any]]]:
    """The first type everywhere: what ``--output`` would write (refused early)."""
    t = cat.catalog.types[0]
    c = t.c or (0.0, 0.0, 0.0)
    return [[(t.k, c, t.rating) for _ in g.supports] for g in cat.groups]
