//! `phongvk devices`: the Vulkan devices, with the index `--device` takes.

use phongvk::error::{Error, Result};
use phongvk::vulkan::instance::Instance;
use phongvk::vulkan::physical_device;

pub fn run() -> Result<()> {
    let instance = Instance::new(false)?;
    let devices = physical_device::enumerate(&instance)?;
    if devices.is_empty() {
        return Err(Error::NoDevice("the loader reports no device".into()));
    }
    for d in &devices {
        let default = if d.is_lavapipe() { "  (default)" } else { "" };
        let unsuitable = d
            .unsuitable_because()
            .map(|r| format!("  unusable: {r}"))
            .unwrap_or_default();
        println!("{d}{default}{unsuitable}");
    }
    Ok(())
}
