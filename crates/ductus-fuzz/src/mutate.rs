//! A seeded mutation fuzzer over a corpus, for the ordinary test build (no instrumentation):
//! each input is a corpus file with a few random edits — bits flipped, bytes set, ranges cut,
//! copied or spliced from another file, the target's words and edge numbers put in — and
//! inputs a reader accepted join the pool. Not coverage-guided: it finds what is near the
//! corpus, which is why the corpus holds what the coverage-guided runs found.
//!
//! Deterministic for a seed: the same seed, corpus and number of executions try the same
//! inputs.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::Target;

/// Longest time one input may take (the bound): beyond it the input is reported as
/// a failure, as a crash is.
pub const MAX_INPUT_TIME: Duration = Duration::from_secs(2);

/// Largest resident set of the fuzzing process, bytes (the bound).
pub const MAX_RSS: u64 = 1 << 30;

/// Most inputs in the pool: the seeds and the accepted mutants.
const POOL: usize = 512;

/// A small seeded generator (SplitMix64): no dependency, the same numbers everywhere.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// The generator of `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn bits(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A number below `n` (0 for `n = 0`).
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.bits() % n as u64) as usize
        }
    }
}

/// One to eight random edits of `input`, kept within `max_len` bytes; `pool` gives the
/// splices, `words` the tokens.
pub fn mutate(
    input: &mut Vec<u8>,
    pool: &[Vec<u8>],
    words: &[&str],
    rng: &mut Rng,
    max_len: usize,
) {
    for _ in 0..1 + rng.below(8) {
        let len = input.len();
        match rng.below(10) {
            0 if len > 0 => {
                let i = rng.below(len);
                input[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                input[i] = rng.bits() as u8;
            }
            2 if len > 0 => {
                const EDGES: [u8; 8] = [0, 1, 0x7f, 0x80, 0xff, b'-', b'.', b'9'];
                let i = rng.below(len);
                input[i] = EDGES[rng.below(EDGES.len())];
            }
            3 if len > 0 => {
                let at = rng.below(len);
                let n = 1 + rng.below((len - at).min(64));
                input.drain(at..at + n);
            }
            4 if len > 0 => {
                // A range copied elsewhere (repeats a table, an element, a glyph).
                let from = rng.below(len);
                let n = 1 + rng.below((len - from).min(256));
                let chunk = input[from..from + n].to_vec();
                let at = rng.below(len + 1);
                input.splice(at..at, chunk);
            }
            5 if !words.is_empty() => {
                let word = words[rng.below(words.len())].as_bytes();
                let at = rng.below(len + 1);
                input.splice(at..at, word.iter().copied());
            }
            6 if len > 0 => {
                // A number replaced: digits at a random place swapped for an edge number.
                let at = rng.below(len);
                let end = input[at..]
                    .iter()
                    .position(|b| !b.is_ascii_digit() && *b != b'.' && *b != b'-')
                    .map_or(len, |k| at + k);
                let number = crate::NUMBERS[rng.below(crate::NUMBERS.len())].as_bytes();
                input.splice(at..end, number.iter().copied());
            }
            7 if !pool.is_empty() => {
                // A splice: the start of this input and the end of another.
                let other = &pool[rng.below(pool.len())];
                let cut = rng.below(len + 1);
                let from = rng.below(other.len() + 1);
                input.truncate(cut);
                input.extend_from_slice(&other[from..]);
            }
            8 if len >= 4 => {
                // A 16- or 32-bit big-endian field (the sfnt tables) set to an edge value.
                let at = rng.below(len - 3);
                let value: u32 = [0, 1, 0xffff, 0x7fff_ffff, 0xffff_ffff, 0x8000][rng.below(6)];
                if rng.below(2) == 0 {
                    input[at..at + 2].copy_from_slice(&(value as u16).to_be_bytes());
                } else {
                    input[at..at + 4].copy_from_slice(&value.to_be_bytes());
                }
            }
            _ => {
                let at = rng.below(len + 1);
                let n = 1 + rng.below(16);
                let bytes: Vec<u8> = (0..n).map(|_| rng.bits() as u8).collect();
                input.splice(at..at, bytes);
            }
        }
    }
    input.truncate(max_len);
}

/// What a fuzzing run did.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Inputs run.
    pub executions: u64,
    /// Files the run started from.
    pub seeds: usize,
    /// The slowest input's time.
    pub slowest: Duration,
    /// The process's peak resident set at the end, bytes (0 where unknown).
    pub peak_rss: u64,
}

/// An input that broke a promise.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// What went wrong: the panic's message, or the time taken.
    pub reason: String,
    /// The input.
    pub input: Vec<u8>,
}

/// Runs `target` on every seed, then on mutants of the pool for `budget`, with the generator
/// of `seed`. The first panic, input slower than [`MAX_INPUT_TIME`] or resident set over
/// [`MAX_RSS`] ends the run as a [`Failure`].
pub fn fuzz(
    target: &Target,
    seeds: Vec<Vec<u8>>,
    budget: Duration,
    seed: u64,
) -> Result<Report, Failure> {
    let mut report = Report {
        executions: 0,
        seeds: seeds.len(),
        slowest: Duration::ZERO,
        peak_rss: 0,
    };
    let words = target.dictionary();
    let mut pool: Vec<Vec<u8>> = seeds
        .into_iter()
        .map(|mut s| {
            s.truncate(target.max_len);
            s
        })
        .collect();
    let start = Instant::now();
    let mut rng = Rng::new(seed);
    let mut next_seed = 0;
    loop {
        let input = if next_seed < pool.len() {
            next_seed += 1;
            pool[next_seed - 1].clone()
        } else if start.elapsed() >= budget {
            break;
        } else {
            let mut input = if pool.is_empty() {
                Vec::new()
            } else {
                pool[rng.below(pool.len())].clone()
            };
            mutate(&mut input, &pool, &words, &mut rng, target.max_len);
            input
        };
        let took = run_one(target, &input)?;
        report.executions += 1;
        report.slowest = report.slowest.max(took);
        if report.executions.is_multiple_of(256) {
            check_rss(&input)?;
        }
        // Inputs that took long are the ones that went deep: keep some (no coverage to tell).
        if next_seed >= pool.len() && took > report.slowest / 2 && rng.below(4) == 0 {
            if pool.len() < POOL {
                pool.push(input);
            } else {
                let i = rng.below(pool.len());
                pool[i] = input;
            }
        }
    }
    report.peak_rss = peak_rss().unwrap_or(0);
    check_rss(&[])?;
    Ok(report)
}

/// Runs `target` on `input` once: its time, or the failure.
pub fn run_one(target: &Target, input: &[u8]) -> Result<Duration, Failure> {
    let started = Instant::now();
    let outcome = catch_unwind(AssertUnwindSafe(|| (target.run)(input)));
    let took = started.elapsed();
    if let Err(panic) = outcome {
        let reason = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
            .unwrap_or_else(|| "a panic".to_owned());
        return Err(Failure {
            reason: format!("panicked: {reason}"),
            input: input.to_vec(),
        });
    }
    if took > MAX_INPUT_TIME {
        return Err(Failure {
            reason: format!("took {took:?}, beyond {MAX_INPUT_TIME:?}"),
            input: input.to_vec(),
        });
    }
    Ok(took)
}

fn check_rss(input: &[u8]) -> Result<(), Failure> {
    match peak_rss() {
        Some(rss) if rss > MAX_RSS => Err(Failure {
            reason: format!(
                "peak resident set {} MiB, beyond {} MiB",
                rss >> 20,
                MAX_RSS >> 20
            ),
            input: input.to_vec(),
        }),
        _ => Ok(()),
    }
}

/// The process's peak resident set, bytes (Linux: `VmHWM`).
pub fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The repository's root (where `tests/` is).
pub fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The seed files of `target`: its folders' files (not the README's or licences, which
/// `corpus` folders do not have) and its `corpus/<name>/` folder, sorted by path.
pub fn seeds(target: &Target) -> Vec<(PathBuf, Vec<u8>)> {
    let root = repository();
    let own = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("corpus")
        .join(target.name);
    let mut paths: Vec<PathBuf> = target
        .seeds
        .iter()
        .map(|dir| root.join(dir))
        .chain([own])
        .filter_map(|dir| std::fs::read_dir(dir).ok())
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && is_seed(p))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .filter_map(|p| std::fs::read(&p).ok().map(|data| (p, data)))
        .collect()
}

/// Whether a file of a seed folder is an input: not its README, licence or generator.
fn is_seed(path: &Path) -> bool {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    !(name.starts_with("README")
        || name.contains("LICENSE")
        || name == "OFL.txt"
        || name == "COPYRIGHT"
        || matches!(ext, "py" | "md"))
}
