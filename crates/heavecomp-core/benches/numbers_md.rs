//! The MPC problems of `shared/reference/numbers.md` ("QP / MPC solve time"), shared by the
//! criterion bench and the per-solve statistics example: condensed thesis MPC, ts = 0.05 s,
//! u ∈ [−2.34, 1.86] V, |Δu| ≤ 0.5 V/step, a saturating 0.25 Hz reference.
use heavecomp_core::mpc::{Mpc, MpcConfig};
use heavecomp_core::signals::Observation;

/// The (Np, Nc) pairs numbers.md reports.
pub const SHAPES: [(usize, usize); 3] = [(5, 1), (20, 5), (50, 10)];

/// One period (4 s at 20 Hz) of the reference.
pub const PERIOD: usize = 80;

/// A closed loop of the MPC on its own model, one `step` per call, the reference cycling.
pub struct Loop {
    /// The controller.
    pub mpc: Mpc,
    table: Vec<f64>,
    x: [f64; 2],
    k: usize,
}

impl Loop {
    /// The loop for (np, nc).
    pub fn new(np: usize, nc: usize) -> Self {
        let cfg = MpcConfig {
            np,
            nc,
            u_min_v: -2.34,
            u_max_v: 1.86,
            du_max_v: Some(0.5),
            ..Default::default()
        };
        // 0.25 Hz × 3 rev needs 4.7 rps: the input bounds saturate
        let table = (0..PERIOD + np + 1)
            .map(|k| 3.0 * (std::f64::consts::TAU * 0.25 * 0.05 * k as f64).sin())
            .collect();
        Self {
            mpc: Mpc::new(cfg).unwrap(),
            table,
            x: [0.0, 0.0],
            k: 0,
        }
    }

    /// One closed-loop step; returns the input applied.
    #[inline]
    pub fn step(&mut self) -> f64 {
        let np = self.mpc.config().np;
        let i = self.k % PERIOD;
        let (u, _) = self.mpc.step(&Observation {
            position_rev: self.x[0],
            reference_rev: &self.table[i..i + np + 1],
        });
        let d = self.mpc.discrete_model();
        self.x = [
            d.phi[0][0] * self.x[0] + d.phi[0][1] * self.x[1] + d.gamma[0] * u,
            d.phi[1][1] * self.x[1] + d.gamma[1] * u,
        ];
        self.k += 1;
        u
    }
}
