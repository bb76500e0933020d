"""``tune`` a user can trust (issue 18 §4).

Never worse than its input, a value at a bound warned, constraints between
free numbers held, factors that keep the mounts' differences.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import eli_vib
from eli_vib.errors import UsageError

ROOT = Path(__file__).resolve().parent.parent
ELI = ROOT / "configs" / "eli-np-platform.yaml"
MACHINE = str(ROOT / "configs" / "machine-on-mounts.yaml")
MACHINE_LIMITS = str(ROOT / "configs" / "limits-machine.yaml")
M = 5.41e7  # the ELI example's mass [kg]
KZ = 1.37e9  # its symmetric z stiffness [N/m]


def _file(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _quiet(seen: list[str] | None = None):
    return (seen if seen is not None else []).append


def _bounce_hz(kz: float) -> float:
    """The ELI example's bounce mode: four springs kz on the mass (uncoupled)."""
    return math.sqrt(4 * kz / M) / (2 * math.pi)


def test_the_input_is_kept_when_nothing_inside_the_bounds_does_better(tmp_path):
    # Every mode must be above 30 Hz: impossible (the modes are near 1-2 Hz).
    # The worst margin is that of the lowest mode, (f1 - 30)/30. Softening the
    # springs lowers every eigenvalue (Rayleigh: K decreases, M fixed), so every
    # kz in [0.5, 0.9] x the file's is worse than the file's own: the search's
    # best is worse than the input and the input must be the result.
    lim = _file(tmp_path, "l.yaml", "limits:\n  frequency_hz: {min: 30.0}\n")
    free = f"supports.symmetric.stiffness.z={0.5 * KZ:g}:{0.9 * KZ:g}"
    run = eli_vib.tune(ELI, limits=lim, free=[free], note=_quiet())
    doc = run.payload
    assert doc["best_found"]["worst_margin"] < doc["worst_margin_before"]
    assert run.kept and doc["result"] == "input kept" and doc["improved"] is False
    # the result is the input: its margin, its value, its file unchanged
    assert doc["worst_margin_after"] == doc["worst_margin_before"]
    assert run.chosen == [KZ] and doc["free"][0]["after"] == KZ
    assert run.rewritten() == ELI.read_text(encoding="utf-8")
    # it fails (exit 1 in the CLI), says so and shows the best found
    assert not run.passed
    assert "the input design is kept" in run.verdict
    table = run.to_table(color=False)
    assert "input design is kept" in table and "the best found" in table
    lo, hi = 0.5 * KZ, 0.9 * KZ
    best = doc["best_found"]["values"][0]
    assert lo <= best <= hi


def test_a_tuned_design_is_taken_only_when_better_than_the_input(tmp_path):
    # The bounce band [1.4, 2.0] Hz from a file whose bounce (kz = 3e9, 2.37 Hz)
    # fails it: the optimum kz* = m (2 pi f*)^2 / 4, f* = 2AB/(A+B) (the margins
    # (f-A)/A and (B-f)/B equal) is inside the bounds: tuned, better, no warning.
    a, b = 1.4, 2.0
    platform = _file(
        tmp_path, "p.yaml", ELI.read_text().replace("z: 1.37e9", "z: 3.0e9")
    )
    lim = _file(
        tmp_path,
        "l.yaml",
        f"limits:\n  modes:\n    - {{label: Z, min: {a}, max: {b}}}\n",
    )
    seen: list[str] = []
    run = eli_vib.tune(
        platform,
        limits=lim,
        free=["supports.symmetric.stiffness.z=5e8:3e9"],
        note=seen.append,
    )
    f_star = 2 * a * b / (a + b)
    kz_star = M * (2 * math.pi * f_star) ** 2 / 4
    assert not run.kept and run.passed
    # differential evolution to 1e-8 of the objective, the value to 6 digits
    assert run.chosen[0] == pytest.approx(kz_star, rel=1e-5)
    assert run.payload["worst_margin_after"] > run.payload["worst_margin_before"]
    assert not [line for line in seen if "bound" in line]
    assert run.payload["warnings"] == []


@pytest.mark.parametrize(
    ("bounds", "side", "edge"),
    [((5e8, 1.2e9), "upper", 1.2e9), ((1.8e9, 2.9e9), "lower", 1.8e9)],
)
def test_a_value_at_a_bound_is_warned(tmp_path, bounds, side, edge):
    # The same band; kz* = 1.449e9 (above) lies outside the bounds, so the best
    # inside is the bound nearest to it (the margin is unimodal in kz). The file's
    # kz = 3e9 (2.37 Hz) fails the band, so any value inside does better.
    a, b = 1.4, 2.0
    kz_star = M * (2 * math.pi * 2 * a * b / (a + b)) ** 2 / 4
    assert not bounds[0] < kz_star < bounds[1]
    platform = _file(
        tmp_path, "p.yaml", ELI.read_text().replace("z: 1.37e9", "z: 3.0e9")
    )
    lim = _file(
        tmp_path,
        "l.yaml",
        f"limits:\n  modes:\n    - {{label: Z, min: {a}, max: {b}}}\n",
    )
    seen: list[str] = []
    lo, hi = bounds
    free = f"supports.symmetric.stiffness.z={lo:g}:{hi:g}"
    run = eli_vib.tune(platform, limits=lim, free=[free], note=seen.append)
    assert not run.kept
    # on or within 1e-3 of the span of the bound
    assert abs(run.chosen[0] - edge) <= 1e-3 * (hi - lo)
    warned = [line for line in seen if "bound" in line]
    assert len(warned) == 1, seen
    assert f"at the {side} bound" in warned[0] and "widen it" in warned[0]
    assert "supports.symmetric.stiffness.z" in warned[0]
    assert run.payload["warnings"] == warned


def test_a_constraint_between_free_numbers_holds_in_the_result():
    # Free kx and ky of every mount: unconstrained the best has ky > kx (which
    # no real mount has). With ky <= kx the result keeps it on every mount, and
    # its margin is that of the best of a 61 x 61 grid study on ky <= kx (an
    # independent search: the constrained optimum lies on ky = kx there).
    free = ["supports[*].stiffness.x=1e5:6e5", "supports[*].stiffness.y=1e5:6e5"]
    rule = "supports[*].stiffness.y<=supports[*].stiffness.x"
    loose = eli_vib.tune(MACHINE, limits=MACHINE_LIMITS, free=free, note=_quiet())
    kx, ky = loose.chosen
    assert ky > kx  # the constraint binds
    run = eli_vib.tune(
        MACHINE, limits=MACHINE_LIMITS, free=free, constraints=[rule], note=_quiet()
    )
    kx, ky = run.chosen
    assert ky <= kx
    assert run.payload["constraints"] == [rule]
    grid = eli_vib.study(
        MACHINE,
        limits=MACHINE_LIMITS,
        vary=[
            "supports[*].stiffness.x=1e5:6e5:61",
            "supports[*].stiffness.y=1e5:6e5:61",
        ],
        note=_quiet(),
    )
    v, w = grid.result.values, grid.result.worst_margin
    assert w is not None
    best = np.max(np.where(v[:, 1] <= v[:, 0], w, -np.inf))
    # the grid's step (1e4 N/m) moves the margin by ~1e-4 near the optimum; the
    # tuned one is at least as good as the grid's and not much better
    assert run.payload["worst_margin_after"] >= best - 1e-6
    assert run.payload["worst_margin_after"] <= best + 2e-3
    assert run.payload["worst_margin_after"] < loose.payload["worst_margin_after"]


def test_factors_keep_the_mounts_differences_and_a_ratio_constraint_holds():
    # A factor on each of x, y, z of every mount: the mounts' ratios to one
    # another are those of the file, and x/z and y/x as constrained per mount.
    free = [
        "supports[*].stiffness.z*=0.5:2",
        "supports[*].stiffness.x*=0.3:2",
        "supports[*].stiffness.y*=0.3:2",
    ]
    rules = [
        "supports[*].stiffness.y<=supports[*].stiffness.x",
        "stiffness.x/stiffness.z in 0.3:1",
    ]
    seen: list[str] = []
    run = eli_vib.tune(
        MACHINE, limits=MACHINE_LIMITS, free=free, constraints=rules, note=seen.append
    )
    # the file's x/z is 0.25 on every mount: the input breaks the ratio (noted)
    assert any("breaks --constraint stiffness.x/stiffness.z" in s for s in seen)
    rows = {r["path"]: r for r in run.payload["free"]}
    for path in ("supports[*].stiffness.z*", "supports[*].stiffness.x*"):
        r = rows[path]
        assert r["relative"] is True and r["before"] == 1.0
        ratio = np.array(r["values_after"]) / np.array(r["values_before"])
        # each support's number is the factor times its own, to 12 digits
        assert ratio == pytest.approx(r["after"], rel=1e-11)
    x = np.array(rows["supports[*].stiffness.x*"]["values_after"])
    y = np.array(rows["supports[*].stiffness.y*"]["values_after"])
    z = np.array(rows["supports[*].stiffness.z*"]["values_after"])
    assert np.all(y <= x * (1 + 1e-11))  # 12 digits each
    assert np.all((x / z >= 0.3 * (1 - 1e-11)) & (x / z <= 1 + 1e-11))
    # the rewritten file has exactly these numbers (the design checked)
    import yaml

    doc = yaml.safe_load(run.rewritten())
    written = [s["stiffness"] for s in doc["supports"]]
    assert [w["x"] for w in written] == list(x)
    assert [w["y"] for w in written] == list(y)
    assert [w["z"] for w in written] == list(z)


def test_a_factor_on_the_symmetric_stiffness_finds_the_hand_optimum(tmp_path):
    # As the absolute bounce-band optimum (kz* above), as a factor of the file's.
    a, b = 1.4, 2.0
    lim = _file(
        tmp_path,
        "l.yaml",
        f"limits:\n  modes:\n    - {{label: Z, min: {a}, max: {b}}}\n",
    )
    platform = _file(
        tmp_path, "p.yaml", ELI.read_text().replace("z: 1.37e9", "z: 3.0e9")
    )
    run = eli_vib.tune(
        platform,
        limits=lim,
        free=["supports.symmetric.stiffness.z*=0.1:1"],
        note=_quiet(),
    )
    kz_star = M * (2 * math.pi * 2 * a * b / (a + b)) ** 2 / 4
    assert run.chosen[0] * 3.0e9 == pytest.approx(kz_star, rel=1e-5)
    assert _bounce_hz(run.chosen[0] * 3.0e9) == pytest.approx(
        2 * a * b / (a + b), rel=1e-5
    )


@pytest.mark.parametrize(
    ("rule", "message"),
    [
        ("supports[*].stiffness.y<=supports[*].stiffness.x", "is not free"),
        ("supports[*].stiffness.q<=supports[*].stiffness.x", "not a number of this"),
        ("supports[*].stiffness.x", "write A<=B"),
        ("stiffness.x/stiffness.z in 1:0.3", "LO must be below HI"),
        ("stiffness.x in 1:2:3", "write A<=B"),
        ("stiffness.y<=stiffness.x", "no --free path is or ends with stiffness.y"),
        ("stiffness.x/stiffness.z in 0:x", "not a finite number"),
    ],
)
def test_a_bad_constraint_is_one_line(rule, message):
    free = ["supports[*].stiffness.x=1e5:6e5", "supports[*].stiffness.z=5e5:3e6"]
    with pytest.raises(UsageError) as err:
        eli_vib.tune(
            MACHINE, limits=MACHINE_LIMITS, free=free, constraints=[rule], note=_quiet()
        )
    text = str(err.value)
    assert message in text and "\n" not in text


def test_constraints_no_bounds_can_keep_are_refused():
    # kx <= 1e5 ... kz >= 5e5 and kx/kz in 0.5:1 needs kx >= 2.5e5: none.
    free = ["supports[*].stiffness.x=5e4:1e5", "supports[*].stiffness.z=5e5:3e6"]
    with pytest.raises(UsageError, match="no values inside the --free bounds keep it"):
        eli_vib.tune(
            MACHINE,
            limits=MACHINE_LIMITS,
            free=free,
            constraints=["stiffness.x/stiffness.z in 0.5:1"],
            note=_quiet(),
        )


def test_a_factor_grid_is_the_absolute_grid_at_the_scaled_values():
    # study --vary PATH*=: the symmetric layout's kz times 0.5 ... 2 gives the
    # frequencies of kz = 0.5 KZ ... 2 KZ given as numbers.
    rel = eli_vib.study(
        ELI, vary=["supports.symmetric.stiffness.z*=0.5:2:4"], note=_quiet()
    )
    ab = eli_vib.study(
        ELI,
        vary=[f"supports.symmetric.stiffness.z={0.5 * KZ:g}:{2 * KZ:g}:4"],
        note=_quiet(),
    )
    assert rel.result.frequency_hz == pytest.approx(ab.result.frequency_hz, rel=1e-12)
    # the bounce mode (uncoupled) by hand at each factor
    bounce = [_bounce_hz(f * KZ) for f in np.linspace(0.5, 2, 4)]
    f = rel.result.frequency_hz
    for i, want in enumerate(bounce):
        assert np.min(np.abs(f[i] - want)) < 1e-9 * want


def test_a_kept_input_keeps_its_mounts_differences(tmp_path):
    # The case: supports[*] would give every mount one value, and the
    # limit (all modes above 30 Hz) cannot be met. Every kz inside [5e5, 6e5]
    # is softer than each of the file's mounts (9e5 ... 1.4e6), so (Rayleigh,
    # as above) each candidate's lowest mode is lower: the input is kept, with
    # its own per-mount values, and the rewritten file is the input's.
    lim = _file(tmp_path, "l.yaml", "limits:\n  frequency_hz: {min: 30.0}\n")
    run = eli_vib.tune(
        MACHINE, limits=lim, free=["supports[*].stiffness.z=5e5:6e5"], note=_quiet()
    )
    assert run.kept and not run.passed
    doc = run.payload
    assert doc["free"][0]["after"] == [1.4e6, 1.4e6, 1.2e6, 1.2e6, 9.0e5]
    assert doc["free"][0]["after"] == doc["free"][0]["before"]
    assert doc["worst_margin_after"] == doc["worst_margin_before"]
    assert doc["best_found"]["worst_margin"] < doc["worst_margin_before"]
    assert run.rewritten() == Path(MACHINE).read_text(encoding="utf-8")
