//! Under load: a long batch reuses one renderer frame after frame; its
//! process memory stays flat, and the validation layer's object tracking
//! finds every Vulkan handle destroyed when the device goes.

mod common;

use glam::DVec3;
use phongvk::model::params::Shading;
use phongvk::model::render::{ModelRenderer, Target};
use phongvk::model::scene::lecture_sphere;
use phongvk::suite::stress::resident_kib;

/// The memory test reads the whole process's resident memory, so no other
/// test of this binary may run beside it: the harness runs tests on
/// threads, and the four-thread device test's allocations showed up as
/// "growth" (Mesa 25 in CI: 216 928 -> 227 736 KiB, where alone it stays
/// within 2 MiB). Each test holds this lock.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn a_long_batch_keeps_memory_flat_and_leaves_no_vulkan_object() {
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let (device, messages) = common::validated_device();
    let mut scene = lecture_sphere(64, 64, Shading::Phong).expect("scene");
    let mut renderer = ModelRenderer::for_batch(&device, &scene, Target::Codes).expect("renderer");
    let slots = renderer.frames_in_flight();
    let mut frame = |renderer: &mut ModelRenderer, n: usize| {
        // A turntable: the camera circles the sphere.
        let angle = n as f64 * 0.01;
        scene.camera.eye = DVec3::new(3.0 * angle.sin(), 0.0, 3.0 * angle.cos());
        let slot = n % slots;
        renderer.update(slot, &scene).expect("update");
        renderer.submit(slot).expect("submit");
        let f = renderer.collect(slot).expect("collect");
        assert_eq!(f.width, 64);
    };
    // Warm-up: allocators, the JIT and the validation layer's tables settle.
    for n in 0..300 {
        frame(&mut renderer, n);
    }
    let before = resident_kib();
    for n in 300..3300 {
        frame(&mut renderer, n);
    }
    let after = resident_kib();
    // 3000 frames: a leak of even 1 KiB per frame would show as 3 MiB.
    println!("resident memory: {before} KiB after 300 frames, {after} KiB after 3300");
    assert!(
        after <= before + 2048,
        "resident memory grew from {before} KiB to {after} KiB over 3000 frames"
    );
    drop(renderer);
    drop(device);
    // vkDestroyDevice with a live child is a validation error: none left.
    common::assert_validation_clean(&messages);
}

/// Found by CI on Debian 13's Vulkan loader (1.4.309): devices created and
/// destroyed on two threads at once segfaulted inside the loader
/// (KhronosGroup/Vulkan-Loader#2018; see `DEVICE_LIFETIME` in
/// `src/vulkan/device.rs`). Four threads, each creating and destroying a
/// validated device 12 times, must all finish, with no validation message.
#[test]
fn devices_created_and_destroyed_on_four_threads_at_once() {
    let _alone = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let threads: Vec<_> = (0..4)
        .map(|_| {
            std::thread::spawn(|| {
                for _ in 0..12 {
                    let (device, messages) = common::validated_device();
                    drop(device);
                    common::assert_validation_clean(&messages);
                }
            })
        })
        .collect();
    for t in threads {
        t.join().expect("a thread creating devices panicked");
    }
}
