"""The 6-DOF modal solver against analytic answers and invariants."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import make_system
from hypothesis import given, settings
from hypothesis import strategies as st

from eli_vib import DOF_NAMES
from eli_vib.analysis.modal import analyse
from eli_vib.config.build import load_design
from eli_vib.physics.modal import CLUSTER_RTOL, dof_groups, solve_modes
from eli_vib.physics.rigid_body import (
    matrices,
    rotation_matrix,
    static_deflection,
    support_constraints,
)

CORNERS = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)


def box_inertia(m, lx, ly, lz):
    return m / 12 * np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2])


def test_four_vertical_springs_bounce_frequency():
    m, kz = 1200.0, 3.0e5
    pos = np.column_stack([CORNERS * [0.8, 0.5], np.full(4, -0.2)])
    s = make_system(m, box_inertia(m, 2.0, 1.2, 0.4), pos, [0.0, 0.0, kz])
    r = analyse(s)
    z = [j for j, lab in enumerate(r.modes.labels) if lab == "Z"]
    assert len(z) == 1
    # f_Z = sqrt(4 k_z / m) / (2 pi); 1e-12: a 1x1 block, only rounding.
    assert r.modes.frequency_hz[z[0]] == pytest.approx(
        np.sqrt(4 * kz / m) / (2 * np.pi), rel=1e-12
    )
    # Vertical springs only: X, Y and phi_z are free rigid-body modes at 0 Hz.
    free = sorted(r.modes.labels[j] for j in np.flatnonzero(r.modes.rigid))
    assert free == ["X", "Y", "phi_z"]
    assert np.all(r.modes.frequency_hz[r.modes.rigid] == 0.0)
    assert any("leave 3 directions free" in w for w in r.warnings)


def test_single_free_direction_is_a_named_zero_mode():
    m = 500.0
    pos = np.column_stack([CORNERS * [0.6, 0.4], np.full(4, -0.3)])
    # No stiffness along y anywhere and no yaw restraint from y: only Y is free
    # (phi_z is held by the x springs at y = +-0.4).
    s = make_system(m, box_inertia(m, 1.2, 0.8, 0.6), pos, [1.0e5, 0.0, 4.0e5])
    modes = solve_modes(*matrices(s)[:2])
    assert modes.rigid.sum() == 1
    j = int(np.flatnonzero(modes.rigid)[0])
    assert modes.labels[j] == "Y" and modes.omega[j] == 0.0 and j == 0


def test_rao_bounce_pitch_car():
    # S. S. Rao, Mechanical Vibrations, Example "pitch and bounce of an
    # automobile": m = 1000 kg, r = 0.9 m, l1 = 1.0 m, l2 = 1.5 m,
    # k1 = 18 kN/m, k2 = 22 kN/m -> omega = 5.8593 and 9.4341 rad/s.
    m, r_gyr, l1, l2, k1, k2 = 1000.0, 0.9, 1.0, 1.5, 18e3, 22e3
    # Each axle is two springs at y = +-0.7 m (half the axle stiffness each),
    # so roll is restrained too; only vertical stiffness, so X, Y, phi_z free.
    pos = np.array([[l1, 0.7, 0], [l1, -0.7, 0], [-l2, 0.7, 0], [-l2, -0.7, 0]])
    k = np.array([[0, 0, k1 / 2]] * 2 + [[0, 0, k2 / 2]] * 2)
    s = make_system(m, np.diag([m * 0.5**2, m * r_gyr**2, m * 1.0**2]), pos, k)
    modes = solve_modes(*matrices(s)[:2])
    zp = [j for j in range(6) if modes.energy[j, [2, 4]].sum() > 0.99]
    got = np.sort(modes.omega[zp])
    # The book prints 5 significant digits: 5e-5 relative.
    np.testing.assert_allclose(got, [5.8593, 9.4341], rtol=5e-5)
    assert dof_groups(*matrices(s)[:2])[0] == [0]  # X alone (free)


def test_symmetric_groups_match_the_paper(configs):
    s = load_design(str(configs / "eli-np-platform.yaml")).system
    m, k, _ = matrices(s)
    assert dof_groups(m, k) == [[0, 4], [1, 3], [2], [5]]


@st.composite
def platforms(draw):
    """General platforms: 3-6 supports anywhere below/around the CM, tilted."""
    n = draw(st.integers(3, 6))
    m = draw(st.floats(10.0, 1e6))
    dims = np.array([draw(st.floats(0.3, 20.0)) for _ in range(3)])
    ang = np.array([draw(st.floats(-30, 30)) for _ in range(3)])
    rot = rotation_matrix(ang)
    inertia = rot @ box_inertia(m, *dims) @ rot.T
    pos = np.array(
        [[draw(st.floats(-1.0, 1.0)) * d / 2 for d in dims] for _ in range(n)]
    )
    base = draw(st.floats(1e3, 1e8))
    k = np.array(
        [[base * draw(st.floats(0.1, 10.0)) for _ in range(3)] for _ in range(n)]
    )
    orient = np.array([[draw(st.floats(-45, 45)) for _ in range(3)] for _ in range(n)])
    return make_system(m, inertia, pos, k, orientations=orient)


def _well_posed(s):
    m, k, _ = matrices(s)
    return m, k


@settings(max_examples=100, deadline=None)
@given(platforms())
def test_invariants_of_modes(s):
    m, k = _well_posed(s)
    modes = solve_modes(m, k)
    assert np.all(modes.omega >= 0)
    # ascending, except inside a cluster of repeated frequencies, which is
    # ordered by dominant DOF (frequencies equal to within CLUSTER_RTOL)
    for j in np.flatnonzero(np.diff(modes.omega) < 0):
        assert any({j, j + 1} <= set(c) for c in modes.repeated), modes.omega
        gap = modes.omega[j] - modes.omega[j + 1]
        assert gap <= CLUSTER_RTOL * modes.omega[j]
    phi = modes.shapes
    # M-orthonormal and K-diagonal; 1e-8 absolute on unit-scaled products
    # allows for the conditioning of K (stiffness ratios up to ~1e4).
    np.testing.assert_allclose(phi.T @ m @ phi, np.eye(6), atol=1e-8)
    kk = phi.T @ k @ phi
    scale = max(modes.omega.max() ** 2, 1.0)
    np.testing.assert_allclose(kk / scale, np.diag(modes.omega**2) / scale, atol=1e-8)
    np.testing.assert_allclose(modes.energy.sum(axis=1), 1.0, rtol=1e-10)
    # Effective masses of all modes add up to the mass and inertia (completeness).
    np.testing.assert_allclose(modes.effective_mass.sum(axis=0), np.diag(m), rtol=1e-8)


@settings(max_examples=60, deadline=None)
@given(platforms(), st.floats(-180, 180), st.floats(1e-3, 1e3))
def test_rotating_the_layout_or_scaling_changes_no_frequency(s, yaw, scale):
    # Free directions decided by geometry (as analyse does): the decision by
    # eigenvalue size alone is relative to a DOF group's largest, and the
    # groups change when the layout turns (a mode at 2e-12 of the largest
    # eigenvalue is free in one frame and not in the other).
    m, k = _well_posed(s)
    ref = solve_modes(m, k, support_constraints(s)).omega
    # Rotate the whole platform (body inertia, support points, support axes)
    # about z: the physics is unchanged.
    r = rotation_matrix(np.array([0.0, 0.0, yaw]))
    turned = make_system(s.mass, r @ s.inertia @ r.T, s.positions @ r.T, s.k)
    turned = type(s)(**{**turned.__dict__, "rotations": r @ s.rotations})
    got = solve_modes(*_well_posed(turned), support_constraints(turned)).omega
    # Relative to the highest frequency: rounding in a 6x6 eigenproblem.
    np.testing.assert_allclose(got, ref, atol=1e-9 * ref.max(), rtol=1e-8)
    # Scaling mass, inertia and stiffness together keeps every frequency.
    scaled = type(s)(
        **{
            **s.__dict__,
            "mass": s.mass * scale,
            "inertia": s.inertia * scale,
            "k": s.k * scale,
        }
    )
    got = solve_modes(*_well_posed(scaled), support_constraints(scaled)).omega
    np.testing.assert_allclose(got, ref, atol=1e-9 * ref.max(), rtol=1e-8)


def test_static_deflection_and_support_loads_balance_weight():
    m = 2000.0
    pos = np.column_stack([CORNERS * [1.0, 0.6], np.full(4, -0.5)])
    pos[0, 0] += 0.3  # asymmetric: loads differ
    s = make_system(m, box_inertia(m, 2.0, 1.2, 1.0), pos, [2e5, 2e5, 8e5])
    r = analyse(s)
    assert r.reactions is not None and r.static_deflection is not None
    # The reactions carry the weight: sum of vertical reactions = m g.
    assert r.reactions[:, 2].sum() == pytest.approx(m * 9.80665, rel=1e-10)
    k = r.stiffness_matrix
    load = np.array([0, 0, -m * 9.80665, 0, 0, 0])
    np.testing.assert_allclose(k @ r.static_deflection, load, atol=1e-6 * m)


def test_tension_is_warned():
    # Supports above the CM hanging the body do not go into tension; a support
    # far outboard of an offset CM does. Two springs on one side, one beyond.
    m = 100.0
    pos = np.array([[0.0, 0.5, 0], [0.0, -0.5, 0], [2.0, 0.0, 0], [-1.0, 0.0, 0]])
    s = make_system(
        m, np.diag([10.0, 20.0, 25.0]), pos + np.array([0.5, 0, 0]), [1e4, 1e4, 1e5]
    )
    r = analyse(s)
    assert r.reactions is not None
    assert (r.reactions[:, 2] < 0).any()
    assert any("in tension" in w for w in r.warnings)


def test_no_equilibrium_when_free_to_fall():
    s = make_system(
        10.0, np.eye(3), np.array([[1.0, 0, 0], [-1.0, 0, 0]]), [1e3, 1e3, 0]
    )
    r = analyse(s)
    assert r.static_deflection is None
    assert any("no static equilibrium" in w for w in r.warnings)
    with pytest.raises(ValueError):
        static_deflection(r.stiffness_matrix, np.array([0, 0, -1.0, 0, 0, 0]))


def test_labels_use_dof_names():
    s = make_system(
        100.0,
        np.diag([10.0, 20.0, 25.0]),
        np.column_stack([CORNERS * [1.0, 0.5], np.full(4, -0.5)]),
        [1e4, 1e4, 1e5],
    )
    modes = solve_modes(*matrices(s)[:2])
    for label in modes.labels:
        assert set(label.split("+")) <= set(DOF_NAMES)
