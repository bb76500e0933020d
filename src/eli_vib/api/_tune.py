"""``tune``: the values of a platform's numbers that pass with the largest margin."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from eli_vib.analysis.modal import analyse
from eli_vib.analysis.study import StudyResult, case_system
from eli_vib.analysis.tune import INVALID, TuneResult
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
from eli_vib.checks import CheckResult, all_checks
from eli_vib.checks.batch import (
    evaluate_designs,
    make_verdicts,
    needs_shapes,
    unsupported,
)
from eli_vib.checks.specs import Limits
from eli_vib.config.build import PlatformInput, read_platform, to_design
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
from eli_vib.design import Design, SeismicCase, StudyBase, StudyParameter
from eli_vib.errors import UsageError
from eli_vib.report.common import to_json
from eli_vib.report.study import tune_payload, tune_table


@dataclass
class TuneRun:
    """The result of :func:`tune`."""

    inp: PlatformInput
    """The platform file as read."""
    params: list[StudyParameter]
    """The free numbers."""
    chosen: list[float]
    """Their tuned values (six significant digits, as the rewritten file has them)."""
    before: list[CheckResult]
    """Every check of the limits on the design as given."""
    after: list[CheckResult]
    """The same on the tuned design."""
    payload: dict[str, Any]
    """The JSON document (``eli-vib tune --format json``)."""
    inputs: tuple[str | None, ...]
    """The files read (an output must not replace them)."""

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
        return (
            f"no values inside the bounds meet every check; {worst.name} cannot be "
            f"met (best: {worst.detail})"
        )

    def to_json(self) -> str:
        """The JSON document of ``eli-vib tune --format json``."""
        return to_json(self.payload)

    def to_table(self, color: bool | None = None) -> str:
        """The table of the tuned values and the checks before and after."""
        return tune_table(self.payload, self.title, color=color)

    def rewritten(self) -> str:
        """The platform file with only the tuned numbers changed (layout kept)."""
        return rewrite(self.inp, self.params, self.chosen)


def tune(
    source: str | Path | None = None,
    *,
    free: Sequence[str],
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
        ``PATH=LO:HI``: a number of the file to choose inside [LO, HI] [SI].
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
        ``.rewritten()`` (the tuned file's text).
    """
    if not 0 <= seed <= MAX_SEED:
        raise UsageError(f"--seed {seed}: give 0 to {MAX_SEED:,}")
    limits_file = None if limits is None else str(limits)
    inp = read_platform(file_only(source, "tune"), full=True, note=note)
    design = to_design(inp)  # the file as read (standard input once)
    base = study_base(inp)
    why = per_design(base.system)  # then every candidate is analysed on its own
    parsed = [parse_free(inp, text) for text in free]
    params = [p for p, _, _ in parsed]
    check_overlap(params, "--free")
    if rewrite_check:  # refuse an unwritable number before the search
        rewrite(inp, params, [p.base[0] for p in params])
    bounds = [(lo, hi) for _, lo, hi in parsed]
    if limits_file is None and inp.platform.limits is None:
        raise UsageError("no limits to meet: give --limits FILE or a limits: section")
    checks, spectra = read_limits(
        inp, base.system, limits_file, excitations=design.excitations
    )
    inputs = (file_of(source), limits_file, *spectra)
    guard(inputs)
    skipped = [] if why else unsupported(checks, base.system.load_rating is not None)
    if skipped:
        note(
            "warning: the search uses the frequency and static checks; "
            f"{', '.join(skipped)} are checked on the tuned design only"
        )
    case = limits_case(design, checks)
    found = _search(base, params, bounds, checks, design, case, why, seed, progress)
    if found.worst_margin <= -INVALID:
        raise UsageError(
            "no values inside the --free bounds make a platform (a negative "
            "stiffness or mass, an impossible inertia, an air spring in "
            "tension): narrow the bounds"
        )
    # the numbers as the rewritten file has them (six digits): the design
    # checked is then exactly the file written
    chosen = [float(f"{v:.6g}") for v in found.values]
    tuned = case_system(base, params, chosen)
    try:
        # with the built-in stability check, as check runs them
        before = all_checks(analyse(base.system, design.damping), checks, case)
        after = all_checks(analyse(tuned, design.damping), checks, case)
    except ValueError as exc:  # a mode outside a seismic spectrum table
        raise UsageError(str(exc)) from None
    payload = tune_payload(
        params,
        [p.base for p in params],
        chosen,
        bounds,
        before,
        after,
        inp.source,
        found.evaluations,
    )
    return TuneRun(inp, params, chosen, before, after, payload, inputs)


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
            return search(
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
            )
        except ValueError as exc:  # a mode outside a seismic spectrum table
            raise UsageError(str(exc)) from None
