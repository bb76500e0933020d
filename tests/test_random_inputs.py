"""Random vibration (issue 18 §2): inputs, the random: section, bad inputs, writers, picture."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from eli_vib import STANDARD_GRAVITY
from eli_vib.api import random as random_run
from eli_vib.api import simulate
from eli_vib.errors import InputError, UsageError
from eli_vib.physics.criteria import third_octave_bands
from eli_vib.physics.ground import band_velocity_rms

M, K_Z, ZETA = 1000.0, 2.5e5, 0.02
W_N = math.sqrt(4 * K_Z / M)

BASE = f"""
name: random inputs
body: {{mass: {M}, radii_of_gyration: {{x: 0.6, y: 0.8, z: 0.9}}}}
supports:
  symmetric: {{a: 1.0, b: 0.7, h: 0.0, stiffness: {{x: 1.0e5, y: 1.2e5, z: {K_Z}}}}}
points:
  top: [0.4, -0.3, 0.5]
gravity_stiffness: false
damping: {{ratio: {ZETA}}}
"""


def quiet(_: str) -> None:
    pass


def write(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_csv_units_from_header_and_g_conversion(tmp_path: Path) -> None:
    plat = write(tmp_path, "p.yaml", BASE)
    g = write(tmp_path, "g.csv", "f [Hz],psd [g2/Hz]\n1,1e-4\n100,1e-4\n")
    si = write(tmp_path, "si.csv", "f,psd\n1,1e-4\n100,1e-4\n")
    a = random_run(plat, psd=[g], note=quiet)
    b = random_run(plat, psd=[si], psd_units=["(m/s2)2/Hz"], note=quiet)
    # g^2/Hz is g0^2 (m/s^2)^2/Hz: every RMS scales by g0 exactly
    ra = a.rms["relative_displacement"]["Z"]
    rb = b.rms["relative_displacement"]["Z"]
    assert ra == pytest.approx(STANDARD_GRAVITY * rb, rel=1e-12)
    # the input's RMS: sqrt(1e-4 g0^2 * 99 Hz)
    assert a.result.input_rms[0] == pytest.approx(STANDARD_GRAVITY * math.sqrt(99e-4))


def test_section_inputs_force_and_duration(tmp_path: Path) -> None:
    s_f = 4.0  # N^2/Hz, flat, 1e-3 ... 1e3 Hz
    write(tmp_path, "floor.csv", "f,psd [g2/Hz]\n2,1e-6\n50,1e-6\n")
    plat = write(
        tmp_path,
        "p.yaml",
        BASE
        + f"""random:
  duration: 60
  inputs:
    - axis: X
      psd: {{file: floor.csv}}
    - force: z
      psd: {{table: [[1.0e-3, {s_f}], [1.0e3, {s_f}]], units: N2/Hz}}
""",
    )
    run = random_run(plat, note=quiet)
    assert run.result.duration_s == 60.0
    assert [i.kind for i in run.result.inputs] == ["base", "force"]
    assert str(tmp_path / "floor.csv") in run.inputs
    # a force at the CM along z moves the bounce only, a one-DOF:
    # |H|^2 = 1 / (M^2 ((w_n^2 - w^2)^2 + (2 zeta w_n w)^2)), and
    # int |H|^2 df = 1 / (8 zeta w_n^3 M^2) (see test_random_vibration);
    # the X floor input does not move Z on this symmetric layout
    z2 = s_f / (8 * ZETA * W_N**3 * M**2)
    # 1e-4: the rule's 6e-5, the band's tails below 1e-6
    assert run.rms["relative_displacement"]["Z"] ** 2 == pytest.approx(z2, rel=1e-4)
    # --psd replaces the section's inputs
    flag = random_run(
        plat, psd=[str(tmp_path / "floor.csv")], psd_axis=["X"], note=quiet
    )
    assert flag.rms["relative_displacement"]["Z"] == 0
    assert flag.result.duration_s == 3600.0


def one_line(exc: pytest.ExceptionInfo[InputError]) -> str:
    lines = exc.value.lines
    assert len(lines) == 1
    return lines[0]


@pytest.mark.parametrize(
    ("body", "where", "says"),
    [
        ("f,psd\n1,1e-4\n10,-1e-5\n", "3:4", "PSD must be from 0 to 1e+20"),
        ("f,psd\n1,1e-4\n10,1e-5\n10,1e-6\n", "4:1", "frequencies must increase"),
        ("f,psd\n0,1e-4\n10,1e-5\n", "2:1", "frequency must be > 0 Hz"),
        ("f,psd\n1,1e-4\n10,x\n", "3:4", "not a number"),
        ("f,psd\n1,1e-4\n", "2:1", "at least 2 rows"),
    ],
)
def test_bad_psd_file(tmp_path: Path, body: str, where: str, says: str) -> None:
    plat = write(tmp_path, "p.yaml", BASE)
    bad = write(tmp_path, "bad.csv", body)
    with pytest.raises(InputError) as exc:
        random_run(plat, psd=[bad], psd_units=["g2/Hz"], note=quiet)
    line = one_line(exc)
    assert line.startswith(f"{bad}:{where}: ")
    assert says in line
    assert exc.value.exit_code == 2


def test_bad_flags(tmp_path: Path) -> None:
    plat = write(tmp_path, "p.yaml", BASE)
    ok = write(tmp_path, "ok.csv", "f,psd\n1,1e-4\n10,1e-5\n")
    with pytest.raises(UsageError, match="unknown PSD units 'g/Hz'"):
        random_run(plat, psd=[ok], psd_units=["g/Hz"], note=quiet)
    with pytest.raises(UsageError, match="--psd-axis Z given twice"):
        random_run(
            plat, psd=[ok, ok], psd_axis=["Z", "z"], psd_units=["g2/Hz"], note=quiet
        )
    with pytest.raises(UsageError, match="a floor PSD is in g2/Hz"):
        random_run(plat, psd=[ok], psd_units=["N2/Hz"], note=quiet)
    with pytest.raises(InputError) as exc:  # no unit anywhere
        random_run(plat, psd=[ok], note=quiet)
    assert one_line(exc).startswith(f"{ok}:1:3: say the PSD's units")
    conflict = write(tmp_path, "c.csv", "f,psd [g2/Hz]\n1,1e-4\n10,1e-5\n")
    with pytest.raises(InputError, match="the column says"):
        random_run(plat, psd=[conflict], psd_units=["N2/Hz"], note=quiet)
    with pytest.raises(UsageError, match="no random input"):
        random_run(plat, note=quiet)
    with pytest.raises(UsageError, match="--duration"):
        random_run(plat, psd=[ok], psd_units=["g2/Hz"], duration_s=-1, note=quiet)


@pytest.mark.parametrize(
    ("section", "where", "says"),
    [
        (
            "  inputs:\n    - {axis: Z, psd: {table: [[1, 1e-4], [9, 1e-5]], "
            "units: g2/Hz}}\n    - {axis: Z, psd: {table: [[1, 1e-4], [9, 1e-5]], "
            "units: g2/Hz}}\n",
            ":13:14: random.inputs[1].axis: ",
            "axis Z given twice",
        ),
        (
            "  inputs:\n    - {axis: Z, psd: {table: [[1, 1e-4], [9, -1e-5]], "
            "units: g2/Hz}}\n",
            ": random.inputs[0].psd.table[1][1]: ",
            "PSD must be from 0 to 1e+20",
        ),
        (
            "  inputs:\n    - {axis: Z, psd: {table: [[1, 1e-4], [0.5, 1e-5]], "
            "units: g2/Hz}}\n",
            ": random.inputs[0].psd.table[1][0]: ",
            "frequencies must increase",
        ),
        (
            "  inputs:\n    - {force: z, psd: {table: [[1, 1e-4], [9, 1e-5]], "
            "units: g2/Hz}}\n",
            ": random.inputs[0].psd.units: ",
            "a force PSD is in N2/Hz",
        ),
        (
            "  inputs:\n    - {force: z, at: nowhere, psd: {table: [[1, 1], [9, 1]], "
            "units: N2/Hz}}\n",
            ": random.inputs[0].at: ",
            "unknown point 'nowhere'",
        ),
        (
            "  inputs:\n    - {axis: Z, psd: {file: missing.csv, units: g2/Hz}}\n",
            ": random.inputs[0].psd.file: ",
            "no such PSD file",
        ),
    ],
)
def test_bad_section(tmp_path: Path, section: str, where: str, says: str) -> None:
    plat = write(tmp_path, "p.yaml", BASE + "random:\n" + section)
    with pytest.raises(InputError) as exc:
        random_run(plat, note=quiet)
    line = one_line(exc)
    assert line.startswith(plat + ":")
    assert where in line
    assert says in line


def _keys(tree: object, stop: bool) -> object:
    """The key structure of a tree (simulate's leaves are {value, time_s, rms})."""
    if isinstance(tree, dict) and not (stop and "time_s" in tree):
        return {k: _keys(v, stop) for k, v in tree.items()}
    return None


def test_json_trees_keyed_as_simulate_peaks(tmp_path: Path) -> None:
    plat = write(tmp_path, "p.yaml", BASE)
    table = [[1.0, 1e-5], [80.0, 1e-5]]
    run = random_run(plat, psd=[table], psd_units=["g2/Hz"], history=True, note=quiet)
    doc = json.loads(run.to_json())
    sim = simulate(plat, initial=["Z=0.001"], duration_s=0.5, history=False, note=quiet)
    peaks = json.loads(sim.to_json())["peaks"]
    want = _keys(peaks, True)
    for tree in ("rms", "three_sigma", "peak", "zero_crossing_hz", "peak_factor"):
        assert _keys(doc[tree], False) == want, tree
    # peak = factor x RMS, 3 sigma = 3 RMS, leaf by leaf
    z = ("relative_displacement", "Z")
    rms = doc["rms"][z[0]][z[1]]
    assert doc["peak"][z[0]][z[1]] == pytest.approx(
        doc["peak_factor"][z[0]][z[1]] * rms, rel=1e-12
    )
    assert doc["three_sigma"][z[0]][z[1]] == pytest.approx(3 * rms, rel=1e-12)
    # the history's PSD integrates (trapezoid on its grid) to the RMS
    f = np.array(doc["psd"]["frequency_hz"])
    s = np.array(doc["psd"]["response"][z[0]][z[1]])
    assert math.sqrt(np.trapezoid(s, f)) == pytest.approx(rms, rel=1e-12)
    assert "psd" not in json.loads(run.to_json(history=False))


def test_csv_columns_equal_the_json(tmp_path: Path) -> None:
    plat = write(tmp_path, "p.yaml", BASE)
    run = random_run(
        plat, psd=[[[1.0, 1e-5], [80.0, 1e-5]]], psd_units=["g2/Hz"], note=quiet
    )
    lines = run.to_csv().splitlines()
    header = lines[0].split(",")
    assert header[0] == "frequency_hz"
    col = header.index("points.top.absolute_acceleration.z [m/s^2^2/Hz]")
    values = np.array([float(row.split(",")[col]) for row in lines[1:]])
    k = run.result.paths.index(("points", "top", "absolute_acceleration", "z"))
    # CSV numbers are written with 10 significant digits
    np.testing.assert_allclose(values, run.result.psd[k], rtol=1e-9)
    assert len(lines) == run.result.frequency_hz.size + 1


def test_band_velocity_matches_the_vc_check_integral(tmp_path: Path) -> None:
    """A floor velocity PSD flat at S_v0: each band's floor RMS is sqrt(S_v0 B).

    The acceleration PSD is (2 pi f)^2 S_v0 (slope 2 in log-log: two
    breakpoints are exact); the existing VC-check integral
    (physics.ground.band_velocity_rms) then gives each band's point velocity.
    """
    s_v0 = 1e-12  # (m/s)^2/Hz
    bands = third_octave_bands(1.0, 80.0)
    lo, hi = float(bands.lower_hz[0]), float(bands.upper_hz[-1])
    table = [[f, (2 * math.pi * f) ** 2 * s_v0] for f in (lo, hi)]
    plat = write(tmp_path, "p.yaml", BASE)
    run = random_run(plat, psd=[table], psd_units=["m2/s4/Hz"], note=quiet)
    got = run.result.band_velocity["top"]
    design = run.design
    from eli_vib.analysis.modal import modal

    res = modal(design)
    ref = band_velocity_rms(
        res.response_model,
        res.stiffness_matrix,
        design.system.points["top"],
        {2: np.sqrt(s_v0 * (bands.upper_hz - bands.lower_hz))},
        bands.centres_hz,
        bands.lower_hz,
        bands.upper_hz,
        [0, 1, 2],
    ).velocity_rms
    np.testing.assert_array_equal(run.result.band_nominal_hz, bands.nominal_hz)
    # 1e-3: both integrals resolve the 5 Hz resonance (this rule to 6e-5,
    # the check's pieces to about 1e-4)
    np.testing.assert_allclose(got[2], ref[2], rtol=1e-3)
    assert np.max(got[:2]) < 1e-9 * np.max(got[2])  # z input, symmetric: z only


def test_picture_plots_the_json_psds(tmp_path: Path) -> None:
    plat = write(tmp_path, "p.yaml", BASE)
    run = random_run(
        plat, psd=[[[1.0, 1e-5], [80.0, 1e-5]]], psd_units=["g2/Hz"], note=quiet
    )
    fig = run.figure()
    axes = fig.axes
    f = run.result.frequency_hz
    np.testing.assert_array_equal(axes[0].lines[0].get_xydata()[:, 0], f)
    np.testing.assert_allclose(axes[0].lines[0].get_ydata(), run.result.input_psd[0])
    # axes 1: absolute acceleration of the translations that move (Z only)
    k = run.result.paths.index(("absolute_acceleration", "Z"))
    (line,) = axes[1].lines
    np.testing.assert_allclose(line.get_ydata(), run.result.psd[k])
    assert f"{run.rms['absolute_acceleration']['Z']:.4g} m/s² RMS" in line.get_label()
    assert axes[1].get_xscale() == "log" and axes[1].get_yscale() == "log"
    assert axes[-1].get_xlabel() == "frequency [Hz]"
    out = tmp_path / "r.svg"
    run.plot(out, what="supports")
    first = out.read_bytes()
    run.plot(out, what="supports")
    assert out.read_bytes() == first  # reproducible
    with pytest.raises(UsageError):
        run.figure("everything")


def test_ground_band_velocity_of_a_psd(tmp_path: Path) -> None:
    """The VC check's floor input from a PSD (for ``ground: {psd: ...}``)."""
    from types import SimpleNamespace

    from eli_vib.config.psd import ground_band_velocity
    from eli_vib.errors import FieldError

    s_a0 = 1e-6  # g2/Hz, flat from 1 to 100 Hz
    spec = SimpleNamespace(file=None, table=[[1, s_a0], [100, s_a0]], units="g2/Hz")
    nominal, v = ground_band_velocity(spec, tmp_path, ("limits", "response", 0))
    bands = third_octave_bands(1.0, 100.0)
    whole = (bands.lower_hz >= 1.0) & (bands.upper_hz <= 100.0)
    lo, hi = bands.lower_hz[whole], bands.upper_hz[whole]
    # v^2 = S_a / (2 pi)^2 * int df / f^2 = S_a (1/lo - 1/hi) / (4 pi^2)
    want = np.sqrt(s_a0 * STANDARD_GRAVITY**2 * (1 / lo - 1 / hi) / (4 * np.pi**2))
    np.testing.assert_array_equal(nominal, bands.nominal_hz[whole])
    assert nominal[0] == 1.25 and nominal[-1] == 80.0  # whole bands only
    # a trapezoid of 1/f^2 at 400 points a decade: ~ h^2 / 4 = 8e-6 (measured)
    np.testing.assert_allclose(v, want, rtol=3e-5)
    bad = SimpleNamespace(file=None, table=[[1, 1e-6], [0.5, 1e-6]], units="g2/Hz")
    with pytest.raises(FieldError) as exc:
        ground_band_velocity(bad, tmp_path, ("limits", "response", 0, "ground", "psd"))
    assert exc.value.path == ("limits", "response", 0, "ground", "psd", "table", 1, 0)
    narrow = SimpleNamespace(file=None, table=[[10, 1e-6], [11, 1e-6]], units="g2/Hz")
    with pytest.raises(FieldError, match="spans no whole one-third-octave band"):
        ground_band_velocity(narrow, tmp_path, ("psd",))


def test_undamped_platform_is_refused(tmp_path: Path) -> None:
    plat = write(tmp_path, "p.yaml", BASE.replace(f"damping: {{ratio: {ZETA}}}\n", ""))
    with pytest.raises(UsageError, match=r"no damping acts on modes 1 \(.*unbounded"):
        random_run(plat, psd=[[[1.0, 1e-6], [10.0, 1e-6]]], psd_units=["g2/Hz"])
