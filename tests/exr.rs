//! An EXR is scene-linear and unclamped whatever the scene's display
//! transfer: the PNG of the same scene is the EXR's values through that
//! transfer, clamped, within the UNORM rule's one code; and a batch writes
//! EXR frames as it writes PNG ones.

mod common;

use common::{phongvk, scratch, text};

/// The exact sRGB curve (IEC 61966-2-1), as the shader applies it.
fn srgb(c: f64) -> f64 {
    if c < 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

#[test]
fn an_exr_holds_the_linear_unclamped_values_whatever_the_transfer() {
    let dir = scratch("exr-linear");
    std::fs::write(
        dir.join("srgb.toml"),
        r#"[output]
width = 48
height = 48
transfer = "srgb"

[camera]
eye = [0, 0, 3]

[[light]]
position = [1, 1, 1, 1]
space = "view"
power = 40
attenuation = [0, 0, 1]

[material.lecture]
ambient = [0.1, 0, 0]
diffuse = [0.5, 0, 0]
specular = [1, 1, 1]
shininess = 16

[[object]]
name = "sphere"
mesh = "sphere"
material = "lecture"
"#,
    )
    .expect("write the scene");
    for output in ["out.exr", "out.png"] {
        let out = phongvk(&dir, &["render", "srgb.toml", "--output", output]);
        assert!(out.status.success(), "{output}: {}", text(&out));
    }
    let exr = image::open(dir.join("out.exr")).expect("EXR").to_rgba32f();
    let png = image::open(dir.join("out.png")).expect("PNG").to_rgba8();
    // Unclamped: the lecture's light is bright enough to pass 1.
    assert!(exr.pixels().any(|p| p[0] > 1.0), "the EXR is clamped");
    // Linear, not encoded: through the sRGB curve each value gives the
    // PNG's code (the UNORM rule allows the code on either side of the
    // exact value c·255, and the shader's f32 curve differs from this f64
    // one by far less than a code).
    let mut compared = 0;
    for (e, p) in exr.pixels().zip(png.pixels()) {
        for k in 0..3 {
            let exact = 255.0 * srgb(f64::from(e[k]).max(0.0)).min(1.0);
            let code = f64::from(p[k]);
            assert!(
                (code - exact).abs() <= 1.0,
                "channel {k}: PNG code {code}, the EXR's linear {} encodes to {exact:.3}",
                e[k]
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 48 * 48 * 3);

    // A batch: `spin.exr` writes spin-0000.exr …, each linear too, and its
    // frame 0 is the single EXR (the same camera, the same renderer kind).
    let out = phongvk(
        &dir,
        &[
            "render",
            "srgb.toml",
            "--frames",
            "3",
            "--output",
            "spin.exr",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    for k in 0..3 {
        let frame = dir.join(format!("spin-{k:04}.exr"));
        let frame = image::open(&frame).unwrap_or_else(|e| panic!("{}: {e}", frame.display()));
        assert!(
            frame.to_rgba32f().pixels().any(|p| p[0] > 1.0),
            "frame {k} is clamped"
        );
    }
    let first = image::open(dir.join("spin-0000.exr"))
        .expect("frame 0")
        .to_rgba32f();
    assert_eq!(
        first.as_raw(),
        exr.as_raw(),
        "frame 0 differs from the single EXR"
    );
}
