//! A texture the device cannot hold is refused before anything is drawn,
//! with the device's limit named; one at the limit renders.

mod common;

use common::{phongvk, scratch, text};

const SCENE: &str = r#"[output]
width = 32
height = 32

[[light]]
position = [1, 1, 1, 1]
space = "view"

[material.m]
texture = "wide.png"

[[object]]
name = "sphere"
mesh = "sphere"
material = "m"
"#;

#[test]
fn a_texture_over_max_image_dimension_2d_is_refused_naming_the_limit() {
    let dir = scratch("texture-limits");
    std::fs::write(dir.join("t.toml"), SCENE).expect("write the scene");
    // lavapipe's maxImageDimension2D is 16384 (Mesa 22 and 25): one row
    // of 16385 texels is over it, and costs 48 KiB.
    for (width, fits) in [(16_384u32, true), (16_385, false)] {
        let row = vec![100u8; 3 * width as usize];
        image::save_buffer(
            dir.join("wide.png"),
            &row,
            width,
            1,
            image::ExtendedColorType::Rgb8,
        )
        .expect("write wide.png");
        let out = phongvk(&dir, &["render", "t.toml", "--output", "t.png"]);
        let said = text(&out);
        if fits {
            assert!(out.status.success(), "{width}: {said}");
        } else {
            assert_eq!(out.status.code(), Some(1), "{width}: {said}");
            assert!(
                said.contains("wide.png")
                    && said.contains("16385x1")
                    && said.contains("maxImageDimension2D = 16384"),
                "{said}"
            );
        }
    }
}
