//! Per-solve statistics of the benchmark QPs of `shared/reference/numbers.md` (see
//! `benches/numbers_md.rs`): QP iterations, active constraints, and the **median** wall time per
//! solve (numbers.md reports medians; criterion reports means).
//! `cargo run --release -p heavecomp-core --example qp_stats`
use std::time::Instant;

#[path = "../benches/numbers_md.rs"]
mod numbers_md;

fn main() {
    for (np, nc) in numbers_md::SHAPES {
        let mut lp = numbers_md::Loop::new(np, nc);
        let (mut it, mut act, mut it_max) = (0usize, 0usize, 0usize);
        let steps = 200_000;
        let mut ns = Vec::with_capacity(steps);
        for _ in 0..steps {
            let t0 = Instant::now();
            lp.step();
            ns.push(t0.elapsed().as_nanos() as f64);
            it += lp.mpc.qp_iterations();
            it_max = it_max.max(lp.mpc.qp_iterations());
            act += lp.mpc.active_constraints();
        }
        ns.sort_by(f64::total_cmp);
        let q = |p: f64| ns[((ns.len() - 1) as f64 * p) as usize] / 1e3;
        println!(
            "(np, nc) = ({np:2}, {nc:2}): step median {:.3} µs, p90 {:.3} µs, p99 {:.3} µs; QP iterations mean {:.1} (max {it_max}), active mean {:.1}",
            q(0.5),
            q(0.9),
            q(0.99),
            it as f64 / steps as f64,
            act as f64 / steps as f64
        );
    }
}
