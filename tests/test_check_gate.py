"""What a CI gate needs: several files, free platforms failing, limit mistakes as input errors."""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from conftest import run_cli

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
ELI = CONFIGS / "eli-np-platform.yaml"
PASS = CONFIGS / "limits-pass.yaml"
FAIL = CONFIGS / "limits-fail.yaml"

PLATFORM = """name: {name}
body: {{mass: 1000, radii_of_gyration: {{x: 0.5, y: 0.6, z: 0.7}}}}
supports:
  symmetric: {{a: 1.0, b: 0.6, h: 0.3, stiffness: {{x: {kx}, y: {kx}, z: 4.0e5}}}}
limits:
{limits}"""


def platform(
    tmp_path: Path, limits: str, *, kx: str = "1.0e5", name: str = "p"
) -> Path:
    f = tmp_path / f"{name}.yaml"
    f.write_text(PLATFORM.format(name=name, kx=kx, limits=limits))
    return f


def test_several_files_one_process_one_suite_each(tmp_path, capsys):
    good = platform(tmp_path, "  frequency_hz: {min: 0.5}\n", name="good")
    bad_design = platform(tmp_path, "  frequency_hz: {min: 50}\n", name="low")
    broken = tmp_path / "broken.yaml"
    broken.write_text("body: {mass: -1}\n")
    junit = tmp_path / "report.xml"
    code, out, err = run_cli(
        ["check", good, bad_design, broken, "--format", "json", "--junit", junit],
        capsys,
    )
    assert code == 2  # one file is bad input: that wins over a failed design
    assert f"{broken}:1:14: body.mass: must be > 0 (got -1)" in err
    doc = json.loads(out)
    assert doc["summary"] == {"files": 3, "failed": 1, "errors": 1}
    assert doc["passed"] is False
    by_source = {f["source"]: f for f in doc["files"]}
    assert by_source[str(good)]["passed"] is True
    assert by_source[str(bad_design)]["passed"] is False
    assert by_source[str(broken)]["error"][0].startswith(f"{broken}:1:14:")
    suites = ET.parse(junit).getroot().findall("testsuite")
    assert [s.get("name") for s in suites] == [
        "eli-vib check: good",
        "eli-vib check: low",
        f"eli-vib check: {broken}",
    ]
    assert [s.get("errors") for s in suites] == ["0", "0", "1"]


def test_several_files_exit_1_when_one_fails_and_0_when_all_pass(tmp_path, capsys):
    good = platform(tmp_path, "  frequency_hz: {min: 0.5}\n", name="good")
    low = platform(tmp_path, "  frequency_hz: {min: 50}\n", name="low")
    code, out, _ = run_cli(["check", good, low], capsys)
    assert code == 1
    assert "1 of 2 platforms pass" in out
    assert "FAIL   " in out and "PASS   " in out
    code, out, _ = run_cli(["check", good, good], capsys)
    assert code == 0 and "2 of 2 platforms pass" in out


def test_one_file_keeps_the_one_file_documents(tmp_path, capsys):
    # The JSON of a single file is the documented one-file contract.
    shutil.copy(CONFIGS / "ground-site.csv", tmp_path)
    code, out, _ = run_cli(["check", ELI, "--limits", PASS, "--format", "json"], capsys)
    assert code == 0
    doc = json.loads(out)
    assert {"passed", "checks", "summary", "source"} <= set(doc)
    assert "files" not in doc


def test_a_free_platform_fails_the_frequency_band(tmp_path, capsys):
    f = platform(tmp_path, "  frequency_hz: {min: 0.5}\n", kx="0")
    code, out, _ = run_cli(["check", f, "--format", "json"], capsys)
    assert code == 1
    failed = [c for c in json.loads(out)["checks"] if not c["passed"]]
    assert sorted(c["detail"].split(":")[0] for c in failed) == [
        "free in X",
        "free in Y",
        "free in phi_z",
    ]


def test_allow_free_restores_the_old_reading(tmp_path, capsys):
    f = platform(tmp_path, "  frequency_hz: {min: 0.5, allow_free: true}\n", kx="0")
    code, out, _ = run_cli(["check", f, "--format", "json"], capsys)
    assert code == 0
    # Z, phi_x, phi_y and the built-in stability check
    kinds = [c["kind"] for c in json.loads(out)["checks"]]
    assert kinds == ["stability", "frequency", "frequency", "frequency"]


def test_separation_between_named_modes(tmp_path, capsys):
    # Z (about 3.2 Hz) and phi_x: the ratio is that of their frequencies.
    code, out, _ = run_cli(
        ["modal", platform(tmp_path, "  {}\n"), "--format", "json"], capsys
    )
    f_hz = {m["label"]: m["frequency_hz"] for m in json.loads(out)["modes"]}
    ratio = max(f_hz["Z"], f_hz["phi_x"]) / min(f_hz["Z"], f_hz["phi_x"])
    for factor, expected in ((0.999, 0), (1.001, 1)):
        f = platform(
            tmp_path,
            f"  separation: [{{modes: [Z, phi_x], min_ratio: {ratio * factor}}}]\n",
        )
        code, out, _ = run_cli(["check", f, "--format", "json"], capsys)
        by_kind = {c["kind"]: c for c in json.loads(out)["checks"]}
        assert set(by_kind) == {"stability", "separation"}
        c = by_kind["separation"]
        assert code == expected and by_kind["stability"]["passed"]
        assert c["name"] == "separation: Z / phi_x"
        assert c["value"] == pytest.approx(ratio, rel=1e-12)  # rounding only


@pytest.mark.parametrize(
    ("limits", "where", "message"),
    [
        (
            "  modes: [{label: rocking, min: 1}]\n",
            "6:19: limits.modes[0].label",
            "no mode is labelled 'rocking' (modes: ",
        ),
        (
            "  modes: [{mode: 7, min: 1}]\n",
            "6:18: limits.modes[0].mode",
            "mode 7 does not exist: the platform has 6 modes",
        ),
        (
            "  separation: [{modes: [Z, swing], min_ratio: 1.1}]\n",
            "6:24: limits.separation[0].modes",
            "no mode is labelled 'swing' (modes: ",
        ),
    ],
)
def test_limits_that_name_no_mode_are_input_errors(
    tmp_path, capsys, limits, where, message
):
    f = platform(tmp_path, limits)
    code, out, err = run_cli(["check", f], capsys)
    assert code == 2 and out == ""
    assert err.startswith(f"{f}:{where}: {message}")


def test_ground_bands_outside_the_criterion_are_an_input_error(tmp_path, capsys):
    f = platform(
        tmp_path,
        "  response:\n"
        "    - {point: p, criterion: VC-E, ground: {bands: {200: {x: 1e-6, y: 1e-6, z: 1e-6}}}}\n",
    )
    f.write_text(f.read_text() + "points: {p: [0, 0, 0.1]}\n")
    code, _, err = run_cli(["check", f], capsys)
    assert code == 2
    assert (
        err
        == f"{f}:7:43: limits.response[0].ground: no ground band lies inside the VC-E range 1-80 Hz\n"
    )


def test_limits_given_beside_the_platforms_own_are_said(tmp_path, capsys):
    f = platform(tmp_path, "  static: {max_deflection: 0.001}\n")
    lim = tmp_path / "l.yaml"
    lim.write_text("frequency_hz: {min: 0.5}\n")
    code, out, err = run_cli(["check", f, "--limits", lim, "--format", "json"], capsys)
    assert code == 0
    expected = f"{f}:5:1: limits: not checked: --limits {lim} replaces the platform's own limits"
    assert f"warning: {expected}\n" in err
    assert expected in json.loads(out)["warnings"]


def test_a_deflection_limit_in_millimetres_is_warned(tmp_path, capsys):
    f = platform(tmp_path, "  static: {max_deflection: 50}\n")
    code, _, err = run_cli(["check", f], capsys)
    assert code == 0
    assert "a largest static deflection of 50 m is far beyond any platform's" in err


def test_warnings_of_several_files_name_their_file(tmp_path, capsys):
    a = platform(tmp_path, "  static: {max_deflection: 50}\n", name="a")
    b = platform(tmp_path, "  frequency_hz: {min: 0.5}\n", name="b")
    code, _, err = run_cli(["check", a, b], capsys)
    assert code == 0
    assert f"warning: {a}: a largest static deflection of 50 m" in err


def test_every_unknown_point_of_the_limits_is_reported_at_once(tmp_path, capsys):
    f = platform(
        tmp_path,
        "  response:\n"
        "    - {point: nowhere, ground: {curve: VC-A}, criterion: VC-C}\n"
        "    - {point: elsewhere, ground: {curve: VC-A}, criterion: VC-C}\n",
    )
    code, _, err = run_cli(["check", f], capsys)
    assert code == 2
    lines = err.splitlines()
    assert len(lines) == 2
    assert (
        "unknown point 'nowhere'" in lines[0]
        and "unknown point 'elsewhere'" in lines[1]
    )


def test_a_misspelt_limits_key_gets_a_suggestion(tmp_path, capsys):
    f = platform(tmp_path, "  frequency_hz: {min: 0.5}\n")
    lim = tmp_path / "l.yaml"
    lim.write_text("limts:\n  frequency_hz: {min: 0.5}\n")
    code, _, err = run_cli(["check", f, "--limits", lim], capsys)
    assert code == 2
    assert err == f"{lim}:1:1: unknown key 'limts' (did you mean 'limits'?)\n"


def test_a_damping_in_percent_gets_the_ratio_to_write(tmp_path, capsys):
    f = platform(tmp_path, "  frequency_hz: {min: 0.5}\n")
    f.write_text(f.read_text() + "damping: {ratio: 5%}\n")
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 2
    assert err.endswith(
        "damping.ratio: must be a number (got '5%'): write 0.05 for 5%\n"
    )


def test_an_empty_point_name_is_refused(tmp_path, capsys):
    f = platform(tmp_path, "  frequency_hz: {min: 0.5}\n")
    f.write_text(f.read_text() + 'points: {"": [0, 0, 0]}\n')
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 2 and "points" in err


def test_two_platforms_of_one_name_get_two_junit_suites(tmp_path, capsys):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    one = platform(tmp_path / "a", "  frequency_hz: {min: 0.5}\n", name="p")
    two = platform(tmp_path / "b", "  frequency_hz: {min: 0.5}\n", name="p")
    two = two.rename(two.with_name("q.yaml"))  # same name: p, another file
    junit = tmp_path / "report.xml"
    code, _, err = run_cli(["check", one, two, "--junit", junit], capsys)
    assert code == 0, err
    names = [s.get("name") for s in ET.parse(junit).getroot().iter("testsuite")]
    assert names == ["eli-vib check: p (p.yaml)", "eli-vib check: p (q.yaml)"]


def test_converted_limits_are_echoed_as_written(tmp_path, capsys):
    # VC-D is 6.25 µm/s: 6.25 * 1e-6 is 6.2499999999999995e-06 in binary.
    f = platform(
        tmp_path,
        "  response:\n"
        "    - {point: c, ground: {curve: VC-D, axes: [z]}, criterion: VC-D,"
        " axes: [z]}\n",
    )
    f.write_text(f.read_text() + "points: {c: [1.0, 0.6, 0.3]}\n")
    code, out, err = run_cli(["check", f, "--format", "json"], capsys)
    # a floor at the criterion fails wherever the mounts amplify it (> 1)
    assert code == 1, err
    (ground,) = [c for c in json.loads(out)["checks"] if c["kind"] == "ground"]
    assert ground["limit"] == 6.25e-6  # not 6.2499999999999995e-06
    assert '"limit": 6.25e-6,' in out
