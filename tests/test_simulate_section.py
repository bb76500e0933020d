"""The ``simulate:`` section of a platform file: same names as the flags.

Each test runs one job twice, once from the section and once from the flags,
and asserts the two reports are the same numbers (the same arrays reach the
same recursion, so equality is exact); the overrides are checked against the
one value that must win.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from conftest import run_cli

DATA = Path(__file__).resolve().parent / "data"
AT2 = DATA / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"

PLATFORM = """body: {mass: 1000, radii_of_gyration: {x: 0.5, y: 0.6, z: 0.7}}
supports:
  symmetric: {a: 1.0, b: 0.6, h: 0.3, stiffness: {x: 1.0e5, y: 1.0e5, z: 2.0e5}}
damping: {ratio: 0.05}
points: {head: [0.5, 0.2, 0.4]}
"""


PULSE_FLAGS = ["--pulse=half-sine", "--force=Fz", "--amplitude=5e3", "--at=head"]
PULSE_FLAGS += ["--pulse-duration=0.05"]


def run_json(args, capsys) -> dict:
    code, out, err = run_cli(["simulate", *args, "--format", "json"], capsys)
    assert code == 0, err
    return json.loads(out)


def test_initial_state_from_the_file_equals_the_flags(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(
        PLATFORM
        + "simulate:\n  initial: {displacement: {Z: 0.01, phi_x: 1.0e-3},"
        + " velocity: {Y: 0.02}}\n  duration: 2\n  dt: 0.005\n"
    )
    plain = tmp_path / "plain.yaml"
    plain.write_text(PLATFORM)
    from_file = run_json([f], capsys)
    from_flags = run_json(
        [
            plain,
            "--initial",
            "Z=0.01",
            "--initial",
            "phi_x=1e-3",
            "--initial-velocity",
            "Y=0.02",
            "--duration",
            "2",
            "--dt",
            "0.005",
        ],
        capsys,
    )
    assert from_file["peaks"] == from_flags["peaks"]
    assert from_file["time_s"] == from_flags["time_s"]


def test_a_flag_overrides_its_entry_only(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(
        PLATFORM + "simulate:\n  initial: {displacement: {Z: 0.01}}\n  dt: 0.005\n"
    )
    out = run_json([f, "--initial", "Z=0.02", "--duration", "1", "--history"], capsys)
    z = out["peaks"]["relative_displacement"]["Z"]
    # The damped free vibration starts at its largest excursion: the flag's
    # value at t = 0, not the file's.
    assert z["value"] == pytest.approx(0.02, rel=1e-12) and z["time_s"] == 0.0
    assert out["time_s"][1] - out["time_s"][0] == pytest.approx(0.005)  # file's dt


def test_records_are_found_beside_the_platform_file(tmp_path, capsys, monkeypatch):
    folder = tmp_path / "site"
    folder.mkdir()
    shutil.copy(AT2, folder / "rec.AT2")
    f = folder / "p.yaml"
    f.write_text(
        PLATFORM
        + "simulate:\n  ground: [{file: rec.AT2, axis: Y, scale: 0.5}]\n"
        + "  duration: 5\n"
    )
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # the record is not in the working folder
    from_file = run_json([f], capsys)
    plain = tmp_path / "plain.yaml"
    plain.write_text(PLATFORM)
    from_flags = run_json(
        [
            plain,
            "--ground",
            AT2,
            "--ground-axis",
            "Y",
            "--scale",
            "0.5",
            "--duration=5",
        ],
        capsys,
    )
    assert from_file["peaks"] == from_flags["peaks"]
    assert from_file["peaks"]["relative_displacement"]["Y"]["value"] > 0


def test_a_pulse_from_the_file_equals_the_flags(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(
        PLATFORM
        + "simulate:\n  pulse: {shape: half-sine, force: Fz, amplitude: 5.0e3,"
        + " duration: 0.05, at: head}\n"
    )
    plain = tmp_path / "plain.yaml"
    plain.write_text(PLATFORM)
    from_file = run_json([f], capsys)
    from_flags = run_json(
        [plain, *PULSE_FLAGS],
        capsys,
    )
    assert from_file["peaks"] == from_flags["peaks"]
    # Off the CM, a vertical force also rocks the body.
    assert from_file["peaks"]["relative_displacement"]["phi_x"]["value"] > 0


@pytest.mark.parametrize(
    ("section", "where", "message"),
    [
        (
            "  ground: [{file: missing.AT2}]\n",
            ":7:19: simulate.ground[0].file:",
            "no such record file",
        ),
        (
            "  initial: {displacement: {Q: 1}}\n",
            ":7:",
            "simulate.initial.displacement",
        ),
        (
            "  pulse: {shape: half-sine, force: Fz, duration: 0.1, at: nowhere}\n",
            ":7:",
            "unknown point 'nowhere'",
        ),
        (
            "  pulse: {shape: half-sine, force: Mz, duration: 0.1, at: head}\n",
            ":7:",
            "a torque has no point",
        ),
        ("  pulse: {shape: half-sine, force: Fz}\n", ":7:", "duration"),
        ("  dt: 0\n", ":7:7: simulate.dt:", "must be > 0"),
        ("  duration: 1%\n", ":7:", "simulate.duration"),
    ],
)
def test_bad_sections_are_positioned_input_errors(
    tmp_path, capsys, section, where, message
):
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM + "simulate:\n" + section)
    code, out, err = run_cli(["simulate", f], capsys)
    assert code == 2 and out == ""
    assert where in err and message in err, err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_one_axis_twice_is_refused(tmp_path, capsys):
    shutil.copy(AT2, tmp_path / "rec.AT2")
    f = tmp_path / "p.yaml"
    f.write_text(
        PLATFORM + "simulate:\n  ground:\n    - {file: rec.AT2, axis: X}\n"
        "    - {file: rec.AT2, axis: X}\n"
    )
    code, _, err = run_cli(["simulate", f], capsys)
    assert code == 2 and "simulate.ground[1].axis" in err and "already" in err


def test_other_commands_accept_and_ignore_the_section(tmp_path, capsys):
    # Even a record that is not there: only simulate reads it (a CI gate on
    # the frequencies must not fail over a record kept elsewhere).
    f = tmp_path / "p.yaml"
    f.write_text(
        PLATFORM + "simulate:\n  initial: {displacement: {Z: 0.01}}\n"
        "  ground: [{file: elsewhere.AT2}]\n"
    )
    plain = tmp_path / "plain.yaml"
    plain.write_text(PLATFORM)
    runs = [run_cli(["modal", p, "--format", "json"], capsys) for p in (f, plain)]
    assert runs[0][0] == runs[1][0] == 0
    a, b = (json.loads(r[1]) for r in runs)
    assert a["modes"] == b["modes"]
    code, _, err = run_cli(["simulate", f], capsys)
    assert code == 2 and ":8:19: simulate.ground[0].file: no such record" in err
