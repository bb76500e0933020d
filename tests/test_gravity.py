"""The load (geometric) stiffness of the weight and the stability it decides.

References: the second-order work of the preloads computed numerically
from exact finite rotations (Rodrigues), textbook pendulums, and the
symmetric layout's 2x2 by hand (docs/gravity.md).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import make_system

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis.modal import analyse
from eli_vib.physics.gravity import geometric_stiffness, load_factor

G = STANDARD_GRAVITY


def rotation(phi: np.ndarray) -> np.ndarray:
    """Exact rotation matrix of the rotation vector ``phi`` (Rodrigues)."""
    angle = float(np.linalg.norm(phi))
    if angle == 0:
        return np.eye(3)
    k = phi / angle
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx


def test_load_stiffness_is_the_second_order_work_of_the_preloads():
    # Arbitrary (non-vertical) forces in moment equilibrium about the CM:
    # V(phi) = -sum F . (R(phi) - I) r; its Hessian at 0 by central
    # differences of exact rotations is K_g (the linear part cancels).
    rng = np.random.default_rng(3)
    r = rng.normal(size=(5, 3))
    f = rng.normal(size=(5, 3))
    # the fifth force balances the moment of the others: f4 normal to the
    # moment c it must give, at r4 = (f4 x c) / |f4|^2 (then r4 x f4 = c)
    c = -np.sum(np.cross(r[:4], f[:4]), axis=0)
    f[4] -= (f[4] @ c) / (c @ c) * c
    r[4] = np.cross(f[4], c) / (f[4] @ f[4])
    assert np.allclose(np.sum(np.cross(r, f), axis=0), 0, atol=1e-12)

    def v(phi: np.ndarray) -> float:
        rot = rotation(phi)
        return -float(np.sum(f * ((rot - np.eye(3)) @ r.T).T))

    h = 1e-4
    hess = np.zeros((3, 3))
    e = np.eye(3) * h
    for i in range(3):
        for j in range(3):
            hess[i, j] = (
                v(e[i] + e[j]) - v(e[i] - e[j]) - v(-e[i] + e[j]) + v(-e[i] - e[j])
            ) / (4 * h * h)
    kg = geometric_stiffness(r, f)
    # central differences of a smooth function: error O(h^2) ~ 1e-8 of the
    # entries (which are of order 1)
    np.testing.assert_allclose(kg[3:, 3:], hess, atol=1e-6)
    assert not np.any(kg[:3, :]) and not np.any(kg[:, :3])


def test_vertical_preloads_under_the_cm_give_minus_w_h_on_rocking():
    w, h = 1.2e4, 0.7
    pos = np.array([[1.0, 0.5, -h], [-1.0, 0.5, -h], [-1.0, -0.5, -h], [1, -0.5, -h]])
    kg = geometric_stiffness(pos, np.tile([0, 0, w / 4], (4, 1)))
    np.testing.assert_allclose(kg[3:, 3:], np.diag([-w * h, -w * h, 0.0]), atol=1e-9)
    # hanging from above the CM: the pendulum's +W L
    kg = geometric_stiffness(-pos, np.tile([0, 0, w / 4], (4, 1)))
    np.testing.assert_allclose(np.diag(kg)[3:], [w * h, w * h, 0.0], atol=1e-9)


MASS, JX, JY, JZ = 1200.0, 300.0, 500.0, 400.0
A, B, H = 0.9, 0.3, 1.0
KXY = 2e4


def tall_table(kz: float, gravity: bool = True, b: float = B):
    pos = [[sx * A, sy * b, -H] for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    return make_system(
        MASS, np.diag([JX, JY, JZ]), pos, [KXY, KXY, kz], gravity=gravity
    )


def test_the_roll_pair_with_gravity_matches_the_hand_2x2():
    kz = 4e4
    r = analyse(tall_table(kz))
    w = MASS * G
    # (Y, phi_x): K = [[4ky, 4ky h], [4ky h, 4ky h^2 + 4kz b^2 - W h]],
    # M = diag(m, Jx); generalized eigenvalues by the 2x2 characteristic
    # polynomial, independent of the package
    k11, k12 = 4 * KXY, 4 * KXY * H
    k22 = 4 * KXY * H**2 + 4 * kz * B**2 - w * H
    tr = k11 / MASS + k22 / JX
    det = (k11 * k22 - k12**2) / (MASS * JX)
    lam = np.array([tr - math.sqrt(tr**2 - 4 * det), tr + math.sqrt(tr**2 - 4 * det)])
    lam /= 2
    roll = [
        j
        for j, lab in enumerate(r.modes.labels)
        if set(lab.split("+")) <= {"Y", "phi_x"}
    ]
    # two eigen-solvers of a well-conditioned pencil: 1e-10
    np.testing.assert_allclose(np.sort(r.modes.omega[roll] ** 2), lam, rtol=1e-10)
    assert r.stability is not None and r.stability.stable
    # the load factor of the pair: det = 0 at 4 kz b^2 = lambda W h
    assert r.stability.load_factor == pytest.approx(4 * kz * B**2 / (w * H), rel=1e-12)


@pytest.mark.parametrize("side", [+1, -1])
def test_the_stability_boundary_is_met_to_1e_9_on_both_sides(side):
    kz_limit = MASS * G * H / (4 * B**2)
    r = analyse(tall_table(kz_limit * (1 + side * 1e-9)))
    assert r.stability is not None
    assert r.stability.stable is (side > 0)
    assert (len(r.stability.unstable_modes) == 0) is (side > 0)
    assert r.stability.load_factor == pytest.approx(1 + side * 1e-9, abs=1e-13)


def test_the_issues_tall_table_is_unstable_with_exact_advice():
    r = analyse(tall_table(2.66e4))
    s = r.stability
    assert s is not None and not s.stable
    lam = 4 * 2.66e4 * B**2 / (MASS * G * H)  # 9,576 / 11,768 = 0.8137
    assert s.load_factor == pytest.approx(lam, rel=1e-12)
    # the load factor is proportional to the stiffness: exactly 1/lambda
    assert s.stiffness_factor == pytest.approx(1 / lam, rel=1e-12)
    # critical height: 4 kz b^2 = W h_c; spacing factor: s^2 lambda = 1
    # (bisection to 1e-9 relative)
    assert s.critical_height_m == pytest.approx(lam * H, rel=1e-8)
    assert s.critical_spacing_factor == pytest.approx(1 / math.sqrt(lam), rel=1e-8)
    [u] = s.unstable_modes
    assert u.label.startswith("Y") or u.label.startswith("phi_x")
    assert any("statically unstable" in w for w in r.warnings)
    assert any("less than 2 x" in w for w in r.warnings)  # 0.6 m < 2 x 1 m


def test_without_gravity_the_modes_are_the_elastic_ones_but_stability_is_assessed():
    r = analyse(tall_table(2.66e4, gravity=False))
    m = np.diag([MASS] * 3 + [JX, JY, JZ])
    lam = np.linalg.eigvals(np.linalg.solve(m, r.elastic_stiffness))
    np.testing.assert_allclose(np.sort(r.modes.omega**2), np.sort(lam.real), rtol=1e-9)
    assert r.stability is not None and not r.stability.stable
    assert r.stability.unstable_modes  # named from the total stiffness


def test_an_inverted_pendulum():
    # One support a height h under the CM, rotational stiffness k_theta,
    # held laterally by very stiff springs: the body pivots about the
    # support, omega^2 = (k_theta - W h) / (J + m h^2).
    m, jx, jy, jz, h, kt = 50.0, 2.0, 3.0, 1.5, 0.4, 900.0
    system = make_system(
        m,
        np.diag([jx, jy, jz]),
        [[0.0, 0.0, -h]],
        [1e12, 1e12, 1e6],
        kr=[kt, kt, 1e5],
        gravity=True,
    )
    r = analyse(system)
    w = m * G
    expected = sorted((kt - w * h) / (j + m * h * h) for j in (jx, jy))
    # the pivot is the limit of stiff lateral springs: error ~ k_theta / (k h^2)
    np.testing.assert_allclose(np.sort(r.modes.omega**2)[:2], expected, rtol=1e-6)
    # the pivot's load factor is k_theta / (W h) (the lateral springs carry
    # no moment): 180 / 196.1 tips, 225 / 196.1 stands
    for k_x, stable in ((180.0, False), (225.0, True)):
        s = analyse(dataclasses.replace(system, kr=np.array([[k_x, kt, 1e5]])))
        assert s.stability is not None and s.stability.stable is stable
        # exact whatever the lateral stiffness (det = k (k_theta - lambda W h));
        # the pencil's condition, k h^2 / k_theta ~ 1e9, costs 1e-7 of round-off
        assert s.stability.load_factor == pytest.approx(k_x / (w * h), rel=1e-6)


def test_a_body_hanging_below_its_support_swings_as_a_compound_pendulum():
    m, rho, length = 20.0, 0.3, 1.5
    j = m * rho**2
    system = make_system(
        m,
        np.diag([j, j, j]),
        [[0.0, 0.0, length]],
        [1e11, 1e11, 1e11],
        kr=[0.0, 0.0, 50.0],  # yaw held softly (not part of the pendulum)
        gravity=True,
    )
    r = analyse(system)
    assert r.stability is not None and r.stability.stable
    expected = G * length / (length**2 + rho**2)
    swing = np.sort(r.modes.omega**2)[:2]
    # stiff springs: the pendulum is their limit (error ~ W / (k L) ~ 1e-9)
    np.testing.assert_allclose(swing, [expected, expected], rtol=1e-7)


def test_load_factor_of_a_stack_broadcasts():
    kz = np.array([1e4, 2.66e4, 5e4])
    pos = np.array(
        [[sx * A, sy * B, -H] for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    )
    ke = np.stack([analyse(tall_table(k)).elastic_stiffness for k in kz])
    kg = geometric_stiffness(pos, np.tile([0, 0, MASS * G / 4], (4, 1)))
    got = load_factor(ke, np.broadcast_to(kg, ke.shape))
    np.testing.assert_allclose(got, 4 * kz * B**2 / (MASS * G * H), rtol=1e-12)


def test_a_floor_tilt_drives_the_body_through_the_springs_only():
    # M q'' + C (q' - q_g') + K_e (q - q_g) + K_g q = 0: the weight acts on
    # the absolute rotation, the springs on the relative motion, so
    # (K_e + K_g - w^2 M + i w C) Q = (K_e + i w C) Q_g, solved directly here
    # at each frequency (numpy, no modes).
    system = dataclasses.replace(
        tall_table(5e4), c=np.tile([300.0, 300.0, 500.0], (4, 1))
    )
    r = analyse(system)
    m, c = r.mass_matrix, r.damping_matrix
    ke, kg = r.elastic_stiffness, r.gravity_matrix
    omega = 2 * np.pi * np.array([0.05, 0.7, 1.3, 4.0])
    tilt = np.array([0, 0, 0, 1e-3, 2e-3, 0.0])
    got = r.response_model.response(omega, None, tilt)
    for i, w in enumerate(omega):
        z = ke + kg - w * w * m + 1j * w * c
        want = np.linalg.solve(z, (ke + 1j * w * c) @ tilt)
        # modal superposition against a direct solve of a pencil of
        # condition ~1e3: 1e-9 of the largest component
        np.testing.assert_allclose(got[i], want, atol=1e-9 * np.abs(want).max())
    # quasi-static: the rocking follows the tilt amplified by 1/(1 - 1/lambda)
    assert r.stability is not None
    lam_x = r.stability.load_factor  # the roll pair governs (b < a)
    assert abs(got[0][3]) > 1e-3 * (1 + 0.5 / lam_x)
