//! Step 2: choose the physical device, explicitly.
//!
//! The default is lavapipe (Mesa's CPU driver, `driverID = MESA_LLVMPIPE`),
//! because the renderer's promise is "no GPU needed" and its verdicts were
//! derived for it. `--device NAME|INDEX` picks any other device; `phongvk
//! devices` lists them with the index to use. Where `--device` is not given,
//! [`DEVICE_VARIABLE`] (`PHONGVK_DEVICE`) picks it, the same way, for every
//! subcommand, both binaries and the whole test suite: one setting runs
//! everything on SwiftShader, another Mesa or a real GPU.

use std::fmt;
use std::time::Instant;

use ash::vk;

use super::instance::Instance;
use crate::error::{Error, Result, VkResultExt};
use crate::trace;

/// The environment variable that picks the device where `--device` is not
/// given: read as `--device` is ([`DeviceChoice::parse`]); unset or empty,
/// lavapipe.
pub const DEVICE_VARIABLE: &str = "PHONGVK_DEVICE";

/// Which device to use.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum DeviceChoice {
    /// lavapipe.
    #[default]
    Lavapipe,
    /// The device at this index of `vkEnumeratePhysicalDevices`.
    Index(usize),
    /// The first device whose name contains this text (case-insensitive).
    Name(String),
}

impl DeviceChoice {
    /// Parses `--device`: a number is an index, anything else a name.
    #[must_use]
    pub fn parse(text: &str) -> Self {
        match text.trim().parse::<usize>() {
            Ok(i) => DeviceChoice::Index(i),
            Err(_) if text.eq_ignore_ascii_case("lavapipe") => DeviceChoice::Lavapipe,
            Err(_) => DeviceChoice::Name(text.trim().to_string()),
        }
    }

    /// `--device` where it was given (`flag`), else [`DEVICE_VARIABLE`]
    /// where it is set and not empty, else lavapipe.
    #[must_use]
    pub fn given(flag: Option<&str>) -> Self {
        flag.map(str::to_owned)
            .or_else(Self::variable)
            .map_or_else(Self::default, |text| Self::parse(&text))
    }

    /// [`DEVICE_VARIABLE`]'s value, where it is set and not empty.
    #[must_use]
    pub fn variable() -> Option<String> {
        std::env::var(DEVICE_VARIABLE)
            .ok()
            .filter(|v| !v.trim().is_empty())
    }

    /// The `--device` arguments that choose this device again, for a child
    /// process of phongvk (none for the default, lavapipe, where no
    /// [`DEVICE_VARIABLE`] would pick another, so the child opens lavapipe's
    /// driver alone, as this process did).
    #[must_use]
    pub fn arguments(&self) -> Vec<std::ffi::OsString> {
        match self {
            DeviceChoice::Lavapipe if Self::variable().is_some() => {
                vec!["--device".into(), "lavapipe".into()]
            }
            DeviceChoice::Lavapipe => Vec::new(),
            DeviceChoice::Index(i) => vec!["--device".into(), i.to_string().into()],
            DeviceChoice::Name(name) => vec!["--device".into(), name.into()],
        }
    }
}

/// What the renderer needs to know about a physical device.
#[derive(Clone)]
pub struct PhysicalDevice {
    /// The handle (owned by the instance; never destroyed).
    pub handle: vk::PhysicalDevice,
    /// Its index in `vkEnumeratePhysicalDevices`.
    pub index: usize,
    /// `deviceName`.
    pub name: String,
    /// `deviceType`.
    pub device_type: vk::PhysicalDeviceType,
    /// `driverID`.
    pub driver_id: vk::DriverId,
    /// `driverName`, e.g. "llvmpipe".
    pub driver_name: String,
    /// `driverInfo`, e.g. "Mesa 22.3.6".
    pub driver_info: String,
    /// `driverVersion`, in the vendor's encoding.
    pub driver_version: u32,
    /// `apiVersion`.
    pub api_version: u32,
    /// `limits`.
    pub limits: vk::PhysicalDeviceLimits,
    /// The first queue family with `GRAPHICS`, if any.
    pub graphics_queue_family: Option<u32>,
    /// Whether `dynamicRendering` and `synchronization2` are supported.
    pub has_vulkan13_features: bool,
    /// Whether `geometryShader` is supported: only the witness taps
    /// (`gl_PrimitiveID` in a fragment shader) need it.
    pub has_geometry_shader: bool,
}

impl PhysicalDevice {
    /// Whether this is Mesa's lavapipe.
    #[must_use]
    pub fn is_lavapipe(&self) -> bool {
        self.driver_id == vk::DriverId::MESA_LLVMPIPE
    }

    /// Why this device cannot run phongvk, if it cannot.
    #[must_use]
    pub fn unsuitable_because(&self) -> Option<String> {
        if self.api_version < vk::API_VERSION_1_3 {
            return Some(format!(
                "it supports Vulkan {}.{}, phongvk needs 1.3",
                vk::api_version_major(self.api_version),
                vk::api_version_minor(self.api_version)
            ));
        }
        if self.graphics_queue_family.is_none() {
            return Some("it has no graphics queue".into());
        }
        if !self.has_vulkan13_features {
            return Some("it lacks dynamicRendering or synchronization2".into());
        }
        None
    }
}

impl fmt::Display for PhysicalDevice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "[{}] {} ({:?}, {:?}, {}, Vulkan {}.{}.{})",
            self.index,
            self.name,
            self.device_type,
            self.driver_id,
            self.driver_info,
            vk::api_version_major(self.api_version),
            vk::api_version_minor(self.api_version),
            vk::api_version_patch(self.api_version)
        )
    }
}

/// Every physical device the loader reports, described.
pub fn enumerate(instance: &Instance) -> Result<Vec<PhysicalDevice>> {
    let vk_instance = &instance.instance;
    // SAFETY: valid instance; the returned handles live as long as it does.
    let handles = {
        let _loader = super::instance::loader_state();
        trace::call("vkEnumeratePhysicalDevices", "", || unsafe {
            vk_instance.enumerate_physical_devices()
        })
        .vk("vkEnumeratePhysicalDevices")?
    };
    let mut devices = Vec::with_capacity(handles.len());
    for (index, handle) in handles.into_iter().enumerate() {
        let mut driver = vk::PhysicalDeviceDriverProperties::default();
        let mut properties = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
        let mut features13 = vk::PhysicalDeviceVulkan13Features::default();
        let mut features = vk::PhysicalDeviceFeatures2::default().push_next(&mut features13);
        // SAFETY: `handle` came from this instance; the chains borrow locals.
        trace::call(
            "vkGetPhysicalDeviceProperties2",
            format_args!("device {index}, with the driver's properties"),
            || unsafe { vk_instance.get_physical_device_properties2(handle, &mut properties) },
        );
        trace::call(
            "vkGetPhysicalDeviceFeatures2",
            format_args!("device {index}, with the Vulkan 1.3 features"),
            || unsafe { vk_instance.get_physical_device_features2(handle, &mut features) },
        );
        let has_geometry_shader = features.features.geometry_shader == vk::TRUE;
        let queue_families = trace::call(
            "vkGetPhysicalDeviceQueueFamilyProperties",
            format_args!("device {index}"),
            || unsafe { vk_instance.get_physical_device_queue_family_properties(handle) },
        );
        let p = properties.properties;
        devices.push(PhysicalDevice {
            handle,
            index,
            name: p
                .device_name_as_c_str()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            device_type: p.device_type,
            driver_id: driver.driver_id,
            driver_name: driver
                .driver_name_as_c_str()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            driver_version: p.driver_version,
            driver_info: driver
                .driver_info_as_c_str()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            api_version: p.api_version,
            limits: p.limits,
            graphics_queue_family: queue_families
                .iter()
                .position(|q| q.queue_flags.contains(vk::QueueFlags::GRAPHICS))
                .map(|i| i as u32),
            has_vulkan13_features: features13.dynamic_rendering == vk::TRUE
                && features13.synchronization2 == vk::TRUE,
            has_geometry_shader,
        });
    }
    Ok(devices)
}

/// Picks the device `choice` names, or says why none fits.
pub fn choose(instance: &Instance, choice: &DeviceChoice) -> Result<PhysicalDevice> {
    let started = Instant::now();
    let devices = enumerate(instance)?;
    let listing = || {
        if devices.is_empty() {
            "the loader reports no device".to_string()
        } else {
            let names: Vec<String> = devices.iter().map(ToString::to_string).collect();
            format!("devices: {}", names.join("; "))
        }
    };
    let chosen = match choice {
        DeviceChoice::Lavapipe => devices.iter().find(|d| d.is_lavapipe()).ok_or_else(|| {
            let filter = super::driver_filter::only_lavapipe().map_or(String::new(), |f| {
                format!(
                    " (phongvk opened only the drivers {f} selects; `--device lavapipe` opens every one)"
                )
            });
            Error::NoDevice(format!(
                "lavapipe (Mesa llvmpipe) is not among the {}{filter}",
                listing()
            ))
        })?,
        DeviceChoice::Index(i) => devices
            .get(*i)
            .ok_or_else(|| Error::NoDevice(format!("no device with index {i}; {}", listing())))?,
        DeviceChoice::Name(name) => {
            let wanted = name.to_lowercase();
            devices
                .iter()
                .find(|d| d.name.to_lowercase().contains(&wanted))
                .ok_or_else(|| {
                    Error::NoDevice(format!("no device named like {name:?}; {}", listing()))
                })?
        }
    };
    if let Some(reason) = chosen.unsuitable_because() {
        return Err(Error::Unsupported(format!("{chosen}: {reason}")));
    }
    trace::step(
        started,
        "choose the physical device",
        format_args!("{chosen} ({choice:?})"),
    );
    Ok(chosen.clone())
}
