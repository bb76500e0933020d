"""Regression tests of the bugs an independent review found (one test each).

Each builds its own small platform in ``tmp_path``; the expectation is the
physics or the contract, said in the test.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import run_cli

ROOT = Path(__file__).resolve().parent.parent
ELI = ROOT / "configs" / "eli-np-platform.yaml"
MACHINE = ROOT / "configs" / "machine-on-mounts.yaml"

FREE_X = """\
name: free x
body: {mass: 1000, radii_of_gyration: {x: 1, y: 1, z: 1}}
supports:
  symmetric: {a: 1, b: 1, h: 0.5, stiffness: {x: 0, y: 1e5, z: 2e5}, damping: {x: DX, y: 100, z: 100}}
points: {p: [1, 1, 1]}
"""


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def _one_line(err):
    return len([x for x in err.splitlines() if not x.startswith("warning")]) == 1


def test_100_30_with_an_unbounded_mode_fails_the_gate(tmp_path, capsys):
    # X is free and the floor moves it: the stroke along x is unbounded, by
    # SRSS and by 100-30 alike (inf + 0.3 x finite is inf, never nan)
    text = FREE_X.replace("DX", "0") + (
        "limits:\n  frequency_hz: {min: 1, max: 50, allow_free: true}\n"
        "  seismic: {stroke: {max: 0.1}}\n"
        "seismic:\n  spectrum: {code: EC8, ag: 0.2g, ground: A}\n"
        "  directional: 100-30\n"
    )
    p = _write(tmp_path, "p.yaml", text)
    code, out, _ = run_cli(["seismic", p, "--format", "json"], capsys)
    assert code == 0
    doc = json.loads(out)
    assert doc["peaks"]["relative_displacement"]["X"]["value"] == "inf"
    code, out, _ = run_cli(["check", p, "--format", "json"], capsys)
    assert code == 1
    stroke = next(c for c in json.loads(out)["checks"] if c["kind"] == "seismic_stroke")
    assert stroke["passed"] is False and stroke["value"] == "inf"


def test_base_shear_of_a_free_mode_through_a_damper_is_unbounded(tmp_path, capsys):
    p = _write(tmp_path, "p.yaml", FREE_X.replace("DX", "300"))
    code, out, _ = run_cli(
        ["seismic", p, "--ground", "A", "--ag", "2", "--format", "json"], capsys
    )
    assert code == 0
    doc = json.loads(out)
    assert doc["peaks"]["supports"]["+a+b"]["force"]["x"]["value"] == "inf"
    assert doc["base_shear_n"]["x"] == "inf"


@pytest.mark.parametrize(
    "args",
    [
        ["--code", "P100", "--ag", "0.3g", "--tc", "1.2", "--tb", "1.5", "--td", "2"],
        ["--code", "P100", "--ag", "0.3g", "--tc", "1.2", "--tb", "0.2", "--td", "1.0"],
    ],
)
def test_p100_corners_out_of_order_are_one_line(capsys, args):
    code, _, err = run_cli(["seismic", MACHINE, *args], capsys)
    assert code == 2 and _one_line(err) and "corner periods" in err


def test_a_csv_spectrum_short_of_a_mode_is_one_line_in_study_and_tune(tmp_path, capsys):
    _write(tmp_path, "short.csv", "period,sa (g)\n0.3,0.8\n0.5,0.7\n1.0,0.4\n")
    text = MACHINE.read_text() + (
        "seismic:\n  spectrum: {code: CSV, file: short.csv}\n"
        "limits:\n  frequency_hz: {min: 1.0}\n  seismic: {stroke: {max: 0.1}}\n"
    )
    p = _write(tmp_path, "m.yaml", text)
    for args in (
        ["study", p, "--vary", "supports[*].stiffness.z=1e6:2e6:3"],
        ["tune", p, "--free", "supports[0].stiffness.z=1e6:2e6"],
    ):
        code, _, err = run_cli(args, capsys)
        assert code == 2 and _one_line(err), err
        assert "outside the spectrum" in err and "internal error" not in err


def test_tune_with_a_check_failing_everywhere_is_exit_1_not_bad_bounds(
    tmp_path, capsys
):
    # X free: the band check fails in every case (no margin), which is a
    # design that cannot meet its limits, not values that make no platform
    p = _write(tmp_path, "p.yaml", FREE_X.replace("DX", "0"))
    lim = _write(tmp_path, "l.yaml", "limits:\n  frequency_hz: {min: 1, max: 30}\n")
    code, _, err = run_cli(
        [
            "tune",
            p,
            "--limits",
            lim,
            "--free",
            "supports.symmetric.stiffness.y=5e4:2e5",
        ],
        capsys,
    )
    assert code == 1
    assert "cannot be met" in err and "frequency" in err


def test_tune_report_keeps_two_bands_apart(tmp_path, capsys):
    lim = _write(
        tmp_path,
        "l.yaml",
        "limits:\n  support_force:\n"
        "    - {max: 500.0, band: [20.0, 30.0], excitation: {force: Fz, amplitude: 2000,"
        " at: gamma_source}}\n"
        "    - {max: 50000.0, band: [1.0, 3.0], excitation: {force: Fz, amplitude: 2000,"
        " at: gamma_source}}\n",
    )
    code, out, err = run_cli(
        [
            "tune",
            ELI,
            "--limits",
            lim,
            "--free",
            "supports.symmetric.stiffness.z=1.2e9:1.5e9",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    rows = {c["name"]: c for c in json.loads(out)["checks"]}
    high = rows["support force: supports (20-30 Hz)"]
    low = rows["support force: supports (1-3 Hz)"]
    # far above the modes the dampers pass little; the 1-3 Hz band holds the
    # bounce resonance, where the force is many times larger: each row keeps
    # its own band's values (they were merged before)
    assert high["after"]["value"] < 500.0 < low["after"]["value"]
    assert high["before"]["value"] < 500.0 < low["before"]["value"]


@pytest.mark.parametrize(
    "args",
    [
        ["modal", "-", "--sensitivity"],
        [
            "tune",
            "-",
            "--limits",
            "configs/limits-machine.yaml",
            "--free",
            "body.mass=2000:3000",
        ],
    ],
)
def test_standard_input_is_read_once(args):
    # stdin can be read once: a second read would find it empty
    r = subprocess.run(
        [sys.executable, "-m", "eli_vib.cli", *args],
        input=MACHINE.read_text(),
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=False,
    )
    assert r.returncode in (0, 1), r.stderr
    assert "empty" not in r.stderr


def test_overlapping_free_parameters_are_refused(capsys):
    code, _, err = run_cli(
        [
            "tune",
            MACHINE,
            "--limits",
            ROOT / "configs" / "limits-machine.yaml",
            "--free",
            "supports[*].stiffness.z=5e5:9e5",
            "--free",
            "supports[0].stiffness.z=1.05e6:1.1e6",
        ],
        capsys,
    )
    assert code == 2 and _one_line(err) and "sets too" in err


def test_a_very_soft_but_restrained_direction_is_not_free(tmp_path, capsys):
    # kx = 1e-6 N/m is tiny but restrains X: f = sqrt(4 kx / m) / 2 pi, not 0
    text = """\
body: {mass: 1000, radii_of_gyration: {x: 1, y: 1.1, z: 1.2}}
supports:
  - {position: [1, 1, -0.3], stiffness: {x: 1e-6, y: 1e5, z: 2e5}}
  - {position: [-1, 1, -0.3], stiffness: {x: 1e-6, y: 1e5, z: 2e5}}
  - {position: [-1, -1, -0.3], stiffness: {x: 1e-6, y: 1e5, z: 2e5}}
  - {position: [1, -1, -0.3], stiffness: {x: 1e-6, y: 1e5, z: 2e5}}
"""
    p = _write(tmp_path, "p.yaml", text)
    code, out, _ = run_cli(
        [
            "study",
            p,
            "--vary",
            "supports[*].stiffness.x=1e-6:2e-6:2",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0
    f1 = json.loads(out)["cases"][0]["frequency_hz"][0]
    # coupled with phi_y only through h: close to the translation's own value
    assert f1 == pytest.approx(math.sqrt(4e-6 / 1000) / (2 * math.pi), rel=0.05)


@pytest.mark.parametrize(
    "vary",
    ["supports[0].orientation[0]=-1e308:1e308:3", "body.mass=1e-300:1e-200:3"],
)
def test_extreme_ranges_are_one_line(capsys, vary):
    code, _, err = run_cli(["study", MACHINE, "--vary", vary], capsys)
    assert code == 2 and _one_line(err), err
    assert "Warning" not in err and "internal error" not in err


def test_a_record_spectrum_for_design_reads_peaks_finely():
    # Peaks read at N points per period are at most 1 - cos(pi / N) low: the
    # design value reads 50 (<= 0.2 %), the spectrum command 10 (<= 4.9 %).
    # The finer reading includes every coarse sample, so it is never lower,
    # and a reading at 400 points bounds how far each is from the true peak.
    import numpy as np

    from eli_vib.config.records import read_record
    from eli_vib.physics.sdof import RecordSpectrum, sdof_peaks

    rec = read_record(ROOT / "tests" / "data" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2")
    design = RecordSpectrum(rec.acceleration_m_s2, rec.dt_s)
    for period in (0.06, 0.128, 0.3):
        w2 = (2 * np.pi / period) ** 2
        coarse = sdof_peaks(rec.acceleration_m_s2, rec.dt_s, [period], [0.05])
        fine = sdof_peaks(
            rec.acceleration_m_s2, rec.dt_s, [period], [0.05], steps_per_period=400
        )
        sa = float(design.sa([period], 0.05)[0])
        assert sa >= w2 * float(coarse.sd_m[0, 0]) * (1 - 1e-12)
        # 1 - cos(pi / 50) = 0.2 % below the (finer) truth at most
        assert sa >= w2 * float(fine.sd_m[0, 0]) * (1 - 2e-3)
