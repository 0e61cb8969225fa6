//! The `phongvk` command line. With no arguments it renders the lecture's
//! comparison panels to `lecture.png`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use clap::{Args, Parser, Subcommand, ValueEnum};
use glam::DVec3;

use phongvk::error::{Error, Result};
use phongvk::lecture::lighting::{Lighting, Mode};
use phongvk::mesh::Mesh;
use phongvk::model::params::{Light, Material, Shading, Transfer};
use phongvk::model::render::{ModelRenderer, Target};
use phongvk::model::scene::{ModelObject, ModelScene};
use phongvk::output::{self, FileFormat};
use phongvk::lecture::render::Renderer;
use phongvk::lecture::scene::Scene;
use phongvk::model::scene_file;
use phongvk::trace;
use phongvk::transform::{Camera, ModelTransform};
use phongvk::vulkan::device::Device;
use phongvk::vulkan::instance::Instance;
use phongvk::vulkan::offscreen::{Frame, Pixels};
use phongvk::vulkan::physical_device::{self, DeviceChoice};
use phongvk::vulkan::pipeline::{Outputs, COLOR_FORMAT, FLOAT_FORMAT};

#[derive(Parser)]
#[command(
    name = "phongvk",
    version,
    about = "The lecture's Phong / Blinn-Phong lighting, rendered offscreen on Vulkan (lavapipe by default)"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    global: Global,
}

#[derive(Args)]
struct Global {
    /// Vulkan device: an index from `phongvk devices`, or part of its name (default: lavapipe).
    #[arg(long, global = true, value_name = "NAME|INDEX")]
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
    Render(Box<RenderArgs>),
    /// List the Vulkan devices, with the index `--device` takes.
    Devices,
    /// Steady per-frame render + readback time (median of several frames).
    Bench(BenchArgs),
    /// Run the conformance suite: every case of the catalog against the Rust reference.
    Conformance(ConformanceArgs),
    /// Run the stress suite: randomized scenes at the hazards of the lighting
    /// formulas (lights at the surface, shininess 0..1e5, scales 1e-6..1e6,
    /// offsets to 1e7, intensities to 1e6, degenerate meshes, grazing light),
    /// each judged finite, within its derived bound, and stable.
    Stress(StressArgs),
}

#[derive(Args)]
struct StressArgs {
    /// Scenes to draw (the full run is 10 000; CI runs a few hundred).
    #[arg(long, default_value_t = 10_000)]
    scenes: u32,
    /// The proptest seed: the same seed draws the same scenes.
    #[arg(long, default_value_t = 1)]
    seed: u8,
    /// Workers, each with its own device.
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Run without the validation layer (by default any validation message,
    /// a handle left at exit included, fails the run).
    #[arg(long)]
    no_validation: bool,
    /// Also write the report as JSON here.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Only this hazard (LightAtSurface, Shininess, Scale, FarOffset,
    /// Intensity, DegenerateMesh, Grazing); repeatable.
    #[arg(long)]
    hazard: Vec<String>,
    /// The suite's self-test: judge the shaders with one guard taken out
    /// (UNGUARDED_POW, UNGUARDED_ATTENUATION, UNGUARDED_NEGATIVE); the run
    /// should fail on that guard's hazard.
    #[arg(long, value_name = "NAME")]
    unguarded: Option<String>,
}

#[derive(Clone, Copy, ValueEnum)]
enum ShadingArg {
    Flat,
    Gouraud,
    Phong,
}

#[derive(Clone, Copy, ValueEnum)]
enum ModeArg {
    BlinnPhong,
    Phong,
}

#[derive(Args)]
struct RenderArgs {
    /// A scene file (TOML, see the README): lights, materials, objects, camera.
    /// The mesh, camera, model and lighting flags below are for rendering
    /// without one.
    #[arg(value_name = "SCENE", conflicts_with_all = ["obj", "sphere", "cube"])]
    scene: Option<PathBuf>,
    /// Shading for every object: flat, gouraud or phong. Without a scene file
    /// it renders with the full model (the lecture's light and material).
    #[arg(long, value_enum)]
    shading: Option<ShadingArg>,
    /// An OBJ file (triangulated; normals computed when absent).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["sphere", "cube"])]
    obj: Option<PathBuf>,
    /// Keep the OBJ's own coordinates. By default an OBJ is centred and scaled
    /// into the unit sphere, so any model, in any units, fills the default view.
    #[arg(long, requires = "obj")]
    no_fit: bool,
    /// A UV sphere of radius 1 (the default, 64,128).
    #[arg(long, value_name = "STACKS,SLICES", value_parser = parse_pair)]
    sphere: Option<(u32, u32)>,
    /// The cube [-1, 1]^3 with flat face normals.
    #[arg(long)]
    cube: bool,
    /// Camera position.
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,3", value_parser = parse_vec3)]
    eye: DVec3,
    /// Point the camera looks at.
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,0", value_parser = parse_vec3)]
    target: DVec3,
    /// Up direction.
    #[arg(long, value_name = "X,Y,Z", default_value = "0,1,0", value_parser = parse_vec3)]
    up: DVec3,
    /// Vertical field of view in degrees.
    #[arg(long, value_name = "DEGREES", default_value_t = 45.0, value_parser = parse_finite)]
    fov_y: f64,
    /// Near clip distance.
    #[arg(long, default_value_t = 0.1, value_parser = parse_finite)]
    near: f64,
    /// Far clip distance.
    #[arg(long, default_value_t = 100.0, value_parser = parse_finite)]
    far: f64,
    /// Model scale per axis (non-uniform and negative allowed).
    #[arg(long, value_name = "X,Y,Z", default_value = "1,1,1", value_parser = parse_vec3)]
    scale: DVec3,
    /// Model rotation about Y, in degrees.
    #[arg(long, value_name = "DEGREES", default_value_t = 0.0, value_parser = parse_finite)]
    rotate_y: f64,
    /// Model translation.
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,0", value_parser = parse_vec3)]
    translate: DVec3,
    /// Image width.
    #[arg(long, default_value_t = 1024)]
    width: u32,
    /// Image height.
    #[arg(long, default_value_t = 1024)]
    height: u32,
    /// Specular model (the lecture's `mode`).
    #[arg(long, value_enum, default_value = "blinn-phong")]
    mode: ModeArg,
    /// The lecture's `shininess`.
    #[arg(long, default_value_t = 16.0, value_parser = parse_finite)]
    shininess: f64,
    /// Light position in view space.
    #[arg(long, value_name = "X,Y,Z", default_value = "1,1,1", value_parser = parse_vec3)]
    light_pos: DVec3,
    /// The lecture's `lightPower`.
    #[arg(long, default_value_t = 40.0, value_parser = parse_finite)]
    light_power: f64,
    /// The lecture's `screenGamma`.
    #[arg(long, default_value_t = 2.2, value_parser = parse_finite)]
    gamma: f64,
    /// Clear colour, as stored (0..1 per channel).
    #[arg(long, value_name = "R,G,B", default_value = "0,0,0", value_parser = parse_vec3)]
    background: DVec3,
    /// Output file: .png (8-bit) or .exr (32-bit float of the shader's output).
    /// Default: render.png, or the scene file's name with .png.
    #[arg(long)]
    output: Option<PathBuf>,
    /// Render a turntable of N frames (one full turn of the camera about its
    /// target), written as NAME-0000.png, NAME-0001.png, ...
    #[arg(long, value_name = "N")]
    frames: Option<u32>,
    /// Only frames START..END of the turntable (END excluded), named as in the
    /// whole batch: processes rendering slices write the same files.
    #[arg(long, value_name = "START..END", requires = "frames", value_parser = phongvk::model::batch::parse_range)]
    frame_range: Option<std::ops::Range<u32>>,
    /// PNG compression: fast (the default), default (zlib's) or best.
    #[arg(long, value_enum, default_value = "fast")]
    png_compression: CompressionArg,
    /// Batch: render, wait, encode, one frame at a time (no overlap), for comparison.
    #[arg(long, requires = "frames")]
    sequential: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum CompressionArg {
    Fast,
    Default,
    Best,
}

impl CompressionArg {
    fn level(self) -> output::PngCompression {
        match self {
            CompressionArg::Fast => output::PngCompression::Fast,
            CompressionArg::Default => output::PngCompression::Default,
            CompressionArg::Best => output::PngCompression::Best,
        }
    }
}

#[derive(Args)]
struct ConformanceArgs {
    /// The folder of cases.
    #[arg(long, default_value = "tests/conformance")]
    catalog: PathBuf,
    /// Only cases whose name contains this.
    #[arg(long)]
    filter: Option<String>,
    /// Where the reports (summary.txt, report.json, junit.xml, cases/) go.
    #[arg(long, default_value = "conformance-report")]
    out: PathBuf,
    /// Cases run in parallel.
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Run without the validation layer (by default any validation message fails a case).
    #[arg(long)]
    no_validation: bool,
    /// Instead of the real shaders, run the catalog against each deliberately
    /// wrong shader variant, and fail unless every one is caught by some case.
    #[arg(long)]
    self_test: bool,
    /// Also rerun the catalog in a child process with LP_NUM_THREADS=1 and
    /// require every case to render bit-identically to this run.
    #[arg(long)]
    compare_threads: bool,
    /// Judge your own GLSL port instead of phongvk's shaders: DIR/model.vert
    /// and DIR/model.frag, compiled at run time, keeping the interface of
    /// glsl/model.{vert,frag}. Only the raster verdict applies (no taps).
    #[arg(long, value_name = "DIR")]
    shaders: Option<PathBuf>,
}

#[derive(Args)]
struct BenchArgs {
    /// The short sweep (under a minute on 2 cores), for CI.
    #[arg(long)]
    quick: bool,
    /// Where bench.csv, bench.json, table.txt and bench.png go.
    #[arg(long, default_value = "bench-report")]
    out: PathBuf,
    /// Instead of the sweep: one scene's steady per-frame time (the options below).
    #[arg(long)]
    steady: bool,
    /// --steady: sphere tessellation.
    #[arg(long, value_name = "STACKS,SLICES", default_value = "256,128", value_parser = parse_pair)]
    sphere: (u32, u32),
    /// --steady: image width.
    #[arg(long, default_value_t = 1024)]
    width: u32,
    /// --steady: image height.
    #[arg(long, default_value_t = 1024)]
    height: u32,
    /// --steady: time the default job's lecture panels instead of one sphere.
    #[arg(long)]
    lecture: bool,
    /// --steady: frames to time (after one warm-up frame).
    #[arg(long, default_value_t = 21)]
    frames: u32,
}

fn main() -> ExitCode {
    trace::process_start();
    let cli = Cli::parse();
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

fn run(cli: Cli) -> Result<()> {
    let validate =
        cli.global.validate || std::env::var("PHONGVK_VALIDATION").is_ok_and(|v| v == "1");
    let choice = cli
        .global
        .device
        .as_deref()
        .map(DeviceChoice::parse)
        .unwrap_or_default();
    let messages = match cli.command {
        None => default_job(&choice, validate)?,
        Some(Command::Render(args)) => render(&args, &choice, validate)?,
        Some(Command::Devices) => return devices(),
        Some(Command::Bench(args)) => bench(&args, &choice, validate)?,
        Some(Command::Conformance(args)) => return conformance(&args, choice),
        Some(Command::Stress(args)) => return stress(&args, choice),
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

type Messages = Arc<phongvk::vulkan::validation::Messages>;

fn stress(args: &StressArgs, device: DeviceChoice) -> Result<()> {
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
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(u64::from(args.scenes));
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} scenes, {elapsed} elapsed, ~{eta} left",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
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
        Err(Error::Unsupported(format!(
            "the stress suite failed: {} scene(s), {} validation message(s)",
            report
                .classes
                .iter()
                .map(|(_, c)| c.failures)
                .sum::<usize>(),
            report.validation.len()
        )))
    }
}

fn default_job(choice: &DeviceChoice, validate: bool) -> Result<Messages> {
    let started = Instant::now();
    let path = PathBuf::from("lecture.png");
    let built = Instant::now();
    let scene = Scene::lecture(1024, 1024)?;
    trace::step(
        built,
        "build the lecture scene",
        "3 meshes generated on the CPU",
    );
    let messages = render_scene(&scene, &path, choice, validate)?;
    let shown = std::env::current_dir()
        .map(|d| d.join(&path))
        .unwrap_or(path);
    println!(
        "wrote {} in {:.0} ms",
        shown.display(),
        started.elapsed().as_secs_f64() * 1e3
    );
    Ok(messages)
}

fn render(args: &RenderArgs, choice: &DeviceChoice, validate: bool) -> Result<Messages> {
    let started = Instant::now();
    let output = match (&args.output, &args.scene) {
        (Some(output), _) => output.clone(),
        (None, Some(scene)) => {
            PathBuf::from(scene.file_stem().unwrap_or_default()).with_extension("png")
        }
        (None, None) => PathBuf::from("render.png"),
    };
    // Refuse a bad output name before any work is done.
    FileFormat::from_path(&output)?;
    let shading = args.shading.map(|s| match s {
        ShadingArg::Flat => Shading::Flat,
        ShadingArg::Gouraud => Shading::Gouraud,
        ShadingArg::Phong => Shading::Phong,
    });
    if let Some(path) = &args.scene {
        let mut scene = scene_file::load(path)?;
        if let Some(shading) = shading {
            scene.objects.iter_mut().for_each(|o| o.shading = shading);
        }
        trace::step(started, "read the scene file", path.display());
        if let Some(frames) = args.frames {
            return render_frames(&scene, args, frames, &output, choice, validate);
        }
        let messages = render_model(&scene, &output, choice, validate)?;
        println!(
            "wrote {} in {:.0} ms",
            output.display(),
            started.elapsed().as_secs_f64() * 1e3
        );
        return Ok(messages);
    }
    let mesh = if let Some(path) = &args.obj {
        let mesh = Mesh::load_obj(path)?;
        if args.no_fit {
            mesh
        } else {
            mesh.fitted_to_unit_sphere()
        }
    } else if args.cube {
        Mesh::cube()
    } else {
        let (stacks, slices) = args.sphere.unwrap_or((64, 128));
        Mesh::uv_sphere(stacks, slices)?
    };
    let camera = Camera {
        eye: args.eye,
        target: args.target,
        up: args.up,
        fov_y_degrees: args.fov_y,
        ortho_height: None,
        near: args.near,
        far: args.far,
        infinite_viewer: false,
    };
    let transform = ModelTransform {
        scale: args.scale,
        rotate_degrees: DVec3::new(0.0, args.rotate_y, 0.0),
        translate: args.translate,
    };
    let lighting = Lighting {
        light_pos: args.light_pos,
        light_power: args.light_power,
        shininess: args.shininess,
        screen_gamma: args.gamma,
        mode: match args.mode {
            ModeArg::BlinnPhong => Mode::BlinnPhong,
            ModeArg::Phong => Mode::Phong,
        },
        ..Lighting::default()
    };
    let scene = Scene::single(
        args.width,
        args.height,
        mesh,
        transform,
        camera,
        lighting,
        args.background,
    );
    trace::step(
        started,
        "build the scene",
        format_args!("{} triangles", scene.meshes[0].triangle_count()),
    );
    if let Some(frames) = args.frames {
        // A batch renders with the full model (Phong shading unless asked).
        let model = lecture_as_model(&scene, shading.unwrap_or(Shading::Phong));
        return render_frames(&model, args, frames, &output, choice, validate);
    }
    let messages = match shading {
        None => render_scene(&scene, &output, choice, validate)?,
        Some(shading) => render_model(
            &lecture_as_model(&scene, shading),
            &output,
            choice,
            validate,
        )?,
    };
    println!(
        "wrote {} in {:.0} ms",
        output.display(),
        started.elapsed().as_secs_f64() * 1e3
    );
    Ok(messages)
}

/// `render --frames N`: the turntable, with a progress bar on a terminal.
fn render_frames(
    scene: &ModelScene,
    args: &RenderArgs,
    frames: u32,
    output: &Path,
    choice: &DeviceChoice,
    validate: bool,
) -> Result<Messages> {
    let started = Instant::now();
    let options = phongvk::model::batch::BatchOptions {
        frames,
        range: args.frame_range.clone().unwrap_or(0..frames),
        output: output.to_path_buf(),
        compression: args.png_compression.level(),
        encoders: phongvk::model::batch::default_encoders(),
        pipelining: if args.sequential {
            phongvk::model::batch::Pipelining::Plain
        } else {
            phongvk::model::batch::Pipelining::Overlapped
        },
    };
    phongvk::model::batch::validate(&options)?;
    scene.validate()?;
    let count = options.range.len() as u64;
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(count);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} frames, {per_sec}, ~{eta} left",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let device = Device::new(choice, validate)?;
    let messages = device.instance.messages();
    let report = phongvk::model::batch::render_batch(&device, scene, &options, &|done| {
        if let Some(bar) = &bar {
            bar.set_position(u64::from(done));
        }
    })?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    drop(device);
    println!(
        "wrote {} frames ({} .. {}) in {:.2} s ({:.1} frames/s); {:.0} ms in all",
        report.frames,
        report
            .files
            .first()
            .map(|p| p.display().to_string())
            .unwrap_or_default(),
        report
            .files
            .last()
            .map(|p| p.display().to_string())
            .unwrap_or_default(),
        report.seconds,
        f64::from(report.frames) / report.seconds.max(1e-9),
        started.elapsed().as_secs_f64() * 1e3
    );
    Ok(messages)
}

fn render_scene(
    scene: &Scene,
    path: &Path,
    choice: &DeviceChoice,
    validate: bool,
) -> Result<Messages> {
    let outputs = match FileFormat::from_path(path)? {
        FileFormat::Png => Outputs::Color(COLOR_FORMAT),
        FileFormat::Exr => Outputs::Color(FLOAT_FORMAT),
    };
    scene.validate()?;
    render_to_file(path, choice, validate, |device| {
        let mut renderer = Renderer::new(device, scene, outputs)?;
        let frame = renderer.render(scene)?;
        Ok((frame, Box::new(renderer)))
    })
}

/// Creates the device, lets `render` make a frame (and the objects it used),
/// tears everything down (traced), then writes the file: the one path every
/// render takes from device to disk.
fn render_to_file(
    path: &Path,
    choice: &DeviceChoice,
    validate: bool,
    render: impl FnOnce(&Arc<Device>) -> Result<(Frame, Box<dyn std::any::Any>)>,
) -> Result<Messages> {
    let device = Device::new(choice, validate)?;
    let messages = device.instance.messages();
    let (frame, renderer) = render(&device)?;
    let started = Instant::now();
    drop(renderer);
    drop(device);
    trace::step(
        started,
        "teardown",
        "every object destroyed in reverse creation order",
    );
    write(&frame, path)?;
    Ok(messages)
}

/// A one-object lecture scene as a full-model scene: the lecture's light
/// (at `light_pos`, `light_power / d²`) and red material with its shininess.
fn lecture_as_model(scene: &Scene, shading: Shading) -> ModelScene {
    let panel = &scene.panels[0];
    let l = panel.lighting;
    ModelScene {
        width: scene.width,
        height: scene.height,
        background: scene.background,
        camera: panel.camera,
        lights: vec![Light {
            position: l.light_pos.extend(1.0),
            power: l.light_power,
            ..Light::lecture()
        }],
        meshes: scene.meshes.clone(),
        objects: vec![ModelObject {
            name: "mesh".into(),
            mesh: 0,
            transform: panel.objects[0].transform,
            material: Material {
                shininess: l.shininess,
                ..Material::lecture()
            },
            shading,
            mode: l.mode,
            two_sided: false,
            cull_back_faces: false,
        }],
        transfer: Transfer::Gamma(l.screen_gamma),
        textures: Vec::new(),
        msaa: 1,
    }
}

fn render_model(
    scene: &ModelScene,
    path: &Path,
    choice: &DeviceChoice,
    validate: bool,
) -> Result<Messages> {
    let target = match FileFormat::from_path(path)? {
        FileFormat::Png => Target::Codes,
        FileFormat::Exr => Target::Float,
    };
    scene.validate()?;
    render_to_file(path, choice, validate, |device| {
        let mut renderer = ModelRenderer::new(device, scene, target)?;
        let frame = renderer.render()?;
        Ok((frame, Box::new(renderer)))
    })
}

fn write(frame: &Frame, path: &Path) -> Result<()> {
    let started = Instant::now();
    match frame.attachments.first() {
        Some(Pixels::Unorm8(codes)) => output::write_png(path, frame.width, frame.height, codes)?,
        Some(Pixels::Float(values)) => output::write_exr(path, frame.width, frame.height, values)?,
        None => {
            return Err(Error::InvalidParameter(
                "the frame has no colour attachment".into(),
            ))
        }
    }
    trace::step(started, "encode + write", path.display());
    Ok(())
}

fn conformance(args: &ConformanceArgs, device: DeviceChoice) -> Result<()> {
    let started = Instant::now();
    let options = phongvk::suite::conformance::Options {
        catalog: args.catalog.clone(),
        filter: args.filter.clone(),
        out: args.out.clone(),
        jobs: args.jobs,
        device,
        validate: !args.no_validation,
        shaders: args
            .shaders
            .as_deref()
            .map(phongvk::suite::user_shaders::UserShaders::compile)
            .transpose()?,
    };
    if options.shaders.is_some() && args.self_test {
        return Err(Error::InvalidParameter(
            "--self-test runs phongvk's own mutants; it does not take --shaders".into(),
        ));
    }
    if args.self_test {
        let mutants = phongvk::suite::conformance::self_test(&options)?;
        for m in &mutants {
            println!(
                "{:<28} {:<62} caught by {:>2} case(s){}",
                m.name,
                m.bug,
                m.caught_by.len(),
                m.caught_by
                    .first()
                    .map(|c| format!(", first {c}"))
                    .unwrap_or_default()
            );
            if !m.first_failure.is_empty() {
                println!("    {}", m.first_failure);
            }
            println!(
                "    raster verdict alone (no taps): caught by {} case(s)",
                m.raster_caught_by.len()
            );
        }
        let missed: Vec<&str> = mutants
            .iter()
            .filter(|m| m.caught_by.is_empty())
            .map(|m| m.name.as_str())
            .collect();
        println!(
            "{} of {} mutants caught; {:.1} s",
            mutants.len() - missed.len(),
            mutants.len(),
            started.elapsed().as_secs_f64()
        );
        return if missed.is_empty() {
            Ok(())
        } else {
            Err(Error::InvalidParameter(format!(
                "the suite misses {}",
                missed.join(", ")
            )))
        };
    }
    // On a terminal, a progress bar with the failures so far; in a log
    // (CI), one line per case.
    let total = phongvk::suite::conformance::catalog(&options)?.len();
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(total as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} cases, {elapsed} elapsed, ~{eta} left  {msg}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let failed = std::sync::atomic::AtomicUsize::new(0);
    let progress = |done: usize, total: usize, o: &phongvk::suite::conformance::CaseOutcome| {
        let verdict = if o.passed { "pass" } else { "FAIL" };
        if !o.passed {
            failed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        let line = format!(
            "[{done:>3}/{total}] {verdict} {:<28} {:>7} px  {:.2} s",
            o.name, o.pixels, o.seconds
        );
        match &bar {
            Some(bar) => {
                if !o.passed {
                    bar.println(line);
                }
                bar.set_message(format!(
                    "{} failed; last {}",
                    failed.load(std::sync::atomic::Ordering::Relaxed),
                    o.name
                ));
                bar.inc(1);
            }
            None => eprintln!("{line}"),
        }
    };
    let outcomes = phongvk::suite::conformance::run(&options, &progress)?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    print!("{}", phongvk::suite::conformance::summary(&outcomes));
    if args.compare_threads {
        compare_single_thread(args, &outcomes)?;
    }
    println!(
        "reports in {} (summary.txt, report.json, junit.xml); {:.1} s",
        args.out.display(),
        started.elapsed().as_secs_f64()
    );
    if outcomes.iter().all(|o| o.passed) {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!(
            "{} of {} conformance cases failed",
            outcomes.iter().filter(|o| !o.passed).count(),
            outcomes.len()
        )))
    }
}

/// Runs the same catalog in a child process with one llvmpipe thread and
/// compares every case's frame hash with this run's.
fn compare_single_thread(
    args: &ConformanceArgs,
    outcomes: &[phongvk::suite::conformance::CaseOutcome],
) -> Result<()> {
    let out = args.out.join("single-thread");
    let exe = std::env::current_exe().map_err(|source| Error::Io {
        path: "phongvk".into(),
        source,
    })?;
    let mut child = std::process::Command::new(&exe);
    child
        .args(["conformance", "--jobs", "1", "--catalog"])
        .arg(&args.catalog)
        .arg("--out")
        .arg(&out);
    if let Some(filter) = &args.filter {
        child.args(["--filter", filter]);
    }
    if args.no_validation {
        child.arg("--no-validation");
    }
    if let Some(dir) = &args.shaders {
        child.arg("--shaders").arg(dir);
    }
    let status = child
        .env("LP_NUM_THREADS", "1")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .map_err(|source| Error::Io {
            path: exe.clone(),
            source,
        })?;
    let report = out.join("report.json");
    let text = std::fs::read_to_string(&report).map_err(|source| Error::Io {
        path: report.clone(),
        source,
    })?;
    let single: Vec<serde_json::Value> =
        serde_json::from_str(&text).map_err(|e| Error::Encode {
            path: report.clone(),
            reason: e.to_string(),
        })?;
    let hash_of = |name: &str| {
        single
            .iter()
            .find(|o| o["name"] == name)
            .and_then(|o| o["frame_hash"].as_str().map(str::to_string))
    };
    let differ: Vec<&str> = outcomes
        .iter()
        .filter(|o| hash_of(&o.name).as_deref() != Some(o.frame_hash.as_str()))
        .map(|o| o.name.as_str())
        .collect();
    println!(
        "LP_NUM_THREADS=1 rerun ({}): {} of {} cases bit-identical",
        if status.success() {
            "passed"
        } else {
            "had failures"
        },
        outcomes.len() - differ.len(),
        outcomes.len()
    );
    if differ.is_empty() {
        Ok(())
    } else {
        Err(Error::InvalidParameter(format!(
            "cases render differently with LP_NUM_THREADS=1: {}",
            differ.join(", ")
        )))
    }
}

fn devices() -> Result<()> {
    let instance = Instance::new(false)?;
    let devices = physical_device::enumerate(&instance)?;
    if devices.is_empty() {
        return Err(Error::NoDevice("the loader reports no device".into()));
    }
    for d in &devices {
        let default = if d.is_lavapipe() { "  (default)" } else { "" };
        let unsuitable = d
            .unsuitable_because()
            .map(|r| format!("  unusable: {r}"))
            .unwrap_or_default();
        println!("{d}{default}{unsuitable}");
    }
    Ok(())
}

/// `phongvk bench`: the sweep of run time against error, its table, frontier,
/// CSV, JSON and plot.
fn bench(args: &BenchArgs, choice: &DeviceChoice, validate: bool) -> Result<Messages> {
    if args.steady {
        return bench_steady(args, choice, validate);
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
    let table = phongvk::bench::table(&report);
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
    write("bench.csv", &phongvk::bench::csv(&report))?;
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

fn bench_steady(args: &BenchArgs, choice: &DeviceChoice, validate: bool) -> Result<Messages> {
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

fn parse_finite(s: &str) -> std::result::Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{s:?} is not finite"))
    }
}

fn parse_vec3(s: &str) -> std::result::Result<DVec3, String> {
    let parts: Vec<&str> = s.split(',').collect();
    let [x, y, z] = parts.as_slice() else {
        return Err(format!("{s:?}: expected three numbers X,Y,Z"));
    };
    Ok(DVec3::new(
        parse_finite(x)?,
        parse_finite(y)?,
        parse_finite(z)?,
    ))
}

fn parse_pair(s: &str) -> std::result::Result<(u32, u32), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("{s:?}: expected two integers A,B"))?;
    let int = |t: &str| {
        t.trim()
            .parse::<u32>()
            .map_err(|_| format!("{t:?} is not a non-negative integer"))
    };
    Ok((int(a)?, int(b)?))
}
