"""The modal table laid out without rich is rich's own layout, character for character.

``report.modal.modal_table`` writes the report itself off a terminal (rich
costs about 50 ms of a cached ``eli-vib modal``); rich, drawing the same parts,
is the reference: every text compared exactly, for each config, the built-in
example and generated platforms (odd names, 1..12 supports, long point names,
any ``COLUMNS``).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import make_system
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from eli_vib import api
from eli_vib.analysis.modal import analyse
from eli_vib.design import SymmetricLayout
from eli_vib.report import modal as report
from eli_vib.report import plain as layout

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = sorted(
    p
    for p in (ROOT / "configs").glob("*.yaml")
    if "limits" not in p.name and "catalog" not in p.name
)


def rich_text(result, source: str, all_rows: bool = False, matrices=False) -> str:
    """The report as rich draws it off a terminal (the reference)."""
    title = result.system.name or Path(source).stem
    parts = report._parts(result, all_rows)
    return report._rich(result, title, source, parts, matrices, False)


def plain_text(result, source: str, all_rows: bool = False) -> str | None:
    title = result.system.name or Path(source).stem
    return layout.plain(title, source, report._parts(result, all_rows), 120)


def test_the_characters_taken_as_one_cell_are_one_cell_for_rich():
    from rich.cells import cell_len

    for ch in "²µ·ω—":
        assert layout.wrapped(ch, 10) == [ch]  # accepted by the plain layout
        assert cell_len(ch) == 1, ch
    for ch in "漢😀\t\x1b":  # two cells, or changed by rich: left to rich
        assert layout.wrapped(ch, 10) is None


@pytest.fixture(params=[*CONFIGS, "example"], ids=lambda p: getattr(p, "name", p))
def run(request, tmp_path):
    if request.param == "example":
        from eli_vib.cli import main

        path = tmp_path / "example.yaml"
        with open(path, "w") as f:
            old, sys.stdout = sys.stdout, f
            try:
                assert main(["example"]) == 0
            finally:
                sys.stdout = old
        return api.modal(str(path)), str(path)
    # the tall table warns of its sag and spacing: not what is tested here
    return api.modal(str(request.param), note=lambda _: None), str(request.param)


@pytest.mark.parametrize("all_rows", [False, True])
def test_every_config_and_the_example_take_the_plain_path(run, all_rows):
    r, source = run
    expected = rich_text(r.result, source, all_rows)
    plain = plain_text(r.result, source, all_rows)
    if r.result.stability is not None and not r.result.stability.stable:
        # an unstable platform's "unstable" widens its table past 120
        # columns: rich lays it out (and says so by the None)
        assert plain is None
    else:
        assert plain is not None  # the point of it: no fallback for ordinary files
        assert plain == expected
    assert (
        report.modal_table(r.result, source, color=False, all_rows=all_rows) == expected
    )


def test_the_matrices_and_a_terminal_are_drawn_by_rich(run):
    r, source = run
    with_m = report.modal_table(r.result, source, color=False, matrices=True)
    assert with_m.startswith(rich_text(r.result, source))
    assert "Mass matrix M" in with_m
    tty = report.modal_table(r.result, source, color=True)
    assert "\x1b[" in tty  # rich's colour codes: rich drew it


ONE_CELL = [*(chr(c) for c in range(32, 127)), *"²µ·ω—"]
PLAIN_NAME = st.lists(st.sampled_from(ONE_CELL), max_size=30).map("".join)
NAME = st.one_of(
    PLAIN_NAME,
    st.lists(
        st.sampled_from([*ONE_CELL, *"éü漢😀\t\n", "  ", ":fire:", "[b]"]),
        max_size=30,
    ).map("".join),
)
"""Names of printable ASCII and the one-cell symbols (laid out here), or also
of wide and control characters, runs of spaces, emoji codes and markup."""
LONG = st.text("abcdefgh_-", min_size=20, max_size=70)
"""A long point name: at 50 or so characters the support table outgrows 120."""


@st.composite
def platforms(draw):
    """A platform of 1..12 supports (or the symmetric layout) with odd names."""
    symmetric = draw(st.booleans())
    n = 4 if symmetric else draw(st.integers(1, 12))
    mass = 10.0 ** draw(st.floats(0, 7))
    radii = np.array(draw(st.lists(st.floats(0.1, 10), min_size=3, max_size=3)))
    if symmetric:
        a, b, h = (draw(st.floats(0.1, 40)) for _ in range(3))
        pos = np.array([[a, b, -h], [-a, b, -h], [-a, -b, -h], [a, -b, -h]])
        k = np.array([10.0 ** draw(st.floats(3, 10)) for _ in range(3)])
        ks = np.tile(k, (4, 1))
    else:
        digits = draw(st.integers(0, 6))  # "1.5" to "-12.345678" in the table
        pos = np.round(
            [[draw(st.floats(-50, 50)) for _ in range(3)] for _ in range(n)], digits
        )
        ks = 10.0 ** np.array(
            [[draw(st.floats(3, 10)) for _ in range(3)] for _ in range(n)]
        )
    system = make_system(mass, np.diag(mass * radii**2), pos, ks)
    # one kind of names per platform: else twelve plain names would be rare
    pool = draw(st.sampled_from([PLAIN_NAME, NAME, st.one_of(PLAIN_NAME, LONG)]))
    names = tuple(draw(pool) for _ in range(len(pos)))
    return system.__class__(
        **{
            **system.__dict__,
            "support_names": names,
            "name": draw(st.one_of(st.none(), NAME)),
            "symmetric": SymmetricLayout(a, b, h, k, np.zeros(3))
            if symmetric
            else None,
        }
    )


@settings(
    max_examples=120,
    deadline=None,  # an analysis and two layouts each: timing is not the point
    suppress_health_check=[HealthCheck.too_slow],
)
@given(
    system=platforms(),
    columns=st.integers(40, 200),
    source=st.sampled_from(
        ["p.yaml", "a b/p.yaml", "deep/" * 12 + "p.yaml", "x" * 130 + ".yaml"]
    ),
    all_rows=st.booleans(),
)
def test_generated_platforms_are_laid_out_as_rich_does(
    system, columns, source, all_rows
):
    result = analyse(system)
    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = str(columns)  # off a terminal the width stays 120
    try:
        expected = rich_text(result, source, all_rows)
        plain = plain_text(result, source, all_rows)
        table = report.modal_table(result, source, color=False, all_rows=all_rows)
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    event("plain" if plain is not None else "left to rich")
    assert table == expected
    if plain is not None:
        assert plain == expected


def test_a_long_support_list_and_its_summary_row():
    # 25 supports: the "... 5 more" row, and --all
    n = 25
    pos = np.column_stack(
        [np.linspace(-5, 5, n), np.linspace(-2, 2, n) ** 3, np.full(n, -1.0)]
    )
    system = make_system(1e4, np.diag([1e4, 2e4, 3e4]), pos, [1e6, 1e6, 1e7])
    result = analyse(system)
    for all_rows in (False, True):
        plain = plain_text(result, "p.yaml", all_rows)
        assert plain is not None
        assert plain == rich_text(result, "p.yaml", all_rows)
    assert "... 5 more" in plain_text(result, "p.yaml")


def test_rich_not_imported_for_a_pipe():
    # a fresh interpreter: the modal table of a pipe never imports rich
    code = (
        "import sys\n"
        "from eli_vib import api\n"
        f"api.modal({str(CONFIGS[0])!r}).to_table(color=False)\n"
        "print('rich' in sys.modules)\n"
        f"api.modal({str(CONFIGS[0])!r}).to_table(color=True)\n"
        "print('rich' in sys.modules, 'rich._emoji_codes' in sys.modules)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    # a terminal: rich draws, printing text as written (no emoji table)
    assert out.stdout.split() == ["False", "True", "False"]


@pytest.mark.parametrize("justify", ["left", "right"])
@pytest.mark.parametrize("cell", ["x ", " x", "a  b", "", "ω²"])
def test_white_space_in_a_cell(justify, cell):
    # rich strips the right end of a right-justified cell: left to rich
    from eli_vib.report.common import render

    t = layout.Table(
        "T", [("h", justify, False), ("k", "right", False)], [[cell, "yy"]]
    )
    expected = render(lambda c: layout.draw(c, "n", "s", [t]), color=False)
    plain = layout.plain("n", "s", [t], 120)
    if cell != cell.strip():
        assert plain is None
    else:
        assert plain == expected
