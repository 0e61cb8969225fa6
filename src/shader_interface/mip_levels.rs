//! A texture's mip levels as the GPU built them: what the upload reads back
//! ([`crate::vulkan::texture_image::TextureImage::read_levels`]) and the
//! sampler's twin samples ([`crate::reference::texture`], which decodes a
//! texel with its bound: `Level::decoded`).

/// One mip level: width, height, texels (row 0 at the top).
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// The texels, as the level holds them.
    pub texels: LevelTexels,
}

/// A level's texels in the image's format.
#[derive(Clone, Debug, PartialEq)]
pub enum LevelTexels {
    /// `R32G32B32A32_SFLOAT`: linear RGBA, read as they are.
    Float(Vec<[f32; 4]>),
    /// `R8G8B8A8_SRGB`: sRGB codes, decoded by the sampler.
    Srgb8(Vec<[u8; 4]>),
}

impl Level {
    /// How many texels the level holds.
    #[must_use]
    pub fn len(&self) -> usize {
        match &self.texels {
            LevelTexels::Float(t) => t.len(),
            LevelTexels::Srgb8(t) => t.len(),
        }
    }

    /// Whether it holds none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
