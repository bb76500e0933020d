"""Analytic sensitivities of the natural frequencies: ``eli-vib modal --sensitivity``.

For mass-normalised modes (``phi^T M phi = 1``) and ``K phi = omega^2 M phi``,

    d omega^2 / dp = phi^T (dK/dp - omega^2 dM/dp) phi,
    df / dp = phi^T (dK/dp - omega^2 dM/dp) phi / (4 pi omega)

(Fox and Kapoor, 1968), and the elasticity ``(p / f) df/dp`` (the percent
change of the frequency per percent of the parameter). The derivative
matrices of each input are exact: a support's stiffness enters ``K`` as
``w b b^T``, its position through ``G(r) = [I, -[r]x]`` (linear in r), the
mass and inertia through ``M``. With ``gravity_stiffness`` the modes are
those of ``K_e + K_g`` and ``dK/dp`` has the load stiffness's part too:
``K_g = sum_i (F_i . r_i) I - sym(F_i r_i^T)`` (rotations) with the static
support forces ``F_i = -S_i (X + phi x r_i)``, ``S_i = R_i diag(k_i) R_i^T``,
of the elastic statics ``K_e q = -m g e_z``; so ``dq = K_e^+ (df - dK_e q)``,
``dF_i = -(dS_i u_i + S_i du_i)`` with ``du_i = dX + dphi x r_i + phi x dr_i``,
and ``dK_g = sum_i (dF_i . r_i + F_i . dr_i) I - sym(dF_i r_i^T + F_i dr_i^T)``
(the mass moves ``f``, a stiffness ``S_i``, a position ``r_i`` and ``K_e``).
A free mode has no frequency to move, and
the frequencies of a cluster of repeated modes are not differentiable (their
derivative depends on the direction of the change): both are reported as
undefined (nan).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis.modal import ModalResult, analyse
from eli_vib.analysis.study import case_system
from eli_vib.design import StudyBase, StudyParameter, System
from eli_vib.physics.rigid_body import point_transform, skew

INERTIA_ENTRIES = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))
SYMMETRIC_SIGNS = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)


@dataclass(frozen=True)
class Sensitivity:
    """Derivatives of the six frequencies with respect to each input."""

    parameters: list[str]
    values: np.ndarray
    """(P,) the inputs' values."""
    dfrequency_dp: np.ndarray
    """(P, 6) [Hz per unit of the input]; nan where undefined."""
    elasticity: np.ndarray
    """(P, 6) ``(p / f) df/dp`` [-]; nan where undefined."""
    undefined: list[str] = field(default_factory=list)
    """Why some modes have no derivative."""


def _support_stiffness(
    system: System, i: int, axis: int, rotational: bool
) -> np.ndarray:
    """``dK`` of one support's stiffness along one of its own axes."""
    e = system.rotations[i][:, axis]  # the support's axis in body axes
    b = np.zeros(6)
    if rotational:
        b[3:] = e
    else:
        b = point_transform(system.positions[i]).T @ e
    return np.outer(b, b)


def _support_position(system: System, i: int, coord: int) -> np.ndarray:
    """``dK`` of one coordinate of one support's position."""
    g = point_transform(system.positions[i])  # (3, 6)
    dg = np.zeros((3, 6))
    unit = np.zeros(3)
    unit[coord] = 1.0
    dg[:, 3:] = -skew(unit)
    rot = system.rotations[i]
    s = rot @ np.diag(system.k[i]) @ rot.T
    half = dg.T @ s @ g
    return half + half.T


def _changes(system: System, p: StudyParameter) -> tuple[np.ndarray, np.ndarray, float]:
    """``dS_i`` (n, 3, 3), ``dr_i`` (n, 3) and ``dm`` of one input (the statics)."""
    n = len(system.positions)
    ds = np.zeros((n, 3, 3))
    dr = np.zeros((n, 3))
    dmass = 0.0
    if p.target == "mass":
        dmass = 1.0
    elif p.target == "k":
        for i in p.supports:
            e = system.rotations[i][:, p.component]
            ds[i] = np.outer(e, e)
    elif p.target == "position":
        dr[list(p.supports), p.component] = 1.0
    elif p.target in ("a", "b"):
        col = 0 if p.target == "a" else 1
        dr[:4, col] = SYMMETRIC_SIGNS[:, col]
    elif p.target == "h":
        dr[:4, 2] = -1.0
    return ds, dr, dmass


def load_derivative(
    modal: ModalResult, p: StudyParameter, dk_elastic: np.ndarray
) -> np.ndarray:
    """``dK_g/dp`` of the weight's load stiffness (6 x 6; see the module doc)."""
    system = modal.system
    q = modal.static_deflection
    k_e = modal.elastic_stiffness
    assert q is not None and k_e is not None
    ds, dr, dmass = _changes(system, p)
    df = np.zeros(6)
    df[2] = -dmass * STANDARD_GRAVITY
    # min-norm where the supports leave a direction free (it carries no force)
    dq = np.linalg.lstsq(k_e, df - dk_elastic @ q, rcond=1e-12)[0]
    r = system.positions
    s_mat = np.einsum("nia,na,nja->nij", system.rotations, system.k, system.rotations)
    u = q[:3] + np.cross(q[3:], r)
    du = dq[:3] + np.cross(dq[3:], r) + np.cross(q[3:], dr)
    f = -np.einsum("nij,nj->ni", s_mat, u)
    dfi = -np.einsum("nij,nj->ni", ds, u) - np.einsum("nij,nj->ni", s_mat, du)
    outer = np.einsum("ni,nj->ij", dfi, r) + np.einsum("ni,nj->ij", f, dr)
    out = np.zeros((6, 6))
    out[3:, 3:] = np.trace(outer) * np.eye(3) - 0.5 * (outer + outer.T)
    return out


def derivative_matrices(
    system: System, p: StudyParameter, radii: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """``(dM/dp, dK_e/dp)`` of one input (6 x 6 each), the elastic stiffness."""
    dm = np.zeros((6, 6))
    dk = np.zeros((6, 6))
    if p.target == "mass":
        dm[:3, :3] = np.eye(3)
        if radii is not None:  # the inertia follows the mass: J = m r^2
            dm[3:, 3:] = np.diag(radii**2)
    elif p.target == "radius":
        assert radii is not None
        dm[3 + p.component, 3 + p.component] = 2.0 * system.mass * radii[p.component]
    elif p.target == "inertia":
        a, b = INERTIA_ENTRIES[p.component]
        dm[3 + a, 3 + b] = dm[3 + b, 3 + a] = 1.0
    elif p.target in ("k", "kr"):
        for i in p.supports:
            dk += _support_stiffness(system, i, p.component, p.target == "kr")
    elif p.target == "position":
        for i in p.supports:
            dk += _support_position(system, i, p.component)
    elif p.target in ("a", "b"):
        col = 0 if p.target == "a" else 1
        for i in range(4):
            dk += SYMMETRIC_SIGNS[i, col] * _support_position(system, i, col)
    elif p.target == "h":  # z = -h at every support
        for i in range(4):
            dk -= _support_position(system, i, 2)
    elif p.target == "orientation":
        raise ValueError("orientation has no analytic sensitivity here")
    return dm, dk


def sensitivity(
    modal: ModalResult,
    params: Sequence[StudyParameter],
    radii: np.ndarray | None = None,
) -> Sensitivity:
    """df/dp and the elasticity of every natural frequency for each input.

    Analytic (module doc); for air springs and frequency-dependent supports
    (whose stiffness follows from the valves' statics or from the frequency)
    central differences of the whole analysis instead (:func:`numeric`).
    """
    numeric_route = modal.system.air is not None or bool(modal.system.dynamic)
    modes = modal.modes
    phi = modes.shapes
    omega = modes.omega
    f = modes.frequency_hz
    bad = np.asarray(modes.rigid, dtype=bool) | ~(omega > 0)
    undefined = []
    if bad.any():
        undefined.append(
            "free modes ("
            + ", ".join(str(j + 1) for j in np.flatnonzero(bad))
            + ") have no frequency to move"
        )
    for cluster in modes.repeated:
        bad[list(cluster)] = True
        undefined.append(
            f"modes {', '.join(str(j + 1) for j in cluster)} have (nearly) repeated "
            "frequencies: their derivatives depend on the direction of the change "
            "and are not defined"
        )
    out = np.zeros((len(params), 6))
    values = np.zeros(len(params))
    gravity = (
        modal.system.gravity_stiffness
        and modal.static_deflection is not None
        and modal.gravity_matrix is not None
        and bool(np.any(modal.gravity_matrix))
    )
    for n, p in enumerate(params):
        values[n] = p.base[0]
        if numeric_route:
            out[n] = np.where(bad, np.nan, numeric(modal, p, radii))
            continue
        dm, dk = derivative_matrices(modal.system, p, radii)
        if gravity:  # the modes include the load stiffness: so does dK
            dk = dk + load_derivative(modal, p, dk)
        quad = np.einsum("ij,ik,kj->j", phi, dk, phi) - omega**2 * np.einsum(
            "ij,ik,kj->j", phi, dm, phi
        )
        with np.errstate(divide="ignore", invalid="ignore"):
            out[n] = np.where(
                bad, np.nan, quad / (4.0 * np.pi * np.where(bad, 1.0, omega))
            )
    with np.errstate(divide="ignore", invalid="ignore"):
        elasticity = values[:, None] / np.where(bad, np.nan, f)[None, :] * out
    return Sensitivity([p.path for p in params], values, out, elasticity, undefined)


NUMERIC_STEP = 1e-5
"""Relative step of :func:`numeric` (1e-4 with stiffness tables, whose modes
are iterated to 1e-10): truncation ~step^2, round-off ~1e-16 / step."""


def numeric(
    modal: ModalResult, p: StudyParameter, radii: np.ndarray | None
) -> np.ndarray:
    """``df/dp`` (6,) by central differences of the whole analysis, in mode order.

    A value at 0 that may not go below it (a stiffness) is stepped forward
    only. The frequencies of each side are matched to the modes by rank.
    """
    system = modal.system
    x0 = float(p.base[0])
    rel = 1e-4 if system.dynamic else NUMERIC_STEP
    typical = {"k": float(np.max(system.k)), "kr": float(np.max(system.kr))}
    h = rel * (abs(x0) or typical.get(p.target, 1.0) or 1.0)
    lo = x0 - h if x0 - h >= 0 or p.target not in ("k", "kr", "air") else x0
    hi = x0 + h

    def f(x: float) -> np.ndarray:
        modes = analyse(_perturbed(system, p, x, radii), modal.damping).modes
        return np.sort(modes.frequency_hz)

    order = np.argsort(modal.modes.frequency_hz)
    out = np.empty(6)
    out[order] = (f(hi) - f(lo)) / (hi - lo)
    return out


def _perturbed(
    system: System, p: StudyParameter, x: float, radii: np.ndarray | None
) -> System:
    """The system with the input ``p`` at ``x``."""
    if p.target == "air":
        air = system.air
        assert air is not None
        j = air.index.index(p.supports[0])
        volume, area = air.volume.copy(), air.area.copy()
        (volume, area)[p.component][j] = x  # AIR_FIELDS: volume, area
        return replace(system, air=replace(air, volume=volume, area=area))
    base = StudyBase(system, radii, None)
    return case_system(base, [p], np.array([x]))
