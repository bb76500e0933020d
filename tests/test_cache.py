"""The validated-file cache gives the same answers and never a stale one."""

from __future__ import annotations

import json

import numpy as np

from eli_vib import cache
from eli_vib.cli import main

PLATE = (
    "body: {mass: 800, radii_of_gyration: {x: 0.6, y: 0.9, z: 1.0}}\n"
    "supports:\n"
    "  - {position: [0.8, 0.5, -0.3], stiffness: {x: 1.0e5, y: 1.2e5, z: 4.0e5}, orientation: [5, 10, 0]}\n"
    "  - {position: [-0.8, 0.5, -0.3], stiffness: {x: 1.0e5, y: 1.0e5, z: 4.0e5}}\n"
    "  - {position: [0.0, -0.6, -0.3], stiffness: {x: 1.0e5, y: 1.0e5, z: 5.0e5}, name: rear}\n"
    "points: {tip: [1, 0, 0.2]}\n"
)


def modal_json(path, capsys):
    assert main(["modal", str(path), "--format", "json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_hit_gives_the_same_result_as_validation(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ELI_VIB_CACHE_DIR", str(tmp_path / "cache"))
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    first = modal_json(f, capsys)
    assert len(list((tmp_path / "cache").glob("*.json"))) == 1
    second = modal_json(f, capsys)  # from the cache
    assert first == second
    monkeypatch.setenv("ELI_VIB_NO_CACHE", "1")
    assert modal_json(f, capsys) == first


def test_round_trip_of_a_system(tmp_path, monkeypatch, configs):
    monkeypatch.setenv("ELI_VIB_CACHE_DIR", str(tmp_path))
    from eli_vib import loader, model

    for name in ("eli-np-platform.yaml", "machine-on-mounts.yaml"):
        raw = (configs / name).read_bytes()
        doc = loader.load_document(configs / name)
        s = model.to_system(loader.validate(model.Platform, doc))
        cache.put(raw, s)
        back = cache.get(raw)
        assert back is not None
        for field in ("inertia", "positions", "rotations", "k", "kr", "c"):
            np.testing.assert_array_equal(getattr(back, field), getattr(s, field))
        assert back.support_names == s.support_names and back.name == s.name
        assert (back.symmetric is None) == (s.symmetric is None)


def test_changed_file_is_validated_again(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ELI_VIB_CACHE_DIR", str(tmp_path / "cache"))
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    modal_json(f, capsys)
    f.write_text(PLATE.replace("z: 5.0e5", "z: -5.0e5"))
    assert main(["modal", str(f)]) == 2
    assert (
        "supports[2].stiffness.z: must be >= 0 (got -5.0e5)" in capsys.readouterr().err
    )


def test_corrupt_or_unwritable_cache_is_ignored(tmp_path, capsys, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv("ELI_VIB_CACHE_DIR", str(folder))
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    good = modal_json(f, capsys)
    (entry,) = folder.glob("*.json")
    entry.write_text("{not json")
    assert modal_json(f, capsys) == good
    blocker = tmp_path / "file-not-dir"
    blocker.write_text("")
    monkeypatch.setenv("ELI_VIB_CACHE_DIR", str(blocker / "sub"))
    assert modal_json(f, capsys) == good


def test_key_depends_on_content_and_code():
    a = cache.key(b"body: 1")
    assert a == cache.key(b"body: 1") and a != cache.key(b"body: 2")
