//! Metrics are pure functions of a trace. Names follow the thesis: the tracking-error standard
//! deviation (its figure of merit, §4.3: "standard deviation of the error between actual motor
//! position and motor position set-point") in motor revolutions and in metres of heave
//! (× π · 0.4064 m), and the maximum absolute error.

use crate::trace::Trace;
use heavecomp_core::units::rev_to_m;
use serde::{Deserialize, Serialize};

/// Tracking-error statistics over a scoring window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Standard deviation of the error (N − 1 normalisation, as MATLAB's `std`) [rev].
    pub error_std_rev: f64,
    /// The same in metres of line [m]: × π · 0.4064 m, or on a layered drum (a scenario's `drum`)
    /// through the radius of the layer the wire is on.
    pub error_std_m: f64,
    /// Mean error [rev] (the standard deviation ignores it, §4.4).
    pub error_mean_rev: f64,
    /// Largest |error| [rev].
    pub error_max_abs_rev: f64,
    /// Largest |error| [m].
    pub error_max_abs_m: f64,
    /// Number of samples scored.
    pub n_scored: usize,
    /// Window start [s].
    pub score_from_s: f64,
    /// Window end [s] (inclusive).
    pub score_to_s: f64,
}

/// Tracking metrics of the samples with `from ≤ t ≤ to` and a finite error.
pub fn tracking(trace: &Trace, from_s: f64, to_s: f64) -> Metrics {
    error_stats(&trace.time_s, &trace.error_rev, from_s, to_s)
}

/// The same statistics of the error against another set-point `r` (sampled as the trace): r − θ.
/// For a noisy reference ([`crate::reference::ReferenceConfig::noise_free`]) this is the error
/// against the true heave, i.e. the load's own motion, where `tracking` scores against what the
/// sensor said.
pub fn tracking_against(trace: &Trace, r: &[f64], from_s: f64, to_s: f64) -> Metrics {
    let e: Vec<f64> = r
        .iter()
        .zip(&trace.position_rev)
        .map(|(r, p)| r - p)
        .collect();
    error_stats(&trace.time_s[..e.len()], &e, from_s, to_s)
}

/// `m` with its metres from the error series `error_m` [m] (on a layered drum, where metres are
/// not revolutions × π · 0.4064 m), over the same window.
pub fn with_error_m(m: Metrics, time_s: &[f64], error_m: &[f64]) -> Metrics {
    let e: Vec<f64> = error_m.iter().map(|e| e / rev_to_m(1.0)).collect();
    let in_m = error_stats(time_s, &e, m.score_from_s, m.score_to_s);
    Metrics {
        error_std_m: in_m.error_std_m,
        error_max_abs_m: in_m.error_max_abs_m,
        ..m
    }
}

/// Statistics of any per-sample error series [rev] over the window.
pub fn error_stats(time_s: &[f64], error_rev: &[f64], from_s: f64, to_s: f64) -> Metrics {
    let tol = 1e-9;
    let errs = time_s
        .iter()
        .zip(error_rev)
        .filter(|(t, e)| **t >= from_s - tol && **t <= to_s + tol && e.is_finite())
        .map(|(_, e)| *e);
    let (mut n, mut mean, mut m2, mut max_abs) = (0usize, 0.0, 0.0, 0.0f64);
    for e in errs {
        // Welford's update
        n += 1;
        let d = e - mean;
        mean += d / n as f64;
        m2 += d * (e - mean);
        max_abs = max_abs.max(e.abs());
    }
    let std = if n > 1 {
        (m2 / (n - 1) as f64).sqrt()
    } else {
        f64::NAN
    };
    let (mean, max_abs) = if n > 0 {
        (mean, max_abs)
    } else {
        (f64::NAN, f64::NAN)
    };
    Metrics {
        error_std_rev: std,
        error_std_m: rev_to_m(std),
        error_mean_rev: mean,
        error_max_abs_rev: max_abs,
        error_max_abs_m: rev_to_m(max_abs),
        n_scored: n,
        score_from_s: from_s,
        score_to_s: to_s,
    }
}

/// Distribution of the control-step wall time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolveTime {
    /// Median [µs].
    pub median_us: f64,
    /// 99th percentile [µs].
    pub p99_us: f64,
    /// Maximum [µs].
    pub max_us: f64,
}

/// Solve-time statistics of a trace (NaN for an open-loop run).
pub fn solve_time(trace: &Trace) -> SolveTime {
    let mut v: Vec<f64> = trace
        .solve_ns
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .collect();
    if v.is_empty() {
        return SolveTime {
            median_us: f64::NAN,
            p99_us: f64::NAN,
            max_us: f64::NAN,
        };
    }
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize] * 1e-3;
    SolveTime {
        median_us: q(0.5),
        p99_us: q(0.99),
        max_us: q(1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn std_matches_the_two_pass_formula_and_the_window_is_inclusive() {
        let t: Vec<f64> = (0..11).map(|k| k as f64).collect();
        let e = vec![9.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 9.0];
        let tr = Trace {
            time_s: t,
            error_rev: e,
            ..Default::default()
        };
        let m = tracking(&tr, 1.0, 9.0);
        assert_eq!(m.n_scored, 9);
        // 1..9: mean 5, sample variance 7.5
        assert!((m.error_std_rev - 7.5f64.sqrt()).abs() < 1e-12);
        assert!((m.error_std_m - 7.5f64.sqrt() * 1.27674).abs() < 1e-4);
        assert_eq!(m.error_max_abs_rev, 9.0);
        assert_eq!(m.error_mean_rev, 5.0);
    }
}
