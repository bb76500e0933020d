"""The cache of converted inputs gives the same answers and trusts nothing it reads."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import run_cli

import eli_vib
from eli_vib.config import cache

ROOT = Path(__file__).resolve().parent.parent
ELI = ROOT / "configs" / "eli-np-platform.yaml"

PLATE = (
    "body: {mass: 800, radii_of_gyration: {x: 0.6, y: 0.9, z: 1.0}}\n"
    "supports:\n"
    "  - {position: [0.8, 0.5, -0.3], stiffness: {x: 1.0e5, y: 1.2e5, z: 4.0e5}}\n"
    "  - {position: [-0.8, 0.5, -0.3], stiffness: {x: 1.0e5, y: 1.0e5, z: 4.0e5}}\n"
    "  - {position: [0.0, -0.6, -0.3], stiffness: {x: 1.0e5, y: 1.0e5, z: 5.0e5}}\n"
    "points: {tip: [1, 0, 0.2]}\n"
)


@pytest.fixture
def store(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv("ELI_VIB_CACHE_DIR", str(folder))
    monkeypatch.setattr(cache, "_warned", False)
    return folder


def modal_json(path, capsys):
    code, out, err = run_cli(["modal", path, "--format", "json"], capsys)
    assert code == 0, err
    return json.loads(out), err


def entries(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir() if cache.ENTRY_NAME.match(p.name))


def test_a_hit_gives_the_same_answer_as_validation(
    tmp_path, store, capsys, monkeypatch
):
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    first, _ = modal_json(f, capsys)
    assert len(entries(store)) == 1
    second, _ = modal_json(f, capsys)  # from the cache
    assert second == first
    monkeypatch.setenv("ELI_VIB_NO_CACHE", "1")
    assert modal_json(f, capsys)[0] == first


def test_a_hit_skips_yaml_and_pydantic(tmp_path, store):
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    probe = (
        "import sys, io, contextlib\n"
        "from eli_vib.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    assert main(['modal', {str(f)!r}]) == 0\n"
        "print('pydantic' in sys.modules, 'yaml' in sys.modules)\n"
    )
    env = {**os.environ, "ELI_VIB_CACHE_DIR": str(store)}
    runs = [
        subprocess.run(
            [sys.executable, "-c", probe], capture_output=True, text=True, env=env
        ).stdout.strip()
        for _ in range(2)
    ]
    assert runs == ["True True", "False False"]


def test_the_key_covers_every_source_file_of_the_package():
    # No hand-kept list: a new module is part of the key as soon as it exists.
    root = Path(eli_vib.__file__).resolve().parent
    hashed = set(cache.package_files())
    assert {p for p in root.rglob("*.py")} <= hashed
    assert root / "data" / "example.yaml" in hashed


def test_a_changed_file_is_validated_again(tmp_path, store, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    modal_json(f, capsys)
    f.write_text(PLATE.replace("mass: 800", "mass: -1"))
    code, _, err = run_cli(["modal", f], capsys)
    assert code == 2 and "body.mass: must be > 0" in err


def test_an_entry_edited_by_hand_is_not_used(tmp_path, store, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    fresh, _ = modal_json(f, capsys)
    (entry,) = entries(store)
    doc = json.loads(entry.read_text())
    doc["body"] = doc["body"].replace('"mass":800.0', '"mass":80000.0')
    assert "80000.0" in doc["body"]  # the edit took
    entry.write_text(json.dumps(doc))
    assert modal_json(f, capsys)[0] == fresh


def test_an_entry_linked_to_another_files_entry_is_not_followed(
    tmp_path, store, capsys
):
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text(PLATE)
    b.write_text(PLATE.replace("mass: 800", "mass: 900"))
    fresh_a, _ = modal_json(a, capsys)
    modal_json(b, capsys)
    entry_a = next(
        e for e in entries(store) if '"mass":800.0' in json.loads(e.read_text())["body"]
    )
    entry_b = next(e for e in entries(store) if e != entry_a)
    entry_a.unlink()
    entry_a.symlink_to(entry_b)
    assert modal_json(a, capsys)[0] == fresh_a


@pytest.mark.parametrize("kind", ["fifo", "dev-zero"])
def test_special_files_as_entries_neither_hang_nor_eat_memory(tmp_path, store, kind):
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    env = {**os.environ, "ELI_VIB_CACHE_DIR": str(store)}
    cmd = [sys.executable, "-m", "eli_vib.cli", "modal", str(f), "--format", "json"]
    subprocess.run(cmd, env=env, capture_output=True, check=True)
    (entry,) = entries(store)
    entry.unlink()
    if kind == "fifo":
        os.mkfifo(entry)
    else:
        entry.symlink_to("/dev/zero")
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and json.loads(r.stdout)["modes"]


def test_put_never_writes_through_a_planted_link(tmp_path, store, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    modal_json(f, capsys)
    (entry,) = entries(store)
    victim = tmp_path / "victim.txt"
    victim.write_text("the user's file")
    entry.unlink()
    entry.symlink_to(victim)  # the entry name now points at a user's file
    modal_json(f, capsys)  # a miss: writes a new entry
    assert victim.read_text() == "the user's file"
    assert entry.is_file() and not entry.is_symlink()


def test_clean_up_removes_only_its_own_files(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("ELI_VIB_CACHE_DIR", str(tmp_path))
    monkeypatch.chdir(tmp_path)
    users = [tmp_path / f"data-{i:03d}.json" for i in range(520)]
    for u in users:
        u.write_text("{}")
    stale = [tmp_path / f"{i:064x}.json" for i in range(cache.MAX_ENTRIES + 20)]
    for s in stale:
        s.write_text("{}")
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    modal_json(f, capsys)
    assert all(u.exists() for u in users)
    assert len(entries(tmp_path)) == cache.MAX_ENTRIES


def test_a_folder_others_can_write_is_not_used(tmp_path, store, capsys, monkeypatch):
    store.mkdir(mode=0o700)
    os.chmod(store, 0o777)
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    _, err = modal_json(f, capsys)
    assert err == (
        f"warning: the cache folder {store} is writable by other users: "
        "running without it\n"
    )
    assert entries(store) == []
    _, err = modal_json(f, capsys)
    assert err == ""  # said once


def test_a_linked_folder_is_not_used(tmp_path, monkeypatch, capsys):
    real = tmp_path / "real"
    real.mkdir(mode=0o700)
    link = tmp_path / "link"
    link.symlink_to(real)
    monkeypatch.setenv("ELI_VIB_CACHE_DIR", str(link))
    monkeypatch.setattr(cache, "_warned", False)
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    _, err = modal_json(f, capsys)
    assert "is not a directory (a link?): running without it" in err
    assert entries(real) == []


def test_a_new_folder_is_private(tmp_path, store, capsys):
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    modal_json(f, capsys)
    assert store.stat().st_mode & 0o777 == 0o700
    (entry,) = entries(store)
    assert entry.stat().st_mode & 0o777 == 0o600


def test_check_is_served_and_sees_a_changed_spectrum(tmp_path, store, capsys):
    import shutil

    shutil.copy(ROOT / "configs" / "ground-site.csv", tmp_path)
    limits = tmp_path / "l.yaml"
    limits.write_text(
        "response:\n  - {point: laser_head, ground: {spectrum: ground-site.csv}, criterion: VC-C}\n"
    )
    args = ["check", ELI, "--limits", limits, "--format", "json"]
    code, first, _ = run_cli(args, capsys)
    assert code == 0
    code, second, _ = run_cli(args, capsys)
    assert (code, second) == (0, first)
    csv = tmp_path / "ground-site.csv"
    csv.write_text(csv.read_text().replace("1.4e-06", "9e-03"))  # a noisy site
    code, third, _ = run_cli(args, capsys)
    assert code == 1 and third != first


def _deep(depth: int) -> str:
    return "[" * depth + "]" * depth


@pytest.mark.parametrize("where", ["entry", "body"])
def test_an_entry_of_deeply_nested_json_is_a_miss_and_removed(
    tmp_path, store, capsys, where
):
    # Issue 15: a cache entry rewritten as deeply nested JSON gave "internal
    # error: RecursionError". Nested as the whole entry (json.loads recurses)
    # or as a body with a valid digest (decode recurses): both a plain miss.
    f = tmp_path / "p.yaml"
    f.write_text(PLATE)
    first, _ = modal_json(f, capsys)
    (entry,) = entries(store)
    k = entry.name.removesuffix(".json")
    if where == "entry":
        entry.write_text(_deep(100_000))
    else:
        body = json.dumps({"design": json.loads(_deep(900))})
        entry.write_text(
            json.dumps({"key": k, "digest": cache._digest(k, body), "body": body})
        )
    assert cache.get(k) is None or where == "body"
    if where == "entry":
        assert not entry.exists()  # ours and undecodable: removed
        entry.write_text(_deep(100_000))
    again, err = modal_json(f, capsys)
    assert again == first
    assert "internal error" not in err
    # the bad entry was replaced by a good one
    assert cache.get(k) is not None


def test_decode_turns_any_failure_into_invalid():
    # Any exception inside decoding (recursion, a class given odd fields, an
    # array of the wrong size) is cache.Invalid, which every caller treats as
    # a miss.
    nested: list = []
    for _ in range(5000):
        nested = [nested]
    bad = [
        nested,
        {"__array__": "f", "shape": [2, 2], "data": [1.0]},
        {"__class__": "Design", "system": 3},
        {"__complex__": [1.0]},
    ]
    for data in bad:
        with pytest.raises(cache.Invalid):
            cache.check_design(cache.decode(data))


def test_the_key_changes_with_any_edit_of_a_package_file(tmp_path, monkeypatch):
    # The package is known by its files' paths, sizes and modification times
    # (as CPython knows a source behind its .pyc): an edit of the same size
    # still moves the time; a compiled file or an unrelated one changes nothing.
    pkg = tmp_path / "eli_vib"
    (pkg / "config" / "__pycache__").mkdir(parents=True)
    (pkg / "__init__.py").write_text("x = 1\n")
    (pkg / "config" / "build.py").write_text("y = 2\n")
    monkeypatch.setattr(cache.eli_vib, "__file__", str(pkg / "__init__.py"))

    def digest() -> bytes:
        monkeypatch.setattr(cache, "_package_digest", None)
        return cache.package_digest()

    first = digest()
    assert digest() == first  # the same files: the same key
    assert set(cache.package_files()) == {
        pkg / "__init__.py",
        pkg / "config" / "build.py",
    }
    (pkg / "config" / "__pycache__" / "build.cpython-311.pyc").write_bytes(b"\0")
    (pkg / "config" / "notes.txt").write_text("not a source\n")
    assert digest() == first
    build = pkg / "config" / "build.py"
    stat = build.stat()
    build.write_text("y = 3\n")  # same size, new content
    os.utime(build, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1))
    assert digest() != first
    os.utime(build, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert digest() == first  # the time alone told them apart
    (pkg / "config" / "new.py").write_text("")
    assert digest() != first  # a new module joins the key
