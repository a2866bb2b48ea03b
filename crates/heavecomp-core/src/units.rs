//! Physical constants of the thesis testbed and unit conversions.
//!
//! The thesis reports positions in motor revolutions; heavecomp converts to metres of heave through
//! the 16 in (0.4064 m) winch drum of thesis §3.2 / Table 3.1: one motor revolution pays out
//! π · 0.4064 m = 1.2767 m of line.

/// Winch drum diameter, 16 in (thesis §3.2, §4.4.2).
pub const DRUM_DIAMETER_M: f64 = 0.4064;

/// Line paid out per motor revolution: π · [`DRUM_DIAMETER_M`] = 1.2767 m.
pub const M_PER_REV: f64 = core::f64::consts::PI * DRUM_DIAMETER_M;

/// Encoder resolution on the motor shaft: 7200 counts × 4 (quadrature) × 2 (2:1 chain reduction),
/// thesis §3.3.
pub const ENCODER_COUNTS_PER_REV: f64 = 57_600.0;

/// Neutral valve signal of the PVG-120 with a 12 V supply (thesis §3.3).
pub const VALVE_NEUTRAL_V: f64 = 6.0;
/// Lowest valve signal, full flow in the negative direction (thesis §3.3).
pub const VALVE_MIN_V: f64 = 3.0;
/// Highest valve signal, full flow in the positive direction (thesis §3.3).
pub const VALVE_MAX_V: f64 = 9.0;

/// Controller sample time used for every controller in the thesis: 50 ms (§4.3).
pub const THESIS_TS_S: f64 = 0.05;

/// Converts motor revolutions to metres of line (heave) through the drum.
pub fn rev_to_m(rev: f64) -> f64 {
    rev * M_PER_REV
}

/// Converts metres of line (heave) to motor revolutions through the drum.
pub fn m_to_rev(m: f64) -> f64 {
    m / M_PER_REV
}

/// Standard gravity [m/s²].
pub const G: f64 = 9.806_65;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_rev_is_1_2767_m() {
        assert!((M_PER_REV - 1.2767).abs() < 5e-5);
        assert!((m_to_rev(rev_to_m(0.37)) - 0.37).abs() < 1e-15);
    }
}
