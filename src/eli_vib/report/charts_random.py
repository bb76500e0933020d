"""The picture of ``eli-vib random``: input and response PSDs, RMS in the legend.

matplotlib comes only through :func:`eli_vib.report.figures.new_figure`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from eli_vib.analysis.random_vibration import RandomResult
from eli_vib.report.common import fmt
from eli_vib.report.figures import new_figure, stamp

DECADES_SHOWN = 1e-8
"""A response panel shows from this fraction of its highest PSD up (a log
axis would otherwise reach down to the round-off of the axes that hardly
move)."""

WHAT = ("dof", "points", "supports")
"""What the response panels show."""

_UNITS = {
    "relative_displacement": ("relative displacement PSD [m²/Hz]", "m"),
    "absolute_acceleration": ("absolute acceleration PSD [(m/s²)²/Hz]", "m/s²"),
    "deformation": ("support stroke PSD [m²/Hz]", "m"),
    "force": ("support force PSD [N²/Hz]", "N"),
}


def _panels(result: RandomResult, what: str) -> list[tuple[str, str, list[int]]]:
    """(quantity, ylabel, series indices) of each response panel."""
    out = []
    if what == "dof":
        for q in ("absolute_acceleration", "relative_displacement"):
            idx = [
                k
                for k, p in enumerate(result.paths)
                if p[0] == q and not p[1].startswith("phi")
            ]
            out.append((q, _UNITS[q][0], idx))
    else:
        top = "points" if what == "points" else "supports"
        kinds = (
            ("absolute_acceleration", "relative_displacement")
            if what == "points"
            else ("force", "deformation")
        )
        for q in kinds:
            idx = [k for k, p in enumerate(result.paths) if p[0] == top and p[2] == q]
            out.append((q, _UNITS[q][0], idx))
    return [(q, lab, [k for k in idx if result.rms[k] > 0]) for q, lab, idx in out]


def _positive(y: np.ndarray) -> np.ndarray:
    return np.where(y > 0, y, np.nan)


def random_figure(
    result: RandomResult, title: str, source: str | None = None, *, what: str = "dof"
) -> Any:
    """Input PSDs above the response PSDs, log-log, each RMS in the legend.

    Parameters
    ----------
    result : RandomResult
    title, source : str
        What and the platform's name; the platform file.
    what : {"dof", "points", "supports"}
        The body's translations (absolute acceleration and relative
        displacement), each named point's, or each support's force and
        stroke (own axes).

    Returns
    -------
    matplotlib.figure.Figure
        Axes 0 the inputs (one line per input, its PSD on the grid), then
        one axes per response quantity (one line per series with an RMS
        above zero, in the order of ``result.paths``).
    """
    if what not in WHAT:
        raise ValueError(f"what must be one of {', '.join(WHAT)}")
    panels = _panels(result, what)
    fig = new_figure(9.5, 2.0 + 2.6 * (1 + len(panels)))
    axes = list(fig.subplots(1 + len(panels), 1, sharex=True, squeeze=False)[:, 0])
    f = result.frequency_hz
    ax = axes[0]
    kinds = {i.kind for i in result.inputs}
    for i, s, rms in zip(
        result.inputs, result.input_psd, result.input_rms, strict=True
    ):
        unit = "m/s²" if i.kind == "base" else "N"
        ax.loglog(
            f,
            _positive(s),
            label=f"{i.label}: {fmt(float(rms))} {unit} RMS",
            gid="input",
        )
    ax.set_ylabel(
        "floor acceleration PSD [(m/s²)²/Hz]"
        if kinds == {"base"}
        else "force PSD [N²/Hz]"
        if kinds == {"force"}
        else "input PSD [(m/s²)²/Hz], [N²/Hz]"
    )
    ax.set_title("input", fontsize="small", loc="left")
    for ax, (q, label, idx) in zip(axes[1:], panels, strict=True):
        for k in idx:
            p = result.paths[k]
            name = p[-1] if len(p) == 2 else f"{p[1]} {p[-1]}"
            unit = _UNITS[q][1]
            ax.loglog(
                f,
                _positive(result.psd[k]),
                label=f"{name}: {fmt(float(result.rms[k]))} {unit} RMS",
                linewidth=0.9,
            )
        ax.set_ylabel(label)
        if idx:
            # eight decades below the highest peak: what carries the RMS
            top = float(np.max(result.psd[idx]))
            ax.set_ylim(top * DECADES_SHOWN, top * 3.0)
        else:
            ax.text(0.5, 0.5, "nothing moves", transform=ax.transAxes, ha="center")
    for ax in axes:
        ax.grid(True, which="both", linewidth=0.3)
        if ax.lines:
            ax.legend(fontsize="x-small", loc="best")
    axes[-1].set_xlabel("frequency [Hz]")
    stamp(fig, title, source)
    return fig
