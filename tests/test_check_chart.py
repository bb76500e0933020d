"""The check chart (``check --plot``): its content read back from the figure.

The plotted numbers are compared with the JSON document the same run writes
(the bands, the modes' frequencies, the weighted values) and the VC curves
with the levels of /work/shared/reference/criteria.md (Gordon 1999), not
with the drawing code's own arithmetic.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import eli_vib
from eli_vib.report.figures import png_bytes

pytest.importorskip("matplotlib")

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
ELI = str(CONFIGS / "eli-np-platform.yaml")
PASS = str(CONFIGS / "limits-pass.yaml")
FAIL = str(CONFIGS / "limits-fail.yaml")

# criteria.md: VC-A ... VC-G [µm/s RMS], flat from 8 Hz up (VC-C ... G flat
# over the whole 1-80 Hz range).
VC_UM_S = {"VC-A": 50, "VC-B": 25, "VC-C": 12.5, "VC-D": 6.25, "VC-E": 3.12,
           "VC-F": 1.56, "VC-G": 0.78}  # fmt: skip

# The chart plots the JSON's numbers times 1e6 (m/s -> µm/s): one rounding.
RTOL = 1e-12


def quiet(_line: str) -> None:
    """Swallow warnings."""


@pytest.fixture(scope="module")
def passing():
    run = eli_vib.check(ELI, limits=PASS, note=quiet)
    return run, json.loads(run.to_json()), run.figure(0)


def lines_by_label(ax) -> dict[str, object]:
    return {line.get_label(): line for line in ax.get_lines()}


def test_ground_panel_plots_the_json_bands(passing):
    _, doc, fig = passing
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    assert ax.get_ylabel() == "velocity [µm/s RMS]"
    assert "[Hz]" in ax.get_xlabel()
    lines = lines_by_label(ax)
    for c in doc["checks"]:
        if c["kind"] != "ground":
            continue
        axis = c["name"].split()[2]
        bands = c["bands"]
        f = np.array([b["centre_hz"] for b in bands])
        resp = lines[f"response {axis}"].get_xydata()
        np.testing.assert_allclose(resp[:, 0], f, rtol=RTOL)
        np.testing.assert_allclose(
            resp[:, 1], [1e6 * b["response"] for b in bands], rtol=RTOL
        )
        floor = lines[f"floor {axis}"].get_xydata()
        np.testing.assert_allclose(
            floor[:, 1], [1e6 * b["floor"] for b in bands], rtol=RTOL
        )
        # the governing band: the argmax of the ratio, the check's value
        gov = lines[f"governing {axis}"].get_xydata()[0]
        j = int(np.argmax([b["ratio"] for b in bands]))
        assert gov[0] == pytest.approx(f[j], rel=RTOL)
        assert gov[1] == pytest.approx(1e6 * c["value"], rel=RTOL)
    worst = max(
        (c for c in doc["checks"] if c["kind"] == "ground"),
        key=lambda c: c["value"] / c["limit"],
    )
    title = ax.get_title()
    assert "laser_head vs VC-C" in title and "governing band" in title
    assert f"{1e6 * worst['value']:.4g} of 12.5 µm/s" in title


def test_vc_curves_are_criteria_md_levels(passing):
    _, _, fig = passing
    lines = lines_by_label(fig.axes[0])
    for name, level in VC_UM_S.items():
        xy = lines[name].get_xydata()
        above = xy[:, 0] >= 8.0
        assert above.sum() >= 10  # 8 ... 80 Hz bands
        np.testing.assert_allclose(xy[above, 1], level, rtol=1e-12)
    # VC-A below 8 Hz: constant acceleration, 50 * 8 / f between 4 and 8 Hz
    a = lines["VC-A"].get_xydata()
    mid = (a[:, 0] >= 4) & (a[:, 0] < 8)
    np.testing.assert_allclose(a[mid, 1], 50 * 8 / a[mid, 0], rtol=1e-12)
    # the limit's own curve is the thick one
    assert lines["VC-C"].get_linewidth() > lines["VC-D"].get_linewidth()


def test_human_panel_bars_are_the_json_axes(passing):
    _, doc, fig = passing
    human = next(c for c in doc["checks"] if c["kind"] == "human")
    ax = fig.axes[1]
    heights = [p.get_height() for p in ax.patches]
    assert heights == pytest.approx([a["a_w"] for a in human["axes"]], rel=RTOL)
    limit = [ln for ln in ax.get_lines() if ln.get_label().startswith("limit")]
    assert limit[0].get_ydata()[0] == pytest.approx(human["limit"], rel=RTOL)
    assert "m/s²" in ax.get_ylabel()


def test_frequency_panel_places_the_modes_and_zones(passing):
    _, doc, fig = passing
    ax = fig.axes[2]
    freq = [c["value"] for c in doc["checks"] if c["kind"] == "frequency"]
    by_mode = sorted(
        (int(c["name"].split()[2]), c["value"])
        for c in doc["checks"]
        if c["kind"] == "frequency"
    )
    assert len(freq) == 6
    modes = lines_by_label(ax)["modes"].get_xydata()
    np.testing.assert_allclose(modes[:, 0], [f for _, f in by_mode], rtol=RTOL)
    np.testing.assert_allclose(modes[:, 1], [m for m, _ in by_mode])
    # shaded zones: the allowed band 0.8-3 Hz and the avoid zones of
    # limits-pass.yaml: 24.5 Hz +-20 %, 50 Hz +-10 %
    edges = sorted(
        (round(p.get_x(), 9), round(p.get_x() + p.get_width(), 9)) for p in ax.patches
    )
    assert edges == [(0.8, 3.0), (19.6, 29.4), (45.0, 55.0)]
    assert ax.get_xlabel() == "frequency [Hz]"


def test_failing_chart_marks_the_fail(tmp_path):
    run = eli_vib.check(ELI, limits=FAIL, note=quiet)
    fig = run.figure()
    title = fig.axes[0].get_title()
    assert title.splitlines()[1].startswith("FAIL: governing band 1.25 Hz y")
    assert fig.axes[0].title.get_color() == "red"
    # frequency panel: mode 3 (Z, 1.602 Hz) fails its own min 2 Hz and the
    # 1.5 Hz +-10 % avoid zone: drawn red; mode 1 passes: green
    ax = fig.axes[1]
    dots = [ln for ln in ax.get_lines() if ln.get_marker() == "o"]
    colours = {int(ln.get_ydata()[0]): ln.get_color() for ln in dots}
    assert colours[3] == "tab:red" and colours[1] == "tab:green"


def test_plot_paths_and_files(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("body: {mass: -1}\n")
    table = tmp_path / "tall-table.yaml"
    table.write_text((CONFIGS / "tall-table.yaml").read_text())
    eli = tmp_path / "eli-np-platform.yaml"  # with limits-fail's limits
    eli.write_text(Path(ELI).read_text() + Path(FAIL).read_text())
    run = eli_vib.check([str(eli), str(bad), str(table)], note=quiet)
    out = tmp_path / "chk.png"
    expected = [str(tmp_path / "chk-eli-np-platform.png"),
                str(tmp_path / "chk-tall-table.png")]  # fmt: skip
    assert run.plot_paths(out) == expected
    assert run.plot(out) == expected
    assert all(Path(p).stat().st_size > 1000 for p in expected)
    assert not (tmp_path / "chk-bad.png").exists()  # bad input: no picture
    # reproducible: the same bytes again (PNG: no date in it)
    assert png_bytes(run.figure(2)) == Path(expected[1]).read_bytes()
    with pytest.raises(ValueError, match=r"\.png or \.svg"):
        run.plot_paths(tmp_path / "chk.pdf")
    one = eli_vib.check(ELI, limits=PASS, note=quiet)
    assert one.plot_paths(tmp_path / "x.png") == [str(tmp_path / "x.png")]


def test_nothing_to_draw_writes_a_picture_saying_so(tmp_path):
    path = tmp_path / "p.yaml"
    text = (CONFIGS / "tall-table.yaml").read_text().split("limits:")[0]
    path.write_text(text + "limits:\n  static: {no_tension: true}\n")
    run = eli_vib.check(str(path), note=quiet)
    assert run.figure() is None
    written = run.plot(tmp_path / "p.svg")
    assert "no limits to draw" in Path(written[0]).read_text()


def test_check_without_plot_imports_no_matplotlib():
    code = (
        "import sys, eli_vib\n"
        f"eli_vib.check({ELI!r}, limits={PASS!r}, note=lambda s: None)\n"
        "bad = [m for m in sys.modules if m.startswith('matplotlib')"
        " or m == 'eli_vib.report.charts_check']\n"
        "print(bad)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "[]"


def test_unbounded_bands_are_marked(tmp_path):
    # tall-table.yaml without damping, made stable (kz 8e4 N/m): its
    # undamped resonances inside bands make those bands unbounded ("inf").
    text = (CONFIGS / "tall-table.yaml").read_text().split("limits:")[0]
    path = tmp_path / "undamped.yaml"
    path.write_text(
        text.replace("z: 2.66e4", "z: 8e4")
        + "points:\n  top: [0.1, 0.1, 0.5]\nlimits:\n  response:\n"
        "    - point: top\n      ground: {curve: VC-C}\n      criterion: NIST-A\n"
    )
    run = eli_vib.check(str(path), note=quiet)
    doc = json.loads(run.to_json())
    inf_bands = sorted(
        {b["centre_hz"] for c in doc["checks"] if "bands" in c
         for b in c["bands"] if b["response"] == "inf"}
    )  # fmt: skip
    assert inf_bands  # the case is what it claims
    ax = run.figure().axes[0]
    marks = sorted(
        ln.get_xdata()[0] for ln in ax.get_lines() if ln.get_label() == "_unbounded"
    )
    assert marks == pytest.approx(inf_bands, rel=RTOL)
    assert "unbounded (undamped resonance)" in ax.get_title()
