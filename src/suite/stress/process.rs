//! A worker's share drawn as a sequence of child processes, the way
//! deqp-runner keeps long runs bounded: on Debian 12's lavapipe (Mesa 22.3)
//! under the validation layer a process keeps about 20 KiB of every scene it
//! draws, freed by nothing short of the process's end ([`crate::manual::guards_and_stress`]), so no process draws more than `scenes_per_process`.
//!
//! The parent keeps one thread per worker; each starts `phongvk stress
//! --child-json PATH` (hidden from `--help`) for one chunk of its scenes after
//! another, reads the chunk's progress from the child's stdout (one count a
//! line) and its [`StressReport`] from `PATH`, and merges the reports into
//! one that prints as a run in one process does. A chunk's proptest seed is
//! [`Chunk::seed`]: the same seed, jobs, scenes and chunk size draw the same
//! scenes, but not those of a run in one process (which seeds each worker
//! once and draws on from there).
//!
//! The memory rule ([`super::memory`]) gets, per worker, the resident memory
//! of the child running at a tenth of the worker's scenes (the child samples
//! itself after that scene) and of the last child at its end: the memory
//! the run holds as the user sees it, a process at a time.

use std::ffi::OsString;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use crate::error::{Error, Result};
use crate::vulkan::driver_filter;

use super::memory::{Resident, Verdict};
use super::report::{ClassReport, StressReport};
use super::{Hazard, Options, HAZARDS};

/// Lines of a failed child's stderr its error quotes.
const STDERR_LINES: usize = 15;

/// One child process's place in the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Chunk {
    /// The worker whose scenes it draws.
    pub job: usize,
    /// Which of that worker's children it is, from 0.
    pub index: u32,
    /// Where the worker's tenth falls in this chunk: the child samples its
    /// resident memory after this scene of its own (from 1).
    pub sample_at: Option<u32>,
}

impl Chunk {
    /// The chunk's proptest seed: the run's seed, the worker and the chunk,
    /// each in bytes of its own, so no two chunks of a run (jobs ≤ 16, so the
    /// worker fits a byte) draw from the same stream, and a run repeats.
    #[must_use]
    pub fn seed(&self, seed: u8) -> [u8; 32] {
        let mut bytes = [0u8; 32];
        bytes[0] = seed;
        bytes[1] = self.job as u8;
        bytes[2..6].copy_from_slice(&self.index.to_le_bytes());
        bytes
    }
}

/// A worker's `scenes` cut into chunks of at most `per_process`, with the
/// scene of its tenth (as a run in one process samples it: scene
/// `max(scenes / 10, 1)`) placed in the chunk that draws it.
fn plan(job: usize, scenes: u32, per_process: u32) -> Vec<(Chunk, u32)> {
    let per_process = per_process.max(1);
    let tenth = (scenes / 10).max(1);
    (0..scenes.div_ceil(per_process))
        .map(|index| {
            let first = index * per_process;
            let n = per_process.min(scenes - first);
            let sample_at = (first < tenth && tenth <= first + n).then(|| tenth - first);
            (
                Chunk {
                    job,
                    index,
                    sample_at,
                },
                n,
            )
        })
        .collect()
}

/// What every worker thread of the parent shares.
struct Parent<'a> {
    options: &'a Options,
    program: &'a Path,
    /// Scenes judged by every child so far; under the lock `progress` is
    /// called, so the counts reach it in order.
    done: Mutex<usize>,
    progress: &'a (dyn Fn(usize) + Sync),
    /// A child failed: the other workers start no more.
    failed: AtomicBool,
}

/// What a worker's children drew, merged.
struct WorkerOutcome {
    classes: Vec<(Hazard, ClassReport)>,
    validation: Vec<String>,
    resident: Resident,
    processes: usize,
}

/// Runs each worker's `per_job` scenes as child processes of `program` of
/// at most `per_process` scenes each, and merges their reports.
pub fn run(
    options: &Options,
    program: &Path,
    per_process: u32,
    per_job: &[u32],
    progress: &(dyn Fn(usize) + Sync),
) -> Result<StressReport> {
    let started = Instant::now();
    let parent = Parent {
        options,
        program,
        done: Mutex::new(0),
        progress,
        failed: AtomicBool::new(false),
    };
    let outcomes: Vec<Result<WorkerOutcome>> = std::thread::scope(|scope| {
        let handles: Vec<_> = per_job
            .iter()
            .enumerate()
            .map(|(job, &scenes)| {
                let parent = &parent;
                scope.spawn(move || {
                    let outcome = worker(parent, job, scenes, per_process);
                    if outcome.is_err() {
                        parent.failed.store(true, Ordering::Relaxed);
                    }
                    outcome
                })
            })
            .collect();
        super::joined(handles)
    });
    let mut classes: Vec<(Hazard, ClassReport)> = HAZARDS
        .iter()
        .map(|&h| (h, ClassReport::default()))
        .collect();
    let (mut validation, mut resident, mut processes) = (Vec::new(), Vec::new(), 0);
    for outcome in outcomes {
        let outcome = outcome?;
        combine(&mut classes, &outcome.classes);
        validation.extend(outcome.validation);
        resident.push(outcome.resident);
        processes += outcome.processes;
    }
    Ok(StressReport {
        scenes: classes.iter().map(|(_, c)| c.scenes).sum(),
        classes,
        validation,
        memory: Verdict::of(&resident),
        resident,
        processes,
        scenes_per_process: per_process.max(1),
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// Adds `more`'s classes to `into`'s, hazard by hazard.
fn combine(into: &mut [(Hazard, ClassReport)], more: &[(Hazard, ClassReport)]) {
    for (hazard, class) in more {
        if let Some((_, mine)) = into.iter_mut().find(|(h, _)| h == hazard) {
            mine.combine(class);
        }
    }
}

/// Worker `job`: its `scenes` as one child after another. Its memory
/// samples: the tenth from the child that draws it, the end from the last.
fn worker(parent: &Parent, job: usize, scenes: u32, per_process: u32) -> Result<WorkerOutcome> {
    let mut outcome = WorkerOutcome {
        classes: HAZARDS
            .iter()
            .map(|&h| (h, ClassReport::default()))
            .collect(),
        validation: Vec::new(),
        resident: Resident {
            scenes,
            tenth_kib: 0,
            end_kib: 0,
        },
        processes: 0,
    };
    for (chunk, n) in plan(job, scenes, per_process) {
        if parent.failed.load(Ordering::Relaxed) {
            break;
        }
        let report = child(parent, &chunk, n)?;
        outcome.processes += 1;
        combine(&mut outcome.classes, &report.classes);
        outcome.validation.extend(report.validation);
        let sample = report.resident.first().copied().unwrap_or(Resident {
            scenes: n,
            tenth_kib: 0,
            end_kib: 0,
        });
        if chunk.sample_at.is_some() {
            outcome.resident.tenth_kib = sample.tenth_kib;
        }
        outcome.resident.end_kib = sample.end_kib;
        // A failing scene stops proptest, and so the worker, as it does in
        // one process: what follows is its shrinking, not more scenes.
        if report.classes.iter().any(|(_, c)| c.failures > 0) {
            break;
        }
    }
    Ok(outcome)
}

/// The child's command line after the program: the run's options for
/// `scenes` scenes of `chunk`, its report to `json`.
fn arguments(options: &Options, chunk: &Chunk, scenes: u32, json: &Path) -> Vec<OsString> {
    let mut args: Vec<OsString> = options.device.arguments();
    args.extend([
        "stress".into(),
        "--child-json".into(),
        json.as_os_str().to_owned(),
        "--scenes".into(),
        scenes.to_string().into(),
        "--seed".into(),
        options.seed.to_string().into(),
        "--job".into(),
        chunk.job.to_string().into(),
        "--chunk".into(),
        chunk.index.to_string().into(),
    ]);
    if let Some(k) = chunk.sample_at {
        args.extend(["--sample-at".into(), k.to_string().into()]);
    }
    if !options.validate {
        args.push("--no-validation".into());
    }
    for hazard in &options.hazards {
        args.extend(["--hazard".into(), format!("{hazard:?}").into()]);
    }
    if let Some(name) = &options.unguarded {
        args.extend(["--unguarded".into(), name.into()]);
    }
    args
}

/// Runs one child to its end, forwarding its progress, and reads its
/// report; a child that cannot start, crashes or exits non-zero is an error
/// naming its scenes (worker, chunk, seed), its command line, its exit
/// status and the last lines of its stderr.
fn child(parent: &Parent, chunk: &Chunk, scenes: u32) -> Result<StressReport> {
    let stem = std::env::temp_dir().join(format!(
        "phongvk-stress-{}-job{}-chunk{}",
        std::process::id(),
        chunk.job,
        chunk.index
    ));
    let json = stem.with_extension("json");
    let stderr_path = stem.with_extension("stderr");
    let args = arguments(parent.options, chunk, scenes, &json);
    let what = format!(
        "the stress child for worker {} chunk {} ({scenes} scenes, its proptest seed from \
         --seed {}, the worker and the chunk; rerun: {} {})",
        chunk.job,
        chunk.index,
        parent.options.seed,
        parent.program.display(),
        args.iter()
            .map(|a| a.to_string_lossy())
            .collect::<Vec<_>>()
            .join(" ")
    );
    let io = |path: &Path, what: String| Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(what),
    };
    let stderr = std::fs::File::create(&stderr_path)
        .map_err(|e| io(&stderr_path, format!("creating the stderr of {what}: {e}")))?;
    let mut command = Command::new(parent.program);
    // The filter this process set for itself would reach the child as the
    // user's choice of drivers, and the loader's warnings about the drivers
    // it skips would then be messages that fail the run: the child sets
    // the filter itself, as this process did.
    if let Some((variable, _)) = driver_filter::filter_set() {
        command.env_remove(variable);
    }
    let mut process = command
        .args(&args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(stderr)
        .spawn()
        .map_err(|e| io(parent.program, format!("starting {what}: {e}")))?;
    if let Some(stdout) = process.stdout.take() {
        let mut seen = 0usize;
        for line in BufReader::new(stdout).lines() {
            let Ok(Ok(n)) = line.map(|l| l.trim().parse::<usize>()) else {
                continue;
            };
            if let Ok(mut done) = parent.done.lock() {
                *done += n.saturating_sub(seen);
                (parent.progress)(*done);
            }
            seen = seen.max(n);
        }
    }
    let status = process
        .wait()
        .map_err(|e| io(parent.program, format!("waiting for {what}: {e}")))?;
    let stderr_text = std::fs::read_to_string(&stderr_path).unwrap_or_default();
    let _ = std::fs::remove_file(&stderr_path);
    let written = std::fs::read(&json);
    let _ = std::fs::remove_file(&json);
    if !status.success() {
        let lines: Vec<&str> = stderr_text.lines().collect();
        return Err(io(
            parent.program,
            format!(
                "{what} failed ({status}); the last lines of its stderr:\n{}",
                lines[lines.len().saturating_sub(STDERR_LINES)..].join("\n")
            ),
        ));
    }
    let bytes =
        written.map_err(|e| io(&json, format!("{what} exited 0 but left no report: {e}")))?;
    serde_json::from_slice(&bytes).map_err(|e| {
        io(
            &json,
            format!("the report of {what} is not a stress report: {e}"),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_cover_the_worker_and_hold_its_tenth_once() {
        let chunks = plan(1, 5_000, 1_000);
        assert_eq!(chunks.len(), 5);
        assert_eq!(chunks.iter().map(|(_, n)| n).sum::<u32>(), 5_000);
        // The tenth, scene 500, is scene 500 of the first child.
        let sampled: Vec<_> = chunks.iter().filter_map(|(c, _)| c.sample_at).collect();
        assert_eq!(sampled, vec![500]);
        assert_eq!(chunks[0].0.sample_at, Some(500));
        // 20 scenes in chunks of 15: 15 + 5, the tenth (scene 2) in the first.
        let short = plan(0, 20, 15);
        assert_eq!(
            short.iter().map(|(_, n)| *n).collect::<Vec<_>>(),
            vec![15, 5]
        );
        assert_eq!(short[0].0.sample_at, Some(2));
        // The tenth in a later chunk: 5 000 scenes of 300, scene 500 is
        // scene 200 of the second child.
        let later = plan(0, 5_000, 300);
        assert_eq!(later[1].0.sample_at, Some(200));
        assert!(plan(0, 0, 10).is_empty());
    }

    #[test]
    fn every_chunk_of_a_run_has_its_own_seed() {
        let mut seeds = std::collections::BTreeSet::new();
        for job in 0..16 {
            for index in 0..100 {
                let chunk = Chunk {
                    job,
                    index,
                    sample_at: None,
                };
                assert!(seeds.insert(chunk.seed(1)));
                assert_eq!(chunk.seed(1), chunk.seed(1));
            }
        }
    }
}
