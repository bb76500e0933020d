"""Modal analysis of a design: the library call behind ``eli-vib modal``.

The :class:`ModalResult` is also what every check reads; it builds the
harmonic response model once, on first use, and shares it.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np

from eli_vib import STANDARD_GRAVITY
from eli_vib.design import NO_DAMPING, Damping, Design, System
from eli_vib.physics.closed_form import from_system
from eli_vib.physics.frf import ResponseModel, response_model
from eli_vib.physics.modal import (
    CLUSTER_RTOL,
    Constraints,
    Modes,
    dof_groups,
    solve_modes,
)
from eli_vib.physics.rigid_body import (
    matrices,
    static_deflection,
    support_constraints,
    support_reactions,
)

TENSION_TOL = 1e-9
"""Reactions below -TENSION_TOL x (weight) count as tension."""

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


@dataclass(frozen=True)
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
    """The supports as constraint rows (free directions, by geometry)."""

    @cached_property
    def ground_cache(self) -> dict[tuple[Any, ...], Any]:
        """Responses to unit floor motion, shared by the ground checks."""
        return {}

    @cached_property
    def response_model(self) -> ResponseModel:
        """Harmonic response model (support dampers plus ``damping``), built once."""
        return response_model(
            self.mass_matrix,
            self.stiffness_matrix,
            self.damping_matrix,
            zeta=self.damping.zeta,
            eta=self.damping.eta,
            constraints=self.constraints,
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
    m, k, c = matrices(system)
    constraints = support_constraints(system)
    modes = solve_modes(m, k, constraints)
    groups = dof_groups(m, k)
    warnings: list[str] = []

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

    weight = system.mass * STANDARD_GRAVITY
    gravity = np.zeros(6)
    gravity[2] = -weight
    q0: np.ndarray | None
    reactions: np.ndarray | None
    try:
        q0 = static_deflection(
            k,
            gravity,
            free=modes.shapes[:, modes.rigid],
            mass=m,
            length=constraints.length,
        )
        reactions = support_reactions(system, q0)
    except ValueError:
        q0 = reactions = None
        warnings.append(
            "no static equilibrium under gravity: the supports leave the body "
            "free to fall; static deflection and support loads are not reported"
        )
    if q0 is not None:
        warnings += _static_warnings(system, q0)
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
    )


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
