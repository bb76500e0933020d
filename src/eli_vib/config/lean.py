"""pydantic without the standard modules it loads for types the input models never use.

``pydantic.types`` (which every model needs: ``FieldInfo``, ``Tag``,
``Discriminator``) runs ``import secrets`` at import time, for the equality of
its ``Secret`` types only. ``secrets`` loads ``hmac``, ``hashlib`` with OpenSSL
and ``random``: about 5 ms, 4 % of ``import numpy``, on the path of every file
not seen before, for nothing the models do. Imported before pydantic (by
:mod:`eli_vib.config.models_base`, first), this module puts in its place a
stand-in whose first use of any name loads the real module and answers from
it: ``secrets.token_hex(8)`` works wherever it is called, the real module
takes the stand-in's place in ``sys.modules`` then, and nothing is loaded
until something asks.

(:func:`importlib.util.LazyLoader` would load the module at once on Python
3.11: ``import secrets`` itself asks the module for its ``__spec__``.)
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import Any

_SPARED = "secrets"


def _spare(name: str) -> None:
    """Put a stand-in for the module ``name`` that loads it on first use."""
    if name in sys.modules:
        return
    stand_in = types.ModuleType(name, f"eli-vib's stand-in: {name} loads on first use")

    def __getattr__(attr: str) -> Any:
        if sys.modules.get(name) is stand_in:
            del sys.modules[name]
        real = importlib.import_module(name)  # by name: only when first used
        stand_in.__dict__.update(
            {k: v for k, v in vars(real).items() if k != "__getattr__"}
        )
        return getattr(real, attr)

    stand_in.__getattr__ = __getattr__  # type: ignore[method-assign]
    sys.modules[name] = stand_in


_spare(_SPARED)
