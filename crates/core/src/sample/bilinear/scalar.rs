//! Bilinear reconstruction: the four texels around a position weighted by
//! 8-bit fractions, all products summed exactly and rounded once.
//!
//! On x86-64 the blend runs in SSE2 (part of the baseline): one
//! multiply-add of 16-bit lanes for the horizontal step, then the vertical
//! step in f32, which is exact because every partial sum stays below 2²⁴.
//! Elsewhere the same integer formula runs lane by lane; a test holds the
//! two equal.

use super::super::{Wrap, floor_clamped, wrap_pair};
use crate::texture::{Texture, unpack};

/// Bilinear reconstruction of `tex` at texel-space (s, t).
#[inline]
pub(crate) fn bilinear(tex: &Texture, wrap: Wrap, s: f32, t: f32) -> [u8; 3] {
    unpack(bilinear_word(tex, wrap, s, t))
}

/// [`bilinear`] as a packed word.
#[inline]
pub(crate) fn bilinear_word(tex: &Texture, wrap: Wrap, s: f32, t: f32) -> u32 {
    let (c, fu, fv) = corners(tex, wrap, s, t);
    blend(c, fu, fv)
}

/// [`bilinear`] before rounding: `Σ c · weights / 2¹⁶` per channel (exact
/// in f32, every sum being under 2²⁴).
pub(crate) fn bilinear_mean(tex: &Texture, wrap: Wrap, s: f32, t: f32) -> [f32; 3] {
    let (c, fu, fv) = corners(tex, wrap, s, t);
    let w = [
        (256 - fu) * (256 - fv),
        fu * (256 - fv),
        (256 - fu) * fv,
        fu * fv,
    ];
    let c = c.map(unpack);
    [0, 1, 2].map(|ch| {
        let sum: u32 = (0..4).map(|k| u32::from(c[k][ch]) * w[k]).sum();
        sum as f32 / 65536.0
    })
}

/// The four texel words around (s, t), `[c00, c10, c01, c11]`, and the
/// 8-bit fractions of the position between them.
#[inline]
fn corners(tex: &Texture, wrap: Wrap, s: f32, t: f32) -> ([u32; 4], u32, u32) {
    let [(x, fu), (y, fv)] = fixed([s - 0.5, t - 0.5]);
    let (w, h) = (tex.width(), tex.height());
    let c = if (x as u32) < w - 1 && (y as u32) < h - 1 {
        // Inside: no wrapping, the two rows are one stride apart; one
        // bounds check covers the four reads.
        let (at, w) = (y as usize * w as usize + x as usize, w as usize);
        let win = &tex.words()[at..at + w + 2];
        [win[0], win[1], win[w], win[w + 1]]
    } else {
        let (ia, ib) = wrap_pair(x, w, wrap);
        let (ka, kb) = wrap_pair(y, h, wrap);
        [
            tex.word(ia, ka),
            tex.word(ib, ka),
            tex.word(ia, kb),
            tex.word(ib, kb),
        ]
    };
    (c, fu, fv)
}

/// Largest |x · 256| [`fixed`] resolves: ±2²² texels, where f32 no longer
/// resolves a quarter texel.
pub(crate) const LIMIT: f32 = (1 << 30) as f32;

/// floor(x · 256) of both coordinates split into the texel index and the
/// 8-bit fraction; saturating at [`LIMIT`], NaN going to texel 0,
/// fraction 0.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[inline]
fn fixed(x: [f32; 2]) -> [(i32, u32); 2] {
    use std::arch::x86_64::{
        _mm_add_epi32, _mm_and_ps, _mm_castps_si128, _mm_cmpgt_ps, _mm_cmpord_ps, _mm_cvtepi32_ps,
        _mm_cvtsi128_si32, _mm_cvttps_epi32, _mm_max_ps, _mm_min_ps, _mm_mul_ps, _mm_set1_ps,
        _mm_setr_ps, _mm_shuffle_epi32,
    };
    // SAFETY: these intrinsics take no pointers; their only requirement is
    // SSE2, which this function is compiled only with.
    let (a, b) = unsafe {
        let v = _mm_mul_ps(_mm_setr_ps(x[0], x[1], 0.0, 0.0), _mm_set1_ps(256.0));
        // NaN → 0, then clamp; conversion truncates toward zero and the
        // comparison steps negative non-integers down: floor.
        let v = _mm_and_ps(v, _mm_cmpord_ps(v, v));
        let v = _mm_min_ps(_mm_max_ps(v, _mm_set1_ps(-LIMIT)), _mm_set1_ps(LIMIT));
        let i = _mm_cvttps_epi32(v);
        let i = _mm_add_epi32(i, _mm_castps_si128(_mm_cmpgt_ps(_mm_cvtepi32_ps(i), v)));
        (
            _mm_cvtsi128_si32(i),
            _mm_cvtsi128_si32(_mm_shuffle_epi32(i, 1)),
        )
    };
    [(a >> 8, (a & 255) as u32), (b >> 8, (b & 255) as u32)]
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
#[inline]
fn fixed(x: [f32; 2]) -> [(i32, u32); 2] {
    fixed_lanes(x)
}

/// [`fixed`] one coordinate at a time: the definition.
#[cfg_attr(all(target_arch = "x86_64", target_feature = "sse2"), allow(dead_code))]
#[inline]
fn fixed_lanes(x: [f32; 2]) -> [(i32, u32); 2] {
    x.map(|x| {
        let i = floor_clamped(x * 256.0, LIMIT);
        (i >> 8, (i & 255) as u32)
    })
}

/// The texels `[c00, c10, c01, c11]` (words, see [`crate::texture::pack`])
/// blended with weights `fu`, `fv` in 1/256:
/// `(Σ c · (256 − fu | fu) · (256 − fv | fv) + 2¹⁵) >> 16` per channel.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[inline]
fn blend(c: [u32; 4], fu: u32, fv: u32) -> u32 {
    use std::arch::x86_64::{
        _mm_add_ps, _mm_cvtepi32_ps, _mm_cvtsi32_si128, _mm_cvtsi128_si32, _mm_cvttps_epi32,
        _mm_madd_epi16, _mm_mul_ps, _mm_packs_epi32, _mm_packus_epi16, _mm_set1_epi32, _mm_set1_ps,
        _mm_setzero_si128, _mm_srli_epi32, _mm_unpacklo_epi8,
    };
    // SAFETY: these intrinsics take no pointers; their only requirement is
    // SSE2, which this function is compiled only with.
    unsafe {
        let zero = _mm_setzero_si128();
        // Two texels interleaved channel by channel as 16-bit lanes
        // [a.r, b.r, a.g, b.g, a.b, b.b, 0, 0].
        let pair = |a: u32, b: u32| {
            let ab = _mm_unpacklo_epi8(_mm_cvtsi32_si128(a as i32), _mm_cvtsi32_si128(b as i32));
            _mm_unpacklo_epi8(ab, zero)
        };
        let wu = _mm_set1_epi32(((fu << 16) | (256 - fu)) as i32);
        // Horizontal: exact 32-bit sums ≤ 255 · 256.
        let lo = _mm_cvtepi32_ps(_mm_madd_epi16(pair(c[0], c[1]), wu));
        let hi = _mm_cvtepi32_ps(_mm_madd_epi16(pair(c[2], c[3]), wu));
        // Vertical: products and sums are integers < 2²⁴, exact in f32.
        let sum = _mm_add_ps(
            _mm_add_ps(
                _mm_mul_ps(lo, _mm_set1_ps((256 - fv) as f32)),
                _mm_mul_ps(hi, _mm_set1_ps(fv as f32)),
            ),
            _mm_set1_ps(32768.0),
        );
        let q = _mm_srli_epi32(_mm_cvttps_epi32(sum), 16);
        _mm_cvtsi128_si32(_mm_packus_epi16(_mm_packs_epi32(q, zero), zero)) as u32
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
#[inline]
fn blend(c: [u32; 4], fu: u32, fv: u32) -> u32 {
    blend_lanes(c, fu, fv)
}

/// [`blend`] channel by channel in integers: the definition.
#[cfg_attr(all(target_arch = "x86_64", target_feature = "sse2"), allow(dead_code))]
#[inline]
fn blend_lanes(c: [u32; 4], fu: u32, fv: u32) -> u32 {
    let w = [
        (256 - fu) * (256 - fv),
        fu * (256 - fv),
        (256 - fu) * fv,
        fu * fv,
    ];
    (0..3).fold(0, |out, ch| {
        let sum: u32 = c
            .iter()
            .zip(w)
            .map(|(&c, w)| ((c >> (8 * ch)) & 0xff) * w)
            .sum();
        out | ((sum + (1 << 15)) >> 16) << (8 * ch)
    })
}

#[cfg(test)]
mod tests {
    use super::{blend, blend_lanes, fixed, fixed_lanes};
    use crate::sample::testing::xorshift;

    #[test]
    fn simd_blend_equals_the_integer_definition() {
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || xorshift(&mut x);
        for n in 0..200_000 {
            let r = next();
            let mut c = [0u32; 4].map(|_| (next() as u32) & 0x00ff_ffff);
            if n % 7 == 0 {
                c = [0x00ff_ffff; 4];
            }
            let (fu, fv) = ((r & 255) as u32, ((r >> 8) & 255) as u32);
            assert_eq!(blend(c, fu, fv), blend_lanes(c, fu, fv), "{c:x?} {fu} {fv}");
        }
    }

    #[test]
    fn fixed_floors() {
        let f = |x: f32| {
            let [a, b] = fixed([x, -x]);
            assert_eq!([a, b], fixed_lanes([x, -x]), "{x}");
            a
        };
        assert_eq!(f(0.0), (0, 0));
        assert_eq!(f(1.5), (1, 128));
        assert_eq!(f(-0.25), (-1, 192));
        assert_eq!(f(-1.0), (-1, 0));
        assert_eq!(f(f32::NAN), (0, 0));
        assert_eq!(f(f32::INFINITY).0, 1 << 22);
        assert_eq!(f(f32::NEG_INFINITY).0, -(1 << 22));
        for k in -5000..5000 {
            f(k as f32 * 0.013_7);
            f(k as f32 * 1.0e4);
        }
    }
}
