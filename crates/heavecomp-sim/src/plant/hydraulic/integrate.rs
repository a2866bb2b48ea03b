//! Fixed-step, linearly implicit integration of the stiff hydraulic states.
//!
//! Why implicit: the line pressures are stiff. An open "to T" orifice at low Δp has a conductance
//! that, over a 1 L line at E ≈ 1 GPa, gives eigenvalues of 10³–10⁶ s⁻¹ (its laminar region at a
//! few pascals, hydraulics.md §4.3), and the friction's Coulomb tanh near zero speed adds
//! ≈ 10⁴ s⁻¹. An explicit method would need steps of ~1 µs; the dynamics that matter (the spool's
//! 30 ms, the winch's 24 rad/s pole, the hydraulic resonance at tens of Hz) are resolved by 1 ms.
//!
//! Method: the two-stage Rosenbrock method ROS2 of Verwer, Spee, Blom & Hundsdorfer (SIAM J. Sci.
//! Comput. 20(4), 1999), order 2, L-stable, with γ = 1 + 1/√2:
//!
//! ```text
//! W = I − γ h J,    W k₁ = f(y),    W k₂ = f(y + h k₁) − 2 k₁,    y⁺ = y + (3/2) h k₁ + (1/2) h k₂
//! ```
//!
//! It is second order for any W (a W-method), so the finite-difference Jacobian J (one column per
//! state f depends on) costs accuracy nothing, and may be kept for a few steps
//! ([`JACOBIAN_REUSE`]); L-stability damps the stiff modes in one step
//! instead of ringing as the trapezoidal rule would. Cost per step: 2 + n_dep evaluations of f and
//! one LU of W (nalgebra, partial pivoting) on the active states only: inactive slots (no CBV,
//! ideal pump, rigid load) have f = 0 and stay put.
//!
//! The step is fixed in the sense that the plant always lands on the runner's 1 ms grid, but it
//! is not blind: the embedded first-order solution ŷ = y + h k₁ gives the error estimate
//! y⁺ − ŷ = (h/2)(k₁ + k₂), and a step whose scaled estimate exceeds 1 is redone as two halves
//! (the plant's `substep`). That matters where the right-hand side turns sharply within a step:
//! friction breaking away (the Coulomb tanh spans ±0.01 rad/s), a CBV cracking, a line
//! cavitating. Elsewhere one step per millisecond passes.

use nalgebra::{Const, DimMin, SMatrix, SVector};

/// Number of state slots.
pub const N: usize = 10;

const GAMMA: f64 = 1.0 + core::f64::consts::FRAC_1_SQRT_2;

/// Steps a Jacobian is used for before it is evaluated again (ROS2 is a W-method, so an older J
/// costs no order; a rejected step evaluates it afresh, see [`Jacobian::invalidate`]).
pub const JACOBIAN_REUSE: u32 = 8;

/// The finite-difference Jacobian ∂f/∂y, kept between steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Jacobian {
    m: SMatrix<f64, N, N>,
    age: u32,
}

impl Default for Jacobian {
    fn default() -> Self {
        Self {
            m: SMatrix::zeros(),
            age: JACOBIAN_REUSE,
        }
    }
}

impl Jacobian {
    /// Forces a fresh evaluation at the next step.
    pub fn invalidate(&mut self) {
        self.age = JACOBIAN_REUSE;
    }
}

/// The fixed structure of the integration: which states are integrated, which the right-hand side
/// depends on (Jacobian columns), their magnitudes (finite-difference increments) and the
/// absolute error tolerance of each.
#[derive(Debug, Clone)]
pub struct Ros2 {
    /// The integrated states (the others have f = 0 and are left alone).
    active: Vec<usize>,
    /// Jacobian columns to evaluate (a subset of `active`).
    depends: Vec<usize>,
    /// Typical magnitude of each state.
    scale: [f64; N],
    /// Absolute tolerance per state.
    atol: [f64; N],
    /// Relative tolerance.
    rtol: f64,
}

impl Ros2 {
    /// `active`: the integrated states (4, 6, 8 or 10 of them); `depends`: the ones the
    /// right-hand side depends on; `scale`: typical magnitude per state; `atol`, `rtol`: the error
    /// tolerances of the estimate.
    pub fn new(
        active: Vec<usize>,
        depends: Vec<usize>,
        scale: [f64; N],
        atol: [f64; N],
        rtol: f64,
    ) -> Self {
        assert!(
            [4, 6, 8, 10].contains(&active.len()) && depends.iter().all(|d| active.contains(d)),
            "active states: 4 core + 2 per option"
        );
        Self {
            active,
            depends,
            scale,
            atol,
            rtol,
        }
    }

    /// One step of length `h` of ẏ = f(y). Returns the scaled error estimate
    /// max_i |(h/2)(k₁ + k₂)|_i / (atol_i + rtol |y_i|) (≤ 1: accept), or `None` (leaving `y`)
    /// if W is singular.
    ///
    /// The linear algebra runs on the active block only, at its size (profiling the loaded run
    /// with a CBV put half of the time in a 10 × 10 LU of which 6 × 6 was live).
    pub fn step(
        &self,
        y: &mut [f64; N],
        h: f64,
        jac: &mut Jacobian,
        f: impl Fn(&[f64; N], &mut [f64; N]),
    ) -> Option<f64> {
        match self.active.len() {
            4 => self.step_k::<4>(y, h, jac, f),
            6 => self.step_k::<6>(y, h, jac, f),
            8 => self.step_k::<8>(y, h, jac, f),
            _ => self.step_k::<10>(y, h, jac, f),
        }
    }

    fn step_k<const K: usize>(
        &self,
        y: &mut [f64; N],
        h: f64,
        jac: &mut Jacobian,
        f: impl Fn(&[f64; N], &mut [f64; N]),
    ) -> Option<f64>
    where
        Const<K>: DimMin<Const<K>, Output = Const<K>>,
    {
        let idx: [usize; K] = self.active[..K].try_into().ok()?;
        let mut f0 = [0.0; N];
        f(y, &mut f0);
        if jac.age >= JACOBIAN_REUSE {
            let mut yj = *y;
            let mut fj = [0.0; N];
            for &j in &self.depends {
                let d = f64::EPSILON.sqrt() * y[j].abs().max(self.scale[j]);
                yj[j] = y[j] + d;
                f(&yj, &mut fj);
                yj[j] = y[j];
                for i in 0..N {
                    jac.m[(i, j)] = (fj[i] - f0[i]) / d;
                }
            }
            jac.age = 0;
        }
        jac.age += 1;
        let w = SMatrix::<f64, K, K>::from_fn(|r, c| {
            let id = if r == c { 1.0 } else { 0.0 };
            id - GAMMA * h * jac.m[(idx[r], idx[c])]
        });
        let lu = w.lu();
        let k1 = lu.solve(&SVector::<f64, K>::from_fn(|r, _| f0[idx[r]]))?;
        let mut y1 = *y;
        for (r, &i) in idx.iter().enumerate() {
            y1[i] += h * k1[r];
        }
        let mut f1 = [0.0; N];
        f(&y1, &mut f1);
        let k2 = lu.solve(&SVector::<f64, K>::from_fn(|r, _| f1[idx[r]] - 2.0 * k1[r]))?;
        let mut err = 0.0f64;
        for (r, &i) in idx.iter().enumerate() {
            let y_new = y[i] + h * (1.5 * k1[r] + 0.5 * k2[r]);
            let e = 0.5 * h * (k1[r] + k2[r]);
            err = err.max(e.abs() / (self.atol[i] + self.rtol * y_new.abs()));
            y[i] = y_new;
        }
        Some(if err.is_nan() { f64::INFINITY } else { err })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decay(y: &[f64; N], d: &mut [f64; N]) {
        // a slow mode coupled to a very stiff one (λ = −1, −1e6)
        d[0] = -y[0];
        d[1] = -1e6 * (y[1] - y[0].cos());
    }

    #[test]
    fn second_order_on_a_stiff_problem_and_stable_at_large_steps() {
        let ros = Ros2::new(vec![0, 1, 2, 3], vec![0, 1], [1.0; N], [1e-6; N], 1e-6);
        let run = |h: f64| {
            let mut y = [0.0; N];
            y[0] = 1.0;
            y[1] = 0.0;
            let n = (1.0 / h).round() as usize;
            let mut jac = Jacobian::default();
            for _ in 0..n {
                assert!(ros.step(&mut y, h, &mut jac, decay).is_some());
            }
            (y[0] - (-1.0f64).exp()).abs()
        };
        let (e1, e2) = (run(0.01), run(0.005));
        assert!(e1 < 1e-4, "{e1}");
        let order = (e1 / e2).log2();
        assert!((order - 2.0).abs() < 0.2, "order {order}");
        // the stiff component follows its slow manifold, no ringing, at h·λ = 1e4
        let mut y = [0.0; N];
        y[0] = 1.0;
        let mut jac = Jacobian::default();
        for _ in 0..100 {
            ros.step(&mut y, 0.01, &mut jac, decay);
        }
        assert!((y[1] - y[0].cos()).abs() < 1e-4, "{:?}", &y[..2]);
    }
}
