"""Benchmark of the response spectrum behind ``eli-vib spectrum``.

Times 200 periods x 3 damping ratios of the first 5,000 samples of the El
Centro 1940 record (``tests/data``), against the same spectrum by a plain
per-step Python loop of the exact recursion (Chopra, Table 5.2.1) timed on 2
periods and scaled: the baseline measured in the same run. Then the table
writer, laid out directly (as ``eli-vib spectrum`` does off a terminal)
against rich drawing the same text. Then the whole command against
``eli-vib modal`` of the example platform, each a fresh process, median of 5
(issue 15: <= 1.5x; it was 4.7x with scipy.signal's import on the path).

Run: ``python benchmarks/bench_spectrum.py`` (eli-vib installed).
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from eli_vib.config.records import read_record
from eli_vib.physics.sdof import response_spectrum

RECORD = Path(__file__).resolve().parent.parent / "tests" / "data"
RECORD = RECORD / "RSN6_IMPVALL.I_I-ELC180-hor1.AT2"
PLATFORM = Path(__file__).resolve().parent.parent / "configs" / "eli-np-platform.yaml"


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


def main() -> None:
    """Print the timing against the loop baseline."""
    rec = read_record(RECORD)
    acc, dt = rec.acceleration_m_s2[:5000], rec.dt_s
    periods = np.geomspace(0.02, 10.0, 200)
    dampings = np.array([0.02, 0.05, 0.10])
    response_spectrum(acc, dt, periods, dampings)  # warm up
    best = min(
        _time(lambda: response_spectrum(acc, dt, periods, dampings)) for _ in range(5)
    )
    t_loop = _time(lambda: [loop_peak(acc, dt, 1.0, z) for z in (0.02, 0.05)])
    scaled = t_loop / 2 * periods.size * dampings.size
    print(
        f"  200 periods x 3 dampings, 5,000 samples: {1e3 * best:6.1f} ms "
        f"(target <= 100 ms); per-step loop {scaled:6.1f} s (2 oscillators "
        f"timed, scaled): ratio {scaled / best:,.0f}"
    )
    table_ms, rich_ms = table_times(acc, dt, periods, dampings)
    print(
        f"  table of that spectrum: {table_ms:5.1f} ms laid out, "
        f"{rich_ms:5.1f} ms by rich (the same text)"
    )
    spectrum_s, modal_s = process_times()
    print(
        f"  whole process, median of 5: spectrum {spectrum_s:.2f} s, modal "
        f"{modal_s:.2f} s: ratio {spectrum_s / modal_s:.2f} (target <= 1.5)"
    )


def table_times(
    acc: np.ndarray, dt: float, periods: np.ndarray, dampings: np.ndarray
) -> tuple[float, float]:
    """Best of 5 of the table writer, and of rich drawing the same text [ms]."""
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
    fast = min(
        _time(lambda: report.spectrum_table(result, "r.AT2", color=False))
        for _ in range(5)
    )
    slow = min(
        _time(lambda: report._rich("El Centro", "r.AT2", parts, False))
        for _ in range(5)
    )
    return 1e3 * fast, 1e3 * slow


def process_times(repeats: int = 5) -> tuple[float, float]:
    """Median wall time of ``spectrum`` (3 dampings) and ``modal`` processes [s]."""
    run = [sys.executable, "-m", "eli_vib.cli"]
    commands = (
        [*run, "spectrum", str(RECORD), "--damping", "0.02,0.05,0.1"],
        [*run, "modal", str(PLATFORM)],
    )
    times: list[list[float]] = [[], []]
    for _ in range(repeats):  # alternated: both see the same machine load
        for i, argv in enumerate(commands):
            t0 = time.perf_counter()
            subprocess.run(argv, stdout=subprocess.DEVNULL, check=True)
            times[i].append(time.perf_counter() - t0)
    return statistics.median(times[0]), statistics.median(times[1])


def _time(fun: object) -> float:
    t0 = time.perf_counter()
    fun()  # type: ignore[operator]
    return time.perf_counter() - t0


if __name__ == "__main__":
    main()
