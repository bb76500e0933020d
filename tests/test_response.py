"""Tests of eli_vib.response (harmonic response) and eli_vib.plot."""

from __future__ import annotations

import builtins
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracle import direct_response

from eli_vib import DOF_NAMES
from eli_vib.design import System
from eli_vib.physics.frf import receptance, response, response_model
from eli_vib.physics.modal import solve_modes
from eli_vib.physics.peaks import find_peaks, frequency_grid
from eli_vib.physics.rigid_body import (
    base_input_to_displacement,
    force_at_point,
    matrices,
    point_motion,
    point_transform,
    rotation_matrix,
)

# ---------------------------------------------------------------------------
# test platforms
# ---------------------------------------------------------------------------


def four_supports(
    mass: float = 5.4e7,
    radii: tuple[float, float, float] = (10.3, 26.1, 27.9),
    a: float = 40.0,
    b: float = 15.0,
    h: float = 3.5,
    k: tuple[float, float, float] = (5e8, 5e8, 1.2e9),
    c: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> System:
    """Build the paper's layout: four identical supports at (+-a, +-b, -h)."""
    pos = np.array([[sx * a, sy * b, -h] for sx in (1, -1) for sy in (1, -1)])
    n = len(pos)
    return System(
        mass=mass,
        inertia=np.diag(mass * np.asarray(radii) ** 2),
        positions=pos,
        rotations=np.tile(np.eye(3), (n, 1, 1)),
        k=np.tile(np.asarray(k, float), (n, 1)),
        kr=np.zeros((n, 3)),
        c=np.tile(np.asarray(c, float), (n, 1)),
        support_names=tuple(f"S{i + 1}" for i in range(n)),
    )


@st.composite
def platforms(draw: st.DrawFn) -> System:
    """Random, fully supported platforms with rotated, unequal supports."""
    n = draw(st.integers(3, 6))
    floats = st.floats
    pos = np.array(
        [
            [
                draw(floats(-20, 20)),
                draw(floats(-20, 20)),
                draw(floats(-5, 0)),
            ]
            for _ in range(n)
        ]
    )
    # Keep the supports well spread so that every DOF is stiff.
    pos[:3, :2] = [[-15.0, -10.0], [15.0, -10.0], [0.0, 12.0]]
    angles = np.array([[draw(floats(-30, 30)) for _ in range(3)] for _ in range(n)])
    k = np.array([[draw(floats(1e6, 1e8)) for _ in range(3)] for _ in range(n)])
    c = np.array([[draw(floats(0, 1e6)) for _ in range(3)] for _ in range(n)])
    mass = draw(floats(1e3, 1e6))
    radii = np.array([draw(floats(1, 20)) for _ in range(3)])
    return System(
        mass=mass,
        inertia=np.diag(mass * radii**2),
        positions=pos,
        rotations=rotation_matrix(angles),
        k=k,
        kr=np.zeros((n, 3)),
        c=c,
        support_names=tuple(f"S{i + 1}" for i in range(n)),
    )


def off_resonance(omega_n: np.ndarray, n: int = 400) -> np.ndarray:
    """Frequencies from 0.05 to 5 times the natural range, 3 % away from each."""
    top = omega_n.max()
    w = np.geomspace(0.05 * omega_n[omega_n > 0].min(), 5 * top, n)
    near = np.any(np.abs(w[:, None] / omega_n[None, omega_n > 0] - 1) < 0.03, 1)
    return w[~near]


def rel_err(a: np.ndarray, b: np.ndarray) -> float:
    """Largest per-frequency relative error (vector 2-norm over the DOF)."""
    a2 = a.reshape(a.shape[0], -1)
    b2 = b.reshape(b.shape[0], -1)
    return float(np.max(np.linalg.norm(a2 - b2, axis=1) / np.linalg.norm(b2, axis=1)))


LOAD = force_at_point([12.0, -4.0, 2.0], [3e5, -2e5, 1e6])
GROUND = np.array([1e-4, -2e-4, 3e-4, 1e-6, -2e-6, 5e-7], dtype=complex)
REALISTIC = four_supports(c=(2e6, 3e6, 1e7))

# ---------------------------------------------------------------------------
# static limit
# ---------------------------------------------------------------------------


@settings(max_examples=40, deadline=None)
@given(platforms())
def test_static_limit_equals_k_inverse(system: System) -> None:
    m, k, c = matrices(system)
    static = np.linalg.solve(k, LOAD.real)
    at_zero = response(m, k, c, 0.0, LOAD, zeta=0.03)
    # rtol: a 6x6 solve of a matrix with condition number up to ~1e6
    # (unit mix N/m vs N m/rad) loses ~6 of 16 digits.
    np.testing.assert_allclose(at_zero, static, rtol=1e-9, atol=0)
    w1 = solve_modes(m, k).omega.min()
    near_zero = response(m, k, c, 1e-9 * w1, LOAD, zeta=0.03)
    # The dynamic terms are O((omega / omega_1)^2 + 2 zeta omega / omega_1);
    # the random dampers reach zeta ~ 10, so <= 2e-8 at omega = 1e-9 omega_1.
    np.testing.assert_allclose(
        near_zero, static, rtol=1e-6, atol=1e-6 * np.abs(static).max()
    )


def test_static_ground_motion_moves_body_rigidly() -> None:
    m, k, c = matrices(REALISTIC)
    q = response(m, k, c, 0.0, None, ground=GROUND, eta=0.05)
    # At omega = 0 the body follows the floor exactly (K (q - q_g) = 0):
    # only round-off of the modal transformation remains.
    np.testing.assert_allclose(q, GROUND, rtol=1e-12, atol=0)


# ---------------------------------------------------------------------------
# reciprocity and agreement of the two paths with the direct solve
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("damp", "kwargs"),
    [
        ("viscous", {}),
        ("viscous+eta", {"eta": 0.04}),
        ("zeta", {"zeta": 0.05}),
        ("eta", {"eta": 0.1}),
    ],
)
def test_receptance_is_symmetric(damp: str, kwargs: dict) -> None:
    m, k, c = matrices(REALISTIC)
    c = c if damp.startswith("viscous") else None
    model = response_model(m, k, c, **kwargs)
    assert model.classical == (c is None)  # viscous C here is non-classical
    w = np.geomspace(0.1, 60.0, 300)
    h = model.receptance(w)
    scale = np.abs(h).max(axis=(1, 2))[:, None, None]
    # Reciprocity holds exactly; the state-space residues are computed from
    # a non-symmetric eigen-decomposition, so allow round-off ~1e-13 of the
    # largest entry (eigenvector condition number ~10).
    assert np.all(np.abs(h - h.transpose(0, 2, 1)) <= 1e-12 * scale)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"zeta": 0.02},
        {"zeta": [0.01, 0.02, 0.03, 0.05, 0.08, 0.13]},
        {"eta": 0.06},
        {"viscous": True},
        {"viscous": True, "zeta": 0.02, "eta": 0.03},
    ],
)
def test_fast_paths_match_direct_solve(kwargs: dict) -> None:
    m, k, c = matrices(REALISTIC)
    c = c if kwargs.pop("viscous", False) else None
    w = off_resonance(solve_modes(m, k).omega)
    fast = response(m, k, c, w, LOAD, ground=GROUND, **kwargs)
    slow = direct_response(m, k, c, w, LOAD, ground=GROUND, **kwargs)
    # Both are exact; differences are round-off of the eigen-decompositions
    # and of the 6x6 solves (condition ~1e3 away from resonance): 1e-9.
    assert rel_err(fast, slow) < 1e-9
    h = receptance(m, k, c, w, **kwargs)
    zeta = kwargs.get("zeta")
    eta = kwargs.get("eta")
    cols = [
        direct_response(m, k, c, w, np.eye(6)[j], zeta=zeta, eta=eta) for j in range(6)
    ]
    assert rel_err(h, np.stack(cols, axis=-1)) < 1e-9


@settings(max_examples=40, deadline=None)
@given(platforms(), st.floats(0.0, 0.2), st.floats(0.0, 0.2))
def test_fast_matches_direct_random_platforms(
    system: System, zeta: float, eta: float
) -> None:
    m, k, c = matrices(system)
    model = response_model(m, k, c, zeta=zeta, eta=eta)
    w = off_resonance(model.omega_n, n=120)
    fast = model.response(w, LOAD, GROUND)
    slow = direct_response(m, k, c, w, LOAD, zeta=zeta, eta=eta, ground=GROUND)
    # Random rotated supports make a general non-classical C; the state
    # space eigenvectors are accepted up to condition 1e6, so allow 1e-9.
    assert rel_err(fast, slow) < 1e-9
    h = model.receptance(w)
    scale = np.abs(h).max(axis=(1, 2))[:, None, None]
    # Reciprocity to round-off times the eigenvector condition (<= 1e6).
    assert np.all(np.abs(h - h.transpose(0, 2, 1)) <= 1e-9 * scale)


def test_per_frequency_inputs_match_constant_inputs() -> None:
    m, k, c = matrices(REALISTIC)
    w = np.geomspace(0.5, 20.0, 50)
    model = response_model(m, k, c, zeta=0.01)
    const = model.response(w, LOAD, GROUND)
    per = model.response(w, np.tile(LOAD, (w.size, 1)), np.tile(GROUND, (w.size, 1)))
    # Same arithmetic, grouped differently: round-off only.
    assert rel_err(per, const) < 1e-12


def test_near_defective_group_falls_back_to_solves() -> None:
    # Two modes at the same frequency; damping [[1, 1], [1, 1]] w makes the
    # combination (1, 1) exactly critically damped (a Jordan block in the
    # state space) and (1, -1) undamped.
    wn = 10.0
    m = np.eye(6)
    k = np.diag([wn**2, wn**2, 4e2, 9e2, 1.6e3, 2.5e3])
    c = np.zeros((6, 6))
    c[:2, :2] = wn
    model = response_model(m, k, c)
    assert len(model.solved) == 1
    w = np.array([1.0, 5.0, 9.0, 11.0, 27.0])  # the other modes: 20..50 rad/s
    fast = model.response(w, np.ones(6), np.ones(6))
    slow = direct_response(m, k, c, w, np.ones(6), ground=np.ones(6))
    # Both are per-frequency solves of well-conditioned systems: round-off.
    assert rel_err(fast, slow) < 1e-12
    at_wn = model.response(wn, np.ones(6))
    assert not np.any(np.isnan(at_wn))
    assert np.all(np.isinf(at_wn[:2]))


# ---------------------------------------------------------------------------
# known analytic answers
# ---------------------------------------------------------------------------


def one_dof_transmissibility(r: np.ndarray, zeta: float) -> np.ndarray:
    return np.sqrt((1 + (2 * zeta * r) ** 2) / ((1 - r**2) ** 2 + (2 * zeta * r) ** 2))


@pytest.mark.parametrize("model_damping", ["viscous", "modal"])
@pytest.mark.parametrize("zeta", [0.01, 0.1, 0.5])
def test_vertical_transmissibility_one_dof(model_damping: str, zeta: float) -> None:
    mass, kz = 2.0e4, 5.0e6
    k_total = 4 * kz
    c_total = 2 * zeta * np.sqrt(k_total * mass)
    viscous = model_damping == "viscous"
    system = four_supports(
        mass=mass,
        radii=(1.5, 2.5, 3.0),
        a=2.0,
        b=1.2,
        h=0.4,
        k=(3e6, 4e6, kz),
        c=(0.0, 0.0, c_total / 4 if viscous else 0.0),
    )
    m, k, c = matrices(system)
    modes = solve_modes(m, k)
    z_mode = int(np.argmax(np.abs(modes.shapes[2])))
    zetas = np.zeros(6)
    zetas[z_mode] = zeta
    wn = np.sqrt(k_total / mass)
    r = np.geomspace(0.05, 20, 500)
    ground = np.array([0, 0, 1e-3, 0, 0, 0], dtype=complex)
    q = response(m, k, c, r * wn, None, ground=ground, zeta=None if viscous else zetas)
    # The vertical DOF is decoupled by symmetry, so Z / Z_g is the one-DOF
    # transmissibility; only round-off remains.
    np.testing.assert_allclose(
        np.abs(q[:, 2]) / 1e-3, one_dof_transmissibility(r, zeta), rtol=1e-11
    )
    # Nothing else moves (symmetry), to round-off of the modal sums.
    assert np.abs(q[:, [0, 1, 3, 4, 5]]).max() < 1e-12 * 1e-3


def test_pitch_moment_paper_eq46() -> None:
    # Eq. (46) of the support-vibrations paper: undamped (Y, phi_x) response
    # to a harmonic pitch moment M0x, closed form.
    a, b, h = 40.0, 15.0, 3.5
    kx, ky, kz = 5e8, 6e8, 1.2e9
    system = four_supports(a=a, b=b, h=h, k=(kx, ky, kz))
    m, k, _ = matrices(system)
    mass, jx = system.mass, system.inertia[0, 0]
    m0 = 1e7
    w = np.array([0.3, 2.0, 5.0, 9.0, 20.0])
    det = (4 * ky - mass * w**2) * (4 * (b**2 * kz + h**2 * ky) - jx * w**2) - 16 * (
        h**2 * ky**2
    )
    a_y = -4 * h * ky * m0 / det
    a_phi = (4 * ky - mass * w**2) * m0 / det
    q = response(m, k, None, w, np.array([0, 0, 0, m0, 0, 0]))
    # Closed form vs modal sum; conditioning of the 2x2 determinant ~1e3.
    np.testing.assert_allclose(q[:, 1].real, a_y, rtol=1e-11)
    np.testing.assert_allclose(q[:, 3].real, a_phi, rtol=1e-11)
    assert np.all(q[:, [0, 2, 4, 5]] == 0)


@pytest.mark.parametrize(
    "kwargs",
    [{"viscous": True}, {"zeta": 0.04}, {"eta": 0.08}, {"zeta": 0.01, "eta": 0.02}],
)
def test_power_balance(kwargs: dict) -> None:
    m, k, c = matrices(REALISTIC)
    viscous = kwargs.pop("viscous", False)
    c_visc = c if viscous else np.zeros((6, 6))
    zeta = kwargs.get("zeta")
    eta = kwargs.get("eta", 0.0)
    modes = solve_modes(m, k)
    z = np.zeros(6) if zeta is None else np.full(6, zeta)
    mphi = m @ modes.shapes
    c_total = c_visc + mphi @ np.diag(2 * z * modes.omega) @ mphi.T
    w = np.geomspace(0.2, 40.0, 200)
    q = response(m, k, c_visc if viscous else None, w, LOAD, **kwargs)
    p_in = 0.5 * np.real(np.conj(LOAD) @ (1j * w[:, None] * q).T)
    p_visc = 0.5 * w**2 * np.einsum("fi,ij,fj->f", q.conj(), c_total, q).real
    # Structural damping force i eta K Q against velocity i omega Q:
    # mean power 1/2 omega eta Q^H K Q.
    p_struct = 0.5 * w * eta * np.einsum("fi,ij,fj->f", q.conj(), k, q).real
    # Energy balance is exact; round-off of Q^H C Q with entries of mixed
    # units (m, rad) is ~1e-13 relative.
    np.testing.assert_allclose(p_in, p_visc + p_struct, rtol=1e-10)
    assert np.all(p_in > 0)


# ---------------------------------------------------------------------------
# peaks
# ---------------------------------------------------------------------------


@settings(max_examples=25, deadline=None)
@given(st.floats(0.005, 0.6))
def test_peak_refinement_recovers_one_dof_peak(zeta: float) -> None:
    mass, kz = 1.0e3, 2.5e5
    k_total = 4 * kz
    system = four_supports(
        mass=mass,
        radii=(0.8, 1.1, 1.3),
        a=1.0,
        b=0.6,
        h=0.2,
        k=(1e5, 1e5, kz),
        c=(0, 0, 2 * zeta * np.sqrt(k_total * mass) / 4),
    )
    m, k, c = matrices(system)
    model = response_model(m, k, c)
    natural_hz = model.omega_n / (2 * np.pi)
    grid = frequency_grid(0.5, 50.0, 60, True, natural_hz)
    load = np.array([0, 0, 1.0, 0, 0, 0])
    q = model.response(2 * np.pi * grid, load)

    def evaluate(f_hz: float) -> np.ndarray:
        return model.response(2 * np.pi * f_hz, load)

    peaks = find_peaks(grid, q, evaluate, natural_hz)
    fn = np.sqrt(k_total / mass) / (2 * np.pi)
    assert [p.dof for p in peaks] == ["Z"]  # other DOFs are exactly 0
    peak = peaks[0]
    # Refinement targets rtol = 1e-6 on the frequency; the amplitude is flat
    # at the maximum so it is exact to ~1e-12.
    assert peak.frequency_hz == pytest.approx(fn * np.sqrt(1 - 2 * zeta**2), rel=1e-6)
    expected = 1 / (2 * zeta * np.sqrt(1 - zeta**2)) / k_total
    assert peak.amplitude == pytest.approx(expected, rel=1e-6)
    assert peak.static_amplitude == pytest.approx(1 / k_total, rel=1e-12)
    assert peak.amplification == pytest.approx(expected * k_total, rel=1e-6)
    nearest = np.argmin(np.abs(natural_hz - peak.frequency_hz))
    assert peak.mode == nearest + 1
    if zeta < 0.1:  # a lightly damped peak sits next to its own mode
        assert natural_hz[peak.mode - 1] == pytest.approx(fn, rel=1e-12)


def test_undamped_peaks_are_infinite_at_natural_frequencies() -> None:
    m, k, _ = matrices(REALISTIC)
    model = response_model(m, k)
    natural_hz = model.omega_n / (2 * np.pi)
    grid = frequency_grid(0.1, 10.0, 200, True, natural_hz)
    # Round trip through Hz, as the CLI does: the snap to resonance makes
    # these exact natural frequencies.
    q = model.response(2 * np.pi * grid, LOAD)
    assert not np.any(np.isnan(q))
    peaks = find_peaks(
        grid, q, lambda f: model.response(2 * np.pi * f, LOAD), natural_hz
    )
    infinite = [p for p in peaks if p.amplitude == np.inf]
    assert {p.mode for p in infinite} == set(range(1, 7))  # all excited
    for p in infinite:
        assert p.frequency_hz == natural_hz[p.mode - 1]
        assert p.amplification == np.inf  # static response is finite
    # Any finite peak is a genuine local maximum between resonances (two
    # modes of opposite sign can make a bump below the first resonance).
    for p in peaks:
        if p.amplitude < np.inf:
            j = DOF_NAMES.index(p.dof)
            for f in p.frequency_hz * np.array([1 - 1e-4, 1 + 1e-4]):
                assert abs(model.response(2 * np.pi * f, LOAD)[j]) < p.amplitude


# ---------------------------------------------------------------------------
# infinities, never nan
# ---------------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(platforms())
def test_undamped_at_natural_frequency_is_inf_not_nan(system: System) -> None:
    m, k, _ = matrices(system)
    model = response_model(m, k)
    w = np.concatenate([[0.0], model.omega_n])
    q = model.response(w, LOAD, GROUND)
    h = model.receptance(w)
    assert not np.any(np.isnan(q))
    assert not np.any(np.isnan(h))
    # Every mode is excited by LOAD, so each resonance is unbounded somewhere.
    assert np.all(np.any(np.isinf(q[1:]), axis=1))
    assert np.all(np.any(np.isinf(h[1:]), axis=(1, 2)))


def test_free_mode_mass_line() -> None:
    # No support stiffness along x: X is free (the supports' k_x = 0 also
    # removes the X-phi_y coupling).
    mass = 1.0e3
    system = four_supports(
        mass=mass, radii=(1.0, 2.0, 2.5), a=1.0, b=0.5, h=0.3, k=(0.0, 1e5, 2e5)
    )
    m, k, _ = matrices(system)
    model = response_model(m, k)
    assert model.rigid.sum() == 1
    w = np.array([0.0, 0.5, 3.0, 50.0])
    fx = np.array([1.0, 0, 0, 0, 0, 0])
    q = model.response(w, fx)
    assert not np.any(np.isnan(q))
    assert q[0, 0] == np.inf
    # Mass line -F / (m omega^2); round-off of the mass-normalised shape.
    np.testing.assert_allclose(q[1:, 0].real, -1 / (mass * w[1:] ** 2), rtol=1e-12)
    assert np.all(q[:, 1:] == 0)
    h = model.receptance(w)
    assert not np.any(np.isnan(h))
    assert h[0, 0, 0] == np.inf
    # Floor motion along the free direction does not reach the body ...
    gx = np.array([1e-3, 0, 0, 0, 0, 0])
    assert np.all(model.response(w[1:], None, gx) == 0)
    # ... except in the static limit, where the body follows the floor.
    # (round-off of the mass-normalised shapes: 1 ulp)
    assert model.response(0.0, None, gx)[0] == pytest.approx(1e-3, rel=1e-15)


def test_damped_free_mode_state_space() -> None:
    system = four_supports(
        mass=1.0e3,
        radii=(1.0, 2.0, 2.5),
        a=1.0,
        b=0.5,
        h=0.3,
        k=(0.0, 1e5, 2e5),
        c=(500.0, 100.0, 300.0),
    )
    m, k, c = matrices(system)
    model = response_model(m, k, c)
    assert not model.classical
    assert np.any(np.abs(model.poles) == 0)  # the free mode's pole at 0
    w = np.geomspace(0.5, 60, 200)
    fast = model.response(w, LOAD, GROUND)
    slow = direct_response(m, k, c, w, LOAD, ground=GROUND)
    # Round-off of the state-space residues (condition ~10).
    assert rel_err(fast, slow) < 1e-10
    q0 = model.response(0.0, LOAD)
    assert not np.any(np.isnan(q0))
    assert np.isinf(q0[0])


def test_infinite_floor_input_at_zero_frequency() -> None:
    m, k, c = matrices(REALISTIC)
    w = np.array([0.0, 2.0])
    accel = np.array([0, 0, 1.0, 0, 0, 0])
    ground = base_input_to_displacement(accel, w, "acceleration")
    assert ground[0, 2] == np.inf and np.all(ground[0, [0, 1, 3, 4, 5]] == 0)
    q = response(m, k, c, w, None, ground=ground)
    assert not np.any(np.isnan(q))
    assert np.isinf(q[0, 2]) and np.all(q[0, [0, 1, 3, 4, 5]] == 0)
    motion = point_motion(q, [40.0, 15.0, -3.5], w)
    for value in motion.values():
        assert not np.any(np.isnan(value))
    # At 2 rad/s the symmetric layout under a vertical floor moves in the
    # bounce only: the point's acceleration is the floor's times the one-DOF
    # transmissibility (4 kz + i w 4 cz) / (4 kz - m w^2 + i w 4 cz).
    kz, cz, w2 = 4 * 1.2e9, 4 * 1e7, 2.0
    t = (kz + 1j * w2 * cz) / (kz - 5.4e7 * w2**2 + 1j * w2 * cz)
    # 1e-12: modal superposition vs the closed form, round-off only
    assert motion["acceleration"][1, 2] == pytest.approx(t, rel=1e-12)
    assert abs(t) > 1.01  # amplified, not the floor's own 1 m/s^2
    # no rocking: x and y of the point stay at rest (exact symmetry)
    assert np.all(motion["acceleration"][1, :2] == 0)


# ---------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------


def test_force_at_point_is_g_transpose_f() -> None:
    r = np.array([3.0, -2.0, 1.5])
    f = np.array([10.0, 20.0 + 5j, -7.0])
    gen = force_at_point(r, f)
    np.testing.assert_array_equal(gen[:3], f)
    np.testing.assert_allclose(gen[3:], np.cross(r, f), rtol=1e-15)
    # Virtual work: F . u(r) = gen . q for any q (G^T F); round-off only.
    np.testing.assert_allclose(gen, point_transform(r).T @ f, rtol=1e-14)


def test_point_motion_derivatives() -> None:
    w = np.array([0.0, 1.0, 7.0])
    q = np.array([[1, 0, 0, 0, 0, 0.1], [0, 1, 0, 0.2, 0, 0], [0, 0, 1j, 0, 0.3, 0]])
    r = np.array([2.0, 1.0, -1.0])
    out = point_motion(q, r, w)
    u = q @ point_transform(r).T
    np.testing.assert_allclose(out["displacement"], u, rtol=1e-15)
    np.testing.assert_allclose(out["velocity"], 1j * w[:, None] * u, rtol=1e-15)
    np.testing.assert_allclose(out["acceleration"], -(w[:, None] ** 2) * u, rtol=1e-15)


def test_base_input_conversions() -> None:
    w = np.array([0.0, 2.0, 5.0])
    v = np.array([0, 0, 3.0, 0, 0, 0])
    disp = base_input_to_displacement(v, w, "displacement")
    np.testing.assert_array_equal(disp, np.tile(v, (3, 1)))
    vel = base_input_to_displacement(v, w, "velocity")
    np.testing.assert_allclose(vel[1:, 2], 3.0 / (1j * w[1:]), rtol=1e-15)
    acc = base_input_to_displacement(v, w, "acceleration")
    np.testing.assert_allclose(acc[1:, 2], -3.0 / w[1:] ** 2, rtol=1e-15)
    for conv in (vel, acc):
        assert np.isinf(conv[0, 2]) and not np.any(np.isnan(conv))
        assert np.all(conv[:, [0, 1, 3, 4, 5]] == 0)
    with pytest.raises(ValueError, match="kind must be one of"):
        base_input_to_displacement(v, w, "jerk")


def test_frequency_grid_inserts_natural_frequencies() -> None:
    nat = np.array([0.0, 0.7, 1.3, 1.3, 25.0])
    lin = frequency_grid(0.0, 10.0, 11, False, nat)
    assert np.all(np.diff(lin) > 0)
    assert {0.0, 0.7, 1.3} <= set(lin) and 25.0 not in lin
    assert lin[0] == 0.0 and lin[-1] == 10.0
    log = frequency_grid(0.5, 30.0, 50, True, nat)
    assert log[0] == 0.5 and log[-1] == 30.0
    assert {0.7, 1.3, 25.0} <= set(log) and 0.0 not in log
    assert log.size == 53 and np.all(np.diff(log) > 0)
    with pytest.raises(ValueError, match="f_from_hz > 0"):
        frequency_grid(0.0, 10.0, 10, True)


def test_find_peaks_skips_zero_dofs_and_grid_ends() -> None:
    f = np.linspace(1.0, 3.0, 5)
    amp = np.zeros((5, 6))
    amp[:, 0] = [5.0, 4.0, 3.0, 2.0, 1.0]  # falling: maximum at the grid end
    amp[:, 1] = 1e-30  # round-off
    amp[:, 2] = [1.0, 2.0, 3.0, 2.0, 1.0]
    peaks = find_peaks(
        f, amp, lambda x: np.broadcast_to(amp[2], (*np.shape(x), 6)), [2.0]
    )
    assert [p.dof for p in peaks] == [DOF_NAMES[2]]


# ---------------------------------------------------------------------------
# plot
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("suffix", "magic"), [(".png", b"\x89PNG"), (".svg", b"<?xml")]
)
def test_plot_sweep_writes_file(tmp_path, suffix: str, magic: bytes) -> None:
    from eli_vib.report.plot import plot_sweep

    m, k, _ = matrices(REALISTIC)
    model = response_model(m, k)
    nat = model.omega_n / (2 * np.pi)
    f = frequency_grid(0.1, 10.0, 100, True, nat)
    q = model.response(2 * np.pi * f, LOAD)  # undamped: inf at resonances
    path = plot_sweep(
        tmp_path / f"sweep{suffix}", f, {"Z [m]": q[:, 2], "X [m]": q[:, 0]}, nat, "t"
    )
    assert path.read_bytes().startswith(magic)


def test_plot_sweep_rejects_other_suffix(tmp_path) -> None:
    from eli_vib.report.plot import plot_sweep

    with pytest.raises(ValueError, match=r"\.png or \.svg"):
        plot_sweep(tmp_path / "x.pdf", [1.0, 2.0], {}, [], "t")


def test_plot_sweep_without_matplotlib(tmp_path, monkeypatch) -> None:
    from eli_vib.report.plot import plot_sweep

    real_import = builtins.__import__

    def no_matplotlib(name: str, *args, **kwargs):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError(f"No module named {name!r}")
        return real_import(name, *args, **kwargs)

    for name in [n for n in sys.modules if n.startswith("matplotlib")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setattr(builtins, "__import__", no_matplotlib)
    with pytest.raises(ImportError) as info:
        plot_sweep(tmp_path / "x.png", [1.0, 2.0], {}, [], "t")
    assert str(info.value) == (
        "plotting needs matplotlib: pip install matplotlib (or, from the eli-vib "
        "source folder, pip install '.[plot]')"
    )
