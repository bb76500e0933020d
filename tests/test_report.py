"""The writers, called on library results: JSON contracts, CSV, tables, JUnit, files.

``eli_vib.report.modal``, ``.sweep``, ``.check`` and ``.common`` on results
of ``analyse``, ``sweep`` and ``run_checks`` (no CLI), and the atomic,
guarded writes of ``eli_vib.files``.
"""

from __future__ import annotations

import csv
import io
import json
import math
import xml.etree.ElementTree as ET
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from eli_vib import AXES, DOF_NAMES
from eli_vib.analysis.modal import ModalResult, analyse
from eli_vib.analysis.sweep import SweepResult, sweep
from eli_vib.checks import AvoidBand, CheckResult, GroundCheck, Limits, run_checks
from eli_vib.config.build import load_design
from eli_vib.design import Design, Drive, Grid, make_drive
from eli_vib.errors import UsageError
from eli_vib.files import guard_output, write_atomic
from eli_vib.report.check import (
    CHECK_UNITS,
    FileReport,
    check_payload,
    check_table,
    junit_files_xml,
    junit_xml,
    margin_text,
)
from eli_vib.report.common import to_json
from eli_vib.report.modal import modal_payload, modal_table
from eli_vib.report.sweep import sparkline, sweep_csv, sweep_payload, sweep_table

ROOT = Path(__file__).resolve().parent.parent
ELI = str(ROOT / "configs" / "eli-np-platform.yaml")
MACHINE = str(ROOT / "configs" / "machine-on-mounts.yaml")
ANSI = "\x1b["

# Symmetric, h = 0 and no damping at all: undamped, with undefined ratios.
FLAT = """\
name: flat table
body: {mass: 1000.0, radii_of_gyration: {x: 1.0, y: 1.3, z: 1.6}}
supports:
  symmetric: {a: 1.2, b: 0.7, h: 0.0, stiffness: {x: 1.0e5, y: 1.4e5, z: 2.5e5}}
points:
  top: [0.3, 0.2, 0.1]
"""


@cache
def design(path: str) -> Design:
    return load_design(path)


@cache
def modal(path: str) -> ModalResult:
    d = design(path)
    return analyse(d.system, d.damping)


GRID = Grid(0.5, 20.0, 200)


def run_sweep(path: str, *drives: Drive) -> SweepResult:
    return sweep(design(path), list(drives), GRID, modal_result=modal(path))


def strict_loads(text: str):
    """json.loads that refuses the NaN and Infinity literals."""

    def refuse(name: str):
        raise AssertionError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


@pytest.fixture
def flat(tmp_path) -> str:
    f = tmp_path / "flat.yaml"
    f.write_text(FLAT, encoding="utf-8")
    return str(f)


# --- modal ------------------------------------------------------------------

MODAL_KEYS = {
    "name",
    "source",
    "modes",
    "groups",
    "mass_matrix",
    "stiffness_matrix",
    "damping_matrix",
    "static",
    "warnings",
}
MODE_KEYS = {
    "index",
    "frequency_hz",
    "omega_rad_s",
    "label",
    "shape",
    "energy",
    "effective_mass",
    "rigid_body",
}


@pytest.mark.parametrize("path", [ELI, MACHINE], ids=["symmetric", "listed"])
def test_modal_json_contract(path):
    result = modal(path)
    doc = strict_loads(to_json(modal_payload(result, path)))
    assert MODAL_KEYS <= doc.keys()
    assert doc["name"] == result.system.name and doc["source"] == path
    # closed_form only for the paper's symmetric layout
    assert ("closed_form" in doc) == (result.system.symmetric is not None)
    assert [m["index"] for m in doc["modes"]] == [1, 2, 3, 4, 5, 6]
    for j, m in enumerate(doc["modes"]):
        assert MODE_KEYS <= m.keys()
        for key in ("shape", "energy", "effective_mass"):
            assert list(m[key]) == list(DOF_NAMES)
        assert m["frequency_hz"] == result.modes.frequency_hz[j]
        assert m["omega_rad_s"] == result.modes.omega[j]
        assert m["label"] == result.modes.labels[j]
        assert m["rigid_body"] is bool(result.modes.rigid[j])
        assert [m["shape"][n] for n in DOF_NAMES] == list(result.modes.shapes[:, j])
    assert doc["groups"] == [[DOF_NAMES[i] for i in g] for g in result.groups]
    assert doc["mass_matrix"] == result.mass_matrix.tolist()
    assert doc["stiffness_matrix"] == result.stiffness_matrix.tolist()
    assert list(doc["static"]["deflection"]) == list(DOF_NAMES)
    assert [s["name"] for s in doc["static"]["supports"]] == list(
        result.system.support_names
    )


def test_undefined_closed_form_ratio_is_null(flat):
    # With h = 0 the paper's eigenvector ratios mu2, mu3 are 0 / 0: null.
    doc = strict_loads(to_json(modal_payload(modal(flat), flat)))
    closed = doc["closed_form"]
    assert {f"p{i}" for i in range(1, 7)} <= closed.keys()
    assert None in closed.values()
    # numbers, null, or "inf" (the JSON form of an infinity: the load factor
    # of a layout the weight cannot tip, h = 0)
    assert all(
        v is None or isinstance(v, float)
        for k, v in closed.items()
        if k != "load_factor"
    )
    assert closed["load_factor"] == "inf"


@pytest.mark.parametrize("path", [ELI, MACHINE], ids=["symmetric", "listed"])
def test_modal_table_plain_text(path):
    result = modal(path)
    text = modal_table(result, path, color=False, matrices=True)
    assert ANSI not in text
    assert result.system.name in text and path in text
    for j in range(6):
        assert f"{result.modes.frequency_hz[j]:.4f}" in text
        assert result.modes.labels[j] in text
    for name in result.system.support_names:
        assert name in text
    assert "Mass matrix" in text and "Stiffness matrix" in text
    if result.closed_form is not None:
        assert "p5 =" in text  # the paper's pulsation beside the numeric one
    # The same table in colour does have escapes (so the check above bites).
    assert ANSI in modal_table(result, path, color=True)


# --- sweep ------------------------------------------------------------------

PEAK_KEYS = {
    "frequency_hz",
    "dof",
    "amplitude",
    "static_amplitude",
    "amplification",
    "mode",
}


@pytest.mark.parametrize(
    ("drives", "single_floor"),
    [
        ((make_drive("force", 2, 500.0, r=np.array([0.7, 0.2, 0.35])),), False),
        ((make_drive("base", 1, 1e-3, base_input="velocity"),), True),
        ((make_drive("base", 1, 1e-3), make_drive("base", 2, 1e-3, 90.0)), False),
        ((make_drive("base", 2, 1e-3), make_drive("torque", 0, 40.0)), False),
    ],
    ids=["force", "floor", "two floors", "floor and torque"],
)
def test_sweep_json_contract(drives, single_floor):
    result = run_sweep(MACHINE, *drives)
    doc = strict_loads(to_json(sweep_payload(result, MACHINE)))
    assert {
        "excitation",
        "frequency_hz",
        "response",
        "points",
        "peaks",
        "natural_frequency_hz",
    } <= doc.keys()
    n = result.frequency_hz.size
    assert doc["frequency_hz"] == result.frequency_hz.tolist()
    assert len(doc["excitation"]["drives"]) == len(drives)
    assert list(doc["response"]) == list(DOF_NAMES)
    for i, dof in enumerate(DOF_NAMES):
        entry = doc["response"][dof]
        assert entry.keys() == {"amplitude", "phase_deg"}
        assert entry["amplitude"] == np.abs(result.response[:, i]).tolist()
        assert len(entry["phase_deg"]) == n
    assert doc["points"].keys() == design(MACHINE).system.points.keys()
    for point in doc["points"].values():
        for q in ("displacement", "velocity", "acceleration"):
            assert list(point[q]) == list(AXES)
            assert all(len(v) == n for v in point[q].values())
    assert doc["peaks"], "the machine resonates inside 0.5-20 Hz"
    for p in doc["peaks"]:
        assert PEAK_KEYS <= p.keys()
        assert p["dof"] in DOF_NAMES
        # transmissibility only when one floor input is the reference
        assert ("transmissibility" in p) == single_floor
    assert ("transmissibility" in doc) == single_floor


def test_single_drive_is_also_described_at_the_top():
    drive = make_drive("force", 2, 500.0, phase_deg=90.0, r=np.array([0.7, 0.2, 0.35]))
    doc = strict_loads(to_json(sweep_payload(run_sweep(MACHINE, drive), MACHINE)))
    ex = doc["excitation"]
    assert ex["kind"] == "force" and ex["direction"] == "Fz"
    assert ex["amplitude"] == 500.0 and ex["phase_deg"] == 90.0
    assert ex["point"] == [0.7, 0.2, 0.35]
    assert ex["drives"] == [
        {k: v for k, v in ex.items() if k not in ("drives", "damped")}
    ]


def test_undamped_sweep_json_says_inf_never_infinity(flat):
    result = run_sweep(flat, make_drive("force", 2, 100.0, r=np.array([0.3, 0.2, 0.1])))
    assert not result.damped and np.isinf(np.abs(result.response)).any()
    text = to_json(sweep_payload(result, flat))
    assert "Infinity" not in text and "NaN" not in text
    doc = strict_loads(text)
    assert doc["peaks"] and all(p["amplitude"] == "inf" for p in doc["peaks"])
    for dof in DOF_NAMES:
        amp, phase = (
            doc["response"][dof]["amplitude"],
            doc["response"][dof]["phase_deg"],
        )
        for a, ph in zip(amp, phase, strict=True):
            assert (ph is None) == (a == "inf")  # the phase of inf is null
    assert doc["excitation"]["damped"] is False
    assert any("no damping given" in w for w in doc["warnings"])


def test_to_json_maps_non_finite_numbers():
    payload = {
        "nan": float("nan"),
        "arr": np.array([np.inf, -np.inf, 1.5]),
        "n": np.int64(3),
    }
    assert strict_loads(to_json(payload)) == {
        "nan": None,
        "arr": ["inf", "-inf", 1.5],
        "n": 3,
    }


def test_sweep_csv_one_row_per_frequency():
    result = run_sweep(
        MACHINE, make_drive("force", 2, 500.0, r=np.array([0.7, 0.2, 0.35]))
    )
    rows = list(csv.reader(io.StringIO(sweep_csv(result))))
    header, body = rows[0], rows[1:]
    points = list(design(MACHINE).system.points)
    assert header == [
        "frequency_hz",
        *(
            h
            for i, n in enumerate(DOF_NAMES)
            for h in (f"{n}_amplitude [{'m' if i < 3 else 'rad'}]", f"{n}_phase_deg")
        ),
        *(
            f"{p}_{q}_{a} [{u}]"
            for p in points
            for q, u in (
                ("displacement", "m"),
                ("velocity", "m/s"),
                ("acceleration", "m/s^2"),
            )
            for a in AXES
        ),
    ]
    assert len(body) == result.frequency_hz.size
    assert all(len(row) == len(header) for row in body)
    freq = np.array([float(row[0]) for row in body])
    # rtol: written with 10 significant digits, i.e. to half a unit in the 10th.
    np.testing.assert_allclose(freq, result.frequency_hz, rtol=5e-10, atol=0)
    z = header.index("Z_amplitude [m]")
    np.testing.assert_allclose(
        [float(row[z]) for row in body], np.abs(result.response[:, 2]), rtol=5e-10
    )


def test_sweep_csv_of_an_undamped_sweep(flat):
    result = run_sweep(flat, make_drive("force", 2, 100.0))
    rows = list(csv.reader(io.StringIO(sweep_csv(result))))
    z, phase = rows[0].index("Z_amplitude [m]"), rows[0].index("Z_phase_deg")
    at_resonance = [row for row in rows[1:] if row[z] == "inf"]
    assert at_resonance  # the natural frequency is a grid point
    assert all(row[phase] == "" for row in at_resonance)  # no phase for inf
    assert all(math.isinf(float(row[z])) for row in at_resonance)  # csv-readable


def test_sweep_json_and_csv_in_chunks_are_the_whole_text(flat, monkeypatch):
    from eli_vib.report import sweep as report

    result = run_sweep(flat, make_drive("force", 2, 100.0))  # undamped: inf
    monkeypatch.setattr(report, "CSV_ROWS", 7)
    pieces = list(report.sweep_csv_chunks(result))
    assert len(pieces) == -(-len(result.frequency_hz) // 7)
    assert "".join(pieces) == sweep_csv(result)
    assert any(",inf," in x for x in pieces)  # the undamped resonance row
    for supports in (False, True):
        whole = to_json(sweep_payload(result, flat, supports=supports))
        assert "".join(report.sweep_json(result, flat, supports=supports)) == whole


def test_sweep_table_plain_text():
    drive = make_drive("base", 2, 1e-3, base_input="velocity")
    result = run_sweep(ELI, drive)
    text = sweep_table(result, ELI, design(ELI).system.name, color=False)
    assert ANSI not in text
    assert "Resonance peaks" in text and drive.label in text
    assert "floor input" in text  # a single floor input: amplification is T
    assert result.peaks
    for p in result.peaks:
        assert f"{p.frequency_hz:.5g}" in text
    for name in design(ELI).system.points:
        assert name in text


# --- check ------------------------------------------------------------------


@cache
def check_results() -> tuple[CheckResult, ...]:
    """The ELI-NP platform against limits it partly fails."""
    result = modal(ELI)
    laser = design(ELI).system.points["laser_head"]
    bands = np.array([1.0, 1.25, 1.6, 2.0, 2.5])
    limits = Limits(
        frequency_min_hz=0.8,
        frequency_max_hz=2.0,  # fails: the top modes are above 2 Hz
        avoid=(AvoidBand("vacuum pump", 1.5, 0.1),),
        separation_min_ratio=1.05,
        max_deflection=0.12,
        no_tension=True,
        ground=(
            GroundCheck(
                point="laser_head",
                r=laser,
                ground_axes=("z",),
                bands_hz=bands,
                ground_rms={"z": np.full(bands.size, 1e-7)},
                criterion="VC-C",
                point_axes=("z",),
            ),
        ),
    )
    return tuple(run_checks(result, limits))


CHECK_KEYS = {"name", "passed", "value", "limit", "margin", "detail", "kind", "unit"}


def test_check_json_contract():
    results = check_results()
    failed = [r for r in results if not r.passed]
    assert failed and len(failed) < len(results)  # both kinds of outcome
    doc = strict_loads(to_json(check_payload(results, ELI)))
    assert {"passed", "checks", "summary"} <= doc.keys()
    assert doc["passed"] is False
    assert doc["summary"] == {"checks": len(results), "failed": len(failed)}
    assert len(doc["checks"]) == len(results)
    for c, r in zip(doc["checks"], results, strict=True):
        assert CHECK_KEYS <= c.keys()
        assert (c["name"], c["passed"], c["kind"]) == (r.name, r.passed, r.kind)
        assert (c["value"], c["margin"]) == (r.value, r.margin)
        # the limit is echoed to 15 significant digits (a converted input's
        # round-off dropped): at most half a unit in the 15th digit away
        assert c["limit"] == (
            r.limit if r.limit is None else pytest.approx(r.limit, rel=5e-15)
        )
        assert c["detail"] == r.detail
        assert c["unit"] == CHECK_UNITS[r.kind]
    assert {c["kind"] for c in doc["checks"]} >= {"frequency", "avoid", "ground"}


def test_check_json_when_everything_passes():
    results = [r for r in check_results() if r.passed]
    doc = strict_loads(to_json(check_payload(results, ELI)))
    assert doc["passed"] is True and doc["summary"]["failed"] == 0


def test_check_table_plain_text():
    results = check_results()
    text = check_table(results, "ELI", ELI, color=False)
    assert ANSI not in text
    for r in results:
        assert r.name in text
        if r.margin is not None:
            assert margin_text(r.margin) in text
    failed = [r for r in results if not r.passed]
    assert "Why they fail:" in text
    assert f"FAIL: {len(failed)} of {len(results)} checks failed" in text
    assert text.count("FAIL ") == len(failed)  # one marked row per failure
    assert ANSI in check_table(results, "ELI", ELI, color=True)


def test_junit_xml_one_testcase_per_check():
    results = check_results()
    root = ET.fromstring(junit_xml(results, "ELI", ELI))
    failed = [r for r in results if not r.passed]
    assert root.tag == "testsuites"
    assert root.get("tests") == str(len(results))
    assert root.get("failures") == str(len(failed))
    (suite,) = root.findall("testsuite")
    cases = suite.findall("testcase")
    assert [c.get("name") for c in cases] == [r.name for r in results]
    for case, r in zip(cases, results, strict=True):
        assert case.get("classname") == f"eli_vib.{r.kind}"
        failures = case.findall("failure")
        assert len(failures) == (0 if r.passed else 1)
        if failures:
            assert failures[0].get("message") == r.detail
    assert len(suite.findall("testcase/failure")) == len(failed)


def test_junit_suites_of_files_with_one_name_are_told_apart():
    results = check_results()
    reports = [
        FileReport("a/p.yaml", "ELI", results),
        FileReport("b/q.yaml", "ELI", results),  # the same name: by file
        FileReport("c/r.yaml", "other", results),  # its own name: unchanged
        FileReport("bad.yaml", "", None, ["bad.yaml:1:1: not a mapping"]),
    ]
    root = ET.fromstring(junit_files_xml(reports))
    assert [s.get("name") for s in root.findall("testsuite")] == [
        "eli-vib check: ELI (p.yaml)",
        "eli-vib check: ELI (q.yaml)",
        "eli-vib check: other",
        "eli-vib check: bad.yaml",
    ]
    same_name = [
        FileReport("a/p.yaml", "ELI", results),
        FileReport("b/p.yaml", "ELI", results),
    ]
    root = ET.fromstring(junit_files_xml(same_name))  # one file name: the paths
    assert [s.get("name") for s in root.findall("testsuite")] == [
        "eli-vib check: ELI (a/p.yaml)",
        "eli-vib check: ELI (b/p.yaml)",
    ]
    twice = [FileReport("p.yaml", "ELI", results)] * 2  # one file twice: numbered
    root = ET.fromstring(junit_files_xml(twice))
    assert [s.get("name") for s in root.findall("testsuite")] == [
        "eli-vib check: ELI (p.yaml)",
        "eli-vib check: ELI (p.yaml) #2",
    ]


@pytest.mark.parametrize("margin", [1e-3, 4.9e-4, 1e-4, 1e-6, 1e-9, 1e-15, 5e-324])
@pytest.mark.parametrize("sign", [1, -1])
def test_margin_text_never_rounds_a_small_margin_to_zero(margin, sign):
    text = margin_text(sign * margin)
    assert text.endswith(" %")
    shown = float(text.removesuffix(" %"))
    assert shown != 0 and math.copysign(1, shown) == sign, text


@given(st.floats(min_value=-1e4, max_value=1e4, allow_nan=False).filter(bool))
def test_margin_text_is_close_and_never_a_false_zero(margin):
    text = margin_text(margin)
    shown = float(text.removesuffix(" %"))
    pct = 100 * margin
    assert shown != 0 and math.copysign(1, shown) == math.copysign(1, margin), text
    # One decimal place (0.05 points) or three significant digits (0.5 %).
    assert abs(shown - pct) <= max(0.05, 5e-3 * abs(pct)) * (1 + 1e-12), text


def test_margin_text_of_no_margin():
    assert margin_text(None) == "—"
    assert margin_text(0.0) == "+0.0 %"  # an exact zero may say so


# --- files ------------------------------------------------------------------


def test_write_atomic_leaves_no_temporary_file(tmp_path):
    target = tmp_path / "out.json"
    write_atomic(target, "first\n")
    write_atomic(target, "second\n")  # replacing an existing file
    assert target.read_text(encoding="utf-8") == "second\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_failed_write_keeps_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old", encoding="utf-8")
    with pytest.raises(UnicodeEncodeError):
        write_atomic(target, "half \ud800 written")  # a lone surrogate: not UTF-8
    assert target.read_text(encoding="utf-8") == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_guard_output_refuses_an_input(tmp_path):
    source = tmp_path / "p.yaml"
    source.write_text(FLAT, encoding="utf-8")
    with pytest.raises(UsageError) as info:
        guard_output(str(source), [str(source)])
    assert (
        str(info.value)
        == f"--output {source} is an input file; refusing to overwrite it"
    )
    # The same file by another name is the same file.
    (tmp_path / "sub").mkdir()
    other_name = tmp_path / "sub" / ".." / "p.yaml"
    link = tmp_path / "link.yaml"
    link.symlink_to(source)
    for alias in (other_name, link):
        with pytest.raises(UsageError, match="is an input file"):
            guard_output(str(alias), [None, str(source)], "--junit")
    assert source.read_text(encoding="utf-8") == FLAT


def test_guard_output_lets_other_paths_through(tmp_path):
    source = tmp_path / "p.yaml"
    source.write_text(FLAT, encoding="utf-8")
    guard_output(None, [str(source)])  # stdout
    guard_output(str(tmp_path / "new.json"), [str(source)])
    with pytest.raises(UsageError, match="is a directory"):
        guard_output(str(tmp_path), [str(source)])


def _sparkline_by_loop(freq_hz, amp, width=48, log=True):
    """The per-bin loop the vectorised sparkline replaced (the oracle)."""
    spark = "▁▂▃▄▅▆▇█"
    f = np.asarray(freq_hz, float)
    a = np.abs(np.asarray(amp))
    log = log and f.min() > 0
    edges = (
        np.geomspace(f.min(), f.max(), width + 1)
        if log
        else np.linspace(f.min(), f.max(), width + 1)
    )
    vals = np.empty(width)
    for j in range(width):
        sel = (f >= edges[j]) & (f <= edges[j + 1])
        if sel.any():
            vals[j] = a[sel].max()
        else:
            mid = (
                np.sqrt(edges[j] * edges[j + 1])
                if log
                else 0.5 * (edges[j] + edges[j + 1])
            )
            vals[j] = a[int(np.argmin(np.abs(f - mid)))]
    finite = vals[np.isfinite(vals) & (vals > 0)]
    if finite.size == 0:
        return " " * width
    top, bottom = np.log10(finite.max()), np.log10(finite.min())
    span = max(top - bottom, 1e-12)
    return "".join(
        spark[-1]
        if np.isinf(x)
        else " "
        if not x > 0
        else spark[round((np.log10(x) - bottom) / span * (len(spark) - 1))]
        for x in vals
    )


@settings(max_examples=200, deadline=None)
@given(
    n=st.integers(2, 400),
    log=st.booleans(),
    seed=st.integers(0, 2**32 - 1),
    grid=st.booleans(),
    with_inf=st.booleans(),
)
def test_sparkline_matches_the_per_bin_loop(n, log, seed, grid, with_inf):
    rng = np.random.default_rng(seed)
    f = np.geomspace(0.1, 100.0, n) if grid else np.unique(rng.uniform(0.1, 100.0, n))
    a = rng.lognormal(0.0, 2.0, f.size)
    if with_inf:
        a[rng.integers(0, f.size)] = np.inf
    assert sparkline(f, a, log=log) == _sparkline_by_loop(f, a, log=log)
