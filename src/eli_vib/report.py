"""Writers for every output format: rich tables, JSON, CSV, JUnit XML.

The CLI picks a writer by ``--format``; writers take library results and
return text, so that ``--output`` can write it atomically. rich is imported
only by the table writers.
"""

from __future__ import annotations

import io
import json
import math
import os
import sys
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from eli_vib import DOF_NAMES, __version__

if TYPE_CHECKING:
    from rich.console import Console

    from eli_vib.analysis import ModalResult

DOF_SYMBOLS = ("X", "Y", "Z", "φx", "φy", "φz")
"""Short DOF names for table headers."""


# --- plumbing -------------------------------------------------------------


def finite_or_none(value: float) -> float | str | None:
    """JSON-safe number: +-inf become the strings "inf"/"-inf", NaN null."""
    if math.isnan(value):
        return None
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return float(value)


def jsonable(obj: Any) -> Any:
    """Convert numpy arrays and non-finite floats for strict JSON."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return finite_or_none(float(obj))
    return obj


def to_json(payload: dict[str, Any]) -> str:
    """Serialise a payload as strict JSON (no NaN or Infinity literals)."""
    return json.dumps(jsonable(payload), indent=2, allow_nan=False) + "\n"


def write_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename.

    A reader never sees a half-written file, and a failure leaves any
    previous file untouched.
    """
    target = Path(path)
    directory = target.parent if str(target.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
        if target.exists():
            os.chmod(tmp, target.stat().st_mode & 0o777)
        else:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def render(draw: Callable[[Console], None], *, color: bool | None = None) -> str:
    """Render rich output to text; colour only for a terminal."""
    from rich.console import Console

    tty = sys.stdout.isatty() if color is None else color
    buf = io.StringIO()
    width = None if tty else 120
    console = Console(
        file=buf,
        force_terminal=tty,
        color_system="auto" if tty else None,
        width=width or _terminal_width(),
        highlight=False,
    )
    draw(console)
    return buf.getvalue()


def _terminal_width() -> int:
    import shutil

    return max(shutil.get_terminal_size((120, 24)).columns, 100)


def fmt(value: float | None, digits: int = 4) -> str:
    """Compact number for tables (``digits`` significant figures)."""
    if value is None:
        return "—"
    if not math.isfinite(value):
        return "inf" if value > 0 else ("-inf" if value < 0 else "nan")
    return f"{value:.{digits}g}"


# --- modal ----------------------------------------------------------------


def modal_payload(result: ModalResult, source: str) -> dict[str, Any]:
    """The JSON document of ``eli-vib modal``.

    Keys (contract): ``name, source, modes[{index, frequency_hz, omega_rad_s,
    label, shape, energy, effective_mass}], groups, mass_matrix,
    stiffness_matrix`` and, for the symmetric layout, ``closed_form``.
    """
    sysm = result.system
    modes = result.modes
    out: dict[str, Any] = {
        "name": sysm.name,
        "source": source,
        "eli_vib_version": __version__,
        "units": "SI: m, kg, s, N, rad; frequency_hz in Hz, omega in rad/s",
        "modes": [],
        "groups": [[DOF_NAMES[i] for i in g] for g in result.groups],
        "mass_matrix": result.mass_matrix,
        "stiffness_matrix": result.stiffness_matrix,
        "damping_matrix": result.damping_matrix,
        "static": _static_payload(result),
        "warnings": result.warnings,
    }
    for j in range(len(modes.omega)):
        out["modes"].append(
            {
                "index": j + 1,
                "frequency_hz": float(modes.frequency_hz[j]),
                "omega_rad_s": float(modes.omega[j]),
                "label": modes.labels[j],
                "rigid_body": bool(modes.rigid[j]),
                "shape": dict(zip(DOF_NAMES, modes.shapes[:, j], strict=True)),
                "energy": dict(zip(DOF_NAMES, modes.energy[j], strict=True)),
                "effective_mass": dict(
                    zip(DOF_NAMES, modes.effective_mass[j], strict=True)
                ),
                "paper": result.paper_names[j],
            }
        )
    if result.closed_form is not None:
        out["closed_form"] = result.closed_form
    return out


def _static_payload(result: ModalResult) -> dict[str, Any] | None:
    if result.static_deflection is None or result.reactions is None:
        return None
    return {
        "deflection": dict(zip(DOF_NAMES, result.static_deflection, strict=True)),
        "supports": [
            {
                "name": n,
                "reaction": dict(zip("xyz", r, strict=True)),
                "tension": bool(r[2] < 0),
            }
            for n, r in zip(result.system.support_names, result.reactions, strict=True)
        ],
    }


def modal_table(result: ModalResult, source: str, *, matrices: bool = False) -> str:
    """Human-readable report of ``eli-vib modal``."""
    from rich import box
    from rich.table import Table

    sysm = result.system
    modes = result.modes
    closed = result.closed_form

    def draw(console: Console) -> None:
        title = sysm.name or Path(source).stem
        layout = (
            f"symmetric layout a={fmt(sysm.symmetric.a)} b={fmt(sysm.symmetric.b)} "
            f"h={fmt(sysm.symmetric.h)} m"
            if sysm.symmetric is not None
            else f"{len(sysm.support_names)} supports"
        )
        console.print(f"[bold]{title}[/bold]  ({source})")
        console.print(f"mass {fmt(sysm.mass)} kg, {layout}")
        table = Table(
            box=box.SIMPLE_HEAD, title="Rigid-body modes", title_justify="left"
        )
        table.add_column("mode", justify="right")
        table.add_column("f [Hz]", justify="right")
        table.add_column("ω [rad/s]", justify="right")
        table.add_column("label")
        for s in DOF_SYMBOLS:
            table.add_column(f"{s} %", justify="right")
        if closed is not None:
            table.add_column("paper", justify="left")
            table.add_column("closed form [rad/s]", justify="right")
            table.add_column("rel. diff", justify="right")
        for j in range(len(modes.omega)):
            row = [
                str(j + 1),
                f"{modes.frequency_hz[j]:.4f}",
                f"{modes.omega[j]:.4f}",
                modes.labels[j] + (" (free)" if modes.rigid[j] else ""),
                *(_pct(e) for e in modes.energy[j]),
            ]
            if closed is not None:
                pn = result.paper_names[j]
                p = closed.get(pn) if pn else None
                if pn and p is not None:
                    diff = abs(modes.omega[j] - p) / p if p else 0.0
                    row += [pn, f"{p:.4f}", f"{diff:.1e}"]
                else:
                    row += ["—", "—", "—"]
            table.add_row(*row)
        console.print(table)
        console.print(
            "DOF groups (decoupled): "
            + "  ".join(
                "(" + ", ".join(DOF_NAMES[i] for i in g) + ")" for g in result.groups
            )
        )
        if result.static_deflection is not None and result.reactions is not None:
            q = result.static_deflection
            console.print(
                "static deflection under gravity: "
                + ", ".join(
                    f"{n} = {fmt(v)} {'m' if i < 3 else 'rad'}"
                    for i, (n, v) in enumerate(zip(DOF_NAMES, q, strict=True))
                    if abs(v) > 1e-12 * max(np.abs(q).max(), 1e-300)
                )
            )
            rz = result.reactions[:, 2]
            console.print(
                f"support loads (local z, compression +): min {fmt(rz.min())} N, "
                f"max {fmt(rz.max())} N over {len(rz)} supports"
            )
        if matrices:
            console.print(
                _matrix_table("Mass matrix M [kg, kg m^2]", result.mass_matrix)
            )
            console.print(
                _matrix_table(
                    "Stiffness matrix K [N/m, N/rad, N m/rad]", result.stiffness_matrix
                )
            )
            if np.any(result.damping_matrix):
                console.print(
                    _matrix_table(
                        "Damping matrix C [N s/m, ...]", result.damping_matrix
                    )
                )

    return render(draw)


def _pct(e: float) -> str:
    v = 100.0 * e
    return "0" if abs(v) < 0.05 else f"{v:.1f}"


def _matrix_table(title: str, a: np.ndarray) -> Any:
    from rich import box
    from rich.table import Table

    t = Table(box=box.SIMPLE_HEAD, title=title, title_justify="left")
    t.add_column("")
    for s in DOF_NAMES:
        t.add_column(s, justify="right")
    for i, s in enumerate(DOF_NAMES):
        t.add_row(s, *(f"{v:.4g}" if v else "0" for v in a[i]))
    return t


def lines(items: Sequence[str]) -> str:
    """Join lines with a trailing newline."""
    return "".join(f"{x}\n" for x in items)
