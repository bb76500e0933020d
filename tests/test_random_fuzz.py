"""Property test: ``random`` survives hostile PSD files and ``random:`` sections.

Every generated input either runs (finite RMS >= 0 everywhere) or is refused
with an :class:`InputError` of positioned lines (``file:line:col: ...``) or a
one-line :class:`UsageError`; never another exception.
"""

from __future__ import annotations

import math
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from eli_vib.api import load
from eli_vib.api import random as random_run
from eli_vib.errors import InputError, UsageError

PLATFORM = """
name: fuzz
body: {mass: 500.0, radii_of_gyration: {x: 0.5, y: 0.6, z: 0.7}}
supports:
  symmetric: {a: 0.8, b: 0.6, h: 0.2, stiffness: {x: 1.0e5, y: 1.0e5, z: 3.0e5},
              damping: {x: 200, y: 200, z: 500}}
points:
  top: [0.1, 0.2, 0.3]
"""

CELLS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(min_value=1e-3, max_value=1e3).map(lambda v: f"{v:.6g}"),
    st.sampled_from(["", " ", "-1", "0", "1e-400", "1e400", "nan", "x", '"1"', "µ"]),
)
GOOD = st.lists(
    st.tuples(
        st.floats(min_value=0.1, max_value=500.0),
        st.floats(min_value=0.0, max_value=1.0),
    ),
    min_size=2,
    max_size=6,
    unique_by=lambda r: r[0],
).map(lambda rows: [[f"{f:.6g}", f"{s:.6g}"] for f, s in sorted(rows)])


@st.composite
def csv_rows(draw: st.DrawFn) -> list[list[str]]:
    """Mostly valid rows, then up to two cells (or a row's length) broken."""
    rows = draw(GOOD)
    for _ in range(draw(st.integers(0, 2))):
        i = draw(st.integers(0, len(rows) - 1))
        if draw(st.booleans()):
            j = draw(st.integers(0, 1))
            rows[i] = [*rows[i][:j], draw(CELLS), *rows[i][j + 1 :]]
        else:
            rows[i] = rows[i][: draw(st.integers(0, 1))] + draw(
                st.lists(CELLS, max_size=2)
            )
    return rows


ROWS = csv_rows()
HEADERS = st.sampled_from(
    ["f [Hz],psd [g2/Hz]"] * 4
    + ["f,psd", "f,psd [N2/Hz]", "f,psd [m/s2]", "", "# c\nf,s"]
)
UNITS = st.sampled_from([None, "g2/Hz", "(m/s2)2/Hz", "N2/Hz", "g", ""])
SETTINGS = settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


def _outcome(call: object, name: str) -> None:
    try:
        run = call()  # type: ignore[operator]
    except InputError as exc:
        assert exc.lines
        for line in exc.lines:
            assert line.startswith(name + ":"), line
            assert "\n" not in line
        return
    except UsageError as exc:
        assert "\n" not in str(exc)
        return
    rms = run.result.rms
    assert all(math.isfinite(v) and v >= 0 for v in rms)


@SETTINGS
@given(header=HEADERS, rows=ROWS, units=UNITS)
def test_hostile_psd_files(
    tmp_path: Path, header: str, rows: list, units: object
) -> None:
    psd = tmp_path / "psd.csv"
    psd.write_text(header + "\n" + "\n".join(",".join(r) for r in rows) + "\n")
    design = load(_platform(tmp_path))
    units_arg = [] if units is None else [units]
    _outcome(
        lambda: random_run(design, psd=[str(psd)], psd_units=units_arg, note=_quiet),
        str(psd),
    )


VALUES = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
    st.sampled_from(["-1", "0", "[]", "[[1, 2]]", "[[1, 2], [0.5, 3]]", "x", "null"]),
    st.sampled_from(["Z", "X", "q", "z", "{}", "[[1, -1], [2, 1]]", "g2/Hz", "N2/Hz"]),
)
KEYS = st.sampled_from(["axis", "force", "at", "psd", "table", "units", "file", "zz"])


@SETTINGS
@given(
    entries=st.lists(st.tuples(KEYS, VALUES), min_size=0, max_size=2),
    duration=st.sampled_from(["", "  duration: -1\n", "  duration: 10\n"]),
)
def test_hostile_sections(tmp_path: Path, entries: list, duration: str) -> None:
    base = {"axis": "Z", "psd": "{table: [[1, 1e-4], [50, 1e-4]], units: g2/Hz}"}
    for key, value in entries:
        if key in ("table", "units", "file"):
            base["psd"] = "{" + f"{key}: {value}" + "}"
        else:
            base[key] = value
    item = ", ".join(f"{k}: {v}" for k, v in base.items())
    plat = tmp_path / "p.yaml"
    plat.write_text(
        PLATFORM + "random:\n" + duration + f"  inputs:\n    - {{{item}}}\n"
    )
    _outcome(lambda: random_run(str(plat), note=_quiet), str(plat))


def _quiet(_: str) -> None:
    pass


def _platform(tmp_path: Path) -> str:
    path = tmp_path / "base.yaml"
    if not path.exists():
        path.write_text(PLATFORM)
    return str(path)
