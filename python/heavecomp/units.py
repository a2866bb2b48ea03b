"""Unit conversions of the thesis testbed: one motor revolution pays out π × the drum's diameter of
line (a 16 in drum, thesis §3.2); the constants are heavecomp-core's (``heavecomp_core::units``)."""

from heavecomp._core import DRUM_DIAMETER_M, M_PER_REV

__all__ = ["DRUM_DIAMETER_M", "M_PER_REV", "rev_to_m", "m_to_rev"]


def rev_to_m(rev):
    """Motor revolutions → metres of line (heave). Works on floats and NumPy arrays."""
    return rev * M_PER_REV


def m_to_rev(m):
    """Metres of line (heave) → motor revolutions. Works on floats and NumPy arrays."""
    return m / M_PER_REV
