"""Re-run the commands shown in README.md and docs/*.md and refresh their outputs.

Every fenced ``console`` block whose first line is ``$ eli-vib ...`` holds
that command's real output (stdout, then stderr), run from the project's
root. ``tests/test_docs.py`` checks that they still match; run this script
after a change of output:

    python docs/update_readme.py                 # README.md and every docs page
    python docs/update_readme.py docs/modal.md   # only the files named

A block whose recorded output is empty is filled in, so a new example is
written as its command line alone.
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
DOCS = ROOT / "docs"
BLOCK = re.compile(r"```console\n\$ (eli-vib [^\n]*)\n(.*?)```", re.DOTALL)


def pages() -> list[Path]:
    """README.md, then every Markdown page of docs/, in name order."""
    return [README, *sorted(DOCS.glob("*.md"))]


def run(command: str) -> str:
    """Output of one documented command, as a user sees it in a pipe."""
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


def refresh(path: Path) -> bool:
    """Rewrite the console blocks of one file; True if it changed."""
    text = path.read_text(encoding="utf-8")
    new = BLOCK.sub(lambda m: f"```console\n$ {m.group(1)}\n{run(m.group(1))}```", text)
    if new == text:
        return False
    path.write_text(new, encoding="utf-8")
    return True


def main(argv: list[str] | None = None) -> None:
    """Refresh the files named on the command line, else every page."""
    names = sys.argv[1:] if argv is None else argv
    targets = [Path(n).resolve() for n in names] or pages()
    for path in targets:
        if refresh(path):
            print(f"updated {path.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
