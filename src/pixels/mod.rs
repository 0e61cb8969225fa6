//! Pixels as the checks read them: [`codes`], Vulkan's UNORM rule and the
//! readers of a frame's pixels that every check shares, and [`failure`],
//! what a check reports of one pixel that failed.

pub mod codes;
pub mod failure;
