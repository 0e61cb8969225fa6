//! The stress run's memory rule on made-up samples, so it is seen to fail:
//! growth past 1.1x between a tenth and the end fails the run (and its
//! report), flat passes, a run too short for its tenth to follow the warm-up
//! is not judged. No device: the rule is arithmetic on the samples.

use phongvk::suite::stress::memory::{Resident, Verdict, GROWTH_LIMIT, MIN_SCENES};
use phongvk::suite::stress::report::{ClassReport, StressReport};
use phongvk::suite::stress::HAZARDS;

fn worker(scenes: u32, tenth_kib: u64, end_kib: u64) -> Resident {
    Resident {
        scenes,
        tenth_kib,
        end_kib,
    }
}

#[test]
fn the_issue_s_growth_fails_and_names_both_sizes() {
    // The issue's run: 159 MiB after a tenth of 10 000 scenes, 377 MiB at the end.
    let grew = worker(10_000, 159 * 1024, 377 * 1024);
    let verdict = Verdict::of(&[grew]);
    assert_eq!(verdict, Verdict::Grew(grew));
    assert!(!verdict.passed());
    let line = verdict.to_string();
    assert!(
        line.contains("grew from 162816 to 386048 KiB") && line.contains("more than 1.1x"),
        "{line}"
    );
}

#[test]
fn flat_passes_and_the_limit_itself_is_allowed() {
    assert_eq!(
        Verdict::of(&[worker(5_000, 150_000, 152_000)]),
        Verdict::Flat
    );
    // end = 1.1 x tenth exactly: allowed (the rule is end <= 1.1 x tenth);
    // a KiB more is not.
    assert_eq!(
        Verdict::of(&[worker(5_000, 100_000, 110_000)]),
        Verdict::Flat
    );
    assert!(!Verdict::of(&[worker(5_000, 100_000, 110_001)]).passed());
    assert!((GROWTH_LIMIT - 1.1).abs() < 1e-12);
}

#[test]
fn one_worker_that_grew_fails_the_run() {
    let flat = worker(5_000, 150_000, 151_000);
    let grew = worker(5_000, 150_000, 200_000);
    assert_eq!(Verdict::of(&[flat, grew]), Verdict::Grew(grew));
}

#[test]
fn a_run_too_short_for_the_warm_up_is_not_judged() {
    // 400 scenes a worker: a tenth is 40 scenes, inside the warm-up, where
    // growth says nothing. The run is not failed, and the report says why.
    let verdict = Verdict::of(&[worker(400, 100_000, 150_000)]);
    assert!(matches!(verdict, Verdict::NotJudged(_)), "{verdict:?}");
    assert!(verdict.passed());
    assert!(verdict.to_string().contains("not judged"), "{verdict}");
    // One short worker is enough: its tenth is in the warm-up.
    assert!(matches!(
        Verdict::of(&[worker(MIN_SCENES, 1, 2), worker(MIN_SCENES - 1, 1, 2)]),
        Verdict::NotJudged(_)
    ));
    // No sample read (not Linux): not judged either, not a pass by 0 <= 0.
    assert!(matches!(
        Verdict::of(&[worker(MIN_SCENES, 0, 0)]),
        Verdict::NotJudged(_)
    ));
}

#[test]
fn the_report_fails_on_growth_alone() {
    let report = |resident: Resident| StressReport {
        scenes: 10_000,
        classes: HAZARDS
            .iter()
            .map(|&h| (h, ClassReport::default()))
            .collect(),
        validation: Vec::new(),
        resident: vec![resident],
        memory: Verdict::of(&[resident]),
        processes: 1,
        scenes_per_process: 0,
        seconds: 1.0,
    };
    let flat = report(worker(10_000, 150_000, 151_000));
    assert!(flat.passed(), "{flat}");
    let grew = report(worker(10_000, 150_000, 300_000));
    assert!(!grew.passed());
    assert!(
        grew.to_string()
            .contains("resident memory grew from 150000 to 300000 KiB (2.00x)"),
        "{grew}"
    );
}
