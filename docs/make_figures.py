"""Draw the pictures the README and the docs show, from the bundled examples.

Each picture is what a user gets from the command beside it (the same API
call), written to ``docs/img/``::

    python docs/make_figures.py            # every picture
    python docs/make_figures.py check      # the ones whose name starts so

Needs matplotlib (``pip install -e '.[plot]'``). ``tests/test_docs.py``
checks that every picture the README names exists and that this script
names them all; the pictures' content is tested from their data by the chart
tests, not here (a PNG's bytes depend on the fonts of the machine).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path

import eli_vib

ROOT = Path(__file__).resolve().parent.parent
IMG = ROOT / "docs" / "img"
RECORD = "tests/data/RSN6_IMPVALL.I_I-ELC180-hor1.AT2"


def quiet(message: str) -> None:
    """Warnings are the commands' business, not the pictures'."""


def _check(out: Path) -> None:
    # eli-vib check configs/eli-np-platform.yaml --limits configs/limits-fail.yaml
    run = eli_vib.check(
        ["configs/eli-np-platform.yaml"],
        limits="configs/limits-fail.yaml",
        note=quiet,
    )
    run.plot(out)


def _modal(out: Path) -> None:
    # eli-vib modal configs/eli-np-platform.yaml --plot docs/img/modes.png
    eli_vib.modal("configs/eli-np-platform.yaml", note=quiet).plot(out)


def _seismic(out: Path) -> None:
    # eli-vib seismic configs/eli-np-platform.yaml --plot docs/img/seismic.png
    eli_vib.seismic("configs/eli-np-platform.yaml", note=quiet).plot(out)


def _spectrum(out: Path) -> None:
    # eli-vib spectrum RECORD --damping 2%,5% --code EC8 --ground B --ag 0.3g
    #   --platform configs/eli-np-platform.yaml --plot docs/img/spectrum.png
    eli_vib.spectrum(
        RECORD,
        damping="2%,5%",
        code="EC8",
        ground="B",
        ag="0.3g",
        platform="configs/eli-np-platform.yaml",
        note=quiet,
    ).plot(out)


def _sweep(out: Path) -> None:
    # eli-vib sweep configs/eli-np-platform.yaml --base Z --from 0.5 --to 20
    #   --points 400 --plot docs/img/sweep.png
    eli_vib.sweep(
        "configs/eli-np-platform.yaml",
        base="Z",
        f_from_hz=0.5,
        f_to_hz=20.0,
        points=400,
        note=quiet,
    ).plot(out)


def _simulate(out: Path) -> None:
    # eli-vib simulate configs/optical-table-air.yaml --ground
    #   tests/data/RSN6_IMPVALL.I_I-ELC-UP.AT2 --ground-axis Z --plot-what supports
    eli_vib.simulate(
        "configs/optical-table-air.yaml",
        grounds=["tests/data/RSN6_IMPVALL.I_I-ELC-UP.AT2"],
        axes=["Z"],
        history=True,
        note=quiet,
    ).plot(out, what="supports")


PICTURES: dict[str, Callable[[Path], None]] = {
    "sweep.png": _sweep,
    "simulate-supports.png": _simulate,
    "check-vc.png": _check,
    "modes.png": _modal,
    "seismic.png": _seismic,
    "spectrum.png": _spectrum,
}
"""File name in docs/img -> what draws it."""


def main(argv: list[str]) -> int:
    """Draw the pictures whose names start with one of ``argv`` (all without)."""
    os.chdir(ROOT)  # the pictures name the example files as the README does
    IMG.mkdir(parents=True, exist_ok=True)
    for name, draw in PICTURES.items():
        if argv and not any(name.startswith(a) for a in argv):
            continue
        draw(IMG / name)
        print(f"docs/img/{name}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
