//! Per-solve statistics of the benchmark QPs of `shared/reference/numbers.md` (condensed thesis
//! MPC, ts = 0.05 s, u ∈ [−2.34, 1.86] V, |Δu| ≤ 0.5 V/step, saturating 0.25 Hz reference): QP
//! iterations, active constraints, and the **median** wall time per solve (numbers.md reports
//! medians; criterion reports means). `cargo run --release -p heavecomp-core --example qp_stats`
use heavecomp_core::mpc::{Mpc, MpcConfig};
use heavecomp_core::signals::Observation;
use std::time::Instant;

fn main() {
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
        let period = 80;
        let table: Vec<f64> = (0..period + np + 1)
            .map(|k| 3.0 * (std::f64::consts::TAU * 0.25 * 0.05 * k as f64).sin())
            .collect();
        let (mut x, mut it, mut act, mut it_max) = ([0.0f64, 0.0], 0usize, 0usize, 0usize);
        let steps = 200_000;
        let mut ns = Vec::with_capacity(steps);
        for k in 0..steps {
            let r = &table[k % period..k % period + np + 1];
            let t0 = Instant::now();
            let (u, _) = mpc.step(&Observation {
                position_rev: x[0],
                reference_rev: r,
            });
            ns.push(t0.elapsed().as_nanos() as f64);
            x = [
                d.phi[0][0] * x[0] + d.phi[0][1] * x[1] + d.gamma[0] * u,
                d.phi[1][1] * x[1] + d.gamma[1] * u,
            ];
            it += mpc.qp_iterations();
            it_max = it_max.max(mpc.qp_iterations());
            act += mpc.active_constraints();
        }
        ns.sort_by(f64::total_cmp);
        let q = |p: f64| ns[((ns.len() - 1) as f64 * p) as usize] / 1e3;
        println!(
            "(np, nc) = ({np:2}, {nc:2}): solve median {:.3} µs, p90 {:.3} µs, p99 {:.3} µs; QP iterations mean {:.1} (max {it_max}), active mean {:.1}",
            q(0.5),
            q(0.9),
            q(0.99),
            it as f64 / steps as f64,
            act as f64 / steps as f64
        );
    }
}
