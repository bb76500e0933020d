"""Levelled air springs and their valves (issue 16, section 2).

References are derived by hand here (docs/air-springs.md has the model):

* one air spring of area A and volume V under the gauge pressure p has the
  vertical stiffness n p_abs A^2 / V; with p = m g / A over the springs of a
  decoupled bounce, f = (1/2 pi) sqrt(n g A p_abs / (V p));
* three valves: the group loads are the barycentric coordinates of the CM
  in the triangle of the groups' centres, times the weight;
* a slaved pair shares one volume: its rows add to one, so the rocking
  about the axis through its centre, across the pair, is carried by the two
  single-valve springs only (a 2x2 (X, phi_y) by the quadratic formula).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis.modal import analyse
from eli_vib.checks.specs import Limits
from eli_vib.checks.static import deflection_check
from eli_vib.config import isolators
from eli_vib.config.build import load_design, read_platform, to_system
from eli_vib.errors import FieldError, InputError
from eli_vib.physics import air
from eli_vib.physics.modal import solve_modes
from eli_vib.physics.rigid_body import (
    matrices,
    point_transform,
    support_constraints,
    support_matrix,
    support_reactions,
)

ROOT = Path(__file__).resolve().parent.parent
TABLE = ROOT / "configs" / "optical-table-air.yaml"

ATM = 101325.0
N_POLY = 1.4
AREA = 8.0e-3
VOLUME = 2.0e-3
PENDULUM = 0.18
A, B, H = 0.95, 0.40, 0.25  # isolators at (+-A, +-B, -H)

# Isolators (x, y) and their valves: the pair on valve C along y = -B.
LAYOUT = (
    ("iso-A", (A, B), "A"),
    ("iso-B", (-A, B), "B"),
    ("iso-C1", (A, -B), "C"),
    ("iso-C2", (-A, -B), "C"),
)


def table_yaml(
    mass: float = 1000.0,
    *,
    layout=LAYOUT,
    shift=(0.0, 0.0),
    areas=None,
    extra: str = "",
    support_extra: str = "",
    pendulum: float | None = PENDULUM,
    gravity: bool = False,
) -> str:
    """A table on air isolators.

    ``shift`` moves every support (the CM moves the other way relative to
    them).
    """
    lines = [
        "name: air table",
        f"gravity_stiffness: {'true' if gravity else 'false'}",
        "body:",
        f"  mass: {mass!r}",
        "  radii_of_gyration: {x: 0.357, y: 0.698, z: 0.775}",
        "supports:",
    ]
    for j, (name, (x, y), valve) in enumerate(layout):
        area = AREA if areas is None else areas[j]
        pend = "" if pendulum is None else f", pendulum_length: {pendulum!r}"
        lines += [
            f"  - name: {name}",
            f"    position: [{x + shift[0]!r}, {y + shift[1]!r}, {-H!r}]",
            f"    air: {{area: {area!r}, volume: {VOLUME!r}, "
            f"polytropic: {N_POLY!r}{pend}}}",
            f"    levelling: {valve}",
        ]
        if support_extra:
            lines.append(support_extra)
    return "\n".join(lines) + "\n" + extra


def design_of(tmp_path: Path, text: str, name: str = "t.yaml"):
    f = tmp_path / name
    f.write_text(text)
    return load_design(str(f))


def system_of(tmp_path: Path, text: str):
    return design_of(tmp_path, text).system


def dof_block(k: np.ndarray, dofs: list[int]) -> np.ndarray:
    return k[np.ix_(dofs, dofs)]


# --- the bounce: one spring's formula ----------------------------------------


def bounce_hz(mass: float) -> float:
    """Bounce: (1/2 pi) sqrt(n g A p_abs / (V p)), p = m g / (4 A) [Hz]."""
    p = mass * STANDARD_GRAVITY / (4 * AREA)
    return math.sqrt(N_POLY * STANDARD_GRAVITY * AREA * (p + ATM) / (VOLUME * p)) / (
        2 * math.pi
    )


def test_bounce_of_a_levelled_table_is_the_one_spring_formula(tmp_path):
    system = system_of(tmp_path, table_yaml())
    m, k, _ = matrices(system)
    # the bounce is decoupled on this symmetric layout: the Z row is zero but
    # for K_zz (round-off of the rows' sums: 1e-12 of K_zz)
    off = np.delete(k[2], 2)
    assert np.max(np.abs(off)) <= 1e-12 * k[2, 2]
    f = math.sqrt(k[2, 2] / m[2, 2]) / (2 * math.pi)
    assert f == pytest.approx(bounce_hz(1000.0), rel=1e-12)  # round-off only
    # and it is a natural frequency of the platform (numpy eigensolver: 1e-10)
    eig = np.sqrt(np.linalg.eigvals(np.linalg.solve(m, k)).real) / (2 * math.pi)
    assert np.min(np.abs(eig - f)) <= 1e-10 * f


def test_doubling_the_payload_changes_the_bounce_only_through_the_atmosphere(
    tmp_path,
):
    f1 = math.sqrt(
        (lambda m, k: k[2, 2] / m[2, 2])(
            *matrices(system_of(tmp_path, table_yaml()))[:2]
        )
    )
    s2 = system_of(tmp_path, table_yaml(2000.0))
    m2, k2, _ = matrices(s2)
    f2 = math.sqrt(k2[2, 2] / m2[2, 2])
    # by hand: f^2 ~ (p + p_atm) / p, p doubles: (1 + atm/(2p)) / (1 + atm/p)
    p = 1000.0 * STANDARD_GRAVITY / (4 * AREA)
    ratio = math.sqrt((1 + ATM / (2 * p)) / (1 + ATM / p))
    assert f2 / f1 == pytest.approx(ratio, rel=1e-12)  # round-off only
    assert ratio < 1  # heavier: slightly lower, never sqrt(1/2)
    assert ratio > math.sqrt(0.5) + 0.2


# --- three valves: statics from equilibrium alone -----------------------------


def triangle_area(p, q, r) -> float:
    return 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1]))


def test_three_valve_loads_are_the_three_point_equilibrium(tmp_path):
    shift = (0.17, -0.09)  # the CM off the middle of the table
    areas = (8e-3, 7e-3, 8e-3, 5e-3)  # the pair's areas unequal
    system = system_of(tmp_path, table_yaml(shift=shift, areas=areas))
    state = air.statics(system)
    pos = np.array([[x + shift[0], y + shift[1]] for _, (x, y), _ in LAYOUT])
    # the groups' centres: the pair's area-weighted centroid
    ca, cb = pos[0], pos[1]
    cc = (areas[2] * pos[2] + areas[3] * pos[3]) / (areas[2] + areas[3])
    cm = np.zeros(2)
    whole = triangle_area(ca, cb, cc)
    lam = (
        np.array(
            [
                triangle_area(cm, cb, cc),
                triangle_area(ca, cm, cc),
                triangle_area(ca, cb, cm),
            ]
        )
        / whole
    )
    w = 1000.0 * STANDARD_GRAVITY
    groups = lam * w
    expected = np.array(
        [
            groups[0],
            groups[1],
            groups[2] * areas[2] / (areas[2] + areas[3]),
            groups[2] * areas[3] / (areas[2] + areas[3]),
        ]
    )
    assert state.method == "equilibrium"
    np.testing.assert_array_equal(state.q0, np.zeros(6))  # levelled: no sag
    # round-off of a 3x3 solve against a ratio of triangle areas: 1e-12 of W
    np.testing.assert_allclose(state.reactions[:, 2], expected, rtol=0, atol=1e-12 * w)
    np.testing.assert_array_equal(state.reactions[:, :2], np.zeros((4, 2)))
    # one pressure per valve: the pair's loads are in proportion to its areas
    np.testing.assert_allclose(
        air.pressures(system),
        [groups[0] / areas[0], groups[1] / areas[1]] + [groups[2] / 13e-3] * 2,
        rtol=1e-12,
    )
    # the reactions at the levelled state are those loads
    np.testing.assert_array_equal(
        support_reactions(system, np.zeros(6)), state.reactions
    )


def test_rocking_across_the_slaved_pair_is_the_hand_2x2(tmp_path):
    system = system_of(tmp_path, table_yaml())
    m, k, _ = matrices(system)
    mass, jy = 1000.0, 1000.0 * 0.698**2
    w_load = mass * STANDARD_GRAVITY
    p = w_load / (4 * AREA)  # equal loads: the CM over the middle
    w1 = N_POLY * (p + ATM) / VOLUME  # one spring's n p_abs / V
    k_pend = 4 * (w_load / 4) / PENDULUM  # four pendulum stages, P / L each
    # (X, phi_y): u_x = X - H phi_y at the load points; the pair's rows add
    # to 2A (1, -B, 0): it carries no phi_y, only iso-A and iso-B do
    kxx = k_pend
    kxp = -H * k_pend
    kpp = 2 * w1 * AREA**2 * A**2 + H**2 * k_pend
    np.testing.assert_allclose(
        dof_block(k, [0, 4]), [[kxx, kxp], [kxp, kpp]], rtol=1e-12
    )
    # decoupled from the other DOF (symmetry; round-off 1e-12)
    rest = [1, 2, 3, 5]
    assert np.max(np.abs(k[np.ix_([0, 4], rest)])) <= 1e-12 * kpp
    # the quadratic formula of the 2x2 with M = diag(m, J_y)
    a, d, c = kxx / mass, kpp / jy, kxp**2 / (mass * jy)
    disc = math.sqrt((a - d) ** 2 + 4 * c)
    hand = np.sqrt([(a + d - disc) / 2, (a + d + disc) / 2]) / (2 * math.pi)
    modes = solve_modes(m, k, support_constraints(system))
    got = np.sort(modes.frequency_hz[np.sum(modes.energy[:, [0, 4]], axis=1) > 0.5])
    np.testing.assert_allclose(got, hand, rtol=1e-10)  # eigensolver round-off
    # four valves (no shared air) carry phi_y with all four springs: the
    # shared pair halves the air's part of the rocking stiffness
    own = [(n, xy, n) for n, xy, _ in LAYOUT]
    k4 = matrices(system_of(tmp_path, table_yaml(layout=own)))[1]
    assert k4[4, 4] - H**2 * k_pend == pytest.approx(2 * (kpp - H**2 * k_pend))


def test_rocking_with_gravity_lowers_by_w_h(tmp_path):
    """Through the modal analysis: the load stiffness -W h on phi_y.

    The levelled statics give the loads (W/4 each, no sag).
    """
    system = system_of(tmp_path, table_yaml(gravity=True))
    result = analyse(system)
    mass, jy = 1000.0, 1000.0 * 0.698**2
    w_load = mass * STANDARD_GRAVITY
    p = w_load / (4 * AREA)
    w1 = N_POLY * (p + ATM) / VOLUME
    k_pend = 4 * (w_load / 4) / PENDULUM
    kxx, kxp = k_pend, -H * k_pend
    kpp = 2 * w1 * AREA**2 * A**2 + H**2 * k_pend - w_load * H
    a, d, c = kxx / mass, kpp / jy, kxp**2 / (mass * jy)
    disc = math.sqrt((a - d) ** 2 + 4 * c)
    hand = np.sqrt([(a + d - disc) / 2, (a + d + disc) / 2]) / (2 * math.pi)
    modes = result.modes
    got = np.sort(modes.frequency_hz[np.sum(modes.energy[:, [0, 4]], axis=1) > 0.5])
    np.testing.assert_allclose(got, hand, rtol=1e-10)  # eigensolver round-off
    np.testing.assert_array_equal(result.static_deflection, np.zeros(6))
    np.testing.assert_allclose(result.reactions[:, 2], w_load / 4, rtol=1e-12)


def test_a_valve_group_resists_no_rotation_about_its_own_centre(tmp_path):
    system = system_of(tmp_path, table_yaml())
    b = air.group_rows(system)
    w = air.group_weights(system, air.statics(system).pressure_pa)
    k_pair = w[2] * np.outer(b[2], b[2])
    vals = np.linalg.eigvalsh(k_pair)
    # rank one: one positive eigenvalue, five zero (round-off 1e-12 of it)
    assert np.sum(vals > 1e-12 * vals.max()) == 1
    # every rotation about a horizontal axis through its centre (0, -B) is in
    # the null space: u_z(centre) = Z + phi_x (-B) - phi_y 0 = 0
    for phi_x, phi_y in ((1.0, 0.0), (0.0, 1.0), (0.3, -0.7)):
        q = np.array([0.0, 0.0, B * phi_x, phi_x, phi_y, 0.0])
        assert np.linalg.norm(k_pair @ q) <= 1e-12 * vals.max() * np.linalg.norm(q)
    # its one stiff motion: the heave of its centre, weight n p_abs/(2V) (2A)^2
    q = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    p = 1000.0 * STANDARD_GRAVITY / (4 * AREA)
    assert q @ k_pair @ q == pytest.approx(
        N_POLY * (p + ATM) / (2 * VOLUME) * (2 * AREA) ** 2, rel=1e-12
    )
    # the three valves together leave no direction free
    m, k, _ = matrices(system)
    assert not solve_modes(m, k, support_constraints(system)).rigid.any()


# --- invariants of the assembly ----------------------------------------------


def test_constraint_rows_make_the_stiffness_matrix(tmp_path):
    system = system_of(tmp_path, table_yaml(shift=(0.1, 0.05)))
    c = support_constraints(system)
    k = matrices(system)[1]
    k_rows = np.einsum("r,ri,rj->ij", c.weights, c.rows, c.rows)
    np.testing.assert_allclose(k_rows, k, rtol=0, atol=1e-12 * np.max(np.abs(k)))


def test_force_rows_are_the_stiffness_by_virtual_work(tmp_path):
    system = system_of(tmp_path, table_yaml(shift=(0.1, 0.05)))
    k = matrices(system)[1]
    rows = air.force_rows(system)  # (n, 3, 6): force along own axes per q
    q = np.array([1e-3, -2e-3, 3e-3, 1e-3, -4e-4, 2e-3])
    forces = -np.einsum("nai,i->na", rows, q)  # on the body, own axes
    # generalised force of the support forces: sum G_i^T R_i F_i = -K q
    body = np.einsum("nij,nj->ni", system.rotations, forces)
    g = point_transform(system.positions)
    generalised = np.einsum("nji,nj->i", g, body)
    np.testing.assert_allclose(generalised, -k @ q, rtol=1e-12, atol=1e-9)
    # and the reactions at q are the static loads plus those forces
    np.testing.assert_allclose(
        support_reactions(system, q),
        support_reactions(system, np.zeros(6)) + forces,
        rtol=1e-12,
        atol=1e-9,
    )


def test_mechanical_matrix_of_air_equals_support_matrix(tmp_path):
    text = table_yaml(support_extra="    stiffness: {x: 3000, y: 2000}")
    system = system_of(tmp_path, text)
    kk = np.abs(np.random.default_rng(3).normal(size=system.k.shape)) * 1e4
    _, km = air._mechanical(system, kk)
    ref = support_matrix(system.positions, system.rotations, kk, system.kr)
    np.testing.assert_allclose(km, ref, rtol=1e-13, atol=1e-9)


# --- more or fewer than three valves -------------------------------------------


def test_four_valves_warn_and_take_the_self_consistent_elastic_split(tmp_path):
    from scipy.optimize import fsolve

    own = [(n, xy, n) for n, xy, _ in LAYOUT]
    shift = (0.21, -0.13)
    design = design_of(tmp_path, table_yaml(layout=own, shift=shift))
    system = design.system
    state = air.statics(system)
    assert state.method == "elastic split"
    assert any("4 levelling valves do not determine" in w for w in design.warnings)
    np.testing.assert_array_equal(state.q0, np.zeros(6))
    # by hand: each spring p_i = -n (p_i + atm)/V (A u_i), u_i = Z + y_i phi_x
    # - x_i phi_y, and sum p_i A (1, y_i, -x_i) = (W, 0, 0); solved by fsolve
    xy = np.array([[x + shift[0], y + shift[1]] for _, (x, y), _ in LAYOUT])
    weight = 1000.0 * STANDARD_GRAVITY
    scale = np.array([1e5] * 4 + [1e-2, 1e-2, 1e-2])

    def equations(v):
        v = v * scale
        p, z, px, py = v[:4], v[4], v[5], v[6]
        u = z + xy[:, 1] * px - xy[:, 0] * py
        own_eq = (p + N_POLY * (p + ATM) / VOLUME * AREA * u) / 1e5
        eq = [
            np.sum(p * AREA) - weight,
            np.sum(p * AREA * xy[:, 1]),
            np.sum(-p * AREA * xy[:, 0]),
        ]
        return np.concatenate([own_eq, np.array(eq) / weight])

    p0 = np.full(4, weight / (4 * AREA))
    guess = np.concatenate([p0, [-1e-2, 0.0, 0.0]]) / scale
    sol = fsolve(equations, guess, xtol=1e-14) * scale
    # fsolve's tolerance (1e-14 relative in the scaled unknowns): 1e-9 of p
    np.testing.assert_allclose(state.pressure_pa, sol[:4], rtol=1e-9)
    np.testing.assert_allclose(np.sum(state.reactions[:, 2]), weight, rtol=1e-12)


def test_four_valves_on_a_symmetric_table_share_equally(tmp_path):
    own = [(n, xy, n) for n, xy, _ in LAYOUT]
    state = air.statics(system_of(tmp_path, table_yaml(layout=own)))
    w = 1000.0 * STANDARD_GRAVITY
    np.testing.assert_allclose(state.reactions[:, 2], w / 4, rtol=1e-12)


def test_two_valves_cannot_level_a_platform(tmp_path):
    two = [(n, xy, "A" if xy[1] > 0 else "C") for n, xy, _ in LAYOUT]
    platform = read_platform(str(_write(tmp_path, table_yaml(layout=two)))).platform
    with pytest.raises(FieldError) as info:
        to_system(platform)  # config.isolators.check_air
    assert info.value.path == ("supports",)
    assert info.value.message.startswith(
        "2 levelling valves cannot level a platform: it needs 3"
    )


def test_one_valve_with_mechanical_supports_carrying_the_tilt(tmp_path):
    """One valve and four vertical springs that carry the tilt.

    Two air springs on one valve at (+-A, -e) and four vertical springs at
    (+-A, +-B - e) (the CM at y = 0).
    The valve levels its centre: Z - e phi_x = 0. The springs' loads
    -kz (Z + y_i phi_x) = -kz phi_x (+-B): they sum to zero, so the air
    carries the weight, W e of moment is left: 4 kz B^2 phi_x = -W e.
    """
    e, kz = 0.05, 2.0e5
    layout = [("iso-1", (A, 0.0), "V"), ("iso-2", (-A, 0.0), "V")]
    springs = "".join(
        f"  - name: s{j}\n    position: [{x!r}, {y - e!r}, {-H!r}]\n"
        f"    stiffness: {{x: 0, y: 0, z: {kz!r}}}\n"
        for j, (x, y) in enumerate([(A, B), (-A, B), (A, -B), (-A, -B)])
    )
    text = table_yaml(layout=layout, shift=(0.0, -e)) + springs
    system = system_of(tmp_path, text)
    state = air.statics(system)
    weight = 1000.0 * STANDARD_GRAVITY
    phi_x = -weight * e / (4 * kz * B**2)
    # the tilt moves the pendulum stages sideways: Y = -H phi_x leaves them
    # unstrained (u_y = Y + H phi_x at z = -H), nothing else acts along Y
    expected_q = np.array([0.0, -H * phi_x, e * phi_x, phi_x, 0.0, 0.0])
    assert state.method == "supports"
    np.testing.assert_allclose(state.q0, expected_q, rtol=1e-10, atol=1e-15)
    load = weight * e / (4 * B)
    np.testing.assert_allclose(
        state.reactions[:, 2],
        [weight / 2, weight / 2, load, load, -load, -load],
        rtol=1e-10,
    )


def _write(tmp_path: Path, text: str, name: str = "t.yaml") -> Path:
    f = tmp_path / name
    f.write_text(text)
    return f


# --- bad input -----------------------------------------------------------------


def test_tension_in_an_air_spring_is_refused(tmp_path):
    # the CM outside the valves' triangle: the supports moved far to +x
    f = _write(tmp_path, table_yaml(shift=(1.2, 0.0)))
    with pytest.raises(FieldError) as info:
        to_system(read_platform(str(f)).platform)
    assert info.value.path == ("supports", 0, "air")
    assert "an air spring cannot pull" in info.value.message
    assert info.value.message.startswith("valve 'A' would carry -")


def test_tension_is_a_positioned_input_error(tmp_path):
    text = table_yaml(shift=(1.2, 0.0))
    f = _write(tmp_path, text)
    with pytest.raises(InputError) as info:
        load_design(str(f))
    (line,) = info.value.lines
    row = (
        text.splitlines().index(
            "    air: {area: 0.008, volume: 0.002, "
            "polytropic: 1.4, pendulum_length: 0.18}"
        )
        + 1
    )
    assert line.startswith(f"{f}:{row}:")
    assert ": supports[0].air: valve 'A' would carry -" in line


def test_one_polytropic_exponent_per_valve(tmp_path):
    text = table_yaml().replace(
        "polytropic: 1.4, pendulum_length: 0.18}\n    levelling: C",
        "polytropic: 1.0, pendulum_length: 0.18}\n    levelling: C",
        1,
    )
    text = text.replace("polytropic: 1.0", "polytropic: 1.4", 0)
    with pytest.raises(FieldError) as info:
        to_system(read_platform(str(_write(tmp_path, text))).platform)
    assert info.value.path == ("supports", 3, "air", "polytropic")
    assert "share their air: give them one polytropic exponent" in info.value.message


def test_a_tilted_air_spring_is_refused(tmp_path):
    text = table_yaml().replace(
        "    levelling: A", "    levelling: A\n    orientation: [0, 20, 0]"
    )
    with pytest.raises(FieldError) as info:
        to_system(read_platform(str(_write(tmp_path, text))).platform)
    assert info.value.path == ("supports", 0, "orientation")
    assert "is not upright" in info.value.message


def test_yaw_of_an_air_spring_is_allowed(tmp_path):
    text = table_yaml().replace(
        "    levelling: A", "    levelling: A\n    orientation: [0, 0, 30]"
    )
    system = to_system(read_platform(str(_write(tmp_path, text))).platform)
    isolators.check_air(system)  # no error
    np.testing.assert_array_equal(air.statics(system).q0, np.zeros(6))


@pytest.mark.parametrize(
    ("area", "word"),
    [(0.5, "is the area in m^2 (not cm^2)?"), (5e-4, "overloaded")],
)
def test_pressure_outside_the_usual_range_is_warned(tmp_path, area, word):
    design = design_of(tmp_path, table_yaml(areas=(area,) * 4))
    hits = [w for w in design.warnings if "gauge pressure" in w]
    assert len(hits) == 4
    assert word in hits[0]
    assert "supports[0].air.area" in hits[0]


def test_the_example_table_has_no_doubts(tmp_path):
    design = load_design(str(TABLE))
    assert design.warnings == ()
    s = air.valve_summary(design.system)
    assert [v.valve for v in s] == ["A", "B", "C"]
    assert s[2].members == ("iso-C1", "iso-C2")
    weight = 1000.0 * STANDARD_GRAVITY
    assert sum(v.load_n for v in s) == pytest.approx(weight, rel=1e-12)
    # pressures of a typical isolator: 1-6 bar
    assert all(1e5 < v.pressure_pa < 6e5 for v in s)


def test_a_mechanical_support_beside_three_valves_is_warned_unloaded(tmp_path):
    text = table_yaml() + (
        "  - name: rubber\n    position: [0.0, 0.0, -0.25]\n"
        "    stiffness: {x: 1.0e4, y: 1.0e4, z: 1.0e4}\n"
    )
    design = design_of(tmp_path, text)
    hits = [w for w in design.warnings if "support 'rubber' carries no static" in w]
    assert len(hits) == 1
    state = air.statics(design.system)
    np.testing.assert_array_equal(state.reactions[4], np.zeros(3))


# --- checks ----------------------------------------------------------------------


def test_max_deflection_does_not_apply_to_levelled_supports(tmp_path):
    system = system_of(tmp_path, table_yaml())
    result = SimpleNamespace(system=system, static_deflection=np.zeros(6))
    (check,) = deflection_check(result, Limits(max_deflection=1e-3))  # type: ignore[arg-type]
    assert check.passed
    assert check.value == 0.0
    assert "the limit does not apply to them" in check.detail
    # without air: the same check names a support and says nothing of valves
    mech = replace(system, air=None, k=np.full((4, 3), 1e5))
    q = np.array([0.0, 0.0, -2e-3, 0.0, 0.0, 0.0])
    (check,) = deflection_check(
        SimpleNamespace(system=mech, static_deflection=q),  # type: ignore[arg-type]
        Limits(max_deflection=1e-3),
    )
    assert not check.passed
    assert "levelled" not in check.detail


def test_harmonic_and_transient_support_forces_follow_the_shared_pressure():
    # Heave of the three-valve table: each isolator's force is its area times
    # the pressure change of its valve, n p_abs A^2 / V x Z for every one of
    # them (the slaved pair has twice the volume and twice the area), so at
    # a frequency far below the bounce a vertical force at the CM is shared
    # equally: 1/4 each, times the one-DOF amplification 1 / (1 - (f/fn)^2).
    from eli_vib.checks.forces import force_amplitudes
    from eli_vib.design import make_drive
    from eli_vib.physics.transient import simulate, transient_model

    design = load_design("configs/optical-table-air.yaml")
    result = analyse(design.system)
    f_n = result.modes.frequency_hz[result.modes.labels.index("Z")]
    f = np.array([0.01 * f_n])
    amp = force_amplitudes(result, [make_drive("force", 2, 1.0)], f)
    z_rows = amp.reshape(4, 3, 1)[:, 2, 0]
    # the dampers add i omega c / k ~ 1e-3 of the spring force at 0.01 f_n,
    # in quadrature: 1e-6 on the amplitude
    np.testing.assert_allclose(z_rows, 0.25 / (1 - 0.01**2), rtol=2e-6)
    # in time: the isolators' force at an imposed heave Z is k_one Z each,
    # k_one = n p_abs A^2 / V (the stiffness of one isolator on its own air)
    p_abs = result.valves[0].pressure_pa + 101325.0
    k_one = 1.4 * p_abs * 8.0e-3**2 / 2.0e-3
    model = transient_model(
        result.mass_matrix, result.stiffness_matrix, result.damping_matrix
    )
    x0 = np.array([0, 0, 1e-3, 0, 0, 0])
    run = simulate(model, 1e-3, 3, x0=x0, supports=design.system)
    assert run.support_force is not None
    history = run.support_force.history
    assert history is not None
    force = np.asarray(history)[0, :, 2]  # first sample, own z
    np.testing.assert_allclose(force, k_one * 1e-3, rtol=1e-12)
