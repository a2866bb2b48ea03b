//! Profiling harness for the AR predictor (callgrind): 20 000 samples of update + 5 s prediction.
use heavecomp_core::predict::{AnyPredictor, Predictor, PredictorConfig};
fn main() {
    let mut p = AnyPredictor::new(&PredictorConfig::named("ar").unwrap()).unwrap();
    let mut out = vec![0.0; 100];
    let mut acc = 0.0;
    for k in 0..40_000 {
        let t = k as f64 * 0.05;
        p.update((t / 9.0 * 6.283).sin() + 0.4 * (t / 5.3 * 6.283 + 1.0).sin());
        if p.predict(&mut out) {
            acc += out[99];
        }
    }
    println!("{acc}");
}
