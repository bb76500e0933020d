"""Levelled air springs: pressures, shared air, and the statics of the valves.

The quasi-static model of pneumatic isolators (``docs/air-springs.md``):

* A levelling valve keeps its air springs at their design height, so a
  levelled platform has no static sag: it rests at the position the file
  describes.
* The air springs of one valve share one pressure (the valve's tubing and
  orifices are ignored: no flow resistance, no delay). A spring of effective
  area ``A`` carrying a static load ``P`` has the gauge pressure
  ``p = P / A``; the absolute pressure is ``p + atmosphere``.
* A group of springs with total volume ``V`` and polytropic exponent ``n``
  changes its pressure by ``dp = -n p_abs dV / V`` when its volume changes by
  ``dV = sum_i A_i u_i`` (``u_i`` the extension of spring ``i``), so its
  vertical stiffness is the rank-one ``n p_abs / V a a^T`` over its
  members' motions: ONE constraint row ``b = sum_i A_i [e_i, r_i x e_i]`` of
  weight ``n p_abs / V``. A group resists no motion that keeps its volume,
  such as a rotation about its own centre (the area-weighted centroid of its
  members' load points). One spring alone gives ``n p_abs A^2 / V``.
* A pendulum (horizontal) stage of length ``L`` under a load ``P`` adds
  ``P / L`` along the spring's own x and y.

Statics, by the number ``r`` of independent valves (the rank of their rows):

* three valves (``r = 3``): the three group loads follow from equilibrium
  alone (vertical force and the two moments about the centre of mass), each
  group acting at its centre; the members share their group's pressure, so
  their loads are in proportion to their areas. The platform is at its design
  position (``q0 = 0``) and mechanical supports carry no static load (their
  springs are at the length the file describes);
* more than three valves: the valves do not determine the split (real systems
  use three); the loads are the elastic split, each group a spring of its
  stiffness at its own pressure, solved to self-consistency;
* fewer than three: the valves level only their groups' centres; mechanical
  supports must carry the rest of the tilt (they then carry load and the
  platform sags in the directions the valves leave), else there is no
  levelled equilibrium.

Air springs must stand upright (own z along the body's z): tilted or hanging
air springs are not modelled. Gravity acts along the body's -z.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eli_vib import STANDARD_GRAVITY
from eli_vib.design import AirSprings, System

UPRIGHT_TOL = 1e-9
"""Largest deviation of an air spring's own z axis from the body's z [-]."""

ZERO_PRESSURE_RTOL = 1e-9
"""A group pressure below this fraction of the mean pressure counts as zero
(no load: the spring would lift off)."""

STATICS_RTOL = 1e-13
"""Convergence of the iterated statics (relative change of the loads)."""

ROUNDOFF_RTOL = 1e-6
"""An iteration whose change stops shrinking below this relative size has
reached the round-off of its solves: converged."""

MAX_ITERATIONS = 200
"""Iterations of the self-consistent statics before giving up."""

_FREE_RTOL = 1e-9
"""Relative eigenvalue below which the mechanical supports leave a direction
of the reduced statics free."""


class AirStaticsError(ValueError):
    """No levelled equilibrium: why, and which valve.

    Attributes
    ----------
    kind : {"tension", "tilt", "collinear", "tilted", "converge"}
        ``tension``: a valve would need a non-positive pressure; ``tilt``:
        fewer than three valves and nothing else carries the tilt;
        ``collinear``: the valves' centres cannot level every tilt;
        ``tilted``: an air spring is not upright; ``converge``: the
        self-consistent statics did not converge.
    valve : int or None
        Index of the valve (``tension``), or of the air spring (``tilted``).
    """

    def __init__(self, message: str, kind: str, valve: int | None = None) -> None:
        super().__init__(message)
        self.kind = kind
        self.valve = valve


@dataclass(frozen=True, eq=False)  # arrays: no field-wise ==
class ValveSummary:
    """One levelling valve and its air springs, for reports.

    Attributes
    ----------
    valve : str
        Name of the valve.
    members : tuple of str
        Names of its air springs.
    load_n : float
        Static load of the group [N].
    pressure_pa : float
        Gauge pressure [Pa].
    stiffness_n_m : float
        Vertical stiffness of the group in a heave of its members,
        ``n p_abs (sum A)^2 / sum V`` [N/m].
    centre : ndarray, shape (3,)
        The group's centre: the area-weighted centroid of its load points,
        from the CM [m].
    """

    valve: str
    members: tuple[str, ...]
    load_n: float
    pressure_pa: float
    stiffness_n_m: float
    centre: np.ndarray


@dataclass(frozen=True, eq=False)  # arrays: no field-wise ==
class AirStatics:
    """The levelled static state of a platform on air springs.

    Attributes
    ----------
    q0 : ndarray, shape (6,)
        Static displacement from the design position [m, rad]; zero with
        three (or more) valves.
    reactions : ndarray, shape (n, 3)
        Static force of each support on the body along its own axes [N]
        (own z positive in compression).
    pressure_pa : ndarray, shape (n_valves,)
        Gauge pressure of each valve's group [Pa].
    method : {"equilibrium", "elastic split", "supports"}
        How the loads were found: equilibrium of three valves, the elastic
        split of more than three, or with mechanical supports carrying the
        tilt that fewer than three leave.

    The arrays are read-only (one state is shared by every caller of
    :func:`statics` for the same system).
    """

    q0: np.ndarray
    reactions: np.ndarray
    pressure_pa: np.ndarray
    method: str


def axis_rows(positions: np.ndarray, rotations: np.ndarray) -> np.ndarray:
    """Motion along each support's own axes per unit ``q``, ``(n, 3, 6)``.

    Row ``[e, r x e]`` for the axis ``e`` at the point ``r``: the motion of
    a body point is ``u = X + phi x r``, so ``e . u = e . X + phi . (r x e)``
    (the same rows as :func:`eli_vib.physics.rigid_body.support_constraints`).
    """
    e = np.swapaxes(np.asarray(rotations, dtype=float), -1, -2)  # (n, 3 axes, 3)
    r = np.asarray(positions, dtype=float)[:, None, :]
    return np.concatenate([e, np.cross(r, e)], axis=-1)


def _groups(air: AirSprings) -> list[np.ndarray]:
    """Positions in ``air.index`` of each valve's members."""
    valve = np.asarray(air.valve)
    return [np.flatnonzero(valve == g) for g in range(len(air.valves))]


def group_rows(system: System) -> np.ndarray:
    """Each valve's constraint row ``b = sum_i A_i [e_i, r_i x e_i]``, ``(n_v, 6)``."""
    air = _air(system)
    idx = np.asarray(air.index)
    z_rows = axis_rows(system.positions[idx], system.rotations[idx])[:, 2, :]
    out = np.zeros((len(air.valves), 6))
    np.add.at(out, np.asarray(air.valve), air.area[:, None] * z_rows)
    return out


def _air(system: System) -> AirSprings:
    if system.air is None:
        raise ValueError("the platform has no air springs")
    return system.air


def _group_sums(air: AirSprings) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Total area [m^2], total volume [m^3], polytropic exponent of each valve."""
    n_v = len(air.valves)
    valve = np.asarray(air.valve)
    area = np.bincount(valve, weights=air.area, minlength=n_v)
    volume = np.bincount(valve, weights=air.volume, minlength=n_v)
    # one exponent per valve (config.isolators refuses mixed ones): the
    # volume-weighted mean is that exponent
    poly = np.bincount(valve, weights=air.polytropic * air.volume, minlength=n_v)
    return area, volume, poly / volume


def group_weights(system: System, pressure_pa: np.ndarray) -> np.ndarray:
    """Weight ``n p_abs / V`` of each valve's row at its gauge pressure [N/m^5]."""
    air = _air(system)
    _, volume, poly = _group_sums(air)
    return poly * (np.asarray(pressure_pa, dtype=float) + air.atmosphere_pa) / volume


def _check_upright(system: System) -> None:
    air = _air(system)
    for j, i in enumerate(air.index):
        axis = system.rotations[i][:, 2]
        if np.max(np.abs(axis - (0.0, 0.0, 1.0))) > UPRIGHT_TOL:
            raise AirStaticsError(
                f"air spring '{system.support_names[i]}' is not upright (its own z "
                "axis must be the body's z): tilted or hanging air springs are "
                "not modelled",
                "tilted",
                j,
            )


_LAST: list[tuple[System, AirStatics]] = []
"""The last system solved and its state: ``matrices``, ``support_constraints``
and the modal analysis each ask for the same platform's statics."""


def statics(system: System) -> AirStatics:
    """The levelled static state of a platform with air springs.

    Parameters
    ----------
    system : System
        A platform with ``system.air`` (frozen: its arrays are not changed in
        place; the state of the last system is kept and reused).

    Returns
    -------
    AirStatics

    Raises
    ------
    AirStaticsError
        Without a levelled equilibrium (see its ``kind``).
    """
    if _LAST and _LAST[0][0] is system:
        return _LAST[0][1]
    state = _solve(system)
    for a in (state.q0, state.reactions, state.pressure_pa):
        a.flags.writeable = False
    _LAST[:] = [(system, state)]
    return state


def _solve(system: System) -> AirStatics:
    air = _air(system)
    _check_upright(system)
    weight = system.mass * STANDARD_GRAVITY
    b = group_rows(system)
    area, _, _ = _group_sums(air)
    length = max(float(np.max(np.abs(system.positions), initial=0.0)), 1e-300)
    scaled = b[:, 2:5] / area[:, None] * np.array([1.0, 1.0 / length, 1.0 / length])
    sv = np.linalg.svd(scaled, compute_uv=False)
    rank = int(np.sum(sv > 1e-9 * sv[0]))
    n_v = len(air.valves)
    if rank == 3 and n_v == 3:
        # Eq: sum_g p_g b_g = -f (vertical force W, no moment about the CM)
        p = np.linalg.solve(b[:, 2:5].T, np.array([weight, 0.0, 0.0]))
        q0, method = np.zeros(6), "equilibrium"
    elif rank == 3:
        p = _elastic_split(system, b, weight)
        q0, method = np.zeros(6), "elastic split"
    elif rank < n_v:
        raise AirStaticsError(
            "the centres of the levelling valves lie on one line (or coincide): "
            "they cannot level the platform's tilt about it; use 3 valves whose "
            "centres make a triangle",
            "collinear",
        )
    else:
        q0, p = _with_supports(system, b, weight)
        method = "supports"
    _check_tension(system, p, weight / float(np.sum(area)))
    return AirStatics(q0, reactions_at(system, q0, p), p, method)


def _check_tension(system: System, p: np.ndarray, mean: float) -> None:
    air = _air(system)
    n_v = len(air.valves)
    for g, members in enumerate(_groups(air)):
        if p[g] > ZERO_PRESSURE_RTOL * mean:
            continue
        names = ", ".join(f"'{system.support_names[air.index[j]]}'" for j in members)
        load = float(p[g] * np.sum(air.area[members]))
        raise AirStaticsError(
            f"valve '{air.valves[g]}' would carry {load:.4g} N (gauge pressure "
            f"{p[g]:.4g} Pa) on air spring{'s' if len(members) > 1 else ''} "
            f"{names}: an air spring cannot pull; the centre of mass must lie "
            "inside the valves' support"
            + (" (the triangle of the 3 valves' centres)" if n_v == 3 else ""),
            "tension",
            g,
        )


def _elastic_split(system: System, b: np.ndarray, weight: float) -> np.ndarray:
    """Pressures of more than three valves: each group a spring at its pressure.

    A group of stiffness ``w(p) b b^T`` (``w = n (p + p_atm) / V``) displaced
    by ``q`` pushes with ``-w(p) b (b . q)``, which is ``p b``: its pressure
    and its volume change ``d = b . q`` [m^3] are tied by
    ``d = -p V / (n (p + p_atm))``. The pressures must balance the weight,
    ``sum_g p_g b_g = (W, 0, 0)`` over ``(Z, phi_x, phi_y)``, and the volume
    changes must be those of one rigid motion, ``d`` in the range of the rows.
    With ``p = p_1 + N s`` (``N`` the null space of the rows' transpose) the
    second is ``N^T d(p) = 0``: the gradient of a strictly convex function of
    ``s`` (each ``d_g`` decreases with ``p_g``), solved by Newton's method.
    """
    air = _air(system)
    area, volume, poly = _group_sums(air)
    rows = b[:, 2:5]  # (n_v, 3)
    kappa = poly / volume
    atm = air.atmosphere_pa
    mean = weight / float(np.sum(area))
    target = np.array([weight, 0.0, 0.0])
    # start: linear springs at the mean pressure (the elastic split of
    # equal-pressure springs)
    w0 = kappa * (mean + atm)
    y = np.linalg.solve((rows.T * w0) @ rows, -target)
    p = -w0 * (rows @ y)
    _, _, vt = np.linalg.svd(rows.T, full_matrices=True)
    null = vt[3:].T  # (n_v, n_v - 3)
    last = np.inf
    for _ in range(MAX_ITERATIONS):
        d = -p / (kappa * (p + atm))
        slope = -atm / (kappa * (p + atm) ** 2)  # dd/dp < 0
        step = null @ np.linalg.solve((null.T * slope) @ null, -(null.T @ d))
        t = 1.0
        while np.any(p + t * step <= -atm) and t > 1e-12:
            t *= 0.5  # stay where the absolute pressure is positive
        p = p + t * step
        change = float(np.max(np.abs(t * step)))
        if _converged(change, last, mean):
            return np.asarray(p)
        last = change
    raise AirStaticsError(
        "the elastic split of the loads between the levelling valves did not converge",
        "converge",
    )


def _converged(change: float, last: float, size: float) -> bool:
    """Converged: a change below ``STATICS_RTOL``, or at the round-off floor."""
    return change <= STATICS_RTOL * size or (
        change >= last and change <= ROUNDOFF_RTOL * size
    )


def _mechanical(system: System, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Axis rows ``(n, 3, 6)`` and the mechanical stiffness matrix for ``k``."""
    rows = axis_rows(system.positions, system.rotations)
    km = np.einsum("nai,na,naj->ij", rows, k, rows)
    rot = np.zeros_like(rows)
    rot[:, :, 3:] = np.swapaxes(system.rotations, -1, -2)
    km += np.einsum("nai,na,naj->ij", rot, system.kr, rot)
    return rows, 0.5 * (km + km.T)


def _with_supports(
    system: System, b: np.ndarray, weight: float
) -> tuple[np.ndarray, np.ndarray]:
    """Fewer than three valves: ``B q = 0`` and ``K_m q = f + B^T p``.

    The mechanical stiffness ``K_m`` carries what the valves leave. It holds
    the pendulum stages, whose ``P / L`` depend on the pressures: the
    pressures are the fixed point ``p = F(p)`` of the linear solve at given
    pressures (:func:`_supports_step`), found by Newton's method with a
    difference Jacobian (at most two valves: two columns).
    """
    air = _air(system)
    n_v = len(air.valves)
    mean = weight / float(np.sum(air.area))
    p = np.full(n_v, mean)
    q, out = _supports_step(system, b, weight, p)
    last = np.inf
    for _ in range(MAX_ITERATIONS):
        h = 1e-6 * mean
        jac = np.column_stack(
            [
                (_supports_step(system, b, weight, p + h * e)[1] - out) / h
                for e in np.eye(n_v)
            ]
        )
        try:
            step = np.linalg.solve(jac - np.eye(n_v), p - out)
        except np.linalg.LinAlgError:
            break
        p = p + step
        q, out = _supports_step(system, b, weight, p)
        change = float(np.max(np.abs(step)))
        if _converged(change, last, mean):
            return q, out
        last = change
    raise AirStaticsError(
        "the levelled statics with the pendulum stages did not converge", "converge"
    )


def _supports_step(
    system: System, b: np.ndarray, weight: float, pressure: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``q`` and the valves' pressures with the pendulum stages at ``pressure``.

    Raises
    ------
    AirStaticsError
        Where nothing carries a tilt (or heave) that the valves leave.
    """
    air = _air(system)
    f = np.zeros(6)
    f[2] = -weight
    _, _, vt = np.linalg.svd(b, full_matrices=True)
    null = vt[b.shape[0] :].T  # (6, 6 - n_v): the motions the valves leave
    length = max(float(np.max(np.abs(system.positions), initial=0.0)), 1e-300)
    scale = np.array([1.0, 1.0, 1.0, length, length, length])  # rotations as m
    loads = np.zeros(len(system.support_names))
    loads[np.asarray(air.index)] = pressure[np.asarray(air.valve)] * air.area
    _, km = _mechanical(system, lateral_stiffness(system, loads))
    kn = null.T @ km @ null
    fn = null.T @ f
    d = np.sqrt(np.where(np.diag(kn) > 0, np.diag(kn), 1.0))
    w, v = np.linalg.eigh(kn / np.outer(d, d))
    keep = w > _FREE_RTOL * max(float(w.max()), 0.0)
    # a tilt (or heave) that nothing carries: the platform is free to tilt
    # whatever its load (the weight would tip it: no levelled state)
    free = (null @ (v[:, ~keep] / d[:, None])) * scale[:, None]
    norms = np.linalg.norm(free, axis=0)
    tilt = np.linalg.norm(free[2:5], axis=0) > 1e-6 * norms
    on_free = v[:, ~keep].T @ (fn / d)
    loaded = np.abs(on_free) > 1e-9 * weight / float(np.mean(d))
    if np.any(tilt | loaded):
        n_v = len(air.valves)
        raise AirStaticsError(
            f"{n_v} levelling valve{'s' if n_v > 1 else ''} cannot level a "
            "platform: it needs 3 (nothing else carries its tilt)",
            "tilt",
        )
    z = v[:, keep] @ ((v[:, keep].T @ (fn / d)) / w[keep]) / d
    q = null @ z
    return q, np.linalg.lstsq(b.T, km @ q - f, rcond=None)[0]


def lateral_stiffness(system: System, loads: np.ndarray) -> np.ndarray:
    """``system.k`` with each pendulum stage's ``P / L`` added along own x, y [N/m].

    Parameters
    ----------
    system : System
        A platform with air springs.
    loads : ndarray, shape (n,)
        Static compression of each support along its own z [N].
    """
    air = _air(system)
    k = np.array(system.k, dtype=float)
    idx = np.asarray(air.index)
    length = air.pendulum_length
    has = length > 0
    extra = np.where(has, np.asarray(loads)[idx] / np.where(has, length, 1.0), 0.0)
    k[idx, 0] += extra
    k[idx, 1] += extra
    return k


def reactions_at(system: System, q: np.ndarray, pressure_pa: np.ndarray) -> np.ndarray:
    """Force of each support on the body at ``q`` from the levelled state, own axes.

    The air springs' static loads ``p A`` (own z), less the linear change of
    their shared pressure (``-A w (b . q)``), and ``-k u`` of the mechanical
    stiffness and the pendulum stages [N].
    """
    air = _air(system)
    idx = np.asarray(air.index)
    valve = np.asarray(air.valve)
    p = np.asarray(pressure_pa, dtype=float)
    static = np.zeros(len(system.support_names))
    static[idx] = p[valve] * air.area
    rows = axis_rows(system.positions, system.rotations)
    qq = np.asarray(q, dtype=float)
    out = -lateral_stiffness(system, static) * (rows @ qq)
    change = group_weights(system, p) * (group_rows(system) @ qq)  # (n_v,)
    out[idx, 2] += static[idx] - air.area * change[valve]
    return out + 0.0


def levelled_statics(system: System) -> tuple[np.ndarray, np.ndarray]:
    """Static displacement ``q0`` (6,) and reactions (n, 3) of a levelled platform.

    ``q0`` is zero at the valves' points (no sag); the reactions are along
    each support's own axes [N], own z positive in compression.

    Raises
    ------
    AirStaticsError
        Without a levelled equilibrium.
    """
    s = statics(system)
    return s.q0.copy(), s.reactions.copy()


def pressures(system: System) -> np.ndarray:
    """Gauge pressure of each air spring, in the order of ``system.air.index`` [Pa]."""
    air = _air(system)
    return np.asarray(statics(system).pressure_pa[np.asarray(air.valve)])


def stiffness(system: System) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What the air springs add: per-axis stiffness, the valves' rows and weights.

    Returns
    -------
    k : ndarray, shape (n, 3)
        ``system.k`` with the pendulum stages [N/m].
    rows : ndarray, shape (n_valves, 6)
        Each valve's constraint row (:func:`group_rows`) [m^2, m^3].
    weights : ndarray, shape (n_valves,)
        ``n p_abs / V`` of each valve [N/m^5]: the valves' stiffness is
        ``sum w b b^T``.

    Raises
    ------
    AirStaticsError
        Without a levelled equilibrium (the pressures need the loads).
    """
    s = statics(system)
    k = lateral_stiffness(system, s.reactions[:, 2])
    return k, group_rows(system), group_weights(system, s.pressure_pa)


def force_rows(system: System) -> np.ndarray:
    """Change of each support's force along its own axes per unit ``q``, ``(n, 3, 6)``.

    The dynamic force of support ``i`` on the body along its axis ``a`` is
    ``-force_rows[i, a] @ q``: ``k`` times the axis row for the mechanical
    stiffness and pendulum stages, and ``A_i w b`` (the shared pressure of
    its valve) for an air spring's own z. For the force passed to the floor
    change the sign.
    """
    k, b, w = stiffness(system)
    out = k[:, :, None] * axis_rows(system.positions, system.rotations)
    air = _air(system)
    idx = np.asarray(air.index)
    out[idx, 2, :] += (air.area * w[np.asarray(air.valve)])[:, None] * b[
        np.asarray(air.valve)
    ]
    return out


def valve_summary(system: System) -> tuple[ValveSummary, ...]:
    """Each valve: members, load, gauge pressure, heave stiffness, centre."""
    air = _air(system)
    s = statics(system)
    area, volume, poly = _group_sums(air)
    out = []
    for g, members in enumerate(_groups(air)):
        idx = np.asarray(air.index)[members]
        a = air.area[members]
        centre = (a[:, None] * system.positions[idx]).sum(axis=0) / a.sum()
        p = float(s.pressure_pa[g])
        out.append(
            ValveSummary(
                valve=air.valves[g],
                members=tuple(system.support_names[i] for i in idx),
                load_n=p * float(area[g]),
                pressure_pa=p,
                stiffness_n_m=float(
                    poly[g] * (p + air.atmosphere_pa) * area[g] ** 2 / volume[g]
                ),
                centre=centre,
            )
        )
    return tuple(out)
