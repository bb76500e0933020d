"""Solver-ready description of a platform: plain numpy arrays, no pydantic."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class SymmetricLayout:
    """The paper's layout: four identical supports at (+-a, +-b, -h) [m]."""

    a: float
    b: float
    h: float
    k: np.ndarray
    """Stiffness of each support along x, y, z [N/m], shape (3,)."""
    c: np.ndarray
    """Viscous damping of each support along x, y, z [N s/m], shape (3,)."""


@dataclass(frozen=True)
class System:
    """A rigid body on elastic supports, as arrays.

    Attributes
    ----------
    mass : float
        Mass of the body [kg].
    inertia : ndarray, shape (3, 3)
        Inertia tensor about the centre of mass [kg m^2], tensor convention
        (off-diagonal J_xy = -integral of x y dm).
    positions : ndarray, shape (n, 3)
        Support points relative to the centre of mass [m].
    rotations : ndarray, shape (n, 3, 3)
        Columns are each support's own x, y, z axes in body axes.
    k, kr, c : ndarray, shape (n, 3)
        Translational stiffness [N/m], rotational stiffness [N m/rad] and
        viscous damping [N s/m] along each support's own axes.
    """

    mass: float
    inertia: np.ndarray
    positions: np.ndarray
    rotations: np.ndarray
    k: np.ndarray
    kr: np.ndarray
    c: np.ndarray
    support_names: tuple[str, ...]
    points: dict[str, np.ndarray] = field(default_factory=dict)
    name: str | None = None
    symmetric: SymmetricLayout | None = None
