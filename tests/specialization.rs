//! The scene analysis' specialized pipelines (light count, kinds, transfer,
//! mode, specular and texture fixed as constants) render exactly what the
//! generic pipelines render, which read all of it from the uniform blocks:
//! every attachment of the taps (8-bit codes, the linear colour in f32, the
//! fragment inputs) bit for bit, on every case of the conformance catalog.

mod common;

use std::path::Path;

use phongvk::model_render::{ModelRenderer, Target};
use phongvk::scene_file::load_case;

#[test]
fn specialized_pipelines_render_the_generic_bits() {
    let (device, messages) = common::validated_device();
    let catalog = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    let mut cases: Vec<_> = std::fs::read_dir(&catalog)
        .expect("catalog")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 60);
    let mut differ = Vec::new();
    for path in &cases {
        let (_, mut scene) = load_case(path).unwrap_or_else(|e| panic!("{e}"));
        scene.msaa = 1;
        let specialized = ModelRenderer::new(&device, &scene, Target::Taps)
            .and_then(|mut r| r.render())
            .expect("specialized render");
        let generic = ModelRenderer::unspecialized(&device, &scene, Target::Taps)
            .and_then(|mut r| r.render())
            .expect("generic render");
        if specialized != generic {
            differ.push(
                path.file_stem()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned(),
            );
        }
    }
    drop(device);
    common::assert_validation_clean(&messages);
    assert!(
        differ.is_empty(),
        "specialized differs from generic in {differ:?}"
    );
}
