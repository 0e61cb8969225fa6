//! [`Mesh::unwelded`]: every triangle with three vertices of its own, the
//! vertex stream of the cross-check's taps.

use super::{Mesh, MeshError};

impl Mesh {
    /// The same triangles, in the same order and winding, with no vertex
    /// shared: triangle `t` is vertices `3t`, `3t + 1`, `3t + 2`, copies of
    /// its corners. The taps' vertex shader names a fragment's triangle by
    /// its provoking (first) vertex, `gl_VertexIndex / 3` (`glsl/model.vert`),
    /// which only a stream like this one makes the triangle's index in the
    /// draw. Every triangle is kept, degenerate ones too: the numbering is
    /// the one the reference reads the prepared mesh by.
    ///
    /// # Errors
    /// A triangle with an index outside `vertices` (the fields are public, so
    /// such a mesh can exist), or more corners than `u32` indices reach.
    pub fn unwelded(&self) -> Result<Mesh, MeshError> {
        let invalid = |reason: String| MeshError::InvalidMesh { reason };
        u32::try_from(self.indices.len()).map_err(|_| {
            invalid(format!(
                "{} corners do not fit u32 indices",
                self.indices.len()
            ))
        })?;
        let vertices = self
            .indices
            .iter()
            .enumerate()
            .map(|(corner, &i)| {
                self.vertices.get(i as usize).copied().ok_or_else(|| {
                    invalid(format!(
                        "triangle {} names vertex {i}, of {}",
                        corner / 3,
                        self.vertices.len()
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        // Checked above: every corner number fits a u32.
        let indices = (0..self.indices.len() as u32).collect();
        Ok(Mesh { vertices, indices })
    }
}
