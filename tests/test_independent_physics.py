"""Physics against references built from scratch (tests/oracle.py), issue 15 section 6.

Each test here kills a change to the package under which no other test
failed: the references never use the package's ``matrices``,
``rotation_matrix`` or ``solve_modes``; they assemble M, K, C support by
support from positions, stiffnesses and angles (``oracle.assemble``), solve
with ``scipy.linalg.eigh`` or a 6x6 complex solve, or use hand values.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from conftest import make_system
from oracle import assemble, direct_response, rot_x, rot_y, rot_z, support_axes

from eli_vib.analysis.modal import analyse
from eli_vib.config.build import load_design
from eli_vib.design import make_drive
from eli_vib.physics.frf import response_model
from eli_vib.physics.modal import solve_modes
from eli_vib.physics.rigid_body import (
    ground_displacement,
    inertia_problem,
    load_vector,
    matrices,
    rotation_matrix,
    static_deflection,
    support_constraints,
)
from eli_vib.physics.transient import (
    free_vibration_closed_form,
    simulate,
    transient_model,
)

# A coupled layout: offset CM, products of inertia, every support tilted about
# all three axes (so that the order of the three rotations matters).
MASS = 2400.0
INERTIA = np.array(
    [[820.0, -65.0, 110.0], [-65.0, 1540.0, 24.0], [110.0, 24.0, 1790.0]]
)
POSITIONS = np.array(
    [
        [0.95, 0.60, -0.45],
        [0.95, -0.60, -0.45],
        [-1.10, 0.55, -0.50],
        [-1.10, -0.55, -0.50],
    ]
)
STIFFNESS = np.array([[3.5e5, 2.5e5, 1.4e6]] * 2 + [[3.0e5, 2.0e5, 1.2e6]] * 2)
ORIENTATIONS = np.array(
    [[10.0, -30.0, 25.0], [-15.0, -30.0, 40.0], [20.0, 30.0, -35.0], [5.0, 25.0, 60.0]]
)
DAMPERS = np.array([[800.0, 600.0, 2500.0]] * 4)


def coupled_system():
    return make_system(
        MASS, INERTIA, POSITIONS, STIFFNESS, orientations=ORIENTATIONS, c=DAMPERS
    )


def coupled_matrices():
    return assemble(
        MASS, INERTIA, POSITIONS, STIFFNESS, orientations=ORIENTATIONS, c=DAMPERS
    )


# ---------------------------------------------------------------------------
# orientation: R = Rz Ry Rx, the columns are the support's own axes
# ---------------------------------------------------------------------------


def test_rotation_is_rz_ry_rx_by_hand():
    # A 90 deg turn about x then 90 deg about z (Rz Ry Rx): the support's own
    # x axis is Rz(90) e_x = +y of the body, its own z axis is Rz(90) Rx(90)
    # e_z = Rz(90) (-y) = +x of the body. In the other order (Rx Rz) the own
    # z axis would stay Rx(90) e_z = -y.
    r = rotation_matrix(np.array([[90.0, 0.0, 90.0]]))[0]
    np.testing.assert_allclose(r[:, 0], [0.0, 1.0, 0.0], atol=1e-15)  # cos(pi/2)
    np.testing.assert_allclose(r[:, 2], [1.0, 0.0, 0.0], atol=1e-15)
    # general angles against the oracle's own product of the three matrices
    for ang in ORIENTATIONS:
        want = rot_z(ang[2]) @ rot_y(ang[1]) @ rot_x(ang[0])
        got = rotation_matrix(ang[None, :])[0]
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)  # round-off


def test_stiffness_and_damping_matrices_from_scratch():
    m, k, c = matrices(coupled_system())
    m0, k0, c0 = coupled_matrices()
    np.testing.assert_array_equal(m, m0)
    # 1e-12 of the largest entry: sums of the same products in another order
    np.testing.assert_allclose(k, k0, rtol=0, atol=1e-12 * np.abs(k0).max())
    np.testing.assert_allclose(c, c0, rtol=0, atol=1e-12 * np.abs(c0).max())


def test_yaml_orientation_gives_the_documented_axes_and_frequencies(tmp_path):
    lines = [
        "gravity_stiffness: false",  # the oracle's K is the supports' alone
        "body:",
        f"  mass: {MASS}",
        "  inertia: {xx: 820.0, yy: 1540.0, zz: 1790.0, xy: -65.0, xz: 110.0, "
        "yz: 24.0}",
        "supports:",
    ]
    for p, kk, o in zip(POSITIONS, STIFFNESS, ORIENTATIONS, strict=True):
        lines += [
            f"  - position: [{p[0]}, {p[1]}, {p[2]}]",
            f"    stiffness: {{x: {kk[0]}, y: {kk[1]}, z: {kk[2]}}}",
            f"    orientation: [{o[0]}, {o[1]}, {o[2]}]",
        ]
    path = tmp_path / "tilted.yaml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    system = load_design(str(path)).system
    for i, o in enumerate(ORIENTATIONS):
        # round-off of cos/sin
        np.testing.assert_allclose(system.rotations[i], support_axes(o), atol=1e-15)
    m0, k0, _ = assemble(MASS, INERTIA, POSITIONS, STIFFNESS, orientations=ORIENTATIONS)
    lam = scipy.linalg.eigh(k0, m0, eigvals_only=True)
    got = analyse(system).modes.omega
    # 1e-9: two eigen-solvers of a well-conditioned 6x6 pencil (cond ~ 1e2)
    np.testing.assert_allclose(got, np.sqrt(lam), rtol=1e-9)


# ---------------------------------------------------------------------------
# drives on one DOF add up
# ---------------------------------------------------------------------------


def test_two_torques_and_two_forces_on_one_axis_add():
    drives = [
        make_drive("torque", 2, 3.0),
        make_drive("torque", 2, 4.0, 90.0),
        make_drive("force", 0, 5.0, r=np.array([0.0, 2.0, 0.0])),
        make_drive("force", 0, 7.0, r=np.array([0.0, -1.0, 0.0])),
    ]
    f = load_vector(drives)
    # Fx = 5 + 7; Mz = 3 + 4i (torques) + (r x F)_z = -y Fx = -10 + 7
    np.testing.assert_array_equal(f, [12.0, 0, 0, 0, 0, 3.0 + 4.0j - 3.0])


def test_two_floor_motions_on_one_dof_add():
    w = np.array([2.0, 5.0])
    disp = [make_drive("base", 2, 1e-3), make_drive("base", 2, 2e-3, 180.0)]
    g = ground_displacement(disp, w)
    assert g is not None
    np.testing.assert_array_equal(g[:, 2], [-1e-3, -1e-3])
    vel = [
        make_drive("base", 4, 0.5, base_input="velocity"),
        make_drive("base", 4, 1.5, base_input="velocity"),
        make_drive("base", 4, 1e-3),
    ]
    g = ground_displacement(vel, w)
    assert g is not None
    # (0.5 + 1.5) / (i w) + 1e-3, rounding only
    np.testing.assert_allclose(g[:, 4], 2.0 / (1j * w) + 1e-3, rtol=1e-15)


# ---------------------------------------------------------------------------
# modes: sign rule, mass-orthonormality, grouping, free directions
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("align", [True, False])
def test_every_mode_moves_its_dominant_dof_positively(align):
    system = coupled_system()
    m, k, _ = matrices(system)
    modes = solve_modes(m, k, support_constraints(system), align=align)
    for j in range(6):
        lead = int(np.argmax(modes.energy[j]))
        assert modes.shapes[lead, j] > 0, (j, modes.shapes[:, j])


FULL_INERTIA = np.array(
    [[300.0, -40.0, 25.0], [-40.0, 450.0, 30.0], [25.0, 30.0, 520.0]]
)


@pytest.mark.parametrize("kr", [None, (2.0e4, 3.0e4, 4.5e4)])
@pytest.mark.parametrize("align", [True, False])
def test_pin_at_the_cm_with_full_inertia_has_m_orthonormal_modes(kr, align):
    # One support at the CM: translations restrained, rotations free (a pin),
    # or restrained by rotational stiffness; the full inertia tensor couples
    # the three rotations in M, so the Cholesky factor of the rotational
    # block is a full triangle and inv(L) differs from inv(L)^T.
    pos = np.zeros((1, 3))
    kk = np.array([[1e5, 2e5, 3e5]])
    system = make_system(1000.0, FULL_INERTIA, pos, kk, kr=None if kr is None else kr)
    m, k, _ = matrices(system)
    modes = solve_modes(m, k, support_constraints(system), align=align)
    phi = modes.shapes
    # round-off of a Cholesky factor and an eigen-solution of 3x3 blocks
    np.testing.assert_allclose(phi.T @ m @ phi, np.eye(6), atol=1e-12)
    kmod = phi.T @ k @ phi
    np.testing.assert_allclose(
        kmod, np.diag(modes.omega**2), atol=1e-12 * np.abs(kmod).max()
    )
    m0, k0, _ = assemble(1000.0, FULL_INERTIA, pos, kk, kr=kr)
    want = np.sqrt(np.clip(scipy.linalg.eigh(k0, m0, eigvals_only=True), 0, None))
    if kr is None:
        assert modes.rigid.sum() == 3
        want[:3] = 0.0  # the pin leaves the rotations free
    # 1e-9: two eigen-solvers of a 6x6 pencil (cond ~ 10)
    np.testing.assert_allclose(np.sort(modes.omega), want, rtol=1e-9, atol=0)


def test_a_weak_coupling_is_not_dropped_from_the_modes():
    # The plane layout decouples all six DOF; one support moved 1e-4 m off the
    # pattern couples them in K by about 1e-4 of the diagonal (far above
    # round-off, far below any visible change). Modes must still diagonalise
    # K: a dropped coupling leaves Phi^T K Phi off-diagonal by ~1e-4.
    pos = np.array(
        [[1.0, 0.6, 0.0], [-1.0, 0.6, 0.0], [-1.0, -0.6, 0.0], [1.0, -0.6, 0.0]]
    )
    pos[0, :2] += 1e-4
    kk = np.array([2.0e5, 3.0e5, 1.0e6])
    system = make_system(1000.0, np.diag([300.0, 400.0, 500.0]), pos, kk)
    m, k, _ = matrices(system)
    m0, k0, _ = assemble(1000.0, np.diag([300.0, 400.0, 500.0]), pos, kk)
    for modes in (
        solve_modes(m, k, support_constraints(system), align=False),
        solve_modes(m, k),
        response_model(m, k),
    ):
        phi = modes.shapes
        kmod = phi.T @ k0 @ phi
        off = kmod - np.diag(np.diag(kmod))
        # round-off of an eigen-solution: 1e-15 of the largest term, x 100
        assert np.abs(off).max() < 1e-13 * np.abs(kmod).max()
        np.testing.assert_allclose(phi.T @ m0 @ phi, np.eye(6), atol=1e-12)


def test_supports_collinear_to_1e_6_still_restrain_roll():
    # Four supports on a line along x, 1e-6 m off it: the roll phi_x is
    # restrained by 4 kz y^2 (relative constraint ~1e-6, far above round-off
    # of positions), so no mode is free and f_roll = sqrt(4 kz y^2 / Jx) / 2 pi.
    y = 1e-6
    pos = np.array([[1.0, y, 0.0], [-1.0, y, 0.0], [-1.0, -y, 0.0], [1.0, -y, 0.0]])
    kx, ky, kz, jx = 2.0e5, 3.0e5, 1.0e6, 300.0
    system = make_system(1000.0, np.diag([jx, 400.0, 500.0]), pos, [kx, ky, kz])
    result = analyse(system)
    assert not result.modes.rigid.any()
    roll = float(np.sqrt(4 * kz * y**2 / jx))
    j = int(np.argmin(result.modes.omega))
    assert result.modes.labels[j] == "phi_x"
    # 1e-9: the Rayleigh quotient summed support by support (each term exact
    # to round-off); the layout is symmetric, so roll is an exact mode
    assert result.modes.omega[j] == pytest.approx(roll, rel=1e-9)
    model = result.response_model
    assert not model.rigid.any()


def test_a_load_with_a_small_part_along_a_free_direction_is_refused():
    # kx = ky = 0 on the plane layout: X, Y and phi_z are free. A load with
    # 1e-7 of its size along X (far above round-off, far below 1e-3 of the
    # load in either path's scaled units) has no static equilibrium.
    pos = np.array(
        [[1.0, 0.6, -0.3], [-1.0, 0.6, -0.3], [-1.0, -0.6, -0.3], [1.0, -0.6, -0.3]]
    )
    system = make_system(1000.0, np.diag([300.0, 400.0, 500.0]), pos, [0.0, 0.0, 1e6])
    m, k, _ = matrices(system)
    modes = solve_modes(m, k, support_constraints(system))
    free = modes.shapes[:, modes.rigid]
    assert free.shape[1] == 3
    good = np.array([0.0, 0.0, -9810.0, 0.0, 0.0, 0.0])
    q = static_deflection(k, good, free=free, mass=m, length=1.2)
    assert q[2] == pytest.approx(-9810.0 / 4e6, rel=1e-12)  # rounding only
    bad = good + np.array([1e-7 * 9810.0, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="direction the supports leave free"):
        static_deflection(k, bad, free=free, mass=m, length=1.2)
    with pytest.raises(ValueError, match="direction the supports leave free"):
        static_deflection(k, bad)  # the eigenvalue path: the same rule


def test_a_singular_inertia_tensor_is_refused():
    assert "not positive definite" in (inertia_problem(np.diag([0.0, 1.0, 1.0])) or "")
    assert inertia_problem(np.diag([1.0, 1.0, 1.0])) is None


# ---------------------------------------------------------------------------
# harmonic response
# ---------------------------------------------------------------------------


def test_static_receptance_with_a_loss_factor_is_complex():
    m, k, c = coupled_matrices()
    eta = 0.2
    model = response_model(m, k, c, eta=eta)
    want = np.linalg.inv(k * (1 + 1j * eta))
    scale = np.abs(want).max()
    # round-off of a 6x6 inverse (cond ~ 1e2) against the modal sum
    np.testing.assert_allclose(model.receptance(0.0), want, rtol=0, atol=1e-12 * scale)
    load = np.array([1.0, -2.0, 3.0, 0.5, -0.5, 0.25])
    ref = direct_response(m, k, c, 0.0, load, eta=eta)
    got = model.response(0.0, load)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_weak_damping_coupling_of_close_modes_is_kept():
    # X and Y 0.5 % apart; the damping couples them by 1e-3 of the diagonal:
    # a force along Y then moves X by ~ omega c_xy |H_x H_y| near resonance,
    # which a response that drops the coupling gives as exactly 0.
    m = np.diag([1000.0, 1000.0, 1000.0, 300.0, 400.0, 500.0])
    k = np.diag([4e5, 4.02e5, 1e6, 2e5, 3e5, 4e5])
    c = np.diag([500.0, 500.0, 800.0, 100.0, 100.0, 100.0])
    c[0, 1] = c[1, 0] = 1e-3 * 500.0
    w = np.linspace(19.0, 21.0, 41)
    load = np.array([0.0, 100.0, 0, 0, 0, 0])
    ref = direct_response(m, k, c, w, load)
    got = response_model(m, k, c).response(w, load)
    # X moves by ~1e-3 of Y: far above the 1e-9 tolerance below
    assert np.abs(ref[:, 0]).max() > 1e-5 * np.abs(ref[:, 1]).max()
    # 1e-9 of the largest amplitude: modal vs direct solve, round-off only
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_coupled_platform_response_against_the_scratch_oracle():
    system = coupled_system()
    result = analyse(system)
    m0, k0, c0 = coupled_matrices()
    w = np.linspace(1.0, 200.0, 77)
    load = np.array([100.0, -50.0, 300.0, 20.0, -10.0, 5.0])
    ground = np.array([1e-4, 0.0, 2e-4, 1e-5, 0.0, 0.0])
    ref = direct_response(m0, k0, c0, w, load, ground=ground, zeta=0.03)
    got = analyse(system, damping=_zeta(0.03)).response_model.response(w, load, ground)
    assert result.modes.omega.max() < 200.0
    # 1e-9 of the largest amplitude: two exact methods, round-off only
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def _zeta(z):
    from eli_vib.design import Damping

    return Damping(zeta=z)


# ---------------------------------------------------------------------------
# time domain: an overdamped mode, the free-vibration velocity law
# ---------------------------------------------------------------------------


def test_overdamped_free_decay_is_two_exponentials():
    # Plane layout (all DOF decoupled), modal zeta = 2: Z(t) = A e^{s1 t} +
    # B e^{s2 t}, s = wn (-zeta +- sqrt(zeta^2 - 1)), A + B = z0, s1 A + s2 B = v0.
    pos = np.array(
        [[1.0, 0.6, 0.0], [-1.0, 0.6, 0.0], [-1.0, -0.6, 0.0], [1.0, -0.6, 0.0]]
    )
    kz, mass, zeta = 1.0e6, 1000.0, 2.0
    m, k, _ = assemble(mass, np.diag([300.0, 400.0, 500.0]), pos, [2e5, 3e5, kz])
    wn = math.sqrt(4 * kz / mass)
    s1 = wn * (-zeta + math.sqrt(zeta**2 - 1))
    s2 = wn * (-zeta - math.sqrt(zeta**2 - 1))
    z0, v0 = 1e-3, 0.05
    a = (v0 - s2 * z0) / (s1 - s2)
    b = z0 - a
    x0 = np.array([0.0, 0.0, z0, 0.0, 0.0, 0.0])
    vv = np.array([0.0, 0.0, v0, 0.0, 0.0, 0.0])
    dt, n = 1e-3, 2000
    res = simulate(transient_model(m, k, zeta=zeta), dt, n, x0=x0, v0=vv)
    t = res.time_s
    want = a * np.exp(s1 * t) + b * np.exp(s2 * t)
    want_v = a * s1 * np.exp(s1 * t) + b * s2 * np.exp(s2 * t)
    hist = res.displacement.history
    vel = res.velocity.history
    assert hist is not None and vel is not None
    # exact recursion: round-off of 2,000 steps (relative to the start)
    np.testing.assert_allclose(hist[:, 2], want, rtol=0, atol=1e-12 * z0)
    np.testing.assert_allclose(vel[:, 2], want_v, rtol=0, atol=1e-12 * abs(v0))
    # no overshoot: starting out and moving outwards, it never crosses zero
    assert np.all(hist[:, 2] > 0)


def test_free_vibration_velocity_law_beyond_t0():
    # Symmetric layout, only Z and phi_z displaced: Z = z0 cos(p5 t),
    # Z' = -z0 p5 sin(p5 t), p5 = sqrt(4 kz / m); phi_z likewise with p6.
    mass, jx, jy, jz = 1000.0, 400.0, 700.0, 900.0
    a, b, h = 1.2, 0.8, 0.3
    kx, ky, kz = 1.0e5, 1.5e5, 2.5e5
    z0, r0 = 2e-3, 1e-3
    closed = free_vibration_closed_form(
        [0, 0, z0, 0, 0, r0], np.zeros(6), mass, jx, jy, jz, a, b, h, kx, ky, kz
    )
    p5 = math.sqrt(4 * kz / mass)
    p6 = math.sqrt(4 * (kx * b**2 + ky * a**2) / jz)
    t = np.array([0.01, 0.1, 0.37, 1.3])
    v = closed.velocity(t)
    # rounding of p t only
    np.testing.assert_allclose(v[:, 2], -z0 * p5 * np.sin(p5 * t), rtol=1e-12)
    np.testing.assert_allclose(v[:, 5], -r0 * p6 * np.sin(p6 * t), rtol=1e-12)
    np.testing.assert_allclose(
        closed.displacement(t)[:, 2], z0 * np.cos(p5 * t), rtol=1e-12
    )


def test_coupled_free_decay_against_the_scratch_state_space():
    # The tilted, offset platform with its support dampers (non-classical
    # damping): x(t) = expm(A t) x0, A = [[0, I], [-M^-1 K, -M^-1 C]] from
    # the scratch matrices, against the package's recursion.
    m0, k0, c0 = coupled_matrices()
    system = coupled_system()
    m, k, c = matrices(system)
    x0 = np.array([2e-3, -1e-3, 5e-4, 1e-3, -2e-3, 3e-3])
    v0 = np.array([0.0, 0.02, 0.01, -0.01, 0.0, 0.005])
    dt, n = 2e-3, 500
    res = simulate(
        transient_model(m, k, c, constraints=support_constraints(system)),
        dt,
        n,
        x0=x0,
        v0=v0,
    )
    minv = np.linalg.inv(m0)
    a = np.block([[np.zeros((6, 6)), np.eye(6)], [-minv @ k0, -minv @ c0]])
    step = scipy.linalg.expm(a * dt)
    state = np.concatenate([x0, v0])
    want = np.empty((n + 1, 12))
    for i in range(n + 1):
        want[i] = state
        state = step @ state
    hist, vel = res.displacement.history, res.velocity.history
    assert hist is not None and vel is not None
    # two exact methods: round-off of 500 steps, relative to the start
    np.testing.assert_allclose(hist, want[:, :6], rtol=0, atol=1e-11 * np.abs(x0).max())
    np.testing.assert_allclose(vel, want[:, 6:], rtol=0, atol=1e-11 * np.abs(v0).max())


def test_more_frequencies_than_one_block_with_a_floor_input():
    # Above frf.CHUNK (16,384) frequencies the response is evaluated in
    # blocks; the floor's modal force (the same at every frequency) must
    # reach every block.
    m0, k0, c0 = coupled_matrices()
    w = np.linspace(1.0, 150.0, 20_001)
    load = np.array([100.0, 0.0, 300.0, 0.0, 0.0, 5.0])
    ground = np.array([1e-4, 0.0, 2e-4, 0.0, 1e-5, 0.0])
    got = response_model(m0, k0, c0).response(w, load, ground)
    pick = [0, 16_383, 16_384, 16_385, 20_000]
    ref = direct_response(m0, k0, c0, w[pick], load, ground=ground)
    # 1e-9 of the largest amplitude: two exact methods, round-off only
    np.testing.assert_allclose(got[pick], ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_an_infinite_input_on_one_dof_leaves_the_damping_coupled_ones_exact():
    # X and Y coupled by damping (non-classical), Z apart: an infinite load on
    # Z (the careful path) must still give X and Y their exact response to
    # the floor, and Z inf (never nan).
    m = np.diag([1000.0, 1000.0, 1000.0, 300.0, 400.0, 500.0])
    k = np.diag([4e5, 6e5, 1e6, 2e5, 3e5, 4e5])
    c = np.diag([800.0, 900.0, 800.0, 100.0, 100.0, 100.0])
    c[0, 1] = c[1, 0] = 600.0
    model = response_model(m, k, c)
    assert not model.classical
    w = np.array([15.0, 22.0])
    ground = np.array([1e-3, 2e-3, 0.0, 0.0, 0.0, 0.0])
    load = np.array([0.0, 0.0, np.inf, 0.0, 0.0, 0.0])
    got = model.response(w, load, ground)
    ref = direct_response(m, k, c, w, None, ground=ground)
    assert np.all(np.isinf(got[:, 2])) and not np.any(np.isnan(got))
    # round-off of the state-space residues against a direct solve
    np.testing.assert_allclose(got[:, :2], ref[:, :2], rtol=1e-10)
    assert np.all(got[:, 3:] == 0)


def test_a_table_spectrum_is_read_at_its_own_last_period():
    from eli_vib.physics.code_spectra import TableSpectrum

    table = TableSpectrum(np.array([0.0, 1.0, 4.0]), np.array([2.0, 5.0, 1.0]))
    # at the table's own periods, its own values (damping as tabulated)
    np.testing.assert_array_equal(table.sa([0.0, 1.0, 4.0], 0.05), [2.0, 5.0, 1.0])
    assert float(table.sa(2.5, 0.05)) == 3.0  # linear between 1 and 4 s
    with pytest.raises(ValueError, match="outside the spectrum's 0 to 4 s"):
        table.sa(4.000001, 0.05)
    # the message names the period that is outside, not the last valid one
    with pytest.raises(ValueError, match="a period of 5 s is outside"):
        table.sa([4.0, 5.0], 0.05)


def test_critically_damped_free_decay_with_initial_velocity():
    # zeta = 1 in Z exactly (support dampers 2 sqrt(k m) in all): the defective
    # pole pair goes through the Schur route; Z(t) = (z0 + (v0 + w z0) t) e^{-w t}.
    pos = np.array(
        [[1.0, 0.6, 0.0], [-1.0, 0.6, 0.0], [-1.0, -0.6, 0.0], [1.0, -0.6, 0.0]]
    )
    kz, mass = 1.0e6, 1000.0
    c_crit = 2 * math.sqrt(4 * kz * mass) / 4
    m, k, c = assemble(
        mass, np.diag([300.0, 400.0, 500.0]), pos, [2e5, 3e5, kz], c=[0.0, 0.0, c_crit]
    )
    model = transient_model(m, k, c)
    assert model.schur_groups == 1
    w = math.sqrt(4 * kz / mass)
    z0, v0 = 1e-3, -0.2
    res = simulate(model, 1e-3, 1000, x0=[0, 0, z0, 0, 0, 0], v0=[0, 0, v0, 0, 0, 0])
    t = res.time_s
    want = (z0 + (v0 + w * z0) * t) * np.exp(-w * t)
    hist = res.displacement.history
    assert hist is not None
    # exact recursion (expm of the augmented matrix): round-off of 1,000 steps
    np.testing.assert_allclose(hist[:, 2], want, rtol=0, atol=1e-12 * z0)


def test_a_history_longer_than_the_run_is_refused():
    m, k, c = coupled_matrices()
    model = transient_model(m, k, c)
    res = simulate(model, 1e-2, 10, load=np.zeros((11, 6)))  # n_steps + 1: fine
    assert res.time_s.size == 11
    with pytest.raises(ValueError, match="12 samples, more than n_steps \\+ 1 = 11"):
        simulate(model, 1e-2, 10, load=np.zeros((12, 6)))
