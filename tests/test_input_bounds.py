"""Inputs of issue 15 (sections 3-5): bounds, positioned errors and one-line messages."""

from __future__ import annotations

import json
import shutil

import pytest
from conftest import CONFIGS, run_cli

from eli_vib.errors import UsageError


def _platform(tmp_path):
    for name in ("eli-np-platform.yaml", "ground-site.csv"):
        shutil.copy(CONFIGS / name, tmp_path / name)
    return tmp_path / "eli-np-platform.yaml"


def test_the_same_band_twice_is_a_positioned_error(tmp_path, capsys):
    # `4` and `4.0` are two YAML keys but one band: before the fix, sorting the
    # pairs compared the levels and raised TypeError (an internal error).
    f = _platform(tmp_path)
    lim = tmp_path / "lim.yaml"
    lim.write_text(
        "limits:\n"
        "  response:\n"
        "    - point: laser_head\n"
        "      ground:\n"
        "        bands: {4: {x: 2.0e-6, y: 2.0e-6, z: 5.0e-6}, "
        "4.0: {x: 2.5e-6, y: 2.5e-6, z: 6.0e-6}}\n"
        "      criterion: VC-D\n"
    )
    code, out, err = run_cli(["check", f, "--limits", lim], capsys)
    assert code == 2
    assert out == ""
    assert err == (
        f"{lim}:5:60: limits.response[0].ground.bands.4.0: band 4 Hz is given twice "
        "(as '4' and as '4.0'): give each band once\n"
    )


SEISMIC_PLATE = (
    "body: {mass: 1000, radii_of_gyration: {x: 0.5, y: 0.6, z: 0.7}}\n"
    "supports:\n"
    "  symmetric: {a: 1.0, b: 0.6, h: 0.3, "
    "stiffness: {x: 1.0e5, y: 1.0e5, z: 4.0e5}}\n"
    "seismic:\n"
    "  spectrum: {code: EC8, ground: A, ag: AG}\n"
)
AG_DOUBT = "ag = 0.3 m/s^2 is 0.0306 g; if 0.3 g is meant, write 0.3g (ag is in m/s^2)"


def test_ag_below_1_m_s2_is_warned_in_the_file_and_by_the_flag_alike():
    # Issue 15: the file's `ag: 0.3` was warned ("g?") but `--ag 0.3` not.
    # One rule (config.bounds.low_ag_doubt) for both; 0.3 / 9.80665 = 0.0306.
    from eli_vib.config.bounds import low_ag_doubt
    from eli_vib.config.seismic import from_flags

    assert low_ag_doubt(0.3) == AG_DOUBT
    assert low_ag_doubt(1.0) is None  # the bound itself is a plausible 0.1 g
    notes: list[str] = []
    spec = from_flags(ag="0.3", note=notes.append)
    assert spec.ag_m_s2 == 0.3
    assert notes == [f"warning: --ag 0.3: {AG_DOUBT}"]
    notes.clear()
    # 0.3g is 0.3 * 9.80665 m/s^2 exactly as written: no doubt
    assert from_flags(ag="0.3g", note=notes.append).ag_m_s2 == 0.3 * 9.80665
    assert notes == []


def test_ag_in_g_is_accepted_in_the_file(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(SEISMIC_PLATE.replace("AG", "0.3g"))
    code, out, err = run_cli(["seismic", f, "--format", "json"], capsys)
    assert code == 0, err
    assert "warning" not in err

    # the JSON echoes the design ground acceleration in m/s^2
    assert json.loads(out)["spectrum"]["ag_m_s2"] == 0.3 * 9.80665
    f.write_text(SEISMIC_PLATE.replace("AG", "0.3"))
    code, _, err = run_cli(["seismic", f, "--format", "json"], capsys)
    assert code == 0
    assert err == f"warning: {f}:5:40: seismic.spectrum.ag: {AG_DOUBT}\n"


@pytest.mark.parametrize(
    ("text", "got"),
    [("1e-160,1", "1e-160"), ("0.5,1e5", "1e+05"), ("1e-5:1:10", "1e-05")],
)
def test_periods_are_bounded(text, got):
    # Issue 15: `spectrum --periods 1e-160,1` printed nan (omega^2 overflows).
    from eli_vib.config.records import parse_periods

    with pytest.raises(UsageError) as exc:
        parse_periods(text)
    assert str(exc.value) == (
        f"--periods {text}: a period must be 0 or from 0.0001 to 10000 s (got {got})"
    )
    # the bounds themselves and the rigid oscillator are periods
    assert parse_periods("0,1e-4,1e4").tolist() == [0.0, 1e-4, 1e4]


def test_spectrum_periods_flag_is_one_line(tmp_path, capsys):
    rec = tmp_path / "r.csv"
    rec.write_text("time,acc (g)\n0,0\n0.01,0.1\n0.02,0\n")
    code, out, err = run_cli(["spectrum", rec, "--periods", "1e-160,1"], capsys)
    assert code == 2
    assert out == ""
    assert err == (
        "error: --periods 1e-160,1: a period must be 0 or from 0.0001 to 10000 s "
        "(got 1e-160)\n"
    )
