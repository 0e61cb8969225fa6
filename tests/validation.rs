//! The validation verdict means something only if mistakes are heard: these
//! tests make two on purpose and check the messenger collected them. And it
//! means something only if what is not a mistake is not counted: a run with
//! validation exported the Vulkan SDK's way passes, in both binaries (the
//! same with a real error: `tests/validation_env.rs`).

mod common;

use std::path::PathBuf;
use std::process::Command;

use ash::vk;

use phongvk::vulkan::barriers;
use phongvk::vulkan::buffer::Buffer;
use phongvk::vulkan::commands::Commands;
use phongvk::vulkan::image::{subresource_range, whole_image_to_packed_rows, Image};
use phongvk::vulkan::pipeline::COLOR_FORMAT;
use phongvk::vulkan::validation::fails_the_run;

/// The two ways to name the layer in the environment, as the loader reads
/// them: the Vulkan SDK's usual setting and the loader's newer filter.
const EXPORTS: [(&str, &str); 2] = [
    ("VK_INSTANCE_LAYERS", "VK_LAYER_KHRONOS_validation"),
    ("VK_LOADER_LAYERS_ENABLE", "*validation"),
];

fn empty_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "phongvk-validation-env-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn an_invalid_create_info_is_reported() {
    let (device, messages) = common::validated_device();
    common::assert_a_size_0_buffer_is_reported(device, &messages, "");
}

#[test]
fn synchronization_validation_hears_a_missing_barrier() {
    // Clear an image and copy it out with no barrier between the clear's
    // writes and the copy's reads. lavapipe still returns the right pixels;
    // only synchronization validation can tell.
    let (device, messages) = common::validated_device();
    let image = Image::new(
        &device,
        vk::Extent2D {
            width: 16,
            height: 16,
        },
        COLOR_FORMAT,
        vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC,
        vk::ImageAspectFlags::COLOR,
        "hazard image",
    )
    .expect("image");
    let readback = Buffer::new(
        &device,
        16 * 16 * 4,
        vk::BufferUsageFlags::TRANSFER_DST,
        vk::MemoryPropertyFlags::HOST_CACHED,
        "hazard readback",
    )
    .expect("buffer");
    let mut commands = Commands::new(&device).expect("commands");
    let d = &device.device;
    let cmd = commands.begin().expect("begin");
    let to_general = vk::ImageMemoryBarrier2::default()
        .src_stage_mask(vk::PipelineStageFlags2::NONE)
        .src_access_mask(vk::AccessFlags2::NONE)
        .dst_stage_mask(vk::PipelineStageFlags2::CLEAR)
        .dst_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
        .old_layout(vk::ImageLayout::UNDEFINED)
        .new_layout(vk::ImageLayout::GENERAL)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .image(image.image)
        .subresource_range(subresource_range(vk::ImageAspectFlags::COLOR));
    barriers::record(d, cmd, "before the clear", &[to_general], &[]);
    let region = whole_image_to_packed_rows(image.extent);
    let red = vk::ClearColorValue {
        float32: [1.0, 0.0, 0.0, 1.0],
    };
    // SAFETY: valid handles in the layouts given; the missing barrier between
    // the clear and the copy is the point.
    unsafe {
        d.cmd_clear_color_image(
            cmd,
            image.image,
            vk::ImageLayout::GENERAL,
            &red,
            &[subresource_range(vk::ImageAspectFlags::COLOR)],
        );
        d.cmd_copy_image_to_buffer(
            cmd,
            image.image,
            vk::ImageLayout::GENERAL,
            readback.buffer,
            &[region],
        );
    }
    barriers::record(
        d,
        cmd,
        "before the host reads",
        &[],
        &[barriers::transfer_write_to_host_read(readback.buffer)],
    );
    commands.submit_and_wait().expect("submit");
    assert_eq!(
        &readback.read().expect("read")[..4],
        &[255, 0, 0, 255],
        "lavapipe forgives the mistake"
    );
    drop((commands, readback, image, device));
    let all = messages.all();
    assert!(
        all.iter()
            .any(|m| m.contains("SYNC-HAZARD-READ-AFTER-WRITE")),
        "expected SYNC-HAZARD-READ-AFTER-WRITE, got {all:?}"
    );
}

#[test]
fn the_rule_counts_every_layer_message_and_the_loaders_errors_only() {
    use vk::DebugUtilsMessageSeverityFlagsEXT as S;
    use vk::DebugUtilsMessageTypeFlagsEXT as T;
    assert!(!fails_the_run(S::WARNING, T::GENERAL, "Loader Message"));
    assert!(fails_the_run(S::ERROR, T::GENERAL, "Loader Message"));
    assert!(fails_the_run(S::WARNING, T::VALIDATION, "Loader Message"));
    assert!(fails_the_run(
        S::WARNING,
        T::VALIDATION,
        "VUID-VkBufferCreateInfo-size-00912"
    ));
    assert!(fails_the_run(S::WARNING, T::PERFORMANCE, "BestPractices-x"));
    assert!(fails_the_run(
        S::WARNING,
        T::GENERAL,
        "UNASSIGNED-khronos-validation-createinstance-status-message"
    ));
}

#[test]
fn both_binaries_pass_under_validation_exported_the_sdks_way() {
    for binary in [
        env!("CARGO_BIN_EXE_phongvk"),
        env!("CARGO_BIN_EXE_lecture_in_one_file"),
    ] {
        for (variable, value) in EXPORTS {
            let name = std::path::Path::new(binary)
                .file_name()
                .unwrap()
                .to_string_lossy()
                .into_owned();
            let dir = empty_dir(&format!("{name}-{variable}"));
            let out = Command::new(binary)
                .current_dir(&dir)
                .env("PHONGVK_VALIDATION", "1")
                .env(variable, value)
                .output()
                .unwrap();
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(
                out.status.success(),
                "{name} with PHONGVK_VALIDATION=1 {variable}={value}: {}\n{stderr}\n\
                 (needs lavapipe and the validation layer: apt-get install {} {})",
                out.status,
                phongvk::error::RUNTIME_PACKAGES,
                phongvk::error::VALIDATION_PACKAGE
            );
            assert!(
                !stderr.contains("[validation]"),
                "{name} printed a validation line: {stderr}"
            );
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
}
