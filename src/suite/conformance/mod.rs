//! `phongvk conformance`: the cross-checks as a product. A catalog of cases
//! (`tests/conformance/*.toml`: a scene plus a `[case]` table) is rendered,
//! each case twice, and every pixel is held to two verdicts:
//!
//! - the **tap verdict** of [`crate::suite::tap_verdict`], on the GPU's own fragment
//!   inputs (the TAPS variant): the relative bound and the interval verdict,
//!   the inputs against the interpolated reference, and a diagnosis naming
//!   the first failing operation (DIAG variant);
//! - the **raster verdict** of [`crate::suite::raster_verdict`], on the colour alone:
//!   the reference rasterizer's coverage (full, partial, empty) and the
//!   interval verdict on the reference's own interpolants. It is the only
//!   verdict for the user's shaders (`--shaders DIR`), which have no taps.
//!
//! The interval verdicts take each kind of operation's precision column from
//! the shaders' SPIR-V decorations ([`crate::suite::relaxed_precision`]). The
//! outcome is a text summary, a JSON report, a JUnit XML file and, for each
//! failing case, its images (actual, expected, difference, heat map, for
//! each verdict) and a repro.
//!
//! Expectation kinds (`[case] expect`, [`expectation::Expectation`]):
//! - `"shading"` (default): every pixel against the reference, under
//!   validation, and the two renders bit-identical.
//! - `"msaa"`: the 1× render passes as above; the 4× resolve passes the
//!   raster verdict with the standard sample positions; and every interior
//!   pixel of it (its 3×3 neighbourhood one triangle in the 1× taps, so its
//!   four samples lie inside that triangle) equals the 1× pixel bit for bit.
//!
//! This file holds what a run is: its [`Options`], the [`CaseOutcome`] of
//! each case, the [`catalog`] and [`run`]. The steps, one file each:
//!
//! - [`case`]: one case, from its file to its outcome;
//! - [`expectation`]: what a case expects of its renders (`[case] expect`);
//! - [`lecture_port`]: which cases a port of the lecture's shaders is
//!   judged on, and its draws;
//! - [`metamorphic`]: the relations that hold exactly between renders;
//! - [`diagnosis`]: the failing operation named, from the DIAG variant;
//! - [`msaa`]: the 4× resolve of an `msaa` case and its interior pixels;
//! - [`hash`]: the frame hash that compares runs;
//! - [`artifacts`]: a failing case's images and repro;
//! - [`pool`]: the workers that run the catalog's cases in parallel;
//! - [`isolation`]: a port's cases each in a child process, so a crash in
//!   the driver is the case's `Crash`;
//! - [`reports`]: the run's files, from [`summary`](summary()) and [`junit`];
//! - [`self_test`](mod@self_test): the catalog against deliberately wrong shaders;
//! - [`baseline`]: the expected failures of a driver, and each case's
//!   [`Status`] beside them;
//! - [`device_report`]: which device ran, and the limits the verdicts used;
//! - [`embedded`]: the catalog built into the binary.

pub mod artifacts;
pub mod baseline;
pub mod case;
pub mod device_report;
pub mod diagnosis;
pub mod embedded;
pub mod expectation;
pub mod hash;
pub mod isolation;
pub mod junit;
pub mod lecture_port;
pub mod metamorphic;
pub mod msaa;
pub mod pool;
pub mod reports;
pub mod self_test;
pub mod summary;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::model::implementation::Arithmetic;
use crate::model::render::Pipelines;
use crate::reference::interval::conditioning::Cause;
use crate::suite::raster_verdict::RasterReport;
use crate::suite::raster_verdict::{WideChannel, Widths};
use crate::vulkan::instance::Instance;
use crate::vulkan::physical_device::{self, DeviceChoice};
use baseline::{Baseline, Outcome, Status};
use device_report::DeviceReport;

// The module's main API, under the paths the CLI and the tests name.
pub use self_test::{self_test, MutantOutcome};
pub use summary::summary;

/// How to run the suite.
#[derive(Clone, Debug)]
pub struct Options {
    /// The folder of `*.toml` cases.
    pub catalog: PathBuf,
    /// Only cases whose name contains this.
    pub filter: Option<String>,
    /// Where the reports go.
    pub out: PathBuf,
    /// Cases run in parallel.
    pub jobs: usize,
    /// The device.
    pub device: DeviceChoice,
    /// Run with the validation layer (any message fails the case).
    pub validate: bool,
    /// The user's shaders (`--shaders DIR`), judged by the raster verdict
    /// alone; `None` runs phongvk's own, with taps, under both verdicts.
    pub shaders: Option<crate::suite::user_shaders::UserShaders>,
    /// The expected failures of the device ([`baseline`]); `None` expects
    /// every case to pass.
    pub baseline: Option<PathBuf>,
    /// The pipelines the cases render with (`--generic`: the generic ones).
    pub pipelines: Pipelines,
    /// How much of the allowed sets' widths the raster verdict measures
    /// (the summary's histograms); mutation runs need only the verdict.
    pub widths: Widths,
    /// A phongvk binary to run each case in, a child process per case
    /// ([`isolation`]): what a user's port runs with, since a crash of the
    /// driver on it must not take the run down. `None` runs the cases here.
    pub isolate: Option<PathBuf>,
}

/// A whole run: the device, the baseline and every case's outcome, as
/// `report.json` holds it.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Run {
    /// Which device ran, and the limits the verdicts used.
    pub device: DeviceReport,
    /// The baseline the cases were held to, if any.
    pub baseline: Option<PathBuf>,
    /// The pipelines the cases rendered with.
    pub pipelines: Pipelines,
    /// Which interface the shaders under test keep: phongvk's own, or a
    /// port of the model's or of the lecture's.
    pub shaders: String,
    /// Each case, in catalog order.
    pub cases: Vec<CaseOutcome>,
    /// For a port of the lecture's shaders, the catalog's cases the lecture
    /// program cannot draw, each with why; they are not run.
    pub not_drawn: Vec<lecture_port::NotDrawn>,
}

impl Run {
    /// The cases whose result the baseline did not expect: the run passes
    /// when there are none.
    pub fn unexpected(&self) -> impl Iterator<Item = &CaseOutcome> {
        self.cases.iter().filter(|c| !c.status.matches())
    }
}

/// The outcome of one case (read back from a case's child process,
/// [`isolation`]).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct CaseOutcome {
    /// File stem.
    pub name: String,
    /// `[case] topic`.
    pub topic: String,
    /// `[case] description`.
    pub description: String,
    /// Whether it passed.
    pub passed: bool,
    /// What it did: passed, failed, or stopped before its verdict.
    pub outcome: Outcome,
    /// What the baseline expects of it.
    pub expected: Outcome,
    /// The baseline's reason (its comment), where it names the case.
    pub expected_because: Option<String>,
    /// The outcome beside the expectation.
    pub status: Status,
    /// Pixels checked against the reference.
    pub pixels: usize,
    /// Failing pixels.
    pub failures: usize,
    /// The largest fraction of its allowance a pixel used.
    pub worst_margin: f64,
    /// Where that was.
    pub worst: String,
    /// The largest fraction of their interpolation bound the tapped inputs
    /// (normalInterp, texCoord) used.
    pub worst_input_margin: f64,
    /// The widest set of 8-bit codes the interval verdict allowed a channel
    /// of a pixel (the number of codes), and where.
    pub widest_codes: (u8, String),
    /// The tap verdict's allowed sets per channel of the covered pixels
    /// (1, 2, 3–4, 5–16, more codes), on the GPU's own inputs.
    #[serde(default)]
    pub tap_width_histogram: [usize; 5],
    /// The kinds of operation the shaders' SPIR-V decorates
    /// `RelaxedPrecision`, which the interval verdict bounds by the
    /// half-precision column (empty: single precision throughout).
    pub relaxed: Vec<String>,
    /// Whether the tap verdict ran (phongvk's own shaders; not `--shaders`).
    pub tap_verdict: bool,
    /// The raster verdict, one per render judged (1×, and 4× for `msaa` cases).
    pub raster: Vec<RasterSummary>,
    /// Whether the two renders were bit-identical.
    pub deterministic: bool,
    /// FNV-1a 64 of every attachment of the render, to compare runs (e.g.
    /// with `LP_NUM_THREADS=1`) without keeping the images.
    pub frame_hash: String,
    /// Validation messages.
    pub validation: Vec<String>,
    /// The first failures, or the error that stopped the case.
    pub details: Vec<String>,
    /// Wall time of the case.
    pub seconds: f64,
    /// The 1× render's colour codes, RGBA, row by row (not in the report):
    /// what `--mutate` compares a mutant's render with.
    #[serde(skip)]
    pub codes: Vec<u8>,
}

/// The counts of one raster verdict ([`crate::suite::raster_verdict`]).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RasterSummary {
    /// Samples per pixel of the render judged.
    pub samples: u32,
    /// Pixels fully covered by one triangle.
    pub full: usize,
    /// Pixels on an edge or a depth tie.
    pub partial: usize,
    /// Pixels no triangle may touch.
    pub empty: usize,
    /// Pixels no bound could be derived for.
    pub unconstrained: usize,
    /// Failing pixels.
    pub failures: usize,
    /// The widest allowed code set of a full pixel's channel (number of codes), and where.
    pub widest_codes: (u16, String),
    /// Full-pixel channels whose allowed set has 1, 2, 3–4, 5–16, more codes.
    pub width_histogram: [usize; 5],
    /// The same with the interpolated inputs taken as exact.
    pub exact_histogram: [usize; 5],
    /// The floor under any sound verdict on the channels it covers
    /// ([`RasterReport::floor_histogram`]).
    pub floor_histogram: [usize; 5],
    /// The verdict's widths on those channels.
    pub floor_covered: [usize; 5],
    /// Full-pixel channels the floor leaves out.
    pub floor_left_out: usize,
    /// Channels whose floor the verdict's set does not contain (each an
    /// unsound verdict, or a wrong floor), the first 20 described.
    pub floor_outside: (usize, Vec<String>),
    /// Full-pixel channels allowing more than 16 codes, by the cause of the
    /// reference's ill-conditioning there: (cause, channels, the largest
    /// condition number, the channel with it).
    pub wide_by_cause: Vec<(String, usize, f64, String)>,
    /// Those that met no ill-conditioned place (described): each a
    /// looseness of the verdict.
    pub wide_unexplained: Vec<String>,
}

impl CaseOutcome {
    /// A verdict that failed, or a crash: not a pass, and not a case the
    /// device could not run (NotSupported, which judges nothing).
    #[must_use]
    pub fn failed(&self) -> bool {
        !self.passed && self.outcome != Outcome::NotSupported
    }

    /// Adds one raster verdict on a render of `samples` per pixel: its
    /// counts, its failing pixels and the first 20 of them, named.
    fn add_raster(&mut self, r: &RasterReport, samples: u32) {
        self.raster.push(RasterSummary {
            samples,
            full: r.full,
            partial: r.partial,
            empty: r.empty,
            unconstrained: r.unconstrained,
            failures: r.failures.len(),
            widest_codes: (u16::from(r.widest_codes.0) + 1, r.widest_codes.1.clone()),
            width_histogram: r.width_histogram,
            exact_histogram: r.exact_histogram,
            floor_histogram: r.floor_histogram,
            floor_covered: r.floor_covered,
            floor_left_out: r.floor_left_out,
            floor_outside: (
                r.floor_outside.len(),
                r.floor_outside.iter().take(20).cloned().collect(),
            ),
            wide_by_cause: wide_by_cause(&r.wide),
            wide_unexplained: r
                .wide
                .iter()
                .filter(|w| w.causes.is_empty())
                .map(WideChannel::describe)
                .collect(),
        });
        self.pixels += r.full + r.partial + r.empty;
        self.failures += r.failures.len();
        // What the failures have in common, first: which part of the
        // model they fit (`raster_verdict::explain`).
        self.details.extend(
            r.explanation
                .iter()
                .map(|line| format!("{samples}x: {line}")),
        );
        self.details.extend(
            r.failures
                .iter()
                .take(20)
                .map(|f| format!("{samples}x: {f}")),
        );
    }

    /// Whether nothing has failed yet: the verdict before the pixel count
    /// is known to be non-zero.
    fn passed_so_far(&self) -> bool {
        self.details.is_empty()
            && self.failures == 0
            && self.deterministic
            && self.validation.is_empty()
    }
}

/// [`Run::shaders`] for a run of phongvk's own shaders.
pub const OWN_SHADERS: &str = "phongvk's own";

/// Every case file of the catalog, sorted, filtered.
pub fn catalog(options: &Options) -> Result<Vec<PathBuf>> {
    let entries = std::fs::read_dir(&options.catalog).map_err(io(&options.catalog))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter(|p| {
            options.filter.as_ref().is_none_or(|f| {
                p.file_stem()
                    .is_some_and(|s| s.to_string_lossy().contains(f.as_str()))
            })
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(Error::InvalidParameter(format!(
            "{}: no conformance case (*.toml){}",
            options.catalog.display(),
            options
                .filter
                .as_ref()
                .map(|f| format!(" matches {f:?}"))
                .unwrap_or_default()
        )));
    }
    Ok(files)
}

/// The cases a run judges: the [`catalog`], less, for a port of the
/// lecture's shaders, those the lecture program cannot draw (returned with
/// why, [`lecture_port::partition`]).
pub fn judged_catalog(options: &Options) -> Result<(Vec<PathBuf>, Vec<lecture_port::NotDrawn>)> {
    let files = catalog(options)?;
    Ok(match &options.shaders {
        Some(user) if user.contract == crate::suite::interface::Contract::Lecture => {
            let (drawn, not_drawn) = lecture_port::partition(files);
            if drawn.is_empty() {
                return Err(Error::InvalidParameter(format!(
                    "{}: the lecture program can draw none of the {} case(s) selected",
                    options.catalog.display(),
                    not_drawn.len()
                )));
            }
            (drawn, not_drawn)
        }
        _ => (files, Vec::new()),
    })
}

/// Runs the catalog and writes the reports; `progress` is called after each
/// case. Each case's [`Status`] holds it to the baseline, if any.
pub fn run(
    options: &Options,
    progress: &(dyn Fn(usize, usize, &CaseOutcome) + Sync),
) -> Result<Run> {
    let (files, not_drawn) = judged_catalog(options)?;
    let names: Vec<String> = files.iter().map(|f| case_name(f)).collect();
    let baseline = match &options.baseline {
        Some(path) => Baseline::read(path, &all_case_names(options)?)?,
        None => Baseline::default(),
    };
    let device = describe_device(&options.device)?;
    std::fs::create_dir_all(&options.out).map_err(io(&options.out))?;
    let mut cases = pool::in_parallel(
        &files,
        options.jobs,
        |path| match &options.isolate {
            Some(program) => isolation::run_in_child(path, options, program),
            None => case::run(path, options),
        },
        |finished, outcome| progress(finished, files.len(), outcome),
    );
    for (case, name) in cases.iter_mut().zip(&names) {
        let (expected, because) = baseline.expected(name);
        case.expected = expected;
        case.expected_because = because.map(str::to_string);
        case.status = Status::of(case.outcome, expected);
    }
    let run = Run {
        device,
        baseline: options.baseline.clone(),
        pipelines: options.pipelines,
        shaders: match &options.shaders {
            Some(user) => format!("{}: {}", user.dir.display(), user.contract.describe()),
            None => OWN_SHADERS.into(),
        },
        cases,
        not_drawn,
    };
    reports::write(&options.out, &run)?;
    Ok(run)
}

/// The wide channels grouped by their first cause (most specific first, as
/// [`Cause::ALL`] orders them): count, largest κ, and where.
fn wide_by_cause(wide: &[WideChannel]) -> Vec<(String, usize, f64, String)> {
    Cause::ALL
        .iter()
        .filter_map(|cause| {
            let of: Vec<&WideChannel> = wide
                .iter()
                .filter(|w| w.causes.first() == Some(cause))
                .collect();
            let worst = of.iter().max_by(|a, b| a.kappa.total_cmp(&b.kappa))?;
            Some((
                cause.describe().to_string(),
                of.len(),
                worst.kappa,
                worst.describe(),
            ))
        })
        .collect()
}

/// Cases left out of a run, each as (name, the baseline's reason).
pub type LeftOut = Vec<(String, String)>;

/// The cases a mutation run judges: the [`catalog`] less those `options`'
/// baseline expects not to pass, returned apart as (name, reason). An
/// original that fails a case measures nothing there, so a device with a
/// known bug (its baseline's entry) still measures the suite's teeth on
/// every other case.
pub fn expected_to_pass(options: &Options) -> Result<(Vec<PathBuf>, LeftOut)> {
    let files = catalog(options)?;
    let Some(path) = &options.baseline else {
        return Ok((files, Vec::new()));
    };
    let baseline = Baseline::read(path, &all_case_names(options)?)?;
    let (kept, left): (Vec<PathBuf>, Vec<PathBuf>) = files
        .into_iter()
        .partition(|f| baseline.expected(&case_name(f)).0 == Outcome::Pass);
    let left_out = left
        .iter()
        .map(|f| {
            let name = case_name(f);
            let reason = baseline.expected(&name).1.unwrap_or_default().to_string();
            (name, reason)
        })
        .collect();
    Ok((kept, left_out))
}

/// A case's name: its file's stem.
#[must_use]
pub fn case_name(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Every case of the catalog, unfiltered: what a baseline may name.
fn all_case_names(options: &Options) -> Result<Vec<String>> {
    let all = Options {
        filter: None,
        ..options.clone()
    };
    Ok(catalog(&all)?.iter().map(|f| case_name(f)).collect())
}

/// The device `choice` picks, described for the reports.
fn describe_device(choice: &DeviceChoice) -> Result<DeviceReport> {
    Arithmetic::check_variable()?;
    let instance = Instance::new(false)?;
    let device = physical_device::choose(&instance, choice)?;
    Ok(DeviceReport::of(&device))
}

/// The error of a failed read or write of `path`.
fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}
