"""The spectrum table laid out without rich is rich's own layout, character for character.

``report.spectrum.spectrum_table`` writes the table itself off a terminal (rich
costs a tenth of a second of ``eli-vib spectrum``); rich, drawing the same
parts, is the reference here: every text compared exactly, over dampings,
period counts, magnitudes, ``--all`` and names long enough to wrap.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

from eli_vib.analysis.spectrum import PeakPsa, SpectrumResult
from eli_vib.physics.sdof import Spectrum
from eli_vib.report import plain as layout
from eli_vib.report import spectrum as report


def result(n_damping: int, n_periods: int, seed: int, name: str) -> SpectrumResult:
    """A spectrum of made-up ordinates over many magnitudes (the layout only)."""
    rng = np.random.default_rng(seed)
    periods = np.geomspace(0.01, 50.0, n_periods)
    if seed % 2:
        periods[0] = 0.0  # the rigid oscillator's row
    damping = np.sort(
        rng.choice(
            [0.0, 0.005, 0.02, 0.05, 0.1, 0.125, 0.3, 0.95], n_damping, replace=False
        )
    )
    shape = (n_damping, n_periods)
    sd = 10.0 ** rng.uniform(-9, 2, shape)
    psa = 10.0 ** rng.uniform(-4, 6, shape)
    spec = Spectrum(
        periods_s=periods,
        damping=damping,
        sd_m=sd,
        psv_m_s=sd,
        psa_m_s2=psa,
        sv_m_s=sd,
        sa_m_s2=psa,
        pga_m_s2=float(rng.uniform(0.1, 30)),
        pgv_m_s=float(rng.uniform(0.01, 3)),
        pgd_m=float(rng.uniform(0.001, 1)),
    )
    peaks = [
        PeakPsa(float(z), float(periods[np.argmax(p)]), float(p.max()))
        for z, p in zip(damping, psa, strict=True)
    ]
    return SpectrumResult(name, 0.005, 4001, "g", spec, peaks)


NAMES = [
    "",
    "El Centro",
    "Imperial Valley-02, 5/19/1940, El Centro Array #9, 180",
    "a very long record name " * 6,
    "x" * 130,  # a word longer than the line: rich folds it (rich draws)
    "Düzce, 1999",  # not ASCII: rich draws
    "12:30:00 UTC :fire:",  # text printed as written: no emoji codes read
]


@pytest.mark.parametrize("n_damping", [1, 2, 3, 4, 8])
@pytest.mark.parametrize("all_rows", [False, True])
@pytest.mark.parametrize("name", NAMES)
def test_plain_layout_is_riches(n_damping, all_rows, name):
    seed = 7 * n_damping + len(name)
    res = result(n_damping, 1 + 37 * n_damping, seed, name)
    source = "records/" + ("deep/" * 5 if len(name) > 60 else "") + "r.AT2"
    title = res.name or "r"
    parts = report._parts(res, all_rows)
    expected = report._rich(title, source, parts, False)
    assert (
        report.spectrum_table(res, source, color=False, all_rows=all_rows) == expected
    )
    plain = layout.plain(title, source, parts, layout.PIPE_WIDTH)
    if plain is not None:
        assert plain == expected


def test_plain_is_taken_for_an_ordinary_record():
    # the point of it: the common case never falls back to rich
    res = result(3, 200, 1, "Imperial Valley-02, 5/19/1940, El Centro Array #9, 180")
    parts = report._parts(res, False)
    assert layout.plain(res.name, "r.AT2", parts, layout.PIPE_WIDTH) is not None
    for name in NAMES[4:6]:
        assert layout.plain(name, "r.AT2", parts, layout.PIPE_WIDTH) is None


def test_a_table_wider_than_the_line_is_left_to_rich():
    # ten dampings at eight-figure PSA: wider than 120 columns, rich shrinks it
    res = result(8, 40, 3, "wide")
    parts = report._parts(res, True)
    wide = next(p for p in parts if isinstance(p, layout.Table))
    assert layout.table_lines(wide, 60) is None
    assert layout.plain("wide", "r.AT2", parts, 60) is None


def test_rich_not_imported_off_a_terminal():
    # a fresh interpreter: the table of a pipe never imports rich
    import subprocess

    code = (
        "import sys\n"
        "from tests.test_spectrum_table import result\n"
        "from eli_vib.report.spectrum import spectrum_table\n"
        "spectrum_table(result(3, 200, 1, 'El Centro'), 'r.AT2', color=False)\n"
        "print('rich' in sys.modules)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "False"
