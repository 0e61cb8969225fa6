//! `phongvk conformance --mutate`: the suite's teeth, measured. Mutants of
//! the model shaders (or of a `--shaders DIR` port) are generated
//! systematically, one token changed each ([`operators`]), compiled, and
//! run through the raster verdict — what a `--shaders` user gets — case by
//! case until one fails. The mutation score is killed / (killed + survived).
//!
//! **Why tokens, not SPIR-V.** A mutation of the GLSL is one a port's
//! author could write, and its file:line is where they would look; the
//! catalog judges SPIR-V anyway, and glslang keeps the operators one to one
//! at this level. Mutating SPIR-V would reach any language, but a change of
//! one instruction often has no source form to show the reader.
//!
//! Each mutant ends as one of:
//! - **not compiled**: glslang rejects it (counted, not scored);
//! - **identical**: its SPIR-V, debug instructions aside, is the
//!   original's ([`spirv::without_debug`]): glslang folded the change away,
//!   so it is equivalent by construction; not scored;
//! - **killed** by the first case that fails, named;
//! - **survived**: every case passed. Its file:line and mutation are listed:
//!   each is a hole in the catalog, or an equivalent mutant to review.
//!
//! `--sample N --seed S` runs a reproducible subset.

pub mod operators;
pub mod spirv;
pub mod tokens;

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{Error, Result};
use crate::suite::conformance::{self, case, pool, Options};
use crate::suite::user_shaders::UserShaders;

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
    /// The change, in words.
    pub mutation: String,
    /// What became of it.
    pub fate: Fate,
}

/// What became of a mutant.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize)]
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
        /// Its first detail.
        detail: String,
    },
    /// Every case passed.
    Survived,
}

/// The outcome of a mutation run.
#[derive(Clone, Debug, Default, Serialize)]
pub struct MutationReport {
    /// Mutants the operators proposed over the set.
    pub generated: usize,
    /// Those run (all, or the sample).
    pub mutants: Vec<Mutant>,
    /// Wall time, seconds.
    pub seconds: f64,
}

impl MutationReport {
    /// How many ended as `fate` (compared by kind).
    #[must_use]
    pub fn count(&self, fate: fn(&Fate) -> bool) -> usize {
        self.mutants.iter().filter(|m| fate(&m.fate)).count()
    }

    /// killed / (killed + survived).
    #[must_use]
    pub fn score(&self) -> f64 {
        let killed = self.count(|f| matches!(f, Fate::Killed { .. }));
        let survived = self.count(|f| *f == Fate::Survived);
        killed as f64 / (killed + survived).max(1) as f64
    }

    /// The report as text: the counts, the score, and every survivor.
    #[must_use]
    pub fn text(&self) -> String {
        let killed = self.count(|f| matches!(f, Fate::Killed { .. }));
        let survived = self.count(|f| *f == Fate::Survived);
        let mut text = format!(
            "mutants: {} generated, {} run: {} not compiled, {} identical SPIR-V, {killed} killed, \
             {survived} survived; score {:.1} % of the scored ({killed} of {}); {:.1} s\n",
            self.generated,
            self.mutants.len(),
            self.count(|f| *f == Fate::NotCompiled),
            self.count(|f| *f == Fate::Identical),
            100.0 * self.score(),
            killed + survived,
            self.seconds
        );
        for m in self.mutants.iter().filter(|m| m.fate == Fate::Survived) {
            text.push_str(&format!(
                "SURVIVED #{} {}:{}: {}\n",
                m.id, m.file, m.line, m.mutation
            ));
        }
        text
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

/// Runs the mutants of `dir`'s shaders (the model's when `None`), or the
/// `sample` of them (count, seed), against `options`' catalog, and writes
/// `OUT/mutation.json`.
pub fn run(
    options: &Options,
    dir: Option<&Path>,
    sample_of: Option<(usize, u64)>,
) -> Result<MutationReport> {
    let started = std::time::Instant::now();
    let files = shader_set(dir)?;
    let work = options.out.join("mutants");
    let original_dir = work.join("original");
    write_set(&original_dir, &files, None)?;
    let original = UserShaders::compile(&original_dir)?;
    let original_spirv = (
        spirv::without_debug(&original.vertex),
        spirv::without_debug(&original.fragment),
    );
    let cases = conformance::catalog(options)?;
    // Every edit of every file, with the file's index.
    let mut all = Vec::new();
    for (f, (_, text)) in files.iter().enumerate() {
        for e in operators::edits(&tokens::active_tokens(text)) {
            all.push((f, e));
        }
    }
    let chosen: Vec<usize> = match sample_of {
        Some((n, seed)) => sample(all.len(), n, seed),
        None => (0..all.len()).collect(),
    };
    let dirs: Vec<PathBuf> = chosen
        .iter()
        .map(|i| work.join(format!("{i:05}")))
        .collect();
    for (&i, d) in chosen.iter().zip(&dirs) {
        let (f, e) = &all[i];
        let (name, text) = &files[*f];
        let mut mutated = text.clone();
        mutated.replace_range(e.start..e.end, &e.replacement);
        write_set(d, &files, Some((name, &mutated)))?;
    }
    let one = |d: &Path| -> Fate {
        let Ok(shaders) = UserShaders::compile(d) else {
            return Fate::NotCompiled;
        };
        let spirv = (
            spirv::without_debug(&shaders.vertex),
            spirv::without_debug(&shaders.fragment),
        );
        if spirv == original_spirv {
            return Fate::Identical;
        }
        let mine = Options {
            shaders: Some(shaders),
            out: d.join("report"),
            ..options.clone()
        };
        for path in &cases {
            let outcome = case::run(path, &mine);
            if !outcome.passed {
                return Fate::Killed {
                    case: outcome.name,
                    detail: outcome.details.first().cloned().unwrap_or_default(),
                };
            }
        }
        Fate::Survived
    };
    let fates = pool::in_parallel(&dirs, options.jobs, one, |_, _| {});
    let mutants = chosen
        .iter()
        .zip(fates)
        .map(|(&i, fate)| Mutant {
            id: i,
            file: files[all[i].0].0.clone(),
            line: all[i].1.line,
            mutation: all[i].1.description.clone(),
            fate,
        })
        .collect();
    let report = MutationReport {
        generated: all.len(),
        mutants,
        seconds: started.elapsed().as_secs_f64(),
    };
    let json = serde_json::to_string_pretty(&report).map_err(|e| Error::Encode {
        path: options.out.join("mutation.json"),
        reason: e.to_string(),
    })?;
    std::fs::write(options.out.join("mutation.json"), json).map_err(|source| Error::Io {
        path: options.out.join("mutation.json"),
        source,
    })?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_is_reproducible_and_within_range() {
        let a = sample(1000, 20, 7);
        assert_eq!(a, sample(1000, 20, 7));
        assert_ne!(a, sample(1000, 20, 8));
        assert_eq!(a.len(), 20);
        assert!(a.windows(2).all(|w| w[0] < w[1]) && a[19] < 1000);
        assert_eq!(sample(5, 20, 1), vec![0, 1, 2, 3, 4]);
    }

    #[test]
    fn the_model_shaders_give_hundreds_of_mutants() {
        let n: usize = MODEL_FILES
            .iter()
            .map(|(_, s)| operators::edits(&tokens::active_tokens(s)).len())
            .sum();
        assert!(n > 200, "{n} mutants");
    }
}
