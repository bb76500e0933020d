"""Time-domain response against closed forms, an exact oracle, solve_ivp and the sweep."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import make_system
from scipy.integrate import simpson, solve_ivp
from scipy.linalg import expm

from eli_vib.analysis.simulate import model_of
from eli_vib.analysis.simulate import simulate as simulate_design
from eli_vib.analysis.sweep import sweep
from eli_vib.design import Damping, Design, Grid, SymmetricLayout, System, make_drive
from eli_vib.physics import transient
from eli_vib.physics.modal import solve_modes
from eli_vib.physics.rigid_body import matrices, point_transform, support_constraints
from eli_vib.physics.transient import (
    LOSS_FACTOR_MESSAGE,
    free_vibration_closed_form,
    phi_functions,
    simulate,
    transient_model,
)

MASS = 1000.0
INERTIA = np.array([400.0, 700.0, 900.0])  # principal moments [kg m^2]
A, B = 1.2, 0.8  # supports at (+-A, +-B, -h) [m]
K_SUPPORT = np.array([1.0e5, 1.5e5, 2.5e5])  # each of the four [N/m]


def symmetric(h: float, c: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> System:
    """The paper's layout as a generic System (identity support axes)."""
    pos = np.array([[sx * A, sy * B, -h] for sx in (1, -1) for sy in (1, -1)])
    cc = np.asarray(c, dtype=float)
    return System(
        mass=MASS,
        inertia=np.diag(INERTIA),
        positions=pos,
        rotations=np.tile(np.eye(3), (4, 1, 1)),
        k=np.tile(K_SUPPORT, (4, 1)),
        kr=np.zeros((4, 3)),
        c=np.tile(cc, (4, 1)),
        support_names=("+a+b", "+a-b", "-a+b", "-a-b"),
        points={"corner": np.array([1.5, -1.0, 0.4]), "cm": np.zeros(3)},
        symmetric=SymmetricLayout(a=A, b=B, h=h, k=K_SUPPORT, c=cc),
    )


def machine(damped: bool = True) -> System:
    """A machine on five inclined mounts, full inertia tensor: every DOF coupled.

    The dampers have a different c/k along each mount axis, so that C is not
    a combination of M and K: the damping is non-classical.
    """
    inertia = np.array(
        [[900.0, -40.0, 60.0], [-40.0, 1300.0, 25.0], [60.0, 25.0, 1500.0]]
    )
    pos = [
        [0.95, 0.6, -0.45],
        [0.95, -0.6, -0.45],
        [-1.1, 0.55, -0.5],
        [-1.1, -0.55, -0.5],
        [-0.05, 0.0, -0.48],
    ]
    system = make_system(
        2400.0,
        inertia,
        pos,
        [2.0e5, 3.0e5, 8.0e5],
        orientations=[[0, 20, 0], [0, 20, 0], [0, -15, 0], [0, -15, 0], [5, 0, 10]],
        c=[2.5e3, 0.8e3, 6.0e3] if damped else None,
    )
    return System(**{**system.__dict__, "points": {"tool": np.array([0.7, -0.3, 0.9])}})


def energy(m: np.ndarray, k: np.ndarray, x: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Kinetic plus strain energy of each sample [J]."""
    return 0.5 * np.einsum("ti,ij,tj->t", v, m, v) + 0.5 * np.einsum(
        "ti,ij,tj->t", x, k, x
    )


def sdof(system: System, dof: int) -> tuple[float, float, float]:
    """(m, c, k) of a DOF that decouples (diagonal entries)."""
    m, k, c = matrices(system)
    return m[dof, dof], c[dof, dof], k[dof, dof]


def state_space_oracle(
    m: np.ndarray,
    k: np.ndarray,
    c: np.ndarray,
    dt: float,
    p: np.ndarray,
    x0: np.ndarray,
    v0: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Exact FOH recursion of the 12 first-order equations, a plain loop.

    ``y = [x, x']``, ``y' = A y + B p(t)`` with ``p`` linear between samples,
    discretised with one matrix exponential (Van Loan) in physical
    coordinates: no modes, no grouping, no complex poles.
    """
    mi = np.linalg.inv(m)
    a = np.block([[np.zeros((6, 6)), np.eye(6)], [-mi @ k, -mi @ c]])
    b = np.vstack([np.zeros((6, 6)), mi])
    big = np.zeros((24, 24))
    big[:12, :12] = a * dt
    big[:12, 12:18] = b * dt
    big[12:18, 18:] = np.eye(6)
    e = expm(big)
    phi, p1, p2 = e[:12, :12], e[:12, 12:18], e[:12, 18:]
    y = np.empty((p.shape[0], 12))
    y[0] = np.concatenate([x0, v0])
    for i in range(p.shape[0] - 1):
        y[i + 1] = phi @ y[i] + (p1 - p2) @ p[i] + p2 @ p[i + 1]
    return y[:, :6], y[:, 6:]


# ---- the model -----------------------------------------------------------------


def test_loss_factor_is_refused_with_a_clear_message():
    m, k, c = matrices(symmetric(0.3))
    with pytest.raises(ValueError, match="damping ratio") as info:
        transient_model(m, k, c, eta=0.05)
    assert str(info.value) == LOSS_FACTOR_MESSAGE
    design = Design("test", symmetric(0.3), Damping(eta=0.05))
    with pytest.raises(ValueError, match="no time-domain meaning"):
        simulate_design(design, 1e-3, 10)
    transient_model(m, k, c, eta=0.0)  # no loss: nothing to refuse


def test_phi_functions_are_accurate_on_both_sides_of_the_series_switch():
    p1, p2 = phi_functions(np.array([0.0, 1e-9j]))
    assert p1[0] == 1.0 and p2[0] == 0.5  # exact at 0 (free modes)
    # tiny x: the next terms x^2/6, x^2/24 are 1e-19, below an ulp
    assert p1[1] == pytest.approx(1 + 0.5e-9j, rel=1e-16)
    assert p2[1] == pytest.approx(0.5 + 1e-9j / 6, rel=1e-16)
    # Either side of |x| = 2 the closed forms lose at most a few bits to
    # cancellation, so 1e-14 compares the series with them
    x = 2.0 * np.exp(1j * np.linspace(0, 2 * np.pi, 13))
    for scale in (0.999, 1.001):
        xs = scale * x
        q1, q2 = phi_functions(xs)
        assert np.allclose(q1, np.expm1(xs) / xs, rtol=1e-14, atol=0)
        assert np.allclose(q2, (np.expm1(xs) - xs) / xs**2, rtol=1e-14, atol=0)
    q1, q2 = phi_functions(-700.0)  # a fast, heavily damped pole
    assert q1 == pytest.approx(1 / 700, rel=1e-15)
    assert q2 == pytest.approx(699 / 700**2, rel=1e-15)


def test_classical_and_non_classical_groups():
    m, k, c = matrices(machine())
    assert not transient_model(m, k, c).classical  # dampers couple the modes
    assert transient_model(m, k, zeta=0.03).classical  # modal damping only
    m, k, c = matrices(symmetric(0.0, (300.0, 300.0, 900.0)))
    # h = 0: every DOF is its own mode and the dampers cannot couple them
    assert transient_model(m, k, c).classical


# ---- one DOF against closed forms ---------------------------------------------


def duhamel_half_sine(
    t: np.ndarray, m: float, c: float, k: float, f0: float, td: float
) -> np.ndarray:
    """Duhamel's integral of a damped one-DOF system under a half-sine pulse.

    ``f = f0 sin(pi t / td)`` for ``0 <= t <= td``, evaluated in closed
    form: steady state plus the free vibration that starts it from rest,
    then free vibration from the state at ``td`` (Chopra, ch. 4).
    """
    w = np.sqrt(k / m)
    z = c / (2 * np.sqrt(k * m))
    wd = w * np.sqrt(1 - z * z)
    big = np.pi / td
    amp = (f0 / m) / (w * w - big * big + 2j * z * w * big)  # of e^{i big t}

    def forced(tt):
        e = np.exp(-z * w * tt)
        a0 = -amp.imag
        b0 = (-big * amp.real + z * w * a0) / wd
        hom = e * (a0 * np.cos(wd * tt) + b0 * np.sin(wd * tt))
        dhom = -z * w * hom + e * wd * (-a0 * np.sin(wd * tt) + b0 * np.cos(wd * tt))
        part = (amp * np.exp(1j * big * tt)).imag
        dpart = (1j * big * amp * np.exp(1j * big * tt)).imag
        return part + hom, dpart + dhom

    out = np.empty_like(t)
    during = t <= td
    out[during] = forced(t[during])[0]
    xd, vd = forced(np.array([td]))
    tau = t[~during] - td
    e = np.exp(-z * w * tau)
    out[~during] = e * (
        xd[0] * np.cos(wd * tau) + (vd[0] + z * w * xd[0]) / wd * np.sin(wd * tau)
    )
    return out


def test_half_sine_pulse_against_duhamel():
    system = symmetric(0.0, (0.0, 0.0, 400.0))
    m_z, c_z, k_z = sdof(system, 2)
    m, k, c = matrices(system)
    dt, td, f0 = 1e-4, 0.2, 2.0e3
    n = 20_000
    t = np.arange(n + 1) * dt
    fz = np.where(t <= td, f0 * np.sin(np.pi * t / td), 0.0)
    res = simulate(transient_model(m, k, c), dt, load={"Z": fz})
    z = res.displacement.history[:, 2]
    exact = duhamel_half_sine(t, m_z, c_z, k_z, f0, td)
    err = np.max(np.abs(z - exact)) / np.max(np.abs(exact))
    # The method is exact for the piecewise-linear input; the half-sine
    # differs from its interpolant by (pi dt / td)^2 / 8 = 3e-7 of f0 at
    # most, which bounds the response error (measured 2.1e-7).
    assert err < 5e-7
    # Z decouples from the other five DOF (symmetric layout)
    others = np.delete(res.displacement.history, 2, axis=1)
    assert np.max(np.abs(others)) <= 1e-14 * np.max(np.abs(exact))
    # peak and its time, from the samples
    i = int(np.argmax(np.abs(exact)))
    assert res.displacement.peak[2] == pytest.approx(abs(exact[i]), rel=5e-7)
    assert res.displacement.time_s[2] == pytest.approx(t[i], abs=2 * dt)


def ramp_response(t: np.ndarray, w: float, z: float, rate: float) -> np.ndarray:
    """``x'' + 2 z w x' + w^2 x = rate t`` from rest (closed form)."""
    wd = w * np.sqrt(1 - z * z)
    e = np.exp(-z * w * t)
    return (rate / w**2) * (
        t
        - 2 * z / w
        + e * (2 * z / w * np.cos(wd * t) - (1 - 2 * z * z) / wd * np.sin(wd * t))
    )


def test_ramp_and_hold_is_exact_to_round_off():
    system = symmetric(0.0, (0.0, 0.0, 400.0))
    m_z, c_z, k_z = sdof(system, 2)
    m, k, c = matrices(system)
    w, z = np.sqrt(k_z / m_z), c_z / (2 * np.sqrt(k_z * m_z))
    dt, n, ramp = 2e-3, 3000, 0.9  # the ramp ends on a sample
    t = np.arange(n + 1) * dt
    f0 = 1.0e3
    fz = f0 * np.minimum(t / ramp, 1.0)
    res = simulate(transient_model(m, k, c), dt, load={"Z": fz})
    rate = f0 / (m_z * ramp)
    exact = ramp_response(t, w, z, rate) - np.where(
        t > ramp, ramp_response(np.maximum(t - ramp, 0), w, z, rate), 0.0
    )
    err = np.max(np.abs(res.displacement.history[:, 2] - exact)) / np.max(exact)
    # Piecewise-linear input: no discretisation error at all, only round-off
    # (measured 2e-15; the closed form itself loses a few ulps in t - 2z/w).
    assert err < 1e-13
    # The same as a floor acceleration ramp: f = -m a_g
    res_g = simulate(transient_model(m, k, c), dt, ground_acceleration={"Z": -fz / m_z})
    assert np.allclose(
        res_g.displacement.history[:, 2], exact, rtol=0, atol=1e-13 * np.max(exact)
    )


def test_critically_damped_mode_goes_through_the_schur_form():
    system = symmetric(0.0)
    m_z, _, k_z = sdof(system, 2)
    c_crit = 2 * np.sqrt(k_z * m_z) / 4  # per support: zeta = 1 in Z exactly
    system = symmetric(0.0, (0.0, 0.0, c_crit))
    m, k, c = matrices(system)
    model = transient_model(m, k, c)
    assert model.schur_groups == 1  # V of a defective mode is singular
    w = np.sqrt(k_z / m_z)
    dt, n = 1e-3, 2000
    x0 = np.array([0, 0, 1e-3, 0, 0, 0])
    res = simulate(model, dt, n, x0=x0)
    t = res.time_s
    exact = 1e-3 * (1 + w * t) * np.exp(-w * t)
    # expm of the 6x6 augmented matrix: a few ulps (measured 4e-16 relative)
    assert np.max(np.abs(res.displacement.history[:, 2] - exact)) < 1e-14 * 1e-3


def test_free_mode_is_integrated_exactly():
    # No stiffness along x: X (and, with h = 0, nothing else) is free.
    pos = np.array([[sx * A, sy * B, 0.0] for sx in (1, -1) for sy in (1, -1)])
    system = make_system(MASS, np.diag(INERTIA), pos, [0.0, 1.5e5, 2.5e5])
    m, k, c = matrices(system)
    model = transient_model(m, k, c, constraints=support_constraints(system))
    assert model.rigid.sum() == 1 and model.schur_groups == 1
    dt, n = 1e-3, 5000
    t = np.arange(n + 1) * dt
    fx = 50.0 + 20.0 * t  # linear: exact under FOH
    res = simulate(
        model, dt, x0=[0.01, 0, 0, 0, 0, 0], v0=[0.2, 0, 0, 0, 0, 0], load={"X": fx}
    )
    exact = 0.01 + 0.2 * t + (50.0 * t**2 / 2 + 20.0 * t**3 / 6) / MASS
    # double integral of the FOH force, to round-off (measured 2.5e-15)
    assert np.max(np.abs(res.displacement.history[:, 0] - exact)) < 1e-14 * exact[-1]
    assert np.allclose(
        res.velocity.history[:, 0], 0.2 + (50 * t + 10 * t**2) / MASS, rtol=1e-14
    )
    assert np.allclose(res.acceleration.history[:, 0], fx / MASS, rtol=1e-13)


# ---- the whole platform against independent solutions -----------------------


def test_non_classical_damping_matches_the_exact_state_space_oracle():
    system = machine()
    m, k, c = matrices(system)
    model = transient_model(m, k, c)
    assert not model.classical
    rng = np.random.default_rng(7)
    dt, n = 2e-3, 1500
    f = rng.normal(scale=300.0, size=(n + 1, 6))
    ag = rng.normal(scale=0.2, size=(n + 1, 6))
    x0 = rng.normal(scale=1e-3, size=6)
    v0 = rng.normal(scale=1e-2, size=6)
    res = simulate(model, dt, x0=x0, v0=v0, load=f, ground_acceleration=ag, chunk=400)
    x_ref, v_ref = state_space_oracle(m, k, c, dt, f - ag @ m.T, x0, v0)
    a_ref = (f - (v_ref @ c.T) - (x_ref @ k.T)) @ np.linalg.inv(m).T  # absolute
    for got, ref in (
        (res.displacement.history, x_ref),
        (res.velocity.history, v_ref),
        (res.acceleration.history, a_ref),
    ):
        scale = np.max(np.abs(ref), axis=0)
        # Both are exact for FOH inputs: they differ by round-off only
        # (measured 7e-15 of each DOF's peak)
        assert np.max(np.abs(got - ref) / scale) < 1e-12


def test_non_classical_damping_against_solve_ivp():
    system = machine()
    m, k, c = matrices(system)
    rng = np.random.default_rng(3)
    dt, n = 5e-3, 400
    t = np.arange(n + 1) * dt
    # a smooth-ish record: random samples, linear between them
    ag = np.cumsum(rng.normal(scale=0.05, size=(n + 1, 3)), axis=0)
    ag -= ag.mean(axis=0)
    load = np.zeros((n + 1, 6))
    load[:, 3] = 200.0 * np.sin(2 * np.pi * 3.0 * t)  # a torque about x
    res = simulate(transient_model(m, k, c), dt, load=load, ground_acceleration=ag)
    mi = np.linalg.inv(m)
    p = load.copy()
    p[:, :3] -= ag * m[0, 0]  # f - M a_g (translations only: M a_g = m a_g)

    def rhs(tt, y):
        pt = np.array([np.interp(tt, t, p[:, j]) for j in range(6)])
        return np.concatenate([y[6:], mi @ (pt - c @ y[6:] - k @ y[:6])])

    # One call per sampling interval, so that no step straddles a kink of the
    # interpolated input (a single call over the record stalls at ~1e-9).
    y = np.zeros(12)
    ref = [y[:6]]
    for i in range(n):
        sol = solve_ivp(
            rhs, (t[i], t[i + 1]), y, method="DOP853", rtol=1e-12, atol=1e-18
        )
        assert sol.success
        y = sol.y[:, -1]
        ref.append(y[:6])
    ref = np.array(ref)
    scale = np.max(np.abs(ref), axis=0)
    err = np.max(np.abs(res.displacement.history - ref) / scale)
    # rtol 1e-12 of solve_ivp over 400 intervals (measured 1.4e-13)
    assert err < 1e-11


def test_harmonic_floor_motion_at_steady_state_matches_the_sweep():
    system = machine()
    design = Design("test", system, Damping(zeta=0.04))
    f_hz = 6.0  # on the grid below
    grid = Grid(f_from_hz=2.0, f_to_hz=10.0, points=5, log=False)
    amp = 0.3  # floor X acceleration amplitude [m/s^2]
    sw = sweep(design, [make_drive("base", 0, amp, base_input="acceleration")], grid)
    i = int(np.flatnonzero(np.isclose(sw.frequency_hz, f_hz))[0])
    trans = np.abs(sw.transmissibility[i])  # abs. response per floor X motion
    dt, n = 1e-3, 80_000
    t = np.arange(n + 1) * dt
    omega = 2 * np.pi * f_hz
    res = simulate_design(
        design, dt, ground_acceleration={"X": amp * np.sin(omega * t)}
    )
    # amplitude of the steady state by least squares over the last 20 periods
    tail = t >= t[-1] - 20 / f_hz
    basis = np.column_stack([np.sin(omega * t[tail]), np.cos(omega * t[tail])])
    coef, *_ = np.linalg.lstsq(
        basis, res.response.acceleration.history[tail], rcond=None
    )
    got = np.hypot(coef[0], coef[1])
    # The input is the linear interpolant of the sampled sine, whose
    # fundamental is sinc^2(omega dt / 2) = 1 - 1.2e-4 of the sine's.
    expected = trans * amp * np.sinc(omega * dt / 2 / np.pi) ** 2
    # The start-up transient has decayed to e^-100 (zeta >= 0.09 from the
    # ratio and the dampers, modes above 2.8 Hz, 77 s before the fit). What
    # remains are the interpolant's images near 1/dt, 4e-5 of the input,
    # passed at ~1e-3 by the dampers and aliased onto the samples: a few
    # 1e-9 of the response (measured 2.3e-9).
    assert np.max(np.abs(got - expected)) < 1e-8 * np.max(expected)


def test_energy_balance_of_a_damped_free_vibration():
    system = machine()
    m, k, c = matrices(system)
    zeta = 0.02
    model = transient_model(m, k, c, zeta=zeta)
    # the damping simulated: support dampers plus M Phi 2 zeta w Phi^T M
    modes = solve_modes(m, k, align=False)
    mp = m @ modes.shapes
    c_total = c + mp @ np.diag(2 * zeta * modes.omega) @ mp.T
    assert np.allclose(
        model.damping_matrix, c_total, rtol=0, atol=1e-9 * np.abs(c_total).max()
    )
    dt, n = 5e-4, 8000
    x0 = np.array([1e-3, -2e-3, 5e-4, 1e-3, -5e-4, 2e-3])
    v0 = np.array([0.01, 0.0, -0.02, 0.0, 0.01, 0.0])
    res = simulate(model, dt, n, x0=x0, v0=v0)
    x, v = res.displacement.history, res.velocity.history
    e = energy(m, k, x, v)
    dissipated = simpson(np.einsum("ti,ij,tj->t", v, c_total, v), dx=dt)
    assert e[-1] < 0.2 * e[0]  # most of it is gone
    # Simpson's rule, w dt <= 0.025: error (w dt)^4 / 180 ~ 2e-9 (measured 2.4e-9)
    assert e[0] - e[-1] == pytest.approx(dissipated, rel=1e-8)
    assert np.all(np.diff(e) <= 1e-12 * e[0])  # never gains energy


def test_undamped_run_does_not_drift_over_a_million_steps():
    system = machine(damped=False)
    m, k, c = matrices(system)
    model = transient_model(m, k, c)
    dt, n = 1e-3, 1_000_000  # 1000 s, about 50,000 periods of the highest mode
    x0 = np.array([1e-3, -2e-3, 5e-4, 1e-3, -5e-4, 2e-3])
    res = simulate(model, dt, n, x0=x0, v0=np.zeros(6))
    e = energy(m, k, res.displacement.history, res.velocity.history)
    # |e^{i w dt}| = 1 to an ulp, so the energy cannot creep; round-off of the
    # sums gives a random walk (measured 1.8e-11)
    assert np.max(np.abs(e / e[0] - 1)) < 1e-9


def test_free_vibration_of_the_symmetric_layout_against_the_closed_form():
    for h in (0.35, 0.0):  # coupled pairs, then decoupled (undefined ratios)
        system = symmetric(h)
        m, k, c = matrices(system)
        x0 = np.array([2e-3, -1e-3, 5e-4, 1e-3, -2e-3, 3e-3])
        v0 = np.array([0.0, 0.02, 0.01, -0.01, 0.0, 0.005])
        dt, n = 1e-3, 20_000
        res = simulate(transient_model(m, k, c), dt, n, x0=x0, v0=v0)
        closed = free_vibration_closed_form(x0, v0, MASS, *INERTIA, A, B, h, *K_SUPPORT)
        t = res.time_s
        ref = closed.displacement(t)
        scale = np.max(np.abs(ref), axis=0)
        # both exact; round-off of 20,000 steps and of p t (measured 1e-12)
        assert np.max(np.abs(res.displacement.history - ref) / scale) < 1e-10
        assert np.allclose(closed.velocity(t[:1])[0], v0, rtol=1e-14, atol=1e-18)
        # the paper's laws (38): X = C1 sin(p1 t + theta1) + C2 sin(p2 t + theta2),
        # phi_y = mu1 C1 sin(...) + mu2 C2 sin(...); shape holds [1, mu], or
        # [0, 1] for an uncoupled rotation (h = 0)
        c1, c2 = closed.amplitude[:2]
        th1, th2 = closed.phase[:2]
        p1, p2 = closed.pulsation[:2]
        s1, s2 = np.sin(p1 * t + th1), np.sin(p2 * t + th2)
        for dof in (0, 4):
            law = closed.shape[dof, 0] * c1 * s1 + closed.shape[dof, 1] * c2 * s2
            assert np.allclose(law, ref[:, dof], rtol=0, atol=1e-15)
        if h:
            assert closed.shape[0, :2].tolist() == [1.0, 1.0]


def test_free_vibration_with_free_modes_against_the_closed_form():
    # kz = 0: heave and both rockings are free (p1 = p3 = p5 = 0); they drift
    # as a + b t, which the Schur route integrates exactly
    h = 0.35
    pos = np.array([[sx * A, sy * B, -h] for sx in (1, -1) for sy in (1, -1)])
    k_free = np.array([1.0e5, 1.5e5, 0.0])
    system = make_system(MASS, np.diag(INERTIA), pos, k_free)
    m, k, c = matrices(system)
    model = transient_model(m, k, c, constraints=support_constraints(system))
    assert model.rigid.sum() == 3 and model.schur_groups == 3
    x0 = np.array([2e-3, -1e-3, 5e-4, 1e-3, -2e-3, 3e-3])
    v0 = np.array([0.0, 0.02, 0.01, -0.01, 0.0, 0.005])
    res = simulate(model, 1e-3, 5000, x0=x0, v0=v0)
    closed = free_vibration_closed_form(x0, v0, MASS, *INERTIA, A, B, h, *k_free)
    assert np.isnan(closed.amplitude[[0, 2, 4]]).all()  # no C sin(p t + theta)
    ref = closed.displacement(res.time_s)
    scale = np.max(np.abs(ref), axis=0)
    # round-off of 5,000 steps (measured 1.4e-13)
    assert np.max(np.abs(res.displacement.history - ref) / scale) < 1e-11


# ---- outputs -------------------------------------------------------------------


def test_points_supports_and_peaks_only_mode_agree_with_the_histories():
    system = machine()
    design = Design("test", system, Damping(zeta=0.03))
    rng = np.random.default_rng(11)
    dt, n = 2e-3, 3000
    ag = {"X": rng.normal(size=n + 1), "Z": 0.5 * rng.normal(size=n // 2)}
    full = simulate_design(design, dt, n, ground_acceleration=ag).response
    lean = simulate_design(
        design, dt, n, ground_acceleration=ag, history=False
    ).response
    x, v, a = (
        full.displacement.history,
        full.velocity.history,
        full.acceleration.history,
    )
    r = system.points["tool"]
    g = point_transform(r)
    assert np.allclose(
        full.point_displacement["tool"].history, x @ g.T, rtol=1e-13, atol=0
    )
    assert np.allclose(
        full.point_acceleration["tool"].history, a @ g.T, rtol=1e-13, atol=0
    )
    rows = np.einsum(
        "nja,njk->nak", system.rotations, point_transform(system.positions)
    )
    stroke = np.einsum("nak,tk->tna", rows, x)
    assert np.allclose(full.support_stroke.history, stroke, rtol=1e-12, atol=1e-18)
    force = system.k * stroke + system.c * np.einsum("nak,tk->tna", rows, v)
    assert np.allclose(full.support_force.history, force, rtol=1e-12, atol=1e-12)
    for name in (
        "displacement",
        "velocity",
        "acceleration",
        "support_stroke",
        "support_force",
    ):
        s_full, s_lean = getattr(full, name), getattr(lean, name)
        assert s_lean.history is None
        hist = s_full.history
        assert np.array_equal(s_full.peak, np.max(np.abs(hist), axis=0))
        assert np.array_equal(s_full.time_s, np.argmax(np.abs(hist), axis=0) * dt)
        rms = np.sqrt(np.trapezoid(hist**2, dx=dt, axis=0) / (n * dt))
        assert np.allclose(s_full.rms, rms, rtol=1e-12)
        assert np.array_equal(s_lean.peak, s_full.peak)
        assert np.array_equal(s_lean.time_s, s_full.time_s)
        assert np.array_equal(s_lean.rms, s_full.rms)
    # channels(): one per scalar series, with the history as a view
    ch = list(full.channels())
    assert len(ch) == 18 + 6 * 1 + 6 * 5
    tool_z = next(
        c for c in ch if c.quantity == "point_acceleration" and c.component == "z"
    )
    assert (
        tool_z.item == "tool" and tool_z.peak == full.point_acceleration["tool"].peak[2]
    )
    assert all(c.history is None for c in lean.channels())


def test_blocks_do_not_change_the_result():
    m, k, c = matrices(machine())
    model = transient_model(m, k, c, zeta=0.01)
    rng = np.random.default_rng(5)
    ag = rng.normal(size=(1001, 3))
    one = simulate(model, 1e-3, ground_acceleration=ag, chunk=100_000)
    many = simulate(model, 1e-3, ground_acceleration=ag, chunk=7)
    # the state carried across blocks is exact; only summation order changes
    assert np.allclose(
        one.displacement.history,
        many.displacement.history,
        rtol=0,
        atol=1e-14 * np.abs(one.displacement.history).max(),
    )


def test_schur_and_eigen_routes_agree(monkeypatch):
    m, k, c = matrices(machine())
    rng = np.random.default_rng(2)
    f = rng.normal(scale=100.0, size=(2001, 6))
    eig = simulate(transient_model(m, k, c), 1e-3, load=f)
    monkeypatch.setattr(transient, "EIGEN_COND", 0.0)  # every group via Schur
    model = transient_model(m, k, c)
    assert model.schur_groups == len(model.groups)
    sch = simulate(model, 1e-3, load=f)
    scale = np.abs(eig.displacement.history).max(axis=0)
    # two exact discretisations; round-off (measured 6e-14)
    assert (
        np.max(np.abs(sch.displacement.history - eig.displacement.history) / scale)
        < 1e-12
    )


# ---- inputs and the analysis ---------------------------------------------------


def test_input_forms_and_their_errors():
    m, k, c = matrices(symmetric(0.2, (100.0, 100.0, 300.0)))
    model = transient_model(m, k, c)
    rng = np.random.default_rng(1)
    ax = rng.normal(size=101)
    az = rng.normal(size=51)
    full = np.zeros((101, 6))
    full[:, 0] = ax
    full[:51, 2] = az
    by_name = simulate(model, 1e-3, ground_acceleration={"X": ax, "Z": az})
    by_array = simulate(model, 1e-3, ground_acceleration=full)
    assert np.array_equal(by_name.displacement.history, by_array.displacement.history)
    three = simulate(model, 1e-3, ground_acceleration=full[:, :3])
    assert np.array_equal(three.displacement.history, by_array.displacement.history)
    longer = simulate(model, 1e-3, 300, ground_acceleration={"X": ax})
    assert longer.n_steps == 300 and longer.displacement.history.shape == (301, 6)
    with pytest.raises(ValueError, match="n_steps is needed"):
        simulate(model, 1e-3)
    with pytest.raises(ValueError, match="more than n_steps"):
        simulate(model, 1e-3, 50, ground_acceleration={"X": ax})
    with pytest.raises(ValueError, match="unknown DOF 'x'"):
        simulate(model, 1e-3, ground_acceleration={"x": ax})
    with pytest.raises(ValueError, match="non-finite"):
        simulate(model, 1e-3, load={"Z": np.array([0.0, np.nan])})
    with pytest.raises(ValueError, match=r"shape \(n_samples, 3\)"):
        simulate(model, 1e-3, ground_acceleration=ax)
    with pytest.raises(ValueError, match="dt must be"):
        simulate(model, 0.0, 10)
    with pytest.raises(ValueError, match="x0 must be 6"):
        simulate(model, 1e-3, 10, x0=[1.0, 2.0])
    zero = simulate(model, 1e-3, 0, x0=[1e-3, 0, 0, 0, 0, 0])
    # the modal round trip Phi Phi^T M x0 = x0 to an ulp
    assert zero.displacement.rms[0] == pytest.approx(1e-3, rel=1e-15)
    assert zero.displacement.peak[0] == pytest.approx(1e-3, rel=1e-15)


def test_simulate_design_reports_points_supports_and_warnings():
    system = symmetric(0.3, (200.0, 200.0, 500.0))
    design = Design("test", system, Damping(zeta=0.02), warnings=("from the file",))
    out = simulate_design(design, 0.02, 100, x0=[0, 0, 1e-3, 0, 0, 0])
    assert out.warnings[0] == "from the file"
    assert any("samples per period" in w for w in out.warnings)  # dt too coarse
    assert set(out.response.point_displacement) == {"corner", "cm"}
    assert out.response.support_names == system.support_names
    assert out.natural_hz.shape == (6,) and out.classical is False
    fine = simulate_design(design, 1e-3, 100, model=model_of(design))
    assert not any("samples per period" in w for w in fine.warnings)
    bare = Design("test", symmetric(0.3))
    assert any("never decays" in w for w in simulate_design(bare, 1e-3, 10).warnings)


def test_the_numpy_recursion_matches_lfilter():
    # The short-run path (no scipy.signal import) against lfilter itself,
    # over the range of poles a platform gives: undamped, light, heavy,
    # overdamped. 1e-11: both accumulate round-off over 20,000 samples
    # (n eps, about 4e-12 for either).
    from scipy.signal import lfilter

    from eli_vib.physics.recursion import first_order_filter

    rng = np.random.default_rng(7)
    for radius in (1.0, 1 - 1e-9, 0.9999, 0.99, 0.5, 1e-3, 1e-12, 0.0):
        for n in (1, 2, 255, 256, 257, 20_000):
            mu = radius * np.exp(1j * rng.uniform(-np.pi, np.pi))
            b0, b1, zi = (complex(*rng.standard_normal(2)) for _ in range(3))
            x = rng.standard_normal(n)
            want, zf = lfilter([b0, b1], [1.0, -mu], x, zi=[zi])
            got, zf2 = first_order_filter(b0, b1, mu, x, zi)
            scale = max(float(np.max(np.abs(want))), 1e-300)
            assert np.max(np.abs(got - want)) <= 1e-11 * scale
            assert abs(zf2 - zf[0]) <= 1e-11 * scale
