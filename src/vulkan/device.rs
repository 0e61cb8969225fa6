//! Step 3: the logical device and its one graphics queue, with the Vulkan 1.3
//! features the renderer uses checked first and then enabled.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;

use super::instance::{loader_state, Instance};
use super::physical_device::{self, DeviceChoice, PhysicalDevice};
use crate::error::{Error, Result, VkResultExt};
use crate::trace;

/// The logical device. Every object created from it holds an `Arc<Device>`,
/// so the device is destroyed only after all of them.
pub struct Device {
    /// The physical device it was created on.
    pub physical: PhysicalDevice,
    /// The device.
    pub device: ash::Device,
    /// Queue 0 of [`PhysicalDevice::graphics_queue_family`].
    pub queue: vk::Queue,
    /// That queue's family.
    pub queue_family: u32,
    /// The memory types and heaps, for [`super::memory`].
    pub memory_properties: vk::PhysicalDeviceMemoryProperties,
    /// Whether `geometryShader` was enabled. Nothing phongvk runs needs it:
    /// only the witness that the taps' flat primitive number equals
    /// `gl_PrimitiveID` (`tests/taps_stream.rs`) asks for it.
    pub geometry_shader: bool,
    /// Kept last: the instance must outlive the device.
    pub instance: Arc<Instance>,
}

impl Device {
    /// Creates the instance (with `validate`), picks the device `choice`
    /// names and creates the logical device. Renders, checks and the suite
    /// need no optional feature: only `dynamicRendering` and
    /// `synchronization2` (core 1.3) are enabled, so they run on every
    /// Vulkan 1.3 device.
    pub fn new(choice: &DeviceChoice, validate: bool) -> Result<Arc<Self>> {
        let instance = Instance::new(validate)?;
        let physical = physical_device::choose(&instance, choice)?;
        Self::with_features(instance, physical, false)
    }

    /// `vkCreateDevice` with one graphics queue, `dynamicRendering` (no
    /// render pass or framebuffer objects) and `synchronization2` (barriers
    /// that name stage and access together), and `geometryShader` when
    /// `geometry_shader` (the caller checked the device has it).
    pub fn with_features(
        instance: Arc<Instance>,
        physical: PhysicalDevice,
        geometry_shader: bool,
    ) -> Result<Arc<Self>> {
        let queue_family = physical
            .graphics_queue_family
            .ok_or_else(|| Error::Unsupported(format!("{physical}: no graphics queue")))?;
        if !physical.has_vulkan13_features {
            return Err(Error::Unsupported(format!(
                "{physical}: dynamicRendering or synchronization2 is missing"
            )));
        }
        let priorities = [1.0];
        let queue_info = vk::DeviceQueueCreateInfo::default()
            .queue_family_index(queue_family)
            .queue_priorities(&priorities);
        let mut features13 = vk::PhysicalDeviceVulkan13Features::default()
            .dynamic_rendering(true)
            .synchronization2(true);
        // Only the witness taps need it (gl_PrimitiveID in a fragment
        // shader); checked where it is used.
        let features = vk::PhysicalDeviceFeatures::default().geometry_shader(geometry_shader);
        let create_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(std::slice::from_ref(&queue_info))
            .enabled_features(&features)
            .push_next(&mut features13);
        // The loader records the device in its global list, unlocked
        // ([`loader_state`]); ash loads the device's functions inside
        // `create_device`, each a `vkGetDeviceProcAddr`, so the lock covers
        // those too.
        let loader = loader_state();
        let started = Instant::now();
        // SAFETY: the physical device belongs to `instance`; the create info borrows locals.
        let device = unsafe {
            instance
                .instance
                .create_device(physical.handle, &create_info, None)
        }
        .vk("vkCreateDevice")?;
        drop(loader);
        trace::step(
            started,
            "vkCreateDevice",
            format_args!(
                "{}, queue family {queue_family}, dynamicRendering + synchronization2{}",
                physical.name,
                if geometry_shader {
                    " + geometryShader (the witness taps' gl_PrimitiveID)"
                } else {
                    ""
                }
            ),
        );
        // SAFETY: family and index 0 were requested above.
        let queue = trace::call(
            "vkGetDeviceQueue",
            format_args!("family {queue_family}, index 0"),
            || unsafe { device.get_device_queue(queue_family, 0) },
        );
        let memory_properties = trace::call(
            "vkGetPhysicalDeviceMemoryProperties",
            "the memory types vulkan::memory chooses from",
            || unsafe {
                instance
                    .instance
                    .get_physical_device_memory_properties(physical.handle)
            },
        );
        Ok(Arc::new(Device {
            physical,
            device,
            queue,
            queue_family,
            memory_properties,
            geometry_shader,
            instance,
        }))
    }

    /// The size of the largest memory heap: nothing bigger can be allocated,
    /// so sizes beyond it are refused before any allocation.
    #[must_use]
    pub fn largest_heap(&self) -> vk::DeviceSize {
        let p = &self.memory_properties;
        p.memory_heaps[..p.memory_heap_count as usize]
            .iter()
            .map(|h| h.size)
            .max()
            .unwrap_or(0)
    }

    /// Checks that `format` can be used with `features` in optimal tiling.
    pub fn require_format(
        &self,
        format: vk::Format,
        features: vk::FormatFeatureFlags,
    ) -> Result<()> {
        // SAFETY: plain query on a valid physical device.
        let props = trace::call(
            "vkGetPhysicalDeviceFormatProperties",
            format_args!("{format:?}, needs {features:?}"),
            || unsafe {
                self.instance
                    .instance
                    .get_physical_device_format_properties(self.physical.handle, format)
            },
        );
        if props.optimal_tiling_features.contains(features) {
            Ok(())
        } else {
            Err(Error::Unsupported(format!(
                "{}: format {format:?} lacks {features:?} in optimal tiling",
                self.physical.name
            )))
        }
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: all child objects hold an `Arc<Device>` and are gone; waiting
        // idle first makes sure no submitted work still uses them.
        let _ = trace::call("vkDeviceWaitIdle", "", || unsafe {
            self.device.device_wait_idle()
        });
        let _loader = loader_state();
        trace::call("vkDestroyDevice", "", || unsafe {
            self.device.destroy_device(None)
        });
    }
}
