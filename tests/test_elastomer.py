"""Elastomer mounts (issue 16, section 3): frequency-dependent stiffness and loss.

References are derived here, never read from the package:

* a table is interpolated log-log (``ln ratio`` linear in ``ln f``; the loss
  log-log between positive values, linear in ``ln f`` on a segment with a
  zero end) and held constant beyond its ends: :func:`table_at` below;
* a symmetric layout with tables along z only has a decoupled bounce mode,
  a one-DOF oscillator ``m Z'' + 4 k_z ratio(f) (1 + i loss(f)) Z = F``;
  its natural frequency solves ``f = sqrt(4 k_z ratio(f) / m) / 2 pi``
  (``scipy.optimize.brentq``);
* the harmonic response solves, frequency by frequency,
  ``(K(f) - w^2 M + i w C) Q = F + (K(f) - K_g + i w C) Q_g`` with ``K(f)``
  assembled here support by support and axis by axis, ``K_g`` the
  overturning ``-W h`` of the weight on phi_x, phi_y (symmetric layout).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli
from oracle import point_map, support_axes
from scipy.optimize import brentq

from eli_vib.analysis import elastomer as ae
from eli_vib.analysis.modal import analyse
from eli_vib.analysis.sweep import sweep
from eli_vib.api import load
from eli_vib.design import Grid, StiffnessTable, make_drive
from eli_vib.physics.elastomer import table_values

G = 9.80665  # standard gravity [m/s^2]
ROWS = [[1.0, 1.2, 0.05], [10.0, 1.5, 0.10], [100.0, 2.0, 0.20]]


def table_at(rows, f: float) -> tuple[float, float]:
    """Ratio and loss at f: the interpolation rule, written out independently."""
    t = np.asarray(rows, dtype=float)
    if len(t) == 1:  # one row: constant
        return float(t[0, 1]), float(t[0, 2])
    fc = min(max(f, t[0, 0]), t[-1, 0])  # held constant beyond the ends
    j = int(np.searchsorted(t[:, 0], fc, side="right")) - 1
    j = min(max(j, 0), len(t) - 2)
    f0, f1 = t[j, 0], t[j + 1, 0]
    s = math.log(fc / f0) / math.log(f1 / f0)
    ratio = t[j, 1] * (t[j + 1, 1] / t[j, 1]) ** s
    l0, l1 = t[j, 2], t[j + 1, 2]
    loss = l0 * (l1 / l0) ** s if l0 > 0 and l1 > 0 else l0 + s * (l1 - l0)
    return ratio, loss


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "platform.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def symmetric(
    tmp_path: Path,
    rows,
    *,
    m: float = 1000.0,
    kz: float = 4.0e5,
    h: float = 0.0,
    extra: str = "",
    c: float = 0.0,
    gravity: bool = True,
    lateral: tuple[float, float] = (1.0e5, 1.2e5),
    inertia: str = "{xx: 300, yy: 400, zz: 500}",
) -> Path:
    """Four mounts at (+-0.5, +-0.4, -h), tables along z only."""
    sup = []
    for i, (x, y) in enumerate([(0.5, 0.4), (-0.5, 0.4), (-0.5, -0.4), (0.5, -0.4)]):
        sup.append(
            f"  - name: m{i + 1}\n    position: [{x}, {y}, {-h}]\n"
            f"    stiffness: {{x: {lateral[0]}, y: {lateral[1]}, z: {kz}}}\n"
            f"    damping: {{x: 0, y: 0, z: {c}}}\n"
            f"    dynamic: {{z: {rows}}}\n"
        )
    text = (
        f"gravity_stiffness: {str(gravity).lower()}\n"
        f"body:\n  mass: {m}\n  inertia: {inertia}\n"
        "supports:\n" + "".join(sup) + extra
    )
    return write(tmp_path, text)


def bounce(result) -> int:
    """Index of the Z mode (all its energy in Z: decoupled)."""
    j = int(np.argmax(result.modes.energy[:, 2]))
    assert result.modes.energy[j, 2] == pytest.approx(1.0, abs=1e-12)
    return j


# --- the interpolation ------------------------------------------------------------


def test_table_interpolation_is_log_log_and_held_beyond_the_ends():
    t = StiffnessTable(
        support=0,
        axes=(2,),
        frequency_hz=np.array([2.0, 8.0, 32.0]),
        ratio=np.array([1.2, 1.5, 1.9]),
        loss=np.array([0.1, 0.0, 0.3]),
    )
    # rows, geometric midpoints (4, 16 Hz), beyond both ends
    f = np.array([2.0, 8.0, 32.0, 4.0, 16.0, 0.5, 1e3])
    ratio, loss = table_values(t, f)
    # at the rows: the rows' values exactly (interpolation weight 0 or 1)
    assert ratio[:3] == pytest.approx([1.2, 1.5, 1.9], rel=1e-15)
    assert loss[:3].tolist() == [0.1, 0.0, 0.3]
    # log-log: the ratio at a geometric midpoint is the geometric mean
    assert ratio[3] == pytest.approx(math.sqrt(1.2 * 1.5), rel=1e-14)
    assert ratio[4] == pytest.approx(math.sqrt(1.5 * 1.9), rel=1e-14)
    # a segment with a zero end: linear in ln f, the arithmetic mean there
    assert loss[3] == pytest.approx(0.05, rel=1e-14)
    assert loss[4] == pytest.approx(0.15, rel=1e-14)
    # held constant beyond the ends
    assert ratio[5:].tolist() == pytest.approx([1.2, 1.9], rel=1e-15)
    assert loss[5:].tolist() == [0.1, 0.3]
    # log-log between two positive losses
    t2 = StiffnessTable(
        0, (2,), np.array([1.0, 100.0]), np.ones(2), np.array([0.04, 0.16])
    )
    assert table_values(t2, [10.0])[1][0] == pytest.approx(0.08, rel=1e-14)
    for f1 in (0.3, 2.5, 7.0, 20.0, 500.0):  # the test's own rule agrees
        r, lo = table_values(t, [f1])
        assert (r[0], lo[0]) == pytest.approx(
            table_at(np.column_stack([t.frequency_hz, t.ratio, t.loss]), f1), rel=1e-13
        )


# --- modes at their own frequencies ------------------------------------------------


def test_bounce_mode_solves_its_own_frequency(tmp_path):
    m, kz = 1000.0, 4.0e5
    design = load(
        symmetric(
            tmp_path, ROWS, m=m, kz=kz, h=0.3, extra="damping: {loss_factor: 0.02}\n"
        )
    )
    result = ae.dynamic_modes(analyse(design.system, design.damping))
    _, info = ae.mode_info(result)
    j = bounce(result)

    def residual(f: float) -> float:
        return f - math.sqrt(4 * kz * table_at(ROWS, f)[0] / m) / (2 * math.pi)

    want = brentq(residual, 0.5, 200.0, xtol=1e-14, rtol=1e-15)
    # iterated to 1e-10 relative (the fixed-point map contracts by ~0.05
    # here, so the error left is ~5e-12): 1e-10 leaves a margin
    assert result.modes.frequency_hz[j] == pytest.approx(want, rel=1e-10)
    assert info.status[j] == "iterated"
    # the static bounce differs (ratio ~1.4 there): the table acts
    static = math.sqrt(4 * kz / m) / (2 * math.pi)
    assert info.static_hz[j] == pytest.approx(static, rel=1e-12)
    assert abs(want / static - 1) > 0.1
    # the mode strains only the z tables: its loss is the table's at f plus
    # the platform's eta (Im / Re of 4 kz ratio (1 + i (loss + eta)))
    assert info.loss[j] == pytest.approx(table_at(ROWS, want)[1] + 0.02, rel=1e-9)
    # the tables' share leaves eta out: the table's loss alone
    assert info.table_loss[j] == pytest.approx(table_at(ROWS, want)[1], rel=1e-9)
    # no warning: every mode converged, within the table
    assert not info.notes


def test_mode_below_the_table_is_held_and_warned(tmp_path):
    m, kz = 1000.0, 4.0e5  # static bounce 6.37 Hz, table from 20 Hz
    rows = [[20.0, 1.3, 0.1], [100.0, 1.8, 0.2]]
    design = load(symmetric(tmp_path, rows, m=m, kz=kz))
    result = ae.dynamic_modes(analyse(design.system, design.damping))
    j = bounce(result)
    # ratio held at its 20 Hz value: a closed form
    want = math.sqrt(4 * kz * 1.3 / m) / (2 * math.pi)
    assert result.modes.frequency_hz[j] == pytest.approx(want, rel=1e-10)
    said = [w for w in result.warnings if f"mode {j + 1} (Z)" in w]
    assert said and "20 Hz are held" in said[0], result.warnings
    assert "support 'm1' (z)" in said[0]


def test_a_cycling_iteration_is_reported_and_solved(tmp_path):
    # ratio ~ f^-3 between 5 and 10 Hz: f <- f_s sqrt(ratio(f)) has the slope
    # -1.5 at its root, so the iteration leaves it and cycles between the
    # held ends (4.5 and 12.7 Hz); the one root is 7.27 Hz.
    m, kz = 1000.0, 4.0e5
    rows = [[5.0, 4.0, 0.1], [10.0, 0.5, 0.1]]
    design = load(symmetric(tmp_path, rows, m=m, kz=kz))
    result = ae.dynamic_modes(analyse(design.system, design.damping))
    _, info = ae.mode_info(result)
    j = bounce(result)

    def residual(f: float) -> float:
        return f - math.sqrt(4 * kz * table_at(rows, f)[0] / m) / (2 * math.pi)

    want = brentq(residual, 5.0, 10.0, xtol=1e-14, rtol=1e-15)
    assert info.status[j] == "bisected"
    # bisection in ln f to 1e-10: 1e-9 relative
    assert result.modes.frequency_hz[j] == pytest.approx(want, rel=1e-9)
    said = [w for w in result.warnings if w.startswith(f"mode {j + 1} (Z)")]
    assert said and "does not converge" in said[0], result.warnings
    # the modal approximation is still defined (one root)
    omega, zeta = ae.modal_values(result)
    assert omega[j] == pytest.approx(2 * math.pi * want, rel=1e-9)
    assert zeta[j] == pytest.approx(0.05, rel=1e-12)  # loss 0.1 -> eta / 2


def test_several_frequencies_are_reported_and_refused_for_modal_analyses(tmp_path):
    # ratio ~ f^4 between 5 and 10 Hz: f = f_s sqrt(ratio(f)) has three
    # roots, 3.18 Hz (below the table, ratio 0.25), 7.85 Hz and 12.7 Hz
    # (above, ratio 4). Soft lateral mounts and a small inertia keep the
    # bounce the fourth mode whatever the ratio (X, Y, phi_z below 3.18 Hz,
    # the rocking modes above the bounce), so that it is one branch.
    m, kz = 1000.0, 4.0e5
    rows = [[5.0, 0.25, 0.0], [10.0, 4.0, 0.0]]
    design = load(
        symmetric(
            tmp_path,
            rows,
            m=m,
            kz=kz,
            c=500.0,
            lateral=(1.0e4, 1.2e4),
            inertia="{xx: 50, yy: 80, zz: 100}",
            gravity=False,
        )
    )
    result = ae.dynamic_modes(analyse(design.system, design.damping))
    _, info = ae.mode_info(result)
    j = bounce(result)
    f_s = math.sqrt(4 * kz / m) / (2 * math.pi)
    roots = [f_s * 0.5, f_s * 2.0]
    roots.insert(
        1,
        brentq(
            lambda f: f - f_s * math.sqrt(table_at(rows, f)[0]), 5.0, 10.0, xtol=1e-14
        ),
    )
    assert info.status[j] == "ambiguous"
    said = [w for w in result.warnings if w.startswith(f"mode {j + 1} (Z)")]
    assert said and "several frequencies" in said[0]
    for r in roots:
        assert f"{r:.6g}" in said[0], (r, said[0])
    # the iteration from the static 6.37 Hz falls to the lowest root
    assert result.modes.frequency_hz[j] == pytest.approx(roots[0], rel=1e-9)
    with pytest.raises(ValueError, match="several natural frequencies"):
        ae.modal_values(result)
    with pytest.raises(ValueError, match="several natural frequencies"):
        ae.equivalent_matrices(result)


# --- the harmonic response ------------------------------------------------------------


def _grid(f_from: float, f_to: float, points: int = 40) -> Grid:
    return Grid(f_from_hz=f_from, f_to_hz=f_to, points=points, log=True)


def test_bounce_sweep_with_modal_damping_is_the_one_dof_solve(tmp_path):
    m, kz, zeta = 1000.0, 4.0e5, 0.03
    design = load(
        symmetric(tmp_path, ROWS, m=m, kz=kz, extra=f"damping: {{ratio: {zeta}}}\n")
    )
    res = sweep(design, [make_drive("force", 2, 1.0)], _grid(0.5, 150.0))
    modal = ae.dynamic_modes(analyse(design.system, design.damping))
    wn = 2 * math.pi * modal.modes.frequency_hz[bounce(modal)]
    for f, q in zip(res.frequency_hz, res.response[:, 2], strict=True):
        w = 2 * math.pi * f
        ratio, loss = table_at(ROWS, f)
        # the modal ratio is the bounce's viscous damping at its own frequency
        want = 1.0 / (
            4 * kz * ratio * (1 + 1j * loss) - m * w * w + 2j * zeta * wn * m * w
        )
        # one complex division per frequency: 1e-10 relative
        assert q == pytest.approx(want, rel=1e-10), f
    # 0.5 and 150 Hz are beyond the table: warned once, naming the support
    beyond = [w for w in res.warnings if "beyond the stiffness table" in w]
    assert len(beyond) == 1, res.warnings  # once: the four tables share a range
    names = ", ".join(f"support 'm{i}' (z)" for i in range(1, 5))
    assert f"tables of {names}, 1-100 Hz" in beyond[0]
    assert "the sweep (0.5-150 Hz)" in beyond[0]
    assert "at 1 Hz and 100 Hz are held" in beyond[0]
    # a one-row table is a constant: never "beyond" it
    one = load(symmetric(tmp_path, [[5.0, 1.4, 0.1]], m=m, kz=kz))
    res1 = sweep(one, [make_drive("force", 2, 1.0)], _grid(0.5, 150.0))
    assert not [w for w in res1.warnings if "beyond" in w], res1.warnings
    # the peak is the bounce at its own frequency, near f_n
    assert any(abs(p.frequency_hz / (wn / 2 / math.pi) - 1) < 0.01 for p in res.peaks)


COUPLED = """\
gravity_stiffness: false
damping: {loss_factor: 0.015}
body:
  mass: 2400.0
  inertia: {xx: 820.0, yy: 1540.0, zz: 1790.0, xy: -65.0, xz: 110.0, yz: 24.0}
supports:
  - name: fl
    position: [0.95, 0.60, -0.45]
    stiffness: {x: 3.5e5, y: 3.5e5, z: 1.4e6}
    damping: {x: 800, y: 800, z: 2500}
    orientation: [0, -30, 0]
    dynamic: [[2, 1.15, 0.06], [20, 1.4, 0.1], [200, 1.8, 0.15]]
  - name: fr
    position: [0.95, -0.60, -0.45]
    stiffness: {x: 3.5e5, y: 3.5e5, z: 1.4e6}
    damping: {x: 800, y: 800, z: 2500}
    orientation: [0, -30, 0]
    dynamic: {z: [[3, 1.3, 0.0], [30, 1.6, 0.2]], x: [[5, 1.1, 0.05]]}
  - name: rl
    position: [-1.10, 0.55, -0.50]
    stiffness: {x: 3.0e5, y: 3.0e5, z: 1.2e6}
    damping: {x: 700, y: 700, z: 2200}
    orientation: [0, 30, 0]
  - name: rr
    position: [-1.10, -0.55, -0.50]
    stiffness: {x: 3.0e5, y: 3.0e5, z: 1.2e6}
    rotational_stiffness: {x: 0, y: 0, z: 500}
    damping: {x: 700, y: 700, z: 2200}
    orientation: [0, 30, 0]
"""
COUPLED_TABLES = {  # support -> axis -> rows
    0: {a: [[2, 1.15, 0.06], [20, 1.4, 0.1], [200, 1.8, 0.15]] for a in (0, 1, 2)},
    1: {2: [[3, 1.3, 0.0], [30, 1.6, 0.2]], 0: [[5, 1.1, 0.05]]},
}


def _coupled_matrices(f: float, eta: float):
    """M, K(f) (complex, eta included) and C of COUPLED, assembled here."""
    pos = [
        [0.95, 0.60, -0.45],
        [0.95, -0.60, -0.45],
        [-1.10, 0.55, -0.50],
        [-1.10, -0.55, -0.50],
    ]
    k = [[3.5e5, 3.5e5, 1.4e6]] * 2 + [[3.0e5, 3.0e5, 1.2e6]] * 2
    c = [[800, 800, 2500]] * 2 + [[700, 700, 2200]] * 2
    ori = [[0, -30, 0]] * 2 + [[0, 30, 0]] * 2
    m = np.zeros((6, 6))
    m[:3, :3] = 2400.0 * np.eye(3)
    m[3:, 3:] = [[820.0, -65.0, 110.0], [-65.0, 1540.0, 24.0], [110.0, 24.0, 1790.0]]
    kk = np.zeros((6, 6), dtype=complex)
    cc = np.zeros((6, 6))
    for i in range(4):
        axes = support_axes(ori[i])
        g = point_map(pos[i])
        for a in range(3):
            b = axes[:, a] @ g
            factor = 1.0 + 1j * eta
            if a in COUPLED_TABLES.get(i, {}):
                ratio, loss = (
                    table_at(COUPLED_TABLES[i][a], f) if f > 0 else (1.0, -eta)
                )
                factor = ratio * (1.0 + 1j * (loss + eta))
            kk += k[i][a] * factor * np.outer(b, b)
            cc += c[i][a] * np.outer(b, b)
    nz = np.zeros(6)
    nz[3:] = support_axes(ori[3])[:, 2]  # rr's rotational stiffness, own z
    kk += 500.0 * (1.0 + 1j * eta) * np.outer(nz, nz)
    return m, kk, cc


def test_coupled_sweep_is_the_direct_complex_solve(tmp_path):
    design = load(write(tmp_path, COUPLED))
    eta = 0.015
    force = make_drive("force", 2, 1.0, r=np.array([0.7, 0.2, 0.35]))
    res = sweep(design, [force], _grid(0.5, 300.0, 80))
    lever = np.array([0.7, 0.2, 0.35])
    load_vec = np.zeros(6, dtype=complex)
    load_vec[2] = 1.0
    load_vec[3:] = np.cross(lever, [0.0, 0.0, 1.0])
    for f, q in zip(res.frequency_hz, res.response, strict=True):
        w = 2 * math.pi * f
        m, k, c = _coupled_matrices(f, eta)
        want = np.linalg.solve(k - w * w * m + 1j * w * c, load_vec)
        # a 6x6 complex solve (condition ~1e3 near the modes): 1e-9 of the
        # largest component
        assert np.max(np.abs(q - want)) <= 1e-9 * np.max(np.abs(want)), f

    floor = make_drive("base", 2, 1e-3)
    res = sweep(design, [floor], _grid(1.0, 100.0, 30))
    qg = np.zeros(6)
    qg[2] = 1e-3
    for f, q in zip(res.frequency_hz, res.response, strict=True):
        w = 2 * math.pi * f
        m, k, c = _coupled_matrices(f, eta)
        want = np.linalg.solve(k - w * w * m + 1j * w * c, (k + 1j * w * c) @ qg)
        assert np.max(np.abs(q - want)) <= 1e-9 * np.max(np.abs(want)), f


def test_floor_tilt_with_gravity_stiffness(tmp_path):
    # Symmetric, h = 0.3 m, gravity on: K_g = -W h on phi_x and phi_y. The
    # weight acts on the absolute rotation, the mounts on the relative one:
    # (K(f) + K_g - w^2 M + i w C) Q = (K(f) + i w C) Q_g.
    m, kz, h, c = 1000.0, 4.0e5, 0.3, 300.0
    design = load(symmetric(tmp_path, ROWS, m=m, kz=kz, h=h, c=c))
    res = sweep(design, [make_drive("base", 3, 1e-4)], _grid(1.0, 60.0, 30))
    pos = [[0.5, 0.4, -h], [-0.5, 0.4, -h], [-0.5, -0.4, -h], [0.5, -0.4, -h]]
    mm = np.diag([m, m, m, 300.0, 400.0, 500.0])
    kg = np.diag([0, 0, 0, -m * G * h, -m * G * h, 0.0])
    qg = np.array([0, 0, 0, 1e-4, 0, 0.0])
    for f, q in zip(res.frequency_hz, res.response, strict=True):
        w = 2 * math.pi * f
        ratio, loss = table_at(ROWS, f)
        k = np.zeros((6, 6), dtype=complex)
        cc = np.zeros((6, 6))
        for p in pos:
            g = point_map(p)
            for a, ka in enumerate((1.0e5, 1.2e5, kz)):
                factor = ratio * (1 + 1j * loss) if a == 2 else 1.0
                k += ka * factor * np.outer(g[a], g[a])
                cc += (c if a == 2 else 0.0) * np.outer(g[a], g[a])
        want = np.linalg.solve(
            k + kg - w * w * mm + 1j * w * cc, (k + 1j * w * cc) @ qg
        )
        assert np.max(np.abs(q - want)) <= 1e-9 * np.max(np.abs(want)), f


def test_neutral_tables_give_the_sweep_of_the_static_platform(tmp_path):
    # Tables of ratio 1 and loss 0 change nothing: the exact solve with the
    # modal damping of the modes at their own frequencies (here the static
    # ones) equals the modal superposition of the platform without tables.
    neutral = "[[1, 1.0, 0.0], [100, 1.0, 0.0]]"
    text = COUPLED.replace("damping: {loss_factor: 0.015}", "damping: {ratio: 0.02}")
    with_tables = text.replace(
        "dynamic: [[2, 1.15, 0.06], [20, 1.4, 0.1], [200, 1.8, 0.15]]",
        f"dynamic: {neutral}",
    ).replace(
        "dynamic: {z: [[3, 1.3, 0.0], [30, 1.6, 0.2]], x: [[5, 1.1, 0.05]]}",
        f"dynamic: {{z: {neutral}}}",
    )
    plain = "\n".join(ln for ln in with_tables.splitlines() if "dynamic:" not in ln)
    a = tmp_path / "a"
    b = tmp_path / "b"
    a.mkdir()
    b.mkdir()
    d_tab = load(write(a, with_tables))
    d_plain = load(write(b, plain + "\n"))
    assert d_tab.system.dynamic and not d_plain.system.dynamic
    drives = [make_drive("force", 1, 1.0, r=np.array([0.3, -0.2, 0.4]))]
    r_tab = sweep(d_tab, drives, _grid(0.5, 80.0, 60))
    r_plain = sweep(d_plain, drives, _grid(0.5, 80.0, 60))
    assert r_tab.frequency_hz == pytest.approx(r_plain.frequency_hz, rel=1e-12)
    # two exact evaluations of one linear system (modal superposition against
    # a direct solve): 1e-9 of the largest component
    scale = np.max(np.abs(r_plain.response), axis=0)
    assert np.all(np.abs(r_tab.response - r_plain.response) <= 1e-9 * scale + 1e-300)


def test_support_force_uses_the_table(tmp_path):
    m, kz, c = 1000.0, 4.0e5, 200.0
    design = load(
        symmetric(
            tmp_path, ROWS, m=m, kz=kz, c=c, extra="damping: {loss_factor: 0.01}\n"
        )
    )
    res = sweep(design, [make_drive("force", 2, 1.0)], _grid(2.0, 50.0, 20))
    assert res.supports is not None
    one = res.supports["m2"]
    for row, f in enumerate(res.frequency_hz):
        w = 2 * math.pi * f
        ratio, loss = table_at(ROWS, f)
        stroke = one["deformation"][row, 2]
        assert stroke == pytest.approx(res.response[row, 2], rel=1e-12)  # bounce only
        want = (kz * ratio * (1 + 1j * (loss + 0.01)) + 1j * w * c) * stroke
        assert one["force"][row, 2] == pytest.approx(want, rel=1e-12)
    stroke, _, force, at = res.supports.largest()
    amp = np.abs(res.supports["m2"]["force"][:, 2])
    assert force[1, 2] == pytest.approx(np.max(amp), rel=1e-12)
    assert at[1, 2] == int(np.argmax(amp))


# --- the modal approximation of simulate and seismic ----------------------------------------


def test_equivalent_matrices_have_the_modes_at_their_own_frequencies(tmp_path):
    m, kz, c = 1000.0, 4.0e5, 300.0
    design = load(symmetric(tmp_path, ROWS, m=m, kz=kz, h=0.2, c=c))
    result = ae.dynamic_modes(analyse(design.system, design.damping))
    _, info = ae.mode_info(result)
    k_eq, c_eq = ae.equivalent_matrices(result)
    mm = result.mass_matrix
    lam = np.linalg.eigvals(np.linalg.solve(mm, k_eq))
    f_eq = np.sort(np.sqrt(lam.real)) / (2 * math.pi)
    # a 6x6 eigenproblem: 1e-9
    assert f_eq == pytest.approx(np.sort(result.modes.frequency_hz), rel=1e-9)
    j = bounce(result)
    wn = 2 * math.pi * result.modes.frequency_hz[j]
    # bounce: K_eq = m wn^2, C_eq = 4 c + m eta_j wn (ratio eta_j / 2)
    assert k_eq[2, 2] == pytest.approx(m * wn * wn, rel=1e-12)
    assert c_eq[2, 2] == pytest.approx(4 * c + m * info.loss[j] * wn, rel=1e-12)
    assert info.loss[j] == pytest.approx(table_at(ROWS, wn / 2 / math.pi)[1], rel=1e-9)
    # seismic: each mode's ratio eta_j / 2, and what the tables add to its
    # support forces at its own frequency (bounce: phi_Z = 1 / sqrt(m), every
    # mount's z stroke)
    omega, zeta = ae.modal_values(result)
    assert omega[j] == pytest.approx(wn, rel=1e-15)
    assert zeta[j] == pytest.approx(0.5 * info.loss[j], rel=1e-12)
    rows = ae.table_force_rows(result)
    ratio = table_at(ROWS, wn / 2 / math.pi)[0]
    for i in range(4):
        want = kz * (ratio - 1.0) / math.sqrt(m)  # what the table adds
        assert rows[j, 3 * i + 2] == pytest.approx(want, rel=1e-9)
        assert rows[:, 3 * i : 3 * i + 2].tolist() == [[0.0, 0.0]] * 6  # no table
    full = ae.mode_force_rows(result)  # the whole force: k ratio(f_j) stroke
    for i in range(4):
        assert full[j, 3 * i + 2] == pytest.approx(kz * ratio / math.sqrt(m), rel=1e-9)


# --- input ---------------------------------------------------------------------------------


def test_a_table_on_an_axis_without_stiffness_is_refused(tmp_path, capsys):
    text = (
        "body:\n  mass: 100.0\n  radii_of_gyration: {x: 0.5, y: 0.5, z: 0.5}\n"
        "supports:\n"
        "  - position: [0, 0, -0.1]\n"
        "    stiffness: {x: 0, y: 1.0e5, z: 1.0e5}\n"
        "    rotational_stiffness: {x: 1.0e4, y: 1.0e4, z: 1.0e4}\n"
        "    dynamic: {x: [[1, 1.2, 0.1]]}\n"
    )
    path = write(tmp_path, text)
    code, _, err = run_cli(["modal", str(path)], capsys)
    assert code == 2, err
    assert f"{path}:8:" in err and "supports[0].dynamic.x:" in err, err
    assert "has none along x" in err
    assert "Traceback" not in err


def test_the_modal_result_shares_the_exact_model(tmp_path):
    # The frequency-domain checks (ground, human, support_force) read
    # ModalResult.response_model: with tables it must be the direct solve.
    from dataclasses import fields

    from eli_vib.analysis.modal import ModalResult
    from eli_vib.physics.elastomer_frf import DynamicResponseModel

    if "elastomer" not in {f.name for f in fields(ModalResult)}:
        pytest.skip("ModalResult does not yet build the elastomer model (lead)")
    m, kz = 1000.0, 4.0e5
    design = load(symmetric(tmp_path, ROWS, m=m, kz=kz))
    result = analyse(design.system, design.damping)
    assert isinstance(result.response_model, DynamicResponseModel)
    f = np.geomspace(0.5, 150.0, 25)
    q = result.response_model.response(2 * np.pi * f, np.array([0, 0, 1.0, 0, 0, 0]))
    for fi, qi in zip(f, q[:, 2], strict=True):
        ratio, loss = table_at(ROWS, fi)
        w = 2 * math.pi * fi
        assert qi == pytest.approx(
            1 / (4 * kz * ratio * (1 + 1j * loss) - m * w * w), rel=1e-10
        )
    j = bounce(result)
    want = brentq(
        lambda x: x - math.sqrt(4 * kz * table_at(ROWS, x)[0] / m) / (2 * math.pi),
        0.5,
        200.0,
        xtol=1e-14,
    )
    assert result.modes.frequency_hz[j] == pytest.approx(want, rel=1e-10)


def test_receptance_is_the_inverse_of_the_dynamic_stiffness(tmp_path):
    design = load(write(tmp_path, COUPLED))
    result = ae.dynamic_modes(analyse(design.system, design.damping))
    model = ae.response_model(result)
    f = np.array([0.0, 0.7, 3.0, 9.0, 40.0, 250.0])
    h = model.receptance(2 * np.pi * f)
    for fi, hi in zip(f[1:], h[1:], strict=True):
        w = 2 * math.pi * fi
        m, k, c = _coupled_matrices(fi, 0.015)
        want = np.linalg.inv(k - w * w * m + 1j * w * c)
        # a 6x6 inverse: 1e-9 of its largest entry
        assert np.max(np.abs(hi - want)) <= 1e-9 * np.max(np.abs(want)), fi
    # 0 Hz: the static stiffness (the ratios are relative to it), no loss
    # (_coupled_matrices at f = 0 takes every ratio as 1 and no loss)
    k_static = _coupled_matrices(0.0, 0.0)[1].real
    assert np.max(np.abs(h[0] - np.linalg.inv(k_static))) <= 1e-9 * np.max(
        np.abs(np.linalg.inv(k_static))
    )


def test_an_undamped_mount_resonance_is_inf_never_nan(tmp_path):
    # Tables without loss, no dampers, no eta: the bounce at its own
    # frequency is an exact resonance; the response there is inf along Z and
    # exactly 0 elsewhere (a vertical force at the CM of a symmetric layout).
    rows = [[1.0, 1.2, 0.0], [100.0, 1.8, 0.0]]
    design = load(symmetric(tmp_path, rows, gravity=False))
    result = ae.dynamic_modes(analyse(design.system, design.damping))
    j = bounce(result)
    res = sweep(design, [make_drive("force", 2, 1.0)], _grid(1.0, 30.0, 30), result)
    at = int(np.argmin(np.abs(res.frequency_hz - result.modes.frequency_hz[j])))
    assert res.frequency_hz[at] == result.modes.frequency_hz[j]  # on the grid
    q = res.response[at]
    assert np.isinf(q[2]) and not np.isnan(q).any()
    assert np.all(q[[0, 1, 3, 4, 5]] == 0)
    assert not res.damped
    assert any("unbounded" in w for w in res.warnings)
    # next to it, finite and the one-DOF value
    f = res.frequency_hz[at + 1]
    w = 2 * math.pi * f
    want = 1 / (4 * 4.0e5 * table_at(rows, f)[0] - 1000.0 * w * w)
    assert res.response[at + 1, 2] == pytest.approx(want, rel=1e-9)


def test_doubtful_tables_are_warned(tmp_path):
    from eli_vib.config.elastomer import doubts

    soft = [[1.0, 0.8, 0.1], [10.0, 1.1, 0.1]]  # below 1: softer than static
    steep = [[5.0, 1.0, 0.1], [10.0, 3.0, 0.1]]  # f^1.58
    mild = ROWS  # f^0.1-0.12: rubber
    for rows, want in ((soft, "ratio of 0.8"), (steep, "f^1.6 between 5 and 10 Hz")):
        design = load(symmetric(tmp_path, rows))
        said = doubts(design.system, lambda path: ".".join(map(str, path)))
        # one per support (four mounts), positioned at its dynamic key
        assert len(said) == 4, said
        assert said[0].startswith("supports.0.dynamic: support 'm1'")
        assert want in said[0], said[0]
    design = load(symmetric(tmp_path, mild))
    assert doubts(design.system, str) == []
