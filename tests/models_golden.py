#!/usr/bin/env python
"""Generator of ``tests/data/models_golden.json``: what the input models accept and say.

The models of :mod:`eli_vib.config.models` (and their validation through
:func:`eli_vib.config.loader.validate`) may be rewritten for speed, but not
change what a user sees. This script records, for a few thousand inputs
made from the seeds of ``tests/fuzz_mutations.py`` (every ``configs/*.yaml``
file, the built-in example, the isolator seeds) and two seeds of its own (the
``simulate:``, ``random:`` and ``seismic:`` sections), each mutated one node
at a time, what the validation gives:

* an invalid input: its error lines, whole (file, line, column, field path,
  message, in their order);
* a valid one: a digest of the validated model's ``repr`` (every field's
  value and every nested model's class).

It also records both JSON Schemas (``eli-vib schema``, ``schema --limits``).
``tests/test_models_golden.py`` regenerates the same and compares. The file
was written by the code before the models were made cheaper to import
(837bdf3, pydantic 2.14.4)::

    python tests/models_golden.py > tests/data/models_golden.json

The script relies on :mod:`eli_vib.config` (loader, models, schema, catalog)
and on the seeds of ``tests/fuzz_mutations.py`` only.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import fuzz_mutations  # noqa: E402  (the seeds; the folder is put on the path above)

from eli_vib.config import loader, models  # noqa: E402
from eli_vib.config.catalog import CatalogFile  # noqa: E402
from eli_vib.config.loader import Document  # noqa: E402
from eli_vib.config.schema import json_schema  # noqa: E402
from eli_vib.errors import InputError  # noqa: E402

Loc = tuple[Any, ...]

SECTIONS_SEED = """\
name: sections
body: {mass: 1000.0, radii_of_gyration: {x: 0.5, y: 0.6, z: 0.7}}
supports:
  symmetric:
    a: 0.5
    b: 0.4
    h: 0.3
    stiffness: {x: 1.0e5, y: 1.0e5, z: 2.0e5}
    damping: {x: 10.0, y: 10.0, z: 20.0}
points: {p: [0.1, 0.2, 0.3]}
damping: {ratio: [0.01, 0.02, 0.03, 0.04, 0.05, 0.06]}
excitations:
  - {kind: unbalance, axis: z, balance_grade: G6.3, rotor_mass: 20.0,
     speed_rpm: [600.0, 1500.0], point: p}
  - {torque: Mz, amplitude: 5.0, frequency_hz: 12.0}
  - {base: phi_x, base_input: acceleration, phase: 30.0}
simulate:
  initial: {displacement: {Z: 0.01, phi_x: 1.0e-3}, velocity: {X: 0.1}}
  ground:
    - {file: rec.AT2, axis: X, scale: 2.0, units: g}
  pulse: {shape: half-sine, force: Fz, amplitude: 100.0, duration: 0.01, at: p}
  duration: 10.0
  dt: 0.01
random:
  inputs:
    - {axis: Z, psd: {table: [[1.0, 1.0e-6], [100.0, 1.0e-6]], units: g2/Hz}}
    - {force: z, at: [0.0, 0.1, 0.0], psd: {file: f.csv, units: N2/Hz}}
  duration: 3600.0
seismic:
  spectrum: {code: EC8, type: 1, ground: B, ag: 0.25g, importance: 1.2, S: 1.2,
             TB: 0.15, TC: 0.5, TD: 2.0}
  directions: [X, Z]
  combination: SRSS
  directional: 100-30
  damping: 0.05
gravity_stiffness: false
atmosphere: 100000.0
"""
RECORD_SEED = """\
body: {mass: 500.0, inertia: {xx: 50.0, yy: 60.0, zz: 70.0, xy: 1.0}}
supports:
  - {name: a, position: [0.5, 0.5, -0.2], stiffness: {x: 1.0e5, y: 1.0e5, z: 1.0e5},
     rotational_stiffness: {z: 10.0}, orientation: [0.0, 0.0, 45.0],
     load_rating: {min: 100.0, max: 5000.0}}
  - {position: [-0.5, 0.5, -0.2], stiffness: {x: 1.0e5, y: 1.0e5, z: 1.0e5}}
  - {position: [0.0, -0.5, -0.2], stiffness: {x: 1.0e5, y: 1.0e5, z: 1.0e5}}
damping: {loss_factor: 0.1}
seismic:
  spectrum: {code: record, file: rec.AT2, units: m/s2}
"""
EXTRA_SEEDS = {"sections.yaml": SECTIONS_SEED, "record.yaml": RECORD_SEED}

VALUES: tuple[Any, ...] = ("x", "1%", -1, 0, 1e300, True, None, [], {})
"""What each node is replaced by, in turn."""


def _nodes(data: Any, path: Loc = ()) -> Iterator[Loc]:
    yield path
    if isinstance(data, dict):
        for k, v in data.items():
            yield from _nodes(v, (*path, k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _nodes(v, (*path, i))


def _get(data: Any, path: Loc) -> Any:
    for p in path:
        data = data[p]
    return data


def mutations(data: Any) -> Iterator[tuple[str, Loc, Any]]:
    """``(label, mutated path, data)``: a node replaced, a key dropped, renamed, added."""
    yield "seed", (), data
    for path in _nodes(data):
        where = "/".join(map(str, path))
        node = _get(data, path)
        if path:
            for value in VALUES:
                out = copy.deepcopy(data)
                _get(out, path[:-1])[path[-1]] = value
                yield f"{where}={value!r}", path, out
        if isinstance(node, dict):
            for key in node:
                out = copy.deepcopy(data)
                del _get(out, path)[key]
                yield f"{where}/-{key}", (*path, key), out
                out = copy.deepcopy(data)
                parent = _get(out, path)
                parent[str(key)[:-1] or "k"] = parent.pop(key)
                yield f"{where}/{key}->{str(key)[:-1]}", (*path, key), out
            out = copy.deepcopy(data)
            _get(out, path)["zz_unknown"] = 1
            yield f"{where}/+zz_unknown", (*path, "zz_unknown"), out


def _document(seed: Document, path: Loc, data: Any) -> Document:
    """The seed's document with ``data``; no position kept at or under ``path``.

    A changed node has no text of its own: its errors are positioned at the
    nearest ancestor the seed has, and show the value as the loader shows a
    value without source text.
    """
    n = len(path)
    if not path:
        return dataclasses.replace(seed, data=data)
    nodes = {k: v for k, v in seed.nodes.items() if k[:n] != path}
    keys = {k: v for k, v in seed.keys.items() if k[:n] != path}
    return dataclasses.replace(seed, data=data, nodes=nodes, keys=keys)


def outcome(model: Any, doc: Document, base: Loc = ()) -> Any:
    """Error lines of the document against ``model``, or a digest of the model."""
    try:
        value = loader.validate(model, doc, base)
    except InputError as exc:
        return exc.lines
    return "ok " + hashlib.sha256(repr(value).encode()).hexdigest()[:16]


def cases() -> Iterator[tuple[str, str, Any, Document, Loc]]:
    """``(group, label, model, document, base)`` of every recorded input.

    A group is a seed, a model and the first two keys of the mutated path.

    A platform with limits is also validated whole (:class:`Platform`, as
    ``check`` does) where a mutation touches its limits.
    """
    seeds = fuzz_mutations.seeds()
    platforms = {**seeds.platforms, **EXTRA_SEEDS}
    for name, text in sorted(platforms.items()):
        seed = loader.parse_yaml(text, name)
        for label, path, data in mutations(seed.data):
            doc = _document(seed, path, data)
            group = _group(path)
            yield f"{name}|core|{group}", label, models.PlatformCore, doc, ()
            if path[:1] == ("limits",) or (label == "seed" and "limits" in data):
                yield f"{name}|full|{group}", label, models.Platform, doc, ()
    limits_files = {
        **seeds.limits,
        "mounts-catalog.yaml": (
            fuzz_mutations.CONFIGS / "mounts-catalog.yaml"
        ).read_text(encoding="utf-8"),
    }
    for name, text in sorted(limits_files.items()):
        seed = loader.parse_yaml(text, name)
        for label, path, data in mutations(seed.data):
            doc = _document(seed, path, data)
            group = _group(path)
            if name == "mounts-catalog.yaml":
                yield f"{name}|catalog|{group}", label, CatalogFile, doc, ()
                continue
            base: Loc = (
                ("limits",) if isinstance(data, dict) and "limits" in data else ()
            )
            yield f"{name}|limits|{group}", label, models.Limits, doc, base


def _group(path: Loc) -> str:
    return "/".join(str(p) for p in path[:2] if not isinstance(p, int)) or "-"


def golden(full: bool = False) -> dict[str, Any]:
    """Both schemas and the outcomes of every group of cases.

    A group's outcomes are ``[label, lines or model digest]`` per case; with
    ``full`` they are given whole, else as their number and a digest.
    """
    groups: dict[str, list[Any]] = {}
    for group, label, model, doc, base in cases():
        groups.setdefault(group, []).append([label, outcome(model, doc, base)])
    return {
        "schema": json_schema(),
        "schema_limits": json_schema(limits_file=True),
        "cases": {g: v if full else digest(v) for g, v in groups.items()},
    }


def digest(outcomes: list[Any]) -> str:
    """The number of a group's cases and a digest of their outcomes."""
    text = json.dumps(outcomes, sort_keys=True)
    return f"{len(outcomes)} {hashlib.sha256(text.encode()).hexdigest()[:16]}"


if __name__ == "__main__":
    # --full: every case's lines (to compare two versions when a digest differs)
    # keys in their order: ``eli-vib schema`` prints the schema's in this order
    json.dump(golden("--full" in sys.argv), sys.stdout, indent=0)
    sys.stdout.write("\n")
