//! The winch's own motion as a payload on the cable feels it: the winch heaves with the true
//! set-point, z = M (h − h₀), M = π · 0.4064 m per revolution (thesis §4.4.2), known at the samples
//! h_j = h(j·ts).
//!
//! The acceleration is the central difference at each sample, interpolated linearly between
//! samples:
//!
//! ```text
//! a_j = M (h_{j+1} − 2 h_j + h_{j−1}) / ts²,   a_0 = 0,
//! a(t) = (1 − f) a_k + f a_{k+1},   t = (k + f) ts,  0 ≤ f < 1.
//! ```
//!
//! Its double integral passes through the samples with an O(ts³) error per sample and no lag: over
//! sample k the velocity gains M (h_{k+2} − h_{k+1} − h_k + h_{k−1}) / (2 ts), which takes one
//! central-difference velocity to the next. Holding a_k over the sample instead makes the winch the
//! payload feels lag the samples by ts/2 (25 ms at 20 Hz).

use crate::plant::Support;
use heavecomp_core::units::M_PER_REV;

/// The winch's vertical acceleration [m/s², up] at t = (k + f)·ts, from the heave set-point samples
/// `h` [rev] (module docs). Past the samples' end the last central difference is held; where it is
/// not defined (j = 0, or no sample j + 1) it is 0.
pub fn acceleration_mps2(h: &[f64], ts_s: f64, k: usize, f: f64) -> f64 {
    let a = |j: usize| {
        if j == 0 || j + 1 >= h.len() {
            0.0
        } else {
            (h[j + 1] - 2.0 * h[j] + h[j - 1]) * M_PER_REV / (ts_s * ts_s)
        }
    };
    if k + 2 >= h.len() {
        a(k)
    } else {
        (1.0 - f) * a(k) + f * a(k + 1)
    }
}

/// The winch's vertical velocity [m/s, up] at sample k: the central difference
/// M (h_{k+1} − h_{k−1}) / (2 ts) (one-sided at either end of the samples), the velocity the
/// payload's integrated winch passes through (module docs).
pub fn velocity_mps(h: &[f64], ts_s: f64, k: usize) -> f64 {
    let (lo, hi) = (k.saturating_sub(1), (k + 1).min(h.len().saturating_sub(1)));
    if hi <= lo {
        return 0.0;
    }
    (h[hi] - h[lo]) * M_PER_REV / ((hi - lo) as f64 * ts_s)
}

/// The winch's motion at t = (k + f)·ts for a payload ([`crate::plant::Support`]): its height
/// M (h − h₀) and velocity ([`velocity_mps`]) interpolated linearly between samples (they set the
/// payload's depth and its drag, [`crate::plant::hydraulic::payload`]), its acceleration
/// [`acceleration_mps2`].
pub fn support(h: &[f64], ts_s: f64, k: usize, f: f64) -> Support {
    let at = |j: usize| h[j.min(h.len() - 1)];
    let lerp = |a: f64, b: f64| (1.0 - f) * a + f * b;
    Support {
        height_m: lerp(at(k) - h[0], at(k + 1) - h[0]) * M_PER_REV,
        velocity_mps: lerp(velocity_mps(h, ts_s, k), velocity_mps(h, ts_s, k + 1)),
        accel_mps2: acceleration_mps2(h, ts_s, k, f),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The winch the payload feels, integrated from the true state at sample 1 over 1 ms steps,
    /// follows a 0.2 Hz sine's samples to 1e-3 of its amplitude after 20 s; with the acceleration
    /// held over each sample it would lag 25 ms, 3 % of the amplitude.
    #[test]
    fn the_integrated_winch_follows_the_samples_without_lag() {
        let (ts, w, amp) = (0.05, std::f64::consts::TAU * 0.2, 1.0);
        let h: Vec<f64> = (0..=402).map(|j| amp * (w * j as f64 * ts).sin()).collect();
        let sub = 50;
        let dt = ts / sub as f64;
        let mut z = h[1] * M_PER_REV;
        let mut v = (h[2] - h[0]) / (2.0 * ts) * M_PER_REV;
        let mut worst = 0.0f64;
        for k in 1..400 {
            for s in 0..sub {
                let a0 = acceleration_mps2(&h, ts, k, s as f64 / sub as f64);
                let a1 = acceleration_mps2(&h, ts, k, (s + 1) as f64 / sub as f64);
                z += v * dt + (2.0 * a0 + a1) * dt * dt / 6.0;
                v += 0.5 * (a0 + a1) * dt;
            }
            worst = worst.max((z - h[k + 1] * M_PER_REV).abs());
        }
        assert!(worst < 1e-3 * amp * M_PER_REV, "worst {worst} m");
    }

    #[test]
    fn it_is_zero_where_no_central_difference_exists_and_held_past_the_end() {
        let h = [0.0, 1.0, 4.0, 9.0];
        let a1 = 2.0 * M_PER_REV;
        assert_eq!(acceleration_mps2(&h, 1.0, 0, 0.0), 0.0);
        assert!((acceleration_mps2(&h, 1.0, 0, 0.5) - 0.5 * a1).abs() < 1e-12);
        assert!((acceleration_mps2(&h, 1.0, 2, 0.7) - a1).abs() < 1e-12);
        assert_eq!(acceleration_mps2(&h, 1.0, 3, 0.2), 0.0);
        assert!((velocity_mps(&h, 1.0, 1) - 2.0 * M_PER_REV).abs() < 1e-12);
        assert!((velocity_mps(&h, 1.0, 3) - 5.0 * M_PER_REV).abs() < 1e-12);
        assert_eq!(velocity_mps(&[1.0], 1.0, 0), 0.0);
        assert_eq!(velocity_mps(&[], 1.0, 0), 0.0);
    }
}
