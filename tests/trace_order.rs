//! `src/lib.rs`'s numbered tour of the flow is the default job's trace: each
//! step names the marks its lines carry in `phongvk --trace` ("Trace: `…`");
//! every Vulkan call the trace prints must carry a mark of some step, the
//! first trace line of each step must come after the first line of the step
//! before it, and every object the trace shows created it shows destroyed.
//! The manual's excerpt of the trace must still be what the run prints.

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

/// The default job's `--trace` lines.
fn default_job_trace(name: &str) -> Vec<String> {
    let dir = scratch(name);
    let out = phongvk(&dir, &["--trace"]);
    assert!(out.status.success(), "{}", text(&out));
    text(&out)
        .lines()
        .filter(|l| l.starts_with("[trace]"))
        .map(str::to_string)
        .collect()
}

/// A trace line's call or phase: the words after the memory columns, up to
/// the source location (`src/…:line`).
fn what(line: &str) -> &str {
    let after = line
        .split_once(" MiB ")
        .map_or("", |(_, rest)| rest)
        .trim_start();
    let end = after.find(" src/").unwrap_or(after.len());
    after[..end].trim_end()
}

#[test]
fn the_tour_in_lib_rs_is_in_the_order_the_trace_prints() {
    let steps = tour();
    assert!(
        steps.len() >= 11,
        "the tour's steps with trace marks: {steps:?}"
    );
    let trace = default_job_trace("trace-order");
    let mut previous: Option<(usize, &str)> = None;
    for (name, marks) in &steps {
        let first = marks
            .iter()
            .map(|mark| {
                trace
                    .iter()
                    .position(|l| l.contains(mark.as_str()))
                    .unwrap_or(usize::MAX)
            })
            .min()
            .expect("a mark");
        assert!(
            first != usize::MAX,
            "step {name}: no trace line carries any of {marks:?}:\n{}",
            trace.join("\n")
        );
        if let Some((at, before)) = previous {
            assert!(
                first > at,
                "step {name} (trace line {first}) runs before step {before} (line {at}):\n{}",
                trace.join("\n")
            );
        }
        previous = Some((first, name));
    }
    // The tour leaves no call out: each `vk…` line carries some step's mark.
    let marks: Vec<&String> = steps.iter().flat_map(|(_, m)| m).collect();
    let unmarked: Vec<&String> = trace
        .iter()
        .filter(|l| what(l).starts_with("vk"))
        .filter(|l| !marks.iter().any(|m| l.contains(m.as_str())))
        .collect();
    assert!(
        unmarked.is_empty(),
        "Vulkan calls the tour does not name:\n{}",
        unmarked
            .iter()
            .map(|l| l.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn the_trace_shows_every_call_with_its_source_line_and_everything_destroyed() {
    let trace = default_job_trace("trace-complete");
    // Each line names the source line that made it.
    for line in &trace {
        let (_, at) = call_and_location(line);
        let (file, number) = at
            .rsplit_once(':')
            .unwrap_or_else(|| panic!("no source location in {line:?}"));
        assert!(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join(file)
                .is_file()
                && number.parse::<u32>().is_ok_and(|n| n > 0),
            "{at} in {line:?} is not a line of a source file"
        );
    }
    let count = |name: &str| trace.iter().filter(|l| what(l) == name).count();
    // Recording is in the trace, call by call: one frame, three draws.
    for (call, at_least) in [
        ("vkBeginCommandBuffer", 1),
        ("vkCmdPipelineBarrier2", 3),
        ("vkCmdBeginRendering", 1),
        ("vkCmdBindPipeline", 1),
        ("vkCmdSetViewport", 3),
        ("vkCmdBindDescriptorSets", 3),
        ("vkCmdBindVertexBuffers", 3),
        ("vkCmdBindIndexBuffer", 3),
        ("vkCmdDrawIndexed", 3),
        ("vkCmdEndRendering", 1),
        ("vkCmdCopyImageToBuffer", 1),
        ("vkEndCommandBuffer", 1),
        ("vkQueueSubmit2", 1),
        ("vkWaitForFences", 1),
    ] {
        assert!(
            count(call) >= at_least,
            "{call}: {} lines, expected at least {at_least}:\n{}",
            count(call),
            trace.join("\n")
        );
    }
    // A single render is a single frame: one command buffer, one fence.
    assert_eq!(count("vkAllocateCommandBuffers"), 1, "{}", trace.join("\n"));
    assert_eq!(count("vkCreateFence"), 1, "{}", trace.join("\n"));
    // The first barrier waits on nothing, and says so.
    let first_barrier = trace
        .iter()
        .find(|l| what(l) == "vkCmdPipelineBarrier2")
        .expect("a barrier");
    assert!(
        first_barrier.contains("UNDEFINED -> ") && first_barrier.contains("NONE/NONE ->"),
        "{first_barrier}"
    );
    // Everything created is destroyed: instance, device and every child.
    for (create, destroy) in [
        ("vkCreateInstance", "vkDestroyInstance"),
        (
            "vkCreateDebugUtilsMessengerEXT",
            "vkDestroyDebugUtilsMessengerEXT",
        ),
        ("vkCreateDevice", "vkDestroyDevice"),
        ("vkCreateImage", "vkDestroyImage"),
        ("vkCreateImageView", "vkDestroyImageView"),
        ("vkAllocateMemory", "vkFreeMemory"),
        ("vkMapMemory", "vkUnmapMemory"),
        ("vkCreateBuffer", "vkDestroyBuffer"),
        ("vkCreateCommandPool", "vkDestroyCommandPool"),
        ("vkCreateFence", "vkDestroyFence"),
        (
            "vkCreateDescriptorSetLayout",
            "vkDestroyDescriptorSetLayout",
        ),
        ("vkCreatePipelineLayout", "vkDestroyPipelineLayout"),
        ("vkCreateShaderModule", "vkDestroyShaderModule"),
        ("vkCreateGraphicsPipelines", "vkDestroyPipeline"),
        ("vkCreateDescriptorPool", "vkDestroyDescriptorPool"),
    ] {
        assert!(count(create) > 0, "no {create}:\n{}", trace.join("\n"));
        assert_eq!(
            count(create),
            count(destroy),
            "{create} and {destroy}:\n{}",
            trace.join("\n")
        );
    }
    // The device goes after its last child, the instance after the device.
    let last = |name: &str| trace.iter().rposition(|l| what(l) == name).unwrap();
    let device = last("vkDestroyDevice");
    for child in [
        "vkDestroyImage",
        "vkDestroyBuffer",
        "vkFreeMemory",
        "vkDestroyCommandPool",
    ] {
        assert!(last(child) < device, "{child} after vkDestroyDevice");
    }
    assert!(device < last("vkDestroyInstance"));
}

/// A trace line's call and source location: what an excerpt of the trace
/// must still match once times and memory are left aside.
fn call_and_location(line: &str) -> (String, String) {
    let at = line
        .split_whitespace()
        .find(|w| w.starts_with("src/"))
        .unwrap_or("")
        .to_string();
    (what(line).to_string(), at)
}

/// A trace line's call, source location and parameters: everything but
/// the times and the memory, which differ from run to run.
fn shown(line: &str) -> (String, String, String) {
    let (call, at) = call_and_location(line);
    let details = line
        .split_once(&format!(" {at} "))
        .map_or("", |(_, rest)| rest)
        .trim()
        .to_string();
    (call, at, details)
}

/// One line of the manual's excerpt: a trace line, or `…` for lines left out.
enum Excerpt<'a> {
    Line(&'a str),
    LeftOut,
}

/// Where the excerpt (from `e` on) fails to be the trace (from `p` on), the
/// furthest it got: `Ok` when it is the trace there. A `…` stands for one or
/// more lines, each a call from a source line the excerpt shows above it.
fn excerpt_matches(
    excerpt: &[Excerpt],
    e: usize,
    trace: &[(String, String, String)],
    p: usize,
) -> Result<(), (usize, usize)> {
    let Some(line) = excerpt.get(e) else {
        return Ok(());
    };
    match line {
        Excerpt::Line(l) => {
            if trace.get(p) == Some(&shown(l)) {
                excerpt_matches(excerpt, e + 1, trace, p + 1)
            } else {
                Err((e, p))
            }
        }
        Excerpt::LeftOut => {
            let before: Vec<(String, String)> = excerpt[..e]
                .iter()
                .filter_map(|x| match x {
                    Excerpt::Line(l) => Some(call_and_location(l)),
                    Excerpt::LeftOut => None,
                })
                .collect();
            let mut furthest = (e, p);
            let mut end = p;
            while end < trace.len()
                && before.contains(&(trace[end].0.clone(), trace[end].1.clone()))
            {
                end += 1;
                match excerpt_matches(excerpt, e + 1, trace, end) {
                    Ok(()) => return Ok(()),
                    Err(f) => furthest = furthest.max(f),
                }
            }
            Err(furthest)
        }
    }
}

/// The manual's excerpt of the default job's trace (the teaching chapter,
/// `src/manual/reading_the_code.md`) is a stretch of what the run prints,
/// line for line: every call, its source line and its parameters, in the
/// run's order, with nothing between left out but where a `…` line stands
/// for calls the excerpt already shows (the other objects' draws).
#[test]
fn the_manual_s_trace_excerpt_is_what_the_default_job_prints() {
    let chapter = include_str!("../src/manual/reading_the_code.md");
    let excerpt: Vec<Excerpt> = chapter
        .lines()
        .map(str::trim)
        .filter_map(|l| {
            if l.starts_with("[trace]") {
                Some(Excerpt::Line(l))
            } else if l == "…" {
                Some(Excerpt::LeftOut)
            } else {
                None
            }
        })
        .collect();
    assert!(
        excerpt.len() >= 10 && matches!(excerpt.first(), Some(Excerpt::Line(_))),
        "src/manual/reading_the_code.md: no trace excerpt of 10 lines or more starting with a [trace] line"
    );
    let trace = default_job_trace("trace-manual");
    let printed: Vec<(String, String, String)> = trace.iter().map(|l| shown(l)).collect();
    // The excerpt starts at some line of the trace; keep the start that
    // matched furthest, for the message.
    let mut furthest = (0, 0);
    for start in 0..printed.len() {
        match excerpt_matches(&excerpt, 0, &printed, start) {
            Ok(()) => return,
            Err(f) => furthest = furthest.max(f),
        }
    }
    let (e, p) = furthest;
    let wanted = match &excerpt[e] {
        Excerpt::Line(l) => format!("{:?}", shown(l)),
        Excerpt::LeftOut => "… (only calls from source lines shown above it)".to_string(),
    };
    let got = printed
        .get(p)
        .map_or("the trace's end".to_string(), |l| format!("{l:?}"));
    panic!(
        "src/manual/reading_the_code.md's trace excerpt is not what the default job prints: \
         its line {} of {} is {wanted}, where the run printed {got} (trace line {}).\n\
         If the code moved, regenerate the excerpt: `cargo build --release`, then in an empty \
         folder `PHONGVK_VALIDATION=1 $CARGO_TARGET_DIR/release/phongvk --trace`, and copy its lines \
         from vkBeginCommandBuffer to vkWaitForFences into the chapter (the first object's draw \
         in full, a `…` line for the other objects'), and update the commit its provenance names.\n\
         The run's trace:\n{}",
        e + 1,
        excerpt.len(),
        p + 1,
        trace.join("\n")
    );
}

/// The run above shows the default job's calls; this reads the source for
/// the rest (MSAA, textures, batches, error paths): every Vulkan call made
/// in `src/vulkan/` is inside a `trace::call(…)`, or followed within its
/// statement by the `trace::step(…)` that times it. The barriers are the
/// one exception: `barriers::record` prints a line per barrier just before
/// its one `vkCmdPipelineBarrier2`.
#[test]
fn every_vulkan_call_in_the_source_is_traced() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/vulkan");
    let prefixes = [
        "create_",
        "destroy_",
        "allocate_",
        "free_",
        "bind_",
        "get_",
        "cmd_",
        "begin_",
        "end_",
        "queue_",
        "wait_",
        "reset_",
        "map_",
        "unmap_",
        "flush_",
        "invalidate_",
        "update_",
        "enumerate_",
        "try_enumerate_",
        "device_wait_",
    ];
    let handles = [
        "d.",
        "device.",
        "instance.",
        "entry.",
        "vk_instance.",
        "debug_utils.",
    ];
    let mut untraced = Vec::new();
    let mut calls = 0;
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            // Where on the line a Vulkan call starts, if one does.
            let call_at = handles
                .iter()
                .flat_map(|h| {
                    code.match_indices(h).filter_map(move |(at, _)| {
                        let before = code[..at].chars().last();
                        let rest = &code[at + h.len()..];
                        let is_call = !before.is_some_and(|c| c.is_alphanumeric() || c == '_')
                            && prefixes.iter().any(|p| rest.starts_with(p))
                            && rest.split('(').next().is_some_and(|name| {
                                name.chars().all(|c| {
                                    c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'
                                })
                            })
                            && rest.contains('(');
                        is_call.then_some(at)
                    })
                })
                .min();
            let Some(call_at) = call_at else { continue };
            if file.ends_with("barriers.rs") && code.contains("cmd_pipeline_barrier2") {
                continue;
            }
            calls += 1;
            // The source up to where the call starts.
            let before = format!(
                "{}\n{}",
                lines[i.saturating_sub(15)..i].join("\n"),
                &code[..call_at]
            );
            let after = lines[i..(i + 30).min(lines.len())].join("\n");
            // Inside a `trace::call(`: its parenthesis is still open here
            // (a detail closure may hold statements of its own).
            let wrapped = before.match_indices("trace::call(").any(|(at, open)| {
                let mut depth = 0i32;
                for c in before[at + open.len() - 1..].chars() {
                    match c {
                        '(' => depth += 1,
                        ')' => depth -= 1,
                        _ => {}
                    }
                    if depth == 0 {
                        return false;
                    }
                }
                depth > 0
            });
            let timed = after
                .find("trace::step(")
                .is_some_and(|at| after[..at].matches(";\n").count() <= 3);
            if !(wrapped || timed) {
                untraced.push(format!("{}:{}: {}", file.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(
        calls >= 60,
        "only {calls} Vulkan calls found in src/vulkan/"
    );
    assert!(
        untraced.is_empty(),
        "untraced Vulkan calls:\n{}",
        untraced.join("\n")
    );
}

/// The numbers a module's opening line gives as its steps: `//! Steps 4
/// and 8–10: …` is 4, 8, 9 and 10; a module without "Step" gives none.
fn header_steps(file: &str) -> Option<Vec<u32>> {
    let head = file.lines().next()?.strip_prefix("//! Step")?;
    let numbers = head.split(':').next()?;
    let mut steps = Vec::new();
    for part in numbers.split(|c: char| c == ',' || c.is_whitespace()) {
        let part = part.trim_start_matches('s');
        if let Some((a, b)) = part.split_once('–') {
            let (a, b): (u32, u32) = (a.parse().ok()?, b.parse().ok()?);
            steps.extend(a..=b);
        } else if let Ok(n) = part.parse() {
            steps.push(n);
        }
    }
    Some(steps)
}

#[test]
fn each_vulkan_module_s_opening_line_names_the_tour_steps_that_link_it() {
    let lib = include_str!("../src/lib.rs");
    let flow = &lib[lib.find("## The flow").unwrap()..lib.find("## The house").unwrap()];
    // Step number → the text of the step, as the tour numbers them.
    let mut step: Option<u32> = None;
    let mut checked = 0;
    let mut wrong = Vec::new();
    for line in flow.lines().map(|l| l.trim_start_matches("//!").trim()) {
        if let Some((n, _)) = line.split_once(". **") {
            step = n.parse().ok();
        }
        let Some(n) = step else { continue };
        for link in line.split("[`vulkan::").skip(1) {
            let module = link.split('`').next().unwrap_or("");
            let path = format!("{}/src/vulkan/{module}.rs", env!("CARGO_MANIFEST_DIR"));
            let text = std::fs::read_to_string(&path).unwrap_or_else(|_| panic!("{path}"));
            if let Some(steps) = header_steps(&text) {
                checked += 1;
                if !steps.contains(&n) {
                    wrong.push(format!(
                        "src/vulkan/{module}.rs says steps {steps:?}; the tour links it in step {n}"
                    ));
                }
            }
        }
    }
    assert!(checked >= 10, "only {checked} links checked");
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
