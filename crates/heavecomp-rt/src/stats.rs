//! Running statistics for the runtime's and the HIL plant's summaries: fixed memory, nothing
//! allocated per sample, however long the run.

/// A running mean and standard deviation (Welford's update).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunningStd {
    n: u64,
    mean: f64,
    m2: f64,
}

impl RunningStd {
    /// Adds a sample.
    pub fn push(&mut self, x: f64) {
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }

    /// The sample standard deviation; NaN with fewer than two samples.
    pub fn std(&self) -> f64 {
        if self.n > 1 {
            (self.m2 / (self.n - 1) as f64).sqrt()
        } else {
            f64::NAN
        }
    }

    /// Samples taken.
    pub fn count(&self) -> u64 {
        self.n
    }
}

/// Percentiles of a duration measured every period [µs]: an HDR histogram (3 significant
/// digits, 1 ns to an hour), sized once, so an hour or a day at 1 kHz costs no more memory than
/// a second.
#[derive(Debug, Clone)]
pub struct Percentiles {
    hist: hdrhistogram::Histogram<u64>,
}

impl Default for Percentiles {
    fn default() -> Self {
        Self {
            // the bounds and precision are constants that hdrhistogram accepts
            hist: hdrhistogram::Histogram::new_with_bounds(1, 3_600_000_000_000, 3)
                .unwrap_or_else(|_| unreachable!("valid histogram bounds")),
        }
    }
}

impl Percentiles {
    /// Adds a duration [µs] (clamped into 1 ns … 1 h).
    pub fn push(&mut self, us: f64) {
        let ns = (us * 1e3).clamp(1.0, 3.6e12) as u64;
        self.hist.saturating_record(ns);
    }

    /// p50, p99 and the maximum [µs]; NaN before any sample.
    pub fn p50_p99_max(&self) -> [f64; 3] {
        if self.hist.is_empty() {
            return [f64::NAN; 3];
        }
        let us = |ns: u64| ns as f64 / 1e3;
        [
            us(self.hist.value_at_quantile(0.5)),
            us(self.hist.value_at_quantile(0.99)),
            us(self.hist.max()),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_to_three_digits() {
        let mut p = Percentiles::default();
        assert!(p.p50_p99_max()[0].is_nan());
        for i in 1..=1000 {
            p.push(i as f64); // 1 … 1000 µs
        }
        let [p50, p99, max] = p.p50_p99_max();
        assert!((p50 - 500.0).abs() <= 0.5, "{p50}");
        assert!((p99 - 990.0).abs() <= 1.0, "{p99}");
        assert!((max - 1000.0).abs() <= 1.0, "{max}");
    }
}
