"""Acceptance tests of issue 16 (real isolators), against the issue's text only.

Every reference below is derived here by hand from the mechanics, with numpy
(and scipy's ``brentq`` for one root), never from eli-vib's code: the
platform goes in as a YAML file, the numbers come out of the command line's
JSON (``modal``, ``check``, ``sweep``, ``seismic``) and exit codes, the same
way a user meets them.

Conventions of the hand derivations (SI, body axes at the centre of mass):

* a support at ``r`` moves by ``u = X + phi x r``, so with ``q = (X, phi)``
  its displacement is ``T q``, ``T = [I, -[r]x]``; the elastic stiffness is
  ``sum T^T diag(k) T`` (supports aligned with the body axes here);
* a constant (dead) force ``F`` applied at ``r`` does work on the
  second-order motion of that point under a finite rotation,
  ``R r - r = phi x r + 1/2 phi x (phi x r) + ...``; its potential
  ``-F . (R r - r)`` has the quadratic part
  ``-1/2 [(F . phi)(r . phi) - (F . r) |phi|^2]``, i.e. the load stiffness
  ``K_g = -(sym(F r^T) - (F . r) I)`` on the rotations (the weight at the CM
  adds nothing: the CM moves by X exactly). For ``F = (0, 0, P)`` at
  ``(x, y, -h)`` that is ``-P h`` on phi_x and phi_y (the overturning term
  ``-W h`` summed over the supports);
* an air spring of effective area A, volume V and polytropic exponent n at
  gauge pressure p (load / A) has ``k = n p_abs A^2 / V`` (from
  ``p V^n = const`` and ``dV = A dz``); springs on one valve share one
  volume, so their stiffness is ``n p_abs / sum(V) a a^T`` over their
  vertical motions, ``a`` their areas.
"""

from __future__ import annotations

import json
import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import CONFIGS, run_cli
from scipy.optimize import brentq

G = 9.80665  # standard gravity [m/s^2], the value the issue's W = m g uses
ATM = 101325.0  # the issue's default atmosphere [Pa]


# --- helpers: files in, JSON out ------------------------------------------------


def write(tmp_path: Path, text: str, name: str = "platform.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def cli(capsys, *args) -> tuple[int, str, str]:
    return run_cli([str(a) for a in args], capsys)


def modal_json(capsys, path: Path) -> dict:
    code, out, err = cli(capsys, "modal", path, "--format", "json")
    assert code == 0, err
    return json.loads(out)


def freqs(doc: dict) -> np.ndarray:
    return np.array([m["frequency_hz"] for m in doc["modes"]])


def nearest(found: np.ndarray, want: float) -> float:
    """Relative distance from ``want`` to the nearest of ``found``."""
    return float(np.min(np.abs(found - want)) / abs(want))


def hand_stiffness(positions, k, kr=None) -> np.ndarray:
    """Elastic 6x6 of supports aligned with the body axes (module docstring)."""
    out = np.zeros((6, 6))
    for i, (x, y, z) in enumerate(np.asarray(positions, dtype=float)):
        t = np.zeros((3, 6))
        t[:, :3] = np.eye(3)
        t[:, 3:] = [[0.0, z, -y], [-z, 0.0, x], [y, -x, 0.0]]  # -[r]x
        out += t.T @ np.diag(np.asarray(k, dtype=float)[i]) @ t
        if kr is not None:
            out[3:, 3:] += np.diag(np.asarray(kr, dtype=float)[i])
    return out


def hand_load_stiffness(positions, forces) -> np.ndarray:
    """K_g of dead forces on the body at their points (module docstring)."""
    out = np.zeros((6, 6))
    for r, f in zip(
        np.asarray(positions, float), np.asarray(forces, float), strict=True
    ):
        outer = np.outer(f, r)
        out[3:, 3:] -= 0.5 * (outer + outer.T) - np.dot(f, r) * np.eye(3)
    return out


def hand_frequencies(mass: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Natural frequencies [Hz] of ``K v = w^2 M v`` (M diagonal, positive)."""
    s = 1.0 / np.sqrt(np.diag(mass))
    lam = np.linalg.eigvalsh(s[:, None] * k * s[None, :])
    return np.sqrt(lam) / (2 * math.pi)


def mass_matrix(m: float, radii) -> np.ndarray:
    return np.diag([m, m, m, *(m * np.asarray(radii, float) ** 2)])


def box(a: float, b: float, h: float) -> np.ndarray:
    """The four corners (+-a, +-b, -h)."""
    return np.array([[sx * a, sy * b, -h] for sx in (1, -1) for sy in (1, -1)])


def symmetric_yaml(m, radii, a, b, h, k, *, extra: str = "", damping: str = "") -> str:
    return (
        f"body:\n  mass: {m!r}\n"
        f"  radii_of_gyration: {{x: {radii[0]!r}, y: {radii[1]!r}, z: {radii[2]!r}}}\n"
        "supports:\n  symmetric:\n"
        f"    a: {a!r}\n    b: {b!r}\n    h: {h!r}\n"
        f"    stiffness: {{x: {k[0]!r}, y: {k[1]!r}, z: {k[2]!r}}}\n"
        + (f"    damping: {damping}\n" if damping else "")
        + extra
    )


def y_phix_2x2(m, rho_x, ky_total, h, roll_k, w_h) -> np.ndarray:
    """(Y, phi_x) of lateral springs ky_total at depth h [Hz], ascending.

    u_y = Y + h phi_x at every support: K = ky [[1, h], [h, h^2]] plus the
    roll stiffness of the vertical springs and the weight term -W h;
    M = diag(m, m rho_x^2). The generalized 2x2 eigenproblem by hand.
    """
    k = np.array(
        [[ky_total, ky_total * h], [ky_total * h, ky_total * h * h + roll_k - w_h]]
    )
    mm = np.diag([m, m * rho_x**2])
    lam = np.linalg.eigvals(np.linalg.solve(mm, k)).real
    return np.sort(np.sqrt(lam)) / (2 * math.pi)


def stability(doc: dict) -> dict:
    assert "stability" in doc, sorted(doc)
    st = doc["stability"]
    assert {"stable", "load_factor", "unstable_modes"} <= set(st), st
    return st


def lf_value(x) -> float:
    # unbounded: "inf" (check) or null (modal, docs/gravity.md: "the weight
    # only stiffens the platform")
    return math.inf if x in ("inf", None) else float(x)


# --- 1. gravity (load) stiffness and stability ----------------------------------


def test_y_phix_2x2_with_the_weight_term(tmp_path, capsys):
    # A stable table with a high CM: the roll pair (Y, phi_x) by hand.
    m, radii, a, b, h = 1500.0, (0.45, 0.8, 0.9), 0.9, 0.4, 0.7
    k = (3.0e4, 2.0e4, 6.0e4)
    doc = modal_json(capsys, write(tmp_path, symmetric_yaml(m, radii, a, b, h, k)))
    assert doc.get("gravity_stiffness") is True  # the default, and JSON says so
    w = m * G
    want = y_phix_2x2(m, radii[0], 4 * k[1], h, 4 * k[2] * b * b, w * h)
    f = freqs(doc)
    # Both roots of a well-conditioned 2x2 (condition ~1e2): 1e-9 relative
    # is far above round-off and far below the -W h effect (~20 %).
    for fw in want:
        assert nearest(f, fw) < 1e-9, (fw, f)
    # The same pair without the weight is measurably different (the test can fail).
    without = y_phix_2x2(m, radii[0], 4 * k[1], h, 4 * k[2] * b * b, 0.0)
    assert nearest(f, without[0]) > 1e-2
    # The matrices in the JSON (names as landed): the load stiffness is
    # diag(0, 0, 0, -W h, -W h, 0), the elastic one the hand assembly, the
    # stiffness matrix their sum (round-off of sums of ~1e5: 1e-9 absolute).
    if "gravity_stiffness_matrix" in doc:
        kg = hand_load_stiffness(box(a, b, h), [[0, 0, w / 4]] * 4)
        assert np.diag(kg)[3:5] == pytest.approx([-w * h, -w * h], rel=1e-15)
        ke = hand_stiffness(box(a, b, h), [k] * 4)
        assert np.array(doc["gravity_stiffness_matrix"]) == pytest.approx(kg, abs=1e-9)
        assert np.array(doc["elastic_stiffness_matrix"]) == pytest.approx(ke, abs=1e-9)
        assert np.array(doc["stiffness_matrix"]) == pytest.approx(ke + kg, abs=1e-9)
    st = stability(doc)
    assert st["stable"] is True and st["unstable_modes"] == []
    # Load factor: smallest lambda with K_e + lambda K_g singular. Roll:
    # det = 4 ky (4 kz b^2 - lambda W h) -> 4 kz b^2 / (W h); pitch likewise
    # with a; the smaller (b < a) governs. Yaw/translations: no K_g.
    assert lf_value(st["load_factor"]) == pytest.approx(
        4 * k[2] * b * b / (w * h), rel=1e-9
    )


@pytest.mark.parametrize("side", [+1, -1])
def test_instability_boundary_met_to_1e9(tmp_path, capsys, side):
    # Roll boundary 4 kz b^2 = W h; kz a relative 1e-9 above / below it.
    m, radii, a, b, h = 1200.0, (0.5, 0.8, 0.9), 0.9, 0.3, 1.0
    w = m * G
    kz = w * h / (4 * b * b) * (1 + side * 1e-9)
    doc = modal_json(
        capsys, write(tmp_path, symmetric_yaml(m, radii, a, b, h, (2e4, 2e4, kz)))
    )
    st = stability(doc)
    lam = lf_value(st["load_factor"])
    # 4 kz b^2/(W h) = 1 +- 1e-9; the computed value is good to ~1e-14
    # (Cholesky of a 6x6 with condition ~1e2), so 1e-11 tells the sides apart.
    assert lam == pytest.approx(4 * kz * b * b / (w * h), rel=1e-11)
    assert (lam > 1) is (side > 0)
    assert st["stable"] is (side > 0)
    if side < 0:
        assert st["unstable_modes"], st  # which motion tips: the roll


def _tall_table(tmp_path: Path) -> Path:
    # The issue's table: 1,200 kg, four supports at (+-0.9, +-0.3, -1.0).
    return write(
        tmp_path,
        symmetric_yaml(1200.0, (0.5, 0.8, 0.9), 0.9, 0.3, 1.0, (2e4, 2e4, 2.66e4))
        + "limits:\n  frequency_hz: {min: 0.3}\n",
    )


def test_tall_table_modal_reports_instability(tmp_path, capsys):
    doc = modal_json(capsys, _tall_table(tmp_path))
    st = stability(doc)
    w_h = 1200.0 * G * 1.0
    assert st["stable"] is False
    # 4 kz b^2 / (W h) = 9,576 / 11,768 (issue: 11,772 with g = 9.81)
    assert lf_value(st["load_factor"]) == pytest.approx(
        4 * 2.66e4 * 0.09 / w_h, rel=1e-9
    )
    assert any("phi_x" in json.dumps(u) for u in st["unstable_modes"]), st
    # "by how much": the negative eigenvalue of the hand (Y, phi_x) 2x2,
    # K = [[4ky, 4ky h], [4ky h, 4ky h^2 + 4kz b^2 - W h]], M = diag(m, m rho^2)
    k = np.array([[8e4, 8e4], [8e4, 8e4 + 4 * 2.66e4 * 0.09 - w_h]])
    lam = np.linalg.eigvals(np.linalg.solve(np.diag([1200.0, 1200.0 * 0.25]), k)).real
    worst = st["unstable_modes"][0]
    if "omega_squared" in worst:  # the name that landed (the issue names none)
        assert worst["omega_squared"] == pytest.approx(min(lam), rel=1e-9)
    assert lam.min() < 0 < lam.max()
    if "critical_cm_height_m" in st:  # 4 kz b^2/W; a search: 1e-8
        assert st["critical_cm_height_m"] == pytest.approx(
            4 * 2.66e4 * 0.09 / (1200.0 * G), rel=1e-8
        )


def test_tall_table_fails_check_and_says_what_to_change(tmp_path, capsys):
    path = _tall_table(tmp_path)
    code, out, err = cli(capsys, "check", path)
    assert code == 1, (out, err)
    text = out + err
    assert re.search(r"stabilit", text, re.I), text
    # What to change, by hand (lambda = 1 is the tipping point, 1.5 the
    # default margin): the largest CM height 4 kz b^2/(lambda W), the
    # smallest half-spacing sqrt(lambda W h/(4 kz)), the smallest kz
    # lambda W h/(4 b^2), or the factors on kz (lambda/lambda_0) and on the
    # spacing (its square root). The message must give at least one of them
    # (3 significant figures, as any table would print them).
    w = 1200.0 * G
    lam0 = 4 * 2.66e4 * 0.09 / (w * 1.0)  # the load factor now, 0.814
    hints = []
    for lam in (1.0, 1.5):
        hints += [
            4 * 2.66e4 * 0.09 / (lam * w),
            math.sqrt(lam * w * 1.0 / (4 * 2.66e4)),
            2 * math.sqrt(lam * w * 1.0 / (4 * 2.66e4)),
            lam * w * 1.0 / (4 * 0.09),
            lam / lam0,  # "supports 1.23x as stiff"
            math.sqrt(lam / lam0),  # "supports 1.11x as far apart"
        ]
    numbers = [
        float(x)
        for x in re.findall(r"\d[\d,]*\.?\d*(?:e[-+]?\d+)?", text.replace(",", ""))
    ]
    assert any(any(abs(n - h) <= 5e-3 * h for n in numbers) for h in hints), (
        f"no CM height, spacing or stiffness that would be stable in:\n{text}"
    )
    code, out, _ = cli(capsys, "check", path, "--format", "json")
    assert code == 1
    doc = json.loads(out)
    failed = [c for c in doc["checks"] if not c["passed"]]
    assert any(c["name"].startswith("stability") for c in failed), failed
    assert doc["passed"] is False


def test_stable_but_below_the_margin_fails_min_load_factor(tmp_path, capsys):
    # lambda = 4 kz b^2/(W h) = 1.3: stable, below the default 1.5 margin,
    # above a required 1.2.
    m, radii, a, b, h = 1200.0, (0.5, 0.8, 0.9), 0.9, 0.3, 1.0
    kz = 1.3 * m * G * h / (4 * b * b)
    base = symmetric_yaml(m, radii, a, b, h, (2e4, 2e4, kz))
    code, out, err = cli(
        capsys,
        "check",
        write(tmp_path, base + "limits:\n  frequency_hz: {min: 0.1}\n"),
        "--format",
        "json",
    )
    assert code == 1, err
    names = [c["name"] for c in json.loads(out)["checks"] if not c["passed"]]
    assert any(n.startswith("stability") for n in names), names
    limits = (
        "limits:\n  frequency_hz: {min: 0.1}\n  stability: {min_load_factor: 1.2}\n"
    )
    code, out, err = cli(
        capsys, "check", write(tmp_path, base + limits, "b.yaml"), "--format", "json"
    )
    assert code == 0, (out, err)
    stab = [c for c in json.loads(out)["checks"] if c["name"].startswith("stability")]
    assert stab and stab[0]["value"] == pytest.approx(1.3, rel=1e-9)


def test_inverted_pendulum(tmp_path, capsys):
    # One support a height h under the CM with rotational stiffness k_t
    # about x and y, held laterally by stiff springs. Constraint Y = -h phi_x:
    # T = 1/2 (J + m h^2) phi'^2, V = 1/2 (k_t - W h) phi^2.
    m, rho, h, k_t = 800.0, 0.6, 0.5, 2.0e4
    w = m * G
    k_lat, kz, k_yaw = 1.0e10, 1.0e7, 5.0e3  # z and yaw springs: no free modes
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: {rho}, y: {rho}, z: 0.7}}\n"
        "supports:\n"
        f"  - {{position: [0, 0, {-h}], stiffness: {{x: {k_lat}, y: {k_lat}, z: {kz}}},\n"
        f"     rotational_stiffness: {{x: {k_t}, y: {k_t}, z: {k_yaw}}}}}\n"
    )
    f = freqs(modal_json(capsys, write(tmp_path, text)))
    limit = math.sqrt((k_t - w * h) / (m * rho**2 + m * h * h)) / (2 * math.pi)
    # Exact 2x2 with the finite lateral spring (K = [[k, k h], [k h,
    # k h^2 + k_t - W h]]): 1e-9 relative.
    exact = y_phix_2x2(m, rho, k_lat, h, k_t, w * h)
    assert nearest(f, exact[0]) < 1e-9, (exact, f)
    # The constrained limit: the lateral spring's compliance lowers f by
    # the order of w^2 m / k_lat (2.7e-6 here), 5.4e-7 by the 2x2; 1e-6 bounds it.
    assert nearest(f, limit) < 1e-6, (limit, f)
    # It appears twice (about x and about y: the same numbers).
    assert np.sum(np.abs(f - limit) < 1e-6 * limit) == 2


def test_hanging_body_is_a_compound_pendulum(tmp_path, capsys):
    # Support a length L above the CM (the body hangs: tension), stiff
    # springs. Constraint Y = L phi_x: w^2 = W L/(J + m L^2) = g L/(L^2 + rho^2).
    m, rho, length = 50.0, 0.2, 1.5
    k_stiff, k_yaw = 1.0e10, 1.0e2  # a small yaw spring against the free phi_z
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: {rho}, y: {rho}, z: 0.25}}\n"
        "supports:\n"
        f"  - {{position: [0, 0, {length}], "
        f"stiffness: {{x: {k_stiff}, y: {k_stiff}, z: {k_stiff}}},\n"
        f"     rotational_stiffness: {{x: 0, y: 0, z: {k_yaw}}}}}\n"
    )
    doc = modal_json(capsys, write(tmp_path, text))
    f = freqs(doc)
    want = math.sqrt(G * length / (length**2 + rho**2)) / (2 * math.pi)
    # Stiff springs: the shift is of the order w^2 m / k = 3e-8; 1e-7 bounds it.
    assert np.sum(np.abs(f - want) < 1e-7 * want) == 2, (want, f)
    # The small body limit sqrt(g/L) is 1.8 % off for rho/L = 0.13: only a sanity bound.
    assert want == pytest.approx(math.sqrt(G / length) / (2 * math.pi), rel=0.02)
    st = stability(doc)
    assert st["stable"] is True  # tension stiffens: the weight never tips it
    assert lf_value(st["load_factor"]) == math.inf


def test_gravity_stiffness_false_is_the_paper(tmp_path, capsys):
    # gravity_stiffness: false at the top level: the elastic stiffness only,
    # the paper's closed forms agree with the modal solution.
    m, radii, a, b, h = 1500.0, (0.45, 0.8, 0.9), 0.9, 0.4, 0.7
    k = (3.0e4, 2.0e4, 6.0e4)
    text = "gravity_stiffness: false\n" + symmetric_yaml(m, radii, a, b, h, k)
    doc = modal_json(capsys, write(tmp_path, text))
    assert doc.get("gravity_stiffness") is False
    f = np.sort(freqs(doc))
    want = hand_frequencies(
        mass_matrix(m, radii), hand_stiffness(box(a, b, h), [k] * 4)
    )
    assert f == pytest.approx(want, rel=1e-9)  # round-off of a 6x6, cond ~1e2
    cf = doc["closed_form"]
    paper = np.sort([cf[f"p{i}"] for i in range(1, 7)]) / (2 * math.pi)
    assert paper == pytest.approx(f, rel=1e-9)
    # gravity on: the two rocking pairs move, the rest not (the test can fail)
    on_text = symmetric_yaml(m, radii, a, b, h, k)
    on = np.sort(freqs(modal_json(capsys, write(tmp_path, on_text, "on.yaml"))))
    kg = hand_load_stiffness(box(a, b, h), [[0, 0, m * G / 4]] * 4)
    want_on = hand_frequencies(
        mass_matrix(m, radii), hand_stiffness(box(a, b, h), [k] * 4) + kg
    )
    assert on == pytest.approx(want_on, rel=1e-9)
    assert np.max(np.abs(on - f) / f) > 1e-2
    # with the weight the closed forms carry the same -W h (the choice that
    # landed; the issue allows it): they still agree with the modes
    doc_on = modal_json(capsys, tmp_path / "on.yaml")
    cf_on = doc_on["closed_form"]
    paper_on = np.sort([cf_on[f"p{i}"] for i in range(1, 7)]) / (2 * math.pi)
    assert paper_on == pytest.approx(on, rel=1e-9)


# --- 2. air springs and levelling valves ------------------------------------------


def air_support(name, pos, area, volume, *, valve=None, n=1.4, pend=None, lateral=None):
    pos, area, volume = [float(x) for x in pos], float(area), float(volume)
    air = f"{{area: {area!r}, volume: {volume!r}, polytropic: {n!r}"
    air += f", pendulum_length: {pend!r}}}" if pend else "}"
    line = f"  - name: {name}\n    position: [{pos[0]!r}, {pos[1]!r}, {pos[2]!r}]\n"
    line += f"    air: {air}\n"
    if lateral is not None:
        line += f"    stiffness: {{x: {lateral!r}, y: {lateral!r}}}\n"
    if valve is not None:
        line += f"    levelling: {valve}\n"
    return line


def air_table(m, radii, corners, area, volume, valves, *, lateral=2.0e4, pend=None):
    text = (
        f"body:\n  mass: {m!r}\n"
        f"  radii_of_gyration: {{x: {radii[0]!r}, y: {radii[1]!r}, z: {radii[2]!r}}}\n"
        "supports:\n"
    )
    for i, pos in enumerate(corners):
        a = area[i] if isinstance(area, (list, tuple)) else area
        text += air_support(
            f"iso-{i + 1}", pos, a, volume, valve=valves[i], lateral=lateral, pend=pend
        )
    return text


def air_bounce_hz(load, area, volume, n=1.4, atm=ATM) -> float:
    # k = n p_abs A^2/V with p = load/A; w^2 = k/(load/g):
    # f = sqrt(n g A p_abs/(V p_gauge))/(2 pi), the issue's formula.
    p = load / area
    return math.sqrt(n * G * area * (p + atm) / (volume * p)) / (2 * math.pi)


def test_air_spring_bounce_four_valves(tmp_path, capsys):
    m, radii = 900.0, (0.5, 0.7, 0.8)
    corners = box(0.6, 0.45, 0.25)
    area, volume = 7.9e-3, 2.1e-3
    path = write(
        tmp_path, air_table(m, radii, corners, area, volume, ["A", "B", "C", "D"])
    )
    code, out, err = cli(capsys, "modal", path, "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    # Symmetric: each carries W/4 whatever the split rule; Z is decoupled
    # (K_g has no Z term): w^2 = 4 k/m exactly.
    want = air_bounce_hz(m * G / 4, area, volume)
    assert nearest(freqs(doc), want) < 1e-9, (want, freqs(doc))
    # More than three valves: the valves do not determine the split: warned.
    assert re.search(r"valve", err, re.I), err
    # A levelled air spring has no static sag: no sag warning.
    assert not re.search(r"\bsag\b", err, re.I), err
    assert not any(re.search(r"\bsag\b", w, re.I) for w in doc.get("warnings", []))


def test_air_spring_doubling_payload_changes_f_only_via_atmosphere(tmp_path, capsys):
    radii = (0.5, 0.7, 0.8)
    corners = box(0.6, 0.45, 0.25)
    area, volume = 7.9e-3, 2.1e-3
    valves = ["A", "A", "B", "C"]  # three valves, two slaved: no warning needed
    f = []
    for m in (700.0, 1400.0):
        path = write(
            tmp_path, air_table(m, radii, corners, area, volume, valves), f"{m}.yaml"
        )
        doc = modal_json(capsys, path)
        zmodes = [md for md in doc["modes"] if md["energy"]["Z"] > 0.999]
        assert zmodes, doc["modes"]
        f.append(zmodes[0]["frequency_hz"])
    # f^2 ~ p_abs/p_gauge = 1 + atm/p_gauge: the ratio by hand, 1e-9.
    p1 = 700.0 * G / 4 / area
    ratio = math.sqrt((1 + ATM / (2 * p1)) / (1 + ATM / p1))
    assert f[1] / f[0] == pytest.approx(ratio, rel=1e-9)
    assert f[1] / f[0] != pytest.approx(1.0, rel=1e-3)  # not payload-independent


def test_three_valve_table_loads_are_three_point_equilibrium(tmp_path, capsys):
    # Front valves A, B (one isolator each), rear valve C slaving two
    # isolators of unequal area; the CM is off the centre of the pattern.
    m, radii = 1100.0, (0.5, 0.7, 0.8)
    pos = np.array(
        [[0.5, 0.42, -0.3], [0.5, -0.38, -0.3], [-0.7, 0.45, -0.3], [-0.7, -0.4, -0.3]]
    )
    area = [7.9e-3, 7.9e-3, 6.0e-3, 9.0e-3]
    path = write(tmp_path, air_table(m, radii, pos, area, 2.1e-3, ["A", "B", "C", "C"]))
    code, out, err = cli(capsys, "modal", path, "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    w = m * G
    # Group C acts at its area centroid; three vertical forces balance the
    # weight and its moments about the CM: a 3x3 by hand.
    ac = area[2] + area[3]
    xc = (area[2] * pos[2, 0] + area[3] * pos[3, 0]) / ac
    yc = (area[2] * pos[2, 1] + area[3] * pos[3, 1]) / ac
    eq = np.array(
        [[1.0, 1.0, 1.0], [pos[0, 1], pos[1, 1], yc], [pos[0, 0], pos[1, 0], xc]]
    )
    pa, pb, pc = np.linalg.solve(eq, [w, 0.0, 0.0])
    # one pressure in group C: its members carry in proportion to their areas
    want = [pa, pb, pc * area[2] / ac, pc * area[3] / ac]
    got = [s["reaction"]["z"] for s in doc["static"]["supports"]]
    # A 3x3 solve: 1e-9 relative of the weight.
    assert got == pytest.approx(want, abs=1e-9 * w)
    assert not re.search(r"\bsag\b", err, re.I), err
    # three valves determine the split: no "more than three valves" warning
    assert not re.search(r"do not determine|use 3", err, re.I), err


def test_three_valve_table_roll_about_the_slaved_pair(tmp_path, capsys):
    # Mirror-symmetric in y: front A at (a, b), B at (a, -b), rear pair on
    # valve C at (-a, +-c), equal areas. The rear pair shares its air: its
    # rank-one stiffness n p/(2V) A^2 [1 1]^T[1 1] sees z1 + z2 only, and a
    # roll phi_x moves them by +-c phi: no roll stiffness from the rear.
    # Roll: 2 k_A b^2 from the front, lateral pendulum stages P/L at the
    # load points, and -W h. Y-phi_z and phi_x-phi_z decouple (sum x = 0,
    # mirror symmetry), so (Y, phi_x) is a hand 2x2.
    m, radii = 1000.0, (0.5, 0.7, 0.8)
    a, b, c, h = 0.6, 0.45, 0.45, 0.2
    area, volume, n, pend = 7.9e-3, 2.1e-3, 1.4, 0.25
    pos = [[a, b, -h], [a, -b, -h], [-a, c, -h], [-a, -c, -h]]
    text = air_table(
        m, radii, pos, area, volume, ["A", "B", "C", "C"], lateral=None, pend=pend
    )
    doc = modal_json(capsys, write(tmp_path, text))
    w = m * G
    load = w / 4  # three-point equilibrium of this symmetric layout
    k_front = n * (load / area + ATM) * area**2 / volume
    want = y_phix_2x2(m, radii[0], 4 * load / pend, h, 2 * k_front * b * b, w * h)
    f = freqs(doc)
    for fw in want:
        assert nearest(f, fw) < 1e-9, (want, f)
    # Four separate springs (what eli-vib did before) would be stiffer in roll:
    separate = y_phix_2x2(
        m,
        radii[0],
        4 * load / pend,
        h,
        2 * k_front * b * b + 2 * k_front * c * c,
        w * h,
    )
    assert nearest(f, separate[0]) > 1e-2


def test_three_valve_table_all_modes_by_hand(tmp_path, capsys):
    # The unsymmetric table of the loads test: all six frequencies from a
    # hand 6x6 (lateral springs, front springs alone, the rear group's rank
    # one on its members' vertical motions, K_g of the three-point loads).
    m, radii = 1100.0, (0.5, 0.7, 0.8)
    pos = np.array(
        [[0.5, 0.42, -0.3], [0.5, -0.38, -0.3], [-0.7, 0.45, -0.3], [-0.7, -0.4, -0.3]]
    )
    area = np.array([7.9e-3, 7.9e-3, 6.0e-3, 9.0e-3])
    volume, n, k_lat = 2.1e-3, 1.4, 2.0e4
    text = air_table(
        m, radii, pos, list(area), volume, ["A", "B", "C", "C"], lateral=k_lat
    )
    doc = modal_json(capsys, write(tmp_path, text))
    w = m * G
    ac = area[2] + area[3]
    xc, yc = (area[2:] @ pos[2:, 0]) / ac, (area[2:] @ pos[2:, 1]) / ac
    eq = np.array(
        [[1.0, 1.0, 1.0], [pos[0, 1], pos[1, 1], yc], [pos[0, 0], pos[1, 0], xc]]
    )
    pa, pb, pc = np.linalg.solve(eq, [w, 0.0, 0.0])
    loads = np.array([pa, pb, pc * area[2] / ac, pc * area[3] / ac])
    k = hand_stiffness(pos, [[k_lat, k_lat, 0.0]] * 4)
    tz = np.array([[0, 0, 1, y, -x, 0] for x, y, _ in pos], dtype=float)  # u_z rows
    for i in (0, 1):  # own valves
        kz = n * (loads[i] / area[i] + ATM) * area[i] ** 2 / volume
        k += kz * np.outer(tz[i], tz[i])
    p_c = pc / ac + ATM  # the rear group: one pressure, one volume 2V
    g_row = area[2] * tz[2] + area[3] * tz[3]
    k += n * p_c / (2 * volume) * np.outer(g_row, g_row)
    k += hand_load_stiffness(pos, [[0.0, 0.0, p] for p in loads])
    want = hand_frequencies(mass_matrix(m, radii), k)
    assert np.sort(freqs(doc)) == pytest.approx(want, rel=1e-8)  # 6x6, cond ~1e3


# --- 3. elastomer mounts --------------------------------------------------------


ROWS = [[1.0, 1.2, 0.08], [5.0, 1.45, 0.12], [20.0, 1.7, 0.16], [100.0, 2.0, 0.2]]


def table_at(rows, f: float, col: int) -> float:
    """log-log interpolation of the table, constant beyond its ends (the issue)."""
    t = np.asarray(rows, float)
    lf = np.log(np.clip(f, t[0, 0], t[-1, 0]))
    return float(np.exp(np.interp(lf, np.log(t[:, 0]), np.log(t[:, col]))))


def test_elastomer_mode_solves_its_own_frequency(tmp_path, capsys):
    # One support at the CM: every axis is a one-DOF oscillator. Table on z
    # only; x keeps its static stiffness.
    m, kx, kz = 400.0, 3.0e5, 2.0e5
    rows = json.dumps(ROWS)
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}\n"
        "supports:\n"
        f"  - position: [0, 0, 0]\n    stiffness: {{x: {kx}, y: {1.3 * kx}, z: {kz}}}\n"
        "    rotational_stiffness: {x: 4.0e4, y: 5.0e4, z: 6.0e4}\n"
        f"    dynamic: {{z: {rows}}}\n"
    )
    doc = modal_json(capsys, write(tmp_path, text))
    f = freqs(doc)

    def residual(fz: float) -> float:  # f - sqrt(k(f)/m)/2pi, k real part
        return fz - math.sqrt(kz * table_at(ROWS, fz, 1) / m) / (2 * math.pi)

    want = brentq(residual, 0.1, 200.0, xtol=1e-14, rtol=1e-14)
    # the issue iterates to 1e-10: 1e-8 relative leaves room.
    assert nearest(f, want) < 1e-8, (want, f)
    static = math.sqrt(kz / m) / (2 * math.pi)
    assert nearest(f, static) > 0.1  # ratio ~1.4 there: the table acts
    assert nearest(f, math.sqrt(kx / m) / (2 * math.pi)) < 1e-9  # x untouched
    # the mode's loss factor: the table's eta at the mode's own frequency (the
    # whole mode's strain energy is in that one table); field names as landed
    z = next(md for md in doc["modes"] if md["energy"]["Z"] > 0.999)
    if "loss_factor" in z:
        assert z["loss_factor"] == pytest.approx(table_at(ROWS, want, 2), rel=1e-8)
        assert z["static_frequency_hz"] == pytest.approx(static, rel=1e-12)


def test_elastomer_sweep_is_the_direct_complex_solve(tmp_path, capsys):
    m, kz = 400.0, 2.0e5
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}\n"
        "supports:\n"
        f"  - position: [0, 0, 0]\n    stiffness: {{x: 3.0e5, y: 3.5e5, z: {kz}}}\n"
        "    rotational_stiffness: {x: 4.0e4, y: 5.0e4, z: 6.0e4}\n"
        f"    dynamic: {json.dumps(ROWS)}\n"
    )
    path = write(tmp_path, text)
    code, out, err = cli(
        capsys,
        "sweep",
        path,
        "--force",
        "Fz",
        "--from",
        "0.5",
        "--to",
        "150",
        "--points",
        "60",
        "--format",
        "json",
    )
    assert code == 0, err
    doc = json.loads(out)
    fr = np.array(doc["frequency_hz"])
    amp = np.array(doc["response"]["Z"]["amplitude"], dtype=float)
    # Z = F / (kz ratio(f) (1 + i eta(f)) - m w^2), F = 1 N (ends held constant).
    want = np.array(
        [
            abs(
                1.0
                / (
                    kz * table_at(ROWS, x, 1) * (1 + 1j * table_at(ROWS, x, 2))
                    - m * (2 * math.pi * x) ** 2
                )
            )
            for x in fr
        ]
    )
    # one complex division per frequency: 1e-9 relative.
    assert amp == pytest.approx(want, rel=1e-9)
    # the ends of the table are exceeded (0.5 Hz, 150 Hz): warned
    assert re.search(r"table", err, re.I), err


# --- 4. total support loads -----------------------------------------------------


ZETA = 0.05


def _seismic_table(tmp_path: Path, m: float, sa: float, limits: str) -> Path:
    # Symmetric table, dampers giving the decoupled Z mode exactly 5 %
    # (4 c = 2 zeta sqrt(4 kz m)), a flat CSV spectrum at 5 % (no damping
    # correction), Z loaded only: one mode participates fully.
    kz = 2.5e5
    c = 2 * ZETA * math.sqrt(4 * kz * m) / 4
    (tmp_path / "flat.csv").write_text(
        f"period (s), sa (m/s2)\n0.01, {sa!r}\n10.0, {sa!r}\n", encoding="utf-8"
    )
    text = symmetric_yaml(
        m,
        (0.6, 0.7, 0.8),
        0.8,
        0.6,
        0.2,
        (1.0e5, 1.0e5, kz),
        damping=f"{{x: 0, y: 0, z: {c!r}}}",
    ) + (
        "seismic:\n  spectrum: {code: CSV, file: flat.csv}\n  directions: [Z]\n"
        + limits
    )
    return write(tmp_path, text)


def _one_dof_dynamic(m: float, sa: float) -> float:
    # peak spring + damper force of the mode (a quarter period apart):
    # m Sa sqrt(1 + 4 zeta^2), shared by four supports (the issue's formula).
    return m * sa * math.sqrt(1 + 4 * ZETA**2) / 4


def test_seismic_lift_off_fails_the_gate(tmp_path, capsys):
    # The issue's numbers: static 10,220 N per support, seismic +-10,230 N.
    m = 4 * 10220.0 / G
    sa = 4 * 10230.0 / (m * math.sqrt(1 + 4 * ZETA**2))
    assert _one_dof_dynamic(m, sa) == pytest.approx(10230.0)
    path = _seismic_table(tmp_path, m, sa, "limits:\n  support_load:\n    - {min: 0}\n")
    code, out, err = cli(capsys, "check", path, "--format", "json")
    assert code == 1, (out, err)
    doc = json.loads(out)
    loads = [c for c in doc["checks"] if c["name"].startswith("support_load")]
    assert loads, [c["name"] for c in doc["checks"]]
    failed = [c for c in loads if not c["passed"]]
    # every support lifts off (one check per support, or one for all of them
    # with the governing value: the issue allows either)
    assert failed, loads
    # governing total load: static - dynamic = -10 N (1e-6 N: the spectrum
    # and the mode are exact to round-off, ~1e-12 of 1e4 N).
    for c in failed:
        assert c["value"] == pytest.approx(10220.0 - 10230.0, abs=1e-6)


def test_seismic_one_dof_total_loads_by_hand(tmp_path, capsys):
    m, sa = 1000.0, 4.0
    static = m * G / 4
    dyn = _one_dof_dynamic(m, sa)
    path = _seismic_table(
        tmp_path,
        m,
        sa,
        f"limits:\n  support_load:\n    - {{min: 0, max: {static + dyn + 1.0!r}}}\n",
    )
    code, out, err = cli(capsys, "check", path, "--format", "json")
    assert code == 0, (out, err)
    loads = [
        c for c in json.loads(out)["checks"] if c["name"].startswith("support_load")
    ]
    assert loads
    values = sorted(c["value"] for c in loads)
    # governing values are static +- dyn (compression positive), 1e-9 rel.
    for v in values:
        assert min(abs(v - (static - dyn)), abs(v - (static + dyn))) < 1e-9 * static
    # the same max limit 2 N lower fails (the check can fail)
    path = _seismic_table(
        tmp_path,
        m,
        sa,
        f"limits:\n  support_load:\n    - {{min: 0, max: {static + dyn - 1.0!r}}}\n",
    )
    code, out, err = cli(capsys, "check", path, "--format", "json")
    assert code == 1, (out, err)
    # seismic reports the total loads per support: static +- dyn
    code, out, err = cli(capsys, "seismic", path, "--format", "json")
    assert code == 0, err
    text = json.dumps(json.loads(out))
    for want in (static + dyn, static - dyn):
        nums = [float(x) for x in re.findall(r"-?\d+\.\d+(?:e[-+]?\d+)?", text)]
        assert any(abs(x - want) < 1e-6 for x in nums), (want, "total loads missing")


def test_load_rating_fails_support_load_and_warns_in_modal(tmp_path, capsys):
    # Four mechanical supports carrying W/4 = 2,451.7 N each; one rated to
    # 2,000 N: a support_load failure in check, a warning in modal.
    m = 1000.0
    sup = ""
    for i, (x, y, z) in enumerate(box(0.8, 0.6, 0.2)):
        sup += (
            f"  - name: s{i}\n    position: [{x}, {y}, {z}]\n"
            "    stiffness: {x: 1.0e5, y: 1.0e5, z: 2.5e5}\n"
        )
        if i == 2:
            sup += "    load_rating: {min: 200, max: 2000}\n"
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.6, y: 0.7, z: 0.8}}\n"
        "supports:\n" + sup + "limits:\n  frequency_hz: {min: 0.1}\n"
    )
    path = write(tmp_path, text)
    code, out, err = cli(capsys, "modal", path)
    assert code == 0
    assert re.search(r"s2", err) and re.search(r"rat", err, re.I), err
    code, out, err = cli(capsys, "check", path, "--format", "json")
    assert code == 1, (out, err)
    failed = [c for c in json.loads(out)["checks"] if not c["passed"]]
    assert [c["name"].startswith("support_load") for c in failed] == [True], failed
    assert failed[0]["value"] == pytest.approx(m * G / 4, rel=1e-9)


# --- bad input: one positioned line each, exit 2 --------------------------------


BAD = Path(__file__).parent / "bad_inputs" / "isolators"
BAD_CASES = {
    # file: (field path the message must name, line of the offending field)
    "air_tension.yaml": ("supports[0].air", 5),
    "air_four_valves_tension.yaml": ("supports[2].air", 6),
    "air_unknown_valve.yaml": ("supports[2].levelling", 14),
    "air_and_stiffness_z.yaml": ("supports[0].stiffness.z", 5),
    "air_two_valves.yaml": ("supports", 4),
    "air_not_upright.yaml": ("supports[0].orientation", 6),
    "air_polytropic_out_of_range.yaml": ("supports[0].air.polytropic", 3),
    "atmosphere_in_hpa.yaml": ("atmosphere", 2),
    "gravity_stiffness_word.yaml": ("gravity_stiffness", 4),
    "levelling_without_air.yaml": ("supports[0].levelling", 6),
    "valves_without_air.yaml": ("valves", 1),
    "load_rating_order.yaml": ("supports[0].load_rating", 5),
    "dynamic_bad_row.yaml": ("supports[0].dynamic", 6),
    "dynamic_zero_ratio.yaml": ("supports[0].dynamic.z", 6),
    "stability_margin_negative.yaml": ("limits.stability.min_load_factor", 7),
    "support_load_unknown.yaml": ("limits.support_load[0].support", 7),
    "support_load_min_above_max.yaml": ("limits.support_load[0]", 7),
    "air_tiny_area_volume.yaml": ("supports[0].air.area", 4),
    "air_mixed_polytropic.yaml": ("supports[3].air.polytropic", 6),
    "air_valves_on_a_line.yaml": ("supports", 4),
}


@pytest.mark.parametrize("name", sorted(BAD_CASES))
def test_bad_isolator_input_is_one_positioned_line(capsys, name):
    path = BAD / name
    command = "check" if "limits" in path.read_text(encoding="utf-8") else "modal"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code, out, err = cli(capsys, command, path)
    # no numpy warning on the way to the message (overflow, 0/0)
    assert not [str(w.message) for w in caught], [str(w.message) for w in caught]
    assert code == 2, (code, out, err)
    lines = [
        ln for ln in err.splitlines() if ln.strip() and not ln.startswith("warning:")
    ]
    assert len(lines) == 1, err
    field, line = BAD_CASES[name]
    m = re.match(re.escape(str(path)) + r":(\d+):(\d+): (\S+): ", lines[0])
    assert m, lines[0]
    assert m[3].startswith(field), lines[0]
    if line is not None:
        assert int(m[1]) == line, lines[0]
    assert "Traceback" not in err


def test_bad_isolator_corpus_is_complete():
    assert sorted(BAD_CASES) == sorted(p.name for p in BAD.glob("*.yaml"))


def test_simulate_total_loads_are_the_history_extremes(tmp_path, capsys):
    # Free bounce from Z = +1 mm, no damping, symmetric: Z(t) = 1 mm cos(w t)
    # (Z decoupled; the load stiffness has no Z term). Each support's
    # compression is W/4 - kz Z(t): min W/4 - kz mm at t = 0, max W/4 + kz mm
    # at t = T/2, a sample with dt = T/100 (cos(pi + 1e-16) = -1 to 1e-32).
    m, kz, z0 = 1000.0, 2.5e5, 1.0e-3
    period = 2 * math.pi / math.sqrt(4 * kz / m)
    path = write(
        tmp_path, symmetric_yaml(m, (0.6, 0.7, 0.8), 0.8, 0.6, 0.2, (1e5, 1e5, kz))
    )
    code, out, err = cli(
        capsys,
        "simulate",
        path,
        "--initial",
        f"Z={z0!r}",
        "--duration",
        repr(period),
        "--dt",
        repr(period / 100),
        "--history",
        "--format",
        "json",
    )
    assert code == 0, err
    doc = json.loads(out)
    loads = doc["support_loads"]
    assert len(loads) == 4
    static = m * G / 4
    for name, v in loads.items():
        # 1e-9 of kz z0: the exact recursion of an undamped mode (no drift)
        assert v["static"] == pytest.approx(static, rel=1e-12)
        assert v["min"] == pytest.approx(static - kz * z0, abs=1e-9 * kz * z0)
        assert v["max"] == pytest.approx(static + kz * z0, abs=1e-9 * kz * z0)
        # against the history itself: its force extremes, either sign convention
        force = np.array(doc["history"]["supports"][name]["force"]["z"], dtype=float)
        assert max(abs(force.max()), abs(force.min())) == pytest.approx(
            v["max"] - static, rel=1e-12
        )


def test_tolerance_study_gives_the_probability_of_instability(tmp_path, capsys):
    # lambda = 4 kz b^2/(W h) is proportional to kz: nominal 1.05, kz uniform
    # +-10 % -> lambda uniform on [0.945, 1.155]; with the margin at 1 the
    # stability check fails with P = (1 - 0.945)/0.21 = 0.2619.
    m, radii, a, b, h = 1200.0, (0.5, 0.8, 0.9), 0.9, 0.3, 1.0
    kz = 1.05 * m * G * h / (4 * b * b)
    text = symmetric_yaml(m, radii, a, b, h, (2e4, 2e4, kz)) + (
        "limits:\n  frequency_hz: {min: 0.01}\n  stability: {min_load_factor: 1.0}\n"
    )
    path = write(tmp_path, text)
    code, out, err = cli(
        capsys,
        "study",
        path,
        "--tolerance",
        "supports.symmetric.stiffness.z=±10%",
        "--samples",
        "4096",
        "--seed",
        "3",
        "--format",
        "json",
    )
    assert code == 0, err
    probs = json.loads(out)["failure_probability"]
    stab = {k: p for k, p in probs.items() if k.startswith("stability")}
    assert stab, probs
    # scrambled Sobol in 1D: the error of a fraction is ~1/N; 0.01 is ample
    # and far from 0 or 1 (the test can fail both ways).
    want = (1 - 0.945) / 0.21
    for p in stab.values():
        assert p == pytest.approx(want, abs=0.01)
    # and the probability of instability itself (the issue's words), which
    # needs no limits: the same fraction
    doc = json.loads(out)
    assert "stability" in doc, sorted(doc)
    assert doc["stability"]["probability"] == pytest.approx(want, abs=0.01)


def test_harmonic_support_load_at_its_frequency(tmp_path, capsys):
    # Undamped symmetric table, Fz = F cos(w t) at the CM: Z = F/(4 kz - m w^2),
    # each support's force kz Z; total load W/4 +- |kz F/(4 kz - m w^2)|.
    m, kz, force, f = 1000.0, 2.5e5, 2000.0, 3.0
    w = 2 * math.pi * f
    dyn = abs(kz * force / (4 * kz - m * w * w))
    static = m * G / 4
    limit = static + dyn
    for delta, code_want in ((+1.0, 0), (-1.0, 1)):  # 1 N either side of the max
        lim = (
            "limits:\n  support_load:\n"
            f"    - {{min: 0, max: {limit + delta!r}, at_hz: {f!r},"
            f" excitation: {{force: Fz, amplitude: {force!r}}}}}\n"
        )
        path = write(
            tmp_path,
            symmetric_yaml(m, (0.6, 0.7, 0.8), 0.8, 0.6, 0.2, (1e5, 1e5, kz)) + lim,
            f"h{code_want}.yaml",
        )
        code, out, err = cli(capsys, "check", path, "--format", "json")
        assert code == code_want, (out, err)
        loads = [
            c for c in json.loads(out)["checks"] if c["name"].startswith("support_load")
        ]
        assert loads
        # the governing value of the max check is static + dyn (1e-9 rel:
        # one complex solve); a min check's would be static - dyn
        values = [c["value"] for c in loads]
        assert any(v == pytest.approx(static + dyn, rel=1e-9) for v in values), values


def test_air_table_max_deflection_does_not_apply(tmp_path, capsys):
    # Levelled air springs have no static sag: a 1 mm max_deflection must not
    # fail because of them (the issue: "do not apply to levelled supports").
    corners = box(0.6, 0.45, 0.25)
    text = air_table(
        900.0, (0.5, 0.7, 0.8), corners, 7.9e-3, 2.1e-3, ["A", "B", "C", "C"]
    )
    text += "limits:\n  frequency_hz: {min: 0.1}\n  static: {max_deflection: 0.001}\n"
    code, out, err = cli(capsys, "check", write(tmp_path, text), "--format", "json")
    failed = [c["name"] for c in json.loads(out)["checks"] if not c["passed"]]
    assert not any(n.startswith(("static", "deflection")) for n in failed), failed
    assert code == 0, (failed, err)


def test_spacing_rule_warning(tmp_path, capsys):
    # The air-mount rule: narrowest spacing (2 b) < 2 x CM height warns.
    for b, h, warned in ((0.3, 0.4, True), (0.45, 0.2, False)):
        text = symmetric_yaml(1000.0, (0.5, 0.7, 0.8), 0.6, b, h, (5e4, 5e4, 2e5))
        code, _, err = cli(capsys, "modal", write(tmp_path, text, f"{b}.yaml"))
        assert code == 0, err
        assert bool(re.search(r"spacing", err, re.I)) is warned, err


def test_modal_says_how_much_gravity_lowers_the_rocking(tmp_path, capsys):
    # "gravity lowers the rocking modes by up to x %": x by hand from the
    # two 6x6 problems (with and without -W h).
    m, radii, a, b, h = 1500.0, (0.45, 0.8, 0.9), 0.9, 0.4, 0.7
    k = (3.0e4, 2.0e4, 6.0e4)
    mm = mass_matrix(m, radii)
    ke = hand_stiffness(box(a, b, h), [k] * 4)
    kg = hand_load_stiffness(box(a, b, h), [[0, 0, m * G / 4]] * 4)
    drop = 100 * np.max(1 - hand_frequencies(mm, ke + kg) / hand_frequencies(mm, ke))
    code, out, err = cli(
        capsys, "modal", write(tmp_path, symmetric_yaml(m, radii, a, b, h, k))
    )
    assert code == 0, err
    found = re.search(r"gravity[^\n]*?(\d+(?:\.\d+)?) ?%", out + err, re.I)
    assert found, out + err
    # printed to 2-3 significant figures: within 0.5 % points
    assert float(found[1]) == pytest.approx(drop, abs=0.5), (found[0], drop)


def test_elastomer_seismic_uses_the_mode_at_its_own_frequency(tmp_path, capsys):
    # One support at the CM, z table; flat spectrum at 5 %, every mode taken
    # at 5 % (seismic.damping), Z loaded: Z peak = Sa / w*^2 with w* the
    # bounce at its own frequency (the modal approximation the issue names).
    m, kz, sa = 400.0, 2.0e5, 3.0
    (tmp_path / "flat.csv").write_text(
        f"period (s), sa (m/s2)\n0.001, {sa}\n20.0, {sa}\n", encoding="utf-8"
    )
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}\n"
        "supports:\n"
        f"  - position: [0, 0, 0]\n    stiffness: {{x: 3.0e5, y: 3.9e5, z: {kz}}}\n"
        "    rotational_stiffness: {x: 4.0e4, y: 5.0e4, z: 6.0e4}\n"
        f"    dynamic: {{z: {json.dumps(ROWS)}}}\n"
        "seismic:\n  spectrum: {code: CSV, file: flat.csv}\n  directions: [Z]\n"
        "  damping: 0.05\n"
    )
    code, out, err = cli(capsys, "seismic", write(tmp_path, text), "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    fz = brentq(
        lambda x: x - math.sqrt(kz * table_at(ROWS, x, 1) / m) / (2 * math.pi),
        0.1,
        200.0,
        xtol=1e-14,
    )
    want = sa / (2 * math.pi * fz) ** 2
    got = doc["peaks"]["relative_displacement"]["Z"]["value"]
    assert got == pytest.approx(want, rel=1e-8)  # the mode's 1e-10 iteration
    notes = " ".join(doc.get("notes", []) + doc.get("warnings", []))
    assert re.search(r"approximat|own frequenc|each mode", notes, re.I), notes


def test_four_valves_split_is_the_elastic_statics_iterated(tmp_path, capsys):
    # Four valves on four isolators (warned): the issue's rule, "the split of
    # the elastic statics iterated with the pressures". By hand: solve the
    # linear statics K u = -W e_Z with each spring's k_i = n p_abs,i A^2/V,
    # p_i = P_i/A, take the new loads P_i = -k_i u_z,i, repeat to a fixed
    # point. Off-centre CM and unequal spacing make the split uneven.
    m, radii = 1000.0, (0.5, 0.7, 0.8)
    pos = np.array(
        [[0.5, 0.45, -0.3], [0.5, -0.35, -0.3], [-0.7, 0.45, -0.3], [-0.65, -0.4, -0.3]]
    )
    area, volume, n, k_lat = 7.9e-3, 2.1e-3, 1.4, 2.0e4
    text = air_table(m, radii, pos, area, volume, ["A", "B", "C", "D"], lateral=k_lat)
    code, out, err = cli(capsys, "modal", write(tmp_path, text), "--format", "json")
    assert code == 0, err
    got = np.array([s["reaction"]["z"] for s in json.loads(out)["static"]["supports"]])
    w = m * G
    tz = np.array([[0, 0, 1, y, -x, 0] for x, y, _ in pos], dtype=float)
    loads = np.full(4, w / 4)
    for _ in range(200):
        kz = n * (loads / area + ATM) * area**2 / volume
        k = hand_stiffness(pos, [[k_lat, k_lat, 0.0]] * 4)
        k += np.einsum("i,ij,ik->jk", kz, tz, tz)
        u = np.linalg.solve(k, [0, 0, -w, 0, 0, 0])
        new = -kz * (tz @ u)
        if np.max(np.abs(new - loads)) < 1e-12 * w:
            break
        loads = new
    assert loads.sum() == pytest.approx(w, rel=1e-12)
    assert np.ptp(loads) > 0.05 * w / 4  # uneven: the test can tell splits apart
    # the iteration's tolerance is not specified: 1e-6 of the weight.
    assert got == pytest.approx(loads, abs=1e-6 * w)


def test_schema_covers_the_new_inputs(capsys):
    # The issue's "Done when": the schema covers it. Every new key must be a
    # property somewhere in the platform schema (and the limits' in both).
    def properties(doc) -> set[str]:
        out: set[str] = set()
        stack = [doc]
        while stack:
            x = stack.pop()
            if isinstance(x, dict):
                out |= set(x.get("properties", {}) or {})
                stack += list(x.values())
            elif isinstance(x, list):
                stack += x
        return out

    code, out, err = cli(capsys, "schema")
    assert code == 0, err
    platform = properties(json.loads(out))
    for key in (
        "air", "area", "volume", "polytropic", "pendulum_length", "levelling",
        "load_rating", "dynamic", "gravity_stiffness", "atmosphere", "valves",
        "support_load", "stability", "min_load_factor",
    ):  # fmt: skip
        assert key in platform, key
    code, out, err = cli(capsys, "schema", "--limits")
    assert code == 0, err
    limits = properties(json.loads(out))
    assert {"support_load", "stability", "min_load_factor"} <= limits


def test_study_grid_over_the_cm_height_includes_gravity(tmp_path, capsys):
    # The batched kernel: each case's frequencies by hand (6x6 with -W h),
    # and the stability check fails exactly above h* = 4 kz b^2/W (margin 1).
    m, radii, a, b = 1200.0, (0.5, 0.8, 0.9), 0.9, 0.3
    k = (2e4, 2e4, 3.0e4)
    w = m * G
    h_star = 4 * k[2] * b * b / w  # 0.9177 m
    text = symmetric_yaml(m, radii, a, b, 0.5, k) + (
        "limits:\n  frequency_hz: {min: 0.001}\n  stability: {min_load_factor: 1.0}\n"
    )
    code, out, err = cli(
        capsys,
        "study",
        write(tmp_path, text),
        "--vary",
        "supports.symmetric.h=0.5:1.3:5",
        "--format",
        "json",
    )
    assert code in (0, 1), err
    cases = json.loads(out)["cases"]
    assert len(cases) == 5
    for case in cases:
        h = next(iter(case["values"].values()))
        unstable = h > h_star
        failed = case["failed"] or []
        assert any(n.startswith("stability") for n in failed) is unstable, (h, failed)
        if unstable:
            continue
        kk = hand_stiffness(box(a, b, h), [k] * 4)
        kk += hand_load_stiffness(box(a, b, h), [[0, 0, w / 4]] * 4)
        want = hand_frequencies(mass_matrix(m, radii), kk)
        # eigh on a stack: round-off; the -W h term is >10 % here
        assert np.sort(case["frequency_hz"]) == pytest.approx(want, rel=1e-8), h


def _rot(deg) -> np.ndarray:
    """Own axes of a support, R = Rz Ry Rx (the README's orientation order)."""
    ax, ay, az = np.radians(deg)
    rx = np.array(
        [[1, 0, 0], [0, math.cos(ax), -math.sin(ax)], [0, math.sin(ax), math.cos(ax)]]
    )
    ry = np.array(
        [[math.cos(ay), 0, math.sin(ay)], [0, 1, 0], [-math.sin(ay), 0, math.cos(ay)]]
    )
    rz = np.array(
        [[math.cos(az), -math.sin(az), 0], [math.sin(az), math.cos(az), 0], [0, 0, 1]]
    )
    return rz @ ry @ rx


INCLINED = [  # position, own stiffness x y z, orientation [deg]
    ([0.95, 0.60, -0.45], (3.5e5, 3.0e5, 1.4e6), (0, -30, 0)),
    ([0.95, -0.60, -0.45], (3.5e5, 3.0e5, 1.4e6), (0, -30, 0)),
    ([-1.10, 0.55, -0.50], (3.0e5, 2.5e5, 1.2e6), (10, 30, 0)),
    ([-1.10, -0.55, -0.50], (3.0e5, 2.5e5, 1.2e6), (-10, 30, 15)),
    ([-0.05, 0.10, 0.40], (2.0e5, 2.0e5, 3.0e5), (0, 0, 0)),  # above the CM
]


def test_general_load_stiffness_inclined_mounts(tmp_path, capsys):
    # Inclined mounts carry the weight with horizontal components, one link
    # sits above the CM, the body has products of inertia: the general
    # K_g = -sum (sym(F r^T) - (F . r) I) with F the static forces of the
    # elastic statics (K_e u = -W e_Z, F_i = -R k R^T (T_i u)), all by hand.
    m = 2400.0
    inertia = np.array(
        [[820.0, -65.0, 110.0], [-65.0, 1540.0, 24.0], [110.0, 24.0, 1790.0]]
    )
    lines = [
        f"body:\n  mass: {m}\n  inertia: {{xx: 820.0, yy: 1540.0, zz: 1790.0,"
        " xy: -65.0, xz: 110.0, yz: 24.0}\nsupports:\n"
    ]
    ke = np.zeros((6, 6))
    maps, springs = [], []
    for pos, k, ori in INCLINED:
        lines.append(
            f"  - position: {list(pos)}\n    stiffness: {{x: {k[0]}, y: {k[1]}, z: {k[2]}}}\n"
            f"    orientation: {list(ori)}\n"
        )
        x, y, z = pos
        t = np.hstack([np.eye(3), [[0.0, z, -y], [-z, 0.0, x], [y, -x, 0.0]]])
        r = _rot(ori)
        kb = r @ np.diag(k) @ r.T  # body-axes stiffness of the support
        ke += t.T @ kb @ t
        maps.append(t)
        springs.append(kb)
    mm = np.zeros((6, 6))
    mm[:3, :3] = m * np.eye(3)
    mm[3:, 3:] = inertia
    u = np.linalg.solve(ke, [0, 0, -m * G, 0, 0, 0])
    forces = [-kb @ (t @ u) for t, kb in zip(maps, springs, strict=True)]
    assert np.sum(forces, axis=0) == pytest.approx([0, 0, m * G], abs=1e-6)
    kg = hand_load_stiffness([p for p, _, _ in INCLINED], forces)
    low = np.linalg.cholesky(mm)
    inv = np.linalg.inv(low)

    def hz(k):
        return np.sqrt(np.linalg.eigvalsh(inv @ k @ inv.T)) / (2 * math.pi)

    text = "".join(lines)
    off = modal_json(
        capsys, write(tmp_path, "gravity_stiffness: false\n" + text, "off.yaml")
    )
    on = modal_json(capsys, write(tmp_path, text, "on.yaml"))
    # without the weight term: validates the hand assembly and the rotations
    assert np.sort(freqs(off)) == pytest.approx(hz(ke), rel=1e-9)
    # with it: the general load stiffness, 1e-9 (a 6x6, condition ~1e2)
    assert np.sort(freqs(on)) == pytest.approx(hz(ke + kg), rel=1e-9)
    assert np.max(np.abs(np.sort(freqs(on)) / hz(ke) - 1)) > 1e-3  # the term shows


def test_vertical_springs_only_rock_about_the_cm(tmp_path, capsys):
    # No lateral stiffness: X, Y, phi_z are free (0 Hz), the CM does not move
    # sideways, so the roll is w^2 = (4 kz b^2 - W h)/(m rho_x^2), and the
    # load factor 4 kz b^2/(W h) (pitch with a is larger).
    m, radii, a, b, h, kz = 1000.0, (0.5, 0.7, 0.8), 0.8, 0.5, 0.6, 1.0e5
    w = m * G
    doc = modal_json(
        capsys, write(tmp_path, symmetric_yaml(m, radii, a, b, h, (0, 0, kz)))
    )
    want = math.sqrt((4 * kz * b * b - w * h) / (m * radii[0] ** 2)) / (2 * math.pi)
    assert nearest(freqs(doc), want) < 1e-9
    st = stability(doc)
    assert st["stable"] is True
    assert lf_value(st["load_factor"]) == pytest.approx(
        4 * kz * b * b / (w * h), rel=1e-9
    )


@pytest.mark.parametrize(("atm", "n"), [(8.0e4, 1.4), (ATM, 1.0)])
def test_air_spring_atmosphere_and_polytropic(tmp_path, capsys, atm, n):
    # f = sqrt(n g A p_abs/(V p_gauge))/2pi with the file's atmosphere and n.
    m, area, volume = 900.0, 7.9e-3, 2.1e-3
    corners = box(0.6, 0.45, 0.25)
    text = f"atmosphere: {atm!r}\n" + air_table(
        m, (0.5, 0.7, 0.8), corners, area, volume, ["A", "A", "B", "C"]
    ).replace("polytropic: 1.4", f"polytropic: {n!r}")
    doc = modal_json(capsys, write(tmp_path, text))
    want = air_bounce_hz(m * G / 4, area, volume, n=n, atm=atm)
    assert nearest(freqs(doc), want) < 1e-9, (want, freqs(doc))


def test_sensitivity_includes_the_weight_term(tmp_path, capsys):
    # df/dp of the mass and of h now act through -W h (W = m g): references
    # by central differences of the hand 6x6 (step 1e-5 relative: truncation
    # ~1e-10, round-off ~1e-11/1e-5 = 1e-6 relative of df/dp at worst).
    m, radii, a, b, h = 1500.0, (0.45, 0.8, 0.9), 0.9, 0.4, 0.7
    k = (3.0e4, 2.0e4, 6.0e4)

    def hand(mass: float, height: float) -> np.ndarray:
        kk = hand_stiffness(box(a, b, height), [k] * 4)
        kk += hand_load_stiffness(box(a, b, height), [[0, 0, mass * G / 4]] * 4)
        return hand_frequencies(mass_matrix(mass, radii), kk)

    path = write(tmp_path, symmetric_yaml(m, radii, a, b, h, k))
    code, out, err = cli(capsys, "modal", path, "--sensitivity", "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    order = np.argsort(freqs(doc))
    rows = {s["parameter"]: s for s in doc["sensitivity"]}
    for name, _p, fd in (
        (
            "body.mass",
            m,
            lambda e: (hand(m * (1 + e), h) - hand(m * (1 - e), h)) / (2 * e * m),
        ),
        (
            "supports.symmetric.h",
            h,
            lambda e: (hand(m, h * (1 + e)) - hand(m, h * (1 - e))) / (2 * e * h),
        ),
    ):
        want = fd(1e-5)
        got = np.array(rows[name]["dfrequency_dp"], dtype=float)[order]
        scale = np.max(np.abs(want))
        assert got == pytest.approx(want, abs=1e-6 * scale), (name, got, want)
    # the roll pair does not follow the mass alone (-f/2m) any more
    drop = np.array(rows["body.mass"]["dfrequency_dp"], dtype=float)[order]
    assert np.max(np.abs(drop + np.sort(freqs(doc)) / (2 * m))) > 1e-2 * np.max(
        np.abs(drop)
    )


def test_tune_balances_stability_against_a_frequency_limit(tmp_path, capsys):
    # The issue's tall table with kz free: only the Z (bounce) limit pulls kz
    # down, only the stability margin (default 1.5) pushes it up. The best
    # worst margin is where the two margins are equal:
    # (lambda(kz) - 1.5)/1.5 = (2.2 - f_Z(kz))/2.2, lambda = 4 kz b^2/(W h),
    # f_Z = sqrt(4 kz/m)/2pi. Without the stability check the tuner would
    # pick the lowest kz (unstable).
    m, b, h = 1200.0, 0.3, 1.0
    w = m * G
    text = symmetric_yaml(m, (0.5, 0.8, 0.9), 0.9, b, h, (2e4, 2e4, 2.66e4)) + (
        "limits:\n  modes:\n    - {label: Z, max: 2.2}\n"
    )
    code, out, err = cli(
        capsys,
        "tune",
        write(tmp_path, text),
        "--free",
        "supports.symmetric.stiffness.z=1e4:6e4",
        "--seed",
        "1",
        "--format",
        "json",
    )
    assert code == 0, err
    doc = json.loads(out)
    assert doc["passed"] is True
    tuned = doc["free"][0]["after"]

    def gap(kz: float) -> float:
        lam = 4 * kz * b * b / (w * h)
        fz = math.sqrt(4 * kz / m) / (2 * math.pi)
        return (lam - 1.5) / 1.5 - (2.2 - fz) / 2.2

    want = brentq(gap, 4e4, 6e4, xtol=1e-10)
    # the optimiser's own tolerance (and a value printed to ~6 digits): 1e-3
    assert tuned == pytest.approx(want, rel=1e-3)
    names = [c["name"] for c in doc["checks"]]
    assert any(n.startswith("stability") for n in names), names


def test_seismic_100_30_total_loads_combine_the_directions(tmp_path, capsys):
    # Each direction alone gives a support's peak z force F_X, F_Z (spring
    # forces only: no dampers, every mode at 5 % via seismic.damping). The
    # issue's 100-30 rule on that response: max(F_X + 0.3 F_Z, 0.3 F_X + F_Z),
    # and the governing case is named ("X+0.3Z" or "Z+0.3X"), so the total
    # loads are static -+ that.
    (tmp_path / "flat.csv").write_text(
        "period (s), sa (m/s2)\n0.01, 4.0\n10.0, 4.0\n", encoding="utf-8"
    )
    base = symmetric_yaml(1000.0, (0.6, 0.7, 0.8), 0.8, 0.6, 0.5, (1e5, 1e5, 2.5e5))
    base += "seismic:\n  spectrum: {code: CSV, file: flat.csv}\n  damping: 0.05\n"

    def loads(directions: str, extra: str = "") -> dict:
        text = base + f"  directions: [{directions}]\n" + extra
        path = write(
            tmp_path, text, f"s-{directions.replace(', ', '')}{bool(extra)}.yaml"
        )
        code, out, err = cli(capsys, "seismic", path, "--format", "json")
        assert code == 0, err
        return json.loads(out)["support_loads"]

    only_x, only_z = loads("X"), loads("Z")
    both = loads("X, Z", "  directional: 100-30\n")
    assert len(both) == 4, both
    for name, v in both.items():
        fx = only_x[name]["max"] - only_x[name]["static"]
        fz = only_z[name]["max"] - only_z[name]["static"]
        assert fx > 0.1 * fz > 0  # both directions load the support
        combos = {"X+0.3Z": fx + 0.3 * fz, "Z+0.3X": 0.3 * fx + fz}
        case = max(combos, key=combos.get)
        # a sum of two numbers: round-off only
        assert v["max"] == pytest.approx(v["static"] + combos[case], rel=1e-12)
        assert v["min"] == pytest.approx(v["static"] - combos[case], rel=1e-12)
        compact = v["max_case"].replace(" ", "")
        assert case in compact or case.replace("0.3", "0.30") in compact, v


def test_sensitivity_of_an_air_table(tmp_path, capsys):
    # modal --sensitivity on air springs. The bounce is pure air stiffness,
    # k ~ 1/V for every spring (shared or not): scaling every volume by s
    # scales f_Z by s^-1/2, so sum_i V_i df_Z/dV_i = -f_Z/2 (Euler).
    m, area, volume = 900.0, 7.9e-3, 2.1e-3
    text = air_table(
        m, (0.5, 0.7, 0.8), box(0.6, 0.45, 0.25), area, volume, ["A", "B", "C", "C"]
    )
    path = write(tmp_path, text)
    code, out, err = cli(capsys, "modal", path, "--sensitivity", "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    iz = next(i for i, md in enumerate(doc["modes"]) if md["energy"]["Z"] > 0.999)
    fz = doc["modes"][iz]["frequency_hz"]
    rows = [
        s
        for s in doc["sensitivity"]
        if re.fullmatch(r"supports\[\d\]\.air\.volume", s["parameter"])
    ]
    assert len(rows) == 4, [s["parameter"] for s in doc["sensitivity"]]
    total = sum(s["value"] * s["dfrequency_dp"][iz] for s in rows)
    assert total == pytest.approx(-fz / 2, rel=1e-6)  # analytic derivatives


def test_unstable_fails_whatever_the_margin(tmp_path, capsys):
    # The built-in check: even a required load factor of 1 (no margin)
    # fails a platform that tips (lambda = 0.814).
    text = symmetric_yaml(1200.0, (0.5, 0.8, 0.9), 0.9, 0.3, 1.0, (2e4, 2e4, 2.66e4))
    text += (
        "limits:\n  frequency_hz: {min: 0.0001}\n  stability: {min_load_factor: 1.0}\n"
    )
    code, out, err = cli(capsys, "check", write(tmp_path, text), "--format", "json")
    assert code == 1, err
    failed = [c for c in json.loads(out)["checks"] if not c["passed"]]
    assert any(c["name"].startswith("stability") for c in failed), failed


STEEP = [[1.0, 1.0, 0.0], [5.0, 1.0, 0.0], [6.0, 4.0, 0.0], [100.0, 4.0, 0.0]]


def test_elastomer_ambiguous_frequency_is_reported(tmp_path, capsys):
    # Ratio 1 below 5 Hz, 4 above 6 Hz (k ~ f^7.6 between): f = f0 sqrt(r(f))
    # has three roots, f0 = 3.559 Hz, 2 f0 = 7.118 Hz and one in (5, 6) Hz.
    # modal must give one of them and say that the answer is not unique.
    m, kz = 400.0, 2.0e5
    f0 = math.sqrt(kz / m) / (2 * math.pi)
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}\n"
        "supports:\n"
        f"  - position: [0, 0, 0]\n    stiffness: {{x: 3.0e5, y: 3.9e5, z: {kz}}}\n"
        "    rotational_stiffness: {x: 4.0e4, y: 5.0e4, z: 6.0e4}\n"
        f"    dynamic: {{z: {json.dumps(STEEP)}}}\n"
    )
    code, out, err = cli(capsys, "modal", write(tmp_path, text), "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    mid = brentq(
        lambda f: f - f0 * math.sqrt(table_at(STEEP, f, 1)), 5.0, 6.0, xtol=1e-14
    )
    roots = [f0, mid, 2 * f0]
    z = next(md for md in doc["modes"] if md["energy"]["Z"] > 0.999)
    assert min(abs(z["frequency_hz"] - r) / r for r in roots) < 1e-8, (z, roots)
    said = err + " ".join(doc.get("warnings", []))
    assert re.search(r"ambigu|several|more than one|multiple|not unique", said, re.I), (
        said
    )


def test_elastomer_harmonic_support_load_uses_the_complex_stiffness(tmp_path, capsys):
    # One mount at the CM, Fz = F at f: the mount's force is k* Z with
    # k* = kz r(f)(1 + i eta(f)) and Z = F/(k* - m w^2); the total load's
    # extreme is W + |k* F/(k* - m w^2)| (compression positive).
    m, kz, force, f = 400.0, 2.0e5, 300.0, 4.0
    k_star = kz * table_at(ROWS, f, 1) * (1 + 1j * table_at(ROWS, f, 2))
    dyn = abs(k_star * force / (k_star - m * (2 * math.pi * f) ** 2))
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}\n"
        "supports:\n"
        f"  - name: mount\n    position: [0, 0, 0]\n    stiffness: {{x: 3.0e5, y: 3.9e5, z: {kz}}}\n"
        "    rotational_stiffness: {x: 4.0e4, y: 5.0e4, z: 6.0e4}\n"
        f"    dynamic: {json.dumps(ROWS)}\n"
        "limits:\n  support_load:\n"
        f"    - {{min: 0, max: 1.0e9, at_hz: {f}, excitation: {{force: Fz, amplitude: {force}}}}}\n"
    )
    code, out, err = cli(capsys, "check", write(tmp_path, text), "--format", "json")
    assert code == 0, err
    values = [
        c["value"]
        for c in json.loads(out)["checks"]
        if c["name"].startswith("support_load")
    ]
    w = m * G
    # one complex solve: 1e-9 relative; the static-stiffness answer differs by ~30 %
    assert any(v == pytest.approx(w + dyn, rel=1e-9) for v in values), (values, w + dyn)


def test_supports_on_a_line_tip_over_about_it(tmp_path, capsys):
    # Two supports on the x axis under the CM: rotation about that line is
    # free elastically (u = 0 at both points), and the weight overturns it
    # (potential -W h phi^2 / 2 < 0): the load factor is 0, unstable.
    text = (
        "body:\n  mass: 500.0\n  radii_of_gyration: {x: 0.5, y: 0.6, z: 0.7}\n"
        "supports:\n"
        "  - {position: [0.7, 0, -0.3], stiffness: {x: 1.0e5, y: 1.0e5, z: 2.0e5}}\n"
        "  - {position: [-0.7, 0, -0.3], stiffness: {x: 1.0e5, y: 1.0e5, z: 2.0e5}}\n"
        "limits:\n  frequency_hz: {min: 0.1, allow_free: true}\n"
    )
    path = write(tmp_path, text)
    code, out, err = cli(capsys, "modal", path, "--format", "json")
    assert code == 0, err
    st = stability(json.loads(out))
    assert st["stable"] is False
    assert lf_value(st["load_factor"]) == 0.0
    code, out, err = cli(capsys, "check", path, "--format", "json")
    assert code in (1, 2), err  # refused or failed, never passed
    if code == 1:
        failed = [c["name"] for c in json.loads(out)["checks"] if not c["passed"]]
        assert any(n.startswith("stability") for n in failed), failed


@pytest.mark.parametrize("air", [False, True])
def test_load_points_above_the_cm_never_tip(tmp_path, capsys, air):
    # Vertical preloads P_i at (x_i, y_i, +c): K_g = diag(W c, W c, 0) plus
    # -sum P x/2, -sum P y/2 off the diagonal, both 0 by moment equilibrium:
    # positive semidefinite, the weight only stiffens (load factor inf/null).
    m, c = 900.0, 0.5
    pos = [[0.6, 0.45, c], [0.6, -0.45, c], [-0.6, 0.0, c]]
    sup = ""
    for i, p in enumerate(pos):
        if air:
            sup += air_support(
                f"s{i}", p, 7.9e-3, 2.1e-3, valve="ABC"[i], lateral=1.0e4
            )
        else:
            sup += (
                f"  - {{position: {p}, stiffness: {{x: 1.0e4, y: 1.0e4, z: 5.0e4}}}}\n"
            )
    text = f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.7, z: 0.8}}\nsupports:\n"
    doc = modal_json(capsys, write(tmp_path, text + sup))
    st = stability(doc)
    assert st["stable"] is True
    assert lf_value(st["load_factor"]) == math.inf, st


def test_two_unstable_modes_with_a_separation_limit(tmp_path, capsys):
    # Roll and pitch both tip (4 kz b^2 and 4 kz a^2 below W h): two modes
    # with no frequency. A separation limit must still give a clean verdict
    # (exit 1: unstable), no numpy warning (0/0) and no NaN in the JSON.
    text = symmetric_yaml(1200.0, (0.5, 0.8, 0.9), 0.5, 0.4, 1.0, (2e4, 2e4, 1.0e4))
    text += "limits:\n  frequency_hz: {min: 0.01}\n  separation: {min_ratio: 1.01}\n"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code, out, err = cli(capsys, "check", write(tmp_path, text), "--format", "json")
    assert code == 1, err
    assert "internal error" not in err
    assert "NaN" not in out
    failed = [c["name"] for c in json.loads(out)["checks"] if not c["passed"]]
    assert any(n.startswith("stability") for n in failed), failed


def test_floor_tilt_is_amplified_by_the_weight(tmp_path, capsys):
    # A floor rotation phi_f about x: the springs see q - q_f, the weight acts
    # on the body's absolute rotation, so (K_e + K_g - w^2 M) q = K_e q_f
    # on (Y, phi_x): a 2x2 solve by hand at every frequency (undamped). At
    # low frequency the body tilts more than the floor, q -> (K_e + K_g)^-1 K_e q_f.
    m, radii, a, b, h = 1500.0, (0.45, 0.8, 0.9), 0.9, 0.4, 0.7
    k = (3.0e4, 2.0e4, 6.0e4)
    path = write(tmp_path, symmetric_yaml(m, radii, a, b, h, k))
    code, out, err = cli(
        capsys,
        "sweep",
        path,
        "--base",
        "phi_x",
        "--from",
        "0.05",
        "--to",
        "5",
        "--points",
        "40",
        "--format",
        "json",
    )
    assert code == 0, err
    doc = json.loads(out)
    fr = np.array(doc["frequency_hz"])
    w = m * G
    ke = np.array(
        [[4 * k[1], 4 * k[1] * h], [4 * k[1] * h, 4 * k[1] * h * h + 4 * k[2] * b * b]]
    )
    kg = np.diag([0.0, -w * h])
    mm = np.diag([m, m * radii[0] ** 2])
    nat = y_phix_2x2(m, radii[0], 4 * k[1], h, 4 * k[2] * b * b, w * h)
    keep = np.min(np.abs(fr[:, None] - nat[None, :]) / nat[None, :], axis=1) > 1e-3
    for dof, row in (("Y", 0), ("phi_x", 1)):
        amp = np.array(doc["response"][dof]["amplitude"], dtype=object)
        for f, got in zip(fr[keep], amp[keep], strict=True):
            q = np.linalg.solve(ke + kg - (2 * math.pi * f) ** 2 * mm, ke @ [0.0, 1.0])
            # a 2x2 solve away from the resonances: 1e-8 relative
            assert float(got) == pytest.approx(abs(q[row]), rel=1e-8), (dof, f)
    q0 = np.linalg.solve(ke + kg, ke @ [0.0, 1.0])
    assert q0[1] > 1.05  # the weight amplifies a slow tilt (test can fail)


def test_elastomer_simulate_uses_the_mode_at_its_own_frequency(tmp_path, capsys):
    # Loss factor 0 in the table (no damping at all): a free bounce from Z0
    # under the modal approximation is Z0 cos(w* t), w* the bounce at its own
    # frequency; the exact recursion reproduces it at every sample.
    rows = [[1.0, 1.2, 0.0], [5.0, 1.45, 0.0], [20.0, 1.7, 0.0], [100.0, 2.0, 0.0]]
    m, kz, z0 = 400.0, 2.0e5, 1.0e-3
    fz = brentq(
        lambda x: x - math.sqrt(kz * table_at(rows, x, 1) / m) / (2 * math.pi),
        0.1,
        200.0,
        xtol=1e-14,
    )
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}\n"
        "supports:\n"
        f"  - position: [0, 0, 0]\n    stiffness: {{x: 3.0e5, y: 3.9e5, z: {kz}}}\n"
        "    rotational_stiffness: {x: 4.0e4, y: 5.0e4, z: 6.0e4}\n"
        f"    dynamic: {{z: {json.dumps(rows)}}}\n"
    )
    period = 1 / fz
    code, out, err = cli(
        capsys,
        "simulate",
        write(tmp_path, text),
        "--initial",
        f"Z={z0!r}",
        "--duration",
        repr(2 * period),
        "--dt",
        repr(period / 64),
        "--history",
        "--format",
        "json",
    )
    assert code == 0, err
    doc = json.loads(out)
    t = np.array(doc["time_s"])
    z = np.array(doc["history"]["relative_displacement"]["Z"], dtype=float)
    # the recursion is exact for a mode: 1e-9 of Z0 (w* known to ~1e-12)
    assert z == pytest.approx(z0 * np.cos(2 * math.pi * fz * t), abs=1e-9 * z0)
    said = " ".join(doc.get("warnings", []) + doc.get("notes", [])) + err
    assert re.search(r"approximat|own frequenc|each mode", said, re.I), said


def test_slaved_pair_carries_no_roll_load_in_simulate(tmp_path, capsys):
    # The 3-valve mirror table rolling freely (initial phi_x): the rear pair
    # shares one air volume, and a roll changes its volume by A c phi - A c
    # phi = 0, so its pressure and both its loads stay static (the roll
    # group Y, phi_x, phi_z leaves Z at 0); the front springs do carry it.
    m, radii = 1000.0, (0.5, 0.7, 0.8)
    a, b, c, h = 0.6, 0.45, 0.45, 0.2
    pos = [[a, b, -h], [a, -b, -h], [-a, c, -h], [-a, -c, -h]]
    text = air_table(
        m, radii, pos, 7.9e-3, 2.1e-3, ["A", "B", "C", "C"], pend=0.25, lateral=None
    )
    code, out, err = cli(
        capsys,
        "simulate",
        write(tmp_path, text),
        "--initial",
        "phi_x=0.002",
        "--duration",
        "3",
        "--history",  # air springs: the total loads need it
        "--format",
        "json",
    )
    assert code == 0, err
    loads = json.loads(out)["support_loads"]
    names = list(loads)
    assert len(names) == 4, loads
    static = m * G / 4
    for name in names[2:]:  # the rear pair: static all along (round-off)
        v = loads[name]
        assert v["static"] == pytest.approx(static, rel=1e-12)
        assert v["max"] - v["static"] == pytest.approx(0.0, abs=1e-9 * static)
        assert v["static"] - v["min"] == pytest.approx(0.0, abs=1e-9 * static)
    for name in names[:2]:  # the front springs: k_A b phi ~ 1e2 N
        assert loads[name]["max"] - loads[name]["static"] > 10.0


def test_elastomer_table_held_constant_beyond_its_ends(tmp_path, capsys):
    # Table from 10 Hz; the bounce of the static stiffness is 3.56 Hz and
    # with the first row's ratio 1.3 it is f0 sqrt(1.3) = 4.06 Hz < 10 Hz:
    # held constant there, exactly, and warned.
    rows = [[10.0, 1.3, 0.1], [100.0, 2.0, 0.2]]
    m, kz = 400.0, 2.0e5
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}\n"
        "supports:\n"
        f"  - position: [0, 0, 0]\n    stiffness: {{x: 3.0e5, y: 3.9e5, z: {kz}}}\n"
        "    rotational_stiffness: {x: 4.0e4, y: 5.0e4, z: 6.0e4}\n"
        f"    dynamic: {{z: {json.dumps(rows)}}}\n"
    )
    code, out, err = cli(capsys, "modal", write(tmp_path, text), "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    want = math.sqrt(kz * 1.3 / m) / (2 * math.pi)
    assert nearest(freqs(doc), want) < 1e-9
    said = err + " ".join(doc.get("warnings", []))
    assert re.search(r"table|beyond|outside|below", said, re.I), said


def test_slaved_pair_carries_no_roll_load_in_seismic(tmp_path, capsys):
    # As in simulate: a Y earthquake moves only the (Y, phi_x, phi_z) group of
    # the mirror 3-valve table; the rear pair's shared volume does not change,
    # so its seismic z force is 0 and its total loads are static.
    (tmp_path / "flat.csv").write_text(
        "period (s), sa (m/s2)\n0.01, 3.0\n20.0, 3.0\n", encoding="utf-8"
    )
    m, radii = 1000.0, (0.5, 0.7, 0.8)
    a, b, c, h = 0.6, 0.45, 0.45, 0.2
    pos = [[a, b, -h], [a, -b, -h], [-a, c, -h], [-a, -c, -h]]
    text = air_table(
        m, radii, pos, 7.9e-3, 2.1e-3, ["A", "B", "C", "C"], pend=0.25, lateral=None
    )
    text += "seismic:\n  spectrum: {code: CSV, file: flat.csv}\n  directions: [Y]\n  damping: 0.05\n"
    code, out, err = cli(capsys, "seismic", write(tmp_path, text), "--format", "json")
    assert code == 0, err
    loads = json.loads(out)["support_loads"]
    names = list(loads)
    assert len(names) == 4, loads
    static = m * G / 4
    for name in names[2:]:
        v = loads[name]
        assert v["max"] - v["static"] == pytest.approx(0.0, abs=1e-9 * static), v
    for name in names[:2]:
        assert loads[name]["max"] - loads[name]["static"] > 1.0


def _hand_air_table(pos, area, volume, n, k_lat, valves, w):
    """Loads and total 6x6 of a 3-valve air table by hand (module docstring)."""
    names = sorted(set(valves))
    rows, rhs = np.zeros((3, 3)), np.array([w, 0.0, 0.0])
    centre = {}
    for j, v in enumerate(names):
        idx = [i for i in range(len(pos)) if valves[i] == v]
        ac = area[idx].sum()
        centre[v] = (idx, ac)
        xc, yc = area[idx] @ pos[idx, 0] / ac, area[idx] @ pos[idx, 1] / ac
        rows[:, j] = [1.0, yc, xc]  # sum P, sum P y, sum P x
    group_load = np.linalg.solve(rows, rhs)
    loads = np.zeros(len(pos))
    k = hand_stiffness(pos, [[k_lat, k_lat, 0.0]] * len(pos))
    tz = np.array([[0, 0, 1, y, -x, 0] for x, y, _ in pos], dtype=float)
    for j, v in enumerate(names):
        idx, ac = centre[v]
        p = group_load[j] / ac  # one gauge pressure per valve
        loads[idx] = p * area[idx]
        g_row = area[idx] @ tz[idx]
        k += n * (p + ATM) / volume[idx].sum() * np.outer(g_row, g_row)
    k += hand_load_stiffness(pos, [[0.0, 0.0, p] for p in loads])
    return loads, k


def test_random_three_valve_tables_by_hand(tmp_path, capsys):
    # 25 random tables: jittered corners at their own heights, any pair
    # slaved, unequal areas and volumes, n 1 or 1.4. Each: loads by the
    # three-point equilibrium, all six frequencies by the hand 6x6; a layout
    # whose CM is outside the valves' triangle must be refused (exit 2).
    rng = np.random.default_rng(16)
    m, radii = 800.0, (0.5, 0.7, 0.8)
    checked = refused = 0
    for case in range(25):
        base = box(0.6, 0.45, 0.0)
        pos = base + rng.uniform(-0.15, 0.15, (4, 3))
        pos[:, 2] = rng.uniform(-0.45, -0.1, 4)
        area = rng.uniform(5e-3, 1e-2, 4)
        volume = rng.uniform(1e-3, 4e-3, 4)
        n = float(rng.choice([1.0, 1.4]))
        k_lat = float(rng.uniform(5e3, 5e4))
        slaved = rng.choice(4, 2, replace=False)
        valves = ["A", "B", "C", "C"]
        others = [i for i in range(4) if i not in slaved]
        order = [others[0], others[1], slaved[0], slaved[1]]
        valve_of = ["?"] * 4
        for i, v in zip(order, valves, strict=True):
            valve_of[i] = v
        text = (
            f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.7, z: 0.8}}\n"
            "supports:\n"
        )
        for i in range(4):
            text += air_support(
                f"iso-{i + 1}",
                pos[i],
                area[i],
                volume[i],
                valve=valve_of[i],
                n=n,
                lateral=k_lat,
            )
        loads, k = _hand_air_table(pos, area, volume, n, k_lat, valve_of, m * G)
        path = write(tmp_path, text, f"r{case}.yaml")
        code, out, err = cli(capsys, "modal", path, "--format", "json")
        if loads.min() <= 0:
            assert code == 2, (case, err)  # an air spring cannot pull
            refused += 1
            continue
        assert code == 0, (case, err)
        doc = json.loads(out)
        got = [s["reaction"]["z"] for s in doc["static"]["supports"]]
        assert got == pytest.approx(loads, abs=1e-9 * m * G), case
        lam = np.linalg.eigvalsh(k)
        if lam.min() <= 0:  # tips: modal must say so
            assert stability(doc)["stable"] is False, case
            continue
        want = hand_frequencies(mass_matrix(m, radii), k)
        assert np.sort(freqs(doc)) == pytest.approx(want, rel=1e-8), case
        checked += 1
    assert checked >= 10 and refused >= 1, (checked, refused)  # both branches run


def test_random_inclined_platforms_by_hand(tmp_path, capsys):
    # 20 random platforms: 3-6 supports anywhere (some above the CM), random
    # own stiffness and orientation, a random inertia tensor; the static
    # forces from the hand elastic statics, K_g from them, all six
    # frequencies (or the verdict "unstable") against the modal JSON.
    rng = np.random.default_rng(1616)
    checked = 0
    for case in range(20):
        n_sup = int(rng.integers(3, 7))
        m = float(rng.uniform(200.0, 5000.0))
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        s2 = rng.uniform(0.05, 0.4, 3)  # second moments: a realisable body
        principal = np.array([s2[1] + s2[2], s2[0] + s2[2], s2[0] + s2[1]])
        inertia = (m * q @ np.diag(principal) @ q.T).tolist()
        text = (
            f"body:\n  mass: {m!r}\n  inertia: {{xx: {inertia[0][0]!r}, yy: {inertia[1][1]!r},"
            f" zz: {inertia[2][2]!r}, xy: {inertia[0][1]!r}, xz: {inertia[0][2]!r},"
            f" yz: {inertia[1][2]!r}}}\nsupports:\n"
        )
        ke = np.zeros((6, 6))
        maps, springs, points = [], [], []
        for _ in range(n_sup):
            pos = (rng.uniform(-1.0, 1.0, 3) * [1.0, 0.8, 0.6]).tolist()
            k = rng.uniform(2e5, 2e6, 3).tolist()
            ori = rng.uniform(-40, 40, 3).tolist()
            text += (
                f"  - position: {pos}\n"
                f"    stiffness: {{x: {k[0]!r}, y: {k[1]!r}, z: {k[2]!r}}}\n"
                f"    orientation: {ori}\n"
            )
            x, y, z = pos
            t = np.hstack([np.eye(3), [[0.0, z, -y], [-z, 0.0, x], [y, -x, 0.0]]])
            r = _rot(ori)
            kb = r @ np.diag(k) @ r.T
            ke += t.T @ kb @ t
            maps.append(t)
            springs.append(kb)
            points.append(pos)
        if np.linalg.eigvalsh(ke).min() <= 1e-6 * np.abs(ke).max():
            continue  # a free direction: another test's business
        u = np.linalg.solve(ke, [0, 0, -m * G, 0, 0, 0])
        if np.max(np.abs(u[3:])) > 0.01:
            continue  # a large static tilt: the linear model is warned out
        forces = [-kb @ (t @ u) for t, kb in zip(maps, springs, strict=True)]
        k_total = ke + hand_load_stiffness(points, forces)
        mm = np.zeros((6, 6))
        mm[:3, :3] = m * np.eye(3)
        mm[3:, 3:] = np.array(inertia)
        inv = np.linalg.inv(np.linalg.cholesky(mm))
        lam = np.linalg.eigvalsh(inv @ k_total @ inv.T)
        doc = modal_json(capsys, write(tmp_path, text, f"i{case}.yaml"))
        if lam.min() <= 0:
            assert stability(doc)["stable"] is False, case
            continue
        want = np.sqrt(lam) / (2 * math.pi)
        # 6x6 with condition up to ~1e3: 1e-8 relative
        assert np.sort(freqs(doc)) == pytest.approx(want, rel=1e-8), case
        checked += 1
    assert checked >= 10, checked


def test_slaved_pair_loads_follow_their_areas_dynamically(tmp_path, capsys):
    # One valve, one pressure: the slaved pair's z forces are A1 dp and A2 dp
    # in every mode and at every instant, so their static, seismic and time
    # history loads all stand in the ratio A1/A2 (CQC and SRSS are
    # homogeneous of degree 1: a common factor passes through exactly).
    (tmp_path / "flat.csv").write_text(
        "period (s), sa (m/s2)\n0.01, 3.0\n20.0, 3.0\n", encoding="utf-8"
    )
    m, radii = 1100.0, (0.5, 0.7, 0.8)
    pos = [
        [0.5, 0.42, -0.3],
        [0.5, -0.38, -0.3],
        [-0.7, 0.45, -0.3],
        [-0.7, -0.4, -0.3],
    ]
    area = [7.9e-3, 7.9e-3, 6.0e-3, 9.0e-3]
    text = air_table(m, radii, pos, area, 2.1e-3, ["A", "B", "C", "C"])
    text += "seismic:\n  spectrum: {code: CSV, file: flat.csv}\n  damping: 0.05\n"
    path = write(tmp_path, text)
    ratio = area[2] / area[3]
    code, out, err = cli(capsys, "seismic", path, "--format", "json")
    assert code == 0, err
    s = json.loads(out)["support_loads"]
    r1, r2 = s["iso-3"], s["iso-4"]
    assert r1["static"] / r2["static"] == pytest.approx(ratio, rel=1e-12)
    assert (r1["max"] - r1["static"]) / (r2["max"] - r2["static"]) == pytest.approx(
        ratio, rel=1e-9
    )
    code, out, err = cli(
        capsys,
        "simulate",
        path,
        "--initial",
        "Z=0.002",
        "--initial",
        "phi_y=0.003",
        "--duration",
        "2",
        "--history",  # air springs: the total loads need it (a warning says so)
        "--format",
        "json",
    )
    assert code == 0, err
    s = json.loads(out)["support_loads"]
    r1, r2 = s["iso-3"], s["iso-4"]
    for q in ("min", "max"):  # the extremes of two proportional histories
        assert r1[q] / r2[q] == pytest.approx(ratio, rel=1e-9), q


def test_harmonic_support_load_of_the_files_excitations(tmp_path, capsys):
    # No excitation in the limit: the platform's own `excitations` at at_hz
    # (the issue: "excitations in the file at their frequencies"). Two
    # forces at the CM in phase, 1200 N + 800 N: Z = 2000/(4 kz - m w^2).
    m, kz, f = 1000.0, 2.5e5, 3.0
    w = 2 * math.pi * f
    dyn = abs(kz * 2000.0 / (4 * kz - m * w * w))
    static = m * G / 4
    text = symmetric_yaml(m, (0.6, 0.7, 0.8), 0.8, 0.6, 0.2, (1e5, 1e5, kz)) + (
        "excitations:\n"
        "  - {kind: force, direction: z, amplitude: 1200, phase: 0}\n"
        "  - {kind: force, direction: z, amplitude: 800, phase: 0}\n"
        "limits:\n  support_load:\n"
        f"    - {{min: 0, max: 1.0e9, at_hz: {f!r}}}\n"
    )
    code, out, err = cli(capsys, "check", write(tmp_path, text), "--format", "json")
    assert code == 0, (out, err)
    values = [
        c["value"]
        for c in json.loads(out)["checks"]
        if c["name"].startswith("support_load")
    ]
    assert any(v == pytest.approx(static + dyn, rel=1e-9) for v in values), values


def test_band_support_load_is_the_largest_over_the_band(tmp_path, capsys):
    # Below the bounce (5.03 Hz) the force kz F/(4 kz - m w^2) grows with f:
    # over [1, 2] Hz the largest total load is at 2 Hz. Only Z moves (a
    # force at the CM of a symmetric table).
    m, kz, force = 1000.0, 2.5e5, 2000.0
    w = 2 * math.pi * 2.0
    dyn = abs(kz * force / (4 * kz - m * w * w))
    static = m * G / 4
    text = symmetric_yaml(m, (0.6, 0.7, 0.8), 0.8, 0.6, 0.2, (1e5, 1e5, kz)) + (
        "limits:\n  support_load:\n"
        f"    - {{min: 0, max: 1.0e9, band: [1.0, 2.0], excitation: {{force: Fz, amplitude: {force}}}}}\n"
    )
    code, out, err = cli(capsys, "check", write(tmp_path, text), "--format", "json")
    assert code == 0, (out, err)
    values = [
        c["value"]
        for c in json.loads(out)["checks"]
        if c["name"].startswith("support_load")
    ]
    # the maximum sits at the band's end (on any grid); a refined peak
    # search is good to ~1e-6 (the sweep's own tolerance): 1e-6
    assert any(v == pytest.approx(static + dyn, rel=1e-6) for v in values), values


def test_the_shipped_air_table_by_hand(capsys):
    # configs/optical-table-air.yaml (the README's air table), read by a
    # second reader; the hand model of the module docstring with the
    # pendulum stages P/L laterally: loads by the three-point equilibrium,
    # all six frequencies by the hand 6x6.
    path = CONFIGS / "optical-table-air.yaml"
    if not path.exists():
        pytest.fail(
            "the README's air-spring table configs/optical-table-air.yaml is missing"
        )
    raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    num = float  # YAML 1.1 reads 8.0e-3 as text
    m = num(raw["body"]["mass"])
    radii = [num(raw["body"]["radii_of_gyration"][a]) for a in "xyz"]
    sup = raw["supports"]
    pos = np.array([[num(v) for v in s["position"]] for s in sup])
    area = np.array([num(s["air"]["area"]) for s in sup])
    volume = np.array([num(s["air"]["volume"]) for s in sup])
    n = num(sup[0]["air"].get("polytropic", 1.4))
    assert all(num(s["air"].get("polytropic", 1.4)) == n for s in sup)
    valves = [s["levelling"] for s in sup]
    atm = num(raw.get("atmosphere", ATM))
    assert atm == ATM and len(set(valves)) == 3
    w = m * G
    loads, k = _hand_air_table(pos, area, volume, n, 0.0, valves, w)
    for i, s in enumerate(sup):
        lat = [num(s.get("stiffness", {}).get(a, 0.0)) for a in "xy"]
        pend = s["air"].get("pendulum_length")
        extra = [lat[0], lat[1], 0.0]
        if pend is not None:
            extra = [
                extra[0] + loads[i] / num(pend),
                extra[1] + loads[i] / num(pend),
                0.0,
            ]
        one = np.zeros((len(sup), 3))
        one[i] = extra
        k += hand_stiffness(pos, one)
    doc = modal_json(capsys, path)
    got = [x["reaction"]["z"] for x in doc["static"]["supports"]]
    assert got == pytest.approx(loads, abs=1e-9 * w)
    want = hand_frequencies(mass_matrix(m, radii), k)
    assert np.sort(freqs(doc)) == pytest.approx(want, rel=1e-9)


ROWS_B = [[2.0, 1.3, 0.1], [50.0, 1.7, 0.15]]


def test_elastomer_sweep_of_inclined_mounts_is_the_direct_solve(tmp_path, capsys):
    # Four inclined mounts, products of inertia, dampers, tables on all axes
    # (two mounts) or on z only (two): at each f the hand complex 6x6,
    # (K_e*(f) + K_g + i w C - w^2 M) q = F, with K_e*(f) = sum T^T R
    # diag(k r(f)(1 + i eta(f))) R^T T, K_g from the static (k_static)
    # equilibrium, F = (f, r x f) of Fz = 1 N at a point.
    m = 2400.0
    inertia = np.array(
        [[820.0, -65.0, 110.0], [-65.0, 1540.0, 24.0], [110.0, 24.0, 1790.0]]
    )
    damp = (800.0, 800.0, 2500.0)
    tables = [("all", ROWS), ("all", ROWS), ("z", ROWS_B), ("z", ROWS_B)]
    text = (
        f"body:\n  mass: {m}\n  inertia: {{xx: 820.0, yy: 1540.0, zz: 1790.0,"
        " xy: -65.0, xz: 110.0, yz: 24.0}\nsupports:\n"
    )
    parts = []
    for (pos, k, ori), (kind, rows) in zip(INCLINED[:4], tables, strict=True):
        dyn = json.dumps(rows) if kind == "all" else f"{{z: {json.dumps(rows)}}}"
        text += (
            f"  - position: {list(pos)}\n    stiffness: {{x: {k[0]}, y: {k[1]}, z: {k[2]}}}\n"
            f"    damping: {{x: {damp[0]}, y: {damp[1]}, z: {damp[2]}}}\n"
            f"    orientation: {list(ori)}\n    dynamic: {dyn}\n"
        )
        x, y, z = pos
        t = np.hstack([np.eye(3), [[0.0, z, -y], [-z, 0.0, x], [y, -x, 0.0]]])
        parts.append((t, _rot(ori), np.array(k), kind, rows, pos))
    at = [0.3, 0.2, 0.25]
    path = write(tmp_path, text)
    code, out, err = cli(
        capsys,
        "sweep",
        path,
        "--force",
        "Fz",
        "--at",
        ",".join(map(str, at)),
        "--from",
        "1",
        "--to",
        "60",
        "--points",
        "40",
        "--format",
        "json",
    )
    assert code == 0, err
    doc = json.loads(out)
    ke0 = sum(t.T @ r @ np.diag(k) @ r.T @ t for t, r, k, _, _, _ in parts)
    u = np.linalg.solve(ke0, [0, 0, -m * G, 0, 0, 0])
    forces = [-(r @ np.diag(k) @ r.T) @ (t @ u) for t, r, k, _, _, _ in parts]
    kg = hand_load_stiffness([p[5] for p in parts], forces)
    c = sum(t.T @ r @ np.diag(damp) @ r.T @ t for t, r, _, _, _, _ in parts)
    mm = np.zeros((6, 6))
    mm[:3, :3] = m * np.eye(3)
    mm[3:, 3:] = inertia
    load = np.array([0, 0, 1.0, *np.cross(at, [0, 0, 1.0])])
    for i, f in enumerate(doc["frequency_hz"]):
        w = 2 * math.pi * f
        kd = np.zeros((6, 6), dtype=complex)
        for t, r, k, kind, rows, _ in parts:
            factor = table_at(rows, f, 1) * (1 + 1j * table_at(rows, f, 2))
            scale = np.full(3, factor) if kind == "all" else np.array([1, 1, factor])
            kd += t.T @ r @ np.diag(k * scale) @ r.T @ t
        q = np.linalg.solve(kd + kg + 1j * w * c - w * w * mm, load)
        for j, dof in enumerate(("X", "Y", "Z", "phi_x", "phi_y", "phi_z")):
            got = float(doc["response"][dof]["amplitude"][i])
            # a damped 6x6 complex solve: 1e-8 relative of the largest DOF
            assert got == pytest.approx(abs(q[j]), abs=1e-8 * np.max(np.abs(q))), (
                dof,
                f,
            )


def test_new_limits_in_a_separate_limits_file(tmp_path, capsys):
    # limits.stability and limits.support_load from --limits FILE (the
    # built-in stability check and a lift-off bound on the file's platform).
    plat = write(
        tmp_path,
        symmetric_yaml(1200.0, (0.5, 0.8, 0.9), 0.9, 0.3, 1.0, (2e4, 2e4, 2.66e4)),
    )
    lim = write(
        tmp_path,
        "limits:\n  frequency_hz: {min: 0.01}\n  stability: {min_load_factor: 1.0}\n"
        "  support_load:\n    - {min: 0, max: 4000}\n",
        "limits.yaml",
    )
    code, out, err = cli(capsys, "check", plat, "--limits", lim, "--format", "json")
    assert code == 1, err
    checks = json.loads(out)["checks"]
    failed = [c["name"] for c in checks if not c["passed"]]
    assert any(n.startswith("stability") for n in failed), failed
    loads = [c for c in checks if c["name"].startswith("support_load")]
    # static only (no dynamic case here): W/4 = 2,942 N each, within [0, 4000]
    assert loads and all(c["passed"] for c in loads), loads
    assert any(c["value"] == pytest.approx(1200.0 * G / 4, rel=1e-12) for c in loads)


def test_study_kernel_of_inclined_mounts_includes_gravity(tmp_path, capsys):
    # The eigh-on-a-stack path (a list of inclined supports, not the
    # symmetric closed forms): a grid over the mass, whose weight scales the
    # static forces and so K_g; each case by the hand 6x6.
    inertia = np.array(
        [[820.0, -65.0, 110.0], [-65.0, 1540.0, 24.0], [110.0, 24.0, 1790.0]]
    )
    text = (
        "body:\n  mass: 2400.0\n  inertia: {xx: 820.0, yy: 1540.0, zz: 1790.0,"
        " xy: -65.0, xz: 110.0, yz: 24.0}\nsupports:\n"
    )
    ke = np.zeros((6, 6))
    maps, springs = [], []
    for pos, k, ori in INCLINED:
        text += (
            f"  - position: {list(pos)}\n    stiffness: {{x: {k[0]}, y: {k[1]}, z: {k[2]}}}\n"
            f"    orientation: {list(ori)}\n"
        )
        x, y, z = pos
        t = np.hstack([np.eye(3), [[0.0, z, -y], [-z, 0.0, x], [y, -x, 0.0]]])
        kb = _rot(ori) @ np.diag(k) @ _rot(ori).T
        ke += t.T @ kb @ t
        maps.append(t)
        springs.append(kb)
    text += "limits:\n  frequency_hz: {min: 0.01}\n"
    code, out, err = cli(
        capsys,
        "study",
        write(tmp_path, text),
        "--vary",
        "body.mass=1000:4000:4",
        "--format",
        "json",
    )
    assert code in (0, 1), err
    cases = json.loads(out)["cases"]
    assert len(cases) == 4
    for case in cases:
        m = next(iter(case["values"].values()))
        u = np.linalg.solve(ke, [0, 0, -m * G, 0, 0, 0])
        forces = [-kb @ (t @ u) for t, kb in zip(maps, springs, strict=True)]
        kk = ke + hand_load_stiffness([p for p, _, _ in INCLINED], forces)
        mm = np.zeros((6, 6))
        mm[:3, :3] = m * np.eye(3)
        mm[3:, 3:] = inertia  # given in kg m^2: the mass alone varies
        inv = np.linalg.inv(np.linalg.cholesky(mm))
        want = np.sqrt(np.linalg.eigvalsh(inv @ kk @ inv.T)) / (2 * math.pi)
        # K_g moves these modes by 0.1-0.6 %; eigh on a stack: 1e-8 relative
        assert np.sort(case["frequency_hz"]) == pytest.approx(want, rel=1e-8), m


def test_two_valves_beside_mechanical_supports(tmp_path, capsys):
    # Two air springs on their own valves and two mechanical springs, off
    # centre. A valve holds its spring at its design height: the constraint
    # B q = 0 (u_z = 0 at each air spring), its force the multiplier p:
    # [[K_m, -B^T], [B, 0]] [q; p] = [-W e_Z; 0]. The mechanical springs
    # carry -k_i u_i. Loads by hand; then the six frequencies with each air
    # spring's n p_abs A^2/V and K_g of those loads.
    m, radii = 900.0, (0.5, 0.7, 0.8)
    area, volume, n = 7.9e-3, 2.1e-3, 1.4
    air_pos = np.array([[0.7, 0.4, -0.25], [0.6, -0.5, -0.25]])
    mech_pos = np.array([[-0.5, 0.45, -0.3], [-0.8, -0.35, -0.3]])
    k_mech = np.array([[3.0e4, 3.0e4, 9.0e4], [2.0e4, 2.5e4, 7.0e4]])
    k_lat = 1.0e4
    text = f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.7, z: 0.8}}\nsupports:\n"
    for i, p in enumerate(air_pos):
        text += air_support(f"air-{i}", p, area, volume, valve="AB"[i], lateral=k_lat)
    for i, p in enumerate(mech_pos):
        k = k_mech[i]
        text += (
            f"  - name: mech-{i}\n    position: {p.tolist()}\n"
            f"    stiffness: {{x: {k[0]}, y: {k[1]}, z: {k[2]}}}\n"
        )
    code, out, err = cli(capsys, "modal", write(tmp_path, text), "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    w = m * G
    km = hand_stiffness(mech_pos, k_mech) + hand_stiffness(
        air_pos, [[k_lat, k_lat, 0]] * 2
    )
    bz = np.array([[0, 0, 1, y, -x, 0] for x, y, _ in air_pos], dtype=float)
    big = np.block([[km, -bz.T], [bz, np.zeros((2, 2))]])
    sol = np.linalg.solve(big, [0, 0, -w, 0, 0, 0, 0, 0])
    q, p_air = sol[:6], sol[6:]
    mech_loads = [
        float(-(hand_stiffness([r], [k])[2] @ q))
        for r, k in zip(mech_pos, k_mech, strict=True)
    ]
    want = [*p_air, *mech_loads]
    assert sum(want) == pytest.approx(w, rel=1e-12)
    got = [s["reaction"]["z"] for s in doc["static"]["supports"]]
    # one 8x8 solve (an iteration with no pendulum to iterate): 1e-9 of W
    assert got == pytest.approx(want, abs=1e-9 * w)
    # the modes: mechanical and lateral springs, each air spring its own
    # n p_abs A^2/V at p = P/A, and K_g of all four static forces: the tilt
    # q also loads the springs sideways, F_i = -diag(k_i) T_i q (+ p e_z)
    k = km.copy()
    for i in range(2):
        k += n * (p_air[i] / area + ATM) * area**2 / volume * np.outer(bz[i], bz[i])

    def side(r, kk):
        x, y, z = r
        t = np.hstack([np.eye(3), [[0.0, z, -y], [-z, 0.0, x], [y, -x, 0.0]]])
        return -np.asarray(kk, dtype=float) * (t @ q)

    forces = [
        side(r, [k_lat, k_lat, 0.0]) + np.array([0.0, 0.0, p_air[i]])
        for i, r in enumerate(air_pos)
    ]
    forces += [side(r, kk) for r, kk in zip(mech_pos, k_mech, strict=True)]
    assert np.sum(forces, axis=0) == pytest.approx([0, 0, w], abs=1e-9 * w)
    k += hand_load_stiffness(np.vstack([air_pos, mech_pos]), forces)
    hz = hand_frequencies(mass_matrix(m, radii), k)
    assert np.sort(freqs(doc)) == pytest.approx(hz, rel=1e-8)  # a 6x6: 1e-8


def test_mechanical_support_beside_three_valves_carries_no_static_load(
    tmp_path, capsys
):
    # Three valves hold the platform at its design position: a mechanical
    # spring beside them is at its design length, so it carries nothing (and
    # is warned about), the valves carry the three-point loads, and the
    # spring still adds its stiffness to the modes.
    m, radii = 1000.0, (0.5, 0.7, 0.8)
    pos = np.array([[0.6, 0.45, -0.25], [0.6, -0.45, -0.25], [-0.6, 0.0, -0.25]])
    area, volume, n, k_lat = 7.9e-3, 2.1e-3, 1.4, 1.0e4
    extra_pos, extra_k = [0.0, 0.3, -0.3], [2.0e4, 2.0e4, 6.0e4]
    text = f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.7, z: 0.8}}\nsupports:\n"
    for i, p in enumerate(pos):
        text += air_support(f"air-{i}", p, area, volume, valve="ABC"[i], lateral=k_lat)
    text += (
        f"  - name: bumper\n    position: {extra_pos}\n"
        f"    stiffness: {{x: {extra_k[0]}, y: {extra_k[1]}, z: {extra_k[2]}}}\n"
    )
    code, out, err = cli(capsys, "modal", write(tmp_path, text), "--format", "json")
    assert code == 0, err
    doc = json.loads(out)
    w = m * G
    loads, k = _hand_air_table(
        pos, np.full(3, area), np.full(3, volume), n, k_lat, "ABC", w
    )
    got = [s["reaction"]["z"] for s in doc["static"]["supports"]]
    assert got == pytest.approx([*loads, 0.0], abs=1e-9 * w)
    assert re.search(r"bumper", err), err  # warned: no static load
    k += hand_stiffness([extra_pos], [extra_k])
    want = hand_frequencies(mass_matrix(m, radii), k)
    assert np.sort(freqs(doc)) == pytest.approx(want, rel=1e-8)


def test_elastomer_seismic_support_load_one_dof(tmp_path, capsys):
    # The issue's one-DOF case with a rubber mount: the mount's force is
    # k*(f*) Z = k (1 + i eta) Z at the mode's own frequency f*, whose peak
    # is k sqrt(1 + eta^2) |Z| = m Sa sqrt(1 + eta^2) (k = m w*^2, Z = Sa/w*^2):
    # the issue's m Sa sqrt(1 + 4 zeta^2)/n with zeta = eta/2, n = 1.
    m, kz, sa = 400.0, 2.0e5, 3.0
    (tmp_path / "flat.csv").write_text(
        f"period (s), sa (m/s2)\n0.001, {sa}\n20.0, {sa}\n", encoding="utf-8"
    )
    text = (
        f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}\n"
        "supports:\n"
        f"  - name: mount\n    position: [0, 0, 0]\n    stiffness: {{x: 3.0e5, y: 3.9e5, z: {kz}}}\n"
        "    rotational_stiffness: {x: 4.0e4, y: 5.0e4, z: 6.0e4}\n"
        f"    dynamic: {{z: {json.dumps(ROWS)}}}\n"
        "seismic:\n  spectrum: {code: CSV, file: flat.csv}\n  directions: [Z]\n"
        "  damping: 0.05\n"
    )
    code, out, err = cli(capsys, "seismic", write(tmp_path, text), "--format", "json")
    assert code == 0, err
    fz = brentq(
        lambda x: x - math.sqrt(kz * table_at(ROWS, x, 1) / m) / (2 * math.pi),
        0.1,
        200.0,
        xtol=1e-14,
    )
    dyn = m * sa * math.sqrt(1 + table_at(ROWS, fz, 2) ** 2)
    v = json.loads(out)["support_loads"]["mount"]
    assert v["static"] == pytest.approx(m * G, rel=1e-12)
    # the mode's 1e-10 iteration: 1e-8 relative
    assert v["max"] - v["static"] == pytest.approx(dyn, rel=1e-8)
    assert v["static"] - v["min"] == pytest.approx(dyn, rel=1e-8)


def test_yawed_air_springs_with_anisotropic_lateral_stiffness(tmp_path, capsys):
    # Upright air springs may be yawed (orientation [0, 0, g]): their own x, y
    # lateral stiffness (and pendulum) turn with them, R diag(kx, ky, 0) R^T
    # in body axes; the vertical air stiffness is unchanged.
    m, radii = 1000.0, (0.5, 0.7, 0.8)
    a, b, c, h = 0.6, 0.45, 0.45, 0.2
    pos = np.array([[a, b, -h], [a, -b, -h], [-a, c, -h], [-a, -c, -h]])
    area, volume, n, kx, ky = 7.9e-3, 2.1e-3, 1.4, 3.0e4, 1.0e4
    yaw = [30.0, -20.0, 75.0, 0.0]
    text = f"body:\n  mass: {m}\n  radii_of_gyration: {{x: 0.5, y: 0.7, z: 0.8}}\nsupports:\n"
    for i in range(4):
        text += air_support(f"iso-{i}", pos[i], area, volume, valve="ABCC"[i])
        text += (
            f"    stiffness: {{x: {kx}, y: {ky}}}\n    orientation: [0, 0, {yaw[i]}]\n"
        )
    doc = modal_json(capsys, write(tmp_path, text))
    w = m * G
    _, k = _hand_air_table(pos, np.full(4, area), np.full(4, volume), n, 0.0, "ABCC", w)
    for i in range(4):
        x, y, z = pos[i]
        t = np.hstack([np.eye(3), [[0.0, z, -y], [-z, 0.0, x], [y, -x, 0.0]]])
        r = _rot([0.0, 0.0, yaw[i]])
        k += t.T @ r @ np.diag([kx, ky, 0.0]) @ r.T @ t
    want = hand_frequencies(mass_matrix(m, radii), k)
    assert np.sort(freqs(doc)) == pytest.approx(want, rel=1e-8)


def test_a_denormal_cm_height_gives_no_numpy_warning(tmp_path, capsys):
    # h = 4.9e-324 (found by the fuzzer): the weight term is W h ~ 5e-320,
    # the platform stands (load factor inf); no overflow warning on the way.
    text = symmetric_yaml(
        1200.0, (0.5, 0.8, 0.9), 0.9, 0.3, 4.9e-324, (2e4, 2e4, 2.66e4)
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code, out, err = cli(capsys, "modal", write(tmp_path, text), "--format", "json")
    assert code == 0, err
    assert not [str(w.message) for w in caught], [str(w.message) for w in caught]
    assert lf_value(stability(json.loads(out))["load_factor"]) == math.inf
