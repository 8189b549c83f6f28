//! Jobs (one run of one method) and slices of them (`--runs`, `--shard`).

use std::fmt;
use std::str::FromStr;

/// One run of one method: the unit of parallelism, checkpointing and sharding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Job {
    /// Index of the method in the scenario's `[[methods]]`.
    pub method: usize,
    /// Run index, 0-based.
    pub run: usize,
}

impl Job {
    /// The file stem of its checkpoint and record, e.g. `m01-r0007`.
    pub fn stem(&self) -> String {
        format!("m{:02}-r{:04}", self.method, self.run)
    }

    /// The job whose [`Job::stem`] is `stem` exactly, if any.
    pub fn from_stem(stem: &str) -> Option<Job> {
        let (m, r) = stem.strip_prefix('m')?.split_once("-r")?;
        let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
        if !digits(m) || !digits(r) {
            return None;
        }
        let job = Job {
            method: m.parse().ok()?,
            run: r.parse().ok()?,
        };
        (job.stem() == stem).then_some(job)
    }
}

/// Which jobs of a scenario a process runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Selection {
    /// All of them.
    #[default]
    All,
    /// Runs `start..end` (half-open) of every method: `--runs A..B`.
    Runs {
        /// First run.
        start: usize,
        /// One past the last run.
        end: usize,
    },
    /// Every `n`-th job of the (method, run) list starting at `i` (0-based):
    /// `--shard i/n`. Round robin spreads slow and fast methods evenly.
    Shard {
        /// This shard, `0..n`.
        index: usize,
        /// Number of shards.
        count: usize,
    },
}

impl Selection {
    /// The selected jobs of `all` (in output order), keeping that order.
    pub fn apply(&self, all: &[Job]) -> Vec<Job> {
        match *self {
            Selection::All => all.to_vec(),
            Selection::Runs { start, end } => all
                .iter()
                .copied()
                .filter(|j| j.run >= start && j.run < end)
                .collect(),
            Selection::Shard { index, count } => all
                .iter()
                .enumerate()
                .filter(|(k, _)| k % count == index)
                .map(|(_, j)| *j)
                .collect(),
        }
    }

    /// Whether this selects every job.
    pub fn is_all(&self) -> bool {
        matches!(self, Selection::All)
    }
}

impl fmt::Display for Selection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Selection::All => write!(f, "all jobs"),
            Selection::Runs { start, end } => write!(f, "runs {start}..{end}"),
            Selection::Shard { index, count } => write!(f, "shard {index}/{count}"),
        }
    }
}

/// Parse `A..B` (half-open run range).
pub fn parse_runs(s: &str) -> Result<Selection, String> {
    let (a, b) = s
        .split_once("..")
        .ok_or_else(|| format!("`{s}`: expected A..B, e.g. 0..10 (runs 0 to 9)"))?;
    let start = usize::from_str(a.trim()).map_err(|_| format!("`{a}` is not a run index"))?;
    let end = usize::from_str(b.trim()).map_err(|_| format!("`{b}` is not a run index"))?;
    if start >= end {
        return Err(format!("`{s}`: need A < B (the range is half-open)"));
    }
    Ok(Selection::Runs { start, end })
}

/// Parse `i/n` (0-based shard index of n shards).
pub fn parse_shard(s: &str) -> Result<Selection, String> {
    let (a, b) = s
        .split_once('/')
        .ok_or_else(|| format!("`{s}`: expected i/n, e.g. 0/4 (the first of four)"))?;
    let index = usize::from_str(a.trim()).map_err(|_| format!("`{a}` is not a shard index"))?;
    let count = usize::from_str(b.trim()).map_err(|_| format!("`{b}` is not a shard count"))?;
    if count == 0 || index >= count {
        return Err(format!(
            "`{s}`: need 0 <= i < n (shards are numbered from 0, like a Slurm array 0-{})",
            count.saturating_sub(1)
        ));
    }
    Ok(Selection::Shard { index, count })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jobs() -> Vec<Job> {
        (0..2)
            .flat_map(|m| (0..3).map(move |r| Job { method: m, run: r }))
            .collect()
    }

    #[test]
    fn shards_partition_the_jobs() {
        let all = jobs();
        let mut got: Vec<Job> = (0..4)
            .flat_map(|i| Selection::Shard { index: i, count: 4 }.apply(&all))
            .collect();
        got.sort();
        assert_eq!(got, all);
        let r = parse_runs("1..3").unwrap().apply(&all);
        assert_eq!(r.len(), 4);
        assert!(r.iter().all(|j| j.run >= 1));
    }

    #[test]
    fn bad_slices_are_refused() {
        assert!(parse_runs("3..3").is_err());
        assert!(parse_runs("x").is_err());
        assert!(parse_shard("4/4").is_err());
        assert!(parse_shard("0/0").is_err());
        assert_eq!(
            parse_shard("1/4").unwrap(),
            Selection::Shard { index: 1, count: 4 }
        );
        assert_eq!(Job { method: 1, run: 7 }.stem(), "m01-r0007");
    }

    #[test]
    fn stems_read_back() {
        for j in [
            Job { method: 1, run: 7 },
            Job {
                method: 123,
                run: 45678,
            },
        ] {
            assert_eq!(Job::from_stem(&j.stem()), Some(j));
        }
        for bad in [
            "m1-r0007",
            "m01-r7",
            "m01-r+007",
            "m01r0007",
            "x01-r0007",
            "m01-r0007.cbor",
            "",
        ] {
            assert_eq!(Job::from_stem(bad), None, "{bad}");
        }
    }
}
