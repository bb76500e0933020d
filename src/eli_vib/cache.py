"""Cache of validated platforms, so that ``eli-vib modal`` can skip pydantic.

Validating a file needs pydantic, whose import and schema building cost more
than the whole modal analysis. A file that validated once is stored as its
solver-ready :class:`~eli_vib.system.System`, keyed by the SHA-256 of its
bytes, of eli-vib's version and of the source of the modules that validate
and convert it (so an upgrade or an edit of those never reuses a stale entry).
Only valid files are cached: an invalid file is validated, and reported,
every time.

The cache lives in ``$ELI_VIB_CACHE_DIR``, else ``$XDG_CACHE_HOME/eli-vib``,
else ``~/.cache/eli-vib``; ``ELI_VIB_NO_CACHE=1`` turns it off. Entries are
small JSON files written atomically; a cache that cannot be read or written
is ignored.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from eli_vib import __version__
from eli_vib.system import SymmetricLayout, System

FORMAT = 1
"""Version of the entry layout."""
_SOURCES = (
    "model.py",
    "system.py",
    "loader.py",
    "files.py",
    "rigid_body.py",
    "cache.py",
)
MAX_ENTRIES = 512
"""Entries kept; the oldest are removed beyond this."""


def cache_dir() -> Path | None:
    """Directory of the cache, or None when it is turned off."""
    if os.environ.get("ELI_VIB_NO_CACHE", "") not in ("", "0"):
        return None
    if os.environ.get("ELI_VIB_CACHE_DIR"):
        return Path(os.environ["ELI_VIB_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(Path.home(), ".cache")
    return Path(base) / "eli-vib"


def key(raw: bytes) -> str:
    """Cache key of a file's bytes."""
    h = hashlib.sha256()
    h.update(f"eli-vib {__version__} format {FORMAT}\n".encode())
    here = Path(__file__).parent
    for name in _SOURCES:
        h.update(name.encode())
        h.update((here / name).read_bytes())
    h.update(raw)
    return h.hexdigest()


def _encode(s: System) -> dict[str, Any]:
    sym = s.symmetric
    return {
        "mass": s.mass,
        "inertia": s.inertia.tolist(),
        "positions": s.positions.tolist(),
        "rotations": s.rotations.tolist(),
        "k": s.k.tolist(),
        "kr": s.kr.tolist(),
        "c": s.c.tolist(),
        "support_names": list(s.support_names),
        "points": {n: p.tolist() for n, p in s.points.items()},
        "name": s.name,
        "symmetric": None
        if sym is None
        else {
            "a": sym.a,
            "b": sym.b,
            "h": sym.h,
            "k": sym.k.tolist(),
            "c": sym.c.tolist(),
        },
    }


def _decode(d: dict[str, Any]) -> System:
    sym = d["symmetric"]
    arr = np.asarray
    return System(
        mass=float(d["mass"]),
        inertia=arr(d["inertia"], dtype=float),
        positions=arr(d["positions"], dtype=float).reshape(-1, 3),
        rotations=arr(d["rotations"], dtype=float).reshape(-1, 3, 3),
        k=arr(d["k"], dtype=float).reshape(-1, 3),
        kr=arr(d["kr"], dtype=float).reshape(-1, 3),
        c=arr(d["c"], dtype=float).reshape(-1, 3),
        support_names=tuple(d["support_names"]),
        points={n: arr(p, dtype=float) for n, p in d["points"].items()},
        name=d["name"],
        symmetric=None
        if sym is None
        else SymmetricLayout(
            a=sym["a"], b=sym["b"], h=sym["h"], k=arr(sym["k"]), c=arr(sym["c"])
        ),
    )


def get(raw: bytes) -> System | None:
    """The cached system of these file bytes, or None."""
    folder = cache_dir()
    if folder is None:
        return None
    try:
        entry = json.loads((folder / f"{key(raw)}.json").read_text(encoding="utf-8"))
        return _decode(entry["system"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def put(raw: bytes, system: System) -> None:
    """Store the system of a file that validated; failures are ignored."""
    folder = cache_dir()
    if folder is None:
        return
    try:
        folder.mkdir(parents=True, exist_ok=True)
        target = folder / f"{key(raw)}.json"
        tmp = target.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps({"format": FORMAT, "system": _encode(system)}))
        os.replace(tmp, target)
        entries = sorted(folder.glob("*.json"), key=lambda p: p.stat().st_mtime)
        for old in entries[:-MAX_ENTRIES]:
            old.unlink(missing_ok=True)
    except OSError:
        return
