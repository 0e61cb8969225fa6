//! Which device ran the catalog, and the limits the verdicts read from it,
//! so that two runs on two drivers can be compared from their reports alone.

use ash::vk;
use serde::Serialize;

use crate::model::implementation::Arithmetic;
use crate::reference::raster::STANDARD_4X;
use crate::vulkan::physical_device::PhysicalDevice;

/// The device of a run, as every report records it.
#[derive(Clone, Debug, Default, Serialize)]
pub struct DeviceReport {
    /// `deviceName`, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    pub device: String,
    /// `driverName`, e.g. "llvmpipe".
    pub driver_name: String,
    /// `driverInfo`, e.g. "Mesa 22.3.6".
    pub driver_info: String,
    /// `driverID`, e.g. "MESA_LLVMPIPE".
    pub driver_id: String,
    /// `driverVersion`, raw (its encoding is the vendor's).
    pub driver_version: u32,
    /// `apiVersion`, e.g. "1.3.230".
    pub vulkan: String,
    /// `subPixelPrecisionBits`: the raster verdict's snapping grid.
    pub sub_pixel_precision_bits: u32,
    /// `subTexelPrecisionBits`: the texture twin's weight error.
    pub sub_texel_precision_bits: u32,
    /// `mipmapPrecisionBits`: the level of detail's accuracy and the blend
    /// weight's quantization ([`crate::reference::lod`]).
    pub mipmap_precision_bits: u32,
    /// `standardSampleLocations`: whether the 4× positions below are the
    /// device's.
    pub standard_sample_locations: bool,
    /// The 4× sample positions the raster verdict used, in the pixel.
    pub sample_positions_4x: Vec<[f64; 2]>,
    /// The model of the implementation's arithmetic the verdicts judged it
    /// by, or the fallback ([`Arithmetic`]), in words.
    pub arithmetic: String,
}

impl DeviceReport {
    /// The report of `d`.
    #[must_use]
    pub fn of(d: &PhysicalDevice) -> Self {
        let v = d.api_version;
        DeviceReport {
            device: d.name.clone(),
            driver_name: d.driver_name.clone(),
            driver_info: d.driver_info.clone(),
            driver_id: format!("{:?}", d.driver_id),
            driver_version: d.driver_version,
            vulkan: format!(
                "{}.{}.{}",
                vk::api_version_major(v),
                vk::api_version_minor(v),
                vk::api_version_patch(v)
            ),
            sub_pixel_precision_bits: d.limits.sub_pixel_precision_bits,
            sub_texel_precision_bits: d.limits.sub_texel_precision_bits,
            mipmap_precision_bits: d.limits.mipmap_precision_bits,
            standard_sample_locations: d.limits.standard_sample_locations == vk::TRUE,
            sample_positions_4x: STANDARD_4X.iter().map(|p| [p.x, p.y]).collect(),
            arithmetic: Arithmetic::of(d).describe(),
        }
    }

    /// The report's (name, value) pairs, in order: the summary's lines and
    /// JUnit's `<property>` elements.
    #[must_use]
    pub fn properties(&self) -> Vec<(&'static str, String)> {
        let positions: Vec<String> = self
            .sample_positions_4x
            .iter()
            .map(|p| format!("({}, {})", p[0], p[1]))
            .collect();
        vec![
            ("device", self.device.clone()),
            ("driverName", self.driver_name.clone()),
            ("driverInfo", self.driver_info.clone()),
            ("driverID", self.driver_id.clone()),
            ("driverVersion", self.driver_version.to_string()),
            ("apiVersion", self.vulkan.clone()),
            (
                "subPixelPrecisionBits",
                self.sub_pixel_precision_bits.to_string(),
            ),
            (
                "subTexelPrecisionBits",
                self.sub_texel_precision_bits.to_string(),
            ),
            (
                "mipmapPrecisionBits",
                self.mipmap_precision_bits.to_string(),
            ),
            (
                "standardSampleLocations",
                self.standard_sample_locations.to_string(),
            ),
            ("samplePositions4x", positions.join(" ")),
            ("arithmetic", self.arithmetic.clone()),
        ]
    }
}
