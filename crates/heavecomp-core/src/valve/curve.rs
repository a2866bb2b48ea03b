//! The testbed's identified static velocity curve: steady motor speed against valve signal past
//! the deadband edge (thesis §3.5, Figs. 3.13 and 4.5).
//!
//! What the thesis states, and what the table below is built from:
//! * for the first 0.7 V past the deadband edge the identified TF (eq. 3.3, static gain
//!   26.6167/23.78 = 1.1193 rps/V) matches the testbed (§3.5, Fig. 3.13);
//! * beyond, the real gain is higher: 1 V past the edge gives 2 rps (Fig. 4.5, points C–D),
//!   2 V commanded gives ~4–4.5 rps (point B′; the caption says 4, the text 4.5);
//! * the peak needed speed is 1.65 rps (Table 3.1), the pump's 243 L/min caps the motor at
//!   243/0.8/60 = 5.06 rps (§5.3).
//!
//! **Assumed** (no number in the thesis): the intermediate points, chosen to give a smooth
//! progressive curve through those anchors, and the full-signal speed 4.4 rps at 1.875 V past the
//! 7.125 V edge (the 9 V end of the signal range).
//!
//! This table is the positive (signal above 6 V) side. The negative side of the testbed is slower
//! (§4.4.1, Fig. 4.5); how much slower is plant truth and lives with the identified plant in
//! `heavecomp-sim`. The default gain correction is built, as the thesis's was, from one curve and
//! used for both directions (which is why the thesis's MPC lags when moving negatively, §4.4.1).

use super::table::Table;
use crate::model::THESIS_GAIN_RPS_PER_V;

/// (volts past the deadband edge, steady speed [rps]) on the positive side of the testbed valve.
pub const THESIS_POSITIVE_CURVE: [[f64; 2]; 9] = [
    [0.0, 0.0],
    [0.7, 0.7 * THESIS_GAIN_RPS_PER_V], // linear region: the TF gain (§3.5)
    [0.8, 1.15],
    [0.9, 1.58],
    [1.0, 2.0], // Fig. 4.5, point C
    [1.25, 2.85],
    [1.5, 3.55],
    [1.875, 4.4], // 9 V signal on the 7.125 V edge; "~4–4.5 rps" (Fig. 4.5)
    [2.0, 4.6],
];

/// The positive-side curve as a [`Table`].
pub fn thesis_positive_curve() -> Table {
    Table::new("valve.curve", &THESIS_POSITIVE_CURVE).expect("the built-in curve is valid")
}

/// The default non-linear gain correction table, model volts → volts past the deadband edge,
/// odd-symmetric: the model volts u demand K·u rps (eq. 4.16); the table returns the voltage that
/// gives that speed on [`THESIS_POSITIVE_CURVE`] (the construction of Fig. 4.5, A → B → C → D).
pub fn thesis_gain_table() -> alloc::vec::Vec<[f64; 2]> {
    let mut pts = alloc::vec::Vec::with_capacity(2 * THESIS_POSITIVE_CURVE.len() - 1);
    for p in THESIS_POSITIVE_CURVE.iter().rev() {
        if p[0] > 0.0 {
            pts.push([-p[1] / THESIS_GAIN_RPS_PER_V, -p[0]]);
        }
    }
    for p in THESIS_POSITIVE_CURVE.iter() {
        pts.push([p[1] / THESIS_GAIN_RPS_PER_V, p[0]]);
    }
    pts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_meets_the_thesis_anchors() {
        let c = thesis_positive_curve();
        assert!(
            (c.eval(0.35) / 0.35 - 1.1193).abs() < 1e-3,
            "TF gain in the linear region"
        );
        assert_eq!(c.eval(1.0), 2.0);
        let full = c.eval(9.0 - 7.125);
        assert!((4.0..=4.5).contains(&full), "{full}");
    }

    #[test]
    fn gain_table_follows_fig_4_5() {
        let t = Table::new("t", &thesis_gain_table()).unwrap();
        // 2 rps demanded (u = 2/K) needs 1 V on the real valve (points B → C → D)
        assert!((t.eval(2.0 / THESIS_GAIN_RPS_PER_V) - 1.0).abs() < 1e-12);
        // identity in the linear region, odd symmetry
        assert!((t.eval(0.5) - 0.5).abs() < 1e-12);
        assert!((t.eval(-1.3) + t.eval(1.3)).abs() < 1e-12);
    }
}
