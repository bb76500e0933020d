"""The built-in stability check of ``eli-vib check`` (issue 16, section 1).

Reference: four identical supports at ``(+-a, +-b, -h)`` with vertical
stiffness ``kz`` under a weight ``W = m g``. The (Y, phi_x) pair has the
elastic stiffness ``[[4 ky, 4 ky h], [4 ky h, 4 ky h^2 + 4 kz b^2]]`` and the
load stiffness ``-W h`` on phi_x; ``K_e + lambda K_g`` is singular where its
determinant ``4 ky (4 kz b^2 - lambda W h)`` vanishes, so the load factor
(the weight multiple at which the table tips) is ``4 kz b^2 / (W h)`` (the
lateral springs at the supports' level do not help: they condense out), and
the same with ``a`` for (X, phi_y). The issue's tall table (1,200 kg, b =
0.3, h = 1, kz = 2.66e4) has ``9576 / 11768 = 0.8137``: unstable.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import run_cli

G = 9.80665
M, KZ, KXY, H = 1200.0, 2.66e4, 2.0e4, 1.0


def load_factor(a: float, b: float, h: float = H) -> float:
    """Smallest of the two rocking load factors, by hand."""
    return 4 * KZ * min(a, b) ** 2 / (M * G * h)


def platform(
    tmp_path: Path,
    b: float,
    limits: str = "  frequency_hz: {min: 0.1}",
    extra: str = "",
    z: float = -H,
) -> Path:
    corners = [(0.9, b), (-0.9, b), (-0.9, -b), (0.9, -b)]
    sup = "".join(
        f"  - {{name: s{i}, position: [{x}, {y}, {z}], "
        f"stiffness: {{x: {KXY}, y: {KXY}, z: {KZ}}}}}\n"
        for i, (x, y) in enumerate(corners)
    )
    text = (
        f"name: tall table\n{extra}body:\n  mass: {M}\n"
        "  inertia: {xx: 300.0, yy: 500.0, zz: 400.0}\n"
        f"supports:\n{sup}points:\n  top: [0, 0, 0.5]\nlimits:\n{limits}\n"
    )
    path = tmp_path / "tall.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def check_json(capsys, path: Path) -> tuple[int, dict]:
    code, out, err = run_cli(["check", str(path), "--format", "json"], capsys)
    assert code in (0, 1), err
    return code, json.loads(out)


def stability(doc: dict) -> dict:
    (s,) = [c for c in doc["checks"] if c["kind"] == "stability"]
    return s


def test_the_issues_tall_table_fails_as_unstable(tmp_path, capsys):
    code, doc = check_json(capsys, platform(tmp_path, 0.3))
    assert code == 1 and not doc["passed"]
    s = stability(doc)
    assert s["name"] == "stability: load factor" and not s["passed"]
    # 1e-9: the pencil's eigenvalue, round-off only
    assert s["value"] == pytest.approx(load_factor(0.9, 0.3), rel=1e-9)
    assert s["value"] == pytest.approx(9576.0 / (M * G), rel=1e-12)
    assert s["limit"] == 1.5 and s["unit"] == "1"
    assert s["margin"] == pytest.approx(s["value"] / 1.5 - 1, rel=1e-12)
    assert "unstable" in s["detail"] and "needs supports" in s["detail"]
    assert "phi_x" in s["detail"]  # the rocking about x tips it
    # the table names what to change, and fails first
    code, out, _ = run_cli(["check", str(platform(tmp_path, 0.3))], capsys)
    assert code == 1
    first = next(line for line in out.splitlines() if "FAIL" in line)
    assert first.split()[:4] == ["FAIL", "stability:", "load", "factor"]


def test_a_stable_table_short_of_the_margin_fails_by_hand(tmp_path, capsys):
    """With b = 0.4: 4 kz b^2 / (W h) = 17024 / 11768 = 1.447 < 1.5."""
    lam = load_factor(0.9, 0.4)
    assert 1.44 < lam < 1.45
    code, doc = check_json(capsys, platform(tmp_path, 0.4))
    s = stability(doc)
    assert code == 1 and not s["passed"]
    assert s["value"] == pytest.approx(lam, rel=1e-9)
    assert "below the required 1.5" in s["detail"]
    # supports 1.5 / 1.447 = 1.037 x as stiff reach the margin
    assert f"{1.5 / lam:.3g}x as stiff" in s["detail"]
    # a smaller margin, given in the limits, passes it
    limits = "  frequency_hz: {min: 0.1}\n  stability: {min_load_factor: 1.4}"
    code, doc = check_json(capsys, platform(tmp_path, 0.4, limits))
    s = stability(doc)
    assert code == 0 and s["passed"] and s["limit"] == 1.4
    assert s["margin"] == pytest.approx(lam / 1.4 - 1, rel=1e-9)


def test_a_wide_table_passes(tmp_path, capsys):
    code, doc = check_json(capsys, platform(tmp_path, 0.6))
    s = stability(doc)
    # b = 0.6 < a = 0.9: the rocking about x still governs
    assert code == 0 and s["passed"]
    assert s["value"] == pytest.approx(load_factor(0.9, 0.6), rel=1e-9)


def test_an_unstable_platform_skips_the_response_checks(tmp_path, capsys):
    limits = (
        "  frequency_hz: {min: 0.1}\n  response:\n    - point: top\n"
        "      ground: {curve: VC-A}\n      criterion: VC-A"
    )
    code, doc = check_json(capsys, platform(tmp_path, 0.3, limits))
    assert code == 1
    kinds = {c["kind"] for c in doc["checks"]}
    assert "ground" not in kinds and "frequency" in kinds
    assert "not evaluated: ground" in stability(doc)["detail"]
    # stable: the same limits give ground checks
    code, doc = check_json(capsys, platform(tmp_path, 0.6, limits))
    assert "ground" in {c["kind"] for c in doc["checks"]}


def test_without_gravity_stiffness_the_check_still_runs(tmp_path, capsys):
    limits = (
        "  frequency_hz: {min: 0.1}\n  response:\n    - point: top\n"
        "      ground: {curve: VC-A}\n      criterion: VC-A"
    )
    path = platform(tmp_path, 0.3, limits, extra="gravity_stiffness: false\n")
    code, doc = check_json(capsys, path)
    s = stability(doc)
    assert code == 1 and not s["passed"]
    assert s["value"] == pytest.approx(load_factor(0.9, 0.3), rel=1e-9)
    assert "gravity_stiffness: false" in s["detail"]
    # the idealised platform responds: its ground checks are evaluated
    assert "ground" in {c["kind"] for c in doc["checks"]}


def test_supports_above_the_centre_of_mass_cannot_tip(tmp_path, capsys):
    """Load points above the CM: K_g = +W h' on the rocking, load factor inf."""
    code, doc = check_json(capsys, platform(tmp_path, 0.3, z=0.5))
    s = stability(doc)
    assert code == 0 and s["passed"]
    assert s["value"] == "inf"  # JSON's infinity
    assert s["margin"] is None
    assert "cannot tip" in s["detail"]
