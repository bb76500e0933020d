from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import pytest

from eli_vib.cli import main
from eli_vib.design import System
from eli_vib.physics.rigid_body import rotation_matrix

# The cache of converted inputs goes to a private folder, so that tests
# neither read a user's cache nor leave entries in it.
os.environ["ELI_VIB_CACHE_DIR"] = tempfile.mkdtemp(prefix="eli-vib-test-cache-")
os.environ.pop("ELI_VIB_NO_CACHE", None)

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"


def make_system(
    mass: float,
    inertia: np.ndarray,
    positions: np.ndarray,
    k: np.ndarray,
    *,
    orientations: np.ndarray | None = None,
    kr: np.ndarray | None = None,
    c: np.ndarray | None = None,
    gravity: bool = False,
) -> System:
    """A System from arrays.

    ``gravity`` False by default: these systems test the elastic model
    against references that leave the weight out (the paper's idealisation);
    the load stiffness has its own tests (tests/test_gravity.py).
    """
    positions = np.asarray(positions, dtype=float)
    n = len(positions)
    k = np.broadcast_to(np.asarray(k, dtype=float), (n, 3)).copy()
    rot = (
        np.tile(np.eye(3), (n, 1, 1))
        if orientations is None
        else rotation_matrix(np.asarray(orientations, dtype=float))
    )
    return System(
        mass=mass,
        inertia=np.asarray(inertia, dtype=float),
        positions=positions,
        rotations=rot,
        k=k,
        kr=np.zeros((n, 3)) if kr is None else np.broadcast_to(kr, (n, 3)).copy(),
        c=np.zeros((n, 3)) if c is None else np.broadcast_to(c, (n, 3)).copy(),
        support_names=tuple(f"s{i}" for i in range(n)),
        gravity_stiffness=gravity,
    )


def run_cli(args, capsys) -> tuple[int, str, str]:
    """Run ``eli-vib ARGS`` in process: (exit code, stdout, stderr)."""
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def configs() -> Path:
    return CONFIGS
