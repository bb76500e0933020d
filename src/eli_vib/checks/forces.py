"""Dynamic support forces under harmonic excitation: verdicts on the floor loads."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from eli_vib import AXES
from eli_vib.analysis.modal import ModalResult
from eli_vib.checks.common import num, upper_margin
from eli_vib.checks.specs import CheckResult, Limits, SupportForceCheck
from eli_vib.design import Drive
from eli_vib.physics import air
from eli_vib.physics.elastomer import force_amplitude_rows
from eli_vib.physics.peaks import frequency_grid
from eli_vib.physics.rigid_body import (
    ground_displacement,
    support_stroke_rows,
)
from eli_vib.physics.unbalance import harmonic_load

BAND_POINTS = 2001
"""Log-spaced frequencies of a band (natural frequencies in it added)."""
REFINE_POINTS = 201
"""Frequencies of the second, finer pass between the neighbours of the
first pass's largest force."""


def force_amplitudes(
    result: ModalResult, drives: Sequence[Drive], f_hz: np.ndarray
) -> np.ndarray:
    """Force amplitude of every support axis (3 n, n_freq) [N]."""
    system = result.system
    omega = 2.0 * np.pi * f_hz
    drives = list(drives)
    load = harmonic_load(drives, omega)  # an unbalance's force: U omega^2
    floor = ground_displacement(drives, omega)
    q = result.response_model.response(omega, load, floor)
    relative = q if floor is None else q - floor
    eta = float(result.damping.eta or 0.0)
    if system.air is not None:
        # an air spring's force follows its valve's shared pressure: the
        # complex force (spring with the loss factor, and damper) per axis
        axis = air.axis_rows(system.positions, system.rotations).reshape(-1, 6)
        spring = air.force_rows(system).reshape(-1, 6) @ relative.T
        damper = 1j * omega * system.c.reshape(-1, 1) * (axis @ relative.T)
        return np.asarray(np.abs(spring * (1 + 1j * eta) + damper))
    rows, strokes = support_stroke_rows(relative, system.positions, system.rotations)
    out = np.zeros((3 * len(system.support_names), len(f_hz)))
    out[rows] = force_amplitude_rows(system, rows, np.abs(strokes), omega, eta)
    return out


def _selected(result: ModalResult, check: SupportForceCheck) -> np.ndarray:
    """Rows (3 support + axis) the check looks at."""
    names = list(result.system.support_names)
    supports = (
        range(len(names)) if check.support is None else [names.index(check.support)]
    )
    axes = range(3) if check.axis is None else [AXES.index(check.axis)]
    return np.array([3 * i + a for i in supports for a in axes], dtype=int)


def support_force_checks(result: ModalResult, limits: Limits) -> list[CheckResult]:
    """Largest force a (checked) support passes to the floor, at f or over a band.

    Over a band the force is read on a log grid with the natural frequencies
    inserted, then again on a fine grid between the neighbours of the
    largest value.
    """
    out = []
    names = list(result.system.support_names)
    for check in limits.support_force:
        rows = _selected(result, check)
        lo, hi = check.f_from_hz, check.f_to_hz
        if lo == hi:
            f = np.array([lo])
        else:
            f = frequency_grid(lo, hi, BAND_POINTS, True, result.modes.frequency_hz)
        force = force_amplitudes(result, check.drives, f)[rows]
        k = int(np.argmax(np.max(force, axis=0)))
        if lo != hi and math.isfinite(float(force[:, k].max())):
            fine = np.geomspace(
                f[max(k - 1, 0)], f[min(k + 1, len(f) - 1)], REFINE_POINTS
            )
            fine_force = force_amplitudes(result, check.drives, fine)[rows]
            kk = int(np.argmax(np.max(fine_force, axis=0)))
            if fine_force[:, kk].max() > force[:, k].max():
                f, force, k = fine, fine_force, kk
        r = int(np.argmax(force[:, k]))
        value = float(force[r, k])
        row = int(rows[r])
        at = f"support '{names[row // 3]}' {AXES[row % 3]}"
        where = (
            f"at {num(lo)} Hz"
            if lo == hi
            else f"over {num(lo)}-{num(hi)} Hz (largest at {num(float(f[k]))} Hz)"
        )
        subject = check.support or "supports"
        if check.axis is not None:
            subject += f" {check.axis}"
        span = f"{num(lo)} Hz" if lo == hi else f"{num(lo)}-{num(hi)} Hz"
        name = f"support force: {subject} ({span})"
        limit = check.max_n
        passed = value <= limit
        if math.isinf(value):
            detail = f"undamped resonance {where}: the force on the floor is unbounded"
        else:
            word = "within" if passed else "above"
            detail = (
                f"largest force to the floor {num(value, limit)} N at {at} {where} "
                f"is {word} the {num(limit, value)} N limit"
            )
        out.append(
            CheckResult(
                name,
                passed,
                value,
                limit,
                upper_margin(value, limit),
                detail,
                "support_force",
            )
        )
    return out


def largest_amplitudes(
    result: ModalResult, drives: Sequence[Drive], f_from_hz: float, f_to_hz: float
) -> np.ndarray:
    """Largest force amplitude of every support axis over a band (n, 3) [N].

    At one frequency when ``f_from_hz == f_to_hz``; over a band on the grid of
    :func:`support_force_checks`, each row's maximum refined between the
    neighbours of its grid maximum.
    """
    n = len(result.system.support_names)
    if f_from_hz == f_to_hz:
        return force_amplitudes(result, drives, np.array([f_from_hz])).reshape(n, 3)
    f = frequency_grid(f_from_hz, f_to_hz, BAND_POINTS, True, result.modes.frequency_hz)
    force = force_amplitudes(result, drives, f)
    best = np.max(force, axis=1)
    where = np.argmax(force, axis=1)
    for k in np.unique(where[np.isfinite(best) & (best > 0)]):
        fine = np.geomspace(f[max(k - 1, 0)], f[min(k + 1, len(f) - 1)], REFINE_POINTS)
        best = np.maximum(best, np.max(force_amplitudes(result, drives, fine), axis=1))
    return best.reshape(n, 3)
