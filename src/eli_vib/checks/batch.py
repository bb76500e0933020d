"""The frequency and static checks of many designs at once (studies, tuning).

The same verdicts and margins as :mod:`eli_vib.checks.modal` and
:mod:`eli_vib.checks.static`, on arrays: ``passed`` and ``margin`` of shape
(N, n_checks), one column per check instance. The names carry the mode
index only (a mode's label can change from case to case): ``frequency: mode
3``, ``mode: Z``, ``avoid: pump 24.5 Hz, mode 2``, ``separation: modes 1-2``,
``decoupling: mode 4``, ``static: max deflection``, ``tension: support
+a+b``, and first the built-in ``stability: load factor`` (as ``check``:
every case, whatever the limits; it fails an unstable case, one short of
``limits.stability_min_load_factor`` and one without static equilibrium).
Checks of the response (ground, comfort, support force, seismic)
need a full analysis per case: :func:`unsupported` names them, and
:func:`full_checks` runs them for a small study. A platform the batched
kernel cannot evaluate (air springs, stiffness tables) is studied one design
at a time by :func:`evaluate_designs`: the full analysis and every check of
each case, in the same columns.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from eli_vib import DOF_NAMES, STANDARD_GRAVITY
from eli_vib.analysis.modal import TENSION_TOL, ModalResult, analyse
from eli_vib.analysis.study import (
    Chunk,
    Screen,
    StudyResult,
    case_arrays,
    case_system,
    merge,
)
from eli_vib.checks import all_checks, run_checks, unique_names
from eli_vib.checks.common import num
from eli_vib.checks.specs import CheckResult, Limits
from eli_vib.checks.stability import NAME as STABILITY
from eli_vib.design import (
    CaseArrays,
    Damping,
    SeismicCase,
    StudyBase,
    StudyParameter,
    System,
)
from eli_vib.physics.batch import LoadState

LABEL_SHARE = 0.10
"""A DOF with at least this kinetic-energy share is in a mode's label."""


def unsupported(limits: Limits, ratings: bool = False) -> list[str]:
    """The kinds of limits a study cannot evaluate on arrays.

    ``ratings``: the platform's supports have load ratings (checked as
    support loads, static and dynamic).
    """
    out = []
    if limits.ground:
        out.append("response (ground vibration)")
    if limits.human:
        out.append("response (human comfort)")
    if limits.support_force:
        out.append("support_force")
    if limits.seismic is not None:
        out.append("seismic")
    if limits.support_load or ratings:
        out.append("support_load" + ("" if limits.support_load else " (load ratings)"))
    return out


def needs_shapes(limits: Limits) -> bool:
    """Whether the verdicts read mode shapes (labels, decoupling)."""
    labels = any(m.label is not None for m in limits.modes) or any(
        isinstance(r, str) for p in limits.separations for r in p.modes
    )
    return labels or limits.decoupling_min_energy is not None


@dataclass
class _Columns:
    names: list[str]
    passed: list[np.ndarray]
    margin: list[np.ndarray]

    def add(self, name: str, passed: np.ndarray, margin: np.ndarray) -> None:
        self.names.append(name)
        self.passed.append(np.asarray(passed, dtype=bool))
        self.margin.append(np.asarray(margin, dtype=float))


def _lower(value: np.ndarray, limit: float) -> np.ndarray:
    return (value - limit) / limit if limit else np.full_like(value, np.nan)


def _upper(value: np.ndarray, limit: float) -> np.ndarray:
    return (limit - value) / limit if limit else np.full_like(value, np.nan)


def _range(
    f: np.ndarray, lo: float | None, hi: float | None
) -> tuple[np.ndarray, np.ndarray]:
    passed = np.ones(f.shape, dtype=bool)
    margin = np.full(f.shape, np.inf)
    if lo is not None:
        passed &= f >= lo
        margin = np.minimum(margin, _lower(f, lo))
    if hi is not None:
        passed &= f <= hi
        margin = np.minimum(margin, _upper(f, hi))
    return passed, np.where(np.isinf(margin), np.nan, margin)


def energies(mm: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """Kinetic-energy share (N, mode, DOF) of mass-normalised shapes."""
    e = phi * (mm @ phi)  # (N, DOF, mode)
    return np.swapaxes(e, 1, 2)


def select(e: np.ndarray | None, ref: int | str, n: int) -> np.ndarray:
    """Per case: the 0-based mode a reference names, -1 where none or several.

    An index needs no shapes (``e`` may be None). A label matches exactly
    first (its DOFs hold >= 10 % each, largest first in the label's order),
    else the same set of DOFs in any order, as
    :func:`eli_vib.checks.modal.select_mode`; ``e`` is then the energies of
    :func:`energies`.
    """
    if isinstance(ref, int):
        return np.full(n, ref - 1 if ref <= 6 else -1)
    assert e is not None, "a label needs the mode shapes"
    parts = [p.strip() for p in ref.split("+")]
    idx = [DOF_NAMES.index(p) for p in parts if p in DOF_NAMES]
    if len(idx) != len(parts):
        return np.full(n, -1)
    wanted = np.zeros(6, dtype=bool)
    wanted[idx] = True
    member = e >= LABEL_SHARE  # (N, mode, DOF)
    same = np.all(member == wanted, axis=-1)
    ordered = same.copy()
    for a, b in itertools.pairwise(idx):
        ordered &= e[..., a] > e[..., b]
    out = np.full(n, -1)
    for mask in (same, ordered):  # exact wins where it is unique
        unique = mask.sum(axis=1) == 1
        out = np.where(unique, np.argmax(mask, axis=1), out)
        if mask is same:
            out = np.where(~unique, -1, out)
    return out


def make_verdicts(
    limits: Limits, support_names: tuple[str, ...]
) -> Callable[
    [CaseArrays, np.ndarray, np.ndarray | None, np.ndarray, np.ndarray, LoadState],
    tuple[list[str], np.ndarray, np.ndarray],
]:
    """The verdicts of ``limits`` for chunks of cases (see the module doc)."""

    def verdicts(
        arrays: CaseArrays,
        f: np.ndarray,
        phi: np.ndarray | None,
        mm: np.ndarray,
        kk: np.ndarray,
        load: LoadState,
    ) -> tuple[list[str], np.ndarray, np.ndarray]:
        n = f.shape[0]
        cols = _Columns([], [], [])
        rigid = f <= 0.0
        nan = np.full(n, np.nan)
        e = None if phi is None else energies(mm, phi)
        cols.add(STABILITY, *stability(load.load_factor, limits))
        lo, hi = limits.frequency_min_hz, limits.frequency_max_hz
        if lo is not None or hi is not None:
            for j in range(6):
                ok, mg = _range(f[:, j], lo, hi)
                if limits.frequency_allow_free:
                    ok, mg = ok | rigid[:, j], np.where(rigid[:, j], np.nan, mg)
                else:
                    ok, mg = ok & ~rigid[:, j], np.where(rigid[:, j], np.nan, mg)
                cols.add(f"frequency: mode {j + 1}", ok, mg)
        for ml in limits.modes:
            ref = ml.mode if ml.mode is not None else ml.label
            assert ref is not None
            name = (
                f"mode: mode {ml.mode}" if ml.mode is not None else f"mode: {ml.label}"
            )
            sel = select(e, ref, n)
            picked = np.take_along_axis(f, np.maximum(sel, 0)[:, None], 1)[:, 0]
            ok, mg = _range(picked, ml.min_hz, ml.max_hz)
            gone = (sel < 0) | (picked <= 0)
            cols.add(name, ok & ~gone, np.where(gone, np.nan, mg))
        for band in limits.avoid:
            fa, m = band.frequency_hz, band.margin
            for j in range(6):
                d = np.abs(f[:, j] - fa) / fa
                cols.add(
                    f"avoid: {band.name} {num(fa)} Hz, mode {j + 1}",
                    (d >= m) | rigid[:, j],
                    np.where(rigid[:, j], np.nan, _lower(d, m)),
                )
        ratio = limits.separation_min_ratio
        if ratio is not None:
            for j in range(5):
                skip = rigid[:, j]
                with np.errstate(divide="ignore", invalid="ignore"):
                    value = f[:, j + 1] / np.where(skip, 1.0, f[:, j])
                cols.add(
                    f"separation: modes {j + 1}-{j + 2}",
                    (value >= ratio) | skip,
                    np.where(skip, np.nan, _lower(value, ratio)),
                )
        for pair in limits.separations:
            picks = [select(e, ref, n) for ref in pair.modes]
            fa_ = np.take_along_axis(f, np.maximum(picks[0], 0)[:, None], 1)[:, 0]
            fb_ = np.take_along_axis(f, np.maximum(picks[1], 0)[:, None], 1)[:, 0]
            low, high = np.minimum(fa_, fb_), np.maximum(fa_, fb_)
            gone = (picks[0] < 0) | (picks[1] < 0) | (picks[0] == picks[1]) | (low <= 0)
            with np.errstate(divide="ignore", invalid="ignore"):
                value = high / np.where(gone, 1.0, low)
            names = " / ".join(str(r) for r in pair.modes)
            cols.add(
                f"separation: {names}",
                (value >= pair.min_ratio) & ~gone,
                np.where(gone, np.nan, _lower(value, pair.min_ratio)),
            )
        share = limits.decoupling_min_energy
        if share is not None:
            assert e is not None
            top = e.max(axis=2)
            for j in range(6):
                cols.add(
                    f"decoupling: mode {j + 1}",
                    (top[:, j] >= share) | rigid[:, j],
                    np.where(rigid[:, j], np.nan, _lower(top[:, j], share)),
                )
        if limits.max_deflection is not None or limits.no_tension:
            q, ok = load.q, load.equilibrium  # the elastic statics
            # u = X + phi x r at the CM and every support (no G matrices)
            pts = arrays.positions  # (N, n, 3)
            u_sup = q[:, None, :3] + np.cross(q[:, None, 3:], pts)
            if limits.max_deflection is not None:
                lim = limits.max_deflection
                value = np.maximum(
                    np.linalg.norm(q[:, :3], axis=1),
                    np.sqrt(np.einsum("Nni,Nni->Nn", u_sup, u_sup)).max(axis=1),
                )
                cols.add(
                    "static: max deflection",
                    ok & (value <= lim),
                    np.where(ok, _upper(value, lim), np.nan),
                )
            if limits.no_tension:
                weight = arrays.mass * STANDARD_GRAVITY
                reaction = load.reactions[..., 2]  # own z, compression > 0
                for i, s in enumerate(support_names):
                    cols.add(
                        f"tension: support {s}",
                        ok & (reaction[:, i] >= -TENSION_TOL * weight),
                        nan,
                    )
        if not cols.names:
            return [], np.zeros((n, 0), bool), np.zeros((n, 0))
        return cols.names, np.stack(cols.passed, 1), np.stack(cols.margin, 1)

    return verdicts


def stability(factor: np.ndarray, limits: Limits) -> tuple[np.ndarray, np.ndarray]:
    """The built-in stability check on load factors: (passed, margin).

    Stable (above 1) and at ``limits.stability_min_load_factor``; nan (no
    equilibrium: it falls) fails; ``inf`` (it cannot tip) has no margin.
    """
    need = limits.stability_min_load_factor
    with np.errstate(invalid="ignore"):
        passed = (factor > 1.0) & (factor >= need)
        margin = np.where(np.isfinite(factor), _lower(factor, need), np.nan)
    return passed, margin


def static_deflection(
    arrays: CaseArrays, kk: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``K q = -m g e_z`` of every case: q (N, 6) and whether it has an equilibrium.

    The symmetric layout drops by ``m g / (4 kz)`` without turning (the
    closed form). Otherwise as :func:`eli_vib.physics.rigid_body.static_deflection`
    without given free directions: K scaled to a unit diagonal, directions below 1e-9 of
    its largest eigenvalue are free, and a load along one means no
    equilibrium.
    """
    if arrays.symmetric is not None:  # four identical supports: a pure drop
        kz = arrays.symmetric[5]
        q = np.zeros((len(kz), 6))
        with np.errstate(divide="ignore"):
            q[:, 2] = np.where(
                kz > 0, -arrays.mass * STANDARD_GRAVITY / (4.0 * kz), 0.0
            )
        return q, kz > 0
    n = kk.shape[0]
    load = np.zeros((n, 6))
    load[:, 2] = -arrays.mass * STANDARD_GRAVITY
    diag = np.diagonal(kk, axis1=1, axis2=2)
    d = np.sqrt(np.where(diag > 0, diag, 1.0))
    ks = kk / (d[:, :, None] * d[:, None, :])
    w, v = np.linalg.eigh(ks)
    keep = w > 1e-9 * np.maximum(w.max(axis=1, keepdims=True), 0.0)
    fs = load / d
    proj = np.einsum("Nij,Ni->Nj", v, fs)  # components along the eigenvectors
    scale = np.abs(fs).max(axis=1, keepdims=True)
    along_free = np.abs(np.where(keep, 0.0, proj)) > 1e-9 * np.maximum(scale, 1e-300)
    ok = ~along_free.any(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        coef = np.where(keep, proj / np.where(keep, w, 1.0), 0.0)
    q = np.einsum("Nij,Nj->Ni", v, coef) / d
    return q, ok


FULL_CHECK_MAX = 1000
"""Most cases of a study whose response limits are checked case by case."""


def response_only(limits: Limits) -> Limits:
    """The limits a study cannot evaluate on arrays, alone (see :func:`unsupported`)."""
    return Limits(
        ground=limits.ground,
        human=limits.human,
        support_force=limits.support_force,
        seismic=limits.seismic,
        support_load=limits.support_load,
    )


def full_checks(
    systems: list[Any],
    limits: Limits,
    damping: Damping,
    seismic_case: SeismicCase | None,
) -> tuple[list[str], np.ndarray, np.ndarray]:
    """The response limits of a few cases, each with a full analysis.

    ``systems`` holds the System of each case (None for an invalid one);
    returns the check names and (n, n_checks) passed and margin (nan where
    none), as the batched verdicts do. A case unstable under its weight has
    no response: its response checks are not evaluated and count as failed
    (the stability column fails it anyway).
    """
    only = response_only(limits)
    rows = [
        None
        if system is None
        else run_checks(analyse(system, damping), only, seismic_case)
        for system in systems
    ]
    # an unstable case has no response checks (no response): the names come
    # from every case, and its missing ones count as failed
    return _table(rows, [False] * len(rows))


def _table(
    rows: Sequence[Sequence[CheckResult] | None], missing_passes: Sequence[bool]
) -> tuple[list[str], np.ndarray, np.ndarray]:
    """Check results per case as columns: names, (n, n_checks) passed, margin.

    The names are those of every case, in order of first appearance; a row
    None (an invalid case) is all False and nan. A check a case lacks passes
    where ``missing_passes`` says so (it does not apply), else fails.
    """
    names = list(dict.fromkeys(r.name for row in rows if row is not None for r in row))
    column = {name: c for c, name in enumerate(names)}
    passed = np.zeros((len(rows), len(names)), dtype=bool)
    margin = np.full((len(rows), len(names)), np.nan)
    for i, row in enumerate(rows):
        if row is None:
            continue
        passed[i] = missing_passes[i]
        for r in row:
            c = column[r.name]
            passed[i, c] = r.passed
            margin[i, c] = np.nan if r.margin is None else r.margin
    return names, passed, margin


_LABELLED = re.compile(r"\bmode (\d+) \([^()]*\)")
_SELECTED = re.compile(r"^(mode: .*) \(mode \d+\)$")


def study_name(name: str) -> str:
    """A check's name without mode labels, as the batched verdicts name it.

    ``frequency: mode 3 (Z)`` -> ``frequency: mode 3``, ``mode: Z (mode 2)``
    -> ``mode: Z``: a mode's label (and a label's mode) can change from case
    to case, the column must not.
    """
    return _SELECTED.sub(r"\1", _LABELLED.sub(r"mode \1", name))


def design_checks(
    result: ModalResult, limits: Limits, seismic_case: SeismicCase | None
) -> list[CheckResult]:
    """Every check of one design (as ``check``), named as a study's columns."""
    out = all_checks(result, limits, seismic_case)
    return unique_names([replace(r, name=study_name(r.name)) for r in out])


SystemScreen = Callable[[System], str]
"""``system -> why it is no platform`` ("" for a valid case)."""
ANALYSIS_FAILED = 100
"""First code of a case whose analysis refuses it (one per message)."""


def evaluate_designs(
    base: StudyBase,
    params: Sequence[StudyParameter],
    values: np.ndarray,
    limits: Limits | None,
    damping: Damping,
    seismic_case: SeismicCase | None = None,
    *,
    screen: Screen | None = None,
    system_screen: SystemScreen | None = None,
    progress: Callable[[int, int], None] | None = None,
    keep: bool = True,
) -> StudyResult:
    """A study evaluated one design at a time: the full analysis of each case.

    For platforms the batched kernel cannot evaluate (air springs, stiffness
    tables). Each case's System (:func:`~eli_vib.analysis.study.case_system`)
    goes through :func:`~eli_vib.analysis.modal.analyse` and, with limits,
    every check as ``check`` runs it (the built-in stability check first),
    named without mode labels (:func:`study_name`). The result is the
    batched path's :class:`~eli_vib.analysis.study.StudyResult`: frequencies,
    load factors, verdicts and margins. A check a stable case lacks does not
    apply to it (a separation next to a free mode) and passes; an unstable
    case has no response, and its missing response checks fail. A case that
    ``screen``, ``system_screen`` or the analysis refuses (an air spring in
    tension) is invalid, with the reason. A check that cannot be evaluated
    (a mode outside a seismic spectrum table) raises ``ValueError``.
    """
    v = np.asarray(values, dtype=float)
    n = v.shape[0]
    code = np.zeros(n, dtype=np.int32)
    reasons: dict[int, str] = {}
    if screen is not None:
        with np.errstate(all="ignore"):  # extreme values are screened out
            first, reasons = screen(case_arrays(base, params, v))
        code[:] = first
        reasons = dict(reasons)
    codes: dict[str, int] = {}
    freq: list[np.ndarray] = []
    factor: list[float] = []
    rows: list[list[CheckResult]] = []
    applies: list[bool] = []
    for i in range(n):
        if code[i] == 0:
            system = case_system(base, params, v[i])
            why = "" if system_screen is None else system_screen(system)
            result = None
            if not why:
                try:
                    result = analyse(system, damping)
                except ValueError as exc:  # e.g. an air spring in tension
                    why = str(exc)
            if result is None:
                code[i] = codes.setdefault(why, ANALYSIS_FAILED + len(codes))
                reasons[int(code[i])] = why
            else:
                freq.append(result.modes.frequency_hz)
                s = result.stability
                factor.append(np.nan if s is None else float(s.load_factor))
                if limits is not None:
                    rows.append(design_checks(result, limits, seismic_case))
                    applies.append(s is None or bool(s.stable))
        if progress is not None:
            progress(i + 1, n)
    f = np.array(freq).reshape(-1, 6)
    chunk = Chunk(code, reasons, f, np.array(factor, dtype=float))
    if limits is not None:
        names, passed, margin = _table(rows, applies)
        chunk = replace(chunk, names=names, passed=passed, margin=margin)
    return merge(params, v, [0], [chunk], keep=keep, checked=limits is not None)
