//! The lecture program: the lecture's own shaders (`glsl/lecture.vert`,
//! `glsl/lecture.frag`), one light and one material, drawn as the lecture's
//! comparison panels (the default job's `lecture.png`).
//!
//! - [`lighting`]: the lecture's constants as parameters and the std140
//!   `Lecture` block;
//! - [`scene`]: what to draw, the panels included;
//! - [`render`]: a scene turned into a frame on the Vulkan flow;
//! - [`cross_check`]: every pixel of that frame against the Rust twin
//!   ([`crate::reference::fragment`]);
//! - [`caption`]: the panels' labels drawn into the read-back frame, where
//!   the cross-check found background (the default job's captions).

pub mod caption;
pub mod cross_check;
pub mod lighting;
pub mod render;
pub mod scene;
