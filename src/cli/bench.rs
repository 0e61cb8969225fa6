//! `phongvk bench`: the sweep of run time against error, one scene's
//! steady frame time, or two whole commands side by side.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use glam::DVec3;

use phongvk::error::{Error, Result};
use phongvk::lecture::lighting::Lighting;
use phongvk::lecture::render::Renderer;
use phongvk::lecture::scene::Scene;
use phongvk::mesh::Mesh;
use phongvk::transform::{Camera, ModelTransform};
use phongvk::vulkan::device::Device;
use phongvk::vulkan::physical_device::DeviceChoice;
use phongvk::vulkan::pipeline::{Outputs, COLOR_FORMAT};

use super::values::parse_pair;
use super::Messages;

#[derive(Args)]
pub struct BenchArgs {
    /// The short sweep (under a minute on 2 cores), for CI.
    #[arg(long)]
    pub quick: bool,
    /// Where bench.csv, bench.json, table.txt and bench.png go (default
    /// bench-report); with --process, where process.json goes (only when given).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Instead of the sweep: one scene's steady per-frame time (the options below).
    #[arg(long)]
    pub steady: bool,
    /// --steady: sphere tessellation.
    #[arg(long, value_name = "STACKS,SLICES", default_value = "256,128", value_parser = parse_pair)]
    pub sphere: (u32, u32),
    /// --steady: image width.
    #[arg(long, default_value_t = 1024)]
    pub width: u32,
    /// --steady: image height.
    #[arg(long, default_value_t = 1024)]
    pub height: u32,
    /// --steady: time the default job's lecture panels instead of one sphere.
    #[arg(long)]
    pub lecture: bool,
    /// --steady: frames to time (after one warm-up frame).
    #[arg(long, default_value_t = 21)]
    pub frames: u32,
    /// Instead of the sweep: whole processes, phongvk with the arguments
    /// after `--` against the --against command, alternating; wall time and
    /// peak RSS, medians and ratios.
    #[arg(long, requires = "against", conflicts_with = "steady")]
    pub process: bool,
    /// --process: the reference, one shell command line (run with sh -c).
    #[arg(long, value_name = "COMMAND", requires = "process")]
    pub against: Option<String>,
    /// Instead of the sweep: every PNG deflate level x row filter timed on
    /// this image (decoded, re-encoded in memory), with its file size.
    #[arg(long, value_name = "FILE.png", conflicts_with_all = ["steady", "process"])]
    pub png: Option<PathBuf>,
    /// --process: timed runs of each command; --png: rounds of every setting.
    #[arg(long, default_value_t = 7)]
    pub runs: usize,
    /// --process: untimed runs of each before them (a cold page cache, a cold
    /// shader cache).
    #[arg(long, default_value_t = 1, requires = "process")]
    pub warmup: usize,
    /// --process: phongvk's arguments, after `--` (e.g. -- render --obj s.obj --output vk.png).
    #[arg(last = true, value_name = "PHONGVK_ARGS")]
    pub command: Vec<std::ffi::OsString>,
}

/// `phongvk bench`: the sweep of run time against error, its table, frontier,
/// CSV, JSON and plot.
pub fn run(args: &BenchArgs, choice: &DeviceChoice, validate: bool) -> Result<Messages> {
    if args.steady {
        return steady(args, choice, validate);
    }
    if args.process {
        return process(args);
    }
    if let Some(file) = &args.png {
        return png(args, file);
    }
    let plan = if args.quick {
        phongvk::bench::Plan::Quick
    } else {
        phongvk::bench::Plan::Full
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("bench-report"));
    let device = Device::new(choice, validate)?;
    let messages = device.instance.messages();
    std::fs::create_dir_all(&out).map_err(|source| Error::Io {
        path: out.clone(),
        source,
    })?;
    let scratch = out.join("batch-frames");
    let progress = |done: usize, total: usize, label: &str| {
        eprintln!("[{done:>3}/{total}] {label}");
    };
    let report = phongvk::bench::run(&device, plan, &scratch, &progress)?;
    // The batch frames were only timed.
    let _ = std::fs::remove_dir_all(&scratch);
    let table = phongvk::bench::report::table(&report);
    print!("{table}");
    let frontier: Vec<&str> = report
        .measurements
        .iter()
        .filter(|m| m.frontier)
        .map(|m| m.label.as_str())
        .collect();
    println!("Pareto frontier (main grid): {}", frontier.join("; "));
    let io = |path: PathBuf| move |source| Error::Io { path, source };
    let write = |name: &str, text: &str| {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(io(path.clone()))
    };
    write("table.txt", &table)?;
    write("bench.csv", &phongvk::bench::report::csv(&report))?;
    let json = serde_json::to_string_pretty(&report).map_err(|e| Error::Encode {
        path: out.join("bench.json"),
        reason: e.to_string(),
    })?;
    write("bench.json", &json)?;
    phongvk::bench::plot::write(&report, &out.join("bench.png"))?;
    println!(
        "{}: {} configurations in {:.1} s; wrote {}/{{table.txt,bench.csv,bench.json,bench.png}}",
        report.device,
        report.measurements.len(),
        report.seconds,
        out.display()
    );
    Ok(messages)
}

/// `--png FILE`: the encoder settings timed on FILE's pixels, the table
/// printed (and `png.json` written with --out).
fn png(args: &BenchArgs, file: &std::path::Path) -> Result<Messages> {
    use phongvk::bench::png_choice;
    let bytes = std::fs::read(file).map_err(|source| Error::Io {
        path: file.to_path_buf(),
        source,
    })?;
    let image = image::load_from_memory(&bytes)
        .map_err(|e| Error::InvalidParameter(format!("{}: cannot decode: {e}", file.display())))?
        .to_rgba8();
    let (width, height) = image.dimensions();
    let timings = png_choice::measure(width, height, image.as_raw(), args.runs, &|done, total| {
        eprintln!("[{done}/{total}] every setting encoded");
    })?;
    println!(
        "{}: {width}x{height}, {} settings, {} rounds, in memory",
        file.display(),
        timings.len(),
        args.runs.max(1)
    );
    print!("{}", png_choice::table(&timings));
    if let Some(dir) = &args.out {
        write_json(dir, "png.json", &timings)?;
    }
    Ok(Messages::default())
}

/// Writes `value` as `dir/name`, pretty JSON, and says so.
fn write_json(dir: &std::path::Path, name: &str, value: &impl serde::Serialize) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let path = dir.join(name);
    let json = serde_json::to_string_pretty(value).map_err(|e| Error::Encode {
        path: path.clone(),
        reason: e.to_string(),
    })?;
    phongvk::output::write_bytes(&path, json.as_bytes())?;
    println!("wrote {}", path.display());
    Ok(())
}

/// `--process`: this binary with the arguments after `--` against the
/// `--against` shell command, each run printed as it ends.
fn process(args: &BenchArgs) -> Result<Messages> {
    use phongvk::bench::process::{compare, Contender, Side};
    if args.command.is_empty() {
        return Err(Error::InvalidParameter(
            "--process needs phongvk's arguments after `--`, e.g. \
             phongvk bench --process --against 'CMD' -- render --obj s.obj --output vk.png"
                .into(),
        ));
    }
    let exe = std::env::current_exe().map_err(|source| Error::Io {
        path: PathBuf::from("/proc/self/exe"),
        source,
    })?;
    let a = Contender::direct(&exe, &args.command);
    let against = args.against.as_deref().unwrap_or_default();
    let b = Contender::shell(against);
    println!("A: {}\nB: {}", a.label, b.label);
    let report = compare(&a, &b, args.runs, args.warmup, &mut |run| {
        println!(
            "run {:>2} {}{}: {:>8.3} s {:>9} KiB",
            run.order,
            match run.side {
                Side::A => "A",
                Side::B => "B",
            },
            if run.warmup { " (warm-up)" } else { "" },
            run.wall_s,
            run.peak_rss_kib
        );
    })?;
    for (name, s) in [("A", &report.a), ("B", &report.b)] {
        println!(
            "{name}: median {:.3} s ({:.3}..{:.3}), peak RSS median {} KiB ({}..{}), {} runs",
            s.wall_median_s,
            s.wall_min_s,
            s.wall_max_s,
            s.rss_median_kib,
            s.rss_min_kib,
            s.rss_max_kib,
            report.runs
        );
    }
    println!(
        "A / B: {:.3}x the wall time, {:.3}x the peak RSS (medians)",
        report.wall_ratio, report.rss_ratio
    );
    if let Some(dir) = &args.out {
        write_json(dir, "process.json", &report)?;
    }
    Ok(Messages::default())
}

fn steady(args: &BenchArgs, choice: &DeviceChoice, validate: bool) -> Result<Messages> {
    let (stacks, slices) = args.sphere;
    let scene = if args.lecture {
        Scene::lecture(args.width, args.height)?
    } else {
        Scene::single(
            args.width,
            args.height,
            Mesh::uv_sphere(stacks, slices)?,
            ModelTransform::default(),
            Camera::default(),
            Lighting::default(),
            DVec3::ZERO,
        )
    };
    let what = if args.lecture {
        "the lecture panels".to_string()
    } else {
        format!("sphere {stacks}x{slices}")
    };
    let ms = |t: Instant| t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let device = Device::new(choice, validate)?;
    let device_ms = ms(t);
    let messages = device.instance.messages();
    let t = Instant::now();
    let mut renderer = Renderer::new(&device, &scene, Outputs::Color(COLOR_FORMAT))?;
    let renderer_ms = ms(t);
    // lavapipe compiles the shaders to machine code at the first draw, so
    // the first frame is timed apart from the steady ones.
    let t = Instant::now();
    renderer.render(&scene)?;
    let first_ms = ms(t);
    let mut times = Vec::with_capacity(args.frames as usize);
    for _ in 0..args.frames.max(1) {
        let t = Instant::now();
        renderer.render(&scene)?;
        times.push(ms(t));
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{}: {what} ({} triangles) at {}x{}\n  \
         steady render+readback: median {:.2} ms (min {:.2}, max {:.2}, {} frames)\n  \
         startup: instance+device {device_ms:.1} ms, attachments+pipeline+upload {renderer_ms:.1} ms, \
         first frame {first_ms:.1} ms",
        device.physical.name,
        scene.meshes.iter().map(Mesh::triangle_count).sum::<usize>(),
        args.width,
        args.height,
        times[times.len() / 2],
        times[0],
        times[times.len() - 1],
        times.len(),
    );
    Ok(messages)
}
