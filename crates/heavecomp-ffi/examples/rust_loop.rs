//! The loop of `examples/c/loop.c`, in Rust, for comparing outputs line by line.
use heavecomp_core::pipeline::{ControlLoop, Controller, LoopConfig};
use heavecomp_core::signals::Observation;

fn main() {
    let mut lp = ControlLoop::new(&LoopConfig::default()).unwrap();
    let (ts, a, k) = (0.05f64, 23.78f64, 26.6167f64 / 23.78);
    let e = (-a * ts).exp();
    let q = (1.0 - e) / a;
    let (mut theta, mut omega) = (0.0f64, 0.0f64);
    let n = lp.controller().preview_len();
    for step in 0..200 {
        let preview: Vec<f64> = (0..n)
            .map(|i| 2.0 * (2.0 * std::f64::consts::PI * 0.1 * (step as f64 + i as f64) * ts).sin())
            .collect();
        let out = lp.step(&Observation {
            position_rev: theta,
            reference_rev: &preview,
        });
        println!(
            "{step} {:.12e} {:.12e} {}",
            out.model_v,
            out.valve_v,
            out.status.code()
        );
        let u = out.model_v;
        let theta1 = theta + q * omega + k * (ts - q) * u;
        omega = e * omega + k * (1.0 - e) * u;
        theta = theta1;
    }
}
