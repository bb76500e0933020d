"""eli-vib: vibration design checks for a rigid platform on elastic supports.

All quantities are SI: m, kg, s, N, rad. Frequencies named ``*_hz`` are in Hz;
``omega`` is angular frequency in rad/s.
"""

__version__ = "0.1.0"

DOF_NAMES: tuple[str, ...] = ("X", "Y", "Z", "phi_x", "phi_y", "phi_z")
"""Names and order of the six rigid-body degrees of freedom."""
