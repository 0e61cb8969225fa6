//! `phongvk bench`: run time against error, side by side.
//!
//! Every configuration renders a scene whose exact answer is known — the
//! unit sphere, or a tilted square, lit by the lecture's light and material —
//! and is measured twice:
//!
//! - **time**: steady render + readback, median and range of several frames
//!   after one warm-up frame (lavapipe compiles the shaders at the first
//!   draw); startup (pipelines, upload, first frame) is reported apart. Every
//!   time is also given as a multiple of the **floor**: the same geometry
//!   and vertex shader with a constant-colour fragment shader
//!   (`glsl/constant.frag`), drawing the same faces, the rasterizer's own
//!   cost on this machine. A configuration and its floor are timed side by
//!   side, frame for frame in turn, so the shared
//!   machine's load drifts alike over both and the ratio holds where the
//!   absolute times do not.
//! - **error**: against the ground truth, computed in f64 by casting each
//!   pixel centre's ray at the exact surface and evaluating the model there
//!   ([`crate::reference::model::shade`]) — so tessellation, interpolation
//!   (flat, Gouraud, Phong), MSAA and the GPU's arithmetic all count. Over
//!   the interior pixels (the ray hits the exact surface and the pixel and
//!   its eight neighbours are covered in the image): the largest distance in
//!   8-bit codes from the exact value, the 99th percentile, the share of
//!   pixels more than 1 code off, and the RMSE.
//!
//! The Pareto frontier is taken over the main grid at one resolution: no
//! other configuration there is both faster and at most as wrong (largest
//! error).

pub mod config;
pub mod plan;
pub mod plot;

// For the callers while the rest of this file moves out.
pub use self::config::{lights, scene, Config, Program, Shape};
pub use self::plan::{configurations, Plan, LECTURE_SIZE, LECTURE_TESSELLATION};

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use glam::{DMat4, DVec3, DVec4};
use serde::Serialize;

use crate::codes::color_codes;
use crate::error::{Error, Result};
use crate::lecture::lighting::{Lighting, Mode};
use crate::lecture::render::Renderer;
use crate::lecture::scene::Scene;
use crate::mesh::Mesh;
use crate::model::batch::{self, BatchOptions, Pipelining};
use crate::model::params::{Shading, Transfer};
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene::ModelScene;
use crate::output::PngCompression;
use crate::reference::model::{encode, shade, srgb_encode, FrameU, ObjectU};
use crate::transform::{Camera, ModelTransform};
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::Frame;
use crate::vulkan::pipeline::{Outputs, COLOR_FORMAT};
use crate::vulkan::shaders;

/// Error against the ground truth, in 8-bit codes, over interior pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ErrorStats {
    /// Interior pixels compared.
    pub pixels: usize,
    /// The largest |code − exact·255| over the three channels.
    pub max: f64,
    /// Its 99th percentile.
    pub p99: f64,
    /// The share of pixels more than 1 code off.
    pub over_one: f64,
    /// Root mean square.
    pub rmse: f64,
}

/// One measured configuration.
#[derive(Clone, Debug, Serialize)]
pub struct Measurement {
    /// What was run.
    pub config: Config,
    /// Its label.
    pub label: String,
    /// Pipelines, upload and first frame, ms.
    pub startup_ms: f64,
    /// Steady frame: median, min, max, ms.
    pub median_ms: f64,
    /// Fastest steady frame.
    pub min_ms: f64,
    /// Slowest steady frame.
    pub max_ms: f64,
    /// The floor's median, timed side by side with this configuration.
    pub floor_ms: f64,
    /// `median_ms` over `floor_ms`.
    pub floor_ratio: f64,
    /// Against the ground truth.
    pub error: ErrorStats,
    /// Whether it is on the Pareto frontier of the main grid.
    pub frontier: bool,
}

/// Batch throughput, overlapped against the plain loop, measured side by side.
#[derive(Clone, Debug, Serialize)]
pub struct BatchSpeed {
    /// PNG compression level.
    pub compression: String,
    /// Frames each way.
    pub frames: u32,
    /// Image side.
    pub size: u32,
    /// Seconds for the plain render-then-encode loop (median of the runs).
    pub plain_s: f64,
    /// Seconds for the overlapped batch.
    pub overlapped_s: f64,
    /// plain / overlapped.
    pub speedup: f64,
    /// Seconds for the same frames rendered and read back, two in flight,
    /// with no PNG written: no overlapped batch can be faster.
    pub render_only_s: f64,
    /// CPU seconds (all threads) the plain loop used: the batch's work,
    /// which no schedule on `cores` cores finishes in less than
    /// `plain_cpu_s / cores`.
    pub plain_cpu_s: f64,
    /// Cores the process may use.
    pub cores: usize,
    /// plain / max(render only, plain CPU / cores): about the most
    /// overlapping can gain here (each term is a separate, noisy run).
    pub ceiling: f64,
}

/// Two configurations timed side by side, and how far their images differ.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// What is compared.
    pub what: String,
    /// The first configuration's label.
    pub a: String,
    /// The second's.
    pub b: String,
    /// Their medians, ms.
    pub a_ms: f64,
    /// The second's median, ms.
    pub b_ms: f64,
    /// `a_ms / b_ms`.
    pub ratio: f64,
    /// The largest difference of one channel's code between the two images.
    pub max_code_difference: u8,
    /// Pixels whose codes differ at all.
    pub pixels_differing: usize,
}

/// One of the targets, as this run measured it.
#[derive(Clone, Debug, Serialize)]
pub struct TargetCheck {
    /// The target.
    pub target: String,
    /// What was measured.
    pub measured: String,
    /// Whether the measurement meets the target.
    pub met: bool,
}

/// Everything one `phongvk bench` run measured.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// The device.
    pub device: String,
    /// Every configuration.
    pub measurements: Vec<Measurement>,
    /// Pairs timed side by side.
    pub comparisons: Vec<Comparison>,
    /// Batch throughput, per PNG compression level.
    pub batch: Vec<BatchSpeed>,
    /// The targets, checked against the figures above.
    pub targets: Vec<TargetCheck>,
    /// Wall time of the whole run, s.
    pub seconds: f64,
}

/// The exact encoded colour (0..1 per channel) at every pixel centre whose
/// ray hits the exact surface, row 0 at the top.
pub fn ground_truth(config: &Config) -> Result<Vec<Option<DVec3>>> {
    let mut scene = scene(config)?;
    // The local viewer and every light, culled or not: the exact answer.
    scene.camera.infinite_viewer = false;
    let prepared = scene.prepare_with(false, false)?;
    let f = FrameU::from_block(&prepared.frame);
    let o = ObjectU::from_block(&prepared.draws[0].block);
    let (w, h) = (scene.width, scene.height);
    let view = scene.camera.view();
    let modelview = view * scene.objects[0].transform.matrix();
    let inverse = scene
        .camera
        .projection(f64::from(w) / f64::from(h))
        .inverse();
    let unproject = |x: f64, y: f64, z: f64| {
        let p = inverse * DVec4::new(x, y, z, 1.0);
        p.truncate() / p.w
    };
    let mut out = Vec::with_capacity((w * h) as usize);
    for py in 0..h {
        for px in 0..w {
            let ndc_x = (f64::from(px) + 0.5) / f64::from(w) * 2.0 - 1.0;
            let ndc_y = (f64::from(py) + 0.5) / f64::from(h) * 2.0 - 1.0;
            let (near, far) = (unproject(ndc_x, ndc_y, 0.0), unproject(ndc_x, ndc_y, 1.0));
            let d = (far - near).normalize();
            out.push(hit(config.shape, &modelview, near, d).map(|(p, n)| {
                let (lit, _) = shade(p, n, &o, &f, None);
                let linear = lit.color_linear(o.diffuse_color, DVec3::ONE);
                if config.transfer == Transfer::SrgbTarget {
                    DVec3::from_array(linear.to_array().map(srgb_encode))
                } else {
                    encode(linear, &f)
                }
            }));
        }
    }
    Ok(out)
}

/// Where the ray `origin + t·d` (view space) first meets the exact surface,
/// and the unit normal there.
fn hit(shape: Shape, modelview: &DMat4, origin: DVec3, d: DVec3) -> Option<(DVec3, DVec3)> {
    match shape {
        Shape::Sphere => {
            let c = modelview.transform_point3(DVec3::ZERO);
            let oc = origin - c;
            let b = oc.dot(d);
            let disc = b * b - (oc.length_squared() - 1.0);
            if disc < 0.0 {
                return None;
            }
            let t = -b - disc.sqrt();
            (t > 0.0).then(|| {
                let p = origin + t * d;
                (p, (p - c).normalize())
            })
        }
        Shape::Plane => {
            let c = modelview.transform_point3(DVec3::ZERO);
            let n = modelview.transform_vector3(DVec3::Z).normalize();
            let denom = n.dot(d);
            if denom.abs() < 1e-12 {
                return None;
            }
            let t = n.dot(c - origin) / denom;
            let p = origin + t * d;
            let local = modelview.inverse().transform_point3(p);
            (t > 0.0 && local.x.abs() <= 1.0 && local.y.abs() <= 1.0).then_some((p, n))
        }
    }
}

/// The error of `codes` (RGBA8) against `truth` over the interior pixels.
#[must_use]
pub fn error_stats(
    truth: &[Option<DVec3>],
    codes: &[u8],
    width: u32,
    background: [u8; 3],
) -> ErrorStats {
    let height = (truth.len() / width as usize) as u32;
    let covered = |x: i64, y: i64| {
        if x < 0 || y < 0 || x >= i64::from(width) || y >= i64::from(height) {
            return false;
        }
        let i = (y as usize) * width as usize + x as usize;
        codes[4 * i..4 * i + 3] != background
    };
    let mut errors: Vec<f64> = Vec::new();
    for y in 0..i64::from(height) {
        for x in 0..i64::from(width) {
            let i = (y as usize) * width as usize + x as usize;
            let Some(exact) = truth[i] else { continue };
            let interior = (-1..=1).all(|dy| (-1..=1).all(|dx| covered(x + dx, y + dy)));
            if !interior {
                continue;
            }
            let e = (0..3)
                .map(|k| (f64::from(codes[4 * i + k]) - exact[k].clamp(0.0, 1.0) * 255.0).abs())
                .fold(0.0, f64::max);
            errors.push(e);
        }
    }
    if errors.is_empty() {
        return ErrorStats::default();
    }
    let n = errors.len();
    let rmse = (errors.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt();
    let over_one = errors.iter().filter(|e| **e > 1.0).count() as f64 / n as f64;
    errors.sort_by(f64::total_cmp);
    ErrorStats {
        pixels: n,
        max: errors[n - 1],
        p99: errors[((n - 1) as f64 * 0.99) as usize],
        over_one,
        rmse,
    }
}

/// Renders `config` `runs` times after a warm-up; (startup ms, sorted steady ms, last frame).
/// A configuration's renderer, ready to draw steady frames.
enum Subject {
    /// The lecture program renders a [`Scene`].
    Lecture(Box<(Scene, Renderer)>),
    /// The model program (or the floor) renders its own prepared scene.
    Model(Box<ModelRenderer>),
}

impl Subject {
    /// Builds `config`'s renderer and draws its first frame (lavapipe
    /// compiles the shaders at the first draw); returns it and that startup, ms.
    fn new(device: &Arc<Device>, config: &Config) -> Result<(Self, f64)> {
        let started = Instant::now();
        let mut subject = match config.program {
            Program::Lecture => {
                let scene = Scene::single(
                    config.size,
                    config.size,
                    Mesh::uv_sphere(config.tessellation.0, config.tessellation.1)?,
                    ModelTransform::default(),
                    Camera::default(),
                    Lighting::default(),
                    DVec3::ZERO,
                );
                let renderer = Renderer::new(device, &scene, Outputs::Color(COLOR_FORMAT))?;
                Subject::Lecture(Box::new((scene, renderer)))
            }
            Program::Model | Program::Floor => {
                let scene = scene(config)?;
                let replacement = (config.program == Program::Floor)
                    .then_some((shaders::MODEL_VERT, shaders::CONSTANT_FRAG));
                Subject::Model(Box::new(if config.generic {
                    ModelRenderer::with_shaders_unspecialized(
                        device,
                        &scene,
                        Target::Codes,
                        replacement,
                    )?
                } else {
                    ModelRenderer::with_shaders(device, &scene, Target::Codes, replacement)?
                }))
            }
        };
        subject.frame()?;
        Ok((subject, started.elapsed().as_secs_f64() * 1e3))
    }

    /// Renders one frame and reads it back.
    fn frame(&mut self) -> Result<Frame> {
        match self {
            Subject::Lecture(lecture) => {
                let (scene, renderer) = &mut **lecture;
                renderer.render(scene)
            }
            Subject::Model(renderer) => renderer.render(),
        }
    }
}

/// Times `subjects` side by side: `runs` rounds, each one frame of every
/// subject in turn, so a change of the machine's load falls on all of them
/// alike. Returns each subject's frame times (ms, sorted) and its last frame.
fn side_by_side(subjects: &mut [Subject], runs: usize) -> Result<Vec<(Vec<f64>, Frame)>> {
    let mut times = vec![Vec::with_capacity(runs); subjects.len()];
    let mut frames = Vec::with_capacity(subjects.len());
    for run in 0..runs.max(1) {
        for (i, subject) in subjects.iter_mut().enumerate() {
            let t = Instant::now();
            let frame = subject.frame()?;
            times[i].push(t.elapsed().as_secs_f64() * 1e3);
            if run + 1 == runs.max(1) {
                frames.push(frame);
            }
        }
    }
    Ok(times.into_iter().map(sorted).zip(frames).collect())
}

fn sorted(mut values: Vec<f64>) -> Vec<f64> {
    values.sort_by(f64::total_cmp);
    values
}

fn median(sorted: &[f64]) -> f64 {
    sorted[sorted.len() / 2]
}

/// Times `a` against `b` side by side and compares their images.
fn compare(
    device: &Arc<Device>,
    what: &str,
    (a, b): (&Config, &Config),
    runs: usize,
) -> Result<Comparison> {
    let mut subjects = [Subject::new(device, a)?.0, Subject::new(device, b)?.0];
    let timed = side_by_side(&mut subjects, runs)?;
    let (a_codes, b_codes) = (color_codes(&timed[0].1)?, color_codes(&timed[1].1)?);
    let mut max_code_difference = 0;
    let mut pixels_differing = 0;
    for (p, q) in a_codes.chunks_exact(4).zip(b_codes.chunks_exact(4)) {
        let d = p
            .iter()
            .zip(q)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        max_code_difference = max_code_difference.max(d);
        pixels_differing += usize::from(d > 0);
    }
    let (a_ms, b_ms) = (median(&timed[0].0), median(&timed[1].0));
    Ok(Comparison {
        what: what.to_string(),
        a: a.label(),
        b: b.label(),
        a_ms,
        b_ms,
        ratio: a_ms / b_ms,
        max_code_difference,
        pixels_differing,
    })
}

/// Runs the sweep of `plan` on `device`; `progress(done, total, label)` after each configuration.
pub fn run(
    device: &Arc<Device>,
    plan: Plan,
    scratch: &Path,
    progress: &dyn Fn(usize, usize, &str),
) -> Result<BenchReport> {
    let started = Instant::now();
    let runs = match plan {
        Plan::Quick => 5,
        Plan::Full => 11,
    };
    let configs = configurations(plan);
    let mut truths: Vec<(Config, Vec<Option<DVec3>>)> = Vec::new();
    let mut measurements = Vec::with_capacity(configs.len());
    for (done, config) in configs.iter().enumerate() {
        let (subject, startup_ms) = Subject::new(device, config)?;
        let (floor, _) = Subject::new(device, &config.floor())?;
        let mut timed = side_by_side(&mut [subject, floor], runs)?;
        let (floor_times, _) = timed.pop().expect("two subjects");
        let (times, frame) = timed.pop().expect("two subjects");
        // The truth depends on the surface, the model and the resolution only.
        let truth_key = Config {
            program: Program::Model,
            shading: Shading::Phong,
            tessellation: (0, 0),
            msaa: 1,
            cull: false,
            generic: false,
            infinite_viewer: false,
            ..*config
        };
        if !truths.iter().any(|(c, _)| *c == truth_key) {
            truths.push((truth_key, ground_truth(config)?));
        }
        let truth = &truths
            .iter()
            .find(|(c, _)| *c == truth_key)
            .expect("just added")
            .1;
        let error = error_stats(truth, color_codes(&frame)?, frame.width, [0, 0, 0]);
        let (median_ms, floor_ms) = (median(&times), median(&floor_times));
        measurements.push(Measurement {
            config: *config,
            label: config.label(),
            startup_ms,
            median_ms,
            min_ms: times[0],
            max_ms: times[times.len() - 1],
            floor_ms,
            floor_ratio: median_ms / floor_ms,
            error,
            frontier: false,
        });
        progress(done + 1, configs.len(), &config.label());
    }
    mark_frontier(&mut measurements);
    let comparisons = vec![compare(
        device,
        "light culling: sixteen lights, fourteen of which cannot move a code, against the two that matter",
        (
            &Config {
                lights: 16,
                ..Config::BASE
            },
            &Config {
                lights: 2,
                ..Config::BASE
            },
        ),
        runs * 3,
    )?];
    let frames = match plan {
        Plan::Quick => 20,
        Plan::Full => 100,
    };
    let batch = [PngCompression::Fast, PngCompression::Default]
        .into_iter()
        .map(|level| batch_speed(device, frames, scratch, plan, level))
        .collect::<Result<Vec<_>>>()?;
    let targets = targets(&measurements, &comparisons, &batch);
    Ok(BenchReport {
        device: device.physical.name.clone(),
        measurements,
        comparisons,
        batch,
        targets,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The targets, read off the figures of one run.
#[must_use]
pub fn targets(
    measurements: &[Measurement],
    comparisons: &[Comparison],
    batch: &[BatchSpeed],
) -> Vec<TargetCheck> {
    let mut out = Vec::new();
    if let Some(m) = measurements.iter().find(|m| {
        m.config.program == Program::Lecture
            && m.config.tessellation == LECTURE_TESSELLATION
            && m.config.size == LECTURE_SIZE
    }) {
        out.push(TargetCheck {
            target: format!(
                "the lecture shader at {0}x{0} on a {1}x{2} sphere costs at most 1.3x the floor",
                LECTURE_SIZE, LECTURE_TESSELLATION.1, LECTURE_TESSELLATION.0
            ),
            measured: format!(
                "{:.2} ms against the floor's {:.2} ms: {:.2}x",
                m.median_ms, m.floor_ms, m.floor_ratio
            ),
            met: m.floor_ratio <= 1.3,
        });
    }
    for c in comparisons
        .iter()
        .filter(|c| c.what.starts_with("light culling"))
    {
        out.push(TargetCheck {
            target: "16 lights of which 14 cannot move a code render in at most 1.15x the time of the 2 that matter, images within 1 code".into(),
            measured: format!(
                "{:.2} ms against {:.2} ms: {:.3}x; images differ by at most {} code(s), {} pixel(s)",
                c.a_ms, c.b_ms, c.ratio, c.max_code_difference, c.pixels_differing
            ),
            met: c.ratio <= 1.15 && c.max_code_difference <= 1,
        });
    }
    for b in batch {
        out.push(TargetCheck {
            target: format!(
                "a batch of {} frames at {}x{} to PNG ({} compression) reaches at least 1.7x the plain loop's throughput",
                b.frames, b.size, b.size, b.compression
            ),
            measured: format!(
                "plain {:.2} s, overlapped {:.2} s: {:.2}x (rendering alone, no PNG: {:.2} s; the work: {:.2} CPU s on {} cores; a ceiling of about {:.2}x)",
                b.plain_s, b.overlapped_s, b.speedup, b.render_only_s, b.plain_cpu_s, b.cores, b.ceiling
            ),
            met: b.speedup >= 1.7,
        });
    }
    let best = measurements
        .iter()
        .filter(|m| m.frontier)
        .min_by(|a, b| a.error.max.total_cmp(&b.error.max));
    if let Some(m) = best {
        out.push(TargetCheck {
            target: "the frontier contains a configuration at most 1 code from the ground truth on every interior pixel".into(),
            measured: format!(
                "{}: largest error {:.2} codes over {} interior pixels",
                m.label, m.error.max, m.error.pixels
            ),
            met: m.error.max <= 1.0,
        });
    }
    out
}

/// Whether `c` is a point of the main grid: the sphere, the model with the
/// lecture's light, Blinn–Phong, gamma 2.2, no culling, 512², specialized,
/// any shading, tessellation and MSAA.
#[must_use]
pub fn in_main_grid(c: &Config) -> bool {
    c.shape == Shape::Sphere
        && c.program == Program::Model
        && c.mode == Mode::BlinnPhong
        && c.transfer == Transfer::Gamma(2.2)
        && !c.cull
        && c.size == 512
        && !c.generic
        && c.lights == 1
        && !c.infinite_viewer
}

/// Marks the Pareto frontier of the main grid (sphere, model, Blinn–Phong,
/// gamma 2.2, no culling, 512²): no other point there is faster and at most
/// as wrong.
fn mark_frontier(measurements: &mut [Measurement]) {
    let points: Vec<(usize, f64, f64)> = measurements
        .iter()
        .enumerate()
        .filter(|(_, m)| in_main_grid(&m.config))
        .map(|(i, m)| (i, m.median_ms, m.error.max))
        .collect();
    for &(i, t, e) in &points {
        let dominated = points
            .iter()
            .any(|&(j, t2, e2)| j != i && t2 <= t && e2 <= e && (t2 < t || e2 < e));
        measurements[i].frontier = !dominated;
    }
}

/// Renders `frames` turntable frames at 512² both ways, in the same run,
/// alternating, three times each: medians.
fn batch_speed(
    device: &Arc<Device>,
    frames: u32,
    scratch: &Path,
    plan: Plan,
    compression: PngCompression,
) -> Result<BatchSpeed> {
    let config = Config::BASE;
    let size = config.size;
    let mut scene = scene(&config)?;
    scene.camera.eye = DVec3::new(0.0, 1.0, 3.0);
    std::fs::create_dir_all(scratch).map_err(|source| Error::Io {
        path: scratch.to_path_buf(),
        source,
    })?;
    let encoders = batch::default_encoders();
    let repeats = if plan == Plan::Quick { 1 } else { 3 };
    let (mut plain, mut overlapped, mut render_only) = (Vec::new(), Vec::new(), Vec::new());
    let mut plain_cpu = Vec::new();
    for _ in 0..repeats {
        render_only.push(render_only_seconds(device, &scene, frames)?);
        for pipelining in [Pipelining::Plain, Pipelining::Overlapped] {
            let options = BatchOptions {
                frames,
                range: 0..frames,
                output: scratch.join("batch.png"),
                compression,
                encoders,
                pipelining,
            };
            let cpu = process_cpu_seconds();
            let report = batch::render_batch(device, &scene, &options, &|_| {})?;
            match pipelining {
                Pipelining::Plain => {
                    plain.push(report.seconds);
                    plain_cpu.push(process_cpu_seconds() - cpu);
                }
                Pipelining::Overlapped => overlapped.push(report.seconds),
            }
        }
    }
    let (plain_s, overlapped_s) = (median(&sorted(plain)), median(&sorted(overlapped)));
    let render_only_s = median(&sorted(render_only));
    let plain_cpu_s = median(&sorted(plain_cpu));
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    Ok(BatchSpeed {
        compression: format!("{compression:?}").to_lowercase(),
        frames,
        size,
        plain_s,
        overlapped_s,
        speedup: plain_s / overlapped_s,
        render_only_s,
        plain_cpu_s,
        cores,
        ceiling: plain_s / render_only_s.max(plain_cpu_s / cores as f64),
    })
}

/// CPU seconds this process has used, all threads, user and system
/// (`/proc/self/stat` fields 14 and 15, in the kernel's fixed 100 ticks per
/// second); 0 where it cannot be read.
fn process_cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            // The command name may hold spaces: the fields follow its ')'.
            let fields: Vec<&str> = s.rsplit_once(')')?.1.split_whitespace().collect();
            let ticks = |i: usize| fields.get(i)?.parse::<f64>().ok();
            Some((ticks(11)? + ticks(12)?) / 100.0)
        })
        .unwrap_or(0.0)
}

/// The batch's frames with the batch's renderer, two in flight as the
/// overlapped batch has them, each read back and dropped: its time bounds
/// any overlapped batch from below.
fn render_only_seconds(device: &Arc<Device>, scene: &ModelScene, frames: u32) -> Result<f64> {
    let started = Instant::now();
    let mut renderer = ModelRenderer::for_batch(device, scene, Target::Codes)?;
    batch::render_in_flight(&mut renderer, scene, 0..frames, frames, |_, _| Ok(()))?;
    Ok(started.elapsed().as_secs_f64())
}

/// The table, one line per configuration.
#[must_use]
pub fn table(report: &BenchReport) -> String {
    let mut text = format!(
        "{:<58} {:>9} {:>9} {:>14} {:>7} {:>7} {:>6} {:>7} {:>6} {:>8}\n",
        "configuration",
        "startup",
        "median",
        "range ms",
        "×floor",
        "max",
        "p99",
        ">1 code",
        "rmse",
        "frontier"
    );
    for m in &report.measurements {
        text.push_str(&format!(
            "{:<58} {:>7.1}ms {:>7.2}ms {:>6.2}..{:<6.2} {:>7.2} {:>7.2} {:>6.2} {:>6.2}% {:>6.3} {:>8}\n",
            m.label,
            m.startup_ms,
            m.median_ms,
            m.min_ms,
            m.max_ms,
            m.floor_ratio,
            m.error.max,
            m.error.p99,
            m.error.over_one * 100.0,
            m.error.rmse,
            if m.frontier { "*" } else { "" }
        ));
    }
    for c in &report.comparisons {
        text.push_str(&format!(
            "{}: {} {:.2} ms against {} {:.2} ms, side by side: {:.3}×; images differ by at most {} code(s) ({} pixels)\n",
            c.what, c.a, c.a_ms, c.b, c.b_ms, c.ratio, c.max_code_difference, c.pixels_differing
        ));
    }
    for b in &report.batch {
        text.push_str(&format!(
            "batch of {} frames at {}², PNG compression {}: plain loop {:.2} s, overlapped {:.2} s: {:.2}× the throughput (rendering alone {:.2} s, the plain loop's CPU {:.2} s on {} cores: a ceiling of about {:.2}×)\n",
            b.frames, b.size, b.compression, b.plain_s, b.overlapped_s, b.speedup, b.render_only_s, b.plain_cpu_s, b.cores, b.ceiling
        ));
    }
    text.push_str("targets:\n");
    for t in &report.targets {
        text.push_str(&format!(
            "  [{}] {}: {}\n",
            if t.met { "met" } else { "NOT met" },
            t.target,
            t.measured
        ));
    }
    text
}

/// The CSV file: one row per configuration.
#[must_use]
pub fn csv(report: &BenchReport) -> String {
    let mut text = String::from(
        "label,shape,program,shading,stacks,slices,msaa,mode,transfer,cull,size,startup_ms,median_ms,min_ms,max_ms,floor_ms,floor_ratio,pixels,max_codes,p99_codes,over_one_share,rmse_codes,frontier\n",
    );
    for m in &report.measurements {
        let c = &m.config;
        text.push_str(&format!(
            "{},{:?},{:?},{:?},{},{},{},{:?},{:?},{},{},{:.3},{:.4},{:.4},{:.4},{:.4},{:.4},{},{:.4},{:.4},{:.6},{:.5},{}\n",
            m.label,
            c.shape,
            c.program,
            c.shading,
            c.tessellation.0,
            c.tessellation.1,
            c.msaa,
            c.mode,
            c.transfer,
            c.cull,
            c.size,
            m.startup_ms,
            m.median_ms,
            m.min_ms,
            m.max_ms,
            m.floor_ms,
            m.floor_ratio,
            m.error.pixels,
            m.error.max,
            m.error.p99,
            m.error.over_one,
            m.error.rmse,
            m.frontier
        ));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ground_truth_sees_the_sphere_where_it_is() {
        let config = Config {
            tessellation: (8, 16),
            size: 64,
            ..Config::BASE
        };
        let truth = ground_truth(&config).unwrap();
        // The centre hits, the corner misses; the unit sphere at distance 3
        // with a 45° field of view spans 2·asin(1/3)/45° of the height.
        assert!(truth[32 * 64 + 32].is_some());
        assert!(truth[0].is_none());
        let across = (0..64).filter(|x| truth[32 * 64 + x].is_some()).count() as f64;
        let expected = 64.0 * (1.0f64 / 3.0).asin().tan() / 22.5f64.to_radians().tan();
        assert!((across - expected).abs() <= 2.0, "{across} vs {expected}");
        // The plane: the tilted square covers the centre.
        let plane = ground_truth(&Config {
            shape: Shape::Plane,
            ..config
        })
        .unwrap();
        assert!(plane[32 * 64 + 32].is_some());
    }

    #[test]
    fn error_stats_count_only_interior_pixels() {
        // A 5×5 image, all covered; truth everywhere 0.5 (127.5 codes).
        let truth = vec![Some(DVec3::splat(0.5)); 25];
        let mut codes = vec![127u8; 100];
        for px in codes.chunks_exact_mut(4) {
            px[3] = 255;
        }
        // Only the 3×3 centre is interior; one of them 3 codes off.
        codes[4 * 12] = 130;
        let s = error_stats(&truth, &codes, 5, [0, 0, 0]);
        assert_eq!(s.pixels, 9);
        assert!((s.max - 2.5).abs() < 1e-9);
        assert!((s.over_one - 1.0 / 9.0).abs() < 1e-9);
    }
}
