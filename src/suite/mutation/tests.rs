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

/// The model set with `edit` applied to the text of file `name`.
fn model_with(name: &str, edit: impl Fn(&str) -> String) -> Vec<(String, String)> {
    let mut files = shader_set(None).expect("the model set");
    let file = files.iter_mut().find(|(n, _)| n == name).expect(name);
    let edited = edit(&file.1);
    assert_ne!(edited, file.1, "the edit of {name} changed nothing");
    file.1 = edited;
    files
}

fn model_list() -> Equivalents {
    Equivalents::parse(
        equivalents::MODEL_EQUIVALENTS,
        Path::new(equivalents::MODEL_EQUIVALENTS_PATH),
    )
    .expect("the shipped list parses")
}

#[test]
fn every_model_mutant_has_a_key_of_its_own() {
    let all = generate(&shader_set(None).expect("the model set")).expect("unique keys");
    assert!(all.edits.len() > 200, "{} mutants", all.edits.len());
    let distinct: std::collections::BTreeSet<&String> = all.keys.iter().collect();
    assert_eq!(distinct.len(), all.edits.len());
}

#[test]
fn every_entry_of_the_model_list_names_a_generated_mutant() {
    let all = generate(&shader_set(None).expect("the model set")).expect("keys");
    let list = model_list();
    assert!(!list.entries.is_empty());
    list.check(&all.keys).expect("no stale entry");
}

#[test]
fn lines_added_above_the_mutants_leave_every_entry_on_its_mutant() {
    let before = generate(&shader_set(None).expect("the model set")).expect("keys");
    // A comment and a blank line at the top of the lighting code, as a
    // port's author might add: every line below moves by two.
    let files = model_with("model_lighting.glsl", |t| {
        format!("// a note nobody reviewed\n\n{t}")
    });
    let after = generate(&files).expect("keys");
    let list = model_list();
    list.check(&after.keys)
        .expect("every entry still names a mutant");
    let mut moved = 0;
    for key in list.entries.keys() {
        let at = |g: &Generated| g.keys.iter().position(|k| k == key).expect("listed");
        let (i, j) = (at(&before), at(&after));
        // The same mutant: the same number, file and change.
        assert_eq!(i, j, "{key}");
        let ((f, old), (_, new)) = (&before.edits[i], &after.edits[j]);
        assert_eq!(old.description, new.description);
        if files[*f].0 == "model_lighting.glsl" {
            assert_eq!(new.line, old.line + 2, "{key}");
            moved += 1;
        }
    }
    // Entries of the lighting code exist, so a `file:line:column` key
    // would have lost them.
    assert!(moved > 10, "{moved} entries moved");
}

#[test]
fn an_edit_of_a_mutated_line_unmatches_its_entries_naming_the_first() {
    let before = generate(&shader_set(None).expect("the model set")).expect("keys");
    let line = "if (SPECULAR != 0 && lambertian > 0.0) {";
    let files = model_with("model_lighting.glsl", |t| {
        t.replacen(line, "if (SPECULAR != 0 && 0.0 < lambertian) {", 1)
    });
    let after = generate(&files).expect("keys");
    let list = model_list();
    let e = list.check(&after.keys).unwrap_err().to_string();
    // The entries whose mutants were on that line, and only they.
    let model = shader_set(None).expect("the model set");
    let lit = model
        .iter()
        .position(|(n, _)| n == "model_lighting.glsl")
        .expect("the lighting code");
    let number = model[lit]
        .1
        .lines()
        .position(|l| l.trim() == line)
        .expect("the line")
        + 1;
    let on_line: Vec<(&String, usize)> = list
        .entries
        .iter()
        .filter(|(k, _)| {
            let i = before.keys.iter().position(|g| g == *k).expect("listed");
            let (f, edit) = &before.edits[i];
            *f == lit && edit.line == number
        })
        .map(|(k, entry)| (k, entry.line))
        .collect();
    assert_eq!(on_line.len(), 3, "{on_line:?}");
    let (first, at) = on_line.iter().min_by_key(|(_, l)| *l).expect("one");
    assert!(
        e.starts_with(&format!(
            "{}:{at}: `{first}`",
            equivalents::MODEL_EQUIVALENTS_PATH
        )) && e.contains("2 more entries"),
        "{e}"
    );
    let stale = list
        .entries
        .keys()
        .filter(|k| !after.keys.contains(k))
        .count();
    assert_eq!(stale, 3);
}
