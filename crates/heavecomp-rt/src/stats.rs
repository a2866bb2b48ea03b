//! Running statistics for the runtime's and the HIL plant's summaries (allocation-free).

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
