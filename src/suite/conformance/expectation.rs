//! What a case expects of its renders: `[case] expect` in a case file.

/// What a case expects of its renders (`[case] expect`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expectation {
    /// `"shading"` (the default): every pixel against the reference, under
    /// validation, and the two renders bit-identical.
    Shading,
    /// `"msaa"`: the 1× render as for `Shading`, and the case's multisampled
    /// resolve as [`super::msaa`] checks it.
    Msaa,
}

impl Expectation {
    /// The expectation `expect` names (absent: `Shading`), or the message
    /// that says it names none.
    pub fn from_name(expect: Option<&str>) -> std::result::Result<Self, String> {
        match expect.unwrap_or("shading") {
            "shading" => Ok(Expectation::Shading),
            "msaa" => Ok(Expectation::Msaa),
            unknown => Err(format!(
                "unknown expect = {unknown:?} (\"shading\" or \"msaa\")"
            )),
        }
    }
}
