//! [`Nearest::find_into`] with AVX2: a block's eight keys from two
//! 16-bit multiply-adds, the running minimum kept as a vector, and two
//! colours' minima reduced together; the same answers as the portable
//! lookup.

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
    let len = out.len().min(colours.len());
    let (colours, out) = (&colours[..len], &mut out[..len]);
    // Two colours at a time: their keys reduced together.
    let mut pairs = out.chunks_exact_mut(2);
    for (o, c) in (&mut pairs).zip(colours.chunks_exact(2)) {
        let (ka, kb) = (least_keys(n, grid, c[0]), least_keys(n, grid, c[1]));
        let m = _mm256_min_epu32(
            _mm256_permute2x128_si256::<0x20>(ka, kb),
            _mm256_permute2x128_si256::<0x31>(ka, kb),
        );
        let m = _mm256_min_epu32(m, _mm256_shuffle_epi32::<0b1110>(m));
        let m = _mm256_min_epu32(m, _mm256_shuffle_epi32::<0b01>(m));
        o[0] = _mm256_cvtsi256_si32(m) as u8;
        o[1] = _mm256_extract_epi32::<4>(m) as u8;
    }
    if let ([o], Some(&c)) = (pairs.into_remainder(), colours.last()) {
        let k = least_keys(n, grid, c);
        let m = _mm_min_epu32(_mm256_castsi256_si128(k), _mm256_extracti128_si256::<1>(k));
        let m = _mm_min_epu32(m, _mm_shuffle_epi32::<0b1110>(m));
        let m = _mm_min_epu32(m, _mm_shuffle_epi32::<0b01>(m));
        *o = _mm_cvtsi128_si32(m) as u8;
    }
}

/// Eight keys of `c` (squared distance · 256 + index) whose least is
/// that of its nearest entry.
#[target_feature(enable = "avx2")]
#[inline]
fn least_keys(n: &Nearest, grid: Grid, c: [u8; 3]) -> __m256i {
    // SAFETY: `range` has a pair per cell of the grid, each a non-empty
    // range of `blocks` and `least` (which have the same length):
    // `Nearest::with_cells` and `build::prepare` make them so.
    let (blocks, least) = unsafe {
        let &(a, b) = n.range.get_unchecked(grid.cell_of(c));
        let (a, b) = (a as usize, b as usize);
        (n.blocks.get_unchecked(a..b), n.least.get_unchecked(a..b))
    };
    // (r, g) and (b, 0) in every 32-bit lane.
    let rg = _mm256_set1_epi32(i32::from(c[0]) | i32::from(c[1]) << 16);
    let b0 = _mm256_set1_epi32(i32::from(c[2]));
    let low = _mm256_set1_epi32(0xffff);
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
    // A cell has at least one block. A later block is weighed while some
    // key so far is above its least key.
    let mut keys8 = keys(&blocks[0]);
    for (block, &floor) in blocks[1..].iter().zip(&least[1..]) {
        let above = _mm256_cmpgt_epi32(_mm256_set1_epi32(floor as i32), keys8);
        if _mm256_movemask_epi8(above) != 0 {
            break;
        }
        keys8 = _mm256_min_epu32(keys8, keys(block));
    }
    keys8
}
