"""Outputs never replace an input, and small files cannot ask for unbounded work."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from conftest import run_cli

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
ELI = CONFIGS / "eli-np-platform.yaml"


def test_stdin_is_an_input_that_output_must_not_replace(tmp_path, capsys, monkeypatch):
    f = tmp_path / "p.yaml"
    shutil.copy(ELI, f)
    before = f.read_bytes()
    with f.open("rb") as fh:

        class Stdin:
            buffer = fh

            def fileno(self):
                return fh.fileno()

        monkeypatch.setattr("sys.stdin", Stdin())
        code, _, err = run_cli(["modal", "-", "--output", f], capsys)
    assert code == 2
    assert (
        err
        == f"error: --output {f} is an input file (<stdin>); refusing to overwrite it\n"
    )
    assert f.read_bytes() == before


def test_a_spectrum_read_by_the_limits_is_never_the_junit_file(tmp_path, capsys):
    shutil.copy(CONFIGS / "ground-site.csv", tmp_path)
    csv = tmp_path / "ground-site.csv"
    before = csv.read_bytes()
    limits = tmp_path / "l.yaml"
    limits.write_text(
        "response:\n"
        "  - {point: laser_head, ground: {spectrum: ground-site.csv}, criterion: VC-C}\n"
        "  - {point: nowhere, ground: {spectrum: ground-site.csv}, criterion: VC-C}\n"
    )
    code, _, err = run_cli(["check", ELI, "--limits", limits, "--junit", csv], capsys)
    assert code == 2
    assert "unknown point 'nowhere'" in err
    assert csv.read_bytes() == before  # the input error did not go into it


def test_plot_and_output_are_checked_before_anything_is_written(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    same = tmp_path / "x.svg"
    code, _, err = run_cli(
        ["sweep", ELI, "--base", "Z", "--points", "50", "--plot", same, "-o", same],
        capsys,
    )
    assert code == 2 and not same.exists()
    assert err == f"error: --plot {same} is also the --output file; give two files\n"


def test_plot_never_replaces_the_platform(tmp_path, capsys):
    f = tmp_path / "p.svg"  # a platform file that happens to end in .svg
    f.write_text(ELI.read_text())
    before = f.read_bytes()
    code, _, err = run_cli(
        ["sweep", f, "--base", "Z", "--points", "50", "--plot", f], capsys
    )
    assert code == 2 and f.read_bytes() == before
    assert "is an input file" in err


def test_an_output_path_ending_in_a_slash_is_a_directory(tmp_path, capsys):
    code, _, err = run_cli(["modal", ELI, "--output", f"{tmp_path}/newdir/"], capsys)
    assert code == 2 and not (tmp_path / "newdir").exists()
    assert err == f"error: --output {tmp_path}/newdir/ is a directory\n"


def test_a_sweep_larger_than_max_output_is_refused_before_computing(capsys):
    code, out, err = run_cli(
        [
            "sweep",
            ELI,
            "--base",
            "Z",
            "--points",
            "200000",
            "--format",
            "json",
            "--max-output",
            "10M",
        ],
        capsys,
    )
    assert code == 2 and out == ""
    # 200,006 frequencies x (1 + 12 + 12 + 3 points x 15) numbers x 20 bytes
    assert err == (
        "error: the json output would be about 280 MB, more than --max-output 10M: "
        "use fewer --points or named points (or raise --max-output)\n"
    )


def test_ten_thousand_errors_print_a_few_lines(tmp_path, capsys):
    limits = tmp_path / "l.yaml"
    limits.write_text(
        "avoid:\n"
        + "".join(
            f"  - {{name: m{i}, frequency_hz: 5, margin: 5}}\n" for i in range(10_000)
        )
    )
    code, _, err = run_cli(["check", ELI, "--limits", limits], capsys)
    lines = err.splitlines()
    assert code == 2 and len(lines) == 20
    assert lines[-1] == "... and 9,981 more"
    assert lines[0] == f"{limits}:2:41: avoid[0].margin: must be < 1 (got 5)"


def test_a_crash_is_never_a_verdict(capsys, monkeypatch):
    def boom(design):
        raise RuntimeError("simulated\nfailure")

    monkeypatch.setattr("eli_vib.analysis.modal.modal", boom)
    code, out, err = run_cli(["modal", ELI], capsys)
    assert code == 2 and out == ""  # 1 would read as "design failed" in CI
    assert err == (
        "internal error: RuntimeError: simulated failure; please report it with the "
        "input that caused it\n"
    )


def test_control_characters_from_the_file_are_escaped(tmp_path, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(
        'body: {mass: 1, radii_of_gyration: {x: 1, y: 1, z: 1}, "a\\x1b]0;t\\x07": 1}\n'
    )
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 2
    assert "\x1b" not in err and "\x07" not in err
    assert "unknown key 'a\\x1b]0;t\\x07'" in err


# --- outputs replace only empty files and earlier outputs of their kind --------

AT2 = Path(__file__).resolve().parent / "data" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"


def test_junit_never_replaces_a_spectrum_that_bad_limits_name(tmp_path, capsys):
    # The typo stops the reading before ground-site.csv is read: the file is
    # not registered as an input, yet it is the user's measured spectrum.
    shutil.copy(CONFIGS / "ground-site.csv", tmp_path)
    csv = tmp_path / "ground-site.csv"
    before = csv.read_bytes()
    limits = tmp_path / "bad.yaml"
    limits.write_text(
        "respons:\n"
        "  - {point: laser_head, ground: {spectrum: ground-site.csv}, criterion: VC-C}\n"
    )
    code, _, err = run_cli(["check", ELI, "--limits", limits, "--junit", csv], capsys)
    assert code == 2 and "unknown key 'respons'" in err
    assert csv.read_bytes() == before
    # the same run to the console says why the report was not written there
    valid = tmp_path / "l.yaml"
    valid.write_text("frequency_hz: {min: 0.5}\n")
    code, _, err = run_cli(["check", ELI, "--limits", valid, "--junit", csv], capsys)
    assert code == 2 and csv.read_bytes() == before
    assert err == (
        f"error: --junit {csv} exists and is not an earlier eli-vib JUnit report; "
        "refusing to replace it (remove it first)\n"
    )


def test_junit_never_replaces_a_record_the_platform_names(tmp_path, capsys):
    record = tmp_path / "quake.AT2"
    shutil.copy(AT2, record)
    before = record.read_bytes()
    p = tmp_path / "p.yaml"
    p.write_text(
        ELI.read_text().replace(
            "spectrum: {code: P100, ag: 0.30g, TC: 1.6}",
            "spectrum: {code: record, file: quake.AT2}",
        )
        + "limits: {frequency_hz: {min: 0.5, maxx: 9}}\n"  # the typo
    )
    code, _, err = run_cli(["check", p, "--junit", record], capsys)
    assert code == 2 and "maxx" in err
    assert record.read_bytes() == before


def test_output_never_replaces_a_user_file_that_is_no_output(tmp_path, capsys):
    notes = tmp_path / "notes.txt"
    notes.write_text("measured on site, 3 May\n")
    code, out, err = run_cli(["modal", ELI, "-o", notes], capsys)
    assert code == 2 and out == ""
    assert err == (
        f"error: --output {notes} exists and is not an earlier eli-vib output; "
        "refusing to replace it (remove it first)\n"
    )
    assert notes.read_text() == "measured on site, 3 May\n"
    empty = tmp_path / "empty.txt"  # an empty file holds nothing to lose
    empty.touch()
    assert run_cli(["modal", ELI, "-o", empty], capsys)[0] == 0
    assert empty.read_text().startswith("ELI-NP-scale platform")


def test_an_earlier_table_is_not_a_junit_report(tmp_path, capsys):
    lim = CONFIGS / "limits-pass.yaml"
    table = tmp_path / "r.txt"
    assert run_cli(["check", ELI, "--limits", lim, "-o", table], capsys)[0] == 0
    before = table.read_bytes()
    code, _, err = run_cli(["check", ELI, "--limits", lim, "--junit", table], capsys)
    assert code == 2 and "not an earlier eli-vib JUnit report" in err
    assert table.read_bytes() == before


SIMPLE = ["--points", "20"]
RERUNS = [
    (["modal", ELI], ["table", "json"]),
    (["modal", ELI, "--sensitivity"], ["table", "json"]),
    (["sweep", ELI, "--base", "Z", *SIMPLE], ["table", "json", "csv"]),
    (["check", ELI, "--limits", CONFIGS / "limits-pass.yaml"], ["table", "json"]),
    (["check", ELI, "--limits", CONFIGS / "limits-fail.yaml"], ["table", "junit"]),
    (
        ["check", ELI, CONFIGS / "machine-on-mounts.yaml"],  # all bad input
        ["table", "json", "junit"],
    ),
    (["simulate", ELI, "--initial", "Z=0.01", "--duration", "1"], ["table", "csv"]),
    (["simulate", ELI, "--ground", AT2], ["json"]),
    (["spectrum", AT2, "--periods", "0.5,1"], ["table", "json", "csv"]),
    (["seismic", ELI], ["table", "json", "csv"]),
    (
        ["study", ELI, "--vary", "supports.symmetric.stiffness.z=5e8:3e9:3"],
        ["table", "json", "csv"],
    ),
    (
        ["study", ELI, "--tolerance", "body.mass=±5%", "--samples", "16"],
        ["table", "json"],
    ),
]


@pytest.mark.parametrize(
    ("args", "fmt"),
    [(a, f) for a, formats in RERUNS for f in formats],
    ids=lambda x: x if isinstance(x, str) else str(x[0]),
)
def test_every_output_may_be_replaced_by_the_next_run(args, fmt, tmp_path, capsys):
    out = tmp_path / "out"
    first, _, err = run_cli([*args, "--format", fmt, "-o", out], capsys)
    assert out.stat().st_size > 0, err
    again, _, err = run_cli([*args, "--format", fmt, "-o", out], capsys)
    assert again == first and "refusing" not in err


def test_tune_output_replaces_its_earlier_file_only(tmp_path, capsys):
    lim = tmp_path / "l.yaml"
    lim.write_text("modes:\n  - {label: Z, min: 1.4, max: 2.0}\n")
    args = ["tune", ELI, "--limits", lim, "--free"]
    free = "supports.symmetric.stiffness.z=5e8:3e9"
    tuned = tmp_path / "tuned.yaml"
    assert run_cli([*args, free, "-o", tuned], capsys)[0] == 0
    assert run_cli([*args, free, "--seed", "3", "-o", tuned], capsys)[0] == 0
    # another platform file (other words, not only other numbers) is kept
    other = tmp_path / "other.yaml"
    other.write_text(ELI.read_text().replace("illustrative", "my design"))
    before = other.read_bytes()
    code, _, err = run_cli([*args, free, "-o", other], capsys)
    assert code == 2 and other.read_bytes() == before
    assert "is not an earlier eli-vib output" in err
    # a variant of the platform (a tune output) is no place for a table
    code, _, err = run_cli(["modal", ELI, "-o", tuned], capsys)
    assert code == 2 and "is not an earlier eli-vib output" in err
    assert tuned.read_text().startswith(ELI.read_text()[:40])
