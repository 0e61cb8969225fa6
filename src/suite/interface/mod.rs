//! TEMPORARY stub (replaced by the interface check's branch).

/// Which interface a port keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Contract {
    /// model.vert, model.frag.
    Model,
    /// lecture.vert, lecture.frag.
    Lecture,
}
impl Contract {
    /// In words.
    #[must_use]
    pub fn describe(&self) -> &'static str {
        match self {
            Contract::Model => "the model's interface (model.vert, model.frag)",
            Contract::Lecture => "the lecture's interface (lecture.vert, lecture.frag)",
        }
    }
}
