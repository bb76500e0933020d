"""Magnitudes of the input that eli-vib accepts (no pydantic: cheap to import)."""

# Magnitudes far beyond any platform, refused so that no product of inputs
# (k r^2, m omega^2, weight / k) can overflow and give inf or nan results.
MAX_LENGTH = 1e6
"""Largest coordinate, spacing or radius [m]."""
MAX_MASS = 1e12
"""Largest mass [kg]."""
MAX_COEFFICIENT = 1e18
"""Largest stiffness [N/m, N m/rad] or damping [N s/m] of one support."""
MIN_STIFFNESS = 1e-6
"""Smallest non-zero stiffness [N/m, N m/rad]: below it is 0 in practice."""
MAX_AMPLITUDE = 1e15
"""Largest excitation amplitude (N, N m, m, m/s, m/s^2)."""
MAX_FREQUENCY_HZ = 1e6
"""Largest frequency in a limit [Hz]."""
MAX_AG_M_S2 = 20.0
"""Largest design ground acceleration [m/s^2] (about 2 g): a larger number is
cm/s^2 (gal) or a typo, and is refused."""
