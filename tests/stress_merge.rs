//! Merging worker processes' reports (`ClassReport::combine`), on made-up
//! figures, no device: counts and histograms add, worst figures take the
//! larger, the "first" descriptions stay with the earlier report and the
//! widest set's place comes with the widest set; and two halves combined
//! are what merging every scene into one report gives. A report survives
//! its JSON (the child's way to the parent) unchanged.

use phongvk::lecture::lighting::Mode;
use phongvk::model::params::Shading;
use phongvk::reference::interval::conditioning::Cause;
use phongvk::suite::stress::report::ClassReport;
use phongvk::suite::stress::{Hazard, StressCase};

fn made_up(k: usize) -> ClassReport {
    ClassReport {
        scenes: 1,
        failures: usize::from(k == 3),
        non_finite: k % 2,
        full_pixels: 100 + k,
        well_conditioned: 90 + k,
        worst_error: [0.5, 1.5, 1.0, 0.0][k % 4],
        widest_bound: [3, 40, 7, 40][k % 4],
        widest_where: format!("widest of scene {k}"),
        width_histogram: [k, 1, 2, 3, 4],
        exact_histogram: [1, k, 0, 0, 1],
        floor_histogram: [2, 2, k, 0, 0],
        floor_covered: [3, 0, 0, k, 0],
        floor_outside: k / 2,
        wide_by_cause: match k % 3 {
            0 => vec![(Cause::ALL[1], 2)],
            1 => vec![(Cause::ALL[0], 1), (Cause::ALL[1], k)],
            _ => Vec::new(),
        },
        wide_unexplained: k % 3,
        first_unexplained: if k % 3 == 0 {
            String::new()
        } else {
            format!("unexplained in scene {k}")
        },
        stable_pixels: 50 + k,
        worst_stability: [0, 1, 1, 0][k % 4],
        first_failure: if k == 3 {
            "scene 3 failed".into()
        } else {
            String::new()
        },
    }
}

fn case() -> StressCase {
    StressCase {
        hazard: Hazard::Shininess,
        shading: Shading::Phong,
        mode: Mode::BlinnPhong,
        transfer: 0,
        two_sided: false,
        knobs: [0.0; 3],
        direction: [0.0; 3],
        exact: false,
    }
}

/// The figures of scenes `ks` merged one scene at a time, as a worker does.
fn merged(ks: impl Iterator<Item = usize>) -> ClassReport {
    let mut class = ClassReport::default();
    for k in ks {
        let one = made_up(k);
        let failure = (!one.first_failure.is_empty()).then(|| one.first_failure.clone());
        class.merge(&one, failure.as_ref(), &case());
    }
    class
}

#[test]
fn combine_sums_counts_and_keeps_the_maxima() {
    let (a, b) = (made_up(0), made_up(1));
    let mut both = a.clone();
    both.combine(&b);
    assert_eq!(both.scenes, 2);
    assert_eq!(both.full_pixels, 201);
    assert_eq!(both.well_conditioned, 181);
    assert_eq!(both.non_finite, 1);
    assert_eq!(both.stable_pixels, 101);
    assert_eq!(both.width_histogram, [1, 2, 4, 6, 8]);
    assert_eq!(both.exact_histogram, [2, 1, 0, 0, 2]);
    assert_eq!(both.wide_unexplained, 1);
    // Maxima: b holds the larger error, stability and set, and the set's
    // place comes with it.
    assert_eq!(both.worst_error, 1.5);
    assert_eq!(both.worst_stability, 1);
    assert_eq!(both.widest_bound, 40);
    assert_eq!(both.widest_where, "widest of scene 1");
    // Causes added by cause, in Cause order.
    assert_eq!(
        both.wide_by_cause,
        vec![(Cause::ALL[0], 1), (Cause::ALL[1], 3)]
    );
    // a had no unexplained channel, so b's is the first.
    assert_eq!(both.first_unexplained, "unexplained in scene 1");
    // Combining the other way round keeps the maxima and the sums.
    let mut other_way = b.clone();
    other_way.combine(&a);
    assert_eq!(other_way.worst_error, 1.5);
    assert_eq!(other_way.widest_where, "widest of scene 1");
    assert_eq!(other_way.full_pixels, 201);
}

#[test]
fn a_tie_keeps_the_earlier_widest_set_and_failures_add() {
    let mut first = made_up(1);
    first.combine(&made_up(3));
    // Both 40 codes: the earlier report's place stays.
    assert_eq!(first.widest_where, "widest of scene 1");
    assert_eq!(first.failures, 1);
    assert_eq!(first.first_failure, "scene 3 failed");
    let mut failed = made_up(3);
    failed.combine(&made_up(1));
    assert_eq!(failed.first_failure, "scene 3 failed");
}

#[test]
fn two_halves_combined_are_every_scene_merged_into_one() {
    let all = merged(0..8);
    let mut halves = merged(0..3);
    halves.combine(&merged(3..8));
    assert_eq!(halves, all);
    assert_eq!(all.scenes, 8);
    assert_eq!(all.failures, 1);
}

#[test]
fn a_report_survives_its_json() {
    let mut class = merged(0..5);
    // Every cause, so each name is read back.
    class.wide_by_cause = Cause::ALL.iter().map(|&c| (c, 1)).collect();
    let json = serde_json::to_string(&class).expect("to JSON");
    let back: ClassReport = serde_json::from_str(&json).expect("from JSON");
    assert_eq!(back, class);
    let wrong = json.replace(&format!("{:?}", Cause::ALL[0]), "NoSuchCause");
    let e = serde_json::from_str::<ClassReport>(&wrong).expect_err("an unknown cause");
    assert!(e.to_string().contains("NoSuchCause"), "{e}");
}
