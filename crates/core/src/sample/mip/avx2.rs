//! Trilinear filtering of eight footprints at once with AVX2, taken when
//! the CPU has it (detected at run time); the result equals
//! [`Trilinear`](super::Trilinear)'s one at a time bit for bit. The
//! levels of detail come from `lod.rs`'s operations lane by lane; the
//! eight are sampled on each level their pairs touch by the bilinear
//! group (two or three levels, as the pixels of a row mostly share one),
//! and a group spread over more levels goes one footprint at a time.

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

use super::super::Wrap;
use super::super::bilinear::bilinear8_words;
use super::super::footprint::{Footprint, MAX_FOOTPRINT};
use super::super::simd::lanes::{fields, minified, sq};
use super::super::simd::rgb::{channel, div256_even8, place, store_rgb};
use super::lod::{C1, C3, C5, C7, SQRT_HALF_BITS};
use super::pyramid::MipPyramid;
use super::sample_one;
use crate::texture::Texture;

/// `lod::width2` per lane.
#[target_feature(enable = "avx2")]
#[inline]
fn width2(d: [__m256; 4]) -> __m256 {
    let len2 = |a: __m256, b: __m256| {
        let l2 = sq(a, b);
        let finite = _mm256_cmp_ps::<_CMP_LT_OQ>(l2, _mm256_set1_ps(f32::INFINITY));
        _mm256_and_ps(
            finite,
            _mm256_min_ps(l2, _mm256_set1_ps(MAX_FOOTPRINT * MAX_FOOTPRINT)),
        )
    };
    _mm256_mul_ps(
        _mm256_add_ps(len2(d[0], d[1]), len2(d[2], d[3])),
        _mm256_set1_ps(0.5),
    )
}

/// `lod::lod256` per lane.
#[target_feature(enable = "avx2")]
#[inline]
fn lod256(x: __m256) -> __m256i {
    let bits = _mm256_castps_si256(x);
    let k = _mm256_srai_epi32::<23>(_mm256_sub_epi32(bits, _mm256_set1_epi32(SQRT_HALF_BITS)));
    let m = _mm256_castsi256_ps(_mm256_sub_epi32(bits, _mm256_slli_epi32::<23>(k)));
    let one = _mm256_set1_ps(1.0);
    let z = _mm256_div_ps(_mm256_sub_ps(m, one), _mm256_add_ps(m, one));
    let z2 = _mm256_mul_ps(z, z);
    let step = |c: f32, p: __m256| _mm256_add_ps(_mm256_set1_ps(c), _mm256_mul_ps(z2, p));
    let log2m = _mm256_mul_ps(z, step(C1, step(C3, step(C5, _mm256_set1_ps(C7)))));
    let v = _mm256_mul_ps(
        _mm256_set1_ps(128.0),
        _mm256_add_ps(_mm256_cvtepi32_ps(k), log2m),
    );
    let v = _mm256_add_ps(_mm256_max_ps(v, _mm256_setzero_ps()), _mm256_set1_ps(0.5));
    _mm256_cvttps_epi32(v)
}

/// `mix` per lane: each lane's colour on its level `code >> 8` (counted
/// from `lo` in `at`, RGB0 words) blended with the next level's by the
/// weight `code & 255`. A lane on the last level of `at` has weight 0
/// (`trilinear_batch` samples the level past a weighed one), so its
/// second colour is never weighed.
#[target_feature(enable = "avx2")]
#[inline]
fn mix8(at: [__m256i; 3], code: __m256i, lo: usize) -> __m256i {
    let l = _mm256_sub_epi32(_mm256_srli_epi32::<8>(code), _mm256_set1_epi32(lo as i32));
    let is = |k: i32| _mm256_cmpeq_epi32(l, _mm256_set1_epi32(k));
    let a = _mm256_blendv_epi8(_mm256_blendv_epi8(at[0], at[1], is(1)), at[2], is(2));
    let b = _mm256_blendv_epi8(at[1], at[2], _mm256_cmpgt_epi32(l, _mm256_setzero_si256()));
    let fb = _mm256_and_si256(code, _mm256_set1_epi32(255));
    let fa = _mm256_sub_epi32(_mm256_set1_epi32(256), fb);
    let mut out = _mm256_setzero_si256();
    for c in 0..3 {
        let t = _mm256_add_epi32(
            _mm256_mullo_epi32(channel(a, c), fa),
            _mm256_mullo_epi32(channel(b, c), fb),
        );
        out = _mm256_or_si256(out, place(div256_even8(t), c));
    }
    out
}

/// The eight lanes of `v` folded by `f` (min or max of u32 lanes).
#[target_feature(enable = "avx2")]
#[inline]
fn across(v: __m256i, f: unsafe fn(__m128i, __m128i) -> __m128i) -> usize {
    // SAFETY: `f` is an SSE4.1 intrinsic, which AVX2 implies.
    unsafe {
        let a = f(_mm256_castsi256_si128(v), _mm256_extracti128_si256::<1>(v));
        let b = f(a, _mm_shuffle_epi32::<0b01_00_11_10>(a));
        let c = f(b, _mm_shuffle_epi32::<0b10_11_00_01>(b));
        _mm_cvtsi128_si32(c) as u32 as usize
    }
}

/// `out[i]` = the trilinear colour of `fps[i]` on `base` and its pyramid,
/// eight at a time (the last few one at a time).
#[target_feature(enable = "avx2")]
pub(crate) fn trilinear_batch(
    base: &Texture,
    mips: &MipPyramid,
    wrap: Wrap,
    fps: &[Footprint],
    out: &mut [[u8; 3]],
) {
    let top = _mm256_set1_epi32((256 * (mips.len() - 1)) as i32);
    let mut o8 = out.chunks_exact_mut(8);
    let f8 = fps.chunks_exact(8);
    for (f, o) in f8.clone().zip(&mut o8) {
        let f: &[Footprint; 8] = f.try_into().unwrap_or_else(|_| unreachable!());
        let o: &mut [[u8; 3]; 8] = o.try_into().unwrap_or_else(|_| unreachable!());
        let v = fields(f);
        // Magnified lanes take level 0 at weight 0: bilinear on the base
        // (a group of only such lanes needs no level of detail at all).
        let minified = minified(v);
        let code = if _mm256_movemask_ps(minified) == 0 {
            _mm256_setzero_si256()
        } else {
            _mm256_and_si256(
                _mm256_castps_si256(minified),
                _mm256_min_epi32(lod256(width2([v[2], v[3], v[4], v[5]])), top),
            )
        };
        let level = _mm256_srli_epi32::<8>(code);
        let (lo, hi) = (across(level, _mm_min_epu32), across(level, _mm_max_epu32));
        // The coarser level of the finest pair too, when it is weighed.
        let at_hi = _mm256_cmpeq_epi32(level, _mm256_set1_epi32(hi as i32));
        let unweighed = _mm256_cmpeq_epi32(
            _mm256_and_si256(code, _mm256_set1_epi32(255)),
            _mm256_setzero_si256(),
        );
        let weighed_at_hi = _mm256_movemask_epi8(_mm256_andnot_si256(unweighed, at_hi)) != 0;
        let last = hi + usize::from(weighed_at_hi);
        if last - lo > 2 {
            for (o, fp) in o.iter_mut().zip(f) {
                *o = sample_one(base, mips, wrap, fp);
            }
            continue;
        }
        let mut at = [_mm256_setzero_si256(); 3];
        for (l, words) in (lo..=last).zip(&mut at) {
            let (tex, [sx, sy]) = mips.scaled_level(base, l);
            let s = _mm256_mul_ps(v[0], _mm256_set1_ps(sx));
            let t = _mm256_mul_ps(v[1], _mm256_set1_ps(sy));
            *words = bilinear8_words(tex, wrap, s, t);
        }
        // One level (every lane on it at weight 0: magnified, or all on
        // the coarsest): its colours as they are, which is what the blend
        // gives.
        let words = if last == lo {
            at[0]
        } else {
            mix8(at, code, lo)
        };
        store_rgb(words, o);
    }
    for (o, fp) in o8.into_remainder().iter_mut().zip(f8.remainder()) {
        *o = sample_one(base, mips, wrap, fp);
    }
}

#[cfg(test)]
mod tests {
    use super::super::pyramid::MipPyramid;
    use super::super::sample_one;
    use super::trilinear_batch;
    use crate::sample::testing::{random_texture, unit_f32};
    use crate::sample::{Footprint, Wrap};

    /// The AVX2 batch gives the one-at-a-time colours bit for bit: on a
    /// texture with odd sides, at every wrap, for footprints magnified and
    /// minified up to past the coarsest level, rows of neighbours sharing
    /// a level and scattered ones, NaN and infinite derivatives and
    /// positions, and the remainder.
    #[test]
    fn avx2_trilinear_equals_one_at_a_time() {
        crate::sample::simd::require_avx2();
        let mut x = 0x2545_f491_4f6c_dd1d_u64;
        let tex = random_texture(61, 37, &mut x);
        let mips = MipPyramid::new(&tex);
        let odd = [f32::NAN, f32::INFINITY, -1e30, 60.5, 4.2e6, 0.0];
        for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
            for len in [1, 7, 8, 24, 203] {
                let coherent = len > 100;
                let fps: Vec<Footprint> = (0..len)
                    .map(|k| {
                        let mut at = |scale: f32| unit_f32(&mut x) * 3.0 * scale - scale;
                        let (s, t) = (at(61.0), at(37.0));
                        // Widths from 1/4 to 2¹⁰ texels, all one way or
                        // growing along the row.
                        let e = if coherent {
                            k as f32 / 20.0 - 2.0
                        } else {
                            unit_f32(&mut x) * 12.0 - 2.0
                        };
                        let w = e.exp2();
                        let a = unit_f32(&mut x) * 6.3;
                        let mut fp = Footprint {
                            s,
                            t,
                            d_dx: [w * a.cos(), w * a.sin()],
                            d_dy: [-0.5 * w * a.sin(), 0.5 * w * a.cos()],
                        };
                        match k % 23 {
                            3 => fp.s = odd[k % odd.len()],
                            5 => fp.d_dx[0] = odd[k % odd.len()],
                            7 => fp.d_dy[1] = odd[(k + 1) % odd.len()],
                            _ => {}
                        }
                        fp
                    })
                    .collect();
                let mut out = vec![[0u8; 3]; len];
                // SAFETY: require_avx2 passed.
                unsafe { trilinear_batch(&tex, &mips, wrap, &fps, &mut out) };
                for (o, fp) in out.iter().zip(&fps) {
                    assert_eq!(
                        *o,
                        sample_one(&tex, &mips, wrap, fp),
                        "{wrap:?} {len} {fp:?}"
                    );
                }
            }
        }
    }

    /// Groups over three levels, each lane's level and weight chosen:
    /// lanes on the coarsest level (weight 0, clamped or exact) beside
    /// weighed ones two levels finer, magnified lanes among minified ones.
    #[test]
    fn avx2_trilinear_mixes_each_lane_on_its_own_levels() {
        crate::sample::simd::require_avx2();
        let mut x = 0x51_7cc1_b727_220a_u64;
        let tex = random_texture(61, 37, &mut x);
        let mips = MipPyramid::new(&tex);
        let top = (mips.len() - 1) as f32;
        // log2 of each lane's width in base texels.
        let groups: [[f32; 8]; 4] = [
            [
                top - 2.0 + 0.5,
                top,
                top - 1.0 + 0.25,
                top + 3.0,
                top - 1.0,
                top - 2.0 + 0.9,
                top + 5.0,
                top,
            ],
            [
                top,
                top - 2.0,
                top - 2.0 + 0.125,
                top - 1.0 + 0.75,
                top + 1.0,
                top - 2.0,
                top,
                top - 1.0,
            ],
            [
                -1.0,
                top - 2.0 + 0.5,
                -3.0,
                top - 1.0 + 0.5,
                0.0,
                top - 2.0,
                -0.5,
                top - 1.0,
            ],
            [1.0, 1.5, 2.0 + 0.25, 2.0, 1.0 + 0.99, -2.0, 3.0, 1.0 + 0.01],
        ];
        for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
            for g in groups {
                let fps: Vec<Footprint> = g
                    .iter()
                    .map(|&e| {
                        let w = e.exp2();
                        let mut at = |scale: f32| unit_f32(&mut x) * 3.0 * scale - scale;
                        Footprint {
                            s: at(61.0),
                            t: at(37.0),
                            d_dx: [w, 0.0],
                            d_dy: [0.0, w],
                        }
                    })
                    .collect();
                let mut out = [[0u8; 3]; 8];
                // SAFETY: require_avx2 passed.
                unsafe { trilinear_batch(&tex, &mips, wrap, &fps, &mut out) };
                for (o, fp) in out.iter().zip(&fps) {
                    assert_eq!(
                        *o,
                        sample_one(&tex, &mips, wrap, fp),
                        "{wrap:?} {g:?} {fp:?}"
                    );
                }
            }
        }
    }
}
