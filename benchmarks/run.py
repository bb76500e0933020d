"""Benchmarks of eli-vib, each against a baseline measured in the same run.

Usage: python benchmarks/run.py [--quick] [--python PATH]

First the whole processes (``bench_cli.py``), as a user waits for them
(start-up, parsing, output), median of interleaved runs, each as a ratio to
``python -c "import numpy"`` measured in the same run so that machine load
hits every command and the baseline alike: cold and cached ``modal``, a
100,000-point ``sweep``, ``simulate`` and ``spectrum`` of El Centro 1940.
``--python PATH`` times another installation's commands (only those: the
in-process benchmarks below import the eli-vib of this interpreter).

Then the in-process sweep kernel against a per-frequency numpy loop
(``bench_sweep.py``), the load cases of ``bench_load.py`` (100 ground
checks, 10,000 avoid entries, a 200,000-point JSON sweep, whole process), the
response spectrum (``bench_spectrum.py``), 1,000,000 time steps against
``solve_ivp`` (``bench_transient.py``) and the design studies
(``bench_study.py``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))


def main() -> None:
    """Run every benchmark and print the figures."""
    parser = argparse.ArgumentParser(description="eli-vib benchmarks")
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    parser.add_argument(
        "--python",
        action="append",
        help="time this installation's commands (repeatable: compared in one run)",
    )
    args = parser.parse_args()
    import bench_cli

    cli_args = ["--repeats", "5" if args.quick else "15"]
    if args.python:
        bench_cli.main([*cli_args, *(a for p in args.python for a in ("--python", p))])
        return
    bench_cli.main(cli_args)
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
