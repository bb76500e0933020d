"""Discrete mount choices for ``tune --catalog``: one catalog type per support group.

A candidate is one type index per group. Its stiffness goes into the
batched kernel as three parameters per group (own x, y, z of the group's
supports); its load rating is checked against the supports' static loads
along their own z (the batched statics, :func:`static_loads`), as
``checks.support_load`` checks a ``load_rating``: ``(max - W) / max`` and
``(W - min) / min`` (a failed ``min`` of 0, tension, has no margin:
``-PENALTY``). :meth:`CatalogSearch.margins` is then the worst of those and the
kernel's margins; :func:`ranked` orders every combination (few: all of them
in one batched call) by it. The kernel's checks are a subset of ``check``'s
and its static loads those of the static case only, so a candidate's full
worst margin is never above its batched one: the api checks candidates
fully in this order and stops once the best full margin reaches the next
batched one (exact, usually after a few).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis.study import Screen, Verdicts, case_arrays
from eli_vib.analysis.tune import PENALTY, worst_margins
from eli_vib.design import StudyBase, StudyParameter
from eli_vib.physics.batch import stacked_load, stacked_system

ENUMERATE_MAX = 65_536
"""Most combinations (types ** groups) evaluated all at once (one chunk of
the kernel); more: the search. All 32,768 of 8 types on the five mounts of
``configs/machine-on-mounts.yaml`` take 1.9 s, the search of them 6.4 s."""


@dataclass(frozen=True)
class CatalogSearch:
    """The catalog as arrays and the groups it is applied to.

    ``k`` (T, 3) each type's stiffness along own x, y, z [N/m]; ``rating``
    (T, 2) its (min, max) rated load [N]; ``groups`` the supports of each
    group; ``params`` three per group (as ``config.catalog.group_parameters``).
    """

    k: np.ndarray
    rating: np.ndarray
    groups: tuple[tuple[int, ...], ...]
    params: tuple[StudyParameter, ...]

    @property
    def n_types(self) -> int:
        """Types in the catalog."""
        return int(self.k.shape[0])

    @property
    def n_combinations(self) -> int:
        """Types ** groups."""
        return self.n_types ** len(self.groups)

    def margins(
        self,
        base: StudyBase,
        params: Sequence[StudyParameter],
        free: np.ndarray,
        idx: np.ndarray,
        verdicts: Verdicts,
        needs_shapes: bool,
        screen: Screen | None,
    ) -> np.ndarray:
        """(N,) the worst margin of each candidate: the kernel's and the ratings'.

        ``free`` (N, P) the free parameters' values (P may be 0), ``idx``
        (N, G) the type of each group.
        """
        allp = [*params, *self.params]
        values = np.concatenate([free, self.values(idx)], axis=1)
        w = worst_margins(base, allp, values, verdicts, needs_shapes, screen)
        r = rating_margins(self, idx, static_loads(base, allp, values))
        return np.minimum(w, r)

    def values(self, idx: np.ndarray) -> np.ndarray:
        """(N, 3 G) the parameters' values of type indices ``idx`` (N, G)."""
        i = np.asarray(idx, dtype=int)
        return self.k[i].reshape(i.shape[0], -1)


def combinations(n_types: int, n_groups: int) -> np.ndarray:
    """(T ** G, G) every choice of a type per group, the last group fastest."""
    return np.array(
        list(itertools.product(range(n_types), repeat=n_groups)), dtype=int
    ).reshape(-1, n_groups)


def static_loads(
    base: StudyBase, params: Sequence[StudyParameter], values: np.ndarray
) -> np.ndarray:
    """(N, n) each support's static load along own z [N] (compression > 0).

    The batched elastic statics of every case (nan without equilibrium);
    the symmetric layout's four supports carry ``m g / 4`` each.
    """
    with np.errstate(all="ignore"):
        a = case_arrays(base, params, np.asarray(values, dtype=float))
        if a.symmetric is not None:
            w = a.mass * STANDARD_GRAVITY / 4.0
            return np.where(a.symmetric[5][:, None] > 0, w[:, None], np.nan) * np.ones(
                (1, 4)
            )
        stack = stacked_system(a.mass, a.inertia, a.positions, a.rotations, a.k, a.kr)
        load = stacked_load(a.mass, stack)
    z = load.reactions[..., 2]
    return np.where(load.equilibrium[:, None], z, np.nan)


def rating_margins(
    search: CatalogSearch, idx: np.ndarray, loads: np.ndarray
) -> np.ndarray:
    """(N,) the worst margin of every grouped support's load against its type's rating.

    ``(max - W) / max`` and ``(W - min) / min``; below a ``min`` of 0 (or
    without equilibrium) ``-PENALTY``; ``inf`` when every rating holds with
    no margin to give (none).
    """
    i = np.asarray(idx, dtype=int)
    worst = np.full(i.shape[0], np.inf)
    for g, sup in enumerate(search.groups):
        lo = search.rating[i[:, g], 0][:, None]
        hi = search.rating[i[:, g], 1][:, None]
        w = loads[:, list(sup)]
        with np.errstate(divide="ignore", invalid="ignore"):
            upper = np.where(hi > 0, (hi - w) / hi, np.inf)
            lower = np.where(lo > 0, (w - lo) / lo, np.where(w >= lo, np.inf, -PENALTY))
        m = np.minimum(upper, lower)
        m = np.where(np.isnan(m), -PENALTY, m)
        worst = np.minimum(worst, m.min(axis=1))
    return worst


def ranked(
    base: StudyBase,
    search: CatalogSearch,
    verdicts: Verdicts,
    needs_shapes: bool,
    screen: Screen | None,
) -> tuple[np.ndarray, np.ndarray]:
    """Every combination, best batched margin first: (idx (N, G), margins (N,)).

    One batched call for all of them (ties: the earlier combination first).
    """
    idx = combinations(search.n_types, len(search.groups))
    m = search.margins(
        base, [], np.zeros((len(idx), 0)), idx, verdicts, needs_shapes, screen
    )
    order = np.argsort(-m, kind="stable")
    return idx[order], m[order]


def bound_reached(best_full: float, next_batched: float, tol: float = 1e-9) -> bool:
    """No later candidate can beat ``best_full``: its batched margin is an upper bound.

    ``tol`` absorbs the round-off between the batched and the single-design
    margins (about 1e-12).
    """
    return math.isfinite(best_full) and best_full >= next_batched - tol
