//! The stress suite (`phongvk stress`, `tests/stress.rs`): randomized scenes
//! drawn from the ranges where the textbook formulas break — the hazards of
//! `../shared/notes/precision.md` §2, each guarded in
//! `glsl/model_lighting.glsl` — rendered on the device and judged three ways:
//!
//! - **finite**: no NaN or ∞ in any float output (the TAPS attachments:
//!   `colorLinear`, `vertPos`, `normalInterp`, `texCoord`, over every pixel);
//! - **bounded**: every pixel within its derived bound, the raster verdict
//!   ([`crate::suite::raster_verdict`]): the set of codes every conforming f32
//!   evaluation may give. Where the f64 reference is ill-conditioned — a
//!   highlight of shininess 10⁵ (the condition number of xⁿ is n), a light
//!   10⁻⁷ above the surface (of 1/d², 2·|p|/d) — the set widens by that
//!   condition number times the rounding, and its width is reported;
//! - **stable**: the scene with one input moved by a relative 2⁻²⁰ (a light)
//!   or moved back to the origin (an offset scene: precision must follow the
//!   distance to the camera, not to the origin) renders the same coverage, and,
//!   where the reference moved by less than a code (the two allowed sets
//!   overlap and are at most 2 codes wide), codes within 1 of the first.
//!
//! proptest draws the scenes from a fixed seed, so a run is repeatable, and
//! shrinks a failing scene to a minimal one. Each worker draws its share in
//! child processes of at most N scenes each ([`process`]; or, with
//! [`Processes::One`], as a thread of this process); each makes its device
//! once and drops it at its end, so the validation layer's object tracking
//! sees every handle destroyed. The resident memory of the process drawing a
//! worker's scenes is sampled after a tenth of them and at its end, and a run
//! that grew by more than 1.1x fails ([`memory`]).
//!
//! This file holds what a run is: the [`Hazard`]s, a [`StressCase`], the
//! [`Options`] and [`run`], its workers. The steps, one file each:
//!
//! - [`strategy`]: how proptest draws a case;
//! - [`scene`]: a case's scene and its perturbed twin, one step per hazard;
//! - [`degrade`]: the ways an input mesh comes broken;
//! - [`unguarded`]: the shader variants with one guard taken out;
//! - [`judge`]: a case rendered and judged the three ways;
//! - [`memory`]: the rule that fails a run whose resident memory grew;
//! - [`process`]: a worker's share as a sequence of child processes;
//! - [`report`]: the figures per hazard and their table.

pub mod degrade;
pub mod judge;
pub mod memory;
pub mod process;
pub mod report;
pub mod scene;
pub mod strategy;
pub mod unguarded;

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::lecture::lighting::Mode;
use crate::model::params::Shading;
use crate::suite::relaxed_precision::Stages;
use crate::vulkan::device::Device;
use crate::vulkan::physical_device::DeviceChoice;
use crate::vulkan::shaders;

use memory::{Resident, Verdict};
pub use process::Chunk;
use report::{ClassReport, StressReport};
use unguarded::Replacement;

// The module's main API, under the path the tests name: one case replayed.
pub use judge::check_case;

/// Side of the square stress images: small, so 10 000 scenes run in minutes.
pub const SIZE: u32 = 32;

/// The hazard a scene is drawn to provoke.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Hazard {
    /// A point light on, inside or just above the surface (distance → 0).
    LightAtSurface,
    /// Shininess from 0 (pow(x, 0)) to 10⁵.
    Shininess,
    /// Scales from 10⁻⁶ to 10⁶ per axis, mirrored, rotated (the normal matrix).
    Scale,
    /// The object and camera up to 10⁷ from the origin.
    FarOffset,
    /// Light intensities and power up to 10⁶ (HDR before the transfer).
    Intensity,
    /// Zero-area triangles, zero and cancelling vertex normals.
    DegenerateMesh,
    /// A directional light grazing the surface: N·L ≈ 0 across the image.
    Grazing,
}

/// Every hazard, in report order.
pub const HAZARDS: [Hazard; 7] = [
    Hazard::LightAtSurface,
    Hazard::Shininess,
    Hazard::Scale,
    Hazard::FarOffset,
    Hazard::Intensity,
    Hazard::DegenerateMesh,
    Hazard::Grazing,
];

impl Hazard {
    /// The hazard named `name` (as printed, e.g. `LightAtSurface`), if any.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Hazard> {
        HAZARDS
            .iter()
            .copied()
            .find(|h| format!("{h:?}").eq_ignore_ascii_case(name))
    }
}

/// One randomized scene: a hazard and the numbers that place it.
#[derive(Clone, Debug)]
pub struct StressCase {
    /// What the scene provokes.
    pub hazard: Hazard,
    /// Flat, Gouraud or Phong.
    pub shading: Shading,
    /// Blinn–Phong or Phong.
    pub mode: Mode,
    /// 0: gamma 2.2, 1: exact sRGB curve, 2: none.
    pub transfer: u8,
    /// Two-sided lighting.
    pub two_sided: bool,
    /// Three numbers in [−1, 1], read per hazard (exponents of ranges).
    pub knobs: [f64; 3],
    /// A direction (not normalised; read per hazard).
    pub direction: [f64; 3],
    /// Take the hazard's exact special value (shininess 0, a light exactly
    /// at a vertex) instead of a drawn one.
    pub exact: bool,
}

/// What [`run`] needs.
#[derive(Clone, Debug)]
pub struct Options {
    /// Scenes to draw in all.
    pub scenes: u32,
    /// The proptest seed: in one process each worker adds its index; a
    /// worker process's seed is derived from it, the worker and the chunk
    /// ([`Chunk::seed`]).
    pub seed: u8,
    /// Workers, each with its own device.
    pub jobs: usize,
    /// The device.
    pub device: DeviceChoice,
    /// Run with the validation layer.
    pub validate: bool,
    /// Only these hazards (empty: all).
    pub hazards: Vec<Hazard>,
    /// Judge a variant with one guard taken out instead of the real shaders
    /// (a name from [`crate::suite::planted::UNGUARDED`]): the suite's self-test.
    pub unguarded: Option<String>,
    /// Where the scenes are drawn.
    pub processes: Processes,
}

/// Where a run draws its scenes.
#[derive(Clone, Debug)]
pub enum Processes {
    /// Every worker a thread of this process: its resident memory holds
    /// whatever the driver and the validation layer keep of each scene,
    /// which on Mesa 22.3 grows with the run ([`crate::manual::guards_and_stress`]).
    One,
    /// Each worker draws its share as consecutive child processes of
    /// `program` (a `phongvk` binary, its hidden `stress --child-json`),
    /// each of at most `scenes_per_process` scenes ([`process`]): ending a
    /// process is what gives that memory back.
    Children {
        /// The `phongvk` binary to start.
        program: PathBuf,
        /// The most scenes one child draws (at least 1).
        scenes_per_process: u32,
    },
}

/// The process's resident set size in KiB (Linux), or 0.
#[must_use]
pub fn resident_kib() -> u64 {
    crate::trace::memory_kib().0
}

/// What every worker shares: the shaders judged, the hazards drawn, and the
/// figures so far.
struct Shared<'a> {
    options: &'a Options,
    /// The precision column of each operation, from the SPIR-V (none relaxed).
    relaxed: Stages,
    replacement: Replacement,
    hazards: Vec<Hazard>,
    /// Per hazard, in [`HAZARDS`] order.
    classes: Mutex<Vec<(Hazard, ClassReport)>>,
    /// Scenes judged, for `progress`.
    done: AtomicUsize,
    progress: &'a (dyn Fn(usize) + Sync),
}

/// What a worker hands back: its validation messages (and proptest's
/// minimal failing scene), and its resident memory early and at the end.
type WorkerOutcome = (Vec<String>, Resident);

/// Runs `options.scenes` randomized scenes; `progress` is called after each
/// with the number judged so far.
pub fn run(options: &Options, progress: &(dyn Fn(usize) + Sync)) -> Result<StressReport> {
    crate::model::implementation::Arithmetic::check_variable()?;
    let jobs = options.jobs.clamp(1, 16);
    let per_job: Vec<u32> = (0..jobs as u32)
        .map(|j| options.scenes / jobs as u32 + u32::from(j < options.scenes % jobs as u32))
        .collect();
    match &options.processes {
        Processes::One => in_process(options, &per_job, progress),
        Processes::Children {
            program,
            scenes_per_process,
        } => process::run(options, program, *scenes_per_process, &per_job, progress),
    }
}

/// Every worker a thread of this process, on its own device, proptest
/// seeded with the seed plus the worker's index.
fn in_process(
    options: &Options,
    per_job: &[u32],
    progress: &(dyn Fn(usize) + Sync),
) -> Result<StressReport> {
    let started = Instant::now();
    let shared = Shared::new(options, progress)?;
    let outcomes: Vec<Result<WorkerOutcome>> = std::thread::scope(|scope| {
        let handles: Vec<_> = per_job
            .iter()
            .enumerate()
            .map(|(job, &cases)| {
                let shared = &shared;
                let seed = [options.seed.wrapping_add(job as u8); 32];
                let tenth = (cases / 10).max(1);
                scope.spawn(move || worker(shared, cases, seed, Some(tenth)))
            })
            .collect();
        joined(handles)
    });
    let mut validation = Vec::new();
    let mut resident = Vec::new();
    for outcome in outcomes {
        let (messages, memory) = outcome?;
        validation.extend(messages);
        resident.push(memory);
    }
    Ok(shared.report(validation, resident, started))
}

/// A worker process's part ([`process`]): `options.scenes` scenes on one
/// device, proptest seeded from the run's seed, the worker and the chunk
/// ([`Chunk::seed`]); its resident memory is sampled after its scene
/// `chunk.sample_at` (where the worker's tenth falls in this chunk) and at
/// its end.
pub fn run_chunk(
    options: &Options,
    chunk: &Chunk,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<StressReport> {
    let started = Instant::now();
    let shared = Shared::new(options, progress)?;
    let (validation, memory) = worker(
        &shared,
        options.scenes,
        chunk.seed(options.seed),
        chunk.sample_at,
    )?;
    Ok(shared.report(validation, vec![memory], started))
}

impl<'a> Shared<'a> {
    fn new(options: &'a Options, progress: &'a (dyn Fn(usize) + Sync)) -> Result<Self> {
        Ok(Shared {
            options,
            relaxed: Stages::of(shaders::MODEL_TAPS_VERT, shaders::MODEL_TAPS_FRAG)?,
            replacement: options
                .unguarded
                .as_deref()
                .map(unguarded::variant)
                .transpose()?,
            hazards: if options.hazards.is_empty() {
                HAZARDS.to_vec()
            } else {
                options.hazards.clone()
            },
            classes: Mutex::new(
                HAZARDS
                    .iter()
                    .map(|&h| (h, ClassReport::default()))
                    .collect::<Vec<_>>(),
            ),
            done: AtomicUsize::new(0),
            progress,
        })
    }

    /// The report of the scenes drawn in this process.
    fn report(
        self,
        validation: Vec<String>,
        resident: Vec<Resident>,
        started: Instant,
    ) -> StressReport {
        let classes = self.classes.into_inner().unwrap_or_default();
        StressReport {
            scenes: classes.iter().map(|(_, c)| c.scenes).sum(),
            classes,
            validation,
            memory: Verdict::of(&resident),
            resident,
            processes: 1,
            scenes_per_process: 0,
            seconds: started.elapsed().as_secs_f64(),
        }
    }
}

/// A worker: its own device, and proptest drawing `cases` scenes from
/// `seed`, each judged and merged into the shared figures; resident memory
/// sampled after scene `sample_at` (if any) and at the end.
fn worker(
    shared: &Shared,
    cases: u32,
    seed: [u8; 32],
    sample_at: Option<u32>,
) -> Result<WorkerOutcome> {
    let options = shared.options;
    let device = Device::new(&options.device, options.validate)?;
    let messages = device.instance.messages();
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            max_shrink_iters: 64,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &seed),
    );
    let early_memory = AtomicU64::new(0);
    let seen = AtomicUsize::new(0);
    // After the first failure proptest only shrinks it: those reruns are not
    // drawn scenes.
    let shrinking = AtomicBool::new(false);
    let result = runner.run(&strategy::cases(shared.hazards.clone()), |case| {
        let mut class = ClassReport::default();
        let outcome = judge::judge(
            &device,
            shared.relaxed,
            shared.replacement,
            &case,
            &mut class,
        );
        let n = seen.fetch_add(1, Ordering::Relaxed) + 1;
        if sample_at.is_some_and(|k| n == k as usize) {
            early_memory.store(resident_kib(), Ordering::Relaxed);
        }
        // Shrinking re-runs failing variants; only the drawn cases count.
        if !shrinking.load(Ordering::Relaxed) {
            if outcome.is_err() {
                shrinking.store(true, Ordering::Relaxed);
            }
            count(shared, &class, outcome.as_ref().err(), &case);
        }
        outcome.map_err(TestCaseError::fail)
    });
    let memory = Resident {
        scenes: cases,
        tenth_kib: early_memory.load(Ordering::Relaxed),
        end_kib: resident_kib(),
    };
    drop(device);
    let mut validation = messages.all();
    if let Err(e) = result {
        validation.push(format!("proptest's minimal failing scene: {e}"));
    }
    Ok((validation, memory))
}

/// Merges one drawn case's figures into its hazard's class and reports the
/// progress.
fn count(shared: &Shared, class: &ClassReport, failure: Option<&String>, case: &StressCase) {
    if let Ok(mut all) = shared.classes.lock() {
        let entry = &mut all
            .iter_mut()
            .find(|(h, _)| *h == case.hazard)
            .expect("every hazard has a class")
            .1;
        entry.merge(class, failure, case);
        // Under the lock, so the counts reach `progress` in order.
        (shared.progress)(shared.done.fetch_add(1, Ordering::Relaxed) + 1);
    }
}

/// Each worker's outcome, in order; a worker's panic as its error. One rule
/// for both ways of running ([`process::run`] too).
fn joined<T>(handles: Vec<std::thread::ScopedJoinHandle<'_, Result<T>>>) -> Vec<Result<T>> {
    handles
        .into_iter()
        .map(|h| {
            h.join()
                .unwrap_or_else(|_| Err(Error::InvalidParameter("a stress worker panicked".into())))
        })
        .collect()
}
