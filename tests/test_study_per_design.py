"""``study`` and ``tune`` of platforms with air springs or stiffness tables.

The batched kernel has neither, so each case goes through the full
single-design analysis (``checks.batch.evaluate_designs``). The references:
``modal``'s analysis of the same file with the case's numbers written into
the YAML (the config path, not ``case_system``), the air-spring bounce by
hand, and failure counts recounted from the regenerated samples.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import CONFIGS
from conftest import run_cli as run

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis.modal import analyse
from eli_vib.config.build import load_design, read_platform
from eli_vib.config.study import parse_tolerance, resolve_path, samples

AIR = CONFIGS / "optical-table-air.yaml"
RUBBER = CONFIGS / "machine-on-rubber.yaml"
P_ATM = 101_325.0  # the default atmosphere [Pa]

# Three identical air springs, each on its own valve, at an equilateral
# triangle centred under the CM: each carries W/3 and the bounce is
# decoupled (sum of k_i r_i = 0), so f_z = sqrt(3 k / m) / 2 pi with
# k = n p_abs A^2 / V and p = W / (3 A), i.e. sqrt(n g A p_abs / (V p)) / 2 pi.
R = 0.6  # radius of the triangle [m]
N_POLY, AREA, VOLUME = 1.4, 6.0e-3, 3.0e-3
TRIANGLE = """\
name: Three air springs
body:
  mass: @MASS@
  radii_of_gyration: {x: 0.5, y: 0.5, z: 0.6}
supports:
"""
for _j in range(3):
    _a = 2 * math.pi * _j / 3
    TRIANGLE += f"""\
  - name: s{_j}
    position: [{R * math.cos(_a):.12g}, {R * math.sin(_a):.12g}, -0.2]
    air: {{area: @AREA@, volume: @VOLUME@, polytropic: {N_POLY}}}
    stiffness: {{x: 2.0e4, y: 2.0e4}}
    levelling: V{_j}
"""
TRIANGLE += "valves: [V0, V1, V2]\n"


def triangle(tmp_path: Path, mass: float = 500.0, **air: float) -> Path:
    path = tmp_path / "triangle.yaml"
    text = TRIANGLE.replace("@MASS@", repr(mass))
    text = text.replace("@AREA@", repr(air.get("area", AREA)))
    path.write_text(text.replace("@VOLUME@", repr(air.get("volume", VOLUME))))
    return path


def bounce_hz(mass: float, area: float = AREA, volume: float = VOLUME) -> float:
    """The air-spring bounce by hand (see TRIANGLE)."""
    p = mass * STANDARD_GRAVITY / (3 * area)  # gauge pressure of each spring
    return math.sqrt(N_POLY * STANDARD_GRAVITY * area * (p + P_ATM) / (volume * p)) / (
        2 * math.pi
    )


def modal_hz(path: Path, old: str, new: str, tmp_path: Path) -> np.ndarray:
    """``analyse`` of the file with one number rewritten in its text."""
    text = path.read_text()
    assert text.count(old) == 1, old
    case = tmp_path / f"case-{len(list(tmp_path.iterdir()))}.yaml"
    case.write_text(text.replace(old, new))
    design = load_design(str(case))
    return analyse(design.system, design.damping).modes.frequency_hz


def grid(args: list[object], capsys) -> dict:
    code, out, err = run(["study", *args, "--format", "json"], capsys)
    assert code == 0, err
    return json.loads(out)


def frequencies(case: dict) -> np.ndarray:
    return np.array(case["frequency_hz"], dtype=float)


def test_air_mass_grid_gives_the_bounce_by_hand_and_modal_per_case(tmp_path, capsys):
    path = triangle(tmp_path)
    masses = [300.0, 450.0, 600.0]
    doc = grid([path, "--vary", "body.mass=300:600:3"], capsys)
    assert len(doc["cases"]) == 3
    for m, case in zip(masses, doc["cases"], strict=True):
        f = frequencies(case)
        # the bounce is one of the six (two eigen-solutions of 6x6: 1e-9)
        assert np.min(np.abs(f - bounce_hz(m))) / bounce_hz(m) < 1e-9
        # every mode as modal gives it for the file with that mass written
        ref = modal_hz(path, "mass: 500.0", f"mass: {m!r}", tmp_path)
        np.testing.assert_allclose(f, ref, rtol=1e-9)


def test_air_area_grid_gives_the_bounce_by_hand(tmp_path, capsys):
    # --vary with [*]: every spring the same area, the bounce stays decoupled
    path = triangle(tmp_path)
    doc = grid([path, "--vary", "supports[*].air.area=4e-3:8e-3:3"], capsys)
    for a, case in zip([4e-3, 6e-3, 8e-3], doc["cases"], strict=True):
        f = frequencies(case)
        assert np.min(np.abs(f - bounce_hz(500.0, area=a))) / bounce_hz(500.0, a) < 1e-9


def test_the_optical_table_mass_grid_equals_modal_per_case(tmp_path, capsys):
    doc = grid([AIR, "--vary", "body.mass=800:1200:3"], capsys)
    for m, case in zip([800.0, 1000.0, 1200.0], doc["cases"], strict=True):
        ref = modal_hz(AIR, "mass: 1000.0", f"mass: {m!r}", tmp_path)
        # same analysis, two routes to the System: round-off only
        np.testing.assert_allclose(frequencies(case), ref, rtol=1e-9)
        assert case["stable"] is True


def test_elastomer_grid_equals_modal_per_case(tmp_path, capsys):
    doc = grid([RUBBER, "--vary", "body.mass=1800:3000:3"], capsys)
    for m, case in zip([1800.0, 2400.0, 3000.0], doc["cases"], strict=True):
        ref = modal_hz(RUBBER, "mass: 2400.0", f"mass: {m!r}", tmp_path)
        # each mode iterated to its own frequency (to 1e-10): 1e-8
        np.testing.assert_allclose(frequencies(case), ref, rtol=1e-8)


def test_air_area_tolerance_failure_count_equals_a_hand_count(tmp_path, capsys):
    path = triangle(tmp_path)
    n, seed = 32, 11
    # mode 3 is the bounce (between the rocking pair at 0.64 Hz and the yaw
    # at 1.74 Hz; +-5 % with +-10 % areas): a limit at its nominal value
    limit = bounce_hz(500.0)
    lim = tmp_path / "lim.yaml"
    lim.write_text(f"limits:\n  modes:\n    - {{mode: 3, max: {limit!r}}}\n")
    code, out, err = run(
        [
            "study",
            path,
            "--tolerance",
            "supports[*].air.area=±10%",
            "--samples",
            n,
            "--seed",
            seed,
            "--limits",
            lim,
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    doc = json.loads(out)
    # the samples again, as the study draws them, and each case by modal
    inp = read_platform(str(path), full=True)
    tol = parse_tolerance("supports[*].air.area=±10%")
    param = resolve_path(inp, tol.path, "--tolerance", each=True)
    values = samples([param], [tol], n, "sobol", seed)
    fails = 0
    for row in values:
        text = path.read_text()
        parts = text.split(f"area: {AREA!r}")
        assert len(parts) == 4
        case = tmp_path / "sample.yaml"
        case.write_text(
            "".join(p + f"area: {float(a)!r}" for p, a in zip(parts, row, strict=False))
            + parts[3]
        )
        design = load_design(str(case))
        f = analyse(design.system, design.damping).modes.frequency_hz
        fails += bool(f[2] > limit)
    assert 0 < fails < n  # the limit cuts the distribution
    assert doc["failure_probability"]["any"] == pytest.approx(fails / n, abs=1e-12)
    assert doc["stability"]["probability"] == 0.0


def test_air_limits_are_all_evaluated_case_by_case(tmp_path, capsys):
    # the optical table's load ratings (support_load) and a ground response
    lim = tmp_path / "lim.yaml"
    lim.write_text(
        "limits:\n  frequency_hz: {min: 0.5}\n  response:\n"
        "    - {point: laser, ground: {curve: VC-A}, criterion: VC-E}\n"
    )
    doc = grid([AIR, "--vary", "body.mass=800:1200:2", "--limits", lim], capsys)
    assert doc["not_evaluated"] == []
    assert any(name.startswith("support_load") for name in doc["checks"])
    assert "stability: load factor" in doc["checks"]
    assert any(name.startswith("ground: laser") for name in doc["checks"])
    assert "frequency: mode 1" in doc["checks"]  # no label in a column name


@pytest.mark.parametrize(
    ("config", "what"),
    [(AIR, "air springs"), (RUBBER, "dynamic: stiffness tables")],
)
def test_more_than_1000_cases_are_refused(config, what, capsys):
    code, out, err = run(["study", config, "--vary", "body.mass=800:1200:1001"], capsys)
    assert code == 2
    assert out == ""
    line = err.strip()
    assert len(line.splitlines()) == 1
    assert "1,001 cases, more than the 1,000" in line
    assert f"the batched kernel has no {what}" in line


def test_a_cluster_is_refused(capsys):
    code, _, err = run(
        ["study", AIR, "--vary", "body.mass=800:1200:3", "--workers", 2], capsys
    )
    assert code == 2
    assert "analysed one design at a time, in this process" in err


def test_tune_centres_the_air_bounce_in_its_band(tmp_path, capsys):
    # a band [a, b] on the bounce: the worst relative margin is largest at
    # f = 2 a b / (a + b); the volume then follows from the bounce by hand
    path = triangle(tmp_path)
    a, b = 1.0, 1.4
    target = 2 * a * b / (a + b)
    lim = tmp_path / "lim.yaml"
    lim.write_text(f"limits:\n  modes:\n    - {{label: Z, min: {a}, max: {b}}}\n")
    out_file = tmp_path / "tuned.yaml"
    code, out, err = run(
        [
            "tune",
            path,
            "--free",
            "supports[*].air.volume=1e-3:2e-2",
            "--limits",
            lim,
            "--format",
            "json",
            "--output",
            out_file,
        ],
        capsys,
    )
    assert code == 0, err
    doc = json.loads(out)
    volume = doc["free"][0]["after"]
    # f^2 V is constant (the bounce by hand): V = V0 (f0 / target)^2
    expected = VOLUME * (bounce_hz(500.0) / target) ** 2
    assert volume == pytest.approx(expected, rel=1e-4)  # DE tol + 6 digits
    # the file written holds that volume on every spring
    assert out_file.read_text().count(f"volume: {volume:.6g}") == 3


def load_factor(mass: float, volume: float, h: float = 0.2) -> float:
    """The triangle's rocking load factor by hand.

    Rocking about a horizontal axis through the CM: three springs at radius R
    give (3/2) k R^2 against the weight's -W h (the lateral springs at the
    load points do not resist a rotation about them), so
    lambda = (3/2) n p_abs A^2 R^2 / (V W h).
    """
    w = mass * STANDARD_GRAVITY
    p_abs = w / (3 * AREA) + P_ATM
    return 1.5 * N_POLY * p_abs * AREA**2 * R**2 / (volume * w * h)


def test_air_volume_grid_load_factors_and_unstable_cases_by_hand(tmp_path, capsys):
    path = triangle(tmp_path)
    volumes = np.linspace(0.8e-2, 1.3e-2, 6)
    doc = grid([path, "--vary", "supports[*].air.volume=0.8e-2:1.3e-2:6"], capsys)
    factors = [load_factor(500.0, v) for v in volumes]
    for lam, case in zip(factors, doc["cases"], strict=True):
        # a generalised eigenvalue against a closed form: round-off, 1e-9
        assert case["load_factor"] == pytest.approx(lam, rel=1e-9)
        assert case["stable"] == bool(lam > 1.0)
    assert doc["unstable"] == sum(lam <= 1.0 for lam in factors)
    assert 0 < doc["unstable"] < 6


def test_mass_tolerance_probability_of_instability_by_hand(tmp_path, capsys):
    # lambda = (n A R^2 / (2 V h)) (1 + 3 A p_atm / W) falls with the weight:
    # at this volume the table tips above m_crit, near the nominal 500 kg
    volume = 1.04e-2
    path = triangle(tmp_path, volume=volume)
    n, seed = 64, 5
    code, out, err = run(
        [
            "study",
            path,
            "--tolerance",
            "body.mass=±10%",
            "--samples",
            n,
            "--seed",
            seed,
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    doc = json.loads(out)
    inp = read_platform(str(path), full=True)
    tol = parse_tolerance("body.mass=±10%")
    param = resolve_path(inp, tol.path, "--tolerance", each=True)
    masses = samples([param], [tol], n, "sobol", seed)[:, 0]
    unstable = sum(load_factor(float(m), volume) <= 1.0 for m in masses)
    assert 0 < unstable < n
    assert doc["stability"]["unstable"] == unstable
    assert doc["stability"]["probability"] == pytest.approx(unstable / n, abs=1e-12)


def test_a_case_the_analysis_refuses_is_invalid(capsys):
    # iso-A at y = -2 m: the CM leaves the valves' triangle, valve A would pull
    args = ["study", AIR, "--vary", "supports[0].position[1]=-2:0.4:3"]
    code, _, err = run(args, capsys)
    assert code == 2
    assert "case 1 (supports[0].position[1] = -2) makes no platform" in err
    assert "cannot pull" in err and len(err.strip().splitlines()) == 1
    code, out, err = run([*args, "--on-invalid", "skip", "--format", "json"], capsys)
    assert code == 0, err
    assert "2 invalid cases skipped" in err
    doc = json.loads(out)
    assert [c["frequency_hz"] is None for c in doc["cases"]] == [True, True, False]
    # an area below the input's bound: the same bound, the same refusal
    code, _, err = run(
        ["study", AIR, "--vary", "supports[0].air.area=1e-7:1e-2:3"], capsys
    )
    assert code == 2
    assert "an air spring's area must be 1e-06 to 5" in err


def test_a_tolerance_study_one_design_at_a_time_is_by_mode_index_with_a_warning():
    # Air springs: each case is analysed on its own (no stacked shapes), so the
    # statistics stay by mode index, and the run says so (issue 18 §3).
    import eli_vib

    seen: list[str] = []
    run = eli_vib.study(AIR, tolerances=["body.mass=±5%"], samples=8, note=seen.append)
    doc = json.loads(run.to_json())
    assert doc["modes"] == [] and doc["tracking"] is None
    assert any("the statistics are by mode index" in s for s in seen), seen
    assert "ambiguous" not in run.to_table(color=False)
