//! Every 8-bit sRGB code, as the driver's sampler decodes it from an
//! `R8G8B8A8_SRGB` texture, lies where the sampler twin says it may
//! (`reference::texture::srgb8_texel`: within half a code on the sRGB side),
//! and the test prints how far from the exact curve the driver actually is.
//!
//! The scene makes a pixel's linear colour the texel itself: an
//! orthographic camera on a quad that fills the 16×16 frame with a 16×16
//! texture (pixel centres on texel centres, nearest filter), lit by one
//! directional light along the normal (N·L = 1 exactly for the unit normal
//! (0, 0, 1)) of diffuse intensity 1 and nothing else: colorLinear =
//! 0 + (1 × texel) × 1. The EXR holds colorLinear in f32, unclamped.

mod common;

use common::{phongvk, scratch, text};
use phongvk::reference::model::srgb_encode;
use phongvk::reference::texture::srgb8_texel;

const SCENE: &str = r#"[output]
width = 16
height = 16

[camera]
eye = [0, 0, 3]
ortho_height = 2

[[light]]
position = [0, 0, 1, 0]
space = "view"
ambient = [0, 0, 0]
diffuse = [1, 1, 1]
specular = [0, 0, 0]
power = 1

[material.m]
ambient = [0, 0, 0]
diffuse = [1, 1, 1]
specular = [0, 0, 0]
emission = [0, 0, 0]
shininess = 1
texture = "codes.png"
filter = "nearest"
wrap = "clamp"

[[object]]
name = "quad"
mesh = "quad.obj"
material = "m"
"#;

/// A quad over x, y ∈ [−1, 1] facing +z, its texture coordinates the
/// corners of the texture (OBJ's v = 0 at the bottom).
const QUAD: &str = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n\
                    vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n\
                    f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";

#[test]
fn every_srgb_code_decodes_within_half_a_code() {
    let dir = scratch("srgb-texels");
    // Texel i (row-major from the top) holds code i in red, 255 − i in
    // green and (i · 37) mod 256 in blue: every code in every channel.
    let texels: Vec<u8> = (0..256u32)
        .flat_map(|i| [i as u8, (255 - i) as u8, (i * 37 % 256) as u8])
        .collect();
    image::save_buffer(
        dir.join("codes.png"),
        &texels,
        16,
        16,
        image::ExtendedColorType::Rgb8,
    )
    .expect("write codes.png");
    std::fs::write(dir.join("quad.obj"), QUAD).expect("write quad.obj");
    std::fs::write(dir.join("codes.toml"), SCENE).expect("write the scene");
    let out = phongvk(&dir, &["render", "codes.toml", "--output", "codes.exr"]);
    assert!(out.status.success(), "{}", text(&out));
    let exr = image::open(dir.join("codes.exr"))
        .expect("read the EXR")
        .into_rgba32f();
    assert_eq!(exr.dimensions(), (16, 16));
    let mut worst: f64 = 0.0;
    let mut failures = Vec::new();
    for (i, pixel) in exr.pixels().enumerate() {
        let codes = [&texels[3 * i], &texels[3 * i + 1], &texels[3 * i + 2]];
        for (k, &&code) in codes.iter().enumerate() {
            let got = f64::from(pixel[k]);
            let (value, slack) = srgb8_texel(code);
            // How far the decode is from the code, on the sRGB side.
            let codes_off = (srgb_encode(got.max(0.0)) * 255.0 - f64::from(code)).abs();
            worst = worst.max(codes_off);
            if (got - value).abs() > slack {
                failures.push(format!(
                    "texel {i} channel {k}: code {code} decoded to {got}, \
                     exact {value}, allowed ±{slack} ({codes_off:.3} codes off)"
                ));
            }
        }
    }
    println!("the driver's sRGB decode is at most {worst:.3} codes from the exact curve");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
