"""Property test: the CLI survives mutated input files (see fuzz_mutations.py).

Every mutated platform or limits file must give exit code 0, 1 or 2, no
traceback, positioned messages for bad input, valid JSON and a consistent
verdict. ``python tests/fuzz_mutations.py --examples N`` runs the same
mutations at scale and groups the failures.
"""

from __future__ import annotations

import os
import shutil

import fuzz_mutations as fm
import pytest
from conftest import CONFIGS, run_cli
from hypothesis import HealthCheck, Phase, given, settings

# Shrinking reruns the CLI hundreds of times per distinct failure (over a
# minute today); the failure message already shows the lines that the mutation
# changed. ELI_VIB_FUZZ_SHRINK=1 turns shrinking back on.
PHASES = [Phase.explicit, Phase.reuse, Phase.generate, Phase.target]
if os.environ.get("ELI_VIB_FUZZ_SHRINK") == "1":
    PHASES.append(Phase.shrink)


@settings(
    max_examples=300,
    deadline=None,
    phases=PHASES,
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.data_too_large,
        HealthCheck.large_base_example,
        HealthCheck.filter_too_much,
    ],
)
@given(case=fm.cases())
def test_cli_survives_mutated_inputs(case: fm.Case) -> None:
    outcome = fm.execute(case)
    violations = fm.check_outcome(case, outcome)
    by_severity = {1: [], 2: [], 3: [], 4: []}
    for v in violations:
        by_severity[min(fm.SEVERITY.get(v.split(":")[0], 4), 4)].append(v)
    about = (
        f"{case.shell()}  (mutated {case.mutated}: {'; '.join(case.log)})\n"
        f"exit {outcome.code}, exception {outcome.exception}\n"
        f"stderr: {fm._strip_dir(outcome.stderr, outcome)[-600:]!r}\n"
        f"violations: {violations}\n" + fm.reproducer(case, 40)
    )
    # One assert per severity, so that hypothesis reports (and shrinks) each
    # class of failure on its own instead of only the first one it meets.
    assert not by_severity[1], "wrong verdict / exit code / hang\n" + about
    assert not by_severity[2], "exception or traceback, or broken JSON\n" + about
    assert not by_severity[3], "unpositioned or unprefixed message\n" + about
    assert not by_severity[4], "cosmetic\n" + about


# --- the hostile inputs of issue 15, section 4, each one case -----------------------
#
# Records with a huge DT or huge values, out-of-range flags, a cache entry of
# deeply nested JSON, the same band twice, a symlinked --plot target and
# --junit onto an input that was never read. Each must be refused in one line
# (exit 2, no traceback), and no input file may be replaced.

AT2 = (
    "PEER NGA STRONG MOTION DATABASE RECORD\n"
    "Test, 1/1/2000, Station, 000\n"
    "ACCELERATION TIME SERIES IN UNITS OF G\n"
    "NPTS= 4, DT= {dt} SEC\n"
    " {v} 0.1 -0.1 0.0\n"
)
SEISMIC = "seismic:\n  spectrum: {code: EC8, ground: A, ag: 0.3g}\n"


@pytest.fixture
def work(tmp_path, monkeypatch):
    for name in ("eli-np-platform.yaml", "ground-site.csv", "limits-pass.yaml"):
        shutil.copy(CONFIGS / name, tmp_path / name)
    (tmp_path / "seismic.yaml").write_text(
        (CONFIGS / "eli-np-platform.yaml").read_text().split("\nseismic:")[0]
        + "\n"
        + SEISMIC
    )
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _snapshot(folder):
    return {
        p.name: (p.is_symlink(), p.read_bytes() if p.is_file() else None)
        for p in sorted(folder.iterdir())
    }


def _refused(code, out, err, prefix):
    assert code == 2, err
    assert "Traceback" not in err and "internal error" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(prefix), err
    assert "nan" not in out.lower()


RECORDS = {
    "huge-dt": (
        AT2.format(dt="1e200", v="0.1"),
        "rec.AT2:4:14: a time step of 1e+200 s",
    ),
    "huge-value": (AT2.format(dt=".01", v="1e300"), "rec.AT2:5:2: an acceleration of"),
}


@pytest.mark.parametrize("kind", sorted(RECORDS))
@pytest.mark.parametrize(
    "command",
    [
        ["spectrum", "rec.AT2"],
        ["simulate", "eli-np-platform.yaml", "--ground", "rec.AT2"],
        [
            "seismic",
            "eli-np-platform.yaml",
            "--code",
            "record",
            "--spectrum-file",
            "rec.AT2",
        ],
    ],
)
def test_a_hostile_record_is_refused_in_one_line(work, capsys, kind, command):
    text, prefix = RECORDS[kind]
    (work / "rec.AT2").write_text(text)
    before = _snapshot(work)
    code, out, err = run_cli([*command, "--format", "json"], capsys)
    _refused(code, out, err, prefix)
    assert _snapshot(work) == before


@pytest.mark.parametrize(
    ("command", "prefix"),
    [
        (
            ["spectrum", "rec.csv", "--periods", "1e-160,1"],
            "error: --periods 1e-160,1: a period must be 0 or from 0.0001 to 10000 s",
        ),
        (
            [
                "simulate",
                "eli-np-platform.yaml",
                "--ground",
                "rec.csv",
                "--scale",
                "1e200",
            ],
            "error: --scale 1e+200: a record's factor must be finite and at most 1e+06",
        ),
        (
            ["spectrum", "rec.csv", "--resample", "5e-324"],
            "error: --resample 5e-324: the time step must be from 1e-06 to 10 s",
        ),
    ],
)
def test_a_hostile_flag_is_refused_in_one_line(work, capsys, command, prefix):
    (work / "rec.csv").write_text("time,acc (g)\n0,0\n0.01,0.1\n0.02,0\n")
    before = _snapshot(work)
    code, out, err = run_cli(command, capsys)
    _refused(code, out, err, prefix)
    assert _snapshot(work) == before


@pytest.mark.parametrize(
    "command",
    [
        [
            "study",
            "eli-np-platform.yaml",
            "--tolerance",
            "body.mass=±10%",
            "--samples",
            "4",
        ],
        [
            "tune",
            "eli-np-platform.yaml",
            "--limits",
            "limits-pass.yaml",
            "--free",
            "body.mass=9000:11000",
        ],
    ],
)
@pytest.mark.parametrize("seed", ["-1", "4294967296"])
def test_a_seed_out_of_range_is_a_usage_error(work, capsys, command, seed):
    code, out, err = run_cli([*command, "--seed", seed], capsys)
    assert code == 2 and out == ""
    assert "Traceback" not in err and "internal error" not in err
    # one line, as every error: the flag, its range and where help is
    assert err == (
        f"error: Invalid value for '--seed': {seed} is not in the range "
        f"0<=x<=4294967295. (see 'eli-vib {command[0]} --help')\n"
    )


def test_ag_flag_below_1_m_s2_is_warned(work, capsys):
    # --ag 0.3 is 0.3 m/s^2 = 0.0306 g: warned as the file's ag: 0.3 is.
    code, _, err = run_cli(
        ["seismic", "seismic.yaml", "--ag", "0.3", "--format", "json"], capsys
    )
    assert code == 0, err
    assert err == (
        "warning: --ag 0.3: ag = 0.3 m/s^2 is 0.0306 g; if 0.3 g is meant, write "
        "0.3g (ag is in m/s^2)\n"
    )


def test_a_cache_entry_of_nested_json_is_a_miss(work, capsys, monkeypatch):
    store = work / "cache"
    monkeypatch.setenv("ELI_VIB_CACHE_DIR", str(store))
    monkeypatch.delenv("ELI_VIB_NO_CACHE", raising=False)
    first = run_cli(["modal", "eli-np-platform.yaml", "--format", "json"], capsys)
    assert first[0] == 0
    for entry in store.glob("*.json"):
        entry.write_text("[" * 200_000 + "]" * 200_000)
    again = run_cli(["modal", "eli-np-platform.yaml", "--format", "json"], capsys)
    assert again == first


def test_the_same_band_twice_is_refused_in_one_line(work, capsys):
    (work / "bands.yaml").write_text(
        "limits:\n  response:\n    - point: laser_head\n      ground:\n"
        "        bands: {4: {x: 1.0e-6, y: 1.0e-6, z: 1.0e-6}, "
        "4.0: {x: 2.0e-6, y: 2.0e-6, z: 2.0e-6}}\n      criterion: VC-D\n"
    )
    code, out, err = run_cli(
        ["check", "eli-np-platform.yaml", "--limits", "bands.yaml"], capsys
    )
    _refused(code, out, err, "bands.yaml:5:60: limits.response[0].ground.bands.4.0:")


def test_a_symlinked_plot_target_is_not_replaced(work, capsys):
    (work / "rec.csv").write_text("time,acc (g)\n0,0\n0.01,0.1\n0.02,0\n")
    (work / "precious.png").write_bytes(b"not a plot of ours")
    (work / "out.png").symlink_to("precious.png")
    before = _snapshot(work)
    code, _, err = run_cli(["spectrum", "rec.csv", "--plot", "out.png"], capsys)
    assert code == 2, err
    assert "Traceback" not in err and "internal error" not in err
    assert err.splitlines()[-1].startswith("error: --plot out.png")
    assert _snapshot(work) == before


def test_junit_onto_an_input_never_read_is_refused(work, capsys):
    # the limits have a typo, so reading stops before the spectrum they name
    bad = (
        (work / "limits-pass.yaml")
        .read_text()
        .replace("criterion: VC-C", "criterion: VC-Q")
    )
    (work / "bad.yaml").write_text(bad)
    before = _snapshot(work)
    code, _, err = run_cli(
        [
            "check",
            "eli-np-platform.yaml",
            "--limits",
            "bad.yaml",
            "--junit",
            "ground-site.csv",
        ],
        capsys,
    )
    assert code == 2, err
    assert "Traceback" not in err and "internal error" not in err
    assert _snapshot(work) == before


@pytest.mark.parametrize(
    "command",
    [
        ["seismic", "zero.yaml", "--format", "json"],
        ["check", "zero.yaml", "--limits", "seismic-limits.yaml"],
    ],
)
def test_zero_stiffness_under_a_seismic_section_is_unbounded_not_a_crash(
    work, capsys, command
):
    # every support at zero stiffness: all six modes free; the floor moves the
    # body without bound in every loaded direction (inf, and a FAIL in check)
    text = (work / "seismic.yaml").read_text()
    stiff = "stiffness: {x: 8.0e8, y: 8.0e8, z: 1.37e9}"
    assert stiff in text  # the example's supports, to be zeroed
    (work / "zero.yaml").write_text(
        text.replace(stiff, "stiffness: {x: 0, y: 0, z: 0}")
    )
    (work / "seismic-limits.yaml").write_text(
        "limits:\n  seismic:\n    stroke: {max: 0.1}\n"
    )
    code, out, err = run_cli(command, capsys)
    assert "Traceback" not in err and "internal error" not in err
    assert "reshape" not in err
    if command[0] == "seismic":
        assert code == 0, err
        assert '"inf"' in out and "NaN" not in out
    else:
        assert code == 1, err
        assert err.splitlines()[-1].startswith("FAIL:"), err


@pytest.mark.parametrize(
    ("dt", "value"),
    [("10", "0.1"), (".01", "101936.8")],  # dt at its 10 s bound; 1e6 m/s2 = 101,937 g
)
def test_a_record_at_its_bounds_gives_finite_output(work, capsys, dt, value):
    (work / "rec.AT2").write_text(AT2.format(dt=dt, v=value))
    code, out, err = run_cli(["spectrum", "rec.AT2", "--format", "json"], capsys)
    assert code == 0, err
    assert "NaN" not in out and "null" not in out and "Infinity" not in out
