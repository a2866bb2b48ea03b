//! Predictor cost per 20 Hz sample: one `update` plus one 5 s-ahead prediction (100 samples),
//! on a broadband sea (eight tones, 4–16 s, plus 1 cm of white noise) after warm-up, so that
//! identification and AR refits are amortised in and the AIC order is a realistic one.
//! Run: `cargo bench -p heavecomp-core --bench predictors`.
use criterion::{criterion_group, criterion_main, Criterion};
use heavecomp_core::predict::{AnyPredictor, Predictor, PredictorConfig, METHODS};
use std::hint::black_box;

fn sea(k: usize) -> f64 {
    let t = k as f64 * 0.05;
    let tones: f64 = (0..8)
        .map(|i| {
            let period = 4.0 * 1.22_f64.powi(i);
            (std::f64::consts::TAU * t / period + i as f64).sin() / (1.0 + (i as f64 - 4.0).abs())
        })
        .sum();
    // a fixed-seed LCG: the same noise in every run
    let r = (k as u64)
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    tones + 0.01 * ((r >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("predictor_update_and_5s_prediction");
    for name in METHODS {
        let mut p = AnyPredictor::new(&PredictorConfig::named(name).unwrap()).unwrap();
        let mut k = 0;
        while k < 20 * 700 {
            p.update(sea(k));
            k += 1;
        }
        let mut out = vec![0.0; 100];
        g.bench_function(name, |b| {
            b.iter(|| {
                p.update(black_box(sea(k)));
                k += 1;
                black_box(p.predict(&mut out))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
