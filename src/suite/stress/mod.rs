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
//! shrinks a failing scene to a minimal one. The device is made once per
//! worker and dropped at the end, so the validation layer's object tracking
//! sees every handle destroyed; the process's resident memory is sampled to
//! show it flat.

use std::sync::{Arc, Mutex};
use std::time::Instant;

use glam::DVec3;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use serde::Serialize;

use crate::codes::color_codes;
use crate::error::{Error, Result};
use crate::lecture::lighting::Mode;
use crate::mesh::Mesh;
use crate::model::params::{Light, LightSpace, Material, Shading, Transfer};
use crate::model::render::{ModelRenderer, Target};
use crate::model::scene::{ModelObject, ModelScene};
use crate::suite::raster_verdict::{check_raster, RasterReport};
use crate::suite::relaxed_precision::Stages;
use crate::transform::{Camera, ModelTransform};
use crate::vulkan::device::Device;
use crate::vulkan::offscreen::{Frame, Pixels};
use crate::vulkan::physical_device::DeviceChoice;
use crate::vulkan::shaders;

/// Side of the square stress images: small, so 10 000 scenes run in minutes.
pub const SIZE: u32 = 32;

/// The hazard a scene is drawn to provoke.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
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

fn case_strategy(hazards: Vec<Hazard>) -> impl Strategy<Value = StressCase> {
    (
        prop::sample::select(hazards),
        prop::sample::select(vec![Shading::Flat, Shading::Gouraud, Shading::Phong]),
        any::<bool>(),
        0u8..3,
        any::<bool>(),
        prop::array::uniform3(-1.0f64..=1.0),
        prop::array::uniform3(-1.0f64..=1.0),
        prop::bool::weighted(0.2),
    )
        .prop_map(
            |(hazard, shading, phong, transfer, two_sided, knobs, direction, exact)| StressCase {
                hazard,
                shading,
                mode: if phong { Mode::Phong } else { Mode::BlinnPhong },
                transfer,
                two_sided,
                knobs,
                direction,
                exact,
            },
        )
}

/// `10^(lo + (hi − lo)·(k + 1)/2)` for a knob k in [−1, 1].
fn log_range(k: f64, lo: f64, hi: f64) -> f64 {
    10f64.powf(lo + (hi - lo) * (k + 1.0) / 2.0)
}

/// A unit direction facing the camera (z ≥ 0.2) from a drawn vector.
fn facing(d: [f64; 3]) -> DVec3 {
    let v = DVec3::new(d[0], d[1], d[2].abs() + 0.2);
    v.normalize()
}

/// The scene of `case`; `variant` 1 is its perturbed twin (the stability
/// check): a light moved by a relative 2⁻²⁰, or an offset scene moved back
/// to the origin.
pub fn scene(case: &StressCase, variant: u8) -> Result<ModelScene> {
    let [k0, k1, k2] = case.knobs;
    let mut mesh = Mesh::uv_sphere(8, 16)?;
    let mut scale = DVec3::ONE;
    let mut rotate = DVec3::ZERO;
    let mut offset = DVec3::ZERO;
    let mut material = Material::lecture();
    let mut light = Light {
        space: LightSpace::World,
        ..Light::lecture()
    };
    light.position = DVec3::new(1.5, 1.0, 1.5).extend(1.0);
    let perturb = 1.0 + 2f64.powi(-20);
    // The camera looks at the object from +Z, or from −Z (`behind`).
    let mut behind = false;
    match case.hazard {
        Hazard::LightAtSurface => {
            // Height above (+) or below (−) the unit sphere, relative to its
            // radius: exactly 0 at a mesh vertex, or 10⁻⁷..10⁻¹.
            let (u, h) = if case.exact {
                let facing_vertices: Vec<DVec3> = mesh
                    .vertices
                    .iter()
                    .map(|v| DVec3::from(glam::Vec3::from(v.position)))
                    .filter(|p| p.z > 0.3)
                    .collect();
                let i = ((k0 + 1.0) / 2.0 * (facing_vertices.len() - 1) as f64) as usize;
                (facing_vertices[i], 0.0)
            } else {
                (
                    facing(case.direction),
                    k0.signum() * log_range(k1, -7.0, -1.0),
                )
            };
            light.position = (u * (1.0 + h)).extend(1.0);
        }
        Hazard::Shininess => {
            material.shininess = if case.exact {
                0.0
            } else {
                log_range(k0, -6.0, 5.0)
            };
            if case.exact && k1 > 0.0 {
                // Shininess 0 where pow's base is exactly 0: a square lit
                // from its front by a grazing light and seen from behind
                // (one-sided), so H·N < 0 < L·N — pow(0, 0) itself.
                mesh = Mesh::grid(4)?;
                behind = true;
                light.position = DVec3::new(1.0, 0.0, 0.05 + 0.1 * (k2 + 1.0)).extend(0.0);
                light.power = 1.0;
                light.attenuation = DVec3::new(1.0, 0.0, 0.0);
            }
        }
        Hazard::Scale => {
            scale = DVec3::new(
                case.direction[0].signum() * log_range(k0, -6.0, 6.0),
                case.direction[1].signum() * log_range(k1, -6.0, 6.0),
                case.direction[2].signum() * log_range(k2, -6.0, 6.0),
            );
            rotate = DVec3::from_array(case.direction) * 180.0;
            // The light keeps its distance in units of the object's size;
            // constant attenuation, so the picture does not fade with it.
            light.attenuation = DVec3::new(1.0, 0.0, 0.0);
            light.power = 1.0;
        }
        Hazard::FarOffset => {
            if variant == 0 {
                offset = DVec3::from_array(case.direction).normalize_or(DVec3::X)
                    * log_range(k0, 3.0, 7.0);
            }
        }
        Hazard::Intensity => {
            let i = log_range(k0, 0.0, 6.0);
            light.diffuse = DVec3::splat(i);
            light.specular = DVec3::splat(i);
            light.ambient = DVec3::splat(log_range(k1, -3.0, 6.0));
            light.power = log_range(k2, 0.0, 6.0);
        }
        Hazard::DegenerateMesh => {
            degrade(&mut mesh, ((k0 + 1.0) * 12.0) as usize, k1);
        }
        Hazard::Grazing => {
            // From +X, tilted by ±10⁻⁸..10⁻²: the terminator runs down the
            // middle of the disc, where N·L is within rounding of 0.
            let tilt = k0.signum() * log_range(k1, -8.0, -2.0);
            light.position = DVec3::new(1.0, 0.0, tilt).extend(0.0);
            light.power = 1.0;
            light.attenuation = DVec3::new(1.0, 0.0, 0.0);
            material.shininess = log_range(k2, 0.0, 2.0);
        }
    }
    if variant == 1 {
        match case.hazard {
            // Its twin is the same scene at the origin (above).
            Hazard::FarOffset => {}
            // The tilt is what grazes.
            Hazard::Grazing => light.position.z *= perturb,
            _ => light.position.x *= perturb,
        }
    }
    let size = scale.abs().max_element();
    let translate = offset;
    if light.position.w != 0.0 {
        // A point light is placed relative to the object: it moves with it
        // and keeps its distance in units of the object's size.
        light.position = (light.position.truncate() * size + translate).extend(1.0);
    }
    let transfer = match case.transfer {
        0 => Transfer::Gamma(2.2),
        1 => Transfer::Srgb,
        _ => Transfer::Linear,
    };
    Ok(ModelScene {
        width: SIZE,
        height: SIZE,
        background: DVec3::ZERO,
        camera: Camera {
            eye: translate + DVec3::new(0.0, 0.0, if behind { -3.0 } else { 3.0 } * size),
            target: translate,
            near: 0.5 * size,
            far: 10.0 * size,
            ..Camera::default()
        },
        lights: vec![light],
        meshes: vec![mesh],
        objects: vec![ModelObject {
            name: format!("{:?}", case.hazard),
            mesh: 0,
            transform: ModelTransform {
                scale,
                rotate_degrees: rotate,
                translate,
            },
            material,
            shading: case.shading,
            mode: case.mode,
            two_sided: case.two_sided,
            cull_back_faces: false,
        }],
        transfer,
        textures: Vec::new(),
        msaa: 1,
    })
}

/// Breaks `count` triangles of `mesh` the ways input meshes come broken:
/// a corner moved onto another (zero area), a vertex normal zeroed, a
/// vertex normal flipped (so the interpolated normal passes through 0).
fn degrade(mesh: &mut Mesh, count: usize, k: f64) {
    let triangles = mesh.indices.len() / 3;
    let start = ((k + 1.0) / 2.0 * triangles as f64) as usize;
    for n in 0..count {
        let t = (start + n * 7) % triangles;
        let [a, b, _] = [0, 1, 2].map(|c| mesh.indices[3 * t + c] as usize);
        match n % 3 {
            0 => mesh.vertices[b].position = mesh.vertices[a].position,
            1 => mesh.vertices[a].normal = [0.0; 3],
            _ => mesh.vertices[a].normal = mesh.vertices[a].normal.map(|x| -x),
        }
    }
}

/// The worst figures of one hazard class.
#[derive(Clone, Debug, Default, Serialize)]
pub struct ClassReport {
    /// Scenes drawn.
    pub scenes: usize,
    /// Scenes that failed a check.
    pub failures: usize,
    /// NaN or ∞ values in float outputs.
    pub non_finite: usize,
    /// Full pixels judged.
    pub full_pixels: usize,
    /// Full pixels where the reference is well-conditioned: every channel's
    /// allowed set at most 3 codes wide.
    pub well_conditioned: usize,
    /// The largest distance, in codes, of the GPU's code from the middle of
    /// its allowed set (the f64 reference's nominal answer) over the
    /// well-conditioned pixels.
    pub worst_error: f64,
    /// The widest allowed set (codes − 1) of a full pixel: the derived bound
    /// at its most ill-conditioned.
    pub widest_bound: u8,
    /// Where that set is and why it is wide (the raster verdict's words).
    pub widest_where: String,
    /// Pixels compared by the stability check.
    pub stable_pixels: usize,
    /// The largest code change between a scene and its perturbed twin on
    /// those pixels.
    pub worst_stability: u8,
    /// The first failure's description.
    pub first_failure: String,
}

/// A whole run.
#[derive(Clone, Debug, Serialize)]
pub struct StressReport {
    /// Scenes tried (proptest's cases, shrinking steps excluded).
    pub scenes: usize,
    /// Per hazard, in [`HAZARDS`] order.
    pub classes: Vec<(Hazard, ClassReport)>,
    /// Validation messages (any fails the run), including handles still
    /// alive when the devices were destroyed.
    pub validation: Vec<String>,
    /// Resident memory (KiB) after the first tenth of the scenes and at the
    /// end, per worker.
    pub resident_kib: Vec<(u64, u64)>,
    /// Wall time.
    pub seconds: f64,
}

impl StressReport {
    /// Whether every scene passed and validation stayed silent.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.validation.is_empty() && self.classes.iter().all(|(_, c)| c.failures == 0)
    }
}

impl std::fmt::Display for StressReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{:<15} {:>6} {:>8} {:>10} {:>11} {:>16} {:>11} {:>10} {:>15}",
            "hazard",
            "scenes",
            "failures",
            "non-finite",
            "full pixels",
            "well-conditioned",
            "worst error",
            "widest set",
            "stability"
        )?;
        // Classes a run was restricted away from (`--hazard`) are left out.
        let drawn = || self.classes.iter().filter(|(_, c)| c.scenes > 0);
        for (hazard, c) in drawn() {
            writeln!(
                f,
                "{:<15} {:>6} {:>8} {:>10} {:>11} {:>9} ({:>3.0} %) {:>5.1} codes {:>4} codes {:>3} codes / {:<6}",
                format!("{hazard:?}"),
                c.scenes,
                c.failures,
                c.non_finite,
                c.full_pixels,
                c.well_conditioned,
                100.0 * c.well_conditioned as f64 / c.full_pixels.max(1) as f64,
                c.worst_error,
                u16::from(c.widest_bound) + 1,
                c.worst_stability,
                c.stable_pixels
            )?;
        }
        writeln!(
            f,
            "failures: every pixel within its allowed set (raster verdict), all float outputs finite, \
             and the stability check; worst error: GPU code to the middle of its set on the \
             well-conditioned pixels; stability: the largest code change under the perturbation / pixels compared"
        )?;
        for (hazard, c) in drawn() {
            writeln!(f, "{hazard:?}: widest set at {}", c.widest_where)?;
            if !c.first_failure.is_empty() {
                writeln!(f, "    first failure: {}", c.first_failure)?;
            }
        }
        writeln!(
            f,
            "{} scenes in {:.1} s; validation messages: {}; resident memory (KiB, after a tenth → end): {:?}",
            self.scenes,
            self.seconds,
            self.validation.len(),
            self.resident_kib
        )
    }
}

/// What [`run`] needs.
#[derive(Clone, Debug)]
pub struct Options {
    /// Scenes to draw in all.
    pub scenes: u32,
    /// The proptest seed (each worker adds its index).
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
    /// (a name from [`shaders::UNGUARDED`]): the suite's self-test.
    pub unguarded: Option<String>,
}

/// The vertex and TAPS fragment SPIR-V of the unguarded variant `name`.
fn unguarded_shaders(name: &str) -> Result<(&'static [u8], &'static [u8])> {
    shaders::UNGUARDED
        .iter()
        .find(|u| u.name == name)
        .map(|u| (u.vertex, u.fragment_taps))
        .ok_or_else(|| {
            Error::InvalidParameter(format!(
                "no unguarded variant {name:?}; there are {}",
                shaders::UNGUARDED
                    .iter()
                    .map(|u| u.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })
}

/// The shaders a run judges: phongvk's own, or an unguarded variant.
type Replacement = Option<(&'static [u8], &'static [u8])>;

/// The process's resident set size in KiB (Linux), or 0.
#[must_use]
pub fn resident_kib() -> u64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<u64>().ok())
        .map_or(0, |pages| pages * 4)
}

/// One render and its verdict.
struct Judged {
    frame: Frame,
    report: RasterReport,
}

fn render_and_judge(
    device: &Arc<Device>,
    relaxed: Stages,
    replacement: Replacement,
    scene: &ModelScene,
) -> Result<Judged> {
    let mut renderer = ModelRenderer::with_shaders(device, scene, Target::Taps, replacement)?;
    let frame = renderer.render()?;
    let codes = color_codes(&frame)?;
    let report = check_raster(
        scene,
        renderer.prepared(),
        &renderer.draw_textures(),
        renderer.raster_setup(1),
        codes,
        relaxed,
        renderer.precision(),
    );
    Ok(Judged { frame, report })
}

/// Renders and judges one case on `device` (its scene and the perturbed
/// twin) with phongvk's shaders (`None`) or an unguarded variant (a name
/// from [`shaders::UNGUARDED`]): the figures, or the failed checks named.
/// The regression tests replay the scenes a run found this way.
pub fn check_case(
    device: &Arc<Device>,
    case: &StressCase,
    unguarded: Option<&str>,
) -> std::result::Result<ClassReport, String> {
    let relaxed = Stages::of(shaders::MODEL_VERT, shaders::MODEL_TAPS_FRAG)
        .map_err(|e| format!("reading the SPIR-V: {e}"))?;
    let replacement = unguarded
        .map(unguarded_shaders)
        .transpose()
        .map_err(|e| e.to_string())?;
    let mut class = ClassReport::default();
    judge(device, relaxed, replacement, case, &mut class)?;
    Ok(class)
}

/// Judges one case; `Err` names the failed check.
fn judge(
    device: &Arc<Device>,
    relaxed: Stages,
    replacement: Replacement,
    case: &StressCase,
    class: &mut ClassReport,
) -> std::result::Result<(), String> {
    let a = scene(case, 0).map_err(|e| format!("scene: {e}"))?;
    let b = scene(case, 1).map_err(|e| format!("perturbed scene: {e}"))?;
    let first =
        render_and_judge(device, relaxed, replacement, &a).map_err(|e| format!("render: {e}"))?;
    let second = render_and_judge(device, relaxed, replacement, &b)
        .map_err(|e| format!("perturbed render: {e}"))?;
    let mut problems = Vec::new();
    for (name, judged) in [("scene", &first), ("perturbed", &second)] {
        let bad: usize = judged
            .frame
            .attachments
            .iter()
            .map(|p| match p {
                Pixels::Float(v) => v.iter().filter(|x| !x.is_finite()).count(),
                Pixels::Unorm8(_) => 0,
            })
            .sum();
        class.non_finite += bad;
        if bad > 0 {
            problems.push(format!("{name}: {bad} non-finite float outputs"));
        }
        if let Some(f) = judged.report.failures.first() {
            problems.push(format!(
                "{name}: {} pixel(s) outside their bound, first {f}",
                judged.report.failures.len()
            ));
        }
    }
    // render_and_judge read these codes already.
    let (ca, cb) = (
        color_codes(&first.frame).unwrap_or_default(),
        color_codes(&second.frame).unwrap_or_default(),
    );
    for (i, set) in first.report.full_sets.iter().enumerate() {
        let Some(set) = set else { continue };
        class.full_pixels += 1;
        if set.iter().all(|(lo, hi)| hi - lo <= 2) {
            class.well_conditioned += 1;
            for (k, &(lo, hi)) in set.iter().enumerate() {
                let middle = (f64::from(lo) + f64::from(hi)) / 2.0;
                class.worst_error = class
                    .worst_error
                    .max((f64::from(ca[4 * i + k]) - middle).abs());
            }
        }
    }
    if first.report.widest_codes.0 >= class.widest_bound {
        class.widest_bound = first.report.widest_codes.0;
        class.widest_where = first.report.widest_codes.1.clone();
    }
    // Coverage must not move: the perturbation touches no geometry (an
    // offset scene's geometry relative to the camera is the same).
    let (ea, eb) = (&first.report.empty_pixels, &second.report.empty_pixels);
    for (i, (sa, sb)) in first
        .report
        .full_sets
        .iter()
        .zip(&second.report.full_sets)
        .enumerate()
    {
        if (sa.is_some() && eb[i]) || (sb.is_some() && ea[i]) {
            problems.push(format!(
                "pixel ({}, {}) is covered in one render and empty in its perturbed twin",
                i as u32 % SIZE,
                i as u32 / SIZE
            ));
            break;
        }
        let (Some(sa), Some(sb)) = (sa, sb) else {
            continue;
        };
        let stable = (0..3).all(|k| {
            let ((la, ha), (lb, hb)) = (sa[k], sb[k]);
            ha - la <= 1 && hb - lb <= 1 && la <= hb && lb <= ha
        });
        if !stable {
            continue;
        }
        class.stable_pixels += 1;
        let change = (0..3)
            .map(|k| ca[4 * i + k].abs_diff(cb[4 * i + k]))
            .max()
            .unwrap_or(0);
        class.worst_stability = class.worst_stability.max(change);
        if change > 1 {
            problems.push(format!(
                "pixel ({}, {}): the reference moved by less than a code, the GPU by {change}",
                i as u32 % SIZE,
                i as u32 / SIZE
            ));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("; "))
    }
}

/// What a worker hands back: its validation messages (and proptest's
/// minimal failing scene), and its resident memory early and at the end.
type WorkerOutcome = (Vec<String>, (u64, u64));

/// Runs `options.scenes` randomized scenes; `progress` is called after each.
pub fn run(options: &Options, progress: &(dyn Fn(usize) + Sync)) -> Result<StressReport> {
    let started = Instant::now();
    let jobs = options.jobs.clamp(1, 16);
    let per_job: Vec<u32> = (0..jobs as u32)
        .map(|j| options.scenes / jobs as u32 + u32::from(j < options.scenes % jobs as u32))
        .collect();
    let classes = Mutex::new(
        HAZARDS
            .iter()
            .map(|&h| (h, ClassReport::default()))
            .collect::<Vec<_>>(),
    );
    let done = std::sync::atomic::AtomicUsize::new(0);
    // The precision column of each operation, from the SPIR-V (none relaxed).
    let relaxed = Stages::of(shaders::MODEL_VERT, shaders::MODEL_TAPS_FRAG)?;
    let replacement: Replacement = options
        .unguarded
        .as_deref()
        .map(unguarded_shaders)
        .transpose()?;
    let hazards = if options.hazards.is_empty() {
        HAZARDS.to_vec()
    } else {
        options.hazards.clone()
    };
    let outcomes: Vec<Result<WorkerOutcome>> = std::thread::scope(|scope| {
        let handles: Vec<_> = per_job
            .iter()
            .enumerate()
            .map(|(job, &cases)| {
                let classes = &classes;
                let done = &done;
                let hazards = &hazards;
                scope.spawn(move || -> Result<WorkerOutcome> {
                    let device = Device::new(&options.device, options.validate)?;
                    let messages = device.instance.messages();
                    let mut runner = TestRunner::new_with_rng(
                        Config {
                            cases,
                            failure_persistence: None,
                            max_shrink_iters: 64,
                            ..Config::default()
                        },
                        TestRng::from_seed(
                            RngAlgorithm::ChaCha,
                            &[options.seed.wrapping_add(job as u8); 32],
                        ),
                    );
                    let early_memory = std::sync::atomic::AtomicU64::new(0);
                    let seen = std::sync::atomic::AtomicUsize::new(0);
                    // After the first failure proptest only shrinks it: those
                    // reruns are not drawn scenes.
                    let shrinking = std::sync::atomic::AtomicBool::new(false);
                    let result = runner.run(&case_strategy(hazards.clone()), |case| {
                        let mut class = ClassReport::default();
                        let outcome = judge(&device, relaxed, replacement, &case, &mut class);
                        let n = seen.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                        if n == (cases as usize / 10).max(1) {
                            early_memory
                                .store(resident_kib(), std::sync::atomic::Ordering::Relaxed);
                        }
                        // Shrinking re-runs failing variants; only the drawn
                        // cases count.
                        if !shrinking.load(std::sync::atomic::Ordering::Relaxed) {
                            if outcome.is_err() {
                                shrinking.store(true, std::sync::atomic::Ordering::Relaxed);
                            }
                            if let Ok(mut all) = classes.lock() {
                                let entry = &mut all
                                    .iter_mut()
                                    .find(|(h, _)| *h == case.hazard)
                                    .expect("every hazard has a class")
                                    .1;
                                merge(entry, &class, outcome.as_ref().err(), &case);
                            }
                            progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
                        }
                        outcome.map_err(TestCaseError::fail)
                    });
                    let memory = (
                        early_memory.load(std::sync::atomic::Ordering::Relaxed),
                        resident_kib(),
                    );
                    drop(device);
                    let mut validation = messages.all();
                    if let Err(e) = result {
                        validation.push(format!("proptest's minimal failing scene: {e}"));
                    }
                    Ok((validation, memory))
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join().unwrap_or_else(|_| {
                    Err(Error::InvalidParameter("a stress worker panicked".into()))
                })
            })
            .collect()
    });
    let mut validation = Vec::new();
    let mut resident = Vec::new();
    for outcome in outcomes {
        let (messages, memory) = outcome?;
        validation.extend(messages);
        resident.push(memory);
    }
    let classes = classes.into_inner().unwrap_or_default();
    Ok(StressReport {
        scenes: classes.iter().map(|(_, c)| c.scenes).sum(),
        classes,
        validation,
        resident_kib: resident,
        seconds: started.elapsed().as_secs_f64(),
    })
}

fn merge(into: &mut ClassReport, one: &ClassReport, failure: Option<&String>, case: &StressCase) {
    into.scenes += 1;
    into.non_finite += one.non_finite;
    into.full_pixels += one.full_pixels;
    into.worst_error = into.worst_error.max(one.worst_error);
    into.well_conditioned += one.well_conditioned;
    if one.widest_bound > into.widest_bound || into.widest_where.is_empty() {
        into.widest_bound = one.widest_bound;
        into.widest_where = format!("{} ({case:?})", one.widest_where);
    }
    into.stable_pixels += one.stable_pixels;
    into.worst_stability = into.worst_stability.max(one.worst_stability);
    if let Some(f) = failure {
        into.failures += 1;
        if into.first_failure.is_empty() {
            into.first_failure = format!("{f} ({case:?})");
        }
    }
}
