"""What the commands decide before and around the physics (issue 15, sections 4-5).

A study never passes a limit it did not evaluate; no valid case is an error;
seeds and cluster addresses are checked before any work; a failed design
says ``FAIL:`` (exit 1), bad input ``error:`` (exit 2); ``simulate`` and
``study`` refuse an output above ``--max-output`` before building it.
"""

from __future__ import annotations

import json
import time

import pytest
from conftest import CONFIGS, ROOT, run_cli

import eli_vib
from eli_vib.analysis.distributed import scheduler_address
from eli_vib.api._simulate import _history_bytes

ELI = str(CONFIGS / "eli-np-platform.yaml")  # has a seismic: section
MACHINE = str(CONFIGS / "machine-on-mounts.yaml")  # has none
UP = str(ROOT / "tests" / "data" / "RSN6_IMPVALL.I_I-ELC-UP.AT2")
STROKE = "seismic:\n  stroke: {max: 1.0e-4}\n"


def test_study_refuses_seismic_limits_as_check_does(tmp_path, capsys):
    limits = tmp_path / "seismic.yaml"
    limits.write_text(STROKE)
    line = (
        f"{limits}:2:3: seismic: seismic limits need the platform's seismic: "
        "section (the design spectrum: code, ground, ag)\n"
    )
    code, _, err = run_cli(["check", MACHINE, "--limits", limits], capsys)
    assert (code, err) == (2, line)
    vary = "supports[*].stiffness.z=1e6:2e6:3"
    code, out, err = run_cli(
        ["study", MACHINE, "--vary", vary, "--limits", limits], capsys
    )
    assert (code, out, err) == (2, "", line)


def test_a_small_study_evaluates_its_seismic_limits(tmp_path, capsys):
    # ELI's supports stroke about 0.13 m in its P100 case (check says so):
    # every case fails a 0.1 mm limit, and no note blames the study's size
    limits = tmp_path / "seismic.yaml"
    limits.write_text(STROKE)
    vary = "supports.symmetric.stiffness.z=1e9:2e9:3"
    args = ["study", ELI, "--vary", vary, "--limits", limits, "--format", "json"]
    code, out, err = run_cli(args, capsys)
    doc = json.loads(out)
    assert code == 0 and "1,000" not in err
    assert doc["not_evaluated"] == []
    assert [c["passed"] for c in doc["cases"]] == [False] * 3
    assert all(
        "seismic: support stroke (any axis)" in c["failed"] for c in doc["cases"]
    )


def test_no_valid_case_is_one_line_and_exit_2(capsys):
    # sigma 1e20 kg: a sample is a mass in (0, 1e12] kg only if |z| < 1e-8,
    # which no sampler draws in four tries
    args = ["study", MACHINE, "--tolerance", "body.mass=normal:1e20"]
    code, out, err = run_cli([*args, "--samples", 4, "--on-invalid", "skip"], capsys)
    assert code == 2 and out == ""
    assert len(err.splitlines()) == 1
    assert err.startswith("error: no valid case: none of the 4 cases makes a platform;")


@pytest.mark.parametrize("seed", ["-1", "4294967296"])
@pytest.mark.parametrize("command", ["study", "tune"])
def test_a_seed_outside_32_bits_is_a_usage_error(command, seed, capsys):
    option = (
        ["--vary", "body.mass=1:2:2"]
        if command == "study"
        else ["--free", "body.mass=1:2"]
    )
    code, out, err = run_cli([command, ELI, *option, "--seed", seed], capsys)
    assert code == 2 and out == ""
    assert (
        f"Invalid value for '--seed': {seed} is not in the range 0<=x<=4294967295"
        in err
    )


def test_the_largest_seed_is_accepted(capsys):
    args = ["study", MACHINE, "--tolerance", "body.mass=±5%", "--samples", 4]
    code, _, err = run_cli([*args, "--seed", 2**32 - 1], capsys)
    assert code == 0, err


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (
            ["--scheduler", "tcp://127.0.0.1:8786", "--workers", "2"],
            "--scheduler and --workers: give one (a cluster, or a local one)",
        ),
        (
            ["--scheduler", "tcp://127.0.0.1:99999"],
            "--scheduler tcp://127.0.0.1:99999: port 99999 out of range (1 to 65535)",
        ),
        (
            ["--scheduler", "127.0.0.1"],
            "--scheduler 127.0.0.1: not an address: give tcp://HOST:PORT",
        ),
        (
            ["--scheduler", "http://127.0.0.1:8786"],
            "--scheduler http://127.0.0.1:8786: unknown protocol 'http': give "
            "tcp://HOST:PORT",
        ),
    ],
)
def test_a_cluster_option_is_refused_at_once(options, message, capsys):
    start = time.monotonic()
    code, out, err = run_cli(
        ["study", ELI, "--vary", "body.mass=1e7:2e7:2", *options], capsys
    )
    # refused before any connection: far below the 10 s time-out of a connection
    assert time.monotonic() - start < 5
    assert (code, out, err) == (2, "", f"error: {message}\n")


@pytest.mark.parametrize(
    ("text", "address"),
    [
        ("tcp://127.0.0.1:8786", "tcp://127.0.0.1:8786"),
        ("127.0.0.1:8786", "tcp://127.0.0.1:8786"),
        ("TLS://node-3:1", "tls://node-3:1"),
        ("tcp://[::1]:65535", "tcp://[::1]:65535"),
    ],
)
def test_a_scheduler_address_is_kept(text, address):
    assert scheduler_address(text) == address


def test_a_failed_design_says_fail_and_bad_input_says_error(tmp_path, capsys):
    code, _, err = run_cli(
        ["check", ELI, "--limits", CONFIGS / "limits-fail.yaml"], capsys
    )
    assert code == 1 and err.startswith("FAIL: ") and "error" not in err
    bad = tmp_path / "bad.yaml"
    bad.write_text("avoid: []\n")
    code, _, err = run_cli(["check", ELI, "--limits", bad], capsys)
    assert code == 2 and "FAIL" not in err


def test_simulate_refuses_a_large_history_before_running(tmp_path, capsys):
    out = tmp_path / "h.json"
    args = ["simulate", MACHINE, "--ground", UP, "--ground-axis", "Z", "--history"]
    code, stdout, err = run_cli(
        [*args, "--format", "json", "-o", out, "--max-output", "1M"], capsys
    )
    assert code == 2 and stdout == "" and not out.exists()
    assert err == (
        "error: the json output would be about 10 MB, more than --max-output 1M: give a "
        "larger --dt or a shorter --duration (or raise --max-output)\n"
    )
    # the table holds no history: never refused for its size
    code, _, err = run_cli([*args[:-1], "--max-output", "1k"], capsys)
    assert code == 0, err


@pytest.mark.parametrize("fmt", ["json", "csv"])
def test_the_history_estimate_bounds_the_output(fmt):
    # an upper bound (the refusal never lets a larger output through), and
    # not a wild one: within a factor 3 on the machine example, whose series
    # are all non-zero
    run = eli_vib.simulate(MACHINE, grounds=[UP], axes=["Z"], note=[].append)
    text = run.to_json(history=True) if fmt == "json" else run.to_csv()
    size = len(text.encode())
    estimate = _history_bytes(run.design, run.result.response.n_steps, fmt)
    assert size <= estimate <= 3 * size


def test_study_refuses_a_large_output_before_running(capsys):
    vary = "supports.symmetric.stiffness.z=1e9:2e9:2000"
    for fmt in ("json", "csv"):
        code, out, err = run_cli(
            ["study", ELI, "--vary", vary, "--format", fmt, "--max-output", "10k"],
            capsys,
        )
        assert code == 2 and out == ""
        assert err.startswith(f"error: the {fmt} output would be about ")
        assert err.endswith("use fewer --vary values (or raise --max-output)\n")
    # a tolerance study's JSON holds statistics only: small whatever the samples
    args = ["study", ELI, "--tolerance", "body.mass=±5%", "--samples", 5000]
    code, _, err = run_cli([*args, "--format", "json", "--max-output", "100k"], capsys)
    assert code == 0, err
