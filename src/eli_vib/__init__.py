"""eli-vib: vibration design checks for a rigid platform on elastic supports.

Conventions, stated once for the whole package:

* SI units throughout: m, kg, s, N, rad. Frequencies named ``*_hz`` are in
  Hz; ``omega`` is angular frequency in rad/s.
* Body axes: origin at the centre of mass, z up; the six degrees of freedom
  are :data:`DOF_NAMES`, in that order everywhere.
"""

__version__ = "0.1.0"

DOF_NAMES: tuple[str, ...] = ("X", "Y", "Z", "phi_x", "phi_y", "phi_z")
"""Names and order of the six rigid-body degrees of freedom."""

AXES: tuple[str, ...] = ("x", "y", "z")
"""Translation directions of the body axes (and of a point's motion)."""

STANDARD_GRAVITY = 9.80665
"""Standard acceleration of gravity [m/s^2]."""
