"""The command-line flags of issue 17: pictures, band tables, the report.

Each flag is checked for its wiring: the picture the CLI writes is the one
the API draws with the same options (the same input gives the same SVG
bytes), a bad flag is one line and exit 2, and ``report`` exits as
``check`` does with its file written either way. Drawing is slow, so the
exit-code tests of ``report`` run without matplotlib (each picture is then
a line) and only a few tests draw.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import pytest
from conftest import run_cli as run

from eli_vib import api
from eli_vib.report.html import NO_PICTURE

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
DATA = Path(__file__).resolve().parent / "data"
ELI = CONFIGS / "eli-np-platform.yaml"
PASS = CONFIGS / "limits-pass.yaml"
FAIL = CONFIGS / "limits-fail.yaml"
MACHINE = CONFIGS / "machine-on-mounts.yaml"
RECORD = DATA / "elcentro_chopra.csv"


def quiet(_: str) -> None:
    """A ``note`` that drops the warnings (pytest makes warnings errors)."""


@pytest.fixture
def no_matplotlib(monkeypatch):
    """Make matplotlib impossible to import (as without eli-vib[plot])."""
    for name in [m for m in sys.modules if m.split(".")[0] == "matplotlib"]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "matplotlib", None)


def one_line(err: str) -> str:
    """The single ``error: ...`` line of a bad flag."""
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0]


# --- report: exit codes, the file written either way --------------------------


def test_report_exit_codes_as_check(tmp_path, capsys, no_matplotlib):
    cases = [(PASS, 0), (FAIL, 1)]
    for limits, code in cases:
        out = tmp_path / f"{limits.stem}.html"
        got, _, err = run(["report", ELI, "--limits", limits, "-o", out], capsys)
        verdict = api.check(ELI, limits=limits, note=quiet)
        assert got == code == (0 if verdict.passed else 1)
        text = out.read_text(encoding="utf-8")  # written either way
        assert text.startswith("<!DOCTYPE html>")
        assert NO_PICTURE.replace("'", "&#x27;") in text  # no matplotlib: a line
        if code:
            assert err.splitlines()[-1] == f"FAIL: {verdict.verdict}"
            assert f"FAIL: {verdict.verdict}" in text


def test_report_without_limits_passes_and_says_so(tmp_path, capsys, no_matplotlib):
    out = tmp_path / "r.html"
    code, stdout, _ = run(["report", MACHINE, "-o", out], capsys)
    assert code == 0 and stdout == ""
    assert "No limits to check" in out.read_text(encoding="utf-8")


def test_report_with_a_bad_limits_file_is_written_then_exit_2(
    tmp_path, capsys, no_matplotlib
):
    bad = tmp_path / "bad-limits.yaml"
    bad.write_text("limits:\n  frequency_hz: {min: 5.0, max: 1.0}\n", encoding="utf-8")
    out = tmp_path / "r.html"
    code, _, err = run(["report", ELI, "--limits", bad, "-o", out], capsys)
    assert code == 2
    text = out.read_text(encoding="utf-8")
    first = err.splitlines()[0]
    assert "bad-limits.yaml" in first and first.split(": ", 1)[1][:20] in text
    assert "ERROR: bad input: no checks made" in text  # not a verdict


def test_report_of_a_bad_platform_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("body: {mass: -1}\n", encoding="utf-8")
    out = tmp_path / "r.html"
    code, _, err = run(["report", bad, "-o", out], capsys)
    assert code == 2 and err.startswith(str(bad)) and not out.exists()


def test_report_output_equal_to_an_input_is_refused(tmp_path, capsys):
    limits = tmp_path / "limits.html"  # a limits file with a report's name
    shutil.copy(PASS, limits)
    before = limits.read_bytes()
    code, _, err = run(["report", ELI, "--limits", limits, "-o", limits], capsys)
    assert code == 2 and "is an input file" in one_line(err)
    assert limits.read_bytes() == before


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["-o", "review.pdf"], "--output review.pdf: the file name must end in .html"),
        (["-o", str(ELI)], "the file name must end in .html"),
        ([], "Missing option '--output' / '-o'"),
    ],
)
def test_report_bad_output_names(args, message, capsys):
    code, _, err = run(["report", ELI, *args], capsys)
    assert code == 2 and message in one_line(err)


# --- bad plot flags: one line, exit 2, before any work -------------------------


@pytest.mark.parametrize(
    "args",
    [
        ["check", ELI, "--limits", PASS],
        ["modal", ELI],
        ["seismic", ELI],
        ["spectrum", RECORD, "--units", "g"],
        ["sweep", ELI, "--base", "Z"],
    ],
    ids=["check", "modal", "seismic", "spectrum", "sweep"],
)
def test_plot_with_a_wrong_suffix(args, tmp_path, capsys):
    bad = tmp_path / "out.pdf"
    code, out, err = run([*args, "--plot", bad], capsys)
    assert code == 2 and out == "" and not bad.exists()
    assert (
        one_line(err) == f"error: --plot {bad}: the file name must end in .png or .svg"
    )


@pytest.mark.parametrize(
    ("args", "flag"),
    [
        (["sweep", ELI, "--base", "Z", "--plot-what", "points"], "--plot-what"),
        (["sweep", ELI, "--base", "Z", "--phase"], "--phase"),
        (
            ["simulate", ELI, "--initial", "Z=0.01", "--plot-what", "supports"],
            "--plot-what",
        ),
    ],
)
def test_plot_options_without_plot_are_refused(args, flag, capsys):
    code, out, err = run(args, capsys)
    assert code == 2 and out == ""
    assert one_line(err) == f"error: {flag} needs --plot FILE"


def test_plot_equal_to_the_platform_is_refused(tmp_path, capsys):
    platform = tmp_path / "p.svg"  # a platform file with a picture's name
    shutil.copy(ELI, platform)
    before = platform.read_bytes()
    code, _, err = run(["modal", platform, "--plot", platform], capsys)
    assert code == 2 and "is an input file" in one_line(err)
    assert platform.read_bytes() == before


# --- the pictures: the API's figure with the flags' options ---------------------


def svg_of(fig) -> str:
    from eli_vib.report.figures import svg_text

    return svg_text(fig)


def test_modal_plot_is_the_mode_shapes(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "modes.svg"
    code, stdout, _ = run(["modal", ELI, "--plot", out], capsys)
    assert code == 0 and "Rigid-body modes" in stdout  # the table as well
    expected = svg_of(api.modal(ELI, note=quiet).figure())
    assert out.read_text(encoding="utf-8").endswith(expected)


def test_sweep_plot_what_and_phase_reach_the_figure(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "points.svg"
    args = ["sweep", ELI, "--base", "Z", "--points", "40"]
    code, _, _ = run([*args, "--plot", out, "--plot-what", "points", "--phase"], capsys)
    assert code == 0
    run_ = api.sweep(ELI, base="Z", points=40, note=quiet)
    text = out.read_text(encoding="utf-8")
    assert text.endswith(svg_of(run_.figure(what="points", phase=True)))
    assert not text.endswith(svg_of(run_.figure()))  # not the default picture


def test_check_plot_of_several_platforms_names_one_picture_each(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    second = tmp_path / "second-platform.yaml"
    shutil.copy(ELI, second)
    out = tmp_path / "chk.png"
    args = ["check", ELI, second, "--limits", PASS, "--plot", out]
    code, _, err = run(args, capsys)
    assert code == 0, err
    names = api.check([ELI, second], limits=PASS, note=quiet).plot_paths(out)
    assert [Path(n).name for n in names] == [
        "chk-eli-np-platform.png",
        "chk-second-platform.png",
    ]
    for name in names:
        assert Path(name).read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    assert not out.exists()  # FILE itself only names them


def test_check_bands_shows_every_response_limits_band_table(capsys):
    args = ["check", ELI, "--limits", PASS]
    _, plain, _ = run(args, capsys)
    code, banded, _ = run([*args, "--bands"], capsys)
    assert code == 0
    assert "governing" not in plain  # a passing limit: no band table by default
    doc = json.loads(api.check(ELI, limits=PASS, note=quiet).to_json())
    ground = [c for c in doc["checks"] if c.get("bands")]
    assert ground and banded.count("governing") == len(ground)


def test_spectrum_code_options_and_platform(capsys):
    args = ["spectrum", RECORD, "--units", "g", "--periods", "0.1:4:8", "--format",
            "json", "--code", "EC8", "--ag", "0.3g", "--type", "1", "--ground", "B",
            "--platform", ELI]  # fmt: skip
    code, out, err = run(args, capsys)
    assert code == 0, err
    doc = json.loads(out)
    assert "code_psa" in doc
    frequencies = api.modal(ELI, note=quiet).frequencies_hz
    periods = sorted(1.0 / f for f in frequencies)  # independent: T = 1/f
    assert sorted(doc["platform_periods_s"]) == pytest.approx(periods, rel=1e-12)


def test_spectrum_code_options_are_seismics():
    # one option table: the same flags with the same help in both commands
    from eli_vib.cli.commands import CODE, SEISMIC, SPECTRUM

    for option in CODE:
        assert option in SEISMIC and option in SPECTRUM


def test_report_lists_the_records_it_read_with_their_sha256(
    tmp_path, capsys, no_matplotlib
):
    import hashlib

    record = DATA / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
    platform = tmp_path / "with-record.yaml"
    text = MACHINE.read_text(encoding="utf-8")
    extra = (
        f"simulate:\n  ground:\n    - {{file: '{record}', axis: X}}\n  duration: 2\n"
    )
    platform.write_text(text + extra, encoding="utf-8")
    out = tmp_path / "r.html"
    code, _, err = run(["report", platform, "-o", out], capsys)
    assert code == 0, err
    page = out.read_text(encoding="utf-8")
    assert hashlib.sha256(record.read_bytes()).hexdigest() in page  # independent
    assert hashlib.sha256(platform.read_bytes()).hexdigest() in page
    assert '<section id="simulate">' in page


def test_report_never_replaces_a_users_html_file(tmp_path, capsys, no_matplotlib):
    mine = tmp_path / "notes.html"
    mine.write_text("<!DOCTYPE html><p>my notes</p>\n", encoding="utf-8")
    code, _, err = run(["report", MACHINE, "-o", mine], capsys)
    assert code == 2 and "refusing to replace it" in one_line(err)
    assert mine.read_text(encoding="utf-8") == "<!DOCTYPE html><p>my notes</p>\n"


def test_report_replaces_an_earlier_report(tmp_path, capsys, no_matplotlib):
    out = tmp_path / "r.html"
    assert run(["report", MACHINE, "-o", out], capsys)[0] == 0
    code, _, err = run(["report", MACHINE, "-o", out], capsys)
    assert code == 0, err


def test_report_of_an_unstable_platform_says_what_it_could_not_make(
    tmp_path, capsys, no_matplotlib
):
    # the tall table tips over: no sweep and no seismic response, the rest is
    # reported and the checks decide the exit code
    platform = tmp_path / "tall.yaml"
    text = (CONFIGS / "tall-table.yaml").read_text(encoding="utf-8")
    extra = (
        "excitations:\n  - {kind: force, direction: z, amplitude: 500, phase: 0}\n"
        "seismic:\n  spectrum: {code: EC8, ag: 0.2g, ground: B}\n"
    )
    platform.write_text(text + extra, encoding="utf-8")
    out = tmp_path / "r.html"
    code, _, err = run(["report", platform, "-o", out], capsys)
    verdict = api.check(platform, note=quiet)
    assert code == 1 and err.splitlines()[-1] == f"FAIL: {verdict.verdict}"
    page = out.read_text(encoding="utf-8")
    for section in ("response", "seismic"):
        body = page.split(f'<section id="{section}">', 1)[1].split("</section>", 1)[0]
        assert "Not made: the platform is statically unstable" in body
        # and said on stderr, once, as a warning (the report is still written)
        said = [line for line in err.splitlines() if f"report's {section} sec" in line]
        assert len(said) == 1 and said[0].startswith("warning: ")
        assert "not made: the platform is statically unstable" in said[0]
