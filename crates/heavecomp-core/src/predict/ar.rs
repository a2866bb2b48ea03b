//! Autoregressive heave prediction, least squares on a sliding window (after Fusco & Ringwood,
//! "A study of the prediction requirements in real-time control of wave energy converters", 2010).
//!
//! The model runs at the decimated rate (every D-th sample, 4 Hz by default) with lags of D input
//! samples:
//!
//! ```text
//! y(t) = c + Σ_{i=1..p} aᵢ y(t − i D) + e(t)
//! ```
//!
//! with (c, a) the least-squares fit over the last W decimated samples, (XᵀX + λ s̄ I) θ = Xᵀy with
//! s̄ the mean of XᵀX's lag diagonal (the regressors' mean square, so λ is relative to the signal's
//! power, whatever its units), rebuilt every `refit_s` in O(W p + p²) by the shift structure of the
//! covariance method ([`ArPredictor::normal_equations`]) and solved by Cholesky. By default λ is
//! chosen at each fit: the smallest of 0, 10⁻¹², 10⁻¹⁰, … 10⁻⁴ whose factorisation succeeds, so the
//! fit is plain least squares wherever that is numerically possible (a fixed λ = 10⁻⁶ of the mean
//! diagonal cost 7–11 % at 0.25 s on the smooth Seapath record, and more on smoother ones).
//!
//! With [`OrderSelection::Aic`], `order` is the largest order and each refit picks the order k
//! minimising Akaike's criterion AIC(k) = m ln(RSS_k / m) + 2 (k + 1) over the m rows. The fits of
//! every order are nested in the one Cholesky factor L of XᵀX (regressors ordered 1, lag 1, lag 2, …):
//! with z = L⁻¹ Xᵀy, RSS_k = yᵀy − Σ_{i ≤ k} zᵢ², and θ_k solves the leading (k+1)×(k+1) block of
//! Lᵀ θ = z. Selection therefore costs O(p) on top of the fit. Prediction anchors the recursion at the
//! newest input sample (lags t, t − D, t − 2D, … of the raw history), iterates it forward in steps
//! of D samples and interpolates between those points with a Catmull–Rom cubic. Across a missing
//! sample the recursion coasts on its own one-step predictions (anchored on the last complete
//! block), or resets, as configured.

use super::ring::Ring;
use super::{GapPolicy, PredictStatus, Predictor};
use crate::error::{positive, ConfigError};
use alloc::vec;
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// The ridge factors tried, in order, when [`ArConfig::ridge`] is `None`.
const AUTO_RIDGE: [f64; 6] = [0.0, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4];

/// How the model order is chosen at each refit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OrderSelection {
    /// Always `order` (capped at a third of the fitted rows).
    #[default]
    Fixed,
    /// The order in [2, `order`] with the least AIC (Akaike 1974) on the fitted window.
    Aic,
}

/// AR predictor configuration (defaults after numbers.md's reference AR: ~20 s of memory at 4 Hz,
/// refitted every 60 s on the last 600 s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ArConfig {
    /// Input sample rate [Hz], > 0. Default 20.
    pub rate_hz: f64,
    /// Decimation factor D (the model's step in input samples), in [1, 1000]. Default 5 (→ 4 Hz).
    pub decimation: usize,
    /// Model order p (the largest order with [`OrderSelection::Aic`]), in [2, 200]. Default 80
    /// (20 s at 4 Hz).
    pub order: usize,
    /// Fixed order, or chosen by AIC at each refit. Default fixed.
    pub order_selection: OrderSelection,
    /// Fitting window [s], > 0. Default 600.
    pub fit_window_s: f64,
    /// Refit interval [s], > 0. Default 60.
    pub refit_s: f64,
    /// Ridge factor λ (relative to the regressors' mean square), ≥ 0; `None` (default): the
    /// smallest that factorises (module doc).
    pub ridge: Option<f64>,
    /// Missing-sample handling. Default: coast up to 2 s.
    pub gap: GapPolicy,
    /// Longest horizon `predict` fills [s]. Default 10.
    pub max_horizon_s: f64,
}

impl Default for ArConfig {
    fn default() -> Self {
        Self {
            rate_hz: 20.0,
            decimation: 5,
            order: 80,
            order_selection: OrderSelection::Fixed,
            fit_window_s: 600.0,
            refit_s: 60.0,
            ridge: None,
            gap: GapPolicy::Coast { max_s: 2.0 },
            max_horizon_s: 10.0,
        }
    }
}

impl ArConfig {
    /// The same model at input rate `rate_hz`: the decimation is rescaled so that the model's own
    /// rate (rate_hz / D, 4 Hz by default) and so its memory in seconds stay as they were — the
    /// named methods are defined at 20 Hz and a 200 Hz controller previews with the same 4 Hz model.
    pub fn with_rate(mut self, rate_hz: f64) -> Self {
        let scaled = libm::round(self.decimation as f64 * rate_hz / self.rate_hz);
        self.decimation = if scaled.is_finite() && scaled >= 1.0 {
            scaled as usize
        } else {
            1
        };
        self.rate_hz = rate_hz;
        self
    }

    /// The `ar-aic` method: order chosen by AIC up to 160 (40 s at 4 Hz) on the last 900 s. Longer
    /// memory pays on long-period seas (the CDIP swell, Tp ≈ 19.5 s) and AIC keeps the order down
    /// where the extra lags only fit noise; see docs/prediction.md for the measured choice.
    pub fn aic() -> Self {
        Self {
            order: 160,
            order_selection: OrderSelection::Aic,
            fit_window_s: 900.0,
            ..Self::default()
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        positive("predict.rate_hz", self.rate_hz)?;
        if !(1..=1000).contains(&self.decimation) {
            return Err(ConfigError::OutOfRange {
                field: "predict.decimation",
                value: self.decimation as f64,
                bound: "in [1, 1000]",
            });
        }
        if !(2..=200).contains(&self.order) {
            return Err(ConfigError::OutOfRange {
                field: "predict.order",
                value: self.order as f64,
                bound: "in [2, 200]",
            });
        }
        positive("predict.fit_window_s", self.fit_window_s)?;
        positive("predict.refit_s", self.refit_s)?;
        positive("predict.max_horizon_s", self.max_horizon_s)?;
        if let Some(r) = self.ridge {
            crate::error::non_negative("predict.ridge", r)?;
        }
        let rows = self.fit_window_s * self.rate_hz / self.decimation as f64;
        if rows < 3.0 * (self.order + 1) as f64 {
            return Err(ConfigError::OutOfRange {
                field: "predict.fit_window_s",
                value: self.fit_window_s,
                bound: "long enough for 3 × (order + 1) decimated samples",
            });
        }
        self.gap.validate()
    }
}

/// Catmull–Rom weights for y(m−1), y(m), y(m+1), y(m+2) at fraction x ∈ [0, 1) past m.
fn catmull_rom(x: f64) -> [f64; 4] {
    let (x2, x3) = (x * x, x * x * x);
    [
        0.5 * (-x3 + 2.0 * x2 - x),
        0.5 * (3.0 * x3 - 5.0 * x2 + 2.0),
        0.5 * (-3.0 * x3 + 4.0 * x2 + x),
        0.5 * (x3 - x2),
    ]
}

/// Σ aᵢ bᵢ with four partial sums (lets the compiler vectorise the reduction).
#[inline]
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let (mut s0, mut s1, mut s2, mut s3) = (0.0, 0.0, 0.0, 0.0);
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        s0 += x[0] * y[0];
        s1 += x[1] * y[1];
        s2 += x[2] * y[2];
        s3 += x[3] * y[3];
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (s0 + s1) + (s2 + s3) + tail
}

/// The AR predictor.
#[derive(Debug, Clone)]
pub struct ArPredictor {
    cfg: ArConfig,
    dt: f64,
    q: usize,       // p + 1 (intercept)
    window: usize,  // W rows
    dec: Ring,      // decimated values, NaN for gaps (fit data)
    state: Ring,    // last p decimated values with gaps filled (prediction state)
    raw: Ring,      // the last p·D + 1 input samples (anchoring), NaN for gaps
    raw_nan: usize, // NaN samples in `raw`
    block_n: usize,
    xtx: Vec<f64>,
    xty: Vec<f64>,
    yty: f64,
    chol: Vec<f64>,
    z: Vec<f64>, // L⁻¹ Xᵀy
    theta: Vec<f64>,
    order_used: usize,
    /// a_p … a_1 (reversed, for a contiguous dot product with the newest-last history)
    a_rev: Vec<f64>,
    fitted: bool,
    since_fit: usize, // decimated samples
    coasting: usize,  // raw samples
    work: Vec<f64>,
    xs: Vec<f64>,
    cr_weights: Vec<f64>,
    phi: Vec<f64>,
    horizon_max: usize,
}

impl ArPredictor {
    /// Validates `cfg` and allocates every buffer.
    pub fn new(cfg: ArConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        let p = cfg.order;
        let q = p + 1;
        let window = libm::round(cfg.fit_window_s * cfg.rate_hz / cfg.decimation as f64) as usize;
        let horizon_max = libm::ceil(cfg.max_horizon_s * cfg.rate_hz) as usize;
        let steps_max = horizon_max / cfg.decimation + 3;
        Ok(Self {
            cfg,
            dt: 1.0 / cfg.rate_hz,
            q,
            window,
            dec: Ring::new(window + p + 1),
            state: Ring::new(p),
            raw: Ring::new(p * cfg.decimation + 1),
            raw_nan: 0,
            block_n: 0,
            xtx: vec![0.0; q * q],
            xty: vec![0.0; q],
            yty: 0.0,
            chol: vec![0.0; q * q],
            z: vec![0.0; q],
            theta: vec![0.0; q],
            order_used: p,
            a_rev: vec![0.0; p],
            fitted: false,
            since_fit: 0,
            coasting: 0,
            work: vec![0.0; p + steps_max + 2],
            xs: vec![0.0; window + p + 1],
            cr_weights: (0..cfg.decimation)
                .flat_map(|r| catmull_rom(r as f64 / cfg.decimation as f64))
                .collect(),
            phi: vec![0.0; q],
            horizon_max,
        })
    }

    /// The fitted (intercept, a₁ … a_p), if fitted (zero beyond the order in use).
    pub fn coefficients(&self) -> Option<&[f64]> {
        self.fitted.then_some(&self.theta[..])
    }

    /// The order of the fitted model (chosen by AIC with [`OrderSelection::Aic`]), if fitted.
    pub fn order_used(&self) -> Option<usize> {
        self.fitted.then_some(self.order_used)
    }

    /// Loads the regressor row whose target is `dec.back(age)` into `phi`; `None` if any is NaN.
    fn load_row(&mut self, age: usize) -> Option<f64> {
        let y = self.dec.back(age);
        if !y.is_finite() {
            return None;
        }
        self.phi[0] = 1.0;
        for i in 1..self.q {
            let v = self.dec.back(age + i);
            if !v.is_finite() {
                return None;
            }
            self.phi[i] = v;
        }
        Some(y)
    }

    /// Builds the normal equations over the last `w` targets (upper triangle of XᵀX, Xᵀy, yᵀy);
    /// returns the number of rows.
    ///
    /// With x(m) the decimated sample m steps back, the regressor of the target at age a is
    /// [1, x(a+1) … x(a+p)], so S(j, k) = Σ_{a<w} x(a+j) x(a+k) obeys the shift recurrence
    /// S(j+1, k+1) = S(j, k) − x(j) x(k) + x(w+j) x(w+k): only S(0, k) costs O(w p), the rest
    /// O(p²) (the covariance method's Toeplitz-plus-corrections structure). A window with gaps is
    /// accumulated row by row instead ([`Self::normal_equations_by_rows`]).
    fn normal_equations(&mut self, w: usize) -> usize {
        let (q, p) = (self.q, self.q - 1);
        if !self.dec.recent(w + p).all(f64::is_finite) {
            return self.normal_equations_by_rows(w);
        }
        self.xtx.fill(0.0);
        // x(m) = xs[m]: the window copied out of the ring once, newest first
        let n = w + p;
        for (m, v) in self.xs[..n].iter_mut().enumerate() {
            *v = self.dec.back(m);
        }
        let xs = &self.xs[..n];
        // S(0, k) (= Xᵀy and yᵀy) are the only O(w) sums; the column sums T(j) = Σ_a x(a + j) and
        // the first regressor row S(1, k) follow from them by the same shift recurrence
        self.xtx[0] = w as f64;
        self.xty[0] = xs[..w].iter().sum();
        self.yty = dot4(&xs[..w], &xs[..w]);
        let mut col_sum = self.xty[0];
        for j in 1..=p {
            self.xty[j] = dot4(&xs[..w], &xs[j..j + w]);
            col_sum += xs[w + j - 1] - xs[j - 1];
            self.xtx[j] = col_sum;
        }
        for k in 1..=p {
            let s0 = if k == 1 { self.yty } else { self.xty[k - 1] };
            self.xtx[q + k] = s0 - xs[0] * xs[k - 1] + xs[w] * xs[w + k - 1];
        }
        for j in 1..p {
            for k in j..p {
                let v = self.xtx[j * q + k] - xs[j] * xs[k] + xs[w + j] * xs[w + k];
                self.xtx[(j + 1) * q + k + 1] = v;
            }
        }
        w
    }

    /// Ridge-regularised least squares by Cholesky, with the order fixed or chosen by AIC (module
    /// doc); keeps the previous model if the factorisation fails or the rows are too few.
    fn fit(&mut self) {
        let q = self.q;
        self.since_fit = 0;
        let w = self.dec.len().saturating_sub(q - 1).min(self.window);
        let rows = self.normal_equations(w);
        // parameters the rows support: three rows per parameter
        let q_max = match self.cfg.order_selection {
            OrderSelection::Fixed if rows < 3 * q => return,
            OrderSelection::Fixed => q,
            OrderSelection::Aic => (rows / 3).min(q),
        };
        if q_max < 3 {
            return;
        }
        // the regressors' mean square: the lag diagonal of XᵀX (not the intercept's row count)
        let power: f64 = (1..q).map(|i| self.xtx[i * q + i]).sum::<f64>() / (q - 1) as f64;
        let factorised = match self.cfg.ridge {
            Some(r) => self.factorise(q_max, r * power),
            None => AUTO_RIDGE.iter().any(|&r| self.factorise(q_max, r * power)),
        };
        if !factorised {
            return;
        }
        for i in 0..q_max {
            let s = self.xty[i] - dot4(&self.chol[i * q..i * q + i], &self.z[..i]);
            self.z[i] = s / self.chol[i * q + i];
        }
        let k = match self.cfg.order_selection {
            OrderSelection::Fixed => q_max,
            OrderSelection::Aic => self.aic_parameters(rows, q_max),
        };
        for i in (0..k).rev() {
            let s = self.z[i]
                - (i + 1..k)
                    .map(|j| self.chol[j * q + i] * self.theta[j])
                    .sum::<f64>();
            self.theta[i] = s / self.chol[i * q + i];
        }
        self.theta[k..].fill(0.0);
        for (r, a) in self.a_rev.iter_mut().zip(self.theta[1..].iter().rev()) {
            *r = *a;
        }
        self.order_used = k - 1;
        self.fitted = true;
    }

    /// Cholesky factor of the leading `q_max` block of XᵀX + (λ + 10⁻¹²) I into `chol`; false if a
    /// pivot is not positive (the matrix is not numerically positive definite).
    fn factorise(&mut self, q_max: usize, lam: f64) -> bool {
        let q = self.q;
        let lam = lam + 1e-12;
        for i in 0..q_max {
            for k in 0..=i {
                // XᵀX is kept in its upper triangle: element (i, k), k ≤ i, is stored at (k, i)
                let ridge = if i == k { lam } else { 0.0 };
                let s = self.xtx[k * q + i] + ridge
                    - dot4(&self.chol[i * q..i * q + k], &self.chol[k * q..k * q + k]);
                if i == k {
                    if s.is_nan() || s <= 0.0 {
                        return false;
                    }
                    self.chol[i * q + i] = libm::sqrt(s);
                } else {
                    self.chol[i * q + k] = s / self.chol[k * q + k];
                }
            }
        }
        true
    }

    /// The number of parameters (order + 1, at least 3) with the least AIC(k) = m ln(RSS_k/m) + 2k
    /// over the first `q_max`, from RSS_k = yᵀy − Σ_{i<k} zᵢ².
    fn aic_parameters(&self, rows: usize, q_max: usize) -> usize {
        let m = rows as f64;
        let floor = self.yty * 1e-300 + f64::MIN_POSITIVE; // an exact fit
        let (mut rss, mut best, mut best_k) = (self.yty, f64::INFINITY, q_max);
        for (i, zi) in self.z[..q_max].iter().enumerate() {
            rss -= zi * zi;
            let k = i + 1;
            let aic = m * libm::log(rss.max(floor) / m) + 2.0 * k as f64;
            if k >= 3 && aic < best {
                (best, best_k) = (aic, k);
            }
        }
        best_k
    }

    /// The normal equations accumulated row by row, skipping rows that touch a gap.
    fn normal_equations_by_rows(&mut self, w: usize) -> usize {
        let q = self.q;
        self.xtx.fill(0.0);
        self.xty.fill(0.0);
        self.yty = 0.0;
        let mut rows = 0;
        for age in 0..w {
            if let Some(y) = self.load_row(age) {
                self.yty += y * y;
                for i in 0..q {
                    let pi = self.phi[i];
                    self.xty[i] += pi * y;
                    for j in i..q {
                        self.xtx[i * q + j] += pi * self.phi[j];
                    }
                }
                rows += 1;
            }
        }
        rows
    }

    /// One-step prediction from the filled state.
    fn one_step(&self) -> f64 {
        self.theta[0]
            + (1..=self.order_used)
                .map(|i| self.theta[i] * self.state.back(i - 1))
                .sum::<f64>()
    }

    /// Decimated samples before the first fit: 3 rows per parameter of the full model, or with AIC
    /// of a model of order min(p, 40).
    fn first_fit_samples(&self) -> usize {
        let q = self.q;
        match self.cfg.order_selection {
            OrderSelection::Fixed => 4 * q,
            OrderSelection::Aic => (q - 1) + 3 * q.min(41),
        }
    }

    fn push_decimated(&mut self, v: f64) {
        self.dec.push(v);
        // prediction state: gaps filled by the model
        let filled = if v.is_finite() {
            v
        } else if self.fitted && self.state.len() == self.state.capacity() {
            self.one_step()
        } else {
            f64::NAN
        };
        self.state.push(filled);
        self.since_fit += 1;
        let refit_every =
            (self.cfg.refit_s * self.cfg.rate_hz / self.cfg.decimation as f64).max(1.0) as usize;
        let enough = self.dec.len() >= self.first_fit_samples();
        if (!self.fitted && enough && self.since_fit >= self.q)
            || (self.fitted && self.since_fit >= refit_every)
        {
            self.fit();
        }
    }
}

impl Predictor for ArPredictor {
    fn update(&mut self, h_m: f64) -> PredictStatus {
        let mut status = PredictStatus::Ready;
        if !h_m.is_finite() {
            match self.cfg.gap {
                GapPolicy::Coast { max_s }
                    if self.fitted && (self.coasting as f64 + 1.0) * self.dt <= max_s =>
                {
                    self.coasting += 1;
                    status = PredictStatus::Coasting;
                }
                _ => {
                    self.reset();
                    return PredictStatus::Reset;
                }
            }
        } else {
            self.coasting = 0;
        }
        if self.raw.push(h_m).is_some_and(f64::is_nan) {
            self.raw_nan -= 1;
        }
        if h_m.is_nan() {
            self.raw_nan += 1;
        }
        self.block_n += 1;
        if self.block_n == self.cfg.decimation {
            self.block_n = 0;
            self.push_decimated(h_m);
        }
        if !self.fitted || self.state.len() < self.state.capacity() || self.state.back(0).is_nan() {
            return if status == PredictStatus::Coasting {
                status
            } else {
                PredictStatus::WarmingUp
            };
        }
        status
    }

    fn predict(&mut self, out: &mut [f64]) -> bool {
        let p = self.cfg.order;
        let d = self.cfg.decimation;
        if !self.fitted || self.state.len() < p || self.state.back(0).is_nan() {
            return false;
        }
        let len = out.len().min(self.horizon_max);
        // anchor: the newest input sample when the raw history is complete, else the newest
        // (gap-filled) decimated sample, `block_n` input samples back
        let anchored = self.raw.len() == self.raw.capacity() && self.raw_nan == 0;
        let lead0 = if anchored {
            0.0
        } else {
            self.block_n as f64 / d as f64
        };
        let steps =
            (libm::ceil(lead0 + len as f64 / d as f64) as usize + 2).min(self.work.len() - p);
        // work[p − 1] is the anchor, work[p − 1 − i] the sample i steps (i·D inputs) earlier
        for i in 0..p {
            self.work[p - 1 - i] = if anchored {
                self.raw.back(i * d)
            } else {
                self.state.back(i)
            };
        }
        let (k, a) = (self.order_used, &self.a_rev[p - self.order_used..]);
        for s in 0..steps {
            let base = p + s;
            self.work[base] = self.theta[0] + dot4(a, &self.work[base - k..base]);
        }
        if anchored {
            // targets k + 1 samples ahead sit at phase r = (k + 1) mod D between forecast points
            // m = (k + 1) div D and m + 1: Catmull–Rom weights per phase, precomputed
            for (k, o) in out[..len].iter_mut().enumerate() {
                let (m, r) = ((k + 1) / d, (k + 1) % d);
                let w = &self.cr_weights[4 * r..4 * r + 4];
                let y = &self.work[p - 2 + m..p + 2 + m];
                *o = w[0] * y[0] + w[1] * y[1] + w[2] * y[2] + w[3] * y[3];
            }
        } else {
            for (k, o) in out[..len].iter_mut().enumerate() {
                let tau = lead0 + (k + 1) as f64 / d as f64;
                let m = tau as usize; // tau ≥ 0: truncation is the floor
                let w = catmull_rom(tau - m as f64);
                let y = &self.work[p - 2 + m..p + 2 + m];
                *o = w[0] * y[0] + w[1] * y[1] + w[2] * y[2] + w[3] * y[3];
            }
        }
        true
    }

    fn reset(&mut self) {
        self.dec.clear();
        self.state.clear();
        self.raw.clear();
        self.raw_nan = 0;
        self.block_n = 0;
        self.xtx.fill(0.0);
        self.xty.fill(0.0);
        self.fitted = false;
        self.since_fit = 0;
        self.coasting = 0;
    }

    fn dt_s(&self) -> f64 {
        self.dt
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forecasts_follow_the_recursion_from_the_newest_sample() {
        let cfg = ArConfig {
            order: 30,
            order_selection: OrderSelection::Aic,
            fit_window_s: 60.0,
            ..ArConfig::default()
        };
        let mut p = ArPredictor::new(cfg).unwrap();
        let f = |k: usize| {
            let t = k as f64 * 0.05;
            libm::sin(0.7 * t) + 0.3 * libm::cos(2.3 * t + 0.4) + 0.02 * ((k * 7919) % 13) as f64
        };
        let n = 3000;
        let y: Vec<f64> = (0..n).map(f).collect();
        for &v in &y {
            p.update(v);
        }
        let mut out = vec![0.0; 200];
        assert!(p.predict(&mut out));
        let (theta, k, d) = (p.coefficients().unwrap(), p.order_used().unwrap(), 5);
        // v[..k]: y(t − (k − 1 − i) D), oldest first; then the forecasts
        let mut v: Vec<f64> = (0..k).map(|i| y[n - 1 - (k - 1 - i) * d]).collect();
        for j in 0..40 {
            let next = theta[0] + (1..=k).map(|l| theta[l] * v[k + j - l]).sum::<f64>();
            v.push(next);
            // targets (j + 1) D samples ahead sit exactly on forecast point j
            let got = out[(j + 1) * d - 1];
            assert!(
                (got - next).abs() < 1e-9 * (1.0 + next.abs()),
                "step {j}: {got} vs {next}"
            );
        }
    }

    #[test]
    fn shift_recurrence_equals_row_by_row_accumulation() {
        let mut p = ArPredictor::new(ArConfig {
            order: 12,
            fit_window_s: 10.0,
            ..ArConfig::default()
        })
        .unwrap();
        for k in 0..400 {
            let t = k as f64 * 0.05;
            p.update(libm::sin(0.7 * t) + 0.3 * libm::cos(2.3 * t) + 0.01 * (k % 7) as f64);
        }
        let w = 30;
        assert_eq!(p.normal_equations(w), w);
        let fast = (p.xtx.clone(), p.xty.clone(), p.yty);
        assert_eq!(p.normal_equations_by_rows(w), w);
        let q = p.q;
        for i in 0..q {
            for j in i..q {
                let (a, b) = (fast.0[i * q + j], p.xtx[i * q + j]);
                assert!(
                    (a - b).abs() < 1e-9 * (1.0 + b.abs()),
                    "XᵀX[{i},{j}] {a} vs {b}"
                );
            }
            assert!((fast.1[i] - p.xty[i]).abs() < 1e-9 * (1.0 + p.xty[i].abs()));
        }
        assert!((fast.2 - p.yty).abs() < 1e-9 * p.yty);
    }
}
