"""Modal analysis of a design: the library call behind ``eli-vib modal``.

The :class:`ModalResult` is also what every check reads; it builds the
harmonic response model once, on first use, and shares it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis import stability as stab
from eli_vib.design import NO_DAMPING, Damping, Design, System
from eli_vib.physics.closed_form import from_system
from eli_vib.physics.gravity import geometric_stiffness, load_factor
from eli_vib.physics.modal import (
    CLUSTER_RTOL,
    Constraints,
    Modes,
    dof_groups,
    free_directions,
    solve_modes,
)
from eli_vib.physics.rigid_body import (
    matrices,
    static_deflection,
    support_constraints,
    support_reactions,
)

if TYPE_CHECKING:  # imported on use: only a platform with stiffness tables
    from eli_vib.physics.elastomer import DynamicModes
if TYPE_CHECKING:  # imported on use: air springs; a response (not modal alone)
    from eli_vib.physics.air import ValveSummary
    from eli_vib.physics.frf import ResponseModel

TENSION_TOL = 1e-9
"""Reactions below -TENSION_TOL x (weight) count as tension."""

UNSTABLE_WARNING = "the platform is statically unstable under its weight"
"""How the warning of an unstable platform starts (``check`` leaves it out:
its stability check says it)."""
SMALL_TILT = 0.01
"""Static tilt under gravity beyond which small rotations no longer hold [rad]."""
SMALL_SAG = 0.10
"""Static sag, as a fraction of the CM height above the supports, beyond which
the linear model is doubtful [-]."""
LARGE_SAG = 1.0
"""Static sag that suggests stiffnesses typed in N/mm instead of N/m [m]."""

# The paper's pulsations by DOF group: (X, phi_y) -> p1, p2; (Y, phi_x) ->
# p3, p4; Z -> p5; phi_z -> p6.
_PAPER_GROUPS = {
    (0, 4): ("p1", "p2"),
    (1, 3): ("p3", "p4"),
    (2,): ("p5",),
    (5,): ("p6",),
}


@dataclass(frozen=True, eq=False)
class ModalResult:
    """Everything ``eli-vib modal`` reports about a platform."""

    system: System
    mass_matrix: np.ndarray
    stiffness_matrix: np.ndarray
    damping_matrix: np.ndarray
    modes: Modes
    groups: list[list[int]]
    static_deflection: np.ndarray | None
    """Static displacement under gravity, or None without equilibrium."""
    reactions: np.ndarray | None
    """Static reaction of each support along its own axes [N]."""
    closed_form: dict[str, float | None] | None
    """The paper's closed forms (symmetric layout only)."""
    paper_names: tuple[str | None, ...]
    """For each numeric mode, the paper's pulsation it matches (p1 ... p6)."""
    warnings: list[str] = field(default_factory=list)
    damping: Damping = NO_DAMPING
    """Modal or structural damping besides the support dampers."""
    constraints: Constraints | None = None
    """The supports as constraint rows (free directions, by geometry), with
    the load stiffness when the modes include it."""
    elastic_stiffness: np.ndarray | None = None
    """Stiffness of the supports alone (``stiffness_matrix`` is the total)."""
    gravity_matrix: np.ndarray | None = None
    """Load (geometric) stiffness of the static support forces, 6x6, whether
    or not the modes include it (``system.gravity_stiffness``)."""
    stability: stab.Stability | None = None
    """Stability under the weight (None without static equilibrium)."""
    valves: tuple[ValveSummary, ...] = ()
    """The levelling valves of the air springs: members, load, pressure."""
    elastomer: DynamicModes | None = None
    """With stiffness tables: how each mode was found at its own frequency
    (static frequencies, loss factors, convergence); None without."""

    @cached_property
    def ground_cache(self) -> dict[tuple[Any, ...], Any]:
        """Responses to unit floor motion, shared by the ground checks."""
        return {}

    @cached_property
    def response_model(self) -> ResponseModel:
        """Harmonic response model (support dampers plus ``damping``), built once.

        With stiffness tables, the direct complex solve at each frequency
        (:mod:`eli_vib.physics.elastomer_frf`).
        """
        if self.system.dynamic:
            # deferred: only a platform with stiffness tables needs it
            from eli_vib.physics.elastomer_frf import dynamic_response_model

            return dynamic_response_model(
                self.system,
                self.mass_matrix,
                self.stiffness_matrix
                if self.elastic_stiffness is None
                else self.elastic_stiffness,
                self.gravity_matrix if self.system.gravity_stiffness else None,
                self.damping_matrix,
                self.modes,
                None if self.elastomer is None else self.elastomer.loss,
                zeta=self.damping.zeta,
                eta=self.damping.eta,
                constraints=self.constraints,
            )
        from eli_vib.physics.frf import response_model  # deferred: modal needs none

        return response_model(
            self.mass_matrix,
            self.stiffness_matrix,
            self.damping_matrix,
            zeta=self.damping.zeta,
            eta=self.damping.eta,
            constraints=self.constraints,
            gravity=self.gravity_matrix if self.system.gravity_stiffness else None,
        )


def modal(design: Design) -> ModalResult:
    """Modal analysis of a design (see :func:`analyse`), with its input warnings."""
    result = analyse(design.system, design.damping)
    return replace(result, warnings=[*design.warnings, *result.warnings])


def analyse(system: System, damping: Damping = NO_DAMPING) -> ModalResult:
    """Modes, DOF groups, static state and closed forms of a platform.

    Parameters
    ----------
    system : System
        Solver-ready platform.
    damping : Damping, optional
        Damping besides the support dampers (used by the response model).

    Returns
    -------
    ModalResult
    """
    m, k_e, c = matrices(system)
    constraints = support_constraints(system)
    # the directions the supports leave free, by geometry: the statics need
    # them before the modes (whose stiffness holds the statics' load term)
    free = free_directions(constraints, list(range(6)))
    weight = system.mass * STANDARD_GRAVITY
    warnings: list[str] = []
    q0: np.ndarray | None
    reactions: np.ndarray | None
    try:
        q0, reactions = static_state(system, m, k_e, constraints, free)
    except ValueError:
        q0 = reactions = None
    k_g = np.zeros((6, 6)) if reactions is None else load_stiffness(system, reactions)
    k = k_e
    if system.gravity_stiffness and np.any(k_g):
        k = k_e + k_g
        constraints = replace(constraints, load=k_g)
    modes = solve_modes(m, k, constraints)
    groups = dof_groups(m, k)
    stability = None
    if reactions is not None:
        stability = assess(system, free, modes, k_e, k_g, m, constraints)
    info = None
    if system.dynamic:  # elastomer mounts: each mode at its own frequency
        # deferred: only a platform with stiffness tables needs it
        from eli_vib.physics.elastomer import dynamic_modes

        eta = float(damping.eta or 0.0)
        modes, info = dynamic_modes(system, m, k, constraints, modes, k_e, eta)
    warnings += _mode_warnings(modes)
    if info is not None:
        warnings += info.notes
    if q0 is None:
        warnings.append(
            "no static equilibrium under gravity: the supports leave the body "
            "free to fall; static deflection and support loads are not reported"
        )
    else:
        warnings += _static_warnings(system, q0)
    if stability is not None:
        warnings += _stability_warnings(system, stability)
    if reactions is not None and system.load_rating is not None:
        # deferred: only a platform with load ratings needs it
        from eli_vib.analysis.loads import rating_doubts

        warnings += rating_doubts(system, reactions)
    warnings += _damping_warnings(modes, c)
    if reactions is not None:
        for name, r in zip(system.support_names, reactions, strict=True):
            if r[2] < -TENSION_TOL * weight:
                warnings.append(
                    f"support '{name}' is in tension under gravity "
                    f"({r[2]:.4g} N along its own z axis)"
                )

    closed = None
    paper: list[str | None] = [None] * 6
    if system.symmetric is not None:
        try:
            closed = from_system(system)
        except (ArithmeticError, ValueError):
            closed = None
            warnings.append(
                "the paper's closed forms could not be evaluated for these "
                "magnitudes (out of floating-point range); numeric results only"
            )
        if closed is not None:
            paper = _paper_names(modes, groups)
    return ModalResult(
        system=system,
        mass_matrix=m,
        stiffness_matrix=k,
        damping_matrix=c,
        modes=modes,
        groups=groups,
        static_deflection=q0,
        reactions=reactions,
        closed_form=closed,
        paper_names=tuple(paper),
        warnings=warnings,
        damping=damping,
        constraints=constraints,
        elastic_stiffness=k_e,
        gravity_matrix=k_g,
        stability=stability,
        elastomer=info,
        valves=_valves(system) if q0 is not None else (),
    )


def _valves(system: System) -> tuple[ValveSummary, ...]:
    """The levelling valves' summary (none without air springs)."""
    if system.air is None:
        return ()
    import eli_vib.physics.air as air  # deferred: air springs only

    return air.valve_summary(system)


def static_state(
    system: System,
    m: np.ndarray,
    k_e: np.ndarray,
    constraints: Constraints,
    free: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Static displacement under gravity and the supports' reactions (own axes).

    Raises
    ------
    ValueError
        Without static equilibrium (the weight acts along a free direction).
    """
    if system.air is not None:  # levelled by its valves: no sag
        import eli_vib.physics.air as air  # deferred: air springs only

        return air.levelled_statics(system)
    gravity = np.zeros(6)
    gravity[2] = -system.mass * STANDARD_GRAVITY
    q0 = static_deflection(k_e, gravity, free=free, mass=m, length=constraints.length)
    return q0, support_reactions(system, q0)


def load_stiffness(system: System, reactions: np.ndarray) -> np.ndarray:
    """Load stiffness of the static reactions (own axes) at the load points."""
    forces = np.einsum("nij,nj->ni", system.rotations, reactions)
    return geometric_stiffness(system.positions, forces)


def system_load_factor(system: System) -> float:
    """The load factor of a platform from scratch (for the advice searches)."""
    try:  # a moved layout may have no levelled equilibrium (air springs)
        m, k_e, _ = matrices(system)
        constraints = support_constraints(system)
        free = free_directions(constraints, list(range(6)))  # as in analyse
        _, reactions = static_state(system, m, k_e, constraints, free)
    except ValueError:
        return math.nan
    k_g = load_stiffness(system, reactions)
    return float(load_factor(k_e, k_g, free if free.shape[1] else None))


def assess(
    system: System,
    free: np.ndarray,
    modes: Modes,
    k_e: np.ndarray,
    k_g: np.ndarray,
    m: np.ndarray,
    constraints: Constraints,
) -> stab.Stability:
    """Stability of a platform: load factor, diverging motions, advice.

    ``free`` spans the directions the supports leave free; ``modes`` are the
    platform's (with the load stiffness when ``system.gravity_stiffness``).
    """
    factor = float(load_factor(k_e, k_g, free if free.shape[1] else None))
    total = modes if constraints.load is not None else None
    if total is None and factor <= 1.0:
        # name the diverging motions even when the modes leave gravity out
        total = solve_modes(m, k_e + k_g, replace(constraints, load=k_g))
    unstable = () if total is None else stab.unstable_modes(total)
    lowering = 0.0
    if total is not None:
        lowering = stab.lowering(stab.frequencies_hz(m, k_e), total)
    stable = factor > 1.0 and not unstable
    height = spacing = None
    if factor < stab.ADVICE_BELOW:
        height = stab.critical_height(system, system_load_factor, factor)
        spacing = stab.critical_spacing(system, system_load_factor, factor)
    return stab.Stability(
        gravity_stiffness=system.gravity_stiffness,
        stable=stable,
        load_factor=factor,
        unstable_modes=unstable,
        lowering=lowering,
        stiffness_factor=1.0 / factor if factor > 0 else math.inf,
        height_m=stab.cm_height(system),
        critical_height_m=height,
        spacing_m=stab.footprint_width(system.positions),
        critical_spacing_factor=spacing,
    )


def _mode_warnings(modes: Modes) -> list[str]:
    """Free modes and (nearly) repeated frequencies."""
    warnings = []
    free = np.flatnonzero(modes.rigid)
    if free.size:
        listing = ", ".join(f"{i + 1} ({modes.labels[i]})" for i in free)
        warnings.append(
            f"the supports leave {free.size} direction{'s' if free.size > 1 else ''} "
            f"free: mode{'s' if free.size > 1 else ''} {listing} "
            f"{'are' if free.size > 1 else 'is a'} 0 Hz rigid-body mode"
            f"{'s' if free.size > 1 else ''}"
        )
    for cluster in modes.repeated:
        listing = ", ".join(f"{j + 1} ({modes.labels[j]})" for j in cluster)
        f_hz = float(np.mean(modes.frequency_hz[list(cluster)]))
        warnings.append(
            f"modes {listing} have (nearly) repeated frequencies ({f_hz:.6g} Hz, "
            f"within {CLUSTER_RTOL:g} relative): any combination of them is a "
            "mode; the shapes reported are the ones aligned with the DOF axes"
        )
    return warnings


def _stability_warnings(system: System, s: stab.Stability) -> list[str]:
    """Instability under the weight, and the air-mount spacing rule."""
    out = []
    if not s.stable:
        motions = ", ".join(
            f"mode {u.mode} ({u.label}, diverging at {u.growth_rate:.3g} 1/s)"
            for u in s.unstable_modes
        )
        out.append(
            f"{UNSTABLE_WARNING}: load factor "
            f"{s.load_factor:.3g} (it tips at {s.load_factor:.3g} x its weight)"
            + (f"; {motions}" if motions else "")
            + f"; it {s.advice()}"
        )
    h = s.height_m
    if h is not None and s.spacing_m is not None and s.spacing_m < stab.CM_RULE * h:
        out.append(
            f"the narrowest support spacing, {s.spacing_m:.3g} m, is less than "
            f"{stab.CM_RULE:g} x the {h:.3g} m height of the centre of mass above "
            "the supports (the usual rule for air mounts): a high centre of mass "
            "rocks and can tip; widen the supports or lower the centre of mass"
        )
    return out


def _static_warnings(system: System, q0: np.ndarray) -> list[str]:
    """Where the static state leaves the model's small-displacement assumption."""
    out = []
    tilt = float(np.max(np.abs(q0[3:5])))
    if tilt > SMALL_TILT:
        out.append(
            f"the static tilt under gravity, {tilt:.3g} rad, is beyond small "
            f"rotations ({SMALL_TILT:g} rad): the linear model does not hold; check "
            "the stiffnesses and the support positions"
        )
    sag = -float(q0[2])
    height = -float(np.min(system.positions[:, 2], initial=0.0))
    if sag > LARGE_SAG:
        out.append(
            f"the static sag under gravity is {sag:.3g} m: are the stiffnesses in "
            "N/m (not N/mm)?"
        )
    elif height > 0 and sag > SMALL_SAG * height:
        out.append(
            f"the static sag under gravity, {sag:.3g} m, is more than "
            f"{100 * SMALL_SAG:g} % of the {height:.3g} m height of the centre of "
            "mass above the supports: the linear model is doubtful"
        )
    return out


def _damping_warnings(modes: Modes, c: np.ndarray) -> list[str]:
    """Support dampers that overdamp every mode (units typed wrong?)."""
    live = ~modes.rigid & (modes.omega > 0)
    if not np.any(c) or not np.any(live):
        return []
    phi = modes.shapes[:, live]
    zeta = np.diag(phi.T @ c @ phi) / (2.0 * modes.omega[live])
    if np.all(zeta >= 1.0):
        return [
            f"the support dampers give a damping ratio of at least 1 in every mode "
            f"(lowest {float(np.min(zeta)):.3g}): every mode is overdamped; check "
            "that support damping is in N s/m"
        ]
    return []


def _paper_names(modes: Modes, groups: list[list[int]]) -> list[str | None]:
    """Match each numeric mode to the paper's p1 ... p6 by its DOF group."""
    names: list[str | None] = [None] * len(modes.omega)
    for dofs, pnames in _PAPER_GROUPS.items():
        in_group = [
            j
            for j in range(len(modes.omega))
            if np.sum(modes.energy[j, list(dofs)]) > 0.5
        ]
        # The pair must be a decoupled group, or split into single DOFs (h = 0).
        touching = [g for g in groups if set(g) & set(dofs)]
        closed = all(set(g) <= set(dofs) for g in touching)
        if len(in_group) == len(pnames) and closed:
            for j, pn in zip(
                sorted(in_group, key=lambda j: modes.omega[j]), pnames, strict=True
            ):
                names[j] = pn
    return names
