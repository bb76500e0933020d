"""Bad input: every file of the corpus gives its exact one-line messages."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from eli_vib.config import build, loader, models
from eli_vib.errors import FieldError, InputError

CORPUS = Path(__file__).parent / "bad_inputs"
EXPECTED = json.loads((CORPUS / "expected.json").read_text(encoding="utf-8"))


def load(path: Path | str) -> models.Platform:
    doc = loader.load_document(path)
    platform = loader.validate(models.Platform, doc)
    try:
        build.to_system(platform)
    except FieldError as exc:
        raise loader.field_error(doc, exc) from None
    return platform


def test_corpus_is_complete():
    assert sorted(EXPECTED) == sorted(p.name for p in CORPUS.glob("*.yaml"))


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_input_message(name):
    path = CORPUS / name
    with pytest.raises(InputError) as info:
        load(path)
    assert info.value.lines == [x.replace("{file}", str(path)) for x in EXPECTED[name]]


def test_examples_load(configs):
    import yaml  # a second reader of the same files, for the expected values

    def num(x):  # PyYAML reads YAML 1.1: 8.0e8 is a string there
        return float(x)

    seen = 0
    for path in sorted(configs.glob("*.yaml")):
        if "limits" in path.name or "catalog" in path.name:
            continue  # limits files and the mount catalog of tune --catalog
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
        system = build.to_system(load(path))
        assert system.mass == num(raw["body"]["mass"])
        sup = raw["supports"]
        if isinstance(sup, dict):  # the paper's symmetric layout: four corners
            s = sup["symmetric"]
            want = {
                (sx * num(s["a"]), sy * num(s["b"]), -num(s["h"]))
                for sx in (1, -1)
                for sy in (1, -1)
            }
            assert {tuple(p) for p in system.positions.tolist()} == want
            assert system.k.tolist() == [[num(s["stiffness"][a]) for a in "xyz"]] * 4
        else:
            assert system.positions.tolist() == [
                [num(v) for v in x["position"]] for x in sup
            ]
            # an air spring's own z stiffness comes from its air (0 here), its
            # lateral stiffness is 0 unless given
            assert system.k.tolist() == [
                [
                    0.0
                    if "air" in x and (a == "z" or a not in x.get("stiffness", {}))
                    else num(x["stiffness"][a])
                    for a in "xyz"
                ]
                for x in sup
            ]
        seen += 1
    # eli-np-platform, machine-on-mounts, machine-on-rubber, machine-unbalance,
    # optical-table-air, tall-table
    assert seen == 6


def test_yaml12_floats_are_numbers(tmp_path):
    # PyYAML (YAML 1.1) reads 2e5 as a string; engineers mean a number.
    f = tmp_path / "p.yaml"
    f.write_text(
        "body: {mass: 1e3, radii_of_gyration: {x: 1, y: 1, z: 1}}\n"
        "supports: {symmetric: {a: 1, b: 1, h: 0, stiffness: {x: 2e5, y: 2E5, z: +4e5}}}\n"
    )
    p = load(f)
    assert p.body.mass == 1000.0
    assert isinstance(p.supports, models.SymmetricBlock)
    assert p.supports.symmetric.stiffness.z == 4e5


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(InputError) as info:
        load(tmp_path / "nope.yaml")
    assert info.value.lines == [f"{tmp_path / 'nope.yaml'}: file not found"]
    with pytest.raises(InputError) as info:
        load(tmp_path)
    assert info.value.lines == [f"{tmp_path}: is a directory, not a YAML file"]


def test_file_over_size_limit(tmp_path):
    f = tmp_path / "big.yaml"
    f.write_text("# padding\n" * (loader.MAX_FILE_BYTES // 10 + 1))
    with pytest.raises(InputError) as info:
        load(f)
    (line,) = info.value.lines
    assert line.startswith(f"{f}: file is ") and "byte limit" in line


def test_alias_bomb_is_refused_fast(tmp_path):
    # Nine levels of ten-fold aliases expand to 1e9 values: the guard must
    # refuse it from the node graph without expanding it.
    import time

    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 10)]
    f = tmp_path / "bomb.yaml"
    f.write_text("\n".join(lines) + "\n")
    t0 = time.perf_counter()
    with pytest.raises(
        InputError, match="YAML aliases expand to more than the limit of 200,000 values"
    ):
        load(f)
    assert time.perf_counter() - t0 < 5.0  # generous: it takes milliseconds


def test_aliases_within_limits_are_allowed(tmp_path):
    f = tmp_path / "alias.yaml"
    f.write_text(
        "body: {mass: 10, radii_of_gyration: {x: 1, y: 1, z: 1}}\n"
        "supports:\n"
        "  - {position: [1, 1, 0], stiffness: &k {x: 1.0e3, y: 1.0e3, z: 4.0e3}}\n"
        "  - {position: [-1, 1, 0], stiffness: *k}\n"
        "  - {position: [0, -1, 0], stiffness: *k}\n"
    )
    p = load(f)
    assert isinstance(p.supports, list) and len(p.supports) == 3


def test_free_directions_are_not_an_error(tmp_path):
    f = tmp_path / "free.yaml"
    f.write_text(
        "body: {mass: 10, radii_of_gyration: {x: 1, y: 1, z: 1}}\n"
        "supports: {symmetric: {a: 1, b: 1, h: 0, stiffness: {x: 0, y: 0, z: 1.0e4}}}\n"
    )
    system = build.to_system(load(f))
    # loaded as written: no error, no stiffness invented for the free X, Y
    assert system.k.tolist() == [[0.0, 0.0, 1.0e4]] * 4
    assert system.mass == 10.0


# --- YAML 1.2 core schema: numbers as engineers read them ---------------------

PLATFORM = """body:
  mass: {mass}
  radii_of_gyration: {{x: 1, y: 1, z: 1}}
supports:
  symmetric: {{a: 1, b: 1, h: 0.2, stiffness: {{x: 1e5, y: 1e5, z: 1e5}}}}
"""


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("750", 750),
        ("05.5", 5.5),  # a float: no octal reading anywhere
        ("2e5", 2e5),
        ("3E+2", 300.0),
        ("1.", 1.0),
        (".5", 0.5),
    ],
)
def test_numbers_read_as_yaml_1_2(tmp_path, text, value):
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM.format(mass=text))
    assert load(f).body.mass == value


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("2:30:00", "must be a number (got '2:30:00')"),  # YAML 1.1 sexagesimal
        ("1_000", "must be a number (got '1_000')"),
        ("yes", "must be a number (got 'yes')"),
        (
            "0750",
            "write 750, not 0750: some YAML readers take a leading zero as an octal number",
        ),
        (
            "090",
            "write 90, not 090: some YAML readers take a leading zero as an octal number",
        ),
        ("0o10", "write numbers in decimal (got '0o10')"),
        ("0x1F", "write numbers in decimal (got '0x1F')"),
        ("!!int 0.2", "!!int must be a whole number (got '0.2')"),
        ("!!float z", "!!float must be a number (got 'z')"),
        (
            "!!timestamp 2001-12-14",
            "the YAML tag !!timestamp is not accepted: write plain numbers, text, "
            "true/false or null",
        ),
        (".nan", "must be a finite number (got .nan)"),
    ],
)
def test_yaml_1_1_forms_and_tags_are_refused_with_a_position(tmp_path, text, message):
    f = tmp_path / "p.yaml"
    f.write_text(PLATFORM.format(mass=text))
    with pytest.raises(InputError) as exc:
        load(f)
    assert exc.value.lines == [f"{f}:2:9: body.mass: {message}"]


def test_booleans_are_true_and_false_only(tmp_path):
    f = tmp_path / "l.yaml"
    f.write_text("static: {no_tension: on}\n")
    doc = loader.load_document(f)
    with pytest.raises(InputError) as exc:
        loader.validate(models.Limits, doc)
    assert exc.value.lines == [
        f"{f}:1:22: static.no_tension: must be true or false (got 'on')"
    ]


def test_merge_keys_share_a_definition_and_explicit_keys_win(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text(
        """body: {mass: 100, radii_of_gyration: {x: 1, y: 1, z: 1}}
iso: &iso {stiffness: {x: 1e4, y: 1e4, z: 2e4}, position: [0, 0, 0]}
supports:
  - {<<: *iso, position: [1, 1, -0.1]}
  - {<<: *iso, position: [-1, 1, -0.1]}
  - {<<: [*iso], position: [0, -1, -0.1], stiffness: {x: 1, y: 1, z: 1}}
"""
    )
    doc = loader.load_document(f)
    supports = doc.data["supports"]
    assert supports[0]["position"] == [1, 1, -0.1]  # explicit key overrides
    assert supports[1]["stiffness"] == {"x": 1e4, "y": 1e4, "z": 2e4}
    assert supports[2]["stiffness"] == {"x": 1, "y": 1, "z": 1}


def test_a_merge_key_needs_a_mapping(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("body:\n  <<: 5\n")
    with pytest.raises(InputError) as exc:
        loader.load_document(f)
    assert exc.value.lines == [
        f"{f}:2:7: body: a merge key << needs a mapping or a list of mappings"
    ]


def test_a_tab_says_tab(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("body:\n\tmass: 1\n")
    with pytest.raises(InputError) as exc:
        loader.load_document(f)
    assert exc.value.lines == [
        f"{f}:2:1: invalid YAML: a tab character: indent YAML with spaces, not tabs"
    ]


def test_a_control_character_is_named_with_its_position(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("body: {mass: 1\x07}\n")
    with pytest.raises(InputError) as exc:
        loader.load_document(f)
    assert exc.value.lines == [
        f"{f}:1:15: invalid YAML: character U+0007 is not allowed in YAML text"
    ]
