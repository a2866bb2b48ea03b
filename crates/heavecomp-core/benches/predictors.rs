//! Predictor cost per 20 Hz sample: one `update` plus one 5 s-ahead prediction (100 samples),
//! on a two-tone sea after warm-up (so identification and AR refits are amortised in).
//! Run: `cargo bench -p heavecomp-core --bench predictors`.
use criterion::{criterion_group, criterion_main, Criterion};
use heavecomp_core::predict::{AnyPredictor, Predictor, PredictorConfig};
use std::hint::black_box;

fn sea(k: usize) -> f64 {
    let t = k as f64 * 0.05;
    (std::f64::consts::TAU * t / 9.0).sin() + 0.4 * (std::f64::consts::TAU * t / 5.3 + 1.0).sin()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("predictor_update_and_5s_prediction");
    for name in ["thesis", "kalman", "ar"] {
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
