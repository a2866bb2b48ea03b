//! Exact dense convex QP: the Goldfarb–Idnani dual active-set method.
//!
//! Solves
//!
//! ```text
//! minimise ½ xᵀ H x + fᵀ x    subject to   cᵢᵀ x ≥ bᵢ,  i = 1…m
//! ```
//!
//! for a fixed positive-definite `H` and a fixed constraint matrix `C` (rows cᵢᵀ), with `f` and `b`
//! changing from solve to solve — exactly the shape of the condensed MPC problem, whose Hessian and
//! constraint normals depend only on the configuration. Everything that depends on `H` alone (the
//! Cholesky factor L and J₀ = L⁻ᵀ) is computed once in [`DenseQp::new`]; [`DenseQp::solve`] works in
//! buffers allocated there and never allocates.
//!
//! Method (D. Goldfarb and A. Idnani, "A numerically stable dual method for solving strictly convex
//! quadratic programs", Math. Programming 27, 1983): start at the unconstrained minimum
//! x = −H⁻¹f; repeatedly add the most violated constraint, taking primal/dual steps and dropping
//! constraints whose multiplier would turn negative; maintain J = L⁻ᵀQ and the triangular R of the
//! QR factorisation of L⁻¹N (N the active normals) with Givens rotations. It terminates in a finite
//! number of steps with the exact optimum (up to rounding), which is what the MPC needs: a first-order
//! solver at default tolerance (OSQP) returns inputs off by 0.1–0.3 V on these problems
//! (`shared/reference/numbers.md`).
//!
//! A row with bᵢ = −∞ is never active, so two-sided bounds with an open side cost nothing.

use alloc::vec;
use alloc::vec::Vec;

/// Outcome of one [`DenseQp::solve`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpStatus {
    /// The optimum was found; `active` constraints are active at it.
    Optimal {
        /// Number of active constraints at the optimum.
        active: usize,
        /// Number of add/drop iterations taken.
        iterations: usize,
    },
    /// The constraints have no common point (proved by the dual step being unbounded).
    Infeasible,
    /// The iteration limit was reached (should not happen for a well-posed problem).
    IterationLimit,
}

/// Why a QP could not be set up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpSetupError {
    /// `H` is not symmetric positive definite (Cholesky failed at this pivot).
    NotPositiveDefinite {
        /// Index of the failing pivot.
        pivot: usize,
    },
    /// A slice had the wrong length.
    Dimension,
}

/// A dense strictly convex QP with fixed `H` and `C`, solved exactly and without allocation.
#[derive(Debug, Clone)]
pub struct DenseQp {
    n: usize,
    m: usize,
    /// J₀ = L⁻ᵀ, column-major n×n.
    j0: Vec<f64>,
    /// Constraint normals, row-major m×n.
    c: Vec<f64>,
    max_iter: usize,
    // --- workspace (sized in `new`) ---
    j: Vec<f64>,
    r: Vec<f64>,
    d: Vec<f64>,
    z: Vec<f64>,
    rdir: Vec<f64>,
    u: Vec<f64>,
    act: Vec<usize>,
    is_active: Vec<bool>,
    /// Rows found, within round-off, to be satisfied but linearly dependent on the active set at a
    /// degenerate vertex; not chased again in this solve.
    ignored: Vec<bool>,
}

#[inline]
fn col(v: &[f64], n: usize, k: usize) -> &[f64] {
    &v[k * n..(k + 1) * n]
}

/// Applies the rotation [c s; −s c] to columns `a` and `b` (a < b) of a column-major matrix.
#[inline]
fn rotate_columns(mat: &mut [f64], n: usize, a: usize, b: usize, c: f64, s: f64) {
    let (left, right) = mat.split_at_mut(b * n);
    let ca = &mut left[a * n..(a + 1) * n];
    let cb = &mut right[..n];
    for (x, y) in ca.iter_mut().zip(cb.iter_mut()) {
        let (xa, yb) = (*x, *y);
        *x = c * xa + s * yb;
        *y = -s * xa + c * yb;
    }
}

impl DenseQp {
    /// Sets up the solver for Hessian `h` (n×n, row-major, symmetric positive definite) and
    /// constraint normals `c` (m×n, row-major). Allocates all workspace.
    pub fn new(n: usize, h: &[f64], m: usize, c: &[f64]) -> Result<Self, QpSetupError> {
        if n == 0 || h.len() != n * n || c.len() != m * n {
            return Err(QpSetupError::Dimension);
        }
        // Cholesky H = L Lᵀ (L lower, row-major in `l`).
        let mut l = vec![0.0; n * n];
        for i in 0..n {
            for k in 0..=i {
                let mut s = h[i * n + k];
                for p in 0..k {
                    s -= l[i * n + p] * l[k * n + p];
                }
                if i == k {
                    if !(s > 0.0) || !s.is_finite() {
                        return Err(QpSetupError::NotPositiveDefinite { pivot: i });
                    }
                    l[i * n + i] = libm::sqrt(s);
                } else {
                    l[i * n + k] = s / l[k * n + k];
                }
            }
        }
        // J₀ = L⁻ᵀ (upper triangular). Column k of L⁻ᵀ is row k of L⁻¹: solve L y = e_k for row k
        // of L⁻¹ ... equivalently Lᵀ J₀ = I, solved column by column (back substitution).
        let mut j0 = vec![0.0; n * n];
        for k in 0..n {
            // solve Lᵀ y = e_k
            for i in (0..n).rev() {
                let mut s = if i == k { 1.0 } else { 0.0 };
                for p in i + 1..n {
                    s -= l[p * n + i] * j0[k * n + p];
                }
                j0[k * n + i] = s / l[i * n + i];
            }
        }
        let max_iter = 4 * (n + m) + 16;
        Ok(Self {
            n,
            m,
            j0: j0.clone(),
            c: c.to_vec(),
            max_iter,
            j: j0,
            r: vec![0.0; n * n],
            d: vec![0.0; n],
            z: vec![0.0; n],
            rdir: vec![0.0; n],
            u: vec![0.0; n],
            act: vec![0; n],
            is_active: vec![false; m],
            ignored: vec![false; m],
        })
    }

    /// Number of variables.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Number of constraint rows.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Row `i` of the constraint matrix.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.c[i * self.n..(i + 1) * self.n]
    }

    /// Writes the unconstrained minimiser −H⁻¹f into `x` (= −J₀ J₀ᵀ f).
    pub fn unconstrained(&mut self, f: &[f64], x: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            self.d[k] = dot(col(&self.j0, n, k), f);
        }
        x.fill(0.0);
        for k in 0..n {
            let dk = self.d[k];
            for (xi, jik) in x.iter_mut().zip(col(&self.j0, n, k)) {
                *xi -= jik * dk;
            }
        }
    }

    /// Solves the QP for linear term `f` (length n) and lower bounds `b` (length m; −∞ disables a
    /// row), writing the minimiser into `x` (length n). Never allocates. On `Infeasible` or
    /// `IterationLimit`, `x` holds the last iterate (not feasible).
    pub fn solve(&mut self, f: &[f64], b: &[f64], x: &mut [f64]) -> QpStatus {
        let n = self.n;
        debug_assert!(f.len() == n && b.len() == self.m && x.len() == n);
        self.unconstrained(f, x);
        self.j.copy_from_slice(&self.j0);
        self.is_active.fill(false);
        self.ignored.fill(false);
        let mut q = 0usize; // number of active constraints
        let mut iterations = 0usize;

        loop {
            // Step 1: the most violated inactive constraint (violation scaled by the row norm
            // tolerance so that nearly-satisfied rows are not chased forever).
            let mut p = usize::MAX;
            let mut worst = 0.0;
            for i in 0..self.m {
                if self.is_active[i] || self.ignored[i] || b[i] == f64::NEG_INFINITY {
                    continue;
                }
                let row = self.row(i);
                let s = dot(row, x) - b[i];
                let scale: f64 = row.iter().zip(x.iter()).map(|(c, v)| libm::fabs(c * v)).sum();
                let tol = 1e-11 * (1.0 + libm::fabs(b[i]) + scale);
                if s < -tol && s < worst {
                    worst = s;
                    p = i;
                }
            }
            if p == usize::MAX {
                return QpStatus::Optimal { active: q, iterations };
            }
            let mut s_p = worst;
            let mut u_plus = 0.0;

            // Step 2: move towards satisfying constraint p.
            loop {
                iterations += 1;
                if iterations > self.max_iter {
                    return QpStatus::IterationLimit;
                }
                // d = Jᵀ n⁺
                for k in 0..n {
                    self.d[k] = dot(col(&self.j, n, k), &self.c[p * n..(p + 1) * n]);
                }
                // primal direction z = J₂ d₂ and its curvature zᵀn⁺ = |d₂|²
                let mut d2_sq = 0.0;
                for k in q..n {
                    d2_sq += self.d[k] * self.d[k];
                }
                let d_sq: f64 = self.d.iter().map(|v| v * v).sum();
                let full_step_possible = d2_sq > 1e-14 * d_sq;
                self.z.fill(0.0);
                if full_step_possible {
                    for k in q..n {
                        let dk = self.d[k];
                        for (zi, jik) in self.z.iter_mut().zip(col(&self.j, n, k)) {
                            *zi += jik * dk;
                        }
                    }
                }
                // dual direction r = R⁻¹ d₁ (back substitution, R upper triangular q×q)
                for i in (0..q).rev() {
                    let mut s = self.d[i];
                    for k in i + 1..q {
                        s -= self.r[k * n + i] * self.rdir[k];
                    }
                    self.rdir[i] = s / self.r[i * n + i];
                }
                // partial step t1 (largest dual step keeping multipliers ≥ 0), full step t2
                let mut t1 = f64::INFINITY;
                let mut l = usize::MAX;
                for k in 0..q {
                    if self.rdir[k] > 0.0 {
                        let t = self.u[k] / self.rdir[k];
                        if t < t1 {
                            t1 = t;
                            l = k;
                        }
                    }
                }
                let t2 = if full_step_possible { -s_p / d2_sq } else { f64::INFINITY };
                let t = if t1 < t2 { t1 } else { t2 };
                if t == f64::INFINITY {
                    // n⁺ depends on the active normals and no multiplier limits the dual step:
                    // infeasible — unless the violation is round-off at a degenerate vertex
                    let scale: f64 = self.c[p * n..(p + 1) * n].iter().zip(x.iter()).map(|(c, v)| libm::fabs(c * v)).sum();
                    if -s_p <= 1e-8 * (1.0 + libm::fabs(b[p]) + scale) {
                        self.ignored[p] = true;
                        break;
                    }
                    return QpStatus::Infeasible;
                }
                // take the step
                for k in 0..q {
                    self.u[k] -= t * self.rdir[k];
                }
                u_plus += t;
                if full_step_possible {
                    for (xi, zi) in x.iter_mut().zip(self.z.iter()) {
                        *xi += t * zi;
                    }
                }
                if t == t2 {
                    // full step: constraint p becomes active
                    self.add_constraint(q);
                    self.act[q] = p;
                    self.u[q] = u_plus;
                    self.is_active[p] = true;
                    q += 1;
                    break;
                }
                // partial step: drop constraint l, then continue with p
                self.drop_constraint(l, q);
                q -= 1;
                s_p = dot(&self.c[p * n..(p + 1) * n], x) - b[p];
                if s_p >= 0.0 {
                    // p became satisfied while dropping (degenerate); rescan
                    break;
                }
            }
        }
    }

    /// Adds the normal whose Jᵀn⁺ is in `self.d` as active column `q`: Givens rotations zero
    /// d[q+1..n] into d[q] (rotating the columns of J alike), and d[0..=q] becomes column q of R.
    fn add_constraint(&mut self, q: usize) {
        let n = self.n;
        for k in (q + 1..n).rev() {
            let (a, bv) = (self.d[k - 1], self.d[k]);
            if bv == 0.0 {
                continue;
            }
            let h = libm::hypot(a, bv);
            let (c, s) = (a / h, bv / h);
            self.d[k - 1] = h;
            self.d[k] = 0.0;
            rotate_columns(&mut self.j, n, k - 1, k, c, s);
        }
        for i in 0..=q {
            self.r[q * n + i] = self.d[i];
        }
    }

    /// Writes the Lagrange multiplier of every row (0 for inactive rows) after a successful
    /// [`solve`](Self::solve): H x + f = Σ λᵢ cᵢ with λ ≥ 0 at the optimum.
    pub fn multipliers(&self, lambda: &mut [f64]) {
        lambda.fill(0.0);
        for (k, &i) in self.act.iter().enumerate().take(self.active_count()) {
            lambda[i] = self.u[k];
        }
    }

    /// Number of constraints active after the last solve.
    pub fn active_count(&self) -> usize {
        self.is_active.iter().filter(|&&a| a).count()
    }

    /// Removes active constraint at position `l` (of `q`): deletes column l of R and restores its
    /// triangular form with row rotations, applied to the columns of J as well.
    fn drop_constraint(&mut self, l: usize, q: usize) {
        let n = self.n;
        let removed = self.act[l];
        self.is_active[removed] = false;
        for k in l..q - 1 {
            self.act[k] = self.act[k + 1];
            self.u[k] = self.u[k + 1];
            for i in 0..=k + 1 {
                self.r[k * n + i] = self.r[(k + 1) * n + i];
            }
        }
        // R is now upper Hessenberg from column l: zero R[k+1, k] for k = l..q−2
        for k in l..q.saturating_sub(1) {
            let (a, bv) = (self.r[k * n + k], self.r[k * n + k + 1]);
            if bv == 0.0 {
                continue;
            }
            let h = libm::hypot(a, bv);
            let (c, s) = (a / h, bv / h);
            for jc in k..q - 1 {
                let (x0, x1) = (self.r[jc * n + k], self.r[jc * n + k + 1]);
                self.r[jc * n + k] = c * x0 + s * x1;
                self.r[jc * n + k + 1] = -s * x0 + c * x1;
            }
            rotate_columns(&mut self.j, n, k, k + 1, c, s);
        }
    }
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests;
