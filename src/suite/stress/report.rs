//! What a stress run reports: per hazard, the figures of its scenes at
//! their worst ([`ClassReport`]), and the run's table ([`StressReport`]).

use serde::Serialize;

use super::{Hazard, StressCase};

/// The worst figures of one hazard class.
#[derive(Clone, Debug, Default, Serialize)]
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
    /// Pixels compared by the stability check.
    pub stable_pixels: usize,
    /// The largest code change between a scene and its perturbed twin on
    /// those pixels.
    pub worst_stability: u8,
    /// The first failure's description.
    pub first_failure: String,
}

/// A whole run.
#[derive(Clone, Debug, Serialize)]
pub struct StressReport {
    /// Scenes tried (proptest's cases, shrinking steps excluded).
    pub scenes: usize,
    /// Per hazard, in [`HAZARDS`](super::HAZARDS) order.
    pub classes: Vec<(Hazard, ClassReport)>,
    /// Validation messages (any fails the run), including handles still
    /// alive when the devices were destroyed.
    pub validation: Vec<String>,
    /// Resident memory (KiB) after the first tenth of the scenes and at the
    /// end, per worker.
    pub resident_kib: Vec<(u64, u64)>,
    /// Wall time.
    pub seconds: f64,
}

impl StressReport {
    /// Whether every scene passed and validation stayed silent.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.validation.is_empty() && self.classes.iter().all(|(_, c)| c.failures == 0)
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
        for (hazard, c) in drawn() {
            writeln!(f, "{hazard:?}: widest set at {}", c.widest_where)?;
            if !c.first_failure.is_empty() {
                writeln!(f, "    first failure: {}", c.first_failure)?;
            }
        }
        writeln!(
            f,
            "{} scenes in {:.1} s; validation messages: {}; resident memory (KiB, after a tenth → end): {:?}",
            self.scenes,
            self.seconds,
            self.validation.len(),
            self.resident_kib
        )
    }
}

impl ClassReport {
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
