//! A SPIR-V module without its debug instructions, to tell a mutant whose
//! code is the original's from one that differs (SPIR-V spec, "Physical
//! Layout": a header of five words, then instructions whose first word is
//! word count << 16 | opcode).

/// The debug and annotation-free opcodes dropped: OpSourceContinued (2),
/// OpSource (3), OpSourceExtension (4), OpName (5), OpMemberName (6),
/// OpString (7), OpLine (8), OpNoLine (317), OpModuleProcessed (330).
const DEBUG: [u32; 9] = [2, 3, 4, 5, 6, 7, 8, 317, 330];

/// The words of `module` (little-endian bytes) past the header, less the
/// debug instructions; empty for a module too short or malformed.
#[must_use]
pub fn without_debug(module: &[u8]) -> Vec<u32> {
    let words: Vec<u32> = module
        .chunks_exact(4)
        .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    let mut out = Vec::with_capacity(words.len());
    let mut i = 5;
    while i < words.len() {
        let count = (words[i] >> 16) as usize;
        let opcode = words[i] & 0xFFFF;
        if count == 0 || i + count > words.len() {
            return Vec::new();
        }
        if !DEBUG.contains(&opcode) {
            out.extend_from_slice(&words[i..i + count]);
        }
        i += count;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn debug_instructions_go_and_code_stays() {
        let header = [0x0723_0203u32, 0x0001_0600, 0, 10, 0];
        let line = [(4 << 16) | 8, 1, 2, 3];
        let nop = [1 << 16]; // OpNop, one word
        let words: Vec<u32> = header.iter().chain(&line).chain(&nop).copied().collect();
        let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
        assert_eq!(without_debug(&bytes), vec![1 << 16]);
    }
}
