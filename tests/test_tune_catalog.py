"""``tune --catalog``: a mount type per support group (issue 18 §4, last bullet).

References: the bounce frequency of the symmetric layout in closed form
``f = sqrt(4 kz / m) / 2 pi`` and its static load ``m g / 4`` per mount
(the hand choice), and a brute-force loop over ``api.check`` of every
combination of a small case written out as platform files (independent of
the catalog code: the files are made with PyYAML here).
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import pytest
import yaml

from eli_vib import api
from eli_vib.api import _tune_catalog
from eli_vib.config.catalog import read_catalog
from eli_vib.errors import InputError, UsageError

G = 9.80665
MASS = 1000.0
SYMMETRIC = f"""\
name: bench
body: {{mass: {MASS}, radii_of_gyration: {{x: 0.4, y: 0.5, z: 0.55}}}}
supports:
  symmetric:
    a: 0.6
    b: 0.4
    h: 0.3
    stiffness: {{x: 2.0e5, y: 2.0e5, z: 2.0e5}}   # the input: bounce 4.5 Hz
limits:
  modes:
    - {{label: Z, min: 5.0, max: 9.0}}
"""
# kx = ky = 1.5e6 on every type: the lateral and rocking modes stay far above
# and are not limited; only the bounce band and the ratings decide
TYPES = {
    # name: (kz, rating min, rating max)
    "A": (2.0e5, 1000.0, 3000.0),  # 4.50 Hz: below the band
    "B": (4.1e5, 500.0, 2000.0),  # 6.44 Hz, the band's best, but 2452 N > 2000 N
    "C": (5.0e5, 1500.0, 4000.0),  # 7.12 Hz: the choice
    "D": (3.0e5, 1000.0, 3000.0),  # 5.51 Hz
    "E": (5.0e5, 2400.0, 3000.0),  # as C, its min close under the load
}


def _catalog(tmp_path: Path, types: dict[str, tuple[float, float, float]]) -> str:
    mounts = [
        {
            "name": n,
            "stiffness": {"x": 1.5e6, "y": 1.5e6, "z": kz},
            "damping": {"x": 100.0, "y": 100.0, "z": 200.0},
            "load_rating": {"min": lo, "max": hi},
        }
        for n, (kz, lo, hi) in types.items()
    ]
    path = tmp_path / "mounts.yaml"
    path.write_text(yaml.safe_dump({"mounts": mounts}))
    return str(path)


def _hand_margin(kz: float, lo: float, hi: float) -> float:
    """The worst of the bounce band's and the rating's margins, by hand."""
    f = math.sqrt(4.0 * kz / MASS) / (2.0 * math.pi)
    load = MASS * G / 4.0
    band = min((f - 5.0) / 5.0, (9.0 - f) / 9.0)
    rating = min((hi - load) / hi, (load - lo) / lo)
    return min(band, rating)


def test_symmetric_choice_by_hand(tmp_path: Path) -> None:
    """The bounce band and the rating pick C; B (best band) exceeds its rating."""
    platform = tmp_path / "bench.yaml"
    platform.write_text(SYMMETRIC)
    run = api.tune(platform, catalog=_catalog(tmp_path, TYPES), note=lambda _: None)
    margins = {n: _hand_margin(*t) for n, t in TYPES.items()}
    assert max(margins, key=lambda n: margins[n]) == "C"  # the hand choice
    assert margins["B"] < 0  # exceeded: 2452 N above its 2000 N
    doc = json.loads(run.to_json())
    (row,) = doc["catalog"]
    assert row["type"] == "C"
    assert len(row["supports"]) == 4
    # m g / 4 exactly (the symmetric closed form), 1e-12 relative round-off
    assert row["load_n"] == pytest.approx([MASS * G / 4.0] * 4, rel=1e-12)
    assert row["rating"] == {"min": 1500.0, "max": 4000.0}
    assert run.passed and not run.kept
    # the worst margin after equals the hand one: the band's 0.2091 is the
    # smallest (the stability margin is far larger); 1e-9: eigen round-off
    assert doc["worst_margin_after"] == pytest.approx(margins["C"], rel=1e-9)
    # the Z mode's frequency in the checks: the closed form
    z = next(c for c in run.after if c.name.startswith("mode: Z"))
    assert z.value == pytest.approx(math.sqrt(4 * 5e5 / MASS) / (2 * math.pi), rel=1e-9)
    text = run.to_table(color=False)
    assert "Mount types" in text and " C " in text


def test_exceeded_rating_never_chosen(tmp_path: Path) -> None:
    """Types whose max rating the load exceeds are not chosen: the input is kept.

    B (6.44 Hz, the band's best) and B2 carry 2452 N over their 2000 N max:
    worst margin (2000 - 2452) / 2000 = -22.6 %; the input (4.50 Hz) fails
    the band by (4.50 - 5) / 5 = -10.0 %, so it is the better design, kept.
    """
    platform = tmp_path / "bench.yaml"
    platform.write_text(SYMMETRIC)
    types = {"B": TYPES["B"], "B2": (4.3e5, 500.0, 2000.0)}
    run = api.tune(platform, catalog=_catalog(tmp_path, types), note=lambda _: None)
    assert run.kept and not run.passed
    assert run.payload["catalog"][0]["type"] is None
    # the input's static loads: m g / 4 each (1e-12: round-off)
    assert run.payload["catalog"][0]["load_n"] == pytest.approx(
        [MASS * G / 4] * 4, rel=1e-12
    )
    assert run.rewritten() == platform.read_text()
    # the best found is one of them, and its rating check fails
    found = run.payload["best_found"]
    assert found["catalog"][0]["type"] in ("B", "B2") and not found["passed"]
    # its worst margin is the max rating's, by hand (1e-12: round-off of W)
    assert found["worst_margin"] == pytest.approx(
        (2000 - MASS * G / 4) / 2000, rel=1e-12
    )


MACHINE = Path(__file__).resolve().parent.parent / "configs" / "machine-on-mounts.yaml"
LIMITS = Path(__file__).resolve().parent.parent / "configs" / "limits-machine.yaml"
CATALOG = Path(__file__).resolve().parent.parent / "configs" / "mounts-catalog.yaml"
SMALL = {
    # name: (k x/y, kz, c z, rating min, max): three types, two groups = 9
    "S": (2.0e5, 8.0e5, 1500.0, 2000.0, 5200.0),
    "M": (3.0e5, 1.1e6, 2000.0, 2500.0, 6000.0),
    "H": (4.5e5, 1.6e6, 2500.0, 4700.0, 9000.0),
}


def _worst(results: list) -> float:
    """The worst margin as tune ranks designs: a failure without one is -1e6."""
    out = math.inf
    for r in results:
        if r.margin is None:
            out = min(out, math.inf if r.passed else -1e6)
        else:
            out = min(out, r.margin)
    return out


def test_brute_force_over_check(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The choice is the best of api.check on each of the 9 combinations.

    Enumerated, and found by the search (the enumeration limit set below 9).
    """
    mounts = [
        {
            "name": n,
            "stiffness": {"x": kx, "y": kx, "z": kz},
            "damping": {"x": cz / 3, "y": cz / 3, "z": cz},
            "load_rating": {"min": lo, "max": hi},
        }
        for n, (kx, kz, cz, lo, hi) in SMALL.items()
    ]
    cat = tmp_path / "small.yaml"
    cat.write_text(yaml.safe_dump({"mounts": mounts}))
    run = api.tune(
        MACHINE,
        limits=LIMITS,
        catalog=cat,
        groups=["front-*", "rear-*"],
        note=lambda _: None,
    )
    base = yaml.safe_load(MACHINE.read_text())
    scores = {}
    for front, rear in itertools.product(SMALL, repeat=2):
        doc = json.loads(json.dumps(base))
        for s in doc["supports"]:
            pick = front if s["name"].startswith("front") else rear
            if s["name"] == "centre":
                continue
            kx, kz, cz, lo, hi = SMALL[pick]
            s["stiffness"] = {"x": kx, "y": kx, "z": kz}
            s["damping"] = {"x": cz / 3, "y": cz / 3, "z": cz}
            s["load_rating"] = {"min": lo, "max": hi}
        path = tmp_path / f"{front}{rear}.yaml"
        path.write_text(yaml.safe_dump(doc))
        results = api.check(path, limits=LIMITS, note=lambda _: None).reports[0].results
        scores[(front, rear)] = _worst(results)
    best = max(scores, key=lambda k: scores[k])
    chosen = tuple(g["type"] for g in run.payload["catalog"])
    assert chosen == best, (chosen, scores)
    # same worst margin as check's (1e-9: the same analysis, round-off)
    assert run.payload["worst_margin_after"] == pytest.approx(scores[best], rel=1e-9)
    # no chosen type carries a load outside its rating
    for g in run.payload["catalog"]:
        lo, hi = g["rating"]["min"], g["rating"]["max"]
        assert all(lo <= w <= hi for w in g["load_n"])
    # the file written is the design checked: check of it gives the margin
    out = tmp_path / "tuned.yaml"
    out.write_text(run.rewritten())
    again = api.check(out, limits=LIMITS, note=lambda _: None).reports[0].results
    assert _worst(again) == pytest.approx(scores[best], rel=1e-9)
    assert "# tilted 30 deg about y" in out.read_text()  # comments kept
    monkeypatch.setattr(_tune_catalog, "ENUMERATE_MAX", 4)
    searched = api.tune(
        MACHINE,
        limits=LIMITS,
        catalog=cat,
        groups=["front-*", "rear-*"],
        note=lambda _: None,
    )
    assert tuple(g["type"] for g in searched.payload["catalog"]) == best
    assert searched.payload["evaluations"] != run.payload["evaluations"]  # searched


def test_with_free_search(tmp_path: Path) -> None:
    """With --free the type is an integer of the search: still C by hand."""
    platform = tmp_path / "bench.yaml"
    platform.write_text(SYMMETRIC)
    run = api.tune(
        platform,
        free=["supports.symmetric.a=0.4:0.8"],
        catalog=_catalog(tmp_path, TYPES),
        note=lambda _: None,
    )
    assert run.payload["catalog"][0]["type"] == "C"
    assert run.payload["worst_margin_after"] == pytest.approx(
        _hand_margin(*TYPES["C"]), rel=1e-9
    )


BAD = {
    "missing stiffness": (
        "mounts:\n  - name: A\n    damping_ratio: 0.05\n"
        "    load_rating: {min: 1, max: 2}\n",
        ":2:5: mounts[0].stiffness",
    ),
    "negative": (
        "mounts:\n  - name: A\n    stiffness: {x: 1e5, y: 1e5, z: -1e5}\n"
        "    damping_ratio: 0.05\n    load_rating: {min: 1, max: 2}\n",
        ":3:36: mounts[0].stiffness.z: must be >= 0",
    ),
    "duplicate": (
        "mounts:\n"
        "  - {name: A, stiffness: {x: 1, y: 1, z: 1}, damping_ratio: 0.05, "
        "load_rating: {max: 2}}\n"
        "  - {name: A, stiffness: {x: 1, y: 1, z: 1}, damping_ratio: 0.05, "
        "load_rating: {max: 2}}\n",
        ":3:12: mounts[1].name: duplicate name 'A'",
    ),
    "empty list": ("mounts: []\n", ":1:9: mounts"),
    "empty file": ("# nothing\n", ":1:1: file is empty"),
    "no damping": (
        "mounts:\n  - {name: A, stiffness: {x: 1, y: 1, z: 1}, "
        "load_rating: {max: 2}}\n",
        "mounts[0]: give damping",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_catalogs(tmp_path: Path, case: str) -> None:
    """One positioned line each, exit 2 (and through api.tune)."""
    text, expected = BAD[case]
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(InputError) as info:
        read_catalog(path)
    assert len(info.value.lines) == 1, info.value.lines
    assert info.value.lines[0].startswith(str(path) + ":")
    assert expected in info.value.lines[0], info.value.lines[0]
    assert info.value.exit_code == 2
    platform = tmp_path / "bench.yaml"
    platform.write_text(SYMMETRIC)
    with pytest.raises(InputError):
        api.tune(platform, catalog=path, note=lambda _: None)


def test_bad_groups(tmp_path: Path) -> None:
    """A glob matching nothing, a support in two groups: one line, exit 2."""
    cat = _catalog(tmp_path, TYPES)
    for groups, text in (
        (["nothing-*"], "matches no support"),
        (["front-*", "front-left"], "is in --group front-*"),
    ):
        with pytest.raises(UsageError, match=text):
            api.tune(MACHINE, limits=LIMITS, catalog=cat, groups=groups)
    with pytest.raises(UsageError, match="nothing to tune"):
        api.tune(MACHINE, limits=LIMITS)


FLOW = """\
name: flow
body: {mass: 1000.0, radii_of_gyration: {x: 0.4, y: 0.5, z: 0.55}}
supports:
  - {name: a, position: [0.5, 0.4, -0.3], stiffness: {x: 1e5, y: 1e5, z: 3e5}}
  - {name: b, position: [-0.5, 0.4, -0.3], stiffness: {x: 1e5, y: 1e5, z: 3e5},
     damping: {z: 10}}
  - name: c   # block style
    position: [0.5, -0.4, -0.3]
    stiffness:
      x: 1e5
      y: 1e5
      z: 3e5
    damping: {}
  - name: d
    position: [-0.5, -0.4, -0.3]
    stiffness: {x: 1e5, y: 1e5, z: 3e5}
    load_rating: {max: 9000}
limits:
  frequency_hz: {min: 3, max: 12}
"""


def test_rewritten_file_is_the_design_checked(tmp_path: Path) -> None:
    """Flow and block styles, missing and partial damping and ratings written.

    ``check`` of the written file gives tune's worst margin (1e-9: the
    damping written to 12 digits; the margins here do not depend on it).
    """
    platform = tmp_path / "flow.yaml"
    platform.write_text(FLOW)
    run = api.tune(
        platform,
        catalog=CATALOG,
        groups=["a,b", "c", "d"],
        note=lambda _: None,
    )
    text = run.rewritten()
    assert text == run.rewritten()  # the same text each time
    assert "  - name: c   # block style" in text
    out = tmp_path / "out.yaml"
    out.write_text(text)
    written = yaml.safe_load(text)["supports"]
    types = {m["name"]: m for m in yaml.safe_load(CATALOG.read_text())["mounts"]}
    for g in run.payload["catalog"]:
        t = types[g["type"]]
        for name in g["supports"]:
            s = next(x for x in written if x["name"] == name)
            assert {k: float(v) for k, v in s["stiffness"].items()} == {
                k: float(v) for k, v in t["stiffness"].items()
            }
            assert s["load_rating"] == t["load_rating"]
            assert set(s["damping"]) == {"x", "y", "z"}
    results = api.check(out, note=lambda _: None).reports[0].results
    assert results is not None
    assert _worst(results) == pytest.approx(run.payload["worst_margin_after"], rel=1e-9)


def test_mutated_catalogs_fail_cleanly(tmp_path: Path) -> None:
    """Seeded random edits of a good catalog: a Catalog or positioned lines, no crash."""
    import random

    good = yaml.safe_load(CATALOG.read_text())
    rng = random.Random(18)
    junk = [None, -1.0, 0.0, "x", [], {}, 1e300, True, "EC-500"]
    path = tmp_path / "m.yaml"
    outcomes = set()
    for _ in range(150):
        doc = json.loads(json.dumps(good))
        for _ in range(rng.randint(1, 3)):
            m = rng.choice(doc["mounts"]) if doc["mounts"] else {}
            key = rng.choice(["name", "stiffness", "damping_ratio", "load_rating", "k"])
            what = rng.random()
            if what < 0.3:
                m.pop(key, None)
            elif what < 0.6 and isinstance(m.get(key), dict) and m[key]:
                sub = m[key]
                sub[rng.choice(list(sub))] = rng.choice(junk)
            elif what < 0.9:
                m[key] = rng.choice(junk)
            else:
                doc["mounts"] = doc["mounts"][:1] * 2  # a duplicate name
        path.write_text(yaml.safe_dump(doc))
        try:
            cat = read_catalog(path)
        except InputError as exc:
            assert exc.lines and all(
                line.startswith(f"{path}:") for line in exc.lines
            ), exc.lines
            outcomes.add("error")
        else:
            assert cat.types and all(t.rating[1] > t.rating[0] for t in cat.types)
            outcomes.add("ok")
    assert outcomes == {"error", "ok"}  # both kinds were drawn
