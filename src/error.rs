//! The crate's one error type. Every variant names what failed: the Vulkan call
//! and its result, the file and the reason, or the missing package.

use std::fmt;
use std::path::PathBuf;

use ash::vk;

/// The packages a fresh Debian 12 machine needs to render.
pub const RUNTIME_PACKAGES: &str = "libvulkan1 mesa-vulkan-drivers";
/// The extra package the tests (and `--validate`) need.
pub const VALIDATION_PACKAGE: &str = "vulkan-validationlayers";

/// Everything that can go wrong, with enough context to act on it.
#[derive(Debug)]
pub enum Error {
    /// The Vulkan loader (`libvulkan.so.1`) could not be loaded.
    NoLoader(String),
    /// No Vulkan device matches, or none exists at all.
    NoDevice(String),
    /// The chosen device lacks a feature, format or limit this renderer needs.
    Unsupported(String),
    /// A Vulkan call returned an error.
    Vulkan {
        /// The Vulkan entry point, e.g. `vkCreateImage`.
        call: &'static str,
        /// What it returned.
        result: vk::Result,
    },
    /// The validation layer was asked for but is not installed.
    NoValidationLayer,
    /// A file could not be read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// What happened.
        source: std::io::Error,
    },
    /// A mesh could not be built or loaded (the message names the file).
    Mesh(crate::mesh::MeshError),
    /// A scene file is malformed or asks for something impossible.
    SceneFile {
        /// The file.
        path: PathBuf,
        /// The line of the table or key at fault, where known.
        line: Option<usize>,
        /// What is wrong, with the value.
        reason: String,
    },
    /// A parameter given by the user is out of its range.
    InvalidParameter(String),
    /// A user's shader port (`--shaders DIR`) that phongvk cannot run: the
    /// wrong files, or an interface other than the one phongvk provides.
    ShaderPort {
        /// The port's folder.
        dir: PathBuf,
        /// What is wrong, in one sentence.
        summary: String,
        /// One line per mismatch, each naming its file.
        lines: Vec<String>,
    },
    /// An image could not be encoded.
    Encode {
        /// The file being written.
        path: PathBuf,
        /// The encoder's reason.
        reason: String,
    },
}

/// `Result` with this crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NoLoader(reason) => write!(
                f,
                "no Vulkan loader ({reason}); install: apt-get install {RUNTIME_PACKAGES}"
            ),
            Error::NoDevice(reason) => write!(
                f,
                "no Vulkan device: {reason}; for lavapipe install: apt-get install {RUNTIME_PACKAGES}"
            ),
            Error::Unsupported(reason) => write!(f, "device not supported: {reason}"),
            Error::Vulkan { call, result } => write!(f, "{call} failed: {result:?}"),
            Error::NoValidationLayer => write!(
                f,
                "validation requested but VK_LAYER_KHRONOS_validation is not installed; \
                 install: apt-get install {VALIDATION_PACKAGE}"
            ),
            Error::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Error::Mesh(e) => write!(f, "{e}"),
                        Error::SceneFile { path, line: Some(line), reason } => write!(f, "{}:{line}: {reason}", path.display()),
            Error::SceneFile { path, line: None, reason } => write!(f, "{}: {reason}", path.display()),
            Error::InvalidParameter(reason) => write!(f, "invalid parameter: {reason}"),
            Error::ShaderPort {
                dir,
                summary,
                lines,
            } => {
                write!(f, "{}: {summary}", dir.display())?;
                for line in lines {
                    write!(f, "\n  {line}")?;
                }
                Ok(())
            }
            Error::Encode { path, reason } => write!(f, "{}: cannot encode: {reason}", path.display()),
        }
    }
}

impl std::error::Error for Error {}

impl From<crate::mesh::MeshError> for Error {
    fn from(e: crate::mesh::MeshError) -> Self {
        Error::Mesh(e)
    }
}

/// Attaches the Vulkan call name to an `ash` result: `unsafe { .. }.vk("vkCreateImage")?`.
pub trait VkResultExt<T> {
    /// Turns a `VkResult` into this crate's [`Error::Vulkan`] naming `call`.
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkResultExt<T> for std::result::Result<T, vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        self.map_err(|result| Error::Vulkan { call, result })
    }
}
