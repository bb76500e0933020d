"""Regenerate expected.json of the random corpus from the current messages (review the diff!).

Each ``psd_*.csv`` is a floor PSD given with ``eli-vib random PLATFORM --psd FILE``
(PLATFORM: configs/optical-table-air.yaml); each ``section_*.yaml`` a platform
whose ``random:`` section is bad, run as ``eli-vib random FILE``. Every one
must be refused with exit code 2 and one positioned line.

Usage: python tests/bad_inputs/random/regenerate.py
"""

import json
import subprocess
import sys
from pathlib import Path

here = Path(__file__).parent
PLATFORM = here.parent.parent.parent / "configs" / "optical-table-air.yaml"


def argv(f: Path) -> list[str]:
    if f.suffix == ".csv":
        return ["random", str(PLATFORM), "--psd", str(f), "--format", "json"]
    return ["random", str(f), "--format", "json"]


if __name__ == "__main__":
    expected = {}
    for f in sorted([*here.glob("psd_*.csv"), *here.glob("section_*.yaml")]):
        r = subprocess.run(
            [sys.executable, "-m", "eli_vib.cli", *argv(f)],
            capture_output=True,
            text=True,
            check=False,
        )
        assert r.returncode == 2, (f, r.returncode)
        expected[f.name] = [x.replace(str(f), "{file}") for x in r.stderr.splitlines()]
    (here / "expected.json").write_text(
        json.dumps(expected, indent=1, ensure_ascii=False) + "\n", encoding="utf-8"
    )
