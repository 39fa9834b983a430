//! Filling a CLUT for an image: the thesis's two strategies (§2.1).
//!
//! - `fill`: entries are taken by colours as they come, in scan order;
//!   once all are taken, every later new colour maps to its nearest
//!   entry. A small open-addressing hash of the colours seen (the thesis
//!   hashed too) finds repeats without a search.
//! - `uniform`: a preloaded 6×7×6 cube (R, G, B levels), 252 entries, and
//!   four dark greys between the cube's first two grey steps. Green gets
//!   the seventh level because the eye resolves it best; 6·7·6 is the
//!   largest such cube under 256.
//!
//! Mapping the pixels is `map.rs`'s.

use crate::texture::pack;

/// Levels per channel of the uniform cube: R, G, B.
pub const UNIFORM_LEVELS: [u32; 3] = [6, 7, 6];

/// The uniform palette: the 6×7×6 cube in R-major order, then four greys.
#[must_use]
pub fn uniform_palette() -> [[u8; 3]; 256] {
    let mut clut = [[0u8; 3]; 256];
    let level = |k: u32, n: u32| ((k * 255 + (n - 1) / 2) / (n - 1)) as u8;
    let [nr, ng, nb] = UNIFORM_LEVELS;
    let mut i = 0;
    for r in 0..nr {
        for g in 0..ng {
            for b in 0..nb {
                clut[i] = [level(r, nr), level(g, ng), level(b, nb)];
                i += 1;
            }
        }
    }
    // Greys inside the cube's first grey step (0 .. 51): where a 6-level
    // cube is coarsest relative to the eye.
    for k in 1..=4u32 {
        let v = ((k * 51 + 2) / 5) as u8;
        clut[i] = [v; 3];
        i += 1;
    }
    clut
}

/// Slots of the colour hash: a power of two over twice 256.
const SLOTS: usize = 1024;

/// The slot of a colour's key (its packed word + 1, so that 0 is empty).
fn hash(key: u32) -> usize {
    (key.wrapping_mul(0x9e37_79b1) >> 22) as usize
}

/// The thesis's first strategy's palette (see the module doc): the
/// first `colors` (1–256) distinct colours of `rgb` in scan order, and
/// how many there are. Mapped to their nearest entries, an image of at
/// most that many colours comes back unchanged.
#[must_use]
pub fn fill_palette(rgb: &[[u8; 3]], colors: usize) -> ([[u8; 3]; 256], usize) {
    let colors = colors.clamp(1, 256);
    let mut clut = [[0u8; 3]; 256];
    // Slot: colour + 1 (0 empty).
    let mut slots = [0u32; SLOTS];
    let mut used = 0usize;
    for &c in rgb {
        if used == colors {
            break;
        }
        let key = pack(c) + 1;
        let mut h = hash(key);
        while slots[h] != 0 && slots[h] != key {
            h = (h + 1) % SLOTS;
        }
        if slots[h] == 0 {
            slots[h] = key;
            clut[used] = c;
            used += 1;
        }
    }
    (clut, used.max(1))
}
