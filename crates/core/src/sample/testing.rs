//! Random inputs for the unit tests of the filters.

use crate::texture::Texture;

/// xorshift64 for the unit tests' random inputs.
#[cfg(test)]
pub(crate) fn xorshift(state: &mut u64) -> u64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    *state
}

/// A `w` × `h` texture of [`xorshift`] bytes, row after row, for the unit
/// tests.
#[cfg(test)]
pub(crate) fn random_texture(w: u32, h: u32, state: &mut u64) -> Texture {
    let texels: Vec<[u8; 3]> = (0..w * h)
        .map(|_| [0; 3].map(|_: u8| xorshift(state) as u8))
        .collect();
    Texture::from_top_rows(w, h, &texels).expect("a texture of w × h texels")
}

/// A number in [0, 1] from [`xorshift`] (rounding to f32 can give 1), for
/// the unit tests.
#[cfg(test)]
pub(crate) fn unit_f32(state: &mut u64) -> f32 {
    (xorshift(state) >> 11) as f32 / (1u64 << 53) as f32
}
