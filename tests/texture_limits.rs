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
    // The device's own limit (lavapipe's is 16384, Mesa 22 and 25): one row
    // at it fits, one texel more does not (48 KiB a row at 16384).
    let max = {
        let (device, _) = common::validated_device();
        device.physical.limits.max_image_dimension2_d
    };
    for (width, fits) in [(max, true), (max + 1, false)] {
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
                    && said.contains(&format!("{}x1", max + 1))
                    && said.contains(&format!("maxImageDimension2D = {max}")),
                "{said}"
            );
        }
    }
}
