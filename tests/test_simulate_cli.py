"""eli-vib simulate: the command over the exact time-domain recursion."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli

from eli_vib.config.records import read_record
from eli_vib.physics.sdof import sdof_peaks

DATA = Path(__file__).resolve().parent / "data"
AT2 = DATA / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
ELI = Path(__file__).resolve().parent.parent / "configs" / "eli-np-platform.yaml"

# h = 0: Z decouples into one damped oscillator, m = 1000 kg on 4 x kz.
ONE_DOF = """body: {{mass: 1000, radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}}}
supports:
  symmetric: {{a: 1.0, b: 0.6, h: 0.0, stiffness: {{x: 1.0e5, y: 1.0e5, z: {kz}}}}}
damping: {{ratio: 0.05}}
"""


def test_a_single_mode_under_a_record_peaks_at_the_spectrum_value(tmp_path, capsys):
    # The cross-check: simulate and spectrum are both exact for the
    # piecewise-linear record, so the peak of the Z oscillator is SD(T, 5 %).
    period = 0.8
    kz = 1000 * (2 * np.pi / period) ** 2 / 4
    f = tmp_path / "p.yaml"
    f.write_text(ONE_DOF.format(kz=f"{kz:.12g}"))
    code, out, err = run_cli(
        ["simulate", f, "--ground", AT2, "--ground-axis", "Z", "--format", "json"],
        capsys,
    )
    assert code == 0, err
    peak = json.loads(out)["peaks"]["relative_displacement"]["Z"]["value"]
    code, out, _ = run_cli(
        [
            "spectrum",
            AT2,
            "--periods",
            f"{period}",
            "--damping",
            "0.05",
            "--format",
            "json",
        ],
        capsys,
    )
    sd = json.loads(out)["sd_m"][0][0]
    # The run goes on after the record (five periods of the slowest mode);
    # the peak is inside the record, where both recursions are the same to
    # round-off at the samples (1e-9 covers the accumulation over 5,000
    # steps).
    rec = read_record(AT2)
    at_samples = sdof_peaks(
        rec.acceleration_m_s2, rec.dt_s, [period], [0.05], between_samples=False
    ).sd_m[0, 0]
    assert peak == pytest.approx(at_samples, rel=1e-9)
    # spectrum reads the continuous peak: above the samples' by at most
    # 1 - cos(pi / 80) = 7.7e-4 (80 steps per period) plus the ground's bend
    # between samples, dt^2 PGA / 8 = 3.4e-5 m (4.3e-4 of SD): 1.2e-3.
    assert peak <= sd <= peak * (1 + 1.2e-3)


def test_json_contract_and_history(capsys):
    code, out, _ = run_cli(
        [
            "simulate",
            ELI,
            "--initial",
            "Z=0.01",
            "--duration",
            "2",
            "--dt",
            "0.01",
            "--format",
            "json",
            "--history",
        ],
        capsys,
    )
    assert code == 0
    doc = json.loads(out)
    assert {"time_s", "peaks", "history"} <= set(doc)
    peaks = doc["peaks"]
    assert {
        "relative_displacement",
        "absolute_acceleration",
        "points",
        "supports",
    } <= set(peaks)
    z = peaks["relative_displacement"]["Z"]
    assert z["value"] == pytest.approx(0.01, rel=1e-12) and z["time_s"] == 0.0
    assert set(peaks["points"]["laser_head"]) == {
        "relative_displacement",
        "absolute_acceleration",
    }
    assert set(peaks["supports"]["+a+b"]) == {"deformation", "force"}
    assert (
        len(doc["time_s"]) == 201 == len(doc["history"]["relative_displacement"]["Z"])
    )
    # Free vibration of Z from 1 cm: the history starts at the initial value.
    assert doc["history"]["relative_displacement"]["Z"][0] == pytest.approx(0.01)


def test_csv_one_column_per_series(capsys):
    code, out, _ = run_cli(
        [
            "simulate",
            ELI,
            "--initial",
            "Z=0.01",
            "--duration",
            "1",
            "--dt",
            "0.01",
            "--format",
            "csv",
        ],
        capsys,
    )
    assert code == 0
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0][0] == "time_s" and "displacement_Z [m]" in rows[0]
    assert "acceleration_phi_x [rad/s^2]" in rows[0]  # each column's unit
    assert len(rows) == 102  # header and 101 samples


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ([], "error: nothing moves the platform"),
        (["--initial", "Q=1"], "error: --initial Q=1: write DOF=VALUE"),
        (
            ["--pulse", "half-sine", "--force", "Fz"],
            "error: --pulse needs --pulse-duration",
        ),
        (["--initial", "Z=0.01", "--dt", "1e-9"], "steps (1 to 20,000,000)"),
    ],
)
def test_bad_options_are_usage_errors(capsys, args, message):
    code, out, err = run_cli(["simulate", ELI, *args], capsys)
    assert code == 2 and out == ""
    assert message in err


def test_a_loss_factor_is_refused_with_the_reason(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(ONE_DOF.format(kz="1e6").replace("ratio: 0.05", "loss_factor: 0.1"))
    code, _, err = run_cli(["simulate", f, "--initial", "Z=0.01"], capsys)
    assert code == 2 and "damping ratio" in err


def test_plots_of_simulate_and_spectrum(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    png = tmp_path / "sim.png"
    code, _, err = run_cli(["simulate", ELI, "--ground", AT2, "--plot", png], capsys)
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    svg = tmp_path / "spec.svg"
    code, _, err = run_cli(["spectrum", AT2, "--plot", svg], capsys)
    assert code == 0, err
    assert b"<svg" in svg.read_bytes()[:400]
    code, _, err = run_cli(["spectrum", AT2, "--plot", tmp_path / "x.pdf"], capsys)
    assert code == 2 and "must end in .png or .svg" in err
