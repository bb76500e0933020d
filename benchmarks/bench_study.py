"""Design studies: the batched kernel against a per-design loop, and whole runs.

Kernel figures (in-process compute) are designs per second, each against the
single-design solver (``eli_vib.analysis.modal.analyse``, what ``modal``
runs) timed on a few hundred designs in the same run:

- the symmetric layout's six frequencies from the closed forms on arrays
  (target >= 2,000,000 designs/s);
- a five-support layout with tilted supports and a full inertia tensor:
  frequencies (target >= 150,000/s) and with mode shapes (>= 100,000/s).

Whole-process figures (start-up, sampling, output included; median of 3):
a 1,000,000-sample tolerance study of the symmetric example (target <= 3 s)
with its peak RSS, and a 200,000-sample study of the five-support machine
(target <= 4 s).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
LIMITS = """\
limits:
  frequency_hz: {min: 0.8, max: 3.0}
  avoid:
    - {name: cooling pump, frequency_hz: 24.5, margin: 0.2}
  separation: {min_ratio: 1.003}
  static: {max_deflection: 0.12, no_tension: true}
"""
MACHINE_LIMITS = """\
limits:
  frequency_hz: {min: 3.0, max: 12.0}
  separation: {min_ratio: 1.01}
  static: {max_deflection: 0.01, no_tension: true}
"""


def _best(fn, repeats: int = 3) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def _loop_rate(systems) -> float:
    """Designs per second of the single-design solver."""
    from eli_vib.analysis.modal import analyse

    t = _best(lambda: [analyse(s) for s in systems], 2)
    return len(systems) / t


def kernel() -> None:
    from dataclasses import replace

    from eli_vib.config.build import load_design
    from eli_vib.physics.batch import (
        stacked_load,
        stacked_modes,
        stacked_system,
        symmetric_frequencies,
    )

    rng = np.random.default_rng(1)
    eli = load_design(str(CONFIGS / "eli-np-platform.yaml")).system
    sym = eli.symmetric
    assert sym is not None
    n = 1_000_000
    jd = np.diag(eli.inertia)
    args = [np.full(n, eli.mass), *(np.full(n, j) for j in jd)]
    args += [np.full(n, x) for x in (sym.a, sym.b, sym.h)]
    args += [x * rng.uniform(0.9, 1.1, n) for x in sym.k]
    t = _best(lambda: symmetric_frequencies(*args))
    loop = _loop_rate(
        [replace(eli, k=eli.k * rng.uniform(0.9, 1.1)) for _ in range(200)]
    )
    print(
        f"  symmetric layout, frequencies:   {n / t:12,.0f} designs/s  "
        f"(target >= 2,000,000)   per-design loop {loop:9,.0f}/s   "
        f"ratio {n / t / loop:6.0f}"
    )
    machine = load_design(str(CONFIGS / "machine-on-mounts.yaml")).system
    n = 200_000
    k = machine.k[None] * rng.uniform(0.9, 1.1, (n, *machine.k.shape))
    inputs = (
        np.full(n, machine.mass),
        np.broadcast_to(machine.inertia, (n, 3, 3)),
        np.broadcast_to(machine.positions, (n, *machine.positions.shape)),
        machine.rotations,
        k,
        np.broadcast_to(machine.kr, (n, *machine.kr.shape)),
    )

    def general(shapes: bool) -> None:
        # what a study runs: the matrices, the statics and load stiffness of
        # the weight, the modes of K_e + K_g
        stack = stacked_system(*inputs)
        load = stacked_load(inputs[0], stack)
        stacked_modes(
            stack.mass_matrix, stack.stiffness + load.k_gravity, shapes=shapes
        )

    t_f = _best(lambda: general(False))
    t_s = _best(lambda: general(True))
    loop = _loop_rate([replace(machine, k=k[i]) for i in range(200)])
    print(
        f"  five supports, frequencies:      {n / t_f:12,.0f} designs/s  "
        f"(target >= 150,000)     per-design loop {loop:9,.0f}/s   "
        f"ratio {n / t_f / loop:6.0f}"
    )
    print(
        f"  five supports, with mode shapes: {n / t_s:12,.0f} designs/s  "
        f"(target >= 100,000)     ratio {n / t_s / loop:6.0f}"
    )


def _tool() -> list[str]:
    script = Path(sys.executable).parent / "eli-vib"
    return [str(script)] if script.exists() else [sys.executable, "-m", "eli_vib.cli"]


def _run(cmd: list[str], cwd: Path) -> tuple[float, float]:
    """Wall time [s] and peak RSS [MB] of one command (a fresh child each)."""
    probe = (
        "import resource, subprocess, sys, time\n"
        "t = time.perf_counter()\n"
        "subprocess.run(sys.argv[1:], check=True, stdout=subprocess.DEVNULL,"
        " stderr=subprocess.DEVNULL)\n"
        "print(time.perf_counter() - t,"
        " resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe, *cmd],
        cwd=cwd,
        env=ENV,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    return float(out[0]), float(out[1])


def whole() -> None:
    import tempfile

    tool = _tool()
    with tempfile.TemporaryDirectory() as d:
        folder = Path(d)
        (folder / "lim.yaml").write_text(LIMITS)
        (folder / "mlim.yaml").write_text(MACHINE_LIMITS)
        big = [
            *tool,
            "study",
            str(CONFIGS / "eli-np-platform.yaml"),
            "--tolerance",
            "supports.symmetric.stiffness.z=±10%",
            "--tolerance",
            "supports.symmetric.stiffness.x=normal:5%",
            "--tolerance",
            "body.mass=±5%",
            "--samples",
            "1000000",
            "--seed",
            "1",
            "--limits",
            "lim.yaml",
        ]
        five = [
            *tool,
            "study",
            str(CONFIGS / "machine-on-mounts.yaml"),
            "--tolerance",
            "supports[*].stiffness.z=±10%",
            "--tolerance",
            "supports[*].stiffness.x=±10%",
            "--samples",
            "200000",
            "--seed",
            "1",
            "--limits",
            "mlim.yaml",
        ]
        _run(big, folder)  # warm the .pyc files and the OS cache
        runs = [_run(big, folder) for _ in range(3)]
        t_big = statistics.median(r[0] for r in runs)
        rss = max(r[1] for r in runs)
        t_five = statistics.median(_run(five, folder)[0] for _ in range(3))
    print(
        f"  1,000,000-sample tolerance study, symmetric layout, with limits: "
        f"{t_big:5.2f} s (target <= 3 s), peak RSS {rss:,.0f} MB"
    )
    print(
        f"  200,000-sample tolerance study, five supports (10 sampled stiffnesses), "
        f"with limits: {t_five:5.2f} s (target <= 4 s)"
    )


def main() -> None:
    """Print the kernel and whole-process figures."""
    kernel()
    whole()


if __name__ == "__main__":
    main()
