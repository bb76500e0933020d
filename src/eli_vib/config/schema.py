"""JSON Schema of the input files, with every field's docstring as its description."""

from __future__ import annotations

import ast
import inspect
import itertools
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from eli_vib.config import (
    models,
    models_base,
    models_limits,
    models_sections,
    models_supports,
)
from eli_vib.config.models import Limits, Platform, Strict

MODEL_MODULES = (models_base, models_supports, models_sections, models_limits, models)
"""The modules that define the input models (their sources are read)."""


def field_docs(module_path: str | None = None) -> dict[str, dict[str, str]]:
    """Attribute docstrings of the models: ``{class name: {field: text}}``.

    Parameters
    ----------
    module_path : str, optional
        Source file to read; defaults to every module of :data:`MODEL_MODULES`.
    """
    paths = (
        [Path(module_path)]
        if module_path
        else [Path(inspect.getfile(m)) for m in MODEL_MODULES]
    )
    docs: dict[str, dict[str, str]] = {}
    for path in paths:
        _read_docs(path.read_text(encoding="utf-8"), docs)
    return docs


def _read_docs(source: str, docs: dict[str, dict[str, str]]) -> None:
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.ClassDef):
            continue
        for stmt, nxt in itertools.pairwise(node.body):
            if (
                isinstance(stmt, ast.AnnAssign)
                and isinstance(stmt.target, ast.Name)
                and isinstance(nxt, ast.Expr)
                and isinstance(nxt.value, ast.Constant)
                and isinstance(nxt.value.value, str)
            ):
                text = inspect.cleandoc(nxt.value.value)
                docs.setdefault(node.name, {})[stmt.target.id] = text


def json_schema(limits_file: bool = False, *, catalog: bool = False) -> dict[str, Any]:
    """JSON Schema of the input, with every field's docstring.

    Parameters
    ----------
    limits_file : bool
        Schema of a separate ``--limits`` file (the ``limits`` mapping, bare
        or under a ``limits:`` key) instead of a platform file.
    catalog : bool
        Schema of a mount catalog (``tune --catalog FILE``) instead.
    """
    root: type[BaseModel] = Limits if limits_file else Platform
    sources = None
    if catalog:
        from eli_vib.config import catalog as catalogs  # deferred: tune's only

        root = catalogs.CatalogFile
        sources = [*MODEL_MODULES, catalogs]
    models_base.whole_schemas()
    schema = root.model_json_schema()
    docs = field_docs() if sources is None else _docs_of(sources)
    models: dict[str, type] = {}
    stack: list[type] = [Strict]
    while stack:
        sub: type
        for sub in stack.pop().__subclasses__():
            models[sub.__name__] = sub
            stack.append(sub)
    definitions = [*schema.get("$defs", {}).items(), (root.__name__, schema)]
    for cls_name, definition in definitions:
        merged: dict[str, str] = {}  # a subclass's docstring wins over its base's
        for base in reversed(getattr(models.get(cls_name), "__mro__", ())):
            merged.update(docs.get(base.__name__, {}))
        if definition.get("description"):
            definition["description"] = _plain(definition["description"])
        for field_name, prop in definition.get("properties", {}).items():
            if field_name in merged:
                prop["description"] = _plain(merged[field_name])
    if limits_file:
        defs = schema.pop("$defs", {})
        defs["Limits"] = schema
        schema = {
            "$defs": defs,
            "anyOf": [
                {"$ref": "#/$defs/Limits"},
                {
                    "type": "object",
                    "properties": {"limits": {"$ref": "#/$defs/Limits"}},
                    "required": ["limits"],
                    "additionalProperties": False,
                },
            ],
        }
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = (
        "eli-vib mount catalog"
        if catalog
        else "eli-vib limits"
        if limits_file
        else "eli-vib platform"
    )
    return schema


def _docs_of(modules: list[Any]) -> dict[str, dict[str, str]]:
    """:func:`field_docs` of the given modules' sources."""
    docs: dict[str, dict[str, str]] = {}
    for module in modules:
        _read_docs(Path(inspect.getfile(module)).read_text(encoding="utf-8"), docs)
    return docs


def _plain(text: str) -> str:
    """Docstring markup to plain text: ``code`` becomes `code`."""
    return text.replace("``", "`")
