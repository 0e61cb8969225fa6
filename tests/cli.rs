//! The `phongvk` binary as a user runs it: the default job, `render`, and
//! clean failures (exit code 1, a message naming the file and the reason, no
//! panic, no half-written output) on bad input.

mod common;

use common::{phongvk, text};

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A failure a user can act on: exit code 1 (clap's usage errors: 2), the
/// expected words in the message, no panic, and no file left behind.
fn assert_clean_failure(dir: &Path, args: &[&str], expected: &[&str]) {
    let out = phongvk(dir, args);
    let all = text(&out);
    assert!(
        matches!(out.status.code(), Some(1 | 2)),
        "{args:?}: want exit 1 or 2, got {:?}\n{all}",
        out.status
    );
    assert!(!all.contains("panicked"), "{args:?} panicked:\n{all}");
    for word in expected {
        assert!(
            all.contains(word),
            "{args:?}: the message should mention {word:?}:\n{all}"
        );
    }
    let left: Vec<_> = std::fs::read_dir(dir)
        .expect("list")
        .filter_map(Result::ok)
        .map(|e| e.file_name())
        .collect();
    assert!(
        left.iter().all(|n| n.to_string_lossy().ends_with(".obj")),
        "{args:?} left files behind: {left:?}"
    );
}

#[test]
fn default_job_writes_lecture_png() {
    let dir = common::scratch("cli-default");
    let out = phongvk(&dir, &[]);
    assert!(out.status.success(), "{}", text(&out));
    assert!(
        text(&out).contains("lecture.png"),
        "it should print the path: {}",
        text(&out)
    );
    let image = image::open(dir.join("lecture.png"))
        .expect("a readable PNG")
        .to_rgba8();
    assert_eq!(image.dimensions(), (1024, 1024));
    // Row 0 is the top: the light is up and to the right, so the top-left
    // panel's highlight sits in the upper half of that panel.
    let brightest_row = (0..512u32)
        .max_by_key(|&y| {
            (0..512)
                .map(|x| u32::from(image.get_pixel(x, y)[1]))
                .sum::<u32>()
        })
        .expect("rows");
    assert!(
        brightest_row < 256,
        "the highlight should be in the upper half, found row {brightest_row}"
    );
}

#[test]
fn render_obj_to_png_and_exr() {
    let dir = common::scratch("cli-obj");
    std::fs::write(
        dir.join("quad.obj"),
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n",
    )
    .expect("write OBJ");
    let out = phongvk(
        &dir,
        &[
            "render", "--obj", "quad.obj", "--width", "512", "--height", "512", "--output",
            "out.png",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let png = image::open(dir.join("out.png")).expect("PNG").to_rgba8();
    let covered = |png: &image::RgbaImage| png.pixels().filter(|p| p.0 != [0, 0, 0, 255]).count();
    assert_eq!(png.dimensions(), (512, 512));
    assert_ne!(png.get_pixel(256, 256)[0], 0, "the quad covers the centre");
    assert_eq!(
        png.get_pixel(2, 2).0,
        [0, 0, 0, 255],
        "the corner is background"
    );

    // A model in other units (a 2000-unit quad, 5000 units away from the
    // origin) is fitted into view by default, and vanishes with --no-fit.
    std::fs::write(
        dir.join("far.obj"),
        "v 4000 4000 0\nv 6000 4000 0\nv 6000 6000 0\nv 4000 6000 0\nf 1 2 3 4\n",
    )
    .expect("write OBJ");
    let fitted = phongvk(
        &dir,
        &[
            "render", "--obj", "far.obj", "--width", "128", "--height", "128", "--output",
            "fit.png",
        ],
    );
    assert!(fitted.status.success(), "{}", text(&fitted));
    let fit = image::open(dir.join("fit.png")).expect("PNG").to_rgba8();
    assert!(
        covered(&fit) > 128 * 128 / 4,
        "the fitted quad should fill much of the view"
    );
    let raw = phongvk(
        &dir,
        &[
            "render", "--obj", "far.obj", "--no-fit", "--width", "128", "--height", "128",
            "--output", "raw.png",
        ],
    );
    assert!(raw.status.success(), "{}", text(&raw));
    assert_eq!(
        covered(&image::open(dir.join("raw.png")).expect("PNG").to_rgba8()),
        0
    );

    let out = phongvk(
        &dir,
        &[
            "render", "--obj", "quad.obj", "--width", "64", "--height", "48", "--output", "out.exr",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let exr = image::open(dir.join("out.exr")).expect("EXR").to_rgba32f();
    assert_eq!(exr.dimensions(), (64, 48));
    // The lecture's light is bright: the float output keeps values above 1.
    assert!(
        exr.pixels().any(|p| p[0] > 1.0),
        "EXR should hold unclamped values"
    );
}

#[test]
fn render_rejects_bad_obj_files_cleanly() {
    let dir = common::scratch("cli-bad-obj");
    std::fs::write(dir.join("broken.obj"), "v 1 2\nf 1 2 3\n").expect("write");
    std::fs::write(dir.join("empty.obj"), "").expect("write");
    std::fs::write(
        dir.join("garbage.obj"),
        [0xffu8, 0xfe, 0x00, 0x13, 0x37, b'\n', b'f', b' ', b'9'],
    )
    .expect("write");
    assert_clean_failure(
        &dir,
        &["render", "--obj", "missing.obj", "--output", "o.png"],
        &["missing.obj"],
    );
    assert_clean_failure(
        &dir,
        &["render", "--obj", "broken.obj", "--output", "o.png"],
        &["broken.obj"],
    );
    assert_clean_failure(
        &dir,
        &["render", "--obj", "empty.obj", "--output", "o.png"],
        &["empty.obj"],
    );
    assert_clean_failure(
        &dir,
        &["render", "--obj", "garbage.obj", "--output", "o.png"],
        &["garbage.obj"],
    );
}

#[test]
fn render_rejects_bad_parameters_cleanly() {
    let dir = common::scratch("cli-bad-params");
    assert_clean_failure(
        &dir,
        &["render", "--width", "0", "--output", "o.png"],
        &["image size"],
    );
    assert_clean_failure(
        &dir,
        &[
            "render", "--width", "100000", "--height", "100000", "--output", "o.png",
        ],
        &["maxImageDimension2D"],
    );
    assert_clean_failure(&dir, &["render", "--output", "o.txt"], &[".png"]);
    assert_clean_failure(
        &dir,
        &["render", "--eye", "nan,0,0", "--output", "o.png"],
        &["not finite"],
    );
    assert_clean_failure(
        &dir,
        &["render", "--eye", "0,0,0", "--output", "o.png"],
        &["same point"],
    );
    assert_clean_failure(
        &dir,
        &["render", "--shininess", "0", "--output", "o.png"],
        &["shininess"],
    );
    assert_clean_failure(
        &dir,
        &["render", "--scale", "1,0,1", "--output", "o.png"],
        &["scale"],
    );
    assert_clean_failure(
        &dir,
        &["render", "--sphere", "1,3", "--output", "o.png"],
        &["stacks"],
    );
    assert_clean_failure(
        &dir,
        &["render", "--output", "no-such-dir/o.png"],
        &["no-such-dir"],
    );
    assert_clean_failure(
        &dir,
        &["--device", "no-such-gpu"],
        &["no-such-gpu", "apt-get install"],
    );
}

#[test]
fn no_driver_fails_with_one_line_naming_the_packages() {
    let dir = common::scratch("cli-no-driver");
    let out = Command::new(env!("CARGO_BIN_EXE_phongvk"))
        .current_dir(&dir)
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .output()
        .expect("run phongvk");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
    assert!(
        stderr.contains("apt-get install libvulkan1 mesa-vulkan-drivers"),
        "{stderr}"
    );
    assert!(!dir.join("lecture.png").exists());
}

#[test]
fn devices_lists_lavapipe_as_default() {
    if !common::needs_driver(
        ash::vk::DriverId::MESA_LLVMPIPE,
        "lavapipe is the default device",
    ) {
        return;
    }
    let out = common::on_the_default_device(Path::new("."), &["devices"]);
    assert!(out.status.success(), "{}", text(&out));
    assert!(
        text(&out).contains("MESA_LLVMPIPE") && text(&out).contains("(default)"),
        "{}",
        text(&out)
    );
}

/// The default device needs lavapipe's driver alone, so only it is opened;
/// a named device (even `--device lavapipe`) and a user's own driver
/// variable see every driver the loader finds, and so does `devices`
/// (`devices_lists_lavapipe_as_default`). Validated: the loader's warnings
/// about the drivers it skipped must not count as faults.
#[test]
fn only_lavapipes_driver_is_opened_unless_a_device_or_the_drivers_are_named() {
    if !common::needs_driver(
        ash::vk::DriverId::MESA_LLVMPIPE,
        "lavapipe is the default device",
    ) {
        return;
    }
    let dir = common::scratch("cli-drivers");
    let render = [
        "--trace", "render", "--width", "16", "--height", "16", "--output", "d.png",
    ];
    let drivers = |out: &Output| {
        assert!(out.status.success(), "{}", text(out));
        let log = text(out);
        let line = log
            .lines()
            .find(|l| l.contains("vkCreateInstance"))
            .unwrap_or_else(|| panic!("no vkCreateInstance line in:\n{log}"))
            .to_owned();
        assert!(!log.contains("[validation]"), "{log}");
        line
    };
    let default = drivers(&common::on_the_default_device(&dir, &render));
    assert!(
        default.contains("drivers: lavapipe's only (VK_LOADER_DRIVERS_SELECT=*lvp*)"),
        "{default}"
    );
    let named = drivers(&common::on_the_default_device(
        &dir,
        &[&["--device", "lavapipe"][..], &render[..]].concat(),
    ));
    assert!(
        named.contains("drivers: every one the loader finds"),
        "{named}"
    );
    let users = Command::new(env!("CARGO_BIN_EXE_phongvk"))
        .args(render)
        .current_dir(&dir)
        .env_remove("PHONGVK_DEVICE")
        .env("PHONGVK_VALIDATION", "1")
        .env("VK_LOADER_DRIVERS_SELECT", "*")
        .output()
        .expect("run phongvk");
    let users = drivers(&users);
    assert!(
        users.contains("drivers: every one the loader finds"),
        "{users}"
    );
}

#[test]
fn trace_prints_every_step_in_order() {
    let dir = common::scratch("cli-trace");
    let out = phongvk(
        &dir,
        &[
            "--trace", "render", "--width", "64", "--height", "64", "--output", "t.png",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    let log = text(&out);
    let steps = [
        "vkCreateInstance",
        "vkEnumeratePhysicalDevices",
        "vkCreateDevice",
        "vkCreateImage",
        "vkCreateGraphicsPipelines",
        "vkCmdPipelineBarrier2",
        "vkQueueSubmit2",
        "read back",
        "encode + write",
    ];
    let mut from = 0;
    for step in steps {
        let at = log[from..]
            .find(step)
            .unwrap_or_else(|| panic!("{step} missing or out of order in:\n{log}"));
        from += at;
    }
    assert!(
        log.contains("UNDEFINED -> COLOR_ATTACHMENT_OPTIMAL"),
        "barrier layouts are traced"
    );
    assert!(
        log.contains("HOST/HOST_READ"),
        "the host-read barrier is traced"
    );
}

/// A copy of phongvk's model shaders in `dir`, with `line` inserted after
/// model.frag's #extension line (a user's port, for `--shaders`).
fn user_port(dir: &Path, line: &str) -> PathBuf {
    let port = dir.join("port");
    std::fs::create_dir_all(&port).expect("port folder");
    let glsl = Path::new(env!("CARGO_MANIFEST_DIR")).join("glsl");
    for name in ["model.vert", "model_lighting.glsl"] {
        std::fs::copy(glsl.join(name), port.join(name)).expect("copy");
    }
    let extension = "#extension GL_GOOGLE_include_directive : require\n";
    let frag = std::fs::read_to_string(glsl.join("model.frag"))
        .expect("model.frag")
        .replacen(extension, &format!("{extension}{line}\n"), 1);
    std::fs::write(port.join("model.frag"), frag).expect("write");
    port
}

fn conformance_with(dir: &Path, port: &Path, filter: &str) -> Output {
    let catalog = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/conformance");
    phongvk(
        dir,
        &[
            "conformance",
            "--catalog",
            catalog.to_str().expect("path"),
            "--filter",
            filter,
            "--shaders",
            port.to_str().expect("path"),
            "--out",
            "report",
        ],
    )
}

#[test]
fn conformance_judges_a_users_shaders_by_the_raster_verdict() {
    let dir = common::scratch("cli-user-shaders");
    // A faithful port passes, and says which verdict judged it.
    let out = conformance_with(&dir, &user_port(&dir, ""), "exponent");
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    assert!(
        all.contains("raster verdict") && all.contains("0 failure(s)"),
        "{all}"
    );
    assert!(all.contains("no RelaxedPrecision"), "{all}");
    // A mediump port passes on lavapipe (which computes it in fp32), judged
    // by the half-precision column its SPIR-V asks for.
    let out = conformance_with(
        &dir,
        &user_port(&dir, "precision mediump float;"),
        "exponent",
    );
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    assert!(all.contains("half-precision column bounds"), "{all}");
    // A port with the wrong Phong exponent fails.
    let out = conformance_with(
        &dir,
        &user_port(&dir, "#define MUTANT_EXPONENT 1"),
        "exponent",
    );
    let all = text(&out);
    assert_eq!(out.status.code(), Some(1), "{all}");
    assert!(all.contains("FAILED exponent-"), "{all}");
    assert!(
        dir.join("report/cases").is_dir(),
        "failing cases write their images"
    );
}

#[test]
fn a_users_shader_that_does_not_compile_names_the_file_and_line() {
    let dir = common::scratch("cli-user-shaders-bad");
    let port = user_port(&dir, "this is not GLSL;");
    let out = conformance_with(&dir, &port, "exponent");
    let all = text(&out);
    assert_eq!(out.status.code(), Some(1), "{all}");
    assert!(
        all.contains("model.frag:") && all.contains("error"),
        "{all}"
    );
    assert!(!all.contains("panicked"), "{all}");
}

fn files_in(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .expect("list")
        .filter_map(Result::ok)
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).expect("read"),
            )
        })
        .collect();
    files.sort();
    files
}

#[test]
fn a_batch_split_over_two_processes_writes_the_same_bytes_as_one() {
    let base = [
        "render", "--sphere", "16,32", "--width", "96", "--height", "64", "--eye", "0,1,3",
        "--frames", "6", "--output", "spin.png",
    ];
    let whole = common::scratch("cli-batch-whole");
    let out = phongvk(&whole, &base);
    assert!(out.status.success(), "{}", text(&out));
    let names: Vec<String> = files_in(&whole).into_iter().map(|(n, _)| n).collect();
    assert_eq!(
        names,
        (0..6)
            .map(|k| format!("spin-{k:04}.png"))
            .collect::<Vec<_>>()
    );
    // Two processes, a half each, as a job array would run them.
    let split = common::scratch("cli-batch-split");
    for range in ["0..3", "3..6"] {
        let mut args = base.to_vec();
        args.extend(["--frame-range", range]);
        let out = phongvk(&split, &args);
        assert!(out.status.success(), "{}", text(&out));
    }
    assert!(
        files_in(&whole) == files_in(&split),
        "the halves differ from the whole"
    );
    // The plain loop writes the same bytes as the overlapped one.
    let plain = common::scratch("cli-batch-plain");
    let mut args = base.to_vec();
    args.push("--sequential");
    let out = phongvk(&plain, &args);
    assert!(out.status.success(), "{}", text(&out));
    assert!(files_in(&whole) == files_in(&plain), "--sequential differs");
    // The camera turns: consecutive frames differ, and frame 0 is the plain render.
    let frames = files_in(&whole);
    assert!(frames[0].1 != frames[1].1);
    let single = common::scratch("cli-batch-single");
    let mut args: Vec<&str> = base[..base.len() - 4].to_vec();
    args.extend(["--shading", "phong", "--output", "spin-0000.png"]);
    let out = phongvk(&single, &args);
    assert!(out.status.success(), "{}", text(&out));
    assert!(
        files_in(&single)[0].1 == frames[0].1,
        "frame 0 differs from a single render"
    );
}

#[test]
fn bad_batch_options_fail_cleanly() {
    let dir = common::scratch("cli-batch-bad");
    let base = [
        "render", "--sphere", "8,16", "--width", "32", "--height", "32",
    ];
    for (extra, words) in [
        (&["--frames", "0"][..], &["--frames"][..]),
        (
            &["--frames", "6", "--frame-range", "4..9"],
            &["4..9", "0..6"],
        ),
        (&["--frames", "6", "--frame-range", "3..3"], &["empty"]),
        (
            &["--frames", "6", "--output", "spin.tga"],
            &[".png", ".exr"],
        ),
    ] {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        assert_clean_failure(&dir, &args, words);
    }
}

#[test]
fn bench_quick_writes_its_table_csv_json_and_plot() {
    let dir = common::scratch("cli-bench");
    let out = phongvk(&dir, &["bench", "--quick", "--out", "report"]);
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    assert!(
        all.contains("Pareto frontier") && all.contains("×floor") && all.contains("targets:"),
        "{all}"
    );
    for name in ["table.txt", "bench.csv", "bench.json", "bench.png"] {
        assert!(
            dir.join("report").join(name).is_file(),
            "{name} missing:\n{all}"
        );
    }
    assert!(
        !dir.join("report/batch-frames").exists(),
        "the timed batch frames are removed"
    );
    let csv = std::fs::read_to_string(dir.join("report/bench.csv")).expect("csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (shape, shading, max) = (column("shape"), column("shading"), column("max_codes"));
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert!(rows.len() >= 20, "{csv}");
    // Phong shading of a plane interpolates position and normal exactly, so
    // only the f32 arithmetic (far below a code) and the rounding to 8 bits
    // (half a code) separate it from the f64 ground truth.
    let plane_phong: Vec<f64> = rows
        .iter()
        .filter(|r| r[shape] == "Plane" && r[shading] == "Phong")
        .map(|r| r[max].parse().expect("number"))
        .collect();
    assert!(!plane_phong.is_empty());
    assert!(plane_phong.iter().all(|m| *m <= 1.0), "{plane_phong:?}");
}
