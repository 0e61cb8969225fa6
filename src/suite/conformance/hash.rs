//! The frame hash: one number for every bit of a render, so two runs (one
//! with `LP_NUM_THREADS=1`, say) can be compared without keeping the images.

use crate::vulkan::offscreen::{Frame, Pixels};

/// FNV-1a (64-bit) over the bytes of every attachment, as hex.
#[must_use]
pub fn frame_hash(frame: &Frame) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |byte: u8| {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    };
    for attachment in &frame.attachments {
        match attachment {
            Pixels::Unorm8(bytes) => bytes.iter().copied().for_each(&mut eat),
            Pixels::Float(values) => values
                .iter()
                .flat_map(|v| v.to_le_bytes())
                .for_each(&mut eat),
        }
    }
    format!("{hash:016x}")
}
