//! The subcommands, one file each: its arguments (clap) and the glue from
//! them to the library. `src/main.rs` parses and dispatches.

pub mod bench;
pub mod conformance;
pub mod devices;
pub mod info;
pub mod render;
pub mod stress;

mod progress;
mod values;

/// The validation layer's messages of a run: any message fails it.
pub type Messages = std::sync::Arc<phongvk::vulkan::validation::Messages>;
