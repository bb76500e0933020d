"""Nested input models checked by their own validators, built (and defined) when used.

The first validation of a file builds the validators of the models it
validates; pydantic builds a model's validator whole, with the validators of
every model its fields name, at any depth. A platform file uses few of them
(one kind of supports, few of the optional sections): a field annotated with
:data:`OWN_VALIDATOR` leaves its model out of the enclosing validator, so that
only the models a file gives are built. :data:`MODELS` lists every input
model (:class:`~eli_vib.config.models_base.Strict` adds each), for
:func:`whole_schemas`, which the JSON Schema needs.
"""

# isort: split
import importlib
import typing
from typing import Annotated, Any, ClassVar

from pydantic import BaseModel, GetCoreSchemaHandler
from pydantic_core import CoreSchema, core_schema

MODELS: list[type[BaseModel]] = []
"""Every input model, in the order of definition."""


class _OwnValidator:
    """Annotation: a model field checked by the model's own validator, built when used.

    ``Annotated[Inertia, OWN_VALIDATOR]`` validates like ``Inertia``: the same
    errors (pydantic prefixes the nested errors with the field's path), the
    same value. But the enclosing model's validator does not contain the
    nested model's: that is built only when a file gives the field. A platform
    file uses few of the models (one kind of supports, few of the optional
    sections), so its first validation builds only those. With ``where``
    (``"module:Name"``, on ``Annotated[Any, ...]``) the model is also defined
    only then: its module is imported when a file gives the field.

    The JSON Schema needs every model's whole schema: :func:`whole_schemas`
    rebuilds the models with their nested models' schemas inlined, exactly as
    they are without the annotation.
    """

    __slots__ = ("where",)
    whole = False
    """Set by :func:`whole_schemas`: each field's schema is its model's."""
    modules: ClassVar[set[str]] = set()
    """The modules of the models named by ``where``."""

    def __init__(self, where: str = "") -> None:
        self.where = where
        if where:
            _OwnValidator.modules.add(where.partition(":")[0])

    def own_model(self, source: Any) -> Any:
        """The model of a field annotated ``source`` (imported if named)."""
        if not self.where:
            return source
        module, _, name = self.where.partition(":")
        # deferred on purpose: the model is defined when a file first gives it
        return getattr(importlib.import_module(module), name)

    def __get_pydantic_core_schema__(
        self, source: Any, handler: GetCoreSchemaHandler
    ) -> CoreSchema:
        if _OwnValidator.whole:
            return handler(self.own_model(source))
        found: list[type[BaseModel]] = []

        def validate(value: Any) -> Any:
            if not found:
                found.append(self.own_model(source))
            return found[0].__pydantic_validator__.validate_python(value)

        return core_schema.no_info_plain_validator_function(validate)


OWN_VALIDATOR = _OwnValidator()
"""Marks a model field validated by its model's own validator (see above)."""


def own_validator(where: str) -> _OwnValidator:
    """:data:`OWN_VALIDATOR` for the model ``"module:Name"``, defined on first use."""
    return _OwnValidator(where)


def own_model(annotation: Any) -> Any:
    """The type of ``annotation``, a model named by :func:`own_validator` imported."""
    while typing.get_origin(annotation) is Annotated:
        inner, *metadata = typing.get_args(annotation)
        for meta in metadata:
            if isinstance(meta, _OwnValidator):
                inner = meta.own_model(inner)
        annotation = inner
    return annotation


def whole_schemas() -> None:
    """Rebuild every input model as if without :data:`OWN_VALIDATOR` (for the schema).

    Every model is defined (the modules of models defined on first use are
    imported), then each is rebuilt after the models it uses: each then takes
    their whole schemas, whatever was built before.
    """
    if _OwnValidator.whole:
        return
    _OwnValidator.whole = True
    for module in sorted(_OwnValidator.modules):
        importlib.import_module(module)  # deferred on purpose: see own_model
    done: set[type[BaseModel]] = set()

    def rebuild(model: type[BaseModel]) -> None:
        if model in done:
            return
        done.add(model)
        for used in _models_used(model):
            rebuild(used)
        model.model_rebuild(force=True)

    for model in list(MODELS):
        rebuild(model)


def _models_used(model: type[BaseModel]) -> list[type[BaseModel]]:
    """The models that the fields of ``model`` name (at any depth of their types)."""
    found: list[type[BaseModel]] = []
    stack = [own_model(f.annotation) for f in model.model_fields.values()]
    while stack:
        ann = stack.pop()
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            found.append(ann)
        else:
            stack.extend(own_model(a) for a in typing.get_args(ann))
    return found
