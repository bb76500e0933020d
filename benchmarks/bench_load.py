"""Load benchmark: small files that ask for much work, whole process.

Targets (issue 9), on the 2-core CI machine: 100 ground checks <= 3 s,
10,000 avoid entries <= 5 s, a 200,000-point JSON sweep <= 4 s. Each is
printed with its ratio to ``python -c "import numpy"`` measured in the same
run, so that a slower machine shows as a slower baseline.

Run: ``python benchmarks/bench_load.py`` (eli-vib installed).
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
CONFIGS = ROOT / "configs"


def _wall(cmd: list[str], cwd: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run(
        cmd,
        cwd=cwd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        check=False,
        env=ENV,  # from .pyc files, as installed (see run.py)
    )
    return time.perf_counter() - t0


def _tool() -> list[str]:
    script = Path(sys.executable).parent / "eli-vib"
    return [str(script)] if script.exists() else [sys.executable, "-m", "eli_vib.cli"]


def write_inputs(folder: Path) -> None:
    """The load files: 100 ground checks, 10,000 avoid entries."""
    shutil.copy(CONFIGS / "eli-np-platform.yaml", folder / "p.yaml")
    shutil.copy(CONFIGS / "ground-site.csv", folder / "ground-site.csv")
    ground = "".join(
        f"    - {{point: laser_head, ground: {{spectrum: ground-site.csv}}, "
        f"criterion: VC-C}}  # {i}\n"
        for i in range(100)
    )
    (folder / "ground100.yaml").write_text("limits:\n  response:\n" + ground)
    avoid = "".join(
        f"    - {{name: m{i}, frequency_hz: {5 + 0.01 * i:.2f}, margin: 0.01}}\n"
        for i in range(10_000)
    )
    (folder / "avoid10k.yaml").write_text("limits:\n  avoid:\n" + avoid)


def run(repeats: int = 3) -> list[tuple[str, float, float]]:
    """(case, median seconds, target seconds) of each load case."""
    tool = _tool()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        write_inputs(folder)
        cases = {
            "numpy": ([sys.executable, "-c", "import numpy"], 0.0),
            "100 ground checks": (
                [*tool, "check", "p.yaml", "--limits", "ground100.yaml"],
                3.0,
            ),
            "10,000 avoid entries": (
                [*tool, "check", "p.yaml", "--limits", "avoid10k.yaml"],
                5.0,
            ),
            "200,000-point JSON sweep": (
                [
                    *tool,
                    "sweep",
                    "p.yaml",
                    "--base",
                    "Z",
                    "--points",
                    "200000",
                    "--format",
                    "json",
                    "-o",
                    "s.json",
                ],
                4.0,
            ),
        }
        times: dict[str, list[float]] = {name: [] for name in cases}
        for _ in range(repeats):  # interleaved
            for name, (cmd, _) in cases.items():
                times[name].append(_wall(cmd, folder))
    return [(n, statistics.median(times[n]), cases[n][1]) for n in cases]


def main() -> None:
    """Print the timings."""
    rows = run()
    base = rows[0][1]
    print(f"  {'python -c import numpy':34s} {base:6.2f} s")
    for name, t, target in rows[1:]:
        print(
            f"  {name:34s} {t:6.2f} s   target <= {target:.0f} s   "
            f"ratio to numpy {t / base:5.1f}"
        )


if __name__ == "__main__":
    main()
