"""Large outputs are written as they are made: chunks equal the whole text."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eli_vib.files import write_output
from eli_vib.report.common import LazyList, json_chunks, to_json

FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64)
SCALARS = st.one_of(
    st.none(), st.booleans(), st.integers(-(2**53), 2**53), FLOATS, st.text(max_size=5)
)


def arrays(draw_floats=FLOATS):
    return st.builds(
        lambda xs, two: (
            np.reshape(np.array(xs, dtype=float), (-1, 2))
            if two and len(xs) % 2 == 0
            else np.array(xs, dtype=float)
        ),
        st.lists(draw_floats, max_size=9),
        st.booleans(),
    )


PAYLOADS = st.recursive(
    st.one_of(SCALARS, arrays(), arrays(st.floats(-1e300, 1e300))),
    lambda inner: st.one_of(
        st.lists(inner, max_size=6),
        st.dictionaries(st.text(max_size=4), inner, max_size=5),
        st.lists(inner, max_size=6).map(lambda xs: LazyList(len(xs), lambda: [xs])),
    ),
    max_leaves=30,
)


@settings(max_examples=100, deadline=None)
@given(st.dictionaries(st.text(max_size=4), PAYLOADS, max_size=6), st.integers(1, 4))
def test_json_chunks_are_to_json_byte_for_byte(payload, rows):
    # rows of 1-4 cut every array and list of the payload into several chunks
    assert "".join(json_chunks(payload, rows=rows)) == to_json(payload)


def test_a_lazy_list_is_made_a_chunk_at_a_time():
    made = []

    def chunks():
        for i in range(0, 10, 3):
            made.append(i)
            yield [
                {"case": j, "f": np.array([j, j + 0.5])}
                for j in range(i, min(i + 3, 10))
            ]

    payload = {"n": 10, "cases": LazyList(10, chunks), "end": []}
    pieces = json_chunks(payload)
    text = ""
    for piece in pieces:
        text += piece
        if '"case": 4' in text:
            break
    assert made == [0, 3]  # the last two chunks are not made yet
    text += "".join(pieces)
    assert text == to_json(payload)


def test_write_output_writes_chunks_as_they_come(tmp_path):
    out = tmp_path / "x.json"

    def chunks():
        yield '{\n  "a": 1'
        assert not out.exists()  # written to the temporary file, renamed at the end
        yield "\n}\n"

    write_output(chunks(), str(out))
    assert out.read_text() == '{\n  "a": 1\n}\n'


def test_a_failing_writer_leaves_the_earlier_output(tmp_path):
    out = tmp_path / "x.json"
    out.write_text(to_json({"eli_vib_version": "0", "a": 1}))
    before = out.read_bytes()

    def chunks():
        yield "{"
        raise RuntimeError("stopped")

    with pytest.raises(RuntimeError):
        write_output(chunks(), str(out))
    assert out.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["x.json"]  # no temporary left


def test_chunks_to_stdout(capsys):
    write_output(iter(["a", "b\n"]), None)
    assert capsys.readouterr().out == "ab\n"


CONFIGS = __import__("pathlib").Path(__file__).resolve().parent.parent / "configs"
ELI = CONFIGS / "eli-np-platform.yaml"


@pytest.fixture(scope="module")
def grid_run():
    from eli_vib.api import study

    return study(
        ELI,
        vary=["supports.symmetric.stiffness.z=-1e9:3e9:7"],  # 2 cases make none
        limits=CONFIGS / "limits-pass.yaml",  # verdict columns too
        on_invalid="skip",
        note=lambda _: None,
    )


def test_study_grid_json_and_csv_in_chunks_are_the_whole_text(grid_run, monkeypatch):
    from eli_vib.report import study as report

    monkeypatch.setattr(report, "CHUNK_CASES", 2)  # 7 cases: four chunks
    r, source = grid_run.result, grid_run.source
    whole = to_json(report.grid_payload(r, source))
    assert len(list(report.grid_json(r, source))) > 4
    assert "".join(report.grid_json(r, source)) == whole
    assert "".join(json_chunks(report.grid_payload(r, source), rows=3)) == whole
    pieces = list(report.grid_csv_chunks(r))
    assert len(pieces) == 4
    text = "".join(pieces)
    assert text == report.grid_csv(r)
    lines = text.splitlines()
    assert len(lines) == 1 + 7 and lines[0].endswith(",f6_hz,passed,worst_margin")
    assert sum(",,,,,," in line for line in lines) == 2  # no frequencies: invalid


def test_simulate_history_json_and_csv_in_chunks(monkeypatch):
    from eli_vib.api import simulate
    from eli_vib.report import simulate as report

    run = simulate(
        CONFIGS / "machine-on-mounts.yaml",
        initial=["Z=0.01"],
        duration_s=1.0,
        note=lambda _: None,
    )
    r, source = run.result, run.source
    monkeypatch.setattr(report, "CSV_ROWS", 7)
    whole = to_json(report.simulate_payload(r, source, history=True))
    assert (
        "".join(json_chunks(report.simulate_payload(r, source, history=True), rows=5))
        == whole
    )
    assert "".join(report.simulate_json(r, source, history=True)) == whole
    pieces = list(report.simulate_csv_chunks(r))
    assert len(pieces) == 1 + -(-len(r.response.time_s) // 7)  # header, then blocks
    rows = "".join(pieces).splitlines()
    assert len(rows) == 1 + len(r.response.time_s)
    # each cell is the number at ten significant digits, as csv rows were
    z = r.response.displacement.history[:, 2]
    col = rows[0].split(",").index("displacement_Z [m]")
    assert [row.split(",")[col] for row in rows[1:]] == [f"{v:.10g}" for v in z]
    assert [row.split(",")[0] for row in rows[1:]] == [
        f"{t:.10g}" for t in r.response.time_s
    ]
