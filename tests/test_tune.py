"""``eli-vib tune`` against an optimum derived by hand, and its rewritten file."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from conftest import run_cli

ELI = "configs/eli-np-platform.yaml"
M = 5.41e7  # the example's mass [kg]


def _limits(tmp_path, text):
    p = tmp_path / "limits.yaml"
    p.write_text(text)
    return p


def test_the_bounce_band_optimum_by_hand(tmp_path, capsys):
    # One limit, the bounce mode in [A, B]: the worst margin is
    # min((f - A)/A, (B - f)/B), largest where both are equal:
    # f* = 2 A B / (A + B); f = sqrt(4 kz / m) / 2 pi gives kz* = m (2 pi f*)^2 / 4.
    a, b = 1.4, 2.0
    lim = _limits(
        tmp_path, f"limits:\n  modes:\n    - {{label: Z, min: {a}, max: {b}}}\n"
    )
    code, out, err = run_cli(
        [
            "tune",
            ELI,
            "--limits",
            lim,
            "--free",
            "supports.symmetric.stiffness.z=5e8:3e9",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    doc = json.loads(out)
    f_star = 2 * a * b / (a + b)
    kz_star = M * (2 * math.pi * f_star) ** 2 / 4
    kz = doc["free"][0]["after"]
    # differential evolution converges to 1e-8 of the objective; the margin is
    # linear in f near the optimum, so kz is found to ~1e-6
    assert kz == pytest.approx(kz_star, rel=1e-5)
    assert doc["worst_margin_after"] == pytest.approx((b - f_star) / b, rel=1e-5)
    assert doc["passed"] is True


def test_same_seed_same_values_and_output_file_changes_only_the_number(
    tmp_path, capsys
):
    lim = _limits(tmp_path, "limits:\n  modes:\n    - {label: Z, min: 1.4, max: 2.0}\n")
    platform = tmp_path / "eli.yaml"
    original = Path(ELI).read_text(encoding="utf-8")
    platform.write_text(original)
    tuned = tmp_path / "tuned.yaml"
    args = [
        "tune",
        platform,
        "--limits",
        lim,
        "--free",
        "supports.symmetric.stiffness.z=5e8:3e9",
        "--format",
        "json",
        "--seed",
        "4",
    ]
    _, out1, _ = run_cli([*args, "--output", tuned], capsys)
    _, out2, _ = run_cli(args, capsys)
    assert json.loads(out1)["free"] == json.loads(out2)["free"]
    before = original.splitlines()
    after = tuned.read_text().splitlines()
    changed = [i for i, (x, y) in enumerate(zip(before, after, strict=True)) if x != y]
    assert len(changed) == 1  # comments, order and every other number kept
    line = after[changed[0]]
    assert "stiffness: {x: 8.0e8, y: 8.0e8, z: " in line
    kz = float(line.split("z: ")[1].split("}")[0])
    assert kz == pytest.approx(json.loads(out1)["free"][0]["after"], rel=1e-5)
    # the rewritten file is a valid platform with that stiffness
    code, _, _ = run_cli(["modal", tuned, "--format", "json"], capsys)
    assert code == 0


def test_no_values_pass_exit_1_with_the_check(tmp_path, capsys):
    lim = _limits(tmp_path, "limits:\n  frequency_hz: {min: 30.0}\n")
    code, _, err = run_cli(
        [
            "tune",
            ELI,
            "--limits",
            lim,
            "--free",
            "supports.symmetric.stiffness.z=1e9:2e9",
        ],
        capsys,
    )
    assert code == 1
    assert "cannot be met" in err and "30 Hz minimum" in err


@pytest.mark.parametrize(
    ("free", "message"),
    [
        ("supports.symmetric.stiffness.z=2e9:1e9", "LO must be below HI"),
        ("supports.symmetric.stiffness.q=1e9:2e9", "not a number of this platform"),
        ("supports.symmetric.stiffness.z=1e9", "write PATH=LO:HI"),
        ("body.mass=-2:-1", "no values inside the --free bounds make a platform"),
    ],
)
def test_bad_free_is_one_line_exit_2(tmp_path, capsys, free, message):
    lim = _limits(tmp_path, "limits:\n  frequency_hz: {min: 1.0}\n")
    code, _, err = run_cli(["tune", ELI, "--limits", lim, "--free", free], capsys)
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1
