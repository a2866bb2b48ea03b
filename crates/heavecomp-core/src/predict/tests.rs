//! Predictors on signals whose future is known.
use super::*;
use alloc::vec;
use core::f64::consts::TAU;

fn two_tone(t: f64) -> f64 {
    1.0 * libm::sin(TAU * 0.1 * t) + 0.4 * libm::sin(TAU * 0.17 * t + 1.0) + 0.05
}

/// Feeds `secs` of `f` at 20 Hz and returns the worst prediction error over the horizon
/// (1…100 samples = 5 s) at the last 20 instants.
fn worst_error(p: &mut AnyPredictor, f: impl Fn(f64) -> f64, secs: f64) -> f64 {
    let n = (secs * 20.0) as usize;
    let mut out = vec![0.0; 100];
    let mut worst: f64 = 0.0;
    for k in 0..n {
        p.update(f(k as f64 * 0.05));
        if k + 20 >= n {
            assert!(p.predict(&mut out), "not ready after {secs} s");
            for (i, o) in out.iter().enumerate() {
                worst = worst.max((o - f((k + 1 + i) as f64 * 0.05)).abs());
            }
        }
    }
    worst
}

#[test]
fn thesis_predictor_follows_a_sine() {
    let mut p = AnyPredictor::new(&PredictorConfig::named("thesis").unwrap()).unwrap();
    // a sine on a DFT bin (0.1 Hz = 12/120 s): the thesis method is exact up to its observer
    let e = worst_error(&mut p, |t| 0.8 * libm::sin(TAU * 0.1 * t), 200.0);
    assert!(e < 0.02, "worst 5 s error {e}");
}

#[test]
fn kalman_and_ar_predict_two_tones() {
    // (the Kalman model's third mode sits on leakage of the two tones and its frequencies are
    // biased by it; the AR model has no such limit)
    for (name, tol) in [("kalman", 0.1), ("ar", 0.02)] {
        let mut p = AnyPredictor::new(&PredictorConfig::named(name).unwrap()).unwrap();
        let e = worst_error(&mut p, two_tone, 300.0);
        assert!(e < tol, "{name}: worst 5 s error {e}");
    }
}

#[test]
fn not_ready_while_warming_up() {
    let mut p = AnyPredictor::new(&PredictorConfig::named("thesis").unwrap()).unwrap();
    for k in 0..100 {
        assert_eq!(
            p.update(two_tone(k as f64 * 0.05)),
            PredictStatus::WarmingUp
        );
    }
    let mut out = [7.0; 4];
    assert!(!p.predict(&mut out));
    assert_eq!(out, [7.0; 4]);
}

#[test]
fn gaps_coast_or_reset_as_configured() {
    for name in ["kalman", "ar"] {
        let mut p = AnyPredictor::new(&PredictorConfig::named(name).unwrap()).unwrap();
        for k in 0..6000 {
            p.update(two_tone(k as f64 * 0.05));
        }
        // 1 s gap: coasts (limit 2 s), then predicts on
        for _ in 0..20 {
            assert_eq!(p.update(f64::NAN), PredictStatus::Coasting, "{name}");
        }
        let mut out = [0.0; 20];
        assert!(p.predict(&mut out), "{name}");
        let e = (out[19] - two_tone(6040.0 * 0.05)).abs();
        assert!(e < 0.1, "{name}: coasted prediction off by {e}");
        // a 3 s gap exceeds the limit: reset
        let mut last = PredictStatus::Ready;
        for _ in 0..60 {
            last = p.update(f64::NAN);
        }
        assert_eq!(last, PredictStatus::Reset);
        assert_eq!(p.update(1.0), PredictStatus::WarmingUp);
    }
    let mut t = AnyPredictor::new(&PredictorConfig::named("thesis").unwrap()).unwrap();
    assert_eq!(t.update(f64::NAN), PredictStatus::Reset);
}

#[test]
fn bad_configuration_is_named() {
    let e = AnyPredictor::new(&PredictorConfig::Ar(ArConfig {
        order: 0,
        ..Default::default()
    }))
    .unwrap_err();
    assert!(e.to_string().starts_with("predict.order = 0"));
    let e = AnyPredictor::new(&PredictorConfig::Harmonic(HarmonicConfig {
        modes: 9,
        ..HarmonicConfig::thesis()
    }))
    .unwrap_err();
    assert!(e.to_string().starts_with("predict.modes = 9"));
    let e = AnyPredictor::new(&PredictorConfig::Ar(ArConfig {
        fit_window_s: 10.0,
        ..Default::default()
    }))
    .unwrap_err();
    assert!(e.to_string().starts_with("predict.fit_window_s"));
}

#[test]
fn noise_variance_of_white_noise() {
    // alternating ±a: Δ² = ±4a → var/6 = 16a²/6; for a uniform-like check use a known sequence
    let v = noise_variance((0..1000).map(|k| if k % 2 == 0 { 0.1 } else { -0.1 }));
    assert!((v - 16.0 * 0.01 / 6.0).abs() < 1e-12);
    assert!(noise_variance((0..1000).map(|k| k as f64 * 0.01)) < 1e-20);
}
