//! Filling a CLUT for an image: the thesis's two strategies (§2.1).
//!
//! - `fill`: entries are taken by colours as they come, in scan order;
//!   once all 256 are taken, every later new colour maps to its nearest
//!   entry. A small open-addressing hash of the colours seen (the thesis
//!   hashed too) finds repeats without a search.
//! - `uniform`: a preloaded 6×7×6 cube (R, G, B levels), 252 entries, the
//!   last four greys at 1/5 … 4/5 between the cube's grey steps. Green
//!   gets the seventh level because the eye resolves it best; 6·7·6 is
//!   the largest such cube under 256. Each pixel maps to its nearest entry.

use super::{Indexed8, Nearest};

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

/// `rgb` (rows from the top) through the uniform palette.
///
/// # Panics
/// If `rgb` is not `width × height` pixels.
#[must_use]
pub fn uniform(width: u32, height: u32, rgb: &[[u8; 3]]) -> Indexed8 {
    let clut = uniform_palette();
    let nearest = Nearest::new(&clut, 256);
    let index = rgb.iter().map(|&c| nearest.find(c)).collect();
    Indexed8::new(width, height, clut, index).expect("one index per pixel")
}

/// Slots of the colour hash: a power of two over twice 256.
const SLOTS: usize = 1024;

fn hash(c: [u8; 3]) -> usize {
    let key = u32::from(c[0]) << 16 | u32::from(c[1]) << 8 | u32::from(c[2]);
    (key.wrapping_mul(0x9e37_79b1) >> 22) as usize
}

/// `rgb` (rows from the top) by the thesis's first strategy (see the
/// module doc). An image of at most 256 colours maps losslessly.
///
/// # Panics
/// If `rgb` is not `width × height` pixels.
#[must_use]
pub fn fill(width: u32, height: u32, rgb: &[[u8; 3]]) -> Indexed8 {
    assert_eq!(rgb.len() as u64, u64::from(width) * u64::from(height));
    let mut clut = [[0u8; 3]; 256];
    // Slot: colour + 1 (0 empty), and its entry.
    let mut slots = [(0u32, 0u8); SLOTS];
    let mut used = 0usize;
    let mut index = Vec::with_capacity(rgb.len());
    let mut nearest: Option<Nearest> = None;
    for &c in rgb {
        let key = (u32::from(c[0]) << 16 | u32::from(c[1]) << 8 | u32::from(c[2])) + 1;
        let mut h = hash(c);
        let found = loop {
            match slots[h] {
                (0, _) => break None,
                (k, e) if k == key => break Some(e),
                _ => h = (h + 1) % SLOTS,
            }
        };
        let i = match found {
            Some(e) => e,
            None if used < 256 => {
                clut[used] = c;
                slots[h] = (key, used as u8);
                used += 1;
                used as u8 - 1
            }
            None => nearest
                .get_or_insert_with(|| Nearest::new(&clut, 256))
                .find(c),
        };
        index.push(i);
    }
    Indexed8::new(width, height, clut, index).expect("one index per pixel")
}
