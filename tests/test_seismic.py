"""``eli-vib seismic`` (response-spectrum analysis) against independent derivations.

Reference values come from the codes' own formulas and tables typed in here
from EN 1998-1:2004 (Tables 3.2-3.4, eqs. (3.2)-(3.6), (3.8)-(3.11)) and
P100-1/2013 (Table 3.1, 3.1.2), and from one-DOF closed forms: the "flat"
table of ``test_sweep_analysis`` (four identical supports at (+-a, +-b, 0),
h = 0) decouples every DOF, so the floor loads X (or Z) in exactly one mode
with 100 % of the mass, and its peak is ``Sa(T, zeta) / omega^2``. Nothing
is copied from the code's output; every tolerance says why it is what it is.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from conftest import make_system, run_cli

from eli_vib import DOF_NAMES
from eli_vib.analysis.modal import analyse
from eli_vib.analysis.seismic import mode_damping, seismic
from eli_vib.config.records import read_record
from eli_vib.config.seismic import parse_ag, read_spectrum_table, resolve
from eli_vib.design import Damping, SeismicCase, SeismicSpec, System
from eli_vib.errors import InputError, UsageError
from eli_vib.physics.code_spectra import (
    CodeSpectrum,
    TableSpectrum,
    beyond_code_range,
    damping_correction,
    ec8,
    p100,
)
from eli_vib.physics.rsa import (
    combine_directions,
    combine_modes,
    cqc_correlation,
    participation,
)
from eli_vib.physics.sdof import RecordSpectrum, response_spectrum

G = 9.80665  # standard gravity [m/s^2]: the codes' and the PEER files' g
DATA = Path(__file__).resolve().parent / "data"
AT2 = DATA / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"

X, Y, Z = (DOF_NAMES.index(n) for n in ("X", "Y", "Z"))

# --- the flat table (as in test_sweep_analysis) ------------------------------

MASS = 1200.0
RADII = np.array([1.0, 1.3, 1.6])  # [m], distinct: no repeated frequencies
A, B = 1.2, 0.7
K = np.array([1.0e5, 1.4e5, 2.5e5])  # each support [N/m]
C = np.array([300.0, 450.0, 900.0])  # each support [N s/m]

# Z: one DOF of mass m, the four vertical springs and dampers in parallel.
OMEGA_Z = math.sqrt(4 * K[2] / MASS)
T_Z = 2 * math.pi / OMEGA_Z
ZETA_Z = 4 * C[2] / (2 * math.sqrt(4 * K[2] * MASS))  # c / (2 sqrt(k m))
# X: the same with the horizontal springs (h = 0: no rocking coupling).
OMEGA_X = math.sqrt(4 * K[0] / MASS)
T_X = 2 * math.pi / OMEGA_X
ZETA_X = 4 * C[0] / (2 * math.sqrt(4 * K[0] * MASS))

FLAT_YAML = """\
name: flat
body:
  mass: 1200.0
  radii_of_gyration: {x: 1.0, y: 1.3, z: 1.6}
supports:
  symmetric:
    a: 1.2
    b: 0.7
    h: 0.0
    stiffness: {x: 1.0e5, y: 1.4e5, z: 2.5e5}
    damping: {x: 300, y: 450, z: 900}
"""


def flat_system(k: np.ndarray = K, c: np.ndarray | None = C) -> System:
    positions = [[A, B, 0.0], [-A, B, 0.0], [-A, -B, 0.0], [A, -B, 0.0]]
    return make_system(MASS, np.diag(MASS * RADII**2), positions, k, c=c)


def coupled_system() -> System:
    """Five unequal, tilted supports and a full inertia tensor: all DOF couple."""
    positions = [
        [0.95, 0.6, -0.45],
        [0.95, -0.6, -0.45],
        [-1.1, 0.55, -0.5],
        [-1.1, -0.55, -0.5],
        [-0.05, 0.0, -0.48],
    ]
    k = [[3.5e5, 3.5e5, 1.4e6]] * 2 + [[3.0e5, 3.0e5, 1.2e6]] * 2 + [[2e5, 2e5, 9e5]]
    c = [[800, 800, 2500]] * 2 + [[700, 700, 2200]] * 2 + [[500, 500, 1600]]
    inertia = [[820.0, -65.0, 110.0], [-65.0, 1540.0, 24.0], [110.0, 24.0, 1790.0]]
    orientations = [[0, -30, 0]] * 2 + [[0, 30, 0]] * 2 + [[0, 0, 0]]
    return make_system(
        2400.0,
        inertia,
        positions,
        np.array(k),
        c=np.array(c),
        orientations=orientations,
    )


def mode_index(modal, label: str) -> int:
    return modal.modes.labels.index(label)


def eta_hand(zeta: float) -> float:
    """EN 1998-1 (3.6), xi in percent, with its floor of 0.55."""
    return max(math.sqrt(10.0 / (5.0 + 100.0 * zeta)), 0.55)


def flat_table(sa: float, damping: float = 0.05) -> TableSpectrum:
    """A spectrum of one ordinate from 0 to 10 s."""
    return TableSpectrum(np.array([0.0, 10.0]), np.array([sa, sa]), damping)


# --- 1. EN 1998-1 elastic spectra --------------------------------------------

# Typed in from EN 1998-1:2004 Table 3.2 (type 1) and Table 3.3 (type 2):
# ground -> S, TB, TC, TD [s].
EC8_TABLES = {
    1: {
        "A": (1.0, 0.15, 0.4, 2.0),
        "B": (1.2, 0.15, 0.5, 2.0),
        "C": (1.15, 0.2, 0.6, 2.0),
        "D": (1.35, 0.2, 0.8, 2.0),
        "E": (1.4, 0.15, 0.5, 2.0),
    },
    2: {
        "A": (1.0, 0.05, 0.25, 1.2),
        "B": (1.35, 0.05, 0.25, 1.2),
        "C": (1.5, 0.1, 0.25, 1.2),
        "D": (1.8, 0.1, 0.3, 1.2),
        "E": (1.6, 0.05, 0.25, 1.2),
    },
}
ALL_SPECTRA = [(t, g) for t in (1, 2) for g in "ABCDE"]


def se_hand(t, ag, s, tb, tc, td, eta=1.0, beta0=2.5) -> float:
    """EN 1998-1 eqs. (3.2)-(3.5), one branch at a time (scalar)."""
    if t <= tb:
        return ag * s * (1 + t / tb * (eta * beta0 - 1))
    if t <= tc:
        return ag * s * eta * beta0
    if t <= td:
        return ag * s * eta * beta0 * tc / t
    return ag * s * eta * beta0 * tc * td / t**2


@pytest.mark.parametrize(("kind", "ground"), ALL_SPECTRA)
def test_ec8_horizontal_spectrum_at_corners_and_inside_each_branch(kind, ground):
    s, tb, tc, td = EC8_TABLES[kind][ground]
    ag = 2.94
    spec = ec8(ag, kind, ground)
    assert (spec.s, spec.tb_s, spec.tc_s, spec.td_s) == (s, tb, tc, td)
    periods = [
        0.0,
        0.5 * tb,  # rising branch
        tb,
        0.5 * (tb + tc),  # plateau
        tc,
        0.5 * (tc + td),  # 1/T branch
        td,
        td + 1.0,  # 1/T^2 branch
        3.9,
    ]
    for zeta in (0.05, 0.10, 0.02):
        got = spec.sa(periods, zeta)
        want = [se_hand(t, ag, s, tb, tc, td, eta_hand(zeta)) for t in periods]
        # rtol: the same few products in another order: round-off only.
        np.testing.assert_allclose(got, want, rtol=1e-13)
        # At T = 0 the rigid body follows the ground: Se = ag S, whatever eta.
        assert got[0] == pytest.approx(ag * s, rel=1e-15)
    # The plateau at 5 %: 2.5 ag S.
    assert float(spec.sa(0.5 * (tb + tc))) == pytest.approx(2.5 * ag * s, rel=1e-15)


@pytest.mark.parametrize(("kind", "ground"), ALL_SPECTRA)
@pytest.mark.parametrize("zeta", [0.05, 0.10, 0.30])
def test_ec8_spectrum_is_continuous_at_each_corner(kind, ground, zeta):
    spec = ec8(1.0, kind, ground)
    for corner in (spec.tb_s, spec.tc_s, spec.td_s):
        below = float(spec.sa(corner * (1 - 1e-10), zeta))
        above = float(spec.sa(corner * (1 + 1e-10), zeta))
        # rtol: the branches meet at the corner; 1e-10 either side moves each
        # by at most ~2e-10 of itself.
        assert below == pytest.approx(above, rel=1e-9)


def test_ec8_spot_values_by_hand():
    """A few numbers worked out on paper (ag = 1 m/s^2, 5 %)."""
    c1 = ec8(1.0, 1, "C")  # S 1.15, TB 0.2, TC 0.6, TD 2.0
    # 1.15 (1 + 0.1/0.2 * 1.5) = 2.0125; 2.5 * 1.15 = 2.875;
    # 2.875 * 0.6 / 1 = 1.725; 2.875 * 0.6 * 2 / 9 = 0.38333...
    np.testing.assert_allclose(
        c1.sa([0.0, 0.1, 0.4, 1.0, 3.0]),
        [1.15, 2.0125, 2.875, 1.725, 0.38333333333333336],
        rtol=1e-14,  # decimal inputs: round-off only
    )
    d2 = ec8(1.0, 2, "D")  # S 1.8, TB 0.1, TC 0.3, TD 1.2
    # 1.8 (1 + 0.5 * 1.5) = 3.15; 2.5 * 1.8 = 4.5; 4.5 * 0.3 / 0.6 = 2.25;
    # 4.5 * 0.3 * 1.2 / 4 = 0.405
    np.testing.assert_allclose(
        d2.sa([0.05, 0.2, 0.6, 2.0]), [3.15, 4.5, 2.25, 0.405], rtol=1e-14
    )


@pytest.mark.parametrize(("kind", "ratio"), [(1, 0.90), (2, 0.45)])
def test_ec8_vertical_spectrum(kind, ratio):
    """Table 3.4: avg = ratio ag, TB 0.05, TC 0.15, TD 1.0, beta0 3.0, no S."""
    ag = 2.0
    for ground in "ACE":  # the soil factor does not enter the vertical spectrum
        v = ec8(ag, kind, ground, vertical=True)
        avg = ratio * ag
        periods = [0.0, 0.025, 0.05, 0.1, 0.15, 0.5, 1.0, 2.0]
        want = [se_hand(t, avg, 1.0, 0.05, 0.15, 1.0, 1.0, 3.0) for t in periods]
        np.testing.assert_allclose(v.sa(periods), want, rtol=1e-13)  # round-off
        assert float(v.sa(0.0)) == pytest.approx(avg, rel=1e-15)
        assert float(v.sa(0.1)) == pytest.approx(3.0 * avg, rel=1e-15)


def test_damping_correction_eta():
    # eta(5 %) = sqrt(10/10) = 1; eta(10 %) = sqrt(10/15) = sqrt(2/3).
    assert float(damping_correction(0.05)) == pytest.approx(1.0, rel=1e-15)
    assert float(damping_correction(0.10)) == pytest.approx(math.sqrt(2 / 3), rel=1e-15)
    # eta(0) = sqrt(2); the floor 0.55 is reached at xi = 10/0.55^2 - 5 = 28.06 %.
    assert float(damping_correction(0.0)) == pytest.approx(math.sqrt(2), rel=1e-15)
    assert float(damping_correction(0.28)) > 0.55
    np.testing.assert_array_equal(damping_correction([0.30, 0.5, 0.99]), 0.55)


def test_the_last_branch_is_continued_past_the_codes_4_s():
    spec = ec8(1.0, 1, "A")
    # 2.5 * 0.4 * 2 / 25 = 0.08
    assert float(spec.sa(5.0)) == pytest.approx(0.08, rel=1e-14)
    np.testing.assert_array_equal(
        beyond_code_range([1.0, 4.0, 4.01]), [False, False, True]
    )


# --- 2. P100-1/2013 ------------------------------------------------------------


@pytest.mark.parametrize(("tc", "tb", "td"), [(0.7, 0.14, 3.0), (1.0, 0.2, 3.0)])
def test_p100_corners_of_table_3_1(tc, tb, td):
    s = p100(1.0, tc)
    assert (s.s, s.tb_s, s.tc_s, s.td_s, s.beta0) == (1.0, tb, tc, td, 2.5)


def test_p100_horizontal_and_vertical_for_tc_1_6():
    ag = 0.30 * G
    h = p100(ag, 1.6)
    # Table 3.1: TC = 1.6 s -> TB = 0.32 s, TD = 2.0 s; no soil factor.
    assert (h.s, h.tb_s, h.tc_s, h.td_s) == (1.0, 0.32, 1.6, 2.0)
    plateau = 2.5 * 0.3 * G  # 7.3549875 m/s^2
    np.testing.assert_allclose(
        h.sa([0.0, 0.16, 1.0, 1.6, 1.8, 3.0]),
        [
            ag,
            ag * (1 + 0.5 * 1.5),  # half-way up the rising branch
            plateau,
            plateau,
            plateau * 1.6 / 1.8,
            plateau * 1.6 * 2.0 / 9.0,
        ],
        rtol=1e-14,  # round-off only
    )
    v = p100(ag, 1.6, vertical=True)
    # 3.1.2: avg = 0.7 ag, TCv = 0.45 TC = 0.72, TBv = 0.1 TCv = 0.072, TDv = TD.
    assert v.a_m_s2 == pytest.approx(0.7 * ag, rel=1e-15)
    assert v.s == 1.0 and v.beta0 == 3.0
    np.testing.assert_allclose([v.tb_s, v.tc_s, v.td_s], [0.072, 0.72, 2.0], rtol=1e-15)
    assert float(v.sa(0.5)) == pytest.approx(3.0 * 0.7 * ag, rel=1e-14)


def test_p100_other_tc_needs_tb_and_td_and_scales_the_vertical():
    spec = SeismicSpec(code="P100", ag_m_s2=2.0, tc_s=0.9, tb_s=0.18, td_s=3.0)
    case = resolve(spec)
    h, v = case.spectra["X"], case.spectra["Z"]
    assert (h.tb_s, h.tc_s, h.td_s) == (0.18, 0.9, 3.0)
    # TCv = 0.45 * 0.9 = 0.405, TBv = 0.0405, TDv = TD = 3.0; avg = 1.4.
    np.testing.assert_allclose(
        [v.tb_s, v.tc_s, v.td_s, v.a_m_s2], [0.0405, 0.405, 3.0, 1.4], rtol=1e-14
    )
    with pytest.raises(UsageError, match="give TB and TD"):
        resolve(SeismicSpec(code="P100", ag_m_s2=2.0, tc_s=0.9))


def test_resolve_ec8_applies_the_importance_factor_and_vertical_to_z():
    case = resolve(
        SeismicSpec(code="EC8", ground_type="B", ag_m_s2=2.0, importance=1.2)
    )
    assert set(case.spectra) == {"X", "Y", "Z"}
    assert case.combination == "CQC" and case.directional == "SRSS"  # defaults
    h, v = case.spectra["X"], case.spectra["Z"]
    assert case.spectra["Y"] is h
    # type 1 B: S 1.2, plateau 2.5 * 2.0 * 1.2 (gamma_I) * 1.2 (S) = 7.2
    assert float(h.sa(0.3)) == pytest.approx(7.2, rel=1e-14)
    # vertical: 3.0 * 0.9 * 2.0 * 1.2 = 6.48 (no S)
    assert float(v.sa(0.1)) == pytest.approx(6.48, rel=1e-14)


def test_parse_ag():
    assert parse_ag("2.94") == 2.94
    assert parse_ag("0.3g") == pytest.approx(0.3 * G, rel=1e-15)
    assert parse_ag("0.3 G") == pytest.approx(0.3 * G, rel=1e-15)
    assert parse_ag("2.94 m/s^2") == 2.94
    for bad in ("294", "abc", "-1", "0", "nan", "inf", "3gal"):
        with pytest.raises(UsageError):
            parse_ag(bad)


# --- 3. CQC correlation ----------------------------------------------------------


def rho_equal(z: float, r: float) -> float:
    """Equal damping: 8 z^2 (1 + r) r^1.5 / ((1 - r^2)^2 + 4 z^2 r (1 + r)^2)."""
    return (
        8 * z * z * (1 + r) * r**1.5 / ((1 - r * r) ** 2 + 4 * z * z * r * (1 + r) ** 2)
    )


def test_cqc_correlation_known_value_and_equal_damping_form():
    # z = 0.05, r = 0.9: numerator 8 * 0.0025 * 1.9 * 0.9^1.5
    # = 0.038 * 0.8538150 = 0.0324450; denominator (1 - 0.81)^2
    # + 4 * 0.0025 * 0.9 * 1.9^2 = 0.0361 + 0.03249 = 0.06859 -> 0.473028.
    assert rho_equal(0.05, 0.9) == pytest.approx(0.0324450 / 0.06859, rel=1e-6)
    rho = cqc_correlation([10.0, 9.0], [0.05, 0.05])
    # rtol 1e-6: the hand arithmetic above is to 6 digits.
    assert rho[0, 1] == pytest.approx(0.473028, rel=1e-6)
    # The general (unequal-damping) form reduces to the equal one: with
    # zi = zj = z the denominator's 4 z^2 r (1 + r^2) + 8 z^2 r^2 is
    # 4 z^2 r (1 + r)^2, and the numerator's 8 z (z + r z) is 8 z^2 (1 + r).
    for z in (0.01, 0.05, 0.2):
        for r in (0.3, 0.8, 0.95, 1.05, 2.0):
            got = cqc_correlation([1.0, r], [z, z])[0, 1]
            assert got == pytest.approx(rho_equal(z, r), rel=1e-12)  # round-off


def test_cqc_correlation_unit_diagonal_symmetric_and_separated_modes():
    w = np.array([5.0, 6.1, 9.0, 30.0])
    z = np.array([0.02, 0.08, 0.05, 0.3])
    rho = cqc_correlation(w, z)
    np.testing.assert_array_equal(np.diag(rho), 1.0)
    # Symmetric although r -> 1/r and the dampings swap: the formula is.
    np.testing.assert_allclose(rho, rho.T, rtol=1e-12)
    assert np.all((rho > 0) & (rho <= 1))
    # r = 0.2 at 5 %: 8 * 0.0025 * 1.2 * 0.2^1.5 = 0.024 * 0.0894427 = 0.0021466
    # over (1 - 0.04)^2 + 4 * 0.0025 * 0.2 * 1.2^2 = 0.9216 + 0.00288 = 0.92448.
    sep = cqc_correlation([1.0, 0.2], [0.05, 0.05])[0, 1]
    assert sep < 0.01
    assert sep == pytest.approx(0.0021466 / 0.92448, rel=1e-4)  # hand, 5 digits
    # Undamped: distinct frequencies uncorrelated, equal ones fully.
    und = cqc_correlation([1.0, 2.0, 2.0], [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(und, [[1, 0, 0], [0, 1, 1], [0, 1, 1]])


# --- 4. modal and directional combinations ------------------------------------------


def test_combine_modes_srss_and_cqc_limits():
    assert float(combine_modes([3.0, 4.0])) == pytest.approx(5.0, rel=1e-15)
    r = np.array([[3.0, -1.0], [-4.0, 2.0], [1.5, 0.5]])  # 3 modes, 2 quantities
    srss = np.sqrt(np.sum(r**2, axis=0))
    np.testing.assert_allclose(combine_modes(r), srss, rtol=1e-15)
    # rho = identity: CQC is SRSS.
    np.testing.assert_allclose(combine_modes(r, np.eye(3)), srss, rtol=1e-15)
    # rho all ones (fully correlated): sqrt((sum r)^2) = |sum of signed r|.
    np.testing.assert_allclose(
        combine_modes(r, np.ones((3, 3))), np.abs(r.sum(axis=0)), rtol=1e-15
    )
    # An unbounded contribution stays unbounded, never nan.
    assert np.isinf(combine_modes([np.inf, 0.0]))
    assert np.isinf(combine_modes([np.inf, 1.0], np.eye(2)))


def test_combine_directions_srss_and_100_30():
    e = [1.0, 0.5, 0.2]
    assert float(combine_directions(e, "SRSS")) == pytest.approx(
        math.sqrt(1 + 0.25 + 0.04), rel=1e-15
    )
    # max(1 + 0.3 * 0.7, 0.5 + 0.3 * 1.2, 0.2 + 0.3 * 1.5) = max(1.21, 0.86, 0.65)
    assert float(combine_directions(e, "100-30")) == pytest.approx(1.21, rel=1e-15)
    with pytest.raises(ValueError):
        combine_directions(e, "ABS")


# --- 5. the whole analysis on the decoupled flat table --------------------------


def test_flat_z_is_one_dof_under_a_flat_table_spectrum():
    """One Z mode with all the mass: the peaks are the one-DOF spectral values."""
    modal = analyse(flat_system())
    sa = 4.0  # m/s^2, at every period, for 5 %
    case = SeismicCase({"Z": flat_table(sa)}, {}, "CQC", damping=0.05)
    r = seismic(modal, Damping(), case)
    z_peak = sa / OMEGA_Z**2  # SD = Sa / omega^2, Gamma^2 / m = 1
    # rtol: one decoupled mode, a few products: round-off only.
    assert r.relative_displacement[Z] == pytest.approx(z_peak, rel=1e-12)
    assert r.absolute_acceleration[Z] == pytest.approx(sa, rel=1e-12)
    # Nothing else moves (the bound is round-off against the Z motion).
    others = np.delete(r.relative_displacement, Z)
    assert np.max(np.abs(others)) <= 1e-12 * z_peak
    # Base force on the floor: the springs K u = m omega^2 SD = m Sa and the
    # dampers C u' = 2 zeta_c m omega^2 SD (zeta_c the dampers' own ratio of
    # the bounce, whatever ratio the spectrum is read at), a quarter period
    # apart: m Sa sqrt(1 + (2 zeta_c)^2).
    base = MASS * sa * math.hypot(1.0, 2.0 * ZETA_Z)
    assert r.base_shear_n[2] == pytest.approx(base, rel=1e-12)
    assert np.max(np.abs(r.base_shear_n[:2])) <= 1e-12 * MASS * sa
    # The four supports' z forces add up to it (they are in phase in bounce).
    total = sum(s["force"][2] for s in r.supports.values())
    assert total == pytest.approx(base, rel=1e-12)
    # Each support: z stroke = Z; spring k u and damper c omega u a quarter
    # period apart: force = sqrt(kz^2 + (omega cz)^2) u.
    force = math.hypot(K[2], OMEGA_Z * C[2]) * z_peak
    for name, s in r.supports.items():
        assert s["deformation"][2] == pytest.approx(z_peak, rel=1e-12), name
        assert s["force"][2] == pytest.approx(force, rel=1e-12), name
        assert np.max(np.abs(s["deformation"][:2])) <= 1e-12 * z_peak
    # The per-mode record: the Z mode's period, Sa and SD.
    j = mode_index(modal, "Z")
    assert r.period_s[j] == pytest.approx(T_Z, rel=1e-12)
    assert r.sa_m_s2["Z"][j] == pytest.approx(sa, rel=1e-12)
    assert r.sd_m["Z"][j] == pytest.approx(z_peak, rel=1e-12)
    assert r.effective_mass_fraction[j, 2] == pytest.approx(1.0, rel=1e-12)


def test_flat_z_under_a_code_plateau_with_the_dampers_own_damping():
    """A flat CodeSpectrum (T_z on the plateau) at the mode's damping ratio."""
    modal = analyse(flat_system())
    spec = CodeSpectrum(2.0, 1.0, 0.01, 50.0, 50.0)  # plateau 2.5 * 2.0 * eta
    assert spec.tb_s < T_Z < spec.tc_s
    r = seismic(modal, Damping(), SeismicCase({"Z": spec}, {}, "SRSS"))
    j = mode_index(modal, "Z")
    # The dampers' ratio of the bounce: 4 cz / (2 sqrt(4 kz m)) = 0.05196.
    assert r.damping[j] == pytest.approx(ZETA_Z, rel=1e-12)
    sa = 2.5 * 2.0 * eta_hand(ZETA_Z)
    assert r.relative_displacement[Z] == pytest.approx(sa / OMEGA_Z**2, rel=1e-12)
    assert r.absolute_acceleration[Z] == pytest.approx(sa, rel=1e-12)
    # springs and dampers on the floor (see the test above)
    base = MASS * sa * math.hypot(1.0, 2.0 * ZETA_Z)
    assert r.base_shear_n[2] == pytest.approx(base, rel=1e-12)


def test_table_spectrum_is_corrected_by_the_eta_ratio_to_the_mode_damping():
    modal = analyse(flat_system())
    sa = 3.0
    r = seismic(modal, Damping(), SeismicCase({"Z": flat_table(sa)}, {}, "SRSS"))
    # The table is for 5 %: Sa(zeta) = Sa(5 %) eta(zeta) / eta(5 %), eta(5 %) = 1.
    want = sa * eta_hand(ZETA_Z)
    assert r.absolute_acceleration[Z] == pytest.approx(want, rel=1e-12)
    # A table for 10 % read at 10 %: unchanged.
    t10 = flat_table(sa, damping=0.10)
    r10 = seismic(modal, Damping(), SeismicCase({"Z": t10}, {}, "SRSS", damping=0.1))
    assert r10.absolute_acceleration[Z] == pytest.approx(sa, rel=1e-12)


def test_participation_and_effective_mass_on_a_coupled_layout():
    """Six modes are the whole rigid body: fractions sum to 1 in X, Y and Z."""
    system = coupled_system()
    modal = analyse(system)
    gamma = participation(modal.modes.shapes, modal.mass_matrix)
    # sum_j Gamma_jd^2 = iota_d^T M Phi Phi^T M iota_d = iota_d^T M iota_d = m
    # (Phi Phi^T = M^-1 for mass-normalised modes). rtol: the eigenvectors'
    # orthonormality is to round-off.
    np.testing.assert_allclose(np.sum(gamma**2, axis=0), system.mass, rtol=1e-10)
    # sum_j phi_j Gamma_jd = Phi Phi^T M iota_d = iota_d: no missing mass.
    np.testing.assert_allclose(modal.modes.shapes @ gamma, np.eye(6)[:, :3], atol=1e-10)
    case = resolve(SeismicSpec(code="EC8", ground_type="C", ag_m_s2=2.94))
    r = seismic(modal, Damping(), case)
    np.testing.assert_allclose(r.effective_mass_fraction.sum(axis=0), 1.0, rtol=1e-10)
    assert not any("of the mass along" in w for w in r.warnings)


def test_cqc_on_a_coupled_layout_is_the_textbook_double_sum():
    """The analysis's X peaks equal a CQC assembled here from the modes."""
    system = coupled_system()
    modal = analyse(system)
    spec = ec8(2.94, 1, "C")
    zeta = 0.05
    r = seismic(modal, Damping(), SeismicCase({"X": spec}, {}, "CQC", damping=zeta))
    w = modal.modes.omega
    phi = modal.modes.shapes
    gamma_x = phi.T @ modal.mass_matrix @ np.eye(6)[:, 0]
    sd = spec.sa(2 * np.pi / w, zeta) / w**2
    u = phi * (gamma_x * sd)  # (6 DOF, n modes): column j is mode j's peak
    # Equal damping: Der Kiureghian's rho in its one-ratio form.
    rho = np.array([[rho_equal(zeta, wj / wi) for wj in w] for wi in w])
    np.fill_diagonal(rho, 1.0)
    want = np.sqrt(np.einsum("di,ij,dj->d", u, rho, u))
    # rtol: the same sums in another order.
    np.testing.assert_allclose(r.relative_displacement, want, rtol=1e-10)
    # SRSS differs (the coupled modes are close enough to correlate).
    srss = seismic(modal, Damping(), SeismicCase({"X": spec}, {}, "SRSS", damping=zeta))
    np.testing.assert_allclose(
        srss.relative_displacement, np.sqrt(np.sum(u**2, axis=1)), rtol=1e-10
    )


@pytest.mark.parametrize("rule", ["SRSS", "100-30"])
def test_directions_combine_the_one_direction_peaks(rule):
    system = coupled_system()
    modal = analyse(system)
    spec = ec8(2.94, 1, "C")
    one = {
        d: seismic(modal, Damping(), SeismicCase({d: spec}, {}, "CQC"))
        for d in ("X", "Y")
    }
    both = seismic(
        modal, Damping(), SeismicCase({"X": spec, "Y": spec}, {}, "CQC", rule)
    )
    for attr in ("relative_displacement", "absolute_acceleration", "base_shear_n"):
        ex, ey = getattr(one["X"], attr), getattr(one["Y"], attr)
        if rule == "SRSS":
            want = np.hypot(ex, ey)
        else:
            want = np.maximum(ex + 0.3 * ey, ey + 0.3 * ex)
        np.testing.assert_allclose(getattr(both, attr), want, rtol=1e-12)  # round-off
    for name, s in both.supports.items():
        fx, fy = one["X"].supports[name]["force"], one["Y"].supports[name]["force"]
        want = (
            np.hypot(fx, fy)
            if rule == "SRSS"
            else np.maximum(fx + 0.3 * fy, fy + 0.3 * fx)
        )
        np.testing.assert_allclose(s["force"], want, rtol=1e-12)


# --- 6. damping of each mode ------------------------------------------------------


def test_mode_damping_defaults_modal_ratio_and_override():
    undamped = analyse(flat_system(c=None))
    zeta, source = mode_damping(undamped, Damping(), None)
    np.testing.assert_array_equal(zeta, 0.05)
    assert "5 %" in source
    zeta, _ = mode_damping(undamped, Damping(zeta=0.03), None)
    np.testing.assert_array_equal(zeta, 0.03)
    zeta, _ = mode_damping(undamped, Damping(eta=0.1), None)  # half the loss factor
    np.testing.assert_allclose(zeta, 0.05, rtol=1e-15)
    zeta, source = mode_damping(analyse(flat_system()), Damping(zeta=0.03), 0.12)
    np.testing.assert_array_equal(zeta, 0.12)  # the override wins over everything
    assert "given" in source


def test_mode_damping_of_the_support_dampers_per_decoupled_mode():
    """phi^T C phi / (2 omega): each flat-table mode is one DOF, c / (2 sqrt(k m))."""
    modal = analyse(flat_system())
    m = MASS
    jx, jy, jz = m * RADII**2
    kx, ky, kz = K
    cx, cy, cz = C
    # Translations: the four supports in parallel. Rotations (h = 0): about x
    # the z springs at y = +-b; about y those at x = +-a; about z the x
    # springs at y = +-b and the y springs at x = +-a.
    by_label = {
        "X": (4 * cx, 4 * kx, m),
        "Y": (4 * cy, 4 * ky, m),
        "Z": (4 * cz, 4 * kz, m),
        "phi_x": (4 * cz * B**2, 4 * kz * B**2, jx),
        "phi_y": (4 * cz * A**2, 4 * kz * A**2, jy),
        "phi_z": (4 * (cx * B**2 + cy * A**2), 4 * (kx * B**2 + ky * A**2), jz),
    }
    zeta, _ = mode_damping(modal, Damping(), None)
    for label, (c, k, inertia) in by_label.items():
        want = c / (2 * math.sqrt(k * inertia))
        j = mode_index(modal, label)
        assert zeta[j] == pytest.approx(want, rel=1e-12), label  # round-off
    assert zeta[mode_index(modal, "Z")] == pytest.approx(ZETA_Z, rel=1e-12)
    # A modal ratio adds to the dampers' share.
    both, _ = mode_damping(modal, Damping(zeta=0.02), None)
    np.testing.assert_allclose(both, zeta + 0.02, rtol=1e-14)


# --- 7. free modes ----------------------------------------------------------------


@pytest.mark.parametrize("combination", ["SRSS", "CQC"])
def test_a_free_direction_loaded_is_unbounded_never_finite(combination):
    """No horizontal x stiffness: the floor moves X freely, and SD is infinite."""
    modal = analyse(flat_system(k=np.array([0.0, 1.4e5, 2.5e5]), c=None))
    assert modal.modes.rigid[mode_index(modal, "X")]
    spec = ec8(2.94, 1, "C")
    r = seismic(modal, Damping(), SeismicCase({"X": spec}, {}, combination))
    assert np.isinf(r.relative_displacement[X])
    assert any("free" in w and "unbounded" in w for w in r.warnings)
    for s in r.supports.values():
        assert np.isinf(s["deformation"][0])
    # No spring or damper along x reaches the body: it is not accelerated
    # and passes no x force to the floor.
    # (Bound: round-off of the live modes' zero X components.)
    assert abs(r.absolute_acceleration[X]) <= 1e-12 * float(spec.sa(0.3))
    assert r.base_shear_n[0] == 0.0  # the x row of K is exactly zero
    # Loaded along Z only, the free X mode is not moved: everything finite.
    rz = seismic(modal, Damping(), SeismicCase({"Z": spec}, {}, combination))
    assert np.all(np.isfinite(rz.relative_displacement))
    assert all(np.all(np.isfinite(s["force"])) for s in rz.supports.values())
    assert rz.relative_displacement[Z] == pytest.approx(
        float(spec.sa(T_Z, 0.05)) / OMEGA_Z**2, rel=1e-12
    )
    assert not any("unbounded" in w for w in rz.warnings)


def test_no_spring_and_no_damper_pass_no_force_along_a_free_direction():
    modal = analyse(flat_system(k=np.array([0.0, 1.4e5, 2.5e5]), c=None))
    r = seismic(modal, Damping(), SeismicCase({"X": ec8(2.94, 1, "C")}, {}, "SRSS"))
    assert r.base_shear_n[0] == 0.0
    for s in r.supports.values():
        assert np.isinf(s["deformation"][0])
        # F = kx u + cx u' with kx = cx = 0: nothing, however far it slides.
        assert s["force"][0] == 0.0


def hinged_system() -> System:
    """Two supports on the line x = 0, z = -0.5 and a full inertia tensor.

    The body can turn freely about the line through the supports: one free
    mode of X and phi_y only (x = X + z phi_y = 0 at both supports), which
    the floor moves along X; the other five modes are live and coupled, and
    three of them (14.6, 16.1 and 18.6 rad/s) are close enough to correlate.
    """
    inertia = [[820.0, -65.0, 110.0], [-65.0, 1540.0, 24.0], [110.0, 24.0, 1790.0]]
    positions = [[0.0, 0.8, -0.5], [0.0, -0.8, -0.5]]
    return make_system(2400.0, inertia, positions, np.array([3e5, 3.5e5, 1.2e6]))


def test_what_the_free_mode_does_not_move_stays_finite():
    """Only what a free mode really moves is unbounded, not its round-off.

    (At commit 13da522 a free mode's ~1e-19 components times its infinite SD
    made phi_z and every support stroke inf.)
    """
    modal = analyse(hinged_system())
    assert modal.modes.rigid.sum() == 1
    j = int(np.flatnonzero(modal.modes.rigid)[0])
    # The free mode is exactly (X, phi_y) = (-z0, 1) scaled, z0 = -0.5. The
    # eigensolver leaves round-off elsewhere (here ~5e-19 in phi_z, whether it
    # does depends on the BLAS): set that round-off explicitly, 1e-16 of the
    # mode, so that the test does not depend on the machine.
    shapes = modal.modes.shapes.copy()
    phi = shapes[:, j]
    assert abs(phi[X] + (-0.5) * phi[DOF_NAMES.index("phi_y")]) <= 1e-15 * abs(phi[X])
    phi[DOF_NAMES.index("phi_z")] = 1e-16 * np.max(np.abs(phi))
    modal = replace(modal, modes=replace(modal.modes, shapes=shapes))
    r = seismic(modal, Damping(), SeismicCase({"X": ec8(2.94, 1, "C")}, {}, "SRSS"))
    # The free rotation about the support line moves X and phi_y without bound.
    assert np.isinf(r.relative_displacement[X])
    assert np.isinf(r.relative_displacement[DOF_NAMES.index("phi_y")])
    # It deforms no support and has no phi_z: those are the live modes' only.
    assert np.isfinite(r.relative_displacement[DOF_NAMES.index("phi_z")])
    for s in r.supports.values():
        assert np.all(np.isfinite(s["deformation"]))


def test_cqc_is_kept_for_finite_quantities_beside_a_free_mode():
    """CQC asked, CQC given, for the finite quantities beside a free mode.

    (At commit 13da522 a free mode in the loaded direction switched every
    quantity of that direction to SRSS: base shear y 432 N instead of 353 N.)
    """
    modal = analyse(hinged_system())
    spec = ec8(2.94, 1, "C")
    r = seismic(modal, Damping(), SeismicCase({"X": spec}, {}, "CQC"))
    live = ~modal.modes.rigid
    w, phi = modal.modes.omega[live], modal.modes.shapes[:, live]
    gamma_x = phi.T @ modal.mass_matrix[:, 0]
    q = gamma_x * spec.sa(2 * np.pi / w, 0.05) / w**2
    base = (modal.stiffness_matrix @ (phi * q))[:3]  # (3, live modes)
    rho = np.array([[rho_equal(0.05, wj / wi) for wj in w] for wi in w])
    np.fill_diagonal(rho, 1.0)
    cqc = np.sqrt(np.einsum("di,ij,dj->d", base, rho, base))
    srss = np.sqrt(np.sum(base**2, axis=1))
    assert abs(cqc[1] - srss[1]) > 0.1 * cqc[1]  # the rule matters here (~20 %)
    np.testing.assert_allclose(r.base_shear_n, cqc, rtol=1e-10)  # round-off


# --- 8. SeismicSpec.over ------------------------------------------------------------


def test_flags_win_over_the_file_and_keep_the_rest():
    file = SeismicSpec(
        code="EC8",
        spectrum_type=2,
        ground_type="C",
        ag_m_s2=2.0,
        combination="SRSS",
        origin={"ground_type": "p.yaml:3:5: seismic.spectrum.ground", "ag_m_s2": "p:4"},
    )
    flags = SeismicSpec(ground_type="A", directions=("Z",))
    got = flags.over(file)
    assert got.ground_type == "A" and got.directions == ("Z",)
    assert (got.code, got.spectrum_type, got.ag_m_s2, got.combination) == (
        "EC8",
        2,
        2.0,
        "SRSS",
    )
    # An error about a flag must not be positioned in the file.
    assert "ground_type" not in got.origin and got.origin["ag_m_s2"] == "p:4"
    assert flags.over(None) is flags
    # The same code given again keeps the file's type and ground.
    same = SeismicSpec(code="EC8").over(file)
    assert (same.spectrum_type, same.ground_type) == (2, "C")


def test_another_code_drops_the_files_spectrum_parameters():
    file = SeismicSpec(
        code="EC8",
        spectrum_type=2,
        ground_type="C",
        ag_m_s2=2.0,
        tc_s=0.5,
        origin={"spectrum_type": "f:1", "ground_type": "f:2", "tc_s": "f:3"},
    )
    got = SeismicSpec(code="P100").over(file)
    assert got.code == "P100"
    assert (got.spectrum_type, got.ground_type, got.tc_s) == (None, None, None)
    assert not {"spectrum_type", "ground_type", "tc_s"} & set(got.origin)
    # The site's ag carries over between the two code spectra.
    assert got.ag_m_s2 == 2.0
    case = resolve(got)  # P100 default TC = 1.6 s, no 'applies to EC8 only'
    assert case.spectra["X"].tc_s == 1.6


def test_switching_to_a_table_on_the_command_line_drops_the_files_ag(tmp_path):
    """A table or a record takes no ag: the file's (for its EC8) must not follow.

    (At commit 13da522 it did, and resolve refused '--ag does not apply to
    code CSV', positioned in the file the user had not asked to use.)
    """
    table = tmp_path / "s.csv"
    table.write_text("period,sa\n0,2\n10,2\n")
    file = SeismicSpec(
        code="EC8",
        ground_type="C",
        ag_m_s2=2.94,
        importance=1.2,
        origin={"ag_m_s2": "p.yaml:9:40: seismic.spectrum.ag"},
    )
    got = SeismicSpec(code="CSV", file=str(table)).over(file)
    case = resolve(got)
    assert float(case.spectra["X"].sa(1.0)) == 2.0


# --- 9. the command line -------------------------------------------------------------


@pytest.fixture
def flat_yaml(tmp_path) -> Path:
    f = tmp_path / "flat.yaml"
    f.write_text(FLAT_YAML)
    return f


def one_line_error(code: int, err: str) -> str:
    """Exit 2, one line on stderr, no traceback and no internal error."""
    assert code == 2, err
    assert "Traceback" not in err and "internal error" not in err, err
    assert len(err.strip().splitlines()) == 1, err
    return err.strip()


def test_cli_json_contract_and_the_x_peak_by_hand(flat_yaml, capsys):
    code, out, err = run_cli(
        ["seismic", flat_yaml, "--ground", "C", "--ag", "2.94", "--format", "json"],
        capsys,
    )
    assert code == 0, err
    doc = json.loads(out)
    assert {"spectrum", "modes", "peaks", "base_shear_n"} <= set(doc)
    assert len(doc["modes"]) == 6
    assert set(doc["peaks"]["supports"]) and all(
        {"deformation", "force"} <= set(s) for s in doc["peaks"]["supports"].values()
    )
    # Type 1, ground C (S 1.15, TB 0.2, TC 0.6): T_x = 0.344 s on the plateau;
    # the only mode that X moves, at the x dampers' ratio.
    assert 0.2 < T_X < 0.6
    sa = 2.5 * 2.94 * 1.15 * eta_hand(ZETA_X)
    x = doc["peaks"]["relative_displacement"]["X"]["value"]
    # rtol: a decoupled mode; Y and Z add exact zeros to X in the SRSS.
    assert x == pytest.approx(sa / OMEGA_X**2, rel=1e-12)
    # springs and dampers on the floor: m Sa sqrt(1 + (2 zeta_x)^2)
    base = MASS * sa * math.hypot(1.0, 2.0 * ZETA_X)
    assert doc["base_shear_n"]["x"] == pytest.approx(base, rel=1e-12)


def test_cli_ag_in_g_equals_m_s2(flat_yaml, capsys):
    """--ag 0.3g is 0.3 * 9.80665 m/s^2, and gives the same peaks."""
    args = ["seismic", flat_yaml, "--ground", "C", "--direction", "X"]
    args += ["--format", "json", "--ag"]
    code, out_g, err = run_cli([*args, "0.3g"], capsys)
    assert code == 0, err
    code, out_si, err = run_cli([*args, repr(0.3 * G)], capsys)
    assert code == 0, err
    doc_g, doc_si = json.loads(out_g), json.loads(out_si)
    assert doc_g["spectrum"]["ag_m_s2"] == pytest.approx(0.3 * G, rel=1e-15)
    assert doc_g["peaks"] == doc_si["peaks"]  # the same float in, the same out


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--ground", "C", "--ag", "294"], "m/s^2"),
        (["--ground", "C", "--ag", "abc"], "--ag abc"),
        (["--ground", "C"], "no design ground acceleration"),
        (["--ag", "2.94"], "ground type"),
        (["--code", "P100", "--ag", "2", "--tc", "0.9"], "TB and TD"),
        (["--code", "CSV"], "needs a file"),
    ],
)
def test_cli_bad_flags_exit_2_with_one_line(flat_yaml, capsys, extra, needle):
    code, _, err = run_cli(["seismic", flat_yaml, *extra], capsys)
    assert needle in one_line_error(code, err)


def test_cli_csv_with_decreasing_periods_is_positioned(flat_yaml, tmp_path, capsys):
    table = tmp_path / "dec.csv"
    table.write_text("period,sa\n0.1,5\n0.3,6\n0.2,7\n")
    code, _, err = run_cli(
        ["seismic", flat_yaml, "--code", "CSV", "--spectrum-file", table], capsys
    )
    line = one_line_error(code, err)
    assert line.startswith(f"{table}:4:1: ") and "increase" in line
    with pytest.raises(InputError):
        read_spectrum_table(table)


def test_cli_csv_that_does_not_cover_a_mode_is_refused(flat_yaml, tmp_path, capsys):
    table = tmp_path / "narrow.csv"
    table.write_text("period,sa\n0.5,5\n1.0,6\n")  # every mode is below 0.5 s
    code, _, err = run_cli(
        ["seismic", flat_yaml, "--code", "CSV", "--spectrum-file", table], capsys
    )
    assert "outside the spectrum" in one_line_error(code, err)


def test_cli_csv_in_g_loads_z_with_its_value(flat_yaml, tmp_path, capsys):
    table = tmp_path / "g.csv"
    table.write_text("# a flat 0.3 g\nperiod,sa (g)\n0,0.3\n10,0.3\n")
    code, out, err = run_cli(
        [
            "seismic",
            flat_yaml,
            "--code",
            "CSV",
            "--spectrum-file",
            table,
            "--direction",
            "Z",
            "--damping",
            "0.05",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    doc = json.loads(out)
    z = doc["peaks"]["relative_displacement"]["Z"]["value"]
    assert z == pytest.approx(0.3 * G / OMEGA_Z**2, rel=1e-12)  # one mode


@pytest.mark.parametrize(
    "extra", [["--importance", "1.5"], ["--tc", "0.4"], ["--ag", "2.94"]]
)
def test_cli_code_parameters_with_a_table_are_refused(
    flat_yaml, tmp_path, capsys, extra
):
    """Refused, never silently dropped (the section in a file refuses them too).

    (At commit 13da522 --importance and --tb/--tc/--td were ignored unsaid.)
    """
    table = tmp_path / "s.csv"
    table.write_text("period,sa\n0,2\n10,2\n")
    args = ["seismic", flat_yaml, "--code", "CSV", "--spectrum-file", table]
    code, _, err = run_cli([*args, *extra], capsys)
    assert f"{extra[0]} does not apply to code CSV" in one_line_error(code, err)


SECTION = (
    "seismic: {spectrum: {code: EC8, type: 1, ground: C, ag: 2.94}, "
    "directions: [X, Y], combination: SRSS}\n"
)


def test_cli_uses_the_files_seismic_section_and_flags_override_it(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(FLAT_YAML + SECTION)
    code, out, err = run_cli(["seismic", f, "--format", "json"], capsys)
    assert code == 0, err
    doc = json.loads(out)
    assert doc["spectrum"]["ground"] == "C" and doc["spectrum"]["ag_m_s2"] == 2.94
    assert doc["directions"] == ["X", "Y"] and doc["combination"] == "SRSS"
    x = doc["peaks"]["relative_displacement"]["X"]["value"]
    assert x == pytest.approx(
        2.5 * 2.94 * 1.15 * eta_hand(ZETA_X) / OMEGA_X**2, rel=1e-12
    )

    code, out, err = run_cli(
        ["seismic", f, "--ground", "A", "--direction", "X", "--format", "json"], capsys
    )
    assert code == 0, err
    doc = json.loads(out)
    assert doc["spectrum"]["ground"] == "A" and doc["directions"] == ["X"]
    assert doc["combination"] == "SRSS"  # not given on the line: the file's
    x = doc["peaks"]["relative_displacement"]["X"]["value"]
    # ground A: S = 1, TC = 0.4 s, T_x still on the plateau.
    assert x == pytest.approx(2.5 * 2.94 * eta_hand(ZETA_X) / OMEGA_X**2, rel=1e-12)


def test_cli_ag_in_g_in_the_file(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(FLAT_YAML + SECTION.replace("ag: 2.94", 'ag: "0.3g"'))
    code, out, err = run_cli(["seismic", f, "--format", "json"], capsys)
    assert code == 0, err
    assert json.loads(out)["spectrum"]["ag_m_s2"] == pytest.approx(0.3 * G, rel=1e-15)


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ("ag: 2.94", "ag: 500", "seismic.spectrum.ag"),
        ("ground: C", "ground: F", "seismic.spectrum.ground"),
        ("type: 1", "type: 3", "seismic.spectrum.type"),
        ("combination: SRSS", "combination: ABS", "seismic.combination"),
    ],
)
def test_cli_bad_value_in_the_section_is_positioned(tmp_path, capsys, old, new, field):
    f = tmp_path / "p.yaml"
    f.write_text(FLAT_YAML + SECTION.replace(old, new))
    code, _, err = run_cli(["seismic", f], capsys)
    line = one_line_error(code, err)
    assert re.match(rf"^{re.escape(str(f))}:\d+:\d+: {re.escape(field)}: ", line), line


def test_cli_spectrum_file_alone_replaces_the_files_table(tmp_path, capsys):
    """The file says code CSV: --spectrum-file alone swaps the table.

    (At commit 13da522 from_flags refused it before the file was laid under.)
    """
    (tmp_path / "a.csv").write_text("period,sa\n0,2\n10,2\n")
    other = tmp_path / "b.csv"
    other.write_text("period,sa\n0,4\n10,4\n")
    f = tmp_path / "p.yaml"
    f.write_text(
        FLAT_YAML
        + "seismic: {spectrum: {code: CSV, file: a.csv}, directions: [Z], damping: 0.05}\n"
    )
    code, out, err = run_cli(
        ["seismic", f, "--spectrum-file", other, "--format", "json"], capsys
    )
    assert code == 0, err
    acc = json.loads(out)["peaks"]["absolute_acceleration"]["Z"]["value"]
    assert acc == pytest.approx(4.0, rel=1e-12)


# --- 10. the spectrum of a record -----------------------------------------------------


def test_record_spectrum_on_the_decoupled_x_mode(flat_yaml, capsys):
    """El Centro along X: the X peak is the record's PSA(T_x, zeta_x) / omega_x^2."""
    code, out, err = run_cli(
        [
            "seismic",
            flat_yaml,
            "--code",
            "record",
            "--spectrum-file",
            AT2,
            "--direction",
            "X",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    doc = json.loads(out)
    (mode,) = [m for m in doc["modes"] if m["label"] == "X"]
    assert mode["period_s"] == pytest.approx(T_X, rel=1e-12)
    assert mode["damping"] == pytest.approx(ZETA_X, rel=1e-12)
    x = doc["peaks"]["relative_displacement"]["X"]["value"]

    # `eli-vib spectrum` of the same record at the mode's own T and zeta
    # (repr round-trips the floats exactly).
    code, out, err = run_cli(
        [
            "spectrum",
            AT2,
            "--damping",
            repr(mode["damping"]),
            "--periods",
            repr(mode["period_s"]),
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    psa = json.loads(out)["psa_m_s2"][0][0]
    w = 2 * math.pi / mode["period_s"]
    # rtol: the same exact oscillator on the same samples; only the final
    # Sa / omega^2 and Gamma^2 / m = 1 differ by round-off.
    assert x == pytest.approx(psa / w**2, rel=1e-9)
    # The library call says the same; El Centro at 0.34 s and 2.7 %: about
    # 0.9 g, a sanity bound on the units (g read as g, not as m/s^2).
    rec = read_record(AT2)
    assert rec.dt_s == 0.01  # the file's header: NPTS= 5372, DT= .0100 SEC
    acc = rec.acceleration_m_s2
    direct = response_spectrum(acc, rec.dt_s, [T_X], [ZETA_X])
    assert x == pytest.approx(float(direct.sd_m[0, 0]), rel=1e-9)
    assert 0.3 * G < psa < 2.0 * G
    spectrum = RecordSpectrum(acc, rec.dt_s)
    assert float(spectrum.sa(T_X, ZETA_X)[0]) == pytest.approx(psa, rel=1e-9)
    # An independent time integration, written here: the X mode is the
    # oscillator u'' + 2 zeta w u' + w^2 u = -a_g (Gamma^2 / m = 1 on the
    # decoupled layout), driven by the record linear between samples.
    peak = sdof_peak_by_expm(acc, rec.dt_s, T_X, ZETA_X)
    # 2.5e-3: the package reads the peak at >= 50 points per period (at most
    # 0.2 % low); the reference at 20 sub-steps per sample (~700 per period,
    # ~1e-5 low); the rest is round-off
    assert x == pytest.approx(peak, rel=2.5e-3)
    # and not above it by more than the reference's own sampling error
    # (1 - cos(pi / n) ~ 1e-5 at n ~ 700 points per period)
    assert x <= peak * (1 + 2e-5)


def sdof_peak_by_expm(acc, dt, period, zeta, sub=20, tail_periods=5.0):
    """Largest |u| of u'' + 2 zeta w u' + w^2 u = -a(t), a linear between samples.

    Exact stepping of the state [u, v] over a step h with a first-order
    hold: the matrix exponential of [[A, b0, b1], [0, 0, 1 / h], [0, 0, 0]]
    (scipy.linalg.expm), on ``sub`` sub-steps per sample, then the free
    vibration for ``tail_periods`` periods after the record (a = 0).
    """
    from scipy.linalg import expm

    w = 2 * math.pi / period
    h = dt / sub
    a_mat = np.array([[0.0, 1.0], [-(w**2), -2 * zeta * w]])
    aug = np.zeros((4, 4))
    aug[:2, :2] = a_mat
    aug[1, 2] = -1.0  # forcing -a: a = a_k + (a_{k+1} - a_k) s / h
    aug[2, 3] = 1.0 / h
    e = expm(aug * h)
    phi, g0, g1 = e[:2, :2], e[:2, 2], e[:2, 3]  # x1 = phi x0 + g0 a_k + g1 da
    fine = np.interp(np.arange(len(acc) * sub) * h, np.arange(len(acc)) * dt, acc)
    tail = int(tail_periods * period / h)
    a = np.concatenate([fine, np.zeros(tail + 1)])
    x = np.zeros(2)
    peak = 0.0
    for k in range(a.size - 1):
        x = phi @ x + g0 * a[k] + g1 * (a[k + 1] - a[k])
        peak = max(peak, abs(x[0]))
    return peak
