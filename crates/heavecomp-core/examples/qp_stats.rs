//! QP statistics of the benchmark scenario (numbers.md shapes): active constraints and
//! iterations per step. `cargo run --release -p heavecomp-core --example qp_stats`
use heavecomp_core::mpc::{Mpc, MpcConfig};
use heavecomp_core::signals::Observation;

fn main() {
    for (np, nc) in [(20usize, 5usize), (50, 10)] {
        let cfg = MpcConfig { np, nc, u_min_v: -2.34, u_max_v: 1.86, du_max_v: Some(0.5), ..Default::default() };
        let mut mpc = Mpc::new(cfg).unwrap();
        let d = mpc.discrete_model();
        let (mut x, mut it, mut act, mut it_max) = ([0.0f64, 0.0], 0usize, 0usize, 0usize);
        let steps = 800;
        for k in 0..steps {
            let r: Vec<f64> = (0..=np).map(|i| 3.0 * (std::f64::consts::TAU * 0.25 * 0.05 * (k + i) as f64).sin()).collect();
            let (u, _) = mpc.step(&Observation { position_rev: x[0], reference_rev: &r });
            x = [d.phi[0][0] * x[0] + d.phi[0][1] * x[1] + d.gamma[0] * u, d.phi[1][1] * x[1] + d.gamma[1] * u];
            it += mpc.qp_iterations();
            it_max = it_max.max(mpc.qp_iterations());
            act += mpc.active_constraints();
        }
        println!("np {np} nc {nc}: iterations mean {:.1} max {it_max}, active mean {:.1}", it as f64 / steps as f64, act as f64 / steps as f64);
    }
}
