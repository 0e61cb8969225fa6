//! JUnit XML, as CI systems read it: one `<testsuite>` with the counts
//! (`tests`, `failures`) and the time, one `<testcase>` per case
//! (`classname` = the topic, `name` = the file stem, `time`), and in a failed
//! one a `<failure>` whose `message` counts the failing pixels and whose
//! text is the details and validation messages.
//!
//! Written by hand: the format is three elements.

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
        escape(&o.topic),
        escape(&o.name),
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
            escape(&body)
        ));
    }
    xml.push_str("</testcase>\n");
    xml
}

/// `s` with the markup characters as entities.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
