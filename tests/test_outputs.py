"""Where outputs go: symlinks, devices, guards; stdin as input; schemas."""

from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import make_system

from eli_vib.cli import main
from eli_vib.modal import solve_modes
from eli_vib.rigid_body import matrices

ROOT = Path(__file__).resolve().parent.parent
ELI = ROOT / "configs" / "eli-np-platform.yaml"


def test_output_through_a_symlink_writes_the_target(tmp_path, capsys):
    real = tmp_path / "real.json"
    real.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(real)
    assert main(["modal", str(ELI), "--format", "json", "-o", str(link)]) == 0
    assert link.is_symlink()  # the link is kept ...
    assert json.loads(real.read_text())["name"]  # ... and its target written


def test_output_into_a_missing_directory_is_refused_first(tmp_path, capsys):
    code = main(["modal", str(ELI), "-o", str(tmp_path / "no" / "x.txt")])
    _, err = capsys.readouterr()
    assert code == 2
    assert (
        err
        == f"error: --output {tmp_path / 'no' / 'x.txt'}: directory {tmp_path / 'no'} does not exist\n"
    )


def test_check_output_and_junit_must_differ(tmp_path, capsys):
    same = tmp_path / "r.txt"
    code = main(
        [
            "check",
            str(ELI),
            "--limits",
            str(ROOT / "configs" / "limits-pass.yaml"),
            "-o",
            str(same),
            "--junit",
            str(same),
        ]
    )
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and not same.exists()
    assert err == f"error: --output and --junit are the same file ({same})\n"


def test_platform_from_stdin(monkeypatch, capsys):
    data = ELI.read_bytes()
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(data)))
    assert main(["modal", "-", "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["source"] == "<stdin>" and len(doc["modes"]) == 6
    monkeypatch.setattr(
        sys, "stdin", io.TextIOWrapper(io.BytesIO(b"body: {mass: -1}\n"))
    )
    assert main(["modal", "-"]) == 2
    assert capsys.readouterr().err.startswith(
        "<stdin>:1:14: body.mass: must be > 0 (got -1)"
    )


def test_piped_tables_have_no_trailing_spaces(capsys):
    assert main(["modal", str(ELI)]) == 0
    out = capsys.readouterr().out
    assert all(line == line.rstrip() for line in out.splitlines())


@pytest.mark.parametrize("limits_file", [False, True])
def test_schemas_are_valid_and_accept_the_examples(limits_file, capsys):
    jsonschema = pytest.importorskip("jsonschema")
    from eli_vib import loader

    assert main(["schema", *(["--limits"] if limits_file else [])]) == 0
    schema = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator.check_schema(schema)
    names = (
        ["limits-pass.yaml", "limits-fail.yaml"]
        if limits_file
        else ["eli-np-platform.yaml", "machine-on-mounts.yaml"]
    )
    for name in names:
        jsonschema.validate(loader.load_document(ROOT / "configs" / name).data, schema)
    if limits_file:  # the shorthand {force: Fz, at: ...} is described, not refused
        jsonschema.validate(
            {
                "response": [
                    {
                        "point": "p",
                        "excitation": {"force": "Fz", "at": "q", "frequency_hz": 5},
                        "human": {"weighting": "Wk", "max_aw": 1},
                    }
                ]
            },
            schema,
        )


def test_tiny_inertia_does_not_free_a_restrained_translation():
    # A restrained X translation (k_x > 0) with almost no rotational inertia:
    # the rotations are very stiff, but X is not a rigid-body mode.
    pos = np.array([[1.0, 1, 0], [-1, 1, 0], [-1, -1, 0], [1, -1, 0]])
    s = make_system(500.0, np.diag([1e-8, 1e-8, 1e-8]), pos, [1e4, 1e4, 3e4])
    modes = solve_modes(*matrices(s)[:2])
    assert not modes.rigid.any()
    # f_X = sqrt(4 k_x / m) / 2 pi, a 1x1 block: rounding only.
    j = modes.labels.index("X")
    assert modes.omega[j] == pytest.approx(np.sqrt(4e4 / 500.0), rel=1e-12)


def test_check_json_and_table_carry_units(capsys):
    lim = ROOT / "configs" / "limits-pass.yaml"
    assert main(["check", str(ELI), "--limits", str(lim), "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    units = {c["kind"]: c["unit"] for c in doc["checks"]}
    assert units["frequency"] == "Hz" and units["static"] == "m"
    assert units["ground"] == "m/s" and units["human"] == "m/s^2"
    assert main(["check", str(ELI), "--limits", str(lim)]) == 0
    table = capsys.readouterr().out
    assert " Hz " in table and " µm/s " in table and " m/s² " in table
