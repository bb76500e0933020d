"""Frequency checks: band, modes, avoided frequencies, separation, decoupling."""

from __future__ import annotations

import itertools
import math

import numpy as np

from eli_vib import DOF_NAMES
from eli_vib.analysis.modal import ModalResult
from eli_vib.checks.common import (
    elastic,
    lower_margin,
    mode_name,
    num,
    pct,
    unstable,
    upper_margin,
)
from eli_vib.checks.specs import CheckResult, Limits, ModeLimit


def _range_check(
    name: str,
    kind: str,
    subject: str,
    value: float,
    lo: float | None,
    hi: float | None,
) -> CheckResult:
    """Compare a frequency with a lower and/or upper bound [Hz].

    With both bounds set, the reported limit is the one with the smaller
    margin (the binding one).
    """
    # (margin, limit, lower?) per bound; a bound without a margin (limit 0)
    # is reported only when it is the only one.
    bounds: list[tuple[float, float, bool]] = []
    parts = []
    if lo is not None:
        m = lower_margin(value, lo)
        bounds.append((math.inf if m is None else m, lo, True))
        parts.append(
            f"{'above' if value >= lo else 'below'} the {num(lo, value)} Hz minimum"
        )
    if hi is not None:
        m = upper_margin(value, hi)
        bounds.append((math.inf if m is None else m, hi, False))
        parts.append(
            f"{'below' if value <= hi else 'above'} the {num(hi, value)} Hz maximum"
        )
    passed = (lo is None or value >= lo) and (hi is None or value <= hi)
    margin, limit, _ = min(bounds, key=lambda b: b[0])
    detail = f"{subject} at {num(value, lo, hi)} Hz is {' and '.join(parts)}"
    margin_out = None if margin == math.inf else margin
    return CheckResult(name, passed, value, limit, margin_out, detail, kind)


def frequency_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """Every non-rigid mode inside the ``frequency_hz`` band."""
    lo, hi = limits.frequency_min_hz, limits.frequency_max_hz
    if lo is None and hi is None:
        return []
    f = result.modes.frequency_hz
    out = []
    if not limits.frequency_allow_free:
        for j in np.flatnonzero(result.modes.rigid):
            name = mode_name(result, int(j))
            out.append(
                CheckResult(
                    f"frequency: {name}",
                    False,
                    0.0,
                    lo if lo is not None else hi,
                    None,
                    f"free in {result.modes.labels[j]}: {name} is a 0 Hz rigid-body "
                    "mode, the supports do not restrain it (allow_free: true "
                    "accepts it)",
                    "frequency",
                )
            )
    for i in unstable(result):
        name = mode_name(result, i)
        out.append(
            CheckResult(
                f"frequency: {name}",
                False,
                0.0,
                lo if lo is not None else hi,
                None,
                f"{name} is unstable: the weight tips it over, it has no "
                "natural frequency (see the stability check)",
                "frequency",
            )
        )
    out += [
        _range_check(
            f"frequency: {mode_name(result, j)}",
            "frequency",
            mode_name(result, j),
            float(f[j]),
            lo,
            hi,
        )
        for j in elastic(result)
    ]
    return out


def select_mode(result: ModalResult, ref: int | str) -> tuple[int | None, str]:
    """A mode by 1-based index or by label: its 0-based index, or None and why.

    A label matches exactly first, else the same set of DOF in any order
    (``X+phi_y`` is ``phi_y+X``: labels order DOFs by energy, which can swap
    as a design changes slightly).
    """
    labels = result.modes.labels
    n = len(labels)
    if isinstance(ref, int):
        if ref > n:
            return None, f"mode {ref} does not exist: the platform has {n} modes"
        return ref - 1, ""
    exact = [j for j, lab in enumerate(labels) if lab == ref]
    wanted = {part.strip() for part in ref.split("+")}
    same_set = [j for j, lab in enumerate(labels) if set(lab.split("+")) == wanted]
    found = exact or same_set
    if len(found) == 1:
        return found[0], ""
    known = ", ".join(f"{j + 1} ({lab})" for j, lab in enumerate(labels))
    if not found:
        return None, f"no mode is labelled '{ref}' (modes: {known})"
    listing = ", ".join(str(j + 1) for j in found)
    return None, f"label '{ref}' matches modes {listing}: select the mode by index"


def _select_mode(result: ModalResult, ml: ModeLimit) -> tuple[int | None, str]:
    """Resolve a ModeLimit to a 0-based mode index, or None and why not."""
    ref = ml.mode if ml.mode is not None else ml.label
    assert ref is not None
    return select_mode(result, ref)


def mode_problems(result: ModalResult, limits: Limits) -> list[str]:
    """Mode limits that name no mode of this design: input mistakes, not verdicts.

    Returns one message per problem, prefixed with where the limit was
    written.
    """
    out = []
    for ml in limits.modes:
        j, why = _select_mode(result, ml)
        if j is None:
            out.append(f"{ml.origin}: {why}" if ml.origin else why)
    for pair in limits.separations:
        for ref in pair.modes:
            j, why = select_mode(result, ref)
            if j is None:
                out.append(f"{pair.origin}: {why}" if pair.origin else why)
    return out


def mode_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """Each selected mode inside its own band."""
    out = []
    f = result.modes.frequency_hz
    for ml in limits.modes:
        j, why = _select_mode(result, ml)
        if ml.mode is not None:
            name = f"mode: mode {ml.mode}"
            if j is not None:
                name += f" ({result.modes.labels[j]})"
        else:
            name = f"mode: {ml.label}"
            if j is not None:
                name += f" (mode {j + 1})"
        if j is None:
            out.append(CheckResult(name, False, None, None, None, why, "mode"))
            continue
        if result.modes.rigid[j]:
            limit = ml.min_hz if ml.min_hz is not None else ml.max_hz
            out.append(
                CheckResult(
                    name,
                    False,
                    0.0,
                    limit,
                    None,
                    f"{mode_name(result, j)} is a free (rigid-body) mode at 0 Hz: "
                    "the supports do not restrain it",
                    "mode",
                )
            )
            continue
        out.append(
            _range_check(
                name, "mode", mode_name(result, j), float(f[j]), ml.min_hz, ml.max_hz
            )
        )
    return out


def avoid_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """No non-rigid mode inside the band around an excitation frequency."""
    out = []
    f = result.modes.frequency_hz
    for band in limits.avoid:
        fa, m = band.frequency_hz, band.margin
        for j in elastic(result):
            distance = abs(float(f[j]) - fa) / fa
            passed = distance >= m
            where = "outside" if passed else "inside"
            detail = (
                f"{mode_name(result, j)} at {num(float(f[j]))} Hz is "
                f"{pct(distance)} from {band.name} {num(fa)} Hz, {where} the "
                f"±{pct(m)} band"
            )
            out.append(
                CheckResult(
                    f"avoid: {band.name} {num(fa)} Hz, {mode_name(result, j)}",
                    passed,
                    distance,
                    m,
                    lower_margin(distance, m),
                    detail,
                    "avoid",
                )
            )
    return out


def separation_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """Consecutive non-rigid modes at least ``min_ratio`` apart."""
    ratio = limits.separation_min_ratio
    out = _pair_separation_checks(result, limits)
    if ratio is None:
        return out
    f = result.modes.frequency_hz
    el = elastic(result)
    for i, j in itertools.pairwise(el):
        value = float(f[j] / f[i])
        passed = value >= ratio
        word = "at least" if passed else "below"
        detail = (
            f"{mode_name(result, j)} at {num(float(f[j]))} Hz is {num(value)} x "
            f"{mode_name(result, i)} at {num(float(f[i]))} Hz, {word} the "
            f"{num(ratio)} x minimum"
        )
        out.append(
            CheckResult(
                f"separation: modes {i + 1}-{j + 1}",
                passed,
                value,
                ratio,
                lower_margin(value, ratio),
                detail,
                "separation",
            )
        )
    return out


def _pair_separation_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """Named pairs of modes at least ``min_ratio`` apart."""
    f = result.modes.frequency_hz
    out = []
    for pair in limits.separations:
        picked = [select_mode(result, ref) for ref in pair.modes]
        names = " / ".join(str(ref) for ref in pair.modes)
        name = f"separation: {names}"
        if any(j is None for j, _ in picked):
            why = "; ".join(w for j, w in picked if j is None)
            out.append(
                CheckResult(name, False, None, pair.min_ratio, None, why, "separation")
            )
            continue
        lo_j, hi_j = sorted(
            (int(j) for j, _ in picked if j is not None), key=lambda j: (f[j], j)
        )
        if result.modes.rigid[lo_j] or lo_j == hi_j:
            why = (
                f"{mode_name(result, lo_j)} is a free 0 Hz mode"
                if result.modes.rigid[lo_j]
                else f"both name {mode_name(result, lo_j)}"
            )
            out.append(
                CheckResult(name, False, None, pair.min_ratio, None, why, "separation")
            )
            continue
        value = float(f[hi_j] / f[lo_j])
        passed = value >= pair.min_ratio
        word = "at least" if passed else "below"
        detail = (
            f"{mode_name(result, hi_j)} at {num(float(f[hi_j]))} Hz is {num(value)} x "
            f"{mode_name(result, lo_j)} at {num(float(f[lo_j]))} Hz, {word} the "
            f"{num(pair.min_ratio)} x minimum"
        )
        out.append(
            CheckResult(
                name,
                passed,
                value,
                pair.min_ratio,
                lower_margin(value, pair.min_ratio),
                detail,
                "separation",
            )
        )
    return out


def decoupling_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """The dominant DOF of each non-rigid mode holds enough of its energy."""
    share = limits.decoupling_min_energy
    if share is None:
        return []
    out = []
    for j in elastic(result):
        e = np.asarray(result.modes.energy[j], dtype=float)
        d = int(np.argmax(e))
        value = float(e[d])
        passed = value >= share
        word = "at least" if passed else "below"
        detail = (
            f"{mode_name(result, j)}: its dominant DOF {DOF_NAMES[d]} holds "
            f"{pct(value)} of the kinetic energy, {word} the {pct(share)} minimum"
        )
        out.append(
            CheckResult(
                f"decoupling: {mode_name(result, j)}",
                passed,
                value,
                share,
                lower_margin(value, share),
                detail,
                "decoupling",
            )
        )
    return out
