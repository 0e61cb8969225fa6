//! A mutation run's outcome, as text for the terminal, `mutation.json` and
//! `mutation-junit.xml` (one `<testcase>` per scored mutant, a survivor as
//! its `<failure>`, so CI shows each hole in the catalog by name).

use serde::Serialize;

use crate::suite::conformance::junit::{escape, Place};

use super::{Fate, Mutant};

/// The outcome of a mutation run.
#[derive(Clone, Debug, Default, Serialize)]
pub struct MutationReport {
    /// Mutants the operators proposed over the set.
    pub generated: usize,
    /// Those run (all, or the sample).
    pub mutants: Vec<Mutant>,
    /// Entries of the list that a case killed: not equivalent after all.
    pub killed_equivalents: Vec<String>,
    /// Cases left out, as the device's baseline expects them to fail
    /// (name, the baseline's reason): no mutant is judged there.
    pub left_out: Vec<(String, String)>,
    /// Wall time, seconds.
    pub seconds: f64,
}

impl MutationReport {
    /// How many ended as `fate`.
    #[must_use]
    pub fn count(&self, fate: fn(&Fate) -> bool) -> usize {
        self.mutants.iter().filter(|m| fate(&m.fate)).count()
    }

    /// killed / (killed + survived): reviewed equivalents, identical SPIR-V
    /// and mutants that do not compile are not scored.
    #[must_use]
    pub fn score(&self) -> f64 {
        let killed = self.count(Fate::is_killed);
        let survived = self.count(Fate::is_survived);
        killed as f64 / (killed + survived).max(1) as f64
    }

    /// The report as text: the counts, the score, every survivor with the
    /// largest difference it made, and the candidate equivalents apart.
    #[must_use]
    pub fn text(&self) -> String {
        let killed = self.count(Fate::is_killed);
        let survived = self.count(Fate::is_survived);
        let candidates = self.count(Fate::is_candidate);
        let in_generic = self.count(|f| {
            matches!(
                f,
                Fate::Killed {
                    pipelines: crate::model::render::Pipelines::Generic,
                    ..
                }
            )
        });
        let mut text = format!(
            "mutants: {} generated, {} run: {} not compiled, {} identical SPIR-V, {} reviewed \
             equivalent; {killed} killed ({in_generic} of them only by the generic pipelines), \
             {survived} survived ({candidates} of them candidate equivalents); score {:.1} % \
             ({killed} of {}); {:.1} s\n",
            self.generated,
            self.mutants.len(),
            self.count(|f| *f == Fate::NotCompiled),
            self.count(|f| *f == Fate::Identical),
            self.count(|f| matches!(f, Fate::Equivalent { .. })),
            100.0 * self.score(),
            killed + survived,
            self.seconds
        );
        if !self.left_out.is_empty() {
            let names: Vec<&str> = self.left_out.iter().map(|(n, _)| n.as_str()).collect();
            text.push_str(&format!(
                "left out, as the baseline expects them to fail: {} case(s), {}\n",
                names.len(),
                names.join(", ")
            ));
        }
        for m in &self.mutants {
            if let Fate::Survived {
                identical_renders: false,
                largest_difference,
                at,
                note,
            } = &m.fate
            {
                text.push_str(&format!(
                    "SURVIVED #{} {}: largest code difference {largest_difference} at {at}{}\n",
                    m.id,
                    m.name(),
                    note.as_deref()
                        .map(|n| format!(" ({n})"))
                        .unwrap_or_default()
                ));
            }
        }
        for m in self.mutants.iter().filter(|m| m.fate.is_candidate()) {
            text.push_str(&format!(
                "CANDIDATE EQUIVALENT #{} {}: renders every case bit for bit like the original; \
                 reviewed, it is listed as: {}\n",
                m.id,
                m.name(),
                m.key
            ));
        }
        for killed in &self.killed_equivalents {
            text.push_str(&format!(
                "WRONG equivalent-list entry (a case tells it apart): {killed}\n"
            ));
        }
        text
    }

    /// The scored mutants as JUnit XML: a survivor fails.
    #[must_use]
    pub fn junit(&self) -> String {
        let scored: Vec<&Mutant> = self
            .mutants
            .iter()
            .filter(|m| m.fate.is_killed() || m.fate.is_survived())
            .collect();
        let mut xml = format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"phongvk mutation\" tests=\"{}\" failures=\"{}\" time=\"{:.3}\">\n",
            scored.len(),
            self.count(Fate::is_survived),
            self.seconds
        );
        for m in scored {
            let name = escape(&format!("#{} {}", m.id, m.name()), Place::Attribute);
            let file = escape(&m.file, Place::Attribute);
            match &m.fate {
                Fate::Survived {
                    identical_renders,
                    largest_difference,
                    at,
                    ..
                } => {
                    let message = if *identical_renders {
                        "survived, rendering every case like the original: a candidate equivalent"
                            .to_string()
                    } else {
                        format!("survived; largest code difference {largest_difference} at {at}")
                    };
                    xml.push_str(&format!(
                        "  <testcase classname=\"{file}\" name=\"{name}\">\n    <failure message=\"{}\"/>\n  </testcase>\n",
                        escape(&message, Place::Attribute)
                    ));
                }
                Fate::Killed {
                    case,
                    pipelines,
                    detail,
                } => xml.push_str(&format!(
                    "  <testcase classname=\"{file}\" name=\"{name}\">\n    <system-out>killed by {} ({pipelines:?} pipelines): {}</system-out>\n  </testcase>\n",
                    escape(case, Place::Text),
                    escape(detail, Place::Text)
                )),
                _ => {}
            }
        }
        xml.push_str("</testsuite>\n");
        xml
    }
}

/// The largest channel difference of `codes` from `original` (RGBA rows of
/// `width` pixels), and where, or `None` where they are identical.
pub(super) fn largest_difference(
    codes: &[u8],
    original: &[u8],
    width: usize,
) -> Option<(u8, usize, usize, usize)> {
    if codes == original {
        return None;
    }
    if codes.len() != original.len() {
        return Some((255, 0, 0, 0));
    }
    let (i, d) = codes
        .iter()
        .zip(original)
        .map(|(a, b)| a.abs_diff(*b))
        .enumerate()
        .max_by_key(|&(i, d)| (d, std::cmp::Reverse(i)))?;
    let pixel = i / 4;
    Some((d, pixel % width.max(1), pixel / width.max(1), i % 4))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_candidate_equivalent_is_printed_with_the_key_to_list_it_by() {
        let report = MutationReport {
            generated: 1,
            mutants: vec![Mutant {
                id: 7,
                file: "a.frag".into(),
                line: 3,
                column: 6,
                mutation: "`+` → `-`".into(),
                key: "a.frag: `+` → `-` in x = b«+»c;".into(),
                fate: Fate::Survived {
                    identical_renders: true,
                    largest_difference: 0,
                    at: String::new(),
                    note: None,
                },
            }],
            ..MutationReport::default()
        };
        let text = report.text();
        assert!(
            text.contains(
                "CANDIDATE EQUIVALENT #7 a.frag:3:6: `+` → `-`: renders every case bit for bit \
                 like the original; reviewed, it is listed as: a.frag: `+` → `-` in x = b«+»c;\n"
            ),
            "{text}"
        );
    }
}
