"""Regenerate expected.json from the current messages (review the diff!).

Usage: python tests/bad_inputs/regenerate.py
"""

import json
import subprocess
import sys
from pathlib import Path

here = Path(__file__).parent
expected = {}
for f in sorted(here.glob("*.yaml")):
    r = subprocess.run(
        [sys.executable, "-m", "eli_vib.cli", "modal", str(f)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 2, (f, r.returncode)
    expected[f.name] = [x.replace(str(f), "{file}") for x in r.stderr.splitlines()]
(here / "expected.json").write_text(
    json.dumps(expected, indent=1, ensure_ascii=False) + "\n", encoding="utf-8"
)
