//! The stress run's memory rule: a run of many scenes must not grow. Each
//! worker samples the resident memory of the process drawing its scenes
//! ([`super::resident_kib`]) after a tenth of them and at its end — in
//! worker processes ([`super::process`]) the child drawing the tenth and
//! the last child at its end; the run fails where the end is above
//! [`GROWTH_LIMIT`] times the tenth.
//!
//! Why a tenth, and why 1.1: by a tenth of a long run the process holds
//! what a run needs whatever its length — the driver's JIT code for the
//! specializations drawn so far, which levels off after about 500 scenes a
//! worker on Mesa 22.3's lavapipe (its code mappings: 119 after 100 scenes,
//! 401 after 500, 380 after 1000) — so what comes after is what each scene
//! leaves behind. Over the nine tenths left, 1.1 allows 10 % of the warm
//! process: on a warm size of about 150 MiB, 15 MiB, under 2 KiB a scene over
//! 9 000 scenes, where the leaks this rule was made for measured 5 to
//! 21 KiB a scene ([`crate::manual::guards_and_stress`]).
//!
//! Where a worker draws fewer than [`MIN_SCENES`] its tenth falls inside the
//! warm-up (after 100 of 1 000 scenes the process is still 9 to 12 % below
//! its size at 500), so the rule cannot tell a leak from the warm-up: such
//! a run is not judged, and says so.

use serde::{Deserialize, Serialize};

/// The end may be at most this many times the tenth.
pub const GROWTH_LIMIT: f64 = 1.1;

/// The fewest scenes a worker must draw for its tenth to fall after the
/// warm-up (500 scenes, see the module's text).
pub const MIN_SCENES: u32 = 5_000;

/// One worker's samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Resident {
    /// Scenes the worker drew.
    pub scenes: u32,
    /// Resident memory (KiB) after a tenth of them.
    pub tenth_kib: u64,
    /// At its end, before its device is dropped.
    pub end_kib: u64,
}

/// What the rule says of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Verdict {
    /// Every worker ended within [`GROWTH_LIMIT`] of its tenth.
    Flat,
    /// A worker grew more: the first such, its samples.
    Grew(Resident),
    /// A worker drew fewer than [`MIN_SCENES`] (the fewest), or no sample
    /// was read (not Linux): not judged.
    NotJudged(String),
}

impl Verdict {
    /// The rule applied to every worker's samples.
    #[must_use]
    pub fn of(workers: &[Resident]) -> Verdict {
        if let Some(fewest) = workers.iter().map(|w| w.scenes).min() {
            if fewest < MIN_SCENES {
                return Verdict::NotJudged(format!(
                    "a worker drew {fewest} scenes, under the {MIN_SCENES} for its tenth to fall after the warm-up"
                ));
            }
        }
        if workers.is_empty() || workers.iter().any(|w| w.tenth_kib == 0 || w.end_kib == 0) {
            return Verdict::NotJudged("resident memory was not read (/proc/self/statm)".into());
        }
        match workers
            .iter()
            .find(|w| w.end_kib as f64 > GROWTH_LIMIT * w.tenth_kib as f64)
        {
            Some(&w) => Verdict::Grew(w),
            None => Verdict::Flat,
        }
    }

    /// Whether the run passes the rule (a run not judged does).
    #[must_use]
    pub fn passed(&self) -> bool {
        !matches!(self, Verdict::Grew(_))
    }
}

impl std::fmt::Display for Verdict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Verdict::Flat => write!(
                f,
                "resident memory flat: every worker ended within {GROWTH_LIMIT}x its size after a tenth"
            ),
            Verdict::Grew(w) => write!(
                f,
                "resident memory grew from {} to {} KiB ({:.2}x) between a tenth and the end of {} scenes, more than {GROWTH_LIMIT}x",
                w.tenth_kib,
                w.end_kib,
                w.end_kib as f64 / w.tenth_kib as f64,
                w.scenes
            ),
            Verdict::NotJudged(why) => write!(f, "resident memory not judged: {why}"),
        }
    }
}
