//! The manual (`src/manual/`, which `cargo doc` builds as `phongvk::manual`)
//! and the README name files, lines and images of this repository, and
//! figures that phongvk's own runs print. These tests fail, each failure
//! with the document and line that names it, when a named file, line or
//! image is not there; the ignored ones, which `.ci/run` runs with
//! `PHONGVK_FIGURES_DIR` after the runs that regenerate the figures, fail
//! when a figure differs from what CI printed. The trace excerpt of
//! `src/manual/reading_the_code.md` is held to the program by
//! `tests/trace_order.rs`, beside the other tests of the trace.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A markdown document: its path from the repository's root, and its text.
struct Doc {
    path: String,
    text: String,
}

impl Doc {
    /// The folder its relative links start from, as GitHub resolves them.
    fn folder(&self) -> PathBuf {
        root()
            .join(&self.path)
            .parent()
            .expect("a file has a folder")
            .to_path_buf()
    }
}

/// Every chapter of `src/manual/`, read from the folder so that a chapter
/// nobody listed is checked too.
fn chapters() -> Vec<Doc> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(root().join("src/manual"))
        .expect("src/manual/")
        .map(|e| e.expect("a folder entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    paths.sort();
    assert!(
        paths.len() >= 10,
        "only {} chapters: {paths:?}",
        paths.len()
    );
    paths
        .into_iter()
        .map(|p| Doc {
            path: format!("src/manual/{}", p.file_name().unwrap().to_string_lossy()),
            text: std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
        })
        .collect()
}

fn readme() -> Doc {
    Doc {
        path: "README.md".into(),
        text: include_str!("../README.md").into(),
    }
}

/// A chapter's name: its file's stem, which is its module's name.
fn chapter_name(doc: &Doc) -> &str {
    doc.path
        .trim_start_matches("src/manual/")
        .trim_end_matches(".md")
}

/// What a document says, in three kinds of text: prose (code spans blanked
/// out, so that links are found only where markdown sees them), the code
/// spans, and the lines of fenced code blocks, each with its line number.
struct Parts {
    /// The prose, code spans and fences replaced by spaces (line breaks
    /// kept, so offsets still give line numbers).
    prose: String,
    /// Each code span's text and the line it starts on.
    spans: Vec<(usize, String)>,
    /// Each line inside a fenced code block, with its number.
    code: Vec<(usize, String)>,
}

fn parts(text: &str) -> Parts {
    let mut prose = String::with_capacity(text.len());
    let mut code = Vec::new();
    let mut fenced = false;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        let is_fence = line.trim_start().starts_with("```");
        if fenced && !is_fence {
            code.push((i + 1, line.trim_end().to_string()));
        }
        if is_fence {
            fenced = !fenced;
        }
        if fenced || is_fence {
            prose.push_str(&blank(line));
        } else {
            prose.push_str(line);
        }
    }
    // Code spans: a run of n backticks up to the next run of exactly n,
    // as CommonMark pairs them (``a `b` c`` is one span).
    let bytes = prose.as_bytes().to_vec();
    let mut spans = Vec::new();
    let mut blanked = prose.clone().into_bytes();
    let mut at = 0;
    while at < bytes.len() {
        if bytes[at] != b'`' {
            at += 1;
            continue;
        }
        let run = bytes[at..].iter().take_while(|&&b| b == b'`').count();
        let body = at + run;
        let mut close = None;
        let mut j = body;
        while j < bytes.len() {
            if bytes[j] == b'`' {
                let n = bytes[j..].iter().take_while(|&&b| b == b'`').count();
                if n == run {
                    close = Some(j);
                    break;
                }
                j += n;
            } else {
                j += 1;
            }
        }
        let Some(close) = close else {
            at = body;
            continue;
        };
        let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
        spans.push((line, prose[body..close].to_string()));
        for b in &mut blanked[at..close + run] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
        at = close + run;
    }
    Parts {
        // Blanking replaced whole bytes of multi-byte characters by spaces:
        // still valid UTF-8, with the same offsets.
        prose: String::from_utf8(blanked).expect("blanked prose is UTF-8"),
        spans,
        code,
    }
}

/// The line with its characters replaced by spaces, its line end kept.
fn blank(line: &str) -> String {
    line.bytes()
        .map(|b| if b == b'\n' { '\n' } else { ' ' })
        .collect()
}

/// The line number of a byte offset.
fn line_of(text: &str, at: usize) -> usize {
    1 + text[..at].matches('\n').count()
}

/// A link's destination, a reference label, or a definition.
#[derive(Debug)]
enum Link {
    /// `[text](dest)`, or `![alt](dest)` when `image`.
    Inline { dest: String, image: bool },
    /// `[text][label]`, or `![alt][label]` when `image`.
    Reference { label: String, image: bool },
    /// `[label]: dest` at the start of a line.
    Definition { label: String, dest: String },
}

fn links(prose: &str) -> Vec<(usize, Link)> {
    let mut found = Vec::new();
    let mut offset = 0;
    for line in prose.split_inclusive('\n') {
        if let Some(rest) = line.strip_prefix('[') {
            if let Some((label, dest)) = rest.split_once("]:") {
                let dest = dest.trim().trim_start_matches('<').trim_end_matches('>');
                found.push((
                    line_of(prose, offset),
                    Link::Definition {
                        label: label.to_string(),
                        dest: dest.to_string(),
                    },
                ));
            }
        }
        offset += line.len();
    }
    for (at, _) in prose.match_indices("](") {
        let dest = &prose[at + 2..];
        let dest = &dest[..dest.find(')').unwrap_or(dest.len())];
        found.push((
            line_of(prose, at),
            Link::Inline {
                dest: dest.trim().to_string(),
                image: is_image(prose, at),
            },
        ));
    }
    for (at, _) in prose.match_indices("][") {
        let label = &prose[at + 2..];
        let label = &label[..label.find(']').unwrap_or(label.len())];
        found.push((
            line_of(prose, at),
            Link::Reference {
                label: label.to_string(),
                image: is_image(prose, at),
            },
        ));
    }
    found
}

/// Whether the bracket closing at `close` opened with `![`.
fn is_image(prose: &str, close: usize) -> bool {
    prose[..close]
        .rfind('[')
        .is_some_and(|open| open > 0 && prose.as_bytes()[open - 1] == b'!')
}

/// The words of a code span or code line that name a repository path:
/// those that start with a top-level folder or file of the repository, and
/// a module's file named from `src/` (`cli/render.rs`).
fn repository_words(text: &str) -> Vec<String> {
    const TOP: [&str; 8] = [
        "src/",
        "tests/",
        "glsl/",
        ".ci/",
        "build.rs",
        "Cargo.toml",
        "Cargo.lock",
        "README.md",
    ];
    // Words end at white space and punctuation, but a comma inside braces
    // is part of the word (`src/{error,trace}.rs`).
    let mut depth = 0;
    text.split(|c: char| {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            _ => {}
        }
        c.is_whitespace() || "()\"'`;=".contains(c) || (c == ',' && depth == 0)
    })
    .map(|w| w.trim_end_matches(['.', ':', ';', ',', ')', '\'']))
    .filter(|w| !w.is_empty())
    .filter_map(|w| {
        if TOP.iter().any(|t| w.starts_with(t)) {
            Some(w.to_string())
        } else if w.contains('/')
            && w.ends_with(".rs")
            && w.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "_/.".contains(c))
            && !w.starts_with('/')
            && !w.contains("..")
        {
            Some(format!("src/{w}"))
        } else {
            None
        }
    })
    .collect()
}

/// `a/{b,c}.rs` is `a/b.rs` and `a/c.rs`.
fn expand_braces(path: &str) -> Vec<String> {
    match (path.find('{'), path.find('}')) {
        (Some(open), Some(close)) if open < close => path[open + 1..close]
            .split(',')
            .flat_map(|part| {
                expand_braces(&format!("{}{part}{}", &path[..open], &path[close + 1..]))
            })
            .collect(),
        _ => vec![path.to_string()],
    }
}

/// Why `named` (a repository path, perhaps `file:line` or
/// `file:line:column`, a folder, or a `*` pattern) names nothing, if it
/// does not.
fn missing(named: &str) -> Option<String> {
    let mut pieces = named.split(':');
    let path = pieces.next().unwrap_or("");
    let line: Option<Result<usize, _>> = pieces.next().map(str::parse);
    if path.contains('*') {
        let (folder, pattern) = path.rsplit_once('/').unwrap_or(("", path));
        let (before, after) = pattern.split_once('*').unwrap_or((pattern, ""));
        let matched = std::fs::read_dir(root().join(folder))
            .map(|dir| {
                dir.filter_map(Result::ok).any(|e| {
                    let name = e.file_name().to_string_lossy().to_string();
                    name.starts_with(before) && name.ends_with(after)
                })
            })
            .unwrap_or(false);
        return (!matched).then(|| format!("no file matches {path}"));
    }
    let full = root().join(path);
    if !full.exists() {
        return Some(format!("{path} does not exist"));
    }
    match line {
        None => None,
        Some(Err(_)) => Some(format!("{named}: not a line number after the file")),
        Some(Ok(n)) => {
            let text = match std::fs::read_to_string(&full) {
                Ok(text) => text,
                Err(e) => return Some(format!("{path}: {e}")),
            };
            let count = text.lines().count();
            match text.lines().nth(n.wrapping_sub(1)) {
                None => Some(format!("{path} has {count} lines, not {n}")),
                Some(l) if l.trim().is_empty() => Some(format!("{path}:{n} is a blank line")),
                Some(_) => None,
            }
        }
    }
}

/// Every failure of `doc`'s paths and images, as `doc:line: what`.
fn path_failures(doc: &Doc, built_images: &BTreeSet<String>) -> Vec<String> {
    let p = parts(&doc.text);
    let mut failures = Vec::new();
    let mut fail =
        |line: usize, what: String| failures.push(format!("{}:{line}: {what}", doc.path));
    let words = p
        .spans
        .iter()
        .chain(&p.code)
        .flat_map(|(line, text)| repository_words(text).into_iter().map(move |w| (*line, w)));
    for (line, word) in words {
        for path in expand_braces(&word) {
            if let Some(why) = missing(&path) {
                fail(line, format!("`{word}`: {why}"));
            }
        }
    }
    let links = links(&p.prose);
    let definitions: Vec<(&String, &String)> = links
        .iter()
        .filter_map(|(_, l)| match l {
            Link::Definition { label, dest } => Some((label, dest)),
            _ => None,
        })
        .collect();
    // A relative link, as GitHub follows it from the document's folder.
    let beside = |dest: &str| -> Option<String> {
        let dest = dest.split('#').next().unwrap_or("");
        if dest.is_empty() || dest.contains("://") || dest.starts_with('/') {
            return None;
        }
        let full = doc.folder().join(dest);
        (!full.exists()).then(|| format!("{dest} (from {}) does not exist", doc.path))
    };
    let is_chapter = doc.path.starts_with("src/manual/");
    for (line, link) in &links {
        match link {
            Link::Inline { dest, image } => {
                if *image && is_chapter {
                    fail(
                        *line,
                        format!(
                            "image `{dest}` written inline: the built manual cannot find it \
                             (rustdoc copies no image); write `![…][src/doc/NAME.png]`, define \
                             it at the chapter's end and add `#[doc = image!(\"src/doc/NAME.png\")]` \
                             to the chapter in src/manual/mod.rs"
                        ),
                    );
                }
                if let Some(why) = beside(dest) {
                    fail(*line, format!("link `{dest}`: {why}"));
                }
            }
            Link::Definition { label, dest } => {
                if let Some(why) = beside(dest) {
                    fail(*line, format!("definition of [{label}]: {why}"));
                }
            }
            Link::Reference { label, image } => {
                if label.trim().is_empty() {
                    // An intra-doc link (its code span blanked): rustdoc -D warnings
                    // checks it.
                    continue;
                }
                match definitions.iter().find(|(l, _)| *l == label) {
                    None => fail(*line, format!("[{label}] is not defined in {}", doc.path)),
                    Some((_, dest)) if *image => {
                        // The label is the image's repository path, and both
                        // definitions must reach that file.
                        let file = root().join(label.as_str());
                        if !file.is_file() {
                            fail(*line, format!("image [{label}]: {label} does not exist"));
                        } else if doc.folder().join(dest.as_str()).canonicalize().ok()
                            != file.canonicalize().ok()
                        {
                            fail(
                                *line,
                                format!("image [{label}] is defined as {dest}, another file"),
                            );
                        }
                        if is_chapter
                            && !built_images.contains(&format!("{}|{label}", chapter_name(doc)))
                        {
                            fail(
                                *line,
                                format!(
                                    "image [{label}]: the built manual has no address for it: add \
                                     `#[doc = image!(\"{label}\")]` to `pub mod {}` in src/manual/mod.rs",
                                    chapter_name(doc)
                                ),
                            );
                        }
                    }
                    Some(_) => {}
                }
            }
        }
    }
    failures
}

/// src/manual/mod.rs, read as the chapters' attributes: each chapter's
/// `include_str!` file and the images its `image!` lines define, as
/// `chapter|path`; and the failures of its own structure.
fn module_file() -> (Vec<String>, BTreeSet<String>, Vec<String>) {
    let text = include_str!("../src/manual/mod.rs");
    let mut chapters = Vec::new();
    let mut images = BTreeSet::new();
    let mut failures = Vec::new();
    let mut pending_images = Vec::new();
    let mut included: Option<String> = None;
    let quoted = |line: &str, call: &str| -> Option<String> {
        let rest = line.split_once(call)?.1;
        Some(rest.split('"').nth(1)?.to_string())
    };
    for (i, line) in text.lines().enumerate() {
        let at = format!("src/manual/mod.rs:{}", i + 1);
        if let Some(path) = quoted(line, "image!(") {
            if line.trim_start().starts_with("#[doc") {
                if !root().join(&path).is_file() {
                    failures.push(format!("{at}: image!(\"{path}\"): {path} does not exist"));
                }
                pending_images.push(path);
            }
        } else if let Some(file) = quoted(line, "include_str!(") {
            included = Some(file);
        } else if let Some(name) = line
            .strip_prefix("pub mod ")
            .and_then(|r| r.strip_suffix(" {}"))
        {
            match included.take() {
                Some(file) if file == format!("{name}.md") => {}
                other => failures.push(format!(
                    "{at}: `pub mod {name}` includes {other:?}, not \"{name}.md\""
                )),
            }
            for path in pending_images.drain(..) {
                images.insert(format!("{name}|{path}"));
            }
            chapters.push(name.to_string());
        }
    }
    (chapters, images, failures)
}

#[test]
fn every_file_line_and_image_the_manual_and_the_readme_name_exists() {
    let (_, images, mut failures) = module_file();
    let mut checked = 0;
    for doc in chapters().iter().chain([&readme()]) {
        let p = parts(&doc.text);
        checked += p
            .spans
            .iter()
            .chain(&p.code)
            .map(|(_, t)| repository_words(t).len())
            .sum::<usize>();
        failures.extend(path_failures(doc, &images));
    }
    // The parser must keep finding what the chapters name: a parser that
    // found nothing would pass everything.
    assert!(checked >= 150, "only {checked} repository paths found");
    assert!(
        failures.is_empty(),
        "{} name(s) in the manual or the README name nothing:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn every_chapter_is_a_module_of_the_manual_and_named_by_its_contents_and_the_readme() {
    let (modules, _, mut failures) = module_file();
    let contents = include_str!("../src/manual/mod.rs");
    let readme = readme();
    let names: BTreeSet<String> = chapters()
        .iter()
        .map(|d| chapter_name(d).to_string())
        .collect();
    for name in &names {
        if !modules.contains(name) {
            failures.push(format!(
                "src/manual/{name}.md is no module of src/manual/mod.rs"
            ));
        }
        if !contents.contains(&format!("//! - [`{name}`](crate::manual::{name})")) {
            failures.push(format!(
                "src/manual/mod.rs: the table of contents has no line `//! - [`{name}`](crate::manual::{name}): …`"
            ));
        }
        if !readme.text.contains(&format!(
            "[`phongvk::manual::{name}`](src/manual/{name}.md)"
        )) {
            failures.push(format!(
                "README.md: no link [`phongvk::manual::{name}`](src/manual/{name}.md)"
            ));
        }
    }
    // Every chapter the README or a chapter names is one.
    for doc in chapters().iter().chain([&readme]) {
        for prefix in ["phongvk::manual::", "crate::manual::"] {
            for (at, _) in doc.text.match_indices(prefix) {
                let name: String = doc.text[at + prefix.len()..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if !names.contains(&name) {
                    failures.push(format!(
                        "{}:{}: {prefix}{name} is no chapter",
                        doc.path,
                        line_of(&doc.text, at)
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_readme_is_at_most_200_lines() {
    let lines = include_str!("../README.md").lines().count();
    assert!(
        lines <= 200,
        "README.md has {lines} lines: move the detail into a chapter of src/manual/"
    );
}

/// The slides' table gives GLSL lines with the names they hold
/// (`lecture.frag` 57–59 `halfDir`, `specAngle`, `pow`): each name must
/// still be on those lines of `glsl/`.
#[test]
fn the_slides_table_s_glsl_lines_hold_what_it_says() {
    let chapter = include_str!("../src/manual/lecture_slides.md");
    let mut failures = Vec::new();
    let mut checked = 0;
    for (i, row) in chapter.lines().enumerate() {
        // The cell from the shader's name to the cell's end (a code span
        // before it may hold a `|`).
        let Some((file, cell)) = ["lecture.frag", "lecture.vert", "model.frag", "model.vert"]
            .iter()
            .find_map(|f| Some((*f, row.split_once(&format!("`{f}` "))?.1)))
        else {
            continue;
        };
        let cell = cell.split(" |").next().unwrap_or("");
        let spans: Vec<&str> = cell.split('`').skip(1).step_by(2).collect();
        // The numbers right after the file: `N` or `N–M`.
        let range = cell
            .split_whitespace()
            .next()
            .unwrap_or("")
            .trim_end_matches(':');
        let Some((from, to)) = range
            .split_once('–')
            .or(Some((range, range)))
            .and_then(|(a, b)| Some((a.parse::<usize>().ok()?, b.parse::<usize>().ok()?)))
        else {
            continue;
        };
        let text = std::fs::read_to_string(root().join("glsl").join(file)).unwrap_or_default();
        let lines: Vec<&str> = text.lines().collect();
        if to > lines.len() || from == 0 || from > to {
            failures.push(format!(
                "src/manual/lecture_slides.md:{}: glsl/{file} {from}–{to}: it has {} lines",
                i + 1,
                lines.len()
            ));
            continue;
        }
        let held = lines[from - 1..to].join("\n");
        for name in &spans {
            checked += 1;
            if !held.contains(name) {
                failures.push(format!(
                    "src/manual/lecture_slides.md:{}: `{name}` is not on glsl/{file} lines {from}–{to}:\n{held}",
                    i + 1
                ));
            }
        }
    }
    assert!(checked >= 10, "only {checked} names checked");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Where `.ci/run` left the runs that regenerate the manual's figures: its
/// `CARGO_TARGET_DIR`, holding `conformance-mesa22/` and `mutation-sample/`.
/// A run with `--ignored` and no such folder fails: these tests must not
/// pass without the figures.
fn figures_dir() -> PathBuf {
    let Some(dir) = std::env::var_os("PHONGVK_FIGURES_DIR") else {
        panic!(
            "PHONGVK_FIGURES_DIR is not set: it names the folder holding conformance-mesa22/ \
             and mutation-sample/, which .ci/run's conformance and mutation runs write \
             (.ci/run sets it to its CARGO_TARGET_DIR)"
        );
    };
    PathBuf::from(dir)
}

fn read_figures(file: &str) -> String {
    let path = figures_dir().join(file);
    std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (made by .ci/run's conformance and mutation runs)",
            path.display()
        )
    })
}

/// The chapter's text with every run of white space one space, and where
/// `phrase` starts in it, as a line of the chapter.
fn find_in_chapter(chapter: &str, phrase: &str) -> Option<(String, usize)> {
    let flat = chapter.split_whitespace().collect::<Vec<_>>().join(" ");
    let at = flat.find(phrase)?;
    // The words before it, counted in the chapter, give its line.
    let words = flat[..at].split_whitespace().count();
    let mut seen = 0;
    for (i, line) in chapter.lines().enumerate() {
        seen += line.split_whitespace().count();
        if seen > words {
            return Some((flat, i + 1));
        }
    }
    Some((flat, chapter.lines().count()))
}

/// `--sample 40 --seed 1` as `.ci/run` runs it: the manual's score, scored
/// count and reviewed equivalents are those of `mutation.json`.
#[test]
#[ignore = "needs the output of .ci/run's conformance and mutation runs; .ci/run runs it with PHONGVK_FIGURES_DIR=$CARGO_TARGET_DIR"]
fn the_manual_s_mutation_sample_score_is_what_ci_measured() {
    let json: serde_json::Value =
        serde_json::from_str(&read_figures("mutation-sample/mutation.json"))
            .expect("mutation.json is JSON");
    let mutants = json["mutants"].as_array().expect("mutation.json: mutants");
    // A fate is a unit variant ("Identical") or a struct one ({"Killed": …}).
    let fate = |m: &serde_json::Value| -> String {
        match &m["fate"] {
            serde_json::Value::String(s) => s.clone(),
            serde_json::Value::Object(o) => o.keys().next().cloned().unwrap_or_default(),
            other => panic!("mutation.json: a fate {other}"),
        }
    };
    let count = |name: &str| mutants.iter().filter(|m| fate(m) == name).count();
    let (killed, survived, equivalent) = (count("Killed"), count("Survived"), count("Equivalent"));
    let scored = killed + survived;
    assert!(scored > 0, "mutation.json scores no mutant");
    let chapter = include_str!("../src/manual/tight_verdicts.md");
    let lead = "`--sample 40 --seed 1`, as CI runs it: ";
    let (flat, line) = find_in_chapter(chapter, lead)
        .unwrap_or_else(|| panic!("src/manual/tight_verdicts.md: no sentence starting {lead:?}"));
    let written = &flat[flat.find(lead).unwrap() + lead.len()..];
    let written = &written[..written.find(')').map_or(written.len(), |i| i + 1)];
    // The score with as many decimals as the manual writes.
    let decimals = written
        .split(' ')
        .next()
        .and_then(|n| n.split_once('.'))
        .map_or(0, |(_, d)| d.len());
    let measured = format!(
        "{:.decimals$} % ({killed} of {scored}; {equivalent} of the {} are reviewed equivalents)",
        100.0 * killed as f64 / scored as f64,
        mutants.len()
    );
    assert_eq!(
        written,
        measured,
        "src/manual/tight_verdicts.md:{line}: the manual says {written:?}, CI's run ({}) {measured:?}: \
         write the measured figure and the commit it was measured at",
        figures_dir().join("mutation-sample/mutation.json").display()
    );
}

/// A histogram as `summary.txt` prints it after `lead`: the five counts and
/// the share at most 2 codes.
fn summary_histogram(summary: &str, lead: &str) -> Option<(Vec<u64>, String)> {
    let line = summary.lines().find_map(|l| l.strip_prefix(lead))?;
    let (counts, share) = line.split_once(';')?;
    let counts = counts
        .split(',')
        .map(|c| c.split_whitespace().last()?.parse().ok())
        .collect::<Option<Vec<u64>>>()?;
    let share = share.split_whitespace().next()?.to_string();
    Some((counts, share))
}

/// A row of the chapter's width table whose first cell starts with `label`:
/// its line, five counts (thousands written apart) and the share.
fn manual_histogram(chapter: &str, label: &str) -> Option<(usize, Vec<u64>, String)> {
    chapter.lines().enumerate().find_map(|(i, row)| {
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        if cells.len() != 9 || !cells[1].starts_with(label) {
            return None;
        }
        let counts = cells[2..7]
            .iter()
            .map(|c| c.replace([' ', '\u{202f}', '\u{a0}'], "").parse().ok())
            .collect::<Option<Vec<u64>>>()?;
        let share = cells[7]
            .trim_matches('*')
            .trim_end_matches('%')
            .trim()
            .to_string();
        Some((i + 1, counts, share))
    })
}

/// The width table's rows for today's catalog are what `summary.txt` of
/// `.ci/run`'s Mesa 22 conformance run prints.
#[test]
#[ignore = "needs the output of .ci/run's conformance and mutation runs; .ci/run runs it with PHONGVK_FIGURES_DIR=$CARGO_TARGET_DIR"]
fn the_manual_s_width_table_is_what_ci_measured() {
    let summary = read_figures("conformance-mesa22/summary.txt");
    let chapter = include_str!("../src/manual/tight_verdicts.md");
    let mut failures = Vec::new();
    for (label, lead) in [
        (
            "today's catalog, as CI runs it",
            "allowed set per channel of the full pixels (raster verdict): ",
        ),
        (
            "the interpolated inputs taken as exact, today's catalog",
            "allowed set per channel of the full pixels (raster verdict) with the interpolated inputs taken as exact: ",
        ),
    ] {
        let measured = summary_histogram(&summary, lead)
            .unwrap_or_else(|| panic!("summary.txt: no line {lead:?}:\n{summary}"));
        let (line, counts, share) = manual_histogram(chapter, label).unwrap_or_else(|| {
            panic!("src/manual/tight_verdicts.md: no width-table row starting {label:?}")
        });
        if (counts.clone(), share.clone()) != measured {
            failures.push(format!(
                "src/manual/tight_verdicts.md:{line}: the row {label:?} says {counts:?}, {share} %; \
                 CI's summary.txt says {:?}, {} %",
                measured.0, measured.1
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{}\n(from {}: write the measured figures and the commit they were measured at)",
        failures.join("\n"),
        figures_dir()
            .join("conformance-mesa22/summary.txt")
            .display()
    );
}
