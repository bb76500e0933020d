"""`eli-vib check` through the command line: exit codes, verdicts, formats.

Every expected number is computed here from the input numbers in closed form
(never read back from the program), and every tolerance says why it is what
it is. Platforms are small symmetric bodies written to ``tmp_path`` whose
natural frequencies, static deflection, reactions and responses are known
exactly.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli as run
from oracle import assemble, direct_response, point_map
from scipy import integrate

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
ELI = CONFIGS / "eli-np-platform.yaml"
LIMITS_PASS = CONFIGS / "limits-pass.yaml"
LIMITS_FAIL = CONFIGS / "limits-fail.yaml"


def echo(x):
    """A converted limit as the JSON echoes it: 15 significant digits."""
    return float(f"{x:.15g}")


G = 9.80665  # standard gravity [m/s^2], exact by definition (3rd CGPM, 1901)

# Relative step used to put a limit just on either side of a value. The
# values themselves come out of a dense eigen-solve accurate to ~1e-14
# relative, so 1e-6 is far outside the numerical noise and far inside any
# neighbouring check.
STEP = 1e-6

# Relative tolerance for a value that the program computes from the same
# closed-form physics with a few dozen floating-point operations or a 6x6
# symmetric eigen-solve (errors ~1e-14): 1e-9 leaves five orders of margin
# for rounding while still catching any modelling mistake (the smallest of
# which, e.g. a wrong gravity constant, would be ~1e-5).
RTOL = 1e-9

CURVES = (
    "VC-A, VC-B, VC-C, VC-D, VC-E, VC-F, VC-G, NIST-A, workshop, office, "
    "residential-day, operating-theatre"
)


def run_json(args, capsys):
    code, out, err = run([*args, "--format", "json"], capsys)
    doc = json.loads(out, parse_constant=_no_constant)
    return code, doc, err


def _no_constant(token):
    raise AssertionError(f"bare non-JSON token {token!r} in the output")


def checks_of(doc):
    """The limits' checks, the built-in stability check left out once it passes.

    It runs on every platform (tested in test_stability_check.py).
    """
    builtin = [c for c in doc["checks"] if c["kind"] == "stability"]
    assert [c["name"] for c in builtin] == ["stability: load factor"]
    return [c for c in doc["checks"] if c["kind"] != "stability"]


def by_name(doc):
    return {c["name"]: c for c in doc["checks"]}


def failed_names(doc):
    return {c["name"] for c in doc["checks"] if not c["passed"]}


# --------------------------------------------------------------------------
# closed forms
# --------------------------------------------------------------------------


def two_dof(m, i2, kt, kr, h):
    """Coupled translation + tilt of a symmetric layout with the CM ``h`` above.

    DOFs (T, phi) with mass diag(m, m i^2) and stiffness
    [[kt, -+kt h], [-+kt h, kt h^2 + kr]] (kt = 4 k_horizontal, kr = 4 k_z arm^2);
    the sign of the coupling does not change the eigenvalues or the energies.
    Returns [(omega^2, energy fraction of T), ...] for the two roots.
    """
    a = m * m * i2
    b = -(kt * m * i2 + (kt * h * h + kr) * m)
    c = kt * kr  # det K = kt (kt h^2 + kr) - (kt h)^2
    disc = math.sqrt(b * b - 4 * a * c)
    out = []
    for w2 in ((-b - disc) / (2 * a), (-b + disc) / (2 * a)):
        if h == 0:
            out.append((w2, 1.0 if abs(w2 - kt / m) < abs(w2 - kr / (m * i2)) else 0.0))
            continue
        ratio = (w2 * m - kt) / (-kt * h)  # phi / T from the first row
        out.append((w2, 1.0 / (1.0 + i2 * ratio * ratio)))
    return out


def symmetric_modes(m, ix, iy, iz, a, b, h, kx, ky, kz):
    """The six (frequency [Hz], label, dominant energy fraction), ascending.

    The weight's load stiffness ``-W h`` (the supports' vertical preloads
    ``W / 4`` a depth ``h`` under the CM) lowers each rocking stiffness.
    """
    modes = []
    w_h = m * G * h
    for (t, r), i2, kt, kr in (
        (("X", "phi_y"), iy * iy, 4 * kx, 4 * kz * a * a - w_h),
        (("Y", "phi_x"), ix * ix, 4 * ky, 4 * kz * b * b - w_h),
    ):
        for w2, e in two_dof(m, i2, kt, kr, h):
            modes.append((w2, t if e >= 0.5 else r, max(e, 1 - e)))
    modes.append((4 * kz / m, "Z", 1.0))
    modes.append((4 * (kx * b * b + ky * a * a) / (m * iz * iz), "phi_z", 1.0))
    modes.sort()
    return [(math.sqrt(w2) / (2 * math.pi), lab, e) for w2, lab, e in modes]


def iso_weighting(f, f1, f2, f3, f4, q4, f5=None, q5=None, f6=None, q6=None):
    """|H(j 2 pi f)| of ISO 2631-1:1997 Annex A, written in its own form."""
    s = 2j * math.pi * f
    w = {k: 2 * math.pi * v for k, v in dict(f1=f1, f2=f2, f3=f3, f4=f4).items()}
    q1 = q2 = 1 / math.sqrt(2)
    hh = 1 / (1 + w["f1"] / (q1 * s) + (w["f1"] / s) ** 2)
    hl = 1 / (1 + s / (q2 * w["f2"]) + (s / w["f2"]) ** 2)
    ht = (1 + s / w["f3"]) / (1 + s / (q4 * w["f4"]) + (s / w["f4"]) ** 2)
    hs = 1
    if f5 is not None:
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        hs = (1 + s / (q5 * w5) + (s / w5) ** 2) / (1 + s / (q6 * w6) + (s / w6) ** 2)
        hs *= (w5 / w6) ** 2
    return abs(hh * hl * ht * hs)


def wk(f):
    # ISO 2631-1:1997 Table A.2, Wk.
    return iso_weighting(f, 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91)


# --------------------------------------------------------------------------
# a small symmetric platform with h = 0: every mode uncoupled and closed-form
# --------------------------------------------------------------------------

M = 1000.0
RX, RY, RZ = 0.4, 0.6, 0.7  # moments 0.16, 0.36, 0.49 m: triangle inequality holds
A, B = 1.0, 0.5
KX, KY, KZ = 1.0e5, 2.0e5, 4.0e5
# omega^2: X 400, Y 800, Z 1600, phi_z 1836.7, phi_x 2500, phi_y 4444.4 (rad/s)^2,
# well apart so that a limit 1e-6 from one value is far from all others.
MODES = symmetric_modes(M, RX, RY, RZ, A, B, 0.0, KX, KY, KZ)
F = [f for f, _, _ in MODES]
LABELS = [lab for _, lab, _ in MODES]
F_Z = math.sqrt(4 * KZ / M) / (2 * math.pi)


def platform(h=0.0, damping=None, points=None, limits=None, name="probe", **over):
    p = {
        "name": name,
        "body": {
            "mass": over.get("m", M),
            "radii_of_gyration": {"x": RX, "y": RY, "z": RZ},
        },
        "supports": {
            "symmetric": {
                "a": A,
                "b": B,
                "h": h,
                "stiffness": {"x": KX, "y": KY, "z": over.get("kz", KZ)},
                **({"damping": damping} if damping else {}),
            }
        },
        "points": points if points is not None else {"top": [0.0, 0.0, 0.5]},
    }
    if limits is not None:
        p["limits"] = limits
    return p


def write(tmp_path, doc, name="p.yaml"):
    # JSON is YAML; json.dumps writes floats with repr, so every number is
    # read back bit for bit.
    f = tmp_path / name
    f.write_text(json.dumps(doc, indent=1) + "\n")
    return f


def check_with(tmp_path, capsys, limits, **kw):
    f = write(tmp_path, platform(limits=limits, **kw))
    return run_json(["check", f], capsys)


def test_closed_form_platform_is_what_the_tests_assume():
    assert LABELS == ["X", "Y", "Z", "phi_z", "phi_x", "phi_y"]
    assert F[2] == F_Z


# --------------------------------------------------------------------------
# the shipped limit files
# --------------------------------------------------------------------------

# configs/eli-np-platform.yaml, copied so that the expectations below are
# computed from the numbers, not from the program.
ELI_M = 5.41e7
ELI_R = (13.68, 23.17, 26.77)
ELI_AB_H = (35.0, 20.0, 3.0)
ELI_K = (8.0e8, 8.0e8, 1.37e9)
ELI_MODES = symmetric_modes(ELI_M, *ELI_R, *ELI_AB_H, *ELI_K)


def eli_name(j):
    return f"mode {j + 1} ({ELI_MODES[j][1]})"


def test_shipped_pass_limits(capsys):
    code, doc, err = run_json(["check", ELI, "--limits", LIMITS_PASS], capsys)
    assert code == 0 and err == ""
    assert doc["passed"] is True
    assert all(c["passed"] for c in checks_of(doc))
    # Instances: 6 frequency + 1 mode + 2 avoid x 6 modes + 5 separations
    # + 6 decoupling + 1 static + 4 tension + 3 ground axes + 1 human
    # + 1 support force + 2 seismic (stroke, acceleration).
    assert len(checks_of(doc)) == 6 + 1 + 12 + 5 + 6 + 1 + 4 + 3 + 1 + 1 + 2
    assert doc["summary"] == {"checks": 43, "failed": 0}  # and stability
    checks = by_name(doc)
    z = next(j for j, m in enumerate(ELI_MODES) if m[1] == "Z")
    f_z = math.sqrt(4 * ELI_K[2] / ELI_M) / (2 * math.pi)
    assert checks[f"mode: Z (mode {z + 1})"]["value"] == pytest.approx(f_z, rel=RTOL)
    # Symmetric layout, vertical gravity: pure bounce, every point drops
    # m g / (4 kz).
    sag = ELI_M * G / (4 * ELI_K[2])
    assert checks["static: max deflection"]["value"] == pytest.approx(sag, rel=RTOL)
    for j, (f, _, e) in enumerate(ELI_MODES):
        assert checks[f"frequency: {eli_name(j)}"]["value"] == pytest.approx(
            f, rel=RTOL
        )
        assert checks[f"decoupling: {eli_name(j)}"]["value"] == pytest.approx(
            e, rel=RTOL
        )


def test_shipped_fail_limits_fail_exactly_where_the_physics_says(capsys):
    code, doc, err = run_json(["check", ELI, "--limits", LIMITS_FAIL], capsys)
    assert code == 1
    assert doc["passed"] is False
    f = [m[0] for m in ELI_MODES]
    expected = set()
    # frequency_hz {min 0.8, max 3.0}
    expected |= {
        f"frequency: {eli_name(j)}" for j in range(6) if not 0.8 <= f[j] <= 3.0
    }
    # modes: Z >= 2.0 Hz; f_Z = sqrt(4 kz / m) / 2 pi = 1.60 Hz.
    z = next(j for j, m in enumerate(ELI_MODES) if m[1] == "Z")
    f_z = math.sqrt(4 * ELI_K[2] / ELI_M) / (2 * math.pi)
    assert f_z < 2.0
    expected.add(f"mode: Z (mode {z + 1})")
    # avoid 1.5 Hz +- 10 %.
    expected |= {
        f"avoid: vacuum pump 1.5 Hz, {eli_name(j)}"
        for j in range(6)
        if abs(f[j] - 1.5) / 1.5 < 0.1
    }
    # separation >= 1.05 between neighbours.
    expected |= {
        f"separation: modes {j + 1}-{j + 2}" for j in range(5) if f[j + 1] / f[j] < 1.05
    }
    # static deflection m g / (4 kz) = 96.8 mm > 30 mm; no support in tension
    # (symmetric: each carries m g / 4).
    sag = ELI_M * G / (4 * ELI_K[2])
    assert sag > 0.03
    expected.add("static: max deflection")
    # Ground at VC-A (50 um/s, more below 8 Hz) against VC-E (3.12 um/s): a
    # spring-mounted body follows the ground below its first mode (|T| ~ 1)
    # and amplifies it near its modes, so every axis is ~16x over.
    expected |= {f"ground: laser_head {a} (VC-E)" for a in "xyz"}
    # Seismic stroke <= 0.10 m under the P100 case (ag = 0.3 g, TC = 1.6 s):
    # the X mode (f_X = sqrt(4 kx / m) / 2 pi to within its slight phi_y
    # coupling) is on the 2.5 ag plateau (TB = 0.32 s < T < TC), with the
    # dampers' ratio 4 cx / (2 omega m) < 5 % (eta > 1): its spectral
    # displacement alone is 2.5 ag / omega^2 = 0.12 m > 0.10 m.
    w_x = math.sqrt(4 * ELI_K[0] / ELI_M)
    sd_x = 2.5 * 0.30 * G / w_x**2
    assert sd_x > 0.10
    expected.add("seismic: support stroke (any axis)")
    assert expected == {
        "mode: Z (mode 3)",
        "avoid: vacuum pump 1.5 Hz, mode 3 (Z)",
        "separation: modes 1-2",
        "separation: modes 5-6",
        "static: max deflection",
        "ground: laser_head x (VC-E)",
        "ground: laser_head y (VC-E)",
        "ground: laser_head z (VC-E)",
        "seismic: support stroke (any axis)",
    }  # the physics, spelt out
    assert failed_names(doc) == expected
    checks = by_name(doc)
    assert checks["mode: Z (mode 3)"]["value"] == pytest.approx(f_z, rel=RTOL)
    assert checks["static: max deflection"]["value"] == pytest.approx(sag, rel=RTOL)
    for s in ("+a+b", "-a+b", "-a-b", "+a-b"):
        t = checks[f"tension: support {s}"]
        assert t["passed"] and t["value"] == pytest.approx(ELI_M * G / 4, rel=RTOL)
    # The laser head's z velocity, worst band: the floor at VC-A in x, y and
    # z (incoherent), integrated over each band here by adaptive quadrature
    # of the scratch oracle's transmissibility.
    band, v_z = eli_ground_z()
    assert band == 1.6
    got = checks["ground: laser_head z (VC-E)"]
    # 1e-5: the package's graded trapezoid pieces against adaptive quadrature
    # (measured 1e-7)
    assert got["value"] == pytest.approx(v_z, rel=1e-5)
    assert "in the 1.6 Hz band" in got["detail"]
    assert checks["ground: laser_head z (VC-E)"]["limit"] == pytest.approx(
        3.12e-6, rel=RTOL
    )
    # the stroke is the X mode's spectral displacement to within the small
    # phi_y coupling and the other modes' share (SRSS/CQC adds, 5 %)
    stroke = checks["seismic: support stroke (any axis)"]["value"]
    assert stroke == pytest.approx(sd_x, rel=0.05)
    assert err == "FAIL: 9 of 28 checks failed\n"  # 27 and stability


NOMINAL_HZ = (1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, 12.5, 16, 20, 25, 31.5)
NOMINAL_HZ += (40, 50, 63, 80)


def eli_ground_z():
    """Worst band and RMS z velocity of the ELI laser head under VC-A ground.

    M, K, C assembled from the file's numbers (tests/oracle.py); |T|^2 from
    unit floor displacement along x, y, z to the point's z displacement (the
    ratio of velocities); v^2 = sum over axes of VC-A^2 times the band mean
    of |T|^2 over the IEC band (1 to 80 Hz, VC-E's range).
    """
    a, b, h = ELI_AB_H
    pos = [[sa * a, sb * b, -h] for sa, sb in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    inertia = np.diag([ELI_M * r * r for r in ELI_R])
    m, k, c = assemble(ELI_M, inertia, pos, ELI_K, c=(1.0e7, 1.0e7, 1.36e7))
    row = point_map([12.0, -6.0, 4.5])[2]

    def t2(f, axis):
        q = direct_response(m, k, c, 2 * math.pi * f, None, ground=np.eye(6)[axis])
        return abs(row @ q) ** 2

    best = (0.0, 0.0)
    for n, nominal in enumerate(NOMINAL_HZ):
        fc = 10 ** (n / 10)
        fl, fu = fc * 10**-0.05, fc * 10**0.05
        level = 50e-6 * (8.0 / max(nominal, 4.0) if nominal < 8.0 else 1.0)
        v2 = sum(
            level**2
            * integrate.quad(t2, fl, fu, args=(ax,), epsrel=1e-10, limit=200)[0]
            / (fu - fl)
            for ax in range(3)
        )
        best = max(best, (math.sqrt(v2), nominal))
    return best[1], best[0]


def test_platform_limits_section_is_used_without_limits_flag(tmp_path, capsys):
    text = ELI.read_text() + "\n" + LIMITS_FAIL.read_text()
    f = tmp_path / "eli.yaml"
    f.write_text(text)
    shutil.copy(CONFIGS / "ground-site.csv", tmp_path)
    code, doc, _ = run_json(["check", f], capsys)
    assert code == 1 and len(failed_names(doc)) == 9
    # --limits wins over the file's own limits.
    code, doc, _ = run_json(["check", f, "--limits", LIMITS_PASS], capsys)
    assert code == 0 and doc["passed"] is True


# --------------------------------------------------------------------------
# every check kind at its boundary
# --------------------------------------------------------------------------

SIDES = [pytest.param(+1, id="just-fails"), pytest.param(-1, id="just-passes")]


@pytest.mark.parametrize("side", SIDES)
@pytest.mark.parametrize("bound", ["min", "max"])
def test_frequency_band_boundary(tmp_path, capsys, bound, side):
    j = 0 if bound == "min" else 5  # the lowest mode binds a minimum
    limit = F[j] * (1 + side * STEP) if bound == "min" else F[j] * (1 - side * STEP)
    code, doc, _ = check_with(tmp_path, capsys, {"frequency_hz": {bound: limit}})
    name = f"frequency: mode {j + 1} ({LABELS[j]})"
    assert code == (1 if side > 0 else 0)
    assert failed_names(doc) == ({name} if side > 0 else set())
    assert len(checks_of(doc)) == 6  # one per mode
    assert {c["kind"] for c in checks_of(doc)} == {"frequency"}
    for k in range(6):
        c = by_name(doc)[f"frequency: mode {k + 1} ({LABELS[k]})"]
        assert c["value"] == pytest.approx(F[k], rel=RTOL)
        assert c["limit"] == echo(limit)
    c = by_name(doc)[name]
    # margin = (value - limit)/limit for a minimum, (limit - value)/limit for a
    # maximum: -+1e-6 here. The value's ~1e-14 error becomes ~1e-8 relative in
    # a 1e-6 margin, so compare to 1e-6 relative.
    expected = -side * STEP / (1 + side * STEP if bound == "min" else 1 - side * STEP)
    assert c["margin"] == pytest.approx(expected, rel=1e-6)


@pytest.mark.parametrize("side", SIDES)
@pytest.mark.parametrize("select", [{"label": "Z"}, {"mode": 3}])
@pytest.mark.parametrize("bound", ["min", "max"])
def test_mode_limit_boundary(tmp_path, capsys, select, bound, side):
    limit = F_Z * (1 + side * STEP) if bound == "min" else F_Z * (1 - side * STEP)
    code, doc, _ = check_with(tmp_path, capsys, {"modes": [{**select, bound: limit}]})
    name = "mode: Z (mode 3)" if "label" in select else "mode: mode 3 (Z)"
    assert code == (1 if side > 0 else 0)
    assert [c["name"] for c in checks_of(doc)] == [name]
    c = checks_of(doc)[0]
    assert c["passed"] is (side < 0) and c["kind"] == "mode"
    assert c["value"] == pytest.approx(F_Z, rel=RTOL) and c["limit"] == echo(limit)


@pytest.mark.parametrize("side", SIDES)
def test_avoid_boundary(tmp_path, capsys, side):
    fa = 0.97 * F_Z  # phi_z (1.07 f_Z) is 10 % away, Y (0.71 f_Z) 27 %
    distance = (F_Z - fa) / fa
    margin = distance * (1 + side * STEP)
    code, doc, _ = check_with(
        tmp_path,
        capsys,
        {"avoid": [{"name": "pump", "frequency_hz": fa, "margin": margin}]},
    )
    name = f"avoid: pump {fa:.4g} Hz, mode 3 (Z)"
    assert code == (1 if side > 0 else 0)
    assert failed_names(doc) == ({name} if side > 0 else set())
    assert len(checks_of(doc)) == 6
    c = by_name(doc)[name]
    # distance = |f - fa| / fa loses a factor f/(f - fa) ~ 33 of relative
    # accuracy: still ~1e-13, inside RTOL.
    assert c["value"] == pytest.approx(distance, rel=RTOL) and c["limit"] == echo(
        margin
    )
    for k in range(6):
        d = abs(F[k] - fa) / fa
        assert by_name(doc)[f"avoid: pump {fa:.4g} Hz, mode {k + 1} ({LABELS[k]})"][
            "value"
        ] == pytest.approx(d, rel=RTOL)


@pytest.mark.parametrize("side", SIDES)
def test_separation_boundary(tmp_path, capsys, side):
    ratio = F[3] / F[2]  # phi_z / Z = 1.071, the closest pair
    limit = ratio * (1 + side * STEP)
    code, doc, _ = check_with(tmp_path, capsys, {"separation": {"min_ratio": limit}})
    assert code == (1 if side > 0 else 0)
    assert failed_names(doc) == ({"separation: modes 3-4"} if side > 0 else set())
    assert len(checks_of(doc)) == 5  # one per neighbouring pair
    for k in range(5):
        c = by_name(doc)[f"separation: modes {k + 1}-{k + 2}"]
        assert c["value"] == pytest.approx(F[k + 1] / F[k], rel=RTOL)


# With the CM 0.3 m above the spring plane, X couples with phi_y and Y with
# phi_x; the energy fractions follow from the 2x2 eigenvectors.
H_COUPLED = 0.3
COUPLED = symmetric_modes(M, RX, RY, RZ, A, B, H_COUPLED, KX, KY, KZ)


@pytest.mark.parametrize("side", SIDES)
def test_decoupling_boundary(tmp_path, capsys, side):
    energies = [e for _, _, e in COUPLED]
    worst = min(energies)
    assert 0.5 < worst < 0.99  # really coupled
    # The two modes of one coupled pair share the same dominant fraction;
    # the other pair's is well apart.
    assert sorted(energies)[2] > worst * 1.001
    limit = worst * (1 + side * STEP)
    code, doc, _ = check_with(
        tmp_path, capsys, {"decoupling": {"min_energy": limit}}, h=H_COUPLED
    )
    assert code == (1 if side > 0 else 0)
    assert len(checks_of(doc)) == 6
    values = sorted(c["value"] for c in checks_of(doc))
    # energies are ratios of eigenvector components: ~1e-14.
    assert values == pytest.approx(sorted(energies), rel=RTOL)
    failing = [c for c in checks_of(doc) if not c["passed"]]
    assert len(failing) == (2 if side > 0 else 0)
    for c in failing:
        assert c["value"] == pytest.approx(worst, rel=RTOL)
        assert c["margin"] < 0


@pytest.mark.parametrize("side", SIDES)
def test_static_deflection_boundary(tmp_path, capsys, side):
    sag = M * G / (4 * KZ)
    limit = sag * (1 - side * STEP)
    code, doc, _ = check_with(tmp_path, capsys, {"static": {"max_deflection": limit}})
    assert code == (1 if side > 0 else 0)
    (c,) = checks_of(doc)
    assert c["name"] == "static: max deflection" and c["kind"] == "static"
    assert c["value"] == pytest.approx(sag, rel=RTOL) and c["limit"] == echo(limit)
    assert c["passed"] is (side < 0)


def tension_platform(s, name="t"):
    """Four springs at x = s and x = s + 1 (y = +-1) under a CM at x = 0.

    Statics of a rigid body on equal vertical springs in one plane (h = 0
    decouples the horizontal DOFs): the far pair carries -W s / 2 each, the
    near pair W (1 + s) / 2. s = 0 puts the CM over the near pair.
    """
    k = {"x": 1.0e5, "y": 1.0e5, "z": 1.0e6}
    sup = [
        {"name": f"{side}{sgn}", "position": [x, y, 0.0], "stiffness": k}
        for side, x in (("near", s), ("far", s + 1.0))
        for sgn, y in (("+", 1.0), ("-", -1.0))
    ]
    return {
        "name": name,
        "body": {"mass": M, "radii_of_gyration": {"x": 1.0, "y": 1.0, "z": 1.0}},
        "supports": sup,
        "limits": {"static": {"no_tension": True}},
    }


@pytest.mark.parametrize("side", SIDES)
def test_tension_boundary(tmp_path, capsys, side):
    s = side * STEP
    f = write(tmp_path, tension_platform(s))
    code, doc, _ = run_json(["check", f], capsys)
    w = M * G
    assert code == (1 if side > 0 else 0)
    assert len(checks_of(doc)) == 4
    c = by_name(doc)
    for n in ("near+", "near-"):
        assert c[f"tension: support {n}"]["passed"]
        assert c[f"tension: support {n}"]["value"] == pytest.approx(
            w * (1 + s) / 2, rel=RTOL
        )
    for n in ("far+", "far-"):
        far = c[f"tension: support {n}"]
        assert far["passed"] is (side < 0) and far["limit"] == 0.0
        # -W s / 2 = -+5e-7 W is the difference of O(W) terms: absolute
        # error ~1e-15 W, so compare to 1e-9 W absolute (0.2 % of the value).
        assert far["value"] == pytest.approx(-w * s / 2, abs=1e-9 * w)
        assert far["margin"] is None  # limit 0 N: no relative margin


# Ground: a platform with h = 0 on vertical ground motion moves in bounce
# only; the point on the z axis sees |T| = |(kz4 + i w c4) / (kz4 - m w^2 + i w c4)|.
CZ = 200.0  # per support [N s/m]: zeta = 4 cz / (2 sqrt(4 kz m)) = 1 %


def t_bounce(f, c=CZ):
    w = 2 * math.pi * f
    k4, c4 = 4 * KZ, 4 * c
    return abs((k4 + 1j * w * c4) / (k4 - M * w * w + 1j * w * c4))


def ground_limits(level, band="8", criterion="VC-E", method="band-centre"):
    return {
        "response": [
            {
                "point": "top",
                "axes": ["z"],
                "method": method,
                "ground": {"bands": {band: {"z": level}}, "axes": ["z"]},
                "criterion": criterion,
            }
        ]
    }


@pytest.mark.parametrize("side", SIDES)
def test_ground_band_centre_boundary(tmp_path, capsys, side):
    fc = 10**0.9  # exact base-10 centre of the nominal 8 Hz band (IEC 61260-1)
    limit = 3.12e-6  # VC-E, Gordon (1999)
    level = limit * (1 + side * STEP) / t_bounce(fc)
    code, doc, _ = check_with(tmp_path, capsys, ground_limits(level), damping={"z": CZ})
    assert code == (1 if side > 0 else 0)
    (c,) = checks_of(doc)
    assert c["name"] == "ground: top z (VC-E)" and c["kind"] == "ground"
    assert c["value"] == pytest.approx(level * t_bounce(fc), rel=RTOL)
    assert c["limit"] == pytest.approx(limit, rel=1e-15)  # 3.12 * 1e-6
    assert c["passed"] is (side < 0)


def mean_t2_undamped(fl, fu, fn):
    """Mean of 1 / (1 - (f/fn)^2)^2 over [fl, fu] (no resonance inside)."""

    def prim(u):
        return u / (2 * (1 - u * u)) + 0.25 * math.log(abs((1 + u) / (1 - u)))

    return fn * (prim(fu / fn) - prim(fl / fn)) / (fu - fl)


def test_ground_band_integrated_value(tmp_path, capsys):
    fc = 10**1.2  # nominal 16 Hz band, well above f_Z = 6.37 Hz
    fl, fu = fc / 10**0.05, fc * 10**0.05
    level = 1e-6
    expected = level * math.sqrt(mean_t2_undamped(fl, fu, F_Z))
    code, doc, _ = check_with(
        tmp_path, capsys, ground_limits(level, band="16", method="band-integrated")
    )
    (c,) = checks_of(doc)
    # The program's band mean is a trapezoid rule on 64 log-spaced points per
    # piece (here one piece, the band); for this smooth |T|^2 ~ u^-4 its
    # error is about (width/63)^2 / 12 * |f''/f| ~ 2e-5 in |T|^2, 1e-5 in the
    # RMS (1.5e-5 observed); 1e-4 relative bounds it and still catches a
    # wrong band edge or a band-centre shortcut (1.7e-2 off here).
    assert c["value"] == pytest.approx(expected, rel=1e-4)
    assert code == 0 and c["passed"]


def test_undamped_resonance_in_a_band_is_inf_as_a_json_string(tmp_path, capsys):
    # Nominal 6.3 Hz band: 5.62-7.08 Hz holds f_Z = 6.37 Hz, no damping.
    code, doc, _ = check_with(tmp_path, capsys, ground_limits(1e-9, band="6.3"))
    assert code == 1
    (c,) = checks_of(doc)
    assert c["value"] == "inf" and c["margin"] is None and c["passed"] is False
    assert "undamped resonance" in c["detail"]


@pytest.mark.parametrize("side", SIDES)
def test_human_boundary(tmp_path, capsys, side):
    f, force = 10.0, 100.0
    w = 2 * math.pi * f
    # Undamped bounce under Fz at the CM: Z = F / (4 kz - m w^2); the point
    # on the z axis moves with Z; a_w = |Wk(f)| w^2 |Z| / sqrt(2).
    aw = wk(f) * w * w * force / abs(4 * KZ - M * w * w) / math.sqrt(2)
    limit = aw * (1 - side * STEP)
    limits = {
        "response": [
            {
                "point": "top",
                "excitation": {"force": "Fz", "amplitude": force, "frequency_hz": f},
                "human": {"weighting": "Wk", "max_aw": limit},
            }
        ]
    }
    code, doc, _ = check_with(tmp_path, capsys, limits)
    assert code == (1 if side > 0 else 0)
    (c,) = checks_of(doc)
    assert c["name"] == "human: top (Wk, 10 Hz)" and c["kind"] == "human"
    assert c["value"] == pytest.approx(aw, rel=RTOL)
    assert c["limit"] == echo(limit) and c["passed"] is (side < 0)


def test_a_limit_equal_to_the_value_passes(tmp_path, capsys):
    # checks.py: a value equal to its limit passes, with margin 0. Take the
    # program's own float for f_Z (same input, same float) as both bounds.
    _, doc, _ = check_with(tmp_path, capsys, {"modes": [{"label": "Z", "min": 1.0}]})
    v = checks_of(doc)[0]["value"]
    code, doc, _ = check_with(
        tmp_path, capsys, {"modes": [{"label": "Z", "min": v, "max": v}]}
    )
    assert code == 0
    (c,) = checks_of(doc)
    assert (c["value"], c["limit"], c["margin"], c["passed"]) == (v, echo(v), 0.0, True)


def test_pure_modes_meet_full_decoupling(tmp_path, capsys):
    # With h = 0 the mass and stiffness matrices are diagonal: every mode is
    # one DOF holding all of its kinetic energy, so 1.0 >= 1.0 must pass.
    code, doc, _ = check_with(tmp_path, capsys, {"decoupling": {"min_energy": 1.0}})
    assert all(0.0 <= c["value"] <= 1.0 for c in checks_of(doc))
    assert code == 0


# --------------------------------------------------------------------------
# JSON, JUnit, table
# --------------------------------------------------------------------------

CHECK_KEYS = {"name", "passed", "value", "limit", "margin", "detail", "kind"}


@pytest.mark.parametrize("limits", [LIMITS_PASS, LIMITS_FAIL], ids=["pass", "fail"])
def test_json_contract(capsys, limits):
    code, doc, _ = run_json(["check", ELI, "--limits", limits], capsys)
    assert {"passed", "checks", "summary", "source"} <= set(doc)
    assert doc["source"] == str(ELI)
    assert doc["passed"] is (code == 0)
    failed = 0
    for c in doc["checks"]:
        assert CHECK_KEYS <= set(c)
        assert (
            isinstance(c["passed"], bool)
            and isinstance(c["detail"], str)
            and c["detail"]
        )
        failed += not c["passed"]
        if c["margin"] is not None:
            # margin is positive when passing, negative when failing (0 passes).
            assert (c["margin"] >= 0) == c["passed"], c
    assert doc["summary"] == {"checks": len(doc["checks"]), "failed": failed}
    assert doc["passed"] is (failed == 0)
    # failures first
    flags = [c["passed"] for c in doc["checks"]]
    assert flags == sorted(flags)


def junit_of(text):
    root = ET.fromstring(text)
    suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
    assert len(suites) == 1
    return root, suites[0]


@pytest.mark.parametrize("limits", [LIMITS_PASS, LIMITS_FAIL], ids=["pass", "fail"])
def test_junit_matches_json(capsys, limits):
    code_j, doc, _ = run_json(["check", ELI, "--limits", limits], capsys)
    code, out, _ = run(["check", ELI, "--limits", limits, "--format", "junit"], capsys)
    assert code == code_j
    root, suite = junit_of(out)
    cases = suite.findall("testcase")
    assert len(cases) == len(doc["checks"])
    assert [c.get("name") for c in cases] == [c["name"] for c in doc["checks"]]
    n_failed = sum(not c["passed"] for c in doc["checks"])
    assert int(suite.get("failures")) == n_failed
    assert int(suite.get("tests")) == len(cases)
    if root is not suite:
        assert int(root.get("failures")) == n_failed
    for case, c in zip(cases, doc["checks"], strict=True):
        fails = case.findall("failure")
        if c["passed"]:
            assert fails == []
        else:
            assert len(fails) == 1 and fails[0].get("message") == c["detail"]


def test_junit_file_written_besides_stdout(tmp_path, capsys):
    target = tmp_path / "report.xml"
    code, out, _ = run(
        ["check", ELI, "--limits", LIMITS_FAIL, "--format", "json", "--junit", target],
        capsys,
    )
    assert code == 1
    doc = json.loads(out, parse_constant=_no_constant)  # stdout still JSON
    _, suite = junit_of(target.read_text())
    assert len(suite.findall("testcase")) == len(doc["checks"])
    assert int(suite.get("failures")) == 9
    assert [p.name for p in tmp_path.iterdir()] == ["report.xml"]  # no temp left
    # table on stdout + junit file
    code, out, _ = run(
        ["check", ELI, "--limits", LIMITS_PASS, "--junit", target], capsys
    )
    assert code == 0 and "PASS: all 43 checks pass" in out  # 42 and stability
    _, suite = junit_of(target.read_text())
    assert suite.get("failures") == "0" and len(suite.findall("testcase")) == 43


def test_junit_file_is_replaced_atomically(tmp_path, capsys, monkeypatch):
    target = tmp_path / "report.xml"
    # an earlier JUnit report of eli-vib (the only kind of file --junit replaces)
    code, _, _ = run(["check", ELI, "--limits", LIMITS_PASS, "--junit", target], capsys)
    assert code == 0
    previous = target.read_text()
    assert previous.startswith("<?xml")

    def boom(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", boom)
    code, _, err = run(
        ["check", ELI, "--limits", LIMITS_PASS, "--junit", target], capsys
    )
    monkeypatch.undo()
    assert (
        code == 2 and err == f"error: cannot write {target}: No space left on device\n"
    )
    # The rename failed: the old file is intact and no temporary is left.
    assert target.read_text() == previous
    assert [p.name for p in tmp_path.iterdir()] == ["report.xml"]


def table_rows(out):
    return [
        ln.split()[0] for ln in out.splitlines() if ln[:6].strip() in ("FAIL", "pass")
    ]


def test_table_failures_first_and_verdict(capsys):
    code, doc, _ = run_json(["check", ELI, "--limits", LIMITS_FAIL], capsys)
    code, out, _ = run(["check", ELI, "--limits", LIMITS_FAIL], capsys)
    assert code == 1
    rows = table_rows(out)
    assert rows == ["FAIL"] * 9 + ["pass"] * 19  # 18 and stability
    first = checks_of(doc)[0]
    last = out.rstrip("\n").splitlines()[-1]
    assert (
        last
        == f"FAIL: 9 of 28 checks failed; first: {first['name']}: {first['detail']}"
    )
    assert first["name"] == "mode: Z (mode 3)"
    code, out, _ = run(["check", ELI, "--limits", LIMITS_PASS], capsys)
    assert code == 0
    assert table_rows(out) == ["pass"] * 43
    assert out.rstrip("\n").splitlines()[-1] == "PASS: all 43 checks pass"


def test_table_output_file_has_no_colour_codes(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(sys.stdout, "isatty", lambda: True)
    target = tmp_path / "report.txt"
    code, out, _ = run(
        ["check", ELI, "--limits", LIMITS_FAIL, "--output", target], capsys
    )
    assert code == 1 and out == ""
    text = target.read_text()
    assert "\x1b[" not in text and "FAIL: 9 of 28 checks failed" in text


def test_table_verdict_is_one_line_even_when_long(tmp_path, capsys):
    lim = tmp_path / "l.yaml"
    lim.write_text(
        "limits:\n  response:\n    - point: laser_head\n"
        f"      ground: {{spectrum: {CONFIGS / 'ground-site.csv'}}}\n"
        "      criterion: VC-G\n"
    )
    code, doc, _ = run_json(["check", ELI, "--limits", lim], capsys)
    code, out, _ = run(["check", ELI, "--limits", lim], capsys)
    assert code == 1
    first = checks_of(doc)[0]
    verdict = f"FAIL: 3 of 4 checks failed; first: {first['name']}: {first['detail']}"
    assert verdict in out.splitlines()


# --------------------------------------------------------------------------
# no limits, no platform
# --------------------------------------------------------------------------


def test_platform_without_limits_is_an_error(tmp_path, capsys):
    f = write(tmp_path, platform())
    code, out, err = run(["check", f], capsys)
    assert code == 2 and out == ""
    assert err == (
        f"{f}:1:1: no limits to check: add a 'limits:' section or give --limits FILE\n"
    )


@pytest.mark.parametrize(
    ("text", "where"),
    [
        ("limits: {}\n", "1:9: limits"),
        ("{}\n", "1:1"),
        ("static: {no_tension: false}\n", "1:1"),
        ("modes: []\n", "1:1"),
    ],
)
def test_limits_asking_for_nothing_is_an_error(tmp_path, capsys, text, where):
    f = write(tmp_path, platform())
    lim = tmp_path / "l.yaml"
    lim.write_text(text)
    code, out, err = run(["check", f, "--limits", lim], capsys)
    assert code == 2 and out == ""
    assert err == f"{lim}:{where}: the limits ask for no check at all\n"


def test_empty_limits_section_in_platform_is_an_error(tmp_path, capsys):
    f = write(tmp_path, platform(limits={}))
    code, out, err = run(["check", f], capsys)
    assert code == 2 and out == ""
    assert err.startswith(f"{f}:") and err.endswith(
        ": limits: the limits ask for no check at all\n"
    )


@pytest.mark.parametrize("extra", [[], ["--limits", LIMITS_PASS]])
def test_no_platform_and_no_default_file_never_uses_the_example(
    tmp_path, capsys, monkeypatch, extra
):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["check", *extra], capsys)
    assert code == 2 and out == ""
    assert (
        err
        == "error: no platform file given and no eli-vib.yaml in the current directory\n"
    )
    assert "example" not in err


def test_default_file_in_cwd_is_used(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(
        tmp_path,
        platform(limits={"frequency_hz": {"min": F[0] * (1 + STEP)}}),
        "eli-vib.yaml",
    )
    code, doc, err = run_json(["check"], capsys)
    assert code == 1
    assert doc["source"] == "eli-vib.yaml"
    assert failed_names(doc) == {"frequency: mode 1 (X)"}
    assert "using eli-vib.yaml from the current directory" in err


# --------------------------------------------------------------------------
# bad limits input: one exact positioned line, exit 2
# --------------------------------------------------------------------------

PLATFORM_HEAD = """\
name: probe
body:
  mass: 1000
  radii_of_gyration: {x: 0.4, y: 0.6, z: 0.7}
supports:
  symmetric:
    a: 1.0
    b: 0.5
    h: 0.0
    stiffness: {x: 1.0e5, y: 2.0e5, z: 4.0e5}
points:
  top: [0, 0, 0.5]
"""
HEAD_LINES = PLATFORM_HEAD.count("\n")

# (id, limits mapping as a top-level YAML text, (line, token at which the
# error points, path below limits, message))
BAD_LIMITS = [
    (
        "unknown-key",
        "frequncy_hz: {min: 1.0}\n",
        (
            1,
            "frequncy_hz",
            "",
            "unknown key 'frequncy_hz' (did you mean 'frequency_hz'?)",
        ),
    ),
    (
        "min-above-max",
        "frequency_hz: {min: 3.0, max: 2.0}\n",
        (1, "{", "frequency_hz", "'min' (3) is above 'max' (2)"),
    ),
    (
        "unknown-curve",
        "response:\n  - point: top\n    ground: {curve: VC-Z}\n    criterion: VC-E\n",
        (3, "{", "response[0].ground", f"unknown curve 'VC-Z' (valid: {CURVES})"),
    ),
    (
        "unknown-criterion",
        "response:\n  - point: top\n    ground: {curve: VC-A}\n    criterion: VC-Q\n",
        (2, "point", "response[0]", f"unknown curve 'VC-Q' (valid: {CURVES})"),
    ),
    (
        "mode-and-label",
        "modes:\n  - {mode: 1, label: Z, min: 1.0}\n",
        (2, "{", "modes[0]", "give exactly one of 'mode' and 'label'"),
    ),
    (
        "ground-without-criterion",
        "response:\n  - point: top\n    ground: {curve: VC-A}\n",
        (
            2,
            "point",
            "response[0]",
            "a ground-vibration check needs both 'ground' and 'criterion'",
        ),
    ),
    (
        "unknown-point",
        "response:\n  - point: nowhere\n    ground: {curve: VC-A}\n    criterion: VC-E\n",
        (2, "nowhere", "response[0].point", "unknown point 'nowhere' (points: top)"),
    ),
    (
        "separation-below-1",
        "separation: {min_ratio: 0.9}\n",
        (1, "0.9", "separation.min_ratio", "must be >= 1 (got 0.9)"),
    ),
    (
        "negative-deflection",
        "static: {max_deflection: -0.1}\n",
        (1, "-0.1", "static.max_deflection", "must be > 0 (got -0.1)"),
    ),
    (
        "avoid-margin-1",
        "avoid:\n  - {name: pump, frequency_hz: 10.0, margin: 1.5}\n",
        (2, "1.5", "avoid[0].margin", "must be < 1 (got 1.5)"),
    ),
]


def _expected(text, line, token, path, message, *, file, line0, indent, prefix):
    col = text.splitlines()[line - 1].index(token) + 1
    full = ".".join(p for p in (prefix, path) if p).replace(".[", "[")
    return (
        f"{file}:{line0 + line}:{indent + col}: "
        + (f"{full}: " if full else "")
        + message
        + "\n"
    )


def _indent(text):
    return "".join("  " + ln + "\n" for ln in text.splitlines())


@pytest.mark.parametrize(
    "text,where", [b[1:] for b in BAD_LIMITS], ids=[b[0] for b in BAD_LIMITS]
)
def test_bad_limits_in_platform_file(tmp_path, capsys, text, where):
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM_HEAD + "limits:\n" + _indent(text))
    code, out, err = run(["check", f], capsys)
    assert code == 2 and out == ""
    assert err == _expected(
        text, *where, file=f, line0=HEAD_LINES + 1, indent=2, prefix="limits"
    )


@pytest.mark.parametrize("wrapped", [False, True], ids=["bare", "under-limits-key"])
@pytest.mark.parametrize(
    "text,where", [b[1:] for b in BAD_LIMITS], ids=[b[0] for b in BAD_LIMITS]
)
def test_bad_limits_in_separate_file(tmp_path, capsys, text, where, wrapped):
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM_HEAD)
    lim = tmp_path / "l.yaml"
    lim.write_text("limits:\n" + _indent(text) if wrapped else text)
    code, out, err = run(["check", f, "--limits", lim], capsys)
    assert code == 2 and out == ""
    assert err == _expected(
        text,
        *where,
        file=lim,
        line0=1 if wrapped else 0,
        indent=2 if wrapped else 0,
        prefix="limits" if wrapped else "",
    )


SPECTRUM_LIMITS = (
    "response:\n  - point: top\n    ground: {spectrum: %s}\n    criterion: VC-E\n"
)


@pytest.mark.parametrize(
    "csv,line,col,message",
    [
        (
            "band_hz,x,y,z\n1,1e-6,1e-6,1e-6\n1.25,1e-6,abc,1e-6\n",
            3,
            11,
            "must be an RMS velocity >= 0 [m/s] (got 'abc')",
        ),
        (
            "# comment\nband_hz,x,y,z\n0,1e-6,1e-6,1e-6\n",
            3,
            1,
            "must be a band centre > 0 [Hz] (got '0')",
        ),
        (
            "band_hz,x,y,z\n1,1e-6,-1e-6,1e-6\n",
            2,
            8,
            "must be an RMS velocity >= 0 [m/s] (got '-1e-6')",
        ),
        ("band_hz,x,q\n", 1, 11, "unknown column 'q' (expected x, y, z)"),
    ],
    ids=["bad-cell", "zero-band", "negative", "bad-column"],
)
def test_spectrum_csv_errors(tmp_path, capsys, csv, line, col, message):
    (tmp_path / "site.csv").write_text(csv)
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM_HEAD + "limits:\n" + _indent(SPECTRUM_LIMITS % "site.csv"))
    code, out, err = run(["check", f], capsys)
    assert code == 2 and out == ""
    assert err == f"{tmp_path / 'site.csv'}:{line}:{col}: {message}\n"


def test_spectrum_relative_to_the_limits_file(tmp_path, capsys):
    sub = tmp_path / "lim"
    sub.mkdir()
    (sub / "site.csv").write_text("band_hz,x,y,z\n8,0,0,1e-9\n")
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM_HEAD)
    lim = sub / "l.yaml"
    lim.write_text(SPECTRUM_LIMITS % "site.csv")
    code, doc, _ = run_json(["check", f, "--limits", lim], capsys)
    # No ground motion along x, y, so only z moves; 1 nm/s is far below VC-E.
    assert code == 0 and len(checks_of(doc)) == 3


def test_spectrum_without_a_checked_axis_is_an_error(tmp_path, capsys):
    # A missing column must not silently mean "no vibration" and pass.
    (tmp_path / "site.csv").write_text("band_hz,z\n8,1e-9\n")
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM_HEAD)
    lim = tmp_path / "l.yaml"
    lim.write_text(SPECTRUM_LIMITS % "site.csv")
    code, _, err = run(["check", f, "--limits", lim], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "ground.spectrum: spectrum file" in err
    assert "has no column for axis x, y (axes: x, y, z)" in err


def test_band_that_is_not_a_third_octave_centre_is_an_error(tmp_path, capsys):
    (tmp_path / "site.csv").write_text("band_hz,x,y,z\n1.3,0,0,1e-9\n")
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM_HEAD)
    lim = tmp_path / "l.yaml"
    lim.write_text(SPECTRUM_LIMITS % "site.csv")
    code, _, err = run(["check", f, "--limits", lim], capsys)
    assert code == 2
    assert err.startswith(
        f"{tmp_path / 'site.csv'}:2:1: 1.3 Hz is not a one-third-octave band centre"
    )


def test_missing_spectrum_file_exit_2_one_line(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM_HEAD + "limits:\n" + _indent(SPECTRUM_LIMITS % "nope.csv"))
    code, out, err = run(["check", f], capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1
    assert str(tmp_path / "nope.csv") in err and "not found" in err


def test_missing_spectrum_file_points_at_the_yaml_entry(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    text = SPECTRUM_LIMITS % "nope.csv"
    f.write_text(PLATFORM_HEAD + "limits:\n" + _indent(text))
    code, _, err = run(["check", f], capsys)
    line = HEAD_LINES + 1 + 3
    col = 2 + text.splitlines()[2].index("nope.csv") + 1
    assert code == 2
    assert err.startswith(f"{f}:{line}:{col}: limits.response[0].ground.spectrum: ")


# --------------------------------------------------------------------------
# --output never overwrites an input
# --------------------------------------------------------------------------


def _two_inputs(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM_HEAD)
    lim = tmp_path / "l.yaml"
    lim.write_text("frequency_hz: {min: 0.5}\n")
    return f, lim, {p: p.read_bytes() for p in (f, lim)}


@pytest.mark.parametrize("which", ["platform", "limits"])
@pytest.mark.parametrize("fmt", ["table", "json", "junit"])
def test_output_refuses_to_overwrite_inputs(tmp_path, capsys, which, fmt):
    f, lim, before = _two_inputs(tmp_path)
    target = f if which == "platform" else lim
    code, out, err = run(
        ["check", f, "--limits", lim, "--format", fmt, "--output", target], capsys
    )
    assert code == 2 and out == ""
    assert (
        err == f"error: --output {target} is an input file; refusing to overwrite it\n"
    )
    assert {p: p.read_bytes() for p in (f, lim)} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["l.yaml", "p.yaml"]


@pytest.mark.parametrize("which", ["platform", "limits"])
def test_junit_refuses_to_overwrite_inputs(tmp_path, capsys, which):
    f, lim, before = _two_inputs(tmp_path)
    target = f if which == "platform" else lim
    code, _, err = run(["check", f, "--limits", lim, "--junit", target], capsys)
    assert code == 2 and "is an input file; refusing to overwrite it" in err
    assert {p: p.read_bytes() for p in (f, lim)} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["l.yaml", "p.yaml"]


def test_junit_refusal_names_the_junit_option(tmp_path, capsys):
    f, lim, _ = _two_inputs(tmp_path)
    code, _, err = run(["check", f, "--limits", lim, "--junit", f], capsys)
    assert code == 2
    assert err == f"error: --junit {f} is an input file; refusing to overwrite it\n"


def test_output_refuses_to_overwrite_platform_via_other_spelling(
    tmp_path, capsys, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM_HEAD + "limits:\n  frequency_hz: {min: 0.5}\n")
    before = f.read_bytes()
    code, _, err = run(["check", "p.yaml", "--output", "./p.yaml"], capsys)
    assert code == 2 and "refusing to overwrite" in err
    assert f.read_bytes() == before


def test_output_refuses_to_overwrite_default_platform(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    f = tmp_path / "eli-vib.yaml"
    f.write_text(PLATFORM_HEAD + "limits:\n  frequency_hz: {min: 0.5}\n")
    before = f.read_bytes()
    # The ./eli-vib.yaml picked up without a PLATFORM argument is an input too.
    code, _, err = run(["check", "--output", "eli-vib.yaml"], capsys)
    assert f.read_bytes() == before
    assert code == 2
    assert err.endswith(
        "error: --output eli-vib.yaml is an input file; refusing to overwrite it\n"
    )


def test_output_refuses_to_overwrite_spectrum_csv(tmp_path, capsys):
    csv = tmp_path / "site.csv"
    csv.write_text("band_hz,x,y,z\n8,0,0,1e-9\n")
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM_HEAD + "limits:\n" + _indent(SPECTRUM_LIMITS % "site.csv"))
    before = csv.read_bytes()
    # A spectrum CSV the limits read is an input too.
    code, _, err = run(["check", f, "--output", csv], capsys)
    assert csv.read_bytes() == before
    assert code == 2
    assert err == f"error: --output {csv} is an input file; refusing to overwrite it\n"


def test_output_file_written_and_exit_code_kept(tmp_path, capsys):
    target = tmp_path / "r.json"
    code, out, _ = run(
        ["check", ELI, "--limits", LIMITS_FAIL, "--format", "json", "--output", target],
        capsys,
    )
    assert code == 1 and out == ""
    doc = json.loads(target.read_text(), parse_constant=_no_constant)
    assert doc["passed"] is False and doc["summary"]["failed"] == 9
