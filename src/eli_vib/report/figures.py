"""What every picture shares: the figure, its stamp, PNG/SVG output, inline SVG.

matplotlib is optional (``eli-vib[plot]``) and imported only here, inside
:func:`new_figure`, so no path that does not draw pays for it. Every chart
module builds on these four calls::

    fig = new_figure(width=9.5, height=6.0)   # Agg, no pyplot state
    ...draw on fig.subplots()...
    stamp(fig, "ELI-NP platform: modes", "configs/eli-np-platform.yaml")
    save(fig, "modes.png")                     # or svg_text(fig) for HTML

Axis labels carry SI units in brackets (``velocity [µm/s RMS]``,
``receptance [m/N]``, ``transmissibility [-]``).
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

from eli_vib import __version__

MISSING_MATPLOTLIB = (
    "plotting needs matplotlib: pip install matplotlib (or, from the eli-vib "
    "source folder, pip install '.[plot]')"
)
"""Message of the ImportError raised when matplotlib is not installed."""

FORMATS = {".png": "png", ".svg": "svg"}
"""File suffixes a picture may have, and their formats."""

PNG_DPI = 100
"""Resolution of PNG files: a 9.5 in wide figure is 950 px, readable at 100 %."""


def plot_format(path: str | Path) -> str:
    """The format (``"png"`` or ``"svg"``) of a picture file, by its suffix.

    Raises
    ------
    ValueError
        If the suffix is neither ``.png`` nor ``.svg``.
    """
    name = Path(path).name.lower()  # ".png" alone is a file name too
    fmt = next((f for s, f in FORMATS.items() if name.endswith(s)), None)
    if fmt is None:
        raise ValueError(f"plot file must end in .png or .svg, got {Path(path).name!r}")
    return fmt


def new_figure(width: float = 9.5, height: float = 6.0) -> Any:
    """An empty matplotlib Figure on the Agg canvas (constrained layout).

    Raises
    ------
    ImportError
        With :data:`MISSING_MATPLOTLIB` when matplotlib is not installed.
    """
    try:
        # deferred: matplotlib is optional and slow to import
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as exc:
        raise ImportError(MISSING_MATPLOTLIB) from exc
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)  # Agg backend, no pyplot global state
    return fig


def stamp(fig: Any, title: str, source: str | None = None) -> None:
    """Title the figure (with the platform's file) and sign it with the version.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    title : str
        What the picture shows, with the platform's name.
    source : str, optional
        The input file (shown after the title); None for none (an API Design).
    """
    fig.suptitle(title if not source else f"{title}\n{source}", fontsize="medium")
    fig.text(
        0.995,
        0.003,
        f"eli-vib {__version__}",
        ha="right",
        va="bottom",
        fontsize="x-small",
        color="0.45",
    )


def save(fig: Any, path: str | Path) -> Path:
    """Write ``fig`` to ``path``; the suffix (.png or .svg) picks the format."""
    out = Path(path)
    fmt = plot_format(out)
    _savefig(fig, out, fmt)
    return out


def svg_text(fig: Any) -> str:
    """The figure as an ``<svg>`` element to inline in HTML (no XML prolog)."""
    buf = io.StringIO()
    _savefig(fig, buf, "svg")
    text = buf.getvalue()
    return text[text.index("<svg") :]


def png_bytes(fig: Any) -> bytes:
    """The figure as PNG bytes (for a data URI)."""
    buf = io.BytesIO()
    _savefig(fig, buf, "png")
    return buf.getvalue()


def _savefig(fig: Any, target: Any, fmt: str) -> None:
    """``fig.savefig`` with reproducible bytes.

    No date in the metadata, and SVG element ids from a fixed salt
    (matplotlib salts them with a fresh ``uuid4`` otherwise): the same input
    gives the same file, in one process or two.
    """
    from matplotlib import rc_context  # deferred: drawing only

    with rc_context({"svg.hashsalt": "eli-vib"}):
        fig.savefig(target, format=fmt, dpi=PNG_DPI, metadata=_metadata(fmt))


def _metadata(fmt: str) -> dict[str, Any]:
    """File metadata without a date, so that the same input gives the same file."""
    if fmt == "svg":
        return {"Date": None, "Creator": f"eli-vib {__version__}"}
    return {"Software": f"eli-vib {__version__}"}
