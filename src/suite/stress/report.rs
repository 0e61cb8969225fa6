//! What a stress run reports: per hazard, the figures of its scenes at
//! their worst ([`ClassReport`]), and the run's table ([`StressReport`]).

use serde::{Deserialize, Deserializer, Serialize};

use super::memory::{Resident, Verdict};
use super::{Hazard, StressCase};
use crate::reference::interval::conditioning::Cause;

/// The worst figures of one hazard class.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClassReport {
    /// Scenes drawn.
    pub scenes: usize,
    /// Scenes that failed a check.
    pub failures: usize,
    /// NaN or ∞ values in float outputs.
    pub non_finite: usize,
    /// Full pixels judged.
    pub full_pixels: usize,
    /// Full pixels where the reference is well-conditioned: every channel's
    /// allowed set at most 3 codes wide.
    pub well_conditioned: usize,
    /// The largest distance, in codes, of the GPU's code from the middle of
    /// its allowed set (the f64 reference's nominal answer) over the
    /// well-conditioned pixels.
    pub worst_error: f64,
    /// The widest allowed set (codes − 1) of a full pixel: the derived bound
    /// at its most ill-conditioned.
    pub widest_bound: u8,
    /// Where that set is and why it is wide (the raster verdict's words).
    pub widest_where: String,
    /// Full-pixel channels whose allowed set has 1, 2, 3–4, 5–16, more codes.
    pub width_histogram: [usize; 5],
    /// The same with the interpolated inputs taken as exact.
    pub exact_histogram: [usize; 5],
    /// The floor under any sound verdict, on the channels it covers
    /// (`RasterReport::floor_histogram`), and the verdict's widths there.
    pub floor_histogram: [usize; 5],
    /// The verdict's own widths on the floor's channels.
    pub floor_covered: [usize; 5],
    /// Channels whose floor the verdict's set does not contain: codes a
    /// conformant GPU may write that the verdict refuses (0 when sound).
    pub floor_outside: usize,
    /// Channels allowing more than 16 codes, by the first cause of the
    /// reference's ill-conditioning there ([`Cause::ALL`] order).
    #[serde(deserialize_with = "causes")]
    pub wide_by_cause: Vec<(Cause, usize)>,
    /// Those with no cause: each a looseness of the verdict.
    pub wide_unexplained: usize,
    /// The first of those, described.
    pub first_unexplained: String,
    /// Pixels compared by the stability check.
    pub stable_pixels: usize,
    /// The largest code change between a scene and its perturbed twin on
    /// those pixels.
    pub worst_stability: u8,
    /// The first failure's description.
    pub first_failure: String,
}

/// A whole run, or one worker process's part of it
/// ([`super::process`]: the parent reads its children's reports back).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StressReport {
    /// Scenes tried (proptest's cases, shrinking steps excluded).
    pub scenes: usize,
    /// Per hazard, in [`HAZARDS`](super::HAZARDS) order.
    pub classes: Vec<(Hazard, ClassReport)>,
    /// Validation messages (any fails the run), including handles still
    /// alive when the devices were destroyed.
    pub validation: Vec<String>,
    /// Resident memory after the first tenth of the scenes and at the
    /// end, per worker.
    pub resident: Vec<Resident>,
    /// The memory rule on those samples ([`super::memory`]).
    pub memory: Verdict,
    /// The processes that drew the scenes: 1 where the run drew them in
    /// its own process.
    pub processes: usize,
    /// The most scenes one of them drew ([`super::Processes::Children`]);
    /// 0 where the run drew them in its own process.
    pub scenes_per_process: u32,
    /// Wall time.
    pub seconds: f64,
}

impl StressReport {
    /// Whether every scene passed, validation stayed silent and resident
    /// memory did not grow ([`super::memory`]).
    #[must_use]
    pub fn passed(&self) -> bool {
        self.validation.is_empty()
            && self.classes.iter().all(|(_, c)| c.failures == 0)
            && self.memory.passed()
    }
}

impl std::fmt::Display for StressReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{:<15} {:>6} {:>8} {:>10} {:>11} {:>16} {:>11} {:>10} {:>15}",
            "hazard",
            "scenes",
            "failures",
            "non-finite",
            "full pixels",
            "well-conditioned",
            "worst error",
            "widest set",
            "stability"
        )?;
        // Classes a run was restricted away from (`--hazard`) are left out.
        let drawn = || self.classes.iter().filter(|(_, c)| c.scenes > 0);
        for (hazard, c) in drawn() {
            writeln!(
                f,
                "{:<15} {:>6} {:>8} {:>10} {:>11} {:>9} ({:>3.0} %) {:>5.1} codes {:>4} codes {:>3} codes / {:<6}",
                format!("{hazard:?}"),
                c.scenes,
                c.failures,
                c.non_finite,
                c.full_pixels,
                c.well_conditioned,
                100.0 * c.well_conditioned as f64 / c.full_pixels.max(1) as f64,
                c.worst_error,
                u16::from(c.widest_bound) + 1,
                c.worst_stability,
                c.stable_pixels
            )?;
        }
        writeln!(
            f,
            "failures: every pixel within its allowed set (raster verdict), all float outputs finite, \
             and the stability check; worst error: GPU code to the middle of its set on the \
             well-conditioned pixels; stability: the largest code change under the perturbation / pixels compared"
        )?;
        let mut all = ClassReport::default();
        for (_, c) in drawn() {
            for (a, b) in all.width_histogram.iter_mut().zip(c.width_histogram) {
                *a += b;
            }
            for (a, b) in all.exact_histogram.iter_mut().zip(c.exact_histogram) {
                *a += b;
            }
            for (a, b) in all.floor_histogram.iter_mut().zip(c.floor_histogram) {
                *a += b;
            }
            for (a, b) in all.floor_covered.iter_mut().zip(c.floor_covered) {
                *a += b;
            }
            all.floor_outside += c.floor_outside;
        }
        for (what, h) in [
            (
                "allowed set per channel of the full pixels",
                all.width_histogram,
            ),
            (
                "the same with the interpolated inputs taken as exact",
                all.exact_histogram,
            ),
            (
                "the floor under any sound verdict (snapping and the UNORM rule at exact arithmetic), on the untextured 1x channels",
                all.floor_histogram,
            ),
            ("this verdict on the same channels", all.floor_covered),
        ] {
            writeln!(
                f,
                "{what}: {}",
                crate::suite::raster_verdict::describe_histogram(h)
            )?;
        }
        writeln!(
            f,
            "channels whose floor the verdict's set does not contain (a verdict that would fail a conformant GPU): {}",
            all.floor_outside
        )?;
        for (hazard, c) in drawn() {
            writeln!(f, "{hazard:?}: widest set at {}", c.widest_where)?;
            let causes: Vec<String> = c
                .wide_by_cause
                .iter()
                .map(|(cause, n)| format!("{n} {}", cause.describe()))
                .collect();
            writeln!(
                f,
                "    channels over 16 codes: {} ill-conditioned ({}), {} unexplained{}",
                c.wide_by_cause.iter().map(|(_, n)| n).sum::<usize>(),
                if causes.is_empty() {
                    "none".into()
                } else {
                    causes.join("; ")
                },
                c.wide_unexplained,
                if c.first_unexplained.is_empty() {
                    String::new()
                } else {
                    format!(", first {}", c.first_unexplained)
                }
            )?;
            if !c.first_failure.is_empty() {
                writeln!(f, "    first failure: {}", c.first_failure)?;
            }
        }
        let samples: Vec<String> = self
            .resident
            .iter()
            .map(|r| format!("{} → {}", r.tenth_kib, r.end_kib))
            .collect();
        let processes = if self.scenes_per_process == 0 {
            "all in one process".to_string()
        } else {
            format!(
                "the run used {} processes of ≤ {} scenes",
                self.processes, self.scenes_per_process
            )
        };
        writeln!(
            f,
            "{} scenes in {:.1} s; validation messages: {}; resident memory (KiB, after a tenth → end, per worker; {processes}): {}",
            self.scenes,
            self.seconds,
            self.validation.len(),
            samples.join(", ")
        )?;
        writeln!(f, "{}", self.memory)
    }
}

/// `wide_by_cause` read back: a [`Cause`] is written as its variant's
/// name (serde's derive for a unit variant), which is also its `Debug`
/// text, so each name is looked up among [`Cause::ALL`] (`Cause` itself
/// has no `Deserialize`).
fn causes<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<(Cause, usize)>, D::Error> {
    let named: Vec<(String, usize)> = Vec::deserialize(d)?;
    named
        .into_iter()
        .map(|(name, n)| {
            Cause::ALL
                .iter()
                .find(|c| format!("{c:?}") == name)
                .map(|&c| (c, n))
                .ok_or_else(|| {
                    serde::de::Error::custom(format!("wide_by_cause: no cause named {name:?}"))
                })
        })
        .collect()
}

impl ClassReport {
    /// Adds the figures of `other`, a report of other scenes of the same
    /// class (a worker process's), to these: counts and histograms summed,
    /// worst figures the larger, each "first" kept where it already is
    /// (these scenes came first) and the widest set's place taken from the
    /// report that holds the widest. The same figures as had every scene
    /// been [`merged`](Self::merge) into one report.
    pub fn combine(&mut self, other: &ClassReport) {
        self.scenes += other.scenes;
        self.failures += other.failures;
        self.non_finite += other.non_finite;
        self.full_pixels += other.full_pixels;
        self.well_conditioned += other.well_conditioned;
        self.worst_error = self.worst_error.max(other.worst_error);
        if other.widest_bound > self.widest_bound || self.widest_where.is_empty() {
            self.widest_bound = other.widest_bound;
            self.widest_where.clone_from(&other.widest_where);
        }
        for (mine, theirs) in [
            (&mut self.width_histogram, &other.width_histogram),
            (&mut self.exact_histogram, &other.exact_histogram),
            (&mut self.floor_histogram, &other.floor_histogram),
            (&mut self.floor_covered, &other.floor_covered),
        ] {
            for (a, b) in mine.iter_mut().zip(theirs) {
                *a += b;
            }
        }
        self.floor_outside += other.floor_outside;
        for &(cause, n) in &other.wide_by_cause {
            match self.wide_by_cause.iter_mut().find(|(c, _)| *c == cause) {
                Some(entry) => entry.1 += n,
                None => self.wide_by_cause.push((cause, n)),
            }
        }
        self.wide_by_cause.sort();
        self.wide_unexplained += other.wide_unexplained;
        if self.first_unexplained.is_empty() {
            self.first_unexplained.clone_from(&other.first_unexplained);
        }
        self.stable_pixels += other.stable_pixels;
        self.worst_stability = self.worst_stability.max(other.worst_stability);
        if self.first_failure.is_empty() {
            self.first_failure.clone_from(&other.first_failure);
        }
    }

    /// Adds the figures `one` of a drawn `case` (and its failure, if any)
    /// to its class's.
    pub fn merge(&mut self, one: &ClassReport, failure: Option<&String>, case: &StressCase) {
        self.scenes += 1;
        self.non_finite += one.non_finite;
        self.full_pixels += one.full_pixels;
        self.worst_error = self.worst_error.max(one.worst_error);
        self.well_conditioned += one.well_conditioned;
        if one.widest_bound > self.widest_bound || self.widest_where.is_empty() {
            self.widest_bound = one.widest_bound;
            self.widest_where = format!("{} ({case:?})", one.widest_where);
        }
        for (a, b) in self.width_histogram.iter_mut().zip(one.width_histogram) {
            *a += b;
        }
        for (a, b) in self.exact_histogram.iter_mut().zip(one.exact_histogram) {
            *a += b;
        }
        for (a, b) in self.floor_histogram.iter_mut().zip(one.floor_histogram) {
            *a += b;
        }
        for (a, b) in self.floor_covered.iter_mut().zip(one.floor_covered) {
            *a += b;
        }
        self.floor_outside += one.floor_outside;
        for (cause, n) in &one.wide_by_cause {
            match self.wide_by_cause.iter_mut().find(|(c, _)| c == cause) {
                Some(entry) => entry.1 += n,
                None => {
                    self.wide_by_cause.push((*cause, *n));
                    self.wide_by_cause.sort();
                }
            }
        }
        self.wide_unexplained += one.wide_unexplained;
        if self.first_unexplained.is_empty() && !one.first_unexplained.is_empty() {
            self.first_unexplained = format!("{} ({case:?})", one.first_unexplained);
        }
        self.stable_pixels += one.stable_pixels;
        self.worst_stability = self.worst_stability.max(one.worst_stability);
        if let Some(f) = failure {
            self.failures += 1;
            if self.first_failure.is_empty() {
                self.first_failure = format!("{f} ({case:?})");
            }
        }
    }
}
