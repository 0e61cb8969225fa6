//! Validation switched on the way users switch it on, in this process: the
//! Vulkan SDK's `VK_INSTANCE_LAYERS=VK_LAYER_KHRONOS_validation` exported
//! beside phongvk's own request for the layer. The loader then warns of the
//! variable ("env var 'VK_INSTANCE_LAYERS' defined and adding layers", a
//! GENERAL "Loader Message" at WARNING): the user's own setting, which must
//! not fail a run, while a real validation error still must
//! ([`phongvk::vulkan::validation::fails_the_run`]). One test alone in its
//! binary, since it sets the variable for the whole process; the binaries'
//! own runs with it exported are in `tests/validation.rs`.

mod common;

const LAYER_VARIABLE: (&str, &str) = ("VK_INSTANCE_LAYERS", "VK_LAYER_KHRONOS_validation");

/// With `VK_INSTANCE_LAYERS` exported, creating the device records no
/// message, and a real mistake is still heard.
#[test]
fn a_real_error_still_fails_with_the_layer_exported() {
    // SAFETY: the only test of this binary, so no other thread reads the
    // environment while it is written.
    unsafe { std::env::set_var(LAYER_VARIABLE.0, LAYER_VARIABLE.1) };
    let (device, messages) = common::validated_device();
    assert!(
        messages.all().is_empty(),
        "the device's creation with {}={} recorded: {:?}",
        LAYER_VARIABLE.0,
        LAYER_VARIABLE.1,
        messages.all()
    );
    common::assert_a_size_0_buffer_is_reported(device, &messages, " with the layer exported");
}
