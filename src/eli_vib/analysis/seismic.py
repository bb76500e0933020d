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
    """Spectral acceleration of each mode, per loaded direction [m/s^2]."""
    sd_m: dict[str, np.ndarray]
    """Spectral displacement ``Sa / omega^2`` of each mode [m]."""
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
    """Combined peak force of all supports on the floor along x, y, z [N]."""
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
    d_rows = system.k.reshape(-1) * float(damping.eta or 0.0)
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
    for d in directions:
        i = DIRECTIONS.index(d)
        s_a = np.zeros(len(omega))
        s_a[live] = case.spectra[d].sa(period[live], zeta_s[live])
        s_d = np.where(live, s_a / np.where(live, omega, 1.0) ** 2, 0.0)
        free_moved = rigid & (np.abs(gamma[:, i]) > 1e-9 * scale)
        s_d = np.where(free_moved, np.inf, s_d)
        with np.errstate(invalid="ignore"):
            q = np.where(gamma[:, i] == 0, 0.0, gamma[:, i] * s_d)
        sa[d], sd[d], qpk[d] = s_a, s_d, q
        shapes = modes.shapes  # (6, n): column j is phi_j
        b_phi = (b @ shapes).T  # (n, rows)
        u_modal = b_phi * np.where(free_moved, 0.0, q)[:, None]
        a_modal = b_phi * (gamma[:, i] * s_a)[:, None]
        rho_d = rho
        u_modal_live = u_modal[live]
        comb_u = combine_modes(u_modal_live, rho_d)
        if np.any(free_moved):
            # what a free mode the floor moves really moves (not its round-off:
            # a component below 1e-9 of its row's scale is none) is unbounded
            phi = shapes[:, free_moved]
            size = np.maximum(
                np.max(np.abs(phi[:3]), axis=0),
                length * np.max(np.abs(phi[3:]), axis=0),
            )  # each free mode's largest motion [m], rotations at the layout's length
            row_scale = np.ones(b.shape[0])
            row_scale[3:6] = 1.0 / length  # the rotation rows are in rad
            tol = 1e-9 * size[:, None] * row_scale[None, :]
            moved = np.abs(b_phi[free_moved]) > tol
            comb_u = np.where(np.any(moved, axis=0), np.inf, comb_u)
        comb_a = combine_modes(a_modal[live], rho_d)
        stroke_modal = u_modal_live[:, sl_sup]
        elastic = combine_modes(stroke_modal * k_rows, rho_d)
        dissipative = combine_modes(
            stroke_modal * (d_rows[None, :] + omega[live][:, None] * c_rows[None, :]),
            rho_d,
        )
        force = np.hypot(elastic, dissipative)
        force = np.where(np.isinf(comb_u[sl_sup]), np.inf, force)
        base_modal = (modal.stiffness_matrix @ (shapes[:, live] * q[live]))[:3].T
        base = combine_modes(base_modal, rho_d)
        per_dir_u.append(comb_u)
        per_dir_a.append(comb_a)
        per_dir_f.append(force)
        per_dir_base.append(base)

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
        "support force: the spring part and the damper part of each mode "
        "(a quarter period apart) are combined over the modes separately, "
        "then by square root of the sum of squares"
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
