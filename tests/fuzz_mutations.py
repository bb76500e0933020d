#!/usr/bin/env python
"""Property-based mutation fuzzer for the eli-vib command line.

Takes the bundled platform and limits files (``configs/*.yaml``), the
built-in example and the isolator seeds of issue 16 (air springs on levelling
valves, elastomer tables, a high centre of mass, ``limits.support_load`` and
``limits.stability``) as seeds, mutates them at the YAML node level (with
mutations aimed at those inputs: ``m_isolator``) and at the byte
level, runs ``eli-vib modal | sweep | check`` *in process* through the only
public entry point, ``eli_vib.cli.main(argv) -> int``, and checks the result
against oracles that the README promises:

* the exit code is 0, 1 or 2, no exception escapes ``main`` and no traceback
  is printed;
* exit 1 only when a design check failed (``check``: the last stderr line is
  ``FAIL: N of M checks failed`` and the JSON verdict agrees);
* on exit 2 every stderr line that reports a problem with an input file is
  positioned, ``FILE:LINE:COL: ...``; ``error: ...`` lines are accepted only
  for real usage problems;
* ``--format json`` output (exit 0/1) parses with :func:`json.loads` and holds
  no ``NaN``/``Infinity`` literals (unbounded is the string ``"inf"``);
* stderr holds no raw control characters other than newline;
* ``modal``'s ``stability`` agrees with its own load factor (stable exactly
  when it exceeds 1) and ``check`` never passes a stability check below 1.

Usage (not collected by pytest: the file is not named ``test_*``)::

    python tests/fuzz_mutations.py --examples 3000 [--seed S]

``tests/test_fuzz.py`` drives the same strategies with hypothesis.

The module relies on nothing in eli-vib but ``eli_vib.cli.main``.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import dataclasses
import functools
import io
import itertools
import json
import math
import os
import random
import re
import shutil
import signal
import sys
import tempfile
import time
import traceback
import warnings
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"
CSV_NAME = "ground-site.csv"
CASE_TIMEOUT_S = 20.0
SIMULATE_SECTION = """
simulate:
  initial: {displacement: {Z: 0.001, phi_x: 1.0e-4}, velocity: {Y: 0.01}}
  pulse: {shape: half-sine, force: Fx, amplitude: 1000, duration: 0.05}
  duration: 0.5
"""
"""Appended to the platform of a ``simulate`` case (a short run)."""
SEISMIC_SECTION = """
seismic:
  spectrum: {code: EC8, type: 1, ground: C, ag: 2.94}
  directions: [X, Y, Z]
  combination: CQC
  directional: SRSS
"""
"""Appended to the platform of a ``seismic`` case that has no section."""
SWEEP_POINTS = "120"  # fewer than the default 1000: same code paths, faster

# --- seeds --------------------------------------------------------------------

# Two seeds built from README snippets, so that mutations reach the file's own
# excitations (``sweep`` without a flag) and embedded ``limits:`` with every
# kind of check (VC curve, inline bands, CSV spectrum, human comfort).
EXCITATIONS_SNIPPET = """\
excitations:
  - {kind: force, direction: z, amplitude: 500, phase: 0, point: motor_bearing}
  - {kind: torque, direction: x, amplitude: 40, phase: 90}
  - {kind: base, direction: Z, amplitude: 1.0e-3, base_input: acceleration}
"""
LIMITS_SNIPPET = """\
limits:
  frequency_hz: {min: 0.8, max: 3.0}
  modes:
    - {mode: 1, min: 0.8}
    - {label: Z, max: 2.0}
  avoid:
    - {name: cooling pump, frequency_hz: 24.5, margin: 0.2}
  separation: {min_ratio: 1.001}
  decoupling: {min_energy: 0.8}
  static: {max_deflection: 0.13, no_tension: true}
  response:
    - point: laser_head
      ground: {curve: VC-A, axes: [x, y, z]}
      criterion: VC-B
      axes: [x, y, z]
    - point: laser_head
      ground:
        bands: {4: {x: 2.0e-6, y: 2.0e-6, z: 5.0e-6}, 5: {x: 2.5e-6, y: 2.5e-6, z: 6.0e-6}}
      criterion: VC-D
    - point: laser_head
      ground: {spectrum: ground-site.csv}
      criterion: VC-C
      method: band-centre
    - point: operator_floor
      excitation: {force: Fz, amplitude: 2000, frequency_hz: 24.5, at: gamma_source}
      human: {weighting: Wk, max_aw: 0.315}
    - point: operator_floor
      excitation: {force: Fz, amplitude: 2000, frequency_hz: 24.5, at: gamma_source}
      human: {weighting: total, max_aw: 0.315}
  support_force:
    - {max: 500.0, band: [20.0, 30.0], excitation: {force: Fz, amplitude: 2000, at: gamma_source}}
  seismic:
    stroke: {max: 0.2}
    displacement: {at: laser_head, max: 0.2}
    acceleration: {at: laser_head, max_g: 1.0}
"""


# Seeds of issue 16 (real isolators): an air-spring table on three levelling
# valves (two isolators slaved), elastomer mounts with stiffness tables, and a
# table whose centre of mass is high (near its stability limit), with the new
# limits (support loads, stability) and a seismic section for the support
# loads, so that mutations reach air, levelling, valves, load_rating, dynamic,
# gravity_stiffness, atmosphere, limits.support_load and limits.stability.
AIR_TABLE_SEED = """\
name: optical table on air isolators
atmosphere: 101325
valves: [A, B, C]
body:
  mass: 900.0
  radii_of_gyration: {x: 0.5, y: 0.7, z: 0.8}
supports:
  - name: iso-1
    position: [0.6, 0.45, -0.25]
    air: {area: 7.9e-3, volume: 2.1e-3, polytropic: 1.4, pendulum_length: 0.18}
    stiffness: {x: 0, y: 0}
    levelling: A
    load_rating: {min: 200, max: 4000}
  - name: iso-2
    position: [0.6, -0.45, -0.25]
    air: {area: 7.9e-3, volume: 2.1e-3, polytropic: 1.4, pendulum_length: 0.18}
    levelling: B
    load_rating: {min: 200, max: 4000}
  - name: iso-3
    position: [-0.6, 0.45, -0.25]
    air: {area: 7.9e-3, volume: 2.1e-3, polytropic: 1.4, pendulum_length: 0.18}
    levelling: C
    damping: {x: 50, y: 50, z: 300}
  - name: iso-4
    position: [-0.6, -0.45, -0.25]
    air: {area: 7.9e-3, volume: 2.1e-3, polytropic: 1.4}
    stiffness: {x: 2.0e3, y: 2.0e3}
    levelling: C
    damping: {x: 50, y: 50, z: 300}
points:
  optics: [0.3, 0.2, 0.1]
"""
ELASTOMER_SEED = """\
name: pump on rubber mounts
gravity_stiffness: true
body:
  mass: 600.0
  radii_of_gyration: {x: 0.4, y: 0.6, z: 0.65}
supports:
  - name: m1
    position: [0.5, 0.35, -0.3]
    stiffness: {x: 4.0e5, y: 4.0e5, z: 1.2e6}
    dynamic: [[1, 1.2, 0.08], [10, 1.45, 0.12], [100, 1.8, 0.18]]
    load_rating: {max: 3000}
  - name: m2
    position: [0.5, -0.35, -0.3]
    stiffness: {x: 4.0e5, y: 4.0e5, z: 1.2e6}
    dynamic: [[1, 1.2, 0.08], [10, 1.45, 0.12], [100, 1.8, 0.18]]
  - name: m3
    position: [-0.5, 0.35, -0.3]
    stiffness: {x: 4.0e5, y: 4.0e5, z: 1.2e6}
    dynamic:
      z: [[2, 1.3, 0.1], [50, 1.7, 0.15]]
      x: [[2, 1.1, 0.05], [50, 1.3, 0.07]]
  - name: m4
    position: [-0.5, -0.35, -0.3]
    stiffness: {x: 4.0e5, y: 4.0e5, z: 1.2e6}
    rotational_stiffness: {x: 0, y: 0, z: 100}
    dynamic: {z: [[2, 1.3, 0.1], [50, 1.7, 0.15]]}
points:
  bearing: [0.3, 0.1, 0.25]
"""
TALL_TABLE_SEED = """\
name: tall table near its stability limit
gravity_stiffness: true
body:
  mass: 1200.0
  radii_of_gyration: {x: 0.5, y: 0.8, z: 0.9}
supports:
  symmetric:
    a: 0.9
    b: 0.3
    h: 1.0
    stiffness: {x: 2.0e4, y: 2.0e4, z: 3.6e4}
    damping: {x: 100, y: 100, z: 400}
points:
  top: [0.0, 0.0, 0.8]
"""
ISOLATOR_LIMITS_SNIPPET = """\
seismic:
  spectrum: {code: EC8, type: 1, ground: C, ag: 2.94}
  directions: [X, Y, Z]
limits:
  frequency_hz: {min: 0.3, max: 30.0}
  static: {max_deflection: 0.05, no_tension: true}
  stability: {min_load_factor: 1.5}
  support_load:
    - {min: 0}
    - {max: 5000, support: iso-1, axis: z}
    - {max: 3500, min: 100}
    - {max: 6000, at_hz: 12.0, excitation: {force: Fz, amplitude: 200, at: [0.1, 0.1, 0.1]}}
    - {max: 6000, band: [2.0, 40.0], excitation: {force: Fx, amplitude: 100}}
"""
TALL_LIMITS_SNIPPET = """\
limits:
  frequency_hz: {min: 0.3}
  stability: {min_load_factor: 1.2}
"""
ISOLATOR_SEEDS = {
    "issue16-air-table.yaml": AIR_TABLE_SEED,
    "issue16-air-limits.yaml": AIR_TABLE_SEED + ISOLATOR_LIMITS_SNIPPET,
    "issue16-elastomer.yaml": ELASTOMER_SEED,
    "issue16-elastomer-limits.yaml": ELASTOMER_SEED
    + ISOLATOR_LIMITS_SNIPPET.replace("support: iso-1", "support: m1"),
    "issue16-tall-table.yaml": TALL_TABLE_SEED + TALL_LIMITS_SNIPPET,
}
"""Platforms of issue 16 (each also reached by the targeted mutations)."""


@dataclass(frozen=True)
class Seeds:
    platforms: dict[str, str]  # name -> YAML text
    limits: dict[str, str]
    with_excitations: tuple[str, ...]
    with_limits: tuple[str, ...]
    csv: bytes


_SEEDS: Seeds | None = None


def example_text() -> str:
    """The built-in example, as ``eli-vib example`` prints it."""
    from eli_vib.cli import main

    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        code = main(["example"])
    if code != 0 or not out.getvalue().strip():
        raise RuntimeError("eli-vib example failed")
    return out.getvalue()


def seeds() -> Seeds:
    """Every ``configs/*.yaml`` file, the built-in example and two README seeds."""
    global _SEEDS
    if _SEEDS is None:
        platforms: dict[str, str] = {}
        limits: dict[str, str] = {}
        for p in sorted(CONFIGS.glob("*.yaml")):
            text = p.read_text(encoding="utf-8")
            (limits if p.name.startswith("limits-") else platforms)[p.name] = text
        platforms["builtin-example.yaml"] = example_text()
        machine = platforms.get("machine-on-mounts.yaml")
        eli = platforms.get("eli-np-platform.yaml", platforms["builtin-example.yaml"])
        if machine is not None:
            platforms["readme-excitations.yaml"] = (
                machine.rstrip("\n") + "\n" + EXCITATIONS_SNIPPET
            )
        platforms["readme-limits.yaml"] = eli.rstrip("\n") + "\n" + LIMITS_SNIPPET
        platforms.update(ISOLATOR_SEEDS)
        with_exc = tuple(n for n, t in platforms.items() if "\nexcitations:" in t)
        with_lim = tuple(n for n, t in platforms.items() if "\nlimits:" in t)
        _SEEDS = Seeds(
            platforms, limits, with_exc, with_lim, (CONFIGS / CSV_NAME).read_bytes()
        )
    return _SEEDS


# --- a source of choices: hypothesis or random ------------------------------


class Draw:
    """Where the mutators get their choices from."""

    def int(self, lo: int, hi: int) -> int:  # inclusive
        raise NotImplementedError

    def choice(self, seq: Sequence[Any]) -> Any:
        return seq[self.int(0, len(seq) - 1)]

    def chance(self, percent: int) -> bool:
        return self.int(0, 99) < percent


class RandomDraw(Draw):
    def __init__(self, rng: random.Random) -> None:
        self.rng = rng

    def int(self, lo: int, hi: int) -> int:
        return self.rng.randint(lo, hi)


class HypothesisDraw(Draw):
    def __init__(self, draw: Callable[[Any], Any]) -> None:
        self.draw = draw

    def int(self, lo: int, hi: int) -> int:
        from hypothesis import strategies as st

        return self.draw(st.integers(lo, hi))


# --- YAML node-level mutations ----------------------------------------------

STR = "tag:yaml.org,2002:str"
MAP = "tag:yaml.org,2002:map"
SEQ = "tag:yaml.org,2002:seq"
_RESOLVER = yaml.resolver.Resolver()
_NUMBER = re.compile(r"^[-+]?(\d[\d_]*\.?\d*|\.\d+)([eE][-+]?\d+)?$")

EXTREME_NUMBERS = [
    "0", "-1", "1e-320", "4.9e-324", "2.2e-308", "1e300", "1e308", "1.8e308",
    "-1e300", "-0.0", "-0", ".nan", ".NaN", ".inf", "-.inf", "+.inf", "1e999",
    "123456789012345678901234567890", "-99999999999999999999999999999999999",
    "9" * 400, "1e-30", "1e30", "1e-15", "0.000000001", "-1e-320",
]  # fmt: skip
YAML11_FORMS = [
    "0750", "090", "0o10", "0x1F", "-0x1F", "0b101", "2:30:00", "1:20", "1_000",
    "1_0.5", "yes", "no", "on", "off", "y", "n", "Yes", "NO", "True", "FALSE",
    "~", "null", "Null", "", "1.", ".5", "+12", "1e5", "1E+5", "1.0e-3", "=",
    "2001-12-14", "2001-12-14t21:59:43.10-05:00", "0.", "+.5", "-.5e3",
]  # fmt: skip
TAGGED = [
    ("int", "0.2"), ("int", "z"), ("float", "z"), ("float", "1e5"), ("bool", "maybe"),
    ("bool", "yes"), ("null", "x"), ("timestamp", "x"), ("timestamp", "2001-12-14"),
    ("binary", "aGVsbG8="), ("binary", "not base64!"), ("str", "5"),
    ("python/object:os.system", "ls"), ("python/name:os.system", ""),
    ("python/object/apply:os.system", "ls"), ("python/tuple", "x"), ("merge", "<<"),
    ("value", "="), ("set", "x"), ("omap", "x"), ("int", "9" * 5000),
]  # fmt: skip
COLLECTION_TAGS = [
    "set",
    "omap",
    "pairs",
    "python/tuple",
    "python/object/apply:os.system",
]
CONTROL_STRINGS = [
    "\x1b[31mred\x1b[0m", "a\tb", "a\rb", "a\x00b", "bell\x07", "back\x08space",
    "two\nlines", "a\u2028b", "a\x85b", "\u202eevil", "zero\u200bwidth", "\x7fdel",
    "tab\tand\x0bvt", "\x1b]0;title\x07", "ünïcødé", "\ufeffbom",
]  # fmt: skip
RAW_INJECTIONS = [
    "*undefined_alias", "&dangling", "!!python/object/apply:os.system [echo]",
    "{", "[1, 2", '"unterminated', "a: b: c", "'it''s", "!<tag:yaml.org,2002:int> 5",
    "\t5", "5\t# tab before comment", "@reserved", "`backtick", "%", "? complex",
    "!local 5", "!!str", "!!map {}", "!!seq []", "- 1", "[1, [2, [3]]]", "{a: 1, a: 2}",
    "[&x 1, *x]", "!!float", "|\n  block", "*", "&",
]  # fmt: skip


def plain(value: str) -> yaml.ScalarNode:
    """A scalar written plain when YAML allows (tag as a YAML 1.1 reader sees it)."""
    tag = _RESOLVER.resolve(yaml.ScalarNode, value, (True, False))
    return yaml.ScalarNode(tag, value)


def quoted(value: str) -> yaml.ScalarNode:
    return yaml.ScalarNode(STR, value, style='"')


def tagged(tag: str, value: str) -> yaml.ScalarNode:
    return yaml.ScalarNode("tag:yaml.org,2002:" + tag, value)


@dataclass
class Slot:
    """Where a node sits: in a mapping (key or value of pair i) or a sequence."""

    parent: yaml.Node | None
    index: int
    role: str  # "root", "key", "value", "item"
    node: yaml.Node
    depth: int


class Tree:
    """A composed YAML document and the raw text to put in for placeholders."""

    def __init__(self, text: str) -> None:
        self.root = yaml.compose(text, Loader=yaml.SafeLoader)
        if self.root is None:
            self.root = yaml.MappingNode(MAP, [])
        self.raw: dict[str, str] = {}

    def slots(self) -> list[Slot]:
        out: list[Slot] = []
        seen: set[int] = set()

        def walk(node: yaml.Node, slot: Slot) -> None:
            out.append(slot)
            if id(node) in seen:  # an alias: do not descend twice
                return
            seen.add(id(node))
            if isinstance(node, yaml.MappingNode):
                for i, (k, v) in enumerate(node.value):
                    walk(k, Slot(node, i, "key", k, slot.depth + 1))
                    walk(v, Slot(node, i, "value", v, slot.depth + 1))
            elif isinstance(node, yaml.SequenceNode):
                for i, v in enumerate(node.value):
                    walk(v, Slot(node, i, "item", v, slot.depth + 1))

        walk(self.root, Slot(None, 0, "root", self.root, 0))
        return out

    def replace(self, slot: Slot, new: yaml.Node) -> None:
        if slot.role == "root":
            self.root = new
        elif slot.role == "item":
            slot.parent.value[slot.index] = new
        else:
            k, v = slot.parent.value[slot.index]
            slot.parent.value[slot.index] = (new, v) if slot.role == "key" else (k, new)

    def raw_node(self, text: str) -> yaml.ScalarNode:
        """A placeholder scalar that becomes ``text`` verbatim in the output."""
        token = f"FUZZRAW{len(self.raw)}X"
        self.raw[token] = text
        return yaml.ScalarNode(STR, token)

    def dump(self) -> str:
        text = yaml.serialize(
            self.root, Dumper=yaml.SafeDumper, allow_unicode=True, width=1 << 20
        )
        for token, raw in self.raw.items():
            text = text.replace(token, raw)
        return text


def _pick(d: Draw, slots: list[Slot], pred: Callable[[Slot], bool]) -> Slot | None:
    cands = [s for s in slots if pred(s)]
    return d.choice(cands) if cands else None


def _is_scalar_value(s: Slot) -> bool:
    return isinstance(s.node, yaml.ScalarNode) and s.role in ("value", "item")


def _is_number(s: Slot) -> bool:
    return _is_scalar_value(s) and bool(_NUMBER.match(s.node.value))


def _is_mapping(s: Slot) -> bool:
    return isinstance(s.node, yaml.MappingNode)


def _is_value(s: Slot) -> bool:
    return s.role in ("value", "item")


def m_delete_key(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, lambda s: _is_mapping(s) and len(s.node.value) > 0)
    if s is None:
        return "delete_key: none"
    i = d.int(0, len(s.node.value) - 1)
    key = s.node.value[i][0]
    del s.node.value[i]
    return f"delete_key {getattr(key, 'value', '?')!r}"


def m_duplicate_key(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, lambda s: _is_mapping(s) and len(s.node.value) > 0)
    if s is None:
        return "duplicate_key: none"
    i = d.int(0, len(s.node.value) - 1)
    k, v = s.node.value[i]
    new_v = copy.deepcopy(v) if d.chance(50) else plain(d.choice(EXTREME_NUMBERS))
    at = d.choice([i + 1, len(s.node.value), 0])
    s.node.value.insert(at, (copy.deepcopy(k), new_v))
    return f"duplicate_key {getattr(k, 'value', '?')!r}"


def _swap_value(d: Draw, node: yaml.Node) -> tuple[yaml.Node, str]:
    text = node.value if isinstance(node, yaml.ScalarNode) else "x"
    options: list[tuple[str, Callable[[], yaml.Node]]] = [
        ("string", lambda: quoted(text)),
        ("word", lambda: plain("heavy")),
        ("list", lambda: yaml.SequenceNode(SEQ, [plain(text), plain(text)])),
        ("empty-list", lambda: yaml.SequenceNode(SEQ, [], flow_style=True)),
        ("mapping", lambda: yaml.MappingNode(MAP, [(plain("x"), plain(text))])),
        ("empty-mapping", lambda: yaml.MappingNode(MAP, [], flow_style=True)),
        ("null", lambda: plain("null")),
        ("empty", lambda: plain("")),
        ("bool", lambda: plain(d.choice(["true", "false"]))),
        ("number", lambda: plain(d.choice(["1", "0.5", "3"]))),
    ]
    name, make = d.choice(options)
    return make(), name


def m_type_swap(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, _is_value)
    if s is None:
        return "type_swap: none"
    new, name = _swap_value(d, s.node)
    t.replace(s, new)
    return f"type_swap -> {name}"


def m_extreme_number(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, _is_number) or _pick(d, slots, _is_scalar_value)
    if s is None:
        return "extreme: none"
    value = d.choice(EXTREME_NUMBERS)
    if d.chance(15) and s.node.value.strip("-+"):
        value = "-" + s.node.value.lstrip("-+")  # negate the original
    t.replace(s, plain(value))
    return f"extreme {s.node.value!r} -> {value[:20]!r}"


def m_tag(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, _is_value)
    if s is None:
        return "tag: none"
    if isinstance(s.node, yaml.ScalarNode):
        if d.chance(40):  # the original value, another tag
            tag = d.choice(
                ["int", "float", "str", "bool", "null", "timestamp", "binary"]
            )
            value = s.node.value
        else:
            tag, value = d.choice(TAGGED)
        if d.chance(70) and re.fullmatch(r"[\w.+<=-]*", value):  # plain: !!int 0.2
            t.replace(s, t.raw_node(f"!!{tag} {value}".rstrip()))
        else:  # the emitter quotes it: !!int '0.2'
            t.replace(s, tagged(tag, value))
        return f"tag !!{tag} {value[:20]!r}"
    tag = d.choice(COLLECTION_TAGS)
    new = copy.copy(s.node)
    new.tag = "tag:yaml.org,2002:" + tag
    t.replace(s, new)
    return f"tag !!{tag} on a collection"


def m_alias(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, _is_value)
    if s is None:
        return "alias: none"
    shallower = [x.node for x in slots if _is_mapping(x) and x.depth < s.depth]
    if shallower and d.chance(20):  # may be an ancestor: a recursive alias
        t.replace(s, d.choice(shallower))
        return "alias -> shallower mapping (maybe recursive)"
    target = d.choice([x.node for x in slots if x.role != "key"] or [t.root])
    t.replace(s, target)
    return f"alias -> {type(target).__name__}"


def m_merge(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, _is_mapping)
    if s is None:
        return "merge: none"
    others = [x.node for x in slots if x.role != "key" and x.node is not s.node]
    scalars = [n for n in others if isinstance(n, yaml.ScalarNode)] or [plain("5")]
    seqs = [n for n in others if isinstance(n, yaml.SequenceNode)]
    maps = [n for n in others if isinstance(n, yaml.MappingNode)]
    options: list[tuple[str, Callable[[], yaml.Node]]] = [
        ("scalar", lambda: plain(d.choice(["5", "x", "1e5"]))),
        ("null", lambda: plain("null")),
        ("list-of-scalars", lambda: yaml.SequenceNode(SEQ, [plain("1"), plain("2")])),
        ("alias-scalar", lambda: d.choice(scalars)),
        ("empty-map", lambda: yaml.MappingNode(MAP, [], flow_style=True)),
    ]
    if seqs:
        options.append(("alias-sequence", lambda: d.choice(seqs)))
    if maps:
        options.append(("alias-mapping", lambda: d.choice(maps)))
        options.append(
            (
                "list[map,scalar]",
                lambda: yaml.SequenceNode(SEQ, [d.choice(maps), plain("3")]),
            )
        )
    name, make = d.choice(options)
    pair = (yaml.ScalarNode("tag:yaml.org,2002:merge", "<<"), make())
    s.node.value.insert(d.choice([0, len(s.node.value)]), pair)
    return f"merge << {name}"


def m_yaml11(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, _is_scalar_value)
    if s is None:
        return "yaml11: none"
    form = d.choice(YAML11_FORMS)
    t.replace(s, plain(form))
    return f"yaml11 {form!r}"


def m_long(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, lambda s: isinstance(s.node, yaml.ScalarNode))
    if s is None:
        return "long: none"
    n = d.choice([300, 5000, 100_000])
    value = d.choice(["x" * n, "9" * n, "1." + "0" * n + "1", "a " * (n // 2)])
    t.replace(s, plain(value))
    return f"long {s.role} len={len(value)} {value[:3]!r}..."


def m_control(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, lambda s: isinstance(s.node, yaml.ScalarNode))
    if s is None:
        return "control: none"
    value = d.choice(CONTROL_STRINGS)
    if d.chance(50):
        value = s.node.value + value
    t.replace(s, quoted(value))
    return f"control {s.role} {value[:20]!r}"


def m_rename_key(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(
        d, slots, lambda s: s.role == "key" and isinstance(s.node, yaml.ScalarNode)
    )
    if s is None:
        return "rename_key: none"
    old = s.node.value
    options: list[tuple[str, Callable[[], yaml.Node]]] = [
        ("typo", lambda: plain(old[:-1] if len(old) > 1 else old + "x")),
        ("upper", lambda: plain(old.upper())),
        ("int", lambda: plain("1")),
        ("null", lambda: plain("null")),
        ("bool", lambda: plain("yes")),
        ("float", lambda: plain("1.5")),
        (
            "sequence",
            lambda: yaml.SequenceNode(SEQ, [plain("a"), plain("b")], flow_style=True),
        ),
        (
            "mapping",
            lambda: yaml.MappingNode(MAP, [(plain("a"), plain("1"))], flow_style=True),
        ),
        ("merge-literal", lambda: quoted("<<")),
    ]
    name, make = d.choice(options)
    t.replace(s, make())
    return f"rename_key {old!r} -> {name}"


def m_add_key(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, _is_mapping)
    if s is None:
        return "add_key: none"
    key = d.choice(
        ["extra", "name", "mass", "points", "limits", "excitations", "x", "z"]
    )
    s.node.value.append((plain(key), plain(d.choice(["1", "x", "null", "[1]"]))))
    return f"add_key {key!r}"


def m_sequence(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, lambda s: isinstance(s.node, yaml.SequenceNode))
    if s is None:
        return "sequence: none"
    seq = s.node.value
    op = d.choice(["delete", "duplicate", "empty", "append"])
    if op == "delete" and seq:
        del seq[d.int(0, len(seq) - 1)]
    elif op == "duplicate" and seq:
        i = d.int(0, len(seq) - 1)
        seq.insert(i, copy.deepcopy(seq[i]))
    elif op == "empty":
        seq.clear()
    else:
        seq.append(plain(d.choice(["0", "1e300", "x"])))
    return f"sequence {op}"


def m_raw(t: Tree, d: Draw, slots: list[Slot]) -> str:
    s = _pick(d, slots, _is_value)
    if s is None:
        return "raw: none"
    text = d.choice(RAW_INJECTIONS)
    t.replace(s, t.raw_node(text))
    return f"raw {text!r}"


SCALES = [0.0, -1.0, 1e-12, 1e-6, 1e-3, 0.5, 0.999, 1.001, 2.0, 1e3, 1e6, 1e12, 1e100]


def m_scale_number(t: Tree, d: Draw, slots: list[Slot]) -> str:
    """A plausible edge: the original number times 0, -1, 1e-6, 1e12 ..."""
    s = _pick(d, slots, _is_number)
    if s is None:
        return "scale: none"
    try:
        x = float(s.node.value.replace("_", ""))
    except ValueError:
        return "scale: not a float"
    k = d.choice(SCALES)
    t.replace(s, plain(repr(x * k)))
    return f"scale {s.node.value!r} x {k:g}"


def _values_of(slots: list[Slot], keys: frozenset[str]) -> list[Slot]:
    """Slots of the values of mapping keys named in ``keys``."""
    out = []
    for s in slots:
        if s.role != "value" or not isinstance(s.parent, yaml.MappingNode):
            continue
        k = s.parent.value[s.index][0]
        if isinstance(k, yaml.ScalarNode) and k.value in keys:
            out.append(s)
    return out


ISOLATOR_KEYS = frozenset(
    {"air", "area", "volume", "polytropic", "pendulum_length", "levelling",
     "valves", "load_rating", "dynamic", "gravity_stiffness", "atmosphere",
     "support_load", "stability", "min_load_factor", "min", "max", "support",
     "axis", "stiffness"}
)  # fmt: skip
"""Keys of issue 16 (and the keys next to them) that m_isolator edits."""
AIR_BLOCKS = [
    "{area: 7.9e-3, volume: 2.1e-3}",
    "{area: 7.9e-3, volume: 2.1e-3, polytropic: 1.0, pendulum_length: 0.3}",
    "{area: 0, volume: 2.1e-3}", "{area: 79, volume: 2.1e-3}",
    "{area: 7.9e-3, volume: 2100}", "{area: 7.9e-3, volume: -1}",
    "{area: 7.9e-3, volume: 2.1e-3, polytropic: 2}", "{area: 1e-300, volume: 1e-300}",
    "{area: 7.9e-3}", "{volume: 2.1e-3}", "{}", "[7.9e-3, 2.1e-3]", "true",
    "{area: 7.9e-3, volume: 2.1e-3, pendulum_length: 0}",
    "{area: 7.9e-3, volume: 2.1e-3, pendulum_length: 1e-9}",
    "{area: 5, volume: 1e-6}",
]  # fmt: skip
DYNAMIC_BLOCKS = [
    "[[1, 1.2, 0.1]]", "[[1, 1.2, 0.1], [1, 1.3, 0.1]]", "[[10, 1.2, 0.1], [1, 1.3, 0.1]]",
    "[[0, 1.2, 0.1], [10, 1.3, 0.1]]", "[[-1, 1.2, 0.1], [10, 1.3, 0.1]]",
    "[[1, 0, 0.1], [10, 1.3, 0.1]]", "[[1, -1, 0.1], [10, 1.3, 0.1]]",
    "[[1, 1.2, -0.1], [10, 1.3, 5]]", "[[1, 1.2], [10, 1.3]]", "[[1, 1.2, 0.1, 9]]",
    "[]", "[[]]", "{}", "{q: [[1, 1, 0]]}", "{z: []}", "{x: [[1, 1e300, 0.1]]}",
    "[[1e-300, 1, 0], [1e300, 1e6, 0]]", "[[1, 1e-12, 0.0], [2, 1e12, 0.0]]",
    "{x: [[1, 1.2, 0.1]], y: [[1, 1.2, 0.1]], z: [[1, 1.2, 0.1]]}", "[1, 1.2, 0.1]",
    "[[.nan, 1, 0]]", "[[1, .inf, 0]]",
]  # fmt: skip
RATING_BLOCKS = [
    "{min: 200, max: 4000}", "{min: 4000, max: 200}", "{min: 1e9}", "{max: 1}",
    "{max: 0}", "{min: -5}", "{}", "{min: 100, max: 100}", "{max: 1e300}",
    "[200, 4000]", "{min: 0, max: 2500}",
]  # fmt: skip
SUPPORT_LOAD_BLOCKS = [
    "[{min: 0}]", "[{max: 1}]", "[{min: 1e9}]", "[{max: 5000, support: nowhere}]",
    "[{max: 5000, axis: q}]", "[{max: 5000, axis: x}]", "[{min: 10, max: 5}]",
    "[]", "{min: 0}", "[{}]", "[{max: -1}]", "[{max: .inf}]",
    "[{min: 0, support: iso-3}, {min: 0, support: m2}]", "[{max: 5000, axis: Z}]",
]  # fmt: skip
STABILITY_BLOCKS = [
    "{min_load_factor: 1.5}", "{min_load_factor: 1}", "{min_load_factor: 0.5}",
    "{min_load_factor: 0}", "{min_load_factor: -1}", "{min_load_factor: 1e300}",
    "{min_load_factor: .inf}", "{}", "{min_load_factor: 1e-300}", "true", "[1.5]",
    "{factor: 2}",
]  # fmt: skip


VALVE_NAMES = ["A", "B", "C", "D", "a", "'A '", "''", "1", "null", "[A]", '"A\\u0000"']
VALVE_LISTS = [
    "[A, B, C]", "[A, B]", "[A, B, C, D]", "[A, A, B, C]", "[]", "A",
    "[A, B, C, D, E, F]", "[null]", "['']", "{A: 1}",
]  # fmt: skip
GRAVITY_VALUES = ["true", "false", "yes", "0", "1", "'false'", "null", "[true]"]
ATMOSPHERE_VALUES = [
    "101325", "0", "-1", "1e5", "1e4", "2e5", "1e300", ".nan", "101.325", "1 atm",
    "9999",
]  # fmt: skip
AIR_STIFFNESS = ["{x: 0, y: 0, z: 5e4}", "{z: 1e5}", "{x: 1e3}", "{}"]


def _support_maps(slots: list[Slot]) -> list[yaml.MappingNode]:
    """Mappings with a ``position`` key: the supports of a list."""
    return [
        s.node
        for s in slots
        if isinstance(s.node, yaml.MappingNode)
        and any(
            isinstance(k, yaml.ScalarNode) and k.value == "position"
            for k, _ in s.node.value
        )
    ]


def _set_key(node: yaml.MappingNode, key: str, value: yaml.Node, at: int) -> None:
    """Put ``key: value`` in a mapping (any earlier ``key`` removed)."""
    node.value = [
        kv
        for kv in node.value
        if not (isinstance(kv[0], yaml.ScalarNode) and kv[0].value == key)
    ]
    node.value.insert(min(at, len(node.value)), (plain(key), value))


def m_isolator(t: Tree, d: Draw, slots: list[Slot]) -> str:
    """A change aimed at the inputs of issue 16 (air springs, valves, tables ...)."""

    def replace(keys: set[str], blocks: Sequence[str]) -> str:
        s = _pick(d, _values_of(slots, frozenset(keys)), lambda s: True)
        if s is None:
            return "none"
        block = d.choice(blocks)
        t.replace(s, t.raw_node(block))
        return f"{'/'.join(sorted(keys))} -> {block[:40]}"

    def on_support(key: str, blocks: Sequence[str]) -> str:
        maps = _support_maps(slots)
        if not maps:
            return "no supports list"
        block = d.choice(blocks)
        _set_key(d.choice(maps), key, t.raw_node(block), 1 << 30)
        return f"support + {key}: {block[:40]}"

    def on_top(key: str, values: Sequence[str]) -> str:
        if not isinstance(t.root, yaml.MappingNode):
            return "root not a mapping"
        value = d.choice(values)
        _set_key(t.root, key, t.raw_node(value), d.int(0, len(t.root.value)))
        return f"top {key}: {value[:40]}"

    ops: list[tuple[str, Callable[[], str]]] = [
        ("air", lambda: replace({"air"}, AIR_BLOCKS)),
        ("air+", lambda: on_support("air", AIR_BLOCKS)),
        ("levelling", lambda: replace({"levelling"}, VALVE_NAMES)),
        ("levelling+", lambda: on_support("levelling", ["A", "B", "C", "Z", "iso-1"])),
        ("dynamic", lambda: replace({"dynamic"}, DYNAMIC_BLOCKS)),
        ("dynamic+", lambda: on_support("dynamic", DYNAMIC_BLOCKS)),
        ("rating", lambda: replace({"load_rating"}, RATING_BLOCKS)),
        ("rating+", lambda: on_support("load_rating", RATING_BLOCKS)),
        ("stiffness+", lambda: on_support("stiffness", AIR_STIFFNESS)),
        ("valves", lambda: on_top("valves", VALVE_LISTS)),
        ("gravity", lambda: on_top("gravity_stiffness", GRAVITY_VALUES)),
        ("atmosphere", lambda: on_top("atmosphere", ATMOSPHERE_VALUES)),
        ("support_load", lambda: replace({"support_load"}, SUPPORT_LOAD_BLOCKS)),
        ("stability", lambda: replace({"stability"}, STABILITY_BLOCKS)),
        ("number", lambda: _scale_isolator_number(t, d, slots)),
    ]
    for _ in range(4):  # another op where this one found nothing to change
        name, go = d.choice(ops)
        what = go()
        if not what.startswith(("none", "no ")):
            break
    return f"isolator {name}: {what}"


def _scale_isolator_number(t: Tree, d: Draw, slots: list[Slot]) -> str:
    """A number inside an issue-16 block times an edge factor."""
    inside: list[Slot] = []
    seen: set[int] = set()  # an alias may point back up the tree
    for s in _values_of(slots, ISOLATOR_KEYS):
        stack = [s]
        while stack:
            x = stack.pop()
            if _is_number(x):
                inside.append(x)
            if id(x.node) in seen:
                continue
            seen.add(id(x.node))
            stack += [y for y in slots if y.parent is x.node and _is_value(y)]
    if not inside:
        return "no number"
    s = d.choice(inside)
    try:
        x = float(s.node.value.replace("_", ""))
    except ValueError:
        return "not a float"
    k = d.choice(SCALES)
    t.replace(s, plain(repr(x * k)))
    return f"scale {s.node.value!r} x {k:g}"


GENTLE_MUTATIONS: list[Callable[[Tree, Draw, list[Slot]], str]] = [
    m_scale_number, m_scale_number, m_scale_number, m_extreme_number, m_yaml11,
    m_delete_key, m_sequence, m_duplicate_key, m_isolator, m_isolator,
]  # fmt: skip
NODE_MUTATIONS: list[Callable[[Tree, Draw, list[Slot]], str]] = [
    m_scale_number,
    m_delete_key, m_duplicate_key, m_type_swap, m_extreme_number, m_extreme_number,
    m_tag, m_alias, m_merge, m_yaml11, m_long, m_control, m_rename_key, m_add_key,
    m_sequence, m_raw, m_isolator,
]  # fmt: skip


def mutate_nodes(
    text: str, d: Draw, n: int, pool: Sequence[Callable[..., str]] = NODE_MUTATIONS
) -> tuple[str, list[str]]:
    """Apply ``n`` node-level mutations to YAML text; return text and a log."""
    tree = Tree(text)
    log = []
    for _ in range(n):
        log.append(d.choice(pool)(tree, d, tree.slots()))
    return tree.dump(), log


# --- byte-level mutations -----------------------------------------------------

BAD_UTF8 = [
    b"\xff",
    b"\xc3",
    b"\xc0\xaf",
    b"\xed\xa0\x80",
    b"\xf4\x90\x80\x80",
    b"\x80",
]
CONTROL_BYTES = [
    b"\x07",
    b"\x1b",
    b"\x0c",
    b"\x7f",
    b"\x08",
    b"\r",
    "\u2028".encode(),
    "\u0085".encode(),
]


def _line_spans(data: bytes) -> list[tuple[int, int]]:
    spans, start = [], 0
    for i, b in enumerate(data):
        if b == 10:
            spans.append((start, i + 1))
            start = i + 1
    if start < len(data):
        spans.append((start, len(data)))
    return spans or [(0, 0)]


def mutate_bytes(data: bytes, d: Draw) -> tuple[bytes, str]:
    """One byte-level mutation."""
    op = d.choice(
        ["truncate", "flip", "bom", "bom-middle", "utf16", "crlf", "cr", "nul",
         "bad-utf8", "tab-indent", "tab", "control", "delete-line", "dup-line",
         "swap-lines"]
    )  # fmt: skip
    pos = d.int(0, len(data))
    spans = _line_spans(data)
    if op == "truncate":
        return data[:pos], f"truncate at {pos}"
    if op == "flip" and data:
        p = min(pos, len(data) - 1)
        x = d.int(1, 255)
        return data[:p] + bytes([data[p] ^ x]) + data[
            p + 1 :
        ], f"flip byte {p} ^ {x:#x}"
    if op == "bom":
        return b"\xef\xbb\xbf" + data, "BOM at start"
    if op == "bom-middle":
        return data[:pos] + b"\xef\xbb\xbf" + data[pos:], f"BOM at {pos}"
    if op == "utf16":
        text = data.decode("utf-8", "replace")
        return text.encode(d.choice(["utf-16", "utf-16-le"])), "UTF-16"
    if op == "crlf":
        return data.replace(b"\r\n", b"\n").replace(b"\n", b"\r\n"), "CRLF"
    if op == "cr":
        return data.replace(b"\n", b"\r"), "CR only"
    if op == "nul":
        return data[:pos] + b"\x00" + data[pos:], f"NUL at {pos}"
    if op == "bad-utf8":
        bad = d.choice(BAD_UTF8)
        return data[:pos] + bad + data[pos:], f"invalid UTF-8 {bad!r} at {pos}"
    if op == "tab-indent":
        a, b = d.choice(spans)
        line = data[a:b]
        stripped = line.lstrip(b" ")
        if len(stripped) == len(line):
            return data[:a] + b"\t" + data[a:], "tab at line start"
        return data[:a] + b"\t" + stripped + data[b:], "tab indentation"
    if op == "tab":
        return data[:pos] + b"\t" + data[pos:], f"tab at {pos}"
    if op == "control":
        c = d.choice(CONTROL_BYTES)
        return data[:pos] + c + data[pos:], f"control {c!r} at {pos}"
    if op == "delete-line":
        a, b = d.choice(spans)
        return data[:a] + data[b:], "delete a line"
    if op == "dup-line":
        a, b = d.choice(spans)
        line = data[a:b] if data[a:b].endswith(b"\n") else data[a:b] + b"\n"
        return data[:a] + line + data[a:], "duplicate a line"
    if op == "swap-lines" and len(spans) > 1:
        i = d.int(0, len(spans) - 2)
        (a, b), (c, e) = spans[i], spans[i + 1]
        one, two = data[a:b], data[c:e]
        if not two.endswith(b"\n"):
            two, one = two + b"\n", one.rstrip(b"\n")
        return data[:a] + two + one + data[e:], "swap two lines"
    return data, f"{op}: no-op"


def mutate(text: str, d: Draw) -> tuple[bytes, list[str], bytes]:
    """Node-level then byte-level mutations of one YAML file (at least one).

    A third of the cases are gentle (one or two number-ish changes, no byte
    damage), so that many files still validate and reach the solver and the
    checks, where a wrong verdict would hide. Also returns the text to
    compare with for a diff: the seed, re-serialised if nodes were mutated.
    """
    gentle = d.chance(35)
    n_node = d.int(1, 2) if gentle else d.int(0, 3)
    n_byte = 0 if gentle else d.int(0 if n_node else 1, 2)
    log: list[str] = ["gentle"] if gentle else []
    baseline = text.encode()
    if n_node:
        baseline = Tree(text).dump().encode()
        text, more = mutate_nodes(
            text, d, n_node, GENTLE_MUTATIONS if gentle else NODE_MUTATIONS
        )
        log += more
    data = text.encode("utf-8", "surrogatepass")
    for _ in range(n_byte):
        data, what = mutate_bytes(data, d)
        log.append(what)
    return data, log, baseline


# --- cases ----------------------------------------------------------------------


@dataclass
class Case:
    """One run: the command line (``{dir}`` is the temp dir) and the files."""

    command: (
        str  # modal | sweep-force | sweep-own | check | simulate | seismic | spectrum
    )
    argv: list[str]
    files: dict[str, bytes]
    mutated: str  # which file was mutated
    log: list[str] = field(default_factory=list)
    original: bytes = b""  # the mutated file before mutation (the seed)
    outputs: list[tuple[str, str]] = field(default_factory=list)  # (option, name)
    timeout: float = CASE_TIMEOUT_S

    def shell(self) -> str:
        return "eli-vib " + " ".join(a.replace("{dir}/", "") for a in self.argv)


PLATFORM = "platform.yaml"
LIMITS = "limits.yaml"

# Ground records for ``spectrum`` (issue 15: a huge DT or huge values printed
# nan): 50 samples of a decaying sine, as CSV and as PEER .AT2.
_REC_VALUES = [
    f"{0.2 * math.exp(-0.05 * k) * math.sin(0.7 * k):.6f}" for k in range(50)
]
RECORD_SEEDS = {
    "rec.csv": (
        "time,acc (g)\n"
        + "".join(f"{0.01 * k:.2f},{v}\n" for k, v in enumerate(_REC_VALUES))
    ).encode(),
    "rec.AT2": (
        "PEER NGA STRONG MOTION DATABASE RECORD\n"
        "Fuzz, 1/1/2000, Station, 000\n"
        "ACCELERATION TIME SERIES IN UNITS OF G\n"
        "NPTS=   50, DT=   .0100 SEC\n"
        + "".join(" ".join(_REC_VALUES[i : i + 5]) + "\n" for i in range(0, 50, 5))
    ).encode(),
}
RECORD_EXTREMES = [
    "1e300", "-1e300", "1e-300", "nan", "inf", "-inf", "1e400", "1e200", "0",
    "-0", "1e6", "1e-9", "5e-324", "1e20",
]  # fmt: skip
"""Numbers a record's step or values may be replaced by."""


def mutate_record(data: bytes, d: Draw) -> tuple[bytes, list[str]]:
    """A record with one or two numbers made extreme, or its bytes damaged."""
    log: list[str] = []
    for _ in range(d.int(1, 2)):
        numbers = list(re.finditer(rb"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", data))
        if numbers and d.chance(70):
            m = d.choice(numbers)
            new = d.choice(RECORD_EXTREMES)
            data = data[: m.start()] + new.encode() + data[m.end() :]
            log.append(f"number {m.group().decode()!r} -> {new}")
        else:
            data, what = mutate_bytes(data, d)
            log.append(what)
    return data, log


def make_case(d: Draw, command: str | None = None) -> Case:
    """Draw a command (unless given), its seed files and a mutation of one of them."""
    s = seeds()
    command = command or d.choice(
        ["modal", "sweep-force", "sweep-own", "check", "check", "simulate", "seismic",
         "spectrum"]
    )  # fmt: skip
    if command == "spectrum":
        rec = d.choice(sorted(RECORD_SEEDS))
        data, log = mutate_record(RECORD_SEEDS[rec], d)
        argv = [
            "spectrum",
            "{dir}/" + rec,
            "--periods",
            "0.05:2:12",
            "--format",
            "json",
        ]
        return Case(
            "spectrum", argv, {rec: data}, rec, [f"seed {rec}", *log], RECORD_SEEDS[rec]
        )
    if command == "sweep-own" and not s.with_excitations:
        command = "sweep-force"
    p = "{dir}/" + PLATFORM
    files: dict[str, bytes] = {}
    if command == "modal":
        seed = d.choice(sorted(s.platforms))
        argv = ["modal", p, "--format", "json"]
        if d.chance(20):  # the derivatives too (gravity, air springs, tables)
            argv.append("--sensitivity")
    elif command == "sweep-force":
        seed = d.choice(sorted(s.platforms))
        argv = [
            "sweep",
            p,
            "--force",
            "Fz",
            "--format",
            "json",
            "--points",
            SWEEP_POINTS,
        ]
    elif command == "sweep-own":
        seed = d.choice(s.with_excitations)
        argv = ["sweep", p, "--format", "json", "--points", SWEEP_POINTS]
    elif command == "simulate":
        seed = d.choice(sorted(s.platforms))
        argv = ["simulate", p, "--format", "json"]
    elif command == "seismic":
        seed = d.choice(sorted(s.platforms))
        argv = ["seismic", p, "--format", "json"]
    else:
        embedded = bool(s.with_limits) and d.chance(30)
        if embedded:
            seed = d.choice(s.with_limits)
            argv = ["check", p, "--format", "json"]
        else:
            seed = d.choice([n for n in sorted(s.platforms) if n not in s.with_limits])
            lim = d.choice(sorted(s.limits))
            files[LIMITS] = s.limits[lim].encode()
            argv = ["check", p, "--limits", "{dir}/" + LIMITS, "--format", "json"]
    files[PLATFORM] = s.platforms[seed].encode()
    if command == "simulate":  # the section goes in first, to be mutated too
        files[PLATFORM] += SIMULATE_SECTION.encode()
    if command == "seismic" and b"\nseismic:" not in files[PLATFORM]:
        files[PLATFORM] += SEISMIC_SECTION.encode()
    originals = dict(files)
    targets = [PLATFORM] + ([LIMITS] if LIMITS in files else [])
    target = d.choice(targets)
    if command == "check" and d.chance(5):
        target = CSV_NAME
        files[CSV_NAME] = originals[CSV_NAME] = s.csv
    if target == CSV_NAME:
        data = s.csv
        log = []
        for _ in range(d.int(1, 2)):
            data, what = mutate_bytes(data, d)
            log.append(what)
        files[CSV_NAME] = data
        seed_name = CSV_NAME
    else:
        data, log, originals[target] = mutate(files[target].decode(), d)
        files[target] = data
        seed_name = seed if target == PLATFORM else lim
    return Case(
        command, argv, files, target, [f"seed {seed_name}", *log], originals[target]
    )


def cases():  # -> hypothesis SearchStrategy[Case]
    """Hypothesis strategy of mutated CLI runs."""
    from hypothesis import strategies as st

    @st.composite
    def _cases(draw: Callable[[Any], Any]) -> Case:
        return make_case(HypothesisDraw(draw))

    return _cases()


# --- issues 17 and 18: random, report, pictures, tune and study flags ----------------
#
# Cases of the commands and flags that issues 17 (pictures, `report`) and 18
# (`random`, `limits.response[*].ground: {psd: ...}`, `tune --constraint` and
# factors, `study --per-index`, correlated tolerances) added, with mutations
# aimed at their inputs: PSD tables and CSV files, the `random:` section, the
# `-o` of `report` (inputs, foreign files, bad suffixes), `--plot` names.

PSD_NAME = "floor.csv"
PSD_SEED = (CONFIGS / "floor-psd.csv").read_bytes()
REPORT_NAME = "review.html"
PLOT_NAME = "fig.png"
RANDOM_SECTION = """
random:
  duration: 600
  inputs:
    - axis: Z
      psd: {file: floor.csv}
    - axis: X
      psd: {table: [[5, 1.0e-6], [20, 4.0e-6], [80, 4.0e-6], [200, 1.0e-6]], units: g2/Hz}
    - force: z
      at: [0.1, 0.1, 0.1]
      psd: {table: [[10, 25.0], [100, 25.0]], units: N2/Hz}
"""
"""Appended to a damped platform of a ``random`` case that reads its section."""
PSD_LIMITS = """\
limits:
  frequency_hz: {min: 0.5}
  response:
    - point: POINT
      ground: {psd: {file: floor.csv}, axes: [z]}
      criterion: VC-C
    - point: POINT
      ground: {psd: {table: [[1, 1.0e-8], [10, 1.0e-7], [100, 1.0e-7]], units: g2/Hz}, axes: [x, y]}
      criterion: VC-A
"""
"""Limits with floor PSDs (check, report) for a platform with that point."""
DAMPED = {  # seed name -> a named point of it
    "optical-table-air.yaml": "laser",
    "machine-on-mounts.yaml": "motor_bearing",
    "eli-np-platform.yaml": "laser_head",
    "issue16-air-table.yaml": "optics",
    "machine-unbalance.yaml": None,
}
PSD_HEADERS = [
    b"frequency [Hz],psd [g2/Hz]", b"f,psd", b"f,psd [g/Hz]", b"f,psd [N2/Hz]",
    b"f,psd [(m/s2)2/Hz]", b"f,psd [m2/s4/Hz]", b"f,psd [G2/HZ]", b"f,psd [m/s2]",
    b"f;psd [g2/Hz]", b"f,psd [g2/Hz],extra", b"", b"1,1e-8", b"f,psd [g2/Hz] [g2/Hz]",
]  # fmt: skip
PSD_NUMBERS = [
    b"-1e-7", b"0", b"-0", b"nan", b"inf", b"-inf", b"1e300", b"1e308", b"1e-300",
    b"5e-324", b"1e-320", b"1e999", b"x", b"", b"1e-8 ", b"0x10", b"1_0", b"1,5",
]  # fmt: skip


def mutate_psd_csv(data: bytes, d: Draw) -> tuple[bytes, list[str]]:
    """A floor PSD CSV with its rows or header made hostile (or bytes damaged)."""
    log: list[str] = []
    for _ in range(d.int(1, 2)):
        lines = data.split(b"\n")
        body = [i for i, ln in enumerate(lines) if i > 0 and ln.strip()]
        op = d.choice(
            ["number", "number", "zero-f", "unsorted", "repeat-f", "one-row",
             "header", "no-header", "drop-column", "blank", "comment", "bytes", "top-f"]
        )  # fmt: skip
        if op == "number" and body:
            i = d.choice(body)
            cells = lines[i].split(b",")
            j = d.int(0, len(cells) - 1)
            cells[j] = d.choice(PSD_NUMBERS)
            lines[i] = b",".join(cells)
            log.append(f"psd row {i + 1} cell {j} -> {cells[j]!r}")
        elif op == "zero-f" and body:
            i = body[0]
            lines[i] = (
                d.choice([b"0", b"-1", b"1e-300"]) + lines[i][lines[i].find(b",") :]
            )
            log.append(f"psd row {i + 1}: frequency 0 or below")
        elif op == "top-f" and body:  # the last row at a huge frequency (still sorted)
            i = body[-1]
            top = d.choice([b"1e300", b"1e20", b"1e9", b"1.7e308"])
            lines[i] = top + lines[i][lines[i].find(b",") :]
            log.append(f"psd row {i + 1}: frequency {top.decode()}")
        elif op == "unsorted" and len(body) > 1:
            a, b = body[0], body[-1]
            lines[a], lines[b] = lines[b], lines[a]
            log.append("psd rows unsorted")
        elif op == "repeat-f" and body:
            i = d.choice(body)
            lines.insert(i + 1, lines[i].split(b",")[0] + b",3e-8")
            log.append(f"psd row {i + 1}: frequency repeated")
        elif op == "one-row" and body:
            lines = [lines[0], lines[body[0]], b""]
            log.append("psd one row")
        elif op == "header":
            lines[0] = d.choice(PSD_HEADERS)
            log.append(f"psd header -> {lines[0]!r}")
        elif op == "no-header":
            lines = lines[1:]
            log.append("psd without header")
        elif op == "drop-column" and body:
            i = d.choice(body)
            lines[i] = lines[i].split(b",")[0]
            log.append(f"psd row {i + 1}: one column")
        elif op == "blank":
            lines.insert(d.int(0, len(lines)), d.choice([b"", b"   ", b","]))
            log.append("psd blank line")
        elif op == "comment":
            lines.insert(d.int(0, len(lines)), b"# survey 2026, \xc3\xbc")
            log.append("psd comment line")
        else:
            data, what = mutate_bytes(data, d)
            log.append(what)
            continue
        data = b"\n".join(lines)
    return data, log


PSD_TABLES = [
    "[[1, 1.0e-6]]", "[[10, 1.0e-6], [1, 1.0e-6]]", "[[1, 1.0e-6], [1, 2.0e-6]]",
    "[[0, 1.0e-6], [10, 1.0e-6]]", "[[-1, 1.0e-6], [10, 1.0e-6]]",
    "[[1, -1.0e-6], [10, 1.0e-6]]", "[[1, .nan], [10, 1.0e-6]]", "[[1, .inf], [10, 1]]",
    "[[1, 1.0e300], [10, 1.0e300]]", "[[1, 1.0e-300], [10, 1.0e-300]]",
    "[[1, 0], [10, 0]]", "[[1, 0], [10, 1.0e-6]]", "[]", "[[]]", "[[1, 2, 3]]",
    "[1, 2]", "[[1.0e-300, 1], [1.0e300, 1]]", "[[1, 1e-6], [10, 1e-6], [5, 1e-6]]",
    "[[x, 1], [2, 1]]", "{}", "[[1, 1e-6], [1.0000000001, 1e-6]]",
    "[[1e-3, 1e-6], [1e6, 1e-6]]", "[[1, 1e308], [2, 1e308]]", "[[1, 1e-6], [1e300, 1e-6]]",
    "[[1, 1e-6], [1e20, 1e-6]]",
]  # fmt: skip
PSD_UNITS = [
    "g2/Hz", "(m/s2)2/Hz", "m2/s4/Hz", "N2/Hz", "g/Hz", "g2", "G2/HZ", "''", "null",
    "[g2/Hz]", "dB", "g^2/Hz",
]  # fmt: skip
PSD_BLOCKS = [
    "{file: floor.csv, table: [[1, 1], [2, 1]]}", "{}", "{units: g2/Hz}", "5",
    "[floor.csv]", "{file: floor.csv, units: N2/Hz}", "{file: floor.csv, units: g2/Hz}",
    "{file: missing.csv}", "{file: ''}", "{file: platform.yaml}", "{file: .}",
    "{file: ground-site.csv, units: g2/Hz}", "{file: floor.csv, unit: g2/Hz}",
]  # fmt: skip
RANDOM_VALUES = {
    "axis": ["X", "Y", "Z", "x", "z", "phi_x", "W", "null", "[Z]"],
    "force": ["x", "z", "X", "Fz", "q", "null"],
    "at": ["nowhere", "laser", "optics", "[0, 0, 0]", "[1e300, 0, 0]", "[0, 0]", "null",
           "motor_bearing", "[.nan, 0, 0]"],
    "duration": ["0", "-1", "1e300", ".inf", ".nan", "1e-9", "600", "x", "1e9", "1e10"],
    "file": ["missing.csv", "''", "floor.csv", "ground-site.csv", "platform.yaml",
             "/dev/null", "../floor.csv", "floor.csv/", "FLOOR.CSV"],
    "axes": ["[z]", "[x, x]", "[]", "[w]", "z", "[x, y, z]", "[Z]"],
    "criterion": ["VC-C", "VC-G", "VC-Q", "NIST-A", "ISO", "null"],
}  # fmt: skip
"""Values m_random puts at keys of the random: section and ground PSDs."""


def m_random(t: Tree, d: Draw, slots: list[Slot]) -> str:
    """A change aimed at issue 18's inputs: PSD tables, units, axes, points."""

    def replace(keys: set[str], blocks: Sequence[str]) -> str:
        s = _pick(d, _values_of(slots, frozenset(keys)), lambda s: True)
        if s is None:
            return "none"
        block = d.choice(blocks)
        t.replace(s, t.raw_node(block))
        return f"{'/'.join(sorted(keys))} -> {block[:40]}"

    def twice() -> str:  # an input (an axis) given twice
        s = _pick(d, _values_of(slots, frozenset({"inputs"})), lambda s: True)
        if s is None or not isinstance(s.node, yaml.SequenceNode) or not s.node.value:
            return "none"
        s.node.value.append(copy.deepcopy(s.node.value[0]))
        return "inputs: the first twice"

    ops: list[tuple[str, Callable[[], str]]] = [
        ("table", lambda: replace({"table"}, PSD_TABLES)),
        ("table", lambda: replace({"table"}, PSD_TABLES)),
        ("units", lambda: replace({"units"}, PSD_UNITS)),
        ("psd", lambda: replace({"psd"}, PSD_BLOCKS)),
        ("twice", twice),
        *[(k, functools.partial(replace, {k}, v)) for k, v in RANDOM_VALUES.items()],
    ]
    for _ in range(4):  # another op where this one found nothing to change
        name, go = d.choice(ops)
        what = go()
        if what != "none":
            break
    return f"random {name}: {what}"


HTML_INJECTIONS = [
    "<script>alert(1)</script>", "<fuzz-b>&amp;</fuzz-b>", "\"><fuzz-img src=http://x.example/a.png>",
    "</title><fuzz-x>", "<fuzz-a href='https://x.example'>x</fuzz-a>", "&lt;fuzz-already&gt; & <",
    "]]><fuzz-cdata/>", "<!--", "<svg onload=alert(1)>",
]  # fmt: skip
"""Texts from the input that the HTML report must show escaped."""


def m_html(t: Tree, d: Draw, slots: list[Slot]) -> str:
    """A name, point or support name that is HTML (the report must escape it)."""
    text = d.choice(HTML_INJECTIONS)
    if d.chance(50) and isinstance(t.root, yaml.MappingNode):
        _set_key(t.root, "name", quoted(text), 0)
        return f"html name {text[:30]!r}"
    s = _pick(d, _values_of(slots, frozenset({"name", "points"})), lambda s: True)
    if s is not None and isinstance(s.node, yaml.MappingNode) and s.node.value:
        s.node.value[0] = (quoted(text), s.node.value[0][1])
        return f"html point name {text[:30]!r}"
    if s is not None and isinstance(s.node, yaml.ScalarNode):
        t.replace(s, quoted(text))
        return f"html value {text[:30]!r}"
    return "html: none"


RANDOM_MUTATIONS: list[Callable[[Tree, Draw, list[Slot]], str]] = [
    m_random, m_random, m_random, m_random, m_scale_number, m_extreme_number,
    m_delete_key, m_sequence, m_type_swap, m_yaml11,
]  # fmt: skip
PLOT_NAMES = [
    "fig.png", "fig.png", "fig.svg", "fig.svg", "fig.pdf", "fig", "fig.PNG",
    "fig.png.txt", "platform.yaml", "nodir/fig.png", ".png", "fig.SVG",
]  # fmt: skip
PLOT_WHAT = {
    "sweep": ["dof", "points", "supports", "modes", ""],
    "simulate": ["dof", "supports", "points", "DOF"],
    "random": ["dof", "points", "supports", "bands"],
}
FOREIGN_PLOT = b"\x89PNG\r\n\x1a\nmy own picture (not drawn by this program)"
FOREIGN_HTML = b"<!DOCTYPE html>\n<html><body>my review notes</body></html>\n"


def _with_plot(d: Draw, case: Case) -> Case:
    """``case`` with ``--plot NAME`` (a good or bad suffix), maybe --plot-what."""
    name = d.choice(PLOT_NAMES)
    if d.chance(10) and "/" not in name and name not in case.files:
        case.files[name] = FOREIGN_PLOT  # a picture of the user's own there already
    i = case.argv.index("--format")  # plot beside the JSON, not instead of it
    extra = ["--plot", "{dir}/" + name]
    base = case.command.split("-")[0]
    if base in PLOT_WHAT and d.chance(40):
        extra += ["--plot-what", d.choice(PLOT_WHAT[base])]
    if base == "sweep" and d.chance(40):
        extra.append("--phase")
    if base == "check" and d.chance(30):
        extra.append("--bands")
    if d.chance(8) and "/" not in name:  # two outputs onto one file
        other = "--junit" if base == "check" and d.chance(50) else "--output"
        extra += [other, "{dir}/" + name]
    case.argv[i:i] = extra
    case.outputs.append(("--plot", name))
    case.timeout = 60.0
    case.log.append("plot " + " ".join(extra).replace("{dir}/", ""))
    return case


def _random_case(d: Draw) -> Case:
    s = seeds()
    seed = d.choice([n for n in DAMPED if n in s.platforms])
    platform = s.platforms[seed]
    files = {PSD_NAME: PSD_SEED}
    section = d.chance(40)
    if section:
        platform = platform.rstrip("\n") + "\n" + RANDOM_SECTION
        argv = ["random", "{dir}/" + PLATFORM, "--format", "json"]
    else:
        argv = ["random", "{dir}/" + PLATFORM, "--psd", "{dir}/" + PSD_NAME]
        if d.chance(30):
            argv += ["--psd-axis", d.choice(["X", "Y", "Z", "z", "phi_x"])]
        if d.chance(20):  # a second PSD: another axis, or the same one twice
            argv += ["--psd", "{dir}/" + PSD_NAME, "--psd-axis", d.choice(["X", "Z"])]
        if d.chance(25):
            argv += ["--psd-units", d.choice([*PSD_UNITS[:7], "g2/Hz,g2/Hz"])]
        if d.chance(10):
            argv += ["--duration", d.choice(["600", "0", "-5", "1e300", "nan", "1e-9"])]
        argv += ["--format", "json"]
    files[PLATFORM] = platform.encode()
    original = files[PLATFORM]
    if (section and d.chance(70)) or (not section and d.chance(25)):
        pool = RANDOM_MUTATIONS if section else GENTLE_MUTATIONS
        baseline = Tree(platform).dump().encode()
        text, log = mutate_nodes(platform, d, d.int(1, 2), pool)
        files[PLATFORM], target, original = (
            text.encode("utf-8", "surrogatepass"),
            PLATFORM,
            baseline,
        )
    else:
        files[PSD_NAME], log = mutate_psd_csv(PSD_SEED, d)
        target, original = PSD_NAME, PSD_SEED
    case = Case("random", argv, files, target, [f"seed {seed}", *log], original)
    return _with_plot(d, case) if d.chance(6) else case


def _psd_check_case(d: Draw) -> Case:
    """``check`` of limits with ``ground: {psd: ...}`` (embedded or --limits)."""
    s = seeds()
    seed = d.choice([n for n, p in DAMPED.items() if p and n in s.platforms])
    limits = PSD_LIMITS.replace("POINT", str(DAMPED[seed]))
    files = {PSD_NAME: PSD_SEED}
    text = s.platforms[seed].split("\nlimits:")[0].rstrip("\n") + "\n"
    if d.chance(50):
        files[PLATFORM] = (text + limits).encode()
        argv, target = ["check", "{dir}/" + PLATFORM, "--format", "json"], PLATFORM
    else:
        files[PLATFORM], files[LIMITS] = text.encode(), limits.encode()
        argv = ["check", "{dir}/" + PLATFORM, "--limits", "{dir}/" + LIMITS]
        argv += ["--format", "json"]
        target = LIMITS
    if d.chance(35):
        files[PSD_NAME], log = mutate_psd_csv(PSD_SEED, d)
        target, original = PSD_NAME, PSD_SEED
    else:
        original = Tree(files[target].decode()).dump().encode()
        new, log = mutate_nodes(
            files[target].decode(), d, d.int(1, 2), RANDOM_MUTATIONS
        )
        files[target] = new.encode("utf-8", "surrogatepass")
    case = Case(
        "check", argv, files, target, [f"seed {seed} + psd limits", *log], original
    )
    return _with_plot(d, case) if d.chance(6) else case


REPORT_OUTPUTS = [
    REPORT_NAME, REPORT_NAME, REPORT_NAME, REPORT_NAME, "review.htm", "review.HTML",
    "review.pdf", "review", PLATFORM, LIMITS, CSV_NAME, "nodir/review.html",
    "review.html/", ".html",
]  # fmt: skip


def _report_case(d: Draw) -> Case:
    """``report`` of a seed (maybe mutated, maybe HTML in its names) to an -o."""
    s = seeds()
    seed = d.choice(sorted(s.platforms))
    files: dict[str, bytes] = {PLATFORM: s.platforms[seed].encode()}
    argv = ["report", "{dir}/" + PLATFORM]
    if d.chance(40) and seed not in s.with_limits:
        lim = d.choice(sorted(s.limits))
        files[LIMITS] = s.limits[lim].encode()
        argv += ["--limits", "{dir}/" + LIMITS]
    out = d.choice(REPORT_OUTPUTS)
    if out == REPORT_NAME and d.chance(15):
        files[REPORT_NAME] = FOREIGN_HTML  # a user's file: never replaced
    argv += ["-o", "{dir}/" + out]
    target = d.choice(sorted(n for n in files if n.endswith(".yaml")))
    text = files[target].decode()
    original = Tree(text).dump().encode()
    if d.chance(35):
        new, log = mutate_nodes(text, d, 1, [m_html])
        files[target] = new.encode()
    elif d.chance(60):
        new, log = mutate_nodes(text, d, d.int(1, 2), GENTLE_MUTATIONS)
        files[target] = new.encode("utf-8", "surrogatepass")
    else:
        files[target], log, original = mutate(text, d)
    case = Case("report", argv, files, target, [f"seed {seed}", *log], original)
    case.outputs.append(("-o", out))
    case.timeout = 90.0
    return case


FREE_SPECS = {
    "machine": [
        "supports[*].stiffness.x=1e5:6e5", "supports[*].stiffness.z*=0.5:2",
        "supports[*].stiffness*=0.5:2", "supports[*].stiffness.y=1e5:6e5",
        "supports[*].stiffness.z*=2:0.5", "supports[*].stiffness.z*=0:2",
        "supports[*].stiffness.z*=-1:2", "supports[*].stiffness.x=6e5:1e5",
        "supports[0].stiffness.x=1e5:6e5", "body.mass=2000:3000", "body.mass*=0.9:1.1",
        "nothing.here=1:2", "supports[*].stiffness.x=1e5", "supports[*].stiffness.x=a:b",
        "supports[*].stiffness.x=nan:inf", "supports[*].name=1:2", "=1:2",
        "supports[*].stiffness.x*=1e-300:1e300",
    ],
    "tall": [
        "supports.symmetric.stiffness.z=2e4:2e5", "supports.symmetric.h=0.5:1.5",
        "supports.symmetric.stiffness*=0.5:2", "supports.symmetric.stiffness.x*=0.5:2",
        "supports.symmetric.a=0:1", "supports.symmetric.stiffness.z=-1:1",
        "supports.symmetric=1:2",
    ],
}  # fmt: skip
CONSTRAINTS = {
    "machine": [
        "supports[*].stiffness.y<=supports[*].stiffness.x",
        "supports[*].stiffness.x>=supports[*].stiffness.y",
        "supports[*].stiffness.x/supports[*].stiffness.y in 0.9:1.1",
        "supports[*].stiffness.x/supports[*].stiffness.y in 5:6",
        "supports[*].stiffness.x/supports[*].stiffness.y in 2:1",
        "supports[*].stiffness.x<=supports[*].stiffness.x",
        "supports[*].stiffness.x<supports[*].stiffness.y",
        "body.mass<=supports[*].stiffness.x", "supports[*].stiffness.z<=body.mass",
        "a<<b", "", "<=", "x in 1:2", "supports[*].stiffness.x/supports[*].stiffness.y in",
        "supports[*].stiffness.x/0 in 1:2", "supports[*].stiffness.x==supports[*].stiffness.y",
        "supports[*].stiffness.x/supports[*].stiffness.y in nan:1",
        "supports[0].stiffness.x<=supports[1].stiffness.x",
    ],
    "tall": [
        "supports.symmetric.stiffness.x<=supports.symmetric.stiffness.z",
        "supports.symmetric.h<=supports.symmetric.stiffness.z",
        "supports.symmetric.stiffness.z/supports.symmetric.h in 1e9:1e10",
        "supports.symmetric.a<=supports.symmetric.b",
    ],
}  # fmt: skip
TOLERANCES = [
    "supports[*].stiffness.z=±10%,common:5%", "supports[*].stiffness.z=±10%",
    "body.mass=normal:5%", "supports[*].stiffness.z=±10%,common:200%",
    "supports[*].stiffness.z=±100%", "body.mass=±10%,common:5%",
    "supports[*].stiffness.z=±-5%", "x=±10%", "supports[*].stiffness.z=normal:5%,common:2%",
    "supports[*].stiffness.z=±10%,common:normal:2%", "supports[*].stiffness.z=±10%,common:",
    "supports[*].stiffness.z=±10%,common:5%,common:5%", "supports[*].stiffness.z=normal:1e6",
    "supports[*].stiffness.z=±10%,common:5", "supports[*].stiffness.z=±50%,common:50%",
    "supports[*].stiffness.x=±nan%", "supports[*].stiffness.z*=±10%",
]  # fmt: skip
VARIES = [
    "supports[*].stiffness.z*=0.5:2:3", "supports[*].stiffness.z=1e5:3e5:3",
    "supports[*].stiffness.z*=0:2:3", "supports[*].stiffness.z*=2:0.5:3",
    "body.mass=2000:3000:1", "supports[*].stiffness.z*=0.5:2:0",
]  # fmt: skip


def _tune_study_case(d: Draw) -> Case:
    """``tune`` with --free and --constraint rules, ``study`` with tolerances."""
    s = seeds()
    family = d.choice(["machine", "machine", "tall"])
    seed = "machine-on-mounts.yaml" if family == "machine" else "tall-table.yaml"
    if seed not in s.platforms:
        seed, family = "issue16-tall-table.yaml", "tall"
    files = {PLATFORM: s.platforms[seed].encode()}
    argv = ["{dir}/" + PLATFORM]
    if family == "machine" and "limits-machine.yaml" in s.limits:
        files[LIMITS] = s.limits["limits-machine.yaml"].encode()
        argv += ["--limits", "{dir}/" + LIMITS]
    if d.chance(55):
        command = "tune"
        frees = FREE_SPECS[family]
        for _ in range(d.int(1, 2)):
            argv += ["--free", frees[0] if d.chance(30) else d.choice(frees)]
        for _ in range(d.int(0, 2)):
            argv += ["--constraint", d.choice(CONSTRAINTS[family])]
    else:
        command = "study"
        if d.chance(70):
            argv += ["--tolerance", d.choice(TOLERANCES), "--samples", "6"]
            if d.chance(30):
                argv += ["--tolerance", d.choice(TOLERANCES)]
        else:
            argv += ["--vary", d.choice(VARIES)]
        if d.chance(50):
            argv.append("--per-index")
    argv = [command, *argv, "--format", "json"]
    if family == "tall":  # symmetric paths: the [*] of a list has no meaning there
        argv = [a.replace("supports[*]", "supports.symmetric") for a in argv]
    log = [f"seed {seed}"]
    original = files[PLATFORM]
    if d.chance(30):
        original = Tree(files[PLATFORM].decode()).dump().encode()
        new, more = mutate_nodes(files[PLATFORM].decode(), d, 1, GENTLE_MUTATIONS)
        files[PLATFORM] = new.encode("utf-8", "surrogatepass")
        log += more
    case = Case(command, argv, files, PLATFORM, log, original)
    case.timeout = 90.0
    return case


UNBALANCE_VALUES = {
    "balance_grade": ["G6.3", "G2.5", "G0.4", "G4000", "G0", "G-1", "6.3", "g6.3", "G",
                      "Gnan", "null", "[G6.3]", "G1e300"],
    "rotor_mass": ["800", "0", "-1", "1e300", ".nan", "1e-300", "1e12"],
    "speed_rpm": ["[300, 1500]", "[1500, 300]", "[0, 1500]", "[-1, 1500]", "[1500]",
                  "[1500, 1500]", "1500", "[]", "[1, 1e300]", "[1e-300, 1]",
                  "[300, 1500, 3000]", "[.nan, 1500]", "[1, 1e7]"],
    "axis": ["x", "y", "z", "X", "w", "null"],
    "direction": ["ccw", "cw", "CCW", "both", "null", "x"],
    "at": ["fan_bearing", "nowhere", "[0, 0, 0]", "[1e300, 0, 0]", "[0, 0]"],
    "kind": ["unbalance", "force", "Unbalance", "imbalance"],
}  # fmt: skip
"""Values m_unbalance puts at the keys of a ``kind: unbalance`` excitation."""
AT_FREQUENCIES = [
    "25", "25,50", "0", "-1", "1e300", "nan", "inf", "", "25,,50", "1e-300", "25,25",
    "5000000", "a", "50,25", " 25", "1e5", "0.001",
]  # fmt: skip


def m_unbalance(t: Tree, d: Draw, slots: list[Slot]) -> str:
    """A change aimed at a rotating unbalance (issue 18's ``kind: unbalance``)."""
    key = d.choice([*UNBALANCE_VALUES, "mass_eccentricity"])
    if key == "mass_eccentricity":  # the other way to give U (alone, or both: refused)
        maps = [
            s.node
            for s in slots
            if isinstance(s.node, yaml.MappingNode)
            and any(
                getattr(k, "value", None) == "balance_grade" for k, _ in s.node.value
            )
        ]
        if not maps:
            return "unbalance: none"
        value = d.choice(["0.03", "0", "-1", "1e300", ".inf"])
        node = d.choice(maps)
        if d.chance(60):
            node.value = [
                kv for kv in node.value
                if getattr(kv[0], "value", None) not in ("balance_grade", "rotor_mass")
            ]  # fmt: skip
        _set_key(node, "mass_eccentricity", t.raw_node(value), 0)
        return f"unbalance mass_eccentricity: {value}"
    s = _pick(d, _values_of(slots, frozenset({key})), lambda s: True)
    if s is None:
        return "unbalance: none"
    value = d.choice(UNBALANCE_VALUES[key])
    t.replace(s, t.raw_node(value))
    return f"unbalance {key} -> {value}"


def _operating_case(d: Draw) -> Case:
    """``sweep --at-hz/--at-rpm`` (operating points) and unbalance run-ups."""
    s = seeds()
    seed = "machine-unbalance.yaml"
    if seed not in s.platforms:
        seed = d.choice(sorted(s.platforms))
    text = s.platforms[seed]
    argv = ["sweep", "{dir}/" + PLATFORM]
    if d.chance(30):
        argv += ["--force", "Fz"]
    if d.chance(65):
        flag = d.choice(["--at-hz", "--at-rpm"])
        argv += [flag, d.choice(AT_FREQUENCIES)]
        if d.chance(10):
            argv += [d.choice(["--at-hz", "--at-rpm"]), "25"]
        command = "sweep-at"
    else:
        argv += ["--points", SWEEP_POINTS]
        command = "sweep-own"
    argv += ["--format", "json"]
    original = Tree(text).dump().encode()
    pool = [m_unbalance, m_unbalance, m_unbalance, m_scale_number, m_delete_key]
    new, log = mutate_nodes(text, d, d.int(0, 2), pool)
    files = {PLATFORM: new.encode("utf-8", "surrogatepass")}
    case = Case(command, argv, files, PLATFORM, [f"seed {seed}", *log], original)
    return _with_plot(d, case) if d.chance(5) else case


def make_case_new(d: Draw) -> Case:
    """A case of a command or flag of issues 17 and 18."""
    kind = d.choice(
        ["random", "random", "random", "psd-check", "psd-check", "report", "tune-study",
         "plot", "operating", "operating"]
    )  # fmt: skip
    if kind == "random":
        return _random_case(d)
    if kind == "psd-check":
        return _psd_check_case(d)
    if kind == "report":
        return _report_case(d)
    if kind == "tune-study":
        return _tune_study_case(d)
    if kind == "operating":
        return _operating_case(d)
    command = d.choice(["modal", "check", "seismic", "sweep-force", "simulate"])
    return _with_plot(d, make_case(d, command))


NEW_SHARE = 45
"""Percent of the runner's cases drawn from make_case_new."""


def make_any_case(d: Draw) -> Case:
    return make_case_new(d) if d.chance(NEW_SHARE) else make_case(d)


def new_cases():  # -> hypothesis SearchStrategy[Case]
    """Hypothesis strategy of the cases of issues 17 and 18."""
    from hypothesis import strategies as st

    @st.composite
    def _cases(draw: Callable[[Any], Any]) -> Case:
        return make_case_new(HypothesisDraw(draw))

    return _cases()


# --- running --------------------------------------------------------------------


class CaseTimeout(BaseException):
    """Raised by the alarm: not an Exception, so the CLI cannot swallow it."""


@dataclass
class Outcome:
    code: int | None
    stdout: str
    stderr: str
    exception: str | None = None  # "Type: message" of an exception escaping main
    traceback: str | None = None
    where: str | None = None  # innermost eli_vib frame of that exception
    timed_out: bool = False
    seconds: float = 0.0
    py_warnings: list[str] = field(default_factory=list)
    workdir: str = ""
    line_counts: dict[str, int] = field(default_factory=dict)
    after: dict[str, bytes | None] = field(default_factory=dict)  # the dir after


def _innermost_project_frame(tb: Any) -> str:
    frames = traceback.extract_tb(tb)
    mine = [f for f in frames if "eli_vib" in f.filename] or frames
    if not mine:
        return "?"
    f = mine[-1]
    return f"{Path(f.filename).stem}.{f.name}"


def _count_lines(data: bytes) -> int:
    text = data.decode("utf-8", "replace")
    yaml_breaks = len(re.findall(r"\r\n|[\r\n\x85\u2028\u2029]", text))
    return max(data.count(b"\n"), yaml_breaks) + 1


def run_case(
    argv: Sequence[str], files: dict[str, bytes], timeout: float = CASE_TIMEOUT_S
) -> Outcome:
    """Run ``eli_vib.cli.main(argv)`` in process on ``files`` in a temp dir.

    ``{dir}`` in ``argv`` is replaced by the temp dir, which also holds a copy
    of ``configs/ground-site.csv`` unless ``files`` gives one.
    """
    from eli_vib.cli import main

    work = tempfile.mkdtemp(prefix="eli-vib-fuzz-")
    saved_env = os.environ.get("ELI_VIB_NO_CACHE")
    os.environ["ELI_VIB_NO_CACHE"] = "1"
    out, err = io.StringIO(), io.StringIO()
    outcome = Outcome(None, "", "", workdir=work)
    try:
        if CSV_NAME not in files:
            shutil.copy(CONFIGS / CSV_NAME, Path(work) / CSV_NAME)
        for name, data in files.items():
            (Path(work) / name).write_bytes(data)
            outcome.line_counts[name] = _count_lines(data)
        args = [a.replace("{dir}", work) for a in argv]
        use_alarm = hasattr(signal, "setitimer") and _main_thread()
        old = None
        if use_alarm:
            old = signal.signal(signal.SIGALRM, _on_alarm)
            signal.setitimer(signal.ITIMER_REAL, timeout)
        t0 = time.perf_counter()
        try:
            with (
                contextlib.redirect_stdout(out),
                contextlib.redirect_stderr(err),
                warnings.catch_warnings(record=True) as caught,
            ):
                warnings.simplefilter("always")
                try:
                    outcome.code = main(args)
                except CaseTimeout:
                    outcome.timed_out = True
                except BaseException as exc:
                    if isinstance(exc, KeyboardInterrupt) and _STOP["stop"]:
                        raise
                    outcome.exception = f"{type(exc).__name__}: {exc}"[:500]
                    outcome.traceback = traceback.format_exc()
                    outcome.where = _innermost_project_frame(exc.__traceback__)
        finally:
            if use_alarm:
                signal.setitimer(signal.ITIMER_REAL, 0)
                signal.signal(signal.SIGALRM, old)
        outcome.seconds = time.perf_counter() - t0
        outcome.py_warnings = [
            f"{w.category.__name__}: {w.message} ({Path(w.filename).name}:{w.lineno})"
            for w in caught
        ]
        outcome.after = _snapshot_dir(Path(work))
    finally:
        if saved_env is None:
            os.environ.pop("ELI_VIB_NO_CACHE", None)
        else:
            os.environ["ELI_VIB_NO_CACHE"] = saved_env
        shutil.rmtree(work, ignore_errors=True)
    outcome.stdout, outcome.stderr = out.getvalue(), err.getvalue()
    return outcome


_STOP = {"stop": False}


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


def _on_alarm(signum: int, frame: Any) -> None:
    raise CaseTimeout()


def _snapshot_dir(work: Path) -> dict[str, bytes | None]:
    """Every entry of the work dir (one level down too): bytes, or None if not a file."""
    out: dict[str, bytes | None] = {}
    for p in sorted(work.rglob("*")):
        if len(p.relative_to(work).parts) > 2:
            continue
        name = p.relative_to(work).as_posix()
        out[name] = p.read_bytes() if p.is_file() and not p.is_symlink() else None
    return out


def execute(case: Case) -> Outcome:
    return run_case(case.argv, case.files, case.timeout)


# --- oracles ----------------------------------------------------------------------

# Usage problems that a well-formed command line can still meet because of the
# file's content but that are about the command (no excitation to sweep).
USAGE_ERRORS = [
    re.compile(r"^error: no excitation: give --torque, --force or --base"),
    # a mutation that cut the simulate: section leaves nothing to run
    re.compile(r"^error: nothing moves the platform: give --ground"),
    # a mutation that cut the seismic spectrum's ag or ground type
    re.compile(r"^error: no design ground acceleration: give --ag"),
    re.compile(r"^error: EC8 needs a ground type"),
    re.compile(r"^error: code (CSV|RECORD) needs a file"),
    # issue 16: sweep, simulate and seismic refuse a platform that tips under
    # its weight (the whole design, no one field: modal and check report it)
    re.compile(r"^error: the platform is statically unstable under its weight"),
    # a flag the design's supports do not allow (modal --sensitivity runs the
    # batched kernel, which has no stiffness tables): about the command
    re.compile(
        r"^error: (study: )?(the batched kernel has no |no frequency-dependent stiff)"
    ),
    re.compile(
        r"^error: --(output|junit|plot|at|from|to|points|amplitude|base-input)\b"
    ),
    # issues 17 and 18: flags of the command line (the fuzzer draws bad ones)
    re.compile(r"^error: (Invalid value for|No such option|Missing option|Got unexp)"),
    re.compile(r"^error: several --psd: give --psd-axis"),
    re.compile(r"^error: give one of --at-hz and --at-rpm"),
    # a mutation that cut the random: section leaves nothing to run
    re.compile(r"^error: no random input: give --psd"),
    # study: a --vary/--tolerance value that makes no platform (--on-invalid)
    re.compile(r"^error: case \d+ \(.*\) makes no platform: "),
    re.compile(r"^error: \d+ --psd but \d+ --psd-(axis|units)"),
]
CHECKS_FAILED = re.compile(r"^FAIL: (\d+) of (\d+) checks failed$")
CONTROL = re.compile(r"[\x00-\x09\x0b-\x1f\x7f\x80-\x9f]")
TRACEBACK = "Traceback (most recent call last)"

SEVERITY = {
    "wrong-verdict": 1,
    "exit1-without-check-failure": 1,
    "bad-exit-code": 1,
    "nonfinite-result-accepted": 1,
    "timeout": 1,
    "wrong-result": 1,
    "yaml11-number-read-silently": 1,
    "false-duplicate-key": 1,
    "overwritten-input": 1,
    "bad-output-accepted": 1,
    "output-missing": 1,
    "output-written-on-usage-error": 1,
    "html-fetches": 1,
    "html-unescaped-input": 1,
    "wrong-output": 2,
    "html-broken-anchor": 2,
    "exception-escaped": 2,
    "internal-error": 2,
    "traceback-in-output": 2,
    "json-invalid": 2,
    "json-nan-infinity-literal": 2,
    "position-out-of-range": 4,
    "unpositioned-content-error": 3,
    "unpositioned-file-message": 3,
    "unprefixed-stderr-line": 3,
    "error-with-exit-0": 3,
    "stderr-control-chars": 4,
    "python-warning": 4,
    "stdout-on-error": 4,
}


def _strip_dir(text: str, outcome: Outcome) -> str:
    return text.replace(outcome.workdir + os.sep, "").replace(outcome.workdir, "")


def _json_constants(text: str) -> tuple[Any, list[str]]:
    found: list[str] = []

    def const(name: str) -> float:
        found.append(name)
        return float(name.replace("Infinity", "inf"))

    return json.loads(text, parse_constant=const), found


def _finite_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


STABILITY_BAND = 1e-9
"""Load factors within this of 1 may be called either stable or not."""


def _load_factor(x: Any) -> float | None:
    if x == "inf":
        return math.inf
    return float(x) if _finite_number(x) else None


def _stability_report(data: Any) -> list[str]:
    """In modal JSON (issue 16): ``stability`` agrees with its own load factor."""
    st = data.get("stability") if isinstance(data, dict) else None
    if st is None:
        return []
    if not isinstance(st, dict) or not isinstance(st.get("stable"), bool):
        return ["wrong-result: modal stability without a true/false 'stable'"]
    # null is documented (docs/gravity.md) for "the weight only stiffens"
    if st.get("load_factor") is None and st["stable"] and not st.get("unstable_modes"):
        return []
    lam = _load_factor(st.get("load_factor"))
    if lam is None or lam < 0:
        return [f"nonfinite-result-accepted: load_factor {st.get('load_factor')!r}"]
    v = []
    if abs(lam - 1) > STABILITY_BAND and st["stable"] is not (lam > 1):
        v.append(f"wrong-result: stable={st['stable']} with load factor {lam:.6g}")
    if st["stable"] and st.get("unstable_modes"):
        v.append("wrong-result: stable but unstable_modes listed")
    if not st["stable"] and not st.get("unstable_modes"):
        v.append("wrong-result: unstable but no unstable_modes")
    return v


def _stability_verdicts(checks: list[Any]) -> list[str]:
    """In check JSON (issue 16): a platform that tips never passes."""
    v = []
    for c in checks:
        if not isinstance(c, dict) or not str(c.get("name", "")).startswith("stabil"):
            continue
        lam = _load_factor(c.get("value"))
        if c.get("passed") and lam is not None and lam < 1 - STABILITY_BAND:
            v.append(f"wrong-verdict: stability check passes at load factor {lam:.6g}")
    return v


def _semantic(case: Case, code: int, data: Any, stderr_lines: list[str]) -> list[str]:
    """Checks of the JSON content: verdict consistent, results finite."""
    v: list[str] = []
    if case.command == "check":
        if not isinstance(data, dict) or not isinstance(data.get("checks"), list):
            return ["wrong-verdict: check JSON without a 'checks' list"]
        checks = data["checks"]
        n_failed = sum(1 for c in checks if not c.get("passed"))
        if data.get("passed") is not (code == 0):
            v.append(f"wrong-verdict: exit {code} but JSON passed={data.get('passed')}")
        if (n_failed == 0) != (code == 0):
            v.append(f"wrong-verdict: exit {code} with {n_failed} failed checks")
        if not checks:
            v.append("wrong-verdict: no checks at all but a verdict")
        summary = data.get("summary") or {}
        if summary.get("failed") not in (None, n_failed):
            v.append("wrong-verdict: summary.failed disagrees with the checks")
        if code == 1:
            last = stderr_lines[-1] if stderr_lines else ""
            m = CHECKS_FAILED.match(last)
            if not m:
                v.append(f"exit1-without-check-failure: last stderr line {last[:80]!r}")
            elif (int(m[1]), int(m[2])) != (n_failed, len(checks)):
                v.append(
                    "wrong-verdict: 'N of M checks failed' disagrees with the JSON"
                )
        for c in checks:
            # "inf" may pass only where larger is better and unbounded is
            # real: a mode infinitely far (relatively) from an avoid frequency.
            unbounded_ok = c.get("kind") in ("avoid", "separation", "stability")
            if c.get("passed") and not (
                _finite_number(c.get("value"))
                or (unbounded_ok and c.get("value") == "inf")
            ):
                v.append(
                    f"nonfinite-result-accepted: check {c.get('kind')} passes with "
                    f"value {c.get('value')!r}"
                )
            margin = c.get("margin")
            if _finite_number(margin) and (
                (c.get("passed") and margin < 0) or (not c.get("passed") and margin > 0)
            ):
                v.append(
                    f"wrong-verdict: check {c.get('kind')} passed={c.get('passed')} "
                    f"with margin {margin:+.3g}"
                )
        v.extend(_stability_verdicts(checks))
    elif case.command == "modal":
        v.extend(_stability_report(data))
        modes = data.get("modes") if isinstance(data, dict) else None
        if not isinstance(modes, list) or len(modes) != 6:
            v.append("nonfinite-result-accepted: modal JSON without 6 modes")
        else:
            for m in modes:
                f = m.get("frequency_hz")
                if not (_finite_number(f) and f >= 0):
                    v.append(f"nonfinite-result-accepted: modal frequency_hz {f!r}")
                    break
                shape = m.get("shape") or {}
                if not all(_finite_number(x) for x in shape.values()):
                    v.append("nonfinite-result-accepted: modal shape not finite")
                    break
            freqs = [m.get("frequency_hz") for m in modes]
            # Inside a cluster of nearly repeated modes (closer than 1e-5) the
            # modes are listed in DOF order, documented: allow that.
            if all(_finite_number(f) for f in freqs) and any(
                b < a * (1 - 1e-5) for a, b in itertools.pairwise(freqs)
            ):
                v.append("wrong-result: modal frequencies not in ascending order")
    elif case.command == "seismic":
        peaks = data.get("peaks") if isinstance(data, dict) else None
        series = (peaks or {}).get("relative_displacement")
        if not isinstance(series, dict) or len(series) != 6:
            v.append("nonfinite-result-accepted: seismic JSON without 6 DOF peaks")
        else:
            values = [p.get("value") for p in series.values()]
            # a free mode the floor moves is unbounded: "inf", never NaN/null
            if not all(x == "inf" or (_finite_number(x) and x >= 0) for x in values):
                v.append("nonfinite-result-accepted: seismic peak not a number")
    elif case.command == "spectrum":
        for key in ("sd_m", "psv_m_s", "psa_m_s2"):
            rows = data.get(key) if isinstance(data, dict) else None
            if not isinstance(rows, list) or not all(
                isinstance(r, list) and r and all(_finite_number(x) for x in r)
                for r in rows
            ):
                v.append(f"nonfinite-result-accepted: spectrum {key} not finite")
                break
    elif case.command == "simulate":
        peaks = data.get("peaks") if isinstance(data, dict) else None
        series = (peaks or {}).get("relative_displacement")
        if not isinstance(series, dict) or len(series) != 6:
            v.append("nonfinite-result-accepted: simulate JSON without 6 DOF peaks")
        elif not all(_finite_number(p.get("value")) for p in series.values()):
            v.append("nonfinite-result-accepted: simulate peak not finite")
    elif case.command == "random":
        v.extend(_random_semantic(data))
    elif case.command == "tune" and isinstance(data, dict):
        if data.get("passed") is not (code == 0):
            v.append(
                f"wrong-verdict: tune exit {code} but JSON passed={data.get('passed')}"
            )
    elif case.command.startswith("sweep"):
        v.extend(_operating_semantic(data))
        nat = data.get("natural_frequency_hz") if isinstance(data, dict) else None
        if not isinstance(nat, list) or not all(
            _finite_number(x) and x >= 0 for x in nat
        ):
            v.append("nonfinite-result-accepted: sweep natural_frequency_hz not finite")
        grid = data.get("frequency_hz") if isinstance(data, dict) else None
        if isinstance(grid, list) and (
            not all(_finite_number(f) for f in grid) or grid != sorted(grid)
        ):
            v.append("wrong-result: sweep frequency grid not finite and ascending")
        for _dof, r in (data.get("response") or {}).items():
            amps = r.get("amplitude", []) if isinstance(r, dict) else []
            if any(not (_finite_number(a) or a == "inf") for a in amps):
                bad = next(a for a in amps if not (_finite_number(a) or a == "inf"))
                v.append(f"nonfinite-result-accepted: sweep amplitude {bad!r}")
                break
    return v


def _leaves(tree: Any, path: str = "") -> list[tuple[str, Any]]:
    if isinstance(tree, dict):
        return [x for k, sub in tree.items() for x in _leaves(sub, f"{path}.{k}")]
    if isinstance(tree, list):
        return [x for i, sub in enumerate(tree) for x in _leaves(sub, f"{path}[{i}]")]
    return [(path, tree)]


def _operating_semantic(data: Any) -> list[str]:
    """The JSON of sweep --at-hz/--at-rpm: every amplitude finite and >= 0 (or "inf")."""
    ops = data.get("operating") if isinstance(data, dict) else None
    for path, x in _leaves(ops):
        if path.endswith(".amplitude") and not (
            x == "inf" or (_finite_number(x) and x >= 0)
        ):
            return [f"nonfinite-result-accepted: operating{path} = {x!r}"]
        if path.endswith(("frequency_hz", "speed_rpm")) and not _finite_number(x):
            return [f"nonfinite-result-accepted: operating{path} = {x!r}"]
    return []


def _random_semantic(data: Any) -> list[str]:
    """The random JSON: every RMS, 3 sigma and peak finite and >= 0 (or "inf")."""
    if not isinstance(data, dict) or not isinstance(data.get("rms"), dict):
        return ["nonfinite-result-accepted: random JSON without an 'rms' tree"]
    v = []
    for key in ("rms", "three_sigma", "peak"):
        for path, x in _leaves(data.get(key)):
            if not (x == "inf" or (_finite_number(x) and x >= 0)):
                v.append(f"nonfinite-result-accepted: random {key}{path} = {x!r}")
                break
    rms, three, peak = (
        dict(_leaves(data.get(k))) for k in ("rms", "three_sigma", "peak")
    )
    for path, r in rms.items():
        if not (_finite_number(r) and r > 0):
            continue
        s3, pk = three.get(path), peak.get(path)
        if _finite_number(s3) and abs(s3 - 3 * r) > 1e-9 * 3 * r:
            v.append(
                f"wrong-result: random three_sigma{path} = {s3!r} is not 3 x {r!r}"
            )
            break
        if _finite_number(pk) and pk < r * (1 - 1e-12):  # a peak factor is >= 1.52
            v.append(f"wrong-result: random peak{path} = {pk!r} below its RMS {r!r}")
            break
    bands = (data.get("band_velocity") or {}).get("points")
    for path, x in _leaves(bands):
        if not (x == "inf" or (_finite_number(x) and x >= 0)):
            v.append(f"nonfinite-result-accepted: random band_velocity{path} = {x!r}")
            break
    for i, inp in enumerate(data.get("inputs") or []):
        r = inp.get("rms") if isinstance(inp, dict) else None
        if not (r == "inf" or (_finite_number(r) and r >= 0)):
            v.append(f"nonfinite-result-accepted: random inputs[{i}].rms = {r!r}")
    return v


# Plain scalars that YAML 1.1 (PyYAML) reads as numbers but YAML 1.2, which
# the README promises ("read as YAML 1.2 numbers"), reads otherwise: 0750 is
# 488 in 1.1 and 750 in 1.2; 1:20 (sexagesimal 80), 0b11 and 1_000 are strings
# in 1.2.
YAML11_ONLY_NUMBER = re.compile(
    r"^[-+]?(0[0-7_]+|0b[01_]+|[0-9][0-9_]*(:[0-5]?[0-9])+(\.[0-9_]*)?"
    r"|[0-9][0-9_]*_[0-9_]*(\.[0-9_]*)?([eE][-+]?[0-9]+)?)$"
)


def _compose(data: bytes) -> yaml.Node | None:
    try:
        text = data.decode("utf-8").removeprefix("\ufeff")
        return yaml.compose(text, Loader=yaml.SafeLoader)
    except (yaml.YAMLError, UnicodeDecodeError, RecursionError, ValueError):
        return None


def _walk(node: yaml.Node) -> list[yaml.Node]:
    out, stack, seen = [], [node], set()
    while stack:
        n = stack.pop()
        if id(n) in seen:
            continue
        seen.add(id(n))
        out.append(n)
        if isinstance(n, yaml.MappingNode):
            for k, v in n.value:
                stack += [k, v]
        elif isinstance(n, yaml.SequenceNode):
            stack += n.value
    return out


TEXT_KEYS = frozenset(
    {"name", "label", "point", "at", "criterion", "spectrum", "direction", "kind",
     "force", "torque", "base", "weighting", "method", "purpose", "base_input",
     "axes", "modes", "levelling", "valves", "support", "axis"}
)  # fmt: skip
"""Keys whose values are text (a YAML 1.1 number form there is just text)."""


def _numeric_candidates(root: yaml.Node, skip: tuple[str, ...] = ()) -> list[yaml.Node]:
    """Scalar nodes that are not values of text keys (or inside them)."""
    out: list[yaml.Node] = []
    seen: set[int] = set()

    def visit(node: yaml.Node) -> None:
        if id(node) in seen:
            return
        seen.add(id(node))
        if isinstance(node, yaml.MappingNode):
            for k, val in node.value:
                if isinstance(k, yaml.ScalarNode) and (
                    k.value in TEXT_KEYS or k.value in skip
                ):
                    continue
                visit(val)
        elif isinstance(node, yaml.SequenceNode):
            for child in node.value:
                visit(child)
        elif isinstance(node, yaml.ScalarNode):
            out.append(node)

    visit(root)
    return out


def _yaml_differential(case: Case, outcome: Outcome, lines: list[str]) -> list[str]:
    """What a reference reading of the YAML says that the CLI got wrong."""
    v: list[str] = []
    for name, data in case.files.items():
        if not name.endswith(".yaml"):
            continue
        dup_claim = any(name in ln and "duplicate key" in ln for ln in lines)
        if outcome.code not in (0, 1) and not dup_claim:
            continue
        root = _compose(data)
        if root is None:
            continue
        nodes = _walk(root)
        if outcome.code in (0, 1):
            # modal and sweep do not read `limits:` (documented): skip it there.
            reads_limits = case.command in ("check", "report", "tune", "study")
            skip = (() if reads_limits else ("limits",)) + (
                () if case.command in ("random", "report") else ("random",)
            )
            for n in _numeric_candidates(root, skip):
                if (
                    isinstance(n, yaml.ScalarNode)
                    and n.style is None
                    and n.tag.endswith((":int", ":float"))
                    and YAML11_ONLY_NUMBER.match(n.value)
                ):
                    form = (
                        "sexagesimal" if ":" in n.value
                        else "binary" if "b" in n.value
                        else "underscore" if "_" in n.value
                        else "octal"
                    )  # fmt: skip
                    v.append(
                        f"yaml11-number-read-silently: {form} {n.value!r} accepted as "
                        f"a YAML 1.1 number ({name}:{n.start_mark.line + 1})"
                    )
                    break
        if dup_claim:
            explicit_dup = False
            for n in nodes:
                if isinstance(n, yaml.MappingNode):
                    keys = [
                        str(k.value)
                        for k, _ in n.value
                        if isinstance(k, yaml.ScalarNode)
                        and k.tag != "tag:yaml.org,2002:merge"
                    ]
                    explicit_dup |= len(keys) != len(set(keys))
            if not explicit_dup:
                v.append(
                    "false-duplicate-key: 'duplicate key' reported but no mapping "
                    "has a key twice (a key given explicitly beside a merge '<<')"
                )
    return v


def check_outcome(case: Case, outcome: Outcome) -> list[str]:
    """Oracle: the list of violations ("kind: detail") of one run."""
    v: list[str] = []
    code = outcome.code
    stderr = _strip_dir(outcome.stderr, outcome)
    stdout = outcome.stdout
    lines = [ln for ln in stderr.split("\n") if ln.strip()]
    names = [*sorted(case.files), CSV_NAME]
    if outcome.timed_out:
        return [f"timeout: no result after {case.timeout:g} s"]
    if outcome.exception is not None:
        v.append(
            f"exception-escaped: {outcome.exception.split(':')[0]} @ {outcome.where}"
        )
    elif code not in (0, 1, 2):
        v.append(f"bad-exit-code: {code!r}")
    if TRACEBACK in stdout or TRACEBACK in stderr:
        v.append("traceback-in-output: " + (outcome.where or "?"))
    if CONTROL.search(stderr):
        chars = sorted({repr(c) for c in CONTROL.findall(stderr)})
        v.append(f"stderr-control-chars: {' '.join(chars[:4])}")
    for w in outcome.py_warnings[:1]:
        v.append(f"python-warning: {w}")
    if code == 1 and case.command not in EXIT1_COMMANDS:
        v.append("exit1-without-check-failure: exit 1 from " + case.command)
    if code == 0 and any(ln.startswith("error:") for ln in lines):
        v.append(
            "error-with-exit-0: " + next(ln for ln in lines if ln.startswith("error:"))
        )
    if code == 2:
        if stdout.strip():
            v.append("stdout-on-error: " + stdout.strip()[:60])
        pos = re.compile(
            r"^(?P<f>" + "|".join(re.escape(n) for n in names) + r"):(\d+):(\d+): "
        )
        filemsg = re.compile(r"^(?:" + "|".join(re.escape(n) for n in names) + r"): ")
        for ln in lines:
            m = pos.match(ln)
            if m:
                line, col = int(m[2]), int(m[3])
                limit = outcome.line_counts.get(m["f"])
                if line < 1 or col < 1 or (limit is not None and line > limit):
                    v.append(
                        f"position-out-of-range: {m['f']}:{line}:{col} ({limit} lines)"
                    )
                continue
            if ln.startswith(("warning:", "note:")):
                continue
            if ln.startswith("internal error:"):  # a crash that main caught
                v.append("internal-error: " + ln.removeprefix("internal error: ")[:200])
                continue
            if ln.startswith("error:"):
                if any(r.match(ln) for r in USAGE_ERRORS) or _flag_error(ln, case):
                    continue
                v.append("unpositioned-content-error: " + ln[:200])
            elif filemsg.match(ln):
                v.append("unpositioned-file-message: " + ln[:200])
            else:
                v.append("unprefixed-stderr-line: " + ln[:200])
    v.extend(_yaml_differential(case, outcome, lines))
    v.extend(_file_oracles(case, outcome, lines))
    if code in (0, 1) and outcome.exception is None and case.command != "report":
        try:
            data, consts = _json_constants(stdout)
        except ValueError as exc:
            v.append(f"json-invalid: {str(exc)[:80]}")
        else:
            if consts:
                v.append(f"json-nan-infinity-literal: {', '.join(sorted(set(consts)))}")
            v.extend(_semantic(case, code, data, lines))
    return v


EXIT1_COMMANDS = ("check", "report", "tune")
"""Commands whose exit 1 means a check failed (tune: nothing in the bounds passes)."""
CONTENT_FLAGS = ("--psd", "--limits", "--ground", "--spectrum-file")
"""Flags naming a file: an error about its content must be positioned."""


def _flag_error(line: str, case: Case) -> bool:
    """``error: --FLAG ...`` about a flag on the command line (a usage problem)."""
    if line.startswith("error: unknown PSD units") and "--psd-units" in case.argv:
        return True
    m = re.match(r"^error: (--[\w-]+|-o)\b", line)
    if m is None:
        return False
    flag = m[1]
    given = flag in case.argv or (flag == "--output" and "-o" in case.argv)
    return given and flag not in CONTENT_FLAGS


HTML_FETCH = re.compile(
    rb"""<[^<>]*\b(?:src|href)\s*=\s*["']?\s*(?:https?:)?//""", re.I
)
HTML_COMMENT = re.compile(rb"<!--.*?-->", re.S)
HTML_RAW = re.compile(rb"<script|<fuzz-|<svg onload|<img src=http", re.I)


def _html_problems(name: str, html: bytes) -> list[str]:
    """A report must stand alone, run no script and show the input escaped."""
    v = []
    if not html.lstrip().lower().startswith(b"<!doctype html>"):
        v.append(f"wrong-output: {name} is not an HTML document: {html[:30]!r}")
    m = HTML_FETCH.search(HTML_COMMENT.sub(b"", html))
    if m:
        v.append(f"html-fetches: {name}: {m.group()[-60:]!r}")
    m = HTML_RAW.search(html)
    if m:
        v.append(f"html-unescaped-input: {name}: {html[m.start() : m.end() + 30]!r}")
    ids = set(re.findall(rb'\bid="([^"]+)"', html))
    missing = set(re.findall(rb'href="#([^"]+)"', html)) - ids
    if missing:
        v.append(f"html-broken-anchor: {name}: #{sorted(missing)[0][:40]!r}")
    return v


def _file_oracles(case: Case, outcome: Outcome, lines: list[str]) -> list[str]:
    """No input or user's file replaced; outputs written exactly when they should."""
    if outcome.timed_out or not outcome.after:
        return []
    v = []
    code = outcome.code
    for name, data in case.files.items():
        if outcome.after.get(name) != data:
            v.append(f"overwritten-input: {name} changed (exit {code})")
    for option, name in case.outputs:
        key = name.rstrip("/")
        before = case.files.get(key)
        if key == CSV_NAME and before is None:  # run_case copies the site CSV in
            before = seeds().csv
        after = outcome.after.get(key)
        fresh = before is None and after is not None
        # a guard refused an output path: nothing may be written then
        refused = any(re.match(r"error: --(output|plot|junit) ", ln) for ln in lines)
        suffix = "." + name.lower().rsplit(".", 1)[-1] if "." in name else ""
        good = {"--plot": (".png", ".svg"), "-o": (".html", ".htm")}[option]
        ok_name = name.lower().endswith(good) and "/" not in name
        if code in (0, 1) and not ok_name:
            v.append(f"bad-output-accepted: {option} {name} (exit {code})")
        if code in (0, 1) and ok_name and before is None and after is None:
            v.append(f"output-missing: {option} {name} not written (exit {code})")
        if refused and fresh:
            v.append(f"output-written-on-usage-error: {option} {name}")
        if fresh and after and option == "--plot" and suffix in good:
            magic = (
                after.startswith(b"\x89PNG")
                if suffix == ".png"
                else (b"<svg" in after[:4096])
            )
            if not magic:
                v.append(f"wrong-output: {name} is not a {suffix}: {after[:20]!r}")
        if fresh and after is not None and option == "-o":
            v.extend(_html_problems(name, after))
            if code == 1 and not (lines and CHECKS_FAILED.match(lines[-1])):
                v.append(
                    f"exit1-without-check-failure: report, last line {lines[-1:]!r}"
                )
    return v


def signature(violation: str) -> str:
    """Group violations: numbers, quoted text and long runs normalised away."""
    kind, _, detail = violation.partition(": ")
    if kind in ("exception-escaped", "traceback-in-output", "timeout"):
        return violation
    if kind == "internal-error":  # the exception type and the gist of its message
        exc_type, _, msg = detail.partition(": ")
        msg = re.sub(r"'[^']*'|\"[^\"]*\"|[-+]?\d[\d.e+-]*", "_", msg)
        return f"{kind}: {exc_type}: {msg[:40]}"
    s = re.sub(r"'[^']*'|\"[^\"]*\"", "S", detail)
    s = re.sub(r"\(got [^)]*\)", "(got V)", s)
    s = re.sub(r"[-+]?\d[\d.e+-]*", "N", s)
    s = re.sub(r"(\w)\1{8,}", r"\1…", s)
    s = re.sub(r"^(platform|limits)\.yaml\b", "FILE", s)
    if kind == "python-warning":
        s = re.sub(r"\(.*\)$", "", s)
    s = re.sub(r"\((valid|did you mean)[^)]*\)?.*", "(valid: …)", s)
    if kind in ("unprefixed-stderr-line", "stderr-control-chars"):
        s = s[:50]
    return f"{kind}: {s[:160]}"


# --- the runner -------------------------------------------------------------------


def _minimise(case: Case, sig: str, budget: int = 250) -> Case:
    """Delete lines of the mutated file while the same signature shows (ddmin)."""
    name = case.mutated
    lines = case.files[name].splitlines(keepends=True)
    runs = 0

    def still(candidate: list[bytes]) -> bool:
        nonlocal runs
        runs += 1
        files = dict(case.files)
        files[name] = b"".join(candidate)
        c = dataclasses.replace(case, files=files)
        return sig in {signature(x) for x in check_outcome(c, execute(c))}

    n = 2
    while len(lines) >= 2 and runs < budget:
        chunk = max(1, len(lines) // n)
        reduced = False
        for i in range(0, len(lines), chunk):
            if runs >= budget:
                break
            cand = lines[:i] + lines[i + chunk :]
            if cand and still(cand):
                lines, n, reduced = cand, max(n - 1, 2), True
                break
        if not reduced:
            if chunk == 1:
                break
            n = min(len(lines), n * 2)
    files = dict(case.files)
    files[name] = b"".join(lines)
    return dataclasses.replace(case, files=files)


def _show(raw: bytes) -> str:
    try:
        text = raw.decode("utf-8").rstrip("\n")
        if CONTROL.search(text.replace("\t", "")) or "\r" in text:
            text = repr(text)[1:-1]
    except UnicodeDecodeError:
        text = repr(raw.rstrip(b"\n"))
    return text


def reproducer(case: Case, max_lines: int = 14, width: int = 110) -> str:
    """The mutated file, or for a long one only its lines not in the seed."""
    import difflib

    lines = case.files[case.mutated].splitlines(keepends=True)
    if len(lines) <= max_lines or not case.original:
        return shorten(case.files[case.mutated], max_lines, width)
    old = [_show(x) for x in case.original.splitlines(keepends=True)]
    new = [_show(x) for x in lines]
    changed = []
    matcher = difflib.SequenceMatcher(None, old, new, autojunk=False)
    for op, _, _, j1, j2 in matcher.get_opcodes():
        if op in ("replace", "insert"):
            changed += [f"{j + 1:>4}: {new[j]}" for j in range(j1, j2)]
    if len(changed) > max_lines:
        changed = [*changed[:max_lines], f"... ({len(changed) - max_lines} more)"]
    out = [ln if len(ln) <= width else ln[: width - 1] + "…" for ln in changed]
    head = f"    (lines changed from the seed; {len(lines)} lines in all)"
    return head + "".join("\n    | " + ln for ln in out)


def shorten(data: bytes, max_lines: int = 14, width: int = 110) -> str:
    out = []
    for raw in data.splitlines(keepends=True)[:max_lines]:
        text = _show(raw)
        out.append(text if len(text) <= width else text[: width - 1] + "…")
    if len(data.splitlines()) > max_lines:
        out.append(f"... ({len(data.splitlines()) - max_lines} more lines)")
    return "\n".join("    | " + ln for ln in out)


def run(
    examples: int,
    seed: int,
    minimise: bool = True,
    quiet: bool = False,
    mix: bool = True,
) -> int:
    rng = random.Random(seed)
    d = RandomDraw(rng)
    by_code: Counter[str] = Counter()
    by_command: Counter[str] = Counter()
    by_kind: Counter[str] = Counter()
    sigs: dict[str, tuple[int, Case, Outcome, str]] = {}
    sig_counts: Counter[str] = Counter()
    t0 = time.time()
    slowest = (0.0, "")

    def stop(signum: int, frame: Any) -> None:
        _STOP["stop"] = True
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, stop)
    done = 0
    try:
        for i in range(examples):
            case = make_any_case(d) if mix else make_case(d)
            outcome = execute(case)
            done += 1
            violations = check_outcome(case, outcome)
            code = (
                "timeout" if outcome.timed_out
                else "exception" if outcome.exception else f"exit {outcome.code}"
            )  # fmt: skip
            by_code[code] += 1
            by_command[f"{case.command} {code}"] += 1
            if outcome.seconds > slowest[0]:
                slowest = (outcome.seconds, case.shell())
            for kind in {x.split(":")[0] for x in violations}:
                by_kind[kind] += 1
            for x in violations:
                sig = signature(x)
                sig_counts[sig] += 1
                size = sum(len(b) for b in case.files.values())
                if sig not in sigs or size < sigs[sig][0]:
                    sigs[sig] = (size, case, outcome, x)
            if not quiet and (i + 1) % 250 == 0:
                print(
                    f"... {i + 1}/{examples} cases, {len(sigs)} signatures, "
                    f"{time.time() - t0:.0f} s",
                    file=sys.stderr,
                    flush=True,
                )
    except KeyboardInterrupt:
        print(f"interrupted after {done} cases", file=sys.stderr)
    elapsed = time.time() - t0
    print(f"eli-vib mutation fuzzer: {done} cases, seed {seed}, {elapsed:.0f} s")
    print(f"slowest case {slowest[0]:.2f} s")
    print("\nOutcomes:")
    for k, n in sorted(by_code.items()):
        print(f"  {k:<12} {n}")
    print("\nBy command:")
    for k, n in sorted(by_command.items()):
        print(f"  {k:<24} {n}")
    print("\nCases with a violation, by kind:")
    for k, n in sorted(
        by_kind.items(), key=lambda kv: (SEVERITY.get(kv[0], 9), -kv[1])
    ):
        print(f"  [{SEVERITY.get(k, 9)}] {k:<30} {n}")
    print(f"\n{len(sigs)} distinct violation signatures (severity, count, signature):")
    order = sorted(
        sigs, key=lambda s: (SEVERITY.get(s.split(":")[0], 9), -sig_counts[s])
    )
    for n, sig in enumerate(order, 1):
        _, case, outcome, example = sigs[sig]
        # drawing and tuning cases take seconds each, a timeout 20 s: not reduced
        if (
            minimise
            and case.timeout <= CASE_TIMEOUT_S
            and not sig.startswith("timeout")
        ):
            case = _minimise(case, sig)
            outcome = execute(case)
        print(
            f"\n#{n} [{SEVERITY.get(sig.split(':')[0], 9)}] x{sig_counts[sig]}  {sig}"
        )
        print(f"  example: {example[:220]}")
        print(
            f"  command: {case.shell()}   (mutated {case.mutated}; {'; '.join(case.log)[:200]})"
        )
        print(
            f"  exit {outcome.code}; stderr: {_strip_dir(outcome.stderr, outcome).strip()[:300]!r}"
        )
        if outcome.exception:
            print(f"  exception: {outcome.exception[:200]} (in {outcome.where})")
        print(reproducer(case))
    return 1 if sigs else 0


def main_cli(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--examples", type=int, default=500)
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--no-minimise", action="store_true", help="skip line reduction")
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument(
        "--old-only",
        action="store_true",
        help="only the cases of issues up to 16 (no random, report, plots, tune)",
    )
    args = ap.parse_args(argv)
    seed = args.seed if args.seed is not None else random.randrange(1 << 30)
    return run(
        args.examples,
        seed,
        minimise=not args.no_minimise,
        quiet=args.quiet,
        mix=not args.old_only,
    )


if __name__ == "__main__":
    sys.exit(main_cli())
