"""Inputs of issue 15 (sections 3-5): bounds, positioned errors and one-line messages."""

from __future__ import annotations

import shutil

from conftest import CONFIGS, run_cli


def _platform(tmp_path):
    for name in ("eli-np-platform.yaml", "ground-site.csv"):
        shutil.copy(CONFIGS / name, tmp_path / name)
    return tmp_path / "eli-np-platform.yaml"


def test_the_same_band_twice_is_a_positioned_error(tmp_path, capsys):
    # `4` and `4.0` are two YAML keys but one band: before the fix, sorting the
    # pairs compared the levels and raised TypeError (an internal error).
    f = _platform(tmp_path)
    lim = tmp_path / "lim.yaml"
    lim.write_text(
        "limits:\n"
        "  response:\n"
        "    - point: laser_head\n"
        "      ground:\n"
        "        bands: {4: {x: 2.0e-6, y: 2.0e-6, z: 5.0e-6}, "
        "4.0: {x: 2.5e-6, y: 2.5e-6, z: 6.0e-6}}\n"
        "      criterion: VC-D\n"
    )
    code, out, err = run_cli(["check", f, "--limits", lim], capsys)
    assert code == 2
    assert out == ""
    assert err == (
        f"{lim}:5:60: limits.response[0].ground.bands.4.0: band 4 Hz is given twice "
        "(as '4' and as '4.0'): give each band once\n"
    )
