//! `phongvk stress` with its scenes in worker processes, as a user runs it:
//! 40 scenes, 2 workers, at most 15 scenes a process — each worker's 20 as
//! a child of 15 and one of 5, 4 in all — merged into one report whose
//! totals are the run's; the same run again draws the same scenes; and a
//! child that fails fails the run, naming its scenes.

mod common;

use common::{phongvk, text};

use phongvk::suite::stress::HAZARDS;

fn run_40(dir: &std::path::Path, json: &str) -> (String, serde_json::Value) {
    let out = phongvk(
        dir,
        &[
            "stress",
            "--scenes",
            "40",
            "--jobs",
            "2",
            "--scenes-per-process",
            "15",
            "--seed",
            "5",
            "--json",
            json,
        ],
    );
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    let report = std::fs::read(dir.join(json)).expect("the report's JSON");
    (
        all,
        serde_json::from_slice(&report).expect("the JSON parses"),
    )
}

#[test]
fn forty_scenes_in_four_processes_merge_to_the_run_s_totals() {
    let dir = common::scratch("stress-processes");
    let (all, report) = run_40(&dir, "report.json");
    assert!(
        all.contains("the run used 4 processes of ≤ 15 scenes"),
        "{all}"
    );
    for field in [
        "scenes",
        "classes",
        "validation",
        "resident",
        "memory",
        "processes",
        "scenes_per_process",
        "seconds",
    ] {
        assert!(report.get(field).is_some(), "no {field} in {report}");
    }
    assert_eq!(report["processes"], 4);
    assert_eq!(report["scenes_per_process"], 15);
    assert_eq!(report["scenes"], 40);
    let classes = report["classes"].as_array().expect("classes");
    assert_eq!(classes.len(), HAZARDS.len());
    let per_hazard: u64 = classes
        .iter()
        .map(|c| c[1]["scenes"].as_u64().expect("a count"))
        .sum();
    assert_eq!(per_hazard, 40);
    let pixels: u64 = classes
        .iter()
        .map(|c| c[1]["full_pixels"].as_u64().expect("a count"))
        .sum();
    assert!(pixels > 0, "{report}");
    assert_eq!(report["validation"].as_array().map(Vec::len), Some(0));
    // One memory sample pair per worker, from its children: both read.
    let resident = report["resident"].as_array().expect("resident");
    assert_eq!(resident.len(), 2);
    for worker in resident {
        assert_eq!(worker["scenes"], 20);
        assert!(worker["tenth_kib"].as_u64() > Some(0), "{worker}");
        assert!(worker["end_kib"].as_u64() > Some(0), "{worker}");
    }
    // 20 scenes a worker: too few for the memory rule, which says so.
    assert!(report["memory"].get("NotJudged").is_some(), "{report}");

    // Each chunk's seed comes from (seed, worker, chunk): the same run
    // draws the same scenes and merges to the same figures.
    let (_, again) = run_40(&dir, "again.json");
    assert_eq!(again["classes"], report["classes"]);
}

#[test]
fn a_child_that_fails_fails_the_run_naming_its_scenes() {
    let dir = common::scratch("stress-child-fails");
    // The parent makes no device of its own: the children's is the first
    // to meet the missing one, and the first child exits 1.
    let out = phongvk(
        &dir,
        &[
            "--device",
            "no-such-device",
            "stress",
            "--scenes",
            "4",
            "--scenes-per-process",
            "2",
        ],
    );
    let all = text(&out);
    assert_eq!(out.status.code(), Some(1), "{all}");
    assert!(!all.contains("panicked"), "{all}");
    for words in [
        "the stress child for worker 0 chunk 0 (2 scenes",
        "--seed 1",
        "failed (exit status: 1)",
        "the last lines of its stderr",
        "no device named like \"no-such-device\"",
    ] {
        assert!(
            all.contains(words),
            "the error should say {words:?}:\n{all}"
        );
    }
}
