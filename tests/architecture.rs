//! The layout's rules a compiler does not check, read from `src/`:
//!
//! - **No import cycle** between the library's modules. Each file under
//!   `src/` is a module; a file that names `crate::a::b::…` (or `super::…`)
//!   outside a comment depends on the deepest module that path reaches.
//! - **Layers.** The parts (the folders and loose files at the top of
//!   `src/`) are stacked in [`LAYERS`]: a part takes only from parts below
//!   it, never from one beside or above it. So `vulkan/` records what it is
//!   given without knowing the programs (`model/`, `lecture/`), the twins
//!   (`reference/`) or the suite; `reference/` twins the GLSL without knowing
//!   the model; and the types all of them share live in `shader_interface/`,
//!   below every one of them.
//! - **No two folders or files take from each other**, at every depth: in
//!   each folder, the graph of its entries (a child folder counted as one)
//!   is a DAG. The binary's `src/cli/` is held to it too. A folder's
//!   `mod.rs` is the folder itself, not one of its entries: it declares its
//!   children and may use them, and they may use what it holds (Rust's
//!   module tree: a child is inside its parent).
//! - **Sizes a reader can hold**: at most [`MAX_LOOSE_FILES`] loose files in
//!   `src/`, at most [`MAX_LONG_FILES`] files over [`LONG_FILE`] lines
//!   outside `src/bin/` (the one-file lecture is long by design), and no
//!   function over [`LONG_FUNCTION`] lines outside `src/vulkan/` (whose
//!   steps read top to bottom like renderheadless's) and `src/bin/`.
//!
//! Unit-test modules are left out of the imports: a test may use what it
//! tests with.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// `src/a/b.rs` → `a::b`, `src/a/mod.rs` → `a`, `src/lib.rs` → `` (the crate).
fn module_of(src: &Path, file: &Path) -> String {
    let relative = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = relative
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts.join("::")
}

/// The `.rs` files under `dir`: the library's, and with `cli` the
/// binary's `src/cli/` too (its modules are `cli::…`, as `src/main.rs`
/// declares them). `src/bin/` and `src/main.rs` are never modules here.
fn module_files(dir: &Path, cli: bool, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if name != "bin" && (cli || name != "cli") {
                module_files(&path, cli, out);
            }
        } else if path.extension().is_some_and(|e| e == "rs")
            && path.file_name().is_some_and(|n| n != "main.rs")
        {
            out.push(path);
        }
    }
}

/// module → the modules it imports (deepest module each path reaches; a
/// parent is no import, since a `mod.rs` only declares its children).
type Edges = BTreeMap<String, BTreeSet<String>>;

fn import_edges(cli: bool) -> Edges {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    module_files(&src, cli, &mut files);
    let modules: BTreeMap<String, PathBuf> = files
        .iter()
        .map(|f| (module_of(&src, f), f.clone()))
        .collect();
    assert!(modules.len() > 40, "found only {} modules", modules.len());
    let mut edges = Edges::new();
    for (module, file) in &modules {
        let text = std::fs::read_to_string(file).unwrap();
        // A file's unit tests may use whatever they test with; the layout
        // is about what the code itself imports.
        let text = without_test_modules(&text);
        let deps = edges.entry(module.clone()).or_default();
        for path in named_paths(module, &text) {
            let target = (1..=path.len())
                .rev()
                .map(|n| path[..n].join("::"))
                .find(|m| modules.contains_key(m));
            if let Some(target) = target {
                let is_ancestor = module.starts_with(&format!("{target}::"));
                if target != *module && !is_ancestor {
                    deps.insert(target);
                }
            }
        }
    }
    edges
}

/// The paths named in `text` outside comments, as `crate`-rooted segments.
fn named_paths(module: &str, text: &str) -> Vec<Vec<String>> {
    // Comments out, lines kept: a `use` group may span lines.
    let code: String = text
        .lines()
        .map(|line| line.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let mut paths = Vec::new();
    for (start, root) in [("crate::", None), ("super::", Some(()))] {
        let mut rest = code.as_str();
        while let Some(at) = rest.find(start) {
            let preceded = rest[..at]
                .chars()
                .last()
                .is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':');
            rest = &rest[at + start.len()..];
            if preceded {
                continue;
            }
            let prefix = match root {
                None => Vec::new(),
                Some(()) => {
                    let mut parent: Vec<String> = module.split("::").map(str::to_string).collect();
                    parent.pop();
                    parent
                }
            };
            for tail in expand(rest) {
                let mut path = prefix.clone();
                path.extend(tail);
                paths.push(path);
            }
        }
    }
    paths
}

/// The paths a `use` tail names: `a::b::c` is one, `a::{b, c::{d, e}}` is
/// three (`a::b`, `a::c::d`, `a::c::e`). Segments are lower-case names; a
/// type or `self` ends the path.
fn expand(text: &str) -> Vec<Vec<String>> {
    let name: String = text
        .chars()
        .take_while(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '_')
        .collect();
    if name.is_empty() || name == "self" {
        return vec![Vec::new()];
    }
    let after = &text[name.len()..];
    let tails = match after.strip_prefix("::") {
        Some(group) if group.starts_with('{') => group_items(&group[1..])
            .iter()
            .map(|item| item.trim())
            .filter(|item| !item.is_empty())
            .flat_map(expand)
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect(),
        Some(rest) => expand(rest),
        None => vec![Vec::new()],
    };
    tails
        .into_iter()
        .map(|tail| std::iter::once(name.clone()).chain(tail).collect())
        .collect()
}

/// The comma-separated items of a `{…}` group whose `{` is already read,
/// up to its matching `}` (nested groups kept whole).
fn group_items(text: &str) -> Vec<&str> {
    let (mut depth, mut start, mut items) = (0usize, 0usize, Vec::new());
    for (i, c) in text.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                items.push(&text[start..i]);
                return items;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&text[start..]);
    items
}

#[test]
fn the_library_modules_import_each_other_without_a_cycle() {
    let edges = import_edges(false);
    let graph: BTreeMap<&str, BTreeSet<&str>> = edges
        .iter()
        .map(|(m, deps)| (m.as_str(), deps.iter().map(String::as_str).collect()))
        .collect();
    if let Some(cycle) = find_cycle(&graph) {
        panic!("import cycle between modules: {}", cycle.join(" -> "));
    }
}

/// The parts of the library from the bottom up: a part may take from the
/// layers below its own, and from nothing beside or above it. `cli/` and
/// `main.rs` (the binary) stand above all of them.
const LAYERS: &[&[&str]] = &[
    // What every part reports through.
    &["trace", "warning"],
    // The meshes (their errors are the error type's).
    &["mesh"],
    &["error"],
    // Conventions, files and the shader interface: data every side shares.
    &["transform", "output", "glsl_compiler", "shader_interface"],
    // The Vulkan flow, and the Rust twins of the GLSL: neither knows the other.
    &["vulkan", "reference"],
    // The pixels a frame holds, as the checks read them.
    &["pixels"],
    // The two programs on the flow: the lecture's, then the full model.
    &["lecture"],
    &["model"],
    // What stands on the programs: the conformance suite and the benchmark.
    &["suite", "bench"],
    // The manual: chapters only, which may name anything below.
    &["manual"],
];

/// The top-level part of `module`: its first segment.
fn part(module: &str) -> &str {
    module.split("::").next().unwrap()
}

/// Each import that goes sideways or up in [`LAYERS`], as `from -> to`,
/// and each part no layer names.
fn layer_violations(edges: &Edges) -> Vec<String> {
    let layer_of = |p: &str| LAYERS.iter().position(|layer| layer.contains(&p));
    let mut wrong = Vec::new();
    for (module, deps) in edges {
        if module.is_empty() {
            // The crate root only declares the parts.
            continue;
        }
        let Some(from) = layer_of(part(module)) else {
            wrong.push(format!("{module}: its part is in no layer of LAYERS"));
            continue;
        };
        for dep in deps {
            if part(dep) == part(module) {
                continue;
            }
            match layer_of(part(dep)) {
                Some(to) if to < from => {}
                Some(to) => wrong.push(format!(
                    "{module} -> {dep}: layer {from} ({}) takes from layer {to} ({}), which is not below it",
                    part(module),
                    part(dep)
                )),
                None => wrong.push(format!("{dep}: its part is in no layer of LAYERS")),
            }
        }
    }
    wrong
}

#[test]
fn each_part_takes_only_from_the_layers_below_it() {
    let wrong = layer_violations(&import_edges(false));
    assert!(
        wrong.is_empty(),
        "imports against the layers:\n{}",
        wrong.join("\n")
    );
}

/// The graph of each folder's entries: an import `a::x::… -> a::y::…`
/// between two modules under folder `a` is an edge `a::x -> a::y` between
/// its entries (a file or a child folder); an import between a module and
/// its own ancestor is none (a parent declares its children). Returns each
/// pair of entries that take from each other, or a longer cycle, with the
/// imports that make it.
fn entry_cycles(edges: &Edges) -> Vec<String> {
    let mut lifted: BTreeMap<(String, String), Vec<String>> = BTreeMap::new();
    for (from, deps) in edges {
        for to in deps {
            let (a, b): (Vec<&str>, Vec<&str>) =
                (from.split("::").collect(), to.split("::").collect());
            let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
            if common >= a.len() || common >= b.len() {
                continue;
            }
            let entry = |p: &[&str]| p[..=common].join("::");
            lifted
                .entry((entry(&a), entry(&b)))
                .or_default()
                .push(format!("{from} -> {to}"));
        }
    }
    let graph: BTreeMap<&str, BTreeSet<&str>> =
        lifted.keys().fold(BTreeMap::new(), |mut g, (a, b)| {
            g.entry(a.as_str()).or_default().insert(b.as_str());
            g
        });
    let mut cycles = Vec::new();
    let mut seen = BTreeSet::new();
    // Every cycle is found by removing, one at a time, an edge of the one
    // found before; a pair taking from each other is the common case, so
    // list those first, then any longer cycle.
    for ((a, b), imports) in &lifted {
        if a < b {
            if let Some(back) = lifted.get(&(b.clone(), a.clone())) {
                cycles.push(format!(
                    "{a} and {b} take from each other: {}; {}",
                    imports.join(", "),
                    back.join(", ")
                ));
                seen.insert(a.clone());
            }
        }
    }
    if cycles.is_empty() {
        if let Some(cycle) = find_cycle(&graph) {
            let steps: Vec<String> = cycle
                .windows(2)
                .map(|w| lifted[&(w[0].to_string(), w[1].to_string())][0].clone())
                .collect();
            cycles.push(format!("{} ({})", cycle.join(" -> "), steps.join(", ")));
        }
    }
    cycles
}

#[test]
fn no_two_folders_or_files_take_from_each_other() {
    let cycles = entry_cycles(&import_edges(true));
    assert!(cycles.is_empty(), "{}", cycles.join("\n"));
}

/// At most this many `.rs` files directly in `src/` (`lib.rs` and `main.rs`
/// among them): the rest live in the folder of the part they belong to.
const MAX_LOOSE_FILES: usize = 8;
/// A file longer than this is a part that wants a folder of its own.
const LONG_FILE: usize = 600;
/// How many files outside `src/bin/` may be longer than [`LONG_FILE`].
const MAX_LONG_FILES: usize = 2;
/// A function longer than this is a list of steps that want names.
const LONG_FUNCTION: usize = 150;

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file under `src/` (the binary's and `src/bin/` included).
fn all_sources() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let mut out = Vec::new();
    walk(&src(), &mut out);
    out.sort();
    out
}

#[test]
fn src_has_few_loose_files_and_few_long_ones() {
    let src = src();
    let loose: Vec<String> = all_sources()
        .iter()
        .filter(|f| f.parent() == Some(src.as_path()))
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert!(
        loose.len() <= MAX_LOOSE_FILES,
        "{} loose files in src/ (at most {MAX_LOOSE_FILES}): {loose:?}",
        loose.len()
    );
    let long: Vec<String> = all_sources()
        .iter()
        .filter(|f| !f.starts_with(src.join("bin")))
        .filter_map(|f| {
            let lines = std::fs::read_to_string(f).unwrap().lines().count();
            (lines > LONG_FILE).then(|| format!("{} ({lines} lines)", f.display()))
        })
        .collect();
    assert!(
        long.len() <= MAX_LONG_FILES,
        "{} files over {LONG_FILE} lines outside src/bin/ (at most {MAX_LONG_FILES}): {long:?}",
        long.len()
    );
}

#[test]
fn no_function_outside_the_vulkan_steps_is_over_150_lines() {
    let src = src();
    let mut long = Vec::new();
    for file in all_sources() {
        if file.starts_with(src.join("vulkan")) || file.starts_with(src.join("bin")) {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        for (name, line, lines) in function_lengths(&text) {
            if lines > LONG_FUNCTION {
                long.push(format!(
                    "{}:{line}: fn {name}, {lines} lines",
                    file.display()
                ));
            }
        }
    }
    assert!(
        long.is_empty(),
        "functions over {LONG_FUNCTION} lines:\n{}",
        long.join("\n")
    );
}

/// `text` with comments, string and character literals blanked (newlines
/// kept, so line numbers stay), leaving only the braces of code.
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let newlines = |s: &[u8]| "\n".repeat(s.iter().filter(|&&c| c == b'\n').count());
    while i < b.len() {
        let rest = &b[i..];
        let word_before = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if rest.starts_with(b"//") {
            i += rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len());
        } else if rest.starts_with(b"/*") {
            let end = rest
                .windows(2)
                .position(|w| w == b"*/")
                .map_or(rest.len(), |p| p + 2);
            out.push_str(&newlines(&rest[..end]));
            i += end;
        } else if rest[0] == b'r'
            && !word_before
            && rest.get(1).is_some_and(|&c| c == b'"' || c == b'#')
        {
            let hashes = rest[1..].iter().take_while(|&&c| c == b'#').count();
            if rest.get(1 + hashes) != Some(&b'"') {
                out.push('r');
                i += 1;
                continue;
            }
            let close: Vec<u8> = std::iter::once(b'"')
                .chain(std::iter::repeat_n(b'#', hashes))
                .collect();
            let body = 2 + hashes;
            let end = rest[body..]
                .windows(close.len())
                .position(|w| w == close.as_slice())
                .map_or(rest.len(), |p| body + p + close.len());
            out.push_str(&newlines(&rest[..end]));
            i += end;
        } else if rest[0] == b'"' {
            let mut j = 1;
            while j < rest.len() && rest[j] != b'"' {
                j += if rest[j] == b'\\' { 2 } else { 1 };
            }
            let end = (j + 1).min(rest.len());
            out.push_str(&newlines(&rest[..end]));
            i += end;
        } else if rest[0] == b'\'' {
            // A character literal ('x', '\n', '\u{…}'), or a lifetime.
            let end = if rest.get(1) == Some(&b'\\') {
                rest[2..].iter().position(|&c| c == b'\'').map(|p| p + 3)
            } else if rest.get(2) == Some(&b'\'') {
                Some(3)
            } else {
                None
            };
            match end {
                Some(end) => i += end,
                None => {
                    out.push('\'');
                    i += 1;
                }
            }
        } else {
            let len = std::str::from_utf8(&rest[..rest.len().min(4)]).map_or_else(
                |e| e.valid_up_to().max(1),
                |s| s.chars().next().map_or(1, char::len_utf8),
            );
            out.push_str(std::str::from_utf8(&rest[..len]).unwrap_or(" "));
            i += len;
        }
    }
    out
}

/// Each function with a body in `text`: its name, the line of `fn`, and how
/// many lines it spans from there to its closing brace.
fn function_lengths(text: &str) -> Vec<(String, usize, usize)> {
    let code = code_only(text);
    let line_of = |at: usize| code[..at].matches('\n').count() + 1;
    let mut found = Vec::new();
    let mut from = 0;
    while let Some(at) = code[from..].find("fn ").map(|p| p + from) {
        from = at + 3;
        if at > 0
            && code[..at]
                .chars()
                .last()
                .is_some_and(|c| c.is_alphanumeric() || c == '_')
        {
            continue;
        }
        let name: String = code[from..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if name.is_empty() {
            continue;
        }
        // The body is the first `{` outside the signature's brackets; a `;`
        // first is a declaration without one (a trait's, an extern's).
        let mut depth = 0i32;
        let mut open = None;
        for (i, c) in code[from..].char_indices() {
            match c {
                '(' | '[' | '<' => depth += 1,
                ')' | ']' | '>' => depth -= 1,
                ';' if depth <= 0 => break,
                '{' if depth <= 0 => {
                    open = Some(from + i);
                    break;
                }
                _ => {}
            }
        }
        let Some(open) = open else { continue };
        let mut braces = 0usize;
        let close = code[open..].char_indices().find_map(|(i, c)| {
            match c {
                '{' => braces += 1,
                '}' => braces -= 1,
                _ => {}
            }
            (braces == 0).then_some(open + i)
        });
        let Some(close) = close else { continue };
        found.push((name, line_of(at), line_of(close) - line_of(at) + 1));
    }
    found
}

/// `text` without its `#[cfg(test)]` modules: an out-of-line `mod tests;`
/// is one line, an inline `mod tests { … }` ends at its matching brace, and
/// whatever follows either is code again.
fn without_test_modules(text: &str) -> String {
    let mut kept = String::new();
    let mut rest = text;
    while let Some(at) = rest.find("#[cfg(test)]") {
        kept.push_str(&rest[..at]);
        rest = &rest[at..];
        let end = match (rest.find(';'), rest.find('{')) {
            (Some(semicolon), Some(brace)) if semicolon < brace => semicolon + 1,
            (_, Some(brace)) => {
                let mut depth = 0usize;
                rest[brace..]
                    .char_indices()
                    .find_map(|(i, c)| {
                        match c {
                            '{' => depth += 1,
                            '}' => depth -= 1,
                            _ => {}
                        }
                        (depth == 0).then_some(brace + i + 1)
                    })
                    .unwrap_or(rest.len())
            }
            (Some(semicolon), None) => semicolon + 1,
            (None, None) => rest.len(),
        };
        rest = &rest[end..];
    }
    kept.push_str(rest);
    kept
}

/// Depth-first search; a module met again while still on the stack closes a
/// cycle, returned in order.
fn find_cycle<'a>(edges: &BTreeMap<&'a str, BTreeSet<&'a str>>) -> Option<Vec<&'a str>> {
    fn visit<'a>(
        m: &'a str,
        edges: &BTreeMap<&'a str, BTreeSet<&'a str>>,
        stack: &mut Vec<&'a str>,
        done: &mut BTreeSet<&'a str>,
    ) -> Option<Vec<&'a str>> {
        if let Some(at) = stack.iter().position(|s| *s == m) {
            let mut cycle = stack[at..].to_vec();
            cycle.push(m);
            return Some(cycle);
        }
        if !done.insert(m) {
            return None;
        }
        stack.push(m);
        for dep in edges.get(m).into_iter().flatten() {
            if let Some(cycle) = visit(dep, edges, stack, done) {
                return Some(cycle);
            }
        }
        stack.pop();
        None
    }
    let mut done = BTreeSet::new();
    edges
        .keys()
        .find_map(|m| visit(m, edges, &mut Vec::new(), &mut done))
}

/// The checker has teeth: paths are read from code, not comments, `super::`
/// is resolved, and a cycle through three modules is found.
#[test]
fn the_checker_reads_paths_and_finds_a_cycle() {
    let a = named_paths(
        "lecture::scene",
        "use crate::transform::visibility::culling; // crate::x",
    );
    assert_eq!(
        a,
        vec![vec![
            "transform".to_string(),
            "visibility".into(),
            "culling".into()
        ]]
    );
    let groups = named_paths(
        "suite::stress",
        "use crate::model::{\n    params::Light,\n    scene::{ModelScene, Prepared},\n};",
    );
    assert_eq!(
        groups,
        vec![
            vec!["model".to_string(), "params".into()],
            vec!["model".to_string(), "scene".into()],
        ]
    );
    let b = named_paths("suite::stress::report", "use super::Hazard;");
    let code = "use crate::a;\n#[cfg(test)]\nmod tests;\nuse crate::b;\n#[cfg(test)]\nmod t {\n    fn f() { use crate::c; }\n}\nuse crate::d;";
    let kept = named_paths("x", &without_test_modules(code));
    assert_eq!(
        kept,
        [["a"], ["b"], ["d"]].map(|p| p.map(String::from).to_vec())
    );
    assert_eq!(b, vec![vec!["suite".to_string(), "stress".into()]]);
    let mut edges: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    edges.entry("a").or_default().insert("b");
    edges.entry("b").or_default().insert("c");
    assert_eq!(find_cycle(&edges), None);
    edges.entry("c").or_default().insert("a");
    assert_eq!(find_cycle(&edges), Some(vec!["a", "b", "c", "a"]));
}

/// The layout checkers have teeth: an import up the layers is named, two
/// sibling files or folders taking from each other are named with the
/// imports that do it (also between folders deep down), and a function's
/// length is read from its braces, not from braces in strings or comments.
#[test]
fn the_layout_checkers_find_what_they_forbid() {
    let edges = |pairs: &[(&str, &str)]| {
        let mut e = Edges::new();
        for (a, b) in pairs {
            e.entry(a.to_string()).or_default().insert(b.to_string());
        }
        e
    };
    assert!(layer_violations(&edges(&[("model::render", "vulkan::device")])).is_empty());
    let up = layer_violations(&edges(&[("vulkan::texture_image", "model::scene")]));
    assert_eq!(up.len(), 1, "{up:?}");
    assert!(
        up[0].starts_with("vulkan::texture_image -> model::scene"),
        "{up:?}"
    );
    let beside = layer_violations(&edges(&[("reference::texture", "vulkan::image")]));
    assert_eq!(
        beside.len(),
        1,
        "a part beside another is not below it: {beside:?}"
    );
    assert_eq!(layer_violations(&edges(&[("nowhere", "mesh")])).len(), 1);

    let fine = edges(&[
        ("suite::stress::report", "suite::stress"),
        ("suite", "suite::stress"),
        ("suite::stress::a", "suite::conformance::b"),
    ]);
    assert!(entry_cycles(&fine).is_empty());
    let mutual = entry_cycles(&edges(&[
        ("cli::beside_scene", "cli::render"),
        ("cli::render", "cli::beside_scene"),
    ]));
    assert_eq!(mutual.len(), 1, "{mutual:?}");
    let deep = entry_cycles(&edges(&[
        ("model::render", "reference::raster"),
        ("reference::texture", "model::scene"),
    ]));
    assert!(
        deep.len() == 1 && deep[0].starts_with("model and reference take from each other"),
        "{deep:?}"
    );
    let three = entry_cycles(&edges(&[
        ("x::a", "x::b"),
        ("x::b", "x::c"),
        ("x::c::d", "x::a"),
    ]));
    assert_eq!(three.len(), 1, "{three:?}");
    assert!(
        three[0].starts_with("x::a -> x::b -> x::c -> x::a"),
        "{three:?}"
    );

    let text = "fn short() {\n    let s = \"}}}\";\n}\n\n// fn commented() {\nfn long<T: Into<u8>>(t: T) -> Vec<u8> {\n    let c = '{';\n    let r = r#\"{\"#;\n    /* { */\n    vec![t.into()]\n}\ntrait T { fn declared(&self); }\n";
    assert_eq!(
        function_lengths(text),
        vec![("short".to_string(), 1, 3), ("long".to_string(), 6, 6)]
    );
}
