"""Unit conversions of the thesis testbed: one motor revolution pays out π · 0.4064 m of line
(16 in drum, thesis §3.2)."""

import math

DRUM_DIAMETER_M = 0.4064
M_PER_REV = math.pi * DRUM_DIAMETER_M


def rev_to_m(rev):
    """Motor revolutions → metres of line (heave). Works on floats and NumPy arrays."""
    return rev * M_PER_REV


def m_to_rev(m):
    """Metres of line (heave) → motor revolutions. Works on floats and NumPy arrays."""
    return m / M_PER_REV
