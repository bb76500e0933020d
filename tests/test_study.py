"""Design studies (``eli-vib study``) against independent references.

The batched kernel (:mod:`eli_vib.physics.batch`), the case arrays and
verdicts of a study (:mod:`eli_vib.analysis.study`,
:mod:`eli_vib.checks.batch`) and the command line are checked against:

- the single-design solver and checks (``analyse`` + ``run_checks``), which
  share no code path with the stacked kernel and the vectorised verdicts;
- ``scipy.linalg.eigh(K, M)`` on stiffness matrices assembled here from
  ``K = sum G^T R diag(k) R^T G`` (written out with ``np.cross``);
- closed forms of the symmetric platform: ``f_Z = sqrt(4 kz / m) / 2 pi``,
  ``f_phiz = sqrt(4 (a^2 ky + b^2 kx) / Jz) / 2 pi``, static sag ``m g / 4 kz``;
- the distributions a tolerance study samples (uniform, normal), with
  tolerances derived from the sample size;
- hand values of the Wilson score interval.
"""

# Expected messages are kept as whole strings, so that they can be grepped
# for in the source: long lines are allowed here.

from __future__ import annotations

import csv
import io
import itertools
import json
import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from conftest import CONFIGS, make_system
from conftest import run_cli as run

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis.modal import analyse
from eli_vib.analysis.study import (
    StudyResult,
    case_arrays,
    case_system,
    evaluate,
    natural_frequencies,
    summarise,
    wilson,
)
from eli_vib.checks import (
    AvoidBand,
    Limits,
    ModeLimit,
    ModePair,
    all_checks,
)
from eli_vib.checks.batch import make_verdicts, needs_shapes
from eli_vib.checks.batch import static_deflection as batch_static_deflection
from eli_vib.config.build import load_design, read_platform
from eli_vib.config.limits import read_limits
from eli_vib.config.seismic import resolve
from eli_vib.config.study import (
    build_study,
    grid,
    parse_tolerance,
    resolve_path,
    samples,
    screen,
    study_base,
)
from eli_vib.errors import UsageError
from eli_vib.physics.batch import (
    sort6,
    stacked_load,
    stacked_matrices,
    stacked_modes,
    stacked_system,
    symmetric_frequencies,
)
from eli_vib.physics.rigid_body import rotation_matrix
from eli_vib.physics.rigid_body import static_deflection as single_static_deflection

ELI = CONFIGS / "eli-np-platform.yaml"
MACHINE = CONFIGS / "machine-on-mounts.yaml"
G = STANDARD_GRAVITY
TWO_PI = 2.0 * math.pi

# The ELI example (configs/eli-np-platform.yaml), for the closed forms.
ELI_M = 5.41e7
ELI_R = (13.68, 23.17, 26.77)
ELI_A, ELI_B, ELI_H = 35.0, 20.0, 3.0
ELI_KX, ELI_KY, ELI_KZ = 8.0e8, 8.0e8, 1.37e9
ELI_JZ = ELI_M * ELI_R[2] ** 2


def f_bounce(kz: float | np.ndarray, m: float = ELI_M) -> float | np.ndarray:
    """Bounce frequency of four supports of vertical stiffness kz [Hz]."""
    return np.sqrt(4.0 * kz / m) / TWO_PI


F_PHIZ = math.sqrt(4.0 * (ELI_A**2 * ELI_KY + ELI_B**2 * ELI_KX) / ELI_JZ) / TWO_PI

# Check kinds a study evaluates on arrays (the others need a response).
STUDY_KINDS = {
    "stability",
    "frequency",
    "mode",
    "avoid",
    "separation",
    "decoupling",
    "static",
    "tension",
}
# The single-design checks name a mode with its label, "mode 3 (Z)" or
# "Z (mode 3)"; the study's names carry no label (it changes from case to
# case): strip the trailing parenthesis to match them.
LABEL = re.compile(r" \([^()]*\)$")


def load(path: Path):
    inp = read_platform(str(path), full=True)
    return inp, study_base(inp)


# --- independent references ----------------------------------------------------


def reference_matrices(mass, inertia, positions, rotations, k, kr):
    """M and K of one design, assembled from the displacement of each support.

    A small rigid motion q = (u, theta) moves a point r by u + theta x r; the
    support's spring (axes R, stiffness k along them) stores
    1/2 d^T R diag(k) R^T d; a rotational spring 1/2 theta^T R diag(kr) R^T theta.
    """
    m = np.zeros((6, 6))
    m[:3, :3] = mass * np.eye(3)
    m[3:, 3:] = inertia
    kk = np.zeros((6, 6))
    for r, rot, ki, kri in zip(positions, rotations, k, kr, strict=True):
        g = np.zeros((3, 6))
        g[:, :3] = np.eye(3)
        for j in range(3):
            g[:, 3 + j] = np.cross(np.eye(3)[j], r)
        kk += g.T @ rot @ np.diag(ki) @ rot.T @ g
        kk[3:, 3:] += rot @ np.diag(kri) @ rot.T
    return m, kk


def reference_load_stiffness(mass, positions, rotations, k, k_ref):
    """The load stiffness of the weight's static support forces, from scratch.

    The elastic statics by least squares (min-norm where a direction is
    free), each support's force on the body ``F = -R diag(k) R^T u``, and the
    second-order work of the preloads on the rotations:
    ``K_g = sum_i (F_i . r_i) I - (F_i r_i^T + r_i F_i^T) / 2``.
    """
    load = np.zeros(6)
    load[2] = -mass * G
    q = np.linalg.lstsq(k_ref, load, rcond=1e-12)[0]
    kg = np.zeros((6, 6))
    for r, rot, ki in zip(positions, rotations, k, strict=True):
        u = q[:3] + np.cross(q[3:], r)
        f = -rot @ (ki * (rot.T @ u))
        kg[3:, 3:] += f @ r * np.eye(3) - 0.5 * (np.outer(f, r) + np.outer(r, f))
    return kg


def reference_frequencies(m, k):
    """Generalised symmetric eigenproblem by scipy (LAPACK sygvd) [Hz]."""
    lam = scipy.linalg.eigh(k, m, eigvals_only=True)
    return np.sqrt(np.maximum(lam, 0.0)) / TWO_PI


def box_inertia(rng, mass, length):
    """A realisable inertia tensor: a box, turned by a random rotation."""
    dims = length * rng.uniform(0.3, 1.5, 3)
    p = (
        mass
        / 12.0
        * np.array(
            [
                dims[1] ** 2 + dims[2] ** 2,
                dims[0] ** 2 + dims[2] ** 2,
                dims[0] ** 2 + dims[1] ** 2,
            ]
        )
    )
    q = rotation_matrix(rng.uniform(-180, 180, 3))
    return q @ np.diag(p) @ q.T


def random_symmetric(rng, i):
    """One random symmetric layout: (mass, radii, a, b, h, kx, ky, kz)."""
    length = 10 ** rng.uniform(-0.5, 1.5)
    mass = 10 ** rng.uniform(1, 7)
    dims = length * rng.uniform(0.5, 2.0, 3)
    radii = np.sqrt(
        np.array(
            [
                dims[1] ** 2 + dims[2] ** 2,
                dims[0] ** 2 + dims[2] ** 2,
                dims[0] ** 2 + dims[1] ** 2,
            ]
        )
        / 12.0
    )
    a, b = length * rng.uniform(0.2, 1.0, 2)
    h = 0.0 if i % 5 == 0 else length * rng.uniform(0.01, 0.8)
    kz = mass * (TWO_PI * rng.uniform(0.5, 20.0)) ** 2 / 4.0
    kx, ky = kz * rng.uniform(0.05, 2.0, 2)
    return mass, radii, a, b, h, kx, ky, kz


def symmetric_system(mass, radii, a, b, h, kx, ky, kz):
    pos = np.array([[a, b, -h], [-a, b, -h], [-a, -b, -h], [a, -b, -h]])
    return make_system(
        mass, mass * np.diag(np.square(radii)), pos, [kx, ky, kz], gravity=True
    )


# --- 1. the kernel against the single-design solver ------------------------


def symmetric_designs(n=50, seed=20261216):
    rng = np.random.default_rng(seed)
    designs = [random_symmetric(rng, i) for i in range(n)]
    # edge cases: no vertical stiffness (Z and both rocking modes free), no
    # horizontal stiffness (X, Y and phi_z free), X = Y = Z degenerate at h = 0
    designs += [
        (1000.0, np.array([0.8, 1.1, 1.3]), 1.2, 0.7, 0.4, 2e5, 3e5, 0.0),
        (1000.0, np.array([0.8, 1.1, 1.3]), 1.2, 0.7, 0.4, 0.0, 0.0, 5e5),
        (1000.0, np.array([0.8, 1.1, 1.3]), 1.2, 0.7, 0.0, 5e5, 5e5, 5e5),
    ]
    return designs


def test_symmetric_closed_forms_and_stack_equal_the_single_design_solver():
    designs = symmetric_designs()
    cols = np.array([[d[0], *d[1], *d[2:]] for d in designs])  # (N, 10)
    mass, rx, ry, rz, a, b, h, kx, ky, kz = cols.T
    f_closed = symmetric_frequencies(
        mass, mass * rx**2, mass * ry**2, mass * rz**2, a, b, h, kx, ky, kz
    )
    systems = [symmetric_system(*d) for d in designs]
    stack = stacked_system(
        mass,
        np.stack([s.inertia for s in systems]),
        np.stack([s.positions for s in systems]),
        np.tile(np.eye(3), (4, 1, 1)),
        np.stack([s.k for s in systems]),
    )
    mm = stack.mass_matrix
    kk = stack.stiffness + stacked_load(mass, stack).k_gravity  # with the weight
    f_stack, phi = stacked_modes(mm, kk, shapes=True)
    f_only, none = stacked_modes(mm, kk)
    assert none is None
    assert f_closed.shape == f_stack.shape == (len(designs), 6)
    for i, s in enumerate(systems):
        full = analyse(s)
        # analyse orders a cluster of repeated modes by DOF, not by frequency
        f_ref = np.sort(full.modes.frequency_hz)
        m_ref, k_ref = reference_matrices(
            s.mass, s.inertia, s.positions, s.rotations, s.k, s.kr
        )
        k_g = reference_load_stiffness(s.mass, s.positions, s.rotations, s.k, k_ref)
        f_sp = reference_frequencies(m_ref, k_ref + k_g)
        # 1e-9 relative: all are double-precision solutions of the same 6x6
        # problem (backward error ~1e-16 of the largest eigenvalue, spread
        # < 1e4 here); atol for the free (0 Hz) modes, which round-off puts at
        # ~1e-8 of the largest frequency in scipy's answer.
        atol = 1e-7 * f_ref.max()
        for f in (f_closed[i], f_stack[i], f_only[i]):
            np.testing.assert_allclose(f, f_ref, rtol=1e-9, atol=atol)
            np.testing.assert_allclose(f, f_sp, rtol=1e-9, atol=atol)
        # the free (and unstable) modes are exactly 0 in every route, as many
        # as analyse has
        unstable = full.modes.unstable  # None where the weight does not act
        if unstable is None:
            unstable = np.zeros(6, dtype=bool)
        n_free = int(np.sum(full.modes.rigid | unstable))
        assert np.sum(f_closed[i] == 0.0) == n_free
        assert np.sum(f_stack[i] == 0.0) == n_free
    assert phi is not None
    # M-orthonormal shapes: phi^T M phi = I to round-off (1e-10: eigh's
    # orthonormality times the Cholesky reduction, M's condition < 1e4)
    eye = np.swapaxes(phi, 1, 2) @ mm @ phi
    np.testing.assert_allclose(eye, np.broadcast_to(np.eye(6), eye.shape), atol=1e-10)


def general_designs(n=40, seed=5):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        length = 10 ** rng.uniform(-1, 1)
        mass = 10 ** rng.uniform(1, 5)
        inertia = box_inertia(rng, mass, length)
        pos = length * rng.uniform(-1, 1, (5, 3))
        pos[:, 2] = -length * rng.uniform(0.1, 0.8, 5)
        angles = rng.uniform(-40, 40, (5, 3))
        kz = mass * (TWO_PI * rng.uniform(1, 30)) ** 2 / 5
        k = kz * rng.uniform(0.1, 1.5, (5, 3))
        kr = np.zeros((5, 3))
        kr[rng.random(5) < 0.4] = kz * length**2 * rng.uniform(0, 0.1, 3)
        out.append((mass, inertia, pos, angles, k, kr))
    return out


def test_stacked_modes_of_general_layouts_equal_the_single_design_solver():
    designs = general_designs()
    mass = np.array([d[0] for d in designs])
    inertia = np.stack([d[1] for d in designs])
    pos = np.stack([d[2] for d in designs])
    rot = rotation_matrix(np.stack([d[3] for d in designs]))
    k = np.stack([d[4] for d in designs])
    kr = np.stack([d[5] for d in designs])
    assert np.any(inertia[:, 0, 1] != 0)  # full tensors
    mm, ke = stacked_matrices(mass, inertia, pos, rot, k, kr)
    load = stacked_load(mass, stacked_system(mass, inertia, pos, rot, k, kr))
    kk = ke + load.k_gravity
    f, phi = stacked_modes(mm, kk, shapes=True)
    assert phi is not None
    for i, d in enumerate(designs):
        s = make_system(
            d[0], d[1], d[2], d[4], orientations=d[3], kr=d[5], gravity=True
        )
        m_ref, k_ref = reference_matrices(d[0], d[1], d[2], rot[i], d[4], d[5])
        # assembled in a different order: round-off of the largest entry
        np.testing.assert_allclose(mm[i], m_ref, rtol=0, atol=1e-13 * d[0])
        np.testing.assert_allclose(
            ke[i], k_ref, rtol=0, atol=1e-12 * np.abs(k_ref).max()
        )
        # the weight's load stiffness: a well conditioned solve each side
        k_g = reference_load_stiffness(d[0], d[2], rot[i], d[4], k_ref)
        np.testing.assert_allclose(
            load.k_gravity[i], k_g, rtol=0, atol=1e-10 * np.abs(k_g).max()
        )
        k_ref = k_ref + k_g
        f_ref = np.sort(analyse(s).modes.frequency_hz)
        # as above: 1e-9 relative to the single-design solver and to scipy
        np.testing.assert_allclose(f[i], f_ref, rtol=1e-9)
        np.testing.assert_allclose(f[i], reference_frequencies(m_ref, k_ref), rtol=1e-9)
        # mass-normalised, and K-diagonal with the eigenvalues on the diagonal
        p = phi[i]
        np.testing.assert_allclose(p.T @ mm[i] @ p, np.eye(6), atol=1e-10)
        # (the signed eigenvalues of scipy: an unstable mode is 0 Hz, its
        # stiffness quotient negative)
        lam = scipy.linalg.eigh(k_ref, m_ref, eigvals_only=True)
        np.testing.assert_allclose(
            p.T @ kk[i] @ p, np.diag(lam), rtol=0, atol=1e-10 * np.abs(lam).max()
        )
        np.testing.assert_array_equal(f[i] == 0, lam <= 0)


def test_sort6_sorts_like_np_sort():
    for values in (
        [0, 1, 2, 3, 4, 5],
        [1, 1, 2, 3, 3, 3],
        [-1, 0, 0, 7, -np.inf, np.inf],
    ):
        for perm in set(itertools.permutations(values)):
            cols = [np.array([float(x)]) for x in perm]
            got = np.concatenate(sort6(cols))
            np.testing.assert_array_equal(got, np.sort(np.array(perm, dtype=float)))
    rng = np.random.default_rng(1)
    x = rng.normal(size=(6, 10_000))
    x[:, ::7] = np.round(x[:, ::7])  # ties
    got = np.stack(sort6(list(x)))
    np.testing.assert_array_equal(got, np.sort(x, axis=0))


# --- 2. case arrays ------------------------------------------------------------


def test_case_arrays_star_stiffness_each_and_alike():
    inp, base = load(MACHINE)
    s = base.system
    each = resolve_path(inp, "supports[*].stiffness.z", "--tolerance", each=True)
    alike = resolve_path(inp, "supports[*].stiffness.z", "--vary")
    assert each.width == 5
    assert alike.width == 1
    rng = np.random.default_rng(3)
    v = rng.uniform(1e5, 2e6, (8, 5))
    arr = case_arrays(base, [each], v)
    np.testing.assert_array_equal(arr.k[:, :, 2], v)  # each support its own column
    np.testing.assert_array_equal(
        arr.k[:, :, :2], np.broadcast_to(s.k[:, :2], (8, 5, 2))
    )
    np.testing.assert_array_equal(
        arr.positions, np.broadcast_to(s.positions, (8, 5, 3))
    )
    np.testing.assert_array_equal(arr.inertia, np.broadcast_to(s.inertia, (8, 3, 3)))
    arr = case_arrays(base, [alike], v[:, :1])
    np.testing.assert_array_equal(arr.k[:, :, 2], np.repeat(v[:, :1], 5, axis=1))
    # one support by index, and its position
    one = resolve_path(inp, "supports[2].stiffness.x", "--vary")
    where = resolve_path(inp, "supports[4].position[1]", "--vary")
    arr = case_arrays(base, [one, where], np.array([[7e5, 0.25], [8e5, -0.25]]))
    expected = np.tile(s.k, (2, 1, 1))
    expected[:, 2, 0] = [7e5, 8e5]
    np.testing.assert_array_equal(arr.k, expected)
    expected = np.tile(s.positions, (2, 1, 1))
    expected[:, 4, 1] = [0.25, -0.25]
    np.testing.assert_array_equal(arr.positions, expected)
    # a full inertia tensor does not follow the mass
    mass = resolve_path(inp, "body.mass", "--vary")
    arr = case_arrays(base, [mass], np.array([[1000.0], [4000.0]]))
    np.testing.assert_array_equal(arr.mass, [1000.0, 4000.0])
    np.testing.assert_array_equal(arr.inertia, np.broadcast_to(s.inertia, (2, 3, 3)))
    assert arr.symmetric is None


def test_case_arrays_orientation_turns_the_support_axes():
    inp, base = load(MACHINE)
    p = resolve_path(inp, "supports[*].orientation[1]", "--vary")
    arr = case_arrays(base, [p], np.array([[0.0], [45.0]]))
    assert arr.rotations.shape == (2, 5, 3, 3)
    np.testing.assert_allclose(
        arr.rotations[0], np.broadcast_to(np.eye(3), (5, 3, 3)), atol=1e-15
    )
    c = math.sqrt(0.5)  # about y by 45 deg: own x = (c, 0, -c), own z = (c, 0, c)
    turned = np.array([[c, 0, c], [0, 1, 0], [-c, 0, c]])
    np.testing.assert_allclose(
        arr.rotations[1], np.broadcast_to(turned, (5, 3, 3)), atol=1e-15
    )


def test_case_arrays_mass_with_radii_of_gyration_scales_the_inertia():
    inp, base = load(ELI)
    p = resolve_path(inp, "body.mass", "--vary")
    m = np.array([[1e7], [5.41e7], [9e7]])
    arr = case_arrays(base, [p], m)
    expected = m[:, 0, None, None] * np.diag(np.square(ELI_R))  # J = m r^2
    np.testing.assert_allclose(arr.inertia, expected, rtol=1e-15)
    r = resolve_path(inp, "body.radii_of_gyration.z", "--vary")
    arr = case_arrays(base, [p, r], np.array([[2e7, 30.0]]))
    np.testing.assert_allclose(
        np.diag(arr.inertia[0]), 2e7 * np.square([ELI_R[0], ELI_R[1], 30.0]), rtol=1e-15
    )
    # ... and the bounce frequency follows sqrt(4 kz / m)
    f, *_ = natural_frequencies(case_arrays(base, [p], m))
    for row, mass in zip(f, m[:, 0], strict=True):
        assert np.min(np.abs(row - f_bounce(ELI_KZ, mass))) < 1e-12 * row.max()


def test_case_arrays_a_b_h_move_the_four_symmetric_supports():
    inp, base = load(ELI)
    params = [resolve_path(inp, f"supports.symmetric.{x}", "--vary") for x in "abh"]
    v = np.array([[10.0, 5.0, 0.0], [35.0, 20.0, 3.0], [2.0, 40.0, 7.5]])
    arr = case_arrays(base, params, v)
    for (a, b, h), pos in zip(v, arr.positions, strict=True):
        got = {tuple(p) for p in pos}
        assert got == {(sa * a, sb * b, -h) for sa in (1, -1) for sb in (1, -1)}
    assert arr.symmetric is not None
    np.testing.assert_array_equal(np.stack(arr.symmetric[:3], axis=1), v)
    np.testing.assert_array_equal(
        np.stack(arr.symmetric[3:], axis=1), np.tile([ELI_KX, ELI_KY, ELI_KZ], (3, 1))
    )
    # the symmetric stiffness sets all four supports alike
    kz = resolve_path(inp, "supports.symmetric.stiffness.z", "--vary")
    arr = case_arrays(base, [kz], np.array([[1e9], [2e9]]))
    np.testing.assert_array_equal(arr.k[:, :, 2], [[1e9] * 4, [2e9] * 4])
    np.testing.assert_array_equal(arr.symmetric[5], [1e9, 2e9])


# --- 3. vectorised verdicts against the full check ------------------------------


def reference_worst(results) -> float:
    """The worst margin as the study defines it, from the full check's results.

    A failed check without a margin is -inf; no margin at all is nan.
    """
    m = [
        r.margin if r.margin is not None else (math.inf if r.passed else -math.inf)
        for r in results
    ]
    worst = min(m, default=math.inf)
    return math.nan if worst == math.inf else worst


def assert_study_matches_full_check(base, params, values, limits):
    """Every case's verdicts, margins and worst margin equal the full check's."""
    verdicts = make_verdicts(limits, base.system.support_names)
    res = evaluate(
        base,
        params,
        values,
        verdicts=verdicts,
        needs_shapes=needs_shapes(limits),
        screen=screen,
    )
    assert res.valid.all()
    assert res.passed is not None and res.margin is not None
    worst = res.worst_margin
    case_passed = res.case_passed
    assert worst is not None and case_passed is not None
    outcomes = []
    for i, row in enumerate(values):
        full = analyse(case_system(base, params, row))
        # the study's frequencies are the full solver's (see test 1)
        np.testing.assert_allclose(
            res.frequency_hz[i], np.sort(full.modes.frequency_hz), rtol=1e-9
        )
        assert full.stability is not None
        if not full.stability.stable:
            # unstable under its weight: both fail it on the stability check
            # (the single-design checks of its 0 Hz unstable modes are the
            # lead's to define; the study treats them as free modes)
            with np.errstate(divide="ignore", invalid="ignore"):
                checks = all_checks(full, limits)
            assert checks[0].name == "stability: load factor"
            assert not checks[0].passed and not res.passed[i, 0]
            assert not case_passed[i]
            assert res.unstable[i]
            continue
        checks = [c for c in all_checks(full, limits) if c.kind in STUDY_KINDS]
        by_name = {LABEL.sub("", c.name): c for c in checks}
        assert len(by_name) == len(checks)
        assert sorted(by_name) == sorted(res.check_names), f"case {i}"
        for c, name in enumerate(res.check_names):
            ref = by_name[name]
            where = f"case {i} ({row}), {name}"
            assert bool(res.passed[i, c]) == ref.passed, where
            if ref.margin is None:
                assert np.isnan(res.margin[i, c]), where
            else:
                # 1e-9: margins are ratios of frequencies, energy shares or
                # deflections that both routes get to ~1e-12 relative
                assert res.margin[i, c] == pytest.approx(ref.margin, abs=1e-9), where
                # a margin this close to 0 would make the verdict a coin toss
                assert abs(ref.margin) > 1e-7, where
        assert bool(case_passed[i]) == all(c.passed for c in checks)
        ref_worst = reference_worst(checks)
        if math.isnan(ref_worst) or math.isinf(ref_worst):
            assert worst[i] == ref_worst or (
                math.isnan(ref_worst) and np.isnan(worst[i])
            )
        else:
            assert worst[i] == pytest.approx(ref_worst, abs=1e-9)
        outcomes.append([c.passed for c in checks])
    # the grid is a real test: some checks pass in some cases, fail in others
    assert len({len(o) for o in outcomes}) == 1, [len(o) for o in outcomes]
    outcomes = np.array(outcomes)
    assert (outcomes.any(axis=0) & (~outcomes).any(axis=0)).sum() >= 2
    return res


ELI_LIMITS = Limits(
    frequency_min_hz=1.0,
    frequency_max_hz=3.0,
    modes=(ModeLimit(None, "Z", 1.4, 1.9), ModeLimit(4, None, 1.8, None)),
    avoid=(AvoidBand("pump", 2.0, 0.05),),
    separation_min_ratio=1.003,
    separations=(ModePair(("Z", "phi_z"), 1.1),),
    decoupling_min_energy=0.8,
    max_deflection=0.12,
    no_tension=True,
)

MACHINE_LIMITS = Limits(
    frequency_min_hz=2.0,
    frequency_max_hz=10.0,
    modes=(ModeLimit(1, None, 2.9, None), ModeLimit(None, "phi_z", 4.5, 6.0)),
    avoid=(AvoidBand("fan", 7.5, 0.02),),
    separation_min_ratio=1.005,
    separations=(ModePair((1, 2), 1.3), ModePair(("phi_z", 1), 1.3)),
    decoupling_min_energy=0.5,
    max_deflection=0.008,
    no_tension=True,
)


def test_verdicts_of_the_eli_grid_equal_the_full_check():
    inp, base = load(ELI)
    params = [
        resolve_path(inp, "supports.symmetric.stiffness.z", "--vary"),
        resolve_path(inp, "supports.symmetric.h", "--vary"),
    ]
    # h = 0 with kx = ky makes X and Y repeated (and at kz = 8e8 also Z)
    values = grid([np.linspace(0.8e9, 2.0e9, 5), np.array([0.0, 3.0, 5.0])])
    res = assert_study_matches_full_check(base, params, values, ELI_LIMITS)
    assert res.case_passed is not None
    assert res.case_passed.any() and not res.case_passed.all()


@pytest.mark.parametrize(
    ("paths", "axes"),
    [
        (
            ["supports[*].stiffness.z", "body.mass"],
            [np.linspace(0.6e6, 2.0e6, 8), np.array([1800.0, 2400.0, 3000.0])],
        ),
        # the centre mount moved along x (every mount at one x would stand
        # the machine on a line, which its weight tips over: unstable)
        (
            ["supports[*].stiffness.z", "supports[4].position[0]"],
            [np.linspace(0.8e6, 1.6e6, 3), np.array([-0.3, -0.05, 0.3])],
        ),
        # turned support axes (a rotation stack per case)
        (
            ["supports[*].orientation[1]", "supports[4].stiffness.x"],
            [np.array([0.0, 30.0, 60.0]), np.array([1e5, 6e5])],
        ),
    ],
    ids=["kz-mass", "kz-x", "tilt"],
)
def test_verdicts_of_machine_grids_equal_the_full_check(paths, axes):
    inp, base = load(MACHINE)
    params = [resolve_path(inp, p, "--vary") for p in paths]
    assert_study_matches_full_check(base, params, grid(axes), MACHINE_LIMITS)


def test_tension_is_seen_where_the_full_check_sees_it():
    inp, base = load(MACHINE)
    names = ("front-left", "front-right", "rear-left", "rear-right", "centre")
    limits = Limits(no_tension=True)
    verdicts = make_verdicts(limits, base.system.support_names)
    # as given (the centre mount's own x): every mount in compression
    params = [resolve_path(inp, "supports[4].position[0]", "--vary")]
    res = evaluate(base, params, np.array([[-0.05]]), verdicts=verdicts, screen=screen)
    assert res.check_names == [
        "stability: load factor",
        *(f"tension: support {s}" for s in names),
    ]
    assert res.passed is not None and res.passed.all()
    # every mount at the same x: they stand on a line and the body tips over
    # it, held by the inclined mounts; some mounts pull (the reactions of
    # analyse, local z, say which)
    params = [resolve_path(inp, "supports[*].position[0]", "--vary")]
    values = np.array([[-0.3], [-0.05], [0.3]])
    res = evaluate(base, params, values, verdicts=verdicts, screen=screen)
    assert res.passed is not None
    for i, row in enumerate(values):
        full = analyse(case_system(base, params, row))
        assert full.reactions is not None
        weight = full.system.mass * G
        np.testing.assert_array_equal(
            res.passed[i, 1:], full.reactions[:, 2] >= -1e-9 * weight
        )
    assert not res.passed[:, 1:].all()
    assert res.passed.any()


def test_verdicts_of_limits_files_through_the_cli_equal_the_full_check(capsys):
    """limits-pass.yaml and limits-fail.yaml by --limits, read back from JSON."""
    inp, base = load(ELI)
    params = [
        resolve_path(inp, "supports.symmetric.stiffness.z", "--vary"),
        resolve_path(inp, "supports.symmetric.h", "--vary"),
    ]
    for name in ("limits-pass.yaml", "limits-fail.yaml"):
        path = CONFIGS / name
        code, out, err = run(
            [
                "study",
                ELI,
                "--vary",
                "supports.symmetric.stiffness.z=0.8e9:2e9:5",
                "--vary",
                "supports.symmetric.h=1:5:3",
                "--limits",
                path,
                "--format",
                "json",
            ],
            capsys,
        )
        assert code == 0, err
        data = json.loads(out)
        limits, _ = read_limits(inp, base.system, str(path), seismic_case=False)
        # a study of 15 cases checks the response limits too (ground, comfort,
        # support force, seismic) with a full analysis of each case
        quake = resolve(load_design(str(ELI)).seismic)
        assert len(data["cases"]) == 15
        for case in data["cases"]:
            row = np.array([case["values"][p.path] for p in params])
            checks = all_checks(analyse(case_system(base, params, row)), limits, quake)
            failed = sorted(
                LABEL.sub("", c.name) if c.kind in STUDY_KINDS else c.name
                for c in checks
                if not c.passed
            )
            assert sorted(case["failed"]) == failed
            assert case["passed"] == (not failed)
            ref = reference_worst(checks)
            # 1e-9 as above (JSON keeps every digit of a float)
            assert case["worst_margin"] == pytest.approx(ref, abs=1e-9)


def test_static_verdict_on_the_closed_form_route():
    """Static limits without label or decoupling limits: no shapes, no K stack.

    (At commit dd1fd79 this crashed: 'could not broadcast input array from
    shape (3,) into shape (0,)'.)
    """
    inp, base = load(ELI)
    params = [
        resolve_path(inp, "supports.symmetric.stiffness.z", "--vary"),
        resolve_path(inp, "supports.symmetric.h", "--vary"),
    ]
    limits = Limits(
        frequency_min_hz=0.8,
        avoid=(AvoidBand("pump", 1.6, 0.05),),
        max_deflection=0.12,
        no_tension=True,
    )
    assert not needs_shapes(limits)
    values = grid([np.array([1.0e9, 1.5e9, 2.0e9]), np.array([0.0, 3.0])])
    res = assert_study_matches_full_check(base, params, values, limits)
    # sag m g / (4 kz): 0.133 m fails the 0.12 m limit; the bounce at
    # 1.676 Hz (kz = 1.5e9) is inside 1.6 Hz +- 5 %
    assert res.case_passed is not None
    assert list(res.case_passed) == [False, False, False, False, True, True]


def test_static_limits_file_on_the_symmetric_platform_through_the_cli(tmp_path, capsys):
    lim = tmp_path / "static.yaml"
    lim.write_text(
        "limits:\n  frequency_hz: {min: 0.8, max: 3.0}\n  static: {max_deflection: 0.12, no_tension: true}\n"
    )
    code, out, err = run(
        [
            "study",
            ELI,
            "--vary",
            "supports.symmetric.stiffness.z=1e9:1.5e9:2",
            "--limits",
            lim,
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    assert [c["passed"] for c in json.loads(out)["cases"]] == [False, True]


SQUARE = """\
name: square table
body:
  mass: 1000.0
  radii_of_gyration: {x: 0.8, y: 0.8, z: 1.1}
supports:
  symmetric:
    a: 1.0
    b: 1.0
    h: 0.5
    stiffness: {x: 2.0e5, y: 2.0e5, z: 6.0e5}
"""


def test_decoupling_of_repeated_modes_matches_the_full_check(tmp_path):
    path = tmp_path / "square.yaml"
    path.write_text(SQUARE)
    inp, base = load(path)
    params = [resolve_path(inp, "supports.symmetric.stiffness.z", "--vary")]
    values = grid([np.linspace(4e5, 8e5, 41)])
    limits = Limits(decoupling_min_energy=0.95)
    res = evaluate(
        base,
        params,
        values,
        verdicts=make_verdicts(limits, base.system.support_names),
        needs_shapes=True,
        screen=screen,
    )
    assert res.case_passed is not None
    for i, row in enumerate(values):
        full = all_checks(analyse(case_system(base, params, row)), limits)
        assert bool(res.case_passed[i]) == all(c.passed for c in full), row


# --- 4. static deflection ----------------------------------------------------------


def test_batch_static_deflection_equals_the_single_design_one():
    designs = general_designs(12, seed=11)
    mass = np.array([d[0] for d in designs])
    inertia = np.stack([d[1] for d in designs])
    pos = np.stack([d[2] for d in designs])
    rot = rotation_matrix(np.stack([d[3] for d in designs]))
    k = np.stack([d[4] for d in designs])
    kr = np.stack([d[5] for d in designs])
    _, kk = stacked_matrices(mass, inertia, pos, rot, k, kr)
    arrays = case_arrays_of(mass, inertia, pos, rot, k, kr)
    q, ok = batch_static_deflection(arrays, kk)
    assert ok.all()
    for i in range(len(designs)):
        load_ = np.zeros(6)
        load_[2] = -mass[i] * G
        ref = single_static_deflection(kk[i], load_)
        # a 6x6 solve: 1e-9 of the largest component covers the conditioning
        np.testing.assert_allclose(q[i], ref, rtol=0, atol=1e-9 * np.abs(ref).max())
        np.testing.assert_allclose(kk[i] @ q[i], load_, rtol=0, atol=1e-9 * mass[i] * G)


def case_arrays_of(mass, inertia, pos, rot, k, kr):
    from eli_vib.design import CaseArrays

    return CaseArrays(mass, inertia, pos, rot, k, kr)


def test_static_deflection_of_the_symmetric_platform_and_free_directions():
    inp, base = load(ELI)
    params = [
        resolve_path(inp, "supports.symmetric.stiffness.x", "--vary"),
        resolve_path(inp, "supports.symmetric.stiffness.y", "--vary"),
        resolve_path(inp, "supports.symmetric.stiffness.z", "--vary"),
    ]
    values = np.array(
        [
            [ELI_KX, ELI_KY, ELI_KZ],
            [ELI_KX, ELI_KY, 2.0e9],
            [0.0, 0.0, ELI_KZ],  # X, Y and phi_z free, but not along gravity
            [ELI_KX, ELI_KY, 0.0],  # free to fall
        ]
    )
    arrays = case_arrays(base, params, values)
    assert arrays.symmetric is not None
    _, kk = stacked_matrices(
        arrays.mass,
        arrays.inertia,
        arrays.positions,
        arrays.rotations,
        arrays.k,
        arrays.kr,
    )
    # the symmetric layout's route and the general one (K and its eigenvectors)
    for arr in (arrays, replace(arrays, symmetric=None)):
        q, ok = batch_static_deflection(arr, kk)
        np.testing.assert_array_equal(ok, [True, True, True, False])
        for i in range(3):
            # four springs in parallel: sag m g / (4 kz), nothing else moves
            # (1e-12 m: the general route solves K q = f to round-off)
            expected = np.array([0, 0, -ELI_M * G / (4 * values[i, 2]), 0, 0, 0])
            np.testing.assert_allclose(q[i], expected, rtol=0, atol=1e-12)
            load_ = np.zeros(6)
            load_[2] = -ELI_M * G
            np.testing.assert_allclose(
                q[i], single_static_deflection(kk[i], load_), rtol=0, atol=1e-12
            )
    load_ = np.zeros(6)
    load_[2] = -ELI_M * G
    with pytest.raises(ValueError, match="free"):
        single_static_deflection(kk[3], load_)


# --- 5. sampling and chunking --------------------------------------------------------


def test_samples_are_reproducible_by_seed():
    inp, _ = load(MACHINE)
    tols = [
        parse_tolerance("supports[*].stiffness.z=±10%"),
        parse_tolerance("body.mass=normal:5%"),
    ]
    params = [resolve_path(inp, t.path, "--tolerance", each=True) for t in tols]
    for sampling in ("sobol", "lhs", "random"):
        a = samples(params, tols, 256, sampling, 42)
        b = samples(params, tols, 256, sampling, 42)
        c = samples(params, tols, 256, sampling, 43)
        assert a.shape == (256, 6)
        np.testing.assert_array_equal(a, b)
        assert not np.array_equal(a, c)


N_SOBOL = 2**14


def test_uniform_and_normal_samples_follow_their_distributions():
    inp, _ = load(MACHINE)
    tols = [
        parse_tolerance("supports[*].stiffness.z=±10%"),
        parse_tolerance("body.mass=normal:5%"),
        parse_tolerance("supports[0].position[0]=normal:0.01"),
    ]
    params = [resolve_path(inp, t.path, "--tolerance", each=True) for t in tols]
    v = samples(params, tols, N_SOBOL, "sobol", 7)
    assert v.shape == (N_SOBOL, 7)
    base_k = np.array([1.4e6, 1.4e6, 1.2e6, 1.2e6, 9.0e5])
    k = v[:, :5]
    assert np.all(k >= 0.9 * base_k) and np.all(k <= 1.1 * base_k)
    # Tolerances are 5 standard errors of plain Monte Carlo with n = 2^14
    # (scrambled Sobol does better; the bound is what the sample size allows):
    # mean of U(+-10%): sigma = 0.1/sqrt(3) -> SE = 4.5e-4 relative
    se_mean = 0.1 / math.sqrt(3) / math.sqrt(N_SOBOL)
    np.testing.assert_allclose(k.mean(axis=0) / base_k, 1.0, atol=5 * se_mean)
    # std of U(+-10%) is 0.1/sqrt(3); the SE of a sample std is
    # sigma sqrt((kurtosis - 1) / 4n), kurtosis 1.8 for a uniform; 5 SE
    np.testing.assert_allclose(
        k.std(axis=0) / base_k,
        0.1 / math.sqrt(3),
        rtol=5 * math.sqrt(0.8 / (4 * N_SOBOL)),
    )
    # [*]: one independent column per support (SE of a correlation 1/sqrt(n))
    corr = np.corrcoef(k, rowvar=False)
    off = corr[~np.eye(5, dtype=bool)]
    assert np.max(np.abs(off)) < 5 / math.sqrt(N_SOBOL)
    # normal:5% of the mass: sigma = 0.05 * 2400; SE of a std is sigma/sqrt(2n)
    mass = v[:, 5]
    assert mass.mean() == pytest.approx(
        2400.0, abs=5 * 0.05 * 2400 / math.sqrt(N_SOBOL)
    )
    assert mass.std(ddof=1) == pytest.approx(
        0.05 * 2400, rel=5 / math.sqrt(2 * N_SOBOL)
    )
    # normal:SIGMA is absolute [m]
    x = v[:, 6]
    assert x.mean() == pytest.approx(0.95, abs=5 * 0.01 / math.sqrt(N_SOBOL))
    assert x.std(ddof=1) == pytest.approx(0.01, rel=5 / math.sqrt(2 * N_SOBOL))


def test_evaluate_does_not_depend_on_the_chunk_size():
    inp, base = load(MACHINE)
    # normal:60% reaches negative stiffness now and then: invalid cases too
    tols = [
        parse_tolerance("supports[*].stiffness.z=normal:60%"),
        parse_tolerance("body.mass=±10%"),
    ]
    params = [resolve_path(inp, t.path, "--tolerance", each=True) for t in tols]
    values = samples(params, tols, 1000, "sobol", 3)
    verdicts = make_verdicts(MACHINE_LIMITS, base.system.support_names)
    runs = [
        evaluate(
            base,
            params,
            values,
            verdicts=verdicts,
            needs_shapes=True,
            screen=screen,
            chunk=chunk,
        )
        for chunk in (7, 65_536)
    ]
    a, b = runs
    assert 0 < (~a.valid).sum() < 1000
    np.testing.assert_array_equal(a.valid, b.valid)
    np.testing.assert_array_equal(a.frequency_hz, b.frequency_hz)
    np.testing.assert_array_equal(a.passed, b.passed)
    np.testing.assert_array_equal(a.margin, b.margin)
    assert a.check_names == b.check_names
    assert a.invalid == b.invalid
    np.testing.assert_array_equal(a.worst_margin, b.worst_margin)
    # a tolerance study keeps only the counts: the same counts
    lean = evaluate(
        base,
        params,
        values,
        verdicts=verdicts,
        needs_shapes=True,
        screen=screen,
        chunk=7,
        keep=False,
    )
    assert lean.passed is None and lean.margin is None
    np.testing.assert_array_equal(lean.fail_counts, np.sum(~a.passed[a.valid], axis=0))
    np.testing.assert_array_equal(lean.case_passed, a.case_passed)
    np.testing.assert_array_equal(lean.worst_margin, a.worst_margin)
    assert _same_summary(summarise(lean), summarise(a))
    # and the frequencies are NaN exactly for the invalid cases
    assert np.isnan(a.frequency_hz[~a.valid]).all()
    assert np.isfinite(a.frequency_hz[a.valid]).all()


def _same_summary(x, y) -> bool:
    for q in x.percentiles:
        np.testing.assert_array_equal(x.percentiles[q], y.percentiles[q])
    np.testing.assert_array_equal(x.mean, y.mean)
    np.testing.assert_array_equal(x.std, y.std)
    assert (x.samples, x.valid) == (y.samples, y.valid)
    assert x.failure_probability == y.failure_probability
    assert x.interval == y.interval
    return True


# --- 6. summary statistics ------------------------------------------------------------


def test_summarise_equals_numpy_and_counts_failures():
    inp, base = load(MACHINE)
    tols = [parse_tolerance("supports[*].stiffness.z=normal:60%")]
    params = [resolve_path(inp, t.path, "--tolerance", each=True) for t in tols]
    values = samples(params, tols, 512, "random", 9)
    res = evaluate(
        base,
        params,
        values,
        verdicts=make_verdicts(MACHINE_LIMITS, base.system.support_names),
        needs_shapes=True,
        screen=screen,
    )
    s = summarise(res)
    f = res.frequency_hz[res.valid]
    n = len(f)
    assert 0 < n < 512
    assert s.samples == 512 and s.valid == n
    np.testing.assert_allclose(s.mean, f.mean(axis=0), rtol=1e-14)
    np.testing.assert_allclose(s.std, f.std(axis=0, ddof=1), rtol=1e-12)  # sample std
    for q in (1, 5, 50, 95, 99):
        np.testing.assert_allclose(
            s.percentiles[q], np.percentile(f, q, axis=0), rtol=1e-14
        )
    assert res.passed is not None
    passed = res.passed[res.valid]
    assert s.failure_probability["any"] == np.mean(~passed.all(axis=1))
    for c, name in enumerate(res.check_names):
        assert s.failure_probability[name] == np.mean(~passed[:, c])
        k = int(np.sum(~passed[:, c]))
        assert s.interval[name] == wilson(k, n)
    assert 0 < s.failure_probability["any"] < 1


def test_summarise_of_no_valid_case():
    res = StudyResult(
        params=[],
        values=np.zeros((3, 1)),
        frequency_hz=np.full((3, 6), np.nan),
        valid=np.zeros(3, bool),
    )
    s = summarise(res)
    assert s.valid == 0 and s.samples == 3
    assert np.isnan(s.mean).all() and np.isnan(s.std).all()
    assert s.failure_probability == {}


def test_wilson_interval_hand_values():
    # Wilson (1927) score interval, z = 1.96: 0/100 -> [0, 3.70 %],
    # 50/100 -> [40.38 %, 59.62 %], 100/100 -> [96.30 %, 1], worked by hand to
    # 4 decimals (5e-5 is that rounding)
    assert wilson(0, 100) == pytest.approx((0.0, 0.0370), abs=5e-5)
    assert wilson(50, 100) == pytest.approx((0.4038, 0.5962), abs=5e-5)
    assert wilson(100, 100) == pytest.approx((0.9630, 1.0), abs=5e-5)
    # 1 of 10: centre (0.1 + z^2/20) / (1 + z^2/10), half z sqrt(0.009 + z^2/400) / (1 + z^2/10)
    z = 1.959963984540054
    c = (0.1 + z * z / 20) / (1 + z * z / 10)
    h = z * math.sqrt(0.1 * 0.9 / 10 + z * z / 400) / (1 + z * z / 10)
    assert wilson(1, 10) == pytest.approx((c - h, c + h), rel=1e-12)
    assert wilson(1, 10) == pytest.approx((0.0179, 0.4042), abs=5e-5)
    assert wilson(0, 0) == (0.0, 1.0)


# --- 7. a tolerance study with an analytic answer --------------------------------------


def tolerance_json(capsys, spec, n=N_SOBOL, seed=11):
    code, out, err = run(
        [
            "study",
            ELI,
            "--tolerance",
            f"supports.symmetric.stiffness.z={spec}",
            "--samples",
            n,
            "--seed",
            seed,
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    return json.loads(out)


def test_uniform_kz_tolerance_gives_the_bounce_percentiles(capsys):
    """f_Z = f0 sqrt(1 + s), s ~ U(-0.1, 0.1): percentile q at s = 0.1 (2q - 1)."""
    data = tolerance_json(capsys, "±10%")
    assert data["samples"] == N_SOBOL and data["valid_samples"] == N_SOBOL
    fq = data["frequency_hz"]
    f0 = f_bounce(ELI_KZ)
    # the bounce is mode 3 throughout: 1.52-1.68 Hz, between X (1.22) and phi_z
    z = 2
    for name, q in (
        ("p01", 0.01),
        ("p05", 0.05),
        ("p50", 0.5),
        ("p95", 0.95),
        ("p99", 0.99),
    ):
        expected = f0 * math.sqrt(1 + 0.1 * (2 * q - 1))
        # the q-quantile of n uniform draws has SE sqrt(q (1 - q) / n) in u,
        # times df/du = 0.1 f0 / (2 sqrt(1 + s)); 5 SE (Sobol does better)
        se = math.sqrt(q * (1 - q) / N_SOBOL) * 0.1 * f0 / (2 * math.sqrt(0.9))
        assert fq[name][z] == pytest.approx(expected, abs=5 * se), name
    assert fq["p01"][z] == pytest.approx(f0 * math.sqrt(1 - 0.098), rel=1e-3)
    assert fq["p99"][z] == pytest.approx(f0 * math.sqrt(1 + 0.098), rel=1e-3)
    # mean E[sqrt(1 + s)] = (1.1^1.5 - 0.9^1.5) / 0.3, E[f^2] = f0^2
    mean = f0 * (1.1**1.5 - 0.9**1.5) / 0.3
    std = math.sqrt(f0**2 - mean**2)
    assert fq["mean"][z] == pytest.approx(mean, abs=5 * std / math.sqrt(N_SOBOL))
    assert fq["std"][z] == pytest.approx(std, rel=5 / math.sqrt(2 * N_SOBOL))
    # phi_z does not feel kz at all
    for name in ("mean", "p01", "p50", "p99"):
        assert fq[name][3] == pytest.approx(F_PHIZ, rel=1e-12)
    assert fq["std"][3] < 1e-12 * F_PHIZ
    assert data["failure_probability"] == {}  # the file has no limits


def test_normal_kz_tolerance_gives_the_bounce_percentiles(capsys):
    """With kz = k0 (1 + 0.05 x), x ~ N(0, 1): percentile q of f_Z at Phi^-1(q)."""
    data = tolerance_json(capsys, "normal:5%")
    fq = data["frequency_hz"]
    f0 = f_bounce(ELI_KZ)
    for name, x in (("p01", -2.326347874), ("p50", 0.0), ("p99", 2.326347874)):
        q = {"p01": 0.01, "p50": 0.5, "p99": 0.99}[name]
        density = math.exp(-x * x / 2) / math.sqrt(2 * math.pi)
        # SE of the q-quantile of a normal: sqrt(q (1 - q) / n) / density, in x,
        # times df/dx = 0.05 f0 / (2 sqrt(1 + 0.05 x)); 5 SE
        se = (
            math.sqrt(q * (1 - q) / N_SOBOL)
            / density
            * 0.05
            * f0
            / (2 * math.sqrt(0.88))
        )
        assert fq[name][2] == pytest.approx(f0 * math.sqrt(1 + 0.05 * x), abs=5 * se), (
            name
        )


def test_tolerance_study_with_limits_gives_failure_probabilities(capsys):
    """limits-fail.yaml: mode Z must be >= 2 Hz (never), vacuum pump 1.5 Hz +-10 %."""
    code, out, err = run(
        [
            "study",
            ELI,
            "--tolerance",
            "supports.symmetric.stiffness.z=±10%",
            "--samples",
            N_SOBOL,
            "--seed",
            5,
            "--limits",
            CONFIGS / "limits-fail.yaml",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    p = json.loads(out)["failure_probability"]
    assert p["any"] == 1.0
    assert p["mode: Z"] == 1.0  # f_Z <= 1.68 Hz < 2 Hz in every sample
    # the bounce is within 10 % of 1.5 Hz (f_Z < 1.65) when kz < k0 (1.65 / f0)^2:
    # s < (1.65 / f0)^2 - 1, a fraction (s + 0.1) / 0.2 of U(-0.1, 0.1)
    f0 = f_bounce(ELI_KZ)
    s = (1.65 / f0) ** 2 - 1
    expected = (s + 0.1) / 0.2
    se = math.sqrt(expected * (1 - expected) / N_SOBOL)  # binomial SE; 5 SE
    assert p["avoid: vacuum pump 1.5 Hz, mode 3"] == pytest.approx(expected, abs=5 * se)
    # the sag m g / (4 kz) is 0.088-0.108 m, above 0.03 m in every sample
    assert p["static: max deflection"] == 1.0


# --- 8. paths and bad input through the CLI -------------------------------------------

BAD = [
    (
        [ELI, "--vary", "supports.symetric.stiffness.z=1e9:2e9:3"],
        "error: --vary supports.symetric.stiffness.z: not a number of this platform file that a study can vary (did you mean supports.symmetric.stiffness.z?)",
    ),
    (
        [MACHINE, "--vary", "supports[0].damping.z=1e3:2e3:3"],
        "error: --vary supports[0].damping.z: damping does not move the natural frequencies",
    ),
    (
        [ELI, "--vary", "supports.symmetric.damping.z=1e6:2e6:3"],
        "error: --vary supports.symmetric.damping.z: damping does not move the natural frequencies",
    ),
    (
        [MACHINE, "--vary", "supports[9].stiffness.z=1e6:2e6:3"],
        "error: --vary supports[9].stiffness.z: there are 5 supports (0-based)",
    ),
    (
        [ELI, "--vary", "supports[0].stiffness.z=1e6:2e6:3"],
        "error: --vary supports[0].stiffness.z: not a number of this platform file that a study can vary (did you mean supports.symmetric.stiffness.z?)",
    ),
    (
        [ELI, "--vary", "body.inertia.xx=1:2:3"],
        "error: --vary body.inertia.xx: the file gives radii_of_gyration",
    ),
    (
        [ELI, "--vary", "body.mass=2e7:1e7:3"],
        "error: --vary body.mass=2e7:1e7:3: START must be below STOP (got 2e+07, 1e+07)",
    ),
    (
        [ELI, "--vary", "body.mass=1e7:2e7:1"],
        "error: --vary body.mass=1e7:2e7:1: N must be at least 2 (got 1)",
    ),
    (
        [ELI, "--vary", "body.mass=abc:2e7:3"],
        "error: --vary body.mass=abc:2e7:3: 'abc' is not a finite number",
    ),
    (
        [ELI, "--vary", "body.mass=1e7:2e7:x"],
        "error: --vary body.mass=1e7:2e7:x: N must be a whole number (got 'x')",
    ),
    (
        [ELI, "--vary", "body.mass=1e7:2e7"],
        "error: --vary body.mass=1e7:2e7: write PATH=START:STOP:N",
    ),
    (
        [ELI, "--log", "--vary", "supports.symmetric.h=0:3:3"],
        "error: --vary supports.symmetric.h=0:3:3: --log needs START > 0",
    ),
    (
        [
            ELI,
            *itertools.chain.from_iterable(
                ("--vary", f"supports.symmetric.{x}=1:2:2") for x in "abh"
            ),
            "--vary",
            "body.mass=1e7:2e7:2",
        ],
        "error: at most 3 --vary (a full grid of them)",
    ),
    (
        [
            ELI,
            "--vary",
            "body.mass=1e7:2e7:1000",
            "--vary",
            "supports.symmetric.a=1:2:1000",
            "--vary",
            "supports.symmetric.b=1:2:11",
        ],
        "error: the grid has 11,000,000 cases, more than 10,000,000: give --force to run it",
    ),
    (
        [
            ELI,
            "--vary",
            "body.mass=1e7:2e7:3",
            "--tolerance",
            "supports.symmetric.h=±10%",
        ],
        "error: give --vary PATH=START:STOP:N (a parameter study) or --tolerance PATH=±10% (a tolerance study), not both",
    ),
    (
        [ELI],
        "error: nothing to study: give --vary PATH=START:STOP:N or --tolerance PATH=±10%",
    ),
    (
        [ELI, "--tolerance", "supports.symmetric.h=10%"],
        "error: --tolerance supports.symmetric.h=10%: write PATH=±10% (uniform), PATH=normal:5% (sigma as a fraction) or PATH=normal:SIGMA (SI units)",
    ),
    (
        [ELI, "--tolerance", "supports.symmetric.h=±150%"],
        "error: --tolerance supports.symmetric.h=±150%: ±150% would reach zero or below",
    ),
    (
        [ELI, "--tolerance", "supports.symmetric.h=±0.1"],
        "error: --tolerance supports.symmetric.h=±0.1: a ± tolerance is in percent (±10%)",
    ),
    (
        [ELI, "--vary", "body.mass=1e7:2e7:3", "--vary", "body.mass=1e7:2e7:3"],
        "error: --vary body.mass: sets a number that body.mass sets too",
    ),
    (
        [ELI, "--vary", "supports.symmetric.stiffness.z=-1e9:1e9:3"],
        "error: case 1 (supports.symmetric.stiffness.z = -1e+09) makes no platform: a stiffness must be >= 0",
    ),
    (
        [MACHINE, "--vary", "supports[*].stiffness.z=-1e5:1e5:3"],
        "error: case 1 (supports[*].stiffness.z = -100000) makes no platform: a stiffness must be >= 0",
    ),
]


@pytest.mark.parametrize(
    ("args", "message"), BAD, ids=[str(i) for i in range(len(BAD))]
)
def test_bad_input_is_one_line_and_exit_2(args, message, capsys):
    code, out, err = run(["study", *args], capsys)
    assert code == 2
    assert out == ""
    assert err.startswith(message), err
    assert err.count("\n") == 1  # one line
    assert "Traceback" not in err and "internal error" not in err


@pytest.mark.parametrize(
    ("platform", "spec", "n_cases"),
    [
        (ELI, "supports.symmetric.stiffness.z=-1e9:1e9:3", 3),
        (MACHINE, "supports[*].stiffness.z=-1e5:1e5:3", 3),
    ],
)
def test_invalid_cases_are_skipped_on_request(platform, spec, n_cases, capsys):
    code, out, err = run(
        ["study", platform, "--vary", spec, "--on-invalid", "skip", "--format", "json"],
        capsys,
    )
    assert code == 0, err
    assert "warning: 1 invalid case skipped; the first: case 1" in err
    cases = json.loads(out)["cases"]
    assert len(cases) == n_cases
    assert cases[0]["frequency_hz"] is None
    assert all(len(c["frequency_hz"]) == 6 for c in cases[1:])
    # kz = 0 on the symmetric platform: Z and both rocking modes are free
    # (rocking about a line of the spring plane); the tilted mounts of the
    # machine still hold it up through their own x stiffness
    zeros = sum(f == 0.0 for f in cases[1]["frequency_hz"])
    assert zeros == (3 if platform == ELI else 0)


def test_invalid_case_message_names_the_right_values(capsys):
    args = [
        "study",
        MACHINE,
        "--tolerance",
        "supports[*].stiffness.z=normal:80%",
        "--tolerance",
        "body.mass=±10%",
        "--samples",
        64,
        "--seed",
        1,
    ]
    code, out, err = run([*args, "--format", "csv", "--on-invalid", "skip"], capsys)
    assert code == 0, err
    rows = list(csv.DictReader(io.StringIO(out)))
    first = next(i for i, r in enumerate(rows) if r["f1_hz"] == "")
    mass = float(rows[first]["body.mass"])
    code, out, err = run(args, capsys)
    assert code == 2
    assert f"case {first + 1} (" in err
    assert f"body.mass = {mass:g}" in err, err


def test_force_allows_more_samples(monkeypatch):
    import eli_vib.config.study as config_study

    monkeypatch.setattr(config_study, "MAX_CASES", 100)
    job = build_study(
        str(ELI),
        tolerances=["body.mass=±10%"],
        n_samples=101,
        sampling="random",
        seed=1,
        force=True,
    )
    assert job.values.shape == (101, 1)


def test_samples_above_the_limit_need_force(monkeypatch):
    import eli_vib.config.study as config_study

    monkeypatch.setattr(config_study, "MAX_CASES", 100)
    with pytest.raises(UsageError, match="--samples must be 1 to 100"):
        build_study(
            str(ELI),
            tolerances=["body.mass=±10%"],
            n_samples=101,
            sampling="random",
            seed=1,
        )


# --- 9. JSON and CSV contract -----------------------------------------------------------


def test_grid_json_contract(capsys):
    code, out, err = run(
        [
            "study",
            ELI,
            "--vary",
            "supports.symmetric.stiffness.z=1e9:2e9:3",
            "--vary",
            "supports.symmetric.h=1:3:2",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    data = json.loads(out)
    assert [p["path"] for p in data["parameters"]] == [
        "supports.symmetric.stiffness.z",
        "supports.symmetric.h",
    ]
    assert data["parameters"][0]["values"] == [1e9, 1.5e9, 2e9]
    assert data["parameters"][1]["values"] == [1.0, 3.0]
    cases = data["cases"]
    # the full grid, the first parameter slowest
    assert [tuple(c["values"].values()) for c in cases] == [
        (kz, h) for kz in (1e9, 1.5e9, 2e9) for h in (1.0, 3.0)
    ]
    for c in cases:
        assert set(c) >= {"values", "frequency_hz", "passed", "worst_margin", "failed"}
        f = c["frequency_hz"]
        assert len(f) == 6 and f == sorted(f)
        kz = c["values"]["supports.symmetric.stiffness.z"]
        # closed forms: the bounce follows kz, phi_z neither kz nor h
        assert min(abs(x - f_bounce(kz)) for x in f) < 1e-9 * f_bounce(kz)
        assert min(abs(x - F_PHIZ) for x in f) < 1e-9 * F_PHIZ
        # no limits (the file has none): no verdict
        assert c["passed"] is None and c["worst_margin"] is None and c["failed"] == []


def test_grid_json_with_limits_has_verdicts(capsys):
    code, out, err = run(
        [
            "study",
            ELI,
            "--vary",
            "supports.symmetric.stiffness.z=1e9:2e9:3",
            "--limits",
            CONFIGS / "limits-pass.yaml",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    # three cases: the response and seismic limits are evaluated too
    assert "not evaluated" not in err
    data = json.loads(out)
    assert data["not_evaluated"] == []
    assert "ground: laser_head z (VC-C)" in data["checks"]
    for c in data["cases"]:
        assert isinstance(c["passed"], bool)
        assert isinstance(c["worst_margin"], float)
        assert c["passed"] == (c["failed"] == []) == (c["worst_margin"] >= 0)
        assert set(c["failed"]) <= set(data["checks"])
    # sag m g / (4 kz) = 0.133 m at kz = 1e9 breaks the 0.12 m limit
    assert data["cases"][0]["failed"] == ["static: max deflection"]
    assert data["cases"][0]["worst_margin"] == pytest.approx(
        (0.12 - ELI_M * G / 4e9) / 0.12, rel=1e-9
    )


def test_grid_csv_has_one_row_per_case(capsys):
    code, out, err = run(
        [
            "study",
            MACHINE,
            "--vary",
            "supports[*].stiffness.z=1e6:2e6:4",
            "--vary",
            "body.mass=2000:3000:3",
            "--format",
            "csv",
        ],
        capsys,
    )
    assert code == 0, err
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0] == [
        "supports[*].stiffness.z",
        "body.mass",
        "load_factor",
        "stable",
        *(f"f{j}_hz" for j in range(1, 7)),
    ]
    assert len(rows) == 1 + 12
    inp, base = load(MACHINE)
    params = [
        resolve_path(inp, "supports[*].stiffness.z", "--vary"),
        resolve_path(inp, "body.mass", "--vary"),
    ]
    for row in rows[1:]:
        v = np.array([float(x) for x in row[:2]])
        f_ref = np.sort(analyse(case_system(base, params, v)).modes.frequency_hz)
        full = analyse(case_system(base, params, v))
        # printed with 10 significant digits
        np.testing.assert_allclose([float(x) for x in row[4:10]], f_ref, rtol=1e-9)
        assert full.stability is not None
        assert float(row[2]) == pytest.approx(full.stability.load_factor, rel=1e-9)
        assert row[3] == str(full.stability.stable).lower()


def test_tolerance_json_contract(capsys):
    code, out, err = run(
        [
            "study",
            ELI,
            "--tolerance",
            "supports.symmetric.stiffness.z=±10%",
            "--tolerance",
            "body.mass=normal:2%",
            "--samples",
            256,
            "--seed",
            2,
            "--limits",
            CONFIGS / "limits-pass.yaml",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    data = json.loads(out)
    assert data["samples"] == 256
    assert data["seed"] == 2 and data["sampling"] == "sobol"
    assert data["parameters"] == ["supports.symmetric.stiffness.z", "body.mass"]
    fq = data["frequency_hz"]
    assert set(fq) == {"mean", "std", "p01", "p05", "p50", "p95", "p99"}
    assert all(len(v) == 6 for v in fq.values())
    for j in range(6):
        assert (
            fq["p01"][j] <= fq["p05"][j] <= fq["p50"][j] <= fq["p95"][j] <= fq["p99"][j]
        )
    p = data["failure_probability"]
    assert "any" in p and all(0.0 <= x <= 1.0 for x in p.values())
    assert p["any"] >= max(v for k, v in p.items() if k != "any")
    for k, (lo, hi) in data["failure_probability_ci95"].items():
        assert lo <= p[k] <= hi
    # the CSV of a tolerance study: one row per sample
    code, out, err = run(
        [
            "study",
            ELI,
            "--tolerance",
            "supports.symmetric.stiffness.z=±10%",
            "--samples",
            64,
            "--seed",
            2,
            "--format",
            "csv",
        ],
        capsys,
    )
    assert code == 0, err
    assert len(out.strip().splitlines()) == 1 + 64
