//! `phongvk bench --process` and `--png` as a user runs them, checked for
//! structure, never for speed: the runs counted and alternating, the JSON's
//! fields, and a failing child named with its exit status. The children are
//! `phongvk --version` and trivial shell commands, so nothing here needs
//! Vulkan or takes time worth measuring.

mod common;

use common::{phongvk, scratch, text};

#[test]
fn process_runs_alternate_and_the_json_holds_every_run() {
    let dir = scratch("bench-process");
    let out = phongvk(
        &dir,
        &[
            "bench",
            "--process",
            "--runs",
            "3",
            "--warmup",
            "1",
            "--against",
            "true",
            "--out",
            "report",
            "--",
            "--version",
        ],
    );
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    // Each run printed as it ends: A, B, A, B, … with the warm-up first.
    let runs: Vec<&str> = all.lines().filter(|l| l.starts_with("run ")).collect();
    assert_eq!(runs.len(), 8, "{all}");
    for (i, line) in runs.iter().enumerate() {
        let side = if i % 2 == 0 { " A" } else { " B" };
        assert!(
            line.contains(side),
            "run {} should be {side}: {line}",
            i + 1
        );
        assert_eq!(line.contains("warm-up"), i < 2, "{line}");
    }
    assert!(all.contains("A / B:"), "{all}");

    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("report/process.json")).expect("process.json"),
    )
    .expect("valid JSON");
    assert_eq!(json["runs"], 3);
    assert_eq!(json["warmup"], 1);
    let samples = json["samples"].as_array().expect("samples");
    assert_eq!(samples.len(), 8);
    let sides: Vec<&str> = samples
        .iter()
        .map(|s| s["side"].as_str().unwrap())
        .collect();
    assert_eq!(sides, ["A", "B", "A", "B", "A", "B", "A", "B"]);
    for s in samples {
        assert!(s["wall_s"].as_f64().unwrap() > 0.0, "{s}");
        assert!(s["peak_rss_kib"].as_u64().unwrap() > 0, "{s}");
    }
    assert!(json["a"]["command"]
        .as_str()
        .unwrap()
        .ends_with("phongvk --version"));
    assert_eq!(json["b"]["command"], "true");
    for key in ["wall_ratio", "rss_ratio"] {
        assert!(json[key].as_f64().unwrap() > 0.0, "{key}: {json}");
    }
    for side in ["a", "b"] {
        for key in ["wall_median_s", "wall_min_s", "wall_max_s"] {
            assert!(json[side][key].as_f64().is_some(), "{side}.{key}");
        }
        for key in ["rss_median_kib", "rss_min_kib", "rss_max_kib"] {
            assert!(json[side][key].as_u64().is_some(), "{side}.{key}");
        }
    }
}

#[test]
fn a_failing_reference_is_named_with_its_exit_status() {
    let dir = scratch("bench-process-fails");
    let out = phongvk(
        &dir,
        &[
            "bench",
            "--process",
            "--runs",
            "2",
            "--against",
            "echo broken >&2; exit 7",
            "--",
            "--version",
        ],
    );
    let all = text(&out);
    assert_eq!(out.status.code(), Some(1), "{all}");
    assert!(all.contains("exit status 7"), "{all}");
    assert!(
        all.contains("broken"),
        "its standard error is quoted: {all}"
    );
    assert!(!all.contains("panicked"), "{all}");
}

#[test]
fn a_failing_phongvk_command_is_named_too() {
    let dir = scratch("bench-process-a-fails");
    let out = phongvk(
        &dir,
        &[
            "bench",
            "--process",
            "--against",
            "true",
            "--",
            "render",
            "--obj",
            "missing.obj",
        ],
    );
    let all = text(&out);
    assert_eq!(out.status.code(), Some(1), "{all}");
    assert!(all.contains("exit status 1"), "{all}");
    assert!(all.contains("missing.obj"), "{all}");
}

#[test]
fn process_needs_a_command_and_a_reference() {
    let dir = scratch("bench-process-usage");
    let out = phongvk(&dir, &["bench", "--process", "--against", "true"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains("after `--`"), "{}", text(&out));
    let out = phongvk(&dir, &["bench", "--process", "--", "--version"]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "clap's usage error: {}",
        text(&out)
    );
}

#[test]
fn png_measures_every_setting_and_marks_one_choice() {
    let dir = scratch("bench-png");
    let image = dir.join("in.png");
    let (w, h) = (48u32, 32u32);
    let rgba: Vec<u8> = (0..w * h)
        .flat_map(|i| [(i % w * 5) as u8, (i / w * 7) as u8, 90, 255])
        .collect();
    phongvk::output::write_png(&image, w, h, &rgba).expect("write the input");
    let out = phongvk(
        &dir,
        &["bench", "--png", "in.png", "--runs", "1", "--out", "report"],
    );
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("report/png.json")).expect("png.json"),
    )
    .expect("valid JSON");
    let rows = json.as_array().expect("rows");
    assert_eq!(rows.len(), phongvk::bench::png_choice::settings().len());
    assert_eq!(rows.iter().filter(|r| r["chosen"] == true).count(), 1);
    assert_eq!(rows.iter().filter(|r| r["default"] == true).count(), 1);
    assert!(all.contains("fastest in class"), "{all}");

    let out = phongvk(&dir, &["bench", "--png", "missing.png"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out));
    assert!(text(&out).contains("missing.png"), "{}", text(&out));
}
