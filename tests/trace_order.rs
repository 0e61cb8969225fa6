//! `src/lib.rs`'s numbered tour of the flow is in the order the default job
//! runs it: each step names the marks its lines carry in `phongvk --trace`
//! ("Trace: `…`"), and the first trace line of each step must come after the
//! first line of the step before it.

mod common;

use common::{phongvk, scratch, text};

/// Each numbered step of the tour in `src/lib.rs`'s "The flow", with the
/// trace marks it names.
fn tour() -> Vec<(String, Vec<String>)> {
    let lib = include_str!("../src/lib.rs");
    let flow: Vec<&str> = lib
        .lines()
        .map(|l| l.trim_start_matches("//!").trim())
        .skip_while(|l| *l != "## The flow")
        .take_while(|l| !l.starts_with("## The house"))
        .collect();
    let mut steps: Vec<(String, String)> = Vec::new();
    // A step's text runs to the next step or the first blank line.
    let mut open = false;
    for line in flow {
        if line.is_empty() {
            open = false;
            continue;
        }
        let numbered = line
            .split_once(". **")
            .filter(|(n, _)| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()));
        match numbered {
            Some((n, rest)) => {
                open = true;
                let name = format!("{n}. {}", rest.split("**").next().unwrap_or(""));
                steps.push((name, line.into()));
            }
            None if open => {
                if let Some(last) = steps.last_mut() {
                    last.1.push(' ');
                    last.1.push_str(line);
                }
            }
            None => {}
        }
    }
    steps
        .into_iter()
        .filter_map(|(name, text)| {
            let (_, marks) = text.split_once("Trace: ")?;
            let marks: Vec<String> = marks
                .split('`')
                .skip(1)
                .step_by(2)
                .map(str::to_string)
                .collect();
            Some((name, marks))
        })
        .collect()
}

#[test]
fn the_tour_in_lib_rs_is_in_the_order_the_trace_prints() {
    let steps = tour();
    assert!(
        steps.len() >= 10,
        "the tour's steps with trace marks: {steps:?}"
    );
    let dir = scratch("trace-order");
    let out = phongvk(&dir, &["--trace"]);
    assert!(out.status.success(), "{}", text(&out));
    let trace: Vec<String> = text(&out)
        .lines()
        .filter(|l| l.starts_with("[trace]"))
        .map(str::to_string)
        .collect();
    let mut previous: Option<(usize, &str)> = None;
    for (name, marks) in &steps {
        let first = marks
            .iter()
            .map(|mark| {
                trace
                    .iter()
                    .position(|l| l.contains(mark.as_str()))
                    .unwrap_or_else(|| {
                        panic!(
                            "step {name}: no trace line carries `{mark}`:\n{}",
                            trace.join("\n")
                        )
                    })
            })
            .min()
            .expect("a mark");
        if let Some((at, before)) = previous {
            assert!(
                first > at,
                "step {name} (trace line {first}) runs before step {before} (line {at}):\n{}",
                trace.join("\n")
            );
        }
        previous = Some((first, name));
    }
}
