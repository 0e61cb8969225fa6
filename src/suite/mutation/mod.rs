//! `phongvk conformance --mutate`: the suite's teeth, measured. Mutants of
//! the model shaders (or of a `--shaders DIR` port) are generated
//! systematically, one token changed each ([`operators`]), compiled, and
//! run through the raster verdict — what a `--shaders` user gets — case by
//! case until one fails, each case with the specialized pipelines `render`
//! uses and with the generic ones, whose branches read the blocks (a port
//! has both, and the benchmark runs the generic). The (pipelines, case)
//! pairs run in the order of the kills so far, the specialized ones first
//! at the start, so a killed mutant costs about one case.
//!
//! **Why tokens, not SPIR-V.** A mutation of the GLSL is one a port's
//! author could write, and its file:line is where they would look; the
//! catalog judges SPIR-V anyway, and glslang keeps the operators one to one
//! at this level. Mutating SPIR-V would reach any language, but a change of
//! one instruction often has no source form to show the reader.
//!
//! Before any mutant, the original runs both passes; every case must pass
//! (but those a `--baseline` expects to fail, left out and named), and its
//! codes are what each survivor is compared with. Each mutant ends
//! as one of:
//! - **not compiled**: glslang rejects it (counted, not scored);
//! - **identical**: its SPIR-V, debug instructions aside, is the
//!   original's ([`spirv::without_debug`]): glslang folded the change away,
//!   so it is equivalent by construction; not scored;
//! - **killed** by the first case that fails, named with its pass — or by
//!   the interface check (`crate::suite::interface`), which refuses it
//!   before any case runs, as it would refuse a user's port;
//! - **equivalent**: it survived, rendered every case of both passes bit for
//!   bit like the original, and the reviewed list ([`equivalents`]) says why
//!   no input can tell it apart; not scored;
//! - **survived**: every case passed. Listed with its file:line:column, the
//!   mutation and the largest code difference it made over the catalog; one
//!   that rendered identically is a *candidate* equivalent, to review into
//!   the list (by the key the run prints for it, [`key`]) or to kill with a
//!   new case.
//!
//! The score is killed / (killed + survived). `--sample N --seed S` runs a
//! reproducible subset; `--min-score P` fails the run below P %. Whatever
//! the subset, the reviewed list is held to every generated mutant before
//! anything compiles: an entry that names none is refused with its line.

pub mod equivalents;
pub mod key;
pub mod operators;
pub mod report;
pub mod spirv;
pub mod tokens;

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::render::Pipelines;
use crate::model::scene_file;
use crate::suite::conformance::{self, case, pool, Options};
use crate::suite::user_shaders::UserShaders;
pub use equivalents::Equivalents;
pub use report::MutationReport;

/// The model shaders a port starts from, built into the binary.
pub const MODEL_FILES: [(&str, &str); 3] = [
    ("model.vert", include_str!("../../../glsl/model.vert")),
    ("model.frag", include_str!("../../../glsl/model.frag")),
    (
        "model_lighting.glsl",
        include_str!("../../../glsl/model_lighting.glsl"),
    ),
];

/// One mutant: a file of the set with one token changed.
#[derive(Clone, Debug, Serialize)]
pub struct Mutant {
    /// Its number in the full list.
    pub id: usize,
    /// The file changed.
    pub file: String,
    /// The line changed.
    pub line: usize,
    /// The column (in bytes, from 1) of the token changed.
    pub column: usize,
    /// The change, in words.
    pub mutation: String,
    /// What the reviewed list of equivalent mutants calls it
    /// ([`key`]): `file: mutation in context`.
    pub key: String,
    /// What became of it.
    pub fate: Fate,
}

impl Mutant {
    /// `file:line:column: mutation`, where a reader looks: the reports'
    /// name for it (the reviewed list uses [`Mutant::key`], which an edit
    /// elsewhere in the file leaves alone).
    #[must_use]
    pub fn name(&self) -> String {
        format!(
            "{}:{}:{}: {}",
            self.file, self.line, self.column, self.mutation
        )
    }
}

/// What became of a mutant.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub enum Fate {
    /// Not run yet.
    #[default]
    Pending,
    /// glslang rejected it.
    NotCompiled,
    /// Its SPIR-V is the original's, debug instructions aside.
    Identical,
    /// This case failed first (with its first detail).
    Killed {
        /// The case.
        case: String,
        /// The pass it failed in.
        pipelines: Pipelines,
        /// Its first detail.
        detail: String,
    },
    /// Renders every case like the original, and the reviewed list says
    /// why it is equivalent.
    Equivalent {
        /// The list's reason.
        reason: String,
    },
    /// Every case passed.
    Survived {
        /// Whether every case of both passes rendered bit for bit like the
        /// original: a candidate equivalent mutant.
        identical_renders: bool,
        /// The largest difference of one channel's code from the
        /// original's over the catalog, and where.
        largest_difference: u8,
        /// `case (x, y) channel c, pass`, where the largest difference is.
        at: String,
        /// Why the reviewed list's entry for it was not honoured, if any.
        note: Option<String>,
    },
}

impl Fate {
    fn is_killed(&self) -> bool {
        matches!(self, Fate::Killed { .. })
    }
    fn is_survived(&self) -> bool {
        matches!(self, Fate::Survived { .. })
    }
    fn is_candidate(&self) -> bool {
        matches!(
            self,
            Fate::Survived {
                identical_renders: true,
                ..
            }
        )
    }
}

/// The shader set to mutate: `dir`'s files, or the model's own.
fn shader_set(dir: Option<&Path>) -> Result<Vec<(String, String)>> {
    let Some(dir) = dir else {
        return Ok(MODEL_FILES
            .iter()
            .map(|(n, s)| ((*n).to_string(), (*s).to_string()))
            .collect());
    };
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })? {
        let path = entry
            .map_err(|source| Error::Io {
                path: dir.to_path_buf(),
                source,
            })?
            .path();
        let glsl = path
            .extension()
            .is_some_and(|e| e == "vert" || e == "frag" || e == "glsl");
        if glsl {
            let text = std::fs::read_to_string(&path).map_err(|source| Error::Io {
                path: path.clone(),
                source,
            })?;
            let name = path
                .file_name()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            files.push((name, text));
        }
    }
    files.sort();
    Ok(files)
}

/// Writes `files` into `dir`, with `file`'s text replaced by `text`.
fn write_set(dir: &Path, files: &[(String, String)], changed: Option<(&str, &str)>) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    for (name, text) in files {
        let text = match changed {
            Some((file, mutated)) if file == name => mutated,
            _ => text.as_str(),
        };
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|source| Error::Io { path, source })?;
    }
    Ok(())
}

/// A reproducible choice of `n` of `0..total` (splitmix64 from `seed`, a
/// partial Fisher–Yates shuffle), sorted.
#[must_use]
pub fn sample(total: usize, n: usize, seed: u64) -> Vec<usize> {
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let mut all: Vec<usize> = (0..total).collect();
    let n = n.min(total);
    for i in 0..n {
        let j = i + (next() % (total - i) as u64) as usize;
        all.swap(i, j);
    }
    let mut chosen = all[..n].to_vec();
    chosen.sort_unstable();
    chosen
}

/// Which of the generated mutants run.
#[derive(Clone, Debug)]
pub enum Choice {
    /// Every one.
    All,
    /// `n` of them, chosen reproducibly from `seed` ([`sample`]).
    Sample {
        /// How many.
        n: usize,
        /// The seed.
        seed: u64,
    },
    /// These numbers (those past the end are left out).
    These(Vec<usize>),
}

/// The two passes, in the order they run.
const PASSES: [Pipelines; 2] = [Pipelines::Specialized, Pipelines::Generic];

/// The original's codes: for each pass, each case's 1× render.
type Renders = Vec<Vec<Vec<u8>>>;

/// Runs the original's catalog in both passes, cases in parallel: its codes,
/// or the error naming the first case that fails (mutants of shaders that
/// fail already measure nothing).
fn original_renders(
    options: &Options,
    shaders: &UserShaders,
    cases: &[PathBuf],
) -> Result<Renders> {
    let mut renders = Vec::new();
    for pipelines in PASSES {
        let mine = Options {
            shaders: Some(shaders.clone()),
            out: options.out.join("mutants").join("original").join("report"),
            pipelines,
            ..options.clone()
        };
        let outcomes = pool::in_parallel(cases, options.jobs, |p| case::run(p, &mine), |_, _| {});
        // A case the device cannot run judges nothing, here or below.
        if let Some(failed) = outcomes.iter().find(|o| o.failed()) {
            return Err(Error::InvalidParameter(format!(
                "the unmutated shaders fail case {} ({pipelines:?} pipelines): {}; mutation \
                 testing needs an original that passes",
                failed.name,
                failed.details.first().cloned().unwrap_or_default()
            )));
        }
        renders.push(outcomes.into_iter().map(|o| o.codes).collect());
    }
    Ok(renders)
}

/// Every mutant the operators make of a shader set: each edit with its
/// file's index, and each one's key in the reviewed list.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The edits, numbered as `--mutant` numbers them.
    pub edits: Vec<(usize, operators::Edit)>,
    /// Their keys ([`key::keys`]), in the same order, each unique.
    pub keys: Vec<String>,
}

/// Every mutant of `files` (`(name, text)`), in file then token order.
///
/// # Errors
/// Two mutants that no key tells apart ([`key::keys`]).
pub fn generate(files: &[(String, String)]) -> Result<Generated> {
    let mut edits = Vec::new();
    for (f, (_, text)) in files.iter().enumerate() {
        for e in operators::edits(&tokens::active_tokens(text)) {
            edits.push((f, e));
        }
    }
    let keys = key::keys(files, &edits)?;
    Ok(Generated { edits, keys })
}

/// Runs the mutants of `dir`'s shaders (the model's when `None`) that
/// `choice` picks against `options`' catalog, honours the
/// reviewed `equivalents`, and writes `OUT/mutation.json` and
/// `OUT/mutation-junit.xml`.
///
/// # Errors
/// Besides a mutant run's, an entry of `equivalents` that names none of
/// the generated mutants, before any shader compiles.
pub fn run(
    options: &Options,
    dir: Option<&Path>,
    choice: Choice,
    equivalents: &Equivalents,
) -> Result<MutationReport> {
    let started = std::time::Instant::now();
    let files = shader_set(dir)?;
    // The list is held to every generated mutant, not only to those
    // `choice` runs: a stale entry fails a sampled run too.
    let all = generate(&files)?;
    equivalents.check(&all.keys)?;
    let work = options.out.join("mutants");
    let original = Original::run(options, &files, &work.join("original"))?;
    let chosen = chosen(choice, all.edits.len());
    let dirs = write_mutants(&work, &files, &all.edits, &chosen)?;
    // Kills so far per pass and case: each mutant tries the cases that
    // killed most first (ties in catalog order).
    let kills = Mutex::new(vec![vec![0usize; original.cases.len()]; PASSES.len()]);
    let fates = pool::in_parallel(
        &dirs,
        options.jobs,
        |d| fate(d, options, &original, &kills),
        |_, _| {},
    );
    let mut mutants: Vec<Mutant> = chosen
        .iter()
        .zip(fates)
        .map(|(&i, fate)| mutant(&files, &all, i, fate))
        .collect();
    let killed_equivalents = apply_equivalents(&mut mutants, equivalents);
    let report = MutationReport {
        generated: all.edits.len(),
        mutants,
        killed_equivalents,
        left_out: original.left_out.clone(),
        seconds: started.elapsed().as_secs_f64(),
    };
    write_reports(&options.out, &report)?;
    Ok(report)
}

/// The unmutated set, run: what every mutant is compared with.
struct Original {
    /// Its SPIR-V (vertex, fragment), debug instructions aside.
    spirv: (Vec<u32>, Vec<u32>),
    /// The catalog's cases, less those the baseline expects to fail.
    cases: Vec<PathBuf>,
    /// Those, with the baseline's reason.
    left_out: Vec<(String, String)>,
    /// Each case's width in pixels.
    widths: Vec<usize>,
    /// Its codes, per pass and case.
    codes: Renders,
}

impl Original {
    /// Writes `files` into `dir`, compiles them and runs `options`' catalog
    /// with them in both passes.
    fn run(options: &Options, files: &[(String, String)], dir: &Path) -> Result<Self> {
        write_set(dir, files, None)?;
        let original = UserShaders::compile(dir)?;
        let spirv = (
            spirv::without_debug(&original.vertex),
            spirv::without_debug(&original.fragment),
        );
        let (cases, left_out) = conformance::expected_to_pass(options)?;
        let widths: Vec<usize> = cases
            .iter()
            .map(|c| scene_file::load_case(c).map(|(_, scene)| scene.width as usize))
            .collect::<Result<_>>()?;
        let codes = original_renders(options, &original, &cases)?;
        Ok(Original {
            spirv,
            cases,
            left_out,
            widths,
            codes,
        })
    }
}

/// The numbers of the `total` generated mutants that `choice` runs,
/// ascending.
fn chosen(choice: Choice, total: usize) -> Vec<usize> {
    match choice {
        Choice::Sample { n, seed } => sample(total, n, seed),
        Choice::These(mut ids) => {
            ids.retain(|&i| i < total);
            ids.sort_unstable();
            ids.dedup();
            ids
        }
        Choice::All => (0..total).collect(),
    }
}

/// Writes each `chosen` mutant's set into `work/NNNNN`; its folders.
fn write_mutants(
    work: &Path,
    files: &[(String, String)],
    all: &[(usize, operators::Edit)],
    chosen: &[usize],
) -> Result<Vec<PathBuf>> {
    let dirs: Vec<PathBuf> = chosen
        .iter()
        .map(|i| work.join(format!("{i:05}")))
        .collect();
    for (&i, d) in chosen.iter().zip(&dirs) {
        let (f, e) = &all[i];
        let (name, text) = &files[*f];
        let mut mutated = text.clone();
        mutated.replace_range(e.start..e.end, &e.replacement);
        write_set(d, files, Some((name, &mutated)))?;
    }
    Ok(dirs)
}

/// What becomes of the mutant in `d`: compiled, compared with the
/// `original`'s SPIR-V, then run case by case in the order of the `kills`
/// so far (counted here too) until one fails.
fn fate(d: &Path, options: &Options, original: &Original, kills: &Mutex<Vec<Vec<usize>>>) -> Fate {
    let shaders = match UserShaders::compile(d) {
        Ok(shaders) => shaders,
        // Refused before any case, with its mismatch named: caught, as
        // a user's port with that change would be.
        Err(Error::ShaderPort { lines, .. }) => {
            return Fate::Killed {
                case: "the interface check".into(),
                pipelines: Pipelines::Specialized,
                detail: lines.first().cloned().unwrap_or_default(),
            }
        }
        Err(_) => return Fate::NotCompiled,
    };
    let spirv = (
        spirv::without_debug(&shaders.vertex),
        spirv::without_debug(&shaders.fragment),
    );
    if spirv == original.spirv {
        return Fate::Identical;
    }
    let cases = &original.cases;
    let mut largest: Option<(u8, String)> = None;
    let options_of = |pipelines| Options {
        shaders: Some(shaders.clone()),
        out: d.join("report"),
        pipelines,
        ..options.clone()
    };
    let passes = PASSES.map(options_of);
    // Every (pass, case), the specialized pass first; those that killed
    // most so far move to the front, so a mutant only the generic
    // pipelines catch does not wait for the whole specialized pass.
    let mut order: Vec<(usize, usize)> = (0..PASSES.len())
        .flat_map(|p| (0..cases.len()).map(move |c| (p, c)))
        .collect();
    if let Ok(k) = kills.lock() {
        order.sort_by_key(|&(p, c)| std::cmp::Reverse(k[p][c]));
    }
    for (p, c) in order {
        let pipelines = PASSES[p];
        let outcome = case::run(&cases[c], &passes[p]);
        if outcome.failed() {
            if let Ok(mut k) = kills.lock() {
                k[p][c] += 1;
            }
            return Fate::Killed {
                case: outcome.name,
                pipelines,
                detail: outcome.details.first().cloned().unwrap_or_default(),
            };
        }
        if let Some((diff, x, y, channel)) =
            report::largest_difference(&outcome.codes, &original.codes[p][c], original.widths[c])
        {
            if largest.as_ref().is_none_or(|(d, _)| diff > *d) {
                largest = Some((
                    diff,
                    format!(
                        "{} ({x}, {y}) channel {channel}, {pipelines:?}",
                        outcome.name
                    ),
                ));
            }
        }
    }
    let (largest_difference, at) = largest.clone().unwrap_or_default();
    Fate::Survived {
        identical_renders: largest.is_none(),
        largest_difference,
        at,
        note: None,
    }
}

/// Generated mutant number `id` of `files`, its fate `fate`.
fn mutant(files: &[(String, String)], all: &Generated, id: usize, fate: Fate) -> Mutant {
    let (f, e) = &all.edits[id];
    let (file, text) = &files[*f];
    Mutant {
        id,
        file: file.clone(),
        line: e.line,
        column: e.start - text[..e.start].rfind('\n').map_or(0, |n| n + 1) + 1,
        mutation: e.description.clone(),
        key: all.keys[id].clone(),
        fate,
    }
}

/// A survivor the reviewed list names becomes `Equivalent` if it rendered
/// identically; otherwise it stays a survivor, noted. Returns the listed
/// mutants a case killed: the list is wrong about them.
fn apply_equivalents(mutants: &mut [Mutant], equivalents: &Equivalents) -> Vec<String> {
    let mut killed = Vec::new();
    for m in mutants.iter_mut() {
        let Some(entry) = equivalents.entries.get(&m.key) else {
            continue;
        };
        match &mut m.fate {
            Fate::Survived {
                identical_renders: true,
                ..
            } => {
                m.fate = Fate::Equivalent {
                    reason: entry.reason.clone(),
                }
            }
            Fate::Survived { note, .. } => {
                *note = Some("listed as equivalent, but it renders differently".into())
            }
            Fate::Killed { case, .. } => killed.push(format!("{} (killed by {case})", m.key)),
            _ => {}
        }
    }
    killed
}

/// `OUT/mutation.json` and `OUT/mutation-junit.xml`.
fn write_reports(out: &Path, report: &MutationReport) -> Result<()> {
    let path = out.join("mutation.json");
    let json = serde_json::to_string_pretty(report).map_err(|e| Error::Encode {
        path: path.clone(),
        reason: e.to_string(),
    })?;
    std::fs::write(&path, json).map_err(|source| Error::Io { path, source })?;
    let path = out.join("mutation-junit.xml");
    std::fs::write(&path, report.junit()).map_err(|source| Error::Io { path, source })
}

#[cfg(test)]
mod tests;
