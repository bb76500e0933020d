"""The weight's load stiffness in the batched kernels, studies and tune.

References: the single-design path (``analysis.modal.analyse``: the lead's
statics, ``physics.gravity`` load stiffness and load factor), the closed
form ``4 kz min(a, b)^2 / (W h)`` of the symmetric layout, and counts made
by hand from the sampled values.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest
from conftest import make_system
from conftest import run_cli as run

from eli_vib import STANDARD_GRAVITY
from eli_vib.analysis.modal import analyse
from eli_vib.analysis.study import case_system, evaluate
from eli_vib.checks import Limits
from eli_vib.checks.batch import make_verdicts
from eli_vib.config.build import read_platform
from eli_vib.config.study import resolve_path, study_base
from eli_vib.physics.batch import (
    stacked_load,
    stacked_modes,
    stacked_system,
    symmetric_frequencies,
    symmetric_load_factor,
)
from eli_vib.physics.rigid_body import rotation_matrix

G = STANDARD_GRAVITY
# the narrow table: 1,200 kg, supports at (+-0.9, +-0.3, -1.0)
M, A, B, H = 1200.0, 0.9, 0.3, 1.0
JX, JY, JZ = 150.0, 400.0, 500.0
KX = KY = 2e4
KZ_CRIT = M * G * H / (4 * B * B)  # 4 kz b^2 = W h


def table_yaml(kz: float, gravity: bool = True) -> str:
    return f"""\
name: tall table
{"" if gravity else "gravity_stiffness: false"}
body:
  mass: {M}
  radii_of_gyration: {{x: {math.sqrt(JX / M)}, y: {math.sqrt(JY / M)}, z: {math.sqrt(JZ / M)}}}
supports:
  symmetric:
    a: {A}
    b: {B}
    h: {H}
    stiffness: {{x: {KX}, y: {KY}, z: {kz}}}
"""


def stack_of(kz: np.ndarray, a: float = A, b: float = B):
    n = len(kz)
    pos = np.array([[sx * a, sy * b, -H] for sx in (1, -1) for sy in (1, -1)])
    k = np.zeros((n, 4, 3))
    k[:, :, 0], k[:, :, 1], k[:, :, 2] = KX, KY, kz[:, None]
    return stacked_system(
        np.full(n, M),
        np.broadcast_to(np.diag([JX, JY, JZ]), (n, 3, 3)),
        np.broadcast_to(pos, (n, 4, 3)),
        np.eye(3),
        k,
    )


@pytest.mark.parametrize("side", [1.0 - 1e-9, 1.0 + 1e-9])
def test_stability_boundary_to_1e_9_in_both_kernels(side: float) -> None:
    kz = np.array([side * KZ_CRIT])
    # the closed-form route: the load factor and the roll frequency
    lf = symmetric_load_factor(M, A, B, H, kz)
    assert lf[0] == pytest.approx(side, rel=1e-14)
    f = symmetric_frequencies(M, JX, JY, JZ, A, B, H, KX, KY, kz)
    assert (f[0, 0] > 0) == (side > 1)  # the roll is the lowest mode
    assert np.all(f[0, 1:] > 0)
    # the stacked route: statics, K_g and the 3x3 pencil
    stack = stack_of(kz)
    load = stacked_load(np.array([M]), stack)
    assert load.load_factor[0] == pytest.approx(side, rel=1e-12)
    assert bool(load.unstable[0]) == (side < 1)
    fs, _ = stacked_modes(stack.mass_matrix, stack.stiffness + load.k_gravity)
    assert (fs[0, 0] > 0) == (side > 1)
    # both routes agree on the other five (a well conditioned 6x6)
    np.testing.assert_allclose(fs[0, 1:], f[0, 1:], rtol=1e-10)
    # and the single-design path says the same
    s = make_system(
        M,
        np.diag([JX, JY, JZ]),
        stack.positions[0],
        [KX, KY, float(kz[0])],
        gravity=True,
    )
    st = analyse(s).stability
    assert st is not None and st.stable == (side > 1)


def general_stack(n=30, seed=3, free=False):
    rng = np.random.default_rng(seed)
    mass = 10 ** rng.uniform(2, 4, n)
    length = 10 ** rng.uniform(-0.5, 0.5, n)
    inertia = np.zeros((n, 3, 3))
    for i in range(n):
        inertia[i] = np.diag(mass[i] * length[i] ** 2 * rng.uniform(0.1, 0.4, 3))
    pos = length[:, None, None] * rng.uniform(-1, 1, (n, 5, 3))
    pos[:, :, 2] = -length[:, None] * rng.uniform(0.1, 1.5, (n, 5))
    rot = rotation_matrix(rng.uniform(-30, 30, (n, 5, 3)))
    kz = mass * (2 * np.pi * rng.uniform(1, 10, n)) ** 2 / 5
    k = kz[:, None, None] * rng.uniform(0.05, 1.5, (n, 5, 3))
    if free:  # no horizontal stiffness at all in every other design
        k[::2, :, :2] = 0.0
        rot = np.broadcast_to(np.eye(3), (n, 5, 3, 3)).copy()
    return mass, inertia, pos, rot, k


@pytest.mark.parametrize("free", [False, True])
def test_stacked_load_equals_the_single_design_path(free: bool) -> None:
    mass, inertia, pos, rot, k = general_stack(free=free)
    stack = stacked_system(mass, inertia, pos, rot, k)
    load = stacked_load(mass, stack)
    fs, _ = stacked_modes(stack.mass_matrix, stack.stiffness + load.k_gravity)
    kinds = set()
    for i in range(len(mass)):
        s = make_system(mass[i], inertia[i], pos[i], k[i], gravity=True)
        s = replace(s, rotations=rot[i])
        r = analyse(s)
        assert r.reactions is not None and r.gravity_matrix is not None
        assert r.stability is not None
        scale = np.abs(r.reactions).max()
        # the same statics by another factorisation: round-off of the largest
        np.testing.assert_allclose(load.reactions[i], r.reactions, atol=1e-9 * scale)
        np.testing.assert_allclose(
            load.k_gravity[i],
            r.gravity_matrix,
            atol=1e-9 * np.abs(r.gravity_matrix).max(),
        )
        ref = r.stability.load_factor
        if math.isinf(ref):
            assert math.isinf(load.load_factor[i])
        else:
            # two routes to the same pencil: ~1e-13, 1e-9 keeps a margin
            assert load.load_factor[i] == pytest.approx(ref, rel=1e-9), i
        assert bool(load.unstable[i]) == (not r.stability.stable)
        kinds.add(bool(load.unstable[i]))
        f_ref = np.sort(r.modes.frequency_hz)
        np.testing.assert_allclose(fs[i], f_ref, rtol=1e-9, atol=1e-7 * f_ref.max())
    assert kinds == {True, False}  # stable and unstable designs both


def test_a_singular_design_in_the_stack_takes_the_eigen_route() -> None:
    mass, inertia, pos, rot, k = general_stack(6, seed=8)
    k[2, :, 2] = 0.0  # no vertical stiffness, upright axes: no equilibrium
    rot[2] = np.eye(3)
    stack = stacked_system(mass, inertia, pos, rot, k)
    load = stacked_load(mass, stack)
    assert not load.equilibrium[2] and np.isnan(load.load_factor[2])
    assert np.all(load.k_gravity[2] == 0.0)
    others = [0, 1, 3, 4, 5]
    assert load.equilibrium[others].all()
    alone = stacked_load(
        mass[others], stacked_system(*(x[others] for x in (mass, inertia, pos, rot, k)))
    )
    np.testing.assert_allclose(load.load_factor[others], alone.load_factor, rtol=1e-12)


def test_tolerance_study_probability_of_instability(tmp_path, capsys) -> None:
    # kz +-20 % around 1.02 x the critical one: some samples tip over
    path = tmp_path / "table.yaml"
    path.write_text(table_yaml(1.02 * KZ_CRIT))
    code, out, err = run(
        [
            "study",
            path,
            "--tolerance",
            "supports.symmetric.stiffness.z=±20%",
            "--tolerance",
            "body.mass=±3%",
            "--samples",
            "4096",
            "--seed",
            "5",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    doc = json.loads(out)
    # the samples themselves, drawn again with the same seed
    inp = read_platform(str(path))
    from eli_vib.config.study import parse_tolerance, samples

    tols = [
        parse_tolerance("supports.symmetric.stiffness.z=±20%"),
        parse_tolerance("body.mass=±3%"),
    ]
    params = [resolve_path(inp, t.path, "--tolerance", each=True) for t in tols]
    v = samples(params, tols, 4096, "sobol", 5)
    kz, m = v[:, 0], v[:, 1]
    # by hand: the roll tips where 4 kz b^2 <= W h (b < a governs)
    by_hand = int(np.sum(4 * kz * B * B <= m * G * H))
    assert 0 < by_hand < 4096
    st = doc["stability"]
    assert st["unstable"] == by_hand
    assert st["probability"] == pytest.approx(by_hand / 4096, rel=1e-12)
    lo, hi = st["ci95"]
    assert lo < by_hand / 4096 < hi
    # the table says it too
    code, out, _ = run(
        [
            "study",
            path,
            "--tolerance",
            "supports.symmetric.stiffness.z=±20%",
            "--tolerance",
            "body.mass=±3%",
            "--samples",
            "4096",
            "--seed",
            "5",
            "--format",
            "table",
        ],
        capsys,
    )
    assert code == 0
    assert "probability of instability" in out and f"{by_hand:,} of 4,096" in out


def test_every_unstable_sample_fails_the_built_in_check(tmp_path) -> None:
    inp_path = tmp_path / "table.yaml"
    inp_path.write_text(table_yaml(1.02 * KZ_CRIT))
    inp = read_platform(str(inp_path), full=True)
    base = study_base(inp)
    p = resolve_path(inp, "supports.symmetric.stiffness.z", "--vary")
    values = np.linspace(0.8, 1.2, 41)[:, None] * KZ_CRIT
    limits = Limits(stability_min_load_factor=1.0)  # instability alone fails
    res = evaluate(
        base, [p], values, verdicts=make_verdicts(limits, base.system.support_names)
    )
    tips = values[:, 0] <= KZ_CRIT
    assert res.check_names == ["stability: load factor"]
    assert res.case_passed is not None and res.passed is not None
    np.testing.assert_array_equal(res.unstable, tips)
    np.testing.assert_array_equal(res.case_passed, ~tips)
    # the margin is the load factor over the least one, minus 1
    assert res.margin is not None
    np.testing.assert_allclose(res.margin[:, 0], values[:, 0] / KZ_CRIT - 1, rtol=1e-12)
    # and each case as check sees it
    for row, ok in zip(values, res.case_passed, strict=True):
        st = analyse(case_system(base, [p], row)).stability
        assert st is not None and st.stable == ok


def test_grid_marks_unstable_cells(tmp_path, capsys) -> None:
    path = tmp_path / "table.yaml"
    path.write_text(table_yaml(KZ_CRIT))
    code, out, err = run(
        [
            "study",
            path,
            "--vary",
            f"supports.symmetric.stiffness.z={0.5 * KZ_CRIT}:{1.5 * KZ_CRIT}:5",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 0, err
    doc = json.loads(out)
    kz = np.linspace(0.5, 1.5, 5)
    assert doc["unstable"] == 3  # 0.5, 0.75 and exactly 1: tips at load factor 1
    for case, x in zip(doc["cases"], kz, strict=True):
        assert case["load_factor"] == pytest.approx(x, rel=1e-12)
        assert case["stable"] == (x > 1)
    code, out, _ = run(
        [
            "study",
            path,
            "--vary",
            f"supports.symmetric.stiffness.z={0.5 * KZ_CRIT}:{1.5 * KZ_CRIT}:5",
            "--format",
            "table",
        ],
        capsys,
    )
    assert "3 unstable" in out and "0.5 unstable" in out


def test_gravity_stiffness_false_keeps_the_paper_frequencies(tmp_path) -> None:
    path = tmp_path / "table.yaml"
    path.write_text(table_yaml(0.8 * KZ_CRIT, gravity=False))
    inp = read_platform(str(path), full=True)
    base = study_base(inp)
    p = resolve_path(inp, "supports.symmetric.stiffness.z", "--vary")
    res = evaluate(base, [p], np.array([[0.8 * KZ_CRIT]]))
    paper = symmetric_frequencies(
        M, JX, JY, JZ, A, B, H, KX, KY, 0.8 * KZ_CRIT, gravity=False
    )
    np.testing.assert_allclose(res.frequency_hz[0], paper, rtol=1e-14)
    # the load factor is still computed (the platform would tip)
    assert res.load_factor is not None and res.load_factor[0] == pytest.approx(0.8)
    assert res.unstable[0]


def test_tune_never_returns_an_unstable_design(tmp_path, capsys) -> None:
    # a roll below 0.3 Hz wanted, which only a kz past the tipping point
    # gives: the best worst margin would be unstable, tune must not take it
    path = tmp_path / "table.yaml"
    path.write_text(table_yaml(2 * KZ_CRIT) + "limits:\n  frequency_hz: {max: 0.3}\n")
    code, out, _ = run(
        [
            "tune",
            path,
            "--free",
            f"supports.symmetric.stiffness.z={0.3 * KZ_CRIT}:{3 * KZ_CRIT}",
            "--format",
            "json",
        ],
        capsys,
    )
    assert code == 1  # no values meet every check
    doc = json.loads(out)
    kz = doc["free"][0]["after"]
    assert 4 * kz * B * B / (M * G * H) > 1.0  # stands: load factor above 1
    names = {c["name"]: c for c in doc["checks"]}
    after = names["stability: load factor"]["after"]
    assert after["value"] == pytest.approx(4 * kz * B * B / (M * G * H), rel=1e-9)


def test_study_of_air_springs_and_tables_goes_design_by_design(capsys) -> None:
    # the batched kernel has neither: each case by the full analysis, up to
    # 1,000 cases; beyond, one line that says why
    for config in ("configs/optical-table-air.yaml", "configs/machine-on-rubber.yaml"):
        code, out, err = run(
            ["study", config, "--vary", "body.mass=800:1200:3", "--format", "json"],
            capsys,
        )
        assert code == 0, err
        doc = json.loads(out)
        assert len(doc["cases"]) == 3
        code, _, err = run(
            ["study", config, "--vary", "body.mass=800:1200:1001"], capsys
        )
        assert code == 2, err
        assert "1,001 cases, more than the 1,000" in err
        assert len(err.strip().splitlines()) == 1


def test_support_load_limits_are_checked_case_by_case_or_listed(tmp_path, capsys):
    lim = tmp_path / "lim.yaml"
    lim.write_text("limits:\n  support_load: [{min: 0}]\n")
    base = ["study", "configs/machine-on-mounts.yaml", "--limits", lim]
    code, out, err = run(
        [*base, "--vary", "supports[*].stiffness.z=5e5:2e6:4", "--format", "json"],
        capsys,
    )
    assert code == 0, err
    doc = json.loads(out)
    assert any(name.startswith("support_load") for name in doc["checks"])
    assert doc["not_evaluated"] == []
    # past the case-by-case limit: said, not passed silently
    code, out, err = run(
        [*base, "--vary", "supports[*].stiffness.z=5e5:2e6:1001", "--format", "json"],
        capsys,
    )
    assert code == 0, err
    assert json.loads(out)["not_evaluated"] == ["support_load"]
    assert "not evaluated" in err and "support_load" in err


def test_numeric_sensitivities_equal_the_analytic_ones() -> None:
    # the route taken for air springs and stiffness tables, on a platform
    # both routes take: central differences of the whole analysis (step 1e-5:
    # truncation ~1e-10, round-off ~1e-11) against the analytic one
    from eli_vib.analysis.sensitivity import numeric, sensitivity
    from eli_vib.config.study import sensitivity_parameters

    inp = read_platform("configs/machine-on-mounts.yaml")
    base = study_base(inp)
    modal = analyse(base.system)
    params = sensitivity_parameters(inp)
    sens = sensitivity(modal, params, base.radii)
    for n, p in enumerate(params):
        got = numeric(modal, p, base.radii)
        scale = max(np.max(np.abs(sens.dfrequency_dp[n])), 1e-300)
        np.testing.assert_allclose(
            got, sens.dfrequency_dp[n], atol=1e-5 * scale, err_msg=p.path
        )


def test_sensitivity_of_air_springs_and_tables_runs(capsys) -> None:
    for config in ("configs/optical-table-air.yaml", "configs/machine-on-rubber.yaml"):
        code, out, err = run(
            ["modal", config, "--sensitivity", "--format", "json"], capsys
        )
        assert code == 0, err
        rows = json.loads(out)["sensitivity"]
        assert rows and all(len(r["dfrequency_dp"]) == 6 for r in rows)
        if "air" in config:
            assert any(r["parameter"].endswith(".air.volume") for r in rows)
            assert not any(r["parameter"].endswith("].stiffness.z") for r in rows)


def test_supports_above_the_cm_never_tip_in_the_kernels() -> None:
    # load points a height H above the CM, each carrying W/4 up on the body
    # (a body hung from its supports): the weight stiffens the rocking by
    # +W H, so the load factor is inf in both routes
    kz = np.array([0.2 * KZ_CRIT])  # far below the standing table's limit
    assert np.isinf(symmetric_load_factor(M, A, B, -H, kz)[0])
    pos = np.array([[sx * A, sy * B, H] for sx in (1, -1) for sy in (1, -1)])
    k = np.tile([KX, KY, float(kz[0])], (1, 4, 1))
    stack = stacked_system(
        np.array([M]), np.diag([JX, JY, JZ])[None], pos[None], np.eye(3), k
    )
    load = stacked_load(np.array([M]), stack)
    assert np.isinf(load.load_factor[0]) and not load.unstable[0]
    # +W H on phi_x and phi_y (the hand term with h = -H)
    np.testing.assert_allclose(np.diag(load.k_gravity[0])[3:5], M * G * H, rtol=1e-12)
    f = symmetric_frequencies(M, JX, JY, JZ, A, B, -H, KX, KY, kz)
    fs, _ = stacked_modes(stack.mass_matrix, stack.stiffness + load.k_gravity)
    np.testing.assert_allclose(fs[0], f[0], rtol=1e-10)
