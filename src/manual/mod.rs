//! What the README used to hold, one page a topic: `cargo doc --open`, then
//! this module. Each chapter is a markdown file beside this one
//! (`src/manual/*.md`), included as a documentation module, so it reads the
//! same on GitHub and here. `tests/manual.rs` holds the chapters to the
//! repository: every file, `file:line` and image they name exists, and (run
//! by `.ci/run` after the runs that make them) the mutation score and the
//! width table of [`tight_verdicts`](crate::manual::tight_verdicts) are what
//! CI printed; `tests/trace_order.rs` holds the trace excerpt of
//! [`reading_the_code`](crate::manual::reading_the_code) to what the default
//! job prints.
//!
//! **The teaching reference for raw Vulkan**
//!
//! - [`reading_the_code`](crate::manual::reading_the_code): where a student
//!   who knows OpenGL starts, the default job's trace, and what phongvk does
//!   where OpenGL does something else.
//! - [`code_layout`](crate::manual::code_layout): the folders, one part each.
//! - [`lecture_slides`](crate::manual::lecture_slides): the lecture panels,
//!   and each slide's GLSL lines beside their Rust twin.
//!
//! **The offscreen render binary**
//!
//! - [`using_it`](crate::manual::using_it): every command, the conventions
//!   and the exit status.
//! - [`scene_files`](crate::manual::scene_files): scene files (the whole
//!   lecture), textures, and real OBJ/MTL models as users have them.
//! - [`batch_rendering`](crate::manual::batch_rendering): turntables, frames
//!   in flight, what the files say they hold, alpha.
//! - [`skipping`](crate::manual::skipping): specialization, light lists and
//!   culling.
//! - [`one_image`](crate::manual::one_image): one image, start to finish:
//!   threads, the driver, the OBJ reader, memory.
//! - [`benchmark`](crate::manual::benchmark): `phongvk bench`, its targets,
//!   the PNG encoding and whole processes.
//!
//! **The shader conformance suite**
//!
//! - [`conformance`](crate::manual::conformance): the catalog, the verdicts,
//!   mutation testing, baselines and the self-test.
//! - [`port_contract`](crate::manual::port_contract): testing your own
//!   shaders: the interface and the rules a port is held to.
//! - [`two_implementations`](crate::manual::two_implementations): Mesa 22,
//!   Mesa 25 and SwiftShader, and what each found.
//! - [`tight_verdicts`](crate::manual::tight_verdicts): the suite's teeth
//!   (the mutation score) and the width of what it allows.
//! - [`guards_and_stress`](crate::manual::guards_and_stress): where the
//!   textbook formulas break, the guards, and the stress suite with its
//!   memory rule.
//! - [`cross_check`](crate::manual::cross_check): how the tests prove the
//!   pixels.
//!
//! **Images.** rustdoc copies no image into `target/doc`, so a chapter
//! names each image by its repository path as a reference link,
//! `![…][src/doc/x.png]`, and defines it twice: at its own end relative to
//! the markdown file (`../doc/x.png`, which GitHub follows), and here, first,
//! as the file's absolute path in this checkout (`image!` below), which the
//! built manual follows wherever the target folder is (the first definition
//! of a label wins). `tests/manual.rs` checks both point at a file.

/// The reference-link definition of the image at `path` (from the
/// repository's root) for the built manual: its absolute path in this
/// checkout, so a page under any `CARGO_TARGET_DIR` finds it.
macro_rules! image {
    ($path:literal) => {
        concat!(
            "[",
            $path,
            "]: <",
            env!("CARGO_MANIFEST_DIR"),
            "/",
            $path,
            ">\n"
        )
    };
}

#[doc = include_str!("reading_the_code.md")]
pub mod reading_the_code {}

#[doc = include_str!("code_layout.md")]
pub mod code_layout {}

#[doc = image!("src/doc/lecture.png")]
#[doc = include_str!("lecture_slides.md")]
pub mod lecture_slides {}

#[doc = include_str!("using_it.md")]
pub mod using_it {}

#[doc = image!("src/doc/multi-light.png")]
#[doc = image!("src/doc/shading-comparison.png")]
#[doc = image!("src/doc/textured.png")]
#[doc = include_str!("scene_files.md")]
pub mod scene_files {}

#[doc = include_str!("batch_rendering.md")]
pub mod batch_rendering {}

#[doc = include_str!("skipping.md")]
pub mod skipping {}

#[doc = include_str!("one_image.md")]
pub mod one_image {}

#[doc = image!("src/doc/bench.png")]
#[doc = include_str!("benchmark.md")]
pub mod benchmark {}

#[doc = include_str!("conformance.md")]
pub mod conformance {}

#[doc = include_str!("port_contract.md")]
pub mod port_contract {}

#[doc = include_str!("two_implementations.md")]
pub mod two_implementations {}

#[doc = include_str!("tight_verdicts.md")]
pub mod tight_verdicts {}

#[doc = include_str!("guards_and_stress.md")]
pub mod guards_and_stress {}

#[doc = include_str!("cross_check.md")]
pub mod cross_check {}
