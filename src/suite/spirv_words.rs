//! A SPIR-V module's words and instructions (SPIR-V spec, "Physical
//! Layout": a header of five words, the first the magic number, then
//! instructions whose first word is word count << 16 | opcode), read once
//! here for both readers of a module: the precision decorations
//! ([`super::relaxed_precision`]) and a port's interface
//! ([`super::interface`]).

/// The first word of every SPIR-V module (little-endian here).
pub const MAGIC: u32 = 0x0723_0203;

/// The words of `spirv` (little-endian bytes); an error says why the bytes
/// are not a SPIR-V module.
pub fn words(spirv: &[u8]) -> Result<Vec<u32>, String> {
    if spirv.len() % 4 != 0 || spirv.len() < 20 {
        return Err("its length is not a whole number of words past the header".into());
    }
    let words: Vec<u32> = spirv
        .chunks_exact(4)
        .map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]]))
        .collect();
    if words[0] != MAGIC {
        return Err("wrong magic number (or big-endian)".into());
    }
    Ok(words)
}

/// The instructions after the header: (opcode, operands).
pub fn instructions(words: &[u32]) -> Result<Vec<(u32, &[u32])>, String> {
    let mut instructions = Vec::new();
    let mut at = 5;
    while at < words.len() {
        let count = (words[at] >> 16) as usize;
        let opcode = words[at] & 0xffff;
        if count == 0 || at + count > words.len() {
            return Err(format!("the instruction at word {at} runs past the end"));
        }
        instructions.push((opcode, &words[at + 1..at + count]));
        at += count;
    }
    Ok(instructions)
}
