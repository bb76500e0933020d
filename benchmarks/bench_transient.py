"""Benchmark of the time-domain core behind ``eli-vib simulate``.

Times 1,000,000 steps of a realistic platform (5.4e7 kg on four supports)
whose support dampers have a different c/k along each axis, so that the
damping is non-classical and the coupled modes go through the complex modes
of the first-order form, under floor acceleration along X, Y and Z:

* ``simulate`` keeping the histories of the six DOF (displacement, velocity,
  absolute acceleration, with peaks and RMS);
* ``simulate`` with 3 points and the 4 supports, peaks and RMS only
  (``history=False``), and the same keeping every history;

against ``scipy.integrate.solve_ivp`` (DOP853) on the same 12 first-order
equations with the same linearly interpolated input. solve_ivp is timed on
the first 10,000 steps and scaled by 100 (its cost is linear in the record);
the output says so. Accuracy of both is measured on those 10,000 steps
against the exact first-order-hold recursion of the 12 equations (a plain
loop over one matrix exponential, as in ``tests/test_transient.py``).

Run: ``python benchmarks/bench_transient.py [--single-thread]`` (eli-vib
installed). ``--single-thread`` sets ``OPENBLAS_NUM_THREADS=1`` (and the
like) before numpy loads, to check that BLAS threads neither help nor hurt
(the small blocks of ``transient.CHUNK`` are chosen for that).
"""

from __future__ import annotations

import os
import sys

if "--single-thread" in sys.argv:  # before numpy is imported
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"

import time
from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm
from scipy.signal import butter, sosfilt

from eli_vib.design import System
from eli_vib.physics.rigid_body import matrices
from eli_vib.physics.transient import simulate, transient_model

N_STEPS = 1_000_000
"""Time steps of the fast runs."""

DT = 1e-3
"""Time step [s]: 1000 s of record, 430 samples per period of the top mode."""

N_IVP = 2_000
"""Steps of the timed solve_ivp runs (scaled to N_STEPS)."""

IVP_RTOL = 1e-12
"""solve_ivp relative tolerance."""

IVP_ATOL = 1e-18
"""solve_ivp absolute tolerance (rotations are ~1e-7 rad here)."""

REPEATS = 5
"""Best of this many repeats for the fast runs."""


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
        points={
            "laser_head": np.array([2.0, -3.0, 1.2]),
            "gamma_source": np.array([-30.0, 10.0, 0.5]),
            "operator_floor": np.array([35.0, 15.0, -3.0]),
        },
    )


def floor_record(n: int) -> np.ndarray:
    """Band-limited floor acceleration (0.5-20 Hz noise), shape (n + 1, 3) [m/s^2]."""
    rng = np.random.default_rng(2024)
    sos = butter(4, [0.5, 20.0], btype="band", fs=1.0 / DT, output="sos")
    return np.asarray(sosfilt(sos, rng.normal(scale=0.05, size=(n + 1, 3)), axis=0))


def best_s(fun: Callable[[], object], repeats: int) -> float:
    """Best wall time of ``fun`` over ``repeats`` calls [s]."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fun()
        best = min(best, time.perf_counter() - t0)
    return best


def exact_oracle(m, k, c, p: np.ndarray) -> np.ndarray:
    """Exact FOH recursion of the 12 equations from rest: displacement (n, 6)."""
    mi = np.linalg.inv(m)
    a = np.block([[np.zeros((6, 6)), np.eye(6)], [-mi @ k, -mi @ c]])
    big = np.zeros((24, 24))
    big[:12, :12] = a * DT
    big[:12, 12:18] = np.vstack([np.zeros((6, 6)), mi]) * DT
    big[12:18, 18:] = np.eye(6)
    e = expm(big)
    phi, p1, p2 = e[:12, :12], e[:12, 12:18], e[:12, 18:]
    y = np.zeros((p.shape[0], 12))
    for i in range(p.shape[0] - 1):
        y[i + 1] = phi @ y[i] + (p1 - p2) @ p[i] + p2 @ p[i + 1]
    return y[:, :6]


def ivp(m, k, c, p: np.ndarray, *, per_step: bool) -> np.ndarray:
    """solve_ivp (DOP853) on the 12 equations, the input linear between samples.

    ``per_step``: one call per sampling interval, so that no step straddles
    a kink of the input (this reaches round-off; one call over the record
    stalls near 1e-9 relative, whatever the tolerance).
    """
    mi = np.linalg.inv(m)
    a = np.block([[np.zeros((6, 6)), np.eye(6)], [-mi @ k, -mi @ c]])
    bp = np.hstack([np.zeros((p.shape[0], 6)), p @ mi.T])  # B p at the samples
    last = p.shape[0] - 2

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        s = t / DT
        i = min(int(s), last)
        w = s - i
        return a @ y + (1.0 - w) * bp[i] + w * bp[i + 1]

    t = np.arange(p.shape[0]) * DT
    opts = {"method": "DOP853", "rtol": IVP_RTOL, "atol": IVP_ATOL}
    if not per_step:
        sol = solve_ivp(rhs, (0.0, t[-1]), np.zeros(12), t_eval=t, **opts)
        return np.asarray(sol.y[:6].T)
    y = np.zeros((p.shape[0], 12))
    for i in range(p.shape[0] - 1):
        sol = solve_ivp(rhs, (t[i], t[i + 1]), y[i], **opts)
        y[i + 1] = sol.y[:, -1]
    return y[:, :6]


def main() -> None:
    """Run the timings and print them."""
    system = platform()
    m, k, c = matrices(system)
    model = transient_model(m, k, c)
    ag = floor_record(N_STEPS)
    print(
        f"platform: 5.4e7 kg, 4 supports with dampers (non-classical: "
        f"classical={model.classical}, groups="
        f"{[len(g.index) for g in model.groups]}), {N_STEPS:,} steps of {DT:g} s, "
        "floor acceleration X, Y, Z"
    )
    print(f"BLAS threads: {os.environ.get('OPENBLAS_NUM_THREADS', 'default')}")
    t_build = best_s(lambda: transient_model(m, k, c), REPEATS)
    t_dof = best_s(lambda: simulate(model, DT, ground_acceleration=ag), REPEATS)
    t_lean = best_s(
        lambda: simulate(model, DT, ground_acceleration=ag, history=False), REPEATS
    )
    t_peaks = best_s(
        lambda: simulate(
            model,
            DT,
            ground_acceleration=ag,
            points=system.points,
            supports=system,
            history=False,
        ),
        REPEATS,
    )
    t_all = best_s(
        lambda: simulate(
            model, DT, ground_acceleration=ag, points=system.points, supports=system
        ),
        3,
    )

    # Accuracy on the first N_IVP steps, against the exact recursion.
    part = ag[: N_IVP + 1]
    p = np.zeros((N_IVP + 1, 6))
    p[:, :3] = -m[0, 0] * part  # f - M a_g
    ref = exact_oracle(m, k, c, p)
    # Errors relative to each DOF's peak; phi_z is not excited (scale inf).
    peak = np.max(np.abs(ref), axis=0)
    scale = np.where(peak > 0, peak, np.inf)
    ours = simulate(model, DT, ground_acceleration=part).displacement.history
    assert ours is not None
    err_ours = float(np.max(np.abs(ours - ref) / scale))
    scale_up = N_STEPS / N_IVP
    ivp_runs = {}
    for per_step in (False, True):
        t0 = time.perf_counter()
        theirs = ivp(m, k, c, p, per_step=per_step)
        elapsed = (time.perf_counter() - t0) * scale_up
        ivp_runs[per_step] = (elapsed, float(np.max(np.abs(theirs - ref) / scale)))

    print(f"model build (modes, decomposition)        {1e3 * t_build:9.2f} ms")
    print(f"simulate, 6 DOF x/v/a histories + peaks  {1e3 * t_dof:9.1f} ms")
    print(f"simulate, 6 DOF x/v/a, peaks only        {1e3 * t_lean:9.1f} ms")
    print(f"simulate, + 3 points, 4 supports, peaks  {1e3 * t_peaks:9.1f} ms")
    print(f"simulate, + 3 points, 4 supports, hist.  {1e3 * t_all:9.1f} ms")
    print(
        f"solve_ivp DOP853 rtol={IVP_RTOL:g} atol={IVP_ATOL:g}, timed on "
        f"{N_IVP:,} steps, x {scale_up:g}:"
    )
    labels = {False: "one call", True: "one call per step"}
    for per_step, (elapsed, err) in ivp_runs.items():
        print(
            f"  {labels[per_step]:<18} {elapsed:9.1f} s   max error {err:.1e}   "
            f"ratio {elapsed / t_dof:,.0f}x"
        )
    print(
        f"simulate max error over {N_IVP:,} steps: {err_ours:.1e} "
        "(of each DOF's peak, against the exact recursion of the 12 equations)"
    )


if __name__ == "__main__":
    main()
