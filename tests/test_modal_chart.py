"""The mode-shape and model pictures (``modal --plot``), read back from their data.

Every reference is independent of the chart module: the body's points come
from the design, the kinematics ``u = X + phi x r`` from ``np.cross`` on the
mode shapes of the JSON that the same run writes, the scale rule from the
issue (largest displacement = 15 % of the body's largest dimension), the
support axes from the file's own words ("tilted 30 deg about y, leaning
inwards").
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import eli_vib
from eli_vib.report import charts_modal

ROOT = Path(__file__).resolve().parent.parent
ELI = ROOT / "configs" / "eli-np-platform.yaml"
TALL = ROOT / "configs" / "tall-table.yaml"
MOUNTS = ROOT / "configs" / "machine-on-mounts.yaml"

SCALE = 0.15
"""The issue's rule: a mode's largest displacement is 15 % of the body's size."""

EXACT = 1e-9
"""Relative tolerance of coordinates read back from the figure: they are the
float64 values plotted (matplotlib keeps them), so only round-off of the
scaling and of the cross product differs."""


def quiet(_line: str) -> None:
    """A ``note`` that drops the warnings (the tall table's are expected)."""


@pytest.fixture(scope="module")
def eli():
    """The symmetric ELI-NP platform: its run, mode figure and JSON."""
    run = eli_vib.modal(ELI, note=quiet)
    return run, run.figure(), json.loads(run.to_json())


def line(ax, label: str) -> np.ndarray:
    """The (x, y) data of the one line labelled ``label`` in ``ax``."""
    found = [ln for ln in ax.lines if ln.get_label() == label]
    assert len(found) == 1, [ln.get_label() for ln in ax.lines]
    return np.asarray(found[0].get_xydata(), dtype=float)


def body(run) -> tuple[np.ndarray, float]:
    """Supports, named points and CM from the design, and the largest dimension."""
    sysm = run.design.system
    xyz = np.vstack([sysm.positions, *sysm.points.values(), np.zeros(3)])
    return xyz, float(np.max(xyz.max(axis=0) - xyz.min(axis=0)))


def mode_by_label(payload, label: str) -> int:
    found = [m["index"] - 1 for m in payload["modes"] if m["label"] == label]
    assert len(found) == 1
    return found[0]


def expected_motion(mode: dict, xyz: np.ndarray, size: float) -> np.ndarray:
    """Drawn displacement of every point from the JSON shape: X + phi x r, scaled."""
    s = mode["shape"]
    u = np.array([s["X"], s["Y"], s["Z"]]) + np.cross(
        [s["phi_x"], s["phi_y"], s["phi_z"]], xyz
    )
    return u * (SCALE * size / np.max(np.linalg.norm(u, axis=1)))


def moved_points(top, front) -> np.ndarray:
    """The drawn 3-D positions of supports, points and CM: x, y on top, z in front."""
    return np.vstack(
        [
            np.column_stack(
                [line(top, k)[:, 0], line(top, k)[:, 1], line(front, k)[:, 1]]
            )
            for k in ("supports", "points", "CM")
            if any(ln.get_label() == k for ln in top.lines)
        ]
    )


def test_a_bounce_shifts_every_front_view_vertex_by_the_same_height(eli):
    run, fig, payload = eli
    j = mode_by_label(payload, "Z")
    assert payload["modes"][j]["energy"]["Z"] == 1.0  # a pure bounce
    xyz, size = body(run)
    front = fig.axes[3 * j + 1]
    rest, moved = line(front, "at rest"), line(front, "displaced")
    assert rest.shape == moved.shape and len(rest) >= 4  # a closed polygon
    np.testing.assert_allclose(moved[:, 0], rest[:, 0], rtol=0, atol=EXACT * size)
    # the lead DOF moves positively: up by 15 % of the size, at every vertex
    np.testing.assert_allclose(moved[:, 1] - rest[:, 1], SCALE * size, rtol=EXACT)
    # the outline at rest is the hull of the body's points in x-z: its
    # vertices are body points, and no body point lies outside it
    pts = xyz[:, [0, 2]]
    assert all(np.min(np.linalg.norm(pts - v, axis=1)) < EXACT * size for v in rest)
    edges = np.diff(rest, axis=0)
    cross = edges[:, None, 0] * (pts[None, :, 1] - rest[:-1, None, 1]) - edges[
        :, None, 1
    ] * (pts[None, :, 0] - rest[:-1, None, 0])
    assert np.all(cross >= -EXACT * size**2)  # counter-clockwise: all on the left


def test_a_yaw_moves_top_view_points_perpendicular_to_their_radius(eli):
    run, fig, payload = eli
    j = mode_by_label(payload, "phi_z")
    xyz, size = body(run)
    top = fig.axes[3 * j]
    sup = line(top, "supports")
    r = run.design.system.positions[:, :2]
    d = sup - r
    # perpendicular to the radius from the CM, proportional to it
    cos = np.sum(d * r, axis=1) / (
        np.linalg.norm(d, axis=1) * np.linalg.norm(r, axis=1)
    )
    np.testing.assert_allclose(cos, 0.0, atol=EXACT)
    ratio = np.linalg.norm(d, axis=1) / np.linalg.norm(r, axis=1)
    np.testing.assert_allclose(ratio, ratio[0], rtol=EXACT)
    # and exactly the JSON shape's u = phi x r, scaled by the rule
    u = expected_motion(payload["modes"][j], xyz, size)
    n = len(r)
    np.testing.assert_allclose(sup, r + u[:n, :2], rtol=0, atol=EXACT * size)
    pts = line(top, "points")
    np.testing.assert_allclose(
        pts, xyz[n:-1, :2] + u[n:-1, :2], rtol=0, atol=EXACT * size
    )


def test_every_mode_is_scaled_to_15_percent_of_the_body(eli):
    run, fig, payload = eli
    xyz, size = body(run)
    assert len(fig.axes) == 18  # six modes x three views
    for j, mode in enumerate(payload["modes"]):
        top, front, side = fig.axes[3 * j : 3 * j + 3]
        # the 3-D position of every point, from two views; the third agrees
        moved = moved_points(top, front)
        np.testing.assert_allclose(
            line(front, "supports")[:, 0], line(top, "supports")[:, 0]
        )
        np.testing.assert_allclose(line(side, "points"), moved[4:-1, 1:])
        drawn = np.linalg.norm(moved - xyz, axis=1)
        assert drawn.max() == pytest.approx(SCALE * size, rel=EXACT), j
        np.testing.assert_allclose(
            moved - xyz, expected_motion(mode, xyz, size), rtol=0, atol=EXACT * size
        )
    caption = fig.get_supxlabel()
    assert "15 % of the body's largest dimension" in caption
    assert f"({size:.3g} m)" in caption


def test_row_titles_carry_the_json_frequency_label_and_energy(eli):
    _, fig, payload = eli
    for j, mode in enumerate(payload["modes"]):
        title = fig.subfigs[j].get_suptitle()
        # the table's digits: four decimals for these 1-3 Hz modes
        assert f"{mode['frequency_hz']:.4f} Hz" in title, title
        assert f", {mode['label']} (" in title
        for dof, share in mode["energy"].items():
            if share >= 5e-4:  # shares the table shows as 0 are left out
                assert f"{dof} {100 * share:.1f} %" in title
    assert fig._suptitle.get_text().endswith("configs/eli-np-platform.yaml")


def test_an_unstable_mode_is_drawn_and_labelled_unstable():
    run = eli_vib.modal(TALL, note=quiet)
    payload = json.loads(run.to_json())
    assert [m["unstable"] for m in payload["modes"]] == [True] + [False] * 5
    fig = run.figure()
    assert fig.subfigs[0].get_suptitle().startswith("mode 1: unstable, ")
    assert "unstable" not in fig.subfigs[1].get_suptitle()
    shown = [ln for ln in fig.axes[1].lines if ln.get_label() == "displaced"]
    assert shown[0].get_color() == "C3"  # red, as the caption says
    xyz, size = body(run)  # it is drawn moving, by the same rule as the others
    moved = moved_points(fig.axes[0], fig.axes[1])
    drawn = np.linalg.norm(moved - xyz, axis=1)
    assert drawn.max() == pytest.approx(SCALE * size, rel=EXACT)


def test_the_model_shows_supports_loads_and_their_own_axes():
    run = eli_vib.modal(MOUNTS, note=quiet)
    payload = json.loads(run.to_json())
    fig = run.model_figure()
    sysm = run.design.system
    top, front, _ = fig.axes
    np.testing.assert_allclose(line(top, "supports"), sysm.positions[:, :2])
    np.testing.assert_allclose(line(front, "supports"), sysm.positions[:, [0, 2]])
    np.testing.assert_allclose(line(front, "CM"), [[0.0, 0.0]])
    texts = [t.get_text() for t in top.texts]
    for s in payload["static"]["supports"]:
        assert f"{s['name']}\nFz {s['reaction']['z']:.4g} N" in texts
    # "tilted 30 deg about y, leaning inwards": the front mounts' own z
    # points to -x, the rear ones' to +x, in the front view
    own_z = line(front, "own z").reshape(-1, 3, 2)  # segments split by nan
    assert len(own_z) == 4  # the centre mount is not rotated
    d = own_z[:, 1] - own_z[:, 0]
    d /= np.linalg.norm(d, axis=1)[:, None]
    s30, c30 = np.sin(np.radians(30)), np.cos(np.radians(30))
    np.testing.assert_allclose(
        d, [[-s30, c30], [-s30, c30], [s30, c30], [s30, c30]], atol=1e-12
    )
    assert fig.legends and "footprint" in [t.get_text() for t in fig.legends[0].texts]
    # without the modal result: the names alone, no loads
    bare = charts_modal.model_figure(run.design)
    names = {t.get_text() for t in bare.axes[0].texts}
    assert names == {s["name"] for s in payload["static"]["supports"]} | {
        "motor_bearing",
        "control_panel",
        "CM",
    }


def test_the_svg_is_the_same_bytes_for_two_runs(tmp_path, eli):
    run = eli[0]
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    run.plot(a)
    eli_vib.modal(ELI, note=quiet).plot(b)
    assert a.read_bytes().startswith(b"<?xml")
    assert a.read_bytes() == b.read_bytes()


def test_a_wrong_suffix_is_refused_before_drawing(tmp_path, eli):
    with pytest.raises(ValueError, match=r"must end in \.png or \.svg"):
        eli[0].plot(tmp_path / "modes.pdf")
    assert not (tmp_path / "modes.pdf").exists()


def test_the_png_is_a_picture_of_the_stated_size(tmp_path, eli):
    out = eli[0].plot(tmp_path / "modes.png")
    head = out.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    width = int.from_bytes(head[16:20], "big")
    assert width == 950  # 9.5 in at 100 dpi: readable at 100 %


PROBE = """
import sys, json
import eli_vib
run = eli_vib.modal({path!r}, note=lambda _: None)
run.to_json(); run.to_table(color=False)
from eli_vib.report import charts_modal
before = 'matplotlib' in sys.modules
{draw}
print(json.dumps([before, 'matplotlib' in sys.modules]))
"""


@pytest.mark.parametrize(("draw", "after"), [("", False), ("run.figure()", True)])
def test_matplotlib_is_imported_only_to_draw(draw, after):
    code = PROBE.format(path=str(ELI), draw=draw)
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert json.loads(done.stdout) == [False, after]


def test_the_hull_of_collinear_and_single_points():
    assert list(charts_modal.hull(np.array([[0.0, 0.0]]))) == [0]
    ends = charts_modal.hull(np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]]))
    assert sorted(ends) == [0, 1]
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [0.5, 0]], float)
    assert sorted(charts_modal.hull(square)) == [0, 1, 2, 3]
