//! Controller step cost. The MPC cases are the QPs of `shared/reference/numbers.md` ("measured
//! speeds of well-kept QP solvers"): condensed thesis MPC, ts = 0.05 s, u ∈ [−2.34, 1.86] V,
//! |Δu| ≤ 0.5 V/step, a saturating 0.25 Hz reference, (Np, Nc) = (5, 1), (20, 5), (50, 10).
//! Each iteration is one closed-loop step on the MPC's own model, so the active set changes as it
//! would in operation. Run: `cargo bench -p heavecomp-core --bench controllers`.
use criterion::{criterion_group, criterion_main, Criterion};
use heavecomp_core::mpc::{Mpc, MpcConfig};
use heavecomp_core::pid::{Pid, PidConfig};
use heavecomp_core::pipeline::{ControlLoop, ControllerConfig, LoopConfig};
use heavecomp_core::signals::Observation;
use std::hint::black_box;

const AMPLITUDE_REV: f64 = 3.0; // 0.25 Hz × 3 rev needs 4.7 rps: the input bounds saturate

fn reference(k: usize) -> f64 {
    AMPLITUDE_REV * (std::f64::consts::TAU * 0.25 * 0.05 * k as f64).sin()
}

fn bench_mpc(c: &mut Criterion) {
    let mut g = c.benchmark_group("mpc_step");
    for (np, nc) in [(5usize, 1usize), (20, 5), (50, 10)] {
        let cfg = MpcConfig {
            np,
            nc,
            u_min_v: -2.34,
            u_max_v: 1.86,
            du_max_v: Some(0.5),
            ..Default::default()
        };
        let mut mpc = Mpc::new(cfg).unwrap();
        let d = mpc.discrete_model();
        // a reference table long enough for one period plus the horizon, indexed cyclically
        let period = 80; // 4 s at 20 Hz
        let table: Vec<f64> = (0..period + np + 1).map(reference).collect();
        let mut x = [0.0f64, 0.0];
        let mut k = 0usize;
        g.bench_function(format!("np{np}_nc{nc}"), |b| {
            b.iter(|| {
                let r = &table[k % period..k % period + np + 1];
                let (u, st) = mpc.step(black_box(&Observation {
                    position_rev: x[0],
                    reference_rev: r,
                }));
                x = [
                    d.phi[0][0] * x[0] + d.phi[0][1] * x[1] + d.gamma[0] * u,
                    d.phi[1][1] * x[1] + d.gamma[1] * u,
                ];
                k += 1;
                black_box(st)
            })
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
    let mut lp = ControlLoop::new(&LoopConfig {
        controller: ControllerConfig::Mpc(MpcConfig::default()),
        ..Default::default()
    })
    .unwrap();
    let table: Vec<f64> = (0..86).map(reference).collect();
    let mut k = 0usize;
    c.bench_function("control_loop_step_thesis_mpc", |b| {
        b.iter(|| {
            k += 1;
            let r = &table[k % 80..k % 80 + 6];
            black_box(lp.step(black_box(&Observation {
                position_rev: 0.95 * r[0],
                reference_rev: r,
            })))
        })
    });
}

criterion_group!(benches, bench_mpc, bench_pid_and_loop);
criterion_main!(benches);
