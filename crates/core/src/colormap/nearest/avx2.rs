//! [`Nearest::find_into`] with AVX2: a block's eight keys from two
//! 16-bit multiply-adds, the running minimum kept as a vector and reduced
//! once per colour; the same answers as the portable lookup.

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

use super::{Block, Grid, Nearest};

#[target_feature(enable = "avx2")]
pub(super) fn find_all(n: &Nearest, colours: &[[u8; 3]], out: &mut [u8]) {
    // The grid as a constant: fixed shifts.
    if n.grid == Grid::FINE {
        find_on::<{ Grid::FINE.bits }>(n, colours, out);
    } else {
        find_on::<{ Grid::COARSE.bits }>(n, colours, out);
    }
}

#[target_feature(enable = "avx2")]
fn find_on<const BITS: u32>(n: &Nearest, colours: &[[u8; 3]], out: &mut [u8]) {
    let grid = Grid { bits: BITS };
    let low = _mm256_set1_epi32(0xffff);
    for (o, &c) in out.iter_mut().zip(colours) {
        // SAFETY: `range` has a pair per cell of the grid, each a
        // non-empty range of `blocks` and `least` (which have the same
        // length): `Nearest::with_cells` and `build::prepare` make them so.
        let (blocks, least) = unsafe {
            let &(a, b) = n.range.get_unchecked(grid.cell_of(c));
            let (a, b) = (a as usize, b as usize);
            (n.blocks.get_unchecked(a..b), n.least.get_unchecked(a..b))
        };
        // (r, g) and (b, 0) in every 32-bit lane.
        let rg = _mm256_set1_epi32(i32::from(c[0]) | i32::from(c[1]) << 16);
        let b0 = _mm256_set1_epi32(i32::from(c[2]));
        let keys = |block: &Block| {
            // SAFETY: a block is 64 aligned bytes, two 32-byte vectors.
            let (vrg, vbk) = unsafe {
                let p = std::ptr::from_ref(block).cast::<__m256i>();
                (_mm256_load_si256(p), _mm256_load_si256(p.add(1)))
            };
            let d = _mm256_sub_epi16(vrg, rg);
            let s = _mm256_madd_epi16(d, d);
            let d = _mm256_and_si256(_mm256_sub_epi16(vbk, b0), low);
            let s = _mm256_add_epi32(s, _mm256_madd_epi16(d, d));
            _mm256_or_si256(_mm256_slli_epi32::<8>(s), _mm256_srli_epi32::<16>(vbk))
        };
        let least_of = |v: __m256i| {
            let m = _mm_min_epu32(_mm256_castsi256_si128(v), _mm256_extracti128_si256::<1>(v));
            let m = _mm_min_epu32(m, _mm_shuffle_epi32::<0b1110>(m));
            let m = _mm_min_epu32(m, _mm_shuffle_epi32::<0b01>(m));
            _mm_cvtsi128_si32(m) as u32
        };
        // A cell has at least one block. A later block is weighed while
        // some key so far is above its floor (the running minimum is kept
        // as a vector, reduced once).
        let mut keys8 = keys(&blocks[0]);
        for (block, &floor) in blocks[1..].iter().zip(&least[1..]) {
            let above = _mm256_cmpgt_epi32(_mm256_set1_epi32(floor as i32), keys8);
            if _mm256_movemask_epi8(above) != 0 {
                break;
            }
            keys8 = _mm256_min_epu32(keys8, keys(block));
        }
        let best = least_of(keys8);
        *o = (best & 255) as u8;
    }
}
