"""config.models in five modules: every model importable from models, every docstring in the schema."""

from __future__ import annotations

import inspect

from pydantic import BaseModel

from eli_vib.config import (
    models,
    models_base,
    models_limits,
    models_sections,
    models_supports,
    schema,
)


def test_every_model_is_importable_from_models():
    for module in (models_base, models_supports, models_limits, models_sections):
        for name, obj in vars(module).items():
            if inspect.isclass(obj) and issubclass(obj, BaseModel):
                if obj.__module__ == module.__name__:
                    assert getattr(models, name) is obj, name


def test_every_field_of_every_module_has_its_docstring_in_the_schema():
    # The descriptions come from the sources of all three modules: one field
    # of a class from each, and every documented field of every class.
    platform = schema.json_schema()
    limits = schema.json_schema(limits_file=True)
    defs = {**platform["$defs"], **limits["$defs"]}
    assert defs["Body"]["properties"]["mass"]["description"].startswith("Mass")
    assert defs["Limits"]["properties"]["frequency_hz"]["description"]
    assert defs["SeismicSection"]["properties"]["spectrum"]["description"]
    docs = schema.field_docs()
    for cls_name, fields in docs.items():
        if cls_name not in defs:
            continue
        for field in fields:
            props = defs[cls_name].get("properties", {})
            if field in props:
                assert props[field].get("description"), (cls_name, field)
