"""Re-run the commands shown in README.md and refresh their output blocks.

Every fenced ``console`` block whose first line is ``$ eli-vib ...`` holds
that command's real output (stdout, then stderr). ``tests/test_docs.py``
checks that they still match; run this script after a change of output:

    python docs/update_readme.py
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
BLOCK = re.compile(r"```console\n\$ (eli-vib [^\n]*)\n(.*?)```", re.DOTALL)


def run(command: str) -> str:
    """Output of one README command, as a user sees it in a pipe."""
    args = shlex.split(command)
    env = {k: v for k, v in os.environ.items() if k not in ("COLUMNS", "FORCE_COLOR")}
    env["NO_COLOR"] = "1"
    r = subprocess.run(
        [sys.executable, "-m", "eli_vib.cli", *args[1:]],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    text = r.stdout + r.stderr
    return "\n".join(line.rstrip() for line in text.splitlines()) + "\n"


def blocks(text: str) -> list[tuple[str, str]]:
    """(command, recorded output) of every console block."""
    return [(m.group(1), m.group(2)) for m in BLOCK.finditer(text)]


def main() -> None:
    """Rewrite README.md with fresh outputs."""
    text = README.read_text(encoding="utf-8")
    new = BLOCK.sub(lambda m: f"```console\n$ {m.group(1)}\n{run(m.group(1))}```", text)
    README.write_text(new, encoding="utf-8")


if __name__ == "__main__":
    main()
