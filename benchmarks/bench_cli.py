"""Whole-process timings of eli-vib's commands, as ratios to ``import numpy``.

Usage::

    python benchmarks/bench_cli.py [--repeats N] [--python PATH]

Each command runs as a user waits for it (interpreter start-up, imports,
parsing, output to a pipe), interleaved with the baseline
``python -c "import numpy"`` of the same interpreter, and the median of N
runs of each is reported as a ratio to the baseline's median. A loaded or
slower machine slows every command and the baseline alike, so the ratios
travel between machines where absolute times do not (a 2-core machine under
load misses absolute figures by 3-5x).

``--python PATH`` times another installation: the commands run with the
``eli-vib`` script beside PATH (else ``PATH -m eli_vib.cli``) and the
baseline with PATH, so that two versions are compared on the same machine,
each against its own baseline.

The commands (targets of issue 15 in brackets):

- ``modal`` of the example, cold: the cache off (``ELI_VIB_NO_CACHE=1``), so
  YAML and pydantic load every time [<= 2.5];
- ``modal`` of the example, cached: a file seen before (a private cache
  folder, ``ELI_VIB_CACHE_DIR``, warmed by the first run) [<= 1.6];
- ``sweep`` of 100,000 points of the example (table output);
- ``simulate`` of the example under El Centro 1940 (PEER ``.AT2``);
- ``spectrum`` of that record at 200 periods x 3 dampings [<= 1.5x cached
  ``modal``].
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
PLATFORM = str(ROOT / "configs" / "eli-np-platform.yaml")
RECORD = str(ROOT / "tests" / "data" / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2")

TARGETS = {"modal (cold)": 2.5, "modal (cached)": 1.6}
"""Ratio to ``import numpy`` that issue 15 asks for."""


def machine() -> str:
    """One line naming the machine the figures come from."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        load = f"load average {os.getloadavg()[0]:.2f}"
    except OSError:
        load = "load unknown"
    return (
        f"{cpu}, {os.cpu_count()} CPU, {platform.system()} {platform.release()}, "
        f"Python {platform.python_version()}, {load}"
    )


def tool(python: str) -> list[str]:
    """The ``eli-vib`` command of the installation of ``python``."""
    script = Path(python).parent / "eli-vib"
    return [str(script)] if script.exists() else [python, "-m", "eli_vib.cli"]


def commands(python: str) -> dict[str, tuple[list[str], dict[str, str]]]:
    """Name -> (argv, extra environment) of every timed process."""
    t = tool(python)
    return {
        "import numpy": ([python, "-c", "import numpy"], {}),
        "modal (cold)": ([*t, "modal", PLATFORM], {"ELI_VIB_NO_CACHE": "1"}),
        "modal (cached)": ([*t, "modal", PLATFORM], {}),
        "sweep 100,000 points": (
            [*t, "sweep", PLATFORM, "--base", "Z", "--points", "100000"],
            {},
        ),
        "simulate El Centro": ([*t, "simulate", PLATFORM, "--ground", RECORD], {}),
        "spectrum 200 T x 3 zeta": (
            [
                *t,
                "spectrum",
                RECORD,
                "--periods",
                "0.02:10:200",
                "--damping",
                "0.02,0.05,0.1",
            ],
            {},
        ),
    }


def wall(argv: list[str], env: dict[str, str]) -> float:
    """Wall time [s] of one process, its output to a pipe that is discarded."""
    t0 = time.perf_counter()
    subprocess.run(
        argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env
    )
    return time.perf_counter() - t0


def measure(python: str, repeats: int) -> dict[str, float]:
    """Median wall time [s] of each command, runs interleaved."""
    # An installed eli-vib runs from .pyc files (pip compiles them), as numpy
    # does; PYTHONDONTWRITEBYTECODE would make every run compile the sources
    # again, a cost no user pays.
    base = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    with tempfile.TemporaryDirectory(prefix="eli-vib-bench-") as cache:
        os.chmod(cache, 0o700)  # the cache refuses a folder others can write
        base["ELI_VIB_CACHE_DIR"] = cache
        runs = {
            name: (argv, {**base, **extra})
            for name, (argv, extra) in commands(python).items()
        }
        for argv, env in runs.values():  # warm the OS file cache, .pyc, the cache
            wall(argv, env)
        times: dict[str, list[float]] = {name: [] for name in runs}
        for _ in range(repeats):
            for name, (argv, env) in runs.items():
                times[name].append(wall(argv, env))
    return {name: statistics.median(t) for name, t in times.items()}


def report(t: dict[str, float], python: str, repeats: int) -> str:
    """The table of medians and ratios."""
    numpy = t["import numpy"]
    lines = [
        f"whole process, median of {repeats} interleaved runs, {python}",
        f"machine: {machine()}",
        f"  {'command':<26} {'median [ms]':>11} {'/ numpy':>8} {'/ modal':>8}",
    ]
    for name, v in t.items():
        target = TARGETS.get(name)
        note = f"  (target <= {target})" if target else ""
        if name.startswith("spectrum"):
            note = "  (target <= 1.5 x modal)"
        lines.append(
            f"  {name:<26} {1000 * v:11.1f} {v / numpy:8.2f} "
            f"{v / t['modal (cached)']:8.2f}{note}"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> dict[str, float]:
    """Measure and print; the medians [s] are returned for benchmarks/run.py."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=11, help="runs of each")
    parser.add_argument(
        "--python",
        default=sys.executable,
        help="interpreter of the installation to time (default: this one)",
    )
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    t = measure(args.python, args.repeats)
    print(report(t, args.python, args.repeats))
    return t


if __name__ == "__main__":
    main()
