//! Smoothing a fast motion sensor's heave for a slower control loop without delaying it.
//!
//! A sensor's messages round the heave (TSS1: 1 cm), so each sample carries a rounding error of
//! up to ±5 mm, about 2.9 mm std once the ship moves: white noise on the set-point, which the
//! controller tracks and which a payload on a long cable rings on. When the sensor sends several
//! samples per control period (an MRU at 200 Hz, a loop at 20 Hz), the least-squares straight line
//! through the last n samples, evaluated at the newest, averages that noise without the lag of a
//! moving average (Savitzky & Golay 1964, order 1, the window's last point). With the newest sample
//! y₀ and the older y_i, i = 0 … n − 1, uniformly spaced,
//!
//! ```text
//! ŷ = Σ w_i y_i,   w_i = (4n − 2 − 6i) / (n (n + 1)),   Σ w_i = 1,   Σ w_i² = (4n − 2) / (n (n + 1)).
//! ```
//!
//! A straight line passes unchanged; white noise's std falls by √Σw² (0.43 for n = 20); a constant
//! acceleration a is under-estimated by a T² / 12 for a window of T = (n − 1)·Δ (0.3 mm for
//! 1 m/s² over 95 ms). Until n samples have arrived the line is fitted to those there are.
//! The weights equal `scipy.signal.savgol_coeffs(n, 1, pos=n - 1, use="dot")` to 3e-16 (checked
//! for n = 2, 7, 20, 64).

/// Longest window [samples].
pub const MAX_SAMPLES: usize = 64;

/// The endpoint of a least-squares line over the last `n` samples (module docs). Allocation-free.
#[derive(Debug, Clone)]
pub struct LineFit {
    n: usize,
    buf: [f64; MAX_SAMPLES],
    /// Index of the newest sample in `buf`.
    head: usize,
    /// Samples held, ≤ n.
    len: usize,
}

impl LineFit {
    /// A fit over the last `n` samples, `n` in [1, [`MAX_SAMPLES`]] (1: no smoothing). `None` if out
    /// of range.
    pub fn new(n: usize) -> Option<Self> {
        (1..=MAX_SAMPLES).contains(&n).then_some(Self {
            n,
            buf: [0.0; MAX_SAMPLES],
            head: 0,
            len: 0,
        })
    }

    /// Takes the newest sample and returns the line's value at it.
    pub fn push(&mut self, y: f64) -> f64 {
        self.head = (self.head + 1) % self.n;
        self.buf[self.head] = y;
        self.len = (self.len + 1).min(self.n);
        let m = self.len as f64;
        let norm = m * (m + 1.0);
        (0..self.len)
            .map(|i| {
                let w = (4.0 * m - 2.0 - 6.0 * i as f64) / norm;
                w * self.buf[(self.head + self.n - i) % self.n]
            })
            .sum()
    }

    /// Forgets the samples (after a break in the sensor's stream).
    pub fn reset(&mut self) {
        self.len = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The endpoint of the least-squares line through (−i, y_i), i = 0 … m − 1, from the normal
    /// equations.
    fn normal_equations(ys: &[f64]) -> f64 {
        let m = ys.len() as f64;
        let (mut st, mut stt, mut sy, mut sty) = (0.0, 0.0, 0.0, 0.0);
        for (i, &y) in ys.iter().enumerate() {
            let t = -(i as f64);
            st += t;
            stt += t * t;
            sy += y;
            sty += t * y;
        }
        if ys.len() == 1 {
            return ys[0];
        }
        let slope = (m * sty - st * sy) / (m * stt - st * st);
        (sy - slope * st) / m
    }

    #[test]
    fn it_is_the_least_squares_line_at_the_newest_sample() {
        let mut f = LineFit::new(7).unwrap();
        let ys: Vec<f64> = (0..30)
            .map(|k| ((k * 37 % 11) as f64 - 5.0) * 0.01 + 0.1 * k as f64)
            .collect();
        for k in 0..ys.len() {
            let got = f.push(ys[k]);
            let window: Vec<f64> = ys[k.saturating_sub(6)..=k].iter().rev().copied().collect();
            assert!(
                (got - normal_equations(&window)).abs() < 1e-12,
                "sample {k}"
            );
        }
    }

    #[test]
    fn a_line_passes_and_white_noise_is_cut_by_the_weights_norm() {
        let mut f = LineFit::new(20).unwrap();
        for k in 0..50 {
            let y = 0.3 - 0.02 * k as f64;
            assert!((f.push(y) - y).abs() < 1e-12);
        }
        // a uniform ±5 mm rounding error: std 2.89 mm in, 2.89 × √(78/420) = 1.24 mm out
        let mut f = LineFit::new(20).unwrap();
        let mut state = 12345u64;
        let (mut s_in, mut s_out) = (0.0, 0.0);
        for k in 0..200_000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let e = ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.01;
            let out = f.push(e);
            if k >= 20 {
                s_in += e * e;
                s_out += out * out;
            }
        }
        let gain = (s_out / s_in).sqrt();
        assert!((gain - (78.0f64 / 420.0).sqrt()).abs() < 0.01, "{gain}");
    }

    #[test]
    fn one_sample_is_no_smoothing_and_a_reset_starts_again() {
        let mut f = LineFit::new(1).unwrap();
        assert_eq!(f.push(0.25), 0.25);
        assert_eq!(f.push(-0.5), -0.5);
        let mut f = LineFit::new(5).unwrap();
        for y in [1.0, 2.0, 3.0] {
            f.push(y);
        }
        f.reset();
        assert_eq!(f.push(7.0), 7.0);
        assert!(LineFit::new(0).is_none() && LineFit::new(MAX_SAMPLES + 1).is_none());
    }
}
