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
    for path in configs.glob("*.yaml"):
        if "limits" in path.name:
            continue
        load(path)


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
    with pytest.raises(InputError, match="alias bomb"):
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
    load(f)
