//! Which drivers the loader opens: for a run on the default device,
//! lavapipe's alone (`vkCreateInstance` otherwise loads every installed
//! driver to enumerate them); for `phongvk devices`, `--device` and a user's
//! own choice of drivers, every one the loader finds.

use std::sync::atomic::{AtomicBool, Ordering};

/// The loader's driver filter (Vulkan-Loader's `VK_LOADER_DRIVERS_SELECT`,
/// loader 1.3.234 and later): a glob over the names of the driver manifests
/// in `icd.d`. Mesa names lavapipe's `lvp_icd.<arch>.json`.
const DRIVER_FILTER: (&str, &str) = ("VK_LOADER_DRIVERS_SELECT", "*lvp*");

/// The variables with which a user chooses the loader's drivers; where any
/// is set, the user's choice stands.
const USER_DRIVER_VARIABLES: [&str; 5] = [
    "VK_LOADER_DRIVERS_SELECT",
    "VK_LOADER_DRIVERS_DISABLE",
    "VK_DRIVER_FILES",
    "VK_ICD_FILENAMES",
    "VK_ADD_DRIVER_FILES",
];

/// Whether [`open_only_lavapipe`] set the filter.
static ONLY_LAVAPIPE: AtomicBool = AtomicBool::new(false);

/// Has the loader open lavapipe's driver only, for a run that uses the
/// default device. `vkCreateInstance` otherwise loads every installed driver
/// (Debian's loader opens intel, intel_hasvk, radeon and lavapipe) to
/// enumerate them, which cost the one-image render about 8 ms and 6 MiB of
/// its 0.14 s and 110 MiB. Nothing is hidden: `phongvk devices` and
/// `--device` (even `--device lavapipe`) never call this, and a user's own
/// `VK_LOADER_DRIVERS_SELECT`, `VK_DRIVER_FILES` or the like is left alone.
/// Returns whether the filter was set.
///
/// # Safety
///
/// It sets an environment variable, so no other thread may exist that reads
/// or writes the environment (C's `getenv` is not synchronised with it):
/// call it first thing in `main`.
pub unsafe fn open_only_lavapipe() -> bool {
    if USER_DRIVER_VARIABLES
        .iter()
        .any(|v| std::env::var_os(v).is_some())
    {
        return false;
    }
    std::env::set_var(DRIVER_FILTER.0, DRIVER_FILTER.1);
    ONLY_LAVAPIPE.store(true, Ordering::Relaxed);
    true
}

/// The variable and value [`open_only_lavapipe`] set, if it did: child
/// processes are run without it (`phongvk bench --process`).
#[must_use]
pub fn filter_set() -> Option<(&'static str, &'static str)> {
    ONLY_LAVAPIPE
        .load(Ordering::Relaxed)
        .then_some(DRIVER_FILTER)
}

/// The driver filter, if [`open_only_lavapipe`] set it: the loader's
/// warnings that it skipped the other drivers are phongvk's own choice, not
/// faults, and a missing lavapipe is explained with it.
#[must_use]
pub fn only_lavapipe() -> Option<String> {
    filter_set().map(|(variable, value)| format!("{variable}={value}"))
}
