//! `phongvk render`'s command line means what it says: negative numbers
//! are values, the default output name keeps the whole stem, every PNG
//! compression level applies to one image, a flag beside a scene file
//! overrides its value or is refused (never ignored), contradictory flags
//! are refused, and the exit status is the documented one: 0 success, 1 a
//! failed run, 2 a wrong command line.

mod common;

use std::path::Path;

use common::{phongvk, scratch, text};

/// A small scene file in `dir` named `name`: the lecture's sphere at 48×32.
fn scene(dir: &Path, name: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(
        &path,
        r#"[output]
width = 48
height = 32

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
    path
}

/// Width and height of the PNG at `path`.
fn size(path: &Path) -> (u32, u32) {
    let image = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (image.width(), image.height())
}

#[test]
fn negative_numbers_are_values() {
    let dir = scratch("flags-negative");
    for args in [
        ["--scale", "-1,1,1"],
        ["--eye", "-2,1,3"],
        ["--translate", "-1,0,0"],
        ["--rotate-y", "-30"],
    ] {
        let mut all = vec![
            "render", "--sphere", "8,16", "--width", "24", "--height", "24",
        ];
        all.extend(args);
        all.extend(["--output", "n.png"]);
        let out = phongvk(&dir, &all);
        assert!(out.status.success(), "{args:?}: {}", text(&out));
    }
    // A flag where a value belongs is still an error, naming the flag.
    let out = phongvk(
        &dir,
        &["render", "--sphere", "8,16", "--eye", "--width", "24"],
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("--eye"), "{}", text(&out));
}

#[test]
fn the_default_output_name_keeps_the_whole_stem() {
    let dir = scratch("flags-stem");
    for name in ["shot.v1.toml", "shot.v2.toml"] {
        scene(&dir, name);
        let out = phongvk(&dir, &["render", name]);
        assert!(out.status.success(), "{}", text(&out));
    }
    assert!(dir.join("shot.v1.png").is_file());
    assert!(dir.join("shot.v2.png").is_file());
    assert!(
        !dir.join("shot.png").exists(),
        "the stem was cut at its first dot"
    );
}

#[test]
fn every_compression_level_applies_to_one_image() {
    let dir = scratch("flags-compression");
    let mut sizes = Vec::new();
    for level in ["fast", "default", "best"] {
        let output = format!("{level}.png");
        let out = phongvk(
            &dir,
            &[
                "render",
                "--sphere",
                "32,64",
                "--width",
                "256",
                "--height",
                "256",
                "--png-compression",
                level,
                "--output",
                &output,
            ],
        );
        assert!(out.status.success(), "{}", text(&out));
        let bytes = std::fs::read(dir.join(&output)).expect("the PNG");
        sizes.push((level, bytes.len()));
        // The same pixels whatever the level.
        let decoded = image::load_from_memory(&bytes).expect("decode").to_rgba8();
        let first = image::open(dir.join("fast.png")).expect("fast").to_rgba8();
        assert_eq!(decoded.as_raw(), first.as_raw(), "{level}");
    }
    let (fast, default, best) = (sizes[0].1, sizes[1].1, sizes[2].1);
    assert!(fast != default && default != best, "{sizes:?}");
    assert!(best <= default && default <= fast, "{sizes:?}");
}

#[test]
fn a_flag_beside_a_scene_overrides_its_value_or_is_refused() {
    let dir = scratch("flags-beside-scene");
    let file = scene(&dir, "s.toml");
    let file = file.to_str().expect("path");
    // Overridden: the size, and the camera and background change the image.
    let out = phongvk(
        &dir,
        &[
            "render", file, "--width", "40", "--height", "20", "--output", "a.png",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(size(&dir.join("a.png")), (40, 20));
    let plain = phongvk(&dir, &["render", file, "--output", "plain.png"]);
    assert!(plain.status.success(), "{}", text(&plain));
    assert_eq!(size(&dir.join("plain.png")), (48, 32));
    for (flag, value) in [
        ("--eye", "0,0,5"),
        ("--background", "0,0.5,0"),
        ("--mode", "phong"),
        ("--shading", "flat"),
        ("--transfer", "srgb"),
        ("--gamma", "1.8"),
        ("--alpha", "coverage"),
    ] {
        let out = phongvk(&dir, &["render", file, flag, value, "--output", "o.png"]);
        assert!(out.status.success(), "{flag}: {}", text(&out));
        let changed = std::fs::read(dir.join("o.png")).expect("o.png");
        let plain = std::fs::read(dir.join("plain.png")).expect("plain.png");
        assert_ne!(changed, plain, "{flag} {value} changed nothing");
    }
    // Refused, naming the flag and where the scene keeps its value: exit 2.
    for flag in ["--scale", "--light-pos"] {
        let out = phongvk(&dir, &["render", file, flag, "2,2,2", "--output", "r.png"]);
        assert_eq!(out.status.code(), Some(2), "{flag}: {}", text(&out));
        assert!(
            text(&out).contains(&format!("{flag} (the scene sets")),
            "{}",
            text(&out)
        );
        assert!(!dir.join("r.png").exists());
    }
    // --gamma beside a scene whose transfer is not a gamma: refused (exit 1,
    // the scene's value is what contradicts it).
    let out = phongvk(
        &dir,
        &[
            "render",
            file,
            "--transfer",
            "srgb",
            "--gamma",
            "1.8",
            "--output",
            "g.png",
        ],
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(
        text(&out).contains("--gamma 1.8 sets the gamma"),
        "{}",
        text(&out)
    );
}

#[test]
fn contradictory_flags_are_refused() {
    let dir = scratch("flags-contradictory");
    let out = phongvk(
        &dir,
        &["render", "--cube", "--sphere", "8,8", "--output", "c.png"],
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("cannot be used with"), "{}", text(&out));
    assert!(!dir.join("c.png").exists());
}

#[test]
fn exit_codes_are_the_documented_ones() {
    let dir = scratch("flags-exit-codes");
    // 2: the command line is wrong.
    for args in [
        &["render", "--no-such-flag"][..],
        &["render", "--width", "wide"][..],
        &["--device", "", "devices"][..],
    ] {
        let out = phongvk(&dir, args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", text(&out));
    }
    // 1: the run failed, saying why, naming the file.
    std::fs::write(dir.join("bad.toml"), "[output]\nwidth = \"wide\"\n").expect("write");
    let out = phongvk(&dir, &["render", "bad.toml"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains("bad.toml"), "{}", text(&out));
    // Documented where a user looks: --help.
    let out = phongvk(&dir, &["--help"]);
    assert!(
        text(&out).contains("Exit status: 0 success; 1 the run failed"),
        "{}",
        text(&out)
    );
}

#[test]
fn one_frame_is_a_frame() {
    let dir = scratch("flags-one-frame");
    let file = scene(&dir, "one.toml");
    let out = phongvk(
        &dir,
        &[
            "render",
            file.to_str().expect("path"),
            "--frames",
            "1",
            "--output",
            "f.png",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("wrote 1 frame ("), "{}", text(&out));
}
