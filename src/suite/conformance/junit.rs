//! JUnit XML, as CI systems read it: one `<testsuite>` with the counts
//! (`tests`, `failures`) and the time, one `<testcase>` per case
//! (`classname` = the topic, `name` = the file stem, `time`), and in a failed
//! one a `<failure>` whose `message` counts the failing pixels and whose
//! text is the details and validation messages.
//!
//! Written by hand: the format is three elements, and a crate for it would
//! bring more code than this file. What a hand-written writer must get right
//! is the escaping, since a case's name, its topic, a validation message or a
//! compiler's output may hold any character.

use super::CaseOutcome;

/// The JUnit XML of a run.
#[must_use]
pub fn xml(outcomes: &[CaseOutcome]) -> String {
    let failures = outcomes.iter().filter(|o| !o.passed).count();
    let time: f64 = outcomes.iter().map(|o| o.seconds).sum();
    let mut xml = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"phongvk conformance\" tests=\"{}\" failures=\"{failures}\" time=\"{time:.3}\">\n",
        outcomes.len()
    );
    for o in outcomes {
        xml.push_str(&testcase(o));
    }
    xml.push_str("</testsuite>\n");
    xml
}

/// One case's `<testcase>` element, on its own lines.
fn testcase(o: &CaseOutcome) -> String {
    let mut xml = format!(
        "  <testcase classname=\"{}\" name=\"{}\" time=\"{:.3}\">",
        escape(&o.topic, Place::Attribute),
        escape(&o.name, Place::Attribute),
        o.seconds
    );
    if !o.passed {
        let mut body = o.details.join("\n");
        for v in &o.validation {
            body.push_str(&format!("\nvalidation: {v}"));
        }
        xml.push_str(&format!(
            "\n    <failure message=\"{} failing pixel(s)\">{}</failure>\n  ",
            o.failures,
            escape(&body, Place::Text)
        ));
    }
    xml.push_str("</testcase>\n");
    xml
}

/// Where escaped text goes: a reader treats the whitespace of each differently.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Place {
    /// An attribute value in double quotes: a reader turns a raw tab, line
    /// feed or carriage return into a space.
    Attribute,
    /// Character data: a reader turns a raw carriage return into a line feed.
    Text,
}

/// `value` as XML for `place`, read back as `value` by any conforming
/// reader: the markup characters as entities, the whitespace the reader
/// would fold as character references, and the characters XML 1.0 cannot
/// carry at all, not even as a reference ([`unrepresentable`]), as U+FFFD.
fn escape(value: &str, place: Place) -> String {
    let mut xml = String::with_capacity(value.len());
    for c in value.chars() {
        match (c, place) {
            ('&', _) => xml.push_str("&amp;"),
            ('<', _) => xml.push_str("&lt;"),
            ('>', _) => xml.push_str("&gt;"),
            ('"', _) => xml.push_str("&quot;"),
            ('\r', _) => xml.push_str("&#13;"),
            ('\t', Place::Attribute) => xml.push_str("&#9;"),
            ('\n', Place::Attribute) => xml.push_str("&#10;"),
            (c, _) if unrepresentable(c) => xml.push(char::REPLACEMENT_CHARACTER),
            (c, _) => xml.push(c),
        }
    }
    xml
}

/// Whether XML 1.0 has no way to write `c`: the C0 controls other than tab,
/// line feed and carriage return (ESC among them, which a compiler's
/// coloured output is full of), and U+FFFE, U+FFFF. (A Rust string holds no
/// surrogates, the only other such characters.)
fn unrepresentable(c: char) -> bool {
    matches!(
        c,
        '\u{0}'..='\u{8}' | '\u{B}' | '\u{C}' | '\u{E}'..='\u{1F}' | '\u{FFFE}' | '\u{FFFF}'
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The worst a name, a topic or a message can hold: markup, entities,
    /// quotes, a CDATA end, a compiler's ANSI colours (ESC), NUL and other C0
    /// controls, DEL, tab, CR LF, non-ASCII, and a noncharacter.
    const HOSTILE: &str = "a<b>&amp;\"q\" 'x' ]]> \u{1b}[31merror\u{1b}[0m \0\u{b}\u{c}\u{7f} \
                           tab\there\r\nline é 💡 \u{fffe}";

    /// What a reader must get back: `s`, with what XML cannot carry as U+FFFD.
    fn read_back(s: &str) -> String {
        s.chars()
            .map(|c| if unrepresentable(c) { '\u{fffd}' } else { c })
            .collect()
    }

    #[test]
    fn hostile_text_reads_back_through_a_conforming_parser() {
        let failed = CaseOutcome {
            name: format!("name {HOSTILE}"),
            topic: format!("topic {HOSTILE}"),
            failures: 3,
            details: vec![format!("detail {HOSTILE}"), "second".into()],
            validation: vec![format!("message {HOSTILE}")],
            seconds: 0.25,
            ..CaseOutcome::default()
        };
        let passed = CaseOutcome {
            passed: true,
            seconds: 1.0,
            ..CaseOutcome::default()
        };
        let xml = xml(&[failed.clone(), passed]);
        let doc = roxmltree::Document::parse(&xml).unwrap_or_else(|e| panic!("{e}:\n{xml}"));
        let suite = doc.root_element();
        assert!(suite.has_tag_name("testsuite"));
        assert_eq!(suite.attribute("tests"), Some("2"));
        assert_eq!(suite.attribute("failures"), Some("1"));
        assert_eq!(suite.attribute("time"), Some("1.250"));
        let cases: Vec<_> = suite
            .children()
            .filter(|n| n.has_tag_name("testcase"))
            .collect();
        assert_eq!(cases.len(), 2);
        let name = read_back(&failed.name);
        let topic = read_back(&failed.topic);
        assert_eq!(cases[0].attribute("name"), Some(name.as_str()));
        assert_eq!(cases[0].attribute("classname"), Some(topic.as_str()));
        assert_eq!(cases[0].attribute("time"), Some("0.250"));
        let failure = cases[0].children().find(|n| n.has_tag_name("failure"));
        assert_eq!(
            failure.and_then(|f| f.attribute("message")),
            Some("3 failing pixel(s)")
        );
        let body = read_back(&format!(
            "detail {HOSTILE}\nsecond\nvalidation: message {HOSTILE}"
        ));
        assert_eq!(failure.and_then(|f| f.text()), Some(body.as_str()));
        assert!(!cases[1].children().any(|n| n.has_tag_name("failure")));
    }

    #[test]
    fn the_layout_is_the_one_ci_reads() {
        let outcomes = [
            CaseOutcome {
                name: "a".into(),
                topic: "terms".into(),
                passed: true,
                seconds: 0.5,
                ..CaseOutcome::default()
            },
            CaseOutcome {
                name: "b".into(),
                topic: "msaa".into(),
                failures: 2,
                details: vec!["x".into()],
                validation: vec!["v".into()],
                seconds: 1.0,
                ..CaseOutcome::default()
            },
        ];
        assert_eq!(
            xml(&outcomes),
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
             <testsuite name=\"phongvk conformance\" tests=\"2\" failures=\"1\" time=\"1.500\">\n  \
             <testcase classname=\"terms\" name=\"a\" time=\"0.500\"></testcase>\n  \
             <testcase classname=\"msaa\" name=\"b\" time=\"1.000\">\n    \
             <failure message=\"2 failing pixel(s)\">x\nvalidation: v</failure>\n  \
             </testcase>\n\
             </testsuite>\n"
        );
    }
}
