//! The debug messenger: collects every validation warning and error, so a
//! test can fail on any of them and print them in full.

use std::ffi::c_void;
use std::sync::Mutex;

use ash::vk;

/// Messages received from the validation layer (and the loader).
#[derive(Debug, Default)]
pub struct Messages {
    list: Mutex<Vec<String>>,
}

impl Messages {
    /// A copy of every message so far.
    #[must_use]
    pub fn all(&self) -> Vec<String> {
        self.list.lock().map(|l| l.clone()).unwrap_or_default()
    }

    fn push(&self, message: String) {
        if let Ok(mut list) = self.list.lock() {
            list.push(message);
        }
    }
}

/// Whether a message fails the run. Every message of the validation layer
/// does (VALIDATION and PERFORMANCE types, warnings and errors alike). The
/// loader's own notices are GENERAL messages named "Loader Message": they
/// fail a run only at ERROR severity (a layer or driver that cannot be
/// loaded), since at WARNING they report the user's own setting — exporting
/// `VK_INSTANCE_LAYERS=VK_LAYER_KHRONOS_validation`, the Vulkan SDK's usual
/// way to switch validation on, makes the loader warn "env var
/// 'VK_INSTANCE_LAYERS' defined and adding layers" on every run. Any other
/// GENERAL message (a layer's own) counts as today.
#[must_use]
pub fn fails_the_run(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    id: &str,
) -> bool {
    let loader_notice =
        id == "Loader Message" && kind == vk::DebugUtilsMessageTypeFlagsEXT::GENERAL;
    !loader_notice || severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR)
}

/// The create info for a messenger that records warnings and errors of every
/// type (general, validation, performance) into `messages`.
///
/// Info and verbose messages are left out: they report normal operation.
pub fn messenger_create_info(messages: &Messages) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(
            vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
        )
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(on_message))
        .user_data((messages as *const Messages).cast_mut().cast::<c_void>())
}

unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    kind: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut c_void,
) -> vk::Bool32 {
    // SAFETY: the layer passes valid callback data for the duration of the
    // call, and `user_data` is the `Messages` the instance keeps alive.
    let (data, messages) = unsafe { (&*data, &*user_data.cast::<Messages>()) };
    let id = unsafe { data.message_id_name_as_c_str() }
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let text = unsafe { data.message_as_c_str() }
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    // The loader says so of each driver it skips; with the filter phongvk
    // set itself (`instance::open_only_lavapipe`) that is the intent.
    if id == "Loader Message"
        && text.contains("not selected by env var 'VK_LOADER_DRIVERS_SELECT'")
        && super::driver_filter::only_lavapipe().is_some()
    {
        return vk::FALSE;
    }
    if !fails_the_run(severity, kind, &id) {
        return vk::FALSE;
    }
    let line = format!("{severity:?} {kind:?} [{id}] {text}");
    eprintln!("[validation] {line}");
    messages.push(line);
    vk::FALSE
}
