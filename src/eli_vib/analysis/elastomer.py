"""Platforms on elastomer mounts: modes, the exact response model, modal values.

Modes at their own frequencies, the exact harmonic model, and each mode's
values for the modal (time-domain and response-spectrum) analyses.

:func:`dynamic_modes` is called at the end of the modal analysis of a
platform with stiffness tables (``System.dynamic``); :func:`response_model`
gives the harmonic model that ``sweep`` and the frequency-domain checks
use (a direct complex solve per frequency, :mod:`eli_vib.physics.elastomer_frf`).
``simulate`` and ``seismic`` use each mode's stiffness and loss at its own
frequency (:func:`modal_values`, :func:`equivalent_matrices`): a modal
approximation, said in :data:`MODAL_APPROXIMATION_NOTE`.
"""

from __future__ import annotations

from dataclasses import fields, replace
from typing import Any

import numpy as np

from eli_vib.analysis.modal import ModalResult
from eli_vib.physics import elastomer as el
from eli_vib.physics import elastomer_frf as ef
from eli_vib.physics.arrays import FloatArray
from eli_vib.physics.frf import ResponseModel
from eli_vib.physics.modal import Modes, solve_modes
from eli_vib.physics.rigid_body import point_transform

MODAL_APPROXIMATION_NOTE = (
    "elastomer mounts: each mode uses its stiffness and loss factor at its own "
    "natural frequency (a modal approximation; the loss factor eta of a mode "
    "acts as a viscous ratio eta/2); the sweep and the frequency-domain checks "
    "use the tables exactly"
)
"""The note of an analysis that uses :func:`modal_values`."""

MAX_MODAL_LOSS = 0.5
"""Largest loss factor of a mode for which its equivalent viscous ratio
``eta / 2`` is used in the time domain and in a response spectrum [-]:
beyond it the hysteretic and viscous models part too far away from the
resonance (a time-domain loss factor is not causal)."""


def _k_gravity(result: ModalResult) -> np.ndarray | None:
    """The load stiffness the modes include (None when they include none)."""
    kg = getattr(result, "gravity_matrix", None)
    if not result.system.gravity_stiffness or kg is None or not np.any(kg):
        return None
    return np.asarray(kg, dtype=float)


def _k_elastic(result: ModalResult) -> np.ndarray:
    ke = getattr(result, "elastic_stiffness", None)
    return np.asarray(result.stiffness_matrix if ke is None else ke, dtype=float)


def mode_info(result: ModalResult) -> tuple[Modes, el.DynamicModes]:
    """The modes at their own frequencies and how they were found.

    Solved from the static stiffness of ``result`` whatever its modes are, so
    that it gives the same answer before and after :func:`dynamic_modes`.
    """
    stored = getattr(result, "elastomer", None)
    if isinstance(stored, el.DynamicModes):
        return result.modes, stored
    static = solve_modes(
        result.mass_matrix, result.stiffness_matrix, result.constraints
    )
    return el.dynamic_modes(
        result.system,
        result.mass_matrix,
        result.stiffness_matrix,
        result.constraints,
        static,
        _k_elastic(result),
        float(result.damping.eta or 0.0),
    )


def dynamic_modes(result: ModalResult) -> ModalResult:
    """The same result with each mode at its own frequency.

    Mode ``j`` is the j-th mode of ``Re K(f_j)`` (the load stiffness
    included), ``f_j`` solving ``f_j = f_j(K(f_j))`` to 1e-10 (relative);
    where the iteration does not converge, or goes beyond a table, a warning
    says so. A platform without tables is returned unchanged.

    Parameters
    ----------
    result : ModalResult
        The modal analysis with the static stiffness.

    Returns
    -------
    ModalResult
        ``modes`` replaced, the notes added to ``warnings``; its
        ``elastomer`` field (when ModalResult has one) holds the
        :class:`~eli_vib.physics.elastomer.DynamicModes`.
    """
    if not result.system.dynamic:
        return result
    if isinstance(getattr(result, "elastomer", None), el.DynamicModes):
        return result
    modes, info = mode_info(result)
    extra: dict[str, Any] = {}
    if "elastomer" in {f.name for f in fields(result)}:
        extra["elastomer"] = info
    return replace(
        result,
        modes=modes,
        warnings=[*result.warnings, *info.notes],
        **extra,
    )


def ensure(result: ModalResult) -> ModalResult:
    """``result`` with its modes at their own frequencies (once)."""
    return dynamic_modes(result) if result.system.dynamic else result


def build_response_model(result: ModalResult) -> ef.DynamicResponseModel:
    """The exact harmonic model (E1) of a platform with stiffness tables."""
    modes, info = mode_info(result)
    return ef.dynamic_response_model(
        result.system,
        result.mass_matrix,
        _k_elastic(result),
        _k_gravity(result),
        result.damping_matrix,
        modes,
        info.loss,
        zeta=result.damping.zeta,
        eta=result.damping.eta,
        constraints=result.constraints,
    )


def response_model(result: ModalResult) -> ResponseModel:
    """The response model of a result: the exact one (E1) with tables.

    ``result.response_model`` when it is already that (the modal analysis
    builds it), else built here.
    """
    if not result.system.dynamic:
        return result.response_model
    if "response_model" in result.__dict__ or _wired(result):
        model = result.response_model
        if isinstance(model, ef.DynamicResponseModel):
            return model
    return build_response_model(result)


def _wired(result: ModalResult) -> bool:
    """Whether ModalResult builds the elastomer model itself."""
    return "elastomer" in {f.name for f in fields(result)}


def table_notes(result: ModalResult, f_hz: np.ndarray, what: str) -> list[str]:
    """Warnings of an analysis over frequencies ``f_hz``.

    The modes that did not converge, and each table the frequencies go
    beyond (once).
    """
    _, info = mode_info(result)
    pos = f_hz[f_hz > 0]
    out = list(info.convergence)
    if pos.size:
        out += el.outside_notes(result.system, float(pos.min()), float(pos.max()), what)
    return out


def modal_values(result: ModalResult) -> tuple[FloatArray, FloatArray]:
    """Each mode's angular frequency and the tables' equivalent viscous ratio.

    For ``simulate`` and ``seismic`` (modal approximation): mode ``j`` at
    ``omega_j = 2 pi f_j`` with its shape at that frequency
    (``result.modes``), and the ratio ``eta_j / 2`` of the tables' share of
    its loss factor (the hysteretic and the viscous model have the same
    resonant amplitude there), to be added to the mode's other damping (the
    platform's ``zeta``, half its ``eta``, the dampers').

    Raises
    ------
    ValueError
        Where the approximation is not defensible (:func:`modal_problem`).
    """
    modes, info = defensible_modes(result)
    return np.asarray(modes.omega, dtype=float), np.asarray(0.5 * info.table_loss)


def mode_force_rows(result: ModalResult) -> FloatArray:
    """Each mode's elastic force per support axis per unit modal coordinate.

    ``k ratio(f_j) (R^T G(r) phi_j)`` along each support's own axes: the
    support forces of a modal (response-spectrum) analysis with each mode's
    stiffness at its own frequency, shape (n_modes, 3 n_supports) [N]. (The
    static ``k`` on axes without a table; an air spring's own z is 0 here,
    its force follows its valve.)
    """
    modes, _ = mode_info(result)
    system = result.system
    g = np.einsum("nja,njk->nak", system.rotations, point_transform(system.positions))
    static = (system.k.reshape(-1)[:, None] * g.reshape(-1, 6) @ modes.shapes).T
    return np.asarray(static + table_force_rows(result))


def table_force_rows(result: ModalResult) -> FloatArray:
    """What the tables add to each mode's support forces per unit modal coordinate.

    ``(ratio(f_j) - 1) k (R^T G(r) phi_j)`` along each support's own axes
    with a table, 0 on the others: added to the static ``k`` rows of a modal
    (response-spectrum) analysis, each mode's support forces use the
    stiffness at its own frequency. Shape (n_modes, 3 n_supports) [N].
    """
    modes, info = mode_info(result)
    system = result.system
    g = np.einsum("nja,njk->nak", system.rotations, point_transform(system.positions))
    strokes = (g.reshape(-1, 6) @ modes.shapes).T  # (n_modes, 3 n)
    out = np.zeros_like(strokes)
    for table in system.dynamic:
        ratio, _ = el.table_values(table, info.frequency_hz)
        ratio = np.where(info.frequency_hz > 0, ratio, 1.0)
        for a in table.axes:
            row = 3 * table.support + a
            out[:, row] = (ratio - 1.0) * system.k[table.support, a] * strokes[:, row]
    return np.asarray(out)


def defensible_modes(result: ModalResult) -> tuple[Modes, el.DynamicModes]:
    """:func:`mode_info`, refused (ValueError) where :func:`modal_problem` says."""
    modes, info = mode_info(result)
    problem = modal_problem(info)
    if problem:
        raise ValueError(problem)
    return modes, info


def modal_problem(info: el.DynamicModes) -> str | None:
    """Why the modal approximation is refused, or None."""
    if not info.defined:
        bad = [j + 1 for j, s in enumerate(info.status) if s == "ambiguous"]
        return (
            f"elastomer mounts: mode{'s' if len(bad) > 1 else ''} "
            f"{', '.join(map(str, bad))} {'have' if len(bad) > 1 else 'has'} "
            "several natural frequencies (a stiffness table too steep): no modal "
            "approximation; use sweep"
        )
    high = [j + 1 for j, x in enumerate(info.loss) if x > MAX_MODAL_LOSS]
    if high:
        return (
            f"elastomer mounts: the loss factor of mode{'s' if len(high) > 1 else ''} "
            f"{', '.join(map(str, high))} exceeds {MAX_MODAL_LOSS:g}: an equivalent "
            "viscous damping does not represent it; use sweep"
        )
    return None


def equivalent_matrices(result: ModalResult) -> tuple[FloatArray, FloatArray]:
    """Stiffness and viscous matrices with each mode's values, for time histories.

    ``K_eq = M P diag(omega_j^2) P^T M`` and ``C_eq = C + M P diag(eta_j
    omega_j) P^T M`` (``eta_j`` the tables' share of mode j's loss factor;
    a platform loss factor is the caller's to refuse or add) with ``P`` the
    modes at their own frequencies,
    M-orthonormalised (:func:`eli_vib.physics.elastomer.orthonormal_shapes`):
    the platform whose modes are those, each damped by its loss factor as a
    viscous ratio ``eta_j / 2``. Unstable modes keep their (negative)
    eigenvalue of the static stiffness; free modes stay free.

    Raises
    ------
    ValueError
        Where the approximation is not defensible (:func:`modal_problem`).
    """
    modes, info = defensible_modes(result)
    m = result.mass_matrix
    p = el.orthonormal_shapes(m, modes.shapes)
    lam = modes.omega**2
    if modes.eigenvalue is not None:
        lam = np.where(modes.omega > 0, lam, np.minimum(modes.eigenvalue, 0.0))
    lam = np.where(modes.rigid, 0.0, lam)
    mp = m @ p
    k_eq = (mp * lam) @ mp.T
    c_eq = result.damping_matrix + (mp * (info.table_loss * modes.omega)) @ mp.T
    return 0.5 * (k_eq + k_eq.T), 0.5 * (c_eq + c_eq.T)
