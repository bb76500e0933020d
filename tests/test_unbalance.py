"""Rotating unbalance (``kind: unbalance``) against independent answers.

References, each derived outside the package:

* ISO 21940-11: ``U_per = m G / omega_max`` with ``G`` in mm/s (G6.3, a
  100 kg rotor at 3000 rpm: 6.3e-3 * 100 / (2 pi 50) = 2.005e-3 kg m);
* a one-DOF mount: the vertical motion of a body on four springs at the CM
  height (h = 0: Z is uncoupled) under ``F = U omega^2`` is
  ``U omega^2 / (k - m omega^2 + i omega c)``, by hand;
* a symmetric platform, undamped, the rotor on the CM: the closed forms of
  :func:`eli_vib.physics.closed_form.symmetric_forced` for ``Fx`` and ``Fy``
  (the two components of the rotating force);
* a rotor off the CM on inclined, damped mounts: a 6x6 complex solve per
  speed (``tests/oracle.py``), M, K, C assembled there from the file's
  numbers and the force moved to the CM by ``G^T`` of the point.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from oracle import assemble, direct_response, point_map

from eli_vib import DOF_NAMES
from eli_vib.api._sweep import sweep
from eli_vib.errors import EliVibError
from eli_vib.physics import closed_form
from eli_vib.physics.unbalance import (
    BALANCE_GRADES_MM_S,
    components,
    grade_value,
    harmonic_load,
    permissible_unbalance,
    unbalance_drives,
)

MASS = 5000.0
RADII = (0.8, 1.0, 1.1)
A, B, H = 1.0, 0.8, 0.5
KXYZ = (2.0e6, 2.5e6, 5.0e6)  # each support [N/m]
CXYZ = (2000.0, 2500.0, 5000.0)  # each support [N s/m]


def platform(excitation: str, *, h: float = H, damping: bool = True) -> str:
    """A symmetric 5 t machine on four mounts, with one excitation line."""
    damp = f"    damping: {{x: {CXYZ[0]}, y: {CXYZ[1]}, z: {CXYZ[2]}}}\n" * damping
    return (
        "name: machine\n"
        f"body: {{mass: {MASS}, radii_of_gyration: "
        f"{{x: {RADII[0]}, y: {RADII[1]}, z: {RADII[2]}}}}}\n"
        "supports:\n"
        "  symmetric:\n"
        f"    a: {A}\n    b: {B}\n    h: {h}\n"
        f"    stiffness: {{x: {KXYZ[0]}, y: {KXYZ[1]}, z: {KXYZ[2]}}}\n"
        + damp
        + "points:\n  rotor: [0.0, 0.0, 0.0]\n  off: [0.4, -0.3, 0.25]\n"
        "excitations:\n"
        f"  - {excitation}\n"
    )


def write(tmp_path, text: str) -> str:
    path = tmp_path / "p.yaml"
    path.write_text(text)
    return str(path)


# --- ISO 21940-11 and the rotating force ------------------------------------


def test_grades_of_the_standard():
    # Table 1 of ISO 21940-11: eleven grades, G0.4 to G4000, ratio 2.5
    assert list(BALANCE_GRADES_MM_S.values()) == [
        0.4, 1, 2.5, 6.3, 16, 40, 100, 250, 630, 1600, 4000
    ]  # fmt: skip
    assert grade_value("G6.3") == 6.3 and grade_value("g 2.5") == 2.5
    with pytest.raises(ValueError, match="unknown balance grade 'G7'"):
        grade_value("G7")


def test_permissible_unbalance_by_hand():
    # U = m G / omega: 100 kg, G6.3 (6.3 mm/s), 3000 rpm (314.159 rad/s)
    u = permissible_unbalance("G6.3", 100.0, 3000.0)
    assert u == pytest.approx(100 * 6.3e-3 / (2 * math.pi * 50), rel=1e-14)


@pytest.mark.parametrize(
    ("axis", "direction", "u", "v", "sign"),
    [
        (2, "ccw", 0, 1, -1),
        (2, "cw", 0, 1, 1),
        (0, "ccw", 1, 2, -1),
        (1, "ccw", 2, 0, -1),
    ],
)
def test_the_force_turns_the_stated_way(axis, direction, u, v, sign):
    # F(t) = Re(F e^{i w t}): ccw seen from +axis turns +u towards +v, i.e. a
    # quarter period after t = 0 the force points along +v (cw: along -v).
    ph = components(axis, direction)
    assert set(ph) == {u, v}
    wt = np.pi / 2
    f_u = (ph[u] * np.exp(1j * wt)).real
    f_v = (ph[v] * np.exp(1j * wt)).real
    assert f_u == pytest.approx(0.0, abs=1e-15)
    assert f_v == pytest.approx(-sign)  # ccw: +1 along v
    # at t = 0 along +u
    assert (ph[u]).real == 1 and ph[v].real == 0


def test_load_grows_as_omega_squared():
    drives = unbalance_drives(0.012, 2, r=np.array([0.5, 0.0, 0.0]))
    w = np.array([10.0, 100.0])
    load = harmonic_load(drives, w)
    assert load.shape == (2, 6)
    # Fx = U w^2, Fy = -i U w^2; Mz = x Fy = -i 0.5 U w^2
    np.testing.assert_allclose(load[:, 0], 0.012 * w**2, rtol=1e-15)
    np.testing.assert_allclose(load[:, 1], -1j * 0.012 * w**2, rtol=1e-15)
    np.testing.assert_allclose(load[:, 5], -0.5j * 0.012 * w**2, rtol=1e-15)


# --- one DOF by hand ---------------------------------------------------------


def test_one_dof_mount_by_hand(tmp_path):
    # axis y: the force turns in the z-x plane, Fz = U w^2 (u = z). With the
    # springs at the CM height (h = 0) Z is one DOF: m, 4 kz, 4 cz.
    f = write(
        tmp_path,
        platform(
            "{kind: unbalance, mass_eccentricity: 0.05, axis: y, at: rotor, "
            "speed_rpm: [300, 3000]}",
            h=0.0,
        ),
    )
    run = sweep(f, points=200, note=lambda s: None)
    rpm = run.result.speed_rpm
    assert rpm[0] == pytest.approx(300) and rpm[-1] == pytest.approx(3000)
    w = 2 * np.pi * run.result.frequency_hz
    np.testing.assert_allclose(w, 2 * np.pi * rpm / 60, rtol=1e-15)
    k, c = 4 * KXYZ[2], 4 * CXYZ[2]
    hand = 0.05 * w**2 / (k - MASS * w**2 + 1j * w * c)
    # both sides are one complex division; 1e-9 covers the modal summation
    np.testing.assert_allclose(run.result.response[:, 2], hand, rtol=1e-9)
    doc = json.loads(run.to_json())
    np.testing.assert_allclose(doc["speed_rpm"], rpm, rtol=1e-15)
    np.testing.assert_allclose(doc["frequency_hz"], rpm / 60, rtol=1e-15)
    np.testing.assert_allclose(
        doc["response"]["Z"]["amplitude"], np.abs(hand), rtol=1e-9
    )


def test_balance_grade_gives_the_same_as_its_unbalance(tmp_path):
    u = 200 * 6.3e-3 / (2 * math.pi * 3000 / 60)  # G6.3, 200 kg, 3000 rpm max
    runs = [
        sweep(
            write(
                tmp_path, platform("{kind: unbalance, axis: z, at: off, " + ex + "}")
            ),
            at_rpm=[1500],
            note=lambda s: None,
        )
        for ex in (
            "balance_grade: G6.3, rotor_mass: 200, speed_rpm: [600, 3000]",
            f"mass_eccentricity: {u!r}, speed_rpm: [600, 3000]",
        )
    ]
    np.testing.assert_allclose(
        runs[0].result.response, runs[1].result.response, rtol=1e-12
    )


# --- symmetric platform against the closed forms ----------------------------


def test_symmetric_rotor_on_the_cm_against_closed_forms(tmp_path):
    f = write(
        tmp_path,
        platform(
            "{kind: unbalance, mass_eccentricity: 0.02, axis: z, at: rotor, "
            "speed_rpm: [200, 4000]}",
            damping=False,
        ),
    )
    rpm = np.array([250.0, 700.0, 1500.0, 3900.0])  # away from every resonance
    run = sweep(f, at_rpm=list(rpm), note=lambda s: None)
    w = 2 * np.pi * rpm / 60
    jx, jy, jz = (MASS * r**2 for r in RADII)
    args = (MASS, jx, jy, jz, A, B, H, *KXYZ)
    fx = closed_form.symmetric_forced("Fx", w, *args, gravity=True)
    fy = closed_form.symmetric_forced("Fy", w, *args, gravity=True)
    size = 0.02 * w**2
    # ccw about z: Fx = U w^2, Fy = -i U w^2; undamped: real transfer factors
    expect = {
        "X": fx["X"] * size,
        "phi_y": fx["phi_y"] * size,
        "Y": -1j * fy["Y"] * size,
        "phi_x": -1j * fy["phi_x"] * size,
    }
    for name, value in expect.items():
        got = run.result.response[:, DOF_NAMES.index(name)]
        # closed forms and the modal sum agree to round-off (1e-9 relative)
        np.testing.assert_allclose(got, value, rtol=1e-9, atol=0)
    for name in ("Z", "phi_z"):  # a force at the CM in the x-y plane
        assert np.abs(run.result.response[:, DOF_NAMES.index(name)]).max() == 0


# --- rotor off the CM against a direct complex solve -------------------------


def test_rotor_off_the_cm_against_direct_solve(tmp_path):
    text = """\
name: skid
body:
  mass: 2400.0
  inertia: {xx: 820.0, yy: 1540.0, zz: 1790.0, xy: -65.0, xz: 110.0, yz: 24.0}
supports:
  - {name: a, position: [0.95, 0.60, -0.45], stiffness: {x: 3.5e5, y: 3.1e5, z: 1.4e6},
     damping: {x: 800, y: 700, z: 2500}, orientation: [0, -30, 0]}
  - {name: b, position: [0.95, -0.60, -0.45], stiffness: {x: 3.5e5, y: 3.1e5, z: 1.4e6},
     damping: {x: 800, y: 700, z: 2500}, orientation: [0, -30, 0]}
  - {name: c, position: [-1.10, 0.55, -0.50], stiffness: {x: 3.0e5, y: 2.8e5, z: 1.2e6},
     damping: {x: 700, y: 650, z: 2200}, orientation: [0, 30, 0]}
  - {name: d, position: [-1.10, -0.55, -0.50], stiffness: {x: 3.0e5, y: 2.8e5, z: 1.2e6},
     damping: {x: 700, y: 650, z: 2200}, orientation: [0, 30, 0]}
gravity_stiffness: false
points:
  shaft: [0.7, 0.2, 0.35]
excitations:
  - {kind: unbalance, mass_eccentricity: 0.008, axis: x, direction: cw, at: shaft,
     phase: 30, speed_rpm: [120, 1800]}
"""
    f = write(tmp_path, text)
    run = sweep(f, points=300, note=lambda s: None)
    inertia = [[820.0, -65.0, 110.0], [-65.0, 1540.0, 24.0], [110.0, 24.0, 1790.0]]
    pos = [
        [0.95, 0.60, -0.45],
        [0.95, -0.60, -0.45],
        [-1.10, 0.55, -0.50],
        [-1.10, -0.55, -0.50],
    ]
    k = [[3.5e5, 3.1e5, 1.4e6]] * 2 + [[3.0e5, 2.8e5, 1.2e6]] * 2
    c = [[800, 700, 2500]] * 2 + [[700, 650, 2200]] * 2
    ori = [[0, -30, 0]] * 2 + [[0, 30, 0]] * 2
    # the file's inertia is the tensor (xy: -65 is its component), as assemble takes it
    m, kk, cc = assemble(2400.0, inertia, pos, k, orientations=ori, c=c)
    w = 2 * np.pi * run.result.frequency_hz
    # axis x, cw: F_y = U w^2 e^{i 30 deg}, F_z = +i U w^2 e^{i 30 deg}
    force = np.zeros((len(w), 3), dtype=complex)
    phasor = 0.008 * np.exp(1j * np.radians(30.0))
    force[:, 1] = phasor * w**2
    force[:, 2] = 1j * phasor * w**2
    load = force @ point_map([0.7, 0.2, 0.35])  # G^T F, row by row
    direct = direct_response(m, kk, cc, w, load)
    # modal/state-space path and direct solve: round-off of 6x6 solves
    np.testing.assert_allclose(run.result.response, direct, rtol=1e-8, atol=1e-14)


# --- bad inputs --------------------------------------------------------------


@pytest.mark.parametrize(
    ("ex", "message"),
    [
        (
            "{kind: unbalance, mass_eccentricity: 0.01, balance_grade: G6.3, "
            "rotor_mass: 100, axis: z, speed_rpm: [600, 3000]}",
            "give mass_eccentricity [kg m] or balance_grade with rotor_mass, not both",
        ),
        (
            "{kind: unbalance, balance_grade: G7, rotor_mass: 100, axis: z, "
            "speed_rpm: [600, 3000]}",
            "unknown balance grade 'G7' (ISO 21940-11: G0.4, G1",
        ),
        (
            "{kind: unbalance, mass_eccentricity: 0.01, axis: z, speed_rpm: [3000, 600]}",
            "speed_rpm must be [low, high] (got [3000, 600])",
        ),
        (
            "{kind: unbalance, mass_eccentricity: 0.01, axis: z, speed_rpm: [0, 600]}",
            "speed_rpm[0]",
        ),
        (
            "{kind: unbalance, mass_eccentricity: 0.01, axis: z, speed_rpm: -5}",
            "speed_rpm",
        ),
        (
            "{kind: unbalance, mass_eccentricity: 0.01, speed_rpm: 600}",
            "an unbalance needs 'axis' (x, y or z)",
        ),
        (
            "{kind: unbalance, mass_eccentricity: 0.01, axis: z, direction: up}",
            "ccw or cw (got 'up')",
        ),
        (
            "{kind: unbalance, balance_grade: G6.3, axis: z, speed_rpm: 600}",
            "balance_grade goes with rotor_mass [kg]",
        ),
        (
            "{kind: unbalance, mass_eccentricity: 0.01, axis: z, amplitude: 3}",
            "an unbalance takes no 'amplitude'",
        ),
        ("{force: Fz, speed_rpm: 600}", "'speed_rpm' belongs to kind: unbalance"),
    ],
)
def test_bad_unbalance_is_one_positioned_line(tmp_path, ex, message):
    f = write(tmp_path, platform(ex))
    with pytest.raises(EliVibError) as err:
        sweep(f, note=lambda s: None)
    text = str(err.value)
    assert "\n" not in text
    assert text.startswith(f"{f}:14:")  # the excitation's line
    assert message in text


# --- the run-up picture -------------------------------------------------------


def test_runup_picture_is_against_rpm(tmp_path):
    pytest.importorskip("matplotlib")
    f = write(
        tmp_path,
        platform(
            "{kind: unbalance, mass_eccentricity: 0.02, axis: z, at: off, "
            "speed_rpm: [300, 3000]}"
        ),
    )
    run = sweep(f, points=40, note=lambda s: None)
    fig = run.figure(what="supports")
    stroke_ax, force_ax = fig.axes[0], fig.axes[1]
    assert force_ax.get_xlabel() == "speed [rpm]"
    curve = next(ln for ln in force_ax.lines if ln.get_label() == "+a+b z")
    xy = curve.get_xydata()
    # the plotted values are the result's own: x = 60 f [rpm], y = |force|
    expect = np.abs(run.result.supports["+a+b"]["force"][:, 2])
    np.testing.assert_allclose(xy[:, 0], 60 * run.result.frequency_hz, rtol=1e-15)
    np.testing.assert_allclose(xy[:, 1], expect, rtol=1e-15)
    # the natural frequencies inside the range are marked at 60 f_j rpm
    marks = [ln.get_xdata()[0] for ln in stroke_ax.lines if ln.get_gid() == "natural"]
    inside = [60 * fn for fn in run.result.natural_hz if 300 <= 60 * fn <= 3000]
    np.testing.assert_allclose(sorted(marks), sorted(inside), rtol=1e-12)
    assert inside  # the case has modes inside the speed range
    # one decade of speed: labelled 1-2-5 in plain rpm, not in powers of ten
    fig.canvas.draw()
    labels = [t.get_text() for t in force_ax.get_xticklabels() if t.get_visible()]
    lo, hi = force_ax.get_xlim()
    shown = [
        t for t, v in zip(labels, force_ax.get_xticks(), strict=True) if lo <= v <= hi
    ]
    assert {"500", "1000", "2000"} <= set(shown), shown
    assert not any("$" in t or "^" in t for t in shown), shown


# --- check: support forces at the running speed and over the speed range -----


def test_support_force_limits_at_operating_rpm_and_over_the_speed_range(tmp_path):
    from eli_vib.api import check

    f = write(
        tmp_path,
        platform(
            "{kind: unbalance, mass_eccentricity: 0.02, axis: z, at: off, "
            "speed_rpm: [300, 3000]}"
        ),
    )
    limits = tmp_path / "limits.yaml"
    limits.write_text(
        "support_force:\n"
        "  - {max: 1.0e6, operating_rpm: 1500}\n"
        "  - {max: 1.0e6, speed_rpm: [300, 3000]}\n"
        "  - {max: 1.0e6, band: [5, 50]}\n"
    )
    doc = json.loads(check([f], limits=str(limits), note=lambda s: None).to_json())
    value = {
        c["name"]: c["value"] for c in doc["checks"] if c["kind"] == "support_force"
    }
    # at 1500 rpm: the largest |force| of any support axis, U w^2 included,
    # as the operating point gives it (verified above against the hand case)
    at = sweep(f, at_rpm=[1500], note=lambda s: None).result
    top = max(np.abs(v["force"][0]).max() for v in at.supports.values())
    assert value["support force: supports (25 Hz)"] == pytest.approx(top, rel=1e-12)
    # speed_rpm [300, 3000] is the band [5, 50] Hz: the same check
    bands = [v for k, v in value.items() if "(5-50 Hz)" in k]
    assert len(bands) == 2 and bands[0] == bands[1]
    # and at least the run-up grid's largest force (the check refines peaks)
    run = sweep(f, points=400, note=lambda s: None).result
    grid_top = max(np.abs(v["force"]).max() for v in run.supports.values())
    assert grid_top <= bands[0] <= grid_top * 1.01


def test_a_limit_takes_one_of_at_hz_and_operating_rpm(tmp_path):
    from eli_vib.api import check

    f = write(
        tmp_path,
        platform(
            "{kind: unbalance, mass_eccentricity: 0.02, axis: z, speed_rpm: 1500}"
        ),
    )
    limits = tmp_path / "limits.yaml"
    limits.write_text("support_force:\n  - {max: 10, at_hz: 25, operating_rpm: 1500}\n")
    run = check([f], limits=str(limits), note=lambda s: None)
    assert not run.passed and run.error is not None
    assert "give one of at_hz, operating_rpm" in str(run.error)


def test_runup_csv_has_the_speed(tmp_path):
    f = write(
        tmp_path,
        platform(
            "{kind: unbalance, mass_eccentricity: 0.02, axis: z, speed_rpm: [600, 1200]}"
        ),
    )
    run = sweep(f, points=20, note=lambda s: None)
    rows = run.to_csv().splitlines()
    assert rows[0].startswith("frequency_hz,speed_rpm,X_amplitude [m],")
    first = rows[1].split(",")
    assert float(first[1]) == pytest.approx(60 * float(first[0]), rel=1e-9)
