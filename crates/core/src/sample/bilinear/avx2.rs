//! Bilinear reconstruction of eight footprints at once with AVX2, taken
//! when the CPU has it (detected at run time); the result equals
//! [`super::bilinear`] bit for bit (same fixed-point split, same wrapping,
//! same integer weights, one rounding). No gathers: texel pairs are read
//! as 64-bit words, prefetched two groups of eight ahead.

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

use super::super::Wrap;

use super::scalar::{LIMIT, bilinear};

use super::super::simd::lanes::{all_below, floor_clamped8, lanes_i, positions, row_major, wrap8};
use super::super::simd::rgb::store_rgb;

use super::super::footprint::Footprint;

use crate::texture::Texture;

/// floor((x − 0.5) · 256) per lane as (texel index, 8-bit fraction), with
/// the scalar path's clamp and NaN rule.
#[target_feature(enable = "avx2")]
#[inline]
fn fixed8(x: __m256) -> (__m256i, __m256i) {
    let v = _mm256_mul_ps(_mm256_sub_ps(x, _mm256_set1_ps(0.5)), _mm256_set1_ps(256.0));
    let i = floor_clamped8(v, LIMIT);
    (
        _mm256_srai_epi32::<8>(i),
        _mm256_and_si256(i, _mm256_set1_epi32(255)),
    )
}

/// Footprints per pass: their positions are made first, then each group
/// of eight is blended while the texels of the group [`AHEAD`] of it are
/// prefetched, so that cache misses overlap the arithmetic (one group's
/// blend is too long for the CPU to reach the next group's loads by
/// itself, at random positions).
const PASS: usize = 64;

/// Groups of eight prefetched ahead of the one being blended.
const AHEAD: usize = 2;

/// `out[i]` = the bilinear colour of `fps[i]`, eight at a time (the last
/// few one at a time).
#[target_feature(enable = "avx2")]
pub(crate) fn bilinear_batch(tex: &Texture, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
    // Too few groups to prefetch ahead (the table filters send their
    // magnified lanes eight at a time): each group read as it comes.
    if fps.len() < 8 * (AHEAD + 1) {
        short(tex, wrap, fps, out);
        return;
    }
    for (f, o) in fps.chunks(PASS).zip(out.chunks_mut(PASS)) {
        pass(tex, wrap, f, o);
    }
}

/// [`bilinear_batch`] for fewer than `8 · (AHEAD + 1)` footprints (out of
/// line: the pass is the hot loop). Its group body repeats the pass's on
/// purpose: a shared helper measured 3–7 % slower on the pass.
#[target_feature(enable = "avx2")]
#[inline(never)]
fn short(tex: &Texture, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
    let mut o8 = out.chunks_exact_mut(8);
    let f8 = fps.chunks_exact(8);
    for (f, o) in f8.clone().zip(&mut o8) {
        let f: &[Footprint; 8] = f.try_into().unwrap_or_else(|_| unreachable!());
        let o: &mut [[u8; 3]; 8] = o.try_into().unwrap_or_else(|_| unreachable!());
        let (s, t) = positions(f);
        bilinear8(tex, wrap, s, t, o);
    }
    for (o, fp) in o8.into_remainder().iter_mut().zip(f8.remainder()) {
        *o = bilinear(tex, wrap, fp.s, fp.t);
    }
}

/// The bilinear colours at eight positions (s, t) of `tex`, read as they
/// come: the group body of [`short`].
#[target_feature(enable = "avx2")]
#[inline]
fn bilinear8(tex: &Texture, wrap: Wrap, s: __m256, t: __m256, out: &mut [[u8; 3]; 8]) {
    store_rgb(bilinear8_words(tex, wrap, s, t), out);
}

/// [`bilinear8`]'s colours as RGB0 words (red in the low byte): the step
/// other filters take per level or lane group, computing on with them.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn bilinear8_words(tex: &Texture, wrap: Wrap, s: __m256, t: __m256) -> __m256i {
    let ((x, fu), (y, fv)) = (fixed8(s), fixed8(t));
    let pairs = match contiguous(x, y, tex.width() as i32, tex.height() as i32, wrap) {
        // SAFETY: the indices are from `contiguous`.
        Some(idx) => unsafe { fetch_inside(tex, &idx) },
        None => fetch_wrapped(tex, wrap, x, y),
    };
    blend8_words(&pairs, fu, fv)
}

/// The texel indices and fractions [x, fu, y, fv] of eight footprints.
#[target_feature(enable = "avx2")]
#[inline]
fn fixed_group(f: &[Footprint; 8]) -> [__m256i; 4] {
    let (s, t) = positions(f);
    let ((x, fu), (y, fv)) = (fixed8(s), fixed8(t));
    [x, fu, y, fv]
}

/// Up to [`PASS`] footprints: the fixed-point positions of every group of
/// eight, then the blends, each prefetching the texels of the group
/// [`AHEAD`] later.
#[target_feature(enable = "avx2")]
#[inline]
fn pass(tex: &Texture, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) {
    let zero = _mm256_setzero_si256();
    let mut fixed = [[zero; 4]; PASS / 8];
    // Per group, the top-left word index of each sample when all its
    // pairs are whole, else `None`.
    let mut at = [None; PASS / 8];
    let groups = fps.chunks_exact(8);
    let (w, h) = (tex.width() as i32, tex.height() as i32);
    for ((f, q), a) in groups.clone().zip(&mut fixed).zip(&mut at) {
        let f: &[Footprint; 8] = f.try_into().unwrap_or_else(|_| unreachable!());
        *q = fixed_group(f);
        *a = contiguous(q[0], q[2], w, h, wrap);
    }
    for idx in at.iter().take(AHEAD).flatten() {
        prefetch(tex, idx);
    }
    let mut o8 = out.chunks_exact_mut(8);
    for (k, ((q, a), o)) in fixed.iter().zip(&at).zip(&mut o8).enumerate() {
        if let Some(Some(idx)) = at.get(k + AHEAD) {
            prefetch(tex, idx);
        }
        let o: &mut [[u8; 3]; 8] = o.try_into().unwrap_or_else(|_| unreachable!());
        let [x, fu, y, fv] = *q;
        let pairs = match a {
            // SAFETY: the indices are from `contiguous`.
            Some(idx) => unsafe { fetch_inside(tex, idx) },
            None => fetch_wrapped(tex, wrap, x, y),
        };
        blend8(&pairs, fu, fv, o);
    }
    for (o, fp) in o8.into_remainder().iter_mut().zip(groups.remainder()) {
        *o = bilinear(tex, wrap, fp.s, fp.t);
    }
}

/// When every lane's texel pairs, wrapped by `wrap`, are whole (the
/// right texel the next word, the bottom row the next row), the word index
/// of each top-left texel; else `None` (some pair crosses a seam or is
/// clamped together).
#[target_feature(enable = "avx2")]
#[inline]
fn contiguous(x: __m256i, y: __m256i, w: i32, h: i32, wrap: Wrap) -> Option<[i32; 8]> {
    // The bounds are checked here, so that the unchecked reads of
    // `fetch_inside` rest on this function alone.
    if all_below(x, y, w - 1, h - 1) {
        return Some(row_major(x, y, w));
    }
    let (ia, ib) = wrap8(x, w, wrap);
    let (ka, kb) = wrap8(y, h, wrap);
    let one = _mm256_set1_epi32(1);
    let whole = _mm256_and_si256(
        _mm256_cmpeq_epi32(ib, _mm256_add_epi32(ia, one)),
        _mm256_cmpeq_epi32(kb, _mm256_add_epi32(ka, one)),
    );
    if _mm256_movemask_epi8(whole) == -1 && all_below(ia, ka, w - 1, h - 1) {
        Some(row_major(ia, ka, w))
    } else {
        None
    }
}

/// Per sample of eight, the texel pairs of its top and bottom rows as one
/// vector [c00, c10, c01, c11], read as 64-bit words (no gathers: they are
/// slow on CPUs with the gather-data-sampling fix). Vectors, not an array
/// of words: 64-bit stores read back as 128-bit loads would stall.
///
/// # Safety
/// Each index is y·w + x with 0 ≤ x < w − 1 and 0 ≤ y < h − 1, as
/// [`contiguous`] gives them; then the words i, i + 1, i + w, i + w + 1
/// are all below w·h, the number of words.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn fetch_inside(tex: &Texture, idx: &[i32; 8]) -> [__m128i; 8] {
    let w = tex.width() as usize;
    let base = tex.words().as_ptr();
    let mut pairs = [_mm_setzero_si128(); 8];
    for (p, &i) in pairs.iter_mut().zip(idx) {
        // SAFETY: in bounds by the contract above; loadl reads 8 bytes
        // and needs no alignment.
        unsafe {
            let c = base.add(i as usize);
            *p = _mm_unpacklo_epi64(
                _mm_loadl_epi64(c.cast::<__m128i>()),
                _mm_loadl_epi64(c.add(w).cast::<__m128i>()),
            );
        }
    }
    pairs
}

/// Prefetches the lines [`fetch_inside`] will read for indices `idx`.
#[target_feature(enable = "avx2")]
#[inline]
fn prefetch(tex: &Texture, idx: &[i32; 8]) {
    let w = tex.width() as usize;
    let base = tex.words().as_ptr();
    for &i in idx {
        let c = base.wrapping_add(i as usize);
        crate::sample::simd::prefetch(c);
        crate::sample::simd::prefetch(c.wrapping_add(w));
    }
}

/// [`fetch_inside`] for any lanes: each index wrapped by `wrap`.
#[target_feature(enable = "avx2")]
#[inline]
fn fetch_wrapped(tex: &Texture, wrap: Wrap, x: __m256i, y: __m256i) -> [__m128i; 8] {
    let (w, h) = (tex.width() as i32, tex.height() as i32);
    let words = tex.words();
    let (ia, ib) = wrap8(x, w, wrap);
    let (ka, kb) = wrap8(y, h, wrap);
    let wv = _mm256_set1_epi32(w);
    // Wrapped indices are in [0, n), so the lanes are non-negative.
    let (ia, ib) = (lanes_i(ia), lanes_i(ib));
    let (ra, rb) = (
        lanes_i(_mm256_mullo_epi32(ka, wv)),
        lanes_i(_mm256_mullo_epi32(kb, wv)),
    );
    let mut pairs = [_mm_setzero_si128(); 8];
    for (j, p) in pairs.iter_mut().enumerate() {
        let word = |r: u32, i: u32| words[(r + i) as usize].cast_signed();
        *p = _mm_setr_epi32(
            word(ra[j], ia[j]),
            word(ra[j], ib[j]),
            word(rb[j], ia[j]),
            word(rb[j], ib[j]),
        );
    }
    pairs
}

/// The eight bilinear colours of the texel pairs from [`fetch_inside`] or
/// [`fetch_wrapped`], with the
/// 8-bit fractions `fu`, `fv`: the horizontal step multiplies 16-bit lanes
/// and adds pairs, the vertical one too, on biased values (see below); one
/// rounding.
#[target_feature(enable = "avx2")]
#[inline]
fn blend8(pairs: &[__m128i; 8], fu: __m256i, fv: __m256i, out: &mut [[u8; 3]; 8]) {
    store_rgb(blend8_words(pairs, fu, fv), out);
}

/// [`blend8`]'s colours as RGB0 words.
#[target_feature(enable = "avx2")]
#[inline]
fn blend8_words(pairs: &[__m128i; 8], fu: __m256i, fv: __m256i) -> __m256i {
    // Weight pairs as 16-bit lanes: (256 − f, f).
    let pair = |f: __m256i| {
        _mm256_or_si256(
            _mm256_sub_epi32(_mm256_set1_epi32(256), f),
            _mm256_slli_epi32::<16>(f),
        )
    };
    let (hw, vw) = (pair(fu), pair(fv));
    // Bytes of one row's texel pair as 16-bit (c0, c1) per channel.
    let top = _mm256_setr_epi8(
        0, -128, 4, -128, 1, -128, 5, -128, 2, -128, 6, -128, -128, -128, -128, -128, 0, -128, 4,
        -128, 1, -128, 5, -128, 2, -128, 6, -128, -128, -128, -128, -128,
    );
    let bottom = _mm256_add_epi8(
        top,
        _mm256_andnot_si256(
            _mm256_cmpgt_epi8(_mm256_setzero_si256(), top),
            _mm256_set1_epi8(8),
        ),
    );
    // Vector v holds samples v and v + 4, so that each lane's weights are
    // an in-lane broadcast and packing keeps the samples in order.
    let texels = |v: usize| _mm256_set_m128i(pairs[v + 4], pairs[v]);
    let blend = |texels: __m256i, hw: __m256i, vw: __m256i| {
        // Row values c0·(256 − fu) + c1·fu ≤ 255·256 per channel.
        let rt = _mm256_madd_epi16(_mm256_shuffle_epi8(texels, top), hw);
        let rb = _mm256_madd_epi16(_mm256_shuffle_epi8(texels, bottom), hw);
        // Paired (top, bottom) as 16-bit lanes, biased by −2¹⁵ into i16
        // for the signed multiply-add; the bias comes back as
        // 2¹⁵·256 = 2²³, with the rounding half 2¹⁵.
        let tb = _mm256_or_si256(rt, _mm256_slli_epi32::<16>(rb));
        let tb = _mm256_xor_si256(tb, _mm256_set1_epi16(i16::MIN));
        let sum = _mm256_add_epi32(
            _mm256_madd_epi16(tb, vw),
            _mm256_set1_epi32((1 << 23) + (1 << 15)),
        );
        _mm256_srli_epi32::<16>(sum)
    };
    let rgb = [
        blend(
            texels(0),
            _mm256_shuffle_epi32::<0x00>(hw),
            _mm256_shuffle_epi32::<0x00>(vw),
        ),
        blend(
            texels(1),
            _mm256_shuffle_epi32::<0x55>(hw),
            _mm256_shuffle_epi32::<0x55>(vw),
        ),
        blend(
            texels(2),
            _mm256_shuffle_epi32::<0xAA>(hw),
            _mm256_shuffle_epi32::<0xAA>(vw),
        ),
        blend(
            texels(3),
            _mm256_shuffle_epi32::<0xFF>(hw),
            _mm256_shuffle_epi32::<0xFF>(vw),
        ),
    ];
    // Words in sample order: 0 1 2 3 | 4 5 6 7.
    _mm256_packus_epi16(
        _mm256_packus_epi32(rgb[0], rgb[1]),
        _mm256_packus_epi32(rgb[2], rgb[3]),
    )
}

#[cfg(test)]
mod tests {
    use super::super::scalar::bilinear;
    use super::bilinear_batch;
    use crate::sample::testing::{random_texture, unit_f32};
    use crate::sample::{Footprint, Wrap};

    /// The AVX2 batch gives the definition's colours bit for bit: inside,
    /// across seams and edges of every wrap, at NaN, infinite and huge
    /// positions, on the short path and on whole passes.
    #[test]
    fn avx2_batch_equals_the_definition() {
        crate::sample::simd::require_avx2();
        let mut x = 0x5851_f42d_4c95_7f2d_u64;
        let tex = random_texture(61, 37, &mut x);
        let odd = [f32::NAN, f32::INFINITY, -1e30, 60.5, 61.0, 4.2e6, -1.0e7];
        for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
            for len in [1, 7, 8, 23, 24, 64, 200, 1001] {
                let fps: Vec<Footprint> = (0..len)
                    .map(|k| {
                        let mut at = |scale: f32| unit_f32(&mut x) * 3.0 * scale - scale;
                        let (s, t) = (at(61.0), at(37.0));
                        let s = if k % 17 == 3 { odd[k % odd.len()] } else { s };
                        Footprint {
                            s,
                            t,
                            ..Footprint::default()
                        }
                    })
                    .collect();
                let mut out = vec![[0u8; 3]; len];
                // SAFETY: require_avx2 passed.
                unsafe { bilinear_batch(&tex, wrap, &fps, &mut out) };
                for (o, fp) in out.iter().zip(&fps) {
                    assert_eq!(
                        *o,
                        bilinear(&tex, wrap, fp.s, fp.t),
                        "{wrap:?} {len} {fp:?}"
                    );
                }
            }
        }
    }
}
