//! The `phongvk` command line: the parser and the dispatch. Each subcommand's
//! arguments and glue live in [`cli`], one file per subcommand (as ripgrep
//! keeps its flags). With no arguments phongvk renders the lecture's
//! comparison panels to `lecture.png`.

use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use phongvk::error::{Error, Result};
use phongvk::trace;
use phongvk::vulkan::physical_device::DeviceChoice;

mod cli;

#[derive(Parser)]
#[command(
    name = "phongvk",
    version,
    about = "The lecture's Phong / Blinn-Phong lighting, rendered offscreen on Vulkan (lavapipe by default)",
    after_help = "Exit status: 0 success; 1 the run failed (bad input, a failed check or case, a \
validation message, an I/O error), with `error: …` naming the file and the reason; 2 the command \
line is wrong (an unknown or contradictory flag, a bad value, a flag that cannot apply beside a \
scene file)."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    global: Global,
}

#[derive(Args)]
struct Global {
    /// Vulkan device: an index from `phongvk devices`, or part of its name (default:
    /// $PHONGVK_DEVICE where set, else lavapipe).
    #[arg(long, global = true, value_name = "NAME|INDEX", value_parser = clap::builder::NonEmptyStringValueParser::new())]
    device: Option<String>,
    /// Enable the Khronos validation layer (also: PHONGVK_VALIDATION=1); any message fails the run.
    #[arg(long, global = true)]
    validate: bool,
    /// Print each Vulkan step as it runs, with its time.
    #[arg(long, global = true)]
    trace: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Render one mesh (the default job renders the lecture panels to lecture.png).
    Render(Box<cli::render::args::RenderArgs>),
    /// List the Vulkan devices, with the index `--device` takes.
    Devices,
    /// What the OBJ reader makes of a file: parts, materials, textures,
    /// counts, bounds and every warning (no rendering, no Vulkan).
    Info(cli::info::InfoArgs),
    /// Run time against error: the sweep, its Pareto frontier, table and plot.
    ///
    /// Shadings, tessellations and sizes, each timed beside its floor and
    /// measured against an f64 ray-cast ground truth; `--steady` times one
    /// scene's frames instead.
    Bench(cli::bench::BenchArgs),
    /// Run the conformance suite: every case of the catalog against the Rust reference.
    Conformance(cli::conformance::ConformanceArgs),
    /// Run the stress suite: randomized scenes at the hazards of the lighting
    /// formulas (lights at the surface, shininess 0..1e5, scales 1e-6..1e6,
    /// offsets to 1e7, intensities to 1e6, degenerate meshes, grazing light),
    /// each judged finite, within its derived bound, and stable.
    Stress(cli::stress::StressArgs),
}

fn main() -> ExitCode {
    trace::process_start();
    let cli = parse();
    // A run on the default device needs lavapipe's driver alone; `devices`
    // lists every one, and a named device (`--device` or PHONGVK_DEVICE)
    // may be any.
    if cli.global.device.is_none()
        && DeviceChoice::variable().is_none()
        && !matches!(cli.command, Some(Command::Devices))
    {
        // SAFETY: no other thread exists yet.
        unsafe { phongvk::vulkan::driver_filter::open_only_lavapipe() };
    }
    if cli.global.trace {
        trace::enable();
    }
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The command line, parsed; clap's own errors and the refusals below exit
/// 2, as a wrong command line does. `render`'s arguments learn which flags
/// were given (not left at their defaults): those override a scene file's
/// values, and the rest must not.
fn parse() -> Cli {
    use clap::{CommandFactory, FromArgMatches};
    let matches = Cli::command().get_matches();
    let mut cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    if let (Some(Command::Render(args)), Some(sub)) =
        (&mut cli.command, matches.subcommand_matches("render"))
    {
        args.given = sub
            .ids()
            .filter(|id| {
                sub.value_source(id.as_str()) == Some(clap::parser::ValueSource::CommandLine)
            })
            .map(|id| id.as_str().to_owned())
            .collect();
        if args.scene.is_some() {
            if let Err(message) = cli::render::beside_scene::check(&args.given) {
                Cli::command()
                    .error(clap::error::ErrorKind::ArgumentConflict, message)
                    .exit();
            }
        }
        if let Err(message) = cli::render::check_flags(args) {
            Cli::command()
                .error(clap::error::ErrorKind::ArgumentConflict, message)
                .exit();
        }
    }
    cli
}

fn run(cli: Cli) -> Result<()> {
    let validate =
        cli.global.validate || std::env::var("PHONGVK_VALIDATION").is_ok_and(|v| v == "1");
    let choice = DeviceChoice::given(cli.global.device.as_deref());
    let messages = match cli.command {
        None => cli::render::default_job(&choice, validate)?,
        Some(Command::Render(args)) if args.list => return cli::info::list(&args),
        Some(Command::Render(args)) => cli::render::run(&args, &choice, validate)?,
        Some(Command::Info(args)) => return cli::info::run(&args),
        Some(Command::Devices) => return cli::devices::run(),
        Some(Command::Bench(args)) => cli::bench::run(&args, &choice, validate)?,
        Some(Command::Conformance(args)) => return cli::conformance::run(&args, choice),
        Some(Command::Stress(args)) => return cli::stress::run(&args, choice),
    };
    let messages = messages.all();
    if !messages.is_empty() {
        return Err(Error::Unsupported(format!(
            "the validation layer reported {} message(s), printed above",
            messages.len()
        )));
    }
    Ok(())
}
