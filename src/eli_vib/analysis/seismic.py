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

from eli_vib.analysis import elastomer as ae
from eli_vib.analysis.loads import LoadCase, loads_payload, symmetric_case
from eli_vib.analysis.modal import ModalResult
from eli_vib.design import SEISMIC_DIRECTIONS as DIRECTIONS
from eli_vib.design import Damping, SeismicCase, SpectrumLike
from eli_vib.physics import air
from eli_vib.physics.code_spectra import (
    EC8_CODE_RANGE_S,
    TableSpectrum,
    beyond_code_range,
    damping_correction,
)
from eli_vib.physics.elastomer import support_stiffness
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
HEAVY_DAMPING = 0.10
"""Above this damping ratio the ``sqrt(1 + 4 zeta^2)`` combination of the
spring and damper parts of a mode's force is warned as unconservative (within
0.7 % of a time history at and below it for T <= 2 s) [-]."""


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
    direction_force: dict[str, np.ndarray] = field(default_factory=dict)
    """Per loaded direction: the combined peak force of each support along
    its own axes (n_supports, 3) [N], before the directions are combined."""
    static_load: np.ndarray | None = None
    """Static load of each support along its own axes (n_supports, 3) [N]
    (``ModalResult.reactions``; None without static equilibrium)."""

    def load_cases(self) -> list[LoadCase]:
        """The dynamic support loads of the case, ``+-`` the combined peaks.

        By SRSS (or one direction): one case, ``seismic``. By 100-30: one
        case per leading direction, ``seismic, X+0.3Y+0.3Z`` (EN 1998-1
        (4.20)-(4.22)); their largest is the combined peak.
        """
        forces = self.direction_force
        if self.directional != "100-30" or len(forces) < 2:
            force = np.array([v["force"] for v in self.supports.values()])
            return [symmetric_case("seismic", force.reshape(-1, 3))]
        out = []
        for d, own in forces.items():
            others = [e for e in forces if e != d]
            amp = own + 0.3 * np.sum([forces[e] for e in others], axis=0)
            name = "seismic, " + d + "".join(f"+0.3{e}" for e in others)
            out.append(symmetric_case(name, amp))
        return out

    @property
    def support_loads(self) -> dict[str, dict[str, float | str]]:
        """Per support along own z: ``static``, ``min``, ``max`` total load [N]."""
        return loads_payload(tuple(self.supports), self.static_load, self.load_cases())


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
    if modal.system.dynamic:  # the mounts' loss at each mode's own frequency
        zeta += ae.modal_values(modal)[1]
        parts.append("the elastomer mounts' eta_j / 2 at each mode's own frequency")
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


@dataclass(frozen=True)
class _Rows:
    """The quantities' rows: 6 DOF, 3 per point, 3 per support (own axes)."""

    b_phi: np.ndarray
    """Each mode's unit contribution to each row (n_modes, rows)."""
    points: slice
    supports: slice
    f_phi: np.ndarray
    """Each mode's unit contribution to each support row's elastic force
    (n_modes, 3 n_supports) [N per unit modal coordinate]: ``k`` times the
    stroke, or an air spring's share of its valve's pressure change."""
    loss_phi: np.ndarray | None
    """Elastomer mounts: each mode's unit contribution to each row's loss
    force ``k ratio(f_j) loss(f_j)`` times the stroke (n_modes, 3 n); None
    without tables."""
    c: np.ndarray
    """Damper of each support row [N s/m]."""
    eta: float
    """The platform's loss factor [-]."""


def _rows(modal: ModalResult, damping: Damping) -> _Rows:
    system = modal.system
    rows = [np.eye(6)]
    rows += [point_transform(system.points[p]) for p in system.points]
    g_sup = np.einsum(
        "nja,njk->nak", system.rotations, point_transform(system.positions)
    )
    rows += list(g_sup)
    b = np.concatenate(rows)
    n_pts, n_sup = len(system.points), len(system.support_names)
    f_rows = system.k.reshape(-1)[:, None] * g_sup.reshape(-1, 6)
    if system.air is not None:  # an air spring's force follows its valve's pressure
        f_rows = air.force_rows(system).reshape(-1, 6)
    f_phi = (f_rows @ modal.modes.shapes).T
    loss_phi = None
    if system.dynamic:  # elastomer mounts: each mode's stiffness at its frequency
        f_phi = f_phi + ae.table_force_rows(modal)
        loss_phi = _table_loss_rows(modal, g_sup.reshape(-1, 6))
    return _Rows(
        b_phi=(b @ modal.modes.shapes).T,
        points=slice(6, 6 + 3 * n_pts),
        supports=slice(6 + 3 * n_pts, 6 + 3 * n_pts + 3 * n_sup),
        f_phi=f_phi,
        loss_phi=loss_phi,
        c=system.c.reshape(-1),
        eta=float(damping.eta or 0.0),
    )


def _table_loss_rows(modal: ModalResult, g_rows: np.ndarray) -> np.ndarray:
    """Loss force of each support row per unit modal coordinate (n_modes, 3 n).

    ``Im k(f_j)`` (the tables' ``k ratio loss`` at mode j's own frequency,
    0 on axes without a table) times the mode's stroke of the row.
    """
    _, info = ae.mode_info(modal)
    system = modal.system
    strokes = g_rows @ modal.modes.shapes  # (3 n, n_modes)
    out = np.zeros((strokes.shape[1], strokes.shape[0]))
    for j, f in enumerate(info.frequency_hz):
        if not f > 0:
            continue
        k = [
            support_stiffness(system, i, [f]).imag[0]
            for i in range(len(system.support_names))
        ]
        out[j] = np.concatenate(k) * strokes[:, j]
    return out


@dataclass
class _Direction:
    """One loaded direction's spectra per mode and combined peaks."""

    sa: np.ndarray
    sd: np.ndarray
    modal_peak: np.ndarray
    displacement: np.ndarray
    acceleration: np.ndarray
    force: np.ndarray
    base: np.ndarray
    beyond: bool
    warnings: list[str]


def _warn_modes(
    modal: ModalResult, rigid: np.ndarray, gamma: np.ndarray, directions: tuple
) -> list[str]:
    """Loaded directions short of mass, free modes the floor moves."""
    eff = gamma**2 / modal.system.mass
    scale = np.max(np.abs(gamma), initial=0.0)
    warnings = []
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
                f"mode {j + 1} ({modal.modes.labels[j]}) is free (0 Hz) and the "
                f"floor moves it along {d}: its response is unbounded (inf)"
            )
    return warnings


def _unbounded_rows(
    modal: ModalResult, rows: _Rows, free_moved: np.ndarray
) -> np.ndarray:
    """Rows that a free mode the floor moves really moves (not its round-off)."""
    n_rows = rows.b_phi.shape[1]
    if not np.any(free_moved):
        return np.zeros(n_rows, dtype=bool)
    length = modal.constraints.length if modal.constraints is not None else 1.0
    length = float(length) if length and np.isfinite(length) else 1.0
    # a component below 1e-9 of the free mode's largest motion is none
    phi = modal.modes.shapes[:, free_moved]
    size = np.maximum(
        np.max(np.abs(phi[:3]), axis=0),
        length * np.max(np.abs(phi[3:]), axis=0),
    )  # each free mode's largest motion [m], rotations at the layout's length
    row_scale = np.ones(n_rows)
    row_scale[3:6] = 1.0 / length  # the rotation rows are in rad
    tol = 1e-9 * size[:, None] * row_scale[None, :]
    return np.asarray(np.any(np.abs(rows.b_phi[free_moved]) > tol, axis=0))


def _direction(
    modal: ModalResult,
    rows: _Rows,
    spectrum: SpectrumLike,
    i: int,
    zeta_s: np.ndarray,
    rigid: np.ndarray,
    gamma: np.ndarray,
    rho: np.ndarray | None,
) -> _Direction:
    """Spectral values and combined peaks of one loaded direction ``i``."""
    omega, system = modal.modes.omega, modal.system
    live = ~rigid
    period = np.where(rigid, np.inf, 2.0 * np.pi / np.where(rigid, 1.0, omega))
    scale = np.max(np.abs(gamma), initial=0.0)
    loaded = np.abs(gamma[:, i]) > 1e-9 * scale  # modes this direction moves
    read = live & loaded
    s_a = np.full(len(omega), np.nan)  # not read: the mode is not loaded
    s_a[read] = spectrum.sa(period[read], zeta_s[read])
    used = np.where(read, s_a, 0.0)
    s_d = np.where(read, used / np.where(live, omega, 1.0) ** 2, 0.0)
    free_moved = rigid & loaded
    q = np.where(read, gamma[:, i] * s_d, 0.0)
    u_modal = rows.b_phi * q[:, None]
    a_modal = rows.b_phi * (gamma[:, i] * used)[:, None]
    unbounded = _unbounded_rows(modal, rows, free_moved)
    comb_u = np.where(unbounded, np.inf, combine_modes(u_modal[live], rho))
    # support forces: the spring part and the dissipative part (loss
    # factor and dampers), a quarter period apart in each mode
    stroke_modal = u_modal[live][:, rows.supports]
    w_live = omega[live][:, None]
    spring = rows.f_phi[live] * q[live][:, None]
    elastic = combine_modes(spring, rho)
    lossy = rows.eta * spring + stroke_modal * w_live * rows.c[None, :]
    if rows.loss_phi is not None:  # the mounts' own loss, at each mode's frequency
        lossy = lossy + rows.loss_phi[live] * q[live][:, None]
    dissipative = combine_modes(lossy, rho)
    force = np.hypot(elastic, dissipative)
    # axes that pass a force at all
    carries = np.any(rows.f_phi != 0, axis=0) | (rows.c > 0)
    force = np.where(unbounded[rows.supports] & carries, np.inf, force)
    base, warnings = _base_shear(
        modal, spectrum, i, q, zeta_s, read, gamma, rho, rows.eta
    )
    if np.any(np.isinf(force)):  # an unbounded support force reaches the floor
        inf_rows = np.flatnonzero(np.isinf(force))
        axes = system.rotations[inf_rows // 3, :, inf_rows % 3]  # body axes
        base = np.where(np.any(np.abs(axes) > 1e-12, axis=0), np.inf, base)
    return _Direction(
        sa=s_a,
        sd=np.where(free_moved, np.inf, np.where(read, s_d, np.nan)),
        modal_peak=np.where(free_moved, np.inf, q),
        displacement=comb_u,
        acceleration=combine_modes(a_modal[live], rho),
        force=force,
        base=base,
        beyond=bool(np.any(beyond_code_range(period[read]))),
        warnings=warnings + _table_warnings(spectrum, period, zeta_s, read),
    )


def _base_shear(
    modal: ModalResult,
    spectrum: SpectrumLike,
    i: int,
    q: np.ndarray,
    zeta_s: np.ndarray,
    read: np.ndarray,
    gamma: np.ndarray,
    rho: np.ndarray | None,
    eta: float,
) -> tuple[np.ndarray, list[str]]:
    """Combined force of all supports on the floor along x, y, z [N].

    From a record (a spectrum with ``sa_absolute``): each mode's inertia
    force ``(M phi_j)_xyz Gamma_j max|u'' + a_g|``, exact for the mode's
    oscillator. Otherwise the spring part ``K u_j`` and the dissipative part
    (loss factor and dampers, ``omega_j`` times theirs) of each mode are
    combined over the modes separately and then by SRSS: for a classically
    damped mode ``sqrt(1 + 4 zeta^2)`` times the spring part, which is low
    for heavy damping (warned above :data:`HEAVY_DAMPING`).
    """
    omega, shapes = modal.modes.omega, modal.modes.shapes
    live = ~modal.modes.rigid & (omega > 0)
    exact = getattr(spectrum, "sa_absolute", None)
    if exact is not None:
        sa_abs = np.zeros(len(omega))
        sa_abs[read] = exact(
            2.0 * np.pi / omega[read], zeta_s[read]
        )  # read modes are live
        inertia = (modal.mass_matrix @ shapes) * (gamma[:, i] * sa_abs)[None, :]
        return combine_modes(inertia[:3, live].T, rho), []
    u_live = shapes[:, live] * q[live]  # (6, n_live) modal displacements
    k_mat = modal.stiffness_matrix
    base_el = combine_modes((k_mat @ u_live)[:3].T, rho)
    lossy = eta * k_mat @ u_live + modal.damping_matrix @ (u_live * omega[live])
    base_diss = combine_modes(lossy[:3].T, rho)
    warnings = []
    heavy = read & (zeta_s > HEAVY_DAMPING)
    if np.any(heavy) and np.any(base_diss > 0):
        warnings.append(
            f"modes damped above {100 * HEAVY_DAMPING:g} % "
            f"(up to {100 * float(np.max(zeta_s[heavy])):.3g} %): the base shear "
            "and support forces take the damper part as sqrt(1 + 4 zeta^2) of "
            "the spring part, which is low for heavy damping (26 % at T = 4 s, "
            "zeta = 0.3 against a time history; see docs/seismic.md); "
            "a record spectrum (code: record) gives the exact base shear"
        )
    return np.hypot(base_el, base_diss), warnings


def _table_warnings(
    spectrum: SpectrumLike, period: np.ndarray, zeta_s: np.ndarray, read: np.ndarray
) -> list[str]:
    """A table scaled by eta on its rising branch is low: say for which modes."""
    if not isinstance(spectrum, TableSpectrum):
        return []
    peak_t = float(spectrum.periods_s[int(np.argmax(spectrum.sa_m_s2))])
    rising = read & (period < peak_t) & (zeta_s > spectrum.damping)
    if not np.any(rising):
        return []
    ratio = damping_correction(zeta_s[rising]) / damping_correction(spectrum.damping)
    modes = ", ".join(str(j + 1) for j in np.flatnonzero(rising))
    return [
        f"mode(s) {modes} damped more than the table's "
        f"{100 * spectrum.damping:g} % are read on its rising branch (below "
        f"its peak at {peak_t:g} s), where scaling by eta(zeta) / eta("
        f"{100 * spectrum.damping:g} %) = {float(np.min(ratio)):.3g} lowers "
        "the ordinate more than damping does (towards T = 0 it does nothing): "
        f"Sa may be up to {100 * (1 - float(np.min(ratio))):.3g} % low there "
        "(see docs/seismic.md)"
    ]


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
    modal = ae.ensure(modal)  # elastomer mounts: modes at their own frequencies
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
    warnings += _warn_modes(modal, rigid, gamma, directions)
    rows = _rows(modal, damping)
    live = ~rigid
    rho = (
        cqc_correlation(omega[live], zeta_s[live])
        if case.combination == "CQC"
        else None
    )
    with np.errstate(over="ignore", invalid="ignore"):  # absurd magnitudes: inf
        per = {
            d: _direction(
                modal,
                rows,
                case.spectra[d],
                DIRECTIONS.index(d),
                zeta_s,
                rigid,
                gamma,
                rho,
            )
            for d in directions
        }
    for w in dict.fromkeys(w for r in per.values() for w in r.warnings):
        warnings.append(w)
    if any(r.beyond for r in per.values()) and case.description.get("code") in (
        "EC8",
        "P100",
    ):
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

    def both(attr: str) -> np.ndarray:
        peaks = np.array([getattr(r, attr) for r in per.values()])
        return _no_nan(combine_directions(peaks, rule), warnings)

    u_all, a_all = both("displacement"), both("acceleration")
    f_all, base_all = both("force"), both("base")
    sl_pts, sl_sup = rows.points, rows.supports
    points = {
        p: {
            "relative_displacement": u_all[sl_pts][3 * k : 3 * k + 3],
            "absolute_acceleration": a_all[sl_pts][3 * k : 3 * k + 3],
        }
        for k, p in enumerate(system.points)
    }
    supports = {
        s: {
            "deformation": u_all[sl_sup][3 * k : 3 * k + 3],
            "force": f_all[3 * k : 3 * k + 3],
        }
        for k, s in enumerate(system.support_names)
    }
    notes += _notes(case, directions, rule, bool(system.dynamic))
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
        effective_mass_fraction=gamma**2 / system.mass,
        sa_m_s2={d: r.sa for d, r in per.items()},
        sd_m={d: r.sd for d, r in per.items()},
        modal_peak={d: r.modal_peak for d, r in per.items()},
        relative_displacement=u_all[:6],
        absolute_acceleration=a_all[:6],
        points=points,
        supports=supports,
        base_shear_n=base_all,
        warnings=[*modal.warnings, *warnings],
        notes=notes,
        direction_force={d: _by_support(r.force) for d, r in per.items()},
        static_load=None if modal.reactions is None else np.array(modal.reactions),
    )


def _by_support(force: np.ndarray) -> np.ndarray:
    """Support rows (3 n,) as (n, 3), an undefined peak unbounded."""
    return np.where(np.isnan(force), np.inf, force).reshape(-1, 3)


def _no_nan(values: np.ndarray, warnings: list[str]) -> np.ndarray:
    """An undefined peak (overflow of absurd magnitudes) is unbounded, never NaN."""
    bad = np.isnan(values)
    if np.any(bad):
        text = (
            "the response overflows double precision (check the magnitudes of "
            "the spectrum or record and of the platform): shown as unbounded"
        )
        if text not in warnings:
            warnings.append(text)
    return np.where(bad, np.inf, values)


def _notes(
    case: SeismicCase, directions: tuple[str, ...], rule: str, dynamic: bool = False
) -> list[str]:
    notes = [ae.MODAL_APPROXIMATION_NOTE] if dynamic else []
    if len(directions) > 1:
        notes.append(
            f"directions {', '.join(directions)} combined by {rule}"
            + (
                " (1.0 of one direction with 0.3 of the others, the worst)"
                if rule == "100-30"
                else ""
            )
        )
    exact = all(
        getattr(s, "sa_absolute", None) is not None for s in case.spectra.values()
    )
    parts = (
        "the spring part and the damper part of each mode (a quarter period "
        "apart) are combined over the modes separately, then by the square "
        "root of the sum of squares"
    )
    if exact:
        notes.append(
            f"support forces: {parts}; base shear: each mode's inertia force "
            "from the record's peak absolute acceleration (exact for the "
            "mode's oscillator)"
        )
    else:
        notes.append(f"support forces and base shear: {parts}")
    return notes
