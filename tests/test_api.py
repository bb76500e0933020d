"""The Python API (``eli_vib.api``, re-exported from ``eli_vib``) against the CLI.

Each function is called from Python, without click, on the bundled configs;
its numbers must be the CLI's JSON numbers (the same computation reached by
two callers: ``rel=1e-12`` only absorbs the JSON's shortest round-trip repr,
which is exact, so any real difference fails). The contract of the README's
tour (``load``, ``modal(...).frequencies_hz``, ``check(...).passed``) is
fixed and tested first.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from conftest import CONFIGS, ROOT, run_cli

import eli_vib
from eli_vib.design import Design
from eli_vib.errors import EliVibWarning, InputError, UsageError

ELI = str(CONFIGS / "eli-np-platform.yaml")
MACHINE = str(CONFIGS / "machine-on-mounts.yaml")
PASS = str(CONFIGS / "limits-pass.yaml")
FAIL = str(CONFIGS / "limits-fail.yaml")
UP = str(ROOT / "tests" / "data" / "RSN6_IMPVALL.I_I-ELC-UP.AT2")
CHOPRA = str(ROOT / "tests" / "data" / "elcentro_chopra.csv")
SAME = 1e-12  # the same numbers through JSON (see the module docstring)


def cli_json(capsys, *args) -> dict:
    code, out, err = run_cli([*args, "--format", "json"], capsys)
    assert code in (0, 1), err  # 1: a check that fails is still a document
    return json.loads(out)


def test_the_readme_contract():
    design = eli_vib.load(ELI)
    assert isinstance(design, Design)
    result = eli_vib.modal(design)
    f = result.frequencies_hz
    assert isinstance(f, np.ndarray) and f.shape == (6,)
    assert np.all(np.diff(f) >= 0)  # ascending
    assert np.array_equal(eli_vib.modal(ELI).frequencies_hz, f)  # path or Design
    verdict = eli_vib.check([ELI], limits=PASS)
    assert verdict.passed is True


def test_modal_is_the_cli_json(capsys):
    doc = cli_json(capsys, "modal", ELI)
    run = eli_vib.modal(ELI)
    assert run.frequencies_hz == pytest.approx(
        [m["frequency_hz"] for m in doc["modes"]], rel=SAME
    )
    assert run.source == doc["source"] == ELI
    assert json.loads(run.to_json()) == doc  # the same document, key for key


def test_modal_sensitivity_needs_the_file():
    design = eli_vib.load(ELI)
    with pytest.raises(UsageError, match="need the platform file"):
        eli_vib.modal(design, sensitivity=True)
    run = eli_vib.modal(ELI, sensitivity=True, note=[].append)
    assert run.sensitivity is not None


def test_check_passes_and_fails_without_raising(capsys):
    doc = cli_json(capsys, "check", ELI, "--limits", FAIL)
    verdict = eli_vib.check(ELI, limits=FAIL, note=[].append)
    assert verdict.passed is False and doc["passed"] is False
    assert verdict.error is None
    results = verdict.reports[0].results
    assert [r.name for r in results] == [c["name"] for c in doc["checks"]]
    assert [r.value for r in results] == pytest.approx(
        [c["value"] for c in doc["checks"]], rel=SAME
    )
    failed = sum(not c["passed"] for c in doc["checks"])
    assert verdict.verdict == f"{failed} of {len(doc['checks'])} checks failed"


def test_check_keeps_a_bad_file_in_its_report(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("body: {mass: -1}\n")
    verdict = eli_vib.check([ELI, str(bad)], limits=PASS)
    assert verdict.passed is False
    assert [r.status for r in verdict.reports] == ["PASS", "ERROR"]
    assert isinstance(verdict.error, InputError)
    assert all(line.startswith(str(bad)) for line in verdict.error.lines)


def test_sweep_is_the_cli_json(capsys):
    doc = cli_json(capsys, "sweep", ELI, "--base", "Z", "--points", "50")
    run = eli_vib.sweep(ELI, base="Z", points=50)
    r = run.result
    assert r.frequency_hz == pytest.approx(doc["frequency_hz"], rel=SAME)
    assert np.abs(r.response[:, 2]) == pytest.approx(
        doc["response"]["Z"]["amplitude"], rel=SAME
    )
    assert [p.frequency_hz for p in r.peaks] == pytest.approx(
        [p["frequency_hz"] for p in doc["peaks"]], rel=SAME
    )


def test_sweep_refuses_a_large_output_before_computing():
    with pytest.raises(UsageError, match="more than --max-output 1k"):
        eli_vib.sweep(ELI, base="Z", max_output="1k", fmt="json")


def test_simulate_is_the_cli_json(capsys):
    doc = cli_json(capsys, "simulate", ELI, "--ground", UP, "--ground-axis", "Z")
    run = eli_vib.simulate(ELI, grounds=[UP], axes=["Z"], history=False)
    peak = run.result.response.displacement
    z = doc["peaks"]["relative_displacement"]["Z"]
    assert float(np.asarray(peak.peak)[2]) == pytest.approx(z["value"], rel=SAME)
    assert float(np.asarray(peak.time_s)[2]) == pytest.approx(z["time_s"], rel=SAME)


def test_spectrum_is_the_cli_json(capsys):
    doc = cli_json(capsys, "spectrum", CHOPRA, "--periods", "0.5,1,2")
    run = eli_vib.spectrum(CHOPRA, periods=[0.5, 1, 2], note=[].append)
    assert run.result.spectrum.sd_m == pytest.approx(np.array(doc["sd_m"]), rel=SAME)


def test_seismic_is_the_cli_json(capsys):
    doc = cli_json(capsys, "seismic", ELI)
    run = eli_vib.seismic(ELI)
    shear = run.result.base_shear_n
    assert list(shear) == pytest.approx(list(doc["base_shear_n"].values()), rel=SAME)


def test_study_is_the_cli_json(capsys):
    vary = "supports.symmetric.stiffness.z=1e9:2e9:3"
    doc = cli_json(capsys, "study", ELI, "--vary", vary, "--limits", PASS)
    run = eli_vib.study(ELI, vary=[vary], limits=PASS)
    r = run.result
    assert r.frequency_hz == pytest.approx(
        np.array([c["frequency_hz"] for c in doc["cases"]]), rel=SAME
    )
    assert [bool(p) for p in r.case_passed] == [c["passed"] for c in doc["cases"]]


def test_tune_is_the_cli_json(capsys):
    free = "supports[*].stiffness.z=5e5:3e6"
    limits = str(CONFIGS / "limits-machine.yaml")
    doc = cli_json(capsys, "tune", MACHINE, "--limits", limits, "--free", free)
    run = eli_vib.tune(MACHINE, limits=limits, free=[free], note=[].append)
    assert run.payload["passed"] == doc["passed"] == run.passed
    assert run.chosen == pytest.approx([f["after"] for f in doc["free"]], rel=SAME)


def test_a_warning_goes_to_note_or_to_python_warnings(tmp_path):
    record = tmp_path / "a.csv"  # a header without a unit: read in m/s2, warned
    record.write_text("t,a\n0,0\n0.01,0.1\n0.02,0\n0.03,-0.1\n0.04,0\n")
    seen: list[str] = []
    eli_vib.spectrum(record, periods="1", note=seen.append)
    assert seen == [
        f"warning: {record}: the file does not say its unit: read in m/s2 (peak "
        "0.1 m/s2); give --units g if the values are in g"
    ]
    with pytest.warns(EliVibWarning) as caught:
        eli_vib.spectrum(record, periods="1")
    assert [str(w.message) for w in caught] == seen


def test_errors_are_the_cli_errors(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("body: {mass: -1}\n")
    with pytest.raises(InputError) as info:
        eli_vib.load(str(bad))
    assert info.value.lines[0].startswith(f"{bad}:")
    with pytest.raises(UsageError, match="--seed"):
        eli_vib.study(ELI, vary=["body.mass=1:2:2"], seed=-1)


def test_the_api_needs_no_click():
    code = (
        "import sys, eli_vib; eli_vib.modal(sys.argv[1]); "
        "eli_vib.check([sys.argv[1]], limits=sys.argv[2]); "
        "print('click' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, ELI, PASS],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
    ).stdout
    assert out.split() == ["False"]


def test_the_examples_of_docs_api_run(monkeypatch, capsys):
    # every ```python block of docs/api.md, in order, in one namespace
    text = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    blocks = [b.split("```", 1)[0] for b in text.split("```python\n")[1:]]
    assert len(blocks) >= 2
    monkeypatch.chdir(ROOT)  # the examples name configs/ relative to the checkout
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, "docs/api.md", "exec"), namespace)
    assert namespace["verdict"].passed is True
    assert namespace["result"].frequencies_hz.shape == (6,)
    # the study's table: five stiffnesses, the softest failing the static limit
    out = capsys.readouterr().out.splitlines()
    rows = [line for line in out if line.startswith("k_z = ")]
    assert len(rows) == 5 and rows[0].endswith("FAIL")


@pytest.mark.parametrize(
    ("call", "command"),
    [
        (lambda d: eli_vib.check(d, limits=PASS), "check"),
        (lambda d: eli_vib.study(d, vary=["body.mass=5e7:6e7:2"]), "study"),
        (lambda d: eli_vib.tune(d, free=["body.mass=5e7:6e7"]), "tune"),
    ],
)
def test_a_design_where_the_file_is_needed_is_refused(call, command):
    # never the default file in its place: these read numbers by their place
    with pytest.raises(UsageError, match=f"{command} reads the platform file"):
        call(eli_vib.load(ELI))
