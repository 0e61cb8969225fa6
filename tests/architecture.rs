//! The layout's one rule a compiler does not check: no import cycle between
//! the library's modules. Each file under `src/` is a module; a file that
//! names `crate::a::b::…` (or `super::…`) outside a comment depends on the
//! deepest module that path reaches. The dependencies must form a DAG, so a
//! reader can take the modules in an order where each one uses only those
//! before it. Unit-test modules are left out: a test may use what it tests
//! with.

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

fn library_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            // The binaries' own files (`src/cli/`, `src/bin/`) are not the library's.
            if path.file_name().is_some_and(|n| n != "cli" && n != "bin") {
                library_files(&path, out);
            }
        } else if path.extension().is_some_and(|e| e == "rs")
            && path.file_name().is_some_and(|n| n != "main.rs")
        {
            out.push(path);
        }
    }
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
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    library_files(&src, &mut files);
    let modules: BTreeMap<String, PathBuf> = files
        .iter()
        .map(|f| (module_of(&src, f), f.clone()))
        .collect();
    assert!(modules.len() > 40, "found only {} modules", modules.len());

    let mut edges: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
    for (module, file) in &modules {
        let text = std::fs::read_to_string(file).unwrap();
        // A file's unit tests may use whatever they test with; the layout
        // is about what the code itself imports.
        let text = without_test_modules(&text);
        let deps = edges.entry(module).or_default();
        for path in named_paths(module, &text) {
            // The deepest module the path reaches; a parent is no import
            // (a `mod.rs` only declares its children).
            let target = (1..=path.len())
                .rev()
                .map(|n| path[..n].join("::"))
                .find(|m| modules.contains_key(m));
            if let Some((target, _)) = target.and_then(|t| modules.get_key_value(&t)) {
                let is_ancestor = module.starts_with(&format!("{target}::"));
                if target != module && !is_ancestor {
                    deps.insert(target.as_str());
                }
            }
        }
    }

    if let Some(cycle) = find_cycle(&edges) {
        panic!("import cycle between modules: {}", cycle.join(" -> "));
    }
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
        "use crate::visibility::culling; // crate::x",
    );
    assert_eq!(a, vec![vec!["visibility".to_string(), "culling".into()]]);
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
