//! Which seeds a `trials` run covers: the experiment's range, `--shard I/N`'s share of it.

use crate::error::{CliError, CliResult};

/// `--shard I/N`: the trials whose seed satisfies (seed − seed_start) mod N = I.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// I, in 0..N.
    pub index: u64,
    /// N, in 1..=1000000.
    pub count: u64,
}

impl Shard {
    /// The whole experiment, 0/1.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` (`--shard`'s value): N in 1..=1000000, I in 0..N.
    pub fn parse(text: &str) -> CliResult<Shard> {
        let bad = |why: String| CliError::input("--shard", why);
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| bad(format!("must be I/N (shard I of N, from 0), got `{text}`")))?;
        let number = |s: &str, what: &str| {
            s.trim().parse::<u64>().map_err(|_| {
                bad(format!(
                    "{what} must be a whole number, got `{s}` in `{text}`"
                ))
            })
        };
        let (index, count) = (number(i, "I")?, number(n, "N")?);
        if !(1..=1_000_000).contains(&count) {
            return Err(bad(format!("N must be in 1..=1000000, got {count}")));
        }
        if index >= count {
            return Err(bad(format!(
                "I must be in 0..N (0..={}), got {index}",
                count - 1
            )));
        }
        Ok(Shard { index, count })
    }

    /// This shard's seeds of the experiment `seed_start .. seed_start + runs`, ascending.
    pub fn seeds(self, seed_start: u64, runs: u64) -> impl Iterator<Item = u64> {
        (self.index..runs)
            .step_by(self.count as usize)
            .map(move |k| seed_start + k)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_seeds() {
        let mut all: Vec<u64> = (0..3)
            .flat_map(|i| Shard { index: i, count: 3 }.seeds(10, 8))
            .collect();
        all.sort_unstable();
        assert_eq!(all, (10..18).collect::<Vec<_>>());
        assert_eq!(
            Shard::parse("1/3")
                .unwrap()
                .seeds(10, 8)
                .collect::<Vec<_>>(),
            [11, 14, 17]
        );
        // More shards than trials: the last shards are empty.
        assert_eq!(Shard::parse("5/9").unwrap().seeds(1, 3).count(), 0);
    }

    #[test]
    fn bad_shards_are_refused() {
        for s in [
            "",
            "1",
            "3/3",
            "a/2",
            "1/0",
            "-1/2",
            "1/2/3",
            "0/1000001",
            "1.5/4",
        ] {
            assert!(Shard::parse(s).is_err(), "{s}");
        }
        assert_eq!(Shard::parse("0/1").unwrap(), Shard::ALL);
    }
}
