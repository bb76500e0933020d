"""Single-DOF oscillators and response spectra against closed forms and references.

The recursion (physics/sdof.py) is exact for a piecewise-linear input: it is
checked to round-off on inputs that are piecewise linear (a ramp, the
textbook real recursion of Chopra Table 5.2.1, an ODE solver on the same
interpolated record), and to the interpolation error on smooth inputs (a
half-sine pulse against Duhamel's integral, a harmonic input at steady state).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import orjson
import pytest
from scipy.integrate import solve_ivp

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis.spectrum import spectrum
from eli_vib.config.records import read_record
from eli_vib.physics.sdof import (
    MAX_SUBSTEPS,
    foh_weights,
    ground_peaks,
    integrate_record,
    refine,
    response_spectrum,
    sdof_peaks,
    sdof_response,
    substeps,
)
from eli_vib.report.common import to_json
from eli_vib.report.spectrum import (
    TABLE_ROWS,
    spectrum_csv,
    spectrum_payload,
    spectrum_table,
    table_rows,
)

DATA = Path(__file__).resolve().parent / "data"
INCH = 0.0254


@pytest.fixture(scope="module")
def elcentro():
    return read_record(DATA / "elcentro_chopra.csv")


# --- closed forms -------------------------------------------------------------


def half_sine_response(t, a0, td, omega, zeta):
    """Duhamel's integral in closed form: u'' + 2 z w u' + w^2 u = -a0 sin(pi t/td).

    Forced phase (Chopra Sec. 3.2, with p0/k = -a0/w^2), then free vibration
    from the state at t = td (Chopra Sec. 2.2).
    """
    big_omega = math.pi / td
    r = big_omega / omega
    wd = omega * math.sqrt(1 - zeta**2)
    st = -a0 / omega**2
    den = (1 - r**2) ** 2 + (2 * zeta * r) ** 2
    c = st * (1 - r**2) / den
    d = st * (-2 * zeta * r) / den
    a = -d
    b = (zeta * omega * a - c * big_omega) / wd

    def forced(t):
        e = np.exp(-zeta * omega * t)
        u = c * np.sin(big_omega * t) + d * np.cos(big_omega * t)
        u += e * (a * np.cos(wd * t) + b * np.sin(wd * t))
        v = c * big_omega * np.cos(big_omega * t) - d * big_omega * np.sin(
            big_omega * t
        )
        v += e * (
            (-zeta * omega * a + wd * b) * np.cos(wd * t)
            + (-zeta * omega * b - wd * a) * np.sin(wd * t)
        )
        return u, v

    u_td, v_td = forced(td)
    tau = t - td
    free = np.exp(-zeta * omega * tau) * (
        u_td * np.cos(wd * tau) + (v_td + zeta * omega * u_td) / wd * np.sin(wd * tau)
    )
    return np.where(t <= td, forced(np.minimum(t, td))[0], free)


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.2])
@pytest.mark.parametrize("period_over_td", [0.4, 1.5, 4.0])
def test_half_sine_pulse_against_duhamel(zeta, period_over_td):
    td, a0 = 0.5, 3.0
    period = period_over_td * td
    omega = 2 * math.pi / period
    dt = td / 2000
    t = np.arange(int((td + 3 * period) / dt) + 1) * dt
    acc = np.where(t <= td, a0 * np.sin(math.pi * np.minimum(t, td) / td), 0.0)
    u = sdof_response(acc, dt, [period], [zeta]).displacement_m[0, 0]
    exact = half_sine_response(t, a0, td, omega, zeta)
    # The recursion is exact for the linear interpolation of the samples,
    # which differs from the sine by at most (pi dt/td)^2 / 8 = 3e-7 of a0;
    # the response error is of that order times the pulse's amplification.
    assert np.max(np.abs(u - exact)) <= 2e-6 * np.max(np.abs(exact))


def test_half_sine_error_is_second_order_in_the_step():
    td, a0, period, zeta = 0.5, 1.0, 0.6, 0.05
    errors = []
    for dt in (td / 200, td / 400):
        t = np.arange(int(4 * td / dt) + 1) * dt
        acc = np.where(t <= td, a0 * np.sin(math.pi * np.minimum(t, td) / td), 0.0)
        u = sdof_response(acc, dt, [period], [zeta]).displacement_m[0, 0]
        exact = half_sine_response(t, a0, td, 2 * math.pi / period, zeta)
        errors.append(np.max(np.abs(u - exact)))
    # Linear interpolation of a smooth input: halving dt quarters the error
    # (the ratio tends to 4; 3.5-4.5 leaves room for the next-order term).
    assert 3.5 < errors[0] / errors[1] < 4.5


@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.3, 0.9])
@pytest.mark.parametrize("period", [0.0037, 0.3, 10.0])
def test_ramp_is_exact_to_round_off(zeta, period):
    # a_g = c0 + c1 t is its own linear interpolation: the first-order hold
    # is exact, whatever the step (0.0037 s is a third of a step here).
    dt, c0, c1 = 0.01, 0.3, 1.7
    t = np.arange(3000) * dt
    acc = c0 + c1 * t
    omega = 2 * math.pi / period
    wd = omega * math.sqrt(1 - zeta**2)
    # u'' + 2 z w u' + w^2 u = -(c0 + c1 t), at rest at t = 0
    up = -(c1 / omega**2) * (t - 2 * zeta / omega) - c0 / omega**2
    a = -(2 * zeta * c1 / omega**3 - c0 / omega**2)
    b = (c1 / omega**2 + zeta * omega * a) / wd
    e = np.exp(-zeta * omega * t)
    u = up + e * (a * np.cos(wd * t) + b * np.sin(wd * t))
    v = -c1 / omega**2 + e * (
        (-zeta * omega * a + wd * b) * np.cos(wd * t)
        + (-zeta * omega * b - wd * a) * np.sin(wd * t)
    )
    absolute = -(2 * zeta * omega * v + omega**2 * u)
    h = sdof_response(acc, dt, [period], [zeta])
    # Round-off of 3000 steps of a stable recursion, and of the closed form
    # itself (it subtracts terms of size c1 t / w^2): 1e-11 of the state's
    # size, |u| for u, w |u| for u' and w^2 |u| for u'' + a_g (both are formed
    # from the modal coordinate, of the size of u).
    size = np.max(np.abs(u))
    for got, want, scale in (
        (h.displacement_m, u, size),
        (h.velocity_m_s, v, omega * size),
        (h.acceleration_m_s2, absolute, omega**2 * size),
    ):
        assert np.max(np.abs(got[0, 0] - want)) <= 1e-11 * scale


@pytest.mark.parametrize("ratio", [0.5, 1.0, 2.0])
def test_harmonic_steady_state_amplitude_and_phase(ratio):
    period, zeta, amp = 1.0, 0.05, 2.0
    omega = 2 * math.pi / period
    big_omega = ratio * omega
    dt = period / 200
    # 120 s: the transient has decayed by exp(-zeta omega t) < 1e-16.
    t = np.arange(int(120 / dt)) * dt
    acc = amp * np.sin(big_omega * t)
    u = sdof_response(acc, dt, [period], [zeta]).displacement_m[0, 0]
    n = round(5 * 2 * math.pi / big_omega / dt)
    fit, *_ = np.linalg.lstsq(
        np.column_stack([np.sin(big_omega * t[-n:]), np.cos(big_omega * t[-n:])]),
        u[-n:],
        rcond=None,
    )
    gain = 1 / math.sqrt((1 - ratio**2) ** 2 + (2 * zeta * ratio) ** 2)
    phase = math.atan2(2 * zeta * ratio, 1 - ratio**2)
    # The linear interpolation of a sampled sine has the fundamental
    # amplitude sinc^2(Omega dt / 2) A (the transform of the triangle
    # kernel); the rest of it lies near multiples of the sampling frequency,
    # where the oscillator responds some 1e-8 as much.
    x = big_omega * dt / 2
    expected = amp / omega**2 * gain * (math.sin(x) / x) ** 2
    assert math.hypot(*fit) == pytest.approx(expected, rel=1e-7)
    # u = -(A H / w^2) sin(Omega t - phase), so fit = K (-cos phase, sin phase);
    # the interpolation kernel is symmetric (no phase shift): to 1e-7 rad.
    got_phase = math.pi - math.atan2(fit[1], fit[0])
    assert got_phase == pytest.approx(phase, abs=1e-7)


# --- the textbook recursion ---------------------------------------------------


def chopra_recursion(acc, dt, period, zeta):
    """Chopra Table 5.2.1 (Nigam-Jennings), a Python loop: m = 1, p = -a_g."""
    w = 2 * math.pi / period
    k = w**2
    wd = w * math.sqrt(1 - zeta**2)
    e = math.exp(-zeta * w * dt)
    s, c = math.sin(wd * dt), math.cos(wd * dt)
    q = zeta / math.sqrt(1 - zeta**2)
    a_ = e * (q * s + c)
    b_ = e * s / wd
    c_ = (
        2 * zeta / (w * dt)
        + e * (((1 - 2 * zeta**2) / (wd * dt) - q) * s - (1 + 2 * zeta / (w * dt)) * c)
    ) / k
    d_ = (
        1
        - 2 * zeta / (w * dt)
        + e * ((2 * zeta**2 - 1) / (wd * dt) * s + 2 * zeta / (w * dt) * c)
    ) / k
    a1 = -e * w / math.sqrt(1 - zeta**2) * s
    b1 = e * (c - q * s)
    c1 = (-1 / dt + e * ((w / math.sqrt(1 - zeta**2) + q / dt) * s + c / dt)) / k
    d1 = (1 - e * (q * s + c)) / (k * dt)
    p = -np.asarray(acc)
    u = np.zeros(len(p))
    v = np.zeros(len(p))
    for i in range(len(p) - 1):
        u[i + 1] = a_ * u[i] + b_ * v[i] + c_ * p[i] + d_ * p[i + 1]
        v[i + 1] = a1 * u[i] + b1 * v[i] + c1 * p[i] + d1 * p[i + 1]
    return u, v


@pytest.mark.parametrize(("period", "zeta"), [(0.05, 0.0), (0.5, 0.02), (3.0, 0.2)])
def test_same_as_the_textbook_recursion(elcentro, period, zeta):
    acc, dt = elcentro.acceleration_m_s2, elcentro.dt_s
    u, v = chopra_recursion(acc, dt, period, zeta)
    h = sdof_response(acc, dt, [period], [zeta])
    # Two exact forms of the same map (real Table 5.2.1, complex modal here):
    # they differ by round-off only.
    assert np.max(np.abs(h.displacement_m[0, 0] - u)) <= 1e-10 * np.max(np.abs(u))
    assert np.max(np.abs(h.velocity_m_s[0, 0] - v)) <= 1e-10 * np.max(np.abs(v))


@pytest.mark.parametrize("size", [1e-7, 0.3, 0.4999, 0.5001, 3.0, 40.0])
def test_foh_weights_are_the_defining_integrals(size):
    # psi_1 = int_0^1 e^{z(1-s)} s ds, psi_0 = int_0^1 e^{z(1-s)} (1-s) ds,
    # by 100-point Gauss-Legendre quadrature (an entire integrand: converged
    # to round-off for |z| <= 40), on both sides of the switch from series to
    # closed form (|z| = 0.5), for z = lambda h in the left half-plane.
    nodes, weights = np.polynomial.legendre.leggauss(100)
    s = (nodes + 1) / 2
    z = size * np.exp(1j * np.linspace(np.pi / 2, 3 * np.pi / 2, 7))
    kernel = np.exp(z[:, None] * (1 - s)) * weights / 2
    psi0, psi1 = foh_weights(z)
    # 1e-14 relative, and 1e-14 absolute: the quadrature sums 100 terms of
    # size up to 1/100 (the integrand is at most 1), each rounded by ~eps, so
    # its absolute error is up to ~100 eps (2e-14) whatever the size of the
    # result (at |z| = 40 a value of 2e-5 is off by 2.4e-15 with numpy 2.2:
    # 1e-13 relative); the closed forms cancel to about eps/|z|^2 just above
    # |z| = 0.5 (1e-15).
    np.testing.assert_allclose(psi0, kernel @ (1 - s), rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(psi1, kernel @ s, rtol=1e-14, atol=1e-14)


# --- El Centro (Chopra's record) -----------------------------------------------


def solve_ivp_peaks(acc, dt, periods, zetas, per_step=1, after_s=0.0):
    """Independent reference: the ODE on the linearly interpolated record.

    Read at ``per_step`` points per record step, and run on ``after_s``
    past the last sample with the ground at rest.
    """
    t = np.arange(len(acc) + 1) * dt
    ground = np.append(acc, 0.0)  # padded with zeros: to rest over one step
    w = 2 * np.pi / np.asarray(periods, dtype=float)
    z = np.asarray(zetas, dtype=float)

    def rhs(time, y):
        u, v = y[: len(w)], y[len(w) :]
        ag = np.interp(time, t, ground, right=0.0)
        return np.concatenate([v, -ag - 2 * z * w * v - w**2 * u])

    end = t[-2] + after_s
    sol = solve_ivp(
        rhs,
        (0.0, end),
        np.zeros(2 * len(w)),
        method="DOP853",
        t_eval=np.linspace(0.0, end, round(end / dt * per_step) + 1),
        rtol=1e-11,
        atol=1e-14,
        max_step=dt,  # no step across more than one kink of the input
    )
    assert sol.success
    return np.max(np.abs(sol.y[: len(w)]), axis=1)


def test_elcentro_spectrum_against_an_ode_solver(elcentro):
    periods = np.array([0.5, 1.0, 2.0])
    zetas = np.array([0.02, 0.05])
    s = response_spectrum(elcentro.acceleration_m_s2, elcentro.dt_s, periods, zetas)
    ref = solve_ivp_peaks(
        elcentro.acceleration_m_s2,
        elcentro.dt_s,
        np.tile(periods, 2),
        np.repeat(zetas, 3),
        per_step=40,
        after_s=2.0,
    ).reshape(2, 3)
    # The continuous peak, over the record and 2 s after it: solve_ivp at
    # rtol 1e-11 on the same piecewise-linear input, read at 40 points per
    # step (at least 1,000 per period: at most 1 - cos(pi / 1000) = 5e-6
    # low, plus h^2 |a_g| / 8 of the ground's bend between its points,
    # 2e-6 of SD): 2e-5. The spectrum reads the peaks between the samples,
    # which are up to 0.5 % above the samples' own here.
    np.testing.assert_allclose(s.sd_m, ref, rtol=2e-5)
    np.testing.assert_allclose(s.psa_m_s2, (2 * np.pi / periods) ** 2 * ref, rtol=2e-5)
    at_samples = sdof_peaks(
        elcentro.acceleration_m_s2,
        elcentro.dt_s,
        periods,
        zetas,
        between_samples=False,
        free_vibration=False,
    )
    samples_ref = solve_ivp_peaks(
        elcentro.acceleration_m_s2,
        elcentro.dt_s,
        np.tile(periods, 2),
        np.repeat(zetas, 3),
    ).reshape(2, 3)
    # the recursion at the same samples: solve_ivp's rtol 1e-11, 1e-8 relative
    np.testing.assert_allclose(at_samples.sd_m, samples_ref, rtol=1e-8)


def test_elcentro_deformation_as_in_chopra(elcentro):
    # Chopra, Dynamics of Structures, Sec. 6.4, Fig. 6.4.1: El Centro N-S,
    # zeta = 2 %: D = 2.67 in (T = 0.5 s), 5.97 in (1 s), 7.47 in (2 s).
    # Printed to 3 digits (+-0.005 in), from the book's own computation
    # (g = 386 in/s^2): 0.01 in, 0.2 to 0.4 %, covers both. Here: 2.674,
    # 5.966, 7.465 in.
    # The book reads the response at the record's samples (dt = 0.02 s), so
    # the comparison does too; the continuous peaks are 0.6 %, 0.0 % and
    # 0.0 % above (2.687, 5.967, 7.466 in).
    periods = np.array([0.5, 1.0, 2.0])
    book = np.array([2.67, 5.97, 7.47])
    acc, dt = elcentro.acceleration_m_s2, elcentro.dt_s
    p = sdof_peaks(acc, dt, periods, [0.02], between_samples=False)
    np.testing.assert_allclose(p.sd_m[0] / INCH, book, atol=0.01)
    s = response_spectrum(acc, dt, periods, [0.02])
    # a peak between samples is at most 1 - cos(pi / 25) = 0.8 % above
    assert np.all(s.sd_m[0] >= p.sd_m[0])
    assert np.all(s.sd_m[0] <= p.sd_m[0] / np.cos(np.pi / 25))
    # and so PSA = w^2 D (1.09 g, 0.610 g, 0.191 g), to the same 0.4 %
    psa_book = (2 * np.pi / periods) ** 2 * book * INCH / STANDARD_GRAVITY
    psa = (2 * np.pi / periods) ** 2 * p.sd_m[0] / STANDARD_GRAVITY
    np.testing.assert_allclose(psa, psa_book, rtol=4e-3)


def test_elcentro_pga(elcentro):
    g = ground_peaks(elcentro.acceleration_m_s2, elcentro.dt_s)
    # Chopra Fig. 6.1.4: PGA 0.319 g (the largest sample, -0.31882 g at 2.04 s;
    # 3 digits)
    assert g.pga_m_s2 / STANDARD_GRAVITY == pytest.approx(0.319, abs=5e-4)
    assert g.pga_m_s2 == np.max(np.abs(elcentro.acceleration_m_s2))


# --- limits and identities ------------------------------------------------------


def test_zero_period_limit(elcentro):
    acc, dt = elcentro.acceleration_m_s2, elcentro.dt_s
    s = response_spectrum(acc, dt, [0.0, 1e-4, 1e-3], [0.0, 0.05])
    pga = np.max(np.abs(acc))
    assert np.all(s.psa_m_s2[:, 0] == pga)  # T = 0: the rigid oscillator
    assert np.all(s.sd_m[:, 0] == 0) and np.all(s.psv_m_s[:, 0] == 0)
    assert np.all(s.sa_m_s2[:, 0] == pga)
    # T -> 0: the oscillator follows the ground with a lag ~ 2 zeta / omega,
    # so PSA/PGA - 1 shrinks like T (1.1e-5 at 1e-4 s here): 1e-4 and 1e-3.
    assert s.psa_m_s2[:, 1] == pytest.approx(pga, rel=1e-4)
    assert s.psa_m_s2[:, 2] == pytest.approx(pga, rel=1e-3)
    assert np.all(s.sd_m[:, 1] < 1e-9)  # ~ PGA / omega^2 = 8e-10 m


def test_pseudo_spectra_by_construction(elcentro):
    periods = np.geomspace(0.05, 5, 30)
    s = response_spectrum(elcentro.acceleration_m_s2, elcentro.dt_s, periods, [0.05])
    omega = 2 * np.pi / periods
    # exact definitions (one multiplication each: round-off only)
    np.testing.assert_allclose(s.sd_m, s.psa_m_s2 / omega**2, rtol=1e-15)
    np.testing.assert_allclose(s.psv_m_s, omega * s.sd_m, rtol=1e-15)
    np.testing.assert_allclose(s.psa_g, s.psa_m_s2 / STANDARD_GRAVITY, rtol=1e-15)


def test_undamped_psa_equals_peak_absolute_acceleration(elcentro):
    # With zeta = 0 the absolute acceleration is -w^2 u: SA = PSA exactly
    # (up to the rounding of one product).
    s = response_spectrum(
        elcentro.acceleration_m_s2, elcentro.dt_s, np.geomspace(0.1, 5, 12), [0.0]
    )
    np.testing.assert_allclose(s.sa_m_s2, s.psa_m_s2, rtol=1e-12)


def test_peaks_are_the_maxima_of_the_histories(elcentro):
    acc, dt = elcentro.acceleration_m_s2, elcentro.dt_s
    periods, zetas = [0.0, 0.3, 1.0, 4.0], [0.0, 0.05]
    h = sdof_response(acc, dt, periods, zetas)
    p = sdof_peaks(
        acc,
        dt,
        periods,
        zetas,
        sub_step=False,
        between_samples=False,
        free_vibration=False,
    )
    # the same exact map at the same samples, summed in another order (block
    # states, then the chosen blocks stepped): equal to round-off (4e-15 seen)
    close = {"rtol": 1e-13, "atol": 0.0}
    np.testing.assert_allclose(
        p.sd_m, np.max(np.abs(h.displacement_m), axis=-1), **close
    )
    np.testing.assert_allclose(
        p.sv_m_s, np.max(np.abs(h.velocity_m_s), axis=-1), **close
    )
    np.testing.assert_allclose(
        p.sa_m_s2, np.max(np.abs(h.acceleration_m_s2), axis=-1), **close
    )
    assert np.all(h.acceleration_m_s2[:, 0] == acc)  # T = 0 is rigid


def test_sub_steps_keep_the_response_at_the_samples(elcentro):
    acc, dt = elcentro.acceleration_m_s2, elcentro.dt_s
    period, zeta = 0.06, 0.05  # 3 steps per period: 4 sub-steps
    m = int(substeps([period], dt)[0])
    assert m == 4
    fine = refine(acc, m)
    coarse = sdof_response(acc, dt, [period], [zeta]).displacement_m[0, 0]
    sub = sdof_response(fine, dt / m, [period], [zeta]).displacement_m[0, 0]
    # The same piecewise-linear input: the response at the record's samples
    # is the same to round-off (1e-12 of the peak).
    assert np.max(np.abs(sub[::m] - coarse)) <= 1e-12 * np.max(np.abs(coarse))
    with_sub = sdof_peaks(
        acc, dt, [period], [zeta], between_samples=False, free_vibration=False
    ).sd_m[0, 0]
    # the same sub-samples, summed in another order: round-off (1.3e-15 seen)
    assert with_sub == pytest.approx(np.max(np.abs(sub)), rel=1e-13)
    assert with_sub >= np.max(np.abs(coarse)) * (1 - 1e-13)
    # the peaks between the sub-steps: exact values at other instants, so
    # never lower
    assert sdof_peaks(acc, dt, [period], [zeta]).sd_m[0, 0] >= with_sub
    assert substeps([0.0, 1e-9, 1.0], dt).tolist() == [1, MAX_SUBSTEPS, 1]


def test_ground_integration_is_exact_for_piecewise_linear_input():
    # a = 0, 1, 0 (dt = 1): v = t^2/2 then 1/2 + (t-1) - (t-1)^2/2, v(2) = 1;
    # d(1) = 1/6, d(2) = 1/6 + 1/2 + 1/2 - 1/6 = 1.
    v, d = integrate_record([0.0, 1.0, 0.0], 1.0)
    np.testing.assert_allclose(v, [0, 0.5, 1.0], rtol=1e-15)
    np.testing.assert_allclose(d, [0, 1 / 6, 1.0], rtol=1e-15)
    # a = 1, -1: v(s) = s - s^2 peaks between the samples, at s = 1/2: 1/4;
    # d(s) = s^2/2 - s^3/3 is 1/6 at s = 1 (its peak, v >= 0 throughout).
    g = ground_peaks([1.0, -1.0], 1.0)
    assert g.pgv_m_s == pytest.approx(0.25, rel=1e-15)
    assert g.pgd_m == pytest.approx(1 / 6, rel=1e-15)
    # a = 1, -3: v = s - 2 s^2 is 0 at s = 1/2, a local peak d = 1/24, but
    # |d(1)| = |1/2 - 2/3| = 1/6 is larger.
    g = ground_peaks([1.0, -3.0], 1.0)
    assert g.pgd_m == pytest.approx(1 / 6, rel=1e-15)
    # interior maximum only: a = 1, -1.2: v = s - 1.1 s^2, zero at s = 1/1.1
    s0 = 1 / 1.1
    g = ground_peaks([1.0, -1.2], 1.0)
    assert g.pgd_m == pytest.approx(s0**2 / 2 - 1.1 * s0**3 / 3, rel=1e-14)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (([], 0.01, [1.0], [0.05]), "1-D array of at least 1 sample"),
        (([0.0, math.nan], 0.01, [1.0], [0.05]), "NaN or infinite"),
        (([0.0, 1.0], 0.0, [1.0], [0.05]), "time step must be finite and > 0"),
        (([0.0, 1.0], 0.01, [-1.0], [0.05]), "periods must be"),
        (([0.0, 1.0], 0.01, [1.0], [1.0]), "damping ratios must be"),
    ],
)
def test_bad_arguments(args, message):
    with pytest.raises(ValueError, match=message):
        response_spectrum(*args)


# --- analysis and writers ----------------------------------------------------------


@pytest.fixture(scope="module")
def result(elcentro):
    return spectrum(elcentro, np.geomspace(0.02, 10, 200), [0.02, 0.05, 0.1])


def test_result_peaks_and_warnings(result):
    s = result.spectrum
    for i, p in enumerate(result.peaks):
        assert p.psa_m_s2 == s.psa_m_s2[i].max()
        assert p.period_s == s.periods_s[np.argmax(s.psa_m_s2[i])]
    assert result.npts == 1560 and result.dt_s == pytest.approx(0.02, rel=1e-12)
    assert result.warnings == [
        "23 period(s) below 2 dt = 0.04 s (the record's Nyquist limit): the record "
        "holds no motion there, PSA only tends to PGA"
    ]


def test_json_contract(result):
    doc = orjson.loads(to_json(spectrum_payload(result, "elcentro_chopra.csv")))
    assert len(doc["periods_s"]) == 200
    assert doc["damping"] == [0.02, 0.05, 0.1]
    for key in ("sd_m", "psa_m_s2", "psv_m_s", "psa_g", "sv_m_s", "sa_m_s2"):
        assert len(doc[key]) == 3 and all(len(row) == 200 for row in doc[key])
    assert doc["pga_m_s2"] == result.spectrum.pga_m_s2
    assert doc["sd_m"][1][5] == result.spectrum.sd_m[1, 5]
    assert doc["npts"] == 1560 and doc["source_units"] == "g"
    assert {"name", "dt_s", "pgv_m_s", "pgd_m", "units", "peaks"} <= set(doc)


def test_csv_one_row_per_period(result):
    lines = spectrum_csv(result).splitlines()
    header = lines[0].split(",")
    assert header[:5] == [
        "period_s",
        "sd_m_zeta0.02",
        "psv_m_s_zeta0.02",
        "psa_m_s2_zeta0.02",
        "psa_g_zeta0.02",
    ]
    assert len(header) == 1 + 4 * 3 and len(lines) == 1 + 200
    row = [float(x) for x in lines[11].split(",")]
    s = result.spectrum
    # written with 10 significant digits
    assert row[0] == pytest.approx(s.periods_s[10], rel=1e-9)
    assert row[7] == pytest.approx(s.psa_m_s2[1, 10], rel=1e-9)


def test_table_is_compact_and_shows_the_peaks(result):
    rows, k = table_rows(result)
    assert k == 5 and len(rows) <= TABLE_ROWS + 1 + len(result.peaks)
    text = spectrum_table(result, "elcentro_chopra.csv", color=False)
    assert "every 5th of 200 periods" in text
    assert "(--all shows every period)" in text
    assert "peak 2%, 5%" in text  # both at T = 0.19 s
    assert "Peak pseudo-acceleration" in text
    all_rows, k = table_rows(result, all_rows=True)
    assert k == 1 and len(all_rows) == 200
