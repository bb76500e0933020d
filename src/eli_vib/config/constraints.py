"""``tune --constraint``: relations between free numbers, as real mount families have.

Three forms, each term a free parameter's path (optionally times a number):

- ``supports[*].stiffness.y<=supports[*].stiffness.x`` (or ``>=``),
- ``stiffness.x/stiffness.z in 0.3:1`` (a ratio inside a range),
- ``supports[0].stiffness.z in 2e5:4e5`` (one term inside a range).

A term names a ``--free`` parameter by its path or by the end of it
(``stiffness.x`` for ``supports[*].stiffness.x`` when only one free path
ends so). A ``[*]`` path holds support by support: ``ky <= kx`` on every
mount. :meth:`Constraint.violation` is 0 where it holds, else how far it
is off relative to the numbers compared (the search ranks a case by it).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from eli_vib.config.build import PlatformInput
from eli_vib.config.study import resolve_path, support_numbers
from eli_vib.design import StudyParameter
from eli_vib.errors import UsageError

_RELATION = re.compile(r"^(?P<lhs>[^<>]+?)\s*(?P<op><=|>=|<|>)\s*(?P<rhs>[^<>]+)$")
_RANGE = re.compile(r"^(?P<expr>.+?)\s+in\s+(?P<lo>[^:\s]+)\s*:\s*(?P<hi>[^:\s]+)$")
_TERM = re.compile(
    r"^(?:(?P<coef>[0-9.eE+-]+)\s*\*\s*)?(?P<path>[A-Za-z_][\w.\[\]*]*)$"
)
HELP = (
    "write A<=B, A>=B, A/B in LO:HI or A in LO:HI, each a --free path "
    "(e.g. supports[*].stiffness.y<=supports[*].stiffness.x)"
)


@dataclass(frozen=True)
class Term:
    """``coef * parameter``: the index of a free parameter and its factor."""

    index: int
    coef: float = 1.0


@dataclass(frozen=True)
class Constraint:
    """One ``--constraint``: ``lhs <= rhs``, or ``lo <= num/den <= hi``."""

    text: str
    num: Term
    den: Term | None = None
    """The ratio's denominator (a range), or None."""
    rhs: Term | None = None
    """The right side of ``<=`` (None for a range)."""
    lo: float = -math.inf
    hi: float = math.inf

    def violation(self, per_support: Sequence[np.ndarray]) -> np.ndarray:
        """(N,) 0 where it holds on every support, else the largest relative miss.

        ``per_support``: each free parameter's numbers, (N, supports) or
        (N, 1) (:func:`support_values`).
        """
        a = self.num.coef * per_support[self.num.index]
        with np.errstate(divide="ignore", invalid="ignore"):
            if self.rhs is not None:  # a <= b
                b = self.rhs.coef * per_support[self.rhs.index]
                scale = np.maximum(np.maximum(np.abs(a), np.abs(b)), 1e-300)
                miss = (a - b) / scale
            else:
                r = (
                    a
                    if self.den is None
                    else a / (self.den.coef * per_support[self.den.index])
                )
                below = (self.lo - r) / max(abs(self.lo), 1e-300)
                above = (r - self.hi) / max(abs(self.hi), 1e-300)
                miss = np.maximum(below, above)
            miss = np.where(np.isnan(miss), np.inf, miss)
        return np.asarray(np.maximum(miss, 0.0).max(axis=1))


def support_values(
    params: Sequence[StudyParameter], values: np.ndarray
) -> list[np.ndarray]:
    """Each one-column parameter's numbers per support in the cases (N, P)."""
    v = np.atleast_2d(np.asarray(values, dtype=float))
    return [support_numbers(p, v[:, j]) for j, p in enumerate(params)]


def input_values(params: Sequence[StudyParameter]) -> list[np.ndarray]:
    """Each parameter's numbers per support in the file as read (one case)."""
    return [np.asarray(p.base, dtype=float)[None, :] for p in params]


def violation(
    constraints: Sequence[Constraint], per_support: Sequence[np.ndarray]
) -> np.ndarray:
    """(N,) the largest relative miss of any constraint (0: all hold)."""
    n = per_support[0].shape[0] if per_support else 0
    out = np.zeros(n)
    for c in constraints:
        out = np.maximum(out, c.violation(per_support))
    return out


def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise UsageError(f"{what}: '{text}' is not a finite number; {HELP}")
    return value


def _term(
    inp: PlatformInput, params: Sequence[StudyParameter], text: str, what: str
) -> Term:
    m = _TERM.match(text.strip())
    if not m:
        raise UsageError(f"{what}: '{text.strip()}' is not a path; {HELP}")
    coef = 1.0 if m.group("coef") is None else _number(m.group("coef"), what)
    path = m.group("path").rstrip("*")  # a factor's path names its numbers
    exact = [i for i, p in enumerate(params) if p.path == path]
    ends = [i for i, p in enumerate(params) if p.path.endswith("." + path)]
    found = exact or ends
    if len(found) == 1:
        return Term(found[0], coef)
    if len(found) > 1:
        which = ", ".join(params[i].path for i in found)
        raise UsageError(f"{what}: {path} could be {which}: give the whole path")
    if not path.startswith(("body.", "supports")):
        raise UsageError(
            f"{what}: no --free path is or ends with {path}; constrain free numbers"
        )
    resolve_path(inp, path, what)  # not a number of the file: its own message
    raise UsageError(f"{what}: {path} is not free: give it --free {path}=LO:HI")


def _supports_match(
    params: Sequence[StudyParameter], terms: Sequence[Term], what: str
) -> None:
    """Refuse terms on different sets of several supports (nothing to pair)."""
    sets = {
        params[t.index].supports for t in terms if len(params[t.index].supports) > 1
    }
    if len(sets) > 1:
        raise UsageError(
            f"{what}: the paths name different supports; pair them one by one"
        )


def parse_constraint(
    inp: PlatformInput, params: Sequence[StudyParameter], text: str
) -> Constraint:
    """One ``--constraint`` against the free parameters (one-line errors)."""
    what = f"--constraint {text}"
    spec = text.strip()
    rng = _RANGE.match(spec)
    if rng:
        lo, hi = _number(rng.group("lo"), what), _number(rng.group("hi"), what)
        if not lo < hi:
            raise UsageError(f"{what}: LO must be below HI (got {lo:g}, {hi:g})")
        parts = rng.group("expr").split("/")
        if len(parts) > 2:
            raise UsageError(f"{what}: one ratio A/B at most; {HELP}")
        terms = [_term(inp, params, t, what) for t in parts]
        _supports_match(params, terms, what)
        den = terms[1] if len(terms) == 2 else None
        return Constraint(spec, terms[0], den=den, lo=lo, hi=hi)
    rel = _RELATION.match(spec)
    if not rel:
        raise UsageError(f"{what}: {HELP}")
    lhs = _term(inp, params, rel.group("lhs"), what)
    rhs = _term(inp, params, rel.group("rhs"), what)
    _supports_match(params, [lhs, rhs], what)
    if lhs.index == rhs.index:
        raise UsageError(f"{what}: both sides are the same parameter")
    if rel.group("op") in (">=", ">"):
        lhs, rhs = rhs, lhs
    return Constraint(spec, lhs, rhs=rhs)


def parse_constraints(
    inp: PlatformInput, params: Sequence[StudyParameter], texts: Sequence[str]
) -> list[Constraint]:
    """Every ``--constraint``."""
    return [parse_constraint(inp, params, t) for t in texts]
