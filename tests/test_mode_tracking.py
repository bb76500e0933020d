"""Studies that follow modes (issue 18 §3): MAC tracking to the base design's modes.

References: the closed-form uncoupled frequencies of each case, the MAC of a
mode with itself, and a degenerate pair whose shapes turn by 45 degrees in
every case (MAC = cos^2 45 = 0.5: always ambiguous).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import eli_vib
from eli_vib.analysis.modal import analyse
from eli_vib.analysis.tracking import THRESHOLD, mac, track, tracked
from eli_vib.config.build import load_design
from eli_vib.physics.rigid_body import matrices

ROOT = Path(__file__).resolve().parent.parent
MACHINE = ROOT / "configs" / "machine-on-mounts.yaml"
M = 1000.0  # the test platforms' mass [kg]
KX = 1.0e5  # their x stiffness per support [N/m]

# Four supports level with the centre of mass (h = 0): X, Y and Z are
# uncoupled from the rotations and from one another, f = sqrt(4 k / m) / 2 pi
# each. The bounce is 2 % above the X sway, so a +-10 % kz tolerance (+-5 % in
# frequency) puts it below X in about a third of the samples: by mode index,
# "mode 1" and "mode 2" are then mixtures of X and Z.
CROSSING = f"""\
name: crossing
body:
  mass: {M}
  radii_of_gyration: {{x: 0.5, y: 0.5, z: 0.5}}
supports:
  symmetric:
    a: 1.0
    b: 1.0
    h: 0.0
    stiffness: {{x: {KX}, y: 3.0e5, z: {1.04 * KX}}}
"""

# One mount at the centre of mass, turned 45 degrees about z, its x and y
# stiffness equal in the file: the X and Y sways are one repeated frequency,
# whose shapes the solver gives along the axes. With kx != ky (every sample
# of a tolerance on each) the horizontal stiffness R diag(kx, ky) R^T has its
# principal axes at 45 degrees whatever kx and ky are, so each case's X and Y
# shapes are (1, +-1)/sqrt(2): MAC 0.5 with the base's, ambiguous in every case.
DEGENERATE = """\
name: degenerate pair
body:
  mass: 1000.0
  radii_of_gyration: {x: 0.5, y: 0.6, z: 0.7}
supports:
  - name: mount
    position: [0.0, 0.0, 0.0]
    orientation: [0, 0, 45]
    stiffness: {x: 1.0e5, y: 1.0e5, z: 4.0e5}
    rotational_stiffness: {x: 2.0e5, y: 3.0e5, z: 5.0e5}
"""


def _hz(k_total: np.ndarray | float) -> np.ndarray:
    return np.sqrt(np.asarray(k_total) / M) / (2 * math.pi)


def _study(tmp_path: Path, text: str, tolerances: list[str], **kw):
    p = tmp_path / "p.yaml"
    p.write_text(text, encoding="utf-8")
    return eli_vib.study(p, tolerances=tolerances, note=[].append, **kw)


def test_crossing_modes_are_followed_per_physical_mode(tmp_path):
    run = _study(
        tmp_path, CROSSING, ["supports.symmetric.stiffness.z=±10%"], samples=4096
    )
    r = run.result
    kz = r.values[:, 0]
    f_z = _hz(4 * kz)  # closed form, case by case
    f_x = _hz(4 * KX)
    crossed = np.mean(f_z < f_x)
    assert 0.1 < crossed < 0.6  # the modes do swap by index
    assert r.mode_labels[:2] == ("X", "Z")
    assert r.tracked_hz is not None
    # the eigen-solution against the closed form: round-off only
    assert r.tracked_hz[:, 1] == pytest.approx(f_z, rel=1e-9)
    assert r.tracked_hz[:, 0] == pytest.approx(np.full_like(f_z, f_x), rel=1e-9)
    doc = json.loads(run.to_json())
    modes = {m["label"]: m for m in doc["modes"]}
    assert [m["label"] for m in doc["modes"]] == list(r.mode_labels)
    z = modes["Z"]
    assert z["mean"] == pytest.approx(f_z.mean(), rel=1e-9)
    assert z["std"] == pytest.approx(f_z.std(ddof=1), rel=1e-6)
    for q in (1, 5, 50, 95, 99):
        assert z[f"p{q:02d}"] == pytest.approx(np.percentile(f_z, q), rel=1e-9)
    assert modes["X"]["std"] == pytest.approx(0.0, abs=1e-9 * f_x)
    # every mode's statistics are those of its tracked column (those that
    # never cross reuse the by-index figures: the same numbers)
    for j, m in enumerate(doc["modes"]):
        col = r.tracked_hz[:, j]
        assert m["mean"] == pytest.approx(col.mean(), rel=1e-12)
        assert m["p95"] == pytest.approx(np.percentile(col, 95), rel=1e-12)
    # uncoupled shapes: MAC 1 or 0, never ambiguous
    assert all(m["ambiguous_fraction"] == 0.0 for m in doc["modes"])
    assert doc["tracking"]["ambiguous_below"] == THRESHOLD
    # by index, "mode 2" is the larger of X and Z: not the bounce's statistics
    by_index = np.maximum(f_z, f_x)
    assert doc["frequency_hz"]["mean"][1] == pytest.approx(by_index.mean(), rel=1e-9)
    assert abs(by_index.mean() - f_z.mean()) > 0.1 * f_z.std()
    # the per-index view as an option: the same per-index numbers, no modes
    flat = _study(
        tmp_path,
        CROSSING,
        ["supports.symmetric.stiffness.z=±10%"],
        samples=4096,
        by_index=True,
    )
    flat_doc = json.loads(flat.to_json())
    assert flat_doc["modes"] == [] and flat_doc["tracking"] is None
    assert flat_doc["frequency_hz"]["mean"] == pytest.approx(
        doc["frequency_hz"]["mean"], rel=1e-12
    )
    assert "ambiguous" not in flat.to_table(color=False)
    assert "ambiguous" in run.to_table(color=False)


def test_a_mode_with_itself_has_mac_1_and_with_the_others_0():
    design = load_design(str(MACHINE))
    modes = analyse(design.system).modes
    phi = np.asarray(modes.shapes)
    mm = matrices(design.system)[0]
    m = mac(phi, phi[None], mm[None])[0]
    # mass-normalised shapes are M-orthonormal: the identity to round-off
    assert m == pytest.approx(np.eye(6), abs=1e-12)
    # the MAC does not depend on a shape's scale or sign
    m2 = mac(phi, -3.0 * phi[None], mm[None])[0]
    assert m2 == pytest.approx(np.eye(6), abs=1e-12)
    order, best, ambiguous = track(m[None])
    assert order[0].tolist() == list(range(6))
    assert best[0] == pytest.approx(np.ones(6), abs=1e-12) and not ambiguous.any()


def test_tracking_undoes_a_permutation_of_the_shapes():
    # The same shapes in another order, frequencies permuted alike: tracking
    # gives back the base order.
    design = load_design(str(MACHINE))
    modes = analyse(design.system).modes
    phi = np.asarray(modes.shapes)
    mm = matrices(design.system)[0]
    perm = np.array([2, 0, 1, 5, 3, 4])
    f = np.asarray(modes.omega) / (2 * math.pi)
    order, _, ambiguous = track(mac(phi, phi[None, :, perm], mm[None]))
    assert tracked(f[perm][None], order)[0] == pytest.approx(f, rel=1e-15)
    assert not ambiguous.any()


def test_a_degenerate_pair_is_ambiguous_in_every_case(tmp_path):
    run = _study(
        tmp_path,
        DEGENERATE,
        ["supports[0].stiffness.x=±10%", "supports[0].stiffness.y=±10%"],
        samples=256,
    )
    r = run.result
    assert r.mode_labels[:2] == ("X", "Y")
    fractions = {m.label: m.ambiguous_fraction for m in run.summary.modes}
    assert fractions["X"] == 1.0 and fractions["Y"] == 1.0
    assert all(v == 0.0 for k, v in fractions.items() if k not in ("X", "Y"))
    # the pair's frequencies are those of the principal stiffnesses kx, ky:
    # the tracked pair holds the two values (in either order)
    kx, ky = r.values[:, 0], r.values[:, 1]
    assert r.tracked_hz is not None
    pair = np.sort(r.tracked_hz[:, :2], axis=1)
    want = np.sort(np.stack([_hz(kx), _hz(ky)], axis=1), axis=1)
    assert pair == pytest.approx(want, rel=1e-9)


def test_the_mac_of_the_turned_pair_is_one_half():
    # The degenerate pair's MAC by hand: base shapes along x and y, a case's
    # at 45 degrees: cos^2(45) = 0.5 for each pairing.
    base = np.eye(6)
    turned = np.eye(6)
    c = 1 / math.sqrt(2)
    turned[:2, :2] = [[c, c], [c, -c]]
    m = mac(base, turned[None], np.eye(6)[None])[0]
    assert m[:2, :2] == pytest.approx(np.full((2, 2), 0.5), abs=1e-15)
    _, best, ambiguous = track(m[None])
    assert best[0, :2] == pytest.approx([0.5, 0.5]) and ambiguous[0, :2].all()


def test_the_symmetric_closed_forms_track_as_the_eigen_solution():
    # The symmetric layout is tracked from its closed forms (no shapes solved);
    # with the shapes solved (needs_shapes) the general MAC route runs: the
    # same pairing, frequencies and ambiguity, case by case. A wide tolerance
    # on the CM height, spacing, stiffness and mass turns the coupled pairs'
    # shapes, so some pairings are ambiguous.
    from eli_vib.analysis.study import evaluate
    from eli_vib.analysis.tracking import Tracker
    from eli_vib.config.build import read_platform
    from eli_vib.config.study import (
        parse_tolerance,
        resolve_path,
        samples,
        screen,
        study_base,
    )

    inp = read_platform(str(ROOT / "configs" / "eli-np-platform.yaml"), full=True)
    base = study_base(inp)
    specs = [
        parse_tolerance(t)
        for t in (
            "supports.symmetric.h=±60%",
            "supports.symmetric.a=±30%",
            "supports.symmetric.stiffness.x=±40%",
            "supports.symmetric.stiffness.y=±40%",
            "supports.symmetric.stiffness.z=±30%",
            "body.mass=±10%",
        )
    ]
    params = [resolve_path(inp, t.path, "--tolerance", each=True) for t in specs]
    values = samples(params, specs, 2048, "sobol", 3)
    modes = analyse(base.system).modes
    tr = Tracker(np.asarray(modes.shapes), tuple(modes.labels))
    closed = evaluate(base, params, values, screen=screen, track=tr)
    solved = evaluate(base, params, values, screen=screen, track=tr, needs_shapes=True)
    assert closed.tracked_hz is not None and solved.tracked_hz is not None
    ok = closed.valid
    assert ok.mean() > 0.9 and (solved.valid == ok).all()
    # the closed forms against the eigen-solution: round-off (1e-9 relative)
    assert closed.tracked_hz[ok] == pytest.approx(solved.tracked_hz[ok], rel=1e-9)
    assert closed.ambiguous is not None and solved.ambiguous is not None
    same = closed.ambiguous[ok] == solved.ambiguous[ok]
    assert same.mean() > 0.999  # a MAC within round-off of 0.9 may differ
    assert 0 < closed.ambiguous[ok].mean() < 0.5  # the tolerance turns shapes


def test_a_common_tolerance_correlates_the_mounts():
    # ±10 % each, plus a common ±5 % per sample: dev_i = e_i + c, e_i and c
    # independent uniform, Var(e) = 0.1^2/3, Var(c) = 0.05^2/3, so two mounts
    # correlate by Var(c) / (Var(e) + Var(c)) = 0.0025 / 0.0125 = 0.2; each
    # deviation stays within ±15 %. 16,384 scrambled Sobol' samples: the
    # sample correlation's standard error is about 1/sqrt(n) = 0.008, so 0.03.
    from eli_vib.config.study import build_study

    job = build_study(
        str(MACHINE),
        tolerances=["supports[*].stiffness.z=±10%,common:5%"],
        n_samples=16384,
        seed=2,
    )
    base = np.array(job.params[0].base)
    dev = job.values / base[None, :] - 1.0
    assert np.abs(dev).max() <= 0.15 + 1e-12
    corr = np.corrcoef(dev.T)
    off = corr[~np.eye(len(base), dtype=bool)]
    assert off == pytest.approx(np.full_like(off, 0.2), abs=0.03)
    # without the common part the mounts are independent
    plain = build_study(
        str(MACHINE), tolerances=["supports[*].stiffness.z=±10%"], n_samples=16384
    )
    free = np.corrcoef((plain.values / base[None, :] - 1.0).T)
    assert np.abs(free[~np.eye(len(base), dtype=bool)]).max() < 0.03


@pytest.mark.parametrize(
    ("tolerance", "message"),
    [
        ("supports[*].stiffness.z=±10%,common:95%", "would reach zero"),
        ("supports[*].stiffness.z=normal:5%,common:2e4", "in the units"),
        ("supports[*].stiffness.z=±10%,shared:5%", "common:5%"),
        ("body.mass=±10%,common:5%", "names one number"),
    ],
)
def test_a_bad_common_tolerance_is_one_line(tolerance, message):
    from eli_vib.config.study import build_study
    from eli_vib.errors import UsageError

    with pytest.raises(UsageError) as err:
        build_study(str(MACHINE), tolerances=[tolerance], n_samples=8)
    assert message in str(err.value) and "\n" not in str(err.value)
