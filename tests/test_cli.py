"""The command line: exit codes, exact messages, JSON contract, files."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import run_cli as run

from eli_vib import __version__

ELI = Path(__file__).resolve().parent.parent / "configs" / "eli-np-platform.yaml"


def test_modal_json_contract(capsys):
    code, out, err = run(["modal", str(ELI), "--format", "json"], capsys)
    assert code == 0 and err == ""
    doc = json.loads(out)
    for key in (
        "name",
        "source",
        "modes",
        "groups",
        "mass_matrix",
        "stiffness_matrix",
        "closed_form",
    ):
        assert key in doc
    assert doc["source"] == str(ELI)
    assert len(doc["modes"]) == 6
    dofs = ["X", "Y", "Z", "phi_x", "phi_y", "phi_z"]
    for i, mode in enumerate(doc["modes"], start=1):
        assert mode["index"] == i
        assert set(mode["shape"]) == set(dofs) == set(mode["energy"])
        assert set(mode["effective_mass"]) == set(dofs)
        assert mode["omega_rad_s"] == pytest.approx(
            2 * 3.141592653589793 * mode["frequency_hz"]
        )
    assert doc["groups"] == [["X", "phi_y"], ["Y", "phi_x"], ["Z"], ["phi_z"]]
    for p in ("p1", "p2", "p3", "p4", "p5", "p6", "mu1", "mu2", "mu3", "mu4", "p_X"):
        assert p in doc["closed_form"]
    # The closed forms and the numeric solver agree (see test_closed_form for
    # the 1e-9 property test); here on the shipped example.
    numeric = sorted(m["omega_rad_s"] for m in doc["modes"])
    closed = sorted(doc["closed_form"][f"p{i}"] for i in range(1, 7))
    assert numeric == pytest.approx(closed, rel=1e-9)


def test_modal_table_mentions_every_mode(capsys):
    code, out, _ = run(["modal", str(ELI)], capsys)
    assert code == 0
    assert "Rigid-body modes" in out and "DOF groups" in out
    for p in ("p1", "p2", "p3", "p4", "p5", "p6"):
        assert f" {p} " in out


def test_modal_matrices_flag(capsys):
    code, out, _ = run(["modal", str(ELI), "--matrices"], capsys)
    assert code == 0 and "Mass matrix" in out and "Stiffness matrix" in out


def test_asymmetric_machine_has_no_closed_form(capsys, configs):
    code, out, _ = run(
        ["modal", str(configs / "machine-on-mounts.yaml"), "--format", "json"], capsys
    )
    assert code == 0
    doc = json.loads(out)
    assert "closed_form" not in doc
    assert doc["groups"] == [["X", "Y", "Z", "phi_x", "phi_y", "phi_z"]]


def test_bad_input_exit_2_one_line(capsys, tmp_path):
    f = tmp_path / "plate.yaml"
    f.write_text(
        "body:\n  mass: 1000\n  radii_of_gyration: {x: 1, y: 1, z: 1}\n"
        "supports:\n  - position: [0, 0, -1]\n    stiffness: {x: 1, y: 1, z: -3e5}\n"
    )
    code, out, err = run(["modal", str(f)], capsys)
    assert code == 2 and out == ""
    assert err == f"{f}:6:32: supports[0].stiffness.z: must be >= 0 (got -3e5)\n"


def test_missing_file_exit_2(capsys, tmp_path):
    code, _, err = run(["modal", str(tmp_path / "x.yaml")], capsys)
    assert code == 2 and err == f"{tmp_path / 'x.yaml'}: file not found\n"


def test_unknown_option_exit_2(capsys):
    code, _, err = run(["modal", "--frmat", "json"], capsys)
    assert code == 2 and "No such option '--frmat'. Did you mean '--format'?" in err


def test_bad_format_choice_exit_2(capsys):
    code, _, err = run(["modal", str(ELI), "--format", "xml"], capsys)
    assert code == 2 and "'xml' is not one of 'table', 'json'" in err


def test_no_file_uses_cwd_then_example(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["modal", "--format", "json"], capsys)
    assert code == 0
    assert err == (
        "no platform file given and no eli-vib.yaml here: using the built-in "
        "example platform ('eli-vib example' prints it)\n"
    )
    assert json.loads(out)["source"] == "built-in example"
    (tmp_path / "eli-vib.yaml").write_text(ELI.read_text())
    code, out, err = run(["modal", "--format", "json"], capsys)
    assert code == 0 and err == "using eli-vib.yaml from the current directory\n"
    assert json.loads(out)["source"] == "eli-vib.yaml"


def test_builtin_example_is_the_eli_np_config(capsys):
    code, out, _ = run(["example"], capsys)
    assert code == 0 and out == ELI.read_text()


def test_output_is_written_atomically_and_never_over_the_input(capsys, tmp_path):
    target = tmp_path / "modes.json"
    code, out, _ = run(
        ["modal", str(ELI), "--format", "json", "--output", str(target)], capsys
    )
    assert code == 0 and out == ""
    assert json.loads(target.read_text())["name"]
    assert [p.name for p in tmp_path.iterdir()] == ["modes.json"]  # no temp left
    src = tmp_path / "p.yaml"
    src.write_text(ELI.read_text())
    code, _, err = run(["modal", str(src), "--output", str(src)], capsys)
    assert code == 2 and "is an input file; refusing to overwrite it" in err
    assert src.read_text() == ELI.read_text()


def test_schema_is_json_schema(capsys):
    code, out, _ = run(["schema"], capsys)
    doc = json.loads(out)
    assert code == 0 and doc["type"] == "object"
    assert {"body", "supports"} <= set(doc["required"])
    body = doc["$defs"]["Body"]["properties"]
    assert "Mass of the body [kg]" in body["mass"]["description"]


def test_version(capsys):
    code, out, _ = run(["--version"], capsys)
    assert code == 0 and __version__ in out


def test_free_modes_warned_on_stderr(capsys, tmp_path):
    f = tmp_path / "free.yaml"
    f.write_text(
        "body: {mass: 10, radii_of_gyration: {x: 1, y: 1, z: 1}}\n"
        "supports: {symmetric: {a: 1, b: 1, h: 0, stiffness: {x: 0, y: 0, z: 1.0e4}}}\n"
    )
    code, out, err = run(["modal", str(f), "--format", "json"], capsys)
    assert code == 0
    assert "warning: the supports leave 3 directions free" in err
    modes = json.loads(out)["modes"]
    assert [m["frequency_hz"] for m in modes[:3]] == [0.0, 0.0, 0.0]


def test_console_script_runs_without_traceback(tmp_path):
    # The installed entry point, as a user runs it.
    bad = tmp_path / "bad.yaml"
    bad.write_text("body: [")
    r = subprocess.run(
        [sys.executable, "-m", "eli_vib.cli", "modal", str(bad)],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "100"},
        check=False,
    )
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and r.stderr.count("\n") == 1


COMMANDS = [
    "modal",
    "sweep",
    "check",
    "simulate",
    "spectrum",
    "seismic",
    "study",
    "tune",
    "random",
    "report",
    "example",
    "schema",
]


def test_top_level_help_names_every_command_on_one_line(capsys, monkeypatch):
    # an 80-column terminal: click cuts a long summary to fit, never wraps it
    monkeypatch.setenv("COLUMNS", "80")
    code, out, _ = run(["--help"], capsys)
    assert code == 0
    listed = out.split("Commands:\n", 1)[1].splitlines()
    names = [line.split()[0] for line in listed if line.strip()]
    assert sorted(names) == sorted(COMMANDS) and len(listed) == len(COMMANDS)
    for line in listed:  # a whole sentence, not cut ("...")
        assert line.rstrip().endswith(".") and not line.rstrip().endswith("...")


def test_python_m_eli_vib_cli_runs_the_commands():
    r = subprocess.run(
        [sys.executable, "-m", "eli_vib.cli", "modal", str(ELI), "--format", "json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 0 and r.stderr == ""
    assert len(json.loads(r.stdout)["modes"]) == 6


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["study", "--samples", "x"],
            "error: Invalid value for '--samples': 'x' is not a valid integer. "
            "(see 'eli-vib study --help')",
        ),
        (["bogus"], "error: No such command 'bogus'. (see 'eli-vib --help')"),
        (
            ["modal", "--frmat", "json"],
            "error: No such option '--frmat'. Did you mean '--format'? "
            "(see 'eli-vib modal --help')",
        ),
    ],
)
def test_a_usage_error_is_one_line(capsys, args, message):
    code, out, err = run(args, capsys)
    assert (code, out, err) == (2, "", message + "\n")
