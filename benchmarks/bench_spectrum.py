"""Benchmark of the response spectrum behind ``eli-vib spectrum``.

Every time here is process CPU time (``time.process_time``, or the children's
CPU time for whole processes), median of interleaved runs: the machine is
shared, and CPU time is what load changes least.

* The kernel: 200 periods x 3 damping ratios of the whole El Centro 1940
  record (``tests/data``, 5,372 samples at 0.01 s), today's
  ``sdof.peaks_of_pairs`` against the code before issue 15's speed-ups,
  kept verbatim in ``tests/test_spectrum_kernel.py`` (the reference its
  tests compare to, 1e-9), run alternately in one process; and, with
  ``--before-python PATH`` (an interpreter with another version installed),
  against that version's kernel: the two timed in child processes run
  alternately, each its own CPU time, one BLAS thread as ``eli-vib`` runs.
* The same spectrum of the first 5,000 samples against a plain per-step
  Python loop of the exact recursion (Chopra, Table 5.2.1), timed on 2
  periods and scaled.
* The table writer, laid out directly (as ``eli-vib spectrum`` does off a
  terminal) against rich drawing the same text.
* The whole command (``--periods 0.02:10:200 --damping 0.02,0.05,0.1``)
  against ``eli-vib modal`` of the example platform, a fresh process each,
  median of 5 (issue 15: <= 1.5x; it was 4.7x with scipy.signal's import on
  the path); with ``--before SRC`` (a copy of ``src/`` of another version),
  that version's ``spectrum`` is timed in the same rounds (``PYTHONPATH``).

Run: ``python benchmarks/bench_spectrum.py [--before SRC] [--before-python PATH]``
(eli-vib installed).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

# one BLAS thread, as ``eli-vib`` runs (its CLI sets these before numpy loads):
# idle BLAS threads would spin on the CPU time measured here
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

from eli_vib.config.records import read_record  # noqa: E402
from eli_vib.physics import sdof  # noqa: E402
from eli_vib.physics.sdof import response_spectrum  # noqa: E402

RECORD = Path(__file__).resolve().parent.parent / "tests" / "data"
RECORD = RECORD / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
PLATFORM = Path(__file__).resolve().parent.parent / "configs" / "eli-np-platform.yaml"
REFERENCE = Path(__file__).resolve().parent.parent / "tests" / "test_spectrum_kernel.py"


def loop_peak(acc: np.ndarray, dt: float, period: float, zeta: float) -> float:
    """Peak deformation by the textbook recursion, one step at a time."""
    w = 2 * np.pi / period
    wd = w * np.sqrt(1 - zeta**2)
    e = np.exp(-zeta * w * dt)
    s, c = np.sin(wd * dt), np.cos(wd * dt)
    a = e * (zeta / np.sqrt(1 - zeta**2) * s + c)
    b = e * s / wd
    cc = (
        1
        / (w * w)
        * (
            2 * zeta / (w * dt)
            + e
            * (
                ((1 - 2 * zeta**2) / (wd * dt) - zeta / np.sqrt(1 - zeta**2)) * s
                - (1 + 2 * zeta / (w * dt)) * c
            )
        )
    )
    d = (
        1
        / (w * w)
        * (
            1
            - 2 * zeta / (w * dt)
            + e * ((2 * zeta**2 - 1) / (wd * dt) * s + 2 * zeta / (w * dt) * c)
        )
    )
    a2 = -e * (w / np.sqrt(1 - zeta**2) * s)
    b2 = e * (c - zeta / np.sqrt(1 - zeta**2) * s)
    c2 = (
        1
        / (w * w)
        * (
            -1 / dt
            + e
            * (
                (w / np.sqrt(1 - zeta**2) + zeta / (dt * np.sqrt(1 - zeta**2))) * s
                + c / dt
            )
        )
    )
    d2 = 1 / (w * w * dt) * (1 - e * (zeta / np.sqrt(1 - zeta**2) * s + c))
    p = -acc
    u = v = peak = 0.0
    for i in range(len(p) - 1):
        u, v = (
            a * u + b * v + cc * p[i] + d * p[i + 1],
            a2 * u + b2 * v + c2 * p[i] + d2 * p[i + 1],
        )
        peak = max(peak, abs(u))
    return peak


def main(argv: list[str] | None = None) -> None:
    """Print the kernel against the code before, the loop, the table, the CLI."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--before", help="src/ folder of another version to time")
    parser.add_argument(
        "--before-python", help="interpreter of another version: its kernel timed too"
    )
    parser.add_argument("--repeats", type=int, default=9, help="runs of each")
    args = parser.parse_args(argv)
    if args.before_python:
        today, before = kernel_versions(args.before_python, args.repeats)
        print(
            f"  kernel, today against {args.before_python}, CPU median of "
            f"{len(today)} runs each ({args.repeats} alternated child processes): "
            f"{statistics.median(today):6.1f} ms, before "
            f"{statistics.median(before):6.1f} ms: "
            f"{statistics.median(before) / statistics.median(today):.2f}x faster"
        )
    rec = read_record(RECORD)
    periods = np.geomspace(0.02, 10.0, 200)
    dampings = np.array([0.02, 0.05, 0.10])
    today_ms, before_ms = kernel_times(
        rec.acceleration_m_s2, rec.dt_s, periods, dampings, args.repeats
    )
    samples = rec.acceleration_m_s2.size
    print(
        f"  kernel, 200 periods x 3 dampings, El Centro ({samples:,} samples), "
        f"CPU median of {args.repeats}: {today_ms:6.1f} ms, before "
        f"{before_ms:6.1f} ms: {before_ms / today_ms:.2f}x faster"
    )
    acc, dt = rec.acceleration_m_s2[:5000], rec.dt_s
    response_spectrum(acc, dt, periods, dampings)  # warm up
    best = statistics.median(
        _time(lambda: response_spectrum(acc, dt, periods, dampings)) for _ in range(5)
    )
    t_loop = _time(lambda: [loop_peak(acc, dt, 1.0, z) for z in (0.02, 0.05)])
    scaled = t_loop / 2 * periods.size * dampings.size
    print(
        f"  200 periods x 3 dampings, 5,000 samples: {1e3 * best:6.1f} ms; "
        f"per-step loop {scaled:6.1f} s (2 oscillators timed, scaled): "
        f"ratio {scaled / best:,.0f}"
    )
    table_ms, rich_ms = table_times(acc, dt, periods, dampings)
    print(
        f"  table of that spectrum: {table_ms:5.1f} ms laid out, "
        f"{rich_ms:5.1f} ms by rich (the same text)"
    )
    t = process_times(before=args.before)
    line = (
        f"  whole process, CPU median of 5: spectrum {t['spectrum']:.3f} s, "
        f"modal {t['modal']:.3f} s: ratio {t['spectrum'] / t['modal']:.2f} "
        "(target <= 1.5)"
    )
    if "before" in t:
        line += (
            f"; the version before: spectrum {t['before']:.3f} s, ratio "
            f"{t['before'] / t['modal']:.2f}"
        )
    print(line)


def kernel_times(
    acc: np.ndarray,
    dt: float,
    periods: np.ndarray,
    dampings: np.ndarray,
    repeats: int,
) -> tuple[float, float]:
    """CPU medians [ms] of today's peaks and the reference's, alternated."""
    spec = importlib.util.spec_from_file_location("spectrum_reference", REFERENCE)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    period = np.tile(periods, dampings.size)
    zeta = np.repeat(dampings, periods.size)
    runs = {
        "today": lambda: sdof.peaks_of_pairs(acc, dt, period, zeta),
        "before": lambda: module.reference_peaks_of_pairs(acc, dt, period, zeta),
    }
    times: dict[str, list[float]] = {k: [] for k in runs}
    for fun in runs.values():  # warm up
        fun()
    for _ in range(repeats):
        for name, fun in runs.items():
            times[name].append(_time(fun))
    return (
        1e3 * statistics.median(times["today"]),
        1e3 * statistics.median(times["before"]),
    )


KERNEL_CHILD = """
import json, sys, time
import numpy as np
from eli_vib.config.records import read_record
from eli_vib.physics import sdof
rec = read_record(sys.argv[1])
acc, dt = rec.acceleration_m_s2, rec.dt_s
periods = np.geomspace(0.02, 10.0, 200)
period = np.tile(periods, 3)
zeta = np.repeat([0.02, 0.05, 0.10], periods.size)
sdof.peaks_of_pairs(acc, dt, period, zeta)  # warm up
times = []
for _ in range(3):
    t0 = time.process_time()
    sdof.peaks_of_pairs(acc, dt, period, zeta)
    times.append(1e3 * (time.process_time() - t0))
print(json.dumps(times))
"""
"""A child's kernel timing: 3 runs after a warm-up, CPU ms of each (JSON)."""


def kernel_versions(before: str, repeats: int) -> tuple[list[float], list[float]]:
    """CPU times [ms] of today's kernel and of ``before``'s, alternated children.

    Each child process (this interpreter, then ``before``) times the kernel
    three times after a warm-up; ``repeats`` rounds of the two alternate,
    so that both see the same load. One BLAS thread, as ``eli-vib`` runs.
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env.update(OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    times: dict[str, list[float]] = {sys.executable: [], before: []}
    for _ in range(repeats):
        for python in times:
            done = subprocess.run(
                [python, "-c", KERNEL_CHILD, str(RECORD)],
                capture_output=True,
                check=True,
                env=env,
                text=True,
            )
            times[python].extend(json.loads(done.stdout))
    return times[sys.executable], times[before]


def table_times(
    acc: np.ndarray, dt: float, periods: np.ndarray, dampings: np.ndarray
) -> tuple[float, float]:
    """Medians of 5 of the table writer, and of rich drawing the same text [ms]."""
    from eli_vib.analysis.spectrum import PeakPsa, SpectrumResult
    from eli_vib.report import spectrum as report

    spec = response_spectrum(acc, dt, periods, dampings)
    peaks = [
        PeakPsa(float(z), float(periods[np.argmax(p)]), float(p.max()))
        for z, p in zip(spec.damping, spec.psa_m_s2, strict=True)
    ]
    result = SpectrumResult("El Centro", dt, acc.size, "g", spec, peaks)
    parts = report._parts(result, False)
    plain = report.spectrum_table(result, "r.AT2", color=False)
    assert plain == report._rich("El Centro", "r.AT2", parts, False)
    fast = statistics.median(
        _time(lambda: report.spectrum_table(result, "r.AT2", color=False))
        for _ in range(5)
    )
    slow = statistics.median(
        _time(lambda: report._rich("El Centro", "r.AT2", parts, False))
        for _ in range(5)
    )
    return 1e3 * fast, 1e3 * slow


def process_times(repeats: int = 5, before: str | None = None) -> dict[str, float]:
    """CPU medians [s] of ``spectrum`` and ``modal`` processes (and ``before``'s).

    The children's CPU time (user + system, ``getrusage``) of each process:
    what load changes least on a shared machine.
    """
    run = [sys.executable, "-m", "eli_vib.cli"]
    spectrum = [
        *run,
        "spectrum",
        str(RECORD),
        "--periods",
        "0.02:10:200",
        "--damping",
        "0.02,0.05,0.1",
    ]
    # from .pyc files, as an installed eli-vib runs (pip compiles them):
    # PYTHONDONTWRITEBYTECODE would compile the sources again in every run
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    commands: dict[str, tuple[list[str], dict[str, str]]] = {
        "spectrum": (spectrum, env),
        "modal": ([*run, "modal", str(PLATFORM)], env),
    }
    if before:
        commands["before"] = (spectrum, {**env, "PYTHONPATH": before})
    times: dict[str, list[float]] = {k: [] for k in commands}
    for argv, env in commands.values():  # warm the caches
        subprocess.run(argv, stdout=subprocess.DEVNULL, check=True, env=env)
    for _ in range(repeats):  # alternated: all see the same machine load
        for name, (argv, env) in commands.items():
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            subprocess.run(argv, stdout=subprocess.DEVNULL, check=True, env=env)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            used = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
            times[name].append(used)
    return {k: statistics.median(v) for k, v in times.items()}


def _time(fun: object) -> float:
    """CPU time [s] of one call (this process's)."""
    t0 = time.process_time()
    fun()  # type: ignore[operator]
    return time.process_time() - t0


if __name__ == "__main__":
    main()
