"""Per-band results of ``check``: the JSON ``bands``, the band tables.

References are independent of the code that computes the bands: the floor
levels are read from the input itself (the site CSV, or the VC-A levels of
/work/shared/reference/criteria.md, Gordon 1999), the limits are the
criteria.md table values, and the governing band is recomputed as the
argmax of response / limit from the JSON's own numbers.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

import eli_vib
from eli_vib.checks import BandResult, CheckResult
from eli_vib.report.check import check_payload, check_table
from eli_vib.report.common import to_json

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
ELI = str(CONFIGS / "eli-np-platform.yaml")
PASS = str(CONFIGS / "limits-pass.yaml")
FAIL = str(CONFIGS / "limits-fail.yaml")
OPTICAL = CONFIGS / "optical-table-air.yaml"

# criteria.md, Gordon (1999) / IEST-RP-CC012: VC levels [µm/s RMS] above 8 Hz.
VC_UM_S = {"VC-A": 50.0, "VC-C": 12.5, "VC-E": 3.12, "VC-G": 0.78}

# The JSON writes 17-digit floats and echoes limits at 15 digits; 1e-12
# relative is far above that round-off and far below any real difference.
RTOL = 1e-12


def quiet(_line: str) -> None:
    """Swallow warnings."""


def doc_of(run) -> dict:
    return json.loads(run.to_json(), parse_constant=lambda c: pytest.fail(c))


def ground_entries(doc: dict) -> dict[str, dict]:
    return {c["name"]: c for c in doc["checks"] if c["kind"] == "ground"}


@pytest.fixture(scope="module")
def passing():
    return eli_vib.check(ELI, limits=PASS, note=quiet)


@pytest.fixture(scope="module")
def failing():
    return eli_vib.check(ELI, limits=FAIL, note=quiet)


def site_levels() -> dict[float, dict[str, float]]:
    """configs/ground-site.csv, read here with the csv module."""
    rows = [r for r in (CONFIGS / "ground-site.csv").read_text().splitlines()]
    body = [r for r in rows if r and not r.startswith("#")]
    out = {}
    for rec in csv.DictReader(body):
        out[float(rec["band_hz"])] = {a: float(rec[a]) for a in "xyz"}
    return out


def test_json_bands_floor_is_the_site_spectrum_and_governing_is_the_value(passing):
    doc = doc_of(passing)
    checks = ground_entries(doc)
    assert set(checks) == {f"ground: laser_head {a} (VC-C)" for a in "xyz"}
    site = site_levels()
    for name, c in checks.items():
        axis = name.split()[2]
        bands = c["bands"]
        assert [set(b) for b in bands] == [
            {"centre_hz", "floor", "response", "limit", "ratio"}
        ] * len(bands)
        centres = [b["centre_hz"] for b in bands]
        # VC-C's range is 1-80 Hz (criteria.md): the CSV's bands inside it
        assert centres == sorted(f for f in site if 1 <= f <= 80)
        for b in bands:
            assert b["floor"] == pytest.approx(site[b["centre_hz"]][axis], rel=RTOL)
            assert b["limit"] == pytest.approx(VC_UM_S["VC-C"] * 1e-6, rel=RTOL)
            assert b["ratio"] == pytest.approx(b["response"] / b["limit"], rel=RTOL)
        worst = max(bands, key=lambda b: b["response"] / b["limit"])
        assert c["value"] == pytest.approx(worst["response"], rel=RTOL)
        assert c["limit"] == pytest.approx(worst["limit"], rel=RTOL)
        assert c["passed"] == all(b["ratio"] <= 1 for b in bands)


def test_json_bands_of_a_vc_a_floor_follow_criteria_md(failing):
    # limits-fail: ground {curve: VC-A} on x, y, z against VC-E. criteria.md:
    # VC-A is 50 µm/s from 8 Hz up and constant acceleration (50 * 8 / f)
    # between 4 and 8 Hz; below 4 Hz eli-vib holds the 4 Hz value (100 µm/s,
    # docs/criteria.md, a choice the reference leaves open).
    checks = ground_entries(doc_of(failing))
    assert len(checks) == 3
    for c in checks.values():
        assert not c["passed"]
        for b in c["bands"]:
            f = b["centre_hz"]
            vc_a = 50.0 if f >= 8 else 50.0 * 8 / max(f, 4.0)
            assert b["floor"] == pytest.approx(vc_a * 1e-6, rel=RTOL)
            assert b["limit"] == pytest.approx(VC_UM_S["VC-E"] * 1e-6, rel=RTOL)
        ratios = [b["ratio"] for b in c["bands"]]
        assert c["value"] == pytest.approx(
            c["bands"][int(np.argmax(ratios))]["response"], rel=RTOL
        )


def test_existing_json_keys_are_kept(passing):
    c = ground_entries(doc_of(passing))["ground: laser_head z (VC-C)"]
    assert {
        "name",
        "passed",
        "value",
        "limit",
        "margin",
        "detail",
        "kind",
        "unit",
    } <= set(c)
    assert c["unit"] == "m/s"


def test_floor_is_null_on_an_axis_without_floor_input(tmp_path):
    path = tmp_path / "table.yaml"
    path.write_text(
        OPTICAL.read_text() + "limits:\n  response:\n    - point: interferometer\n"
        "      ground: {curve: VC-D, axes: [z]}\n      criterion: VC-C\n"
    )
    doc = doc_of(eli_vib.check(str(path), note=quiet))
    checks = ground_entries(doc)
    for axis in "xy":
        assert all(
            b["floor"] is None
            for b in checks[f"ground: interferometer {axis} (VC-C)"]["bands"]
        )
    # VC-D is flat at 6.25 µm/s (criteria.md) on the excited axis
    assert all(
        b["floor"] == pytest.approx(6.25e-6, rel=RTOL)
        for b in checks["ground: interferometer z (VC-C)"]["bands"]
    )


def test_an_unbounded_band_is_inf_in_the_json():
    bands = BandResult(
        np.array([4.0, 5.0]),
        np.array([1e-6, math.nan]),
        np.array([math.inf, 2e-6]),
        np.array([3.12e-6, 3.12e-6]),
        "z",
        "VC-E",
    )
    r = CheckResult("ground: p z (VC-E)", False, math.inf, 3.12e-6, None, "x",
                    "ground", bands=bands)  # fmt: skip
    doc = json.loads(to_json(check_payload([r], "f.yaml")))
    b = doc["checks"][0]["bands"]
    assert b[0]["response"] == "inf" and b[0]["ratio"] == "inf"
    assert b[1]["floor"] is None
    assert bands.governing == 0


def optical_failing(tmp_path) -> str:
    # The table's bounce is near 1.5 Hz: a VC-D floor (6.25 µm/s) comes out
    # amplified at resonance, far above VC-G's 0.78 µm/s.
    path = tmp_path / "optical-fail.yaml"
    path.write_text(
        OPTICAL.read_text()
        + "limits:\n  frequency_hz: {min: 0.5, max: 5.0}\n  response:\n"
        "    - point: interferometer\n      ground: {curve: VC-D}\n"
        "      criterion: VC-G\n"
    )
    return str(path)


def test_a_failing_optical_table_shows_its_band_tables_without_bands(tmp_path):
    run = eli_vib.check(optical_failing(tmp_path), note=quiet)
    assert not run.passed
    text = run.to_table(color=False)
    doc = doc_of(run)
    ground = ground_entries(doc)
    assert len(ground) == 3 and not any(c["passed"] for c in ground.values())
    for name, c in ground.items():
        if c["passed"]:
            assert f"Bands of {name}" not in text
            continue
        assert f"Bands of {name} (RMS velocity)" in text
        table = text.split(f"Bands of {name} (RMS velocity)")[1].split("\n\n")[1]
        rows = [line.split() for line in table.splitlines()[2:]]
        assert len(rows) == len(c["bands"])
        marked = [i for i, row in enumerate(rows) if row[-1] == "governing"]
        ratios = [b["ratio"] for b in c["bands"]]
        assert marked == [int(np.argmax(ratios))]
        for row, b in zip(rows, c["bands"], strict=True):
            # 4 significant digits in µm/s, as printed
            assert float(row[0]) == pytest.approx(b["centre_hz"], rel=5e-4)
            assert float(row[2]) == pytest.approx(1e6 * b["response"], rel=5e-4)
            assert float(row[3]) == pytest.approx(0.78, rel=1e-9)
    assert text.rstrip().splitlines()[-1].startswith("FAIL:")  # verdict last


def test_passing_ground_checks_show_bands_only_with_bands(passing):
    plain = passing.to_table(color=False)
    assert "Bands of" not in plain
    assert passing.to_table(color=False, bands=False) == plain
    full = passing.to_table(color=False, bands=True)
    for a in "xyz":
        assert f"Bands of ground: laser_head {a} (VC-C) (RMS velocity)" in full
    # the band tables go between the check table and the verdict: the rest
    # is the table without --bands
    head = plain.rsplit("PASS:", 1)[0]
    assert full.startswith(head)
    assert full.rstrip().splitlines()[-1] == plain.rstrip().splitlines()[-1]


def test_table_without_ground_checks_is_unchanged_by_bands():
    run = eli_vib.check(str(CONFIGS / "tall-table.yaml"), note=quiet)
    assert run.to_table(color=False, bands=True) == run.to_table(color=False)


def test_check_table_keeps_its_signature_defaults():
    r = CheckResult("frequency: mode 1 (Z)", True, 2.0, 1.0, 1.0, "ok", "frequency")
    assert check_table([r], "t", "f.yaml", color=False) == check_table(
        [r], "t", "f.yaml", color=False, bands=True
    )


def test_human_axes_make_up_the_value(tmp_path):
    # total: a_v = sqrt(sum (k a_w)^2) (ISO 2631-1 clause 6.5), k = 1.4, 1.4,
    # 1 for health (clause 7.2.3); Wk: the z value itself.
    path = tmp_path / "people.yaml"
    path.write_text(
        OPTICAL.read_text() + "limits:\n  response:\n"
        "    - point: laser\n"
        "      excitation: {force: Fz, amplitude: 50, frequency_hz: 3.0, at: interferometer}\n"
        "      human: {weighting: total, max_aw: 0.315, purpose: health}\n"
        "    - point: laser\n"
        "      excitation: {force: Fx, amplitude: 50, frequency_hz: 3.0, at: interferometer}\n"
        "      human: {weighting: Wd, max_aw: 0.315}\n"
    )
    doc = doc_of(eli_vib.check(str(path), note=quiet))
    human = [c for c in doc["checks"] if c["kind"] == "human"]
    assert len(human) == 2
    total = next(c for c in human if "total" in c["name"])
    axes = total["axes"]
    assert [(a["axis"], a["weighting"], a["k"]) for a in axes] == [
        ("x", "Wd", 1.4), ("y", "Wd", 1.4), ("z", "Wk", 1.0)
    ]  # fmt: skip
    a_v = math.sqrt(sum((a["k"] * a["a_w"]) ** 2 for a in axes))
    assert total["value"] == pytest.approx(a_v, rel=RTOL)
    assert axes[2]["a_w"] > 0
    wd = next(c for c in human if "Wd" in c["name"])
    assert [a["axis"] for a in wd["axes"]] == ["x", "y"]
    assert "k" not in wd["axes"][0]
    assert wd["value"] == pytest.approx(max(a["a_w"] for a in wd["axes"]), rel=RTOL)
