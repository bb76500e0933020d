"""Tests for eli_vib.criteria: bands, curves, band response, ISO weightings."""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate, signal

from eli_vib.physics import criteria as c

UM = 1e-6  # µm/s -> m/s

# --------------------------------------------------------------------------
# One-third-octave bands
# --------------------------------------------------------------------------

NOMINAL_1_TO_100 = [
    1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8,
    10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80, 100,
]  # fmt: skip


def test_nominal_labels_1_to_100_hz() -> None:
    bands = c.third_octave_bands(1.0, 100.0)
    # Labels are built from exact integers, so they must equal the printed values.
    assert bands.nominal_hz.tolist() == NOMINAL_1_TO_100


def test_nominal_labels_are_decade_shifted() -> None:
    low = c.third_octave_bands(0.1, 0.8).nominal_hz.tolist()
    high = c.third_octave_bands(1000.0, 8000.0).nominal_hz.tolist()
    assert low == [0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8]
    assert high == [1000, 1250, 1600, 2000, 2500, 3150, 4000, 5000, 6300, 8000]


def test_band_centres_and_edges() -> None:
    bands = c.third_octave_bands(1.0, 100.0)
    n = np.arange(-30, -9)  # 1 Hz is n = -30, 100 Hz is n = -10
    # rtol: a few ulps of rounding in the power of ten.
    np.testing.assert_allclose(bands.centres_hz, 1000.0 * 10.0 ** (n / 10), rtol=1e-14)
    # Edge ratio is one third of an octave in base 10: 10^0.1.
    np.testing.assert_allclose(bands.upper_hz / bands.lower_hz, 10**0.1, rtol=1e-14)
    # Centre is the geometric mean of the edges.
    np.testing.assert_allclose(
        np.sqrt(bands.lower_hz * bands.upper_hz), bands.centres_hz, rtol=1e-14
    )
    # Adjacent bands share an edge (rounding only).
    np.testing.assert_allclose(bands.upper_hz[:-1], bands.lower_hz[1:], rtol=1e-14)
    # Nominal labels are within 1 % of the exact centres (worst: 1.6 vs 1.585 Hz).
    assert np.all(np.abs(bands.nominal_hz / bands.centres_hz - 1.0) < 0.01)


def test_band_selection_uses_nearest_band() -> None:
    # 1 to 80 Hz is the VC range: 20 bands; exact 80 Hz centre is 79.4 Hz.
    assert len(c.third_octave_bands(1.0, 80.0).centres_hz) == 20
    # A limit inside a band selects that band.
    assert c.third_octave_bands(9.5, 10.5).nominal_hz.tolist() == [10.0]


@pytest.mark.parametrize(
    ("f_min", "f_max", "message"),
    [
        (0.0, 10.0, "f_min_hz must be > 0 Hz, got 0.0"),
        (10.0, 1.0, "f_max_hz (1.0) must be >= f_min_hz (10.0)"),
        (math.nan, 10.0, "band limits must be finite"),
    ],
)
def test_band_limits_rejected(f_min: float, f_max: float, message: str) -> None:
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        c.third_octave_bands(f_min, f_max)


# --------------------------------------------------------------------------
# Criterion curves
# --------------------------------------------------------------------------

VALID_CURVES = (
    "VC-A, VC-B, VC-C, VC-D, VC-E, VC-F, VC-G, NIST-A, "
    "workshop, office, residential-day, operating-theatre"
)


def test_curve_names() -> None:
    assert ", ".join(c.curve_names()) == VALID_CURVES


@pytest.mark.parametrize(
    ("name", "um_s", "uin_s"),
    [
        ("VC-A", 50, 2000),
        ("VC-B", 25, 1000),
        ("VC-C", 12.5, 500),
        ("VC-D", 6.25, 250),
        ("VC-E", 3.12, 125),
        ("VC-F", 1.56, 62.5),
        ("VC-G", 0.78, 31),
    ],
)
def test_vc_plateau_levels(name: str, um_s: float, uin_s: float) -> None:
    # Exact: the registry stores the tabulated µm/s values.
    v = c.criterion_velocity_rms(name, [8.0, 10.0, 31.5, 80.0])
    np.testing.assert_allclose(v, um_s * UM, rtol=1e-15)
    # Cross-check against the µin/s column to catch typos: the metric values
    # are rounded conversions of it (worst case VC-A, 1968.5 vs 2000, 1.6 %).
    assert um_s / 0.0254 == pytest.approx(uin_s, rel=0.02)


def test_vc_e_at_10_hz() -> None:
    assert c.criterion_velocity_rms("VC-E", 10.0) == pytest.approx(3.12e-6, rel=1e-15)


@pytest.mark.parametrize(("name", "v8_um_s"), [("VC-A", 50.0), ("VC-B", 25.0)])
def test_vc_a_b_relaxed_below_8_hz(name: str, v8_um_s: float) -> None:
    f = np.array([4.0, 5.0, 6.3, 7.9])
    # Constant acceleration between 4 and 8 Hz: v = v8 * 8 / f (rounding only).
    np.testing.assert_allclose(
        c.criterion_velocity_rms(name, f), v8_um_s * UM * 8.0 / f, rtol=1e-14
    )
    # Below 4 Hz the 4 Hz value is held (documented choice).
    np.testing.assert_allclose(
        c.criterion_velocity_rms(name, [1.0, 2.0, 3.15]), 2 * v8_um_s * UM, rtol=1e-15
    )


def test_vc_a_at_4_hz() -> None:
    assert c.criterion_velocity_rms("VC-A", 4.0) == pytest.approx(
        50e-6 * 8 / 4, rel=1e-15
    )


@pytest.mark.parametrize(("name", "ug"), [("VC-A", 260.0), ("VC-B", 130.0)])
def test_vc_a_b_constant_acceleration_level(name: str, ug: float) -> None:
    f = np.linspace(4.0, 7.99, 9)
    accel = 2 * np.pi * f * c.criterion_velocity_rms(name, f) / 9.80665
    # Constant acceleration across 4-8 Hz (rounding only).
    np.testing.assert_allclose(accel, accel[0], rtol=1e-13)
    # The reference says "about 260 µg" (130 µg): two significant figures,
    # so +-5 µg (+-2.5 µg); computed 256 µg (128 µg).
    assert accel[0] / 1e-6 == pytest.approx(ug, abs=ug / 52)


def test_nist_a() -> None:
    f_low = np.array([1.0, 5.0, 10.0, 19.9])
    # Constant 25 nm RMS displacement below 20 Hz: v = 2 pi f d (rounding only).
    np.testing.assert_allclose(
        c.criterion_velocity_rms("NIST-A", f_low), 2 * np.pi * f_low * 25e-9, rtol=1e-14
    )
    # 3.1 µm/s from 20 to 100 Hz.
    np.testing.assert_allclose(
        c.criterion_velocity_rms("NIST-A", [20.0, 50.0, 100.0]), 3.1e-6, rtol=1e-15
    )


def test_nist_a_meets_at_20_hz() -> None:
    below = float(c.criterion_velocity_rms("NIST-A", np.nextafter(20.0, 0.0)))
    at = float(c.criterion_velocity_rms("NIST-A", 20.0))
    # 2 pi * 20 Hz * 25 nm = 3.14 µm/s meets the 3.1 µm/s plateau only to
    # the two significant figures 3.1 is printed with (+-0.05 µm/s).
    assert below == pytest.approx(3.1416e-6, rel=1e-4)
    assert at == 3.1e-6
    assert abs(below - at) < 0.05e-6


def test_human_occupancy_curves() -> None:
    for name, um_s in [
        ("workshop", 800),
        ("office", 400),
        ("residential-day", 200),
        ("operating-theatre", 100),
    ]:
        # Exact: tabulated values.
        np.testing.assert_allclose(
            c.criterion_velocity_rms(name, [1.0, 8.0, 80.0]), um_s * UM, rtol=1e-15
        )


def test_confirmed_flags_follow_reference() -> None:
    unconfirmed = {n for n, curve in c.CURVES.items() if not curve.confirmed}
    assert unconfirmed == {
        "VC-A", "VC-B", "workshop", "office", "residential-day", "operating-theatre",
    }  # fmt: skip
    # Range upper end 80 vs 100 Hz is marked *confirm* for the VC curves.
    assert not any(c.CURVES[n].range_confirmed for n in ("VC-C", "VC-G"))


def test_curve_ranges() -> None:
    assert c.curve_range_hz("VC-E") == (1.0, 80.0)
    assert c.curve_range_hz("NIST-A") == (1.0, 100.0)


def test_criterion_shape_is_preserved() -> None:
    assert c.criterion_velocity_rms("VC-A", 10.0).shape == ()
    assert c.criterion_velocity_rms("VC-A", np.ones((2, 3))).shape == (2, 3)


def test_unknown_curve_message() -> None:
    expected = f"unknown curve 'VC-Z' (valid: {VALID_CURVES})"
    with pytest.raises(ValueError) as info:
        c.criterion_velocity_rms("VC-Z", 10.0)
    assert str(info.value) == expected
    with pytest.raises(ValueError) as info:
        c.curve_range_hz("VC-Z")
    assert str(info.value) == expected


@pytest.mark.parametrize("f", [0.0, -1.0, math.nan, math.inf])
def test_criterion_rejects_bad_frequency(f: float) -> None:
    with pytest.raises(ValueError, match=r"^f_hz must be finite and > 0$"):
        c.criterion_velocity_rms("VC-C", [10.0, f])


# --------------------------------------------------------------------------
# Band response
# --------------------------------------------------------------------------


def _sdof_t2(fn_hz: float, zeta: float) -> Callable[[np.ndarray], np.ndarray]:
    """|T|² of base excitation of a damped single-DOF oscillator."""

    def t2(f: np.ndarray) -> np.ndarray:
        r = f / fn_hz
        return (1 + (2 * zeta * r) ** 2) / ((1 - r**2) ** 2 + (2 * zeta * r) ** 2)

    return t2


@pytest.mark.parametrize("method", ["band-centre", "band-integrated"])
def test_band_response_exact_for_constant_t(method: str) -> None:
    bands = c.third_octave_bands(1.0, 100.0)
    ground = np.linspace(1e-6, 2e-6, bands.centres_hz.size)
    out = c.band_response_rms(
        lambda f: np.full_like(f, 9.0),
        bands.centres_hz,
        bands.lower_hz,
        bands.upper_hz,
        ground,
        method=method,
    )
    # |T| = 3 exactly; rounding only (sum of the trapezoid panels).
    np.testing.assert_allclose(out, 3.0 * ground, rtol=1e-13)


def test_band_integrated_accepts_scalar_t2() -> None:
    out = c.band_response_rms(lambda f: 4.0, 10.0, 8.9, 11.2, 1e-6)
    assert out == pytest.approx(2e-6, rel=1e-13)  # rounding only


def test_trapezoid_in_f_is_exact_for_linear_t2() -> None:
    # Mean of |T|² = f over [a, b] is (a + b) / 2; the trapezoid rule in f is
    # exact for a linear integrand whatever the grid (rounding only).
    out = c.band_response_rms(lambda f: f, 10.0, 8.0, 12.0, 1.0, n_sub=7)
    assert out == pytest.approx(np.sqrt(10.0), rel=1e-13)


def _resonant_band_reference(fn_hz: float, zeta: float, lo: float, hi: float) -> float:
    t2 = _sdof_t2(fn_hz, zeta)
    integral, _ = integrate.quad(
        lambda f: float(t2(np.asarray(f))), lo, hi, points=[fn_hz],
        epsabs=0.0, epsrel=1e-12, limit=500,
    )  # fmt: skip
    return math.sqrt(integral / (hi - lo))


def test_band_integrated_converges_for_resonance() -> None:
    # Sharp resonance (zeta = 1 %) near the top of the 10 Hz band (8.91-11.22 Hz).
    fn, zeta = 10.8, 0.01
    bands = c.third_octave_bands(10.0, 10.0)
    args = (bands.centres_hz, bands.lower_hz, bands.upper_hz, 1.0)
    ref = _resonant_band_reference(fn, zeta, bands.lower_hz[0], bands.upper_hz[0])
    t2 = _sdof_t2(fn, zeta)
    errors = [
        abs(float(c.band_response_rms(t2, *args, n_sub=n)[0]) / ref - 1.0)
        for n in (64, 128, 256, 512)
    ]
    # The default 64-point grid is within 1 % of the adaptive-quadrature value.
    assert errors[0] < 0.01
    # Trapezoid rule is second order: each doubling cuts the error about 4x
    # (factor 3 allows for the resonance not being resolved asymptotically yet).
    for coarse, fine in itertools.pairwise(errors):
        assert fine < coarse / 3
    # Band-centre misses the resonance badly.
    centre = float(c.band_response_rms(t2, *args, method="band-centre")[0])
    assert abs(centre / ref - 1.0) > 10 * errors[0]


@given(
    scale=st.floats(1e-9, 1e-3),
    zeta=st.floats(0.005, 0.5),
    fn=st.floats(1.0, 100.0),
)
def test_band_response_is_linear_in_ground(
    scale: float, zeta: float, fn: float
) -> None:
    bands = c.third_octave_bands(1.0, 100.0)
    t2 = _sdof_t2(fn, zeta)
    unit = c.band_response_rms(
        t2, bands.centres_hz, bands.lower_hz, bands.upper_hz, 1.0
    )
    scaled = c.band_response_rms(
        t2, bands.centres_hz, bands.lower_hz, bands.upper_hz, scale
    )
    # Linear in ground RMS; rounding only.
    np.testing.assert_allclose(scaled, scale * unit, rtol=1e-12)
    # |T|² > 0 everywhere for a damped oscillator, so every band responds.
    assert np.all(unit > 0)


def test_band_response_errors() -> None:
    t2 = _sdof_t2(10.0, 0.05)
    with pytest.raises(ValueError) as info:
        c.band_response_rms(t2, 10.0, 8.9, 11.2, 1.0, method="centre")
    assert str(info.value) == (
        "unknown method 'centre' (valid: band-centre, band-integrated)"
    )
    with pytest.raises(ValueError, match=r"^n_sub must be >= 2, got 1$"):
        c.band_response_rms(t2, 10.0, 8.9, 11.2, 1.0, n_sub=1)
    with pytest.raises(ValueError, match=r"0 < lower_hz < upper_hz"):
        c.band_response_rms(t2, 10.0, 11.2, 8.9, 1.0)
    with pytest.raises(ValueError, match=r"^ground_rms must be finite and >= 0$"):
        c.band_response_rms(t2, 10.0, 8.9, 11.2, -1.0)
    with pytest.raises(ValueError, match=r"negative or NaN"):
        c.band_response_rms(lambda f: -f, 10.0, 8.9, 11.2, 1.0)


# --------------------------------------------------------------------------
# ISO 2631 weightings
# --------------------------------------------------------------------------

PARAMS: dict[str, tuple[Any, ...]] = {
    # name: (f1, f2, f3, f4, Q4, f5, Q5, f6, Q6) from reference/criteria.md.
    "Wk": (0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": (0.4, 100, 2.0, 2.0, 0.63, None, None, None, None),
    "Wm": (0.7943, 100, 5.684, 5.684, 0.5, None, None, None, None),
}


def _poly(*coefficients: float) -> np.ndarray:
    return np.array(coefficients, dtype=float)


def _polynomial_weighting(name: str, f_hz: np.ndarray) -> np.ndarray:
    """Independent evaluation: H as polynomials in s, through scipy.signal.freqs."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6 = PARAMS[name]
    w1, w2, w3, w4 = (2 * np.pi * f for f in (f1, f2, f3, f4))
    q = 1 / np.sqrt(2)
    # Multiply each stage's numerator and denominator by the power of s
    # or w that clears its fractions (as printed in the reference).
    num = np.polymul(_poly(1, 0, 0), _poly(w2**2))
    den = np.polymul(_poly(1, w1 / q, w1**2), _poly(1, w2 / q, w2**2))
    num = np.polymul(num, _poly(w4**2 / w3, w4**2))
    den = np.polymul(den, _poly(1, w4 / q4, w4**2))
    if f5 is not None:
        w5, w6 = 2 * np.pi * f5, 2 * np.pi * f6
        num = np.polymul(num, _poly(1 / w5**2, 1 / (q5 * w5), 1) * (w5 / w6) ** 2)
        den = np.polymul(den, _poly(1 / w6**2, 1 / (q6 * w6), 1))
    _, h = signal.freqs(num, den, worN=2 * np.pi * f_hz)
    return h


@pytest.mark.parametrize("name", ["Wk", "Wd", "Wm"])
def test_weighting_matches_polynomial_form(name: str) -> None:
    f = np.geomspace(0.1, 400.0, 200)
    # Two evaluation orders of the same rational function: rounding only.
    np.testing.assert_allclose(
        c.weighting(name, f), _polynomial_weighting(name, f), rtol=1e-10
    )


def test_wk_published_check_value() -> None:
    # ISO 8041-1 value 1.054 carries three decimals: half a unit in the last place.
    assert abs(float(c.weighting_magnitude("Wk", 6.31)) - 1.054) <= 0.0005


@pytest.mark.parametrize("name", ["Wk", "Wd", "Wm"])
def test_low_frequency_asymptote(name: str) -> None:
    """Well below f1 only Hh departs from its DC value: |H| ~ (f/f1)² * Hs(0).

    Hs(0) = (w5/w6)², Hl(0) = Ht(0) = 1. Corrections are of relative order
    (f/f_corner)² (imaginary first-order terms enter |.| squared), about
    1e-5 at f = 1e-3 Hz for the lowest corner f1 = 0.4 Hz.
    """
    f1, *_, f5, _q5, f6, _q6 = PARAMS[name]
    step = 1.0 if f5 is None else (f5 / f6) ** 2
    f = np.array([1e-3, 2e-3])
    mag = c.weighting_magnitude(name, f)
    np.testing.assert_allclose(mag, (f / f1) ** 2 * step, rtol=1e-4)
    slope = np.log(mag[1] / mag[0]) / np.log(2.0)
    assert slope == pytest.approx(2.0, abs=1e-4)


@pytest.mark.parametrize("name", ["Wk", "Wd", "Wm"])
def test_high_frequency_asymptote(name: str) -> None:
    """Well above f2: Hl ~ (w2/s)², Ht ~ w4²/(w3 s), Hs -> 1, so slope -3.

    |H| ~ (f2/f)² * f4²/(f3 f). Corrections are of relative order
    (f_corner/f)², about 1e-6 at f = 1e5 Hz for the highest corner f2.
    """
    _f1, f2, f3, f4, *_ = PARAMS[name]
    f = np.array([1e5, 2e5])
    mag = c.weighting_magnitude(name, f)
    np.testing.assert_allclose(mag, (f2 / f) ** 2 * f4**2 / (f3 * f), rtol=1e-4)
    slope = np.log(mag[1] / mag[0]) / np.log(2.0)
    assert slope == pytest.approx(-3.0, abs=1e-4)


@pytest.mark.parametrize(
    ("name", "peak_range_hz"),
    [("Wk", (2.37, 12.5)), ("Wd", (0.4, 2.0)), ("Wm", (0.7943, 5.684))],
)
def test_weighting_is_band_pass(name: str, peak_range_hz: tuple[float, float]) -> None:
    f = np.geomspace(1e-3, 1e4, 2001)
    mag = c.weighting_magnitude(name, f)
    i = int(np.argmax(mag))
    # Single peak: rises strictly up to it, falls strictly after it.
    assert np.all(np.diff(mag[: i + 1]) > 0)
    assert np.all(np.diff(mag[i:]) < 0)
    # The peak lies between the corners that bound the pass band.
    assert peak_range_hz[0] < f[i] < peak_range_hz[1]
    # Pass-band gain near unity (Q4 = 0.63 gives a few % overshoot at most).
    assert 0.9 < mag[i] < 1.1
    # Far outside the band the weighting vanishes.
    assert mag[0] < 1e-4 and mag[-1] < 1e-4


def test_wd_velocity_proportional_region() -> None:
    # For f4 << f << f2, |Wd| ~ f4²/(f3 f) = (2 Hz)/f. Ht's relative error is
    # about 0.24 (f4/f)² (1 % at 10 Hz, Q4 = 0.63) and Butterworth Hl's is
    # (f/f2)^4 / 2 (0.5 % at 31.5 Hz): 1.5 % covers both.
    f = np.array([10.0, 16.0, 20.0, 25.0, 31.5])
    np.testing.assert_allclose(
        c.weighting_magnitude("Wd", f) * f / 2.0, 1.0, rtol=0.015
    )


def test_weighting_at_zero_and_negative_frequency() -> None:
    assert c.weighting("Wk", 0.0) == 0.0
    f = np.array([0.7, 6.3, 50.0])
    # H(-f) = conj(H(f)) for a real-coefficient transfer function (rounding only).
    np.testing.assert_allclose(
        c.weighting("Wm", -f), np.conj(c.weighting("Wm", f)), rtol=1e-14
    )


def test_unknown_weighting_message() -> None:
    for func in (c.weighting, c.weighting_magnitude):
        with pytest.raises(ValueError) as info:
            func("Wx", 1.0)
        assert str(info.value) == "unknown weighting 'Wx' (valid: Wk, Wd, Wm)"


# --------------------------------------------------------------------------
# Weighted RMS, vibration total value, comfort
# --------------------------------------------------------------------------


def test_weighted_rms_harmonic() -> None:
    a_w = c.weighted_rms_harmonic("Wk", 6.31, 2.0)
    # Rounding only: the same |W| is used.
    assert a_w == pytest.approx(
        float(c.weighting_magnitude("Wk", 6.31)) * 2.0 / math.sqrt(2)
    )
    out = c.weighted_rms_harmonic("Wd", [[1.0], [2.0]], [1.0, 2.0, 3.0])
    assert out.shape == (2, 3)
    with pytest.raises(ValueError, match=r"^accel_amplitude must be >= 0$"):
        c.weighted_rms_harmonic("Wd", 1.0, -1.0)


def test_weighted_rms_multi_equals_time_domain_rms() -> None:
    # Harmonics at 2, 5 and 9 Hz repeat every 1 s; sample one period finely.
    f = np.array([2.0, 5.0, 9.0])
    amp = np.array([0.3, 0.1, 0.2])
    phase = np.array([0.1, 1.0, 2.0])
    t = np.arange(4096) / 4096
    h = c.weighting("Wk", f)
    weighted = np.sum(
        np.abs(h)[:, None] * amp[:, None]
        * np.cos(2 * np.pi * f[:, None] * t + phase[:, None] + np.angle(h)[:, None]),
        axis=0,
    )  # fmt: skip
    rms = math.sqrt(np.mean(weighted**2))
    # Uniform sampling of whole periods integrates these harmonics exactly.
    assert c.weighted_rms_multi("Wk", f, amp) == pytest.approx(rms, rel=1e-12)


def test_weighted_rms_multi_single_and_errors() -> None:
    single = c.weighted_rms_multi("Wm", [8.0], [0.5])
    assert single == pytest.approx(float(c.weighted_rms_harmonic("Wm", 8.0, 0.5)))
    with pytest.raises(ValueError, match=r"^component frequencies must be distinct$"):
        c.weighted_rms_multi("Wm", [8.0, 8.0], [0.5, 0.5])
    with pytest.raises(ValueError, match=r"equal length"):
        c.weighted_rms_multi("Wm", [8.0, 9.0], [0.5])


def test_vibration_total_value() -> None:
    # Defaults k = 1, 1, 1 (ISO 2631-1 8.2.3, comfort); health factors 1.4,
    # 1.4, 1 (7.2.3) given explicitly (rounding only).
    assert c.vibration_total_value(0.0, 0.0, 0.3) == pytest.approx(0.3)
    assert c.vibration_total_value(0.1, 0.0, 0.0) == pytest.approx(0.1)
    assert c.vibration_total_value(0.1, 0.2, 0.3, kx=1.4, ky=1.4) == pytest.approx(
        math.sqrt(0.14**2 + 0.28**2 + 0.3**2)
    )
    assert c.vibration_total_value(1.0, 1.0, 1.0, kx=1, ky=1, kz=1) == pytest.approx(
        math.sqrt(3)
    )
    assert c.vibration_total_value([0.1, 0.2], 0.0, 0.0).shape == (2,)


@pytest.mark.parametrize(
    ("a_w", "reaction"),
    [
        (0.0, "not uncomfortable"),
        (0.3149, "not uncomfortable"),
        (0.315, "a little uncomfortable"),
        (0.4999, "a little uncomfortable"),
        (0.5, "fairly uncomfortable"),  # overlap 0.5-0.63: more severe band
        (0.63, "fairly uncomfortable"),
        (0.7999, "fairly uncomfortable"),
        (0.8, "uncomfortable"),  # overlap 0.8-1
        (1.0, "uncomfortable"),
        (1.25, "very uncomfortable"),  # overlap 1.25-1.6
        (1.6, "very uncomfortable"),
        (1.9999, "very uncomfortable"),
        (2.0, "extremely uncomfortable"),  # overlap 2-2.5
        (2.5, "extremely uncomfortable"),
        (10.0, "extremely uncomfortable"),
    ],
)
def test_comfort_reaction(a_w: float, reaction: str) -> None:
    assert c.comfort_reaction(a_w) == reaction


@pytest.mark.parametrize("a_w", [-0.1, math.nan])
def test_comfort_reaction_rejects(a_w: float) -> None:
    with pytest.raises(ValueError, match=r"^a_w must be finite and >= 0"):
        c.comfort_reaction(a_w)
