"""Check verdicts at their exact boundary and against hand references (issue 15 section 6).

The platform is the plane layout (four supports at (+-A, +-B, 0), all six
DOF decoupled), whose natural frequencies and transmissibilities are closed
forms; the criterion values and the ISO 2631 weightings are computed here
from ``docs``' reference formulas (``/work/shared/reference/criteria.md``),
not read from :mod:`eli_vib.physics.criteria`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import make_system

from eli_vib.analysis.modal import analyse
from eli_vib.checks import (
    AvoidBand,
    GroundCheck,
    HumanCheck,
    Limits,
    ModeLimit,
    ground_response,
    run_checks,
)
from eli_vib.checks.specs import ModePair
from eli_vib.checks.vibration import human_response
from eli_vib.physics import criteria

M = 1000.0
J = np.diag([300.0, 400.0, 500.0])
A, B = 1.0, 0.6
CORNERS = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)


def plane(k=(2.0e5, 3.0e5, 1.0e6), c=(0.0, 0.0, 0.0)):
    pos = np.column_stack([CORNERS * [A, B], np.zeros(4)])
    return make_system(M, J, pos, list(k), c=np.asarray(c, dtype=float))


def by_name(results, name):
    found = [r for r in results if r.name == name]
    assert len(found) == 1, [r.name for r in results]
    return found[0]


# ---------------------------------------------------------------------------
# exactly at a limit passes (the limits are inclusive)
# ---------------------------------------------------------------------------


def test_avoid_margin_exactly_at_the_distance_passes():
    r = analyse(plane())
    f = r.modes.frequency_hz
    fa = 24.5
    j = int(np.argmin(np.abs(f - fa)))
    distance = abs(float(f[j]) - fa) / fa  # the check's own arithmetic, exactly
    res = run_checks(r, Limits(avoid=(AvoidBand("pump", fa, distance),)))
    x = by_name(res, f"avoid: pump 24.5 Hz, mode {j + 1} ({r.modes.labels[j]})")
    assert x.value == distance and x.passed and x.margin == 0.0
    assert "outside" in x.detail


def test_separation_exactly_at_the_ratio_passes():
    r = analyse(plane())
    f = r.modes.frequency_hz
    ratios = [float(f[i + 1] / f[i]) for i in range(5)]
    i = int(np.argmin(ratios))
    res = run_checks(r, Limits(separation_min_ratio=ratios[i]))
    x = by_name(res, f"separation: modes {i + 1}-{i + 2}")
    assert x.value == ratios[i] and x.passed
    pair = ModePair((i + 1, i + 2), ratios[i])
    (y,) = run_checks(r, Limits(separations=(pair,)))
    assert y.value == ratios[i] and y.passed


def test_human_value_exactly_at_the_limit_passes():
    r = analyse(plane(c=(0.0, 0.0, 800.0)))
    chk = HumanCheck(
        point="seat",
        r=np.zeros(3),
        frequency_hz=6.3,
        load=np.array([0, 0, 2000.0, 0, 0, 0], dtype=complex),
        ground=None,
        weighting="Wk",
        max_aw=1.0,
    )
    value, _ = human_response(r, chk)
    at = HumanCheck(**{**chk.__dict__, "max_aw": value})
    (x,) = run_checks(r, Limits(human=(at,)))
    assert x.value == value and x.passed and x.margin == 0.0


def test_ground_value_exactly_at_the_limit_passes(monkeypatch):
    # No floor level makes level * |T| round to the limit exactly, so the
    # band response is the real one with its velocity set to the limit: the
    # verdict alone is under test (v <= limit passes).
    from eli_vib.checks import vibration

    r = analyse(plane(c=(0.0, 0.0, 800.0)))
    chk = GroundCheck(
        "head",
        np.zeros(3),
        ("z",),
        np.array([4.0, 8.0]),
        {"z": np.array([1e-7, 1e-7])},
        "VC-E",
        ("z",),
        "band-centre",
    )
    real = ground_response(r, chk)
    at_limit = dataclasses.replace(real, velocity_rms=real.limit_rms[None, :].copy())
    monkeypatch.setattr(vibration, "ground_response", lambda *a, **k: at_limit)
    (x,) = run_checks(r, Limits(ground=(chk,)))
    limit = float(real.limit_rms[0])
    assert x.value == limit and x.limit == limit
    assert x.passed and x.margin == 0.0 and "within" in x.detail


# ---------------------------------------------------------------------------
# which mode a limit names
# ---------------------------------------------------------------------------


def test_mode_six_of_six_is_checked_not_missing():
    r = analyse(plane())
    f6 = float(np.max(r.modes.frequency_hz))
    res = run_checks(r, Limits(modes=(ModeLimit(6, None, f6, None),)))
    (x,) = res
    assert x.value == f6 and x.passed
    assert x.name == f"mode: mode 6 ({r.modes.labels[5]})"
    (y,) = run_checks(r, Limits(modes=(ModeLimit(7, None, 1.0, None),)))
    assert not y.passed and "mode 7 does not exist: the platform has 6 modes" in (
        y.detail
    )


def test_a_named_pair_with_a_free_mode_fails():
    # kx = ky = 0: X, Y and phi_z are free (modes 1-3 at 0 Hz).
    r = analyse(plane(k=(0.0, 0.0, 1.0e6)))
    assert r.modes.rigid.sum() == 3
    (x,) = run_checks(r, Limits(separations=(ModePair((1, 4), 1.2),)))
    assert not x.passed and x.value is None
    assert "free 0 Hz mode" in x.detail
    (y,) = run_checks(r, Limits(separations=(ModePair((4, 1), 1.2),)))
    assert not y.passed and y.value is None


# ---------------------------------------------------------------------------
# ground: the governing band, the nominal centre, mode 1 unbounded
# ---------------------------------------------------------------------------


def vc_a_um_s(f_hz):
    """VC-A [um/s]: 50 from 8 Hz, 50 * 8 / f from 4 to 8 Hz, 100 below 4 Hz.

    The reference's constant acceleration from 4 to 8 Hz, held at its 4 Hz
    value below (the package's documented choice).
    """
    return 50.0 * 8.0 / max(f_hz, 4.0) if f_hz < 8.0 else 50.0


def transmissibility(f_hz, k, c, m=M):
    w = 2 * math.pi * f_hz
    return abs((k + 1j * w * c) / (k - m * w**2 + 1j * w * c))


def test_governing_band_is_the_largest_ratio_to_a_sloped_criterion():
    kz, cz = 1.0e6, 800.0
    r = analyse(plane(c=(0.0, 0.0, cz)))
    bands = criteria.third_octave_bands(2.0, 10.0)
    centres = {2.0: float(bands.centres_hz[0]), 10.0: float(bands.centres_hz[-1])}
    want_um = {2.0: 80.0, 10.0: 45.0}  # 80/100 = 0.8 at 2 Hz, 45/50 = 0.9 at 10 Hz
    levels = np.array(
        [
            1e-6 * want_um[f] / transmissibility(centres[f], 4 * kz, 4 * cz)
            for f in (2.0, 10.0)
        ]
    )
    chk = GroundCheck(
        "head",
        np.zeros(3),
        ("z",),
        np.array([2.0, 10.0]),
        {"z": levels},
        "VC-A",
        ("z",),
        "band-centre",
    )
    got = ground_response(r, chk)
    # 1e-10: modal superposition vs the one-DOF closed form, rounding only
    np.testing.assert_allclose(got.velocity_rms[0], [80e-6, 45e-6], rtol=1e-10)
    want = [vc_a_um_s(2.0) * 1e-6, 50e-6]  # 100 and 50 um/s
    np.testing.assert_allclose(got.limit_rms, want, rtol=1e-15)  # one rounding
    (x,) = run_checks(r, Limits(ground=(chk,)))
    assert x.passed
    assert "in the 10 Hz band" in x.detail
    assert x.value == pytest.approx(45e-6, rel=1e-10)  # rounding only
    assert x.limit == pytest.approx(50e-6, rel=1e-15)
    assert x.margin == pytest.approx(0.1, rel=1e-9)  # (50 - 45) / 50


def test_criterion_is_read_at_the_nominal_band_centre():
    r = analyse(plane(c=(0.0, 0.0, 800.0)))
    chk = GroundCheck(
        "head",
        np.zeros(3),
        ("z",),
        np.array([5.0, 8.0]),
        {"z": np.array([1e-7, 1e-7])},
        "VC-A",
        ("z",),
        "band-centre",
    )
    got = ground_response(r, chk)
    # VC-A: 50 um/s at the 8 Hz band (exact centre 7.943 Hz would give 50.36),
    # 80 um/s at the 5 Hz band (exact 5.012 Hz would give 79.81)
    np.testing.assert_allclose(
        got.limit_rms, [vc_a_um_s(5.0) * 1e-6, 50e-6], rtol=1e-15
    )
    np.testing.assert_array_equal(got.bands_hz, [5.0, 8.0])


def test_an_undamped_resonance_of_mode_1_in_a_band_is_unbounded():
    # Stiff horizontally: the bounce Z (10.07 Hz) is mode 1 and sits in the
    # 10 Hz band (8.91-11.2 Hz); no damping at all.
    r = analyse(plane(k=(2.0e7, 2.0e7, 1.0e6)))
    assert r.modes.labels[0] == "Z"
    fz = math.sqrt(4 * 1.0e6 / M) / (2 * math.pi)
    chk = GroundCheck(
        "head",
        np.zeros(3),
        ("z",),
        np.array([4.0, 10.0]),
        {"z": np.array([1e-9, 1e-9])},
        "VC-E",
        ("z",),
        "band-integrated",
    )
    got = ground_response(r, chk)
    assert got.undamped_mode[0].tolist() == [-1, 0]
    (x,) = run_checks(r, Limits(ground=(chk,)))
    assert not x.passed and x.value == math.inf and x.margin is None
    assert x.detail == (
        f"undamped resonance at {fz:.4g} Hz (mode 1) inside the 10 Hz band: "
        "response unbounded"
    )


# ---------------------------------------------------------------------------
# ISO 2631 weightings from the reference formulas
# ---------------------------------------------------------------------------

# (f1, f2, f3, f4, Q4, f5, Q5, f6, Q6) from the reference table
WEIGHTINGS = {
    "Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": (0.4, 100.0, 2.0, 2.0, 0.63, None, None, None, None),
    "Wm": (0.7943, 100.0, 5.684, 5.684, 0.5, None, None, None, None),
}


def weighting_by_hand(name, f_hz):
    f1, f2, f3, f4, q4, f5, q5, f6, q6 = WEIGHTINGS[name]
    s = 2j * math.pi * f_hz
    w1, w2, w3, w4 = (2 * math.pi * x for x in (f1, f2, f3, f4))
    q = 1 / math.sqrt(2)
    hh = 1 / (1 + w1 / (q * s) + (w1 / s) ** 2)
    hl = 1 / (1 + s / (q * w2) + (s / w2) ** 2)
    ht = (1 + s / w3) / (1 + s / (q4 * w4) + (s / w4) ** 2)
    hs = 1.0
    if f5 is not None:
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        hs = (1 + s / (q5 * w5) + (s / w5) ** 2) / (1 + s / (q6 * w6) + (s / w6) ** 2)
        hs *= (w5 / w6) ** 2
    return hh * hl * ht * hs


@pytest.mark.parametrize("name", ["Wk", "Wd", "Wm"])
def test_weightings_against_the_reference_cascade(name):
    f = np.array([0.5, 1.0, 2.5, 4.0, 6.3, 10.0, 16.0, 31.5, 80.0])
    want = np.array([weighting_by_hand(name, x) for x in f])
    # 1e-12: the same rational functions evaluated in another order
    np.testing.assert_allclose(criteria.weighting(name, f), want, rtol=1e-12)
    np.testing.assert_allclose(
        criteria.weighting_magnitude(name, f), np.abs(want), rtol=1e-12
    )


def test_wk_meets_the_published_check_value():
    # ISO 8041-1 check value |Wk(6.31 Hz)| ~ 1.054 (three decimals published)
    assert abs(weighting_by_hand("Wk", 6.31)) == pytest.approx(1.054, abs=5e-4)
    assert float(criteria.weighting_magnitude("Wk", 6.31)) == pytest.approx(
        1.054, abs=5e-4
    )


def test_human_value_with_a_weighting_by_hand():
    kz, cz = 1.0e6, 800.0
    r = analyse(plane(c=(0.0, 0.0, cz)))
    f, fz = 6.3, 2000.0
    w = 2 * math.pi * f
    amp = w**2 * abs(fz / (4 * kz - M * w**2 + 1j * w * 4 * cz))
    aw = abs(weighting_by_hand("Wk", f)) * amp / math.sqrt(2)
    chk = HumanCheck(
        "seat",
        np.zeros(3),
        f,
        np.array([0, 0, fz, 0, 0, 0], dtype=complex),
        None,
        "Wk",
        10.0,
    )
    (x,) = run_checks(r, Limits(human=(chk,)))
    # 1e-10: modal superposition and the weighting cascade, rounding only
    assert x.value == pytest.approx(aw, rel=1e-10)


@pytest.mark.parametrize("f", [0.0, -8.0, math.inf, math.nan])
def test_a_frequency_that_is_no_band_is_not_a_band_centre(f):
    assert criteria.is_band_centre(f) is False


def test_band_centres_within_two_percent():
    # 8 Hz nominal (exact 7.943): 0.7 % off; 8.2 Hz is 3.2 % off
    assert criteria.is_band_centre(8.0) and criteria.is_band_centre(7.943)
    assert not criteria.is_band_centre(8.2)
    assert criteria.is_band_centre(1.0) and criteria.is_band_centre(0.8)


def test_bands_outside_the_criterion_are_counted_in_the_detail():
    r = analyse(plane(c=(0.0, 0.0, 800.0)))

    def check(bands):
        return GroundCheck(
            "head",
            np.zeros(3),
            ("z",),
            np.array(bands),
            {"z": np.full(len(bands), 1e-7)},
            "VC-E",
            ("z",),
            "band-centre",
        )

    (x,) = run_checks(r, Limits(ground=(check([63.0, 80.0, 100.0]),)))
    assert x.detail.endswith(
        "(worst of 2 bands, band-centre; 1 band outside VC-E's 1-80 Hz range not "
        "compared)"
    )
    (y,) = run_checks(r, Limits(ground=(check([8.0, 16.0]),)))
    assert y.detail.endswith("(worst of 2 bands, band-centre)")
    none = ground_response(r, check([100.0, 125.0]))
    assert none.bands_hz.shape == (0,) and none.limit_rms.shape == (0,)
    assert none.velocity_rms.shape == none.undamped_mode.shape == (1, 0)
    assert none.undamped_hz.shape == (1, 0)


@pytest.mark.parametrize(
    ("weighting", "f_hz", "outside"),
    [
        ("Wk", 6.3, None),
        ("Wk", 100.0, "0.5-80"),
        ("Wm", 0.8, "1-80"),
        ("total", 4.0, None),
    ],
)
def test_the_nominal_range_note_only_outside_the_weighting_range(
    weighting, f_hz, outside
):
    # ranges from the reference: Wk and Wd 0.5-80 Hz, Wm 1-80 Hz
    r = analyse(plane(c=(300.0, 300.0, 800.0)))
    chk = HumanCheck(
        "seat",
        np.zeros(3),
        f_hz,
        np.array([100.0, 0, 2000.0, 0, 0, 0], dtype=complex),
        None,
        weighting,
        10.0,
    )
    (x,) = run_checks(r, Limits(human=(chk,)))
    note = f"Hz is outside the weighting's nominal {outside} Hz range"
    assert (note in x.detail) is (outside is not None), x.detail
    assert ("outside the weighting" in x.detail) is (outside is not None)


def test_vibration_total_value_defaults_to_the_comfort_factors():
    # ISO 2631-1 8.2.3: k = 1, 1, 1 on a seat surface; 0.3, 0.4, 1.2 -> 1.3
    assert float(criteria.vibration_total_value(0.3, 0.4, 1.2)) == pytest.approx(
        1.3, rel=1e-15
    )
    # health (7.2.3): 1.4 on x and y; sqrt(0.42^2 + 0.56^2 + 1.2^2)
    got = float(criteria.vibration_total_value(0.3, 0.4, 1.2, 1.4, 1.4, 1.0))
    assert got == pytest.approx(math.sqrt(0.42**2 + 0.56**2 + 1.2**2), rel=1e-15)


def test_the_first_band_of_a_criterion_is_compared():
    # VC-E spans the 1 to 80 Hz bands: the 1 Hz band is inside
    r = analyse(plane(c=(0.0, 0.0, 800.0)))
    chk = GroundCheck(
        "head",
        np.zeros(3),
        ("z",),
        np.array([1.0, 2.0]),
        {"z": np.array([1e-7, 1e-7])},
        "VC-E",
        ("z",),
        "band-centre",
    )
    got = ground_response(r, chk)
    np.testing.assert_array_equal(got.bands_hz, [1.0, 2.0])
