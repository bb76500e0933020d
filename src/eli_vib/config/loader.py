"""YAML text to validated models, with a line and column for every error.

The file is read with hard limits (size, text, UTF-8), composed into YAML
nodes (which keep their positions), checked for alias bombs and duplicate
keys, turned into plain Python data, then validated by the pydantic models.
Every problem becomes one line ``file:line:col: field.path: message``.
"""

from __future__ import annotations

import importlib
import os
import re
import sys
import types
import typing
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from eli_vib.config.bounds import quote
from eli_vib.config.models import UNION_TAGS
from eli_vib.config.models_own import own_model
from eli_vib.errors import FieldError, InputError, format_path
from eli_vib.files import MAX_FILE_BYTES, display_name, read_text

__all__ = [
    "MAX_FILE_BYTES",
    "Document",
    "load_document",
    "parse_yaml",
    "read_text",
    "validate",
]

MAX_NODES = 200_000
"""Largest number of YAML nodes after expanding aliases (alias-bomb guard)."""
MAX_DEPTH = 64
"""Deepest nesting of YAML collections accepted."""

Model = TypeVar("Model", bound=BaseModel)
Loc = tuple[str | int, ...]

# Scalars follow the YAML 1.2 core schema, as engineers read them: 0750 is
# 750 (not octal 488), 1e5 is a number, `yes`, `on`, `1_000` and `2:30:00`
# are text (and so refused where a number or true/false is expected).
_TAG = "tag:yaml.org,2002:"
_CORE = (
    ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
    ("null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
    ("int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", "-+0123456789"),
    (
        "float",
        r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
        r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$",
        "-+0123456789.",
    ),
    ("merge", r"^<<$", "<"),
)
_DECIMAL_INT = re.compile(r"^[-+]?[0-9]+$")
MAX_INT_DIGITS = 300
"""Longest whole number accepted (a longer one cannot be a float either)."""
_FLOAT = re.compile(_CORE[3][1])
_TRUE = ("true", "True", "TRUE")
_FALSE = ("false", "False", "FALSE")


class _Loader(yaml.CSafeLoader if hasattr(yaml, "CSafeLoader") else yaml.SafeLoader):  # type: ignore[misc]
    """Safe loader whose plain scalars resolve by the YAML 1.2 core schema."""

    yaml_implicit_resolvers: dict[Any, Any] = {}  # noqa: RUF012 (PyYAML's API)


for _name, _pattern, _first in _CORE:
    _Loader.add_implicit_resolver(_TAG + _name, re.compile(_pattern), list(_first))


def _tag_name(tag: str) -> str:
    return "!!" + tag[len(_TAG) :] if tag.startswith(_TAG) else tag


def _scalar(node: yaml.ScalarNode) -> Any:
    """The value of a scalar node, by its (resolved or explicit) tag.

    Raises
    ------
    ValueError
        A value its tag does not allow, or a tag that is not accepted.
    """
    tag, text = node.tag, str(node.value)
    if tag == _TAG + "str":
        return text
    if tag == _TAG + "null":
        if text in ("~", "null", "Null", "NULL", ""):
            return None
        raise ValueError(f"!!null must be empty or null (got '{text}')")
    if tag == _TAG + "bool":
        if text in _TRUE or text in _FALSE:
            return text in _TRUE
        raise ValueError(f"!!bool must be true or false (got '{text}')")
    if tag == _TAG + "int":
        if _DECIMAL_INT.match(text):
            digits = text.lstrip("+-")
            if len(digits) > 1 and digits[0] == "0":
                plain = text[0] + digits.lstrip("0") if text[0] in "+-" else ""
                plain = (plain or digits.lstrip("0")) or "0"
                raise ValueError(
                    f"write {plain}, not {text}: some YAML readers take a leading "
                    "zero as an octal number"
                )
            if len(digits) > MAX_INT_DIGITS:
                raise ValueError(f"a whole number of {len(digits)} digits is too long")
            return int(text)
        if text[:2] in ("0o", "0x"):
            raise ValueError(f"write numbers in decimal (got '{text}')")
        raise ValueError(f"!!int must be a whole number (got '{text}')")
    if tag == _TAG + "float":
        if _FLOAT.match(text):
            return float(text.lower().replace(".inf", "inf").replace(".nan", "nan"))
        raise ValueError(f"!!float must be a number (got '{text}')")
    raise ValueError(
        f"the YAML tag {_tag_name(tag)} is not accepted: write plain numbers, "
        "text, true/false or null"
    )


@dataclass
class Document:
    """Plain data of a YAML file with the node of every value and key."""

    filename: str
    data: Any
    nodes: dict[Loc, yaml.Node] = field(default_factory=dict)
    keys: dict[Loc, yaml.Node] = field(default_factory=dict)
    text: str = ""
    """The YAML text (to keep positions inside it)."""

    def _mark(self, node: yaml.Node) -> tuple[int, int]:
        """1-based line and column of a node, inside the text."""
        m = node.start_mark
        if not self.text:
            return m.line + 1, m.column + 1
        return _clamp(self.text, m.line, m.column)

    def position(self, loc: Loc, *, key: bool = False) -> tuple[int, int]:
        """Line and column (1-based) of ``loc``, or of its nearest ancestor."""
        loc = tuple(loc)
        while True:
            node = (self.keys.get(loc) if key else None) or self.nodes.get(loc)
            if node is not None:
                return self._mark(node)
            if not loc:
                return 1, 1
            loc = loc[:-1]
            key = False

    def error_at(self, node: yaml.Node, loc: Loc, message: str) -> str:
        """Format one error line for the field ``loc``, positioned at ``node``."""
        line, col = self._mark(node)
        where = format_path(loc)
        prefix = f"{self.filename}:{line}:{col}: "
        return prefix + (f"{where}: " if where else "") + message

    def where(self, loc: Loc) -> str:
        """``file:line:col: field.path`` of ``loc``, to prefix a later message."""
        line, col = self.position(loc)
        path = format_path(loc)
        return f"{self.filename}:{line}:{col}" + (f": {path}" if path else "")

    def error(
        self, loc: Loc, message: str, *, at: Loc | None = None, key: bool = False
    ) -> str:
        """Format one error line for the field ``loc``, positioned at ``at``."""
        line, col = self.position(loc if at is None else at, key=key)
        where = format_path(loc)
        return (
            f"{self.filename}:{line}:{col}: "
            + (f"{where}: " if where else "")
            + message
        )


def parse_yaml(text: str, filename: str) -> Document:
    """Compose YAML text into a :class:`Document`.

    Raises
    ------
    InputError
        Invalid YAML, alias bombs, too deep nesting, duplicate keys.
    """
    loader = _Loader(text)
    try:
        root = loader.get_single_node()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = _clamp(text, mark.line, mark.column) if mark else (1, 1)
        problem = exc.problem or exc.context or "invalid YAML"
        at_tab = mark is not None and text[mark.index : mark.index + 1] == "\t"
        if at_tab or "'\\t'" in problem or "\t" in problem:
            problem = "a tab character: indent YAML with spaces, not tabs"
        raise InputError(
            [f"{filename}:{line}:{col}: invalid YAML: {problem}"]
        ) from None
    except yaml.reader.ReaderError as exc:
        line, col = _clamp(text, *_line_col(text, exc.position))
        char = exc.character
        code = ord(char) if isinstance(char, str) and char else char
        what = f"character U+{code:04X}" if isinstance(code, int) else "a character"
        message = f"invalid YAML: {what} is not allowed in YAML text"
        raise InputError([f"{filename}:{line}:{col}: {message}"]) from None
    except yaml.YAMLError as exc:
        problem = str(exc).splitlines()[0] if str(exc) else "invalid YAML"
        raise InputError([f"{filename}:1:1: invalid YAML: {problem}"]) from None
    except RecursionError:
        raise InputError([f"{filename}:1:1: invalid YAML: nesting too deep"]) from None
    finally:
        loader.dispose()
    doc = Document(filename, None, text=text)
    if root is None:
        raise InputError([f"{filename}:1:1: file is empty"])
    _check_size(root, doc)
    doc.data = _to_python(root, (), doc, 0)
    return doc


def _line_col(text: str, offset: int) -> tuple[int, int]:
    """0-based line and column of a character offset."""
    before = text[:offset]
    return before.count("\n"), offset - (before.rfind("\n") + 1)


def _clamp(text: str, line: int, col: int) -> tuple[int, int]:
    """1-based line and column, kept inside the text.

    A file may end without a final newline; libyaml then reports an error
    at its end on the line after the last one: that becomes the end of the
    last line.
    """
    lines = text.split("\n")
    if lines[-1] == "" and len(lines) > 1:
        lines.pop()  # the empty "line" after a final newline is no line
    if line >= len(lines):
        line = len(lines) - 1
        col = len(lines[line])
    return line + 1, col + 1


def _check_size(root: yaml.Node, doc: Document) -> None:
    """Refuse alias bombs, recursive aliases and huge documents before expanding."""
    sizes: dict[int, int] = {}
    active: set[int] = set()
    reused = [False]  # an alias: a node reached twice

    def size(node: yaml.Node) -> int:
        key = id(node)
        if key in sizes:
            reused[0] = True
            return sizes[key]
        if key in active:
            raise InputError([doc.error_at(node, (), "recursive YAML alias")])
        active.add(key)
        total = 1
        for child in _children(node):
            total += size(child)
            if total > MAX_NODES:
                what = "YAML aliases expand to" if reused[0] else "the file holds"
                msg = (
                    f"{what} more than the limit of {MAX_NODES:,} values (a "
                    f"platform of about {MAX_NODES // 10:,} supports)"
                )
                raise InputError([doc.error_at(node, (), msg)])
        active.discard(key)
        sizes[key] = total
        return total

    try:
        size(root)
    except RecursionError:
        raise InputError([f"{doc.filename}:1:1: YAML nesting too deep"]) from None


def _children(node: yaml.Node) -> Iterator[yaml.Node]:
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            yield k
            yield v
    elif isinstance(node, yaml.SequenceNode):
        yield from node.value


def _to_python(node: yaml.Node, loc: Loc, doc: Document, depth: int) -> Any:
    doc.nodes.setdefault(loc, node)
    if depth > MAX_DEPTH:
        raise InputError([doc.error(loc, f"nesting deeper than {MAX_DEPTH} levels")])
    if isinstance(node, yaml.MappingNode):
        if node.tag != _TAG + "map":
            raise InputError([doc.error_at(node, loc, _bad_tag(node))])
        out: dict[str, Any] = {}
        merged: dict[str, yaml.Node] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise InputError(
                    [doc.error_at(key_node, loc, "keys must be plain names")]
                )
            if key_node.tag == _TAG + "merge":
                for k, v in _merge_pairs(value_node, loc, doc):
                    merged.setdefault(k, v)  # the first mapping merged wins
                continue
            key = str(key_node.value)
            if key in out:
                first = doc.keys[(*loc, key)].start_mark.line + 1
                msg = f"duplicate key (first at line {first})"
                raise InputError([doc.error_at(key_node, (*loc, key), msg)])
            doc.keys[(*loc, key)] = key_node
            out[key] = _to_python(value_node, (*loc, key), doc, depth + 1)
        for key, value_node in merged.items():  # explicit keys override merged
            if key not in out:
                out[key] = _to_python(value_node, (*loc, key), doc, depth + 1)
        return out
    if isinstance(node, yaml.SequenceNode):
        if node.tag != _TAG + "seq":
            raise InputError([doc.error_at(node, loc, _bad_tag(node))])
        return [
            _to_python(child, (*loc, i), doc, depth + 1)
            for i, child in enumerate(node.value)
        ]
    assert isinstance(node, yaml.ScalarNode)  # the one node kind left
    try:
        return _scalar(node)
    except ValueError as exc:
        raise InputError([doc.error(loc, str(exc))]) from None


def _bad_tag(node: yaml.Node) -> str:
    return (
        f"the YAML tag {_tag_name(node.tag)} is not accepted: write plain numbers, "
        "text, true/false or null"
    )


def _merge_pairs(
    value: yaml.Node, loc: Loc, doc: Document
) -> list[tuple[str, yaml.Node]]:
    """Key/value nodes that ``<<: *anchor`` (or a list of anchors) merges in."""
    sources = value.value if isinstance(value, yaml.SequenceNode) else [value]
    pairs: list[tuple[str, yaml.Node]] = []
    for src in sources:
        if not isinstance(src, yaml.MappingNode):
            raise InputError(
                [
                    doc.error_at(
                        src, loc, "a merge key << needs a mapping or a list of mappings"
                    )
                ]
            )
        for k, v in src.value:
            if not isinstance(k, yaml.ScalarNode):
                raise InputError([doc.error_at(k, loc, "keys must be plain names")])
            if k.tag == _TAG + "merge":
                pairs += _merge_pairs(v, loc, doc)
            else:
                pairs.append((str(k.value), v))
    return pairs


def load_document(path: str | Path) -> Document:
    """Read and parse a YAML file into a :class:`Document`."""
    return parse_yaml(read_text(path), display_name(path))


# --- validation -------------------------------------------------------------

_PLUGIN_LOADER = "pydantic.plugin._loader"
_ALL_PLUGINS_OFF = ("__all__", "1", "true")
"""Values of ``PYDANTIC_DISABLE_PLUGINS`` that turn every plugin off (pydantic's
own test, in ``pydantic/plugin/_loader.py``)."""


def _spare_plugin_search() -> None:
    """Keep pydantic's plugin loader unimported while plugins are off.

    pydantic imports its plugin loader when it builds the first validator, even
    with ``PYDANTIC_DISABLE_PLUGINS`` set (the CLI sets it), and that loader
    imports ``importlib.metadata`` (55 modules, about 30 ms: an eighth of
    ``import numpy``, on the path of every file not seen before). In its place
    goes a module whose ``get_plugins`` answers what the real one answers while
    plugins are off (no plugin) and, once they are not, loads the real loader
    and asks it: the same plugins either way. Any other name asked of it (a
    later pydantic's) also loads the real loader, which then takes its place.
    """
    if _PLUGIN_LOADER in sys.modules:
        return
    stub = types.ModuleType(_PLUGIN_LOADER, "eli-vib's stand-in (plugins off).")

    def real() -> Any:
        """The real loader (pydantic's), in place of the stand-in from now on."""
        if sys.modules.get(_PLUGIN_LOADER) is stub:
            del sys.modules[_PLUGIN_LOADER]
        # imported by name, and only when plugins are on (or asked about)
        return importlib.import_module(_PLUGIN_LOADER)

    def get_plugins() -> Iterable[Any]:
        if os.environ.get("PYDANTIC_DISABLE_PLUGINS") in _ALL_PLUGINS_OFF:
            return ()
        return real().get_plugins()

    def __getattr__(name: str) -> Any:
        if name.startswith("__"):  # the import system's questions (__path__)
            raise AttributeError(name)
        return getattr(real(), name)

    stub.get_plugins = get_plugins  # type: ignore[attr-defined]
    stub.__getattr__ = __getattr__  # type: ignore[method-assign]
    sys.modules[_PLUGIN_LOADER] = stub


_spare_plugin_search()


def validate(model: type[Model], doc: Document, base: Loc = ()) -> Model:
    """Validate ``doc.data`` (or its part at ``base``) against ``model``.

    Raises
    ------
    InputError
        One line per problem, with position and field path.
    """
    data = doc.data
    for part in base:
        data = data[part]
    if not isinstance(data, dict):
        what = "must be a mapping" if base else "the top level must be a mapping"
        raise InputError([doc.error(base, f"{what} (got {_kind(data)})")])
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        lines = []
        # Unknown keys first: a misspelt key also makes a required one missing.
        errors = sorted(
            exc.errors(include_url=False),
            key=lambda e: {"extra_forbidden": 0, "missing": 2}.get(e["type"], 1),
        )
        for err in errors:
            loc = tuple(
                p for i, p in enumerate(err["loc"]) if not _is_tag(model, err["loc"], i)
            )
            lines.append(_error_line(model, doc, (*base, *loc), tuple(err["loc"]), err))
        raise InputError(_unique(lines)) from None


def _unique(lines: list[str]) -> list[str]:
    return list(dict.fromkeys(lines))


def _is_tag(model: type[BaseModel], loc: tuple[Any, ...], i: int) -> bool:
    """Tell whether ``loc[i]`` is a tag pydantic put in for a tagged union."""
    if i == 0 or not isinstance(loc[i], str) or loc[i] not in UNION_TAGS:
        return False
    ann = _annotation_at(model, tuple(loc[:i]))
    return _is_union(ann)


def field_error(doc: Document, exc: FieldError, base: Loc = ()) -> InputError:
    """Turn a :class:`FieldError` into a positioned :class:`InputError`."""
    return InputError([doc.error((*base, *exc.path), exc.message)])


def _kind(value: Any) -> str:
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return repr(quote(value))
    return quote(str(value))


def _source(doc: Document, loc: Loc, value: Any) -> str:
    """The value as the user wrote it."""
    node = doc.nodes.get(loc)
    if isinstance(node, yaml.ScalarNode) and not isinstance(value, (dict, list)):
        if isinstance(value, str):
            return repr(quote(node.value))
        return quote(str(node.value)) if node.value != "" else "nothing"
    return _kind(value)


def _error_line(
    model: type[BaseModel], doc: Document, loc: Loc, model_loc: Loc, err: Any
) -> str:
    """One line for one pydantic error; ``model_loc`` is pydantic's own loc."""
    kind = err["type"]
    ctx = err.get("ctx") or {}
    value = err.get("input")
    got = _source(doc, loc, value)
    if kind == "extra_forbidden":
        key = str(loc[-1])
        valid = _valid_keys(model, model_loc[:-1])
        import difflib  # deferred: only a misspelt key needs it

        hint = difflib.get_close_matches(key, valid, n=1, cutoff=0.6)
        msg = f"unknown key '{key}'"
        if hint:
            msg += f" (did you mean '{hint[0]}'?)"
        elif valid:
            msg += f" (valid: {', '.join(valid)})"
        return doc.error(loc[:-1], msg, at=loc, key=True)
    if kind == "missing":
        return doc.error(loc, "required key missing", at=loc[:-1])
    messages = {
        "greater_than_equal": lambda: f"must be >= {_num(ctx.get('ge'))} (got {got})",
        "greater_than": lambda: f"must be > {_num(ctx.get('gt'))} (got {got})",
        "less_than_equal": lambda: f"must be <= {_num(ctx.get('le'))} (got {got})",
        "less_than": lambda: f"must be < {_num(ctx.get('lt'))} (got {got})",
        "finite_number": lambda: f"must be a finite number (got {got})",
        "float_type": lambda: f"must be a number (got {got})" + _percent_hint(value),
        "int_type": lambda: f"must be a whole number (got {got})",
        "float_parsing": lambda: f"must be a number (got {got})",
        "string_type": lambda: f"must be a string (got {got}; quote it)",
        "bool_type": lambda: f"must be true or false (got {got})",
        "dict_type": lambda: f"must be a mapping (got {got})",
        "model_type": lambda: f"must be a mapping (got {got})",
        "model_attributes_type": lambda: f"must be a mapping (got {got})",
        "list_type": lambda: f"must be a list (got {got})",
        "too_short": lambda: _length_message(ctx, value, "at least"),
        "too_long": lambda: _length_message(ctx, value, "at most"),
        "literal_error": lambda: f"must be one of {ctx.get('expected')} (got {got})",
        "enum": lambda: f"must be one of {ctx.get('expected')} (got {got})",
    }
    if kind in messages:
        msg = messages[kind]()
    elif kind == "value_error":
        msg = str(ctx.get("error", err["msg"]))
    else:
        msg = str(err["msg"])
        msg = msg[0].lower() + msg[1:] if msg else kind
    return doc.error(loc, msg)


def _percent_hint(value: Any) -> str:
    """For a number typed with a percent sign: how to write it."""
    if isinstance(value, str) and value.strip().endswith("%"):
        try:
            return f": write {float(value.strip()[:-1]) / 100:g} for {value.strip()}"
        except ValueError:
            return ""
    return ""


def _length_message(ctx: dict[str, Any], value: Any, bound: str) -> str:
    n = ctx.get("min_length") if bound == "at least" else ctx.get("max_length")
    actual = ctx.get("actual_length", len(value) if hasattr(value, "__len__") else "?")
    noun = "item" if n == 1 else "items"
    return f"must have {bound} {n} {noun} (got {actual})"


def _num(value: Any) -> str:
    if isinstance(value, (int, float)) and abs(value) >= 1e6:
        return f"{value:g}"
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return str(value)


# --- walking the model's types for key suggestions ---------------------------


def _unwrap(ann: Any) -> Any:
    return own_model(ann)  # a model defined on first use: now


def _is_union(ann: Any) -> bool:
    origin = typing.get_origin(_unwrap(ann))
    return origin is typing.Union or origin is types.UnionType


def _annotation_at(model: type[BaseModel], loc: Loc) -> Any:
    """The type annotation at ``loc`` inside ``model`` (None if unknown)."""
    ann: Any = model
    for part in loc:
        ann = _step(ann, part)
        if ann is None:
            return None
    return ann


def _step(ann: Any, part: str | int) -> Any:
    ann = _unwrap(ann)
    if _is_union(ann):
        members = typing.get_args(ann)
        if isinstance(part, str) and part in UNION_TAGS:
            for m in members:
                meta = getattr(m, "__metadata__", ())
                if any(getattr(x, "tag", None) == part for x in meta):
                    return m
        for m in members:
            nxt = _step(m, part)
            if nxt is not None:
                return nxt
        return None
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        fld = ann.model_fields.get(str(part))
        return fld.annotation if fld is not None else None
    origin = typing.get_origin(ann)
    if origin is list and isinstance(part, int):
        return typing.get_args(ann)[0]
    if origin is dict and isinstance(part, str):
        return typing.get_args(ann)[1]
    return None


def _valid_keys(model: type[BaseModel], loc: Loc) -> list[str]:
    ann = _annotation_at(model, loc)
    ann = _unwrap(ann)
    candidates = typing.get_args(ann) if _is_union(ann) else (ann,)
    keys: list[str] = []
    for c in candidates:
        c = _unwrap(c)
        if isinstance(c, type) and issubclass(c, BaseModel):
            keys.extend(k for k in c.model_fields if k not in keys)
    return keys
