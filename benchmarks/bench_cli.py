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
baseline with PATH, each installation against its own baseline. Given more
than once (``--python /tmp/venv-before/bin/python --python .venv/bin/python``)
every installation is timed in the same run, interleaved, and the ratios of
the later ones to the first are printed: a before/after comparison on one
machine under one load.

The commands (targets of issue 15 in brackets):

- ``modal`` of the example, cold: the cache off (``ELI_VIB_NO_CACHE=1``), so
  YAML and pydantic load every time [<= 2.5];
- ``modal`` of the example, first sight: the cache on but empty (a file
  never seen: YAML and pydantic, then the entry written);
- ``modal`` of the example, cached: a file seen before (a private cache
  folder, ``ELI_VIB_CACHE_DIR``, warmed by the first run) [<= 1.6];
- ``sweep`` of 100,000 points of the example (table output);
- ``check`` of the example against ``configs/limits-pass.yaml`` (a file seen
  before; no ``--plot``: drawing costs nothing where nothing is drawn);
- ``simulate`` of the example under El Centro 1940 (PEER ``.AT2``);
- ``spectrum`` of that record at 200 periods x 3 dampings [<= 1.5x cached
  ``modal``], and of its first 4,000 samples (the record size issue 15 names;
  a PEER file written into the run's temporary folder).
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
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
LIMITS = str(ROOT / "configs" / "limits-pass.yaml")

TARGETS = {"modal (cold)": 2.5, "modal (first sight)": 2.5, "modal (cached)": 1.6}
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


SHORT_SAMPLES = 4000
"""Samples of the shorter record (issue 15: "a 4,000-sample record")."""


def short_record(folder: Path) -> str:
    """The first :data:`SHORT_SAMPLES` samples of :data:`RECORD`, a PEER file."""
    lines = Path(RECORD).read_text().splitlines()
    values = " ".join(lines[4:]).split()[:SHORT_SAMPLES]
    dt = lines[3].split("DT=")[1].split()[0].rstrip(",")
    head = [*lines[:3], f"NPTS= {SHORT_SAMPLES}, DT= {dt} SEC"]
    rows = [" ".join(values[i : i + 5]) for i in range(0, len(values), 5)]
    path = folder / "first-4000.AT2"
    path.write_text("\n".join(head + rows) + "\n")
    return str(path)


def commands(
    python: str, short: str = RECORD
) -> dict[str, tuple[list[str], dict[str, str]]]:
    """Name -> (argv, extra environment) of every timed process.

    ``short``: the 4,000-sample record (:func:`short_record`).
    """
    t = tool(python)
    return {
        "import numpy": ([python, "-c", "import numpy"], {}),
        "modal (cold)": ([*t, "modal", PLATFORM], {"ELI_VIB_NO_CACHE": "1"}),
        "modal (first sight)": ([*t, "modal", PLATFORM], {FRESH: "1"}),
        "modal (cached)": ([*t, "modal", PLATFORM], {}),
        "sweep 100,000 points": (
            [*t, "sweep", PLATFORM, "--base", "Z", "--points", "100000"],
            {},
        ),
        "check (cached)": ([*t, "check", PLATFORM, "--limits", LIMITS], {}),
        "simulate El Centro": ([*t, "simulate", PLATFORM, "--ground", RECORD], {}),
        "spectrum 200 T x 3 zeta": (
            [*t, "spectrum", RECORD, *GRID],
            {},
        ),
        "spectrum 4,000 samples": ([*t, "spectrum", short, *GRID], {}),
    }


GRID = ("--periods", "0.02:10:200", "--damping", "0.02,0.05,0.1")
"""The spectrum's 200 periods x 3 damping ratios."""


FRESH = "ELI_VIB_BENCH_FRESH_CACHE"
"""Set in a command's environment: its cache folder is emptied before each run."""


def wall(argv: list[str], env: dict[str, str]) -> float:
    """Wall time [s] of one process, its output to a pipe that is discarded."""
    if env.get(FRESH):
        folder = Path(env["ELI_VIB_CACHE_DIR"])
        shutil.rmtree(folder, ignore_errors=True)
        folder.mkdir(mode=0o700)
    t0 = time.perf_counter()
    subprocess.run(
        argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env
    )
    return time.perf_counter() - t0


def measure(pythons: list[str], repeats: int) -> list[dict[str, float]]:
    """Median wall time [s] of each command of each installation, interleaved.

    Every round runs every command of every installation once, so that a
    change of load during the run hits them all alike.
    """
    # An installed eli-vib runs from .pyc files (pip compiles them), as numpy
    # does; PYTHONDONTWRITEBYTECODE would make every run compile the sources
    # again, a cost no user pays.
    base = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    with tempfile.TemporaryDirectory(prefix="eli-vib-bench-") as cache:
        short = short_record(Path(cache))
        runs = []
        for k, python in enumerate(pythons):
            folder = Path(cache) / str(k)  # one cache per installation
            folder.mkdir(mode=0o700)  # the cache refuses a folder others can write
            env = {**base, "ELI_VIB_CACHE_DIR": str(folder)}
            fresh = {"ELI_VIB_CACHE_DIR": str(Path(cache) / f"{k}-fresh")}
            runs.append(
                {
                    name: (argv, {**env, **extra, **(fresh if FRESH in extra else {})})
                    for name, (argv, extra) in commands(python, short).items()
                }
            )
        for run in runs:  # warm the OS file cache, .pyc files and the cache
            for argv, env in run.values():
                wall(argv, env)
        times: list[dict[str, list[float]]] = [{n: [] for n in r} for r in runs]
        for _ in range(repeats):
            for run, t in zip(runs, times, strict=True):
                for name, (argv, env) in run.items():
                    t[name].append(wall(argv, env))
    return [{n: statistics.median(v) for n, v in t.items()} for t in times]


def report(t: dict[str, float], python: str, repeats: int) -> str:
    """The table of medians and ratios."""
    numpy = t["import numpy"]
    lines = [
        f"whole process, median of {repeats} interleaved runs, {python}",
        f"  {'command':<26} {'median [ms]':>11} {'/ numpy':>8} {'/ cached':>8}",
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


def main(argv: list[str] | None = None) -> list[dict[str, float]]:
    """Measure and print; the medians [s] per installation are returned."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=11, help="runs of each")
    parser.add_argument(
        "--python",
        action="append",
        help="interpreter of an installation to time (repeatable: all are "
        "timed interleaved in one run; default: this one)",
    )
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    pythons = args.python or [sys.executable]
    results = measure(pythons, args.repeats)
    print(f"machine: {machine()}")
    for python, t in zip(pythons, results, strict=True):
        print(report(t, python, args.repeats))
    if len(results) > 1:
        first = results[0]
        print(f"ratio of each installation's / numpy to {pythons[0]}'s:")
        for python, t in zip(pythons[1:], results[1:], strict=True):
            print(f"  {python}")
            for name in t:
                new = t[name] / t["import numpy"]
                old = first[name] / first["import numpy"]
                print(f"    {name:<26} {new / old:6.2f}")
    return results


if __name__ == "__main__":
    main()
