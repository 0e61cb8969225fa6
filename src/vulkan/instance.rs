//! Step 1: load the Vulkan loader and create the instance, with the Khronos
//! validation layer and a debug messenger when asked for.

use std::ffi::{c_char, CStr};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::time::Instant;

use ash::vk;

use super::validation::{self, Messages};
use crate::error::{Error, Result, VkResultExt};
use crate::trace;

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// The Vulkan loader's process-wide state (its lists of instances, drivers
/// and devices), which the loader does not guard although the spec lets an
/// application create and destroy instances and devices on several threads
/// at once: `loader_add_logical_device` and `loader_remove_logical_device`
/// in `loader/loader.c` change a list another thread's `vkGetDeviceProcAddr`
/// walks (KhronosGroup/Vulkan-Loader#2018), and `vkEnumeratePhysicalDevices`
/// unloads drivers it found no device on. CI found it on Debian 13's loader
/// 1.4.309: a segfault at one instruction of `libvulkan.so.1.4.309`, in the
/// stress tests and in `conformance --jobs 2`, whose threads each make their
/// own instance and device; `tests/under_load.rs` reproduces it (four threads
/// creating and destroying validated devices crashed 3 runs of 3 with only
/// device creation locked). Every call that changes that state — instance
/// creation and destruction with its messenger, enumeration, device
/// creation and destruction — holds this lock; the work between them does not.
static LOADER_STATE: Mutex<()> = Mutex::new(());

/// Holds [`LOADER_STATE`] until dropped; a panic while it was held does not
/// poison it (the loader's state is no worse for a panic of ours).
pub(crate) fn loader_state() -> MutexGuard<'static, ()> {
    LOADER_STATE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The loader, the instance and (with validation) the debug messenger.
pub struct Instance {
    /// The loaded `libvulkan.so.1`.
    pub entry: ash::Entry,
    /// The instance.
    pub instance: ash::Instance,
    messenger: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    /// Every validation message, shared with the messenger callback. It must
    /// outlive `vkDestroyInstance`, whose messages it also receives.
    messages: Arc<Messages>,
}

impl Instance {
    /// `vkCreateInstance` for Vulkan 1.3, headless (no surface extensions).
    ///
    /// With `validate`, enables `VK_LAYER_KHRONOS_validation` with
    /// synchronization validation and chains a debug messenger into the
    /// create info, so instance creation and destruction are checked too.
    pub fn new(validate: bool) -> Result<Arc<Self>> {
        let started = Instant::now();
        // SAFETY: loading a shared library runs its initialisers; the Vulkan
        // loader is designed to be loaded this way.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| Error::NoLoader(e.to_string()))?;
        trace::step(started, "load libvulkan.so.1", "ash::Entry::load");
        let _loader = loader_state();

        // SAFETY: plain queries with no handles.
        let version = trace::call("vkEnumerateInstanceVersion", "", || unsafe {
            entry.try_enumerate_instance_version()
        })
        .vk("vkEnumerateInstanceVersion")?
        .unwrap_or(vk::API_VERSION_1_0);
        if version < vk::API_VERSION_1_3 {
            return Err(Error::NoLoader(format!(
                "the loader supports Vulkan {}.{}, phongvk needs 1.3",
                vk::api_version_major(version),
                vk::api_version_minor(version)
            )));
        }
        let available = trace::call(
            "vkEnumerateInstanceExtensionProperties",
            "the loader's and the drivers'",
            || unsafe { entry.enumerate_instance_extension_properties(None) },
        )
        .vk("vkEnumerateInstanceExtensionProperties")?;
        let has_extension = |name: &CStr| {
            available
                .iter()
                .any(|e| e.extension_name_as_c_str() == Ok(name))
        };

        let mut layers: Vec<*const c_char> = Vec::new();
        let mut extensions: Vec<*const c_char> = Vec::new();
        let mut flags = vk::InstanceCreateFlags::empty();
        // Only non-conformant drivers (MoltenVK) need portability enumeration,
        // and a loader without the extension fails if it is requested.
        if has_extension(ash::khr::portability_enumeration::NAME) {
            extensions.push(ash::khr::portability_enumeration::NAME.as_ptr());
            flags |= vk::InstanceCreateFlags::ENUMERATE_PORTABILITY_KHR;
        }
        let messages = Arc::new(Messages::default());
        let mut sync_validation = false;
        if validate {
            let installed = trace::call("vkEnumerateInstanceLayerProperties", "", || unsafe {
                entry.enumerate_instance_layer_properties()
            })
            .vk("vkEnumerateInstanceLayerProperties")?;
            if !installed
                .iter()
                .any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER))
            {
                return Err(Error::NoValidationLayer);
            }
            layers.push(VALIDATION_LAYER.as_ptr());
            extensions.push(ash::ext::debug_utils::NAME.as_ptr());
            let layer_extensions = trace::call(
                "vkEnumerateInstanceExtensionProperties",
                "VK_LAYER_KHRONOS_validation's",
                || unsafe { entry.enumerate_instance_extension_properties(Some(VALIDATION_LAYER)) },
            )
            .vk("vkEnumerateInstanceExtensionProperties")?;
            sync_validation = layer_extensions
                .iter()
                .any(|e| e.extension_name_as_c_str() == Ok(ash::ext::validation_features::NAME));
            if sync_validation {
                extensions.push(ash::ext::validation_features::NAME.as_ptr());
            }
        }

        let app_info = vk::ApplicationInfo::default()
            .application_name(c"phongvk")
            .application_version(vk::make_api_version(0, 0, 1, 0))
            .engine_name(c"phongvk")
            .api_version(vk::API_VERSION_1_3);
        let enabled_features = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut validation_features =
            vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled_features);
        let mut messenger_info = validation::messenger_create_info(&messages);
        let mut create_info = vk::InstanceCreateInfo::default()
            .application_info(&app_info)
            .enabled_layer_names(&layers)
            .enabled_extension_names(&extensions)
            .flags(flags);
        if validate {
            create_info = create_info.push_next(&mut messenger_info);
            if sync_validation {
                create_info = create_info.push_next(&mut validation_features);
            }
        }
        let started = Instant::now();
        // SAFETY: every pointer in `create_info` borrows a local that outlives the call.
        let instance = match unsafe { entry.create_instance(&create_info, None) } {
            Ok(instance) => instance,
            // The loader's answer when it finds no driver (ICD) at all.
            Err(vk::Result::ERROR_INCOMPATIBLE_DRIVER) => return Err(Error::NoDevice(
                "the Vulkan loader found no driver (vkCreateInstance: ERROR_INCOMPATIBLE_DRIVER)"
                    .into(),
            )),
            Err(result) => {
                return Err(Error::Vulkan {
                    call: "vkCreateInstance",
                    result,
                })
            }
        };
        trace::step(
            started,
            "vkCreateInstance",
            format_args!(
                "API 1.3 (loader {}.{}.{}), drivers: {}, validation {}, sync validation {}, portability enumeration {}",
                vk::api_version_major(version),
                vk::api_version_minor(version),
                vk::api_version_patch(version),
                super::driver_filter::only_lavapipe().map_or("every one the loader finds".to_owned(), |f| format!("lavapipe's only ({f})")),
                if validate { "on" } else { "off" },
                if sync_validation { "on" } else { "off" },
                if flags.is_empty() { "not listed" } else { "on" },
            ),
        );

        let messenger = if validate {
            let started = Instant::now();
            let debug_utils = ash::ext::debug_utils::Instance::new(&entry, &instance);
            let info = validation::messenger_create_info(&messages);
            // SAFETY: `info.user_data` points into `messages`, which this
            // struct keeps alive until after the messenger and instance are gone.
            match unsafe { debug_utils.create_debug_utils_messenger(&info, None) } {
                Ok(m) => {
                    trace::step(
                        started,
                        "vkCreateDebugUtilsMessengerEXT",
                        "warnings and errors collected",
                    );
                    Some((debug_utils, m))
                }
                Err(result) => {
                    trace::call("vkDestroyInstance", "the messenger failed", || unsafe {
                        instance.destroy_instance(None)
                    });
                    return Err(Error::Vulkan {
                        call: "vkCreateDebugUtilsMessengerEXT",
                        result,
                    });
                }
            }
        } else {
            None
        };
        Ok(Arc::new(Instance {
            entry,
            instance,
            messenger,
            messages,
        }))
    }

    /// The validation messages collected so far (also after this instance is
    /// dropped, through the returned handle).
    #[must_use]
    pub fn messages(&self) -> Arc<Messages> {
        Arc::clone(&self.messages)
    }

    /// Whether the validation layer is on.
    #[must_use]
    pub fn validating(&self) -> bool {
        self.messenger.is_some()
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        let _loader = loader_state();
        // SAFETY: every child object holds an `Arc<Instance>`, so none is left.
        if let Some((debug_utils, messenger)) = self.messenger.take() {
            trace::call("vkDestroyDebugUtilsMessengerEXT", "", || unsafe {
                debug_utils.destroy_debug_utils_messenger(messenger, None)
            });
        }
        trace::call("vkDestroyInstance", "", || unsafe {
            self.instance.destroy_instance(None)
        });
    }
}
