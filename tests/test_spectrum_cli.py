"""eli-vib spectrum: the command over the record readers and the exact oscillators."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import run_cli

DATA = Path(__file__).resolve().parent / "data"
AT2 = DATA / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
CHOPRA = DATA / "elcentro_chopra.csv"


def test_json_contract_and_book_values(capsys):
    code, out, err = run_cli(
        [
            "spectrum",
            CHOPRA,
            "--damping",
            "0.02",
            "--periods",
            "0.5,1,2",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert {"periods_s", "damping", "sd_m", "psa_m_s2", "pga_m_s2"} <= set(doc)
    assert doc["periods_s"] == [0.5, 1.0, 2.0] and doc["damping"] == [0.02]
    # Chopra, Dynamics of Structures, Fig. 6.4.1 (El Centro N-S, 2 %):
    # D = 2.67, 5.97, 7.47 in; the book prints three digits (0.01 in) of the
    # peaks at the record's samples (dt = 0.02 s). The command reads the
    # continuous peak, which is above by at most 1 - cos(pi / N) at N steps
    # per period (0.8 % at T = 0.5 s: 2.687 in); 0.02 in covers both.
    inches = [d / 0.0254 for d in doc["sd_m"][0]]
    assert inches == pytest.approx([2.67, 5.97, 7.47], abs=0.02)
    assert inches[0] > 2.68  # not the samples' 2.674 in
    assert doc["pga_m_s2"] / 9.80665 == pytest.approx(0.319, abs=5e-4)  # 0.319 g


def test_table_and_csv(capsys):
    code, out, _ = run_cli(["spectrum", AT2, "--damping", "2%,5%"], capsys)
    assert code == 0
    assert out.startswith("Imperial Valley-02, 5/19/1940, El Centro Array #9, 180")
    assert "PSA 2%" in out and "PSA 5%" in out
    code, out, _ = run_cli(
        ["spectrum", AT2, "--format", "csv", "--periods", "0.1:1:5"], capsys
    )
    assert code == 0 and len(out.splitlines()) == 6  # header and five periods


def test_a_csv_without_units_is_read_as_m_s2_with_a_warning(tmp_path, capsys):
    f = tmp_path / "r.csv"
    f.write_text("time,acc\n0,0\n0.01,0.2\n0.02,-0.1\n0.03,0\n")
    code, _, err = run_cli(["spectrum", f, "--periods", "0.5"], capsys)
    assert code == 0
    assert err.startswith(f"warning: {f}: the file does not say its unit: read in m/s2")
    code, _, err = run_cli(["spectrum", f, "--periods", "0.5", "--units", "g"], capsys)
    assert code == 0 and "does not say its unit" not in err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--damping", "5"], "for 5 % write 0.05 or 5%"),
        (["--periods", "1:0.1:5"], "--periods"),
        (
            ["--resample", "-1"],
            "error: --resample -1: not auto or a positive time step [s]",
        ),
    ],
)
def test_bad_options_are_usage_errors(capsys, args, message):
    code, out, err = run_cli(["spectrum", AT2, *args], capsys)
    assert code == 2 and out == ""
    assert message in err


def test_a_bad_record_is_a_positioned_input_error(tmp_path, capsys):
    f = tmp_path / "r.AT2"
    lines = AT2.read_text().splitlines()
    lines[3] = lines[3].replace("5372", "5373")  # NPTS disagrees with the values
    f.write_text("\n".join(lines) + "\n")
    code, out, err = run_cli(["spectrum", f], capsys)
    assert code == 2 and out == ""
    assert err.startswith(f"{f}:4:")


def test_the_units_warning_is_in_the_json_too(tmp_path, capsys):
    f = tmp_path / "r.csv"
    f.write_text("time,acc\n0,0\n0.01,0.2\n0.02,-0.1\n0.03,0\n")
    code, out, _ = run_cli(
        ["spectrum", f, "--periods", "0.5", "--format", "json"], capsys
    )
    assert code == 0
    assert any("does not say its unit" in w for w in json.loads(out)["warnings"])
