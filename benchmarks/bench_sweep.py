"""Benchmark of the frequency sweep behind ``eli-vib sweep``.

Times the response of all six DOF to a load plus a floor input at 100,000
frequencies on a realistic platform (5.4e7 kg on four supports), for

* viscous support damping that the undamped modes do not diagonalise
  (first-order, complex-mode path),
* modal damping ratio zeta (modal superposition path),

against the plain per-frequency 6x6 solve (``direct_response``). The loop is
timed on 10,000 points and scaled by 10 (it is linear in the number of
points); the output says so.

Run: ``python benchmarks/bench_sweep.py`` (eli-vib installed).
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from eli_vib.design import System
from eli_vib.physics.frf import response, response_model
from eli_vib.physics.rigid_body import force_at_point, matrices

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
from oracle import direct_response  # the per-frequency baseline, in tests/

N_POINTS = 100_000
"""Frequencies of the fast sweep."""

N_LOOP = 10_000
"""Frequencies of the timed direct loop (scaled to N_POINTS)."""

REPEATS = 7
"""Best of this many repeats for the fast paths (3 for the loop)."""


def platform() -> System:
    """Build the benchmark platform: 5.4e7 kg, supports at (+-40, +-15, -3.5) m."""
    mass = 5.4e7
    pos = np.array([[sx * 40.0, sy * 15.0, -3.5] for sx in (1, -1) for sy in (1, -1)])
    n = len(pos)
    return System(
        mass=mass,
        inertia=np.diag(mass * np.array([10.3, 26.1, 27.9]) ** 2),
        positions=pos,
        rotations=np.tile(np.eye(3), (n, 1, 1)),
        k=np.tile([5e8, 5e8, 1.2e9], (n, 1)),
        kr=np.zeros((n, 3)),
        # about 2-4 % of critical, with different ratios c/k per axis so that
        # C is not proportional to K
        c=np.tile([4.0e6, 6.0e6, 1.6e7], (n, 1)),
        support_names=("S1", "S2", "S3", "S4"),
    )


def best_ms(fun: Callable[[], object], repeats: int) -> float:
    """Best wall time of ``fun`` over ``repeats`` calls [ms]."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fun()
        best = min(best, time.perf_counter() - t0)
    return 1e3 * best


def run() -> list[tuple[str, float, float]]:
    """Time the sweeps.

    Returns
    -------
    list of (case, fast_ms, loop_ms)
        Wall time of ``response`` for N_POINTS frequencies [ms] and of the
        direct loop scaled to N_POINTS [ms].
    """
    m, k, c = matrices(platform())
    omega = 2 * np.pi * np.geomspace(0.1, 100.0, N_POINTS)
    omega_loop = omega[:: N_POINTS // N_LOOP]
    load = force_at_point([20.0, 5.0, 1.0], [1e5, 5e4, 2e5])
    ground = np.array([1e-6, 1e-6, 2e-6, 0.0, 0.0, 0.0], dtype=complex)
    cases = [
        ("viscous C (state space)", {"c": c}),
        ("modal zeta = 0.02", {"c": None, "zeta": 0.02}),
    ]
    rows = []
    for name, kw in cases:
        cc = kw.pop("c")
        model = response_model(m, k, cc, **kw)
        assert model.classical == (cc is None)

        def fast(cc: object = cc, kw: dict = kw) -> object:
            return response(m, k, cc, omega, load, ground=ground, **kw)

        def loop(cc: object = cc, kw: dict = kw) -> object:
            return direct_response(m, k, cc, omega_loop, load, ground=ground, **kw)

        fast()  # warm up
        fast_ms = best_ms(fast, REPEATS)
        loop_ms = best_ms(loop, 3) * (omega.size / omega_loop.size)
        rows.append((name, fast_ms, loop_ms))
    return rows


def main() -> None:
    """Print the timings."""
    print(f"{N_POINTS} frequencies x 6 DOF, load + floor input; best of {REPEATS}")
    print(f"direct loop timed on {N_LOOP} points and scaled x{N_POINTS // N_LOOP}")
    print(f"{'case':28s} {'fast [ms]':>10s} {'loop [ms]':>10s} {'ratio':>7s}")
    for name, fast_ms, loop_ms in run():
        print(f"{name:28s} {fast_ms:10.1f} {loop_ms:10.0f} {loop_ms / fast_ms:7.0f}")


if __name__ == "__main__":
    main()
