//! A fixed-capacity ring buffer (allocated once).

use alloc::vec;
use alloc::vec::Vec;

#[derive(Debug, Clone)]
pub(crate) struct Ring {
    buf: Vec<f64>,
    head: usize, // index of the next write
    len: usize,
}

impl Ring {
    pub(crate) fn new(capacity: usize) -> Self {
        Self {
            buf: vec![f64::NAN; capacity.max(1)],
            head: 0,
            len: 0,
        }
    }

    /// Appends `v`; returns the value it overwrote once the ring is full.
    pub(crate) fn push(&mut self, v: f64) -> Option<f64> {
        let evicted = (self.len == self.buf.len()).then(|| self.buf[self.head]);
        self.buf[self.head] = v;
        self.head += 1;
        if self.head == self.buf.len() {
            self.head = 0;
        }
        self.len = (self.len + 1).min(self.buf.len());
        evicted
    }

    pub(crate) fn len(&self) -> usize {
        self.len
    }

    pub(crate) fn capacity(&self) -> usize {
        self.buf.len()
    }

    /// The `i`-th most recent value (0 = newest). NaN if there is none.
    #[inline]
    pub(crate) fn back(&self, i: usize) -> f64 {
        if i >= self.len {
            return f64::NAN;
        }
        let n = self.buf.len();
        // head − 1 − i, wrapped without a division
        let j = if self.head > i {
            self.head - 1 - i
        } else {
            self.head + n - 1 - i
        };
        self.buf[j]
    }

    /// The last `k` values, oldest first.
    pub(crate) fn recent(&self, k: usize) -> impl Iterator<Item = f64> + '_ {
        let k = k.min(self.len);
        (0..k).rev().map(move |i| self.back(i))
    }

    pub(crate) fn clear(&mut self) {
        self.len = 0;
        self.head = 0;
    }
}
