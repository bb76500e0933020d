"""A cache of converted input files, so that a file seen before skips YAML and pydantic.

Validating a file needs PyYAML and pydantic, whose import and model building
cost more than the whole modal analysis. A file that converted once is stored
as its solver-ready :class:`~eli_vib.design.Design` (and, for ``check``, its
:class:`~eli_vib.checks.Limits`), keyed by a 256-bit BLAKE2b hash of the input bytes,
the name they were given by, and every source and data file of the installed
eli-vib package (found by walking the package, not from a list: an upgrade
or an edit never reuses a stale entry). Only inputs that converted are
stored: a bad file is read, and reported, every time.

The cache trusts nothing it reads:

* its folder (``$ELI_VIB_CACHE_DIR``, else ``$XDG_CACHE_HOME/eli-vib``, else
  ``~/.cache/eli-vib``; ``ELI_VIB_NO_CACHE=1`` turns it off) is created
  private (0700) and used only if it is a real directory owned by the user
  and writable by nobody else; otherwise eli-vib runs without it and says so
  once;
* entries are opened without following links, only as regular files, and
  read up to :data:`MAX_ENTRY_BYTES`;
* each entry carries a digest of its content under its key, so that an entry
  edited by hand, or copied from another key, is not used;
* every decoded array is checked for shape and finiteness and the cheap
  invariants are recomputed (inertia realisable, rotations orthonormal,
  stiffness non-negative); anything odd is a miss;
* new entries are written to a temporary file created exclusively in the
  folder, then renamed; clean-up removes only files named as entries are.
"""

from __future__ import annotations

import json
import os
import re
import stat
from collections.abc import Callable
from dataclasses import fields, is_dataclass
from pathlib import Path
from typing import Any

try:  # CPython's own BLAKE2: hashlib would load OpenSSL (~4 ms) for nothing here
    from _blake2 import blake2b
except ImportError:  # pragma: no cover - an interpreter without the module
    from hashlib import blake2b

import numpy as np

import eli_vib
from eli_vib import design as designs
from eli_vib.design import (
    Damping,
    Design,
    SeismicSpec,
    SymmetricLayout,
    System,
)
from eli_vib.physics.rigid_body import inertia_problem

FORMAT = 2
"""Version of the entry layout."""
MAX_ENTRY_BYTES = 8 * 1024 * 1024
"""Largest entry read [bytes]."""
MAX_ENTRIES = 256
"""Entries kept; the oldest are removed beyond this."""
ENTRY_NAME = re.compile(r"^[0-9a-f]{64}\.json$")
"""Names of entries: the clean-up touches nothing else."""

PACKAGE_SUFFIXES = (".py", ".yaml", ".json", ".typed")
"""The package's source and data files, which make the key."""

Warn = Callable[[str], None]

_package_digest: bytes | None = None
_warned = False


def package_files() -> list[Path]:
    """Every source and data file of the installed package (walked, not listed)."""
    root = str(Path(eli_vib.__file__).resolve().parent)
    return [Path(root, rel) for rel, _, _ in _fingerprints(root)]


def _fingerprints(root: str) -> list[tuple[str, int, int]]:
    """``(path relative to root, size, mtime_ns)`` of every file of the package.

    Sorted by path. ``os.scandir`` gives each file's status from the folder
    listing and one ``stat``: no file is opened, no path object built (reading
    and hashing the 130 files cost a cached run 10 ms, a tenth of ``import
    numpy``). Compiled files (``__pycache__``) are not walked.
    """
    found: list[tuple[str, int, int]] = []
    folders = [""]
    while folders:
        rel = folders.pop()
        with os.scandir(os.path.join(root, rel) if rel else root) as listing:
            for entry in listing:
                name = os.path.join(rel, entry.name) if rel else entry.name
                if entry.is_dir(follow_symlinks=False):
                    if entry.name != "__pycache__":
                        folders.append(name)
                elif entry.name.endswith(PACKAGE_SUFFIXES) and entry.is_file():
                    st = entry.stat()
                    found.append((name, st.st_size, st.st_mtime_ns))
    return sorted(found)


def package_digest() -> bytes:
    """Hash (BLAKE2b, 256 bits) of the version and every package file's status.

    A file is known by its path, size and modification time (nanoseconds), as
    CPython knows a source file behind its compiled ``.pyc`` (by its size and
    modification time): an edit, a reinstall or a ``git checkout`` changes
    them, and the key with them, without reading a file.
    """
    global _package_digest
    if _package_digest is None:
        root = str(Path(eli_vib.__file__).resolve().parent)
        h = _hash(f"eli-vib {eli_vib.__version__} {FORMAT}\n".encode())
        for rel, size, mtime_ns in _fingerprints(root):
            h.update(f"{rel}\0{size}\0{mtime_ns}\n".encode())
        _package_digest = h.digest()
    return _package_digest


def off() -> bool:
    """Whether the cache is turned off (``ELI_VIB_NO_CACHE`` set, not ``0``)."""
    return os.environ.get("ELI_VIB_NO_CACHE", "") not in ("", "0")


def key(*parts: bytes) -> str:
    """Cache key of the input parts (bytes and names), with the package digest.

    With the cache off, ``""``: no entry is read or written under it, and the
    package is not walked for nothing.
    """
    if off():
        return ""
    h = _hash(package_digest())
    for part in parts:
        h.update(len(part).to_bytes(8, "little") + part)
    return h.hexdigest()


def folder(warn: Warn | None = None) -> Path | None:
    """The cache folder, created private; None when off or not safe to use."""
    if off():
        return None
    if os.environ.get("ELI_VIB_CACHE_DIR"):
        path = Path(os.environ["ELI_VIB_CACHE_DIR"])
    else:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(Path.home(), ".cache")
        path = Path(base) / "eli-vib"
    try:
        path.mkdir(mode=0o700, parents=True, exist_ok=True)
        st = os.lstat(path)
    except OSError:
        return None
    problem = None
    if not stat.S_ISDIR(st.st_mode):
        problem = "is not a directory (a link?)"
    elif hasattr(os, "getuid") and st.st_uid != os.getuid():
        problem = "is owned by another user"
    elif st.st_mode & 0o022:
        problem = "is writable by other users"
    if problem is not None:
        _warn_once(warn, f"the cache folder {path} {problem}: running without it")
        return None
    return path


def _warn_once(warn: Warn | None, message: str) -> None:
    global _warned
    if warn is not None and not _warned:
        _warned = True
        warn(f"warning: {message}")


def _hash(data: bytes) -> Any:
    """A 256-bit BLAKE2b of ``data`` (64 hex digits, as the entries are named)."""
    return blake2b(data, digest_size=32)


def _digest(k: str, body: str) -> str:
    return _hash((k + "\0" + body).encode()).hexdigest()


def get(k: str, warn: Warn | None = None) -> dict[str, Any] | None:
    """The payload stored under ``k``, or None (missing, unsafe, or altered)."""
    where = folder(warn)
    if where is None:
        return None
    flags = os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
    try:
        fd = os.open(where / f"{k}.json", flags)
    except OSError:
        return None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_ENTRY_BYTES:
            return None
        with os.fdopen(fd, "rb", closefd=False) as fh:
            raw = fh.read(MAX_ENTRY_BYTES + 1)
    except OSError:
        return None
    finally:
        os.close(fd)
    try:
        entry = json.loads(raw.decode("utf-8"))
        body = entry["body"]
        if entry.get("key") != k or entry.get("digest") != _digest(k, body):
            raise Invalid("altered")
        payload = json.loads(body)
        if not isinstance(payload, dict):
            raise Invalid("not a mapping")
    except Exception:  # any failure at all (RecursionError included) is a miss
        discard(k)
        return None
    return payload


def discard(k: str) -> None:
    """Remove the entry under ``k`` (one that did not decode), if there is one.

    The name is the entry's own in the cache folder, and ``unlink`` removes a
    link itself, never what it points to.
    """
    where = folder()
    if where is not None:
        try:
            os.unlink(where / f"{k}.json")
        except OSError:
            pass


def put(k: str, payload: dict[str, Any], warn: Warn | None = None) -> None:
    """Store a payload under ``k``; any failure is ignored (it is a cache)."""
    where = folder(warn)
    if where is None:
        return
    body = json.dumps(payload, allow_nan=False, separators=(",", ":"))
    text = json.dumps({"key": k, "digest": _digest(k, body), "body": body})
    tmp = where / f".{k}.{os.urandom(6).hex()}.tmp"
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0)
    try:
        fd = os.open(tmp, flags, 0o600)
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, where / f"{k}.json")  # replaces a planted link itself
    except (OSError, ValueError):
        try:
            tmp.unlink()
        except OSError:
            pass
        return
    _clean(where)


def _clean(where: Path) -> None:
    """Keep the newest MAX_ENTRIES entries; touch only entry-named files."""
    try:
        entries = [
            (e.stat(follow_symlinks=False).st_mtime, e.path)
            for e in os.scandir(where)
            if ENTRY_NAME.match(e.name) and e.is_file(follow_symlinks=False)
        ]
    except OSError:
        return
    entries.sort()
    for _, path in entries[:-MAX_ENTRIES]:
        try:
            os.unlink(path)
        except OSError:
            pass


# --- encoding: plain JSON, decoded through an allow-list of classes ------------


class Invalid(ValueError):
    """An entry that does not decode into valid solver data."""


_CLASSES: dict[str, type] = {
    cls.__name__: cls
    for cls in (
        System,
        SymmetricLayout,
        Damping,
        Design,
        SeismicSpec,
    )
}
_DESIGN_PARTS = ("AirSprings", "StiffnessTable", "Drive")
"""Classes :mod:`eli_vib.design` defines on first use (an entry of a platform
on plain springs without excitations never names them)."""
_CHECK_CLASSES = (
    "Limits",
    "ModeLimit",
    "ModePair",
    "AvoidBand",
    "GroundCheck",
    "HumanCheck",
    "SupportForceCheck",
    "SupportLoadCheck",
    "SeismicLimits",
    "SeismicPointCheck",
)
"""The limits' classes, from :mod:`eli_vib.checks` (imported only for them, so
that a cached ``modal`` does not import the checks)."""


def _class(name: str) -> type | None:
    cls = _CLASSES.get(name)
    if cls is None and name in _DESIGN_PARTS:
        cls = _CLASSES[name] = getattr(designs, name)
    if cls is None and name in _CHECK_CLASSES:
        import eli_vib.checks  # deferred: only limits need it

        cls = _CLASSES[name] = getattr(eli_vib.checks, name)
    return cls


def encode(obj: Any) -> Any:
    """JSON-ready form of the solver data (dataclasses, arrays, complex)."""
    if is_dataclass(obj) and not isinstance(obj, type):
        return {
            "__class__": type(obj).__name__,
            **{f.name: encode(getattr(obj, f.name)) for f in fields(obj)},
        }
    if isinstance(obj, np.ndarray):
        kind = "c" if np.iscomplexobj(obj) else "f"
        flat = obj.astype(complex if kind == "c" else float).ravel()
        data = (
            [[z.real, z.imag] for z in flat.tolist()] if kind == "c" else flat.tolist()
        )
        return {"__array__": kind, "shape": list(obj.shape), "data": data}
    if isinstance(obj, complex):
        return {"__complex__": [obj.real, obj.imag]}
    if isinstance(obj, dict):
        return {"__dict__": [[k, encode(v)] for k, v in obj.items()]}
    if isinstance(obj, tuple):
        return {"__tuple__": [encode(v) for v in obj]}
    if isinstance(obj, list):
        return [encode(v) for v in obj]
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    raise TypeError(f"cannot cache a {type(obj).__name__}")


def decode(data: Any) -> Any:
    """Rebuild what :func:`encode` made; raises :class:`Invalid` on anything odd.

    Any failure at all (deep nesting, a wrong shape, a class given odd
    fields) is :class:`Invalid`: an entry is a miss, never an error.
    """
    try:
        return _decode(data)
    except Invalid:
        raise
    except Exception as exc:
        raise Invalid(f"{type(exc).__name__}") from None


def _decode(data: Any) -> Any:
    if isinstance(data, list):
        return [_decode(v) for v in data]
    if not isinstance(data, dict):
        if data is None or isinstance(data, (bool, int, float, str)):
            return data
        raise Invalid("unexpected value")
    if "__array__" in data:
        return _array(data)
    if "__complex__" in data:
        re_, im = data["__complex__"]
        return complex(float(re_), float(im))
    if "__tuple__" in data:
        return tuple(_decode(v) for v in data["__tuple__"])
    if "__dict__" in data:
        return {str(k): _decode(v) for k, v in data["__dict__"]}
    cls = _class(str(data.get("__class__")))
    if cls is None:
        raise Invalid("unknown class")
    kwargs = {k: _decode(v) for k, v in data.items() if k != "__class__"}
    try:
        return cls(**kwargs)
    except (TypeError, ValueError) as exc:  # the dataclasses validate themselves
        raise Invalid(str(exc)) from None


def _array(data: dict[str, Any]) -> np.ndarray:
    shape = tuple(int(n) for n in data["shape"])
    if data["__array__"] == "c":
        pairs = np.asarray(data["data"], dtype=float).reshape(-1, 2)
        arr = (pairs[:, 0] + 1j * pairs[:, 1]).reshape(shape)
    else:
        arr = np.asarray(data["data"], dtype=float).reshape(shape)
    if not np.all(np.isfinite(arr)):
        raise Invalid("non-finite array")
    return arr


def check_design(design: Any) -> Design:
    """Recompute the cheap invariants of a decoded Design (else :class:`Invalid`)."""
    try:
        return _check_design(design)
    except Invalid:
        raise
    except Exception as exc:  # a field of the wrong type: a miss, never an error
        raise Invalid(f"{type(exc).__name__}") from None


def _check_design(design: Any) -> Design:
    if not isinstance(design, Design) or not isinstance(design.system, System):
        raise Invalid("not a design")
    s = design.system
    n = len(s.support_names)
    shapes = {
        "positions": (n, 3),
        "rotations": (n, 3, 3),
        "k": (n, 3),
        "kr": (n, 3),
        "c": (n, 3),
    }
    for name, shape in shapes.items():
        value = getattr(s, name)
        if not isinstance(value, np.ndarray) or value.shape != shape:
            raise Invalid(f"{name} has the wrong shape")
    if n == 0 or not (np.isfinite(s.mass) and s.mass > 0):
        raise Invalid("no supports or a bad mass")
    if np.any(s.k < 0) or np.any(s.kr < 0) or np.any(s.c < 0):
        raise Invalid("negative coefficients")
    if s.inertia.shape != (3, 3) or inertia_problem(s.inertia) is not None:
        raise Invalid("inertia not realisable")
    eye = np.einsum("nji,njk->nik", s.rotations, s.rotations)
    if not np.allclose(eye, np.eye(3), atol=1e-9):
        raise Invalid("rotations not orthonormal")
    for p in s.points.values():
        if not isinstance(p, np.ndarray) or p.shape != (3,):
            raise Invalid("bad point")
    return design
