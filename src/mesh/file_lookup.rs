//! Finding a file an OBJ or MTL names (`mtllib`, `map_Kd`) as its author
//! meant it, on a system that is not the author's.
//!
//! Files made on Windows write `.\wal67ar_small.jpg` or `Textures\Wood.JPG`
//! for `textures/wood.jpg`, and often an absolute path on the author's disk.
//! [`find`] tries, in order, and says which guess it made:
//!
//! 1. the name as written, relative to the folder of the file naming it;
//! 2. with `\` read as a separator (Windows; no warning, since that is what
//!    the author wrote);
//! 3. each path component matched without regard to case (a warning: on a
//!    case-sensitive file system this is a guess);
//! 4. only the last component, beside the naming file (a warning: an absolute
//!    path from another machine, as Blender's "find missing files" does).

use std::path::{Component, Path, PathBuf};

/// A file that was found, and the guess that found it, if any.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Found {
    /// The file.
    pub path: PathBuf,
    /// What was guessed, for a warning (`None` when found as written).
    pub guess: Option<String>,
}

/// Finds `written` (as the file wrote it) relative to `folder`; `Err` says
/// where it was looked for.
pub fn find(folder: &Path, written: &str) -> Result<Found, String> {
    let written = written.trim();
    let written = written
        .strip_prefix('"')
        .and_then(|w| w.strip_suffix('"'))
        .unwrap_or(written);
    if written.is_empty() {
        return Err("no file name".into());
    }
    let as_written = tidy(&folder.join(written));
    if as_written.is_file() {
        return Ok(Found {
            path: as_written,
            guess: None,
        });
    }
    let slashed = written.replace('\\', "/");
    let slashed_path = tidy(&folder.join(&slashed));
    if slashed_path.is_file() {
        return Ok(Found {
            path: slashed_path,
            guess: None,
        });
    }
    if let Some(path) = without_case(folder, Path::new(&slashed)) {
        return Ok(Found {
            guess: Some(format!(
                "matched {written:?} to {} without regard to case",
                path.display()
            )),
            path,
        });
    }
    let base = Path::new(&slashed).file_name().map(PathBuf::from);
    if let Some(base) = base.filter(|b| b.as_path() != Path::new(&slashed)) {
        if let Some(path) = without_case(folder, &base) {
            return Ok(Found {
                guess: Some(format!(
                    "{written:?} does not exist here; using {} (the same name beside the file)",
                    path.display()
                )),
                path,
            });
        }
    }
    Err(format!(
        "no such file (looked for {})",
        slashed_path.display()
    ))
}

/// The path without its `.` components (`./a.mtl` is `a.mtl` in messages).
fn tidy(path: &Path) -> PathBuf {
    path.components()
        .filter(|c| !matches!(c, Component::CurDir))
        .collect()
}

/// `relative` under `folder`, each component matched case-insensitively
/// where the exact one is missing.
fn without_case(folder: &Path, relative: &Path) -> Option<PathBuf> {
    let mut at = folder.to_path_buf();
    for component in relative.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => at.push(".."),
            // An absolute path (or a Windows drive) from the author's disk is
            // not looked up from the root here: step 4 takes its last part.
            Component::RootDir | Component::Prefix(_) => return None,
            Component::Normal(name) => {
                let exact = at.join(name);
                if exact.exists() {
                    at = exact;
                    continue;
                }
                let wanted = name.to_string_lossy().to_lowercase();
                let mut matches: Vec<PathBuf> = std::fs::read_dir(&at)
                    .ok()?
                    .filter_map(|entry| entry.ok())
                    .filter(|entry| entry.file_name().to_string_lossy().to_lowercase() == wanted)
                    .map(|entry| entry.path())
                    .collect();
                // Two files differing only in case: take one reproducibly.
                matches.sort();
                at = matches.into_iter().next()?;
            }
        }
    }
    at.is_file().then_some(at)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("phongvk-lookup-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("Textures")).expect("dir");
        std::fs::write(dir.join("wal67ar_small.jpg"), b"x").expect("write");
        std::fs::write(dir.join("Textures/Wood.JPG"), b"x").expect("write");
        dir
    }

    #[test]
    fn windows_names_are_found_and_guesses_said() {
        let dir = folder("win");
        let found = find(&dir, r".\wal67ar_small.jpg").expect("backslash");
        assert_eq!(found.path, dir.join("wal67ar_small.jpg"));
        assert_eq!(found.guess, None);
        let found = find(&dir, r"textures\wood.jpg").expect("case");
        assert_eq!(found.path, dir.join("Textures/Wood.JPG"));
        assert!(found.guess.is_some_and(|g| g.contains("case")));
        let found = find(&dir, r"C:\Users\someone\maps\WAL67AR_small.jpg").expect("basename");
        assert_eq!(found.path, dir.join("wal67ar_small.jpg"));
        assert!(found.guess.is_some_and(|g| g.contains("beside")));
        let found = find(&dir, "\"wal67ar_small.jpg\"").expect("quoted");
        assert_eq!(found.guess, None);
        let missing = find(&dir, "nothing.png").expect_err("missing");
        assert!(missing.contains("nothing.png"), "{missing}");
        assert!(find(&dir, "  ").is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
