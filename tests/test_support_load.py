"""Total support loads (static + dynamic): ``limits.support_load`` and load ratings.

References are derived by hand for a decoupled bounce: four identical
vertical supports of stiffness ``kz`` (and damper ``cz``) at ``(+-a, +-b,
-h)`` under a body of mass ``m``. Its bounce mode is pure Z with
``omega^2 = 4 kz / m``, participation ``Gamma = sqrt(m)`` along Z and unit
modal shape ``1/sqrt(m)``; under a vertical spectrum ``Sa`` the peak modal
displacement is ``Sa / omega^2``, each support's spring force ``kz Sa /
omega^2 = m Sa / 4`` and its damper force ``cz omega Sa / omega^2`` a quarter
period apart, ``2 zeta`` times the spring part with ``zeta = 4 cz / (2 m
omega)``: the combined peak is ``m Sa sqrt(1 + 4 zeta^2) / 4``. The static
load is ``m g / 4`` each.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli
from scipy.optimize import brentq

import eli_vib
from eli_vib.analysis.modal import analyse
from eli_vib.analysis.seismic import seismic
from eli_vib.analysis.simulate import simulate
from eli_vib.checks import Limits, SupportLoadCheck, run_checks, static_rating_doubts
from eli_vib.design import (
    Damping,
    Design,
    Drive,
    SeismicCase,
    StiffnessTable,
    SymmetricLayout,
    System,
)

G = 9.80665
A, B, H = 0.8, 0.5, 0.4
KX, KZ = 3.0e5, 4.0e5


class Flat:
    """A spectrum with the same Sa at every period and damping [m/s^2]."""

    def __init__(self, sa: float) -> None:
        self.value = sa

    def sa(self, period_s, zeta=0.05):
        return np.full(np.shape(period_s), self.value)


def table(mass: float, cz: float = 0.0, gravity: bool = True) -> System:
    """Four identical supports at (+-A, +-B, -H) under a body of ``mass``."""
    pos = np.array([[A, B, -H], [-A, B, -H], [-A, -B, -H], [A, -B, -H]])
    k = np.tile([KX, KX, KZ], (4, 1))
    c = np.tile([0.0, 0.0, cz], (4, 1))
    return System(
        mass=mass,
        inertia=np.diag([0.3, 0.5, 0.7]) * mass,
        positions=pos,
        rotations=np.tile(np.eye(3), (4, 1, 1)),
        k=k,
        kr=np.zeros((4, 3)),
        c=c,
        support_names=("p", "q", "r", "s"),
        symmetric=SymmetricLayout(A, B, H, np.array([KX, KX, KZ]), c[0]),
        gravity_stiffness=gravity,
    )


def z_case(sa: float) -> SeismicCase:
    return SeismicCase({"Z": Flat(sa)}, {"code": "test"}, "CQC")


def test_one_dof_seismic_support_load_by_hand():
    """Static +- m Sa sqrt(1 + 4 zeta^2) / 4 for the decoupled bounce."""
    m, cz, sa = 2000.0, 1500.0, 3.0
    result = analyse(table(m, cz))
    omega = math.sqrt(4 * KZ / m)
    zeta = 4 * cz / (2 * m * omega)
    dyn = m * sa * math.sqrt(1 + 4 * zeta**2) / 4
    static = m * G / 4
    quake = seismic(result, Damping(), z_case(sa))
    # 1e-9: the bounce is decoupled exactly; round-off of the eigen-solve only
    for name in ("p", "q", "r", "s"):
        loads = quake.support_loads[name]
        assert loads["static"] == pytest.approx(static, rel=1e-12)
        assert loads["min"] == pytest.approx(static - dyn, rel=1e-9)
        assert loads["max"] == pytest.approx(static + dyn, rel=1e-9)
        assert loads["min_case"] == loads["max_case"] == "seismic"
    limits = Limits(support_load=(SupportLoadCheck(min_n=0.0, max_n=1e9),))
    res = [
        r for r in run_checks(result, limits, z_case(sa)) if r.kind == "support_load"
    ]
    assert [r.name for r in res] == [
        "support_load: supports z, min",
        "support_load: supports z, max",
    ]
    assert res[0].value == pytest.approx(static - dyn, rel=1e-9)
    assert res[1].value == pytest.approx(static + dyn, rel=1e-9)
    assert res[0].case == "seismic" and all(r.passed for r in res)


def test_seismic_lift_off_fails_min_zero():
    """Static 10,220 N against a seismic +-10,230 N: the support lifts off."""
    static, dyn = 10220.0, 10230.0
    m = 4 * static / G
    sa = 4 * dyn / m  # no dampers: the force is m Sa / 4
    result = analyse(table(m))
    limits = Limits(support_load=(SupportLoadCheck(support="q"),))
    (res,) = [
        r for r in run_checks(result, limits, z_case(sa)) if r.kind == "support_load"
    ]
    assert res.name == "support_load: q z, min"
    assert not res.passed
    # 1e-6 N of the 10 N difference: round-off of 1e4 N values
    assert res.value == pytest.approx(static - dyn, abs=1e-6)
    assert res.limit == 0.0 and res.case == "seismic"
    assert "lifts off" in res.detail and "'q' z" in res.detail
    # the same platform with a weaker quake keeps its supports down
    (ok,) = [
        r
        for r in run_checks(result, limits, z_case(0.99 * sa))
        if r.kind == "support_load"
    ]
    assert ok.passed and ok.value == pytest.approx(static - 0.99 * dyn, rel=1e-9)


@pytest.mark.parametrize(
    ("sa_x", "sa_z", "governs"), [(4.0, 1.0, "X"), (0.5, 10.0, "Z")]
)
def test_100_30_names_the_governing_combination(sa_x, sa_z, governs):
    """By 100-30 each support's load takes the worse of X+0.3Z and Z+0.3X."""
    m = 3000.0
    result = analyse(table(m))
    both = SeismicCase(
        {"X": Flat(sa_x), "Z": Flat(sa_z)}, {"code": "test"}, "CQC", "100-30"
    )
    quake = seismic(result, Damping(), both)
    # each direction alone (the same analysis, one spectrum at a time)
    ex = seismic(result, Damping(), SeismicCase({"X": Flat(sa_x)}, {}, "CQC"))
    ez = seismic(result, Damping(), SeismicCase({"Z": Flat(sa_z)}, {}, "CQC"))
    fx = np.array([v["force"][2] for v in ex.supports.values()])
    fz = np.array([v["force"][2] for v in ez.supports.values()])
    x_lead, z_lead = fx + 0.3 * fz, fz + 0.3 * fx
    worst = np.maximum(x_lead, z_lead)
    static = m * G / 4
    for i, name in enumerate(("p", "q", "r", "s")):
        loads = quake.support_loads[name]
        case = "seismic, X+0.3Z" if x_lead[i] >= z_lead[i] else "seismic, Z+0.3X"
        # 1e-12: the same per-direction peaks, combined by hand
        assert loads["min"] == pytest.approx(static - worst[i], rel=1e-12)
        assert loads["min_case"] == case
    assert {c.name for c in quake.load_cases()} == {
        "seismic, X+0.3Z",
        "seismic, Z+0.3X",
    }
    # the check names the combination that governs the smallest load
    limits = Limits(support_load=(SupportLoadCheck(),))
    (low,) = [r for r in run_checks(result, limits, both) if r.kind == "support_load"]
    i = int(np.argmax(worst))
    assert low.value == pytest.approx(static - worst[i], rel=1e-12)
    lead = "seismic, X+0.3Z" if x_lead[i] >= z_lead[i] else "seismic, Z+0.3X"
    assert low.case == lead and f"({lead}: static" in low.detail
    assert lead.startswith(f"seismic, {governs}+")


def test_simulate_extremes_are_those_of_the_history():
    """simulate: static + the exact extremes of the force history (numpy on it)."""
    m = 2500.0
    design = Design("test", table(m, cz=800.0))
    t = np.arange(0, 2.0, 0.002)
    fz = np.where(t < 0.1, 4e4 * np.sin(np.pi * t / 0.1), 0.0)
    load = np.zeros((len(t), 6))
    load[:, 2] = fz
    load[:, 3] = 0.3 * fz  # a torque too: the supports differ
    kept = simulate(design, 0.002, len(t) - 1, load=load, history=True)
    force = np.asarray(kept.response.support_force.history)[:, :, 2]
    static = m * G / 4
    loads = kept.support_loads
    for i, name in enumerate(("p", "q", "r", "s")):
        # the history's force is positive in tension: load = static - force
        assert loads[name]["min"] == pytest.approx(
            static - force[:, i].max(), rel=1e-12
        )
        assert loads[name]["max"] == pytest.approx(
            static - force[:, i].min(), rel=1e-12
        )
    # the torque about x loads p (y > 0) and r (y < 0) differently
    assert loads["p"]["min"] != pytest.approx(loads["r"]["min"], rel=1e-3)
    # without the history: the same extremes (the run keeps the signed
    # extremes of every series), not the bound static +- peak
    bare = simulate(design, 0.002, len(t) - 1, load=load, history=False)
    assert bare.response.support_force.history is None
    for i, name in enumerate(("p", "q", "r", "s")):
        assert bare.support_loads[name]["min"] == pytest.approx(
            static - force[:, i].max(), rel=1e-12
        )
        assert bare.support_loads[name]["max"] == pytest.approx(
            static - force[:, i].min(), rel=1e-12
        )
        assert bare.support_loads[name]["max"] < static + np.abs(force[:, i]).max()
    assert bare.load_case() is not None and not bare.load_case().bound
    limits = Limits(support_load=(SupportLoadCheck(max_n=static),))
    res = [
        r
        for r in run_checks(analyse(design.system), limits, None, kept)
        if r.kind == "support_load"
    ]
    top = static - force.min()
    assert res[1].value == pytest.approx(top, rel=1e-12) and res[1].case == "simulate"
    assert not res[1].passed  # any push down exceeds the static load


def test_harmonic_case_by_hand():
    """A vertical force F at the CM at f: each support swings by kz F / |4 kz - m w^2|."""
    m, f_hz, amp = 1800.0, 3.0, 5000.0
    result = analyse(table(m))
    w = 2 * math.pi * f_hz
    swing = KZ * amp / abs(4 * KZ - m * w**2)
    drive = Drive(kind="force", index=2, amplitude=amp)
    check = SupportLoadCheck(
        min_n=None, max_n=1e9, drives=(drive,), f_from_hz=f_hz, f_to_hz=f_hz
    )
    (res,) = [
        r
        for r in run_checks(result, Limits(support_load=(check,)))
        if r.kind == "support_load"
    ]
    # 1e-9: the frequency response of the decoupled bounce, round-off only
    assert res.value == pytest.approx(m * G / 4 + swing, rel=1e-9)
    assert res.case == "harmonic, 3 Hz"
    assert res.name == "support_load: supports z (3 Hz), max"


def test_static_only_says_so_and_a_rating_fails_on_the_static_load():
    m = 2000.0
    system = replace(
        table(m), load_rating=((0.0, 4000.0), (None, None), (6000.0, None), (0.0, None))
    )
    result = analyse(system)
    static = m * G / 4  # 4903 N
    res = [r for r in run_checks(result, Limits()) if r.kind == "support_load"]
    names = [r.name for r in res]
    assert names == [
        "support_load: p rating, min",
        "support_load: p rating, max",
        "support_load: r rating, min",
        "support_load: s rating, min",
    ]
    by = {r.name: r for r in res}
    assert not by["support_load: p rating, max"].passed
    assert by["support_load: p rating, max"].value == pytest.approx(static, rel=1e-12)
    assert by["support_load: p rating, max"].case == "static"
    assert "static load only" in by["support_load: p rating, max"].detail
    assert not by["support_load: r rating, min"].passed  # 4903 < 6000
    assert by["support_load: s rating, min"].passed
    doubts = static_rating_doubts(result)
    assert len(doubts) == 2
    assert "'p'" in doubts[0] and "4000" in doubts[0] and "above" in doubts[0]
    assert "'r'" in doubts[1] and "below" in doubts[1]


# --- through the command line ---------------------------------------------------

PLATFORM = """\
name: lift-off table
body:
  mass: {mass}
  inertia: {{xx: 600.0, yy: 1000.0, zz: 1400.0}}
supports:
  - {{name: p, position: [0.8, 0.5, -0.4], stiffness: {{x: 3.0e5, y: 3.0e5, z: 4.0e5}}{rating}}}
  - {{name: q, position: [-0.8, 0.5, -0.4], stiffness: {{x: 3.0e5, y: 3.0e5, z: 4.0e5}}}}
  - {{name: r, position: [-0.8, -0.5, -0.4], stiffness: {{x: 3.0e5, y: 3.0e5, z: 4.0e5}}}}
  - {{name: s, position: [0.8, -0.5, -0.4], stiffness: {{x: 3.0e5, y: 3.0e5, z: 4.0e5}}}}
seismic:
  spectrum: {{code: CSV, file: flat.csv}}
  directions: [Z]
  damping: 0.05
limits:
{limits}
"""


def write(
    tmp_path: Path, sa: float, limits: str, rating: str = "", mass: float | None = None
) -> Path:
    (tmp_path / "flat.csv").write_text(
        f"period (s), sa (m/s2)\n0.01, {sa!r}\n100, {sa!r}\n", encoding="utf-8"
    )
    path = tmp_path / "p.yaml"
    text = PLATFORM.format(mass=mass or 4 * 10220.0 / G, rating=rating, limits=limits)
    path.write_text(text, encoding="utf-8")
    return path


def test_cli_lift_off_fails_the_gate(tmp_path, capsys):
    m = 4 * 10220.0 / G
    sa = 4 * 10230.0 / m  # table read at the 5 % it is given for: Sa exactly
    path = write(tmp_path, sa, "  support_load: {max: 3.0e4}")
    code, out, err = run_cli(["check", str(path), "--format", "json"], capsys)
    assert code == 1, err
    doc = json.loads(out)
    by = {c["name"]: c for c in doc["checks"]}
    low = by["support_load: supports z, min"]
    assert not low["passed"] and low["case"] == "seismic" and low["unit"] == "N"
    assert low["value"] == pytest.approx(-10.0, abs=1e-6)
    high = by["support_load: supports z, max"]
    assert high["passed"] and high["value"] == pytest.approx(20450.0, rel=1e-9)
    code, out, err = run_cli(["check", str(path)], capsys)
    assert code == 1
    assert "support_load: supports z, min (seismic)" in out
    assert "the support lifts off" in " ".join(out.split())


def test_cli_seismic_reports_total_loads(tmp_path, capsys):
    m = 4 * 10220.0 / G
    path = write(tmp_path, 4 * 5000.0 / m, "  support_load: {}")
    code, out, err = run_cli(["seismic", str(path), "--format", "json"], capsys)
    assert code == 0, err
    loads = json.loads(out)["support_loads"]
    # 1e-9: the decoupled bounce, round-off only
    assert loads["p"]["static"] == pytest.approx(10220.0, rel=1e-12)
    assert loads["p"]["min"] == pytest.approx(5220.0, rel=1e-9)
    assert loads["p"]["max"] == pytest.approx(15220.0, rel=1e-9)
    code, out, err = run_cli(["seismic", str(path)], capsys)
    assert code == 0 and "total min [N]" in out


def test_cli_load_rating_is_checked_without_a_limit_for_it(tmp_path, capsys):
    m = 4 * 10220.0 / G
    path = write(
        tmp_path,
        1.0,
        "  frequency_hz: {min: 0.1}",
        rating=", load_rating: {min: 200, max: 10000}",
        mass=m,
    )
    code, out, err = run_cli(["check", str(path), "--format", "json"], capsys)
    assert code == 1, err
    by = {c["name"]: c for c in json.loads(out)["checks"]}
    top = by["support_load: p rating, max"]
    # static 10,220 N + the seismic m Sa / 4 with Sa = 1 m/s^2 (1e-9: round-off)
    assert not top["passed"] and top["value"] == pytest.approx(
        10220.0 + m / 4, rel=1e-9
    )
    assert by["support_load: p rating, min"]["passed"]
    assert "support_load: q rating, max" not in by


@pytest.mark.parametrize(
    ("limits", "message"),
    [
        (
            "  support_load: {support: nope}",
            "limits.support_load.support: no support 'nope'",
        ),
        ("  support_load: {min: 5, max: 1}", "'min' (5) is above 'max' (1)"),
        ("  support_load: {min: null}", "give 'min', 'max' or both"),
        (
            "  support_load: {excitation: {force: Fz, amplitude: 1}}",
            "an 'excitation' needs 'at_hz' or 'band'",
        ),
        ("  support_load: {at_hz: 3}", "no excitation for the harmonic case"),
        ("  stability: {min_load_factor: 0.5}", "limits.stability.min_load_factor"),
    ],
)
def test_bad_support_load_limits_are_positioned(tmp_path, capsys, limits, message):
    path = write(tmp_path, 1.0, limits)
    code, _out, err = run_cli(["check", str(path)], capsys)
    assert code == 2
    assert message in err and f"{path}:" in err
    assert len(err.strip().splitlines()) == 1


def test_cli_check_runs_the_simulate_section(tmp_path, capsys):
    """An undamped free bounce from Z = z0: load = static - kz z0 cos(w t).

    Its smallest value is the first sample (t = 0, exact); its largest lies
    within a sample of the trough, so below static + kz z0 by at most
    1 - cos(w dt / 2) of the swing.
    """
    z0, dt = 1e-3, 1e-3
    path = write(tmp_path, 1e-3, "  support_load: {max: 1.0e5}")
    text = path.read_text(encoding="utf-8")
    text += f"simulate:\n  initial: {{displacement: {{Z: {z0}}}}}\n  duration: 2\n  dt: {dt}\n"
    path.write_text(text, encoding="utf-8")
    code, out, err = run_cli(["check", str(path), "--format", "json"], capsys)
    assert code == 0, err
    by = {c["name"]: c for c in json.loads(out)["checks"]}
    low, high = by["support_load: supports z, min"], by["support_load: supports z, max"]
    swing = KZ * z0
    assert low["case"] == high["case"] == "simulate"
    # 1e-9: round-off of the recursion at t = 0
    assert low["value"] == pytest.approx(10220.0 - swing, rel=1e-9)
    w = math.sqrt(4 * KZ / (4 * 10220.0 / G))
    assert 10220.0 + swing * math.cos(w * dt / 2) - 1e-6 <= high["value"]
    assert high["value"] <= 10220.0 + swing + 1e-6


def test_air_springs_loads_follow_their_valves_pressure():
    """The optical table on air (3 valves, 4 isolators): a free bounce from Z0.

    By three-point equilibrium each isolator carries W / 4 (the slaved pair
    acts at its centre, on the CM's line); each isolator's share of the
    bounce stiffness is ``n p_abs A^2 / V`` (a slaved pair shares 2V and
    moves 2A: the same per isolator), ``p = W / (4 A)``. At t = 0 (velocity
    0, no damper force) the load change is exactly ``-k z0``, and it is the
    smallest: the damped bounce decays from there.
    """
    z0 = 1e-3
    run = eli_vib.simulate(
        Path(__file__).resolve().parent.parent / "configs" / "optical-table-air.yaml",
        initial=[f"Z={z0}"],
        duration_s=1.0,
        dt_s=1e-3,
        history=True,
        note=lambda _: None,
    )
    area, volume = 8.0e-3, 2.0e-3
    static = 1000.0 * G / 4
    k_air = 1.4 * (static / area + 101325.0) * area**2 / volume
    loads = run.result.support_loads
    assert set(loads) == {"iso-A", "iso-B", "iso-C1", "iso-C2"}
    for v in loads.values():
        # 1e-9: the levelled statics and the recursion at t = 0, round-off only
        assert v["static"] == pytest.approx(static, rel=1e-9)
        assert v["min"] == pytest.approx(static - k_air * z0, rel=1e-9)
        assert static < v["max"] < static + k_air * z0


def test_a_lateral_axis_has_no_default_lift_off_bound(tmp_path, capsys):
    path = write(tmp_path, 1.0, "  support_load: {axis: x}")
    code, _out, err = run_cli(["check", str(path)], capsys)
    assert (
        code == 2 and "limits.support_load.axis: give 'min' or 'max' for axis x" in err
    )
    path = write(tmp_path, 1.0, "  support_load: {axis: x, max: 1.0e4}")
    code, out, err = run_cli(["check", str(path), "--format", "json"], capsys)
    assert code == 0, err
    names = [
        c["name"] for c in json.loads(out)["checks"] if c["kind"] == "support_load"
    ]
    assert names == ["support_load: supports x, max"]


F_TAB = np.array([1.0, 10.0, 100.0])
RATIO, LOSS = np.array([1.2, 1.5, 2.0]), np.array([0.05, 0.10, 0.20])


def mounts(m: float):
    """The table on four elastomer mounts with one z table, and its values."""
    tables = tuple(StiffnessTable(i, (2,), F_TAB, RATIO, LOSS) for i in range(4))
    system = replace(table(m), dynamic=tables, symmetric=None)

    def at(f):  # log-log interpolation between the rows, written out here
        j = 0 if f <= F_TAB[1] else 1
        s = np.log(f / F_TAB[j]) / np.log(F_TAB[j + 1] / F_TAB[j])
        return (
            RATIO[j] * (RATIO[j + 1] / RATIO[j]) ** s,
            LOSS[j] * (LOSS[j + 1] / LOSS[j]) ** s,
        )

    return system, at


def test_elastomer_bounce_support_load_by_hand():
    """Four mounts with a z table: the bounce at its own frequency f_n.

    ``f_n = sqrt(4 kz ratio(f_n) / m) / 2 pi`` (solved by brentq), spring part
    of each mount's force ``kz ratio Sa / w_n^2 = m Sa / 4`` whatever the
    ratio, its own loss ``loss(f_n)`` times that a quarter period later:
    ``m Sa sqrt(1 + loss^2) / 4``. The spectrum is read at the mode's ratio
    ``loss / 2`` (a flat spectrum: the same Sa).
    """
    m, sa = 2000.0, 2.0
    system, at = mounts(m)
    f_n = brentq(
        lambda f: f - math.sqrt(4 * KZ * at(f)[0] / m) / (2 * math.pi),
        1.0,
        99.0,
        xtol=1e-14,
    )
    eta = at(f_n)[1]
    quake = seismic(analyse(system), Damping(), z_case(sa))
    want = m * sa * math.sqrt(1 + eta**2) / 4
    for v in quake.supports.values():
        # 1e-8: the mode's frequency iterated to 1e-10, the loss interpolated there
        assert v["force"][2] == pytest.approx(want, rel=1e-8)
    assert quake.support_loads["p"]["min"] == pytest.approx(m * G / 4 - want, rel=1e-8)
    assert any("own natural frequency" in n for n in quake.notes)


def test_elastomer_simulate_loads_use_the_bounce_at_its_own_frequency():
    """A free bounce from Z0 on the mounts, its stiffness at its own f_n.

    At t = 0 each load changes by ``-kz ratio(f_n) z0`` (the bounce shape).
    """
    m, z0 = 2000.0, 1e-3
    system, at = mounts(m)
    f_n = brentq(
        lambda f: f - math.sqrt(4 * KZ * at(f)[0] / m) / (2 * math.pi),
        1.0,
        99.0,
        xtol=1e-14,
    )
    design = Design("test", system)
    run = simulate(design, 1e-3, 500, x0=[0, 0, z0, 0, 0, 0], history=True)
    # 1e-9: the mode's frequency is iterated to 1e-10
    assert np.min(np.abs(run.natural_hz - f_n)) <= 1e-9 * f_n
    static = m * G / 4
    for v in run.support_loads.values():
        assert v["min"] == pytest.approx(static - KZ * at(f_n)[0] * z0, rel=1e-9)
    assert any("own natural frequency" in w for w in run.warnings)
    # without the history the loads are not given (the mounts' forces need it)
    bare = simulate(design, 1e-3, 500, x0=[0, 0, z0, 0, 0, 0], history=False)
    assert bare.support_loads == {}
