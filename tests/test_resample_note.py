"""`simulate --dt` that differs from a record's step says that it resamples."""

from __future__ import annotations

from pathlib import Path

from eli_vib.cli import main

ROOT = Path(__file__).resolve().parent.parent
PLATFORM = str(ROOT / "configs" / "eli-np-platform.yaml")
RECORD = str(ROOT / "tests" / "data" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2")


def test_dt_other_than_the_record_step_is_noted(capsys):
    assert main(["simulate", PLATFORM, "--ground", RECORD, "--dt", "0.02"]) == 0
    err = capsys.readouterr().err
    assert "(step 0.01 s) is resampled onto the time step dt = 0.02 s" in err


def test_dt_equal_to_the_record_step_says_nothing(capsys):
    assert main(["simulate", PLATFORM, "--ground", RECORD, "--dt", "0.01"]) == 0
    assert "resampled" not in capsys.readouterr().err
