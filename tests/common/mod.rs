//! Shared by the integration tests: a validated device, the validation
//! verdict, the one rule by which a test is skipped, and the actual /
//! expected / difference images.
//!
//! **The device.** Every test runs on the device `PHONGVK_DEVICE` names
//! (as `--device` reads it: an index or part of a name; lavapipe where it
//! is unset), in process ([`device_choice`]) and in the binaries the tests
//! run, which read the same variable. So `PHONGVK_DEVICE=swiftshader cargo
//! test --release` runs the whole suite on SwiftShader.
//!
//! **The one skip rule.** A test is skipped only where it checks something
//! one driver has and the device is another driver ([`needs_driver`]:
//! llvmpipe's `LP_NUM_THREADS` and `GALLIVM_PERF`, lavapipe as the default
//! device), or where the device lacks an optional feature the test is about
//! ([`skip_for_driver`] with the feature named). A skip is printed on the
//! test's real stderr (past the harness's capture) and appended to
//! `skipped.txt` in the tests' output folder, so the count is in the output
//! and the note. Nothing else is skipped.

#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::Arc;

use ash::vk;
use phongvk::error::{RUNTIME_PACKAGES, VALIDATION_PACKAGE};
use phongvk::output;

use phongvk::vulkan::device::Device;
use phongvk::vulkan::instance::Instance;
use phongvk::vulkan::physical_device::{self, DeviceChoice, DEVICE_VARIABLE};
use phongvk::vulkan::validation::Messages;

/// The device the tests run on: `PHONGVK_DEVICE`, else lavapipe.
pub fn device_choice() -> DeviceChoice {
    DeviceChoice::given(None)
}

/// What a test that cannot get its device says: the device asked for, and
/// the packages lavapipe and the validation layer come in.
pub fn needs_device(e: impl std::fmt::Display) -> String {
    format!(
        "these tests need the device {} and the validation layer: {e}\n\
         install: apt-get install {RUNTIME_PACKAGES} {VALIDATION_PACKAGE}",
        DeviceChoice::variable()
            .map_or("lavapipe".to_string(), |d| format!("{DEVICE_VARIABLE}={d}")),
    )
}

/// The tests' device with the validation layer and synchronization
/// validation on. Fails, never skips, when either is missing, naming the
/// packages.
pub fn validated_device() -> (Arc<Device>, Arc<Messages>) {
    match Device::new(&device_choice(), true) {
        Ok(device) => {
            let messages = device.instance.messages();
            (device, messages)
        }
        Err(e) => panic!("{}", needs_device(e)),
    }
}

/// The tests' device's `driverID` and name, read without validation.
pub fn device_driver() -> (vk::DriverId, String) {
    let instance = Instance::new(false).unwrap_or_else(|e| panic!("{}", needs_device(e)));
    let physical = physical_device::choose(&instance, &device_choice())
        .unwrap_or_else(|e| panic!("{}", needs_device(e)));
    (
        physical.driver_id,
        format!("{} ({})", physical.name, physical.driver_info),
    )
}

/// The shipped baseline of the tests' device (`tests/conformance/baselines/`),
/// where its driver and version have one: the catalog's expected failures
/// there (SwiftShader's mirrored sample depth), each with its clause.
pub fn shipped_baseline() -> Option<PathBuf> {
    let (id, name) = device_driver();
    let file = match id {
        vk::DriverId::GOOGLE_SWIFTSHADER => "swiftshader.txt".to_string(),
        // "llvmpipe (LLVM 15.0.6, 256 bits) (Mesa 22.3.6 (LLVM 15.0.6))".
        vk::DriverId::MESA_LLVMPIPE => {
            let version = name.split("Mesa ").nth(1)?.split([' ', '-']).next()?;
            format!("lavapipe-mesa-{version}.txt")
        }
        _ => return None,
    };
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/conformance/baselines")
        .join(file);
    path.exists().then_some(path)
}

/// The skip rule's first half: `true` where the tests' device is the
/// driver `driver` (go on), else the test is skipped for `why` — what it
/// checks that only that driver has — and `false` (return).
#[must_use]
pub fn needs_driver(driver: vk::DriverId, why: &str) -> bool {
    let (id, name) = device_driver();
    if id == driver {
        return true;
    }
    skip_for_driver(&format!(
        "{why}; the device is {name}, {id:?}, not {driver:?}"
    ));
    false
}

/// Reports the test skipped under the driver rule, for `reason`: on the
/// real stderr, past the harness's capture, and in `skipped.txt`.
pub fn skip_for_driver(reason: &str) {
    use std::io::Write;
    let test = std::thread::current()
        .name()
        .unwrap_or("(unnamed test)")
        .to_string();
    let line = format!("skipped by the driver rule: {test}: {reason}\n");
    // std::io::stderr() itself is not captured (only the print macros are).
    let _ = std::io::stderr().write_all(line.as_bytes());
    let log = output_dir().join("skipped.txt");
    if let Ok(mut file) = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log)
    {
        let _ = file.write_all(line.as_bytes());
    }
}

/// Creates a deliberately invalid buffer (size 0,
/// VUID-VkBufferCreateInfo-size-00912) on `device`, drops the device and
/// fails the test unless the layer reported that VUID: validation that is
/// on must hear a real error. `when` ends the failure message.
pub fn assert_a_size_0_buffer_is_reported(device: Arc<Device>, messages: &Messages, when: &str) {
    let info = vk::BufferCreateInfo::default()
        .size(0)
        .usage(vk::BufferUsageFlags::VERTEX_BUFFER);
    // SAFETY: deliberately invalid (size 0); drivers such as lavapipe accept
    // it, and the buffer is destroyed at once.
    unsafe {
        if let Ok(buffer) = device.device.create_buffer(&info, None) {
            device.device.destroy_buffer(buffer, None);
        }
    }
    drop(device);
    let all = messages.all();
    assert!(
        all.iter()
            .any(|m| m.contains("VUID-VkBufferCreateInfo-size-00912")),
        "expected the size-0 error{when}, got {all:?}"
    );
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

/// [`phongvk`] with `PHONGVK_DEVICE` removed: a test of the default
/// device itself (call [`needs_driver`] with lavapipe first).
pub fn on_the_default_device(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_phongvk"))
        .args(args)
        .current_dir(dir)
        .env_remove(DEVICE_VARIABLE)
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
