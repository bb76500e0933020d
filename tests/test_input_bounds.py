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


@pytest.fixture
def record(tmp_path):
    rec = tmp_path / "r.csv"
    rec.write_text("time,acc (g)\n0,0\n0.01,0.1\n0.02,0\n")
    return rec


@pytest.mark.parametrize("scale", ["1e200", "-2e6"])
def test_the_scale_flag_is_bounded_as_the_file_is(tmp_path, capsys, record, scale):
    # Issue 15: the file caps a record's scale at 1e6, the flag took 1e200
    # (nan results).
    f = _platform(tmp_path)
    code, out, err = run_cli(
        ["simulate", f, "--ground", record, "--scale", scale], capsys
    )
    assert code == 2 and out == ""
    assert err == (
        f"error: --scale {float(scale)!r}: a record's factor must be finite and at "
        "most 1e+06 in size (as the file's scale)\n"
    )


def test_a_tiny_dt_is_refused_with_a_short_step_count(tmp_path, capsys):
    # Issue 15: the count had 400 digits. 4.12 s (the default duration of the
    # example: five periods of its slowest mode) at 1e-300 s.
    f = _platform(tmp_path)
    code, _, err = run_cli(
        ["simulate", f, "--initial", "Z=0.01", "--dt", "1e-300"], capsys
    )
    assert code == 2
    assert err.startswith("error: ") and err.count("\n") == 1
    assert err.endswith(
        " s at 1e-300 s is 4.12e+300 steps (1 to 20,000,000): give a larger --dt "
        "or a shorter --duration\n"
    )
    assert len(err) < 140


def test_resample_of_a_denormal_step_is_one_line(capsys, record):
    # Issue 15: a raw RuntimeWarning and "cannot convert float infinity to
    # integer".
    code, out, err = run_cli(["spectrum", record, "--resample", "5e-324"], capsys)
    assert code == 2 and out == ""
    assert err == "error: --resample 5e-324: the time step must be from 1e-06 to 10 s\n"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["--code", "EC8", "--ground", "A", "--ag", "2", "--td", "0.3"],
            "--td 0.3: corner periods must be 0 < TB <= TC <= TD (got 0.15, 0.4, 0.3 s)",
        ),
        (
            ["--code", "P100", "--ag", "2", "--tc", "1.2", "--tb", "1.5", "--td", "2"],
            "--tb 1.5, --tc 1.2, --td 2: corner periods must be 0 < TB <= TC <= TD "
            "(got 1.5, 1.2, 2 s)",
        ),
        (
            ["--code", "P100", "--ag", "2", "--td", "0.5"],
            "--td 0.5: vertical spectrum: corner periods must be 0 < TB <= TC <= TD "
            "(got 0.072, 0.72, 0.5 s)",
        ),
    ],
)
def test_corner_period_errors_name_the_flags(tmp_path, capsys, args, message):
    # EC8 type 1 ground A: TB 0.15, TC 0.4 s; P100 TC 1.6 s: TCv = 0.45 TC
    # = 0.72 s, TBv = 0.1 TCv = 0.072 s (the issue: --td was not named).
    f = _platform(tmp_path)
    code, _, err = run_cli(["seismic", f, *args], capsys)
    assert code == 2
    assert err == f"error: {message}\n"


def test_a_csv_given_as_limits_is_quoted_short(tmp_path, capsys):
    # Issue 15: the whole CSV was quoted in one line.
    f = _platform(tmp_path)
    lim = tmp_path / "ground-site.csv"
    code, _, err = run_cli(["check", f, "--limits", lim], capsys)
    assert code == 2
    assert err == (
        f"{lim}:2:1: the top level must be a mapping (got "
        "'band_hz,x,y,z 1,2.1e-07,2.1e-07,3e-07 1.25,2.1e-07,2.1e-0...')\n"
    )
