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
