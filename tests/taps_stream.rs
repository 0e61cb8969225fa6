//! The taps name each fragment's triangle with a flat integer on an
//! unwelded vertex stream (`glsl/model.vert`, `Mesh::unwelded`), which every
//! Vulkan device can give. They used to read `gl_PrimitiveID`, which a
//! fragment shader may read only where the device has `geometryShader`.
//!
//! The witness: on a device that has it, every catalog case rendered both
//! ways — the flat integer on the unwelded stream (`Target::Taps`), and
//! `gl_PrimitiveID` on the indexed stream with the plain vertex shader
//! (`Target::TapsByPrimitiveId`, the taps as they were) — gives the same
//! frame, every attachment, bit for bit: the same triangle in every pixel,
//! and the same interpolated inputs (the stream changes which vertex
//! invocations run, not what each one computes). Nothing is tolerated: the
//! verdicts read these values, so any difference would be a different
//! verdict.

mod common;

use std::path::Path;

use phongvk::model::render::{ModelRenderer, Target};
use phongvk::model::scene_file;
use phongvk::vulkan::device::Device;
use phongvk::vulkan::instance::Instance;
use phongvk::vulkan::offscreen::Pixels;
use phongvk::vulkan::physical_device;

#[test]
fn the_flat_primitive_number_gives_the_taps_gl_primitive_id_gave_on_every_catalog_case() {
    let instance = Instance::new(true).expect("the instance, with validation");
    let messages = instance.messages();
    let physical = physical_device::choose(&instance, &common::device_choice())
        .expect("the device the tests run on");
    if !physical.has_geometry_shader {
        common::skip_for_driver(&format!(
            "{}: no geometryShader, so no gl_PrimitiveID to compare the flat primitive number with",
            physical.name
        ));
        return;
    }
    let device = Device::with_features(instance, physical, true).expect("the device");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .expect("the catalog")
        .map(|e| e.expect("a catalog entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    cases.sort();
    assert!(
        cases.len() >= 80,
        "{} cases in {}",
        cases.len(),
        dir.display()
    );
    let mut differ = Vec::new();
    let mut covered = 0usize;
    for path in &cases {
        let (_, mut scene) = scene_file::load_case(path).expect("a catalog case");
        // The taps judge one fragment per pixel: the suite renders every
        // case at 1x first, so does the witness.
        scene.msaa = 1;
        let render = |target| {
            ModelRenderer::with_shaders(&device, &scene, target, None)
                .and_then(|mut r| r.render())
                .unwrap_or_else(|e| panic!("{}: {target:?}: {e}", path.display()))
        };
        let flat = render(Target::Taps);
        let witness = render(Target::TapsByPrimitiveId);
        // Attachment 2 is vertPos with w = the triangle + 1 (0 = background).
        if let Pixels::Float(v) = &flat.attachments[2] {
            covered += v.chunks_exact(4).filter(|p| p[3] > 0.0).count();
        }
        let same = flat.attachments.len() == witness.attachments.len()
            && flat
                .attachments
                .iter()
                .zip(&witness.attachments)
                .all(|(a, b)| same_bits(a, b));
        if !same {
            differ.push(path.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    drop(device);
    println!(
        "{} cases, {covered} covered pixels: the flat primitive number and gl_PrimitiveID \
         give the same taps in {} of them",
        cases.len(),
        cases.len() - differ.len()
    );
    assert!(covered > 0, "no covered pixel: nothing was compared");
    assert!(
        differ.is_empty(),
        "the taps differ between the flat primitive number and gl_PrimitiveID in: {}",
        differ.join(", ")
    );
    common::assert_validation_clean(&messages);
}

/// Equal bit for bit (f32 by its bits, so -0.0 and NaN payloads count).
fn same_bits(a: &Pixels, b: &Pixels) -> bool {
    match (a, b) {
        (Pixels::Unorm8(a), Pixels::Unorm8(b)) => a == b,
        (Pixels::Float(a), Pixels::Float(b)) => {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
        }
        _ => false,
    }
}
