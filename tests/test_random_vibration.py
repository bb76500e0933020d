"""Random vibration (issue 18 §2): the RMS against closed forms, a fine integral, simulate.

References are derived here, independently of the package:

* one DOF (the bounce of a symmetric platform, modal ratio zeta, no load
  stiffness), base acceleration white noise S0 [(m/s^2)^2/Hz], one-sided:
  with ``|H_rel|^2 = 1 / ((w_n^2 - w^2)^2 + (2 zeta w_n w)^2)`` and
  ``int_0^inf dw / ((w_n^2 - w^2)^2 + (2 zeta w_n w)^2) = pi / (4 zeta w_n^3)``
  (residues), ``df = dw / (2 pi)``:
  ``x_rms^2 = S0 / (8 zeta w_n^3) = S0 / (64 pi^3 f_n^3 zeta)`` (exact);
  absolute acceleration ``|H_abs|^2 = (w_n^4 + (2 zeta w_n w)^2) |H_rel|^2``
  gives ``a_rms^2 = pi f_n (1 + 4 zeta^2) S0 / (4 zeta)``, whose limit as
  zeta -> 0 is Miles' ``(pi / 2) f_n Q S0`` with ``Q = 1 / (2 zeta)``;
  ``int w^2 |H_rel|^2 dw = pi / (4 zeta w_n)``, so ``nu0 = f_n`` exactly.
* two modes (X and rocking about y, support dampers): the 2x2 dynamic
  stiffness from ``tests/oracle.assemble`` solved by Cramer's rule on 10^6
  points, integrated by ``np.trapezoid``.
* ``simulate`` of a synthetic record with the PSD.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import oracle
import pytest

from eli_vib import STANDARD_GRAVITY
from eli_vib.api import random as random_run
from eli_vib.api import simulate
from eli_vib.physics import random_vibration as rv

M = 1000.0
K_Z = 2.5e5  # each of four supports: f_n = sqrt(4 K_Z / M) / 2 pi = 5.03 Hz
F_N = math.sqrt(4 * K_Z / M) / (2 * math.pi)


def platform(tmp_path: Path, zeta: float | None, *, h: float = 0.0, c: str = "") -> str:
    text = f"""
name: random test
body: {{mass: {M}, radii_of_gyration: {{x: 0.6, y: 0.8, z: 0.9}}}}
supports:
  symmetric:
    a: 1.0
    b: 0.7
    h: {h}
    stiffness: {{x: 1.0e5, y: 1.2e5, z: {K_Z}}}
    {c}
points:
  top: [0.4, -0.3, 0.5]
gravity_stiffness: false
"""
    if zeta is not None:
        text += f"damping: {{ratio: {zeta}}}\n"
    path = tmp_path / "p.yaml"
    path.write_text(text)
    return str(path)


def flat(f_lo: float, f_hi: float, s0: float) -> list[list[float]]:
    return [[f_lo, s0], [f_hi, s0]]


@pytest.mark.parametrize("zeta", [0.05, 0.01, 0.002])
def test_one_dof_white_noise_exact_and_miles(tmp_path: Path, zeta: float) -> None:
    s0 = 0.01  # (m/s^2)^2/Hz
    run = random_run(
        platform(tmp_path, zeta),
        psd=[flat(1e-4, 1e4, s0)],
        psd_units=["(m/s2)2/Hz"],
        note=lambda _: None,
    )
    rms = run.rms
    x2 = s0 / (64 * math.pi**3 * F_N**3 * zeta)
    a2 = math.pi * F_N * (1 + 4 * zeta**2) * s0 / (4 * zeta)
    # 1e-4: the target is 1e-3; the band [1e-4, 1e4] Hz leaves out below
    # 2e-6 of either integral (the low tail f_lo w_n^-4 over 1 / (8 zeta
    # w_n^3) is 8 zeta f_lo / w_n; the high one ~ zeta^3 f_n / f_hi)
    assert rms["relative_displacement"]["Z"] ** 2 == pytest.approx(x2, rel=1e-4)
    assert rms["absolute_acceleration"]["Z"] ** 2 == pytest.approx(a2, rel=1e-4)
    miles = math.pi / 2 * F_N * (1 / (2 * zeta)) * s0
    # Miles is the limit zeta -> 0: the ratio is 1 + 4 zeta^2
    ratio = rms["absolute_acceleration"]["Z"] ** 2 / miles
    assert ratio == pytest.approx(1 + 4 * zeta**2, rel=1e-4)
    k = run.result.paths.index(("relative_displacement", "Z"))
    assert run.result.zero_crossing_hz[k] == pytest.approx(F_N, rel=1e-4)
    # Davenport for one hour at the run's nu0, by hand
    x = math.sqrt(2 * math.log(run.result.zero_crossing_hz[k] * 3600.0))
    assert run.result.peak_factor[k] == pytest.approx(x + 0.5772156649 / x, rel=1e-9)
    # nothing but Z moves under a Z input on the symmetric layout
    assert rms["relative_displacement"]["X"] == pytest.approx(0, abs=1e-12 * x2**0.5)


def test_davenport_factor_values() -> None:
    # sqrt(2 ln 1e4) = 4.2919, + 0.5772 / 4.2919 = 4.4264 (by hand)
    assert rv.peak_factor(10.0, 1000.0) == pytest.approx(4.42639, rel=1e-5)
    # too short a record: the formula's minimum, 2 sqrt(0.5772) = 1.5195
    assert rv.peak_factor(0.1, 1.0) == pytest.approx(2 * math.sqrt(0.5772156649))


def _two_mode_reference(f: np.ndarray, s: np.ndarray) -> float:
    """RMS^2 of the X relative displacement, by a 2x2 solve on ``f``."""
    inertia = np.diag(M * np.array([0.6, 0.8, 0.9]) ** 2)
    pos = [[sx * 1.0, sy * 0.7, -0.8] for sx in (1, -1) for sy in (1, -1)]
    m, k, c = oracle.assemble(M, inertia, pos, [1.0e5, 1.2e5, K_Z], c=[300, 300, 900])
    idx = [0, 4]  # X and phi_y: decoupled from the rest on this layout
    other = [1, 2, 3, 5]
    for mat in (m, k, c):
        assert not np.any(mat[np.ix_(idx, other)])
    w = 2 * np.pi * f
    z = k[np.ix_(idx, idx)][None] - w[:, None, None] ** 2 * m[np.ix_(idx, idx)][None]
    z = z + 1j * w[:, None, None] * c[np.ix_(idx, idx)][None]
    # relative motion: Z r = -M e_X (unit floor acceleration along X)
    b = -m[np.ix_(idx, idx)][:, 0]
    det = z[:, 0, 0] * z[:, 1, 1] - z[:, 0, 1] * z[:, 1, 0]
    r_x = (b[0] * z[:, 1, 1] - z[:, 0, 1] * b[1]) / det
    return float(np.trapezoid(np.abs(r_x) ** 2 * s, f))


def test_two_modes_against_a_fine_integral(tmp_path: Path) -> None:
    table = [[0.5, 1e-4], [5.0, 1e-3], [50.0, 1e-4]]  # g2/Hz, log-log between
    path = platform(tmp_path, None, h=0.8, c="damping: {x: 300, y: 300, z: 900}")
    run = random_run(
        path, psd=[table], psd_axis=["X"], psd_units=["g2/Hz"], note=lambda _: None
    )
    f = np.linspace(0.5, 50.0, 1_000_001)
    # the PSD by hand: +-1 decade per decade, in SI
    s = (
        np.where(f <= 5.0, 1e-4 * (f / 0.5), 1e-3 * (f / 5.0) ** -1)
        * STANDARD_GRAVITY**2
    )
    ref = _two_mode_reference(f, s)
    # 1e-3 is the target; the reference's own error is ~1e-8 (10^6 points,
    # about 400 per half-power width of the lighter mode)
    assert run.rms["relative_displacement"]["X"] ** 2 == pytest.approx(ref, rel=1e-4)
    natural = run.result.natural_hz
    assert np.sum((natural > 0.5) & (natural < 50)) >= 2


def _record(path: Path, f_lo: float, f_hi: float, s0: float, dt: float, n: int) -> None:
    """A record with a flat PSD s0 on [f_lo, f_hi]: random phases, exact amplitudes.

    Lines at k / (n dt), amplitude sqrt(2 s0 df): its mean square over the
    record is s0 (f_hi - f_lo) exactly.
    """
    rng = np.random.default_rng(18)
    df = 1.0 / (n * dt)
    k = np.arange(n // 2 + 1)
    fk = k * df
    amp = np.where((fk >= f_lo) & (fk <= f_hi), np.sqrt(2 * s0 * df), 0.0)
    spec = amp * np.exp(2j * np.pi * rng.random(k.size)) * n / 2
    a = np.fft.irfft(spec, n)
    t = np.arange(n) * dt
    rows = "\n".join(f"{ti:.6f},{ai:.10e}" for ti, ai in zip(t, a, strict=True))
    path.write_text("time,acc [m/s2]\n" + rows + "\n")


def test_rms_matches_simulate_of_a_long_record(tmp_path: Path) -> None:
    zeta, s0, dt, n = 0.02, 0.02, 0.005, 80_000  # 400 s
    plat = platform(tmp_path, zeta)
    rec = tmp_path / "rec.csv"
    _record(rec, 1.0, 30.0, s0, dt, n)
    sim = simulate(
        plat,
        grounds=[str(rec)],
        axes=["Z"],
        duration_s=(n - 1) * dt,
        history=False,
        note=lambda _: None,
    )
    rnd = random_run(
        plat, psd=[flat(1.0, 30.0, s0)], psd_units=["(m/s2)2/Hz"], note=lambda _: None
    )
    got = sim.result.response.displacement.rms[2]
    want = rnd.rms["relative_displacement"]["Z"]
    # The record is periodic with exact line amplitudes, so its response's
    # mean square over the record is the Riemann sum of |H|^2 S (lines 0.0025
    # Hz apart, 80 per half-power width 0.1 Hz): no sampling scatter. What
    # is left: the start from rest (the response builds up over 1 / (zeta
    # w_n) = 1.6 s of 400 s: -0.4 % in mean square) and the record's linear
    # interpolation between samples (< 0.1 % at 5 Hz, 40 samples a period).
    # 2 % in RMS covers these with room.
    assert got == pytest.approx(want, rel=0.02)


@pytest.mark.parametrize(
    "config", ["configs/machine-on-mounts.yaml", "configs/machine-on-rubber.yaml"]
)
def test_every_output_against_a_dense_grid(config: str) -> None:
    """All series of a platform with dampers (complex modes) or stiffness tables.

    The reference integrates the same transfer functions on 100,001 evenly
    spaced points (0.001 Hz, some 80 per half-power half-width of the
    lightest pole, 0.08 Hz: its own error ~ 1e-5), so the comparison tests
    the grid, not the model.
    """
    from eli_vib.analysis.random_vibration import _transfer, random_response
    from eli_vib.api import load
    from eli_vib.api._modal import modal
    from eli_vib.physics.random_vibration import PsdInput

    design = load(config)
    s_in = PsdInput(
        "base", 2, np.array([2.0, 20.0, 102.0]), np.array([1e-3, 4e-3, 1e-4])
    )
    s_x = PsdInput("base", 0, np.array([2.0, 102.0]), np.array([2e-3, 2e-3]))
    res = random_response(design, [s_in, s_x])
    mr = modal(design).result
    model = mr.response_model
    f = np.linspace(2.0, 102.0, 100_001)
    ref = np.zeros(len(res.paths))
    for one in (s_in, s_x):
        h, _ = _transfer(design, model, one, f, float(design.damping.eta or 0.0))
        ref += np.trapezoid((h.real**2 + h.imag**2) * one.at(f), f, axis=1)
    moving = ref > 1e-20 * ref.max()
    # every output within 2e-4 in RMS^2 (measured 3.4e-5; 1e-3 is asked for)
    np.testing.assert_allclose(res.rms[moving] ** 2, ref[moving], rtol=2e-4)


ORACLE_PLATFORM = """
name: oracle check
body: {mass: 800.0, radii_of_gyration: {x: 0.5, y: 0.7, z: 0.8}}
supports:
  - {name: A, position: [0.9, 0.6, -0.4], stiffness: {x: 8.0e4, y: 9.0e4, z: 3.0e5},
     damping: {x: 150, y: 150, z: 600}, orientation: [0, 25, 0]}
  - {name: B, position: [0.9, -0.6, -0.4], stiffness: {x: 8.0e4, y: 9.0e4, z: 3.0e5},
     damping: {x: 150, y: 150, z: 600}}
  - {name: C, position: [-1.0, 0.5, -0.45], stiffness: {x: 7.0e4, y: 7.0e4, z: 2.5e5},
     damping: {x: 100, y: 100, z: 400}, orientation: [10, 0, 15]}
  - {name: D, position: [-1.0, -0.5, -0.45], stiffness: {x: 7.0e4, y: 7.0e4, z: 2.5e5}}
points:
  head: [0.3, 0.2, 0.6]
gravity_stiffness: false
"""


def test_every_output_against_a_direct_solve(tmp_path: Path) -> None:
    """Points and supports too, against M, K, C assembled by ``tests/oracle``.

    The reference: ``(K - w^2 M + i w C) r = -M e_g a_g`` (relative motion
    under a floor acceleration) or ``= G(r_F)^T e_F`` (a force), solved
    directly at 200,001 frequencies (0.0005 Hz apart) and integrated by
    ``np.trapezoid``; outputs by hand: point ``G(r) q``, stroke ``R^T G(r)
    r``, force ``(k + i w c)`` times the stroke.
    """
    path = tmp_path / "o.yaml"
    path.write_text(ORACLE_PLATFORM)
    s_z, s_x, s_f = 2e-3, 1e-3, 9.0  # (m/s^2)^2/Hz, N^2/Hz, flat 1..100 Hz
    table = "random:\n  inputs:\n"
    table += f"    - {{axis: Z, psd: {{table: [[1, {s_z}], [100, {s_z}]], units: m2/s4/Hz}}}}\n"
    table += f"    - {{axis: X, psd: {{table: [[1, {s_x}], [100, {s_x}]], units: m2/s4/Hz}}}}\n"
    table += f"    - {{force: y, at: head, psd: {{table: [[1, {s_f}], [100, {s_f}]], units: N2/Hz}}}}\n"
    path.write_text(ORACLE_PLATFORM + table)
    run = random_run(str(path), note=lambda _: None)
    inertia = np.diag(800.0 * np.array([0.5, 0.7, 0.8]) ** 2)
    pos = np.array(
        [[0.9, 0.6, -0.4], [0.9, -0.6, -0.4], [-1.0, 0.5, -0.45], [-1.0, -0.5, -0.45]]
    )
    k = np.array([[8e4, 9e4, 3e5]] * 2 + [[7e4, 7e4, 2.5e5]] * 2)
    c = np.array([[150, 150, 600]] * 2 + [[100, 100, 400], [0, 0, 0]])
    ori = np.array([[0, 25, 0], [0, 0, 0], [10, 0, 15], [0, 0, 0]])
    m, kk, cc = oracle.assemble(800.0, inertia, pos, k, orientations=ori, c=c)
    head = np.array([0.3, 0.2, 0.6])
    g_head = oracle.point_map(head)
    f = np.linspace(1.0, 100.0, 200_001)
    w = 2 * np.pi * f
    ref: dict[tuple[str, ...], np.ndarray] = {}
    inputs = [
        (-m[:, 2], s_z, 2),  # unit floor acceleration along Z: -M e_Z
        (-m[:, 0], s_x, 0),
        (g_head.T @ np.array([0.0, 1.0, 0.0]), s_f, None),  # 1 N along y at head
    ]
    for rhs, level, axis in inputs:
        z = (
            kk[None]
            - w[:, None, None] ** 2 * m[None]
            + 1j * w[:, None, None] * cc[None]
        )
        rel = np.linalg.solve(z, np.broadcast_to(rhs, (f.size, 6))[..., None])[..., 0]
        absolute = rel.copy()
        if axis is not None:  # floor displacement of a unit acceleration
            absolute[:, axis] += -1.0 / w**2
        acc = -(w**2)[:, None] * absolute
        series = {("relative_displacement", "Z"): rel[:, 2]}
        series[("absolute_acceleration", "phi_y")] = acc[:, 4]
        series[("points", "head", "absolute_acceleration", "y")] = (acc @ g_head.T)[
            :, 1
        ]
        series[("points", "head", "relative_displacement", "x")] = (rel @ g_head.T)[
            :, 0
        ]
        for i, name in enumerate("ABCD"):
            stroke = rel @ (oracle.support_axes(ori[i]).T @ oracle.point_map(pos[i])).T
            series[("supports", name, "deformation", "z")] = stroke[:, 2]
            force = stroke * (k[i] + 1j * w[:, None] * c[i])
            series[("supports", name, "force", "x")] = force[:, 0]
        for key, h in series.items():
            ref[key] = ref.get(key, 0.0) + np.trapezoid(np.abs(h) ** 2 * level, f)
    for key, want in ref.items():
        got = run.result.rms[run.result.paths.index(key)] ** 2
        # the rule's 6e-5 (the reference's own error is ~1e-7)
        assert got == pytest.approx(want, rel=2e-4), key
