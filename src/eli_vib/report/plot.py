"""Plots written straight to a file (matplotlib is optional: ``eli-vib[plot]``).

The commands' pictures are built by the ``report/charts_*.py`` modules on
:mod:`eli_vib.report.figures`; this module keeps the generic
:func:`plot_sweep` and :func:`plot_study`, the call of
``StudyRun.plot`` (drawn by :func:`eli_vib.report.charts_response.study_figure`).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from eli_vib.report import figures
from eli_vib.report.figures import FORMATS, MISSING_MATPLOTLIB

__all__ = [
    "FORMATS",
    "MISSING_MATPLOTLIB",
    "plot_study",
    "plot_sweep",
]


def plot_sweep(
    path: str | Path,
    freq_hz: ArrayLike,
    response_by_name: Mapping[str, ArrayLike],
    natural_hz: ArrayLike,
    title: str,
) -> Path:
    """Draw amplitude and phase of a frequency sweep to a PNG or SVG file.

    Parameters
    ----------
    path : str or Path
        Output file; the suffix (``.png`` or ``.svg``) selects the format.
    freq_hz : array_like, shape (n_freq,)
        Frequencies [Hz].
    response_by_name : mapping of str to array_like, shape (n_freq,)
        Complex response per curve, e.g. ``{"Z [m]": q[:, 2]}``; the name is
        the legend entry (put the unit in it).
    natural_hz : array_like
        Natural frequencies [Hz], drawn as vertical dashed lines.
    title : str
        Figure title.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ImportError
        If matplotlib is not installed.
    ValueError
        If the suffix is neither ``.png`` nor ``.svg``.

    Notes
    -----
    Amplitude is drawn log-log and phase [deg] against log frequency.
    Points that are zero, infinite (undamped resonance) or at 0 Hz cannot be
    drawn on log axes and are left as gaps.
    """
    out, fig = _figure(path, height=6.5)
    f = np.asarray(freq_hz, dtype=float)
    ax_amp, ax_phase = fig.subplots(2, 1, sharex=True)
    drawn = False
    for name, values in response_by_name.items():
        v = np.asarray(values, dtype=complex)
        if v.shape != f.shape:
            raise ValueError(f"response {name!r} must have the shape of freq_hz")
        amp = np.abs(v)
        ok = np.isfinite(v) & (amp > 0) & (f > 0)
        if not ok.any():
            continue
        drawn = True
        ax_amp.plot(f[ok], amp[ok], label=name)
        phase = np.where(ok, np.degrees(np.angle(np.where(ok, v, 1.0))), np.nan)
        ax_phase.plot(f[f > 0], phase[f > 0], label=name)
    positive = f[f > 0]
    if positive.size > 1 and positive.max() > positive.min():
        lo, hi = float(positive.min()), float(positive.max())
        label: str | None = "natural frequency"
        for fn in np.asarray(natural_hz, dtype=float).ravel():
            if np.isfinite(fn) and lo <= fn <= hi:
                for ax in (ax_amp, ax_phase):
                    ax.axvline(
                        fn,
                        color="0.5",
                        linestyle="--",
                        linewidth=0.8,
                        label=label if ax is ax_amp else None,
                    )
                label = None
        ax_amp.set_xlim(lo, hi)
    ax_amp.set_xscale("log")
    if drawn:
        ax_amp.set_yscale("log")
    ax_amp.set_ylabel("amplitude")
    ax_phase.set_ylabel("phase [deg]")
    ax_phase.set_xlabel("frequency [Hz]")
    ax_phase.set_ylim(-180.0, 180.0)
    ax_phase.set_yticks(np.arange(-180, 181, 90))
    for ax in (ax_amp, ax_phase):
        ax.grid(True, which="both", linewidth=0.3)
    if drawn or label is None:  # beside the axes, where it hides no curve
        handles, labels = ax_amp.get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside right upper", fontsize="small")
    figures.stamp(fig, title)
    figures.save(fig, out)
    return out


def _figure(path: str | Path, height: float = 6.0) -> tuple[Path, Any]:
    """An Agg figure for ``path`` (PNG or SVG), or ImportError/ValueError."""
    out = Path(path)
    figures.plot_format(out)  # a bad suffix before matplotlib is imported
    return out, figures.new_figure(9.5, height)


def plot_study(
    path: str | Path,
    result: Any,
    limits: Any,
    title: str,
    *,
    histogram: bool = False,
    source: str | None = None,
) -> Path:
    """Draw a study to ``path`` (.png or .svg): see ``study_figure``.

    One varied parameter: the six frequencies against it (the limits' band
    shaded); two: the worst-margin map with its zero contour; a tolerance
    study: the histograms of the six frequencies, each on its own range.

    Parameters
    ----------
    path : str or Path
        ``.png`` or ``.svg`` file.
    result : eli_vib.analysis.study.StudyResult
        The cases.
    limits : eli_vib.checks.Limits or None
        Limits of the study: the ``frequency_hz`` band is drawn.
    title : str
        Figure title.
    histogram : bool
        A tolerance study: histograms of the frequencies.
    source : str, optional
        The platform file, stamped under the title.
    """
    from eli_vib.report.charts_response import study_figure  # deferred: drawing

    out = Path(path)
    figures.plot_format(out)  # a bad suffix before anything is drawn
    fig = study_figure(result, limits, title, source, histogram=histogram)
    figures.save(fig, out)
    return out
