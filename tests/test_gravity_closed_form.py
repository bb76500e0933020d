"""The paper's closed forms with the load stiffness of the weight.

References, each independent of ``closed_form``: the load stiffness of the
four preloads from ``physics.gravity.geometric_stiffness`` (the general
formula), the elastic stiffness assembled support by support
(``rigid_body.matrices``), and ``numpy.linalg.eigvalsh`` of the symmetric
``L^-1 (K_e + K_g) L^-T``; the (Y, phi_x) 2x2 written out by hand.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eli_vib import STANDARD_GRAVITY
from eli_vib.design import SymmetricLayout, System
from eli_vib.physics.closed_form import (
    from_system,
    symmetric_forced,
    symmetric_load_factor,
    symmetric_load_stiffness,
    symmetric_modal,
    symmetric_stiffness,
)
from eli_vib.physics.gravity import geometric_stiffness, load_factor
from eli_vib.physics.rigid_body import matrices

SETTINGS = settings(deadline=None, max_examples=200, derandomize=True, database=None)
G = STANDARD_GRAVITY


def system(mass, jx, jy, jz, a, b, h, kx, ky, kz) -> System:
    pos = np.array([[sx * a, sy * b, -h] for sx in (1, -1) for sy in (1, -1)])
    k = np.array([kx, ky, kz])
    return System(
        mass=mass,
        inertia=np.diag([jx, jy, jz]),
        positions=pos,
        rotations=np.tile(np.eye(3), (4, 1, 1)),
        k=np.tile(k, (4, 1)),
        kr=np.zeros((4, 3)),
        c=np.zeros((4, 3)),
        support_names=("s1", "s2", "s3", "s4"),
        symmetric=SymmetricLayout(a=a, b=b, h=h, k=k, c=np.zeros(3)),
    )


def reference(args) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(sorted signed squares, K_e, K_g) from the general route."""
    s = system(*args)
    m, k_e, _ = matrices(s)
    forces = np.tile([0.0, 0.0, s.mass * G / 4.0], (4, 1))  # W/4 up on the body
    k_g = geometric_stiffness(s.positions, forces)
    ell = np.linalg.cholesky(m)
    inv = np.linalg.inv(ell)
    a = inv @ (k_e + k_g) @ inv.T
    return np.linalg.eigvalsh(0.5 * (a + a.T)), k_e, k_g


def squares(r) -> np.ndarray:
    return np.sort([r[f"p{i}_sq"] for i in range(1, 7)])


# the paper-like platform, a tall stable table, the issue's tipping table
# (1,200 kg at (+-0.9, +-0.3, -1.0), kz 2.66e4: 4 kz b^2 = 9,576 < W h), and a
# hanging platform (supports above the CM: the weight stiffens)
CASES = [
    (1e4, 2e4, 3e4, 4e4, 2.0, 1.5, 0.5, 1e6, 2e6, 3e6),
    (1200.0, 150.0, 400.0, 500.0, 0.9, 0.6, 1.0, 2e4, 2e4, 2.66e4),
    (1200.0, 150.0, 400.0, 500.0, 0.9, 0.3, 1.0, 2e4, 2e4, 2.66e4),
    (800.0, 90.0, 120.0, 150.0, 0.5, 0.4, -0.7, 3e4, 4e4, 1e5),
]


@pytest.mark.parametrize("args", CASES)
def test_signed_squares_equal_the_numeric_6x6(args) -> None:
    r = symmetric_modal(*args, gravity=True)
    ref, _, _ = reference(args)
    # eigvalsh of a matrix whose entries are within 1e3 of each other: each
    # eigenvalue to ~1e-15 of the largest; the smallest here is >= 1e-2 of it
    scale = np.max(np.abs(ref))
    np.testing.assert_allclose(squares(r), ref, rtol=1e-12, atol=1e-13 * scale)
    # the ones away from 0 relatively to 1e-12 as the brief asks
    big = np.abs(ref) > 1e-3 * scale
    np.testing.assert_allclose(squares(r)[big], ref[big], rtol=1e-12)
    # pulsations: the roots of the positive squares, 0 for the unstable
    p = np.sort([r[f"p{i}"] for i in range(1, 7)])
    np.testing.assert_allclose(p, np.sqrt(np.maximum(ref, 0.0)), rtol=1e-12)


def test_the_issues_table_tips_and_says_so() -> None:
    args = CASES[2]
    r = symmetric_modal(*args, gravity=True)
    w_h = 1200.0 * G * 1.0
    assert r["weight_h"] == pytest.approx(w_h, rel=1e-15)
    # 4 kz b^2 / (W h) = 9,576 / 11,768 by hand
    assert r["load_factor"] == pytest.approx(9576.0 / 11767.98, rel=1e-15)
    assert r["p3_sq"] < 0.0 and r["p3"] == 0.0  # the roll (Y, phi_x) diverges
    # its uncoupled square stays positive (4 ky h^2 holds it): only the pair
    # diverges, through its determinant 4 ky (4 kz b^2 - W h) < 0
    assert r["p_phi_x"] > 0.0
    # the paper's idealisation knows nothing of it: a roll of some 0.4 Hz
    paper = symmetric_modal(*args)
    assert paper["load_factor"] is None and paper["weight_h"] == 0.0
    assert 0.3 < paper["p3"] / (2 * math.pi) < 0.5


def test_hand_2x2_of_y_phi_x() -> None:
    """K = [[4ky, 4ky h], [4ky h, 4ky h^2 + 4kz b^2 - W h]], M = diag(m, Jx)."""
    m, jx, _jy, _jz, a, b, h, kx, ky, kz = CASES[1]
    w = m * G
    k11, k12, k22 = 4 * ky, 4 * ky * h, 4 * ky * h * h + 4 * kz * b * b - w * h
    # det(K - lam M) = m Jx lam^2 - (m k22 + Jx k11) lam + (k11 k22 - k12^2)
    tr = m * k22 + jx * k11
    det = k11 * k22 - k12 * k12
    disc = math.sqrt(tr * tr - 4 * m * jx * det)
    lam4 = (tr + disc) / (2 * m * jx)
    lam3 = det / (m * jx * lam4)  # product of the roots over the larger one
    r = symmetric_modal(*CASES[1], gravity=True)
    assert r["p4_sq"] == pytest.approx(lam4, rel=1e-13)
    assert r["p3_sq"] == pytest.approx(lam3, rel=1e-12)
    # the coupling's sign in the code's convention (supports at z = -h): the
    # elastic matrix assembled support by support has K[Y, phi_x] = +4 ky h,
    # and the general load stiffness is -W h on phi_x and phi_y only
    _, k_e, k_g = reference(CASES[1])
    assert k_e[1, 3] == pytest.approx(k12, rel=1e-15)
    assert k_e[3, 3] + k_g[3, 3] == pytest.approx(k22, rel=1e-14)
    np.testing.assert_allclose(k_g, symmetric_load_stiffness(m, h), atol=1e-9 * w)
    assert np.count_nonzero(np.abs(k_g) > 1e-9 * w) == 2
    # and eq. (3) plus this term is the whole matrix
    np.testing.assert_allclose(
        symmetric_stiffness(a, b, h, kx, ky, kz) + symmetric_load_stiffness(m, h),
        k_e + k_g,
        rtol=0,
        atol=1e-12 * np.max(np.abs(k_e)),
    )


@pytest.mark.parametrize("side", [1.0 + 1e-9, 1.0 - 1e-9])
def test_stability_boundary_to_1e_9(side: float) -> None:
    # b < a: the roll about x governs, 4 kz b^2 = W h at side = 1
    m, jx, jy, jz, a, b, h, kx, ky, _ = CASES[2]
    kz = side * m * G * h / (4 * b * b)
    r = symmetric_modal(m, jx, jy, jz, a, b, h, kx, ky, kz, gravity=True)
    assert r["load_factor"] == pytest.approx(side, rel=1e-14)
    assert (r["p3_sq"] > 0) == (side > 1)
    assert (r["p3"] > 0) == (side > 1)
    # the pitch pair is far from its limit (a = 3 b)
    assert r["p1_sq"] > 0
    # the general load factor (pencil of K_e and K_g) agrees
    _, k_e, k_g = reference((m, jx, jy, jz, a, b, h, kx, ky, kz))
    assert float(load_factor(k_e, k_g)) == pytest.approx(side, rel=1e-12)


@SETTINGS
@given(
    st.floats(0.3, 3.0),
    st.floats(0.3, 3.0),
    st.floats(-2.0, 3.0),
    st.floats(0.2, 5.0),
    st.floats(0.2, 5.0),
    st.floats(0.05, 5.0),
)
def test_random_platforms_with_gravity(a, b, h, ux, uy, uz) -> None:
    # stiffness scaled to the weight so that the load term matters: kz near
    # W h / (4 min(a, b)^2) times uz, stable and unstable alike
    m, jx, jy, jz = 1000.0, 300.0, 500.0, 700.0
    k0 = m * G * max(abs(h), 0.1) / (4 * min(a, b) ** 2)
    args = (m, jx, jy, jz, a, b, h, ux * k0, uy * k0, uz * k0)
    r = symmetric_modal(*args, gravity=True)
    ref, _, _ = reference(args)
    # as tests/test_closed_form.RTOL: within ~1e4 in scale, 1e-9 of the largest
    scale = np.max(np.abs(ref))
    np.testing.assert_allclose(squares(r), ref, rtol=1e-9, atol=1e-11 * scale)
    expected = symmetric_load_factor(m, a, b, h, uz * k0)
    assert r["load_factor"] == expected
    if h <= 0:
        assert expected == math.inf and np.all(ref > 0)
    else:
        assert (expected > 1) == bool(np.all(ref > 0))


def test_from_system_follows_gravity_stiffness() -> None:
    s = system(*CASES[1])
    with_g = from_system(s)
    assert with_g == symmetric_modal(*CASES[1], gravity=True)
    assert from_system(replace(s, gravity_stiffness=False)) == symmetric_modal(
        *CASES[1]
    )
    assert with_g is not None and with_g["weight_h"] > 0


@pytest.mark.parametrize("load", ["Mx", "My", "Fx", "Fy", "Fz", "Mz"])
def test_forced_with_gravity_equals_the_linear_solve(load: str) -> None:
    args = CASES[1]
    _, k_e, k_g = reference(args)
    m = np.diag([args[0]] * 3 + list(args[1:4]))
    k = k_e + k_g
    f = np.zeros(6)
    f[("Fx", "Fy", "Fz", "Mx", "My", "Mz").index(load)] = 3.0
    omega = np.array([0.0, 1.3, 4.7, 11.0])  # away from the poles (0.3-9 rad/s)
    got = symmetric_forced(load, omega, *args, amplitude=3.0, gravity=True)
    for n, w in enumerate(omega):
        expected = np.linalg.solve(k - w * w * m, f)
        for i, name in enumerate(("X", "Y", "Z", "phi_x", "phi_y", "phi_z")):
            # a well conditioned 6x6 solve, a few roundings each side
            assert got[name][n] == pytest.approx(expected[i], rel=1e-11, abs=1e-14)
