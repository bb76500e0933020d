"""What the API functions share: the default ``note``, sizes, plot names."""

from __future__ import annotations

import sys
import warnings
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Union

from eli_vib.errors import EliVibWarning, UsageError
from eli_vib.report.common import LateProgress

if TYPE_CHECKING:  # types only: spectrum needs no modal analysis, nor a Design
    from eli_vib.analysis.modal import ModalResult
    from eli_vib.design import Design

Note = Callable[[str], None]
"""Receives each warning line (the command line prints it on stderr)."""
Guard = Callable[[Sequence[str | None]], None]
"""Called with the run's input files once they are known, before the analysis:
the command line refuses an output that would replace one of them there."""
Source = Union[str, Path, "Design", None]  # a string: Design is not imported
"""A platform: a path, ``"-"`` (standard input), None (``./eli-vib.yaml``,
else the built-in example) or a :class:`~eli_vib.design.Design`."""


def warn(message: str) -> None:
    """Default ``note``: a Python warning (:class:`~eli_vib.errors.EliVibWarning`)."""
    warnings.warn(message, EliVibWarning, stacklevel=3)


def no_guard(inputs: Sequence[str | None]) -> None:
    """Default ``guard``: nothing to refuse."""


def tell(note: Note, lines: Iterable[str], prefix: str = "warning: ") -> None:
    """Give each of ``lines`` to ``note`` with ``prefix``."""
    for line in lines:
        note(f"{prefix}{line}")


def path_of(source: str | Path | None) -> str | None:
    """A platform path as the config layer takes it (None stays None)."""
    return None if source is None else str(source)


def is_design(source: object) -> bool:
    """Whether ``source`` is a :class:`~eli_vib.design.Design`.

    Without importing :mod:`eli_vib.design` (``spectrum`` never needs it): no
    object is a Design before that module is imported.
    """
    design = sys.modules.get("eli_vib.design")
    return design is not None and isinstance(source, design.Design)


def file_of(source: Source) -> str | None:
    """The file a source names (None for a Design or the default file)."""
    return None if source is None or is_design(source) else str(source)


def file_only(source: object, command: str) -> str | None:
    """The path of a source that must be a file (its numbers are read by place)."""
    if is_design(source):
        raise UsageError(f"{command} reads the platform file itself: give its path")
    return None if source is None else str(source)


def parse_size(text: str | int) -> int:
    """``--max-output``: bytes, or a number with k, M, G (powers of 1024)."""
    if isinstance(text, int) and not isinstance(text, bool) and text > 0:
        return text
    units = {"k": 1024, "m": 1024**2, "g": 1024**3}
    t = str(text).strip().lower().removesuffix("b").removesuffix("i")
    factor = units.get(t[-1:], 1)
    number = t[:-1] if t[-1:] in units else t
    try:
        value = float(number) * factor
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise UsageError(f"--max-output {text}: not a size (bytes, or 500M, 2G)")
    return int(value)


def refuse_size(size: float, max_output: str | int | None, fmt: str, how: str) -> None:
    """Refuse an output estimated at ``size`` [bytes] above ``--max-output``."""
    if max_output is not None and size > parse_size(max_output):
        raise UsageError(
            f"the {fmt} output would be about {size / 1e6:,.0f} MB, more than "
            f"--max-output {max_output}: {how} (or raise --max-output)"
        )


@contextmanager
def progress_bar(label: str, show: bool) -> Iterator[LateProgress | None]:
    """A late progress bar on stderr (only with ``show``), removed at the end."""
    if not show:
        yield None
        return
    bar = LateProgress(label)
    try:
        yield bar
    finally:
        bar.close()


def refuse_unstable(result: ModalResult, command: str) -> None:
    """Refuse a response analysis of a platform its weight tips over."""
    st = result.stability
    if st is None or st.stable:
        return
    raise UsageError(
        f"the platform is statically unstable under its weight (load factor "
        f"{st.load_factor:.3g}): it has no {command} response to give; it "
        f"{st.advice()} (`eli-vib modal` says more; `gravity_stiffness: false` "
        "analyses the idealisation that leaves the weight out)"
    )
