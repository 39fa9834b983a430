//! The summed-area table's narrow path: boxes of at most [`NARROW_SPAN`]
//! texels read from a second table laid out for random access.
//!
//! Entry (i, k) holds two packed sums, P(i, k) and P(i, k + 1), where
//! P(i, k) = Σ R + G·2²¹ + B·2⁴² over texels [0, i) × [0, k), wrapping in
//! u64. The packing is linear modulo 2⁶⁴, so the four-corner difference of
//! a box is R + G·2²¹ + B·2⁴² of the box itself: exact, with no carry
//! between the fields, while each channel's box sum is under 2²¹ — boxes
//! of at most 8224 texels of an 8-bit texture. One 32-byte load at column
//! i then holds the 2×2 entries around a fractional corner (columns i,
//! i + 1, rows k, k + 1): four loads a box where the wide table needs
//! sixteen from four rows, about half the cache lines.
//!
//! The weighing is that of `sat_fast.rs` (Σ wx·wy·D over the nine exact
//! box sums D), in f32, in a fixed order: lane l of two eight-lane
//! products summed, then the lanes pairwise — the AVX2 code and the
//! lane-by-lane definition here give the same bits.

use super::sat_fast::Plan;
use crate::texture::Texture;

/// Most texels a box's enclosing whole-texel box may hold for the narrow
/// path: 255 · 8224 < 2²¹.
pub(super) const NARROW_SPAN: u64 = 8224;

/// The corners of a plan's 4×4 entries as indices 4r + c (rows k0, k1 by
/// columns i0, i1): the entries the pair table is read at.
pub(super) const CORNERS: [usize; 4] = [0, 2, 8, 10];

/// Low 21 bits: one channel's field.
const FIELD: u64 = (1 << 21) - 1;

/// Packed sums of the repeated texture, two rows an entry.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct Pairs {
    pub(super) entries: Vec<[u64; 2]>,
}

/// The packed value of texel bytes [r, g, b, _].
#[inline]
fn pack(word: u32) -> u64 {
    let [r, g, b, _] = word.to_le_bytes();
    u64::from(r) | u64::from(g) << 21 | u64::from(b) << 42
}

impl Pairs {
    /// The pair table of `tex` repeated to `columns` × `rows` entries
    /// (rows 0..rows hold P at rows k and k + 1), `columns` ≤ 2·width + 1.
    pub(super) fn new(tex: &Texture, columns: usize, rows: usize) -> Self {
        let (w, h) = (tex.width() as usize, tex.height() as usize);
        debug_assert!((1..=2 * w + 1).contains(&columns));
        let mut entries = vec![[0u64; 2]; columns * rows];
        crate::huge_pages::advise(&mut entries);
        let words = tex.words();
        // P at row k, columns 1.., becoming P at row k + 1 as the row goes.
        let mut below = vec![0u64; columns - 1];
        for k in 0..rows {
            let src = &words[(k % h) * w..][..w];
            let line = &mut entries[k * columns + 1..][..columns - 1];
            let (first, again) = line.split_at_mut(w.min(columns - 1));
            let (b_first, b_again) = below.split_at_mut(first.len());
            let mut row = 0u64;
            for (texels, outs, downs) in [(src, first, b_first), (src, again, b_again)] {
                for ((t, out), down) in texels.iter().zip(outs).zip(downs) {
                    row = row.wrapping_add(pack(*t));
                    let up = down.wrapping_add(row);
                    *out = [*down, up];
                    *down = up;
                }
            }
        }
        Self { entries }
    }

    /// The four entry indices a plan reads: its corners (i0, k0), (i1, k0),
    /// (i0, k1), (i1, k1), each with the entry right of it.
    #[inline(always)]
    pub(super) fn corners(plan: &Plan) -> [u32; 4] {
        CORNERS.map(|e| plan.rows[e / 4] + plan.cols[e % 4])
    }

    /// Asks the cache for the lines of the 32 bytes at entry `at`.
    #[inline(always)]
    pub(super) fn prefetch(&self, at: u32) {
        let e: *const u8 = self.entries.as_ptr().wrapping_add(at as usize).cast();
        super::prefetch(e);
        super::prefetch(e.wrapping_add(31));
    }

    /// Σ wx·wy·D per channel for a narrow plan (see the module doc).
    #[inline]
    pub(super) fn weigh(&self, plan: &Plan) -> [f32; 3] {
        let xy = weights(plan);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            let mut out = [0f32; 4];
            // SAFETY: the CPU has AVX2 (checked just now); a plan's corners
            // and the entries right of them lie in the table; `out` is four
            // f32.
            unsafe {
                let v = weigh8(&self.entries, Self::corners(plan), &xy);
                std::arch::x86_64::_mm_storeu_ps(out.as_mut_ptr(), v);
            }
            return [out[0], out[1], out[2]];
        }
        weigh_lanes(&self.entries, Self::corners(plan), &xy)
    }
}

/// A plan's weights as [`weigh8`] takes them: 0, wx (columns i0 + 1, i1,
/// i1 + 1), 0, wy (rows likewise).
#[inline(always)]
pub(super) fn weights(plan: &Plan) -> [f32; 8] {
    let ([x0, x1, x2], [y0, y1, y2]) = (plan.wx, plan.wy);
    [0.0, x0, x1, x2, 0.0, y0, y1, y2]
}

/// Where lane l of the two products reads: the column (0..4) and the row
/// within the pair of corners (0..2); the first product takes rows k0,
/// k0 + 1, the second k1, k1 + 1. The order is that of the AVX2
/// shuffle of two corners' differences.
const LANE_COL: [usize; 8] = [0, 0, 2, 2, 1, 1, 3, 3];
const LANE_ROW: [usize; 8] = [0, 1, 0, 1, 0, 1, 0, 1];

/// Σ wx·wy·D per channel, lane by lane: the definition.
pub(super) fn weigh_lanes(entries: &[[u64; 2]], at: [u32; 4], xy: &[f32; 8]) -> [f32; 3] {
    // P at columns c (0..4: i0, i0 + 1, i1, i1 + 1), rows r likewise.
    let p = |r: usize, c: usize| {
        let corner = at[(r / 2) * 2 + c / 2] as usize;
        entries[corner + c % 2][r % 2]
    };
    let d = |r: usize, c: usize| {
        p(r, c)
            .wrapping_sub(p(r, 0))
            .wrapping_sub(p(0, c))
            .wrapping_add(p(0, 0))
    };
    let field = |v: u64, ch: usize| ((v >> (21 * ch)) & FIELD) as i32 as f32;
    let mut acc = [[0f32; 8]; 3];
    for l in 0..8 {
        let (c, r) = (LANE_COL[l], LANE_ROW[l]);
        let wx = xy[c];
        let (w0, w1) = (wx * xy[4 + r], wx * xy[4 + 2 + r]);
        let (d0, d1) = (d(r, c), d(2 + r, c));
        for (ch, a) in acc.iter_mut().enumerate() {
            a[l] = w0 * field(d0, ch) + w1 * field(d1, ch);
        }
    }
    acc.map(|a| ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7])))
}

/// [`weigh_lanes`] with AVX2, in lanes 0..3 (lane 3 is that of lane 2):
/// one 32-byte load a corner.
///
/// # Safety
/// The CPU must have AVX2, and entries `at[j]` and `at[j] + 1` must lie in
/// `entries` for every j.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
pub(super) unsafe fn weigh8(
    entries: &[[u64; 2]],
    at: [u32; 4],
    xy: &[f32; 8],
) -> std::arch::x86_64::__m128 {
    #[allow(clippy::wildcard_imports)]
    use std::arch::x86_64::*;
    debug_assert!(at.iter().all(|&a| (a as usize) + 1 < entries.len()));
    // SAFETY: entries at[j], at[j] + 1 are in the table (the caller's
    // contract): 32 bytes; loadu has no alignment need.
    let load = |a: u32| unsafe { _mm256_loadu_si256(entries.as_ptr().add(a as usize).cast()) };
    let q = [load(at[0]), load(at[1]), load(at[2]), load(at[3])];
    // Lanes of a corner: (column, row) = (0, 0), (0, 1), (1, 0), (1, 1).
    let base = _mm256_permute4x64_epi64::<0x00>(q[0]);
    // P at column i0 of the same rows, at row k0 of the same columns.
    let (left0, left1) = (
        _mm256_permute4x64_epi64::<0x44>(q[0]),
        _mm256_permute4x64_epi64::<0x44>(q[2]),
    );
    let (down0, down1) = (
        _mm256_permute4x64_epi64::<0xA0>(q[0]),
        _mm256_permute4x64_epi64::<0xA0>(q[1]),
    );
    let (bl0, bl1) = (_mm256_sub_epi64(base, left0), _mm256_sub_epi64(base, left1));
    let d = [
        _mm256_add_epi64(_mm256_sub_epi64(q[0], down0), bl0),
        _mm256_add_epi64(_mm256_sub_epi64(q[1], down1), bl0),
        _mm256_add_epi64(_mm256_sub_epi64(q[2], down0), bl1),
        _mm256_add_epi64(_mm256_sub_epi64(q[3], down1), bl1),
    ];
    // SAFETY: eight f32, 32 bytes.
    let xyv = unsafe { _mm256_loadu_ps(xy.as_ptr()) };
    let x = _mm256_permutevar8x32_ps(xyv, _mm256_setr_epi32(0, 0, 2, 2, 1, 1, 3, 3));
    let w0 = _mm256_mul_ps(
        x,
        _mm256_permutevar8x32_ps(xyv, _mm256_setr_epi32(4, 5, 4, 5, 4, 5, 4, 5)),
    );
    let w1 = _mm256_mul_ps(
        x,
        _mm256_permutevar8x32_ps(xyv, _mm256_setr_epi32(6, 7, 6, 7, 6, 7, 6, 7)),
    );
    let acc = [
        weighed::<0>(w0, w1, &d),
        weighed::<21>(w0, w1, &d),
        weighed::<42>(w0, w1, &d),
    ];
    let rg = _mm256_hadd_ps(acc[0], acc[1]);
    let bb = _mm256_hadd_ps(acc[2], acc[2]);
    let all = _mm256_hadd_ps(rg, bb);
    _mm_add_ps(_mm256_castps256_ps128(all), _mm256_extractf128_ps::<1>(all))
}

/// Lane by lane w0 · D + w1 · D' for the channel at bit `SHIFT` of the
/// four corners' differences `d` (D of the first two, D' of the last two,
/// in the lane order of [`LANE_COL`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
fn weighed<const SHIFT: i32>(
    w0: std::arch::x86_64::__m256,
    w1: std::arch::x86_64::__m256,
    d: &[std::arch::x86_64::__m256i; 4],
) -> std::arch::x86_64::__m256 {
    #[allow(clippy::wildcard_imports)]
    use std::arch::x86_64::*;
    let field = _mm256_set1_epi64x(FIELD as i64);
    let channel = |a: __m256i, b: __m256i| {
        let (a, b) = (
            _mm256_and_si256(_mm256_srli_epi64::<SHIFT>(a), field),
            _mm256_and_si256(_mm256_srli_epi64::<SHIFT>(b), field),
        );
        // The low halves of the u64 lanes: a0, a1, b0, b1 | a2, a3, b2, b3.
        _mm256_cvtepi32_ps(_mm256_castps_si256(_mm256_shuffle_ps::<0x88>(
            _mm256_castsi256_ps(a),
            _mm256_castsi256_ps(b),
        )))
    };
    _mm256_add_ps(
        _mm256_mul_ps(w0, channel(d[0], d[1])),
        _mm256_mul_ps(w1, channel(d[2], d[3])),
    )
}

#[cfg(test)]
mod tests {
    use super::{NARROW_SPAN, weigh_lanes};
    use crate::sample::{SumTable, random_texture, xorshift};
    use crate::texture::Texture;

    /// The exact sum of texels [x0, x1) × [y0, y1) of the repeated
    /// texture, texel by texel.
    fn brute(t: &Texture, x0: u32, y0: u32, x1: u32, y1: u32) -> [u64; 3] {
        let mut s = [0u64; 3];
        for k in y0..y1 {
            for i in x0..x1 {
                let v = t.texel(i % t.width(), k % t.height());
                for c in 0..3 {
                    s[c] += u64::from(v[c]);
                }
            }
        }
        s
    }

    /// Unpacked four-corner differences of the pair table equal the box
    /// sums counted texel by texel, for white and random textures, up to
    /// the largest narrow box, at the far corner, across the padding.
    #[test]
    fn packed_differences_are_exact_box_sums_up_to_the_narrow_span() {
        let mut x = 0x1234_5678_9abc_def1_u64;
        let white = Texture::from_top_rows(300, 200, &vec![[255u8; 3]; 300 * 200]).unwrap();
        for tex in [white, random_texture(300, 200, &mut x)] {
            let table = SumTable::new(&tex);
            let (stride, pairs) = (table.stride(), &table.pairs);
            let rows = pairs.entries.len() as u32 / stride;
            let p = |i: u32, k: u32| pairs.entries[(k * stride + i) as usize];
            let side = (NARROW_SPAN as f64).sqrt() as u32;
            let boxes = [
                (0, 0, side, side),
                (stride - 1 - 150, rows - 54, stride - 1, rows),
                (stride - 91, rows - 91, stride - 1, rows),
                (7, 11, 7 + 8224 / 100, 11 + 100),
                (3, 5, 3 + 32, 5 + 257),
            ];
            let random = (0..300).map(|_| {
                let (i0, k0) = (
                    (xorshift(&mut x) % 500) as u32,
                    (xorshift(&mut x) % 400) as u32,
                );
                let bw = 1 + (xorshift(&mut x) % 120) as u32;
                let bh = 1 + (xorshift(&mut x) % (NARROW_SPAN / u64::from(bw)).min(120)) as u32;
                (i0, k0, (i0 + bw).min(stride - 1), (k0 + bh).min(rows))
            });
            for (x0, y0, x1, y1) in boxes.into_iter().chain(random) {
                assert!(u64::from(x1 - x0) * u64::from(y1 - y0) <= NARROW_SPAN);
                // Row y1 is the upper half of the pair at row y1 - 1.
                let at = |i: u32, k: u32| {
                    if k == rows {
                        p(i, k - 1)[1]
                    } else {
                        p(i, k)[0]
                    }
                };
                let d = at(x1, y1)
                    .wrapping_sub(at(x0, y1))
                    .wrapping_sub(at(x1, y0))
                    .wrapping_add(at(x0, y0));
                let got = [0, 21, 42].map(|s| (d >> s) & ((1 << 21) - 1));
                assert_eq!(got, brute(&tex, x0, y0, x1, y1), "box {x0} {y0} {x1} {y1}");
            }
        }
    }

    /// The AVX2 weighing gives the definition's bits.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn vector_weighing_equals_the_lane_by_lane_definition() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let mut x = 0x0bad_cafe_f00d_d00d_u64;
        let tex = random_texture(97, 61, &mut x);
        let table = SumTable::new(&tex);
        let n = table.pairs.entries.len() as u64;
        for _ in 0..20_000 {
            let at = [0; 4].map(|_: u32| (xorshift(&mut x) % (n - 1)) as u32);
            let xy = [0.0; 8].map(|_: f32| (xorshift(&mut x) % 20_001) as f32 / 10_000.0 - 1.0);
            // SAFETY: the CPU has AVX2; every at[j] + 1 is in the table.
            let mut got = [0f32; 4];
            unsafe {
                let v = super::weigh8(&table.pairs.entries, at, &xy);
                std::arch::x86_64::_mm_storeu_ps(got.as_mut_ptr(), v);
            }
            let got = [got[0], got[1], got[2]];
            let want = weigh_lanes(&table.pairs.entries, at, &xy);
            assert_eq!(
                got.map(f32::to_bits),
                want.map(f32::to_bits),
                "{at:?} {xy:?}"
            );
        }
    }
}
