"""Record spectra read the continuous peak; time recursions without scipy.signal.

Issue 15, physics part: a response spectrum's peak includes the free vibration
after the record and the extrema between the samples; `seismic --code record`
takes the exact absolute-acceleration spectrum for the base shear; no command
on a record imports ``scipy.signal``; absurd magnitudes never give NaN; all
supports at zero stiffness give unbounded seismic peaks and a FAIL.

References are independent of the code under test: an ODE solver
(``solve_ivp``) on the same piecewise-linear record, read densely and run on
after the record with the ground at rest; ``scipy.signal.lfilter`` for the
recursions; the one-DOF closed forms of the flat table.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import make_system, run_cli
from scipy.integrate import solve_ivp
from scipy.signal import lfilter

from eli_vib.analysis.modal import analyse
from eli_vib.analysis.seismic import seismic
from eli_vib.checks.seismic import seismic_checks, why_unbounded
from eli_vib.checks.specs import Limits, SeismicLimits
from eli_vib.config.records import read_record
from eli_vib.design import Damping, SeismicCase
from eli_vib.physics.code_spectra import CodeSpectrum, TableSpectrum
from eli_vib.physics.recursion import first_order_rows, scan_rows
from eli_vib.physics.sdof import (
    RecordSpectrum,
    foh_weights,
    response_spectrum,
    sdof_peaks,
    sdof_response,
)
from eli_vib.physics.transient import simulate, transient_model

DATA = Path(__file__).resolve().parent / "data"
AT2 = DATA / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def elcentro():
    rec = read_record(AT2)
    return rec.acceleration_m_s2, rec.dt_s


def ode_peaks(acc, dt, period, zeta, per_step=40, after_s=0.0):
    """Continuous peaks (|u|, |u'|, |u'' + a_g|) by an ODE solver, read densely.

    The ground is the linear interpolation of the samples, back to zero over
    one more step and at rest after it; read at ``per_step`` points per
    record step.
    """
    # padded with zeros: back to rest over one more step
    t = np.arange(len(acc) + 1) * dt
    ground = np.append(acc, 0.0)
    w = 2 * math.pi / period

    def rhs(time, y):
        ag = np.interp(time, t, ground, right=0.0)
        return [y[1], -ag - 2 * zeta * w * y[1] - w * w * y[0]]

    end = t[-2] + after_s
    grid = np.linspace(0.0, end, round(end / dt * per_step) + 1)
    sol = solve_ivp(
        rhs,
        (0.0, end),
        [0.0, 0.0],
        method="DOP853",
        t_eval=grid,
        rtol=1e-11,
        atol=1e-14,
        max_step=dt,  # never across more than one kink of the input
    )
    assert sol.success
    u, v = sol.y
    absolute = -(2 * zeta * w * v + w * w * u)
    return np.max(np.abs(u)), np.max(np.abs(v)), np.max(np.abs(absolute)), grid, u


# --- 1. the free vibration after the record -----------------------------------


def test_a_soft_oscillator_peaks_after_the_record_ends(elcentro):
    # The issue's case: T = 3.1 s under the first 3 s of El Centro 1940. The
    # oscillator's largest |u| comes after the record; the spectrum must see it.
    acc, dt = elcentro
    cut = acc[: round(3.0 / dt) + 1]
    period, zeta = 3.1, 0.05
    ref_u, ref_v, ref_a, grid, u = ode_peaks(cut, dt, period, zeta, after_s=2 * period)
    assert grid[np.argmax(np.abs(u))] > 3.0  # the peak is after the end
    p = sdof_peaks(cut, dt, [period], [zeta])
    # ODE at rtol 1e-11 read at 310 points per period, below the
    # peak by at most 1 - cos(pi / 12,400) = 3e-8 (plus the ground's bend,
    # none after the end): 1e-6 of the peak.
    assert p.sd_m[0, 0] == pytest.approx(ref_u, rel=1e-6)
    assert p.sv_m_s[0, 0] == pytest.approx(ref_v, rel=1e-6)
    assert p.sa_m_s2[0, 0] == pytest.approx(ref_a, rel=1e-6)
    # Cut short at the record's end, the peak is much lower (the bug):
    short = sdof_peaks(cut, dt, [period], [zeta], free_vibration=False)
    assert short.sd_m[0, 0] < 0.8 * ref_u


def test_the_free_vibration_equals_a_long_zero_padded_record(elcentro):
    # The first 3 s (ending at a non-zero sample), then padded with zeros
    # for ten periods: the same input, so the same peaks (the padded one
    # reads the free vibration at its samples and between them). 1e-6: the
    # padded record's between-sample reading (below 1e-5, here far less).
    acc, dt = elcentro
    cut = acc[:301]
    assert cut[-1] != 0.0
    periods = [0.5, 1.0, 3.1, 6.0]
    zetas = [0.0, 0.02, 0.1]
    padded = np.concatenate([cut, np.zeros(round(60.0 / dt))])
    a = sdof_peaks(cut, dt, periods, zetas)
    b = sdof_peaks(padded, dt, periods, zetas, free_vibration=False)
    np.testing.assert_allclose(a.sd_m, b.sd_m, rtol=1e-6)
    np.testing.assert_allclose(a.sv_m_s, b.sv_m_s, rtol=1e-6)
    np.testing.assert_allclose(a.sa_m_s2, b.sa_m_s2, rtol=1e-6)


def test_undamped_free_vibration_keeps_its_amplitude():
    # zeta = 0 after a ramp-and-release: u = 2 |eta_N| cos(...), the peak
    # after the end is the amplitude sqrt(u_N^2 + (v_N / omega)^2) exactly.
    acc = np.array([0.0, 1.0, 0.0])
    dt, period = 0.05, 2.0
    w = 2 * math.pi / period
    h = sdof_response(acc, dt, [period], [0.0])
    u_n, v_n = h.displacement_m[0, 0, -1], h.velocity_m_s[0, 0, -1]
    amplitude = math.hypot(u_n, v_n / w)
    p = sdof_peaks(acc, dt, [period], [0.0])
    # one closed form against another: round-off only
    assert p.sd_m[0, 0] == pytest.approx(amplitude, rel=1e-12)
    assert p.sv_m_s[0, 0] == pytest.approx(w * amplitude, rel=1e-12)


# --- 2. peaks between samples -------------------------------------------------


def test_spectrum_reads_short_periods_between_samples(elcentro):
    # T = 0.1 s, 2 %, dt = 0.01 s: 10 samples per period. The issue: 1.996 mm
    # at the samples against 2.067 mm for the continuous solution (-3.4 %).
    acc, dt = elcentro
    # (the first 6 s hold the peak of the whole record)
    ref_u, _, ref_a, _, _ = ode_peaks(acc[:600], dt, 0.1, 0.02, after_s=0.5)
    s = response_spectrum(acc[:600], dt, [0.1], [0.02])
    # ODE read at 400 points per period (at most 3e-5 low, plus the ground's
    # bend between its points, dt^2 PGA / 12,800 = 2e-8 m, 1e-5 of SD): 1e-4.
    assert s.sd_m[0, 0] == pytest.approx(ref_u, rel=1e-4)
    assert s.sa_m_s2[0, 0] == pytest.approx(ref_a, rel=1e-4)
    assert s.sd_m[0, 0] == pytest.approx(2.067e-3, abs=1e-6)  # the issue's figure


def test_spectrum_and_the_design_record_spectrum_agree(elcentro):
    # `spectrum` and `seismic --code record` read the same exact peaks:
    # within 0.2 % (the issue), here to round-off.
    acc, dt = elcentro
    periods = np.array([0.05, 0.1, 0.128, 0.3, 1.0, 3.1])
    for zeta in (0.02, 0.05, 0.16):
        s = response_spectrum(acc, dt, periods, [zeta])
        design = RecordSpectrum(acc, dt).sa(periods, zeta)
        np.testing.assert_allclose(design, s.psa_m_s2[0], rtol=1e-12)


def test_between_sample_peaks_against_a_fine_reference(elcentro):
    # The record refined 50x (the same piecewise-linear input) and read at
    # its samples only: a lower bound within 1 - cos(pi / 500) = 2e-5 (plus
    # the ground's bend, h^2 PGA / 8 at h = dt / 50: 4e-5 of the smallest SD
    # here) of the truth. The spectrum's values are exact responses at some
    # instant, so never above the truth: within [-2e-6 (its own Newton
    # residual), +1e-4] of the reference.
    acc, dt = elcentro
    acc = acc[:2000]
    periods = np.array([0.04, 0.1, 0.5, 2.0, 5.0])
    zetas = np.array([0.0, 0.05, 0.3])
    got = sdof_peaks(acc, dt, periods, zetas)
    m = 50
    fine = np.append(
        (acc[:-1, None] + np.diff(acc)[:, None] * np.arange(m) / m), acc[-1]
    )
    ref = sdof_peaks(
        fine.ravel() if fine.ndim > 1 else fine,
        dt / m,
        periods,
        zetas,
        sub_step=False,
        between_samples=False,
    )
    for a, b in (
        (got.sd_m, ref.sd_m),
        (got.sv_m_s, ref.sv_m_s),
        (got.sa_m_s2, ref.sa_m_s2),
    ):
        rel = a / b - 1
        assert np.all(rel >= -2e-6) and np.all(rel <= 1e-4), rel


# --- 4. the recursions without scipy.signal -----------------------------------


def lfilter_history(acc, dt, period, zeta):
    """Eq. (3) of physics/sdof.py run by lfilter (the former path)."""
    w = 2 * math.pi / period
    wd = w * math.sqrt(1 - zeta**2)
    lam = -zeta * w + 1j * wd
    psi0, psi1 = foh_weights(np.array([lam * dt]))
    beta = 0.5j / wd
    b = [beta * dt * psi1[0], beta * dt * psi0[0]]
    eta, _ = lfilter(b, [1.0, -np.exp(lam * dt)], acc, zi=[-b[0] * acc[0]])
    return 2 * eta.real, 2 * (lam * eta).real


def test_the_numpy_spectrum_matches_the_lfilter_path(elcentro):
    # Same recursion, two summations: the block scan against lfilter over
    # 5,372 steps. 1e-11 of the peak: both accumulate round-off (n eps, about
    # 1e-12 each) and the scan's block products.
    acc, dt = elcentro
    for period, zeta in ((0.05, 0.02), (0.5, 0.05), (2.0, 0.0), (8.0, 0.3)):
        u_ref, v_ref = lfilter_history(acc, dt, period, zeta)
        h = sdof_response(acc, dt, [period], [zeta])
        u, v = h.displacement_m[0, 0], h.velocity_m_s[0, 0]
        assert np.max(np.abs(u - u_ref)) <= 1e-11 * np.max(np.abs(u_ref))
        assert np.max(np.abs(v - v_ref)) <= 1e-11 * np.max(np.abs(v_ref))


def test_scan_rows_and_first_order_rows_match_lfilter():
    # Every row its own pole (undamped to strongly decaying and zero) and
    # initial state; lengths around the block. 1e-11 as above.
    rng = np.random.default_rng(3)
    radii = np.array([1.0, 1 - 1e-9, 0.999, 0.9, 0.5, 1e-3, 1e-12, 0.0])
    for n in (1, 2, 255, 256, 257, 3000):
        mu = radii * np.exp(1j * rng.uniform(-np.pi, np.pi, radii.size))
        b0 = rng.standard_normal(radii.size) + 1j * rng.standard_normal(radii.size)
        b1 = rng.standard_normal(radii.size) + 1j * rng.standard_normal(radii.size)
        zi = rng.standard_normal(radii.size) + 1j * rng.standard_normal(radii.size)
        x = rng.standard_normal((radii.size, n)) + 0j
        y, zf = first_order_rows(b0, b1, mu, x, zi)
        plain = scan_rows(mu, x)
        for r in range(radii.size):
            want, zfr = lfilter([b0[r], b1[r]], [1.0, -mu[r]], x[r], zi=[zi[r]])
            scale = max(float(np.max(np.abs(want))), 1e-300)
            assert np.max(np.abs(y[r] - want)) <= 1e-11 * scale
            assert abs(zf[r] - zfr[0]) <= 1e-11 * scale
            want0 = lfilter([1.0], [1.0, -mu[r]], x[r])
            assert np.max(np.abs(plain[r] - want0)) <= 1e-11 * max(
                float(np.max(np.abs(want0))), 1e-300
            )


@pytest.mark.parametrize(
    "argv",
    [
        ["spectrum", str(AT2), "--damping", "0.02,0.05,0.1"],
        [
            "simulate",
            str(ROOT / "configs" / "eli-np-platform.yaml"),
            "--ground",
            str(AT2),
        ],
    ],
)
def test_record_commands_do_not_import_scipy_signal(argv):
    code = (
        "import sys\n"
        "from eli_vib.cli import main\n"
        f"rc = main({argv!r})\n"
        "print(rc, 'scipy.signal' in sys.modules)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.splitlines()[-1]
    assert out == "0 False"


def test_a_long_run_is_the_same_as_a_short_one():
    # The former long-run path (lfilter above 2.5e6 samples x modes) is gone:
    # one recursion for every length. A run split into blocks of 7 and one
    # block of the whole length: the same to round-off (1e-12 of the peak).
    rng = np.random.default_rng(5)
    m = np.diag([1000.0, 1000.0, 1000.0, 300.0, 400.0, 500.0])
    a = rng.standard_normal((6, 6))
    k = a @ a.T * 1e5 + np.eye(6) * 1e6
    model = transient_model(m, k, zeta=0.03)
    ground = rng.standard_normal((2001, 3))
    one = simulate(model, 1e-3, 2000, ground_acceleration=ground, chunk=5000)
    many = simulate(model, 1e-3, 2000, ground_acceleration=ground, chunk=7)
    scale = np.max(np.abs(one.displacement.history))
    assert np.max(np.abs(one.displacement.history - many.displacement.history)) <= (
        1e-12 * scale
    )


# --- 6. absurd magnitudes: refused, never NaN ---------------------------------


@pytest.mark.parametrize(
    ("acc", "dt"),
    [([0.0, 1.0, -1.0, 0.0], 1e200), ([0.0, 1e150, -1e150, 0.0], 1e150)],
)
def test_an_overflowing_record_is_refused(acc, dt):
    with pytest.raises(OverflowError, match="beyond double precision"):
        response_spectrum(acc, dt, [0.0, 0.1, 1.0], [0.05])


def test_a_finite_huge_record_gives_finite_peaks():
    # 1e300 m/s^2 stays finite through the oscillators (u ~ a / omega^2)
    s = response_spectrum([0.0, 1e300, -1e300, 0.0], 0.01, [0.0, 0.1, 1.0], [0.05])
    assert np.all(np.isfinite(s.sd_m)) and np.all(np.isfinite(s.sa_m_s2))


def test_simulate_never_reports_a_sentinel_peak():
    # A response beyond double precision used to leave every peak at its
    # starting value, "-1 m at t = 0": now an error that says why.
    model = transient_model(np.eye(6) * 1e6, np.eye(6) * 1e9, zeta=0.05)
    ground = np.zeros((4, 3))
    ground[1, 2] = 1e308
    ground[2, 2] = -1e308
    with pytest.raises(OverflowError, match="beyond double precision"):
        simulate(model, 0.01, 3, ground_acceleration=ground, history=False)
    # a quiet DOF peaks at 0 (never -0 or -1) at t = 0
    r = simulate(model, 0.01, 3, ground_acceleration=ground / 1e300)
    assert r.displacement.peak[0] == 0.0 and not np.signbit(r.displacement.peak[0])
    assert np.all(r.displacement.peak >= 0)


# --- 3. base shear under heavy damping ----------------------------------------

MASS = 1000.0


def one_dof_z(period: float, zeta: float):
    """Four vertical springs and dampers at the corners: Z alone is a mode."""
    kz = MASS * (2 * math.pi / period) ** 2 / 4
    cz = 2 * zeta * math.sqrt(4 * kz * MASS) / 4
    positions = [[1.0, 0.6, 0.0], [-1.0, 0.6, 0.0], [-1.0, -0.6, 0.0], [1.0, -0.6, 0.0]]
    k = np.array([1e5, 1e5, kz])
    c = np.array([0.0, 0.0, cz])
    inertia = np.diag(MASS * np.array([1.0, 1.3, 1.6]) ** 2)
    return make_system(MASS, inertia, positions, k, c=c)


def test_record_base_shear_is_the_exact_inertia_force(elcentro):
    # T = 4 s, zeta = 0.3 (the issue: sqrt(1 + 4 zeta^2) is 26 % low here).
    # The floor's force is k u + c u' = -m (u'' + a_g) summed over the four
    # supports: m max |u'' + a_g| by the ODE, read at 10 points per step
    # (4,000 per period: 3e-7 of the peak at most low). The first 8 s hold
    # the peak of the whole record.
    acc, dt = elcentro
    acc = acc[:800]
    period, zeta = 4.0, 0.3
    system = one_dof_z(period, zeta)
    modal = analyse(system, Damping())
    case = SeismicCase({"Z": RecordSpectrum(acc, dt)}, {"code": "record"})
    r = seismic(modal, Damping(), case)
    _, _, ref_a, _, _ = ode_peaks(
        acc, dt, period, zeta, per_step=10, after_s=2 * period
    )
    assert r.base_shear_n[2] == pytest.approx(MASS * ref_a, rel=1e-5)
    psa = r.sa_m_s2["Z"][modal.modes.labels.index("Z")]
    approx = MASS * psa * math.sqrt(1 + 4 * zeta**2)
    assert approx < 0.8 * r.base_shear_n[2]  # the approximation it replaces


def test_heavy_damping_with_a_code_spectrum_is_warned():
    system = one_dof_z(1.0, 0.3)
    modal = analyse(system, Damping())
    ec8 = CodeSpectrum(3.0, 1.2, 0.15, 0.5, 2.0)
    r = seismic(modal, Damping(), SeismicCase({"Z": ec8}, {"code": "EC8"}))
    assert any("sqrt(1 + 4 zeta^2)" in w and "30 %" in w for w in r.warnings)
    light = analyse(one_dof_z(1.0, 0.05), Damping())
    r = seismic(light, Damping(), SeismicCase({"Z": ec8}, {"code": "EC8"}))
    assert not any("sqrt(1 + 4 zeta^2)" in w for w in r.warnings)


def test_a_table_scaled_on_its_rising_branch_is_warned():
    # A table at 5 % with its peak at 0.5 s; a 16 %-damped mode at 0.1 s is
    # on the rising branch: eta(16 %) / eta(5 %) = sqrt(10 / 21) = 0.690.
    table = TableSpectrum(np.array([0.0, 0.5, 4.0]), np.array([3.0, 7.5, 1.0]))
    modal = analyse(one_dof_z(0.1, 0.16), Damping())
    r = seismic(modal, Damping(), SeismicCase({"Z": table}, {"code": "CSV"}))
    (w,) = [w for w in r.warnings if "rising branch" in w]
    assert "0.69" in w and "31 % low" in w
    past_peak = analyse(one_dof_z(1.0, 0.16), Damping())
    r = seismic(past_peak, Damping(), SeismicCase({"Z": table}, {"code": "CSV"}))
    assert not any("rising branch" in w for w in r.warnings)


# --- 5. all supports at zero stiffness; 7. why a peak is unbounded ------------


def test_all_supports_at_zero_stiffness_give_unbounded_peaks_and_a_fail():
    system = one_dof_z(1.0, 0.05)
    zero = make_system(
        MASS, system.inertia, system.positions, np.zeros(3), c=system.c[0]
    )
    modal = analyse(zero, Damping())
    ec8 = CodeSpectrum(3.0, 1.2, 0.15, 0.5, 2.0)
    case = SeismicCase({"X": ec8, "Z": ec8}, {"code": "EC8"})
    r = seismic(modal, Damping(), case)
    assert np.isinf(r.relative_displacement[[0, 2]]).all()
    stroke = r.supports[zero.support_names[0]]["deformation"]
    assert np.isinf(stroke[[0, 2]]).all() and stroke[1] == 0.0  # Y not loaded
    limits = Limits(seismic=SeismicLimits(max_stroke=0.1))
    (res,) = seismic_checks(modal, limits, r)
    assert not res.passed
    assert (
        "unbounded (free modes" in res.detail and "which the floor moves" in res.detail
    )


def test_an_overflowing_peak_is_not_blamed_on_a_free_mode():
    # No mode is free; a spectrum of absurd magnitude overflows the
    # combination: the check fails and says why, not "a free mode".
    system = one_dof_z(1.0, 0.05)
    modal = analyse(system, Damping())
    huge = TableSpectrum(np.array([0.0, 10.0]), np.array([1e307, 1e307]))
    r = seismic(modal, Damping(), SeismicCase({"Z": huge}, {"code": "CSV"}))
    assert not r.rigid.any()
    assert "no mode is free" in why_unbounded(r)
    limits = Limits(seismic=SeismicLimits(max_stroke=0.1))
    (res,) = seismic_checks(modal, limits, r)
    assert not res.passed and "no mode is free" in res.detail


def test_zero_stiffness_from_the_command_line(tmp_path, capsys):
    # The fuzzer's case: every support at zero stiffness with a seismic:
    # section was "cannot reshape array of size 0" (exit 2) from seismic and
    # check. Now: unbounded peaks (exit 0) and a FAIL that says why (exit 1).
    text = (ROOT / "configs" / "eli-np-platform.yaml").read_text()
    old = "stiffness: {x: 8.0e8, y: 8.0e8, z: 1.37e9}"
    assert old in text
    f = tmp_path / "zero.yaml"
    f.write_text(text.replace(old, "stiffness: {x: 0, y: 0, z: 0}"))
    code, out, err = run_cli(["seismic", f, "--format", "json"], capsys)
    assert code == 0, err
    assert "reshape" not in err and "nan" not in out.lower()
    code, out, err = run_cli(
        ["check", f, "--limits", ROOT / "configs" / "limits-pass.yaml"], capsys
    )
    assert code == 1, err
    assert "seismic: support stroke (any axis)" in out
    assert "which the floor moves" in out


def test_a_coarse_simulate_step_is_warned_with_its_expected_error():
    # 4 samples per period of the highest mode (1 Hz, dt = 0.25 s): a peak
    # read at the samples is up to 1 - cos(pi / 4) = 29 % low.
    from eli_vib.analysis.simulate import _step_warnings

    w = 2 * math.pi * np.array([0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
    model = transient_model(np.eye(6), np.diag(w**2), zeta=0.02)
    (text,) = _step_warnings(model, tuple("ABCDEF"), 0.25)
    assert "4 samples per period of mode 6" in text and "up to 29 % low" in text
    assert _step_warnings(model, tuple("ABCDEF"), 0.01) == []


SOFT = """body: {{mass: 1000, radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}}}
supports:
  symmetric: {{a: 1.0, b: 0.6, h: 0.0, stiffness: {{x: 1.0e5, y: 1.0e5, z: {kz}}}}}
damping: {{ratio: 0.05}}
seismic:
  spectrum: {{code: record, file: first-3-s.csv}}
  directions: [Z]
"""


def test_the_issue_soft_platform_fails_its_stroke_limit(tmp_path, capsys, elcentro):
    # The issue's case end to end: a vertical period of 3.1 s under the first
    # 3 s of El Centro. `check` passed a 0.10 m stroke limit at 0.058 m while
    # `simulate` of the same record peaks after the record ends. Now the
    # record spectrum reads the free vibration, and seismic agrees with
    # simulate's peak for this one-mode case (within simulate's sampling of
    # a 3.1 s mode at dt = 0.01 s: 1 - cos(pi / 310) = 5e-5).
    acc, dt = elcentro
    n = round(3.0 / dt) + 1
    lines = ["time,acc (m/s2)"] + [f"{k * dt:.2f},{float(acc[k])!r}" for k in range(n)]
    (tmp_path / "first-3-s.csv").write_text("\n".join(lines) + "\n")
    period = 3.1
    kz = 1000 * (2 * math.pi / period) ** 2 / 4
    f = tmp_path / "soft.yaml"
    f.write_text(SOFT.format(kz=f"{kz:.12g}"))
    code, out, err = run_cli(["seismic", f, "--format", "json"], capsys)
    assert code == 0, err
    z = json.loads(out)["peaks"]["relative_displacement"]["Z"]["value"]
    sd = sdof_peaks(acc[:n], dt, [period], [0.05]).sd_m[0, 0]
    assert z == pytest.approx(sd, rel=1e-9)  # one mode, 100 % of the mass
    code, out, err = run_cli(
        [
            "simulate",
            f,
            "--ground",
            tmp_path / "first-3-s.csv",
            "--ground-axis",
            "Z",
            "--duration",
            "12",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    peak = json.loads(out)["peaks"]["relative_displacement"]["Z"]
    assert peak["time_s"] > 3.0  # after the record
    assert peak["value"] == pytest.approx(sd, rel=1e-4)
    limits = tmp_path / "limits.yaml"
    limits.write_text("limits:\n  seismic:\n    stroke: {max: 0.10}\n")
    code, out, err = run_cli(["check", f, "--limits", limits], capsys)
    assert code == (1 if sd > 0.10 else 0), (out, err)
