"""Free directions by geometry, stiff supports, extreme scales, nearly repeated modes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import make_system
from hypothesis import given, settings
from hypothesis import strategies as st

from eli_vib.analysis.modal import analyse
from eli_vib.checks import Limits, run_checks
from eli_vib.physics.rigid_body import matrices, skew

MASS = 1000.0
RADII = np.array([0.5, 0.6, 0.7])
CORNERS = np.array(
    [[1.0, 0.6, -0.3], [-1.0, 0.6, -0.3], [-1.0, -0.6, -0.3], [1.0, -0.6, -0.3]]
)
SOFT = 1.0e5


def pinned_platform(k_pin: float, scale: float = 1.0):
    """Four supports; the first is a pin of stiffness ``k_pin`` on every axis."""
    k = np.full((4, 3), SOFT)
    k[0] = k_pin
    inertia = np.diag(MASS * (scale * RADII) ** 2)
    return make_system(MASS, inertia, scale * CORNERS, k)


def pinned_reference_hz(system) -> np.ndarray:
    """The three modes of the body pivoting about a rigid pin (independent).

    With the pin rigid, the CM moves by phi x (0 - P): q = T phi with
    T = [[P]x; I]; the soft supports alone give the reduced stiffness.
    """
    p = system.positions[0]
    t = np.vstack([skew(p), np.eye(3)])  # X_cm = -phi x P = P x phi
    soft = dataclasses.replace(
        system,
        positions=system.positions[1:],
        rotations=system.rotations[1:],
        k=system.k[1:],
        kr=system.kr[1:],
        c=system.c[1:],
        support_names=system.support_names[1:],
    )
    m, k, _ = matrices(soft)
    lam = np.linalg.eigvals(np.linalg.solve(t.T @ m @ t, t.T @ k @ t))
    return np.sort(np.sqrt(lam.real)) / (2 * np.pi)


@pytest.mark.parametrize("k_pin", [1e9, 1e12, 1e15])
def test_a_stiff_support_is_a_high_mode_never_a_free_one(k_pin):
    system = pinned_platform(k_pin)
    r = analyse(system)
    assert not r.modes.rigid.any()
    assert r.static_deflection is not None  # it stands
    low = r.modes.frequency_hz[:3]
    # The pinned reference is the limit k_pin -> inf; the difference is of
    # order SOFT / k_pin (1e-4 at 1e9), plus round-off of the 1e10 spread.
    assert low == pytest.approx(
        pinned_reference_hz(system), rel=max(2e-3 * SOFT / k_pin * 1e4, 1e-6)
    )
    # ... and the pin's own modes are far above.
    assert r.modes.frequency_hz[3] > 10 * low[-1]


def test_the_gate_fails_a_pinned_platform_below_its_minimum():
    r = analyse(pinned_platform(1e15))
    lowest = float(r.modes.frequency_hz[0])
    results = run_checks(r, Limits(frequency_min_hz=lowest * 1.01))
    assert not results[0].passed and results[0].value == pytest.approx(lowest)


@pytest.mark.parametrize("scale", [1e-6, 1e-3, 1.0, 1e3, 1e6])
def test_frequencies_do_not_depend_on_the_size_of_the_layout(scale):
    # Scaling positions and radii of gyration together leaves k/m and
    # k r^2 / (m rho^2) unchanged: the same six frequencies.
    ref = analyse(pinned_platform(1e7)).modes.frequency_hz
    r = analyse(pinned_platform(1e7, scale))
    assert not r.modes.rigid.any()
    # 1e-9: round-off of the eigen-solve, amplified by the spread 1e2 of the
    # stiffnesses; far below any physical difference.
    np.testing.assert_allclose(r.modes.frequency_hz, ref, rtol=1e-9)


def test_a_tiny_inertia_gives_high_rotational_modes_not_free_ones():
    inertia = np.diag(MASS * np.full(3, 1e-6) ** 2)
    r = analyse(make_system(MASS, inertia, CORNERS, np.full((4, 3), SOFT)))
    assert not r.modes.rigid.any()
    assert np.sum(r.modes.frequency_hz > 1e4) == 3  # rotations, J ~ 1e-9
    # The three translations: with J -> 0 the rotations are massless and
    # follow statically (Guyan condensation, exact in the limit, error of
    # order J / (m r^2) = 1e-12).
    _, k, _ = matrices(make_system(MASS, inertia, CORNERS, np.full((4, 3), SOFT)))
    k_eff = k[:3, :3] - k[:3, 3:] @ np.linalg.solve(k[3:, 3:], k[3:, :3])
    expected = np.sqrt(np.sort(np.linalg.eigvalsh(k_eff)) / MASS) / (2 * np.pi)
    np.testing.assert_allclose(np.sort(r.modes.frequency_hz)[:3], expected, rtol=1e-6)


def test_free_directions_come_from_geometry():
    # Only vertical stiffness: X, Y and phi_z are free, whatever the values.
    for kz in (1e-3, 1.0, 1e5, 1e15):
        k = np.zeros((4, 3))
        k[:, 2] = kz
        r = analyse(make_system(MASS, np.diag(MASS * RADII**2), CORNERS, k))
        assert r.modes.rigid.sum() == 3
        assert set(r.modes.labels[:3]) == {"X", "Y", "phi_z"}
    # Supports on a line along x with vertical stiffness: only Z and phi_y
    # are restrained.
    line = np.array([[x, 0.0, 0.0] for x in (-1.0, 0.0, 2.0)])
    r = analyse(make_system(MASS, np.diag(MASS * RADII**2), line, [0.0, 0.0, SOFT]))
    assert r.modes.rigid.sum() == 4


def square_table(xy: float):
    inertia = np.array([[80.0, xy, 0.0], [xy, 80.0, 0.0], [0.0, 0.0, 150.0]])
    pos = np.array(
        [[sx * 0.5, sy * 0.5, -0.4] for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    )
    return make_system(500.0, inertia, pos, [2e5, 2e5, 5e5])


@pytest.mark.parametrize("xy", [1e-10, 1e-8, 1e-6, 1e-4])
def test_nearly_repeated_modes_keep_their_labels_and_energies(xy):
    ref = analyse(square_table(0.0))
    r = analyse(square_table(xy))
    assert r.modes.labels == ref.modes.labels
    # Energies move continuously: by about xy / J (1e-6 at 1e-4), not 50 %.
    np.testing.assert_allclose(r.modes.energy, ref.modes.energy, atol=1e-4)
    assert r.modes.repeated == ref.modes.repeated == ((0, 1), (4, 5))
    assert any("repeated frequencies" in w for w in r.warnings)
    decoupled = Limits(decoupling_min_energy=0.9)
    assert [c.passed for c in run_checks(r, decoupled)] == [
        c.passed for c in run_checks(ref, decoupled)
    ]


@settings(max_examples=60, deadline=None)
@given(
    k_pin=st.floats(1e3, 1e16),
    scale=st.floats(1e-4, 1e4),
)
def test_restrained_platforms_have_six_positive_modes(k_pin, scale):
    r = analyse(pinned_platform(k_pin, scale))
    assert not r.modes.rigid.any()
    assert np.all(r.modes.omega > 0)
    # M-orthonormal shapes (the solver's invariant), to round-off.
    m, _, _ = matrices(pinned_platform(k_pin, scale))
    v = r.modes.shapes
    np.testing.assert_allclose(v.T @ m @ v, np.eye(6), atol=1e-8)
