//! `phongvk stress`: randomized scenes at the hazards of the lighting formulas.

use std::path::PathBuf;

use clap::Args;

use phongvk::error::{Error, Result};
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
    let options = phongvk::suite::stress::Options {
        scenes: args.scenes,
        seed: args.seed,
        jobs: args.jobs,
        device,
        validate: !args.no_validation,
        hazards,
        unguarded: args.unguarded.clone(),
    };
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
        let json = serde_json::to_vec_pretty(&report)
            .map_err(|e| Error::InvalidParameter(format!("stress report as JSON: {e}")))?;
        phongvk::output::write_bytes(path, &json)?;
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
