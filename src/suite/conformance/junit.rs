//! JUnit XML, as CI systems read it: one `<testsuite>` with the counts
//! (`tests`, `failures`: the cases whose result the baseline did not
//! expect), the time and `<properties>` naming the device and the limits the
//! verdicts used; one `<testcase>` per case (`classname` = the topic, `name`
//! = the file stem, `time`) with its `status` and `expected` as properties.
//! An unexpected result carries a `<failure>` whose `message` says what was
//! expected and counts the failing pixels, and whose text is the details and
//! validation messages; an expected failure passes, with the same text in
//! `<system-out>`.
//!
//! Written by hand: the format is three elements, and a crate for it would
//! bring more code than this file. What a hand-written writer must get right
//! is the escaping, since a case's name, its topic, a validation message or a
//! compiler's output may hold any character.

use super::baseline::Status;
use super::summary::expectation;
use super::{CaseOutcome, Run};

/// The JUnit XML of a run.
#[must_use]
pub fn xml(run: &Run) -> String {
    let outcomes = &run.cases;
    let failures = run.unexpected().count();
    let time: f64 = outcomes.iter().map(|o| o.seconds).sum();
    let skipped = match outcomes
        .iter()
        .filter(|o| o.status == Status::NotSupported)
        .count()
    {
        0 => String::new(),
        n => format!(" skipped=\"{n}\""),
    };
    let mut xml = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"phongvk conformance\" tests=\"{}\" failures=\"{failures}\"{skipped} time=\"{time:.3}\">\n  <properties>\n",
        outcomes.len()
    );
    let mut properties = run.device.properties();
    if let Some(b) = &run.baseline {
        properties.push(("baseline", b.display().to_string()));
    }
    for (name, value) in properties {
        xml.push_str(&property(name, &value, "    "));
    }
    xml.push_str("  </properties>\n");
    for o in outcomes {
        xml.push_str(&testcase(o));
    }
    xml.push_str("</testsuite>\n");
    xml
}

/// One `<property>` element on its own line.
fn property(name: &str, value: &str, indent: &str) -> String {
    format!(
        "{indent}<property name=\"{}\" value=\"{}\"/>\n",
        escape(name, Place::Attribute),
        escape(value, Place::Attribute)
    )
}

/// One case's `<testcase>` element, on its own lines.
fn testcase(o: &CaseOutcome) -> String {
    let mut xml = format!(
        "  <testcase classname=\"{}\" name=\"{}\" time=\"{:.3}\">\n    <properties>\n",
        escape(&o.topic, Place::Attribute),
        escape(&o.name, Place::Attribute),
        o.seconds
    );
    xml.push_str(&property("status", &format!("{:?}", o.status), "      "));
    xml.push_str(&property(
        "expected",
        &format!("{:?}", o.expected),
        "      ",
    ));
    xml.push_str("    </properties>\n");
    let mut body = o.details.join("\n");
    for v in &o.validation {
        body.push_str(&format!("\nvalidation: {v}"));
    }
    if o.status == Status::NotSupported {
        // JUnit's own word for a test that did not run, which CI pages
        // count apart from passes and failures.
        xml.push_str(&format!(
            "    <skipped message=\"{}\"/>\n",
            escape(&body, Place::Attribute)
        ));
    } else if !o.status.matches() {
        xml.push_str(&format!(
            "    <failure message=\"{}; {} failing pixel(s)\">{}</failure>\n",
            escape(&expectation(o), Place::Attribute),
            o.failures,
            escape(&body, Place::Text)
        ));
    } else if !o.passed {
        xml.push_str(&format!(
            "    <system-out>{}\n{}</system-out>\n",
            escape(&expectation(o), Place::Text),
            escape(&body, Place::Text)
        ));
    }
    xml.push_str("  </testcase>\n");
    xml
}

/// Where escaped text goes: a reader treats the whitespace of each differently.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Place {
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
pub(crate) fn escape(value: &str, place: Place) -> String {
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
    use crate::suite::conformance::baseline::{Outcome, Status};
    use crate::suite::conformance::device_report::DeviceReport;

    fn run(cases: Vec<CaseOutcome>) -> Run {
        Run {
            cases,
            ..Run::default()
        }
    }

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
            outcome: Outcome::Fail,
            status: Status::Fail,
            ..CaseOutcome::default()
        };
        let passed = CaseOutcome {
            passed: true,
            seconds: 1.0,
            ..CaseOutcome::default()
        };
        let xml = xml(&run(vec![failed.clone(), passed]));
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
            Some("Fail, where the baseline expects a pass; 3 failing pixel(s)")
        );
        let body = read_back(&format!(
            "detail {HOSTILE}\nsecond\nvalidation: message {HOSTILE}"
        ));
        assert_eq!(failure.and_then(|f| f.text()), Some(body.as_str()));
        assert!(!cases[1].children().any(|n| n.has_tag_name("failure")));
    }

    #[test]
    fn the_layout_is_the_one_ci_reads() {
        let outcomes = vec![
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
                outcome: Outcome::Fail,
                status: Status::Fail,
                ..CaseOutcome::default()
            },
            CaseOutcome {
                name: "c".into(),
                topic: "textures".into(),
                failures: 1,
                details: vec!["y".into()],
                outcome: Outcome::Fail,
                expected: Outcome::Fail,
                expected_because: Some("known".into()),
                status: Status::ExpectedFail,
                ..CaseOutcome::default()
            },
        ];
        let run = Run {
            device: DeviceReport {
                device: "llvmpipe".into(),
                ..DeviceReport::default()
            },
            baseline: Some("base.txt".into()),
            pipelines: Default::default(),
            cases: outcomes,
            ..Run::default()
        };
        let properties = |status: &str, expected: &str| {
            format!(
                "    <properties>\n      \
                 <property name=\"status\" value=\"{status}\"/>\n      \
                 <property name=\"expected\" value=\"{expected}\"/>\n    \
                 </properties>\n"
            )
        };
        let xml = xml(&run);
        let expected = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n\
             <testsuite name=\"phongvk conformance\" tests=\"3\" failures=\"1\" time=\"1.500\">\n  \
             <properties>\n    <property name=\"device\" value=\"llvmpipe\"/>\n";
        assert!(xml.starts_with(expected), "{xml}");
        assert!(
            xml.contains("    <property name=\"baseline\" value=\"base.txt\"/>\n  </properties>\n")
        );
        let cases = format!(
            "  <testcase classname=\"terms\" name=\"a\" time=\"0.500\">\n{}  </testcase>\n  \
             <testcase classname=\"msaa\" name=\"b\" time=\"1.000\">\n{}    \
             <failure message=\"Fail, where the baseline expects a pass; 2 failing pixel(s)\">x\nvalidation: v</failure>\n  \
             </testcase>\n  \
             <testcase classname=\"textures\" name=\"c\" time=\"0.000\">\n{}    \
             <system-out>Fail, as the baseline expects (known)\ny</system-out>\n  \
             </testcase>\n\
             </testsuite>\n",
            properties("Pass", "Pass"),
            properties("Fail", "Pass"),
            properties("ExpectedFail", "Fail")
        );
        assert!(xml.ends_with(&cases), "{xml}");
    }
}
