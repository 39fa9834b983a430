//! The EWA walk with AVX2, taken when the CPU has it (detected at run
//! time): eight columns of a row a step, lane by lane the operations of
//! `walk_lanes` in `walk.rs`, so the sums are the same bit for bit. Weights
//! are made from the table's two factors, held in registers; a step
//! inside the texture loads its eight texels at once, others gather them
//! by wrapped column.

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

use super::super::simd::lanes::{REM8_LIMIT, lane_index, lanes_f, wrap8};
use super::super::{Wrap, wrap_index};
use super::walk::{COLUMNS, LANES, WEIGHTS, Walk, columns, factors};
use crate::texture::Texture;

/// Σ w·texel and Σ w over the texels of the box inside the ellipse.
#[target_feature(enable = "avx2")]
pub(crate) fn walk8(e: &Walk, tex: &Texture, wrap: Wrap) -> ([f32; 3], f32) {
    let e = &e.near_origin(tex.width(), tex.height(), wrap);
    let Some(steps) = e.steps() else {
        return ([0.0; 3], 0.0);
    };
    let ((i0, _), width) = (e.cols, i64::from(tex.width()));
    // One step, its columns in reach of the lane remainder (i1 < i0 + 8).
    if steps == 1 && i0.unsigned_abs() <= REM8_LIMIT - LANES as u32 {
        return narrow8(e, tex, wrap);
    }
    // Every column inside the texture: no list of wrapped columns to fill
    // (or to clear).
    if i0 >= 0 && i64::from(i0) + (steps * LANES) as i64 <= width {
        return rows8(e, tex, wrap, steps, None);
    }
    let mut wrapped = [0u32; COLUMNS + LANES];
    let listed = columns(e, steps, tex.width(), wrap, &mut wrapped);
    rows8(e, tex, wrap, steps, Some((&wrapped, listed)))
}

/// Lanes whose column `i` is at most the box's last, `i1`.
#[target_feature(enable = "avx2")]
#[inline]
fn in_box(i: __m256i, i1: i32) -> __m256 {
    _mm256_castsi256_ps(_mm256_xor_si256(
        _mm256_cmpgt_epi32(i, _mm256_set1_epi32(i1)),
        _mm256_set1_epi32(-1),
    ))
}

/// The weight table's factors as vectors: coarse (two) and fine.
#[target_feature(enable = "avx2")]
#[inline]
fn factor_vectors() -> ([__m256; 2], __m256, __m256) {
    let f = factors();
    // SAFETY: loads of eight f32 from arrays of 16 and 8.
    unsafe {
        (
            [
                _mm256_loadu_ps(f.coarse.as_ptr()),
                _mm256_loadu_ps(f.coarse.as_ptr().add(8)),
            ],
            _mm256_loadu_ps(f.fine.as_ptr()),
            _mm256_set1_ps(f.floor),
        )
    }
}

/// The weight of each lane at r², and the lanes that weigh: those whose
/// table index ⌊127 r²⌋ is under the last, 127 (inside the ellipse; the
/// last entry is 0, so lanes there add nothing in the scalar walk
/// either). Their weight is the table entry from its factors (see
/// `Factors`): the coarse one by the index's high bits, the fine by its
/// low three (a permute reads only those); the entry's clamp at 0 is
/// needed only for the last (`weights` checks so).
#[target_feature(enable = "avx2")]
#[inline]
fn weight8(r2: __m256, coarse: [__m256; 2], fine: __m256, floor: __m256) -> (__m256, __m256) {
    let last = (WEIGHTS - 1) as f32;
    let scaled = _mm256_mul_ps(r2, _mm256_set1_ps(last));
    let weighs = _mm256_cmp_ps::<_CMP_LT_OQ>(scaled, _mm256_set1_ps(last));
    // Rounding may put a tiny negative r² under 0: index 0, as the
    // scalar walk's saturating cast.
    let index = _mm256_max_epi32(_mm256_cvttps_epi32(scaled), _mm256_setzero_si256());
    let hi = _mm256_blendv_ps(
        _mm256_permutevar8x32_ps(coarse[0], _mm256_srli_epi32::<3>(index)),
        _mm256_permutevar8x32_ps(coarse[1], _mm256_srli_epi32::<3>(index)),
        _mm256_castsi256_ps(_mm256_cmpgt_epi32(index, _mm256_set1_epi32(63))),
    );
    let lo = _mm256_permutevar8x32_ps(fine, index);
    (_mm256_sub_ps(_mm256_mul_ps(hi, lo), floor), weighs)
}

/// Adds w · texel per channel and w to the four sums.
#[target_feature(enable = "avx2")]
#[inline]
fn accumulate(acc: &mut [__m256; 4], w: __m256, texels: __m256i) {
    let byte = _mm256_set1_epi32(0xff);
    let r = _mm256_cvtepi32_ps(_mm256_and_si256(texels, byte));
    let g = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32::<8>(texels), byte));
    let b = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32::<16>(texels), byte));
    acc[0] = _mm256_add_ps(acc[0], _mm256_mul_ps(w, r));
    acc[1] = _mm256_add_ps(acc[1], _mm256_mul_ps(w, g));
    acc[2] = _mm256_add_ps(acc[2], _mm256_mul_ps(w, b));
    acc[3] = _mm256_add_ps(acc[3], w);
}

/// The four sums' lanes added pairwise, ((0 + 1) + (2 + 3)) + ((4 + 5) +
/// (6 + 7)), all four at once.
#[target_feature(enable = "avx2")]
#[inline]
fn reduce(acc: [__m256; 4]) -> ([f32; 3], f32) {
    let rg = _mm256_hadd_ps(acc[0], acc[1]);
    let bw = _mm256_hadd_ps(acc[2], acc[3]);
    let quads = _mm256_hadd_ps(rg, bw);
    let sums = _mm_add_ps(
        _mm256_castps256_ps128(quads),
        _mm256_extractf128_ps::<1>(quads),
    );
    let mut out = [0f32; 4];
    // SAFETY: `out` is four f32, 16 bytes; storeu has no alignment need.
    unsafe { _mm_storeu_ps(out.as_mut_ptr(), sums) };
    ([out[0], out[1], out[2]], out[3])
}

/// A walk of one step (at most eight columns): the column terms a·u², b·u,
/// the column mask and the wrapped columns are the same in every row, so
/// they are made once (the same values, so the same bits). A box inside a
/// row of at least eight texels reads eight texels a row, turned so that
/// column i0 + l is in lane l (a box near the right edge reads the row's
/// last eight); others gather each lane's wrapped column.
#[target_feature(enable = "avx2")]
#[inline]
fn narrow8(e: &Walk, tex: &Texture, wrap: Wrap) -> ([f32; 3], f32) {
    let (coarse, fine, floor) = factor_vectors();
    let (width, words) = (tex.width() as usize, tex.words());
    let ((i0, i1), (k0, k1)) = (e.cols, e.rows);
    let lane = lane_index();
    let i = _mm256_add_epi32(_mm256_set1_epi32(i0), lane);
    let inside = i0 >= 0 && (i1 as usize) < width && width >= LANES;
    // Inside: the eight columns read from `start`, lane l taking the one
    // at `turn` = (i0 − start + l) mod 8, which is column i0 + l for every
    // column up to the row's end (lanes past it are past i1 and weigh
    // zero).
    // Otherwise `cols`: column i0 + l (i1 past the box) wrapped, as the
    // lane walk reads it; the caller keeps i0 and i1 within `REM8_LIMIT`.
    let zero = _mm256_setzero_si256();
    let (start, turn, cols) = if inside {
        let start = (i0 as usize).min(width - LANES);
        let turn = _mm256_add_epi32(_mm256_set1_epi32(i0 - start as i32), lane);
        (start, turn, zero)
    } else {
        let last = _mm256_min_epi32(i, _mm256_set1_epi32(i1));
        (0, zero, wrap8(last, width as i32, wrap).0)
    };
    let u = _mm256_sub_ps(_mm256_cvtepi32_ps(i), _mm256_set1_ps(e.s));
    let auu = _mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(e.a), u), u);
    let bu = _mm256_mul_ps(_mm256_set1_ps(e.b), u);
    let in_box = in_box(i, i1);
    let mut acc = [_mm256_setzero_ps(); 4];
    // Rows eight at a time: their v = k − t and c·v·v in lanes (the
    // scalar operations, lane by lane), each row then reading its own.
    let (t, c) = (_mm256_set1_ps(e.t), _mm256_set1_ps(e.c));
    for first in (k0..=k1).step_by(LANES) {
        let v = _mm256_sub_ps(
            _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(first), lane)),
            t,
        );
        let (vs, cvvs) = (lanes_f(v), lanes_f(_mm256_mul_ps(_mm256_mul_ps(c, v), v)));
        for (n, k) in (first..=k1).take(LANES).enumerate() {
            let row = wrap_index(k, tex.height(), wrap) as usize * width;
            let r2 = _mm256_add_ps(
                _mm256_add_ps(auu, _mm256_mul_ps(bu, _mm256_set1_ps(vs[n]))),
                _mm256_set1_ps(cvvs[n]),
            );
            let (w, weighs) = weight8(r2, coarse, fine, floor);
            let w = _mm256_and_ps(w, _mm256_and_ps(weighs, in_box));
            let texels = if inside {
                debug_assert!(row + start + LANES <= words.len());
                // SAFETY: start + 8 ≤ width, and the row is wrapped into the
                // texture: row + start + 8 ≤ height · width.
                let run = unsafe { _mm256_loadu_si256(words.as_ptr().add(row + start).cast()) };
                _mm256_permutevar8x32_epi32(run, turn)
            } else {
                // SAFETY: wrapped columns are under the width, and the row
                // starts at most width words before the end.
                unsafe { _mm256_i32gather_epi32::<4>(words.as_ptr().add(row).cast(), cols) }
            };
            accumulate(&mut acc, w, texels);
        }
    }
    reduce(acc)
}

/// The walk's rows, `steps` of eight columns each; `wrapped` as
/// [`columns`] fills it, `None` when every step lies inside the texture.
#[target_feature(enable = "avx2")]
#[inline]
fn rows8(
    e: &Walk,
    tex: &Texture,
    wrap: Wrap,
    steps: usize,
    wrapped: Option<(&[u32; COLUMNS + LANES], bool)>,
) -> ([f32; 3], f32) {
    let (coarse, fine, floor) = factor_vectors();
    let (width, words) = (tex.width(), tex.words());
    let ((i0, i1), (k0, k1)) = (e.cols, e.rows);
    let lane = lane_index();
    let (a, b, s) = (
        _mm256_set1_ps(e.a),
        _mm256_set1_ps(e.b),
        _mm256_set1_ps(e.s),
    );
    let mut acc = [_mm256_setzero_ps(); 4];
    for k in k0..=k1 {
        let v = k as f32 - e.t;
        let row =
            &words[wrap_index(k, tex.height(), wrap) as usize * width as usize..][..width as usize];
        let vv = _mm256_set1_ps(v);
        let cvv = _mm256_set1_ps(e.c * v * v);
        for step in 0..steps {
            let first = i0 + (step * LANES) as i32;
            let i = _mm256_add_epi32(_mm256_set1_epi32(first), lane);
            let u = _mm256_sub_ps(_mm256_cvtepi32_ps(i), s);
            let r2 = _mm256_add_ps(
                _mm256_add_ps(
                    _mm256_mul_ps(_mm256_mul_ps(a, u), u),
                    _mm256_mul_ps(_mm256_mul_ps(b, u), vv),
                ),
                cvv,
            );
            let (w, weighs) = weight8(r2, coarse, fine, floor);
            let keep = _mm256_and_ps(weighs, in_box(i, i1));
            // No lane inside the ellipse: it would add only zeros (to
            // sums that are never −0), so the same bits without it. (Long
            // boxes have many such steps; in a one-step box the test
            // costs more, mispredicted, than it saves.)
            if steps > 1 && _mm256_movemask_ps(keep) == 0 {
                continue;
            }
            let w = _mm256_and_ps(w, keep);
            let texels = match wrapped {
                Some((list, listed))
                    if !(first >= 0 && first as i64 + LANES as i64 <= i64::from(width)) =>
                {
                    let cols: [u32; LANES] = if listed {
                        list[step * LANES..][..LANES]
                            .try_into()
                            .unwrap_or_else(|_| unreachable!())
                    } else {
                        std::array::from_fn(|l| wrap_index((first + l as i32).min(i1), width, wrap))
                    };
                    // SAFETY: `cols` is eight u32; wrapped columns are under
                    // the width, the row's length.
                    unsafe {
                        let cols = _mm256_loadu_si256(cols.as_ptr().cast::<__m256i>());
                        _mm256_i32gather_epi32::<4>(row.as_ptr().cast::<i32>(), cols)
                    }
                }
                // Eight columns inside the row, unwrapped: every mode reads
                // them as they are (lanes past i1 weigh zero).
                // SAFETY: first..first + 8 lies in the row (always so
                // without a list: `walk8` checked it).
                _ => unsafe {
                    _mm256_loadu_si256(row.as_ptr().add(first as usize).cast::<__m256i>())
                },
            };
            accumulate(&mut acc, w, texels);
        }
    }
    reduce(acc)
}

#[cfg(test)]
mod tests {
    use super::Wrap;
    use super::walk8;
    use crate::sample::ewa::walk::{Walk, ellipse, sum_lanes};
    use crate::sample::testing::{random_texture, xorshift};

    /// The AVX2 walk gives the portable walk's sums bit for bit: boxes
    /// inside, across seams and edges of every wrap, wider than the list
    /// of wrapped columns, cut short of the ellipse, and empty; and boxes
    /// many copies of the texture away, which it moves near the origin.
    #[test]
    fn avx2_walk_equals_the_lane_walk() {
        crate::sample::simd::require_avx2();
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let tex = random_texture(61, 37, &mut x);
        let mut next = || xorshift(&mut x);
        let mut unit = || (next() >> 11) as f32 / (1u64 << 53) as f32;
        let mut weighed = 0;
        for round in 0..6000 {
            let wrap = [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror][round % 3];
            let (major, ratio, angle) = (
                0.3 * 10f32.powf(2.5 * unit()),
                1.0 + 30.0 * unit() * unit(),
                std::f32::consts::TAU * unit(),
            );
            let (cs, sn) = (angle.cos(), angle.sin());
            let (a, b, c) = ellipse(
                [major * cs, major * sn],
                [-major / ratio * sn, major / ratio * cs],
            );
            // Every fifth box hundreds of copies away.
            let far = if round % 5 == 4 {
                61.0 * 37.0 * 300.0
            } else {
                0.0
            };
            let (s, t) = (200.0 * unit() - 70.0 + far, 150.0 * unit() - 55.0 - far);
            let det = 4.0 * a * c - b * b;
            let (du, dv) = (2.0 * (c / det).sqrt(), 2.0 * (a / det).sqrt());
            // Every fourth box cut short by a column and a row, so that
            // the box's own edges (not just the ellipse) drop texels.
            let cut = i32::from(round % 4 == 3);
            let walk = Walk {
                a,
                b,
                c,
                s,
                t,
                cols: ((s - du).floor() as i32 + 1, (s + du).floor() as i32 - cut),
                rows: ((t - dv).floor() as i32 + 1, (t + dv).floor() as i32 - cut),
            };
            let want = sum_lanes(&walk, &tex, wrap);
            // SAFETY: the CPU has AVX2 (checked above).
            let got = unsafe { walk8(&walk, &tex, wrap) };
            let bits = |(s, t): ([f32; 3], f32)| (s.map(f32::to_bits), t.to_bits());
            assert_eq!(bits(got), bits(want), "{wrap:?} {s} {t} {major} {ratio}");
            weighed += usize::from(want.1 > 0.0);
        }
        assert!(weighed > 5000, "{weighed} walks weighed texels");
    }
}
