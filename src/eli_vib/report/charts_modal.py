"""Mode shapes and the model, in three orthographic views (``modal --plot``).

Two pictures, each built from result objects and returned as a matplotlib
Figure (matplotlib only through :func:`eli_vib.report.figures.new_figure`, so
importing this module costs nothing on a path that does not draw):

- :func:`modes_figure`: one row per mode, three views (top x-y, front x-z,
  side y-z) of the body displaced by the scaled mode shape over the body at
  rest;
- :func:`model_figure`: the model itself (supports with their names and own
  axes where rotated, named points, the centre of mass, the footprint).

The body is drawn as the outline of its supports, named points and centre of
mass: their convex hull in each view. A mode moves every one of those points
by ``u = X + phi x r`` (``r`` from the CM, :func:`physics.rigid_body.
point_transform`); the displaced outline is the hull of the moved points in
the view, the silhouette of the moved body (a rotation out of the view's
plane changes which points bound it, so the moved hull is taken anew).

Every line a test reads carries a label (``Line2D.get_label()``):
``"at rest"``, ``"displaced"``, ``"springs"``, ``"supports"``, ``"points"``,
``"CM"`` (and ``"footprint"``, ``"floor"``, ``"own x"``... in the model).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from eli_vib import AXES, DOF_NAMES
from eli_vib.analysis.modal import ModalResult
from eli_vib.design import Design, System
from eli_vib.physics.rigid_body import point_transform
from eli_vib.report import figures

VIEWS: tuple[tuple[str, int, int], ...] = (
    ("top (x-y)", 0, 1),
    ("front (x-z)", 0, 2),
    ("side (y-z)", 1, 2),
)
"""The three orthographic views: name, horizontal and vertical body axis."""

SHAPE_SCALE = 0.15
"""Each mode is drawn with its largest point displacement equal to this
fraction of the body's largest dimension (the same rule for every mode)."""

FLOOR_GAP = 0.2
"""The floor is drawn this fraction of the body's size below the lowest
support: more than the drawn displacement, so no spring turns inside out."""

NAMED_AT_MOST = 12
"""Supports (and, separately, named points) are named in the views only up
to this many: more names would cover each other."""

AXIS_LENGTH = 0.08
"""Length of a rotated support's own axes in the model, a fraction of size."""

REST = {"color": "0.55", "linestyle": "--", "linewidth": 0.9}
"""Style of the body at rest."""


@dataclass(frozen=True)
class Body:
    """The points that outline a body: supports, named points, CM.

    Attributes
    ----------
    names : tuple of str
        Name of each point (``"CM"`` for the centre of mass).
    kinds : ndarray of str, shape (n,)
        ``"support"``, ``"point"`` or ``"cm"``.
    xyz : ndarray, shape (n, 3)
        Positions relative to the centre of mass [m].
    """

    names: tuple[str, ...]
    kinds: np.ndarray
    xyz: np.ndarray

    @property
    def size(self) -> float:
        """The body's largest dimension: the widest extent of its points [m].

        1 m when every point is at the CM (nothing to measure the body by).
        """
        extent = float(np.max(np.ptp(self.xyz, axis=0)))
        return extent if extent > 0 else 1.0

    def of(self, kind: str) -> np.ndarray:
        """Which points are of ``kind`` (a boolean mask)."""
        return np.asarray(self.kinds == kind)


def body_of(system: System) -> Body:
    """The outline points of a system: its supports, named points and CM."""
    names = (*system.support_names, *system.points, "CM")
    kinds = np.array(
        ["support"] * len(system.support_names)
        + ["point"] * len(system.points)
        + ["cm"]
    )
    xyz = np.vstack(
        [
            np.asarray(system.positions, dtype=float).reshape(-1, 3),
            np.array(list(system.points.values()), dtype=float).reshape(-1, 3),
            np.zeros((1, 3)),
        ]
    )
    return Body(names, kinds, xyz)


def hull(xy: np.ndarray) -> np.ndarray:
    """Indices of the convex hull of 2-D points, counter-clockwise.

    Andrew's monotone chain; points on an edge are left out (within
    round-off). Collinear points give the two ends, one point itself.

    Parameters
    ----------
    xy : ndarray, shape (n, 2)

    Returns
    -------
    ndarray of int
        Indices into ``xy`` of the hull's vertices.
    """
    xy = np.asarray(xy, dtype=float)
    order = np.lexsort((xy[:, 1], xy[:, 0]))
    if len(order) < 3:
        return order
    pts = xy[order].tolist()  # Python floats: the loop below is scalar
    # cross products below this are round-off of the points' magnitude
    tol = 1e-12 * max(float(np.max(np.abs(xy))), 1e-300) ** 2

    def chain(indices: range) -> list[int]:
        out: list[int] = []
        for i in indices:
            bx, by = pts[i]
            while len(out) >= 2:
                ox, oy = pts[out[-2]]
                ax, ay = pts[out[-1]]
                if (ax - ox) * (by - oy) - (ay - oy) * (bx - ox) > tol:
                    break
                out.pop()
            out.append(i)
        return out

    n = len(pts)
    lower = chain(range(n))
    upper = chain(range(n - 1, -1, -1))
    return np.asarray(order[lower[:-1] + upper[:-1]], dtype=int)


def mode_displacement(shape: np.ndarray, xyz: np.ndarray) -> np.ndarray:
    """Displacement ``u = X + phi x r`` of points for one mode shape.

    Parameters
    ----------
    shape : ndarray, shape (6,)
        Mode shape [m, rad] (any normalisation).
    xyz : ndarray, shape (n, 3)
        Points relative to the CM [m].

    Returns
    -------
    ndarray, shape (n, 3)
        Their displacement [same scale as ``shape``].
    """
    g = point_transform(np.asarray(xyz, dtype=float))
    return np.asarray(g @ np.real(np.asarray(shape)), dtype=float)


def drawn_displacement(shape: np.ndarray, body: Body) -> np.ndarray:
    """The mode's point displacements scaled as drawn [m].

    The largest point displacement becomes ``SHAPE_SCALE`` times the body's
    size; a mode that moves no point is drawn unmoved.
    """
    u = mode_displacement(shape, body.xyz)
    largest = float(np.max(np.linalg.norm(u, axis=1)))
    if largest <= 0:
        return np.zeros_like(u)
    return u * (SHAPE_SCALE * body.size / largest)


def energy_split(energy: np.ndarray) -> str:
    """``"X 62.1 %, phi_y 37.9 %"``: each DOF's share, largest first.

    Shares that the modal table shows as 0 (below 0.05 %) are left out.
    """
    e = np.asarray(energy, dtype=float)
    order = np.argsort(-e, kind="stable")
    shown = [f"{DOF_NAMES[i]} {100 * e[i]:.1f} %" for i in order if e[i] >= 5e-4]
    return ", ".join(shown) or "no energy"


def frequency_text(value_hz: float) -> str:
    """The modal table's digits: four decimals, four significant below 0.1."""
    return f"{value_hz:.4g}" if 0 < value_hz < 0.1 else f"{value_hz:.4f}"


def mode_title(result: ModalResult, j: int) -> str:
    """``mode 2: 1.2345 Hz, X+phi_y (energy X 62.1 %, phi_y 37.9 %)``."""
    modes = result.modes
    unstable = modes.unstable is not None and bool(modes.unstable[j])
    if unstable:
        freq = "unstable"
    elif modes.rigid[j]:
        freq = "0 Hz (free)"
    else:
        freq = frequency_text(float(modes.frequency_hz[j])) + " Hz"
    return (
        f"mode {j + 1}: {freq}, {modes.labels[j]} "
        f"(energy {energy_split(modes.energy[j])})"
    )


def _ring(indices: np.ndarray) -> np.ndarray:
    """A closed polygon's vertex indices (the first repeated at the end)."""
    return np.append(indices, indices[:1])


def _floor(body: Body) -> float:
    """Height of the floor drawn under the supports [m]."""
    sup = body.of("support")
    lowest = float(np.min(body.xyz[sup, 2])) if np.any(sup) else 0.0
    return lowest - FLOOR_GAP * body.size


def _springs(ax: Any, body: Body, moved: np.ndarray, a: int, floor: float) -> None:
    """A line from the floor up to each (moved) support, and the floor."""
    sup = body.of("support")
    n = int(np.sum(sup))
    if n == 0:
        return
    seg = np.full((n, 3, 2), np.nan)
    seg[:, 0, 0] = body.xyz[sup, a]
    seg[:, 0, 1] = floor
    seg[:, 1, 0] = moved[sup, a]
    seg[:, 1, 1] = moved[sup, 2]
    ax.plot(*seg.reshape(-1, 2).T, color="0.35", linewidth=0.7, label="springs")
    ax.axhline(floor, color="0.2", linewidth=1.2, label="floor")


def _markers(ax: Any, body: Body, moved: np.ndarray, a: int, b: int) -> None:
    """The supports, named points and CM as markers at their (moved) place."""
    style = (
        ("support", "supports", "^", "C1"),
        ("point", "points", "o", "C2"),
        ("cm", "CM", "P", "k"),
    )
    for kind, label, marker, colour in style:
        mask = body.of(kind)
        if np.any(mask):
            ax.plot(
                moved[mask, a],
                moved[mask, b],
                linestyle="none",
                marker=marker,
                markersize=5 if np.sum(mask) <= NAMED_AT_MOST else 2,
                color=colour,
                label=label,
            )


def _names(ax: Any, body: Body, moved: np.ndarray, a: int, b: int, extra: Any) -> None:
    """Name the supports and points beside their markers where legible.

    A support's name goes above or below it, away from the middle of the
    body, and runs inwards; a point's below it, inwards, and the CM's above
    it, so that a point near a support keeps its name clear and no name
    leaves the axes.
    ``extra(i)`` gives a second line for point ``i`` (or "").
    """
    xy = body.xyz[:, [a, b]]
    middle = 0.5 * (xy.min(axis=0) + xy.max(axis=0))
    for kind, away in (("support", (-1.0, 1.0)), ("point", (-1.0, 0.0))):
        idx = np.flatnonzero(body.of(kind))
        if not 0 < len(idx) <= NAMED_AT_MOST:
            continue
        side = np.where(np.multiply(away, xy[idx] - middle) > 0, 1.0, -1.0)
        for i, (sx, sy) in zip(idx, side, strict=True):
            ax.annotate(
                body.names[i] + extra(i),
                (moved[i, a], moved[i, b]),
                xytext=(3 * sx, 3 * sy),
                textcoords="offset points",
                ha="left" if sx > 0 else "right",
                va="bottom" if sy > 0 else "top",
                fontsize=6.5,
                color="0.15",
            )
    cm = np.flatnonzero(body.of("cm"))
    ax.annotate(
        "CM", (moved[cm[0], a], moved[cm[0], b]), xytext=(-3, 3),
        textcoords="offset points", ha="right", va="bottom", fontsize=6.5,
    )  # fmt: skip


def _frame(ax: Any, a: int, b: int) -> None:
    """Equal aspect, axes in metres, small ticks."""
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.08)  # room for the names at the edges
    ax.set_xlabel(f"{AXES[a]} [m]", fontsize="small")
    ax.set_ylabel(f"{AXES[b]} [m]", fontsize="small")
    ax.tick_params(labelsize="x-small")


def _mode_view(
    ax: Any, body: Body, u: np.ndarray, view: tuple[str, int, int], colour: str
) -> None:
    """One view of one mode: the outline at rest and displaced, the supports."""
    _, a, b = view
    moved = body.xyz + u
    rest = _ring(hull(body.xyz[:, [a, b]]))
    ring = _ring(hull(moved[:, [a, b]]))
    ax.plot(body.xyz[rest, a], body.xyz[rest, b], label="at rest", **REST)
    ax.plot(moved[ring, a], moved[ring, b], color=colour, lw=1.5, label="displaced")
    if b == 2:
        _springs(ax, body, moved, a, _floor(body))
    _markers(ax, body, moved, a, b)
    if b != 2:
        _names(ax, body, moved, a, b, lambda i: "")
    _frame(ax, a, b)


def modes_figure(result: ModalResult, design: Design) -> Any:
    """Each mode in three views, displaced over the body at rest.

    Parameters
    ----------
    result : ModalResult
        The modes (shapes, frequencies, labels, energy split).
    design : Design
        The platform (its name and file title the picture).

    Returns
    -------
    matplotlib.figure.Figure
        One row per mode (a subfigure titled by :func:`mode_title`), three
        axes each: ``fig.axes[3 * j + v]`` is mode ``j`` in view ``VIEWS[v]``.
        Unstable modes are drawn in red.

    Raises
    ------
    ImportError
        Without matplotlib.
    """
    body = body_of(result.system)
    modes = result.modes
    n = len(modes.omega)
    fig = figures.new_figure(9.5, 2.3 * n + 0.9)
    rows = np.atleast_1d(fig.subfigures(n, 1))
    unstable = (
        np.zeros(n, bool) if modes.unstable is None else np.asarray(modes.unstable)
    )
    for j, row in enumerate(rows):
        u = drawn_displacement(modes.shapes[:, j], body)
        colour = "C3" if unstable[j] else "C0"
        row.suptitle(mode_title(result, j), fontsize="small", color=colour)
        for ax, view in zip(row.subplots(1, 3), VIEWS, strict=True):
            _mode_view(ax, body, u, view, colour)
            if j == 0:
                ax.set_title(view[0], fontsize="small")
    fig.supxlabel(
        f"solid: displaced by the mode shape, scaled so that its largest "
        f"displacement is {100 * SHAPE_SCALE:.0f} % of the body's largest "
        f"dimension ({body.size:.3g} m), the same for every mode; grey dashed: "
        f"at rest.\n▲ supports, ● named points, ✚ centre of mass; lines to "
        f"the floor: the supports. Red: a mode the weight makes unstable.",
        fontsize="x-small",
    )
    figures.stamp(fig, f"{design.title}: mode shapes", design.source)
    return fig


def _own_axes(ax: Any, system: System, body: Body, a: int, b: int) -> None:
    """Each rotated support's own x, y, z axes, projected."""
    rot = np.asarray(system.rotations, dtype=float).reshape(-1, 3, 3)
    turned = np.flatnonzero(np.any(np.abs(rot - np.eye(3)) > 1e-12, axis=(1, 2)))
    if len(turned) == 0:
        return
    length = AXIS_LENGTH * body.size
    start = np.asarray(system.positions, dtype=float)[turned]
    for k, colour in enumerate(("C3", "C2", "C0")):
        tip = start + length * rot[turned, :, k]  # column k: own axis k
        seg = np.full((len(turned), 3, 2), np.nan)
        seg[:, 0] = start[:, [a, b]]
        seg[:, 1] = tip[:, [a, b]]
        ax.plot(*seg.reshape(-1, 2).T, color=colour, lw=1.2, label=f"own {AXES[k]}")


def _model_view(
    ax: Any,
    design: Design,
    body: Body,
    view: tuple[str, int, int],
    extra: Any,
) -> None:
    """One view of the model: outline, footprint, supports, points, CM."""
    _, a, b = view
    ring = _ring(hull(body.xyz[:, [a, b]]))
    ax.plot(body.xyz[ring, a], body.xyz[ring, b], color="0.3", lw=1.0, label="outline")
    sup = np.flatnonzero(body.of("support"))
    if b != 2 and len(sup) >= 3:
        foot = sup[_ring(hull(body.xyz[sup][:, [a, b]]))]
        ax.fill(
            body.xyz[foot, a],
            body.xyz[foot, b],
            color="C0",
            alpha=0.12,
            label="footprint",
        )
    if b == 2:
        _springs(ax, body, body.xyz, a, _floor(body))
    _markers(ax, body, body.xyz, a, b)
    _own_axes(ax, design.system, body, a, b)
    if b != 2:  # in the front and side views the supports hide each other
        _names(ax, body, body.xyz, a, b, extra)
    _frame(ax, a, b)
    ax.set_title(view[0], fontsize="small")


def model_figure(design: Design, result: ModalResult | None = None) -> Any:
    """The model in three views: supports, named points, CM, footprint.

    Parameters
    ----------
    design : Design
        The platform.
    result : ModalResult, optional
        Its modal analysis: each support's name then carries its static load
        along its own z [N] (compression positive) and the caption the
        frequencies.

    Returns
    -------
    matplotlib.figure.Figure
        Three axes, ``fig.axes[v]`` the view ``VIEWS[v]``.

    Raises
    ------
    ImportError
        Without matplotlib.
    """
    system = design.system
    body = body_of(system)
    reactions = None if result is None else result.reactions

    def extra(i: int) -> str:
        if reactions is None or body.kinds[i] != "support":
            return ""
        fz = float(reactions[i, 2])
        return f"\nFz {fz:.4g} N" + (" TENSION" if fz < 0 else "")

    fig = figures.new_figure(9.5, 4.2)
    for ax, view in zip(fig.subplots(1, 3), VIEWS, strict=True):
        _model_view(ax, design, body, view, extra)
    handles, labels = fig.axes[1].get_legend_handles_labels()
    seen = dict(zip(labels, handles, strict=True))
    for ax in (fig.axes[0], fig.axes[2]):
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(lab, h)
    count = len(system.support_names)
    caption = f"positions from the centre of mass [m]; {count} support" + (
        "s" if count != 1 else ""
    )
    if reactions is not None:
        caption += "; under each support's name its static load along its own z"
    if result is not None:
        freqs = ", ".join(frequency_text(float(f)) for f in result.modes.frequency_hz)
        caption += f"\nnatural frequencies: {freqs} Hz"
    fig.legend(  # the caption as the legend's title: one block under the views
        list(seen.values()),
        list(seen),
        loc="outside lower center",
        ncols=min(len(seen), 8),
        fontsize="x-small",
        title=caption,
        title_fontsize="x-small",
        frameon=False,
    )
    figures.stamp(fig, f"{design.title}: the model", design.source)
    return fig
