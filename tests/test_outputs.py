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
from eli_vib.physics.modal import solve_modes
from eli_vib.physics.rigid_body import matrices

ROOT = Path(__file__).resolve().parent.parent
ELI = ROOT / "configs" / "eli-np-platform.yaml"


def test_output_through_a_symlink_writes_the_target(tmp_path, capsys):
    real = tmp_path / "real.json"
    real.write_text("")  # an empty file: nothing to lose
    link = tmp_path / "link.json"
    link.symlink_to(real)
    assert main(["modal", str(ELI), "--format", "json", "-o", str(link)]) == 0
    assert link.is_symlink()  # the link is kept ...
    assert json.loads(real.read_text())["name"]  # ... and its target written
    real.write_text("a user's notes\n")  # what the link points to is guarded
    assert main(["modal", str(ELI), "--format", "json", "-o", str(link)]) == 2
    assert real.read_text() == "a user's notes\n"
    assert "is not an earlier eli-vib output" in capsys.readouterr().err


@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_plot_through_a_symlink_to_another_name(suffix, tmp_path, capsys):
    # The temporary file took the target's suffix (".dat"): matplotlib was
    # asked for an unknown format, an internal error. The format is the name's.
    pytest.importorskip("matplotlib")
    real = tmp_path / "figure.dat"
    real.touch()
    link = tmp_path / f"out{suffix}"
    link.symlink_to(real)
    args = ["sweep", str(ELI), "--base", "Z", "--points", "20", "--plot", str(link)]
    assert main(args) == 0, capsys.readouterr().err
    assert link.is_symlink() and link.resolve() == real
    head = real.read_bytes()[:8]
    assert head.startswith(b"\x89PNG" if suffix == ".png" else b"<?xml")
    assert main(args) == 0  # an earlier plot: replaced again
    assert {p.name for p in tmp_path.iterdir()} == {link.name, real.name}  # no temp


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
    from eli_vib.config import loader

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


# --- second review: sweep peaks and check reports -------------------------

P1 = """\
body: {mass: 1000, radii_of_gyration: {x: 1.0, y: 1.5, z: 1.8}}
supports: {symmetric: {a: 1.0, b: 0.8, h: 0.3,
  stiffness: {x: 1.0e5, y: 1.0e5, z: 2.5e5}, damping: {x: 0, y: 0, z: 790.569415}}}
points: {p_centre: [0, 0, 0.2], corner: [1.0, 0.8, 0.2]}
"""
# Bounce: f_n = sqrt(4 k_z / m) / 2 pi; zeta = 4 c_z / (2 sqrt(4 k_z m)) = 0.05.
F_N = np.sqrt(4 * 2.5e5 / 1000) / (2 * np.pi)
ZETA = 4 * 790.569415 / (2 * np.sqrt(4 * 2.5e5 * 1000))


@pytest.mark.parametrize("kind", ["displacement", "velocity", "acceleration"])
def test_floor_input_peak_is_the_transmissibility_peak(kind, tmp_path, capsys):
    f = tmp_path / "p1.yaml"
    f.write_text(P1)
    args = [
        "sweep",
        str(f),
        "--base",
        "Z",
        "--base-input",
        kind,
        "--from",
        "1",
        "--to",
        "20",
        "--format",
        "json",
    ]
    assert main(args) == 0
    doc = json.loads(capsys.readouterr().out)
    (peak,) = [p for p in doc["peaks"] if p["dof"] == "Z"]
    # One-DOF base excitation: T peaks at r = sqrt(sqrt(1 + 8 zeta^2) - 1) / (2 zeta)
    r = np.sqrt(np.sqrt(1 + 8 * ZETA**2) - 1) / (2 * ZETA)
    t = np.sqrt((1 + (2 * ZETA * r) ** 2) / ((1 - r**2) ** 2 + (2 * ZETA * r) ** 2))
    # Refined to 1e-6 in frequency; the amplitude at a flat top to ~1e-12.
    assert peak["frequency_hz"] == pytest.approx(F_N * r, rel=1e-6)
    assert peak["amplification"] == pytest.approx(t, rel=1e-9)
    assert peak["transmissibility"] == pytest.approx(t, rel=1e-9)
    w = 2 * np.pi * peak["frequency_hz"]
    scale = {"displacement": 1.0, "velocity": 1 / w, "acceleration": 1 / w**2}[kind]
    assert peak["amplitude"] == pytest.approx(t * scale, rel=1e-9)
    assert peak["mode"] == 6  # the bounce mode is the highest here


def test_velocity_floor_input_from_0_hz_is_refused(tmp_path, capsys):
    f = tmp_path / "p1.yaml"
    f.write_text(P1)
    code = main(
        [
            "sweep",
            str(f),
            "--base",
            "Z",
            "--base-input",
            "acceleration",
            "--linear",
            "--from",
            "0",
            "--to",
            "5",
        ]
    )
    assert code == 2
    assert capsys.readouterr().err == (
        "error: a floor velocity or acceleration input has no bounded "
        "displacement at 0 Hz: use --from > 0\n"
    )


def test_peaks_are_credited_to_modes_that_move_the_dof(tmp_path, capsys):
    f = tmp_path / "p1.yaml"
    f.write_text(P1.replace("damping: {x: 0, y: 0,", "damping: {x: 300, y: 300,"))
    assert (
        main(
            [
                "sweep",
                str(f),
                "--force",
                "Fx",
                "--at",
                "corner",
                "--from",
                "1",
                "--to",
                "20",
                "--format",
                "json",
            ]
        )
        == 0
    )
    doc = json.loads(capsys.readouterr().out)
    modal = json.loads(_modal_json(f, capsys))
    moving = {
        d: {m["index"] for m in modal["modes"] if abs(m["shape"][d]) > 1e-9}
        for d in ("X", "Y", "Z", "phi_x", "phi_y", "phi_z")
    }
    for p in doc["peaks"]:
        assert p["mode"] in moving[p["dof"]]


def _modal_json(f, capsys):
    assert main(["modal", str(f), "--format", "json"]) == 0
    return capsys.readouterr().out


def test_value_and_limit_never_print_alike_when_they_differ(tmp_path, capsys):
    f = tmp_path / "p1.yaml"
    f.write_text(P1 + "limits: {frequency_hz: {max: 5.0329}}\n")
    assert main(["check", str(f)]) == 1
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.lstrip().startswith("FAIL"))
    assert "5.03292 Hz" in line and "5.0329 Hz" in line and "-0.000421 %" in line


def test_duplicate_check_names_are_numbered(tmp_path, capsys):
    f = tmp_path / "p1.yaml"
    f.write_text(
        P1
        + "limits:\n  response:\n"
        + "    - {point: corner, ground: {curve: VC-A, axes: [z]}, criterion: VC-A, axes: [z]}\n"
        + "    - {point: corner, ground: {curve: VC-A, axes: [z]}, criterion: VC-A, axes: [z],"
        + " method: band-centre}\n"
    )
    main(["check", str(f), "--format", "json"])
    names = [c["name"] for c in json.loads(capsys.readouterr().out)["checks"]]
    names.remove("stability: load factor")  # the built-in check, on every platform
    assert len(names) == len(set(names)) == 2
    assert any(n.endswith(" #2") for n in names)


def test_junit_is_written_for_bad_input_too(tmp_path, capsys):
    import xml.etree.ElementTree as ET

    f = tmp_path / "p1.yaml"
    f.write_text(P1 + "limits: {frequency_hz: {min: 5, max: 1}}\n")
    report = tmp_path / "report.xml"
    assert main(["check", str(f), "--junit", str(report)]) == 2
    err = capsys.readouterr().err
    root = ET.parse(report).getroot()
    assert root.get("errors") == "1"
    (error,) = root.iter("error")
    assert error.get("message") == err.strip()


def test_total_value_factors_and_weighting_range(tmp_path, capsys):
    f = tmp_path / "p1.yaml"
    exc = "{force: Fz, amplitude: 300, frequency_hz: %s, at: p_centre}"
    f.write_text(
        P1
        + "limits:\n  response:\n"
        + f"    - {{point: corner, excitation: {exc % 4}, human: {{weighting: total, max_aw: 10, purpose: health}}}}\n"
        + f"    - {{point: corner, excitation: {exc % 4}, human: {{weighting: total, max_aw: 10, k: {{x: 1, y: 1, z: 1}}}}}}\n"
        + f"    - {{point: corner, excitation: {exc % 0.2}, human: {{weighting: Wk, max_aw: 10}}}}\n"
    )
    assert main(["check", str(f), "--format", "json"]) == 0
    checks = json.loads(capsys.readouterr().out)["checks"]
    checks = [c for c in checks if c["kind"] != "stability"]  # the built-in check
    a14, a1, low = (c["value"] for c in checks)
    assert "k = 1.4, 1.4" in checks[0]["detail"] and "k = 1, 1" in checks[1]["detail"]
    assert a14 >= a1  # larger horizontal factors can only raise a_v
    assert "outside the weighting's nominal 0.5-80 Hz range" in checks[2]["detail"]
    assert low >= 0


def test_the_catalog_schema_is_valid_accepts_the_example_and_refuses_a_bad_one(
    capsys,
):
    # `eli-vib schema --catalog`: what an editor checks a `tune --catalog`
    # file against; the bundled catalog passes, a misspelt key and a missing
    # stiffness (both refused by `tune` with a positioned line) do not
    jsonschema = pytest.importorskip("jsonschema")
    from eli_vib.config import loader

    assert main(["schema", "--catalog"]) == 0
    schema = json.loads(capsys.readouterr().out)
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["title"] == "eli-vib mount catalog"
    data = loader.load_document(ROOT / "configs" / "mounts-catalog.yaml").data
    jsonschema.validate(data, schema)
    mount = schema["$defs"]["CatalogMount"]["properties"]
    assert (
        "Static stiffness along the mount's own axes"
        in mount["stiffness"]["description"]
    )
    first = dict(data["mounts"][0])
    for bad in ({**first, "stifness": first["stiffness"]}, {"name": "x"}):
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.validate({"mounts": [bad]}, schema)
    assert main(["schema", "--catalog", "--limits"]) == 2
    assert "give one" in capsys.readouterr().err
