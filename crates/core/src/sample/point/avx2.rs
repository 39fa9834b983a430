//! Point sampling's texel indices eight at a time with AVX2: inside the
//! texture directly, outside it wrapped in vector form (`wrap8`) while
//! the indices are small enough for its exact remainder; the same indices
//! as `index`.

use std::arch::x86_64::{
    __m256i, _mm256_abs_epi32, _mm256_cmpgt_epi32, _mm256_movemask_epi8, _mm256_or_si256,
    _mm256_set1_epi32,
};

use super::super::footprint::Footprint;
use super::super::simd::lanes::REM8_LIMIT;
use crate::sample::Wrap;
use crate::texture::Texture;

/// `index` of eight footprints by vector floors, wraps and one
/// multiply-add; `false` (and `at` untouched) when a lane's texel index
/// is past [`REM8_LIMIT`] (a texture repeated millions of times), for the
/// caller to take lane by lane.
#[target_feature(enable = "avx2")]
pub(crate) fn indices8(tex: &Texture, wrap: Wrap, fps: &[Footprint; 8], at: &mut [u32; 8]) -> bool {
    use super::super::simd::lanes::{all_below, floor_clamped8, positions, row_major, wrap8};
    let (s, t) = positions(fps);
    let floor = |v| floor_clamped8(v, super::super::INDEX_LIMIT);
    let (x, y) = (floor(s), floor(t));
    let (w, h) = (tex.width() as i32, tex.height() as i32);
    if all_below(x, y, w, h) {
        // Inside, so non-negative.
        *at = row_major(x, y, w).map(i32::cast_unsigned);
        return true;
    }
    let limit = _mm256_set1_epi32(REM8_LIMIT as i32);
    let past = |v: __m256i| _mm256_cmpgt_epi32(_mm256_abs_epi32(v), limit);
    if _mm256_movemask_epi8(_mm256_or_si256(past(x), past(y))) != 0 {
        return false;
    }
    let (x, _) = wrap8(x, w, wrap);
    let (y, _) = wrap8(y, h, wrap);
    // Wrapped into the texture, so non-negative.
    *at = row_major(x, y, w).map(i32::cast_unsigned);
    true
}

/// The whole groups of eight of `Point::sample_batch`: indices by
/// [`indices8`], texels by one gather (eight loads in flight at once);
/// returns how many footprints it sampled (a group with a lane past
/// [`REM8_LIMIT`] stops it, for the caller's one-at-a-time path).
#[target_feature(enable = "avx2")]
pub(crate) fn gathered(tex: &Texture, wrap: Wrap, fps: &[Footprint], out: &mut [[u8; 3]]) -> usize {
    use super::super::simd::lanes::load_i;
    use super::super::simd::rgb::store_rgb;
    use std::arch::x86_64::_mm256_i32gather_epi32;
    let words = tex.words();
    let mut done = 0;
    for (f, o) in fps.chunks_exact(8).zip(out.chunks_exact_mut(8)) {
        let f: &[Footprint; 8] = f.try_into().unwrap_or_else(|_| unreachable!());
        let o: &mut [[u8; 3]; 8] = o.try_into().unwrap_or_else(|_| unreachable!());
        let mut at = [0u32; 8];
        if !indices8(tex, wrap, f, &mut at) {
            break;
        }
        // SAFETY: the indices are within the texture (`indices8` wraps
        // them into it), whose words are `words`; i32 lanes hold them, as
        // they are below 2²⁶.
        let texels = unsafe {
            _mm256_i32gather_epi32::<4>(
                words.as_ptr().cast::<i32>(),
                load_i(&at.map(u32::cast_signed)),
            )
        };
        store_rgb(texels, o);
        done += 8;
    }
    done
}

#[cfg(test)]
mod tests {
    use super::super::index;
    use super::{REM8_LIMIT, indices8};
    use crate::sample::testing::{random_texture, unit_f32};
    use crate::sample::{Footprint, Wrap};

    /// The vector indices are `index`'s for every wrap, inside the
    /// texture, past its edges and many periods away; a group with a lane
    /// past `REM8_LIMIT` is left to the caller untouched.
    #[test]
    fn avx2_indices_equal_index() {
        crate::sample::simd::require_avx2();
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let tex = random_texture(53, 29, &mut x);
        let (mut served, mut left) = (0, 0);
        for round in 0..6000 {
            // Inside; a little past the edges; many periods either way;
            // now and then a lane beyond the remainder's limit.
            let spread = [0.999, 1.2, 40.0, 3.0e5][round % 4];
            let fps: [Footprint; 8] = std::array::from_fn(|_| Footprint {
                s: (unit_f32(&mut x) * 2.0 - 0.5) * 53.0 * spread,
                t: (unit_f32(&mut x) * 2.0 - 0.5) * 29.0 * spread,
                ..Footprint::default()
            });
            let within = fps.iter().all(|f| {
                f.s.floor().abs() <= REM8_LIMIT as f32 && f.t.floor().abs() <= REM8_LIMIT as f32
            });
            for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
                let mut at = [u32::MAX; 8];
                // SAFETY: require_avx2 passed.
                let done = unsafe { indices8(&tex, wrap, &fps, &mut at) };
                if done {
                    served += 1;
                    for (a, fp) in at.iter().zip(&fps) {
                        assert_eq!(*a, index(&tex, wrap, fp), "{wrap:?} {fp:?}");
                    }
                } else {
                    left += 1;
                    assert!(!within, "{fps:?}");
                    assert_eq!(at, [u32::MAX; 8], "a group it did not serve was written");
                }
            }
        }
        assert!(served > 1000 && left > 100, "{served} served, {left} left");
    }
}
