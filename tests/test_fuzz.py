"""Property test: the CLI survives mutated input files (see fuzz_mutations.py).

Every mutated platform or limits file must give exit code 0, 1 or 2, no
traceback, positioned messages for bad input, valid JSON and a consistent
verdict. ``python tests/fuzz_mutations.py --examples N`` runs the same
mutations at scale and groups the failures.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import sys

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


# --- issues 17 and 18: random, report, pictures, tune and study flags ------------------


def _kinds(*kinds):
    """Hypothesis strategy of make_case_new restricted to some kinds."""
    from hypothesis import strategies as st

    @st.composite
    def _cases(draw):
        d = fm.HypothesisDraw(draw)
        kind = d.choice(kinds)
        if kind == "random":
            return fm._random_case(d)
        return fm._psd_check_case(d)

    return _cases()


# A few dozen examples (CI): the PSD inputs of `random` and of
# limits.response[*].ground.psd (each case well under a second). The report,
# the pictures and tune/study take seconds a case: `python
# tests/fuzz_mutations.py` runs them at scale; the tests below take one each.
@settings(
    max_examples=30,
    deadline=None,
    derandomize=True,  # the same 30 cases each run: CI stays deterministic
    phases=PHASES,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(case=_kinds("random", "random", "psd-check"))
def test_psd_inputs_survive_mutation(case: fm.Case) -> None:
    outcome = fm.execute(case)
    violations = fm.check_outcome(case, outcome)
    assert not violations, (
        f"{case.shell()}  (mutated {case.mutated}: {'; '.join(case.log)})\n"
        f"exit {outcome.code}\nstderr: {fm._strip_dir(outcome.stderr, outcome)[-600:]!r}\n"
        f"violations: {violations}\n" + fm.reproducer(case, 40)
    )


RANDOM_CORPUS = CONFIGS.parent / "tests" / "bad_inputs" / "random"
RANDOM_EXPECTED = json.loads((RANDOM_CORPUS / "expected.json").read_text("utf-8"))


def test_random_corpus_is_complete():
    names = [*RANDOM_CORPUS.glob("psd_*.csv"), *RANDOM_CORPUS.glob("section_*.yaml")]
    assert sorted(RANDOM_EXPECTED) == sorted(p.name for p in names)


@pytest.mark.parametrize("name", sorted(RANDOM_EXPECTED))
def test_bad_random_input_is_one_positioned_line(capsys, name):
    # expected.json holds each message as `regenerate.py` printed it (reviewed):
    # the file, line and column of the bad row, cell or field, and what is wrong
    path = RANDOM_CORPUS / name
    sys.path.insert(0, str(RANDOM_CORPUS))
    try:
        import regenerate  # the command line of each corpus file
    finally:
        sys.path.pop(0)
    code, out, err = run_cli(regenerate.argv(path), capsys)
    assert code == 2 and out == "", err
    assert err.splitlines() == [
        x.replace("{file}", str(path)) for x in RANDOM_EXPECTED[name]
    ]
    assert re.match(re.escape(str(path)) + r":\d+:\d+: ", err), err


def test_a_force_psd_header_on_a_floor_input_is_positioned(work, capsys):
    # --psd takes a floor acceleration PSD; a column that says N2/Hz is the
    # file's mistake (no --psd-units was given): its line and column, as the
    # other header problems (psd_no_units.csv: "FILE:1:11: ...")
    (work / "force.csv").write_text("f,psd [N2/Hz]\n1,1\n10,1\n")
    code, out, err = run_cli(
        ["random", "eli-np-platform.yaml", "--psd", "force.csv"], capsys
    )
    assert code == 2 and out == "", err
    assert err.startswith("force.csv:1:"), err  # was "error: --psd-units n2/hz: ..."
    assert len(err.splitlines()) == 1, err


REPORT_CORPUS = CONFIGS.parent / "tests" / "bad_inputs" / "report"


def test_report_shows_html_names_escaped_and_guards_its_output(work, capsys):
    shutil.copy(REPORT_CORPUS / "html_names.yaml", work / "html.yaml")
    (work / "notes.html").write_text("<!DOCTYPE html>\n<p>my review notes</p>\n")
    before = _snapshot(work)
    # names, a support and a point are HTML; the VC-A floor fails VC-C at the point
    code, _, err = run_cli(["report", "html.yaml", "-o", "review.html"], capsys)
    assert code == 1, err
    assert err.splitlines()[-1] == "FAIL: 1 of 10 checks failed", err
    html = (work / "review.html").read_bytes()
    assert fm._html_problems("review.html", html) == []
    assert b"&lt;script&gt;alert(&#x27;name&#x27;)&lt;/script&gt;" in html
    assert b"&lt;svg onload=alert(1)&gt;" in html
    after = _snapshot(work)
    assert {k: v for k, v in after.items() if k != "review.html"} == before
    # -o onto an input, onto a user's HTML file, with a wrong suffix: one line,
    # exit 2, nothing replaced, no file made
    for target, says in [
        ("html.yaml", "error: --output html.yaml"),
        ("notes.html", "error: --output notes.html exists and is not an earlier"),
        ("review.pdf", "error: --output review.pdf: the file name must end in .html"),
    ]:
        code, out, err = run_cli(["report", "html.yaml", "-o", target], capsys)
        assert code == 2 and out == "", err
        assert err.startswith(says) and len(err.splitlines()) == 1, err
        assert _snapshot(work) == after


# --- the oracles themselves can fail ------------------------------------------------


def _outcome(case, code, stderr="", after=None):
    out = fm.Outcome(code, "", stderr, workdir="/nowhere")
    out.after = dict(case.files) if after is None else after
    return out


def test_the_file_oracles_see_a_replaced_input_and_a_missing_or_wrong_output():
    case = fm.Case("report", [], {"platform.yaml": b"name: x\n"}, "platform.yaml")
    case.outputs.append(("-o", "review.html"))
    kinds = lambda v: sorted(x.split(":")[0] for x in v)  # noqa: E731
    same = _outcome(case, 0)
    assert kinds(fm._file_oracles(case, same, [])) == ["output-missing"]
    replaced = _outcome(case, 2, after={"platform.yaml": b"<!DOCTYPE html>"})
    assert kinds(fm._file_oracles(case, replaced, [])) == ["overwritten-input"]
    written = {"platform.yaml": b"name: x\n", "review.html": b"<!DOCTYPE html>\n"}
    refused = ["error: --output review.html: refused"]
    assert kinds(fm._file_oracles(case, _outcome(case, 2, after=written), refused)) == [
        "output-written-on-usage-error"
    ]
    plot = fm.Case("modal", [], {}, "platform.yaml", outputs=[("--plot", "f.pdf")])
    assert kinds(
        fm._file_oracles(plot, _outcome(plot, 0, after={"f.pdf": b"%PDF"}), [])
    ) == ["bad-output-accepted"]
    png = fm.Case("modal", [], {}, "platform.yaml", outputs=[("--plot", "f.png")])
    assert kinds(
        fm._file_oracles(png, _outcome(png, 0, after={"f.png": b"<svg/>"}), [])
    ) == ["wrong-output"]


@pytest.mark.parametrize(
    ("html", "kind"),
    [
        (b"<!DOCTYPE html><p><script>alert(1)</script>", "html-unescaped-input"),
        (b"<!DOCTYPE html><img src='https://x.example/a.png'>", "html-fetches"),
        (b'<!DOCTYPE html><link href="//cdn.example/a.css">', "html-fetches"),
        (b'<!DOCTYPE html><a href="#nowhere">x</a>', "html-broken-anchor"),
        (b"<html>no doctype</html>", "wrong-output"),
    ],
)
def test_the_html_oracle_sees_a_script_a_fetch_and_a_broken_anchor(html, kind):
    assert [x.split(":")[0] for x in fm._html_problems("r.html", html)] == [kind]


def test_the_html_oracle_passes_escaped_text_in_svg_comments():
    html = (
        b'<!DOCTYPE html><a href="#s1">x</a><h2 id="s1">s</h2>'
        b"<svg><!-- &lt;img src=http://x.example/a.png&gt; --></svg>"
        b"<p>&lt;script&gt;</p>"
    )
    assert fm._html_problems("r.html", html) == []


def test_the_random_oracle_sees_negative_nan_and_inconsistent_values():
    good = {
        "rms": {"relative_displacement": {"Z": 1e-5, "X": 0.0}},
        "three_sigma": {"relative_displacement": {"Z": 3e-5, "X": 0.0}},
        "peak": {"relative_displacement": {"Z": 4.5e-5, "X": 0.0}},
        "band_velocity": {"points": {"top": {"z": [1e-6, "inf"]}}},
        "inputs": [{"rms": 0.03}],
    }
    assert fm._random_semantic(good) == []
    for key, path, value, kind in [
        ("rms", "Z", -1e-5, "nonfinite-result-accepted"),
        ("rms", "X", None, "nonfinite-result-accepted"),
        ("three_sigma", "Z", 2e-5, "wrong-result"),
        ("peak", "Z", 0.5e-5, "wrong-result"),
    ]:
        bad = json.loads(json.dumps(good))
        bad[key]["relative_displacement"][path] = value
        assert [x.split(":")[0] for x in fm._random_semantic(bad)] == [kind], (
            key,
            value,
        )


# --- findings of the fuzzer (issues 17 and 18), each one case ------------------------
#
# Each failed before its fix (2fc1e72, f98de19): the fuzzer's reproducer kept.


def test_a_plot_named_only_by_its_suffix_is_no_internal_error(work, capsys):
    code, _, err = run_cli(["modal", "eli-np-platform.yaml", "--plot", ".png"], capsys)
    assert "internal error" not in err, err
    assert code == 0 or (code == 2 and err.startswith("error: --plot .png")), err


def test_modal_plot_and_output_onto_one_file_is_refused_before_drawing(work, capsys):
    before = _snapshot(work)
    code, out, err = run_cli(
        ["modal", "eli-np-platform.yaml", "--plot", "m.svg", "-o", "m.svg"], capsys
    )
    # as seismic, sweep, simulate, random, spectrum and study say it
    assert code == 2 and out == "", err
    assert err == "error: --plot m.svg is also the --output file; give two files\n"
    assert _snapshot(work) == before  # no m.svg left behind


def test_study_of_a_bad_field_is_one_positioned_line(work, capsys):
    text = (CONFIGS / "machine-on-mounts.yaml").read_text()
    first = text.index("\n", text.index("- name", text.index("supports:")))
    # a levelling valve on a mount that is no air spring
    (work / "lev.yaml").write_text(text[:first] + "\n    levelling: B" + text[first:])
    # modal says "lev.yaml:L:C: supports[0].levelling: ..." for it; study must too
    code, _, modal_err = run_cli(["modal", "lev.yaml"], capsys)
    assert code == 2 and modal_err.startswith("lev.yaml:"), modal_err
    code, out, err = run_cli(
        ["study", "lev.yaml", "--vary", "body.mass=2000:3000:2", "--format", "json"],
        capsys,
    )
    assert code == 2 and out == "", err
    assert err == modal_err  # was "internal error: FieldError: ..."


def test_a_psd_from_a_denormal_frequency_is_positioned(work, capsys):
    (work / "den.csv").write_text("f,psd [g2/Hz]\n1e-320,1e-8\n200,2.5e-8\n")
    code, _, err = run_cli(
        ["random", "eli-np-platform.yaml", "--psd", "den.csv"], capsys
    )
    # was "error: numerical problem (cannot convert float infinity to integer)"
    assert code == 0 or err.startswith("den.csv:2:1: "), err


def test_a_psd_to_a_huge_frequency_gives_no_nan(work, capsys):
    # a breakpoint at 1e300 Hz: was exit 0, the absolute accelerations' RMS
    # null in the JSON ("nan" in the table) and numpy's overflow warnings
    (work / "hi.csv").write_text("f,psd [g2/Hz]\n10,1e-8\n1e300,1e-8\n")
    code, out, err = run_cli(
        ["random", "eli-np-platform.yaml", "--psd", "hi.csv", "--format", "json"],
        capsys,
    )
    if code == 2:  # refused: one positioned line at the row
        assert err.startswith("hi.csv:3:1: ") and len(err.splitlines()) == 1, err
    else:
        assert code == 0 and "Warning" not in err, err
        assert fm._random_semantic(json.loads(out)) == []


def test_plot_and_junit_onto_one_file_are_refused_also_for_bad_input(work, capsys):
    # with good input "error: --plot x.svg is also the --junit file" comes first;
    # with a file that fails to read, the JUnit report is written into x.svg
    (work / "bad.yaml").write_text("body: {mass: 0}\n")
    before = _snapshot(work)
    code, _, err = run_cli(
        ["check", "bad.yaml", "--plot", "x.svg", "--junit", "x.svg"], capsys
    )
    assert code == 2, err
    assert "error: --plot x.svg is also the --junit file" in err, err
    assert _snapshot(work) == before
