//! Exact dense convex QP: the Goldfarb–Idnani dual active-set method.
//!
//! Solves
//!
//! ```text
//! minimise ½ xᵀ H x + fᵀ x    subject to   loᵢ ≤ aᵢᵀ x ≤ hiᵢ,  i = 1…m
//! ```
//!
//! for a fixed positive-definite `H` and a fixed constraint matrix `A` (rows aᵢᵀ), with `f`, `lo` and
//! `hi` changing from solve to solve — exactly the shape of the condensed MPC problem, whose Hessian and
//! constraint normals depend only on the configuration. Everything that depends on `H` alone (the
//! Cholesky factor L and J₀ = L⁻ᵀ) is computed once in [`DenseQp::new`]; [`DenseQp::solve`] works in
//! buffers allocated there and never allocates. An infinite bound disables that side.
//!
//! Method (D. Goldfarb and A. Idnani, "A numerically stable dual method for solving strictly convex
//! quadratic programs", Math. Programming 27, 1983): start at the unconstrained minimum
//! x = −H⁻¹f; repeatedly add the most violated constraint side, taking primal/dual steps and dropping
//! constraints whose multiplier would turn negative; maintain J = L⁻ᵀQ and the triangular R of the
//! QR factorisation of L⁻¹N (N the active normals) with Givens rotations. It terminates in a finite
//! number of steps with the exact optimum (up to rounding), which is what the MPC needs: a first-order
//! solver at default tolerance (OSQP) returns inputs off by 0.1–0.3 V on these problems
//! (`shared/reference/numbers.md`).
//!
//! **Warm start.** J and R depend only on H and on which constraints are active, not on f or the
//! bounds, so the factorisation left by one solve is the factorisation of the next solve's start if
//! it begins from the same active set. [`DenseQp::solve`] therefore starts from the previous active
//! set when that is dual feasible: it computes the minimiser on that set's equality constraints,
//! x = J₁ R⁻ᵀ b_A − J₂ J₂ᵀ f, with multipliers λ = R⁻¹ (R⁻ᵀ b_A + J₁ᵀ f), drops sides whose λ < 0 until
//! all are ≥ 0 (the empty set is always dual feasible), and continues with the ordinary iteration.
//! That is still the exact method (any dual-feasible start is valid); between consecutive MPC steps
//! the active set rarely changes, so most solves need one scan. Every 64 warm solves the
//! factorisation is rebuilt from J₀ to stop rounding drift.
//!
//! Each two-sided row is one linear form with two "sides" (aᵢᵀx ≥ loᵢ with normal +aᵢ, and
//! −aᵢᵀx ≥ −hiᵢ with normal −aᵢ): the scan for the most violated side evaluates aᵢᵀx once per row,
//! and rows are stored sparse (MPC input and rate rows have one or two non-zeros).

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
    /// Constraint rows, compressed (CSR): row i has entries `c_val[c_ptr[i]..c_ptr[i+1]]` in
    /// columns `c_idx[..]`.
    c_ptr: Vec<usize>,
    c_idx: Vec<usize>,
    c_val: Vec<f64>,
    /// ‖cᵢ‖₁, for the scale of the feasibility tolerance.
    c_l1: Vec<f64>,
    max_iter: usize,
    // --- workspace (sized in `new`) ---
    j: Vec<f64>,
    r: Vec<f64>,
    d: Vec<f64>,
    z: Vec<f64>,
    rdir: Vec<f64>,
    u: Vec<f64>,
    /// Active sides: side v = 2i (lower bound of row i) or 2i + 1 (upper bound).
    act: Vec<usize>,
    /// Number of active sides (J and R hold their factorisation between solves).
    q: usize,
    /// Warm solves since the factorisation was last rebuilt from J₀.
    warm_solves: usize,
    /// Per side: FREE, ACTIVE or IGNORED (found, within round-off, satisfied but linearly
    /// dependent on the active set at a degenerate vertex; not chased again in this solve).
    side_state: Vec<u8>,
}

const FREE: u8 = 0;
const ACTIVE: u8 = 1;
const IGNORED: u8 = 2;

/// ±1: the sign of side `v`'s normal relative to its row.
#[inline]
fn side_sign(v: usize) -> f64 {
    if v & 1 == 0 {
        1.0
    } else {
        -1.0
    }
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
    /// constraint rows `c` (m×n, row-major). Allocates all workspace.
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
                    if s.is_nan() || s <= 0.0 || !s.is_finite() {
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
        let (mut c_ptr, mut c_idx, mut c_val, mut c_l1) =
            (vec![0], Vec::new(), Vec::new(), Vec::with_capacity(m));
        for i in 0..m {
            let row = &c[i * n..(i + 1) * n];
            for (j, &v) in row.iter().enumerate() {
                if v != 0.0 {
                    c_idx.push(j);
                    c_val.push(v);
                }
            }
            c_ptr.push(c_idx.len());
            c_l1.push(row.iter().map(|v| libm::fabs(*v)).sum());
        }
        Ok(Self {
            n,
            m,
            j0: j0.clone(),
            c_ptr,
            c_idx,
            c_val,
            c_l1,
            max_iter,
            j: j0,
            r: vec![0.0; n * n],
            d: vec![0.0; n],
            z: vec![0.0; n],
            rdir: vec![0.0; n],
            u: vec![0.0; n],
            act: vec![0; n],
            q: 0,
            warm_solves: 0,
            side_state: vec![FREE; 2 * m],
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

    /// aᵢᵀ v for row `i` of the constraint matrix.
    #[inline(always)]
    pub fn row_dot(&self, i: usize, v: &[f64]) -> f64 {
        let (a, b) = (self.c_ptr[i], self.c_ptr[i + 1]);
        self.c_idx[a..b]
            .iter()
            .zip(&self.c_val[a..b])
            .map(|(&j, &c)| c * v[j])
            .sum()
    }

    /// Writes the unconstrained minimiser −H⁻¹f into `x` (= −J₀ J₀ᵀ f; J₀ is upper triangular).
    pub fn unconstrained(&mut self, f: &[f64], x: &mut [f64]) {
        let n = self.n;
        x.fill(0.0);
        for (k, jk) in self.j0.chunks_exact(n).enumerate() {
            let dk = dot(&jk[..=k], &f[..=k]);
            for (xi, jik) in x[..=k].iter_mut().zip(&jk[..=k]) {
                *xi -= jik * dk;
            }
        }
    }

    /// Solves the QP for linear term `f` (length n) and row bounds `lo`, `hi` (length m each; an
    /// infinite bound disables that side), writing the minimiser into `x` (length n). Never
    /// allocates. On `Infeasible` or `IterationLimit`, `x` holds the last iterate (not feasible).
    pub fn solve(&mut self, f: &[f64], lo: &[f64], hi: &[f64], x: &mut [f64]) -> QpStatus {
        let n = self.n;
        debug_assert!(f.len() == n && lo.len() == self.m && hi.len() == self.m && x.len() == n);
        let mut q = self.warm_start(f, lo, hi, x);
        let mut iterations = 0usize;
        // bound of side v in the "normalᵀx ≥ b" convention
        let side_bound = |v: usize| if v & 1 == 0 { lo[v >> 1] } else { -hi[v >> 1] };

        loop {
            // Step 1: the most violated free side (tolerance scaled to the row and the iterate).
            let mut p = usize::MAX;
            let mut worst = 0.0;
            let x_inf = x.iter().fold(0.0f64, |a, v| a.max(libm::fabs(*v)));
            let rows = self
                .c_ptr
                .windows(2)
                .zip(self.side_state.chunks_exact(2))
                .zip(lo.iter().zip(hi))
                .zip(&self.c_l1);
            for (i, (((ptr, st), (&l, &h)), &l1)) in rows.enumerate() {
                let check_lo = st[0] == FREE && l != f64::NEG_INFINITY;
                let check_hi = st[1] == FREE && h != f64::INFINITY;
                if !(check_lo || check_hi) {
                    continue;
                }
                let ax: f64 = self.c_idx[ptr[0]..ptr[1]]
                    .iter()
                    .zip(&self.c_val[ptr[0]..ptr[1]])
                    .map(|(&j, &c)| c * x[j])
                    .sum();
                let scale = 1e-11 * (1.0 + l1 * x_inf);
                if check_lo {
                    let s = ax - l;
                    if s < worst && s < -(scale + 1e-11 * libm::fabs(l)) {
                        worst = s;
                        p = 2 * i;
                    }
                }
                if check_hi {
                    let s = h - ax;
                    if s < worst && s < -(scale + 1e-11 * libm::fabs(h)) {
                        worst = s;
                        p = 2 * i + 1;
                    }
                }
            }
            if p == usize::MAX {
                self.q = q;
                return QpStatus::Optimal {
                    active: q,
                    iterations,
                };
            }
            let mut s_p = worst;
            let mut u_plus = 0.0;
            let sigma = side_sign(p);

            // Step 2: move towards satisfying side p.
            loop {
                iterations += 1;
                if iterations > self.max_iter {
                    self.forget();
                    return QpStatus::IterationLimit;
                }
                self.load_d(p);
                // primal direction z = J₂ d₂ and its curvature zᵀn⁺ = |d₂|²
                let d2_sq: f64 = self.d[q..].iter().map(|v| v * v).sum();
                let d_sq: f64 = d2_sq + self.d[..q].iter().map(|v| v * v).sum::<f64>();
                let full_step_possible = d2_sq > 1e-14 * d_sq;
                if full_step_possible {
                    self.z.fill(0.0);
                    for (&dk, jk) in self.d[q..].iter().zip(self.j.chunks_exact(n).skip(q)) {
                        for (zi, jik) in self.z.iter_mut().zip(jk) {
                            *zi += jik * dk;
                        }
                    }
                }
                // dual direction r = R⁻¹ d₁ (column-oriented back substitution, R upper triangular q×q)
                self.rdir[..q].copy_from_slice(&self.d[..q]);
                for k in (0..q).rev() {
                    let rk = &self.r[k * n..k * n + k + 1];
                    let v = self.rdir[k] / rk[k];
                    self.rdir[k] = v;
                    for (ri, rik) in self.rdir[..k].iter_mut().zip(rk) {
                        *ri -= rik * v;
                    }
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
                let t2 = if full_step_possible {
                    -s_p / d2_sq
                } else {
                    f64::INFINITY
                };
                let t = if t1 < t2 { t1 } else { t2 };
                if t == f64::INFINITY {
                    // n⁺ depends on the active normals and no multiplier limits the dual step:
                    // infeasible — unless the violation is round-off at a degenerate vertex
                    let x_inf = x.iter().fold(0.0f64, |a, v| a.max(libm::fabs(*v)));
                    if -s_p <= 1e-8 * (1.0 + libm::fabs(side_bound(p)) + self.c_l1[p >> 1] * x_inf)
                    {
                        self.side_state[p] = IGNORED;
                        break;
                    }
                    self.forget();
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
                    // full step: side p becomes active
                    self.add_constraint(q);
                    self.act[q] = p;
                    self.u[q] = u_plus;
                    self.side_state[p] = ACTIVE;
                    q += 1;
                    break;
                }
                // partial step: drop constraint l, then continue with p
                self.drop_constraint(l, q);
                q -= 1;
                s_p = sigma * self.row_dot(p >> 1, x) - side_bound(p);
                if s_p >= 0.0 {
                    // p became satisfied while dropping (degenerate); rescan
                    break;
                }
            }
        }
    }

    /// d = Jᵀ n for the normal n = σ a_i of side `v` (sparse).
    #[inline]
    fn load_d(&mut self, v: usize) {
        let (a, b) = (self.c_ptr[v >> 1], self.c_ptr[(v >> 1) + 1]);
        let (idx, val, sigma) = (&self.c_idx[a..b], &self.c_val[a..b], side_sign(v));
        for (dk, jk) in self.d.iter_mut().zip(self.j.chunks_exact(self.n)) {
            *dk = sigma * idx.iter().zip(val).map(|(&j, &c)| c * jk[j]).sum::<f64>();
        }
    }

    /// Forgets the active set: the next solve starts cold (from the unconstrained minimum).
    pub fn forget(&mut self) {
        self.q = 0;
        self.j.copy_from_slice(&self.j0);
        self.side_state.fill(FREE);
    }

    /// Rebuilds J and R for the current active set from J₀ (removes rounding drift).
    fn refactor(&mut self) {
        self.j.copy_from_slice(&self.j0);
        for k in 0..self.q {
            self.load_d(self.act[k]);
            self.add_constraint(k);
        }
        self.warm_solves = 0;
    }

    /// Sets up the starting point of a solve from the previous active set (module docs): writes
    /// x, the multipliers `u`, and returns the number of active sides. Falls back to the
    /// unconstrained minimum (empty set) by dropping sides.
    fn warm_start(&mut self, f: &[f64], lo: &[f64], hi: &[f64], x: &mut [f64]) -> usize {
        let n = self.n;
        for st in self.side_state.iter_mut() {
            if *st == IGNORED {
                *st = FREE;
            }
        }
        // sides whose bound is now open cannot stay active
        let mut k = 0;
        while k < self.q {
            let v = self.act[k];
            let open = if v & 1 == 0 {
                lo[v >> 1] == f64::NEG_INFINITY
            } else {
                hi[v >> 1] == f64::INFINITY
            };
            if open {
                self.drop_constraint(k, self.q);
                self.q -= 1;
            } else {
                k += 1;
            }
        }
        if self.q == 0 {
            self.j.copy_from_slice(&self.j0);
            self.warm_solves = 0;
            self.unconstrained(f, x);
            return 0;
        }
        self.warm_solves += 1;
        if self.warm_solves >= 64 {
            self.refactor();
        }
        loop {
            let q = self.q;
            // g = Jᵀ f (into z), w = R⁻ᵀ b_A (forward substitution, into rdir)
            for (gk, jk) in self.z.iter_mut().zip(self.j.chunks_exact(n)) {
                *gk = dot(jk, f);
            }
            for i in 0..q {
                let v = self.act[i];
                let b = if v & 1 == 0 { lo[v >> 1] } else { -hi[v >> 1] };
                let ri = &self.r[i * n..i * n + i + 1];
                let s: f64 = ri[..i]
                    .iter()
                    .zip(&self.rdir[..i])
                    .map(|(r, w)| r * w)
                    .sum();
                self.rdir[i] = (b - s) / ri[i];
            }
            // λ = R⁻¹ (w + g₁) (back substitution, into u)
            for i in 0..q {
                self.u[i] = self.rdir[i] + self.z[i];
            }
            for k in (0..q).rev() {
                let rk = &self.r[k * n..k * n + k + 1];
                let v = self.u[k] / rk[k];
                self.u[k] = v;
                for (ui, rik) in self.u[..k].iter_mut().zip(rk) {
                    *ui -= rik * v;
                }
            }
            // the most negative multiplier, if any, leaves the set
            let (mut worst, mut l) = (0.0, usize::MAX);
            for (k, &lam) in self.u[..q].iter().enumerate() {
                if lam < worst {
                    worst = lam;
                    l = k;
                }
            }
            if l == usize::MAX {
                // x = J₁ w − J₂ g₂
                x.fill(0.0);
                for (k, jk) in self.j.chunks_exact(n).enumerate() {
                    let c = if k < q { self.rdir[k] } else { -self.z[k] };
                    for (xi, jik) in x.iter_mut().zip(jk) {
                        *xi += jik * c;
                    }
                }
                return q;
            }
            self.drop_constraint(l, q);
            self.q -= 1;
            if self.q == 0 {
                self.unconstrained(f, x);
                return 0;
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
            let h = libm::sqrt(a * a + bv * bv); // a, bv are O(1): no overflow, and hypot is 5x slower
            let (c, s) = (a / h, bv / h);
            self.d[k - 1] = h;
            self.d[k] = 0.0;
            rotate_columns(&mut self.j, n, k - 1, k, c, s);
        }
        for i in 0..=q {
            self.r[q * n + i] = self.d[i];
        }
    }

    /// Writes the signed Lagrange multiplier of every row after a successful
    /// [`solve`](Self::solve): λᵢ > 0 when the lower bound is active, λᵢ < 0 when the upper bound is,
    /// 0 when neither; at the optimum H x + f = Σ λᵢ aᵢ.
    pub fn multipliers(&self, lambda: &mut [f64]) {
        lambda.fill(0.0);
        for (k, &v) in self.act.iter().enumerate().take(self.active_count()) {
            lambda[v >> 1] += side_sign(v) * self.u[k];
        }
    }

    /// Number of constraint sides active after the last solve.
    pub fn active_count(&self) -> usize {
        self.side_state.iter().filter(|&&a| a == ACTIVE).count()
    }

    /// Removes active constraint at position `l` (of `q`): deletes column l of R and restores its
    /// triangular form with row rotations, applied to the columns of J as well.
    fn drop_constraint(&mut self, l: usize, q: usize) {
        let n = self.n;
        let removed = self.act[l];
        self.side_state[removed] = FREE;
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
            let h = libm::sqrt(a * a + bv * bv); // a, bv are O(1): no overflow, and hypot is 5x slower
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
