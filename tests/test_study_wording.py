"""A study that leaves checks out says its cases pass every *evaluated* check."""

from __future__ import annotations

from pathlib import Path

from eli_vib.cli import main

ROOT = Path(__file__).resolve().parent.parent
PLATFORM = str(ROOT / "configs" / "eli-np-platform.yaml")
LIMITS = str(ROOT / "configs" / "limits-pass.yaml")


def test_large_study_says_which_checks_its_count_covers(capsys):
    # 1,001 cases: above the 1,000 of the full-analysis checks (response,
    # support force, seismic), which are then not evaluated
    args = ["study", PLATFORM, "--limits", LIMITS]
    vary = ["--vary", "supports.symmetric.stiffness.z=1e5:3e5:1001"]
    assert main([*args, *vary]) == 0
    out = capsys.readouterr()
    assert "pass every evaluated check" in out.out
    assert "not evaluated" in out.err


def test_small_study_evaluates_every_check(capsys):
    args = ["study", PLATFORM, "--limits", LIMITS]
    assert main([*args, "--vary", "supports.symmetric.stiffness.z=1e5:3e5:3"]) == 0
    out = capsys.readouterr().out
    assert "pass every check" in out and "evaluated" not in out
