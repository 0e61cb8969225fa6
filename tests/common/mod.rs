//! Shared by the integration tests: a validated lavapipe device, the
//! validation verdict, and the actual / expected / difference images.

#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::Arc;

use phongvk::error::{RUNTIME_PACKAGES, VALIDATION_PACKAGE};
use phongvk::output;
use phongvk::vulkan::device::Device;
use phongvk::vulkan::physical_device::DeviceChoice;
use phongvk::vulkan::validation::Messages;

/// lavapipe with the validation layer and synchronization validation on.
/// Fails, never skips, when either is missing, naming the packages.
pub fn validated_device() -> (Arc<Device>, Arc<Messages>) {
    match Device::new(&DeviceChoice::Lavapipe, true) {
        Ok(device) => {
            let messages = device.instance.messages();
            (device, messages)
        }
        Err(e) => panic!(
            "these tests need lavapipe and the validation layer: {e}\n\
             install: apt-get install {RUNTIME_PACKAGES} {VALIDATION_PACKAGE}"
        ),
    }
}

/// Fails the test on any validation warning or error, printing all of them.
/// Call after every Vulkan object is dropped, so teardown is checked too.
pub fn assert_validation_clean(messages: &Messages) {
    let all = messages.all();
    assert!(
        all.is_empty(),
        "the validation layer reported {} message(s):\n{}",
        all.len(),
        all.join("\n")
    );
}

/// Where the tests write their images.
pub fn output_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("test-output");
    std::fs::create_dir_all(&dir).expect("create the test output folder");
    dir
}

/// Writes `<name>-actual.png`, `-expected.png` and `-difference.png` and
/// returns where they are.
pub fn write_images(name: &str, size: (u32, u32), images: [&[u8]; 3]) -> PathBuf {
    let dir = output_dir();
    output::write_comparison(&dir, &format!("{name}-"), size, images)
        .expect("write the test images");
    dir.join(format!("{name}-*.png"))
}

/// Runs the `phongvk` binary in `dir`, validated like the library tests.
pub fn phongvk(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_phongvk"))
        .args(args)
        .current_dir(dir)
        // Every run is validated, like the library tests.
        .env("PHONGVK_VALIDATION", "1")
        .output()
        .expect("run phongvk")
}

/// A run's stdout and stderr together.
pub fn text(out: &std::process::Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// An empty folder `NAME-PID` under [`output_dir`].
pub fn scratch(name: &str) -> PathBuf {
    let dir = output_dir().join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create a scratch folder");
    dir
}
