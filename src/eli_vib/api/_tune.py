"""``tune``: the values of a platform's numbers that pass with the largest margin."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from eli_vib.analysis.modal import analyse
from eli_vib.analysis.study import StudyResult, case_system, column_names, is_scaled
from eli_vib.analysis.tune import (
    INVALID,
    PENALTY,
    TuneResult,
    Violation,
    at_bounds,
)
from eli_vib.analysis.tune import tune as search
from eli_vib.api._common import (
    Guard,
    Note,
    file_of,
    file_only,
    no_guard,
    progress_bar,
    warn,
)
from eli_vib.api._study import MAX_SEED
from eli_vib.api._tune_catalog import (
    CatalogSetup,
    Choice,
    candidate_system,
    enumerate_best,
    full_checks,
    needs_search,
    placeholder,
    rows,
    setup,
    written,
)
from eli_vib.checks import CheckResult, all_checks
from eli_vib.checks.batch import (
    evaluate_designs,
    make_verdicts,
    needs_shapes,
    unsupported,
)
from eli_vib.checks.specs import Limits
from eli_vib.checks.stability import NAME as STABILITY
from eli_vib.config.build import PlatformInput, read_platform, to_design
from eli_vib.config.catalog import rewrite_catalog
from eli_vib.config.constraints import (
    Constraint,
    input_values,
    parse_constraints,
    support_values,
    violation,
)
from eli_vib.config.limits import read_limits
from eli_vib.config.seismic import limits_case
from eli_vib.config.study import (
    check_overlap,
    parse_free,
    per_design,
    rewrite,
    screen,
    screen_system,
    study_base,
)
from eli_vib.design import Design, SeismicCase, StudyBase, StudyParameter, System
from eli_vib.errors import UsageError
from eli_vib.report.common import to_json
from eli_vib.report.study import tune_payload, tune_table

BETTER = 1e-6
"""How much larger (absolute, as a fraction) the tuned worst margin must be
than the input's for the tuned design to replace it; else the input is
kept: a change of no use is no change."""


@dataclass
class TuneRun:
    """The result of :func:`tune`."""

    inp: PlatformInput
    """The platform file as read."""
    params: list[StudyParameter]
    """The free numbers."""
    chosen: list[Any]
    """Their values in the result (six significant digits, as the rewritten
    file has them; a factor for a ``PATH*``): the tuned ones, or the input's
    when it is kept (a list where a ``[*]`` path differs support to support)."""
    before: list[CheckResult]
    """Every check of the limits on the design as given."""
    after: list[CheckResult]
    """The same on the result (the input's own when it is kept)."""
    payload: dict[str, Any]
    """The JSON document (``eli-vib tune --format json``)."""
    inputs: tuple[str | None, ...]
    """The files read (an output must not replace them)."""
    kept: bool = False
    """Nothing inside the bounds did better: the result is the input design."""
    found: list[float] | None = None
    """The best values the search found (shown when the input is kept)."""
    warnings: list[str] | None = None
    """The warning lines given to ``note`` (a value at a bound)."""
    catalog: CatalogSetup | None = None
    """``--catalog``: the catalog read and its support groups."""
    choice: Choice | None = None
    """The catalog choice of the result (None: none, or the input kept)."""

    @property
    def passed(self) -> bool:
        """Every check passes on the tuned design."""
        return bool(self.payload["passed"])

    @property
    def title(self) -> str:
        """The platform's name, else the file's stem."""
        return self.inp.platform.name or Path(self.inp.source).stem

    @property
    def verdict(self) -> str:
        """Why no values pass (empty when they do)."""
        failing = [c for c in self.after if not c.passed]
        if not failing:
            return ""
        worst = min(failing, key=lambda c: -1e300 if c.margin is None else c.margin)
        what = "values inside the bounds"
        if self.catalog is not None:
            what = "catalog types" + (
                " and values inside the bounds" * bool(self.params)
            )
        if self.kept:
            best = self.payload["best_found"]["worst_margin"]
            shown = "—" if best is None else f"{100 * best:+.2f} %"
            return (
                f"no {what} do better than the input, which "
                f"fails: {worst.name} cannot be met (input: {worst.detail}; the "
                f"best found: worst margin {shown}); the input design is kept"
            )
        return (
            f"no {what} meet every check; {worst.name} cannot be "
            f"met (best: {worst.detail})"
        )

    def to_json(self) -> str:
        """The JSON document of ``eli-vib tune --format json``."""
        return to_json(self.payload)

    def to_table(self, color: bool | None = None) -> str:
        """The table of the tuned values and the checks before and after."""
        return tune_table(self.payload, self.title, color=color)

    def rewritten(self) -> str:
        """The platform file with only the tuned numbers changed (layout kept).

        The input's own text when it is kept.
        """
        if self.kept:
            return self.inp.doc.text
        text = rewrite(self.inp, self.params, self.chosen)
        if self.catalog is not None and self.choice is not None:
            text = rewrite_catalog(
                text,
                self.inp.source,
                self.catalog.groups,
                written(self.catalog, self.choice),
            )
        return text


def tune(
    source: str | Path | None = None,
    *,
    free: Sequence[str] = (),
    catalog: str | Path | None = None,
    groups: Sequence[str] = (),
    constraints: Sequence[str] = (),
    limits: str | Path | None = None,
    seed: int = 0,
    rewrite_check: bool = False,
    progress: bool = False,
    guard: Guard = no_guard,
    note: Note = warn,
) -> TuneRun:
    """Differential evolution of the worst margin over bounds (``eli-vib tune``).

    Parameters
    ----------
    source : str, pathlib.Path or None
        The platform file.
    free : sequence of str
        ``PATH=LO:HI``: a number of the file to choose inside [LO, HI] [SI];
        ``PATH*=LO:HI``: a factor in [LO, HI] on every number the path names
        (``supports[*].stiffness.z*=0.5:2``: the mounts' differences kept).
    catalog : str or pathlib.Path, optional
        Mount types (``config.catalog``): one per support group, its load
        rating checked at the static loads; alone or with ``free``.
    groups : sequence of str
        ``GLOB[,GLOB]`` of support names per group (default: alike supports).
    constraints : sequence of str
        Relations the result keeps between free numbers:
        ``supports[*].stiffness.y<=supports[*].stiffness.x`` (support by
        support), ``stiffness.x/stiffness.z in 0.3:1``, ``PATH in LO:HI``.
    limits : str or pathlib.Path, optional
        The limits to meet (default the platform's ``limits:``).
    seed : int
        Seed of the search, 0 to 2**32 - 1 (reproducible).
    rewrite_check : bool
        Refuse before the search a number that the rewritten file could not hold.
    progress : bool
        Show a progress bar on stderr when the search turns out long.
    guard : callable
        Called with the input files before the search.
    note : callable
        Receives each warning line.

    Returns
    -------
    TuneRun
        ``.passed``, ``.chosen``, the checks ``.before`` and ``.after``,
        ``.kept`` (nothing did better than the input: it is the result),
        ``.rewritten()`` (the tuned file's text).

    The design as given is always a candidate (when it keeps the
    constraints): the result is never worse than it.
    """
    _refuse_nothing(free, catalog, groups, seed)
    limits_file = None if limits is None else str(limits)
    inp = read_platform(file_only(source, "tune"), full=True, note=note)
    design = to_design(inp)  # the file as read (standard input once)
    base = study_base(inp)
    why = per_design(base.system)  # then every candidate is analysed on its own
    parsed = [parse_free(inp, text) for text in free]
    params = [p for p, _, _ in parsed]
    check_overlap(params, "--free")
    rules = parse_constraints(inp, params, constraints)
    if rewrite_check:  # refuse an unwritable number before the search
        rewrite(inp, params, [p.base[0] for p in params])
    bounds = [(lo, hi) for _, lo, hi in parsed]
    if limits_file is None and inp.platform.limits is None:
        raise UsageError("no limits to meet: give --limits FILE or a limits: section")
    checks, spectra = read_limits(
        inp, base.system, limits_file, excitations=design.excitations
    )
    cat = _catalog(inp, catalog, groups, why, params, rewrite_check)
    inputs = (file_of(source), limits_file, *spectra)
    inputs += () if catalog is None else (str(catalog),)
    guard(inputs)
    if cat is None or needs_search(cat, len(params)):
        _note_skipped(checks, base.system, why, note)
    case = limits_case(design, checks)
    if cat is not None:
        args = (inp, design, base, params, bounds, rules, checks, case, inputs, cat)
        return _with_catalog(*args, seed, progress, note)
    miss = _miss(params, rules)
    start = _start(params)
    found = _search(
        base, params, bounds, checks, design, case, why, seed, progress, miss, start
    )
    # the numbers as the rewritten file has them (six digits): the design
    # checked is then exactly the file written
    values = [float(f"{v:.6g}") for v in found.values]
    _refuse_off_constraints(rules, params, values)
    before, best = _both(base, params, values, checks, design, case)
    kept, chosen, after, lines = _keep_or_take(
        rules, params, values, bounds, before, best, note
    )
    for line in lines:
        note(line)
    payload = tune_payload(
        params,
        [p.base for p in params],
        chosen,
        bounds,
        before,
        after,
        inp.source,
        found.evaluations,
        kept=kept,
        improved=rank(after) > rank(before) + BETTER,
        found=values,
        found_checks=best,
        constraints=[c.text for c in rules],
        warnings=lines,
    )
    return TuneRun(
        inp, params, chosen, before, after, payload, inputs, kept, values, lines
    )


def _note_skipped(checks: Limits, system: System, why: str, note: Note) -> None:
    """Warn of the limits the search does not evaluate (checked on the result)."""
    skipped = [] if why else unsupported(checks, system.load_rating is not None)
    if skipped:
        note(
            "warning: the search uses the frequency and static checks; "
            f"{', '.join(skipped)} are checked on the tuned design only"
        )


def _refuse_nothing(
    free: Sequence[str], catalog: str | Path | None, groups: Sequence[str], seed: int
) -> None:
    """Nothing to tune, --group without --catalog, a bad seed: one line, exit 2."""
    if not 0 <= seed <= MAX_SEED:
        raise UsageError(f"--seed {seed}: give 0 to {MAX_SEED:,}")
    if not free and catalog is None:
        raise UsageError("nothing to tune: give --free PATH=LO:HI or --catalog FILE")
    if groups and catalog is None:
        raise UsageError("--group chooses catalog types: give --catalog FILE")


def _catalog(
    inp: PlatformInput,
    catalog: str | Path | None,
    groups: Sequence[str],
    why: str,
    params: list[StudyParameter],
    rewrite_check: bool,
) -> CatalogSetup | None:
    """The catalog and its groups (None without --catalog), checked early."""
    if catalog is None:
        return None
    cat = setup(inp, str(catalog), groups, why)
    check_overlap([*params, *cat.params], "--free")
    if rewrite_check:  # refuse an unwritable support before the search
        rewrite_catalog(inp.doc.text, inp.source, cat.groups, placeholder(cat))
    return cat


def _both(
    base: StudyBase,
    params: list[StudyParameter],
    values: list[float],
    checks: Limits,
    design: Design,
    case: SeismicCase | None,
) -> tuple[list[CheckResult], list[CheckResult]]:
    """Every check on the design as given and on the values found.

    With the built-in stability check, as ``check`` runs them.
    """
    tuned = case_system(base, params, values)
    try:
        before = all_checks(analyse(base.system, design.damping), checks, case)
        best = all_checks(analyse(tuned, design.damping), checks, case)
    except ValueError as exc:  # a mode outside a seismic spectrum table
        raise UsageError(str(exc)) from None
    return before, best


def rank(checks: Sequence[CheckResult]) -> float:
    """The worst margin of a design's checks as the search ranks designs.

    A failed check without a margin (a free mode, tension) counts
    ``-PENALTY``; short of the stability margin ``-PENALTY`` plus that
    margin (``analysis.tune.margins_of`` on one design); no margins: 0.
    """
    worst = math.inf
    for c in checks:
        if c.name == STABILITY and not c.passed:
            m = -PENALTY + min(-1.0 if c.margin is None else c.margin, 0.0)
        elif c.margin is None:
            m = math.inf if c.passed else -PENALTY
        else:
            m = c.margin
        worst = min(worst, m)
    return 0.0 if math.isinf(worst) else worst


def _input_values(params: Sequence[StudyParameter]) -> list[Any]:
    """The free numbers as the file has them (a factor: 1)."""
    out: list[Any] = []
    for p in params:
        if is_scaled(p):
            out.append(1.0)
        else:
            out.append(p.base[0] if len(set(p.base)) == 1 else list(p.base))
    return out


def _start(params: Sequence[StudyParameter]) -> Any:
    """The input design as a point of the search (None: a [*] path differs)."""
    values = _input_values(params)
    if any(isinstance(v, list) for v in values):
        return None
    return np.array(values, dtype=float)


def _miss(params: list[StudyParameter], rules: list[Constraint]) -> Violation | None:
    """The constraints' miss of each case of the search, or None."""
    if not rules:
        return None

    def miss(cases: Any) -> Any:
        return violation(rules, support_values(params, cases))

    return miss


def _keep_or_take(
    rules: list[Constraint],
    params: Sequence[StudyParameter],
    values: Sequence[Any],
    bounds: Any,
    before: list[CheckResult],
    best: list[CheckResult],
    note: Note,
) -> tuple[bool, list[Any], list[CheckResult], list[str]]:
    """The input kept unless the best found is better (and the input admissible).

    Returns ``kept``, the values chosen, their checks and the bound warnings
    of the values taken (none when the input is kept).
    """
    kept = _admissible(rules, params, note) and rank(best) <= rank(before) + BETTER
    if kept:
        return True, _input_values(params), before, []
    return False, list(values), best, _bound_warnings(params, values, bounds)


def _admissible(
    rules: Sequence[Constraint], params: Sequence[StudyParameter], note: Note
) -> bool:
    """The input design keeps the constraints (else it is no candidate: noted)."""
    if not rules:
        return True
    off = [c.text for c in rules if c.violation(input_values(params))[0] > 0]
    if off:
        note(
            f"warning: the input design breaks --constraint {off[0]}: it is not a "
            "candidate, the result may be worse than it"
        )
    return not off


def _refuse_off_constraints(
    rules: Sequence[Constraint], params: Sequence[StudyParameter], values: list[float]
) -> None:
    """No values inside the bounds keep the constraints: one line, exit 2."""
    if not rules:
        return
    per_support = support_values(params, np.array([values]))
    off = [c.text for c in rules if c.violation(per_support)[0] > 0]
    if off:
        raise UsageError(
            f"--constraint {off[0]}: no values inside the --free bounds keep it "
            "(with the other constraints): widen the bounds or drop it"
        )


def _bound_warnings(
    params: Sequence[StudyParameter],
    values: Sequence[float],
    bounds: Sequence[tuple[float, float]],
) -> list[str]:
    """A warning line for each tuned value at (within 1e-3 of the span of) a bound."""
    names = column_names(params)
    out = []
    for i, side in at_bounds(values, bounds):
        lo, hi = bounds[i]
        edge = hi if side == "upper" else lo
        out.append(
            f"warning: {names[i]} = {values[i]:.6g} is at the {side} bound "
            f"({edge:g}) of --free {names[i]}={lo:g}:{hi:g}: the best may lie "
            "beyond it; widen it"
        )
    return out


def _search(
    base: StudyBase,
    params: list[StudyParameter],
    bounds: list[tuple[float, float]],
    checks: Limits,
    design: Design,
    case: SeismicCase | None,
    why: str,
    seed: int,
    progress: bool,
    miss: Violation | None = None,
    start: Any = None,
) -> TuneResult:
    """The search: the batched kernel, or (``why``) each candidate on its own."""

    def each_design(values: Any) -> StudyResult:
        """The candidates by the full analysis and every check (air, tables)."""
        return evaluate_designs(
            base,
            params,
            values,
            checks,
            design.damping,
            case,
            screen=screen,
            system_screen=screen_system,
        )

    with progress_bar("tuning (generations)", progress) as bar:
        try:
            found = search(
                base,
                params,
                bounds,
                None if why else make_verdicts(checks, base.system.support_names),
                needs_shapes=needs_shapes(checks),
                screen=screen,
                seed=seed,
                progress=bar,
                digits=6,  # as the rewritten file has them
                evaluator=each_design if why else None,
                violation=miss,
                start=start,
            )
        except ValueError as exc:  # a mode outside a seismic spectrum table
            raise UsageError(str(exc)) from None
    if found.worst_margin <= -INVALID:
        raise UsageError(
            "no values inside the --free bounds make a platform (a negative "
            "stiffness or mass, an impossible inertia, an air spring in "
            "tension): narrow the bounds"
        )
    return found


def _with_catalog(
    inp: PlatformInput,
    design: Design,
    base: StudyBase,
    params: list[StudyParameter],
    bounds: list[tuple[float, float]],
    rules: list[Constraint],
    checks: Limits,
    case: SeismicCase | None,
    inputs: tuple[str | None, ...],
    cat: CatalogSetup,
    seed: int,
    progress: bool,
    note: Note,
) -> TuneRun:
    """``tune --catalog``: a type per group (and the free numbers, if any)."""
    verdicts = make_verdicts(checks, base.system.support_names)
    shapes = needs_shapes(checks)
    if not needs_search(cat, len(params)):
        choice = enumerate_best(
            base, cat, verdicts, shapes, screen, design, checks, case, rank, note
        )
    else:
        with progress_bar("tuning (generations)", progress) as bar:
            try:
                found = search(
                    base,
                    params,
                    bounds,
                    verdicts,
                    needs_shapes=shapes,
                    screen=screen,
                    seed=seed,
                    progress=bar,
                    digits=6,
                    violation=_miss(params, rules),
                    catalog=cat.search,
                )
            except ValueError as exc:  # a mode outside a seismic spectrum table
                raise UsageError(str(exc)) from None
        n = len(params)
        free = [float(f"{v:.6g}") for v in found.values[:n]]
        idx = [int(v) for v in found.values[n:]]
        _refuse_off_constraints(rules, params, free)
        system, loads = candidate_system(base, params, cat, free, idx)
        result = full_checks(system, design, checks, case)
        choice = Choice(free, idx, result, system, loads, found.evaluations, 1)
    before = full_checks(base.system, design, checks, case)
    best = choice.checks
    kept, chosen, after, lines = _keep_or_take(
        rules, params, choice.free, bounds, before, best, note
    )
    if not kept and base.system.symmetric is not None:
        lines.append(
            "warning: the symmetric layout has no load_rating: a file written "
            "(--output) has the types' stiffness and damping, not their rating"
        )
    for line in lines:
        note(line)
    payload = tune_payload(
        params,
        [p.base for p in params],
        chosen,
        bounds,
        before,
        after,
        inp.source,
        choice.evaluations,
        kept=kept,
        improved=rank(after) > rank(before) + BETTER,
        found=choice.free,
        found_checks=best,
        constraints=[c.text for c in rules],
        warnings=lines,
        catalog=rows(
            base, cat, None if kept else choice, base.system.support_names, inp
        ),
        catalog_found=rows(base, cat, choice, base.system.support_names, inp),
        catalog_file=cat.catalog.source,
    )
    return TuneRun(
        inp,
        params,
        chosen,
        before,
        after,
        payload,
        inputs,
        kept,
        choice.free,
        lines,
        cat,
        None if kept else choice,
    )
