"""Reading ground-acceleration records (PEER .AT2, CSV) and the spectrum options."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from eli_vib import STANDARD_GRAVITY, files
from eli_vib.config.records import (
    DEFAULT_DAMPING,
    DEFAULT_PERIODS,
    MAX_PERIODS,
    parse_damping,
    parse_periods,
    read_at2,
    read_csv_record,
    read_record,
)
from eli_vib.errors import InputError, UsageError

DATA = Path(__file__).resolve().parent / "data"
HOR = DATA / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
UP = DATA / "RSN6_IMPVALL.I_I-ELC-UP.AT2"
CHOPRA = DATA / "elcentro_chopra.csv"

HEADER = (
    "PEER NGA STRONG MOTION DATABASE RECORD\n"
    "Test, 1/1/2000, Station, 000\n"
    "ACCELERATION TIME SERIES IN UNITS OF G\n"
)


def error(path, **kwargs) -> str:
    with pytest.raises(InputError) as exc:
        read_record(path, **kwargs)
    assert len(exc.value.lines) == 1
    return exc.value.lines[0]


def write(tmp_path, name, text) -> str:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return str(p)


# --- the reference records ------------------------------------------------------


@pytest.mark.parametrize(
    ("path", "npts", "first", "last", "component"),
    [
        (HOR, 5372, [0.9984852e-03, 0.9991426e-03], -0.1790158e-03, "180"),
        (UP, 5378, [-0.8338791e-03, -0.8376303e-03], 0.5079951e-04, "UP"),
    ],
)
def test_at2_as_downloaded_from_peer(path, npts, first, last, component):
    r = read_record(path)
    assert r.npts == npts
    assert r.dt_s == 0.01
    assert r.source_units == "g"
    assert r.name == f"Imperial Valley-02, 5/19/1940, El Centro Array #9, {component}"
    # values are converted with the standard gravity and nothing else
    # (one multiplication: exact to the last bit of the product)
    np.testing.assert_array_equal(
        r.acceleration_m_s2[:2], np.array(first) * STANDARD_GRAVITY
    )
    assert r.acceleration_m_s2[-1] == last * STANDARD_GRAVITY
    assert r.time_s[-1] == pytest.approx((npts - 1) * 0.01, rel=1e-15)
    assert r.duration_s == pytest.approx((npts - 1) * 0.01, rel=1e-15)
    assert read_at2(path).npts == npts


def test_chopra_csv_in_g():
    r = read_record(CHOPRA)
    assert (r.npts, r.source_units, r.name) == (1560, "g", "elcentro_chopra")
    # dt from the span of the printed times, 31.18 s / 1559
    assert r.dt_s == pytest.approx(0.02, rel=1e-14)
    # Chopra's PGA, 0.319 g (-0.31882 g at 2.04 s)
    peak = int(np.argmax(np.abs(r.acceleration_m_s2)))
    assert r.acceleration_m_s2[peak] / STANDARD_GRAVITY == pytest.approx(-0.31882)
    assert r.time_s[peak] == pytest.approx(2.04, rel=1e-12)
    assert read_csv_record(CHOPRA, units="g").npts == 1560


def test_a_read_is_registered_for_the_output_guard():
    files.new_run()
    read_record(CHOPRA)
    with pytest.raises(UsageError, match="is an input file"):
        files.guard_output(str(CHOPRA), ())
    files.new_run()


def test_record_is_frozen():
    r = read_record(CHOPRA)
    with pytest.raises(AttributeError):
        r.dt_s = 1.0  # type: ignore[misc]


# --- AT2 variants and errors --------------------------------------------------------


def test_at2_legacy_header_fortran_quirks_and_cm_units(tmp_path):
    # older PEER layout of line 4, a D exponent, fields run together
    p = write(
        tmp_path,
        "old.at2",
        "PEER\nx\nACCELERATION TIME HISTORY IN UNITS OF CM/SEC/SEC\n"
        "    3    .0200    NPTS, DT\n  .1E+02-.2E+02 1.5D+01\n",
    )
    r = read_record(p)
    assert (r.npts, r.dt_s, r.source_units) == (3, 0.02, "cm/s2")
    np.testing.assert_allclose(r.acceleration_m_s2, [0.1, -0.2, 0.15], rtol=1e-15)


def test_at2_by_content_whatever_the_suffix(tmp_path):
    p = write(tmp_path, "rec.txt", HEADER + "NPTS= 2, DT= .01 SEC,\n 1 2\n")
    assert read_record(p).source_units == "g"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "1:1: empty record file"),
        ("PEER\nx\n", "2:1: a PEER .AT2 file has 4 header lines (got 2 lines)"),
        (
            HEADER + "5 0.01\n 1 2 3 4 5\n",
            "4:1: expected 'NPTS= n, DT= dt SEC' on the 4th header line of a PEER "
            ".AT2 file",
        ),
        (
            HEADER + "NPTS=      6, DT=   .0100 SEC,\n  .1E-01  .2E-01  .3E-01\n",
            "4:12: NPTS=6 but the file holds 3 values",
        ),
        (
            HEADER + "NPTS=  abc, DT=   .0100 SEC,\n  .1E-01\n",
            "4:8: NPTS must be a whole number (got 'abc')",
        ),
        (
            HEADER + "NPTS=      3, DT=   .0100 SEC,\n  .1E-01\n  .3E-01  x.4E-01\n",
            "6:11: not a number: 'x.4E-01'",
        ),
        (
            HEADER + "NPTS=      2, DT=   .0000 SEC,\n  .1E-01  .2E-01\n",
            "4:21: DT must be a number > 0 [s] (got '.0000')",
        ),
        (
            HEADER + "NPTS=      2, DT=   -.01 SEC,\n  .1E-01  .2E-01\n",
            "4:21: DT must be a number > 0 [s] (got '-.01')",
        ),
        (
            HEADER + "NPTS=      2, DT=   inf SEC,\n  .1E-01  .2E-01\n",
            "4:21: DT must be a number > 0 [s] (got 'inf')",
        ),
        (
            HEADER + "NPTS=      3, DT=   .0100 SEC,\n  .1E-01  NaN  .2E-01\n",
            "5:11: not a finite number: 'NaN'",
        ),
        (
            HEADER + "NPTS=      3, DT=   .0100 SEC,\n  .1E-01  .2E-01\n  -inf\n",
            "6:3: not a finite number: '-inf'",
        ),
        (
            HEADER + "NPTS=      1, DT=   .0100 SEC,\n  .1E-01\n",
            "4:12: a record needs at least 2 samples",
        ),
        (
            "PEER\nx\nVELOCITY TIME SERIES IN UNITS OF CM/S\n"
            "NPTS=      2, DT=   .0100 SEC,\n  1 2\n",
            "3:1: this is a velocity time series (.VT2), not an acceleration record",
        ),
        (
            "PEER\nx\nACCELERATION TIME SERIES\nNPTS=      2, DT=   .0100 SEC,\n 1 2\n",
            "3:1: no units on the 3rd header line (expected 'ACCELERATION TIME "
            "SERIES IN UNITS OF G'); give --units",
        ),
        (
            "PEER\nx\nACCELERATION TIME SERIES IN UNITS OF FT/S2\n"
            "NPTS=      2, DT=   .0100 SEC,\n  1 2\n",
            "3:38: unknown units 'FT/S2' (expected G, CM/S/S or M/S/S)",
        ),
        ("x\x00y", "1:2: binary file (NUL byte), not a record"),
    ],
)
def test_at2_errors(tmp_path, text, message):
    p = write(tmp_path, "bad.at2", text)
    assert error(p) == f"{p}:{message}"


def test_at2_units_option(tmp_path):
    p = write(
        tmp_path, "nounits.at2", "PEER\nx\nACCELERATION\nNPTS= 2, DT= .01 SEC,\n 1 2\n"
    )
    np.testing.assert_array_equal(
        read_record(p, units="g").acceleration_m_s2, [9.80665, 19.6133]
    )
    assert error(HOR, units="m/s2") == (
        f"{HOR}:3:38: the file says g but --units says m/s2; ambiguous, so "
        "refused (drop --units or fix the file)"
    )
    assert read_record(HOR, units="g").source_units == "g"


def test_missing_file_and_directory(tmp_path):
    assert error(tmp_path / "nope.at2") == f"{tmp_path / 'nope.at2'}: file not found"
    assert error(tmp_path) == f"{tmp_path}: is a directory, not a record file"


def test_invalid_utf8_is_positioned(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_bytes(b"time,acc\n0,\xff\n")
    assert error(p) == f"{p}:2:3: not valid UTF-8 (byte 0xff)"


# --- CSV ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("header", "units", "factor", "unit"),
    [
        ("time,acc", None, 1.0, "m/s2"),  # default m/s^2
        ("time,acc", "g", STANDARD_GRAVITY, "g"),
        ("time,acc", "m/s^2", 1.0, "m/s2"),
        ("time (s),acc (g)", None, STANDARD_GRAVITY, "g"),
        ("time [s],acc [m/s2]", None, 1.0, "m/s2"),
        ("t,acceleration_g", "g", STANDARD_GRAVITY, "g"),
        ("time,acc [m/s²]", "m/s2", 1.0, "m/s2"),
        ("time,acc (cm/s2)", None, 0.01, "cm/s2"),
        ("Time,ACC_GAL", None, 0.01, "cm/s2"),
    ],
)
def test_csv_units(tmp_path, header, units, factor, unit):
    p = write(tmp_path, "r.csv", f"{header}\n0,0.5\n0.01,-1.5\n")
    r = read_record(p, units=units)
    assert r.source_units == unit
    np.testing.assert_array_equal(r.acceleration_m_s2, np.array([0.5, -1.5]) * factor)


def test_csv_unit_conflict_is_refused(tmp_path):
    p = write(tmp_path, "r.csv", "time,acc (g)\n0,0\n0.01,1\n")
    assert error(p, units="m/s2") == (
        f"{p}:1:6: the file says g but --units says m/s2; ambiguous, so refused "
        "(drop --units or fix the file)"
    )


def test_bad_units_option():
    with pytest.raises(UsageError, match=r"^--units ft/s2: expected g or m/s2$"):
        read_record(CHOPRA, units="ft/s2")


def test_csv_comments_blank_lines_and_rounded_times(tmp_path):
    # times printed to 4 decimals stray from the 0.01 s grid by up to 1 % of
    # a step (UNIFORM_RTOL): still uniform
    p = write(
        tmp_path,
        "r.csv",
        "# logger export\n\ntime (s), acc [g]\n0.0000,0\n0.0101,0.1\n"
        "# a comment\n0.0199,0.2\n0.0300,0.1\n",
    )
    r = read_record(p)
    assert r.npts == 4 and r.dt_s == pytest.approx(0.01, rel=1e-12)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("\n  \n", "1:1: empty record file"),
        ("# only\n# comments\n", "1:1: no header row (expected time,acc)"),
        ("time,acc\n", "1:1: a record needs at least 2 samples (got 0)"),
        (
            "0,0\n0.01,1\n",
            "1:1: the first column must be the time in seconds, named 'time' or "
            "'time (s)', in a header row (got '0')",
        ),
        (
            "t (ms),acc\n0,0\n1,1\n",
            "1:1: the first column must be the time in seconds, named 'time' or "
            "'time (s)', in a header row (got 't (ms)')",
        ),
        (
            "time,vel\n0,0\n1,1\n",
            "1:6: the second column must be the acceleration, named 'acc', "
            "'acc (g)' or 'acc (m/s2)' (got 'vel')",
        ),
        (
            "time,acc (ft/s2)\n0,0\n1,1\n",
            "1:6: unknown unit 'ft/s2' in 'acc (ft/s2)' (expected g or m/s2)",
        ),
        (
            "time,ax,ay\n0,0,0\n",
            "1:1: expected a header of 2 columns, time and acceleration (got 3: "
            "time, ax, ay)",
        ),
        (
            "time,acc\n0,0\n0.01,1,3\n",
            "3:1: expected 2 values, time and acceleration (got 3)",
        ),
        ("time,acc\n0,0\n0.01,abc\n", "3:6: not a number: 'abc'"),
        ("time,acc\n0,0\n0.01, nan\n", "3:7: not a finite number: 'nan'"),
        ("time,acc\n0,0\ninf,1\n", "3:1: not a finite number: 'inf'"),
        (
            "time,acc\n0,0\n0.01,1\n0.01,2\n",
            "4:1: the time must increase (0.01 after 0.01)",
        ),
        (
            "time,acc\n0,0\n0.01,1\n0.02,2\n0.035,1\n0.045,0\n",
            "5:1: non-uniform time step (0.015 s before this sample, median 0.01 s); "
            "give --resample to interpolate onto a uniform grid",
        ),
    ],
)
def test_csv_errors(tmp_path, text, message):
    p = write(tmp_path, "bad.csv", text)
    assert error(p) == f"{p}:{message}"


def test_resample_only_where_asked(tmp_path):
    p = write(tmp_path, "r.csv", "time,acc\n0,0\n0.01,1\n0.02,2\n0.035,1\n0.045,0\n")
    # median step 0.01 s, linear interpolation, up to the last time (0.045 s)
    r = read_record(p, resample=True)
    assert r.dt_s == 0.01
    np.testing.assert_allclose(r.acceleration_m_s2, [0, 1, 2, 4 / 3, 0.5], rtol=1e-14)
    r = read_record(p, resample=0.005)
    assert r.npts == 10 and r.acceleration_m_s2[7] == pytest.approx(1.0, rel=1e-14)
    # a uniform file stays as it is with resample=True
    assert read_record(CHOPRA, resample=True).npts == 1560
    with pytest.raises(
        UsageError, match=r"^--resample -1.0: the time step must be > 0 \[s\]$"
    ):
        read_record(p, resample=-1.0)
    # a step below 1e-6 s is no record's (and 5e-324 gave "cannot convert
    # float infinity to integer"): refused with the bound
    for tiny in (1e-9, 5e-324):
        with pytest.raises(UsageError) as exc:
            read_record(p, resample=tiny)
        assert str(exc.value) == (
            f"--resample {tiny!r}: the time step must be from 1e-06 to 10 s"
        )
    long = write(tmp_path, "long.csv", "time,acc\n0,0\n5,1\n10,0\n")
    # 10 s at 1e-6 s is 1e7 + 1 steps (within 2e7); 100 s would be 1e8 + 1
    assert read_record(long, resample=1e-6).npts == 10_000_001
    longer = write(tmp_path, "longer.csv", "time,acc\n0,0\n5,1\n100,0\n")
    assert error(longer, resample=1e-6) == (
        f"{longer}:2:1: resampling at 1e-06 s gives 1e+08 samples "
        "(need 2 to 20,000,000)"
    )


def test_stdin_by_content(monkeypatch):
    import io
    import sys

    data = HEADER + "NPTS= 2, DT= .01 SEC,\n 1 2\n"
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(data.encode())))
    r = read_record("-")
    assert (r.npts, r.source_units) == (2, "g")


# --- options --------------------------------------------------------------------


def test_parse_periods():
    p = parse_periods("0.02:10:200")
    assert len(p) == 200 and p[0] == pytest.approx(0.02) and p[-1] == 10.0
    # log-spaced: a constant ratio between neighbours
    np.testing.assert_allclose(p[1:] / p[:-1], (10 / 0.02) ** (1 / 199), rtol=1e-12)
    assert parse_periods("0.5,1,2").tolist() == [0.5, 1.0, 2.0]
    assert parse_periods(" 2, 0.5,1,1 ").tolist() == [0.5, 1.0, 2.0]
    assert parse_periods("0,1").tolist() == [0.0, 1.0]
    assert len(parse_periods(DEFAULT_PERIODS)) == 200


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "--periods: empty (expected START:STOP:N or T1,T2,...)"),
        (
            "0.02:10",
            "--periods 0.02:10: expected START:STOP:N, e.g. 0.02:10:200 (N "
            "log-spaced periods from START to STOP seconds)",
        ),
        ("a,b", "--periods a,b: 'a' is not a number"),
        ("1,nan", "--periods 1,nan: 'nan' is not a finite number"),
        (
            "0:1:3",
            "--periods 0:1:3: log-spaced periods need START > 0 (list 0 "
            "explicitly, e.g. 0,0.1,1, for the rigid oscillator)",
        ),
        ("1:0.5:4", "--periods 1:0.5:4: STOP must be above START"),
        ("0.1:1:x", "--periods 0.1:1:x: N must be a whole number (got 'x')"),
        ("0.1:1:1", f"--periods 0.1:1:1: N must be from 2 to {MAX_PERIODS}"),
        ("0.1:1:5000", f"--periods 0.1:1:5000: N must be from 2 to {MAX_PERIODS}"),
        ("-1,2", "--periods -1,2: periods must be >= 0 [s]"),
    ],
)
def test_parse_periods_errors(text, message):
    with pytest.raises(UsageError) as exc:
        parse_periods(text)
    assert str(exc.value) == message


def test_parse_damping():
    assert parse_damping("0.05,0.02").tolist() == [0.02, 0.05]
    assert parse_damping("2%, 5 %").tolist() == [0.02, 0.05]
    assert parse_damping("0").tolist() == [0.0]
    assert parse_damping(DEFAULT_DAMPING).tolist() == [0.05]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "--damping: empty (expected ratios such as 0.02,0.05)"),
        (
            "5",
            "--damping 5: a damping ratio must be in [0, 1) (got 5; for 5 % write "
            "0.05 or 5%)",
        ),
        (
            "1",
            "--damping 1: a damping ratio must be in [0, 1) (got 1; for 1 % write "
            "0.01 or 1%)",
        ),
        ("-0.1", "--damping -0.1: a damping ratio must be in [0, 1) (got -0.1)"),
        ("x%", "--damping x%: 'x' is not a number"),
        (
            ",".join(f"0.0{i}" for i in range(1, 10)) + ",0.1,0.2",
            "--damping 0.01,0.02,0.03,0.04,0.05,0.06,0.07,0.08,0.09,0.1,0.2: at "
            "most 10 damping ratios",
        ),
    ],
)
def test_parse_damping_errors(text, message):
    with pytest.raises(UsageError) as exc:
        parse_damping(text)
    assert str(exc.value) == message
