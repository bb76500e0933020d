"""Numbers that are probably typed wrong: refused when impossible, warned when doubtful."""

from __future__ import annotations

import json

import pytest
from conftest import run_cli

BASE = """body:
  mass: 1000
  radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}
supports:
  symmetric: {{a: 1.0, b: 0.6, h: 0.3, stiffness: {{x: {kx}, y: {kx}, z: {kz}}}, damping: {{x: {c}, y: {c}, z: {c}}}}}
{extra}"""


def platform(tmp_path, *, kx="1.0e5", kz="4.0e5", c="0", extra=""):
    f = tmp_path / "p.yaml"
    f.write_text(BASE.format(kx=kx, kz=kz, c=c, extra=extra))
    return f


@pytest.mark.parametrize(
    ("extra", "where", "message"),
    [
        (
            "damping: {ratio: 5}\n",
            "6:18: damping.ratio",
            "must be below 1 (got 5): a ratio, not percent: 0.05 for 5 %",
        ),
        (
            "damping: {ratio: [0.02, 0.02, 2, 0.02, 0.02, 0.02]}\n",
            "6:31: damping.ratio[2]",
            "must be below 1 (got 2): a ratio, not percent: 0.05 for 5 %",
        ),
        (
            "damping: {loss_factor: 10}\n",
            "6:24: damping.loss_factor",
            "must be at most 2 (got 10): a factor, not percent: 0.1 for 10 %",
        ),
    ],
)
def test_damping_in_percent_is_refused(tmp_path, capsys, extra, where, message):
    f = platform(tmp_path, extra=extra)
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 2
    assert err == f"{f}:{where}: {message}\n"


@pytest.mark.parametrize(
    ("extra", "expected"),
    [
        (
            "damping: {ratio: 0.4}\n",
            "damping.ratio: a damping ratio of 0.4 (40 % of critical)",
        ),
        ("damping: {loss_factor: 1.5}\n", "damping.loss_factor: a loss factor of 1.5"),
    ],
)
def test_high_damping_is_warned_and_does_not_change_the_exit(
    tmp_path, capsys, extra, expected
):
    f = platform(tmp_path, extra=extra)
    code, out, err = run_cli(["modal", f, "--format", "json"], capsys)
    assert code == 0
    assert f"warning: {f}:6:" in err and expected in err
    assert any(expected in w for w in json.loads(out)["warnings"])


def test_stiffness_in_n_per_mm_is_warned(tmp_path, capsys):
    # 1000 kg on four 400 N/m springs (someone typed N/mm): 6 m of sag.
    f = platform(tmp_path, kx="100", kz="400")
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 0
    sag = 1000 * 9.80665 / (4 * 400)
    assert f"static sag under gravity is {sag:.3g} m: are the stiffnesses in N/m" in err


def test_sag_beyond_a_tenth_of_the_support_height_is_warned(tmp_path, capsys):
    # 0.05 m of sag, 0.3 m of height: more than 10 %, less than 1 m.
    kz = 1000 * 9.80665 / (4 * 0.05)
    f = platform(tmp_path, kz=f"{kz:.6g}")
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 0
    assert "is more than 10 % of the 0.3 m height" in err


def test_overdamped_supports_are_warned(tmp_path, capsys):
    f = platform(tmp_path, c="1.0e7")  # N s/m typed as... far past critical
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 0
    assert "every mode is overdamped; check that support damping is in N s/m" in err


def test_a_well_typed_platform_has_no_doubts(tmp_path, capsys):
    f = platform(tmp_path, c="2000", extra="damping: {ratio: 0.05}\n")
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 0 and err == ""


def test_a_ground_level_in_micrometres_per_second_is_warned(tmp_path, capsys):
    f = platform(
        tmp_path,
        c="2000",
        extra="""points: {table: [0, 0, 0.2]}
limits:
  response:
    - point: table
      ground: {bands: {4: {x: 2.0, y: 2.0, z: 5.0}}}
      criterion: VC-A
""",
    )
    code, out, err = run_cli(["check", f, "--format", "json"], capsys)
    assert code == 1  # the verdict is still given: 5 m/s fails VC-A
    expected = "ground check at 'table': a floor RMS velocity of 5 m/s (5e+03 mm/s)"
    assert expected in err
    assert any(expected in w for w in json.loads(out)["warnings"])


def test_a_slow_mode_is_printed_with_significant_digits(tmp_path, capsys):
    # kz = 1e-3 N/m per support under 1000 kg: a 0.16 mHz bounce, not free.
    f = platform(tmp_path, kx="1.0e5", kz="1.0e-3")
    code, out, _ = run_cli(["modal", f], capsys)
    assert code == 0
    fz = (4 * 1e-3 / 1000) ** 0.5 / (2 * 3.141592653589793)
    assert f"{fz:.4g}" in out  # 0.0001592, never a bare 0.0000
    assert "(free)" not in out


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("mass: 1e300", "body.mass: must be <= 1e+12 (got 1e300)"),
        ("mass: 1000\n  radii_of_gyration: {x: 1e200, y: 1, z: 1}", "must be <= 1e+06"),
    ],
)
def test_magnitudes_that_overflow_are_refused(tmp_path, capsys, text, message):
    f = tmp_path / "p.yaml"
    f.write_text(
        "body:\n  "
        + text
        + ("" if "radii" in text else "\n  radii_of_gyration: {x: 1, y: 1, z: 1}")
        + "\nsupports:\n  symmetric: {a: 1, b: 1, h: 0.2, stiffness: {x: 1e5, y: 1e5, z: 1e5}}\n"
    )
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 2 and message in err


def test_a_denormal_stiffness_is_refused(tmp_path, capsys):
    f = platform(tmp_path, kz="1e-320")
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 2
    assert (
        "must be 0 or at least 1e-06 (got 9.99989e-321)" in err
        or "must be 0 or at least 1e-06" in err
    )
