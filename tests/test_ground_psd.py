"""limits.response with ground: {psd: ...}: a measured floor PSD straight into the VC check."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from eli_vib.cli import main
from eli_vib.physics.criteria import third_octave_bands

PLATFORM = """\
name: psd floor
body: {mass: 1000.0, radii_of_gyration: {x: 0.5, y: 0.5, z: 0.5}}
supports:
  symmetric:
    a: 0.6
    b: 0.4
    h: 0.2
    stiffness: {x: 2.0e5, y: 2.0e5, z: 4.0e5}
    damping: {x: 300.0, y: 300.0, z: 600.0}
points: {optic: [0.2, 0.1, 0.3]}
limits:
  response:
    - point: optic
      ground: {psd: {GROUND}, axes: [z]}
      criterion: VC-C
"""

S0_G2 = 1e-9  # a flat floor acceleration PSD [g^2/Hz]
G = 9.80665


def _run(tmp_path, capsys, ground: str) -> dict:
    p = tmp_path / "p.yaml"
    p.write_text(PLATFORM.replace("{GROUND}", ground))
    code = main(["check", str(p), "--format", "json"])
    out = capsys.readouterr()
    assert code in (0, 1), out.err
    return json.loads(out.out)


def test_a_flat_psd_gives_the_closed_form_band_velocity(tmp_path, capsys):
    table = f"{{table: [[1.0, {S0_G2:g}], [200.0, {S0_G2:g}]], units: g2/Hz}}"
    doc = _run(tmp_path, capsys, table)
    (ground,) = [c for c in doc["checks"] if c["name"].startswith("ground: optic z")]
    rows = ground["bands"]
    assert rows, "the PSD spans whole bands: each is checked"
    s0 = S0_G2 * G**2  # (m/s^2)^2/Hz
    for row in rows:
        b = third_octave_bands(row["centre_hz"], row["centre_hz"])
        lo, hi = float(b.lower_hz[0]), float(b.upper_hz[0])
        # v^2 = integral of S0 / (2 pi f)^2 over the band, in closed form
        expected = math.sqrt(s0 / (4 * math.pi**2) * (1 / lo - 1 / hi))
        # the PSD is flat (its log-log interpolation exact); the band integral
        # of 1/f^2 is numerical (a fine log grid, ~1e-5), the table shows 4 digits
        assert row["floor"] == pytest.approx(expected, rel=1e-4)
    # bands wholly inside 1-200 Hz only
    assert rows[0]["centre_hz"] >= 1.25 and rows[-1]["centre_hz"] <= 160


def test_a_psd_file_is_read_and_a_change_of_it_is_seen(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ELI_VIB_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("ELI_VIB_NO_CACHE", raising=False)
    csv = tmp_path / "floor.csv"
    csv.write_text("frequency_hz,psd_g2_hz\n1,1e-9\n200,1e-9\n")
    first = _run(tmp_path, capsys, "{file: floor.csv, units: g2/Hz}")
    csv.write_text("frequency_hz,psd_g2_hz\n1,4e-9\n200,4e-9\n")
    second = _run(tmp_path, capsys, "{file: floor.csv, units: g2/Hz}")
    (g1,) = [c for c in first["checks"] if c["name"].startswith("ground: optic z")]
    (g2,) = [c for c in second["checks"] if c["name"].startswith("ground: optic z")]
    f1 = np.array([r["floor"] for r in g1["bands"]])
    f2 = np.array([r["floor"] for r in g2["bands"]])
    np.testing.assert_allclose(f2, 2 * f1, rtol=1e-9)  # 4x the PSD: 2x the RMS


@pytest.mark.parametrize(
    ("ground", "message"),
    [
        ("{table: [[1.0, 1e-9], [200.0, 1e-9]]}", "units"),
        ("{file: missing.csv, units: g2/Hz}", "no such PSD file"),
        ("{table: [[1.0, 1e-9]], units: g2/Hz, file: x.csv}", "exactly one"),
    ],
)
def test_bad_psd_grounds_are_one_positioned_line(tmp_path, capsys, ground, message):
    p = tmp_path / "p.yaml"
    p.write_text(PLATFORM.replace("{GROUND}", ground))
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and "p.yaml:" in err
    assert "limits.response[0].ground.psd" in err
