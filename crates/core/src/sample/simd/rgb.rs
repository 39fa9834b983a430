//! Eight colours as one vector of RGB0 words (red in the low byte): in
//! from bytes, out to bytes, and the 8-bit fixed-point steps' rounding
//! (`div256_even`) on every lane.

#[allow(clippy::wildcard_imports)]
use std::arch::x86_64::*;

/// Colours `at..at + 8` of `colors` as RGB0 words.
///
/// # Panics
/// If `at + 8` exceeds the length.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn load_rgb(colors: &[[u8; 3]], at: usize) -> __m256i {
    let bytes = colors[at..at + 8].as_flattened();
    let half = |from: usize| {
        let b: &[u8; 16] = bytes[from..from + 16]
            .try_into()
            .unwrap_or_else(|_| unreachable!());
        // SAFETY: 16 bytes; loadu has no alignment need.
        unsafe { _mm_loadu_si128(b.as_ptr().cast::<__m128i>()) }
    };
    // Colours 0–3 from bytes 0..12 of the low half, 4–7 from bytes 4..16
    // of the high half (bytes 8..24).
    let v = _mm256_set_m128i(half(8), half(0));
    let spread = _mm256_setr_epi8(
        0, 1, 2, -128, 3, 4, 5, -128, 6, 7, 8, -128, 9, 10, 11, -128, 4, 5, 6, -128, 7, 8, 9, -128,
        10, 11, 12, -128, 13, 14, 15, -128,
    );
    _mm256_shuffle_epi8(v, spread)
}

/// Eight RGB0 words (red in the low byte) to eight colours.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn store_rgb(words: __m256i, out: &mut [[u8; 3]; 8]) {
    // Four RGB0 words to twelve bytes per half.
    let squeeze = _mm256_setr_epi8(
        0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -128, -128, -128, -128, 0, 1, 2, 4, 5, 6, 8, 9, 10,
        12, 13, 14, -128, -128, -128, -128,
    );
    let bytes = _mm256_shuffle_epi8(words, squeeze);
    let mut staged = [0u8; 32];
    // SAFETY: `staged` is 32 bytes; storeu has no alignment need.
    unsafe { _mm256_storeu_si256(staged.as_mut_ptr().cast::<__m256i>(), bytes) };
    let flat = out.as_flattened_mut();
    flat[..12].copy_from_slice(&staged[..12]);
    flat[12..].copy_from_slice(&staged[16..28]);
}

/// Channel `c` (0 red, 1 green, 2 blue) of each word, 0 to 255.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn channel(words: __m256i, c: i64) -> __m256i {
    let shift = _mm_set1_epi64x(8 * c);
    _mm256_and_si256(_mm256_srl_epi32(words, shift), _mm256_set1_epi32(255))
}

/// `v` (0 to 255 per lane) as channel `c` of a word.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn place(v: __m256i, c: i64) -> __m256i {
    _mm256_sll_epi32(v, _mm_set1_epi64x(8 * c))
}

/// [`div256_even`](crate::sample::div256_even) per lane, for t < 2³¹ − 2⁸:
/// (t + 127 + ((t >> 8) & 1)) >> 8.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn div256_even8(t: __m256i) -> __m256i {
    let odd = _mm256_and_si256(_mm256_srli_epi32::<8>(t), _mm256_set1_epi32(1));
    _mm256_srli_epi32::<8>(_mm256_add_epi32(
        _mm256_add_epi32(t, _mm256_set1_epi32(127)),
        odd,
    ))
}

#[cfg(test)]
mod tests {
    use super::{div256_even8, load_rgb, store_rgb};
    use crate::sample::div256_even;
    use crate::sample::simd::lanes::lanes_i;
    use crate::sample::simd::require_avx2;
    use std::arch::x86_64::*;

    /// Colours through words and back are themselves, at every offset of
    /// a batch; and the vector rounding is the scalar one over the range
    /// the blends reach (and past it), odd and even quotients alike.
    #[test]
    fn avx2_words_round_trip_and_round_as_the_scalar_steps() {
        require_avx2();
        let colors: Vec<[u8; 3]> = (0..64u32)
            .map(|k| [k * 7 % 256, k * 31 % 256, 255 - k * 3].map(|v| v as u8))
            .collect();
        for at in 0..=56 {
            let mut out = [[0u8; 3]; 8];
            // SAFETY: require_avx2 passed.
            unsafe { store_rgb(load_rgb(&colors, at), &mut out) };
            assert_eq!(out[..], colors[at..at + 8], "at {at}");
        }
        for base in (0..300_000u32).step_by(8) {
            let t: [i32; 8] = std::array::from_fn(|j| (base + j as u32) as i32);
            // SAFETY: require_avx2 passed; 8 i32 read unaligned.
            let got = unsafe {
                lanes_i(div256_even8(_mm256_loadu_si256(
                    t.as_ptr().cast::<__m256i>(),
                )))
            };
            for (g, &t) in got.iter().zip(&t) {
                assert_eq!(*g, div256_even(t as u32), "t {t}");
            }
        }
    }
}
