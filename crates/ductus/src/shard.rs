//! One of N parts of a run, for runs split over machines or batch tasks (`ductus write
//! --shard I/N`): each part writes a contiguous block of the variants, and the parts' files
//! together are, byte for byte, the files of the whole run.

use std::fmt;
use std::ops::Range;
use std::str::FromStr;

use ductus_plan::stream::MAX_VARIANTS;

use crate::Error;

/// Part `number` of `count` of a run's variants, numbered from 1 as batch systems number their
/// tasks (a Slurm array `--array=1-N`; a Kubernetes indexed Job's `JOB_COMPLETION_INDEX` is
/// this number minus one).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Shard {
    number: u64,
    count: u64,
}

impl Shard {
    /// The whole run: part 1 of 1.
    pub const WHOLE: Shard = Shard {
        number: 1,
        count: 1,
    };

    /// Part `number` (1 to `count`) of `count`, at most [`MAX_VARIANTS`] parts (more could
    /// only be empty).
    pub fn new(number: u64, count: u64) -> Result<Self, Error> {
        if count == 0 || count > MAX_VARIANTS {
            return Err(Error::Shard {
                reason: format!("the count of parts must be 1 to {MAX_VARIANTS}, found {count}"),
            });
        }
        if !(1..=count).contains(&number) {
            return Err(Error::Shard {
                reason: format!("part {number} of {count}: parts are numbered 1 to {count}"),
            });
        }
        Ok(Self { number, count })
    }

    /// Its number, from 1.
    pub fn number(self) -> u64 {
        self.number
    }

    /// How many parts the run has.
    pub fn count(self) -> u64 {
        self.count
    }

    /// Whether this is the whole run.
    pub fn is_whole(self) -> bool {
        self.count == 1
    }

    /// The variants (counted from 0) of a run of `total` that this part writes: the `number`-th
    /// of `count` contiguous blocks whose sizes differ by one at most (empty when there are
    /// more parts than variants). The blocks of all the parts cover `0..total` once.
    pub fn variants(self, total: u64) -> Range<u64> {
        let at = |part: u64| (u128::from(total) * u128::from(part) / u128::from(self.count)) as u64;
        at(self.number - 1)..at(self.number)
    }
}

impl fmt::Display for Shard {
    /// `I/N`, as `--shard` takes it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.number, self.count)
    }
}

impl FromStr for Shard {
    type Err = Error;

    /// `I/N`: part I (from 1) of N.
    fn from_str(s: &str) -> Result<Self, Error> {
        let bad = || Error::Shard {
            reason: format!("\"{s}\" is not I/N (part I of N, both whole numbers, I from 1)"),
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let number = |t: &str| t.trim().parse::<u64>().map_err(|_| bad());
        Self::new(number(i)?, number(n)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The parts cover every variant once, in order, in blocks that differ by one at most.
    #[test]
    fn parts_cover_the_variants_once() {
        for total in [0, 1, 3, 7, 100, 101] {
            for count in 1..=9 {
                let blocks: Vec<Range<u64>> = (1..=count)
                    .map(|i| Shard::new(i, count).unwrap().variants(total))
                    .collect();
                assert_eq!(blocks[0].start, 0);
                assert_eq!(blocks[blocks.len() - 1].end, total);
                for w in blocks.windows(2) {
                    assert_eq!(w[0].end, w[1].start, "{total} in {count}: {blocks:?}");
                }
                let sizes: Vec<u64> = blocks.iter().map(|b| b.end - b.start).collect();
                let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(hi - lo <= 1, "{total} in {count}: {sizes:?}");
            }
        }
        assert_eq!(Shard::new(2, 4).unwrap().variants(100), 25..50);
        assert_eq!(Shard::WHOLE.variants(7), 0..7);
    }

    /// `I/N` parses with I from 1 to N; anything else says what is expected.
    #[test]
    fn parts_parse_as_i_of_n() {
        let shard: Shard = "3/4".parse().unwrap();
        assert_eq!((shard.number(), shard.count()), (3, 4));
        assert_eq!(shard.to_string(), "3/4");
        for bad in ["0/4", "5/4", "1/0", "4", "a/b", "-1/4", "1/2/3", ""] {
            let e = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(e.starts_with("shard: "), "{bad}: {e}");
        }
        let e = "5/4".parse::<Shard>().unwrap_err().to_string();
        assert!(e.contains("numbered 1 to 4"), "{e}");
        let e = format!("1/{}", MAX_VARIANTS + 1)
            .parse::<Shard>()
            .unwrap_err();
        assert!(e.to_string().contains("must be 1 to"), "{e}");
    }
}
