"""Magnitudes of the input that eli-vib accepts (no pydantic: cheap to import)."""

from eli_vib import STANDARD_GRAVITY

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
MAX_RECORD_SCALE = 1e6
"""Largest factor on a ground record, in size (the file's ``scale`` and
``--scale`` alike) [-]."""
MAX_AG_M_S2 = 20.0
"""Largest design ground acceleration [m/s^2] (about 2 g): a larger number is
cm/s^2 (gal) or a typo, and is refused."""
LOW_AG_M_S2 = 1.0
"""A design ground acceleration below this [m/s^2] (0.1 g) is warned: g typed
as m/s^2? The same rule for the file's ``seismic.spectrum.ag`` and ``--ag``."""


def low_ag_doubt(ag_m_s2: float) -> str | None:
    """The doubt about a design ground acceleration below 1 m/s^2, else None."""
    if ag_m_s2 >= LOW_AG_M_S2:
        return None
    ag = ag_m_s2
    return (
        f"ag = {ag:g} m/s^2 is {ag / STANDARD_GRAVITY:.3g} g; if {ag:g} g is "
        f"meant, write {ag:g}g (ag is in m/s^2)"
    )


QUOTE_CHARS = 60
"""Most characters of a user's text quoted in a message."""


def quote(text: str) -> str:
    """``text`` cut to :data:`QUOTE_CHARS` characters (``...`` marks the cut)."""
    return text if len(text) <= QUOTE_CHARS else text[: QUOTE_CHARS - 3] + "..."
