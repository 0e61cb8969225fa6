//! `phongvk render` and the default job: a scene file, an OBJ, a sphere or a
//! cube to a PNG or EXR, one frame or a turntable batch.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use clap::{Args, ValueEnum};
use glam::DVec3;

use phongvk::error::{Error, Result};
use phongvk::lecture::lighting::{Lighting, Mode};
use phongvk::lecture::render::Renderer;
use phongvk::lecture::scene::Scene;
use phongvk::mesh::{read_obj, Materials, Mesh, ObjFile};
use phongvk::model::alpha::Alpha;
use phongvk::model::coverage;
use phongvk::model::framing;
use phongvk::model::mtl_material::from_mtl;
use phongvk::model::params::{Light, Material, Shading, Transfer};
use phongvk::model::render::{ModelRenderer, Target};
use phongvk::model::scene::{ModelObject, ModelScene};
use phongvk::model::scene_file;
use phongvk::output::{self, FileFormat};
use phongvk::trace;
use phongvk::transform::{Camera, ModelTransform};
use phongvk::vulkan::device::Device;
use phongvk::vulkan::offscreen::{Frame, Pixels};
use phongvk::vulkan::physical_device::DeviceChoice;
use phongvk::vulkan::pipeline::{Outputs, COLOR_FORMAT};
use phongvk::warning::Warnings;

use super::progress;
use super::values::{parse_finite, parse_pair, parse_vec3};
use super::Messages;

#[derive(Clone, Copy, ValueEnum)]
pub enum ShadingArg {
    Flat,
    Gouraud,
    Phong,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MaterialArg {
    File,
    Lecture,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum ModeArg {
    BlinnPhong,
    Phong,
}

/// `--alpha`: what the alpha channel holds.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AlphaArg {
    /// 1 everywhere, the background drawn (the default).
    Opaque,
    /// A transparent background; alpha the fraction of each pixel covered.
    Coverage,
}

impl AlphaArg {
    /// The scene's value it sets.
    #[must_use]
    pub fn alpha(self) -> Alpha {
        match self {
            AlphaArg::Opaque => Alpha::Opaque,
            AlphaArg::Coverage => Alpha::Coverage,
        }
    }
}

/// `--transfer`: how the linear colour becomes the stored value.
#[derive(Clone, Copy, ValueEnum)]
pub enum TransferArg {
    /// The lecture's `pow(c, 1/gamma)` (`--gamma`, or the scene's).
    Gamma,
    /// The exact sRGB curve, in the shader.
    Srgb,
    /// An `_SRGB` target that encodes on store.
    SrgbTarget,
    /// No encoding (for EXR).
    Linear,
}

#[derive(Args)]
#[command(
    after_help = "Beside a scene file, these flags override the scene's value: --width, \
--height, --eye, --target, --up, --fov-y, --near, --far, --background, --shading, --mode, --msaa, \
--transfer, --gamma (the gamma of the gamma transfer), --alpha. The flags that build a render \
without a scene (--obj, --sphere, --cube and their --scale, --rotate-y, --translate, --shininess, \
--light-pos, --light-power) are refused beside one."
)]
pub struct RenderArgs {
    /// A scene file (TOML, see the README): lights, materials, objects, camera.
    /// The mesh, camera, model and lighting flags below are for rendering
    /// without one.
    #[arg(value_name = "SCENE", conflicts_with_all = ["obj", "sphere", "cube"])]
    pub scene: Option<PathBuf>,
    /// Shading for every object: flat, gouraud or phong. Without a scene file
    /// it renders with the full model (the lecture's light and material).
    #[arg(long, value_enum)]
    pub shading: Option<ShadingArg>,
    /// An OBJ file (triangulated; normals computed when absent).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["sphere", "cube"])]
    pub obj: Option<PathBuf>,
    /// Keep the OBJ's own coordinates. By default an OBJ is centred and scaled
    /// into the unit sphere, and (without --eye) the camera moved along its
    /// view direction until the model fills the frame with a 5 % margin.
    #[arg(long, requires = "obj")]
    pub no_fit: bool,
    /// The OBJ's materials: `file` (its MTL materials and textures, drawn
    /// with the full model; the lecture's material where it has none) or
    /// `lecture` (the lecture's red plastic everywhere, the lecture program).
    #[arg(long, value_enum, default_value = "file", requires = "obj")]
    pub material: MaterialArg,
    /// Print what was read from the OBJ (parts, materials, textures, counts,
    /// bounds, warnings) and render nothing; the same as `phongvk info FILE`.
    #[arg(long, requires = "obj")]
    pub list: bool,
    /// Turn every warning (a repaired file, an image with nothing in it) into
    /// an error: exit 1, and write no image.
    #[arg(long)]
    pub strict: bool,
    /// A UV sphere of radius 1 (the default, 64,128).
    #[arg(long, value_name = "STACKS,SLICES", value_parser = parse_pair)]
    pub sphere: Option<(u32, u32)>,
    /// The cube [-1, 1]^3 with flat face normals.
    #[arg(long, conflicts_with = "sphere")]
    pub cube: bool,
    /// Camera position (default 0,0,3; a fitted OBJ moves the camera along
    /// this direction until it fills the frame, unless --eye is given).
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", value_parser = parse_vec3)]
    pub eye: Option<DVec3>,
    /// Point the camera looks at.
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", default_value = "0,0,0", value_parser = parse_vec3)]
    pub target: DVec3,
    /// Up direction.
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", default_value = "0,1,0", value_parser = parse_vec3)]
    pub up: DVec3,
    /// Vertical field of view in degrees.
    #[arg(long, allow_hyphen_values = true, value_name = "DEGREES", default_value_t = 45.0, value_parser = parse_finite)]
    pub fov_y: f64,
    /// Near clip distance.
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.1, value_parser = parse_finite)]
    pub near: f64,
    /// Far clip distance.
    #[arg(long, allow_hyphen_values = true, default_value_t = 100.0, value_parser = parse_finite)]
    pub far: f64,
    /// Model scale per axis (non-uniform and negative allowed).
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", default_value = "1,1,1", value_parser = parse_vec3)]
    pub scale: DVec3,
    /// Model rotation about Y, in degrees.
    #[arg(long, allow_hyphen_values = true, value_name = "DEGREES", default_value_t = 0.0, value_parser = parse_finite)]
    pub rotate_y: f64,
    /// Model translation.
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", default_value = "0,0,0", value_parser = parse_vec3)]
    pub translate: DVec3,
    /// Image width.
    #[arg(long, default_value_t = 1024)]
    pub width: u32,
    /// Image height.
    #[arg(long, default_value_t = 1024)]
    pub height: u32,
    /// Specular model (the lecture's `mode`).
    #[arg(long, value_enum, default_value = "blinn-phong")]
    pub mode: ModeArg,
    /// The lecture's `shininess`.
    #[arg(long, allow_hyphen_values = true, default_value_t = 16.0, value_parser = parse_finite)]
    pub shininess: f64,
    /// Light position in view space.
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z", default_value = "1,1,1", value_parser = parse_vec3)]
    pub light_pos: DVec3,
    /// The lecture's `lightPower`.
    #[arg(long, allow_hyphen_values = true, default_value_t = 40.0, value_parser = parse_finite)]
    pub light_power: f64,
    /// The lecture's `screenGamma`.
    #[arg(long, allow_hyphen_values = true, default_value_t = 2.2, value_parser = parse_finite)]
    pub gamma: f64,
    /// Clear colour, as stored (0..1 per channel); refused beside
    /// `--alpha coverage`, whose background is transparent.
    #[arg(long, allow_hyphen_values = true, value_name = "R,G,B", default_value = "0,0,0", value_parser = parse_vec3)]
    pub background: DVec3,
    /// Output file: .png (8-bit) or .exr (32-bit float of the shader's output).
    /// Default: render.png, or the scene file's name with .png.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Render a turntable of N frames (one full turn of the camera about its
    /// target), written as NAME-0000.png, NAME-0001.png, ...
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Only frames START..END of the turntable (END excluded), named as in the
    /// whole batch: processes rendering slices write the same files.
    #[arg(long, value_name = "START..END", requires = "frames", value_parser = phongvk::model::batch::parse_range)]
    pub frame_range: Option<std::ops::Range<u32>>,
    /// PNG compression of the image or of each frame: fast (the default: fdeflate, Paeth rows), default (zlib's) or best.
    #[arg(long, value_enum, default_value = "fast")]
    pub png_compression: CompressionArg,
    /// Batch: render, wait, encode, one frame at a time (no overlap), for comparison.
    #[arg(long, requires = "frames")]
    pub sequential: bool,
    /// Render SCENE (a scene file or a conformance case) with your own port
    /// of the shaders instead of phongvk's, as `phongvk conformance
    /// --shaders DIR` judges it: DIR/model.{vert,frag} or
    /// DIR/lecture.{vert,frag} (README, "Testing your own shaders"). One PNG.
    #[arg(
        long,
        value_name = "DIR",
        requires = "scene",
        conflicts_with = "frames"
    )]
    pub shaders: Option<PathBuf>,
    /// Beside a scene file: samples per pixel, 1 or 4 (`[output] msaa`).
    #[arg(long, value_name = "N", requires = "scene")]
    pub msaa: Option<u32>,
    /// Beside a scene file: the output transfer (`[output] transfer`).
    #[arg(long, value_enum, requires = "scene")]
    pub transfer: Option<TransferArg>,
    /// What the alpha channel holds (`[output] alpha`): `opaque`, alpha 1
    /// and the background drawn (the default), or `coverage`, a transparent
    /// background and alpha the fraction of each pixel covered (of its
    /// samples, with --msaa 4). A PNG stores it straight (an edge keeps its
    /// own colour), an EXR premultiplied, as OpenEXR does. A batch's frames too.
    #[arg(long, value_enum)]
    pub alpha: Option<AlphaArg>,
    /// The ids of the flags given on the command line (filled by `main`
    /// from clap's matches): what overrides a scene's value, since a flag
    /// left at its default must not.
    #[arg(skip)]
    pub given: Vec<String>,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum CompressionArg {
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

/// The default job: the lecture's comparison panels to `./lecture.png`.
pub fn default_job(choice: &DeviceChoice, validate: bool) -> Result<Messages> {
    let started = Instant::now();
    let path = PathBuf::from("lecture.png");
    let built = Instant::now();
    let scene = Scene::lecture(1024, 1024)?;
    trace::step(
        built,
        "build the lecture scene",
        "3 meshes generated on the CPU",
    );
    scene.validate()?;
    // `render_scene`'s path to disk, with one step more: once the frame is
    // read back, each panel's caption is drawn into its codes, so the GPU
    // and the cross-check never see the captions, and only this picture has
    // them.
    let job = Job {
        output: &path,
        strict: false,
        compression: output::PngCompression::Fast,
    };
    // The panels always show their spheres: nothing to explain.
    let device = Device::for_rendering(choice, validate)?;
    let messages = render_to_file(
        &job,
        &path,
        // The lecture's shader ends in `pow(c, 1/screenGamma)`: 2.2 in
        // every panel of the default job.
        (
            output::PngColour::Gamma(
                scene
                    .panels
                    .first()
                    .map_or(2.2, |p| p.lighting.screen_gamma),
            ),
            Alpha::Opaque,
        ),
        None::<&dyn Fn() -> ModelScene>,
        device,
        |device| {
            let mut renderer = Renderer::new(device, &scene, Outputs::Color(COLOR_FORMAT))?;
            let mut frame = renderer.render(&scene)?;
            let captioned = Instant::now();
            phongvk::lecture::caption::draw_labels(&scene, &mut frame)?;
            trace::step(
                captioned,
                "draw the captions",
                "each panel's label, on the CPU into the read-back codes",
            );
            Ok((frame, Box::new(renderer)))
        },
    )?;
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

/// `phongvk render`: a scene file with the full model, an OBJ with its own
/// materials (the full model) or the lecture's (the lecture program), or the
/// flags' sphere or cube with the lecture program (`--shading` switches to
/// the full model). Warnings go to stderr before the render, one line each;
/// with `--strict` the first is the error.
pub fn run(args: &RenderArgs, choice: &DeviceChoice, validate: bool) -> Result<Messages> {
    let started = Instant::now();
    let output = match (&args.output, &args.scene) {
        (Some(output), _) => output.clone(),
        // The whole stem: `shot.v1.toml` writes `shot.v1.png`, not `shot.png`
        // (`with_extension` would take `.v1` for the extension).
        (None, Some(scene)) => {
            let mut name = scene.file_stem().unwrap_or_default().to_os_string();
            name.push(".png");
            PathBuf::from(name)
        }
        (None, None) => PathBuf::from("render.png"),
    };
    // Refuse a bad output name, or a folder that cannot take the file,
    // before any work is done.
    FileFormat::from_path(&output)?;
    output::check_output_dir(&output)?;
    let shading = args.shading.map(|s| match s {
        ShadingArg::Flat => Shading::Flat,
        ShadingArg::Gouraud => Shading::Gouraud,
        ShadingArg::Phong => Shading::Phong,
    });
    let job = Job {
        output: &output,
        strict: args.strict,
        compression: args.png_compression.level(),
    };
    if let Some(path) = &args.scene {
        // The instance and device need nothing of the scene: they are made
        // on a second thread while this one reads the file and its textures.
        let (loaded, device) = std::thread::scope(|scope| {
            let device = scope.spawn(|| Device::for_rendering(choice, validate));
            (scene_file::load_with_warnings(path), joined(device))
        });
        let (mut scene, mut warnings) = loaded?;
        let device = device?;
        let set_aside = super::beside_scene::apply(&mut scene, args)
            .map_err(|reason| Error::InvalidParameter(format!("{}: {reason}", path.display())))?;
        for what in set_aside {
            warnings.push(path, None, what);
        }
        trace::step(started, "read the scene file", path.display());
        report(&warnings, args.strict)?;
        report(&camera_warnings(&scene, path), args.strict)?;
        if let Some(frames) = args.frames {
            return render_frames(&scene, args, frames, &job, path, device);
        }
        let messages = match &args.shaders {
            Some(dir) => render_port(&scene, &job, path, device, dir)?,
            None => render_model(&scene, &job, path, device)?,
        };
        println!(
            "wrote {} in {:.0} ms",
            output.display(),
            started.elapsed().as_secs_f64() * 1e3
        );
        return Ok(messages);
    }
    let mut warnings = Warnings::new();
    // One image of the lecture program (no `--shading`, no batch): its
    // pipeline can be made before the mesh is known.
    // An EXR holds scene-linear values, which the lecture's shader (its
    // gamma is in the shader) cannot write: the full model draws it, with
    // no transfer (`render_model`).
    // Coverage alpha is the full model's too: the lecture program clears
    // to its background, opaque.
    let alpha = args.alpha.map_or(Alpha::Opaque, AlphaArg::alpha);
    let program = match (args.frames, shading, FileFormat::from_path(&output)?, alpha) {
        (None, None, FileFormat::Png, Alpha::Opaque) => Some(Outputs::Color(COLOR_FORMAT)),
        _ => None,
    };
    // Reading and preparing an OBJ is most of a one-image run, and none of
    // the Vulkan setup needs the mesh: the instance, the device, the lecture
    // program and lavapipe's compile of its shaders (`Renderer::prime`) are
    // made on a second thread meanwhile. The file's errors come first.
    let (built, ready) = std::thread::scope(|scope| {
        let ready = scope.spawn(|| prepare(choice, validate, args, program));
        (flag_scene(args, &mut warnings), joined(ready))
    });
    let (scene, file_scene) = built?;
    let (device, program) = ready?;
    give_back_freed_memory();
    let about = args.obj.clone().unwrap_or_else(|| output.clone());
    trace::step(
        started,
        "build the scene",
        format_args!("{} triangles", scene.meshes[0].triangle_count()),
    );
    report(&warnings, args.strict)?;
    // An OBJ with its own materials is a full-model scene from the start.
    let model = file_scene.map(|mut m| {
        if let Some(shading) = shading {
            m.objects.iter_mut().for_each(|o| o.shading = shading);
        }
        m
    });
    let shading = shading.unwrap_or(Shading::Phong);
    let messages = match (model, program) {
        (None, Some(program)) => {
            // The lecture program draws `scene`; its full-model twin (for the
            // camera warning now and, if the image comes out one colour, the
            // reason) is made only for those, so that once the mesh is
            // uploaded the host holds one copy of it, `scene`'s.
            report(
                &camera_warnings(&lecture_as_model(&scene, shading), &about),
                args.strict,
            )?;
            render_scene(&scene, &job, &about, program)?
        }
        (model, _) => {
            let mut as_model = model.unwrap_or_else(|| lecture_as_model(&scene, shading));
            as_model.alpha = alpha;
            drop(scene);
            report(&camera_warnings(&as_model, &about), args.strict)?;
            if let Some(frames) = args.frames {
                // A batch renders with the full model (Phong shading unless asked).
                return render_frames(&as_model, args, frames, &job, &about, device);
            }
            // An OBJ with its own materials, or `--shading`: the full model
            // (the primed lecture program, if any, is dropped unused).
            render_model(&as_model, &job, &about, device)?
        }
    };
    println!(
        "wrote {} in {:.0} ms",
        output.display(),
        started.elapsed().as_secs_f64() * 1e3
    );
    Ok(messages)
}

/// Refuses `render` flags that contradict each other by value (clap's
/// `conflicts_with` sees only whether a flag is there): `--background`
/// beside `--alpha coverage`, whose background is transparent. `given` must
/// hold the ids of the flags on the command line.
pub fn check_flags(args: &RenderArgs) -> std::result::Result<(), String> {
    let background = args.given.iter().any(|g| g == "background");
    if background && args.alpha == Some(AlphaArg::Coverage) {
        return Err(
            "--background cannot be used with --alpha coverage: coverage alpha's background is \
             transparent (0, 0, 0, 0), so it has no colour; composite the image over one instead"
                .into(),
        );
    }
    Ok(())
}

/// The device, and with `program` the lecture program for one image of the
/// flags' size, primed: the Vulkan half of a one-image run.
fn prepare(
    choice: &DeviceChoice,
    validate: bool,
    args: &RenderArgs,
    program: Option<Outputs>,
) -> Result<(Arc<Device>, Option<Renderer>)> {
    let device = Device::for_rendering(choice, validate)?;
    let program = match program {
        Some(outputs) => {
            let mut renderer = Renderer::program(&device, args.width, args.height, outputs, 1)?;
            renderer.prime()?;
            Some(renderer)
        }
        None => None,
    };
    Ok((device, program))
}

/// Hands the heap memory freed so far back to the system (glibc's
/// `malloc_trim`): the OBJ's bytes, tobj's per-face lists and LLVM's work
/// while compiling the shaders were freed into the heaps of two threads,
/// which would otherwise keep them resident for the rest of the run.
fn give_back_freed_memory() {
    let started = Instant::now();
    // SAFETY: malloc_trim only releases free memory; it is thread-safe.
    let released = unsafe { libc::malloc_trim(0) };
    trace::step(
        started,
        "malloc_trim",
        if released == 1 {
            "freed heap memory given back"
        } else {
            "nothing to give back"
        },
    );
}

/// A scoped thread's result; its panic as an error.
fn joined<T>(handle: std::thread::ScopedJoinHandle<'_, Result<T>>) -> Result<T> {
    handle.join().unwrap_or_else(|_| {
        Err(Error::InvalidParameter(
            "the thread creating the Vulkan device panicked".into(),
        ))
    })
}

/// Where a render goes and how strict it is.
struct Job<'a> {
    output: &'a Path,
    strict: bool,
    compression: output::PngCompression,
}

/// Prints each warning as one line on stderr; with `strict`, the first is
/// the error instead.
fn report(warnings: &Warnings, strict: bool) -> Result<()> {
    if strict {
        return Ok(phongvk::mesh::strict(warnings)?);
    }
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

/// A camera inside an object's bounding sphere: the usual sign of a model in
/// file units far larger than the view (`about` names the scene or OBJ).
fn camera_warnings(scene: &ModelScene, about: &Path) -> Warnings {
    let mut warnings = Warnings::new();
    let spheres: Vec<(String, framing::Sphere)> = scene
        .objects
        .iter()
        .zip(framing::scene_spheres(scene))
        .map(|(o, s)| (o.name.clone(), s))
        .collect();
    let inside = framing::camera_inside(&scene.camera, &spheres);
    // One warning for them all (a model's parts are objects of their own),
    // naming the largest sphere.
    let largest = spheres
        .iter()
        .filter(|(n, _)| inside.contains(n))
        .max_by(|a, b| a.1.radius.total_cmp(&b.1.radius));
    if let Some((name, s)) = largest {
        let others = match inside.len() {
            1 => String::new(),
            n => format!(" and {} other object(s)", n - 1),
        };
        warnings.push(
            about,
            None,
            format!(
                "the camera (eye {}) is inside the bounding sphere of {name:?}{others} \
                 (centre {}, radius {:.4}): the model is probably in units far larger \
                 than the view; try fit = true on the object or [camera] frame = \"auto\"",
                vec3(scene.camera.eye),
                vec3(s.centre),
                s.radius
            ),
        );
    }
    warnings
}

fn vec3(v: DVec3) -> String {
    format!("{:.4},{:.4},{:.4}", v.x, v.y, v.z)
}

/// What the flags describe: the one-object lecture scene (the mesh from
/// `--obj`, `--cube` or `--sphere`, the camera, the model transform, the
/// lecture's light and material) and, for an OBJ drawn with its own MTL
/// materials, the full-model scene of its parts.
fn flag_scene(args: &RenderArgs, warnings: &mut Warnings) -> Result<(Scene, Option<ModelScene>)> {
    let transform = ModelTransform {
        scale: args.scale,
        rotate_degrees: DVec3::new(0.0, args.rotate_y, 0.0),
        translate: args.translate,
    };
    let mut obj = None;
    let mesh = if let Some(path) = &args.obj {
        let materials = match args.material {
            MaterialArg::File => Materials::Read,
            MaterialArg::Lecture => Materials::Ignore,
        };
        let file = read_obj(path, materials)?;
        warnings.extend(file.warnings.clone());
        let with_materials = file.parts.iter().any(|p| p.material.is_some());
        // Without materials the file's one mesh is all that is kept: moved
        // out of it and fitted in place, no copy made.
        let mut mesh = if with_materials {
            let merged = file.merged();
            obj = Some(file);
            merged
        } else {
            file.into_merged()
        };
        if !args.no_fit {
            mesh.fit_to_unit_sphere();
        }
        mesh
    } else if args.cube {
        Mesh::cube()
    } else {
        let (stacks, slices) = args.sphere.unwrap_or((64, 128));
        Mesh::uv_sphere(stacks, slices)?
    };
    let mut camera = Camera {
        eye: args.eye.unwrap_or(DVec3::new(0.0, 0.0, 3.0)),
        target: args.target,
        up: args.up,
        fov_y_degrees: args.fov_y,
        ortho_height: None,
        near: args.near,
        far: args.far,
        infinite_viewer: false,
    };
    // A fitted OBJ without an eye of the user's fills the frame: the camera
    // keeps its direction and moves to where the model's bounding sphere
    // fills the view (`framing::auto_frame`).
    if args.obj.is_some() && !args.no_fit && args.eye.is_none() {
        let aspect = f64::from(args.width) / f64::from(args.height.max(1));
        if let Some(framed) =
            framing::auto_frame(&camera, &[framing::world_sphere(&mesh, &transform)], aspect)
        {
            camera = framed;
        }
    }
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
    let model = match obj {
        None => None,
        Some(file) => Some(obj_model_scene(&scene, &file, args.no_fit, warnings)?),
    };
    Ok((scene, model))
}

/// An OBJ's parts as a full-model scene: the lecture scene's camera, light,
/// transform and transfer, each part with its MTL material (and texture), or
/// the lecture's material with `--shininess` where it has none; every part
/// fitted by the whole model's bounding sphere unless `no_fit`.
fn obj_model_scene(
    scene: &Scene,
    file: &ObjFile,
    no_fit: bool,
    warnings: &mut Warnings,
) -> Result<ModelScene> {
    let mut model = lecture_as_model(scene, Shading::Phong);
    let template = model.objects[0].clone();
    let fit = (!no_fit).then(|| file.bounding_sphere());
    model.meshes.clear();
    model.objects.clear();
    for (k, part) in file.parts.iter().enumerate() {
        let material = match &part.material {
            None => template.material,
            Some(mtl) => {
                let (mut material, texture) =
                    from_mtl(mtl, warnings).map_err(Error::InvalidParameter)?;
                if let Some(texture) = texture {
                    model.textures.push(texture);
                    material.texture = Some(model.textures.len() - 1);
                }
                material
            }
        };
        model.meshes.push(match fit {
            Some((centre, radius)) => part.mesh.fitted_by(centre, radius),
            None => part.mesh.clone(),
        });
        model.objects.push(ModelObject {
            name: part
                .material
                .as_ref()
                .map_or(format!("part {k}"), |m| m.name.clone()),
            mesh: k,
            material,
            ..template.clone()
        });
    }
    Ok(model)
}

/// `render --frames N`: the turntable, with a progress bar on a terminal.
/// Frames with no covered pixel are reported once, after the batch, with
/// their numbers (an error with `--strict`).
fn render_frames(
    scene: &ModelScene,
    args: &RenderArgs,
    frames: u32,
    job: &Job,
    about: &Path,
    device: Arc<Device>,
) -> Result<Messages> {
    let output = job.output;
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
    let bar = progress::bar(count, "{bar:40} {pos}/{len} frames, {per_sec}, ~{eta} left");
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
    let mut warnings = Warnings::new();
    if let Some(&first) = report.uniform.first() {
        let blank = phongvk::model::batch::turntable(scene, first, frames);
        if let Some(why) = blank_reason(&blank) {
            let list: Vec<String> = report.uniform.iter().map(u32::to_string).collect();
            warnings.push(
                about,
                None,
                format!(
                    "{} of {} frames are one colour (frames {}); frame {first}: {why}",
                    report.uniform.len(),
                    report.frames,
                    list.join(", ")
                ),
            );
        }
    }
    report_after(&warnings, job.strict)?;
    println!(
        "wrote {} frame{} ({} .. {}) in {:.2} s ({:.1} frames/s); {:.0} ms in all",
        report.frames,
        if report.frames == 1 { "" } else { "s" },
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

/// One image with the lecture `program` [`prepare`] made: the meshes
/// uploaded into it, then the frame.
fn render_scene(scene: &Scene, job: &Job, about: &Path, mut program: Renderer) -> Result<Messages> {
    scene.validate()?;
    let device = Arc::clone(program.device());
    let drawn = || lecture_as_model(scene, Shading::Phong);
    // The lecture's shader ends in `pow(c, 1/screenGamma)`.
    let gamma = scene
        .panels
        .first()
        .map_or(2.2, |p| p.lighting.screen_gamma);
    let colour = output::PngColour::Gamma(gamma);
    // The lecture program draws opaque (`run` sends coverage alpha to the full model).
    let png = (colour, Alpha::Opaque);
    render_to_file(job, about, png, Some(&drawn), device, move |_| {
        program.upload(scene)?;
        let frame = program.render(scene)?;
        Ok((frame, Box::new(program)))
    })
}

/// Creates the device, lets `render` make a frame (and the objects it used),
/// tears everything down (traced), says if the frame shows nothing of
/// `drawn` (and why), then writes the file, a PNG's codes straightened for
/// coverage `alpha` ([`Alpha::png_codes`]): the one path every render takes
/// from device to disk.
fn render_to_file(
    job: &Job,
    about: &Path,
    (colour, alpha): (output::PngColour, Alpha),
    drawn: Option<&dyn Fn() -> ModelScene>,
    device: Arc<Device>,
    render: impl FnOnce(&Arc<Device>) -> Result<(Frame, Box<dyn std::any::Any + Send>)>,
) -> Result<Messages> {
    let messages = device.instance.messages();
    let (mut frame, renderer) = render(&device)?;
    let uniform = matches!(frame.attachments.first(), Some(Pixels::Unorm8(codes)) if coverage::is_uniform(codes));
    if let (true, Some(drawn)) = (uniform, drawn) {
        let mut warnings = Warnings::new();
        if let Some(why) = blank_reason(&drawn()) {
            warnings.push(about, None, format!("the image is one colour: {why}"));
        }
        report_after(&warnings, job.strict)?;
    }
    // The frame is on the host: the device can be torn down while the file
    // is written, on the other core.
    std::thread::scope(|scope| {
        scope.spawn(move || {
            let started = Instant::now();
            drop(renderer);
            drop(device);
            trace::step(
                started,
                "teardown",
                "every object destroyed in reverse creation order",
            );
        });
        if let Some(Pixels::Unorm8(codes)) = frame.attachments.first_mut() {
            alpha.png_codes(codes);
        }
        write(&frame, job.output, job.compression, colour)
    })?;
    Ok(messages)
}

/// Why a scene's image came out one colour: the fate of its triangles
/// ([`coverage::fates`], stopping at the first that covers a pixel). Where
/// some cover pixels, the one colour is how they are lit: a face seen from
/// behind, or one no light reaches, is as dark as the background.
fn blank_reason(scene: &ModelScene) -> Option<String> {
    let fates = coverage::fates(scene, true);
    Some(if fates.visible == 0 {
        format!("no pixel is covered; {}", coverage::likely_cause(&fates))
    } else {
        "triangles cover pixels but all come out one colour: seen from behind \
         (normals facing away; two_sided = true lights them) or lit by no light"
            .to_owned()
    })
}

/// [`report`] for what is found after the render: with `strict`, the error
/// names it and no file is written.
fn report_after(warnings: &Warnings, strict: bool) -> Result<()> {
    match (strict, warnings.as_slice().first()) {
        (true, Some(w)) => Err(Error::InvalidParameter(format!(
            "{w} (a warning, refused as strict)"
        ))),
        _ => report(warnings, false),
    }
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
        // The lecture program draws opaque; `run` sets `--alpha`.
        alpha: Alpha::Opaque,
    }
}

fn render_model(
    scene: &ModelScene,
    job: &Job,
    about: &Path,
    device: Arc<Device>,
) -> Result<Messages> {
    // An EXR is scene-linear and unclamped whatever the display transfer:
    // the transfer (and its clamp) belongs to a display image, a PNG.
    let linear;
    let (target, scene) = match FileFormat::from_path(job.output)? {
        FileFormat::Png => (Target::Codes, scene),
        FileFormat::Exr => {
            linear = ModelScene {
                transfer: Transfer::Linear,
                ..scene.clone()
            };
            (Target::Float, &linear)
        }
    };
    scene.validate()?;
    let png = (scene.transfer.png_colour(), scene.alpha);
    render_to_file(job, about, png, Some(&|| scene.clone()), device, |device| {
        let mut renderer = ModelRenderer::new(device, scene, target)?;
        let frame = renderer.render()?;
        Ok((frame, Box::new(renderer)))
    })
}

/// `render SCENE --shaders DIR`: the scene drawn with a user's port, as the
/// conformance suite draws a case with it (a lecture port from the model's
/// own blocks, `lecture_port`), into a PNG.
fn render_port(
    scene: &ModelScene,
    job: &Job,
    about: &Path,
    device: Arc<Device>,
    dir: &Path,
) -> Result<Messages> {
    use phongvk::suite::conformance::{expectation::Expectation, lecture_port};
    use phongvk::suite::interface::Contract;
    if FileFormat::from_path(job.output)? != FileFormat::Png {
        return Err(Error::InvalidParameter(format!(
            "{}: a port's colour is 8-bit codes: --shaders writes a PNG",
            job.output.display()
        )));
    }
    // Coverage alpha rests on every fragment writing alpha 1, which a
    // port's own fragment shader need not do.
    if scene.alpha != Alpha::Opaque {
        return Err(Error::InvalidParameter(format!(
            "{}: --shaders renders a port opaque, as the suite judges it: coverage alpha \
             needs alpha 1 from every fragment, which is the port's own to write",
            about.display()
        )));
    }
    let port = phongvk::suite::user_shaders::UserShaders::compile(dir)?;
    scene.validate()?;
    let shaders = (port.vertex.as_slice(), port.fragment.as_slice());
    let png = (scene.transfer.png_colour(), Alpha::Opaque);
    render_to_file(job, about, png, Some(&|| scene.clone()), device, |device| {
        match port.contract {
            Contract::Model => {
                let mut renderer =
                    ModelRenderer::with_shaders(device, scene, Target::Codes, Some(shaders))?;
                let frame = renderer.render()?;
                Ok((frame, Box::new(renderer) as Box<dyn std::any::Any + Send>))
            }
            Contract::Lecture => {
                lecture_port::lecture_can_draw(scene, Expectation::Shading).map_err(|reason| {
                    Error::InvalidParameter(format!(
                        "{}: the lecture program cannot draw this scene: {reason}",
                        about.display()
                    ))
                })?;
                // The model's renderer prepares the blocks the port draws from.
                let model = ModelRenderer::new(device, scene, Target::Codes)?;
                let mut frames = lecture_port::render(device, scene, model.prepared(), shaders, 1)?;
                let frame = frames.pop().ok_or_else(|| {
                    Error::InvalidParameter("the lecture port rendered no frame".into())
                })?;
                Ok((frame, Box::new(model) as Box<dyn std::any::Any + Send>))
            }
        }
    })
}

/// Writes the frame's colour: a PNG tagged with what its codes hold
/// (`colour`: an sRGB or gAMA chunk, none for linear data), or an EXR.
fn write(
    frame: &Frame,
    path: &Path,
    compression: output::PngCompression,
    colour: output::PngColour,
) -> Result<()> {
    let started = Instant::now();
    match frame.attachments.first() {
        Some(Pixels::Unorm8(codes)) => {
            output::write_png_tagged(path, frame.width, frame.height, codes, compression, colour)?;
        }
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
