"""Whole-process timings of operating points and run-ups (issue 18, section 1).

Usage::

    python benchmarks/bench_operating.py [--repeats N]

Targets: ``sweep --at-hz`` of one frequency costs no more than ``modal`` + 5 %;
a 1,000-speed run-up no more than a 1,000-point sweep. Each case runs as a
process (interpreter start-up, imports, the file read from the cache, output
to a pipe), the cases interleaved so that the machine's load falls on all
alike; the median CPU time (user + system) of N runs of each is reported
with its ratio to the case it is held against.

Until the command line has ``--at-hz``, the operating point runs through
``eli_vib.api.operating`` after importing the command line's own modules
(what ``eli-vib sweep --at-hz`` will load), and the run-up through
``eli_vib.api.sweep``, the same call the command makes.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MACHINE = ROOT / "configs" / "machine-unbalance.yaml"

AT_HZ = """
import sys
import eli_vib.cli.commands  # the command line's own imports
from eli_vib.api._operating import operating  # api.operating once exported
sys.stdout.write(operating(sys.argv[1], at_hz="25").to_table())
"""
SWEEP = """
import sys
from eli_vib.api import sweep
kw = {"f_from_hz": 5.0, "f_to_hz": 25.0} if sys.argv[2] == "force" else {}
if sys.argv[2] == "force":
    kw["force"], kw["at"] = "Fz", "fan_bearing"
sys.stdout.write(sweep(sys.argv[1], points=1000, note=lambda s: None, **kw).to_json())
"""


def cpu_seconds(cmd: list[str]) -> float:
    """User + system CPU time of one run of ``cmd`` [s] (its output discarded)."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    if status:
        raise SystemExit(f"failed: {' '.join(cmd)}")
    return usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args()
    py = sys.executable
    cli = str(Path(py).with_name("eli-vib"))
    with tempfile.TemporaryDirectory() as tmp:
        at, sw = Path(tmp) / "at.py", Path(tmp) / "sweep.py"
        at.write_text(AT_HZ)
        sw.write_text(SWEEP)
        cases = {
            "modal": [cli, "modal", str(MACHINE)],
            "sweep --at-hz 25": [py, str(at), str(MACHINE)],
            "run-up, 1000 speeds": [py, str(sw), str(MACHINE), "runup"],
            "sweep, 1000 points": [py, str(sw), str(MACHINE), "force"],
        }
        for cmd in cases.values():  # warm the cache and the compiled files
            cpu_seconds(cmd)
        times: dict[str, list[float]] = {k: [] for k in cases}
        for _ in range(args.repeats):
            for name, cmd in cases.items():
                times[name].append(cpu_seconds(cmd))
    med = {k: statistics.median(v) for k, v in times.items()}
    against = {"sweep --at-hz 25": "modal", "run-up, 1000 speeds": "sweep, 1000 points"}
    for name, t in med.items():
        ref = against.get(name)
        ratio = f"  {t / med[ref]:.3f} x {ref}" if ref else ""
        print(f"{name:22s} {1000 * t:7.1f} ms{ratio}")


if __name__ == "__main__":
    main()
