"""Design checks against analytic answers, each at its boundary."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import make_system
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis.modal import analyse
from eli_vib.checks import (
    AvoidBand,
    CheckResult,
    GroundCheck,
    HumanCheck,
    Limits,
    ModeLimit,
    ground_response,
    run_checks,
    sort_for_report,
)
from eli_vib.design import Damping
from eli_vib.physics import criteria


def with_damping(result, damping):
    """The same modal result with other damping (a fresh response model)."""
    return dataclasses.replace(result, damping=damping)


CORNERS = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)
M = 1000.0
J = np.diag([300.0, 400.0, 500.0])
A, B = 1.0, 0.6
KX, KY, KZ = 2.0e5, 3.0e5, 1.0e6

# A value this far inside or outside a limit: far above the ~1e-15 rounding of
# the closed forms below, far below any physical difference.
EPS = 1e-9


def two_pi(f):
    return 2.0 * np.pi * f


def plane_system(k=(KX, KY, KZ), c=(0.0, 0.0, 0.0), m=M, inertia=J, h=0.0):
    """Four identical supports at (+-A, +-B, -h), identity rotations.

    With h = 0 all six DOF decouple:
    f_X = sqrt(4 kx/m), f_Y = sqrt(4 ky/m), f_Z = sqrt(4 kz/m),
    f_phi_x = sqrt(4 kz B^2/Jx), f_phi_y = sqrt(4 kz A^2/Jy),
    f_phi_z = sqrt(4 (kx B^2 + ky A^2)/Jz), each over 2 pi.
    """
    pos = np.column_stack([CORNERS * [A, B], np.full(4, -h)])
    return make_system(m, inertia, pos, list(k), c=np.asarray(c, dtype=float))


def closed_form_hz(k=(KX, KY, KZ), m=M, inertia=J):
    kx, ky, kz = k
    jx, jy, jz = np.diag(inertia)
    return {
        "X": math.sqrt(4 * kx / m) / (2 * math.pi),
        "Y": math.sqrt(4 * ky / m) / (2 * math.pi),
        "Z": math.sqrt(4 * kz / m) / (2 * math.pi),
        "phi_x": math.sqrt(4 * kz * B**2 / jx) / (2 * math.pi),
        "phi_y": math.sqrt(4 * kz * A**2 / jy) / (2 * math.pi),
        "phi_z": math.sqrt(4 * (kx * B**2 + ky * A**2) / jz) / (2 * math.pi),
    }


def by_name(results: list[CheckResult], name: str) -> CheckResult:
    found = [r for r in results if r.name == name]
    assert len(found) == 1, [r.name for r in results]
    return found[0]


def mode_index(result, label: str) -> int:
    return result.modes.labels.index(label) + 1


# --------------------------------------------------------------------------
# frequency limits
# --------------------------------------------------------------------------


def test_closed_forms_hold_for_the_plane_layout():
    r = analyse(plane_system())
    expected = closed_form_hz()
    for j, lab in enumerate(r.modes.labels):
        # 1e-12: decoupled 1x1 blocks, only rounding.
        assert r.modes.frequency_hz[j] == pytest.approx(expected[lab], rel=1e-12)


@pytest.mark.parametrize(("factor", "passed"), [(1 - EPS, True), (1 + EPS, False)])
def test_frequency_min_at_boundary(factor, passed):
    r = analyse(plane_system())
    f = closed_form_hz()
    lowest = min(f.values())  # f_X
    limit = lowest * factor
    res = run_checks(r, Limits(frequency_min_hz=limit))
    assert len(res) == 6 and all(x.kind == "frequency" for x in res)
    x = by_name(res, f"frequency: mode {mode_index(r, 'X')} (X)")
    assert x.passed is passed
    assert x.limit == limit
    # margin = (value - limit) / limit; 1e-6 relative on a margin of ~1e-9.
    assert x.margin == pytest.approx((f["X"] - limit) / limit, rel=1e-6, abs=1e-15)
    # The detail prints value and limit with enough digits to tell them apart.
    assert ("above" if passed else "below") + " the 4.50158" in x.detail
    value_text, limit_text = (
        x.detail.split(" at ")[1].split(" Hz is ")[0],
        x.detail.split(" the ")[1].split(" Hz")[0],
    )
    assert value_text != limit_text
    assert float(limit_text) == pytest.approx(limit, rel=1e-8)
    # every other mode is well above
    assert all(o.passed for o in res if o is not x)


@pytest.mark.parametrize(("factor", "passed"), [(1 + EPS, True), (1 - EPS, False)])
def test_frequency_max_at_boundary(factor, passed):
    r = analyse(plane_system())
    f = closed_form_hz()
    top_label = max(f, key=f.get)
    limit = f[top_label] * factor
    res = run_checks(r, Limits(frequency_min_hz=1.0, frequency_max_hz=limit))
    x = by_name(res, f"frequency: mode 6 ({top_label})")
    assert x.passed is passed
    # With both bounds the binding one (smaller margin) is reported.
    assert x.limit == limit
    assert "above the 1 Hz minimum" in x.detail
    assert sum(not o.passed for o in res) == (0 if passed else 1)


def test_frequency_limit_of_zero_has_no_margin():
    r = analyse(plane_system())
    res = run_checks(r, Limits(frequency_min_hz=0.0))
    assert all(x.passed and x.margin is None and x.limit == 0.0 for x in res)


def test_free_modes_fail_the_frequency_band_unless_allowed():
    # Vertical springs only: X, Y and phi_z are free (0 Hz rigid-body modes):
    # the platform can slide away, and a design gate must say so.
    r = analyse(plane_system(k=(0.0, 0.0, KZ)))
    res = run_checks(r, Limits(frequency_min_hz=1.0))
    free = [x for x in res if not x.passed]
    assert len(free) == 3 and len(res) == 6
    assert {x.detail.split(":")[0] for x in free} == {
        "free in X",
        "free in Y",
        "free in phi_z",
    }
    assert all(x.value == 0.0 and x.margin is None for x in free)


def test_free_modes_are_skipped_when_allowed_and_a_mode_limit_on_one_fails():
    # Vertical springs only: X, Y and phi_z are free (0 Hz rigid-body modes).
    r = analyse(plane_system(k=(0.0, 0.0, KZ)))
    assert r.modes.rigid.sum() == 3
    res = run_checks(
        r,
        Limits(
            frequency_allow_free=True,
            frequency_min_hz=1.0,
            separation_min_ratio=1.0,
            decoupling_min_energy=0.5,
            modes=(ModeLimit(mode=1, label=None, min_hz=1.0, max_hz=None),),
        ),
    )
    freq = [x for x in res if x.kind == "frequency"]
    assert len(freq) == 3 and all(x.passed for x in freq)
    assert {x.name.split("(")[1].rstrip(")") for x in freq} == {"Z", "phi_x", "phi_y"}
    assert len([x for x in res if x.kind == "separation"]) == 2
    assert len([x for x in res if x.kind == "decoupling"]) == 3
    (ml,) = [x for x in res if x.kind == "mode"]
    assert not ml.passed and ml.value == 0.0
    assert "free (rigid-body) mode at 0 Hz" in ml.detail


# --------------------------------------------------------------------------
# particular modes
# --------------------------------------------------------------------------


@pytest.mark.parametrize(("factor", "passed"), [(1 - EPS, True), (1 + EPS, False)])
def test_mode_limit_by_label_at_boundary(factor, passed):
    r = analyse(plane_system())
    fz = closed_form_hz()["Z"]
    res = run_checks(
        r, Limits(modes=(ModeLimit(None, "Z", min_hz=fz * factor, max_hz=None),))
    )
    (x,) = res
    j = mode_index(r, "Z")
    assert x.name == f"mode: Z (mode {j})" and x.kind == "mode"
    assert x.passed is passed
    assert x.value == pytest.approx(fz, rel=1e-12)  # rounding only


@pytest.mark.parametrize(("factor", "passed"), [(1 + EPS, True), (1 - EPS, False)])
def test_mode_limit_by_index_upper_bound(factor, passed):
    r = analyse(plane_system())
    f1 = r.modes.frequency_hz[0]
    (x,) = run_checks(
        r, Limits(modes=(ModeLimit(1, None, min_hz=None, max_hz=f1 * factor),))
    )
    assert x.name == f"mode: mode 1 ({r.modes.labels[0]})"
    assert x.passed is passed
    assert ("below" if passed else "above") in x.detail and "maximum" in x.detail


def test_mode_limit_missing_mode_or_label_fails_without_exception():
    r = analyse(plane_system())
    res = run_checks(
        r,
        Limits(
            modes=(
                ModeLimit(7, None, 1.0, None),
                ModeLimit(None, "X+phi_y", 1.0, None),
            )
        ),
    )
    assert [x.passed for x in res] == [False, False]
    assert res[0].detail == "mode 7 does not exist: the platform has 6 modes"
    assert res[1].detail.startswith("no mode is labelled 'X+phi_y' (modes: 1 (X)")
    assert res[0].value is None and res[1].margin is None


COUPLED_K, COUPLED_H = (1.0e6, 1.0e6, 2.0e5), 1.0
"""Supports 1 m below the CM, stiff sideways: strongly coupled rocking modes."""


def test_mode_label_exact_then_by_dof_set():
    r = analyse(plane_system(k=COUPLED_K, h=COUPLED_H))
    labels = r.modes.labels
    # The (X, phi_y) pair: energy fractions (e, 1 - e) and (1 - e, e), so the
    # two labels name the same DOF in opposite order.
    assert "X+phi_y" in labels and "phi_y+X" in labels
    j = labels.index("phi_y+X")
    res = run_checks(
        r,
        Limits(
            modes=(
                ModeLimit(None, "phi_y+X", 0.1, None),  # exact: one mode
                ModeLimit(None, "phi_y + X", 0.1, None),  # as a set: two modes
                ModeLimit(None, "phi_z", 0.1, None),
            )
        ),
    )
    assert res[0].passed and res[0].name == f"mode: phi_y+X (mode {j + 1})"
    assert not res[1].passed
    both = sorted([labels.index("X+phi_y") + 1, j + 1])
    assert res[1].detail == (
        f"label 'phi_y + X' matches modes {both[0]}, {both[1]}: "
        "select the mode by index"
    )
    assert res[2].passed


# --------------------------------------------------------------------------
# avoid bands, separation, decoupling
# --------------------------------------------------------------------------


@pytest.mark.parametrize(("factor", "passed"), [(1 - EPS, True), (1 + EPS, False)])
def test_avoid_band_at_boundary(factor, passed):
    r = analyse(plane_system())
    fz = closed_form_hz()["Z"]
    fa = 24.5
    distance = abs(fz - fa) / fa
    band = AvoidBand("cooling pump", fa, margin=distance * factor)
    res = run_checks(r, Limits(avoid=(band,)))
    assert len(res) == 6  # one per (band, elastic mode)
    j = mode_index(r, "Z")
    x = by_name(res, f"avoid: cooling pump 24.5 Hz, mode {j} (Z)")
    assert x.passed is passed
    # value = |f - fa| / fa; 1e-12: closed form, rounding only.
    assert x.value == pytest.approx(distance, rel=1e-12)
    assert x.limit == band.margin
    assert ("outside" if passed else "inside") in x.detail


def test_separation_at_boundary():
    r = analyse(plane_system())
    f = sorted(closed_form_hz().items(), key=lambda kv: kv[1])
    ratios = [f[i + 1][1] / f[i][1] for i in range(5)]
    smallest = min(ratios)
    i = ratios.index(smallest)
    for factor, passed in ((1 - EPS, True), (1 + EPS, False)):
        res = run_checks(r, Limits(separation_min_ratio=smallest * factor))
        assert len(res) == 5
        x = by_name(res, f"separation: modes {i + 1}-{i + 2}")
        assert x.passed is passed
        # 1e-12: ratio of two closed forms, rounding only.
        assert x.value == pytest.approx(smallest, rel=1e-12)
        assert sum(not o.passed for o in res) == (0 if passed else 1)


def test_decoupling_at_boundary_of_a_coupled_rocking_mode():
    kx, _, kz = COUPLED_K
    h = COUPLED_H
    r = analyse(plane_system(k=COUPLED_K, h=h))
    # (X, phi_y) block: K = [[4kx, -4kx h], [-4kx h, 4kx h^2 + 4kz A^2]],
    # M = diag(m, Jy). Eigenvector of lambda: v = [-K_Xp, K_XX - lambda m].
    kxx, kxp, kpp = 4 * kx, -4 * kx * h, 4 * kx * h**2 + 4 * kz * A**2
    jy = J[1, 1]
    lam = np.roots([M * jy, -(kxx * jy + kpp * M), kxx * kpp - kxp**2])
    lam_low = float(min(lam.real))
    v = np.array([-kxp, kxx - lam_low * M])
    ex = M * v[0] ** 2 / (M * v[0] ** 2 + jy * v[1] ** 2)
    assert 0.6 < ex < 0.9  # really coupled
    share = max(ex, 1 - ex)
    j = int(np.argmin(np.abs(r.modes.omega**2 - lam_low))) + 1
    for factor, passed in ((1 - EPS, True), (1 + EPS, False)):
        res = run_checks(r, Limits(decoupling_min_energy=share * factor))
        x = next(o for o in res if o.name.startswith(f"decoupling: mode {j} ("))
        assert x.passed is passed
        # 1e-10: a 2x2 eigenproblem through Cholesky, rounding only.
        assert x.value == pytest.approx(share, rel=1e-10)
        assert "of the kinetic energy" in x.detail


# --------------------------------------------------------------------------
# static checks
# --------------------------------------------------------------------------


@pytest.mark.parametrize(("factor", "passed"), [(1 + EPS, True), (1 - EPS, False)])
def test_max_deflection_at_boundary(factor, passed):
    r = analyse(plane_system())
    delta = M * STANDARD_GRAVITY / (4 * KZ)  # uniform sag, no rotation
    (x,) = run_checks(r, Limits(max_deflection=delta * factor))
    assert x.kind == "static" and x.passed is passed
    # 1e-12: 6x6 solve of a diagonal system, rounding only.
    assert x.value == pytest.approx(delta, rel=1e-12)


def offset_system():
    """Vertical springs in rows at x = 0.5 and 1.5 m: the CM is outside.

    Statics: near row (x = 0.5) carries 3W/2, far row -W/2, i.e. 3W/4 and -W/4
    per support; u_z = -R/kz gives Z = -5W/(4kz) at the CM (the largest).
    """
    pos = np.array([[0.5, B, 0], [0.5, -B, 0], [1.5, B, 0], [1.5, -B, 0]])
    return make_system(M, J, pos, [0.0, 0.0, KZ])


def test_max_deflection_names_the_worst_point():
    r = analyse(offset_system())
    w = M * STANDARD_GRAVITY
    (x,) = run_checks(r, Limits(max_deflection=1.0))
    # 1e-9: minimum-norm solve with free directions, rounding only.
    assert x.value == pytest.approx(5 * w / (4 * KZ), rel=1e-9)
    assert "at the CM" in x.detail


def test_no_tension_per_support():
    r = analyse(offset_system())
    w = M * STANDARD_GRAVITY
    res = run_checks(r, Limits(no_tension=True))
    assert [x.name for x in res] == [f"tension: support s{i}" for i in range(4)]
    assert [x.passed for x in res] == [True, True, False, False]
    for x, rz in zip(res, [3 * w / 4, 3 * w / 4, -w / 4, -w / 4], strict=True):
        assert x.value == pytest.approx(rz, rel=1e-9)  # statics, rounding only
        assert x.limit == 0.0 and x.margin is None
    assert "in tension under gravity" in res[2].detail


def test_no_tension_at_boundary():
    # Rows at x = 0 and 1: the x = 1 row carries exactly zero -> passes.
    pos = np.array([[0.0, B, 0], [0.0, -B, 0], [1.0, B, 0], [1.0, -B, 0]])
    r = analyse(make_system(M, J, pos, [0.0, 0.0, KZ]))
    res = run_checks(r, Limits(no_tension=True))
    assert all(x.passed for x in res)
    # rounding only: the zero reaction comes out within 1e-9 W
    assert abs(res[2].value) < 1e-9 * M * STANDARD_GRAVITY


def test_static_checks_fail_without_equilibrium():
    # Horizontal springs only: gravity pushes along a free direction.
    r = analyse(plane_system(k=(KX, KY, 0.0)))
    assert r.static_deflection is None
    res = run_checks(r, Limits(max_deflection=1e-3, no_tension=True))
    assert [x.kind for x in res] == ["static", "tension"]
    for x in res:
        assert not x.passed and x.value is None and x.margin is None
        assert x.detail.startswith("no static equilibrium under gravity")


# --------------------------------------------------------------------------
# ground-borne vibration
# --------------------------------------------------------------------------


def t_1dof(f_hz, k, c, m=M):
    """Ground-to-mass transmissibility of a 1-DOF base-excited oscillator."""
    w = two_pi(np.asarray(f_hz, dtype=float))
    return (k + 1j * w * c) / (k - m * w**2 + 1j * w * c)


def ground_check(
    bands, level, *, axes=("z",), point_axes=("z",), method, r=None, criterion="VC-E"
):
    bands = np.atleast_1d(np.asarray(bands, dtype=float))
    return GroundCheck(
        point="laser_head",
        r=np.zeros(3) if r is None else np.asarray(r, dtype=float),
        ground_axes=axes,
        bands_hz=bands,
        ground_rms={g: np.broadcast_to(level, bands.shape).copy() for g in axes},
        criterion=criterion,
        point_axes=point_axes,
        method=method,
    )


CZ = 800.0  # support damper along z [N s/m]


@pytest.mark.parametrize(("factor", "passed"), [(1 - 1e-6, True), (1 + 1e-6, False)])
def test_ground_band_centre_equals_one_dof_transmissibility(factor, passed):
    # Point at the CM of the plane layout: ground z drives only the Z bounce.
    r = analyse(plane_system(c=(0.0, 0.0, CZ)))
    band = criteria.third_octave_bands(8.0, 8.0)  # nominal 8, exact 7.943 Hz
    fc = float(band.centres_hz[0])
    t = abs(t_1dof(fc, 4 * KZ, 4 * CZ))
    limit = float(criteria.criterion_velocity_rms("VC-E", 8.0))
    level = limit / t * factor
    res = run_checks(
        r, Limits(ground=(ground_check(8.0, level, method="band-centre"),))
    )
    (x,) = res
    assert x.name == "ground: laser_head z (VC-E)" and x.kind == "ground"
    # 1e-10: modal superposition vs the closed form, rounding only.
    assert x.value == pytest.approx(level * t, rel=1e-10)
    assert x.limit == limit
    assert x.passed is passed
    assert "in the 8 Hz band" in x.detail and "VC-E" in x.detail


def test_ground_other_axes_see_nothing_at_the_cm():
    r = analyse(plane_system(c=(0.0, 0.0, CZ)))
    chk = ground_check(
        [4.0, 8.0], 1e-6, point_axes=("x", "y", "z"), method="band-centre"
    )
    res = run_checks(r, Limits(ground=(chk,)))
    assert [x.name for x in res] == [f"ground: laser_head {a} (VC-E)" for a in "xyz"]
    # exact decoupling of the symmetric layout: zero up to rounding
    assert res[0].value < 1e-20 and res[1].value < 1e-20 and res[0].passed


ZETA = 1e-3


def light_zeta_system(fn=10.2):
    """Plane layout whose Z bounce sits inside the 10 Hz band (8.9-11.2 Hz)."""
    kz = two_pi(fn) ** 2 * M / 4
    return analyse(plane_system(k=(KX, KY, kz))), kz


def reference_band_rms(fn, kz, zeta, band_nominal, level):
    """Mean of |T_1dof|² over the band by adaptive quadrature."""
    b = criteria.third_octave_bands(band_nominal, band_nominal)
    fl, fu = float(b.lower_hz[0]), float(b.upper_hz[0])
    c = 2 * zeta * two_pi(fn) * M  # modal damping on the relative motion
    val, _ = integrate.quad(
        lambda f: abs(t_1dof(f, 4 * kz, c)) ** 2,
        fl,
        fu,
        points=[fn],
        limit=500,
        epsabs=0.0,
        epsrel=1e-12,
    )
    return level * math.sqrt(val / (fu - fl)), (fl, fu, c)


def test_ground_band_integrated_resolves_a_light_resonance():
    fn = 10.2
    r, kz = light_zeta_system(fn)
    level = 1e-7
    ref, (fl, fu, c) = reference_band_rms(fn, kz, ZETA, 10.0, level)
    chk = ground_check(10.0, level, method="band-integrated")
    damping = Damping(zeta=ZETA)
    got = ground_response(with_damping(r, damping), chk).velocity_rms[0, 0]
    # 2e-5: trapezoid error of the resonance-aware pieces (~5e-6 at 64
    # points per piece) against adaptive quadrature (1e-12).
    assert got == pytest.approx(ref, rel=2e-5)
    # ... and it converges at second order: twice the points, a quarter of
    # the error (3.5x allows for the log spacing not being exactly uniform).
    errs = [
        abs(
            ground_response(with_damping(r, damping), chk, n_sub=n).velocity_rms[0, 0]
            - ref
        )
        for n in (32, 64, 127)
    ]
    assert errs[0] > 3.5 * errs[1] > 3.5**2 * errs[2]

    # The plain 64-point band grid is not enough here, and a uniform grid
    # converges towards the same value as it is refined.
    def t2(f):
        return np.abs(t_1dof(f, 4 * kz, c)) ** 2

    fc = math.sqrt(fl * fu)
    errors = [
        abs(criteria.band_response_rms(t2, fc, fl, fu, level, n_sub=n) - ref) / ref
        for n in (64, 512, 4096, 32768)
    ]
    assert errors[0] > 0.1  # 16 % at 64 points
    assert errors == sorted(errors, reverse=True) and errors[-1] < 1e-6


def test_ground_band_integrated_with_structural_damping():
    fn, eta = 10.2, 2e-3
    r, kz = light_zeta_system(fn)
    chk = ground_check(10.0, 1e-7, method="band-integrated")
    got = ground_response(with_damping(r, Damping(eta=eta)), chk).velocity_rms[0, 0]
    b = criteria.third_octave_bands(10.0, 10.0)
    fl, fu = float(b.lower_hz[0]), float(b.upper_hz[0])
    ks = 4 * kz * (1 + 1j * eta)

    def t2(f):
        return abs(ks / (ks - M * two_pi(f) ** 2)) ** 2

    val, _ = integrate.quad(
        t2, fl, fu, points=[fn], limit=500, epsabs=0.0, epsrel=1e-12
    )
    # 2e-5: as above, trapezoid on the pieces vs adaptive quadrature.
    assert got == pytest.approx(1e-7 * math.sqrt(val / (fu - fl)), rel=2e-5)


@pytest.mark.parametrize("method", ["band-integrated", "band-centre"])
def test_ground_undamped_resonance_inside_a_band_is_unbounded(method):
    fn = 10.2
    r, _ = light_zeta_system(fn)  # no damping at all
    chk = ground_check([4.0, 10.0, 20.0], 1e-9, method=method)
    (x,) = run_checks(r, Limits(ground=(chk,)))
    j = mode_index(r, "Z")
    assert not x.passed and x.value == math.inf and x.margin is None
    assert x.detail == (
        f"undamped resonance at 10.2 Hz (mode {j}) inside the 10 Hz band: "
        "response unbounded"
    )


@pytest.mark.parametrize("method", ["band-integrated", "band-centre"])
def test_ground_undamped_resonance_in_a_quiet_band_is_bounded(method):
    # f_Z on the exact 10 Hz centre (the response there is inf), but the
    # floor is still in that band: zero response, not nan.
    r, _ = light_zeta_system(10.0)
    chk = GroundCheck(
        "laser_head",
        np.zeros(3),
        ("z",),
        np.array([4.0, 10.0]),
        {"z": np.array([1e-9, 0.0])},
        "VC-E",
        ("z",),
        method,
    )
    got = ground_response(r, chk)
    assert got.velocity_rms[0, 1] == 0.0 and got.undamped_mode[0, 1] == -1
    assert np.isfinite(got.velocity_rms[0, 0])


def test_ground_undamped_resonance_not_excited_is_bounded():
    r, _ = light_zeta_system(10.2)
    # ground x drives X only; the point's z motion does not see it.
    chk = ground_check(10.0, 1e-6, axes=("x",), method="band-integrated")
    (x,) = run_checks(r, Limits(ground=(chk,)))
    assert x.passed and x.value == 0.0


def test_ground_undamped_outside_the_band_is_finite():
    fn = 10.2
    r, kz = light_zeta_system(fn)
    b = criteria.third_octave_bands(12.5, 12.5)  # 11.2-14.1 Hz: fn is below
    fl, fu = float(b.lower_hz[0]), float(b.upper_hz[0])
    got = ground_response(r, ground_check(12.5, 1.0, method="band-integrated"))
    val, _ = integrate.quad(
        lambda f: abs(t_1dof(f, 4 * kz, 0.0)) ** 2, fl, fu, epsabs=0.0, epsrel=1e-12
    )
    # 2e-5: pieces graded from the distance to fn (trapezoid, ~3e-6) vs
    # adaptive quadrature.
    exact = math.sqrt(val / (fu - fl))
    assert got.velocity_rms[0, 0] == pytest.approx(exact, rel=2e-5)
    assert got.undamped_mode[0, 0] == -1


def test_ground_axes_add_incoherently():
    # h > 0 couples X and phi_y, so ground x moves an off-centre point in z.
    r = analyse(plane_system(c=(500.0, 500.0, CZ), h=0.4))
    bands = [4.0, 8.0, 16.0]
    point = [0.8, 0.0, 0.0]
    damping = Damping(zeta=0.02)

    def v(axes):
        chk = ground_check(bands, 1e-6, axes=axes, method="band-integrated", r=point)
        return ground_response(with_damping(r, damping), chk).velocity_rms[0]

    vx, vz, both = v(("x",)), v(("z",)), v(("x", "z"))
    assert np.all(vx > 0) and np.all(vz > 0)
    # 1e-12: the same numbers combined, rounding only.
    np.testing.assert_allclose(both, np.hypot(vx, vz), rtol=1e-12)


def test_ground_bands_outside_the_curve_range_are_ignored():
    r = analyse(plane_system(c=(0.0, 0.0, CZ)))
    chk = ground_check([63.0, 80.0, 100.0], 1e-7, method="band-centre")
    got = ground_response(r, chk)
    np.testing.assert_array_equal(got.bands_hz, [63.0, 80.0])  # VC-E: 1-80 Hz
    (x,) = run_checks(r, Limits(ground=(chk,)))
    assert "worst of 2 bands" in x.detail
    none = ground_check([100.0, 125.0], 1e-7, method="band-centre")
    (y,) = run_checks(r, Limits(ground=(none,)))
    assert not y.passed and y.value is None
    assert y.detail == "no ground band lies inside the VC-E range 1-80 Hz"


def test_ground_worst_band_is_reported():
    r = analyse(plane_system(c=(0.0, 0.0, CZ)))
    fz = closed_form_hz()["Z"]  # 10.07 Hz: the 10 Hz band is the worst
    (x,) = run_checks(
        r, Limits(ground=(ground_check([2.0, 10.0, 40.0], 1e-7, method="band-centre"),))
    )
    t = abs(t_1dof(10.0, 4 * KZ, 4 * CZ))
    assert 9 < fz < 11
    assert x.value == pytest.approx(1e-7 * t, rel=1e-10)  # rounding only
    assert "in the 10 Hz band" in x.detail


def test_ground_check_rejects_a_non_band_frequency():
    r = analyse(plane_system(c=(0.0, 0.0, CZ)))
    with pytest.raises(ValueError, match="30 Hz is not a one-third-octave band"):
        ground_response(r, ground_check(30.0, 1e-7, method="band-centre"))


# --------------------------------------------------------------------------
# human comfort
# --------------------------------------------------------------------------


def human(weighting, f_hz, load, max_aw, r=None, purpose="comfort"):
    return HumanCheck(
        point="seat",
        r=np.zeros(3) if r is None else np.asarray(r, dtype=float),
        frequency_hz=f_hz,
        load=np.asarray(load, dtype=complex),
        ground=None,
        weighting=weighting,
        max_aw=max_aw,
        purpose=purpose,
    )


@pytest.mark.parametrize(("factor", "passed"), [(1 + 1e-6, True), (1 - 1e-6, False)])
def test_human_wk_vertical_force_at_the_cm(factor, passed):
    r = analyse(plane_system(c=(0.0, 0.0, CZ)))
    f, fz_amp = 6.3, 2000.0
    w = two_pi(f)
    amp = w**2 * abs(fz_amp / (4 * KZ - M * w**2 + 1j * w * 4 * CZ))
    aw = float(criteria.weighting_magnitude("Wk", f)) * amp / math.sqrt(2)
    chk = human("Wk", f, [0, 0, fz_amp, 0, 0, 0], aw * factor)
    (x,) = run_checks(r, Limits(human=(chk,)))
    assert x.name == "human: seat (Wk, 6.3 Hz)" and x.kind == "human"
    # 1e-10: modal superposition vs the closed form, rounding only.
    assert x.value == pytest.approx(aw, rel=1e-10)
    assert x.passed is passed
    assert f"ISO 2631-1 Annex C: {criteria.comfort_reaction(aw)}" in x.detail


def test_human_total_value_and_wd_for_a_horizontal_force():
    r = analyse(plane_system(c=(300.0, 0.0, CZ)))
    f, fx_amp = 3.0, 500.0
    w = two_pi(f)
    amp_x = w**2 * abs(fx_amp / (4 * KX - M * w**2 + 1j * w * 4 * 300.0))
    awx = float(criteria.weighting_magnitude("Wd", f)) * amp_x / math.sqrt(2)
    load = [fx_amp, 0, 0, 0, 0, 0]
    checks = (
        human("Wd", f, load, 10.0),
        human("total", f, load, 10.0),
        human("total", f, load, 10.0, purpose="health"),
    )
    res = run_checks(r, Limits(human=checks))
    # Point at the CM of the decoupled layout: Fx moves only X.
    assert res[0].value == pytest.approx(awx, rel=1e-10)  # rounding only
    # Comfort: a_v = a_wx (ISO 2631-1 8.2.3, k = 1 on a seat surface) ...
    assert res[1].value == pytest.approx(awx, rel=1e-10)
    assert "Annex C" in res[1].detail
    # ... health: a_v = 1.4 a_wx (7.2.3), not read on the comfort scale.
    assert res[2].value == pytest.approx(1.4 * awx, rel=1e-10)
    assert "health" in res[2].detail and "Annex C" not in res[2].detail


def test_human_undamped_resonance_is_unbounded():
    r = analyse(plane_system())
    fz = closed_form_hz()["Z"]
    (x,) = run_checks(r, Limits(human=(human("Wk", fz, [0, 0, 100.0, 0, 0, 0], 1.0),)))
    assert not x.passed and x.value == math.inf and x.margin is None
    assert "unbounded" in x.detail


# --------------------------------------------------------------------------
# report order and input validation
# --------------------------------------------------------------------------


def test_sort_for_report_puts_failures_first_and_keeps_order():
    mk = [
        CheckResult(f"c{i}", p, 1.0, 1.0, 0.0, "", "frequency")
        for i, p in enumerate([True, False, True, False])
    ]
    assert [x.name for x in sort_for_report(mk)] == ["c1", "c3", "c0", "c2"]


POSITIVE = st.floats(0.05, 50.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(
    lo=POSITIVE,
    hi=POSITIVE,
    ratio=st.floats(1.0, 2.0),
    share=st.floats(0.3, 1.0),
    fa=POSITIVE,
    margin=st.floats(0.01, 0.5),
    sag=st.floats(1e-4, 1e-2),
)
def test_margin_sign_agrees_with_pass(lo, hi, ratio, share, fa, margin, sag):
    # Invariant of every check kind: positive margin <=> passing.
    r = analyse(plane_system(k=COUPLED_K, h=COUPLED_H))
    limits = Limits(
        frequency_min_hz=lo,
        frequency_max_hz=hi,
        modes=(ModeLimit(2, None, lo, hi),),
        avoid=(AvoidBand("pump", fa, margin),),
        separation_min_ratio=ratio,
        decoupling_min_energy=share,
        max_deflection=sag,
    )
    for x in run_checks(r, limits):
        assert x.margin is not None
        assert x.passed is (x.margin >= 0), x


def test_run_checks_without_limits_is_empty():
    assert run_checks(analyse(plane_system()), Limits()) == []


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: ModeLimit(None, None, 1.0, None), "exactly one of mode and label"),
        (lambda: ModeLimit(0, None, 1.0, None), "1-based"),
        (lambda: ModeLimit(1, None, None, None), "min_hz and/or max_hz"),
        (lambda: AvoidBand("pump", 10.0, 0.0), "margin must be > 0"),
        (
            lambda: ground_check(8.0, 1e-7, axes=("w",), method="band-centre"),
            "ground_axes must be distinct axes",
        ),
        (lambda: ground_check(8.0, 1e-7, method="peak"), "unknown method"),
        (lambda: human("Wx", 5.0, np.zeros(6), 1.0), "unknown weighting"),
    ],
)
def test_bad_check_definitions_raise(make, message):
    with pytest.raises(ValueError, match=message):
        make()
