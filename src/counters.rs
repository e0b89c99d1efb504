//! Stage timers: every simulation result says where its time went (after rapier's `counters`).
//!
//! ```
//! let mut c = roughgas::counters::Counters::default();
//! let x = c.time("collide", || 1 + 1);
//! assert_eq!(x, 2);
//! assert!(c.seconds("collide") >= 0.0);
//! ```

use serde::{Serialize, Serializer};
use std::time::Instant;

/// Accumulated wall-clock seconds and call counts per named stage.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Counters {
    stages: Vec<(&'static str, f64, u64)>,
}

impl Counters {
    /// Run `f`, adding its wall time to `stage`.
    #[inline]
    pub fn time<R>(&mut self, stage: &'static str, f: impl FnOnce() -> R) -> R {
        let t0 = Instant::now();
        let r = f();
        self.add(stage, t0.elapsed().as_secs_f64());
        r
    }
    /// Add `seconds` to `stage` (one call).
    pub fn add(&mut self, stage: &'static str, seconds: f64) {
        if let Some(s) = self.stages.iter_mut().find(|s| s.0 == stage) {
            s.1 += seconds;
            s.2 += 1;
        } else {
            self.stages.push((stage, seconds, 1));
        }
    }
    /// Seconds spent in `stage` (0 if never timed).
    pub fn seconds(&self, stage: &str) -> f64 {
        self.stages
            .iter()
            .find(|s| s.0 == stage)
            .map_or(0.0, |s| s.1)
    }
    /// Sum over all top-level stages. A stage named `parent:part` (e.g. MD's
    /// `events:predict`) is a breakdown of `parent`, already counted there, and is not added
    /// again.
    pub fn total(&self) -> f64 {
        self.stages
            .iter()
            .filter(|s| !s.0.contains(':'))
            .map(|s| s.1)
            .sum()
    }
    /// Add every stage of `other` into `self` (e.g. over replicas).
    pub fn merge(&mut self, other: &Counters) {
        for &(name, secs, calls) in &other.stages {
            if let Some(s) = self.stages.iter_mut().find(|s| s.0 == name) {
                s.1 += secs;
                s.2 += calls;
            } else {
                self.stages.push((name, secs, calls));
            }
        }
    }
    /// `(stage, seconds, calls)` in first-timed order.
    pub fn stages(&self) -> impl Iterator<Item = (&'static str, f64, u64)> + '_ {
        self.stages.iter().copied()
    }
}

impl Serialize for Counters {
    /// Serialised as `{"stage": seconds, ...}`.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.stages.len()))?;
        for (name, secs, _) in &self.stages {
            m.serialize_entry(name, secs)?;
        }
        m.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A breakdown (`parent:part`) is part of its parent's time: the total counts it once.
    #[test]
    fn total_counts_a_breakdown_once() {
        let mut c = Counters::default();
        c.add("init", 1.0);
        c.add("events", 10.0);
        c.add("events:predict", 6.0);
        c.add("events:cells", 4.0);
        assert_eq!(c.total(), 11.0);
        assert_eq!(c.seconds("events:predict"), 6.0);
    }
}
