"""Small studies check the response limits too, each case with a full analysis."""

from __future__ import annotations

import json

import pytest
from conftest import run_cli

ELI = "configs/eli-np-platform.yaml"
LIMITS = """\
limits:
  frequency_hz: {min: 0.8, max: 3.0}
  seismic:
    stroke: {max: 0.13}
  support_force:
    - {max: 500.0, at_hz: 24.5, excitation: {force: Fz, amplitude: 2000, at: gamma_source}}
"""


def test_a_grid_case_at_the_files_value_is_checked_as_check_does(tmp_path, capsys):
    lim = tmp_path / "limits.yaml"
    lim.write_text(LIMITS)
    kz = 1.37e9  # the file's value: that case is the platform as written
    code, out, err = run_cli(
        [
            "study",
            ELI,
            "--vary",
            f"supports.symmetric.stiffness.z={kz}:{2 * kz}:2",
            "--limits",
            lim,
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    assert "not evaluated" not in err
    doc = json.loads(out)
    assert doc["not_evaluated"] == []
    assert "seismic: support stroke (any axis)" in doc["checks"]
    assert "support force: supports (24.5 Hz)" in doc["checks"]
    code, out, _ = run_cli(["check", ELI, "--limits", lim, "--format", "json"], capsys)
    report = json.loads(out)
    margins = [c["margin"] for c in report["checks"] if c["margin"] is not None]
    case = doc["cases"][0]
    assert case["values"]["supports.symmetric.stiffness.z"] == kz
    # the same checks of the same design: the same worst margin (1e-9: the
    # batched and the single-design eigen-solutions agree to round-off)
    assert case["worst_margin"] == pytest.approx(min(margins), rel=1e-9)
    failed = {c["name"] for c in report["checks"] if not c["passed"]}
    assert bool(failed) == bool(case["failed"])


def test_more_cases_than_the_full_check_allows_are_named(tmp_path, capsys):
    lim = tmp_path / "limits.yaml"
    lim.write_text(LIMITS)
    code, out, err = run_cli(
        [
            "study",
            ELI,
            "--vary",
            "supports.symmetric.stiffness.z=1e9:2e9:1001",
            "--limits",
            lim,
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0
    assert "not evaluated in a study of more than 1,000 cases" in err
    assert json.loads(out)["not_evaluated"] == ["support_force", "seismic"]
