"""Long records and tables (issue 15): read by numpy's parsers, bounded, errors positioned."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eli_vib import STANDARD_GRAVITY, files
from eli_vib.config import records, tables
from eli_vib.config.records import read_record
from eli_vib.errors import InputError

AT2_HEADER = (
    "PEER NGA STRONG MOTION DATABASE RECORD\n"
    "Test, 1/1/2000, Station, 000\n"
    "ACCELERATION TIME SERIES IN UNITS OF G\n"
)


def error(path, **kwargs) -> str:
    with pytest.raises(InputError) as exc:
        read_record(path, **kwargs)
    assert len(exc.value.lines) == 1
    return exc.value.lines[0]


def long_csv(tmp_path, n=200_000, dt=0.005):
    """1,000 s at 200 Hz: 4.2 MB, twice the 2 MiB limit of a YAML file."""
    t = np.arange(n) * dt
    a = np.round(0.3 * np.sin(2 * np.pi * 1.3 * t), 6)
    p = tmp_path / "long.csv"
    p.write_text(
        "time,acc (g)\n"
        + "".join(f"{x:.3f},{y:.6f}\n" for x, y in zip(t, a, strict=True))
    )
    return p, a


def _no_slow_path(*args):
    raise AssertionError("the line-by-line reading was used")


def test_a_200000_sample_csv_is_read(tmp_path, monkeypatch):
    # Issue 15: refused as "over the 2097152 byte limit" meant for YAML.
    p, a = long_csv(tmp_path)
    monkeypatch.setattr(records, "csv_rows", _no_slow_path)  # numpy reads it
    assert p.stat().st_size > files.MAX_FILE_BYTES
    r = read_record(p)
    assert r.npts == 200_000
    assert r.dt_s == pytest.approx(0.005, rel=1e-12)  # (t_last - t_0) / (n - 1)
    # the values as printed, times g: the same product either way
    np.testing.assert_array_equal(r.acceleration_m_s2, a * STANDARD_GRAVITY)


def test_a_200000_value_at2_is_read(tmp_path, monkeypatch):
    monkeypatch.setattr(records, "_values", _no_slow_path)  # numpy reads it
    n = 200_000
    v = np.round(np.sin(np.arange(n) * 0.01), 7)
    body = "\n".join(
        "".join(f"{x:15.7E}" for x in v[i : i + 5]) for i in range(0, n, 5)
    )
    p = tmp_path / "long.AT2"
    p.write_text(AT2_HEADER + f"NPTS= {n}, DT= .0050 SEC\n" + body + "\n")
    assert p.stat().st_size > files.MAX_FILE_BYTES
    r = read_record(p)
    assert r.npts == n and r.dt_s == 0.005
    np.testing.assert_array_equal(r.acceleration_m_s2, v * STANDARD_GRAVITY)


def test_a_bad_cell_deep_in_a_long_csv_is_positioned(tmp_path):
    p, _ = long_csv(tmp_path)
    lines = p.read_text().splitlines(keepends=True)
    lines[150_001] = "750.000,0.1x\n"  # sample 150,000 is on line 150,002
    p.write_text("".join(lines))
    assert error(p) == f"{p}:150002:9: not a number: '0.1x'"


def test_the_limit_names_the_samples(tmp_path, monkeypatch):
    p, _ = long_csv(tmp_path, n=1000)
    monkeypatch.setattr(tables, "MAX_TABLE_BYTES", 1000)
    size = p.stat().st_size
    assert error(p) == (
        f"{p}: file is {size:,} bytes, over the 1,000 byte limit of a record "
        "(at most 20,000,000 samples)"
    )


def test_the_sample_limit_of_an_at2(tmp_path):
    p = tmp_path / "r.AT2"
    p.write_text(AT2_HEADER + "NPTS= 20000001, DT= .0050 SEC\n 0.1 0.2\n")
    assert error(p) == (
        f"{p}:4:7: NPTS = 2e+07 is more than the 20,000,000 samples a record may have"
    )


@pytest.mark.parametrize(
    ("text", "message"),
    [
        # a huge DT made nan spectra and "-1 m at t=0" peaks (issue 15)
        (
            AT2_HEADER + "NPTS= 3, DT= 1e200 SEC\n 0.1 0.2 0.1\n",
            "4:14: a time step of 1e+200 s is outside 1e-06 to 10 s, the range of a "
            "ground record",
        ),
        (
            AT2_HEADER + "NPTS= 3, DT= 1e-9 SEC\n 0.1 0.2 0.1\n",
            "4:14: a time step of 1e-09 s is outside 1e-06 to 10 s, the range of a "
            "ground record",
        ),
        (
            AT2_HEADER + "NPTS= 3, DT= .01 SEC\n 0.1 1e300 0.1\n",
            "5:6: an acceleration of 9.81e+300 m/s^2 ('1e300') is more than the "
            "1e+06 m/s^2 a ground record may have (a wrong unit?)",
        ),
    ],
)
def test_record_bounds_at2(tmp_path, text, message):
    p = tmp_path / "r.AT2"
    p.write_text(text)
    assert error(p) == f"{p}:{message}"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "time,acc\n0,0\n1e200,1\n2e200,0\n",
            "2:1: a time step of 1e+200 s is outside 1e-06 to 10 s, the range of a "
            "ground record",
        ),
        (
            "time,acc\n0,0\n0.01,-1e300\n0.02,0\n",
            "3:6: an acceleration of 1e+300 m/s^2 ('-1e300') is more than the "
            "1e+06 m/s^2 a ground record may have (a wrong unit?)",
        ),
    ],
)
def test_record_bounds_csv(tmp_path, text, message):
    p = tmp_path / "r.csv"
    p.write_text(text)
    assert error(p) == f"{p}:{message}"


def slow(monkeypatch):
    """Make the readers take the line-by-line path (the reference)."""
    monkeypatch.setattr(records, "numeric_table", lambda *a: None)
    monkeypatch.setattr(records, "_fast_numbers", lambda body: None)


NUMBER = st.one_of(
    st.floats(-1e3, 1e3, allow_nan=False).map(repr),
    st.floats(-1e3, 1e3, allow_nan=False).map(lambda x: f"{x:.6E}"),
    st.integers(-1000, 1000).map(str),
    st.sampled_from(["nan", "inf", "-inf", "1e400", "x", "1_0", "0x10", '"1"']),
    st.sampled_from(["1.0D-03", ".5E-2", "1.234-105", " 2 ", "+.5", "1e5.3"]),
)


@settings(max_examples=150, deadline=None)
@given(
    cells=st.lists(st.tuples(NUMBER, NUMBER), min_size=1, max_size=6),
    sep=st.sampled_from(["\n", "\r\n"]),
    blank=st.booleans(),
)
def test_the_fast_csv_path_agrees_with_the_slow_one(
    tmp_path_factory, cells, sep, blank
):
    # Whatever the cells, numpy's reading and the line-by-line one give the
    # same record or the same message (the fast one never accepts more).
    p = tmp_path_factory.mktemp("c") / "r.csv"
    rows = [f"{t},{a}" for t, a in cells]
    if blank:
        rows.insert(1, "")
    p.write_text(sep.join(["time,acc", *rows]) + sep)
    fast = _outcome(p)
    with pytest.MonkeyPatch.context() as mp:
        slow(mp)
        assert _outcome(p) == fast


@settings(max_examples=150, deadline=None)
@given(
    values=st.lists(NUMBER, min_size=2, max_size=12),
    per_line=st.integers(1, 5),
)
def test_the_fast_at2_path_agrees_with_the_slow_one(tmp_path_factory, values, per_line):
    p = tmp_path_factory.mktemp("a") / "r.AT2"
    body = "\n".join(
        " ".join(values[i : i + per_line]) for i in range(0, len(values), per_line)
    )
    p.write_text(AT2_HEADER + f"NPTS= {len(values)}, DT= .01 SEC\n{body}\n")
    fast = _outcome(p)
    with pytest.MonkeyPatch.context() as mp:
        slow(mp)
        assert _outcome(p) == fast


def _outcome(p):
    try:
        r = read_record(p)
    except InputError as exc:
        return tuple(exc.lines)
    return (r.dt_s, r.acceleration_m_s2.tolist())


def test_a_long_spectrum_table_is_read(tmp_path, monkeypatch):
    # 200,000 rows (the old limit was 100,000 rows and 2 MiB)
    from eli_vib.config import seismic

    n = 200_000
    periods = np.round(np.linspace(0.01, 10, n), 8)
    assert np.all(np.diff(periods) > 0)
    p = tmp_path / "sa.csv"
    p.write_text(
        "period,sa (m/s2)\n" + "".join(f"{t:.8f},{0.5 + t:.8f}\n" for t in periods)
    )
    monkeypatch.setattr(seismic, "csv_rows", _no_slow_path)  # numpy reads it
    table = seismic.read_spectrum_table(p)
    np.testing.assert_array_equal(table.periods_s, periods)


@settings(max_examples=100, deadline=None)
@given(cells=st.lists(st.tuples(NUMBER, NUMBER), min_size=0, max_size=5))
def test_the_fast_table_path_agrees_with_the_slow_one(tmp_path_factory, cells):
    from eli_vib.config import seismic

    p = tmp_path_factory.mktemp("s") / "sa.csv"
    p.write_text("period,sa (g)\n" + "".join(f"{t},{a}\n" for t, a in cells))

    def outcome():
        try:
            t = seismic.read_spectrum_table(p)
        except InputError as exc:
            return tuple(exc.lines)
        return (t.periods_s.tolist(), t.sa_m_s2.tolist())

    fast = outcome()
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(seismic, "numeric_table", lambda *a: None)
        assert outcome() == fast
