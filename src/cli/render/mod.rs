//! `phongvk render` and the default job: a scene file, an OBJ, a sphere or a
//! cube to a PNG or EXR, one frame or a turntable batch.
//!
//! The command line is in [`args`] and the flags beside a scene file in
//! [`beside_scene`]; `flag_scene.rs` builds the scene of a render without a
//! file, and `draw.rs` draws it, one frame or a batch, to its file.

pub mod args;
pub mod beside_scene;
mod draw;
mod flag_scene;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use phongvk::error::{Error, Result};
use phongvk::lecture::render::Renderer;
use phongvk::lecture::scene::Scene;
use phongvk::model::alpha::Alpha;
use phongvk::model::params::Shading;
use phongvk::model::scene::ModelScene;
use phongvk::model::scene_file;
use phongvk::output::{self, FileFormat};
use phongvk::trace;
use phongvk::vulkan::device::Device;
use phongvk::vulkan::physical_device::DeviceChoice;
use phongvk::vulkan::pipeline::{Outputs, COLOR_FORMAT};
use phongvk::warning::Warnings;

use super::Messages;
use args::{AlphaArg, RenderArgs, ShadingArg};
use draw::{render_frames, render_model, render_port, render_scene, render_to_file};
use flag_scene::{camera_warnings, flag_scene, lecture_as_model};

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
    let device = Device::new(choice, validate)?;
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
            let device = scope.spawn(|| Device::new(choice, validate));
            (scene_file::load_with_warnings(path), joined(device))
        });
        let (mut scene, mut warnings) = loaded?;
        let device = device?;
        let set_aside = beside_scene::apply(&mut scene, args)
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
pub(super) fn prepare(
    choice: &DeviceChoice,
    validate: bool,
    args: &RenderArgs,
    program: Option<Outputs>,
) -> Result<(Arc<Device>, Option<Renderer>)> {
    let device = Device::new(choice, validate)?;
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
pub(super) fn give_back_freed_memory() {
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
pub(super) fn joined<T>(handle: std::thread::ScopedJoinHandle<'_, Result<T>>) -> Result<T> {
    handle.join().unwrap_or_else(|_| {
        Err(Error::InvalidParameter(
            "the thread creating the Vulkan device panicked".into(),
        ))
    })
}

/// Where a render goes and how strict it is.
pub(super) struct Job<'a> {
    pub(super) output: &'a Path,
    pub(super) strict: bool,
    pub(super) compression: output::PngCompression,
}

/// Prints each warning as one line on stderr; with `strict`, the first is
/// the error instead.
pub(super) fn report(warnings: &Warnings, strict: bool) -> Result<()> {
    if strict {
        return Ok(phongvk::mesh::strict(warnings)?);
    }
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

/// [`report`] for what is found after the render: with `strict`, the error
/// names it and no file is written.
pub(super) fn report_after(warnings: &Warnings, strict: bool) -> Result<()> {
    match (strict, warnings.as_slice().first()) {
        (true, Some(w)) => Err(Error::InvalidParameter(format!(
            "{w} (a warning, refused as strict)"
        ))),
        _ => report(warnings, false),
    }
}
