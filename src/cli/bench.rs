//! `phongvk bench`: the sweep of run time against error, or one scene's
//! steady frame time.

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
    /// Where bench.csv, bench.json, table.txt and bench.png go.
    #[arg(long, default_value = "bench-report")]
    pub out: PathBuf,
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
}

/// `phongvk bench`: the sweep of run time against error, its table, frontier,
/// CSV, JSON and plot.
pub fn run(args: &BenchArgs, choice: &DeviceChoice, validate: bool) -> Result<Messages> {
    if args.steady {
        return steady(args, choice, validate);
    }
    let plan = if args.quick {
        phongvk::bench::Plan::Quick
    } else {
        phongvk::bench::Plan::Full
    };
    let device = Device::new(choice, validate)?;
    let messages = device.instance.messages();
    std::fs::create_dir_all(&args.out).map_err(|source| Error::Io {
        path: args.out.clone(),
        source,
    })?;
    let scratch = args.out.join("batch-frames");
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
        let path = args.out.join(name);
        std::fs::write(&path, text).map_err(io(path.clone()))
    };
    write("table.txt", &table)?;
    write("bench.csv", &phongvk::bench::report::csv(&report))?;
    let json = serde_json::to_string_pretty(&report).map_err(|e| Error::Encode {
        path: args.out.join("bench.json"),
        reason: e.to_string(),
    })?;
    write("bench.json", &json)?;
    phongvk::bench::plot::write(&report, &args.out.join("bench.png"))?;
    println!(
        "{}: {} configurations in {:.1} s; wrote {}/{{table.txt,bench.csv,bench.json,bench.png}}",
        report.device,
        report.measurements.len(),
        report.seconds,
        args.out.display()
    );
    Ok(messages)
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
