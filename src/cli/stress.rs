//! `phongvk stress`: randomized scenes at the hazards of the lighting formulas.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;

use phongvk::error::{Error, Result};
use phongvk::suite::stress::report::StressReport;
use phongvk::suite::stress::{Chunk, Processes};
use phongvk::vulkan::physical_device::DeviceChoice;

use super::progress;

#[derive(Args)]
pub struct StressArgs {
    /// Scenes to draw (the full run is 10 000; CI runs a few hundred).
    #[arg(long, default_value_t = 10_000)]
    pub scenes: u32,
    /// The proptest seed: the same seed draws the same scenes.
    #[arg(long, default_value_t = 1)]
    pub seed: u8,
    /// Workers, each with its own device.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Run without the validation layer (by default any validation message,
    /// a handle left at exit included, fails the run).
    #[arg(long)]
    pub no_validation: bool,
    /// Also write the report as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Only this hazard (LightAtSurface, Shininess, Scale, FarOffset,
    /// Intensity, DegenerateMesh, Grazing); repeatable.
    #[arg(long)]
    pub hazard: Vec<String>,
    /// The suite's self-test: judge the shaders with one guard taken out
    /// (UNGUARDED_POW, UNGUARDED_ATTENUATION, UNGUARDED_NEGATIVE); the run
    /// should fail on that guard's hazard.
    #[arg(long, value_name = "NAME")]
    pub unguarded: Option<String>,
    /// The most scenes one process draws: each worker runs its share as
    /// consecutive child processes of phongvk of at most N scenes, since on
    /// Mesa 22.3's lavapipe under validation a process keeps ~20 KiB of every
    /// scene until it ends. 1000 because a process's memory levels off after
    /// ~500 scenes (125 / 142 / 153 MiB after 100 / 500 / 1000), so a child
    /// of 1000 ends ~7 % above its size at 500. 0: every worker in this one
    /// process.
    #[arg(long, value_name = "N", default_value_t = 1000)]
    pub scenes_per_process: u32,
    /// A worker process's part (the parent starts these): draw --scenes
    /// scenes of worker --job's chunk --chunk and write the report here.
    #[arg(long, hide = true, value_name = "PATH")]
    pub child_json: Option<PathBuf>,
    /// A worker process: the worker whose scenes it draws.
    #[arg(long, hide = true, default_value_t = 0)]
    pub job: usize,
    /// A worker process: which of the worker's children it is.
    #[arg(long, hide = true, default_value_t = 0)]
    pub chunk: u32,
    /// A worker process: sample resident memory after this scene of its own.
    #[arg(long, hide = true)]
    pub sample_at: Option<u32>,
}

pub fn run(args: &StressArgs, device: DeviceChoice) -> Result<()> {
    let hazards = args
        .hazard
        .iter()
        .map(|name| {
            phongvk::suite::stress::Hazard::from_name(name).ok_or_else(|| {
                Error::InvalidParameter(format!(
                    "--hazard {name:?}: not one of {:?}",
                    phongvk::suite::stress::HAZARDS
                ))
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let processes = if args.scenes_per_process == 0 || args.child_json.is_some() {
        Processes::One
    } else {
        Processes::Children {
            program: std::env::current_exe().map_err(|e| {
                Error::Unsupported(format!(
                    "std::env::current_exe, to start the worker processes: {e}"
                ))
            })?,
            scenes_per_process: args.scenes_per_process,
        }
    };
    let options = phongvk::suite::stress::Options {
        scenes: args.scenes,
        seed: args.seed,
        jobs: args.jobs,
        device,
        validate: !args.no_validation,
        hazards,
        unguarded: args.unguarded.clone(),
        processes,
    };
    if let Some(path) = &args.child_json {
        return child(args, &options, path);
    }
    let bar = progress::bar(
        u64::from(args.scenes),
        "{bar:40} {pos}/{len} scenes, {elapsed} elapsed, ~{eta} left",
    );
    let step = (args.scenes / 20).max(1) as usize;
    let progress = |done: usize| match &bar {
        Some(bar) => bar.set_position(done as u64),
        None if done % step == 0 => eprintln!("[{done}/{}] scenes", args.scenes),
        None => {}
    };
    let report = phongvk::suite::stress::run(&options, &progress)?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    print!("{report}");
    for message in report.validation.iter().take(10) {
        eprintln!("validation: {message}");
    }
    if let Some(path) = &args.json {
        write_json(&report, path)?;
    }
    if report.passed() {
        Ok(())
    } else {
        let memory = if report.memory.passed() {
            String::new()
        } else {
            format!("; {}", report.memory)
        };
        Err(Error::Unsupported(format!(
            "the stress suite failed: {} scene(s), {} validation message(s){memory}",
            report
                .classes
                .iter()
                .map(|(_, c)| c.failures)
                .sum::<usize>(),
            report.validation.len()
        )))
    }
}

/// A worker process: its scenes drawn, its count after each printed on
/// stdout for the parent's progress, its report written to `path`. Failed
/// scenes are the report's to tell: only an error (no device, no report
/// written) exits non-zero.
fn child(args: &StressArgs, options: &phongvk::suite::stress::Options, path: &Path) -> Result<()> {
    let chunk = Chunk {
        job: args.job,
        index: args.chunk,
        sample_at: args.sample_at,
    };
    let progress = |done: usize| {
        let mut out = std::io::stdout().lock();
        // A parent that stopped reading loses only the progress.
        let _ = writeln!(out, "{done}").and_then(|()| out.flush());
    };
    let report = phongvk::suite::stress::run_chunk(options, &chunk, &progress)?;
    write_json(&report, path)
}

fn write_json(report: &StressReport, path: &Path) -> Result<()> {
    let json = serde_json::to_vec_pretty(report)
        .map_err(|e| Error::InvalidParameter(format!("stress report as JSON: {e}")))?;
    phongvk::output::write_bytes(path, &json)
}
