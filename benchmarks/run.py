"""Benchmarks of eli-vib, each against a baseline measured in the same run.

Usage: python benchmarks/run.py [--quick]

Whole processes, as a user waits for them (start-up, parsing, output), median
of interleaved runs so that machine load hits every command alike:

1. ``eli-vib modal configs/eli-np-platform.yaml`` against
   ``python -c "import numpy"`` (target: ratio <= 2.5).
2. ``eli-vib sweep ... --base Z --points 100000`` (table output) against
   ``eli-vib modal`` on the same file (target: ratio <= 1.5).
3. ``eli-vib simulate ... --ground`` the El Centro ``.AT2`` record against
   ``eli-vib modal`` (target: ratio <= 2).

Then the in-process sweep kernel against a per-frequency numpy loop
(``bench_sweep.py``), the load cases of ``bench_load.py`` (100 ground
checks, 10,000 avoid entries, a 200,000-point JSON sweep, whole process), the
response spectrum (``bench_spectrum.py``) and 1,000,000 time steps against
``solve_ivp`` (``bench_transient.py``).
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
PLATFORM = str(ROOT / "configs" / "eli-np-platform.yaml")


# An installed eli-vib runs from .pyc files (pip compiles them at install),
# as numpy, the baseline, does. PYTHONDONTWRITEBYTECODE (set on some machines,
# this one included) would make every run compile eli-vib's sources again,
# about 50 ms that no user pays, so the commands run without it.
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def _wall(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(
        cmd,
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=ENV,
    )
    return time.perf_counter() - t0


def _tool() -> list[str]:
    script = Path(sys.executable).parent / "eli-vib"
    if script.exists():
        return [str(script)]
    found = shutil.which("eli-vib")
    return [found] if found else [sys.executable, "-m", "eli_vib.cli"]


def whole_process(repeats: int) -> dict[str, float]:
    """Median wall times [s] of the commands, interleaved."""
    tool = _tool()
    commands = {
        "numpy": [sys.executable, "-c", "import numpy"],
        "modal": [*tool, "modal", PLATFORM],
        "sweep": [*tool, "sweep", PLATFORM, "--base", "Z", "--points", "100000"],
        "help": [*tool, "--help"],
        "simulate": [
            *tool,
            "simulate",
            PLATFORM,
            "--ground",
            str(ROOT / "tests" / "data" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"),
        ],
    }
    for cmd in commands.values():  # warm the OS file cache and .pyc files
        _wall(cmd)
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(repeats):
        for name, cmd in commands.items():
            times[name].append(_wall(cmd))
    return {name: statistics.median(t) for name, t in times.items()}


def main() -> None:
    """Run every benchmark and print the figures."""
    quick = "--quick" in sys.argv
    repeats = 7 if quick else 21
    t = whole_process(repeats)
    print(f"whole process, median of {repeats} interleaved runs")
    print(f"  python -c 'import numpy'                  {1000 * t['numpy']:7.1f} ms")
    print(
        f"  eli-vib --help                            {1000 * t['help']:7.1f} ms"
        f"   ratio to numpy {t['help'] / t['numpy']:5.2f}"
    )
    print(
        f"  eli-vib modal eli-np-platform.yaml        {1000 * t['modal']:7.1f} ms"
        f"   ratio to numpy {t['modal'] / t['numpy']:5.2f}  (target <= 2.5)"
    )
    print(
        f"  eli-vib sweep ... --base Z --points 1e5   {1000 * t['sweep']:7.1f} ms"
        f"   ratio to modal {t['sweep'] / t['modal']:5.2f}  (target <= 1.5)"
    )
    print(
        f"  eli-vib simulate ... --ground El Centro     {1000 * t['simulate']:7.1f} ms"
        f"   ratio to modal {t['simulate'] / t['modal']:5.2f}  (target <= 2)"
    )
    import bench_load
    import bench_spectrum
    import bench_study
    import bench_sweep
    import bench_transient

    print("sweep kernel (100,000 frequencies, 6 DOF, in-process compute)")
    bench_sweep.main()
    print("load: small files asking for much work (whole process, median of 3)")
    bench_load.main()
    print("response spectrum (in-process compute)")
    bench_spectrum.main()
    print("transient: 1,000,000 time steps (in-process compute, about 15 s)")
    bench_transient.main()
    print("design studies: batched kernel (in-process) and whole studies")
    bench_study.main()


if __name__ == "__main__":
    main()
