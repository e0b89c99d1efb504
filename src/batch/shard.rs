//! `--shard K/N`: run only the points whose plan index is K modulo N (K = 0..N-1), so N jobs of
//! a cluster array (SLURM `--array=0-(N-1)`, `--shard $SLURM_ARRAY_TASK_ID/N`) split a plan.

use crate::{Error, Result};
use std::str::FromStr;

/// A shard of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0-based, `< n`.
    pub k: usize,
    /// Number of shards, >= 1.
    pub n: usize,
}

impl Shard {
    /// The whole plan.
    pub const ALL: Shard = Shard { k: 0, n: 1 };

    /// Does point `index` belong to this shard?
    pub fn contains(&self, index: usize) -> bool {
        index % self.n == self.k
    }
}

impl FromStr for Shard {
    type Err = Error;
    fn from_str(s: &str) -> Result<Shard> {
        let bad = || {
            Error::invalid(
                "--shard",
                s,
                "K/N with integers 0 <= K < N, e.g. 0/4 (K = $SLURM_ARRAY_TASK_ID)",
            )
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k >= n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_plan() {
        let n = 3;
        let shards: Vec<Shard> = (0..n)
            .map(|k| format!("{k}/{n}").parse().unwrap())
            .collect();
        for i in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.contains(i)).count(), 1);
        }
        for bad in ["", "1", "3/3", "-1/3", "0/0", "a/b", "1/2/3", "0.5/2"] {
            assert!(
                bad.parse::<Shard>()
                    .unwrap_err()
                    .to_string()
                    .contains("--shard"),
                "{bad}"
            );
        }
    }
}
