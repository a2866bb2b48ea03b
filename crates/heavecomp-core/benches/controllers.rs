//! Controller step cost. The MPC cases are the QPs of `shared/reference/numbers.md` ("measured
//! speeds of well-kept QP solvers"): condensed thesis MPC, ts = 0.05 s, u ∈ [−2.34, 1.86] V,
//! |Δu| ≤ 0.5 V/step, a saturating 0.25 Hz reference, (Np, Nc) = (5, 1), (20, 5), (50, 10).
//! Each iteration is one closed-loop step on the MPC's own model, so the active set changes as it
//! would in operation. Run: `cargo bench -p heavecomp-core --bench controllers`.
use criterion::{criterion_group, criterion_main, Criterion};

mod numbers_md;
use heavecomp_core::mpc::{MpcConfig, ParallelIntegral, VelocityEstimate};
use heavecomp_core::pid::{Pid, PidConfig};
use heavecomp_core::pipeline::{ControlLoop, ControllerConfig, LoopConfig, PayloadCompensation};
use heavecomp_core::signals::Observation;
use heavecomp_core::valve::ValveCorrectionConfig;
use std::hint::black_box;

const AMPLITUDE_REV: f64 = 3.0; // 0.25 Hz × 3 rev needs 4.7 rps: the input bounds saturate

fn reference(k: usize) -> f64 {
    AMPLITUDE_REV * (std::f64::consts::TAU * 0.25 * 0.05 * k as f64).sin()
}

fn bench_mpc(c: &mut Criterion) {
    let mut g = c.benchmark_group("mpc_step");
    for (np, nc) in numbers_md::SHAPES {
        let mut lp = numbers_md::Loop::new(np, nc);
        g.bench_function(format!("np{np}_nc{nc}"), |b| {
            b.iter(|| black_box(lp.step()))
        });
    }
    g.finish();
}

fn bench_pid_and_loop(c: &mut Criterion) {
    let mut pid = Pid::new(PidConfig::default()).unwrap();
    let mut k = 0usize;
    c.bench_function("pid_step", |b| {
        b.iter(|| {
            k += 1;
            let r = [reference(k)];
            black_box(pid.step(black_box(&Observation {
                position_rev: 0.9 * r[0],
                reference_rev: &r,
            })))
        })
    });
    let table: Vec<f64> = (0..96).map(reference).collect();
    // the thesis MPC, and `--controller best`'s shape: the tuned horizons and weight
    // (python/heavecomp/best_tuned.toml: Np = 3, Nc = 2, R = 0.109, so the QP path; the Kalman
    // velocity estimate), the parallel
    // integral and a 42-point identified gain table (the model file of an identification on the
    // hydraulic plant)
    let best_valve = ValveCorrectionConfig {
        gain_table: (-21..=21)
            .map(|i| {
                let u = i as f64 * 0.19;
                [u, u * (0.8 + 0.1 * u.abs())]
            })
            .collect(),
        ..Default::default()
    };
    let kalman = VelocityEstimate::Kalman {
        input_noise_v: 0.3,
        position_noise_rev: 5.0e-6,
    };
    let configs = [
        (
            "control_loop_step_thesis_mpc",
            MpcConfig::default(),
            ValveCorrectionConfig::default(),
            None,
        ),
        (
            "control_loop_step_best",
            MpcConfig {
                np: 3,
                nc: 2,
                r: 0.109,
                velocity_estimate: kalman,
                integral: Some(ParallelIntegral {
                    ki_v_per_rev_s: 42.0,
                    ..Default::default()
                }),
                ..Default::default()
            },
            best_valve.clone(),
            None,
        ),
        (
            // the short-cable profile (best_tuned_short_cable.toml: Np = 9, Nc = 1, ζ_a = 0.085)
            // with the payload damping from a tension reading (a 10 m cable, 903 kg)
            "control_loop_step_best_short_cable",
            MpcConfig {
                np: 9,
                nc: 1,
                r: 14.05,
                velocity_estimate: kalman,
                integral: Some(ParallelIntegral {
                    ki_v_per_rev_s: 2.1,
                    ..Default::default()
                }),
                ..Default::default()
            },
            best_valve,
            Some(PayloadCompensation {
                damping_ratio: 0.085,
                ..PayloadCompensation::new(656_000.0, 8_856.0)
            }),
        ),
    ];
    for (name, mpc, valve, payload) in configs {
        let mut lp = ControlLoop::new(&LoopConfig {
            controller: ControllerConfig::Mpc(mpc),
            valve,
            payload,
        })
        .unwrap();
        let n = mpc.np + 1;
        let mut k = 0usize;
        c.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                let r = &table[k % 78..k % 78 + n];
                let tension = 8_856.0 + 300.0 * (k as f64 * 0.9).sin();
                black_box(lp.step_with_tension(
                    black_box(&Observation {
                        position_rev: 0.95 * r[0],
                        reference_rev: r,
                    }),
                    if payload.is_some() { tension } else { f64::NAN },
                ))
            })
        });
    }
}

criterion_group!(benches, bench_mpc, bench_pid_and_loop);
criterion_main!(benches);
