"""The sweep, simulate and study pictures: what they draw, read back from the figure.

Every curve is compared with the JSON document of the same run (or with a
closed form), so a chart that draws the wrong series, scale or unit fails.
The figures are small (a few dozen grid points) to keep the drawing cheap.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from eli_vib import api
from eli_vib.config.records import read_record
from eli_vib.design import make_drive
from eli_vib.errors import UsageError
from eli_vib.report import charts_response, figures
from eli_vib.report.sweep import transfer_unit

pytest.importorskip("matplotlib")

DATA = Path(__file__).resolve().parent / "data"
AT2 = DATA / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"

# The small symmetric platform of tests/test_sweep_cli.py, with dampers: Z
# decouples (h only couples X-phi_y and Y-phi_x), so Z under Fz is the one-DOF
# receptance 1 / (4 kz - m w^2 + i w 4 cz) exactly (the weight's load
# stiffness acts on the rotations only).
MASS, KZ, CZ = 1000.0, 5.0e5, 900.0
PLATFORM = f"""name: small symmetric
body:
  mass: {MASS}
  radii_of_gyration: {{x: 0.8, y: 1.1, z: 1.3}}
supports:
  symmetric:
    a: 1.2
    b: 0.7
    h: 0.4
    stiffness: {{x: 2.0e5, y: 3.0e5, z: {KZ}}}
    damping: {{x: 300, y: 300, z: {CZ}}}
points:
  pump: [0.5, -0.3, 0.2]
"""


@pytest.fixture
def platform(tmp_path: Path) -> Path:
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM)
    return f


def curves(ax) -> dict[str, np.ndarray]:
    """The axes' curves by legend name: (n, 2) arrays of (x, y)."""
    return {
        line.get_label(): line.get_xydata()
        for line in ax.lines
        if line.get_gid() == "curve"
    }


def amplitude_axes(fig) -> list:
    return [ax for ax in fig.axes if ax.get_ylabel() and "phase" not in ax.get_ylabel()]


def json_amp(values) -> np.ndarray:
    return np.array([np.inf if v == "inf" else v for v in values], dtype=float)


# --- units per input kind ---------------------------------------------------


@pytest.mark.parametrize(
    ("kind", "index", "amplitude", "base_input", "translation", "rotation"),
    [
        ("force", 2, 1.0, "displacement", "m/N", "rad/N"),
        ("torque", 0, 1.0, "displacement", "m/(N·m)", "rad/(N·m)"),
        ("base", 2, 1.0, "displacement", "m/m", "rad/m"),
        ("base", 3, 1.0, "displacement", "m/rad", "rad/rad"),
        ("base", 2, 1.0, "acceleration", "m/(m/s²)", "rad/(m/s²)"),
        ("force", 2, 500.0, "displacement", "m", "rad"),  # not a unit input
    ],
)
def test_the_unit_of_a_response_per_input_kind(
    kind, index, amplitude, base_input, translation, rotation
):
    d = make_drive(kind, index, amplitude, base_input=base_input)
    assert transfer_unit("m", [d]) == translation
    assert transfer_unit("rad", [d]) == rotation
    assert transfer_unit("m", [d, d]) == "m"  # several drives: the response's own


def test_the_table_shows_a_unit_floor_inputs_rotation_in_rad_per_m(platform):
    # the issue: "phi_x 3.129 rad" for a unit floor input; it is rad/m
    run = api.sweep(platform, base="Y", points=40)
    text = run.to_table(color=False)
    phi_x = [line for line in text.splitlines() if line.strip().startswith("phi_x")]
    assert phi_x and all("rad/m" in line for line in phi_x)
    assert " rad " not in text.replace("rad/m", "")


# --- sweep ------------------------------------------------------------------


def test_z_under_a_unit_fz_is_the_one_dof_receptance_in_m_per_n(platform):
    run = api.sweep(platform, force="Fz", points=40)
    fig = run.figure()
    ax = amplitude_axes(fig)[0]
    assert ax.get_ylabel() == "receptance [m/N]"
    z = curves(ax)["Z"]
    w = 2 * np.pi * z[:, 0]
    exact = 1 / np.abs(4 * KZ - MASS * w**2 + 1j * w * 4 * CZ)
    # the same complex arithmetic by another route: round-off only
    np.testing.assert_allclose(z[:, 1], exact, rtol=1e-9)
    # at the lowest frequency it is the static 1 / kz_total [m/N]
    assert z[0, 1] == pytest.approx(1 / (4 * KZ), rel=1e-3)  # (0.1/7.1 Hz)^2 off


def test_sweep_curves_equal_the_json_at_the_grid_on_separate_unit_axes(platform):
    run = api.sweep(platform, force="Fy", at="pump", points=40)
    doc = json.loads(run.to_json())
    fig = run.figure()
    trans, rot = amplitude_axes(fig)
    assert trans.get_ylabel() == "receptance [m/N]"
    assert rot.get_ylabel() == "rotation [rad/N]"
    f = np.array(doc["frequency_hz"])
    for ax, names in ((trans, ("X", "Y", "Z")), (rot, ("phi_x", "phi_y", "phi_z"))):
        drawn = curves(ax)
        for name in names:
            amp = json_amp(doc["response"][name]["amplitude"])
            if not np.any(amp > 0):
                assert name not in drawn  # a DOF that never moves is not drawn
                continue
            xy = drawn[name]
            np.testing.assert_array_equal(xy[:, 0], f[amp > 0])
            np.testing.assert_array_equal(xy[:, 1], amp[amp > 0])
    assert not any("phase" in ax.get_ylabel() for ax in fig.axes)  # not asked for
    assert fig.axes[-1].get_xlabel() == "frequency [Hz]"


def test_natural_and_operating_frequencies_are_labelled_lines(platform):
    run = api.sweep(platform, torque="Mx", points=40)
    doc = json.loads(run.to_json())
    fig = run.figure(operating_hz={"pump": 12.5})
    ax = amplitude_axes(fig)[0]
    natural = [line for line in ax.lines if line.get_gid() == "natural"]
    xs = sorted(line.get_xdata()[0] for line in natural)
    assert xs == sorted(v for v in doc["natural_frequency_hz"] if v > 0)
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    for j, fn in enumerate(doc["natural_frequency_hz"]):
        label = run.mode_labels[j]
        assert any(t.startswith(f"f{j + 1} {fn:.4g} Hz {label}") for t in legend)
    (op,) = [line for line in ax.lines if line.get_gid() == "operating"]
    assert op.get_xdata()[0] == 12.5 and "pump 12.5 Hz" in legend
    assert fig.axes[-1].get_ylabel() == "rotation [rad/(N·m)]"


def test_phase_on_request_under_each_amplitude_axis(platform):
    run = api.sweep(platform, force="Fz", points=40)
    fig = run.figure(phase=True)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels == ["receptance [m/N]", "phase [deg]"]  # Z alone moves
    z = curves(fig.axes[1])["Z"]
    # below the bounce mode the response follows the force, far above it lags
    # by 180 degrees (unwrapped, no jump of 360)
    assert z[0, 1] == pytest.approx(0.0, abs=1.0)
    assert z[-1, 1] == pytest.approx(-180.0, abs=10.0)
    assert np.all(np.diff(z[:, 1]) <= 1e-9)


def test_a_floor_input_draws_the_transmissibility(platform):
    run = api.sweep(platform, base="Y", amplitude=1e-3, points=40)
    doc = json.loads(run.to_json())
    trans, rot = amplitude_axes(run.figure())
    assert trans.get_ylabel() == "transmissibility [-]"
    assert rot.get_ylabel() == "rotation [rad/m]"
    t = json_amp(doc["transmissibility"]["Y"]["amplitude"])
    np.testing.assert_array_equal(curves(trans)["Y"][:, 1], t)
    # the transmissibility is 1 far below the modes (the body follows the floor)
    assert t[0] == pytest.approx(1.0, rel=1e-3)


def test_points_draw_each_named_points_displacement_per_axis(platform):
    run = api.sweep(platform, force="Fx", at="pump", amplitude=2.0, points=40)
    doc = json.loads(run.to_json())
    (ax,) = amplitude_axes(run.figure(what="points"))
    assert ax.get_title(loc="left") == "pump"
    assert ax.get_ylabel() == "displacement [m]"  # 2 N: the response's own unit
    drawn = curves(ax)
    for a in "xyz":
        amp = json_amp(doc["points"]["pump"]["displacement"][a])
        np.testing.assert_array_equal(drawn[a][:, 1], amp[amp > 0])


def test_supports_draw_each_supports_stroke_and_force(platform):
    run = api.sweep(platform, force="Fz", points=40, supports=True)
    doc = json.loads(run.to_json())
    stroke, force = amplitude_axes(run.figure(what="supports"))
    assert stroke.get_ylabel() == "stroke [m/N]"
    assert force.get_ylabel() == "force [N/N]"  # per newton of the load
    names = set(doc["supports"])
    drawn = curves(force)
    assert {n.rsplit(" ", 1)[0] for n in drawn} == names
    for name in names:
        amp = json_amp(doc["supports"][name]["force"]["z"]["amplitude"])
        np.testing.assert_array_equal(drawn[f"{name} z"][:, 1], amp)
    # four equal supports share Fz: each passes a quarter at 0 Hz... and at
    # the lowest grid frequency, to the one-DOF's (f/fz)^2 = 2e-4
    assert drawn[f"{sorted(names)[0]} z"][0, 1] == pytest.approx(0.25, rel=1e-3)


def test_supports_under_a_floor_input_are_per_metre_of_floor_motion(platform):
    run = api.sweep(platform, base="Z", amplitude=3e-3, f_to_hz=1000.0, points=40)
    stroke, force = amplitude_axes(run.figure(what="supports"))
    assert (stroke.get_ylabel(), force.get_ylabel()) == ("stroke [m/m]", "force [N/m]")
    for name, xy in curves(stroke).items():
        # far above the bounce mode (7.1 Hz) the body stands still: the stroke
        # is the floor's motion, 1 m per m, to (7.1/1000)^2 = 5e-5
        assert xy[-1, 1] == pytest.approx(1.0, rel=1e-3), name
        # far below it the body follows the floor: (0.1/7.1)^2 = 2e-4 m per m
        assert xy[0, 1] < 1e-3


def test_bad_what_and_bad_suffix_are_refused_before_drawing(platform, tmp_path):
    run = api.sweep(platform, force="Fz", points=20)
    with pytest.raises(UsageError, match="what= must be one of dof, points, supports"):
        run.figure(what="modes")
    with pytest.raises(ValueError, match=r"\.png or \.svg"):
        run.plot(tmp_path / "x.pdf")
    assert not (tmp_path / "x.pdf").exists()


def test_the_same_sweep_gives_the_same_svg_bytes(platform):
    import matplotlib

    run = api.sweep(platform, force="Fz", points=20)
    # matplotlib names the SVG's clip paths and glyphs by a random salt unless
    # svg.hashsalt is set (figures.py's business); with it fixed, nothing of
    # the chart itself (no date, no set order) differs between two drawings
    with matplotlib.rc_context({"svg.hashsalt": "eli-vib"}):
        a = figures.svg_text(run.figure())
        b = figures.svg_text(run.figure())
    assert a == b and a.startswith("<svg")


# --- simulate ---------------------------------------------------------------


def test_simulate_draws_the_record_above_the_response_with_the_json_peaks(platform):
    run = api.simulate(platform, grounds=[str(AT2)], axes=["Y"], scales=[0.5])
    doc = json.loads(run.to_json())
    fig = run.figure()
    top = fig.axes[0]
    assert top.get_ylabel() == "floor acceleration [m/s²]"
    (rec,) = [line for line in top.lines if line.get_gid() == "input"]
    record = read_record(str(AT2))
    n = min(len(record.acceleration_m_s2), len(rec.get_ydata()))
    # the record on the run's samples (its own step here): scaled by 0.5
    np.testing.assert_allclose(
        rec.get_ydata()[:n], 0.5 * record.acceleration_m_s2[:n], rtol=1e-12
    )
    peaks = doc["peaks"]["relative_displacement"]
    seen = set()
    for ax in fig.axes[1:]:
        unit = "m" if ax.get_ylabel() == "relative displacement [m]" else "rad"
        assert ax.get_ylabel() in (
            "relative displacement [m]",
            "relative rotation [rad]",
        )
        markers = [line for line in ax.lines if line.get_gid() == "peak"]
        lines = [line for line in ax.lines if line.get_gid() == "curve"]
        assert len(markers) == len(lines)
        for line, marker in zip(lines, markers, strict=True):
            name = line.get_label().split(":")[0]
            (t,), (v,) = marker.get_xdata(), marker.get_ydata()
            assert t == peaks[name]["time_s"]
            assert abs(v) == pytest.approx(peaks[name]["value"], rel=1e-12)
            assert f"{unit} @ " in line.get_label()
            seen.add(name)
    moving = {k for k, p in peaks.items() if p["value"] > 0}
    assert seen == moving and "Y" in seen  # every DOF that moves, marked
    assert fig.axes[-1].get_xlabel() == "time [s]"


def test_simulate_supports_draws_strokes_and_forces_with_their_peaks(platform):
    run = api.simulate(platform, initial=["Z=0.002"], duration_s=2.0, dt_s=0.005)
    doc = json.loads(run.to_json())
    fig = run.figure(what="supports")
    stroke, force = fig.axes  # no record or pulse: no input panel
    assert (stroke.get_ylabel(), force.get_ylabel()) == (
        "stroke [m]",
        "support force [N]",
    )
    sup = doc["peaks"]["supports"]
    for ax, key in ((stroke, "deformation"), (force, "force")):
        markers = [line for line in ax.lines if line.get_gid() == "peak"]
        lines = [line for line in ax.lines if line.get_gid() == "curve"]
        assert len(lines) == len(sup)  # only z moves under a Z release
        for line, marker in zip(lines, markers, strict=True):
            name, axis = line.get_label().split(":")[0].rsplit(" ", 1)
            assert axis == "z"
            peak = sup[name][key][axis]
            assert marker.get_xdata()[0] == peak["time_s"]
            assert abs(marker.get_ydata()[0]) == pytest.approx(peak["value"], rel=1e-12)
    # the release: the largest stroke is the initial 2 mm at t = 0
    assert max(p["deformation"]["z"]["value"] for p in sup.values()) == pytest.approx(
        0.002, rel=1e-12
    )


def test_a_pulse_is_drawn_as_the_load_at_the_cm(platform):
    run = api.simulate(
        platform,
        pulse="half-sine",
        force="Fz",
        amplitude=500.0,
        pulse_duration_s=0.05,
        duration_s=1.0,
        dt_s=0.001,
    )
    top = run.figure().axes[0]
    assert top.get_ylabel() == "load at the CM [N, N·m]"
    (fz,) = [line for line in top.lines if line.get_gid() == "input"]
    assert fz.get_label() == "Fz [N]"
    assert max(fz.get_ydata()) == pytest.approx(500.0, rel=1e-3)  # sampled half-sine


def test_a_long_history_is_drawn_as_its_envelope_with_the_extremes():
    t = np.linspace(0.0, 10.0, 100_001)
    y = np.sin(2 * np.pi * 3 * t) * np.exp(-t)
    y[54_321] = 7.0  # one spike
    tt, yy = charts_response._envelope(t, y)
    assert len(yy) <= charts_response.MAX_SAMPLES + 100
    assert yy.max() == 7.0 and yy.min() == y.min()
    assert np.all(np.diff(tt) >= 0)  # still in time order


def test_simulate_what_is_checked(platform):
    run = api.simulate(platform, initial=["Z=0.001"], duration_s=0.2, dt_s=0.01)
    with pytest.raises(UsageError, match="what= must be one of dof, supports"):
        run.figure(what="points")


# --- study ------------------------------------------------------------------


def _limits(tmp_path: Path, lo: float, hi: float) -> Path:
    f = tmp_path / "limits.yaml"
    f.write_text(f"limits:\n  frequency_hz: {{min: {lo}, max: {hi}}}\n")
    return f


def test_tolerance_histograms_on_their_own_range_with_counts_and_limits(
    platform, tmp_path
):
    run = api.study(
        platform,
        tolerances=["supports.symmetric.stiffness.z=±10%"],
        samples=256,
        limits=_limits(tmp_path, 3.0, 17.5),
    )
    fig = charts_response.study_figure(run.result, run.job.limits, "t", histogram=True)
    f = np.asarray(run.result.frequency_hz)
    n_valid = int(np.sum(run.result.valid))
    for j, ax in enumerate(fig.axes[:6]):
        assert ax.get_xlabel() == f"f{j + 1} [Hz]"
        assert ax.get_ylabel() == "cases [count]"
        lo, hi = ax.get_xlim()
        x = f[run.result.valid, j]
        # its own range: the data with 5 % padding, not the 3-17.5 Hz band
        assert lo <= x.min() and hi >= x.max()
        assert hi - lo <= 1.2 * (x.max() - x.min()) + 0.03 * abs(x.min())
        assert sum(p.get_height() for p in ax.patches) == n_valid  # counts
        limits = sorted(
            line.get_xdata()[0] for line in ax.lines if line.get_gid() == "limit"
        )
        assert limits == [3.0, 17.5]


def test_a_two_parameter_map_colours_the_worst_margin_around_zero(platform, tmp_path):
    run = api.study(
        platform,
        vary=[
            "supports.symmetric.stiffness.z=2e5:8e5:5",
            "supports.symmetric.stiffness.x=1e5:4e5:4",
        ],
        limits=_limits(tmp_path, 3.0, 8.0),  # f6 runs 6.5-10.3 Hz: some pass
    )
    fig = charts_response.study_figure(run.result, run.job.limits, "t")
    ax, bar = fig.axes
    assert ax.get_xlabel() == "supports.symmetric.stiffness.z [N/m]"
    assert ax.get_ylabel() == "supports.symmetric.stiffness.x [N/m]"
    assert "[%]" in bar.get_ylabel()
    (mesh,) = ax.collections[:1]
    norm = mesh.norm
    assert norm.vmax > 0 and norm.vmin == -norm.vmax  # linear, centred at 0
    values = np.asarray(mesh.get_array()).ravel()
    worst = 100 * np.asarray(run.result.worst_margin)
    finite = np.isfinite(worst)
    # the colours are the margins [%] (one cell per case, any order)
    np.testing.assert_allclose(np.sort(values), np.sort(worst[finite]), rtol=1e-12)
    assert (worst[finite] < 0).any() and (worst[finite] > 0).any()
    assert len(ax.collections) >= 2  # the zero contour: the pass/fail border


def test_a_one_parameter_grid_shades_the_band(platform, tmp_path):
    run = api.study(
        platform,
        vary=["supports.symmetric.stiffness.z=2e5:8e5:7"],
        limits=_limits(tmp_path, 1.0, 6.0),
    )
    fig = charts_response.study_figure(run.result, run.job.limits, "t")
    (ax,) = fig.axes
    assert ax.get_xlabel() == "supports.symmetric.stiffness.z [N/m]"
    assert ax.get_ylabel() == "natural frequency [Hz]"
    assert sorted(
        line.get_ydata()[0] for line in ax.lines if line.get_gid() == "limit"
    ) == [
        1.0,
        6.0,
    ]
    f3 = curves(ax)["f3"]
    np.testing.assert_array_equal(f3[:, 1], np.asarray(run.result.frequency_hz)[:, 2])
    assert math.isfinite(f3[:, 1].sum())
