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
    fn counts_are_named_and_overflow_into_other() {
        let mut c = Counts::default();
        c.count(("motion", "field"));
        c.count(("run", ""));
        c.count(("motion", "field"));
        let named = c.named();
        assert_eq!(named.get("motion.field"), Some(&2));
        assert_eq!(named.get("run"), Some(&1));
        // (static names, as the runtime's are)
        let names: Vec<&'static str> = (0..60)
            .map(|i| &*Box::leak(format!("n{i}").into_boxed_str()))
            .collect();
        for n in names {
            c.count(("g", n));
        }
        let named = c.named();
        assert_eq!(named.len(), MAX_REASONS);
        assert_eq!(named.values().sum::<u64>(), 63);
        assert_eq!(
            named.get("other"),
            Some(&(60 + 2 - (MAX_REASONS as u64 - 1)))
        );
    }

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

/// How many distinct reasons a [`Counts`] holds (every rejection and transition name fits).
pub const MAX_REASONS: usize = 48;

/// Counts by `(group, name)` in fixed memory: counting a reason for the first time allocates
/// nothing (a map would, in the control period). Reasons beyond the first `MAX_REASONS - 1` are
/// counted together as `other`.
#[derive(Debug, Clone)]
pub struct Counts {
    slots: [((&'static str, &'static str), u64); MAX_REASONS],
    len: usize,
}

impl Default for Counts {
    fn default() -> Self {
        Self {
            slots: [(("", ""), 0); MAX_REASONS],
            len: 0,
        }
    }
}

impl Counts {
    /// Counts one `(group, name)`.
    pub fn count(&mut self, key: (&'static str, &'static str)) {
        let used = &mut self.slots[..self.len];
        if let Some(slot) = used.iter_mut().find(|(k, _)| *k == key) {
            slot.1 += 1;
        } else if self.len < MAX_REASONS - 1 {
            self.slots[self.len] = (key, 1);
            self.len += 1;
        } else {
            // the last slot is the overflow's
            self.slots[MAX_REASONS - 1].0 = ("other", "");
            self.slots[MAX_REASONS - 1].1 += 1;
            self.len = MAX_REASONS;
        }
    }

    /// `group.name` → count (`group` alone for an empty name), for the summary.
    pub fn named(&self) -> std::collections::BTreeMap<String, u64> {
        self.slots[..self.len]
            .iter()
            .map(|((g, n), c)| {
                let name = if n.is_empty() {
                    g.to_string()
                } else {
                    format!("{g}.{n}")
                };
                (name, *c)
            })
            .collect()
    }
}
