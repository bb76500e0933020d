"""Response-spectrum analysis of a design: the library call behind ``eli-vib seismic``.

Each mode's damping ratio, participation and spectral value; each loaded
direction's modal peaks combined by SRSS or CQC
(:mod:`eli_vib.physics.rsa`); the directions combined by SRSS or 100-30.
Quantities: relative displacement and absolute (pseudo-) acceleration of the
DOF and of the named points, deformation and force of each support along
its own axes, and the base shear.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from eli_vib.analysis.modal import ModalResult
from eli_vib.design import SEISMIC_DIRECTIONS as DIRECTIONS
from eli_vib.design import Damping, SeismicCase
from eli_vib.physics.code_spectra import EC8_CODE_RANGE_S, beyond_code_range
from eli_vib.physics.rigid_body import point_transform
from eli_vib.physics.rsa import (
    combine_directions,
    combine_modes,
    cqc_correlation,
    participation,
)

DEFAULT_DAMPING = 0.05
"""The spectra's damping where the platform gives none [-]."""
MASS_FRACTION_WARN = 0.90
"""Warn when a loaded direction's effective mass sums to less than this."""
MAX_SPECTRUM_DAMPING = 0.99
"""Damping ratios of (over)damped modes are capped here for a spectrum."""


@dataclass(frozen=True)
class SeismicResult:
    """Per-mode values and combined peaks of a response-spectrum analysis."""

    directions: tuple[str, ...]
    combination: str
    directional: str
    description: dict[str, object]
    frequency_hz: np.ndarray
    period_s: np.ndarray
    """Natural periods [s] (inf for a free mode)."""
    damping: np.ndarray
    """Damping ratio of each mode used for the spectra [-]."""
    damping_source: str
    rigid: np.ndarray
    labels: tuple[str, ...]
    participation: np.ndarray
    """Participation factors (n_modes, 3) for X, Y, Z [sqrt(kg)]."""
    effective_mass_fraction: np.ndarray
    """Effective mass over the body's mass (n_modes, 3) [-]."""
    sa_m_s2: dict[str, np.ndarray]
    """Spectral acceleration of each mode, per loaded direction [m/s^2]; nan
    where the direction does not load the mode (the spectrum is not read)."""
    sd_m: dict[str, np.ndarray]
    """Spectral displacement ``Sa / omega^2`` of each mode [m] (nan as above,
    inf for a free mode the direction moves)."""
    modal_peak: dict[str, np.ndarray]
    """Peak modal coordinate ``Gamma SD`` of each mode [m sqrt(kg)]."""
    relative_displacement: np.ndarray
    """Combined peak of each DOF relative to the floor (6,) [m, rad]."""
    absolute_acceleration: np.ndarray
    """Combined peak absolute (pseudo-) acceleration of each DOF (6,)."""
    points: dict[str, dict[str, np.ndarray]]
    """Per point: ``relative_displacement``, ``absolute_acceleration`` (3,)."""
    supports: dict[str, dict[str, np.ndarray]]
    """Per support: ``deformation`` [m] and ``force`` [N] (3,), own axes."""
    base_shear_n: np.ndarray
    """Combined peak force of all supports on the floor along x, y, z [N]
    (springs and dampers)."""
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def mode_damping(
    modal: ModalResult, damping: Damping, override: float | None
) -> tuple[np.ndarray, str]:
    """Each mode's equivalent viscous damping ratio for a spectrum, and whence.

    The sum of the platform's modal ratio, half its loss factor (the viscous
    ratio with the same energy loss at resonance) and the support dampers'
    share ``phi_j^T C phi_j / (2 omega_j)`` (couplings between modes left
    out); 5 % when none is given.
    """
    modes = modal.modes
    n = len(modes.omega)
    if override is not None:
        return np.full(n, float(override)), "given for the spectrum"
    zeta = np.zeros(n)
    parts = []
    if damping.zeta is not None:
        zeta += np.broadcast_to(np.asarray(damping.zeta, dtype=float), (n,))
        parts.append("the modal damping ratio")
    if damping.eta:
        zeta += 0.5 * float(damping.eta)
        parts.append("half the loss factor")
    c = modal.damping_matrix
    if np.any(c):
        live = ~modes.rigid & (modes.omega > 0)
        phi = modes.shapes
        share = np.einsum("ij,ik,kj->j", phi, c, phi)
        zeta[live] += share[live] / (2.0 * modes.omega[live])
        parts.append(
            "the support dampers' equivalent ratio phi^T C phi / (2 omega) of "
            "each mode (couplings between modes left out)"
        )
    if not parts:
        return np.full(n, DEFAULT_DAMPING), "none given: 5 %"
    return zeta, " + ".join(parts)


def seismic(modal: ModalResult, damping: Damping, case: SeismicCase) -> SeismicResult:
    """Response-spectrum analysis of a platform for one load case.

    Parameters
    ----------
    modal : ModalResult
        The platform's modal analysis.
    damping : Damping
        The platform's damping besides the support dampers.
    case : SeismicCase
        Spectra per direction and combination rules.
    """
    system = modal.system
    modes = modal.modes
    directions = tuple(d for d in DIRECTIONS if d in case.spectra)
    omega = modes.omega
    rigid = modes.rigid | ~(omega > 0)
    period = np.where(rigid, np.inf, 2.0 * np.pi / np.where(rigid, 1.0, omega))
    zeta, source = mode_damping(modal, damping, case.damping)
    warnings: list[str] = []
    notes = [f"damping of each mode: {source}"]
    if np.any(zeta[~rigid] >= 1.0):
        warnings.append(
            "modes with a damping ratio of 1 or more are overdamped: the spectra "
            f"are read at {MAX_SPECTRUM_DAMPING:g}"
        )
    zeta_s = np.minimum(zeta, MAX_SPECTRUM_DAMPING)
    gamma = participation(modes.shapes, modal.mass_matrix)
    eff = gamma**2 / system.mass
    scale = np.max(np.abs(gamma), initial=0.0)
    for d in directions:
        i = DIRECTIONS.index(d)
        total = float(np.sum(eff[~rigid, i]))
        if total < MASS_FRACTION_WARN:
            warnings.append(
                f"the modes hold {100 * total:.1f} % of the mass along {d}, "
                f"less than {100 * MASS_FRACTION_WARN:g} %"
            )
        moved = np.flatnonzero(rigid & (np.abs(gamma[:, i]) > 1e-9 * scale))
        for j in moved:
            warnings.append(
                f"mode {j + 1} ({modes.labels[j]}) is free (0 Hz) and the floor "
                f"moves it along {d}: its response is unbounded (inf)"
            )

    # rows of every quantity: 6 DOF, 3 per point, 3 per support (own axes)
    names = list(system.points)
    rows = [np.eye(6)]
    rows += [point_transform(system.points[p]) for p in names]
    g_sup = np.einsum(
        "nja,njk->nak", system.rotations, point_transform(system.positions)
    )
    rows += list(g_sup)
    b = np.concatenate(rows)
    n_pts, n_sup = len(names), len(system.support_names)
    sl_pts = slice(6, 6 + 3 * n_pts)
    sl_sup = slice(6 + 3 * n_pts, 6 + 3 * n_pts + 3 * n_sup)
    k_rows = system.k.reshape(-1)
    eta = float(damping.eta or 0.0)
    d_rows = system.k.reshape(-1) * eta
    c_rows = system.c.reshape(-1)

    live = ~rigid
    length = modal.constraints.length if modal.constraints is not None else 1.0
    length = float(length) if length and np.isfinite(length) else 1.0
    rho = (
        cqc_correlation(omega[live], zeta_s[live])
        if case.combination == "CQC"
        else None
    )
    sa: dict[str, np.ndarray] = {}
    sd: dict[str, np.ndarray] = {}
    qpk: dict[str, np.ndarray] = {}
    per_dir_u, per_dir_a, per_dir_f, per_dir_base = [], [], [], []
    shapes = modes.shapes  # (6, n): column j is phi_j
    b_phi = (b @ shapes).T  # (n, rows): each mode's unit contribution to each row
    # the support axes that pass a force at all (a spring, a loss or a damper)
    carries = (k_rows > 0) | (c_rows > 0)
    beyond = False
    for d in directions:
        i = DIRECTIONS.index(d)
        loaded = np.abs(gamma[:, i]) > 1e-9 * scale  # modes this direction moves
        read = live & loaded
        s_a = np.full(len(omega), np.nan)  # not read: the mode is not loaded
        s_a[read] = case.spectra[d].sa(period[read], zeta_s[read])
        beyond = beyond or bool(np.any(beyond_code_range(period[read])))
        used = np.where(read, s_a, 0.0)
        s_d = np.where(read, used / np.where(live, omega, 1.0) ** 2, 0.0)
        free_moved = rigid & loaded
        q = np.where(read, gamma[:, i] * s_d, 0.0)
        sa[d] = s_a
        sd[d] = np.where(free_moved, np.inf, np.where(read, s_d, np.nan))
        qpk[d] = np.where(free_moved, np.inf, q)
        u_modal = b_phi * q[:, None]
        a_modal = b_phi * (gamma[:, i] * used)[:, None]
        comb_u = combine_modes(u_modal[live], rho)
        unbounded = np.zeros(b.shape[0], dtype=bool)
        if np.any(free_moved):
            # what a free mode the floor moves really moves (not its round-off:
            # a component below 1e-9 of its largest motion is none) is unbounded
            phi = shapes[:, free_moved]
            size = np.maximum(
                np.max(np.abs(phi[:3]), axis=0),
                length * np.max(np.abs(phi[3:]), axis=0),
            )  # each free mode's largest motion [m], rotations at the layout's length
            row_scale = np.ones(b.shape[0])
            row_scale[3:6] = 1.0 / length  # the rotation rows are in rad
            tol = 1e-9 * size[:, None] * row_scale[None, :]
            unbounded = np.any(np.abs(b_phi[free_moved]) > tol, axis=0)
            comb_u = np.where(unbounded, np.inf, comb_u)
        comb_a = combine_modes(a_modal[live], rho)
        # support forces: the spring part and the dissipative part (loss
        # factor and dampers), a quarter period apart in each mode
        stroke_modal = u_modal[live][:, sl_sup]
        w_live = omega[live][:, None]
        elastic = combine_modes(stroke_modal * k_rows, rho)
        dissipative = combine_modes(
            stroke_modal * (d_rows[None, :] + w_live * c_rows[None, :]), rho
        )
        force = np.hypot(elastic, dissipative)
        force = np.where(unbounded[sl_sup] & carries, np.inf, force)
        # base shear: the same two parts of all supports' forces on the floor
        u_live = shapes[:, live] * q[live]  # (6, n_live) modal displacements
        k_mat = modal.stiffness_matrix
        base_el = combine_modes((k_mat @ u_live)[:3].T, rho)
        lossy = eta * k_mat @ u_live + modal.damping_matrix @ (u_live * omega[live])
        base_diss = combine_modes(lossy[:3].T, rho)
        base = np.hypot(base_el, base_diss)
        if np.any(np.isinf(force)):  # an unbounded support force reaches the floor
            inf_rows = np.flatnonzero(np.isinf(force))
            axes = system.rotations[inf_rows // 3, :, inf_rows % 3]  # body axes
            base = np.where(np.any(np.abs(axes) > 1e-12, axis=0), np.inf, base)
        per_dir_u.append(comb_u)
        per_dir_a.append(comb_a)
        per_dir_f.append(force)
        per_dir_base.append(base)
    if beyond and case.description.get("code") in ("EC8", "P100"):
        warnings.append(
            f"a loaded mode has a period beyond {EC8_CODE_RANGE_S:g} s, where the "
            "code's elastic spectrum ends; its last branch (1/T^2) is continued"
        )
    if (
        "Z" in directions
        and len(directions) > 1
        and case.description.get("code") in ("CSV", "record")
    ):
        notes.append(
            "the same spectrum loads X, Y and Z (a horizontal spectrum applied "
            "vertically too); choose the directions with --direction"
        )

    rule = case.directional
    u_all = combine_directions(np.array(per_dir_u), rule)
    a_all = combine_directions(np.array(per_dir_a), rule)
    f_all = combine_directions(np.array(per_dir_f), rule)
    base_all = combine_directions(np.array(per_dir_base), rule)
    points = {
        p: {
            "relative_displacement": u_all[sl_pts][3 * k : 3 * k + 3],
            "absolute_acceleration": a_all[sl_pts][3 * k : 3 * k + 3],
        }
        for k, p in enumerate(names)
    }
    supports = {
        s: {
            "deformation": u_all[sl_sup][3 * k : 3 * k + 3],
            "force": f_all[3 * k : 3 * k + 3],
        }
        for k, s in enumerate(system.support_names)
    }
    if len(directions) > 1:
        notes.append(
            f"directions {', '.join(directions)} combined by {rule}"
            + (
                " (1.0 of one direction with 0.3 of the others, the worst)"
                if rule == "100-30"
                else ""
            )
        )
    notes.append(
        "support forces and base shear: the spring part and the damper part "
        "of each mode (a quarter period apart) are combined over the modes "
        "separately, then by the square root of the sum of squares"
    )
    return SeismicResult(
        directions=directions,
        combination=case.combination,
        directional=rule,
        description=case.description,
        frequency_hz=np.where(rigid, 0.0, omega / (2.0 * np.pi)),
        period_s=period,
        damping=zeta,
        damping_source=source,
        rigid=rigid,
        labels=modes.labels,
        participation=gamma,
        effective_mass_fraction=eff,
        sa_m_s2=sa,
        sd_m=sd,
        modal_peak=qpk,
        relative_displacement=u_all[:6],
        absolute_acceleration=a_all[:6],
        points=points,
        supports=supports,
        base_shear_n=base_all,
        warnings=[*modal.warnings, *warnings],
        notes=notes,
    )
